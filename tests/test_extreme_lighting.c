/* test_extreme_lighting.c - the lighting equation at the limits of its
 * input: exponents from 0 to FLT_MAX and their accuracy up to 1e6, grazing
 * light and view, lights at, extremely near and extremely far from the
 * shaded point, degenerate attenuation, cone angles from 0 to 180 degrees,
 * zero, denormal and huge normals, colours and intensities above 1.
 *
 * Each test states the exact behaviour expected: the manual's EXTREME INPUT
 * and ERRORS sections in phong.h (finite input gives finite, non-negative
 * colours; non-finite lighting input is rejected) and, where neither says,
 * the limit of the equation. Expected values are worked out by hand (in
 * the comments) or bounded.
 *
 * Run one test or a few: test_extreme_lighting 'test_spot*' (a cmocka filter). */
#include "test_draw.h"

/* ---- exponents ------------------------------------------------------------------------------- */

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
 * t = sqrt(27.6 / m), in several orientations. (The base 1 - |r - v|^2 / 2 rounded to float
 * would give errors up to m 2^-25: 3e-2 at m = 1e6.) */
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

/* ---- grazing light and view ------------------------------------------------------------------ */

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

/* ---- distance to the light, attenuation ------------------------------------------------------ */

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

/* EQ 11 with c1 = c2 = c3 = 0: f = 1 (the clamp of 1/0) at every distance,
 * -0 too (it is 0, and valid); EQ 10 with atten = 0: f = 0 at every D > 0.
 * Negative coefficients: test_lighting.c, test_validate; non-finite ones:
 * test_extreme.c, test_non_finite_state_rejected. */
static void test_attenuation_degenerate_coefficients(void **state) {
    static const float ds[] = {1e-30f, 0.5f, 1.0f, 7.0f, 1e30f};
    phong_material mat = mat_diffuse();
    phong_vec3 p = phong_v3(0, 0, 0), n = phong_v3(0, 0, 1);
    size_t i;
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
}

/* ---- cones ----------------------------------------------------------------------------------- */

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
 * rounds to 1.0f below 2.4e-4 rad, so a cosine test would light a disc of that radius whatever the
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

/* ---- normals, colours and magnitudes --------------------------------------------------------- */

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
    { /* the same with a local viewer, Blinn's highlight and two-sided lighting */
        phong_lighting e2 = env;
        e2.viewer = PHONG_VIEWER_LOCAL;
        e2.eye = phong_v3(0, 0, 5);
        e2.specular = PHONG_SPECULAR_BLINN;
        e2.two_sided = 1;
        assert_vec3_exact(phong_shade(&e2, &mat, p, phong_v3(0, 0, 0)), 0.125, 0.0625, 0.25);
    }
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

int main(int argc, char **argv) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_spec_exponent_zero),
        cmocka_unit_test(test_spec_exponent_huge),
        cmocka_unit_test(test_spec_pow_above_one),
        cmocka_unit_test(test_peak_accuracy_huge_exponent),
        cmocka_unit_test(test_large_exponent_accuracy),
        cmocka_unit_test(test_large_exponent_accuracy_draw),
        cmocka_unit_test(test_spot_exponents),
        cmocka_unit_test(test_spot_axis_parallel_to_ray),
        cmocka_unit_test(test_grazing_light),
        cmocka_unit_test(test_grazing_view),
        cmocka_unit_test(test_light_at_point),
        cmocka_unit_test(test_light_extremely_near),
        cmocka_unit_test(test_light_extremely_far),
        cmocka_unit_test(test_attenuation_degenerate_coefficients),
        cmocka_unit_test(test_cone_angles),
        cmocka_unit_test(test_cone_narrow),
        cmocka_unit_test(test_normals_zero_and_non_unit),
        cmocka_unit_test(test_phong_normal_through_zero),
        cmocka_unit_test(test_colors_above_one),
        cmocka_unit_test(test_denormal_inputs),
        cmocka_unit_test(test_highlight_narrower_than_pixel),
    };
    if (argc > 1)
        cmocka_set_test_filter(argv[1]);
    return cmocka_run_group_tests(tests, NULL, NULL);
}
