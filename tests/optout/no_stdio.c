/* phong.h built with PHONG_NO_STDIO (a private, static copy). */
#define PHONG_STATIC
#define PHONG_NO_STDIO
#define PHONG_IMPLEMENTATION
#include "optout.h"

int optout_no_stdio_render(const phong_light *light, float *rgb) {
    return optout_render(light, rgb);
}

#ifdef PHONG_NO_STDIO
/* the file functions must be gone, not merely unused */
#define phong_write_ppm phong_write_ppm_must_not_exist
#endif
