/* test_lighting.c - the lighting equation (EQ 1-11) term by term, light
 * types, viewer and specular models, two-sided lighting, validation, vector
 * helpers; the material presets (the course's Table 1), phong_material_make
 * and the light constructors; phong_shade_terms, the equation at a point
 * term by term (what the course explorer shows when a pixel is clicked).
 * The equation at the limits of its input: test_extreme_lighting.c.
 *
 * Every expected value is worked out by hand from the course's equations (the
 * arithmetic is in the comment next to it); none is obtained from phong.h.
 * Preset and constructor fields are compared exactly (==) with the float
 * literals of the course's tables: they are stored, not computed.
 *
 * Tolerances: results are float-sized values of order 0.001..1 computed from
 * a handful of float operations (each rounding by <= 6e-8 relative), so 1e-6
 * relative is used unless a comment says otherwise. x^m multiplies the
 * relative error of x by m, so specular/spot powers get m * 2.5e-7 relative.
 * phong_shade_terms' scenes have exact numbers (a 3-4-5 triangle gives n.l =
 * 0.8); its colour is held to phong_shade's bits over a sweep of every light
 * type and option, and the draw's flat and Gouraud colours to phong_shade's
 * bits at the point (the one equation). */
#define _POSIX_C_SOURCE 200112L /* setenv */
#include "test_util.h"

#include <float.h>

/* |got - want| <= rel * |want| (want == 0 means exactly 0). */
#define assert_rel(got, want, rel) assert_close((got), (want), (rel)*fabs((double)(want)))

#define assert_vec3_rel(got, wx, wy, wz, rel) \
    do {                                      \
        phong_vec3 gr_ = (got);               \
        assert_rel(gr_.x, (wx), (rel));       \
        assert_rel(gr_.y, (wy), (rel));       \
        assert_rel(gr_.z, (wz), (rel));       \
    } while (0)

#define assert_vec3_exact(got, wx, wy, wz) assert_vec3_close((got), (wx), (wy), (wz), 0.0)

#define REL 1e-6

static phong_lighting env_empty(void) {
    phong_lighting e;
    memset(&e, 0, sizeof e);
    return e;
}

static phong_vec3 white(void) {
    return phong_v3(1.0f, 1.0f, 1.0f);
}

static int vec3_finite(phong_vec3 v) {
    return isfinite(v.x) && isfinite(v.y) && isfinite(v.z);
}

/* ---- each term alone --------------------------------------------------------------------------
 */

static void test_ambient_only(void **state) {
    phong_lighting env = env_empty();
    phong_material mat = mat_make(phong_v3(0.5f, 0.25f, 1.0f), white(), 8.0f, 0.4f, 0.6f, 0.4f);
    phong_vec3 c;
    (void)state;
    env.ambient = phong_v3(0.2f, 0.4f, 0.8f);
    env.eye = phong_v3(0.0f, 0.0f, 5.0f);
    c = phong_shade(&env, &mat, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1.0f));
    /* ka*Cd*Ia: 0.4*0.5*0.2 = 0.04, 0.4*0.25*0.4 = 0.04, 0.4*1*0.8 = 0.32 */
    assert_vec3_rel(c, 0.04, 0.04, 0.32, REL);
}

/* Diffuse only: directional light at angle t from n = +z, l = (sin t, 0, cos t). */
static void test_diffuse_angles(void **state) {
    struct {
        phong_vec3 dir; /* toward the light, deliberately not unit for 30 and 60 degrees */
        double want;
    } cases[4];
    phong_lighting env = env_empty();
    phong_material mat = mat_make(phong_v3(0.5f, 0.25f, 1.0f), white(), 1.0f, 0.0f, 0.6f, 0.0f);
    phong_light light;
    int i;
    (void)state;
    /* 0 deg: kd*Cd*I*cos0 = 0.6*0.5*1*1 = 0.3 */
    cases[0].dir = phong_v3(0.0f, 0.0f, 1.0f);
    cases[0].want = 0.3;
    /* 30 deg: (1, 0, sqrt3) has length 2, cos = sqrt3/2; 0.3*0.8660254038 = 0.2598076211 */
    cases[1].dir = phong_v3(1.0f, 0.0f, sqrtf(3.0f));
    cases[1].want = 0.2598076211;
    /* 60 deg: (sqrt3, 0, 1), cos = 1/2; 0.3*0.5 = 0.15 */
    cases[2].dir = phong_v3(sqrtf(3.0f), 0.0f, 1.0f);
    cases[2].want = 0.15;
    /* 89 deg: cos89 = 0.0174524064; 0.3*0.0174524064 = 0.00523572192 */
    cases[3].dir = phong_v3(0.999847695f, 0.0f, 0.0174524064f);
    cases[3].want = 0.00523572192;
    env.lights = &light;
    env.light_count = 1;
    env.eye = phong_v3(3.0f, -2.0f, 7.0f); /* diffuse does not depend on the viewer */
    for (i = 0; i < 4; i++) {
        phong_vec3 c;
        light = phong_light_directional(cases[i].dir, white(), 1.0f);
        c = phong_shade(&env, &mat, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1.0f));
        /* channels scale with Cd: (0.5, 0.25, 1) -> want * (1, 0.5, 2) */
        assert_vec3_rel(c, cases[i].want, cases[i].want * 0.5, cases[i].want * 2.0, REL);
        /* a non-unit normal gives the same result (phong_shade normalises n) */
        c = phong_shade(&env, &mat, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 7.5f));
        assert_vec3_rel(c, cases[i].want, cases[i].want * 0.5, cases[i].want * 2.0, REL);
    }
}

/* n.l = 0 exactly: the light contributes nothing, not even the specular term,
 * although the eye sits exactly on r = 2n(n.l) - l = -l, where r.v = 1. */
static void test_light_perpendicular(void **state) {
    phong_lighting env = env_empty();
    phong_material mat = mat_make(phong_v3(0.5f, 0.5f, 0.5f), white(), 1.0f, 0.4f, 0.6f, 0.4f);
    phong_light light = phong_light_directional(phong_v3(1.0f, 0.0f, 0.0f), white(), 1.0f);
    phong_vec3 c;
    (void)state;
    env.ambient = phong_v3(0.25f, 0.5f, 1.0f);
    env.lights = &light;
    env.light_count = 1;
    env.eye = phong_v3(-4.0f, 0.0f, 0.0f); /* v = (-1,0,0) = r */
    c = phong_shade(&env, &mat, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1.0f));
    /* ambient only: 0.4*0.5*(0.25, 0.5, 1) = (0.05, 0.1, 0.2) */
    assert_vec3_rel(c, 0.05, 0.1, 0.2, REL);
}

/* n.l < 0: nothing, including no specular although r.v > 0. */
static void test_light_behind_no_specular(void **state) {
    phong_lighting env = env_empty();
    phong_material mat = mat_make(phong_v3(0.5f, 0.5f, 0.5f), white(), 1.0f, 0.4f, 0.6f, 0.4f);
    /* l = (0.6, 0, -0.8): n.l = -0.8. r = 2n(n.l) - l = (0,0,-1.6) - (0.6,0,-0.8) = (-0.6,0,-0.8).
     * v = (-0.96, 0, 0.28) (unit, above the surface): r.v = 0.576 - 0.224 = 0.352 > 0, so an
     * unguarded specular would add 0.4*0.352 = 0.1408. */
    phong_light light = phong_light_directional(phong_v3(0.6f, 0.0f, -0.8f), white(), 1.0f);
    phong_vec3 c;
    int m;
    (void)state;
    env.ambient = phong_v3(0.25f, 0.5f, 1.0f);
    env.lights = &light;
    env.light_count = 1;
    env.eye = phong_v3(-9.6f, 0.0f, 2.8f);
    for (m = 1; m <= 2; m++) { /* m = 2: an unclamped even power would be positive too */
        mat.m = (float)m;
        c = phong_shade(&env, &mat, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1.0f));
        /* ambient only: 0.4*0.5*(0.25, 0.5, 1) = (0.05, 0.1, 0.2) */
        assert_vec3_rel(c, 0.05, 0.1, 0.2, REL);
    }
}

/* Specular only (kd = ka = 0): l = n = +z, so r = +z, and v at angle b from r. */
static void test_specular_angles(void **state) {
    struct {
        float m;
        phong_vec3 eye; /* 10 * (sin b, 0, cos b) */
        double want;    /* ks * Cs.x * cos(b)^m, Cs.x = 1 */
        double rel;
    } cases[] = {
        /* b = 0: cos = 1, any m: 0.4*1 = 0.4 */
        {1.0f, {0.0f, 0.0f, 10.0f}, 0.4, REL},
        {8.0f, {0.0f, 0.0f, 10.0f}, 0.4, REL},
        {40.0f, {0.0f, 0.0f, 10.0f}, 0.4, REL},
        /* b = 30: cos = sqrt3/2; m=1: 0.4*0.8660254038 = 0.3464101615 */
        {1.0f, {5.0f, 0.0f, 8.66025404f}, 0.3464101615, REL},
        /* m=8: (3/4)^4 = 0.31640625; *0.4 = 0.1265625 */
        {8.0f, {5.0f, 0.0f, 8.66025404f}, 0.1265625, 8 * 2.5e-7},
        /* m=40: (3/4)^20 = 0.0031712119389; *0.4 = 0.00126848477557 */
        {40.0f, {5.0f, 0.0f, 8.66025404f}, 0.00126848477557, 40 * 2.5e-7},
        /* b = 60: cos = 1/2; m=1: 0.2; m=8: 0.4/256 = 0.0015625; m=40: 0.4*2^-40 = 3.637978807e-13
         */
        {1.0f, {8.66025404f, 0.0f, 5.0f}, 0.2, REL},
        {8.0f, {8.66025404f, 0.0f, 5.0f}, 0.0015625, 8 * 2.5e-7},
        {40.0f, {8.66025404f, 0.0f, 5.0f}, 3.637978807e-13, 40 * 2.5e-7},
    };
    phong_lighting env = env_empty();
    phong_material mat =
        mat_make(phong_v3(0.5f, 0.5f, 0.5f), phong_v3(1.0f, 0.5f, 0.25f), 1.0f, 0.0f, 0.0f, 0.4f);
    phong_light light = phong_light_directional(phong_v3(0.0f, 0.0f, 1.0f), white(), 1.0f);
    size_t i;
    (void)state;
    env.lights = &light;
    env.light_count = 1;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        phong_vec3 c;
        mat.m = cases[i].m;
        env.eye = cases[i].eye;
        c = phong_shade(&env, &mat, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1.0f));
        /* Cs = (1, 0.5, 0.25) scales the channels */
        assert_vec3_rel(c, cases[i].want, cases[i].want * 0.5, cases[i].want * 0.25, cases[i].rel);
    }
}

/* r.v < 0 gives no specular, for odd and even m (an unclamped (-0.5)^8 would be positive). */
static void test_specular_negative_rv(void **state) {
    phong_lighting env = env_empty();
    phong_material mat = mat_make(phong_v3(0.5f, 0.5f, 0.5f), white(), 1.0f, 0.0f, 0.0f, 0.4f);
    /* l = (sqrt3, 0, 1)/2 (60 deg), r = 2n(n.l) - l = (0,0,1) - l = (-sqrt3/2, 0, 1/2) */
    phong_light light = phong_light_directional(phong_v3(sqrtf(3.0f), 0.0f, 1.0f), white(), 1.0f);
    float ms[3] = {1.0f, 8.0f, 40.0f};
    phong_vec3 c;
    int i;
    (void)state;
    env.lights = &light;
    env.light_count = 1;
    for (i = 0; i < 3; i++) {
        mat.m = ms[i];
        /* v = l: r.v = -3/4 + 1/4 = -0.5 -> 0 */
        env.eye = phong_v3(8.66025404f, 0.0f, 5.0f);
        c = phong_shade(&env, &mat, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1.0f));
        assert_vec3_exact(c, 0.0, 0.0, 0.0);
        /* v = r: r.v = 1 -> ks*Cs*1 = 0.4 (the light does reach this point) */
        env.eye = phong_v3(-8.66025404f, 0.0f, 5.0f);
        c = phong_shade(&env, &mat, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1.0f));
        assert_vec3_rel(c, 0.4, 0.4, 0.4, 40 * 2.5e-7);
    }
}

/* ---- light types -------------------------------------------------------------------------------
 */

/* direction is TOWARD the light and need not be unit. n = +z, v = +z (eye on the axis).
 * l = (0, 0.6, 0.8): n.l = 0.8, r = (0,0,1.6) - l = (0,-0.6,0.8), r.v = 0.8.
 * I = kd*Cd*0.8 + ks*Cs*0.8^1 = 0.6*0.5*0.8 + 0.4*1*0.8 = 0.24 + 0.32 = 0.56. */
static void test_directional_non_unit(void **state) {
    phong_vec3 dirs[5];
    phong_lighting env = env_empty();
    phong_material mat = mat_make(phong_v3(0.5f, 0.5f, 0.5f), white(), 1.0f, 0.4f, 0.6f, 0.4f);
    phong_light light;
    int i;
    (void)state;
    dirs[0] = phong_v3(0.0f, 0.6f, 0.8f);
    dirs[1] = phong_v3(0.0f, 3.0f, 4.0f);
    dirs[2] = phong_v3(0.0f, 30000.0f, 40000.0f);
    dirs[3] = phong_v3(0.0f, 3e-25f, 4e-25f); /* squares underflow float */
    dirs[4] = phong_v3(0.0f, 3e25f, 4e25f);   /* squares overflow float */
    env.lights = &light;
    env.light_count = 1;
    env.eye = phong_v3(0.0f, 0.0f, 10.0f);
    for (i = 0; i < 5; i++) {
        phong_vec3 c;
        light = phong_light_directional(dirs[i], white(), 1.0f);
        c = phong_shade(&env, &mat, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1.0f));
        assert_vec3_rel(c, 0.56, 0.56, 0.56, REL);
    }
}

/* Ij = I * c per channel. c = (1, 0.5, 0.25), I = 2 -> Ij = (2, 1, 0.5). */
static void test_light_color_intensity(void **state) {
    phong_lighting env = env_empty();
    phong_material mat = mat_make(phong_v3(0.5f, 0.5f, 0.5f), white(), 8.0f, 0.0f, 0.6f, 0.0f);
    phong_light light =
        phong_light_directional(phong_v3(0.0f, 0.0f, 1.0f), phong_v3(1.0f, 0.5f, 0.25f), 2.0f);
    phong_vec3 c, l;
    (void)state;
    env.lights = &light;
    env.light_count = 1;
    env.eye = phong_v3(0.0f, 0.0f, 3.0f);
    assert_vec3_rel(phong_light_incident(&light, phong_v3(1.0f, 2.0f, 3.0f), &l), 2.0, 1.0, 0.5,
                    REL);
    /* diffuse: kd*Cd*Ij*1 = 0.3*(2, 1, 0.5) = (0.6, 0.3, 0.15) */
    c = phong_shade(&env, &mat, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1.0f));
    assert_vec3_rel(c, 0.6, 0.3, 0.15, REL);
    /* + specular with v = r = +z: ks*Cs*Ij = 0.4*(2, 1, 0.5) = (0.8, 0.4, 0.2) -> (1.4, 0.7, 0.35)
     */
    mat.ks = 0.4f;
    c = phong_shade(&env, &mat, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1.0f));
    assert_vec3_rel(c, 1.4, 0.7, 0.35, REL);
}

/* Spot at the origin, axis (0,0,-1), colour (1, 0.5, 0.25), I = 2. A point p has
 * cos a = p.axis / |p|; Ij = (cos a)^spot * 2 * (1, 0.5, 0.25). */
static void test_spot_factor(void **state) {
    struct {
        phong_vec3 p;
        double cos_a;
        double f[3]; /* (cos a)^1, ^2, ^10 */
    } cases[] = {
        {{0.0f, 0.0f, -5.0f}, 1.0, {1.0, 1.0, 1.0}},
        /* 30 deg: (1,0,-sqrt3), |p| = 2; cos^2 = 0.75, cos^10 = 0.75^5 = 0.2373046875 */
        {{1.0f, 0.0f, -1.7320508f}, 0.8660254038, {0.8660254038, 0.75, 0.2373046875}},
        /* 36.87 deg: (3,0,-4), cos = 0.8; 0.64; 0.8^10 = 0.1073741824 */
        {{3.0f, 0.0f, -4.0f}, 0.8, {0.8, 0.64, 0.1073741824}},
        /* 60 deg: (sqrt3,0,-1), cos = 0.5; 0.25; 2^-10 = 0.0009765625 */
        {{1.7320508f, 0.0f, -1.0f}, 0.5, {0.5, 0.25, 0.0009765625}},
        /* 90 deg and behind the light (cos a <= 0): 0 */
        {{5.0f, 0.0f, 0.0f}, 0.0, {0.0, 0.0, 0.0}},
        {{3.0f, 0.0f, 4.0f}, -0.8, {0.0, 0.0, 0.0}},
        {{0.0f, 0.0f, 5.0f}, -1.0, {0.0, 0.0, 0.0}}, /* (-1)^2 = 1 if unclamped */
    };
    float exps[3] = {1.0f, 2.0f, 10.0f};
    size_t i;
    int e;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        for (e = 0; e < 3; e++) {
            /* axis given non-unit: (0,0,-3) */
            phong_light light =
                phong_light_spot(phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, -3.0f), exps[e],
                                 phong_v3(1.0f, 0.5f, 0.25f), 2.0f);
            phong_vec3 ij = phong_light_incident(&light, cases[i].p, NULL);
            double f = cases[i].f[e];
            double rel = (double)exps[e] * 2.5e-7 + 2.5e-7; /* x^spot amplifies the error of x */
            assert_vec3_rel(ij, 2.0 * f, 1.0 * f, 0.5 * f, rel);
        }
        {
            /* spot exponent 0: 1 in front of the light and in its plane (0^0 = 1), 0 behind */
            phong_light light =
                phong_light_spot(phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, -1.0f), 0.0f,
                                 phong_v3(1.0f, 0.5f, 0.25f), 2.0f);
            phong_vec3 ij = phong_light_incident(&light, cases[i].p, NULL);
            double f = cases[i].cos_a >= 0.0 ? 1.0 : 0.0; /* 0^0 = 1 at 90 degrees */
            assert_vec3_rel(ij, 2.0 * f, 1.0 * f, 0.5 * f, REL);
        }
    }
}

/* The spot factor multiplies diffuse and specular in phong_shade. p = 0, n = v = +z,
 * light at (0,0,5) whose axis (3,0,-4)/5 makes cos a = (0,0,-1).(0.6,0,-0.8) = 0.8 with
 * the ray light -> p; spot 2: 0.64. l = +z, n.l = 1, r = +z, r.v = 1.
 * I = 0.64 * (kd*Cd + ks*Cs) = 0.64 * (0.6*0.5 + 0.4*1) = 0.64 * 0.7 = 0.448. */
static void test_spot_shade(void **state) {
    phong_lighting env = env_empty();
    phong_material mat = mat_make(phong_v3(0.5f, 0.5f, 0.5f), white(), 8.0f, 0.4f, 0.6f, 0.4f);
    phong_light light = phong_light_spot(phong_v3(0.0f, 0.0f, 5.0f), phong_v3(3.0f, 0.0f, -4.0f),
                                         2.0f, white(), 1.0f);
    phong_vec3 c;
    (void)state;
    env.lights = &light;
    env.light_count = 1;
    env.eye = phong_v3(0.0f, 0.0f, 2.0f);
    c = phong_shade(&env, &mat, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1.0f));
    assert_vec3_rel(c, 0.448, 0.448, 0.448, REL);
}

/* Cone at the origin, axis (0,0,-2) (non-unit), half-angle acos(0.8) = 36.87 deg. */
static void test_cone(void **state) {
    const double half = acos(0.8);
    struct {
        double a; /* angle between the axis and the ray light -> point */
        double f;
    } cases[] = {
        {0.0, 1.0},         {30.0 * 3.14159265358979 / 180.0, 1.0},
        {half - 1e-4, 1.0}, /* 1e-4 rad moves cos a by 6e-5, far beyond float rounding */
        {half + 1e-4, 0.0}, {45.0 * 3.14159265358979 / 180.0, 0.0},
        {3.0, 0.0}, /* nearly behind */
    };
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        phong_light light =
            phong_light_cone(phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, -2.0f), acosf(0.8f),
                             phong_v3(1.0f, 0.5f, 0.25f), 2.0f);
        phong_vec3 p =
            phong_v3((float)(5.0 * sin(cases[i].a)), 0.0f, (float)(-5.0 * cos(cases[i].a)));
        phong_vec3 ij = phong_light_incident(&light, p, NULL);
        /* inside: Ij = I*c = (2, 1, 0.5) unchanged; outside: 0 */
        assert_vec3_rel(ij, 2.0 * cases[i].f, 1.0 * cases[i].f, 0.5 * cases[i].f, REL);
    }
}

/* Cone boundaries that are exact in float. */
static void test_cone_boundary(void **state) {
    phong_light light;
    phong_vec3 ij;
    (void)state;
    /* half-angle 0, point exactly on the axis: a = 0 = half-angle, cos a = 1 = cos 0 exactly.
     * The boundary is included: Ij = I*c = (2, 1, 0.5). */
    light = phong_light_cone(phong_v3(1.0f, 2.0f, 3.0f), phong_v3(0.0f, 0.0f, -1.0f), 0.0f,
                             phong_v3(1.0f, 0.5f, 0.25f), 2.0f);
    ij = phong_light_incident(&light, phong_v3(1.0f, 2.0f, -7.0f), NULL);
    assert_vec3_exact(ij, 2.0, 1.0, 0.5);
    /* same cone, point 1e-3 rad off the axis: cos a = 1 - 5e-7 < 1 -> 0 */
    ij = phong_light_incident(&light, phong_v3(1.01f, 2.0f, -7.0f), NULL);
    assert_vec3_exact(ij, 0.0, 0.0, 0.0);
    /* half-angle pi (the float nearest, 3.14159274 >= pi): every direction, even straight
     * behind (a = pi), is inside. */
    light = phong_light_cone(phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, -1.0f),
                             (float)3.14159265358979, phong_v3(1.0f, 0.5f, 0.25f), 2.0f);
    ij = phong_light_incident(&light, phong_v3(0.0f, 0.0f, 4.0f), NULL);
    assert_vec3_exact(ij, 2.0, 1.0, 0.5);
    /* half-angle 90 deg: a point at exactly 90 deg (cos a = 0) is lit, one just behind is not */
    light = phong_light_cone(phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, -1.0f), acosf(0.0f),
                             phong_v3(1.0f, 0.5f, 0.25f), 2.0f);
    ij = phong_light_incident(&light, phong_v3(4.0f, 0.0f, 0.0f), NULL);
    assert_vec3_exact(ij, 2.0, 1.0, 0.5);
    ij = phong_light_incident(&light, phong_v3(4.0f, 0.0f, 0.01f), NULL);
    assert_vec3_exact(ij, 0.0, 0.0, 0.0);
}

/* EQ 10: f = min(1, atten / D). Light at (0,0,D) above p = 0, colour (1,0.5,0.25), I = 2. */
static void test_attenuation_inverse(void **state) {
    struct {
        float d;
        double f;
    } cases[] = {
        {4.0f, 0.5},  /* 2/4 = 0.5 (below the clamp) */
        {8.0f, 0.25}, /* 2/8 */
        {2.0f, 1.0},  /* 2/2 = 1 exactly */
        {1.0f, 1.0},  /* min(1, 2) = 1 */
        {0.5f, 1.0},  /* min(1, 4) = 1 */
    };
    phong_lighting env = env_empty();
    phong_material mat = mat_make(phong_v3(0.5f, 0.5f, 0.5f), white(), 1.0f, 0.0f, 0.6f, 0.0f);
    size_t i;
    (void)state;
    env.light_count = 1;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        phong_light light = phong_light_attenuated(phong_v3(0.0f, 0.0f, cases[i].d), 2.0f,
                                                   phong_v3(1.0f, 0.5f, 0.25f), 2.0f);
        double f = cases[i].f;
        phong_vec3 c;
        assert_vec3_rel(phong_light_incident(&light, phong_v3(0.0f, 0.0f, 0.0f), NULL), 2.0 * f,
                        1.0 * f, 0.5 * f, REL);
        env.lights = &light;
        /* kd*Cd*Ij*n.l = 0.3 * f * (2, 1, 0.5) */
        c = phong_shade(&env, &mat, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1.0f));
        assert_vec3_rel(c, 0.6 * f, 0.3 * f, 0.15 * f, REL);
    }
}

/* EQ 11: f = min(1, 1 / (c1 + c2 D + c3 D^2)), light at distance D along +z from p = 0. */
static void test_attenuation_quadratic(void **state) {
    struct {
        float c1, c2, c3, d;
        double f;
    } cases[] = {
        {1.0f, 0.5f, 0.25f, 2.0f, 1.0 / 3.0}, /* 1 + 1 + 1 = 3 */
        {1.0f, 0.5f, 0.25f, 4.0f, 1.0 / 7.0}, /* 1 + 2 + 4 = 7 */
        {0.5f, 0.0f, 0.125f, 4.0f, 0.4},      /* 0.5 + 2 = 2.5 -> 0.4 */
        {0.5f, 0.0f, 0.125f, 2.0f, 1.0},      /* 0.5 + 0.5 = 1 exactly */
        {0.1f, 0.1f, 0.1f, 1.0f, 1.0},        /* 0.3 -> 1/0.3 = 3.33 -> clamped to 1 */
        {0.0f, 0.0f, 0.0f, 3.0f, 1.0},        /* all zero: documented f = 1 */
        {0.0f, 0.0f, 0.0f, 1e6f, 1.0},
        {0.0f, 0.25f, 0.0f, 8.0f, 0.5}, /* linear only: 0.25*8 = 2 */
    };
    phong_lighting env = env_empty();
    phong_material mat = mat_make(phong_v3(0.5f, 0.5f, 0.5f), white(), 1.0f, 0.0f, 0.6f, 0.0f);
    size_t i;
    (void)state;
    env.light_count = 1;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        phong_light light = phong_light_attenuated_quadratic(phong_v3(0.0f, 0.0f, cases[i].d),
                                                             cases[i].c1, cases[i].c2, cases[i].c3,
                                                             phong_v3(1.0f, 0.5f, 0.25f), 2.0f);
        double f = cases[i].f;
        phong_vec3 c;
        assert_vec3_rel(phong_light_incident(&light, phong_v3(0.0f, 0.0f, 0.0f), NULL), 2.0 * f,
                        1.0 * f, 0.5 * f, REL);
        env.lights = &light;
        c = phong_shade(&env, &mat, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1.0f));
        assert_vec3_rel(c, 0.6 * f, 0.3 * f, 0.15 * f, REL);
    }
}

/* Spot + cone + EQ 11 on one light at the origin, axis (0,0,-1), spot 2, cone 45 deg,
 * c1 = 1, c2 = 0, c3 = 0.04. */
static void test_composed_spot_cone_attenuation(void **state) {
    phong_lighting env = env_empty();
    phong_material mat = mat_make(phong_v3(0.5f, 0.5f, 0.5f), white(), 1.0f, 0.0f, 0.6f, 0.0f);
    phong_light light = phong_light_attenuated_quadratic(phong_v3(0.0f, 0.0f, 0.0f), 1.0f, 0.0f,
                                                         0.04f, white(), 1.0f);
    phong_vec3 c;
    (void)state;
    light.beam = PHONG_BEAM_SPOT | PHONG_BEAM_CONE;
    light.axis = phong_v3(0.0f, 0.0f, -1.0f);
    light.spot_exponent = 2.0f;
    light.cone_angle = 0.785398163f;
    env.lights = &light;
    env.light_count = 1;
    /* inside: p = (3,0,-4), D = 5, cos a = 0.8 > cos45 = 0.7071. spot 0.8^2 = 0.64,
     * f = 1/(1 + 0.04*25) = 0.5: Ij = 0.32. n toward the light (-3,0,4): n.l = 1.
     * kd*Cd*Ij = 0.3*0.32 = 0.096 */
    assert_vec3_rel(phong_light_incident(&light, phong_v3(3.0f, 0.0f, -4.0f), NULL), 0.32, 0.32,
                    0.32, REL);
    c = phong_shade(&env, &mat, phong_v3(3.0f, 0.0f, -4.0f), phong_v3(-3.0f, 0.0f, 4.0f));
    assert_vec3_rel(c, 0.096, 0.096, 0.096, REL);
    /* outside: p = (4,0,-3), cos a = 0.6 < 0.7071: 0 (spot alone would give 0.36, f 0.5) */
    assert_vec3_exact(phong_light_incident(&light, phong_v3(4.0f, 0.0f, -3.0f), NULL), 0.0, 0.0,
                      0.0);
    c = phong_shade(&env, &mat, phong_v3(4.0f, 0.0f, -3.0f), phong_v3(-4.0f, 0.0f, 3.0f));
    assert_vec3_exact(c, 0.0, 0.0, 0.0);
}

/* Lights sum. Material Cd 0.5, ka 0.4, kd 0.6, ks 0; Ia 0.2; n = +z, p = 0.
 * ambient 0.4*0.5*0.2 = 0.04 per channel
 * A directional +z, white, I 1: 0.3*1*(1,1,1) = (0.3, 0.3, 0.3)
 * B directional at 60 deg, green, I 2: 0.3*0.5*2*(0,1,0) = (0, 0.3, 0)
 * C directional -z (behind), red, I 5: nothing
 * D positional at (0,0,4), EQ 10 atten 2 -> f 0.5, blue, I 1: 0.3*0.5*(0,0,1) = (0, 0, 0.15)
 * total (0.34, 0.64, 0.49) */
static void test_multiple_lights(void **state) {
    phong_light lights[4];
    phong_lighting env = env_empty();
    phong_material mat = mat_make(phong_v3(0.5f, 0.5f, 0.5f), white(), 1.0f, 0.4f, 0.6f, 0.0f);
    phong_vec3 c;
    (void)state;
    lights[0] = phong_light_directional(phong_v3(0.0f, 0.0f, 1.0f), white(), 1.0f);
    lights[1] = phong_light_directional(phong_v3(sqrtf(3.0f), 0.0f, 1.0f),
                                        phong_v3(0.0f, 1.0f, 0.0f), 2.0f);
    lights[2] =
        phong_light_directional(phong_v3(0.0f, 0.0f, -1.0f), phong_v3(1.0f, 0.0f, 0.0f), 5.0f);
    lights[3] =
        phong_light_attenuated(phong_v3(0.0f, 0.0f, 4.0f), 2.0f, phong_v3(0.0f, 0.0f, 1.0f), 1.0f);
    env.ambient = phong_v3(0.2f, 0.2f, 0.2f);
    env.lights = lights;
    env.light_count = 4;
    env.eye = phong_v3(0.0f, 0.0f, 1.0f);
    c = phong_shade(&env, &mat, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1.0f));
    assert_vec3_rel(c, 0.34, 0.64, 0.49, REL);
    /* light_count limits the sum: the first two only -> (0.34, 0.64, 0.34) */
    env.light_count = 2;
    c = phong_shade(&env, &mat, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1.0f));
    assert_vec3_rel(c, 0.34, 0.64, 0.34, REL);
}

/* ---- viewer and specular models ----------------------------------------------------------------
 */

/* Specular only, m = 8, light +z so r = +z; p = (1,0,0), n = +z. */
static void test_viewer_local_vs_infinite(void **state) {
    phong_lighting env = env_empty();
    phong_material mat = mat_make(phong_v3(0.5f, 0.5f, 0.5f), white(), 8.0f, 0.0f, 0.0f, 0.4f);
    phong_light light = phong_light_directional(phong_v3(0.0f, 0.0f, 1.0f), white(), 1.0f);
    phong_vec3 p = phong_v3(1.0f, 0.0f, 0.0f), n = phong_v3(0.0f, 0.0f, 1.0f), local, inf;
    (void)state;
    env.lights = &light;
    env.light_count = 1;
    env.view_direction = phong_v3(0.0f, 0.0f, 1.0f);
    /* agree: eye = (1,0,7), eye - p = (0,0,7) -> v = +z = view_direction; r.v = 1 -> 0.4 */
    env.eye = phong_v3(1.0f, 0.0f, 7.0f);
    env.viewer = PHONG_VIEWER_LOCAL;
    local = phong_shade(&env, &mat, p, n);
    env.viewer = PHONG_VIEWER_INFINITE;
    inf = phong_shade(&env, &mat, p, n);
    assert_vec3_rel(local, 0.4, 0.4, 0.4, REL);
    assert_vec3_rel(inf, 0.4, 0.4, 0.4, REL);
    /* differ: eye = (0,0,1), eye - p = (-1,0,1), v = (-1,0,1)/sqrt2, r.v = 1/sqrt2,
     * (1/sqrt2)^8 = 1/16: local 0.4/16 = 0.025; infinite still 0.4 (eye is ignored) */
    env.eye = phong_v3(0.0f, 0.0f, 1.0f);
    env.viewer = PHONG_VIEWER_LOCAL;
    local = phong_shade(&env, &mat, p, n);
    env.viewer = PHONG_VIEWER_INFINITE;
    inf = phong_shade(&env, &mat, p, n);
    assert_vec3_rel(local, 0.025, 0.025, 0.025, 8 * 2.5e-7);
    assert_vec3_rel(inf, 0.4, 0.4, 0.4, REL);
    /* infinite: view_direction need not be unit, and is the same at every point:
     * view (-1,0,1)*3 -> r.v = 1/sqrt2 -> 0.025 at p and at another point */
    env.view_direction = phong_v3(-3.0f, 0.0f, 3.0f);
    assert_vec3_rel(phong_shade(&env, &mat, p, n), 0.025, 0.025, 0.025, 8 * 2.5e-7);
    assert_vec3_rel(phong_shade(&env, &mat, phong_v3(-50.0f, 20.0f, 0.0f), n), 0.025, 0.025, 0.025,
                    8 * 2.5e-7);
}

/* Blinn (n.h)^m versus reflection (r.v)^m. Specular only, n = +z, l = (0.6, 0, 0.8). */
static void test_blinn_vs_reflect(void **state) {
    phong_lighting env = env_empty();
    phong_material mat = mat_make(phong_v3(0.5f, 0.5f, 0.5f), white(), 8.0f, 0.0f, 0.0f, 0.4f);
    phong_light light = phong_light_directional(phong_v3(0.6f, 0.0f, 0.8f), white(), 1.0f);
    phong_vec3 p = phong_v3(0.0f, 0.0f, 0.0f), n = phong_v3(0.0f, 0.0f, 1.0f);
    (void)state;
    env.lights = &light;
    env.light_count = 1;
    /* agree: v = r = (0,0,1.6) - l = (-0.6, 0, 0.8): r.v = 1; h = normalize(l + v) =
     * normalize(0, 0, 1.6) = n, n.h = 1. Both: ks*Cs*Ij = 0.4, for m = 8 and m = 40. */
    env.eye = phong_v3(-6.0f, 0.0f, 8.0f);
    env.specular = PHONG_SPECULAR_REFLECT;
    assert_vec3_rel(phong_shade(&env, &mat, p, n), 0.4, 0.4, 0.4, 8 * 2.5e-7);
    env.specular = PHONG_SPECULAR_BLINN;
    assert_vec3_rel(phong_shade(&env, &mat, p, n), 0.4, 0.4, 0.4, 8 * 2.5e-7);
    mat.m = 40.0f;
    env.specular = PHONG_SPECULAR_REFLECT;
    assert_vec3_rel(phong_shade(&env, &mat, p, n), 0.4, 0.4, 0.4, 40 * 2.5e-7);
    env.specular = PHONG_SPECULAR_BLINN;
    assert_vec3_rel(phong_shade(&env, &mat, p, n), 0.4, 0.4, 0.4, 40 * 2.5e-7);
    /* differ: v = n = +z, m = 8.
     * reflect: r.v = 0.8, 0.8^8 = 0.16777216, *0.4 = 0.067108864
     * blinn: l + v = (0.6, 0, 1.8), |.| = sqrt(3.6), n.h = 1.8/sqrt(3.6) = 3/sqrt10,
     *        (n.h)^8 = (9/10)^4 = 0.6561, *0.4 = 0.26244 */
    mat.m = 8.0f;
    env.eye = phong_v3(0.0f, 0.0f, 5.0f);
    env.specular = PHONG_SPECULAR_REFLECT;
    assert_vec3_rel(phong_shade(&env, &mat, p, n), 0.067108864, 0.067108864, 0.067108864,
                    8 * 2.5e-7);
    env.specular = PHONG_SPECULAR_BLINN;
    assert_vec3_rel(phong_shade(&env, &mat, p, n), 0.26244, 0.26244, 0.26244, 8 * 2.5e-7);
}

/* Two-sided: p = 0, n = +z; the eye and the light are both behind the surface (-z).
 * Full material Cd 0.5, Cs 1, m 8, ka 0.4, kd 0.6, ks 0.4, Ia 0.25: ambient 0.05. */
static void test_two_sided(void **state) {
    phong_lighting env = env_empty();
    phong_material mat = mat_make(phong_v3(0.5f, 0.5f, 0.5f), white(), 8.0f, 0.4f, 0.6f, 0.4f);
    phong_light light = phong_light_directional(phong_v3(0.0f, 0.0f, -1.0f), white(), 1.0f);
    phong_vec3 p = phong_v3(0.0f, 0.0f, 0.0f), n = phong_v3(0.0f, 0.0f, 1.0f);
    (void)state;
    env.ambient = phong_v3(0.25f, 0.25f, 0.25f);
    env.lights = &light;
    env.light_count = 1;
    env.eye = phong_v3(0.0f, 0.0f, -5.0f);
    /* one-sided: n.l = -1 -> ambient only, 0.4*0.5*0.25 = 0.05 */
    env.two_sided = 0;
    assert_vec3_rel(phong_shade(&env, &mat, p, n), 0.05, 0.05, 0.05, REL);
    /* two-sided: n -> -z, n.l = 1, r = -z = v, r.v = 1:
     * 0.05 + kd*Cd + ks*Cs = 0.05 + 0.3 + 0.4 = 0.75 */
    env.two_sided = 1;
    assert_vec3_rel(phong_shade(&env, &mat, p, n), 0.75, 0.75, 0.75, REL);
    /* same as one-sided with the normal reversed by hand */
    env.two_sided = 0;
    assert_vec3_rel(phong_shade(&env, &mat, p, phong_v3(0.0f, 0.0f, -1.0f)), 0.75, 0.75, 0.75, REL);
    /* two-sided, eye behind, light in front (+z): with n reversed n.l = -1 -> ambient only */
    env.two_sided = 1;
    light = phong_light_directional(phong_v3(0.0f, 0.0f, 1.0f), white(), 1.0f);
    assert_vec3_rel(phong_shade(&env, &mat, p, n), 0.05, 0.05, 0.05, REL);
    /* two-sided, eye in front: nothing reversed, front light fully lit: 0.75 */
    env.eye = phong_v3(0.0f, 0.0f, 5.0f);
    assert_vec3_rel(phong_shade(&env, &mat, p, n), 0.75, 0.75, 0.75, REL);
}

/* ---- phong_light_incident, validation, degenerate input ----------------------------------------
 */

static void test_light_incident(void **state) {
    phong_light light;
    phong_vec3 ij, l;
    (void)state;
    /* directional toward (0,3,4): l = (0, 0.6, 0.8), Ij = I c = 3*(1, 0.5, 0.25) */
    light = phong_light_directional(phong_v3(0.0f, 3.0f, 4.0f), phong_v3(1.0f, 0.5f, 0.25f), 3.0f);
    ij = phong_light_incident(&light, phong_v3(10.0f, -20.0f, 30.0f), &l);
    assert_vec3_rel(ij, 3.0, 1.5, 0.75, REL);
    assert_vec3_close(l, 0.0, 0.6, 0.8, 1e-7);
    /* positional at p + (1, 2, 2)*2: D = 6, l = (1, 2, 2)/3, no attenuation: Ij = I c */
    light = phong_light_positional(phong_v3(3.0f, 3.0f, 7.0f), phong_v3(1.0f, 0.5f, 0.25f), 3.0f);
    ij = phong_light_incident(&light, phong_v3(1.0f, -1.0f, 3.0f), &l);
    assert_vec3_rel(ij, 3.0, 1.5, 0.75, REL);
    assert_vec3_close(l, 1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0, 1e-7);
    /* l may be NULL */
    ij = phong_light_incident(&light, phong_v3(1.0f, -1.0f, 3.0f), NULL);
    assert_vec3_rel(ij, 3.0, 1.5, 0.75, REL);
}

/* phong_lighting_validate: PHONG_OK for valid lights of every kind and
 * either viewer; PHONG_ERROR_BAD_LIGHT for a negative EQ 10-11 coefficient,
 * the smallest too, from phong_draw as well, which then leaves the target as
 * it was; PHONG_ERROR_BAD_MATERIAL for a negative exponent;
 * PHONG_ERROR_INVALID_ARGUMENT for NULL or a light array that does not match
 * light_count. NaN and infinity in any field: test_extreme.c,
 * test_non_finite_state_rejected. */
static void test_validate(void **state) {
    phong_light lights[3];
    phong_lighting env = env_empty();
    phong_material mat = phong_material_plastic();
    phong_light bad;
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[3] = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}};
    unsigned idx[3] = {0, 1, 2};
    float rgb[8 * 8 * 3], depth[8 * 8];
    unsigned char rgba8[8 * 8 * 4];
    int k;
    (void)state;
    lights[0] = phong_light_directional(phong_v3(0.0f, 1.0f, 1.0f), white(), 1.0f);
    lights[1] = phong_light_spot(phong_v3(0.0f, 0.0f, 5.0f), phong_v3(0.0f, 0.0f, -1.0f), 4.0f,
                                 white(), 2.0f);
    lights[1].beam |= PHONG_BEAM_CONE;
    lights[1].cone_angle = 0.5f;
    lights[2] = phong_light_attenuated_quadratic(phong_v3(1.0f, 1.0f, 1.0f), 1.0f, 0.1f, 0.01f,
                                                 white(), 1.0f);
    env.ambient = phong_v3(0.2f, 0.2f, 0.2f);
    env.lights = lights;
    env.light_count = 3;
    env.eye = phong_v3(0.0f, 0.0f, 5.0f);
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_OK);
    env.viewer = PHONG_VIEWER_INFINITE;
    env.view_direction = phong_v3(0.0f, 0.0f, 1.0f);
    env.specular = PHONG_SPECULAR_BLINN;
    env.two_sided = 1;
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_OK);

    /* negative c1, c2, c3 (EQ 11) or atten (EQ 10's numerator): -1 and the
     * smallest negative float; the draw refuses them and writes nothing */
    assert_int_equal(
        phong_target_create(&t, 8, 8, PHONG_BUFFER_RGB | PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH),
        PHONG_OK);
    phong_target_clear(&t, phong_v3(0.25f, 0.5f, 0.75f), 0.5f);
    memcpy(rgb, t.rgb, sizeof rgb);
    memcpy(rgba8, t.rgba8, sizeof rgba8);
    memcpy(depth, t.depth, sizeof depth);
    memset(&mesh, 0, sizeof mesh);
    mesh.positions = pos;
    mesh.vertex_count = 3;
    mesh.indices = idx;
    mesh.triangle_count = 1;
    env.lights = &bad;
    env.light_count = 1;
    for (k = 0; k < 6; k++) {
        float neg = k % 2 ? -1.0f : -nextafterf(0.0f, 1.0f);
        bad = phong_light_attenuated_quadratic(phong_v3(0, 0, 1), 1, 1, 1, white(), 1);
        switch (k % 3) {
        case 0:
            bad.c1 = neg;
            break;
        case 1:
            bad.c2 = neg;
            break;
        default:
            bad.c3 = neg;
            break;
        }
        if (k == 4) /* EQ 10's numerator */
            bad = phong_light_attenuated(phong_v3(0, 0, 1), neg, white(), 1.0f);
        if (k == 5) /* c1 + c2 D could be 0 at D = 1: still rejected */
            bad = phong_light_attenuated_quadratic(phong_v3(0, 0, 1), 1, -1, 0, white(), 1);
        assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_ERROR_BAD_LIGHT);
        assert_int_equal(phong_draw(&t, &mesh, &mat, &env, NULL, NULL), PHONG_ERROR_BAD_LIGHT);
        assert_memory_equal(rgb, t.rgb, sizeof rgb);
        assert_memory_equal(rgba8, t.rgba8, sizeof rgba8);
        assert_memory_equal(depth, t.depth, sizeof depth);
    }
    phong_target_destroy(&t);
    /* negative specular exponent */
    env.lights = lights;
    env.light_count = 3;
    mat.m = -1.0f;
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_ERROR_BAD_MATERIAL);
    mat = phong_material_plastic();
    /* light_count > 0 with lights NULL */
    env.lights = NULL;
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_ERROR_INVALID_ARGUMENT);
    /* light_count 0 with lights NULL is fine */
    env.light_count = 0;
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_OK);
    /* negative light_count */
    env.light_count = -1;
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_ERROR_INVALID_ARGUMENT);
    env.light_count = 0;
    /* NULL env, NULL material */
    assert_int_equal(phong_lighting_validate(NULL, &mat), PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_lighting_validate(&env, NULL), PHONG_ERROR_INVALID_ARGUMENT);
}

/* A zero direction (directional) or a zero axis (spot, cone) would make a
 * light add nothing at every point: the validation rejects it as
 * PHONG_ERROR_BAD_LIGHT, also through phong_draw, which then writes nothing.
 * A light with Ij = I c = 0 adds nothing whatever its direction, so a zeroed
 * phong_light stays valid (the manual's promise). */
static void test_validate_zero_direction_and_axis(void **state) {
    phong_light lights[2];
    phong_lighting env = env_empty();
    phong_material mat = phong_material_plastic();
    phong_vec3 zero = phong_v3(0.0f, 0.0f, 0.0f);
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[3] = {{-1, -1, 0}, {1, -1, 0}, {0, 1, 0}};
    unsigned idx[3] = {0, 1, 2};
    int beam;
    (void)state;
    lights[0] = phong_light_directional(phong_v3(0.0f, 0.0f, 1.0f), white(), 1.0f);
    lights[1] = phong_light_positional(phong_v3(0.0f, 0.0f, 5.0f), white(), 1.0f);
    env.lights = lights;
    env.light_count = 2;
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_OK);
    /* a positional light without a beam never reads its axis */
    lights[1].axis = zero;
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_OK);
    for (beam = 1; beam <= 3; beam++) { /* spot, cone, both */
        lights[1].beam = (unsigned)beam;
        assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_ERROR_BAD_LIGHT);
        lights[1].axis = phong_v3(0.0f, 0.0f, -1e-30f); /* tiny is not zero */
        assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_OK);
        lights[1].axis = zero;
    }
    lights[1].beam = 0;
    lights[0].direction = zero;
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_ERROR_BAD_LIGHT);
    lights[0].direction = phong_v3(-0.0f, 0.0f, -0.0f); /* -0 is 0 */
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_ERROR_BAD_LIGHT);
    /* a positional light never reads direction */
    lights[0] = phong_light_positional(phong_v3(1.0f, 0.0f, 0.0f), white(), 1.0f);
    lights[0].direction = zero;
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_OK);
    /* dark lights pass: zeroed, intensity 0, colour 0 */
    memset(&lights[0], 0, sizeof lights[0]);
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_OK);
    lights[0] = phong_light_directional(zero, white(), 0.0f);
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_OK);
    lights[1] = phong_light_spot(phong_v3(0, 0, 5), zero, 4.0f, zero, 1.0f);
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_OK);
    /* the draw refuses it and leaves the target as it was */
    lights[1].color = phong_v3(0.0f, 0.5f, 0.0f);
    assert_int_equal(phong_target_create(&t, 4, 4, PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH),
                     PHONG_OK);
    phong_target_clear(&t, zero, 1.0f);
    memset(&mesh, 0, sizeof mesh);
    mesh.positions = pos;
    mesh.vertex_count = 3;
    mesh.indices = idx;
    mesh.triangle_count = 1;
    assert_int_equal(phong_draw(&t, &mesh, &mat, &env, NULL, NULL), PHONG_ERROR_BAD_LIGHT);
    assert_int_equal(t.rgba8[4 * 5], 0); /* pixel (1, 1), inside the triangle */
    assert_true(t.depth[5] == 1.0f);
    phong_target_destroy(&t);
}

/* phong_lighting_validate_detail names the light and the field of the first
 * failed check; its error is phong_lighting_validate's for every input here. */
static void test_validate_detail(void **state) {
    phong_light lights[3];
    phong_lighting env = env_empty();
    phong_material mat = phong_material_plastic();
    phong_validation d;
    (void)state;
    lights[0] = phong_light_directional(phong_v3(0.0f, 1.0f, 1.0f), white(), 1.0f);
    lights[1] = phong_light_positional(phong_v3(0.0f, 0.0f, 5.0f), white(), 1.0f);
    lights[2] = phong_light_cone(phong_v3(0.0f, 3.0f, 0.0f), phong_v3(0.0f, -1.0f, 0.0f), 0.5f,
                                 white(), 1.0f);
    env.lights = lights;
    env.light_count = 3;
    memset(&d, 0xff, sizeof d);
    assert_int_equal(phong_lighting_validate_detail(&env, &mat, &d), PHONG_OK);
    assert_int_equal(d.error, PHONG_OK);
    assert_int_equal(d.light, -1);
    assert_null(d.field);
    assert_null(d.rule);
    assert_int_equal(phong_lighting_validate_detail(&env, &mat, NULL), PHONG_OK);

    /* a cone of 30 meant as degrees */
    lights[2].cone_angle = 30.0f;
    assert_int_equal(phong_lighting_validate_detail(&env, &mat, &d), PHONG_ERROR_BAD_LIGHT);
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_ERROR_BAD_LIGHT);
    assert_int_equal(d.error, PHONG_ERROR_BAD_LIGHT);
    assert_int_equal(d.light, 2);
    assert_string_equal(d.field, "light.cone_angle");
    assert_string_equal(d.rule, "in [0, pi] (radians)");
    assert_int_equal(phong_lighting_validate_detail(&env, &mat, NULL), PHONG_ERROR_BAD_LIGHT);
    lights[2].cone_angle = 0.5f;

    lights[0].direction = phong_v3(0.0f, 0.0f, 0.0f);
    assert_int_equal(phong_lighting_validate_detail(&env, &mat, &d), PHONG_ERROR_BAD_LIGHT);
    assert_int_equal(d.light, 0);
    assert_string_equal(d.field, "light.direction");
    lights[0].direction = phong_v3(0.0f, 1.0f, 1.0f);

    lights[2].axis = phong_v3(0.0f, 0.0f, 0.0f);
    assert_int_equal(phong_lighting_validate_detail(&env, &mat, &d), PHONG_ERROR_BAD_LIGHT);
    assert_int_equal(d.light, 2);
    assert_string_equal(d.field, "light.axis");
    lights[2].axis = phong_v3(0.0f, -1.0f, 0.0f);

    lights[1].c2 = NAN; /* non-finite before out of range, as validate orders them */
    lights[1].intensity = -1.0f;
    assert_int_equal(phong_lighting_validate_detail(&env, &mat, &d), PHONG_ERROR_NON_FINITE);
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_ERROR_NON_FINITE);
    assert_int_equal(d.light, 1);
    assert_string_equal(d.field, "light.c2");
    assert_string_equal(d.rule, "finite");
    lights[1].c2 = 0.0f;
    assert_int_equal(phong_lighting_validate_detail(&env, &mat, &d), PHONG_ERROR_BAD_LIGHT);
    assert_string_equal(d.field, "light.intensity");
    assert_string_equal(d.rule, "in [0, 1e6]");
    lights[1].intensity = 1.0f;
    lights[1].attenuation = (phong_attenuation)7;
    assert_int_equal(phong_lighting_validate_detail(&env, &mat, &d), PHONG_ERROR_BAD_LIGHT);
    assert_string_equal(d.field, "light.attenuation");
    lights[1].attenuation = PHONG_ATTEN_NONE;

    /* not a light: index -1 */
    mat.m = -2.0f;
    assert_int_equal(phong_lighting_validate_detail(&env, &mat, &d), PHONG_ERROR_BAD_MATERIAL);
    assert_int_equal(d.light, -1);
    assert_string_equal(d.field, "material.m");
    mat.m = 40.0f;
    env.ambient.y = INFINITY;
    assert_int_equal(phong_lighting_validate_detail(&env, &mat, &d), PHONG_ERROR_NON_FINITE);
    assert_int_equal(d.light, -1);
    assert_string_equal(d.field, "lighting.ambient");
    env.ambient.y = 0.0f;
    env.light_count = -1;
    assert_int_equal(phong_lighting_validate_detail(&env, &mat, &d), PHONG_ERROR_INVALID_ARGUMENT);
    assert_string_equal(d.field, "lighting.light_count");
    assert_int_equal(phong_lighting_validate_detail(NULL, &mat, &d), PHONG_ERROR_INVALID_ARGUMENT);
    assert_string_equal(d.field, "lighting");
    assert_int_equal(phong_lighting_validate_detail(&env, NULL, &d), PHONG_ERROR_INVALID_ARGUMENT);
    assert_string_equal(d.field, "material");
}

/* ---- vector helpers ----------------------------------------------------------------------------
 */

static void test_normalize_length(void **state) {
    (void)state;
    /* zero -> zero (not NaN) */
    assert_vec3_exact(phong_normalize(phong_v3(0.0f, 0.0f, 0.0f)), 0.0, 0.0, 0.0);
    /* non-finite -> zero (documented) */
    assert_vec3_exact(phong_normalize(phong_v3(INFINITY, 0.0f, 0.0f)), 0.0, 0.0, 0.0);
    /* (1, 2, 2) * s has length 3 s: unit (1/3, 2/3, 2/3), whatever s */
    assert_vec3_close(phong_normalize(phong_v3(1.0f, 2.0f, 2.0f)), 1.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0,
                      1e-7);
    assert_vec3_close(phong_normalize(phong_v3(1e-30f, 2e-30f, 2e-30f)), 1.0 / 3.0, 2.0 / 3.0,
                      2.0 / 3.0, 1e-7); /* squares 1e-60 underflow float */
    assert_vec3_close(phong_normalize(phong_v3(1e30f, -2e30f, 2e30f)), 1.0 / 3.0, -2.0 / 3.0,
                      2.0 / 3.0, 1e-7); /* squares 1e60 overflow float */
    assert_vec3_close(phong_normalize(phong_v3(0.0f, 0.0f, -1e-30f)), 0.0, 0.0, -1.0, 1e-7);
    assert_vec3_close(phong_normalize(phong_v3(0.0f, 1e30f, 0.0f)), 0.0, 1.0, 0.0, 1e-7);
    /* FLT_MAX components: |v| = sqrt2 FLT_MAX is not a float, v/|v| is */
    assert_vec3_close(phong_normalize(phong_v3(FLT_MAX, FLT_MAX, 0.0f)), 0.70710678118,
                      0.70710678118, 0.0, 1e-7);
    /* lengths: 3-4-5 triangles at both ends of the range, relative 1e-6 */
    assert_rel(phong_length(phong_v3(3e30f, 4e30f, 0.0f)), 5e30, REL);
    assert_rel(phong_length(phong_v3(3e-30f, 4e-30f, 0.0f)), 5e-30, REL);
    assert_rel(phong_length(phong_v3(0.0f, -3.0f, 4.0f)), 5.0, REL);
    assert_rel(phong_length(phong_v3(2e-30f, -1e-30f, 2e-30f)), 3e-30, REL);
    assert_rel(phong_length(phong_v3(0.0f, 0.0f, -FLT_MAX)), (double)FLT_MAX, REL);
    assert_true(phong_length(phong_v3(0.0f, 0.0f, 0.0f)) == 0.0f);
}

/* Denormal (subnormal) components are finite, non-zero vectors: a unit result, no NaN.
 * 3*2^-140 and 4*2^-140 are exact subnormal floats; their length is 5*2^-140 exactly. */
static void test_normalize_denormal(void **state) {
    phong_lighting env = env_empty();
    phong_material mat = mat_make(phong_v3(0.5f, 0.5f, 0.5f), white(), 8.0f, 0.4f, 0.6f, 0.4f);
    phong_light light = phong_light_directional(phong_v3(0.0f, 0.0f, 1.0f), white(), 1.0f);
    (void)state;
    assert_rel(phong_length(phong_v3(ldexpf(3.0f, -140), ldexpf(4.0f, -140), 0.0f)),
               ldexp(5.0, -140), REL);
    assert_vec3_close(phong_normalize(phong_v3(ldexpf(3.0f, -140), ldexpf(4.0f, -140), 0.0f)), 0.6,
                      0.8, 0.0, 1e-7);
    assert_vec3_close(phong_normalize(phong_v3(0.0f, 1e-40f, 0.0f)), 0.0, 1.0, 0.0, 1e-7);
    /* phong_light_incident: a positional light a subnormal distance 1e-40 from p along +x is not
     * at p (D = 1e-40 > 0), so l is the unit (1, 0, 0) and Ij = I c = (1, 1, 1) */
    {
        phong_light pl = phong_light_positional(phong_v3(1e-40f, 0.0f, 0.0f), white(), 1.0f);
        phong_vec3 l = phong_v3(0.0f, 0.0f, 0.0f);
        assert_vec3_rel(phong_light_incident(&pl, phong_v3(0.0f, 0.0f, 0.0f), &l), 1.0, 1.0, 1.0,
                        REL);
        assert_vec3_close(l, 1.0, 0.0, 0.0, 1e-7);
    }
    /* phong_shade with a subnormal normal: finite and non-negative (ambient only, as for a zero
     * normal, or lit as by +z: 0.3 + 0.4 = 0.7 -- both defensible; NaN is not) */
    env.lights = &light;
    env.light_count = 1;
    env.eye = phong_v3(0.0f, 0.0f, 5.0f);
    {
        phong_vec3 c =
            phong_shade(&env, &mat, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1e-40f));
        assert_true(vec3_finite(c));
        assert_true(c.x >= 0.0f && c.y >= 0.0f && c.z >= 0.0f);
    }
}

/* Documented: "the zero vector when v is zero or not finite (never NaN)", NaN in any one
 * component included (not only all three). */
static void test_normalize_nan(void **state) {
    (void)state;
    assert_vec3_exact(phong_normalize(phong_v3(NAN, NAN, NAN)), 0.0, 0.0, 0.0);
    assert_vec3_exact(phong_normalize(phong_v3(NAN, 1.0f, 0.0f)), 0.0, 0.0, 0.0);
    assert_vec3_exact(phong_normalize(phong_v3(0.0f, 2.0f, NAN)), 0.0, 0.0, 0.0);
    assert_vec3_exact(phong_normalize(phong_v3(1.0f, NAN, 1e30f)), 0.0, 0.0, 0.0);
}

/* ---- material presets and light constructors ------------------------------------------------- */

#define assert_float_eq(got, want) assert_true((got) == (want))

#define assert_vec3_eq(got, wx, wy, wz) \
    do {                                \
        phong_vec3 ge_ = (got);         \
        assert_float_eq(ge_.x, (wx));   \
        assert_float_eq(ge_.y, (wy));   \
        assert_float_eq(ge_.z, (wz));   \
    } while (0)

/* The course's common coefficients. */
static void assert_common_coefficients(phong_material m) {
    assert_float_eq(m.ka, 0.4f);
    assert_float_eq(m.kd, 0.6f);
    assert_float_eq(m.ks, 0.4f);
}

/* Table 1: copper Cd (0.2, 0.05, 0.03), m 8, Cs (0.6, 0.5, 0.1). */
static void test_preset_copper(void **state) {
    phong_material m = phong_material_copper();
    (void)state;
    assert_vec3_eq(m.cd, 0.2f, 0.05f, 0.03f);
    assert_float_eq(m.m, 8.0f);
    assert_vec3_eq(m.cs, 0.6f, 0.5f, 0.1f);
    assert_common_coefficients(m);
}

/* Table 1: plastic Cd (0.6, 0.05, 0.05), m 40, Cs (1, 1, 1). */
static void test_preset_plastic(void **state) {
    phong_material m = phong_material_plastic();
    (void)state;
    assert_vec3_eq(m.cd, 0.6f, 0.05f, 0.05f);
    assert_float_eq(m.m, 40.0f);
    assert_vec3_eq(m.cs, 1.0f, 1.0f, 1.0f);
    assert_common_coefficients(m);
}

/* Table 1: pottery Cd (0.5, 0.15, 0.05), m 1, Cs (0.3, 0.1, 0.1). */
static void test_preset_pottery(void **state) {
    phong_material m = phong_material_pottery();
    (void)state;
    assert_vec3_eq(m.cd, 0.5f, 0.15f, 0.05f);
    assert_float_eq(m.m, 1.0f);
    assert_vec3_eq(m.cs, 0.3f, 0.1f, 0.1f);
    assert_common_coefficients(m);
}

/* phong_material_make keeps Cd, Cs, m and sets ka 0.4, kd 0.6, ks 0.4. */
static void test_material_make_defaults(void **state) {
    phong_material m =
        phong_material_make(phong_v3(0.1f, 0.2f, 0.3f), phong_v3(0.7f, 0.8f, 0.9f), 12.5f);
    (void)state;
    assert_vec3_eq(m.cd, 0.1f, 0.2f, 0.3f);
    assert_vec3_eq(m.cs, 0.7f, 0.8f, 0.9f);
    assert_float_eq(m.m, 12.5f);
    assert_common_coefficients(m);
    assert_float_eq(PHONG_KA_DEFAULT, 0.4f);
    assert_float_eq(PHONG_KD_DEFAULT, 0.6f);
    assert_float_eq(PHONG_KS_DEFAULT, 0.4f);
}

/* A preset in use: plastic, one white directional light along n, eye along n, Ia = 0.5.
 * red: ka Cd Ia + kd Cd + ks Cs = 0.4*0.6*0.5 + 0.6*0.6 + 0.4*1 = 0.12 + 0.36 + 0.4 = 0.88
 * green/blue: 0.4*0.05*0.5 + 0.6*0.05 + 0.4 = 0.01 + 0.03 + 0.4 = 0.44 */
static void test_preset_shades(void **state) {
    phong_material m = phong_material_plastic();
    phong_light light =
        phong_light_directional(phong_v3(0.0f, 0.0f, 1.0f), phong_v3(1.0f, 1.0f, 1.0f), 1.0f);
    phong_lighting env;
    (void)state;
    memset(&env, 0, sizeof env);
    env.ambient = phong_v3(0.5f, 0.5f, 0.5f);
    env.lights = &light;
    env.light_count = 1;
    env.eye = phong_v3(0.0f, 0.0f, 4.0f);
    assert_vec3_close(phong_shade(&env, &m, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1.0f)),
                      0.88, 0.44, 0.44, 1e-6);
}

/* Zero-initialised material is black; zero-initialised light adds nothing. */
static void test_zero_initialised(void **state) {
    phong_material black;
    phong_material pottery = phong_material_pottery();
    phong_light zero;
    phong_lighting env;
    (void)state;
    memset(&black, 0, sizeof black);
    memset(&zero, 0, sizeof zero);
    memset(&env, 0, sizeof env);
    assert_int_equal(zero.type, PHONG_LIGHT_DIRECTIONAL);
    env.ambient = phong_v3(0.5f, 0.5f, 0.5f);
    env.lights = &zero;
    env.light_count = 1;
    env.eye = phong_v3(0.0f, 0.0f, 4.0f);
    assert_int_equal(phong_lighting_validate(&env, &black), PHONG_OK);
    assert_vec3_eq(
        phong_shade(&env, &black, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1.0f)), 0.0f,
        0.0f, 0.0f);
    /* pottery under the zero light: ambient only, ka Cd Ia = 0.4*(0.5, 0.15, 0.05)*0.5 =
     * (0.1, 0.03, 0.01) */
    assert_vec3_close(
        phong_shade(&env, &pottery, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1.0f)), 0.1,
        0.03, 0.01, 1e-7);
}

/* The stored direction of a directional light must be the given one up to a positive
 * scale (it need not be unit, so it may or may not be normalised). */
static void assert_same_direction(phong_vec3 got, phong_vec3 want) {
    phong_vec3 c = phong_cross(got, want);
    double scale = sqrt((double)phong_dot(got, got) * (double)phong_dot(want, want));
    assert_true(phong_dot(got, want) > 0.0f);
    assert_close(c.x, 0.0, 1e-6 * scale);
    assert_close(c.y, 0.0, 1e-6 * scale);
    assert_close(c.z, 0.0, 1e-6 * scale);
}

static void assert_no_beam_no_attenuation(phong_light l) {
    assert_int_equal(l.beam, 0);
    assert_int_equal(l.attenuation, PHONG_ATTEN_NONE);
}

static void test_light_directional_fields(void **state) {
    phong_light l =
        phong_light_directional(phong_v3(0.0f, 3.0f, 4.0f), phong_v3(0.25f, 0.5f, 0.75f), 2.5f);
    (void)state;
    assert_int_equal(l.type, PHONG_LIGHT_DIRECTIONAL);
    assert_same_direction(l.direction, phong_v3(0.0f, 3.0f, 4.0f));
    assert_vec3_eq(l.color, 0.25f, 0.5f, 0.75f);
    assert_float_eq(l.intensity, 2.5f);
    assert_no_beam_no_attenuation(l);
}

static void test_light_positional_fields(void **state) {
    phong_light l =
        phong_light_positional(phong_v3(1.0f, -2.0f, 3.5f), phong_v3(0.25f, 0.5f, 0.75f), 2.5f);
    (void)state;
    assert_int_equal(l.type, PHONG_LIGHT_POSITIONAL);
    assert_vec3_eq(l.position, 1.0f, -2.0f, 3.5f);
    assert_vec3_eq(l.color, 0.25f, 0.5f, 0.75f);
    assert_float_eq(l.intensity, 2.5f);
    assert_no_beam_no_attenuation(l);
}

static void test_light_spot_fields(void **state) {
    phong_light l = phong_light_spot(phong_v3(1.0f, -2.0f, 3.5f), phong_v3(0.0f, 0.0f, -2.0f), 7.0f,
                                     phong_v3(0.25f, 0.5f, 0.75f), 2.5f);
    (void)state;
    assert_int_equal(l.type, PHONG_LIGHT_POSITIONAL);
    assert_int_equal(l.beam, PHONG_BEAM_SPOT);
    assert_same_direction(l.axis, phong_v3(0.0f, 0.0f, -2.0f));
    assert_float_eq(l.spot_exponent, 7.0f);
    assert_vec3_eq(l.position, 1.0f, -2.0f, 3.5f);
    assert_vec3_eq(l.color, 0.25f, 0.5f, 0.75f);
    assert_float_eq(l.intensity, 2.5f);
    assert_int_equal(l.attenuation, PHONG_ATTEN_NONE);
}

static void test_light_cone_fields(void **state) {
    phong_light l = phong_light_cone(phong_v3(1.0f, -2.0f, 3.5f), phong_v3(1.0f, 0.0f, 0.0f), 0.3f,
                                     phong_v3(0.25f, 0.5f, 0.75f), 2.5f);
    (void)state;
    assert_int_equal(l.type, PHONG_LIGHT_POSITIONAL);
    assert_int_equal(l.beam, PHONG_BEAM_CONE);
    assert_same_direction(l.axis, phong_v3(1.0f, 0.0f, 0.0f));
    assert_float_eq(l.cone_angle, 0.3f);
    assert_vec3_eq(l.position, 1.0f, -2.0f, 3.5f);
    assert_vec3_eq(l.color, 0.25f, 0.5f, 0.75f);
    assert_float_eq(l.intensity, 2.5f);
    assert_int_equal(l.attenuation, PHONG_ATTEN_NONE);
}

static void test_light_attenuated_fields(void **state) {
    phong_light l = phong_light_attenuated(phong_v3(1.0f, -2.0f, 3.5f), 4.5f,
                                           phong_v3(0.25f, 0.5f, 0.75f), 2.5f);
    (void)state;
    assert_int_equal(l.type, PHONG_LIGHT_POSITIONAL);
    assert_int_equal(l.attenuation, PHONG_ATTEN_INVERSE);
    assert_float_eq(l.atten, 4.5f);
    assert_int_equal(l.beam, 0);
    assert_vec3_eq(l.position, 1.0f, -2.0f, 3.5f);
    assert_vec3_eq(l.color, 0.25f, 0.5f, 0.75f);
    assert_float_eq(l.intensity, 2.5f);
}

static void test_light_attenuated_quadratic_fields(void **state) {
    phong_light l = phong_light_attenuated_quadratic(phong_v3(1.0f, -2.0f, 3.5f), 1.0f, 0.125f,
                                                     0.0625f, phong_v3(0.25f, 0.5f, 0.75f), 2.5f);
    (void)state;
    assert_int_equal(l.type, PHONG_LIGHT_POSITIONAL);
    assert_int_equal(l.attenuation, PHONG_ATTEN_QUADRATIC);
    assert_float_eq(l.c1, 1.0f);
    assert_float_eq(l.c2, 0.125f);
    assert_float_eq(l.c3, 0.0625f);
    assert_int_equal(l.beam, 0);
    assert_vec3_eq(l.position, 1.0f, -2.0f, 3.5f);
    assert_vec3_eq(l.color, 0.25f, 0.5f, 0.75f);
    assert_float_eq(l.intensity, 2.5f);
}

/* Every constructor yields a light that validates. */
static void test_constructed_lights_validate(void **state) {
    phong_light lights[6];
    phong_lighting env;
    phong_material m = phong_material_copper();
    (void)state;
    memset(&env, 0, sizeof env);
    lights[0] =
        phong_light_directional(phong_v3(0.0f, 3.0f, 4.0f), phong_v3(1.0f, 1.0f, 1.0f), 1.0f);
    lights[1] =
        phong_light_positional(phong_v3(0.0f, 3.0f, 4.0f), phong_v3(1.0f, 1.0f, 1.0f), 1.0f);
    lights[2] = phong_light_spot(phong_v3(0.0f, 3.0f, 4.0f), phong_v3(0.0f, 0.0f, -1.0f), 2.0f,
                                 phong_v3(1.0f, 1.0f, 1.0f), 1.0f);
    lights[3] = phong_light_cone(phong_v3(0.0f, 3.0f, 4.0f), phong_v3(0.0f, 0.0f, -1.0f), 0.5f,
                                 phong_v3(1.0f, 1.0f, 1.0f), 1.0f);
    lights[4] =
        phong_light_attenuated(phong_v3(0.0f, 3.0f, 4.0f), 2.0f, phong_v3(1.0f, 1.0f, 1.0f), 1.0f);
    lights[5] = phong_light_attenuated_quadratic(phong_v3(0.0f, 3.0f, 4.0f), 1.0f, 0.5f, 0.25f,
                                                 phong_v3(1.0f, 1.0f, 1.0f), 1.0f);
    env.lights = lights;
    env.light_count = 6;
    assert_int_equal(phong_lighting_validate(&env, &m), PHONG_OK);
}

/* ---- phong_shade_terms ----------------------------------------------------------------------- */

/* The float rounding of a few products of exact inputs (unit vectors made by
 * phong_normalize are within a few ulps of 0.6, 0.8). */
#define TOL 1e-6

static phong_material mat_exact(void) {
    return mat_make(phong_v3(0.5f, 0.25f, 1.0f), phong_v3(1.0f, 0.5f, 0.25f), 2.0f, 0.5f, 0.5f,
                    0.5f);
}

/* The eye on +z, the surface z = 0 facing it at the origin: v = (0, 0, 1).
 * lights is not const: the tests fill them after making the environment, and
 * GCC warns about an array not yet written passed as a pointer to const. */
static phong_lighting env_exact(phong_light *lights, int count) {
    phong_lighting env = phong_lighting_defaults();
    env.ambient = phong_v3(0.5f, 0.5f, 0.5f);
    env.lights = lights;
    env.light_count = count;
    env.eye = phong_v3(0.0f, 0.0f, 5.0f);
    return env;
}

/* Directional light toward (0, 3, 4): l = (0, .6, .8), n.l = .8,
 * r = 2 n (n.l) - l = (0, -.6, .8), r.v = .8, (r.v)^2 = .64, Ij = .5.
 * ambient = ka Cd Ia = .25 Cd; diffuse = kd Cd Ij n.l = .2 Cd;
 * specular = ks Cs Ij .64 = .16 Cs. */
static void test_terms_directional_by_hand(void **state) {
    phong_light L = phong_light_directional(phong_v3(0, 3, 4), phong_v3(1, 1, 1), 0.5f);
    phong_lighting env = env_exact(&L, 1);
    phong_material mat = mat_exact();
    phong_terms t;
    phong_light_terms lt;
    phong_vec3 c;
    (void)state;
    c = phong_shade_terms(&env, &mat, phong_v3(0, 0, 0), phong_v3(0, 0, 2), &t, &lt, 1);
    assert_int_equal(t.light_count, 1);
    assert_vec3_close(t.n, 0, 0, 1, 0);
    assert_vec3_close(t.v, 0, 0, 1, 0);
    assert_vec3_close(t.ambient, 0.125, 0.0625, 0.25, TOL);
    assert_vec3_close(lt.l, 0, 0.6, 0.8, TOL);
    assert_close(lt.distance, 0, 0);
    assert_close(lt.beam, 1, 0);
    assert_close(lt.attenuation, 1, 0);
    assert_vec3_close(lt.incident, 0.5, 0.5, 0.5, 0);
    assert_close(lt.nl, 0.8, TOL);
    assert_close(lt.rv, 0.8, TOL);
    assert_close(lt.spec, 0.64, TOL);
    assert_vec3_close(lt.diffuse, 0.1, 0.05, 0.2, TOL);
    assert_vec3_close(lt.specular, 0.16, 0.08, 0.04, TOL);
    assert_vec3_close(lt.sum, 0.26, 0.13, 0.24, TOL);
    assert_vec3_close(c, 0.385, 0.1925, 0.49, TOL);
    assert_true(!memcmp(&c, &t.color, sizeof c));
}

/* Blinn: h = normalize(l + v) = (0, .6, 1.8) / sqrt(3.6), n.h = 1.8 / sqrt(3.6),
 * (n.h)^2 = 3.24 / 3.6 = .9; specular = ks Cs Ij .9 = .225 Cs. */
static void test_terms_blinn_by_hand(void **state) {
    phong_light L = phong_light_directional(phong_v3(0, 3, 4), phong_v3(1, 1, 1), 0.5f);
    phong_lighting env = env_exact(&L, 1);
    phong_material mat = mat_exact();
    phong_light_terms lt;
    (void)state;
    env.specular = PHONG_SPECULAR_BLINN;
    phong_shade_terms(&env, &mat, phong_v3(0, 0, 0), phong_v3(0, 0, 1), NULL, &lt, 1);
    assert_close(lt.rv, 1.8 / sqrt(3.6), TOL);
    assert_close(lt.spec, 0.9, TOL);
    assert_vec3_close(lt.specular, 0.225, 0.1125, 0.05625, TOL);
}

/* A light at (0, 3, 4), D = 5 from the origin, axis (0, 0, -1): the ray to
 * the point is (0, -.6, -.8), cos a = .8. Spot 2 gives .64; a cone of 45
 * degrees (a = 36.87) keeps it; EQ 10 with atten 2 gives 2 / 5 = .4:
 * Ij = .64 * .4 = .256. The same light with a cone of 30 degrees delivers 0. */
static void test_terms_spot_cone_attenuation_by_hand(void **state) {
    phong_light L[2];
    phong_lighting env = env_exact(L, 2);
    phong_material mat = mat_exact();
    phong_light_terms lt[2];
    phong_terms t;
    (void)state;
    L[0] = phong_light_spot(phong_v3(0, 3, 4), phong_v3(0, 0, -1), 2.0f, phong_v3(1, 1, 1), 1.0f);
    L[0].beam |= PHONG_BEAM_CONE;
    L[0].cone_angle = 0.78539816f;
    L[0].attenuation = PHONG_ATTEN_INVERSE;
    L[0].atten = 2.0f;
    L[1] = L[0];
    L[1].cone_angle = 0.52359878f;
    phong_shade_terms(&env, &mat, phong_v3(0, 0, 0), phong_v3(0, 0, 1), &t, lt, 2);
    assert_int_equal(t.light_count, 2);
    assert_close(lt[0].distance, 5, TOL);
    assert_close(lt[0].beam, 0.64, TOL);
    assert_close(lt[0].attenuation, 0.4, TOL);
    assert_vec3_close(lt[0].incident, 0.256, 0.256, 0.256, TOL);
    assert_close(lt[0].nl, 0.8, TOL);
    assert_vec3_close(lt[0].diffuse, 0.0512, 0.0256, 0.1024, TOL); /* .5 Cd .256 .8 */
    /* outside the cone: nothing arrives, the direction is still known */
    assert_close(lt[1].beam, 0, 0);
    assert_vec3_close(lt[1].incident, 0, 0, 0, 0);
    assert_vec3_close(lt[1].l, 0, 0.6, 0.8, TOL);
    assert_vec3_close(lt[1].sum, 0, 0, 0, 0);
}

/* EQ 11 with 1, .5, .25 at D = 2: 1 / (1 + 1 + 1) = 1/3. */
static void test_terms_quadratic_attenuation_by_hand(void **state) {
    phong_light L = phong_light_attenuated_quadratic(phong_v3(0, 0, 2), 1.0f, 0.5f, 0.25f,
                                                     phong_v3(1, 1, 1), 1.0f);
    phong_lighting env = env_exact(&L, 1);
    phong_material mat = mat_exact();
    phong_light_terms lt;
    (void)state;
    phong_shade_terms(&env, &mat, phong_v3(0, 0, 0), phong_v3(0, 0, 1), NULL, &lt, 1);
    assert_close(lt.distance, 2, 0);
    assert_close(lt.beam, 1, 0);
    assert_close(lt.attenuation, 1.0 / 3.0, TOL);
    assert_close(lt.nl, 1, 0);
}

/* A light below the surface arrives (Ij > 0) but adds nothing: n.l < 0, no
 * diffuse and no highlight (EQ 1-5's rule for the unlit side). */
static void test_terms_unlit_side_adds_nothing(void **state) {
    phong_light L = phong_light_directional(phong_v3(0, 3, -4), phong_v3(1, 1, 1), 0.5f);
    phong_lighting env = env_exact(&L, 1);
    phong_material mat = mat_exact();
    phong_light_terms lt;
    phong_terms t;
    (void)state;
    phong_shade_terms(&env, &mat, phong_v3(0, 0, 0), phong_v3(0, 0, 1), &t, &lt, 1);
    assert_vec3_close(lt.incident, 0.5, 0.5, 0.5, 0);
    assert_close(lt.nl, -0.8, TOL);
    assert_close(lt.spec, 0, 0);
    assert_vec3_close(lt.diffuse, 0, 0, 0, 0);
    assert_vec3_close(lt.specular, 0, 0, 0, 0);
    assert_true(!memcmp(&t.color, &t.ambient, sizeof t.color));
}

/* Two-sided: the normal as lit is reversed where n.v < 0, and the terms use it. */
static void test_terms_two_sided_reports_the_normal_used(void **state) {
    phong_light L = phong_light_directional(phong_v3(0, 3, 4), phong_v3(1, 1, 1), 0.5f);
    phong_lighting env = env_exact(&L, 1);
    phong_material mat = mat_exact();
    phong_light_terms lt;
    phong_terms t;
    (void)state;
    env.two_sided = 1;
    phong_shade_terms(&env, &mat, phong_v3(0, 0, 0), phong_v3(0, 0, -3), &t, &lt, 1);
    assert_vec3_close(t.n, 0, 0, 1, 0);
    assert_close(lt.nl, 0.8, TOL);
}

/* Fewer slots than lights: the slots hold the first lights, the colour all. */
static void test_terms_capacity_and_null(void **state) {
    phong_light L[2];
    phong_lighting env = env_exact(L, 2);
    phong_material mat = mat_exact();
    phong_light_terms lt[1];
    phong_terms t;
    phong_vec3 c, whole;
    (void)state;
    L[0] = phong_light_directional(phong_v3(0, 3, 4), phong_v3(1, 1, 1), 0.5f);
    L[1] = phong_light_directional(phong_v3(4, 0, 3), phong_v3(1, 0, 0), 0.5f);
    whole = phong_shade(&env, &mat, phong_v3(0, 0, 0), phong_v3(0, 0, 1));
    c = phong_shade_terms(&env, &mat, phong_v3(0, 0, 0), phong_v3(0, 0, 1), &t, lt, 1);
    assert_int_equal(t.light_count, 1);
    assert_true(!memcmp(&c, &whole, sizeof c));
    assert_close(lt[0].nl, 0.8, TOL);
    c = phong_shade_terms(&env, &mat, phong_v3(0, 0, 0), phong_v3(0, 0, 1), NULL, NULL, 5);
    assert_true(!memcmp(&c, &whole, sizeof c));
    /* invalid input: black, as phong_shade, and the terms zeroed */
    memset(&t, 0x55, sizeof t);
    c = phong_shade_terms(NULL, &mat, phong_v3(0, 0, 0), phong_v3(0, 0, 1), &t, lt, 1);
    assert_vec3_close(c, 0, 0, 0, 0);
    assert_int_equal(t.light_count, 0);
    assert_vec3_close(t.color, 0, 0, 0, 0);
    assert_vec3_close(t.ambient, 0, 0, 0, 0);
    /* a negative light count is invalid too: black, no count of -1 */
    env.light_count = -1;
    memset(&t, 0x55, sizeof t);
    c = phong_shade_terms(&env, &mat, phong_v3(0, 0, 0), phong_v3(0, 0, 1), &t, lt, 1);
    assert_vec3_close(c, 0, 0, 0, 0);
    assert_int_equal(t.light_count, 0);
    c = phong_shade(&env, &mat, phong_v3(0, 0, 0), phong_v3(0, 0, 1));
    assert_vec3_close(c, 0, 0, 0, 0);
}

/* ---- the sweep: the same bits as phong_shade -------------------------------- */

static unsigned long rng_state = 12345u;

static float rnd(void) { /* [0, 1) from a 32-bit LCG */
    rng_state = (rng_state * 1664525u + 1013904223u) & 0xffffffffu;
    return (float)(rng_state >> 8) / 16777216.0f;
}

static float rnd_range(float a, float b) {
    return a + (b - a) * rnd();
}

static phong_vec3 rnd_vec(float a, float b) {
    float x = rnd_range(a, b), y = rnd_range(a, b);
    return phong_v3(x, y, rnd_range(a, b));
}

static phong_light rnd_light(void) {
    phong_light L;
    int kind = (int)(rnd() * 3.0f);
    if (kind == 0)
        return phong_light_directional(rnd_vec(-1, 1), rnd_vec(0, 1), rnd_range(0, 2));
    L = phong_light_positional(rnd_vec(-4, 4), rnd_vec(0, 1), rnd_range(0, 2));
    if (kind == 2) {
        L.axis = phong_sub(phong_v3(0, 0, 0), L.position);
        L.beam = (unsigned)(1 + (int)(rnd() * 3.0f)); /* spot, cone or both */
        L.spot_exponent = rnd() < 0.5f ? (float)(int)rnd_range(0, 30) : rnd_range(0, 200);
        L.cone_angle = rnd_range(0.1f, 1.5f);
    }
    L.attenuation = (phong_attenuation)(int)(rnd() * 3.0f);
    L.atten = rnd_range(0, 4);
    L.c1 = rnd_range(0, 1);
    L.c2 = rnd_range(0, 1);
    L.c3 = rnd_range(0, 1);
    return L;
}

/* 20000 points of random scenes (every light type and composition, both
 * specular models and viewers, two-sided or not, exponents across every path
 * of the power): the colour is phong_shade's, bit for bit; the ambient term
 * and the lights' sums added in order are that colour bit for bit too (as
 * phong_shade adds them); each light's diffuse + specular is its sum up to
 * the rounding of the three products (a few float epsilons of the terms). */
static void test_terms_sweep_matches_phong_shade_bits(void **state) {
    static const float ms[] = {0.0f, 1.0f, 8.0f, 40.0f, 12.5f, 64.0f, 100.0f, 1e5f};
    phong_light L[4];
    phong_light_terms lt[4];
    phong_terms t;
    int i, j;
    (void)state;
    for (i = 0; i < 20000; i++) {
        phong_lighting env = phong_lighting_defaults();
        phong_material mat = phong_material_make(rnd_vec(0, 1), rnd_vec(0, 1), ms[i % 8]);
        phong_vec3 p = rnd_vec(-1, 1), n = rnd_vec(-1, 1), c, want, acc;
        int count = 1 + (int)(rnd() * 4.0f);
        for (j = 0; j < count; j++)
            L[j] = rnd_light();
        env.ambient = rnd_vec(0, 0.3f);
        env.lights = L;
        env.light_count = count;
        env.eye = rnd_vec(-6, 6);
        env.view_direction = rnd_vec(-1, 1);
        env.viewer = (phong_viewer)(i & 1);
        env.specular = (phong_specular)((i >> 1) & 1);
        env.two_sided = (i >> 2) & 1;
        assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_OK);
        want = phong_shade(&env, &mat, p, n);
        c = phong_shade_terms(&env, &mat, p, n, &t, lt, 4);
        assert_true(!memcmp(&c, &want, sizeof c));
        assert_true(!memcmp(&t.color, &want, sizeof c));
        assert_int_equal(t.light_count, count);
        acc = phong_v3(0.0f, 0.0f, 0.0f); /* the lights' sums from zero, then the ambient */
        for (j = 0; j < count; j++) {
            phong_vec3 ds = phong_add(lt[j].diffuse, lt[j].specular);
            float tol = 4.0f * FLT_EPSILON;
            acc = phong_add(acc, lt[j].sum);
            assert_close(ds.x, lt[j].sum.x, tol * ds.x);
            assert_close(ds.y, lt[j].sum.y, tol * ds.y);
            assert_close(ds.z, lt[j].sum.z, tol * ds.z);
        }
        acc = phong_add(t.ambient, acc);
        assert_true(!memcmp(&acc, &want, sizeof c));
    }
}

/* ---- one equation: the draw's colours are phong_shade's ----------------------------------
 * A flat facet's colour and a Gouraud vertex's are phong_shade's at that
 * point, bit for bit, on every instruction-set path, for random materials,
 * lights of every kind, both viewers and both specular models. The scene is
 * drawn with identity matrices, so eye space is world space and phong_shade
 * sees the very point, normal and lights the draw lit. */
#define EQ_SIZE 48

/* Every path a build can have; each case runs those this build and CPU take. */
static const char *const eq_paths[] = {"c", "sse2", "neon", "simd128", "avx2", "avx512"};
#define EQ_PATHS ((int)(sizeof eq_paths / sizeof eq_paths[0]))

static unsigned eq_state = 12345u;
static float eq_rnd(float lo, float hi) {
    eq_state = eq_state * 1664525u + 1013904223u;
    return lo + (hi - lo) * (float)(eq_state >> 8) / 16777216.0f;
}
static phong_vec3 eq_rnd3(float lo, float hi) {
    return phong_v3(eq_rnd(lo, hi), eq_rnd(lo, hi), eq_rnd(lo, hi));
}

/* A random material and up to four lights of random kinds (positional ones
 * above the triangle, toward the viewer). */
static void random_scene(phong_material *mat, phong_lighting *env, phong_light *lights,
                         int directional_only) {
    int j, n = 1 + (int)eq_rnd(0.0f, 3.99f);
    float m = eq_rnd(0.0f, 1.0f) < 0.5f ? (float)(int)eq_rnd(1.0f, 60.0f) : eq_rnd(0.5f, 200.0f);
    *mat = phong_material_make(eq_rnd3(0.05f, 1.0f), eq_rnd3(0.05f, 1.0f), m);
    mat->ka = eq_rnd(0.05f, 1.0f);
    mat->kd = eq_rnd(0.05f, 1.0f);
    mat->ks = eq_rnd(0.0f, 1.0f);
    if (eq_rnd(0.0f, 1.0f) < 0.3f) /* an ambient colour of its own (an MTL Ka) */
        mat->ca = eq_rnd3(0.05f, 1.0f);
    *env = phong_lighting_defaults();
    env->ambient = eq_rnd3(0.01f, 0.5f);
    env->viewer =
        !directional_only && eq_rnd(0.0f, 1.0f) < 0.5f ? PHONG_VIEWER_LOCAL : PHONG_VIEWER_INFINITE;
    env->specular = eq_rnd(0.0f, 1.0f) < 0.5f ? PHONG_SPECULAR_BLINN : PHONG_SPECULAR_REFLECT;
    env->eye = phong_v3(0.0f, 0.0f, 0.0f);            /* the draw's eye, in eye space */
    env->view_direction = phong_v3(0.0f, 0.0f, 1.0f); /* and its infinite viewer */
    for (j = 0; j < n; j++) {
        phong_vec3 c = eq_rnd3(0.2f, 1.0f),
                   pos = phong_v3(eq_rnd(-1.5f, 1.5f), eq_rnd(-1.5f, 1.5f), eq_rnd(0.3f, 2.0f));
        int kind = directional_only ? 0 : (int)eq_rnd(0.0f, 4.99f);
        phong_vec3 axis = phong_sub(phong_v3(eq_rnd(-0.2f, 0.2f), eq_rnd(-0.2f, 0.2f), -0.4f), pos);
        if (kind == 0)
            lights[j] = phong_light_directional(eq_rnd3(-1.0f, 1.0f), c, eq_rnd(0.2f, 1.0f));
        else if (kind == 1)
            lights[j] = phong_light_positional(pos, c, eq_rnd(0.2f, 1.0f));
        else if (kind == 2)
            lights[j] = phong_light_spot(pos, axis, eq_rnd(1.0f, 30.0f), c, eq_rnd(0.2f, 1.0f));
        else if (kind == 3)
            lights[j] = phong_light_cone(pos, axis, eq_rnd(0.6f, 1.2f), c, eq_rnd(0.2f, 1.0f));
        else
            lights[j] =
                phong_light_attenuated_quadratic(pos, eq_rnd(0.5f, 1.0f), eq_rnd(0.0f, 0.5f),
                                                 eq_rnd(0.0f, 0.5f), c, eq_rnd(0.2f, 1.0f));
        lights[j].direction.z += 1.0f; /* toward the viewer's side: the facet is lit */
    }
    env->lights = lights;
    env->light_count = n;
}

/* One triangle facing the viewer, no coordinate 0 (identity matrices keep
 * every coordinate's bits then), each vertex normal n. */
static void one_triangle(phong_mesh *m, phong_vec3 *pos, phong_vec3 *nrm, unsigned *idx,
                         phong_vec3 n) {
    int i;
    pos[0] = phong_v3(-0.61f, -0.53f, -0.31f);
    pos[1] = phong_v3(0.72f, -0.42f, -0.52f);
    pos[2] = phong_v3(0.13f, 0.66f, -0.43f);
    for (i = 0; i < 3; i++) {
        nrm[i] = n;
        idx[i] = (unsigned)i;
    }
    *m = phong_mesh_defaults();
    m->positions = pos;
    m->normals = nrm;
    m->vertex_count = 3;
    m->indices = idx;
    m->triangle_count = 1;
}

/* Draws m with `shading` (identity matrices) and checks that every covered
 * pixel's float colour is `want`'s bits; returns the pixels covered. */
static int covered_pixels_are(const phong_mesh *m, const phong_material *mat,
                              const phong_lighting *env, phong_shading shading, unsigned flags,
                              phong_vec3 want) {
    phong_target t;
    phong_render r = phong_render_defaults();
    int i, covered = 0;
    r.shading = shading;
    r.flags = flags;
    assert_int_equal(
        phong_target_create(&t, EQ_SIZE, EQ_SIZE, PHONG_BUFFER_RGB | PHONG_BUFFER_DEPTH), PHONG_OK);
    phong_target_clear(&t, phong_v3(-1.0f, -1.0f, -1.0f), 1.0f);
    assert_int_equal(phong_draw(&t, m, mat, env, &r, NULL), PHONG_OK);
    for (i = 0; i < EQ_SIZE * EQ_SIZE; i++) {
        const float *px = t.rgb + 3 * i;
        if (px[0] == -1.0f)
            continue;
        covered++;
        if (memcmp(px, &want.x, sizeof(float)) || memcmp(px + 1, &want.y, sizeof(float)) ||
            memcmp(px + 2, &want.z, sizeof(float)))
            fail_msg("%s: pixel %d is (%.9g, %.9g, %.9g), phong_shade gives (%.9g, %.9g, %.9g)",
                     phong_isa(), i, (double)px[0], (double)px[1], (double)px[2], (double)want.x,
                     (double)want.y, (double)want.z);
    }
    phong_target_destroy(&t);
    return covered;
}

/* A flat facet's colour is phong_shade at its centroid with its face normal
 * (the cross product of its edges, unnormalised: phong_shade normalises it
 * once, as the draw does; no vertex colours, so no mean Cd). */
static void flat_case(void) {
    phong_vec3 pos[3], nrm[3], ctr, fn;
    unsigned idx[3];
    phong_mesh m;
    phong_material mat;
    phong_lighting env;
    phong_light lights[4];
    random_scene(&mat, &env, lights, 0);
    one_triangle(&m, pos, nrm, idx, phong_v3(0.0f, 0.0f, 1.0f));
    m.normals = NULL;
    ctr = phong_scale(phong_add(pos[0], phong_add(pos[1], pos[2])), 1.0f / 3.0f);
    fn = phong_cross(phong_sub(pos[1], pos[0]), phong_sub(pos[2], pos[0]));
    assert_true(covered_pixels_are(&m, &mat, &env, PHONG_SHADING_FLAT, 0,
                                   phong_shade(&env, &mat, ctr, fn)) > 100);
}

/* A Gouraud vertex's colour is phong_shade at the vertex: with directional
 * lights, an infinite viewer and one normal at every vertex the three
 * colours are one, and affine interpolation keeps it exactly. */
static void gouraud_case(void) {
    phong_vec3 pos[3], nrm[3],
        n = phong_normalize(phong_v3(eq_rnd(-0.5f, 0.5f), eq_rnd(-0.5f, 0.5f), 1.0f));
    unsigned idx[3];
    phong_mesh m;
    phong_material mat;
    phong_lighting env;
    phong_light lights[4];
    random_scene(&mat, &env, lights, 1);
    one_triangle(&m, pos, nrm, idx, n);
    assert_true(covered_pixels_are(&m, &mat, &env, PHONG_SHADING_GOURAUD, PHONG_AFFINE,
                                   phong_shade(&env, &mat, pos[0], n)) > 100);
}

/* 200 random cases of `one` on every path this build and CPU run (saying
 * which it cannot check). */
static void on_every_path(void (*one)(void), unsigned seed) {
    int p, k, runs = 0;
    for (p = 0; p < EQ_PATHS; p++) {
        assert_int_equal(setenv("PHONG_ISA", eq_paths[p], 1), 0);
        if (strcmp(phong_isa(), eq_paths[p])) {
            print_message("path %s: not checked, not in this build or CPU\n", eq_paths[p]);
            continue;
        }
        runs++;
        eq_state = seed;
        for (k = 0; k < 200; k++)
            one();
    }
    assert_int_equal(unsetenv("PHONG_ISA"), 0);
    assert_true(runs > 0);
}

static void test_flat_facet_is_phong_shade(void **state) {
    (void)state;
    on_every_path(flat_case, 12345u);
}

static void test_gouraud_vertex_is_phong_shade(void **state) {
    (void)state;
    on_every_path(gouraud_case, 777u);
}

/* A material's own ambient colour: ka ca Ia at every pixel, whatever the
 * vertex colours (which take Cd's place, not ca's), in every mode on every
 * path: (0.25, 0.5, 0.75) * (0.5 * (0.5, 0.25, 1)) = (0.0625, 0.0625, 0.375). */
static void ambient_own_case(void) {
    static const phong_shading modes[3] = {PHONG_SHADING_FLAT, PHONG_SHADING_GOURAUD,
                                           PHONG_SHADING_PHONG};
    phong_vec3 pos[3], nrm[3], col[3];
    unsigned idx[3];
    phong_mesh m;
    phong_material mat = mat_make(phong_v3(0.5f, 0.5f, 0.5f), white(), 8.0f, 0.5f, 0.6f, 0.4f);
    phong_lighting env = phong_lighting_defaults();
    int k;
    env.ambient = phong_v3(0.5f, 0.25f, 1.0f);
    mat.ca = phong_v3(0.25f, 0.5f, 0.75f);
    one_triangle(&m, pos, nrm, idx, phong_v3(0.0f, 0.0f, 1.0f));
    col[0] = phong_v3(1.0f, 0.0f, 0.0f);
    col[1] = phong_v3(0.0f, 1.0f, 0.0f);
    col[2] = phong_v3(0.0f, 0.0f, 1.0f);
    m.colors = col;
    for (k = 0; k < 3; k++)
        assert_true(covered_pixels_are(&m, &mat, &env, modes[k], 0,
                                       phong_v3(0.0625f, 0.0625f, 0.375f)) > 100);
}

static void test_ambient_colour_own(void **state) {
    (void)state;
    on_every_path(ambient_own_case, 1u);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ambient_colour_own),
        cmocka_unit_test(test_flat_facet_is_phong_shade),
        cmocka_unit_test(test_gouraud_vertex_is_phong_shade),
        cmocka_unit_test(test_ambient_only),
        cmocka_unit_test(test_diffuse_angles),
        cmocka_unit_test(test_light_perpendicular),
        cmocka_unit_test(test_light_behind_no_specular),
        cmocka_unit_test(test_specular_angles),
        cmocka_unit_test(test_specular_negative_rv),
        cmocka_unit_test(test_directional_non_unit),
        cmocka_unit_test(test_light_color_intensity),
        cmocka_unit_test(test_spot_factor),
        cmocka_unit_test(test_spot_shade),
        cmocka_unit_test(test_cone),
        cmocka_unit_test(test_cone_boundary),
        cmocka_unit_test(test_attenuation_inverse),
        cmocka_unit_test(test_attenuation_quadratic),
        cmocka_unit_test(test_composed_spot_cone_attenuation),
        cmocka_unit_test(test_multiple_lights),
        cmocka_unit_test(test_viewer_local_vs_infinite),
        cmocka_unit_test(test_blinn_vs_reflect),
        cmocka_unit_test(test_two_sided),
        cmocka_unit_test(test_light_incident),
        cmocka_unit_test(test_validate),
        cmocka_unit_test(test_validate_zero_direction_and_axis),
        cmocka_unit_test(test_validate_detail),
        cmocka_unit_test(test_normalize_length),
        cmocka_unit_test(test_normalize_denormal),
        cmocka_unit_test(test_normalize_nan),
        cmocka_unit_test(test_preset_copper),
        cmocka_unit_test(test_preset_plastic),
        cmocka_unit_test(test_preset_pottery),
        cmocka_unit_test(test_material_make_defaults),
        cmocka_unit_test(test_preset_shades),
        cmocka_unit_test(test_zero_initialised),
        cmocka_unit_test(test_light_directional_fields),
        cmocka_unit_test(test_light_positional_fields),
        cmocka_unit_test(test_light_spot_fields),
        cmocka_unit_test(test_light_cone_fields),
        cmocka_unit_test(test_light_attenuated_fields),
        cmocka_unit_test(test_light_attenuated_quadratic_fields),
        cmocka_unit_test(test_constructed_lights_validate),
        cmocka_unit_test(test_terms_directional_by_hand),
        cmocka_unit_test(test_terms_blinn_by_hand),
        cmocka_unit_test(test_terms_spot_cone_attenuation_by_hand),
        cmocka_unit_test(test_terms_quadratic_attenuation_by_hand),
        cmocka_unit_test(test_terms_unlit_side_adds_nothing),
        cmocka_unit_test(test_terms_two_sided_reports_the_normal_used),
        cmocka_unit_test(test_terms_capacity_and_null),
        cmocka_unit_test(test_terms_sweep_matches_phong_shade_bits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
