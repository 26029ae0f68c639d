/* test_isa.c - the span kernels' instruction sets: the environment variable
 * PHONG_ISA narrows the choice and phong_isa() names it; every path the CPU
 * and the build run (SSE2, AVX2, AVX-512 on x86; NEON on AArch64; SIMD128 in
 * WebAssembly) draws the same bits as the plain-C kernels (a copy of the
 * library built with PHONG_NO_SIMD, isa_plain.c): colour, 8-bit colour,
 * depth and the pixel count, at 1, 4, 8 and 16 samples. The kernels
 * are one source with the same operations per lane on every path and no
 * contraction of a*b+c (manual, OPTIONS), so nothing less than equality is
 * right. */
#define _POSIX_C_SOURCE 200112L /* setenv */
#include "test_util.h"

#define W 72
#define H 72

/* One scene: mesh, material, lights. */
typedef struct scene {
    const char *name;
    phong_mesh *mesh;
    phong_material mat;
    phong_lighting env;
    phong_light lights[4];
    phong_render r;
} scene;

const char *isa_plain_name(void);
phong_error isa_plain_draw(phong_target *t, const phong_mesh *mesh, const phong_material *mat,
                           const phong_lighting *env, const phong_render *r, phong_stats *stats);
phong_error isa_scalar_resolve_draw(phong_target *t, const phong_mesh *mesh,
                                    const phong_material *mat, const phong_lighting *env,
                                    const phong_render *r, phong_stats *stats);


/* Skips the calling test unless PHONG_ISA=isa draws with isa here. */
static void need_path(const char *isa) {
    assert_int_equal(setenv("PHONG_ISA", isa, 1), 0);
    if (strcmp(phong_isa(), isa) != 0) {
        print_message("path %s: not in this build or CPU (%s instead): skipped\n", isa,
                      phong_isa());
        assert_int_equal(unsetenv("PHONG_ISA"), 0);
        skip();
    }
}

/* Draws s with the path isa ("plain": the plain copy of the library) into a
 * linear target over an opaque clear, or (srgb) an sRGB one over a
 * transparent clear, whose multisampled edges take the resolve's sRGB and
 * straight-alpha lanes; returns the pixel count. */
static long draw_with(const scene *s, const char *isa, int samples, int srgb, phong_target *t) {
    phong_stats st;
    memset(&st, 0, sizeof st);
    assert_int_equal(setenv("PHONG_ISA", isa, 1), 0);
    assert_int_equal(
        phong_target_create_samples(t, W, H,
                                    PHONG_BUFFER_RGB | PHONG_BUFFER_DEPTH |
                                        (srgb ? PHONG_BUFFER_SRGB8 : PHONG_BUFFER_RGBA8),
                                    samples),
        PHONG_OK);
    if (srgb)
        phong_target_clear_rgba(t, phong_v3(0.2f, 0.3f, 0.4f), 0.0f, 1.0f);
    else
        phong_target_clear(t, phong_v3(0, 0, 0), 1.0f);
    if (!strcmp(isa, "plain"))
        assert_int_equal(isa_plain_draw(t, s->mesh, &s->mat, &s->env, &s->r, &st), PHONG_OK);
    else
        assert_int_equal(phong_draw(t, s->mesh, &s->mat, &s->env, &s->r, &st), PHONG_OK);
    if (samples > 1)
        phong_target_resolve(t);
    return st.pixels;
}

/* The path isa against plain C: every buffer bit for bit; the number of lit pixels. */
static int compare_path(const scene *s, const char *isa, int samples, int srgb) {
    phong_target a, b;
    long pa = draw_with(s, "plain", samples, srgb, &a), pb = draw_with(s, isa, samples, srgb, &b);
    int i, lit = 0;
    for (i = 0; i < W * H; i++)
        lit += srgb ? a.rgba8[4 * i + 3] == 255 /* drawn: the clear's alpha is 0 */
                    : a.rgb[3 * i] + a.rgb[3 * i + 1] + a.rgb[3 * i + 2] > 0.0f;
    for (i = 0; i < 3 * W * H; i++)
        if (memcmp(&a.rgb[i], &b.rgb[i], sizeof(float)) != 0) {
            print_error("%s, %s, %d samples: pixel %d channel %d: %.9g against plain C's %.9g\n",
                        s->name, isa, samples, i / 3, i % 3, (double)b.rgb[i], (double)a.rgb[i]);
            fail();
        }
    assert_memory_equal(a.rgba8, b.rgba8, (size_t)4 * W * H);
    assert_memory_equal(a.depth, b.depth, sizeof(float) * W * H);
    assert_int_equal(pa, pb);
    phong_target_destroy(&a);
    phong_target_destroy(&b);
    return lit;
}

static void scene_base(scene *s, const char *name, phong_mesh *mesh) {
    memset(s, 0, sizeof *s);
    s->name = name;
    s->mesh = mesh;
    s->mat = phong_material_plastic();
    s->env = phong_lighting_defaults();
    s->env.ambient = phong_v3(0.2f, 0.2f, 0.25f);
    s->env.lights = s->lights;
    s->env.viewer = PHONG_VIEWER_LOCAL;
    s->r = phong_render_defaults();
    s->r.shading = PHONG_SHADING_PHONG;
    s->r.cull = PHONG_CULL_BACK;
    s->r.view =
        phong_mat4_look_at(phong_v3(0.4f, 0.6f, 2.6f), phong_v3(0, 0, 0), phong_v3(0, 1, 0));
    s->r.projection = phong_mat4_perspective(0.9f, 1.0f, 0.5f, 20.0f);
    s->lights[0] = phong_light_directional(phong_v3(-1, 1, 1), phong_v3(1, 1, 1), 1.0f);
    s->env.light_count = 1;
}

/* The scenes: each Phong kernel (PHONG__KERNELS), the out-of-line lanes
 * (non-integer and peak exponents), and flat and Gouraud spans. */
static int make_scenes(scene *sc, phong_mesh *sphere, phong_mesh *csphere) {
    int n = 0;
    scene_base(&sc[n++], "one directional light (Phong kernel 0)", sphere);
    sc[n] = sc[n - 1];
    sc[n].name = "flat";
    sc[n++].r.shading = PHONG_SHADING_FLAT;
    sc[n] = sc[n - 2];
    sc[n].name = "gouraud";
    sc[n++].r.shading = PHONG_SHADING_GOURAUD;

    scene_base(&sc[n], "spot with cone, point lights (Phong kernel 1)", sphere);
    sc[n].lights[1] = phong_light_spot(phong_v3(1.5f, 1.5f, 2.5f), phong_v3(-1.5f, -1.5f, -2.5f),
                                       20.0f, phong_v3(1, 0.9f, 0.8f), 1.0f);
    sc[n].lights[1].beam |= PHONG_BEAM_CONE;
    sc[n].lights[1].cone_angle = 0.26f;
    sc[n].lights[1].attenuation = PHONG_ATTEN_INVERSE;
    sc[n].lights[1].atten = 2.5f;
    sc[n].lights[2] = phong_light_attenuated_quadratic(phong_v3(-1.5f, -1, 1.5f), 1.0f, 0.2f, 0.1f,
                                                       phong_v3(0.8f, 0.9f, 1), 1.0f);
    sc[n].lights[3] =
        phong_light_attenuated(phong_v3(0.3f, 1.2f, 1.0f), 0.8f, phong_v3(0.5f, 0.5f, 0.5f), 1.0f);
    sc[n].env.light_count = 4;
    n++;
    sc[n] = sc[n - 1];
    sc[n].name = "spot, cone and attenuation, Gouraud";
    sc[n++].r.shading = PHONG_SHADING_GOURAUD;

    scene_base(&sc[n], "Blinn, vertex colours, infinite viewer (Phong kernel 2)", csphere);
    sc[n].env.specular = PHONG_SPECULAR_BLINN;
    sc[n].env.viewer = PHONG_VIEWER_INFINITE;
    sc[n].lights[1] = phong_light_positional(phong_v3(-1, 2, 2), phong_v3(1, 0.8f, 0.6f), 0.7f);
    sc[n].env.light_count = 2;
    n++;

    scene_base(&sc[n], "non-integer exponents (powf lanes)", sphere);
    sc[n].mat.m = 7.3f;
    sc[n].lights[1] = phong_light_spot(phong_v3(1, 1, 2.5f), phong_v3(-1, -1, -2.5f), 3.5f,
                                       phong_v3(1, 1, 1), 1.0f);
    sc[n].env.light_count = 2;
    n++;

    scene_base(&sc[n], "peak exponents (the q = 1 - cos lanes)", sphere);
    sc[n].mat.m = 300.0f;
    sc[n].lights[1] = phong_light_spot(phong_v3(1, 1, 2.5f), phong_v3(-1, -1, -2.5f), 150.0f,
                                       phong_v3(1, 1, 1), 1.0f);
    sc[n].env.light_count = 2;
    n++;
    return n;
}

/* The scenes' meshes (a sphere, and one with a colour a vertex) and the
 * scenes; scenes_close frees the meshes. */
static int scenes_open(scene *sc, phong_mesh *sphere, phong_mesh *csphere) {
    int i;
    assert_int_equal(phong_mesh_sphere(sphere, 24, 12), PHONG_OK);
    assert_int_equal(phong_mesh_sphere(csphere, 24, 12), PHONG_OK);
    csphere->colors = (phong_vec3 *)malloc(sizeof(phong_vec3) * (size_t)csphere->vertex_count);
    assert_non_null(csphere->colors);
    for (i = 0; i < csphere->vertex_count; i++) /* a colour from the position */
        csphere->colors[i] =
            phong_v3(0.5f + 0.5f * csphere->positions[i].x, 0.5f + 0.5f * csphere->positions[i].y,
                     0.5f + 0.5f * csphere->positions[i].z);
    return make_scenes(sc, sphere, csphere);
}

static void scenes_close(phong_mesh *sphere, phong_mesh *csphere) {
    free(csphere->colors);
    csphere->colors = NULL;
    phong_mesh_free(csphere);
    phong_mesh_free(sphere);
}

/* The scenes at 1 and 4 samples: the path against plain C. */
static void paths_agree(const char *isa) {
    phong_mesh sphere, csphere;
    scene sc[8];
    int n, k;
    n = scenes_open(sc, &sphere, &csphere);
    assert_string_equal(isa_plain_name(), "c");
    for (k = 0; k < n; k++) {
        assert_true(compare_path(&sc[k], isa, 1, 0) > 500); /* a real image */
        assert_true(compare_path(&sc[k], isa, 4, 0) > 500);
    }
    print_message("path %s: the bits of plain C in %d scenes, 1 and 4 samples\n", isa, n);
    scenes_close(&sphere, &csphere);
}

/* 4, 8 and 16 samples into an sRGB target over a transparent clear: the
 * resolve's vector lanes and its scalar ones (sRGB encoding, straight alpha
 * where a pixel's sample alphas differ), every path against plain C. */
static void samples_srgb_transparent(const char *isa) {
    static const int counts[] = {4, 8, 16};
    phong_mesh sphere, csphere;
    scene sc[8];
    int n, k, c;
    n = scenes_open(sc, &sphere, &csphere);
    for (k = 0; k < n; k++)
        for (c = 0; c < 3; c++)
            assert_true(compare_path(&sc[k], isa, counts[c], 1) > 500);
    scenes_close(&sphere, &csphere);
}

/* A small deterministic generator (the tests must not depend on rand()'s). */
static unsigned rng_next(unsigned *s) {
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}
static float rng_unit(unsigned *s) { /* [0, 1) */
    return (float)rng_next(s) / 16777216.0f;
}
static float rng_range(unsigned *s, float lo, float hi) {
    return lo + (hi - lo) * rng_unit(s);
}
static phong_vec3 rng_v3(unsigned *s, float lo, float hi) {
    return phong_v3(rng_range(s, lo, hi), rng_range(s, lo, hi), rng_range(s, lo, hi));
}

/* A plane of cells about 1.5 pixels wide, its vertices' colours random,
 * Gouraud, at 4 samples into a 256x256 sRGB target over a transparent
 * clear: most pixels partly covered by several triangles, so tens of
 * thousands of distinct colours and coverages through the resolve's vector
 * lanes and its sRGB and straight-alpha ones. The path isa, or (isa NULL)
 * the pixel-by-pixel resolve of a target too large for the vector one
 * (isa_scalar_resolve.c, on the CPU's widest path), against plain C: the
 * pixels, their states and the partly covered pixels' samples. */
static void resolve_many_colours(const char *isa) {
    enum { N = 256 };
    phong_mesh plane;
    phong_material mat = phong_material_plastic();
    phong_lighting env = phong_lighting_defaults();
    phong_render r = phong_render_defaults();
    phong_target a, b;
    unsigned seed = 12345u;
    int i, part;
    assert_int_equal(phong_mesh_plane(&plane, 170, 170), PHONG_OK);
    plane.colors = (phong_vec3 *)malloc(sizeof(phong_vec3) * (size_t)plane.vertex_count);
    assert_non_null(plane.colors);
    for (i = 0; i < plane.vertex_count; i++)
        plane.colors[i] = phong_v3((float)(rng_next(&seed) % 1000u) / 999.0f,
                                   (float)(rng_next(&seed) % 1000u) / 999.0f,
                                   (float)(rng_next(&seed) % 1000u) / 999.0f);
    env.ambient = phong_v3(1, 1, 1); /* ka Cd: the vertex colours, no lights */
    mat.ka = 1.0f;
    r.shading = PHONG_SHADING_GOURAUD;
    r.projection = phong_mat4_ortho(-1, 1, -1, 1, -1, 1);
    if (isa)
        assert_int_equal(setenv("PHONG_ISA", isa, 1), 0);
    else
        assert_int_equal(unsetenv("PHONG_ISA"), 0);
    assert_int_equal(phong_target_create_samples(&a, N, N, PHONG_BUFFER_SRGB8, 4), PHONG_OK);
    phong_target_clear_rgba(&a, phong_v3(0.2f, 0.3f, 0.4f), 0.0f, 1.0f);
    assert_int_equal(isa_plain_draw(&a, &plane, &mat, &env, &r, NULL), PHONG_OK);
    assert_int_equal(phong_target_create_samples(&b, N, N, PHONG_BUFFER_SRGB8, 4), PHONG_OK);
    phong_target_clear_rgba(&b, phong_v3(0.2f, 0.3f, 0.4f), 0.0f, 1.0f);
    if (!isa) /* the resolve of a target too large to gather from */
        assert_int_equal(isa_scalar_resolve_draw(&b, &plane, &mat, &env, &r, NULL), PHONG_OK);
    else
        assert_int_equal(phong_draw(&b, &plane, &mat, &env, &r, NULL), PHONG_OK);
    assert_memory_equal(a.rgb, b.rgb, sizeof(float) * 3 * N * N);
    assert_memory_equal(a.rgba8, b.rgba8, (size_t)4 * N * N);
    assert_memory_equal(a.sample_state, b.sample_state, (size_t)N * N);
    for (i = 0, part = 0; i < N * N; i++) /* most partly covered by some triangle */
        if (a.sample_state[i] == 3) {     /* (the others' samples are their pixel's) */
            assert_memory_equal(a.sample_rgb + 12 * i, b.sample_rgb + 12 * i, 12 * sizeof(float));
            part++;
        }
    assert_true(part > N * N / 2);
    phong_target_destroy(&a);
    phong_target_destroy(&b);
    assert_int_equal(unsetenv("PHONG_ISA"), 0);
    free(plane.colors);
    plane.colors = NULL;
    phong_mesh_free(&plane);
}

/* Random scenes of a few triangles, a third of them slivers (a vertex a hair
 * off the line through the other two: steep depth planes, long thin spans),
 * random lights of every kind, exponents, viewers, shading modes and sample
 * counts: the path against plain C, bit for bit. */
static void random_slivers(const char *isa) {
    static const float exps[] = {1.0f, 7.3f, 40.0f, 300.0f};
    enum { SCENES = 60, TRIS = 6 };
    phong_vec3 pos[3 * TRIS], nrm[3 * TRIS];
    unsigned idx[3 * TRIS], seed = 12345u;
    phong_mesh mesh;
    int k, i, drawn = 0;
    for (k = 0; k < SCENES; k++) {
        scene s;
        int samples = rng_next(&seed) % 3 == 0 ? 4 : 1, lit = 0;
        for (i = 0; i < TRIS; i++) {
            phong_vec3 a = rng_v3(&seed, -1.2f, 1.2f), b = rng_v3(&seed, -1.2f, 1.2f);
            phong_vec3 c = rng_v3(&seed, -1.2f, 1.2f);
            if (rng_next(&seed) % 3 == 0) /* a sliver */
                c = phong_add(phong_add(a, phong_scale(phong_sub(b, a), rng_unit(&seed))),
                              rng_v3(&seed, -1e-4f, 1e-4f));
            pos[3 * i] = a, pos[3 * i + 1] = b, pos[3 * i + 2] = c;
        }
        for (i = 0; i < 3 * TRIS; i++) {
            nrm[i] = rng_v3(&seed, -1.0f, 1.0f); /* not unit: the kernels renormalise */
            idx[i] = (unsigned)i;
        }
        memset(&mesh, 0, sizeof mesh);
        mesh.positions = pos;
        mesh.normals = nrm;
        mesh.vertex_count = 3 * TRIS;
        mesh.indices = idx;
        mesh.triangle_count = TRIS;
        scene_base(&s, "random", &mesh);
        s.r.cull = PHONG_CULL_NONE;
        s.r.shading = (phong_shading)(PHONG_SHADING_FLAT + (int)(rng_next(&seed) % 3));
        s.r.view = phong_mat4_look_at(phong_scale(phong_normalize(rng_v3(&seed, -1, 1)), 3.0f),
                                      phong_v3(0, 0, 0), phong_v3(0, 1, 0));
        s.mat.m = exps[rng_next(&seed) % 4];
        s.env.viewer = rng_next(&seed) % 2 ? PHONG_VIEWER_LOCAL : PHONG_VIEWER_INFINITE;
        s.env.specular = rng_next(&seed) % 3 ? PHONG_SPECULAR_REFLECT : PHONG_SPECULAR_BLINN;
        s.env.two_sided = (int)(rng_next(&seed) % 2);
        s.lights[1] = phong_light_spot(rng_v3(&seed, -3, 3), rng_v3(&seed, -1, 1),
                                       exps[rng_next(&seed) % 4], phong_v3(1, 0.9f, 0.8f), 1.0f);
        s.lights[1].beam |= rng_next(&seed) % 2 ? PHONG_BEAM_CONE : 0u;
        s.lights[1].cone_angle = rng_range(&seed, 0.1f, 1.2f);
        s.lights[2] = phong_light_attenuated_quadratic(rng_v3(&seed, -3, 3), 1.0f, 0.2f, 0.1f,
                                                       phong_v3(0.8f, 0.9f, 1), 1.0f);
        s.lights[3] =
            phong_light_attenuated(rng_v3(&seed, -3, 3), 0.8f, phong_v3(0.5f, 0.5f, 0.5f), 1.0f);
        s.env.light_count = 1 + (int)(rng_next(&seed) % 4);
        lit = compare_path(&s, isa, samples, 0);
        drawn += lit > 0;
    }
    assert_int_equal(unsetenv("PHONG_ISA"), 0);
    print_message("path %s: %d of %d random scenes drew something, the bits of plain C\n", isa,
                  drawn, SCENES);
    assert_true(drawn > SCENES / 2);
}

/* PHONG_ISA narrows the choice, never widens it; other values are ignored;
 * phong_isa() names the path of a draw started now. The paths a build has
 * are its base (plain C, or SSE2, NEON or SIMD128: what it was built for)
 * and, on x86, AVX2 and AVX-512 where the CPU has them; each one named
 * takes that path or the widest below it. */
static void test_isa_names(void **state) {
    static const char *const x86[] = {"sse2", "avx2", "avx512"};
    const char *widest;
    int k, w = -1;
    (void)state;
    assert_int_equal(unsetenv("PHONG_ISA"), 0);
    widest = phong_isa();
    for (k = 0; k < 3; k++)
        if (!strcmp(widest, x86[k]))
            w = k;
    assert_true(w >= 0 || !strcmp(widest, "c") || !strcmp(widest, "neon") ||
                !strcmp(widest, "simd128"));
    assert_int_equal(setenv("PHONG_ISA", "no-such-isa", 1), 0);
    assert_string_equal(phong_isa(), widest);
    for (k = 0; k < 3; k++) { /* on x86 each takes itself or the widest below */
        assert_int_equal(setenv("PHONG_ISA", x86[k], 1), 0);
        assert_string_equal(phong_isa(), w < 0 ? widest : x86[k < w ? k : w]);
    }
    assert_int_equal(setenv("PHONG_ISA", "c", 1), 0); /* no plain-C row in a vector build */
    assert_string_equal(phong_isa(), widest);
    assert_int_equal(unsetenv("PHONG_ISA"), 0);
}

/* One test per path a build can have: the path against plain C in every
 * comparison above; skipped (cmocka's skip) where this build or CPU lacks it. */
static void path_against_plain(const char *isa) {
    need_path(isa);
    paths_agree(isa);
    samples_srgb_transparent(isa);
    resolve_many_colours(isa);
    random_slivers(isa);
    assert_int_equal(unsetenv("PHONG_ISA"), 0);
}

static void test_isa_c(void **state) {
    (void)state;
    path_against_plain("c");
}

static void test_isa_sse2(void **state) {
    (void)state;
    path_against_plain("sse2");
}

static void test_isa_neon(void **state) {
    (void)state;
    path_against_plain("neon");
}

static void test_isa_simd128(void **state) {
    (void)state;
    path_against_plain("simd128");
}

static void test_isa_avx2(void **state) {
    (void)state;
    path_against_plain("avx2");
}

static void test_isa_avx512(void **state) {
    (void)state;
    path_against_plain("avx512");
}

/* The pixel-by-pixel resolve (on the widest path) against plain C. */
static void test_isa_scalar_resolve(void **state) {
    (void)state;
    resolve_many_colours(NULL);
}

/* A build has at least one of the paths above: its base. */
static void test_isa_base_path_runs(void **state) {
    static const char *const paths[] = {"c", "sse2", "neon", "simd128"};
    int k, runs = 0;
    (void)state;
    for (k = 0; k < 4; k++) {
        assert_int_equal(setenv("PHONG_ISA", paths[k], 1), 0);
        runs += !strcmp(phong_isa(), paths[k]);
    }
    assert_int_equal(unsetenv("PHONG_ISA"), 0);
    assert_int_equal(runs, 1);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_isa_names),
        cmocka_unit_test(test_isa_base_path_runs),
        cmocka_unit_test(test_isa_c),
        cmocka_unit_test(test_isa_sse2),
        cmocka_unit_test(test_isa_neon),
        cmocka_unit_test(test_isa_simd128),
        cmocka_unit_test(test_isa_avx2),
        cmocka_unit_test(test_isa_avx512),
        cmocka_unit_test(test_isa_scalar_resolve),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
