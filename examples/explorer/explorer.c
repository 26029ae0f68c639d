/* explorer.c - the C side of the course explorer (examples/explorer/).
 *
 * The page (index.html, explorer.js) writes its state as a scene in render's
 * format (examples/scene_file.h) and hands it to ex_render, which parses it
 * with scene_file.h and draws it three times with phong.h, flat, Gouraud and
 * Phong, into 8-bit targets; the page copies their RGBA bytes into canvases.
 * A fourth image is the error of one of them against the analytic image of
 * examples/ground_truth.h (a sphere or a plane), in false colour. ex_probe
 * gives the equation at a pixel, term by term, from phong_shade_terms.
 *
 * The same file builds natively too (no emscripten.h): test.sh compiles it
 * with -Werror and runs it once; the page's pixels are compared there with
 * those of the native render. */
#define PHONG_IMPLEMENTATION
#include "phong.h"
#define PHONG_SCENE_IMPLEMENTATION
#include "scene_file.h"

#include "ground_truth.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#ifdef __EMSCRIPTEN__
#include <emscripten.h>
#define EXPORT EMSCRIPTEN_KEEPALIVE
#else
#define EXPORT
#endif

#define VIEWS       3 /* flat, Gouraud, Phong */
#define ERROR_VIEW  3
#define MAX_LIGHTS  4
#define EX_MAX_SIZE 1024 /* pixels a side: three views of 16 samples stay well in memory */

static const phong_shading view_shading[VIEWS] = {PHONG_SHADING_FLAT, PHONG_SHADING_GOURAUD,
                                                  PHONG_SHADING_PHONG};
static const char *const view_name[VIEWS] = {"flat", "gouraud", "phong"};

/* Everything the page can ask about the last frame. */
static struct {
    phong_scene scene;
    int loaded;
    phong_target view[VIEWS];
    phong_mesh *probe_mesh;    /* per object: the normals phong_draw makes for a mesh without */
    unsigned char *error_rgba; /* the false-colour error image */
    double ms[VIEWS];          /* time of one draw of each view */
    int draws[VIEWS];          /* the draws it is the mean of */
    int has_truth;             /* the scene has an analytic image */
    double *truth;             /* its linear RGB, width * height * 3 */
    double rms, max;           /* error of the chosen view in 8-bit levels */
    char message[512];         /* why the last call failed, or "" */
    char json[8192];           /* ex_probe's answer */
} ex;

static double now_ms(void) {
#ifdef __EMSCRIPTEN__
    return emscripten_get_now();
#else
    return 1e3 * (double)clock() / CLOCKS_PER_SEC;
#endif
}

static void release(void) {
    int i;
    for (i = 0; i < VIEWS; i++)
        phong_target_destroy(&ex.view[i]);
    for (i = 0; ex.probe_mesh && i < ex.scene.object_count; i++)
        phong_mesh_free(&ex.probe_mesh[i]);
    if (ex.loaded)
        phong_scene_free(&ex.scene);
    free(ex.probe_mesh);
    free(ex.error_rgba);
    free(ex.truth);
    ex.probe_mesh = NULL;
    ex.error_rgba = NULL;
    ex.truth = NULL;
    ex.loaded = ex.has_truth = 0;
    ex.rms = ex.max = 0.0;
}

/* Clears t and draws every object of the scene into it with the given shading. */
static phong_error draw_objects(phong_target *t, phong_shading shading) {
    const phong_scene *s = &ex.scene;
    phong_error e = PHONG_OK;
    int i;
    phong_target_clear(t, s->background, 1.0f);
    for (i = 0; i < s->object_count && e == PHONG_OK; i++) {
        phong_render r = s->render;
        r.model = s->objects[i].model;
        r.shading = shading; /* the view's, whatever the scene says */
        e = phong_draw(t, &s->objects[i].mesh, &s->objects[i].material, &s->lighting, &r, NULL);
    }
    return e == PHONG_OK ? phong_target_resolve(t) : e;
}

/* View v into its target, timed: the browser's clock (performance.now)
 * ticks in 0.1 ms or coarser, so a small scene is drawn again until the
 * draws fill EX_TIMED_MS (at most EX_MAX_DRAWS of them) and ex.ms[v] is
 * their mean: clear, draws and resolve, not the target's allocation. */
#define EX_TIMED_MS  10.0
#define EX_MAX_DRAWS 1000
static phong_error draw_view(int v) {
    const phong_scene *s = &ex.scene;
    phong_target *t = &ex.view[v];
    phong_error e = phong_target_create_samples(
        t, s->width, s->height, PHONG_BUFFER_RGB | PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH,
        s->samples); /* rgb: the linear values the error view and the probe compare */
    double t0, spent;
    int n = 0;
    if (e != PHONG_OK)
        return e;
    t->srgb = s->srgb;
    t0 = now_ms();
    do {
        e = draw_objects(t, view_shading[v]);
        n++;
        spent = now_ms() - t0;
    } while (e == PHONG_OK && spent < EX_TIMED_MS && n < EX_MAX_DRAWS);
    ex.ms[v] = spent / n;
    ex.draws[v] = n;
    return e;
}

/* The analytic scene of ground_truth.h, when there is one: a single unit
 * sphere (any uniform scale), plane or torus (scaled and moved, not
 * turned), under either viewer and specular model, one- or two-sided.
 * Returns 0 otherwise. */
static int analytic_scene(gt_scene *g) {
    const phong_scene *s = &ex.scene;
    const phong_scene_object *o = &s->objects[0];
    static gt_light lights[MAX_LIGHTS];
    double proj[16], view[16];
    int j;
    if (s->object_count != 1 || s->light_count > MAX_LIGHTS)
        return 0;
    memset(g, 0, sizeof *g);
    if (o->shape == PHONG_SCENE_SPHERE) {
        phong_vec3 c = phong_mat4_point(o->model, phong_v3(0, 0, 0));
        gt_from_v3(c, g->spheres[0].center);
        g->spheres[0].radius = phong_length(phong_mat4_direction(o->model, phong_v3(1, 0, 0)));
        g->spheres[0].mat = gt_material_from_phong(&o->material);
        g->sphere_count = 1;
    } else if (o->shape == PHONG_SCENE_PLANE) {
        gt_from_v3(phong_mat4_point(o->model, phong_v3(0, 0, 0)), g->rects[0].origin);
        gt_from_v3(phong_mat4_direction(o->model, phong_v3(1, 0, 0)), g->rects[0].u);
        gt_from_v3(phong_mat4_direction(o->model, phong_v3(0, 1, 0)), g->rects[0].v);
        g->rects[0].mat = gt_material_from_phong(&o->material);
        g->rect_count = 1;
    } else if (o->shape == PHONG_SCENE_TORUS) { /* a uniform scale and a move, no turn */
        const float sc = phong_length(phong_mat4_direction(o->model, phong_v3(1, 0, 0)));
        const phong_vec3 up = phong_mat4_direction(o->model, phong_v3(0, 1, 0));
        if (!(fabsf(up.x) <= 1e-6f * sc && fabsf(up.z) <= 1e-6f * sc && up.y > 0.0f))
            return 0;
        gt_from_v3(phong_mat4_point(o->model, phong_v3(0, 0, 0)), g->tori[0].center);
        g->tori[0].major = (double)o->major * sc;
        g->tori[0].minor = (double)o->minor * sc;
        g->tori[0].mat = gt_material_from_phong(&o->material);
        g->torus_count = 1;
    } else {
        return 0;
    }
    for (j = 0; j < s->light_count; j++)
        lights[j] = gt_light_from_phong(&s->lights[j]);
    gt_from_v3(s->lighting.ambient, g->env.ambient);
    gt_from_v3(s->eye, g->env.eye);
    g->env.infinite = s->lighting.viewer == PHONG_VIEWER_INFINITE;
    gt_from_v3(s->lighting.view_direction, g->env.view_dir);
    g->env.blinn = s->lighting.specular == PHONG_SPECULAR_BLINN;
    g->env.two_sided = s->lighting.two_sided;
    g->env.lights = lights;
    g->env.light_count = s->light_count;
    g->width = s->width;
    g->height = s->height;
    gt_from_v3(s->background, g->background);
    gt_mat4_from_phong(s->render.projection, proj);
    gt_mat4_from_phong(s->render.view, view);
    return gt_set_camera(g, proj, view);
}

/* False colour for an error of e levels: black at 0, then blue, magenta,
 * orange, up to white at 16 levels and above. */
static void false_colour(double e, unsigned char *px) {
    static const double ramp[5][3] = {
        {0, 0, 0}, {30, 60, 200}, {200, 40, 160}, {250, 160, 30}, {255, 255, 255}};
    double t = (e > 16.0 ? 16.0 : e) / 4.0;
    int i = (int)t, k;
    if (i > 3)
        i = 3;
    for (k = 0; k < 3; k++)
        px[k] = (unsigned char)(ramp[i][k] + (ramp[i + 1][k] - ramp[i][k]) * (t - i) + 0.5);
    px[3] = 255;
}

/* The truth (pixel centres; area averages where an edge may cross a pixel
 * when the view is multisampled, as its resolve is a box filter). */
static void make_truth(void) {
    gt_scene g;
    int *ids;
    size_t n = (size_t)ex.scene.width * (size_t)ex.scene.height;
    if (!analytic_scene(&g))
        return;
    ex.truth = (double *)malloc(n * 3 * sizeof(double));
    ids = (int *)malloc(n * sizeof(int));
    if (ex.truth && ids) {
        gt_render(&g, ex.truth, ids);
        if (ex.scene.samples > 1)
            gt_render_edges(&g, ids, 4, ex.truth);
        ex.has_truth = 1;
    }
    free(ids);
}

/* The error image of view v against the truth: per pixel the largest of the
 * three channels' differences in linear 8-bit levels (the view's float
 * colour, whatever its rgba8 encodes); RMS and max over all pixels. */
static void make_error(int v) {
    const phong_target *t = &ex.view[v];
    size_t i, n = (size_t)t->width * (size_t)t->height;
    double sum = 0.0;
    int k;
    ex.rms = ex.max = 0.0;
    if (!ex.has_truth)
        return;
    for (i = 0; i < n; i++) {
        double e = 0.0;
        for (k = 0; k < 3; k++) {
            double d = fabs((double)gt_to8(t->rgb[3 * i + k]) - gt_to8(ex.truth[3 * i + k]));
            e = d > e ? d : e;
        }
        sum += e * e;
        ex.max = e > ex.max ? e : ex.max;
        false_colour(e, &ex.error_rgba[4 * i]);
    }
    ex.rms = sqrt(sum / (double)n);
}

/* The probe casts against the normals the Gouraud and Phong views were lit
 * with: a mesh without them gets the mean-rule normals phong_draw makes. */
static phong_error make_probe_meshes(void) {
    int i;
    phong_error e = PHONG_OK;
    ex.probe_mesh = (phong_mesh *)calloc((size_t)ex.scene.object_count + 1, sizeof(phong_mesh));
    if (!ex.probe_mesh)
        return PHONG_ERROR_OUT_OF_MEMORY;
    for (i = 0; i < ex.scene.object_count && e == PHONG_OK; i++)
        if (!ex.scene.objects[i].mesh.normals)
            e = phong_mesh_normals(&ex.scene.objects[i].mesh, &ex.probe_mesh[i], PHONG_NORMALS_MEAN,
                                   0.0f);
    return e;
}

/* Parses and draws a scene (NUL-terminated text); 0 on success, else the
 * reason is in ex_message(). error_view: which view (0..2) the error image
 * is of. Meshes are read from /scenes (the shipped OBJ files). */
EXPORT int ex_render(const char *text, int error_view) {
    phong_scene_options opt;
    phong_scene_error err;
    phong_error e;
    int v;
    release();
    ex.message[0] = '\0';
    memset(&opt, 0, sizeof opt);
    opt.base_dir = "/scenes";
    opt.load_mesh = phong_scene_obj_loader;
    e = phong_scene_parse(text, strlen(text), "explorer.scene", &opt, &ex.scene, &err);
    if (e != PHONG_OK) {
        snprintf(ex.message, sizeof ex.message, "line %d: %s", err.line, err.message);
        return 1;
    }
    ex.loaded = 1;
    if (ex.scene.width > EX_MAX_SIZE || ex.scene.height > EX_MAX_SIZE) {
        snprintf(ex.message, sizeof ex.message, "the page draws at most %d x %d pixels",
                 EX_MAX_SIZE, EX_MAX_SIZE);
        release(); /* nothing half-made for ex_probe to read */
        return 1;
    }
    for (v = 0; v < VIEWS; v++) {
        e = draw_view(v);
        if (e != PHONG_OK) {
            snprintf(ex.message, sizeof ex.message, "%s view: %s", view_name[v],
                     phong_error_string(e));
            release();
            return 1;
        }
    }
    ex.error_rgba = (unsigned char *)calloc((size_t)ex.scene.width * (size_t)ex.scene.height, 4);
    if (!ex.error_rgba || make_probe_meshes() != PHONG_OK) {
        snprintf(ex.message, sizeof ex.message, "out of memory");
        release();
        return 1;
    }
    make_truth();
    make_error(error_view >= 0 && error_view < VIEWS ? error_view : 2);
    return 0;
}

EXPORT const char *ex_message(void) {
    return ex.message;
}
EXPORT int ex_width(void) {
    return ex.loaded ? ex.scene.width : 0;
}
EXPORT int ex_height(void) {
    return ex.loaded ? ex.scene.height : 0;
}
EXPORT double ex_ms(int v) {
    return v >= 0 && v < VIEWS ? ex.ms[v] : 0.0;
}

/* How many draws ex_ms(v) is the mean of. */
EXPORT int ex_draws(int v) {
    return v >= 0 && v < VIEWS ? ex.draws[v] : 0;
}

/* The span kernels' instruction set: "simd128" in a page built with
 * -msimd128, else "c". */
EXPORT const char *ex_isa(void) {
    return phong_isa();
}
EXPORT int ex_has_truth(void) {
    return ex.has_truth;
}
EXPORT double ex_rms(void) {
    return ex.rms;
}
EXPORT double ex_max(void) {
    return ex.max;
}

/* RGBA bytes of view 0..2, or of the error image (3). */
EXPORT const unsigned char *ex_pixels(int v) {
    if (v == ERROR_VIEW)
        return ex.error_rgba;
    return v >= 0 && v < VIEWS ? ex.view[v].rgba8 : NULL;
}

/* ---- the equation at a pixel ---------------------------------------------------- */

/* The nearest hit of the ray o + t d on the scene's triangles (world space,
 * double), with the normal interpolated as Phong shading does (barycentric
 * in 3D is perspective-correct on screen). Returns the object or -1. */
static int cast(const double o[3], const double d[3], phong_vec3 *p, phong_vec3 *n) {
    int i, best = -1;
    double tbest = 1e300;
    for (i = 0; i < ex.scene.object_count; i++) {
        const phong_scene_object *ob = &ex.scene.objects[i];
        const phong_mesh *me = ex.probe_mesh[i].normals ? &ex.probe_mesh[i] : &ob->mesh;
        phong_mat4 inv, nm = ob->model;
        int f, k;
        if (phong_mat4_inverse(ob->model, &inv))
            nm = phong_mat4_transpose(inv); /* normals by the inverse transpose */
        for (f = 0; f < me->triangle_count; f++) {
            double a[3][3], e1[3], e2[3], q[3], s[3], r[3], det, u, w, t;
            for (k = 0; k < 3; k++)
                gt_from_v3(phong_mat4_point(ob->model, me->positions[me->indices[3 * f + k]]),
                           a[k]);
            for (k = 0; k < 3; k++) {
                e1[k] = a[1][k] - a[0][k];
                e2[k] = a[2][k] - a[0][k];
                s[k] = o[k] - a[0][k];
            }
            gt_cross(d, e2, q);
            det = gt_dot(e1, q);
            if (fabs(det) < 1e-300)
                continue;
            u = gt_dot(s, q) / det;
            gt_cross(s, e1, r);
            w = gt_dot(d, r) / det;
            t = gt_dot(e2, r) / det;
            if (u < 0 || w < 0 || u + w > 1 || t <= 0 || t >= tbest)
                continue;
            tbest = t;
            best = i;
            *p = phong_v3((float)(o[0] + t * d[0]), (float)(o[1] + t * d[1]),
                          (float)(o[2] + t * d[2]));
            if (me->normals) {
                const unsigned *ix = &me->indices[3 * f];
                phong_vec3 m = phong_add(phong_scale(me->normals[ix[0]], (float)(1 - u - w)),
                                         phong_add(phong_scale(me->normals[ix[1]], (float)u),
                                                   phong_scale(me->normals[ix[2]], (float)w)));
                *n = phong_normalize(phong_mat4_direction(nm, m));
            } else {
                double c[3];
                gt_cross(e1, e2, c);
                *n = phong_normalize(phong_v3((float)c[0], (float)c[1], (float)c[2]));
            }
        }
    }
    return best;
}

static size_t put(size_t at, const char *fmt, ...) {
    va_list ap;
    int k;
    if (at >= sizeof ex.json)
        return at;
    va_start(ap, fmt);
    k = vsnprintf(ex.json + at, sizeof ex.json - at, fmt, ap);
    va_end(ap);
    return k < 0 ? at : at + (size_t)k;
}

/* A linear value as the views' 8-bit bytes hold it: sRGB-encoded unless the
 * scene says srgb off. */
static int shown8(double c) {
    c = c > 0.0 ? (c < 1.0 ? c : 1.0) : 0.0;
    if (ex.scene.srgb)
        c = c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
    return (int)(c * 255.0 + 0.5);
}

static size_t put_v3(size_t at, const char *name, phong_vec3 v) {
    return put(at, "\"%s\":[%.9g,%.9g,%.9g],", name, v.x, v.y, v.z);
}

/* One light's terms; a directional light's distance is infinite (null). */
static size_t put_light(size_t at, const phong_light_terms *t, int directional) {
    at = put(at, "{");
    if (directional)
        at = put(at, "\"directional\":true,");
    at = put_v3(at, "l", t->l);
    at = put(at, "\"distance\":%.9g,\"beam\":%.9g,\"attenuation\":%.9g,", t->distance, t->beam,
             t->attenuation);
    at = put_v3(at, "incident", t->incident);
    at = put(at, "\"nl\":%.9g,\"rv\":%.9g,\"spec\":%.9g,", t->nl, t->rv, t->spec);
    at = put_v3(at, "diffuse", t->diffuse);
    at = put_v3(at, "specular", t->specular);
    at = put_v3(at, "sum", t->sum);
    return put(at - 1, "},"); /* over the last comma */
}

/* JSON of the equation at pixel (x, y): the hit point, n, v, the ambient
 * term, each light's terms, the sum, and the pixel in each view (and in the
 * analytic image). {"hit":false,...} on the background. */
EXPORT const char *ex_probe(int x, int y) {
    const phong_scene *s = &ex.scene;
    phong_light_terms lt[MAX_LIGHTS];
    phong_terms t;
    phong_vec3 p, n;
    gt_scene g;
    double o[3], d[3];
    size_t at, i;
    int ob, j, v;
    if (!ex.loaded || x < 0 || y < 0 || x >= s->width || y >= s->height)
        return "{\"hit\":false}";
    memset(&g, 0, sizeof g);
    g.width = s->width;
    g.height = s->height;
    {
        double proj[16], view[16];
        gt_mat4_from_phong(s->render.projection, proj);
        gt_mat4_from_phong(s->render.view, view);
        gt_set_camera(&g, proj, view);
    }
    gt_pixel_ray(&g, x + 0.5, y + 0.5, o, d);
    ob = cast(o, d, &p, &n);
    i = (size_t)y * (size_t)s->width + (size_t)x;
    /* pixel: linear 8-bit levels, the equation's numbers; shown: as the views show them */
    at = put(0, "{\"x\":%d,\"y\":%d,\"pixel\":{", x, y);
    for (v = 0; v < VIEWS; v++) {
        const float *c = &ex.view[v].rgb[3 * i];
        at = put(at, "\"%s\":[%d,%d,%d],", view_name[v], gt_to8(c[0]), gt_to8(c[1]), gt_to8(c[2]));
    }
    if (ex.has_truth)
        at = put(at, "\"truth\":[%d,%d,%d],", gt_to8(ex.truth[3 * i]), gt_to8(ex.truth[3 * i + 1]),
                 gt_to8(ex.truth[3 * i + 2]));
    at = put(at - 1, "},\"shown\":{");
    for (v = 0; v < VIEWS; v++) {
        const unsigned char *px = &ex.view[v].rgba8[4 * i];
        at = put(at, "\"%s\":[%d,%d,%d],", view_name[v], px[0], px[1], px[2]);
    }
    if (ex.has_truth)
        at = put(at, "\"truth\":[%d,%d,%d],", shown8(ex.truth[3 * i]), shown8(ex.truth[3 * i + 1]),
                 shown8(ex.truth[3 * i + 2]));
    at = put(at - 1, "},");
    if (ob < 0)
        return put(at, "\"hit\":false}"), ex.json;
    phong_shade_terms(&s->lighting, &s->objects[ob].material, p, n, &t, lt, MAX_LIGHTS);
    at = put(at, "\"hit\":true,");
    at = put_v3(at, "p", p);
    at = put_v3(at, "n", t.n);
    at = put_v3(at, "v", t.v);
    at = put_v3(at, "ambient", t.ambient);
    at = put(at, "\"lights\":[");
    for (j = 0; j < t.light_count; j++)
        at = put_light(at, &lt[j], s->lighting.lights[j].type == PHONG_LIGHT_DIRECTIONAL);
    if (t.light_count > 0)
        at--;
    at = put(at, "],");
    at = put_v3(at, "color", t.color);
    at = put(at, "\"color8\":[%d,%d,%d]}", gt_to8(t.color.x), gt_to8(t.color.y), gt_to8(t.color.z));
    return at < sizeof ex.json ? ex.json : "{\"hit\":false}";
}

#ifndef __EMSCRIPTEN__
/* Natively: explorer SCENE_TEXT_FILE prints the size and a probe of the
 * centre pixel, so the CI's warning builds compile and run this file. */
int main(int argc, char **argv) {
    static char text[1 << 16];
    size_t len;
    FILE *f;
    if (argc != 2 || !(f = fopen(argv[1], "rb")))
        return 2;
    len = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[len] = '\0';
    if (ex_render(text, 2) != 0) {
        fprintf(stderr, "explorer: %s\n", ex_message());
        return 1;
    }
    printf("%dx%d rms %.3f max %.0f\n%s\n", ex_width(), ex_height(), ex_rms(), ex_max(),
           ex_probe(ex_width() / 2, ex_height() / 2));
    release();
    return 0;
}
#endif
