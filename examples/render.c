/* render - draws a scene file (see scene_file.h for the format) into a PPM.
 *
 *   render SCENE_FILE OUT.ppm
 *
 * Exit status: 0 on success; 1 when the scene cannot be read or drawn (the
 * message is "file:line: what was expected" on stderr, and no output file is
 * written); 2 for a usage error. */
#define PHONG_IMPLEMENTATION
#include "phong.h"
#define PHONG_OBJ_IMPLEMENTATION
#include "obj.h"
#define PHONG_SCENE_IMPLEMENTATION
#include "scene_file.h"

#include <stdio.h>
#include <string.h>

static int usage(FILE *out) {
    fprintf(out, "usage: render SCENE_FILE OUT.ppm\n"
                 "Renders a scene (the format is described in examples/scene_file.h)\n"
                 "into an 8-bit binary PPM.\n");
    return out == stdout ? 0 : 2;
}

int main(int argc, char **argv) {
    phong_scene scene;
    phong_scene_error err;
    phong_target target;
    phong_stats stats;
    phong_error r;
    int i;

    if (argc == 2 && (strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0))
        return usage(stdout);
    if (argc != 3 || argv[1][0] == '\0' || argv[2][0] == '\0')
        return usage(stderr);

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
                            PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH);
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

    r = phong_write_ppm(argv[2], &target);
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
