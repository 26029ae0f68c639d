/* isa_scalar_resolve.c - a private copy of the library whose multisampled
 * resolve goes pixel by pixel, as it does for a target too large for the
 * vector resolve's 32-bit gather indices (PHONG__GATHER_LIMIT 0), linked
 * beside the full library in test_isa so that the two resolves can be held
 * to the same bits without a target of gigabytes. */
#define PHONG_STATIC
#define PHONG__GATHER_LIMIT 0u
#define PHONG_IMPLEMENTATION
#include "phong.h"

phong_error isa_scalar_resolve_draw(phong_target *t, const phong_mesh *mesh,
                                    const phong_material *mat, const phong_lighting *env,
                                    const phong_render *r, phong_stats *stats);

phong_error isa_scalar_resolve_draw(phong_target *t, const phong_mesh *mesh,
                                    const phong_material *mat, const phong_lighting *env,
                                    const phong_render *r, phong_stats *stats) {
    return phong_draw(t, mesh, mat, env, r, stats);
}
