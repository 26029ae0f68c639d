/* two_tu_b.c - includes phong.h WITHOUT PHONG_IMPLEMENTATION: only declarations
 * here; phong_shade and phong_material_plastic come from two_tu_a.c. */
#include "phong.h"

double two_tu_other(void);

/* Red channel of plastic lit head-on (see the hand value in two_tu_a.c). */
double two_tu_other(void) {
    phong_material mat = phong_material_plastic();
    phong_light light =
        phong_light_directional(phong_v3(0.0f, 0.0f, 1.0f), phong_v3(1.0f, 1.0f, 1.0f), 1.0f);
    phong_lighting env = {
        {0.0f, 0.0f, 0.0f},     NULL, 0, PHONG_VIEWER_LOCAL, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 0.0f},
        PHONG_SPECULAR_REFLECT, 0};
    env.ambient = phong_v3(0.5f, 0.5f, 0.5f);
    env.lights = &light;
    env.light_count = 1;
    env.eye = phong_v3(0.0f, 0.0f, 4.0f);
    return (double)phong_shade(&env, &mat, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1.0f))
        .x;
}
