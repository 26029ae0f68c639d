/* scene_file.h - a small text scene format for phong.h: image size, camera,
 * lights, materials and objects (built-in shapes and OBJ meshes). Part of the
 * phong.h examples; same licence as phong.h (MIT or public domain).
 *
 * USAGE
 *   In one C file, after phong.h:
 *
 *       #define PHONG_SCENE_IMPLEMENTATION    // meshes load with phong_obj_load
 *       #include "scene_file.h"
 *
 *       phong_scene scene;
 *       phong_scene_error err;
 *       if (phong_scene_load("scenes/lights.scene", &scene, &err) != PHONG_OK) {
 *           fprintf(stderr, "%s:%d: %s\n", err.file, err.line, err.message);
 *           return 1;
 *       }
 *       ... for each scene.objects[i]: r = scene.render; r.model = o->model;
 *           r.shading = o->shading; phong_draw(&t, &o->mesh, &o->material,
 *           &scene.lighting, &r, NULL);
 *       phong_scene_free(&scene);
 *
 *   Define PHONG_SCENE_STATIC (or PHONG_STATIC) to make the functions static.
 *
 * THE SCENE FORMAT
 *   A scene is a text file of lines. '#' starts a comment that runs to the end
 *   of the line; blank lines are ignored; tokens are separated by spaces or
 *   tabs; \r\n line ends are fine, and so is a UTF-8 byte order mark at the
 *   start. Every line starts with a keyword. Most
 *   keywords take options: an option is a word followed by a fixed number of
 *   values; options may come in any order and are applied left to right.
 *   Numbers are decimal (2, -0.5, 1e-3) and lie in [-1e6, 1e6]; angles are in
 *   degrees; colours are linear RGB (usually 0..1). Settings may appear
 *   anywhere, the last one wins; lights, materials and objects are taken in
 *   file order, and a material must be defined above the objects using it.
 *
 *   Image and camera
 *     size W H                   image size in pixels, 1..16384     [640 480]
 *     background R G B [A]       colour the image is cleared to, and
 *                                its alpha in [0, 1] (0: transparent
 *                                where no object covers)            [0 0 0 1]
 *     srgb on|off                sRGB-encode the 8-bit output        [on]
 *     samples N                  samples per pixel: 1, 4, 8 or 16; above 1
 *                                the image is multisampled and resolved [1]
 *     camera OPTIONS             several camera lines add up:
 *       eye X Y Z                camera position                    [0 0 5]
 *       center X Y Z             the point looked at                [0 0 0]
 *       up X Y Z                 up direction                       [0 1 0]
 *       fovy DEG                 perspective, vertical field of view [45]
 *       ortho H                  orthographic instead: H world units tall
 *                                (width H * W / H_pixels); fovy switches back
 *       near N                   near plane distance, > 0           [0.1]
 *       far F                    far plane distance, > near         [100]
 *       fit                      frame the objects instead: eye, center, near
 *                                and far worked out from their box (each
 *                                object's mesh through its model matrix) by
 *                                phong_camera_fit, so none of the four may be
 *                                given; perspective (fovy) only
 *       yaw DEG, pitch DEG       with fit: the direction the camera looks
 *                                from, turned about y and raised (pitch in
 *                                (-90, 90)); 0 0 looks down -Z       [0 0]
 *       margin M                 with fit: the part of each half of the
 *                                image left free, in [0, 1)          [0.05]
 *
 *   Rendering
 *     shading flat|gouraud|phong       default shading of objects   [phong]
 *     cull none|back|front             face culling                 [none]
 *     interpolation perspective|affine perspective-correct or screen-affine
 *
 *   Lighting environment
 *     ambient R G B              ambient intensity Ia               [0 0 0]
 *     viewer local|infinite      viewer model of the specular term  [local]
 *     specular reflect|blinn     (r.v)^m of EQ 6, or Blinn's (n.h)^m [reflect]
 *     two_sided on|off           light back faces with -n           [off]
 *
 *   Lights (world space; at most 1024)
 *     light directional dir X Y Z [color R G B] [intensity I]
 *     light point pos X Y Z [color R G B] [intensity I] [axis X Y Z]
 *                 [spot EXP] [cone DEG] [atten A | atten_quadratic C1 C2 C3]
 *       dir X Y Z                direction from the scene TOWARD the light,
 *                                nonzero (required for directional)
 *       pos X Y Z                light position (required for point)
 *       color R G B              c                                  [1 1 1]
 *       intensity I              I, >= 0; the light delivers Ij = I c [1]
 *       axis X Y Z               spot/cone axis, from the light outward,
 *                                nonzero (required with spot or cone)
 *       spot EXP                 EQ 7: Ij *= (cos a)^EXP, EXP >= 0
 *       cone DEG                 EQ 8-9: Ij = 0 outside the half-angle DEG
 *                                (0..180, boundary included)
 *       atten A                  EQ 10: f(D) = min(1, A / D), A >= 0
 *       atten_quadratic C1 C2 C3 EQ 11: f(D) = min(1, 1 / (C1 + C2 D + C3 D^2)),
 *                                each >= 0
 *     spot, cone and one of the attenuations compose on one point light.
 *
 *   Materials
 *     material NAME OPTIONS      defines (or redefines) NAME for the objects below
 *       from NAME                start from that material (else from default)
 *       cd R G B                 diffuse colour Cd, >= 0
 *       cs R G B                 specular colour Cs, >= 0
 *       m M                      specular exponent, >= 0
 *       ka K | kd K | ks K       the coefficients, >= 0
 *     Predefined: copper, plastic, pottery (the course's Table 1) and default
 *     (cd .8 .8 .8, cs 1 1 1, m 20), all with ka .4, kd .6, ks .4.
 *     Names are 1..63 characters without spaces; at most 1024 materials
 *     besides the 4 predefined ones.
 *
 *   Objects (at most 4096; their vertices together at most 8M)
 *     sphere [segments N] [rings N]  unit sphere at the origin      [32 16]
 *                                    (segments 3..4096, rings 2..4096)
 *     cube                           the cube [-1, 1]^3
 *     plane [cells NX NY]            the square [-1, 1]^2 in z = 0, facing +z [1 1]
 *                                    (1..4096 cells each way)
 *     torus [major R] [minor r] [segments N] [rings N]
 *                                    torus around the y axis     [1 0.25 48 16]
 *                                    (R, r > 0; segments and rings 3..4096)
 *     mesh FILE [...]                a Wavefront OBJ; FILE (no spaces) is
 *                                    relative to the scene file's directory
 *                                    unless it starts with '/'. With no
 *                                    material (material, cd, cs, m, ka, kd,
 *                                    ks), its MTL materials: one object per
 *                                    usemtl group (phong_obj_load_model), a
 *                                    group without one in the default
 *                                    material; else one object in that one
 *                                    (phong_obj_load)
 *     and, for every object:
 *       material NAME            the object's material                [default]
 *       cd, cs, m, ka, kd, ks    change one value of the object's material
 *       pos X Y Z                translation                         [0 0 0]
 *       scale S | scale SX SY SZ scale factors, |S| >= 1e-6           [1]
 *       rotate DEG AX AY AZ      rotation about a nonzero axis, counter-
 *                                clockwise looking down the axis; repeatable,
 *                                applied in the order written
 *       shading flat|gouraud|phong   this object's shading (else the default)
 *     The model matrix is translate(pos) * rotate_n * ... * rotate_1 * scale.
 *
 *   Example
 *     size 320 240
 *     camera eye 0 1 5 center 0 0 0 fovy 40
 *     ambient 0.2 0.2 0.2
 *     light directional dir 1 1 1 intensity 0.8
 *     light point pos 0 3 2 spot 20 axis 0 -1 -0.5 cone 30 atten_quadratic 1 0.1 0.02
 *     material red from plastic cd 0.8 0.1 0.1
 *     sphere segments 48 rings 24 material red pos -1.2 0 0
 *     torus material copper pos 1.2 0 0 rotate 60 1 0 0 shading gouraud
 *     plane cells 8 8 material pottery rotate -90 1 0 0 scale 4 pos 0 -1 0
 *
 * ERRORS
 *   The parse functions return a phong_error (PHONG_ERROR_FORMAT for syntax,
 *   others from phong_obj_load or the mesh generators) and fill a phong_scene_error
 *   with the file, the 1-based line and what was expected, e.g.
 *   "scenes/a.scene:12: expected a number after 'intensity'". An error inside
 *   an OBJ file names that file and its line. Any input is safe: nothing is
 *   read outside the buffer, every count is bounded; phong_scene_parse()
 *   touches no file unless options->load_mesh does.
 */
#ifndef PHONG_SCENE_FILE_H
#define PHONG_SCENE_FILE_H

#include <stddef.h>

#include "phong.h"

#if defined(PHONG_SCENE_STATIC) || defined(PHONG_STATIC)
#if defined(__GNUC__) || defined(__clang__)
#define PHONG_SCENEDEF static __attribute__((unused))
#else
#define PHONG_SCENEDEF static
#endif
#else
#define PHONG_SCENEDEF extern
#endif

#define PHONG_SCENE_MAX_LIGHTS    1024
#define PHONG_SCENE_MAX_MATERIALS 1024
#define PHONG_SCENE_MAX_OBJECTS   4096
#define PHONG_SCENE_MAX_VERTICES  (8L << 20)
#define PHONG_SCENE_MAX_FILE      ((size_t)64 << 20)
#define PHONG_SCENE_MAX_NUMBER    1e6f

#ifdef __cplusplus
extern "C" {
#endif

/* Room for any file name the parser makes: a mesh path joins a base directory
 * and a FILE of at most 4096 bytes each. Longer names (only a caller's own
 * scene name can be) are cut, ending in "...". */
#define PHONG_SCENE_MAX_PATH (4096 + 1 + 4096)

typedef struct phong_scene_error {
    char file[PHONG_SCENE_MAX_PATH + 1]; /* the scene file, or the OBJ file the error is in */
    int line;                            /* 1-based; 0 when the error is not about one line */
    char message[256];                   /* what was expected */
} phong_scene_error;

typedef enum phong_scene_shape {
    PHONG_SCENE_SPHERE = 0,
    PHONG_SCENE_CUBE = 1,
    PHONG_SCENE_PLANE = 2,
    PHONG_SCENE_TORUS = 3,
    PHONG_SCENE_MESH = 4
} phong_scene_shape;

typedef struct phong_scene_object {
    phong_scene_shape shape;
    phong_mesh mesh; /* empty (no triangles) for a mesh that was not loaded */
    phong_mat4 model;
    phong_material material;
    phong_shading shading; /* resolved: the object's own, else the scene's */
    int line;              /* the line that defined the object */
    char *path;            /* PHONG_SCENE_MESH: FILE joined to the base directory */
    /* Nonzero: mesh holds the arrays of an earlier object of the same path
     * (each file is loaded once per scene); phong_scene_free frees them once. */
    int shares_mesh;
    float major, minor; /* PHONG_SCENE_TORUS: its radii (before the model matrix) */
    /* A mesh drawn in its file's materials is one object a usemtl group:
     * mesh is group `group` of obj_model (the object of group 0 frees it), and
     * unlit says its material is MTL's illum 0, the colour Kd unlit: draw
     * it with ambient 1 and no lights. */
    phong_obj_model *obj_model;
    int group, unlit;
} phong_scene_object;

typedef struct phong_scene {
    int width, height;
    phong_vec3 background;
    float background_alpha; /* in [0, 1] */
    int srgb;
    int samples; /* per pixel: 1 (no multisampling), 4, 8 or 16 */
    /* The camera as written; render.view and render.projection are made from it. */
    phong_vec3 eye, center, up;
    int orthographic;
    float fovy_degrees, ortho_height, znear, zfar;
    int fit; /* camera fit: eye, center, near, far made from the objects' box */
    float fit_yaw_degrees, fit_pitch_degrees, fit_margin;
    /* view, projection, shading (the default), cull, flags; model is zero. */
    phong_render render;
    /* ambient, viewer, specular, two_sided; lights = the array below; eye and
     * view_direction are set from the camera (phong_draw does not need them). */
    phong_lighting lighting;
    phong_light *lights;
    int light_count;
    phong_scene_object *objects;
    int object_count;
    /* What the mesh files' materials hold and the draw does not (maps,
     * transparency, ...; see phong_obj_model): their count, and the files'
     * lists, "a.obj: map_Kd x2; b.obj: ..." (cut short with "..."). */
    int unsupported;
    char unsupported_list[256];
} phong_scene;

/* Loads the mesh file `path` into *mesh. On failure, fill err->file and
 * err->line to point into the mesh file, or leave err->file empty to have the
 * error reported at the scene line as "mesh 'FILE': message". */
typedef phong_error (*phong_scene_mesh_loader)(void *user, const char *path, phong_mesh *mesh,
                                               phong_scene_error *err);
/* The same for a mesh with its materials (phong_obj_model), errors alike. */
typedef phong_error (*phong_scene_model_loader)(void *user, const char *path,
                                                phong_obj_model *model, phong_scene_error *err);

typedef struct phong_scene_options {
    const char *base_dir; /* mesh FILEs are relative to it; NULL or "": as written */
    /* NULL: mesh objects keep their path and an empty mesh. Called once per
     * distinct path: later objects of the same path share that mesh. */
    phong_scene_mesh_loader load_mesh;
    /* NULL: every mesh object is loaded by load_mesh, in one material. Else
     * a mesh object that names no material is loaded by it, in its own. */
    phong_scene_model_loader load_model;
    void *user;        /* passed to load_mesh and load_model */
    long max_vertices; /* budget for all objects; 0: PHONG_SCENE_MAX_VERTICES */
} phong_scene_options;

/* Parses len bytes of scene text (no NUL needed). name is the file name used in
 * errors (NULL: "<scene>"); options may be NULL. On failure *scene is zeroed. */
PHONG_SCENEDEF phong_error phong_scene_parse(const char *text, size_t len, const char *name,
                                             const phong_scene_options *options, phong_scene *scene,
                                             phong_scene_error *err);
/* Reads the file at path; meshes are loaded with phong_scene_obj_loader
 * relative to the file's directory. */
PHONG_SCENEDEF phong_error phong_scene_load(const char *path, phong_scene *scene,
                                            phong_scene_error *err);
/* The loaders phong_scene_load uses: phong_obj_load and phong_obj_load_model
 * (user is unused). */
PHONG_SCENEDEF phong_error phong_scene_obj_loader(void *user, const char *path, phong_mesh *mesh,
                                                  phong_scene_error *err);
PHONG_SCENEDEF phong_error phong_scene_obj_model_loader(void *user, const char *path,
                                                        phong_obj_model *model,
                                                        phong_scene_error *err);
/* Frees the meshes, paths, lights and objects; zeroes *scene. */
PHONG_SCENEDEF void phong_scene_free(phong_scene *scene);

#ifdef __cplusplus
}
#endif
#endif /* PHONG_SCENE_FILE_H */

#ifdef PHONG_SCENE_IMPLEMENTATION
#ifndef PHONG_SCENE__IMPLEMENTED
#define PHONG_SCENE__IMPLEMENTED

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if defined(__GNUC__) || defined(__clang__)
#define PHONG_SCENE__FN           static __attribute__((unused))
#define PHONG_SCENE__PRINTF(a, b) __attribute__((format(printf, a, b)))
#else
#define PHONG_SCENE__FN static
#define PHONG_SCENE__PRINTF(a, b)
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* default, copper, plastic, pottery: not counted in PHONG_SCENE_MAX_MATERIALS */
#define PHONG_SCENE__PREDEFINED 4

typedef struct phong_scene__material {
    char name[64];
    phong_material m;
} phong_scene__material;

typedef struct phong_scene__parser {
    const char *file;
    int line;
    phong_scene_error *err;
    const phong_scene_options *opt;
    phong_scene *sc;
    const char *s, *e;         /* the rest of the current line */
    const char *num_s, *num_e; /* the last number read, as written (for messages) */
    char num_show[48];
    phong_scene__material *mats;
    int nmat, cap_mat;
    int cap_lights, cap_objects;
    long vertices, max_vertices;
    int camera_line;
    int camera_placed; /* eye, center, near or far given: not with fit */
    int fit_option;    /* yaw, pitch or margin given: only with fit */
    int default_shading_set;
} phong_scene__parser;

PHONG_SCENE__FN phong_error phong_scene__fail(phong_scene__parser *p, phong_error code,
                                              const char *fmt, ...) PHONG_SCENE__PRINTF(3, 4);

/* err->file = name, whole when it fits (every name the parser makes does). */
PHONG_SCENE__FN void phong_scene__set_file(phong_scene_error *err, const char *name) {
    size_t n = strlen(name), room = sizeof err->file - 1;
    if (n <= room) {
        memcpy(err->file, name, n + 1);
        return;
    }
    memcpy(err->file, name, room - 3);
    memcpy(err->file + room - 3, "...", 4);
}

PHONG_SCENE__FN phong_error phong_scene__fail(phong_scene__parser *p, phong_error code,
                                              const char *fmt, ...) {
    if (p->err) {
        va_list ap;
        phong_scene__set_file(p->err, p->file);
        p->err->line = p->line;
        va_start(ap, fmt);
        vsnprintf(p->err->message, sizeof p->err->message, fmt, ap);
        va_end(ap);
    }
    return code;
}

/* A printable copy of a token for messages: at most 40 bytes, others as '?'. */
PHONG_SCENE__FN const char *phong_scene__show(const char *s, const char *e, char *buf, size_t n) {
    size_t i = 0, max = n - 1 < 40 ? n - 1 : 40;
    for (; s < e && i < max; s++, i++)
        buf[i] = (char)((*s >= 0x20 && *s < 0x7f) ? *s : '?');
    if (s < e && i >= 3)
        buf[i - 3] = buf[i - 2] = buf[i - 1] = '.';
    buf[i] = '\0';
    return buf;
}

PHONG_SCENE__FN int phong_scene__space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/* Next token of the current line; 0 at the end of the line. */
PHONG_SCENE__FN int phong_scene__token(phong_scene__parser *p, const char **ts, const char **te) {
    const char *c = p->s;
    while (c < p->e && phong_scene__space(*c))
        c++;
    if (c == p->e) {
        p->s = c;
        return 0;
    }
    *ts = c;
    while (c < p->e && !phong_scene__space(*c))
        c++;
    *te = c;
    p->s = c;
    return 1;
}

PHONG_SCENE__FN int phong_scene__is(const char *s, const char *e, const char *word) {
    size_t n = strlen(word);
    return (size_t)(e - s) == n && memcmp(s, word, n) == 0;
}

/* Reads one number after option/keyword `after`. */
PHONG_SCENE__FN phong_error phong_scene__number(phong_scene__parser *p, const char *after,
                                                float *out) {
    const char *ts, *te;
    char show[48];
    float f = 0.0f;
    int r;
    if (!phong_scene__token(p, &ts, &te))
        return phong_scene__fail(p, PHONG_ERROR_FORMAT, "expected a number after '%s'", after);
    p->num_s = ts;
    p->num_e = te;
    r = phong_parse_float(ts, te, &f);
    if (r == 0)
        return phong_scene__fail(p, PHONG_ERROR_FORMAT, "expected a number after '%s', got '%s'",
                                 after, phong_scene__show(ts, te, show, sizeof show));
    if (r < 0 || !(f >= -PHONG_SCENE_MAX_NUMBER && f <= PHONG_SCENE_MAX_NUMBER))
        return phong_scene__fail(p, PHONG_ERROR_FORMAT,
                                 "number '%s' after '%s' is out of range [-1e6, 1e6]",
                                 phong_scene__show(ts, te, show, sizeof show), after);
    *out = f;
    return PHONG_OK;
}

/* The last number read as it was written: "180.0001", not the float's "180". */
PHONG_SCENE__FN const char *phong_scene__as_written(phong_scene__parser *p) {
    return phong_scene__show(p->num_s, p->num_e, p->num_show, sizeof p->num_show);
}

PHONG_SCENE__FN phong_error phong_scene__numbers(phong_scene__parser *p, const char *after, int n,
                                                 float *out) {
    int i;
    for (i = 0; i < n; i++) {
        const char *save = p->s, *ts, *te;
        phong_error r;
        if (n > 1 && !phong_scene__token(p, &ts, &te))
            return phong_scene__fail(p, PHONG_ERROR_FORMAT, "expected %d numbers after '%s'", n,
                                     after);
        p->s = save;
        r = phong_scene__number(p, after, &out[i]);
        if (r != PHONG_OK)
            return r;
    }
    return PHONG_OK;
}

PHONG_SCENE__FN phong_error phong_scene__vec3(phong_scene__parser *p, const char *after,
                                              phong_vec3 *v) {
    float f[3];
    phong_error r = phong_scene__numbers(p, after, 3, f);
    if (r == PHONG_OK)
        *v = phong_v3(f[0], f[1], f[2]);
    return r;
}

PHONG_SCENE__FN phong_error phong_scene__nonneg(phong_scene__parser *p, const char *after,
                                                float *out) {
    phong_error r = phong_scene__number(p, after, out);
    if (r == PHONG_OK && !(*out >= 0.0f))
        return phong_scene__fail(p, PHONG_ERROR_FORMAT, "'%s' must be >= 0, got %s", after,
                                 phong_scene__as_written(p));
    return r;
}

PHONG_SCENE__FN phong_error phong_scene__color(phong_scene__parser *p, const char *after,
                                               phong_vec3 *v) {
    phong_error r = phong_scene__vec3(p, after, v);
    if (r == PHONG_OK && !(v->x >= 0.0f && v->y >= 0.0f && v->z >= 0.0f))
        return phong_scene__fail(p, PHONG_ERROR_FORMAT, "'%s' needs 3 numbers >= 0", after);
    return r;
}

/* Whether the token [s, e) is a number (of a float's range or not). */
PHONG_SCENE__FN int phong_scene__is_number(const char *s, const char *e) {
    float f;
    return phong_parse_float(s, e, &f) != 0;
}

/* background R G B [A]: the alpha when a number follows, in [0, 1]. */
PHONG_SCENE__FN phong_error phong_scene__background(phong_scene__parser *p, phong_scene *sc) {
    const char *ts, *te, *save;
    phong_error r = phong_scene__color(p, "background", &sc->background);
    save = p->s;
    if (r != PHONG_OK || !phong_scene__token(p, &ts, &te) || !phong_scene__is_number(ts, te)) {
        p->s = save;
        return r;
    }
    p->s = save;
    r = phong_scene__number(p, "background", &sc->background_alpha);
    if (r == PHONG_OK && !(sc->background_alpha >= 0.0f && sc->background_alpha <= 1.0f))
        return phong_scene__fail(p, PHONG_ERROR_FORMAT,
                                 "the alpha of 'background' must be in [0, 1], got %s",
                                 phong_scene__as_written(p));
    return r;
}

PHONG_SCENE__FN phong_error phong_scene__nonzero(phong_scene__parser *p, const char *after,
                                                 phong_vec3 *v) {
    phong_error r = phong_scene__vec3(p, after, v);
    if (r == PHONG_OK && v->x == 0.0f && v->y == 0.0f && v->z == 0.0f)
        return phong_scene__fail(p, PHONG_ERROR_FORMAT, "'%s' needs a nonzero vector", after);
    return r;
}

PHONG_SCENE__FN phong_error phong_scene__int(phong_scene__parser *p, const char *after, int lo,
                                             int hi, int *out) {
    const char *ts, *te, *c;
    char show[48];
    long v = 0;
    int neg = 0;
    if (!phong_scene__token(p, &ts, &te))
        return phong_scene__fail(p, PHONG_ERROR_FORMAT, "expected an integer after '%s'", after);
    c = ts;
    if (c < te && (*c == '-' || *c == '+'))
        neg = *c++ == '-';
    if (c == te)
        return phong_scene__fail(p, PHONG_ERROR_FORMAT, "expected an integer after '%s', got '%s'",
                                 after, phong_scene__show(ts, te, show, sizeof show));
    for (; c < te; c++) {
        if (*c < '0' || *c > '9')
            return phong_scene__fail(p, PHONG_ERROR_FORMAT,
                                     "expected an integer after '%s', got '%s'", after,
                                     phong_scene__show(ts, te, show, sizeof show));
        if (v < 100000000L)
            v = v * 10 + (*c - '0');
    }
    if (neg)
        v = -v;
    if (v < lo || v > hi)
        return phong_scene__fail(p, PHONG_ERROR_FORMAT, "'%s' must be in %d..%d, got '%s'", after,
                                 lo, hi, phong_scene__show(ts, te, show, sizeof show));
    *out = (int)v;
    return PHONG_OK;
}

/* One of the words of the NULL-terminated list; *out is its position. */
PHONG_SCENE__FN phong_error phong_scene__choice(phong_scene__parser *p, const char *after,
                                                const char *const *words, const char *expected,
                                                int *out) {
    const char *ts, *te;
    char show[48];
    int i;
    if (!phong_scene__token(p, &ts, &te))
        return phong_scene__fail(p, PHONG_ERROR_FORMAT, "expected %s after '%s'", expected, after);
    for (i = 0; words[i]; i++) {
        if (phong_scene__is(ts, te, words[i])) {
            *out = i;
            return PHONG_OK;
        }
    }
    return phong_scene__fail(p, PHONG_ERROR_FORMAT, "expected %s after '%s', got '%s'", expected,
                             after, phong_scene__show(ts, te, show, sizeof show));
}

PHONG_SCENE__FN phong_error phong_scene__onoff(phong_scene__parser *p, const char *after,
                                               int *out) {
    static const char *const words[] = {"off", "on", NULL};
    return phong_scene__choice(p, after, words, "on or off", out);
}

PHONG_SCENE__FN phong_error phong_scene__shading(phong_scene__parser *p, phong_shading *out) {
    static const char *const words[] = {"flat", "gouraud", "phong", NULL};
    static const phong_shading modes[] = {PHONG_SHADING_FLAT, PHONG_SHADING_GOURAUD,
                                          PHONG_SHADING_PHONG};
    int i = 0;
    phong_error r = phong_scene__choice(p, "shading", words, "flat, gouraud or phong", &i);
    if (r == PHONG_OK)
        *out = modes[i];
    return r;
}

/* samples N: the counts the rasterizer offers; the value as written in the message. */
PHONG_SCENE__FN phong_error phong_scene__samples(phong_scene__parser *p, int *out) {
    const char *save = p->s, *ts = save, *te = save;
    char show[48];
    int v = 0;
    phong_error r = phong_scene__int(p, "samples", INT_MIN, INT_MAX, &v);
    if (r != PHONG_OK)
        return r;
    if (v == 1 || v == 4 || v == 8 || v == 16) {
        *out = v;
        return PHONG_OK;
    }
    p->s = save;
    phong_scene__token(p, &ts, &te);
    return phong_scene__fail(p, PHONG_ERROR_FORMAT, "'samples' must be 1, 4, 8 or 16, got '%s'",
                             phong_scene__show(ts, te, show, sizeof show));
}

/* The line must end here. */
PHONG_SCENE__FN phong_error phong_scene__end(phong_scene__parser *p, const char *after) {
    const char *ts, *te;
    char show[48];
    if (phong_scene__token(p, &ts, &te))
        return phong_scene__fail(p, PHONG_ERROR_FORMAT, "unexpected '%s' after '%s'",
                                 phong_scene__show(ts, te, show, sizeof show), after);
    return PHONG_OK;
}

/* Edit distance of [a, a + na) and [b, b + nb) (insert, delete, replace a
 * character), for words of up to 31 characters; 99 for longer ones. */
PHONG_SCENE__FN int phong_scene__distance(const char *a, size_t na, const char *b, size_t nb) {
    int row[32], i, j;
    if (na > 31 || nb > 31)
        return 99;
    for (j = 0; j <= (int)nb; j++)
        row[j] = j;
    for (i = 1; i <= (int)na; i++) {
        int diag = row[0];
        row[0] = i;
        for (j = 1; j <= (int)nb; j++) {
            int up = row[j], best = diag + (a[i - 1] != b[j - 1]);
            best = up + 1 < best ? up + 1 : best;
            best = row[j - 1] + 1 < best ? row[j - 1] + 1 : best;
            diag = up;
            row[j] = best;
        }
    }
    return row[nb];
}

/* The word of `known` (words separated by spaces) nearest to [ts, te) when it
 * is near enough to be a misspelling (at most 2 edits, fewer than half its
 * letters); its length to *n. NULL when none is. */
PHONG_SCENE__FN const char *phong_scene__nearest(const char *ts, const char *te, const char *known,
                                                 size_t *n) {
    const char *best = NULL, *w = known;
    int bd = 3;
    while (*w) {
        size_t wl = strcspn(w, " ");
        int d = phong_scene__distance(ts, (size_t)(te - ts), w, wl);
        if (d < bd && 2 * (size_t)d < wl) {
            bd = d;
            best = w;
            *n = wl;
        }
        w += wl;
        w += *w == ' ';
    }
    return best;
}

/* `known` (words separated by spaces) as "a, b, c" into buf. */
PHONG_SCENE__FN const char *phong_scene__list(const char *known, char *buf, size_t n) {
    size_t i = 0;
    for (; *known && i + 3 < n; known++) {
        if (*known == ' ')
            buf[i++] = ',';
        buf[i++] = *known;
    }
    buf[i] = '\0';
    return buf;
}

/* An unknown word [ts, te) where one of `known` was expected: the nearest
 * one when it looks misspelt, else what is allowed. */
PHONG_SCENE__FN phong_error phong_scene__unknown(phong_scene__parser *p, const char *ts,
                                                 const char *te, const char *what,
                                                 const char *known) {
    char show[48], list[200];
    size_t n = 0;
    const char *near = phong_scene__nearest(ts, te, known, &n);
    phong_scene__show(ts, te, show, sizeof show);
    if (near)
        return phong_scene__fail(p, PHONG_ERROR_FORMAT, "%s '%s' (did you mean '%.*s'?)", what,
                                 show, (int)n, near);
    return phong_scene__fail(p, PHONG_ERROR_FORMAT, "%s '%s' (known: %s)", what, show,
                             phong_scene__list(known, list, sizeof list));
}

PHONG_SCENE__FN phong_error phong_scene__unknown_option(phong_scene__parser *p, const char *ts,
                                                        const char *te, const char *what,
                                                        const char *known) {
    char show[48], head[80], list[160];
    size_t n = 0;
    const char *near = phong_scene__nearest(ts, te, known, &n);
    phong_scene__show(ts, te, show, sizeof show);
    if (near)
        return phong_scene__fail(p, PHONG_ERROR_FORMAT,
                                 "unknown option '%s' for '%s' (did you mean '%.*s'?)", show, what,
                                 (int)n, near);
    snprintf(head, sizeof head, "unknown option '%s' for '%s'", show, what);
    return phong_scene__fail(p, PHONG_ERROR_FORMAT, "%s (%s takes: %s)", head, what,
                             phong_scene__list(known, list, sizeof list));
}

PHONG_SCENE__FN phong_scene__material *phong_scene__find_material(phong_scene__parser *p,
                                                                  const char *s, const char *e) {
    int i;
    for (i = p->nmat - 1; i >= 0; i--) {
        if (phong_scene__is(s, e, p->mats[i].name))
            return &p->mats[i];
    }
    return NULL;
}

/* "default" is added first and never removed, so it is always there. */
PHONG_SCENE__FN phong_material phong_scene__default_material(phong_scene__parser *p) {
    static const char name[] = "default";
    phong_scene__material *m = phong_scene__find_material(p, name, name + sizeof name - 1);
    return m ? m->m : phong_material_make(phong_v3(0.8f, 0.8f, 0.8f), phong_v3(1, 1, 1), 20.0f);
}

PHONG_SCENE__FN phong_error phong_scene__add_material(phong_scene__parser *p, const char *name,
                                                      size_t n, phong_material m) {
    phong_scene__material *slot = phong_scene__find_material(p, name, name + n);
    if (!slot) {
        if (p->nmat >= PHONG_SCENE_MAX_MATERIALS + PHONG_SCENE__PREDEFINED)
            return phong_scene__fail(p, PHONG_ERROR_BAD_SIZE, "more than %d materials",
                                     PHONG_SCENE_MAX_MATERIALS);
        if (p->nmat == p->cap_mat) {
            int ncap = p->cap_mat ? p->cap_mat * 2 : 16;
            phong_scene__material *nm = (phong_scene__material *)realloc(
                p->mats, (size_t)ncap * sizeof(phong_scene__material));
            if (!nm)
                return phong_scene__fail(p, PHONG_ERROR_OUT_OF_MEMORY, "out of memory");
            p->mats = nm;
            p->cap_mat = ncap;
        }
        slot = &p->mats[p->nmat++];
        memcpy(slot->name, name, n);
        slot->name[n] = '\0';
    }
    slot->m = m;
    return PHONG_OK;
}

/* A material option (cd cs m ka kd ks) at token [ts, te); 1 if it was one. */
PHONG_SCENE__FN int phong_scene__material_option(phong_scene__parser *p, const char *ts,
                                                 const char *te, phong_material *m,
                                                 phong_error *r) {
    if (phong_scene__is(ts, te, "cd"))
        *r = phong_scene__color(p, "cd", &m->cd);
    else if (phong_scene__is(ts, te, "cs"))
        *r = phong_scene__color(p, "cs", &m->cs);
    else if (phong_scene__is(ts, te, "m"))
        *r = phong_scene__nonneg(p, "m", &m->m);
    else if (phong_scene__is(ts, te, "ka"))
        *r = phong_scene__nonneg(p, "ka", &m->ka);
    else if (phong_scene__is(ts, te, "kd"))
        *r = phong_scene__nonneg(p, "kd", &m->kd);
    else if (phong_scene__is(ts, te, "ks"))
        *r = phong_scene__nonneg(p, "ks", &m->ks);
    else
        return 0;
    return 1;
}

/* A material name token after `after`: copies the material into *m. */
PHONG_SCENE__FN phong_error phong_scene__material_ref(phong_scene__parser *p, const char *after,
                                                      phong_material *m) {
    const char *ts, *te;
    phong_scene__material *found;
    if (!phong_scene__token(p, &ts, &te))
        return phong_scene__fail(p, PHONG_ERROR_FORMAT, "expected a material name after '%s'",
                                 after);
    found = phong_scene__find_material(p, ts, te);
    if (!found) { /* the names defined so far, in order */
        char known[200];
        size_t k = 0;
        int i;
        for (i = 0; i < p->nmat && k + 1 < sizeof known; i++)
            k += (size_t)snprintf(known + k, sizeof known - k, "%s%s", i ? " " : "",
                                  p->mats[i].name);
        return phong_scene__unknown(p, ts, te, "unknown material", known);
    }
    *m = found->m;
    return PHONG_OK;
}

PHONG_SCENE__FN phong_error phong_scene__material_line(phong_scene__parser *p) {
    const char *ns, *ne, *ts, *te;
    char show[48];
    phong_material m = phong_scene__default_material(p);
    phong_error r = PHONG_OK;
    if (!phong_scene__token(p, &ns, &ne))
        return phong_scene__fail(p, PHONG_ERROR_FORMAT, "expected a name after 'material'");
    if (ne - ns > 63)
        return phong_scene__fail(p, PHONG_ERROR_FORMAT,
                                 "material name '%s' is longer than 63 characters",
                                 phong_scene__show(ns, ne, show, sizeof show));
    while (phong_scene__token(p, &ts, &te)) {
        if (phong_scene__is(ts, te, "from"))
            r = phong_scene__material_ref(p, "from", &m);
        else if (!phong_scene__material_option(p, ts, te, &m, &r))
            return phong_scene__unknown_option(p, ts, te, "material", "from cd cs m ka kd ks");
        if (r != PHONG_OK)
            return r;
    }
    return phong_scene__add_material(p, ns, (size_t)(ne - ns), m);
}

PHONG_SCENE__FN phong_error phong_scene__light_line(phong_scene__parser *p) {
    static const char *const types[] = {"directional", "point", NULL};
    const char *ts, *te;
    char show[48];
    int type = 0, have_dir = 0, have_pos = 0, have_axis = 0, have_atten = 0, have_quad = 0;
    int spot = 0, cone = 0;
    phong_vec3 dir = phong_v3(0, 0, 0), pos = phong_v3(0, 0, 0), axis = phong_v3(0, 0, 0);
    phong_vec3 color = phong_v3(1, 1, 1);
    float intensity = 1.0f, exponent = 0.0f, cone_deg = 0.0f, atten = 0.0f, c[3] = {0, 0, 0};
    phong_light l;
    phong_error r = phong_scene__choice(p, "light", types, "directional or point", &type);
    if (r != PHONG_OK)
        return r;
    while (phong_scene__token(p, &ts, &te)) {
        int point_only = 0;
        if (phong_scene__is(ts, te, "dir")) {
            if (type != 0)
                return phong_scene__fail(p, PHONG_ERROR_FORMAT,
                                         "'dir' is for directional lights; use 'pos'");
            r = phong_scene__nonzero(p, "dir", &dir);
            have_dir = 1;
        } else if (phong_scene__is(ts, te, "pos")) {
            if (type != 1)
                return phong_scene__fail(p, PHONG_ERROR_FORMAT,
                                         "'pos' is for point lights; use 'dir'");
            r = phong_scene__vec3(p, "pos", &pos);
            have_pos = 1;
        } else if (phong_scene__is(ts, te, "color")) {
            r = phong_scene__color(p, "color", &color);
        } else if (phong_scene__is(ts, te, "intensity")) {
            r = phong_scene__nonneg(p, "intensity", &intensity);
        } else if (phong_scene__is(ts, te, "axis")) {
            point_only = 1;
            r = phong_scene__nonzero(p, "axis", &axis);
            have_axis = 1;
        } else if (phong_scene__is(ts, te, "spot")) {
            point_only = 1;
            r = phong_scene__nonneg(p, "spot", &exponent);
            spot = 1;
        } else if (phong_scene__is(ts, te, "cone")) {
            point_only = 1;
            r = phong_scene__nonneg(p, "cone", &cone_deg);
            if (r == PHONG_OK && cone_deg > 180.0f)
                return phong_scene__fail(p, PHONG_ERROR_FORMAT,
                                         "'cone' must be in [0, 180] degrees, got %s",
                                         phong_scene__as_written(p));
            cone = 1;
        } else if (phong_scene__is(ts, te, "atten")) {
            point_only = 1;
            r = phong_scene__nonneg(p, "atten", &atten);
            have_atten = 1;
        } else if (phong_scene__is(ts, te, "atten_quadratic")) {
            int i;
            point_only = 1;
            for (i = 0; i < 3 && r == PHONG_OK; i++)
                r = phong_scene__nonneg(p, "atten_quadratic", &c[i]);
            have_quad = 1;
        } else {
            return phong_scene__unknown_option(
                p, ts, te, "light", "dir pos color intensity axis spot cone atten atten_quadratic");
        }
        if (point_only && type != 1)
            return phong_scene__fail(p, PHONG_ERROR_FORMAT, "'%s' needs a point light",
                                     phong_scene__show(ts, te, show, sizeof show));
        if (r != PHONG_OK)
            return r;
    }
    if (type == 0 && !have_dir)
        return phong_scene__fail(p, PHONG_ERROR_FORMAT,
                                 "a directional light needs 'dir X Y Z' (toward the light)");
    if (type == 1 && !have_pos)
        return phong_scene__fail(p, PHONG_ERROR_FORMAT, "a point light needs 'pos X Y Z'");
    if ((spot || cone) && !have_axis)
        return phong_scene__fail(p, PHONG_ERROR_FORMAT, "a spot or cone light needs 'axis X Y Z'");
    if (have_atten && have_quad)
        return phong_scene__fail(p, PHONG_ERROR_FORMAT,
                                 "'atten' and 'atten_quadratic' exclude each other");
    if (type == 0) {
        l = phong_light_directional(dir, color, intensity);
    } else {
        l = phong_light_positional(pos, color, intensity);
        l.axis = axis;
        if (spot) {
            l.beam |= PHONG_BEAM_SPOT;
            l.spot_exponent = exponent;
        }
        if (cone) {
            l.beam |= PHONG_BEAM_CONE;
            l.cone_angle = (float)((double)cone_deg * (3.14159265358979323846 / 180.0));
        }
        if (have_atten) {
            l.attenuation = PHONG_ATTEN_INVERSE;
            l.atten = atten;
        }
        if (have_quad) {
            l.attenuation = PHONG_ATTEN_QUADRATIC;
            l.c1 = c[0];
            l.c2 = c[1];
            l.c3 = c[2];
        }
    }
    if (p->sc->light_count >= PHONG_SCENE_MAX_LIGHTS)
        return phong_scene__fail(p, PHONG_ERROR_BAD_SIZE, "more than %d lights",
                                 PHONG_SCENE_MAX_LIGHTS);
    if (p->sc->light_count == p->cap_lights) {
        int ncap = p->cap_lights ? p->cap_lights * 2 : 8;
        phong_light *nl = (phong_light *)realloc(p->sc->lights, (size_t)ncap * sizeof(phong_light));
        if (!nl)
            return phong_scene__fail(p, PHONG_ERROR_OUT_OF_MEMORY, "out of memory");
        p->sc->lights = nl;
        p->cap_lights = ncap;
    }
    {
        phong_lighting env;
        phong_material mat = phong_scene__default_material(p);
        memset(&env, 0, sizeof env);
        env.lights = &l;
        env.light_count = 1;
        r = phong_lighting_validate(&env, &mat);
        if (r != PHONG_OK)
            return phong_scene__fail(p, r, "%s", phong_error_string(r));
    }
    p->sc->lights[p->sc->light_count++] = l;
    return PHONG_OK;
}

PHONG_SCENE__FN phong_error phong_scene__camera_line(phong_scene__parser *p) {
    phong_scene *sc = p->sc;
    const char *ts, *te;
    phong_error r = PHONG_OK;
    p->camera_line = p->line;
    while (phong_scene__token(p, &ts, &te)) {
        if (phong_scene__is(ts, te, "eye")) {
            r = phong_scene__vec3(p, "eye", &sc->eye);
            p->camera_placed = 1;
        } else if (phong_scene__is(ts, te, "center")) {
            r = phong_scene__vec3(p, "center", &sc->center);
            p->camera_placed = 1;
        } else if (phong_scene__is(ts, te, "fit")) {
            sc->fit = 1;
        } else if (phong_scene__is(ts, te, "yaw")) {
            r = phong_scene__number(p, "yaw", &sc->fit_yaw_degrees);
            p->fit_option = 1;
        } else if (phong_scene__is(ts, te, "pitch")) {
            r = phong_scene__number(p, "pitch", &sc->fit_pitch_degrees);
            if (r == PHONG_OK && !(sc->fit_pitch_degrees > -90.0f && sc->fit_pitch_degrees < 90.0f))
                return phong_scene__fail(p, PHONG_ERROR_FORMAT,
                                         "'pitch' must be between -90 and 90 degrees, got %s",
                                         phong_scene__as_written(p));
            p->fit_option = 1;
        } else if (phong_scene__is(ts, te, "margin")) {
            r = phong_scene__number(p, "margin", &sc->fit_margin);
            if (r == PHONG_OK && !(sc->fit_margin >= 0.0f && sc->fit_margin < 1.0f))
                return phong_scene__fail(p, PHONG_ERROR_FORMAT,
                                         "'margin' must be in [0, 1), got %s",
                                         phong_scene__as_written(p));
            p->fit_option = 1;
        } else if (phong_scene__is(ts, te, "up")) {
            r = phong_scene__nonzero(p, "up", &sc->up);
        } else if (phong_scene__is(ts, te, "fovy")) {
            r = phong_scene__number(p, "fovy", &sc->fovy_degrees);
            if (r == PHONG_OK && !(sc->fovy_degrees > 0.0f && sc->fovy_degrees < 180.0f))
                return phong_scene__fail(p, PHONG_ERROR_FORMAT,
                                         "'fovy' must be between 0 and 180 degrees, got %s",
                                         phong_scene__as_written(p));
            sc->orthographic = 0;
        } else if (phong_scene__is(ts, te, "ortho")) {
            r = phong_scene__number(p, "ortho", &sc->ortho_height);
            if (r == PHONG_OK && !(sc->ortho_height > 0.0f))
                return phong_scene__fail(p, PHONG_ERROR_FORMAT, "'ortho' must be > 0, got %s",
                                         phong_scene__as_written(p));
            sc->orthographic = 1;
        } else if (phong_scene__is(ts, te, "near")) {
            r = phong_scene__number(p, "near", &sc->znear);
            p->camera_placed = 1;
            if (r == PHONG_OK && !(sc->znear > 0.0f))
                return phong_scene__fail(p, PHONG_ERROR_FORMAT, "'near' must be > 0, got %s",
                                         phong_scene__as_written(p));
        } else if (phong_scene__is(ts, te, "far")) {
            r = phong_scene__number(p, "far", &sc->zfar);
            p->camera_placed = 1;
            if (r == PHONG_OK && !(sc->zfar > 0.0f))
                return phong_scene__fail(p, PHONG_ERROR_FORMAT, "'far' must be > 0, got %s",
                                         phong_scene__as_written(p));
        } else {
            return phong_scene__unknown_option(p, ts, te, "camera",
                                               "eye center up fovy ortho near far fit yaw pitch "
                                               "margin");
        }
        if (r != PHONG_OK)
            return r;
    }
    return PHONG_OK;
}

/* The vertex count a shape will have (an upper bound for the budget check). */
PHONG_SCENE__FN phong_error phong_scene__budget(phong_scene__parser *p, long count) {
    if (count > p->max_vertices - p->vertices)
        return phong_scene__fail(p, PHONG_ERROR_BAD_SIZE,
                                 "the objects would have more than %ld vertices", p->max_vertices);
    return PHONG_OK;
}

PHONG_SCENE__FN phong_error phong_scene__join(phong_scene__parser *p, const char *fs,
                                              const char *fe, char **out) {
    const char *base = p->opt && p->opt->base_dir ? p->opt->base_dir : "";
    size_t nb = strlen(base), nf = (size_t)(fe - fs), sep;
    char *path;
    if (fs < fe && (*fs == '/'
#ifdef _WIN32
                    || *fs == '\\' || (fe - fs > 1 && fs[1] == ':')
#endif
                        ))
        nb = 0;
    sep = nb > 0 && base[nb - 1] != '/'
#ifdef _WIN32
                  && base[nb - 1] != '\\'
#endif
              ? 1
              : 0;
    if (nb > 4096 || nf > 4096)
        return phong_scene__fail(p, PHONG_ERROR_BAD_SIZE, "mesh path is too long");
    path = (char *)malloc(nb + sep + nf + 1);
    if (!path)
        return phong_scene__fail(p, PHONG_ERROR_OUT_OF_MEMORY, "out of memory");
    memcpy(path, base, nb);
    if (sep)
        path[nb] = '/';
    memcpy(path + nb + sep, fs, nf);
    path[nb + sep + nf] = '\0';
    *out = path;
    return PHONG_OK;
}

/* Gives o the mesh of an earlier object loaded from the same path; 0 if none. */
PHONG_SCENE__FN int phong_scene__share(const phong_scene *sc, phong_scene_object *o) {
    int i;
    for (i = 0; i < sc->object_count; i++) {
        const phong_scene_object *q = &sc->objects[i];
        if (q->shape == PHONG_SCENE_MESH && !q->shares_mesh && q->path &&
            strcmp(q->path, o->path) == 0) {
            o->mesh = q->mesh;
            o->shares_mesh = 1;
            return 1;
        }
    }
    return 0;
}

/* Frees what an object that is not kept owns. */
PHONG_SCENE__FN void phong_scene__drop(phong_scene_object *o) {
    free(o->path);
    if (!o->shares_mesh)
        phong_mesh_free(&o->mesh);
    if (o->obj_model && o->group == 0) {
        phong_obj_model_free(o->obj_model);
        free(o->obj_model);
    }
    memset(&o->mesh, 0, sizeof o->mesh);
}

/* Whether n more vertices fit the scene's budget (counted in if so). */
PHONG_SCENE__FN int phong_scene__vertices_fit(phong_scene__parser *p, long n) {
    if (n < 0 || n > p->max_vertices - p->vertices)
        return 0;
    p->vertices += n;
    return 1;
}

/* Appends *o to the scene's objects (dropped if it cannot be). */
PHONG_SCENE__FN phong_error phong_scene__append(phong_scene__parser *p, phong_scene_object *o) {
    phong_scene *sc = p->sc;
    if (sc->object_count == p->cap_objects) {
        int ncap = p->cap_objects ? p->cap_objects * 2 : 8;
        phong_scene_object *no =
            (phong_scene_object *)realloc(sc->objects, (size_t)ncap * sizeof(phong_scene_object));
        if (!no) {
            phong_scene__drop(o);
            return phong_scene__fail(p, PHONG_ERROR_OUT_OF_MEMORY, "out of memory");
        }
        sc->objects = no;
        p->cap_objects = ncap;
    }
    sc->objects[sc->object_count++] = *o;
    return PHONG_OK;
}

/* A mesh file's load failed: the error where it is (a line of that file), or
 * at the scene line; frees path. */
PHONG_SCENE__FN phong_error phong_scene__load_failed(phong_scene__parser *p, phong_error r,
                                                     const phong_scene_error *merr, const char *fs,
                                                     const char *fe, char *path) {
    const char *why = merr->message[0] ? merr->message : phong_error_string(r);
    char show[48];
    if (merr->file[0]) {
        free(path);
        if (p->err)
            *p->err = *merr;
        return r;
    }
    phong_scene__show(fs, fe, show, sizeof show);
    if (strcmp(show, path) != 0) /* say where it was looked for */
        r = phong_scene__fail(p, r, "mesh '%s' (at '%.200s'): %s", show, path, why);
    else
        r = phong_scene__fail(p, r, "mesh '%s': %s", show, why);
    free(path);
    return r;
}

/* Adds "FILE: list" to the scene's list of what its files hold and the draw does not. */
PHONG_SCENE__FN void phong_scene__note(phong_scene *sc, const char *fs, const char *fe,
                                       const phong_obj_model *m) {
    size_t at = strlen(sc->unsupported_list), n = sizeof sc->unsupported_list;
    char show[48];
    int k;
    if (m->unsupported == 0)
        return;
    sc->unsupported += m->unsupported;
    if (at + 4 >= n || (at >= 3 && strcmp(sc->unsupported_list + at - 3, "...") == 0))
        return;
    k = snprintf(sc->unsupported_list + at, n - at, "%s%s: %s", at ? "; " : "",
                 phong_scene__show(fs, fe, show, sizeof show), m->unsupported_list);
    if (k < 0 || (size_t)k >= n - at) /* cut: say so */
        memcpy(sc->unsupported_list + n - 4, "...", 4);
}

/* A mesh object in its file's materials: one object a usemtl group, the
 * first owning the model (o has its path and options; the defaults of the
 * scene for groups without a material). */
PHONG_SCENE__FN phong_error phong_scene__model_objects(phong_scene__parser *p,
                                                       phong_scene_object *o, const char *fs,
                                                       const char *fe) {
    phong_scene *sc = p->sc;
    phong_scene_error merr;
    phong_obj_model *m = (phong_obj_model *)calloc(1, sizeof *m);
    phong_error r;
    int g;
    if (!m) {
        free(o->path);
        return phong_scene__fail(p, PHONG_ERROR_OUT_OF_MEMORY, "out of memory");
    }
    memset(&merr, 0, sizeof merr);
    r = p->opt->load_model(p->opt->user, o->path, m, &merr);
    if (r != PHONG_OK) {
        phong_obj_model_free(m);
        free(m);
        return phong_scene__load_failed(p, r, &merr, fs, fe, o->path);
    }
    if (m->group_count > PHONG_SCENE_MAX_OBJECTS - sc->object_count ||
        !phong_scene__vertices_fit(p, m->mesh.vertex_count)) {
        phong_obj_model_free(m);
        free(m);
        free(o->path);
        return phong_scene__fail(p, PHONG_ERROR_BAD_SIZE,
                                 "the objects would be more than %d or have more than %ld vertices",
                                 PHONG_SCENE_MAX_OBJECTS, p->max_vertices);
    }
    phong_scene__note(sc, fs, fe, m);
    for (g = 0; g < m->group_count && r == PHONG_OK; g++) {
        phong_scene_object q = *o;
        int k = m->groups[g].material;
        q.obj_model = m;
        q.group = g;
        q.mesh = m->groups[g].mesh;
        q.shares_mesh = 1; /* the model's arrays */
        if (k >= 0) {
            q.material = m->materials[k].material;
            q.unlit = m->materials[k].illum == 0;
        }
        if (g > 0) {
            q.path = (char *)malloc(strlen(o->path) + 1);
            if (!q.path)
                return phong_scene__fail(p, PHONG_ERROR_OUT_OF_MEMORY, "out of memory");
            strcpy(q.path, o->path);
        }
        r = phong_scene__append(p, &q);
    }
    return r;
}

PHONG_SCENE__FN phong_error phong_scene__object_line(phong_scene__parser *p,
                                                     phong_scene_shape shape, const char *kw) {
    phong_scene *sc = p->sc;
    phong_scene_object o;
    const char *ts, *te, *fs = NULL, *fe = NULL;
    char show[48];
    phong_mat4 rot = phong_mat4_identity();
    phong_vec3 pos = phong_v3(0, 0, 0), scale = phong_v3(1, 1, 1);
    int segments = shape == PHONG_SCENE_TORUS ? 48 : 32, rings = 16, nx = 1, ny = 1;
    float major = 1.0f, minor = 0.25f;
    long estimate = 0;
    int named = 0; /* the scene gives the object a material */
    phong_error r = PHONG_OK;

    memset(&o, 0, sizeof o);
    o.shape = shape;
    o.line = p->line;
    o.material = phong_scene__default_material(p);
    o.shading = PHONG_SHADING_DEFAULT;
    if (shape == PHONG_SCENE_MESH) {
        if (!phong_scene__token(p, &fs, &fe))
            return phong_scene__fail(p, PHONG_ERROR_FORMAT, "expected a file name after 'mesh'");
        if (memchr(fs, '\0', (size_t)(fe - fs))) /* it would cut the name short */
            return phong_scene__fail(p, PHONG_ERROR_FORMAT,
                                     "mesh file name '%s' contains a NUL byte",
                                     phong_scene__show(fs, fe, show, sizeof show));
    }
    while (phong_scene__token(p, &ts, &te)) {
        if (phong_scene__is(ts, te, "material")) {
            r = phong_scene__material_ref(p, "material", &o.material);
            named = 1;
        } else if (phong_scene__material_option(p, ts, te, &o.material, &r)) {
            named = 1;
        } else if (phong_scene__is(ts, te, "pos")) {
            r = phong_scene__vec3(p, "pos", &pos);
        } else if (phong_scene__is(ts, te, "scale")) {
            const char *save;
            float f;
            r = phong_scene__number(p, "scale", &scale.x);
            scale.y = scale.z = scale.x;
            save = p->s;
            if (r == PHONG_OK && phong_scene__token(p, &ts, &te) &&
                phong_scene__is_number(ts, te)) {
                p->s = save;
                r = phong_scene__number(p, "scale", &scale.y);
                if (r == PHONG_OK)
                    r = phong_scene__number(p, "scale", &f);
                if (r == PHONG_OK)
                    scale.z = f;
            } else {
                p->s = save;
            }
            if (r == PHONG_OK &&
                !(fabsf(scale.x) >= 1e-6f && fabsf(scale.y) >= 1e-6f && fabsf(scale.z) >= 1e-6f))
                return phong_scene__fail(p, PHONG_ERROR_FORMAT,
                                         "'scale' factors must be nonzero (|s| >= 1e-6)");
        } else if (phong_scene__is(ts, te, "rotate")) {
            float deg;
            phong_vec3 axis;
            r = phong_scene__number(p, "rotate", &deg);
            if (r == PHONG_OK)
                r = phong_scene__vec3(p, "rotate", &axis);
            if (r == PHONG_OK && axis.x == 0.0f && axis.y == 0.0f && axis.z == 0.0f)
                return phong_scene__fail(p, PHONG_ERROR_FORMAT,
                                         "'rotate' needs a nonzero axis: rotate DEG AX AY AZ");
            if (r == PHONG_OK)
                rot = phong_mat4_mul(
                    phong_mat4_rotate((float)((double)deg * (3.14159265358979323846 / 180.0)),
                                      axis),
                    rot);
        } else if (phong_scene__is(ts, te, "shading")) {
            r = phong_scene__shading(p, &o.shading);
        } else if (phong_scene__is(ts, te, "segments") &&
                   (shape == PHONG_SCENE_SPHERE || shape == PHONG_SCENE_TORUS)) {
            r = phong_scene__int(p, "segments", 3, 4096, &segments);
        } else if (phong_scene__is(ts, te, "rings") &&
                   (shape == PHONG_SCENE_SPHERE || shape == PHONG_SCENE_TORUS)) {
            r = phong_scene__int(p, "rings", shape == PHONG_SCENE_SPHERE ? 2 : 3, 4096, &rings);
        } else if (phong_scene__is(ts, te, "cells") && shape == PHONG_SCENE_PLANE) {
            r = phong_scene__int(p, "cells", 1, 4096, &nx);
            if (r == PHONG_OK)
                r = phong_scene__int(p, "cells", 1, 4096, &ny);
        } else if (phong_scene__is(ts, te, "major") && shape == PHONG_SCENE_TORUS) {
            r = phong_scene__number(p, "major", &major);
            if (r == PHONG_OK && !(major > 0.0f))
                return phong_scene__fail(p, PHONG_ERROR_FORMAT, "'major' must be > 0");
        } else if (phong_scene__is(ts, te, "minor") && shape == PHONG_SCENE_TORUS) {
            r = phong_scene__number(p, "minor", &minor);
            if (r == PHONG_OK && !(minor > 0.0f))
                return phong_scene__fail(p, PHONG_ERROR_FORMAT, "'minor' must be > 0");
        } else {
            return phong_scene__unknown_option(
                p, ts, te, kw,
                shape == PHONG_SCENE_SPHERE ? "material cd cs m ka kd ks pos scale rotate shading "
                                              "segments rings"
                : shape == PHONG_SCENE_TORUS
                    ? "material cd cs m ka kd ks pos scale rotate shading segments rings major "
                      "minor"
                : shape == PHONG_SCENE_PLANE
                    ? "material cd cs m ka kd ks pos scale rotate shading cells"
                    : "material cd cs m ka kd ks pos scale rotate shading");
        }
        if (r != PHONG_OK)
            return r;
    }
    if (sc->object_count >= PHONG_SCENE_MAX_OBJECTS)
        return phong_scene__fail(p, PHONG_ERROR_BAD_SIZE, "more than %d objects",
                                 PHONG_SCENE_MAX_OBJECTS);
    /* model = T * R * S */
    o.model =
        phong_mat4_mul(phong_mat4_translate(pos), phong_mat4_mul(rot, phong_mat4_scale(scale)));

    switch (shape) {
    case PHONG_SCENE_SPHERE:
        estimate = (long)(rings + 1) * (long)(segments + 1);
        break;
    case PHONG_SCENE_PLANE:
        estimate = (long)(nx + 1) * (long)(ny + 1);
        break;
    case PHONG_SCENE_CUBE:
        estimate = 24;
        break;
    case PHONG_SCENE_TORUS:
        estimate = (long)(rings + 1) * (long)(segments + 1);
        break;
    case PHONG_SCENE_MESH:
        estimate = 0;
        break;
    }
    r = phong_scene__budget(p, estimate);
    if (r != PHONG_OK)
        return r;

    switch (shape) {
    case PHONG_SCENE_SPHERE:
        r = phong_mesh_sphere(&o.mesh, segments, rings);
        break;
    case PHONG_SCENE_PLANE:
        r = phong_mesh_plane(&o.mesh, nx, ny);
        break;
    case PHONG_SCENE_CUBE:
        r = phong_mesh_cube(&o.mesh);
        break;
    case PHONG_SCENE_TORUS:
        r = phong_mesh_torus(&o.mesh, major, minor, segments, rings);
        o.major = major;
        o.minor = minor;
        break;
    case PHONG_SCENE_MESH:
        r = phong_scene__join(p, fs, fe, &o.path);
        if (r != PHONG_OK)
            return r;
        if (!named && p->opt && p->opt->load_model)
            return phong_scene__model_objects(p, &o, fs, fe);
        if (p->opt && p->opt->load_mesh && phong_scene__share(sc, &o)) {
            /* the file was loaded for an earlier object: reuse its mesh */
        } else if (p->opt && p->opt->load_mesh) {
            phong_scene_error merr;
            memset(&merr, 0, sizeof merr);
            r = p->opt->load_mesh(p->opt->user, o.path, &o.mesh, &merr);
            if (r != PHONG_OK) {
                phong_mesh_free(&o.mesh);
                return phong_scene__load_failed(p, r, &merr, fs, fe, o.path);
            }
        }
        break;
    }
    if (r != PHONG_OK) {
        phong_mesh_free(&o.mesh);
        return phong_scene__fail(p, r, "cannot make the %s: %s", kw, phong_error_string(r));
    }
    if (!phong_scene__vertices_fit(p, o.mesh.vertex_count)) {
        phong_scene__drop(&o);
        return phong_scene__fail(p, PHONG_ERROR_BAD_SIZE,
                                 "the objects would have more than %ld vertices", p->max_vertices);
    }
    return phong_scene__append(p, &o);
}

PHONG_SCENE__FN phong_error phong_scene__line(phong_scene__parser *p) {
    phong_scene *sc = p->sc;
    const char *ks, *ke;
    char show[48];
    phong_error r;
    int i = 0;
    if (!phong_scene__token(p, &ks, &ke))
        return PHONG_OK;
    if (phong_scene__is(ks, ke, "size")) {
        r = phong_scene__int(p, "size", 1, PHONG_MAX_TARGET_SIZE, &sc->width);
        if (r == PHONG_OK)
            r = phong_scene__int(p, "size", 1, PHONG_MAX_TARGET_SIZE, &sc->height);
    } else if (phong_scene__is(ks, ke, "background")) {
        r = phong_scene__background(p, sc);
    } else if (phong_scene__is(ks, ke, "ambient")) {
        r = phong_scene__color(p, "ambient", &sc->lighting.ambient);
    } else if (phong_scene__is(ks, ke, "srgb")) {
        r = phong_scene__onoff(p, "srgb", &sc->srgb);
    } else if (phong_scene__is(ks, ke, "samples")) {
        r = phong_scene__samples(p, &sc->samples);
    } else if (phong_scene__is(ks, ke, "two_sided")) {
        r = phong_scene__onoff(p, "two_sided", &sc->lighting.two_sided);
    } else if (phong_scene__is(ks, ke, "viewer")) {
        static const char *const w[] = {"local", "infinite", NULL};
        r = phong_scene__choice(p, "viewer", w, "local or infinite", &i);
        sc->lighting.viewer = i ? PHONG_VIEWER_INFINITE : PHONG_VIEWER_LOCAL;
    } else if (phong_scene__is(ks, ke, "specular")) {
        static const char *const w[] = {"reflect", "blinn", NULL};
        r = phong_scene__choice(p, "specular", w, "reflect or blinn", &i);
        sc->lighting.specular = i ? PHONG_SPECULAR_BLINN : PHONG_SPECULAR_REFLECT;
    } else if (phong_scene__is(ks, ke, "shading")) {
        r = phong_scene__shading(p, &sc->render.shading);
    } else if (phong_scene__is(ks, ke, "cull")) {
        static const char *const w[] = {"none", "back", "front", NULL};
        static const phong_cull modes[] = {PHONG_CULL_NONE, PHONG_CULL_BACK, PHONG_CULL_FRONT};
        r = phong_scene__choice(p, "cull", w, "none, back or front", &i);
        sc->render.cull = modes[i];
    } else if (phong_scene__is(ks, ke, "interpolation")) {
        static const char *const w[] = {"perspective", "affine", NULL};
        r = phong_scene__choice(p, "interpolation", w, "perspective or affine", &i);
        if (i)
            sc->render.flags |= PHONG_AFFINE;
        else
            sc->render.flags &= ~PHONG_AFFINE;
    } else if (phong_scene__is(ks, ke, "camera")) {
        return phong_scene__camera_line(p);
    } else if (phong_scene__is(ks, ke, "light")) {
        return phong_scene__light_line(p);
    } else if (phong_scene__is(ks, ke, "material")) {
        return phong_scene__material_line(p);
    } else if (phong_scene__is(ks, ke, "sphere")) {
        return phong_scene__object_line(p, PHONG_SCENE_SPHERE, "sphere");
    } else if (phong_scene__is(ks, ke, "cube")) {
        return phong_scene__object_line(p, PHONG_SCENE_CUBE, "cube");
    } else if (phong_scene__is(ks, ke, "plane")) {
        return phong_scene__object_line(p, PHONG_SCENE_PLANE, "plane");
    } else if (phong_scene__is(ks, ke, "torus")) {
        return phong_scene__object_line(p, PHONG_SCENE_TORUS, "torus");
    } else if (phong_scene__is(ks, ke, "mesh")) {
        return phong_scene__object_line(p, PHONG_SCENE_MESH, "mesh");
    } else {
        return phong_scene__unknown(p, ks, ke, "unknown keyword",
                                    "size background ambient srgb samples two_sided viewer "
                                    "specular shading cull interpolation camera light material "
                                    "sphere cube plane torus mesh");
    }
    if (r != PHONG_OK)
        return r;
    return phong_scene__end(p, phong_scene__show(ks, ke, show, sizeof show));
}

/* camera fit: eye, center, near and far from the box of every object's
 * vertices through its model matrix. */
PHONG_SCENE__FN phong_error phong_scene__fit(phong_scene__parser *p) {
    phong_scene *sc = p->sc;
    const double rad = 3.14159265358979323846 / 180.0;
    const double yaw = (double)sc->fit_yaw_degrees * rad,
                 pitch = (double)sc->fit_pitch_degrees * rad;
    phong_vec3 lo = phong_v3(0, 0, 0), hi = lo, from;
    long n = 0;
    int i, k;
    if (p->camera_placed)
        return phong_scene__fail(
            p, PHONG_ERROR_FORMAT,
            "camera fit works out eye, center, near and far: give none of them");
    if (sc->orthographic)
        return phong_scene__fail(p, PHONG_ERROR_FORMAT,
                                 "camera fit frames a perspective camera (fovy), not ortho");
    for (i = 0; i < sc->object_count; i++) {
        const phong_scene_object *o = &sc->objects[i];
        for (k = 0; k < o->mesh.vertex_count; k++, n++) {
            phong_vec3 q = phong_mat4_point(o->model, o->mesh.positions[k]);
            lo = n ? phong_v3(q.x < lo.x ? q.x : lo.x, q.y < lo.y ? q.y : lo.y,
                              q.z < lo.z ? q.z : lo.z)
                   : q;
            hi = n ? phong_v3(q.x > hi.x ? q.x : hi.x, q.y > hi.y ? q.y : hi.y,
                              q.z > hi.z ? q.z : hi.z)
                   : q;
        }
    }
    if (n == 0)
        return phong_scene__fail(p, PHONG_ERROR_FORMAT, "camera fit: no object to frame");
    from =
        phong_v3((float)(sin(yaw) * cos(pitch)), (float)sin(pitch), (float)(cos(yaw) * cos(pitch)));
    if (phong_camera_fit(lo, hi, from, sc->up, (float)((double)sc->fovy_degrees * rad),
                         (float)sc->width / (float)sc->height, sc->fit_margin, &sc->eye,
                         &sc->center, &sc->znear, &sc->zfar) != PHONG_OK)
        return phong_scene__fail(p, PHONG_ERROR_FORMAT,
                                 "camera fit: the objects are one point, or up is along the view");
    return PHONG_OK;
}

/* After the last line: camera checks, matrices, defaults resolved. */
PHONG_SCENE__FN phong_error phong_scene__finish(phong_scene__parser *p) {
    phong_scene *sc = p->sc;
    phong_vec3 dir, side;
    float aspect = (float)sc->width / (float)sc->height;
    int i;
    p->line = p->camera_line;
    if (sc->fit) {
        phong_error r = phong_scene__fit(p);
        if (r != PHONG_OK)
            return r;
    } else if (p->fit_option) {
        return phong_scene__fail(p, PHONG_ERROR_FORMAT,
                                 "'yaw', 'pitch' and 'margin' go with 'camera fit'");
    }
    dir = phong_sub(sc->center, sc->eye);
    if (phong_length(dir) <= 1e-6f * (1.0f + phong_length(sc->eye)))
        return phong_scene__fail(p, PHONG_ERROR_FORMAT, "camera eye and center coincide");
    side = phong_cross(phong_normalize(dir), phong_normalize(sc->up));
    if (phong_length(side) < 1e-4f)
        return phong_scene__fail(p, PHONG_ERROR_FORMAT,
                                 "camera up is parallel to the view direction");
    if (!(sc->zfar > sc->znear))
        return phong_scene__fail(p, PHONG_ERROR_FORMAT, "camera far (%g) must exceed near (%g)",
                                 (double)sc->zfar, (double)sc->znear);
    sc->render.view = phong_mat4_look_at(sc->eye, sc->center, sc->up);
    if (sc->orthographic) {
        float h = 0.5f * sc->ortho_height, w = h * aspect;
        sc->render.projection = phong_mat4_ortho(-w, w, -h, h, sc->znear, sc->zfar);
    } else {
        float fovy = (float)((double)sc->fovy_degrees * (3.14159265358979323846 / 180.0));
        sc->render.projection = phong_mat4_perspective(fovy, aspect, sc->znear, sc->zfar);
    }
    if (sc->render.shading == PHONG_SHADING_DEFAULT)
        sc->render.shading = PHONG_SHADING_PHONG;
    sc->lighting.lights = sc->lights;
    sc->lighting.light_count = sc->light_count;
    sc->lighting.eye = sc->eye;
    sc->lighting.view_direction = phong_normalize(phong_scale(dir, -1.0f));
    for (i = 0; i < sc->object_count; i++) {
        phong_scene_object *o = &sc->objects[i];
        phong_lighting env = sc->lighting; /* lights were validated at their lines */
        phong_error r;
        if (o->shading == PHONG_SHADING_DEFAULT)
            o->shading = sc->render.shading;
        env.lights = NULL;
        env.light_count = 0;
        r = phong_lighting_validate(&env, &o->material);
        if (r != PHONG_OK) {
            p->line = o->line;
            return phong_scene__fail(p, r, "%s", phong_error_string(r));
        }
    }
    return PHONG_OK;
}

PHONG_SCENEDEF void phong_scene_free(phong_scene *scene) {
    int i;
    if (!scene)
        return;
    for (i = 0; i < scene->object_count; i++)
        phong_scene__drop(&scene->objects[i]);
    free(scene->objects);
    free(scene->lights);
    memset(scene, 0, sizeof *scene);
}

PHONG_SCENEDEF phong_error phong_scene_parse(const char *text, size_t len, const char *name,
                                             const phong_scene_options *options, phong_scene *scene,
                                             phong_scene_error *err) {
    phong_scene__parser p;
    const char *s = text, *end;
    phong_error r = PHONG_OK;
    memset(&p, 0, sizeof p);
    p.file = name ? name : "<scene>";
    p.err = err;
    p.opt = options;
    p.sc = scene;
    p.max_vertices =
        options && options->max_vertices > 0 ? options->max_vertices : PHONG_SCENE_MAX_VERTICES;
    if (err)
        memset(err, 0, sizeof *err);
    if (!scene)
        return phong_scene__fail(&p, PHONG_ERROR_INVALID_ARGUMENT, "invalid argument");
    memset(scene, 0, sizeof *scene);
    if (!text && len)
        return phong_scene__fail(&p, PHONG_ERROR_INVALID_ARGUMENT, "invalid argument");

    scene->width = 640;
    scene->height = 480;
    scene->samples = 1;
    scene->background_alpha = 1.0f;
    scene->srgb = 1;
    scene->eye = phong_v3(0, 0, 5);
    scene->up = phong_v3(0, 1, 0);
    scene->fovy_degrees = 45.0f;
    scene->ortho_height = 2.0f;
    scene->znear = 0.1f;
    scene->fit_margin = 0.05f;
    scene->zfar = 100.0f;
    if ((r = phong_scene__add_material(
             &p, "default", 7,
             phong_material_make(phong_v3(0.8f, 0.8f, 0.8f), phong_v3(1, 1, 1), 20.0f))) !=
            PHONG_OK ||
        (r = phong_scene__add_material(&p, "copper", 6, phong_material_copper())) != PHONG_OK ||
        (r = phong_scene__add_material(&p, "plastic", 7, phong_material_plastic())) != PHONG_OK ||
        (r = phong_scene__add_material(&p, "pottery", 7, phong_material_pottery())) != PHONG_OK) {
        free(p.mats);
        return r;
    }

    end = text ? text + len : text; /* no arithmetic on a null pointer (len 0) */
    if (text)
        s += len >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0 ? 3 : 0; /* a UTF-8 BOM */
    while (s && s < end) {
        const char *nl = (const char *)memchr(s, '\n', (size_t)(end - s));
        const char *le = nl ? nl : end;
        const char *hash = (const char *)memchr(s, '#', (size_t)(le - s));
        if (p.line == INT_MAX) {
            r = phong_scene__fail(&p, PHONG_ERROR_BAD_SIZE, "too many lines");
            break;
        }
        p.line++;
        p.s = s;
        p.e = hash ? hash : le;
        r = phong_scene__line(&p);
        if (r != PHONG_OK)
            break;
        s = nl ? nl + 1 : end;
    }
    if (r == PHONG_OK)
        r = phong_scene__finish(&p);
    free(p.mats);
    if (r != PHONG_OK)
        phong_scene_free(scene);
    return r;
}

/* msg, and for an I/O error the system's reason (errno `why`): "cannot open
 * the file: No such file or directory". */
PHONG_SCENE__FN void phong_scene__reason(char *out, size_t size, const char *msg, phong_error r,
                                         int why) {
    int n = r == PHONG_ERROR_IO && why != 0 ? snprintf(out, size, "%s: %s", msg, strerror(why))
                                            : snprintf(out, size, "%s", msg);
    if (n < 0) /* a cut message is still one */
        out[0] = '\0';
}

/* A failed OBJ load (r, errno why) as a scene error: in that file at its line. */
PHONG_SCENE__FN phong_error phong_scene__obj_failed(phong_error r, int why, const char *path,
                                                    const phong_obj_error *oerr,
                                                    phong_scene_error *err) {
    if (r != PHONG_OK && err) {
        memset(err, 0, sizeof *err);
        if (oerr->line > 0) {
            phong_scene__set_file(err, path);
            err->line = oerr->line;
        }
        phong_scene__reason(err->message, sizeof err->message, oerr->message, r, why);
    }
    return r;
}

PHONG_SCENEDEF phong_error phong_scene_obj_loader(void *user, const char *path, phong_mesh *mesh,
                                                  phong_scene_error *err) {
    phong_obj_error oerr;
    phong_error r;
    (void)user;
    errno = 0;
    r = phong_obj_load(path, mesh, &oerr);
    return phong_scene__obj_failed(r, errno, path, &oerr, err);
}

PHONG_SCENEDEF phong_error phong_scene_obj_model_loader(void *user, const char *path,
                                                        phong_obj_model *model,
                                                        phong_scene_error *err) {
    phong_obj_error oerr;
    phong_error r;
    (void)user;
    errno = 0;
    r = phong_obj_load_model(path, model, &oerr);
    return phong_scene__obj_failed(r, errno, path, &oerr, err);
}

PHONG_SCENEDEF phong_error phong_scene_load(const char *path, phong_scene *scene,
                                            phong_scene_error *err) {
    char *buf = NULL, *dir = NULL;
    size_t len = 0, dlen = 0, i;
    phong_scene_options opt;
    phong_error r;
    if (err)
        memset(err, 0, sizeof *err);
    if (scene)
        memset(scene, 0, sizeof *scene);
    if (!path || !scene) {
        if (err)
            snprintf(err->message, sizeof err->message, "invalid argument");
        return PHONG_ERROR_INVALID_ARGUMENT;
    }
    if (err)
        phong_scene__set_file(err, path);
    {
        char msg[256];
        int why;
        errno = 0;
        r = phong_read_text(path, PHONG_SCENE_MAX_FILE, &buf, &len, msg, sizeof msg);
        why = errno;
        if (r != PHONG_OK) {
            unsigned long line = 0;
            int at = 0;
            /* a NUL's "line N: ..." goes where every other line goes */
            if (r == PHONG_ERROR_FORMAT && sscanf(msg, "line %lu: %n", &line, &at) == 1 && at > 0 &&
                line <= (unsigned long)INT_MAX && err)
                err->line = (int)line;
            else
                at = 0;
            if (err)
                phong_scene__reason(err->message, sizeof err->message, msg + at, r, why);
            return r;
        }
    }
    /* the directory of path, with its trailing separator */
    for (i = 0; path[i]; i++) {
        if (path[i] == '/'
#ifdef _WIN32
            || path[i] == '\\'
#endif
        )
            dlen = i + 1;
    }
    dir = (char *)malloc(dlen + 1);
    if (!dir) {
        phong_free(buf);
        if (err)
            snprintf(err->message, sizeof err->message, "out of memory");
        return PHONG_ERROR_OUT_OF_MEMORY;
    }
    memcpy(dir, path, dlen);
    dir[dlen] = '\0';
    memset(&opt, 0, sizeof opt);
    opt.base_dir = dir;
    opt.load_mesh = phong_scene_obj_loader;
    opt.load_model = phong_scene_obj_model_loader;
    r = phong_scene_parse(buf, len, path, &opt, scene, err);
    free(dir);
    phong_free(buf);
    return r;
}

#ifdef __cplusplus
}
#endif
#endif /* PHONG_SCENE__IMPLEMENTED */
#endif /* PHONG_SCENE_IMPLEMENTATION */
