/* phong.h built with PHONG_NO_PNG (a private, static copy). */
#define PHONG_STATIC
#define PHONG_NO_PNG
#define PHONG_IMPLEMENTATION
#include "optout.h"

/* The PNG writers are gone, not merely unused (see no_obj.c). */
static int phong_write_png(int x) {
    return x;
}

int optout_no_png_render(const phong_light *light, float *rgb) {
    return optout_render(light, rgb) + phong_write_png(0);
}

/* What stays: the OBJ parser (one triangle). */
int optout_no_png_obj(void) {
    return optout_obj_triangles();
}
