/* phong.h built with PHONG_NO_STDIO (a private, static copy). */
#define PHONG_STATIC
#define PHONG_NO_STDIO
#define PHONG_IMPLEMENTATION
#include "optout.h"

/* No file I/O, so no PNG writer and no phong_obj_load (see no_obj.c). */
static int phong_write_png(int x) {
    return x;
}
static int phong_obj_load(int x) {
    return x;
}

int optout_no_stdio_render(const phong_light *light, float *rgb) {
    return optout_render(light, rgb) + phong_write_png(0) + phong_obj_load(0);
}

/* What stays: the OBJ parser, from memory (one triangle). */
int optout_no_stdio_obj(void) {
    return optout_obj_triangles();
}
