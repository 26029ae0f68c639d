/* test_usage.c - what a new user starts from: the initialiser functions and
 * the version macros. */
#include "test_util.h"

/* phong_lighting_defaults is the zeroed struct, byte for byte. */
static void test_lighting_defaults_zeroed(void **state) {
    phong_lighting zero, env = phong_lighting_defaults();
    (void)state;
    memset(&zero, 0, sizeof zero);
    assert_memory_equal(&env, &zero, sizeof env);
}

/* The other initialisers are their zeroed structs, field by field: no
 * counts (stats), the whole target as one tile and one part with memory
 * allocated by phong_job_begin (job_desc), no buffers and one sample
 * (target), no arrays (mesh). */
static void test_zeroed_defaults(void **state) {
    phong_stats st = phong_stats_defaults();
    phong_job_desc d = phong_job_desc_defaults();
    phong_target t = phong_target_defaults();
    phong_mesh m = phong_mesh_defaults();
    (void)state;
    assert_true(st.triangles == 0 && st.culled == 0 && st.clipped == 0 && st.degenerate == 0 &&
                st.non_finite == 0 && st.pixels == 0 && st.imprecise == 0);
    assert_true(d.tile_width == 0 && d.tile_height == 0 && d.parts == 0 && d.memory == NULL &&
                d.memory_bytes == 0);
    assert_true(t.width == 0 && t.height == 0 && t.rgb == NULL && t.rgba8 == NULL &&
                t.depth == NULL && t.srgb == 0 && t.samples == 0 && t.sample_rgb == NULL &&
                t.sample_depth == NULL && t.sample_state == NULL);
    assert_true(m.positions == NULL && m.normals == NULL && m.colors == NULL &&
                m.vertex_count == 0 && m.indices == NULL && m.triangle_count == 0);
}

/* A job started from phong_job_desc_defaults is one tile and one part. */
static void test_job_desc_defaults_one_tile(void **state) {
    phong_target t;
    phong_mesh sphere;
    phong_material mat = phong_material_plastic();
    phong_lighting env = phong_lighting_defaults();
    phong_render r = phong_render_defaults();
    phong_job_desc d = phong_job_desc_defaults();
    phong_job *job;
    (void)state;
    assert_int_equal(phong_target_create(&t, 40, 24, PHONG_BUFFER_RGBA8), PHONG_OK);
    assert_int_equal(phong_mesh_sphere(&sphere, 8, 4), PHONG_OK);
    assert_int_equal(phong_job_begin(&job, &t, &sphere, &mat, &env, &r, &d), PHONG_OK);
    assert_int_equal(phong_job_tile_count(job), 1);
    assert_int_equal(phong_job_part_count(job), 1);
    phong_job_end(job, NULL);
    phong_mesh_free(&sphere);
    phong_target_destroy(&t);
}

/* phong_render_defaults: identity matrices spelled out, every other field 0. */
static void test_render_defaults_fields(void **state) {
    phong_render r = phong_render_defaults();
    phong_mat4 id;
    int i;
    (void)state;
    memset(&id, 0, sizeof id);
    for (i = 0; i < 4; i++)
        id.m[i * 4 + i] = 1.0f;
    assert_memory_equal(&r.model, &id, sizeof id);
    assert_memory_equal(&r.view, &id, sizeof id);
    assert_memory_equal(&r.projection, &id, sizeof id);
    assert_int_equal(r.shading, PHONG_SHADING_DEFAULT);
    assert_int_equal(r.cull, PHONG_CULL_NONE);
    assert_int_equal(r.flags, 0);
    assert_int_equal(r.x0 | r.y0 | r.x1 | r.y1, 0);
    assert_null(r.scratch);
    assert_int_equal(r.scratch_bytes, 0);
}

/* The defaults draw the same bits as a zeroed phong_render (zero matrices
 * mean identity): a sphere of radius 0.8 in the orthographic NDC box. */
static void test_render_defaults_draw_like_zero(void **state) {
    phong_target a, b;
    phong_mesh sphere;
    phong_material mat = phong_material_plastic();
    phong_light sun = phong_light_directional(phong_v3(0, 1, 1), phong_v3(1, 1, 1), 1.0f);
    phong_lighting env = phong_lighting_defaults();
    phong_render zero, r = phong_render_defaults();
    phong_stats st;
    (void)state;
    env.ambient = phong_v3(0.2f, 0.2f, 0.2f);
    env.lights = &sun;
    env.light_count = 1;
    memset(&zero, 0, sizeof zero);
    zero.model = phong_mat4_scale(phong_v3(0.8f, 0.8f, 0.8f));
    r.model = phong_mat4_mul(r.model, zero.model);
    assert_int_equal(phong_target_create(&a, 32, 32, PHONG_BUFFER_RGB | PHONG_BUFFER_DEPTH), 0);
    assert_int_equal(phong_target_create(&b, 32, 32, PHONG_BUFFER_RGB | PHONG_BUFFER_DEPTH), 0);
    assert_int_equal(phong_mesh_sphere(&sphere, 16, 8), 0);
    phong_target_clear(&a, phong_v3(0, 0, 0), 1.0f);
    phong_target_clear(&b, phong_v3(0, 0, 0), 1.0f);
    st = phong_stats_defaults();
    assert_int_equal(phong_draw(&a, &sphere, &mat, &env, &zero, &st), PHONG_OK);
    assert_true(st.pixels > 0);
    assert_int_equal(phong_draw(&b, &sphere, &mat, &env, &r, NULL), PHONG_OK);
    assert_memory_equal(a.rgb, b.rgb, sizeof(float) * 3 * 32 * 32);
    assert_memory_equal(a.depth, b.depth, sizeof(float) * 32 * 32);
    phong_mesh_free(&sphere);
    phong_target_destroy(&a);
    phong_target_destroy(&b);
}

/* tests/phongdef_static.c, a copy made static by its own PHONGDEF. */
phong_vec3 phongdef_static_shade(phong_vec3 p, phong_vec3 n);

/* That copy links beside this one and gives the same bits. */
static void test_phongdef_override(void **state) {
    phong_light sun = phong_light_directional(phong_v3(0, 1, 1), phong_v3(1, 1, 1), 1.0f);
    phong_lighting env = phong_lighting_defaults();
    phong_material mat = phong_material_plastic();
    phong_vec3 p = phong_v3(0.1f, 0.2f, 1.0f), n = phong_v3(0.1f, 0.3f, 1.0f), a, b;
    (void)state;
    env.ambient = phong_v3(0.2f, 0.2f, 0.2f);
    env.lights = &sun;
    env.light_count = 1;
    env.eye = phong_v3(0, 0, 3);
    a = phong_shade(&env, &mat, p, n);
    b = phongdef_static_shade(p, n);
    assert_true(a.x > 0.0f);
    assert_memory_equal(&a, &b, sizeof a);
}

/* The version macros exist and are numbers (CMake holds them to project()). */
static void test_version_macros(void **state) {
    (void)state;
    assert_true(PHONG_VERSION_MAJOR >= 0 && PHONG_VERSION_MINOR >= 0 && PHONG_VERSION_PATCH >= 0);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lighting_defaults_zeroed),
        cmocka_unit_test(test_zeroed_defaults),
        cmocka_unit_test(test_job_desc_defaults_one_tile),
        cmocka_unit_test(test_render_defaults_fields),
        cmocka_unit_test(test_render_defaults_draw_like_zero),
        cmocka_unit_test(test_phongdef_override),
        cmocka_unit_test(test_version_macros),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
