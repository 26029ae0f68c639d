/* error_vs_time.c - how far from the exact image each shading mode lands, and
 * what it costs.
 *
 * Usage: error_vs_time [--quick] [--out DIR]        (DIR defaults to "out")
 *
 * The reference scene: three unit spheres on a floor rectangle, one per
 * material preset of the course's Table 1 (copper m = 8, plastic m = 40: the
 * tight highlight, pottery m = 1: the broad one), the floor a grey m = 4, lit
 * by ambient light and the course's light types: a directional light, a
 * positional light with EQ 11 attenuation, a spot (EQ 7) with EQ 10
 * attenuation, and a cone light (EQ 8-9). Local viewer, reflection-vector
 * specular. The cone encloses the whole visible scene on purpose: its hard
 * edge is a jump in the image that no interpolation converges on, and it
 * would hide the smooth-field convergence this program measures.
 *
 * The ground truth (ground_truth.h) casts one ray per pixel centre through the
 * inverse of projection * view to the exact spheres and rectangle and
 * evaluates the lighting equation in double with the exact normal. Every
 * pixel an edge may cross (the centres of its 3x3 neighbourhood see more than
 * one object) is replaced by its exact area average, the box filter that a
 * multisampled resolve approximates: squares refined where the edge is, down
 * to 1/512 pixel; the same at 1/256 pixel measures the truth's own error
 * (printed; tests/test_accuracy.c checks it against a disc's exact coverage).
 * Wholly covered pixels keep the centre value: a renderer that shades once per
 * pixel, at the centre, multisampled or not, estimates that value there, and
 * their area average differs from it by a pixel-scale term (printed as
 * "area average - centre") that no tessellation or sample count removes.
 *
 * The sweep: shading mode (flat, Gouraud, Phong) x tessellation (sphere
 * segments s = 8 .. 384, rings s/2, floor (s/2)^2 cells: from 48 to 146688
 * triangles a sphere) x interpolation (perspective-correct, and the course's
 * screen-affine PHONG_AFFINE; flat shading interpolates nothing, its interp is
 * "none") at one sample a pixel, and each mode (perspective-correct) at 4 and
 * 16 samples (phong_target_create_samples, resolved by phong_target_resolve).
 * Full sweep: 640x480, s = 8, 12, 16, 24, ..., 256, 384, 15 repeats, the
 * multisampled runs at s = 16, 32, 64 and 256 (a few minutes at -O2); --quick:
 * 192x144, s = 8, 16, 32, 64, all runs at each, 5 repeats (a few seconds).
 * For each point it reports:
 *   samples      per pixel: 1, 4 or 16;
 *   triangles    of the whole scene (3 spheres + floor);
 *   cpu_ms       the process CPU time of a frame (CLOCK_PROCESS_CPUTIME_ID):
 *                phong_target_clear + the four phong_draw calls (+
 *                phong_target_resolve when multisampled), the median over
 *                the repeats, with min and max; the runs of a tessellation
 *                take turns, repeat by repeat. The plots and the conclusion
 *                use it: preemption on a loaded machine does not inflate it,
 *                where the wall time of the same frames (wall_ms, the median,
 *                CLOCK_MONOTONIC; kept beside it) zig-zags;
 *   errors       per pixel, the largest channel difference |render - truth|,
 *                in linear units (float RGB target against the double truth)
 *                and in 8-bit levels (both saturated and rounded as phong.h
 *                writes rgba8); RMS, 99th percentile (nearest rank) and max,
 *                interior and silhouette pixels apart, and the RMS and max
 *                over the whole image (every pixel, background included).
 *                Silhouette: coverage differs from the truth (multisampled:
 *                not all samples show the object the truth's centre does),
 *                or the truth's 3x3 neighbourhood holds another object or
 *                background. Interior: the rest where both see the same
 *                object.
 *   order        the observed convergence order of the interior RMS between
 *                successive tessellations with respect to the edge length
 *                h ~ 1/sqrt(triangles): order = 2 log(e_prev/e) / log(T/T_prev).
 *                order_max is the same for the interior max. Theory: flat
 *                O(h) (facet normal), Gouraud and Phong O(h^2) (linear
 *                interpolation of a smooth field).
 * Float against double lighting (the library lights in float only) is
 * measured apart: phong_shade against the double equation at the same points
 * and normals (exact surface points of the scene), which isolates the error of
 * the float arithmetic from the discretisation.
 *
 * Output: the table on stdout (a header row of units, then one of column
 * names), then in words, for each interior error level, the cheapest mode and
 * tessellation that reaches it; progress on stderr (stdout is line-buffered,
 * so the two interleave by whole lines); and in DIR:
 *   error_vs_time.csv      one row per sweep point (header row first)
 *   error_vs_time.svg      interior RMS against median CPU time, log-log, one curve
 *                          per mode (affine variants dashed), Pareto front marked
 *                          (one sample)
 *   error_vs_samples.svg   silhouette RMS and max and whole-image RMS against
 *                          median CPU time at s = 64, log-log, a curve per mode
 *                          through 1, 4 and 16 samples
 *   float_vs_double.csv    the float-lighting table
 *   evt_truth.ppm          the exact image
 *   evt_<mode>.ppm         flat, gouraud, phong at one tessellation (s = 32 full,
 *                          s = 16 quick), perspective-correct; evt_<mode>_4x.ppm
 *                          and _16x.ppm the same multisampled
 *   evt_<mode>[_Nx]_error.ppm false-colour error: black = background, grey =
 *                          silhouette, else log10 of the error from 1e-4
 *                          (dark blue) through cyan, green, yellow to 1e-1 and
 *                          above (red, white at 1); a band under the image
 *                          shows the scale with its values
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <time.h>

#include "phong.h" /* the implementation is compiled once, in phong_impl.c */
#include "cli.h"
#include "font.h"
#include "ground_truth.h"

/* ---- the scene ------------------------------------------------------------------ */

#define N_SPHERES 3
#define N_OBJECTS 4 /* 3 spheres, then the floor */
#define N_LIGHTS  4

typedef struct object {
    phong_mesh mesh;
    phong_mat4 model;
    phong_material mat;
} object;

typedef struct scene {
    int width, height;
    object obj[N_OBJECTS];
    phong_light lights[N_LIGHTS];
    phong_lighting env;
    phong_mat4 view, projection;
    phong_vec3 eye, background;
    gt_light gt_lights[N_LIGHTS];
    gt_scene gt;
} scene;

static const float sphere_x[N_SPHERES] = {-2.25f, 0.0f, 2.25f};
static const char *const object_name[N_OBJECTS] = {"copper", "plastic", "pottery", "floor"};

/* The floor: the mesh's [-1,1]^2 (z = 0, facing +z) mapped to origin + x u + y v. */
static const float floor_origin[3] = {0.0f, -1.0f, -1.0f};
static const float floor_u[3] = {6.0f, 0.0f, 0.0f};
static const float floor_v[3] = {0.0f, 0.0f, -5.0f};

static phong_mat4 floor_model(void) {
    phong_mat4 m = phong_mat4_identity();
    int k;
    for (k = 0; k < 3; k++) {
        m.m[0 + k] = floor_u[k];
        m.m[4 + k] = floor_v[k];
        m.m[12 + k] = floor_origin[k];
    }
    /* third column: the unit normal u x v = +y */
    m.m[8] = 0.0f;
    m.m[9] = 1.0f;
    m.m[10] = 0.0f;
    return m;
}

static void scene_init(scene *s, int width, int height) {
    phong_light *L = s->lights;
    int i, k;
    memset(s, 0, sizeof *s);
    s->width = width;
    s->height = height;
    s->eye = phong_v3(0.0f, 2.5f, 8.0f);
    s->background = phong_v3(0.02f, 0.02f, 0.03f);
    s->view = phong_mat4_look_at(s->eye, phong_v3(0.0f, -0.25f, 0.0f), phong_v3(0.0f, 1.0f, 0.0f));
    s->projection = phong_mat4_perspective(0.62f, (float)width / (float)height, 0.5f, 50.0f);

    s->obj[0].mat = phong_material_copper();
    s->obj[1].mat = phong_material_plastic();
    s->obj[2].mat = phong_material_pottery();
    s->obj[3].mat =
        phong_material_make(phong_v3(0.5f, 0.5f, 0.45f), phong_v3(0.25f, 0.25f, 0.25f), 4.0f);
    for (i = 0; i < N_SPHERES; i++)
        s->obj[i].model = phong_mat4_translate(phong_v3(sphere_x[i], 0.0f, 0.0f));
    s->obj[3].model = floor_model();

    L[0] = phong_light_directional(phong_v3(-1.0f, 1.6f, 1.2f), phong_v3(1.0f, 1.0f, 1.0f), 0.7f);
    L[1] = phong_light_attenuated_quadratic(phong_v3(3.5f, 3.5f, 3.5f), 1.0f, 0.05f, 0.01f,
                                            phong_v3(1.0f, 0.85f, 0.7f), 1.0f);
    L[2] = phong_light_spot(phong_v3(0.5f, 5.5f, 2.5f), phong_v3(-0.1f, -1.0f, -0.45f), 6.0f,
                            phong_v3(0.55f, 0.65f, 1.0f), 1.0f);
    L[2].attenuation = PHONG_ATTEN_INVERSE; /* EQ 10; atten < D everywhere: smooth */
    L[2].atten = 3.0f;
    /* every visible point is within 22 degrees of the cone's axis: its 29-degree
     * cut-off stays outside the image (see the top comment) */
    L[3] = phong_light_cone(phong_v3(-6.0f, 9.0f, 12.0f), phong_v3(6.0f, -9.5f, -13.0f), 0.5f,
                            phong_v3(1.0f, 0.8f, 0.6f), 0.35f);

    s->env.ambient = phong_v3(0.3f, 0.3f, 0.3f);
    s->env.lights = s->lights;
    s->env.light_count = N_LIGHTS;
    s->env.viewer = PHONG_VIEWER_LOCAL;
    s->env.eye = s->eye; /* for phong_shade in world space; phong_draw uses the camera */
    s->env.specular = PHONG_SPECULAR_REFLECT;

    /* the same scene, exact */
    s->gt.width = width;
    s->gt.height = height;
    for (i = 0; i < N_LIGHTS; i++)
        s->gt_lights[i] = gt_light_from_phong(&s->lights[i]);
    gt_from_v3(s->env.ambient, s->gt.env.ambient);
    s->gt.env.lights = s->gt_lights;
    s->gt.env.light_count = N_LIGHTS;
    gt_from_v3(s->eye, s->gt.env.eye);
    gt_from_v3(s->background, s->gt.background);
    s->gt.sphere_count = N_SPHERES;
    for (i = 0; i < N_SPHERES; i++) {
        s->gt.spheres[i].center[0] = (double)sphere_x[i];
        s->gt.spheres[i].radius = 1.0;
        s->gt.spheres[i].mat = gt_material_from_phong(&s->obj[i].mat);
    }
    s->gt.rect_count = 1;
    for (k = 0; k < 3; k++) {
        s->gt.rects[0].origin[k] = (double)floor_origin[k];
        s->gt.rects[0].u[k] = (double)floor_u[k];
        s->gt.rects[0].v[k] = (double)floor_v[k];
    }
    s->gt.rects[0].mat = gt_material_from_phong(&s->obj[3].mat);
    {
        double p[16], v[16];
        gt_mat4_from_phong(s->projection, p);
        gt_mat4_from_phong(s->view, v);
        gt_set_camera(&s->gt, p, v);
    }
}

static void scene_free_meshes(scene *s) {
    int i;
    for (i = 0; i < N_OBJECTS; i++)
        phong_mesh_free(&s->obj[i].mesh);
}

/* Sphere segments seg, rings seg/2, floor (seg/2)^2 cells. Returns the scene's triangles. */
static long scene_tessellate(scene *s, int seg) {
    long tris = 0;
    int i, cells = seg / 2 > 1 ? seg / 2 : 1;
    scene_free_meshes(s);
    for (i = 0; i < N_SPHERES; i++)
        if (phong_mesh_sphere(&s->obj[i].mesh, seg, seg / 2) != PHONG_OK)
            return -1;
    if (phong_mesh_plane(&s->obj[3].mesh, cells, cells) != PHONG_OK)
        return -1;
    for (i = 0; i < N_OBJECTS; i++)
        tris += s->obj[i].mesh.triangle_count;
    return tris;
}

#define ID_MIXED (-2) /* a pixel whose samples see more than one object */

/* Depth of sample j (pixel j / spp) as a draw sees it: a pixel still in its
 * lazily cleared state holds it in the pixel's depth, not in its samples. */
static float sample_depth_of(const phong_target *t, size_t j, size_t spp) {
    if (spp == 1)
        return t->depth[j];
    if (t->sample_state && t->sample_state[j / spp] == 0)
        return t->depth[j / spp];
    return t->sample_depth[j];
}

/* One frame: clear, draw every object, resolve the samples (a multisampled
 * target). With ids, also records which object wrote each sample last (the
 * depth test is strict, so a write always lowers the stored depth): the
 * render's coverage, per pixel the object of all its samples or ID_MIXED.
 * sample_ids and depth_copy hold a value per sample. */
static phong_error render_frame(const scene *s, phong_target *t, phong_shading shading,
                                unsigned flags, int *ids, int *sample_ids, float *depth_copy) {
    size_t spp = (size_t)(t->samples > 1 ? t->samples : 1);
    size_t n = (size_t)t->width * (size_t)t->height * spp, i, k;
    int o;
    phong_target_clear(t, s->background, 1.0f);
    if (ids)
        for (i = 0; i < n; i++)
            sample_ids[i] = GT_NONE;
    for (o = 0; o < N_OBJECTS; o++) {
        phong_render r;
        phong_error e;
        memset(&r, 0, sizeof r);
        r.model = s->obj[o].model;
        r.view = s->view;
        r.projection = s->projection;
        r.shading = shading;
        r.flags = flags;
        if (ids)
            for (i = 0; i < n; i++)
                depth_copy[i] = sample_depth_of(t, i, spp);
        e = phong_draw(t, &s->obj[o].mesh, &s->obj[o].mat, &s->env, &r, NULL);
        if (e != PHONG_OK)
            return e;
        if (ids)
            for (i = 0; i < n; i++)
                if (sample_depth_of(t, i, spp) != depth_copy[i])
                    sample_ids[i] = o;
    }
    if (spp > 1 && phong_target_resolve(t) != PHONG_OK)
        return PHONG_ERROR_INVALID_ARGUMENT;
    if (ids)
        for (i = 0; i < n / spp; i++) {
            int id = sample_ids[i * spp];
            for (k = 1; k < spp; k++)
                if (sample_ids[i * spp + k] != id)
                    id = ID_MIXED;
            ids[i] = id;
        }
    return PHONG_OK;
}

/* ---- timing ------------------------------------------------------------------------ */

static double now_ms(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

/* CPU time of this process: immune to the preemption that inflates wall time
 * on a loaded machine (reported beside it, as cpu_ms). */
static double cpu_ms(void) {
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y ? 1 : 0;
}

/* ---- one sweep point ----------------------------------------------------------------- */

typedef struct variant {
    const char *mode, *interp;
    phong_shading shading;
    unsigned flags;
} variant;

#define N_VARIANTS 5
#define MAX_REPS   32

static const variant variants[N_VARIANTS] = {
    {"flat", "none", PHONG_SHADING_FLAT, 0u},
    {"gouraud", "persp", PHONG_SHADING_GOURAUD, 0u},
    {"gouraud", "affine", PHONG_SHADING_GOURAUD, PHONG_AFFINE},
    {"phong", "persp", PHONG_SHADING_PHONG, 0u},
    {"phong", "affine", PHONG_SHADING_PHONG, PHONG_AFFINE},
};

/* The sweep at each tessellation: every variant at one sample, and each
 * shading mode (perspective-correct) at 4 and 16 samples. */
typedef struct run {
    int variant, samples;
} run;

#define N_RUNS 11
#define N_SPP  3 /* the sample counts, 1, 4, 16: a target each */

static const run runs[N_RUNS] = {{0, 1}, {1, 1}, {2, 1},  {3, 1},  {4, 1}, {0, 4},
                                 {1, 4}, {3, 4}, {0, 16}, {1, 16}, {3, 16}};
static const int spp_counts[N_SPP] = {1, 4, 16};

static int spp_index(int samples) {
    return samples == 16 ? 2 : samples == 4 ? 1 : 0;
}

/* "" for one sample, else "_4x", "_16x": the image file names. */
static const char *spp_suffix(int samples) {
    return samples == 16 ? "_16x" : samples == 4 ? "_4x" : "";
}

typedef struct point {
    int variant, samples, segments;
    long triangles;
    double cpu_med, cpu_min, cpu_max; /* process CPU time per frame, ms */
    double wall_med;                  /* wall-clock time per frame, ms */
    gt_stats in, in8, sil, sil8;
    gt_stats whole;          /* every pixel of the image, background included */
    double order, order_max; /* NAN for the first level */
} point;

typedef struct buffers {
    double *truth;
    int *truth_id, *ids, *sample_ids;
    float *depth_copy;
    unsigned char *cls;
    double *e_in, *e_in8, *e_sil, *e_sil8, *e_all;
    double *err; /* per-pixel linear error, for the error image */
} buffers;

/* The 8-bit level phong.h would store for a float colour (saturate, round, in float). */
static int to8_float(float c) {
    c = c > 0.0f ? (c < 1.0f ? c : 1.0f) : 0.0f;
    return (int)(c * 255.0f + 0.5f);
}

/* Per-pixel errors of target t against the truth, split by class. */
static void measure(const scene *s, const phong_target *t, buffers *b, point *pt) {
    size_t n = (size_t)s->width * (size_t)s->height, i, ni = 0, ns = 0;
    gt_classify(b->truth_id, b->ids, s->width, s->height, b->cls);
    for (i = 0; i < n; i++) {
        double e = 0.0, e8 = 0.0;
        int k;
        for (k = 0; k < 3; k++) {
            float rf = t->rgb[3 * i + (size_t)k];
            double r = (double)rf, g = b->truth[3 * i + (size_t)k];
            double d = fabs(r - g), d8 = fabs((double)(to8_float(rf) - gt_to8(g)));
            e = d > e ? d : e;
            e8 = d8 > e8 ? d8 : e8;
        }
        b->err[i] = e;
        b->e_all[i] = e;
        if (b->cls[i] == GT_CLASS_INTERIOR) {
            b->e_in[ni] = e;
            b->e_in8[ni++] = e8;
        } else if (b->cls[i] == GT_CLASS_SILHOUETTE) {
            b->e_sil[ns] = e;
            b->e_sil8[ns++] = e8;
        }
    }
    pt->in = gt_error_stats(b->e_in, ni);
    pt->in8 = gt_error_stats(b->e_in8, ni);
    pt->sil = gt_error_stats(b->e_sil, ns);
    pt->sil8 = gt_error_stats(b->e_sil8, ns);
    pt->whole = gt_error_stats(b->e_all, n);
}

/* ---- the truth at the edges ---------------------------------------------------------- */

#define TRUTH_DEPTH 9 /* edge pixels: squares refined down to 1/512 pixel */

typedef struct truth_info {
    size_t edge_pixels;
    gt_stats self;      /* edge pixels: depth TRUTH_DEPTH - 1 against TRUTH_DEPTH */
    gt_stats prefilter; /* wholly covered pixels: area average against the centre */
    double ms;
} truth_info;

/* The largest channel difference of two colours. */
static double max_channel(const double *a, const double *b) {
    double e = 0.0;
    int k;
    for (k = 0; k < 3; k++)
        e = fabs(a[k] - b[k]) > e ? fabs(a[k] - b[k]) : e;
    return e;
}

/* b->truth (from gt_render) gets the area average at every pixel an edge may
 * cross (gt_render_edges at TRUTH_DEPTH). The same at one level less (squares
 * twice as large, a quarter of the samples) measures the truth's own error:
 * the two differ by about the coarser one's error, an upper estimate of the
 * finer one's (tests/test_accuracy.c checks both against a disc's exact
 * coverage). Wholly covered pixels keep the centre value, which is what a
 * renderer shading once per pixel estimates there; how far their area
 * average is from it (on a 4x4 grid of squares) is reported as prefilter. */
static truth_info truth_edges(const scene *s, buffers *b) {
    size_t n = (size_t)s->width * (size_t)s->height, i, ne = 0, ni = 0;
    double *coarse = (double *)malloc(n * 3 * sizeof(double)), t0 = now_ms();
    truth_info ti;
    int x, y;
    memset(&ti, 0, sizeof ti);
    if (!coarse)
        return ti;
    memcpy(coarse, b->truth, n * 3 * sizeof(double));
    ti.edge_pixels = gt_render_edges(&s->gt, b->truth_id, TRUTH_DEPTH, b->truth);
    gt_render_edges(&s->gt, b->truth_id, TRUTH_DEPTH - 1, coarse);
    for (y = 0; y < s->height; y++)
        for (x = 0; x < s->width; x++) {
            i = (size_t)y * (size_t)s->width + (size_t)x;
            if (!gt_uniform(b->truth_id, s->width, s->height, x, y)) {
                b->e_sil[ne++] = max_channel(b->truth + 3 * i, coarse + 3 * i);
            } else if (b->truth_id[i] != GT_NONE) {
                double avg[3];
                gt_pixel_average(&s->gt, x, y, 2, avg);
                b->e_in[ni++] = max_channel(b->truth + 3 * i, avg);
            }
        }
    ti.self = gt_error_stats(b->e_sil, ne);
    ti.prefilter = gt_error_stats(b->e_in, ni);
    ti.ms = now_ms() - t0;
    free(coarse);
    return ti;
}

/* ---- images -------------------------------------------------------------------------- */

/* log10(e) from -4 to -1 through dark blue, blue, cyan, green, yellow, red; white at e >= 1. */
static void false_colour(double e, unsigned char out[3]) {
    static const double stops[6][3] = {{0.05, 0.05, 0.25}, {0.1, 0.3, 1.0}, {0.0, 0.9, 0.9},
                                       {0.1, 0.85, 0.1},   {1.0, 0.9, 0.0}, {0.9, 0.05, 0.0}};
    double u, f;
    int k, j;
    if (e >= 1.0) {
        out[0] = out[1] = out[2] = 255;
        return;
    }
    u = e > 1e-4 ? (log10(e) + 4.0) / 3.0 : 0.0;
    u = u < 1.0 ? u * 5.0 : 5.0;
    j = (int)u;
    if (j > 4)
        j = 4;
    f = u - j;
    for (k = 0; k < 3; k++) {
        double c = stops[j][k] + f * (stops[j + 1][k] - stops[j][k]);
        out[k] = (unsigned char)(c * 255.0 + 0.5);
    }
}

static int join_path(char *buf, size_t size, const char *dir, const char *name) {
    int n = snprintf(buf, size, "%s/%s", dir, name);
    return n > 0 && (size_t)n < size;
}

#define LEGEND_H 40 /* the scale band under each error image */

/* The scale band at rows [y0, y0 + LEGEND_H) of an image w wide: the colour
 * bar from 1e-4 to 1e-1 (false_colour's range) with its decades marked and
 * written under it, and what grey and white mean. */
static void draw_legend(unsigned char *img, int w, int h, int y0) {
    static const unsigned char band[3] = {24, 24, 24}, text[3] = {220, 220, 220};
    static const unsigned char grey[3] = {128, 128, 128}, white[3] = {255, 255, 255};
    static const char *const ticks[4] = {"1e-4", "1e-3", "1e-2", "1e-1"};
    const int x0 = 14, bar_w = (w - 2 * x0 < 330 ? w - 2 * x0 : 330) / 3 * 3, y_bar = y0 + 4;
    int x, k;
    font_fill(img, w, h, 0, y0, w, y0 + LEGEND_H, band);
    for (x = 0; x <= bar_w; x++) { /* column x shows the error 10^(-4 + 3 x / bar_w) */
        unsigned char c[3];
        false_colour(pow(10.0, -4.0 + 3.0 * x / bar_w), c);
        font_fill(img, w, h, x0 + x, y_bar, x0 + x + 1, y_bar + 8, c);
    }
    for (k = 0; k < 4; k++) {
        int xt = x0 + k * bar_w / 3;
        font_fill(img, w, h, xt, y_bar + 8, xt + 1, y_bar + 11, text);
        font_draw(img, w, h, xt - font_text_width(ticks[k], 1) / 2, y_bar + 13, 1, text, ticks[k]);
    }
    x = x0;
    font_fill(img, w, h, x, y0 + 30, x + 6, y0 + 36, grey);
    font_draw(img, w, h, x + 9, y0 + 29, 1, text, "silhouette");
    x += 9 + font_text_width("silhouette", 1) + 12;
    font_fill(img, w, h, x, y0 + 30, x + 6, y0 + 36, white);
    font_draw(img, w, h, x + 9, y0 + 29, 1, text, ">= 1");
    x += 9 + font_text_width(">= 1", 1) + 12;
    if (x + font_text_width("bar: max channel error, linear", 1) <= w)
        font_draw(img, w, h, x, y0 + 29, 1, text, "bar: max channel error, linear");
}

static int write_error_image(const char *dir, const char *mode, int samples, const scene *s,
                             const buffers *b) {
    size_t n = (size_t)s->width * (size_t)s->height, i;
    unsigned char *img = (unsigned char *)malloc((n + (size_t)s->width * LEGEND_H) * 3);
    char path[1024], name[64];
    phong_error e;
    if (!img)
        return 0;
    for (i = 0; i < n; i++) {
        unsigned char *o = img + 3 * i;
        if (b->cls[i] == GT_CLASS_EMPTY)
            o[0] = o[1] = o[2] = 0;
        else if (b->cls[i] == GT_CLASS_SILHOUETTE)
            o[0] = o[1] = o[2] = 128;
        else
            false_colour(b->err[i], o);
    }
    draw_legend(img, s->width, s->height + LEGEND_H, s->height);
    snprintf(name, sizeof name, "evt_%s%s_error.ppm", mode, spp_suffix(samples));
    e = join_path(path, sizeof path, dir, name)
            ? phong_write_ppm_rgb8(path, img, s->width, s->height + LEGEND_H)
            : PHONG_ERROR_IO;
    free(img);
    return e == PHONG_OK;
}

static int write_truth_image(const char *dir, const scene *s, const double *truth) {
    size_t n = (size_t)s->width * (size_t)s->height, i;
    unsigned char *img = (unsigned char *)malloc(n * 3);
    char path[1024];
    phong_error e;
    if (!img)
        return 0;
    for (i = 0; i < 3 * n; i++)
        img[i] = (unsigned char)gt_to8(truth[i]);
    e = join_path(path, sizeof path, dir, "evt_truth.ppm")
            ? phong_write_ppm_rgb8(path, img, s->width, s->height)
            : PHONG_ERROR_IO;
    free(img);
    return e == PHONG_OK;
}

/* ---- float against double lighting --------------------------------------------------- */

typedef struct fd_row {
    const char *name;
    int samples;
    double max_abs, rms_abs, max_rel;
    int max8, diff8; /* largest 8-bit difference, samples whose 8-bit value differs */
} fd_row;

static double lcg_uniform(unsigned long *st) {
    *st = (*st * 6364136223846793005UL + 1442695040888963407UL) & 0xffffffffffffffffUL;
    return (double)((*st >> 11) & 0x1fffffffffffffUL) / 9007199254740992.0;
}

/* phong_shade (float) against gt_shade (double) at the same float point and
 * normal: exact surface points of object o facing the camera. */
static fd_row float_vs_double(const scene *s, int o, int samples) {
    fd_row row;
    unsigned long st = 12345UL + (unsigned long)o;
    double sum = 0.0;
    int i = 0, tries = 0;
    memset(&row, 0, sizeof row);
    row.name = object_name[o];
    while (i < samples && tries < 100 * samples) {
        double p[3], n[3], c[3], ev[3];
        phong_vec3 pf, nf, cf;
        const gt_material *gm;
        int k;
        tries++;
        if (o < N_SPHERES) {
            double z = 2.0 * lcg_uniform(&st) - 1.0, ph = 6.283185307179586 * lcg_uniform(&st);
            double rr = sqrt(1.0 - z * z);
            n[0] = rr * cos(ph);
            n[1] = z;
            n[2] = rr * sin(ph);
            for (k = 0; k < 3; k++)
                p[k] = s->gt.spheres[o].center[k] + n[k];
            gm = &s->gt.spheres[o].mat;
        } else {
            double a = 2.0 * lcg_uniform(&st) - 1.0, bb = 2.0 * lcg_uniform(&st) - 1.0;
            const gt_rect *r = &s->gt.rects[0];
            for (k = 0; k < 3; k++)
                p[k] = r->origin[k] + a * r->u[k] + bb * r->v[k];
            n[0] = 0.0;
            n[1] = 1.0;
            n[2] = 0.0;
            gm = &r->mat;
        }
        for (k = 0; k < 3; k++)
            ev[k] = s->gt.env.eye[k] - p[k];
        if (gt_dot(ev, n) <= 0.0)
            continue; /* not seen from the camera */
        pf = phong_v3((float)p[0], (float)p[1], (float)p[2]);
        nf = phong_v3((float)n[0], (float)n[1], (float)n[2]);
        gt_from_v3(pf, p); /* both evaluate the same (float) inputs */
        gt_from_v3(nf, n);
        cf = phong_shade(&s->env, &s->obj[o].mat, pf, nf);
        gt_shade(&s->gt.env, gm, p, n, c);
        {
            double f[3], d8;
            f[0] = (double)cf.x;
            f[1] = (double)cf.y;
            f[2] = (double)cf.z;
            for (k = 0; k < 3; k++) {
                double d = fabs(f[k] - c[k]);
                int l8 = abs(to8_float((float)f[k]) - gt_to8(c[k]));
                sum += d * d;
                if (d > row.max_abs)
                    row.max_abs = d;
                if (c[k] > 1e-3 && d / c[k] > row.max_rel)
                    row.max_rel = d / c[k];
                if (l8 > row.max8)
                    row.max8 = l8;
            }
            d8 = 0.0;
            for (k = 0; k < 3; k++)
                d8 += to8_float((float)f[k]) != gt_to8(c[k]) ? 1.0 : 0.0;
            if (d8 > 0.0)
                row.diff8++;
        }
        i++;
    }
    row.samples = i;
    row.rms_abs = i > 0 ? sqrt(sum / (3.0 * i)) : 0.0;
    return row;
}

/* ---- the SVG plot ----------------------------------------------------------------------- */

static const char *variant_colour(int v) {
    const char *m = variants[v].mode;
    return strcmp(m, "flat") == 0 ? "#d62728" : strcmp(m, "gouraud") == 0 ? "#1f77b4" : "#2ca02c";
}

static int write_svg(const char *path, const point *pts, int np, int width, int height, int quick) {
    const double W = 820.0, H = 560.0, ml = 80.0, mr = 190.0, mt = 40.0, mb = 60.0;
    double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
    int i, v, k, *order, nf = 0;
    FILE *f;
    for (i = 0; i < np; i++) {
        double lx = log10(pts[i].cpu_med), ly = log10(pts[i].in.rms);
        x0 = lx < x0 ? lx : x0;
        x1 = lx > x1 ? lx : x1;
        y0 = ly < y0 ? ly : y0;
        y1 = ly > y1 ? ly : y1;
    }
    x0 = floor(x0);
    x1 = ceil(x1);
    y0 = floor(y0);
    y1 = ceil(y1);
    if (x1 <= x0)
        x1 = x0 + 1.0;
    if (y1 <= y0)
        y1 = y0 + 1.0;
#define SX(lx) (ml + ((lx)-x0) / (x1 - x0) * (W - ml - mr))
#define SY(ly) (H - mb - ((ly)-y0) / (y1 - y0) * (H - mt - mb))
    f = fopen(path, "w");
    if (!f)
        return 0;
    fprintf(f,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
            "viewBox=\"0 0 %.0f %.0f\" font-family=\"sans-serif\" font-size=\"12\">\n",
            W, H, W, H);
    fprintf(f, "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n");
    fprintf(f,
            "<text x=\"%.1f\" y=\"22\" font-size=\"15\" text-anchor=\"middle\">Interior RMS error "
            "against render time (%dx%d%s)</text>\n",
            (ml + W - mr) / 2.0, width, height, quick ? ", quick sweep" : "");
    /* grid and decade labels */
    for (k = (int)x0; k <= (int)x1; k++) {
        int j;
        for (j = 1; j < 10 && (j == 1 || k < (int)x1); j++) { /* decades and their 2..9 */
            double lx = k + log10((double)j);
            fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\"/>\n",
                    SX(lx), mt, SX(lx), H - mb, j == 1 ? "#bbb" : "#eee");
        }
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%g</text>\n", SX((double)k),
                H - mb + 18.0, pow(10.0, k));
    }
    for (k = (int)y0; k <= (int)y1; k++) {
        fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#bbb\"/>\n", ml,
                SY((double)k), W - mr, SY((double)k));
        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">1e%d</text>\n", ml - 6.0,
                SY((double)k) + 4.0, k);
    }
    fprintf(f,
            "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" "
            "stroke=\"black\"/>\n",
            ml, mt, W - ml - mr, H - mt - mb);
    fprintf(f,
            "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">median CPU time per frame "
            "(ms, clear + draw)</text>\n",
            (ml + W - mr) / 2.0, H - 18.0);
    fprintf(f,
            "<text transform=\"translate(20 %.1f) rotate(-90)\" text-anchor=\"middle\">interior "
            "RMS error (linear units)</text>\n",
            (mt + H - mb) / 2.0);
    /* one curve per mode and interpolation */
    for (v = 0; v < N_VARIANTS; v++) {
        int first = 1, affine = strcmp(variants[v].interp, "affine") == 0;
        fprintf(f, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"%s\"%s points=\"",
                variant_colour(v), affine ? "1.2" : "2", affine ? " stroke-dasharray=\"5,4\"" : "");
        for (i = 0; i < np; i++)
            if (pts[i].variant == v) {
                fprintf(f, "%s%.1f,%.1f", first ? "" : " ", SX(log10(pts[i].cpu_med)),
                        SY(log10(pts[i].in.rms)));
                first = 0;
            }
        fprintf(f, "\"/>\n");
        for (i = 0; i < np; i++)
            if (pts[i].variant == v)
                fprintf(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3\" fill=\"%s\" stroke=\"%s\"/>\n",
                        SX(log10(pts[i].cpu_med)), SY(log10(pts[i].in.rms)),
                        affine ? "white" : variant_colour(v), variant_colour(v));
    }
    /* Pareto front: no other point is both faster and more accurate */
    order = (int *)malloc((size_t)np * sizeof(int));
    if (order) {
        double best = HUGE_VAL;
        for (i = 0; i < np; i++)
            order[i] = i;
        for (i = 1; i < np; i++) { /* insertion sort by time, then error */
            int j = i, cur = order[i];
            while (j > 0 && (pts[order[j - 1]].cpu_med > pts[cur].cpu_med ||
                             (pts[order[j - 1]].cpu_med == pts[cur].cpu_med &&
                              pts[order[j - 1]].in.rms > pts[cur].in.rms))) {
                order[j] = order[j - 1];
                j--;
            }
            order[j] = cur;
        }
        fprintf(f, "<polyline fill=\"none\" stroke=\"black\" stroke-width=\"1\" "
                   "stroke-dasharray=\"2,3\" points=\"");
        for (i = 0; i < np; i++) {
            const point *p = &pts[order[i]];
            if (p->in.rms < best) {
                best = p->in.rms;
                fprintf(f, "%s%.1f,%.1f", nf ? " " : "", SX(log10(p->cpu_med)),
                        SY(log10(p->in.rms)));
                order[nf++] = order[i];
            }
        }
        fprintf(f, "\"/>\n");
        for (i = 0; i < nf; i++)
            fprintf(f,
                    "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"6.5\" fill=\"none\" stroke=\"black\" "
                    "stroke-width=\"1.5\"/>\n",
                    SX(log10(pts[order[i]].cpu_med)), SY(log10(pts[order[i]].in.rms)));
        free(order);
    }
    /* legend */
    {
        double lx = W - mr + 15.0, ly = mt + 10.0;
        for (v = 0; v < N_VARIANTS; v++, ly += 20.0) {
            int affine = strcmp(variants[v].interp, "affine") == 0;
            fprintf(f,
                    "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" "
                    "stroke-width=\"%s\"%s/><text x=\"%.1f\" y=\"%.1f\">%s (%s)</text>\n",
                    lx, ly, lx + 28.0, ly, variant_colour(v), affine ? "1.2" : "2",
                    affine ? " stroke-dasharray=\"5,4\"" : "", lx + 34.0, ly + 4.0,
                    variants[v].mode, variants[v].interp);
        }
        fprintf(f,
                "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"6.5\" fill=\"none\" stroke=\"black\" "
                "stroke-width=\"1.5\"/><text x=\"%.1f\" y=\"%.1f\">Pareto front</text>\n",
                lx + 14.0, ly, lx + 34.0, ly + 4.0);
        fprintf(
            f,
            "<text x=\"%.1f\" y=\"%.1f\" font-size=\"10\">points: tessellations, coarse</text>\n"
            "<text x=\"%.1f\" y=\"%.1f\" font-size=\"10\">(top) to fine (bottom)</text>\n",
            lx, ly + 30.0, lx, ly + 43.0);
    }
#undef SX
#undef SY
    fprintf(f, "</svg>\n");
    return fclose(f) == 0;
}

#define AA_SEG 64 /* the tessellation of the samples plot (in both sweeps) */

/* Silhouette RMS and max and whole-image RMS against median time at AA_SEG
 * segments, log-log, a curve per mode through 1, 4 and 16 samples. */
static int write_aa_svg(const char *path, const point *pts, int np, int width, int height,
                        int quick) {
    static const int modes[3] = {0, 1, 3}; /* flat, gouraud, phong (perspective-correct) */
    static const char *const what[3] = {"silhouette RMS", "silhouette max", "whole-image RMS"};
    static const char *const dash[3] = {"", " stroke-dasharray=\"2,3\"",
                                        " stroke-dasharray=\"7,4\""};
    const double W = 820.0, H = 560.0, ml = 80.0, mr = 200.0, mt = 40.0, mb = 60.0;
    double x0 = HUGE_VAL, x1 = -HUGE_VAL, y0 = HUGE_VAL, y1 = -HUGE_VAL;
    int i, m, w, k;
    FILE *f;
#define AA_ERR(p, w) ((w) == 0 ? (p)->sil.rms : (w) == 1 ? (p)->sil.max : (p)->whole.rms)
    for (i = 0; i < np; i++)
        if (pts[i].segments == AA_SEG && strcmp(variants[pts[i].variant].interp, "affine") != 0)
            for (w = 0; w < 3; w++) {
                double lx = log10(pts[i].cpu_med), ly = log10(AA_ERR(&pts[i], w));
                x0 = lx < x0 ? lx : x0;
                x1 = lx > x1 ? lx : x1;
                y0 = ly < y0 ? ly : y0;
                y1 = ly > y1 ? ly : y1;
            }
    if (!(x0 <= x1))
        return 1;               /* no points at AA_SEG: nothing to plot */
    x0 = floor(x0 * 2.0) / 2.0; /* half decades: the times span little */
    x1 = ceil(x1 * 2.0) / 2.0;
    y0 = floor(y0);
    y1 = ceil(y1);
    if (x1 <= x0)
        x1 = x0 + 0.5;
    if (y1 <= y0)
        y1 = y0 + 1.0;
#define SX(lx) (ml + ((lx)-x0) / (x1 - x0) * (W - ml - mr))
#define SY(ly) (H - mb - ((ly)-y0) / (y1 - y0) * (H - mt - mb))
    if (!(f = fopen(path, "w")))
        return 0;
    fprintf(f,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
            "viewBox=\"0 0 %.0f %.0f\" font-family=\"sans-serif\" font-size=\"12\">\n"
            "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n"
            "<text x=\"%.1f\" y=\"22\" font-size=\"15\" text-anchor=\"middle\">Edge and "
            "whole-image error against time, 1, 4, 16 samples (%d segments, %dx%d%s)</text>\n",
            W, H, W, H, (ml + W - mr) / 2.0, AA_SEG, width, height, quick ? ", quick" : "");
    for (k = 0; k <= (int)((x1 - x0) * 2.0 + 0.5); k++) {
        double lx = x0 + 0.5 * k;
        fprintf(f,
                "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#ddd\"/>"
                "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%.3g</text>\n",
                SX(lx), mt, SX(lx), H - mb, SX(lx), H - mb + 18.0, pow(10.0, lx));
    }
    for (k = (int)y0; k <= (int)y1; k++)
        fprintf(f,
                "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#bbb\"/>"
                "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"end\">1e%d</text>\n",
                ml, SY((double)k), W - mr, SY((double)k), ml - 6.0, SY((double)k) + 4.0, k);
    fprintf(
        f,
        "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" "
        "stroke=\"black\"/>\n<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">median "
        "CPU time per frame (ms, clear + draw + resolve)</text>\n<text transform=\"translate(20 "
        "%.1f) rotate(-90)\" text-anchor=\"middle\">error (linear units, max channel)</text>\n",
        ml, mt, W - ml - mr, H - mt - mb, (ml + W - mr) / 2.0, H - 18.0, (mt + H - mb) / 2.0);
    for (m = 0; m < 3; m++)
        for (w = 0; w < 3; w++) {
            int first = 1;
            fprintf(f, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"2\"%s points=\"",
                    variant_colour(modes[m]), dash[w]);
            for (i = 0; i < np; i++)
                if (pts[i].segments == AA_SEG && pts[i].variant == modes[m]) {
                    fprintf(f, "%s%.1f,%.1f", first ? "" : " ", SX(log10(pts[i].cpu_med)),
                            SY(log10(AA_ERR(&pts[i], w))));
                    first = 0;
                }
            fprintf(f, "\"/>\n");
            for (i = 0; i < np; i++)
                if (pts[i].segments == AA_SEG && pts[i].variant == modes[m]) {
                    double cx = SX(log10(pts[i].cpu_med)), cy = SY(log10(AA_ERR(&pts[i], w)));
                    fprintf(f, "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"3\" fill=\"%s\"/>\n", cx, cy,
                            variant_colour(modes[m]));
                    if (w == 0)
                        fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"10\">%dx</text>\n",
                                cx + 5.0, cy - 5.0, pts[i].samples);
                }
        }
    for (m = 0; m < 3; m++) /* legend: modes by colour, measures by dash */
        fprintf(f,
                "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" "
                "stroke-width=\"2\"/><text x=\"%.1f\" y=\"%.1f\">%s</text>\n",
                W - mr + 15.0, mt + 10.0 + 20.0 * m, W - mr + 43.0, mt + 10.0 + 20.0 * m,
                variant_colour(modes[m]), W - mr + 49.0, mt + 14.0 + 20.0 * m,
                variants[modes[m]].mode);
    for (w = 0; w < 3; w++)
        fprintf(f,
                "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"black\" "
                "stroke-width=\"2\"%s/><text x=\"%.1f\" y=\"%.1f\">%s</text>\n",
                W - mr + 15.0, mt + 90.0 + 20.0 * w, W - mr + 43.0, mt + 90.0 + 20.0 * w, dash[w],
                W - mr + 49.0, mt + 94.0 + 20.0 * w, what[w]);
#undef SX
#undef SY
#undef AA_ERR
    fprintf(f, "</svg>\n");
    return fclose(f) == 0;
}

/* ---- main ------------------------------------------------------------------------------ */

static int make_dir(const char *dir) {
    return mkdir(dir, 0777) == 0 || errno == EEXIST;
}

/* The conclusion in words: for each interior error level the sweep reaches
 * but not every point meets, the cheapest point (median CPU time per frame)
 * at or below it; then the first level no point reaches. */
static void print_cheapest(const point *pts, int np) {
    static const double levels[] = {1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6};
    double worst = 0.0;
    int i, k;
    for (i = 0; i < np; i++)
        worst = pts[i].in.rms > worst ? pts[i].in.rms : worst;
    printf("\nthe cheapest way to each interior RMS error (linear units; median CPU time "
           "per frame):\n");
    for (k = 0; k < (int)(sizeof levels / sizeof levels[0]); k++) {
        const point *best = NULL;
        if (levels[k] >= worst)
            continue; /* every point meets it */
        for (i = 0; i < np; i++)
            if (pts[i].in.rms <= levels[k] && (!best || pts[i].cpu_med < best->cpu_med))
                best = &pts[i];
        if (!best) {
            printf("  error <= %.0e: not reached by any mode or tessellation of this sweep\n",
                   levels[k]);
            break;
        }
        printf("  error <= %.0e: %s shading%s%s, %d sample%s a pixel, s = %d (%ld triangles): "
               "%.3g ms (its error %.2e)\n",
               levels[k], variants[best->variant].mode,
               strcmp(variants[best->variant].interp, "affine") == 0 ? ", screen-affine" : "",
               strcmp(variants[best->variant].interp, "persp") == 0 ? ", perspective-correct" : "",
               best->samples, best->samples == 1 ? "" : "s", best->segments, best->triangles,
               best->cpu_med, best->in.rms);
    }
}

static const char *const evt_valued[] = {"--out", NULL};
static const char *const evt_flags[] = {"--quick", "--help", NULL};

static const cli evt_cli = {
    "error_vs_time", "usage: error_vs_time [--quick] [--out DIR]\n",
    "Scores every shading mode (flat, Gouraud, Phong; perspective-correct and\n"
    "screen-affine) and tessellation of a reference scene, at 1, 4 and 16 samples a\n"
    "pixel, against its exact image (a double-precision ray cast of the true spheres\n"
    "and plane, area-averaged where an edge crosses a pixel), and times each.\n"
    "Prints the table of interior, silhouette and whole-image error against time on\n"
    "stdout, progress on stderr, and writes into DIR: error_vs_time.csv and .svg,\n"
    "error_vs_samples.svg, float_vs_double.csv, the exact image, the image of each\n"
    "mode and its false-colour error image with a scale.\n"
    "\n"
    "Options:\n"
    "  --quick     192x144, 4 tessellations, 5 repeats (a few seconds) instead of\n"
    "              640x480, 12 tessellations, 15 repeats (a few minutes)\n"
    "  --out DIR   write the files into DIR, created if missing (default: out)\n"
    "  -h, --help  print this help and exit\n",
    evt_valued, evt_flags};

/* The point of p's variant and samples at the tessellation before p's, among
 * pts[0 .. lev) (those of earlier tessellations), or NULL. */
static const point *previous_point(const point *pts, const point *lev, const point *p) {
    const point *q;
    for (q = lev; q-- > pts;)
        if (q->variant == p->variant && q->samples == p->samples)
            return q->segments == lev[-1].segments ? q : NULL;
    return NULL;
}

/* Least-squares slope of log(err) against log(h), h = 1/sqrt(triangles), over
 * the points of variant v with segments >= min_seg. which: 0 RMS, 1 max. */
static double fitted_order(const point *pts, int np, int v, int min_seg, int which) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int i, n = 0;
    for (i = 0; i < np; i++)
        if (pts[i].variant == v && pts[i].samples == 1 && pts[i].segments >= min_seg) {
            double x = -0.5 * log((double)pts[i].triangles);
            double y = log(which ? pts[i].in.max : pts[i].in.rms);
            sx += x;
            sy += y;
            sxx += x * x;
            sxy += x * y;
            n++;
        }
    if (n < 2)
        return NAN;
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

int main(int argc, char **argv) {
    static const int full_levels[] = {8, 12, 16, 24, 32, 48, 64, 96, 128, 192, 256, 384};
    static const int quick_levels[] = {8, 16, 32, 64};
    const char *dir = "out";
    const int *levels;
    int quick = 0, nlev, reps, image_seg, i, v, np = 0, W, H, fit_from, fit_fine;
    scene *s;
    phong_target targets[N_SPP];
    buffers b;
    point *pts;
    size_t npx;
    char path[1024];
    FILE *csv;
    truth_info ti;
    double t_start = now_ms();
    static double times[N_RUNS][MAX_REPS], cpu[N_RUNS][MAX_REPS];
    int ok = 1;

    /* Whole lines of the table on stdout, so that a message on stderr sharing
     * the terminal or file lands between two rows, never inside one. */
    setvbuf(stdout, NULL, _IOLBF, 0);
    argv = cli_args(&evt_cli, &argc, argv);
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "--quick") == 0)
            quick = 1;
        else if (strcmp(argv[i], "--out") == 0)
            dir = cli_value(&evt_cli, argc, argv, &i);
        else if (cli_is_help(argv[i]))
            cli_help(&evt_cli);
        else
            cli_unknown(&evt_cli, argv[i]);
    }
    levels = quick ? quick_levels : full_levels;
    nlev = quick ? (int)(sizeof quick_levels / sizeof *quick_levels)
                 : (int)(sizeof full_levels / sizeof *full_levels);
    reps = quick ? 5 : 15;
    image_seg = quick ? 16 : 32;
    fit_from = quick ? 16 : 24;
    fit_fine = quick ? 32 : 96;
    W = quick ? 192 : 640;
    H = quick ? 144 : 480;
    if (!make_dir(dir)) {
        fprintf(stderr, "error_vs_time: cannot create %s: %s\n", dir, strerror(errno));
        return 1;
    }

    s = (scene *)calloc(1, sizeof *s);
    pts = (point *)calloc((size_t)(nlev * N_RUNS), sizeof *pts);
    npx = (size_t)W * (size_t)H;
    memset(&b, 0, sizeof b);
    b.truth = (double *)malloc(npx * 3 * sizeof(double));
    b.truth_id = (int *)malloc(npx * sizeof(int));
    b.ids = (int *)malloc(npx * sizeof(int));
    b.sample_ids = (int *)malloc(npx * PHONG_MAX_SAMPLES * sizeof(int));
    b.depth_copy = (float *)malloc(npx * PHONG_MAX_SAMPLES * sizeof(float));
    b.cls = (unsigned char *)malloc(npx);
    b.e_in = (double *)malloc(npx * sizeof(double));
    b.e_in8 = (double *)malloc(npx * sizeof(double));
    b.e_sil = (double *)malloc(npx * sizeof(double));
    b.e_sil8 = (double *)malloc(npx * sizeof(double));
    b.e_all = (double *)malloc(npx * sizeof(double));
    b.err = (double *)malloc(npx * sizeof(double));
    for (i = 0; i < N_SPP; i++)
        ok &= phong_target_create_samples(&targets[i], W, H, PHONG_BUFFER_RGB | PHONG_BUFFER_DEPTH,
                                          spp_counts[i]) == PHONG_OK;
    if (!ok || !s || !pts || !b.truth || !b.truth_id || !b.ids || !b.sample_ids || !b.depth_copy ||
        !b.cls || !b.e_in || !b.e_in8 || !b.e_sil || !b.e_sil8 || !b.e_all || !b.err) {
        fprintf(stderr, "error_vs_time: out of memory\n");
        return 1;
    }

    scene_init(s, W, H);
    fprintf(stderr, "error_vs_time: ground truth %dx%d ...\n", W, H);
    gt_render(&s->gt, b.truth, b.truth_id);
    ti = truth_edges(s, &b);
    if (ti.edge_pixels == 0) {
        fprintf(stderr, "error_vs_time: out of memory\n");
        return 1;
    }
    fprintf(stderr,
            "error_vs_time: %zu edge pixels area-averaged in %.0f ms; their own error "
            "(1/%d against 1/%d pixel squares) RMS %.2e max %.2e\n",
            ti.edge_pixels, ti.ms, 1 << (TRUTH_DEPTH - 1), 1 << TRUTH_DEPTH, ti.self.rms,
            ti.self.max);
    if (!write_truth_image(dir, s, b.truth))
        fprintf(stderr, "error_vs_time: cannot write %s/evt_truth.ppm\n", dir);

    for (i = 0; i < nlev; i++) {
        long tris = scene_tessellate(s, levels[i]);
        point *lev = &pts[np];
        /* runs[] has the one-sample runs first; the full sweep multisamples
         * at a few tessellations only, to stay near its minute */
        int r, nrun = quick || levels[i] == 16 || levels[i] == image_seg || levels[i] == AA_SEG ||
                              levels[i] == 256
                          ? N_RUNS
                          : N_VARIANTS;
        if (tris < 0) {
            fprintf(stderr, "error_vs_time: mesh generation failed\n");
            return 1;
        }
        fprintf(stderr, "[level %2d/%2d] s = %3d, %6ld triangles: measuring", i + 1, nlev,
                levels[i], tris);
        for (v = 0; v < nrun; v++) {
            point *p = &lev[v];
            const variant *va = &variants[runs[v].variant];
            phong_target *t = &targets[spp_index(runs[v].samples)];
            phong_error e;
            p->variant = runs[v].variant;
            p->samples = runs[v].samples;
            p->segments = levels[i];
            p->triangles = tris;
            /* the measured frame (also the warm-up of the timed ones) */
            e = render_frame(s, t, va->shading, va->flags, b.ids, b.sample_ids, b.depth_copy);
            if (e != PHONG_OK) {
                fprintf(stderr, "\nerror_vs_time: phong_draw: %s\n", phong_error_string(e));
                return 1;
            }
            measure(s, t, &b, p);
            if (levels[i] == image_seg && strcmp(va->interp, "affine") != 0) {
                char name[64];
                snprintf(name, sizeof name, "evt_%s%s.ppm", va->mode, spp_suffix(p->samples));
                if (!join_path(path, sizeof path, dir, name) ||
                    phong_write_ppm(path, t) != PHONG_OK ||
                    !write_error_image(dir, va->mode, p->samples, s, &b))
                    fprintf(stderr, "\nerror_vs_time: cannot write images to %s\n", dir);
            }
            fputc('.', stderr);
        }
        /* timed frames, clear + draws (+ resolve) only; the runs take turns,
         * so a burst of load on a shared machine hits them alike */
        fprintf(stderr, " timing");
        for (r = 0; r < reps; r++) {
            for (v = 0; v < nrun; v++) {
                const variant *va = &variants[runs[v].variant];
                double t0 = now_ms(), c0 = cpu_ms();
                render_frame(s, &targets[spp_index(runs[v].samples)], va->shading, va->flags, NULL,
                             NULL, NULL);
                times[v][r] = now_ms() - t0;
                cpu[v][r] = cpu_ms() - c0;
            }
            if ((r + 1) % 4 == 0)
                fputc('.', stderr);
        }
        fputc('\n', stderr);
        for (v = 0; v < nrun; v++) {
            point *p = &lev[v];
            const point *q = previous_point(pts, lev, p);
            qsort(times[v], (size_t)reps, sizeof(double), cmp_double);
            qsort(cpu[v], (size_t)reps, sizeof(double), cmp_double);
            p->cpu_med =
                reps % 2 ? cpu[v][reps / 2] : 0.5 * (cpu[v][reps / 2 - 1] + cpu[v][reps / 2]);
            p->cpu_min = cpu[v][0];
            p->cpu_max = cpu[v][reps - 1];
            p->wall_med =
                reps % 2 ? times[v][reps / 2] : 0.5 * (times[v][reps / 2 - 1] + times[v][reps / 2]);
            p->order = p->order_max = NAN;
            if (q) {
                double lt = log((double)p->triangles / (double)q->triangles);
                p->order = 2.0 * log(q->in.rms / p->in.rms) / lt;
                p->order_max = 2.0 * log(q->in.max / p->in.max) / lt;
            }
            fprintf(stderr,
                    "    %-7s %-6s %2dx %8.3f ms CPU   interior RMS %.3e  max %.3e   silhouette "
                    "RMS %.3e  max %.3e\n",
                    variants[p->variant].mode, variants[p->variant].interp, p->samples, p->cpu_med,
                    p->in.rms, p->in.max, p->sil.rms, p->sil.max);
        }
        np += nrun;
    }

    /* the table */
    printf("error_vs_time: %dx%d, %d repeats per point; errors: per-pixel max channel "
           "|render - truth|\n",
           W, H, reps);
    printf("scene: copper, plastic (m 40), pottery (m 1) spheres + floor; directional, "
           "positional (EQ 11),\n       spot (EQ 7 + EQ 10), cone (EQ 8-9) lights; order = "
           "2 log(e_prev/e) / log(T/T_prev), h ~ 1/sqrt(T)\n");
    printf("truth: pixel centres; the %zu pixels an edge may cross area-averaged (squares down "
           "to 1/%d pixel),\n       their own error (against 1/%d pixel squares) RMS %.2e max "
           "%.2e; wholly covered pixels:\n       area average - centre RMS %.2e max %.2e "
           "(not counted: the renderer shades at the centre)\n\n",
           ti.edge_pixels, 1 << TRUTH_DEPTH, 1 << (TRUTH_DEPTH - 1), ti.self.rms, ti.self.max,
           ti.prefilter.rms, ti.prefilter.max);
    /* two header rows: what a group of columns is, in which unit; then the columns */
    printf("%-7s %-6s %3s %4s %7s | %-35s | %-29s | %-15s | %-26s | %-9s | %s\n", "", "", "", "",
           "", "time per frame, ms", "interior error, linear", "interior, 8-bit",
           "silhouette error, linear", "image lin", "order");
    printf("%-7s %-6s %3s %4s %7s | %8s %8s %8s %8s | %9s %9s %9s | %5s %4s %4s | %9s %9s %6s | "
           "%9s | %5s %5s\n",
           "mode", "interp", "spp", "seg", "tris", "cpu_med", "cpu_min", "cpu_max", "wall_med",
           "rms", "p99", "max", "rms", "p99", "max", "rms", "max", "pixels", "rms", "rms", "max");
    for (i = 0; i < np; i++) {
        const point *p = &pts[i];
        printf("%-7s %-6s %3d %4d %7ld | %8.3f %8.3f %8.3f %8.3f | %9.3e %9.3e %9.3e | %5.2f "
               "%4.0f %4.0f | %9.3e %9.3e %6zu | %9.3e | %5.2f %5.2f\n",
               variants[p->variant].mode, variants[p->variant].interp, p->samples, p->segments,
               p->triangles, p->cpu_med, p->cpu_min, p->cpu_max, p->wall_med, p->in.rms, p->in.p99,
               p->in.max, p->in8.rms, p->in8.p99, p->in8.max, p->sil.rms, p->sil.max, p->sil.count,
               p->whole.rms, p->order, p->order_max);
    }
    {
        /* the truth's own error beside the smallest silhouette figures */
        const point *lo = &pts[0], *lo_max = &pts[0];
        for (i = 1; i < np; i++) {
            lo = pts[i].sil.rms < lo->sil.rms ? &pts[i] : lo;
            lo_max = pts[i].sil.max < lo_max->sil.max ? &pts[i] : lo_max;
        }
        printf("\nsmallest silhouette RMS %.3e (%s, %d samples, s = %d), max %.3e (%s, %d "
               "samples, s = %d);\nthe truth's own error at the edges, RMS %.2e max %.2e, is "
               "%.0f and %.0f times below\n",
               lo->sil.rms, variants[lo->variant].mode, lo->samples, lo->segments, lo_max->sil.max,
               variants[lo_max->variant].mode, lo_max->samples, lo_max->segments, ti.self.rms,
               ti.self.max, lo->sil.rms / ti.self.rms, lo_max->sil.max / ti.self.max);
    }
    printf("\nfitted convergence order (least-squares slope of log error against log h, h = "
           "1/sqrt(T));\ntheory: flat 1, Gouraud and Phong 2 in the interior\n");
    printf("  %-7s %-6s   RMS s>=%-3d max s>=%-3d    RMS s>=%-3d max s>=%d\n", "mode", "interp",
           fit_from, fit_from, fit_fine, fit_fine);
    for (v = 0; v < N_VARIANTS; v++)
        printf("  %-7s %-6s   %8.2f %9.2f    %8.2f %9.2f\n", variants[v].mode, variants[v].interp,
               fitted_order(pts, np, v, fit_from, 0), fitted_order(pts, np, v, fit_from, 1),
               fitted_order(pts, np, v, fit_fine, 0), fitted_order(pts, np, v, fit_fine, 1));

    print_cheapest(pts, np);

    /* the CSV */
    if (!join_path(path, sizeof path, dir, "error_vs_time.csv") || !(csv = fopen(path, "w"))) {
        fprintf(stderr, "error_vs_time: cannot write %s/error_vs_time.csv\n", dir);
        return 1;
    }
    fprintf(csv, "mode,interp,samples,segments,triangles,width,height,repeats,cpu_ms,cpu_min_ms,"
                 "cpu_max_ms,wall_ms,n_interior,rms_interior,p99_interior,max_interior,"
                 "rms_interior_8bit,p99_interior_8bit,max_interior_8bit,n_silhouette,"
                 "rms_silhouette,p99_silhouette,max_silhouette,rms_silhouette_8bit,"
                 "p99_silhouette_8bit,max_silhouette_8bit,rms_image,max_image,order,order_max\n");
    for (i = 0; i < np; i++) {
        const point *p = &pts[i];
        fprintf(
            csv,
            "%s,%s,%d,%d,%ld,%d,%d,%d,%.6g,%.6g,%.6g,%.6g,%zu,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%zu,"
            "%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,",
            variants[p->variant].mode, variants[p->variant].interp, p->samples, p->segments,
            p->triangles, W, H, reps, p->cpu_med, p->cpu_min, p->cpu_max, p->wall_med, p->in.count,
            p->in.rms, p->in.p99, p->in.max, p->in8.rms, p->in8.p99, p->in8.max, p->sil.count,
            p->sil.rms, p->sil.p99, p->sil.max, p->sil8.rms, p->sil8.p99, p->sil8.max, p->whole.rms,
            p->whole.max);
        if (isnan(p->order))
            fprintf(csv, ",\n");
        else
            fprintf(csv, "%.4f,%.4f\n", p->order, p->order_max);
    }
    if (fclose(csv) != 0) {
        fprintf(stderr, "error_vs_time: cannot write %s/error_vs_time.csv\n", dir);
        return 1;
    }

    /* float against double lighting */
    {
        fd_row rows[N_OBJECTS];
        int o;
        printf("\nfloat lighting (phong_shade) against double (ground_truth.h), same points and "
               "normals:\n");
        printf("  %-8s %7s %10s %10s %10s %6s %8s\n", "object", "samples", "max_abs", "rms_abs",
               "max_rel", "max8", "diff8");
        for (o = 0; o < N_OBJECTS; o++) {
            rows[o] = float_vs_double(s, o, quick ? 2000 : 20000);
            printf("  %-8s %7d %10.3e %10.3e %10.3e %6d %7.3f%%\n", rows[o].name, rows[o].samples,
                   rows[o].max_abs, rows[o].rms_abs, rows[o].max_rel, rows[o].max8,
                   100.0 * rows[o].diff8 / (rows[o].samples > 0 ? rows[o].samples : 1));
        }
        if (join_path(path, sizeof path, dir, "float_vs_double.csv") && (csv = fopen(path, "w"))) {
            fprintf(csv, "object,samples,max_abs,rms_abs,max_rel,max_8bit,share_8bit_differs\n");
            for (o = 0; o < N_OBJECTS; o++)
                fprintf(csv, "%s,%d,%.6g,%.6g,%.6g,%d,%.6g\n", rows[o].name, rows[o].samples,
                        rows[o].max_abs, rows[o].rms_abs, rows[o].max_rel, rows[o].max8,
                        (double)rows[o].diff8 / (rows[o].samples > 0 ? rows[o].samples : 1));
            fclose(csv);
        } else {
            fprintf(stderr, "error_vs_time: cannot write %s/float_vs_double.csv\n", dir);
        }
    }

    {
        /* the interior plot is about tessellation: one sample */
        point *one = (point *)malloc((size_t)np * sizeof *one);
        int n1 = 0;
        for (i = 0; one && i < np; i++)
            if (pts[i].samples == 1)
                one[n1++] = pts[i];
        if (!one || !join_path(path, sizeof path, dir, "error_vs_time.svg") ||
            !write_svg(path, one, n1, W, H, quick)) {
            fprintf(stderr, "error_vs_time: cannot write %s/error_vs_time.svg\n", dir);
            return 1;
        }
        free(one);
    }
    if (!join_path(path, sizeof path, dir, "error_vs_samples.svg") ||
        !write_aa_svg(path, pts, np, W, H, quick)) {
        fprintf(stderr, "error_vs_time: cannot write %s/error_vs_samples.svg\n", dir);
        return 1;
    }
    printf("\nwrote %s/error_vs_time.csv, error_vs_time.svg, error_vs_samples.svg, "
           "float_vs_double.csv, evt_*.ppm "
           "(images at s = %d)\n",
           dir, image_seg);
    fflush(stdout); /* the table ends before the last progress line starts */
    fprintf(stderr, "error_vs_time: done in %.1f s\n", (now_ms() - t_start) * 1e-3);

    scene_free_meshes(s);
    for (i = 0; i < N_SPP; i++)
        phong_target_destroy(&targets[i]);
    free(s);
    free(pts);
    free(b.truth);
    free(b.truth_id);
    free(b.ids);
    free(b.sample_ids);
    free(b.depth_copy);
    free(b.cls);
    free(b.e_in);
    free(b.e_in8);
    free(b.e_sil);
    free(b.e_sil8);
    free(b.e_all);
    free(b.err);
    return 0;
}
