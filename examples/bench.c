/* bench.c - time phong.h on the standard peer-benchmark scene ("spheres").
 * Part of the phong.h examples; same licence as phong.h (MIT or public domain).
 *
 * The scene is the one the peer benchmarks render (Mesa through OSMesa): a
 * unit UV sphere, phong_mesh_sphere(seg, seg / 2), at the world origin; the
 * camera on +z at the distance that makes the silhouette 80% of the image
 * height (fovy 45 degrees, near 1, far 6, aspect w/h), view =
 * translate(0, 0, -CAM_D), back faces culled; a white directional light
 * toward (-1, 1, 1); with --spot a spot at (1.5, 1.5, 2.5) aimed at the origin
 * (exponent 20, cone 15 degrees); with --point a light at (-1.5, -1, 1.5)
 * attenuated by 1 / (1 + 0.2 D + 0.1 D^2); material plastic, ambient 1,
 * local viewer, reflection-vector specular, black background. The target is
 * RGBA8 + float depth; a frame is phong_target_clear + phong_draw.
 *
 *   bench --seg 64 --w 1024 --h 1024 --mode phong --frames 50 [--warmup 3]
 *         [--spot] [--point] [--threads T] [--tiles N] [--maxms T] [--check]
 *         [--noextra] [--samples S] [--out f.ppm]
 *
 * --samples S (1, 4, 8 or 16; default 1) multisamples the target: a frame is
 * then clear + draw + phong_target_resolve (each band resolved after it is
 * rasterized, with threads).
 *
 * Output, one line each:
 *   RESULT   as the peer's: median/min/max ms per frame, covered pixels (any
 *            channel non-zero), cracks (uncovered pixels between covered ones
 *            of a row), Mpix/s, Mtri/s.
 *   CONFIG   threads, tiles, compiler, the span kernels' instruction set
 *            (phong_isa(); PHONG_ISA=sse2|avx2|avx512 in the environment
 *            narrows it).
 *   GENERIC  the same frames with PHONG_GENERIC (the general kernel): median
 *            ms, generic/specialised ratio, whether the pixels are identical.
 *   SPLIT    one thread, draw only (no clear): the whole draw against a draw
 *            scissored to the pixel (0,0), which runs the vertex stage,
 *            clipping and triangle setup but (almost) no spans.
 *   FLOOR    phong_target_clear alone: the memory-bandwidth floor.
 *   SAMPLES  (--samples S, S > 1) frames of S samples interleaved with frames
 *            of a one-sample target: both medians and their ratio.
 *   CHECK    (--check) one thread against T threads: images identical?
 * --noextra skips GENERIC, SPLIT and FLOOR (the comparison script uses it).
 *
 * --threads T renders each frame as a staged draw (phong_job_*) on T threads
 * (the calling thread is one of them): the vertex stage and triangle setup
 * split into 4T parts, then N horizontal bands as the tiles (--tiles;
 * default: phong_job_desc_for's, about 512 KB of what a clear writes, at
 * least 2T); each thread takes parts and bands from its run (phong_job_next;
 * a thread done with its run takes from the far end of the others', so a
 * slower core takes less), and clears each band before rasterizing it. The
 * job's memory is allocated once, so frames allocate nothing. With one
 * thread and one tile a frame is phong_target_clear + phong_draw. --phases
 * prints where each thread's time went. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <pthread.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "phong.h" /* the implementation is compiled once, in phong_impl.c */

#include "cli.h"

/* Working memory for phong_draw, one block per thread, allocated once: a
 * frame loop then allocates nothing (phong_render.scratch). */
#define BENCH_MAX_THREADS 64
static void *bench_scratch[BENCH_MAX_THREADS];
static size_t bench_scratch_bytes;

#define BENCH_PI 3.14159265358979323846

/* ---- the scene -------------------------------------------------------------------- */

typedef struct scene {
    phong_mesh mesh;
    phong_material mat;
    phong_light lights[3];
    phong_lighting env;
    phong_render r; /* whole-target draw state; tiles copy it and set the scissor */
    double cam_d;
    /* --objects N: the sphere drawn N times, object k with rr[k] (rr[0] = r
     * for one); a frame draws obj[k] with fr[k], rr[k] and the frame's flags */
    int nobj;
    phong_render *rr, *fr;
    phong_object *obj;
} scene;

static double cam_distance(void) {
    double t = tan(0.5 * 45.0 * BENCH_PI / 180.0);
    return 1.0 / sin(atan(0.8 * t));
}

static phong_error scene_make(scene *s, int seg, int w, int h, phong_shading shading, int spot,
                              int point) {
    phong_vec3 white = phong_v3(1.0f, 1.0f, 1.0f);
    phong_vec3 spot_pos = phong_v3(1.5f, 1.5f, 2.5f);
    phong_error e;
    int n = 0;
    memset(s, 0, sizeof *s);
    e = phong_mesh_sphere(&s->mesh, seg, seg / 2);
    if (e != PHONG_OK)
        return e;
    s->cam_d = cam_distance();
    s->mat = phong_material_make(phong_v3(0.6f, 0.05f, 0.05f), white, 40.0f);
    s->mat.ka = 0.4f;
    s->mat.kd = 0.6f;
    s->mat.ks = 0.4f;
    s->lights[n++] =
        phong_light_directional(phong_normalize(phong_v3(-1.0f, 1.0f, 1.0f)), white, 1.0f);
    if (spot) {
        phong_light l = phong_light_spot(spot_pos, phong_normalize(phong_scale(spot_pos, -1.0f)),
                                         20.0f, white, 1.0f);
        l.beam = PHONG_BEAM_SPOT | PHONG_BEAM_CONE;
        l.cone_angle = (float)(15.0 * BENCH_PI / 180.0);
        s->lights[n++] = l;
    }
    if (point)
        s->lights[n++] = phong_light_attenuated_quadratic(phong_v3(-1.5f, -1.0f, 1.5f), 1.0f, 0.2f,
                                                          0.1f, white, 1.0f);
    s->env.ambient = white;
    s->env.lights = s->lights;
    s->env.light_count = n;
    s->env.viewer = PHONG_VIEWER_LOCAL;
    s->env.eye = phong_v3(0.0f, 0.0f, (float)s->cam_d); /* phong_draw uses the camera */
    s->env.specular = PHONG_SPECULAR_REFLECT;
    s->env.two_sided = 0;
    s->r.view = phong_mat4_translate(phong_v3(0.0f, 0.0f, (float)-s->cam_d));
    s->r.projection =
        phong_mat4_perspective((float)(45.0 * BENCH_PI / 180.0), (float)w / (float)h, 1.0f, 6.0f);
    s->r.shading = shading;
    s->r.cull = PHONG_CULL_BACK;
    s->r.flags = 0;
    return phong_lighting_validate(&s->env, &s->mat);
}

/* --objects n: object k on a grid of g x g cells over the view at z = 0
 * (the camera's field at that distance), its radius 0.35 to 0.6 of a cell
 * (neighbours overlap), nearer or farther by up to 0.2; one object is the
 * sphere at the origin as it is. 0 when out of memory. */
static int scene_place(scene *s, int n, int w, int h) {
    double half_h = tan(0.5 * 45.0 * BENCH_PI / 180.0) * s->cam_d, half_w = half_h * w / h;
    double cell;
    int g = 1, k;
    s->nobj = n;
    s->rr = (phong_render *)calloc((size_t)n, sizeof *s->rr);
    s->fr = (phong_render *)calloc((size_t)n, sizeof *s->fr);
    s->obj = (phong_object *)calloc((size_t)n, sizeof *s->obj);
    if (!s->rr || !s->fr || !s->obj)
        return 0;
    while (g * g < n)
        g++;
    cell = 2.0 * (half_w < half_h ? half_w : half_h) / g;
    for (k = 0; k < n; k++) {
        double cx = -half_w + (2 * (k % g) + 1) * half_w / g;
        double cy = half_h - (2 * (k / g) + 1) * half_h / g;
        double rad = cell * (0.35 + 0.25 * ((k * 5) % 7) / 6.0);
        s->rr[k] = s->r;
        if (n > 1)
            s->rr[k].model = phong_mat4_mul(
                phong_mat4_translate(phong_v3((float)cx, (float)cy, 0.2f * (float)(k % 3 - 1))),
                phong_mat4_scale(phong_v3((float)rad, (float)rad, (float)rad)));
        s->obj[k].mesh = &s->mesh;
        s->obj[k].material = &s->mat;
        s->obj[k].lighting = &s->env;
        s->obj[k].render = &s->fr[k];
    }
    return 1;
}

static void scene_free(scene *s) {
    phong_mesh_free(&s->mesh);
    free(s->rr);
    free(s->fr);
    free(s->obj);
}

/* ---- timing and statistics -------------------------------------------------------- */

static void die(const char *what, phong_error e) {
    fprintf(stderr, "bench: %s: %s\n", what, phong_error_string(e));
    exit(1);
}

static double now_ms(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Sorts t. */
static double median(double *t, int n) {
    qsort(t, (size_t)n, sizeof *t, cmp_double);
    return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

static int lit(const unsigned char *p) {
    return (p[0] | p[1] | p[2]) != 0;
}

static long count_covered(const phong_target *t) {
    size_t i, n = (size_t)t->width * (size_t)t->height;
    long c = 0;
    for (i = 0; i < n; i++)
        c += lit(t->rgba8 + 4 * i);
    return c;
}

/* Uncovered pixels between the first and the last covered pixel of a row:
 * the image of a convex sphere is convex, so each row must be one span. */
static long count_cracks(const phong_target *t) {
    long c = 0;
    int x, y;
    for (y = 0; y < t->height; y++) {
        const unsigned char *row = t->rgba8 + (size_t)y * (size_t)t->width * 4;
        int first = -1, last = -1;
        for (x = 0; x < t->width; x++)
            if (lit(row + 4 * (size_t)x)) {
                if (first < 0)
                    first = x;
                last = x;
            }
        for (x = first + 1; first >= 0 && x < last; x++)
            c += !lit(row + 4 * (size_t)x);
    }
    return c;
}

/* ---- tiled, threaded frames ------------------------------------------------------- */

/* The barriers of a frame: threads spin up to 0.2 ms (a frame's phases follow
 * one another within microseconds, and a futex wake-up costs a visible part
 * of a 0.2 ms frame on a virtual machine), then sleep on a condition variable,
 * so idle workers between frames take no processor. */
typedef struct barrier {
    int n, count, phase, sleepers;
    double spin_ms; /* how long a waiter spins before it sleeps */
    pthread_mutex_t m;
    pthread_cond_t cv;
} barrier;

static int barrier_init(barrier *b, int n, double spin_ms) {
    memset(b, 0, sizeof *b);
    b->n = n;
    b->spin_ms = spin_ms;
    return pthread_mutex_init(&b->m, NULL) || pthread_cond_init(&b->cv, NULL);
}

static void barrier_destroy(barrier *b) {
    pthread_mutex_destroy(&b->m);
    pthread_cond_destroy(&b->cv);
}

static double now_ms(void);

static void barrier_wait(barrier *b) {
    int phase = __atomic_load_n(&b->phase, __ATOMIC_ACQUIRE), k;
    double until;
    if (__atomic_add_fetch(&b->count, 1, __ATOMIC_ACQ_REL) == b->n) {
        __atomic_store_n(&b->count, 0, __ATOMIC_RELAXED);
        pthread_mutex_lock(&b->m); /* a thread about to sleep sees the new phase */
        __atomic_store_n(&b->phase, phase + 1, __ATOMIC_RELEASE);
        if (b->sleepers)
            pthread_cond_broadcast(&b->cv);
        pthread_mutex_unlock(&b->m);
        return;
    }
    until = now_ms() + b->spin_ms; /* a clock read every 256 polls */
    do
        for (k = 0; k < 256; k++)
            if (__atomic_load_n(&b->phase, __ATOMIC_ACQUIRE) != phase)
                return;
    while (now_ms() < until);
    pthread_mutex_lock(&b->m);
    b->sleepers++;
    while (__atomic_load_n(&b->phase, __ATOMIC_ACQUIRE) == phase)
        pthread_cond_wait(&b->cv, &b->m);
    b->sleepers--;
    pthread_mutex_unlock(&b->m);
}

/* What a thread's time in a frame went to (--phases): job_begin and job_end
 * (the calling thread only), the vertex parts, setup and binning, the
 * bands' clears, rasterization and resolves, and the waits at the three
 * barriers (after the vertices, after setup, at the frame's end). */
enum {
    PH_BEGIN,
    PH_VERT,
    PH_WAIT1,
    PH_TRI,
    PH_WAIT2,
    PH_CLEAR,
    PH_TILE,
    PH_RESOLVE,
    PH_WAIT3,
    PH_END,
    PH_N
};
static const char *const phase_names[PH_N] = {"begin", "vertices", "wait1",   "triangles", "wait2",
                                              "clear", "raster",   "resolve", "wait3",     "end"};

typedef struct pool {
    int threads, tiles, shared_counter;
    pthread_t *th;
    barrier go, mid, done;
    int quit;
    /* the job of the current frame */
    phong_target *t;
    phong_job *job;
    int next[3];      /* the next part of the vertex stage, of setup, the next tile */
    phong_error *err; /* one per thread */
    void *mem;        /* the job's memory, allocated once */
    size_t mem_bytes;
    /* --phases: ms per thread and phase of the current frame, and of each frame */
    double cur[BENCH_MAX_THREADS][16]; /* PH_N used; a row of 128 bytes a thread */
    double *hist;                      /* frames x threads x PH_N, or NULL */
    int hist_cap, hist_n;
} pool;

typedef struct worker_arg {
    pool *p;
    int id;
} worker_arg;

/* Default bands: phong_job_desc_for's (about 512 KB of what a clear writes
 * each, 2 MB multisampled, at least two a thread). */
static int default_tiles(int threads, const phong_target *t) {
    phong_job_desc d = phong_job_desc_for(t, threads);
    return (t->height + d.tile_height - 1) / d.tile_height;
}

/* The tiles are bands of rows, the full width each. */
static phong_job_desc band_desc(const pool *p, const phong_target *t) {
    phong_job_desc d;
    memset(&d, 0, sizeof d);
    d.parts = 4 * p->threads; /* taken as they come: a slower core takes fewer */
    d.threads = p->threads;
    d.tile_width = t->width;
    d.tile_height = (t->height + p->tiles - 1) / p->tiles;
    d.memory = p->mem;
    d.memory_bytes = p->mem_bytes;
    return d;
}

/* Adds the time since *t0 to phase ph of thread id, and restarts *t0. */
static void lap(pool *p, int id, int ph, double *t0) {
    double t1 = now_ms();
    p->cur[id][ph] += t1 - *t0;
    *t0 = t1;
}

/* The next part or band of phase ph for thread id: from its run
 * (phong_job_next), or with --order counter from a counter all threads
 * share (neighbouring parts and bands go to different cores: kept to
 * measure what that costs). */
static int next_of(pool *p, phong_job_phase ph, int id) {
    int k, n = ph == PHONG_JOB_TILES ? phong_job_tile_count(p->job) : phong_job_part_count(p->job);
    if (!p->shared_counter)
        return phong_job_next(p->job, ph, id);
    k = __atomic_fetch_add(&p->next[ph], 1, __ATOMIC_RELAXED);
    return k < n ? k : -1;
}

/* Thread id's share of a frame: parts of the vertex stage, then of setup,
 * then bands (each cleared, then rasterized), each from the thread's run and
 * then the other runs' ends, so the work balances itself when one core is
 * slower (a shared machine); the pixels do not depend on who drew what. */
static void run_share(pool *p, int id, double *t0) {
    int k, bh = (p->t->height + p->tiles - 1) / p->tiles;
    phong_error e = PHONG_OK;
    while ((k = next_of(p, PHONG_JOB_VERTICES, id)) >= 0)
        e = e != PHONG_OK ? e : phong_job_vertices(p->job, k);
    lap(p, id, PH_VERT, t0);
    barrier_wait(&p->mid);
    lap(p, id, PH_WAIT1, t0);
    while ((k = next_of(p, PHONG_JOB_TRIANGLES, id)) >= 0)
        e = e != PHONG_OK ? e : phong_job_triangles(p->job, k);
    lap(p, id, PH_TRI, t0);
    barrier_wait(&p->mid);
    lap(p, id, PH_WAIT2, t0);
    while (e == PHONG_OK && (k = next_of(p, PHONG_JOB_TILES, id)) >= 0) {
        int y0 = k * bh, y1 = y0 + bh < p->t->height ? y0 + bh : p->t->height;
        phong_target_clear_rect(p->t, 0, y0, p->t->width, y1, phong_v3(0.0f, 0.0f, 0.0f), 1.0f);
        lap(p, id, PH_CLEAR, t0);
        e = phong_job_tile(p->job, k);
        lap(p, id, PH_TILE, t0);
        if (e == PHONG_OK && p->t->samples > 1)
            e = phong_target_resolve_rect(p->t, 0, y0, p->t->width, y1);
        lap(p, id, PH_RESOLVE, t0);
    }
    p->err[id] = e;
    barrier_wait(&p->done);
    lap(p, id, PH_WAIT3, t0);
}

static void *worker(void *arg) {
    worker_arg *wa = (worker_arg *)arg;
    pool *p = wa->p;
    for (;;) {
        barrier_wait(&p->go);
        if (p->quit)
            break;
        double t0 = now_ms();
        run_share(p, wa->id, &t0);
    }
    return NULL;
}

static worker_arg *pool_args;

static int pool_start(pool *p, int threads, int tiles, const phong_target *t, const scene *s) {
    phong_job_desc d;
    int i;
    memset(p, 0, sizeof *p);
    p->threads = threads;
    p->tiles = tiles;
    d = band_desc(p, t);
    p->mem_bytes = phong_job_frame_bytes(t, s->obj, s->nobj, &d);
    p->mem = malloc(p->mem_bytes);
    p->th = (pthread_t *)calloc((size_t)threads, sizeof *p->th);
    p->err = (phong_error *)calloc((size_t)threads, sizeof *p->err);
    pool_args = (worker_arg *)calloc((size_t)threads, sizeof *pool_args);
    if (!p->mem || !p->th || !p->err || !pool_args)
        return -1;
    /* spin up to 0.2 ms (go: the next frame; mid: the other threads' phase) */
    if (barrier_init(&p->go, threads, 0.2) || barrier_init(&p->mid, threads, 0.2) ||
        barrier_init(&p->done, threads, 0.2))
        return -1;
    for (i = 1; i < threads; i++) {
        pool_args[i].p = p;
        pool_args[i].id = i;
        if (pthread_create(&p->th[i], NULL, worker, &pool_args[i]))
            return -1;
    }
    return 0;
}

static void pool_stop(pool *p) {
    int i;
    p->quit = 1;
    barrier_wait(&p->go);
    for (i = 1; i < p->threads; i++)
        pthread_join(p->th[i], NULL);
    barrier_destroy(&p->go);
    barrier_destroy(&p->mid);
    barrier_destroy(&p->done);
    free(p->mem);
    free(p->th);
    free(p->err);
    free(p->hist);
    free(pool_args);
    pool_args = NULL;
}

/* Keeps the current frame's phase times (--phases). */
static void pool_record(pool *p) {
    double *h;
    int id;
    if (!p->hist || p->hist_n >= p->hist_cap)
        return;
    h = p->hist + (size_t)p->hist_n++ * (size_t)p->threads * PH_N;
    for (id = 0; id < p->threads; id++)
        memcpy(h + (size_t)id * PH_N, p->cur[id], PH_N * sizeof(double));
}

/* One frame: clear + a draw an object, on one thread (phong_target_clear,
 * phong_draw) or as one job on the pool (each thread clears and rasterizes
 * its bands). */
static phong_error frame(pool *p, phong_target *t, const scene *s, unsigned flags) {
    phong_job_desc d;
    phong_error e = PHONG_OK;
    double t0;
    int i;
    for (i = 0; i < s->nobj; i++) {
        s->fr[i] = s->rr[i];
        s->fr[i].flags |= flags;
        s->fr[i].scratch = bench_scratch[0];
        s->fr[i].scratch_bytes = bench_scratch_bytes;
    }
    if (!p) {
        phong_target_clear(t, phong_v3(0.0f, 0.0f, 0.0f), 1.0f);
        for (i = 0; i < s->nobj && e == PHONG_OK; i++)
            e = phong_draw(t, &s->mesh, &s->mat, &s->env, &s->fr[i], NULL);
        return e == PHONG_OK && t->samples > 1 ? phong_target_resolve(t) : e;
    }
    memset(p->cur, 0, sizeof p->cur);
    t0 = now_ms();
    d = band_desc(p, t);
    e = phong_job_begin_frame(&p->job, t, s->obj, s->nobj, &d);
    if (e != PHONG_OK)
        return e;
    p->t = t;
    p->next[0] = p->next[1] = p->next[2] = 0;
    lap(p, 0, PH_BEGIN, &t0);
    barrier_wait(&p->go);
    run_share(p, 0, &t0);
    phong_job_end(p->job, NULL);
    lap(p, 0, PH_END, &t0);
    for (i = 0; i < p->threads; i++)
        if (p->err[i] != PHONG_OK)
            e = p->err[i];
    pool_record(p);
    return e;
}

/* One frame's serial part (the calling thread's begin and end, and at each
 * barrier the shortest wait: what crossing it costs), the threads' work
 * (vertices, setup, clears, raster, resolves) and their imbalance (the rest
 * of the waits), in ms. */
static void frame_split(const pool *p, int f, double *serial, double *work, double *imbalance) {
    static const int waits[] = {PH_WAIT1, PH_WAIT2, PH_WAIT3};
    static const int busy[] = {PH_VERT, PH_TRI, PH_CLEAR, PH_TILE, PH_RESOLVE};
    const double *h = p->hist + (size_t)f * (size_t)p->threads * PH_N;
    int b, id;
    *serial = h[PH_BEGIN] + h[PH_END];
    *work = *imbalance = 0.0;
    for (b = 0; b < 3; b++) {
        double least = 1e30;
        for (id = 0; id < p->threads; id++)
            least = h[(size_t)id * PH_N + (size_t)waits[b]] < least
                        ? h[(size_t)id * PH_N + (size_t)waits[b]]
                        : least;
        *serial += least;
        for (id = 0; id < p->threads; id++)
            *imbalance += h[(size_t)id * PH_N + (size_t)waits[b]] - least;
    }
    for (id = 0; id < p->threads; id++)
        for (b = 0; b < 5; b++)
            *work += h[(size_t)id * PH_N + (size_t)busy[b]];
}

/* The SERIAL line (--phases): medians over the timed frames of the serial
 * part, the work and the imbalance, the serial fraction s = serial / (serial
 * + work) and what Amdahl's law gives for 4, 8 and 16 threads from it,
 * 1 / (s + (1 - s) / N) (the work split evenly, nothing else shared). */
static void print_serial(pool *p) {
    double *v = (double *)malloc(sizeof *v * 3 * (size_t)p->hist_n), s, a[3];
    int f, k;
    static const int n[] = {4, 8, 16};
    if (!v)
        return;
    for (f = 0; f < p->hist_n; f++)
        frame_split(p, f, &v[f], &v[p->hist_n + f], &v[2 * p->hist_n + f]);
    a[0] = median(v, p->hist_n);
    a[1] = median(v + p->hist_n, p->hist_n);
    a[2] = median(v + 2 * p->hist_n, p->hist_n);
    s = a[0] / (a[0] + a[1]);
    printf("SERIAL serial_ms=%.4f work_ms=%.3f imbalance_ms=%.4f fraction=%.4f", a[0], a[1], a[2],
           s);
    for (k = 0; k < 3; k++)
        printf(" amdahl%d=%.2f", n[k], 1.0 / (s + (1.0 - s) / n[k]));
    printf("\n");
    free(v);
}

/* PHASES lines (--phases): per thread, the median ms of each phase over the
 * timed frames, and their sum. */
static void print_phases(pool *p) {
    double *v = (double *)malloc(sizeof *v * (size_t)(p->hist_n > 0 ? p->hist_n : 1));
    int id, ph, f;
    if (!v || p->hist_n == 0) {
        free(v);
        return;
    }
    for (id = 0; id < p->threads; id++) {
        double sum = 0.0;
        printf("PHASES thread=%d", id);
        for (ph = 0; ph < PH_N; ph++) {
            double m;
            for (f = 0; f < p->hist_n; f++)
                v[f] = p->hist[((size_t)f * (size_t)p->threads + (size_t)id) * PH_N + (size_t)ph];
            m = median(v, p->hist_n);
            sum += m;
            printf(" %s=%.3f", phase_names[ph], m);
        }
        printf(" sum=%.3f\n", sum);
    }
    free(v);
    print_serial(p);
}

/* Times `frames` frames after `warm` untimed ones; stops early after maxms
 * (at least 5 frames). Returns the number timed; dies on a draw error. */
static int time_frames(pool *p, phong_target *t, const scene *s, unsigned flags, int warm,
                       int frames, double maxms, double *ft) {
    int i, done = 0;
    double start = now_ms();
    for (i = -warm; i < frames; i++) {
        double t0 = now_ms();
        phong_error e = frame(p, t, s, flags);
        if (e != PHONG_OK)
            die("phong_draw", e);
        if (i < 0) {
            start = now_ms();
            if (p)
                p->hist_n = 0; /* --phases keeps the timed frames only */
            continue;
        }
        ft[i] = now_ms() - t0;
        done = i + 1;
        if (done >= 5 && now_ms() - start > maxms)
            break;
    }
    return done;
}

static const char *compiler(void) {
#define BENCH_STR2(x) #x
#define BENCH_STR(x)  BENCH_STR2(x)
#if defined(__clang__)
    return "clang-" BENCH_STR(__clang_major__) "." BENCH_STR(__clang_minor__) "." BENCH_STR(
        __clang_patchlevel__);
#elif defined(__GNUC__)
    return "gcc-" __VERSION__;
#else
    return "unknown";
#endif
}

static const char *const bench_valued[] = {
    "--seg",   "--w",     "--h",   "--frames",  "--warmup", "--mode",    "--threads",
    "--tiles", "--maxms", "--out", "--samples", "--order",  "--objects", NULL};
static const char *const bench_flags[] = {"--spot",    "--point", "--check",
                                          "--noextra", "--help",  NULL};

static const cli bench_cli = {
    "bench",
    "usage: bench [--seg N] [--w W] [--h H] [--mode flat|gouraud|phong] [--frames K]\n"
    "             [--warmup N] [--spot] [--point] [--threads T] [--tiles N] [--maxms T]\n"
    "             [--check] [--noextra] [--phases] [--samples S] [--order runs|counter]\n"
    "             [--objects N] [--out FILE.ppm]\n",
    "Times phong.h on the peer benchmarks' scene: a plastic UV sphere of N segments\n"
    "filling 80% of the image height, a directional light, local viewer, back faces\n"
    "culled, RGBA8 + depth; a frame is a clear and one draw. Prints the peer's RESULT\n"
    "line (median/min/max ms per frame, covered pixels, cracks, Mpix/s, Mtri/s), then\n"
    "CONFIG and, unless --noextra, GENERIC (the general kernel), SPLIT (vertex stage\n"
    "and setup against spans), FLOOR (the clear alone) and, with --samples, SAMPLES\n"
    "(against one sample, interleaved).\n"
    "\n"
    "Options:\n"
    "  --seg N       sphere segments (rings N/2), 4 to 16384 (default 64)\n"
    "  --w W, --h H  image size, 1 to 16384 (default 1024 x 1024)\n"
    "  --mode M      flat, gouraud or phong shading (default gouraud)\n"
    "  --frames K    timed frames, 1 to 1000000 (default 50)\n"
    "  --warmup N    untimed frames first, 0 to 1000000 (default 3)\n"
    "  --spot        add a spot light with a 15 degree cone\n"
    "  --point       add a point light with EQ 11 attenuation\n"
    "  --threads T   draw each frame in bands on T threads, 1 to 64 (default 1)\n"
    "  --tiles N     number of bands, 1 to 4096, at least T (default: those of\n"
    "                phong_job_desc_for, about 512 KB of what a clear writes\n"
    "                each, 2 MB multisampled, at least 2 a thread)\n"
    "  --order O     how threads take bands: runs (default; phong_job_next:\n"
    "                a run of neighbouring bands a thread, the others' ends when\n"
    "                it is done) or counter (the next band from a shared counter)\n"
    "  --maxms T     stop timing after T ms in all (default: no limit)\n"
    "  --check       check that T threads give the pixels of one\n"
    "  --noextra     skip the GENERIC, SPLIT and FLOOR lines\n"
    "  --phases      with threads: a PHASES line per thread, the median ms of each\n"
    "                phase of a frame (begin, vertices, setup, clear, raster,\n"
    "                resolve, end) and of each wait at a barrier\n"
    "  --samples S   samples a pixel: 1, 4, 8 or 16 (default 1); a frame then ends\n"
    "                with phong_target_resolve\n"
    "  --objects N   draw the sphere N times, 1 to 4096 (default 1), on a grid over\n"
    "                the view at different sizes and depths: N phong_draw calls a\n"
    "                frame, or with threads one job (phong_job_begin_frame); SPLIT\n"
    "                times the first object alone\n"
    "  --out FILE    write the last frame as a PPM\n"
    "  -h, --help    print this help and exit\n",
    bench_valued, bench_flags};

/* The vector width of the span kernels phong_isa() names (sse2, neon and
 * simd128: 4). */
static int isa_lanes(const char *isa) {
    return !strcmp(isa, "avx512") ? 16 : !strcmp(isa, "avx2") ? 8 : !strcmp(isa, "c") ? 1 : 4;
}

int main(int argc, char **argv) {
    int seg = 64, w = 1024, h = 1024, frames = 50, warm = 3, spot = 0, point = 0, threads = 1;
    int tiles = 0, check = 0, extra = 1, samples = 1, phases = 0, shared_counter = 0, i, n;
    int objects = 1;
    double maxms = 1e30, *ft;
    const char *mode = "gouraud", *out = NULL;
    phong_shading shading;
    phong_target t;
    phong_error e;
    scene s;
    pool pl, *pp = NULL;
    char who[64];
    long covered, cracks;
    unsigned char *ref8 = NULL;
    float *refz = NULL;
    size_t npix;

    argv = cli_args(&bench_cli, &argc, argv);
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (cli_is_help(a))
            cli_help(&bench_cli);
        else if (!strcmp(a, "--seg"))
            seg = cli_int(&bench_cli, a, cli_value(&bench_cli, argc, argv, &i), 4, 16384);
        else if (!strcmp(a, "--w"))
            w = cli_int(&bench_cli, a, cli_value(&bench_cli, argc, argv, &i), 1, 16384);
        else if (!strcmp(a, "--h"))
            h = cli_int(&bench_cli, a, cli_value(&bench_cli, argc, argv, &i), 1, 16384);
        else if (!strcmp(a, "--frames"))
            frames = cli_int(&bench_cli, a, cli_value(&bench_cli, argc, argv, &i), 1, 1000000);
        else if (!strcmp(a, "--warmup"))
            warm = cli_int(&bench_cli, a, cli_value(&bench_cli, argc, argv, &i), 0, 1000000);
        else if (!strcmp(a, "--mode"))
            mode = cli_value(&bench_cli, argc, argv, &i);
        else if (!strcmp(a, "--threads"))
            threads =
                cli_int(&bench_cli, a, cli_value(&bench_cli, argc, argv, &i), 1, BENCH_MAX_THREADS);
        else if (!strcmp(a, "--tiles"))
            tiles = cli_int(&bench_cli, a, cli_value(&bench_cli, argc, argv, &i), 1, 4096);
        else if (!strcmp(a, "--maxms"))
            maxms = cli_double(&bench_cli, a, cli_value(&bench_cli, argc, argv, &i), 0.0, 1e30);
        else if (!strcmp(a, "--out"))
            out = cli_value(&bench_cli, argc, argv, &i);
        else if (!strcmp(a, "--spot"))
            spot = 1;
        else if (!strcmp(a, "--point"))
            point = 1;
        else if (!strcmp(a, "--check"))
            check = 1;
        else if (!strcmp(a, "--noextra"))
            extra = 0;
        else if (!strcmp(a, "--phases"))
            phases = 1;
        else if (!strcmp(a, "--objects"))
            objects = cli_int(&bench_cli, a, cli_value(&bench_cli, argc, argv, &i), 1, 4096);
        else if (!strcmp(a, "--order")) {
            const char *v = cli_value(&bench_cli, argc, argv, &i);
            if (strcmp(v, "runs") != 0 && strcmp(v, "counter") != 0)
                cli_bad_value(&bench_cli, a, v, "runs or counter");
            shared_counter = !strcmp(v, "counter");
        } else if (!strcmp(a, "--samples")) {
            const char *v = cli_value(&bench_cli, argc, argv, &i);
            samples = cli_int(&bench_cli, a, v, 1, 16);
            if (samples != 1 && samples != 4 && samples != 8 && samples != 16)
                cli_bad_value(&bench_cli, a, v, "1, 4, 8 or 16");
        } else
            cli_unknown(&bench_cli, a);
    }
    shading = PHONG_SHADING_PHONG;
    if (!strcmp(mode, "flat"))
        shading = PHONG_SHADING_FLAT;
    else if (!strcmp(mode, "gouraud"))
        shading = PHONG_SHADING_GOURAUD;
    else if (strcmp(mode, "phong") != 0)
        cli_bad_value(&bench_cli, "--mode", mode, "flat, gouraud or phong");

    e = scene_make(&s, seg, w, h, shading, spot, point);
    if (e != PHONG_OK)
        die("scene", e);
    if (!scene_place(&s, objects, w, h))
        die("objects", PHONG_ERROR_OUT_OF_MEMORY);
    e = phong_target_create_samples(&t, w, h, PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH, samples);
    if (e != PHONG_OK)
        die("target", e);
    if (tiles == 0)
        tiles = threads > 1 ? default_tiles(threads, &t) : 1;
    if (tiles < threads)
        tiles = threads;
    bench_scratch_bytes = phong_draw_scratch_bytes(&s.mesh, s.env.light_count);
    for (i = 0; i < threads; i++)
        if (!(bench_scratch[i] = malloc(bench_scratch_bytes)))
            die("scratch", PHONG_ERROR_OUT_OF_MEMORY);
    npix = (size_t)w * (size_t)h;
    ft = (double *)malloc(sizeof *ft * (size_t)frames);
    if (!ft)
        die("frame times", PHONG_ERROR_OUT_OF_MEMORY);
    if (threads > 1 || tiles > 1) {
        if (pool_start(&pl, threads, tiles, &t, &s) != 0) {
            fprintf(stderr, "bench: cannot start %d threads\n", threads);
            return 1;
        }
        pp = &pl;
        pl.shared_counter = shared_counter;
        if (phases && !(pl.hist = (double *)malloc(sizeof *pl.hist * (size_t)frames *
                                                   (size_t)threads * PH_N)))
            die("phase times", PHONG_ERROR_OUT_OF_MEMORY);
        pl.hist_cap = frames;
    }

    /* the measured frames */
    n = time_frames(pp, &t, &s, 0u, warm, frames, maxms, ft);
    covered = count_covered(&t);
    cracks = count_cracks(&t);
    snprintf(who, sizeof who, "phong%s%s%s%s%s", spot || point ? "[" : "", spot ? "spot" : "",
             spot && point ? "," : "", point ? "point" : "", spot || point ? "]" : "");
    if (samples > 1) /* a field of the RESULT line of its own, after the name */
        snprintf(who + strlen(who), sizeof who - strlen(who), " samples=%d", samples);
    {
        double mn = 1e30, mx = 0.0, med;
        for (i = 0; i < n; i++) {
            mn = ft[i] < mn ? ft[i] : mn;
            mx = ft[i] > mx ? ft[i] : mx;
        }
        med = median(ft, n);
        printf("RESULT %s mode=%s seg=%d res=%dx%d tris=%d covered=%ld cracks=%ld frames=%d "
               "ms_med=%.3f ms_min=%.3f ms_max=%.3f Mpix_s=%.2f Mtri_s=%.3f\n",
               who, mode, seg, w, h, s.mesh.triangle_count * objects, covered, cracks, n, med, mn,
               mx, (double)covered / (med * 1e3),
               (double)s.mesh.triangle_count * objects / (med * 1e3));
        printf("CONFIG threads=%d tiles=%d compiler=\"%s\" isa=%s lanes=%d\n", threads, tiles,
               compiler(), phong_isa(), isa_lanes(phong_isa()));
        if (pp && pp->hist) {
            print_phases(pp);
            free(pp->hist);
            pp->hist = NULL;
        }
        fflush(stdout);

        if (out && (e = phong_write_ppm(out, &t)) != PHONG_OK)
            die(out, e);

        /* keep this image to compare the other paths with */
        ref8 = (unsigned char *)malloc(npix * 4);
        refz = (float *)malloc(npix * sizeof *refz);
        if (!ref8 || !refz)
            die("reference image", PHONG_ERROR_OUT_OF_MEMORY);
        memcpy(ref8, t.rgba8, npix * 4);
        memcpy(refz, t.depth, npix * sizeof *refz);

        if (extra) {
            double gmed, setup, full, clr;
            int gn, k;
            /* the general kernel, same frames */
            gn = time_frames(pp, &t, &s, PHONG_GENERIC, warm, frames, maxms, ft);
            gmed = median(ft, gn);
            printf("GENERIC ms_med=%.3f special_ms_med=%.3f ratio=%.3f identical=%s\n", gmed, med,
                   gmed / med,
                   !memcmp(ref8, t.rgba8, npix * 4) && !memcmp(refz, t.depth, npix * sizeof *refz)
                       ? "yes"
                       : "NO");

            /* setup versus spans: one thread, draw only; the clear is untimed */
            {
                phong_render full_r = s.r, tiny_r = s.r;
                full_r.scratch = tiny_r.scratch = bench_scratch[0];
                full_r.scratch_bytes = tiny_r.scratch_bytes = bench_scratch_bytes;
                double *fs = (double *)malloc(sizeof *fs * (size_t)frames);
                if (!fs)
                    die("split", PHONG_ERROR_OUT_OF_MEMORY);
                tiny_r.x0 = 0;
                tiny_r.y0 = 0;
                tiny_r.x1 = 1;
                tiny_r.y1 = 1;
                for (k = -warm; k < frames; k++) {
                    double t0, t1, t2;
                    phong_target_clear(&t, phong_v3(0.0f, 0.0f, 0.0f), 1.0f);
                    t0 = now_ms();
                    e = phong_draw(&t, &s.mesh, &s.mat, &s.env, &full_r, NULL);
                    t1 = now_ms();
                    if (e == PHONG_OK)
                        e = phong_draw(&t, &s.mesh, &s.mat, &s.env, &tiny_r, NULL);
                    t2 = now_ms();
                    if (e != PHONG_OK)
                        die("split draw", e);
                    if (k >= 0) {
                        ft[k] = t1 - t0;
                        fs[k] = t2 - t1;
                    }
                }
                full = median(ft, frames);
                setup = median(fs, frames);
                free(fs);
                printf("SPLIT threads=1 draw_ms=%.3f setup_ms=%.3f spans_ms=%.3f setup_pct=%.1f\n",
                       full, setup, full - setup, 100.0 * setup / full);
            }

            /* the floor: clearing colour and depth */
            for (k = -warm; k < frames; k++) {
                double t0 = now_ms();
                phong_target_clear(&t, phong_v3(0.0f, 0.0f, 0.0f), 1.0f);
                if (k >= 0)
                    ft[k] = now_ms() - t0;
            }
            clr = median(ft, frames);
            printf("FLOOR clear_ms=%.3f Gpix_s=%.3f GB_s=%.2f frame_over_clear=%.1f\n", clr,
                   (double)npix / (clr * 1e6), (double)npix * 8.0 / (clr * 1e6), med / clr);

            /* the cost of the samples: frames against one-sample frames, interleaved */
            if (samples > 1) {
                phong_target one;
                double *f1 = (double *)malloc(sizeof *f1 * (size_t)frames), ms, m1;
                if (!f1 || phong_target_create(&one, w, h, PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH))
                    die("one-sample target", PHONG_ERROR_OUT_OF_MEMORY);
                for (k = -warm; k < frames; k++) {
                    double t0 = now_ms(), tm;
                    if ((e = frame(pp, &t, &s, 0u)) != PHONG_OK)
                        die("phong_draw", e);
                    tm = now_ms();
                    if ((e = frame(pp, &one, &s, 0u)) != PHONG_OK)
                        die("phong_draw", e);
                    if (k >= 0) {
                        ft[k] = tm - t0;
                        f1[k] = now_ms() - tm;
                    }
                }
                ms = median(ft, frames);
                m1 = median(f1, frames);
                printf("SAMPLES n=%d ms_med=%.3f one_ms_med=%.3f ratio=%.3f\n", samples, ms, m1,
                       ms / m1);
                free(f1);
                phong_target_destroy(&one);
            }
        }
    }

    /* one thread against T threads, bit for bit */
    if (check) {
        pool cp;
        int ct = threads > 1 ? threads : 2, ctiles = tiles > ct ? tiles : ct;
        long d8 = 0, dz = 0;
        size_t k;
        if ((e = frame(NULL, &t, &s, 0u)) != PHONG_OK)
            die("check draw", e);
        memcpy(ref8, t.rgba8, npix * 4);
        memcpy(refz, t.depth, npix * sizeof *refz);
        memset(t.rgba8, 0x5a, npix * 4); /* the tiles must clear everything themselves */
        memset(t.depth, 0x5a, npix * sizeof *t.depth);
        if (pp) {
            e = frame(pp, &t, &s, 0u);
        } else {
            if (pool_start(&cp, ct, ctiles, &t, &s) != 0) {
                fprintf(stderr, "bench: cannot start %d threads\n", ct);
                return 1;
            }
            e = frame(&cp, &t, &s, 0u);
            pool_stop(&cp);
        }
        if (e != PHONG_OK)
            die("check draw", e);
        for (k = 0; k < npix; k++) {
            d8 += memcmp(ref8 + 4 * k, t.rgba8 + 4 * k, 4) != 0;
            dz += memcmp(refz + k, t.depth + k, sizeof *refz) != 0;
        }
        printf("CHECK threads=1 vs threads=%d tiles=%d rgba8_diff=%ld depth_diff=%ld %s\n",
               pp ? threads : ct, pp ? tiles : ctiles, d8, dz, d8 || dz ? "FAIL" : "identical");
        check = d8 || dz ? 2 : 1;
    }

    if (pp)
        pool_stop(pp);
    free(ref8);
    free(refz);
    free(ft);
    for (i = 0; i < threads; i++)
        free(bench_scratch[i]);
    scene_free(&s);
    phong_target_destroy(&t);
    return check == 2;
}
