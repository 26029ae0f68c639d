/* test_raster.c - coverage (pixel centres, top-left rule, watertightness),
 * slivers), depth test, culling, degenerate triangles, scissor tiles (the
 * same bits whatever the split), index and count errors, framing (a mesh's
 * box and a camera fitted to it). Clipping is in
 * test_clipping.c, non-finite and extreme input in test_extreme.c, NULL
 * arguments in test_usage.c.
 *
 * Coverage is read from a float rgb target cleared to 0 and drawn with flat
 * shading and a material whose colour is exactly known (ka = 1, kd = ks = 0,
 * Ia = 1: the colour is Cd, bit for bit), so "covered" is rgb != 0.
 *
 * With all matrices identity (zero phong_render) positions are NDC; a pixel-
 * space point (px, py) of a W x H target is NDC (2 px / W - 1, 1 - 2 py / H).
 * Every pixel-space coordinate used for an exact count is a multiple of 1/256
 * (often of 1/2) and the targets are 16..64 pixels wide, so that NDC value is
 * exact in float, the library's screen position (ndc * 0.5 + 0.5) * W is
 * exact in double and its 1/256 snapping changes nothing: the expected
 * coverage is then exact, and is asserted exactly (no tolerance).
 *
 * Expected coverage comes either from hand counts (in the comments) or from
 * ref_covers(), an edge-function rasterizer written from the fill rule of
 * the manual (phong.h, CONVENTIONS: centre inside, or on an edge that is a
 * left edge or a horizontal top edge) in exact integer arithmetic, independent of the
 * library's scanline edge walking. */
#include "test_draw.h"

#include <float.h>

#define SUB 256 /* the documented 1/256-pixel vertex snapping */

/* ---- helpers --------------------------------------------------------------------------------- */

static float ndc_x(double px, int w) {
    return (float)(2.0 * px / w - 1.0);
}

static float ndc_y(double py, int h) {
    return (float)(1.0 - 2.0 * py / h);
}

/* Draws one triangle given in pixel space (v = x0 y0 x1 y1 x2 y2) at NDC depth z. */
static phong_error draw_px_tri(phong_target *t, const double v[6], float z, const phong_render *r,
                               phong_stats *st) {
    phong_vec3 pos[3];
    unsigned idx[3] = {0, 1, 2};
    phong_mesh m;
    phong_material mat = mat_solid(1.0f, 1.0f, 1.0f);
    phong_lighting env = env_ambient();
    int k;
    for (k = 0; k < 3; k++)
        pos[k] = phong_v3(ndc_x(v[2 * k], t->width), ndc_y(v[2 * k + 1], t->height), z);
    m = mesh_positions(pos, 3, idx, 1);
    return phong_draw(t, &m, &mat, &env, r, st);
}

/* Coverage of one triangle: mask[i] = 1 where it was drawn (target cleared first). */
static long cover_px_tri(phong_target *t, const double v[6], unsigned char *mask) {
    phong_render r = flat_render();
    phong_stats st;
    long n = 0;
    int i, np = t->width * t->height;
    memset(&st, 0, sizeof st);
    phong_target_clear(t, phong_v3(0.0f, 0.0f, 0.0f), 1.0f);
    assert_int_equal(draw_px_tri(t, v, 0.0f, &r, &st), PHONG_OK);
    for (i = 0; i < np; i++) {
        mask[i] = t->rgb[3 * i] != 0.0f;
        n += mask[i];
    }
    assert_int_equal(st.pixels, n); /* the counter agrees with the image */
    return n;
}

/* The reference rule, in 1/256-pixel integers: is the centre of pixel (px, py) covered by the
 * triangle X, Y? Inside when every edge function is positive (for the triangle's orientation);
 * a centre exactly on an edge counts when the interior lies to the right of that edge (a left
 * edge) or, for a horizontal edge, below it (a top edge; row 0 is at the top). */
static int ref_covers(const int64_t X[3], const int64_t Y[3], int px, int py) {
    int64_t cx = (int64_t)px * SUB + SUB / 2, cy = (int64_t)py * SUB + SUB / 2;
    int64_t area = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
    int64_t s = area > 0 ? 1 : -1;
    int i;
    if (area == 0)
        return 0;
    for (i = 0; i < 3; i++) {
        int64_t ax = X[i], ay = Y[i], bx = X[(i + 1) % 3], by = Y[(i + 1) % 3];
        int64_t dx = bx - ax, dy = by - ay;
        int64_t e = s * (dx * (cy - ay) - dy * (cx - ax)); /* > 0 on the interior side */
        if (e < 0)
            return 0;
        if (e == 0) {
            int left = s * dy < 0;           /* interior at larger x */
            int top = dy == 0 && s * dx > 0; /* horizontal, interior at larger y (below) */
            if (!left && !top)
                return 0;
        }
    }
    return 1;
}

static void ref_fixed(const double v[6], int64_t X[3], int64_t Y[3]) {
    int k;
    for (k = 0; k < 3; k++) {
        /* every coordinate given to the exact-coverage tests is on the 1/256 grid */
        X[k] = (int64_t)floor(v[2 * k] * SUB + 0.5);
        Y[k] = (int64_t)floor(v[2 * k + 1] * SUB + 0.5);
        assert_true((double)X[k] == v[2 * k] * SUB && (double)Y[k] == v[2 * k + 1] * SUB);
    }
}

/* Deterministic pseudo-random numbers (no dependence on the C library's rand). */
static uint32_t lcg_next(uint32_t *s) {
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

static double lcg_unit(uint32_t *s) { /* [0, 1) */
    return (double)lcg_next(s) / 16777216.0;
}

/* ---- coverage: the top-left rule ------------------------------------------------------------ */

/* Triangles a and b split the 5x5 square along x = y: a must cover x >= y
 * (15 pixels), b x < y (10), together the square exactly once, nothing else. */
static void check_diagonal_split(const double a[6], const double b[6]) {
    phong_target t;
    unsigned char ma[256], mb[256];
    int x, y;
    target_black(&t, 16, 16);
    assert_int_equal(cover_px_tri(&t, a, ma), 15);
    assert_int_equal(cover_px_tri(&t, b, mb), 10);
    for (y = 0; y < 16; y++)
        for (x = 0; x < 16; x++) {
            int i = y * 16 + x, in = x < 5 && y < 5;
            assert_int_equal(ma[i], in && x >= y);
            assert_int_equal(mb[i], in && x < y);
            assert_int_equal(ma[i] + mb[i], in); /* the square exactly once */
        }
    phong_target_destroy(&t);
}

/* Vertices on pixel corners: the diagonal x = y of the 5x5 square passes exactly through the
 * centres (i + 0.5, i + 0.5). In y-down screen space, A = (0,0),(5,0),(5,5) is the part with
 * x >= y: the diagonal is A's LEFT edge (A's interior is to its right), so A takes the 5
 * diagonal centres: A covers x >= y, 5 + 4 + 3 + 2 + 1 = 15 pixels. B = (0,0),(5,5),(0,5) is
 * x <= y, the diagonal is B's RIGHT edge (excluded): x < y, 0 + 1 + 2 + 3 + 4 = 10 pixels.
 * No centre lies on the other edges (x = 5, y = 0, x = 0, y = 5 are pixel boundaries). */
static void test_fill_rule_corner_vertices(void **state) {
    const double a[6] = {0, 0, 5, 0, 5, 5}, b[6] = {0, 0, 5, 5, 0, 5};
    (void)state;
    check_diagonal_split(a, b);
}

/* Vertices ON pixel centres: A = (.5,.5),(5.5,.5),(5.5,5.5), B = (.5,.5),(5.5,5.5),(.5,5.5).
 * Now every edge passes through centres. A: top edge y = .5 is horizontal with the interior
 * below -> included (row 0); right edge x = 5.5 excluded (column 5); diagonal x = y is A's left
 * edge -> included; bottom vertex (5.5, 5.5) is on the excluded right edge. So A = {x in [y, 5),
 * y in [0, 5)}: 5 + 4 + 3 + 2 + 1 = 15. B: left edge x = .5 included (column 0), bottom y = 5.5
 * excluded (row 5), diagonal is B's right edge -> excluded: {x in [0, y), y < 5} = 10, its top
 * vertex (.5,.5) lies on its left edge and on its right edge (the diagonal) -> not covered.
 * Together: the 5x5 square [0,5)^2 exactly once. */
static void test_fill_rule_centre_vertices(void **state) {
    const double a[6] = {0.5, 0.5, 5.5, 0.5, 5.5, 5.5}, b[6] = {0.5, 0.5, 5.5, 5.5, 0.5, 5.5};
    (void)state;
    check_diagonal_split(a, b);
}

/* A single vertex exactly on the centre of pixel (4, 4): the tip of a triangle pointing in
 * each of four directions. The centre lies on both edges meeting at the tip.
 *   left tip (4.5,4.5),(9,1),(9,8): both edges are left edges -> covered.
 *   right tip (4.5,4.5),(0,8),(0,1): both are right edges -> not covered.
 *   top tip (4.5,4.5),(1,9),(8,9): one left, one right edge -> not covered.
 *   bottom tip (4.5,4.5),(8,0),(1,0): one left, one right edge -> not covered.
 * The pixels around the centre are covered by whichever tip points at them (checked against
 * the reference). */
static void test_fill_rule_vertex_on_centre(void **state) {
    const double tips[4][6] = {{4.5, 4.5, 9, 1, 9, 8},
                               {4.5, 4.5, 0, 8, 0, 1},
                               {4.5, 4.5, 1, 9, 8, 9},
                               {4.5, 4.5, 8, 0, 1, 0}};
    const int want_centre[4] = {1, 0, 0, 0};
    phong_target t;
    unsigned char m[256];
    int k, x, y;
    (void)state;
    target_black(&t, 16, 16);
    for (k = 0; k < 4; k++) {
        int64_t X[3], Y[3];
        cover_px_tri(&t, tips[k], m);
        assert_int_equal(m[4 * 16 + 4], want_centre[k]);
        ref_fixed(tips[k], X, Y);
        for (y = 0; y < 16; y++)
            for (x = 0; x < 16; x++)
                assert_int_equal(m[y * 16 + x], ref_covers(X, Y, x, y));
    }
    phong_target_destroy(&t);
}

/* Axis-aligned rectangles of two triangles: pixel x is covered when x0 <= x + .5 < x1, i.e.
 * x in [ceil(x0 - .5), ceil(x1 - .5)), and the same for y. Hand counts:
 *   (2,3)-(9,7) corners: 7 x 4 = 28.
 *   (2.5,3.5)-(9.5,7.5) edges on centres: left/top in, right/bottom out: x 2..8, y 3..6: 28.
 *   (2.3,1.1)-(7.8,6.6): x 2..7 (centres 2.5..7.5), y 1..6: 6 x 6 = 36 (2.3 etc. are not on the
 *   1/256 grid: they snap by < 1/512 px, far from any centre).
 *   (3.6,3.6)-(4.4,4.4): contains no centre: 0.
 *   (1,4.4)-(9,4.6): one row of centres (y = 4.5): 8.
 *   (0,0)-(16,16): the whole target, 256. (-3,-5)-(20,30): clipped by the target, 256.
 * Then 40 pseudo-random rectangles on the 1/4-pixel grid (many edges on centres) against the
 * formula. */
static void test_rectangles(void **state) {
    struct {
        double x0, y0, x1, y1;
        long want;
    } cases[] = {
        {2, 3, 9, 7, 28},        {2.5, 3.5, 9.5, 7.5, 28}, {2.3, 1.1, 7.8, 6.6, 36},
        {3.6, 3.6, 4.4, 4.4, 0}, {1, 4.4, 9, 4.6, 8},      {0, 0, 16, 16, 256},
        {-3, -5, 20, 30, 256},
    };
    phong_target t;
    unsigned char m0[256], m1[256];
    uint32_t seed = 12345u;
    size_t c;
    int i;
    (void)state;
    target_black(&t, 16, 16);
    for (c = 0; c < sizeof cases / sizeof cases[0] + 40; c++) {
        double x0, y0, x1, y1;
        long want, got;
        int x, y;
        if (c < sizeof cases / sizeof cases[0]) {
            x0 = cases[c].x0;
            y0 = cases[c].y0;
            x1 = cases[c].x1;
            y1 = cases[c].y1;
            want = cases[c].want;
        } else {
            x0 = floor(lcg_unit(&seed) * 48.0) / 4.0 - 1.0;
            y0 = floor(lcg_unit(&seed) * 48.0) / 4.0 - 1.0;
            x1 = x0 + 0.25 + floor(lcg_unit(&seed) * 24.0) / 4.0;
            y1 = y0 + 0.25 + floor(lcg_unit(&seed) * 24.0) / 4.0;
            want = -1;
        }
        {
            const double ta[6] = {x0, y0, x1, y0, x1, y1}, tb[6] = {x0, y0, x1, y1, x0, y1};
            got = cover_px_tri(&t, ta, m0) + cover_px_tri(&t, tb, m1);
        }
        {
            long n = 0;
            for (y = 0; y < 16; y++)
                for (x = 0; x < 16; x++) {
                    int in = x + 0.5 >= x0 && x + 0.5 < x1 && y + 0.5 >= y0 && y + 0.5 < y1;
                    i = y * 16 + x;
                    assert_int_equal(m0[i] + m1[i], in); /* exactly once inside, 0 outside */
                    n += in;
                }
            if (want >= 0)
                assert_int_equal(n, want); /* the formula agrees with the hand count */
            assert_int_equal(got, n);
        }
    }
    phong_target_destroy(&t);
}

/* Vertices snap to the NEAREST 1/256 pixel (a vertex moves by <= 1/512 px), and coverage is
 * decided on the snapped triangle. Rectangle [0, x1) x [0, 8) in a 16x16 target, column 2
 * has its centre at 2.5 = 640/256:
 *   x1 = 2.5 + 1/1024 (640.25 units) snaps to 640: the right edge is on the centre -> out.
 *   x1 = 2.5 + 3/1024 (640.75 units) snaps to 641: the centre is left of the edge -> in.
 *   x1 = 2.5 - 1/1024 (639.75 units) snaps to 640: on the centre, right edge -> out.
 * Left edge x0 = 2.5 - 3/1024 (639.25 units) snaps to 639: column 2 in; x0 = 2.5 + 3/1024
 * snaps to 641: out. (Truncating instead of rounding would get the second and fourth wrong.) */
static void test_snapping_nearest(void **state) {
    const struct {
        double x0, x1;
        int col2;
    } cases[] = {{0.0, 2.5 + 1.0 / 1024, 0},
                 {0.0, 2.5 + 3.0 / 1024, 1},
                 {0.0, 2.5 - 1.0 / 1024, 0},
                 {2.5 - 3.0 / 1024, 8.0, 1},
                 {2.5 + 3.0 / 1024, 8.0, 0}};
    phong_target t;
    unsigned char m0[256], m1[256];
    size_t c;
    int y;
    (void)state;
    target_black(&t, 16, 16);
    for (c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        const double ta[6] = {cases[c].x0, 0, cases[c].x1, 0, cases[c].x1, 8};
        const double tb[6] = {cases[c].x0, 0, cases[c].x1, 8, cases[c].x0, 8};
        cover_px_tri(&t, ta, m0);
        cover_px_tri(&t, tb, m1);
        for (y = 0; y < 16; y++)
            assert_int_equal(m0[y * 16 + 2] + m1[y * 16 + 2], y < 8 ? cases[c].col2 : 0);
    }
    phong_target_destroy(&t);
}

/* Random triangles against the reference rule, pixel for pixel. Half have vertices on the
 * half-pixel grid (vertices on centres and corners; edges through many centres: every tie-break
 * case), half on the 1/256 grid; some reach off the 32x32 target. Exact equality. */
static void test_reference_random(void **state) {
    phong_target t;
    unsigned char m[1024];
    uint32_t seed = 777u;
    int k, x, y;
    (void)state;
    target_black(&t, 32, 32);
    for (k = 0; k < 300; k++) {
        double v[6];
        int64_t X[3], Y[3];
        int j;
        double step = k % 2 ? 0.5 : 1.0 / SUB;
        for (j = 0; j < 6; j++)
            v[j] = floor((lcg_unit(&seed) * 40.0 - 4.0) / step) * step;
        ref_fixed(v, X, Y);
        cover_px_tri(&t, v, m);
        for (y = 0; y < 32; y++)
            for (x = 0; x < 32; x++) {
                int want = ref_covers(X, Y, x, y);
                assert_int_equal(m[y * 32 + x], want);
            }
    }
    phong_target_destroy(&t);
}

/* Tall triangles against the reference rule, pixel for pixel, each through a random scissor
 * half of the time: a 24 x 150 target, vertices anywhere in the guard band (x in [-11, 35],
 * y in [-74, 224]: more than the target, less than half of it beyond each side, so nothing is
 * clipped and the reference applies unchanged), on the half-pixel or the 1/256 grid. Spans are
 * walked in batches of rows, and the middle vertex falls anywhere in or outside a batch; edges
 * run from steep to flat, and the scissor cuts rows and columns. Exact equality. */
static void test_reference_tall(void **state) {
    enum { W = 24, H = 150 };
    phong_target t;
    phong_material mat = mat_solid(1.0f, 1.0f, 1.0f);
    phong_lighting env = env_ambient();
    uint32_t seed = 4242u;
    int k, x, y;
    (void)state;
    target_black(&t, W, H);
    for (k = 0; k < 200; k++) {
        double v[6];
        int64_t X[3], Y[3];
        int j, sx0 = 0, sy0 = 0, sx1 = W, sy1 = H;
        double step = k % 2 ? 0.5 : 1.0 / SUB;
        phong_render r = flat_render();
        phong_stats st;
        phong_vec3 pos[3];
        unsigned idx[3] = {0, 1, 2};
        phong_mesh m;
        for (j = 0; j < 3; j++) {
            v[2 * j] = floor((lcg_unit(&seed) * 46.0 - 11.0) / step) * step;
            v[2 * j + 1] = floor((lcg_unit(&seed) * 298.0 - 74.0) / step) * step;
            pos[j] = phong_v3(ndc_x(v[2 * j], W), ndc_y(v[2 * j + 1], H), 0.0f);
        }
        if (k % 4 >= 2) { /* a scissor of at least one pixel */
            sx0 = (int)(lcg_next(&seed) % W);
            sx1 = sx0 + 1 + (int)(lcg_next(&seed) % (unsigned)(W - sx0));
            sy0 = (int)(lcg_next(&seed) % H);
            sy1 = sy0 + 1 + (int)(lcg_next(&seed) % (unsigned)(H - sy0));
            r.x0 = sx0, r.y0 = sy0, r.x1 = sx1, r.y1 = sy1;
        }
        ref_fixed(v, X, Y);
        phong_target_clear(&t, phong_v3(0.0f, 0.0f, 0.0f), 1.0f);
        m = mesh_positions(pos, 3, idx, 1);
        memset(&st, 0, sizeof st);
        assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, &st), PHONG_OK);
        assert_int_equal(st.clipped + st.imprecise, 0);
        for (y = 0; y < H; y++)
            for (x = 0; x < W; x++) {
                int want = x >= sx0 && x < sx1 && y >= sy0 && y < sy1 && ref_covers(X, Y, x, y);
                assert_int_equal(t.rgb[3 * (y * W + x)] != 0.0f, want);
            }
    }
    phong_target_destroy(&t);
}

/* Counts, per pixel, how many of the triangles (pixel space, 6 doubles each) cover it; each
 * triangle drawn alone into a cleared target. */
static void hit_counts(phong_target *t, const double *tris, int nt, int *count) {
    int np = t->width * t->height, k, i;
    unsigned char *m = (unsigned char *)malloc((size_t)np);
    assert_non_null(m);
    for (i = 0; i < np; i++)
        count[i] = 0;
    for (k = 0; k < nt; k++) {
        cover_px_tri(t, tris + 6 * k, m);
        for (i = 0; i < np; i++)
            count[i] += m[i];
    }
    free(m);
}

/* A fan of 12 triangles around a hub on the centre of pixel (32, 32); the rim vertices are on
 * the 1/256 grid and four of them on pixel centres, so the horizontal and vertical spokes run
 * through a row / column of centres and the hub pixel is a vertex of all 12. Watertight: every
 * pixel strictly inside the rim is covered exactly once, every pixel strictly outside never,
 * and every pixel (rim included) as often as the reference rule says (<= 1). */
static void test_fan_watertight(void **state) {
    const double pi = 3.14159265358979323846, cx = 32.5, cy = 32.5;
    double tris[12 * 6], rim[12][2];
    int64_t RX[12], RY[12];
    int count[64 * 64], k, x, y, inside = 0;
    phong_target t;
    (void)state;
    for (k = 0; k < 12; k++) {
        rim[k][0] = floor((cx + 24.0 * cos(2.0 * pi * k / 12.0)) * SUB + 0.5) / SUB;
        rim[k][1] = floor((cy - 24.0 * sin(2.0 * pi * k / 12.0)) * SUB + 0.5) / SUB;
        RX[k] = (int64_t)(rim[k][0] * SUB);
        RY[k] = (int64_t)(rim[k][1] * SUB);
    }
    for (k = 0; k < 12; k++) {
        double *v = tris + 6 * k;
        v[0] = cx;
        v[1] = cy;
        v[2] = rim[k][0];
        v[3] = rim[k][1];
        v[4] = rim[(k + 1) % 12][0];
        v[5] = rim[(k + 1) % 12][1];
    }
    assert_true(rim[0][0] == 56.5 && rim[3][1] == 8.5 && rim[6][0] == 8.5 && rim[9][1] == 56.5);
    target_black(&t, 64, 64);
    hit_counts(&t, tris, 12, count);
    for (y = 0; y < 64; y++)
        for (x = 0; x < 64; x++) {
            int64_t px = (int64_t)x * SUB + SUB / 2, py = (int64_t)y * SUB + SUB / 2;
            int strictly_in = 1, strictly_out = 0, want = 0;
            for (k = 0; k < 12; k++) {
                /* rim is counter-clockwise on screen with y down -> clockwise: interior e < 0 */
                int64_t ax = RX[k], ay = RY[k], bx = RX[(k + 1) % 12], by = RY[(k + 1) % 12];
                int64_t e = (bx - ax) * (py - ay) - (by - ay) * (px - ax);
                if (e >= 0)
                    strictly_in = 0;
                if (e > 0)
                    strictly_out = 1;
            }
            for (k = 0; k < 12; k++) {
                int64_t X[3], Y[3];
                ref_fixed(tris + 6 * k, X, Y);
                want += ref_covers(X, Y, x, y);
            }
            assert_true(count[y * 64 + x] <= 1);
            assert_int_equal(count[y * 64 + x], want);
            if (strictly_in) {
                assert_int_equal(count[y * 64 + x], 1);
                inside++;
            }
            if (strictly_out)
                assert_int_equal(count[y * 64 + x], 0);
        }
    assert_int_equal(count[32 * 64 + 32], 1); /* the hub pixel, a vertex of all 12 */
    assert_true(inside > 1500);               /* ~ 3 * 24^2 = 1728 for the 12-gon */
    phong_target_destroy(&t);
}

/* An 8x8 grid of quads over [4, 60)^2 of a 64x64 target, each split in two (diagonals
 * alternating), interior vertices jittered by up to 2.5 px (cell 7 px, so no triangle flips):
 * (a) jitter on the half-pixel grid (vertices on centres, edges through centres), (b) jitter
 * off every grid (the library snaps; a shared vertex snaps the same for both triangles).
 * The border lies on pixel boundaries, so: count 1 for every pixel of [4, 60)^2, 0 elsewhere. */
static void test_grid_watertight(void **state) {
    double gx[9][9], gy[9][9], tris[128 * 6];
    int count[64 * 64], variant, i, j, x, y;
    uint32_t seed = 4242u;
    phong_target t;
    (void)state;
    target_black(&t, 64, 64);
    for (variant = 0; variant < 2; variant++) {
        int nt = 0;
        for (j = 0; j <= 8; j++)
            for (i = 0; i <= 8; i++) {
                double jx = 0.0, jy = 0.0;
                if (i > 0 && i < 8 && j > 0 && j < 8) {
                    jx = (lcg_unit(&seed) * 2.0 - 1.0) * 2.5;
                    jy = (lcg_unit(&seed) * 2.0 - 1.0) * 2.5;
                    if (variant == 0) {
                        jx = floor(jx * 2.0) / 2.0;
                        jy = floor(jy * 2.0) / 2.0;
                    }
                }
                gx[j][i] = 4.0 + 7.0 * i + jx;
                gy[j][i] = 4.0 + 7.0 * j + jy;
            }
        for (j = 0; j < 8; j++)
            for (i = 0; i < 8; i++) {
                double ax = gx[j][i], ay = gy[j][i], bx = gx[j][i + 1], by = gy[j][i + 1];
                double cx = gx[j + 1][i + 1], cy = gy[j + 1][i + 1], dx = gx[j + 1][i],
                       dy = gy[j + 1][i];
                double *v = tris + 6 * nt;
                if ((i + j) % 2 == 0) { /* diagonal a-c */
                    double t1[12] = {ax, ay, bx, by, cx, cy, ax, ay, cx, cy, dx, dy};
                    memcpy(v, t1, sizeof t1);
                } else { /* diagonal b-d */
                    double t2[12] = {ax, ay, bx, by, dx, dy, bx, by, cx, cy, dx, dy};
                    memcpy(v, t2, sizeof t2);
                }
                nt += 2;
            }
        hit_counts(&t, tris, nt, count);
        for (y = 0; y < 64; y++)
            for (x = 0; x < 64; x++) {
                int in = x >= 4 && x < 60 && y >= 4 && y < 60;
                assert_int_equal(count[y * 64 + x], in);
            }
    }
    phong_target_destroy(&t);
}

/* Pixel centres strictly inside a convex polygon given in 1/256 units
 * (either orientation); -1 when a centre lies exactly on an edge. */
static int centre_in_convex(const int64_t *xs, const int64_t *ys, int n, int px, int py) {
    int64_t cx = 256 * (int64_t)px + 128, cy = 256 * (int64_t)py + 128;
    int k, pos = 0, neg = 0;
    for (k = 0; k < n; k++) {
        int k1 = (k + 1) % n;
        int64_t cr = (xs[k1] - xs[k]) * (cy - ys[k]) - (ys[k1] - ys[k]) * (cx - xs[k]);
        if (cr == 0)
            return -1;
        pos += cr > 0;
        neg += cr < 0;
    }
    return pos == n || neg == n;
}

/* A pair of slivers, each one pixel wide and 10^4 long, sharing their long
 * edge: every pixel of the parallelogram they make is covered exactly once
 * (no crack along the shared edge, no pixel drawn twice), nothing outside
 * it. Drawn axis-aligned (a 1 x 10^4 rectangle on a pixel row) and slanted
 * (rising 10 pixels over 10^4). */
static void test_sliver_pair_shares_edge(void **state) {
    enum { W = 16384, H = 16 };
    phong_target t, ta;
    phong_mesh mesh;
    phong_vec3 pos[4];
    unsigned idx[6] = {0, 1, 2, 0, 2, 3};
    scene sc;
    int slant;
    (void)state;
    scene_init(&sc);
    assert_int_equal(phong_target_create(&t, W, H, PHONG_BUFFER_RGB), PHONG_OK);
    assert_int_equal(phong_target_create(&ta, W, H, PHONG_BUFFER_RGB), PHONG_OK);
    for (slant = 0; slant < 2; slant++) {
        int64_t xs[4], ys[4];
        long n_both, n_a, n_b, expect = 0, both = 0;
        int x, y, k;
        if (!slant) { /* [0, 10^4) x [5, 6) */
            int64_t x4[4] = {0, 10000 * 256, 10000 * 256, 0},
                    y4[4] = {6 * 256, 6 * 256, 5 * 256, 5 * 256};
            memcpy(xs, x4, sizeof xs);
            memcpy(ys, y4, sizeof ys);
        } else { /* odd 1/256 offsets keep pixel centres off the outer edges */
            int64_t x4[4] = {3 * 256 + 77, 10003 * 256 + 77, 10003 * 256 + 77, 3 * 256 + 77};
            int64_t y4[4] = {3 * 256 + 39, 13 * 256 + 39, 12 * 256 + 39, 2 * 256 + 39};
            memcpy(xs, x4, sizeof xs);
            memcpy(ys, y4, sizeof ys);
        }
        for (k = 0; k < 4; k++)
            pos[k] = fix2ndc(W, H, xs[k], ys[k]);
        mesh_set(&mesh, pos, NULL, 4, idx, 2);
        n_both = draw_count(&t, &mesh, &sc, PHONG_SHADING_FLAT);
        mesh_set(&mesh, pos, NULL, 4, idx, 1);
        n_a = draw_count(&ta, &mesh, &sc, PHONG_SHADING_FLAT);
        for (y = 0; y < H; y++)
            for (x = 0; x < W; x++) {
                size_t i = (size_t)y * W + (size_t)x;
                int in = centre_in_convex(xs, ys, 4, x, y);
                assert_true(in >= 0); /* the geometry keeps centres off the outer edges */
                expect += in;
                if (px_written(&t, i) != in) {
                    print_error("pixel (%d, %d): written %d, inside %d\n", x, y, px_written(&t, i),
                                in);
                    fail();
                }
                both += px_written(&ta, i);
            }
        assert_int_equal(n_both, expect); /* each covered pixel exactly once */
        assert_int_equal(n_a, both);
        /* the second sliver alone covers the rest, exactly */
        mesh_set(&mesh, pos, NULL, 4, idx + 3, 1);
        n_b = draw_count(&ta, &mesh, &sc, PHONG_SHADING_FLAT);
        assert_int_equal(n_a + n_b, expect);
        assert_true(n_a > 0 && n_b > 0);
        assert_true(!slant ? expect == 10000 : expect > 9000);
    }
    phong_target_destroy(&t);
    phong_target_destroy(&ta);
}

/* A fan of 1000 slivers (each about 120 pixels long and 0.75 wide at its
 * far end) around a centre placed exactly on a pixel centre: every pixel
 * whose centre is strictly inside a sliver, on a shared edge or at the
 * shared apex is drawn exactly once; nothing outside the fan is drawn. */
static void test_sliver_fan_watertight(void **state) {
    enum { W = 256, N = 1000 };
    phong_target t;
    phong_mesh mesh;
    phong_vec3 *pos = (phong_vec3 *)malloc((N + 1) * sizeof(phong_vec3));
    phong_vec3 *nrm = (phong_vec3 *)malloc((N + 1) * sizeof(phong_vec3));
    unsigned *idx = (unsigned *)malloc(3 * N * sizeof(unsigned));
    int64_t *xs = (int64_t *)malloc((N + 1) * sizeof(int64_t));
    int64_t *ys = (int64_t *)malloc((N + 1) * sizeof(int64_t));
    unsigned char *must = (unsigned char *)calloc(W * W, 1),
                  *may = (unsigned char *)calloc(W * W, 1);
    scene sc;
    long pixels, written, expect = 0;
    int k, x, y, s;
    (void)state;
    assert_non_null(pos);
    assert_non_null(nrm);
    assert_non_null(idx);
    assert_non_null(xs);
    assert_non_null(ys);
    assert_non_null(must);
    assert_non_null(may);
    scene_init(&sc);
    xs[N] = ys[N] = 128 * 256 + 128; /* the apex at the centre of pixel (128, 128) */
    for (k = 0; k < N; k++) {
        double a = 2.0 * 3.14159265358979323846 * k / N;
        xs[k] = (int64_t)floor((128.5 + 120.0 * cos(a)) * 256.0 + 0.5);
        ys[k] = (int64_t)floor((128.5 - 120.0 * sin(a)) * 256.0 + 0.5);
    }
    for (k = 0; k <= N; k++) {
        pos[k] = fix2ndc(W, W, xs[k], ys[k]);
        nrm[k] = phong_v3(0, 0, 1);
    }
    for (k = 0; k < N; k++) {
        idx[3 * k] = N;
        idx[3 * k + 1] = (unsigned)k;
        idx[3 * k + 2] = (unsigned)((k + 1) % N);
    }
    /* the reference: per sliver, centres strictly inside or on its two inner edges */
    for (k = 0; k < N; k++) {
        int64_t tx[3], ty[3];
        int x0, x1, y0, y1, j;
        tx[0] = xs[N];
        ty[0] = ys[N];
        tx[1] = xs[k];
        ty[1] = ys[k];
        tx[2] = xs[(k + 1) % N];
        ty[2] = ys[(k + 1) % N];
        x0 = x1 = (int)(tx[0] / 256);
        y0 = y1 = (int)(ty[0] / 256);
        for (j = 1; j < 3; j++) {
            x0 = (int)(tx[j] / 256) < x0 ? (int)(tx[j] / 256) : x0;
            x1 = (int)(tx[j] / 256) > x1 ? (int)(tx[j] / 256) : x1;
            y0 = (int)(ty[j] / 256) < y0 ? (int)(ty[j] / 256) : y0;
            y1 = (int)(ty[j] / 256) > y1 ? (int)(ty[j] / 256) : y1;
        }
        for (y = y0; y <= y1; y++)
            for (x = x0; x <= x1; x++) {
                int64_t cx = 256 * (int64_t)x + 128, cy = 256 * (int64_t)y + 128, cr[3];
                int pos_ = 0, neg = 0, zero = 0;
                for (j = 0; j < 3; j++) {
                    int j1 = (j + 1) % 3;
                    cr[j] = (tx[j1] - tx[j]) * (cy - ty[j]) - (ty[j1] - ty[j]) * (cx - tx[j]);
                    pos_ += cr[j] > 0;
                    neg += cr[j] < 0;
                    zero += cr[j] == 0;
                }
                if (pos_ + zero == 3 || neg + zero == 3) {
                    /* inside or on the boundary; on the outer edge (1 -> 2) it is free */
                    may[y * W + x] = 1;
                    if (cr[1] != 0)
                        must[y * W + x] = 1;
                }
            }
    }
    for (k = 0; k < W * W; k++)
        expect += must[k];
    assert_int_equal(phong_target_create(&t, W, W, PHONG_BUFFER_RGB | PHONG_BUFFER_DEPTH),
                     PHONG_OK);
    for (s = PHONG_SHADING_FLAT; s <= PHONG_SHADING_PHONG; s++) {
        mesh_set(&mesh, pos, nrm, N + 1, idx, N);
        pixels = draw_count(&t, &mesh, &sc, (phong_shading)s);
        written = count_written(&t);
        assert_int_equal(pixels, written); /* no pixel twice */
        for (y = 0; y < W; y++)
            for (x = 0; x < W; x++) {
                int wr = px_written(&t, (size_t)y * W + (size_t)x);
                if ((must[y * W + x] && !wr) || (wr && !may[y * W + x])) {
                    print_error("pixel (%d, %d): written %d, must %d, may %d\n", x, y, wr,
                                must[y * W + x], may[y * W + x]);
                    fail();
                }
            }
        assert_true(written >= expect);
        assert_true(px_written(&t, 128 * W + 128)); /* the apex, shared by 1000 slivers */
        assert_true(rgb_all_finite(&t));
    }
    phong_target_destroy(&t);
    free(pos);
    free(nrm);
    free(idx);
    free(xs);
    free(ys);
    free(must);
    free(may);
}

/* ---- depth ----------------------------------------------------------------------------------- */

static void draw_rect(phong_target *t, double x0, double y0, double x1, double y1, float z,
                      phong_material *mat, unsigned flags) {
    phong_vec3 pos[4];
    unsigned idx[6] = {0, 1, 2, 0, 2, 3};
    phong_mesh m;
    phong_lighting env = env_ambient();
    phong_render r = flat_render();
    r.flags = flags;
    pos[0] = phong_v3(ndc_x(x0, t->width), ndc_y(y0, t->height), z);
    pos[1] = phong_v3(ndc_x(x1, t->width), ndc_y(y0, t->height), z);
    pos[2] = phong_v3(ndc_x(x1, t->width), ndc_y(y1, t->height), z);
    pos[3] = phong_v3(ndc_x(x0, t->width), ndc_y(y1, t->height), z);
    m = mesh_positions(pos, 4, idx, 2);
    assert_int_equal(phong_draw(t, &m, mat, &env, &r, NULL), PHONG_OK);
}

/* Red quad [4,20)^2 at NDC z = 0.2 (depth 0.6), green quad [12,28)^2 at z = -0.3 (depth 0.35,
 * nearer). Either order gives the same image: green over the overlap [12,20)^2. Depth is NDC
 * z * 0.5 + 0.5 (constant planes: exactly (float)0.6 and (float)0.35). Without the depth test
 * the last one drawn wins; without depth writes the depth buffer stays cleared. */
static void test_depth_order(void **state) {
    phong_material red = mat_solid(1.0f, 0.0f, 0.0f), green = mat_solid(0.0f, 1.0f, 0.0f);
    phong_target a, b;
    int x, y;
    (void)state;
    target_black(&a, 32, 32);
    target_black(&b, 32, 32);
    draw_rect(&a, 4, 4, 20, 20, 0.2f, &red, 0);
    draw_rect(&a, 12, 12, 28, 28, -0.3f, &green, 0);
    draw_rect(&b, 12, 12, 28, 28, -0.3f, &green, 0);
    draw_rect(&b, 4, 4, 20, 20, 0.2f, &red, 0);
    assert_memory_equal(a.rgb, b.rgb, 32 * 32 * 3 * sizeof(float));
    assert_memory_equal(a.depth, b.depth, 32 * 32 * sizeof(float));
    for (y = 0; y < 32; y++)
        for (x = 0; x < 32; x++) {
            int i = y * 32 + x, inr = x >= 4 && x < 20 && y >= 4 && y < 20,
                ing = x >= 12 && x < 28 && y >= 12 && y < 28;
            assert_true(a.rgb[3 * i] == (inr && !ing ? 1.0f : 0.0f));
            assert_true(a.rgb[3 * i + 1] == (ing ? 1.0f : 0.0f));
            assert_true(a.depth[i] == (ing ? 0.35f : inr ? 0.6f : 1.0f));
        }

    /* no depth test: the later one covers the overlap, in both orders */
    phong_target_clear(&a, phong_v3(0, 0, 0), 1.0f);
    phong_target_clear(&b, phong_v3(0, 0, 0), 1.0f);
    draw_rect(&a, 4, 4, 20, 20, 0.2f, &red, PHONG_NO_DEPTH_TEST);
    draw_rect(&a, 12, 12, 28, 28, -0.3f, &green, PHONG_NO_DEPTH_TEST);
    draw_rect(&b, 12, 12, 28, 28, -0.3f, &green, PHONG_NO_DEPTH_TEST);
    draw_rect(&b, 4, 4, 20, 20, 0.2f, &red, PHONG_NO_DEPTH_TEST);
    assert_true(a.rgb[3 * (16 * 32 + 16) + 1] == 1.0f && a.rgb[3 * (16 * 32 + 16)] == 0.0f);
    assert_true(b.rgb[3 * (16 * 32 + 16)] == 1.0f && b.rgb[3 * (16 * 32 + 16) + 1] == 0.0f);
    /* drawn far over near without the test: the far one's depth is written last */
    assert_true(b.depth[16 * 32 + 16] == 0.6f);

    /* no depth write: the test still runs against the cleared buffer, which stays 1 */
    phong_target_clear(&a, phong_v3(0, 0, 0), 1.0f);
    draw_rect(&a, 4, 4, 20, 20, 0.2f, &red, PHONG_NO_DEPTH_WRITE);
    draw_rect(&a, 12, 12, 28, 28, 0.5f, &green, PHONG_NO_DEPTH_WRITE); /* farther, but passes */
    for (x = 0; x < 32 * 32; x++)
        assert_true(a.depth[x] == 1.0f);
    assert_true(a.rgb[3 * (16 * 32 + 16) + 1] == 1.0f);
    phong_target_destroy(&a);
    phong_target_destroy(&b);
}

/* Spans of every length 1..20 from every start column 0..7 (so every way a span meets 4-, 8-
 * and 16-pixel vectors), one row each, flat and Gouraud, on targets whose pixels all start
 * different (bytes 3 i + 1, depth 1 or, every third pixel, 0.25): a pixel changes only inside
 * the span and where it passes, nothing else is written, not even with its old value merged
 * wrongly. The quad is at NDC z = 0 (depth 0 * 0.5 + 0.5 = 0.5 exactly), its colour Cd =
 * (1, 0, 1) (ka = 1, Ia = 1: exact; Gouraud interpolates three equal colours at w = 1, also
 * exact), in linear rgba8 (255, 0, 255, 255). Flags: depth tested and written (the 0.25
 * pixels are nearer: kept), no test (all written, depth 0.5), no write (tested, depth kept). */
static void test_span_bounds(void **state) {
    static const unsigned flags[3] = {0, PHONG_NO_DEPTH_TEST, PHONG_NO_DEPTH_WRITE};
    const int W = 32, H = 4;
    phong_material mat = mat_solid(1.0f, 0.0f, 1.0f);
    phong_target t;
    int len, x0, mode, f, i, buf;
    (void)state;
    for (buf = 0; buf < 2; buf++) { /* rgba8 and depth; then rgb too */
        unsigned b = PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH | (buf ? PHONG_BUFFER_RGB : 0u);
        assert_int_equal(phong_target_create(&t, W, H, b), PHONG_OK);
        for (mode = 0; mode < 2; mode++)
            for (f = 0; f < 3; f++)
                for (len = 1; len <= 20; len++)
                    for (x0 = 0; x0 < 8; x0++) {
                        phong_vec3 pos[4];
                        unsigned idx[6] = {0, 1, 2, 0, 2, 3};
                        phong_mesh m;
                        phong_lighting env = env_ambient();
                        phong_render r = flat_render();
                        phong_stats st;
                        long passed = 0;
                        r.shading = mode ? PHONG_SHADING_GOURAUD : PHONG_SHADING_FLAT;
                        r.flags = flags[f];
                        for (i = 0; i < W * H; i++) {
                            t.depth[i] = i % 3 ? 1.0f : 0.25f;
                            memset(t.rgba8 + 4 * i, 3 * i + 1, 4);
                            if (t.rgb)
                                t.rgb[3 * i] = t.rgb[3 * i + 1] = t.rgb[3 * i + 2] = (float)i;
                        }
                        pos[0] = phong_v3(ndc_x(x0, W), ndc_y(1, H), 0.0f);
                        pos[1] = phong_v3(ndc_x(x0 + len, W), ndc_y(1, H), 0.0f);
                        pos[2] = phong_v3(ndc_x(x0 + len, W), ndc_y(2, H), 0.0f);
                        pos[3] = phong_v3(ndc_x(x0, W), ndc_y(2, H), 0.0f);
                        m = mesh_positions(pos, 4, idx, 2);
                        memset(&st, 0, sizeof st);
                        assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, &st), PHONG_OK);
                        for (i = 0; i < W * H; i++) {
                            int x = i % W, y = i / W, in = y == 1 && x >= x0 && x < x0 + len;
                            float old = i % 3 ? 1.0f : 0.25f;
                            int pass = in && (flags[f] == PHONG_NO_DEPTH_TEST || old > 0.5f);
                            unsigned char o = (unsigned char)(3 * i + 1);
                            const unsigned char *p = t.rgba8 + 4 * i;
                            passed += pass;
                            assert_true(t.depth[i] ==
                                        (pass && flags[f] != PHONG_NO_DEPTH_WRITE ? 0.5f : old));
                            if (pass)
                                assert_true(p[0] == 255 && p[1] == 0 && p[2] == 255 && p[3] == 255);
                            else
                                assert_true(p[0] == o && p[1] == o && p[2] == o && p[3] == o);
                            if (t.rgb)
                                assert_true(t.rgb[3 * i] == (pass ? 1.0f : (float)i) &&
                                            t.rgb[3 * i + 1] == (pass ? 0.0f : (float)i) &&
                                            t.rgb[3 * i + 2] == (pass ? 1.0f : (float)i));
                        }
                        assert_int_equal(st.pixels, passed);
                    }
        phong_target_destroy(&t);
    }
}

/* rgba8's alpha is coverage on a one-sample target: a clear of alpha 0.25 stores
 * floor(0.25 * 255 + 0.5) = 64 (never sRGB-encoded, on an sRGB target too), a draw stores 255
 * where it wrote (flat, Gouraud, Phong; where the depth test passes) and leaves 64 elsewhere. A
 * quad [4, 12) x [2, 6) at depth 0.5 over a left half of depth 0.25 (nearer: kept). */
static void test_alpha_coverage(void **state) {
    const int W = 16, H = 8;
    phong_material mat = mat_solid(0.5f, 0.25f, 1.0f);
    phong_target t;
    int mode, enc, i;
    (void)state;
    for (enc = 0; enc < 2; enc++)
        for (mode = 1; mode <= 3; mode++) {
            phong_vec3 pos[4], nrm[4];
            unsigned idx[6] = {0, 1, 2, 0, 2, 3};
            phong_mesh m;
            phong_lighting env = env_ambient();
            phong_render r = flat_render();
            r.shading = (phong_shading)mode;
            assert_int_equal(phong_target_create(&t, W, H,
                                                 (enc ? PHONG_BUFFER_SRGB8 : PHONG_BUFFER_RGBA8) |
                                                     PHONG_BUFFER_DEPTH),
                             PHONG_OK);
            phong_target_clear_rgba(&t, phong_v3(0.2f, 0.2f, 0.2f), 0.25f, 1.0f);
            for (i = 0; i < W * H; i++) {
                assert_int_equal(t.rgba8[4 * i + 3], 64);
                if (i % W < 8)
                    t.depth[i] = 0.25f;
            }
            pos[0] = phong_v3(ndc_x(4, W), ndc_y(2, H), 0.0f);
            pos[1] = phong_v3(ndc_x(12, W), ndc_y(2, H), 0.0f);
            pos[2] = phong_v3(ndc_x(12, W), ndc_y(6, H), 0.0f);
            pos[3] = phong_v3(ndc_x(4, W), ndc_y(6, H), 0.0f);
            for (i = 0; i < 4; i++)
                nrm[i] = phong_v3(0, 0, 1);
            m = mesh_positions(pos, 4, idx, 2);
            m.normals = nrm;
            r.cull = PHONG_CULL_NONE;
            assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, NULL), PHONG_OK);
            for (i = 0; i < W * H; i++) {
                int x = i % W, y = i / W, in = x >= 8 && x < 12 && y >= 2 && y < 6;
                assert_int_equal(t.rgba8[4 * i + 3], in ? 255 : 64);
            }
            phong_target_destroy(&t);
        }
}

/* PHONG_BUFFER_SRGB8 makes rgba8 with srgb set, and rgba8 holds the sRGB encoding of the linear
 * colour: 12.92 c for c <= 0.0031308, else 1.055 c^(1/2.4) - 0.055 (IEC 61966-2-1), times 255,
 * rounded; worked out here in double for values whose 8-bit result is far from a tie. The clear
 * and a draw (flat, colour Cd exactly) both encode; PHONG_BUFFER_RGBA8 alone stores linear. */
static void test_srgb_buffer_flag(void **state) {
    static const float lin[4] = {0.002f, 0.2f, 0.8f, 1.0f};
    phong_target t, u;
    int j;
    (void)state;
    assert_int_equal(phong_target_create(&t, 4, 4, PHONG_BUFFER_SRGB8 | PHONG_BUFFER_DEPTH),
                     PHONG_OK);
    assert_non_null(t.rgba8);
    assert_non_null(t.depth);
    assert_null(t.rgb);
    assert_true(t.srgb != 0);
    assert_int_equal(phong_target_create(&u, 4, 4, PHONG_BUFFER_RGBA8), PHONG_OK);
    assert_int_equal(u.srgb, 0);
    for (j = 0; j < 4; j++) {
        const double c = lin[j];
        const double e = c <= 0.0031308 ? 12.92 * c : 1.055 * pow(c, 1.0 / 2.4) - 0.055;
        const double v = e * 255.0;
        const int want = (int)floor(v + 0.5), want_lin = (int)floor(c * 255.0 + 0.5);
        const double q[6] = {0, 0, 4, 0, 0, 4}; /* covers the pixels (0..2, 0) and more */
        phong_render r = flat_render();
        assert_true(fabs(v - floor(v) - 0.5) > 0.05 || v == 255.0);
        phong_target_clear(&t, phong_v3(lin[j], lin[j], lin[j]), 1.0f);
        phong_target_clear(&u, phong_v3(lin[j], lin[j], lin[j]), 1.0f);
        assert_int_equal(t.rgba8[0], want);
        assert_int_equal(t.rgba8[2], want);
        assert_int_equal(u.rgba8[1], want_lin);
        phong_target_clear(&t, phong_v3(0, 0, 0), 1.0f);
        {
            phong_vec3 pos[3];
            unsigned idx[3] = {0, 1, 2};
            phong_material mat = mat_solid(lin[j], 0.0f, lin[j]);
            phong_lighting env = env_ambient();
            phong_mesh m;
            int k;
            for (k = 0; k < 3; k++)
                pos[k] = phong_v3(ndc_x(q[2 * k], 4), ndc_y(q[2 * k + 1], 4), 0.0f);
            m = mesh_positions(pos, 3, idx, 1);
            assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, NULL), PHONG_OK);
        }
        assert_int_equal(t.rgba8[0], want);
        assert_int_equal(t.rgba8[1], 0);
        assert_int_equal(t.rgba8[2], want);
        assert_int_equal(t.rgba8[3], 255);
    }
    phong_target_destroy(&t);
    phong_target_destroy(&u);
}

/* Less-than: an equal depth does not pass, so the first of two coplanar quads stays. */
static void test_depth_equal_keeps_first(void **state) {
    phong_material red = mat_solid(1.0f, 0.0f, 0.0f), green = mat_solid(0.0f, 1.0f, 0.0f);
    phong_target a;
    int i;
    (void)state;
    target_black(&a, 16, 16);
    draw_rect(&a, 2, 2, 14, 14, 0.25f, &red, 0);
    draw_rect(&a, 2, 2, 14, 14, 0.25f, &green, 0);
    for (i = 0; i < 256; i++) {
        int x = i % 16, y = i / 16, in = x >= 2 && x < 14 && y >= 2 && y < 14;
        assert_true(a.rgb[3 * i] == (in ? 1.0f : 0.0f) && a.rgb[3 * i + 1] == 0.0f);
    }
    phong_target_destroy(&a);
}

/* Two interpenetrating quads in one mesh, in both index orders: each pixel shows the surface
 * with the smaller depth at its centre. Quad P: z = 0.8 (2x/W - 1) - 0.1 (NDC z linear in x),
 * quad Q: z = -0.6 (2y/H - 1) + 0.05. Depth is affine in screen space, interpolated in float
 * from snapped vertices (exact here): pixels whose two analytic depths differ by < 1e-4
 * (float rounding of depth is ~1e-7) are not judged. Both orders: identical images. */
static void test_depth_interpenetrating(void **state) {
    const int W = 32, H = 32;
    phong_vec3 pos[8], col[8];
    unsigned idx_a[12] = {0, 1, 2, 0, 2, 3, 4, 5, 6, 4, 6, 7};
    unsigned idx_b[12] = {4, 5, 6, 4, 6, 7, 0, 1, 2, 0, 2, 3};
    phong_material mat = mat_solid(1.0f, 1.0f, 1.0f);
    phong_lighting env = env_ambient();
    phong_render r = flat_render();
    phong_target a, b;
    phong_mesh m;
    int k, x, y, judged = 0;
    (void)state;
    for (k = 0; k < 4; k++) {
        double px = (k == 1 || k == 2) ? 30.0 : 2.0, py = k >= 2 ? 30.0 : 2.0;
        float nx = ndc_x(px, W), ny = ndc_y(py, H);
        pos[k] = phong_v3(nx, ny, 0.8f * nx - 0.1f);
        pos[4 + k] = phong_v3(nx, ny, -0.6f * ny + 0.05f);
        col[k] = phong_v3(1.0f, 0.0f, 0.0f);
        col[4 + k] = phong_v3(0.0f, 1.0f, 0.0f);
    }
    m = mesh_positions(pos, 8, idx_a, 4);
    m.colors = col; /* per-vertex Cd: flat colour = their mean = the quad's colour */
    target_black(&a, W, H);
    target_black(&b, W, H);
    assert_int_equal(phong_draw(&a, &m, &mat, &env, &r, NULL), PHONG_OK);
    m.indices = idx_b;
    assert_int_equal(phong_draw(&b, &m, &mat, &env, &r, NULL), PHONG_OK);
    assert_memory_equal(a.rgb, b.rgb, (size_t)(W * H * 3) * sizeof(float));
    assert_memory_equal(a.depth, b.depth, (size_t)(W * H) * sizeof(float));
    for (y = 2; y < 30; y++)
        for (x = 2; x < 30; x++) {
            double nx = 2.0 * (x + 0.5) / W - 1.0, ny = 1.0 - 2.0 * (y + 0.5) / H;
            double zp = 0.8 * nx - 0.1, zq = -0.6 * ny + 0.05;
            int i = y * W + x;
            if (fabs(zp - zq) < 1e-4)
                continue;
            judged++;
            if (zp < zq)
                assert_true(a.rgb[3 * i] > 0.5f && a.rgb[3 * i + 1] < 0.5f);
            else
                assert_true(a.rgb[3 * i] < 0.5f && a.rgb[3 * i + 1] > 0.5f);
            assert_close(a.depth[i], 0.5 * (zp < zq ? zp : zq) + 0.5, 1e-6);
        }
    assert_true(judged > 700);
    phong_target_destroy(&a);
    phong_target_destroy(&b);
}

/* ---- culling and degenerate triangles ----------------------------------------------------- */

/* (-.5,-.5), (.5,-.5), (0,.5) is counter-clockwise in NDC with y up: front facing. */
static void test_cull(void **state) {
    phong_vec3 pos[3] = {{-0.5f, -0.5f, 0.0f}, {0.5f, -0.5f, 0.0f}, {0.0f, 0.5f, 0.0f}};
    unsigned front[3] = {0, 1, 2}, back[3] = {0, 2, 1};
    phong_mesh m = mesh_positions(pos, 3, front, 1);
    phong_material mat = mat_solid(1.0f, 1.0f, 1.0f);
    phong_lighting env = env_ambient();
    phong_render r = flat_render();
    phong_stats st;
    phong_target t;
    long full;
    (void)state;
    target_black(&t, 16, 16);
    /* a 8 x 8 px triangle: reference pixel count with no culling */
    memset(&st, 0, sizeof st);
    assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, &st), PHONG_OK);
    full = st.pixels;
    assert_true(full > 20);

    r.cull = PHONG_CULL_BACK;
    phong_target_clear(&t, phong_v3(0, 0, 0), 1.0f);
    memset(&st, 0, sizeof st);
    assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, &st), PHONG_OK);
    assert_int_equal(st.pixels, full);
    assert_int_equal(st.culled, 0);
    m.indices = back; /* clockwise on screen: dropped */
    memset(&st, 0, sizeof st);
    phong_target_clear(&t, phong_v3(0, 0, 0), 1.0f);
    assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, &st), PHONG_OK);
    assert_int_equal(st.pixels, 0);
    assert_int_equal(st.culled, 1);
    assert_int_equal(st.triangles, 1);
    assert_true(t.rgb[3 * (8 * 16 + 8)] == 0.0f);

    r.cull = PHONG_CULL_FRONT; /* the same, mirrored */
    memset(&st, 0, sizeof st);
    assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, &st), PHONG_OK);
    assert_int_equal(st.pixels, full);
    assert_int_equal(st.culled, 0);
    m.indices = front;
    memset(&st, 0, sizeof st);
    assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, &st), PHONG_OK);
    assert_int_equal(st.pixels, 0);
    assert_int_equal(st.culled, 1);
    phong_target_destroy(&t);
}

/* A closed sphere (counter-clockwise from outside) under a perspective camera: back-face
 * culling drops exactly the triangles facing away from the eye (about 2/3 of them: from
 * distance 3 only a cap of (1 - 1/3) / 2 = 1/3 of the sphere's area faces the camera) and
 * changes no pixel; front-face culling shows the inside, a different image. */
static void test_cull_sphere(void **state) {
    phong_mesh s;
    phong_material mat = phong_material_plastic();
    phong_light sun = phong_light_directional(phong_v3(1, 1, 1), phong_v3(1, 1, 1), 1.0f);
    phong_lighting env;
    phong_render r;
    phong_stats st;
    phong_target a, b;
    long back = 0;
    int k;
    (void)state;
    memset(&env, 0, sizeof env);
    env.ambient = phong_v3(0.3f, 0.3f, 0.3f);
    env.lights = &sun;
    env.light_count = 1;
    memset(&r, 0, sizeof r);
    r.view = phong_mat4_look_at(phong_v3(0, 0, 3), phong_v3(0, 0, 0), phong_v3(0, 1, 0));
    r.projection = phong_mat4_perspective(0.9f, 1.0f, 0.5f, 10.0f);
    assert_int_equal(phong_mesh_sphere(&s, 16, 8), PHONG_OK);
    target_black(&a, 32, 32);
    target_black(&b, 32, 32);
    assert_int_equal(phong_draw(&a, &s, &mat, &env, &r, NULL), PHONG_OK);
    r.cull = PHONG_CULL_BACK;
    memset(&st, 0, sizeof st);
    assert_int_equal(phong_draw(&b, &s, &mat, &env, &r, &st), PHONG_OK);
    assert_memory_equal(a.rgb, b.rgb, 32 * 32 * 3 * sizeof(float));
    /* the triangles facing away from the eye (0,0,3), counted independently in double */
    for (k = 0; k < s.triangle_count; k++) {
        const phong_vec3 *p0 = &s.positions[s.indices[3 * k]],
                         *p1 = &s.positions[s.indices[3 * k + 1]],
                         *p2 = &s.positions[s.indices[3 * k + 2]];
        double ux = p1->x - p0->x, uy = p1->y - p0->y, uz = p1->z - p0->z;
        double vx = p2->x - p0->x, vy = p2->y - p0->y, vz = p2->z - p0->z;
        double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
        double d = nx * (0.0 - p0->x) + ny * (0.0 - p0->y) + nz * (3.0 - p0->z);
        assert_true(fabs(d) > 1e-4); /* none is seen edge-on */
        back += d < 0.0;
    }
    print_message("sphere 16x8: %ld of %d triangles culled as back faces\n", st.culled,
                  s.triangle_count);
    assert_int_equal(st.culled, back);
    assert_int_equal(st.degenerate, 0);
    r.cull = PHONG_CULL_FRONT;
    phong_target_clear(&b, phong_v3(0, 0, 0), 1.0f);
    assert_int_equal(phong_draw(&b, &s, &mat, &env, &r, NULL), PHONG_OK);
    assert_true(memcmp(a.rgb, b.rgb, 32 * 32 * 3 * sizeof(float)) != 0);
    phong_mesh_free(&s);
    phong_target_destroy(&a);
    phong_target_destroy(&b);
}

/* Degenerate triangles (all three vertices equal, two equal, collinear,
 * collapsing when snapped to 1/256 pixel): counted in stats.degenerate and
 * not drawn, in every shading and cull mode, with and without normals. */
static void test_degenerate_triangles(void **state) {
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[15], nrm[15];
    unsigned idx[15];
    scene sc;
    int s, cull, withn, i;
    (void)state;
    scene_init(&sc);
    pos[0] = pos[1] = pos[2] = px2ndc(16, 16, 5.5, 5.5);    /* one point */
    pos[3] = pos[5] = px2ndc(16, 16, 1.0, 1.0);             /* a, b, a */
    pos[4] = px2ndc(16, 16, 12.0, 9.0);                     /* */
    pos[6] = px2ndc(16, 16, 0.0, 0.0);                      /* collinear, diagonal */
    pos[7] = px2ndc(16, 16, 8.0, 8.0);                      /* */
    pos[8] = px2ndc(16, 16, 16.0, 16.0);                    /* */
    pos[9] = px2ndc(16, 16, 0.0, 7.5);                      /* collinear, horizontal */
    pos[10] = px2ndc(16, 16, 16.0, 7.5);                    /* on a row of centres */
    pos[11] = px2ndc(16, 16, 3.0, 7.5);                     /* */
    pos[12] = px2ndc(16, 16, 9.5, 3.5);                     /* collapses when snapped */
    pos[13] = phong_v3(pos[12].x + 1e-6f, pos[12].y, 0.0f); /* 1/256 px = 2^-11 NDC */
    pos[14] = phong_v3(pos[12].x, pos[12].y + 1e-6f, 0.0f); /* */
    for (i = 0; i < 15; i++) {
        idx[i] = (unsigned)i;
        nrm[i] = phong_v3(0, 0, 1);
    }
    for (withn = 0; withn < 2; withn++)
        for (s = PHONG_SHADING_FLAT; s <= PHONG_SHADING_PHONG; s++)
            for (cull = PHONG_CULL_NONE; cull <= PHONG_CULL_FRONT; cull++) {
                phong_render r = render_default();
                phong_stats st;
                r.shading = (phong_shading)s;
                r.cull = (phong_cull)cull;
                r.flags = PHONG_NO_DEPTH_TEST;
                mesh_set(&mesh, pos, withn ? nrm : NULL, 15, idx, 5);
                tgt_make(&t, 16, 16, ALL_BUFS);
                memset(&st, 0, sizeof st);
                assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, &r, &st), PHONG_OK);
                assert_int_equal(st.triangles, 5);
                assert_int_equal(st.degenerate, 5);
                assert_int_equal(st.culled + st.clipped + st.non_finite, 0);
                assert_int_equal(st.pixels, 0);
                assert_int_equal(count_written(&t), 0);
                phong_target_destroy(&t);
            }
}

/* ---- tiles ----------------------------------------------------------------------------------- */

static void sphere_scene(phong_lighting *env, phong_light *lights, phong_render *r) {
    memset(env, 0, sizeof *env);
    lights[0] = phong_light_directional(phong_v3(1, 2, 2), phong_v3(1, 0.9f, 0.8f), 1.0f);
    lights[1] = phong_light_spot(phong_v3(-2, 1, 3), phong_v3(2, -1, -3), 4.0f,
                                 phong_v3(0.3f, 0.5f, 1), 0.8f);
    env->ambient = phong_v3(0.2f, 0.2f, 0.25f);
    env->lights = lights;
    env->light_count = 2;
    memset(r, 0, sizeof *r);
    r->view = phong_mat4_look_at(phong_v3(0.5f, 0.7f, 3), phong_v3(0, 0, 0), phong_v3(0, 1, 0));
    r->projection = phong_mat4_perspective(0.8f, 61.0f / 47.0f, 0.5f, 10.0f);
    r->shading = PHONG_SHADING_PHONG;
}

/* A single tile (r.x0..y1) of a lit sphere leaves every pixel outside it untouched, and the
 * pixels it draws are the full frame's (that tiles make up the whole frame bit for bit is
 * test_same_bits_runs_and_tiles). */
static void test_tile_writes_only_inside(void **state) {
    const int W = 61, H = 47;
    phong_mesh s;
    phong_material mat = phong_material_copper();
    phong_light lights[2];
    phong_lighting env;
    phong_render r;
    phong_target full, tiled;
    int x, y;
    (void)state;
    sphere_scene(&env, lights, &r);
    assert_int_equal(phong_mesh_sphere(&s, 24, 12), PHONG_OK);
    target_black(&full, W, H);
    target_black(&tiled, W, H);
    assert_int_equal(phong_draw(&full, &s, &mat, &env, &r, NULL), PHONG_OK);
    /* one tile into a target filled with a sentinel: only the tile changes */
    phong_target_clear(&tiled, phong_v3(-7.0f, -7.0f, -7.0f), 1.0f);
    {
        phong_render rt = r;
        long changed = 0;
        rt.x0 = 20;
        rt.x1 = 40;
        rt.y0 = 17;
        rt.y1 = 30;
        assert_int_equal(phong_draw(&tiled, &s, &mat, &env, &rt, NULL), PHONG_OK);
        for (y = 0; y < H; y++)
            for (x = 0; x < W; x++) {
                int i2 = y * W + x, in = x >= 20 && x < 40 && y >= 17 && y < 30;
                if (!in)
                    assert_true(tiled.rgb[3 * i2] == -7.0f && tiled.depth[i2] == 1.0f);
                else if (tiled.rgb[3 * i2] != -7.0f) {
                    assert_memory_equal(tiled.rgb + 3 * i2, full.rgb + 3 * i2, 3 * sizeof(float));
                    changed++;
                }
            }
        assert_true(changed > 100); /* the tile is on the sphere */
    }
    phong_mesh_free(&s);
    phong_target_destroy(&full);
    phong_target_destroy(&tiled);
}

/* A scene with every light kind, drawn on an odd-sized target. */
typedef struct big_scene {
    phong_mesh sphere, plane;
    phong_light lights[4];
    phong_lighting env;
    phong_material copper, plastic;
    phong_render r;
} big_scene;

static void big_scene_init(big_scene *b) {
    assert_int_equal(phong_mesh_sphere(&b->sphere, 24, 12), PHONG_OK);
    assert_int_equal(phong_mesh_plane(&b->plane, 5, 3), PHONG_OK);
    b->lights[0] = phong_light_directional(phong_v3(1, 1, 1), phong_v3(1, 0.9f, 0.8f), 0.7f);
    b->lights[1] = phong_light_spot(phong_v3(0, 3, 2), phong_v3(0, -1, -0.5f), 20.0f, v3s(1), 1);
    b->lights[1].beam |= PHONG_BEAM_CONE;
    b->lights[1].cone_angle = 0.6f;
    b->lights[1].attenuation = PHONG_ATTEN_QUADRATIC;
    b->lights[1].c1 = 1.0f;
    b->lights[1].c2 = 0.1f;
    b->lights[1].c3 = 0.02f;
    b->lights[2] = phong_light_attenuated(phong_v3(-2, 1, 1), 1.5f, phong_v3(0.2f, 0.4f, 1), 2);
    b->lights[3] = phong_light_positional(phong_v3(0, 0, 0.5f), v3s(0.5f), 1.0f); /* inside */
    memset(&b->env, 0, sizeof b->env);
    b->env.ambient = v3s(0.1f);
    b->env.lights = b->lights;
    b->env.light_count = 4;
    b->copper = phong_material_copper();
    b->plastic = phong_material_plastic();
    b->plastic.m = 1e6f;
    b->r = render_default();
    b->r.view =
        phong_mat4_look_at(phong_v3(0.5f, 1.0f, 4.0f), phong_v3(0, 0, 0), phong_v3(0, 1, 0));
    b->r.projection = phong_mat4_perspective(0.8f, 61.0f / 47.0f, 0.1f, 100.0f);
}

static void big_scene_draw(big_scene *b, phong_target *t, const phong_render *r) {
    phong_render rp = *r;
    assert_int_equal(phong_draw(t, &b->sphere, &b->copper, &b->env, &rp, NULL), PHONG_OK);
    rp.model = phong_mat4_mul(phong_mat4_translate(phong_v3(0, -1, 0)),
                              phong_mat4_mul(phong_mat4_rotate(-1.5707964f, phong_v3(1, 0, 0)),
                                             phong_mat4_scale(v3s(3.0f))));
    assert_int_equal(phong_draw(t, &b->plane, &b->plastic, &b->env, &rp, NULL), PHONG_OK);
}

static void big_scene_free(big_scene *b) {
    phong_mesh_free(&b->sphere);
    phong_mesh_free(&b->plane);
}

/* Same input, same bits: the frame drawn twice and drawn as irregular tiles
 * (scissor rectangles of 1 pixel and up, in any order) are identical in RGB,
 * RGBA8 and depth, for every shading mode, perspective-correct and affine,
 * local and infinite viewer. (The general kernel's bits against the
 * specialised ones: test_shading's test_kernels_match_generic.) */
static void test_same_bits_runs_and_tiles(void **state) {
    static const int xs[] = {0, 1, 17, 30, 31, 60, 61}, ys[] = {0, 5, 6, 23, 46, 47};
    big_scene b;
    phong_target a, t;
    int s, variant;
    (void)state;
    big_scene_init(&b);
    assert_int_equal(phong_target_create(&a, 61, 47, ALL_BUFS), PHONG_OK);
    assert_int_equal(phong_target_create(&t, 61, 47, ALL_BUFS), PHONG_OK);
    for (variant = 0; variant < 4; variant++)
        for (s = PHONG_SHADING_FLAT; s <= PHONG_SHADING_PHONG; s++) {
            phong_render r = b.r;
            int i, j;
            r.shading = (phong_shading)s;
            r.flags = variant & 1 ? PHONG_AFFINE : 0u;
            b.env.viewer = variant & 2 ? PHONG_VIEWER_INFINITE : PHONG_VIEWER_LOCAL;
            b.env.specular = variant & 2 ? PHONG_SPECULAR_BLINN : PHONG_SPECULAR_REFLECT;
            phong_target_clear(&a, phong_v3(0.1f, 0.2f, 0.3f), 1.0f);
            big_scene_draw(&b, &a, &r);
            assert_true(rgb_all_finite(&a));
            /* again */
            phong_target_clear(&t, phong_v3(0.1f, 0.2f, 0.3f), 1.0f);
            big_scene_draw(&b, &t, &r);
            assert_true(tgt_equal(&a, &t));
            /* tiles, bottom-right first */
            phong_target_clear(&t, phong_v3(0.1f, 0.2f, 0.3f), 1.0f);
            for (j = (int)(sizeof ys / sizeof ys[0]) - 2; j >= 0; j--)
                for (i = (int)(sizeof xs / sizeof xs[0]) - 2; i >= 0; i--) {
                    phong_render rt = r;
                    rt.x0 = xs[i];
                    rt.x1 = xs[i + 1];
                    rt.y0 = ys[j];
                    rt.y1 = ys[j + 1];
                    big_scene_draw(&b, &t, &rt);
                }
            if (!tgt_equal(&a, &t)) {
                print_error("tiles differ from the whole frame: shading %d variant %d\n", s,
                            variant);
                fail();
            }
        }
    phong_target_destroy(&a);
    phong_target_destroy(&t);
    big_scene_free(&b);
}

/* ---- errors ---------------------------------------------------------------------------------- */

/* An index past the vertex array is reported before anything is drawn: the valid first
 * triangle does not reach the target either. */
static void test_bad_index(void **state) {
    phong_vec3 pos[3] = {{-0.5f, -0.5f, 0.0f}, {0.5f, -0.5f, 0.0f}, {0.0f, 0.5f, 0.0f}};
    unsigned idx[6] = {0, 1, 2, 0, 1, 3};
    phong_mesh m = mesh_positions(pos, 3, idx, 2);
    phong_material mat = mat_solid(1.0f, 1.0f, 1.0f);
    phong_lighting env = env_ambient();
    phong_render r = flat_render();
    phong_target t;
    float rgb[8 * 8 * 3], depth[8 * 8];
    (void)state;
    target_black(&t, 8, 8);
    phong_target_clear(&t, phong_v3(0.25f, 0.5f, 0.75f), 0.5f);
    memcpy(rgb, t.rgb, sizeof rgb);
    memcpy(depth, t.depth, sizeof depth);
    assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, NULL), PHONG_ERROR_BAD_INDEX);
    idx[5] = 0xFFFFFFFFu;
    r.shading = PHONG_SHADING_PHONG;
    assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, NULL), PHONG_ERROR_BAD_INDEX);
    assert_memory_equal(rgb, t.rgb, sizeof rgb);
    assert_memory_equal(depth, t.depth, sizeof depth);
    phong_target_destroy(&t);
}

/* The index check runs in blocks: one bad index anywhere among 2500 triangles
 * (7500 indices: seven whole blocks of 1024 and a tail) is found, first,
 * last, at a block's edges, in the tail, at vertex_count and at the largest
 * value; with every index valid the draw succeeds. */
static void test_bad_index_anywhere(void **state) {
    enum { NT = 2500, NI = 3 * NT };
    phong_vec3 pos[3] = {{-0.5f, -0.5f, 0.0f}, {0.5f, -0.5f, 0.0f}, {0.0f, 0.5f, 0.0f}};
    static unsigned idx[NI];
    const int at[] = {0, 1, 1023, 1024, 1025, 2047, 4096, 7167, 7168, 7169, NI - 1};
    const unsigned bad[] = {3u, 4u, 0x7FFFFFFFu, 0x80000000u, 0xFFFFFFFFu};
    phong_mesh m = mesh_positions(pos, 3, idx, NT);
    phong_material mat = mat_solid(1.0f, 1.0f, 1.0f);
    phong_lighting env = env_ambient();
    phong_render r = flat_render();
    phong_target t;
    size_t i, j, k;
    (void)state;
    target_black(&t, 8, 8);
    for (i = 0; i < NI; i++)
        idx[i] = (unsigned)(i % 3);
    assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, NULL), PHONG_OK);
    for (j = 0; j < sizeof at / sizeof at[0]; j++)
        for (k = 0; k < sizeof bad / sizeof bad[0]; k++) {
            idx[at[j]] = bad[k];
            assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, NULL), PHONG_ERROR_BAD_INDEX);
            idx[at[j]] = (unsigned)(at[j] % 3);
        }
    assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, NULL), PHONG_OK);
    phong_target_destroy(&t);
}

/* Mesh counts: negative counts are PHONG_ERROR_INVALID_ARGUMENT, the target
 * untouched (indices: test_bad_index, test_bad_index_anywhere). Scissor rectangles outside the
 * target or inverted are PHONG_ERROR_INVALID_ARGUMENT; an empty one draws nothing. */
static void test_mesh_counts_and_scissor(void **state) {
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[3];
    unsigned idx[3] = {0, 1, 2};
    scene sc;
    phong_render r = render_default();
    static const int bad_sc[][4] = {{-1, 0, 4, 4}, {0, -1, 4, 4}, {0, 0, 9, 4},      {0, 0, 4, 9},
                                    {3, 0, 2, 4},  {0, 3, 4, 2},  {INT_MIN, 0, 1, 1}};
    size_t i;
    (void)state;
    scene_init(&sc);
    pos[0] = phong_v3(-1, -1, 0);
    pos[1] = phong_v3(1, -1, 0);
    pos[2] = phong_v3(0, 1, 0);
    tgt_make(&t, 8, 8, ALL_BUFS);
    mesh_set(&mesh, pos, NULL, -1, idx, 1);
    assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, NULL, NULL),
                     PHONG_ERROR_INVALID_ARGUMENT);
    mesh_set(&mesh, pos, NULL, 3, idx, -1);
    assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, NULL, NULL),
                     PHONG_ERROR_INVALID_ARGUMENT);
    mesh_set(&mesh, pos, NULL, 3, idx, INT_MIN);
    assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, NULL, NULL),
                     PHONG_ERROR_INVALID_ARGUMENT);
    mesh_set(&mesh, pos, NULL, 3, idx, 1);
    for (i = 0; i < sizeof bad_sc / sizeof bad_sc[0]; i++) {
        r.x0 = bad_sc[i][0];
        r.y0 = bad_sc[i][1];
        r.x1 = bad_sc[i][2];
        r.y1 = bad_sc[i][3];
        assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, &r, NULL),
                         PHONG_ERROR_INVALID_ARGUMENT);
    }
    r.x0 = r.x1 = 3; /* empty, not all zero */
    r.y0 = 0;
    r.y1 = 8;
    assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, &r, NULL), PHONG_OK);
    assert_int_equal(count_written(&t), 0);
    phong_target_destroy(&t);
}

/* phong_draw takes the eye from the camera: a NaN env.eye or view_direction, which it does not
 * read, is no error, and the pixels are those of any other value. */
static void test_draw_ignores_env_eye(void **state) {
    phong_vec3 pos[3] = {{-0.5f, -0.5f, 0.0f}, {0.5f, -0.5f, 0.0f}, {0.0f, 0.5f, 0.0f}};
    unsigned idx[3] = {0, 1, 2};
    phong_mesh m = mesh_positions(pos, 3, idx, 1);
    phong_material mat = mat_solid(1.0f, 1.0f, 1.0f);
    phong_lighting env = env_ambient();
    phong_render r = flat_render();
    phong_target t;
    float rgb[8 * 8 * 3];
    (void)state;
    target_black(&t, 8, 8);
    phong_target_clear(&t, phong_v3(0, 0, 0), 1.0f);
    assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, NULL), PHONG_OK);
    memcpy(rgb, t.rgb, sizeof rgb);
    env.eye = phong_v3(NAN, 0.0f, 0.0f);
    env.view_direction = phong_v3(0.0f, INFINITY, 0.0f);
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_ERROR_NON_FINITE);
    phong_target_clear(&t, phong_v3(0, 0, 0), 1.0f);
    assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, NULL), PHONG_OK);
    assert_memory_equal(rgb, t.rgb, sizeof rgb);
    phong_target_destroy(&t);
}

/* ---- framing ----------------------------------------------------------------------------------
 */

/* The box of a mesh's positions, exactly; bad meshes are refused. */
static void test_mesh_bounds(void **state) {
    phong_mesh m, bad = phong_mesh_defaults();
    phong_vec3 lo, hi, pos[3] = {{1, 2, 3}, {-4, 5, 0.5f}, {2, -1, 7}};
    unsigned idx[3] = {0, 1, 2};
    (void)state;
    assert_int_equal(phong_mesh_cube(&m), PHONG_OK);
    assert_int_equal(phong_mesh_bounds(&m, &lo, &hi), PHONG_OK);
    assert_vec3_exact(lo, -1, -1, -1);
    assert_vec3_exact(hi, 1, 1, 1);
    phong_mesh_free(&m);
    m = mesh_positions(pos, 3, idx, 1);
    assert_int_equal(phong_mesh_bounds(&m, &lo, &hi), PHONG_OK);
    assert_vec3_exact(lo, -4, -1, 0.5f);
    assert_vec3_exact(hi, 2, 5, 7);
    pos[1].y = NAN;
    assert_int_equal(phong_mesh_bounds(&m, &lo, &hi), PHONG_ERROR_NON_FINITE);
    assert_int_equal(phong_mesh_bounds(&bad, &lo, &hi), PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_mesh_bounds(NULL, &lo, &hi), PHONG_ERROR_INVALID_ARGUMENT);
}

/* The largest |NDC x| and |NDC y| of the box's corners seen by the fitted
 * camera, and whether every corner lies between near and far. */
static int fit_extent(phong_vec3 lo, phong_vec3 hi, const phong_render *r, double *ex, double *ey) {
    phong_mat4 vp = phong_mat4_mul(r->projection, r->view);
    int k, inside = 1;
    *ex = *ey = 0.0;
    for (k = 0; k < 8; k++) {
        phong_vec3 c = phong_v3(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z);
        const float *m = vp.m;
        double x = m[0] * c.x + m[4] * c.y + m[8] * c.z + m[12];
        double y = m[1] * c.x + m[5] * c.y + m[9] * c.z + m[13];
        double z = m[2] * c.x + m[6] * c.y + m[10] * c.z + m[14];
        double w = m[3] * c.x + m[7] * c.y + m[11] * c.z + m[15];
        inside &= w > 0.0 && z / w > -1.0 && z / w < 1.0;
        *ex = fabs(x / w) > *ex ? fabs(x / w) : *ex;
        *ey = fabs(y / w) > *ey ? fabs(y / w) : *ey;
    }
    return inside;
}

/* phong_camera_fit: the box's corners reach 1 - margin of the image on the
 * tighter axis and stay inside it on the other, between near and far, from
 * any direction; a rendered sphere fills its fitted image to the margin. */
static void test_camera_fit(void **state) {
    static const float aspects[] = {1.0f, 1.6f, 0.5f};
    const phong_vec3 lo = phong_v3(-1.5f, -0.25f, 2.0f), hi = phong_v3(0.5f, 0.75f, 6.0f);
    phong_vec3 eye, center, from[4];
    float zn, zf, margin = 0.1f, fovy = 0.7f;
    int a, d;
    (void)state;
    from[0] = phong_v3(0, 0, 1);
    from[1] = phong_v3(1, 0.5f, 0.2f);
    from[2] = phong_v3(-0.3f, -1, -2);
    from[3] = phong_v3(0, 0.1f, -1);
    for (a = 0; a < 3; a++)
        for (d = 0; d < 4; d++) {
            phong_render r = phong_render_defaults();
            double ex, ey;
            assert_int_equal(phong_camera_fit(lo, hi, from[d], phong_v3(0, 1, 0), fovy, aspects[a],
                                              margin, &eye, &center, &zn, &zf),
                             PHONG_OK);
            assert_vec3_exact(center, -0.5f, 0.25f, 4.0f);
            r.view = phong_mat4_look_at(eye, center, phong_v3(0, 1, 0));
            r.projection = phong_mat4_perspective(fovy, aspects[a], zn, zf);
            assert_true(fit_extent(lo, hi, &r, &ex, &ey));
            assert_true(ex <= 0.9 + 1e-5 && ey <= 0.9 + 1e-5);
            assert_true(fabs((ex > ey ? ex : ey) - 0.9) < 1e-5);
        }
    /* bad input */
    assert_int_equal(phong_camera_fit(lo, hi, phong_v3(0, 0, 0), phong_v3(0, 1, 0), fovy, 1.0f,
                                      margin, &eye, &center, &zn, &zf),
                     PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_camera_fit(lo, hi, phong_v3(0, 1, 0), phong_v3(0, 1, 0), fovy, 1.0f,
                                      margin, &eye, &center, &zn, &zf),
                     PHONG_ERROR_INVALID_ARGUMENT); /* up along the view */
    assert_int_equal(phong_camera_fit(hi, lo, from[0], phong_v3(0, 1, 0), fovy, 1.0f, margin, &eye,
                                      &center, &zn, &zf),
                     PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_camera_fit(lo, hi, from[0], phong_v3(0, 1, 0), fovy, 1.0f, 1.0f, &eye,
                                      &center, &zn, &zf),
                     PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_camera_fit(lo, lo, from[0], phong_v3(0, 1, 0), fovy, 1.0f, margin, &eye,
                                      &center, &zn, &zf),
                     PHONG_ERROR_INVALID_ARGUMENT); /* a point: nothing to frame */
}

/* A cube fitted at margin 0.25 into a 64x64 target: what it covers lies in
 * the middle 48x48 pixels and reaches that square's edge (within a pixel). */
static void test_camera_fit_render(void **state) {
    phong_mesh cube;
    phong_vec3 lo, hi, eye, center;
    phong_target t;
    phong_render r = flat_render();
    phong_material mat = phong_material_plastic();
    phong_lighting env = phong_lighting_defaults();
    float zn, zf;
    int x, y, x0 = 64, x1 = -1, y0 = 64, y1 = -1;
    (void)state;
    env.ambient = phong_v3(1, 1, 1);
    assert_int_equal(phong_mesh_cube(&cube), PHONG_OK);
    assert_int_equal(phong_mesh_bounds(&cube, &lo, &hi), PHONG_OK);
    assert_int_equal(phong_camera_fit(lo, hi, phong_v3(1, 0.7f, 2), phong_v3(0, 1, 0), 0.9f, 1.0f,
                                      0.25f, &eye, &center, &zn, &zf),
                     PHONG_OK);
    r.view = phong_mat4_look_at(eye, center, phong_v3(0, 1, 0));
    r.projection = phong_mat4_perspective(0.9f, 1.0f, zn, zf);
    target_black(&t, 64, 64);
    assert_int_equal(phong_draw(&t, &cube, &mat, &env, &r, NULL), PHONG_OK);
    for (y = 0; y < 64; y++)
        for (x = 0; x < 64; x++)
            if (t.rgb[3 * (y * 64 + x)] > 0.0f) {
                x0 = x < x0 ? x : x0;
                x1 = x > x1 ? x : x1;
                y0 = y < y0 ? y : y0;
                y1 = y > y1 ? y : y1;
            }
    assert_true(x0 >= 8 && y0 >= 8 && x1 <= 55 && y1 <= 55);
    assert_true(x0 <= 9 || y0 <= 9 || x1 >= 54 || y1 >= 54);
    phong_target_destroy(&t);
    phong_mesh_free(&cube);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mesh_bounds),
        cmocka_unit_test(test_camera_fit),
        cmocka_unit_test(test_camera_fit_render),
        cmocka_unit_test(test_fill_rule_corner_vertices),
        cmocka_unit_test(test_fill_rule_centre_vertices),
        cmocka_unit_test(test_fill_rule_vertex_on_centre),
        cmocka_unit_test(test_rectangles),
        cmocka_unit_test(test_snapping_nearest),
        cmocka_unit_test(test_reference_random),
        cmocka_unit_test(test_reference_tall),
        cmocka_unit_test(test_fan_watertight),
        cmocka_unit_test(test_grid_watertight),
        cmocka_unit_test(test_sliver_pair_shares_edge),
        cmocka_unit_test(test_sliver_fan_watertight),
        cmocka_unit_test(test_depth_order),
        cmocka_unit_test(test_span_bounds),
        cmocka_unit_test(test_alpha_coverage),
        cmocka_unit_test(test_srgb_buffer_flag),
        cmocka_unit_test(test_depth_equal_keeps_first),
        cmocka_unit_test(test_depth_interpenetrating),
        cmocka_unit_test(test_cull),
        cmocka_unit_test(test_cull_sphere),
        cmocka_unit_test(test_degenerate_triangles),
        cmocka_unit_test(test_tile_writes_only_inside),
        cmocka_unit_test(test_same_bits_runs_and_tiles),
        cmocka_unit_test(test_bad_index),
        cmocka_unit_test(test_bad_index_anywhere),
        cmocka_unit_test(test_mesh_counts_and_scissor),
        cmocka_unit_test(test_draw_ignores_env_eye),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
