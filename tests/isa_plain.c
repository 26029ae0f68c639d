/* isa_plain.c - a private copy of the library with the one-lane, plain-C
 * span kernels (PHONG_NO_SIMD), linked beside the full library in test_isa,
 * so that the plain path can be held to the vector paths' bits. */
#define PHONG_STATIC
#ifndef PHONG_NO_SIMD /* a build may set it for every file */
#define PHONG_NO_SIMD
#endif
#define PHONG_IMPLEMENTATION
#include "phong.h"

const char *isa_plain_name(void);
phong_error isa_plain_draw(phong_target *t, const phong_mesh *mesh, const phong_material *mat,
                           const phong_lighting *env, const phong_render *r, phong_stats *stats);

const char *isa_plain_name(void) {
    return phong_isa();
}

phong_error isa_plain_draw(phong_target *t, const phong_mesh *mesh, const phong_material *mat,
                           const phong_lighting *env, const phong_render *r, phong_stats *stats) {
    return phong_draw(t, mesh, mat, env, r, stats);
}
