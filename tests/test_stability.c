/* test_stability.c - stiff lighting, extreme geometry and targets, non-finite
 * input, and the numeric guarantees (no NaN/Inf from finite input, same bits
 * run after run and tile split after tile split).
 *
 * Each test states the exact behaviour expected: the manual's EXTREME INPUT
 * and ERRORS sections in phong.h (finite input gives finite, non-negative
 * colours; nothing is written outside the target; non-finite lighting input
 * is rejected, a non-finite triangle skipped and counted), and, where
 * neither says, the limit of the equation.
 * Expected values are worked out by hand (in the comments) or bounded.
 *
 * Geometry tests work in screen pixels: with identity matrices NDC is eye
 * space, and x_ndc = 2 sx / W - 1, y_ndc = 1 - 2 sy / H, which is exact in
 * float for power-of-two targets and coordinates on the 1/256 grid, so the
 * rasterizer sees exactly the vertices written here. Targets are filled with
 * sentinels first (rgb -7, rgba8 0x5a, depth 2: a depth test against 2
 * always passes) so every pixel the draw touched can be told.
 *
 * Memory: the largest target that is allocated is 16384 x 16 (and 16 x
 * 16384) with float RGB and depth, 4 MiB. A full 16384 x 16384 target needs
 * at least 1 GiB (RGBA8 or depth), more than CI with sanitizers should take
 * (the budget here is 256 MiB), so the 16384 x 16384 case draws into a
 * target of that size with no buffers at all (the draw still rasterizes
 * every row and counts the fragments) and checks the size limits that are
 * decided before any allocation.
 *
 * Run one test or a few: test_stability 'test_spot*' (a cmocka filter). */
#if defined(__unix__) || defined(__APPLE__)
#define _POSIX_C_SOURCE 200809L /* fork and waitpid, to run a case that may crash in isolation */
#endif
#include "test_util.h"


#include <float.h>
#include <limits.h>

#if defined(__unix__) || defined(__APPLE__)
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>
#define HAVE_FORK 1
#endif

#define SENT_RGB   (-7.0f)
#define SENT_A8    0x5a
#define SENT_DEPTH 2.0f
#define ALL_BUFS   (PHONG_BUFFER_RGB | PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH)

/* |got - want| <= rel * |want| */
#define assert_rel(got, want, rel)         assert_close((got), (want), (rel)*fabs((double)(want)))
#define assert_vec3_exact(got, wx, wy, wz) assert_vec3_close((got), (wx), (wy), (wz), 0.0)

static float denorm_min(void) {
    return nextafterf(0.0f, 1.0f);
}

/* ---- small builders -------------------------------------------------------------- */

static phong_vec3 v3s(float s) {
    return phong_v3(s, s, s);
}

/* One light (or none), infinite viewer looking along -Z (v = +Z), ambient Ia. */
static phong_lighting env1(const phong_light *l, phong_vec3 ambient) {
    phong_lighting e;
    memset(&e, 0, sizeof e);
    e.ambient = ambient;
    e.lights = l;
    e.light_count = l ? 1 : 0;
    e.viewer = PHONG_VIEWER_INFINITE;
    e.view_direction = phong_v3(0.0f, 0.0f, 1.0f);
    return e;
}

/* Only the diffuse term: ka = ks = 0, kd = 1, Cd = 1, so phong_shade returns
 * Ij * (beam and attenuation) * n.l. */
static phong_material mat_diffuse(void) {
    return mat_make(v3s(1.0f), v3s(0.0f), 1.0f, 0.0f, 1.0f, 0.0f);
}

/* Only the specular term: Cd = 0, ks = 1, Cs = 1, so phong_shade returns Ij * sp. */
static phong_material mat_specular(float m) {
    return mat_make(v3s(0.0f), v3s(1.0f), m, 0.0f, 0.0f, 1.0f);
}

static int vec3_finite(phong_vec3 v) {
    return isfinite(v.x) && isfinite(v.y) && isfinite(v.z);
}

static int vec3_nonneg_finite(phong_vec3 v) {
    return vec3_finite(v) && v.x >= 0.0f && v.y >= 0.0f && v.z >= 0.0f;
}

static void mesh_set(phong_mesh *m, phong_vec3 *pos, phong_vec3 *nrm, int nv, unsigned *idx,
                     int nt) {
    memset(m, 0, sizeof *m);
    m->positions = pos;
    m->normals = nrm;
    m->vertex_count = nv;
    m->indices = idx;
    m->triangle_count = nt;
}

/* Screen position in 1/256 pixel units to NDC (exact for power-of-two sizes). */
static phong_vec3 fix2ndc(int w, int h, int64_t x, int64_t y) {
    return phong_v3((float)(2.0 * (double)x / (256.0 * w) - 1.0),
                    (float)(1.0 - 2.0 * (double)y / (256.0 * h)), 0.0f);
}

/* Screen position in pixels (on the 1/256 grid) to NDC. */
static phong_vec3 px2ndc(int w, int h, double x, double y) {
    return fix2ndc(w, h, (int64_t)floor(x * 256.0 + 0.5), (int64_t)floor(y * 256.0 + 0.5));
}

/* ---- targets ---------------------------------------------------------------------- */

static size_t npix(const phong_target *t) {
    return (size_t)t->width * (size_t)t->height;
}

static void tgt_sentinel(phong_target *t) {
    size_t n = npix(t), i;
    if (t->rgb)
        for (i = 0; i < 3 * n; i++)
            t->rgb[i] = SENT_RGB;
    if (t->rgba8)
        memset(t->rgba8, SENT_A8, 4 * n);
    if (t->depth)
        for (i = 0; i < n; i++)
            t->depth[i] = SENT_DEPTH;
}

static void tgt_make(phong_target *t, int w, int h, unsigned bufs) {
    assert_int_equal(phong_target_create(t, w, h, bufs), PHONG_OK);
    tgt_sentinel(t);
}

static int px_written(const phong_target *t, size_t i) {
    if (t->rgb && (t->rgb[3 * i] != SENT_RGB || t->rgb[3 * i + 1] != SENT_RGB ||
                   t->rgb[3 * i + 2] != SENT_RGB))
        return 1;
    if (t->rgba8 && (t->rgba8[4 * i] != SENT_A8 || t->rgba8[4 * i + 1] != SENT_A8 ||
                     t->rgba8[4 * i + 2] != SENT_A8 || t->rgba8[4 * i + 3] != SENT_A8))
        return 1;
    if (t->depth && t->depth[i] != SENT_DEPTH)
        return 1;
    return 0;
}

static long count_written(const phong_target *t) {
    size_t i, n = npix(t);
    long c = 0;
    for (i = 0; i < n; i++)
        c += px_written(t, i);
    return c;
}

static int rgb_all_finite(const phong_target *t) {
    size_t i, n = npix(t);
    for (i = 0; i < 3 * n; i++)
        if (!isfinite(t->rgb[i]))
            return 0;
    return 1;
}

static int depth_all_valid(const phong_target *t) {
    size_t i, n = npix(t);
    for (i = 0; i < n; i++)
        if (t->depth[i] != SENT_DEPTH && !(t->depth[i] >= 0.0f && t->depth[i] <= 1.0f))
            return 0;
    return 1;
}

static phong_vec3 px_rgb(const phong_target *t, int x, int y) {
    const float *p = t->rgb + 3 * ((size_t)y * (size_t)t->width + (size_t)x);
    return phong_v3(p[0], p[1], p[2]);
}

static int tgt_equal(const phong_target *a, const phong_target *b) {
    size_t n = npix(a);
    if ((a->rgb != NULL) != (b->rgb != NULL) || (a->rgba8 != NULL) != (b->rgba8 != NULL) ||
        (a->depth != NULL) != (b->depth != NULL))
        return 0;
    if (a->rgb && memcmp(a->rgb, b->rgb, 3 * n * sizeof(float)) != 0)
        return 0;
    if (a->rgba8 && memcmp(a->rgba8, b->rgba8, 4 * n) != 0)
        return 0;
    if (a->depth && memcmp(a->depth, b->depth, n * sizeof(float)) != 0)
        return 0;
    return 1;
}

static phong_render render_default(void) {
    phong_render r;
    memset(&r, 0, sizeof r);
    return r;
}

/* A plain scene for geometry tests: white directional light toward +Z. */
typedef struct scene {
    phong_light light;
    phong_lighting env;
    phong_material mat;
} scene;

static void scene_init(scene *s) {
    s->light = phong_light_directional(phong_v3(0.0f, 0.0f, 1.0f), v3s(1.0f), 1.0f);
    s->env = env1(&s->light, v3s(0.2f));
    s->mat = mat_make(v3s(0.5f), v3s(1.0f), 8.0f, 0.4f, 0.6f, 0.4f);
}

/* ======================================================================================
 * Stiff lighting
 * ====================================================================================== */

/* m = 0: 0^0 = 1, so the specular term is ks Cs Ij wherever n.l > 0, also
 * where r.v = 0 or r.v < 0; nothing at all where n.l <= 0. */
static void test_spec_exponent_zero(void **state) {
    /* Ij = (0.25, 0.5, 1) * 2 = (0.5, 1, 2); n = l = +Z, so r = +Z */
    phong_light L = phong_light_directional(phong_v3(0, 0, 1), phong_v3(0.25f, 0.5f, 1.0f), 2.0f);
    phong_lighting env = env1(&L, v3s(0.0f));
    phong_material mat = mat_specular(0.0f);
    phong_vec3 n = phong_v3(0, 0, 1), p = phong_v3(0, 0, 0);
    (void)state;
    env.view_direction = phong_v3(1, 0, 0); /* r.v = 0 exactly: 0^0 = 1 */
    assert_vec3_exact(phong_shade(&env, &mat, p, n), 0.5, 1.0, 2.0);
    env.view_direction = phong_v3(0, 0.6f, -0.8f); /* r.v = -0.8: max(0, r.v)^0 = 0^0 = 1 */
    assert_vec3_exact(phong_shade(&env, &mat, p, n), 0.5, 1.0, 2.0);
    env.specular = PHONG_SPECULAR_BLINN; /* n.h with h = normalize(l + v); ^0 = 1 */
    assert_vec3_exact(phong_shade(&env, &mat, p, n), 0.5, 1.0, 2.0);
    env.specular = PHONG_SPECULAR_REFLECT;
    L.direction = phong_v3(1, 0, 0); /* n.l = 0: no highlight even with m = 0 */
    assert_vec3_exact(phong_shade(&env, &mat, p, n), 0.0, 0.0, 0.0);
    L.direction = phong_v3(0, 0.6f, -0.8f); /* n.l < 0 */
    assert_vec3_exact(phong_shade(&env, &mat, p, n), 0.0, 0.0, 0.0);
}

/* m up to 1e6 (and any larger finite m): exactly Ij at the mirror direction,
 * (r.v)^m close to it, exactly 0 (never a denormal) far from it. */
static void test_spec_exponent_huge(void **state) {
    static const float ms[] = {1e4f, 65536.0f, 65537.0f, 1e5f, 1e6f, 1e30f, FLT_MAX};
    phong_light L = phong_light_directional(phong_v3(0, 0, 1), v3s(1.0f), 1.0f);
    phong_lighting env = env1(&L, v3s(0.0f));
    phong_vec3 n = phong_v3(0, 0, 1), p = phong_v3(0, 0, 0), c;
    size_t i;
    (void)state;
    for (i = 0; i < sizeof ms / sizeof ms[0]; i++) {
        phong_material mat = mat_specular(ms[i]);
        env.view_direction = phong_v3(0, 0, 1); /* r.v = 1 exactly */
        assert_vec3_exact(phong_shade(&env, &mat, p, n), 1.0, 1.0, 1.0);
        env.view_direction = phong_v3(0, 0.1f, 1.0f); /* r.v = 0.995: 0.995^1e4 = 1.6e-22 */
        c = phong_shade(&env, &mat, p, n);
        if (ms[i] <= 1e4f) {
            double rv = 1.0 / sqrt(1.0 + 0.1 * 0.1);
            assert_rel(c.x, pow(rv, (double)ms[i]), 5e-3);
        } else {
            assert_true(c.x == 0.0f); /* below FLT_MIN: flushed to exactly 0 */
        }
        env.view_direction = phong_v3(0, 0.6f, 0.8f); /* r.v = 0.8 */
        c = phong_shade(&env, &mat, p, n);
        assert_true(c.x == 0.0f && c.y == 0.0f && c.z == 0.0f);
    }
    {
        /* near the peak, m = 1e4: (r.v)^m with r.v = 1 / sqrt(1 + 0.01^2) = 1 - 5e-5: e^-0.5.
         * The tolerance covers one rounding of r.v (m * 1.2e-7) and powers by squaring. */
        phong_material mat = mat_specular(1e4f);
        double rv = 1.0 / sqrt(1.0 + 1e-4);
        env.view_direction = phong_v3(0, 0.01f, 1.0f);
        c = phong_shade(&env, &mat, p, n);
        assert_rel(c.x, pow(rv, 1e4), 5e-3);
        /* m = 1e6, r.v = 1 - 5e-7: e^-0.5 = 0.61, give or take m * ulp = 6 % */
        mat = mat_specular(1e6f);
        env.view_direction = phong_v3(0, 0.001f, 1.0f);
        c = phong_shade(&env, &mat, p, n);
        assert_true(c.x > 0.5f && c.x < 0.7f);
    }
}

/* r.v (or n.h) computed a rounding error above 1 counts as 1: with m = 1e6,
 * (1 + 1.2e-7)^1e6 would be 1.13 and the highlight brighter than ks Cs Ij. */
static void test_spec_pow_above_one(void **state) {
    uint32_t seed = 12345u;
    int i, above = 0;
    phong_vec3 p = phong_v3(0, 0, 0);
    (void)state;
    for (i = 0; i < 4000; i++) {
        phong_vec3 d, u, r;
        phong_light L;
        phong_lighting env;
        phong_material mat = mat_specular(1e6f);
        phong_vec3 c;
        int k;
        float comp[3];
        for (k = 0; k < 3; k++) {
            seed = seed * 1664525u + 1013904223u;
            comp[k] = (float)((double)(seed >> 8) / 16777216.0 * 2.0 - 1.0);
        }
        d = phong_v3(comp[0], comp[1], comp[2]);
        if (phong_dot(d, d) < 0.01f)
            continue;
        /* light, view and normal all along d: r.v = 1 in exact arithmetic */
        u = phong_normalize(d);
        r = phong_sub(phong_scale(u, 2.0f * phong_dot(u, u)), u);
        above += phong_dot(r, u) > 1.0f;
        L = phong_light_directional(d, v3s(1.0f), 1.0f);
        env = env1(&L, v3s(0.0f));
        env.view_direction = d;
        c = phong_shade(&env, &mat, p, d);
        assert_true(c.x <= 1.0f); /* never above ks Cs Ij */
        assert_true(c.x > 0.0f);  /* (accuracy: test_peak_accuracy_huge_exponent) */
        env.specular = PHONG_SPECULAR_BLINN;
        c = phong_shade(&env, &mat, p, d);
        assert_true(c.x <= 1.0f);
        assert_true(c.x > 0.0f);
    }
    assert_true(above > 0); /* the case was exercised */
}

/* The highlight peak with m = 1e6 is accurate: at the exact mirror
 * direction (light, view and normal all along d; reflect and Blinn) and for
 * a spot whose axis is parallel to the ray (spot exponent 1e6), the factor
 * is at least 0.9. Rounding r.v, n.h or cos a in float costs a few ulps
 * (~3e-7), and x^1e6 turns that into e^-0.3; computing the base as
 * 1 - |r - v|^2 / 2 (n, h and l, axis likewise) keeps it within 1e-13 of 1
 * near the peak. */
static void test_peak_accuracy_huge_exponent(void **state) {
    uint32_t seed = 4242u;
    int i, worst_i = -1;
    float worst = 2.0f;
    phong_vec3 p = phong_v3(0, 0, 0);
    (void)state;
    for (i = 0; i < 4000; i++) {
        phong_vec3 d, c[3];
        phong_light L;
        phong_lighting env;
        phong_material spec = mat_specular(1e6f), diff = mat_diffuse();
        int k;
        float comp[3];
        for (k = 0; k < 3; k++) {
            seed = seed * 1664525u + 1013904223u;
            comp[k] = (float)((double)(seed >> 8) / 16777216.0 * 2.0 - 1.0);
        }
        d = phong_v3(comp[0], comp[1], comp[2]);
        if (phong_dot(d, d) < 0.01f)
            continue;
        L = phong_light_directional(d, v3s(1.0f), 1.0f);
        env = env1(&L, v3s(0.0f));
        env.view_direction = d;
        c[0] = phong_shade(&env, &spec, p, d);
        env.specular = PHONG_SPECULAR_BLINN;
        c[1] = phong_shade(&env, &spec, p, d);
        L = phong_light_spot(phong_v3(0, 0, 0), d, 1e6f, v3s(1.0f), 1.0f);
        env = env1(&L, v3s(0.0f));
        c[2] = phong_shade(&env, &diff, phong_scale(d, 3.0f), phong_scale(d, -1.0f));
        for (k = 0; k < 3; k++)
            if (c[k].x < worst) {
                worst = c[k].x;
                worst_i = i * 3 + k;
            }
    }
    if (worst < 0.9f) {
        print_error("peak factor %.6f (sample %d, %s), expected >= 0.9\n", (double)worst,
                    worst_i / 3,
                    worst_i % 3 == 0   ? "reflect"
                    : worst_i % 3 == 1 ? "blinn"
                                       : "spot");
        fail();
    }
}

/* Spot exponent e from 0 to 1e6 (EQ 7): (cos a)^e with 0^0 = 1 (the header:
 * "Exponents m and spot: any finite value >= 0; 0^0 = 1"), 0 behind the light. */
static void test_spot_exponents(void **state) {
    static const float es[] = {0.0f, 1e-45f, 1.0f, 2.0f, 1e3f, 65536.0f, 1e6f, 1e30f};
    phong_material mat = mat_diffuse();
    phong_vec3 c;
    size_t i;
    (void)state;
    for (i = 0; i < sizeof es / sizeof es[0]; i++) {
        float e = es[i];
        /* spot at the origin shining down -Z, intensity 3 */
        phong_light L = phong_light_spot(phong_v3(0, 0, 0), phong_v3(0, 0, -1), e, v3s(1.0f), 3.0f);
        phong_lighting env = env1(&L, v3s(0.0f));
        /* on the axis: cos a = 1 exactly, factor 1 for every e; n.l = 1 */
        c = phong_shade(&env, &mat, phong_v3(0, 0, -2), phong_v3(0, 0, 1));
        assert_vec3_exact(c, 3.0, 3.0, 3.0);
        /* exactly behind: cos a = -1: 0 for every e, also e = 0 */
        c = phong_shade(&env, &mat, phong_v3(0, 0, 2), phong_v3(0, 0, -1));
        assert_vec3_exact(c, 0.0, 0.0, 0.0);
        /* at 60 degrees: (1/2)^e */
        c = phong_shade(&env, &mat, phong_v3(1.7320508f, 0, -1.0f), phong_v3(-0.8660254f, 0, 0.5f));
        if (e <= 2.0f)
            assert_rel(c.x, 3.0 * pow(0.5, (double)e), 1e-5);
        else
            assert_true(c.x == 0.0f); /* 0.5^1000 and beyond: flushed to exactly 0 */
        /* at exactly 90 degrees (cos a = 0, not behind): 0^e = 0 for e > 0, 0^0 = 1 */
        c = phong_shade(&env, &mat, phong_v3(2, 0, 0), phong_v3(-1, 0, 0));
        if (e == 0.0f)
            assert_vec3_exact(c, 3.0, 3.0, 3.0);
        else
            assert_vec3_exact(c, 0.0, 0.0, 0.0);
    }
}

/* The spot axis parallel to the ray, for axes that are not along a
 * coordinate axis: cos a is 1 up to rounding, so the factor is in
 * [(1 - a few ulps)^1e6, 1] and never above 1; antiparallel gives 0. */
static void test_spot_axis_parallel_to_ray(void **state) {
    uint32_t seed = 777u;
    int i;
    phong_material mat = mat_diffuse();
    (void)state;
    for (i = 0; i < 2000; i++) {
        float comp[3];
        phong_vec3 a, pt;
        phong_light L;
        phong_lighting env;
        phong_vec3 c;
        int k;
        for (k = 0; k < 3; k++) {
            seed = seed * 1664525u + 1013904223u;
            comp[k] = (float)((double)(seed >> 8) / 16777216.0 * 2.0 - 1.0);
        }
        a = phong_v3(comp[0], comp[1], comp[2]);
        if (phong_dot(a, a) < 0.01f)
            continue;
        pt = phong_scale(a, 3.0f); /* the point on the axis, 3 |a| from the light */
        L = phong_light_spot(phong_v3(0, 0, 0), a, 1e6f, v3s(1.0f), 1.0f);
        env = env1(&L, v3s(0.0f));
        /* the normal faces the light: n.l = 1 up to rounding */
        c = phong_shade(&env, &mat, pt, phong_scale(a, -1.0f));
        assert_true(c.x <= 1.0f + 1e-6f);
        assert_true(c.x > 0.0f); /* (accuracy: test_peak_accuracy_huge_exponent) */
        c = phong_shade(&env, &mat, phong_scale(pt, -1.0f), a); /* behind, antiparallel */
        assert_vec3_exact(c, 0.0, 0.0, 0.0);
    }
}

/* Grazing light: n.l a few ulps either side of 0 (nextafterf). n.l <= 0:
 * nothing but ambient, bit for bit; n.l > 0: lit by at most n.l * kd Cd Ij,
 * finite, never negative. */
static void test_grazing_light(void **state) {
    float zs[8];
    phong_material mat = mat_make(v3s(1.0f), v3s(1.0f), 8.0f, 1.0f, 1.0f, 1.0f);
    phong_vec3 n = phong_v3(0, 0, 1), p = phong_v3(0, 0, 0);
    int i, sgn;
    (void)state;
    zs[0] = denorm_min();
    zs[1] = nextafterf(denorm_min(), 1.0f);
    zs[2] = 4.0f * denorm_min();
    zs[3] = nextafterf(FLT_MIN, 0.0f);
    zs[4] = FLT_MIN;
    zs[5] = nextafterf(FLT_MIN, 1.0f);
    zs[6] = 1e-30f;
    zs[7] = 1.2e-7f;
    for (sgn = -1; sgn <= 1; sgn += 2)
        for (i = 0; i < 8; i++) {
            float z = (float)sgn * zs[i];
            /* |(1, 0, z)| rounds to 1, so l = (1, 0, z) and n.l = z exactly */
            phong_light L = phong_light_directional(phong_v3(1, 0, z), v3s(1.0f), 1.0f);
            phong_lighting env = env1(&L, v3s(0.25f));
            phong_vec3 c = phong_shade(&env, &mat, p, n);
            assert_true(vec3_nonneg_finite(c));
            if (z < 0.0f) {
                assert_vec3_exact(c, 0.25, 0.25, 0.25); /* ka Cd Ia only */
            } else {
                /* r = (-1, 0, z), r.v = z: z^8 is 0; the diffuse term is z */
                assert_true(c.x >= 0.25f && c.x <= 0.25f + 2.0f * z + 1e-7f);
            }
            env.ambient = v3s(0.0f);
            c = phong_shade(&env, &mat, p, n);
            assert_true(vec3_nonneg_finite(c));
            if (z < 0.0f)
                assert_vec3_exact(c, 0.0, 0.0, 0.0);
            else
                assert_true(c.x <= 2.0f * z);
            /* Blinn, viewer grazing from the other side: l + v is tiny, never NaN */
            env.specular = PHONG_SPECULAR_BLINN;
            env.view_direction = phong_v3(-1, 0, z);
            assert_true(vec3_nonneg_finite(phong_shade(&env, &mat, p, n)));
            env.view_direction = phong_v3(-1, 0, -z); /* l + v = 0 exactly */
            assert_true(vec3_nonneg_finite(phong_shade(&env, &mat, p, n)));
        }
}

/* Grazing view: r.v a few ulps either side of 0, n.l = 1. m = 0: 0^0 = 1 on
 * both sides; m = 2: exactly 0 on both sides (z^2 underflows and is flushed);
 * m = 0.5: sqrt(z) above 0 (a normal float), exactly 0 below. */
static void test_grazing_view(void **state) {
    float zs[5];
    phong_light L = phong_light_directional(phong_v3(0, 0, 1), v3s(1.0f), 1.0f);
    phong_lighting env = env1(&L, v3s(0.0f));
    phong_vec3 n = phong_v3(0, 0, 1), p = phong_v3(0, 0, 0), c;
    int i, sgn;
    (void)state;
    zs[0] = denorm_min();
    zs[1] = 3.0f * denorm_min();
    zs[2] = FLT_MIN;
    zs[3] = 1e-30f;
    zs[4] = nextafterf(0.0f, 1.0f) * 64.0f;
    for (sgn = -1; sgn <= 1; sgn += 2)
        for (i = 0; i < 5; i++) {
            float z = (float)sgn * zs[i];
            phong_material m0 = mat_specular(0.0f), m2 = mat_specular(2.0f),
                           mh = mat_specular(0.5f);
            env.view_direction = phong_v3(1, 0, z); /* v = (1, 0, z), r = +Z: r.v = z */
            assert_vec3_exact(phong_shade(&env, &m0, p, n), 1.0, 1.0, 1.0);
            assert_vec3_exact(phong_shade(&env, &m2, p, n), 0.0, 0.0, 0.0);
            c = phong_shade(&env, &mh, p, n);
            if (z < 0.0f)
                assert_vec3_exact(c, 0.0, 0.0, 0.0);
            else
                assert_rel(c.x, sqrt((double)z), 1e-5);
        }
}

/* The light at the shaded point (D = 0): no direction, so the light adds
 * nothing (ambient only), whatever its attenuation or beam; the incident
 * light and direction are zero. */
static void test_light_at_point(void **state) {
    phong_vec3 pts[3];
    phong_material mat = mat_make(v3s(0.5f), v3s(1.0f), 0.0f, 0.5f, 1.0f, 1.0f);
    int i, kind;
    (void)state;
    pts[0] = phong_v3(0, 0, 0);
    pts[1] = phong_v3(1.5f, -2.0f, 3.0f);
    pts[2] = phong_v3(1e30f, -1e30f, 1e30f);
    for (i = 0; i < 3; i++)
        for (kind = 0; kind < 6; kind++) {
            phong_light L = phong_light_positional(pts[i], v3s(1.0f), 1.0f);
            phong_lighting env = env1(&L, v3s(0.5f));
            phong_vec3 l = v3s(7.0f), ij;
            if (kind == 1)
                L = phong_light_attenuated(pts[i], 1.0f, v3s(1.0f), 1.0f);
            if (kind == 2)
                L = phong_light_attenuated_quadratic(pts[i], 0.0f, 0.0f, 0.0f, v3s(1.0f), 1.0f);
            if (kind == 3)
                L = phong_light_attenuated_quadratic(pts[i], 1.0f, 1.0f, 1.0f, v3s(1.0f), 1.0f);
            if (kind == 4)
                L = phong_light_spot(pts[i], phong_v3(0, 0, -1), 0.0f, v3s(1.0f), 1.0f);
            if (kind == 5)
                L = phong_light_cone(pts[i], phong_v3(0, 0, -1), 3.14159274f, v3s(1.0f), 1.0f);
            assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_OK);
            /* ambient ka Cd Ia = 0.5 * 0.5 * 0.5 */
            assert_vec3_exact(phong_shade(&env, &mat, pts[i], phong_v3(0, 0, 1)), 0.125, 0.125,
                              0.125);
            ij = phong_light_incident(&L, pts[i], &l);
            assert_vec3_exact(ij, 0.0, 0.0, 0.0);
            assert_vec3_exact(l, 0.0, 0.0, 0.0);
        }
}

/* The light extremely near (D from 1e-20 down to the smallest denormal):
 * l is exact, f(D) is its limit 1 for EQ 10 and for EQ 11 with c1 <= 1, and
 * 1 / c1 for c1 > 1. */
static void test_light_extremely_near(void **state) {
    float ds[5];
    phong_material mat = mat_diffuse();
    phong_vec3 p = phong_v3(0, 0, 0), n = phong_v3(0, 0, 1);
    int i, kind;
    (void)state;
    ds[0] = 1e-20f;
    ds[1] = 1e-30f;
    ds[2] = FLT_MIN;
    ds[3] = 1e-40f;
    ds[4] = denorm_min();
    for (i = 0; i < 5; i++)
        for (kind = 0; kind < 7; kind++) {
            phong_vec3 pos = phong_v3(0, 0, ds[i]), l, ij;
            phong_light L = phong_light_positional(pos, v3s(1.0f), 2.0f);
            phong_lighting env = env1(&L, v3s(0.0f));
            double f = 1.0;
            if (kind == 1)
                L = phong_light_attenuated(pos, 1.0f, v3s(1.0f), 2.0f);
            if (kind == 2)
                L = phong_light_attenuated(pos, 1e-30f, v3s(1.0f), 2.0f);
            if (kind == 3)
                L = phong_light_attenuated_quadratic(pos, 0.0f, 0.0f, 0.0f, v3s(1.0f), 2.0f);
            if (kind == 4)
                L = phong_light_attenuated_quadratic(pos, 0.0f, 1.0f, 1e6f, v3s(1.0f), 2.0f);
            if (kind == 5)
                L = phong_light_attenuated_quadratic(pos, 1.0f, 1.0f, 1.0f, v3s(1.0f), 2.0f);
            if (kind == 6) {
                L = phong_light_attenuated_quadratic(pos, 4.0f, 1.0f, 1.0f, v3s(1.0f), 2.0f);
                f = 0.25; /* 1 / (4 + D + D^2) rounds to 1/4 */
            }
            if (kind == 2 && ds[i] > 1e-30f)
                f = 1e-30 / (double)ds[i]; /* atten / D below 1 */
            ij = phong_light_incident(&L, p, &l);
            assert_vec3_exact(l, 0.0, 0.0, 1.0);
            assert_rel(ij.x, 2.0 * f, 1e-6);
            assert_rel(phong_shade(&env, &mat, p, n).x, 2.0 * f, 1e-6);
        }
}

/* The light extremely far (D up to 1e30 and FLT_MAX): l exact, f(D) as
 * the equations give it, in float: atten / D, and 1 / (c1 + c2 D + c3 D^2)
 * whose true value below the denormals is 0. A distance that overflows
 * float (the light at FLT_MAX, the point at -FLT_MAX) gives a defined,
 * finite result between 0 and Ij. */
static void test_light_extremely_far(void **state) {
    static const float ds[] = {1e10f, 1e20f, 1e30f, 1e38f, FLT_MAX};
    phong_material mat = mat_diffuse();
    phong_vec3 p = phong_v3(0, 0, 0), n = phong_v3(0, 0, 1);
    size_t i;
    (void)state;
    for (i = 0; i < sizeof ds / sizeof ds[0]; i++) {
        double d = (double)ds[i];
        phong_vec3 pos = phong_v3(0, 0, ds[i]), l, ij;
        phong_light L = phong_light_positional(pos, v3s(1.0f), 1.0f);
        phong_lighting env = env1(&L, v3s(0.0f));
        ij = phong_light_incident(&L, p, &l);
        assert_vec3_exact(l, 0.0, 0.0, 1.0);
        assert_vec3_exact(ij, 1.0, 1.0, 1.0);
        assert_vec3_exact(phong_shade(&env, &mat, p, n), 1.0, 1.0, 1.0);
        L = phong_light_attenuated(pos, 1.0f, v3s(1.0f), 1.0f);
        ij = phong_light_incident(&L, p, &l);
        if (1.0 / d >= FLT_MIN)
            assert_rel(ij.x, 1.0 / d, 1e-6);
        else
            assert_true(ij.x >= 0.0f && ij.x <= FLT_MIN);
        L = phong_light_attenuated(pos, 1e6f, v3s(1.0f), 1.0f);
        ij = phong_light_incident(&L, p, &l);
        if (1e6 / d >= FLT_MIN)
            assert_rel(ij.x, 1e6 / d, 1e-6);
        L = phong_light_attenuated_quadratic(pos, 0.0f, 1.0f, 0.0f, v3s(1.0f), 1.0f);
        ij = phong_light_incident(&L, p, &l);
        if (1.0 / d >= FLT_MIN)
            assert_rel(ij.x, 1.0 / d, 1e-6);
        L = phong_light_attenuated_quadratic(pos, 1.0f, 0.0f, 1.0f, v3s(1.0f), 1.0f);
        ij = phong_light_incident(&L, p, &l);
        if (d <= 1e10)
            assert_rel(ij.x, 1.0 / (1.0 + d * d), 1e-6);
        else
            assert_true(ij.x >= 0.0f && ij.x < FLT_MIN); /* 1 / D^2 <= 1e-40 */
        assert_true(vec3_nonneg_finite(phong_shade(&env, &mat, p, n)));
    }
    {
        /* |light - point| = 2 FLT_MAX overflows float */
        phong_light L = phong_light_positional(phong_v3(0, 0, FLT_MAX), v3s(1.0f), 1.0f);
        phong_lighting env = env1(&L, v3s(0.0f));
        phong_vec3 l, ij = phong_light_incident(&L, phong_v3(0, 0, -FLT_MAX), &l), c;
        assert_true(vec3_nonneg_finite(ij) && ij.x <= 1.0f);
        assert_true(vec3_finite(l));
        c = phong_shade(&env, &mat, phong_v3(0, 0, -FLT_MAX), n);
        assert_true(vec3_nonneg_finite(c) && c.x <= 1.0f);
    }
}

/* EQ 11 with c1 = c2 = c3 = 0: f = 1 (the clamp of 1/0) at every distance;
 * EQ 10 with atten = 0: f = 0 at every D > 0; negative coefficients are
 * rejected (PHONG_ERROR_BAD_LIGHT), non-finite ones too (PHONG_ERROR_NON_FINITE),
 * by phong_lighting_validate and by phong_draw, which then leaves the target
 * untouched. */
static void test_attenuation_degenerate_coefficients(void **state) {
    static const float ds[] = {1e-30f, 0.5f, 1.0f, 7.0f, 1e30f};
    phong_material mat = mat_diffuse();
    phong_vec3 p = phong_v3(0, 0, 0), n = phong_v3(0, 0, 1);
    size_t i;
    int k;
    (void)state;
    for (i = 0; i < sizeof ds / sizeof ds[0]; i++) {
        phong_vec3 pos = phong_v3(0, 0, ds[i]), l;
        phong_light L = phong_light_attenuated_quadratic(pos, 0, 0, 0, v3s(1.0f), 1.0f);
        phong_lighting env = env1(&L, v3s(0.0f));
        assert_vec3_exact(phong_light_incident(&L, p, &l), 1.0, 1.0, 1.0);
        assert_vec3_exact(phong_shade(&env, &mat, p, n), 1.0, 1.0, 1.0);
        L = phong_light_attenuated(pos, 0.0f, v3s(1.0f), 1.0f);
        assert_vec3_exact(phong_light_incident(&L, p, &l), 0.0, 0.0, 0.0);
        assert_vec3_exact(phong_shade(&env, &mat, p, n), 0.0, 0.0, 0.0);
        L = phong_light_attenuated_quadratic(pos, -0.0f, -0.0f, -0.0f, v3s(1.0f), 1.0f);
        assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_OK); /* -0 is 0 */
        assert_vec3_exact(phong_shade(&env, &mat, p, n), 1.0, 1.0, 1.0);
    }
    for (k = 0; k < 12; k++) {
        phong_light L = phong_light_attenuated_quadratic(phong_v3(0, 0, 1), 1, 1, 1, v3s(1), 1);
        phong_lighting env = env1(&L, v3s(0.0f));
        phong_error want = k < 6 ? PHONG_ERROR_BAD_LIGHT : PHONG_ERROR_NON_FINITE;
        float bad = k < 6 ? (k % 2 ? -1.0f : -denorm_min()) : (k % 2 ? NAN : -INFINITY);
        phong_target t;
        phong_mesh mesh;
        phong_vec3 pos[3];
        unsigned idx[3] = {0, 1, 2};
        switch (k % 3) {
        case 0:
            L.c1 = bad;
            break;
        case 1:
            L.c2 = bad;
            break;
        default:
            L.c3 = bad;
            break;
        }
        if (k == 4 || k == 10) { /* EQ 10's numerator */
            L = phong_light_attenuated(phong_v3(0, 0, 1), bad, v3s(1.0f), 1.0f);
        }
        if (k == 5) { /* c1 + c2 D could be 0 at D = 1: still rejected */
            L = phong_light_attenuated_quadratic(phong_v3(0, 0, 1), 1, -1, 0, v3s(1), 1);
        }
        assert_int_equal(phong_lighting_validate(&env, &mat), want);
        tgt_make(&t, 8, 8, ALL_BUFS);
        pos[0] = phong_v3(-1, -1, 0);
        pos[1] = phong_v3(1, -1, 0);
        pos[2] = phong_v3(0, 1, 0);
        mesh_set(&mesh, pos, NULL, 3, idx, 1);
        assert_int_equal(phong_draw(&t, &mesh, &mat, &env, NULL, NULL), want);
        assert_int_equal(count_written(&t), 0);
        phong_target_destroy(&t);
    }
}

/* Cone half-angles 0, 90 and 180 degrees (EQ 8-9, boundary included):
 * 0 lights exactly the axis; 90 the half-space in front of the light,
 * the plane through it included; 180 everything, directly behind included. */
static void test_cone_angles(void **state) {
    phong_material mat = mat_diffuse();
    phong_light L;
    phong_lighting env;
    phong_vec3 c;
    (void)state;
    /* 0 degrees: on the axis cos a = 1 = cos 0 */
    L = phong_light_cone(phong_v3(0, 0, 0), phong_v3(0, 0, -1), 0.0f, v3s(1.0f), 2.0f);
    env = env1(&L, v3s(0.0f));
    assert_vec3_exact(phong_shade(&env, &mat, phong_v3(0, 0, -5), phong_v3(0, 0, 1)), 2, 2, 2);
    assert_vec3_exact(phong_shade(&env, &mat, phong_v3(0, 0, -1e30f), phong_v3(0, 0, 1)), 2, 2, 2);
    assert_vec3_exact(phong_shade(&env, &mat, phong_v3(0.1f, 0, -5), phong_v3(0, 0, 1)), 0, 0, 0);
    L.cone_angle = denorm_min(); /* the same as 0 */
    assert_vec3_exact(phong_shade(&env, &mat, phong_v3(0, 0, -5), phong_v3(0, 0, 1)), 2, 2, 2);
    assert_vec3_exact(phong_shade(&env, &mat, phong_v3(0.1f, 0, -5), phong_v3(0, 0, 1)), 0, 0, 0);
    /* 90 degrees (pi/2 as a float): the plane through the light is inside */
    L.cone_angle = 1.57079637f;
    assert_vec3_exact(phong_shade(&env, &mat, phong_v3(5, 0, 0), phong_v3(-1, 0, 0)), 2, 2, 2);
    assert_vec3_exact(phong_shade(&env, &mat, phong_v3(5, 0, 0.1f), phong_v3(-1, 0, 0)), 0, 0, 0);
    c = phong_shade(&env, &mat, phong_v3(5, 0, -0.1f), phong_v3(-1, 0, 0));
    assert_rel(c.x, 2.0 * 5.0 / sqrt(25.01), 1e-6);
    /* 180 degrees: everything, directly behind included */
    L.cone_angle = 3.14159274f;
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_OK);
    assert_vec3_exact(phong_shade(&env, &mat, phong_v3(0, 0, 5), phong_v3(0, 0, -1)), 2, 2, 2);
    assert_vec3_exact(phong_shade(&env, &mat, phong_v3(0, 0, -5), phong_v3(0, 0, 1)), 2, 2, 2);
    L.cone_angle = (float)3.14159265358979;
    assert_vec3_exact(phong_shade(&env, &mat, phong_v3(0, 0, 5), phong_v3(0, 0, -1)), 2, 2, 2);
    L.cone_angle = nextafterf(3.14159274f, 0.0f); /* cos rounds to -1: behind is on the boundary */
    assert_vec3_exact(phong_shade(&env, &mat, phong_v3(0, 0, 5), phong_v3(0, 0, -1)), 2, 2, 2);
    /* outside [0, pi]: rejected */
    L.cone_angle = nextafterf(3.14159274f, 4.0f);
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_ERROR_BAD_LIGHT);
    L.cone_angle = -denorm_min();
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_ERROR_BAD_LIGHT);
    /* spot and cone composed, axis parallel to the ray: factor 1 */
    L = phong_light_spot(phong_v3(0, 0, 0), phong_v3(0, 0, -1), 1e6f, v3s(1.0f), 2.0f);
    L.beam |= PHONG_BEAM_CONE;
    L.cone_angle = 0.0f;
    assert_vec3_exact(phong_shade(&env, &mat, phong_v3(0, 0, -5), phong_v3(0, 0, 1)), 2, 2, 2);
}

/* Zero-length normals: ambient only. Non-unit normals are normalised: any
 * length from the smallest denormal to FLT_MAX gives the unit normal's
 * result. */
static void test_normals_zero_and_non_unit(void **state) {
    static const float ks[] = {1e-30f, 1e-40f, 1.4e-45f, 4.0f, 1e30f, FLT_MAX};
    phong_light lights[2];
    phong_lighting env;
    phong_material mat = mat_make(phong_v3(0.5f, 0.25f, 1.0f), v3s(1.0f), 0.0f, 0.5f, 0.6f, 0.4f);
    phong_vec3 p = phong_v3(0.3f, -0.2f, 0.0f), ref, ref111, c;
    size_t i;
    (void)state;
    lights[0] = phong_light_directional(phong_v3(0.3f, 0.4f, 1.0f), v3s(1.0f), 1.0f);
    lights[1] = phong_light_positional(phong_v3(1, 2, 3), v3s(0.5f), 2.0f);
    env = env1(lights, phong_v3(0.5f, 0.5f, 0.5f));
    env.light_count = 2;
    /* ka Cd Ia = 0.5 * (0.5, 0.25, 1) * 0.5; m = 0 would light any n.l > 0 */
    assert_vec3_exact(phong_shade(&env, &mat, p, phong_v3(0, 0, 0)), 0.125, 0.0625, 0.25);
    assert_vec3_exact(phong_shade(&env, &mat, p, phong_v3(-0.0f, 0, -0.0f)), 0.125, 0.0625, 0.25);
    ref = phong_shade(&env, &mat, p, phong_v3(0, 0, 1));
    ref111 = phong_shade(&env, &mat, p, phong_v3(1, 1, 1));
    for (i = 0; i < sizeof ks / sizeof ks[0]; i++) {
        c = phong_shade(&env, &mat, p, phong_v3(0, 0, ks[i]));
        assert_vec3_exact(c, ref.x, ref.y, ref.z);
        c = phong_shade(&env, &mat, p, phong_v3(ks[i], ks[i], ks[i]));
        assert_vec3_close(c, ref111.x, ref111.y, ref111.z, 1e-6);
    }
}

/* A Phong-shaded quad whose vertex normals are opposite (+Z on the left
 * edge, -Z on the right edge): the interpolated normal passes through zero
 * in the middle. Lit from +Z and from -Z, every pixel is lit by one of the
 * two lights (n = +Z: 0.625, n = -Z: the diffuse 0.25 of the -Z light only,
 * r.v = -1: 0.375), except the pixels whose interpolated normal is exactly
 * zero, which get ambient only; every pixel is finite. (Two-sided lighting
 * is per facet and the quad faces the viewer: it changes nothing here.)
 *
 * The quad spans sx = 0.5 .. 8.5 on a 16 x 8 target: the normal's z is
 * 1 - (sx - 0.5) / 4, exact in float, and 0 at column 4's centre. */
static void test_phong_normal_through_zero(void **state) {
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[4], nrm[4];
    unsigned idx[6] = {0, 1, 2, 0, 2, 3};
    phong_light L[2] = {phong_light_directional(phong_v3(0, 0, 1), v3s(1.0f), 1.0f),
                        phong_light_directional(phong_v3(0, 0, -1), v3s(1.0f), 1.0f)};
    phong_lighting env = env1(L, v3s(0.5f));
    /* ambient ka Cd Ia = 0.5 * 0.5 * 0.5 = 0.125; lit: + kd Cd + ks Cs = 0.25 + 0.25 */
    phong_material mat = mat_make(v3s(0.5f), v3s(1.0f), 8.0f, 0.5f, 0.5f, 0.25f);
    phong_render r = render_default();
    phong_stats st;
    int x, y, proj;
    (void)state;
    env.light_count = 2;
    env.two_sided = 1;
    for (proj = 0; proj < 2; proj++) {
        tgt_make(&t, 16, 8, ALL_BUFS);
        pos[0] = px2ndc(16, 8, 0.5, 8.0);
        pos[1] = px2ndc(16, 8, 8.5, 8.0);
        pos[2] = px2ndc(16, 8, 8.5, 0.0);
        pos[3] = px2ndc(16, 8, 0.5, 0.0);
        nrm[0] = nrm[3] = phong_v3(0, 0, 1);
        nrm[1] = nrm[2] = phong_v3(0, 0, -1);
        r = render_default();
        r.shading = PHONG_SHADING_PHONG;
        if (proj) { /* the same quad seen in perspective, tilted: w varies */
            int k;
            for (k = 0; k < 4; k++)
                pos[k] = phong_v3(pos[k].x * 2.0f, pos[k].y * 2.0f, k == 1 || k == 2 ? -3 : -2);
            r.projection = phong_mat4_perspective(1.2f, 2.0f, 0.5f, 10.0f);
        }
        mesh_set(&mesh, pos, nrm, 4, idx, 2);
        memset(&st, 0, sizeof st);
        assert_int_equal(phong_draw(&t, &mesh, &mat, &env, &r, &st), PHONG_OK);
        assert_true(rgb_all_finite(&t));
        for (y = 0; y < t.height; y++)
            for (x = 0; x < t.width; x++) {
                size_t i = (size_t)y * 16u + (size_t)x;
                phong_vec3 c = px_rgb(&t, x, y);
                if (!px_written(&t, i))
                    continue;
                if (c.x == 0.125f) /* ambient only */
                    assert_true(c.y == 0.125f && c.z == 0.125f);
                else if (c.x < 0.5f)
                    assert_vec3_close(c, 0.375, 0.375, 0.375, 1e-6);
                else
                    assert_vec3_close(c, 0.625, 0.625, 0.625, 1e-6);
                if (!proj) {
                    /* columns 0..7 covered (the right edge sx = 8.5 is not), column 4 ambient */
                    assert_true(x < 8);
                    if (x == 4)
                        assert_vec3_exact(c, 0.125, 0.125, 0.125);
                    else if (x > 4)
                        assert_vec3_exact(c, 0.375, 0.375, 0.375);
                    else
                        assert_vec3_exact(c, 0.625, 0.625, 0.625);
                }
            }
        if (!proj)
            assert_int_equal(count_written(&t), 8 * 8);
        else
            assert_true(count_written(&t) > 0);
        phong_target_destroy(&t);
    }
}

/* Colours and intensities above 1 are not clamped (linear float RGB keeps
 * them, 8-bit saturates), up to the validated bound 1e6; above it the
 * input is rejected. The largest valid inputs give finite results. */
static void test_colors_above_one(void **state) {
    phong_light L = phong_light_directional(phong_v3(0, 0, 1), phong_v3(1, 2, 0.5f), 1000.0f);
    phong_lighting env = env1(&L, phong_v3(5, 6, 7));
    phong_material mat = mat_make(phong_v3(2, 3, 4), v3s(5.0f), 1.0f, 2.0f, 3.0f, 4.0f);
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[4], nrm[4];
    unsigned idx[6] = {0, 1, 2, 0, 2, 3};
    phong_render r = render_default();
    int s, k;
    (void)state;
    /* ambient (2,3,4)*2*(5,6,7) = (20,36,56); Ij = (1000,2000,500);
     * kd Cd + ks Cs = (6,9,12) + 20 = (26,29,32); total (26020, 58036, 16056) */
    assert_vec3_exact(phong_shade(&env, &mat, phong_v3(0, 0, 0), phong_v3(0, 0, 1)), 26020.0,
                      58036.0, 16056.0);
    pos[0] = phong_v3(-1, -1, 0);
    pos[1] = phong_v3(1, -1, 0);
    pos[2] = phong_v3(1, 1, 0);
    pos[3] = phong_v3(-1, 1, 0);
    for (k = 0; k < 4; k++)
        nrm[k] = phong_v3(0, 0, 1);
    mesh_set(&mesh, pos, nrm, 4, idx, 2);
    for (s = PHONG_SHADING_FLAT; s <= PHONG_SHADING_PHONG; s++) {
        tgt_make(&t, 4, 4, ALL_BUFS);
        r.shading = (phong_shading)s;
        assert_int_equal(phong_draw(&t, &mesh, &mat, &env, &r, NULL), PHONG_OK);
        assert_vec3_exact(px_rgb(&t, 1, 2), 26020.0, 58036.0, 16056.0);
        assert_true(t.rgba8[4 * 9] == 255 && t.rgba8[4 * 9 + 1] == 255 &&
                    t.rgba8[4 * 9 + 2] == 255 && t.rgba8[4 * 9 + 3] == 255);
        phong_target_destroy(&t);
    }
    /* the bound: 1e6 accepted, the next float rejected */
    {
        phong_light big[4];
        phong_lighting e4;
        phong_material mb = mat_make(v3s(1e6f), v3s(1e6f), 1e6f, 1e6f, 1e6f, 1e6f);
        phong_vec3 c;
        float above = nextafterf(1e6f, 2e6f);
        for (k = 0; k < 4; k++) {
            big[k] = phong_light_positional(phong_v3((float)k, 1, 1), v3s(1e6f), 1e6f);
            big[k].attenuation = PHONG_ATTEN_QUADRATIC;
        }
        big[0] = phong_light_directional(phong_v3(0, 0, 1), v3s(1e6f), 1e6f);
        e4 = env1(big, v3s(1e6f));
        e4.light_count = 4;
        assert_int_equal(phong_lighting_validate(&e4, &mb), PHONG_OK);
        c = phong_shade(&e4, &mb, phong_v3(0, 0, 0), phong_v3(0, 0, 1));
        assert_true(vec3_nonneg_finite(c));
        assert_true(c.x >= 1e24f); /* 1e6^3 ambient + 1e6^2 * 1e6 * 2 per light */
        tgt_make(&t, 4, 4, ALL_BUFS);
        r.flags = PHONG_NO_DEPTH_TEST;
        for (s = PHONG_SHADING_FLAT; s <= PHONG_SHADING_PHONG; s++) {
            r.shading = (phong_shading)s;
            assert_int_equal(phong_draw(&t, &mesh, &mb, &e4, &r, NULL), PHONG_OK);
            assert_true(rgb_all_finite(&t));
            assert_true(px_rgb(&t, 0, 0).x >= 1e24f);
        }
        phong_target_destroy(&t);
        big[1].intensity = above;
        assert_int_equal(phong_lighting_validate(&e4, &mb), PHONG_ERROR_BAD_LIGHT);
        big[1].intensity = 1e6f;
        big[2].color.y = above;
        assert_int_equal(phong_lighting_validate(&e4, &mb), PHONG_ERROR_BAD_LIGHT);
        big[2].color.y = 1e6f;
        e4.ambient.z = above;
        assert_int_equal(phong_lighting_validate(&e4, &mb), PHONG_ERROR_INVALID_ARGUMENT);
        e4.ambient.z = 1e6f;
        for (k = 0; k < 5; k++) {
            phong_material mm = mb;
            if (k == 0)
                mm.cd.x = above;
            if (k == 1)
                mm.cs.z = above;
            if (k == 2)
                mm.ka = above;
            if (k == 3)
                mm.kd = above;
            if (k == 4)
                mm.ks = above;
            assert_int_equal(phong_lighting_validate(&e4, &mm), PHONG_ERROR_BAD_MATERIAL);
        }
        mb.m = FLT_MAX; /* any finite exponent is valid */
        assert_int_equal(phong_lighting_validate(&e4, &mb), PHONG_OK);
        assert_true(vec3_nonneg_finite(phong_shade(&e4, &mb, phong_v3(0, 0, 0), v3s(1.0f))));
    }
}

/* Denormal inputs anywhere: finite, non-negative results; a denormal
 * direction or normal is normalised exactly like its scaled-up twin; a
 * denormal exponent acts as 0 < m << 1. */
static void test_denormal_inputs(void **state) {
    float d = denorm_min();
    phong_light L = phong_light_directional(phong_v3(0, 0, d), v3s(1.0f), 1.0f);
    phong_lighting env = env1(&L, v3s(0.0f));
    phong_material mat = mat_diffuse();
    phong_vec3 c;
    (void)state;
    assert_vec3_exact(phong_shade(&env, &mat, phong_v3(0, 0, 0), phong_v3(0, 0, d)), 1, 1, 1);
    /* denormal colour, intensity, coefficients, ambient: tiny or zero, finite */
    L = phong_light_positional(phong_v3(d, d, 1.0f), v3s(d), d);
    env = env1(&L, v3s(d));
    mat = mat_make(v3s(d), v3s(d), d, d, d, d);
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_OK);
    c = phong_shade(&env, &mat, phong_v3(d, -d, 0), phong_v3(d, d, d));
    assert_true(vec3_nonneg_finite(c) && c.x <= FLT_MIN);
    /* a denormal exponent: x^m rounds to 1 for x = 0.5, 0^m = 0 */
    L = phong_light_directional(phong_v3(0, 0, 1), v3s(1.0f), 1.0f);
    env = env1(&L, v3s(0.0f));
    mat = mat_specular(d);
    env.view_direction = phong_v3(0, 0.8660254f, 0.5f); /* r.v = 0.5 */
    c = phong_shade(&env, &mat, phong_v3(0, 0, 0), phong_v3(0, 0, 1));
    assert_rel(c.x, 1.0, 1e-6);
    env.view_direction = phong_v3(0, 1, 0); /* r.v = 0 */
    c = phong_shade(&env, &mat, phong_v3(0, 0, 0), phong_v3(0, 0, 1));
    assert_vec3_exact(c, 0, 0, 0);
    /* a spot with a denormal axis: the axis normalises to (0, 0, -1) */
    L = phong_light_spot(phong_v3(0, 0, 0), phong_v3(0, 0, -d), 2.0f, v3s(1.0f), 1.0f);
    env = env1(&L, v3s(0.0f));
    mat = mat_diffuse();
    assert_vec3_exact(phong_shade(&env, &mat, phong_v3(0, 0, -3), phong_v3(0, 0, 1)), 1, 1, 1);
}

/* ======================================================================================
 * Extreme geometry
 * ====================================================================================== */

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

/* Draws `mesh` (identity matrices, depth test off) into a fresh sentinel
 * target and returns the fragment count. */
static long draw_count(phong_target *t, const phong_mesh *mesh, const scene *sc,
                       phong_shading shading) {
    phong_render r = render_default();
    phong_stats st;
    r.shading = shading;
    r.flags = PHONG_NO_DEPTH_TEST;
    tgt_sentinel(t);
    memset(&st, 0, sizeof st);
    assert_int_equal(phong_draw(t, mesh, &sc->mat, &sc->env, &r, &st), PHONG_OK);
    return st.pixels;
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

/* A ground quad crossing the near plane, its back vertices behind the eye
 * (up to 1e9 behind), at the eye plane (w = 0) or just in front of it
 * (w = 1e-30): seen with a 90 degree perspective it covers exactly the
 * bottom half of a 64 x 64 target, each pixel once. Its far edge (1000
 * units ahead) projects to y_ndc = -0.001, between rows 31 and 32; its
 * side edges leave the screen at the bottom corners. A triangle wholly
 * behind the eye is clipped. */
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
    {
        /* wholly behind the eye, and wholly at w = 0: nothing drawn, counted as clipped */
        phong_stats st;
        pos[0] = phong_v3(-1, -1, 1);
        pos[1] = phong_v3(1, -1, 2);
        pos[2] = phong_v3(0, 1, 1e9f);
        pos[3] = phong_v3(0, 0, 0);
        idx[3] = 3;
        idx[4] = 3;
        idx[5] = 3;
        mesh_set(&mesh, pos, nrm, 4, idx, 2);
        tgt_sentinel(&t);
        memset(&st, 0, sizeof st);
        assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, &r, &st), PHONG_OK);
        assert_int_equal(count_written(&t), 0);
        assert_int_equal(st.clipped, 2);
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

/* ======================================================================================
 * Extreme targets and sizes
 * ====================================================================================== */

/* 1 x 1: a triangle over the pixel centre draws it once; one beside it does
 * not touch it. */
static void test_target_1x1(void **state) {
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[6];
    unsigned idx[6] = {0, 1, 2, 3, 4, 5};
    scene sc;
    phong_render r = render_default();
    phong_stats st;
    int s;
    (void)state;
    scene_init(&sc);
    pos[0] = phong_v3(-1, -1, 0);
    pos[1] = phong_v3(1, -1, 0);
    pos[2] = phong_v3(0, 1, 0);
    pos[3] = phong_v3(0.1f, 0.1f, 0); /* beside the centre (0, 0) */
    pos[4] = phong_v3(1, 0.1f, 0);
    pos[5] = phong_v3(1, 1, 0);
    for (s = PHONG_SHADING_FLAT; s <= PHONG_SHADING_PHONG; s++) {
        tgt_make(&t, 1, 1, ALL_BUFS);
        r.shading = (phong_shading)s;
        mesh_set(&mesh, pos + 3, NULL, 3, idx, 1);
        memset(&st, 0, sizeof st);
        assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, &r, &st), PHONG_OK);
        assert_int_equal(st.pixels, 0);
        assert_int_equal(count_written(&t), 0);
        mesh_set(&mesh, pos, NULL, 6, idx, 2);
        assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, &r, &st), PHONG_OK);
        assert_int_equal(st.pixels, 1);
        assert_int_equal(count_written(&t), 1);
        assert_true(rgb_all_finite(&t));
        assert_true(t.depth[0] >= 0.0f && t.depth[0] <= 1.0f);
        phong_target_destroy(&t);
    }
}

/* 16384 x 16 and 16 x 16384 (the largest width and height): a huge quad
 * covers every pixel exactly once, the last one included. */
static void test_target_max_width_height(void **state) {
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[4];
    unsigned idx[6] = {0, 1, 2, 0, 2, 3};
    scene sc;
    int k;
    (void)state;
    scene_init(&sc);
    pos[0] = phong_v3(-1e9f, -1e9f, 0);
    pos[1] = phong_v3(1e9f, -1e9f, 0);
    pos[2] = phong_v3(1e9f, 1e9f, 0);
    pos[3] = phong_v3(-1e9f, 1e9f, 0);
    mesh_set(&mesh, pos, NULL, 4, idx, 2);
    for (k = 0; k < 2; k++) {
        int w = k ? 16 : PHONG_MAX_TARGET_SIZE, h = k ? PHONG_MAX_TARGET_SIZE : 16;
        assert_int_equal(phong_target_create(&t, w, h, PHONG_BUFFER_RGB | PHONG_BUFFER_DEPTH),
                         PHONG_OK);
        assert_int_equal(draw_count(&t, &mesh, &sc, PHONG_SHADING_FLAT), (long)w * h);
        assert_int_equal(count_written(&t), (long)w * h);
        assert_true(px_written(&t, npix(&t) - 1));
        assert_true(rgb_all_finite(&t));
        phong_target_destroy(&t);
    }
}

/* 16384 x 16384 without buffers (no memory: see the top comment): the draw
 * accepts the size, walks all 2^28 pixels of a screen-covering quad and
 * counts each once; with a scissor tile in the far corner it counts the
 * tile. */
static void test_target_16384_squared(void **state) {
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[4], nrm[4];
    unsigned idx[6] = {0, 1, 2, 0, 2, 3};
    scene sc;
    phong_render r = render_default();
    phong_stats st;
    int k;
    (void)state;
    scene_init(&sc);
    memset(&t, 0, sizeof t);
    t.width = t.height = PHONG_MAX_TARGET_SIZE;
    pos[0] = phong_v3(-1e9f, -1e9f, 0);
    pos[1] = phong_v3(1e9f, -1e9f, 0);
    pos[2] = phong_v3(1e9f, 1e9f, 0);
    pos[3] = phong_v3(-1e9f, 1e9f, 0);
    for (k = 0; k < 4; k++)
        nrm[k] = phong_v3(0, 0, 1);
    mesh_set(&mesh, pos, nrm, 4, idx, 2);
    r.shading = PHONG_SHADING_FLAT;
    memset(&st, 0, sizeof st);
    assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, &r, &st), PHONG_OK);
    assert_int_equal(st.pixels, (long)PHONG_MAX_TARGET_SIZE * PHONG_MAX_TARGET_SIZE);
    r.shading = PHONG_SHADING_PHONG;
    r.x0 = r.y0 = PHONG_MAX_TARGET_SIZE - 37;
    r.x1 = r.y1 = PHONG_MAX_TARGET_SIZE;
    memset(&st, 0, sizeof st);
    assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, &r, &st), PHONG_OK);
    assert_int_equal(st.pixels, 37 * 37);
    phong_target_clear(&t, v3s(1.0f), 1.0f); /* no buffers: nothing to do, no crash */
}

/* Sizes: 0, negative, above PHONG_MAX_TARGET_SIZE are PHONG_ERROR_BAD_SIZE
 * (decided before any allocation; the target is zeroed); unknown buffer bits
 * are PHONG_ERROR_INVALID_ARGUMENT; phong_draw refuses a target of a bad
 * size without touching its buffers; phong_target_clear ignores it. */
static void test_target_bad_sizes(void **state) {
    static const int bad[][2] = {{0, 0},
                                 {0, 1},
                                 {1, 0},
                                 {-1, 1},
                                 {1, -1},
                                 {-16384, -16384},
                                 {INT_MIN, 1},
                                 {1, INT_MIN},
                                 {INT_MAX, 1},
                                 {1, INT_MAX},
                                 {INT_MAX, INT_MAX},
                                 {16385, 1},
                                 {1, 16385},
                                 {16385, 16385},
                                 {65536, 65536}};
    phong_target t;
    float px[3] = {SENT_RGB, SENT_RGB, SENT_RGB};
    phong_mesh mesh;
    phong_vec3 pos[3];
    unsigned idx[3] = {0, 1, 2};
    scene sc;
    size_t i;
    (void)state;
    scene_init(&sc);
    pos[0] = phong_v3(-1, -1, 0);
    pos[1] = phong_v3(1, -1, 0);
    pos[2] = phong_v3(0, 1, 0);
    mesh_set(&mesh, pos, NULL, 3, idx, 1);
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        memset(&t, 0x7f, sizeof t);
        assert_int_equal(phong_target_create(&t, bad[i][0], bad[i][1], ALL_BUFS),
                         PHONG_ERROR_BAD_SIZE);
        assert_true(t.width == 0 && t.height == 0 && !t.rgb && !t.rgba8 && !t.depth);
        phong_target_destroy(&t);
        /* a caller-made target of that size, with a one-pixel buffer that must stay untouched */
        t.width = bad[i][0];
        t.height = bad[i][1];
        t.rgb = px;
        assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, NULL, NULL), PHONG_ERROR_BAD_SIZE);
        phong_target_clear(&t, v3s(1.0f), 1.0f);
        assert_true(px[0] == SENT_RGB && px[1] == SENT_RGB && px[2] == SENT_RGB);
    }
    assert_int_equal(phong_target_create(&t, 4, 4, 8u), PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_target_create(NULL, 4, 4, ALL_BUFS), PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_target_create(&t, 4, 4, 0u), PHONG_OK); /* no buffers is valid */
    phong_target_destroy(&t);
}

/* Mesh generator sizes that would overflow int or exceed the vertex limit:
 * PHONG_ERROR_BAD_SIZE before any allocation, the mesh zeroed. */
static void test_mesh_generator_bad_sizes(void **state) {
    phong_mesh m;
    (void)state;
    memset(&m, 0x7f, sizeof m);
    assert_int_equal(phong_mesh_sphere(&m, INT_MAX, INT_MAX), PHONG_ERROR_BAD_SIZE);
    assert_true(!m.positions && !m.indices && m.vertex_count == 0 && m.triangle_count == 0);
    assert_int_equal(phong_mesh_sphere(&m, 8192, 8192), PHONG_ERROR_BAD_SIZE);
    assert_int_equal(phong_mesh_sphere(&m, 2, 2), PHONG_ERROR_BAD_SIZE);
    assert_int_equal(phong_mesh_sphere(&m, 3, INT_MIN), PHONG_ERROR_BAD_SIZE);
    assert_int_equal(phong_mesh_plane(&m, INT_MAX, 1), PHONG_ERROR_BAD_SIZE);
    assert_int_equal(phong_mesh_plane(&m, 1, INT_MAX), PHONG_ERROR_BAD_SIZE);
    assert_int_equal(phong_mesh_plane(&m, 0, 1), PHONG_ERROR_BAD_SIZE);
    assert_int_equal(phong_mesh_plane(&m, -5, -5), PHONG_ERROR_BAD_SIZE);
    assert_int_equal(phong_mesh_torus(&m, 1.0f, 0.25f, INT_MAX, INT_MAX), PHONG_ERROR_BAD_SIZE);
    assert_int_equal(phong_mesh_torus(&m, 1.0f, 0.25f, 8192, 8192), PHONG_ERROR_BAD_SIZE);
    assert_true(!m.positions && !m.indices && m.vertex_count == 0 && m.triangle_count == 0);
    phong_mesh_free(&m);
}

/* Mesh counts and indices: negative counts are PHONG_ERROR_INVALID_ARGUMENT,
 * an index at or past vertex_count (up to 0xffffffff) PHONG_ERROR_BAD_INDEX;
 * the target is untouched. Scissor rectangles outside the target or
 * inverted are PHONG_ERROR_INVALID_ARGUMENT; an empty one draws nothing. */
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
    idx[2] = 3;
    assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, NULL, NULL), PHONG_ERROR_BAD_INDEX);
    idx[2] = 0xffffffffu;
    assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, NULL, NULL), PHONG_ERROR_BAD_INDEX);
    idx[2] = 0x80000000u;
    assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, NULL, NULL), PHONG_ERROR_BAD_INDEX);
    idx[2] = 2;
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

#ifdef HAVE_FORK
/* Skips the calling test where the environment sets PHONG_TEST_NO_FORK: an
 * emulator that cannot start a process (CI's qemu-user). */
static void need_fork(void) {
    if (getenv("PHONG_TEST_NO_FORK")) {
        print_message("no fork here (PHONG_TEST_NO_FORK): skipped\n");
        skip();
    }
}

/* Runs fn in a child process: 1 when it exits with status 0, 0 when it
 * fails, crashes or a sanitizer stops it. */
static int run_isolated(int (*fn)(void)) {
    int status = 0;
    pid_t pid;
    need_fork();
    fflush(NULL);
    pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0)
        _exit(fn() ? 0 : 1);
    if (waitpid(pid, &status, 0) != pid)
        return -1;
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

static int draw_triangle_count_overflow(void) {
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[3];
    unsigned idx[3] = {0, 1, 2};
    scene sc;
    float px[3];
    phong_error e;
    scene_init(&sc);
    memset(&t, 0, sizeof t);
    t.width = t.height = 1;
    t.rgb = px;
    pos[0] = phong_v3(-1, -1, 0);
    pos[1] = phong_v3(1, -1, 0);
    pos[2] = phong_v3(0, 1, 0);
    /* 3 * triangle_count overflows int; the draw must not read 3 * 715827883 indices */
    mesh_set(&mesh, pos, NULL, 3, idx, INT_MAX / 3 + 1);
    e = phong_draw(&t, &mesh, &sc.mat, &sc.env, NULL, NULL);
    if (e != PHONG_ERROR_INVALID_ARGUMENT && e != PHONG_ERROR_BAD_SIZE) {
        fprintf(stderr, "triangle_count INT_MAX/3+1: got %s\n", phong_error_string(e));
        return 0;
    }
    return 1;
}
#endif

/* triangle_count so large that 3 * triangle_count overflows int: rejected
 * (PHONG_ERROR_INVALID_ARGUMENT, or PHONG_ERROR_BAD_SIZE) before any index
 * is read. Run in a child process, since the failure mode is a crash. */
static void test_triangle_count_overflow(void **state) {
    (void)state;
#ifdef HAVE_FORK
    assert_int_equal(run_isolated(draw_triangle_count_overflow), 1);
#else
    skip();
#endif
}

/* ======================================================================================
 * Non-finite input
 * ====================================================================================== */

/* Four triangles in the four quadrants of a 32 x 32 target, 3 vertices each. */
static void quadrant_mesh(phong_vec3 *pos, phong_vec3 *nrm, phong_vec3 *col, unsigned *idx) {
    int q, k;
    for (q = 0; q < 4; q++) {
        double ox = (q & 1) ? 16.0 : 0.0, oy = (q & 2) ? 16.0 : 0.0;
        pos[3 * q] = px2ndc(32, 32, ox + 1.25, oy + 14.5);
        pos[3 * q + 1] = px2ndc(32, 32, ox + 14.75, oy + 14.0);
        pos[3 * q + 2] = px2ndc(32, 32, ox + 7.5, oy + 1.25);
        for (k = 0; k < 3; k++) {
            nrm[3 * q + k] = phong_v3(0.1f * (float)k, 0.2f, 1.0f);
            col[3 * q + k] = phong_v3(0.2f, 0.3f * (float)(k + 1), 0.9f);
            idx[3 * q + k] = (unsigned)(3 * q + k);
        }
    }
}

/* Finite input whose perspective divide leaves float: a projection of
 * denormal or tiny entries makes w so small that 1/w, or a varying times it,
 * passes 1e24 (1/w itself is Inf in float at w = 1e-40). The planes of such
 * a triangle would overflow and its pixels be NaN: it is counted non-finite
 * and nothing is written, in Gouraud and Phong shading, perspective and
 * affine, with vertex colours. */
static void test_perspective_overflow_skipped(void **state) {
    static const float ws[] = {1e-40f, 1e-30f, 3e-25f};
    phong_vec3 pos[3], col[3];
    unsigned idx[3] = {0, 1, 2};
    int k, s, aff;
    (void)state;
    pos[0] = phong_v3(-5, -5, 0);
    pos[1] = phong_v3(5, -4.9f, 0);
    pos[2] = phong_v3(-4, 4, 0);
    col[0] = phong_v3(0, 0, 0);
    col[1] = phong_v3(1, 1, 1);
    col[2] = phong_v3(0, 1, 0);
    for (k = 0; k < 3; k++)
        for (s = PHONG_SHADING_GOURAUD; s <= PHONG_SHADING_PHONG; s++)
            for (aff = 0; aff < 2; aff++) {
                phong_target t;
                phong_mesh m = phong_mesh_defaults();
                phong_material mat = phong_material_plastic();
                phong_lighting env = phong_lighting_defaults();
                phong_render r = phong_render_defaults();
                phong_stats st = phong_stats_defaults();
                size_t i, n = 16 * 16 * 3;
                m.vertex_count = 3;
                m.triangle_count = 1;
                m.positions = pos;
                m.colors = col;
                m.indices = idx;
                env.ambient = phong_v3(1, 1, 1);
                r.shading = (phong_shading)s;
                r.flags = aff ? PHONG_AFFINE : 0u;
                r.model = r.view = phong_mat4_identity();
                memset(&r.projection, 0, sizeof r.projection);
                r.projection.m[0] = r.projection.m[5] = r.projection.m[10] = ws[k] * 0.1f;
                r.projection.m[15] = ws[k];
                assert_int_equal(
                    phong_target_create(&t, 16, 16,
                                        PHONG_BUFFER_RGB | PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH),
                    PHONG_OK);
                phong_target_clear(&t, phong_v3(0.25f, 0.25f, 0.25f), 1.0f);
                assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, &st), PHONG_OK);
                for (i = 0; i < n; i++) /* affine: no divide, the varyings small: drawn */
                    assert_true(aff ? t.rgb[i] - t.rgb[i] == 0.0f : t.rgb[i] == 0.25f);
                assert_int_equal(st.non_finite, aff ? 0 : 1);
                assert_true(aff ? st.pixels > 0 : st.pixels == 0);
                phong_target_destroy(&t);
            }
}

/* The case a random search of such projections found first (the header
 * before the rule above drew it with a NaN in the float RGB buffer):
 * Phong, vertex colours, plastic, ambient 1, no light, w about 3.6e-39. */
static void test_perspective_overflow_found_case(void **state) {
    phong_vec3 pos[3], col[3];
    unsigned idx[3] = {0, 1, 2};
    phong_target t;
    phong_mesh m = phong_mesh_defaults();
    phong_material mat = phong_material_plastic();
    phong_lighting env = phong_lighting_defaults();
    phong_render r = phong_render_defaults();
    phong_stats st = phong_stats_defaults();
    int i;
    (void)state;
    pos[0] = phong_v3(0x1.891c74p+2f, -0x1.f622b8p+1f, 0x1.0ceebp-2f);
    pos[1] = phong_v3(0x1.af948p+0f, 0x1.08d9b4p+3f, -0x1.f1e188p-1f);
    pos[2] = phong_v3(-0x1.1ad668p+1f, 0x1.d7b108p+1f, -0x1.c7896p-4f);
    col[0] = phong_v3(0x1.a81428p-1f, 0x1.a0791cp-1f, 0x1.8ea12p-3f);
    col[1] = phong_v3(0x1.ce960ap-1f, 0x1.61d09cp-2f, 0x1.1ab9cp-2f);
    col[2] = phong_v3(0x1.5473a8p-2f, 0x1.e78898p-1f, 0x1.869ee4p-1f);
    m.vertex_count = 3;
    m.triangle_count = 1;
    m.positions = pos;
    m.colors = col;
    m.indices = idx;
    env.ambient = phong_v3(1, 1, 1);
    r.shading = PHONG_SHADING_PHONG;
    r.model = r.view = phong_mat4_identity();
    r.model.m[0] = r.model.m[5] = 0x1.701ddp-2f;
    memset(&r.projection, 0, sizeof r.projection);
    r.projection.m[0] = 0x1.e1c8p-131f;
    r.projection.m[5] = 0x1.d49a4p-131f;
    r.projection.m[10] = 0x1.f2df8p-132f;
    r.projection.m[15] = 0x1.37cbcp-128f;
    assert_int_equal(
        phong_target_create(&t, 16, 16, PHONG_BUFFER_RGB | PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH),
        PHONG_OK);
    phong_target_clear(&t, phong_v3(0, 0, 0), 1.0f);
    assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, &st), PHONG_OK);
    for (i = 0; i < 16 * 16 * 3; i++)
        assert_true(t.rgb[i] - t.rgb[i] == 0.0f);
    assert_int_equal(st.non_finite, 1);
    phong_target_destroy(&t);
}

/* NaN or Inf in one vertex's position, normal or colour: the triangles using
 * it are skipped and counted in stats.non_finite; the others are drawn
 * exactly as if the bad triangle were not in the mesh (the target is
 * compared bit for bit), in every shading mode, with and without normals. */
static void test_non_finite_vertex_skipped(void **state) {
    phong_vec3 pos[12], nrm[12], col[12];
    unsigned idx[12], idx_ref[9];
    float bads[3];
    scene sc;
    int s, which, b, comp, withn, failures = 0;
    (void)state;
    scene_init(&sc);
    bads[0] = NAN;
    bads[1] = INFINITY;
    bads[2] = -INFINITY;
    quadrant_mesh(pos, nrm, col, idx);
    memcpy(idx_ref, idx, 6 * sizeof(unsigned));
    memcpy(idx_ref + 6, idx + 9, 3 * sizeof(unsigned)); /* without triangle 2 */
    for (withn = 0; withn < 2; withn++)
        for (which = 0; which < 3; which++) /* position, normal, colour */
            for (b = 0; b < 3; b++)
                for (comp = 0; comp < 3; comp++)
                    for (s = PHONG_SHADING_FLAT; s <= PHONG_SHADING_PHONG; s++) {
                        phong_target ref, t;
                        phong_mesh mesh;
                        phong_render r = render_default();
                        phong_stats st;
                        phong_vec3 bp[12], bn[12], bc[12];
                        float *f;
                        int unused;
                        if (which == 1 && !withn)
                            continue;
                        memcpy(bp, pos, sizeof bp);
                        memcpy(bn, nrm, sizeof bn);
                        memcpy(bc, col, sizeof bc);
                        f = which == 0 ? &bp[7].x : which == 1 ? &bn[7].x : &bc[7].x;
                        f[comp] = bads[b];
                        /* flat shading does not use vertex normals: a bad one changes nothing */
                        unused = which == 1 && s == PHONG_SHADING_FLAT;
                        r.shading = (phong_shading)s;
                        tgt_make(&ref, 32, 32, ALL_BUFS);
                        tgt_make(&t, 32, 32, ALL_BUFS);
                        mesh_set(&mesh, pos, withn ? nrm : NULL, 12, unused ? idx : idx_ref,
                                 unused ? 4 : 3);
                        mesh.colors = col;
                        assert_int_equal(phong_draw(&ref, &mesh, &sc.mat, &sc.env, &r, NULL),
                                         PHONG_OK);
                        mesh_set(&mesh, bp, withn ? bn : NULL, 12, idx, 4);
                        mesh.colors = bc;
                        memset(&st, 0, sizeof st);
                        if (phong_draw(&t, &mesh, &sc.mat, &sc.env, &r, &st) != PHONG_OK ||
                            st.non_finite != (unused ? 0 : 1) || !tgt_equal(&t, &ref)) {
                            print_error("bad %s[7].%c = %g, shading %d, normals %d: "
                                        "non_finite %ld, same pixels %d\n",
                                        which == 0   ? "position"
                                        : which == 1 ? "normal"
                                                     : "colour",
                                        'x' + comp, (double)bads[b], s, withn, st.non_finite,
                                        tgt_equal(&t, &ref));
                            failures++;
                        }
                        assert_int_equal(st.triangles, 4);
                        phong_target_destroy(&ref);
                        phong_target_destroy(&t);
                    }
    assert_int_equal(failures, 0);
}

/* A vertex colour above the validated bound (1e6) is treated like a
 * non-finite one: the triangle is skipped and counted in stats.non_finite. */
static void test_vertex_color_out_of_range_skipped(void **state) {
    phong_vec3 pos[12], nrm[12], col[12];
    unsigned idx[12];
    phong_target t;
    phong_mesh mesh;
    phong_stats st;
    scene sc;
    (void)state;
    scene_init(&sc);
    quadrant_mesh(pos, nrm, col, idx);
    col[4].y = 2e6f;
    col[10].z = -1.0f;
    mesh_set(&mesh, pos, nrm, 12, idx, 4);
    mesh.colors = col;
    tgt_make(&t, 32, 32, ALL_BUFS);
    memset(&st, 0, sizeof st);
    assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, NULL, &st), PHONG_OK);
    assert_int_equal(st.non_finite, 2);
    assert_true(rgb_all_finite(&t));
    phong_target_destroy(&t);
}

/* Finite input that overflows in the transform (positions 1e30 through a
 * scale of 1e30): the triangle is skipped and counted, the rest drawn. */
static void test_transform_overflow_skipped(void **state) {
    phong_vec3 pos[12], nrm[12], col[12];
    unsigned idx[12];
    phong_target t;
    phong_mesh mesh;
    phong_stats st;
    phong_render r = render_default();
    scene sc;
    int s;
    (void)state;
    scene_init(&sc);
    quadrant_mesh(pos, nrm, col, idx);
    pos[5] = phong_v3(1e30f, 1e30f, 0.0f);
    r.model = phong_mat4_scale(phong_v3(1e10f, 1e10f, 1.0f));
    r.projection = phong_mat4_scale(phong_v3(1e-10f, 1e-10f, 1.0f));
    for (s = PHONG_SHADING_FLAT; s <= PHONG_SHADING_PHONG; s++) {
        r.shading = (phong_shading)s;
        mesh_set(&mesh, pos, nrm, 12, idx, 4);
        tgt_make(&t, 32, 32, ALL_BUFS);
        memset(&st, 0, sizeof st);
        assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, &r, &st), PHONG_OK);
        assert_int_equal(st.non_finite, 1);
        assert_true(st.pixels > 0);
        assert_true(rgb_all_finite(&t));
        phong_target_destroy(&t);
    }
}

/* Singular and near-singular model matrices (a sphere flattened to a disc by
 * a scale of (1, 0, 1), seen from above; one squashed by 1e-39 in x, seen
 * from +x): flat, Gouraud and Phong shading draw, cover the same pixels, and
 * a job begins and draws them as phong_draw does. */
static void test_singular_model_matrix(void **state) {
    phong_mesh sphere;
    scene sc;
    int k, s, i;
    (void)state;
    scene_init(&sc);
    assert_int_equal(phong_mesh_sphere(&sphere, 24, 12), PHONG_OK);
    for (k = 0; k < 2; k++) {
        phong_render r = render_default();
        phong_target t[3], jt;
        phong_job *job;
        long lit = 0;
        r.model = phong_mat4_scale(k == 0 ? phong_v3(1, 0, 1) : phong_v3(1e-39f, 1, 1));
        r.view = k == 0
                     ? phong_mat4_look_at(phong_v3(0, 3, 0), phong_v3(0, 0, 0), phong_v3(0, 0, -1))
                     : phong_mat4_look_at(phong_v3(3, 0, 0), phong_v3(0, 0, 0), phong_v3(0, 1, 0));
        r.projection = phong_mat4_perspective(0.9f, 1.0f, 0.5f, 10.0f);
        r.cull = PHONG_CULL_NONE;
        for (s = 0; s < 3; s++) {
            phong_stats st;
            memset(&st, 0, sizeof st);
            r.shading = (phong_shading)(PHONG_SHADING_FLAT + s);
            tgt_make(&t[s], 48, 48, ALL_BUFS);
            assert_int_equal(phong_draw(&t[s], &sphere, &sc.mat, &sc.env, &r, &st), PHONG_OK);
            assert_true(rgb_all_finite(&t[s]));
            assert_int_equal(st.non_finite, 0);
        }
        for (i = 0; i < 48 * 48; i++) {
            int c = t[0].depth[i] < 1.0f;
            lit += c;
            assert_int_equal(t[1].depth[i] < 1.0f, c);
            assert_int_equal(t[2].depth[i] < 1.0f, c);
        }
        assert_true(lit > 300); /* the disc is drawn */
        tgt_make(&jt, 48, 48, ALL_BUFS);
        assert_int_equal(phong_job_begin(&job, &jt, &sphere, &sc.mat, &sc.env, &r, NULL), PHONG_OK);
        assert_int_equal(phong_job_vertices(job, 0), PHONG_OK);
        assert_int_equal(phong_job_triangles(job, 0), PHONG_OK);
        assert_int_equal(phong_job_tile(job, 0), PHONG_OK);
        phong_job_end(job, NULL);
        assert_memory_equal(jt.rgba8, t[2].rgba8, (size_t)4 * 48 * 48);
        phong_target_destroy(&jt);
        for (s = 0; s < 3; s++)
            phong_target_destroy(&t[s]);
    }
    phong_mesh_free(&sphere);
}

/* NaN or Inf in a matrix, a light, the material or the environment: the
 * draw returns PHONG_ERROR_NON_FINITE and touches no pixel. */
static void test_non_finite_state_rejected(void **state) {
    float bads[3];
    phong_vec3 pos[12], nrm[12], col[12];
    unsigned idx[12];
    scene sc;
    int b, k;
    (void)state;
    bads[0] = NAN;
    bads[1] = INFINITY;
    bads[2] = -INFINITY;
    quadrant_mesh(pos, nrm, col, idx);
    for (b = 0; b < 3; b++)
        for (k = 0; k < 3 * 16 + 11 + 6 + 4; k++) {
            phong_target t;
            phong_mesh mesh;
            phong_render r = render_default();
            phong_light lights[2];
            phong_lighting env;
            phong_material mat;
            float x = bads[b];
            scene_init(&sc);
            lights[0] = sc.light;
            lights[1] = phong_light_spot(phong_v3(0, 0, 3), phong_v3(0, 0, -1), 4, v3s(1), 1);
            lights[1].beam |= PHONG_BEAM_CONE;
            lights[1].cone_angle = 0.5f;
            lights[1].attenuation = PHONG_ATTEN_QUADRATIC;
            lights[1].c1 = 1.0f;
            env = sc.env;
            env.lights = lights;
            env.light_count = 2;
            mat = sc.mat;
            r.model = phong_mat4_identity();
            r.view = phong_mat4_identity();
            r.projection = phong_mat4_identity();
            if (k < 16)
                r.model.m[k] = x;
            else if (k < 32)
                r.view.m[k - 16] = x;
            else if (k < 48)
                r.projection.m[k - 32] = x;
            else if (k < 59) {
                phong_light *L = &lights[1];
                float *fs[11];
                fs[0] = &L->color.y;
                fs[1] = &L->intensity;
                fs[2] = &L->direction.x;
                fs[3] = &L->position.z;
                fs[4] = &L->axis.y;
                fs[5] = &L->spot_exponent;
                fs[6] = &L->cone_angle;
                fs[7] = &L->atten;
                fs[8] = &L->c1;
                fs[9] = &L->c2;
                fs[10] = &L->c3;
                *fs[k - 48] = x;
            } else if (k < 65) {
                float *fs[6];
                fs[0] = &mat.cd.x;
                fs[1] = &mat.cs.z;
                fs[2] = &mat.m;
                fs[3] = &mat.ka;
                fs[4] = &mat.kd;
                fs[5] = &mat.ks;
                *fs[k - 59] = x;
            } else if (k == 65) {
                env.ambient.y = x;
            } else if (k == 66) {
                lights[0].direction.z = x; /* the directional light */
            } else if (k == 67) {
                lights[0].color.x = x;
            } else {
                lights[0].intensity = x;
            }
            tgt_make(&t, 32, 32, ALL_BUFS);
            mesh_set(&mesh, pos, nrm, 12, idx, 4);
            assert_int_equal(phong_lighting_validate(&env, &mat),
                             k < 48 ? PHONG_OK : PHONG_ERROR_NON_FINITE);
            if (phong_draw(&t, &mesh, &mat, &env, &r, NULL) != PHONG_ERROR_NON_FINITE ||
                count_written(&t) != 0) {
                print_error("case %d value %g: not rejected, %ld pixels written\n", k, (double)x,
                            count_written(&t));
                fail();
            }
            phong_target_destroy(&t);
        }
}

/* ======================================================================================
 * Guarantees
 * ====================================================================================== */

static uint32_t rng_next(uint32_t *s) {
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

/* A finite float from a table of extreme and ordinary values. */
static float rng_float(uint32_t *s) {
    static const float table[] = {0.0f,    -0.0f,           1.0f,  -1.0f,  0.5f,   -0.5f,   2.0f,
                                  1e-30f,  -1e-30f,         1e30f, -1e30f, 1e9f,   -1e9f,   1e-45f,
                                  -1e-45f, 1.17549435e-38f, 1e6f,  -1e6f,  1e-6f,  3.0f,    -3.0f,
                                  0.1f,    -0.1f,           1e15f, -1e15f, 1e-15f, 16384.0f};
    uint32_t r = rng_next(s);
    if (r % 3 == 0)
        return table[(r / 3) % (sizeof table / sizeof table[0])];
    return (float)((double)(rng_next(s) % 20001u) / 1000.0 - 10.0);
}

static float rng_coef(uint32_t *s) {
    float f = fabsf(rng_float(s));
    return f > 1e6f ? 1e6f : f;
}

static phong_vec3 rng_vec3(uint32_t *s) {
    float x = rng_float(s), y = rng_float(s);
    return phong_v3(x, y, rng_float(s));
}

static phong_mat4 rng_matrix(uint32_t *s) {
    phong_mat4 m;
    uint32_t kind = rng_next(s) % 6u;
    int i;
    if (kind == 0)
        return phong_mat4_identity();
    if (kind == 1) {
        float zn = rng_coef(s) + 1e-30f;
        return phong_mat4_perspective(0.3f + (float)(rng_next(s) % 250u) / 100.0f, 1.3f, zn,
                                      zn * (1.0f + rng_coef(s)) + 1.0f);
    }
    if (kind == 2) {
        float sx = rng_float(s), sy = rng_float(s), sz = rng_float(s);
        if (sx == 0.0f || sy == 0.0f || sz == 0.0f)
            return phong_mat4_identity();
        return phong_mat4_scale(phong_v3(sx, sy, sz));
    }
    if (kind == 3) {
        phong_vec3 eye = rng_vec3(s), ctr = rng_vec3(s);
        return phong_mat4_look_at(eye, ctr, phong_v3(0, 1, 0));
    }
    if (kind == 4)
        return phong_mat4_translate(rng_vec3(s));
    for (i = 0; i < 16; i++)
        m.m[i] = rng_float(s);
    return m;
}

/* Random finite scenes of extreme values (denormals, 1e-30, 1e30, 1e9,
 * 1e15, exponents 0 to 1e6, all light kinds, all modes and flags): a draw
 * that succeeds writes no NaN or Inf and only depths in [0, 1]; a valid
 * environment shades finite, non-negative colours. */
static void test_no_nan_from_finite_input(void **state) {
    enum { W = 24, H = 20, NV = 9, NT = 6 };
    uint32_t seed = 2024u;
    phong_target t;
    int it, drawn = 0, with_pixels = 0;
    (void)state;
    assert_int_equal(phong_target_create(&t, W, H, ALL_BUFS), PHONG_OK);
    for (it = 0; it < 1500; it++) {
        phong_vec3 pos[NV], nrm[NV], col[NV];
        unsigned idx[3 * NT];
        phong_light lights[3];
        phong_lighting env;
        phong_material mat;
        phong_mesh mesh;
        phong_render r = render_default();
        phong_stats st;
        phong_error e;
        int k;
        for (k = 0; k < NV; k++) {
            pos[k] = rng_vec3(&seed);
            if (rng_next(&seed) % 2u) /* keep some on screen */
                pos[k] = phong_v3((float)(rng_next(&seed) % 200u) / 100.0f - 1.0f,
                                  (float)(rng_next(&seed) % 200u) / 100.0f - 1.0f,
                                  (float)(rng_next(&seed) % 200u) / 100.0f - 1.5f);
            nrm[k] = rng_vec3(&seed);
            col[k] = phong_v3(rng_coef(&seed), rng_coef(&seed), rng_coef(&seed));
        }
        for (k = 0; k < 3 * NT; k++)
            idx[k] = rng_next(&seed) % NV;
        memset(&env, 0, sizeof env);
        env.light_count = (int)(rng_next(&seed) % 4u);
        for (k = 0; k < env.light_count; k++) {
            phong_light *L = &lights[k];
            memset(L, 0, sizeof *L);
            L->type = (phong_light_type)(rng_next(&seed) % 2u);
            L->color = phong_v3(rng_coef(&seed), rng_coef(&seed), rng_coef(&seed));
            L->intensity = rng_coef(&seed);
            L->direction = rng_vec3(&seed);
            L->position = rng_vec3(&seed);
            L->beam = rng_next(&seed) % 4u;
            L->axis = rng_vec3(&seed);
            L->spot_exponent = rng_coef(&seed);
            L->cone_angle = (float)(rng_next(&seed) % 315u) / 100.0f;
            L->attenuation = (phong_attenuation)(rng_next(&seed) % 3u);
            L->atten = rng_coef(&seed);
            L->c1 = rng_coef(&seed);
            L->c2 = rng_coef(&seed);
            L->c3 = rng_coef(&seed);
        }
        env.lights = lights;
        env.ambient = phong_v3(rng_coef(&seed), rng_coef(&seed), rng_coef(&seed));
        env.viewer = (phong_viewer)(rng_next(&seed) % 2u);
        env.specular = (phong_specular)(rng_next(&seed) % 2u);
        env.two_sided = (int)(rng_next(&seed) % 2u);
        env.eye = rng_vec3(&seed);
        env.view_direction = rng_vec3(&seed);
        mat.cd = phong_v3(rng_coef(&seed), rng_coef(&seed), rng_coef(&seed));
        mat.cs = phong_v3(rng_coef(&seed), rng_coef(&seed), rng_coef(&seed));
        mat.m = rng_coef(&seed);
        mat.ka = rng_coef(&seed);
        mat.kd = rng_coef(&seed);
        mat.ks = rng_coef(&seed);
        assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_OK);
        for (k = 0; k < 4; k++)
            assert_true(
                vec3_nonneg_finite(phong_shade(&env, &mat, rng_vec3(&seed), rng_vec3(&seed))));
        if (it % 3 != 0) { /* mostly the camera setups people use */
            r.view = phong_mat4_look_at(phong_v3(0.3f, 0.2f, 3.0f), phong_v3(0, 0, 0),
                                        phong_v3(0, 1, 0));
            r.projection = phong_mat4_perspective(0.9f, 1.2f, 0.1f, 100.0f);
            if (it % 3 == 2)
                r.model = rng_matrix(&seed);
        } else {
            r.model = rng_matrix(&seed);
            r.view = rng_matrix(&seed);
            r.projection = rng_matrix(&seed);
        }
        r.shading = (phong_shading)(rng_next(&seed) % 4u);
        r.cull = (phong_cull)(rng_next(&seed) % 3u);
        r.flags = rng_next(&seed) % 16u;
        mesh_set(&mesh, pos, rng_next(&seed) % 4u ? nrm : NULL, NV, idx, NT);
        mesh.colors = rng_next(&seed) % 3u ? NULL : col;
        tgt_sentinel(&t);
        memset(&st, 0, sizeof st);
        e = phong_draw(&t, &mesh, &mat, &env, &r, &st);
        if (e != PHONG_OK) {
            /* only a singular model-view with interpolated normals may refuse */
            assert_int_equal(e, PHONG_ERROR_INVALID_ARGUMENT);
            assert_int_equal(count_written(&t), 0);
            continue;
        }
        drawn++;
        with_pixels += st.pixels > 0;
        if (!rgb_all_finite(&t) || !depth_all_valid(&t)) {
            print_error("iteration %d: NaN/Inf or bad depth in the target\n", it);
            fail();
        }
    }
    assert_true(drawn > 1000);
    assert_true(with_pixels > 200);
    phong_target_destroy(&t);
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

/* Same input, same bits: the frame drawn twice, drawn as irregular tiles
 * (scissor rectangles of 1 pixel and up, in any order), and drawn with the
 * general kernel are identical in RGB, RGBA8 and depth, for every shading
 * mode, perspective-correct and affine, local and infinite viewer. */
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
            /* the general kernel */
            if (s == PHONG_SHADING_PHONG) {
                phong_render rg = r;
                rg.flags |= PHONG_GENERIC;
                phong_target_clear(&t, phong_v3(0.1f, 0.2f, 0.3f), 1.0f);
                big_scene_draw(&b, &t, &rg);
                assert_true(tgt_equal(&a, &t));
            }
        }
    phong_target_destroy(&a);
    phong_target_destroy(&t);
    big_scene_free(&b);
}

/* A highlight narrower than a pixel (m = 1e6 and larger on a plane seen
 * close up, Phong shading): every pixel finite and within the largest
 * value the equation can give, ka Cd Ia + Ij (kd Cd + ks Cs). */
static void test_highlight_narrower_than_pixel(void **state) {
    static const float ms[] = {1e6f, 1e30f, FLT_MAX};
    phong_target t;
    phong_mesh plane;
    phong_light L = phong_light_positional(phong_v3(0.013f, -0.021f, 1.0f), v3s(1.0f), 1.0f);
    phong_lighting env = env1(&L, v3s(0.2f));
    phong_render r = render_default();
    size_t i;
    (void)state;
    env.viewer = PHONG_VIEWER_LOCAL;
    assert_int_equal(phong_mesh_plane(&plane, 3, 3), PHONG_OK);
    r.view = phong_mat4_look_at(phong_v3(0, 0, 2), phong_v3(0, 0, 0), phong_v3(0, 1, 0));
    r.projection = phong_mat4_perspective(1.0f, 1.0f, 0.1f, 10.0f);
    r.shading = PHONG_SHADING_PHONG;
    assert_int_equal(phong_target_create(&t, 64, 64, PHONG_BUFFER_RGB | PHONG_BUFFER_DEPTH),
                     PHONG_OK);
    for (i = 0; i < sizeof ms / sizeof ms[0]; i++) {
        phong_material mat = mat_make(v3s(0.5f), v3s(1.0f), ms[i], 0.4f, 0.6f, 0.4f);
        size_t k, n = npix(&t);
        tgt_sentinel(&t);
        assert_int_equal(phong_draw(&t, &plane, &mat, &env, &r, NULL), PHONG_OK);
        assert_true(rgb_all_finite(&t));
        for (k = 0; k < 3 * n; k++)
            assert_true(t.rgb[k] == SENT_RGB ||
                        (t.rgb[k] >= 0.0f && t.rgb[k] <= 0.2f * 0.4f * 0.5f + 0.3f + 0.4f + 1e-6f));
    }
    phong_target_destroy(&t);
    phong_mesh_free(&plane);
}

/* ======================================================================================
 * Vertex normals: the crease rule at large welded vertices
 * ====================================================================================== */

/* The rule as first written, quadratic in the corners of a welded vertex, kept
 * here as the reference: weld equal positions, facet normal fn = normalize(
 * (b - a) x (c - a)), corner weight 1, the facet's area 0.5 |(b - a) x (c - a)|
 * or the corner angle acos(u.w); corner i gets normalize(sum, in corner order,
 * of w_c fn_c over the corners c at its welded position with fn_c . fn_i >=
 * cos(crease), crease 0 taking every facet). Writes 3 nt corner normals. */
static void ref_corner_normals(const phong_mesh *m, phong_normal_weight weight, float crease,
                               phong_vec3 *cn) {
    int nc = 3 * m->triangle_count, i, c;
    float cosc = crease > 0.0f ? cosf(crease) : -2.0f;
    phong_vec3 *fn = (phong_vec3 *)malloc((size_t)m->triangle_count * sizeof *fn);
    float *fw = (float *)malloc((size_t)nc * sizeof *fw);
    assert_non_null(fn);
    assert_non_null(fw);
    for (i = 0; i < m->triangle_count; i++) {
        const unsigned *q = m->indices + 3 * i;
        phong_vec3 a = m->positions[q[0]], b = m->positions[q[1]], d = m->positions[q[2]];
        phong_vec3 cr = phong_cross(phong_sub(b, a), phong_sub(d, a));
        int k;
        fn[i] = phong_normalize(cr);
        for (k = 0; k < 3; k++) {
            phong_vec3 p = m->positions[q[k]];
            phong_vec3 u = phong_normalize(phong_sub(m->positions[q[(k + 1) % 3]], p));
            phong_vec3 w = phong_normalize(phong_sub(m->positions[q[(k + 2) % 3]], p));
            float cw = phong_dot(u, w);
            fw[3 * i + k] = weight == PHONG_NORMALS_AREA    ? 0.5f * phong_length(cr)
                            : weight == PHONG_NORMALS_ANGLE ? acosf(cw > 1.0f    ? 1.0f
                                                                    : cw < -1.0f ? -1.0f
                                                                                 : cw)
                                                            : 1.0f;
        }
    }
    for (i = 0; i < nc; i++) {
        phong_vec3 sum = phong_v3(0.0f, 0.0f, 0.0f), pi = m->positions[m->indices[i]];
        for (c = 0; c < nc; c++) {
            phong_vec3 pc = m->positions[m->indices[c]];
            if (pc.x == pi.x && pc.y == pi.y && pc.z == pi.z &&
                phong_dot(fn[c / 3], fn[i / 3]) >= cosc)
                sum = phong_add(sum, phong_scale(fn[c / 3], fw[c]));
        }
        cn[i] = phong_normalize(sum);
    }
    free(fn);
    free(fw);
}

static int same_bits3(phong_vec3 a, phong_vec3 b) {
    return memcmp(&a, &b, sizeof a) == 0;
}

/* phong_mesh_normals(m) against the reference, every corner bit for bit. */
static void check_normals_exact(const phong_mesh *m, phong_normal_weight weight, float crease) {
    int nc = 3 * m->triangle_count, i, bad = 0;
    phong_vec3 *cn = (phong_vec3 *)malloc((size_t)nc * sizeof *cn);
    phong_mesh out;
    assert_non_null(cn);
    ref_corner_normals(m, weight, crease, cn);
    assert_int_equal(phong_mesh_normals(m, &out, weight, crease), PHONG_OK);
    assert_int_equal(out.triangle_count, m->triangle_count);
    for (i = 0; i < nc; i++) {
        phong_vec3 got = out.normals[out.indices[i]];
        if (!same_bits3(got, cn[i]) && bad++ < 3)
            print_error("corner %d (weight %d, crease %g): (%.9g %.9g %.9g), expected (%.9g %.9g "
                        "%.9g)\n",
                        i, (int)weight, (double)crease, (double)got.x, (double)got.y, (double)got.z,
                        (double)cn[i].x, (double)cn[i].y, (double)cn[i].z);
        assert_true(same_bits3(out.positions[out.indices[i]], m->positions[m->indices[i]]));
    }
    assert_int_equal(bad, 0);
    phong_mesh_free(&out);
    free(cn);
}

static void check_normals_all_rules(const phong_mesh *m) {
    static const float creases[] = {0.0f, 0.3f, 0.9f, 1.6f, 3.14159274f};
    int w;
    size_t c;
    for (w = PHONG_NORMALS_MEAN; w <= PHONG_NORMALS_ANGLE; w++)
        for (c = 0; c < sizeof creases / sizeof creases[0]; c++)
            check_normals_exact(m, (phong_normal_weight)w, creases[c]);
}

/* Sphere (seam and poles welded), cube (three faces at 90 degrees at each
 * corner: a crease below 90 keeps them apart), and a random welded mesh of
 * positions on a 3x3x3 grid (many facets per point, some degenerate). */
static void test_mesh_normals_match_reference(void **state) {
    phong_mesh m;
    phong_vec3 pos[64];
    unsigned idx[3 * 120];
    uint32_t seed = 7u;
    int i;
    (void)state;
    assert_int_equal(phong_mesh_sphere(&m, 12, 7), PHONG_OK);
    check_normals_all_rules(&m);
    phong_mesh_free(&m);
    assert_int_equal(phong_mesh_cube(&m), PHONG_OK);
    check_normals_all_rules(&m);
    phong_mesh_free(&m);
    assert_int_equal(phong_mesh_torus(&m, 1.0f, 0.3f, 9, 5), PHONG_OK);
    check_normals_all_rules(&m);
    phong_mesh_free(&m);
    for (i = 0; i < 64; i++)
        pos[i] = phong_v3((float)(rng_next(&seed) % 3u), (float)(rng_next(&seed) % 3u) * 0.5f,
                          (float)(rng_next(&seed) % 3u) - 1.0f);
    for (i = 0; i < 3 * 120; i++)
        idx[i] = rng_next(&seed) % 64u;
    mesh_set(&m, pos, NULL, 64, idx, 120);
    check_normals_all_rules(&m);
}

/* A cone fan: n triangles around an apex at height h over the unit circle. */
static void make_fan(phong_mesh *m, int n, float h) {
    int i;
    memset(m, 0, sizeof *m);
    m->positions = (phong_vec3 *)malloc((size_t)(n + 1) * sizeof(phong_vec3));
    m->indices = (unsigned *)malloc((size_t)n * 3 * sizeof(unsigned));
    assert_non_null(m->positions);
    assert_non_null(m->indices);
    m->vertex_count = n + 1;
    m->triangle_count = n;
    m->positions[0] = phong_v3(0.0f, 0.0f, h);
    for (i = 0; i < n; i++) {
        double a = 6.283185307179586 * i / n;
        m->positions[i + 1] = phong_v3((float)cos(a), (float)sin(a), 0.0f);
        m->indices[3 * i] = 0;
        m->indices[3 * i + 1] = (unsigned)(i + 1);
        m->indices[3 * i + 2] = (unsigned)((i + 1) % n + 1);
    }
}

static void free_fan(phong_mesh *m) {
    free(m->positions);
    free(m->indices);
}

/* Fans of 400 triangles: exact for every rule where the apex's facets all
 * lie within the crease of each other (h = 0.1: normals 5.7 degrees off z)
 * or there is no crease, and on a steep cone (h = 3, the normals go round a
 * circle 18.4 degrees above the horizon, 400 distinct ones, more than a
 * vertex resolves one by one) each apex corner gets the reference normal of
 * a facet normal at the apex at most 2.8e-3 * 2^5 = 0.09 rad from its own
 * (the coarsest cube-map level that can hold 400 normals on a circle in at
 * most 256 cells is far finer; the bound is the manual's). */
static void test_mesh_normals_fan_reference(void **state) {
    phong_mesh m, out;
    phong_vec3 *cn;
    int i, j, n = 400;
    (void)state;
    make_fan(&m, n, 0.1f);
    check_normals_all_rules(&m);
    free_fan(&m);
    make_fan(&m, n, 3.0f);
    check_normals_exact(&m, PHONG_NORMALS_MEAN, 0.0f);
    check_normals_exact(&m, PHONG_NORMALS_ANGLE, 0.0f);
    cn = (phong_vec3 *)malloc((size_t)n * 3 * sizeof *cn);
    assert_non_null(cn);
    ref_corner_normals(&m, PHONG_NORMALS_MEAN, 0.5f, cn);
    assert_int_equal(phong_mesh_normals(&m, &out, PHONG_NORMALS_MEAN, 0.5f), PHONG_OK);
    for (i = 0; i < 3 * n; i++) {
        phong_vec3 got = out.normals[out.indices[i]];
        int found = same_bits3(got, cn[i]);
        for (j = 0; j < n && !found && m.indices[i] == 0; j++) {
            phong_vec3 fi = phong_mesh_face_normal(&m, i / 3), fj = phong_mesh_face_normal(&m, j);
            found = phong_dot(fi, fj) >= cosf(0.09f) && same_bits3(got, cn[3 * j]);
        }
        assert_true(found);
    }
    phong_mesh_free(&out);
    free(cn);
    free_fan(&m);
}

/* 100,000 corners at one apex (a flat fan and a steep cone with a crease) and
 * 300,000 coincident vertices (an OBJ of one repeated `v` line): the corners
 * of a welded vertex are grouped by facet normal, so these finish in a
 * fraction of a second instead of many seconds. Flat fan: every facet normal
 * is (0, 0, z) / |z| = (0, 0, 1) up to the rounding of 1 / sqrtf(z^2), so
 * the apex normal is (0, 0, 1) within 1e-6. Coincident vertices: every
 * facet is degenerate (normal 0), so every corner normal is 0. */
static void test_mesh_normals_large_vertex(void **state) {
    phong_mesh m, out;
    phong_target t;
    phong_stats st;
    phong_render r;
    phong_material mat = mat_diffuse();
    phong_lighting env = env1(NULL, v3s(1.0f));
    int i, n = 100000;
    (void)state;
    make_fan(&m, n, 0.0f);
    assert_int_equal(phong_mesh_normals(&m, &out, PHONG_NORMALS_MEAN, 0.0f), PHONG_OK);
    assert_vec3_close(out.normals[out.indices[0]], 0.0, 0.0, 1.0, 1e-6);
    phong_mesh_free(&out);
    free_fan(&m);
    make_fan(&m, n, 3.0f);
    assert_int_equal(phong_mesh_normals(&m, &out, PHONG_NORMALS_ANGLE, 0.5f), PHONG_OK);
    for (i = 0; i < 3 * n; i++)
        assert_close(phong_length(out.normals[out.indices[i]]), 1.0, 1e-6);
    phong_mesh_free(&out);
    free_fan(&m);
    m.vertex_count = 3 * n;
    m.triangle_count = n;
    m.positions = (phong_vec3 *)malloc((size_t)(3 * n) * sizeof(phong_vec3));
    m.indices = (unsigned *)malloc((size_t)(3 * n) * sizeof(unsigned));
    m.normals = m.colors = NULL;
    assert_non_null(m.positions);
    assert_non_null(m.indices);
    for (i = 0; i < 3 * n; i++) {
        m.positions[i] = phong_v3(0.25f, 0.5f, 0.0f);
        m.indices[i] = (unsigned)i;
    }
    assert_int_equal(phong_mesh_normals(&m, &out, PHONG_NORMALS_AREA, 0.7f), PHONG_OK);
    for (i = 0; i < 3 * n; i++)
        assert_vec3_exact(out.normals[out.indices[i]], 0.0f, 0.0f, 0.0f);
    phong_mesh_free(&out);
    /* the draw's own mean-rule normals for a mesh without them: all degenerate */
    assert_int_equal(phong_target_create(&t, 16, 16, ALL_BUFS), PHONG_OK);
    memset(&r, 0, sizeof r);
    memset(&st, 0, sizeof st);
    r.shading = PHONG_SHADING_GOURAUD;
    assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, &st), PHONG_OK);
    assert_int_equal(st.triangles, n);
    assert_int_equal(st.degenerate, n);
    phong_target_destroy(&t);
    free(m.positions);
    free(m.indices);
}

/* phong_mesh_normals takes meshes of up to 2^26 triangles, as phong_draw and
 * the generators do. A real mesh of 2^24 + 1 triangles needs about 2 GiB in
 * phong_mesh_normals (indices 12 bytes, working arrays ~130 bytes a
 * triangle), too much for CI under sanitizers, so the limit is checked where
 * it is decided, before anything is read past the first bad index: with
 * triangle_count 2^24 + 1 and a first index out of range the answer is
 * BAD_INDEX (the size passed; only indices[0] is read), with 2^26 + 1 it is
 * BAD_SIZE (nothing is read). */
static void test_mesh_normals_size_limit(void **state) {
    phong_vec3 pos[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    unsigned idx[3] = {3, 1, 2};
    phong_mesh m, out;
    (void)state;
    mesh_set(&m, pos, NULL, 3, idx, (1 << 24) + 1);
    assert_int_equal(phong_mesh_normals(&m, &out, PHONG_NORMALS_MEAN, 0.0f), PHONG_ERROR_BAD_INDEX);
    m.triangle_count = 1 << 26;
    assert_int_equal(phong_mesh_normals(&m, &out, PHONG_NORMALS_MEAN, 0.0f), PHONG_ERROR_BAD_INDEX);
    m.triangle_count = (1 << 26) + 1;
    assert_int_equal(phong_mesh_normals(&m, &out, PHONG_NORMALS_MEAN, 0.0f), PHONG_ERROR_BAD_SIZE);
    idx[0] = 0;
    m.triangle_count = 1;
    assert_int_equal(phong_mesh_normals(&m, &out, PHONG_NORMALS_MEAN, 0.0f), PHONG_OK);
    assert_vec3_close(out.normals[out.indices[0]], 0.0, 0.0, 1.0, 0.0);
    phong_mesh_free(&out);
}

/* ---- clip coordinates of any finite magnitude (issue 11, item 4) ---------------- */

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
 * |clip| 2^-52 in eye depth, 1e-4 here). */
static void test_huge_ground_plane(void **state) {
    static const float mags[] = {1e3f, 1e7f, 1e8f, 1e10f, 1e12f};
    enum { W = 64 };
    const float fovy = 1.0f, zn = 1.5f, zf = 20.0f;
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[4], nrm[4];
    unsigned idx[6] = {0, 1, 2, 0, 2, 3};
    scene sc;
    phong_render r = render_default();
    double T = tan(0.5 * (double)fovy);
    size_t i;
    int k, x, y, failures = 0;
    long cut_near = 0, cut_far = 0;
    (void)state;
    scene_init(&sc);
    r.view =
        phong_mat4_look_at(phong_v3(0, 0, 0), phong_v3(0, -0.57735027f, -1.0f), phong_v3(0, 1, 0));
    r.projection = phong_mat4_perspective(fovy, 1.0f, zn, zf);
    r.shading = PHONG_SHADING_PHONG;
    for (k = 0; k < 4; k++)
        nrm[k] = phong_v3(0, 1, 0);
    assert_int_equal(phong_target_create(&t, W, W, ALL_BUFS), PHONG_OK);
    for (i = 0; i < sizeof mags / sizeof mags[0]; i++) {
        phong_stats st;
        float g = mags[i];
        long expect = 0;
        pos[0] = phong_v3(-g, -1, g);
        pos[1] = phong_v3(g, -1, g);
        pos[2] = phong_v3(g, -1, -g);
        pos[3] = phong_v3(-g, -1, -g);
        mesh_set(&mesh, pos, nrm, 4, idx, 2);
        draw_r(&t, &mesh, &sc, r, &st);
        for (y = 0; y < W; y++)
            for (x = 0; x < W; x++) {
                double X = (x + 0.5) * 2.0 / W - 1.0, Y = 1.0 - (y + 0.5) * 2.0 / W;
                double re[3] = {X * T, Y * T, -1.0}, ry = 0.0, d;
                int in, wr = px_written(&t, (size_t)y * W + (size_t)x);
                for (k = 0; k < 3; k++) /* y of V^T r: row 1 of V^T is column 1 of V */
                    ry += (double)r.view.m[1 * 4 + k] * re[k];
                d = ry < 0.0 ? -1.0 / ry : INFINITY;
                if (fabs(d - zn) < 1e-4 * zn || fabs(d - zf) < 1e-4 * zf)
                    continue;
                in = d >= zn && d <= zf;
                cut_near += i == 0 && d < zn;
                cut_far += i == 0 && d > zf && d < INFINITY;
                expect += in;
                if (wr != in) {
                    if (failures < 10)
                        print_error("S = %g: pixel (%d, %d) written %d, expected %d (d = %g)\n",
                                    (double)g, x, y, wr, in, d);
                    failures++;
                }
            }
        if (st.pixels < expect || st.imprecise) {
            print_error("S = %g: %ld fragments, %ld expected, %ld imprecise\n", (double)g,
                        st.pixels, expect, st.imprecise);
            failures++;
        }
        assert_true(rgb_all_finite(&t));
        assert_true(depth_all_valid(&t));
    }
    assert_true(cut_near > 64 && cut_far > 64); /* both planes cut the view */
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

/* ---- narrow cones and large exponents (issue: stiff cases, round two) ---------------------- */

/* Angle in double between the ray light -> pt and the axis (both as given, in float). */
static double ray_axis_angle(phong_vec3 light, phong_vec3 axis, phong_vec3 pt) {
    double d[3] = {(double)pt.x - light.x, (double)pt.y - light.y, (double)pt.z - light.z};
    double a[3] = {axis.x, axis.y, axis.z};
    double c[3] = {d[1] * a[2] - d[2] * a[1], d[2] * a[0] - d[0] * a[2], d[0] * a[1] - d[1] * a[0]};
    return atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]),
                 d[0] * a[0] + d[1] * a[1] + d[2] * a[2]);
}

/* Is pt lit by a cone of half-angle `half` at `light` along `axis`? Through phong_shade
 * (mat_diffuse, normal facing the light: Ij n.l > 0 inside) and phong_light_incident, which must
 * agree. */
static int cone_lit(phong_vec3 light, phong_vec3 axis, float half, phong_vec3 pt) {
    phong_light L = phong_light_cone(light, axis, half, v3s(1.0f), 2.0f);
    phong_lighting env = env1(&L, v3s(0.0f));
    phong_material mat = mat_diffuse();
    phong_vec3 dir, c = phong_shade(&env, &mat, pt, phong_sub(light, pt));
    phong_vec3 ij = phong_light_incident(&L, pt, &dir);
    int lit = c.x > 0.0f;
    assert_int_equal(lit, ij.x > 0.0f);
    if (lit)
        assert_true(ij.x == 2.0f && c.x > 1.99f); /* a cone is all or nothing */
    return lit;
}

/* Cones down to 1e-6 rad and 0 (EQ 8-9, the header: "0 (only the axis itself)"). cos(half)
 * rounds to 1.0f below 2.4e-4 rad, so a cosine test lit a disc of that radius whatever the
 * half-angle. Points at distance 5 off the axis by an angle t (worked out in double from the
 * float point): with the axis (0, 0, -1) and along an oblique axis (0.6, 0, -0.8), offset
 * along (0.8, 0, 0.6). Lit when t <= half / 2, dark when t >= 2 half: a factor 2 either way,
 * and the header's resolution of 1.5e-7 rad (the rounding of the float directions; the
 * oblique axis as floats is itself 1.2e-8 rad off the point 5 axis): lit for t <= 2e-8,
 * dark only from 3e-7 on. */
static void test_cone_narrow(void **state) {
    const double deg = 3.14159265358979323846 / 180.0;
    const float halves[] = {0.0f, (float)(0.001 * deg), 1e-6f, (float)(0.01 * deg)};
    const double offs[] = {0.0, 0.25e-6, 0.5e-6, 2e-6, 4e-6, 0.002 * deg, 0.01 * deg, 0.03 * deg};
    const phong_vec3 light = phong_v3(0.0f, 0.0f, 0.0f);
    size_t i, j;
    int ax, checked = 0;
    (void)state;
    for (ax = 0; ax < 2; ax++) {
        phong_vec3 axis = ax ? phong_v3(0.6f, 0.0f, -0.8f) : phong_v3(0.0f, 0.0f, -1.0f);
        phong_vec3 perp = ax ? phong_v3(0.8f, 0.0f, 0.6f) : phong_v3(1.0f, 0.0f, 0.0f);
        for (i = 0; i < sizeof halves / sizeof halves[0]; i++)
            for (j = 0; j < sizeof offs / sizeof offs[0]; j++) {
                double h = halves[i], s = 5.0 * tan(offs[j]);
                phong_vec3 pt = phong_add(phong_scale(axis, 5.0f), phong_scale(perp, (float)s));
                double t = ray_axis_angle(light, axis, pt);
                int lit = cone_lit(light, axis, halves[i], pt);
                if (t <= 0.5 * h || t <= 2e-8) {
                    assert_true(lit);
                    checked++;
                } else if (t >= 2.0 * h && t >= 3e-7) {
                    if (lit)
                        print_error("half %.3g rad: lit at %.3g rad off the axis\n", h, t);
                    assert_false(lit);
                    checked++;
                }
            }
    }
    assert_true(checked >= 50);
    /* the named cases: 0.001 degrees and 0 dark at 0.002 and 0.01 degrees, on the axis lit */
    for (i = 0; i < 2; i++) {
        float h = i ? (float)(0.001 * deg) : 0.0f;
        assert_true(cone_lit(light, phong_v3(0, 0, -1), h, phong_v3(0, 0, -5)));
        assert_false(
            cone_lit(light, phong_v3(0, 0, -1), h, phong_v3((float)(5 * tan(0.002 * deg)), 0, -5)));
        assert_false(
            cone_lit(light, phong_v3(0, 0, -1), h, phong_v3((float)(5 * tan(0.01 * deg)), 0, -5)));
    }
    {
        /* phong_draw, flat: the facet colour is lit at its eye-space centroid. Identity view, the
         * exact projection; the centroid of (-0.5, -0.5, -2), (0.5, -0.5, -2), (0, 1, -2) is
         * (0, 0, -2) exactly: on the axis of a cone of 0 (lit), and 2e-6 rad off the axis
         * (4e-6, 0, -2) of a 1e-6 rad cone (dark). n = l = +z, so lit is Ij = 2; ka = 0. */
        phong_vec3 pos[3] = {{-0.5f, -0.5f, -2.0f}, {0.5f, -0.5f, -2.0f}, {0.0f, 1.0f, -2.0f}};
        unsigned idx[3] = {0, 1, 2};
        phong_mesh mesh;
        phong_target t;
        phong_render r = render_default();
        phong_light L = phong_light_cone(light, phong_v3(0, 0, -1), 0.0f, v3s(1.0f), 2.0f);
        phong_lighting env = env1(&L, v3s(0.0f));
        phong_material mat = mat_diffuse();
        mesh_set(&mesh, pos, NULL, 3, idx, 1);
        r.projection = proj_exact();
        r.shading = PHONG_SHADING_FLAT;
        tgt_make(&t, 16, 16, ALL_BUFS);
        assert_int_equal(phong_draw(&t, &mesh, &mat, &env, &r, NULL), PHONG_OK);
        assert_true(px_rgb(&t, 8, 8).x == 2.0f); /* n = +z, l = +z: n.l = 1 */
        L = phong_light_cone(light, phong_v3(4e-6f, 0, -2), 1e-6f, v3s(1.0f), 2.0f);
        assert_true(ray_axis_angle(light, L.axis, phong_v3(0, 0, -2)) > 1.9e-6);
        tgt_sentinel(&t);
        assert_int_equal(phong_draw(&t, &mesh, &mat, &env, &r, NULL), PHONG_OK);
        assert_true(px_rgb(&t, 8, 8).x == 0.0f);
        phong_target_destroy(&t);
    }
}

/* The exact (a.b)^m, in double, of the float vectors the library was given (normalised in
 * double). */
typedef struct dv3 {
    double x, y, z;
} dv3;
static dv3 dv3_of(phong_vec3 v) {
    double l = sqrt((double)v.x * v.x + (double)v.y * v.y + (double)v.z * v.z);
    dv3 r = {v.x / l, v.y / l, v.z / l};
    return r;
}
static double dv3_dot(dv3 a, dv3 b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
static double pow_exact(double c, double m) {
    return c > 0.0 ? pow(c, m) : 0.0;
}
/* r.v with r = 2 n (n.l) - l, or n.h with h = normalize(l + v) */
static double spec_cos_exact(phong_vec3 n, phong_vec3 l, phong_vec3 v, int blinn) {
    dv3 N = dv3_of(n), L = dv3_of(l), V = dv3_of(v), r;
    double nl = dv3_dot(N, L), hl;
    if (blinn) {
        r.x = L.x + V.x;
        r.y = L.y + V.y;
        r.z = L.z + V.z;
        hl = sqrt(dv3_dot(r, r));
        return dv3_dot(N, r) / hl;
    }
    r.x = 2.0 * N.x * nl - L.x;
    r.y = 2.0 * N.y * nl - L.y;
    r.z = 2.0 * N.z * nl - L.z;
    return dv3_dot(r, V);
}

/* A rotation of (x, y, z) by a rotation number k (0: none), as floats. */
static phong_vec3 turned(int k, double x, double y, double z) {
    double a = 0.7 * k, b = 1.3 * k, ca = cos(a), sa = sin(a), cb = cos(b), sb = sin(b);
    double x1 = ca * x - sa * y, y1 = sa * x + ca * y;   /* about z */
    double y2 = cb * y1 - sb * z, z2 = sb * y1 + cb * z; /* about x */
    return phong_v3((float)x1, (float)y2, (float)z2);
}

/* Large exponents: the relative error of (r.v)^m, (n.h)^m and (cos a)^spot is at most 1e-3
 * for m up to 1e6 wherever the term is above 1e-6 of its peak (the header's EXTREME INPUT),
 * against pow() in double of the exact cosine of the same float vectors. The angle off the
 * mirror direction (off h, off the axis) runs from 0 to where exp(-m t^2 / 2) = 1e-6,
 * t = sqrt(27.6 / m), in several orientations. With the base 1 - |r - v|^2 / 2 rounded to
 * float, the error was up to m 2^-25: 3e-2 at m = 1e6. */
static void test_large_exponent_accuracy(void **state) {
    static const double ms[] = {65, 100, 1000, 1e4, 1e5, 1e6, 12345.5};
    const phong_vec3 p0 = phong_v3(0, 0, 0);
    size_t i;
    double worst[3] = {0, 0, 0};
    (void)state;
    for (i = 0; i < sizeof ms / sizeof ms[0]; i++) {
        double m = ms[i], tmax = sqrt(27.7 / m);
        int k, it, mode;
        for (k = 0; k < 6; k++)
            for (it = 0; it <= 100; it++) {
                double t = tmax * it / 100.0, ph = 0.3 + 0.05 * it;
                for (mode = 0; mode < 3; mode++) {
                    phong_material mat;
                    phong_light L;
                    phong_lighting env;
                    double want, got, e;
                    if (mode < 2) {
                        /* n = z, l 0.6 rad off it; v: the mirror direction (reflect) or the
                         * direction that puts h at t off n (Blinn), turned by t about ph */
                        phong_vec3 n = turned(k, 0, 0, 1), l = turned(k, sin(0.6), 0, cos(0.6));
                        double a = mode == 0 ? -0.6 : -0.6 + 2.0 * t, tt = mode == 0 ? t : 0.0;
                        phong_vec3 v = turned(k, sin(a) * cos(tt) + cos(0.6) * sin(tt) * cos(ph),
                                              sin(tt) * sin(ph),
                                              cos(a) * cos(tt) + sin(0.6) * sin(tt) * cos(ph));
                        mat = mat_specular((float)m);
                        L = phong_light_directional(l, v3s(1.0f), 1.0f);
                        env = env1(&L, v3s(0.0f));
                        env.view_direction = v;
                        env.specular = mode ? PHONG_SPECULAR_BLINN : PHONG_SPECULAR_REFLECT;
                        got = phong_shade(&env, &mat, p0, n).x;
                        want = pow_exact(spec_cos_exact(n, l, v, mode), (double)(float)m);
                    } else {
                        /* spot at the origin, axis turned -z, the point 3 away at t off it, its
                         * normal toward the light: Ij (cos a)^spot n.l */
                        phong_vec3 ax = turned(k, 0, 0, -1);
                        phong_vec3 pt =
                            turned(k, 3 * sin(t) * cos(ph), 3 * sin(t) * sin(ph), -3 * cos(t));
                        phong_vec3 n = phong_scale(pt, -1.0f);
                        dv3 lw = dv3_of(n), A = dv3_of(ax);
                        mat = mat_diffuse();
                        L = phong_light_spot(p0, ax, (float)m, v3s(1.0f), 1.0f);
                        env = env1(&L, v3s(0.0f));
                        got = phong_shade(&env, &mat, pt, n).x;
                        want = pow_exact(-dv3_dot(lw, A), (double)(float)m); /* n.l = 1 */
                    }
                    if (want < 1e-6)
                        continue;
                    e = fabs(got - want) / want;
                    if (e > worst[mode])
                        worst[mode] = e;
                    if (e > 1e-3) {
                        print_error("m %g, %s, %g rad off: %.9g, exact %.9g (rel %.2g)\n", m,
                                    mode == 0   ? "reflect"
                                    : mode == 1 ? "blinn"
                                                : "spot",
                                    t, got, want, e);
                        fail();
                    }
                }
            }
    }
    print_message("large exponents: worst relative error reflect %.2g, blinn %.2g, spot %.2g\n",
                  worst[0], worst[1], worst[2]);
}

/* The same bound through phong_draw, Phong shading: identity matrices (w = 1, so the three
 * equal vertex normals interpolate to exactly that float normal), an infinite viewer
 * (v = +z) and a directional light: every pixel is the equation at that normal. The normal
 * is turned so that the mirror direction (h) is t off v, t up to where the term is 1e-6 of
 * its peak; the pixel must be within 1e-3 of the exact value. */
static void test_large_exponent_accuracy_draw(void **state) {
    static const double ms[] = {65, 1000, 1e5, 1e6, 12345.5};
    phong_vec3 pos[3] = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}}, nrm[3];
    unsigned idx[3] = {0, 1, 2};
    const double b = 0.5; /* l = (sin b, 0, cos b) */
    phong_vec3 l = phong_v3((float)sin(b), 0.0f, (float)cos(b)), v = phong_v3(0, 0, 1);
    phong_mesh mesh;
    phong_target t;
    phong_render r = render_default();
    size_t i;
    int blinn, it;
    (void)state;
    mesh_set(&mesh, pos, nrm, 3, idx, 1);
    r.shading = PHONG_SHADING_PHONG;
    tgt_make(&t, 8, 8, ALL_BUFS);
    for (i = 0; i < sizeof ms / sizeof ms[0]; i++)
        for (blinn = 0; blinn < 2; blinn++)
            for (it = 0; it <= 40; it++) {
                double m = ms[i], tt = sqrt(27.7 / m) * it / 40.0, a, want, got;
                phong_material mat = mat_specular((float)m);
                phong_light L = phong_light_directional(l, v3s(1.0f), 1.0f);
                phong_lighting env = env1(&L, v3s(0.0f));
                /* reflect: r = v turned by tt when n is at (b - tt) / 2 (r at 2 angle(n) - b);
                 * Blinn: h at b / 2, n at b / 2 + tt */
                a = blinn ? 0.5 * b + tt : 0.5 * (b - tt);
                nrm[0] = nrm[1] = nrm[2] = phong_v3((float)sin(a), 0.0f, (float)cos(a));
                env.specular = blinn ? PHONG_SPECULAR_BLINN : PHONG_SPECULAR_REFLECT;
                tgt_sentinel(&t);
                assert_int_equal(phong_draw(&t, &mesh, &mat, &env, &r, NULL), PHONG_OK);
                got = px_rgb(&t, 4, 4).x;
                want = pow_exact(spec_cos_exact(nrm[0], l, v, blinn), (double)(float)m);
                if (want < 1e-6)
                    continue;
                if (fabs(got - want) > 1e-3 * want) {
                    print_error("draw, m %g, %s, %g rad off: %.9g, exact %.9g\n", m,
                                blinn ? "blinn" : "reflect", tt, got, want);
                    fail();
                }
            }
    phong_target_destroy(&t);
}

/* ======================================================================================
 * Image files: what the writer touches
 * ====================================================================================== */

#ifdef HAVE_FORK
#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <errno.h>

/* The 2 x 2 image every writer test writes, and its exact PPM bytes. */
static const unsigned char wr_px[12] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
static const char wr_hdr[] = "P6\n2 2\n255\n";

/* A fresh directory in the working directory (the build directory). */
static void wr_mkdir(char *dir) {
    strcpy(dir, "phong_wr_XXXXXX");
    assert_non_null(mkdtemp(dir));
}

/* dir/name in buf. */
static const char *wr_path(char *buf, const char *dir, const char *name) {
    snprintf(buf, 512, "%s/%s", dir, name);
    return buf;
}

static size_t wr_read(const char *path, unsigned char *buf, size_t cap) {
    FILE *f = fopen(path, "rb");
    size_t n;
    if (!f)
        return (size_t)-1;
    n = fread(buf, 1, cap, f);
    fclose(f);
    return n;
}

/* 1 when the file at path holds exactly the PPM of px. */
static int wr_is_image(const char *path, const unsigned char *px) {
    unsigned char buf[64];
    size_t h = sizeof wr_hdr - 1;
    return wr_read(path, buf, sizeof buf) == h + 12 && memcmp(buf, wr_hdr, h) == 0 &&
           memcmp(buf + h, px, 12) == 0;
}

static void wr_put(const char *path, const char *text) {
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, strlen(text), f), strlen(text));
    assert_int_equal(fclose(f), 0);
}

static int wr_has_text(const char *path, const char *text) {
    unsigned char buf[64];
    size_t n = strlen(text);
    return wr_read(path, buf, sizeof buf) == n && memcmp(buf, text, n) == 0;
}

/* Entries of dir other than . and .. */
static int wr_count(const char *dir) {
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    if (!d)
        return -1;
    while ((e = readdir(d)) != NULL)
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    closedir(d);
    return n;
}

/* Removes dir and the plain entries in it. */
static void wr_rmdir(const char *dir) {
    DIR *d = opendir(dir);
    struct dirent *e;
    char p[512];
    if (!d)
        return;
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
            unlink(wr_path(p, dir, e->d_name));
    closedir(d);
    rmdir(dir);
}
#endif

/* An existing OUT.part (the old fixed temporary name) is neither truncated
 * nor removed: the writer's temporary is a fresh name created exclusively. */
static void test_write_leaves_other_files(void **state) {
#ifdef HAVE_FORK
    char dir[32], out[512], part[512];
    (void)state;
    wr_mkdir(dir);
    wr_put(wr_path(part, dir, "out.ppm.part"), "keep");
    assert_int_equal(phong_write_ppm_rgb8(wr_path(out, dir, "out.ppm"), wr_px, 2, 2), PHONG_OK);
    assert_true(wr_is_image(out, wr_px));
    assert_true(wr_has_text(part, "keep"));
    assert_int_equal(wr_count(dir), 2);
    wr_rmdir(dir);
#else
    (void)state;
    skip();
#endif
}

/* A character device as OUT is written in place and stays a device:
 * /dev/null takes the image (PHONG_OK), /dev/full refuses it (ENOSPC:
 * PHONG_ERROR_IO). Neither is replaced by a regular file. */
static void test_write_device_in_place(void **state) {
#ifdef HAVE_FORK
    struct stat st;
    (void)state;
    assert_int_equal(phong_write_ppm_rgb8("/dev/null", wr_px, 2, 2), PHONG_OK);
    assert_int_equal(stat("/dev/null", &st), 0);
    assert_true(S_ISCHR(st.st_mode));
    if (stat("/dev/full", &st) == 0 && S_ISCHR(st.st_mode)) {
        assert_int_equal(phong_write_ppm_rgb8("/dev/full", wr_px, 2, 2), PHONG_ERROR_IO);
        assert_int_equal(stat("/dev/full", &st), 0);
        assert_true(S_ISCHR(st.st_mode));
    }
#else
    (void)state;
    skip();
#endif
}

#ifdef HAVE_FORK
static char wr_fifo[512];

/* The reader: the whole stream from the FIFO must be the image. alarm()
 * ends it if no writer ever opens the FIFO. */
static int fifo_reader(void) {
    unsigned char buf[64];
    size_t n = 0;
    int fd;
    alarm(10);
    fd = open(wr_fifo, O_RDONLY);
    if (fd < 0)
        return 0;
    for (;;) {
        ssize_t got = read(fd, buf + n, sizeof buf - n);
        if (got <= 0)
            break;
        n += (size_t)got;
    }
    close(fd);
    return n == sizeof wr_hdr - 1 + 12 && memcmp(buf, wr_hdr, sizeof wr_hdr - 1) == 0 &&
           memcmp(buf + sizeof wr_hdr - 1, wr_px, 12) == 0;
}

static int fifo_write_ppm(void) {
    return phong_write_ppm_rgb8(wr_fifo, wr_px, 2, 2) == PHONG_OK;
}

/* The reader and the writer of a FIFO case (the PPM's, or the PNG's below). */
static int (*fifo_read)(void) = fifo_reader, (*fifo_write)(void) = fifo_write_ppm;

static int fifo_case(void) {
    struct stat st;
    pid_t pid;
    int status = 0, ok;
    alarm(20); /* a writer that blocks forever fails the case instead of hanging */
    pid = fork();
    if (pid < 0)
        return 0;
    if (pid == 0)
        _exit(fifo_read() ? 0 : 1);
    ok = fifo_write();
    ok = waitpid(pid, &status, 0) == pid && WIFEXITED(status) && WEXITSTATUS(status) == 0 && ok;
    return ok && stat(wr_fifo, &st) == 0 && S_ISFIFO(st.st_mode);
}

/* A FIFO made at dir/name, read by rd in a child while wr writes it, all in
 * a process of its own (a writer killed by a signal fails the case): 1 when
 * both did their part and the FIFO is still one. */
static int fifo_run(const char *dir, const char *name, int (*rd)(void), int (*wr)(void)) {
    if (mkfifo(wr_path(wr_fifo, dir, name), 0600) != 0)
        return 0;
    fifo_read = rd;
    fifo_write = wr;
    return run_isolated(fifo_case) == 1;
}
#endif

/* A FIFO as OUT: the image goes through it to a reader (another process)
 * and the FIFO stays a FIFO. */
static void test_write_fifo_in_place(void **state) {
#ifdef HAVE_FORK
    char dir[32];
    (void)state;
    wr_mkdir(dir);
    assert_true(fifo_run(dir, "pipe.ppm", fifo_reader, fifo_write_ppm));
    assert_int_equal(wr_count(dir), 1);
    wr_rmdir(dir);
#else
    (void)state;
    skip();
#endif
}

#ifdef HAVE_FORK
/* A reader that takes 16 bytes and leaves. */
static int fifo_reader_leaves(void) {
    unsigned char buf[16];
    int fd;
    alarm(10);
    fd = open(wr_fifo, O_RDONLY);
    if (fd < 0)
        return 0;
    if (read(fd, buf, sizeof buf) <= 0) {
        close(fd);
        return 0;
    }
    close(fd);
    return 1;
}

/* The writer: a PNG far larger than a pipe holds, so it is mid-write when the
 * reader leaves. The call must return PHONG_ERROR_IO with errno EPIPE (the
 * process killed by SIGPIPE fails the case), with no SIGPIPE left pending
 * and SIGPIPE's action as it was. */
static int fifo_write_after_reader_left(void) {
    const int w = 1024, h = 1024;
    unsigned char *px = (unsigned char *)malloc((size_t)w * (size_t)h * 4u);
    sigset_t pending;
    struct sigaction sa;
    int ok;
    if (!px)
        return 0;
    memset(px, 0x80, (size_t)w * (size_t)h * 4u);
    errno = 0;
    ok = phong_write_png_pixels(wr_fifo, px, w, h, 4) == PHONG_ERROR_IO && errno == EPIPE;
    free(px);
    ok = ok && sigpending(&pending) == 0 && !sigismember(&pending, SIGPIPE);
    return ok && sigaction(SIGPIPE, NULL, &sa) == 0 && sa.sa_handler == SIG_DFL;
}
#endif

/* A FIFO whose reader goes away mid-image: the writer returns an error
 * instead of being killed by SIGPIPE ("the library never exits"). */
static void test_write_fifo_reader_leaves(void **state) {
#ifdef HAVE_FORK
    char dir[32];
    (void)state;
    wr_mkdir(dir);
    assert_true(fifo_run(dir, "pipe.png", fifo_reader_leaves, fifo_write_after_reader_left));
    wr_rmdir(dir);
#else
    (void)state;
    skip();
#endif
}

/* A symbolic link as OUT stays the same link and its target gets the image:
 * a relative link, a link to a link, a link into a subdirectory (relative
 * to the link's own directory) and a dangling link (its target is created). */
static void test_write_symlink_target(void **state) {
#ifdef HAVE_FORK
    char dir[32], sub[64], p[512], q[512], t[512], lk[64];
    struct stat st;
    (void)state;
    wr_mkdir(dir);
    wr_put(wr_path(t, dir, "real.ppm"), "old");
    assert_int_equal(symlink("real.ppm", wr_path(p, dir, "link.ppm")), 0);
    assert_int_equal(symlink("link.ppm", wr_path(q, dir, "link2.ppm")), 0);
    assert_int_equal(phong_write_ppm_rgb8(q, wr_px, 2, 2), PHONG_OK);
    assert_true(wr_is_image(t, wr_px));
    assert_true(lstat(p, &st) == 0 && S_ISLNK(st.st_mode));
    assert_true(lstat(q, &st) == 0 && S_ISLNK(st.st_mode));
    memset(lk, 0, sizeof lk);
    assert_int_equal(readlink(q, lk, sizeof lk - 1), 8);
    assert_string_equal(lk, "link.ppm");

    snprintf(sub, sizeof sub, "%s/sub", dir);
    assert_int_equal(mkdir(sub, 0700), 0);
    assert_int_equal(symlink("sub/in.ppm", wr_path(p, dir, "dangling.ppm")), 0);
    assert_int_equal(phong_write_ppm_rgb8(p, wr_px, 2, 2), PHONG_OK);
    assert_true(lstat(p, &st) == 0 && S_ISLNK(st.st_mode));
    assert_true(wr_is_image(wr_path(q, sub, "in.ppm"), wr_px));
    assert_int_equal(wr_count(sub), 1);
    assert_int_equal(wr_count(dir), 5); /* real, link, link2, dangling, sub */
    unlink(q);
    rmdir(sub);
    wr_rmdir(dir);
#else
    (void)state;
    skip();
#endif
}

/* A loop of links is refused with errno ELOOP (the failed call's reason,
 * not 0), and a link another user planted in a sticky world-writable
 * directory (as /tmp) is not followed, as the kernel's protected_symlinks
 * refuses it: the write fails with EACCES and the link's target keeps its
 * bytes; the caller's own link there is followed. Planting the link takes
 * root (lchown to another uid); without it that part is skipped. */
static void test_write_symlink_loop_and_planted(void **state) {
#ifdef HAVE_FORK
    char dir[32], a[512], b[512], victim[512], mine[512];
    (void)state;
    wr_mkdir(dir);
    assert_int_equal(symlink("b.ppm", wr_path(a, dir, "a.ppm")), 0);
    assert_int_equal(symlink("a.ppm", wr_path(b, dir, "b.ppm")), 0);
    errno = 0;
    assert_int_equal(phong_write_ppm_rgb8(a, wr_px, 2, 2), PHONG_ERROR_IO);
    assert_int_equal(errno, ELOOP);
    unlink(a);
    unlink(b);
    assert_int_equal(chmod(dir, 01777), 0); /* sticky and world-writable, as /tmp */
    wr_put(wr_path(victim, dir, "victim.ppm"), "old");
    assert_int_equal(symlink("victim.ppm", wr_path(mine, dir, "mine.ppm")), 0);
    assert_int_equal(phong_write_ppm_rgb8(mine, wr_px, 2, 2), PHONG_OK); /* the caller's own */
    assert_true(wr_is_image(victim, wr_px));
    wr_put(victim, "old");
    assert_int_equal(symlink("victim.ppm", wr_path(a, dir, "planted.ppm")), 0);
    if (lchown(a, 12345, 12345) == 0) { /* another user's link */
        errno = 0;
        assert_int_equal(phong_write_ppm_rgb8(a, wr_px, 2, 2), PHONG_ERROR_IO);
        assert_int_equal(errno, EACCES);
        assert_true(wr_has_text(victim, "old"));
    } else
        print_message("not root: the planted link's case skipped\n");
    unlink(a);
    unlink(mine);
    wr_rmdir(dir);
#else
    (void)state;
    skip();
#endif
}

#ifdef HAVE_FORK
static char wr_out[512];

/* Files may not grow past 8 bytes (root too is held to it): the write
 * fails part way, after the temporary was created. */
static int fsize_case(void) {
    struct rlimit rl;
    signal(SIGXFSZ, SIG_IGN);
    rl.rlim_cur = rl.rlim_max = 8;
    if (setrlimit(RLIMIT_FSIZE, &rl) != 0)
        return 0;
    return phong_write_ppm_rgb8(wr_out, wr_px, 2, 2) == PHONG_ERROR_IO;
}
#endif

/* A failed write leaves OUT as it was and no other file behind: a missing
 * directory, a write that fails after the temporary exists (file size
 * limit), and, when not root, a directory without write permission. */
static void test_write_failure_leaves_nothing(void **state) {
#ifdef HAVE_FORK
    char dir[32], p[512];
    (void)state;
    wr_mkdir(dir);
    assert_int_equal(phong_write_ppm_rgb8(wr_path(p, dir, "no/such/dir.ppm"), wr_px, 2, 2),
                     PHONG_ERROR_IO);
    assert_int_equal(wr_count(dir), 0);
    wr_put(wr_path(wr_out, dir, "out.ppm"), "old");
    assert_int_equal(run_isolated(fsize_case), 1);
    assert_true(wr_has_text(wr_out, "old"));
    assert_int_equal(wr_count(dir), 1);
    if (geteuid() != 0) {
        assert_int_equal(chmod(dir, 0500), 0);
        assert_int_equal(phong_write_ppm_rgb8(wr_out, wr_px, 2, 2), PHONG_ERROR_IO);
        assert_int_equal(chmod(dir, 0700), 0);
        assert_true(wr_has_text(wr_out, "old"));
        assert_int_equal(wr_count(dir), 1);
    }
    wr_rmdir(dir);
#else
    (void)state;
    skip();
#endif
}

/* Four processes write 25 images each to one path at the same time: every
 * write reports success, and the file ends up as one whole image of them. */
static void test_write_concurrent_writers(void **state) {
#ifdef HAVE_FORK
    char dir[32], out[512];
    unsigned char px[4][12];
    pid_t pids[4];
    int k, i, found = 0;
    (void)state;
    need_fork();
    wr_mkdir(dir);
    wr_path(out, dir, "out.ppm");
    for (k = 0; k < 4; k++)
        memset(px[k], 40 * (k + 1), 12);
    fflush(NULL);
    for (k = 0; k < 4; k++) {
        pids[k] = fork();
        assert_true(pids[k] >= 0);
        if (pids[k] == 0) {
            int ok = 1;
            for (i = 0; i < 25; i++)
                ok &= phong_write_ppm_rgb8(out, px[k], 2, 2) == PHONG_OK;
            _exit(ok ? 0 : 1);
        }
    }
    for (k = 0; k < 4; k++) {
        int status = 0;
        assert_int_equal(waitpid(pids[k], &status, 0), pids[k]);
        assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    }
    for (k = 0; k < 4; k++)
        found += wr_is_image(out, px[k]);
    assert_int_equal(found, 1);
    assert_int_equal(wr_count(dir), 1);
    wr_rmdir(dir);
#else
    (void)state;
    skip();
#endif
}

/* File names up to 255 bytes (NAME_MAX) are written, new or replacing a file,
 * by the PPM, PFM and byte writers: the temporary's name is cut to fit. */
static void test_write_long_names(void **state) {
#ifdef HAVE_FORK
    char dir[32], name[300], p[600];
    phong_target t;
    int len;
    (void)state;
    wr_mkdir(dir);
    assert_int_equal(phong_target_create(&t, 2, 2, PHONG_BUFFER_RGB), PHONG_OK);
    phong_target_clear(&t, v3s(0.5f), 1.0f);
    for (len = 238; len <= 255; len++) {
        memset(name, 'n', (size_t)len);
        name[len] = '\0';
        snprintf(p, sizeof p, "%s/%s", dir, name);
        assert_int_equal(phong_write_ppm_rgb8(p, wr_px, 2, 2), PHONG_OK);
        assert_true(wr_is_image(p, wr_px));
        assert_int_equal(phong_write_ppm_rgb8(p, wr_px, 2, 2), PHONG_OK); /* replacing it */
        assert_int_equal(phong_write_pfm(p, &t), PHONG_OK);
        assert_int_equal(phong_write_bytes(p, "x", 1), PHONG_OK);
        assert_true(wr_has_text(p, "x"));
        assert_int_equal(wr_count(dir), 1); /* no temporary left */
        unlink(p);
    }
    phong_target_destroy(&t);
    wr_rmdir(dir);
#else
    (void)state;
    skip();
#endif
}

#ifdef HAVE_FORK
/* The reader of a PNG through a FIFO: the signature and then the rest. */
static int png_fifo_reader(void) {
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    unsigned char buf[256];
    size_t n = 0;
    int fd;
    alarm(10);
    fd = open(wr_fifo, O_RDONLY);
    if (fd < 0)
        return 0;
    for (;;) {
        ssize_t got = read(fd, buf + (n < 128 ? n : 128), 128);
        if (got <= 0)
            break;
        n += (size_t)got;
    }
    close(fd);
    return n > 8 && memcmp(buf, sig, 8) == 0;
}

static int png_fifo_write(void) {
    return phong_write_png_pixels(wr_fifo, wr_px, 2, 2, 3) == PHONG_OK;
}
#endif

/* phong_write_png goes through the one safe writer, so OUT.png has the
 * PPM writer's guarantees: an existing OUT.png.tmp is left alone, a link
 * planted there is not followed, a link as OUT stays a link (its target gets
 * the image), a FIFO is written in place, a long name is written. */
static void test_png_writer_guarantees(void **state) {
#ifdef HAVE_FORK
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    char dir[32], a[512], b[512], v[512], name[300];
    unsigned char buf[16];
    struct stat st;
    (void)state;
    wr_mkdir(dir);
    wr_put(wr_path(a, dir, "out.png.tmp"), "keep");
    assert_int_equal(phong_write_png_pixels(wr_path(b, dir, "out.png"), wr_px, 2, 2, 3), PHONG_OK);
    assert_true(wr_has_text(a, "keep"));
    assert_true(wr_read(b, buf, sizeof buf) >= 8 && memcmp(buf, sig, 8) == 0);
    wr_put(wr_path(v, dir, "victim"), "victim");
    assert_int_equal(symlink("victim", wr_path(a, dir, "b.png.tmp")), 0);
    assert_int_equal(phong_write_png_pixels(wr_path(b, dir, "b.png"), wr_px, 2, 2, 3), PHONG_OK);
    assert_true(wr_has_text(v, "victim"));
    assert_int_equal(symlink("real.png", wr_path(a, dir, "link.png")), 0);
    assert_int_equal(phong_write_png_pixels(a, wr_px, 2, 2, 3), PHONG_OK);
    assert_true(lstat(a, &st) == 0 && S_ISLNK(st.st_mode));
    assert_true(wr_read(wr_path(b, dir, "real.png"), buf, sizeof buf) >= 8 &&
                memcmp(buf, sig, 8) == 0);
    memset(name, 'p', 251);
    memcpy(name + 251, ".png", 5); /* 255 bytes */
    assert_int_equal(phong_write_png_pixels(wr_path(b, dir, name), wr_px, 2, 2, 3), PHONG_OK);
    /* a replaced file keeps its permissions, whatever the umask: 0600 stays 0600 */
    assert_int_equal(chmod(b, 0600), 0);
    assert_int_equal(phong_write_png_pixels(b, wr_px, 2, 2, 3), PHONG_OK);
    assert_true(stat(b, &st) == 0 && (st.st_mode & 07777) == 0600);
    assert_int_equal(chmod(b, 0640), 0);
    assert_int_equal(phong_write_ppm_rgb8(b, wr_px, 2, 2), PHONG_OK);
    assert_true(stat(b, &st) == 0 && (st.st_mode & 07777) == 0640);
    assert_int_equal(wr_count(dir), 8); /* out.png(.tmp), victim, b.png(.tmp), link, real, name */
    assert_true(fifo_run(dir, "f.png", png_fifo_reader, png_fifo_write));
    wr_rmdir(dir);
#else
    (void)state;
    skip();
#endif
}

/* ======================================================================================
 * Invalid arguments to the functions that cannot fail
 * ====================================================================================== */

static int vec3_is_zero(phong_vec3 v) {
    return v.x == 0.0f && v.y == 0.0f && v.z == 0.0f;
}

/* phong_shade with a NULL environment or material, or lights NULL with
 * light_count 1: black, as the header says (no crash). */
static int bad_shade_cases(void) {
    phong_lighting env = env1(NULL, v3s(0.5f));
    phong_material mat = mat_diffuse();
    phong_vec3 p = phong_v3(0, 0, 0), n = phong_v3(0, 0, 1);
    int ok =
        vec3_is_zero(phong_shade(NULL, &mat, p, n)) && vec3_is_zero(phong_shade(&env, NULL, p, n));
    env.light_count = 1; /* lights is NULL */
    ok = ok && vec3_is_zero(phong_shade(&env, &mat, p, n));
    return ok;
}

/* phong_light_incident(NULL): nothing arrives, *l is zero. */
static int bad_incident_cases(void) {
    phong_vec3 l = phong_v3(7, 7, 7);
    return vec3_is_zero(phong_light_incident(NULL, phong_v3(0, 0, 0), &l)) && vec3_is_zero(l) &&
           vec3_is_zero(phong_light_incident(NULL, phong_v3(0, 0, 0), NULL));
}

/* phong_mat4_inverse with out NULL: 0, for an invertible matrix too. */
static int bad_inverse_cases(void) {
    return phong_mat4_inverse(phong_mat4_identity(), NULL) == 0;
}

/* phong_mesh_face_normal: the zero vector for a NULL mesh, t = -1, t = 1e6,
 * t = triangle_count, an index past vertex_count, NULL arrays. The arrays
 * are exact-size heap copies, so a sanitizer sees any read past them. */
static int bad_face_normal_cases(void) {
    phong_mesh m;
    phong_vec3 *pos = (phong_vec3 *)malloc(3 * sizeof(phong_vec3));
    unsigned *idx = (unsigned *)malloc(3 * sizeof(unsigned));
    int ok;
    if (!pos || !idx)
        return 0;
    pos[0] = phong_v3(0, 0, 0);
    pos[1] = phong_v3(1, 0, 0);
    pos[2] = phong_v3(0, 1, 0);
    idx[0] = 0;
    idx[1] = 1;
    idx[2] = 2;
    mesh_set(&m, pos, NULL, 3, idx, 1);
    /* the valid triangle: (1,0,0) x (0,1,0) = (0,0,1) */
    ok = phong_mesh_face_normal(&m, 0).z == 1.0f;
    ok = ok && vec3_is_zero(phong_mesh_face_normal(NULL, 0));
    ok = ok && vec3_is_zero(phong_mesh_face_normal(&m, -1));
    ok = ok && vec3_is_zero(phong_mesh_face_normal(&m, 1));
    ok = ok && vec3_is_zero(phong_mesh_face_normal(&m, 1000000));
    ok = ok && vec3_is_zero(phong_mesh_face_normal(&m, INT_MIN));
    idx[2] = 3; /* one past vertex_count */
    ok = ok && vec3_is_zero(phong_mesh_face_normal(&m, 0));
    idx[2] = 0xffffffffu;
    ok = ok && vec3_is_zero(phong_mesh_face_normal(&m, 0));
    idx[2] = 2;
    m.positions = NULL;
    ok = ok && vec3_is_zero(phong_mesh_face_normal(&m, 0));
    m.positions = pos;
    m.indices = NULL;
    ok = ok && vec3_is_zero(phong_mesh_face_normal(&m, 0));
    m.indices = idx;
    m.vertex_count = 2; /* index 2 is now out of range */
    ok = ok && vec3_is_zero(phong_mesh_face_normal(&m, 0));
    free(pos);
    free(idx);
    return ok;
}

/* phong_draw_scratch_bytes: 0 for invalid input (light_count < 0, NULL or
 * malformed mesh), and at least 1 byte for a valid one, even an empty mesh. */
static int bad_scratch_cases(void) {
    phong_mesh m;
    phong_vec3 pos[3];
    unsigned idx[3] = {0, 1, 2};
    int ok;
    memset(pos, 0, sizeof pos);
    mesh_set(&m, pos, NULL, 3, idx, 1);
    ok = phong_draw_scratch_bytes(&m, 1) > 0 && phong_draw_scratch_bytes(&m, 0) > 0;
    ok = ok && phong_draw_scratch_bytes(&m, -1) == 0 && phong_draw_scratch_bytes(&m, INT_MIN) == 0;
    ok = ok && phong_draw_scratch_bytes(NULL, 1) == 0;
    m.vertex_count = -1;
    ok = ok && phong_draw_scratch_bytes(&m, 1) == 0;
    m.vertex_count = 3;
    m.triangle_count = -1;
    ok = ok && phong_draw_scratch_bytes(&m, 1) == 0;
    m.triangle_count = 1;
    m.positions = NULL;
    ok = ok && phong_draw_scratch_bytes(&m, 1) == 0;
    m.positions = pos;
    m.indices = NULL;
    ok = ok && phong_draw_scratch_bytes(&m, 1) == 0;
    m.indices = idx;
    m.vertex_count = (1 << 26) + 1;
    ok = ok && phong_draw_scratch_bytes(&m, 1) == 0;
    memset(&m, 0, sizeof m);
    ok = ok && phong_draw_scratch_bytes(&m, 0) > 0;
    return ok;
}

/* Each case in a child process, since the old failure was a crash. */
static void test_invalid_arguments_defined(void **state) {
    (void)state;
#ifdef HAVE_FORK
    assert_int_equal(run_isolated(bad_shade_cases), 1);
    assert_int_equal(run_isolated(bad_incident_cases), 1);
    assert_int_equal(run_isolated(bad_inverse_cases), 1);
    assert_int_equal(run_isolated(bad_face_normal_cases), 1);
    assert_int_equal(run_isolated(bad_scratch_cases), 1);
#else
    assert_true(bad_shade_cases() && bad_incident_cases() && bad_inverse_cases() &&
                bad_face_normal_cases() && bad_scratch_cases());
#endif
}

/* An argument runs only the tests whose names match it, a glob: test_stability 'test_spot*' */
/* The ground quad y = -1 of test_huge_ground_plane beyond S = 1e12: the
 * covered pixels are those whose view ray meets y = -1 at an eye distance
 * d in [zn, zf] (d = -1 / ry, ry the world y of the ray through the pixel
 * centre; rays within 1e-4 of either plane are skipped). Where the clipper's
 * double arithmetic cannot place the near and far cuts that precisely, the
 * draw must say so: every S either draws exactly that set or counts the
 * triangles it drew as computed in phong_stats.imprecise. Returns the
 * mismatching pixels; *imprecise gets the count. */
static int ground_quad_mismatches(phong_target *t, float g, long *imprecise) {
    const float fovy = 1.0f, zn = 1.5f, zf = 20.0f;
    const int W = t->width;
    phong_mesh mesh;
    phong_vec3 pos[4], nrm[4];
    unsigned idx[6] = {0, 1, 2, 0, 2, 3};
    scene sc;
    phong_stats st;
    phong_render r = render_default();
    double T = tan(0.5 * (double)fovy);
    int k, x, y, bad = 0;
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
            for (k = 0; k < 3; k++) /* y of V^T r: row 1 of V^T is column 1 of V */
                ry += (double)r.view.m[1 * 4 + k] * re[k];
            d = ry < 0.0 ? -1.0 / ry : INFINITY;
            if (fabs(d - zn) < 1e-4 * zn || fabs(d - zf) < 1e-4 * zf)
                continue;
            bad += px_written(t, (size_t)y * (size_t)W + (size_t)x) != (d >= zn && d <= zf);
        }
    assert_true(rgb_all_finite(t));
    assert_true(depth_all_valid(t));
    *imprecise = st.imprecise;
    return bad;
}

static void test_huge_ground_plane_counted(void **state) {
    static const float mags[] = {1e13f, 1e14f, 1e15f, 1e16f, 1e17f, 1e18f, 1e20f, 1e30f};
    phong_target t;
    size_t i;
    int failures = 0;
    (void)state;
    assert_int_equal(phong_target_create(&t, 64, 64, ALL_BUFS), PHONG_OK);
    for (i = 0; i < sizeof mags / sizeof mags[0]; i++) {
        long imprecise;
        int bad = ground_quad_mismatches(&t, mags[i], &imprecise);
        print_message("S = %g: %d pixels differ, %ld imprecise\n", (double)mags[i], bad, imprecise);
        if (bad && !imprecise) {
            print_error("S = %g: %d pixels differ and nothing is counted\n", (double)mags[i], bad);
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

int main(int argc, char **argv) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_spec_exponent_zero),
        cmocka_unit_test(test_spec_exponent_huge),
        cmocka_unit_test(test_spec_pow_above_one),
        cmocka_unit_test(test_peak_accuracy_huge_exponent),
        cmocka_unit_test(test_spot_exponents),
        cmocka_unit_test(test_spot_axis_parallel_to_ray),
        cmocka_unit_test(test_grazing_light),
        cmocka_unit_test(test_grazing_view),
        cmocka_unit_test(test_light_at_point),
        cmocka_unit_test(test_light_extremely_near),
        cmocka_unit_test(test_light_extremely_far),
        cmocka_unit_test(test_attenuation_degenerate_coefficients),
        cmocka_unit_test(test_cone_angles),
        cmocka_unit_test(test_normals_zero_and_non_unit),
        cmocka_unit_test(test_phong_normal_through_zero),
        cmocka_unit_test(test_colors_above_one),
        cmocka_unit_test(test_denormal_inputs),
        cmocka_unit_test(test_highlight_narrower_than_pixel),
        cmocka_unit_test(test_degenerate_triangles),
        cmocka_unit_test(test_sliver_pair_shares_edge),
        cmocka_unit_test(test_sliver_fan_watertight),
        cmocka_unit_test(test_huge_triangle_covers_screen),
        cmocka_unit_test(test_far_vertex_edge_position),
        cmocka_unit_test(test_near_plane_crossing),
        cmocka_unit_test(test_clip_rounding_outside_guard_band),
        cmocka_unit_test(test_target_1x1),
        cmocka_unit_test(test_target_max_width_height),
        cmocka_unit_test(test_target_16384_squared),
        cmocka_unit_test(test_target_bad_sizes),
        cmocka_unit_test(test_mesh_generator_bad_sizes),
        cmocka_unit_test(test_mesh_counts_and_scissor),
        cmocka_unit_test(test_triangle_count_overflow),
        cmocka_unit_test(test_non_finite_vertex_skipped),
        cmocka_unit_test(test_perspective_overflow_skipped),
        cmocka_unit_test(test_perspective_overflow_found_case),
        cmocka_unit_test(test_vertex_color_out_of_range_skipped),
        cmocka_unit_test(test_transform_overflow_skipped),
        cmocka_unit_test(test_singular_model_matrix),
        cmocka_unit_test(test_non_finite_state_rejected),
        cmocka_unit_test(test_no_nan_from_finite_input),
        cmocka_unit_test(test_same_bits_runs_and_tiles),
        cmocka_unit_test(test_mesh_normals_match_reference),
        cmocka_unit_test(test_mesh_normals_fan_reference),
        cmocka_unit_test(test_mesh_normals_large_vertex),
        cmocka_unit_test(test_mesh_normals_size_limit),
        cmocka_unit_test(test_huge_clip_coordinates_cover),
        cmocka_unit_test(test_tiny_ortho_covers),
        cmocka_unit_test(test_huge_ground_plane),
        cmocka_unit_test(test_far_edge_exact_line),
        cmocka_unit_test(test_clipped_neighbour_watertight),
        cmocka_unit_test(test_clipped_pair_watertight),
        cmocka_unit_test(test_cone_narrow),
        cmocka_unit_test(test_large_exponent_accuracy),
        cmocka_unit_test(test_large_exponent_accuracy_draw),
        cmocka_unit_test(test_write_leaves_other_files),
        cmocka_unit_test(test_write_device_in_place),
        cmocka_unit_test(test_write_fifo_in_place),
        cmocka_unit_test(test_write_symlink_target),
        cmocka_unit_test(test_write_symlink_loop_and_planted),
        cmocka_unit_test(test_write_fifo_reader_leaves),
        cmocka_unit_test(test_write_failure_leaves_nothing),
        cmocka_unit_test(test_write_concurrent_writers),
        cmocka_unit_test(test_write_long_names),
        cmocka_unit_test(test_png_writer_guarantees),
        cmocka_unit_test(test_invalid_arguments_defined),
        cmocka_unit_test(test_huge_ground_plane_counted),
        cmocka_unit_test(test_ground_plane_manual_magnitudes),
    };
    if (argc > 1)
        cmocka_set_test_filter(argv[1]);
    return cmocka_run_group_tests(tests, NULL, NULL);
}
