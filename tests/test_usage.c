/* test_usage.c - what a new user starts from and how the library is built
 * into a program: the initialiser functions, phong_error_string, invalid
 * arguments (NULL and malformed input: an error code from the functions that
 * can fail, a defined result from those that cannot, each case in a child
 * process where there is fork, test_fork.h), a copy of
 * the library made static by a user's own PHONGDEF (phongdef_static.c), and
 * each PHONG_NO_... option (the files in tests/optout), which builds, links beside
 * the full library and gives the same pixels for what it keeps. */
#include "test_fork.h"

#include "test_draw.h"

#include "optout/optout.h"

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

/* phong_error_string: distinct non-empty strings for every value, "unknown error" outside. */
static void test_error_strings(void **state) {
    int i, j;
    (void)state;
    assert_true(PHONG_OK == 0);
    assert_true(PHONG_ERROR_COUNT >= 10); /* the ten codes listed in phong.h */
    for (i = 0; i < (int)PHONG_ERROR_COUNT; i++) {
        const char *s = phong_error_string((phong_error)i);
        assert_non_null(s);
        assert_true(s[0] != '\0');
        assert_string_not_equal(s, "unknown error");
        for (j = 0; j < i; j++)
            assert_string_not_equal(s, phong_error_string((phong_error)j));
    }
    assert_string_equal(phong_error_string(PHONG_ERROR_COUNT), "unknown error");
    assert_string_equal(phong_error_string((phong_error)(PHONG_ERROR_COUNT + 1)), "unknown error");
    assert_string_equal(phong_error_string((phong_error)1000), "unknown error");
    assert_string_equal(phong_error_string((phong_error)-1), "unknown error");
}

/* ---- invalid arguments ------------------------------------------------------------------------
 */

static int vec3_is_zero(phong_vec3 v) {
    return v.x == 0.0f && v.y == 0.0f && v.z == 0.0f;
}

/* phong_shade with a NULL environment or material, or lights NULL with
 * light_count 1: black, as the header says (no crash). */
static int bad_shade_cases(void) {
    phong_lighting env = env1(NULL, v3s(0.5f));
    phong_material mat = mat_diffuse();
    phong_vec3 p = phong_v3(0, 0, 0), n = phong_v3(0, 0, 1);
    int ok =
        vec3_is_zero(phong_shade(NULL, &mat, p, n)) && vec3_is_zero(phong_shade(&env, NULL, p, n));
    env.light_count = 1; /* lights is NULL */
    ok = ok && vec3_is_zero(phong_shade(&env, &mat, p, n));
    return ok;
}

/* phong_light_incident(NULL): nothing arrives, *l is zero. */
static int bad_incident_cases(void) {
    phong_vec3 l = phong_v3(7, 7, 7);
    return vec3_is_zero(phong_light_incident(NULL, phong_v3(0, 0, 0), &l)) && vec3_is_zero(l) &&
           vec3_is_zero(phong_light_incident(NULL, phong_v3(0, 0, 0), NULL));
}

/* phong_mat4_inverse with out NULL: 0, for an invertible matrix too. */
static int bad_inverse_cases(void) {
    return phong_mat4_inverse(phong_mat4_identity(), NULL) == 0;
}

/* phong_mesh_face_normal: the zero vector for a NULL mesh, t = -1, t = 1e6,
 * t = triangle_count, an index past vertex_count, NULL arrays. The arrays
 * are exact-size heap copies, so a sanitizer sees any read past them. */
static int bad_face_normal_cases(void) {
    phong_mesh m;
    phong_vec3 *pos = (phong_vec3 *)malloc(3 * sizeof(phong_vec3));
    unsigned *idx = (unsigned *)malloc(3 * sizeof(unsigned));
    int ok;
    if (!pos || !idx)
        return 0;
    pos[0] = phong_v3(0, 0, 0);
    pos[1] = phong_v3(1, 0, 0);
    pos[2] = phong_v3(0, 1, 0);
    idx[0] = 0;
    idx[1] = 1;
    idx[2] = 2;
    mesh_set(&m, pos, NULL, 3, idx, 1);
    /* the valid triangle: (1,0,0) x (0,1,0) = (0,0,1) */
    ok = phong_mesh_face_normal(&m, 0).z == 1.0f;
    ok = ok && vec3_is_zero(phong_mesh_face_normal(NULL, 0));
    ok = ok && vec3_is_zero(phong_mesh_face_normal(&m, -1));
    ok = ok && vec3_is_zero(phong_mesh_face_normal(&m, 1));
    ok = ok && vec3_is_zero(phong_mesh_face_normal(&m, 1000000));
    ok = ok && vec3_is_zero(phong_mesh_face_normal(&m, INT_MIN));
    idx[2] = 3; /* one past vertex_count */
    ok = ok && vec3_is_zero(phong_mesh_face_normal(&m, 0));
    idx[2] = 0xffffffffu;
    ok = ok && vec3_is_zero(phong_mesh_face_normal(&m, 0));
    idx[2] = 2;
    m.positions = NULL;
    ok = ok && vec3_is_zero(phong_mesh_face_normal(&m, 0));
    m.positions = pos;
    m.indices = NULL;
    ok = ok && vec3_is_zero(phong_mesh_face_normal(&m, 0));
    m.indices = idx;
    m.vertex_count = 2; /* index 2 is now out of range */
    ok = ok && vec3_is_zero(phong_mesh_face_normal(&m, 0));
    free(pos);
    free(idx);
    return ok;
}

/* phong_draw_scratch_bytes: 0 for invalid input (light_count < 0, NULL or
 * malformed mesh), and at least 1 byte for a valid one, even an empty mesh. */
static int bad_scratch_cases(void) {
    phong_mesh m;
    phong_vec3 pos[3];
    unsigned idx[3] = {0, 1, 2};
    int ok;
    memset(pos, 0, sizeof pos);
    mesh_set(&m, pos, NULL, 3, idx, 1);
    ok = phong_draw_scratch_bytes(&m, 1) > 0 && phong_draw_scratch_bytes(&m, 0) > 0;
    ok = ok && phong_draw_scratch_bytes(&m, -1) == 0 && phong_draw_scratch_bytes(&m, INT_MIN) == 0;
    ok = ok && phong_draw_scratch_bytes(NULL, 1) == 0;
    m.vertex_count = -1;
    ok = ok && phong_draw_scratch_bytes(&m, 1) == 0;
    m.vertex_count = 3;
    m.triangle_count = -1;
    ok = ok && phong_draw_scratch_bytes(&m, 1) == 0;
    m.triangle_count = 1;
    m.positions = NULL;
    ok = ok && phong_draw_scratch_bytes(&m, 1) == 0;
    m.positions = pos;
    m.indices = NULL;
    ok = ok && phong_draw_scratch_bytes(&m, 1) == 0;
    m.indices = idx;
    m.vertex_count = (1 << 26) + 1;
    ok = ok && phong_draw_scratch_bytes(&m, 1) == 0;
    memset(&m, 0, sizeof m);
    ok = ok && phong_draw_scratch_bytes(&m, 0) > 0;
    return ok;
}

/* phong_draw with a NULL target, mesh, material or lighting, or a mesh
 * without positions or indices: PHONG_ERROR_INVALID_ARGUMENT, nothing
 * drawn; phong_target_create with a NULL target too. The render state and
 * the stats may be NULL: the defaults (Phong shading computes the normals
 * itself) draw the triangle. */
static int bad_draw_cases(void) {
    phong_vec3 pos[3] = {{-0.5f, -0.5f, 0.0f}, {0.5f, -0.5f, 0.0f}, {0.0f, 0.5f, 0.0f}};
    unsigned idx[3] = {0, 1, 2};
    phong_mesh m = mesh_positions(pos, 3, idx, 1), bad;
    phong_material mat = mat_solid(1.0f, 1.0f, 1.0f);
    phong_lighting env = env_ambient();
    phong_render r = flat_render();
    phong_target t;
    const size_t centre = 3 * (4 * 8 + 4); /* pixel (4, 4), inside the triangle */
    int ok;
    if (phong_target_create(&t, 8, 8, PHONG_BUFFER_RGB | PHONG_BUFFER_DEPTH) != PHONG_OK)
        return 0;
    phong_target_clear(&t, phong_v3(0.0f, 0.0f, 0.0f), 1.0f);
    ok = phong_draw(NULL, &m, &mat, &env, &r, NULL) == PHONG_ERROR_INVALID_ARGUMENT;
    ok = ok && phong_draw(&t, NULL, &mat, &env, &r, NULL) == PHONG_ERROR_INVALID_ARGUMENT;
    ok = ok && phong_draw(&t, &m, NULL, &env, &r, NULL) == PHONG_ERROR_INVALID_ARGUMENT;
    ok = ok && phong_draw(&t, &m, &mat, NULL, &r, NULL) == PHONG_ERROR_INVALID_ARGUMENT;
    bad = m;
    bad.positions = NULL;
    ok = ok && phong_draw(&t, &bad, &mat, &env, &r, NULL) == PHONG_ERROR_INVALID_ARGUMENT;
    bad = m;
    bad.indices = NULL;
    ok = ok && phong_draw(&t, &bad, &mat, &env, &r, NULL) == PHONG_ERROR_INVALID_ARGUMENT;
    ok = ok && t.rgb[centre] == 0.0f && t.depth[centre / 3] == 1.0f;
    ok = ok && phong_target_create(NULL, 8, 8, PHONG_BUFFER_RGB) == PHONG_ERROR_INVALID_ARGUMENT;
    ok = ok && phong_draw(&t, &m, &mat, &env, NULL, NULL) == PHONG_OK;
    ok = ok && t.rgb[centre] == 1.0f;
    phong_target_destroy(&t);
    return ok;
}

/* The cases above hold, each in a child process (a failure there is a crash). */
static void test_invalid_arguments_defined(void **state) {
    (void)state;
#ifdef HAVE_FORK
    assert_int_equal(run_isolated(bad_draw_cases), 1);
    assert_int_equal(run_isolated(bad_shade_cases), 1);
    assert_int_equal(run_isolated(bad_incident_cases), 1);
    assert_int_equal(run_isolated(bad_inverse_cases), 1);
    assert_int_equal(run_isolated(bad_face_normal_cases), 1);
    assert_int_equal(run_isolated(bad_scratch_cases), 1);
#else
    assert_true(bad_draw_cases() && bad_shade_cases() && bad_incident_cases() &&
                bad_inverse_cases() && bad_face_normal_cases() && bad_scratch_cases());
#endif
}

/* ---- opt-outs -------------------------------------------------------------------------------- */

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
        cmocka_unit_test(test_lighting_defaults_zeroed),
        cmocka_unit_test(test_zeroed_defaults),
        cmocka_unit_test(test_job_desc_defaults_one_tile),
        cmocka_unit_test(test_render_defaults_fields),
        cmocka_unit_test(test_render_defaults_draw_like_zero),
        cmocka_unit_test(test_phongdef_override),
        cmocka_unit_test(test_error_strings),
        cmocka_unit_test(test_invalid_arguments_defined),
        cmocka_unit_test(test_no_raster),
        cmocka_unit_test(test_no_stdio),
        cmocka_unit_test(test_no_obj),
        cmocka_unit_test(test_no_png),
        cmocka_unit_test(test_no_spot),
        cmocka_unit_test(test_no_cone),
        cmocka_unit_test(test_no_attenuation),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
