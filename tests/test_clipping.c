/* test_clipping.c - clipping: the near plane (with vertices behind the eye),
 * the far plane, and clip coordinates of any finite magnitude: triangles
 * with vertices up to 1e9 off screen, clip-space vertices far outside the
 * guard band, huge ground planes, tiny orthographic views; what is drawn is
 * where it was before the clip, and triangles sharing a clipped edge stay
 * watertight.
 *
 * Near-plane cases are held to an analytic image (Sutherland-Hodgman in
 * double); the others are worked out in the comments or counted.
 *
 * Run one test or a few: test_clipping 'test_*ground*' (a cmocka filter). */
#include "test_draw.h"

/* ---- helpers --------------------------------------------------------------------------------- */

/* Draws mesh with the given render state (depth test off) into a sentinel
 * target; returns the fragments and fills *st. */
static long draw_r(phong_target *t, const phong_mesh *mesh, const scene *sc, phong_render r,
                   phong_stats *st) {
    r.flags |= PHONG_NO_DEPTH_TEST;
    tgt_sentinel(t);
    memset(st, 0, sizeof *st);
    assert_int_equal(phong_draw(t, mesh, &sc->mat, &sc->env, &r, st), PHONG_OK);
    return st->pixels;
}

/* ---- the near plane -------------------------------------------------------------------------- */

/* The analytic image of an eye-space triangle clipped at z = -1: Sutherland-Hodgman in double,
 * then the pixel centres inside the projected convex polygon. Pixels whose centre is within
 * BAND px of the polygon's boundary are not judged: the library snaps vertices to 1/256 px
 * (each moves <= 1/512 px per axis, so an edge by <= sqrt(2)/512 = 0.0028 px) and computes the
 * clipped vertex in float (~1e-5 px here). Everything else must agree exactly, and the depth
 * of every judged pixel must be the NDC depth of the plane point on its ray. */
#define BAND 0.004

static double ray_depth(const double *p0, const double *nrm, double px, double py, int w, int h) {
    /* the ray through (px, py) has eye-space direction (ndc_x, ndc_y, -1) (cot = aspect = 1) */
    double dx = 2.0 * px / w - 1.0, dy = 1.0 - 2.0 * py / h;
    double s =
        (nrm[0] * p0[0] + nrm[1] * p0[1] + nrm[2] * p0[2]) / (nrm[0] * dx + nrm[1] * dy - nrm[2]);
    double ze = -s;
    return 0.5 * (-1.25 * ze - 2.25) / -ze + 0.5;
}

static void check_near_clip(const double tri[3][3], long *judged_out, long *band_out,
                            double *worst_out) {
    const int W = 64, H = 64;
    double poly[4][3], sp[4][2];
    int n = 0, i, x, y;
    long judged = 0, band = 0, covered = 0;
    phong_vec3 pos[3];
    unsigned idx[3] = {0, 1, 2};
    phong_mesh m;
    phong_material mat = mat_solid(1.0f, 1.0f, 1.0f);
    phong_lighting env = env_ambient();
    phong_render r = flat_render();
    phong_stats st;
    phong_target t;
    double nrm[3], e1[3], e2[3];
    for (i = 0; i < 3; i++) {
        const double *a = tri[i], *b = tri[(i + 1) % 3];
        int ain = a[2] <= -1.0, bin = b[2] <= -1.0;
        if (ain) {
            memcpy(poly[n], a, sizeof poly[n]);
            n++;
        }
        if (ain != bin) {
            double s = (-1.0 - a[2]) / (b[2] - a[2]);
            poly[n][0] = a[0] + s * (b[0] - a[0]);
            poly[n][1] = a[1] + s * (b[1] - a[1]);
            poly[n][2] = -1.0;
            n++;
        }
    }
    assert_true(n == 3 || n == 4);
    for (i = 0; i < n; i++) {
        sp[i][0] = (poly[i][0] / -poly[i][2] * 0.5 + 0.5) * W;
        sp[i][1] = (0.5 - poly[i][1] / -poly[i][2] * 0.5) * H;
    }
    /* the triangle's plane, for the depth along each pixel's ray */
    for (i = 0; i < 3; i++) {
        e1[i] = tri[1][i] - tri[0][i];
        e2[i] = tri[2][i] - tri[0][i];
    }
    nrm[0] = e1[1] * e2[2] - e1[2] * e2[1];
    nrm[1] = e1[2] * e2[0] - e1[0] * e2[2];
    nrm[2] = e1[0] * e2[1] - e1[1] * e2[0];

    for (i = 0; i < 3; i++)
        pos[i] = phong_v3((float)tri[i][0], (float)tri[i][1], (float)tri[i][2]);
    m = mesh_positions(pos, 3, idx, 1);
    r.projection = proj_exact();
    target_black(&t, W, H);
    memset(&st, 0, sizeof st);
    assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, &st), PHONG_OK);
    assert_int_equal(st.clipped, 0);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            double px = x + 0.5, py = y + 0.5, mind = 1e30;
            int pos_side = 0, neg_side = 0, in, got = t.rgb[3 * (y * W + x)] != 0.0f;
            for (i = 0; i < n; i++) {
                const double *a = sp[i], *b = sp[(i + 1) % n];
                double ex = b[0] - a[0], ey = b[1] - a[1], len = sqrt(ex * ex + ey * ey);
                double d = (ex * (py - a[1]) - ey * (px - a[0])) / len;
                /* distance to the segment, not the line: the band is around the boundary */
                double s = ((px - a[0]) * ex + (py - a[1]) * ey) / (len * len), dseg;
                if (s < 0.0)
                    dseg = hypot(px - a[0], py - a[1]);
                else if (s > 1.0)
                    dseg = hypot(px - b[0], py - b[1]);
                else
                    dseg = fabs(d);
                if (dseg < mind)
                    mind = dseg;
                pos_side |= d > 0.0;
                neg_side |= d < 0.0;
            }
            in = !(pos_side && neg_side);
            covered += got;
            if (mind < BAND) {
                band++;
                continue;
            }
            judged++;
            assert_int_equal(got, in);
            if (got) {
                /* depth is affine on screen, interpolated from snapped vertices: a covered
                 * centre is evaluated as if moved by <= 1/512 px per axis (a convex blend of
                 * the vertex moves), so |error| <= (|dd/dx| + |dd/dy|) / 512, plus float
                 * rounding of the depth plane (~1e-7; 1e-6 allowed). */
                double want = ray_depth(tri[0], nrm, px, py, W, H);
                double gx = ray_depth(tri[0], nrm, px + 0.5, py, W, H) -
                            ray_depth(tri[0], nrm, px - 0.5, py, W, H);
                double gy = ray_depth(tri[0], nrm, px, py + 0.5, W, H) -
                            ray_depth(tri[0], nrm, px, py - 0.5, W, H);
                double tol = 1e-6 + (fabs(gx) + fabs(gy)) / 512.0;
                double err = fabs(t.depth[y * W + x] - want);
                assert_close(t.depth[y * W + x], want, tol);
                if (err / tol > *worst_out)
                    *worst_out = err / tol;
            }
        }
    assert_int_equal(st.pixels, covered);
    assert_true(covered > 300);
    *judged_out = judged;
    *band_out = band;
    phong_target_destroy(&t);
}

/* One vertex behind the eye (z > 0, so w < 0): the visible part is a quadrilateral. */
static void test_near_clip_one_behind(void **state) {
    const double tri[3][3] = {{-1.0, -0.8, -3.0}, {1.2, -0.5, -2.0}, {0.3, 0.9, 0.5}};
    long judged, band;
    double worst = 0.0;
    (void)state;
    check_near_clip(tri, &judged, &band, &worst);
    assert_true(band < 20);
    print_message("near clip, 1 behind: %ld pixels judged, %ld in the %.3f px band, "
                  "depth error <= %.3f of its tolerance\n",
                  judged, band, BAND, worst);
}

/* Two vertices behind the near plane (one behind the eye): a smaller triangle remains. */
static void test_near_clip_two_behind(void **state) {
    const double tri[3][3] = {{0.1, -0.3, -2.5}, {1.5, 0.6, 0.8}, {-1.4, 0.9, -0.5}};
    long judged, band;
    double worst = 0.0;
    (void)state;
    check_near_clip(tri, &judged, &band, &worst);
    assert_true(band < 20);
    print_message("near clip, 2 behind: %ld pixels judged, %ld in the %.3f px band, "
                  "depth error <= %.3f of its tolerance\n",
                  judged, band, BAND, worst);
}

/* Wholly behind the eye (up to 1e9 behind), wholly at the eye (w = 0), or
 * between the eye and the near plane (-1 < z < 0): nothing drawn, each
 * triangle counted as clipped (not culled, degenerate or non-finite), no
 * buffer touched, in every shading mode (the sentinel depth 2 passes any
 * depth test, so the test hides nothing). */
static void test_behind_eye_clipped(void **state) {
    phong_vec3 pos[7] = {{-1.0f, -1.0f, 2.0f}, {1.0f, -1.0f, 2.0f}, {0.0f, 1.0f, 0.5f},
                         {-1.0f, -1.0f, 1.0f}, {1.0f, -1.0f, 2.0f}, {0.0f, 1.0f, 1e9f},
                         {0.0f, 0.0f, 0.0f}};
    phong_vec3 nrm[7];
    unsigned idx[9] = {0, 1, 2, 3, 4, 5, 6, 6, 6};
    phong_mesh m;
    phong_material mat = mat_solid(1.0f, 1.0f, 1.0f);
    phong_lighting env = env_ambient();
    phong_render r = flat_render();
    phong_target t;
    int k, s, pass;
    (void)state;
    r.projection = proj_exact();
    for (k = 0; k < 7; k++)
        nrm[k] = phong_v3(0, 0, 1);
    tgt_make(&t, 16, 16, ALL_BUFS);
    for (pass = 0; pass < 2; pass++) {
        int nt = 3;
        if (pass == 1) { /* between the eye and the near plane */
            pos[0].z = pos[1].z = pos[2].z = -0.5f;
            nt = 1;
        }
        mesh_set(&m, pos, nrm, 7, idx, nt);
        for (s = PHONG_SHADING_FLAT; s <= PHONG_SHADING_PHONG; s++) {
            phong_stats st;
            r.shading = (phong_shading)s;
            memset(&st, 0, sizeof st);
            assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, &st), PHONG_OK);
            assert_int_equal(st.triangles, nt);
            assert_int_equal(st.clipped, nt);
            assert_int_equal(st.pixels, 0);
            assert_int_equal(st.culled + st.degenerate + st.non_finite, 0);
            assert_int_equal(count_written(&t), 0);
        }
    }
    phong_target_destroy(&t);
}

/* A ground quad crossing the near plane, its back vertices behind the eye
 * (up to 1e9 behind), at the eye plane (w = 0) or just in front of it
 * (w = 1e-30): seen with a 90 degree perspective it covers exactly the
 * bottom half of a 64 x 64 target, each pixel once. Its far edge (1000
 * units ahead) projects to y_ndc = -0.001, between rows 31 and 32; its
 * side edges leave the screen at the bottom corners. Wholly behind the
 * eye: test_behind_eye_clipped. */
static void test_near_plane_crossing(void **state) {
    static const float backs[] = {10.0f, 1e9f, 0.0f, 1e-30f, -1e-30f, -0.05f};
    enum { W = 64, H = 64 };
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[4], nrm[4];
    unsigned idx[6] = {0, 1, 2, 0, 2, 3};
    scene sc;
    phong_render r = render_default();
    size_t i;
    int s, x, y, k;
    (void)state;
    scene_init(&sc);
    assert_int_equal(phong_target_create(&t, W, H, ALL_BUFS), PHONG_OK);
    r.projection = phong_mat4_perspective(1.57079637f, 1.0f, 0.1f, 1e4f);
    r.flags = PHONG_NO_DEPTH_TEST;
    for (k = 0; k < 4; k++)
        nrm[k] = phong_v3(0, 1, 0);
    for (i = 0; i < sizeof backs / sizeof backs[0]; i++)
        for (s = PHONG_SHADING_FLAT; s <= PHONG_SHADING_PHONG; s++) {
            phong_stats st;
            pos[0] = phong_v3(-1e3f, -1, backs[i]);
            pos[1] = phong_v3(1e3f, -1, backs[i]);
            pos[2] = phong_v3(1e3f, -1, -1e3f);
            pos[3] = phong_v3(-1e3f, -1, -1e3f);
            mesh_set(&mesh, pos, nrm, 4, idx, 2);
            r.shading = (phong_shading)s;
            tgt_sentinel(&t);
            memset(&st, 0, sizeof st);
            assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, &r, &st), PHONG_OK);
            for (y = 0; y < H; y++)
                for (x = 0; x < W; x++) {
                    int wr = px_written(&t, (size_t)y * W + (size_t)x);
                    if (wr != (y >= 32)) {
                        print_error("back z %g shading %d: pixel (%d, %d) written %d\n",
                                    (double)backs[i], s, x, y, wr);
                        fail();
                    }
                }
            assert_int_equal(st.pixels, W * H / 2);
            assert_true(rgb_all_finite(&t));
            assert_true(depth_all_valid(&t));
        }
    phong_target_destroy(&t);
}

/* ---- vertices far off screen ----------------------------------------------------------------- */

/* Huge triangles with vertices up to 1e9 off screen (NDC, w = 1) that
 * contain the whole screen: every pixel drawn exactly once (depth test
 * off, fragments counted), for one triangle and for a two-triangle quad,
 * at 1e3, 1e6 and 1e9, in every shading mode. */
static void test_huge_triangle_covers_screen(void **state) {
    static const float mags[] = {1e3f, 1e6f, 1e9f};
    enum { W = 64, H = 48 };
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[4], nrm[4];
    unsigned tri[3] = {0, 1, 2}, quad[6] = {0, 1, 2, 0, 2, 3};
    scene sc;
    size_t i;
    int s, shape, failures = 0;
    (void)state;
    scene_init(&sc);
    assert_int_equal(phong_target_create(&t, W, H, ALL_BUFS), PHONG_OK);
    for (i = 0; i < sizeof mags / sizeof mags[0]; i++)
        for (shape = 0; shape < 3; shape++)
            for (s = PHONG_SHADING_FLAT; s <= PHONG_SHADING_PHONG; s++) {
                float g = mags[i];
                long px;
                int k;
                if (shape == 0) { /* an isosceles triangle */
                    pos[0] = phong_v3(-g, -g, 0);
                    pos[1] = phong_v3(g, -g, 0);
                    pos[2] = phong_v3(0, g, 0);
                } else { /* a square, cut along either diagonal */
                    pos[0] = phong_v3(-g, -g, 0);
                    pos[1] = phong_v3(g, -g, 0);
                    pos[2] = phong_v3(g, g, 0);
                    pos[3] = phong_v3(-g, g, 0);
                    if (shape == 2) {
                        phong_vec3 p0 = pos[0];
                        pos[0] = pos[1];
                        pos[1] = pos[2];
                        pos[2] = pos[3];
                        pos[3] = p0;
                    }
                }
                for (k = 0; k < 4; k++)
                    nrm[k] = phong_v3(0, 0, 1);
                mesh_set(&mesh, pos, nrm, shape ? 4 : 3, shape ? quad : tri, shape ? 2 : 1);
                px = draw_count(&t, &mesh, &sc, (phong_shading)s);
                if (px != W * H || count_written(&t) != W * H) {
                    print_error("magnitude %g shape %d shading %d: %ld fragments, %ld pixels "
                                "written, expected %d\n",
                                (double)g, shape, s, px, count_written(&t), W * H);
                    failures++;
                }
                assert_true(rgb_all_finite(&t));
                assert_true(depth_all_valid(&t));
            }
    phong_target_destroy(&t);
    assert_int_equal(failures, 0);
}

/* A triangle with one vertex 1e9 off screen and a long edge crossing it:
 * exactly the pixel centres inside the triangle are drawn (the clipped
 * edge stays where it was). */
static void test_far_vertex_edge_position(void **state) {
    enum { W = 64, H = 64 };
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[3];
    unsigned idx[3] = {0, 1, 2};
    scene sc;
    int x, y, v;
    (void)state;
    scene_init(&sc);
    assert_int_equal(phong_target_create(&t, W, H, PHONG_BUFFER_RGB), PHONG_OK);
    for (v = 0; v < 4; v++) {
        /* the far vertex left, right, above or below; the other two on screen */
        double fx[4] = {-1e9, 1e9, 0.3, -0.2}, fy[4] = {0.3, -0.2, 1e9, -1e9};
        double sx[3], sy[3];
        long expect = 0, px;
        pos[0] = phong_v3((float)fx[v], (float)fy[v], 0);
        pos[1] = phong_v3(v < 2 ? 0.5f : -0.7f, v < 2 ? -0.7f : 0.5f, 0);
        pos[2] = phong_v3(v < 2 ? 0.4f : 0.6f, v < 2 ? 0.6f : 0.4f, 0);
        for (x = 0; x < 3; x++) {
            sx[x] = ((double)pos[x].x * 0.5 + 0.5) * W;
            sy[x] = (0.5 - (double)pos[x].y * 0.5) * H;
        }
        mesh_set(&mesh, pos, NULL, 3, idx, 1);
        px = draw_count(&t, &mesh, &sc, PHONG_SHADING_FLAT);
        for (y = 0; y < H; y++)
            for (x = 0; x < W; x++) {
                double cx = x + 0.5, cy = y + 0.5, cr[3], near = 0.0;
                int j, in;
                for (j = 0; j < 3; j++) {
                    int j1 = (j + 1) % 3;
                    double ex = sx[j1] - sx[j], ey = sy[j1] - sy[j];
                    cr[j] = ex * (cy - sy[j]) - ey * (cx - sx[j]);
                    near += fabs(cr[j]) / sqrt(ex * ex + ey * ey) < 1e-3;
                }
                if (near > 0.0)
                    continue; /* within 1/1000 pixel of an edge: either way */
                in = (cr[0] > 0 && cr[1] > 0 && cr[2] > 0) || (cr[0] < 0 && cr[1] < 0 && cr[2] < 0);
                expect += in;
                if (px_written(&t, (size_t)y * W + (size_t)x) != in) {
                    print_error("far vertex %d: pixel (%d, %d) written %d, inside %d\n", v, x, y,
                                px_written(&t, (size_t)y * W + (size_t)x), in);
                    fail();
                }
            }
        assert_true(expect > 100);
        assert_true(px >= expect);
    }
    phong_target_destroy(&t);
}

/* Clip-space vertices so far outside the guard band (1e15 .. 1e32 times w)
 * that the clipper's float rounding puts new vertices far outside the band
 * too (cases found by the fuzzer and by test_no_nan_from_finite_input): the
 * draw returns PHONG_OK with no undefined behaviour (no out-of-range
 * float-to-int conversion, no signed overflow: the sanitizer builds check
 * it), writes only finite colours, and draws nothing for a zero-area
 * triangle. The projection maps (x, y, z) to clip (sx x, sy y, kz z, kw z). */
static void test_clip_rounding_outside_guard_band(void **state) {
    static const struct {
        float sx, sy, kz, kw;
        float v[3][3];
        int zero_area;
    } cases[] = {
        /* the fuzzer's, minimised: two equal vertices, w = 0.25 and -0.75 */
        {-0x1.f483dep+106f,
         -0x1.777a5cp-25f,
         1.0f,
         -1.0f,
         {{-0.25f, -1.0f, 0.75f}, {-0.25f, -1.0f, 0.75f}, {-1.00390625f, 0.0f, -0.25f}},
         1},
        /* the stress test's, simplified: x up to 1e20 with w = 1 */
        {1.0f,
         1.0f,
         0.5f,
         1.0f,
         {{-1e20f, 0.5f, 1.0f}, {1e12f, -1.0f, 1.0f}, {2e15f, -1.0f, -1e3f}},
         0},
        {1.0f,
         1.0f,
         1.0f,
         1.0f,
         {{-1e15f, 0.0f, 1.0f}, {-1e15f, 0.5f, 5e4f}, {1e16f, 0.5f, -1.0f}},
         0},
        {1.0f,
         1.0f,
         0.5f,
         1.0f,
         {{1e16f, 1e-34f, -1e3f}, {1e6f, 1e-34f, 4e4f}, {-6e16f, -1.0f, 5e4f}},
         0},
    };
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[3];
    unsigned idx[3] = {0, 1, 2};
    scene sc;
    size_t i;
    int s;
    (void)state;
    scene_init(&sc);
    assert_int_equal(phong_target_create(&t, 40, 30, ALL_BUFS), PHONG_OK);
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++)
        for (s = PHONG_SHADING_FLAT; s <= PHONG_SHADING_PHONG; s++) {
            phong_render r = render_default();
            phong_stats st;
            int k;
            memset(&r.projection, 0, sizeof r.projection);
            r.projection.m[0] = cases[i].sx;
            r.projection.m[5] = cases[i].sy;
            r.projection.m[10] = cases[i].kz;
            r.projection.m[11] = cases[i].kw;
            r.shading = (phong_shading)s;
            r.flags = PHONG_NO_DEPTH_TEST;
            for (k = 0; k < 3; k++)
                pos[k] = phong_v3(cases[i].v[k][0], cases[i].v[k][1], cases[i].v[k][2]);
            mesh_set(&mesh, pos, NULL, 3, idx, 1);
            tgt_sentinel(&t);
            memset(&st, 0, sizeof st);
            assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, &r, &st), PHONG_OK);
            assert_true(rgb_all_finite(&t));
            assert_true(depth_all_valid(&t));
            assert_true(st.pixels <= 40 * 30);
            if (cases[i].zero_area)
                assert_int_equal(count_written(&t), 0);
        }
    phong_target_destroy(&t);
}

/* The triangle (-S, -S), (S, -S), (0, S) with identity matrices contains the
 * whole NDC square for every S >= 1 (its slanted edges pass x = +-1 at
 * y = 1 - 4/S... >= -1), so all 64 x 64 pixels are drawn once, and nothing
 * is counted clipped or degenerate, for S up to FLT_MAX / 4 (beyond, 2 S
 * overflows nothing, but the vertex is still finite: FLT_MAX itself too). */
static void test_huge_clip_coordinates_cover(void **state) {
    static const float mags[] = {1e9f, 1e16f, 1e17f, 1e20f, 1e30f, 1e38f, FLT_MAX / 4, FLT_MAX};
    enum { W = 64 };
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[3];
    unsigned idx[3] = {0, 1, 2};
    scene sc;
    size_t i;
    int s, failures = 0;
    (void)state;
    scene_init(&sc);
    assert_int_equal(phong_target_create(&t, W, W, ALL_BUFS), PHONG_OK);
    for (i = 0; i < sizeof mags / sizeof mags[0]; i++)
        for (s = PHONG_SHADING_FLAT; s <= PHONG_SHADING_PHONG; s++) {
            phong_render r = render_default();
            phong_stats st;
            float g = mags[i];
            long px;
            pos[0] = phong_v3(-g, -g, 0);
            pos[1] = phong_v3(g, -g, 0);
            pos[2] = phong_v3(0, g, 0);
            mesh_set(&mesh, pos, NULL, 3, idx, 1);
            r.shading = (phong_shading)s;
            px = draw_r(&t, &mesh, &sc, r, &st);
            if (px != W * W || count_written(&t) != W * W || st.clipped || st.degenerate ||
                st.non_finite || st.imprecise) {
                print_error("S = %g shading %d: %ld fragments, %ld written, clipped %ld, "
                            "degenerate %ld\n",
                            (double)g, s, px, count_written(&t), st.clipped, st.degenerate);
                failures++;
            }
            assert_true(rgb_all_finite(&t));
            assert_true(depth_all_valid(&t));
        }
    phong_target_destroy(&t);
    assert_int_equal(failures, 0);
}

/* An orthographic camera of extent +-e at (0, 0, 5) looking at the quad
 * +-10 in the z = 0 plane (the scene file's `camera ortho 2e`): the quad
 * covers the view, so all 64 x 64 pixels are drawn, whatever e (clip x =
 * 10 / e reaches 1e31 for e = 1e-30). */
static void test_tiny_ortho_covers(void **state) {
    static const float exts[] = {1.0f, 1e-9f, 1e-10f, 1e-15f, 1e-20f, 1e-30f};
    enum { W = 64 };
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[4], nrm[4];
    unsigned idx[6] = {0, 1, 2, 0, 2, 3};
    scene sc;
    size_t i;
    int k, failures = 0;
    (void)state;
    scene_init(&sc);
    pos[0] = phong_v3(-10, -10, 0);
    pos[1] = phong_v3(10, -10, 0);
    pos[2] = phong_v3(10, 10, 0);
    pos[3] = phong_v3(-10, 10, 0);
    for (k = 0; k < 4; k++)
        nrm[k] = phong_v3(0, 0, 1);
    mesh_set(&mesh, pos, nrm, 4, idx, 2);
    assert_int_equal(phong_target_create(&t, W, W, ALL_BUFS), PHONG_OK);
    for (i = 0; i < sizeof exts / sizeof exts[0]; i++) {
        phong_render r = render_default();
        phong_stats st;
        float e = exts[i];
        long px;
        r.view = phong_mat4_look_at(phong_v3(0, 0, 5), phong_v3(0, 0, 0), phong_v3(0, 1, 0));
        r.projection = phong_mat4_ortho(-e, e, -e, e, 0.1f, 100.0f);
        r.shading = PHONG_SHADING_PHONG;
        px = draw_r(&t, &mesh, &sc, r, &st);
        if (px != W * W || count_written(&t) != W * W) {
            print_error("ortho %g: %ld fragments, %ld written of %d\n", (double)e, px,
                        count_written(&t), W * W);
            failures++;
        }
        assert_true(rgb_all_finite(&t));
    }
    phong_target_destroy(&t);
    assert_int_equal(failures, 0);
}

/* The triangle (-S, -kS), (S, kS), (-S, S) (k = 0.37, identity matrices):
 * its edge through the first two vertices passes exactly through the
 * origin (the vertices are exact negatives), and the covered pixels are
 * exactly those whose centre (X, Y) in NDC lies above it: x0 Y > y0 X with
 * (x0, y0) the first vertex, both products exact in double (a 24-bit
 * float times a multiple of 1/32 below 2), so the comparison is exact. No
 * centre lies on the line (k is no ratio of small odd numbers). */
static void test_far_edge_exact_line(void **state) {
    static const float mags[] = {1e3f, 1e9f, 1e17f, 1e20f, 1e30f};
    enum { W = 64 };
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[3];
    unsigned idx[3] = {0, 1, 2};
    scene sc;
    size_t i;
    int x, y, failures = 0;
    (void)state;
    scene_init(&sc);
    assert_int_equal(phong_target_create(&t, W, W, ALL_BUFS), PHONG_OK);
    for (i = 0; i < sizeof mags / sizeof mags[0]; i++) {
        phong_render r = render_default();
        phong_stats st;
        float g = mags[i], ky = 0.37f * g;
        long expect = 0;
        pos[0] = phong_v3(-g, -ky, 0);
        pos[1] = phong_v3(g, ky, 0);
        pos[2] = phong_v3(-g, g, 0);
        mesh_set(&mesh, pos, NULL, 3, idx, 1);
        draw_r(&t, &mesh, &sc, r, &st);
        for (y = 0; y < W; y++)
            for (x = 0; x < W; x++) {
                double X = (x + 0.5) * 2.0 / W - 1.0, Y = 1.0 - (y + 0.5) * 2.0 / W;
                int in = (double)pos[0].x * Y < (double)pos[0].y * X; /* x0 < 0: sign flips */
                int wr = px_written(&t, (size_t)y * W + (size_t)x);
                expect += in;
                if (wr != in) {
                    if (failures < 10)
                        print_error("S = %g: pixel (%d, %d) written %d, expected %d\n", (double)g,
                                    x, y, wr, in);
                    failures++;
                }
            }
        if (st.pixels != expect || st.imprecise) {
            print_error("S = %g: %ld fragments, %ld expected\n", (double)g, st.pixels, expect);
            failures++;
        }
    }
    phong_target_destroy(&t);
    assert_int_equal(failures, 0);
}

/* ---- ground planes --------------------------------------------------------------------------- */

/* What a draw of the ground quad of +-S gave against the pixels it covers. */
typedef struct ground_result {
    int bad;        /* pixels written that are not covered, or covered and not written */
    long expected;  /* covered pixels */
    long fragments; /* the draw's count */
    long imprecise; /* the draw's phong_stats.imprecise */
    long cut_near;  /* pixels whose ray meets the plane before the near plane */
    long cut_far;   /* ... beyond the far plane */
} ground_result;

/* Draws the ground quad y = -1 of +-S (see test_huge_ground_plane) into t
 * and compares: the covered pixels are those whose view ray meets y = -1 at
 * an eye distance d in [zn, zf] (d = -1 / ry, ry the world y of the ray
 * through the pixel centre; rays within 1e-4 of either plane are skipped). */
static void ground_quad(phong_target *t, float g, ground_result *res) {
    const float fovy = 1.0f, zn = 1.5f, zf = 20.0f;
    const int W = t->width;
    phong_mesh mesh;
    phong_vec3 pos[4], nrm[4];
    unsigned idx[6] = {0, 1, 2, 0, 2, 3};
    scene sc;
    phong_stats st;
    phong_render r = render_default();
    double T = tan(0.5 * (double)fovy);
    int k, x, y;
    memset(res, 0, sizeof *res);
    scene_init(&sc);
    r.view =
        phong_mat4_look_at(phong_v3(0, 0, 0), phong_v3(0, -0.57735027f, -1.0f), phong_v3(0, 1, 0));
    r.projection = phong_mat4_perspective(fovy, 1.0f, zn, zf);
    r.shading = PHONG_SHADING_PHONG;
    for (k = 0; k < 4; k++)
        nrm[k] = phong_v3(0, 1, 0);
    pos[0] = phong_v3(-g, -1, g);
    pos[1] = phong_v3(g, -1, g);
    pos[2] = phong_v3(g, -1, -g);
    pos[3] = phong_v3(-g, -1, -g);
    mesh_set(&mesh, pos, nrm, 4, idx, 2);
    draw_r(t, &mesh, &sc, r, &st);
    for (y = 0; y < W; y++)
        for (x = 0; x < W; x++) {
            double X = (x + 0.5) * 2.0 / W - 1.0, Y = 1.0 - (y + 0.5) * 2.0 / W;
            double re[3] = {X * T, Y * T, -1.0}, ry = 0.0, d;
            int in;
            for (k = 0; k < 3; k++) /* y of V^T r: row 1 of V^T is column 1 of V */
                ry += (double)r.view.m[1 * 4 + k] * re[k];
            d = ry < 0.0 ? -1.0 / ry : INFINITY;
            if (fabs(d - zn) < 1e-4 * zn || fabs(d - zf) < 1e-4 * zf)
                continue;
            in = d >= zn && d <= zf;
            res->expected += in;
            res->cut_near += d < zn;
            res->cut_far += d > zf && d < INFINITY;
            res->bad += px_written(t, (size_t)y * (size_t)W + (size_t)x) != in;
        }
    assert_true(rgb_all_finite(t));
    assert_true(depth_all_valid(t));
    res->fragments = st.pixels;
    res->imprecise = st.imprecise;
}

/* A ground quad y = -1 of +-S under a perspective camera at the origin,
 * looking 30 degrees down (fovy 1 rad, near 1.5, far 20). Pixel (x, y) is
 * covered iff its centre's view ray r (eye space (X T, Y T, -1), T =
 * tan(fovy / 2), X and Y its NDC) hits the plane at eye depth d in [near,
 * far]: in world space r_w = V^T r (V the rotation of the view matrix),
 * d = -1 / r_w.y for r_w.y < 0, and the hit point, d r_w, lies inside the
 * quad for every S here. Centres whose d is within 1e-4 (relative) of near
 * or far may go either way (the float projection's planes are that close).
 * The near plane cuts the bottom rows, the far plane the top ones. Up to
 * S = 1e12 (the EXTREME INPUT limit: near and far are placed to about
 * |clip| 2^-52 in eye depth, 1e-4 here) exactly those pixels are drawn and
 * nothing is counted imprecise. Beyond it, where the clipper's double
 * arithmetic cannot place the near and far cuts that precisely, the draw
 * must say so: every S either draws exactly that set or counts the
 * triangles it drew in phong_stats.imprecise. */
static void test_huge_ground_plane(void **state) {
    static const float exact[] = {1e3f, 1e7f, 1e8f, 1e10f, 1e12f};
    static const float beyond[] = {1e13f, 1e14f, 1e15f, 1e16f, 1e17f, 1e18f, 1e20f, 1e30f};
    phong_target t;
    ground_result g;
    size_t i;
    int failures = 0;
    (void)state;
    assert_int_equal(phong_target_create(&t, 64, 64, ALL_BUFS), PHONG_OK);
    for (i = 0; i < sizeof exact / sizeof exact[0]; i++) {
        ground_quad(&t, exact[i], &g);
        if (g.bad || g.fragments < g.expected || g.imprecise) {
            print_error("S = %g: %d pixels differ, %ld fragments, %ld expected, %ld imprecise\n",
                        (double)exact[i], g.bad, g.fragments, g.expected, g.imprecise);
            failures++;
        }
        if (i == 0)
            assert_true(g.cut_near > 64 && g.cut_far > 64); /* both planes cut the view */
    }
    for (i = 0; i < sizeof beyond / sizeof beyond[0]; i++) {
        ground_quad(&t, beyond[i], &g);
        print_message("S = %g: %d pixels differ, %ld imprecise\n", (double)beyond[i], g.bad,
                      g.imprecise);
        if (g.bad && !g.imprecise) {
            print_error("S = %g: %d pixels differ and nothing is counted\n", (double)beyond[i],
                        g.bad);
            failures++;
        }
    }
    phong_target_destroy(&t);
    assert_int_equal(failures, 0);
}

/* The manual's ground plane (EXTREME INPUT): y = -1, +-S, the eye at the
 * origin looking down -z, near 1, far 100, fovy 1 rad, 64x64. Returns the
 * pixels drawn and the triangles counted imprecise. */
static long manual_ground_plane(phong_target *t, float S, long *imprecise) {
    phong_vec3 pos[4], nrm[4];
    unsigned idx[6] = {0, 2, 1, 0, 3, 2};
    phong_mesh m;
    scene sc;
    phong_render r = render_default();
    phong_stats st;
    long drawn = 0;
    int k;
    scene_init(&sc);
    pos[0] = phong_v3(-S, -1, -S), pos[1] = phong_v3(S, -1, -S);
    pos[2] = phong_v3(S, -1, S), pos[3] = phong_v3(-S, -1, S);
    for (k = 0; k < 4; k++)
        nrm[k] = phong_v3(0, 1, 0);
    mesh_set(&m, pos, nrm, 4, idx, 2);
    r.shading = PHONG_SHADING_FLAT;
    r.cull = PHONG_CULL_NONE;
    r.view = phong_mat4_identity();
    r.projection = phong_mat4_perspective(1.0f, 1.0f, 1.0f, 100.0f);
    phong_target_clear(t, v3s(0.0f), 1.0f);
    memset(&st, 0, sizeof st);
    assert_int_equal(phong_draw(t, &m, &sc.mat, &sc.env, &r, &st), PHONG_OK);
    for (k = 0; k < 64 * 64; k++)
        drawn += t->depth[k] < 1.0f;
    *imprecise = st.imprecise;
    return drawn;
}

/* The magnitudes the manual states for that plane: exact up to 3e15 (the
 * pixels of S = 1e12), counted from 1e13, nothing drawn from 1e16. */
static void test_ground_plane_manual_magnitudes(void **state) {
    phong_target t;
    long ref, imp;
    (void)state;
    assert_int_equal(phong_target_create(&t, 64, 64, ALL_BUFS), PHONG_OK);
    ref = manual_ground_plane(&t, 1e12f, &imp);
    assert_true(ref > 1000);
    assert_int_equal(imp, 0);
    assert_int_equal(manual_ground_plane(&t, 1e13f, &imp), ref);
    assert_true(imp > 0);
    assert_int_equal(manual_ground_plane(&t, 3e15f, &imp), ref);
    assert_int_equal(manual_ground_plane(&t, 1e16f, &imp), 0);
    assert_true(imp > 0);
    phong_target_destroy(&t);
}

/* ---- shared clipped edges -------------------------------------------------------------------- */

/* Two triangles sharing the edge (-0.9, -0.7) -> (0.8, 0.6): one wholly on
 * screen (third vertex (-0.9, 0.9)), the other clipped (third vertex
 * (S, -S)). Drawn together, no pixel is written twice (the fragments equal
 * the pixels written) and every centre more than 1/1000 pixel inside
 * either triangle is written. */
static void test_clipped_neighbour_watertight(void **state) {
    static const float mags[] = {1e3f, 1e9f, 1e20f, 1e30f};
    enum { W = 64 };
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[4], nrm[4];
    unsigned idx[6] = {0, 1, 2, 1, 0, 3};
    scene sc;
    size_t i;
    int k, x, y, s, failures = 0;
    (void)state;
    scene_init(&sc);
    for (k = 0; k < 4; k++)
        nrm[k] = phong_v3(0, 0, 1);
    assert_int_equal(phong_target_create(&t, W, W, ALL_BUFS), PHONG_OK);
    for (i = 0; i < sizeof mags / sizeof mags[0]; i++)
        for (s = PHONG_SHADING_FLAT; s <= PHONG_SHADING_PHONG; s += 2) {
            phong_render r = render_default();
            phong_stats st;
            float g = mags[i];
            double sx[4], sy[4];
            pos[0] = phong_v3(-0.9f, -0.7f, 0);
            pos[1] = phong_v3(0.8f, 0.6f, 0);
            pos[2] = phong_v3(-0.9f, 0.9f, 0);
            pos[3] = phong_v3(g, -g, 0);
            for (k = 0; k < 4; k++) {
                sx[k] = ((double)pos[k].x * 0.5 + 0.5) * W;
                sy[k] = (0.5 - (double)pos[k].y * 0.5) * W;
            }
            mesh_set(&mesh, pos, nrm, 4, idx, 2);
            r.shading = (phong_shading)s;
            draw_r(&t, &mesh, &sc, r, &st);
            if (st.pixels != count_written(&t)) {
                print_error("S = %g: %ld fragments but %ld pixels written\n", (double)g, st.pixels,
                            count_written(&t));
                failures++;
            }
            for (y = 0; y < W; y++)
                for (x = 0; x < W; x++) {
                    double cx = x + 0.5, cy = y + 0.5;
                    int tri, in = 0;
                    for (tri = 0; tri < 2; tri++) {
                        double cr[3];
                        int j, pos_ = 0, neg = 0;
                        for (j = 0; j < 3; j++) {
                            unsigned a = idx[3 * tri + j], b = idx[3 * tri + (j + 1) % 3];
                            double ex = sx[b] - sx[a], ey = sy[b] - sy[a];
                            cr[j] =
                                (ex * (cy - sy[a]) - ey * (cx - sx[a])) / sqrt(ex * ex + ey * ey);
                            pos_ += cr[j] > 1e-3;
                            neg += cr[j] < -1e-3;
                        }
                        in |= pos_ == 3 || neg == 3;
                    }
                    if (in && !px_written(&t, (size_t)y * W + (size_t)x)) {
                        if (failures < 10)
                            print_error("S = %g: hole at pixel (%d, %d)\n", (double)g, x, y);
                        failures++;
                    }
                }
        }
    phong_target_destroy(&t);
    assert_int_equal(failures, 0);
}

/* Two clipped triangles sharing an edge with huge endpoints: the square
 * +-S cut along either diagonal, and along the skewed line through (-S,
 * -0.37 S) and (S, 0.37 S) (third vertices (-S, S) and (S, -S)). Each
 * covers the screen together with its partner: the fragments of both sum
 * to 64 x 64 and every pixel is written (so none twice). */
static void test_clipped_pair_watertight(void **state) {
    static const float mags[] = {1e9f, 1e17f, 1e20f, 1e30f, 1e38f};
    enum { W = 64 };
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[4];
    unsigned quad_a[6] = {0, 1, 2, 0, 2, 3}, quad_b[6] = {0, 1, 3, 1, 2, 3};
    unsigned skew[6] = {0, 1, 2, 1, 0, 3};
    scene sc;
    size_t i;
    int shape, failures = 0;
    (void)state;
    scene_init(&sc);
    assert_int_equal(phong_target_create(&t, W, W, ALL_BUFS), PHONG_OK);
    for (i = 0; i < sizeof mags / sizeof mags[0]; i++)
        for (shape = 0; shape < 3; shape++) {
            phong_render r = render_default();
            phong_stats st;
            float g = mags[i];
            if (shape < 2) {
                pos[0] = phong_v3(-g, -g, 0);
                pos[1] = phong_v3(g, -g, 0);
                pos[2] = phong_v3(g, g, 0);
                pos[3] = phong_v3(-g, g, 0);
            } else {
                pos[0] = phong_v3(-g, -0.37f * g, 0);
                pos[1] = phong_v3(g, 0.37f * g, 0);
                pos[2] = phong_v3(-g, g, 0);
                pos[3] = phong_v3(g, -g, 0);
            }
            mesh_set(&mesh, pos, NULL, 4, shape == 0 ? quad_a : shape == 1 ? quad_b : skew, 2);
            draw_r(&t, &mesh, &sc, r, &st);
            if (st.pixels != W * W || count_written(&t) != W * W) {
                print_error("S = %g shape %d: %ld fragments, %ld written of %d\n", (double)g, shape,
                            st.pixels, count_written(&t), W * W);
                failures++;
            }
        }
    phong_target_destroy(&t);
    assert_int_equal(failures, 0);
}

int main(int argc, char **argv) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_near_clip_one_behind),
        cmocka_unit_test(test_near_clip_two_behind),
        cmocka_unit_test(test_behind_eye_clipped),
        cmocka_unit_test(test_near_plane_crossing),
        cmocka_unit_test(test_huge_triangle_covers_screen),
        cmocka_unit_test(test_far_vertex_edge_position),
        cmocka_unit_test(test_clip_rounding_outside_guard_band),
        cmocka_unit_test(test_huge_clip_coordinates_cover),
        cmocka_unit_test(test_tiny_ortho_covers),
        cmocka_unit_test(test_far_edge_exact_line),
        cmocka_unit_test(test_huge_ground_plane),
        cmocka_unit_test(test_ground_plane_manual_magnitudes),
        cmocka_unit_test(test_clipped_neighbour_watertight),
        cmocka_unit_test(test_clipped_pair_watertight),
    };
    if (argc > 1)
        cmocka_set_test_filter(argv[1]);
    return cmocka_run_group_tests(tests, NULL, NULL);
}
