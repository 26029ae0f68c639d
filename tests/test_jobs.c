/* test_jobs.c - the staged draw (phong_job_*): for every split into parts,
 * tile size, tile order and thread count, the pixels, depth and counters are
 * bit-identical to one whole-frame phong_draw; several jobs into one target
 * compose like draws one after another; a frame loop with caller memory
 * allocates nothing; bad arguments are errors that write nothing.
 *
 * The reference for every comparison is phong_draw itself (it runs the same
 * stages fused on one thread), so these tests say "any split gives the same
 * bits"; what the bits should be is test_raster's and test_shading's job. */
#define _POSIX_C_SOURCE 200809L /* pthread barriers */
#include <pthread.h>
#include <stdlib.h>

/* Counts the library's allocations, to hold "caller memory: no allocation". */
static long g_allocs;
static void *count_malloc(size_t n) {
    g_allocs++;
    return malloc(n);
}
#define PHONG_MALLOC(n) count_malloc(n)
#define PHONG_FREE(p)   free(p)
#define PHONG_IMPLEMENTATION
#include "test_util.h"

#define W 100 /* not a multiple of any tile size used */
#define H 70

/* ---- scenes ------------------------------------------------------------------------------- */

typedef struct scene {
    const char *name;
    const phong_mesh *mesh;
    phong_material mat;
    phong_lighting env;
    phong_render r;
} scene;

typedef struct world {
    phong_mesh sphere, plane, cube, bare, stack;
    phong_light lights[3];
    phong_vec3 *colors;
    scene sc[16];
    int n;
} world;

/* Many screen-filling triangles: each tile's bin needs several blocks, more
 * than a part's arena holds, so the tiles fall back to testing every triangle. */
static void make_stack(phong_mesh *m) {
    int k;
    memset(m, 0, sizeof *m);
    m->vertex_count = 4 * 20;
    m->triangle_count = 2 * 20;
    m->positions = (phong_vec3 *)malloc(sizeof(phong_vec3) * 80);
    m->normals = (phong_vec3 *)malloc(sizeof(phong_vec3) * 80);
    m->indices = (unsigned *)malloc(sizeof(unsigned) * 120);
    assert_non_null(m->positions);
    assert_non_null(m->normals);
    assert_non_null(m->indices);
    for (k = 0; k < 20; k++) {
        float z = -0.9f + 0.09f * (float)k, s = 1.2f - 0.01f * (float)k;
        unsigned b = (unsigned)(4 * k), *q = m->indices + 6 * k;
        m->positions[b] = phong_v3(-s, -s, z);
        m->positions[b + 1] = phong_v3(s, -s, z);
        m->positions[b + 2] = phong_v3(s, s, z);
        m->positions[b + 3] = phong_v3(-s, s, z);
        m->normals[b] = m->normals[b + 1] = m->normals[b + 2] = m->normals[b + 3] =
            phong_normalize(phong_v3(0.2f * (float)(k % 3), 0.1f, 1.0f));
        q[0] = b;
        q[1] = b + 1;
        q[2] = b + 2;
        q[3] = b;
        q[4] = b + 2;
        q[5] = b + 3;
    }
}

static scene *add(world *w, const char *name, const phong_mesh *m, phong_shading shading) {
    scene *s = &w->sc[w->n++];
    memset(s, 0, sizeof *s);
    s->name = name;
    s->mesh = m;
    s->mat = mat_make(phong_v3(0.7f, 0.4f, 0.3f), phong_v3(1, 0.9f, 0.8f), 12.0f, 0.3f, 0.6f, 0.5f);
    s->env.ambient = phong_v3(0.15f, 0.15f, 0.2f);
    s->env.lights = w->lights;
    s->env.light_count = 3;
    s->r.shading = shading;
    s->r.view =
        phong_mat4_look_at(phong_v3(0.5f, 0.8f, 3.0f), phong_v3(0, 0, 0), phong_v3(0, 1, 0));
    s->r.projection = phong_mat4_perspective(0.9f, (float)W / (float)H, 0.5f, 20.0f);
    return s;
}

static void world_make(world *w) {
    int i;
    scene *s;
    memset(w, 0, sizeof *w);
    assert_int_equal(phong_mesh_sphere(&w->sphere, 16, 8), PHONG_OK);
    assert_int_equal(phong_mesh_plane(&w->plane, 3, 3), PHONG_OK);
    assert_int_equal(phong_mesh_cube(&w->cube), PHONG_OK);
    assert_int_equal(phong_mesh_sphere(&w->bare, 12, 6), PHONG_OK);
    make_stack(&w->stack);
    PHONG_FREE(w->bare.normals); /* drawn with normals made by the draw */
    w->bare.normals = NULL;
    w->colors = (phong_vec3 *)malloc(sizeof(phong_vec3) * (size_t)w->sphere.vertex_count);
    assert_non_null(w->colors);
    for (i = 0; i < w->sphere.vertex_count; i++)
        w->colors[i] = phong_v3(0.5f + 0.5f * w->sphere.positions[i].x,
                                0.5f + 0.5f * w->sphere.positions[i].y, 0.3f);
    w->lights[0] = phong_light_directional(phong_v3(1, 1.5f, 2), phong_v3(1, 1, 1), 1.0f);
    w->lights[1] = phong_light_attenuated_quadratic(phong_v3(-1.5f, 1.0f, 2.0f), 0.5f, 0.2f, 0.1f,
                                                    phong_v3(0.9f, 0.8f, 1), 1.2f);
    w->lights[2] = phong_light_spot(phong_v3(1.5f, 2.0f, 1.5f), phong_v3(-1.5f, -2.0f, -1.5f), 6.0f,
                                    phong_v3(1, 0.7f, 0.5f), 1.5f);
    w->lights[2].beam |= PHONG_BEAM_CONE;
    w->lights[2].cone_angle = 0.5f;
    add(w, "sphere flat", &w->sphere, PHONG_SHADING_FLAT);
    add(w, "sphere gouraud", &w->sphere, PHONG_SHADING_GOURAUD);
    add(w, "sphere phong", &w->sphere, PHONG_SHADING_PHONG);
    s = add(w, "sphere phong, culled, blinn, two-sided", &w->sphere, PHONG_SHADING_PHONG);
    s->r.cull = PHONG_CULL_BACK;
    s->env.specular = PHONG_SPECULAR_BLINN;
    s->env.two_sided = 1;
    s = add(w, "sphere, vertex colours, affine", &w->sphere, PHONG_SHADING_GOURAUD);
    s->r.flags = PHONG_AFFINE;
    s = add(w, "plane crossing the near plane", &w->plane, PHONG_SHADING_PHONG);
    s->r.model = phong_mat4_mul(phong_mat4_rotate(-1.3f, phong_v3(1, 0, 0)),
                                phong_mat4_scale(phong_v3(6, 6, 1)));
    s->r.view = phong_mat4_translate(phong_v3(0, -0.4f, -0.3f));
    s = add(w, "cube, scissor, front culled", &w->cube, PHONG_SHADING_FLAT);
    s->r.cull = PHONG_CULL_FRONT;
    s->r.x0 = 13;
    s->r.y0 = 9;
    s->r.x1 = 81;
    s->r.y1 = 52;
    add(w, "sphere without normals", &w->bare, PHONG_SHADING_PHONG);
    s = add(w, "twenty stacked screen-filling quads", &w->stack, PHONG_SHADING_GOURAUD);
    s->r.view = phong_mat4_identity();
    s->r.projection = phong_mat4_identity();
    s = add(w, "stacked quads, no depth test", &w->stack, PHONG_SHADING_FLAT);
    s->r.view = phong_mat4_identity();
    s->r.projection = phong_mat4_identity();
    s->r.flags = PHONG_NO_DEPTH_TEST;
}

static void world_free(world *w) {
    phong_mesh_free(&w->sphere);
    phong_mesh_free(&w->plane);
    phong_mesh_free(&w->cube);
    phong_mesh_free(&w->bare);
    phong_mesh_free(&w->stack);
    free(w->colors);
}

/* The vertex-colour scene borrows the sphere with colours for its draw. */
static const phong_mesh *mesh_for(world *w, const scene *s, phong_mesh *tmp) {
    if (strstr(s->name, "vertex colours")) {
        *tmp = *s->mesh;
        tmp->colors = w->colors;
        return tmp;
    }
    return s->mesh;
}

/* ---- running a job ------------------------------------------------------------------------ */

typedef struct split {
    int parts, tw, th, threads;
    unsigned seed; /* 0: parts and tiles in index order; else a shuffled order */
    int next;      /* parts and tiles taken with phong_job_next (the seed unused) */
} split;

static unsigned lcg(unsigned *s) {
    *s = *s * 1103515245u + 12345u;
    return *s >> 8;
}

static void shuffle(int *v, int n, unsigned seed) {
    int i;
    for (i = 0; i < n; i++)
        v[i] = i;
    if (!seed)
        return;
    for (i = n - 1; i > 0; i--) {
        int j = (int)(lcg(&seed) % (unsigned)(i + 1)), t = v[i];
        v[i] = v[j];
        v[j] = t;
    }
}

typedef struct crew {
    phong_job **jobs;
    int njobs, id, threads, nparts, ntiles, next;
    const int *part_order, *tile_order;
    pthread_barrier_t *bar;
    int bad; /* a call that did not return PHONG_OK */
} crew;

/* With phong_job_next: what the first job hands thread c->id in each phase,
 * run on every job in submission order. */
static void crew_next(crew *c) {
    int k, j;
    while ((k = phong_job_next(c->jobs[0], PHONG_JOB_VERTICES, c->id)) >= 0)
        for (j = 0; j < c->njobs; j++)
            c->bad |= phong_job_vertices(c->jobs[j], k) != PHONG_OK;
    pthread_barrier_wait(c->bar);
    while ((k = phong_job_next(c->jobs[0], PHONG_JOB_TRIANGLES, c->id)) >= 0)
        for (j = 0; j < c->njobs; j++)
            c->bad |= phong_job_triangles(c->jobs[j], k) != PHONG_OK;
    pthread_barrier_wait(c->bar);
    while ((k = phong_job_next(c->jobs[0], PHONG_JOB_TILES, c->id)) >= 0)
        for (j = 0; j < c->njobs; j++)
            c->bad |= phong_job_tile(c->jobs[j], k) != PHONG_OK;
}

/* One thread's share of every phase: parts and tiles id, id + threads, ... in
 * the shuffled order (or as phong_job_next hands them out); tile i of each
 * job in submission order. */
static void *crew_run(void *arg) {
    crew *c = (crew *)arg;
    int k, j;
    if (c->next) {
        crew_next(c);
        return NULL;
    }
    for (k = c->id; k < c->nparts; k += c->threads)
        for (j = 0; j < c->njobs; j++)
            c->bad |= phong_job_vertices(c->jobs[j], c->part_order[k]) != PHONG_OK;
    pthread_barrier_wait(c->bar);
    for (k = c->id; k < c->nparts; k += c->threads)
        for (j = 0; j < c->njobs; j++)
            c->bad |= phong_job_triangles(c->jobs[j], c->part_order[k]) != PHONG_OK;
    pthread_barrier_wait(c->bar);
    for (k = c->id; k < c->ntiles; k += c->threads)
        for (j = 0; j < c->njobs; j++)
            c->bad |= phong_job_tile(c->jobs[j], c->tile_order[k]) != PHONG_OK;
    return NULL;
}

/* Runs the jobs (begun with the same split) on sp.threads threads. */
static void run_jobs(phong_job **jobs, int njobs, split sp) {
    int nparts = phong_job_part_count(jobs[0]), ntiles = phong_job_tile_count(jobs[0]), i;
    int *po = (int *)malloc(sizeof(int) * (size_t)nparts);
    int *to = (int *)malloc(sizeof(int) * (size_t)ntiles);
    crew c[8];
    pthread_t th[8];
    pthread_barrier_t bar;
    assert_true(sp.threads >= 1 && sp.threads <= 8);
    assert_non_null(po);
    assert_non_null(to);
    shuffle(po, nparts, sp.seed);
    shuffle(to, ntiles, sp.seed ? sp.seed + 7u : 0u);
    assert_int_equal(pthread_barrier_init(&bar, NULL, (unsigned)sp.threads), 0);
    for (i = 0; i < sp.threads; i++) {
        c[i].jobs = jobs;
        c[i].njobs = njobs;
        c[i].id = i;
        c[i].threads = sp.threads;
        c[i].nparts = nparts;
        c[i].ntiles = ntiles;
        c[i].next = sp.next;
        c[i].part_order = po;
        c[i].tile_order = to;
        c[i].bar = &bar;
        c[i].bad = 0;
        if (i > 0)
            assert_int_equal(pthread_create(&th[i], NULL, crew_run, &c[i]), 0);
    }
    crew_run(&c[0]);
    for (i = 1; i < sp.threads; i++)
        pthread_join(th[i], NULL);
    for (i = 0; i < sp.threads; i++)
        assert_int_equal(c[i].bad, 0);
    pthread_barrier_destroy(&bar);
    free(po);
    free(to);
}

static phong_job_desc desc_of(split sp) {
    phong_job_desc d;
    memset(&d, 0, sizeof d);
    d.parts = sp.parts;
    d.tile_width = sp.tw;
    d.tile_height = sp.th;
    d.threads = sp.next ? sp.threads : 0;
    return d;
}

/* ---- comparing ---------------------------------------------------------------------------- */

static void target_fill(phong_target *t) {
    assert_int_equal(
        phong_target_create(t, W, H, PHONG_BUFFER_RGB | PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH),
        PHONG_OK);
    phong_target_clear(t, phong_v3(0.05f, 0.1f, 0.2f), 1.0f);
}

static void assert_same_image(const phong_target *a, const phong_target *b, const char *what,
                              split sp) {
    size_t n = (size_t)W * H;
    if (memcmp(a->rgb, b->rgb, n * 3 * sizeof(float)) || memcmp(a->rgba8, b->rgba8, n * 4) ||
        memcmp(a->depth, b->depth, n * sizeof(float))) {
        print_error("%s: parts %d, tiles %dx%d, %d threads, seed %u: not the same bits\n", what,
                    sp.parts, sp.tw, sp.th, sp.threads, sp.seed);
        fail();
    }
}

static void assert_same_stats(const phong_stats *a, const phong_stats *b) {
    assert_int_equal(a->triangles, b->triangles);
    assert_int_equal(a->culled, b->culled);
    assert_int_equal(a->clipped, b->clipped);
    assert_int_equal(a->degenerate, b->degenerate);
    assert_int_equal(a->non_finite, b->non_finite);
    assert_int_equal(a->pixels, b->pixels);
    assert_int_equal(a->imprecise, b->imprecise);
}

/* Runs a begun job (drawing into got) under sp and ends it: its pixels and
 * counters must be ref's and want's; got is destroyed. */
static void finish_against(phong_job *job, phong_target *got, const phong_target *ref,
                           const phong_stats *want, const char *what, split sp) {
    phong_stats st;
    memset(&st, 0, sizeof st);
    run_jobs(&job, 1, sp);
    phong_job_end(job, &st);
    assert_same_image(ref, got, what, sp);
    assert_same_stats(&st, want);
    phong_target_destroy(got);
}

static const split k_splits[] = {
    {1, 0, 0, 1, 0, 0},
    {1, 16, 16, 1, 5, 0},
    {2, 16, 16, 2, 0, 0},
    {3, 32, 32, 3, 11, 0},
    {7, 16, 16, 7, 3, 0},
    {7, 256, 256, 7, 9, 0},
    {2, 100, 8, 2, 4, 0},
    {3, 17, 23, 3, 21, 0},
    {5, 64, 64, 2, 13, 0},
    {1, 256, 256, 1, 0, 0},
    {4, 1, 70, 3, 8, 0},
    {PHONG_MAX_PARTS, 48, 20, 7, 2, 0},
    {3, 16, 16, 3, 0, 1},
    {8, 100, 4, 2, 0, 1},
    {5, 32, 8, 8, 0, 1},
    {1, 0, 0, 4, 0, 1},
    /* bands of the full width, down to one row (the band of a row by a multiply) */
    {2, 0, 1, 2, 0, 0},
    {3, 0, 3, 2, 7, 1},
    {1, 0, 7, 1, 0, 0},
    {4, 0, 16, 2, 5, 1},
};

/* Every scene under every split against phong_draw. */
static void test_jobs_match_draw(void **state) {
    world w;
    int i, k;
    (void)state;
    world_make(&w);
    for (i = 0; i < w.n; i++) {
        const scene *s = &w.sc[i];
        phong_mesh tmp;
        const phong_mesh *m = mesh_for(&w, s, &tmp);
        phong_target ref;
        phong_stats want;
        long lit = 0;
        size_t p;
        target_fill(&ref);
        memset(&want, 0, sizeof want);
        assert_int_equal(phong_draw(&ref, m, &s->mat, &s->env, &s->r, &want), PHONG_OK);
        for (p = 0; p < (size_t)W * H; p++)
            lit += ref.depth[p] < 1.0f || strstr(s->name, "no depth");
        assert_true(lit > 400); /* the comparison is about a real image */
        for (k = 0; k < (int)(sizeof k_splits / sizeof k_splits[0]); k++) {
            split sp = k_splits[k];
            phong_job_desc d = desc_of(sp);
            phong_target got;
            phong_job *job;
            target_fill(&got);
            assert_int_equal(phong_job_begin(&job, &got, m, &s->mat, &s->env, &s->r, &d), PHONG_OK);
            finish_against(job, &got, &ref, &want, s->name, sp);
        }
        phong_target_destroy(&ref);
    }
    world_free(&w);
}

/* A frame of three objects: tile i of each job in order equals three draws in order. */
static void test_jobs_compose(void **state) {
    world w;
    int k;
    (void)state;
    world_make(&w);
    for (k = 0; k < (int)(sizeof k_splits / sizeof k_splits[0]); k++) {
        const scene *objs[3];
        phong_job *jobs[3];
        phong_target ref, got;
        phong_stats want, st;
        split sp = k_splits[k];
        phong_job_desc d = desc_of(sp);
        int j;
        objs[0] = &w.sc[2]; /* sphere, Phong */
        objs[1] = &w.sc[5]; /* the plane through the near plane */
        objs[2] = &w.sc[6]; /* the cube in its scissor */
        target_fill(&ref);
        target_fill(&got);
        memset(&want, 0, sizeof want);
        memset(&st, 0, sizeof st);
        for (j = 0; j < 3; j++) {
            assert_int_equal(
                phong_draw(&ref, objs[j]->mesh, &objs[j]->mat, &objs[j]->env, &objs[j]->r, &want),
                PHONG_OK);
            assert_int_equal(phong_job_begin(&jobs[j], &got, objs[j]->mesh, &objs[j]->mat,
                                             &objs[j]->env, &objs[j]->r, &d),
                             PHONG_OK);
        }
        run_jobs(jobs, 3, sp);
        for (j = 0; j < 3; j++)
            phong_job_end(jobs[j], &st);
        assert_same_image(&ref, &got, "three objects", sp);
        assert_same_stats(&st, &want);
        phong_target_destroy(&ref);
        phong_target_destroy(&got);
    }
    world_free(&w);
}

/* A render state's model matrix: all 0 means the identity. */
static phong_mat4 model_of(const phong_render *r) {
    int k;
    for (k = 0; k < 16; k++)
        if (r->model.m[k] != 0.0f)
            return r->model;
    return phong_mat4_identity();
}

/* The objects of a frame job for every scene in order, each a little nearer
 * the camera than the one before (so each writes pixels over the others),
 * with an object of an empty scissor and one of no triangles among them. */
static int frame_objects(world *w, phong_object *o, phong_mesh *tmp, phong_render *rr,
                         const phong_mesh *none) {
    int i, n = 0;
    for (i = 0; i < w->n; i++) {
        const scene *s = &w->sc[i];
        rr[i] = s->r;
        rr[i].model =
            phong_mat4_mul(phong_mat4_translate(phong_v3(0, 0, 0.03f * (float)i)), model_of(&s->r));
        o[n].mesh = mesh_for(w, s, tmp);
        o[n].material = &s->mat;
        o[n].lighting = &s->env;
        o[n].render = &rr[i];
        n++;
        if (i == 2) { /* the Phong sphere again, in a scissor of no pixels */
            rr[19] = rr[i];
            rr[19].x0 = rr[19].x1 = 40;
            rr[19].y1 = H;
            o[n] = o[n - 1];
            o[n++].render = &rr[19];
        }
        if (i == 5) { /* and a mesh of nothing */
            o[n] = o[n - 1];
            o[n++].mesh = none;
        }
    }
    return n;
}

/* One job for a whole frame (phong_job_begin_frame): every scene's object
 * in one job under every split gives the pixels and counters of phong_draw
 * called for each object in turn. */
static void test_jobs_frame(void **state) {
    world w;
    phong_object o[20];
    phong_mesh tmp, none;
    phong_render rr[20];
    phong_target ref;
    phong_stats want;
    int n, j, k;
    (void)state;
    world_make(&w);
    memset(&none, 0, sizeof none);
    assert_true(w.n < 19);
    n = frame_objects(&w, o, &tmp, rr, &none);
    target_fill(&ref);
    memset(&want, 0, sizeof want);
    for (j = 0; j < n; j++)
        assert_int_equal(
            phong_draw(&ref, o[j].mesh, o[j].material, o[j].lighting, o[j].render, &want),
            PHONG_OK);
    for (k = 0; k < (int)(sizeof k_splits / sizeof k_splits[0]); k++) {
        split sp = k_splits[k];
        phong_job_desc d = desc_of(sp);
        phong_target got;
        phong_job *job;
        target_fill(&got);
        assert_true(phong_job_frame_bytes(&got, o, n, &d) > 0);
        assert_int_equal(phong_job_begin_frame(&job, &got, o, n, &d), PHONG_OK);
        finish_against(job, &got, &ref, &want, "one job for the frame", sp);
    }
    phong_target_destroy(&ref);
    world_free(&w);
}

/* A frame job in memory of phong_job_frame_bytes() allocates nothing (its
 * objects have normals); bad arguments are errors that write nothing. */
static void test_jobs_frame_memory_errors(void **state) {
    world w;
    phong_object o[3], bad[3];
    phong_target ref, got;
    phong_mesh broken;
    unsigned idx[3] = {0, 1, 999};
    split sp = {4, 100, 8, 3, 0, 1};
    phong_job_desc d = desc_of(sp);
    phong_job *job;
    long before;
    int j;
    (void)state;
    world_make(&w);
    for (j = 0; j < 3; j++) {
        const scene *s = &w.sc[j == 1 ? 5 : 2 * j];
        o[j].mesh = s->mesh;
        o[j].material = &s->mat;
        o[j].lighting = &s->env;
        o[j].render = &s->r;
    }
    target_fill(&ref);
    target_fill(&got);
    for (j = 0; j < 3; j++)
        assert_int_equal(
            phong_draw(&ref, o[j].mesh, o[j].material, o[j].lighting, o[j].render, NULL), PHONG_OK);
    d.memory_bytes = phong_job_frame_bytes(&got, o, 3, &d);
    d.memory = malloc(d.memory_bytes);
    assert_non_null(d.memory);
    before = g_allocs;
    assert_int_equal(phong_job_begin_frame(&job, &got, o, 3, &d), PHONG_OK);
    assert_ptr_equal(job, d.memory);
    run_jobs(&job, 1, sp);
    phong_job_end(job, NULL);
    assert_int_equal(g_allocs, before);
    assert_same_image(&ref, &got, "frame job in caller memory", sp);
    /* errors: nothing written, *job NULL */
    memcpy(bad, o, sizeof o);
    broken = *o[1].mesh;
    broken.indices = idx;
    broken.triangle_count = 1;
    bad[1].mesh = &broken;
    job = (phong_job *)&d;
    assert_int_equal(phong_job_begin_frame(&job, &got, bad, 3, &d), PHONG_ERROR_BAD_INDEX);
    assert_null(job);
    bad[1] = o[1];
    bad[2].lighting = NULL;
    assert_int_equal(phong_job_begin_frame(&job, &got, bad, 3, &d), PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_job_frame_bytes(&got, bad, 3, &d), 0);
    assert_int_equal(phong_job_begin_frame(&job, &got, o, 0, &d), PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_job_begin_frame(&job, &got, NULL, 3, &d), PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_job_begin_frame(NULL, &got, o, 3, &d), PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_job_frame_bytes(&got, o, 0, &d), 0);
    assert_int_equal(phong_job_frame_bytes(NULL, o, 3, &d), 0);
    assert_same_image(&ref, &got, "after the refused frame jobs", sp);
    free(d.memory);
    phong_target_destroy(&ref);
    phong_target_destroy(&got);
    world_free(&w);
}

/* A frame loop with memory of phong_job_bytes() allocates nothing, and the
 * memory can be reused frame after frame. */
static void test_jobs_caller_memory(void **state) {
    world w;
    phong_target ref, got;
    split sp = {3, 32, 16, 2, 6, 0};
    phong_job_desc d = desc_of(sp);
    const scene *s;
    int frame;
    (void)state;
    world_make(&w);
    s = &w.sc[2];
    target_fill(&ref);
    target_fill(&got);
    assert_int_equal(phong_draw(&ref, s->mesh, &s->mat, &s->env, &s->r, NULL), PHONG_OK);
    d.memory_bytes = phong_job_bytes(&got, s->mesh, s->env.light_count, &d);
    assert_true(d.memory_bytes > 0);
    d.memory = malloc(d.memory_bytes);
    assert_non_null(d.memory);
    for (frame = 0; frame < 3; frame++) {
        phong_job *job;
        long before = g_allocs;
        phong_target_clear(&got, phong_v3(0.05f, 0.1f, 0.2f), 1.0f);
        assert_int_equal(phong_job_begin(&job, &got, s->mesh, &s->mat, &s->env, &s->r, &d),
                         PHONG_OK);
        assert_ptr_equal(job, d.memory); /* the job lives in the caller's memory */
        run_jobs(&job, 1, sp);
        phong_job_end(job, NULL);
        assert_int_equal(g_allocs, before);
        assert_same_image(&ref, &got, "caller memory", sp);
    }
    /* one byte short: the job allocates its own and gives the same pixels */
    d.memory_bytes -= 1;
    {
        phong_job *job;
        long before = g_allocs;
        phong_target_clear(&got, phong_v3(0.05f, 0.1f, 0.2f), 1.0f);
        assert_int_equal(phong_job_begin(&job, &got, s->mesh, &s->mat, &s->env, &s->r, &d),
                         PHONG_OK);
        assert_true(job != d.memory);
        run_jobs(&job, 1, sp);
        phong_job_end(job, NULL);
        assert_int_equal(g_allocs, before + 1);
        assert_same_image(&ref, &got, "memory one byte short", sp);
    }
    free(d.memory);
    phong_target_destroy(&ref);
    phong_target_destroy(&got);
    world_free(&w);
}

/* Bad arguments: an error, *job NULL, nothing written. */
static void test_jobs_errors(void **state) {
    world w;
    phong_target t;
    phong_job *job = (phong_job *)&t;
    phong_job_desc d;
    const scene *s;
    unsigned char *before;
    size_t n = (size_t)W * H * 4;
    (void)state;
    world_make(&w);
    s = &w.sc[2];
    target_fill(&t);
    before = (unsigned char *)malloc(n);
    assert_non_null(before);
    memcpy(before, t.rgba8, n);
    memset(&d, 0, sizeof d);
    assert_int_equal(phong_job_begin(NULL, &t, s->mesh, &s->mat, &s->env, &s->r, &d),
                     PHONG_ERROR_INVALID_ARGUMENT);
    d.tile_width = -1;
    assert_int_equal(phong_job_begin(&job, &t, s->mesh, &s->mat, &s->env, &s->r, &d),
                     PHONG_ERROR_INVALID_ARGUMENT);
    assert_null(job);
    assert_int_equal(phong_job_bytes(&t, s->mesh, 3, &d), 0);
    d.tile_width = 0;
    d.parts = PHONG_MAX_PARTS + 1;
    assert_int_equal(phong_job_begin(&job, &t, s->mesh, &s->mat, &s->env, &s->r, &d),
                     PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_job_bytes(&t, s->mesh, 3, &d), 0);
    d.parts = 2;
    assert_int_equal(phong_job_bytes(&t, s->mesh, -1, &d), 0);
    assert_int_equal(phong_job_bytes(&t, NULL, 3, &d), 0);
    assert_int_equal(phong_job_bytes(NULL, s->mesh, 3, &d), 0);
    assert_int_equal(phong_job_begin(&job, &t, s->mesh, NULL, &s->env, &s->r, &d),
                     PHONG_ERROR_INVALID_ARGUMENT);
    assert_null(job);
    /* out-of-range parts and tiles are refused, in range they work */
    assert_int_equal(phong_job_begin(&job, &t, s->mesh, &s->mat, &s->env, &s->r, &d), PHONG_OK);
    assert_int_equal(phong_job_vertices(job, 2), PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_job_vertices(job, -1), PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_job_triangles(job, 2), PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_job_tile(job, 1), PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_job_tile(job, -1), PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_job_vertices(NULL, 0), PHONG_ERROR_INVALID_ARGUMENT);
    assert_int_equal(phong_job_tile_count(NULL), 0);
    assert_int_equal(memcmp(before, t.rgba8, n), 0);
    phong_job_end(job, NULL);
    phong_job_end(NULL, NULL);
    free(before);
    phong_target_destroy(&t);
    world_free(&w);
}

/* Phases out of order, in caller memory that starts all 0 and all 0x01: each
 * early call is refused and changes no pixel (no endless walk of bins that
 * were never built), the job then runs in order to phong_draw's pixels, and
 * after phong_job_end every call is refused. */
static void test_jobs_phase_order(void **state) {
    static const unsigned char fills[] = {0x00, 0x01};
    world w;
    phong_target ref, t;
    phong_job *job;
    phong_job_desc d;
    const scene *s;
    unsigned char *before;
    size_t n = (size_t)W * H * 4;
    int f, k;
    (void)state;
    world_make(&w);
    s = &w.sc[2];
    target_fill(&ref);
    assert_int_equal(phong_draw(&ref, s->mesh, &s->mat, &s->env, &s->r, NULL), PHONG_OK);
    before = (unsigned char *)malloc(n);
    assert_non_null(before);
    for (f = 0; f < 2; f++) {
        memset(&d, 0, sizeof d);
        d.parts = 2;
        d.tile_width = W / 2;
        d.memory_bytes = phong_job_bytes(&ref, s->mesh, s->env.light_count, &d);
        d.memory = malloc(d.memory_bytes);
        assert_non_null(d.memory);
        memset(d.memory, fills[f], d.memory_bytes);
        target_fill(&t);
        memcpy(before, t.rgba8, n);
        assert_int_equal(phong_job_begin(&job, &t, s->mesh, &s->mat, &s->env, &s->r, &d), PHONG_OK);
        assert_ptr_equal(job, d.memory); /* in the caller's memory */
        assert_int_equal(phong_job_tile(job, 0), PHONG_ERROR_INVALID_ARGUMENT);
        assert_int_equal(phong_job_triangles(job, 0), PHONG_ERROR_INVALID_ARGUMENT);
        assert_int_equal(phong_job_vertices(job, 0), PHONG_OK);
        assert_int_equal(phong_job_triangles(job, 0), PHONG_ERROR_INVALID_ARGUMENT); /* part 1 */
        assert_int_equal(phong_job_vertices(job, 1), PHONG_OK);
        assert_int_equal(phong_job_triangles(job, 1), PHONG_OK);
        assert_int_equal(phong_job_tile(job, 0), PHONG_ERROR_INVALID_ARGUMENT); /* part 0 */
        assert_int_equal(phong_job_vertices(job, 0), PHONG_ERROR_INVALID_ARGUMENT);
        assert_int_equal(memcmp(before, t.rgba8, n), 0);
        assert_int_equal(phong_job_triangles(job, 0), PHONG_OK);
        for (k = 0; k < phong_job_tile_count(job); k++)
            assert_int_equal(phong_job_tile(job, k), PHONG_OK);
        phong_job_end(job, NULL);
        {
            split sp = {2, W / 2, 0, 1, 0, 0};
            assert_same_image(&ref, &t, "phases out of order first", sp);
        }
        assert_int_equal(phong_job_tile(job, 0), PHONG_ERROR_INVALID_ARGUMENT);
        assert_int_equal(phong_job_triangles(job, 0), PHONG_ERROR_INVALID_ARGUMENT);
        assert_int_equal(phong_job_vertices(job, 0), PHONG_ERROR_INVALID_ARGUMENT);
        phong_job_end(job, NULL); /* a second end does nothing */
        free(d.memory);
        phong_target_destroy(&t);
    }
    free(before);
    phong_target_destroy(&ref);
    world_free(&w);
}

/* phong_job_next's order, worked out from its rule: thread k of T owns the
 * k-th of T equal runs (run k = [n k / T, n (k + 1) / T)) and takes it front
 * to back, then the last one of the run with the most left (the lowest
 * thread on a tie). Calls out of phase or with a bad thread hand out
 * nothing, and the tiles handed out in that order draw phong_draw's bits. */
static void test_jobs_next(void **state) {
    /* 5 parts, 3 threads: runs [0,1) [1,3) [3,5) */
    static const int vert_t2[] = {3, 4, 2, 0, 1, -1};
    /* round robin t0 t1 t2 t0 t1 t2: own fronts, then t0 steals t1's back
     * (2); t1 finds its front taken and steals t2's back (4); t2 finds none */
    static const int tri_rr[] = {0, 1, 3, 2, 4, -1};
    world w;
    phong_target ref, t;
    phong_job *job;
    phong_job_desc d;
    const scene *s;
    int k, seen[35], order[35], n = 0, left[3], from[3];
    (void)state;
    world_make(&w);
    s = &w.sc[2];
    target_fill(&ref);
    assert_int_equal(phong_draw(&ref, s->mesh, &s->mat, &s->env, &s->r, NULL), PHONG_OK);
    target_fill(&t);
    memset(&d, 0, sizeof d);
    d.parts = 5;
    d.threads = 3;
    d.tile_width = d.tile_height = 16; /* 7 x 5 tiles: runs [0,11) [11,23) [23,35) */
    assert_int_equal(phong_job_begin(&job, &t, s->mesh, &s->mat, &s->env, &s->r, &d), PHONG_OK);
    assert_int_equal(phong_job_next(job, PHONG_JOB_TRIANGLES, 0), -1); /* out of phase */
    assert_int_equal(phong_job_next(job, PHONG_JOB_TILES, 0), -1);
    assert_int_equal(phong_job_next(job, PHONG_JOB_VERTICES, 3), -1); /* no thread 3 */
    assert_int_equal(phong_job_next(job, PHONG_JOB_VERTICES, -1), -1);
    assert_int_equal(phong_job_next(job, (phong_job_phase)7, 0), -1);
    assert_int_equal(phong_job_next(NULL, PHONG_JOB_VERTICES, 0), -1);
    for (k = 0; k < 6; k++) {
        int part = phong_job_next(job, PHONG_JOB_VERTICES, 2);
        assert_int_equal(part, vert_t2[k]);
        if (part >= 0)
            assert_int_equal(phong_job_vertices(job, part), PHONG_OK);
    }
    assert_int_equal(phong_job_next(job, PHONG_JOB_VERTICES, 0), -1);
    for (k = 0; k < 6; k++) {
        int part = phong_job_next(job, PHONG_JOB_TRIANGLES, k % 3);
        assert_int_equal(part, tri_rr[k]);
        if (part >= 0)
            assert_int_equal(phong_job_triangles(job, part), PHONG_OK);
    }
    /* thread 1 alone takes every tile: 11..22, then the back of the run
     * with the most left */
    memset(seen, 0, sizeof seen);
    left[0] = 11, left[1] = 0, left[2] = 12;
    from[0] = 10, from[1] = 0, from[2] = 34;
    while ((k = phong_job_next(job, PHONG_JOB_TILES, 1)) >= 0) {
        assert_true(k < 35 && !seen[k]);
        seen[k] = 1;
        order[n++] = k;
        assert_int_equal(phong_job_tile(job, k), PHONG_OK);
    }
    assert_int_equal(n, 35);
    for (k = 0; k < 12; k++)
        assert_int_equal(order[k], 11 + k);
    for (k = 12; k < 35; k++) {
        int r = left[2] > left[0] ? 2 : 0;
        assert_int_equal(order[k], from[r]);
        from[r]--;
        left[r]--;
    }
    assert_int_equal(phong_job_next(job, PHONG_JOB_TILES, 0), -1);
    phong_job_end(job, NULL);
    {
        split sp = {5, 16, 16, 3, 0, 1};
        assert_same_image(&ref, &t, "tiles from phong_job_next", sp);
    }
    /* threads 0: as many as parts */
    d.threads = 0;
    d.parts = 2;
    assert_int_equal(phong_job_begin(&job, &t, s->mesh, &s->mat, &s->env, &s->r, &d), PHONG_OK);
    assert_int_equal(phong_job_next(job, PHONG_JOB_VERTICES, 1), 1);
    assert_int_equal(phong_job_next(job, PHONG_JOB_VERTICES, 2), -1);
    phong_job_end(job, NULL);
    d.threads = PHONG_MAX_PARTS + 1;
    assert_int_equal(phong_job_begin(&job, &t, s->mesh, &s->mat, &s->env, &s->r, &d),
                     PHONG_ERROR_INVALID_ARGUMENT);
    phong_target_destroy(&t);
    phong_target_destroy(&ref);
    world_free(&w);
}

/* phong_job_desc_for's split, worked out from its rule: bands of the full
 * width holding about 512 KB of what a clear writes (2 MB multisampled), at
 * least two a thread, four parts a thread; the thread count clamped. */
static void test_jobs_desc_for(void **state) {
    phong_target t, big, ms;
    phong_job_desc d;
    (void)state;
    target_fill(&t); /* rgb + rgba8 + depth: 20 bytes a pixel, 100 x 70 */
    d = phong_job_desc_for(&t, 3);
    /* 524288 / 2000 = 262 rows: one band, raised to 6; ceil(70 / 6) = 12 */
    assert_int_equal(d.threads, 3);
    assert_int_equal(d.parts, 12);
    assert_int_equal(d.tile_width, W);
    assert_int_equal(d.tile_height, 12);
    assert_null(d.memory);
    assert_int_equal(phong_target_create(&big, 1024, 1024, PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH),
                     PHONG_OK);
    d = phong_job_desc_for(&big, 2); /* 8 bytes: 64 rows, 16 bands */
    assert_int_equal(d.tile_height, 64);
    assert_int_equal(
        phong_target_create_samples(&ms, 512, 256, PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH, 4),
        PHONG_OK);
    /* rgb, rgba8, depth and the state byte: 21 bytes; 4 * 524288 / (21 *
     * 512) = 195 rows: 2 bands of 128 rows */
    d = phong_job_desc_for(&ms, 1);
    assert_int_equal(d.tile_height, 128);
    assert_int_equal(d.parts, 4);
    d = phong_job_desc_for(&t, 0);
    assert_int_equal(d.threads, 1);
    d = phong_job_desc_for(&t, PHONG_MAX_PARTS + 5);
    assert_int_equal(d.threads, PHONG_MAX_PARTS);
    assert_int_equal(d.parts, PHONG_MAX_PARTS);
    assert_int_equal(d.tile_height, 1); /* 2048 bands of 70 rows: one row each */
    d = phong_job_desc_for(NULL, 2);
    assert_int_equal(d.tile_height, 0);
    assert_int_equal(d.threads, 2);
    phong_target_destroy(&t);
    phong_target_destroy(&big);
    phong_target_destroy(&ms);
}

/* The tile grid: ceil(W / tw) x ceil(H / th), and sizes past the target mean one tile. */
static void test_jobs_tile_grid(void **state) {
    world w;
    phong_target t;
    phong_job *job;
    phong_job_desc d;
    const scene *s;
    (void)state;
    world_make(&w);
    s = &w.sc[0];
    target_fill(&t);
    memset(&d, 0, sizeof d);
    d.tile_width = 16;
    d.tile_height = 16;
    assert_int_equal(phong_job_begin(&job, &t, s->mesh, &s->mat, &s->env, &s->r, &d), PHONG_OK);
    assert_int_equal(phong_job_tile_count(job), 7 * 5); /* ceil(100/16) x ceil(70/16) */
    assert_int_equal(phong_job_part_count(job), 1);
    phong_job_end(job, NULL);
    d.tile_width = 1000;
    d.tile_height = 0;
    d.parts = 9;
    assert_int_equal(phong_job_begin(&job, &t, s->mesh, &s->mat, &s->env, &s->r, &d), PHONG_OK);
    assert_int_equal(phong_job_tile_count(job), 1);
    assert_int_equal(phong_job_part_count(job), 9);
    phong_job_end(job, NULL);
    phong_target_destroy(&t);
    world_free(&w);
}

/* phong_target_clear_rect fills exactly the rectangle (clamped to the
 * target), and the whole rectangle is phong_target_clear. */
static void test_clear_rect(void **state) {
    phong_target t, u;
    int x, y;
    (void)state;
    target_fill(&t);
    target_fill(&u);
    phong_target_clear_rect(&t, 10, 5, 37, 61, phong_v3(1.0f, 0.5f, 0.25f), 0.75f);
    for (y = 0; y < H; y++)
        for (x = 0; x < W; x++) {
            size_t i = (size_t)y * W + (size_t)x;
            int in = x >= 10 && x < 37 && y >= 5 && y < 61;
            assert_true(t.rgb[3 * i] == (in ? 1.0f : 0.05f));
            assert_true(t.rgb[3 * i + 2] == (in ? 0.25f : 0.2f));
            assert_true(t.depth[i] == (in ? 0.75f : 1.0f));
            assert_int_equal(t.rgba8[4 * i + 1], in ? 128 : 26); /* 0.5 * 255 + 0.5; 0.1 */
            assert_int_equal(t.rgba8[4 * i + 3], 255);
        }
    /* clamped: past every side, and empty or inverted rectangles change nothing */
    phong_target_clear_rect(&t, -5, -9, W + 3, H + 8, phong_v3(0, 0, 0), 0.5f);
    phong_target_clear(&u, phong_v3(0, 0, 0), 0.5f);
    assert_memory_equal(t.rgb, u.rgb, (size_t)W * H * 3 * sizeof(float));
    assert_memory_equal(t.rgba8, u.rgba8, (size_t)W * H * 4);
    assert_memory_equal(t.depth, u.depth, (size_t)W * H * sizeof(float));
    phong_target_clear_rect(&t, 20, 20, 20, 30, phong_v3(1, 1, 1), 0.1f);
    phong_target_clear_rect(&t, 30, 20, 20, 30, phong_v3(1, 1, 1), 0.1f);
    phong_target_clear_rect(NULL, 0, 0, 1, 1, phong_v3(1, 1, 1), 0.1f);
    assert_memory_equal(t.depth, u.depth, (size_t)W * H * sizeof(float));
    phong_target_destroy(&t);
    phong_target_destroy(&u);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_jobs_match_draw),    cmocka_unit_test(test_jobs_compose),
        cmocka_unit_test(test_jobs_caller_memory), cmocka_unit_test(test_jobs_errors),
        cmocka_unit_test(test_jobs_tile_grid),     cmocka_unit_test(test_clear_rect),
        cmocka_unit_test(test_jobs_phase_order),   cmocka_unit_test(test_jobs_next),
        cmocka_unit_test(test_jobs_frame),         cmocka_unit_test(test_jobs_frame_memory_errors),
        cmocka_unit_test(test_jobs_desc_for),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
