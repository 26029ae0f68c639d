/* test_draw.h - builders for the suites that draw into sentinel targets in
 * screen pixels (extreme input, clipping, raster).
 *
 * Geometry works in screen pixels: with identity matrices NDC is eye space,
 * and x_ndc = 2 sx / W - 1, y_ndc = 1 - 2 sy / H, which is exact in float for
 * power-of-two targets and coordinates on the 1/256 grid, so the rasterizer
 * sees exactly the vertices written. Targets are filled with sentinels
 * first (rgb -7, rgba8 0x5a, depth 2: a depth test against 2 always passes)
 * so every pixel a draw touched can be told. */
#ifndef PHONG_TEST_DRAW_H
#define PHONG_TEST_DRAW_H

#include "test_util.h"

#include <float.h>
#include <limits.h>

#define SENT_RGB   (-7.0f)
#define SENT_A8    0x5a
#define SENT_DEPTH 2.0f
#define ALL_BUFS   (PHONG_BUFFER_RGB | PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH)
/* |got - want| <= rel * |want| */
#define assert_rel(got, want, rel)         assert_close((got), (want), (rel)*fabs((double)(want)))
#define assert_vec3_exact(got, wx, wy, wz) assert_vec3_close((got), (wx), (wy), (wz), 0.0)

/* A flat render state, identity matrices (all zeros). */
static inline phong_render flat_render(void) {
    phong_render r;
    memset(&r, 0, sizeof r);
    r.shading = PHONG_SHADING_FLAT;
    return r;
}

/* A mesh of positions only, in the caller's arrays. */
static inline phong_mesh mesh_positions(phong_vec3 *pos, int nv, unsigned *idx, int nt) {
    phong_mesh m;
    memset(&m, 0, sizeof m);
    m.positions = pos;
    m.vertex_count = nv;
    m.indices = idx;
    m.triangle_count = nt;
    return m;
}

/* A float colour and depth target, cleared to black at depth 1. */
static inline void target_black(phong_target *t, int w, int h) {
    assert_int_equal(phong_target_create(t, w, h, PHONG_BUFFER_RGB | PHONG_BUFFER_DEPTH), PHONG_OK);
    phong_target_clear(t, phong_v3(0.0f, 0.0f, 0.0f), 1.0f);
}

static inline float denorm_min(void) {
    return nextafterf(0.0f, 1.0f);
}

/* ---- small builders -------------------------------------------------------------------------- */

static inline phong_vec3 v3s(float s) {
    return phong_v3(s, s, s);
}

/* One light (or none), infinite viewer looking along -Z (v = +Z), ambient Ia. */
static inline phong_lighting env1(const phong_light *l, phong_vec3 ambient) {
    phong_lighting e;
    memset(&e, 0, sizeof e);
    e.ambient = ambient;
    e.lights = l;
    e.light_count = l ? 1 : 0;
    e.viewer = PHONG_VIEWER_INFINITE;
    e.view_direction = phong_v3(0.0f, 0.0f, 1.0f);
    return e;
}

/* Only the diffuse term: ka = ks = 0, kd = 1, Cd = 1, so phong_shade returns
 * Ij * (beam and attenuation) * n.l. */
static inline phong_material mat_diffuse(void) {
    return mat_make(v3s(1.0f), v3s(0.0f), 1.0f, 0.0f, 1.0f, 0.0f);
}

/* Only the specular term: Cd = 0, ks = 1, Cs = 1, so phong_shade returns Ij * sp. */
static inline phong_material mat_specular(float m) {
    return mat_make(v3s(0.0f), v3s(1.0f), m, 0.0f, 0.0f, 1.0f);
}

static inline int vec3_finite(phong_vec3 v) {
    return isfinite(v.x) && isfinite(v.y) && isfinite(v.z);
}

static inline int vec3_nonneg_finite(phong_vec3 v) {
    return vec3_finite(v) && v.x >= 0.0f && v.y >= 0.0f && v.z >= 0.0f;
}

static inline void mesh_set(phong_mesh *m, phong_vec3 *pos, phong_vec3 *nrm, int nv, unsigned *idx,
                            int nt) {
    memset(m, 0, sizeof *m);
    m->positions = pos;
    m->normals = nrm;
    m->vertex_count = nv;
    m->indices = idx;
    m->triangle_count = nt;
}

/* Screen position in 1/256 pixel units to NDC (exact for power-of-two sizes). */
static inline phong_vec3 fix2ndc(int w, int h, int64_t x, int64_t y) {
    return phong_v3((float)(2.0 * (double)x / (256.0 * w) - 1.0),
                    (float)(1.0 - 2.0 * (double)y / (256.0 * h)), 0.0f);
}

/* Screen position in pixels (on the 1/256 grid) to NDC. */
static inline phong_vec3 px2ndc(int w, int h, double x, double y) {
    return fix2ndc(w, h, (int64_t)floor(x * 256.0 + 0.5), (int64_t)floor(y * 256.0 + 0.5));
}

/* ---- targets --------------------------------------------------------------------------------- */

static inline size_t npix(const phong_target *t) {
    return (size_t)t->width * (size_t)t->height;
}

static inline void tgt_sentinel(phong_target *t) {
    size_t n = npix(t), i;
    if (t->rgb)
        for (i = 0; i < 3 * n; i++)
            t->rgb[i] = SENT_RGB;
    if (t->rgba8)
        memset(t->rgba8, SENT_A8, 4 * n);
    if (t->depth)
        for (i = 0; i < n; i++)
            t->depth[i] = SENT_DEPTH;
}

static inline void tgt_make(phong_target *t, int w, int h, unsigned bufs) {
    assert_int_equal(phong_target_create(t, w, h, bufs), PHONG_OK);
    tgt_sentinel(t);
}

static inline int px_written(const phong_target *t, size_t i) {
    if (t->rgb && (t->rgb[3 * i] != SENT_RGB || t->rgb[3 * i + 1] != SENT_RGB ||
                   t->rgb[3 * i + 2] != SENT_RGB))
        return 1;
    if (t->rgba8 && (t->rgba8[4 * i] != SENT_A8 || t->rgba8[4 * i + 1] != SENT_A8 ||
                     t->rgba8[4 * i + 2] != SENT_A8 || t->rgba8[4 * i + 3] != SENT_A8))
        return 1;
    if (t->depth && t->depth[i] != SENT_DEPTH)
        return 1;
    return 0;
}

static inline long count_written(const phong_target *t) {
    size_t i, n = npix(t);
    long c = 0;
    for (i = 0; i < n; i++)
        c += px_written(t, i);
    return c;
}

static inline int rgb_all_finite(const phong_target *t) {
    size_t i, n = npix(t);
    for (i = 0; i < 3 * n; i++)
        if (!isfinite(t->rgb[i]))
            return 0;
    return 1;
}

static inline int depth_all_valid(const phong_target *t) {
    size_t i, n = npix(t);
    for (i = 0; i < n; i++)
        if (t->depth[i] != SENT_DEPTH && !(t->depth[i] >= 0.0f && t->depth[i] <= 1.0f))
            return 0;
    return 1;
}

static inline phong_vec3 px_rgb(const phong_target *t, int x, int y) {
    const float *p = t->rgb + 3 * ((size_t)y * (size_t)t->width + (size_t)x);
    return phong_v3(p[0], p[1], p[2]);
}

static inline int tgt_equal(const phong_target *a, const phong_target *b) {
    size_t n = npix(a);
    if ((a->rgb != NULL) != (b->rgb != NULL) || (a->rgba8 != NULL) != (b->rgba8 != NULL) ||
        (a->depth != NULL) != (b->depth != NULL))
        return 0;
    if (a->rgb && memcmp(a->rgb, b->rgb, 3 * n * sizeof(float)) != 0)
        return 0;
    if (a->rgba8 && memcmp(a->rgba8, b->rgba8, 4 * n) != 0)
        return 0;
    if (a->depth && memcmp(a->depth, b->depth, n * sizeof(float)) != 0)
        return 0;
    return 1;
}

static inline phong_render render_default(void) {
    phong_render r;
    memset(&r, 0, sizeof r);
    return r;
}

/* A plain scene for geometry tests: white directional light toward +Z. */
typedef struct scene {
    phong_light light;
    phong_lighting env;
    phong_material mat;
} scene;

static inline void scene_init(scene *s) {
    s->light = phong_light_directional(phong_v3(0.0f, 0.0f, 1.0f), v3s(1.0f), 1.0f);
    s->env = env1(&s->light, v3s(0.2f));
    s->mat = mat_make(v3s(0.5f), v3s(1.0f), 8.0f, 0.4f, 0.6f, 0.4f);
}

/* Draws `mesh` (identity matrices, depth test off) into a fresh sentinel
 * target and returns the fragment count. */
static inline long draw_count(phong_target *t, const phong_mesh *mesh, const scene *sc,
                              phong_shading shading) {
    phong_render r = render_default();
    phong_stats st;
    r.shading = shading;
    r.flags = PHONG_NO_DEPTH_TEST;
    tgt_sentinel(t);
    memset(&st, 0, sizeof st);
    assert_int_equal(phong_draw(t, mesh, &sc->mat, &sc->env, &r, &st), PHONG_OK);
    return st.pixels;
}

static inline uint32_t rng_next(uint32_t *s) {
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

#endif
