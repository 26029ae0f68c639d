/* test_parsers.c - the parsers: phong.h's Wavefront OBJ reader and text
 * file reader, and scene_file.h (the text scene format of the examples). */
#include <float.h>
#include <locale.h>
#include <time.h>
#include "test_util.h"
#define PHONG_SCENE_IMPLEMENTATION
#include "scene_file.h"

#ifndef PHONG_SOURCE_DIR
#define PHONG_SOURCE_DIR "."
#endif

#define SCENES_DIR PHONG_SOURCE_DIR "/examples/scenes/"

/* Fails unless needle occurs in hay, showing both. */
#define assert_contains(hay, needle)                            \
    do {                                                        \
        const char *h_ = (hay), *n_ = (needle);                 \
        if (!strstr(h_, n_))                                    \
            fail_msg("\"%s\" does not contain \"%s\"", h_, n_); \
    } while (0)

/* ---- helpers --------------------------------------------------------------- */

/* Parses text from an exact-size heap copy (no NUL after it), so that ASan
 * catches any read past the end. */
static phong_error parse_obj(const char *text, phong_mesh *m, phong_obj_error *e) {
    size_t n = strlen(text);
    char *copy = (char *)malloc(n ? n : 1);
    phong_error r;
    assert_non_null(copy);
    memcpy(copy, text, n);
    r = phong_obj_parse(copy, n, m, e);
    free(copy);
    return r;
}

static phong_error parse_scene_opt(const char *text, const phong_scene_options *opt, phong_scene *s,
                                   phong_scene_error *e) {
    size_t n = strlen(text);
    char *copy = (char *)malloc(n ? n : 1);
    phong_error r;
    assert_non_null(copy);
    memcpy(copy, text, n);
    r = phong_scene_parse(copy, n, "t.scene", opt, s, e);
    free(copy);
    return r;
}

static phong_error parse_scene(const char *text, phong_scene *s, phong_scene_error *e) {
    return parse_scene_opt(text, NULL, s, e);
}

/* Triangle t of m has the positions a, b, c (by their x coordinates, which
 * the tests make distinct). */
static void assert_triangle_x(const phong_mesh *m, int t, float a, float b, float c) {
    assert_true(t < m->triangle_count);
    assert_close(m->positions[m->indices[3 * t + 0]].x, a, 0);
    assert_close(m->positions[m->indices[3 * t + 1]].x, b, 0);
    assert_close(m->positions[m->indices[3 * t + 2]].x, c, 0);
}

static void assert_indices_in_range(const phong_mesh *m) {
    int i;
    for (i = 0; i < 3 * m->triangle_count; i++)
        assert_true(m->indices[i] < (unsigned)m->vertex_count);
}

static void expect_obj_error(const char *text, phong_error code, int line, const char *msg) {
    phong_mesh m;
    phong_obj_error e;
    phong_error r = parse_obj(text, &m, &e);
    if (r != code)
        fail_msg("got error %d (%s), expected %d; message: %s", (int)r, phong_error_string(r),
                 (int)code, e.message);
    assert_int_equal(e.line, line);
    assert_contains(e.message, msg);
    assert_null(m.positions);
    assert_null(m.indices);
    assert_int_equal(m.triangle_count, 0);
}

static void expect_scene_error(const char *text, int line, const char *msg) {
    phong_scene s;
    phong_scene_error e;
    phong_error r = parse_scene(text, &s, &e);
    if (r == PHONG_OK)
        fail_msg("parsed, expected an error at line %d containing \"%s\"", line, msg);
    assert_string_equal(e.file, "t.scene");
    if (e.line != line)
        fail_msg("error at line %d (%s), expected line %d", e.line, e.message, line);
    assert_contains(e.message, msg);
    assert_null(s.objects);
    assert_null(s.lights);
}

#define QUAD_V "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 3 1 0\n"

/* ---- OBJ: face index forms ------------------------------------------------ */

/* Numbers are read with '.' whatever the program's locale: under a locale whose decimal point is
 * ',' (de_DE, made by the test setup with localedef where it can), 0.5 stays 0.5 in an OBJ file
 * and in a scene file, and "0,5" is no number. Skipped where no such locale exists. */
static void test_numbers_ignore_locale(void **state) {
    static const char *const names[] = {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "de_DE"};
    phong_mesh m;
    phong_obj_error e;
    phong_scene sc;
    phong_scene_error se;
    size_t k;
    int found = 0;
    (void)state;
    for (k = 0; k < sizeof names / sizeof names[0] && !found; k++)
        found = setlocale(LC_NUMERIC, names[k]) != NULL && localeconv()->decimal_point[0] == ',';
    if (!found) {
        setlocale(LC_NUMERIC, "C");
        skip();
    }
    assert_true(strtod("0.5", NULL) == 0.0); /* what a plain strtod would read */
    assert_int_equal(parse_obj("v 0.5 0.25 -1.5e-1\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", &m, &e),
                     PHONG_OK);
    assert_true(m.positions[0].x == 0.5f && m.positions[0].y == 0.25f);
    assert_true(m.positions[0].z == -0.15f);
    phong_mesh_free(&m);
    assert_int_equal(parse_obj("v 0,5 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", &m, &e),
                     PHONG_ERROR_FORMAT);
    assert_int_equal(parse_scene("light directional dir 0 1 0 intensity 0.75\nsphere\n", &sc, &se),
                     PHONG_OK);
    assert_true(sc.lights[0].intensity == 0.75f);
    phong_scene_free(&sc);
    setlocale(LC_NUMERIC, "C");
}

/* phong_parse_float rounds once, decimal to float, as the C library's strtof
 * does in the C locale; the expectations are worked out here without it:
 * a and b = the next float up, mid their exact midpoint (a double), mid's
 * exact decimal digits with one more digit 1 are a hair above mid (b), with
 * the last digit dropped a hair below (a): decimal to double to float would
 * land on mid and round both to the even one. */
static int parse_f(const char *str, float *f) {
    return phong_parse_float(str, str + strlen(str), f);
}

static void test_parse_float_rounds_once(void **state) {
    unsigned seed = 7u;
    float f;
    int k;
    (void)state;
    assert_int_equal(parse_f("3.40282347e38", &f), 1); /* FLT_MAX, %.9g */
    assert_true(f == FLT_MAX);
    assert_int_equal(parse_f("3.4028235e38", &f), 1); /* FLT_MAX, %.8g */
    assert_true(f == FLT_MAX);
    assert_int_equal(parse_f("-3.4028235e38", &f), 1);
    assert_true(f == -FLT_MAX);
    assert_int_equal(parse_f("3.4028236e38", &f), -1); /* past FLT_MAX's rounding range */
    assert_int_equal(parse_f("1.00000005960464477550", &f), 1);
    assert_true(f == nextafterf(1.0f, 2.0f));
    for (k = 0; k < 20000; k++) {
        char buf[512], *x;
        float a, b, got;
        double mid;
        unsigned bits;
        seed = seed * 1664525u + 1013904223u;
        bits = (seed >> 1) % 0x7f000000u + 0x00800000u; /* a positive normal float */
        memcpy(&a, &bits, 4);
        b = nextafterf(a, INFINITY);
        if (!(b - b == 0.0f))
            continue;
        mid = ((double)a + (double)b) / 2.0;      /* exact: one bit more than a float */
        snprintf(buf, sizeof buf, "%.160e", mid); /* every digit: at most about 110 */
        x = strchr(buf, 'e');
        assert_non_null(x);
        /* 160 digits: every digit of mid, then zeros. A hair above: a 1 after
         * them; a hair below: the last non-zero digit one less, 9s after it */
        {
            char mant[256], ex[16];
            size_t ml = (size_t)(x - buf), i, last = 0;
            memcpy(mant, buf, ml);
            mant[ml] = '\0';
            snprintf(ex, sizeof ex, "%s", x);
            snprintf(buf, sizeof buf, "%s1%s", mant, ex);
            assert_int_equal(parse_f(buf, &got), 1);
            assert_true(got == b);
            for (i = 0; i < ml; i++)
                last = mant[i] >= '1' && mant[i] <= '9' ? i : last;
            mant[last]--;
            for (i = last + 1; i < ml; i++)
                mant[i] = mant[i] == '.' ? '.' : '9';
            snprintf(buf, sizeof buf, "%s%s", mant, ex);
            assert_int_equal(parse_f(buf, &got), 1);
            assert_true(got == a);
        }
    }
}

/* A locale whose decimal point is two bytes (ps_AF: U+066B): '.' is still
 * the point. */
static void test_numbers_multibyte_point(void **state) {
    static const char *const names[] = {"ps_AF.UTF-8", "ps_AF.utf8"};
    size_t k;
    int found = 0;
    float f;
    (void)state;
    for (k = 0; k < sizeof names / sizeof names[0] && !found; k++)
        found = setlocale(LC_NUMERIC, names[k]) != NULL && strlen(localeconv()->decimal_point) > 1;
    if (!found) {
        setlocale(LC_NUMERIC, "C");
        skip();
    }
    assert_int_equal(parse_f("0.5", &f), 1);
    assert_true(f == 0.5f);
    assert_int_equal(parse_f("-1.25e2", &f), 1);
    assert_true(f == -125.0f);
    setlocale(LC_NUMERIC, "C");
}

static void test_obj_form_v(void **state) {
    phong_mesh m;
    phong_obj_error e;
    (void)state;
    assert_int_equal(parse_obj(QUAD_V "f 1 2 3\nf 1 3 4\n", &m, &e), PHONG_OK);
    assert_int_equal(m.vertex_count, 4);
    assert_int_equal(m.triangle_count, 2);
    assert_null(m.normals);
    assert_null(m.colors);
    assert_triangle_x(&m, 0, 0, 1, 2);
    assert_triangle_x(&m, 1, 0, 2, 3);
    phong_mesh_free(&m);
}

/* MeshLab's vertex colours: `v x y z r g b` into mesh.colors, by vertex, and
 * kept through the (v, vn) pairs that split a position. */
static void test_obj_vertex_colors(void **state) {
    phong_mesh m;
    phong_obj_error e;
    (void)state;
    assert_int_equal(parse_obj("v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 1 1 0 0 0 1\nv 0 1 0 0.5 0.25 "
                               "0.125\nf 1 2 3\nf 1 3 4\n",
                               &m, &e),
                     PHONG_OK);
    assert_int_equal(m.vertex_count, 4);
    assert_non_null(m.colors);
    assert_vec3_close(m.colors[m.indices[0]], 1, 0, 0, 0);
    assert_vec3_close(m.colors[m.indices[1]], 0, 1, 0, 0);
    assert_vec3_close(m.colors[m.indices[2]], 0, 0, 1, 0);
    assert_vec3_close(m.colors[m.indices[5]], 0.5, 0.25, 0.125, 0);
    phong_mesh_free(&m);
    /* two normals at vertex 1: its two copies keep its colour */
    assert_int_equal(parse_obj("v 0 0 0 0.25 0.5 0.75\nv 1 0 0 1 1 1\nv 1 1 0 1 1 1\nv 0 1 0 "
                               "1 1 1\nvn 0 0 1\nvn 0 1 0\nf 1//1 2//1 3//1\nf 1//2 3//2 4//2\n",
                               &m, &e),
                     PHONG_OK);
    assert_int_equal(m.vertex_count, 6);
    assert_true(m.indices[0] != m.indices[3]);
    assert_vec3_close(m.colors[m.indices[0]], 0.25, 0.5, 0.75, 0);
    assert_vec3_close(m.colors[m.indices[3]], 0.25, 0.5, 0.75, 0);
    phong_mesh_free(&m);
    /* all or none, as non-negative numbers */
    expect_obj_error("v 0 0 0 1 1 1\nv 1 0 0\nv 1 1 0 1 1 1\nf 1 2 3\n", PHONG_ERROR_FORMAT, 2,
                     "a colour on every 'v' line or on none");
    expect_obj_error("v 0 0 0\nv 1 0 0 1 1 1\nv 1 1 0\nf 1 2 3\n", PHONG_ERROR_FORMAT, 2,
                     "a colour on every 'v' line or on none");
    expect_obj_error("v 0 0 0 1 -1 1\nv 1 0 0 1 1 1\nv 1 1 0 1 1 1\nf 1 2 3\n", PHONG_ERROR_FORMAT,
                     1, "colour must be >= 0");
    expect_obj_error("v 0 0 0 1 1\n", PHONG_ERROR_FORMAT, 1,
                     "expected 3, 4 or 6 numbers after 'v', got 5");
}

static void test_obj_form_v_vt(void **state) {
    phong_mesh m;
    phong_obj_error e;
    (void)state;
    assert_int_equal(
        parse_obj(QUAD_V "vt 0 0\nvt 1 0\nvt 1 1\nf 1/1 2/2 3/3\nf 4/3 1/1 3/2\n", &m, &e),
        PHONG_OK);
    assert_int_equal(m.vertex_count, 4);
    assert_int_equal(m.triangle_count, 2);
    assert_null(m.normals);
    assert_triangle_x(&m, 0, 0, 1, 2);
    assert_triangle_x(&m, 1, 3, 0, 2);
    phong_mesh_free(&m);
}

static void test_obj_form_v_vn(void **state) {
    phong_mesh m;
    phong_obj_error e;
    (void)state;
    /* Two triangles sharing an edge with the same normal: 4 output vertices. */
    assert_int_equal(parse_obj(QUAD_V "vn 0 0 1\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n", &m, &e),
                     PHONG_OK);
    assert_int_equal(m.vertex_count, 4);
    assert_int_equal(m.triangle_count, 2);
    assert_non_null(m.normals);
    assert_triangle_x(&m, 0, 0, 1, 2);
    assert_triangle_x(&m, 1, 0, 2, 3);
    assert_int_equal(m.indices[0], m.indices[3]); /* shared corners stay shared */
    assert_int_equal(m.indices[2], m.indices[4]);
    assert_vec3_close(m.normals[m.indices[0]], 0, 0, 1, 0);
    phong_mesh_free(&m);

    /* Different normals per face: the shared positions are split, 6 vertices. */
    assert_int_equal(
        parse_obj(QUAD_V "vn 0 0 1\nvn 0 1 0\nf 1//1 2//1 3//1\nf 1//2 3//2 4//2\n", &m, &e),
        PHONG_OK);
    assert_int_equal(m.vertex_count, 6);
    assert_int_equal(m.triangle_count, 2);
    assert_triangle_x(&m, 0, 0, 1, 2);
    assert_triangle_x(&m, 1, 0, 2, 3);
    assert_vec3_close(m.normals[m.indices[1]], 0, 0, 1, 0);
    assert_vec3_close(m.normals[m.indices[3]], 0, 1, 0, 0);
    assert_vec3_close(m.normals[m.indices[5]], 0, 1, 0, 0);
    assert_true(m.indices[0] != m.indices[3]);
    assert_indices_in_range(&m);
    phong_mesh_free(&m);
}

static void test_obj_form_v_vt_vn(void **state) {
    phong_mesh m;
    phong_obj_error e;
    (void)state;
    assert_int_equal(parse_obj(QUAD_V "vt 0 0\nvt 1 1\nvn 1 0 0\nvn 0 0 1\n"
                                      "f 1/1/1 2/2/1 3/1/2\nf 3/2/2 4/1/2 1/2/1\n",
                               &m, &e),
                     PHONG_OK);
    /* distinct (v, vn): (1,1) (2,1) (3,2) (4,2) -> 4 vertices */
    assert_int_equal(m.vertex_count, 4);
    assert_int_equal(m.triangle_count, 2);
    assert_non_null(m.normals);
    assert_triangle_x(&m, 0, 0, 1, 2);
    assert_triangle_x(&m, 1, 2, 3, 0);
    assert_vec3_close(m.normals[m.indices[0]], 1, 0, 0, 0);
    assert_vec3_close(m.normals[m.indices[2]], 0, 0, 1, 0);
    phong_mesh_free(&m);
}

static void test_obj_mixed_normals_dropped(void **state) {
    phong_mesh m;
    phong_obj_error e;
    (void)state;
    /* One corner without a normal: normals are dropped, vertices = v lines. */
    assert_int_equal(
        parse_obj(QUAD_V "v 9 9 9\nvn 0 0 1\nf 1//1 2//1 3//1\nf 1//1 3 4//1\n", &m, &e), PHONG_OK);
    assert_null(m.normals);
    assert_int_equal(m.vertex_count, 5);
    assert_int_equal(m.triangle_count, 2);
    assert_triangle_x(&m, 1, 0, 2, 3);
    phong_mesh_free(&m);
}

static void test_obj_negative_indices(void **state) {
    phong_mesh m;
    phong_obj_error e;
    (void)state;
    /* -1 is the latest vertex defined above the face. */
    assert_int_equal(parse_obj("v 0 0 0\nv 1 0 0\nv 2 0 0\nf -3 -2 -1\n"
                               "v 3 0 0\nvn 0 0 1\nvn 0 1 0\nf -4//-1 -2//-2 -1//-1\n",
                               &m, &e),
                     PHONG_OK);
    assert_int_equal(m.triangle_count, 2);
    assert_null(m.normals); /* the first face has none */
    assert_triangle_x(&m, 0, 0, 1, 2);
    assert_triangle_x(&m, 1, 0, 2, 3);
    phong_mesh_free(&m);

    assert_int_equal(parse_obj(QUAD_V "vn 1 0 0\nvn 0 1 0\nf -4//-2 -3//-1 -2//-1\n", &m, &e),
                     PHONG_OK);
    assert_int_equal(m.vertex_count, 3);
    assert_triangle_x(&m, 0, 0, 1, 2);
    assert_vec3_close(m.normals[m.indices[0]], 1, 0, 0, 0);
    assert_vec3_close(m.normals[m.indices[1]], 0, 1, 0, 0);
    phong_mesh_free(&m);
}

static void test_obj_polygons_fanned(void **state) {
    phong_mesh m;
    phong_obj_error e;
    (void)state;
    assert_int_equal(parse_obj(QUAD_V "f 1 2 3 4\n", &m, &e), PHONG_OK);
    assert_int_equal(m.triangle_count, 2);
    assert_triangle_x(&m, 0, 0, 1, 2);
    assert_triangle_x(&m, 1, 0, 2, 3);
    phong_mesh_free(&m);

    assert_int_equal(parse_obj(QUAD_V "v 4 0 0\nf 1/1 2/1 3/1 4/1 5/1\n" /* vt after v: */
                                      "vt 0 0\n",
                               &m, &e),
                     PHONG_ERROR_BAD_INDEX); /* vt must be defined above the face */
    assert_int_equal(parse_obj(QUAD_V "v 4 0 0\nvt 0 0\nf 1/1 2/1 3/1 4/1 5/1\n", &m, &e),
                     PHONG_OK);
    assert_int_equal(m.vertex_count, 5);
    assert_int_equal(m.triangle_count, 3);
    assert_triangle_x(&m, 0, 0, 1, 2);
    assert_triangle_x(&m, 1, 0, 2, 3);
    assert_triangle_x(&m, 2, 0, 3, 4);
    phong_mesh_free(&m);
}

static void test_obj_lexical(void **state) {
    phong_mesh m;
    phong_obj_error e;
    (void)state;
    /* comments, blank lines, CRLF, tabs, w, ignored statements, no final newline */
    assert_int_equal(parse_obj("# a comment\r\n"
                               "\r\n"
                               "mtllib x.mtl\r\n"
                               "o thing\r\ng group\r\ns 1\r\nusemtl red\r\n"
                               "v\t0 0 0 1 # w given\r\n"
                               "v 1.5e0 0 0\r\n"
                               "   v -2 +1 .5\r\n"
                               "vt 0.5 0.5\r\n"
                               "l 1 2\r\n"
                               "f 1 2 3",
                               &m, &e),
                     PHONG_OK);
    assert_int_equal(m.vertex_count, 3);
    assert_int_equal(m.triangle_count, 1);
    assert_triangle_x(&m, 0, 0, 1.5f, -2);
    assert_vec3_close(m.positions[2], -2, 1, 0.5f, 0);
    phong_mesh_free(&m);
}

/* ---- OBJ: errors -------------------------------------------------------------- */

static void test_obj_errors(void **state) {
    (void)state;
    expect_obj_error("v 0 0 0\nv 1 2\nf 1 2 3\n", PHONG_ERROR_FORMAT, 2,
                     "expected 3 numbers after 'v'");
    expect_obj_error("v 0 0 0\nv 1 2 3 4 5 6 7\n", PHONG_ERROR_FORMAT, 2,
                     "expected 3, 4 or 6 numbers after 'v', got more");
    expect_obj_error("v 0 0 0\n\nvn 1 x 3\n", PHONG_ERROR_FORMAT, 3,
                     "expected a number after 'vn', got 'x'");
    expect_obj_error("vn 1 2\n", PHONG_ERROR_FORMAT, 1, "expected 3 numbers after 'vn'");
    expect_obj_error("v 0 0 0\nv 0 0 0\nv 0 0 0\nv 0 0 0\nv 0 0 0\n# x\nf 1 2 7\n",
                     PHONG_ERROR_BAD_INDEX, 7, "index 7 out of range (5 vertices)");
    expect_obj_error("v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 -4 2\n", PHONG_ERROR_BAD_INDEX, 4,
                     "index -4 out of range (3 vertices)");
    expect_obj_error(QUAD_V "f 1 2\n", PHONG_ERROR_FORMAT, 5, "face needs at least 3 vertices");
    expect_obj_error(QUAD_V "f\n", PHONG_ERROR_FORMAT, 5, "face needs at least 3 vertices");
    expect_obj_error(QUAD_V "f 0 1 2\n", PHONG_ERROR_BAD_INDEX, 5, "index 0");
    expect_obj_error(QUAD_V "vn 0 0 1\nf 1//1 2//2 3//1\n", PHONG_ERROR_BAD_INDEX, 6,
                     "normal index 2 out of range (1 normals)");
    expect_obj_error(QUAD_V "f 1/1 2/1 3/1\n", PHONG_ERROR_BAD_INDEX, 5,
                     "texture index 1 out of range (0 texture coordinates)");
    expect_obj_error(QUAD_V "vn 0 0 1\nf 1/1/1/1 2 3\n", PHONG_ERROR_FORMAT, 6,
                     "expected v, v/vt, v//vn or v/vt/vn");
    expect_obj_error(QUAD_V "f 1 2 x\n", PHONG_ERROR_FORMAT, 5, "expected a vertex index");
    expect_obj_error(QUAD_V "vn 0 0 1\nf 1// 2 3\n", PHONG_ERROR_FORMAT, 6,
                     "expected a normal index");
    /* "v/" is none of the forms (as "v//" is not) */
    expect_obj_error(QUAD_V "f 1/ 2/ 3/\n", PHONG_ERROR_FORMAT, 5,
                     "expected v, v/vt, v//vn or v/vt/vn, got '1/'");
    expect_obj_error(QUAD_V "f 1 2 99999999999999999999\n", PHONG_ERROR_BAD_INDEX, 5,
                     "out of range");
    expect_obj_error("v 0 0 0\n", PHONG_ERROR_FORMAT, 0, "no faces"); /* the file's fault: line 0 */
    expect_obj_error("", PHONG_ERROR_FORMAT, 0, "no faces");
}

static void test_obj_non_finite(void **state) {
    (void)state;
    expect_obj_error("v 0 0 0\nv 1e39 0 0\n", PHONG_ERROR_NON_FINITE, 2, "not a finite float");
    expect_obj_error("v 0 0 -1e400\n", PHONG_ERROR_NON_FINITE, 1, "not a finite float");
    expect_obj_error("v 0 0 0\nvn 0 0 1e99\n", PHONG_ERROR_NON_FINITE, 2, "not a finite float");
    expect_obj_error("v nan 0 0\n", PHONG_ERROR_FORMAT, 1, "expected a number after 'v'");
    expect_obj_error("v 0 inf 0\n", PHONG_ERROR_FORMAT, 1, "expected a number after 'v'");
    expect_obj_error("v 0 0 0x1p3\n", PHONG_ERROR_FORMAT, 1, "expected a number after 'v'");
}

static void test_obj_shipped_files(void **state) {
    phong_mesh m;
    phong_obj_error e;
    phong_error r;
    (void)state;
    r = phong_obj_load(SCENES_DIR "octahedron.obj", &m, &e);
    if (r != PHONG_OK)
        fail_msg("octahedron.obj:%d: %s", e.line, e.message);
    assert_int_equal(m.triangle_count, 8);
    assert_int_equal(m.vertex_count, 24); /* one normal per face */
    assert_non_null(m.normals);
    assert_indices_in_range(&m);
    phong_mesh_free(&m);

    r = phong_obj_load(SCENES_DIR "icosahedron.obj", &m, &e);
    if (r != PHONG_OK)
        fail_msg("icosahedron.obj:%d: %s", e.line, e.message);
    assert_int_equal(m.triangle_count, 20);
    assert_int_equal(m.vertex_count, 12);
    assert_null(m.normals);
    assert_indices_in_range(&m);
    phong_mesh_free(&m);

    r = phong_obj_load(SCENES_DIR "prism.obj", &m, &e);
    if (r != PHONG_OK)
        fail_msg("prism.obj:%d: %s", e.line, e.message);
    assert_int_equal(m.triangle_count, 3 + 3 + 5 * 2); /* two pentagons, five quads */
    assert_int_equal(m.vertex_count, 10);
    assert_null(m.normals);
    phong_mesh_free(&m);

    assert_int_equal(phong_obj_load("no-such-file.obj", &m, &e), PHONG_ERROR_IO);
    assert_int_equal(e.line, 0);
}

/* Every prefix of a valid file, and byte-level mutations of it, parse or fail
 * cleanly (ASan checks the bounds; exact-size buffers). */
static void test_obj_robust(void **state) {
    static const char text[] = "# cube corner\nv 0 0 0\nv 1 0 0 1\nv 1 1 0\nv 0 1 0\nvt 0 0\n"
                               "vn 0 0 1\nf 1/1/1 2/1/1 3/1/1 4/1/1\nf -4//-1 -3//-1 -2//-1\n";
    static const char junk[] = "0123456789 /-+.eE#\nvnf\r\t\0xa";
    size_t n = sizeof text - 1, i;
    unsigned seed = 12345u;
    int k;
    (void)state;
    for (i = 0; i <= n; i++) {
        char *copy = (char *)malloc(i ? i : 1);
        phong_mesh m;
        phong_obj_error e;
        assert_non_null(copy);
        memcpy(copy, text, i);
        if (phong_obj_parse(copy, i, &m, &e) == PHONG_OK) {
            assert_indices_in_range(&m);
            phong_mesh_free(&m);
        } else {
            assert_true(e.line >= 0 && e.message[0] != '\0');
        }
        free(copy);
    }
    for (k = 0; k < 3000; k++) {
        char *copy = (char *)malloc(n);
        phong_mesh m;
        phong_obj_error e;
        int j, edits;
        assert_non_null(copy);
        memcpy(copy, text, n);
        seed = seed * 1103515245u + 12345u;
        edits = 1 + (int)((seed >> 16) % 4);
        for (j = 0; j < edits; j++) {
            seed = seed * 1103515245u + 12345u;
            copy[(seed >> 8) % n] = junk[(seed >> 20) % (sizeof junk - 1)];
        }
        if (phong_obj_parse(copy, n, &m, &e) == PHONG_OK) {
            assert_indices_in_range(&m);
            phong_mesh_free(&m);
        }
        free(copy);
    }
}

/* ---- scenes ---------------------------------------------------------------- */

static const char complete_scene[] =
    "# every feature\n"
    "size 320 200\n"
    "background 0.1 0.2 0.3 0.25\n"
    "srgb off\n"
    "camera eye 1 2 5 center 0 0.5 0 up 0 1 0\n"
    "camera fovy 40 near 0.5 far 50\n"
    "shading gouraud\n"
    "cull back\n"
    "interpolation affine\n"
    "ambient 0.2 0.25 0.3\n"
    "viewer infinite\n"
    "specular blinn\n"
    "two_sided on\n"
    "light directional dir 1 2 3 color 1 0.9 0.8 intensity 0.7\n"
    "light point pos 0 2 2 color 0.5 0.5 0.5\n"
    "light point pos 1 3 1 axis 0 -1 0 spot 20\n"
    "light point pos -1 3 1 axis 0 -1 0 cone 30 intensity 2\n"
    "light point pos 0 0 4 atten 1.5\n"
    "light point pos 0 2 2 color 1 1 1 intensity 1 axis 0 -1 0 spot 20 cone 30 "
    "atten_quadratic 1 0.2 0.1\n"
    "material jade cd 0.1 0.5 0.3 cs 0.8 1 0.9 m 100 ka 0.3 kd 0.7 ks 0.6\n"
    "material red from plastic cd 0.9 0.1 0.1\n"
    "sphere segments 8 rings 4 material copper pos 1 2 3 scale 2\n"
    "sphere material plastic segments 6 rings 3 shading flat\n"
    "cube material pottery scale 1 2 3 rotate 90 0 0 1\n"
    "plane cells 2 3 material jade shading phong\n"
    "torus major 1.5 minor 0.5 segments 12 rings 6 material red m 7\n"
    "mesh sub/thing.obj material jade kd 0.5\n";

static void assert_material_equal(const phong_material *a, phong_material b) {
    assert_vec3_close(a->cd, b.cd.x, b.cd.y, b.cd.z, 0);
    assert_vec3_close(a->cs, b.cs.x, b.cs.y, b.cs.z, 0);
    assert_close(a->m, b.m, 0);
    assert_close(a->ka, b.ka, 0);
    assert_close(a->kd, b.kd, 0);
    assert_close(a->ks, b.ks, 0);
}

static void assert_mat4_equal(phong_mat4 a, phong_mat4 b, float tol) {
    int i;
    for (i = 0; i < 16; i++)
        assert_close(a.m[i], b.m[i], tol);
}

static void test_scene_complete(void **state) {
    phong_scene s;
    phong_scene_error e;
    phong_scene_options opt;
    const phong_light *L;
    phong_error r;
    (void)state;
    memset(&opt, 0, sizeof opt);
    opt.base_dir = "scenes"; /* no loader: the mesh keeps its path */
    r = parse_scene_opt(complete_scene, &opt, &s, &e);
    if (r != PHONG_OK)
        fail_msg("%s:%d: %s", e.file, e.line, e.message);

    assert_int_equal(s.width, 320);
    assert_int_equal(s.height, 200);
    assert_vec3_close(s.background, 0.1f, 0.2f, 0.3f, 0);
    assert_close(s.background_alpha, 0.25f, 0);
    assert_int_equal(s.srgb, 0);
    assert_vec3_close(s.eye, 1, 2, 5, 0);
    assert_vec3_close(s.center, 0, 0.5f, 0, 0);
    assert_int_equal(s.orthographic, 0);
    assert_close(s.fovy_degrees, 40, 0);
    assert_mat4_equal(
        s.render.view,
        phong_mat4_look_at(phong_v3(1, 2, 5), phong_v3(0, 0.5f, 0), phong_v3(0, 1, 0)), 0);
    assert_mat4_equal(
        s.render.projection,
        phong_mat4_perspective(40.0f * 3.14159265f / 180.0f, 320.0f / 200.0f, 0.5f, 50.0f), 1e-5f);
    assert_int_equal(s.render.shading, PHONG_SHADING_GOURAUD);
    assert_int_equal(s.render.cull, PHONG_CULL_BACK);
    assert_int_equal(s.render.flags, PHONG_AFFINE);

    assert_vec3_close(s.lighting.ambient, 0.2f, 0.25f, 0.3f, 0);
    assert_int_equal(s.lighting.viewer, PHONG_VIEWER_INFINITE);
    assert_int_equal(s.lighting.specular, PHONG_SPECULAR_BLINN);
    assert_int_equal(s.lighting.two_sided, 1);
    assert_int_equal(s.light_count, 6);
    assert_int_equal(s.lighting.light_count, 6);
    assert_ptr_equal(s.lighting.lights, s.lights);

    L = &s.lights[0]; /* directional */
    assert_int_equal(L->type, PHONG_LIGHT_DIRECTIONAL);
    assert_vec3_close(L->direction, 1, 2, 3, 0);
    assert_vec3_close(L->color, 1, 0.9f, 0.8f, 0);
    assert_close(L->intensity, 0.7f, 0);
    L = &s.lights[1]; /* point */
    assert_int_equal(L->type, PHONG_LIGHT_POSITIONAL);
    assert_vec3_close(L->position, 0, 2, 2, 0);
    assert_close(L->intensity, 1, 0);
    assert_int_equal(L->beam, 0);
    assert_int_equal(L->attenuation, PHONG_ATTEN_NONE);
    L = &s.lights[2]; /* spot */
    assert_int_equal(L->beam, PHONG_BEAM_SPOT);
    assert_vec3_close(L->axis, 0, -1, 0, 0);
    assert_close(L->spot_exponent, 20, 0);
    assert_vec3_close(L->color, 1, 1, 1, 0);
    L = &s.lights[3]; /* cone */
    assert_int_equal(L->beam, PHONG_BEAM_CONE);
    assert_close(L->cone_angle, 30.0 * 3.14159265358979 / 180.0, 1e-6);
    assert_close(L->intensity, 2, 0);
    L = &s.lights[4]; /* EQ 10 */
    assert_int_equal(L->attenuation, PHONG_ATTEN_INVERSE);
    assert_close(L->atten, 1.5f, 0);
    L = &s.lights[5]; /* composed, EQ 11 */
    assert_int_equal(L->beam, PHONG_BEAM_SPOT | PHONG_BEAM_CONE);
    assert_int_equal(L->attenuation, PHONG_ATTEN_QUADRATIC);
    assert_close(L->c1, 1, 0);
    assert_close(L->c2, 0.2f, 0);
    assert_close(L->c3, 0.1f, 0);
    assert_close(L->spot_exponent, 20, 0);
    assert_int_equal(phong_lighting_validate(&s.lighting, &s.objects[0].material), PHONG_OK);

    assert_int_equal(s.object_count, 6);
    /* sphere: copper preset, T(1,2,3) S(2), default shading resolved */
    assert_int_equal(s.objects[0].shape, PHONG_SCENE_SPHERE);
    assert_material_equal(&s.objects[0].material, phong_material_copper());
    assert_int_equal(s.objects[0].mesh.triangle_count, 2 * 8 * 3);
    assert_int_equal(s.objects[0].shading, PHONG_SHADING_GOURAUD);
    assert_int_equal(s.objects[0].line, 22);
    assert_vec3_close(phong_mat4_point(s.objects[0].model, phong_v3(1, 0, 0)), 3, 2, 3, 1e-6f);
    assert_null(s.objects[0].path);
    /* plastic, own shading */
    assert_material_equal(&s.objects[1].material, phong_material_plastic());
    assert_int_equal(s.objects[1].shading, PHONG_SHADING_FLAT);
    assert_int_equal(s.objects[1].mesh.triangle_count, 2 * 6 * 2);
    /* cube: pottery, model = R(90 about z) * S(1,2,3) */
    assert_int_equal(s.objects[2].shape, PHONG_SCENE_CUBE);
    assert_material_equal(&s.objects[2].material, phong_material_pottery());
    assert_int_equal(s.objects[2].mesh.triangle_count, 12);
    assert_vec3_close(phong_mat4_point(s.objects[2].model, phong_v3(1, 1, 1)), -2, 1, 3, 1e-5f);
    /* plane with the custom material */
    assert_int_equal(s.objects[3].shape, PHONG_SCENE_PLANE);
    assert_int_equal(s.objects[3].mesh.triangle_count, 2 * 2 * 3);
    assert_vec3_close(s.objects[3].material.cd, 0.1f, 0.5f, 0.3f, 0);
    assert_vec3_close(s.objects[3].material.cs, 0.8f, 1, 0.9f, 0);
    assert_close(s.objects[3].material.m, 100, 0);
    assert_close(s.objects[3].material.ka, 0.3f, 0);
    assert_close(s.objects[3].material.kd, 0.7f, 0);
    assert_close(s.objects[3].material.ks, 0.6f, 0);
    assert_int_equal(s.objects[3].shading, PHONG_SHADING_PHONG);
    /* torus: red = plastic with cd changed, then m overridden on the object */
    assert_int_equal(s.objects[4].shape, PHONG_SCENE_TORUS);
    assert_true(s.objects[4].mesh.triangle_count > 0);
    assert_vec3_close(s.objects[4].material.cd, 0.9f, 0.1f, 0.1f, 0);
    assert_vec3_close(s.objects[4].material.cs, 1, 1, 1, 0);
    assert_close(s.objects[4].material.m, 7, 0);
    /* mesh: not loaded (no loader), path joined */
    assert_int_equal(s.objects[5].shape, PHONG_SCENE_MESH);
    assert_string_equal(s.objects[5].path, "scenes/sub/thing.obj");
    assert_int_equal(s.objects[5].mesh.triangle_count, 0);
    assert_close(s.objects[5].material.kd, 0.5f, 0);
    assert_close(s.objects[5].material.m, 100, 0);
    phong_scene_free(&s);
    assert_null(s.objects);
}

static void test_scene_defaults_and_ortho(void **state) {
    phong_scene s;
    phong_scene_error e;
    (void)state;
    assert_int_equal(parse_scene("", &s, &e), PHONG_OK);
    assert_int_equal(s.width, 640);
    assert_int_equal(s.height, 480);
    assert_vec3_close(s.background, 0, 0, 0, 0);
    assert_close(s.background_alpha, 1.0f, 0); /* opaque */
    assert_int_equal(s.srgb, 1);               /* 8-bit output sRGB-encoded */
    assert_int_equal(s.render.shading, PHONG_SHADING_PHONG);
    assert_int_equal(s.render.cull, PHONG_CULL_NONE);
    assert_int_equal(s.light_count, 0);
    assert_int_equal(s.object_count, 0);
    assert_vec3_close(s.eye, 0, 0, 5, 0);
    phong_scene_free(&s);

    assert_int_equal(parse_scene("size 200 100\ncamera ortho 4 near 1 far 9\ncube\n", &s, &e),
                     PHONG_OK);
    assert_int_equal(s.orthographic, 1);
    assert_mat4_equal(s.render.projection, phong_mat4_ortho(-4, 4, -2, 2, 1, 9), 0);
    assert_material_equal(&s.objects[0].material,
                          phong_material_make(phong_v3(0.8f, 0.8f, 0.8f), phong_v3(1, 1, 1), 20));
    phong_scene_free(&s);
}

static void test_scene_errors(void **state) {
    (void)state;
    expect_scene_error("size 10 10\n\n# c\nfrobnicate 1 2\n", 4, "unknown keyword 'frobnicate'");
    expect_scene_error("size 10 10\nlight point pos 0 2 2 intensity\n", 2,
                       "expected a number after 'intensity'");
    expect_scene_error("light point pos 0 2 2 intensity bright\n", 1,
                       "expected a number after 'intensity', got 'bright'");
    expect_scene_error("\n\nlight point pos 0 2\n", 3, "expected 3 numbers after 'pos'");
    expect_scene_error("light point pos 0 2 2 glow 3\n", 1, "unknown option 'glow' for 'light'");
    expect_scene_error("light lamp pos 0 0 0\n", 1, "expected directional or point after 'light'");
    expect_scene_error("light point color 1 1 1\n", 1, "needs 'pos X Y Z'");
    expect_scene_error("light directional\n", 1, "needs 'dir X Y Z'");
    expect_scene_error("light directional dir 0 0 0\n", 1, "nonzero");
    expect_scene_error("light directional dir 0 1 0 spot 2\n", 1, "'spot' needs a point light");
    expect_scene_error("light point pos 0 1 0 spot 2\n", 1, "needs 'axis X Y Z'");
    expect_scene_error("light point pos 0 1 0 axis 0 -1 0 cone 200\n", 1, "'cone' must be in");
    expect_scene_error("light point pos 0 1 0 atten 1 atten_quadratic 1 0 0\n", 1,
                       "exclude each other");
    expect_scene_error("light point pos 0 1 0 intensity -1\n", 1, "'intensity' must be >= 0");
    expect_scene_error("light point pos 0 1 0 color 1 -1 1\n", 1, "'color' needs 3 numbers >= 0");
    expect_scene_error("light point pos 0 1 1e7\n", 1, "out of range");
    expect_scene_error("ambient 0 nan 0\n", 1, "expected a number after 'ambient'");
    expect_scene_error("size 0 10\n", 1, "'size' must be in 1..16384");
    expect_scene_error("size 10 10 10\n", 1, "unexpected '10' after 'size'");
    expect_scene_error("shading smooth\n", 1, "expected flat, gouraud or phong after 'shading'");
    expect_scene_error("srgb yes\n", 1, "expected on or off after 'srgb'");
    expect_scene_error("background 0 0 0 -0.5\n", 1, "the alpha of 'background' must be in [0, 1]");
    expect_scene_error("background 0 0 0 1 2\n", 1, "unexpected '2' after 'background'");
    expect_scene_error("cube\nsphere material gold\n", 2, "unknown material 'gold'");
    /* what is known, and the nearest word to a misspelt one */
    expect_scene_error("material jade cd 0 1 0\ncube material gold\n", 2,
                       "unknown material 'gold' (known: default, copper, plastic, pottery, jade)");
    expect_scene_error("camera eye 0 0 3 fov 40\n", 1,
                       "unknown option 'fov' for 'camera' (did you mean 'fovy'?)");
    expect_scene_error("light point pos 0 2 2 intensty 1\n", 1,
                       "unknown option 'intensty' for 'light' (did you mean 'intensity'?)");
    expect_scene_error("sphere segmnets 8\n", 1,
                       "unknown option 'segmnets' for 'sphere' (did you mean 'segments'?)");
    expect_scene_error("sphere xyzzy 8\n", 1, "unknown option 'xyzzy' for 'sphere' (sphere takes:");
    expect_scene_error("shpere\n", 1, "unknown keyword 'shpere' (did you mean 'sphere'?)");
    expect_scene_error("sphere segments 2\n", 1, "'segments' must be in 3..4096");
    expect_scene_error("cube segments 8\n", 1, "unknown option 'segments' for 'cube'");
    expect_scene_error("cube scale 0\n", 1, "'scale' factors must be nonzero");
    expect_scene_error("cube scale 1 2\n", 1, "expected a number after 'scale'");
    expect_scene_error("cube rotate 30 0 0 0\n", 1, "nonzero axis");
    expect_scene_error("mesh\n", 1, "expected a file name after 'mesh'");
    expect_scene_error("material\n", 1, "expected a name after 'material'");
    expect_scene_error("material x from nothing\n", 1, "unknown material 'nothing'");
    expect_scene_error("material x cd 1 1\n", 1, "expected 3 numbers after 'cd'");
    expect_scene_error("camera fovy 180\n", 1, "'fovy' must be between 0 and 180");
    expect_scene_error("cube\ncamera eye 0 0 0\n\n", 2, "camera eye and center coincide");
    expect_scene_error("camera eye 0 5 0\ncube\n", 1, "camera up is parallel");
    expect_scene_error("camera near 2 far 1\n", 1, "must exceed near");
}

/* samples N: the sample counts the rasterizer offers (1, 4, 8, 16), default
 * 1 (no multisampling); a setting like the others, so a repeat is allowed
 * and the last one wins. Every other value is an error at its line. */
static void test_scene_samples(void **state) {
    static const int valid[4] = {1, 4, 8, 16};
    phong_scene s;
    phong_scene_error e;
    char text[64];
    int i;
    (void)state;
    assert_int_equal(parse_scene("cube\n", &s, &e), PHONG_OK);
    assert_int_equal(s.samples, 1);
    phong_scene_free(&s);
    for (i = 0; i < 4; i++) {
        snprintf(text, sizeof text, "size 8 8\nsamples %d\ncube\n", valid[i]);
        if (parse_scene(text, &s, &e) != PHONG_OK)
            fail_msg("samples %d: %s:%d: %s", valid[i], e.file, e.line, e.message);
        assert_int_equal(s.samples, valid[i]);
        phong_scene_free(&s);
    }
    assert_int_equal(parse_scene("samples 4\ncube\nsamples 16 # last wins\n", &s, &e), PHONG_OK);
    assert_int_equal(s.samples, 16);
    phong_scene_free(&s);

    expect_scene_error("cube\nsamples 0\n", 2, "'samples' must be 1, 4, 8 or 16, got '0'");
    expect_scene_error("samples 2\n", 1, "'samples' must be 1, 4, 8 or 16, got '2'");
    expect_scene_error("\n\nsamples 3\n", 3, "'samples' must be 1, 4, 8 or 16, got '3'");
    expect_scene_error("samples 32\n", 1, "'samples' must be 1, 4, 8 or 16, got '32'");
    expect_scene_error("samples -4\n", 1, "'samples' must be 1, 4, 8 or 16, got '-4'");
    expect_scene_error("samples 99999999999\n", 1, "got '99999999999'");
    expect_scene_error("samples 4x\n", 1, "expected an integer after 'samples', got '4x'");
    expect_scene_error("samples 4.0\n", 1, "expected an integer after 'samples', got '4.0'");
    expect_scene_error("size 8 8\nsamples\n", 2, "expected an integer after 'samples'");
    expect_scene_error("samples # none\n", 1, "expected an integer after 'samples'");
    expect_scene_error("samples 4 4\n", 1, "unexpected '4' after 'samples'");
    expect_scene_error("samples 4 16\n", 1, "unexpected '16' after 'samples'");
}

static int g_loader_calls;

static phong_error fake_loader(void *user, const char *path, phong_mesh *mesh,
                               phong_scene_error *err) {
    g_loader_calls++;
    assert_ptr_equal(user, &g_loader_calls);
    if (strstr(path, "bad-inside")) {
        snprintf(err->file, sizeof err->file, "%s", path);
        err->line = 3;
        snprintf(err->message, sizeof err->message, "expected 3 numbers after 'v'");
        return PHONG_ERROR_FORMAT;
    }
    if (strstr(path, "missing")) {
        snprintf(err->message, sizeof err->message, "cannot open the file");
        return PHONG_ERROR_IO;
    }
    assert_string_equal(path, "base/dir/m.obj");
    {
        static const char tri[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        return phong_obj_parse(tri, sizeof tri - 1, mesh, NULL);
    }
}

static void test_scene_mesh_loader(void **state) {
    phong_scene s;
    phong_scene_error e;
    phong_scene_options opt;
    (void)state;
    memset(&opt, 0, sizeof opt);
    opt.base_dir = "base/dir";
    opt.load_mesh = fake_loader;
    opt.user = &g_loader_calls;
    g_loader_calls = 0;
    assert_int_equal(parse_scene_opt("mesh m.obj pos 1 0 0\n", &opt, &s, &e), PHONG_OK);
    assert_int_equal(g_loader_calls, 1);
    assert_int_equal(s.object_count, 1);
    assert_int_equal(s.objects[0].mesh.triangle_count, 1);
    phong_scene_free(&s);

    /* an error inside the mesh file names that file and line */
    assert_int_equal(parse_scene_opt("cube\nmesh bad-inside.obj\n", &opt, &s, &e),
                     PHONG_ERROR_FORMAT);
    assert_string_equal(e.file, "base/dir/bad-inside.obj");
    assert_int_equal(e.line, 3);
    assert_contains(e.message, "expected 3 numbers after 'v'");
    assert_null(s.objects);

    /* an error about the file as a whole is reported at the scene line, with
     * the path the mesh was looked for at */
    assert_int_equal(parse_scene_opt("cube\n\nmesh missing.obj\n", &opt, &s, &e), PHONG_ERROR_IO);
    assert_string_equal(e.file, "t.scene");
    assert_int_equal(e.line, 3);
    assert_contains(e.message,
                    "mesh 'missing.obj' (at 'base/dir/missing.obj'): cannot open the file");
    /* written as the path itself: named once */
    opt.base_dir = NULL;
    assert_int_equal(parse_scene_opt("mesh missing.obj\n", &opt, &s, &e), PHONG_ERROR_IO);
    assert_contains(e.message, "mesh 'missing.obj': cannot open the file");
}

static void test_scene_vertex_budget(void **state) {
    phong_scene s;
    phong_scene_error e;
    phong_scene_options opt;
    (void)state;
    memset(&opt, 0, sizeof opt);
    opt.max_vertices = 100;
    assert_int_equal(parse_scene_opt("cube\ncube\ncube\ncube\n", &opt, &s, &e), PHONG_OK);
    phong_scene_free(&s);
    assert_int_equal(parse_scene_opt("cube\ncube\ncube\ncube\ncube\n", &opt, &s, &e),
                     PHONG_ERROR_BAD_SIZE);
    assert_int_equal(e.line, 5);
    assert_int_equal(parse_scene_opt("sphere segments 4096 rings 4096\n", NULL, &s, &e),
                     PHONG_ERROR_BAD_SIZE);
    assert_contains(e.message, "more than");
}

static void load_shipped(const char *name, int min_lights, int min_objects) {
    char path[1024];
    phong_scene s;
    phong_scene_error e;
    phong_error r;
    int i;
    snprintf(path, sizeof path, "%s%s", SCENES_DIR, name);
    r = phong_scene_load(path, &s, &e);
    if (r != PHONG_OK)
        fail_msg("%s:%d: %s", e.file, e.line, e.message);
    assert_true(s.light_count >= min_lights);
    assert_true(s.object_count >= min_objects);
    for (i = 0; i < s.object_count; i++) {
        assert_true(s.objects[i].mesh.triangle_count > 0);
        assert_int_equal(phong_lighting_validate(&s.lighting, &s.objects[i].material), PHONG_OK);
    }
    phong_scene_free(&s);
}

static void test_scene_shipped(void **state) {
    (void)state;
    load_shipped("lights.scene", 6, 4);
    load_shipped("materials.scene", 2, 8);
    load_shipped("meshes.scene", 2, 6);
    load_shipped("cornell_box.scene", 1, 5);
}

/* n bytes of data (NUL bytes too) as the file at path. */
static void write_bytes(const char *path, const char *data, size_t n) {
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(data, 1, n, f), n);
    assert_int_equal(fclose(f), 0);
}

static void write_file(const char *path, const char *text) {
    write_bytes(path, text, strlen(text));
}

static void test_scene_load_files(void **state) {
    phong_scene s;
    phong_scene_error e;
    (void)state;
    /* the test runs in the build directory: scratch files go there */
    write_file("test_parsers_tmp.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 9\n");
    write_file("test_parsers_tmp.scene", "size 8 8\nmesh test_parsers_tmp.obj\n");
    assert_int_equal(phong_scene_load("test_parsers_tmp.scene", &s, &e), PHONG_ERROR_BAD_INDEX);
    assert_string_equal(e.file, "test_parsers_tmp.obj");
    assert_int_equal(e.line, 5);
    assert_contains(e.message, "index 9 out of range (3 vertices)");

    write_file("test_parsers_tmp.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    assert_int_equal(phong_scene_load("test_parsers_tmp.scene", &s, &e), PHONG_OK);
    assert_int_equal(s.objects[0].mesh.triangle_count, 1);
    assert_string_equal(s.objects[0].path, "test_parsers_tmp.obj");
    phong_scene_free(&s);

    write_file("test_parsers_tmp.scene", "size 8 8\ncube\nlight point pos 1 1\n");
    assert_int_equal(phong_scene_load("test_parsers_tmp.scene", &s, &e), PHONG_ERROR_FORMAT);
    assert_string_equal(e.file, "test_parsers_tmp.scene");
    assert_int_equal(e.line, 3);
    assert_contains(e.message, "expected 3 numbers after 'pos'");
    remove("test_parsers_tmp.scene");
    remove("test_parsers_tmp.obj");

    assert_int_equal(phong_scene_load("no-such-file.scene", &s, &e), PHONG_ERROR_IO);
    assert_string_equal(e.file, "no-such-file.scene");
}

static void test_scene_robust(void **state) {
    static const char junk[] = "0123456789 -.e#\nabcdefghijklmnopqrstuvwxyz_\t\r\0";
    size_t n = sizeof complete_scene - 1, i;
    unsigned seed = 777u;
    int k;
    (void)state;
    for (i = 0; i <= n; i += 3) {
        char *copy = (char *)malloc(i ? i : 1);
        phong_scene s;
        phong_scene_error e;
        assert_non_null(copy);
        memcpy(copy, complete_scene, i);
        if (phong_scene_parse(copy, i, NULL, NULL, &s, &e) == PHONG_OK)
            phong_scene_free(&s);
        else
            assert_true(e.message[0] != '\0');
        free(copy);
    }
    for (k = 0; k < 1500; k++) {
        char *copy = (char *)malloc(n);
        phong_scene s;
        phong_scene_error e;
        int j, edits;
        assert_non_null(copy);
        memcpy(copy, complete_scene, n);
        seed = seed * 1103515245u + 12345u;
        edits = 1 + (int)((seed >> 16) % 4);
        for (j = 0; j < edits; j++) {
            seed = seed * 1103515245u + 12345u;
            copy[(seed >> 8) % n] = junk[(seed >> 20) % (sizeof junk - 1)];
        }
        if (phong_scene_parse(copy, n, "m.scene", NULL, &s, &e) == PHONG_OK)
            phong_scene_free(&s);
        else
            assert_string_equal(e.file, "m.scene");
        free(copy);
    }
}

/* ---- limits and odd input of the file readers --------------------------------- */

/* A file of n bytes of 'x' (n may be large; written in blocks). */
static void write_sized(const char *path, size_t n) {
    static char block[65536];
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    memset(block, 'x', sizeof block);
    while (n > 0) {
        size_t k = n < sizeof block ? n : sizeof block;
        assert_int_equal(fwrite(block, 1, k, f), k);
        n -= k;
    }
    assert_int_equal(fclose(f), 0);
}

static phong_error read_limited(const char *path, size_t max, size_t *len) {
    char *text = NULL, msg[128];
    phong_error r = phong_read_text(path, max, &text, len, msg, sizeof msg);
    if (r == PHONG_OK)
        assert_non_null(text);
    else
        assert_null(text);
    phong_free(text);
    return r;
}

/* max_bytes is exact: a file of exactly max_bytes is read, one byte more is
 * PHONG_ERROR_BAD_SIZE, at every size around the reader's 64 KiB blocks;
 * the cases of the report (max 1 and a 60,000-byte file, max 100,000 and
 * 131,000 bytes) are refused; /dev/zero stops at the limit. */
static void test_read_file_limit_exact(void **state) {
    static const size_t sizes[] = {0, 1, 2, 999, 65535, 65536, 65537, 131072, 131073};
    const char *path = "test_parsers_sized.bin";
    size_t i, len = 0;
    FILE *z;
    (void)state;
    for (i = 0; i < sizeof sizes / sizeof sizes[0]; i++) {
        size_t n = sizes[i];
        write_sized(path, n);
        assert_int_equal(read_limited(path, n, &len), PHONG_OK);
        assert_int_equal(len, n);
        assert_int_equal(read_limited(path, n + 1, &len), PHONG_OK);
        assert_int_equal(len, n);
        if (n > 0)
            assert_int_equal(read_limited(path, n - 1, &len), PHONG_ERROR_BAD_SIZE);
    }
    write_sized(path, 60000);
    assert_int_equal(read_limited(path, 1, &len), PHONG_ERROR_BAD_SIZE);
    write_sized(path, 131000);
    assert_int_equal(read_limited(path, 100000, &len), PHONG_ERROR_BAD_SIZE);
    remove(path);
    z = fopen("/dev/zero", "rb");
    if (z) { /* endless, and NUL bytes: refused at the first block */
        fclose(z);
        assert_int_equal(read_limited("/dev/zero", 100000, &len), PHONG_ERROR_FORMAT);
        assert_int_equal(read_limited("/dev/zero", 0, &len), PHONG_ERROR_FORMAT);
        assert_int_equal(read_limited("/dev/zero", (size_t)1 << 30, &len), PHONG_ERROR_FORMAT);
    }
}

/* A NUL byte is no text: the OBJ reader and the scene reader refuse it at
 * once, its line in the error's line as every other line (not 0 with the
 * line in the message), wherever it lies in the file; phong_read_text, which
 * has no line to fill, names it in its message. */
static void test_read_file_nul_byte(void **state) {
    static const char obj[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\0 3\n";
    static const char scn[] = "size 8 8\ncube\n\0\n";
    const char *po = "test_parsers_nul.obj", *ps = "test_parsers_nul.scene";
    phong_mesh m;
    phong_obj_error oe;
    phong_scene s;
    phong_scene_error se;
    char *text, msg[128];
    size_t len;
    (void)state;
    write_bytes(po, obj, sizeof obj - 1);
    assert_int_equal(phong_obj_load(po, &m, &oe), PHONG_ERROR_FORMAT);
    assert_int_equal(oe.line, 4);
    assert_string_equal(oe.message, "a NUL byte: not a text file");
    assert_int_equal(phong_read_text(po, 1000, &text, &len, msg, sizeof msg), PHONG_ERROR_FORMAT);
    assert_null(text);
    assert_string_equal(msg, "line 4: a NUL byte: not a text file");
    write_bytes(ps, scn, sizeof scn - 1);
    assert_int_not_equal(phong_scene_load(ps, &s, &se), PHONG_OK);
    assert_int_equal(se.line, 3);
    assert_string_equal(se.message, "a NUL byte: not a text file");
    remove(po);
    remove(ps);
}

/* A scene of exactly PHONG_SCENE_MAX_FILE bytes loads; one byte more does not. */
static void test_scene_file_of_max_size(void **state) {
    static const char head[] = "size 8 8\ncube\n#";
    const char *path = "test_parsers_max.scene";
    size_t n = PHONG_SCENE_MAX_FILE;
    phong_scene s;
    phong_scene_error e;
    FILE *f;
    (void)state;
    write_sized(path, n); /* exactly n bytes: the head, then a comment of 'x' */
    f = fopen(path, "r+b");
    assert_non_null(f);
    assert_int_equal(fwrite(head, 1, sizeof head - 1, f), sizeof head - 1);
    assert_int_equal(fclose(f), 0);
    assert_int_equal(phong_scene_load(path, &s, &e), PHONG_OK);
    assert_int_equal(s.object_count, 1);
    phong_scene_free(&s);
    f = fopen(path, "ab");
    assert_non_null(f);
    assert_int_equal(fputc('x', f), 'x');
    assert_int_equal(fclose(f), 0);
    assert_int_equal(phong_scene_load(path, &s, &e), PHONG_ERROR_BAD_SIZE);
    assert_contains(e.message, "larger than");
    remove(path);
}

/* Numbers of 80 and more characters are read exactly: 100 digits of
 * 0.111... are the float nearest 1/9 (1.0f / 9.0f, a correctly rounded
 * division; the digits differ from 1/9 by 1e-101), 100 zeros then 1 is 1,
 * and 1 followed by 99 zeros, e-99, is 1. */
static void test_long_numbers(void **state) {
    char ones[128], zeros[128], big[128], obj[512], sc[1024];
    phong_mesh m;
    phong_obj_error e;
    phong_scene s;
    phong_scene_error se;
    (void)state;
    strcpy(ones, "0.");
    memset(ones + 2, '1', 100);
    ones[102] = '\0';
    memset(zeros, '0', 100);
    strcpy(zeros + 100, "1");
    big[0] = '1';
    memset(big + 1, '0', 99);
    strcpy(big + 100, "e-99");
    snprintf(obj, sizeof obj, "v %s %s %s\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", ones, zeros, big);
    assert_int_equal(parse_obj(obj, &m, &e), PHONG_OK);
    assert_true(m.positions[0].x == 1.0f / 9.0f);
    assert_true(m.positions[0].y == 1.0f);
    assert_true(m.positions[0].z == 1.0f);
    phong_mesh_free(&m);
    snprintf(sc, sizeof sc, "ambient %s %s %s\nlight directional dir 0 0 1 intensity %s\n", ones,
             zeros, big, zeros);
    assert_int_equal(parse_scene(sc, &s, &se), PHONG_OK);
    assert_true(s.lighting.ambient.x == 1.0f / 9.0f);
    assert_true(s.lighting.ambient.y == 1.0f && s.lighting.ambient.z == 1.0f);
    assert_true(s.lights[0].intensity == 1.0f);
    phong_scene_free(&s);
}

/* Out-of-range values are reported as written, not as the float they round to. */
static void test_errors_show_value_as_written(void **state) {
    (void)state;
    expect_scene_error("light point pos 0 0 0 axis 0 0 -1 cone 180.0001\n", 1,
                       "'cone' must be in [0, 180] degrees, got 180.0001");
    expect_scene_error("camera fovy 180.00001\n", 1, "got 180.00001");
    expect_scene_error("camera near 1e-50\n", 1, "'near' must be > 0, got 1e-50");
    expect_scene_error("light directional dir 0 0 1 intensity -0.0000001234567\n", 1,
                       "'intensity' must be >= 0, got -0.0000001234567");
}

/* A NUL byte in a mesh file name would cut the name short: it is refused at
 * its line, before any file is opened. */
static void test_scene_nul_in_mesh_name(void **state) {
    static const char text[] = "cube\nmesh a\0b.obj\n";
    phong_scene s;
    phong_scene_error e;
    phong_scene_options opt;
    (void)state;
    memset(&opt, 0, sizeof opt);
    opt.load_mesh = fake_loader;
    opt.user = &g_loader_calls;
    g_loader_calls = 0;
    assert_int_equal(phong_scene_parse(text, sizeof text - 1, "t.scene", &opt, &s, &e),
                     PHONG_ERROR_FORMAT);
    assert_int_equal(g_loader_calls, 0);
    assert_string_equal(e.file, "t.scene");
    assert_int_equal(e.line, 2);
    assert_contains(e.message, "mesh file name 'a?b.obj' contains a NUL byte");
}

/* A UTF-8 byte order mark at the start is skipped: the OBJ keeps its first
 * vertex (it was dropped, so the face's index 3 was out of range) and the
 * scene's first keyword is read. Elsewhere the bytes are still an error. */
static void test_utf8_bom_skipped(void **state) {
    phong_mesh m;
    phong_obj_error e;
    phong_scene s;
    phong_scene_error se;
    (void)state;
    assert_int_equal(parse_obj("\xEF\xBB\xBFv 5 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", &m, &e),
                     PHONG_OK);
    assert_int_equal(m.vertex_count, 3);
    assert_true(m.positions[0].x == 5.0f);
    phong_mesh_free(&m);
    assert_int_equal(parse_scene("\xEF\xBB\xBFsize 8 4\ncube\n", &s, &se), PHONG_OK);
    assert_int_equal(s.width, 8);
    assert_int_equal(s.height, 4);
    phong_scene_free(&s);
    assert_int_equal(parse_scene("size 8 4\n\xEF\xBB\xBF cube\n", &s, &se), PHONG_ERROR_FORMAT);
    assert_int_equal(se.line, 2);
}

/* 1024 materials of the scene's own are accepted besides the 4 predefined
 * ones (redefining a predefined one adds none); the 1025th is refused. */
static void test_scene_material_limit(void **state) {
    size_t cap = (PHONG_SCENE_MAX_MATERIALS + 2) * 32, n = 0;
    char *text = (char *)malloc(cap);
    phong_scene s;
    phong_scene_error e;
    int i;
    (void)state;
    assert_non_null(text);
    n += (size_t)snprintf(text + n, cap - n, "material copper m 3\n");
    for (i = 0; i < PHONG_SCENE_MAX_MATERIALS; i++)
        n += (size_t)snprintf(text + n, cap - n, "material m%d m %d\n", i, i);
    assert_int_equal(phong_scene_parse(text, n, "t.scene", NULL, &s, &e), PHONG_OK);
    phong_scene_free(&s);
    n += (size_t)snprintf(text + n, cap - n, "material one_more\n");
    assert_int_equal(phong_scene_parse(text, n, "t.scene", NULL, &s, &e), PHONG_ERROR_BAD_SIZE);
    assert_int_equal(e.line, PHONG_SCENE_MAX_MATERIALS + 2);
    assert_contains(e.message, "more than 1024 materials");
    free(text);
}

static char g_long_name[5001];

static phong_error long_name_loader(void *user, const char *path, phong_mesh *mesh,
                                    phong_scene_error *err) {
    (void)user;
    (void)path;
    (void)mesh;
    memcpy(err->file, g_long_name, sizeof g_long_name);
    err->line = 2;
    snprintf(err->message, sizeof err->message, "bad");
    return PHONG_ERROR_FORMAT;
}

/* Error file names are kept whole well past 255 characters: a 1000-character
 * scene name, a 5000-character name from a loader, and a real OBJ file at a
 * 620-character path ("./" 300 times, then its name). */
static void test_error_file_names_not_cut(void **state) {
    static const char tri_bad[] = "v 0 0 0\nv 1 0\n";
    char name[1001], obj[700], scene[800];
    phong_scene s;
    phong_scene_error e;
    phong_scene_options opt;
    int i;
    (void)state;
    memset(name, 'n', 1000);
    name[1000] = '\0';
    assert_int_equal(phong_scene_parse("bogus\n", 6, name, NULL, &s, &e), PHONG_ERROR_FORMAT);
    assert_string_equal(e.file, name);

    memset(g_long_name, 'f', 5000);
    g_long_name[5000] = '\0';
    memset(&opt, 0, sizeof opt);
    opt.load_mesh = long_name_loader;
    assert_int_equal(parse_scene_opt("mesh x.obj\n", &opt, &s, &e), PHONG_ERROR_FORMAT);
    assert_string_equal(e.file, g_long_name);

    obj[0] = '\0';
    for (i = 0; i < 300; i++)
        strcat(obj, "./");
    strcat(obj, "test_parsers_long.obj");
    write_file("test_parsers_long.obj", tri_bad);
    snprintf(scene, sizeof scene, "size 8 8\nmesh %s\n", obj);
    write_file("test_parsers_long.scene", scene);
    assert_int_equal(phong_scene_load("test_parsers_long.scene", &s, &e), PHONG_ERROR_FORMAT);
    assert_string_equal(e.file, obj);
    assert_int_equal(e.line, 2);
    remove("test_parsers_long.obj");
    remove("test_parsers_long.scene");
}

static int g_count_calls;

static phong_error counting_loader(void *user, const char *path, phong_mesh *mesh,
                                   phong_scene_error *err) {
    static const char tri[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    (void)user;
    (void)path;
    (void)err;
    g_count_calls++;
    return phong_obj_parse(tri, sizeof tri - 1, mesh, NULL);
}

/* Each mesh file is loaded once per scene: objects naming the same path
 * share its mesh (and phong_scene_free frees it once: the sanitizers would
 * see a double free), other paths are loaded on their own. */
static void test_scene_mesh_loaded_once(void **state) {
    phong_scene s;
    phong_scene_error e;
    phong_scene_options opt;
    (void)state;
    memset(&opt, 0, sizeof opt);
    opt.load_mesh = counting_loader;
    g_count_calls = 0;
    assert_int_equal(parse_scene_opt("mesh a.obj\nmesh b.obj pos 1 0 0\nmesh a.obj pos 2 0 0\n"
                                     "cube\nmesh a.obj material copper\n",
                                     &opt, &s, &e),
                     PHONG_OK);
    assert_int_equal(g_count_calls, 2);
    assert_int_equal(s.object_count, 5);
    assert_ptr_equal(s.objects[2].mesh.positions, s.objects[0].mesh.positions);
    assert_ptr_equal(s.objects[4].mesh.indices, s.objects[0].mesh.indices);
    assert_ptr_not_equal(s.objects[1].mesh.positions, s.objects[0].mesh.positions);
    assert_int_equal(s.objects[0].shares_mesh, 0);
    assert_int_equal(s.objects[2].shares_mesh, 1);
    assert_int_equal(s.objects[4].mesh.triangle_count, 1);
    assert_material_equal(&s.objects[4].material, phong_material_copper());
    phong_scene_free(&s);
    /* a failing later line frees the shared mesh once too */
    assert_int_equal(parse_scene_opt("mesh a.obj\nmesh a.obj\nbogus\n", &opt, &s, &e),
                     PHONG_ERROR_FORMAT);
}

/* Distinct (v, vn) pairs made to collide, as an attacker would aim them at
 * a fixed hash of the pairs (multiply, xor, shift, the table a power of
 * two >= 2 x corners): every pair lands in a window of 1/16 of the
 * corners, one cluster for linear probing, so that a loader with that hash
 * would take time quadratic in the file (4.8 MB: 4 s). The loader must
 * take about the time of a plain file of as many corners, and give each
 * corner its own v and vn. */
static unsigned old_slot(unsigned cv, unsigned cn, unsigned mask) {
    unsigned long long h = ((unsigned long long)cv * 0x9E3779B97F4A7C15ull) ^
                           ((unsigned long long)cn * 0xC2B2AE3D27D4EB4Full);
    h ^= h >> 29;
    return (unsigned)(h & mask);
}

static char *pairs_file(int crafted, int tris, size_t *len, unsigned *want) {
    const unsigned side = 2048, n = 3u * (unsigned)tris;
    unsigned tsize = 16, cv = 0, cn = 0, k = 0, c;
    size_t cap = 64u * n + 64u * side, used = 0;
    char *text = (char *)malloc(cap);
    assert_non_null(text);
    while (tsize < 2 * n)
        tsize *= 2;
    for (c = 0; c < side; c++)
        used += (size_t)sprintf(text + used, "v %u 0 0\nvn 0 %u 1\n", c, c + 1);
    while (k < n) {
        if (!crafted || old_slot(cv, cn, tsize - 1) < n / 16) {
            used += (size_t)sprintf(text + used, "%s%u//%u", k % 3 ? " " : "f ", cv + 1, cn + 1);
            want[2 * k] = cv;
            want[2 * k + 1] = cn;
            k++;
            if (k % 3 == 0)
                text[used++] = '\n';
        }
        if (++cn == side) {
            cn = 0;
            cv++;
            assert_true(cv < side);
        }
    }
    *len = used;
    return text;
}

static double parse_ms(const char *text, size_t len, phong_mesh *m) {
    clock_t t0 = clock();
    assert_int_equal(phong_obj_parse(text, len, m, NULL), PHONG_OK);
    return 1e3 * (double)(clock() - t0) / CLOCKS_PER_SEC;
}

static void test_obj_pairs_linear(void **state) {
    const int tris = 20000;
    size_t lc, lp;
    unsigned *want = (unsigned *)malloc(6u * (unsigned)tris * sizeof(unsigned)), *wp;
    char *crafted, *plain;
    phong_mesh mc, mp;
    double tc, tp;
    int i;
    (void)state;
    assert_non_null(want);
    wp = (unsigned *)malloc(6u * (unsigned)tris * sizeof(unsigned));
    assert_non_null(wp);
    crafted = pairs_file(1, tris, &lc, want);
    plain = pairs_file(0, tris, &lp, wp);
    tp = parse_ms(plain, lp, &mp);
    tc = parse_ms(crafted, lc, &mc);
    print_message("plain %.1f ms, crafted %.1f ms (%zu and %zu bytes)\n", tp, tc, lp, lc);
    assert_true(tc < 4.0 * tp + 20.0); /* quadratic: seconds */
    /* every pair distinct: one vertex a corner, numbered in corner order,
     * with its own v (x = v's number) and vn (y / z = vn's number + 1) */
    assert_int_equal(mc.vertex_count, 3 * tris);
    for (i = 0; i < 3 * tris; i++) {
        const phong_vec3 p = mc.positions[mc.indices[i]], nrm = mc.normals[mc.indices[i]];
        assert_int_equal(mc.indices[i], i);
        assert_true(p.x == (float)want[2 * i]);
        assert_true(fabsf(nrm.y / nrm.z - (float)(want[2 * i + 1] + 1)) < 1e-3f * nrm.y / nrm.z);
    }
    free(want);
    free(wp);
    phong_mesh_free(&mc);
    phong_mesh_free(&mp);
    free(crafted);
    free(plain);
}

/* camera fit: the eye from the objects' box through phong_camera_fit. A
 * unit cube seen down -Z at margin 0, fovy 45: its near corners (z = 1,
 * |x| = |y| = 1) bound the distance, 1 + 1 / tan(22.5 deg) = 3.4142136. */
static void test_scene_camera_fit(void **state) {
    phong_scene s;
    phong_scene_error e;
    (void)state;
    assert_int_equal(parse_scene("size 100 100\ncamera fit margin 0\ncube\n", &s, &e), PHONG_OK);
    assert_vec3_close(s.center, 0, 0, 0, 0);
    assert_vec3_close(s.eye, 0, 0, 1.0 + 1.0 / tan(22.5 * 3.14159265358979 / 180.0), 2e-6);
    assert_true(s.znear > 0.0f && s.znear < 2.4142f && s.zfar > 4.4142f);
    phong_scene_free(&s);
    /* yaw 90: from +X; the object's model matrix moves the box */
    assert_int_equal(
        parse_scene("size 100 100\ncamera fit yaw 90 margin 0\ncube pos 0 5 0\n", &s, &e),
        PHONG_OK);
    assert_vec3_close(s.center, 0, 5, 0, 0);
    assert_close(s.eye.x, 3.4142136, 2e-6);
    assert_close(s.eye.y, 5.0, 1e-6);
    assert_close(s.eye.z, 0.0, 1e-6);
    phong_scene_free(&s);
    expect_scene_error("camera fit eye 0 0 3\ncube\n", 1,
                       "camera fit works out eye, center, near and far");
    expect_scene_error("camera yaw 30\ncube\n", 1,
                       "'yaw', 'pitch' and 'margin' go with 'camera fit'");
    expect_scene_error("camera fit ortho 3\ncube\n", 1, "not ortho");
    expect_scene_error("camera fit\n", 1, "camera fit: no object to frame");
    expect_scene_error("camera fit pitch 90\ncube\n", 1, "'pitch' must be between -90 and 90");
    expect_scene_error("camera fit margin 1\ncube\n", 1, "'margin' must be in [0, 1)");
}

/* ---- OBJ models with MTL materials ------------------------------------------ */

/* Parses an OBJ and an MTL text, each from an exact-size copy (ASan catches
 * a read past either end); mtl NULL: none. */
static phong_error parse_model(const char *obj, const char *mtl, phong_obj_model *m,
                               phong_obj_error *e) {
    size_t no = strlen(obj), nm = mtl ? strlen(mtl) : 0;
    char *co = (char *)malloc(no ? no : 1), *cm = (char *)malloc(nm ? nm : 1);
    phong_error r;
    assert_non_null(co);
    assert_non_null(cm);
    memcpy(co, obj, no);
    memcpy(cm, mtl ? mtl : "", nm);
    r = phong_obj_parse_model(co, no, mtl ? cm : NULL, nm, m, e);
    free(co);
    free(cm);
    return r;
}

static void assert_vec3_is(phong_vec3 v, float x, float y, float z) {
    if (!(v.x == x && v.y == y && v.z == z))
        fail_msg("(%.9g, %.9g, %.9g), not (%.9g, %.9g, %.9g)", (double)v.x, (double)v.y,
                 (double)v.z, (double)x, (double)y, (double)z);
}

/* MTL's equation is Ka Ia + Kd Ij n.l + Ks Ij (r.v)^Ns; the course's is
 * ka Cd Ia + kd Cd Ij n.l + ks Cs Ij (r.v)^m. */
static void test_mtl_material_mapping(void **state) {
    phong_vec3 ka = phong_v3(0.25f, 0.5f, 0.75f), kd = phong_v3(0.5f, 0.25f, 0.125f),
               ks = phong_v3(0.5f, 0.5f, 0.5f), zero = phong_v3(0.0f, 0.0f, 0.0f);
    phong_material m = phong_material_from_mtl(kd, kd, ks, 12.0f, 2);
    phong_lighting env = phong_lighting_defaults();
    phong_light L = phong_light_directional(phong_v3(0.0f, 0.0f, 1.0f), phong_v3(1, 1, 1), 1.0f);
    phong_vec3 c;
    (void)state;
    assert_vec3_is(m.cd, 0.5f, 0.25f, 0.125f); /* Ka = Kd: ka Cd */
    assert_vec3_is(m.cs, 0.5f, 0.5f, 0.5f);
    assert_vec3_is(m.ca, 0.0f, 0.0f, 0.0f);
    assert_true(m.ka == 1.0f && m.kd == 1.0f && m.ks == 1.0f && m.m == 12.0f);
    m = phong_material_from_mtl(zero, kd, ks, 12.0f, 2); /* Ka 0: ka 0 */
    assert_true(m.ka == 0.0f && m.ca.x == 0.0f && m.ca.y == 0.0f && m.ca.z == 0.0f);
    m = phong_material_from_mtl(ka, kd, ks, 12.0f, 1); /* its own ambient colour; no highlight */
    assert_vec3_is(m.ca, 0.25f, 0.5f, 0.75f);
    assert_true(m.ka == 1.0f && m.kd == 1.0f && m.ks == 0.0f);
    m = phong_material_from_mtl(ka, kd, ks, 12.0f, 0); /* a constant Kd */
    assert_vec3_is(m.cd, 0.5f, 0.25f, 0.125f);
    assert_true(m.ka == 1.0f && m.kd == 0.0f && m.ks == 0.0f && m.ca.x == 0.0f);

    /* lit head-on (n.l = 1, r.v = 1) with Ia = 0.5 and Ij = 1:
     * Ka Ia + Kd + Ks = (0.125 + 0.5 + 0.5, 0.25 + 0.25 + 0.5, 0.375 + 0.125 + 0.5) */
    m = phong_material_from_mtl(ka, kd, ks, 12.0f, 2);
    env.ambient = phong_v3(0.5f, 0.5f, 0.5f);
    env.lights = &L;
    env.light_count = 1;
    env.eye = phong_v3(0.0f, 0.0f, 5.0f);
    c = phong_shade(&env, &m, phong_v3(0.0f, 0.0f, 0.0f), phong_v3(0.0f, 0.0f, 1.0f));
    assert_vec3_is(c, 1.125f, 1.0f, 1.0f);
    assert_int_equal(phong_lighting_validate(&env, &m), PHONG_OK);
    m.ca.y = -1.0f;
    assert_int_equal(phong_lighting_validate(&env, &m), PHONG_ERROR_BAD_MATERIAL);
}

static const char model_mtl[] = "# three materials, red twice\n"
                                "newmtl red\nKd 0.5 0 0\n"
                                "newmtl blue\nKd 0 0 1\nKs 0.5\nNs 20\n"
                                "newmtl green\nKa 0 0.25 0\nKd 0 0.5 0\nillum 1\n"
                                "newmtl red\nKd 1 0 0\n";

/* Six triangles: one before any usemtl, two red, an empty blue run, two
 * green (two usemtl green in a row: one group), one of an undefined name. */
static const char model_obj[] = "mtllib model.mtl\n"
                                "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 2 0 0\nv 2 1 0\n"
                                "f 1 2 3\n"
                                "usemtl red\nf 2 4 3\nf 2 5 4\n"
                                "usemtl blue\nusemtl green\nf 5 6 4\n"
                                "usemtl green\nf 1 2 4\n"
                                "usemtl nothere\nf 3 4 6\n";

static void test_obj_model_groups(void **state) {
    static const int first[] = {0, 1, 3, 5}, count[] = {1, 2, 2, 1}, mat[] = {-1, 3, 2, -1};
    phong_obj_model m;
    phong_obj_error e;
    int g, c;
    (void)state;
    assert_int_equal(parse_model(model_obj, model_mtl, &m, &e), PHONG_OK);
    assert_int_equal(m.material_count, 4);
    assert_string_equal(m.materials[3].name, "red");
    assert_vec3_is(m.materials[3].material.cd, 1.0f, 0.0f, 0.0f); /* the last definition */
    assert_vec3_is(m.materials[1].material.cs, 0.5f, 0.5f, 0.5f); /* Ks 0.5: r = g = b */
    assert_true(m.materials[1].material.m == 20.0f && m.materials[1].illum == 2);
    assert_true(m.materials[2].illum == 1 && m.materials[2].material.ks == 0.0f);
    assert_vec3_is(m.materials[2].material.ca, 0.0f, 0.25f, 0.0f);
    assert_int_equal(m.group_count, 4);
    assert_int_equal(m.mesh.triangle_count, 6);
    for (g = 0; g < 4; g++) {
        const phong_obj_group *G = &m.groups[g];
        assert_int_equal(G->first_triangle, first[g]);
        assert_int_equal(G->triangle_count, count[g]);
        assert_int_equal(G->material, mat[g]);
        assert_int_equal(G->mesh.triangle_count, count[g]);
        assert_int_equal(G->first_vertex,
                         g ? m.groups[g - 1].first_vertex + m.groups[g - 1].vertex_count : 0);
        /* the group's mesh is the model's triangles, its vertices a range of the model's */
        for (c = 0; c < 3 * G->triangle_count; c++) {
            unsigned local = G->mesh.indices[c], whole = m.mesh.indices[3 * G->first_triangle + c];
            assert_true(local < (unsigned)G->vertex_count);
            assert_int_equal(whole, local + (unsigned)G->first_vertex);
            assert_true(G->mesh.positions == m.mesh.positions + G->first_vertex);
        }
    }
    /* 3 + 4 + 5 + 3 vertices: those of two groups are in each */
    assert_int_equal(m.mesh.vertex_count, 15);
    assert_int_equal(m.groups[1].vertex_count, 4);
    assert_non_null(m.mesh.normals); /* made at load: the file has none */
    assert_int_equal(m.unsupported, 1);
    assert_string_equal(m.unsupported_list, "usemtl 'nothere' (not defined) x1");
    phong_obj_model_free(&m);
    assert_null(m.groups);
    phong_obj_model_free(NULL);
}

static void test_mtl_not_drawn_reported(void **state) {
    static const char mtl[] = "newmtl a\nKd 1 1 1\nmap_Kd a.png\nillum 5\nd 0.5\nTr 0.25\n"
                              "Ke 1 0 0\nKe 0 0 0\nNi 1.45\nTf 1 1 1\nPr 0.5\nmap_Kd b.png\n"
                              "Ka spectral a.rfl\nd 1\nTr 0\nbump n.png\n";
    phong_obj_model m;
    phong_obj_error e;
    (void)state;
    assert_int_equal(parse_model("v 0 0 0\n", mtl, &m, &e), PHONG_ERROR_FORMAT); /* no faces */
    assert_int_equal(parse_model("v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n", mtl, &m, &e),
                     PHONG_OK);
    assert_int_equal(m.materials[0].illum, 2); /* illum 5 drawn as 2 */
    assert_int_equal(m.unsupported, 9);
    assert_string_equal(m.unsupported_list,
                        "map_Kd x2, illum 5 (drawn as 2) x1, d < 1 (drawn opaque) x1, "
                        "Tr > 0 (drawn opaque) x1, Ke (emission) x1, Pr x1, Ka spectral x1, "
                        "bump x1");
    phong_obj_model_free(&m);
}

static void test_mtl_errors(void **state) {
    static const struct {
        const char *mtl, *message;
        phong_error code;
    } cases[] = {
        {"newmtl a\nKd 1 2\n", "MTL:2: expected 1 or 3 numbers after 'Kd', got 2",
         PHONG_ERROR_FORMAT},
        {"newmtl a\n\nKs 1 -1 1\n", "MTL:3: 'Ks' must be from 0 to 1e+06", PHONG_ERROR_FORMAT},
        {"newmtl a\nKa 0999999999999999993\n", "MTL:2: 'Ka' must be from 0 to 1e+06",
         PHONG_ERROR_FORMAT},
        {"Kd 1 1 1\n", "MTL:1: expected 'newmtl' before 'Kd'", PHONG_ERROR_FORMAT},
        {"newmtl a\nillum 11\n", "MTL:2: 'illum' must be from 0 to 10", PHONG_ERROR_FORMAT},
        {"newmtl a\nillum 1.5\n", "MTL:2: 'illum' must be a whole number", PHONG_ERROR_FORMAT},
        {"newmtl a\nd 2\n", "MTL:2: 'd' must be from 0 to 1", PHONG_ERROR_FORMAT},
        {"newmtl a\nNs x\n", "MTL:2: expected a number after 'Ns', got 'x'", PHONG_ERROR_FORMAT},
        {"newmtl a\nKd 1e39\n", "MTL:2: number '1e39' after 'Kd' is not a finite float",
         PHONG_ERROR_NON_FINITE},
        {"newmtl\n", "MTL:1: expected a material name after 'newmtl'", PHONG_ERROR_FORMAT},
        {"newmtl 0123456789012345678901234567890123456789012345678901234567890123\n",
         "MTL:1: material name longer than 63 bytes", PHONG_ERROR_FORMAT},
    };
    const char *obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n";
    phong_obj_model m;
    phong_obj_error e;
    size_t i;
    (void)state;
    for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        assert_int_equal(parse_model(obj, cases[i].mtl, &m, &e), cases[i].code);
        assert_int_equal(e.line, 0);
        assert_string_equal(e.message, cases[i].message);
        assert_null(m.groups); /* zeroed on failure */
    }
    /* a name of 63 bytes is one; so is one with spaces, as usemtl gives it */
    assert_int_equal(parse_model("v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl my red  \nf 1 2 3\n",
                                 "newmtl   my red\nKd 1 0 0\n", &m, &e),
                     PHONG_OK);
    assert_int_equal(m.groups[0].material, 0);
    phong_obj_model_free(&m);
    assert_int_equal(parse_model("usemtl\n", NULL, &m, &e), PHONG_ERROR_FORMAT);
    assert_int_equal(e.line, 1);
    assert_string_equal(e.message, "expected a material name after 'usemtl'");
    assert_int_equal(phong_obj_parse_model("f", 1, NULL, 3, &m, &e), PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_obj_parse_model("f", 1, NULL, 0, NULL, &e),
                     PHONG_ERROR_INVALID_ARGUMENT);
    /* phong_obj_parse reads the same file as it always did */
    {
        phong_mesh mesh;
        assert_int_equal(parse_obj(model_obj, &mesh, &e), PHONG_OK);
        assert_int_equal(mesh.vertex_count, 6);
        assert_null(mesh.normals);
        phong_mesh_free(&mesh);
    }
}

static void test_obj_model_load_files(void **state) {
    phong_obj_model m;
    phong_obj_error e;
    (void)state;
    /* the test runs in the build directory: scratch files go there */
    write_file("test_parsers_model.mtl", "newmtl red\nKd 1 0 0\nmap_Kd red.png\n");
    write_file("test_parsers_model.obj",
               "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
               "mtllib test_parsers_model.mtl test_parsers_none.mtl\nusemtl red\nf 1 2 3\n");
    assert_int_equal(phong_obj_load_model("test_parsers_model.obj", &m, &e), PHONG_OK);
    assert_int_equal(m.groups[0].material, 0);
    assert_vec3_is(m.materials[0].material.cd, 1.0f, 0.0f, 0.0f);
    assert_int_equal(m.unsupported, 2);
    assert_string_equal(m.unsupported_list,
                        "map_Kd x1, mtllib 'test_parsers_non...' (unreadable) x1");
    phong_obj_model_free(&m);
    write_file("test_parsers_model.mtl", "newmtl red\n\nKd 1 0\n");
    assert_int_equal(phong_obj_load_model("test_parsers_model.obj", &m, &e), PHONG_ERROR_FORMAT);
    assert_int_equal(e.line, 4); /* the mtllib statement */
    assert_string_equal(e.message,
                        "test_parsers_model.mtl:3: expected 1 or 3 numbers after 'Kd', got 2");
    /* a name with spaces: the rest of the line, where that is a file */
    write_file("test_parsers model space.mtl", "newmtl red\nKd 0 1 0\n");
    write_file("test_parsers_model.obj",
               "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
               "mtllib test_parsers model space.mtl \nusemtl red\nf 1 2 3\n");
    assert_int_equal(phong_obj_load_model("test_parsers_model.obj", &m, &e), PHONG_OK);
    assert_int_equal(m.unsupported, 0);
    assert_vec3_is(m.materials[0].material.cd, 0.0f, 1.0f, 0.0f);
    phong_obj_model_free(&m);
    remove("test_parsers model space.mtl");
    remove("test_parsers_model.mtl");
    remove("test_parsers_model.obj");
    assert_int_equal(phong_obj_load_model("test_parsers_nofile.obj", &m, &e), PHONG_ERROR_IO);
    assert_int_equal(phong_obj_load_model(NULL, &m, &e), PHONG_ERROR_INVALID_ARGUMENT);
}

/* A sphere as OBJ text without normals, its triangles in three usemtl runs. */
static char *sphere_obj(const char *names[3]) {
    phong_mesh s;
    size_t cap = 1u << 20, at = 0;
    char *text = (char *)malloc(cap);
    int i;
    assert_non_null(text);
    assert_int_equal(phong_mesh_sphere(&s, 24, 12), PHONG_OK);
    for (i = 0; i < s.vertex_count; i++)
        at += (size_t)snprintf(text + at, cap - at, "v %.9g %.9g %.9g\n", (double)s.positions[i].x,
                               (double)s.positions[i].y, (double)s.positions[i].z);
    for (i = 0; i < s.triangle_count; i++) {
        if (i % (s.triangle_count / 3) == 0 && i / (s.triangle_count / 3) < 3)
            at += (size_t)snprintf(text + at, cap - at, "usemtl %s\n",
                                   names[i / (s.triangle_count / 3)]);
        at += (size_t)snprintf(text + at, cap - at, "f %u %u %u\n", s.indices[3 * i] + 1,
                               s.indices[3 * i + 1] + 1, s.indices[3 * i + 2] + 1);
    }
    assert_true(at < cap);
    phong_mesh_free(&s);
    return text;
}

static void draw_scene(phong_target *t, phong_lighting *env, phong_light *L, phong_render *r,
                       phong_shading shading) {
    phong_target_clear(t, phong_v3(0.0f, 0.0f, 0.0f), 1.0f);
    *env = phong_lighting_defaults();
    *L = phong_light_positional(phong_v3(2.0f, 3.0f, 4.0f), phong_v3(1, 1, 1), 1.0f);
    env->lights = L;
    env->light_count = 1;
    env->ambient = phong_v3(0.2f, 0.2f, 0.2f);
    *r = phong_render_defaults();
    r->view = phong_mat4_look_at(phong_v3(0, 0, 3), phong_v3(0, 0, 0), phong_v3(0, 1, 0));
    r->projection = phong_mat4_perspective(0.9f, 1.0f, 0.5f, 10.0f);
    r->shading = shading;
}

/* phong_draw_model is phong_draw of each group with its material; with
 * alike materials everywhere it is phong_draw of the file's plain mesh, bit
 * for bit (the renumbered vertices and the normals made at load for the
 * whole mesh are the draw's; normals made group by group would differ
 * where two groups meet). */
static void test_draw_model_is_draws(void **state) {
    static const char mtl[] = "newmtl a\nKd 0.6 0.2 0.1\nKs 0.5 0.5 0.5\nNs 30\n"
                              "newmtl b\nKa 0.1 0.1 0.3\nKd 0.1 0.3 0.6\nillum 1\n"
                              "newmtl c\nKd 0.9 0.8 0.1\nillum 0\n"
                              "newmtl d\nKd 0.6 0.2 0.1\nKs 0.5 0.5 0.5\nNs 30\n";
    const char *abc[3] = {"a", "b", "c"}, *ada[3] = {"a", "d", "a"};
    phong_target t, u;
    phong_lighting env;
    phong_light L;
    phong_render r;
    phong_obj_model m;
    phong_obj_error e;
    phong_mesh plain;
    phong_stats st;
    int s, g, i, lit = 0;
    char *text;
    (void)state;
    assert_int_equal(phong_target_create(&t, 64, 64, PHONG_BUFFER_RGB | PHONG_BUFFER_DEPTH),
                     PHONG_OK);
    assert_int_equal(phong_target_create(&u, 64, 64, PHONG_BUFFER_RGB | PHONG_BUFFER_DEPTH),
                     PHONG_OK);
    for (s = PHONG_SHADING_FLAT; s <= PHONG_SHADING_PHONG; s++) {
        text = sphere_obj(abc);
        assert_int_equal(parse_model(text, mtl, &m, &e), PHONG_OK);
        assert_int_equal(m.group_count, 3);
        draw_scene(&t, &env, &L, &r, (phong_shading)s);
        st = phong_stats_defaults();
        assert_int_equal(phong_draw_model(&t, &m, NULL, &env, &r, &st), PHONG_OK);
        assert_int_equal(st.triangles, m.mesh.triangle_count);
        draw_scene(&u, &env, &L, &r, (phong_shading)s);
        for (g = 0; g < 3; g++) {
            phong_lighting constant = phong_lighting_defaults();
            constant.ambient = phong_v3(1.0f, 1.0f, 1.0f);
            assert_int_equal(phong_draw(&u, &m.groups[g].mesh, &m.materials[g].material,
                                        g == 2 ? &constant : &env, &r, NULL),
                             PHONG_OK);
        }
        assert_memory_equal(t.rgb, u.rgb, 64 * 64 * 3 * sizeof(float));
        assert_memory_equal(t.depth, u.depth, 64 * 64 * sizeof(float));
        /* illum 0: its pixels are Kd itself */
        for (i = 0; i < 64 * 64; i++)
            if (t.rgb[3 * i] == 0.9f && t.rgb[3 * i + 1] == 0.8f && t.rgb[3 * i + 2] == 0.1f)
                lit++;
        assert_true(lit > 50);
        phong_obj_model_free(&m);
        free(text);

        text = sphere_obj(ada); /* a and d are alike: the sphere in one material */
        assert_int_equal(parse_model(text, mtl, &m, &e), PHONG_OK);
        assert_int_equal(m.group_count, 3);
        assert_int_equal(parse_obj(text, &plain, &e), PHONG_OK);
        draw_scene(&t, &env, &L, &r, (phong_shading)s);
        assert_int_equal(phong_draw_model(&t, &m, NULL, &env, &r, NULL), PHONG_OK);
        draw_scene(&u, &env, &L, &r, (phong_shading)s);
        assert_int_equal(phong_draw(&u, &plain, &m.materials[0].material, &env, &r, NULL),
                         PHONG_OK);
        assert_memory_equal(t.rgb, u.rgb, 64 * 64 * 3 * sizeof(float));
        phong_mesh_free(&plain);
        phong_obj_model_free(&m);
        free(text);
    }
    /* a group without a material needs the caller's: none given, nothing drawn */
    assert_int_equal(parse_model(model_obj, model_mtl, &m, &e), PHONG_OK);
    draw_scene(&t, &env, &L, &r, PHONG_SHADING_PHONG);
    r.view = phong_mat4_identity();
    r.projection = phong_mat4_identity();
    memcpy(u.rgb, t.rgb, 64 * 64 * 3 * sizeof(float));
    assert_int_equal(phong_draw_model(&t, &m, NULL, &env, &r, NULL), PHONG_ERROR_INVALID_ARGUMENT);
    assert_memory_equal(t.rgb, u.rgb, 64 * 64 * 3 * sizeof(float));
    assert_int_equal(phong_draw_model(NULL, &m, NULL, &env, &r, NULL),
                     PHONG_ERROR_INVALID_ARGUMENT);
    {
        phong_material plastic = phong_material_plastic();
        assert_int_equal(phong_draw_model(&t, &m, &plastic, &env, &r, NULL), PHONG_OK);
        assert_int_equal(phong_draw_model(&t, NULL, &plastic, &env, &r, NULL),
                         PHONG_ERROR_INVALID_ARGUMENT);
    }
    phong_obj_model_free(&m);
    phong_target_destroy(&t);
    phong_target_destroy(&u);
}

/* The shipped Cornell box: its walls in the colours of its own MTL, read by
 * the scene's mesh line (no material named), one object a group. */
static void test_scene_mesh_materials(void **state) {
    static const float red[3] = {0.63f, 0.065f, 0.05f}, green[3] = {0.14f, 0.45f, 0.091f};
    phong_scene s;
    phong_scene_error e;
    int i, reds = 0, greens = 0, unlit = 0;
    (void)state;
    assert_int_equal(phong_scene_load(SCENES_DIR "cornell_box.scene", &s, &e), PHONG_OK);
    assert_int_equal(s.object_count, 5); /* white, green, red, light, white blocks */
    for (i = 0; i < s.object_count; i++) {
        const phong_scene_object *o = &s.objects[i];
        assert_true(o->obj_model == s.objects[0].obj_model && o->group == i);
        reds +=
            o->material.cd.x == red[0] && o->material.cd.y == red[1] && o->material.cd.z == red[2];
        greens += o->material.cd.x == green[0] && o->material.cd.y == green[1] &&
                  o->material.cd.z == green[2];
        unlit += o->unlit;
    }
    assert_int_equal(reds, 1);
    assert_int_equal(greens, 1);
    assert_int_equal(unlit, 1); /* the ceiling light, illum 0 */
    assert_int_equal(s.unsupported, 1);
    assert_string_equal(s.unsupported_list, "cornell_box.obj: Ke (emission) x1");
    phong_scene_free(&s);

    /* naming a material draws the file in it: one object */
    write_file("test_parsers_tmp.scene", "size 8 8\nmesh " PHONG_SOURCE_DIR
                                         "/examples/scenes/cornell_box.obj material copper\n");
    assert_int_equal(phong_scene_load("test_parsers_tmp.scene", &s, &e), PHONG_OK);
    assert_int_equal(s.object_count, 1);
    assert_null(s.objects[0].obj_model);
    assert_int_equal(s.objects[0].mesh.triangle_count, 32);
    assert_int_equal(s.unsupported, 0);
    phong_scene_free(&s);
    /* an error in the MTL file: that file and line, through the OBJ's mtllib */
    write_file("test_parsers_tmp.obj", "mtllib test_parsers_tmp.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                       "usemtl a\nf 1 2 3\n");
    write_file("test_parsers_tmp.mtl", "newmtl a\nKd 1 0 0\nNs -1\n");
    write_file("test_parsers_tmp.scene", "size 8 8\nmesh test_parsers_tmp.obj\n");
    assert_int_equal(phong_scene_load("test_parsers_tmp.scene", &s, &e), PHONG_ERROR_FORMAT);
    assert_string_equal(e.file, "test_parsers_tmp.obj");
    assert_int_equal(e.line, 1);
    assert_string_equal(e.message, "test_parsers_tmp.mtl:3: 'Ns' must be >= 0");
    remove("test_parsers_tmp.scene");
    remove("test_parsers_tmp.obj");
    remove("test_parsers_tmp.mtl");
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scene_camera_fit),
        cmocka_unit_test(test_numbers_ignore_locale),
        cmocka_unit_test(test_parse_float_rounds_once),
        cmocka_unit_test(test_numbers_multibyte_point),
        cmocka_unit_test(test_obj_form_v),
        cmocka_unit_test(test_obj_vertex_colors),
        cmocka_unit_test(test_obj_form_v_vt),
        cmocka_unit_test(test_obj_form_v_vn),
        cmocka_unit_test(test_obj_form_v_vt_vn),
        cmocka_unit_test(test_obj_mixed_normals_dropped),
        cmocka_unit_test(test_obj_negative_indices),
        cmocka_unit_test(test_obj_polygons_fanned),
        cmocka_unit_test(test_obj_lexical),
        cmocka_unit_test(test_obj_errors),
        cmocka_unit_test(test_obj_non_finite),
        cmocka_unit_test(test_obj_shipped_files),
        cmocka_unit_test(test_obj_robust),
        cmocka_unit_test(test_scene_complete),
        cmocka_unit_test(test_scene_defaults_and_ortho),
        cmocka_unit_test(test_scene_errors),
        cmocka_unit_test(test_scene_samples),
        cmocka_unit_test(test_scene_mesh_loader),
        cmocka_unit_test(test_scene_vertex_budget),
        cmocka_unit_test(test_scene_shipped),
        cmocka_unit_test(test_scene_load_files),
        cmocka_unit_test(test_scene_robust),
        cmocka_unit_test(test_read_file_limit_exact),
        cmocka_unit_test(test_read_file_nul_byte),
        cmocka_unit_test(test_scene_file_of_max_size),
        cmocka_unit_test(test_long_numbers),
        cmocka_unit_test(test_errors_show_value_as_written),
        cmocka_unit_test(test_scene_nul_in_mesh_name),
        cmocka_unit_test(test_utf8_bom_skipped),
        cmocka_unit_test(test_scene_material_limit),
        cmocka_unit_test(test_error_file_names_not_cut),
        cmocka_unit_test(test_scene_mesh_loaded_once),
        cmocka_unit_test(test_obj_pairs_linear),
        cmocka_unit_test(test_mtl_material_mapping),
        cmocka_unit_test(test_obj_model_groups),
        cmocka_unit_test(test_mtl_not_drawn_reported),
        cmocka_unit_test(test_mtl_errors),
        cmocka_unit_test(test_obj_model_load_files),
        cmocka_unit_test(test_draw_model_is_draws),
        cmocka_unit_test(test_scene_mesh_materials),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
