/* phong.h built with PHONG_NO_CONE (a private, static copy). */
#define PHONG_STATIC
#define PHONG_NO_CONE
#define PHONG_IMPLEMENTATION
#include "optout.h"

int optout_no_cone_render(const phong_light *light, float *rgb) {
    return optout_render(light, rgb);
}
