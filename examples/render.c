/* render - draws a scene file (see scene_file.h for the format) into an image.
 *
 *   render SCENE_FILE OUT.ppm|OUT.pfm|OUT.png
 *
 * The extension of OUT chooses the format: .ppm 8-bit binary PPM, .pfm float
 * PFM (linear RGB, unclamped), .png 8-bit PNG; any other is a usage error.
 * Exit status: 0 on success; 1 when the scene cannot be read or drawn (the
 * message is "file:line: what was expected" on stderr, and no output file is
 * written); 2 for a usage error (no file is written either). */
#define PHONG_IMPLEMENTATION
#include "phong.h"
#define PHONG_OBJ_IMPLEMENTATION
#include "obj.h"
#define PHONG_SCENE_IMPLEMENTATION
#include "scene_file.h"

#include "cli.h"
#include "png_write.h"

#include <stdio.h>
#include <string.h>

static const cli render_cli = {
    "render", "usage: render SCENE_FILE OUT.ppm|OUT.pfm|OUT.png\n",
    "Renders a scene described in a text file (the format is in examples/scene_file.h;\n"
    "examples/scenes/ has three) and writes the image to OUT. The extension of OUT\n"
    "chooses the format: .ppm 8-bit binary PPM, .pfm float PFM (linear RGB, not\n"
    "clamped), .png 8-bit PNG. A scene error names the file and line; then, as for\n"
    "any other error, no output file is written.\n"
    "\n"
    "Options:\n"
    "  -h, --help   print this help and exit\n"};

enum { OUT_PPM, OUT_PFM, OUT_PNG };

/* The format named by path's extension (any case), or -1. */
static int out_format(const char *path) {
    static const char *const ext[3] = {".ppm", ".pfm", ".png"};
    size_t n = strlen(path);
    int f, i;
    for (f = 0; f < 3; f++) {
        if (n <= 4)
            continue;
        for (i = 0; i < 4; i++) {
            char c = path[n - 4 + (size_t)i];
            if (c >= 'A' && c <= 'Z')
                c = (char)(c - 'A' + 'a');
            if (c != ext[f][i])
                break;
        }
        if (i == 4)
            return f;
    }
    return -1;
}

static phong_error write_out(const char *path, int format, const phong_target *t) {
    if (format == OUT_PFM)
        return phong_write_pfm(path, t);
    if (format == OUT_PNG)
        return png_write_rgb(path, t->rgba8, t->width, t->height, 4) == 0 ? PHONG_OK
                                                                          : PHONG_ERROR_IO;
    return phong_write_ppm(path, t);
}

int main(int argc, char **argv) {
    phong_scene scene;
    phong_scene_error err;
    phong_target target;
    phong_stats stats;
    phong_error r;
    int i, nfiles = 0, format;
    const char *files[2] = {NULL, NULL};

    for (i = 1; i < argc; i++) {
        if (cli_is_help(argv[i]))
            cli_help(&render_cli);
        else if (argv[i][0] == '-' && argv[i][1] != '\0')
            cli_unknown(&render_cli, argv[i]);
        else if (nfiles == 2 || argv[i][0] == '\0')
            cli_fail(&render_cli, nfiles == 2 ? "too many arguments" : "empty file name");
        else
            files[nfiles++] = argv[i];
    }
    if (nfiles != 2)
        cli_fail(&render_cli, "expected a scene file and an output file");
    format = out_format(files[1]);
    if (format < 0)
        cli_bad_value(&render_cli, "OUT", files[1], "a file name ending in .ppm, .pfm or .png");
    /* Every option exits, so the two names are argv[1] and argv[2]. */

    r = phong_scene_load(argv[1], &scene, &err);
    if (r != PHONG_OK) {
        if (err.line > 0)
            fprintf(stderr, "%s:%d: %s\n", err.file, err.line, err.message);
        else
            fprintf(stderr, "%s: %s\n", err.file[0] ? err.file : argv[1],
                    err.message[0] ? err.message : phong_error_string(r));
        return 1;
    }

    r = phong_target_create(&target, scene.width, scene.height,
                            (format == OUT_PFM ? PHONG_BUFFER_RGB : PHONG_BUFFER_RGBA8) |
                                PHONG_BUFFER_DEPTH);
    if (r != PHONG_OK) {
        fprintf(stderr, "render: cannot create a %dx%d target: %s\n", scene.width, scene.height,
                phong_error_string(r));
        phong_scene_free(&scene);
        return 1;
    }
    target.srgb = scene.srgb;
    phong_target_clear(&target, scene.background, 1.0f);

    memset(&stats, 0, sizeof stats);
    for (i = 0; i < scene.object_count; i++) {
        const phong_scene_object *o = &scene.objects[i];
        phong_render rs = scene.render;
        rs.model = o->model;
        rs.shading = o->shading;
        r = phong_draw(&target, &o->mesh, &o->material, &scene.lighting, &rs, &stats);
        if (r != PHONG_OK) {
            fprintf(stderr, "%s:%d: cannot draw this object: %s\n", argv[1], o->line,
                    phong_error_string(r));
            phong_target_destroy(&target);
            phong_scene_free(&scene);
            return 1;
        }
    }

    r = write_out(argv[2], format, &target);
    if (r != PHONG_OK) {
        fprintf(stderr, "render: cannot write %s: %s\n", argv[2], phong_error_string(r));
        phong_target_destroy(&target);
        phong_scene_free(&scene);
        return 1;
    }
    printf("%s: %dx%d, %d objects, %d lights, %ld triangles, %ld pixels written\n", argv[2],
           scene.width, scene.height, scene.object_count, scene.light_count, stats.triangles,
           stats.pixels);
    phong_target_destroy(&target);
    phong_scene_free(&scene);
    return 0;
}
