// cxx_compile.cpp - phong.h, implementation included, compiled as C++ (extern "C",
// no C-only constructs), with one cmocka test on the hand value of a simple case.
#define PHONG_IMPLEMENTATION
#include "phong.h"

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

// cmocka 1.1.5's header has no extern "C" of its own: without this the C++ names of
// _assert_true etc. do not link against libcmocka.
extern "C" {
#include <cmocka.h>
}

#include <math.h>

// Pottery (Cd 0.5 0.15 0.05, Cs 0.3 0.1 0.1, m 1, ka 0.4 kd 0.6 ks 0.4), Ia 0.5,
// directional light toward (0,0,1), white, I 1; p = 0, n = +z, eye at (0,0,3): v = r = +z.
// per channel: ka Cd Ia + kd Cd + ks Cs
//   red   0.4*0.5*0.5  + 0.6*0.5  + 0.4*0.3 = 0.1  + 0.3  + 0.12 = 0.52
//   green 0.4*0.15*0.5 + 0.6*0.15 + 0.4*0.1 = 0.03 + 0.09 + 0.04 = 0.16
//   blue  0.4*0.05*0.5 + 0.6*0.05 + 0.4*0.1 = 0.01 + 0.03 + 0.04 = 0.08
static void test_shade_cxx(void **state) {
    (void)state;
    phong_material mat = phong_material_pottery();
    phong_light light =
        phong_light_directional(phong_v3(0.0f, 0.0f, 1.0f), phong_v3(1.0f, 1.0f, 1.0f), 1.0f);
    phong_lighting env = phong_lighting();
    env.ambient = phong_v3(0.5f, 0.5f, 0.5f);
    env.lights = &light;
    env.light_count = 1;
    env.eye = phong_v3(0.0f, 0.0f, 3.0f);
    assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_OK);
    phong_vec3 c = phong_shade(&env, &mat, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1.0f));
    assert_true(fabs((double)c.x - 0.52) <= 1e-6);
    assert_true(fabs((double)c.y - 0.16) <= 1e-6);
    assert_true(fabs((double)c.z - 0.08) <= 1e-6);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shade_cxx),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
