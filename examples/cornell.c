/* cornell.c - the Cornell box from its OBJ and MTL files, each wall in its
 * own material, to cornell.png.
 *
 *   cornell [MODEL.obj [OUT.png]]   (default: the shipped cornell_box.obj)
 *
 * The whole program is a model load, a camera and phong_draw_model: the
 * usemtl groups of the OBJ are drawn in the materials its mtllib file
 * defines (red and green side walls, white walls and blocks), and what the
 * MTL holds that the course's model does not draw is listed. */
#include <stdio.h>
#include <string.h>
#include "phong.h"

#ifndef PHONG_SOURCE_DIR
#define PHONG_SOURCE_DIR "."
#endif

int main(int argc, char **argv) {
    const char *in = argc > 1 ? argv[1] : PHONG_SOURCE_DIR "/examples/scenes/cornell_box.obj";
    const char *out = argc > 2 ? argv[2] : "cornell.png";
    phong_vec3 eye = phong_v3(278, 273, -800); /* Cornell's camera, in mm */
    phong_light lamp = phong_light_positional(phong_v3(278, 500, 279), phong_v3(1, 1, 1), 0.8f);
    phong_lighting env = phong_lighting_defaults();
    phong_render r = phong_render_defaults();
    phong_material grey = phong_material_make(phong_v3(0.7f, 0.7f, 0.7f), phong_v3(0, 0, 0), 1);
    phong_obj_model model;
    phong_obj_error err;
    phong_target t;
    phong_error e;
    if (argc > 3 || (argc > 1 && (!strcmp(argv[1], "-h") || !strcmp(argv[1], "--help")))) {
        fprintf(argc > 3 ? stderr : stdout, "usage: cornell [MODEL.obj [OUT.png]]\n");
        return argc > 3 ? 2 : 0;
    }
    e = phong_obj_load_model(in, &model, &err);
    if (e != PHONG_OK) {
        fprintf(stderr, "%s:%d: %s\n", in, err.line, err.message);
        return 1;
    }
    if (model.unsupported)
        fprintf(stderr, "cornell: not drawn: %s\n", model.unsupported_list);
    env.ambient = phong_v3(0.25f, 0.25f, 0.25f);
    env.lights = &lamp;
    env.light_count = 1;
    r.view = phong_mat4_look_at(eye, phong_v3(278, 273, 0), phong_v3(0, 1, 0));
    r.projection = phong_mat4_perspective(0.686f, 1.0f, 10.0f, 3000.0f); /* 39.3 degrees */
    e = phong_target_create(&t, 512, 512, PHONG_BUFFER_SRGB8 | PHONG_BUFFER_DEPTH);
    if (e == PHONG_OK) {
        phong_target_clear(&t, phong_v3(0, 0, 0), 1.0f);
        e = phong_draw_model(&t, &model, &grey, &env, &r, NULL); /* grey: groups without one */
    }
    if (e == PHONG_OK)
        e = phong_write_png(out, &t);
    if (e == PHONG_OK)
        printf("%s: %d groups in %d materials\n", out, model.group_count, model.material_count);
    else
        fprintf(stderr, "cornell: %s\n", phong_error_string(e));
    phong_obj_model_free(&model);
    phong_target_destroy(&t);
    return e == PHONG_OK ? 0 : 1;
}
