/* test_extreme.c - extreme targets and sizes, non-finite input and finite
 * input that overflows, and the numeric guarantee for any finite input (no
 * NaN or Inf out). Invalid arguments: test_usage.c.
 *
 * Each test states the exact behaviour expected: the manual's EXTREME INPUT
 * and ERRORS sections in phong.h (nothing is written outside the target; a
 * non-finite triangle is skipped and counted; non-finite state is
 * rejected).
 *
 * Memory: the largest target that is allocated is 16384 x 16 (and 16 x
 * 16384) with float RGB and depth, 4 MiB. A full 16384 x 16384 target needs
 * at least 1 GiB (RGBA8 or depth), more than CI with sanitizers should take
 * (the budget here is 256 MiB), so the 16384 x 16384 case draws into a
 * target of that size with no buffers at all (the draw still rasterizes
 * every row and counts the fragments) and checks the size limits that are
 * decided before any allocation.
 *
 * The cases that may crash run in a child process (test_fork.h) and skip
 * where PHONG_TEST_NO_FORK is set. Run one test or a few: test_extreme
 * 'test_target*' (a cmocka filter). */
#include "test_fork.h"

#include "test_draw.h"

/* ---- targets and sizes ----------------------------------------------------------------------- */

/* 1 x 1: a triangle over the pixel centre draws it once; one beside it does
 * not touch it. */
static void test_target_1x1(void **state) {
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[6];
    unsigned idx[6] = {0, 1, 2, 3, 4, 5};
    scene sc;
    phong_render r = render_default();
    phong_stats st;
    int s;
    (void)state;
    scene_init(&sc);
    pos[0] = phong_v3(-1, -1, 0);
    pos[1] = phong_v3(1, -1, 0);
    pos[2] = phong_v3(0, 1, 0);
    pos[3] = phong_v3(0.1f, 0.1f, 0); /* beside the centre (0, 0) */
    pos[4] = phong_v3(1, 0.1f, 0);
    pos[5] = phong_v3(1, 1, 0);
    for (s = PHONG_SHADING_FLAT; s <= PHONG_SHADING_PHONG; s++) {
        tgt_make(&t, 1, 1, ALL_BUFS);
        r.shading = (phong_shading)s;
        mesh_set(&mesh, pos + 3, NULL, 3, idx, 1);
        memset(&st, 0, sizeof st);
        assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, &r, &st), PHONG_OK);
        assert_int_equal(st.pixels, 0);
        assert_int_equal(count_written(&t), 0);
        mesh_set(&mesh, pos, NULL, 6, idx, 2);
        assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, &r, &st), PHONG_OK);
        assert_int_equal(st.pixels, 1);
        assert_int_equal(count_written(&t), 1);
        assert_true(rgb_all_finite(&t));
        assert_true(t.depth[0] >= 0.0f && t.depth[0] <= 1.0f);
        phong_target_destroy(&t);
    }
}

/* 16384 x 16 and 16 x 16384 (the largest width and height): a huge quad
 * covers every pixel exactly once, the last one included. */
static void test_target_max_width_height(void **state) {
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[4];
    unsigned idx[6] = {0, 1, 2, 0, 2, 3};
    scene sc;
    int k;
    (void)state;
    scene_init(&sc);
    pos[0] = phong_v3(-1e9f, -1e9f, 0);
    pos[1] = phong_v3(1e9f, -1e9f, 0);
    pos[2] = phong_v3(1e9f, 1e9f, 0);
    pos[3] = phong_v3(-1e9f, 1e9f, 0);
    mesh_set(&mesh, pos, NULL, 4, idx, 2);
    for (k = 0; k < 2; k++) {
        int w = k ? 16 : PHONG_MAX_TARGET_SIZE, h = k ? PHONG_MAX_TARGET_SIZE : 16;
        assert_int_equal(phong_target_create(&t, w, h, PHONG_BUFFER_RGB | PHONG_BUFFER_DEPTH),
                         PHONG_OK);
        assert_int_equal(draw_count(&t, &mesh, &sc, PHONG_SHADING_FLAT), (long)w * h);
        assert_int_equal(count_written(&t), (long)w * h);
        assert_true(px_written(&t, npix(&t) - 1));
        assert_true(rgb_all_finite(&t));
        phong_target_destroy(&t);
    }
}

/* 16384 x 16384 without buffers (no memory: see the top comment): the draw
 * accepts the size, walks all 2^28 pixels of a screen-covering quad and
 * counts each once; with a scissor tile in the far corner it counts the
 * tile. */
static void test_target_16384_squared(void **state) {
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[4], nrm[4];
    unsigned idx[6] = {0, 1, 2, 0, 2, 3};
    scene sc;
    phong_render r = render_default();
    phong_stats st;
    int k;
    (void)state;
    scene_init(&sc);
    memset(&t, 0, sizeof t);
    t.width = t.height = PHONG_MAX_TARGET_SIZE;
    pos[0] = phong_v3(-1e9f, -1e9f, 0);
    pos[1] = phong_v3(1e9f, -1e9f, 0);
    pos[2] = phong_v3(1e9f, 1e9f, 0);
    pos[3] = phong_v3(-1e9f, 1e9f, 0);
    for (k = 0; k < 4; k++)
        nrm[k] = phong_v3(0, 0, 1);
    mesh_set(&mesh, pos, nrm, 4, idx, 2);
    r.shading = PHONG_SHADING_FLAT;
    memset(&st, 0, sizeof st);
    assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, &r, &st), PHONG_OK);
    assert_int_equal(st.pixels, (long)PHONG_MAX_TARGET_SIZE * PHONG_MAX_TARGET_SIZE);
    r.shading = PHONG_SHADING_PHONG;
    r.x0 = r.y0 = PHONG_MAX_TARGET_SIZE - 37;
    r.x1 = r.y1 = PHONG_MAX_TARGET_SIZE;
    memset(&st, 0, sizeof st);
    assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, &r, &st), PHONG_OK);
    assert_int_equal(st.pixels, 37 * 37);
    phong_target_clear(&t, v3s(1.0f), 1.0f); /* no buffers: nothing to do, no crash */
}

/* Sizes: 0, negative, above PHONG_MAX_TARGET_SIZE are PHONG_ERROR_BAD_SIZE
 * (decided before any allocation; the target is zeroed); unknown buffer bits
 * are PHONG_ERROR_INVALID_ARGUMENT; phong_draw refuses a target of a bad
 * size without touching its buffers; phong_target_clear ignores it. */
static void test_target_bad_sizes(void **state) {
    static const int bad[][2] = {{0, 0},
                                 {0, 1},
                                 {1, 0},
                                 {-1, 1},
                                 {1, -1},
                                 {-16384, -16384},
                                 {INT_MIN, 1},
                                 {1, INT_MIN},
                                 {INT_MAX, 1},
                                 {1, INT_MAX},
                                 {INT_MAX, INT_MAX},
                                 {16385, 1},
                                 {1, 16385},
                                 {16385, 16385},
                                 {65536, 65536}};
    phong_target t;
    float px[3] = {SENT_RGB, SENT_RGB, SENT_RGB};
    phong_mesh mesh;
    phong_vec3 pos[3];
    unsigned idx[3] = {0, 1, 2};
    scene sc;
    size_t i;
    (void)state;
    scene_init(&sc);
    pos[0] = phong_v3(-1, -1, 0);
    pos[1] = phong_v3(1, -1, 0);
    pos[2] = phong_v3(0, 1, 0);
    mesh_set(&mesh, pos, NULL, 3, idx, 1);
    for (i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        memset(&t, 0x7f, sizeof t);
        assert_int_equal(phong_target_create(&t, bad[i][0], bad[i][1], ALL_BUFS),
                         PHONG_ERROR_BAD_SIZE);
        assert_true(t.width == 0 && t.height == 0 && !t.rgb && !t.rgba8 && !t.depth);
        phong_target_destroy(&t);
        /* a caller-made target of that size, with a one-pixel buffer that must stay untouched */
        t.width = bad[i][0];
        t.height = bad[i][1];
        t.rgb = px;
        assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, NULL, NULL), PHONG_ERROR_BAD_SIZE);
        phong_target_clear(&t, v3s(1.0f), 1.0f);
        assert_true(px[0] == SENT_RGB && px[1] == SENT_RGB && px[2] == SENT_RGB);
    }
    assert_int_equal(phong_target_create(&t, 4, 4, 8u), PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_target_create(&t, 4, 4, 0u), PHONG_OK); /* no buffers is valid */
    phong_target_destroy(&t);
}

/* Mesh generator sizes that would overflow int or exceed the vertex limit:
 * PHONG_ERROR_BAD_SIZE before any allocation, the mesh zeroed. */
static void test_mesh_generator_bad_sizes(void **state) {
    phong_mesh m;
    (void)state;
    memset(&m, 0x7f, sizeof m);
    assert_int_equal(phong_mesh_sphere(&m, INT_MAX, INT_MAX), PHONG_ERROR_BAD_SIZE);
    assert_true(!m.positions && !m.indices && m.vertex_count == 0 && m.triangle_count == 0);
    assert_int_equal(phong_mesh_sphere(&m, 8192, 8192), PHONG_ERROR_BAD_SIZE);
    assert_int_equal(phong_mesh_sphere(&m, 2, 2), PHONG_ERROR_BAD_SIZE);
    assert_int_equal(phong_mesh_sphere(&m, 3, INT_MIN), PHONG_ERROR_BAD_SIZE);
    assert_int_equal(phong_mesh_plane(&m, INT_MAX, 1), PHONG_ERROR_BAD_SIZE);
    assert_int_equal(phong_mesh_plane(&m, 1, INT_MAX), PHONG_ERROR_BAD_SIZE);
    assert_int_equal(phong_mesh_plane(&m, 0, 1), PHONG_ERROR_BAD_SIZE);
    assert_int_equal(phong_mesh_plane(&m, -5, -5), PHONG_ERROR_BAD_SIZE);
    assert_int_equal(phong_mesh_torus(&m, 1.0f, 0.25f, INT_MAX, INT_MAX), PHONG_ERROR_BAD_SIZE);
    assert_int_equal(phong_mesh_torus(&m, 1.0f, 0.25f, 8192, 8192), PHONG_ERROR_BAD_SIZE);
    assert_true(!m.positions && !m.indices && m.vertex_count == 0 && m.triangle_count == 0);
    phong_mesh_free(&m);
}

#ifdef HAVE_FORK
static int draw_triangle_count_overflow(void) {
    phong_target t;
    phong_mesh mesh;
    phong_vec3 pos[3];
    unsigned idx[3] = {0, 1, 2};
    scene sc;
    float px[3];
    phong_error e;
    scene_init(&sc);
    memset(&t, 0, sizeof t);
    t.width = t.height = 1;
    t.rgb = px;
    pos[0] = phong_v3(-1, -1, 0);
    pos[1] = phong_v3(1, -1, 0);
    pos[2] = phong_v3(0, 1, 0);
    /* 3 * triangle_count overflows int; the draw must not read 3 * 715827883 indices */
    mesh_set(&mesh, pos, NULL, 3, idx, INT_MAX / 3 + 1);
    e = phong_draw(&t, &mesh, &sc.mat, &sc.env, NULL, NULL);
    if (e != PHONG_ERROR_INVALID_ARGUMENT && e != PHONG_ERROR_BAD_SIZE) {
        fprintf(stderr, "triangle_count INT_MAX/3+1: got %s\n", phong_error_string(e));
        return 0;
    }
    return 1;
}
#endif

/* triangle_count so large that 3 * triangle_count overflows int: rejected
 * (PHONG_ERROR_INVALID_ARGUMENT, or PHONG_ERROR_BAD_SIZE) before any index
 * is read. Run in a child process, since the failure mode is a crash. */
static void test_triangle_count_overflow(void **state) {
    (void)state;
#ifdef HAVE_FORK
    assert_int_equal(run_isolated(draw_triangle_count_overflow), 1);
#else
    skip();
#endif
}

/* ---- non-finite input ------------------------------------------------------------------------ */

/* Four triangles in the four quadrants of a 32 x 32 target, 3 vertices each. */
static void quadrant_mesh(phong_vec3 *pos, phong_vec3 *nrm, phong_vec3 *col, unsigned *idx) {
    int q, k;
    for (q = 0; q < 4; q++) {
        double ox = (q & 1) ? 16.0 : 0.0, oy = (q & 2) ? 16.0 : 0.0;
        pos[3 * q] = px2ndc(32, 32, ox + 1.25, oy + 14.5);
        pos[3 * q + 1] = px2ndc(32, 32, ox + 14.75, oy + 14.0);
        pos[3 * q + 2] = px2ndc(32, 32, ox + 7.5, oy + 1.25);
        for (k = 0; k < 3; k++) {
            nrm[3 * q + k] = phong_v3(0.1f * (float)k, 0.2f, 1.0f);
            col[3 * q + k] = phong_v3(0.2f, 0.3f * (float)(k + 1), 0.9f);
            idx[3 * q + k] = (unsigned)(3 * q + k);
        }
    }
}

/* Finite input whose perspective divide leaves float: a projection of
 * denormal or tiny entries makes w so small that 1/w, or a varying times it,
 * passes 1e24 (1/w itself is Inf in float at w = 1e-40). The planes of such
 * a triangle would overflow and its pixels be NaN: it is counted non-finite
 * and nothing is written, in Gouraud and Phong shading, perspective and
 * affine, with vertex colours. */
static void test_perspective_overflow_skipped(void **state) {
    static const float ws[] = {1e-40f, 1e-30f, 3e-25f};
    phong_vec3 pos[3], col[3];
    unsigned idx[3] = {0, 1, 2};
    int k, s, aff;
    (void)state;
    pos[0] = phong_v3(-5, -5, 0);
    pos[1] = phong_v3(5, -4.9f, 0);
    pos[2] = phong_v3(-4, 4, 0);
    col[0] = phong_v3(0, 0, 0);
    col[1] = phong_v3(1, 1, 1);
    col[2] = phong_v3(0, 1, 0);
    for (k = 0; k < 3; k++)
        for (s = PHONG_SHADING_GOURAUD; s <= PHONG_SHADING_PHONG; s++)
            for (aff = 0; aff < 2; aff++) {
                phong_target t;
                phong_mesh m = phong_mesh_defaults();
                phong_material mat = phong_material_plastic();
                phong_lighting env = phong_lighting_defaults();
                phong_render r = phong_render_defaults();
                phong_stats st = phong_stats_defaults();
                size_t i, n = 16 * 16 * 3;
                m.vertex_count = 3;
                m.triangle_count = 1;
                m.positions = pos;
                m.colors = col;
                m.indices = idx;
                env.ambient = phong_v3(1, 1, 1);
                r.shading = (phong_shading)s;
                r.flags = aff ? PHONG_AFFINE : 0u;
                r.model = r.view = phong_mat4_identity();
                memset(&r.projection, 0, sizeof r.projection);
                r.projection.m[0] = r.projection.m[5] = r.projection.m[10] = ws[k] * 0.1f;
                r.projection.m[15] = ws[k];
                assert_int_equal(
                    phong_target_create(&t, 16, 16,
                                        PHONG_BUFFER_RGB | PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH),
                    PHONG_OK);
                phong_target_clear(&t, phong_v3(0.25f, 0.25f, 0.25f), 1.0f);
                assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, &st), PHONG_OK);
                for (i = 0; i < n; i++) /* affine: no divide, the varyings small: drawn */
                    assert_true(aff ? t.rgb[i] - t.rgb[i] == 0.0f : t.rgb[i] == 0.25f);
                assert_int_equal(st.non_finite, aff ? 0 : 1);
                assert_true(aff ? st.pixels > 0 : st.pixels == 0);
                phong_target_destroy(&t);
            }
}

/* A case of the rule above that a random search of such projections found:
 * Phong, vertex colours, plastic, ambient 1, no light, w about 3.6e-39: the
 * triangle is counted non-finite and the float RGB buffer gets no NaN. */
static void test_perspective_overflow_found_case(void **state) {
    phong_vec3 pos[3], col[3];
    unsigned idx[3] = {0, 1, 2};
    phong_target t;
    phong_mesh m = phong_mesh_defaults();
    phong_material mat = phong_material_plastic();
    phong_lighting env = phong_lighting_defaults();
    phong_render r = phong_render_defaults();
    phong_stats st = phong_stats_defaults();
    int i;
    (void)state;
    pos[0] = phong_v3(0x1.891c74p+2f, -0x1.f622b8p+1f, 0x1.0ceebp-2f);
    pos[1] = phong_v3(0x1.af948p+0f, 0x1.08d9b4p+3f, -0x1.f1e188p-1f);
    pos[2] = phong_v3(-0x1.1ad668p+1f, 0x1.d7b108p+1f, -0x1.c7896p-4f);
    col[0] = phong_v3(0x1.a81428p-1f, 0x1.a0791cp-1f, 0x1.8ea12p-3f);
    col[1] = phong_v3(0x1.ce960ap-1f, 0x1.61d09cp-2f, 0x1.1ab9cp-2f);
    col[2] = phong_v3(0x1.5473a8p-2f, 0x1.e78898p-1f, 0x1.869ee4p-1f);
    m.vertex_count = 3;
    m.triangle_count = 1;
    m.positions = pos;
    m.colors = col;
    m.indices = idx;
    env.ambient = phong_v3(1, 1, 1);
    r.shading = PHONG_SHADING_PHONG;
    r.model = r.view = phong_mat4_identity();
    r.model.m[0] = r.model.m[5] = 0x1.701ddp-2f;
    memset(&r.projection, 0, sizeof r.projection);
    r.projection.m[0] = 0x1.e1c8p-131f;
    r.projection.m[5] = 0x1.d49a4p-131f;
    r.projection.m[10] = 0x1.f2df8p-132f;
    r.projection.m[15] = 0x1.37cbcp-128f;
    assert_int_equal(
        phong_target_create(&t, 16, 16, PHONG_BUFFER_RGB | PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH),
        PHONG_OK);
    phong_target_clear(&t, phong_v3(0, 0, 0), 1.0f);
    assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, &st), PHONG_OK);
    for (i = 0; i < 16 * 16 * 3; i++)
        assert_true(t.rgb[i] - t.rgb[i] == 0.0f);
    assert_int_equal(st.non_finite, 1);
    phong_target_destroy(&t);
}

/* NaN or Inf in one vertex's position, normal or colour: the triangles using
 * it are skipped and counted in stats.non_finite; the others are drawn
 * exactly as if the bad triangle were not in the mesh (the target is
 * compared bit for bit), in every shading mode, with and without normals. */
static void test_non_finite_vertex_skipped(void **state) {
    phong_vec3 pos[12], nrm[12], col[12];
    unsigned idx[12], idx_ref[9];
    float bads[3];
    scene sc;
    int s, which, b, comp, withn, failures = 0;
    (void)state;
    scene_init(&sc);
    bads[0] = NAN;
    bads[1] = INFINITY;
    bads[2] = -INFINITY;
    quadrant_mesh(pos, nrm, col, idx);
    memcpy(idx_ref, idx, 6 * sizeof(unsigned));
    memcpy(idx_ref + 6, idx + 9, 3 * sizeof(unsigned)); /* without triangle 2 */
    for (withn = 0; withn < 2; withn++)
        for (which = 0; which < 3; which++) /* position, normal, colour */
            for (b = 0; b < 3; b++)
                for (comp = 0; comp < 3; comp++)
                    for (s = PHONG_SHADING_FLAT; s <= PHONG_SHADING_PHONG; s++) {
                        phong_target ref, t;
                        phong_mesh mesh;
                        phong_render r = render_default();
                        phong_stats st;
                        phong_vec3 bp[12], bn[12], bc[12];
                        float *f;
                        int unused;
                        if (which == 1 && !withn)
                            continue;
                        memcpy(bp, pos, sizeof bp);
                        memcpy(bn, nrm, sizeof bn);
                        memcpy(bc, col, sizeof bc);
                        f = which == 0 ? &bp[7].x : which == 1 ? &bn[7].x : &bc[7].x;
                        f[comp] = bads[b];
                        /* flat shading does not use vertex normals: a bad one changes nothing */
                        unused = which == 1 && s == PHONG_SHADING_FLAT;
                        r.shading = (phong_shading)s;
                        tgt_make(&ref, 32, 32, ALL_BUFS);
                        tgt_make(&t, 32, 32, ALL_BUFS);
                        mesh_set(&mesh, pos, withn ? nrm : NULL, 12, unused ? idx : idx_ref,
                                 unused ? 4 : 3);
                        mesh.colors = col;
                        assert_int_equal(phong_draw(&ref, &mesh, &sc.mat, &sc.env, &r, NULL),
                                         PHONG_OK);
                        mesh_set(&mesh, bp, withn ? bn : NULL, 12, idx, 4);
                        mesh.colors = bc;
                        memset(&st, 0, sizeof st);
                        if (phong_draw(&t, &mesh, &sc.mat, &sc.env, &r, &st) != PHONG_OK ||
                            st.non_finite != (unused ? 0 : 1) || !tgt_equal(&t, &ref)) {
                            print_error("bad %s[7].%c = %g, shading %d, normals %d: "
                                        "non_finite %ld, same pixels %d\n",
                                        which == 0   ? "position"
                                        : which == 1 ? "normal"
                                                     : "colour",
                                        'x' + comp, (double)bads[b], s, withn, st.non_finite,
                                        tgt_equal(&t, &ref));
                            failures++;
                        }
                        assert_int_equal(st.triangles, 4);
                        phong_target_destroy(&ref);
                        phong_target_destroy(&t);
                    }
    assert_int_equal(failures, 0);
}

/* A vertex colour above the validated bound (1e6) is treated like a
 * non-finite one: the triangle is skipped and counted in stats.non_finite. */
static void test_vertex_color_out_of_range_skipped(void **state) {
    phong_vec3 pos[12], nrm[12], col[12];
    unsigned idx[12];
    phong_target t;
    phong_mesh mesh;
    phong_stats st;
    scene sc;
    (void)state;
    scene_init(&sc);
    quadrant_mesh(pos, nrm, col, idx);
    col[4].y = 2e6f;
    col[10].z = -1.0f;
    mesh_set(&mesh, pos, nrm, 12, idx, 4);
    mesh.colors = col;
    tgt_make(&t, 32, 32, ALL_BUFS);
    memset(&st, 0, sizeof st);
    assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, NULL, &st), PHONG_OK);
    assert_int_equal(st.non_finite, 2);
    assert_true(rgb_all_finite(&t));
    phong_target_destroy(&t);
}

/* Finite input that overflows in the transform (positions 1e30 through a
 * scale of 1e30): the triangle is skipped and counted, the rest drawn. */
static void test_transform_overflow_skipped(void **state) {
    phong_vec3 pos[12], nrm[12], col[12];
    unsigned idx[12];
    phong_target t;
    phong_mesh mesh;
    phong_stats st;
    phong_render r = render_default();
    scene sc;
    int s;
    (void)state;
    scene_init(&sc);
    quadrant_mesh(pos, nrm, col, idx);
    pos[5] = phong_v3(1e30f, 1e30f, 0.0f);
    r.model = phong_mat4_scale(phong_v3(1e10f, 1e10f, 1.0f));
    r.projection = phong_mat4_scale(phong_v3(1e-10f, 1e-10f, 1.0f));
    for (s = PHONG_SHADING_FLAT; s <= PHONG_SHADING_PHONG; s++) {
        r.shading = (phong_shading)s;
        mesh_set(&mesh, pos, nrm, 12, idx, 4);
        tgt_make(&t, 32, 32, ALL_BUFS);
        memset(&st, 0, sizeof st);
        assert_int_equal(phong_draw(&t, &mesh, &sc.mat, &sc.env, &r, &st), PHONG_OK);
        assert_int_equal(st.non_finite, 1);
        assert_true(st.pixels > 0);
        assert_true(rgb_all_finite(&t));
        phong_target_destroy(&t);
    }
}

/* Singular and near-singular model matrices (a sphere flattened to a disc by
 * a scale of (1, 0, 1), seen from above; one squashed by 1e-39 in x, seen
 * from +x): flat, Gouraud and Phong shading draw, cover the same pixels, and
 * a job begins and draws them as phong_draw does. */
static void test_singular_model_matrix(void **state) {
    phong_mesh sphere;
    scene sc;
    int k, s, i;
    (void)state;
    scene_init(&sc);
    assert_int_equal(phong_mesh_sphere(&sphere, 24, 12), PHONG_OK);
    for (k = 0; k < 2; k++) {
        phong_render r = render_default();
        phong_target t[3], jt;
        phong_job *job;
        long lit = 0;
        r.model = phong_mat4_scale(k == 0 ? phong_v3(1, 0, 1) : phong_v3(1e-39f, 1, 1));
        r.view = k == 0
                     ? phong_mat4_look_at(phong_v3(0, 3, 0), phong_v3(0, 0, 0), phong_v3(0, 0, -1))
                     : phong_mat4_look_at(phong_v3(3, 0, 0), phong_v3(0, 0, 0), phong_v3(0, 1, 0));
        r.projection = phong_mat4_perspective(0.9f, 1.0f, 0.5f, 10.0f);
        r.cull = PHONG_CULL_NONE;
        for (s = 0; s < 3; s++) {
            phong_stats st;
            memset(&st, 0, sizeof st);
            r.shading = (phong_shading)(PHONG_SHADING_FLAT + s);
            tgt_make(&t[s], 48, 48, ALL_BUFS);
            assert_int_equal(phong_draw(&t[s], &sphere, &sc.mat, &sc.env, &r, &st), PHONG_OK);
            assert_true(rgb_all_finite(&t[s]));
            assert_int_equal(st.non_finite, 0);
        }
        for (i = 0; i < 48 * 48; i++) {
            int c = t[0].depth[i] < 1.0f;
            lit += c;
            assert_int_equal(t[1].depth[i] < 1.0f, c);
            assert_int_equal(t[2].depth[i] < 1.0f, c);
        }
        assert_true(lit > 300); /* the disc is drawn */
        tgt_make(&jt, 48, 48, ALL_BUFS);
        assert_int_equal(phong_job_begin(&job, &jt, &sphere, &sc.mat, &sc.env, &r, NULL), PHONG_OK);
        assert_int_equal(phong_job_vertices(job, 0), PHONG_OK);
        assert_int_equal(phong_job_triangles(job, 0), PHONG_OK);
        assert_int_equal(phong_job_tile(job, 0), PHONG_OK);
        phong_job_end(job, NULL);
        assert_memory_equal(jt.rgba8, t[2].rgba8, (size_t)4 * 48 * 48);
        phong_target_destroy(&jt);
        for (s = 0; s < 3; s++)
            phong_target_destroy(&t[s]);
    }
    phong_mesh_free(&sphere);
}

/* NaN, Inf or -Inf in a matrix, any float field of a light, the material
 * or the environment: phong_lighting_validate returns PHONG_ERROR_NON_FINITE
 * for the lighting (PHONG_OK with the same lighting beside a bad matrix), and
 * the draw returns PHONG_ERROR_NON_FINITE and touches no pixel. */
static void test_non_finite_state_rejected(void **state) {
    float bads[3];
    phong_vec3 pos[12], nrm[12], col[12];
    unsigned idx[12];
    scene sc;
    int b, k;
    (void)state;
    bads[0] = NAN;
    bads[1] = INFINITY;
    bads[2] = -INFINITY;
    quadrant_mesh(pos, nrm, col, idx);
    for (b = 0; b < 3; b++)
        for (k = 0; k < 3 * 16 + 16 + 6 + 4; k++) {
            phong_target t;
            phong_mesh mesh;
            phong_render r = render_default();
            phong_light lights[2];
            phong_lighting env;
            phong_material mat;
            float x = bads[b];
            scene_init(&sc);
            lights[0] = sc.light;
            lights[1] = phong_light_spot(phong_v3(0, 0, 3), phong_v3(0, 0, -1), 4, v3s(1), 1);
            lights[1].beam |= PHONG_BEAM_CONE;
            lights[1].cone_angle = 0.5f;
            lights[1].attenuation = PHONG_ATTEN_QUADRATIC;
            lights[1].c1 = 1.0f;
            env = sc.env;
            env.lights = lights;
            env.light_count = 2;
            mat = sc.mat;
            r.model = phong_mat4_identity();
            r.view = phong_mat4_identity();
            r.projection = phong_mat4_identity();
            if (k < 16)
                r.model.m[k] = x;
            else if (k < 32)
                r.view.m[k - 16] = x;
            else if (k < 48)
                r.projection.m[k - 32] = x;
            else if (k < 64) {
                phong_light *L = &lights[1];
                float *fs[16];
                fs[0] = &L->color.x;
                fs[1] = &L->color.y;
                fs[2] = &L->color.z;
                fs[3] = &L->intensity;
                fs[4] = &L->direction.x;
                fs[5] = &L->direction.y;
                fs[6] = &L->position.x;
                fs[7] = &L->position.z;
                fs[8] = &L->axis.y;
                fs[9] = &L->axis.z;
                fs[10] = &L->spot_exponent;
                fs[11] = &L->cone_angle;
                fs[12] = &L->atten;
                fs[13] = &L->c1;
                fs[14] = &L->c2;
                fs[15] = &L->c3;
                *fs[k - 48] = x;
            } else if (k < 70) {
                float *fs[6];
                fs[0] = &mat.cd.x;
                fs[1] = &mat.cs.z;
                fs[2] = &mat.m;
                fs[3] = &mat.ka;
                fs[4] = &mat.kd;
                fs[5] = &mat.ks;
                *fs[k - 64] = x;
            } else if (k == 70) {
                env.ambient.y = x;
            } else if (k == 71) {
                lights[0].direction.z = x; /* the directional light */
            } else if (k == 72) {
                lights[0].color.x = x;
            } else {
                lights[0].intensity = x;
            }
            tgt_make(&t, 32, 32, ALL_BUFS);
            mesh_set(&mesh, pos, nrm, 12, idx, 4);
            assert_int_equal(phong_lighting_validate(&env, &mat),
                             k < 48 ? PHONG_OK : PHONG_ERROR_NON_FINITE);
            if (phong_draw(&t, &mesh, &mat, &env, &r, NULL) != PHONG_ERROR_NON_FINITE ||
                count_written(&t) != 0) {
                print_error("case %d value %g: not rejected, %ld pixels written\n", k, (double)x,
                            count_written(&t));
                fail();
            }
            phong_target_destroy(&t);
        }
}

/* ---- any finite input ------------------------------------------------------------------------ */

/* A finite float from a table of extreme and ordinary values. */
static float rng_float(uint32_t *s) {
    static const float table[] = {0.0f,    -0.0f,           1.0f,  -1.0f,  0.5f,   -0.5f,   2.0f,
                                  1e-30f,  -1e-30f,         1e30f, -1e30f, 1e9f,   -1e9f,   1e-45f,
                                  -1e-45f, 1.17549435e-38f, 1e6f,  -1e6f,  1e-6f,  3.0f,    -3.0f,
                                  0.1f,    -0.1f,           1e15f, -1e15f, 1e-15f, 16384.0f};
    uint32_t r = rng_next(s);
    if (r % 3 == 0)
        return table[(r / 3) % (sizeof table / sizeof table[0])];
    return (float)((double)(rng_next(s) % 20001u) / 1000.0 - 10.0);
}

static float rng_coef(uint32_t *s) {
    float f = fabsf(rng_float(s));
    return f > 1e6f ? 1e6f : f;
}

static phong_vec3 rng_vec3(uint32_t *s) {
    float x = rng_float(s), y = rng_float(s);
    return phong_v3(x, y, rng_float(s));
}

static phong_mat4 rng_matrix(uint32_t *s) {
    phong_mat4 m;
    uint32_t kind = rng_next(s) % 6u;
    int i;
    if (kind == 0)
        return phong_mat4_identity();
    if (kind == 1) {
        float zn = rng_coef(s) + 1e-30f;
        return phong_mat4_perspective(0.3f + (float)(rng_next(s) % 250u) / 100.0f, 1.3f, zn,
                                      zn * (1.0f + rng_coef(s)) + 1.0f);
    }
    if (kind == 2) {
        float sx = rng_float(s), sy = rng_float(s), sz = rng_float(s);
        if (sx == 0.0f || sy == 0.0f || sz == 0.0f)
            return phong_mat4_identity();
        return phong_mat4_scale(phong_v3(sx, sy, sz));
    }
    if (kind == 3) {
        phong_vec3 eye = rng_vec3(s), ctr = rng_vec3(s);
        return phong_mat4_look_at(eye, ctr, phong_v3(0, 1, 0));
    }
    if (kind == 4)
        return phong_mat4_translate(rng_vec3(s));
    for (i = 0; i < 16; i++)
        m.m[i] = rng_float(s);
    return m;
}

/* Random finite scenes of extreme values (denormals, 1e-30, 1e30, 1e9,
 * 1e15, exponents 0 to 1e6, all light kinds, all modes and flags): a draw
 * that succeeds writes no NaN or Inf and only depths in [0, 1]; a valid
 * environment shades finite, non-negative colours. */
static void test_no_nan_from_finite_input(void **state) {
    enum { W = 24, H = 20, NV = 9, NT = 6 };
    uint32_t seed = 2024u;
    phong_target t;
    int it, drawn = 0, with_pixels = 0;
    (void)state;
    assert_int_equal(phong_target_create(&t, W, H, ALL_BUFS), PHONG_OK);
    for (it = 0; it < 1500; it++) {
        phong_vec3 pos[NV], nrm[NV], col[NV];
        unsigned idx[3 * NT];
        phong_light lights[3];
        phong_lighting env;
        phong_material mat;
        phong_mesh mesh;
        phong_render r = render_default();
        phong_stats st;
        phong_error e;
        int k;
        for (k = 0; k < NV; k++) {
            pos[k] = rng_vec3(&seed);
            if (rng_next(&seed) % 2u) /* keep some on screen */
                pos[k] = phong_v3((float)(rng_next(&seed) % 200u) / 100.0f - 1.0f,
                                  (float)(rng_next(&seed) % 200u) / 100.0f - 1.0f,
                                  (float)(rng_next(&seed) % 200u) / 100.0f - 1.5f);
            nrm[k] = rng_vec3(&seed);
            col[k] = phong_v3(rng_coef(&seed), rng_coef(&seed), rng_coef(&seed));
        }
        for (k = 0; k < 3 * NT; k++)
            idx[k] = rng_next(&seed) % NV;
        memset(&env, 0, sizeof env);
        env.light_count = (int)(rng_next(&seed) % 4u);
        for (k = 0; k < env.light_count; k++) {
            phong_light *L = &lights[k];
            memset(L, 0, sizeof *L);
            L->type = (phong_light_type)(rng_next(&seed) % 2u);
            L->color = phong_v3(rng_coef(&seed), rng_coef(&seed), rng_coef(&seed));
            L->intensity = rng_coef(&seed);
            L->direction = rng_vec3(&seed);
            L->position = rng_vec3(&seed);
            L->beam = rng_next(&seed) % 4u;
            L->axis = rng_vec3(&seed);
            L->spot_exponent = rng_coef(&seed);
            L->cone_angle = (float)(rng_next(&seed) % 315u) / 100.0f;
            L->attenuation = (phong_attenuation)(rng_next(&seed) % 3u);
            L->atten = rng_coef(&seed);
            L->c1 = rng_coef(&seed);
            L->c2 = rng_coef(&seed);
            L->c3 = rng_coef(&seed);
        }
        env.lights = lights;
        env.ambient = phong_v3(rng_coef(&seed), rng_coef(&seed), rng_coef(&seed));
        env.viewer = (phong_viewer)(rng_next(&seed) % 2u);
        env.specular = (phong_specular)(rng_next(&seed) % 2u);
        env.two_sided = (int)(rng_next(&seed) % 2u);
        env.eye = rng_vec3(&seed);
        env.view_direction = rng_vec3(&seed);
        mat.cd = phong_v3(rng_coef(&seed), rng_coef(&seed), rng_coef(&seed));
        mat.cs = phong_v3(rng_coef(&seed), rng_coef(&seed), rng_coef(&seed));
        mat.m = rng_coef(&seed);
        mat.ka = rng_coef(&seed);
        mat.kd = rng_coef(&seed);
        mat.ks = rng_coef(&seed);
        mat.ca = it % 2 ? phong_v3(rng_coef(&seed), rng_coef(&seed), rng_coef(&seed))
                        : phong_v3(0.0f, 0.0f, 0.0f);
        assert_int_equal(phong_lighting_validate(&env, &mat), PHONG_OK);
        for (k = 0; k < 4; k++)
            assert_true(
                vec3_nonneg_finite(phong_shade(&env, &mat, rng_vec3(&seed), rng_vec3(&seed))));
        if (it % 3 != 0) { /* mostly the camera setups people use */
            r.view = phong_mat4_look_at(phong_v3(0.3f, 0.2f, 3.0f), phong_v3(0, 0, 0),
                                        phong_v3(0, 1, 0));
            r.projection = phong_mat4_perspective(0.9f, 1.2f, 0.1f, 100.0f);
            if (it % 3 == 2)
                r.model = rng_matrix(&seed);
        } else {
            r.model = rng_matrix(&seed);
            r.view = rng_matrix(&seed);
            r.projection = rng_matrix(&seed);
        }
        r.shading = (phong_shading)(rng_next(&seed) % 4u);
        r.cull = (phong_cull)(rng_next(&seed) % 3u);
        r.flags = rng_next(&seed) % 16u;
        mesh_set(&mesh, pos, rng_next(&seed) % 4u ? nrm : NULL, NV, idx, NT);
        mesh.colors = rng_next(&seed) % 3u ? NULL : col;
        tgt_sentinel(&t);
        memset(&st, 0, sizeof st);
        e = phong_draw(&t, &mesh, &mat, &env, &r, &st);
        if (e != PHONG_OK) {
            /* only a singular model-view with interpolated normals may refuse */
            assert_int_equal(e, PHONG_ERROR_INVALID_ARGUMENT);
            assert_int_equal(count_written(&t), 0);
            continue;
        }
        drawn++;
        with_pixels += st.pixels > 0;
        if (!rgb_all_finite(&t) || !depth_all_valid(&t)) {
            print_error("iteration %d: NaN/Inf or bad depth in the target\n", it);
            fail();
        }
    }
    assert_true(drawn > 1000);
    assert_true(with_pixels > 200);
    phong_target_destroy(&t);
}

int main(int argc, char **argv) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_target_1x1),
        cmocka_unit_test(test_target_max_width_height),
        cmocka_unit_test(test_target_16384_squared),
        cmocka_unit_test(test_target_bad_sizes),
        cmocka_unit_test(test_mesh_generator_bad_sizes),
        cmocka_unit_test(test_triangle_count_overflow),
        cmocka_unit_test(test_perspective_overflow_skipped),
        cmocka_unit_test(test_perspective_overflow_found_case),
        cmocka_unit_test(test_non_finite_vertex_skipped),
        cmocka_unit_test(test_vertex_color_out_of_range_skipped),
        cmocka_unit_test(test_transform_overflow_skipped),
        cmocka_unit_test(test_singular_model_matrix),
        cmocka_unit_test(test_non_finite_state_rejected),
        cmocka_unit_test(test_no_nan_from_finite_input),
    };
    if (argc > 1)
        cmocka_set_test_filter(argv[1]);
    return cmocka_run_group_tests(tests, NULL, NULL);
}
