/* test_files.c - the image files: PPM and PFM from a target (bytes, header,
 * row order), PNG from phong_write_png and phong_write_png_pixels read back
 * by the tests' own reader (png_check.h: chunks, CRC-32, the inflated
 * stream, Adler-32, the row filters undone: the pixels are the ones given,
 * RGBA is kept when some alpha is not 255 and RGB written otherwise; smooth
 * images shrink, noise is stored), and what the one safe writer
 * behind them all does to the file system: a fresh temporary, devices,
 * FIFOs and links written in place, failures leaving nothing behind,
 * concurrent writers, long names. OBJ and scene reading: test_parsers.c.
 *
 * The writer cases that need a second process skip where PHONG_TEST_NO_FORK
 * is set (test_fork.h). */
#include "test_fork.h"

#include "png_check.h"

#include <unistd.h>

/* ---- PPM and PFM ----------------------------------------------------------------------------- */

/* Files are written in the working directory under names of this suite only. */
#define PPM_NAME "files_roundtrip.ppm"

#define PFM_NAME "files_header.pfm"

static int file_exists(const char *path) {
    FILE *f = fopen(path, "rb");
    if (f)
        fclose(f);
    return f != NULL;
}

/* From rgb floats: each value k/255 must come back as the byte k; values outside [0, 1]
 * saturate (-1 -> 0, 2 -> 255). From rgba8: the RGB bytes as stored. */
static void test_ppm_roundtrip(void **state) {
    const int W = 7, H = 5;
    phong_target t;
    unsigned char want[7 * 5 * 3], *got = NULL;
    int i, w = 0, h = 0;
    (void)state;
    assert_int_equal(phong_target_create(&t, W, H, PHONG_BUFFER_RGB), PHONG_OK);
    for (i = 0; i < W * H * 3; i++) {
        int k = (i * 37 + 11) % 256;
        t.rgb[i] = (float)k / 255.0f;
        want[i] = (unsigned char)k;
    }
    t.rgb[0] = -1.0f;
    want[0] = 0;
    t.rgb[1] = 2.0f;
    want[1] = 255;
    remove(PPM_NAME);
    assert_int_equal(phong_write_ppm(PPM_NAME, &t), PHONG_OK);
    assert_false(file_exists(PPM_NAME ".part"));
    assert_int_equal(phong_read_ppm(PPM_NAME, &got, &w, &h), PHONG_OK);
    assert_int_equal(w, W);
    assert_int_equal(h, H);
    assert_memory_equal(got, want, sizeof want);
    phong_free(got);
    phong_target_destroy(&t);

    assert_int_equal(phong_target_create(&t, W, H, PHONG_BUFFER_RGBA8), PHONG_OK);
    for (i = 0; i < W * H; i++) {
        int k;
        for (k = 0; k < 4; k++)
            t.rgba8[4 * i + k] = (unsigned char)((i * 13 + k * 71 + 5) % 256);
        for (k = 0; k < 3; k++)
            want[3 * i + k] = t.rgba8[4 * i + k];
    }
    assert_int_equal(phong_write_ppm(PPM_NAME, &t), PHONG_OK);
    got = NULL;
    assert_int_equal(phong_read_ppm(PPM_NAME, &got, &w, &h), PHONG_OK);
    assert_int_equal(w, W);
    assert_int_equal(h, H);
    assert_memory_equal(got, want, sizeof want);
    phong_free(got);
    phong_target_destroy(&t);
    remove(PPM_NAME);
}

static void test_ppm_bad_directory(void **state) {
    const char *path = "test_raster_no_such_dir/sub/out.ppm";
    phong_target t;
    unsigned char *got = (unsigned char *)&t;
    int w, h;
    (void)state;
    assert_int_equal(phong_target_create(&t, 4, 4, PHONG_BUFFER_RGB), PHONG_OK);
    phong_target_clear(&t, phong_v3(0.5f, 0.5f, 0.5f), 1.0f);
    assert_int_equal(phong_write_ppm(path, &t), PHONG_ERROR_IO);
    assert_int_equal(phong_write_pfm(path, &t), PHONG_ERROR_IO);
    assert_false(file_exists(path));
    assert_false(file_exists("test_raster_no_such_dir/sub/out.ppm.part"));
    assert_int_equal(phong_read_ppm(path, &got, &w, &h), PHONG_ERROR_IO);
    assert_null(got);
    got = (unsigned char *)&t;
    /* a directory opens but cannot be read: an I/O error, not a format one */
    assert_int_equal(phong_read_ppm(".", &got, &w, &h), PHONG_ERROR_IO);
    assert_null(got);
    phong_target_destroy(&t);
}

/* PFM: "PF\n<w> <h>\n-1.0\n" (negative scale: little-endian), then float RGB rows from the
 * BOTTOM row up. */
static void test_pfm_header(void **state) {
    const int W = 3, H = 2;
    const char *hdr = "PF\n3 2\n-1.0\n";
    phong_target t;
    unsigned char buf[256];
    size_t n, hl = strlen(hdr);
    FILE *f;
    int i, x, y, c;
    (void)state;
    assert_int_equal(phong_target_create(&t, W, H, PHONG_BUFFER_RGB), PHONG_OK);
    for (i = 0; i < W * H * 3; i++)
        t.rgb[i] = 0.125f * (float)i - 0.5f;
    remove(PFM_NAME);
    assert_int_equal(phong_write_pfm(PFM_NAME, &t), PHONG_OK);
    f = fopen(PFM_NAME, "rb");
    assert_non_null(f);
    n = fread(buf, 1, sizeof buf, f);
    fclose(f);
    assert_int_equal(n, hl + (size_t)(W * H * 12));
    assert_memory_equal(buf, hdr, hl);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++)
            for (c = 0; c < 3; c++) {
                const unsigned char *p = buf + hl + ((size_t)((y * W + x) * 3 + c)) * 4;
                uint32_t u = (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 |
                             (uint32_t)p[3] << 24;
                float v;
                memcpy(&v, &u, 4);
                /* file row y is image row H - 1 - y */
                assert_true(v == t.rgb[((H - 1 - y) * W + x) * 3 + c]);
            }
    remove(PFM_NAME);
    phong_target_destroy(&t);
}

/* ---- PNG ------------------------------------------------------------------------------------- */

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

/* A pattern image (deflated in blocks with their own codes; rows of 1 + 3
 * or 4 * 300 bytes, 250 of them). Opaque RGBA in: RGB back; translucent:
 * RGBA back, every byte as given. */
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

/* The file's size: deflated, a smooth image shrinks to a fraction of its
 * rows (here, a vertical gradient whose rows differ by one level: the up
 * filter makes them runs); noise does not shrink, and is stored, 5 bytes a
 * 65535-byte block beside the rows. Both read back exactly. */
static void test_png_compresses(void **state) {
    const int w = 640, h = 480;
    const size_t raw = (size_t)h * (1u + 3u * (size_t)w);
    unsigned char *px = (unsigned char *)malloc((size_t)w * (size_t)h * 3u), *back;
    uint32_t r = 7u;
    size_t i, size;
    int k, rw, rh, ch;
    (void)state;
    assert_non_null(px);
    for (k = 0; k < 2; k++) {
        for (i = 0; i < (size_t)w * (size_t)h * 3u; i++) {
            r = r * 1664525u + 1013904223u;
            px[i] =
                k ? (unsigned char)(r >> 24) : (unsigned char)(i / (3u * (size_t)w) / 2u + i % 3u);
        }
        assert_int_equal(phong_write_png_pixels("files_size.png", px, w, h, 3), PHONG_OK);
        free(png_check_file("files_size.png", &size));
        if (k)
            assert_int_equal(size,
                             8u + 25u + 12u + 2u + raw + 5u * ((raw + 65534u) / 65535u) + 4u + 12u);
        else
            assert_true(size < raw / 50u);
        back = png_check_read("files_size.png", &rw, &rh, &ch);
        assert_true(rw == w && rh == h && ch == 3);
        assert_memory_equal(back, px, (size_t)w * (size_t)h * 3u);
        free(back);
    }
    free(px);
    assert_int_equal(unlink("files_size.png"), 0);
}

/* 1x1 RGB and RGBA; bad arguments write nothing. */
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

/* ---- what the writer touches ----------------------------------------------------------------- */

#ifdef HAVE_FORK
#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <errno.h>

/* The 2 x 2 image every writer test writes, and its exact PPM bytes. */
static const unsigned char wr_px[12] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
static const char wr_hdr[] = "P6\n2 2\n255\n";

/* A fresh directory in the working directory (the build directory). */
static void wr_mkdir(char *dir) {
    strcpy(dir, "phong_wr_XXXXXX");
    assert_non_null(mkdtemp(dir));
}

/* dir/name in buf. */
static const char *wr_path(char *buf, const char *dir, const char *name) {
    snprintf(buf, 512, "%s/%s", dir, name);
    return buf;
}

static size_t wr_read(const char *path, unsigned char *buf, size_t cap) {
    FILE *f = fopen(path, "rb");
    size_t n;
    if (!f)
        return (size_t)-1;
    n = fread(buf, 1, cap, f);
    fclose(f);
    return n;
}

/* 1 when the file at path holds exactly the PPM of px. */
static int wr_is_image(const char *path, const unsigned char *px) {
    unsigned char buf[64];
    size_t h = sizeof wr_hdr - 1;
    return wr_read(path, buf, sizeof buf) == h + 12 && memcmp(buf, wr_hdr, h) == 0 &&
           memcmp(buf + h, px, 12) == 0;
}

static void wr_put(const char *path, const char *text) {
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, strlen(text), f), strlen(text));
    assert_int_equal(fclose(f), 0);
}

static int wr_has_text(const char *path, const char *text) {
    unsigned char buf[64];
    size_t n = strlen(text);
    return wr_read(path, buf, sizeof buf) == n && memcmp(buf, text, n) == 0;
}

/* Entries of dir other than . and .. */
static int wr_count(const char *dir) {
    DIR *d = opendir(dir);
    struct dirent *e;
    int n = 0;
    if (!d)
        return -1;
    while ((e = readdir(d)) != NULL)
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    closedir(d);
    return n;
}

/* Removes dir and the plain entries in it. */
static void wr_rmdir(const char *dir) {
    DIR *d = opendir(dir);
    struct dirent *e;
    char p[512];
    if (!d)
        return;
    while ((e = readdir(d)) != NULL)
        if (strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0)
            unlink(wr_path(p, dir, e->d_name));
    closedir(d);
    rmdir(dir);
}
#endif

/* An existing OUT.part (the old fixed temporary name) is neither truncated
 * nor removed: the writer's temporary is a fresh name created exclusively. */
static void test_write_leaves_other_files(void **state) {
#ifdef HAVE_FORK
    char dir[32], out[512], part[512];
    (void)state;
    wr_mkdir(dir);
    wr_put(wr_path(part, dir, "out.ppm.part"), "keep");
    assert_int_equal(phong_write_ppm_rgb8(wr_path(out, dir, "out.ppm"), wr_px, 2, 2), PHONG_OK);
    assert_true(wr_is_image(out, wr_px));
    assert_true(wr_has_text(part, "keep"));
    assert_int_equal(wr_count(dir), 2);
    wr_rmdir(dir);
#else
    (void)state;
    skip();
#endif
}

/* A character device as OUT is written in place and stays a device:
 * /dev/null takes the image (PHONG_OK), /dev/full refuses it (ENOSPC:
 * PHONG_ERROR_IO). Neither is replaced by a regular file. */
static void test_write_device_in_place(void **state) {
#ifdef HAVE_FORK
    struct stat st;
    (void)state;
    assert_int_equal(phong_write_ppm_rgb8("/dev/null", wr_px, 2, 2), PHONG_OK);
    assert_int_equal(stat("/dev/null", &st), 0);
    assert_true(S_ISCHR(st.st_mode));
    if (stat("/dev/full", &st) == 0 && S_ISCHR(st.st_mode)) {
        assert_int_equal(phong_write_ppm_rgb8("/dev/full", wr_px, 2, 2), PHONG_ERROR_IO);
        assert_int_equal(stat("/dev/full", &st), 0);
        assert_true(S_ISCHR(st.st_mode));
    }
#else
    (void)state;
    skip();
#endif
}

#ifdef HAVE_FORK
static char wr_fifo[512];

/* The reader: the whole stream from the FIFO must be the image. alarm()
 * ends it if no writer ever opens the FIFO. */
static int fifo_reader(void) {
    unsigned char buf[64];
    size_t n = 0;
    int fd;
    alarm(10);
    fd = open(wr_fifo, O_RDONLY);
    if (fd < 0)
        return 0;
    for (;;) {
        ssize_t got = read(fd, buf + n, sizeof buf - n);
        if (got <= 0)
            break;
        n += (size_t)got;
    }
    close(fd);
    return n == sizeof wr_hdr - 1 + 12 && memcmp(buf, wr_hdr, sizeof wr_hdr - 1) == 0 &&
           memcmp(buf + sizeof wr_hdr - 1, wr_px, 12) == 0;
}

static int fifo_write_ppm(void) {
    return phong_write_ppm_rgb8(wr_fifo, wr_px, 2, 2) == PHONG_OK;
}

/* The reader and the writer of a FIFO case (the PPM's, or the PNG's below). */
static int (*fifo_read)(void) = fifo_reader, (*fifo_write)(void) = fifo_write_ppm;

static int fifo_case(void) {
    struct stat st;
    pid_t pid;
    int status = 0, ok;
    alarm(20); /* a writer that blocks forever fails the case instead of hanging */
    pid = fork();
    if (pid < 0)
        return 0;
    if (pid == 0)
        _exit(fifo_read() ? 0 : 1);
    ok = fifo_write();
    ok = waitpid(pid, &status, 0) == pid && WIFEXITED(status) && WEXITSTATUS(status) == 0 && ok;
    return ok && stat(wr_fifo, &st) == 0 && S_ISFIFO(st.st_mode);
}

/* A FIFO made at dir/name, read by rd in a child while wr writes it, all in
 * a process of its own (a writer killed by a signal fails the case): 1 when
 * both did their part and the FIFO is still one. */
static int fifo_run(const char *dir, const char *name, int (*rd)(void), int (*wr)(void)) {
    if (mkfifo(wr_path(wr_fifo, dir, name), 0600) != 0)
        return 0;
    fifo_read = rd;
    fifo_write = wr;
    return run_isolated(fifo_case) == 1;
}
#endif

/* A FIFO as OUT: the image goes through it to a reader (another process)
 * and the FIFO stays a FIFO. */
static void test_write_fifo_in_place(void **state) {
#ifdef HAVE_FORK
    char dir[32];
    (void)state;
    wr_mkdir(dir);
    assert_true(fifo_run(dir, "pipe.ppm", fifo_reader, fifo_write_ppm));
    assert_int_equal(wr_count(dir), 1);
    wr_rmdir(dir);
#else
    (void)state;
    skip();
#endif
}

#ifdef HAVE_FORK
/* A reader that takes 16 bytes and leaves. */
static int fifo_reader_leaves(void) {
    unsigned char buf[16];
    int fd;
    alarm(10);
    fd = open(wr_fifo, O_RDONLY);
    if (fd < 0)
        return 0;
    if (read(fd, buf, sizeof buf) <= 0) {
        close(fd);
        return 0;
    }
    close(fd);
    return 1;
}

/* The writer: a PNG far larger than a pipe holds, so it is mid-write when the
 * reader leaves. The call must return PHONG_ERROR_IO with errno EPIPE (the
 * process killed by SIGPIPE fails the case), with no SIGPIPE left pending
 * and SIGPIPE's action as it was. */
static int fifo_write_after_reader_left(void) {
    const int w = 1024, h = 1024;
    unsigned char *px = (unsigned char *)malloc((size_t)w * (size_t)h * 4u);
    sigset_t pending;
    struct sigaction sa;
    int ok;
    uint32_t r = 1u;
    size_t i;
    if (!px)
        return 0;
    for (i = 0; i < (size_t)w * (size_t)h * 4u; i++) { /* noise: 4 MB however it is deflated */
        r = r * 1664525u + 1013904223u;
        px[i] = (unsigned char)(r >> 24);
    }
    errno = 0;
    ok = phong_write_png_pixels(wr_fifo, px, w, h, 4) == PHONG_ERROR_IO && errno == EPIPE;
    free(px);
    ok = ok && sigpending(&pending) == 0 && !sigismember(&pending, SIGPIPE);
    return ok && sigaction(SIGPIPE, NULL, &sa) == 0 && sa.sa_handler == SIG_DFL;
}
#endif

/* A FIFO whose reader goes away mid-image: the writer returns an error
 * instead of being killed by SIGPIPE ("the library never exits"). */
static void test_write_fifo_reader_leaves(void **state) {
#ifdef HAVE_FORK
    char dir[32];
    (void)state;
    wr_mkdir(dir);
    assert_true(fifo_run(dir, "pipe.png", fifo_reader_leaves, fifo_write_after_reader_left));
    wr_rmdir(dir);
#else
    (void)state;
    skip();
#endif
}

/* A symbolic link as OUT stays the same link and its target gets the image:
 * a relative link, a link to a link, a link into a subdirectory (relative
 * to the link's own directory) and a dangling link (its target is created). */
static void test_write_symlink_target(void **state) {
#ifdef HAVE_FORK
    char dir[32], sub[64], p[512], q[512], t[512], lk[64];
    struct stat st;
    (void)state;
    wr_mkdir(dir);
    wr_put(wr_path(t, dir, "real.ppm"), "old");
    assert_int_equal(symlink("real.ppm", wr_path(p, dir, "link.ppm")), 0);
    assert_int_equal(symlink("link.ppm", wr_path(q, dir, "link2.ppm")), 0);
    assert_int_equal(phong_write_ppm_rgb8(q, wr_px, 2, 2), PHONG_OK);
    assert_true(wr_is_image(t, wr_px));
    assert_true(lstat(p, &st) == 0 && S_ISLNK(st.st_mode));
    assert_true(lstat(q, &st) == 0 && S_ISLNK(st.st_mode));
    memset(lk, 0, sizeof lk);
    assert_int_equal(readlink(q, lk, sizeof lk - 1), 8);
    assert_string_equal(lk, "link.ppm");

    snprintf(sub, sizeof sub, "%s/sub", dir);
    assert_int_equal(mkdir(sub, 0700), 0);
    assert_int_equal(symlink("sub/in.ppm", wr_path(p, dir, "dangling.ppm")), 0);
    assert_int_equal(phong_write_ppm_rgb8(p, wr_px, 2, 2), PHONG_OK);
    assert_true(lstat(p, &st) == 0 && S_ISLNK(st.st_mode));
    assert_true(wr_is_image(wr_path(q, sub, "in.ppm"), wr_px));
    assert_int_equal(wr_count(sub), 1);
    assert_int_equal(wr_count(dir), 5); /* real, link, link2, dangling, sub */
    unlink(q);
    rmdir(sub);
    wr_rmdir(dir);
#else
    (void)state;
    skip();
#endif
}

/* A loop of links is refused with errno ELOOP (the failed call's reason,
 * not 0), and a link another user planted in a sticky world-writable
 * directory (as /tmp) is not followed, as the kernel's protected_symlinks
 * refuses it: the write fails with EACCES and the link's target keeps its
 * bytes; the caller's own link there is followed. Planting the link takes
 * root (lchown to another uid); without it that part is skipped. */
static void test_write_symlink_loop_and_planted(void **state) {
#ifdef HAVE_FORK
    char dir[32], a[512], b[512], victim[512], mine[512];
    (void)state;
    wr_mkdir(dir);
    assert_int_equal(symlink("b.ppm", wr_path(a, dir, "a.ppm")), 0);
    assert_int_equal(symlink("a.ppm", wr_path(b, dir, "b.ppm")), 0);
    errno = 0;
    assert_int_equal(phong_write_ppm_rgb8(a, wr_px, 2, 2), PHONG_ERROR_IO);
    assert_int_equal(errno, ELOOP);
    unlink(a);
    unlink(b);
    assert_int_equal(chmod(dir, 01777), 0); /* sticky and world-writable, as /tmp */
    wr_put(wr_path(victim, dir, "victim.ppm"), "old");
    assert_int_equal(symlink("victim.ppm", wr_path(mine, dir, "mine.ppm")), 0);
    assert_int_equal(phong_write_ppm_rgb8(mine, wr_px, 2, 2), PHONG_OK); /* the caller's own */
    assert_true(wr_is_image(victim, wr_px));
    wr_put(victim, "old");
    assert_int_equal(symlink("victim.ppm", wr_path(a, dir, "planted.ppm")), 0);
    if (lchown(a, 12345, 12345) == 0) { /* another user's link */
        errno = 0;
        assert_int_equal(phong_write_ppm_rgb8(a, wr_px, 2, 2), PHONG_ERROR_IO);
        assert_int_equal(errno, EACCES);
        assert_true(wr_has_text(victim, "old"));
    } else
        print_message("not root: the planted link's case skipped\n");
    unlink(a);
    unlink(mine);
    wr_rmdir(dir);
#else
    (void)state;
    skip();
#endif
}

#ifdef HAVE_FORK
static char wr_out[512];

/* Files may not grow past 8 bytes (root too is held to it): the write
 * fails part way, after the temporary was created. */
static int fsize_case(void) {
    struct rlimit rl;
    signal(SIGXFSZ, SIG_IGN);
    rl.rlim_cur = rl.rlim_max = 8;
    if (setrlimit(RLIMIT_FSIZE, &rl) != 0)
        return 0;
    return phong_write_ppm_rgb8(wr_out, wr_px, 2, 2) == PHONG_ERROR_IO;
}
#endif

/* A failed write leaves OUT as it was and no other file behind: a missing
 * directory, a write that fails after the temporary exists (file size
 * limit), and, when not root, a directory without write permission. */
static void test_write_failure_leaves_nothing(void **state) {
#ifdef HAVE_FORK
    char dir[32], p[512];
    (void)state;
    wr_mkdir(dir);
    assert_int_equal(phong_write_ppm_rgb8(wr_path(p, dir, "no/such/dir.ppm"), wr_px, 2, 2),
                     PHONG_ERROR_IO);
    assert_int_equal(wr_count(dir), 0);
    wr_put(wr_path(wr_out, dir, "out.ppm"), "old");
    assert_int_equal(run_isolated(fsize_case), 1);
    assert_true(wr_has_text(wr_out, "old"));
    assert_int_equal(wr_count(dir), 1);
    if (geteuid() != 0) {
        assert_int_equal(chmod(dir, 0500), 0);
        assert_int_equal(phong_write_ppm_rgb8(wr_out, wr_px, 2, 2), PHONG_ERROR_IO);
        assert_int_equal(chmod(dir, 0700), 0);
        assert_true(wr_has_text(wr_out, "old"));
        assert_int_equal(wr_count(dir), 1);
    }
    wr_rmdir(dir);
#else
    (void)state;
    skip();
#endif
}

/* Four processes write 25 images each to one path at the same time: every
 * write reports success, and the file ends up as one whole image of them. */
static void test_write_concurrent_writers(void **state) {
#ifdef HAVE_FORK
    char dir[32], out[512];
    unsigned char px[4][12];
    pid_t pids[4];
    int k, i, found = 0;
    (void)state;
    need_fork();
    wr_mkdir(dir);
    wr_path(out, dir, "out.ppm");
    for (k = 0; k < 4; k++)
        memset(px[k], 40 * (k + 1), 12);
    fflush(NULL);
    for (k = 0; k < 4; k++) {
        pids[k] = fork();
        assert_true(pids[k] >= 0);
        if (pids[k] == 0) {
            int ok = 1;
            for (i = 0; i < 25; i++)
                ok &= phong_write_ppm_rgb8(out, px[k], 2, 2) == PHONG_OK;
            _exit(ok ? 0 : 1);
        }
    }
    for (k = 0; k < 4; k++) {
        int status = 0;
        assert_int_equal(waitpid(pids[k], &status, 0), pids[k]);
        assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    }
    for (k = 0; k < 4; k++)
        found += wr_is_image(out, px[k]);
    assert_int_equal(found, 1);
    assert_int_equal(wr_count(dir), 1);
    wr_rmdir(dir);
#else
    (void)state;
    skip();
#endif
}

/* File names up to 255 bytes (NAME_MAX) are written, new or replacing a file,
 * by the PPM, PFM and byte writers: the temporary's name is cut to fit. */
static void test_write_long_names(void **state) {
#ifdef HAVE_FORK
    char dir[32], name[300], p[600];
    phong_target t;
    int len;
    (void)state;
    wr_mkdir(dir);
    assert_int_equal(phong_target_create(&t, 2, 2, PHONG_BUFFER_RGB), PHONG_OK);
    phong_target_clear(&t, phong_v3(0.5f, 0.5f, 0.5f), 1.0f);
    for (len = 238; len <= 255; len++) {
        memset(name, 'n', (size_t)len);
        name[len] = '\0';
        snprintf(p, sizeof p, "%s/%s", dir, name);
        assert_int_equal(phong_write_ppm_rgb8(p, wr_px, 2, 2), PHONG_OK);
        assert_true(wr_is_image(p, wr_px));
        assert_int_equal(phong_write_ppm_rgb8(p, wr_px, 2, 2), PHONG_OK); /* replacing it */
        assert_int_equal(phong_write_pfm(p, &t), PHONG_OK);
        assert_int_equal(phong_write_bytes(p, "x", 1), PHONG_OK);
        assert_true(wr_has_text(p, "x"));
        assert_int_equal(wr_count(dir), 1); /* no temporary left */
        unlink(p);
    }
    phong_target_destroy(&t);
    wr_rmdir(dir);
#else
    (void)state;
    skip();
#endif
}

#ifdef HAVE_FORK
/* The reader of a PNG through a FIFO: the signature and then the rest. */
static int png_fifo_reader(void) {
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    unsigned char buf[256];
    size_t n = 0;
    int fd;
    alarm(10);
    fd = open(wr_fifo, O_RDONLY);
    if (fd < 0)
        return 0;
    for (;;) {
        ssize_t got = read(fd, buf + (n < 128 ? n : 128), 128);
        if (got <= 0)
            break;
        n += (size_t)got;
    }
    close(fd);
    return n > 8 && memcmp(buf, sig, 8) == 0;
}

static int png_fifo_write(void) {
    return phong_write_png_pixels(wr_fifo, wr_px, 2, 2, 3) == PHONG_OK;
}
#endif

/* phong_write_png goes through the one safe writer, so OUT.png has the
 * PPM writer's guarantees: an existing OUT.png.tmp is left alone, a link
 * planted there is not followed, a link as OUT stays a link (its target gets
 * the image), a FIFO is written in place, a long name is written. */
static void test_png_writer_guarantees(void **state) {
#ifdef HAVE_FORK
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    char dir[32], a[512], b[512], v[512], name[300];
    unsigned char buf[16];
    struct stat st;
    (void)state;
    wr_mkdir(dir);
    wr_put(wr_path(a, dir, "out.png.tmp"), "keep");
    assert_int_equal(phong_write_png_pixels(wr_path(b, dir, "out.png"), wr_px, 2, 2, 3), PHONG_OK);
    assert_true(wr_has_text(a, "keep"));
    assert_true(wr_read(b, buf, sizeof buf) >= 8 && memcmp(buf, sig, 8) == 0);
    wr_put(wr_path(v, dir, "victim"), "victim");
    assert_int_equal(symlink("victim", wr_path(a, dir, "b.png.tmp")), 0);
    assert_int_equal(phong_write_png_pixels(wr_path(b, dir, "b.png"), wr_px, 2, 2, 3), PHONG_OK);
    assert_true(wr_has_text(v, "victim"));
    assert_int_equal(symlink("real.png", wr_path(a, dir, "link.png")), 0);
    assert_int_equal(phong_write_png_pixels(a, wr_px, 2, 2, 3), PHONG_OK);
    assert_true(lstat(a, &st) == 0 && S_ISLNK(st.st_mode));
    assert_true(wr_read(wr_path(b, dir, "real.png"), buf, sizeof buf) >= 8 &&
                memcmp(buf, sig, 8) == 0);
    memset(name, 'p', 251);
    memcpy(name + 251, ".png", 5); /* 255 bytes */
    assert_int_equal(phong_write_png_pixels(wr_path(b, dir, name), wr_px, 2, 2, 3), PHONG_OK);
    /* a replaced file keeps its permissions, whatever the umask: 0600 stays 0600 */
    assert_int_equal(chmod(b, 0600), 0);
    assert_int_equal(phong_write_png_pixels(b, wr_px, 2, 2, 3), PHONG_OK);
    assert_true(stat(b, &st) == 0 && (st.st_mode & 07777) == 0600);
    assert_int_equal(chmod(b, 0640), 0);
    assert_int_equal(phong_write_ppm_rgb8(b, wr_px, 2, 2), PHONG_OK);
    assert_true(stat(b, &st) == 0 && (st.st_mode & 07777) == 0640);
    assert_int_equal(wr_count(dir), 8); /* out.png(.tmp), victim, b.png(.tmp), link, real, name */
    assert_true(fifo_run(dir, "f.png", png_fifo_reader, png_fifo_write));
    wr_rmdir(dir);
#else
    (void)state;
    skip();
#endif
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ppm_roundtrip),
        cmocka_unit_test(test_ppm_bad_directory),
        cmocka_unit_test(test_pfm_header),
        cmocka_unit_test(test_png_pixels_round_trip),
        cmocka_unit_test(test_png_compresses),
        cmocka_unit_test(test_png_pixels_small_and_bad),
        cmocka_unit_test(test_png_of_target),
        cmocka_unit_test(test_write_leaves_other_files),
        cmocka_unit_test(test_write_device_in_place),
        cmocka_unit_test(test_write_fifo_in_place),
        cmocka_unit_test(test_write_fifo_reader_leaves),
        cmocka_unit_test(test_write_symlink_target),
        cmocka_unit_test(test_write_symlink_loop_and_planted),
        cmocka_unit_test(test_write_failure_leaves_nothing),
        cmocka_unit_test(test_write_concurrent_writers),
        cmocka_unit_test(test_write_long_names),
        cmocka_unit_test(test_png_writer_guarantees),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
