/* test_equation.c - one lighting equation: the colours the rasterizer
 * computes (a flat facet's, a Gouraud vertex's) are phong_shade's at that
 * point, bit for bit, on every instruction-set path, for random materials,
 * lights of every kind, both viewers and both specular models. The scene
 * is drawn with identity matrices, so eye space is world space and
 * phong_shade sees the very point, normal and lights the draw lit. */
#define _POSIX_C_SOURCE 200112L /* setenv */
#include "test_util.h"

#define SIZE 48

/* Every path a build can have; each case runs those this build and CPU take. */
static const char *const paths[] = {"c", "sse2", "neon", "simd128", "avx2", "avx512"};
#define PATHS ((int)(sizeof paths / sizeof paths[0]))

static unsigned rng_state = 12345u;
static float rnd(float lo, float hi) {
    rng_state = rng_state * 1664525u + 1013904223u;
    return lo + (hi - lo) * (float)(rng_state >> 8) / 16777216.0f;
}
static phong_vec3 rnd3(float lo, float hi) {
    return phong_v3(rnd(lo, hi), rnd(lo, hi), rnd(lo, hi));
}

/* A random material and up to four lights of random kinds (positional ones
 * above the triangle, toward the viewer). */
static void random_scene(phong_material *mat, phong_lighting *env, phong_light *lights,
                         int directional_only) {
    int j, n = 1 + (int)rnd(0.0f, 3.99f);
    float m = rnd(0.0f, 1.0f) < 0.5f ? (float)(int)rnd(1.0f, 60.0f) : rnd(0.5f, 200.0f);
    *mat = phong_material_make(rnd3(0.05f, 1.0f), rnd3(0.05f, 1.0f), m);
    mat->ka = rnd(0.05f, 1.0f);
    mat->kd = rnd(0.05f, 1.0f);
    mat->ks = rnd(0.0f, 1.0f);
    *env = phong_lighting_defaults();
    env->ambient = rnd3(0.01f, 0.5f);
    env->viewer =
        !directional_only && rnd(0.0f, 1.0f) < 0.5f ? PHONG_VIEWER_LOCAL : PHONG_VIEWER_INFINITE;
    env->specular = rnd(0.0f, 1.0f) < 0.5f ? PHONG_SPECULAR_BLINN : PHONG_SPECULAR_REFLECT;
    env->eye = phong_v3(0.0f, 0.0f, 0.0f);            /* the draw's eye, in eye space */
    env->view_direction = phong_v3(0.0f, 0.0f, 1.0f); /* and its infinite viewer */
    for (j = 0; j < n; j++) {
        phong_vec3 c = rnd3(0.2f, 1.0f),
                   pos = phong_v3(rnd(-1.5f, 1.5f), rnd(-1.5f, 1.5f), rnd(0.3f, 2.0f));
        int kind = directional_only ? 0 : (int)rnd(0.0f, 4.99f);
        phong_vec3 axis = phong_sub(phong_v3(rnd(-0.2f, 0.2f), rnd(-0.2f, 0.2f), -0.4f), pos);
        if (kind == 0)
            lights[j] = phong_light_directional(rnd3(-1.0f, 1.0f), c, rnd(0.2f, 1.0f));
        else if (kind == 1)
            lights[j] = phong_light_positional(pos, c, rnd(0.2f, 1.0f));
        else if (kind == 2)
            lights[j] = phong_light_spot(pos, axis, rnd(1.0f, 30.0f), c, rnd(0.2f, 1.0f));
        else if (kind == 3)
            lights[j] = phong_light_cone(pos, axis, rnd(0.6f, 1.2f), c, rnd(0.2f, 1.0f));
        else
            lights[j] = phong_light_attenuated_quadratic(pos, rnd(0.5f, 1.0f), rnd(0.0f, 0.5f),
                                                         rnd(0.0f, 0.5f), c, rnd(0.2f, 1.0f));
        lights[j].direction.z += 1.0f; /* toward the viewer's side: the facet is lit */
    }
    env->lights = lights;
    env->light_count = n;
}

/* One triangle facing the viewer, no coordinate 0 (identity matrices keep
 * every coordinate's bits then), each vertex normal n. */
static void one_triangle(phong_mesh *m, phong_vec3 *pos, phong_vec3 *nrm, unsigned *idx,
                         phong_vec3 n) {
    int i;
    pos[0] = phong_v3(-0.61f, -0.53f, -0.31f);
    pos[1] = phong_v3(0.72f, -0.42f, -0.52f);
    pos[2] = phong_v3(0.13f, 0.66f, -0.43f);
    for (i = 0; i < 3; i++) {
        nrm[i] = n;
        idx[i] = (unsigned)i;
    }
    *m = phong_mesh_defaults();
    m->positions = pos;
    m->normals = nrm;
    m->vertex_count = 3;
    m->indices = idx;
    m->triangle_count = 1;
}

/* Draws m with `shading` (identity matrices) and checks that every covered
 * pixel's float colour is `want`'s bits; returns the pixels covered. */
static int covered_pixels_are(const phong_mesh *m, const phong_material *mat,
                              const phong_lighting *env, phong_shading shading, unsigned flags,
                              phong_vec3 want) {
    phong_target t;
    phong_render r = phong_render_defaults();
    int i, covered = 0;
    r.shading = shading;
    r.flags = flags;
    assert_int_equal(phong_target_create(&t, SIZE, SIZE, PHONG_BUFFER_RGB | PHONG_BUFFER_DEPTH),
                     PHONG_OK);
    phong_target_clear(&t, phong_v3(-1.0f, -1.0f, -1.0f), 1.0f);
    assert_int_equal(phong_draw(&t, m, mat, env, &r, NULL), PHONG_OK);
    for (i = 0; i < SIZE * SIZE; i++) {
        const float *px = t.rgb + 3 * i;
        if (px[0] == -1.0f)
            continue;
        covered++;
        if (memcmp(px, &want.x, sizeof(float)) || memcmp(px + 1, &want.y, sizeof(float)) ||
            memcmp(px + 2, &want.z, sizeof(float)))
            fail_msg("%s: pixel %d is (%.9g, %.9g, %.9g), phong_shade gives (%.9g, %.9g, %.9g)",
                     phong_isa(), i, (double)px[0], (double)px[1], (double)px[2], (double)want.x,
                     (double)want.y, (double)want.z);
    }
    phong_target_destroy(&t);
    return covered;
}

/* A flat facet's colour is phong_shade at its centroid with its face normal
 * (the cross product of its edges; the facet's vertex colours' mean as Cd:
 * none here). */
static void test_flat_facet_is_phong_shade(void **state) {
    int p, k, runs = 0;
    (void)state;
    for (p = 0; p < PATHS; p++) {
        assert_int_equal(setenv("PHONG_ISA", paths[p], 1), 0);
        if (strcmp(phong_isa(), paths[p])) {
            print_message("path %s: skipped, not in this build or CPU\n", paths[p]);
            continue;
        }
        runs++;
        rng_state = 12345u;
        for (k = 0; k < 200; k++) {
            phong_vec3 pos[3], nrm[3], ctr, fn;
            unsigned idx[3];
            phong_mesh m;
            phong_material mat;
            phong_lighting env;
            phong_light lights[4];
            random_scene(&mat, &env, lights, 0);
            one_triangle(&m, pos, nrm, idx, phong_v3(0.0f, 0.0f, 1.0f));
            m.normals = NULL;
            ctr = phong_scale(phong_add(pos[0], phong_add(pos[1], pos[2])), 1.0f / 3.0f);
            /* unnormalised: phong_shade normalises it once, as the draw does */
            fn = phong_cross(phong_sub(pos[1], pos[0]), phong_sub(pos[2], pos[0]));
            assert_true(covered_pixels_are(&m, &mat, &env, PHONG_SHADING_FLAT, 0,
                                           phong_shade(&env, &mat, ctr, fn)) > 100);
        }
    }
    assert_int_equal(unsetenv("PHONG_ISA"), 0);
    assert_true(runs > 0);
}

/* A Gouraud vertex's colour is phong_shade at the vertex: with directional
 * lights, an infinite viewer and one normal at every vertex the three
 * colours are one, and affine interpolation keeps it exactly. */
static void test_gouraud_vertex_is_phong_shade(void **state) {
    int p, k, runs = 0;
    (void)state;
    for (p = 0; p < PATHS; p++) {
        assert_int_equal(setenv("PHONG_ISA", paths[p], 1), 0);
        if (strcmp(phong_isa(), paths[p])) {
            print_message("path %s: skipped, not in this build or CPU\n", paths[p]);
            continue;
        }
        runs++;
        rng_state = 777u;
        for (k = 0; k < 200; k++) {
            phong_vec3 pos[3], nrm[3],
                n = phong_normalize(phong_v3(rnd(-0.5f, 0.5f), rnd(-0.5f, 0.5f), 1.0f));
            unsigned idx[3];
            phong_mesh m;
            phong_material mat;
            phong_lighting env;
            phong_light lights[4];
            random_scene(&mat, &env, lights, 1);
            one_triangle(&m, pos, nrm, idx, n);
            assert_true(covered_pixels_are(&m, &mat, &env, PHONG_SHADING_GOURAUD, PHONG_AFFINE,
                                           phong_shade(&env, &mat, pos[0], n)) > 100);
        }
    }
    assert_int_equal(unsetenv("PHONG_ISA"), 0);
    assert_true(runs > 0);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_flat_facet_is_phong_shade),
        cmocka_unit_test(test_gouraud_vertex_is_phong_shade),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
