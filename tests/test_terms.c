/* test_terms.c - phong_shade_terms: the lighting equation at a point, term by
 * term (what the course explorer shows when a pixel is clicked).
 *
 * The terms are worked out by hand from EQ 1-11 for scenes whose numbers are
 * exact (a 3-4-5 triangle gives n.l = 0.8); the colour is held to
 * phong_shade's bits over a sweep of every light type and option. */
#include "test_util.h"

#include <float.h>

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

int main(void) {
    const struct CMUnitTest tests[] = {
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
