/* fuzz_parsers.c - libFuzzer harness for the OBJ parser (phong.h) and
 * the scene-file parser (examples/scene_file.h), from memory only: no file
 * is opened.
 *
 * Build and run from the repository root:
 *
 *     clang -g -O1 -fsanitize=fuzzer,address,undefined -I. -Iexamples -Itests \
 *         tests/fuzz/fuzz_parsers.c -lm -o fuzz_parsers
 *     ./fuzz_parsers -max_total_time=600 tests/fuzz/corpus/fuzz_parsers
 *
 * Input: scene text, optionally followed by a line "%%obj" and OBJ text.
 * The OBJ part (the whole input when there is no such line) goes to
 * phong_obj_parse; the scene part to phong_scene_parse, whose mesh loader
 * parses the OBJ part from memory for every "mesh FILE" object.
 *
 * What is checked (abort() on a violation):
 *   - no read outside the input (ASan: the input is libFuzzer's exact-size
 *     buffer), no leak, no undefined behaviour;
 *   - a failed parse leaves the mesh / scene zeroed and a NUL-terminated
 *     error message (and file name), a line number >= 0;
 *   - a parsed mesh is valid: counts within limits, indices in range,
 *     finite positions and normals, no colours; parsing twice gives the
 *     same arrays; phong_draw accepts it and writes finite colours;
 *   - a parsed scene is valid: size 1..16384, samples 1, 4, 8 or 16, every
 *     object's material and the lights pass phong_lighting_validate, every
 *     object's mesh is valid, the model matrix is finite, and every object
 *     draws (PHONG_OK, finite colours) into a small target with the scene's
 *     camera, state and samples (resolved);
 *   - the loader runs once per distinct mesh path, and an object that
 *     shares a mesh shares it with an earlier object of the same path;
 *   - a UTF-8 byte order mark in front of either text changes nothing: the
 *     same result, the same mesh, the same error line. */
#define PHONG_IMPLEMENTATION
#include "phong.h"
#define PHONG_SCENE_IMPLEMENTATION
#include "scene_file.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CHECK(cond)                                                                          \
    do {                                                                                     \
        if (!(cond)) {                                                                       \
            fprintf(stderr, "fuzz_parsers: check failed at line %d: %s\n", __LINE__, #cond); \
            abort();                                                                         \
        }                                                                                    \
    } while (0)

#define MAX_VERTICES 20000 /* the scene budget: keeps every input cheap */
#define TARGET_MAX   32

typedef struct mem_obj {
    const char *text;
    size_t len;
    int calls;
} mem_obj;

static int all_zero(const void *p, size_t n) {
    const unsigned char *b = (const unsigned char *)p;
    size_t i;
    for (i = 0; i < n; i++)
        if (b[i])
            return 0;
    return 1;
}

static int vec3_finite(phong_vec3 v) {
    return isfinite(v.x) && isfinite(v.y) && isfinite(v.z);
}

static void check_mesh(const phong_mesh *m) {
    int i;
    CHECK(m->vertex_count >= 0 && m->triangle_count >= 0);
    CHECK(m->vertex_count <= PHONG_OBJ_MAX_VERTICES &&
          m->triangle_count <= PHONG_OBJ_MAX_TRIANGLES);
    CHECK(m->colors == NULL);
    CHECK(m->triangle_count == 0 || (m->indices != NULL && m->vertex_count > 0));
    CHECK(m->vertex_count == 0 || m->positions != NULL);
    for (i = 0; i < m->vertex_count; i++) {
        CHECK(vec3_finite(m->positions[i]));
        if (m->normals)
            CHECK(vec3_finite(m->normals[i]));
    }
    for (i = 0; i < 3 * m->triangle_count; i++)
        CHECK(m->indices[i] < (unsigned)m->vertex_count);
}

static int same_mesh(const phong_mesh *a, const phong_mesh *b) {
    size_t nv = (size_t)a->vertex_count, nt = (size_t)a->triangle_count;
    if (a->vertex_count != b->vertex_count || a->triangle_count != b->triangle_count ||
        (a->normals == NULL) != (b->normals == NULL))
        return 0;
    if (nv && memcmp(a->positions, b->positions, nv * sizeof(phong_vec3)) != 0)
        return 0;
    if (nv && a->normals && memcmp(a->normals, b->normals, nv * sizeof(phong_vec3)) != 0)
        return 0;
    if (nt && memcmp(a->indices, b->indices, 3 * nt * sizeof(unsigned)) != 0)
        return 0;
    return 1;
}

/* Draws mesh into a small target of `samples` samples a pixel (resolved);
 * the draw must succeed and write finite colours. */
static void draw_check(const phong_mesh *mesh, const phong_material *mat, const phong_lighting *env,
                       const phong_render *r, int w, int h, int samples) {
    phong_target t;
    phong_stats st;
    phong_error e;
    size_t i, n;
    CHECK(phong_target_create_samples(&t, w, h,
                                      PHONG_BUFFER_RGB | PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH,
                                      samples) == PHONG_OK);
    phong_target_clear(&t, phong_v3(0, 0, 0), 1.0f);
    memset(&st, 0, sizeof st);
    e = phong_draw(&t, mesh, mat, env, r, &st);
    if (e != PHONG_OK)
        fprintf(stderr, "fuzz_parsers: phong_draw: %s\n", phong_error_string(e));
    CHECK(e == PHONG_OK);
    CHECK(phong_target_resolve(&t) == PHONG_OK);
    CHECK(st.triangles == mesh->triangle_count);
    n = (size_t)w * (size_t)h;
    for (i = 0; i < 3 * n; i++)
        CHECK(isfinite(t.rgb[i]) && t.rgb[i] >= 0.0f);
    for (i = 0; i < n; i++)
        CHECK(t.depth[i] >= 0.0f && t.depth[i] <= 1.0f);
    phong_target_destroy(&t);
}

/* text with a UTF-8 byte order mark in front, in an exact-size buffer */
static int has_bom(const char *text, size_t len) {
    return len >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0; /* a second one would not be skipped */
}

static char *with_bom(const char *text, size_t len) {
    char *b = (char *)malloc(len + 3);
    CHECK(b != NULL);
    memcpy(b, "\xEF\xBB\xBF", 3);
    if (len)
        memcpy(b + 3, text, len);
    return b;
}

/* The OBJ text with a BOM in front parses the same way. */
static void check_obj_bom(const char *text, size_t len, phong_error e, const phong_mesh *m,
                          const phong_obj_error *err) {
    char *b = with_bom(text, len);
    phong_mesh mb;
    phong_obj_error eb;
    if (has_bom(text, len)) {
        free(b);
        return;
    }
    CHECK(phong_obj_parse(b, len + 3, &mb, &eb) == e);
    if (e == PHONG_OK)
        CHECK(same_mesh(m, &mb));
    else
        CHECK(eb.line == err->line);
    phong_mesh_free(&mb);
    free(b);
}

static void fuzz_obj(const char *text, size_t len) {
    phong_mesh m, m2;
    phong_obj_error err;
    phong_error e, e2;
    memset(&err, 0x55, sizeof err);
    memset(&m, 0x55, sizeof m);
    e = phong_obj_parse(text, len, &m, &err);
    check_obj_bom(text, len, e, &m, &err);
    if (e != PHONG_OK) {
        CHECK(all_zero(&m, sizeof m));
        CHECK(memchr(err.message, '\0', sizeof err.message) != NULL);
        CHECK(err.line >= 0);
        phong_mesh_free(&m); /* harmless on a zeroed mesh */
        return;
    }
    check_mesh(&m);
    e2 = phong_obj_parse(text, len, &m2, NULL);
    CHECK(e2 == PHONG_OK);
    CHECK(same_mesh(&m, &m2));
    phong_mesh_free(&m2);
    if (m.triangle_count > 0 && m.triangle_count <= 4096) {
        /* a camera that sees the unit cube, Phong shading, one light */
        phong_light L = phong_light_directional(phong_v3(1, 1, 1), phong_v3(1, 1, 1), 1.0f);
        phong_lighting env;
        phong_material mat = phong_material_plastic();
        phong_render r;
        memset(&env, 0, sizeof env);
        env.ambient = phong_v3(0.1f, 0.1f, 0.1f);
        env.lights = &L;
        env.light_count = 1;
        memset(&r, 0, sizeof r);
        r.view = phong_mat4_look_at(phong_v3(0, 0, 4), phong_v3(0, 0, 0), phong_v3(0, 1, 0));
        r.projection = phong_mat4_perspective(0.8f, 1.0f, 0.1f, 100.0f);
        r.shading = PHONG_SHADING_PHONG;
        draw_check(&m, &mat, &env, &r, 16, 16, 1);
        r.shading = PHONG_SHADING_GOURAUD;
        draw_check(&m, &mat, &env, &r, 16, 16, 1);
    }
    phong_mesh_free(&m);
}

static phong_error mem_loader(void *user, const char *path, phong_mesh *mesh,
                              phong_scene_error *err) {
    mem_obj *mo = (mem_obj *)user;
    phong_obj_error oerr;
    phong_error e;
    CHECK(path != NULL);
    CHECK(strlen(path) < 65536);
    CHECK(mesh != NULL);
    mo->calls++;
    e = phong_obj_parse(mo->text, mo->len, mesh, &oerr);
    if (e != PHONG_OK && err) {
        memset(err, 0, sizeof *err);
        if (oerr.line > 0) {
            snprintf(err->file, sizeof err->file, "%s", path);
            err->line = oerr.line;
        }
        snprintf(err->message, sizeof err->message, "%s", oerr.message);
    }
    return e;
}

static int mat_finite(const phong_mat4 *m) {
    int i;
    for (i = 0; i < 16; i++)
        if (!isfinite(m->m[i]))
            return 0;
    return 1;
}

/* One load per distinct mesh path; a shared mesh is an earlier object's. */
static void check_shared_meshes(const phong_scene *sc, int calls) {
    int i, j, distinct = 0;
    for (i = 0; i < sc->object_count; i++) {
        const phong_scene_object *o = &sc->objects[i];
        int first = -1;
        if (o->shape != PHONG_SCENE_MESH)
            continue;
        for (j = 0; j < i && first < 0; j++)
            if (sc->objects[j].shape == PHONG_SCENE_MESH &&
                strcmp(sc->objects[j].path, o->path) == 0)
                first = j;
        distinct += first < 0;
        CHECK(o->shares_mesh == (first >= 0));
        if (first >= 0)
            CHECK(memcmp(&o->mesh, &sc->objects[first].mesh, sizeof o->mesh) == 0);
    }
    CHECK(calls == distinct);
}

/* The scene text with a BOM in front gives the same result and error line. */
static void check_scene_bom(const char *text, size_t len, const phong_scene_options *opt,
                            phong_error e, const phong_scene_error *err) {
    char *b = with_bom(text, len);
    phong_scene sb;
    phong_scene_error eb;
    if (has_bom(text, len)) {
        free(b);
        return;
    }
    CHECK(phong_scene_parse(b, len + 3, "fuzz.scene", opt, &sb, &eb) == e);
    if (e != PHONG_OK)
        CHECK(eb.line == err->line);
    phong_scene_free(&sb);
    free(b);
}

static void fuzz_scene(const char *text, size_t len, const char *obj, size_t obj_len) {
    phong_scene sc;
    phong_scene_error err;
    phong_scene_options opt;
    mem_obj mo;
    phong_error e;
    int i;
    mo.text = obj;
    mo.len = obj_len;
    mo.calls = 0;
    memset(&opt, 0, sizeof opt);
    opt.base_dir = "base/dir";
    opt.load_mesh = mem_loader;
    opt.user = &mo;
    opt.max_vertices = MAX_VERTICES;
    memset(&sc, 0x55, sizeof sc);
    memset(&err, 0x55, sizeof err);
    e = phong_scene_parse(text, len, "fuzz.scene", &opt, &sc, &err);
    {
        int calls = mo.calls;
        check_scene_bom(text, len, &opt, e, &err);
        mo.calls = calls;
    }
    if (e != PHONG_OK) {
        CHECK(all_zero(&sc, sizeof sc));
        CHECK(memchr(err.message, '\0', sizeof err.message) != NULL);
        CHECK(memchr(err.file, '\0', sizeof err.file) != NULL);
        CHECK(err.line >= 0);
        phong_scene_free(&sc);
        return;
    }
    CHECK(sc.width >= 1 && sc.width <= PHONG_MAX_TARGET_SIZE);
    CHECK(sc.height >= 1 && sc.height <= PHONG_MAX_TARGET_SIZE);
    CHECK(sc.samples == 1 || sc.samples == 4 || sc.samples == 8 || sc.samples == 16);
    CHECK(sc.lighting.light_count >= 0 && sc.lighting.light_count <= PHONG_SCENE_MAX_LIGHTS);
    CHECK(sc.lighting.light_count == 0 || sc.lighting.lights == sc.lights);
    CHECK(sc.object_count >= 0 && sc.object_count <= PHONG_SCENE_MAX_OBJECTS);
    CHECK(sc.object_count == 0 || sc.objects != NULL);
    CHECK(mat_finite(&sc.render.view) && mat_finite(&sc.render.projection));
    check_shared_meshes(&sc, mo.calls);
    for (i = 0; i < sc.object_count; i++) {
        const phong_scene_object *o = &sc.objects[i];
        phong_render r = sc.render;
        int w = sc.width < TARGET_MAX ? sc.width : TARGET_MAX;
        int h = sc.height < TARGET_MAX ? sc.height : TARGET_MAX;
        CHECK((unsigned)o->shape <= (unsigned)PHONG_SCENE_MESH);
        CHECK(o->shape != PHONG_SCENE_MESH || o->path != NULL);
        CHECK(mat_finite(&o->model));
        CHECK(phong_lighting_validate(&sc.lighting, &o->material) == PHONG_OK);
        check_mesh(&o->mesh);
        if (o->mesh.triangle_count == 0)
            continue;
        r.model = o->model;
        r.shading = o->shading;
        draw_check(&o->mesh, &o->material, &sc.lighting, &r, w, h, sc.samples);
    }
    phong_scene_free(&sc);
    CHECK(all_zero(&sc, sizeof sc));
}

/* The OBJ part as a model, the scene part as its MTL text: zeroed on
 * failure; else the groups cover the triangles in order, each group's
 * vertices a range of the model's in the order of the groups, each
 * group's mesh its triangles, every material valid, the list a string. */
static void fuzz_model(const char *obj, size_t len, const char *mtl, size_t mtl_len) {
    phong_obj_model m;
    phong_obj_error err;
    phong_lighting env = phong_lighting_defaults();
    int g, next_t = 0, next_v = 0, k;
    phong_error e = phong_obj_parse_model(obj, len, mtl, mtl_len, &m, &err);
    if (e != PHONG_OK) {
        CHECK(all_zero(&m, sizeof m));
        CHECK(memchr(err.message, '\0', sizeof err.message) != NULL);
        return;
    }
    check_mesh(&m.mesh);
    CHECK(m.mesh.normals != NULL);
    CHECK(m.group_count >= 1 && m.unsupported >= 0);
    CHECK(memchr(m.unsupported_list, '\0', sizeof m.unsupported_list) != NULL);
    for (k = 0; k < m.material_count; k++)
        CHECK(phong_lighting_validate(&env, &m.materials[k].material) == PHONG_OK &&
              m.materials[k].illum >= 0 && m.materials[k].illum <= 2);
    for (g = 0; g < m.group_count; g++) {
        const phong_obj_group *G = &m.groups[g];
        CHECK(G->first_triangle == next_t && G->triangle_count > 0);
        CHECK(G->first_vertex == next_v && G->vertex_count > 0);
        CHECK(G->material >= -1 && G->material < m.material_count);
        CHECK(g == 0 || G->material != m.groups[g - 1].material);
        CHECK(G->mesh.triangle_count == G->triangle_count &&
              G->mesh.vertex_count == G->vertex_count);
        for (k = 0; k < 3 * G->triangle_count; k++)
            CHECK(G->mesh.indices[k] < (unsigned)G->vertex_count &&
                  m.mesh.indices[3 * G->first_triangle + k] ==
                      G->mesh.indices[k] + (unsigned)G->first_vertex);
        next_t += G->triangle_count;
        next_v += G->vertex_count;
    }
    CHECK(next_t == m.mesh.triangle_count && next_v == m.mesh.vertex_count);
    if (m.mesh.triangle_count <= 4096) {
        phong_target t;
        phong_material grey = phong_material_plastic();
        phong_render r = phong_render_defaults();
        CHECK(phong_target_create(&t, 16, 16, PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH) == PHONG_OK);
        phong_target_clear(&t, phong_v3(0, 0, 0), 1.0f);
        r.view = phong_mat4_look_at(phong_v3(0, 0, 4), phong_v3(0, 0, 0), phong_v3(0, 1, 0));
        r.projection = phong_mat4_perspective(0.8f, 1.0f, 0.1f, 100.0f);
        CHECK(phong_draw_model(&t, &m, &grey, &env, &r, NULL) == PHONG_OK);
        phong_target_destroy(&t);
    }
    phong_obj_model_free(&m);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    static const char marker[] = "%%obj\n";
    const char *text = (const char *)data;
    size_t scene_len = size, obj_at = 0, i;
    char *scene_copy, *obj_copy;
    /* the marker must start a line */
    for (i = 0; i + sizeof marker - 1 <= size; i++)
        if ((i == 0 || text[i - 1] == '\n') && memcmp(text + i, marker, sizeof marker - 1) == 0) {
            scene_len = i;
            obj_at = i + sizeof marker - 1;
            break;
        }
    /* each part in a buffer of its exact size, so ASan sees a read past either */
    scene_copy = (char *)malloc(scene_len ? scene_len : 1);
    obj_copy = (char *)malloc(size - obj_at ? size - obj_at : 1);
    CHECK(scene_copy && obj_copy);
    if (scene_len)
        memcpy(scene_copy, text, scene_len);
    if (size - obj_at)
        memcpy(obj_copy, text + obj_at, size - obj_at);
    fuzz_obj(obj_copy, size - obj_at);
    fuzz_model(obj_copy, size - obj_at, scene_copy, scene_len);
    fuzz_scene(scene_copy, scene_len, obj_copy, size - obj_at);
    free(scene_copy);
    free(obj_copy);
    return 0;
}
