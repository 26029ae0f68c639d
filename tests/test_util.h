/* test_util.h - helpers shared by the cmocka suites. Each suite is one .c
 * file that includes this header and links the implementation compiled once
 * (examples/phong_impl.c, CMake target phong_impl); suites that need a
 * configuration of their own (opt-outs, C++, two translation units) build
 * it themselves. */
#ifndef PHONG_TEST_UTIL_H
#define PHONG_TEST_UTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "phong.h"

/* Fails the test, naming both values, when |got - want| > tol. */
#define assert_close(got, want, tol) \
    phong_test_assert_close((double)(got), (double)(want), (double)(tol), #got, __FILE__, __LINE__)

static inline void phong_test_assert_close(double got, double want, double tol, const char *what,
                                           const char *file, int line) {
    if (!(fabs(got - want) <= tol)) {
        char msg[256];
        snprintf(msg, sizeof msg, "%s = %.9g, expected %.9g (tolerance %.3g)", what, got, want,
                 tol);
        print_error("%s\n", msg);
        _fail(file, line);
    }
}

#define assert_vec3_close(got, wx, wy, wz, tol) \
    do {                                        \
        phong_vec3 g_ = (got);                  \
        assert_close(g_.x, (wx), (tol));        \
        assert_close(g_.y, (wy), (tol));        \
        assert_close(g_.z, (wz), (tol));        \
    } while (0)

/* A perspective projection with exact float entries: fovy = 90 degrees
 * (cot = 1), aspect 1, near n = 1, far f = 9: m10 = (f+n)/(n-f) = -1.25,
 * m14 = 2fn/(n-f) = -2.25, m11 = -1. Eye-space (x, y, z) lands at NDC
 * (x/-z, y/-z, (-1.25 z - 2.25)/-z) with w = -z; the near plane is z = -1. */
static inline phong_mat4 proj_exact(void) {
    phong_mat4 p;
    memset(&p, 0, sizeof p);
    p.m[0] = 1.0f;
    p.m[5] = 1.0f;
    p.m[10] = -1.25f;
    p.m[11] = -1.0f;
    p.m[14] = -2.25f;
    return p;
}

/* A material with every coefficient given (tests state all six). */
static inline phong_material mat_make(phong_vec3 cd, phong_vec3 cs, float m, float ka, float kd,
                                      float ks) {
    phong_material r;
    r.cd = cd;
    r.cs = cs;
    r.m = m;
    r.ka = ka;
    r.kd = kd;
    r.ks = ks;
    r.ca = phong_v3(0.0f, 0.0f, 0.0f);
    return r;
}


/* Ambient light 1 only, nothing else: with mat_solid, I = ka Cd Ia = Cd. */
static inline phong_lighting env_ambient(void) {
    phong_lighting e;
    memset(&e, 0, sizeof e);
    e.ambient = phong_v3(1.0f, 1.0f, 1.0f);
    return e;
}

/* I = ka Cd Ia = Cd exactly (1 * Cd * 1 in float), whatever the geometry. */
static inline phong_material mat_solid(float r, float g, float b) {
    phong_material m;
    memset(&m, 0, sizeof m);
    m.cd = phong_v3(r, g, b);
    m.ka = 1.0f;
    return m;
}

#endif
