/* test_msaa.c - multisampling: the sample pattern, coverage per sample (the
 * top-left rule and watertightness at every sample), per-sample depth, the
 * resolve, one colour per pixel per triangle, tiles and jobs, bad counts.
 *
 * Coverage is read from the samples of a target cleared to 0 and drawn with
 * flat shading and a material whose colour is exactly Cd (ka = 1, Ia = 1,
 * no lights), so "covered" is sample_rgb != 0. Positions are given in pixel
 * space on the 1/256 grid of targets 32 or 64 pixels wide, so their NDC
 * values and the library's snapped screen positions are exact (as in
 * test_raster.c), and every expected count is exact.
 *
 * The expected coverage comes from ref_in(), the fill rule of the manual
 * (phong.h, CONVENTIONS: a point is covered when it is inside, or on a left
 * edge or a horizontal top edge)
 * in exact integer arithmetic at each sample point, with the sample
 * positions copied from the manual's table: it shares nothing with the
 * library's scanline edge walk. */
#include "test_util.h"

#define SUB 256 /* the documented 1/256-pixel vertex snapping */

/* The manual's table: offsets from the pixel centre in 1/16 pixel, (x, y), y down. */
static const int pat4[8] = {-2, -6, 6, -2, -6, 2, 2, 6};
static const int pat8[16] = {1, -3, -1, 3, 5, 1, -3, -5, -5, 5, -7, -1, 3, 7, 7, -7};
static const int pat16[32] = {1,  1, -1, -3, -3, 2,  4,  -1, -5, -2, 2, 5,  5, 3, 3,  -5,
                              -2, 6, 0,  -7, -4, -6, -6, 4,  -8, 0,  7, -4, 6, 7, -7, -8};

static const int *pattern(int n) {
    return n == 4 ? pat4 : n == 8 ? pat8 : pat16;
}

/* ---- helpers --------------------------------------------------------------------------------- */

static phong_render render_mode(phong_shading s) {
    phong_render r;
    memset(&r, 0, sizeof r);
    r.shading = s;
    return r;
}

static float ndc_x(double px, int w) {
    return (float)(2.0 * px / w - 1.0);
}
static float ndc_y(double py, int h) {
    return (float)(1.0 - 2.0 * py / h);
}

static void ms_make(phong_target *t, int w, int h, int samples, phong_vec3 bg) {
    assert_int_equal(
        phong_target_create_samples(t, w, h, PHONG_BUFFER_RGB | PHONG_BUFFER_DEPTH, samples),
        PHONG_OK);
    assert_int_equal(t->samples, samples);
    assert_non_null(t->sample_rgb);
    assert_non_null(t->sample_depth);
    phong_target_clear(t, bg, 1.0f);
}

/* Draws one flat triangle of colour col given in pixel space (v = x0 y0 x1 y1 x2 y2) at NDC depth
 * z. */
static void draw_tri(phong_target *t, const double v[6], float z, phong_vec3 col, phong_stats *st) {
    phong_vec3 pos[3];
    unsigned idx[3] = {0, 1, 2};
    phong_mesh m;
    phong_material mat = mat_solid(col.x, col.y, col.z);
    phong_lighting env = env_ambient();
    phong_render r = render_mode(PHONG_SHADING_FLAT);
    int k;
    for (k = 0; k < 3; k++)
        pos[k] = phong_v3(ndc_x(v[2 * k], t->width), ndc_y(v[2 * k + 1], t->height), z);
    memset(&m, 0, sizeof m);
    m.positions = pos;
    m.vertex_count = 3;
    m.indices = idx;
    m.triangle_count = 1;
    assert_int_equal(phong_draw(t, &m, &mat, &env, &r, st), PHONG_OK);
}

/* The reference rule at the point (cx, cy), 1/256-pixel integers, for a convex polygon of nv
 * vertices: inside when every edge function is positive for the polygon's orientation; on an
 * edge, covered when the interior lies to its right (a left edge) or, for a horizontal edge,
 * below it (a top edge; row 0 is at the top). */
static int ref_poly_in(const int64_t *X, const int64_t *Y, int nv, int64_t cx, int64_t cy) {
    int64_t area = 0, s;
    int i;
    for (i = 0; i < nv; i++)
        area += X[i] * Y[(i + 1) % nv] - X[(i + 1) % nv] * Y[i];
    if (area == 0)
        return 0;
    s = area > 0 ? 1 : -1;
    for (i = 0; i < nv; i++) {
        int64_t ax = X[i], ay = Y[i], bx = X[(i + 1) % nv], by = Y[(i + 1) % nv];
        int64_t dx = bx - ax, dy = by - ay;
        int64_t e = s * (dx * (cy - ay) - dy * (cx - ax)); /* > 0 on the interior side */
        if (e < 0)
            return 0;
        if (e == 0 && !(s * dy < 0) && !(dy == 0 && s * dx > 0))
            return 0;
    }
    return 1;
}

static int ref_in(const int64_t X[3], const int64_t Y[3], int64_t cx, int64_t cy) {
    return ref_poly_in(X, Y, 3, cx, cy);
}

static void ref_fixed(const double v[6], int64_t X[3], int64_t Y[3]) {
    int k;
    for (k = 0; k < 3; k++) {
        X[k] = (int64_t)floor(v[2 * k] * SUB + 0.5);
        Y[k] = (int64_t)floor(v[2 * k + 1] * SUB + 0.5);
        assert_true((double)X[k] == v[2 * k] * SUB && (double)Y[k] == v[2 * k + 1] * SUB);
    }
}

/* Sample k of pixel (px, py) in 1/256-pixel integers: the centre plus 16 times the offset. */
static int64_t sample_x(int px, int k, int n) {
    return (int64_t)px * SUB + SUB / 2 + 16 * pattern(n)[2 * k];
}
static int64_t sample_y(int py, int k, int n) {
    return (int64_t)py * SUB + SUB / 2 + 16 * pattern(n)[2 * k + 1];
}

/* Sample k's colour of pixel i: for states 0 (cleared) and 2 (all alike) the pixel's rgb, else
 * its own (see phong_target.sample_state). */
static const float *sample_col(const phong_target *t, size_t i, int k) {
    if (t->sample_state[i] == 0 || t->sample_state[i] == 2)
        return t->rgb + 3 * i;
    return t->sample_rgb + 3 * (i * (size_t)t->samples + (size_t)k);
}

static float sample_red(const phong_target *t, int px, int py, int k) {
    return sample_col(t, (size_t)py * (size_t)t->width + (size_t)px, k)[0];
}

/* The samples of two targets of one size are the same bits: the same states, colours and depths. */
static void assert_same_samples(const phong_target *a, const phong_target *b) {
    size_t i, np = (size_t)a->width * (size_t)a->height, ns = (size_t)a->samples;
    int k;
    for (i = 0; i < np; i++) {
        assert_int_equal(a->sample_state[i], b->sample_state[i]);
        for (k = 0; k < a->samples; k++)
            assert_memory_equal(sample_col(a, i, k), sample_col(b, i, k), 3 * sizeof(float));
        if (a->sample_state[i] != 0 && a->sample_depth)
            assert_memory_equal(a->sample_depth + i * ns, b->sample_depth + i * ns,
                                ns * sizeof(float));
    }
}

/* Draws triangle v in colour 1 on 0 and checks every sample against ref_in; returns the count. */
static long check_coverage(int n, const double v[6]) {
    phong_target t;
    phong_stats st;
    int64_t X[3], Y[3];
    long count = 0;
    int x, y, k;
    ms_make(&t, 32, 32, n, phong_v3(0, 0, 0));
    memset(&st, 0, sizeof st);
    draw_tri(&t, v, 0.0f, phong_v3(1, 1, 1), &st);
    ref_fixed(v, X, Y);
    for (y = 0; y < 32; y++)
        for (x = 0; x < 32; x++)
            for (k = 0; k < n; k++) {
                int want = ref_in(X, Y, sample_x(x, k, n), sample_y(y, k, n));
                float got = sample_red(&t, x, y, k);
                if (got != (want ? 1.0f : 0.0f))
                    fail_msg("samples %d, pixel (%d, %d) sample %d: got %g, expected %d", n, x, y,
                             k, (double)got, want);
                count += want;
            }
    assert_int_equal(st.pixels, count); /* the counter counts samples written */
    phong_target_destroy(&t);
    return count;
}

/* ---- the pattern and the API ------------------------------------------------------------------
 */

static void test_sample_offsets(void **state) {
    static const int counts[3] = {4, 8, 16};
    int c, k, j, dx, dy;
    (void)state;
    for (c = 0; c < 3; c++) {
        int n = counts[c];
        for (k = 0; k < n; k++) {
            assert_int_equal(phong_sample_offset(n, k, &dx, &dy), PHONG_OK);
            assert_int_equal(dx, pattern(n)[2 * k]);
            assert_int_equal(dy, pattern(n)[2 * k + 1]);
            assert_true(dx >= -8 && dx <= 7 && dy >= -8 && dy <= 7);
            for (j = 0; j < k; j++) /* distinct positions */
                assert_false(pattern(n)[2 * j] == dx && pattern(n)[2 * j + 1] == dy);
        }
        assert_int_equal(phong_sample_offset(n, n, &dx, &dy), PHONG_ERROR_INVALID_ARGUMENT);
        assert_int_equal(phong_sample_offset(n, -1, &dx, &dy), PHONG_ERROR_INVALID_ARGUMENT);
    }
    assert_int_equal(phong_sample_offset(1, 0, &dx, &dy), PHONG_OK);
    assert_true(dx == 0 && dy == 0);
    assert_int_equal(phong_sample_offset(2, 0, &dx, &dy), PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_sample_offset(4, 0, NULL, &dy), PHONG_ERROR_INVALID_ARGUMENT);
}

static void test_bad_sample_counts(void **state) {
    static const int bad[7] = {-1, 2, 3, 5, 15, 17, 32};
    phong_target t, u;
    phong_vec3 pos[3] = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}};
    unsigned idx[3] = {0, 1, 2};
    phong_mesh m;
    phong_material mat = mat_solid(1, 1, 1);
    phong_lighting env = env_ambient();
    float rgb[4 * 4 * 3], srgb[4 * 4 * 2 * 3];
    int i;
    (void)state;
    for (i = 0; i < 7; i++) {
        memset(&t, 0xab, sizeof t);
        assert_int_equal(phong_target_create_samples(&t, 8, 8, PHONG_BUFFER_RGB, bad[i]),
                         PHONG_ERROR_INVALID_ARGUMENT);
        assert_null(t.rgb); /* zeroed: destroy is harmless */
        assert_null(t.sample_rgb);
        assert_int_equal(t.samples, 0);
        phong_target_destroy(&t);
    }
    assert_int_equal(phong_target_create_samples(NULL, 8, 8, 0, 4), PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_target_create_samples(&t, 0, 8, 0, 4), PHONG_ERROR_BAD_SIZE);
    /* caller-owned memory with a bad count, or without its samples: refused by the draw and
     * the resolve, and nothing is written */
    memset(&m, 0, sizeof m);
    m.positions = pos;
    m.vertex_count = 3;
    m.indices = idx;
    m.triangle_count = 1;
    memset(&u, 0, sizeof u);
    memset(rgb, 0, sizeof rgb);
    memset(srgb, 0, sizeof srgb);
    u.width = u.height = 4;
    u.rgb = rgb;
    u.sample_rgb = srgb;
    u.samples = 2;
    assert_int_equal(phong_draw(&u, &m, &mat, &env, NULL, NULL), PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_target_resolve(&u), PHONG_ERROR_INVALID_ARGUMENT);
    u.samples = -4;
    assert_int_equal(phong_draw(&u, &m, &mat, &env, NULL, NULL), PHONG_ERROR_INVALID_ARGUMENT);
    u.samples = 4;
    u.sample_rgb = NULL;
    assert_int_equal(phong_draw(&u, &m, &mat, &env, NULL, NULL), PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_target_resolve_rect(&u, 0, 0, 4, 4), PHONG_ERROR_INVALID_ARGUMENT);
    for (i = 0; i < 4 * 4 * 3; i++)
        assert_true(rgb[i] == 0.0f);
    for (i = 0; i < 4 * 4 * 2 * 3; i++)
        assert_true(srgb[i] == 0.0f);
    assert_int_equal(phong_target_resolve(NULL), PHONG_ERROR_INVALID_ARGUMENT);
    /* one sample: a plain target, and the resolve has nothing to do */
    assert_int_equal(phong_target_create_samples(&t, 8, 8, PHONG_BUFFER_RGB, 1), PHONG_OK);
    assert_null(t.sample_rgb);
    assert_int_equal(phong_target_resolve(&t), PHONG_OK);
    phong_target_destroy(&t);
}

/* ---- coverage per sample --------------------------------------------------------------------- */

/* Horizontal edges through the centres of row 8 (y = 8.5), by hand. A top edge (interior below)
 * keeps the samples with dy >= 0, ties included; a bottom edge those with dy < 0.
 * 4 samples: dy = -6, -2, 2, 6: top 2, bottom 2. 16 samples: dy = 1 -3 2 -1 -2 5 3 -5 6 -7 -6
 * 4 0 -4 7 -8: dy > 0 seven times, dy = 0 once (sample 12, (-8, 0)), dy < 0 eight times; so the
 * top edge keeps 8 and the bottom edge 8, and the tie goes to the top edge's triangle only.
 * The triangles span x in [0, 32] at row 8 for both: the rectangle (0, 4)-(32, 8.5) split
 * and the rectangle (0, 8.5)-(32, 13) split, each drawn as two triangles. */
static void test_horizontal_edge_by_hand(void **state) {
    static const int counts[2] = {4, 16}, top_keep[2] = {2, 8};
    int c, x, k;
    (void)state;
    for (c = 0; c < 2; c++) {
        int n = counts[c];
        phong_target t;
        const double below1[6] = {0, 8.5, 32, 8.5, 32, 13}, below2[6] = {0, 8.5, 32, 13, 0, 13};
        const double above1[6] = {0, 4, 32, 4, 32, 8.5}, above2[6] = {0, 4, 32, 8.5, 0, 8.5};
        ms_make(&t, 32, 32, n, phong_v3(0, 0, 0));
        draw_tri(&t, below1, 0.0f, phong_v3(1, 1, 1), NULL); /* y = 8.5 is its top edge */
        draw_tri(&t, below2, 0.0f, phong_v3(1, 1, 1), NULL);
        draw_tri(&t, above1, 0.0f, phong_v3(0.5f, 0.5f, 0.5f), NULL); /* its bottom edge */
        draw_tri(&t, above2, 0.0f, phong_v3(0.5f, 0.5f, 0.5f), NULL);
        for (x = 0; x < 32; x++) {
            int below = 0, above = 0;
            for (k = 0; k < n; k++) {
                float r = sample_red(&t, x, 8, k);
                below += r == 1.0f;
                above += r == 0.5f;
                assert_true(r == 1.0f || r == 0.5f); /* every sample of row 8 exactly once */
                assert_true((r == 1.0f) == (pattern(n)[2 * k + 1] >= 0));
            }
            assert_int_equal(below, top_keep[c]);
            assert_int_equal(above, n - top_keep[c]);
        }
        phong_target_destroy(&t);
    }
}

/* Edges at known slopes (dx : dy) through a point P, either on the 1/16 grid of the sample
 * points (so the edge passes exactly through samples: the rule decides ties) or off it; each
 * edge in both windings of a triangle with a third vertex to its side. Every sample must match
 * ref_in, and the counts are positive (the triangles are large). */
static void test_slopes_exact(void **state) {
    static const int slope[9][2] = {{1, 0},  {0, 1},  {1, 1}, {3, 1}, {1, 3},
                                    {2, -1}, {-1, 4}, {5, 2}, {7, -3}};
    static const int counts[3] = {4, 8, 16};
    static const double px[2] = {16.5, 16.0 + 37.0 / 256}, py[2] = {16.5, 15.0 + 101.0 / 256};
    int s, p, c, w;
    (void)state;
    for (s = 0; s < 9; s++)
        for (p = 0; p < 2; p++) {
            int dx = slope[s][0], dy = slope[s][1];
            int big = abs(dx) > abs(dy) ? abs(dx) : abs(dy);
            /* half-length 13 pixels along the longer axis, on the 1/256 grid */
            double t1 = floor(13.0 * SUB / big) / SUB, t2 = floor(12.0 * SUB / big) / SUB;
            double a[2] = {px[p] - t1 * dx, py[p] - t1 * dy},
                   b[2] = {px[p] + t1 * dx, py[p] + t1 * dy};
            double q[2] = {px[p] - t2 * dy, py[p] + t2 * dx};
            for (w = 0; w < 2; w++) {
                double v[6];
                v[0] = a[0];
                v[1] = a[1];
                v[2 + 2 * w] = b[0];
                v[3 + 2 * w] = b[1];
                v[4 - 2 * w] = q[0];
                v[5 - 2 * w] = q[1];
                for (c = 0; c < 3; c++)
                    assert_true(check_coverage(counts[c], v) > 0);
            }
        }
}

/* Two triangles sharing an edge (a quad's diagonal: slanted, and vertical on the sample grid
 * x = 16.5, where the 16-sample pattern's sample 9 lies on it): every sample is covered by at
 * most one, and their union is the quad's own coverage, from the quad's four edges (the shared
 * edge is interior to it). Drawn into two targets, so a sample covered twice would show. */
static void test_shared_edge_once(void **state) {
    static const double quads[2][8] = {
        {3.25, 2.125, 28.75, 5.875, 25.0625, 29.375, 4.1875, 26.8125},
        {16.5, 2.0, 29.0, 15.0, 16.5, 30.0, 3.0, 14.5}};
    static const int counts[3] = {4, 8, 16};
    int q, c, x, y, k;
    (void)state;
    for (q = 0; q < 2; q++)
        for (c = 0; c < 3; c++) {
            const double *Q = quads[q];
            const double a[6] = {Q[0], Q[1], Q[2], Q[3], Q[4], Q[5]};
            const double b[6] = {Q[0], Q[1], Q[4], Q[5], Q[6], Q[7]};
            const double a2[6] = {Q[4], Q[5], Q[6], Q[7], Q[0], Q[1]}; /* for ref_fixed */
            int64_t X[4], Y[4], X2[3], Y2[3];
            int n = counts[c];
            phong_target ta, tb;
            phong_stats sa, sb;
            long total = 0;
            memset(&sa, 0, sizeof sa);
            memset(&sb, 0, sizeof sb);
            ms_make(&ta, 32, 32, n, phong_v3(0, 0, 0));
            ms_make(&tb, 32, 32, n, phong_v3(0, 0, 0));
            draw_tri(&ta, a, 0.0f, phong_v3(1, 1, 1), &sa);
            draw_tri(&tb, b, 0.0f, phong_v3(1, 1, 1), &sb);
            ref_fixed(a, X, Y);
            ref_fixed(a2, X2, Y2);
            X[3] = X2[1];
            Y[3] = Y2[1];
            for (y = 0; y < 32; y++)
                for (x = 0; x < 32; x++)
                    for (k = 0; k < n; k++) {
                        int in = ref_poly_in(X, Y, 4, sample_x(x, k, n), sample_y(y, k, n));
                        int ca = sample_red(&ta, x, y, k) != 0.0f;
                        int cb = sample_red(&tb, x, y, k) != 0.0f;
                        assert_false(ca && cb);
                        if (ca + cb != in)
                            fail_msg("quad %d, %d samples, pixel (%d, %d) sample %d: %d + %d, "
                                     "expected %d",
                                     q, n, x, y, k, ca, cb, in);
                        total += in;
                    }
            assert_int_equal(sa.pixels + sb.pixels, total);
            assert_true(total > 300 * n);
            phong_target_destroy(&ta);
            phong_target_destroy(&tb);
        }
}

/* ---- resolve -----------------------------------------------------------------------------------
 */

/* A triangle of colour T on a background B: every resolved pixel is (c T + (S - c) B) / S for
 * its c covered samples (counted by ref_in), exactly: T and B have few bits, so each partial
 * sum and the product with 1/S are exact in float. rgba8 is that value in 8 bits; depth is the
 * nearest sample's: the triangle's depth where any sample is covered, else the clear's. */
static void test_resolve_fraction(void **state) {
    static const int counts[3] = {4, 8, 16};
    const double v[6] = {2.25, 3.0625, 29.5, 9.75, 11.0, 30.125};
    const phong_vec3 T = phong_v3(1.0f, 0.5f, 0.75f), B = phong_v3(0.25f, 0.0f, 0.5f);
    int c, x, y, k;
    (void)state;
    for (c = 0; c < 3; c++) {
        int n = counts[c];
        phong_target t;
        int64_t X[3], Y[3];
        assert_int_equal(
            phong_target_create_samples(
                &t, 32, 32, PHONG_BUFFER_RGB | PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH, n),
            PHONG_OK);
        phong_target_clear(&t, B, 1.0f);
        draw_tri(&t, v, 0.0f, T, NULL); /* NDC z 0: depth 0.5 */
        assert_int_equal(phong_target_resolve(&t), PHONG_OK);
        ref_fixed(v, X, Y);
        for (y = 0; y < 32; y++)
            for (x = 0; x < 32; x++) {
                int cov = 0, i = y * 32 + x;
                double want[3];
                for (k = 0; k < n; k++)
                    cov += ref_in(X, Y, sample_x(x, k, n), sample_y(y, k, n));
                want[0] = (cov * (double)T.x + (n - cov) * (double)B.x) / n;
                want[1] = (cov * (double)T.y + (n - cov) * (double)B.y) / n;
                want[2] = (cov * (double)T.z + (n - cov) * (double)B.z) / n;
                for (k = 0; k < 3; k++) {
                    assert_true((double)t.rgb[3 * i + k] == want[k]);
                    assert_int_equal(t.rgba8[4 * i + k], (int)(want[k] * 255.0 + 0.5));
                }
                assert_int_equal(t.rgba8[4 * i + 3], 255);
                assert_true(t.depth[i] == (cov ? 0.5f : 1.0f));
            }
        phong_target_destroy(&t);
    }
}

/* Alpha is coverage: on a clear of alpha a0, two triangles sharing an edge (drawn one after the
 * other, so pixels on the edge go from state 0 to 3 and then stay 3 or fill up), a pixel's alpha
 * is the mean of its samples' alphas, 255 for a sample either triangle covers and a0 for the
 * others, rounded to nearest, halves up: floor(mean + 1/2). Counted with ref_in, per sample. On
 * a clear of alpha 0 with 4 samples, 2 covered gives 128 (127.5 rounded up); the test sees it. */
static void test_resolve_alpha_coverage(void **state) {
    static const int counts[3] = {4, 8, 16};
    static const float clear_alpha[2] = {0.0f, 0.5f}; /* 0 and 128 in 8 bits */
    const double a[6] = {2.25, 3.0625, 29.5, 9.75, 11.0, 30.125};
    const double b[6] = {2.25, 3.0625, 11.0, 30.125, 0.5, 31.5}; /* shares a's edge 0-2 */
    int c, ca, x, y, k, seen_half = 0, seen_mixed = 0;
    (void)state;
    for (ca = 0; ca < 2; ca++)
        for (c = 0; c < 3; c++) {
            int n = counts[c];
            const int a0 = ca ? 128 : 0;
            phong_target t;
            int64_t XA[3], YA[3], XB[3], YB[3];
            assert_int_equal(
                phong_target_create_samples(
                    &t, 32, 32, PHONG_BUFFER_RGB | PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH, n),
                PHONG_OK);
            assert_non_null(t.sample_alpha);
            phong_target_clear_rgba(&t, phong_v3(0, 0, 0), clear_alpha[ca], 1.0f);
            draw_tri(&t, a, 0.0f, phong_v3(1, 1, 1), NULL);
            draw_tri(&t, b, 0.0f, phong_v3(0.5f, 0.5f, 0.5f), NULL);
            assert_int_equal(phong_target_resolve(&t), PHONG_OK);
            ref_fixed(a, XA, YA);
            ref_fixed(b, XB, YB);
            for (y = 0; y < 32; y++)
                for (x = 0; x < 32; x++) {
                    int cov = 0, ina = 0, i = y * 32 + x, want;
                    for (k = 0; k < n; k++) {
                        int64_t sx = sample_x(x, k, n), sy = sample_y(y, k, n);
                        int hit_a = ref_in(XA, YA, sx, sy), hit_b = ref_in(XB, YB, sx, sy);
                        assert_false(hit_a && hit_b); /* watertight: never both */
                        cov += hit_a || hit_b;
                        ina += hit_a;
                    }
                    want = (int)floor((cov * 255.0 + (n - cov) * a0) / n + 0.5);
                    if (t.rgba8[4 * i + 3] != want)
                        fail_msg("samples %d, clear alpha %d, pixel (%d, %d): %d covered, alpha "
                                 "%d, expected %d",
                                 n, a0, x, y, cov, t.rgba8[4 * i + 3], want);
                    seen_half += n == 4 && a0 == 0 && cov == 2 && want == 128;
                    seen_mixed += cov == n && ina > 0 && ina < n; /* filled by both */
                }
            phong_target_destroy(&t);
        }
    assert_true(seen_half > 0);
    assert_true(seen_mixed > 0);
}

/* rgba8's colour is straight alpha: over a transparent red clear, a partly covered pixel of a
 * flat grey (0.5) triangle has the triangle's colour (the alpha-weighted mean of its samples:
 * 255 k 0.5 / (255 k) = 0.5 exactly, 128 in 8 bits) and the coverage as alpha, while rgb keeps
 * the plain mean, red included ((k 0.5 + (n - k) 1) / n in red). Over an opaque red clear the
 * alphas are all 255 and rgba8 is the plain mean, red bleeding in as before. */
static void test_resolve_straight_alpha(void **state) {
    const double a[6] = {2.25, 3.0625, 29.5, 9.75, 11.0, 30.125};
    int op, x, y, k, seen = 0;
    (void)state;
    for (op = 0; op < 2; op++) {
        phong_target t;
        int64_t XA[3], YA[3];
        assert_int_equal(
            phong_target_create_samples(
                &t, 32, 32, PHONG_BUFFER_RGB | PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH, 4),
            PHONG_OK);
        phong_target_clear_rgba(&t, phong_v3(1, 0, 0), op ? 1.0f : 0.0f, 1.0f);
        draw_tri(&t, a, 0.0f, phong_v3(0.5f, 0.5f, 0.5f), NULL);
        assert_int_equal(phong_target_resolve(&t), PHONG_OK);
        ref_fixed(a, XA, YA);
        for (y = 0; y < 32; y++)
            for (x = 0; x < 32; x++) {
                int cov = 0, i = y * 32 + x;
                const unsigned char *px = t.rgba8 + 4 * i;
                double red;
                for (k = 0; k < 4; k++)
                    cov += ref_in(XA, YA, sample_x(x, k, 4), sample_y(y, k, 4));
                if (cov == 0 || cov == 4)
                    continue;
                seen++;
                red = (cov * 0.5 + (4 - cov) * 1.0) / 4.0; /* the plain mean's red */
                assert_true(fabs(t.rgb[3 * i] - red) < 1e-6);
                assert_true(fabs(t.rgb[3 * i + 1] - cov * 0.5 / 4.0) < 1e-6);
                if (op) { /* opaque: the plain mean */
                    assert_int_equal(px[0], (int)floor(red * 255.0 + 0.5));
                    assert_int_equal(px[3], 255);
                } else { /* transparent: the triangle's colour, coverage as alpha */
                    assert_int_equal(px[0], 128);
                    assert_int_equal(px[1], 128);
                    assert_int_equal(px[2], 128);
                    assert_int_equal(px[3], (int)floor(cov * 255.0 / 4.0 + 0.5));
                }
            }
        phong_target_destroy(&t);
    }
    assert_true(seen > 0);
}

/* Samples a caller wrote (state 1) resolve to the mean of their sample_alpha bytes, rounded half
 * up: 255, 0, 0, 0 -> 63.75 -> 64; 255, 255, 0, 1 -> 127.75 -> 128; without sample_alpha 255. */
static void test_resolve_caller_alpha(void **state) {
    static const unsigned char sa[2][4] = {{255, 0, 0, 0}, {255, 255, 0, 1}};
    static const int want[2] = {64, 128};
    phong_target t;
    int j, k;
    (void)state;
    assert_int_equal(phong_target_create_samples(&t, 2, 1, PHONG_BUFFER_RGBA8, 4), PHONG_OK);
    phong_target_clear(&t, phong_v3(0, 0, 0), 1.0f);
    for (j = 0; j < 2; j++) {
        for (k = 0; k < 4; k++) {
            t.sample_alpha[4 * j + k] = sa[j][k];
            t.sample_rgb[3 * (4 * j + k)] = 0.25f;
            t.sample_rgb[3 * (4 * j + k) + 1] = 0.0f;
            t.sample_rgb[3 * (4 * j + k) + 2] = 0.0f;
        }
        t.sample_state[j] = 1;
    }
    assert_int_equal(phong_target_resolve(&t), PHONG_OK);
    for (j = 0; j < 2; j++) {
        assert_int_equal(t.rgba8[4 * j], 64); /* 0.25 * 255 + 0.5 = 64.25 */
        assert_int_equal(t.rgba8[4 * j + 3], want[j]);
    }
    t.sample_state[0] = 1; /* without sample alphas: 255 */
    free(t.sample_alpha);
    t.sample_alpha = NULL;
    assert_int_equal(phong_target_resolve(&t), PHONG_OK);
    assert_int_equal(t.rgba8[3], 255);
    phong_target_destroy(&t);
}

/* The draw resolves the pixels it touches; phong_target_resolve(_rect) resolves those of state 1
 * (samples a caller wrote), into state 3, with the same bits, and touches only its rectangle:
 * here the draw's partly covered pixels are set back to state 1 with a wrong colour, and
 * rectangles that tile the target give the draw's pixels again. */
static void test_resolve_rect(void **state) {
    const double v[6] = {1.5, 2.0, 30.25, 12.0, 9.0, 31.0};
    phong_target a;
    float rgb[32 * 32 * 3];
    unsigned char rgba8[32 * 32 * 4];
    int x0, y0, i, partial = 0;
    (void)state;
    assert_int_equal(
        phong_target_create_samples(&a, 32, 32, PHONG_BUFFER_RGB | PHONG_BUFFER_RGBA8, 8),
        PHONG_OK);
    a.srgb = 1;
    phong_target_clear(&a, phong_v3(0.1f, 0.2f, 0.3f), 1.0f);
    draw_tri(&a, v, 0.0f, phong_v3(0.9f, 0.6f, 0.3f), NULL);
    memcpy(rgb, a.rgb, sizeof rgb);
    memcpy(rgba8, a.rgba8, sizeof rgba8);
    for (i = 0; i < 32 * 32; i++)
        if (a.sample_state[i] == 3) {
            a.sample_state[i] = 1;
            a.rgb[3 * i] = -1.0f;
            a.rgba8[4 * i] = 7;
            partial++;
        }
    assert_true(partial > 20);
    assert_int_equal(phong_target_resolve_rect(&a, 0, 0, 16, 8), PHONG_OK);
    for (i = 0; i < 32 * 32; i++) {
        int in = i % 32 < 16 && i / 32 < 8;
        if (a.sample_state[i] == 1) {
            assert_false(in);
            assert_true(a.rgb[3 * i] == -1.0f && a.rgba8[4 * i] == 7);
        } else {
            assert_memory_equal(a.rgb + 3 * i, rgb + 3 * i, 3 * sizeof(float));
            assert_memory_equal(a.rgba8 + 4 * i, rgba8 + 4 * i, 4);
        }
    }
    for (y0 = 0; y0 < 32; y0 += 12)
        for (x0 = -5; x0 < 32; x0 += 7) /* clamped to the target */
            assert_int_equal(phong_target_resolve_rect(&a, x0, y0, x0 + 7, y0 + 12), PHONG_OK);
    assert_memory_equal(a.rgb, rgb, sizeof rgb);
    assert_memory_equal(a.rgba8, rgba8, sizeof rgba8);
    for (i = 0; i < 32 * 32; i++)
        assert_int_not_equal(a.sample_state[i], 1);
    phong_target_destroy(&a);
}

/* ---- shading -----------------------------------------------------------------------------------
 */

/* A lit scene: a sphere (Phong, Gouraud or flat) and a plane, perspective, spot and point lights.
 */
typedef struct scene {
    phong_mesh ball, ground;
    phong_material mat;
    phong_light lights[2];
    phong_lighting env;
    phong_render r[2];
} scene;

static void scene_make(scene *s, phong_shading mode) {
    int j;
    assert_int_equal(phong_mesh_sphere(&s->ball, 24, 12), PHONG_OK);
    assert_int_equal(phong_mesh_plane(&s->ground, 4, 4), PHONG_OK);
    s->mat = phong_material_plastic();
    s->lights[0] = phong_light_directional(phong_v3(-1, 2, 1), phong_v3(1, 1, 1), 0.8f);
    s->lights[1] = phong_light_spot(phong_v3(0, 3, 1), phong_v3(0, -1, 0), 8.0f,
                                    phong_v3(1, 0.9f, 0.7f), 0.7f);
    s->env = phong_lighting_defaults();
    s->env.ambient = phong_v3(0.2f, 0.2f, 0.2f);
    s->env.lights = s->lights;
    s->env.light_count = 2;
    for (j = 0; j < 2; j++) {
        s->r[j] = phong_render_defaults();
        s->r[j].shading = mode;
        s->r[j].cull = PHONG_CULL_BACK;
        s->r[j].view =
            phong_mat4_look_at(phong_v3(0.3f, 1.2f, 3.5f), phong_v3(0, 0, 0), phong_v3(0, 1, 0));
        s->r[j].projection = phong_mat4_perspective(0.9f, 1.5f, 0.5f, 20.0f);
    }
    s->r[1].model = phong_mat4_mul(phong_mat4_translate(phong_v3(0, -1, 0)),
                                   phong_mat4_mul(phong_mat4_rotate(-1.5707963f, phong_v3(1, 0, 0)),
                                                  phong_mat4_scale(phong_v3(3, 3, 1))));
}

static void scene_draw(scene *s, phong_target *t) {
    assert_int_equal(phong_draw(t, &s->ball, &s->mat, &s->env, &s->r[0], NULL), PHONG_OK);
    assert_int_equal(phong_draw(t, &s->ground, &s->mat, &s->env, &s->r[1], NULL), PHONG_OK);
}

static void scene_free(scene *s) {
    phong_mesh_free(&s->ball);
    phong_mesh_free(&s->ground);
}

/* One sample (samples 1, or 0 set by hand) is the plain target, bit for bit. */
static void test_one_sample_identical(void **state) {
    const unsigned bufs = PHONG_BUFFER_RGB | PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH;
    phong_target a, b;
    scene s;
    int mode;
    (void)state;
    for (mode = 1; mode <= 3; mode++) {
        scene_make(&s, (phong_shading)mode);
        assert_int_equal(phong_target_create(&a, 72, 48, bufs), PHONG_OK);
        assert_int_equal(phong_target_create_samples(&b, 72, 48, bufs, 1), PHONG_OK);
        phong_target_clear(&a, phong_v3(0.1f, 0, 0), 1.0f);
        phong_target_clear(&b, phong_v3(0.1f, 0, 0), 1.0f);
        scene_draw(&s, &a);
        scene_draw(&s, &b);
        assert_int_equal(phong_target_resolve(&b), PHONG_OK);
        assert_memory_equal(a.rgb, b.rgb, 72 * 48 * 3 * sizeof(float));
        assert_memory_equal(a.rgba8, b.rgba8, 72 * 48 * 4);
        assert_memory_equal(a.depth, b.depth, 72 * 48 * sizeof(float));
        phong_target_destroy(&a);
        phong_target_destroy(&b);
        scene_free(&s);
    }
}

/* Shading once per pixel per triangle, at the centre: in a multisampled target, every sample of
 * a pixel whose centre the one-sample target covered with the same triangle has that pixel's
 * colour bit for bit (for one triangle, each covered sample of such a pixel); a pixel all of
 * whose samples are covered resolves to it exactly (the mean of equal values, summed pairwise). */
static void test_centre_shading_bits(void **state) {
    static const int counts[3] = {4, 8, 16};
    phong_vec3 pos[3], nrm[3];
    unsigned idx[3] = {0, 1, 2};
    phong_mesh m;
    phong_material mat = phong_material_plastic();
    phong_light L = phong_light_positional(phong_v3(0.3f, 0.6f, 2.0f), phong_v3(1, 1, 1), 1.0f);
    phong_lighting env = phong_lighting_defaults();
    int c, mode, x, y, k, full = 0;
    (void)state;
    pos[0] = phong_v3(-0.83f, -0.71f, 0.1f);
    pos[1] = phong_v3(0.91f, -0.37f, -0.2f);
    pos[2] = phong_v3(-0.12f, 0.88f, 0.3f);
    nrm[0] = phong_v3(-0.4f, -0.3f, 1);
    nrm[1] = phong_v3(0.5f, -0.2f, 1);
    nrm[2] = phong_v3(0.0f, 0.6f, 1);
    memset(&m, 0, sizeof m);
    m.positions = pos;
    m.normals = nrm;
    m.vertex_count = 3;
    m.indices = idx;
    m.triangle_count = 1;
    env.ambient = phong_v3(0.1f, 0.1f, 0.1f);
    env.lights = &L;
    env.light_count = 1;
    for (mode = 1; mode <= 3; mode++)
        for (c = 0; c < 3; c++) {
            phong_render r = render_mode((phong_shading)mode);
            phong_target a, b;
            int n = counts[c];
            assert_int_equal(phong_target_create(&a, 40, 40, PHONG_BUFFER_RGB), PHONG_OK);
            assert_int_equal(phong_target_create_samples(&b, 40, 40, PHONG_BUFFER_RGB, n),
                             PHONG_OK);
            phong_target_clear(&a, phong_v3(-1, -1, -1), 1.0f); /* no shaded colour is negative */
            phong_target_clear(&b, phong_v3(-1, -1, -1), 1.0f);
            assert_int_equal(phong_draw(&a, &m, &mat, &env, &r, NULL), PHONG_OK);
            assert_int_equal(phong_draw(&b, &m, &mat, &env, &r, NULL), PHONG_OK);
            assert_int_equal(phong_target_resolve(&b), PHONG_OK);
            for (y = 0; y < 40; y++)
                for (x = 0; x < 40; x++) {
                    const float *p = a.rgb + 3 * (y * 40 + x);
                    int cov = 0;
                    for (k = 0; k < n; k++) {
                        const float *sm = sample_col(&b, (size_t)(y * 40 + x), k);
                        if (sm[0] < 0.0f)
                            continue;
                        cov++;
                        assert_true(isfinite(sm[0]) && sm[1] >= 0 && sm[2] >= 0);
                        if (p[0] >= 0.0f)
                            assert_memory_equal(sm, p, 3 * sizeof(float));
                    }
                    if (cov == n && p[0] >= 0.0f) {
                        assert_memory_equal(b.rgb + 3 * (y * 40 + x), p, 3 * sizeof(float));
                        full++;
                    }
                }
            phong_target_destroy(&a);
            phong_target_destroy(&b);
        }
    assert_true(full > 9 * 300); /* the interior was seen, in each of the 9 runs */
}

/* Depth per sample: a far triangle drawn after a near one that overlaps it keeps exactly the
 * samples the near one does not cover, per sample along the near one's edges; then the near
 * one drawn again over the far one changes nothing. */
static void test_sample_depth(void **state) {
    static const int counts[3] = {4, 8, 16};
    const double nearv[6] = {4.125, 3.5, 27.0625, 14.25, 10.5, 28.75};
    const double farv[6] = {1.0, 1.0, 31.0, 1.0, 16.0, 31.0};
    int c, x, y, k;
    (void)state;
    for (c = 0; c < 3; c++) {
        int n = counts[c];
        phong_target t;
        int64_t X[3], Y[3], FX[3], FY[3];
        ms_make(&t, 32, 32, n, phong_v3(0, 0, 0));
        draw_tri(&t, nearv, -0.5f, phong_v3(1, 1, 1), NULL);
        draw_tri(&t, farv, 0.5f, phong_v3(0.5f, 0.5f, 0.5f), NULL);
        draw_tri(&t, nearv, -0.5f, phong_v3(0.25f, 0.25f, 0.25f), NULL); /* not nearer: fails */
        ref_fixed(nearv, X, Y);
        ref_fixed(farv, FX, FY);
        for (y = 0; y < 32; y++)
            for (x = 0; x < 32; x++)
                for (k = 0; k < n; k++) {
                    int64_t sx = sample_x(x, k, n), sy = sample_y(y, k, n);
                    float want = ref_in(X, Y, sx, sy) ? 1.0f : ref_in(FX, FY, sx, sy) ? 0.5f : 0.0f;
                    assert_true(sample_red(&t, x, y, k) == want);
                }
        phong_target_destroy(&t);
    }
}

/* The depth flags per sample: with PHONG_NO_DEPTH_WRITE the sample depths stay the clear's (a
 * second triangle behind the first still draws), with PHONG_NO_DEPTH_TEST a triangle behind
 * covers the first on all its samples. */
static void test_sample_depth_flags(void **state) {
    const double a[6] = {4.125, 3.5, 27.0625, 14.25, 10.5, 28.75};
    const double b[6] = {1.0, 1.0, 31.0, 1.0, 16.0, 31.0};
    phong_vec3 pos[3];
    unsigned idx[3] = {0, 1, 2};
    phong_mesh m;
    phong_lighting env = env_ambient();
    int f, x, y, k, q;
    (void)state;
    for (f = 0; f < 2; f++) {
        const unsigned flag = f == 0 ? PHONG_NO_DEPTH_WRITE : PHONG_NO_DEPTH_TEST;
        phong_target t;
        int64_t AX[3], AY[3], BX[3], BY[3];
        ms_make(&t, 32, 32, 8, phong_v3(0, 0, 0));
        for (q = 0; q < 2; q++) {
            const double *v = q == 0 ? a : b;
            phong_material mat = mat_solid(q == 0 ? 1.0f : 0.5f, 0, 0);
            phong_render r = render_mode(PHONG_SHADING_FLAT);
            r.flags = q == 0 ? flag : 0u; /* the second is drawn with both on */
            if (f == 1)
                r.flags = flag;
            for (k = 0; k < 3; k++)
                pos[k] =
                    phong_v3(ndc_x(v[2 * k], 32), ndc_y(v[2 * k + 1], 32), q == 0 ? -0.5f : 0.5f);
            memset(&m, 0, sizeof m);
            m.positions = pos;
            m.vertex_count = 3;
            m.indices = idx;
            m.triangle_count = 1;
            assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, NULL), PHONG_OK);
        }
        ref_fixed(a, AX, AY);
        ref_fixed(b, BX, BY);
        for (y = 0; y < 32; y++)
            for (x = 0; x < 32; x++)
                for (k = 0; k < 8; k++) {
                    int64_t sx = sample_x(x, k, 8), sy = sample_y(y, k, 8);
                    int ina = ref_in(AX, AY, sx, sy), inb = ref_in(BX, BY, sx, sy);
                    /* no depth written by a (f 0), or no test at all (f 1): b wins where it is */
                    float want = inb ? 0.5f : ina ? 1.0f : 0.0f;
                    assert_true(sample_red(&t, x, y, k) == want);
                }
        phong_target_destroy(&t);
    }
}

/* ---- tiles and jobs ------------------------------------------------------------------------- */

/* A job split into tiles and parts, its tiles run in any order (and each tile resolved on its
 * own), gives phong_draw's samples and resolved pixels bit for bit, in every mode. */
static void test_msaa_jobs_match_draw(void **state) {
    const unsigned bufs = PHONG_BUFFER_RGB | PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH;
    const int W = 75, H = 50, n = 4;
    phong_target a, b;
    scene s;
    int mode, j, i;
    (void)state;
    for (mode = 1; mode <= 3; mode++) {
        phong_job_desc d;
        phong_job *job[2];
        phong_stats sa, sb;
        scene_make(&s, (phong_shading)mode);
        assert_int_equal(phong_target_create_samples(&a, W, H, bufs, n), PHONG_OK);
        assert_int_equal(phong_target_create_samples(&b, W, H, bufs, n), PHONG_OK);
        a.srgb = b.srgb = 1;
        phong_target_clear(&a, phong_v3(0.1f, 0, 0.2f), 1.0f);
        memset(&sa, 0, sizeof sa);
        memset(&sb, 0, sizeof sb);
        assert_int_equal(phong_draw(&a, &s.ball, &s.mat, &s.env, &s.r[0], &sa), PHONG_OK);
        assert_int_equal(phong_draw(&a, &s.ground, &s.mat, &s.env, &s.r[1], &sa), PHONG_OK);
        assert_int_equal(phong_target_resolve(&a), PHONG_OK);
        memset(&d, 0, sizeof d);
        d.tile_width = 16;
        d.tile_height = 8;
        d.parts = 3;
        assert_int_equal(phong_job_begin(&job[0], &b, &s.ball, &s.mat, &s.env, &s.r[0], &d),
                         PHONG_OK);
        assert_int_equal(phong_job_begin(&job[1], &b, &s.ground, &s.mat, &s.env, &s.r[1], &d),
                         PHONG_OK);
        for (j = 0; j < 2; j++)
            for (i = 0; i < 3; i++)
                assert_int_equal(phong_job_vertices(job[j], 2 - i), PHONG_OK);
        for (j = 0; j < 2; j++)
            for (i = 0; i < 3; i++)
                assert_int_equal(phong_job_triangles(job[j], i), PHONG_OK);
        for (i = phong_job_tile_count(job[0]) - 1; i >= 0; i--) { /* backwards */
            int tx = i % 5 * 16, ty = i / 5 * 8;
            phong_target_clear_rect(&b, tx, ty, tx + 16, ty + 8, phong_v3(0.1f, 0, 0.2f), 1.0f);
            for (j = 0; j < 2; j++)
                assert_int_equal(phong_job_tile(job[j], i), PHONG_OK);
            assert_int_equal(phong_target_resolve_rect(&b, tx, ty, tx + 16, ty + 8), PHONG_OK);
        }
        for (j = 0; j < 2; j++)
            phong_job_end(job[j], &sb);
        assert_int_equal(sa.pixels, sb.pixels);
        assert_true(sa.pixels > 0);
        assert_same_samples(&a, &b);
        assert_memory_equal(a.rgb, b.rgb, (size_t)(W * H * 3) * sizeof(float));
        assert_memory_equal(a.rgba8, b.rgba8, (size_t)(W * H * 4));
        assert_memory_equal(a.depth, b.depth, (size_t)(W * H) * sizeof(float));
        phong_target_destroy(&a);
        phong_target_destroy(&b);
        scene_free(&s);
    }
}

/* A triangle smaller than a pixel, between the pixel centres, reaches samples only: a job bins
 * it to the tile of those samples (the box is widened by the samples' reach). */
static void test_job_subpixel_triangle(void **state) {
    /* inside pixel (16, 16) = [16, 17)^2, left of and above its centre (16.5, 16.5): covers
     * the 4-sample pattern's sample 0 at (16.375, 16.125) and no pixel centre */
    const double v[6] = {16.25, 16.0625, 16.4375, 16.0625, 16.3125, 16.25};
    phong_vec3 pos[3];
    unsigned idx[3] = {0, 1, 2};
    phong_mesh m;
    phong_material mat = mat_solid(1, 1, 1);
    phong_lighting env = env_ambient();
    phong_render r = render_mode(PHONG_SHADING_FLAT);
    phong_job_desc d;
    phong_job *job;
    phong_target t;
    int k, i;
    (void)state;
    ms_make(&t, 32, 32, 4, phong_v3(0, 0, 0));
    for (k = 0; k < 3; k++)
        pos[k] = phong_v3(ndc_x(v[2 * k], 32), ndc_y(v[2 * k + 1], 32), 0.0f);
    memset(&m, 0, sizeof m);
    m.positions = pos;
    m.vertex_count = 3;
    m.indices = idx;
    m.triangle_count = 1;
    memset(&d, 0, sizeof d);
    d.tile_width = d.tile_height = 8;
    assert_int_equal(phong_job_begin(&job, &t, &m, &mat, &env, &r, &d), PHONG_OK);
    assert_int_equal(phong_job_vertices(job, 0), PHONG_OK);
    assert_int_equal(phong_job_triangles(job, 0), PHONG_OK);
    for (i = 0; i < phong_job_tile_count(job); i++)
        assert_int_equal(phong_job_tile(job, i), PHONG_OK);
    phong_job_end(job, NULL);
    for (k = 0; k < 4; k++)
        assert_true(sample_red(&t, 16, 16, k) == (k == 0 ? 1.0f : 0.0f));
    assert_int_equal(phong_target_resolve(&t), PHONG_OK);
    assert_true(t.rgb[3 * (16 * 32 + 16)] == 0.25f);
    phong_target_destroy(&t);
}

/* Two triangles past every edge of the target (at NDC depth z, so window
 * depth (z + 1) / 2 = 0.25 at z = -0.5, exactly): every pixel covered, state
 * 2 (3 on the shared edge) with that depth, every sample's depth it too, the
 * colour the material's;
 * then a second pair behind it (z = 0.5) changes nothing, and a third in
 * front (z = -0.75) covers it all again. The interior's whole-pixel blocks
 * run to the last pixel of the buffers (sanitizer builds read past nothing). */
static void test_whole_target(void **state) {
    static const int counts[3] = {4, 8, 16};
    static const int sizes[3][2] = {{32, 17}, {13, 9}, {40, 3}};
    const double a[6] = {-5, -5, 80, -5, -5, 60}, b[6] = {80, -5, 80, 60, -5, 60};
    int c, z, i, k;
    (void)state;
    for (c = 0; c < 3; c++)
        for (z = 0; z < 3; z++) {
            const int w = sizes[z][0], h = sizes[z][1], n = counts[c];
            phong_target t;
            ms_make(&t, w, h, n, phong_v3(0, 0, 0));
            draw_tri(&t, a, -0.5f, phong_v3(1, 0, 0), NULL);
            draw_tri(&t, b, -0.5f, phong_v3(1, 0, 0), NULL);
            draw_tri(&t, a, 0.5f, phong_v3(0, 1, 0), NULL); /* behind: fails everywhere */
            draw_tri(&t, b, 0.5f, phong_v3(0, 1, 0), NULL);
            for (i = 0; i < w * h; i++) { /* 3: on the pair's shared edge */
                assert_true(t.sample_state[i] == 2 || t.sample_state[i] == 3);
                assert_true(t.depth[i] == 0.25f && t.rgb[3 * i] == 1.0f &&
                            t.rgb[3 * i + 1] == 0.0f);
                for (k = 0; k < n; k++)
                    assert_true(t.sample_depth[(size_t)i * (size_t)n + (size_t)k] == 0.25f);
            }
            draw_tri(&t, a, -0.75f, phong_v3(0, 0, 1), NULL); /* in front: their own depths */
            draw_tri(&t, b, -0.75f, phong_v3(0, 0, 1), NULL);
            for (i = 0; i < w * h; i++)
                assert_true((t.sample_state[i] == 2 || t.sample_state[i] == 3) &&
                            t.depth[i] == 0.125f && t.rgb[3 * i + 2] == 1.0f &&
                            t.rgb[3 * i] == 0.0f);
            phong_target_destroy(&t);
        }
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_whole_target),
        cmocka_unit_test(test_sample_offsets),
        cmocka_unit_test(test_bad_sample_counts),
        cmocka_unit_test(test_horizontal_edge_by_hand),
        cmocka_unit_test(test_slopes_exact),
        cmocka_unit_test(test_shared_edge_once),
        cmocka_unit_test(test_resolve_fraction),
        cmocka_unit_test(test_resolve_alpha_coverage),
        cmocka_unit_test(test_resolve_straight_alpha),
        cmocka_unit_test(test_resolve_caller_alpha),
        cmocka_unit_test(test_resolve_rect),
        cmocka_unit_test(test_one_sample_identical),
        cmocka_unit_test(test_centre_shading_bits),
        cmocka_unit_test(test_sample_depth),
        cmocka_unit_test(test_sample_depth_flags),
        cmocka_unit_test(test_msaa_jobs_match_draw),
        cmocka_unit_test(test_job_subpixel_triangle),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
