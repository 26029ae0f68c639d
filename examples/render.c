/* render - draws a scene file (see scene_file.h for the format) into an image.
 *
 *   render [--band I/N] [--threads N] [--linear] SCENE_FILE OUT.ppm|OUT.pfm|OUT.png|-
 *
 * 8-bit output (PPM, PNG) is sRGB-encoded unless the scene says `srgb off`
 * or --linear is given; a PNG keeps the alpha (coverage over the scene's
 * `background R G B A`) when some pixel's is not 255.
 *
 * --threads N draws each object as a staged job (phong_job_*) on N threads
 * (default: the processors online; 1 is one plain phong_draw per object):
 * the same bits whatever N.
 *
 * --band I/N draws only rows floor(I*H/N) to floor((I+1)*H/N) - 1 of the H
 * rows and writes them as a W x (band height) image: the N bands, stacked
 * top to bottom, are the whole image bit for bit, so separate processes or
 * machines can share one frame (the README shows it with a job runner).
 *
 * A scene with `samples N` (4, 8 or 16) is drawn into a multisampled target
 * and its rows resolved (a box filter in linear light) before writing.
 *
 * The extension of OUT chooses the format: .ppm 8-bit binary PPM, .pfm float
 * PFM (linear RGB, unclamped), .png 8-bit PNG; any other is a usage error.
 * OUT "-" writes a PPM to standard output (the summary line then goes to
 * standard error). Every option may also be written --opt=VALUE.
 * Exit status: 0 on success; 1 when the scene cannot be read or drawn (the
 * message is "file:line: what was expected" on stderr, and no output file is
 * written) or the output cannot be written (the message names the path and
 * the system's reason); 2 for a usage error (no file is written either). */
#define _POSIX_C_SOURCE 200112L /* sysconf, pthread barriers */
#include "phong.h"              /* the implementation is compiled once, in phong_impl.c */
#define PHONG_SCENE_IMPLEMENTATION
#include "scene_file.h"

#include "cli.h"

#include <errno.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

static const char *const render_valued[] = {"--band", "--threads", NULL};
static const char *const render_flags[] = {"--linear", "--help", NULL};

static const cli render_cli = {
    "render",
    "usage: render [--band I/N] [--threads N] [--linear] SCENE_FILE "
    "OUT.ppm|OUT.pfm|OUT.png|-\n",
    "Renders a scene described in a text file (the format is in examples/scene_file.h;\n"
    "examples/scenes/ has three) and writes the image to OUT. The extension of OUT\n"
    "chooses the format: .ppm 8-bit binary PPM, .pfm float PFM (linear RGB, not\n"
    "clamped), .png 8-bit PNG; OUT - writes a PPM to standard output. 8-bit output\n"
    "is sRGB-encoded (what image viewers expect) unless the scene says 'srgb off' or\n"
    "--linear is given; a PNG keeps the alpha (1 where an object covers, the\n"
    "background's alpha elsewhere) when it is not 1 everywhere. A scene error names\n"
    "the file and line; then, as for any other error, no output file is written.\n"
    "An option's value may also follow an '=': --threads=4.\n"
    "\n"
    "Options:\n"
    "  --band I/N   render band I of N (0 <= I < N <= image height): rows\n"
    "               floor(I*H/N) to floor((I+1)*H/N) - 1, written as an image of\n"
    "               that many rows; the N bands stacked top to bottom are the\n"
    "               whole image bit for bit\n"
    "  --threads N  draw on N threads, 1 to 64 (default: the processors\n"
    "               online); the image is the same bits whatever N\n"
    "  --linear     write linear 8-bit values, not sRGB (as 'srgb off')\n"
    "  -h, --help   print this help and exit\n",
    render_valued, render_flags};

/* The frame drawn as one job by a thread team: each thread runs the parts of
 * the vertex stage, of triangle setup and the tiles phong_job_next hands it
 * (its own run of neighbouring ones, then the others' ends). The barriers
 * are the job's phase boundaries. */
typedef struct job_team {
    phong_job *job;
    pthread_barrier_t phase;
    phong_error err[64];
} job_team;

typedef struct job_member {
    job_team *team;
    int id;
} job_member;

static void *job_member_run(void *arg) {
    job_member *m = (job_member *)arg;
    job_team *T = m->team;
    phong_error e = PHONG_OK;
    int k;
    while ((k = phong_job_next(T->job, PHONG_JOB_VERTICES, m->id)) >= 0)
        e = e != PHONG_OK ? e : phong_job_vertices(T->job, k);
    pthread_barrier_wait(&T->phase);
    while ((k = phong_job_next(T->job, PHONG_JOB_TRIANGLES, m->id)) >= 0)
        e = e != PHONG_OK ? e : phong_job_triangles(T->job, k);
    pthread_barrier_wait(&T->phase);
    while (e == PHONG_OK && (k = phong_job_next(T->job, PHONG_JOB_TILES, m->id)) >= 0)
        e = phong_job_tile(T->job, k);
    T->err[m->id] = e;
    return NULL;
}

/* phong_draw's work for every object on `threads` threads as one job, in
 * the bands phong_job_desc_for picks (those outside the objects' scissor
 * draw nothing). */
static phong_error draw_threaded(phong_target *t, const phong_object *objects, int count,
                                 int threads, phong_stats *stats) {
    pthread_t th[64];
    job_member m[64];
    job_team T;
    phong_job_desc d;
    phong_error e;
    int k;
    d = phong_job_desc_for(t, threads);
    e = phong_job_begin_frame(&T.job, t, objects, count, &d);
    if (e != PHONG_OK)
        return e;
    if (pthread_barrier_init(&T.phase, NULL, (unsigned)threads) != 0) {
        phong_job_end(T.job, NULL);
        return PHONG_ERROR_OUT_OF_MEMORY;
    }
    for (k = 0; k < threads; k++) {
        m[k].team = &T;
        m[k].id = k;
        T.err[k] = PHONG_OK;
        if (k > 0 && pthread_create(&th[k], NULL, job_member_run, &m[k]) != 0) {
            fprintf(stderr, "render: cannot start a thread\n");
            exit(1); /* the others wait at a barrier for it */
        }
    }
    job_member_run(&m[0]);
    for (k = 1; k < threads; k++)
        pthread_join(th[k], NULL);
    pthread_barrier_destroy(&T.phase);
    phong_job_end(T.job, stats);
    for (k = 0; k < threads; k++)
        if (T.err[k] != PHONG_OK)
            return T.err[k];
    return PHONG_OK;
}

/* The processors online, 1 to 64. */
static int online_processors(void) {
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > 64 ? 64 : (int)n;
}

/* Why a call failed: the system's reason for an I/O error (err is errno
 * just after it), else the library's. */
static const char *reason(phong_error r, int err) {
    return r == PHONG_ERROR_IO && err != 0 ? strerror(err) : phong_error_string(r);
}

/* "N thing" or "N things". */
static void count(FILE *f, const char *sep, long n, const char *thing) {
    fprintf(f, "%s%ld %s%s", sep, n, thing, n == 1 ? "" : "s");
}

/* The line render prints when done: what was drawn, and the writes that
 * passed the depth test: pixels, or for a multisampled target samples, then
 * the pixels (of the band) that those fell in. */
static void summary(FILE *f, const char *out, const phong_scene *scene, const phong_target *band,
                    const phong_stats *stats) {
    fprintf(f, "%s: %dx%d", out, band->width, band->height);
    count(f, ", ", scene->object_count, "object");
    count(f, ", ", scene->light_count, "light");
    count(f, ", ", stats->triangles, "triangle");
    if (band->samples > 1) {
        long touched = 0;
        size_t i, n = (size_t)band->width * (size_t)band->height;
        for (i = 0; i < n; i++)
            touched += band->sample_state[i] != 0;
        count(f, ", ", stats->pixels, "sample");
        fprintf(f, " written (%d a pixel)", band->samples);
        count(f, " in ", touched, "pixel");
        fputs("\n", f);
    } else {
        count(f, ", ", stats->pixels, "pixel");
        fputs(" written\n", f);
    }
}

/* --band I/N: two whole decimal numbers, 0 <= I < N (N against the height
 * once the scene is read). */
static void parse_band(const char *arg, int *bi, int *bn) {
    const char *v = arg;
    char *end = NULL;
    long i = -1, n = 0;
    errno = 0;
    if (*v >= '0' && *v <= '9')
        i = strtol(v, &end, 10);
    if (i >= 0 && *end == '/' && end[1] >= '0' && end[1] <= '9') {
        v = end + 1;
        n = strtol(v, &end, 10);
    }
    if (i < 0 || n < 1 || *end != '\0' || errno || n > 1000000 || i >= n)
        cli_bad_value(&render_cli, "--band", arg, "I/N, whole numbers with 0 <= I < N");
    *bi = (int)i;
    *bn = (int)n;
}

enum { OUT_PPM, OUT_PFM, OUT_PNG, OUT_STDOUT };

/* The format named by path's extension (any case), or -1. */
static int out_format(const char *path) {
    static const char *const ext[3] = {".ppm", ".pfm", ".png"};
    size_t n = strlen(path);
    int f, i;
    if (strcmp(path, "-") == 0)
        return OUT_STDOUT;
    for (f = 0; f < 3; f++) {
        if (n <= 4)
            continue;
        for (i = 0; i < 4; i++) {
            char c = path[n - 4 + (size_t)i];
            if (c >= 'A' && c <= 'Z')
                c = (char)(c - 'A' + 'a');
            if (c != ext[f][i])
                break;
        }
        if (i == 4)
            return f;
    }
    return -1;
}

/* Rows [y0, y1) of t as a target of their own, in t's memory. */
static phong_target band_rows(const phong_target *t, int y0, int y1) {
    phong_target b = *t;
    size_t skip = (size_t)y0 * (size_t)t->width;
    b.rgb = t->rgb ? t->rgb + 3 * skip : NULL;
    b.rgba8 = t->rgba8 ? t->rgba8 + 4 * skip : NULL;
    b.depth = t->depth ? t->depth + skip : NULL;
    if (t->samples > 1) {
        b.sample_rgb = t->sample_rgb + 3 * skip * (size_t)t->samples;
        b.sample_depth = t->sample_depth ? t->sample_depth + skip * (size_t)t->samples : NULL;
        b.sample_state = t->sample_state ? t->sample_state + skip : NULL;
        b.sample_alpha = t->sample_alpha ? t->sample_alpha + skip * (size_t)t->samples : NULL;
    }
    b.height = y1 - y0;
    return b;
}

/* P6 of t's rgba8 on standard output; PHONG_ERROR_IO (errno set) when it fails. */
static phong_error write_stdout_ppm(const phong_target *t) {
    size_t i, n = (size_t)t->width * (size_t)t->height;
    printf("P6\n%d %d\n255\n", t->width, t->height);
    for (i = 0; i < n; i++)
        fwrite(t->rgba8 + 4 * i, 1, 3, stdout);
    return fflush(stdout) == 0 && !ferror(stdout) ? PHONG_OK : PHONG_ERROR_IO;
}

static phong_error write_out(const char *path, int format, const phong_target *t) {
    if (format == OUT_STDOUT)
        return write_stdout_ppm(t);
    if (format == OUT_PFM)
        return phong_write_pfm(path, t);
    if (format == OUT_PNG)
        return phong_write_png(path, t);
    return phong_write_ppm(path, t);
}

int main(int argc, char **argv) {
    phong_scene scene;
    phong_scene_error err;
    phong_target target, band_target;
    phong_stats stats;
    phong_error r;
    int i, nfiles = 0, format, band_i = 0, band_n = 1, y0, y1, threads = online_processors();
    int linear = 0, one_by_one;
    phong_object *objects;
    phong_render *renders;
    phong_lighting unlit = phong_lighting_defaults(); /* MTL illum 0: the colour Kd */
    const char *files[2] = {NULL, NULL}, *band = NULL;

    unlit.ambient = phong_v3(1.0f, 1.0f, 1.0f);

    argv = cli_args(&render_cli, &argc, argv);
    for (i = 1; i < argc; i++) {
        if (cli_is_help(argv[i]))
            cli_help(&render_cli);
        else if (strcmp(argv[i], "--band") == 0)
            parse_band(band = cli_value(&render_cli, argc, argv, &i), &band_i, &band_n);
        else if (strcmp(argv[i], "--threads") == 0)
            threads =
                cli_int(&render_cli, "--threads", cli_value(&render_cli, argc, argv, &i), 1, 64);
        else if (strcmp(argv[i], "--linear") == 0)
            linear = 1;
        else if (argv[i][0] == '-' && argv[i][1] != '\0')
            cli_unknown(&render_cli, argv[i]);
        else if (nfiles == 2 || argv[i][0] == '\0')
            cli_fail(&render_cli, nfiles == 2 ? "too many arguments" : "empty file name");
        else
            files[nfiles++] = argv[i];
    }
    if (nfiles != 2)
        cli_fail(&render_cli, "expected a scene file and an output file");
    format = out_format(files[1]);
    if (format < 0)
        cli_bad_value(&render_cli, "OUT", files[1],
                      "a file name ending in .ppm, .pfm or .png, or - for standard output");

    r = phong_scene_load(files[0], &scene, &err);
    if (r != PHONG_OK) {
        if (err.line > 0)
            fprintf(stderr, "%s:%d: %s\n", err.file, err.line, err.message);
        else
            fprintf(stderr, "%s: %s\n", err.file[0] ? err.file : files[0],
                    err.message[0] ? err.message : phong_error_string(r));
        return 1;
    }
    if (scene.unsupported) /* said once, whatever is drawn */
        fprintf(stderr, "render: %s: not drawn (materials): %s\n", files[0],
                scene.unsupported_list);
    if (band_n > scene.height) {
        phong_scene_free(&scene);
        cli_bad_value(&render_cli, "--band", band, "N can be at most the image height");
    }
    y0 = (int)((long)band_i * scene.height / band_n);
    y1 = (int)((long)(band_i + 1) * scene.height / band_n);

    r = phong_target_create_samples(&target, scene.width, scene.height,
                                    (format == OUT_PFM ? PHONG_BUFFER_RGB : PHONG_BUFFER_RGBA8) |
                                        PHONG_BUFFER_DEPTH,
                                    scene.samples);
    if (r != PHONG_OK) {
        fprintf(stderr, "render: cannot create a %dx%d target: %s\n", scene.width, scene.height,
                phong_error_string(r));
        phong_scene_free(&scene);
        return 1;
    }
    target.srgb = scene.srgb && !linear;
    phong_target_clear_rgba(&target, scene.background, scene.background_alpha, 1.0f);

    stats = phong_stats_defaults();
    objects = (phong_object *)calloc((size_t)scene.object_count + 1, sizeof *objects);
    renders = (phong_render *)calloc((size_t)scene.object_count + 1, sizeof *renders);
    if (!objects || !renders) {
        fprintf(stderr, "render: out of memory\n");
        return 1;
    }
    for (i = 0; i < scene.object_count; i++) {
        const phong_scene_object *o = &scene.objects[i];
        renders[i] = scene.render;
        renders[i].model = o->model;
        renders[i].shading = o->shading;
        renders[i].x0 = 0; /* the band's rows (all of them without --band) */
        renders[i].y0 = y0;
        renders[i].x1 = scene.width;
        renders[i].y1 = y1;
        objects[i].mesh = &o->mesh;
        objects[i].material = &o->material;
        objects[i].lighting = o->unlit ? &unlit : &scene.lighting;
        objects[i].render = &renders[i];
    }
    /* threads: the frame as one job (it writes nothing when an object is
     * refused); else, or to find which object was refused, one draw each */
    one_by_one = 1;
    if (threads > 1 && scene.object_count > 0)
        one_by_one =
            draw_threaded(&target, objects, scene.object_count, threads, &stats) != PHONG_OK;
    for (i = 0; one_by_one && i < scene.object_count; i++) {
        const phong_object *o = &objects[i];
        r = phong_draw(&target, o->mesh, o->material, o->lighting, o->render, &stats);
        if (r != PHONG_OK) {
            fprintf(stderr, "%s:%d: cannot draw this object: %s\n", files[0], scene.objects[i].line,
                    phong_error_string(r));
            phong_target_destroy(&target);
            phong_scene_free(&scene);
            return 1;
        }
    }
    free(objects);
    free(renders);

    r = phong_target_resolve_rect(&target, 0, y0, scene.width, y1); /* nothing at 1 sample */
    if (r != PHONG_OK) {
        fprintf(stderr, "render: cannot resolve the samples: %s\n", phong_error_string(r));
        phong_target_destroy(&target);
        phong_scene_free(&scene);
        return 1;
    }
    band_target = band_rows(&target, y0, y1);
    errno = 0;
    r = write_out(files[1], format, &band_target);
    if (r != PHONG_OK) {
        fprintf(stderr, "render: cannot write %s: %s\n",
                format == OUT_STDOUT ? "to standard output" : files[1], reason(r, errno));
        phong_target_destroy(&target);
        phong_scene_free(&scene);
        return 1;
    }
    summary(format == OUT_STDOUT ? stderr : stdout, format == OUT_STDOUT ? "-" : files[1], &scene,
            &band_target, &stats);
    phong_target_destroy(&target);
    phong_scene_free(&scene);
    return 0;
}
