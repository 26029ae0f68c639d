/* build_bits.c - the implementation compiled with this program's own flags
 * draws 80 random scenes and prints one hash a scene of every buffer drawn
 * (float rgb, rgba8, depth) and the counters. Built with the default flags
 * and with -march=native, -mfma, as C++ (and in CI with Clang), the lines
 * must be the same: the bits do not depend on how the library is built
 * (the implementation turns contraction into fused multiply-adds off
 * whatever the flags). The hash is FNV-1a over the bytes; any difference in
 * any pixel changes its line.
 *
 * Scenes: a sphere, a torus or a plane of slivers; flat, Gouraud or Phong
 * shading; one to three lights of every kind (directional, positional, spot,
 * cone, both attenuations); local or infinite viewer; reflection-vector or
 * Blinn specular; one- or two-sided; 1 or 4 samples; random materials and
 * model rotations under a perspective camera. */
#define PHONG_IMPLEMENTATION
#include "phong.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The scenes' own arithmetic kept from contraction too, so that every build
 * draws the same scenes. */
#if defined(__clang__)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

#define W 96
#define H 72

static unsigned rng_next(unsigned *s) {
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

static float rng_range(unsigned *s, float lo, float hi) {
    return lo + (hi - lo) * (float)(rng_next(s) & 0xffffu) / 65536.0f;
}

static phong_vec3 rng_v3(unsigned *s, float lo, float hi) {
    float x = rng_range(s, lo, hi), y = rng_range(s, lo, hi);
    return phong_v3(x, y, rng_range(s, lo, hi));
}

static unsigned long long fnv(unsigned long long h, const void *p, size_t n) {
    const unsigned char *b = (const unsigned char *)p;
    size_t i;
    for (i = 0; i < n; i++)
        h = (h ^ b[i]) * 1099511628211ull;
    return h;
}

/* A plane of 24 x 3 cells squeezed to slivers along y. (Every random draw
 * below is a statement of its own: C leaves the order of a call's arguments
 * to the compiler.) */
static phong_error sliver_plane(phong_mesh *m) {
    phong_error e = phong_mesh_plane(m, 24, 3);
    int i;
    for (i = 0; e == PHONG_OK && i < m->vertex_count; i++)
        m->positions[i].y *= 0.02f;
    return e;
}

static phong_light random_light(unsigned *s) {
    phong_vec3 pos = rng_v3(s, -3.0f, 3.0f), col = rng_v3(s, 0.3f, 1.0f);
    phong_vec3 axis = phong_normalize(phong_scale(pos, -1.0f));
    float in = rng_range(s, 0.5f, 1.5f);
    pos.z = pos.z < 0.5f ? pos.z + 3.0f : pos.z;
    switch (rng_next(s) % 6) {
    case 0:
        return phong_light_directional(phong_normalize(rng_v3(s, -1.0f, 1.0f)), col, in);
    case 1:
        return phong_light_positional(pos, col, in);
    case 2:
        return phong_light_spot(pos, axis, rng_range(s, 1.0f, 30.0f), col, in);
    case 3:
        return phong_light_cone(pos, axis, rng_range(s, 0.2f, 1.0f), col, in);
    case 4:
        return phong_light_attenuated(pos, rng_range(s, 0.5f, 4.0f), col, in);
    default: {
        float c1 = rng_range(s, 0.5f, 1.0f), c2 = rng_range(s, 0.0f, 0.4f);
        return phong_light_attenuated_quadratic(pos, c1, c2, rng_range(s, 0.0f, 0.2f), col, in);
    }
    }
}

int main(void) {
    phong_mesh meshes[3];
    unsigned seed = 12345u;
    int k, i;
    if (phong_mesh_sphere(&meshes[0], 20, 10) != PHONG_OK ||
        phong_mesh_torus(&meshes[1], 1.0f, 0.35f, 24, 12) != PHONG_OK ||
        sliver_plane(&meshes[2]) != PHONG_OK) {
        fprintf(stderr, "build_bits: cannot make the meshes\n");
        return 1;
    }
    for (k = 0; k < 80; k++) {
        phong_light lights[3];
        phong_lighting env = phong_lighting_defaults();
        phong_render r = phong_render_defaults();
        phong_vec3 cd = rng_v3(&seed, 0.1f, 1.0f), cs = rng_v3(&seed, 0.2f, 1.0f), axis;
        phong_material mat = phong_material_make(cd, cs, rng_range(&seed, 1.0f, 80.0f));
        phong_stats st = phong_stats_defaults();
        phong_target t;
        const phong_mesh *mesh = &meshes[rng_next(&seed) % 3];
        int samples = rng_next(&seed) % 2 ? 4 : 1, nl = 1 + (int)(rng_next(&seed) % 3);
        unsigned long long h = 1469598103934665603ull;
        phong_error e;
        size_t n = (size_t)W * H;
        for (i = 0; i < nl; i++)
            lights[i] = random_light(&seed);
        mat.ka = rng_range(&seed, 0.0f, 0.5f);
        mat.kd = rng_range(&seed, 0.2f, 1.0f);
        mat.ks = rng_range(&seed, 0.0f, 1.0f);
        env.ambient = rng_v3(&seed, 0.0f, 0.3f);
        env.lights = lights;
        env.light_count = nl;
        env.viewer = rng_next(&seed) % 2 ? PHONG_VIEWER_INFINITE : PHONG_VIEWER_LOCAL;
        env.view_direction = phong_v3(0.0f, 0.0f, 1.0f);
        env.specular = rng_next(&seed) % 2 ? PHONG_SPECULAR_BLINN : PHONG_SPECULAR_REFLECT;
        env.two_sided = (int)(rng_next(&seed) % 2);
        r.shading = (phong_shading)(rng_next(&seed) % 3);
        r.cull = env.two_sided ? PHONG_CULL_NONE : PHONG_CULL_BACK;
        axis = phong_normalize(rng_v3(&seed, -1.0f, 1.0f));
        r.model = phong_mat4_rotate(rng_range(&seed, 0.0f, 6.28f), axis);
        r.view = phong_mat4_look_at(phong_v3(0.3f, 0.5f, 3.2f), phong_v3(0.0f, 0.0f, 0.0f),
                                    phong_v3(0.0f, 1.0f, 0.0f));
        r.projection = phong_mat4_perspective(0.9f, (float)W / (float)H, 0.5f, 20.0f);
        e = phong_target_create_samples(
            &t, W, H, PHONG_BUFFER_RGB | PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH, samples);
        if (e == PHONG_OK) {
            phong_target_clear(&t, phong_v3(0.05f, 0.1f, 0.2f), 1.0f);
            e = phong_draw(&t, mesh, &mat, &env, &r, &st);
        }
        if (e == PHONG_OK)
            e = phong_target_resolve(&t);
        if (e != PHONG_OK) {
            fprintf(stderr, "build_bits: scene %d: %s\n", k, phong_error_string(e));
            return 1;
        }
        h = fnv(h, t.rgb, n * 3 * sizeof(float));
        h = fnv(h, t.rgba8, n * 4);
        h = fnv(h, t.depth, n * sizeof(float));
        printf("scene %2d: %016llx pixels %ld culled %ld\n", k, h, st.pixels, st.culled);
        phong_target_destroy(&t);
    }
    for (i = 0; i < 3; i++)
        phong_mesh_free(&meshes[i]);
    return 0;
}
