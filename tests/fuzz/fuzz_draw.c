/* fuzz_draw.c - libFuzzer harness for phong_draw, phong_shade and
 * phong_light_incident.
 *
 * Build and run from the repository root:
 *
 *     clang -g -O1 -fsanitize=fuzzer,address,undefined -I. -Iexamples -Itests \
 *         tests/fuzz/fuzz_draw.c -lm -o fuzz_draw
 *     ./fuzz_draw -max_total_time=600 tests/fuzz/corpus/fuzz_draw
 *
 * The input bytes are decoded (in the order of decode_case below; missing
 * bytes read as 0) into a target of 1..64 x 1..64 pixels with a random subset
 * of buffers and a scissor rectangle, a mesh of at most 16 triangles (with
 * or without normals and colours), model/view/projection matrices (generated
 * or raw, finite or not), up to 4 lights of every kind, a material, an
 * environment and the draw state. Floats come from small integers, a table of
 * extreme values (0, denormals, FLT_MIN, 1e-30, 1e9, 1e30, FLT_MAX, NaN, Inf,
 * values a rounding error either side of 1, ...) or raw bits.
 *
 * What is checked (abort() on a violation, so libFuzzer saves the input):
 *   - buffers are allocated at their exact size: ASan catches any write
 *     outside the target, and any read outside the mesh arrays;
 *   - a draw that returns an error leaves every buffer untouched;
 *   - a draw that succeeds leaves every pixel outside the scissor rectangle
 *     untouched, writes no NaN or Inf to the float RGB buffer, writes depth
 *     in [0, 1], counts every submitted triangle, and changes at most
 *     stats.pixels pixels;
 *   - the same draw, split into tiles (the scissor cut in pieces), gives the
 *     same bits; so does the draw repeated, on each narrower instruction-set
 *     path (PHONG_ISA=sse2, avx2), and the draw as a staged job
 *     (phong_job_*) with a random part count, tile size and tile order,
 *     counters included; a job on invalid input fails as phong_draw does; and (Phong shading) the
 * draw with the general kernel (PHONG_GENERIC) gives the same pixels (RGB compared as values, so -0
 * and +0 are equal; RGBA8 and depth bit for bit);
 *   - a byte after the case (0 when missing) picks a sample count: none, 4, 8,
 *     16, or an invalid one (a draw then fails); multisampled buffers start
 *     with every pixel state and in-range colours and depths (the resolve
 *     mixes old samples with new), are compared with the rest, and a resolve
 *     after the draw succeeds and keeps colours finite;
 *   - phong_lighting_validate's verdict agrees with phong_draw (an invalid
 *     environment or material is never drawn);
 *   - for a valid environment and material, phong_shade and
 *     phong_light_incident return finite, non-negative values at finite
 *     points, and the incident direction is unit length or zero. */
#define PHONG_IMPLEMENTATION
#include "phong.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CHECK(cond)                                                                       \
    do {                                                                                  \
        if (!(cond)) {                                                                    \
            fprintf(stderr, "fuzz_draw: check failed at line %d: %s\n", __LINE__, #cond); \
            abort();                                                                      \
        }                                                                                 \
    } while (0)

#define MAX_TRI   16
#define MAX_VERT  16
#define MAX_LIGHT 4
#define MAX_DIM   64

/* ---- byte reader ------------------------------------------------------------ */

typedef struct reader {
    const uint8_t *p;
    size_t n;
} reader;

static unsigned rd_u8(reader *r) {
    if (r->n == 0)
        return 0;
    r->n--;
    return *r->p++;
}

static uint32_t rd_u32(reader *r) {
    uint32_t v = 0;
    int i;
    for (i = 0; i < 4; i++)
        v |= (uint32_t)rd_u8(r) << (8 * i);
    return v;
}

static float bits_to_float(uint32_t u) {
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

static float special_value(unsigned k) {
    switch (k % 32) {
    case 0:
        return 0.0f;
    case 1:
        return -0.0f;
    case 2:
        return 1.0f;
    case 3:
        return -1.0f;
    case 4:
        return 0.5f;
    case 5:
        return 2.0f;
    case 6:
        return 1e-30f;
    case 7:
        return -1e-30f;
    case 8:
        return 1e30f;
    case 9:
        return -1e30f;
    case 10:
        return 1e9f;
    case 11:
        return -1e9f;
    case 12:
        return FLT_MIN;
    case 13:
        return bits_to_float(1u); /* smallest denormal */
    case 14:
        return FLT_MAX;
    case 15:
        return -FLT_MAX;
    case 16:
        return 1e6f;
    case 17:
        return nextafterf(1.0f, 2.0f);
    case 18:
        return nextafterf(1.0f, 0.0f);
    case 19:
        return bits_to_float(0x7fc00000u); /* NaN */
    case 20:
        return bits_to_float(0x7f800000u); /* +Inf */
    case 21:
        return bits_to_float(0xff800000u); /* -Inf */
    case 22:
        return 1e-6f;
    case 23:
        return 3.14159274f;
    case 24:
        return 1.57079637f;
    case 25:
        return nextafterf(1e6f, 2e6f);
    case 26:
        return -bits_to_float(1u);
    case 27:
        return 16384.0f;
    case 28:
        return 1e-3f;
    case 29:
        return 100.0f;
    case 30:
        return 1e15f;
    default:
        return -1e15f;
    }
}

/* Any float, weighted toward ordinary values. */
static float rd_float(reader *r) {
    unsigned sel = rd_u8(r);
    switch (sel % 8) {
    case 0:
        return (float)(int)(signed char)rd_u8(r) / 4.0f;
    case 1:
        return special_value(rd_u8(r));
    case 2:
        return bits_to_float(rd_u32(r));
    default: {
        int v = (int)(rd_u8(r) | (rd_u8(r) << 8));
        if (v >= 32768)
            v -= 65536;
        return (float)v / 256.0f;
    }
    }
}

/* A value that is usually a valid colour/coefficient (>= 0), sometimes anything. */
static float rd_nonneg(reader *r) {
    unsigned sel = rd_u8(r);
    if (sel < 16)
        return rd_float(r);
    if (sel < 48)
        return fabsf(special_value(rd_u8(r)));
    return (float)rd_u8(r) / 128.0f;
}

static phong_vec3 rd_vec3(reader *r) {
    phong_vec3 v;
    v.x = rd_float(r);
    v.y = rd_float(r);
    v.z = rd_float(r);
    return v;
}

static phong_vec3 rd_color(reader *r) {
    phong_vec3 v;
    v.x = rd_nonneg(r);
    v.y = rd_nonneg(r);
    v.z = rd_nonneg(r);
    return v;
}

static phong_mat4 rd_matrix(reader *r) {
    phong_mat4 m;
    unsigned kind = rd_u8(r) % 10, i;
    memset(&m, 0, sizeof m);
    switch (kind) {
    case 0: /* all zero = identity */
        break;
    case 1:
        m = phong_mat4_identity();
        break;
    case 2: {
        float fovy = rd_float(r), aspect = rd_float(r), zn = rd_float(r), zf = rd_float(r);
        m = phong_mat4_perspective(fovy, aspect, zn, zf);
        break;
    }
    case 3: { /* a sane perspective with extreme near/far ratios */
        float fovy = 0.1f + (float)rd_u8(r) / 90.0f;
        float zn = (rd_u8(r) & 1) ? special_value(rd_u8(r)) : 0.01f + (float)rd_u8(r) / 16.0f;
        float zf = zn * (1.0f + (float)rd_u8(r) * 10.0f);
        m = phong_mat4_perspective(fovy, 1.0f, fabsf(zn), fabsf(zf));
        break;
    }
    case 4: {
        float l = rd_float(r), rr = rd_float(r), b = rd_float(r), t = rd_float(r);
        float zn = rd_float(r), zf = rd_float(r);
        m = phong_mat4_ortho(l, rr, b, t, zn, zf);
        break;
    }
    case 5: {
        phong_vec3 eye = rd_vec3(r), ctr = rd_vec3(r), up = rd_vec3(r);
        m = phong_mat4_look_at(eye, ctr, up);
        break;
    }
    case 6: {
        phong_vec3 t = rd_vec3(r), ax = rd_vec3(r), s = rd_vec3(r);
        float ang = rd_float(r);
        m = phong_mat4_mul(phong_mat4_translate(t),
                           phong_mat4_mul(phong_mat4_rotate(ang, ax), phong_mat4_scale(s)));
        break;
    }
    case 7: { /* camera at a small distance looking at the origin */
        phong_vec3 eye =
            phong_v3((float)(int)(signed char)rd_u8(r) / 16.0f,
                     (float)(int)(signed char)rd_u8(r) / 16.0f, 1.0f + (float)rd_u8(r) / 16.0f);
        m = phong_mat4_look_at(eye, phong_v3(0, 0, 0), phong_v3(0, 1, 0));
        break;
    }
    default: /* raw */
        for (i = 0; i < 16; i++)
            m.m[i] = rd_float(r);
        break;
    }
    return m;
}

static phong_light rd_light(reader *r) {
    phong_light l;
    unsigned sel;
    memset(&l, 0, sizeof l);
    sel = rd_u8(r);
    l.type = (phong_light_type)(sel % 16 == 15 ? 7 : sel % 2);
    l.color = rd_color(r);
    l.intensity = rd_nonneg(r);
    l.direction = rd_vec3(r);
    l.position = rd_vec3(r);
    sel = rd_u8(r);
    l.beam = sel % 32 == 31 ? 4u : sel % 4;
    l.axis = rd_vec3(r);
    l.spot_exponent = rd_nonneg(r);
    l.cone_angle = rd_nonneg(r);
    sel = rd_u8(r);
    l.attenuation = (phong_attenuation)(sel % 32 == 31 ? 3 : sel % 3);
    l.atten = rd_nonneg(r);
    l.c1 = rd_nonneg(r);
    l.c2 = rd_nonneg(r);
    l.c3 = rd_nonneg(r);
    return l;
}

/* ---- the case ------------------------------------------------------------------ */

typedef struct fuzz_case {
    phong_target t;
    int bufs;
    phong_vec3 pos[MAX_VERT], nrm[MAX_VERT], col[MAX_VERT];
    unsigned idx[3 * MAX_TRI];
    phong_mesh mesh;
    phong_light lights[MAX_LIGHT];
    phong_lighting env;
    phong_material mat;
    phong_render rs;
    int bad_index;
    phong_vec3 probe_p[4], probe_n[4];
} fuzz_case;

static void decode_case(reader *r, fuzz_case *c) {
    unsigned sel;
    int i, nv, nt;
    memset(c, 0, sizeof *c);

    /* target */
    c->t.width = 1 + (int)(rd_u8(r) % MAX_DIM);
    c->t.height = 1 + (int)(rd_u8(r) % MAX_DIM);
    sel = rd_u8(r);
    if (sel == 255) {
        c->t.width = 0; /* an invalid size: no buffers, the draw must refuse */
    } else if (sel == 254) {
        c->t.height = -3;
    } else if (sel == 253) {
        c->t.width = PHONG_MAX_TARGET_SIZE + 1;
    }
    c->bufs = (int)(rd_u8(r) & 7u);
    c->t.srgb = (int)(rd_u8(r) & 1u);

    /* mesh */
    nv = (int)(rd_u8(r) % (MAX_VERT + 1));
    nt = (int)(rd_u8(r) % (MAX_TRI + 1));
    sel = rd_u8(r);
    for (i = 0; i < nv; i++) {
        c->pos[i] = rd_vec3(r);
        if (sel & 1u)
            c->nrm[i] = rd_vec3(r);
        if (sel & 2u)
            c->col[i] = rd_color(r);
    }
    for (i = 0; i < 3 * nt; i++) {
        unsigned v = rd_u8(r);
        /* mostly valid indices; 1 in 64 points past the end */
        c->idx[i] = (v & 63u) == 63u || nv == 0 ? (unsigned)nv + (v >> 6) : v % (unsigned)nv;
        if (c->idx[i] >= (unsigned)nv)
            c->bad_index = 1;
    }
    c->mesh.positions = nv ? c->pos : NULL;
    c->mesh.normals = (sel & 1u) && nv ? c->nrm : NULL;
    c->mesh.colors = (sel & 2u) && nv ? c->col : NULL;
    c->mesh.vertex_count = nv;
    c->mesh.indices = nt ? c->idx : NULL;
    c->mesh.triangle_count = nt;

    /* matrices */
    c->rs.model = rd_matrix(r);
    c->rs.view = rd_matrix(r);
    c->rs.projection = rd_matrix(r);

    /* lights, environment, material */
    c->env.light_count = (int)(rd_u8(r) % (MAX_LIGHT + 1));
    for (i = 0; i < c->env.light_count; i++)
        c->lights[i] = rd_light(r);
    c->env.lights = c->lights;
    c->env.ambient = rd_color(r);
    sel = rd_u8(r);
    c->env.viewer = (phong_viewer)(sel % 64 == 63 ? 2 : sel % 2);
    c->env.specular = (phong_specular)(sel % 61 == 60 ? 2 : (sel >> 1) % 2);
    c->env.two_sided = (int)((sel >> 2) & 1u);
    c->env.eye = rd_vec3(r);
    c->env.view_direction = rd_vec3(r);
    c->mat.cd = rd_color(r);
    c->mat.cs = rd_color(r);
    c->mat.m = rd_nonneg(r);
    c->mat.ka = rd_nonneg(r);
    c->mat.kd = rd_nonneg(r);
    c->mat.ks = rd_nonneg(r);

    /* draw state */
    sel = rd_u8(r);
    c->rs.shading = (phong_shading)(sel % 64 == 63 ? 4 : sel % 4);
    c->rs.cull = (phong_cull)(sel % 61 == 60 ? 3 : (sel >> 2) % 3);
    sel = rd_u8(r);
    c->rs.flags = sel % 64 == 63 ? 16u : sel & 15u;
    sel = rd_u8(r);
    if (sel % 4 != 0 && c->t.width > 0 && c->t.height > 0 && c->t.width <= PHONG_MAX_TARGET_SIZE) {
        int w = c->t.width, h = c->t.height;
        c->rs.x0 = (int)(rd_u8(r) % (unsigned)(w + 1));
        c->rs.x1 = c->rs.x0 + (int)(rd_u8(r) % (unsigned)(w - c->rs.x0 + 1));
        c->rs.y0 = (int)(rd_u8(r) % (unsigned)(h + 1));
        c->rs.y1 = c->rs.y0 + (int)(rd_u8(r) % (unsigned)(h - c->rs.y0 + 1));
        if (sel == 255)
            c->rs.x1 = w + 1; /* invalid: outside the target */
    }

    for (i = 0; i < 4; i++) {
        c->probe_p[i] = rd_vec3(r);
        c->probe_n[i] = rd_vec3(r);
    }
}

/* ---- targets -------------------------------------------------------------------- */

static size_t npix(const phong_target *t) {
    return (size_t)t->width * (size_t)t->height;
}

static int size_valid(const phong_target *t) {
    return t->width > 0 && t->height > 0 && t->width <= PHONG_MAX_TARGET_SIZE &&
           t->height <= PHONG_MAX_TARGET_SIZE;
}

/* The samples of a multisampled target: none for 0 or 1, or an invalid count. */
static size_t nsamp(const phong_target *t) {
    return t->samples == 4 || t->samples == 8 || t->samples == 16 ? (size_t)t->samples : 0;
}

/* A multisampled target's samples, states (every value) and rgb, in range: a
 * pixel that keeps old samples mixes them into its new colour. */
static void samples_alloc(phong_target *t, int bufs, unsigned seed) {
    size_t n = npix(t), s = nsamp(t), i;
    t->sample_rgb = (float *)malloc(n * s * 3 * sizeof(float));
    t->sample_state = (unsigned char *)malloc(n);
    CHECK(t->sample_rgb != NULL && t->sample_state != NULL);
    for (i = 0; i < 3 * n * s; i++)
        t->sample_rgb[i] = 0.25f * (float)((seed + i) % 5);
    for (i = 0; i < n; i++)
        t->sample_state[i] = (unsigned char)((seed + i * 7u) % 5u);
    if (bufs & 4) {
        t->sample_depth = (float *)malloc(n * s * sizeof(float));
        CHECK(t->sample_depth != NULL);
        for (i = 0; i < n * s; i++)
            t->sample_depth[i] = 0.25f * (float)((seed + i * 3u) % 5u);
    }
    if (t->rgb)
        for (i = 0; i < 3 * n; i++)
            t->rgb[i] = 0.125f * (float)((seed + i) % 9);
    if (t->depth)
        for (i = 0; i < n; i++)
            t->depth[i] = 0.25f * (float)((seed + i) % 5u);
}

/* Allocates the buffers at their exact size, filled with values taken from seed. */
static void target_alloc(phong_target *t, int bufs, unsigned seed) {
    size_t n = npix(t), i;
    t->rgb = NULL;
    t->rgba8 = NULL;
    t->depth = NULL;
    t->sample_rgb = NULL;
    t->sample_depth = NULL;
    t->sample_state = NULL;
    if (!size_valid(t))
        return;
    if (bufs & 1) {
        t->rgb = (float *)malloc(n * 3 * sizeof(float));
        CHECK(t->rgb != NULL);
        for (i = 0; i < 3 * n; i++)
            t->rgb[i] = -1.0f - (float)((seed + i) % 7); /* negative: never a shaded value */
    }
    if (bufs & 2) {
        t->rgba8 = (unsigned char *)malloc(n * 4);
        CHECK(t->rgba8 != NULL);
        for (i = 0; i < 4 * n; i++)
            t->rgba8[i] = (unsigned char)((seed * 31u + i * 7u) & 0x7fu); /* alpha < 255 */
    }
    if (bufs & 4) {
        t->depth = (float *)malloc(n * sizeof(float));
        CHECK(t->depth != NULL);
        for (i = 0; i < n; i++) {
            unsigned k = (seed + (unsigned)i * 13u) % 5u;
            t->depth[i] = k == 0 ? 2.0f : k == 1 ? 0.25f : k == 2 ? 1.0f : k == 3 ? 0.75f : -1.0f;
        }
    }
    if (nsamp(t))
        samples_alloc(t, bufs, seed);
}

static float *dup_floats(const float *p, size_t n) {
    float *q = (float *)malloc(n * sizeof(float));
    CHECK(q != NULL);
    memcpy(q, p, n * sizeof(float));
    return q;
}

static void target_copy(phong_target *dst, const phong_target *src) {
    size_t n = npix(src);
    *dst = *src;
    dst->rgb = NULL;
    dst->rgba8 = NULL;
    dst->depth = NULL;
    if (!size_valid(src))
        return;
    if (src->rgb) {
        dst->rgb = (float *)malloc(n * 3 * sizeof(float));
        CHECK(dst->rgb != NULL);
        memcpy(dst->rgb, src->rgb, n * 3 * sizeof(float));
    }
    if (src->rgba8) {
        dst->rgba8 = (unsigned char *)malloc(n * 4);
        CHECK(dst->rgba8 != NULL);
        memcpy(dst->rgba8, src->rgba8, n * 4);
    }
    if (src->depth) {
        dst->depth = (float *)malloc(n * sizeof(float));
        CHECK(dst->depth != NULL);
        memcpy(dst->depth, src->depth, n * sizeof(float));
    }
    dst->sample_rgb = src->sample_rgb ? dup_floats(src->sample_rgb, n * nsamp(src) * 3) : NULL;
    dst->sample_depth = src->sample_depth ? dup_floats(src->sample_depth, n * nsamp(src)) : NULL;
    dst->sample_state = NULL;
    if (src->sample_state) {
        dst->sample_state = (unsigned char *)malloc(n);
        CHECK(dst->sample_state != NULL);
        memcpy(dst->sample_state, src->sample_state, n);
    }
}

static void target_free(phong_target *t) {
    free(t->rgb);
    free(t->rgba8);
    free(t->depth);
    free(t->sample_rgb);
    free(t->sample_depth);
    free(t->sample_state);
    t->rgb = NULL;
    t->rgba8 = NULL;
    t->depth = NULL;
    t->sample_rgb = NULL;
    t->sample_depth = NULL;
    t->sample_state = NULL;
}

static int target_equal(const phong_target *a, const phong_target *b) {
    size_t n = npix(a);
    if (!size_valid(a))
        return 1;
    if (a->rgb && memcmp(a->rgb, b->rgb, n * 3 * sizeof(float)) != 0)
        return 0;
    if (a->rgba8 && memcmp(a->rgba8, b->rgba8, n * 4) != 0)
        return 0;
    if (a->depth && memcmp(a->depth, b->depth, n * sizeof(float)) != 0)
        return 0;
    if (a->sample_rgb &&
        memcmp(a->sample_rgb, b->sample_rgb, n * nsamp(a) * 3 * sizeof(float)) != 0)
        return 0;
    if (a->sample_depth &&
        memcmp(a->sample_depth, b->sample_depth, n * nsamp(a) * sizeof(float)) != 0)
        return 0;
    if (a->sample_state && memcmp(a->sample_state, b->sample_state, n) != 0)
        return 0;
    return 1;
}

/* Like target_equal, but RGB compared as values: -0 equals +0. */
static int target_same_values(const phong_target *a, const phong_target *b) {
    size_t n = npix(a), i;
    phong_target ca = *a, cb = *b;
    if (!size_valid(a))
        return 1;
    if (a->rgb)
        for (i = 0; i < 3 * n; i++)
            if (!(a->rgb[i] == b->rgb[i]))
                return 0;
    ca.rgb = cb.rgb = NULL;
    return target_equal(&ca, &cb);
}

static int pixel_changed(const phong_target *a, const phong_target *b, size_t i) {
    size_t s = nsamp(a);
    return (a->rgb && memcmp(a->rgb + 3 * i, b->rgb + 3 * i, 3 * sizeof(float)) != 0) ||
           (a->rgba8 && memcmp(a->rgba8 + 4 * i, b->rgba8 + 4 * i, 4) != 0) ||
           (a->depth && memcmp(a->depth + i, b->depth + i, sizeof(float)) != 0) ||
           (a->sample_rgb &&
            memcmp(a->sample_rgb + 3 * i * s, b->sample_rgb + 3 * i * s, 3 * s * sizeof(float))) ||
           (a->sample_depth &&
            memcmp(a->sample_depth + i * s, b->sample_depth + i * s, s * sizeof(float))) ||
           (a->sample_state && a->sample_state[i] != b->sample_state[i]);
}

static int vec3_ok(phong_vec3 v) {
    return isfinite(v.x) && isfinite(v.y) && isfinite(v.z) && v.x >= 0.0f && v.y >= 0.0f &&
           v.z >= 0.0f;
}

static int vec3_finite(phong_vec3 v) {
    return isfinite(v.x) && isfinite(v.y) && isfinite(v.z);
}

/* ---- the checks ------------------------------------------------------------------ */

static void check_shade(const fuzz_case *c) {
    int i, j;
    for (i = 0; i < 4; i++) {
        phong_vec3 p = c->probe_p[i], n = c->probe_n[i], rgb;
        if (!vec3_finite(p) || !vec3_finite(n))
            continue;
        rgb = phong_shade(&c->env, &c->mat, p, n);
        CHECK(vec3_ok(rgb));
        for (j = 0; j < c->env.light_count; j++) {
            phong_vec3 l, ij = phong_light_incident(&c->lights[j], p, &l);
            float len2 = l.x * l.x + l.y * l.y + l.z * l.z;
            CHECK(vec3_ok(ij));
            CHECK(vec3_finite(l));
            CHECK(len2 == 0.0f || fabsf(len2 - 1.0f) < 1e-5f);
        }
    }
}

/* Draws c into a copy of base, with the scissor split in pieces; returns the copy. */
static void draw_tiled(const fuzz_case *c, const phong_target *base, phong_target *out,
                       unsigned cuts) {
    phong_render rs = c->rs;
    int x0 = rs.x0, y0 = rs.y0, x1 = rs.x1, y1 = rs.y1, xm, ym, k;
    target_copy(out, base);
    if (x0 == 0 && y0 == 0 && x1 == 0 && y1 == 0) {
        x1 = base->width;
        y1 = base->height;
    }
    xm = x0 + (int)(cuts % (unsigned)(x1 - x0 + 1));
    ym = y0 + (int)((cuts >> 8) % (unsigned)(y1 - y0 + 1));
    for (k = 0; k < 4; k++) {
        phong_stats st;
        phong_error e;
        rs.x0 = (k & 1) ? xm : x0;
        rs.x1 = (k & 1) ? x1 : xm;
        rs.y0 = (k & 2) ? ym : y0;
        rs.y1 = (k & 2) ? y1 : ym;
        if (rs.x0 == 0 && rs.y0 == 0 && rs.x1 == 0 && rs.y1 == 0)
            continue; /* an empty tile at the origin would mean "whole target" */
        memset(&st, 0, sizeof st);
        e = phong_draw(out, &c->mesh, &c->mat, &c->env, &rs, &st);
        CHECK(e == PHONG_OK);
    }
}

/* order[0..n) = a permutation of 0..n-1 drawn from *seed. */
static void shuffle(int *order, int n, unsigned *seed) {
    int k;
    for (k = 0; k < n; k++)
        order[k] = k;
    for (k = n - 1; k > 0; k--) {
        int j, t;
        *seed = *seed * 1103515245u + 12345u;
        j = (int)((*seed >> 8) % (unsigned)(k + 1));
        t = order[k];
        order[k] = order[j];
        order[j] = t;
    }
}

/* Draws c as a job into a copy of base: parts 1..8, tiles 1..64 pixels a
 * side, parts and tiles in orders drawn from seed. Returns its error. */
static phong_error draw_job(const fuzz_case *c, const phong_target *base, phong_target *out,
                            unsigned seed, phong_stats *st) {
    phong_job_desc d;
    phong_job *job;
    phong_error e;
    int order[MAX_DIM * MAX_DIM], n, k;
    target_copy(out, base);
    memset(&d, 0, sizeof d);
    d.parts = 1 + (int)(seed % 8u);
    d.tile_width = 1 + (int)((seed >> 3) % 64u);
    d.tile_height = 1 + (int)((seed >> 9) % 64u);
    e = phong_job_begin(&job, out, &c->mesh, &c->mat, &c->env, &c->rs, &d);
    if (e != PHONG_OK) {
        CHECK(job == NULL);
        return e;
    }
    n = phong_job_part_count(job);
    CHECK(n == d.parts);
    shuffle(order, n, &seed);
    for (k = 0; k < n; k++)
        CHECK(phong_job_vertices(job, order[k]) == PHONG_OK);
    shuffle(order, n, &seed);
    for (k = 0; k < n; k++)
        CHECK(phong_job_triangles(job, order[k]) == PHONG_OK);
    n = phong_job_tile_count(job);
    CHECK(n >= 1 && n <= MAX_DIM * MAX_DIM);
    shuffle(order, n, &seed);
    for (k = 0; k < n; k++)
        CHECK(phong_job_tile(job, order[k]) == PHONG_OK);
    phong_job_end(job, st);
    return PHONG_OK;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    static fuzz_case c;
    reader r;
    phong_target before, again;
    phong_stats st;
    phong_error e, ev;
    unsigned cuts;
    size_t n, changed = 0;
    int x, y, sx0, sy0, sx1, sy1;

    r.p = data;
    r.n = size;
    decode_case(&r, &c);
    cuts = rd_u8(&r) | (rd_u8(&r) << 8);
    {
        static const int counts[8] = {0, 0, 0, 0, 4, 8, 16, 2}; /* 2: refused */
        c.t.samples = counts[rd_u8(&r) % 8u];
    }

    ev = phong_lighting_validate(&c.env, &c.mat);
    if (ev == PHONG_OK)
        check_shade(&c);
    { /* a draw reads neither env.eye nor env.view_direction, and checks neither */
        phong_lighting seen = c.env;
        seen.eye = seen.view_direction = phong_v3(0.0f, 0.0f, 0.0f);
        ev = phong_lighting_validate(&seen, &c.mat);
    }

    target_alloc(&c.t, c.bufs, (unsigned)size);
    target_copy(&before, &c.t);
    memset(&st, 0, sizeof st);
    e = phong_draw(&c.t, &c.mesh, &c.mat, &c.env, &c.rs, &st);
#ifdef FUZZ_DRAW_STATS
    {
        static long runs, ok, drawn, px;
        runs++;
        ok += e == PHONG_OK;
        drawn += e == PHONG_OK && st.pixels > 0;
        px += st.pixels;
        if (runs % 20000 == 0)
            fprintf(stderr, "runs %ld ok %ld with pixels %ld pixels %ld\n", runs, ok, drawn, px);
    }
#endif

    if (ev != PHONG_OK || c.bad_index || !size_valid(&c.t) || c.t.samples == 2 ||
        (nsamp(&c.t) && !c.t.rgb))
        CHECK(e != PHONG_OK);
    if (e != PHONG_OK) {
        CHECK(target_equal(&c.t, &before));
        CHECK(draw_job(&c, &before, &again, cuts * 2654435761u, NULL) == e);
        CHECK(target_equal(&again, &before));
        target_free(&again);
        target_free(&c.t);
        target_free(&before);
        return 0;
    }

    /* a successful draw */
    CHECK(st.triangles == c.mesh.triangle_count);
    CHECK(st.culled >= 0 && st.clipped >= 0 && st.degenerate >= 0 && st.non_finite >= 0);
    CHECK(st.culled + st.clipped + st.degenerate + st.non_finite <= st.triangles);
    n = npix(&c.t);
    sx0 = c.rs.x0;
    sy0 = c.rs.y0;
    sx1 = c.rs.x1;
    sy1 = c.rs.y1;
    if (sx0 == 0 && sy0 == 0 && sx1 == 0 && sy1 == 0) {
        sx1 = c.t.width;
        sy1 = c.t.height;
    }
    for (y = 0; y < c.t.height; y++)
        for (x = 0; x < c.t.width; x++) {
            size_t k = (size_t)y * (size_t)c.t.width + (size_t)x;
            int inside = x >= sx0 && x < sx1 && y >= sy0 && y < sy1;
            int ch = pixel_changed(&c.t, &before, k);
            if (!inside)
                CHECK(!ch);
            changed += (size_t)ch;
            if (c.t.rgb) {
                CHECK(isfinite(c.t.rgb[3 * k]) && isfinite(c.t.rgb[3 * k + 1]) &&
                      isfinite(c.t.rgb[3 * k + 2]));
                if (ch) {
                    CHECK(c.t.rgb[3 * k] >= 0.0f && c.t.rgb[3 * k + 1] >= 0.0f &&
                          c.t.rgb[3 * k + 2] >= 0.0f);
                }
            }
            if (c.t.depth && c.t.depth[k] != before.depth[k])
                CHECK(c.t.depth[k] >= 0.0f && c.t.depth[k] <= 1.0f);
            if (c.t.rgba8 && ch && memcmp(c.t.rgba8 + 4 * k, before.rgba8 + 4 * k, 4) != 0)
                CHECK(c.t.rgba8[4 * k + 3] == 255);
        }
    CHECK((long)changed <= st.pixels);
    (void)n;

    /* the same draw again: same bits */
    target_copy(&again, &before);
    e = phong_draw(&again, &c.mesh, &c.mat, &c.env, &c.rs, NULL);
    CHECK(e == PHONG_OK);
    CHECK(target_equal(&again, &c.t));
    target_free(&again);

    /* on every narrower instruction-set path: same bits */
    {
        static const char *const isas[] = {"sse2", "avx2"};
        int q;
        for (q = 0; q < 2; q++) {
            setenv("PHONG_ISA", isas[q], 1);
            target_copy(&again, &before);
            e = phong_draw(&again, &c.mesh, &c.mat, &c.env, &c.rs, NULL);
            CHECK(e == PHONG_OK);
            CHECK(target_equal(&again, &c.t));
            target_free(&again);
        }
        unsetenv("PHONG_ISA");
    }

    /* split into tiles: same bits */
    draw_tiled(&c, &before, &again, cuts);
    CHECK(target_equal(&again, &c.t));
    target_free(&again);

    /* as a staged job, split at random: same bits, same counters */
    {
        phong_stats sj;
        memset(&sj, 0, sizeof sj);
        CHECK(draw_job(&c, &before, &again, cuts * 2654435761u + (unsigned)size, &sj) == PHONG_OK);
        CHECK(target_equal(&again, &c.t));
        CHECK(sj.triangles == st.triangles && sj.culled == st.culled && sj.clipped == st.clipped &&
              sj.degenerate == st.degenerate && sj.non_finite == st.non_finite &&
              sj.pixels == st.pixels && sj.imprecise == st.imprecise);
        target_free(&again);
    }

    /* the general kernel: same bits */
    if (c.rs.shading == PHONG_SHADING_PHONG || c.rs.shading == PHONG_SHADING_DEFAULT) {
        phong_render rg = c.rs;
        rg.flags |= PHONG_GENERIC;
        target_copy(&again, &before);
        e = phong_draw(&again, &c.mesh, &c.mat, &c.env, &rg, NULL);
        CHECK(e == PHONG_OK);
        /* the same pixels; a zero may differ in sign (a Cd of -0 passes validation) */
        CHECK(target_same_values(&again, &c.t));
        target_free(&again);
    }

    /* the resolve: state 1 pixels, into colours that stay finite */
    if (nsamp(&c.t)) {
        CHECK(phong_target_resolve(&c.t) == PHONG_OK);
        for (n = 0; n < 3 * npix(&c.t); n++)
            CHECK(isfinite(c.t.rgb[n]));
    }

    target_free(&c.t);
    target_free(&before);
    return 0;
}
