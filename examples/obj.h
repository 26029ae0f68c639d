/* obj.h - a small Wavefront OBJ loader producing a phong_mesh. Part of the
 * phong.h examples; same licence as phong.h (MIT or public domain).
 *
 * USAGE
 *   In one C file, after phong.h:
 *
 *       #define PHONG_OBJ_IMPLEMENTATION
 *       #include "obj.h"
 *
 *       phong_mesh mesh;
 *       phong_obj_error err;
 *       if (phong_obj_load("bunny.obj", &mesh, &err) != PHONG_OK)
 *           fprintf(stderr, "bunny.obj:%d: %s\n", err.line, err.message);
 *       ...
 *       phong_mesh_free(&mesh);
 *
 *   Define PHONG_OBJ_STATIC (or PHONG_STATIC) as well to make the functions
 *   static. The mesh arrays come from PHONG_MALLOC when the including file
 *   defines it (define it the same way as for phong.h), else from malloc, so
 *   phong_mesh_free releases them.
 *
 * WHAT IS READ
 *   v x y z [w]      a position; w (a rational-curve weight) is checked and ignored
 *   vn x y z         a normal
 *   vt ...           counted (so that v/vt indices can be checked), otherwise ignored
 *   f c1 c2 c3 ...   a face; each corner is v, v/vt, v//vn or v/vt/vn. Indices
 *                    start at 1; a negative index counts back from the last
 *                    element defined so far (-1 = the latest). An index must
 *                    refer to an element defined above the face. Polygons with
 *                    more than 3 corners are fanned: (c1 c2 c3), (c1 c3 c4), ...
 *   # ...            a comment, also after a statement
 *   anything else    (o, g, s, usemtl, mtllib, l, p, ...) is ignored
 *   Lines end with \n or \r\n; a UTF-8 byte order mark at the start is skipped.
 *   Numbers are decimal ([+-] digits [. digits]
 *   [e [+-] digits], any length); NaN, infinities and values that overflow a
 *   float are errors.
 *
 * OUTPUT
 *   If every face corner names a normal, each distinct (v, vn) pair becomes one
 *   output vertex with that position and normal (OBJ indexes them separately).
 *   Otherwise normals are dropped and the output vertices are the v lines in
 *   order, so that phong computes vertex normals itself. colors is NULL.
 *   Limits: PHONG_OBJ_MAX_VERTICES of each of v, vn, vt and output vertices,
 *   PHONG_OBJ_MAX_TRIANGLES triangles, PHONG_OBJ_MAX_FILE bytes of file.
 *
 * ERRORS
 *   PHONG_ERROR_FORMAT (syntax), PHONG_ERROR_BAD_INDEX (index out of range),
 *   PHONG_ERROR_NON_FINITE, PHONG_ERROR_BAD_SIZE (a limit exceeded),
 *   PHONG_ERROR_OUT_OF_MEMORY, PHONG_ERROR_IO, PHONG_ERROR_INVALID_ARGUMENT.
 *   *err (may be NULL) gets the 1-based line (0 when the error is not about
 *   one line) and a message saying what was expected. On failure *mesh is
 *   zeroed. Any input is safe: nothing is read outside [text, text + len).
 */
#ifndef PHONG_OBJ_H
#define PHONG_OBJ_H

#include <stddef.h>

#include "phong.h"

#if defined(PHONG_OBJ_STATIC) || defined(PHONG_STATIC)
#if defined(__GNUC__) || defined(__clang__)
#define PHONG_OBJDEF static __attribute__((unused))
#else
#define PHONG_OBJDEF static
#endif
#else
#define PHONG_OBJDEF extern
#endif

#define PHONG_OBJ_MAX_VERTICES  (1L << 24)
#define PHONG_OBJ_MAX_TRIANGLES (1L << 24)
#define PHONG_OBJ_MAX_FILE      ((size_t)1 << 30)

#ifdef __cplusplus
extern "C" {
#endif

typedef struct phong_obj_error {
    int line;          /* 1-based; 0 when the error is not about one line */
    char message[128]; /* what was expected, NUL-terminated */
} phong_obj_error;

/* Parses OBJ text of len bytes (no NUL terminator needed) into *mesh. */
PHONG_OBJDEF phong_error phong_obj_parse(const char *text, size_t len, phong_mesh *mesh,
                                         phong_obj_error *err);
/* Reads the file at path and parses it. */
PHONG_OBJDEF phong_error phong_obj_load(const char *path, phong_mesh *mesh, phong_obj_error *err);
/* Reads a whole file of at most max_bytes into *text (malloc'd, free with
 * free; not NUL-terminated) and its size into *len. A file of exactly
 * max_bytes is read; a longer one (or an endless device) is
 * PHONG_ERROR_BAD_SIZE after reading max_bytes + 1 bytes, never more. A NUL
 * byte is no text: PHONG_ERROR_FORMAT as soon as the block holding it is
 * read (binary files and /dev/zero fail at once), msg naming its line. On
 * failure says why in msg (msg_size bytes). scene_file.h reads scenes with
 * it too. */
PHONG_OBJDEF phong_error phong_obj_read_file(const char *path, size_t max_bytes, char **text,
                                             size_t *len, char *msg, size_t msg_size);

#ifdef __cplusplus
}
#endif
#endif /* PHONG_OBJ_H */

#ifdef PHONG_OBJ_IMPLEMENTATION
#ifndef PHONG_OBJ__IMPLEMENTED
#define PHONG_OBJ__IMPLEMENTED

#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifdef PHONG_MALLOC
#define PHONG_OBJ__MALLOC(n) PHONG_MALLOC(n)
#define PHONG_OBJ__FREE(p)   PHONG_FREE(p)
#else
#define PHONG_OBJ__MALLOC(n) malloc(n)
#define PHONG_OBJ__FREE(p)   free(p)
#endif

#if defined(__GNUC__) || defined(__clang__)
#define PHONG_OBJ__FN static __attribute__((unused))
#else
#define PHONG_OBJ__FN static
#endif

#ifdef __cplusplus
extern "C" {
#endif

#define PHONG_OBJ__NO_NORMAL 0xffffffffu

typedef struct phong_obj__parser {
    int line;
    phong_obj_error *err;
    phong_vec3 *v; /* positions */
    size_t nv, cap_v;
    phong_vec3 *vn; /* normals */
    size_t nvn, cap_vn;
    size_t nvt;
    unsigned *corners; /* (v, vn) pairs, 3 corners per triangle */
    size_t ncorners, cap_corners;
    int all_normals;
} phong_obj__parser;

PHONG_OBJ__FN phong_error phong_obj__fail(phong_obj__parser *p, phong_error code, const char *fmt,
                                          ...)
#if defined(__GNUC__) || defined(__clang__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

PHONG_OBJ__FN phong_error phong_obj__fail(phong_obj__parser *p, phong_error code, const char *fmt,
                                          ...) {
    if (p->err) {
        va_list ap;
        p->err->line = p->line;
        va_start(ap, fmt);
        vsnprintf(p->err->message, sizeof p->err->message, fmt, ap);
        va_end(ap);
    }
    return code;
}

/* A printable copy of a token for messages: at most 24 bytes, others as '?'. */
PHONG_OBJ__FN const char *phong_obj__show(const char *s, const char *e, char *buf, size_t n) {
    size_t i = 0, max = n - 1 < 24 ? n - 1 : 24;
    for (; s < e && i < max; s++, i++)
        buf[i] = (*s >= 0x20 && *s < 0x7f) ? *s : '?';
    if (s < e && i >= 3) {
        buf[i - 3] = buf[i - 2] = buf[i - 1] = '.';
    }
    buf[i] = '\0';
    return buf;
}

PHONG_OBJ__FN int phong_obj__space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/* Next whitespace-separated token of [*s, e): sets *ts, *te; 0 at the end. */
PHONG_OBJ__FN int phong_obj__token(const char **s, const char *e, const char **ts,
                                   const char **te) {
    const char *c = *s;
    while (c < e && phong_obj__space(*c))
        c++;
    if (c == e) {
        *s = c;
        return 0;
    }
    *ts = c;
    while (c < e && !phong_obj__space(*c))
        c++;
    *te = c;
    *s = c;
    return 1;
}

PHONG_OBJ__FN int phong_obj__is(const char *s, const char *e, const char *word) {
    size_t n = strlen(word);
    return (size_t)(e - s) == n && memcmp(s, word, n) == 0;
}

/* Decimal number syntax check: [+-] (digits [. digits*] | . digits) [e [+-] digits]. */
PHONG_OBJ__FN int phong_obj__number_syntax(const char *s, const char *e) {
    int digits = 0;
    if (s < e && (*s == '+' || *s == '-'))
        s++;
    while (s < e && *s >= '0' && *s <= '9')
        s++, digits++;
    if (s < e && *s == '.') {
        s++;
        while (s < e && *s >= '0' && *s <= '9')
            s++, digits++;
    }
    if (!digits)
        return 0;
    if (s < e && (*s == 'e' || *s == 'E')) {
        int edigits = 0;
        s++;
        if (s < e && (*s == '+' || *s == '-'))
            s++;
        while (s < e && *s >= '0' && *s <= '9')
            s++, edigits++;
        if (!edigits)
            return 0;
    }
    return s == e;
}

/* 1: *out is the number; 0: not a number; -1: a number but not a finite float
 * (or no memory for a copy of a long one). Any length is read exactly:
 * strtod takes every digit, so 100 digits of 0.111... or 000...01 are fine. */
PHONG_OBJ__FN int phong_obj__float(const char *s, const char *e, float *out) {
    char small[80], *buf = small;
    size_t n = (size_t)(e - s);
    double d;
    float f;
    if (!phong_obj__number_syntax(s, e))
        return 0;
    if (n >= sizeof small && !(buf = (char *)malloc(n + 1)))
        return -1;
    memcpy(buf, s, n);
    buf[n] = '\0';
    d = strtod(buf, NULL);
    if (buf != small)
        free(buf);
    if (!(d - d == 0.0) || d > 3.4028234663852886e38 || d < -3.4028234663852886e38)
        return -1;
    f = (float)d;
    if (!(f - f == 0.0f))
        return -1;
    *out = f;
    return 1;
}

/* 3 when text starts with a UTF-8 byte order mark (which editors may put
 * first and which is not part of the first statement), else 0. */
PHONG_OBJ__FN size_t phong_obj__bom(const char *text, size_t len) {
    return text && len >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0 ? 3 : 0;
}

PHONG_OBJ__FN int phong_obj__grow(void **ptr, size_t *cap, size_t need, size_t elem) {
    size_t ncap;
    void *np;
    if (need <= *cap)
        return 1;
    ncap = *cap ? *cap : 64;
    while (ncap < need) {
        if (ncap > SIZE_MAX / 2)
            return 0;
        ncap *= 2;
    }
    if (ncap > SIZE_MAX / elem)
        return 0;
    np = realloc(*ptr, ncap * elem);
    if (!np)
        return 0;
    *ptr = np;
    *cap = ncap;
    return 1;
}

/* v / vn: reads min..max numbers after the keyword. */
PHONG_OBJ__FN phong_error phong_obj__numbers(phong_obj__parser *p, const char *s, const char *e,
                                             const char *kw, int min, int max, float *out) {
    const char *ts, *te;
    int n = 0;
    char show[32];
    while (phong_obj__token(&s, e, &ts, &te)) {
        int r;
        if (n == max) {
            if (min == max)
                return phong_obj__fail(p, PHONG_ERROR_FORMAT,
                                       "expected %d numbers after '%s', got more", min, kw);
            return phong_obj__fail(p, PHONG_ERROR_FORMAT,
                                   "expected %d or %d numbers after '%s', got more", min, max, kw);
        }
        r = phong_obj__float(ts, te, &out[n]);
        if (r == 0)
            return phong_obj__fail(p, PHONG_ERROR_FORMAT, "expected a number after '%s', got '%s'",
                                   kw, phong_obj__show(ts, te, show, sizeof show));
        if (r < 0)
            return phong_obj__fail(p, PHONG_ERROR_NON_FINITE,
                                   "number '%s' after '%s' is not a finite float",
                                   phong_obj__show(ts, te, show, sizeof show), kw);
        n++;
    }
    if (n < min)
        return phong_obj__fail(p, PHONG_ERROR_FORMAT, "expected %d numbers after '%s'", min, kw);
    return PHONG_OK;
}

/* An OBJ index (nonzero integer, sign allowed) resolved against count elements
 * defined so far; *out is 0-based. what names the element for messages. */
PHONG_OBJ__FN phong_error phong_obj__index(phong_obj__parser *p, const char *s, const char *e,
                                           size_t count, const char *what, const char *whats,
                                           unsigned *out) {
    int neg = 0;
    long long v = 0;
    const char *c = s;
    char show[32];
    if (c < e && (*c == '-' || *c == '+'))
        neg = *c++ == '-';
    if (c == e)
        return phong_obj__fail(p, PHONG_ERROR_FORMAT, "expected a %s index, got '%s'", what,
                               phong_obj__show(s, e, show, sizeof show));
    for (; c < e; c++) {
        if (*c < '0' || *c > '9')
            return phong_obj__fail(p, PHONG_ERROR_FORMAT, "expected a %s index, got '%s'", what,
                                   phong_obj__show(s, e, show, sizeof show));
        if (v <= (long long)PHONG_OBJ_MAX_VERTICES * 4)
            v = v * 10 + (*c - '0');
    }
    if (v == 0)
        return phong_obj__fail(p, PHONG_ERROR_BAD_INDEX,
                               "%s index 0 is invalid (indices start at 1)", what);
    if ((unsigned long long)v > (unsigned long long)count) {
        if (v > (long long)PHONG_OBJ_MAX_VERTICES * 4)
            return phong_obj__fail(p, PHONG_ERROR_BAD_INDEX, "%s index '%s' out of range (%lu %s)",
                                   what, phong_obj__show(s, e, show, sizeof show),
                                   (unsigned long)count, whats);
        return phong_obj__fail(p, PHONG_ERROR_BAD_INDEX, "%s index %s%lld out of range (%lu %s)",
                               what, neg ? "-" : "", v, (unsigned long)count, whats);
    }
    *out = (unsigned)(neg ? (long long)count - v : v - 1);
    return PHONG_OK;
}

/* One face corner: v, v/vt, v//vn, v/vt/vn. */
PHONG_OBJ__FN phong_error phong_obj__corner(phong_obj__parser *p, const char *s, const char *e,
                                            unsigned *vi, unsigned *ni) {
    const char *a = s, *b;
    phong_error r;
    unsigned ti;
    char show[32];
    int slashes = 0;
    for (b = s; b < e; b++)
        slashes += *b == '/';
    if (slashes > 2)
        return phong_obj__fail(p, PHONG_ERROR_FORMAT,
                               "expected v, v/vt, v//vn or v/vt/vn, got '%s'",
                               phong_obj__show(s, e, show, sizeof show));
    b = a;
    while (b < e && *b != '/')
        b++;
    r = phong_obj__index(p, a, b, p->nv, "vertex", "vertices", vi);
    if (r != PHONG_OK)
        return r;
    *ni = PHONG_OBJ__NO_NORMAL;
    if (b == e)
        return PHONG_OK;
    a = ++b; /* after the first '/' */
    while (b < e && *b != '/')
        b++;
    if (b > a) {
        r = phong_obj__index(p, a, b, p->nvt, "texture", "texture coordinates", &ti);
        if (r != PHONG_OK)
            return r;
    }
    if (b == e)
        return PHONG_OK;
    a = b + 1; /* after the second '/', which is the last */
    return phong_obj__index(p, a, e, p->nvn, "normal", "normals", ni);
}

PHONG_OBJ__FN phong_error phong_obj__face(phong_obj__parser *p, const char *s, const char *e) {
    const char *ts, *te;
    unsigned first[2] = {0, 0}, prev[2] = {0, 0}, cur[2];
    long n = 0;
    while (phong_obj__token(&s, e, &ts, &te)) {
        phong_error r = phong_obj__corner(p, ts, te, &cur[0], &cur[1]);
        if (r != PHONG_OK)
            return r;
        if (cur[1] == PHONG_OBJ__NO_NORMAL)
            p->all_normals = 0;
        if (n >= 2) {
            if (p->ncorners / 3 >= (size_t)PHONG_OBJ_MAX_TRIANGLES)
                return phong_obj__fail(p, PHONG_ERROR_BAD_SIZE, "more than %ld triangles",
                                       (long)PHONG_OBJ_MAX_TRIANGLES);
            if (!phong_obj__grow((void **)&p->corners, &p->cap_corners, 2 * (p->ncorners + 3),
                                 sizeof(unsigned)))
                return phong_obj__fail(p, PHONG_ERROR_OUT_OF_MEMORY, "out of memory");
            memcpy(&p->corners[2 * p->ncorners], first, sizeof first);
            memcpy(&p->corners[2 * p->ncorners + 2], prev, sizeof prev);
            memcpy(&p->corners[2 * p->ncorners + 4], cur, sizeof cur);
            p->ncorners += 3;
        }
        if (n == 0)
            memcpy(first, cur, sizeof cur);
        memcpy(prev, cur, sizeof cur);
        n++;
    }
    if (n < 3)
        return phong_obj__fail(p, PHONG_ERROR_FORMAT, "face needs at least 3 vertices, got %ld", n);
    return PHONG_OK;
}

PHONG_OBJ__FN phong_error phong_obj__line(phong_obj__parser *p, const char *s, const char *e) {
    const char *ks, *ke;
    const char *hash = (const char *)memchr(s, '#', (size_t)(e - s));
    if (hash)
        e = hash;
    if (!phong_obj__token(&s, e, &ks, &ke))
        return PHONG_OK; /* blank or comment */
    if (phong_obj__is(ks, ke, "v")) {
        float xyzw[4];
        phong_error r = phong_obj__numbers(p, s, e, "v", 3, 4, xyzw);
        if (r != PHONG_OK)
            return r;
        if (p->nv >= (size_t)PHONG_OBJ_MAX_VERTICES)
            return phong_obj__fail(p, PHONG_ERROR_BAD_SIZE, "more than %ld vertices",
                                   (long)PHONG_OBJ_MAX_VERTICES);
        if (!phong_obj__grow((void **)&p->v, &p->cap_v, p->nv + 1, sizeof(phong_vec3)))
            return phong_obj__fail(p, PHONG_ERROR_OUT_OF_MEMORY, "out of memory");
        p->v[p->nv++] = phong_v3(xyzw[0], xyzw[1], xyzw[2]);
    } else if (phong_obj__is(ks, ke, "vn")) {
        float xyz[3];
        phong_error r = phong_obj__numbers(p, s, e, "vn", 3, 3, xyz);
        if (r != PHONG_OK)
            return r;
        if (p->nvn >= (size_t)PHONG_OBJ_MAX_VERTICES)
            return phong_obj__fail(p, PHONG_ERROR_BAD_SIZE, "more than %ld normals",
                                   (long)PHONG_OBJ_MAX_VERTICES);
        if (!phong_obj__grow((void **)&p->vn, &p->cap_vn, p->nvn + 1, sizeof(phong_vec3)))
            return phong_obj__fail(p, PHONG_ERROR_OUT_OF_MEMORY, "out of memory");
        p->vn[p->nvn++] = phong_v3(xyz[0], xyz[1], xyz[2]);
    } else if (phong_obj__is(ks, ke, "vt")) {
        if (p->nvt >= (size_t)PHONG_OBJ_MAX_VERTICES)
            return phong_obj__fail(p, PHONG_ERROR_BAD_SIZE, "more than %ld texture coordinates",
                                   (long)PHONG_OBJ_MAX_VERTICES);
        p->nvt++;
    } else if (phong_obj__is(ks, ke, "f")) {
        return phong_obj__face(p, s, e);
    }
    /* every other statement is ignored */
    return PHONG_OK;
}

/* Builds the output mesh from the parsed arrays. */
PHONG_OBJ__FN phong_error phong_obj__build(phong_obj__parser *p, phong_mesh *mesh) {
    size_t i, nout = 0, ntri = p->ncorners / 3;
    phong_vec3 *pos = NULL, *nor = NULL;
    unsigned *idx = NULL;
    if (ntri == 0)
        return phong_obj__fail(p, PHONG_ERROR_FORMAT, "no faces ('f' lines) in the file");
    idx = (unsigned *)PHONG_OBJ__MALLOC(p->ncorners * sizeof(unsigned));
    if (!idx)
        goto oom;
    if (!p->all_normals || p->nvn == 0) {
        pos = (phong_vec3 *)PHONG_OBJ__MALLOC(p->nv * sizeof(phong_vec3));
        if (!pos)
            goto oom;
        memcpy(pos, p->v, p->nv * sizeof(phong_vec3));
        for (i = 0; i < p->ncorners; i++)
            idx[i] = p->corners[2 * i];
        nout = p->nv;
    } else {
        /* One output vertex per distinct (v, vn): open-addressing hash of
         * output indices + 1, table size a power of two >= 2 * corners. */
        size_t tsize = 16, mask;
        unsigned *table, *outv, *outn;
        while (tsize < 2 * p->ncorners)
            tsize *= 2;
        mask = tsize - 1;
        table = (unsigned *)calloc(tsize, sizeof(unsigned));
        outv = (unsigned *)malloc(p->ncorners * sizeof(unsigned));
        outn = (unsigned *)malloc(p->ncorners * sizeof(unsigned));
        if (!table || !outv || !outn) {
            free(table);
            free(outv);
            free(outn);
            goto oom;
        }
        for (i = 0; i < p->ncorners; i++) {
            unsigned cv = p->corners[2 * i], cn = p->corners[2 * i + 1];
            uint64_t h =
                ((uint64_t)cv * 0x9E3779B97F4A7C15ull) ^ ((uint64_t)cn * 0xC2B2AE3D27D4EB4Full);
            size_t slot;
            h ^= h >> 29;
            slot = (size_t)h & mask;
            for (;;) {
                unsigned t = table[slot];
                if (t == 0) {
                    outv[nout] = cv;
                    outn[nout] = cn;
                    table[slot] = (unsigned)(nout + 1);
                    idx[i] = (unsigned)nout;
                    nout++;
                    break;
                }
                if (outv[t - 1] == cv && outn[t - 1] == cn) {
                    idx[i] = t - 1;
                    break;
                }
                slot = (slot + 1) & mask;
            }
        }
        free(table);
        if (nout > (size_t)PHONG_OBJ_MAX_VERTICES) {
            free(outv);
            free(outn);
            PHONG_OBJ__FREE(idx);
            p->line = 0;
            return phong_obj__fail(p, PHONG_ERROR_BAD_SIZE, "more than %ld distinct (v, vn) pairs",
                                   (long)PHONG_OBJ_MAX_VERTICES);
        }
        pos = (phong_vec3 *)PHONG_OBJ__MALLOC(nout * sizeof(phong_vec3));
        nor = (phong_vec3 *)PHONG_OBJ__MALLOC(nout * sizeof(phong_vec3));
        if (!pos || !nor) {
            free(outv);
            free(outn);
            goto oom;
        }
        for (i = 0; i < nout; i++) {
            pos[i] = p->v[outv[i]];
            nor[i] = p->vn[outn[i]];
        }
        free(outv);
        free(outn);
    }
    mesh->positions = pos;
    mesh->normals = nor;
    mesh->colors = NULL;
    mesh->vertex_count = (int)nout;
    mesh->indices = idx;
    mesh->triangle_count = (int)ntri;
    return PHONG_OK;
oom:
    if (pos)
        PHONG_OBJ__FREE(pos);
    if (nor)
        PHONG_OBJ__FREE(nor);
    if (idx)
        PHONG_OBJ__FREE(idx);
    p->line = 0;
    return phong_obj__fail(p, PHONG_ERROR_OUT_OF_MEMORY, "out of memory");
}

PHONG_OBJDEF phong_error phong_obj_parse(const char *text, size_t len, phong_mesh *mesh,
                                         phong_obj_error *err) {
    phong_obj__parser p;
    const char *s = text, *end;
    phong_error r = PHONG_OK;
    memset(&p, 0, sizeof p);
    p.err = err;
    p.all_normals = 1;
    if (err) {
        err->line = 0;
        err->message[0] = '\0';
    }
    if (mesh)
        memset(mesh, 0, sizeof *mesh);
    if (!mesh || (!text && len))
        return phong_obj__fail(&p, PHONG_ERROR_INVALID_ARGUMENT, "invalid argument");
    end = text + len;
    if (text)
        s += phong_obj__bom(text, len);
    while (s && s < end) {
        const char *nl = (const char *)memchr(s, '\n', (size_t)(end - s));
        const char *le = nl ? nl : end;
        if (p.line == INT_MAX) {
            r = phong_obj__fail(&p, PHONG_ERROR_BAD_SIZE, "too many lines");
            break;
        }
        p.line++;
        r = phong_obj__line(&p, s, le);
        if (r != PHONG_OK)
            break;
        s = nl ? nl + 1 : end;
    }
    if (r == PHONG_OK)
        r = phong_obj__build(&p, mesh);
    free(p.v);
    free(p.vn);
    free(p.corners);
    return r;
}

PHONG_OBJDEF phong_error phong_obj_read_file(const char *path, size_t max_bytes, char **text,
                                             size_t *len, char *msg, size_t msg_size) {
    /* At most max_bytes + 1 bytes are ever read: one past the limit tells a
     * file of exactly max_bytes (accepted) from a longer one or an endless
     * device such as /dev/zero (refused without reading on). */
    size_t limit = max_bytes < SIZE_MAX ? max_bytes + 1 : SIZE_MAX;
    FILE *f;
    char *buf = NULL;
    size_t n = 0, cap = 0, got;
    *text = NULL;
    *len = 0;
    f = fopen(path, "rb");
    if (!f) {
        snprintf(msg, msg_size, "cannot open the file");
        return PHONG_ERROR_IO;
    }
    do {
        if (n == cap) {
            char *nb;
            size_t ncap =
                cap ? (cap <= limit / 2 ? cap * 2 : limit) : (limit < 65536 ? limit : 65536);
            nb = (char *)realloc(buf, ncap);
            if (!nb) {
                free(buf);
                fclose(f);
                snprintf(msg, msg_size, "out of memory");
                return PHONG_ERROR_OUT_OF_MEMORY;
            }
            buf = nb;
            cap = ncap;
        }
        got = fread(buf + n, 1, cap - n, f);
        if (got > 0 && memchr(buf + n, '\0', got)) { /* binary: refused at its first NUL */
            const char *z = (const char *)memchr(buf + n, '\0', got), *c;
            unsigned long line = 1;
            for (c = buf; c < z; c++)
                line += *c == '\n';
            free(buf);
            fclose(f);
            snprintf(msg, msg_size, "line %lu: a NUL byte: not a text file", line);
            return PHONG_ERROR_FORMAT;
        }
        n += got;
    } while (got > 0 && n < limit);
    if (n > max_bytes || ferror(f)) {
        int too_big = n > max_bytes;
        free(buf);
        fclose(f);
        if (too_big)
            snprintf(msg, msg_size, "file larger than %lu bytes", (unsigned long)max_bytes);
        else
            snprintf(msg, msg_size, "read error");
        return too_big ? PHONG_ERROR_BAD_SIZE : PHONG_ERROR_IO;
    }
    fclose(f);
    *text = buf;
    *len = n;
    return PHONG_OK;
}

PHONG_OBJDEF phong_error phong_obj_load(const char *path, phong_mesh *mesh, phong_obj_error *err) {
    char *buf = NULL, scratch[128];
    size_t len = 0;
    phong_error r;
    if (mesh)
        memset(mesh, 0, sizeof *mesh);
    if (err) {
        err->line = 0;
        err->message[0] = '\0';
    }
    if (!path || !mesh) {
        if (err)
            snprintf(err->message, sizeof err->message, "invalid argument");
        return PHONG_ERROR_INVALID_ARGUMENT;
    }
    r = phong_obj_read_file(path, PHONG_OBJ_MAX_FILE, &buf, &len, err ? err->message : scratch,
                            err ? sizeof err->message : sizeof scratch);
    if (r != PHONG_OK)
        return r;
    r = phong_obj_parse(buf, len, mesh, err);
    free(buf);
    return r;
}

#ifdef __cplusplus
}
#endif
#endif /* PHONG_OBJ__IMPLEMENTED */
#endif /* PHONG_OBJ_IMPLEMENTATION */
