/* test_files.c - PNG files from phong_write_png and phong_write_png_pixels,
 * read back by the tests' own reader (png_check.h: chunks, CRC-32, stored
 * deflate blocks, Adler-32): the pixels are the ones given, RGBA is kept
 * when some alpha is not 255 and RGB written otherwise. The writers' file
 * guarantees are in test_stability.c; OBJ reading in test_parsers.c. */
#include "png_check.h"

#include <unistd.h>

/* A w x h RGBA pattern (every byte varies); alpha 255 everywhere when opaque. */
static unsigned char *pattern_rgba(int w, int h, int opaque) {
    unsigned char *p = (unsigned char *)malloc((size_t)w * (size_t)h * 4u);
    int x, y;
    assert_non_null(p);
    for (y = 0; y < h; y++)
        for (x = 0; x < w; x++) {
            unsigned char *q = p + ((size_t)y * (size_t)w + (size_t)x) * 4u;
            q[0] = (unsigned char)x;
            q[1] = (unsigned char)y;
            q[2] = (unsigned char)(x * 7 + y * 13);
            q[3] = opaque ? 255 : (unsigned char)(x ^ y);
        }
    return p;
}

/* An image of several stored blocks: RGB rows of 1 + 3 * 300 bytes, 250 of
 * them, are 225250 bytes = 3 full blocks of 65535 + 28645; RGBA rows of
 * 1 + 4 * 300, 300250 bytes = 4 full blocks + 38110. Opaque RGBA in: RGB
 * back; translucent: RGBA back, every byte as given. */
static void test_png_pixels_round_trip(void **state) {
    const int w = 300, h = 250;
    int opaque;
    (void)state;
    for (opaque = 0; opaque < 2; opaque++) {
        unsigned char *rgba = pattern_rgba(w, h, opaque), *back;
        int x, y, rw, rh, ch;
        assert_int_equal(phong_write_png_pixels("files_round_trip.png", rgba, w, h, 4), PHONG_OK);
        back = png_check_read("files_round_trip.png", &rw, &rh, &ch);
        assert_true(rw == w && rh == h);
        assert_int_equal(ch, opaque ? 3 : 4);
        for (y = 0; y < h; y++)
            for (x = 0; x < w; x++) {
                size_t i = (size_t)y * (size_t)w + (size_t)x;
                assert_memory_equal(back + i * (size_t)ch, rgba + i * 4u, (size_t)ch);
            }
        free(back);
        free(rgba);
    }
    assert_int_equal(unlink("files_round_trip.png"), 0);
}

/* 1x1 RGB (one block of 4 bytes); bad arguments write nothing. */
static void test_png_pixels_small_and_bad(void **state) {
    static const unsigned char px[4] = {10, 20, 30, 0};
    unsigned char *back;
    int w, h, ch;
    (void)state;
    assert_int_equal(phong_write_png_pixels("files_tiny.png", px, 1, 1, 3), PHONG_OK);
    back = png_check_read("files_tiny.png", &w, &h, &ch);
    assert_true(w == 1 && h == 1 && ch == 3);
    assert_memory_equal(back, px, 3);
    free(back);
    assert_int_equal(phong_write_png_pixels("files_tiny.png", px, 1, 1, 4), PHONG_OK);
    back = png_check_read("files_tiny.png", &w, &h, &ch);
    assert_true(w == 1 && h == 1 && ch == 4); /* alpha 0: kept */
    assert_memory_equal(back, px, 4);
    free(back);
    assert_int_equal(unlink("files_tiny.png"), 0);
    assert_int_equal(phong_write_png_pixels("files_bad.png", NULL, 1, 1, 3),
                     PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_write_png_pixels("files_bad.png", px, 1, 1, 2),
                     PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_write_png_pixels("files_bad.png", px, 0, 1, 3), PHONG_ERROR_BAD_SIZE);
    assert_int_equal(phong_write_png_pixels("files_bad.png", px, 1, PHONG_MAX_TARGET_SIZE + 1, 3),
                     PHONG_ERROR_BAD_SIZE);
    assert_int_equal(phong_write_png(NULL, NULL), PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(access("files_bad.png", F_OK), -1);
}

/* phong_write_png of a target: rgba8's bytes; a drawn square on a clear of
 * alpha 0 is RGBA (alpha 255 on the square, 0 elsewhere), the same drawn on
 * an opaque clear is RGB. A target of rgb only: saturated and, with srgb,
 * encoded as phong_write_ppm does (the same bytes as its P6 file). */
static void test_png_of_target(void **state) {
    const int W = 8, H = 6;
    phong_vec3 pos[4] = {{-0.5f, -0.5f, 0}, {0.5f, -0.5f, 0}, {0.5f, 0.5f, 0}, {-0.5f, 0.5f, 0}};
    unsigned idx[6] = {0, 1, 2, 0, 2, 3};
    phong_mesh m;
    phong_material mat = mat_solid(1.0f, 0.5f, 0.25f);
    phong_lighting env = env_ambient();
    phong_render r = phong_render_defaults();
    phong_target t;
    unsigned char *back, *ppm;
    int opaque, w, h, ch, i, pw, ph;
    (void)state;
    memset(&m, 0, sizeof m);
    m.positions = pos;
    m.vertex_count = 4;
    m.indices = idx;
    m.triangle_count = 2;
    r.shading = PHONG_SHADING_FLAT;
    for (opaque = 0; opaque < 2; opaque++) {
        assert_int_equal(phong_target_create(&t, W, H, PHONG_BUFFER_SRGB8 | PHONG_BUFFER_DEPTH),
                         PHONG_OK);
        phong_target_clear_rgba(&t, phong_v3(0.1f, 0.2f, 0.3f), opaque ? 1.0f : 0.0f, 1.0f);
        assert_int_equal(phong_draw(&t, &m, &mat, &env, &r, NULL), PHONG_OK);
        assert_int_equal(phong_write_png("files_target.png", &t), PHONG_OK);
        back = png_check_read("files_target.png", &w, &h, &ch);
        assert_true(w == W && h == H);
        assert_int_equal(ch, opaque ? 3 : 4);
        for (i = 0; i < W * H; i++) {
            int x = i % W, y = i / W, in = x >= 2 && x < 6 && y >= 1 && y < 4; /* [2,6)x[1.5,4.5) */
            assert_memory_equal(back + (size_t)i * (size_t)ch, t.rgba8 + 4 * i, (size_t)ch);
            if (!opaque)
                assert_int_equal(back[4 * i + 3], in ? 255 : 0);
        }
        free(back);
        phong_target_destroy(&t);
    }
    assert_int_equal(phong_target_create(&t, W, H, PHONG_BUFFER_RGB), PHONG_OK);
    t.srgb = 1;
    phong_target_clear(&t, phong_v3(0.2f, 1.5f, -1.0f), 1.0f); /* 1.5 saturates, -1 is 0 */
    assert_int_equal(phong_write_png("files_target.png", &t), PHONG_OK);
    assert_int_equal(phong_write_ppm("files_target.ppm", &t), PHONG_OK);
    back = png_check_read("files_target.png", &w, &h, &ch);
    assert_int_equal(phong_read_ppm("files_target.ppm", &ppm, &pw, &ph), PHONG_OK);
    assert_true(w == W && h == H && ch == 3 && pw == W && ph == H);
    assert_memory_equal(back, ppm, (size_t)(W * H * 3));
    assert_true(back[0] == 124 && back[1] == 255 && back[2] == 0); /* sRGB of 0.2: 123.6 */
    free(back);
    phong_free(ppm);
    phong_target_destroy(&t);
    assert_int_equal(unlink("files_target.png"), 0);
    assert_int_equal(unlink("files_target.ppm"), 0);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_png_pixels_round_trip),
        cmocka_unit_test(test_png_pixels_small_and_bad),
        cmocka_unit_test(test_png_of_target),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
