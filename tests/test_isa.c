/* test_isa.c - the span kernels' instruction sets: the environment variable
 * PHONG_ISA narrows the choice and phong_isa() names it; every path the CPU
 * runs draws the pixels of the baseline (SSE2) path within the manual's
 * bound.
 *
 * The bound (manual, OPTIONS): the paths do the same operations lane by
 * lane, so they differ only where the compiler fuses a*b+c into one FMA in
 * the AVX2/AVX-512 kernels (Clang by default, GCC in its GNU modes): one
 * rounding of a product less, <= 2^-24 relative, per fused operation. A
 * pixel's colour is ambient + sum_j Ij f_j (kd Cd n.l + ks Cs sp). Each unit
 * vector (n, l, v, r, h) goes through about 16 such operations (interpolation,
 * dot product, square root, division), so n.l and r.v move by at most
 * 16 * 2^-24 = 2^-20 absolute; x^e multiplies that by e (d(x^e) <= e dx for
 * x <= 1), for the material's m and the spot exponent s alike. So, per
 * channel, |colour - baseline| <= 2^-20 (8 + m + s) * S with
 * S = ambient + sum_j Ij (kd Cd + ks Cs), the largest the colour can be
 * (8 covers the diffuse term, attenuation and the accumulation). An 8-bit
 * channel, rounded from such a colour, moves by at most one step. Depth,
 * z0 + dzdy fy + dzdx fx with products the size of depth differences over
 * the triangle (<= 1), moves by at most 2^-22.
 * Where nothing is fused (GCC in ISO C mode, as this project builds it) the
 * paths agree bit for bit, and the test holds them to that. */
#define _POSIX_C_SOURCE 200112L /* setenv */
#include "test_util.h"

#define W 72
#define H 72

/* One scene: mesh, material, lights, and the exponents of the bound. */
typedef struct scene {
    const char *name;
    phong_mesh *mesh;
    phong_material mat;
    phong_lighting env;
    phong_light lights[4];
    phong_render r;
    float spot; /* the largest spot exponent of its lights */
} scene;

static void draw_with(const scene *s, const char *isa, phong_target *t) {
    assert_int_equal(setenv("PHONG_ISA", isa, 1), 0);
    assert_int_equal(
        phong_target_create(t, W, H, PHONG_BUFFER_RGB | PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH),
        PHONG_OK);
    phong_target_clear(t, phong_v3(0, 0, 0), 1.0f);
    assert_int_equal(phong_draw(t, s->mesh, &s->mat, &s->env, &s->r, NULL), PHONG_OK);
}

/* S of the bound, per channel: ambient + sum_j Ij (kd Cd + ks Cs), with the
 * brightest vertex colour (1) in place of Cd. */
static double colour_scale(const scene *s, int ch) {
    const float *cd = &s->mat.cd.x, *cs = &s->mat.cs.x, *ia = &s->env.ambient.x;
    double cdm = s->mesh->colors ? 1.0 : cd[ch], sum = s->mat.ka * cdm * ia[ch];
    int j;
    for (j = 0; j < s->env.light_count; j++) {
        const float *c = &s->env.lights[j].color.x;
        sum += s->env.lights[j].intensity * c[ch] * (s->mat.kd * cdm + s->mat.ks * cs[ch]);
    }
    return sum;
}

/* Draws s through path isa and through sse2; holds them to the bound. Returns
 * the largest difference found, in units of the bound. */
static double compare_path(const scene *s, const char *isa) {
    phong_target a, b;
    double worst = 0.0, lit = 0;
    int i, ch;
    const double m = s->mat.m;
    draw_with(s, "sse2", &a);
    draw_with(s, isa, &b);
    for (i = 0; i < W * H; i++) {
        lit += a.rgb[3 * i] + a.rgb[3 * i + 1] + a.rgb[3 * i + 2] > 0.0f;
        for (ch = 0; ch < 3; ch++) {
            double bound = ldexp(8.0 + m + s->spot, -20) * colour_scale(s, ch);
            double d = fabs((double)a.rgb[3 * i + ch] - (double)b.rgb[3 * i + ch]);
            int d8 = abs(a.rgba8[4 * i + ch] - b.rgba8[4 * i + ch]);
            if (d / bound > worst)
                worst = d / bound;
            if (d > bound || d8 > 1) {
                print_error("%s, %s: pixel %d channel %d: %.9g against %.9g (bound %.3g), "
                            "8-bit %d against %d\n",
                            s->name, isa, i, ch, (double)b.rgb[3 * i + ch],
                            (double)a.rgb[3 * i + ch], bound, b.rgba8[4 * i + ch],
                            a.rgba8[4 * i + ch]);
                fail();
            }
        }
    }
    for (i = 0; i < W * H; i++) /* z = zr + dzdx fx, zr = z0 + dzdy fy: two fusable operations */
        assert_true(fabs((double)a.depth[i] - (double)b.depth[i]) <= ldexp(1.0, -22));
#if !defined(__clang__) && defined(__STRICT_ANSI__)
    /* GCC in ISO C mode fuses nothing: the same bits */
    assert_memory_equal(a.rgb, b.rgb, sizeof(float) * 3 * W * H);
#endif
    assert_true(lit > 500); /* a real image */
    phong_target_destroy(&a);
    phong_target_destroy(&b);
    return worst;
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

/* The scenes: each Phong kernel of the wide paths (2, 6, 7), the scalar
 * lanes (non-integer and peak exponents), and flat and Gouraud spans. */
static int make_scenes(scene *sc, phong_mesh *sphere, phong_mesh *csphere) {
    int n = 0;
    scene_base(&sc[n++], "one directional light (kernel 2)", sphere);
    sc[n] = sc[n - 1];
    sc[n].name = "flat";
    sc[n++].r.shading = PHONG_SHADING_FLAT;
    sc[n] = sc[n - 2];
    sc[n].name = "gouraud";
    sc[n++].r.shading = PHONG_SHADING_GOURAUD;

    scene_base(&sc[n], "spot with cone, point lights (kernel 6)", sphere);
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
    sc[n].spot = 20.0f;
    n++;
    sc[n] = sc[n - 1];
    sc[n].name = "spot, cone and attenuation, Gouraud";
    sc[n++].r.shading = PHONG_SHADING_GOURAUD;

    scene_base(&sc[n], "Blinn, vertex colours, infinite viewer (kernel 7)", csphere);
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
    sc[n].spot = 3.5f;
    n++;

    scene_base(&sc[n], "peak exponents (the q = 1 - cos lanes)", sphere);
    sc[n].mat.m = 300.0f;
    sc[n].lights[1] = phong_light_spot(phong_v3(1, 1, 2.5f), phong_v3(-1, -1, -2.5f), 150.0f,
                                       phong_v3(1, 1, 1), 1.0f);
    sc[n].env.light_count = 2;
    sc[n].spot = 150.0f;
    n++;
    return n;
}

static void test_isa_paths_agree(void **state) {
    static const char *const paths[] = {"avx2", "avx512"};
    phong_mesh sphere, csphere;
    scene sc[8];
    int n, k, p, i;
    (void)state;
    assert_int_equal(phong_mesh_sphere(&sphere, 24, 12), PHONG_OK);
    assert_int_equal(phong_mesh_sphere(&csphere, 24, 12), PHONG_OK);
    csphere.colors = (phong_vec3 *)malloc(sizeof(phong_vec3) * (size_t)csphere.vertex_count);
    assert_non_null(csphere.colors);
    for (i = 0; i < csphere.vertex_count; i++) /* a colour from the position */
        csphere.colors[i] =
            phong_v3(0.5f + 0.5f * csphere.positions[i].x, 0.5f + 0.5f * csphere.positions[i].y,
                     0.5f + 0.5f * csphere.positions[i].z);
    n = make_scenes(sc, &sphere, &csphere);
    for (p = 0; p < 2; p++) {
        double worst = 0.0;
        assert_int_equal(setenv("PHONG_ISA", paths[p], 1), 0);
        if (strcmp(phong_isa(), paths[p]) != 0) {
            print_message("path %s: not run here (%s instead)\n", paths[p], phong_isa());
            continue;
        }
        for (k = 0; k < n; k++) {
            double w = compare_path(&sc[k], paths[p]);
            worst = w > worst ? w : worst;
        }
        print_message("path %s: largest difference from sse2 %.3g of the bound\n", paths[p], worst);
    }
    assert_int_equal(unsetenv("PHONG_ISA"), 0);
    free(csphere.colors);
    csphere.colors = NULL;
    phong_mesh_free(&csphere);
    phong_mesh_free(&sphere);
}

/* PHONG_ISA narrows the choice, never widens it; other values are ignored;
 * phong_isa() names the path of a draw started now. */
static void test_isa_names(void **state) {
    const char *widest;
    (void)state;
    assert_int_equal(unsetenv("PHONG_ISA"), 0);
    widest = phong_isa();
    assert_true(!strcmp(widest, "avx512") || !strcmp(widest, "avx2") || !strcmp(widest, "sse2") ||
                !strcmp(widest, "simd") || !strcmp(widest, "c"));
    assert_int_equal(setenv("PHONG_ISA", "no-such-isa", 1), 0);
    assert_string_equal(phong_isa(), widest);
    assert_int_equal(setenv("PHONG_ISA", "sse2", 1), 0);
    if (!strcmp(widest, "avx512") || !strcmp(widest, "avx2"))
        assert_string_equal(phong_isa(), "sse2");
    else
        assert_string_equal(phong_isa(), widest); /* nothing narrower to take */
    assert_int_equal(setenv("PHONG_ISA", "avx2", 1), 0);
    if (!strcmp(widest, "avx512")) /* avx2, or sse2 where no AVX2 kernels are built (GCC) */
        assert_true(!strcmp(phong_isa(), "avx2") || !strcmp(phong_isa(), "sse2"));
    else
        assert_string_equal(phong_isa(), widest);
    assert_int_equal(setenv("PHONG_ISA", "avx512", 1), 0);
    assert_string_equal(phong_isa(), widest);
    assert_int_equal(unsetenv("PHONG_ISA"), 0);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_isa_names),
        cmocka_unit_test(test_isa_paths_agree),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
