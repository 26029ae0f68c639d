/* demo.c - the phong.h showcase: writes a contact sheet of the course's three
 * materials under flat, Gouraud and Phong shading, and a gallery of the light
 * types (directional, point, spot, cone, attenuated). No input files.
 *
 *     demo [--out DIR] [--format png|ppm]   (default DIR: out, created if missing; PNG)
 *
 * Every file written is reported on stdout, one line each. Any library error
 * ends the program with a message and a non-zero exit status.
 */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>

#include "phong.h" /* the implementation is compiled once, in phong_impl.c */

#include "cli.h"
#include "font.h"

static const char *const demo_valued[] = {"--out", "--format", NULL};
static const char *const demo_flags[] = {"--help", NULL};

static const cli demo_cli = {
    "demo", "usage: demo [--out DIR] [--format png|ppm]\n",
    "Renders the README's pictures with phong.h, from no input files: a contact\n"
    "sheet of the course's three materials (copper, plastic, pottery) under flat,\n"
    "Gouraud and Phong shading, and a gallery of the light types (directional,\n"
    "point, spot, cone, EQ 10 and EQ 11 attenuation), each panel labelled, plus\n"
    "each light's panel alone. Every file written is named on stdout.\n"
    "\n"
    "Options:\n"
    "  --out DIR         write into DIR, created if missing (default: out)\n"
    "  --format FORMAT   png (the default) or ppm (8-bit binary PPM)\n"
    "  -h, --help        print this help and exit\n",
    demo_valued, demo_flags};

/* The image format of every file written (--format): 1 PNG (the default), 0 PPM. */
static int out_png = 1;

#define PI_F 3.14159265358979f

static float deg(float d) {
    return d * (PI_F / 180.0f);
}

static void die(const char *what, const char *detail) {
    fprintf(stderr, "demo: %s: %s\n", what, detail);
    exit(1);
}

/* A file that could not be written, and the system's reason (the writers
 * leave it in errno). */
static void die_write(const char *path) {
    fprintf(stderr, "demo: cannot write %s: %s\n", path,
            errno != 0 ? strerror(errno) : "unknown reason");
    exit(1);
}

static void check(phong_error err, const char *what) {
    if (err != PHONG_OK)
        die(what, phong_error_string(err));
}

/* mkdir -p: create dir and any missing parents. */
static void make_dirs(const char *dir) {
    char path[4096];
    size_t len = strlen(dir);
    size_t i;
    if (len == 0 || len >= sizeof path)
        die("output directory", "empty or too long a name");
    memcpy(path, dir, len + 1);
    for (i = 1; i <= len; ++i) {
        if (path[i] == '/' || path[i] == '\0') {
            char saved = path[i];
            struct stat st;
            path[i] = '\0';
            if (mkdir(path, 0777) != 0 && errno != EEXIST)
                die(path, strerror(errno));
            if (stat(path, &st) != 0 || !S_ISDIR(st.st_mode))
                die(path, strerror(ENOTDIR));
            path[i] = saved;
        }
    }
}

/* DIR/NAME.ppm or DIR/NAME.png. */
static void join(char *buf, size_t size, const char *dir, const char *name) {
    int n = snprintf(buf, size, "%s/%s.%s", dir, name, out_png ? "png" : "ppm");
    if (n < 0 || (size_t)n >= size)
        die(dir, "path too long");
}

/* Creates an sRGB RGBA8 + depth target: the lighting is linear, so the
 * 8-bit pixels are sRGB-encoded for display. */
static void target_make(phong_target *t, int w, int h) {
    check(phong_target_create(t, w, h, PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH),
          "phong_target_create");
    t->srgb = 1;
}

/* Copies target t (RGBA8) into an RGB8 image of width sheet_w at (x, y). */
static void blit(unsigned char *sheet, int sheet_w, int x, int y, const phong_target *t) {
    int row, col;
    for (row = 0; row < t->height; ++row) {
        const unsigned char *src = t->rgba8 + (size_t)row * (size_t)t->width * 4u;
        unsigned char *dst = sheet + ((size_t)(y + row) * (size_t)sheet_w + (size_t)x) * 3u;
        for (col = 0; col < t->width; ++col) {
            dst[3 * col + 0] = src[4 * col + 0];
            dst[3 * col + 1] = src[4 * col + 1];
            dst[3 * col + 2] = src[4 * col + 2];
        }
    }
}

static unsigned char *image_alloc(int w, int h, unsigned char fill) {
    size_t n = (size_t)w * (size_t)h * 3u;
    unsigned char *p = (unsigned char *)malloc(n);
    if (!p)
        die("malloc", "out of memory");
    memset(p, fill, n);
    return p;
}

static void draw(phong_target *t, const phong_mesh *mesh, const phong_material *mat,
                 const phong_lighting *env, const phong_render *r, const char *what) {
    phong_stats stats;
    memset(&stats, 0, sizeof stats);
    check(phong_draw(t, mesh, mat, env, r, &stats), what);
    if (stats.non_finite != 0)
        die(what, "non-finite triangles in a finite scene");
}

static void write_target(const char *dir, const char *name, const phong_target *t,
                         const char *description) {
    char path[4096];
    join(path, sizeof path, dir, name);
    if ((out_png ? phong_write_png(path, t) : phong_write_ppm(path, t)) != PHONG_OK)
        die_write(path);
    printf("wrote %s (%dx%d): %s\n", path, t->width, t->height, description);
}

static void write_image(const char *dir, const char *name, const unsigned char *rgb, int w, int h,
                        const char *description) {
    char path[4096];
    join(path, sizeof path, dir, name);
    if ((out_png ? phong_write_png_pixels(path, rgb, w, h, 3)
                 : phong_write_ppm_rgb8(path, rgb, w, h)) != PHONG_OK)
        die_write(path);
    printf("wrote %s (%dx%d): %s\n", path, w, h, description);
}

/* ------------------------------------------------------------------------
 * 1. Contact sheet: materials (rows) x shading (columns).
 * ------------------------------------------------------------------------ */

#define CELL    256
#define GAP     4
#define LABEL_W 100 /* the row labels' column, left of the cells */
#define HEAD_H  28  /* the column labels' band, above the cells */

static const unsigned char label_colour[3] = {230, 230, 230};
static const unsigned char note_colour[3] = {170, 170, 170};

/* Text centred on x, top at y, at the given scale. */
static void label_centred(unsigned char *img, int w, int h, int x, int y, int scale,
                          const unsigned char colour[3], const char *text) {
    font_draw(img, w, h, x - font_text_width(text, scale) / 2, y, scale, colour, text);
}

static void contact_sheet(const char *dir) {
    static const phong_shading shadings[3] = {PHONG_SHADING_FLAT, PHONG_SHADING_GOURAUD,
                                              PHONG_SHADING_PHONG};
    phong_material mats[3];
    static const char *const shading_names[3] = {"flat", "Gouraud", "Phong"};
    static const char *const mat_names[3] = {"copper", "plastic", "pottery"};
    static const char *const mat_notes[3] = {"m = 8", "m = 40", "m = 1"};
    const int sheet_w = LABEL_W + 3 * CELL + 4 * GAP, sheet_h = HEAD_H + 3 * CELL + 4 * GAP;
    unsigned char *sheet = image_alloc(sheet_w, sheet_h, 24);
    phong_mesh sphere;
    phong_target cell;
    phong_light sun;
    phong_lighting env;
    phong_render r;
    int row, col;

    mats[0] = phong_material_copper();
    mats[1] = phong_material_plastic();
    mats[2] = phong_material_pottery();

    /* Coarse on purpose: the facets show under flat shading, and the plastic
     * highlight is smaller than a facet, so Gouraud shading (lighting at the
     * vertices only) smears it into a faint polygonal blotch. */
    check(phong_mesh_sphere(&sphere, 24, 12), "phong_mesh_sphere");
    target_make(&cell, CELL, CELL);

    sun = phong_light_directional(phong_v3(-1.0f, 1.2f, 1.6f), phong_v3(1, 1, 1), 1.0f);
    memset(&env, 0, sizeof env);
    env.ambient = phong_v3(0.25f, 0.25f, 0.25f);
    env.lights = &sun;
    env.light_count = 1;

    memset(&r, 0, sizeof r);
    r.model = phong_mat4_rotate(deg(8.0f), phong_v3(0, 1, 0));
    r.view = phong_mat4_look_at(phong_v3(0.0f, 0.9f, 3.4f), phong_v3(0, 0, 0), phong_v3(0, 1, 0));
    r.projection = phong_mat4_perspective(deg(40.0f), 1.0f, 0.1f, 20.0f);
    r.cull = PHONG_CULL_BACK;

    for (row = 0; row < 3; ++row) {
        for (col = 0; col < 3; ++col) {
            r.shading = shadings[col];
            phong_target_clear(&cell, phong_v3(0.04f, 0.045f, 0.055f), 1.0f);
            draw(&cell, &sphere, &mats[row], &env, &r, "phong_draw (contact sheet)");
            blit(sheet, sheet_w, LABEL_W + GAP + col * (CELL + GAP),
                 HEAD_H + GAP + row * (CELL + GAP), &cell);
        }
    }
    for (col = 0; col < 3; ++col)
        label_centred(sheet, sheet_w, sheet_h, LABEL_W + GAP + col * (CELL + GAP) + CELL / 2,
                      (HEAD_H + GAP - 2 * FONT_H) / 2 + 2, 2, label_colour, shading_names[col]);
    for (row = 0; row < 3; ++row) {
        int y = HEAD_H + GAP + row * (CELL + GAP) + CELL / 2 - 2 * FONT_H;
        font_draw(sheet, sheet_w, sheet_h, 10, y, 2, label_colour, mat_names[row]);
        font_draw(sheet, sheet_w, sheet_h, 10, y + 2 * FONT_H + 6, 2, note_colour, mat_notes[row]);
    }
    write_image(dir, "contact_sheet", sheet, sheet_w, sheet_h,
                "rows copper, plastic, pottery (the course's Table 1); columns flat, Gouraud, "
                "Phong shading; 24x12 UV sphere, one directional light plus ambient; labelled");

    phong_target_destroy(&cell);
    phong_mesh_free(&sphere);
    free(sheet);
}

/* ------------------------------------------------------------------------
 * 2. Light gallery: one light type per panel, on a plane with two spheres.
 * ------------------------------------------------------------------------ */

#define PANEL_W 320
#define PANEL_H 240

typedef struct scene {
    phong_mesh plane, sphere;
    phong_material floor_mat, ball_a, ball_b;
    phong_mat4 plane_model, ball_a_model, ball_b_model;
    phong_render r;
} scene;

static phong_mat4 place_ball(phong_vec3 centre, float radius) {
    return phong_mat4_mul(phong_mat4_translate(centre),
                          phong_mat4_scale(phong_v3(radius, radius, radius)));
}

static void scene_make(scene *s) {
    check(phong_mesh_plane(&s->plane, 8, 8), "phong_mesh_plane");
    check(phong_mesh_sphere(&s->sphere, 48, 24), "phong_mesh_sphere");
    s->floor_mat = phong_material_make(phong_v3(0.7f, 0.7f, 0.68f), phong_v3(0.3f, 0.3f, 0.3f), 20);
    s->ball_a = phong_material_copper();
    s->ball_b = phong_material_plastic();
    /* The plane z = 0 of [-1,1]^2, turned to face +y and spread to [-4,4]^2. */
    s->plane_model = phong_mat4_mul(phong_mat4_rotate(deg(-90.0f), phong_v3(1, 0, 0)),
                                    phong_mat4_scale(phong_v3(4.0f, 4.0f, 1.0f)));
    s->ball_a_model = place_ball(phong_v3(-1.1f, 0.8f, 0.1f), 0.8f);
    s->ball_b_model = place_ball(phong_v3(1.3f, 0.55f, 1.1f), 0.55f);

    memset(&s->r, 0, sizeof s->r);
    s->r.view =
        phong_mat4_look_at(phong_v3(0.0f, 4.6f, 6.6f), phong_v3(0, 0.1f, 0.2f), phong_v3(0, 1, 0));
    s->r.projection =
        phong_mat4_perspective(deg(40.0f), (float)PANEL_W / (float)PANEL_H, 0.1f, 30.0f);
    s->r.shading = PHONG_SHADING_PHONG;
    s->r.cull = PHONG_CULL_BACK;
}

static void scene_free(scene *s) {
    phong_mesh_free(&s->plane);
    phong_mesh_free(&s->sphere);
}

static void scene_render(scene *s, phong_target *t, const phong_light *light) {
    phong_lighting env;
    memset(&env, 0, sizeof env);
    env.ambient = phong_v3(0.06f, 0.06f, 0.06f);
    env.lights = light;
    env.light_count = 1;
    phong_target_clear(t, phong_v3(0.01f, 0.012f, 0.016f), 1.0f);
    s->r.model = s->plane_model;
    draw(t, &s->plane, &s->floor_mat, &env, &s->r, "phong_draw (plane)");
    s->r.model = s->ball_a_model;
    draw(t, &s->sphere, &s->ball_a, &env, &s->r, "phong_draw (copper sphere)");
    s->r.model = s->ball_b_model;
    draw(t, &s->sphere, &s->ball_b, &env, &s->r, "phong_draw (plastic sphere)");
}

#define LIGHT_COUNT 6
#define GRID_COLS   3
#define GRID_ROWS   2

static void light_gallery(const char *dir) {
    const phong_vec3 white = phong_v3(1, 1, 1);
    const phong_vec3 warm = phong_v3(1.0f, 0.92f, 0.8f);
    const phong_vec3 high = phong_v3(0.4f, 4.2f, 1.2f);
    const phong_vec3 low = phong_v3(0.1f, 0.7f, 1.6f);
    phong_light lights[LIGHT_COUNT];
    static const char *const names[LIGHT_COUNT] = {
        "light_directional", "light_point",      "light_spot",
        "light_cone",        "light_attenuated", "light_attenuated_quadratic"};
    static const char *const what[LIGHT_COUNT] = {
        "directional light (parallel rays from the upper left)",
        "point (positional) light 2 units above the plane between the spheres, no attenuation",
        "spot light, (cos a)^20 (EQ 7), from above aimed at the plane in front of the spheres",
        "cone light, 25 degree half-angle (EQ 8-9), hard-edged footprint",
        "attenuated point light, f = min(1, 1.0 / D) (EQ 10), low over the plane",
        "attenuated point light, f = min(1, 1 / (0.3 + 0.2 D + 0.8 D^2)) (EQ 11), low"};
    static const char *const titles[LIGHT_COUNT] = {
        "directional", "point", "spot", "cone", "EQ 10 attenuation", "EQ 11 attenuation"};
    static const char *const notes[LIGHT_COUNT] = {
        "parallel rays",     "positional, no attenuation",
        "(cos a)^20, EQ 7",  "25 deg half-angle, EQ 8-9",
        "f = min(1, 1 / D)", "f = min(1, 1 / (0.3 + 0.2 D + 0.8 D^2))"};
    const int grid_w = GRID_COLS * PANEL_W + (GRID_COLS + 1) * GAP;
    const int grid_h = GRID_ROWS * PANEL_H + (GRID_ROWS + 1) * GAP;
    unsigned char *grid = image_alloc(grid_w, grid_h, 24);
    scene s;
    phong_target panel;
    int i;

    lights[0] = phong_light_directional(phong_v3(-1.0f, 1.5f, 0.8f), white, 1.0f);
    lights[1] = phong_light_positional(phong_v3(0.1f, 2.0f, 0.2f), white, 1.0f);
    lights[2] =
        phong_light_spot(high, phong_sub(phong_v3(0.2f, 0.0f, 1.6f), high), 20.0f, warm, 1.2f);
    lights[3] =
        phong_light_cone(high, phong_sub(phong_v3(0.0f, 0.0f, 0.8f), high), deg(25.0f), warm, 1.0f);
    lights[4] = phong_light_attenuated(low, 1.0f, white, 1.0f);
    lights[5] = phong_light_attenuated_quadratic(low, 0.3f, 0.2f, 0.8f, white, 1.0f);

    scene_make(&s);
    target_make(&panel, PANEL_W, PANEL_H);
    for (i = 0; i < LIGHT_COUNT; ++i) {
        int gx = i % GRID_COLS, gy = i / GRID_COLS;
        scene_render(&s, &panel, &lights[i]);
        write_target(dir, names[i], &panel, what[i]);
        blit(grid, grid_w, GAP + gx * (PANEL_W + GAP), GAP + gy * (PANEL_H + GAP), &panel);
        /* in the dark above the floor */
        font_draw(grid, grid_w, grid_h, GAP + gx * (PANEL_W + GAP) + 8,
                  GAP + gy * (PANEL_H + GAP) + 6, 2, label_colour, titles[i]);
        font_draw(grid, grid_w, grid_h, GAP + gx * (PANEL_W + GAP) + 8,
                  GAP + gy * (PANEL_H + GAP) + 6 + 2 * FONT_H + 4, 1, note_colour, notes[i]);
    }
    write_image(dir, "lights", grid, grid_w, grid_h,
                "the light types, left to right, top to bottom: directional, point, spot, cone, "
                "attenuated EQ 10, attenuated EQ 11; Phong shading, low ambient; labelled");

    phong_target_destroy(&panel);
    scene_free(&s);
    free(grid);
}

int main(int argc, char **argv) {
    const char *dir = "out";
    int i;
    argv = cli_args(&demo_cli, &argc, argv);
    for (i = 1; i < argc; ++i) {
        if (cli_is_help(argv[i])) {
            cli_help(&demo_cli);
        } else if (strcmp(argv[i], "--out") == 0) {
            dir = cli_value(&demo_cli, argc, argv, &i);
        } else if (strcmp(argv[i], "--format") == 0) {
            const char *f = cli_value(&demo_cli, argc, argv, &i);
            if (strcmp(f, "ppm") != 0 && strcmp(f, "png") != 0)
                cli_bad_value(&demo_cli, "--format", f, "ppm or png");
            out_png = strcmp(f, "png") == 0;
        } else {
            cli_unknown(&demo_cli, argv[i]);
        }
    }
    make_dirs(dir);
    contact_sheet(dir);
    light_gallery(dir);
    return 0;
}
