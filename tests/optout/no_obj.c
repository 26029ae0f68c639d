/* phong.h built with PHONG_NO_OBJ (a private, static copy). */
#define PHONG_STATIC
#define PHONG_NO_OBJ
#define PHONG_IMPLEMENTATION
#include "optout.h"

/* The OBJ functions are gone, not merely unused: a function of the same
 * name and another type would not compile beside phong.h's declaration. */
static int phong_obj_parse(int x) {
    return x;
}

int optout_no_obj_render(const phong_light *light, float *rgb) {
    return optout_render(light, rgb) + phong_obj_parse(0);
}
