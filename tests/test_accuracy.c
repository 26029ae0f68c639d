/* test_accuracy.c - the accuracy of rendered images against the exact image
 * (ground_truth.h).
 *
 * The scene: one plastic sphere (m = 40, the course's tight highlight) in a
 * 96x96 target, lit by a directional light and a positional light with EQ 11
 * attenuation (a local viewer). It is rendered with sphere segments s = 8,
 * 16, 32, 64 (rings s/2) and compared, pixel by pixel, with the ray-cast
 * exact image; only interior pixels count (see gt_classify: the silhouette is
 * where coverage must differ, an inscribed polygon is not the disc).
 *
 * What must hold on any machine (no timing):
 *   - Gouraud's and Phong's interior error falls as the tessellation rises,
 *     Phong's by at least 2.5x at every doubling (O(h^2));
 *   - Phong's is below Gouraud's at every tessellation (a highlight a few
 *     facets wide is lost between the vertices by Gouraud);
 *   - flat shading stalls at the facet scale: its error is O(h) (the facet
 *     normal is off by half a facet angle), Phong's O(h^2) (linear
 *     interpolation of a smooth normal field), so flat's observed order is
 *     about 1 and Phong's about 2, and the ratio flat / Phong grows like 1/h;
 *   - the double ground-truth equation agrees with phong_shade to 1e-5;
 *   - the truth's area averages (gt_render_edges), on a disc under an
 *     orthographic camera, match the disc's exact pixel coverage, and two
 *     refinement depths agree (the check error_vs_time reports).
 * The thresholds are explained where they are asserted. */
#include "test_util.h"

#include "ground_truth.h"

#define W 96

#define H 96

#define NLEV 4

static const int levels[NLEV] = {8, 16, 32, 64};

typedef struct fixture {
    phong_light lights[2];
    gt_light gt_lights[2];
    phong_lighting env;
    phong_material mat;
    phong_mat4 view, projection;
    gt_scene gt;
    double truth[W * H * 3];
    int truth_id[W * H], ids[W * H];
    unsigned char cls[W * H];
    double e[W * H];
} fixture;

static void fixture_init(fixture *f) {
    phong_vec3 eye = phong_v3(0.0f, 0.6f, 3.6f);
    double p[16], v[16];
    int i;
    memset(f, 0, sizeof *f);
    f->mat = phong_material_plastic();
    f->lights[0] =
        phong_light_directional(phong_v3(-0.6f, 0.8f, 1.0f), phong_v3(1.0f, 1.0f, 1.0f), 0.8f);
    f->lights[1] = phong_light_attenuated_quadratic(phong_v3(2.0f, 2.0f, 3.0f), 1.0f, 0.05f, 0.02f,
                                                    phong_v3(1.0f, 0.9f, 0.8f), 0.6f);
    f->env.ambient = phong_v3(0.2f, 0.2f, 0.2f);
    f->env.lights = f->lights;
    f->env.light_count = 2;
    f->env.viewer = PHONG_VIEWER_LOCAL;
    f->env.eye = eye;
    f->view = phong_mat4_look_at(eye, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 1.0f, 0.0f));
    f->projection = phong_mat4_perspective(0.75f, 1.0f, 0.5f, 20.0f);

    f->gt.width = W;
    f->gt.height = H;
    for (i = 0; i < 2; i++)
        f->gt_lights[i] = gt_light_from_phong(&f->lights[i]);
    gt_from_v3(f->env.ambient, f->gt.env.ambient);
    f->gt.env.lights = f->gt_lights;
    f->gt.env.light_count = 2;
    gt_from_v3(eye, f->gt.env.eye);
    f->gt.sphere_count = 1;
    f->gt.spheres[0].radius = 1.0;
    f->gt.spheres[0].mat = gt_material_from_phong(&f->mat);
    gt_mat4_from_phong(f->projection, p);
    gt_mat4_from_phong(f->view, v);
    assert_true(gt_set_camera(&f->gt, p, v));
    gt_render(&f->gt, f->truth, f->truth_id);
}

/* Interior RMS and max error of one render against the truth. */
static gt_stats interior_error(fixture *f, phong_shading shading, int seg) {
    phong_target t;
    phong_mesh sphere;
    phong_render r;
    size_t i, n = 0;
    assert_int_equal(phong_target_create(&t, W, H, PHONG_BUFFER_RGB | PHONG_BUFFER_DEPTH),
                     PHONG_OK);
    assert_int_equal(phong_mesh_sphere(&sphere, seg, seg / 2), PHONG_OK);
    memset(&r, 0, sizeof r);
    r.view = f->view;
    r.projection = f->projection;
    r.shading = shading;
    phong_target_clear(&t, phong_v3(0.0f, 0.0f, 0.0f), 1.0f);
    assert_int_equal(phong_draw(&t, &sphere, &f->mat, &f->env, &r, NULL), PHONG_OK);
    for (i = 0; i < (size_t)(W * H); i++)
        f->ids[i] = t.depth[i] < 1.0f ? 0 : GT_NONE;
    gt_classify(f->truth_id, f->ids, W, H, f->cls);
    for (i = 0; i < (size_t)(W * H); i++)
        if (f->cls[i] == GT_CLASS_INTERIOR) {
            double e = 0.0;
            int k;
            for (k = 0; k < 3; k++) {
                double d = fabs((double)t.rgb[3 * i + (size_t)k] - f->truth[3 * i + (size_t)k]);
                e = d > e ? d : e;
            }
            f->e[n++] = e;
        }
    phong_mesh_free(&sphere);
    phong_target_destroy(&t);
    /* the sphere covers ~ 2800 pixels of which ~ 2500 are interior */
    assert_true(n > 2000);
    return gt_error_stats(f->e, n);
}

static int setup(void **state) {
    fixture *f = (fixture *)malloc(sizeof(fixture));
    if (!f)
        return -1;
    fixture_init(f);
    *state = f;
    return 0;
}

static int teardown(void **state) {
    free(*state);
    return 0;
}

/* Observed order with respect to the edge length h ~ 1/s (triangles ~ s^2). */
static double order(double e_coarse, double e_fine, int s_coarse, int s_fine) {
    return log(e_coarse / e_fine) / log((double)s_fine / (double)s_coarse);
}

/* ---- the truth itself -------------------------------------------------------------- */

static double uniform(unsigned *st) {
    *st = *st * 1664525u + 1013904223u;
    return (double)(*st >> 8) / 16777216.0;
}

/* gt_shade (double) against phong_shade (float) at the same float point,
 * normal and lights, for every light type and the three presets, under the
 * reflection vector and Blinn's, a local and an infinite viewer, one- and
 * two-sided (points on the flip's edge skipped too). Both see the
 * same float inputs, so the difference is the float arithmetic alone: a few
 * ulps of values below ~2, and at most m ulps more through x^m (m = 40:
 * 40 * 2^-24 * 0.4 = 1e-6), well under 1e-5. Points where the equation jumps
 * (on the cone's edge, or n.l = 0 with a highlight behind it) are skipped:
 * there a last-bit difference may legitimately pick the other side. */
static void test_truth_matches_phong_shade(void **state) {
    phong_light L[6];
    gt_light G[6];
    phong_lighting env;
    gt_lighting genv;
    phong_material mats[4];
    unsigned st = 7u;
    int i, j, k, checked = 0;
    (void)state;
    L[0] = phong_light_directional(phong_v3(0.3f, 1.0f, 0.5f), phong_v3(1.0f, 0.9f, 0.8f), 0.7f);
    L[1] = phong_light_positional(phong_v3(2.0f, 3.0f, 1.0f), phong_v3(0.8f, 0.8f, 1.0f), 0.6f);
    L[2] = phong_light_spot(phong_v3(-1.0f, 4.0f, 2.0f), phong_v3(0.2f, -1.0f, -0.4f), 5.0f,
                            phong_v3(1.0f, 1.0f, 1.0f), 0.9f);
    L[3] = phong_light_cone(phong_v3(0.0f, 0.0f, 5.0f), phong_v3(0.0f, 0.0f, -1.0f), 0.5f,
                            phong_v3(1.0f, 0.5f, 0.2f), 0.5f);
    L[4] =
        phong_light_attenuated(phong_v3(3.0f, -1.0f, 2.0f), 2.5f, phong_v3(0.4f, 1.0f, 0.4f), 1.2f);
    L[5] = phong_light_attenuated_quadratic(phong_v3(-3.0f, 1.0f, -2.0f), 0.5f, 0.2f, 0.05f,
                                            phong_v3(1.0f, 1.0f, 1.0f), 1.0f);
    L[5].beam = PHONG_BEAM_SPOT | PHONG_BEAM_CONE; /* everything composed on one light */
    L[5].axis = phong_v3(1.0f, -0.2f, 0.6f);
    L[5].spot_exponent = 2.0f;
    L[5].cone_angle = 1.0f;
    mats[0] = phong_material_copper();
    mats[1] = phong_material_plastic();
    mats[2] = phong_material_pottery();
    mats[3] = phong_material_make(phong_v3(0.3f, 0.6f, 0.9f), phong_v3(0.5f, 0.5f, 0.5f), 0.0f);
    memset(&env, 0, sizeof env);
    memset(&genv, 0, sizeof genv);
    env.ambient = phong_v3(0.2f, 0.25f, 0.3f);
    env.lights = L;
    env.light_count = 6;
    env.viewer = PHONG_VIEWER_LOCAL;
    env.eye = phong_v3(0.5f, 1.0f, 6.0f);
    for (j = 0; j < 6; j++)
        G[j] = gt_light_from_phong(&L[j]);
    gt_from_v3(env.ambient, genv.ambient);
    genv.lights = G;
    genv.light_count = 6;
    gt_from_v3(env.eye, genv.eye);
    env.view_direction = phong_v3(0.3f, 0.5f, 1.0f);
    gt_from_v3(env.view_direction, genv.view_dir);
    for (i = 0; i < 5 * 4000; i++) {
        const phong_material *pm = &mats[i % 4];
        const int mode = i / 4000; /* reflect, Blinn, infinite, infinite Blinn, two-sided */
        gt_material gm = gt_material_from_phong(pm);
        phong_vec3 pf, nf, cf;
        double p[3], n[3], c[3], nn[3], v[3];
        int skip = 0;
        pf = phong_v3((float)(4.0 * uniform(&st) - 2.0), (float)(4.0 * uniform(&st) - 2.0),
                      (float)(4.0 * uniform(&st) - 2.0));
        nf = phong_v3((float)(2.0 * uniform(&st) - 1.0), (float)(2.0 * uniform(&st) - 1.0),
                      (float)(2.0 * uniform(&st) - 1.0));
        gt_from_v3(pf, p);
        gt_from_v3(nf, n);
        gt_normalize(n, nn);
        if (gt_dot(nn, nn) == 0.0)
            continue;
        env.specular = mode == 1 || mode == 3 ? PHONG_SPECULAR_BLINN : PHONG_SPECULAR_REFLECT;
        env.viewer = mode == 2 || mode == 3 ? PHONG_VIEWER_INFINITE : PHONG_VIEWER_LOCAL;
        env.two_sided = mode == 4;
        genv.blinn = env.specular == PHONG_SPECULAR_BLINN;
        genv.infinite = env.viewer == PHONG_VIEWER_INFINITE;
        genv.two_sided = env.two_sided;
        for (k = 0; k < 3; k++)
            v[k] = genv.eye[k] - p[k];
        gt_normalize(v, v);
        if (mode == 4 && fabs(gt_dot(nn, v)) < 1e-5)
            continue; /* two-sided: on the edge of the flip */
        if (genv.infinite)
            gt_normalize(genv.view_dir, v);
        for (j = 0; j < 6; j++) {
            double l[3], ij[3], ax[3];
            gt_light lj = G[j];
            lj.beam &= ~GT_BEAM_CONE; /* direction without the cut-off */
            if (!gt_incident(&lj, p, l, ij))
                continue;
            if (fabs(gt_dot(nn, l)) < 1e-5)
                skip = 1;
            if (G[j].beam & GT_BEAM_CONE) {
                gt_normalize(G[j].axis, ax);
                if (fabs(-gt_dot(l, ax) - cos(G[j].cone_angle)) < 1e-5)
                    skip = 1;
            }
        }
        if (skip)
            continue;
        cf = phong_shade(&env, pm, pf, nf);
        gt_shade(&genv, &gm, p, n, c);
        assert_close(cf.x, c[0], 1e-5);
        assert_close(cf.y, c[1], 1e-5);
        assert_close(cf.z, c[2], 1e-5);
        checked++;
    }
    assert_true(checked > 5 * 3800);
}

/* A known pixel of the exact image: the ray through the image centre hits
 * the unit sphere at the point nearest the camera, with the outward normal. */
static void test_truth_centre_ray(void **state) {
    fixture *f = (fixture *)*state;
    double o[3], d[3], p[3], n[3], want[3];
    const gt_material *m = NULL;
    int id, k;
    gt_pixel_ray(&f->gt, W / 2.0, H / 2.0, o, d);
    id = gt_trace(&f->gt, o, d, p, n, &m);
    assert_int_equal(id, 0);
    /* the centre ray aims at the origin: p = eye / |eye| */
    for (k = 0; k < 3; k++)
        want[k] = f->gt.env.eye[k] / sqrt(gt_dot(f->gt.env.eye, f->gt.env.eye));
    for (k = 0; k < 3; k++) {
        assert_close(p[k], want[k], 1e-6);
        assert_close(n[k], want[k], 1e-6);
    }
    assert_int_equal(f->truth_id[0], GT_NONE); /* a corner sees the background */
}

/* ---- the truth's area averages ------------------------------------------------------- */

/* G(x) = integral from 0 to x of sqrt(r^2 - t^2) dt, x clamped to [-r, r]. */
static double half_chord_integral(double r, double x) {
    x = x < -r ? -r : x > r ? r : x;
    return 0.5 * (x * sqrt(r * r - x * x) + r * r * asin(x / r));
}

/* Area of the disc of radius r at the origin below and left of (a, b): the
 * integral over x <= a of the chord's part under y = b, which is
 * clamp(b + s, 0, 2 s) with s = sqrt(r^2 - x^2); b + s where |x| < c =
 * sqrt(r^2 - b^2), and beyond c the whole chord (b >= 0) or nothing. */
static double disc_below_left(double r, double a, double b) {
    double c, lo, hi, area = 0.0;
    a = a > r ? r : a;
    if (a <= -r || b <= -r)
        return 0.0;
    if (b >= r)
        return 2.0 * (half_chord_integral(r, a) - half_chord_integral(r, -r));
    c = sqrt(r * r - b * b);
    lo = -c;
    hi = a < c ? a : c;
    if (lo < hi)
        area += b * (hi - lo) + half_chord_integral(r, hi) - half_chord_integral(r, lo);
    if (b > 0.0) {
        area += 2.0 * (half_chord_integral(r, a < -c ? a : -c) - half_chord_integral(r, -r));
        if (a > c)
            area += 2.0 * (half_chord_integral(r, a) - half_chord_integral(r, c));
    }
    return area;
}

/* The exact share of pixel (x, y) covered by the disc at (cx, cy), radius r
 * (inclusion-exclusion of the four corner regions). */
static double disc_pixel_area(double cx, double cy, double r, int x, int y) {
    double x0 = x - cx, y0 = y - cy, x1 = x0 + 1.0, y1 = y0 + 1.0;
    return disc_below_left(r, x1, y1) - disc_below_left(r, x0, y1) - disc_below_left(r, x1, y0) +
           disc_below_left(r, x0, y0);
}

#define DISC_R 24.0 /* pixels: the unit sphere under an ortho view 4 units tall, 96 pixels */

#define DISC_CX 0.1234567

#define DISC_CY -0.0765432

/* A unit sphere at (DISC_CX, DISC_CY, 0) in exactly one colour, 1 (ka = 1,
 * ambient 1, nothing else), on a black background, seen by an orthographic
 * camera from +z: its image is the disc of radius 24 pixels at screen
 * (48 + 24 DISC_CX, 48 - 24 DISC_CY), and a pixel's area average is the
 * disc's share of the pixel. Every matrix entry is exact in binary. */
static void disc_scene(gt_scene *g) {
    double proj[16], view[16];
    memset(g, 0, sizeof *g);
    memset(proj, 0, sizeof proj);
    memset(view, 0, sizeof view);
    proj[0] = proj[5] = 0.5; /* ortho l = b = -2, r = t = 2 */
    proj[10] = -0.25;        /* near 1, far 9 */
    proj[14] = -1.25;
    proj[15] = 1.0;
    view[0] = view[5] = view[10] = view[15] = 1.0;
    view[14] = -5.0; /* the eye at z = 5, looking down -z */
    g->width = W;
    g->height = H;
    g->sphere_count = 1;
    g->spheres[0].center[0] = DISC_CX;
    g->spheres[0].center[1] = DISC_CY;
    g->spheres[0].radius = 1.0;
    g->spheres[0].mat.cd[0] = g->spheres[0].mat.cd[1] = g->spheres[0].mat.cd[2] = 1.0;
    g->spheres[0].mat.ka = 1.0;
    g->env.ambient[0] = g->env.ambient[1] = g->env.ambient[2] = 1.0;
    g->env.eye[2] = 5.0;
    assert_true(gt_set_camera(g, proj, view));
}

/* The area-averaged truth (gt_render_edges) against the exact disc coverage,
 * on every pixel, at cells of 1/256 and 1/512 pixel (depth 8 and 9).
 *
 * What the refinement leaves: an edge crosses at most ~2 * 2^d * sqrt(2)
 * leaf cells of a pixel (724 at d = 8), and the trapezoid rule misjudges
 * the covered share of each by at most 1/2 of its area 4^-d, so no pixel is
 * off by more than ~5.5e-3 (a straight edge; the disc's curvature over a cell
 * of 1/256 px is ~1e-7 px). The errors of the cells are of either sign and
 * largely cancel: observed ~2e-4. Asserted: every pixel within 1e-3 of the
 * exact share at d = 8 and within 5e-4 at d = 9, the two depths within 1e-3 of
 * each other (the difference that error_vs_time reports as the truth's own
 * error), the difference bounding the finer depth's actual error, and the
 * coverage summed over the image within 0.01 px^2 of pi r^2. The centre
 * sample alone (gt_render) is off by up to ~0.5 on the edge. */
static void test_truth_area_average_disc(void **state) {
    static double c8[W * H * 3], c9[W * H * 3];
    static int ids[W * H];
    gt_scene g;
    double cx = 48.0 + 24.0 * DISC_CX, cy = 48.0 - 24.0 * DISC_CY;
    double max8 = 0.0, max9 = 0.0, max_diff = 0.0, max_centre = 0.0, sum = 0.0;
    size_t n8, n9;
    int x, y;
    (void)state;
    disc_scene(&g);
    gt_render(&g, c8, ids);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            double e = fabs(c8[3 * (y * W + x)] - disc_pixel_area(cx, cy, DISC_R, x, y));
            max_centre = e > max_centre ? e : max_centre;
        }
    memcpy(c9, c8, sizeof c8);
    n8 = gt_render_edges(&g, ids, 8, c8);
    n9 = gt_render_edges(&g, ids, 9, c9);
    /* the pixels with centres on both sides of the edge in their 3x3
     * neighbourhood: a ring about 2.5 pixels wide, 2.5 * 2 pi 24 ~ 377 */
    assert_true(n8 == n9 && n8 > 300 && n8 < 450);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            size_t i = 3 * (size_t)(y * W + x);
            double exact = disc_pixel_area(cx, cy, DISC_R, x, y);
            double e8 = fabs(c8[i] - exact), e9 = fabs(c9[i] - exact), d = fabs(c8[i] - c9[i]);
            assert_true(c8[i + 1] == c8[i] && c8[i + 2] == c8[i]); /* grey: one channel */
            max8 = e8 > max8 ? e8 : max8;
            max9 = e9 > max9 ? e9 : max9;
            max_diff = d > max_diff ? d : max_diff;
            sum += c9[i];
        }
    print_message("disc coverage, max error: centre sample %.3g, depth 8 %.3g, depth 9 %.3g; "
                  "depth 8 vs 9 %.3g; area %.6f of %.6f\n",
                  max_centre, max8, max9, max_diff, sum, 3.14159265358979 * DISC_R * DISC_R);
    assert_true(max_centre > 0.3);
    assert_true(max8 < 1e-3);
    assert_true(max9 < 5e-4);
    assert_true(max_diff < 1e-3);
    assert_true(max9 <= max_diff);
    assert_close(sum, 3.14159265358979 * DISC_R * DISC_R, 0.01);
}

/* ---- convergence -------------------------------------------------------------------- */

/* Each doubling of s halves h, so an O(h^2) error drops ~4x and an O(h) one
 * ~2x. Asserted: falling by more than min_step at every step (1: strictly
 * falling), and overall (h / 8 from s = 8 to 64) by at least min_drop. Gouraud gets 4x (an order of
 * 2/3): at these coarse levels it is not yet in its O(h^2) regime (the highlight is narrower than a
 * facet and max(0, n.l) has a kink at the terminator) and shows an order of ~1, i.e. ~8x. Phong
 * gets 16x (order 4/3) against the ~2 (~64x) it shows, and at least 2.5x at each doubling (~4x
 * observed). */
static void assert_falls(fixture *f, phong_shading shading, const char *name, double min_step,
                         double min_drop) {
    double rms[NLEV];
    int i;
    for (i = 0; i < NLEV; i++) {
        rms[i] = interior_error(f, shading, levels[i]).rms;
        if (i > 0 && !(rms[i] * min_step < rms[i - 1])) {
            print_error("%s: interior RMS %g at s = %d, %g at s = %d\n", name, rms[i - 1],
                        levels[i - 1], rms[i], levels[i]);
            fail();
        }
    }
    print_message("%s interior RMS, s = 8 16 32 64: %.3g %.3g %.3g %.3g\n", name, rms[0], rms[1],
                  rms[2], rms[3]);
    if (!(rms[NLEV - 1] < rms[0] / min_drop)) {
        print_error("%s: interior RMS %g at s = %d, only down to %g at s = %d\n", name, rms[0],
                    levels[0], rms[NLEV - 1], levels[NLEV - 1]);
        fail();
    }
}

static void test_gouraud_error_falls(void **state) {
    assert_falls((fixture *)*state, PHONG_SHADING_GOURAUD, "gouraud", 1.0, 4.0);
}

static void test_phong_error_falls(void **state) {
    assert_falls((fixture *)*state, PHONG_SHADING_PHONG, "phong", 2.5, 16.0);
}

/* At equal tessellation Phong's interior error is below Gouraud's, RMS and
 * max: with m = 40 the highlight's width (cos^40 falls to half at 11 degrees)
 * is below the facet angle of s <= 32 (360/s = 11 .. 45 degrees), so Gouraud
 * smears or misses it while Phong evaluates it at every pixel; at s = 64
 * Gouraud's error still carries the n.l kink at the terminator and the
 * curvature of the highlight across a facet. */
static void test_phong_below_gouraud(void **state) {
    fixture *f = (fixture *)*state;
    int i;
    for (i = 0; i < NLEV; i++) {
        gt_stats g = interior_error(f, PHONG_SHADING_GOURAUD, levels[i]);
        gt_stats p = interior_error(f, PHONG_SHADING_PHONG, levels[i]);
        print_message("s = %2d: phong RMS %.3g max %.3g, gouraud RMS %.3g max %.3g\n", levels[i],
                      p.rms, p.max, g.rms, g.max);
        if (!(p.rms < g.rms) || !(p.max < g.max)) {
            print_error("s = %d: phong RMS %g max %g, gouraud RMS %g max %g\n", levels[i], p.rms,
                        p.max, g.rms, g.max);
            fail();
        }
    }
}

/* Flat shading stalls at the facet scale. Theory: flat's error is C_f h (the
 * facet normal differs from the true one by up to half the facet angle),
 * Phong's C_p h^2, so between s = 16 and s = 64 (h / 4) the observed orders
 * should be ~1 and ~2 and the ratio flat / Phong should grow ~4x. Asserted
 * with margins of half an order either way: flat's order below 1.5, Phong's
 * above 1.5 and at least 0.6 above flat's, the ratio growing by more than
 * 2x, and flat's RMS at s = 64 more than 4x Phong's (theory gives
 * C_f / (C_p h) >> 1 once h is small; at s = 16 they are within ~3x). */
static void test_flat_stalls(void **state) {
    fixture *f = (fixture *)*state;
    gt_stats f16 = interior_error(f, PHONG_SHADING_FLAT, 16);
    gt_stats f64 = interior_error(f, PHONG_SHADING_FLAT, 64);
    gt_stats p16 = interior_error(f, PHONG_SHADING_PHONG, 16);
    gt_stats p64 = interior_error(f, PHONG_SHADING_PHONG, 64);
    double of = order(f16.rms, f64.rms, 16, 64), op = order(p16.rms, p64.rms, 16, 64);
    double grow = (f64.rms / p64.rms) / (f16.rms / p16.rms);
    print_message("flat RMS %.3g -> %.3g (order %.2f), phong RMS %.3g -> %.3g (order %.2f), "
                  "ratio grows %.2fx\n",
                  f16.rms, f64.rms, of, p16.rms, p64.rms, op, grow);
    assert_true(of < 1.5);
    assert_true(op > 1.5);
    assert_true(op - of > 0.6);
    assert_true(grow > 2.0);
    assert_true(f64.rms > 4.0 * p64.rms);
}

/* The torus's exact surface (R = 1, r = 0.4, around y): rays whose hits are
 * known by hand. Down onto the top of the tube at x = R: y = r, n = +y;
 * along -x onto the outer equator: x = R + r, n = +x; along -z, the tube's
 * nearest point on the z axis: z = R + r, n = +z; down the axis, through the
 * hole: nothing. */
static void test_truth_torus_rays(void **state) {
    static const double rays[4][6] = {
        {1, 5, 0, 0, -1, 0}, {5, 0, 0, -1, 0, 0}, {0, 0, 5, 0, 0, -1}, {0, 5, 0, 0, -1, 0}};
    static const double hits[4][6] = {
        {1, 0.4, 0, 0, 1, 0}, {1.4, 0, 0, 1, 0, 0}, {0, 0, 1.4, 0, 0, 1}, {0, 0, 0, 0, 0, 0}};
    gt_scene g;
    int k, j;
    (void)state;
    memset(&g, 0, sizeof g);
    g.torus_count = 1;
    g.tori[0].major = 1.0;
    g.tori[0].minor = 0.4;
    for (k = 0; k < 4; k++) {
        double p[3], n[3];
        const gt_material *m = NULL;
        const int id = gt_trace(&g, rays[k], rays[k] + 3, p, n, &m);
        if (k == 3) {
            assert_int_equal(id, GT_NONE);
            continue;
        }
        assert_int_equal(id, 0);
        for (j = 0; j < 3; j++) {
            assert_close(p[j], hits[k][j], 1e-12);
            assert_close(n[j], hits[k][3 + j], 1e-9);
        }
    }
}

/* A torus drawn with Phong shading against its exact image: the interior
 * error falls as the tessellation rises, by more than 2.5x at every doubling
 * of the segments (O(h^2), as the sphere's). */
static void test_torus_phong_error_falls(void **state) {
    fixture *f = (fixture *)*state;
    gt_scene g = f->gt;
    static double truth[W * H * 3];
    static int truth_id[W * H], ids[W * H];
    static unsigned char cls[W * H];
    double rms[3];
    int lev;
    g.sphere_count = 0;
    g.torus_count = 1;
    g.tori[0].major = 1.0;
    g.tori[0].minor = 0.4;
    g.tori[0].mat = gt_material_from_phong(&f->mat);
    gt_render(&g, truth, truth_id);
    for (lev = 0; lev < 3; lev++) {
        const int seg = 32 << lev;
        phong_target t;
        phong_mesh torus;
        phong_render r = phong_render_defaults();
        double sum = 0.0;
        size_t i, n = 0;
        assert_int_equal(phong_target_create(&t, W, H, PHONG_BUFFER_RGB | PHONG_BUFFER_DEPTH),
                         PHONG_OK);
        assert_int_equal(phong_mesh_torus(&torus, 1.0f, 0.4f, seg, seg / 2), PHONG_OK);
        r.view = f->view;
        r.projection = f->projection;
        r.shading = PHONG_SHADING_PHONG;
        phong_target_clear(&t, phong_v3(0.0f, 0.0f, 0.0f), 1.0f);
        assert_int_equal(phong_draw(&t, &torus, &f->mat, &f->env, &r, NULL), PHONG_OK);
        for (i = 0; i < (size_t)(W * H); i++)
            ids[i] = t.depth[i] < 1.0f ? 0 : GT_NONE;
        gt_classify(truth_id, ids, W, H, cls);
        for (i = 0; i < (size_t)(W * H); i++)
            if (cls[i] == GT_CLASS_INTERIOR) {
                double e = 0.0;
                int k;
                for (k = 0; k < 3; k++) {
                    double d = fabs((double)t.rgb[3 * i + (size_t)k] - truth[3 * i + (size_t)k]);
                    e = d > e ? d : e;
                }
                sum += e * e;
                n++;
            }
        assert_true(n > 500);
        rms[lev] = sqrt(sum / (double)n);
        phong_mesh_free(&torus);
        phong_target_destroy(&t);
    }
    print_message("torus Phong interior RMS, s = 32 64 128: %.3g %.3g %.3g\n", rms[0], rms[1],
                  rms[2]);
    assert_true(rms[1] * 2.5 < rms[0] && rms[2] * 2.5 < rms[1]);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_truth_torus_rays),
        cmocka_unit_test_setup_teardown(test_torus_phong_error_falls, setup, teardown),
        cmocka_unit_test(test_truth_matches_phong_shade),
        cmocka_unit_test_setup_teardown(test_truth_centre_ray, setup, teardown),
        cmocka_unit_test(test_truth_area_average_disc),
        cmocka_unit_test_setup_teardown(test_gouraud_error_falls, setup, teardown),
        cmocka_unit_test_setup_teardown(test_phong_error_falls, setup, teardown),
        cmocka_unit_test_setup_teardown(test_phong_below_gouraud, setup, teardown),
        cmocka_unit_test_setup_teardown(test_flat_stalls, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
