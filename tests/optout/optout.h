/* optout.h - the scene every opt-out build renders, and the entry points of
 * the translation units built with one PHONG_NO_... option each. Each of
 * those units includes phong.h with PHONG_STATIC, so its private copy of the
 * library sits beside the full one of test_optouts.c. */
#ifndef PHONG_OPTOUT_H
#define PHONG_OPTOUT_H

#include "phong.h"

#define OPTOUT_W 48
#define OPTOUT_H 40

/* A light with every optional feature: spot, cone and EQ 11 attenuation. */
static inline phong_light optout_light(void) {
    phong_light l = phong_light_spot(phong_v3(0.5f, 1.5f, 2.0f), phong_v3(-0.25f, -0.75f, -1.0f),
                                     6.0f, phong_v3(1.0f, 0.9f, 0.8f), 1.5f);
    l.beam |= PHONG_BEAM_CONE;
    l.cone_angle = 0.25f; /* narrower than the sphere seen from the light */
    l.attenuation = PHONG_ATTEN_QUADRATIC;
    l.c1 = 1.0f;
    l.c2 = 0.1f;
    l.c3 = 0.05f;
    return l;
}

/* Renders a sphere lit by `light` into rgb (OPTOUT_W * OPTOUT_H * 3 floats).
 * Written once here and compiled into each unit against its own copy. */
static inline int optout_render(const phong_light *light, float *rgb) {
#ifndef PHONG_NO_RASTER
    phong_target t = {0};
    phong_mesh s;
    phong_lighting env = {0};
    phong_material mat = phong_material_plastic();
    phong_render r = {0};
    float depth[OPTOUT_W * OPTOUT_H];
    int e;
    t.width = OPTOUT_W;
    t.height = OPTOUT_H;
    t.rgb = rgb;
    t.depth = depth;
    env.ambient = phong_v3(0.2f, 0.2f, 0.2f);
    env.lights = light;
    env.light_count = 1;
    r.view = phong_mat4_look_at(phong_v3(0, 0, 3), phong_v3(0, 0, 0), phong_v3(0, 1, 0));
    r.projection = phong_mat4_perspective(0.9f, (float)OPTOUT_W / OPTOUT_H, 0.5f, 10.0f);
    e = (int)phong_mesh_sphere(&s, 24, 12);
    if (e != 0)
        return e;
    phong_target_clear(&t, phong_v3(0, 0, 0), 1.0f);
    e = (int)phong_draw(&t, &s, &mat, &env, &r, NULL);
    phong_mesh_free(&s);
    return e;
#else
    (void)light;
    (void)rgb;
    return -1;
#endif
}

/* The shade of one point, for the lighting-only build. */
static inline phong_vec3 optout_shade(const phong_light *light) {
    phong_lighting env = {0};
    phong_material mat = phong_material_copper();
    env.ambient = phong_v3(0.2f, 0.2f, 0.2f);
    env.lights = light;
    env.light_count = 1;
    env.eye = phong_v3(0.0f, 0.5f, 4.0f);
    return phong_shade(&env, &mat, phong_v3(0.1f, 0.0f, 0.2f), phong_v3(0.0f, 0.6f, 0.8f));
}

/* Triangles of a one-triangle OBJ text parsed by this unit's copy (-1 on error). */
static inline int optout_obj_triangles(void) {
#if !defined(PHONG_NO_RASTER) && !defined(PHONG_NO_OBJ)
    static const char text[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    phong_mesh m;
    int n;
    if (phong_obj_parse(text, sizeof text - 1, &m, NULL) != PHONG_OK)
        return -1;
    n = m.triangle_count;
    phong_mesh_free(&m);
    return n;
#else
    return -1;
#endif
}

phong_vec3 optout_no_raster_shade(const phong_light *light);
int optout_no_stdio_render(const phong_light *light, float *rgb);
int optout_no_spot_render(const phong_light *light, float *rgb);
int optout_no_cone_render(const phong_light *light, float *rgb);
int optout_no_attenuation_render(const phong_light *light, float *rgb);
int optout_no_obj_render(const phong_light *light, float *rgb);
int optout_no_png_render(const phong_light *light, float *rgb);
int optout_no_stdio_obj(void);
int optout_no_png_obj(void);

#endif
