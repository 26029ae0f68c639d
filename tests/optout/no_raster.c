/* phong.h built with PHONG_NO_RASTER (a private, static copy): lighting only. */
#define PHONG_STATIC
#define PHONG_NO_RASTER
#define PHONG_IMPLEMENTATION
#include "optout.h"

#ifdef PHONG_MAX_TARGET_SIZE
#error "PHONG_NO_RASTER still declares the rasterizer"
#endif

phong_vec3 optout_no_raster_shade(const phong_light *light) {
    return optout_shade(light);
}
