/* ground_truth.h - the exact image of a scene of spheres, rectangles and tori under
 * the course's lighting equation, in double precision, and the statistics
 * that compare a rendered image with it (used by error_vs_time.c and
 * tests/test_accuracy.c).
 *
 * Nothing here calls phong.h's lighting or raster code: the equation below is
 * written again from the course (EQ 1-11, as phong.h's manual states them in
 * THE LIGHTING EQUATION), and the image is ray cast, one ray
 * per pixel centre, to the exact surfaces with their exact normals. Pixels an
 * edge may cross can be replaced by their area average (the box filter),
 * integrated on squares refined where the edge is (gt_render_edges).
 *
 * Camera model (the one phong_draw uses): pixel (x, y) has its centre at
 * screen (x + 0.5, y + 0.5); screen x = (ndc_x * 0.5 + 0.5) * W and
 * y = (0.5 - ndc_y * 0.5) * H, so row 0 is the top. The ray of a pixel runs
 * from the point at NDC z = -1 (near plane) to the point at NDC z = +1 (far
 * plane), both mapped back to world space by the inverse of projection * view.
 * Lighting is evaluated in world space with a local viewer at env.eye (the
 * equation only sees dot products, so this equals phong_draw's eye space up
 * to the rounding of the view transform).
 *
 * Everything is static (and marked unused), so a file may use any part.
 * When phong.h was included first, converters from its types are defined too.
 */
#ifndef GROUND_TRUTH_H
#define GROUND_TRUTH_H

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#if defined(__GNUC__) || defined(__clang__)
#define GT_FN static __attribute__((unused))
#else
#define GT_FN static
#endif

#define GT_MAX_SPHERES 8
#define GT_MAX_RECTS   4
#define GT_MAX_TORI    2

#define GT_LIGHT_DIRECTIONAL 0
#define GT_LIGHT_POSITIONAL  1
#define GT_BEAM_SPOT         1u /* (cos a)^spot, EQ 7 */
#define GT_BEAM_CONE         2u /* hard cut-off at the half-angle, EQ 8-9 */
#define GT_ATTEN_NONE        0
#define GT_ATTEN_INVERSE     1 /* f = min(1, atten / D), EQ 10 */
#define GT_ATTEN_QUADRATIC   2 /* f = min(1, 1 / (c1 + c2 D + c3 D^2)), EQ 11 */

/* Background id in id images. */
#define GT_NONE (-1)

/* Pixel classes (gt_classify). */
#define GT_CLASS_EMPTY      0 /* background in both images: not counted */
#define GT_CLASS_INTERIOR   1
#define GT_CLASS_SILHOUETTE 2

typedef struct gt_light {
    int type;            /* GT_LIGHT_* */
    double color[3];     /* c */
    double intensity;    /* I; Ij = I c */
    double direction[3]; /* directional: toward the light, any length */
    double position[3];  /* positional */
    unsigned beam;       /* GT_BEAM_* bits */
    double axis[3];      /* spot/cone axis, from the light outward, any length */
    double spot_exponent;
    double cone_angle; /* half-angle, radians */
    int attenuation;   /* GT_ATTEN_* */
    double atten, c1, c2, c3;
} gt_light;

typedef struct gt_material {
    double cd[3], cs[3], m, ka, kd, ks;
} gt_material;

typedef struct gt_lighting {
    double ambient[3]; /* Ia */
    const gt_light *lights;
    int light_count;
    double eye[3];      /* local viewer: v = normalize(eye - p) */
    int infinite;       /* nonzero: v = normalize(view_dir) everywhere */
    double view_dir[3]; /* toward the viewer */
    int blinn;          /* nonzero: (n.h)^m, h = normalize(l + v), for (r.v)^m */
    int two_sided;      /* nonzero: a surface seen from behind (n.(eye - p) < 0) lit with -n */
} gt_lighting;

typedef struct gt_sphere {
    double center[3], radius;
    gt_material mat;
} gt_sphere;

/* The points origin + a u + b v with |a| <= 1 and |b| <= 1 (u, v orthogonal,
 * any length); the normal is normalize(u x v). */
typedef struct gt_rect {
    double origin[3], u[3], v[3];
    gt_material mat;
} gt_rect;

/* A torus around the y axis through center: the circle of radius major in
 * the xz plane swept by a disc of radius minor (minor < major). */
typedef struct gt_torus {
    double center[3], major, minor;
    gt_material mat;
} gt_torus;

typedef struct gt_scene {
    gt_sphere spheres[GT_MAX_SPHERES];
    int sphere_count;
    gt_rect rects[GT_MAX_RECTS];
    int rect_count;
    gt_torus tori[GT_MAX_TORI]; /* ids after the spheres' and the rectangles' */
    int torus_count;
    gt_lighting env;
    int width, height;
    double inv_pv[16]; /* inverse of projection * view, column-major (gt_set_camera) */
    double background[3];
} gt_scene;

/* ---- small vector helpers ---------------------------------------------------- */

static inline double gt_dot(const double a[3], const double b[3]) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static inline void gt_normalize(const double a[3], double out[3]) {
    double l = sqrt(gt_dot(a, a));
    int k;
    for (k = 0; k < 3; k++)
        out[k] = l > 0.0 ? a[k] / l : 0.0;
}

static inline void gt_cross(const double a[3], const double b[3], double out[3]) {
    double r[3];
    r[0] = a[1] * b[2] - a[2] * b[1];
    r[1] = a[2] * b[0] - a[0] * b[2];
    r[2] = a[0] * b[1] - a[1] * b[0];
    memcpy(out, r, sizeof r);
}

/* ---- matrices (column-major, element (r, c) at m[c * 4 + r]) ------------------ */

/* out = a * b */
GT_FN void gt_mat4_mul(const double a[16], const double b[16], double out[16]) {
    double r[16];
    int i, j, k;
    for (j = 0; j < 4; j++)
        for (i = 0; i < 4; i++) {
            double s = 0.0;
            for (k = 0; k < 4; k++)
                s += a[k * 4 + i] * b[j * 4 + k];
            r[j * 4 + i] = s;
        }
    memcpy(out, r, sizeof r);
}

/* Gauss-Jordan with partial pivoting; returns 0 when a is singular. */
GT_FN int gt_mat4_inverse(const double a[16], double out[16]) {
    double m[4][8];
    int i, j, k;
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++) {
            m[i][j] = a[j * 4 + i];
            m[i][j + 4] = i == j ? 1.0 : 0.0;
        }
    for (k = 0; k < 4; k++) {
        int p = k;
        double piv;
        for (i = k + 1; i < 4; i++)
            if (fabs(m[i][k]) > fabs(m[p][k]))
                p = i;
        if (!(fabs(m[p][k]) > 0.0))
            return 0;
        if (p != k)
            for (j = 0; j < 8; j++) {
                double s = m[k][j];
                m[k][j] = m[p][j];
                m[p][j] = s;
            }
        piv = m[k][k];
        for (j = 0; j < 8; j++)
            m[k][j] /= piv;
        for (i = 0; i < 4; i++)
            if (i != k) {
                double f = m[i][k];
                for (j = 0; j < 8; j++)
                    m[i][j] -= f * m[k][j];
            }
    }
    for (i = 0; i < 4; i++)
        for (j = 0; j < 4; j++)
            out[j * 4 + i] = m[i][j + 4];
    return 1;
}

/* Sets the camera from projection and view (column-major); returns 0 if singular. */
GT_FN int gt_set_camera(gt_scene *s, const double projection[16], const double view[16]) {
    double pv[16];
    gt_mat4_mul(projection, view, pv);
    return gt_mat4_inverse(pv, s->inv_pv);
}

/* ---- the lighting equation (the course's EQ 1-11) ------------------------------- */

/* x^e for x >= 0 with 0^0 = 1. */
static inline double gt_pow(double x, double e) {
    if (e == 0.0)
        return 1.0;
    if (!(x > 0.0))
        return 0.0;
    return pow(x < 1.0 ? x : 1.0, e);
}

/* What light L delivers at p: stores Ij (RGB) and the unit direction l
 * toward the light; returns 0 when the light cannot reach p. */
GT_FN int gt_incident(const gt_light *L, const double p[3], double l[3], double ij[3]) {
    double f = 1.0;
    int k;
    if (L->type == GT_LIGHT_DIRECTIONAL) {
        gt_normalize(L->direction, l);
        if (gt_dot(l, l) == 0.0)
            return 0;
    } else {
        double dv[3], d;
        for (k = 0; k < 3; k++)
            dv[k] = L->position[k] - p[k];
        d = sqrt(gt_dot(dv, dv));
        if (!(d > 0.0))
            return 0; /* light at the point: no direction */
        for (k = 0; k < 3; k++)
            l[k] = dv[k] / d;
        if (L->beam & (GT_BEAM_SPOT | GT_BEAM_CONE)) {
            double ax[3], cos_a;
            gt_normalize(L->axis, ax);
            cos_a = -gt_dot(l, ax); /* axis against the ray light -> point */
            if ((L->beam & GT_BEAM_CONE) && L->cone_angle < 3.14159265358979 &&
                !(cos_a >= cos(L->cone_angle)))
                return 0; /* EQ 8-9: outside the cone */
            if (L->beam & GT_BEAM_SPOT) {
                if (!(cos_a > 0.0))
                    return 0;                         /* behind the spot */
                f *= gt_pow(cos_a, L->spot_exponent); /* EQ 7 */
            }
        }
        if (L->attenuation == GT_ATTEN_INVERSE) {
            f *= L->atten >= d ? 1.0 : L->atten / d; /* EQ 10 */
        } else if (L->attenuation == GT_ATTEN_QUADRATIC) {
            double q = L->c1 + L->c2 * d + L->c3 * d * d; /* EQ 11 */
            f *= q > 1.0 ? 1.0 / q : 1.0;
        }
        if (f == 0.0)
            return 0;
    }
    for (k = 0; k < 3; k++)
        ij[k] = L->intensity * L->color[k] * f;
    return 1;
}

/* I = ka Cd Ia + sum_j [kd Cd Ij max(0, n.l) + ks Cs Ij max(0, r.v)^m], with
 * r = 2 n (n.l) - l (EQ 6) and no contribution at all where n.l <= 0; or
 * with Blinn's (n.h)^m; v toward the eye or the infinite viewer's direction;
 * two-sided, the back of a surface (the eye behind it) lit with -n. */
GT_FN void gt_shade(const gt_lighting *env, const gt_material *mat, const double p[3],
                    const double normal[3], double out[3]) {
    double n[3], v[3], ev[3];
    int j, k;
    gt_normalize(normal, n);
    for (k = 0; k < 3; k++)
        ev[k] = env->eye[k] - p[k];
    if (env->two_sided && gt_dot(n, ev) < 0.0)
        for (k = 0; k < 3; k++)
            n[k] = -n[k];
    gt_normalize(env->infinite ? env->view_dir : ev, v);
    for (k = 0; k < 3; k++)
        out[k] = mat->ka * mat->cd[k] * env->ambient[k];
    if (gt_dot(n, n) == 0.0)
        return; /* no normal: ambient only */
    for (j = 0; j < env->light_count; j++) {
        double l[3], ij[3], r[3], nl, sp;
        if (!gt_incident(&env->lights[j], p, l, ij))
            continue;
        nl = gt_dot(n, l);
        if (!(nl > 0.0))
            continue;
        for (k = 0; k < 3; k++)
            r[k] = env->blinn ? l[k] + v[k] : 2.0 * nl * n[k] - l[k];
        if (env->blinn)
            gt_normalize(r, r); /* the half vector */
        sp = gt_pow(env->blinn ? gt_dot(n, r) : gt_dot(r, v), mat->m);
        for (k = 0; k < 3; k++)
            out[k] += ij[k] * (mat->kd * mat->cd[k] * nl + mat->ks * mat->cs[k] * sp);
    }
}

/* ---- ray casting ----------------------------------------------------------------- */

/* The ray through screen point (sx, sy) (pixel centre: x + 0.5, y + 0.5):
 * origin on the near plane, unit direction. */
GT_FN void gt_pixel_ray(const gt_scene *s, double sx, double sy, double o[3], double d[3]) {
    double ndc[2], pt[2][3], dd[3];
    int e, k;
    ndc[0] = sx / s->width * 2.0 - 1.0;
    ndc[1] = 1.0 - sy / s->height * 2.0;
    for (e = 0; e < 2; e++) {
        double in[4], w;
        const double *m = s->inv_pv;
        in[0] = ndc[0];
        in[1] = ndc[1];
        in[2] = e == 0 ? -1.0 : 1.0;
        in[3] = 1.0;
        w = m[3] * in[0] + m[7] * in[1] + m[11] * in[2] + m[15];
        for (k = 0; k < 3; k++)
            pt[e][k] = (m[k] * in[0] + m[4 + k] * in[1] + m[8 + k] * in[2] + m[12 + k]) / w;
    }
    for (k = 0; k < 3; k++) {
        o[k] = pt[0][k];
        dd[k] = pt[1][k] - pt[0][k];
    }
    gt_normalize(dd, d);
}

/* Nearest hit at t > 0 of the ray o + t d (d unit). Returns the object id
 * (spheres 0 .. sphere_count-1, then rects) or GT_NONE; on a hit stores the
 * point, the unit outward normal and the material. */
static inline double gt__quartic(const double a[5], double x) {
    return (((a[4] * x + a[3]) * x + a[2]) * x + a[1]) * x + a[0];
}

/* The first t > 0 where the ray o + t d (unit d) enters the torus, or
 * HUGE_VAL. f(t) = (|q|^2 + R^2 - r^2)^2 - 4 R^2 (qx^2 + qz^2), q the point
 * from the centre, is a quartic in t, negative inside the tube: it is
 * sampled at 1024 steps across the bounding sphere, and its first change of
 * sign from + to - is narrowed by bisection to the last bit. A ray that
 * grazes the tube for less than a step (a thousandth of the torus's width)
 * is taken as a miss. */
GT_FN double gt_torus_hit(const gt_torus *T, const double o[3], const double d[3]) {
    const double R2 = T->major * T->major, k = R2 - T->minor * T->minor, big = T->major + T->minor;
    double q[3], b, c, disc, t0, t1, a[5];
    int i, j;
    for (j = 0; j < 3; j++)
        q[j] = o[j] - T->center[j];
    b = gt_dot(q, d);
    c = gt_dot(q, q) - big * big;
    disc = b * b - c;
    if (!(disc > 0.0))
        return HUGE_VAL;
    t0 = -b - sqrt(disc);
    t1 = -b + sqrt(disc);
    if (t1 <= 0.0)
        return HUGE_VAL;
    t0 = t0 > 0.0 ? t0 : 0.0;
    { /* the quartic's coefficients, t^4 .. t^0: |q + t d|^2 = t^2 + 2 b t + qq */
        const double qq = gt_dot(q, q), e = qq + k, h = d[0] * d[0] + d[2] * d[2];
        const double g = q[0] * d[0] + q[2] * d[2], w = q[0] * q[0] + q[2] * q[2];
        a[4] = 1.0;
        a[3] = 4.0 * b;
        a[2] = 4.0 * b * b + 2.0 * e - 4.0 * R2 * h;
        a[1] = 4.0 * b * e - 8.0 * R2 * g;
        a[0] = e * e - 4.0 * R2 * w;
    }
    if (gt__quartic(a, t0) <= 0.0)
        return t0 > 0.0 ? t0 : HUGE_VAL; /* the origin inside the tube */
    for (i = 1; i <= 1024; i++) {
        const double ti = t0 + (t1 - t0) * i / 1024.0;
        if (gt__quartic(a, ti) <= 0.0) {
            double lo = t0 + (t1 - t0) * (i - 1) / 1024.0, hi = ti;
            for (j = 0; j < 200; j++) {
                const double mid = 0.5 * (lo + hi);
                if (mid <= lo || mid >= hi)
                    break;
                if (gt__quartic(a, mid) > 0.0)
                    lo = mid;
                else
                    hi = mid;
            }
            return hi;
        }
    }
    return HUGE_VAL;
}

/* The torus's outward normal at p: the gradient of f. */
GT_FN void gt_torus_normal(const gt_torus *T, const double p[3], double n[3]) {
    double q[3], e;
    int j;
    for (j = 0; j < 3; j++)
        q[j] = p[j] - T->center[j];
    e = gt_dot(q, q) + T->major * T->major - T->minor * T->minor;
    n[0] = 4.0 * e * q[0] - 8.0 * T->major * T->major * q[0];
    n[1] = 4.0 * e * q[1];
    n[2] = 4.0 * e * q[2] - 8.0 * T->major * T->major * q[2];
    gt_normalize(n, n);
}

GT_FN int gt_trace(const gt_scene *s, const double o[3], const double d[3], double p[3],
                   double n[3], const gt_material **mat) {
    double best = HUGE_VAL;
    int id = GT_NONE, i, k;
    for (i = 0; i < s->sphere_count; i++) {
        const gt_sphere *sp = &s->spheres[i];
        double oc[3], b, c, disc, q, t0, t1, t;
        for (k = 0; k < 3; k++)
            oc[k] = o[k] - sp->center[k];
        b = gt_dot(oc, d);
        c = gt_dot(oc, oc) - sp->radius * sp->radius;
        disc = b * b - c;
        if (!(disc >= 0.0))
            continue;
        /* stable roots of t^2 + 2 b t + c = 0 */
        q = -(b + (b >= 0.0 ? sqrt(disc) : -sqrt(disc)));
        t0 = q;
        t1 = q != 0.0 ? c / q : 0.0;
        if (t0 > t1) {
            t = t0;
            t0 = t1;
            t1 = t;
        }
        t = t0 > 0.0 ? t0 : t1;
        if (t > 0.0 && t < best) {
            best = t;
            id = i;
        }
    }
    for (i = 0; i < s->rect_count; i++) {
        const gt_rect *r = &s->rects[i];
        double nr[3], dn, t, q[3], a, bb;
        gt_cross(r->u, r->v, nr);
        gt_normalize(nr, nr);
        dn = gt_dot(d, nr);
        if (dn == 0.0)
            continue;
        for (k = 0; k < 3; k++)
            q[k] = r->origin[k] - o[k];
        t = gt_dot(q, nr) / dn;
        if (!(t > 0.0) || !(t < best))
            continue;
        for (k = 0; k < 3; k++)
            q[k] = o[k] + t * d[k] - r->origin[k];
        a = gt_dot(q, r->u) / gt_dot(r->u, r->u);
        bb = gt_dot(q, r->v) / gt_dot(r->v, r->v);
        if (fabs(a) <= 1.0 && fabs(bb) <= 1.0) {
            best = t;
            id = s->sphere_count + i;
        }
    }
    for (i = 0; i < s->torus_count; i++) {
        const double t = gt_torus_hit(&s->tori[i], o, d);
        if (t < best) {
            best = t;
            id = s->sphere_count + s->rect_count + i;
        }
    }
    if (id == GT_NONE)
        return GT_NONE;
    for (k = 0; k < 3; k++)
        p[k] = o[k] + best * d[k];
    if (id >= s->sphere_count + s->rect_count) {
        const gt_torus *T = &s->tori[id - s->sphere_count - s->rect_count];
        gt_torus_normal(T, p, n);
        *mat = &T->mat;
    } else if (id < s->sphere_count) {
        const gt_sphere *sp = &s->spheres[id];
        for (k = 0; k < 3; k++)
            n[k] = (p[k] - sp->center[k]) / sp->radius;
        *mat = &sp->mat;
    } else {
        const gt_rect *r = &s->rects[id - s->sphere_count];
        gt_cross(r->u, r->v, n);
        gt_normalize(n, n);
        *mat = &r->mat;
    }
    return id;
}

/* The exact colour c seen at screen point (sx, sy); returns the object's id
 * (GT_NONE: the background). */
GT_FN int gt_sample(const gt_scene *s, double sx, double sy, double c[3]) {
    double o[3], d[3], p[3], n[3];
    const gt_material *mat = NULL;
    int id;
    gt_pixel_ray(s, sx, sy, o, d);
    id = gt_trace(s, o, d, p, n, &mat);
    if (id == GT_NONE)
        memcpy(c, s->background, 3 * sizeof *c);
    else
        gt_shade(&s->env, mat, p, n, c);
    return id;
}

/* The exact image: rgb (width*height*3, linear, unclamped) and the id of the
 * object seen at each pixel centre (GT_NONE for the background). */
GT_FN void gt_render(const gt_scene *s, double *rgb, int *ids) {
    int x, y;
    for (y = 0; y < s->height; y++)
        for (x = 0; x < s->width; x++) {
            size_t i = (size_t)y * (size_t)s->width + (size_t)x;
            ids[i] = gt_sample(s, x + 0.5, y + 0.5, rgb + 3 * i);
        }
}

/* ---- area averages (the box filter) --------------------------------------------- */

/* One point of a cell corner: its colour and object. */
typedef struct gt__corner {
    double c[3];
    int id;
} gt__corner;

/* Adds area * (the integral's estimate over the square of side h at (x0, y0)
 * with corners q: 0 top left, 1 top right, 2 bottom left, 3 bottom right)
 * to acc. A square whose corners see one object is smooth there: the
 * trapezoid rule (mean of the corners). One whose corners differ holds an
 * edge: cut in four, down to depth 0, where the trapezoid rule weighs each
 * object by its corners (a straight edge always parts the corners of a
 * square it crosses, so no edge is missed; a curved one can hide only a
 * sliver thinner than its sagitta over the square). */
GT_FN void gt__cell(const gt_scene *s, double x0, double y0, double h, const gt__corner q[4],
                    int depth, double acc[3]) {
    gt__corner m[5], sub[4];
    int k, j;
    if (depth <= 0 || (q[0].id == q[1].id && q[0].id == q[2].id && q[0].id == q[3].id)) {
        for (k = 0; k < 3; k++)
            acc[k] += h * h * 0.25 * (q[0].c[k] + q[1].c[k] + q[2].c[k] + q[3].c[k]);
        return;
    }
    /* top, left, centre, right, bottom midpoints */
    m[0].id = gt_sample(s, x0 + 0.5 * h, y0, m[0].c);
    m[1].id = gt_sample(s, x0, y0 + 0.5 * h, m[1].c);
    m[2].id = gt_sample(s, x0 + 0.5 * h, y0 + 0.5 * h, m[2].c);
    m[3].id = gt_sample(s, x0 + h, y0 + 0.5 * h, m[3].c);
    m[4].id = gt_sample(s, x0 + 0.5 * h, y0 + h, m[4].c);
    for (j = 0; j < 4; j++) {
        int cx = j & 1, cy = j >> 1;
        /* child j's corners: q[j], then the midpoints around it */
        sub[j] = q[j];
        sub[j ^ 1] = cy ? m[4] : m[0];
        sub[j ^ 2] = cx ? m[3] : m[1];
        sub[j ^ 3] = m[2];
        gt__cell(s, x0 + 0.5 * h * cx, y0 + 0.5 * h * cy, 0.5 * h, sub, depth - 1, acc);
    }
}

#define GT_AREA_GRID 4 /* the first cut of a pixel: GT_AREA_GRID^2 squares */

/* Pixel (x, y)'s colour averaged over its square [x, x+1] x [y, y+1] (the
 * box filter): a grid of GT_AREA_GRID^2 squares, each refined where an edge
 * crosses it down to squares of side 2^-depth pixel (depth >= 2). */
GT_FN void gt_pixel_average(const gt_scene *s, int x, int y, int depth, double out[3]) {
    gt__corner g[GT_AREA_GRID + 1][GT_AREA_GRID + 1], q[4];
    const double h = 1.0 / GT_AREA_GRID;
    int i, j, k;
    for (k = 0; k < 3; k++)
        out[k] = 0.0;
    for (j = 0; j <= GT_AREA_GRID; j++)
        for (i = 0; i <= GT_AREA_GRID; i++)
            g[j][i].id = gt_sample(s, x + i * h, y + j * h, g[j][i].c);
    for (j = 0; j < GT_AREA_GRID; j++)
        for (i = 0; i < GT_AREA_GRID; i++) {
            q[0] = g[j][i];
            q[1] = g[j][i + 1];
            q[2] = g[j + 1][i];
            q[3] = g[j + 1][i + 1];
            gt__cell(s, x + i * h, y + j * h, h, q, depth - 2, out);
        }
}

/* Whether the truth's 3x3 neighbourhood of (x, y), inside the image, sees
 * one object only (the pixel is then wholly on it, or wholly background). */
GT_FN int gt_uniform(const int *truth_id, int w, int h, int x, int y) {
    int t = truth_id[(size_t)y * (size_t)w + (size_t)x], dx, dy;
    for (dy = -1; dy <= 1; dy++)
        for (dx = -1; dx <= 1; dx++) {
            int xx = x + dx, yy = y + dy;
            if (xx < 0 || yy < 0 || xx >= w || yy >= h)
                continue;
            if (truth_id[(size_t)yy * (size_t)w + (size_t)xx] != t)
                return 0;
        }
    return 1;
}

/* Replaces in rgb (from gt_render, with its ids) the colour of every pixel
 * whose neighbourhood is not uniform (gt_uniform: the pixels an edge can
 * cross) by its area average at depth (gt_pixel_average). Returns how many. */
GT_FN size_t gt_render_edges(const gt_scene *s, const int *ids, int depth, double *rgb) {
    size_t n = 0;
    int x, y;
    for (y = 0; y < s->height; y++)
        for (x = 0; x < s->width; x++)
            if (!gt_uniform(ids, s->width, s->height, x, y)) {
                gt_pixel_average(s, x, y, depth,
                                 rgb + 3 * ((size_t)y * (size_t)s->width + (size_t)x));
                n++;
            }
    return n;
}

/* ---- comparing an image with the truth ---------------------------------------- */

/* 8-bit level of a linear value: saturate to [0, 1], round (as phong.h writes rgba8). */
static inline int gt_to8(double c) {
    c = c > 0.0 ? (c < 1.0 ? c : 1.0) : 0.0;
    return (int)(c * 255.0 + 0.5);
}

/* Silhouette pixels: coverage differs (render id != truth id), or the truth's
 * 3x3 neighbourhood (inside the image) holds another object or background.
 * Interior: both see the same object and the neighbourhood is that object
 * only. Empty: the same with background (not counted); a background pixel
 * next to an object is a silhouette pixel, as an edge may cross it (its area
 * average, gt_render_edges, is not the background). A render's id may be any
 * value that is no object's (say -2) for a pixel its samples split. */
GT_FN void gt_classify(const int *truth_id, const int *render_id, int w, int h,
                       unsigned char *cls) {
    int x, y;
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            size_t i = (size_t)y * (size_t)w + (size_t)x;
            int t = truth_id[i], uniform = gt_uniform(truth_id, w, h, x, y);
            if (render_id[i] != t || !uniform)
                cls[i] = GT_CLASS_SILHOUETTE;
            else
                cls[i] = t == GT_NONE ? GT_CLASS_EMPTY : GT_CLASS_INTERIOR;
        }
}

typedef struct gt_stats {
    size_t count;
    double rms, p99, max;
} gt_stats;

GT_FN int gt__cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y ? 1 : 0;
}

/* RMS, 99th percentile (nearest rank) and maximum of e[0..n); sorts e. */
GT_FN gt_stats gt_error_stats(double *e, size_t n) {
    gt_stats st;
    double s = 0.0;
    size_t i;
    memset(&st, 0, sizeof st);
    st.count = n;
    if (n == 0)
        return st;
    qsort(e, n, sizeof *e, gt__cmp_double);
    for (i = 0; i < n; i++)
        s += e[i] * e[i];
    st.rms = sqrt(s / (double)n);
    st.p99 = e[(size_t)ceil(0.99 * (double)n) - 1];
    st.max = e[n - 1];
    return st;
}

/* ---- converters from phong.h's types --------------------------------------------- */
#ifdef PHONG_H

static inline void gt_from_v3(phong_vec3 v, double out[3]) {
    out[0] = (double)v.x;
    out[1] = (double)v.y;
    out[2] = (double)v.z;
}

GT_FN gt_light gt_light_from_phong(const phong_light *l) {
    gt_light g;
    memset(&g, 0, sizeof g);
    g.type = l->type == PHONG_LIGHT_POSITIONAL ? GT_LIGHT_POSITIONAL : GT_LIGHT_DIRECTIONAL;
    gt_from_v3(l->color, g.color);
    g.intensity = (double)l->intensity;
    gt_from_v3(l->direction, g.direction);
    gt_from_v3(l->position, g.position);
    g.beam = (l->beam & PHONG_BEAM_SPOT ? GT_BEAM_SPOT : 0u) |
             (l->beam & PHONG_BEAM_CONE ? GT_BEAM_CONE : 0u);
    gt_from_v3(l->axis, g.axis);
    g.spot_exponent = (double)l->spot_exponent;
    g.cone_angle = (double)l->cone_angle;
    g.attenuation = l->attenuation == PHONG_ATTEN_INVERSE     ? GT_ATTEN_INVERSE
                    : l->attenuation == PHONG_ATTEN_QUADRATIC ? GT_ATTEN_QUADRATIC
                                                              : GT_ATTEN_NONE;
    g.atten = (double)l->atten;
    g.c1 = (double)l->c1;
    g.c2 = (double)l->c2;
    g.c3 = (double)l->c3;
    return g;
}

GT_FN gt_material gt_material_from_phong(const phong_material *m) {
    gt_material g;
    gt_from_v3(m->cd, g.cd);
    gt_from_v3(m->cs, g.cs);
    g.m = (double)m->m;
    g.ka = (double)m->ka;
    g.kd = (double)m->kd;
    g.ks = (double)m->ks;
    return g;
}

GT_FN void gt_mat4_from_phong(phong_mat4 a, double out[16]) {
    int i;
    for (i = 0; i < 16; i++)
        out[i] = (double)a.m[i];
}

#endif /* PHONG_H */

#endif /* GROUND_TRUTH_H */
