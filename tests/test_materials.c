/* test_materials.c - material presets (the course's Table 1), phong_material_make
 * defaults, the light constructors and phong_error_string.
 *
 * Preset and constructor fields are compared exactly (==) with the float
 * literals of the course's tables: they are stored, not computed. */
#include "test_util.h"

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

/* phong_error_string: distinct non-empty strings for every value, "unknown error" outside. */
static void test_error_strings(void **state) {
    int i, j;
    (void)state;
    assert_true(PHONG_OK == 0);
    assert_true(PHONG_ERROR_COUNT >= 10); /* the ten codes listed in phong.h */
    for (i = 0; i < (int)PHONG_ERROR_COUNT; i++) {
        const char *s = phong_error_string((phong_error)i);
        assert_non_null(s);
        assert_true(s[0] != '\0');
        assert_string_not_equal(s, "unknown error");
        for (j = 0; j < i; j++)
            assert_string_not_equal(s, phong_error_string((phong_error)j));
    }
    assert_string_equal(phong_error_string(PHONG_ERROR_COUNT), "unknown error");
    assert_string_equal(phong_error_string((phong_error)(PHONG_ERROR_COUNT + 1)), "unknown error");
    assert_string_equal(phong_error_string((phong_error)1000), "unknown error");
    assert_string_equal(phong_error_string((phong_error)-1), "unknown error");
}

int main(void) {
    const struct CMUnitTest tests[] = {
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
        cmocka_unit_test(test_error_strings),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
