/* cli_test.c - the example programs' command lines (render, demo, bench,
 * error_vs_time) and the PNG files they write. Each program runs as a child
 * process with stdout and stderr captured in files. Everything the tests
 * write goes into a temporary directory of the working directory, which is
 * removed at the end.
 *
 * PNG files are read back by the tests' independent reader (png_check.h):
 * every chunk's CRC-32, the inflated stream's Adler-32, the row filters
 * undone. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include "png_check.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#ifndef PHONG_BIN_DIR
#define PHONG_BIN_DIR "."
#endif

static char out_path[64], err_path[64];
static int merge_streams; /* nonzero: the child's stderr goes to stdout's file too */
static char out_text[65536], err_text[65536];

static void slurp(const char *path, char *buf, size_t size) {
    FILE *f = fopen(path, "rb");
    size_t n = 0;
    if (f) {
        n = fread(buf, 1, size - 1, f);
        fclose(f);
    }
    buf[n] = '\0';
}

/* Runs PHONG_BIN_DIR/prog with args (NULL-terminated); returns its exit
 * status (-1 if it did not exit normally); output in out_text, err_text. */
static int run(const char *prog, const char *const *args) {
    char path[4096];
    char *argv[32];
    int n = 0, status = 0;
    pid_t pid;
    snprintf(path, sizeof path, "%s/%s", PHONG_BIN_DIR, prog);
    argv[n++] = path;
    while (*args && n < 31)
        argv[n++] = (char *)*args++;
    argv[n] = NULL;
    fflush(NULL);
    pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        int o = open(out_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int e = merge_streams ? dup(o) : open(err_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (o < 0 || e < 0 || dup2(o, 1) < 0 || dup2(e, 2) < 0)
            _exit(127);
        execv(path, argv);
        _exit(127);
    }
    assert_int_equal(waitpid(pid, &status, 0), pid);
    slurp(out_path, out_text, sizeof out_text);
    slurp(err_path, err_text, sizeof err_text);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/* rm -r path (no links are followed: they are removed as they are). */
static int remove_tree(const char *path) {
    struct stat st;
    DIR *d;
    struct dirent *e;
    int bad = 0;
    if (lstat(path, &st) != 0)
        return -1;
    if (!S_ISDIR(st.st_mode))
        return unlink(path);
    d = opendir(path);
    if (!d)
        return -1;
    while ((e = readdir(d)) != NULL) {
        char sub[4096];
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        snprintf(sub, sizeof sub, "%s/%s", path, e->d_name);
        bad |= remove_tree(sub) != 0;
    }
    closedir(d);
    return bad ? -1 : rmdir(path);
}

static int starts_with(const char *s, const char *prefix) {
    return strncmp(s, prefix, strlen(prefix)) == 0;
}

static int file_exists(const char *path) {
    struct stat st;
    return stat(path, &st) == 0;
}

/* The whole file at path, malloc'd, its size in *n; fails the test when unreadable. */
static unsigned char *read_all(const char *path, size_t *n) {
    return png_check_file(path, n); /* png_check.h's reader serves any file */
}

/* ---- --help, unknown options, bad values --------------------------------------- */

typedef struct program {
    const char *name;
    const char *options[20]; /* every option the help must name, NULL-terminated */
} program;

static const program programs[4] = {
    {"render", {"--band", "--threads", "--linear", "--help", NULL}},
    {"demo", {"--out", "--format", "--help", NULL}},
    {"bench",
     {"--seg", "--w", "--h", "--mode", "--frames", "--warmup", "--spot", "--point", "--threads",
      "--tiles", "--maxms", "--check", "--noextra", "--out", "--help", NULL}},
    {"error_vs_time", {"--quick", "--out", "--help", NULL}},
};

static void test_help(void **state) {
    int p, k;
    (void)state;
    for (p = 0; p < 4; p++) {
        const char *args[] = {"--help", NULL};
        char usage[64];
        print_message("%s --help\n", programs[p].name);
        assert_int_equal(run(programs[p].name, args), 0);
        snprintf(usage, sizeof usage, "usage: %s", programs[p].name);
        assert_true(starts_with(out_text, usage));
        assert_non_null(strstr(out_text, "\nOptions:\n"));
        /* a paragraph between the usage and the options */
        assert_true(strstr(out_text, "\n\n") < strstr(out_text, "\nOptions:\n"));
        assert_true(strstr(out_text, "\n\n") + 40 < strstr(out_text, "\nOptions:\n"));
        for (k = 0; programs[p].options[k]; k++)
            assert_non_null(strstr(out_text, programs[p].options[k]));
        assert_string_equal(err_text, "");
    }
}

static void test_unknown_option(void **state) {
    int p;
    (void)state;
    for (p = 0; p < 4; p++) {
        const char *args[] = {"--x", NULL};
        char want[128];
        print_message("%s --x\n", programs[p].name);
        assert_int_equal(run(programs[p].name, args), 2);
        snprintf(want, sizeof want, "%s: unknown option '--x'\nusage: %s", programs[p].name,
                 programs[p].name);
        assert_true(starts_with(err_text, want));
        assert_string_equal(out_text, "");
    }
}

/* A bad value names the option and the value, exit 2, nothing on stdout. */
static void expect_bad_value(const char *prog, const char *const *args, const char *opt,
                             const char *value) {
    char want[256];
    print_message("%s %s %s\n", prog, opt, value);
    assert_int_equal(run(prog, args), 2);
    snprintf(want, sizeof want, "%s: bad value for %s: '%s'", prog, opt, value);
    assert_true(starts_with(err_text, want));
    assert_string_equal(out_text, "");
}

static void test_bad_values(void **state) {
    static const char *const seg[] = {"--seg", "abc", NULL};
    static const char *const seg_part[] = {"--seg", "12x", NULL};
    static const char *const seg_small[] = {"--seg", "2", NULL};
    static const char *const frames[] = {"--frames", "0", NULL};
    static const char *const mode[] = {"--mode", "toon", NULL};
    static const char *const maxms[] = {"--maxms", "soon", NULL};
    static const char *const threads[] = {"--threads", "1000", NULL};
    static const char *const format[] = {"--format", "gif", NULL};
    (void)state;
    expect_bad_value("bench", seg, "--seg", "abc");
    expect_bad_value("bench", seg_part, "--seg", "12x");
    expect_bad_value("bench", seg_small, "--seg", "2");
    expect_bad_value("bench", frames, "--frames", "0");
    expect_bad_value("bench", mode, "--mode", "toon");
    expect_bad_value("bench", maxms, "--maxms", "soon");
    expect_bad_value("bench", threads, "--threads", "1000");
    expect_bad_value("demo", format, "--format", "gif");
}

static void test_missing_value(void **state) {
    static const char *const out[] = {"--out", NULL};
    (void)state;
    assert_int_equal(run("error_vs_time", out), 2);
    assert_true(starts_with(err_text, "error_vs_time: option '--out' needs a value\n"));
    assert_int_equal(run("demo", out), 2);
    assert_true(starts_with(err_text, "demo: option '--out' needs a value\n"));
}

#define SCENE PHONG_SOURCE_DIR "/examples/scenes/lights.scene"

static void test_render_refuses_other_extensions(void **state) {
    static const char *const names[] = {"cli_out.jpg", "cli_out", "cli_out.ppm.txt", ".png"};
    int i;
    (void)state;
    for (i = 0; i < 4; i++) {
        const char *args[] = {SCENE, names[i], NULL};
        remove(names[i]);
        print_message("render scene %s\n", names[i]);
        assert_int_equal(run("render", args), 2);
        assert_true(starts_with(err_text, "render: bad value for OUT: '"));
        assert_false(file_exists(names[i]));
    }
}

static void test_render_usage_errors(void **state) {
    static const char *const none[] = {NULL};
    static const char *const three[] = {SCENE, "a.ppm", "b.ppm", NULL};
    (void)state;
    assert_int_equal(run("render", none), 2);
    assert_true(starts_with(err_text, "render: "));
    assert_int_equal(run("render", three), 2);
    assert_true(starts_with(err_text, "render: too many arguments\n"));
    assert_false(file_exists("a.ppm"));
}

/* ---- PNG read back ------------------------------------------------------------- */

/* An RGB PNG read back by the tests' own reader, png_check.h (any deflate
 * blocks and row filters: the committed README pictures too). */
static unsigned char *png_read_rgb(const char *path, int *w, int *h) {
    int ch;
    unsigned char *px = png_check_read(path, w, h, &ch);
    assert_int_equal(ch, 3);
    return px;
}

/* The README's pictures (examples/images) are what demo draws now, pixel for
 * pixel. After a change that alters them: build/demo --out DIR --format png,
 * then put DIR/contact_sheet.png and DIR/lights.png there (recompressed if
 * you like: only the pixels are compared). */
static void test_readme_images_are_demos(void **state) {
    static const char *const args[] = {"--out", "cli_readme", "--format", "png", NULL};
    static const char *const names[2] = {"contact_sheet", "lights"};
    int k;
    (void)state;
    assert_int_equal(run("demo", args), 0);
    for (k = 0; k < 2; k++) {
        char path[4096];
        unsigned char *fresh, *committed;
        int w, h, cw, ch;
        size_t i, n, differ = 0;
        snprintf(path, sizeof path, "cli_readme/%s.png", names[k]);
        fresh = png_read_rgb(path, &w, &h);
        snprintf(path, sizeof path, "%s/examples/images/%s.png", PHONG_SOURCE_DIR, names[k]);
        committed = png_read_rgb(path, &cw, &ch);
        assert_true(w == cw && h == ch);
        n = (size_t)w * (size_t)h * 3u;
        for (i = 0; i < n; i++)
            differ += fresh[i] != committed[i];
        if (differ)
            fail_msg("examples/images/%s.png: %zu bytes differ from demo's picture", names[k],
                     differ);
        free(fresh);
        free(committed);
    }
}

/* render SCENE out.png holds the same pixels as render SCENE out.ppm. */
static void test_render_png_equals_ppm(void **state) {
    static const char *const png_args[] = {SCENE, "cli_render.png", NULL};
    static const char *const ppm_args[] = {SCENE, "cli_render.ppm", NULL};
    static const char *const pfm_args[] = {SCENE, "cli_render.pfm", NULL};
    unsigned char *png, *ppm;
    int pw, ph, qw, qh;
    FILE *f;
    char magic[3] = {0, 0, 0};
    (void)state;
    assert_int_equal(run("render", png_args), 0);
    assert_int_equal(run("render", ppm_args), 0);
    png = png_read_rgb("cli_render.png", &pw, &ph);
    assert_int_equal(phong_read_ppm("cli_render.ppm", &ppm, &qw, &qh), PHONG_OK);
    assert_true(pw == qw && ph == qh);
    assert_memory_equal(png, ppm, (size_t)pw * (size_t)ph * 3u);
    free(png);
    phong_free(ppm);
    assert_int_equal(run("render", pfm_args), 0);
    f = fopen("cli_render.pfm", "rb");
    assert_non_null(f);
    assert_int_equal(fread(magic, 1, 2, f), 2);
    fclose(f);
    assert_string_equal(magic, "PF");
}

/* Pixels of colour c in [x0, x1) x [y0, y1) of an RGB image w wide. */
static int count_colour(const unsigned char *rgb, int w, int x0, int y0, int x1, int y1,
                        unsigned char r, unsigned char g, unsigned char b) {
    int x, y, n = 0;
    for (y = y0; y < y1; y++)
        for (x = x0; x < x1; x++) {
            const unsigned char *p = rgb + ((size_t)y * (size_t)w + (size_t)x) * 3u;
            n += p[0] == r && p[1] == g && p[2] == b;
        }
    return n;
}

/* demo's pictures carry their labels, in the label colour (230, 230, 230):
 * the contact sheet's shading modes in the band above each column (28 rows
 * and a gap of 4, columns of 256 at x = 104, 364, 624) and its materials left
 * of each row (100 columns), the gallery's light type at the top left of
 * each 320x240 panel. Nothing the renderer draws there has that exact grey. */
static void test_demo_labels(void **state) {
    static const char *const args[] = {"--out", "cli_demo", "--format", "png", NULL};
    unsigned char *img;
    int w, h, k;
    (void)state;
    assert_int_equal(run("demo", args), 0);
    img = png_read_rgb("cli_demo/contact_sheet.png", &w, &h);
    assert_int_equal(w, 100 + 3 * 256 + 4 * 4);
    assert_int_equal(h, 28 + 3 * 256 + 4 * 4);
    for (k = 0; k < 3; k++) {
        assert_true(count_colour(img, w, 104 + k * 260, 0, 104 + k * 260 + 256, 28, 230, 230, 230) >
                    20);
        assert_true(count_colour(img, w, 0, 32 + k * 260, 100, 32 + k * 260 + 256, 230, 230, 230) >
                    20);
    }
    free(img);
    img = png_read_rgb("cli_demo/lights.png", &w, &h);
    assert_int_equal(w, 3 * 320 + 4 * 4);
    assert_int_equal(h, 2 * 240 + 3 * 4);
    for (k = 0; k < 6; k++) {
        int x = 4 + (k % 3) * 324, y = 4 + (k / 3) * 244;
        assert_true(count_colour(img, w, x, y, x + 200, y + 26, 230, 230, 230) > 20);
    }
    free(img);
}

/* Field k (0-based) of a CSV line, copied into out. */
static void csv_field(const char *line, int k, char *out, size_t size) {
    size_t n = 0;
    for (; k > 0 && *line; line++)
        k -= *line == ',';
    while (line[n] && line[n] != ',' && line[n] != '\n' && n + 1 < size) {
        out[n] = line[n];
        n++;
    }
    out[n] = '\0';
}

/* error_vs_time --quick's CSV: a samples column (field 2), each mode
 * (perspective-correct) at 1, 4 and 16 samples at each of the 4
 * tessellations, and at 64 segments, where the outline of the mesh is
 * within a pixel of the true one, the silhouette RMS (field 20) at 16
 * samples below half of one sample's: one sample leaves each edge pixel
 * 0 or 1 covered, 16 estimate its coverage to 1/16. */
static void check_evt_csv(const char *path) {
    static const char *const modes[3] = {"flat", "gouraud", "phong"};
    char line[2048], f[64];
    int count[3][3], m, k;
    double sil64[3][3];
    FILE *csv = fopen(path, "r");
    memset(count, 0, sizeof count);
    memset(sil64, 0, sizeof sil64);
    assert_non_null(csv);
    assert_non_null(fgets(line, sizeof line, csv));
    assert_true(starts_with(line, "mode,interp,samples,segments,triangles,width,height,repeats,"
                                  "cpu_ms,cpu_min_ms,cpu_max_ms,wall_ms,n_interior,rms_interior,"));
    assert_non_null(strstr(line, ",rms_silhouette,"));
    assert_non_null(strstr(line, ",rms_image,max_image,"));
    while (fgets(line, sizeof line, csv)) {
        int spp, seg;
        csv_field(line, 1, f, sizeof f);
        if (strcmp(f, "affine") == 0)
            continue;
        csv_field(line, 2, f, sizeof f);
        spp = atoi(f);
        csv_field(line, 3, f, sizeof f);
        seg = atoi(f);
        k = spp == 1 ? 0 : spp == 4 ? 1 : spp == 16 ? 2 : -1;
        assert_true(k >= 0);
        for (m = 0; m < 3; m++)
            if (starts_with(line, modes[m]) && line[strlen(modes[m])] == ',') {
                count[m][k]++;
                csv_field(line, 20, f, sizeof f);
                if (seg == 64)
                    sil64[m][k] = atof(f);
            }
    }
    fclose(csv);
    for (m = 0; m < 3; m++) {
        for (k = 0; k < 3; k++)
            assert_int_equal(count[m][k], 4);
        print_message("%s silhouette RMS at 64 segments, 1 4 16 samples: %g %g %g\n", modes[m],
                      sil64[m][0], sil64[m][1], sil64[m][2]);
        assert_true(sil64[m][0] > 0.0 && sil64[m][2] < 0.5 * sil64[m][0]);
        assert_true(sil64[m][1] < sil64[m][0] && sil64[m][2] < sil64[m][1]);
    }
}

/* error_vs_time's text, stdout and stderr in one file: every table row whole
 * (as long as the header row of column names; the progress lines on stderr
 * come between rows), a header row of units above it, the run's last line
 * the stderr "done" line, and the conclusion in words right: for each error
 * level it names, the cheapest point of the CSV (median CPU time, cpu_ms) at
 * or below that level. */
static void check_evt_text(const char *text, const char *csv_path) {
    const char *names = strstr(text, "\nmode    interp "), *units, *p, *done;
    size_t width;
    int rows = 0, levels = 0;
    assert_non_null(names);
    names++;
    width = (size_t)(strchr(names, '\n') - names);
    units = names - 2;
    while (units > text && units[-1] != '\n')
        units--;
    assert_true(starts_with(units, "                                | time per frame, ms "));
    for (p = strchr(names, '\n') + 1;
         starts_with(p, "flat ") || starts_with(p, "gouraud ") || starts_with(p, "phong ");
         p = strchr(p, '\n') + 1) {
        assert_int_equal((size_t)(strchr(p, '\n') - p), width);
        rows++;
    }
    assert_int_equal(rows, 4 * (5 + 2 * 3)); /* 4 levels: 5 variants at 1 sample, 3 at 4 and 16 */
    done = strstr(text, "\nerror_vs_time: done in ");
    assert_non_null(done);
    assert_int_equal(strchr(done + 1, '\n')[1], '\0');
    for (p = strstr(text, "\n  error <= "); p; p = strstr(p + 1, "\n  error <= ")) {
        double level = atof(p + 12), best = HUGE_VAL, shown;
        const char *ms = strstr(p, "): ");
        char line[2048], f[64];
        FILE *csv;
        if (strncmp(strchr(p, ':'), ": not reached", 13) == 0)
            break;
        assert_non_null(ms);
        shown = atof(ms + 3);
        csv = fopen(csv_path, "r");
        assert_non_null(csv);
        assert_non_null(fgets(line, sizeof line, csv));
        while (fgets(line, sizeof line, csv)) {
            double cpu, rms;
            csv_field(line, 8, f, sizeof f);
            cpu = atof(f);
            csv_field(line, 13, f, sizeof f);
            rms = atof(f);
            if (rms <= level && cpu < best)
                best = cpu;
        }
        fclose(csv);
        assert_true(fabs(shown - best) <= 0.0051 * best); /* printed with 3 digits */
        levels++;
    }
    assert_true(levels >= 2);
}

/* error_vs_time --quick: its text (check_evt_text), its CSV (check_evt_csv),
 * and its error images, which grow a 40-row scale band: the bar runs from
 * x = 14 over 162 columns at --quick's width 192 ((192 - 28) / 3 * 3), from
 * false_colour(1e-4) = (0.05, 0.05, 0.25) * 255 rounded = (13, 13, 64) to
 * false_colour(1e-1) = (0.9, 0.05, 0) * 255 = (230, 13, 0); the decade labels
 * are written under it in (220, 220, 220). */
static void test_error_vs_time_quick(void **state) {
    static const char *const args[] = {"--quick", "--out", "cli_evt", NULL};
    unsigned char *img;
    int w, h, y0 = 144;
    (void)state;
    merge_streams = 1;
    assert_int_equal(run("error_vs_time", args), 0);
    merge_streams = 0;
    check_evt_text(out_text, "cli_evt/error_vs_time.csv");
    assert_int_equal(phong_read_ppm("cli_evt/evt_phong_error.ppm", &img, &w, &h), PHONG_OK);
    assert_int_equal(w, 192);
    assert_int_equal(h, 144 + 40);
    assert_int_equal(count_colour(img, w, 14, y0 + 4, 15, y0 + 12, 13, 13, 64), 8);
    assert_int_equal(count_colour(img, w, 14 + 162, y0 + 4, 14 + 163, y0 + 12, 230, 13, 0), 8);
    assert_true(count_colour(img, w, 0, y0 + 16, w, y0 + 26, 220, 220, 220) > 40);
    phong_free(img);
    check_evt_csv("cli_evt/error_vs_time.csv");
}

/* ---- render --band ------------------------------------------------------------- */

/* The bands of 1, 2, 3 and 7 stacked top to bottom are the whole image, byte
 * for byte; each band has rows floor(I*H/N) to floor((I+1)*H/N) - 1. */
static void test_render_bands_stack(void **state) {
    static const char *const full_args[] = {SCENE, "cli_full.ppm", NULL};
    static const int counts[] = {1, 2, 3, 7};
    unsigned char *full;
    int w, h, k;
    (void)state;
    assert_int_equal(run("render", full_args), 0);
    assert_int_equal(phong_read_ppm("cli_full.ppm", &full, &w, &h), PHONG_OK);
    for (k = 0; k < 4; k++) {
        int n = counts[k], i, rows = 0;
        for (i = 0; i < n; i++) {
            char band[32];
            const char *args[] = {"--band", band, SCENE, "cli_band.ppm", NULL};
            unsigned char *px;
            int bw, bh, y0 = (int)((long)i * h / n), y1 = (int)((long)(i + 1) * h / n);
            snprintf(band, sizeof band, "%d/%d", i, n);
            remove("cli_band.ppm");
            assert_int_equal(run("render", args), 0);
            assert_int_equal(phong_read_ppm("cli_band.ppm", &px, &bw, &bh), PHONG_OK);
            assert_int_equal(bw, w);
            assert_int_equal(bh, y1 - y0);
            assert_memory_equal(px, full + (size_t)y0 * (size_t)w * 3u,
                                (size_t)bh * (size_t)w * 3u);
            rows += bh;
            phong_free(px);
        }
        assert_int_equal(rows, h);
    }
    phong_free(full);
}

/* A bad I/N is a usage error naming the value: exit 2, no file. */
/* --threads N draws the same bits as one thread, whole and in bands, one
 * sample and four; a count outside 1..64 is a usage error. */
static void test_render_threads(void **state) {
    static const char *const scenes[] = {SCENE, PHONG_SOURCE_DIR "/examples/scenes/meshes.scene",
                                         PHONG_SOURCE_DIR "/examples/scenes/cornell_box.scene"};
    static const char *const counts[] = {"2", "3", "7", "64"};
    static const char *const bad[] = {"0", "65", "-1", "x", ""};
    int s, k;
    (void)state;
    for (s = 0; s < 3; s++) {
        const char *one[] = {"--threads", "1", scenes[s], "cli_threads_1.pfm", NULL};
        unsigned char *a, *b;
        size_t na, nb;
        assert_int_equal(run("render", one), 0);
        a = read_all("cli_threads_1.pfm", &na);
        for (k = 0; k < 4; k++) {
            const char *many[] = {"--threads", counts[k], scenes[s], "cli_threads_n.pfm", NULL};
            remove("cli_threads_n.pfm");
            assert_int_equal(run("render", many), 0);
            b = read_all("cli_threads_n.pfm", &nb);
            assert_int_equal(na, nb);
            assert_memory_equal(a, b, na);
            free(b);
        }
        free(a);
    }
    {
        const char *one[] = {"--threads", "1", "--band", "1/3", SCENE, "cli_threads_1.ppm", NULL};
        const char *many[] = {"--band", "1/3", "--threads", "5", SCENE, "cli_threads_n.ppm", NULL};
        unsigned char *a, *b;
        size_t na, nb;
        assert_int_equal(run("render", one), 0);
        assert_int_equal(run("render", many), 0);
        a = read_all("cli_threads_1.ppm", &na);
        b = read_all("cli_threads_n.ppm", &nb);
        assert_int_equal(na, nb);
        assert_memory_equal(a, b, na);
        free(a);
        free(b);
    }
    for (k = 0; k < 5; k++) {
        const char *args[] = {"--threads", bad[k], SCENE, "cli_threads_bad.ppm", NULL};
        assert_int_equal(run("render", args), 2);
        assert_false(file_exists("cli_threads_bad.ppm"));
    }
}

/* The Cornell box scene: its walls in its MTL's colours (red on the left,
 * green on the right), the ceiling light its Kd unlit (the sRGB bytes of
 * 0.78, as a clear to that colour writes them), what is not drawn said on
 * stderr, and the picture examples/README.md shows is this one. */
static void test_render_cornell_box(void **state) {
    static const char *const args[] = {PHONG_SOURCE_DIR "/examples/scenes/cornell_box.scene",
                                       "cli_cornell.png", NULL};
    unsigned char *px, *committed;
    const unsigned char *left, *right, *lamp;
    phong_target one;
    int w, h, cw, ch;
    (void)state;
    assert_int_equal(run("render", args), 0);
    assert_non_null(strstr(err_text, "not drawn (materials): cornell_box.obj: Ke (emission) x1"));
    px = png_read_rgb("cli_cornell.png", &w, &h);
    assert_true(w == 512 && h == 512);
    left = px + (256 * 512 + 40) * 3;
    right = px + (256 * 512 + 470) * 3;
    lamp = px + (72 * 512 + 256) * 3;
    assert_true(left[0] > 2 * left[1] && left[0] > 2 * left[2]);
    /* reflectance ratios through sRGB's power 1/2.4: red's R/G 9.7 is 2.6, green's G/R 3.2 is 1.6
     */
    assert_true(2 * right[1] > 3 * right[0] && 2 * right[1] > 3 * right[2]);
    assert_int_equal(phong_target_create(&one, 1, 1, PHONG_BUFFER_SRGB8), PHONG_OK);
    phong_target_clear(&one, phong_v3(0.78f, 0.78f, 0.78f), 1.0f);
    assert_memory_equal(lamp, one.rgba8, 3);
    phong_target_destroy(&one);
    committed = png_read_rgb(PHONG_SOURCE_DIR "/examples/images/cornell_box.png", &cw, &ch);
    assert_true(cw == w && ch == h);
    assert_memory_equal(px, committed, (size_t)w * (size_t)h * 3u);
    free(px);
    free(committed);
}

static void test_render_band_errors(void **state) {
    static const char *const bad[] = {"3/3", "0/0", "-1/2", "a/b",  "1/2x",          "1/",
                                      "/2",  "",    " 1/2", "1/+2", "1/99999999999", "1/401"};
    int i;
    (void)state;
    for (i = 0; i < (int)(sizeof bad / sizeof bad[0]); i++) {
        const char *args[] = {"--band", bad[i], SCENE, "cli_band_bad.ppm", NULL};
        char want[128];
        remove("cli_band_bad.ppm");
        print_message("render --band '%s'\n", bad[i]);
        assert_int_equal(run("render", args), 2);
        snprintf(want, sizeof want, "render: bad value for --band: '%s'", bad[i]);
        assert_true(starts_with(err_text, want));
        assert_false(file_exists("cli_band_bad.ppm"));
    }
    {
        /* the scene is 400 rows high: 400 bands of one row each are fine */
        const char *args[] = {"--band", "399/400", SCENE, "cli_band_bad.ppm", NULL};
        assert_int_equal(run("render", args), 0);
        assert_true(file_exists("cli_band_bad.ppm"));
    }
}

static void write_text(const char *path, const char *text) {
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    assert_true(fputs(text, f) >= 0);
    assert_int_equal(fclose(f), 0);
}

/* ---- render: sRGB by default, --linear, alpha --------------------------------------- */

/* The white-square scene of test_render_samples in colour 0.25 on a background of alpha 0 (one
 * sample): by default the 8-bit bytes are the sRGB encoding of 0.25, worked out here from the
 * formula (1.055 c^(1/2.4) - 0.055, times 255, rounded: 136.96 -> 137), with --linear or `srgb
 * off` they are 0.25 * 255 + 0.5 -> 64; the PNG is RGBA, alpha 255 on the square (columns and
 * rows 1..5) and 0 elsewhere; a background of alpha 1 gives an RGB PNG. */
static void test_render_srgb_and_alpha(void **state) {
    static const char scene[] = "size 8 8\n"
                                "ambient 1 1 1\n"
                                "camera eye 0 0 5 center 0 0 0 ortho 8\n"
                                "material grey cd 0.25 0.25 0.25 ka 1 kd 0 ks 0\n"
                                "plane material grey scale 2.5\n";
    const double enc = (1.055 * pow(0.25, 1.0 / 2.4) - 0.055) * 255.0;
    const int want_srgb = (int)floor(enc + 0.5), want_lin = (int)floor(0.25 * 255.0 + 0.5);
    static const char *const plain[] = {"cli_alpha.scene", "cli_alpha.png", NULL};
    static const char *const linear[] = {"--linear", "cli_alpha.scene", "cli_alpha.png", NULL};
    char text[512];
    int pass, x, y, w, h, ch;
    (void)state;
    assert_true(fabs(enc - floor(enc) - 0.5) > 0.1);
    for (pass = 0; pass < 4; pass++) { /* default, --linear, srgb off, opaque background */
        unsigned char *px;
        int want = pass == 1 || pass == 2 ? want_lin : want_srgb;
        snprintf(text, sizeof text, "%sbackground 0 0 0 %s\n%s", scene, pass == 3 ? "1" : "0",
                 pass == 2 ? "srgb off\n" : "");
        write_text("cli_alpha.scene", text);
        assert_int_equal(run("render", pass == 1 ? linear : plain), 0);
        px = png_check_read("cli_alpha.png", &w, &h, &ch);
        assert_true(w == 8 && h == 8);
        assert_int_equal(ch, pass == 3 ? 3 : 4);
        for (y = 0; y < 8; y++)
            for (x = 0; x < 8; x++) {
                const unsigned char *p = px + (size_t)ch * (size_t)(y * 8 + x);
                int in = x >= 1 && x <= 5 && y >= 1 && y <= 5;
                assert_int_equal(p[0], in ? want : 0);
                if (ch == 4)
                    assert_int_equal(p[3], in ? 255 : 0);
            }
        free(px);
    }
    /* the alpha is checked: in [0, 1] */
    snprintf(text, sizeof text, "%sbackground 0 0 0 2\n", scene);
    write_text("cli_alpha.scene", text);
    remove("cli_alpha.png");
    assert_int_equal(run("render", plain), 1);
    assert_true(starts_with(err_text, "cli_alpha.scene:6: the alpha of 'background' must be in"));
    assert_false(file_exists("cli_alpha.png"));
    remove("cli_alpha.scene");
}

/* ---- render with samples N ------------------------------------------------------- */

/* A white square on black, 8x8 pixels, its edges through pixel centres: the
 * orthographic camera 8 units tall maps world x to screen x + 4 and y to
 * 4 - y, so the square [-2.5, 2.5]^2 covers screen [1.5, 6.5]^2, and the
 * square's colour is ka Cd Ia = 1. With one sample the top-left rule takes
 * the centres on the left and top edges (255) and leaves those on the right
 * and bottom (0). With N samples an edge through the centre covers the
 * samples on its inner side, half of them in every pattern that is
 * symmetric about the centre (4: Direct3D's rotated grid, x offsets -2, 6,
 * -6, 2 sixteenths), so the edge pixels resolve to 0.5, 8-bit 128; the
 * corner pixel (1, 1) to the samples right of and below the centre, 1/4 at
 * 4 samples (only (2, 6)): 0.25 * 255 + 0.5 -> 64. Written --linear, so
 * the bytes are those fractions (sRGB is the default). */
static void test_render_samples(void **state) {
    static const char scene[] = "size 8 8\n"
                                "ambient 1 1 1\n"
                                "camera eye 0 0 5 center 0 0 0 ortho 8\n"
                                "material white cd 1 1 1 ka 1 kd 0 ks 0\n"
                                "plane material white scale 2.5\n";
    static const char *const args[] = {"--linear", "cli_samples.scene", "cli_samples.ppm", NULL};
    static const int counts[3] = {1, 4, 16};
    char text[512];
    int k, x, y;
    (void)state;
    for (k = 0; k < 3; k++) {
        unsigned char *px;
        int w, h;
        snprintf(text, sizeof text, "%ssamples %d\n", scene, counts[k]);
        write_text("cli_samples.scene", text);
        remove("cli_samples.ppm");
        assert_int_equal(run("render", args), 0);
        assert_int_equal(phong_read_ppm("cli_samples.ppm", &px, &w, &h), PHONG_OK);
        assert_true(w == 8 && h == 8);
        for (y = 0; y < 8; y++)
            for (x = 0; x < 8; x++) {
                int in_x = x >= 2 && x <= 5, in_y = y >= 2 && y <= 5;
                int edge_x = x == 1 || x == 6, edge_y = y == 1 || y == 6, want;
                if (counts[k] == 1)
                    want = (x >= 1 && x <= 5 && y >= 1 && y <= 5) ? 255 : 0;
                else if (in_x && in_y)
                    want = 255;
                else if ((in_x && edge_y) || (edge_x && in_y))
                    want = 128;
                else
                    want = -1; /* corners: below */
                if (want >= 0 && px[3 * (y * 8 + x)] != want)
                    fail_msg("samples %d: pixel (%d, %d) = %d, expected %d", counts[k], x, y,
                             px[3 * (y * 8 + x)], want);
            }
        if (counts[k] == 4)
            assert_int_equal(px[3 * (1 * 8 + 1)], 64);
        if (counts[k] > 1)
            assert_int_equal(px[0], 0);
        phong_free(px);
    }
    /* any other count is the scene's error, at its line: exit 1, no file */
    snprintf(text, sizeof text, "%ssamples 3\n", scene);
    write_text("cli_samples.scene", text);
    remove("cli_samples.ppm");
    assert_int_equal(run("render", args), 1);
    assert_true(
        starts_with(err_text, "cli_samples.scene:6: 'samples' must be 1, 4, 8 or 16, got '3'"));
    assert_false(file_exists("cli_samples.ppm"));
}

/* ---- --opt=VALUE, "-" for standard output, the summary line ------------------- */

/* Every option that takes a value takes it after '=' too: the same output
 * as the two-argument form; an option without a value refuses one. */
static void test_equals_form(void **state) {
    static const char *const split[] = {"--threads", "2",         "--band", "1/3",
                                        SCENE,       "cli_a.ppm", NULL};
    static const char *const joined[] = {"--threads=2", "--band=1/3", SCENE, "cli_b.ppm", NULL};
    static const char *const empty[] = {"--band=", SCENE, "cli_c.ppm", NULL};
    static const char *const demo_args[] = {"--out=cli_eq_demo", "--format=ppm", NULL};
    static const char *const quick[] = {"--quick=1", NULL};
    static const char *const spot[] = {"--spot=yes", NULL};
    static const char *const unknown[] = {"--x=1", NULL};
    static const char *const bench_bad[] = {"--seg=2", NULL};
    unsigned char *a, *b;
    size_t na, nb;
    (void)state;
    assert_int_equal(run("render", split), 0);
    assert_int_equal(run("render", joined), 0);
    assert_true(starts_with(out_text, "cli_b.ppm: "));
    a = read_all("cli_a.ppm", &na);
    b = read_all("cli_b.ppm", &nb);
    assert_true(na == nb);
    assert_memory_equal(a, b, na);
    free(a);
    free(b);
    expect_bad_value("render", empty, "--band", "");
    assert_false(file_exists("cli_c.ppm"));
    assert_int_equal(run("demo", demo_args), 0);
    assert_true(file_exists("cli_eq_demo/contact_sheet.ppm"));
    expect_bad_value("bench", bench_bad, "--seg", "2");
    assert_int_equal(run("error_vs_time", quick), 2);
    assert_true(starts_with(err_text, "error_vs_time: option '--quick' takes no value\n"));
    assert_int_equal(run("bench", spot), 2);
    assert_true(starts_with(err_text, "bench: option '--spot' takes no value\n"));
    assert_int_equal(run("render", unknown), 2);
    assert_true(starts_with(err_text, "render: unknown option '--x=1'\n"));
}

/* render SCENE - writes the PPM that render SCENE FILE.ppm writes, to
 * standard output, and the summary line to standard error. */
static void test_render_stdout(void **state) {
    static const char *const file_args[] = {SCENE, "cli_file.ppm", NULL};
    static const char *const out_args[] = {SCENE, "-", NULL};
    unsigned char *want;
    size_t n;
    (void)state;
    assert_int_equal(run("render", file_args), 0);
    want = read_all("cli_file.ppm", &n);
    assert_int_equal(run("render", out_args), 0);
    assert_true(n > 15 && memcmp(out_text, "P6\n", 3) == 0);
    assert_true(starts_with(err_text, "-: "));
    free(want);
    /* out_text is a C string: compare through the file the run captured */
    want = read_all("cli_file.ppm", &n);
    {
        size_t m;
        unsigned char *got = read_all(out_path, &m);
        assert_true(m == n);
        assert_memory_equal(got, want, n);
        free(got);
    }
    free(want);
    assert_false(file_exists("-"));
}

/* The summary counts in words that agree with the number (1 object, 0
 * lights, 2 triangles) and tells samples from pixels. The scene is
 * test_render_samples' square: at one sample it covers the 5 x 5 centres
 * of pixels 1..5; at 4 samples (offsets (-2,-6) (6,-2) (-6,2) (2,6)
 * sixteenths) the 4 x 4 inner pixels have all 4 samples covered (64), the
 * 16 edge pixels 2 each (32), each corner pixel 1 (4, worked out in
 * test_render_samples for (1, 1); the others by the pattern's symmetry):
 * 100 samples in 36 pixels. */
static void test_render_summary(void **state) {
    static const char scene[] = "size 8 8\n"
                                "ambient 1 1 1\n"
                                "camera eye 0 0 5 center 0 0 0 ortho 8\n"
                                "material white cd 1 1 1 ka 1 kd 0 ks 0\n"
                                "plane material white scale 2.5\n";
    static const char *const args[] = {"cli_summary.scene", "cli_summary.ppm", NULL};
    char text[512];
    (void)state;
    write_text("cli_summary.scene", scene);
    assert_int_equal(run("render", args), 0);
    assert_string_equal(
        out_text, "cli_summary.ppm: 8x8, 1 object, 0 lights, 2 triangles, 25 pixels written\n");
    snprintf(text, sizeof text, "%slight directional dir 0 0 1\nsamples 4\n", scene);
    write_text("cli_summary.scene", text);
    assert_int_equal(run("render", args), 0);
    assert_string_equal(out_text, "cli_summary.ppm: 8x8, 1 object, 1 light, 2 triangles, "
                                  "100 samples written (4 a pixel) in 36 pixels\n");
}

/* A file that cannot be read or written is named, with the system's reason. */
static void test_file_errors(void **state) {
    static const char *const no_dir[] = {SCENE, "cli_no_such_dir/x.ppm", NULL};
    static const char *const no_scene[] = {"cli_no_such.scene", "cli_x.ppm", NULL};
    static const char *const no_mesh[] = {"cli_mesh_dir/m.scene", "cli_x.ppm", NULL};
    static const char *const demo_args[] = {"--out", "cli_not_a_dir/sub", NULL};
    (void)state;
    assert_int_equal(run("render", no_dir), 1);
    assert_string_equal(err_text,
                        "render: cannot write cli_no_such_dir/x.ppm: No such file or directory\n");
    assert_int_equal(run("render", no_scene), 1);
    assert_string_equal(err_text,
                        "cli_no_such.scene: cannot open the file: No such file or directory\n");
    /* a mesh path is relative to the scene's directory: the message says where it looked */
    assert_int_equal(mkdir("cli_mesh_dir", 0777), 0);
    write_text("cli_mesh_dir/m.scene", "size 8 8\nmesh gone.obj\n");
    assert_int_equal(run("render", no_mesh), 1);
    assert_string_equal(err_text, "cli_mesh_dir/m.scene:2: mesh 'gone.obj' (at "
                                  "'cli_mesh_dir/gone.obj'): cannot open the file: No such file "
                                  "or directory\n");
    assert_false(file_exists("cli_x.ppm"));
    /* demo: a directory that cannot be made */
    write_text("cli_not_a_dir", "a file\n");
    assert_int_equal(run("demo", demo_args), 1);
    assert_string_equal(err_text, "demo: cli_not_a_dir: Not a directory\n");
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_help),
        cmocka_unit_test(test_unknown_option),
        cmocka_unit_test(test_bad_values),
        cmocka_unit_test(test_missing_value),
        cmocka_unit_test(test_render_refuses_other_extensions),
        cmocka_unit_test(test_render_usage_errors),
        cmocka_unit_test(test_render_png_equals_ppm),
        cmocka_unit_test(test_demo_labels),
        cmocka_unit_test(test_readme_images_are_demos),
        cmocka_unit_test(test_error_vs_time_quick),
        cmocka_unit_test(test_render_bands_stack),
        cmocka_unit_test(test_render_threads),
        cmocka_unit_test(test_render_cornell_box),
        cmocka_unit_test(test_render_band_errors),
        cmocka_unit_test(test_render_samples),
        cmocka_unit_test(test_render_srgb_and_alpha),
        cmocka_unit_test(test_equals_form),
        cmocka_unit_test(test_render_stdout),
        cmocka_unit_test(test_render_summary),
        cmocka_unit_test(test_file_errors),
    };
    char dir[] = "cli_test_XXXXXX";
    int failed;
    /* Every file the tests write goes into a fresh directory, removed at the end. */
    if (!mkdtemp(dir) || chdir(dir) != 0) {
        perror("cli_test: a working directory");
        return 1;
    }
    snprintf(out_path, sizeof out_path, "run.out");
    snprintf(err_path, sizeof err_path, "run.err");
    failed = cmocka_run_group_tests(tests, NULL, NULL);
    if (chdir("..") != 0 || remove_tree(dir) != 0) {
        perror("cli_test: removing its working directory");
        return 1;
    }
    return failed;
}
