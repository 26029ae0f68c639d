/* test_shading.c - rendered pixels against analytic values: flat, Gouraud
 * (perspective-correct and affine), Phong on a plane, vertex colours, the
 * specialised per-pixel kernels against the general one, two-sided lighting
 * per facet, and the vertex normals phong_mesh_normals makes (the crease
 * rule, against a quadratic reference). How fast shaded spheres converge to
 * the exact sphere: test_accuracy.c.
 *
 * Every expected value comes from ref_shade(), the lighting equation of the
 * course (EQ 1-11, as the manual's THE LIGHTING EQUATION in phong.h states
 * it) written out again here in double precision, evaluated
 * at points and normals the test computes itself (world space: the equation
 * is invariant under the rigid view transform, so the library's eye-space
 * evaluation must agree). Nothing expected is obtained from phong.h.
 *
 * Tolerances, each derived where it is used:
 *   - float evaluation of the equation: ~30 roundings of O(1) values, each
 *     <= 6e-8 relative, and x^m multiplies the relative error of x by m:
 *     1e-5 absolute for colours of order 1 with m <= 12;
 *   - interpolation in float of attribute/w and 1/w planes over <= 64 px:
 *     a few 1e-7 relative;
 *   - vertex snapping to 1/256 px: a covered centre is interpolated as if it
 *     were moved by <= 1/512 px per axis (the convex blend of the vertex
 *     moves), so a value with screen gradient g (per px) may be off by
 *     (|gx| + |gy|) / 512. Tests with vertices exactly on the 1/256 grid have
 *     no such term. */
#include "test_draw.h"

#include <float.h>

/* ---- double-precision reference -------------------------------------------------------------- */

typedef struct d3 {
    double x, y, z;
} d3;

static d3 d3v(double x, double y, double z) {
    d3 r;
    r.x = x;
    r.y = y;
    r.z = z;
    return r;
}

static d3 d3f(phong_vec3 v) {
    return d3v(v.x, v.y, v.z);
}

static d3 d3add(d3 a, d3 b) {
    return d3v(a.x + b.x, a.y + b.y, a.z + b.z);
}

static d3 d3sub(d3 a, d3 b) {
    return d3v(a.x - b.x, a.y - b.y, a.z - b.z);
}

static d3 d3mul(d3 a, d3 b) {
    return d3v(a.x * b.x, a.y * b.y, a.z * b.z);
}

static d3 d3scale(d3 a, double s) {
    return d3v(a.x * s, a.y * s, a.z * s);
}

static double d3dot(d3 a, d3 b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

static d3 d3cross(d3 a, d3 b) {
    return d3v(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}

static d3 d3norm(d3 a) {
    double l = sqrt(d3dot(a, a));
    return l > 0.0 ? d3scale(a, 1.0 / l) : a;
}

typedef struct ref_env {
    d3 ambient;
    const phong_light *lights; /* world space */
    int count;
    int blinn, two_sided;
} ref_env;

static double pow01(double x, double e) {
    if (e == 0.0)
        return 1.0; /* 0^0 = 1 */
    return x > 0.0 ? pow(x, e) : 0.0;
}

/* I = ka Cd Ia + sum_j [kd Cd Ij max(0, n.l) + ks Cs Ij max(0, r.v)^m], r = 2n(n.l) - l;
 * nothing from a light with n.l <= 0. Ij = I c times spot (cos a)^s (0 behind), cone (1 inside
 * the half-angle, boundary included), attenuation min(1, atten/D) or min(1, 1/(c1+c2D+c3D^2)).
 * p, n, v in world space; n and v need not be unit. cd is the diffuse colour. */
static d3 ref_shade(const ref_env *e, const phong_material *m, d3 cd, d3 p, d3 n, d3 v) {
    d3 c = d3scale(d3mul(cd, e->ambient), m->ka);
    int j;
    n = d3norm(n);
    v = d3norm(v);
    if (e->two_sided && d3dot(n, v) < 0.0)
        n = d3scale(n, -1.0);
    for (j = 0; j < e->count; j++) {
        const phong_light *L = &e->lights[j];
        d3 l, ij = d3scale(d3f(L->color), L->intensity);
        double nl, sp;
        if (L->type == PHONG_LIGHT_DIRECTIONAL) {
            l = d3norm(d3f(L->direction));
        } else {
            d3 dv = d3sub(d3f(L->position), p);
            double dist = sqrt(d3dot(dv, dv)), f = 1.0;
            l = d3scale(dv, 1.0 / dist);
            if (L->beam) {
                double ca = -d3dot(l, d3norm(d3f(L->axis)));
                if ((L->beam & PHONG_BEAM_CONE) && !(ca >= cos((double)L->cone_angle)))
                    f = 0.0;
                if (L->beam & PHONG_BEAM_SPOT)
                    f *= ca > 0.0 ? pow01(ca, L->spot_exponent) : 0.0;
            }
            if (L->attenuation == PHONG_ATTEN_INVERSE)
                f *= fmin(1.0, L->atten / dist);
            else if (L->attenuation == PHONG_ATTEN_QUADRATIC)
                f *= fmin(1.0, 1.0 / (L->c1 + L->c2 * dist + L->c3 * dist * dist));
            ij = d3scale(ij, f);
        }
        nl = d3dot(n, l);
        if (!(nl > 0.0))
            continue;
        if (e->blinn) {
            sp = pow01(d3dot(n, d3norm(d3add(l, v))), m->m);
        } else {
            d3 r = d3sub(d3scale(n, 2.0 * nl), l);
            sp = pow01(d3dot(r, v), m->m);
        }
        c = d3add(c, d3mul(ij, d3add(d3scale(cd, m->kd * nl), d3scale(d3f(m->cs), m->ks * sp))));
    }
    return c;
}

/* ---- helpers --------------------------------------------------------------------------------- */

static phong_mesh mesh_of(phong_vec3 *pos, phong_vec3 *nrm, int nv, unsigned *idx, int nt) {
    phong_mesh m;
    memset(&m, 0, sizeof m);
    m.positions = pos;
    m.normals = nrm;
    m.vertex_count = nv;
    m.indices = idx;
    m.triangle_count = nt;
    return m;
}

#define SENTINEL (-1.0f) /* colours are never negative: a pixel still at -1 was not drawn */

static void target_make(phong_target *t, int w, int h) {
    assert_int_equal(phong_target_create(t, w, h, PHONG_BUFFER_RGB | PHONG_BUFFER_DEPTH), PHONG_OK);
    phong_target_clear(t, phong_v3(SENTINEL, SENTINEL, SENTINEL), 1.0f);
}

static int drawn(const phong_target *t, int i) {
    return t->rgb[3 * i] != SENTINEL;
}

/* max over channels of |rendered - want| / tol, failing when > 1 */
static double check_px(const phong_target *t, int i, d3 want, double tol) {
    const float *c = t->rgb + 3 * i;
    double e = fmax(fabs(c[0] - want.x), fmax(fabs(c[1] - want.y), fabs(c[2] - want.z)));
    assert_close(c[0], want.x, tol);
    assert_close(c[1], want.y, tol);
    assert_close(c[2], want.z, tol);
    return e;
}

/* The eye-space point of depth z (< 0) seen at pixel-space (sx, sy) under proj_exact. */
static phong_vec3 unproject_exact(double sx, double sy, double z, int w, int h) {
    double nx = 2.0 * sx / w - 1.0, ny = 1.0 - 2.0 * sy / h;
    return phong_v3((float)(nx * -z), (float)(ny * -z), (float)z);
}

/* A camera in double: look_at basis and the ray through a pixel centre. */
typedef struct cam {
    d3 eye, s, u, f; /* f forward; eye-space x = s, y = u, -z = f */
    double tan_half, aspect;
} cam;

static cam cam_make(d3 eye, d3 center, d3 up, double fovy, double aspect) {
    cam c;
    c.eye = eye;
    c.f = d3norm(d3sub(center, eye));
    c.s = d3norm(d3cross(c.f, up));
    c.u = d3cross(c.s, c.f);
    c.tan_half = tan(0.5 * fovy);
    c.aspect = aspect;
    return c;
}

static d3 cam_ray(const cam *c, double px, double py, int w, int h) {
    double nx = 2.0 * px / w - 1.0, ny = 1.0 - 2.0 * py / h;
    d3 d = d3add(d3scale(c->s, nx * c->tan_half * c->aspect), d3scale(c->u, ny * c->tan_half));
    return d3add(d, c->f);
}

/* ---- flat ------------------------------------------------------------------------------------ */

/* Identity matrices (eye space = world = NDC), a directional light, an infinite viewer (v = +Z
 * in eye space for phong_draw): one value for the whole facet, EQ 1-6 with the face normal.
 * n = normalize((b - a) x (c - a)) = normalize(-0.53, -0.81, 2.19) = (-0.2214, -0.3383, 0.9146)
 * l = normalize(0.3, 0.2, 1) = (0.2822, 0.1881, 0.9407): n.l = 0.7343
 * r = 2 n (n.l) - l = (-0.6073, -0.6850, 0.4025): r.v = 0.4025, ^12 = 1.809e-5
 * I = 0.3 Cd Ia + 1.2 c (0.6 Cd 0.7343 + 0.5 Cs 1.809e-5), Cd = (.8, .5, .3), c = (1, .9, .7),
 *   Ia = (.2, .25, .3): R = 0.048 + 1.2 (0.352466 + 0.000009) = 0.470969. Tolerance 1e-5 (the
 *   float equation, see the top); the facet colour does not depend on the pixel. */
static void test_flat_directional(void **state) {
    phong_vec3 pos[3] = {{-0.8f, -0.7f, -0.3f}, {0.7f, -0.6f, 0.1f}, {-0.2f, 0.8f, 0.4f}};
    unsigned idx[3] = {0, 1, 2};
    phong_mesh m = mesh_of(pos, NULL, 3, idx, 1);
    phong_light sun =
        phong_light_directional(phong_v3(0.3f, 0.2f, 1.0f), phong_v3(1, 0.9f, 0.7f), 1.2f);
    phong_material mat =
        mat_make(phong_v3(0.8f, 0.5f, 0.3f), phong_v3(1, 1, 1), 12.0f, 0.3f, 0.6f, 0.5f);
    phong_lighting env;
    phong_render r;
    phong_target t;
    ref_env re;
    d3 n, want;
    int i, count = 0;
    double err = 0.0;
    (void)state;
    memset(&env, 0, sizeof env);
    env.ambient = phong_v3(0.2f, 0.25f, 0.3f);
    env.lights = &sun;
    env.light_count = 1;
    env.viewer = PHONG_VIEWER_INFINITE;
    memset(&r, 0, sizeof r);
    r.shading = PHONG_SHADING_FLAT;
    re.ambient = d3f(env.ambient);
    re.lights = &sun;
    re.count = 1;
    re.blinn = re.two_sided = 0;
    n = d3cross(d3sub(d3f(pos[1]), d3f(pos[0])), d3sub(d3f(pos[2]), d3f(pos[0])));
    want = ref_shade(&re, &mat, d3f(mat.cd), d3v(0, 0, 0), n, d3v(0, 0, 1));
    assert_close(want.x, 0.470969, 1e-6); /* the hand value above */
    target_make(&t, 32, 32);
    assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, NULL), PHONG_OK);
    for (i = 0; i < 32 * 32; i++)
        if (drawn(&t, i)) {
            err = fmax(err, check_px(&t, i, want, 1e-5));
            count++;
        }
    assert_true(count > 250);
    print_message("flat, directional + infinite viewer: %d px, max error %.2g\n", count, err);
    phong_target_destroy(&t);
}

/* A real camera (look_at + perspective), a point light with EQ 11 attenuation and a local
 * viewer: flat shading evaluates the equation once, at the facet's centroid with its face
 * normal and v toward the eye from the centroid (computed here in world space). The view
 * matrix in float moves eye-space coordinates (~4) by ~1e-6, the equation in float with m = 8:
 * 1e-5. */
static void test_flat_point_local(void **state) {
    phong_vec3 pos[3] = {{-1.0f, -0.5f, 0.0f}, {1.2f, -0.3f, -0.5f}, {0.1f, 1.1f, 0.3f}};
    unsigned idx[3] = {0, 1, 2};
    phong_mesh m = mesh_of(pos, NULL, 3, idx, 1);
    phong_light lamp = phong_light_attenuated_quadratic(phong_v3(0.7f, -1.2f, 1.3f), 0.5f, 0.2f,
                                                        0.1f, phong_v3(1, 1, 0.9f), 1.5f);
    phong_material mat =
        mat_make(phong_v3(0.3f, 0.6f, 0.9f), phong_v3(0.9f, 0.8f, 0.7f), 8.0f, 0.25f, 0.6f, 0.6f);
    phong_vec3 eye = phong_v3(0.5f, 0.4f, 3.5f);
    phong_lighting env;
    phong_render r;
    phong_target t;
    ref_env re;
    d3 n, ctr, want;
    int i, count = 0;
    double err = 0.0;
    (void)state;
    memset(&env, 0, sizeof env);
    env.ambient = phong_v3(0.1f, 0.1f, 0.1f);
    env.lights = &lamp;
    env.light_count = 1;
    memset(&r, 0, sizeof r);
    r.shading = PHONG_SHADING_FLAT;
    r.view = phong_mat4_look_at(eye, phong_v3(0, 0, 0), phong_v3(0, 1, 0));
    r.projection = phong_mat4_perspective(0.9f, 1.0f, 0.5f, 20.0f);
    re.ambient = d3f(env.ambient);
    re.lights = &lamp;
    re.count = 1;
    re.blinn = re.two_sided = 0;
    n = d3cross(d3sub(d3f(pos[1]), d3f(pos[0])), d3sub(d3f(pos[2]), d3f(pos[0])));
    ctr = d3scale(d3add(d3f(pos[0]), d3add(d3f(pos[1]), d3f(pos[2]))), 1.0 / 3.0);
    want = ref_shade(&re, &mat, d3f(mat.cd), ctr, n, d3sub(d3f(eye), ctr));
    target_make(&t, 32, 32);
    assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, NULL), PHONG_OK);
    for (i = 0; i < 32 * 32; i++)
        if (drawn(&t, i)) {
            err = fmax(err, check_px(&t, i, want, 1e-5));
            count++;
        }
    assert_true(count > 100);
    /* the highlight term is really in play: the value differs from the diffuse-only one */
    {
        phong_material nospec = mat;
        nospec.ks = 0.0f;
        assert_true(fabs(ref_shade(&re, &nospec, d3f(mat.cd), ctr, n, d3sub(d3f(eye), ctr)).x -
                         want.x) > 1e-3);
    }
    print_message("flat, point light + local viewer: %d px, max error %.2g\n", count, err);
    phong_target_destroy(&t);
}

/* ---- Gouraud --------------------------------------------------------------------------------- */

/* A 3x3 grid of vertices ON pixel centres (8.5, 32.5, 56.5 in x and y) of a 64x64 target, at
 * eye-space depths from -2 to -3.5 (so 1/w varies by 1.75x: perspective matters), each vertex
 * with its own normal; view = identity (eye at the origin), proj_exact. Vertex colours are the
 * equation at the vertex (point light, local viewer v = -p). The vertex positions round to
 * float within 1e-6 px of the centres and snap exactly onto them: no snapping term. */
#define GN 3

typedef struct gouraud_scene {
    phong_vec3 pos[GN * GN], nrm[GN * GN], col[GN * GN];
    double sx[GN * GN], sy[GN * GN], w[GN * GN];
    d3 lit[GN * GN]; /* the equation at each vertex, in double */
    unsigned idx[(GN - 1) * (GN - 1) * 6];
    phong_light light;
    phong_material mat;
    phong_lighting env;
    phong_mesh mesh;
} gouraud_scene;

static void gouraud_make(gouraud_scene *g, int vcolors) {
    ref_env re;
    int i, j, k = 0;
    g->light = phong_light_positional(phong_v3(1.0f, 2.0f, 0.5f), phong_v3(1, 0.95f, 0.9f), 1.3f);
    g->mat = mat_make(phong_v3(0.7f, 0.5f, 0.4f), phong_v3(1, 1, 1), 5.0f, 0.3f, 0.6f, 0.5f);
    memset(&g->env, 0, sizeof g->env);
    g->env.ambient = phong_v3(0.2f, 0.2f, 0.2f);
    g->env.lights = &g->light;
    g->env.light_count = 1;
    re.ambient = d3f(g->env.ambient);
    re.lights = &g->light;
    re.count = 1;
    re.blinn = re.two_sided = 0;
    for (j = 0; j < GN; j++)
        for (i = 0; i < GN; i++) {
            int v = j * GN + i;
            double z = -(2.0 + 0.6 * i + 0.3 * j + (i == 1 && j == 1 ? 0.2 : 0.0));
            g->sx[v] = 8.5 + 24.0 * i;
            g->sy[v] = 8.5 + 24.0 * j;
            g->w[v] = -z;
            g->pos[v] = unproject_exact(g->sx[v], g->sy[v], z, 64, 64);
            g->nrm[v] = phong_v3(0.3f * (float)(i - 1) + 0.1f * (float)j,
                                 0.25f * (float)(j - 1) - 0.05f * (float)i, 1.0f);
            g->col[v] = phong_v3(0.2f + 0.35f * (float)i, 0.9f - 0.3f * (float)j,
                                 0.3f + 0.1f * (float)(i + j));
            g->lit[v] = ref_shade(&re, &g->mat, vcolors ? d3f(g->col[v]) : d3f(g->mat.cd),
                                  d3f(g->pos[v]), d3f(g->nrm[v]), d3scale(d3f(g->pos[v]), -1.0));
        }
    for (j = 0; j < GN - 1; j++)
        for (i = 0; i < GN - 1; i++) {
            unsigned a = (unsigned)(j * GN + i), b = a + 1, c = a + GN + 1, d = a + GN;
            unsigned q[6] = {a, b, c, a, c, d};
            memcpy(g->idx + k, q, sizeof q);
            k += 6;
        }
    g->mesh = mesh_of(g->pos, g->nrm, GN * GN, g->idx, (GN - 1) * (GN - 1) * 2);
    if (vcolors)
        g->mesh.colors = g->col;
}

/* Screen barycentrics of pixel-space point (px, py) in triangle t; 0 when it is outside. */
static int tri_bary(const gouraud_scene *g, int t, double px, double py, double b[3]) {
    const unsigned *q = g->idx + 3 * t;
    double x0 = g->sx[q[0]], y0 = g->sy[q[0]], x1 = g->sx[q[1]], y1 = g->sy[q[1]];
    double x2 = g->sx[q[2]], y2 = g->sy[q[2]];
    double det = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
    b[1] = ((px - x0) * (y2 - y0) - (x2 - x0) * (py - y0)) / det;
    b[2] = ((x1 - x0) * (py - y0) - (px - x0) * (y1 - y0)) / det;
    b[0] = 1.0 - b[1] - b[2];
    return b[0] >= -1e-12 && b[1] >= -1e-12 && b[2] >= -1e-12;
}

/* The blend of vals at pixel centre (px, py): screen barycentrics b_i of the triangle that
 * contains it; perspective-correct weights b_i / w_i / sum_j (b_j / w_j), or b_i (affine).
 * On an edge shared by two triangles both give the same blend (the third weight is 0).
 * Returns 0 when no triangle contains the centre. */
static int gouraud_blend(const gouraud_scene *g, const d3 *vals, double px, double py, int affine,
                         d3 *out) {
    int t, k;
    for (t = 0; t < g->mesh.triangle_count; t++) {
        const unsigned *q = g->idx + 3 * t;
        double b[3], s = 0.0;
        d3 c = d3v(0, 0, 0);
        if (!tri_bary(g, t, px, py, b))
            continue;
        for (k = 0; k < 3; k++) {
            double wk = affine ? b[k] : b[k] / g->w[q[k]];
            c = d3add(c, d3scale(vals[q[k]], wk));
            s += wk;
        }
        *out = d3scale(c, 1.0 / s);
        return 1;
    }
    return 0;
}

/* Interpolation in float: the planes of c/w and 1/w are evaluated at up to 48 px from their
 * reference pixel (a few 1e-7 relative each), the vertex lighting itself (m = 5) ~1e-6: 2e-6. */
#define GOURAUD_TOL 2e-6

static void gouraud_run(int affine, double *err_out, double *diff_out) {
    gouraud_scene g;
    phong_render r;
    phong_target t;
    int x, y, count = 0;
    double err = 0.0, diff = 0.0;
    /* pixels of the vertices that the top-left rule gives to some triangle: the top-left one,
     * the top and left edge midpoints, and the interior centre */
    const int vpix[4][2] = {{8, 8}, {32, 8}, {8, 32}, {32, 32}};
    const int vid[4] = {0, 1, 3, 4};
    gouraud_make(&g, 0);
    memset(&r, 0, sizeof r);
    r.shading = PHONG_SHADING_GOURAUD;
    r.projection = proj_exact();
    r.flags = affine ? PHONG_AFFINE : 0u;
    target_make(&t, 64, 64);
    assert_int_equal(phong_draw(&t, &g.mesh, &g.mat, &g.env, &r, NULL), PHONG_OK);
    for (x = 0; x < 4; x++) {
        int i = vpix[x][1] * 64 + vpix[x][0];
        assert_true(drawn(&t, i));
        /* a vertex pixel is the vertex colour: its own barycentric weight is 1 */
        err = fmax(err, check_px(&t, i, g.lit[vid[x]], GOURAUD_TOL));
    }
    for (y = 0; y < 64; y++)
        for (x = 0; x < 64; x++) {
            d3 want, other;
            int i = y * 64 + x;
            if (!drawn(&t, i))
                continue;
            assert_true(gouraud_blend(&g, g.lit, x + 0.5, y + 0.5, affine, &want));
            gouraud_blend(&g, g.lit, x + 0.5, y + 0.5, !affine, &other);
            err = fmax(err, check_px(&t, i, want, GOURAUD_TOL));
            diff = fmax(diff, fabs(want.x - other.x));
            count++;
        }
    assert_int_equal(count, 48 * 48); /* [8.5, 56.5)^2: columns and rows 8..55 */
    *err_out = err;
    *diff_out = diff;
    phong_target_destroy(&t);
}

static void test_gouraud_perspective(void **state) {
    double err, diff;
    (void)state;
    gouraud_run(0, &err, &diff);
    /* the test tells the two blends apart: they differ by far more than the tolerance */
    assert_true(diff > 1e-2);
    print_message("gouraud perspective-correct: max error %.2g (blends differ by up to %.3f)\n",
                  err, diff);
}

static void test_gouraud_affine(void **state) {
    double err, diff;
    (void)state;
    gouraud_run(1, &err, &diff);
    assert_true(diff > 1e-2);
    print_message("gouraud PHONG_AFFINE: max error %.2g\n", err);
}

/* ---- vertex colours -------------------------------------------------------------------------- */

/* ka = 1, kd = ks = 0, Ia = 1: I = Cd, so the image shows Cd itself. Flat: the mean of the
 * facet's three vertex colours (Cd "at the centroid"). Gouraud and Phong: Cd interpolated,
 * perspective-correct (or affine with PHONG_AFFINE). Same grid as the Gouraud test; tolerance
 * as there (no lighting error: 1 * Cd * 1 is exact). */
static void vertex_colors_run(phong_shading mode) {
    gouraud_scene g;
    d3 cols[GN * GN];
    phong_target t;
    int affine, x, y, k, count;
    double err = 0.0;
    gouraud_make(&g, 1);
    g.mat = mat_make(phong_v3(0.1f, 0.1f, 0.1f), phong_v3(1, 1, 1), 5.0f, 1.0f, 0.0f, 0.0f);
    g.env.ambient = phong_v3(1, 1, 1);
    for (k = 0; k < GN * GN; k++)
        cols[k] = d3f(g.col[k]);
    target_make(&t, 64, 64);
    for (affine = 0; affine < 2; affine++) {
        phong_render r;
        memset(&r, 0, sizeof r);
        r.shading = mode;
        r.projection = proj_exact();
        r.flags = affine ? PHONG_AFFINE : 0u;
        phong_target_clear(&t, phong_v3(SENTINEL, SENTINEL, SENTINEL), 1.0f);
        assert_int_equal(phong_draw(&t, &g.mesh, &g.mat, &g.env, &r, NULL), PHONG_OK);
        count = 0;
        for (y = 0; y < 64; y++)
            for (x = 0; x < 64; x++) {
                int i = y * 64 + x;
                d3 want = d3v(-1, -1, -1);
                if (!drawn(&t, i))
                    continue;
                count++;
                if (mode == PHONG_SHADING_FLAT) {
                    /* the mean Cd of the facet holding the centre; a centre on a shared edge
                     * belongs to one of the two facets: take the one that matches */
                    int tt, found = 0;
                    double best = 1e30, b[3];
                    for (tt = 0; tt < g.mesh.triangle_count; tt++) {
                        const unsigned *q = g.idx + 3 * tt;
                        d3 mean;
                        double e;
                        if (!tri_bary(&g, tt, x + 0.5, y + 0.5, b))
                            continue;
                        found = 1;
                        mean = d3scale(d3add(cols[q[0]], d3add(cols[q[1]], cols[q[2]])), 1.0 / 3.0);
                        e = fabs(t.rgb[3 * i] - mean.x) + fabs(t.rgb[3 * i + 1] - mean.y);
                        if (e < best) {
                            best = e;
                            want = mean;
                        }
                    }
                    assert_true(found);
                } else {
                    assert_true(gouraud_blend(&g, cols, x + 0.5, y + 0.5, affine, &want));
                }
                err = fmax(err, check_px(&t, i, want, GOURAUD_TOL));
            }
        assert_int_equal(count, 48 * 48);
    }
    print_message("vertex colours, %s (both interpolations): max error %.2g\n",
                  mode == PHONG_SHADING_FLAT      ? "flat"
                  : mode == PHONG_SHADING_GOURAUD ? "gouraud"
                                                  : "phong",
                  err);
    phong_target_destroy(&t);
}

static void test_vertex_colors_flat(void **state) {
    (void)state;
    vertex_colors_run(PHONG_SHADING_FLAT);
}

static void test_vertex_colors_gouraud(void **state) {
    (void)state;
    vertex_colors_run(PHONG_SHADING_GOURAUD);
}

static void test_vertex_colors_phong(void **state) {
    (void)state;
    vertex_colors_run(PHONG_SHADING_PHONG);
}

/* ---- Phong on a plane ------------------------------------------------------------------------ */

/* phong_mesh_plane(4, 4) scaled to [-3, 3]^2 and turned into the floor y = 0 (normal +y) by
 * r.model, seen by a perspective camera; a point light (EQ 11 attenuation, or a spot) and a
 * local viewer. Every covered pixel must equal the equation at the exact point where its
 * centre's ray meets the plane, with n = +y and v toward the camera. Tolerance per pixel:
 * 1e-5 (float equation and float interpolation of eye position ~1e-6 relative, m = 10) plus
 * the snapping term (|gx| + |gy|) / 512 with the analytic colour gradient per pixel estimated
 * by central differences. */
static void phong_plane_run(int spot, double *max_err, double *max_ratio, int *count_out) {
    const int W = 64, H = 64;
    const double pi = 3.14159265358979323846;
    phong_mesh plane;
    phong_light lamp;
    phong_material mat =
        mat_make(phong_v3(0.7f, 0.6f, 0.5f), phong_v3(1, 1, 1), 10.0f, 0.3f, 0.6f, 0.5f);
    phong_vec3 eye = phong_v3(0.3f, 2.5f, 4.0f), center = phong_v3(0.0f, 0.0f, -0.5f);
    phong_lighting env;
    phong_render r;
    phong_target t;
    ref_env re;
    cam c;
    int x, y, count = 0;
    double err = 0.0, ratio = 0.0;
    if (spot) {
        lamp = phong_light_spot(phong_v3(0.5f, 1.5f, 0.8f), phong_v3(-0.2f, -1.0f, -0.3f), 3.0f,
                                phong_v3(1, 1, 1), 1.4f);
        lamp.beam |= PHONG_BEAM_CONE;
        lamp.cone_angle = 0.9f;
    } else {
        lamp = phong_light_attenuated_quadratic(phong_v3(0.5f, 1.5f, 0.8f), 1.0f, 0.1f, 0.05f,
                                                phong_v3(1, 0.9f, 0.8f), 1.5f);
    }
    memset(&env, 0, sizeof env);
    env.ambient = phong_v3(0.1f, 0.1f, 0.1f);
    env.lights = &lamp;
    env.light_count = 1;
    re.ambient = d3f(env.ambient);
    re.lights = &lamp;
    re.count = 1;
    re.blinn = re.two_sided = 0;
    memset(&r, 0, sizeof r);
    r.shading = PHONG_SHADING_PHONG;
    r.model = phong_mat4_mul(phong_mat4_rotate((float)(-pi / 2), phong_v3(1, 0, 0)),
                             phong_mat4_scale(phong_v3(3, 3, 1)));
    r.view = phong_mat4_look_at(eye, center, phong_v3(0, 1, 0));
    r.projection = phong_mat4_perspective(0.9f, 1.0f, 0.5f, 20.0f);
    c = cam_make(d3f(eye), d3f(center), d3v(0, 1, 0), 0.9, 1.0);
    assert_int_equal(phong_mesh_plane(&plane, 4, 4), PHONG_OK);
    target_make(&t, W, H);
    assert_int_equal(phong_draw(&t, &plane, &mat, &env, &r, NULL), PHONG_OK);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            int i = y * W + x, k;
            d3 val[5];
            const double off[5][2] = {{0, 0}, {0.5, 0}, {-0.5, 0}, {0, 0.5}, {0, -0.5}};
            double tol, e, gx, gy;
            if (!drawn(&t, i))
                continue;
            for (k = 0; k < 5; k++) {
                d3 d = cam_ray(&c, x + 0.5 + off[k][0], y + 0.5 + off[k][1], W, H);
                d3 p = d3add(c.eye, d3scale(d, -c.eye.y / d.y));
                if (k == 0) /* the ray of a covered pixel meets the square (within snapping) */
                    assert_true(d.y < 0.0 && fabs(p.x) < 3.01 && fabs(p.z) < 3.01);
                val[k] = ref_shade(&re, &mat, d3f(mat.cd), p, d3v(0, 1, 0), d3sub(c.eye, p));
            }
            gx = fmax(fabs(val[1].x - val[2].x),
                      fmax(fabs(val[1].y - val[2].y), fabs(val[1].z - val[2].z)));
            gy = fmax(fabs(val[3].x - val[4].x),
                      fmax(fabs(val[3].y - val[4].y), fabs(val[3].z - val[4].z)));
            tol = 1e-5 + (gx + gy) / 512.0;
            e = check_px(&t, i, val[0], tol);
            err = fmax(err, e);
            ratio = fmax(ratio, e / tol);
            count++;
        }
    *max_err = err;
    *max_ratio = ratio;
    *count_out = count;
    phong_mesh_free(&plane);
    phong_target_destroy(&t);
}

static void test_phong_plane_point(void **state) {
    double err, ratio;
    int count;
    (void)state;
    phong_plane_run(0, &err, &ratio, &count);
    assert_true(count > 2000);
    print_message("phong plane, attenuated point light: %d px, max error %.2g (%.2f of tol)\n",
                  count, err, ratio);
}

static void test_phong_plane_spot(void **state) {
    double err, ratio;
    int count;
    (void)state;
    phong_plane_run(1, &err, &ratio, &count);
    assert_true(count > 2000);
    print_message("phong plane, spot + cone light: %d px, max error %.2g (%.2f of tol)\n", count,
                  err, ratio);
}

/* ---- specialised kernels against the general one --------------------------------------------- */

/* Renders the scene with r.flags = 0 (the narrowest kernel for it) and with PHONG_GENERIC
 * (the run-time-everything kernel): the rgb floats must be identical, bit for bit. */
static void same_bits(const phong_mesh *m, const phong_material *mat, const phong_lighting *env,
                      const phong_render *r0, const char *what) {
    phong_render r = *r0;
    phong_target a, b;
    long lit = 0;
    int i;
    target_make(&a, 48, 48);
    target_make(&b, 48, 48);
    r.flags = 0;
    assert_int_equal(phong_draw(&a, m, mat, env, &r, NULL), PHONG_OK);
    r.flags = PHONG_GENERIC;
    assert_int_equal(phong_draw(&b, m, mat, env, &r, NULL), PHONG_OK);
    for (i = 0; i < 48 * 48; i++)
        lit += drawn(&a, i) && a.rgb[3 * i] + a.rgb[3 * i + 1] + a.rgb[3 * i + 2] > 0.0f;
    if (memcmp(a.rgb, b.rgb, 48 * 48 * 3 * sizeof(float)) != 0) {
        int diff = 0;
        for (i = 0; i < 48 * 48 * 3; i++)
            diff += memcmp(a.rgb + i, b.rgb + i, sizeof(float)) != 0;
        print_error("%s: %d floats differ between the specialised and the generic kernel\n", what,
                    diff);
        fail();
    }
    assert_true(lit > 300); /* the comparison is about a real image */
    phong_target_destroy(&a);
    phong_target_destroy(&b);
}

static void test_kernels_match_generic(void **state) {
    phong_mesh sphere, plane;
    phong_vec3 *colors;
    phong_light L[3];
    phong_material shiny =
        mat_make(phong_v3(0.7f, 0.4f, 0.3f), phong_v3(1, 0.9f, 0.8f), 12.0f, 0.3f, 0.6f, 0.5f);
    phong_material matte = shiny, odd_m = shiny, no_cs = shiny;
    phong_lighting env;
    phong_render r;
    int i;
    (void)state;
    matte.ks = 0.0f;
    odd_m.m = 7.3f; /* not an integer exponent */
    no_cs.cs = phong_v3(0, 0, 0);
    assert_int_equal(phong_mesh_sphere(&sphere, 16, 8), PHONG_OK);
    assert_int_equal(phong_mesh_plane(&plane, 3, 3), PHONG_OK);
    memset(&env, 0, sizeof env);
    env.ambient = phong_v3(0.15f, 0.15f, 0.2f);
    env.lights = L;
    memset(&r, 0, sizeof r);
    r.shading = PHONG_SHADING_PHONG;
    r.view = phong_mat4_look_at(phong_v3(0.5f, 0.8f, 3.0f), phong_v3(0, 0, 0), phong_v3(0, 1, 0));
    r.projection = phong_mat4_perspective(0.9f, 1.0f, 0.5f, 20.0f);

    L[0] = phong_light_directional(phong_v3(1, 1.5f, 2), phong_v3(1, 1, 1), 1.0f);
    L[1] = phong_light_positional(phong_v3(-1.5f, 1.0f, 2.0f), phong_v3(0.9f, 0.8f, 1), 1.2f);
    L[2] = phong_light_spot(phong_v3(1.5f, 2.0f, 1.5f), phong_v3(-1.5f, -2.0f, -1.5f), 6.0f,
                            phong_v3(1, 0.7f, 0.5f), 1.5f);

    env.light_count = 1; /* directional only */
    env.viewer = PHONG_VIEWER_INFINITE;
    same_bits(&sphere, &matte, &env, &r, "directional, ks = 0, infinite viewer");
    same_bits(&sphere, &shiny, &env, &r, "directional, infinite viewer");
    same_bits(&sphere, &no_cs, &env, &r, "directional, Cs = 0");
    env.viewer = PHONG_VIEWER_LOCAL;
    same_bits(&sphere, &shiny, &env, &r, "directional, local viewer");
    same_bits(&sphere, &odd_m, &env, &r, "directional, m = 7.3");

    env.lights = L + 1; /* positional */
    same_bits(&sphere, &matte, &env, &r, "point, ks = 0");
    same_bits(&sphere, &shiny, &env, &r, "point");
    env.viewer = PHONG_VIEWER_INFINITE;
    same_bits(&sphere, &shiny, &env, &r, "point, infinite viewer");
    env.viewer = PHONG_VIEWER_LOCAL;
    L[1].attenuation = PHONG_ATTEN_INVERSE;
    L[1].atten = 2.0f;
    same_bits(&sphere, &shiny, &env, &r, "point, EQ 10 attenuation");
    L[1].attenuation = PHONG_ATTEN_QUADRATIC;
    L[1].c1 = 0.5f;
    L[1].c2 = 0.2f;
    L[1].c3 = 0.1f;
    same_bits(&sphere, &shiny, &env, &r, "point, EQ 11 attenuation");

    env.lights = L + 2; /* spot, then cone, then both with attenuation */
    same_bits(&sphere, &shiny, &env, &r, "spot");
    same_bits(&sphere, &matte, &env, &r, "spot, ks = 0");
    L[2].beam = PHONG_BEAM_CONE;
    L[2].cone_angle = 0.35f;
    same_bits(&sphere, &shiny, &env, &r, "cone");
    L[2].beam = PHONG_BEAM_CONE | PHONG_BEAM_SPOT;
    L[2].attenuation = PHONG_ATTEN_INVERSE;
    L[2].atten = 2.5f;
    same_bits(&sphere, &shiny, &env, &r, "spot + cone + attenuation");

    env.lights = L; /* all three */
    env.light_count = 3;
    same_bits(&sphere, &shiny, &env, &r, "three lights");
    env.specular = PHONG_SPECULAR_BLINN;
    same_bits(&sphere, &shiny, &env, &r, "three lights, Blinn");
    env.light_count = 1;
    same_bits(&sphere, &shiny, &env, &r, "directional, Blinn");
    env.specular = PHONG_SPECULAR_REFLECT;

    /* vertex colours */
    colors = (phong_vec3 *)malloc(sizeof(phong_vec3) * (size_t)sphere.vertex_count);
    assert_non_null(colors);
    for (i = 0; i < sphere.vertex_count; i++)
        colors[i] =
            phong_v3(0.5f + 0.5f * sphere.positions[i].x, 0.5f + 0.5f * sphere.positions[i].y,
                     0.5f + 0.5f * sphere.positions[i].z);
    sphere.colors = colors;
    same_bits(&sphere, &shiny, &env, &r, "vertex colours, directional");
    env.lights = L + 1;
    same_bits(&sphere, &matte, &env, &r, "vertex colours, point, ks = 0");
    sphere.colors = NULL; /* ours, not the generator's */
    free(colors);

    /* two-sided: the plane seen from behind (its normal +z points away from a camera at z < 0),
     * lit from the camera's side */
    {
        phong_render rb = r;
        rb.view =
            phong_mat4_look_at(phong_v3(0.3f, 0.4f, -2.5f), phong_v3(0, 0, 0), phong_v3(0, 1, 0));
        L[0] = phong_light_directional(phong_v3(0.2f, 0.3f, -1), phong_v3(1, 1, 1), 1.0f);
        L[1] = phong_light_positional(phong_v3(0.5f, 0.5f, -1.5f), phong_v3(1, 1, 1), 1.0f);
        env.two_sided = 1;
        env.lights = L;
        env.light_count = 1;
        same_bits(&plane, &shiny, &env, &rb, "two-sided, directional");
        env.lights = L + 1;
        same_bits(&plane, &shiny, &env, &rb, "two-sided, point");
        same_bits(&sphere, &shiny, &env, &r, "two-sided sphere, point");
        env.two_sided = 0;
    }
    phong_mesh_free(&sphere);
    phong_mesh_free(&plane);
}

/* ---- two-sided lighting per facet ------------------------------------------------------------ */

/* Two-sided lighting decides per triangle from its winding on screen, as OpenGL: a triangle seen
 * clockwise (from behind) is lit with -n at every pixel, one seen counter-clockwise is never
 * flipped, whatever its normals. Identity view, proj_exact, a triangle at z = -2, an infinite
 * viewer (v = +z in eye space) and two directional lights, one from the viewer's side
 * l1 = (0.3, 0.2, 1) and one from behind l2 = (-0.2, 0.4, -1), so both sides of a surface are
 * lit differently and ambient-only is told apart. All three vertex normals are the same n, so
 * every pixel has the value of the equation at n_eff (ref_shade, double), independent of the
 * position: 1e-5 (the float equation, m = 12).
 *   back facing, a (-0.5,-0.5) -> b (0,1) -> c (0.5,-0.5): clockwise seen from +z; its face
 *     normal (b-a) x (c-a) = (0,0,-1.5) points away. n = (0.2,-0.1,1) toward the eye.
 *     Flat: n_eff = -face normal = +z. Gouraud, Phong: n_eff = -n (lit by l2 only).
 *   front facing, a -> c -> b: counter-clockwise, face normal +z; n = (0.2,-0.1,-1) away from
 *     the eye. Flat: +z. Gouraud, Phong: n_eff = n (lit by l2 only; a per-pixel rule, n.v < 0,
 *     would flip it toward l1). */
static void test_two_sided_per_facet(void **state) {
    phong_vec3 pos[3] = {{-0.5f, -0.5f, -2.0f}, {0.0f, 1.0f, -2.0f}, {0.5f, -0.5f, -2.0f}};
    phong_vec3 nrm[3];
    unsigned back_idx[3] = {0, 1, 2}, front_idx[3] = {0, 2, 1};
    phong_light L[2] = {
        phong_light_directional(phong_v3(0.3f, 0.2f, 1.0f), phong_v3(1, 0.9f, 0.8f), 1.0f),
        phong_light_directional(phong_v3(-0.2f, 0.4f, -1.0f), phong_v3(0.7f, 0.8f, 1), 0.9f)};
    phong_material mat =
        mat_make(phong_v3(0.8f, 0.5f, 0.3f), phong_v3(1, 1, 1), 12.0f, 0.3f, 0.6f, 0.5f);
    phong_lighting env;
    ref_env re;
    int front, mode;
    (void)state;
    memset(&env, 0, sizeof env);
    env.ambient = phong_v3(0.2f, 0.25f, 0.3f);
    env.lights = L;
    env.light_count = 2;
    env.viewer = PHONG_VIEWER_INFINITE;
    env.two_sided = 1;
    re.ambient = d3f(env.ambient);
    re.lights = L;
    re.count = 2;
    re.blinn = re.two_sided = 0; /* the normal is flipped (or not) here */
    for (front = 0; front < 2; front++)
        for (mode = 0; mode < 3; mode++) {
            phong_vec3 n = phong_v3(0.2f, -0.1f, front ? -1.0f : 1.0f);
            phong_mesh m = mesh_of(pos, nrm, 3, front ? front_idx : back_idx, 1);
            phong_render r;
            phong_target t;
            d3 neff, want;
            int i, count = 0;
            nrm[0] = nrm[1] = nrm[2] = n;
            memset(&r, 0, sizeof r);
            r.projection = proj_exact();
            r.shading = mode == 0   ? PHONG_SHADING_FLAT
                        : mode == 1 ? PHONG_SHADING_GOURAUD
                                    : PHONG_SHADING_PHONG;
            if (mode == 0)
                neff = d3v(0, 0, 1);
            else
                neff = front ? d3f(n) : d3scale(d3f(n), -1.0);
            want = ref_shade(&re, &mat, d3f(mat.cd), d3v(0, 0, -2), neff, d3v(0, 0, 1));
            target_make(&t, 32, 32);
            assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, NULL), PHONG_OK);
            for (i = 0; i < 32 * 32; i++)
                if (drawn(&t, i)) {
                    check_px(&t, i, want, 1e-5);
                    count++;
                }
            assert_true(count > 30);
            if (front) { /* never flipped: the same pixels as with two_sided off */
                phong_target t0;
                env.two_sided = 0;
                target_make(&t0, 32, 32);
                assert_int_equal(phong_draw(&t0, &m, &mat, &env, &r, NULL), PHONG_OK);
                assert_memory_equal(t.rgb, t0.rgb, 32 * 32 * 3 * sizeof(float));
                env.two_sided = 1;
                phong_target_destroy(&t0);
            }
            phong_target_destroy(&t);
        }
}

/* ---- vertex normals: the crease rule at large welded vertices -------------------------------- */

/* The rule written plainly, quadratic in the corners of a welded vertex, as
 * the reference: weld equal positions, facet normal fn = normalize(
 * (b - a) x (c - a)), corner weight 1, the facet's area 0.5 |(b - a) x (c - a)|
 * or the corner angle acos(u.w); corner i gets normalize(sum, in corner order,
 * of w_c fn_c over the corners c at its welded position with fn_c . fn_i >=
 * cos(crease), crease 0 taking every facet). Writes 3 nt corner normals. */
static void ref_corner_normals(const phong_mesh *m, phong_normal_weight weight, float crease,
                               phong_vec3 *cn) {
    int nc = 3 * m->triangle_count, i, c;
    float cosc = crease > 0.0f ? cosf(crease) : -2.0f;
    phong_vec3 *fn = (phong_vec3 *)malloc((size_t)m->triangle_count * sizeof *fn);
    float *fw = (float *)malloc((size_t)nc * sizeof *fw);
    assert_non_null(fn);
    assert_non_null(fw);
    for (i = 0; i < m->triangle_count; i++) {
        const unsigned *q = m->indices + 3 * i;
        phong_vec3 a = m->positions[q[0]], b = m->positions[q[1]], d = m->positions[q[2]];
        phong_vec3 cr = phong_cross(phong_sub(b, a), phong_sub(d, a));
        int k;
        fn[i] = phong_normalize(cr);
        for (k = 0; k < 3; k++) {
            phong_vec3 p = m->positions[q[k]];
            phong_vec3 u = phong_normalize(phong_sub(m->positions[q[(k + 1) % 3]], p));
            phong_vec3 w = phong_normalize(phong_sub(m->positions[q[(k + 2) % 3]], p));
            float cw = phong_dot(u, w);
            fw[3 * i + k] = weight == PHONG_NORMALS_AREA    ? 0.5f * phong_length(cr)
                            : weight == PHONG_NORMALS_ANGLE ? acosf(cw > 1.0f    ? 1.0f
                                                                    : cw < -1.0f ? -1.0f
                                                                                 : cw)
                                                            : 1.0f;
        }
    }
    for (i = 0; i < nc; i++) {
        phong_vec3 sum = phong_v3(0.0f, 0.0f, 0.0f), pi = m->positions[m->indices[i]];
        for (c = 0; c < nc; c++) {
            phong_vec3 pc = m->positions[m->indices[c]];
            if (pc.x == pi.x && pc.y == pi.y && pc.z == pi.z &&
                phong_dot(fn[c / 3], fn[i / 3]) >= cosc)
                sum = phong_add(sum, phong_scale(fn[c / 3], fw[c]));
        }
        cn[i] = phong_normalize(sum);
    }
    free(fn);
    free(fw);
}

static int same_bits3(phong_vec3 a, phong_vec3 b) {
    return memcmp(&a, &b, sizeof a) == 0;
}

/* phong_mesh_normals(m) against the reference, every corner bit for bit. */
static void check_normals_exact(const phong_mesh *m, phong_normal_weight weight, float crease) {
    int nc = 3 * m->triangle_count, i, bad = 0;
    phong_vec3 *cn = (phong_vec3 *)malloc((size_t)nc * sizeof *cn);
    phong_mesh out;
    assert_non_null(cn);
    ref_corner_normals(m, weight, crease, cn);
    assert_int_equal(phong_mesh_normals(m, &out, weight, crease), PHONG_OK);
    assert_int_equal(out.triangle_count, m->triangle_count);
    for (i = 0; i < nc; i++) {
        phong_vec3 got = out.normals[out.indices[i]];
        if (!same_bits3(got, cn[i]) && bad++ < 3)
            print_error("corner %d (weight %d, crease %g): (%.9g %.9g %.9g), expected (%.9g %.9g "
                        "%.9g)\n",
                        i, (int)weight, (double)crease, (double)got.x, (double)got.y, (double)got.z,
                        (double)cn[i].x, (double)cn[i].y, (double)cn[i].z);
        assert_true(same_bits3(out.positions[out.indices[i]], m->positions[m->indices[i]]));
    }
    assert_int_equal(bad, 0);
    phong_mesh_free(&out);
    free(cn);
}

static void check_normals_all_rules(const phong_mesh *m) {
    static const float creases[] = {0.0f, 0.3f, 0.9f, 1.6f, 3.14159274f};
    int w;
    size_t c;
    for (w = PHONG_NORMALS_MEAN; w <= PHONG_NORMALS_ANGLE; w++)
        for (c = 0; c < sizeof creases / sizeof creases[0]; c++)
            check_normals_exact(m, (phong_normal_weight)w, creases[c]);
}

/* Sphere (seam and poles welded), cube (three faces at 90 degrees at each
 * corner: a crease below 90 keeps them apart), and a random welded mesh of
 * positions on a 3x3x3 grid (many facets per point, some degenerate). */
static void test_mesh_normals_match_reference(void **state) {
    phong_mesh m;
    phong_vec3 pos[64];
    unsigned idx[3 * 120];
    uint32_t seed = 7u;
    int i;
    (void)state;
    assert_int_equal(phong_mesh_sphere(&m, 12, 7), PHONG_OK);
    check_normals_all_rules(&m);
    phong_mesh_free(&m);
    assert_int_equal(phong_mesh_cube(&m), PHONG_OK);
    check_normals_all_rules(&m);
    phong_mesh_free(&m);
    assert_int_equal(phong_mesh_torus(&m, 1.0f, 0.3f, 9, 5), PHONG_OK);
    check_normals_all_rules(&m);
    phong_mesh_free(&m);
    for (i = 0; i < 64; i++)
        pos[i] = phong_v3((float)(rng_next(&seed) % 3u), (float)(rng_next(&seed) % 3u) * 0.5f,
                          (float)(rng_next(&seed) % 3u) - 1.0f);
    for (i = 0; i < 3 * 120; i++)
        idx[i] = rng_next(&seed) % 64u;
    mesh_set(&m, pos, NULL, 64, idx, 120);
    check_normals_all_rules(&m);
}

/* A cone fan: n triangles around an apex at height h over the unit circle. */
static void make_fan(phong_mesh *m, int n, float h) {
    int i;
    memset(m, 0, sizeof *m);
    m->positions = (phong_vec3 *)malloc((size_t)(n + 1) * sizeof(phong_vec3));
    m->indices = (unsigned *)malloc((size_t)n * 3 * sizeof(unsigned));
    assert_non_null(m->positions);
    assert_non_null(m->indices);
    m->vertex_count = n + 1;
    m->triangle_count = n;
    m->positions[0] = phong_v3(0.0f, 0.0f, h);
    for (i = 0; i < n; i++) {
        double a = 6.283185307179586 * i / n;
        m->positions[i + 1] = phong_v3((float)cos(a), (float)sin(a), 0.0f);
        m->indices[3 * i] = 0;
        m->indices[3 * i + 1] = (unsigned)(i + 1);
        m->indices[3 * i + 2] = (unsigned)((i + 1) % n + 1);
    }
}

static void free_fan(phong_mesh *m) {
    free(m->positions);
    free(m->indices);
}

/* Fans of 400 triangles: exact for every rule where the apex's facets all
 * lie within the crease of each other (h = 0.1: normals 5.7 degrees off z)
 * or there is no crease, and on a steep cone (h = 3, the normals go round a
 * circle 18.4 degrees above the horizon, 400 distinct ones, more than a
 * vertex resolves one by one) each apex corner gets the reference normal of
 * a facet normal at the apex at most 2.8e-3 * 2^5 = 0.09 rad from its own
 * (the coarsest cube-map level that can hold 400 normals on a circle in at
 * most 256 cells is far finer; the bound is the manual's). */
static void test_mesh_normals_fan_reference(void **state) {
    phong_mesh m, out;
    phong_vec3 *cn;
    int i, j, n = 400;
    (void)state;
    make_fan(&m, n, 0.1f);
    check_normals_all_rules(&m);
    free_fan(&m);
    make_fan(&m, n, 3.0f);
    check_normals_exact(&m, PHONG_NORMALS_MEAN, 0.0f);
    check_normals_exact(&m, PHONG_NORMALS_ANGLE, 0.0f);
    cn = (phong_vec3 *)malloc((size_t)n * 3 * sizeof *cn);
    assert_non_null(cn);
    ref_corner_normals(&m, PHONG_NORMALS_MEAN, 0.5f, cn);
    assert_int_equal(phong_mesh_normals(&m, &out, PHONG_NORMALS_MEAN, 0.5f), PHONG_OK);
    for (i = 0; i < 3 * n; i++) {
        phong_vec3 got = out.normals[out.indices[i]];
        int found = same_bits3(got, cn[i]);
        for (j = 0; j < n && !found && m.indices[i] == 0; j++) {
            phong_vec3 fi = phong_mesh_face_normal(&m, i / 3), fj = phong_mesh_face_normal(&m, j);
            found = phong_dot(fi, fj) >= cosf(0.09f) && same_bits3(got, cn[3 * j]);
        }
        assert_true(found);
    }
    phong_mesh_free(&out);
    free(cn);
    free_fan(&m);
}

/* 100,000 corners at one apex (a flat fan and a steep cone with a crease) and
 * 300,000 coincident vertices (an OBJ of one repeated `v` line): the corners
 * of a welded vertex are grouped by facet normal, so these finish in a
 * fraction of a second (a pairwise rule would take many seconds). Flat fan: every facet normal
 * is (0, 0, z) / |z| = (0, 0, 1) up to the rounding of 1 / sqrtf(z^2), so
 * the apex normal is (0, 0, 1) within 1e-6. Coincident vertices: every
 * facet is degenerate (normal 0), so every corner normal is 0. */
static void test_mesh_normals_large_vertex(void **state) {
    phong_mesh m, out;
    phong_target t;
    phong_stats st;
    phong_render r;
    phong_material mat = mat_diffuse();
    phong_lighting env = env1(NULL, v3s(1.0f));
    int i, n = 100000;
    (void)state;
    make_fan(&m, n, 0.0f);
    assert_int_equal(phong_mesh_normals(&m, &out, PHONG_NORMALS_MEAN, 0.0f), PHONG_OK);
    assert_vec3_close(out.normals[out.indices[0]], 0.0, 0.0, 1.0, 1e-6);
    phong_mesh_free(&out);
    free_fan(&m);
    make_fan(&m, n, 3.0f);
    assert_int_equal(phong_mesh_normals(&m, &out, PHONG_NORMALS_ANGLE, 0.5f), PHONG_OK);
    for (i = 0; i < 3 * n; i++)
        assert_close(phong_length(out.normals[out.indices[i]]), 1.0, 1e-6);
    phong_mesh_free(&out);
    free_fan(&m);
    m.vertex_count = 3 * n;
    m.triangle_count = n;
    m.positions = (phong_vec3 *)malloc((size_t)(3 * n) * sizeof(phong_vec3));
    m.indices = (unsigned *)malloc((size_t)(3 * n) * sizeof(unsigned));
    m.normals = m.colors = NULL;
    assert_non_null(m.positions);
    assert_non_null(m.indices);
    for (i = 0; i < 3 * n; i++) {
        m.positions[i] = phong_v3(0.25f, 0.5f, 0.0f);
        m.indices[i] = (unsigned)i;
    }
    assert_int_equal(phong_mesh_normals(&m, &out, PHONG_NORMALS_AREA, 0.7f), PHONG_OK);
    for (i = 0; i < 3 * n; i++)
        assert_vec3_exact(out.normals[out.indices[i]], 0.0f, 0.0f, 0.0f);
    phong_mesh_free(&out);
    /* the draw's own mean-rule normals for a mesh without them: all degenerate */
    assert_int_equal(phong_target_create(&t, 16, 16, ALL_BUFS), PHONG_OK);
    memset(&r, 0, sizeof r);
    memset(&st, 0, sizeof st);
    r.shading = PHONG_SHADING_GOURAUD;
    assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, &st), PHONG_OK);
    assert_int_equal(st.triangles, n);
    assert_int_equal(st.degenerate, n);
    phong_target_destroy(&t);
    free(m.positions);
    free(m.indices);
}

/* phong_mesh_normals takes meshes of up to 2^26 triangles, as phong_draw and
 * the generators do. A real mesh of 2^24 + 1 triangles needs about 2 GiB in
 * phong_mesh_normals (indices 12 bytes, working arrays ~130 bytes a
 * triangle), too much for CI under sanitizers, so the limit is checked where
 * it is decided, before anything is read past the first bad index: with
 * triangle_count 2^24 + 1 and a first index out of range the answer is
 * BAD_INDEX (the size passed; only indices[0] is read), with 2^26 + 1 it is
 * BAD_SIZE (nothing is read). */
static void test_mesh_normals_size_limit(void **state) {
    phong_vec3 pos[3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    unsigned idx[3] = {3, 1, 2};
    phong_mesh m, out;
    (void)state;
    mesh_set(&m, pos, NULL, 3, idx, (1 << 24) + 1);
    assert_int_equal(phong_mesh_normals(&m, &out, PHONG_NORMALS_MEAN, 0.0f), PHONG_ERROR_BAD_INDEX);
    m.triangle_count = 1 << 26;
    assert_int_equal(phong_mesh_normals(&m, &out, PHONG_NORMALS_MEAN, 0.0f), PHONG_ERROR_BAD_INDEX);
    m.triangle_count = (1 << 26) + 1;
    assert_int_equal(phong_mesh_normals(&m, &out, PHONG_NORMALS_MEAN, 0.0f), PHONG_ERROR_BAD_SIZE);
    idx[0] = 0;
    m.triangle_count = 1;
    assert_int_equal(phong_mesh_normals(&m, &out, PHONG_NORMALS_MEAN, 0.0f), PHONG_OK);
    assert_vec3_close(out.normals[out.indices[0]], 0.0, 0.0, 1.0, 0.0);
    phong_mesh_free(&out);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_flat_directional),
        cmocka_unit_test(test_flat_point_local),
        cmocka_unit_test(test_gouraud_perspective),
        cmocka_unit_test(test_gouraud_affine),
        cmocka_unit_test(test_vertex_colors_flat),
        cmocka_unit_test(test_vertex_colors_gouraud),
        cmocka_unit_test(test_vertex_colors_phong),
        cmocka_unit_test(test_phong_plane_point),
        cmocka_unit_test(test_phong_plane_spot),
        cmocka_unit_test(test_kernels_match_generic),
        cmocka_unit_test(test_two_sided_per_facet),
        cmocka_unit_test(test_mesh_normals_match_reference),
        cmocka_unit_test(test_mesh_normals_fan_reference),
        cmocka_unit_test(test_mesh_normals_large_vertex),
        cmocka_unit_test(test_mesh_normals_size_limit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
