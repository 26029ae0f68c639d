/* test_optouts.c - each PHONG_NO_... option builds, links beside the full
 * library, and gives the same pixels for what it keeps. */
#include "test_util.h"

#include "optout/optout.h"

static float full[OPTOUT_W * OPTOUT_H * 3], cut[OPTOUT_W * OPTOUT_H * 3];

/* The full library's image with the features an option removes taken off the light. */
static void render_without(unsigned beam_off, int no_atten) {
    phong_light l = optout_light();
    l.beam &= ~beam_off;
    if (no_atten)
        l.attenuation = PHONG_ATTEN_NONE;
    assert_int_equal(optout_render(&l, full), 0);
}

static void test_no_raster(void **state) {
    phong_light l = optout_light();
    phong_vec3 a = optout_shade(&l), b = optout_no_raster_shade(&l);
    (void)state;
    assert_true(a.x > 0.0f);
    assert_memory_equal(&a, &b, sizeof a);
}

static void test_no_stdio(void **state) {
    phong_light l = optout_light();
    (void)state;
    render_without(0u, 0);
    assert_int_equal(optout_no_stdio_render(&l, cut), 0);
    assert_memory_equal(full, cut, sizeof full);
    assert_int_equal(optout_no_stdio_obj(), 1); /* OBJ text from memory stays */
}

static void test_no_obj(void **state) {
    phong_light l = optout_light();
    (void)state;
    render_without(0u, 0);
    assert_int_equal(optout_no_obj_render(&l, cut), 0);
    assert_memory_equal(full, cut, sizeof full);
}

/* Without PNG writing the rest is there: the same pixels, and the OBJ parser. */
static void test_no_png(void **state) {
    phong_light l = optout_light();
    (void)state;
    render_without(0u, 0);
    assert_int_equal(optout_no_png_render(&l, cut), 0);
    assert_memory_equal(full, cut, sizeof full);
    assert_int_equal(optout_no_png_obj(), 1);
}

static void test_no_spot(void **state) {
    phong_light l = optout_light();
    (void)state;
    render_without(PHONG_BEAM_SPOT, 0);
    assert_int_equal(optout_no_spot_render(&l, cut), 0);
    assert_memory_equal(full, cut, sizeof full);
    /* and the option did change something: the spot mattered in this scene */
    render_without(0u, 0);
    assert_true(memcmp(full, cut, sizeof full) != 0);
}

static void test_no_cone(void **state) {
    phong_light l = optout_light();
    (void)state;
    render_without(PHONG_BEAM_CONE, 0);
    assert_int_equal(optout_no_cone_render(&l, cut), 0);
    assert_memory_equal(full, cut, sizeof full);
    render_without(0u, 0);
    assert_true(memcmp(full, cut, sizeof full) != 0);
}

static void test_no_attenuation(void **state) {
    phong_light l = optout_light();
    (void)state;
    render_without(0u, 1);
    assert_int_equal(optout_no_attenuation_render(&l, cut), 0);
    assert_memory_equal(full, cut, sizeof full);
    render_without(0u, 0);
    assert_true(memcmp(full, cut, sizeof full) != 0);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_no_raster),      cmocka_unit_test(test_no_stdio),
        cmocka_unit_test(test_no_spot),        cmocka_unit_test(test_no_cone),
        cmocka_unit_test(test_no_attenuation), cmocka_unit_test(test_no_obj),
        cmocka_unit_test(test_no_png),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
