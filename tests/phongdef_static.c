/* phongdef_static.c - a user's own PHONGDEF: this lighting-only copy of the
 * library makes every function static through PHONGDEF alone (no
 * PHONG_STATIC), so it links beside the full library in test_usage without
 * a clash. A header that overrode PHONGDEF would redefine the macro (a
 * warning) and define phong_shade twice (a link error). */
#if defined(__GNUC__) || defined(__clang__)
#define PHONGDEF static __attribute__((unused))
#else
#define PHONGDEF static
#endif
#define PHONG_NO_RASTER
#define PHONG_IMPLEMENTATION
#include "phong.h"

phong_vec3 phongdef_static_shade(phong_vec3 p, phong_vec3 n);

/* Plastic under one directional light, through this copy. */
phong_vec3 phongdef_static_shade(phong_vec3 p, phong_vec3 n) {
    phong_light sun = phong_light_directional(phong_v3(0, 1, 1), phong_v3(1, 1, 1), 1.0f);
    phong_lighting env = phong_lighting_defaults();
    phong_material mat = phong_material_plastic();
    env.ambient = phong_v3(0.2f, 0.2f, 0.2f);
    env.lights = &sun;
    env.light_count = 1;
    env.eye = phong_v3(0, 0, 3);
    return phong_shade(&env, &mat, p, n);
}
