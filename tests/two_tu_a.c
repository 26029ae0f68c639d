/* two_tu_a.c - the translation unit that holds the implementation. Linked with
 * two_tu_b.c, which includes phong.h without PHONG_IMPLEMENTATION: the link
 * succeeding (no missing and no duplicate symbols) and the value matching prove
 * that one TU's implementation serves the other. */
#define PHONG_IMPLEMENTATION
#include "phong.h"

#include "test_util.h"

double two_tu_other(void); /* defined in two_tu_b.c */

/* two_tu_b.c shades plastic at p = 0, n = +z, light +z, eye +z, Ia 0.5, red channel:
 * ka Cd Ia + kd Cd + ks Cs = 0.4*0.6*0.5 + 0.6*0.6 + 0.4*1 = 0.12 + 0.36 + 0.4 = 0.88 */
static void test_other_tu(void **state) {
    (void)state;
    assert_close(two_tu_other(), 0.88, 1e-6);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_other_tu),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
