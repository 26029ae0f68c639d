/* phong.h - v0.1 - Phong lighting, flat/Gouraud/Phong shading and a scanline
 * triangle rasterizer, in one C99 header. libc and libm only.
 * Dual licensed: MIT or public domain (Unlicense); see the end of the file.
 *
 * USAGE
 *   In exactly one C or C++ file, define PHONG_IMPLEMENTATION before the include:
 *
 *       #define PHONG_IMPLEMENTATION
 *       #include "phong.h"
 *
 *   Every other file includes "phong.h" plainly and sees the declarations only.
 *   Define PHONG_STATIC as well to make every function static (a private copy
 *   for one translation unit; no unused-function warnings).
 *
 *   The shortest complete program: a lit sphere written to ball.png (the
 *   test suite compiles and runs it as it stands here):
 *
 *       #define PHONG_IMPLEMENTATION
 *       #include "phong.h"
 *
 *       int main(void) {
 *           phong_light sun = phong_light_directional(phong_v3(-1, 1, 2), phong_v3(1, 1, 1), 0.8f);
 *           phong_lighting env = phong_lighting_defaults();
 *           phong_render r = phong_render_defaults();
 *           phong_material plastic = phong_material_plastic();
 *           phong_target t;
 *           phong_mesh ball;
 *           phong_error e;
 *           env.lights = &sun;
 *           env.light_count = 1;
 *           r.view = phong_mat4_look_at(phong_v3(0, 0, 3), phong_v3(0, 0, 0), phong_v3(0, 1, 0));
 *           r.projection = phong_mat4_perspective(0.9f, 1.0f, 0.1f, 10.0f);
 *           if (phong_target_create(&t, 256, 256, PHONG_BUFFER_SRGB8 | PHONG_BUFFER_DEPTH))
 *               return 1;
 *           if (phong_mesh_sphere(&ball, 48, 24)) {
 *               phong_target_destroy(&t);
 *               return 1;
 *           }
 *           phong_target_clear(&t, phong_v3(0, 0, 0), 1.0f);
 *           e = phong_draw(&t, &ball, &plastic, &env, &r, NULL);
 *           if (e == PHONG_OK)
 *               e = phong_write_png("ball.png", &t);
 *           phong_mesh_free(&ball);
 *           phong_target_destroy(&t);
 *           return e == PHONG_OK ? 0 : 1;
 *       }
 *
 *   The API by task (each function's reference is the comment at its
 *   declaration below):
 *     light a point       phong_shade, phong_shade_terms (every term of the
 *                         equation), phong_light_incident
 *     describe lights     phong_light_directional, _positional, _spot, _cone,
 *                         _attenuated, _attenuated_quadratic; phong_lighting
 *                         (phong_lighting_defaults); phong_lighting_validate(_detail)
 *     describe materials  phong_material_make, phong_material_copper, _plastic,
 *                         _pottery (the course's Table 1); phong_material_from_mtl
 *     place things        phong_v3, phong_mat4_translate, _scale, _rotate,
 *                         _look_at, _perspective, _ortho, _mul, _inverse
 *     make meshes         phong_mesh_sphere, _plane, _cube, _torus; phong_obj_load,
 *                         phong_obj_parse; phong_mesh_normals (mean, weighted,
 *                         creased); phong_mesh_free
 *     load models         phong_obj_load_model, phong_obj_parse_model (OBJ with
 *                         its MTL materials), phong_draw_model, phong_obj_model_free
 *     frame them          phong_mesh_bounds, phong_camera_fit
 *     draw                phong_target_create, phong_target_clear(_rgba),
 *                         phong_render_defaults, phong_draw (phong_stats says
 *                         what was drawn and skipped), phong_isa
 *     antialias           phong_target_create_samples, phong_target_resolve
 *                         (MULTISAMPLING below)
 *     draw on threads     phong_job_begin(_frame), phong_job_next, phong_job_tile,
 *                         phong_job_end (THREADS below)
 *     write and read      phong_write_png, phong_write_ppm, phong_write_pfm,
 *                         phong_read_ppm, phong_read_text
 *     errors              phong_error_string (ERRORS below)
 *
 *   Start every struct you fill from a function, never from `= {0}` (which
 *   warns in C++ under -Wextra; `T x{};` is fine there): phong_lighting_defaults,
 *   phong_render_defaults, phong_stats_defaults, phong_job_desc_defaults,
 *   phong_target_defaults and phong_mesh_defaults (for memory of your own;
 *   else phong_target_create and the mesh generators), the light
 *   constructors (phong_light_directional, ...; a zeroed light adds
 *   nothing), phong_material_make and the presets, phong_v3 and the
 *   phong_mat4_* functions.
 *
 *   FILES. Meshes from Wavefront OBJ: phong_obj_load(path, &mesh, &err) (or
 *   phong_obj_parse of text in memory); on failure err.line and err.message
 *   say where and why, and the mesh is zeroed; free a loaded mesh with
 *   phong_mesh_free. A file without `vn` lines gets the course's mean
 *   normals, which round off a cube's corners under Gouraud and Phong
 *   shading: draw it flat, or make creased normals with phong_mesh_normals.
 *   With its materials: phong_obj_load_model(path, &model, &err) reads the
 *   MTL files too and keeps the usemtl groups; phong_draw_model(&t, &model,
 *   &fallback, &env, &r, &stats) draws each in its material, and
 *   model.unsupported_list names what the files hold and the draw does not
 *   (texture maps, transparency, ...). Images: phong_write_png (compressed, RGBA when some alpha is
 not 255),
 *   phong_write_ppm, phong_write_pfm. Each function's full reference is the
 *   comment at its declaration below.
 *
 *   THE EYE. phong_draw takes the eye (the viewer of EQ 1-6) from the camera,
 *   r.view: it ignores env.eye and env.view_direction. Those two fields are
 *   read only by phong_shade, which has no camera. Lights are given in world
 *   space; the draw moves them into eye space with r.view.
 *
 *   A whole scene: every light type, two objects placed by model matrices,
 *   the camera, then the equation alone at one point (the test suite compiles
 *   and runs this code as it stands here):
 *
 *       #include "phong.h"
 *
 *       int main(void) {
 *           const phong_vec3 white = phong_v3(1, 1, 1), above = phong_v3(0, 4, 0);
 *           const phong_vec3 down = phong_v3(0, -1, 0);
 *           phong_light lights[6];
 *           phong_lighting env = phong_lighting_defaults();
 *           phong_render r = phong_render_defaults();
 *           phong_material copper = phong_material_copper(), pottery = phong_material_pottery();
 *           phong_vec3 eye = phong_v3(0, 2.5f, 7), rgb;
 *           phong_target t;
 *           phong_mesh ball, ground;
 *           phong_error e;
 *
 *           // Lights, in world space. Directional: the direction TOWARD the light.
 *           lights[0] = phong_light_directional(phong_v3(-1, 1, 1), white, 0.5f);
 *           lights[1] = phong_light_positional(phong_v3(3, 3, 3), white, 0.4f);
 *           // spot: (cos a)^20 around the axis (EQ 7); cone: 0.35 rad half-angle (EQ 8-9)
 *           lights[2] = phong_light_spot(above, down, 20.0f, phong_v3(1, 0.9f, 0.7f), 1.0f);
 *           lights[3] = phong_light_cone(above, down, 0.35f, phong_v3(0.7f, 0.8f, 1), 0.5f);
 *           // attenuated: min(1, 2 / D) (EQ 10); min(1, 1 / (1 + 0.2 D + 0.1 D^2)) (EQ 11)
 *           lights[4] = phong_light_attenuated(phong_v3(-2, 1, 2), 2.0f, white, 1.0f);
 *           lights[5] = phong_light_attenuated_quadratic(phong_v3(2, 1, -2), 1, 0.2f, 0.1f,
 *                                                        white, 1.0f);
 *           // They compose on one positional light: the spot also falls off by EQ 10.
 *           lights[2].attenuation = PHONG_ATTEN_INVERSE;
 *           lights[2].atten = 3.0f;
 *           env.ambient = phong_v3(0.1f, 0.1f, 0.1f);
 *           env.lights = lights;
 *           env.light_count = 6;
 *
 *           // The camera: the view matrix is the eye phong_draw uses.
 *           r.view = phong_mat4_look_at(eye, phong_v3(0, 0.5f, 0), phong_v3(0, 1, 0));
 *           r.projection = phong_mat4_perspective(0.8f, 640.0f / 480.0f, 0.1f, 100.0f);
 *           r.shading = PHONG_SHADING_PHONG;
 *           r.cull = PHONG_CULL_BACK;
 *
 *           // 8-bit sRGB (what image viewers expect; see CONVENTIONS)
 *           e = phong_target_create(&t, 640, 480, PHONG_BUFFER_SRGB8 | PHONG_BUFFER_DEPTH);
 *           if (e != PHONG_OK || phong_mesh_sphere(&ball, 64, 32) != PHONG_OK ||
 *               phong_mesh_plane(&ground, 8, 8) != PHONG_OK)
 *               return 1; // (a real program frees what it made)
 *           phong_target_clear(&t, phong_v3(0, 0, 0), 1.0f);
 *
 *           // Two objects, each placed by its model matrix (object to world space):
 *           // the unit sphere lifted onto the floor; the plane z = 0 of [-1,1]^2
 *           // turned to face +y and spread to [-4,4]^2.
 *           r.model = phong_mat4_translate(phong_v3(0, 1, 0));
 *           e = phong_draw(&t, &ball, &copper, &env, &r, NULL);
 *           r.model = phong_mat4_mul(phong_mat4_rotate(-1.5707963f, phong_v3(1, 0, 0)),
 *                                    phong_mat4_scale(phong_v3(4, 4, 1)));
 *           if (e == PHONG_OK)
 *               e = phong_draw(&t, &ground, &pottery, &env, &r, NULL);
 *           if (e == PHONG_OK)
 *               e = phong_write_png("scene.png", &t);
 *
 *           // Lighting alone (a ray tracer, a game's CPU path): phong_shade reads
 *           // the eye from env.eye (local viewer) or env.view_direction (infinite).
 *           env.eye = eye;
 *           rgb = phong_shade(&env, &copper, phong_v3(0, 2, 0), phong_v3(0, 1, 0));
 *
 *           phong_mesh_free(&ground);
 *           phong_mesh_free(&ball);
 *           phong_target_destroy(&t);
 *           return e == PHONG_OK && rgb.x > 0.0f ? 0 : 1;
 *       }
 *
 * OPTIONS (define before including the implementation)
 *   PHONG_STATIC          all functions static.
 *   PHONGDEF              what precedes every public function (extern, or
 *                         static with PHONG_STATIC); define it before every
 *                         include to add a visibility or dllexport attribute.
 *   PHONG_MALLOC(n), PHONG_FREE(p)
 *                         allocator used by the few functions that allocate
 *                         (target_create, mesh generators and normals,
 *                         phong_draw without scratch memory, the file
 *                         writers and readers, the OBJ parser). Define
 *                         both or neither.
 *   PHONG_NO_RASTER       lighting only: no targets, meshes or phong_draw.
 *   PHONG_NO_STDIO        no file I/O: no PPM/PFM/PNG writing or reading,
 *                         no phong_read_text or phong_obj_load
 *                         (phong_obj_parse stays, unless PHONG_NO_OBJ).
 *   PHONG_NO_OBJ          no OBJ mesh loading (phong_obj_parse, _load,
 *                         phong_parse_float).
 *   PHONG_NO_PNG          no PNG writing (phong_write_png, _pixels).
 *   PHONG_NO_SPOT, PHONG_NO_CONE, PHONG_NO_ATTENUATION
 *                         drop that light feature: the field stays in
 *                         phong_light but is ignored, and its code is gone.
 *   PHONG_NO_SIMD         the span kernels in plain C, one lane (the same
 *                         operations, so the same bits as the vector paths).
 *   PHONG_NO_DISPATCH     only the span kernels of the build's own target
 *                         (SSE2 on x86-64 without -m flags), none picked at
 *                         run time. An unoptimised build (-O0: no
 *                         __OPTIMIZE__) takes it as given: its wider kernels
 *                         would cost half its compile time and, unoptimised,
 *                         draw the same bits little faster.
 *   PHONG_DISPATCH        keep the run-time choice in an -O0 build too (to
 *                         step through the AVX2 kernels in a debugger, or
 *                         run a sanitizer over them).
 *   PHONG_HEADER_FILE     the name phong.h includes itself by (below), as a
 *                         string; define it if you renamed the file.
 *   Instruction sets: the span kernels are one source that the implementation
 *   compiles once per instruction set by including phong.h again (so keep
 *   its name, or set PHONG_HEADER_FILE). With GCC or Clang: on x86 (GCC 8+
 *   or Clang 7+) SSE2 (4 lanes, the build's own), AVX2 (8 lanes) and AVX-512
 *   F (16 lanes) through target pragmas from a plain build, each draw taking
 *   the widest the CPU runs; on little-endian AArch64 NEON (4 lanes, always
 *   there); in WebAssembly built with -msimd128 (Clang, emcc) SIMD128 (4
 *   lanes). Elsewhere, with another compiler, or with PHONG_NO_SIMD, plain C
 *   (one lane). The environment variable PHONG_ISA, read at every draw,
 *   narrows the choice on x86: sse2, avx2 or avx512 (never wider than the
 *   CPU; other values are ignored). phong_isa() names the path a draw would
 *   take. Every path does the same operations in the same order on each
 *   lane, with contraction of a*b+c into one fused multiply-add turned off
 *   (pragmas around the whole implementation and the header's inline
 *   helpers, whatever the build's flags: -march=native, -mfma, GCC's GNU
 *   modes, Clang's default, C or C++), so all give the same bits: pixels,
 *   depth and counters, and bands drawn on different CPUs by different
 *   builds stitch exactly. Two flags still change bits: -ffast-math (any
 *   compiler) and Clang's -ffp-contract=fast, which overrides the pragmas.
 *   And the C library's own functions are its own: phong.h calls powf and
 *   expf (non-integer exponents), log1pf (exponents near a peak), sinf,
 *   cosf and tanf (phong_mat4_rotate, phong_mat4_perspective) and acosf
 *   (crease angles). Glibc on x86-64 and on AArch64 agree on powf, expf,
 *   sinf and cosf, not on every result of log1pf, tanf and acosf;
 *   Emscripten's C library differs from glibc in sinf and cosf too.
 *   Each draw picks a kernel specialised for what its scene needs; all give
 *   the same bits as the general one (the flag PHONG_GENERIC in
 *   phong_render.flags forces it).
 *
 * THREADS (phong_job_*; the library starts no thread of its own)
 *   A draw is validate -> prepare -> vertex stage -> triangle setup -> tile
 *   raster. phong_draw runs it all on the calling thread; a job runs the
 *   stages as calls that the caller's threads share: the vertex stage and
 *   setup by parts (ranges of vertices and triangles), the raster by tiles,
 *   with a barrier between the phases. phong_job_next hands each thread a
 *   run of neighbouring parts and tiles, then the far ends of the others'
 *   runs when its own is done (tiles next to each other in memory cost more
 *   drawn on two cores than on one). A frame of several objects is one job
 *   (phong_job_begin_frame): its parts split all the objects' vertices and
 *   triangles, and each tile draws the objects in order, so a frame has three
 *   barriers whatever its object count. The pixels are those of phong_draw
 *   called for each object in turn, bit for bit, whatever the split. A
 *   complete program:
 *
 *       // threads-example-begin
 *       #define _POSIX_C_SOURCE 200809L // pthread barriers
 *       #define PHONG_IMPLEMENTATION
 *       #include "phong.h"
 *       #include <pthread.h>
 *       #include <stdlib.h>
 *       #include <string.h>
 *       #define THREADS 4
 *
 *       typedef struct share { // one thread's part of a frame
 *           phong_job *job;
 *           int id;
 *           pthread_barrier_t *bar;
 *       } share;
 *
 *       static void *work(void *arg) {
 *           share *s = (share *)arg;
 *           int i;
 *           while ((i = phong_job_next(s->job, PHONG_JOB_VERTICES, s->id)) >= 0)
 *               phong_job_vertices(s->job, i);
 *           pthread_barrier_wait(s->bar);
 *           while ((i = phong_job_next(s->job, PHONG_JOB_TRIANGLES, s->id)) >= 0)
 *               phong_job_triangles(s->job, i);
 *           pthread_barrier_wait(s->bar);
 *           while ((i = phong_job_next(s->job, PHONG_JOB_TILES, s->id)) >= 0)
 *               phong_job_tile(s->job, i); // every object in the tile, in order
 *           return NULL;
 *       }
 *
 *       int main(void) {
 *           phong_target t, ref;
 *           phong_mesh mesh[2];
 *           phong_material mat[2];
 *           phong_light sun = phong_light_directional(phong_v3(1, 2, 2), phong_v3(1, 1, 1), 1);
 *           phong_lighting env = phong_lighting_defaults();
 *           phong_render r[2];
 *           phong_object obj[2];
 *           phong_job_desc d;
 *           phong_job *job;
 *           share sh[THREADS];
 *           pthread_t th[THREADS];
 *           pthread_barrier_t bar;
 *           int j, k, frame, same = 1;
 *           phong_target_create(&t, 640, 480, PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH);
 *           phong_target_create(&ref, 640, 480, PHONG_BUFFER_RGBA8 | PHONG_BUFFER_DEPTH);
 *           phong_mesh_sphere(&mesh[0], 64, 32);
 *           phong_mesh_plane(&mesh[1], 8, 8);
 *           mat[0] = phong_material_plastic();
 *           mat[1] = phong_material_pottery();
 *           env.ambient = phong_v3(0.2f, 0.2f, 0.2f);
 *           env.lights = &sun;
 *           env.light_count = 1;
 *           for (j = 0; j < 2; j++) {
 *               r[j] = phong_render_defaults();
 *               r[j].view =
 *                   phong_mat4_look_at(phong_v3(0, 1, 4), phong_v3(0, 0, 0), phong_v3(0, 1, 0));
 *               r[j].projection = phong_mat4_perspective(0.8f, 640.0f / 480.0f, 0.5f, 20.0f);
 *               obj[j].mesh = &mesh[j];
 *               obj[j].material = &mat[j];
 *               obj[j].lighting = &env;
 *               obj[j].render = &r[j];
 *           }
 *           r[1].model = phong_mat4_mul(phong_mat4_translate(phong_v3(0, -1, 0)),
 *                                       phong_mat4_rotate(-1.5708f, phong_v3(1, 0, 0)));
 *           d = phong_job_desc_for(&t, THREADS); // bands that scale; memory once:
 *           d.memory_bytes = phong_job_frame_bytes(&t, obj, 2, &d);
 *           d.memory = malloc(d.memory_bytes);
 *           pthread_barrier_init(&bar, NULL, THREADS);
 *           for (frame = 0; frame < 3; frame++) {
 *               r[0].model = phong_mat4_rotate(0.3f * (float)frame, phong_v3(0, 1, 0));
 *               phong_target_clear(&t, phong_v3(0, 0, 0), 1.0f);
 *               phong_job_begin_frame(&job, &t, obj, 2, &d);
 *               for (k = 0; k < THREADS; k++) {
 *                   sh[k].job = job;
 *                   sh[k].id = k;
 *                   sh[k].bar = &bar;
 *                   if (k > 0)
 *                       pthread_create(&th[k], NULL, work, &sh[k]);
 *               }
 *               work(&sh[0]); // the calling thread is one of the crew
 *               for (k = 1; k < THREADS; k++)
 *                   pthread_join(th[k], NULL);
 *               phong_job_end(job, NULL);
 *               // the same frame drawn one object after another: the same bits
 *               phong_target_clear(&ref, phong_v3(0, 0, 0), 1.0f);
 *               for (j = 0; j < 2; j++)
 *                   phong_draw(&ref, &mesh[j], &mat[j], &env, &r[j], NULL);
 *               same &= !memcmp(t.rgba8, ref.rgba8, 640 * 480 * 4);
 *           }
 *           pthread_barrier_destroy(&bar);
 *           free(d.memory);
 *           for (j = 0; j < 2; j++)
 *               phong_mesh_free(&mesh[j]);
 *           phong_target_destroy(&t);
 *           phong_target_destroy(&ref);
 *           return same ? 0 : 1;
 *       }
 *       // threads-example-end
 *
 *   Rules: every phong_job_vertices call of a frame finishes before any
 *   phong_job_triangles starts, and those before any phong_job_tile; within a
 *   phase, different parts or tiles run on any thread in any order. Memory of
 *   phong_job_bytes() per job makes a frame allocate nothing (but for a mesh
 *   without normals under Gouraud or Phong shading). Several processes or
 *   machines can share a frame the same way: each draws a band of rows with
 *   phong_render's scissor (render --band I/N in examples/).
 *
 * MULTISAMPLING (phong_target_create_samples, phong_target_resolve)
 *   A target of 4, 8 or 16 samples a pixel antialiases edges. Coverage is
 *   per sample, with the top-left rule and 1/256-pixel snapping of pixels:
 *   a sample at offset (dx, dy) from its pixel centre is covered exactly
 *   when the triangle moved by (-dx, -dy) covers the centre, and offsets are
 *   multiples of 1/16 pixel, so that move is an exact shift of the snapped
 *   vertices and every sample is watertight along shared edges. Depth is
 *   tested and written per sample. Each triangle is shaded once per pixel,
 *   at the pixel centre, by the draw's own span kernel (flat, Gouraud,
 *   Phong, every specialisation), and that colour goes to the samples it
 *   covers that pass. The resolve is the mean of a pixel's samples in linear
 *   light (a box filter), then, for rgba8, saturation and sRGB encoding; its
 *   alpha is the mean of the samples' alphas (255 where a draw wrote, the
 *   clear's elsewhere), rounded to nearest, halves up: the covered fraction.
 *   Samples 0 or 1 is the plain target: the same bits, and no sample code runs.
 *   Sample offsets in 1/16 pixel, x right, y down (Direct3D's standard
 *   patterns; phong_sample_offset returns them):
 *     4   (-2,-6) (6,-2) (-6,2) (2,6)
 *     8   (1,-3) (-1,3) (5,1) (-3,-5) (-5,5) (-7,-1) (3,7) (7,-7)
 *     16  (1,1) (-1,-3) (-3,2) (4,-1) (-5,-2) (2,5) (5,3) (3,-5)
 *         (-2,6) (0,-7) (-4,-6) (-6,4) (-8,0) (7,-4) (6,7) (-7,-8)
 *   Why the centre and not the centroid of the covered samples: the kernels
 *   evaluate their planes at pixel centres, so the centre reuses all of them
 *   unchanged, keeps every pixel whose centre a triangle covers at exactly
 *   its colour without samples (interiors do not change, only edges), and
 *   keeps shading continuous across a mesh (a centroid moves with the
 *   coverage, so neighbours along an edge are shaded at scattered points).
 *   The price is a shading point up to 0.71 pixel outside a triangle for
 *   pixels whose centre it misses: the planes are extrapolated that far, with
 *   1/w clamped to the vertices' range and colours to >= 0, so the colour
 *   stays finite and non-negative, and the error is the gradient times under
 *   a pixel (a highlight can bleed that far along a silhouette).
 *   Use: phong_target_create_samples (or fill samples, sample_rgb,
 *   sample_state, rgb, and sample_depth with depth, yourself), clear, draw
 *   with phong_draw or jobs (a tile owns the samples of its pixels; clear it
 *   with phong_target_clear_rect), then phong_target_resolve(_rect). The
 *   draws keep rgb, rgba8 and depth resolved as they go (sample_state tells
 *   which pixels have samples of their own), so the resolve has only samples
 *   a caller wrote to do; call it anyway. phong_stats.pixels counts samples.
 *   Memory: 16 bytes a sample (colour and depth), 17 with rgba8 (alpha), and
 *   13 a pixel besides; a covered pixel writes its sample depths, only a
 *   partly covered one its sample colours and alphas.

 * CONVENTIONS
 *   - Right-handed world and eye space; the camera looks down -Z in eye space.
 *   - Matrices are column-major 4x4 (OpenGL layout): element (row r, column c)
 *     is m[c * 4 + r]; vectors are columns, p' = M p.
 *   - Image row 0 is the top row; pixel (x, y) has its centre at
 *     (x + 0.5, y + 0.5). Depth is NDC z mapped to [0, 1]; less-than test.
 *   - Triangles are counter-clockwise when seen from their front side.
 *   - Fill rule (top-left): a pixel centre, or a sample, is covered when it
 *     is inside a triangle, or on a left edge or a horizontal top edge, so
 *     triangles that share an edge cover each point along it exactly once.
 *   - All direction vectors of the lighting equation are unit length: l points
 *     from the surface point to the light, v from the point to the eye, n is
 *     the unit normal. Inputs need not be unit: phong_shade normalises them.
 *   - Colours are linear non-negative floats; nothing is clamped until a
 *     colour is written to an 8-bit buffer. Which buffers are linear and
 *     which encoded: rgb, sample_rgb, PFM files and phong_shade's results
 *     are linear light, unclamped; rgba8 is saturated to [0, 1] and rounded
 *     to 8 bits, linear unless the target has srgb set (made with
 *     PHONG_BUFFER_SRGB8, or t.srgb = 1), then sRGB-encoded (the IEC
 *     61966-2-1 curve: 12.92 c up to 0.0031308, else 1.055 c^(1/2.4) -
 *     0.055). PPM and PNG files hold rgba8's bytes as they are (or rgb's,
 *     saturated and encoded the same way). Image viewers expect sRGB: linear
 *     bytes look dark. Alpha is never encoded.
 *   - Alpha is coverage: rgba8's alpha is 255 where a draw wrote a pixel
 *     (covered and passed the depth test), the clear's alpha elsewhere
 *     (phong_target_clear_rgba; phong_target_clear gives 255), and the
 *     covered fraction after a multisampled resolve. rgba8's colour is
 *     straight, not premultiplied (what PNG files and compositing take): a
 *     resolved pixel whose samples' alphas differ has the mean of their
 *     colours weighted by their alphas (over a transparent clear, the mean of
 *     the drawn samples alone), while rgb keeps the plain mean of the samples.
 *
 * THE LIGHTING EQUATION (numbered as in the course)
 *   I = ka Cd Ia + sum_j [ kd Cd Ij max(0, n.l_j) + ks Cs Ij max(0, r_j.v)^m ]  (EQ 1-5)
 *   r_j = 2 n (n.l_j) - l_j                                                    (EQ 6)
 *   A light with n.l_j <= 0 contributes nothing, specular included.
 *   A material with an ambient colour of its own (phong_material.ca, as an
 *   MTL file's Ka) has ka ca Ia for its first term instead.
 *   Ij = I * c for a light of colour c and intensity I; then, for a positional
 *   light, any of (they compose, multiplied):
 *     spot        Ij *= (cos a)^spot, a = angle between the spot axis and the
 *                 ray from the light to the point; 0 behind the light
 *                 (cos a < 0)                                            (EQ 7)
 *     cone        Ij *= 1 inside the half-angle (boundary included), else 0
 *                                                                    (EQ 8-9)
 *     attenuation Ij *= f(D), D = distance light-point, and either
 *                 f = min(1, atten / D)                                  (EQ 10)
 *                 f = min(1, 1 / (C1 + C2 D + C3 D^2))                   (EQ 11)
 *   Options: PHONG_SPECULAR_BLINN replaces max(0, r.v)^m by max(0, n.h)^m with
 *   h = normalize(l + v) (Blinn's half vector, what fixed-function OpenGL
 *   does; same m gives a broader highlight). two_sided lights the back of a
 *   surface with the normal reversed, as OpenGL does: phong_draw decides per
 *   triangle from its winding on screen (seen clockwise: every pixel, vertex
 *   and the facet lit with -n; seen counter-clockwise: never flipped, whatever
 *   the normals), while phong_shade, which has no triangle, flips n at a
 *   point where n.v < 0.
 *   The terms one by one: phong_shade_terms is phong_shade (the same code,
 *   the same bits) that also reports, at the point, the unit n and v, the
 *   ambient term ka Cd Ia, and per light the direction l, the distance D,
 *   the beam factor (spot and cone) and f(D), Ij, n.l, r.v (or n.h), the
 *   power, the diffuse and specular terms and what the light adds; the
 *   ambient term Cd (ka Ia) plus the lights' sums (added from zero, in light
 *   order) is the colour bit for bit: the draw's flat facet and Gouraud
 *   vertex colours evaluate it so, and are phong_shade's at that point in
 *   eye space to the bit (tests/test_lighting.c). The
 *   course explorer (examples/explorer/) shows them for a clicked pixel.
 *
 * ERRORS
 *   Functions that can fail return a phong_error (PHONG_OK is 0);
 *   phong_error_string() names it. The library never prints, exits or aborts.
 *   phong_shade() cannot fail: for finite input it returns finite,
 *   non-negative colours; phong_lighting_validate() tells whether an
 *   environment and material are well formed (phong_draw calls it), and
 *   phong_lighting_validate_detail() which light and which field failed.
 *   Non-finite geometry is not an error of the draw: the triangle is skipped
 *   and counted in phong_stats.non_finite. A sample count other than 0, 1,
 *   4, 8 or 16, or a multisampled target without the buffers its samples
 *   need, is PHONG_ERROR_INVALID_ARGUMENT for every function taking it.
 *   Every public function checks its pointers and ranges: one returning a
 *   phong_error returns PHONG_ERROR_INVALID_ARGUMENT (or BAD_SIZE,
 *   BAD_INDEX) and changes nothing; one that cannot fail returns a defined
 *   value: phong_shade and phong_light_incident black (0, 0, 0),
 *   phong_mesh_face_normal the zero vector, phong_mat4_inverse 0,
 *   phong_draw_scratch_bytes 0; the void ones (destroy, free, clear) do
 *   nothing with a NULL. Each says which in its comment below.
 *   Files: the writers return PHONG_ERROR_IO when the file cannot be
 *   created, written or renamed into place (errno then holds the failed
 *   call's reason, for strerror), and leave every file as it
 *   was (see phong_write_ppm); they touch no file but `path` (or the file a
 *   link at `path` points to) and their own exclusive temporary. Without
 *   POSIX (not __unix__ or __APPLE__) the temporary is created with C11's
 *   "wbx" where the C library has it, else after checking that the name is
 *   free, which a concurrent writer could race; devices and links are then
 *   not told apart. Links are told apart with lstat, which the implementation
 *   declares itself where glibc hides it (-std=c99 without _POSIX_C_SOURCE,
 *   64-bit); on another system that hides it, a link is replaced by a file.
 *
 * EXTREME INPUT (what the library does; tests/test_extreme.c,
 *   test_extreme_lighting.c and test_clipping.c hold it to this)
 *   Lighting
 *   - Exponents m and spot: any finite value >= 0. 0^0 = 1 (m = 0 gives the
 *     full specular term wherever n.l > 0; a spot of exponent 0 lights its
 *     own plane, cos a = 0). Bases a rounding error above 1 count as 1;
 *     powers below FLT_MIN are 0, never a denormal. Up to m = 64, integer
 *     exponents use repeated squaring, others powf (relative error below
 *     1e-4). Above 64 the power is exp(m log1p(-q)) with q = 1 - cos taken
 *     directly from |r - v|^2 / 2 (|n - h|^2 / 2, |(-l) - axis|^2 / 2), and
 *     r - v (n - h) in double: for every m up to 10^6 (and beyond) the
 *     specular term (r.v)^m or (n.h)^m and the spot factor (cos a)^spot
 *     are within 1e-3 relative of the exact power of the float inputs
 *     wherever they exceed 1e-6 of their peak (tests/test_extreme_lighting.c
 *     holds them to it and prints the worst case), and exactly 1 where r = v.
 *   - Grazing light or view: n.l <= 0 adds nothing; r.v < 0 adds no
 *     highlight; values a few ulps either side of 0 follow the same rule.
 *   - Light at the shaded point (D = 0): l is undefined, so the light adds
 *     nothing. Distances from denormal to FLT_MAX give the exact direction.
 *   - Attenuation is always in [0, 1]: EQ 10 is 1 for D <= atten (and at
 *     D = 0), 0 for atten = 0; EQ 11 with C1 = C2 = C3 = 0 is 1 (the clamp of
 *     1/0), and C3 D^2 overflowing is 0. Negative coefficients are rejected
 *     (PHONG_ERROR_BAD_LIGHT).
 *   - Cone half-angles 0 (only the axis itself), pi/2 (the half-space in
 *     front, its plane included) and pi (everything); outside [0, pi] is
 *     rejected. The test compares chords, |(-l) - axis|^2 <= 4 sin^2(half/2),
 *     so narrow cones keep their size down to 1e-6 rad; directions are
 *     resolved to 1.5e-7 rad (the rounding of float unit vectors), so a cone
 *     of 0 lights rays within that of its axis. A spot axis parallel to the
 *     ray gives cos a = 1.
 *   - Normals of any length are normalised first; a zero normal (including
 *     a Phong-interpolated one passing through zero) gives ambient only.
 *   - Any model matrix, singular ones too (a flattening scale, a planar
 *     shadow, a scale of 1e-39): normals go through the model-view's inverse
 *     transpose, or where that does not exist in float through its cofactor
 *     matrix (the same directions, signed by the determinant), so every
 *     shading mode covers the same pixels; a normal the matrix flattens to
 *     zero gives ambient only.
 *   - Colours, intensities and coefficients in [0, 1e6] (values above 1
 *     are fine and stay unclamped in float targets); outside is rejected,
 *     so no product in the equation can overflow. Denormal inputs are fine.
 *   - NaN or Inf in lights, materials, ambient or matrices: phong_draw
 *     returns PHONG_ERROR_NON_FINITE and writes nothing.
 *   Geometry and targets
 *   - NaN or Inf in a position, normal or colour, or a vertex whose
 *     transform overflows: that triangle is skipped and counted in
 *     phong_stats.non_finite; the others are drawn as if it were absent.
 *   - Degenerate triangles (zero area after snapping to 1/256 pixel) are
 *     counted in phong_stats.degenerate and draw nothing; slivers are drawn
 *     with the same exact edge rule, so their neighbours never crack.
 *   - Coordinates far off screen and triangles crossing the near plane or
 *     behind the eye: clip coordinates are computed in double (the
 *     model-view-projection product too), and a triangle that is not wholly
 *     inside is clipped in the screen plane as the guard square (twice the
 *     viewport) cut by its three edge lines and the near and far lines, all
 *     evaluated at points of size <= 2. Its edges therefore stay exact to
 *     double precision for any clip coordinate up to FLT_MAX: a triangle
 *     that covers a pixel centre covers it (the top-left rule at ties), and
 *     neighbours stay watertight, clipped or not. No vertex with w <= 0 is
 *     divided; screen positions stay inside the fixed-point budget of
 *     PHONG_MAX_TARGET_SIZE. A clip coordinate beyond FLT_MAX counts as an
 *     overflow (phong_stats.non_finite); a triangle whose plane passes
 *     through the eye draws nothing (phong_stats.degenerate).
 *     Where precision runs out: the near and far cuts, and the depth and
 *     varyings of clipped vertices, are interpolated from the vertices, so
 *     they are placed to about |clip coordinates| * 2^-52 in eye depth (with
 *     vertices at 1e12 and near = 1, to about 1e-4); with vertices beyond
 *     about 1e15 times the near distance the near and far cuts of a
 *     triangle that crosses them are unreliable (a ground plane of +-1e20
 *     under a perspective camera can draw nothing). Such triangles are
 *     counted in phong_stats.imprecise and drawn as computed: a clipped
 *     triangle whose near or far cut (or the meet of an edge with it) has a
 *     rounding error bound, from the double clip coordinates, wider than
 *     half a pixel of the target's larger side where it crosses the guard
 *     square, or whose side of the eye (the sign of the plane's determinant,
 *     0 included) is within its rounding bound. The bound grows with
 *     |clip| / near distance: a ground plane y = -1 of +-S, the eye at the
 *     origin, near 1, far 100, fovy 1 rad, 64 pixels wide, is counted from
 *     S = 1e13, drawn exactly up to S = 3e15 and not at all from S = 1e16
 *     (measured; tests/test_clipping.c holds it); a 4096-pixel target
 *     reaches the half pixel about 64 times sooner. The vertex stage's own
 *     rounding is not in the bound.
 *   - Targets from 1x1 to PHONG_MAX_TARGET_SIZE square; 0, negative or larger
 *     sizes are PHONG_ERROR_BAD_SIZE; byte counts are computed in size_t.
 *   - Nothing is written outside the target or outside the scissor rectangle.
 *
 * VERSION HISTORY
 *   0.1  first release: lighting, light types, materials, rasterizer.
 */
#ifndef PHONG_H
#define PHONG_H

/* Kept equal to the VERSION of CMakeLists.txt's project() (CMake checks). */
#define PHONG_VERSION_MAJOR 0
#define PHONG_VERSION_MINOR 1
#define PHONG_VERSION_PATCH 0

#include <stddef.h>

/* What precedes every public function; define it yourself (before every
 * include) for a visibility or dllexport attribute, say. */
#ifndef PHONGDEF
#ifdef PHONG_STATIC
#if defined(__GNUC__) || defined(__clang__)
#define PHONGDEF static __attribute__((unused))
#else
#define PHONGDEF static
#endif
#else
#ifdef __cplusplus
#define PHONGDEF extern "C"
#else
#define PHONGDEF extern
#endif
#endif
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* =========================================================================
 * ERRORS
 * ========================================================================= */

/* One list makes both the enum and the strings. */
#define PHONG__ERROR_LIST(X)                                                                 \
    X(PHONG_OK, "no error")                                                                  \
    X(PHONG_ERROR_INVALID_ARGUMENT, "invalid argument (NULL pointer or value out of range)") \
    X(PHONG_ERROR_NON_FINITE, "NaN or infinity in the input")                                \
    X(PHONG_ERROR_BAD_LIGHT, "light parameter out of range")                                 \
    X(PHONG_ERROR_BAD_MATERIAL, "material parameter out of range")                           \
    X(PHONG_ERROR_BAD_SIZE, "size is zero, negative or too large")                           \
    X(PHONG_ERROR_BAD_INDEX, "mesh index out of range")                                      \
    X(PHONG_ERROR_OUT_OF_MEMORY, "out of memory")                                            \
    X(PHONG_ERROR_IO, "file could not be opened, read or written")                           \
    X(PHONG_ERROR_FORMAT, "file is not in the expected format")

#define PHONG__ERROR_ENUM(name, text) name,
typedef enum phong_error { PHONG__ERROR_LIST(PHONG__ERROR_ENUM) PHONG_ERROR_COUNT } phong_error;
#undef PHONG__ERROR_ENUM

/* A static string describing err; "unknown error" for values outside the enum. */
PHONGDEF const char *phong_error_string(phong_error err);

/* =========================================================================
 * VECTORS AND MATRICES
 * ========================================================================= */

typedef struct phong_vec3 {
    float x, y, z;
} phong_vec3;

/* Column-major 4x4: element (row r, column c) is m[c * 4 + r]. */
typedef struct phong_mat4 {
    float m[16];
} phong_mat4;

/* These inline helpers are compiled in the caller's file, so they turn off
 * contraction of a*b+c into a fused multiply-add themselves, as the
 * implementation does (see its start): phong_dot gives the same bits in
 * every build. */
#if defined(__clang__)
#pragma float_control(push)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC push_options
#pragma GCC optimize("fp-contract=off")
#endif
static inline phong_vec3 phong_v3(float x, float y, float z) {
    phong_vec3 v;
    v.x = x;
    v.y = y;
    v.z = z;
    return v;
}
static inline phong_vec3 phong_add(phong_vec3 a, phong_vec3 b) {
    return phong_v3(a.x + b.x, a.y + b.y, a.z + b.z);
}
static inline phong_vec3 phong_sub(phong_vec3 a, phong_vec3 b) {
    return phong_v3(a.x - b.x, a.y - b.y, a.z - b.z);
}
static inline phong_vec3 phong_mul(phong_vec3 a, phong_vec3 b) {
    return phong_v3(a.x * b.x, a.y * b.y, a.z * b.z);
}
static inline phong_vec3 phong_scale(phong_vec3 a, float s) {
    return phong_v3(a.x * s, a.y * s, a.z * s);
}
static inline float phong_dot(phong_vec3 a, phong_vec3 b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
static inline phong_vec3 phong_cross(phong_vec3 a, phong_vec3 b) {
    return phong_v3(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
#if defined(__clang__)
#pragma float_control(pop)
#elif defined(__GNUC__)
#pragma GCC pop_options
#endif

/* Length, computed without overflow or underflow for any finite vector. */
PHONGDEF float phong_length(phong_vec3 v);
/* v / |v|; the zero vector when v is zero or not finite (never NaN). */
PHONGDEF phong_vec3 phong_normalize(phong_vec3 v);

PHONGDEF phong_mat4 phong_mat4_identity(void);
PHONGDEF phong_mat4 phong_mat4_mul(phong_mat4 a, phong_mat4 b); /* a * b */
PHONGDEF phong_mat4 phong_mat4_translate(phong_vec3 t);
PHONGDEF phong_mat4 phong_mat4_scale(phong_vec3 s);
/* Rotation by angle (radians, counter-clockwise looking down the axis toward the origin). */
PHONGDEF phong_mat4 phong_mat4_rotate(float angle, phong_vec3 axis);
/* View matrix of a camera at eye looking at center (gluLookAt). */
PHONGDEF phong_mat4 phong_mat4_look_at(phong_vec3 eye, phong_vec3 center, phong_vec3 up);
/* OpenGL-style projections: eye space to clip space, NDC z in [-1, 1]. fovy in radians. */
PHONGDEF phong_mat4 phong_mat4_perspective(float fovy, float aspect, float znear, float zfar);
PHONGDEF phong_mat4 phong_mat4_ortho(float left, float right, float bottom, float top, float znear,
                                     float zfar);
PHONGDEF phong_mat4 phong_mat4_transpose(phong_mat4 a);
/* Inverse of a; returns 0 (and leaves *out unchanged) when a is singular or
 * not finite, or out is NULL. */
PHONGDEF int phong_mat4_inverse(phong_mat4 a, phong_mat4 *out);
PHONGDEF phong_vec3 phong_mat4_point(phong_mat4 a, phong_vec3 p);     /* w = 1, divided back */
PHONGDEF phong_vec3 phong_mat4_direction(phong_mat4 a, phong_vec3 d); /* w = 0 */

/* =========================================================================
 * LIGHTS, MATERIALS, THE LIGHTING EQUATION
 * ========================================================================= */

typedef enum phong_light_type {
    PHONG_LIGHT_DIRECTIONAL = 0, /* at infinity, parallel rays */
    PHONG_LIGHT_POSITIONAL = 1   /* at a point; spot, cone, attenuation apply */
} phong_light_type;

/* Beam shaping of a positional light (phong_light.beam, bits that compose). */
#define PHONG_BEAM_SPOT 1u /* (cos a)^spot_exponent, EQ 7 */
#define PHONG_BEAM_CONE 2u /* hard cut-off at cone_angle, EQ 8-9 */

typedef enum phong_attenuation {
    PHONG_ATTEN_NONE = 0,
    PHONG_ATTEN_INVERSE = 1,  /* f = min(1, atten / D), EQ 10 */
    PHONG_ATTEN_QUADRATIC = 2 /* f = min(1, 1 / (c1 + c2 D + c3 D^2)), EQ 11 */
} phong_attenuation;

/* A light. Zero-initialised it is a directional light of intensity 0 (it
 * adds nothing); the constructors below fill it in the course's terms. */
typedef struct phong_light {
    phong_light_type type;
    phong_vec3 color; /* c, RGB, usually in [0, 1] */
    float intensity;  /* I; Ij = I * c */
    /* directional: the direction TOWARD the light (the l of EQ 4); need not be unit */
    phong_vec3 direction;
    phong_vec3 position; /* positional */
    unsigned beam;       /* 0 or PHONG_BEAM_SPOT | PHONG_BEAM_CONE */
    phong_vec3 axis;     /* spot/cone axis, pointing from the light outward */
    float spot_exponent; /* EQ 7, >= 0 */
    float cone_angle;    /* EQ 8-9 half-angle in radians, in [0, pi] */
    phong_attenuation attenuation;
    float atten;      /* EQ 10 numerator, >= 0 */
    float c1, c2, c3; /* EQ 11 coefficients, >= 0 */
} phong_light;

/* Constructors, named after the course's light types. They compose: build a
 * positional light, then set beam/attenuation fields of the result. */
PHONGDEF phong_light phong_light_directional(phong_vec3 toward_light, phong_vec3 color,
                                             float intensity);
PHONGDEF phong_light phong_light_positional(phong_vec3 position, phong_vec3 color, float intensity);
PHONGDEF phong_light phong_light_spot(phong_vec3 position, phong_vec3 axis, float spot_exponent,
                                      phong_vec3 color, float intensity);
PHONGDEF phong_light phong_light_cone(phong_vec3 position, phong_vec3 axis, float half_angle,
                                      phong_vec3 color, float intensity);
/* EQ 10: f(D) = min(1, atten / D). */
PHONGDEF phong_light phong_light_attenuated(phong_vec3 position, float atten, phong_vec3 color,
                                            float intensity);
/* EQ 11: f(D) = min(1, 1 / (c1 + c2 D + c3 D^2)). */
PHONGDEF phong_light phong_light_attenuated_quadratic(phong_vec3 position, float c1, float c2,
                                                      float c3, phong_vec3 color, float intensity);

/* Surface model. Zero-initialised it is black (renders 0). */
typedef struct phong_material {
    phong_vec3 cd; /* diffuse colour (also used by the ambient term) */
    phong_vec3 cs; /* specular colour, the colour of the highlights */
    float m;       /* specular exponent, >= 0 */
    float ka, kd, ks;
    /* The ambient term's own colour, for models whose ambient colour is not
     * Cd (an MTL file's Ka): the term is then ca (ka Ia), and vertex colours
     * do not change it. All zero (as phong_material_make and the presets
     * leave it): Cd (ka Ia), the course's model. Set it to zero when you fill
     * a material field by field. */
    phong_vec3 ca;
} phong_material;

#define PHONG_KA_DEFAULT 0.4f
#define PHONG_KD_DEFAULT 0.6f
#define PHONG_KS_DEFAULT 0.4f

/* A material with the course's common coefficients ka 0.4, kd 0.6, ks 0.4. */
PHONGDEF phong_material phong_material_make(phong_vec3 cd, phong_vec3 cs, float m);
/* The course's Table 1, with the common coefficients. */
PHONGDEF phong_material phong_material_copper(void);  /* Cd .2 .05 .03, m 8,  Cs .6 .5 .1 */
PHONGDEF phong_material phong_material_plastic(void); /* Cd .6 .05 .05, m 40, Cs 1 1 1 */
PHONGDEF phong_material phong_material_pottery(void); /* Cd .5 .15 .05, m 1,  Cs .3 .1 .1 */
/* An MTL material in the course's terms, exactly: Cd = Kd, kd = 1, Cs = Ks,
 * ks = 1 (0 for illum 1), m = Ns; the ambient term Ka Ia as ka Cd Ia where
 * Ka is Kd (ka 1) or 0 (ka 0), else with ca = Ka, ka 1. illum 0 (colour Kd,
 * no lighting) gives Cd = Kd, ka 1, kd = ks = 0: drawn with ambient 1 and
 * no lights, as phong_draw_model does, that is Kd. */
PHONGDEF phong_material phong_material_from_mtl(phong_vec3 ka, phong_vec3 kd, phong_vec3 ks,
                                                float ns, int illum);

typedef enum phong_viewer {
    PHONG_VIEWER_LOCAL = 0,   /* v = normalize(eye - p) at every point */
    PHONG_VIEWER_INFINITE = 1 /* v = normalize(view_direction), one for all points */
} phong_viewer;

typedef enum phong_specular {
    PHONG_SPECULAR_REFLECT = 0, /* (r.v)^m with r of EQ 6 */
    PHONG_SPECULAR_BLINN = 1    /* (n.h)^m, h = normalize(l + v) */
} phong_specular;

/* Everything around the surface: ambient light, lights, viewer. */
typedef struct phong_lighting {
    phong_vec3 ambient; /* Ia, RGB */
    const phong_light *lights;
    int light_count;
    phong_viewer viewer;
    /* phong_shade only: phong_draw ignores these two and takes the eye from
     * the camera, r->view (see THE EYE in the manual at the top). */
    phong_vec3 eye;            /* local viewer: the eye position */
    phong_vec3 view_direction; /* infinite viewer: the direction toward the viewer */
    phong_specular specular;
    int two_sided; /* nonzero: light back faces with -n (draw: triangles seen clockwise;
                      phong_shade: points with n.v < 0) */
} phong_lighting;

/* A zeroed environment (no ambient, no lights, local viewer at the origin,
 * reflection-vector specular, one-sided): start from it and set what you
 * need. Warning-free in C and C++, where `= {0}` draws a
 * -Wmissing-field-initializers warning for every other field. */
PHONGDEF phong_lighting phong_lighting_defaults(void);

/* PHONG_OK, or what is wrong: NULL pointers, light_count < 0, non-finite
 * values, negative exponents/coefficients/intensities, cone_angle outside
 * [0, pi], unknown enum values, and (PHONG_ERROR_BAD_LIGHT) a zero direction
 * of a directional light or a zero axis of a spot or cone, which would
 * otherwise light nothing; a light of zero intensity or colour adds nothing
 * anyway and passes (a zeroed phong_light is valid). */
PHONGDEF phong_error phong_lighting_validate(const phong_lighting *env, const phong_material *mat);

/* Which check failed, for a message that names it: "light 2: light.cone_angle
 * must be in [0, pi] (radians)". */
typedef struct phong_validation {
    phong_error error; /* what phong_lighting_validate returns */
    int light;         /* index into env->lights of the light at fault, or -1 */
    const char *field; /* "light.cone_angle", "material.m", "lighting.ambient", ...; NULL if OK */
    const char *rule;  /* what the field must be: "finite", "in [0, 1e6]", ...; NULL if OK */
} phong_validation;

/* phong_lighting_validate that also fills *detail (may be NULL) with the
 * first check that failed, in the order phong_lighting_validate makes them.
 * phong_draw and phong_job_begin return the same error for the same input:
 * call this after one of them returns BAD_LIGHT, BAD_MATERIAL, NON_FINITE
 * or INVALID_ARGUMENT to learn whether lighting was the cause, and where. */
PHONGDEF phong_error phong_lighting_validate_detail(const phong_lighting *env,
                                                    const phong_material *mat,
                                                    phong_validation *detail);

/* The lighting equation at point p with normal n (EQ 1-6). Inputs are
 * assumed valid (see phong_lighting_validate); n need not be unit. A NULL
 * env or mat, light_count < 0, or lights NULL with light_count > 0, gives
 * black (0, 0, 0). */
PHONGDEF phong_vec3 phong_shade(const phong_lighting *env, const phong_material *mat, phong_vec3 p,
                                phong_vec3 n);

/* One light's part of the equation at a point (phong_shade_terms). */
typedef struct phong_light_terms {
    phong_vec3 l;        /* unit direction toward the light; zero when it has none (D = 0) */
    float distance;      /* D, positional lights (0 for directional ones) */
    float beam;          /* spot (cos a)^spot times cone 1 or 0 (EQ 7-9); 1 without either */
    float attenuation;   /* f(D) of EQ 10 or 11; 1 without (and where beam is 0) */
    phong_vec3 incident; /* Ij = I c beam attenuation */
    float nl;            /* n.l; the light adds nothing unless n.l > 0 */
    float rv;            /* r.v (n.h under Blinn; 1 - q above m = 64); 0 unless n.l > 0 */
    float spec;          /* max(0, r.v)^m; 0 unless n.l > 0 */
    phong_vec3 diffuse;  /* kd Cd Ij max(0, n.l) */
    phong_vec3 specular; /* ks Cs Ij spec */
    phong_vec3 sum;      /* Ij (kd Cd n.l + ks Cs spec): what the light adds, as phong_shade does */
} phong_light_terms;

/* The whole equation at a point (phong_shade_terms). */
typedef struct phong_terms {
    phong_vec3 n, v;    /* the unit normal as lit (reversed by two_sided) and unit v */
    phong_vec3 ambient; /* ka Cd Ia */
    phong_vec3 color;   /* ambient + (the lights' sums added in order): phong_shade's result */
    int light_count;    /* entries filled in the lights array */
} phong_terms;

/* phong_shade, term by term: returns phong_shade's colour (the same bits,
 * from the same code) and fills *terms (may be NULL) and the first
 * min(light_count, capacity) entries of lights (may be NULL). The sums are
 * phong_shade's own; a light's diffuse + specular differs from its sum only
 * by the rounding of the products. Invalid input (as phong_shade): black,
 * *terms zeroed. */
PHONGDEF phong_vec3 phong_shade_terms(const phong_lighting *env, const phong_material *mat,
                                      phong_vec3 p, phong_vec3 n, phong_terms *terms,
                                      phong_light_terms *lights, int capacity);

/* What one light delivers at p: returns Ij (RGB, after spot, cone and
 * attenuation) and stores the unit direction toward the light in *l
 * (may be NULL). Zero (and a zero *l) when the light cannot reach p or
 * light is NULL. */
PHONGDEF phong_vec3 phong_light_incident(const phong_light *light, phong_vec3 p, phong_vec3 *l);

#ifndef PHONG_NO_RASTER
/* =========================================================================
 * RASTERIZER: targets, meshes, drawing
 * ========================================================================= */

/* The largest target width or height. Screen coordinates are snapped to
 * 1/256 pixel and kept inside a guard band of twice the target (clipping
 * removes the rest), so every edge computation fits in 64-bit integers with
 * room to spare: |x|, |y| < 2^16 pixels * 2^8 = 2^24 units, products < 2^50. */
#define PHONG_MAX_TARGET_SIZE 16384

#define PHONG_BUFFER_RGB   1u /* float linear RGB, 3 floats a pixel */
#define PHONG_BUFFER_RGBA8 2u /* 8-bit RGBA, saturated, linear (sRGB when srgb is set) */
#define PHONG_BUFFER_DEPTH 4u /* float depth in [0, 1] */
/* 8-bit RGBA with sRGB-encoded colour: rgba8, and srgb set (what image
 * viewers expect; see CONVENTIONS in the manual). */
#define PHONG_BUFFER_SRGB8 (8u | PHONG_BUFFER_RGBA8)

/* A render target. Rows are contiguous, top row first, width pixels each.
 * Any of the buffers may be NULL: the draw writes those that exist (and
 * needs depth for the depth test). The caller may own the memory; depth
 * and rgba8 are fastest at different offsets within a 4 KB page (at the
 * same one, a load of one waits on a store to the other: flat shading
 * takes up to 1.6x as long), as phong_target_create allocates them. */
typedef struct phong_target {
    int width, height;
    float *rgb;
    unsigned char *rgba8;
    float *depth;
    int srgb; /* nonzero: rgba8 stores sRGB-encoded colour (PHONG_BUFFER_SRGB8 sets it) */
    /* Multisampling (see MULTISAMPLING in the manual). samples 0 or 1: the
     * plain target above, the pointers below unused. 4, 8 or 16: draws write
     * samples, and phong_target_resolve turns them into rgb, rgba8 and depth.
     * Sample k of pixel (x, y) is element (y * width + x) * samples + k: 3
     * floats (linear RGB) in sample_rgb, 1 in sample_depth (NULL: no depth
     * test). sample_state, a byte a pixel, says where a pixel's samples are:
     * 0 cleared (each is the pixel's rgb and depth, as the clear wrote them),
     * 2 alike (one triangle wrote them all: colour the pixel's rgb, depths in
     * sample_depth), 3 in sample_rgb and sample_depth, resolved; 1 the same,
     * not resolved yet (the state for a caller who writes samples). A draw
     * leaves rgb, rgba8 and depth resolved in every state but 1: the resolve
     * has only those to do. So a multisampled target needs rgb and
     * sample_state, and depth with sample_depth. Any other sample count is
     * PHONG_ERROR_INVALID_ARGUMENT. sample_alpha (optional, read with rgba8
     * only) holds each sample's alpha, a byte, indexed as sample_depth: in
     * states 0 and 2 the pixel's rgba8 alpha stands for every sample, in 1
     * and 3 each has its own (255 where a draw wrote it). Without it a
     * resolved pixel's alpha is 255. */
    int samples;
    float *sample_rgb;
    float *sample_depth;
    unsigned char *sample_state;
    unsigned char *sample_alpha;
} phong_target;

/* Allocates the buffers named in `buffers` (PHONG_BUFFER_* bits); the
 * target is zeroed first, so on failure phong_target_destroy is harmless. */
PHONGDEF phong_error phong_target_create(phong_target *t, int width, int height, unsigned buffers);
/* A target with no buffers (every field 0, one sample): the start for a
 * target in the caller's memory, whose pointers and size the caller sets. */
PHONGDEF phong_target phong_target_defaults(void);
/* Frees buffers allocated by phong_target_create and zeroes *t. */
PHONGDEF void phong_target_destroy(phong_target *t);
/* Fills every buffer that exists: colour (rgba8 alpha 255) and depth. */
PHONGDEF void phong_target_clear(phong_target *t, phong_vec3 color, float depth);
/* The same for the pixels [x0, x1) x [y0, y1) only (clamped to the target),
 * e.g. the tile a thread is about to rasterize (phong_job_tile). */
PHONGDEF void phong_target_clear_rect(phong_target *t, int x0, int y0, int x1, int y1,
                                      phong_vec3 color, float depth);
/* The two above with rgba8's alpha given (saturated to [0, 1], rounded to
 * 8 bits, never sRGB-encoded): alpha 0 leaves what no draw covers
 * transparent, for compositing (see CONVENTIONS in the manual). */
PHONGDEF void phong_target_clear_rgba(phong_target *t, phong_vec3 color, float alpha, float depth);
PHONGDEF void phong_target_clear_rect_rgba(phong_target *t, int x0, int y0, int x1, int y1,
                                           phong_vec3 color, float alpha, float depth);

/* The multisample counts: 1 (none), 4, 8, 16. */
#define PHONG_MAX_SAMPLES 16
/* phong_target_create with `samples` samples a pixel: also allocates rgb
 * (even when buffers lacks PHONG_BUFFER_RGB), sample_rgb and sample_state,
 * sample_depth when buffers has PHONG_BUFFER_DEPTH and sample_alpha when it
 * has PHONG_BUFFER_RGBA8. samples 0 or 1 is
 * phong_target_create; a count other than 0, 1, 4, 8, 16 is
 * PHONG_ERROR_INVALID_ARGUMENT (and *t zeroed). */
PHONGDEF phong_error phong_target_create_samples(phong_target *t, int width, int height,
                                                 unsigned buffers, int samples);
/* Resolves the samples of pixels [x0, x1) x [y0, y1) (clamped to the target)
 * into rgb, rgba8 and depth, those that exist: colour is the mean of the
 * samples in linear light (a box filter; then saturated and, with srgb set,
 * sRGB-encoded for rgba8), depth the nearest sample's. The draws resolve
 * every pixel they touch as they go, so only pixels of state 1 (samples a
 * caller wrote) have work to do; calling it after the draws costs a scan of
 * the states. Nothing to do (PHONG_OK) for a target of one sample.
 * PHONG_ERROR_INVALID_ARGUMENT for a NULL t or a multisampled target without
 * the buffers it needs. The rect form is for tiles: resolve a tile after its
 * phong_job_tile calls, on the same thread. */
PHONGDEF phong_error phong_target_resolve(phong_target *t);
PHONGDEF phong_error phong_target_resolve_rect(phong_target *t, int x0, int y0, int x1, int y1);
/* Offset of sample k of a `samples`-sample pixel from the pixel centre, in
 * 1/16 pixel, y down (the table in MULTISAMPLING). PHONG_ERROR_INVALID_ARGUMENT
 * (and nothing stored) for a bad count, k outside [0, samples) or a NULL. */
PHONGDEF phong_error phong_sample_offset(int samples, int k, int *dx16, int *dy16);

/* An indexed triangle mesh. normals and colors are optional (NULL);
 * colors, when present, are a per-vertex Cd replacing the material's. */
typedef struct phong_mesh {
    phong_vec3 *positions;
    phong_vec3 *normals;
    phong_vec3 *colors;
    int vertex_count;
    unsigned *indices; /* 3 per triangle */
    int triangle_count;
} phong_mesh;

/* The most vertices, and the most triangles, a mesh (or a job) may have:
 * every count and index sum below fits an int. */
#define PHONG_MAX_MESH_SIZE (1 << 26)

/* An empty mesh (no arrays, counts 0): the start for a mesh in the
 * caller's memory (set the pointers and counts; free it yourself). */
PHONGDEF phong_mesh phong_mesh_defaults(void);

/* Generators (allocate; free with phong_mesh_free). Normals are the exact
 * analytic ones. All are counter-clockwise seen from outside. */
/* Unit UV sphere: `segments` around the y axis, `rings` from pole to pole,
 * (rings+1)*(segments+1) vertices, poles as single triangles,
 * 2*segments*(rings-1) triangles. segments >= 3, rings >= 2. */
PHONGDEF phong_error phong_mesh_sphere(phong_mesh *m, int segments, int rings);
/* The square [-1,1]^2 in the plane z = 0, facing +z, nx by ny cells. */
PHONGDEF phong_error phong_mesh_plane(phong_mesh *m, int nx, int ny);
/* The cube [-1,1]^3, 24 vertices (each face its own normal), 12 triangles. */
PHONGDEF phong_error phong_mesh_cube(phong_mesh *m);
/* Torus around the y axis: major radius R, minor radius r. */
PHONGDEF phong_error phong_mesh_torus(phong_mesh *m, float major_radius, float minor_radius,
                                      int segments, int rings);
/* Frees what the generators and phong_mesh_normals allocated; zeroes *m. */
PHONGDEF void phong_mesh_free(phong_mesh *m);

/* Framing. phong_mesh_bounds: the box [*lo, *hi] of the mesh's positions
 * (PHONG_ERROR_INVALID_ARGUMENT for a NULL or a mesh without positions,
 * PHONG_ERROR_NON_FINITE for a position that is not finite). */
PHONGDEF phong_error phong_mesh_bounds(const phong_mesh *m, phong_vec3 *lo, phong_vec3 *hi);
/* A camera that frames the box [lo, hi] (in world space; a model matrix's
 * box is the box of its transformed corners) from direction `from` (from
 * the box's centre toward the camera) with `up`, for
 * phong_mat4_perspective(fovy, aspect, *znear, *zfar): *center is the box's
 * centre and *eye the nearest point along `from` from which every corner of
 * the box lies within 1 - margin of the image's half-width and half-height
 * (margin in [0, 1): the part of each half left free), reaching it on one
 * side; near and far hold the box with room. Then
 *     r.view = phong_mat4_look_at(eye, center, up);
 *     r.projection = phong_mat4_perspective(fovy, aspect, znear, zfar);
 * PHONG_ERROR_INVALID_ARGUMENT for a box that is not finite or has lo > hi
 * or is a point, a zero `from`, `up` along `from`, fovy outside (0, pi),
 * aspect <= 0 or a margin outside [0, 1); nothing is written then. */
PHONGDEF phong_error phong_camera_fit(phong_vec3 lo, phong_vec3 hi, phong_vec3 from, phong_vec3 up,
                                      float fovy, float aspect, float margin, phong_vec3 *eye,
                                      phong_vec3 *center, float *znear, float *zfar);

typedef enum phong_normal_weight {
    PHONG_NORMALS_MEAN = 0, /* the course's rule: plain mean of facet normals */
    PHONG_NORMALS_AREA = 1, /* facet normals weighted by area */
    PHONG_NORMALS_ANGLE = 2 /* weighted by the facet's angle at the vertex */
} phong_normal_weight;

/* Face normal of triangle t (unit, from its winding; zero if degenerate,
 * and zero when m or its arrays are NULL, t is outside [0, triangle_count)
 * or an index of t is outside [0, vertex_count)). */
PHONGDEF phong_vec3 phong_mesh_face_normal(const phong_mesh *m, int t);
/* Builds *out from m with vertex normals averaged over the facets that share
 * each vertex. crease_angle (radians) > 0 splits vertices where facets meet
 * at a sharper angle than that, so sharp edges stay sharp (the course's
 * Figure 10); 0 averages over all facets. Keeps colors. Allocates *out.
 * O(n log n) in the corners. Where more than 256 distinct facet normals at
 * one point need the crease test, corners in one cube-map cell (at most 256
 * cells) share the crease sum of one facet normal of that cell; otherwise
 * each corner's own. Up to 2^26 triangles. */
PHONGDEF phong_error phong_mesh_normals(const phong_mesh *m, phong_mesh *out,
                                        phong_normal_weight weight, float crease_angle);

typedef enum phong_shading {
    PHONG_SHADING_DEFAULT = 0, /* = PHONG_SHADING_PHONG */
    PHONG_SHADING_FLAT = 1,    /* one colour per facet: the equation at its centroid, face normal */
    PHONG_SHADING_GOURAUD = 2, /* equation at the vertices, colours interpolated */
    PHONG_SHADING_PHONG = 3    /* normal and position interpolated, equation per pixel */
} phong_shading;

typedef enum phong_cull {
    PHONG_CULL_NONE = 0,
    PHONG_CULL_BACK = 1, /* drop triangles clockwise on screen */
    PHONG_CULL_FRONT = 2
} phong_cull;

/* Interpolation and depth flags (phong_render.flags). */
#define PHONG_AFFINE         1u /* screen-affine interpolation (the course's), not perspective-correct */
#define PHONG_NO_DEPTH_TEST  2u /* draw every fragment */
#define PHONG_NO_DEPTH_WRITE 4u /* test but do not update depth */
#define PHONG_GENERIC        8u /* use the general kernel (tests compare it with the specialised ones) */

/* A draw's state. Zero-initialised means: identity matrices, Phong
 * shading, no culling, perspective-correct, depth test on, whole target. */
typedef struct phong_render {
    phong_mat4 model;      /* all zeros = identity */
    phong_mat4 view;       /* all zeros = identity; lights are given in world space */
    phong_mat4 projection; /* all zeros = identity (orthographic, NDC = eye space) */
    phong_shading shading;
    phong_cull cull;
    unsigned flags;
    /* Pixels outside [x0, x1) x [y0, y1) are left untouched; all zero means the
     * whole target. Tiles of one frame drawn separately give the same bits as
     * the whole frame drawn at once. */
    int x0, y0, x1, y1;
    /* Optional caller-owned working memory of scratch_bytes bytes, aligned
     * as malloc aligns (see phong_draw_scratch_bytes). When it is large
     * enough, the draw allocates nothing; otherwise it allocates its own. */
    void *scratch;
    size_t scratch_bytes;
} phong_render;

/* The default draw state: identity model, view and projection (spelled
 * out, so they can be multiplied onto), and the zero defaults above. The
 * warning-free way to start one in C and C++ (in C++ `phong_render r{};`
 * works too; `= {0}` warns under -Wextra there). */
PHONGDEF phong_render phong_render_defaults(void);

/* Counters a draw adds to (the caller zeroes them: phong_stats_defaults). */
typedef struct phong_stats {
    long triangles;  /* submitted */
    long culled;     /* back/front-face culled */
    long clipped;    /* entirely outside the view volume */
    long degenerate; /* zero area on screen */
    /* NaN/Inf in positions, normals, colours or transformed vertices, or a
     * perspective divide past float: 1/w, or a varying times it, above 1e24 */
    long non_finite;
    long pixels;    /* fragments that passed the depth test and were written */
    long imprecise; /* clipped where double precision ran out: drawn as computed */
} phong_stats;

/* All counters 0: `phong_stats st = phong_stats_defaults();` (in C++,
 * `phong_stats st{};` too; `= {0}` warns under -Wextra there). */
PHONGDEF phong_stats phong_stats_defaults(void);

/* Bytes of working memory a draw of this mesh with light_count lights
 * needs (transformed vertices and eye-space lights; about 100 bytes a vertex).
 * 0 means invalid input: mesh NULL, light_count < 0, or a mesh phong_draw
 * rejects as PHONG_ERROR_INVALID_ARGUMENT (negative or too large counts,
 * arrays missing). Valid input always needs at least 1 byte. */
PHONGDEF size_t phong_draw_scratch_bytes(const phong_mesh *mesh, int light_count);

/* Draws mesh into t. Lighting happens in eye space: lights are transformed
 * by r->view, the eye is the camera (env->eye and env->view_direction are
 * not used, nor checked; an infinite viewer looks along -Z, so v = +Z in eye
 * space).
 * A draw allocates its working memory unless r->scratch provides it, and,
 * when Gouraud or Phong shading needs vertex normals the mesh lacks, a
 * temporary copy of the mesh with mean-rule normals (phong_mesh_normals).
 * The per-pixel path never allocates. */
PHONGDEF phong_error phong_draw(phong_target *t, const phong_mesh *mesh, const phong_material *mat,
                                const phong_lighting *env, const phong_render *r,
                                phong_stats *stats);

/* The instruction set a draw started now shades its pixels with: "avx512"
 * (16 lanes), "avx2" (8), "sse2" (4; x86 without either, or the environment
 * variable PHONG_ISA narrowing the choice), "neon" (4; AArch64), "simd128"
 * (4; WebAssembly built with -msimd128) or "c" (one lane: PHONG_NO_SIMD,
 * another target, or a compiler other than GCC or Clang). Every path gives
 * the same bits. */
PHONGDEF const char *phong_isa(void);

/* Staged draws, for the caller's threads. phong_draw runs validate -> prepare
 * -> vertex stage -> triangle setup -> tile raster on the calling thread; a
 * job runs the same stages as separate calls that threads can share:
 *
 *   phong_job_begin      validate and prepare (one thread); a whole frame of
 *                        objects: phong_job_begin_frame
 *   phong_job_next       the next part or tile for a thread (optional)
 *   phong_job_vertices   part k of the vertex stage, k < parts
 *   phong_job_triangles  part k of triangle setup and binning to tiles
 *   phong_job_tile       rasterize tile i, i < phong_job_tile_count()
 *   phong_job_end        add the counters to *stats, free what begin allocated
 *
 * Every phong_job_vertices call must finish before any phong_job_triangles
 * call starts, and all of those before any phong_job_tile (a barrier between
 * the phases). Within a phase the calls take different parts or tiles and
 * may run on any thread in any order. A call out of that order (a triangle
 * part before every vertex part has run, a vertex part after a triangle
 * part, a tile before every triangle part), and any call after
 * phong_job_end on a job in the caller's memory, returns
 * PHONG_ERROR_INVALID_ARGUMENT and does nothing. The pixels are
 * bit-identical to phong_draw's for every tile size, part count, tile order
 * and thread count.
 * Several jobs into one target compose too: run tile i of each job in
 * submission order (tiles of different index are independent), and the
 * result is that of the draws one after another (one frame job does the
 * same with fewer barriers). Tiles cover the whole target in rows of
 * tiles_x = ceil(width / tile_width); tile i is column i % tiles_x, row
 * i / tiles_x. The library starts no thread; the manual's THREADS section
 * and examples/bench.c show a pthreads frame loop. */
#define PHONG_MAX_PARTS 1024

/* How a job is split. Zero-initialised: one tile (the whole target), one
 * part, working memory allocated by phong_job_begin. */
typedef struct phong_job_desc {
    int tile_width, tile_height; /* pixels; 0 or more than the target: the target's size */
    int parts; /* ranges of vertices and of triangles, 1..PHONG_MAX_PARTS; 0 = 1 */
    /* Threads that take parts and tiles with phong_job_next,
     * 1..PHONG_MAX_PARTS; 0 = parts. */
    int threads;
    /* Optional caller-owned memory of phong_job_bytes() bytes, aligned as
     * malloc aligns; the job lives in it until phong_job_end. When it is
     * NULL or too small, phong_job_begin allocates its own. */
    void *memory;
    size_t memory_bytes;
} phong_job_desc;

typedef struct phong_job phong_job; /* opaque */

/* Working memory of a job drawing mesh into t with light_count lights, split
 * as d says (vertices, lights, bins: about 100 bytes a vertex and 22 a
 * triangle). A mesh without normals under Gouraud or Phong shading needs
 * its normals made, which allocates in phong_job_begin. 0 for invalid input. */
PHONGDEF size_t phong_job_bytes(const phong_target *t, const phong_mesh *mesh, int light_count,
                                const phong_job_desc *d);
/* Validates every argument as phong_draw does (nothing is written on error)
 * and prepares the draw; *job is NULL on error. */
PHONGDEF phong_error phong_job_begin(phong_job **job, phong_target *t, const phong_mesh *mesh,
                                     const phong_material *mat, const phong_lighting *env,
                                     const phong_render *r, const phong_job_desc *d);

/* One object of a frame: the arguments of one phong_draw call (render may
 * be NULL, as there). */
typedef struct phong_object {
    const phong_mesh *mesh;
    const phong_material *material;
    const phong_lighting *lighting;
    const phong_render *render;
} phong_object;

/* A job for a whole frame: count >= 1 objects drawn in the order given, the
 * pixels and counters those of phong_draw called for each in turn. Its parts
 * split all the objects' vertices and triangles together and each tile
 * draws every object's triangles in order, so a frame has three barriers
 * whatever its object count. Every object is validated as phong_draw
 * validates (the first failure's error is returned; nothing is written). */
PHONGDEF phong_error phong_job_begin_frame(phong_job **job, phong_target *t,
                                           const phong_object *objects, int count,
                                           const phong_job_desc *d);
/* Working memory of phong_job_begin_frame for these objects (phong_job_bytes'
 * rule, summed); 0 for invalid input. */
PHONGDEF size_t phong_job_frame_bytes(const phong_target *t, const phong_object *objects, int count,
                                      const phong_job_desc *d);
PHONGDEF int phong_job_tile_count(const phong_job *job);
PHONGDEF int phong_job_part_count(const phong_job *job);
/* PHONG_ERROR_INVALID_ARGUMENT for a NULL job, a part or tile out of range,
 * or a call out of phase order (above). */
PHONGDEF phong_error phong_job_vertices(phong_job *job, int part);
PHONGDEF phong_error phong_job_triangles(phong_job *job, int part);
PHONGDEF phong_error phong_job_tile(phong_job *job, int tile);
/* Which calls phong_job_next hands out: phong_job_vertices parts,
 * phong_job_triangles parts or phong_job_tile tiles. */
typedef enum phong_job_phase {
    PHONG_JOB_VERTICES,
    PHONG_JOB_TRIANGLES,
    PHONG_JOB_TILES
} phong_job_phase;
/* The next part or tile of `phase` for thread `thread` (0 <= thread < the
 * desc's threads) to run, or -1 when none is left (or for a call out of
 * phase order, or bad arguments). Thread k owns a contiguous run, the k-th
 * of `threads` equal runs of the phase's parts or tiles, and takes it front
 * to back; a thread whose run is done takes the last one of the run with the
 * most left (with GCC, Clang or MSVC; other compilers keep each thread to
 * its run). Each is handed out once, to one thread; which thread does not
 * change the pixels. A thread's loop for a frame:
 *
 *     while ((k = phong_job_next(job, PHONG_JOB_VERTICES, id)) >= 0)
 *         phong_job_vertices(job, k);
 *     // barrier; the same for PHONG_JOB_TRIANGLES; barrier; then tiles */
PHONGDEF int phong_job_next(phong_job *job, phong_job_phase phase, int thread);
/* Adds the job's counters to *stats (may be NULL); the job is gone afterwards. */
PHONGDEF void phong_job_end(phong_job *job, phong_stats *stats);
/* The zero-initialised split above (one tile, one part, memory allocated by
 * phong_job_begin), warning-free in C and C++. */
PHONGDEF phong_job_desc phong_job_desc_defaults(void);
/* A split for `threads` threads (1..PHONG_MAX_PARTS; fewer or more are
 * clamped) drawing into t, measured to scale: tiles are bands of t's full
 * width, each about 512 KB of what a clear writes (a band is cleared and
 * drawn while it is in a core's cache; 2 MB multisampled), at least two a
 * thread; four parts a thread (at
 * most PHONG_MAX_PARTS); memory allocated by phong_job_begin. On a 2-core
 * machine it was the fastest band count, or within 3% of it, at 256x256,
 * 1024x1024 and 4096x4096, at 1 and 4 samples (examples/README.md). */
PHONGDEF phong_job_desc phong_job_desc_for(const phong_target *t, int threads);

#ifndef PHONG_NO_STDIO
/* Writes P6 (8-bit RGB) from rgba8, or from rgb saturated if there is no
 * rgba8. A regular file (or a new one) is replaced atomically: the image
 * goes to a temporary "PATH.XXXXXXXX.part" (the name cut to fit 255 bytes),
 * created exclusively (it never is an existing file) in the directory of
 * the file it replaces, with that file's permissions (POSIX), then
 * renamed over it, so `path` holds the old file or the whole new image,
 * never a part, even with other writers at once. A symbolic link is
 * followed: its target is replaced and the link stays; a loop of links is
 * PHONG_ERROR_IO (errno ELOOP), and a link in a sticky world-writable
 * directory (as /tmp) is followed only when the caller or the directory's
 * owner owns it, as the kernel's protected_symlinks has it (else
 * PHONG_ERROR_IO, errno EACCES: another user's link cannot redirect the
 * write). A device or FIFO is
 * written in place. On failure nothing is left but what was there (the
 * temporary is removed); only a device or FIFO may have taken part of the
 * image. The same holds for the other writers. */
PHONGDEF phong_error phong_write_ppm(const char *path, const phong_target *t);
/* Writes PFM (float RGB, little-endian, bottom row first as PFM wants) from rgb. */
PHONGDEF phong_error phong_write_pfm(const char *path, const phong_target *t);
/* Writes an 8-bit RGB array (w*h*3 bytes, top row first) as P6. */
PHONGDEF phong_error phong_write_ppm_rgb8(const char *path, const unsigned char *rgb, int width,
                                          int height);
/* Writes n bytes (an image encoded by the caller: a PNG, say) to path with
 * the writers' guarantees above. */
PHONGDEF phong_error phong_write_bytes(const char *path, const void *data, size_t n);
/* Reads a P6 file with maxval 255 (comments allowed); *rgb is allocated
 * (w*h*3 bytes), free it with phong_free. PHONG_ERROR_IO when the file
 * cannot be opened or read (a directory), PHONG_ERROR_FORMAT when it is not
 * such a P6 file. */
PHONGDEF phong_error phong_read_ppm(const char *path, unsigned char **rgb, int *width, int *height);
/* Reads a whole text file of at most max_bytes into *text (allocated, free
 * it with phong_free; not NUL-terminated) and its size into *len. A file of
 * exactly max_bytes is read; a longer one (or an endless device) is
 * PHONG_ERROR_BAD_SIZE after reading max_bytes + 1 bytes, never more. A NUL
 * byte is no text: PHONG_ERROR_FORMAT as soon as the block holding it is
 * read (binary files and /dev/zero fail at once). PHONG_ERROR_IO when the
 * file cannot be opened or read. On failure *text is NULL and msg (msg_size
 * bytes; NULL with 0) says why, naming the line of a NUL. */
PHONGDEF phong_error phong_read_text(const char *path, size_t max_bytes, char **text, size_t *len,
                                     char *msg, size_t msg_size);
#ifndef PHONG_NO_PNG
/* Writes an 8-bit PNG of rgba8 (RGBA when some alpha is not 255, else RGB),
 * or of rgb saturated (and encoded, with srgb set) if there is no rgba8,
 * with the writers' guarantees above. Compressed as encoders do (each row's
 * filter chosen, then deflate with Huffman codes: within a percent or two
 * of zlib's level 6, a rendered frame a tenth to a twentieth of its PPM);
 * data that does not shrink is stored. Allocates about three times the
 * image. */
PHONGDEF phong_error phong_write_png(const char *path, const phong_target *t);
/* The same from width * height pixels of `channels` bytes (3 RGB, 4 RGBA),
 * top row first; with 4, the alpha is kept when some pixel's is not 255. */
PHONGDEF phong_error phong_write_png_pixels(const char *path, const unsigned char *pixels,
                                            int width, int height, int channels);
#endif
#endif

#ifndef PHONG_NO_OBJ
/* =========================================================================
 * OBJ MESHES: Wavefront OBJ text to a phong_mesh
 * =========================================================================
 * What is read:
 *   v x y z [w]      a position; w (a rational-curve weight) is checked and ignored
 *   v x y z r g b    a position and its colour (MeshLab's form), >= 0, taken as
 *                    the vertex's linear Cd; every v line has one or none does
 *   vn x y z         a normal
 *   vt ...           counted (so that v/vt indices can be checked), otherwise ignored
 *   f c1 c2 c3 ...   a face; each corner is v, v/vt, v//vn or v/vt/vn. Indices
 *                    start at 1; a negative index counts back from the last
 *                    element defined so far (-1 = the latest). An index must
 *                    refer to an element defined above the face. Polygons with
 *                    more than 3 corners are fanned: (c1 c2 c3), (c1 c3 c4), ...
 *   # ...            a comment, also after a statement
 *   anything else    (o, g, s, usemtl, mtllib, l, p, ...) is ignored
 * Lines end with \n or \r\n; a UTF-8 byte order mark at the start is
 * skipped. Numbers are decimal ([+-] digits [. digits] [e [+-] digits], any
 * length); NaN, infinities and values that overflow a float are errors.
 * The mesh: if every face corner names a normal, each distinct (v, vn) pair
 * becomes one vertex with that position and normal (OBJ indexes them
 * separately); otherwise normals are dropped and the vertices are the v
 * lines in order, so that the draw makes vertex normals. colors holds the
 * v lines' colours, vertex by vertex (NULL without them): they take Cd's
 * place in the draw, as that field does.
 * The arrays come from PHONG_MALLOC: free the mesh with phong_mesh_free.
 * Errors: PHONG_ERROR_FORMAT (syntax), PHONG_ERROR_BAD_INDEX (an index out
 * of range), PHONG_ERROR_NON_FINITE, PHONG_ERROR_BAD_SIZE (a limit below
 * exceeded), PHONG_ERROR_OUT_OF_MEMORY, PHONG_ERROR_IO,
 * PHONG_ERROR_INVALID_ARGUMENT; *err (may be NULL) gets the 1-based line (0
 * when the error is not about one line) and a message saying what was
 * expected, so a caller prints "file:line: message". On failure *mesh is
 * zeroed. Any input is safe: nothing is read outside [text, text + len). */
#define PHONG_OBJ_MAX_VERTICES  (1L << 24) /* of each of v, vn, vt and mesh vertices */
#define PHONG_OBJ_MAX_TRIANGLES (1L << 24)
#define PHONG_OBJ_MAX_FILE      ((size_t)1 << 30) /* bytes phong_obj_load reads */

typedef struct phong_obj_error {
    int line;          /* 1-based; 0 when the error is not about one line */
    char message[128]; /* what was expected, NUL-terminated */
} phong_obj_error;

/* Parses OBJ text of len bytes (no NUL terminator needed) into *mesh. */
PHONGDEF phong_error phong_obj_parse(const char *text, size_t len, phong_mesh *mesh,
                                     phong_obj_error *err);
/* The OBJ reader's numbers, for parsers of your own: the bytes [s, e) as a
 * decimal number, [+-] (digits [. digits] | . digits) [e [+-] digits], with
 * '.' as the point whatever the locale. 1: *out is it, correctly rounded
 * to float (once, to nearest, ties to even; 3.4028235e38 is FLT_MAX); 0: not
 * such a number (*out untouched); -1: such a number, but one that rounds
 * past FLT_MAX (or no memory for a copy of a very long one). */
PHONGDEF int phong_parse_float(const char *s, const char *e, float *out);
#ifndef PHONG_NO_STDIO
/* Reads the file at path (phong_read_text, at most PHONG_OBJ_MAX_FILE
 * bytes) and parses it. */
PHONGDEF phong_error phong_obj_load(const char *path, phong_mesh *mesh, phong_obj_error *err);
#endif

/* OBJ with its MTL materials: a model is the mesh of the file (as
 * phong_obj_parse makes it, but for two things: its vertices are renumbered
 * so that each group's are contiguous, a vertex that two groups share
 * written once for each, and a file without normals gets the ones
 * phong_draw would make for the whole mesh, so faces of two materials
 * that meet share them) and its groups: the runs of triangles between
 * usemtl statements, each with its material. phong_draw_model draws them
 * all; group g alone is phong_draw(t, &model.groups[g].mesh, material, ...)
 * and, for threads, each group is one phong_object of a frame job.
 * An MTL material maps onto the course's model exactly (see
 * phong_material_from_mtl). Read and drawn: newmtl, Ka, Kd, Ks (1 or 3
 * numbers), Ns, illum 0, 1 and 2. What a full MTL renderer would draw and
 * this one does not is counted and named in `unsupported`, never dropped
 * silently: texture maps (map_Kd, bump, ...), illum 3 to 10 (drawn as 2),
 * transparency (d < 1, Tr > 0: drawn opaque), emission (Ke not 0), other
 * statements, a usemtl name no MTL file defines and an mtllib file that
 * cannot be read (those groups take the caller's material). Ni, Tf and
 * sharpness change nothing in illum 0-2 and are ignored. A newmtl starts
 * from Ka 0, Kd 0.8, Ks 0, Ns 0, illum 2; a name defined twice keeps its
 * last definition. Errors in an MTL file (its syntax, values < 0, more than
 * PHONG_MTL_MAX_MATERIALS) fail the load with err->line the mtllib
 * statement's line and a message "FILE:LINE: what was expected". */
#define PHONG_MTL_NAME_MAX      64 /* bytes of a material name, NUL included */
#define PHONG_MTL_MAX_MATERIALS 65536

typedef struct phong_obj_material {
    char name[PHONG_MTL_NAME_MAX];
    phong_material material;
    int illum; /* 0, 1 or 2, as drawn */
} phong_obj_material;

typedef struct phong_obj_group {
    int first_triangle, triangle_count; /* triangles of model.mesh */
    int first_vertex, vertex_count;     /* its vertices, a range of model.mesh's */
    int material;                       /* in model.materials; -1: the caller's */
    phong_mesh mesh;                    /* the group alone (its arrays point into the model's) */
} phong_obj_group;

typedef struct phong_obj_model {
    phong_mesh mesh; /* every group's triangles, in the file's order */
    phong_obj_group *groups;
    int group_count;
    phong_obj_material *materials;
    int material_count;
    int unsupported;            /* statements and names read but not drawn */
    char unsupported_list[200]; /* what they were: "map_Kd x3, illum 7 x1, ..." */
    unsigned *group_indices;    /* each group's indices from its first vertex */
} phong_obj_model;

/* Reads the OBJ at path and the MTL files its mtllib statements name (the
 * last mtllib statement: its names, or the rest of its line as one name
 * where that is a file; relative to the OBJ's folder unless absolute, ".."
 * as written; each at most PHONG_OBJ_MAX_FILE bytes). So an OBJ names the
 * files it reads: for one from a source you do not trust, read its MTL
 * yourself and call phong_obj_parse_model. Errors as phong_obj_load's, and
 * those above; on failure *model is zeroed. Free it with
 * phong_obj_model_free. */
#ifndef PHONG_NO_STDIO
PHONGDEF phong_error phong_obj_load_model(const char *path, phong_obj_model *model,
                                          phong_obj_error *err);
#endif
/* The same from text in memory: mtl (mtl_len bytes, NULL for none) stands
 * for the files the mtllib statements name. */
PHONGDEF phong_error phong_obj_parse_model(const char *obj, size_t obj_len, const char *mtl,
                                           size_t mtl_len, phong_obj_model *model,
                                           phong_obj_error *err);
PHONGDEF void phong_obj_model_free(phong_obj_model *model);
/* Draws every group in order with its material (a group without one:
 * `fallback`; NULL there is PHONG_ERROR_INVALID_ARGUMENT), each as
 * phong_draw(t, &group.mesh, material, env, r, stats) but for illum 0,
 * drawn as its constant colour Kd (ambient 1, no lights). Every material
 * is validated before anything is drawn; stats add up over the groups. */
PHONGDEF phong_error phong_draw_model(phong_target *t, const phong_obj_model *model,
                                      const phong_material *fallback, const phong_lighting *env,
                                      const phong_render *r, phong_stats *stats);
#endif /* PHONG_NO_OBJ */
#endif /* PHONG_NO_RASTER */

/* Frees memory the library allocated for the caller (phong_read_ppm,
 * phong_read_text). */
PHONGDEF void phong_free(void *p);

#ifdef __cplusplus
}
#endif
#endif /* PHONG_H */

/* ========================================================================= */
/*                              IMPLEMENTATION                               */
/* ========================================================================= */
/* The map, in file order (each section starts with a "---- name" banner):
 *   errors, initialisers, vectors and matrices   the plain types' functions
 *   lights and materials                        constructors, presets, validation
 *   the lighting equation                       the scalar equation: light
 *                                               preparation, powers, beams,
 *                                               phong_shade(_terms)
 *   render targets                              create, clear, sample patterns,
 *                                               the scalar resolve
 *   meshes, corner normals, OBJ meshes          generators, normals, the parser
 *   draw: shared state                          feature bits, the shader, the
 *                                               vertex records the stages pass
 *   draw: span kernels                          the instruction-set registry, the
 *                                               kernels table and the dispatch
 *   draw: validate, prepare, vertex stage, clipping, triangle setup,
 *         scanline rasterization, multisampling, tile raster
 *                                               the pipeline's stages, in order
 *                                               (DESIGN.md)
 *   draw: the whole draw on one thread          phong_draw: the stages composed
 *   draw: jobs for the caller's threads         phong_job_*: the same stages
 *                                               split by ranges and tiles
 *   image files, PNG files                      the one safe writer, PPM/PFM/PNG
 *   the span kernels' source (read once per instruction set): the vector
 *   layer, the equation on vectors, vertex and facet lighting, colours to the
 *   target, flat and Gouraud spans, Phong's packed fragments, the sample tests
 *   and the vector resolve.
 * Where a change goes: a new term of the equation, in the lighting equation
 * and the equation on vectors, the same operations in the same order (tests
 * compare their bits); a new instruction set, a registry row in "draw: span
 * kernels" and its block in the vector layer; a per-pixel change, in the
 * kernels' source against the vector layer alone; a per-triangle or
 * per-vertex change, in its stage, which phong_draw and the jobs share; a
 * new option of a draw, in phong_render, validate and prepare. */
#ifdef PHONG_IMPLEMENTATION
#ifndef PHONG__IMPLEMENTED
#define PHONG__IMPLEMENTED

#include <float.h>
#include <math.h>
#include <string.h>
#ifndef PHONG_NO_RASTER
#include <stdint.h>
#ifndef PHONG_NO_OBJ
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>  /* vsnprintf: the OBJ parser's messages */
#include <locale.h> /* localeconv: strtod reads the decimal point of the locale */
#include <stdlib.h> /* strtod */
#endif
#ifndef PHONG_NO_STDIO
#include <stdio.h>
#include <time.h>
/* POSIX files: exclusive creation, and telling devices, FIFOs and links
 * apart; each call used is visible even in strict ISO modes (-std=c99). */
#if defined(__unix__) || defined(__APPLE__)
#define PHONG__POSIX_IO 1
#include <errno.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#if defined(_POSIX_VERSION) && _POSIX_VERSION >= 200112L
#define PHONG__HAVE_LSTAT  1
#define PHONG__HAVE_FCHMOD 1
#elif defined(__GLIBC__) && defined(__LP64__) && !defined(__cplusplus)
/* glibc declares these only from POSIX.1-2001 on (so not under -std=c99
 * without _POSIX_C_SOURCE), yet they are in libc; on LP64 struct stat has
 * one layout, so the plain declarations are exact. */
#define PHONG__HAVE_LSTAT  1
#define PHONG__HAVE_FCHMOD 1
extern int lstat(const char *, struct stat *);
extern ssize_t readlink(const char *, char *, size_t);
extern int fchmod(int, mode_t);
#endif
/* Blocking SIGPIPE around a write to a pipe (phong__write_piped): the
 * signal set calls, from <signal.h> where the mode shows them (SIG_BLOCK
 * says so); glibc's strict modes hide them (they are in libc, the set 1024
 * bits on LP64); elsewhere no guard. */
#include <signal.h>
#if defined(SIG_BLOCK) && defined(SIG_SETMASK) && defined(SIGPIPE)
#define PHONG__SIGPIPE_GUARD 1
typedef sigset_t phong__sigset;
#define PHONG__SIG_BLOCK   SIG_BLOCK
#define PHONG__SIG_SETMASK SIG_SETMASK
#define phong__sigmask     sigprocmask /* the calling thread's mask, on Linux and the BSDs */
#elif defined(__GLIBC__) && defined(__LP64__) && !defined(__cplusplus) && defined(SIGPIPE)
#define PHONG__SIGPIPE_GUARD 1
typedef struct phong__sigset {
    unsigned long bits[1024 / (8 * sizeof(unsigned long))];
} phong__sigset;
#define PHONG__SIG_BLOCK     0 /* Linux's values */
#define PHONG__SIG_SETMASK   2
extern int sigprocmask(int, const phong__sigset *, phong__sigset *);
extern int sigemptyset(phong__sigset *);
extern int sigaddset(phong__sigset *, int);
extern int sigismember(const phong__sigset *, int);
extern int sigpending(phong__sigset *);
extern int sigwait(const phong__sigset *, int *);
#define phong__sigmask       sigprocmask
#endif
#endif
#endif
#endif

#if defined(PHONG_MALLOC) != defined(PHONG_FREE)
#error "phong.h: define both PHONG_MALLOC and PHONG_FREE, or neither"
#endif
#ifndef PHONG_MALLOC
#include <stdlib.h>
#define PHONG_MALLOC(n) malloc(n)
#define PHONG_FREE(p)   free(p)
#endif

/* Private helpers: static, and quiet when a PHONG_STATIC user calls only part of the API. */
#if defined(__GNUC__) || defined(__clang__)
#define PHONG__FN static __attribute__((unused))
#else
#define PHONG__FN static
#endif

/* A template: a function called with constant arguments that select its
 * work (a shading mode, a feature mask), inlined when optimising so each
 * call keeps only that work; never forced at -O0, where it would only cost
 * compile time. */
#if defined(__OPTIMIZE__) && (defined(__GNUC__) || defined(__clang__))
#define PHONG__TEMPLATE static inline __attribute__((always_inline))
#else
#define PHONG__TEMPLATE static inline
#endif

/* No contraction of a*b+c into one fused multiply-add anywhere in the
 * implementation, whatever the build's flags (-march=native or -mfma in
 * GCC's GNU modes, Clang's default, AArch64): every operation rounds as it
 * is written, so every build on every CPU gives the same bits. Restored at
 * the implementation's end. (Real #pragma lines: GCC 12 drops an optimize
 * pragma that comes through _Pragma.) */
#if defined(__clang__)
#pragma float_control(push)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC push_options
#pragma GCC optimize("fp-contract=off")
#elif defined(_MSC_VER)
#pragma fp_contract(off)
#else
#pragma STDC FP_CONTRACT OFF
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ---- errors -------------------------------------------------------------- */

PHONGDEF const char *phong_error_string(phong_error err) {
#define PHONG__ERROR_CASE(name, text) \
    case name:                        \
        return text;
    switch (err) {
        PHONG__ERROR_LIST(PHONG__ERROR_CASE)
    default:
        break;
    }
#undef PHONG__ERROR_CASE
    return "unknown error";
}

PHONGDEF void phong_free(void *p) {
    PHONG_FREE(p);
}

/* ---- initialisers (zeroed structs, warning-free in C and C++) ------------ */

PHONGDEF phong_lighting phong_lighting_defaults(void) {
    phong_lighting env;
    memset(&env, 0, sizeof env);
    return env;
}

#ifndef PHONG_NO_RASTER
PHONGDEF phong_render phong_render_defaults(void) {
    phong_render r;
    memset(&r, 0, sizeof r);
    r.model = phong_mat4_identity();
    r.view = r.model;
    r.projection = r.model;
    return r;
}

PHONGDEF phong_stats phong_stats_defaults(void) {
    phong_stats st;
    memset(&st, 0, sizeof st);
    return st;
}

PHONGDEF phong_target phong_target_defaults(void) {
    phong_target t;
    memset(&t, 0, sizeof t);
    return t;
}

PHONGDEF phong_mesh phong_mesh_defaults(void) {
    phong_mesh m;
    memset(&m, 0, sizeof m);
    return m;
}

PHONGDEF phong_job_desc phong_job_desc_defaults(void) {
    phong_job_desc d;
    memset(&d, 0, sizeof d);
    return d;
}

/* The bytes a clear writes a pixel of t. */
static long phong__clear_bytes(const phong_target *t) {
    long n = (t->rgb ? 12 : 0) + (t->rgba8 ? 4 : 0) + (t->depth ? 4 : 0) + (t->samples > 1);
    return n > 0 ? n : 1;
}

PHONGDEF phong_job_desc phong_job_desc_for(const phong_target *t, int threads) {
    phong_job_desc d = phong_job_desc_defaults();
    long rows, bands;
    threads = threads < 1 ? 1 : threads > PHONG_MAX_PARTS ? PHONG_MAX_PARTS : threads;
    d.threads = threads;
    d.parts = 4 * threads < PHONG_MAX_PARTS ? 4 * threads : PHONG_MAX_PARTS;
    if (!t || t->width <= 0 || t->height <= 0)
        return d;
    /* a multisampled pixel's samples are touched at edges only: four times
     * the pixels a band (measured: 2-16 bands at 1024x1024 alike, 32-168 at
     * 4096x4096 within 2%) */
    rows = (t->samples > 1 ? 4L : 1L) * 524288L / (phong__clear_bytes(t) * (long)t->width);
    rows = rows < 1 ? 1 : rows;
    bands = ((long)t->height + rows - 1) / rows;
    bands = bands < 2L * threads ? 2L * threads : bands;
    bands = bands < t->height ? bands : t->height;
    d.tile_width = t->width;
    d.tile_height = (int)(((long)t->height + bands - 1) / bands);
    return d;
}
#endif

/* ---- vectors and matrices -------------------------------------------------- */

static inline int phong__finite(float x) {
    return x - x == 0.0f;
}
static inline int phong__finite3(phong_vec3 v) {
    return phong__finite(v.x) && phong__finite(v.y) && phong__finite(v.z);
}
static inline float phong__maxf(float a, float b) {
    return a > b ? a : b;
}
static inline float phong__minf(float a, float b) {
    return a < b ? a : b;
}

PHONGDEF float phong_length(phong_vec3 v) {
    float d = phong_dot(v, v), s, x, y, z;
    if (d >= FLT_MIN && d <= FLT_MAX)
        return sqrtf(d);
    /* Squares under- or overflowed: rescale by the largest component. */
    s = phong__maxf(fabsf(v.x), phong__maxf(fabsf(v.y), fabsf(v.z)));
    if (!(s > 0.0f) || s > FLT_MAX)
        return s > FLT_MAX ? s : 0.0f;
    x = v.x / s;
    y = v.y / s;
    z = v.z / s;
    return s * sqrtf(x * x + y * y + z * z);
}

/* phong_normalize's body, inline for the vertex stage's loop. */
static inline phong_vec3 phong__normalize3(phong_vec3 v) {
    float d = phong_dot(v, v), s, l;
    if (d >= FLT_MIN && d <= FLT_MAX)
        return phong_scale(v, 1.0f / sqrtf(d));
    s = phong__maxf(fabsf(v.x), phong__maxf(fabsf(v.y), fabsf(v.z)));
    if (!(s > 0.0f) || s > FLT_MAX || !phong__finite3(v))
        return phong_v3(0.0f, 0.0f, 0.0f);
    /* divide (not multiply by 1/s, which overflows for subnormal s): the
     * largest component becomes +-1 */
    v = phong_v3(v.x / s, v.y / s, v.z / s);
    l = sqrtf(phong_dot(v, v));
    return phong_scale(v, 1.0f / l);
}

PHONGDEF phong_vec3 phong_normalize(phong_vec3 v) {
    return phong__normalize3(v);
}

PHONGDEF phong_mat4 phong_mat4_identity(void) {
    phong_mat4 r;
    int i;
    for (i = 0; i < 16; i++)
        r.m[i] = (i % 5 == 0) ? 1.0f : 0.0f;
    return r;
}

PHONGDEF phong_mat4 phong_mat4_mul(phong_mat4 a, phong_mat4 b) {
    phong_mat4 r;
    int i, j, k;
    for (j = 0; j < 4; j++)
        for (i = 0; i < 4; i++) {
            float s = 0.0f;
            for (k = 0; k < 4; k++)
                s += a.m[k * 4 + i] * b.m[j * 4 + k];
            r.m[j * 4 + i] = s;
        }
    return r;
}

PHONGDEF phong_mat4 phong_mat4_translate(phong_vec3 t) {
    phong_mat4 r = phong_mat4_identity();
    r.m[12] = t.x;
    r.m[13] = t.y;
    r.m[14] = t.z;
    return r;
}

PHONGDEF phong_mat4 phong_mat4_scale(phong_vec3 s) {
    phong_mat4 r = phong_mat4_identity();
    r.m[0] = s.x;
    r.m[5] = s.y;
    r.m[10] = s.z;
    return r;
}

PHONGDEF phong_mat4 phong_mat4_rotate(float angle, phong_vec3 axis) {
    phong_vec3 a = phong_normalize(axis);
    float c = cosf(angle), s = sinf(angle), t = 1.0f - c;
    phong_mat4 r = phong_mat4_identity();
    r.m[0] = t * a.x * a.x + c;
    r.m[1] = t * a.x * a.y + s * a.z;
    r.m[2] = t * a.x * a.z - s * a.y;
    r.m[4] = t * a.x * a.y - s * a.z;
    r.m[5] = t * a.y * a.y + c;
    r.m[6] = t * a.y * a.z + s * a.x;
    r.m[8] = t * a.x * a.z + s * a.y;
    r.m[9] = t * a.y * a.z - s * a.x;
    r.m[10] = t * a.z * a.z + c;
    return r;
}

PHONGDEF phong_mat4 phong_mat4_look_at(phong_vec3 eye, phong_vec3 center, phong_vec3 up) {
    phong_vec3 f = phong_normalize(phong_sub(center, eye));
    phong_vec3 s = phong_normalize(phong_cross(f, up));
    phong_vec3 u = phong_cross(s, f);
    phong_mat4 r = phong_mat4_identity();
    r.m[0] = s.x;
    r.m[4] = s.y;
    r.m[8] = s.z;
    r.m[1] = u.x;
    r.m[5] = u.y;
    r.m[9] = u.z;
    r.m[2] = -f.x;
    r.m[6] = -f.y;
    r.m[10] = -f.z;
    r.m[12] = -phong_dot(s, eye);
    r.m[13] = -phong_dot(u, eye);
    r.m[14] = phong_dot(f, eye);
    return r;
}

PHONGDEF phong_mat4 phong_mat4_perspective(float fovy, float aspect, float znear, float zfar) {
    phong_mat4 r;
    float f = 1.0f / tanf(0.5f * fovy);
    memset(&r, 0, sizeof r);
    r.m[0] = f / aspect;
    r.m[5] = f;
    r.m[10] = (zfar + znear) / (znear - zfar);
    r.m[11] = -1.0f;
    r.m[14] = 2.0f * zfar * znear / (znear - zfar);
    return r;
}

PHONGDEF phong_mat4 phong_mat4_ortho(float left, float right, float bottom, float top, float znear,
                                     float zfar) {
    phong_mat4 r = phong_mat4_identity();
    r.m[0] = 2.0f / (right - left);
    r.m[5] = 2.0f / (top - bottom);
    r.m[10] = -2.0f / (zfar - znear);
    r.m[12] = -(right + left) / (right - left);
    r.m[13] = -(top + bottom) / (top - bottom);
    r.m[14] = -(zfar + znear) / (zfar - znear);
    return r;
}

PHONGDEF phong_mat4 phong_mat4_transpose(phong_mat4 a) {
    phong_mat4 r;
    int i, j;
    for (j = 0; j < 4; j++)
        for (i = 0; i < 4; i++)
            r.m[j * 4 + i] = a.m[i * 4 + j];
    return r;
}

/* The adjugate of m (the transposed cofactors, column-major as m) by
 * cofactor expansion in double, so near-singular float matrices keep their
 * digits; returns the determinant. */
static double phong__adjugate4(const double *m, double *inv) {
    inv[0] = m[5] * m[10] * m[15] - m[5] * m[11] * m[14] - m[9] * m[6] * m[15] +
             m[9] * m[7] * m[14] + m[13] * m[6] * m[11] - m[13] * m[7] * m[10];
    inv[4] = -m[4] * m[10] * m[15] + m[4] * m[11] * m[14] + m[8] * m[6] * m[15] -
             m[8] * m[7] * m[14] - m[12] * m[6] * m[11] + m[12] * m[7] * m[10];
    inv[8] = m[4] * m[9] * m[15] - m[4] * m[11] * m[13] - m[8] * m[5] * m[15] +
             m[8] * m[7] * m[13] + m[12] * m[5] * m[11] - m[12] * m[7] * m[9];
    inv[12] = -m[4] * m[9] * m[14] + m[4] * m[10] * m[13] + m[8] * m[5] * m[14] -
              m[8] * m[6] * m[13] - m[12] * m[5] * m[10] + m[12] * m[6] * m[9];
    inv[1] = -m[1] * m[10] * m[15] + m[1] * m[11] * m[14] + m[9] * m[2] * m[15] -
             m[9] * m[3] * m[14] - m[13] * m[2] * m[11] + m[13] * m[3] * m[10];
    inv[5] = m[0] * m[10] * m[15] - m[0] * m[11] * m[14] - m[8] * m[2] * m[15] +
             m[8] * m[3] * m[14] + m[12] * m[2] * m[11] - m[12] * m[3] * m[10];
    inv[9] = -m[0] * m[9] * m[15] + m[0] * m[11] * m[13] + m[8] * m[1] * m[15] -
             m[8] * m[3] * m[13] - m[12] * m[1] * m[11] + m[12] * m[3] * m[9];
    inv[13] = m[0] * m[9] * m[14] - m[0] * m[10] * m[13] - m[8] * m[1] * m[14] +
              m[8] * m[2] * m[13] + m[12] * m[1] * m[10] - m[12] * m[2] * m[9];
    inv[2] = m[1] * m[6] * m[15] - m[1] * m[7] * m[14] - m[5] * m[2] * m[15] + m[5] * m[3] * m[14] +
             m[13] * m[2] * m[7] - m[13] * m[3] * m[6];
    inv[6] = -m[0] * m[6] * m[15] + m[0] * m[7] * m[14] + m[4] * m[2] * m[15] -
             m[4] * m[3] * m[14] - m[12] * m[2] * m[7] + m[12] * m[3] * m[6];
    inv[10] = m[0] * m[5] * m[15] - m[0] * m[7] * m[13] - m[4] * m[1] * m[15] +
              m[4] * m[3] * m[13] + m[12] * m[1] * m[7] - m[12] * m[3] * m[5];
    inv[14] = -m[0] * m[5] * m[14] + m[0] * m[6] * m[13] + m[4] * m[1] * m[14] -
              m[4] * m[2] * m[13] - m[12] * m[1] * m[6] + m[12] * m[2] * m[5];
    inv[3] = -m[1] * m[6] * m[11] + m[1] * m[7] * m[10] + m[5] * m[2] * m[11] -
             m[5] * m[3] * m[10] - m[9] * m[2] * m[7] + m[9] * m[3] * m[6];
    inv[7] = m[0] * m[6] * m[11] - m[0] * m[7] * m[10] - m[4] * m[2] * m[11] + m[4] * m[3] * m[10] +
             m[8] * m[2] * m[7] - m[8] * m[3] * m[6];
    inv[11] = -m[0] * m[5] * m[11] + m[0] * m[7] * m[9] + m[4] * m[1] * m[11] - m[4] * m[3] * m[9] -
              m[8] * m[1] * m[7] + m[8] * m[3] * m[5];
    inv[15] = m[0] * m[5] * m[10] - m[0] * m[6] * m[9] - m[4] * m[1] * m[10] + m[4] * m[2] * m[9] +
              m[8] * m[1] * m[6] - m[8] * m[2] * m[5];
    return m[0] * inv[0] + m[1] * inv[4] + m[2] * inv[8] + m[3] * inv[12];
}

PHONGDEF int phong_mat4_inverse(phong_mat4 a, phong_mat4 *out) {
    double m[16], inv[16], det;
    int i;
    if (!out)
        return 0;
    for (i = 0; i < 16; i++) {
        if (!phong__finite(a.m[i]))
            return 0;
        m[i] = a.m[i];
    }
    det = phong__adjugate4(m, inv);
    if (det == 0.0 || det - det != 0.0)
        return 0;
    det = 1.0 / det;
    for (i = 0; i < 16; i++) {
        double v = inv[i] * det;
        if (!(fabs(v) <= FLT_MAX))
            return 0;
        out->m[i] = (float)v;
    }
    return 1;
}

PHONGDEF phong_vec3 phong_mat4_point(phong_mat4 a, phong_vec3 p) {
    const float *m = a.m;
    float x = m[0] * p.x + m[4] * p.y + m[8] * p.z + m[12];
    float y = m[1] * p.x + m[5] * p.y + m[9] * p.z + m[13];
    float z = m[2] * p.x + m[6] * p.y + m[10] * p.z + m[14];
    float w = m[3] * p.x + m[7] * p.y + m[11] * p.z + m[15];
    if (w != 1.0f && w != 0.0f) {
        x /= w;
        y /= w;
        z /= w;
    }
    return phong_v3(x, y, z);
}

PHONGDEF phong_vec3 phong_mat4_direction(phong_mat4 a, phong_vec3 d) {
    const float *m = a.m;
    return phong_v3(m[0] * d.x + m[4] * d.y + m[8] * d.z, m[1] * d.x + m[5] * d.y + m[9] * d.z,
                    m[2] * d.x + m[6] * d.y + m[10] * d.z);
}

/* ---- lights and materials -------------------------------------------------- */

PHONGDEF phong_light phong_light_directional(phong_vec3 toward_light, phong_vec3 color,
                                             float intensity) {
    phong_light l;
    memset(&l, 0, sizeof l);
    l.type = PHONG_LIGHT_DIRECTIONAL;
    l.direction = toward_light;
    l.color = color;
    l.intensity = intensity;
    return l;
}

PHONGDEF phong_light phong_light_positional(phong_vec3 position, phong_vec3 color,
                                            float intensity) {
    phong_light l;
    memset(&l, 0, sizeof l);
    l.type = PHONG_LIGHT_POSITIONAL;
    l.position = position;
    l.color = color;
    l.intensity = intensity;
    return l;
}

PHONGDEF phong_light phong_light_spot(phong_vec3 position, phong_vec3 axis, float spot_exponent,
                                      phong_vec3 color, float intensity) {
    phong_light l = phong_light_positional(position, color, intensity);
    l.beam = PHONG_BEAM_SPOT;
    l.axis = axis;
    l.spot_exponent = spot_exponent;
    return l;
}

PHONGDEF phong_light phong_light_cone(phong_vec3 position, phong_vec3 axis, float half_angle,
                                      phong_vec3 color, float intensity) {
    phong_light l = phong_light_positional(position, color, intensity);
    l.beam = PHONG_BEAM_CONE;
    l.axis = axis;
    l.cone_angle = half_angle;
    return l;
}

PHONGDEF phong_light phong_light_attenuated(phong_vec3 position, float atten, phong_vec3 color,
                                            float intensity) {
    phong_light l = phong_light_positional(position, color, intensity);
    l.attenuation = PHONG_ATTEN_INVERSE;
    l.atten = atten;
    return l;
}

PHONGDEF phong_light phong_light_attenuated_quadratic(phong_vec3 position, float c1, float c2,
                                                      float c3, phong_vec3 color, float intensity) {
    phong_light l = phong_light_positional(position, color, intensity);
    l.attenuation = PHONG_ATTEN_QUADRATIC;
    l.c1 = c1;
    l.c2 = c2;
    l.c3 = c3;
    return l;
}

PHONGDEF phong_material phong_material_make(phong_vec3 cd, phong_vec3 cs, float m) {
    phong_material r;
    r.cd = cd;
    r.cs = cs;
    r.m = m;
    r.ka = PHONG_KA_DEFAULT;
    r.kd = PHONG_KD_DEFAULT;
    r.ks = PHONG_KS_DEFAULT;
    r.ca = phong_v3(0.0f, 0.0f, 0.0f);
    return r;
}

PHONGDEF phong_material phong_material_copper(void) {
    return phong_material_make(phong_v3(0.2f, 0.05f, 0.03f), phong_v3(0.6f, 0.5f, 0.1f), 8.0f);
}
PHONGDEF phong_material phong_material_plastic(void) {
    return phong_material_make(phong_v3(0.6f, 0.05f, 0.05f), phong_v3(1.0f, 1.0f, 1.0f), 40.0f);
}
PHONGDEF phong_material phong_material_pottery(void) {
    return phong_material_make(phong_v3(0.5f, 0.15f, 0.05f), phong_v3(0.3f, 0.1f, 0.1f), 1.0f);
}

PHONGDEF phong_material phong_material_from_mtl(phong_vec3 ka, phong_vec3 kd, phong_vec3 ks,
                                                float ns, int illum) {
    phong_material r = phong_material_make(kd, ks, ns);
    int zero = ka.x == 0.0f && ka.y == 0.0f && ka.z == 0.0f;
    int is_kd = ka.x == kd.x && ka.y == kd.y && ka.z == kd.z;
    r.kd = illum == 0 ? 0.0f : 1.0f;
    r.ks = illum >= 2 ? 1.0f : 0.0f;
    r.ka = illum == 0 || !zero ? 1.0f : 0.0f;
    if (illum != 0 && !zero && !is_kd)
        r.ca = ka;
    return r;
}

/* Colour-like inputs are bounded so that every product in the equation stays
 * finite in float: 1e6^4 * lights is far below FLT_MAX. */
#define PHONG__MAX_COEF 1e6f

static inline int phong__coef_ok(float x) {
    return x >= 0.0f && x <= PHONG__MAX_COEF;
}
static inline int phong__coef3_ok(phong_vec3 v) {
    return phong__coef_ok(v.x) && phong__coef_ok(v.y) && phong__coef_ok(v.z);
}

/* The first failed check, recorded for phong_lighting_validate_detail. */
PHONG__FN phong_error phong__invalid(phong_validation *d, phong_error e, const char *field,
                                     const char *rule) {
    if (d) {
        d->error = e;
        d->field = field;
        d->rule = rule;
    }
    return e;
}
/* One check of a run: the first failing one names its error in d; later
 * ones keep it (e already set). */
static inline phong_error phong__check(phong_validation *d, phong_error e, int ok, phong_error err,
                                       const char *field, const char *rule) {
    return e != PHONG_OK || ok ? e : phong__invalid(d, err, field, rule);
}

static inline int phong__zero3(phong_vec3 v) {
    return v.x == 0.0f && v.y == 0.0f && v.z == 0.0f;
}

/* The checks in groups (type; finiteness; ranges; zero vectors): the group
 * decides which error a light with several faults gets. */
PHONG__FN phong_error phong__light_validate(const phong_light *l, phong_validation *d) {
    const phong_error nf = PHONG_ERROR_NON_FINITE, bad = PHONG_ERROR_BAD_LIGHT;
    const char *fin = "finite", *coef = "in [0, 1e6]", *nonneg = ">= 0";
    int directional = l->type == PHONG_LIGHT_DIRECTIONAL;
    phong_error e = PHONG_OK;
    e = phong__check(d, e, directional || l->type == PHONG_LIGHT_POSITIONAL, bad, "light.type",
                     "PHONG_LIGHT_DIRECTIONAL or PHONG_LIGHT_POSITIONAL");
    e = phong__check(d, e, phong__finite3(l->color), nf, "light.color", fin);
    e = phong__check(d, e, phong__finite(l->intensity), nf, "light.intensity", fin);
    e = phong__check(d, e, phong__finite3(l->direction), nf, "light.direction", fin);
    e = phong__check(d, e, phong__finite3(l->position), nf, "light.position", fin);
    e = phong__check(d, e, phong__finite3(l->axis), nf, "light.axis", fin);
    e = phong__check(d, e, phong__finite(l->spot_exponent), nf, "light.spot_exponent", fin);
    e = phong__check(d, e, phong__finite(l->cone_angle), nf, "light.cone_angle", fin);
    e = phong__check(d, e, phong__finite(l->atten), nf, "light.atten", fin);
    e = phong__check(d, e, phong__finite(l->c1), nf, "light.c1", fin);
    e = phong__check(d, e, phong__finite(l->c2), nf, "light.c2", fin);
    e = phong__check(d, e, phong__finite(l->c3), nf, "light.c3", fin);
    e = phong__check(d, e, phong__coef3_ok(l->color), bad, "light.color", coef);
    e = phong__check(d, e, phong__coef_ok(l->intensity), bad, "light.intensity", coef);
    e = phong__check(d, e, !(l->beam & ~(PHONG_BEAM_SPOT | PHONG_BEAM_CONE)), bad, "light.beam",
                     "0, PHONG_BEAM_SPOT, PHONG_BEAM_CONE or both");
    e = phong__check(d, e, l->spot_exponent >= 0.0f, bad, "light.spot_exponent", nonneg);
    e = phong__check(d, e, l->cone_angle >= 0.0f && l->cone_angle <= 3.14159274f, bad,
                     "light.cone_angle", "in [0, pi] (radians)");
    e = phong__check(d, e, (unsigned)l->attenuation <= (unsigned)PHONG_ATTEN_QUADRATIC, bad,
                     "light.attenuation", "PHONG_ATTEN_NONE, _INVERSE or _QUADRATIC");
    e = phong__check(d, e, l->atten >= 0.0f, bad, "light.atten", nonneg);
    e = phong__check(d, e, l->c1 >= 0.0f, bad, "light.c1", nonneg);
    e = phong__check(d, e, l->c2 >= 0.0f, bad, "light.c2", nonneg);
    e = phong__check(d, e, l->c3 >= 0.0f, bad, "light.c3", nonneg);
    /* A zero vector would light nothing, silently; a dark light does that anyway. */
    if (l->intensity > 0.0f && !phong__zero3(l->color)) {
        e = phong__check(d, e, !directional || !phong__zero3(l->direction), bad, "light.direction",
                         "nonzero for a directional light");
        e = phong__check(d, e, directional || !l->beam || !phong__zero3(l->axis), bad, "light.axis",
                         "nonzero for a spot or cone");
    }
    return e;
}

PHONGDEF phong_error phong_lighting_validate_detail(const phong_lighting *env,
                                                    const phong_material *mat,
                                                    phong_validation *d) {
    const phong_error inv = PHONG_ERROR_INVALID_ARGUMENT, nf = PHONG_ERROR_NON_FINITE;
    const phong_error badm = PHONG_ERROR_BAD_MATERIAL;
    const char *fin = "finite", *coef = "in [0, 1e6]";
    phong_error e = PHONG_OK;
    int j;
    if (d) {
        d->light = -1;
        phong__invalid(d, PHONG_OK, NULL, NULL);
    }
    if (!env)
        return phong__invalid(d, inv, "lighting", "not NULL");
    if (!mat)
        return phong__invalid(d, inv, "material", "not NULL");
    e = phong__check(d, e, env->light_count >= 0, inv, "lighting.light_count", ">= 0");
    e = phong__check(d, e, env->light_count == 0 || env->lights, inv, "lighting.lights",
                     "not NULL when light_count > 0");
    e = phong__check(d, e, phong__finite3(env->ambient), nf, "lighting.ambient", fin);
    e = phong__check(d, e, phong__finite3(env->eye), nf, "lighting.eye", fin);
    e = phong__check(d, e, phong__finite3(env->view_direction), nf, "lighting.view_direction", fin);
    e = phong__check(d, e, phong__coef3_ok(env->ambient), inv, "lighting.ambient", coef);
    e = phong__check(d, e, (unsigned)env->viewer <= (unsigned)PHONG_VIEWER_INFINITE, inv,
                     "lighting.viewer", "PHONG_VIEWER_LOCAL or PHONG_VIEWER_INFINITE");
    e = phong__check(d, e, (unsigned)env->specular <= (unsigned)PHONG_SPECULAR_BLINN, inv,
                     "lighting.specular", "PHONG_SPECULAR_REFLECT or PHONG_SPECULAR_BLINN");
    e = phong__check(d, e, phong__finite3(mat->cd), nf, "material.cd", fin);
    e = phong__check(d, e, phong__finite3(mat->cs), nf, "material.cs", fin);
    e = phong__check(d, e, phong__finite(mat->m), nf, "material.m", fin);
    e = phong__check(d, e, phong__finite(mat->ka), nf, "material.ka", fin);
    e = phong__check(d, e, phong__finite(mat->kd), nf, "material.kd", fin);
    e = phong__check(d, e, phong__finite(mat->ks), nf, "material.ks", fin);
    e = phong__check(d, e, phong__finite3(mat->ca), nf, "material.ca", fin);
    e = phong__check(d, e, phong__coef3_ok(mat->cd), badm, "material.cd", coef);
    e = phong__check(d, e, phong__coef3_ok(mat->cs), badm, "material.cs", coef);
    e = phong__check(d, e, phong__coef_ok(mat->ka), badm, "material.ka", coef);
    e = phong__check(d, e, phong__coef_ok(mat->kd), badm, "material.kd", coef);
    e = phong__check(d, e, phong__coef_ok(mat->ks), badm, "material.ks", coef);
    e = phong__check(d, e, phong__coef3_ok(mat->ca), badm, "material.ca", coef);
    e = phong__check(d, e, mat->m >= 0.0f, badm, "material.m", ">= 0");
    for (j = 0; e == PHONG_OK && j < env->light_count; j++) {
        e = phong__light_validate(&env->lights[j], d);
        if (e != PHONG_OK && d)
            d->light = j;
    }
    return e;
}

PHONGDEF phong_error phong_lighting_validate(const phong_lighting *env, const phong_material *mat) {
    return phong_lighting_validate_detail(env, mat, NULL);
}

/* ---- the lighting equation --------------------------------------------------
 * Lights are first "prepared": directions normalised, Ij = I c multiplied out,
 * the cone's cosine taken once. phong_shade prepares per call; phong_draw
 * prepares once per draw, in eye space. phong__light_term is the one scalar
 * evaluation of a light's term, and phong_shade and the draw's flat and
 * Gouraud colours sum the terms alike (phong__ambient_term plus the sum
 * from zero), so a ray tracer and the rasterizer see the same numbers; the
 * kernels' vector equation repeats the operations lane by lane (Phong's
 * fragments add each light to the ambient term in turn). */

typedef struct phong__prepared_light {
    int positional;
    unsigned beam;       /* PHONG_BEAM_*, minus what PHONG_NO_SPOT/CONE remove */
    int attenuation;     /* phong_attenuation, NONE under PHONG_NO_ATTENUATION */
    phong_vec3 dir;      /* directional: unit toward the light */
    phong_vec3 pos;      /* positional */
    phong_vec3 axis;     /* unit spot/cone axis */
    phong_vec3 ij;       /* I * c */
    float spot_exponent; /* EQ 7 */
    float cone_chord2;   /* 4 sin^2(half-angle / 2) plus rounding slack, EQ 8-9 */
    float atten, c1, c2, c3;
} phong__prepared_light;

/* The cone test compares the squared chord between the unit ray and the unit
 * axis, |(-l) - axis|^2 = 4 sin^2(a / 2), with the same for the half-angle:
 * unlike a cosine it keeps its precision at small angles (cos rounds to 1.0f
 * below 2.4e-4 rad). The slack, (1.5e-7)^2, covers the rounding of the two
 * float directions, so a ray along the axis is inside a cone of 0 for any
 * axis; half-angles from 1e-6 rad up keep their size to 1 %. The float pi
 * (above pi) covers everything, chord^2 <= 4 included. */
static inline float phong__cone_chord2(float half) {
    double s = sin(0.5 * (double)half);
    return half >= 3.14159265f ? 5.0f : (float)(4.0 * s * s + 2.25e-14);
}

PHONG__FN phong__prepared_light phong__prepare_light(const phong_light *l) {
    phong__prepared_light p;
    memset(&p, 0, sizeof p);
    p.positional = l->type == PHONG_LIGHT_POSITIONAL;
    p.dir = phong_normalize(l->direction);
    p.pos = l->position;
    p.ij = phong_scale(l->color, l->intensity);
    if (p.positional) {
        p.beam = l->beam;
#ifdef PHONG_NO_SPOT
        p.beam &= ~PHONG_BEAM_SPOT;
#endif
#ifdef PHONG_NO_CONE
        p.beam &= ~PHONG_BEAM_CONE;
#endif
        p.axis = phong_normalize(l->axis);
        p.spot_exponent = l->spot_exponent;
        p.cone_chord2 = phong__cone_chord2(l->cone_angle);
#ifndef PHONG_NO_ATTENUATION
        p.attenuation = (int)l->attenuation;
#endif
        p.atten = l->atten;
        p.c1 = l->c1;
        p.c2 = l->c2;
        p.c3 = l->c3;
    }
    return p;
}

/* Integer exponents up to this use repeated squaring (exact control flow,
 * vectorisable, relative error below about e * 2^-24, the same order as the
 * error x^e inherits from the last bit of x); others use powf. Larger
 * exponents take phong__pow1m, whose error does not grow with e. */
#define PHONG__POWI_MAX 64.0f

static inline int phong__powi_ok(float e) {
    return e >= 1.0f && e <= PHONG__POWI_MAX && e == (float)(int)e;
}

/* x^e by squaring, x in [0, 1]; squares below FLT_MIN are flushed to 0. */
static inline float phong__powi01(float x, unsigned e) {
    float r = 1.0f;
    while (e) {
        if (e & 1u)
            r *= x;
        e >>= 1;
        x *= x;
        x = x >= FLT_MIN ? x : 0.0f;
    }
    return r;
}

/* x^e for x in [0, 1] (inputs a rounding error above 1 are taken as 1),
 * e >= 0, with 0^0 = 1 and results below FLT_MIN flushed to 0 so no
 * denormal leaks into the sums. */
static inline float phong__pow01(float x, float e) {
    float r;
    if (e == 0.0f)
        return 1.0f;
    if (!(x > 0.0f))
        return 0.0f;
    if (x >= 1.0f)
        return 1.0f;
    r = phong__powi_ok(e) ? phong__powi01(x, (unsigned)e) : powf(x, e);
    return r >= FLT_MIN ? r : 0.0f;
}

/* Exponents above this raise a.b (unit a, b) to the power through
 * q = 1 - a.b = |a - b|^2 / 2, taken from the difference vector, as
 * exp(e log1p(-q)). Near a = b (the peak of a highlight or of a spot) q keeps
 * its relative precision where 1 - q rounded to float would carry 2^-25 of
 * absolute error, which x^e magnifies e times (3 % at e = 10^6); the power
 * of q adds a few ulps whatever e. Near a.b = 0 a large exponent gives 0. */
#define PHONG__PEAK_EXP 64.0f

/* (1 - q)^e for q in [0, 1], e > PHONG__PEAK_EXP; 0 for q >= 1 (the base
 * at or below 0) and below FLT_MIN, exactly 1 at q = 0. */
static inline float phong__pow1m(float q, float e) {
    float r;
    if (!(q < 1.0f))
        return 0.0f;
    if (!(q > 0.0f))
        return 1.0f;
    r = expf(e * log1pf(-q));
    return r >= FLT_MIN ? r : 0.0f;
}

/* q = 1 - r.v = |r - v|^2 / 2 (or 1 - n.h = |n - h|^2 / 2) for unit n, l, v,
 * in double: in float, r = 2 n (n.l) - l alone is off by 1e-7 in each
 * component, which x^(10^6) turns into 1e-3 at the edge of the highlight.
 * The chord is insensitive to the vectors' lengths (to first order). */
static inline float phong__spec_q(phong_vec3 n, phong_vec3 l, phong_vec3 v, int blinn) {
    double dx, dy, dz;
    if (blinn) {
        /* l and v made unit first: their float lengths would tilt l + v */
        double il = 1.0 / sqrt((double)l.x * l.x + (double)l.y * l.y + (double)l.z * l.z);
        double iv = 1.0 / sqrt((double)v.x * v.x + (double)v.y * v.y + (double)v.z * v.z);
        double hx = l.x * il + v.x * iv, hy = l.y * il + v.y * iv, hz = l.z * il + v.z * iv;
        double hh = hx * hx + hy * hy + hz * hz, k;
        if (!(hh > 0.0))
            return 1.0f; /* v = -l: no half vector, n.h = 0 as phong_normalize gives */
        k = 1.0 / sqrt(hh);
        dx = n.x - hx * k;
        dy = n.y - hy * k;
        dz = n.z - hz * k;
    } else {
        /* divided by n.n: a float n off unit length by 1e-7 would turn r by as much */
        double nn = (double)n.x * n.x + (double)n.y * n.y + (double)n.z * n.z;
        double k2 = 2.0 * ((double)n.x * l.x + (double)n.y * l.y + (double)n.z * l.z) / nn;
        dx = n.x * k2 - l.x - v.x;
        dy = n.y * k2 - l.y - v.y;
        dz = n.z * k2 - l.z - v.z;
    }
    return (float)(0.5 * (dx * dx + dy * dy + dz * dz));
}

/* Beam factor (spot, cone) of a positional light for a point in unit
 * direction l (point to light); 1 without either. */
static inline float phong__beam(const phong__prepared_light *L, phong_vec3 l) {
    float f = 1.0f;
    if (L->beam) {
        /* a is the angle between the axis and the ray light -> point (-l) */
        phong_vec3 ray = phong_scale(l, -1.0f), ch = phong_sub(ray, L->axis);
        float c2 = phong_dot(ch, ch); /* |(-l) - axis|^2 = 2 - 2 cos a */
        if ((L->beam & PHONG_BEAM_CONE) && !(c2 <= L->cone_chord2))
            return 0.0f;
        if (L->beam & PHONG_BEAM_SPOT) {
            float e = L->spot_exponent, ca;
            if (e > PHONG__PEAK_EXP) {
                f = phong__pow1m(0.5f * c2, e); /* 0 from 90 degrees on */
            } else {
                ca = phong_dot(ray, L->axis);
                if (!(ca >= 0.0f))
                    return 0.0f; /* behind the light; at 90 degrees (cos a = 0) 0^0 stays 1 */
                f = phong__pow01(ca, e);
            }
        }
    }
    return f;
}

/* Attenuation factor f(D) of a positional light at distance d; 1 without. */
static inline float phong__atten_factor(const phong__prepared_light *L, float d) {
    if (L->attenuation == PHONG_ATTEN_INVERSE)
        return L->atten >= d ? 1.0f : L->atten / d; /* min(1, atten/D); also D = 0 */
    if (L->attenuation == PHONG_ATTEN_QUADRATIC) {
        /* Horner form: no 0 * inf when c3 = 0 and D is huge. */
        float q = L->c1 + d * (L->c2 + L->c3 * d);
        return q > 1.0f ? 1.0f / q : 1.0f;
    }
    return 1.0f;
}

/* Direction to the light and Ij at p, and in *t (when not NULL) the
 * distance and the beam and attenuation factors; returns 0 when the light
 * cannot reach p (*l is then the direction, or untouched where none). */
static inline int phong__incident(const phong__prepared_light *L, phong_vec3 p, phong_vec3 *l,
                                  phong_vec3 *ij, phong_light_terms *t) {
    if (!L->positional) {
        *l = L->dir;
        *ij = L->ij;
        return 1;
    } else {
        phong_vec3 dv = phong_sub(L->pos, p);
        float d2 = phong_dot(dv, dv), d, fb, fa;
        if (d2 >= FLT_MIN && d2 <= FLT_MAX) {
            d = sqrtf(d2);
            *l = phong_scale(dv, 1.0f / d);
        } else {
            d = phong_length(dv);
            if (!(d > 0.0f))
                return 0; /* light at the point: no direction */
            *l = phong_normalize(dv);
        }
        fb = phong__beam(L, *l);
        fa = fb == 0.0f ? 1.0f : phong__atten_factor(L, d); /* f(D) unused past a 0 beam */
        if (t) {
            t->distance = d;
            t->beam = fb;
            t->attenuation = fa;
        }
        fb *= fa; /* the spot's and f(D) compose by a product; 1 for absent ones */
        if (fb == 0.0f)
            return 0;
        *ij = phong_scale(L->ij, fb);
        return 1;
    }
}

/* The equation's light sum for unit n and unit v (v unused for an all-diffuse
 * material). cd is the diffuse colour at this point. */
typedef struct phong__surface {
    phong_vec3 kd_cd; /* kd * Cd */
    phong_vec3 ks_cs; /* ks * Cs */
    float m;
    int blinn;
} phong__surface;

/* What light L adds at p for unit n and unit v: Ij (kd Cd n.l + ks Cs spec),
 * and in *t (when not NULL) each term of it. The one scalar evaluation of
 * the equation's light part: phong_shade, phong_shade_terms and the draw's
 * flat and Gouraud lighting share it (the span kernels do the same
 * operations lane by lane). */
static inline phong_vec3 phong__light_term(const phong__prepared_light *L, const phong__surface *s,
                                           phong_vec3 p, phong_vec3 n, phong_vec3 v,
                                           phong_light_terms *t) {
    phong_vec3 l = phong_v3(0.0f, 0.0f, 0.0f), ij = l, c = l;
    float nl, rv, sp;
    if (t) {
        memset(t, 0, sizeof *t);
        t->beam = t->attenuation = 1.0f;
    }
    if (!phong__incident(L, p, &l, &ij, t)) {
        if (t)
            t->l = l;
        return c;
    }
    nl = phong_dot(n, l);
    if (t) {
        t->l = l;
        t->incident = ij;
        t->nl = nl;
    }
    if (!(nl > 0.0f))
        return c; /* unlit side: no diffuse, no highlight */
    if (s->m > PHONG__PEAK_EXP) {
        float q = phong__spec_q(n, l, v, s->blinn);
        rv = 1.0f - q;
        sp = phong__pow1m(q, s->m);
    } else if (s->blinn) {
        phong_vec3 h = phong_normalize(phong_add(l, v));
        rv = phong_dot(n, h);
        sp = phong__pow01(rv, s->m);
    } else {
        phong_vec3 r = phong_sub(phong_scale(n, 2.0f * nl), l); /* EQ 6 */
        rv = phong_dot(r, v);
        sp = phong__pow01(rv, s->m);
    }
    c.x = ij.x * (s->kd_cd.x * nl + s->ks_cs.x * sp);
    c.y = ij.y * (s->kd_cd.y * nl + s->ks_cs.y * sp);
    c.z = ij.z * (s->kd_cd.z * nl + s->ks_cs.z * sp);
    if (t) {
        t->rv = rv;
        t->spec = sp;
        t->diffuse = phong_mul(ij, phong_scale(s->kd_cd, nl));
        t->specular = phong_mul(ij, phong_scale(s->ks_cs, sp));
        t->sum = c;
    }
    return c;
}

/* The ambient term Cd (ka Ia), as every path evaluates it (+ 0 makes a
 * -0 product +0, as the sums it starts do). The equation is this term plus
 * the lights' terms summed from zero in light order, in phong_shade, the
 * draw's flat facets and its Gouraud vertices alike. */
static inline phong_vec3 phong__ambient_term(phong_vec3 cd, phong_vec3 ka_ia) {
    return phong_add(phong_mul(cd, ka_ia), phong_v3(0.0f, 0.0f, 0.0f));
}

/* Whether the material's ambient term has its own colour (ca), not Cd. */
static inline int phong__ambient_own(const phong_material *mat) {
    return mat->ca.x != 0.0f || mat->ca.y != 0.0f || mat->ca.z != 0.0f;
}

/* The colour the ambient term multiplies: ca where set, else Cd. */
static inline phong_vec3 phong__ambient_color(const phong_material *mat) {
    return phong__ambient_own(mat) ? mat->ca : mat->cd;
}

PHONGDEF phong_vec3 phong_light_incident(const phong_light *light, phong_vec3 p, phong_vec3 *l) {
    phong__prepared_light L;
    phong_vec3 dir = phong_v3(0.0f, 0.0f, 0.0f), ij = phong_v3(0.0f, 0.0f, 0.0f);
    if (!light) { /* no light: nothing arrives, from no direction */
        if (l)
            *l = dir;
        return ij;
    }
    L = phong__prepare_light(light);
    if (!phong__incident(&L, p, &dir, &ij, NULL)) {
        dir = phong_v3(0.0f, 0.0f, 0.0f);
        ij = dir;
    }
    if (l)
        *l = dir;
    return ij;
}

/* phong_shade and phong_shade_terms in one body, inlined into each (so
 * phong_shade keeps no terms). */
static inline phong_vec3 phong__shade_point(const phong_lighting *env, const phong_material *mat,
                                            phong_vec3 p, phong_vec3 n, phong_terms *terms,
                                            phong_light_terms *lights, int capacity) {
    phong__surface s;
    phong_vec3 v, c, amb, sum = phong_v3(0.0f, 0.0f, 0.0f);
    int j;
    if (terms)
        memset(terms, 0, sizeof *terms);
    if (!env || !mat || env->light_count < 0 || (env->light_count > 0 && !env->lights))
        return phong_v3(0.0f, 0.0f, 0.0f); /* invalid input: black, as documented */
    n = phong_normalize(n);
    /* -(p - eye): the draw's -p, bit for bit, where the eye is its origin */
    v = env->viewer == PHONG_VIEWER_INFINITE
            ? phong_normalize(env->view_direction)
            : phong_normalize(phong_scale(phong_sub(p, env->eye), -1.0f));
    if (env->two_sided && phong_dot(n, v) < 0.0f)
        n = phong_scale(n, -1.0f);
    s.kd_cd = phong_scale(mat->cd, mat->kd);
    s.ks_cs = phong_scale(mat->cs, mat->ks);
    s.m = mat->m;
    s.blinn = env->specular == PHONG_SPECULAR_BLINN;
    amb = phong__ambient_term(phong__ambient_color(mat), phong_scale(env->ambient, mat->ka));
    if (!lights || capacity < 0)
        capacity = 0;
    for (j = 0; j < env->light_count; j++) {
        phong__prepared_light L = phong__prepare_light(&env->lights[j]);
        sum = phong_add(sum, phong__light_term(&L, &s, p, n, v, j < capacity ? &lights[j] : NULL));
    }
    c = phong_add(amb, sum);
    if (terms) {
        terms->n = n;
        terms->v = v;
        terms->ambient = amb;
        terms->color = c;
        terms->light_count = env->light_count < capacity ? env->light_count : capacity;
    }
    return c;
}

PHONGDEF phong_vec3 phong_shade(const phong_lighting *env, const phong_material *mat, phong_vec3 p,
                                phong_vec3 n) {
    return phong__shade_point(env, mat, p, n, NULL, NULL, 0);
}

PHONGDEF phong_vec3 phong_shade_terms(const phong_lighting *env, const phong_material *mat,
                                      phong_vec3 p, phong_vec3 n, phong_terms *terms,
                                      phong_light_terms *lights, int capacity) {
    return phong__shade_point(env, mat, p, n, terms, lights, capacity);
}
#ifndef PHONG_NO_RASTER
/* ---- render targets -------------------------------------------------------- */

PHONG__FN int phong__size_ok(int w, int h) {
    return w > 0 && h > 0 && w <= PHONG_MAX_TARGET_SIZE && h <= PHONG_MAX_TARGET_SIZE;
}

/* Bytes between where the depth buffer's allocation starts and the buffer:
 * large allocations start at the same offset within a 4 KB page, so pixel
 * p's depth and rgba8 words would share their address's low 12 bits, and a
 * load of one after a store to the other waits for the store (flat spans
 * took 1.6x as long). 2 KB and a cache line apart, they never meet. */
#define PHONG__DEPTH_SKEW 2112u

PHONGDEF phong_error phong_target_create(phong_target *t, int width, int height, unsigned buffers) {
    size_t n;
    if (!t)
        return PHONG_ERROR_INVALID_ARGUMENT;
    memset(t, 0, sizeof *t);
    if (!phong__size_ok(width, height))
        return PHONG_ERROR_BAD_SIZE;
    /* unknown bits, or the sRGB bit of PHONG_BUFFER_SRGB8 without rgba8 */
    if ((buffers & ~(PHONG_BUFFER_RGB | PHONG_BUFFER_SRGB8 | PHONG_BUFFER_DEPTH)) ||
        (buffers & (PHONG_BUFFER_SRGB8 | PHONG_BUFFER_RGBA8)) ==
            (PHONG_BUFFER_SRGB8 & ~PHONG_BUFFER_RGBA8))
        return PHONG_ERROR_INVALID_ARGUMENT;
    n = (size_t)width * (size_t)height; /* <= 2^28: every byte count below fits size_t */
    if (buffers & PHONG_BUFFER_RGB)
        t->rgb = (float *)PHONG_MALLOC(n * 3 * sizeof(float));
    if (buffers & PHONG_BUFFER_RGBA8)
        t->rgba8 = (unsigned char *)PHONG_MALLOC(n * 4);
    if (buffers & PHONG_BUFFER_DEPTH) { /* depth skewed from rgba8 (PHONG__DEPTH_SKEW) */
        unsigned char *d = (unsigned char *)PHONG_MALLOC(n * sizeof(float) + PHONG__DEPTH_SKEW);
        t->depth = d ? (float *)(d + PHONG__DEPTH_SKEW) : NULL;
    }
    if (((buffers & PHONG_BUFFER_RGB) && !t->rgb) ||
        ((buffers & PHONG_BUFFER_RGBA8) && !t->rgba8) ||
        ((buffers & PHONG_BUFFER_DEPTH) && !t->depth)) {
        phong_target_destroy(t);
        return PHONG_ERROR_OUT_OF_MEMORY;
    }
    t->width = width;
    t->height = height;
    t->srgb = (buffers & PHONG_BUFFER_SRGB8) == PHONG_BUFFER_SRGB8;
    return PHONG_OK;
}

PHONGDEF void phong_target_destroy(phong_target *t) {
    if (!t)
        return;
    PHONG_FREE(t->rgb);
    PHONG_FREE(t->rgba8);
    if (t->depth)
        PHONG_FREE((unsigned char *)t->depth - PHONG__DEPTH_SKEW);
    PHONG_FREE(t->sample_rgb);
    PHONG_FREE(t->sample_depth);
    PHONG_FREE(t->sample_state);
    PHONG_FREE(t->sample_alpha);
    memset(t, 0, sizeof *t);
}

/* The sample pattern of a count: offsets from the pixel centre in 1/16
 * pixel, (x, y) pairs, y down (Direct3D's standard patterns); NULL for a
 * count that is not multisampled or not supported. */
PHONG__FN const signed char *phong__ms_pattern(int samples) {
    static const signed char p4[8] = {-2, -6, 6, -2, -6, 2, 2, 6};
    static const signed char p8[16] = {1, -3, -1, 3, 5, 1, -3, -5, -5, 5, -7, -1, 3, 7, 7, -7};
    static const signed char p16[32] = {1,  1, -1, -3, -3, 2,  4,  -1, -5, -2, 2, 5,  5, 3, 3,  -5,
                                        -2, 6, 0,  -7, -4, -6, -6, 4,  -8, 0,  7, -4, 6, 7, -7, -8};
    return samples == 4 ? p4 : samples == 8 ? p8 : samples == 16 ? p16 : NULL;
}

/* The target's sample set-up is usable: 0 or 1 sample, or a pattern's count
 * with the buffers that hold its samples. */
PHONG__FN int phong__samples_ok(const phong_target *t) {
    return t->samples == 0 || t->samples == 1 ||
           (phong__ms_pattern(t->samples) != NULL && t->sample_rgb != NULL &&
            t->sample_state != NULL && t->rgb != NULL && (t->depth || !t->sample_depth));
}

PHONGDEF phong_error phong_sample_offset(int samples, int k, int *dx16, int *dy16) {
    const signed char *pat = phong__ms_pattern(samples);
    if (!dx16 || !dy16 || k < 0 || (samples != 1 && !pat) || k >= samples)
        return PHONG_ERROR_INVALID_ARGUMENT;
    *dx16 = pat ? pat[2 * k] : 0;
    *dy16 = pat ? pat[2 * k + 1] : 0;
    return PHONG_OK;
}

PHONGDEF phong_error phong_target_create_samples(phong_target *t, int width, int height,
                                                 unsigned buffers, int samples) {
    phong_error e;
    size_t n;
    if (t && samples != 0 && samples != 1 && !phong__ms_pattern(samples)) {
        memset(t, 0, sizeof *t);
        return PHONG_ERROR_INVALID_ARGUMENT;
    }
    e = phong_target_create(t, width, height, samples > 1 ? buffers | PHONG_BUFFER_RGB : buffers);
    if (e != PHONG_OK || samples <= 1)
        return e;
    /* up to 2^32 samples: counted in 64 bits, so a 32-bit size_t cannot wrap */
    if ((uint64_t)width * (uint64_t)height * (uint64_t)samples >
        (uint64_t)((size_t)-1 / (3 * sizeof(float)))) {
        phong_target_destroy(t);
        return PHONG_ERROR_OUT_OF_MEMORY;
    }
    n = (size_t)width * (size_t)height * (size_t)samples;
    t->samples = samples;
    t->sample_rgb = (float *)PHONG_MALLOC(n * 3 * sizeof(float));
    t->sample_state = (unsigned char *)PHONG_MALLOC(n / (size_t)samples);
    if (buffers & PHONG_BUFFER_DEPTH)
        t->sample_depth = (float *)PHONG_MALLOC(n * sizeof(float));
    if (buffers & PHONG_BUFFER_RGBA8)
        t->sample_alpha = (unsigned char *)PHONG_MALLOC(n);
    if (!t->sample_rgb || !t->sample_state ||
        ((buffers & PHONG_BUFFER_DEPTH) && !t->sample_depth) ||
        ((buffers & PHONG_BUFFER_RGBA8) && !t->sample_alpha)) {
        phong_target_destroy(t);
        return PHONG_ERROR_OUT_OF_MEMORY;
    }
    return PHONG_OK;
}

/* Linear [0, 1] to the sRGB transfer curve. */
static inline float phong__srgb_encode(float c) {
    return c <= 0.0031308f ? 12.92f * c : 1.055f * powf(c, 1.0f / 2.4f) - 0.055f;
}

/* Saturate to [0, 1] (NaN to 0) and round to 8 bits. */
static inline unsigned char phong__to8(float c, int srgb) {
    c = c > 0.0f ? (c < 1.0f ? c : 1.0f) : 0.0f;
    if (srgb)
        c = phong__srgb_encode(c);
    return (unsigned char)(c * 255.0f + 0.5f);
}

/* A pixel's four rgba8 bytes: its colour by phong__to8, and alpha a. */
static inline void phong__to8_pixel(unsigned char *o, float r, float g, float b, int srgb,
                                    unsigned char a) {
    o[0] = phong__to8(r, srgb);
    o[1] = phong__to8(g, srgb);
    o[2] = phong__to8(b, srgb);
    o[3] = a;
}

/* Writes n 32-bit words w from p on. A clear is all stores, so it takes the
 * span kernels' widest (phong__fill_of, defined with the kernels: 1024x1024
 * colour and depth in 0.075 ms, against 0.140 with the build's own). */
typedef void (*phong__fill_fn)(void *p, size_t n, uint32_t w);
PHONG__FN phong__fill_fn phong__fill_of(void);
/* Resolves the pixels at[0 .. n) of a multisampled target: the kernels' resolve
 * (phong__resolve_of, defined with the kernels), which the draws use too. */
typedef void (*phong__resolve_fn)(phong_target *t, const int32_t *at, int n);
PHONG__FN phong__resolve_fn phong__resolve_of(void);

/* Fills n pixels from pixel i0 of every buffer t has. */
PHONG__FN void phong__clear_run(phong_target *t, size_t i0, size_t n, phong_vec3 color,
                                unsigned char alpha, float depth, phong__fill_fn fill) {
    size_t i;
    if (t->rgb) {
        float *o = t->rgb + 3 * i0;
        for (i = 0; i < n; i++) {
            o[3 * i] = color.x;
            o[3 * i + 1] = color.y;
            o[3 * i + 2] = color.z;
        }
    }
    if (t->rgba8) {
        unsigned char px[4];
        uint32_t word;
        phong__to8_pixel(px, color.x, color.y, color.z, t->srgb, alpha);
        memcpy(&word, px, 4); /* the pixel's bytes as they lie in memory, any byte order */
        fill(t->rgba8 + 4 * i0, n, word);
    }
    if (t->depth) {
        uint32_t bits;
        memcpy(&bits, &depth, 4);
        fill(t->depth + i0, n, bits);
    }
    if (t->samples > 1 && phong__samples_ok(t)) /* the samples are the pixel's rgb and depth */
        memset(t->sample_state + i0, 0, n);
}

PHONGDEF void phong_target_clear_rect_rgba(phong_target *t, int x0, int y0, int x1, int y1,
                                           phong_vec3 color, float alpha, float depth) {
    const unsigned char a8 = phong__to8(alpha, 0);
    phong__fill_fn fill;
    size_t w;
    int y;
    if (!t || !phong__size_ok(t->width, t->height))
        return;
    x0 = x0 > 0 ? x0 : 0;
    y0 = y0 > 0 ? y0 : 0;
    x1 = x1 < t->width ? x1 : t->width;
    y1 = y1 < t->height ? y1 : t->height;
    if (x0 >= x1 || y0 >= y1)
        return;
    w = (size_t)t->width;
    fill = phong__fill_of();       /* once: the choice reads the environment */
    if (x0 == 0 && x1 == t->width) /* whole rows are one run */
        phong__clear_run(t, (size_t)y0 * w, (size_t)(y1 - y0) * w, color, a8, depth, fill);
    else
        for (y = y0; y < y1; y++)
            phong__clear_run(t, (size_t)y * w + (size_t)x0, (size_t)(x1 - x0), color, a8, depth,
                             fill);
}

PHONGDEF void phong_target_clear_rect(phong_target *t, int x0, int y0, int x1, int y1,
                                      phong_vec3 color, float depth) {
    phong_target_clear_rect_rgba(t, x0, y0, x1, y1, color, 1.0f, depth);
}

PHONGDEF void phong_target_clear_rgba(phong_target *t, phong_vec3 color, float alpha, float depth) {
    if (t)
        phong_target_clear_rect_rgba(t, 0, 0, t->width, t->height, color, alpha, depth);
}

PHONGDEF void phong_target_clear(phong_target *t, phong_vec3 color, float depth) {
    if (t)
        phong_target_clear_rect_rgba(t, 0, 0, t->width, t->height, color, 1.0f, depth);
}

/* The alpha of pixel i from its s sample alphas (NULL: 255): their mean,
 * rounded to nearest, halves up (2 of 4 samples at 255 on 0: 128). */
static inline unsigned char phong__alpha_mean(const unsigned char *sa, size_t i, size_t s) {
    unsigned sum = 0;
    size_t k;
    if (!sa)
        return 255;
    for (k = 0; k < s; k++)
        sum += sa[i * s + k];
    return (unsigned char)((sum + (unsigned)s / 2u) / (unsigned)s);
}

/* The alpha-weighted mean of pixel i's s sample colours (phong__straight_rgb),
 * out of line: it runs only at the edges of a draw over a transparent clear. */
PHONG__FN void phong__straight_mean(const float *srgb, const unsigned char *a, size_t i, size_t s,
                                    float out[3]) {
    double w = 0.0, c[3] = {0.0, 0.0, 0.0};
    size_t k;
    int j;
    for (k = 0; k < s; k++) {
        w += a[k];
        for (j = 0; j < 3; j++)
            c[j] += a[k] * (double)srgb[3 * (i * s + k) + (size_t)j];
    }
    for (j = 0; j < 3; j++) /* w > 0: the alphas differ */
        out[j] = (float)(c[j] / w);
}

/* The colour rgba8 holds for pixel i when its s samples' alphas differ: the
 * mean of the sample colours weighted by their alphas, so straight (not
 * premultiplied) alpha, as PNG files and compositing take it: a transparent
 * clear's colour does not bleed into the edge. Returns 0, out untouched,
 * when every alpha is the same (rgba8 then takes the plain mean: the bits of
 * an opaque target). */
static inline int phong__straight_rgb(const float *srgb, const unsigned char *sa, size_t i,
                                      size_t s, float out[3]) {
    const unsigned char *a = sa ? sa + i * s : NULL;
    const uint32_t all = a ? a[0] * 0x01010101u : 0u;
    uint32_t w;
    size_t k;
    if (!a)
        return 0;
    for (k = 0; k < s; k += 4) { /* s is 4, 8 or 16: words of four alphas */
        memcpy(&w, a + k, 4);
        if (w != all)
            break;
    }
    if (k == s)
        return 0;
    phong__straight_mean(srgb, a, i, s, out);
    return 1;
}

/* Pixel i's s samples (a power of two, a constant where inlined) into its
 * rgb, rgba8 (when there) and depth (with sample depths): colour the mean in
 * linear light, depth the nearest sample's. The sum is pairwise in sample
 * order, so the mean of equal samples is that value exactly (as state 2
 * has it), and the bits do not depend on where or when a pixel is resolved. */
static inline void phong__resolve_pixel(const float *srgb, const float *sd, const unsigned char *sa,
                                        float *rgb, float *depth, unsigned char *rgba8, int enc,
                                        size_t i, size_t s) {
    const float inv = 1.0f / (float)s; /* exact */
    float c[3 * PHONG_MAX_SAMPLES];
    size_t j, h;
    memcpy(c, srgb + 3 * i * s, 3 * s * sizeof(float));
    for (h = s / 2; h > 0; h /= 2)
        for (j = 0; j < h; j++) { /* sample j = samples 2j + 2j+1 */
            c[3 * j] = c[6 * j] + c[6 * j + 3];
            c[3 * j + 1] = c[6 * j + 1] + c[6 * j + 4];
            c[3 * j + 2] = c[6 * j + 2] + c[6 * j + 5];
        }
    c[0] *= inv;
    c[1] *= inv;
    c[2] *= inv;
    memcpy(rgb + 3 * i, c, 3 * sizeof(float));
    if (rgba8) {
        float st[3];
        const float *o = phong__straight_rgb(srgb, sa, i, s, st) ? st : c;
        phong__to8_pixel(rgba8 + 4 * i, o[0], o[1], o[2], enc, phong__alpha_mean(sa, i, s));
    }
    if (sd) {
        float z = sd[i * s];
        for (j = 1; j < s; j++)
            z = sd[i * s + j] < z ? sd[i * s + j] : z;
        depth[i] = z;
    }
}

/* The pixels of state 1 among [i0, i0 + n), resolved into state 3. The
 * buffers are in locals: a byte store could alias *t. */
/* Resolves the pixels in state 1 among [i0, i0 + n), 256 at a time, through
 * the kernels' resolve (the draws' own) into state 3. */
static inline void phong__resolve_run(phong_target *t, size_t i0, size_t n,
                                      phong__resolve_fn resolve) {
    unsigned char *const st = t->sample_state;
    const uint64_t ones = 0x0101010101010101u;
    int32_t at[256];
    size_t i = i0;
    int k = 0;
    while (i < i0 + n) {
        uint64_t e;
        if (i + 8 <= i0 + n && (memcpy(&e, st + i, 8), e ^= ones, !((e - ones) & ~e & ones << 7))) {
            i += 8; /* no byte of the eight is 1 */
            continue;
        }
        if (st[i] == 1) {
            at[k++] = (int32_t)i; /* < 2^28: PHONG_MAX_TARGET_SIZE squared */
            st[i] = 3;
            if (k == 256) {
                resolve(t, at, k);
                k = 0;
            }
        }
        i++;
    }
    if (k)
        resolve(t, at, k);
}

PHONGDEF phong_error phong_target_resolve_rect(phong_target *t, int x0, int y0, int x1, int y1) {
    phong__resolve_fn resolve;
    int y;
    if (!t || !phong__size_ok(t->width, t->height) || !phong__samples_ok(t))
        return PHONG_ERROR_INVALID_ARGUMENT;
    if (t->samples <= 1)
        return PHONG_OK;
    x0 = x0 > 0 ? x0 : 0;
    y0 = y0 > 0 ? y0 : 0;
    x1 = x1 < t->width ? x1 : t->width;
    y1 = y1 < t->height ? y1 : t->height;
    resolve = phong__resolve_of();
    for (y = y0; y < y1 && x0 < x1; y++)
        phong__resolve_run(t, (size_t)y * (size_t)t->width + (size_t)x0, (size_t)(x1 - x0),
                           resolve);
    return PHONG_OK;
}

PHONGDEF phong_error phong_target_resolve(phong_target *t) {
    if (!t)
        return PHONG_ERROR_INVALID_ARGUMENT;
    return phong_target_resolve_rect(t, 0, 0, t->width, t->height);
}

/* ---- meshes ---------------------------------------------------------------- */

PHONG__FN phong_error phong__mesh_alloc(phong_mesh *m, int nv, int nt, int normals, int colors) {
    memset(m, 0, sizeof *m);
    if (nv <= 0 || nt <= 0 || nv > PHONG_MAX_MESH_SIZE || nt > PHONG_MAX_MESH_SIZE)
        return PHONG_ERROR_BAD_SIZE;
    m->positions = (phong_vec3 *)PHONG_MALLOC((size_t)nv * sizeof(phong_vec3));
    m->normals = normals ? (phong_vec3 *)PHONG_MALLOC((size_t)nv * sizeof(phong_vec3)) : NULL;
    m->colors = colors ? (phong_vec3 *)PHONG_MALLOC((size_t)nv * sizeof(phong_vec3)) : NULL;
    m->indices = (unsigned *)PHONG_MALLOC((size_t)nt * 3 * sizeof(unsigned));
    if (!m->positions || !m->indices || (normals && !m->normals) || (colors && !m->colors)) {
        phong_mesh_free(m);
        return PHONG_ERROR_OUT_OF_MEMORY;
    }
    m->vertex_count = nv;
    m->triangle_count = nt;
    return PHONG_OK;
}

PHONGDEF void phong_mesh_free(phong_mesh *m) {
    if (!m)
        return;
    PHONG_FREE(m->positions);
    PHONG_FREE(m->normals);
    PHONG_FREE(m->colors);
    PHONG_FREE(m->indices);
    memset(m, 0, sizeof *m);
}

PHONGDEF phong_error phong_mesh_bounds(const phong_mesh *m, phong_vec3 *lo, phong_vec3 *hi) {
    phong_vec3 a, b;
    int i;
    if (!m || !lo || !hi || m->vertex_count <= 0 || !m->positions)
        return PHONG_ERROR_INVALID_ARGUMENT;
    a = b = m->positions[0];
    for (i = 0; i < m->vertex_count; i++) {
        const phong_vec3 p = m->positions[i];
        if (!phong__finite3(p))
            return PHONG_ERROR_NON_FINITE;
        a = phong_v3(p.x < a.x ? p.x : a.x, p.y < a.y ? p.y : a.y, p.z < a.z ? p.z : a.z);
        b = phong_v3(p.x > b.x ? p.x : b.x, p.y > b.y ? p.y : b.y, p.z > b.z ? p.z : b.z);
    }
    *lo = a;
    *hi = b;
    return PHONG_OK;
}

/* The distance along the view from which every corner of the box (offsets
 * from its centre in the camera's right, up and toward-camera axes, in
 * double) lies inside the tangents tx, ty of the image's half-angles: corner
 * k needs d >= z_k + |x_k| / tx and d >= z_k + |y_k| / ty; *nearest gets
 * the least d - z_k there. */
static inline double phong__fit_distance(double c[8][3], double tx, double ty, double *nearest) {
    double d = 0.0, lo;
    int k;
    for (k = 0; k < 8; k++) {
        double dx = c[k][2] + fabs(c[k][0]) / tx, dy = c[k][2] + fabs(c[k][1]) / ty;
        d = dx > d ? dx : d;
        d = dy > d ? dy : d;
    }
    lo = d - c[0][2];
    for (k = 1; k < 8; k++)
        lo = d - c[k][2] < lo ? d - c[k][2] : lo;
    *nearest = lo;
    return d;
}

PHONGDEF phong_error phong_camera_fit(phong_vec3 lo, phong_vec3 hi, phong_vec3 from, phong_vec3 up,
                                      float fovy, float aspect, float margin, phong_vec3 *eye,
                                      phong_vec3 *center, float *znear, float *zfar) {
    double f[3], u[3], rt[3], cu[3], c[8][3], mid[3], len, r2 = 0.0, t, d, nearest;
    const double box_lo[3] = {lo.x, lo.y, lo.z}, box_hi[3] = {hi.x, hi.y, hi.z};
    int k, j;
    if (!eye || !center || !znear || !zfar || !phong__finite3(lo) || !phong__finite3(hi) ||
        !phong__finite3(from) || !phong__finite3(up) ||
        !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z) || !(fovy > 0.0f && fovy < 3.14159265f) ||
        !(aspect > 0.0f && aspect <= FLT_MAX) || !(margin >= 0.0f && margin < 1.0f))
        return PHONG_ERROR_INVALID_ARGUMENT;
    f[0] = from.x, f[1] = from.y, f[2] = from.z;
    u[0] = up.x, u[1] = up.y, u[2] = up.z;
    len = sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
    if (!(len > 0.0))
        return PHONG_ERROR_INVALID_ARGUMENT;
    for (j = 0; j < 3; j++)
        f[j] /= len;                   /* toward the camera */
    rt[0] = u[1] * f[2] - u[2] * f[1]; /* right = up x toward (the camera looks along -f) */
    rt[1] = u[2] * f[0] - u[0] * f[2];
    rt[2] = u[0] * f[1] - u[1] * f[0];
    len = sqrt(rt[0] * rt[0] + rt[1] * rt[1] + rt[2] * rt[2]);
    if (!(len > 1e-6 * sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2])))
        return PHONG_ERROR_INVALID_ARGUMENT; /* up along the view */
    for (j = 0; j < 3; j++)
        rt[j] /= len;
    cu[0] = f[1] * rt[2] - f[2] * rt[1]; /* the camera's up: toward x right */
    cu[1] = f[2] * rt[0] - f[0] * rt[2];
    cu[2] = f[0] * rt[1] - f[1] * rt[0];
    for (j = 0; j < 3; j++) {
        mid[j] = 0.5 * (box_lo[j] + box_hi[j]);
        r2 += (box_hi[j] - box_lo[j]) * (box_hi[j] - box_lo[j]);
    }
    if (!(r2 > 0.0))
        return PHONG_ERROR_INVALID_ARGUMENT; /* a point: nothing to frame */
    for (k = 0; k < 8; k++) {
        double o[3];
        for (j = 0; j < 3; j++)
            o[j] = ((k >> j) & 1 ? box_hi[j] : box_lo[j]) - mid[j];
        c[k][0] = o[0] * rt[0] + o[1] * rt[1] + o[2] * rt[2];
        c[k][1] = o[0] * cu[0] + o[1] * cu[1] + o[2] * cu[2];
        c[k][2] = o[0] * f[0] + o[1] * f[1] + o[2] * f[2];
    }
    t = (1.0 - (double)margin) * tan(0.5 * (double)fovy);
    d = phong__fit_distance(c, t * (double)aspect, t, &nearest);
    if (!(nearest > 1e-3 * sqrt(r2))) { /* a corner on the axis: step back from it */
        d += 1e-3 * sqrt(r2) - nearest;
        nearest = 1e-3 * sqrt(r2);
    }
    *center = phong_v3((float)mid[0], (float)mid[1], (float)mid[2]);
    *eye = phong_v3((float)(mid[0] + d * f[0]), (float)(mid[1] + d * f[1]),
                    (float)(mid[2] + d * f[2]));
    *znear = (float)(0.5 * nearest);
    *zfar = (float)(2.0 * (d + sqrt(r2)));
    return PHONG_OK;
}

PHONGDEF phong_vec3 phong_mesh_face_normal(const phong_mesh *m, int t) {
    const unsigned *q;
    phong_vec3 a, b, c;
    if (!m || !m->positions || !m->indices || t < 0 || t >= m->triangle_count)
        return phong_v3(0.0f, 0.0f, 0.0f);
    q = m->indices + 3 * (size_t)t;
    if (m->vertex_count <= 0 || q[0] >= (unsigned)m->vertex_count ||
        q[1] >= (unsigned)m->vertex_count || q[2] >= (unsigned)m->vertex_count)
        return phong_v3(0.0f, 0.0f, 0.0f);
    a = m->positions[q[0]];
    b = m->positions[q[1]];
    c = m->positions[q[2]];
    return phong_normalize(phong_cross(phong_sub(b, a), phong_sub(c, a)));
}

/* Turns every triangle so its winding agrees with its analytic vertex normals. */
PHONG__FN void phong__orient_outward(phong_mesh *m) {
    int t;
    for (t = 0; t < m->triangle_count; t++) {
        unsigned *q = m->indices + 3 * t;
        phong_vec3 a = m->positions[q[0]], b = m->positions[q[1]], c = m->positions[q[2]];
        phong_vec3 f = phong_cross(phong_sub(b, a), phong_sub(c, a));
        phong_vec3 n = phong_add(m->normals[q[0]], phong_add(m->normals[q[1]], m->normals[q[2]]));
        if (phong_dot(f, n) < 0.0f) {
            unsigned s = q[0]; /* keep q[2], the provoking vertex of GL's flat shading */
            q[0] = q[1];
            q[1] = s;
        }
    }
}

PHONGDEF phong_error phong_mesh_sphere(phong_mesh *m, int segments, int rings) {
    const double pi = 3.14159265358979323846;
    int i, j, t = 0;
    phong_error e;
    if (!m)
        return PHONG_ERROR_INVALID_ARGUMENT;
    if (segments < 3 || rings < 2 || segments > 8192 || rings > 8192) {
        memset(m, 0, sizeof *m);
        return PHONG_ERROR_BAD_SIZE;
    }
    e = phong__mesh_alloc(m, (rings + 1) * (segments + 1), 2 * segments * (rings - 1), 1, 0);
    if (e != PHONG_OK)
        return e;
    for (i = 0; i <= rings; i++) {
        double th = pi * i / rings;
        for (j = 0; j <= segments; j++) {
            double ph = 2.0 * pi * j / segments;
            phong_vec3 p =
                phong_v3((float)(sin(th) * cos(ph)), (float)cos(th), (float)(-sin(th) * sin(ph)));
            if (i == 0 || i == rings)
                p.x = p.z = 0.0f;
            m->positions[i * (segments + 1) + j] = p;
            m->normals[i * (segments + 1) + j] = p;
        }
    }
    for (i = 0; i < rings; i++)
        for (j = 0; j < segments; j++) {
            unsigned a = (unsigned)(i * (segments + 1) + j), b = a + (unsigned)segments + 1,
                     c = b + 1, d = a + 1;
            if (i != 0) { /* (a, b, d) collapses at the north pole */
                m->indices[t++] = a;
                m->indices[t++] = b;
                m->indices[t++] = d;
            }
            if (i != rings - 1) { /* (d, b, c) collapses at the south pole */
                m->indices[t++] = d;
                m->indices[t++] = b;
                m->indices[t++] = c;
            }
        }
    phong__orient_outward(m);
    return PHONG_OK;
}

PHONGDEF phong_error phong_mesh_plane(phong_mesh *m, int nx, int ny) {
    int i, j, t = 0;
    phong_error e;
    if (!m)
        return PHONG_ERROR_INVALID_ARGUMENT;
    if (nx < 1 || ny < 1 || nx > 4096 || ny > 4096) {
        memset(m, 0, sizeof *m);
        return PHONG_ERROR_BAD_SIZE;
    }
    e = phong__mesh_alloc(m, (nx + 1) * (ny + 1), 2 * nx * ny, 1, 0);
    if (e != PHONG_OK)
        return e;
    for (j = 0; j <= ny; j++)
        for (i = 0; i <= nx; i++) {
            m->positions[j * (nx + 1) + i] = phong_v3(-1.0f + 2.0f * (float)i / (float)nx,
                                                      -1.0f + 2.0f * (float)j / (float)ny, 0.0f);
            m->normals[j * (nx + 1) + i] = phong_v3(0.0f, 0.0f, 1.0f);
        }
    for (j = 0; j < ny; j++)
        for (i = 0; i < nx; i++) {
            unsigned a = (unsigned)(j * (nx + 1) + i), b = a + 1, c = a + (unsigned)nx + 2,
                     d = a + (unsigned)nx + 1;
            m->indices[t++] = a;
            m->indices[t++] = b;
            m->indices[t++] = c;
            m->indices[t++] = a;
            m->indices[t++] = c;
            m->indices[t++] = d;
        }
    return PHONG_OK;
}

PHONGDEF phong_error phong_mesh_cube(phong_mesh *m) {
    /* Each face: its normal and two in-plane axes u, v with u x v = n. */
    static const float faces[6][9] = {{1, 0, 0, 0, 0, -1, 0, 1, 0}, {-1, 0, 0, 0, 0, 1, 0, 1, 0},
                                      {0, 1, 0, 1, 0, 0, 0, 0, -1}, {0, -1, 0, 1, 0, 0, 0, 0, 1},
                                      {0, 0, 1, 1, 0, 0, 0, 1, 0},  {0, 0, -1, -1, 0, 0, 0, 1, 0}};
    static const float corner[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    int f, k;
    phong_error e;
    if (!m)
        return PHONG_ERROR_INVALID_ARGUMENT;
    e = phong__mesh_alloc(m, 24, 12, 1, 0);
    if (e != PHONG_OK)
        return e;
    for (f = 0; f < 6; f++) {
        phong_vec3 n = phong_v3(faces[f][0], faces[f][1], faces[f][2]);
        phong_vec3 u = phong_v3(faces[f][3], faces[f][4], faces[f][5]);
        phong_vec3 v = phong_v3(faces[f][6], faces[f][7], faces[f][8]);
        unsigned base = (unsigned)(4 * f);
        for (k = 0; k < 4; k++) {
            m->positions[4 * f + k] =
                phong_add(n, phong_add(phong_scale(u, corner[k][0]), phong_scale(v, corner[k][1])));
            m->normals[4 * f + k] = n;
        }
        m->indices[6 * f + 0] = base;
        m->indices[6 * f + 1] = base + 1;
        m->indices[6 * f + 2] = base + 2;
        m->indices[6 * f + 3] = base;
        m->indices[6 * f + 4] = base + 2;
        m->indices[6 * f + 5] = base + 3;
    }
    phong__orient_outward(m);
    return PHONG_OK;
}

PHONGDEF phong_error phong_mesh_torus(phong_mesh *m, float major_radius, float minor_radius,
                                      int segments, int rings) {
    const double pi = 3.14159265358979323846;
    int i, j, t = 0;
    phong_error e;
    if (!m)
        return PHONG_ERROR_INVALID_ARGUMENT;
    memset(m, 0, sizeof *m);
    if (segments < 3 || rings < 3 || segments > 8192 || rings > 8192)
        return PHONG_ERROR_BAD_SIZE;
    if (!(major_radius > 0.0f && minor_radius > 0.0f && major_radius <= 1e18f &&
          minor_radius <= 1e18f))
        return PHONG_ERROR_INVALID_ARGUMENT;
    e = phong__mesh_alloc(m, (rings + 1) * (segments + 1), 2 * segments * rings, 1, 0);
    if (e != PHONG_OK)
        return e;
    for (i = 0; i <= rings; i++) {
        double v = 2.0 * pi * i / rings;
        for (j = 0; j <= segments; j++) {
            double u = 2.0 * pi * j / segments, rr = major_radius + minor_radius * cos(v);
            int k = i * (segments + 1) + j;
            m->positions[k] = phong_v3((float)(rr * cos(u)), (float)(minor_radius * sin(v)),
                                       (float)(-rr * sin(u)));
            m->normals[k] =
                phong_v3((float)(cos(v) * cos(u)), (float)sin(v), (float)(-cos(v) * sin(u)));
        }
    }
    for (i = 0; i < rings; i++)
        for (j = 0; j < segments; j++) {
            unsigned a = (unsigned)(i * (segments + 1) + j), b = a + (unsigned)segments + 1,
                     c = b + 1, d = a + 1;
            m->indices[t++] = a;
            m->indices[t++] = b;
            m->indices[t++] = d;
            m->indices[t++] = d;
            m->indices[t++] = b;
            m->indices[t++] = c;
        }
    phong__orient_outward(m);
    return PHONG_OK;
}

/* Heap sort of int ids with a comparator that gets a context (qsort has none). */
typedef int (*phong__cmp_fn)(int a, int b, const void *ctx);

PHONG__FN void phong__sift(int *ids, int root, int n, phong__cmp_fn cmp, const void *ctx) {
    int child;
    while ((child = 2 * root + 1) < n) {
        int s;
        if (child + 1 < n && cmp(ids[child], ids[child + 1], ctx) < 0)
            child++;
        if (cmp(ids[root], ids[child], ctx) >= 0)
            return;
        s = ids[root];
        ids[root] = ids[child];
        ids[child] = s;
        root = child;
    }
}

PHONG__FN void phong__heapsort(int *ids, int n, phong__cmp_fn cmp, const void *ctx) {
    int i;
    for (i = n / 2 - 1; i >= 0; i--)
        phong__sift(ids, i, n, cmp, ctx);
    for (i = n - 1; i > 0; i--) {
        int s = ids[0];
        ids[0] = ids[i];
        ids[i] = s;
        phong__sift(ids, 0, i, cmp, ctx);
    }
}

static inline int phong__cmp3(phong_vec3 a, phong_vec3 b) {
    if (a.x != b.x)
        return a.x < b.x ? -1 : 1;
    if (a.y != b.y)
        return a.y < b.y ? -1 : 1;
    if (a.z != b.z)
        return a.z < b.z ? -1 : 1;
    return 0;
}

/* Finite positions in order, then the non-finite ones by index (NaN has no order). */
PHONG__FN int phong__cmp_vertex_pos(int a, int b, const void *ctx) {
    const phong_vec3 *pos = (const phong_vec3 *)ctx;
    int fa = phong__finite3(pos[a]), fb = phong__finite3(pos[b]);
    int c = fa != fb ? (fa ? -1 : 1) : fa ? phong__cmp3(pos[a], pos[b]) : 0;
    return c ? c : (a > b) - (a < b);
}

typedef struct phong__corner_ctx {
    const unsigned *indices;
    const phong_vec3 *normals;
} phong__corner_ctx;

/* Corners ordered by (input vertex, corner normal, corner index). */
PHONG__FN int phong__cmp_corner(int a, int b, const void *ctx) {
    const phong__corner_ctx *k = (const phong__corner_ctx *)ctx;
    int c;
    if (k->indices[a] != k->indices[b])
        return k->indices[a] < k->indices[b] ? -1 : 1;
    c = phong__cmp3(k->normals[a], k->normals[b]);
    return c ? c : (a > b) - (a < b);
}

static inline float phong__corner_angle(phong_vec3 p, phong_vec3 a, phong_vec3 b) {
    phong_vec3 u = phong_normalize(phong_sub(a, p)), w = phong_normalize(phong_sub(b, p));
    float c = phong_dot(u, w);
    return acosf(c > 1.0f ? 1.0f : c < -1.0f ? -1.0f : c);
}

/* ---- corner normals: one crease query per distinct facet normal -------------
 * The reference rule: corner i at welded vertex v gets the normalised sum,
 * in corner order, of fw[c] * fn[c/3] over the corners c around v whose
 * facet normal passes dot(fn[c/3], fn[i/3]) >= cos_crease. That sum depends
 * only on the bits of fn[i/3], so it is computed once per distinct facet
 * normal around v (corners are sorted by vertex and normal bits), and once
 * per vertex when every facet passes. Only a vertex with more than
 * PHONG__CREASE_QUERIES distinct normals that need the test falls back to
 * representative normals (see phong__crease_cells). */
#define PHONG__CREASE_QUERIES 256

static inline uint32_t phong__fbits(float f) {
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

typedef struct phong__normals_ctx {
    const unsigned *indices;
    const int *weld;      /* welded vertex of each input vertex */
    const phong_vec3 *fn; /* facet normals */
    const float *fw;      /* corner weights */
    const int *faces;     /* corners around each welded vertex, in corner order */
    const int *start;
    float cos_crease;
} phong__normals_ctx;

/* Corners ordered by (welded vertex, facet normal bits, corner index). */
PHONG__FN int phong__cmp_corner_fn(int a, int b, const void *ctx) {
    const phong__normals_ctx *k = (const phong__normals_ctx *)ctx;
    const phong_vec3 *p = &k->fn[a / 3], *q = &k->fn[b / 3];
    uint32_t x[3], y[3];
    int i, va = k->weld[k->indices[a]], vb = k->weld[k->indices[b]];
    if (va != vb)
        return va < vb ? -1 : 1;
    x[0] = phong__fbits(p->x), x[1] = phong__fbits(p->y), x[2] = phong__fbits(p->z);
    y[0] = phong__fbits(q->x), y[1] = phong__fbits(q->y), y[2] = phong__fbits(q->z);
    for (i = 0; i < 3; i++)
        if (x[i] != y[i])
            return x[i] < y[i] ? -1 : 1;
    return (a > b) - (a < b);
}

/* The reference sum for facet normal self at vertex v (all = 1: no test). */
PHONG__FN phong_vec3 phong__crease_sum(const phong__normals_ctx *k, int v, phong_vec3 self,
                                       int all) {
    phong_vec3 sum = phong_v3(0.0f, 0.0f, 0.0f);
    int s;
    for (s = k->start[v]; s < k->start[v + 1]; s++) {
        int c = k->faces[s];
        if (all || phong_dot(k->fn[c / 3], self) >= k->cos_crease)
            sum = phong_add(sum, phong_scale(k->fn[c / 3], k->fw[c]));
    }
    return sum;
}

static inline double phong__dot3d(phong_vec3 a, const double *b) {
    return (double)a.x * b[0] + (double)a.y * b[1] + (double)a.z * b[2];
}

/* The facet normals of corners a and b have the same bits. */
PHONG__FN int phong__same_fn(const phong__normals_ctx *k, int a, int b) {
    phong_vec3 p = k->fn[a / 3], q = k->fn[b / 3];
    return phong__fbits(p.x) == phong__fbits(q.x) && phong__fbits(p.y) == phong__fbits(q.y) &&
           phong__fbits(p.z) == phong__fbits(q.z);
}

/* Cube-map cell of a nonzero direction: face (3 bits), then the 10-bit cell
 * coordinates interleaved, so key >> 2L is the cell 2^L times coarser. */
PHONG__FN uint32_t phong__dir_cell(phong_vec3 n) {
    float ax = fabsf(n.x), ay = fabsf(n.y), az = fabsf(n.z), u, w, a;
    uint32_t face, i, j, key = 0, b;
    if (ax >= ay && ax >= az)
        face = n.x < 0.0f ? 1u : 0u, a = ax, u = n.y, w = n.z;
    else if (ay >= az)
        face = n.y < 0.0f ? 3u : 2u, a = ay, u = n.z, w = n.x;
    else
        face = n.z < 0.0f ? 5u : 4u, a = az, u = n.x, w = n.y;
    u = phong__minf(phong__maxf((u / a + 1.0f) * 512.0f, 0.0f), 1023.0f);
    w = phong__minf(phong__maxf((w / a + 1.0f) * 512.0f, 0.0f), 1023.0f);
    i = (uint32_t)u;
    j = (uint32_t)w;
    for (b = 0; b < 10; b++)
        key |= ((i >> b) & 1u) << (2 * b + 1) | ((j >> b) & 1u) << (2 * b);
    return face << 20 | key;
}

typedef struct phong__cell_ctx {
    const uint32_t *key;
    int shift;
} phong__cell_ctx;

PHONG__FN int phong__cmp_cell(int a, int b, const void *ctx) {
    const phong__cell_ctx *k = (const phong__cell_ctx *)ctx;
    uint32_t x = k->key[a] >> k->shift, y = k->key[b] >> k->shift;
    return x != y ? (x < y ? -1 : 1) : (a > b) - (a < b);
}

/* Writes normalize(sum) to every corner of group g (order[grp[g]] on). */
PHONG__FN void phong__group_set(const int *order, const int *grp, int g, int ng, int hi,
                                phong_vec3 sum, phong_vec3 *cn) {
    int i, end = g + 1 < ng ? grp[g + 1] : hi;
    phong_vec3 n = phong_normalize(sum);
    for (i = grp[g]; i < end; i++)
        cn[order[i]] = n;
}

/* More than PHONG__CREASE_QUERIES distinct normals need the crease test:
 * they are binned into cube-map cells, as fine as leaves at most that many
 * cells, and each cell takes the reference sum of its first normal (a
 * facet normal at most 2.8e-3 * 2^(L/2) rad away at level L). Cost: at most
 * PHONG__CREASE_QUERIES scans of the vertex's corners. */
PHONG__FN void phong__crease_cells(const phong__normals_ctx *k, int v, const int *order,
                                   const int *grp, int ng, int *pend, int q, uint32_t *key,
                                   phong_vec3 *cn) {
    phong__cell_ctx cc;
    int i, j, cells = q, hi = k->start[v + 1];
    for (i = 0; i < q; i++)
        key[pend[i]] = phong__dir_cell(k->fn[order[grp[pend[i]]] / 3]);
    cc.key = key;
    cc.shift = 0;
    phong__heapsort(pend, q, phong__cmp_cell, &cc);
    for (; cells > PHONG__CREASE_QUERIES; cc.shift += 2)
        for (cells = 1, i = 1; i < q; i++)
            cells += (key[pend[i]] >> cc.shift) != (key[pend[i - 1]] >> cc.shift);
    cc.shift = cc.shift > 0 ? cc.shift - 2 : 0;
    for (i = 0; i < q; i = j) {
        phong_vec3 sum = phong__crease_sum(k, v, k->fn[order[grp[pend[i]]] / 3], 0);
        for (j = i; j < q && (key[pend[j]] >> cc.shift) == (key[pend[i]] >> cc.shift); j++)
            phong__group_set(order, grp, pend[j], ng, hi, sum, cn);
    }
}

/* The smallest cap (centre c, unit, and the returned radius in rad) found
 * around the nonzero facet normals of the ng groups; *zero: one is zero. */
PHONG__FN double phong__normal_cap(const phong__normals_ctx *k, const int *order, const int *grp,
                                   int ng, double *c, int *zero) {
    double r = 0.0, l;
    int g;
    c[0] = c[1] = c[2] = 0.0;
    *zero = 0;
    for (g = 0; g < ng; g++) {
        phong_vec3 u = k->fn[order[grp[g]] / 3];
        l = sqrt((double)u.x * u.x + (double)u.y * u.y + (double)u.z * u.z);
        *zero |= l == 0.0;
        if (l > 0.0)
            c[0] += u.x / l, c[1] += u.y / l, c[2] += u.z / l;
    }
    l = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    if (!(l > 1e-3)) /* normals that nearly cancel: no useful cap */
        return 4.0;
    c[0] /= l, c[1] /= l, c[2] /= l;
    for (g = 0; g < ng; g++) {
        phong_vec3 u = k->fn[order[grp[g]] / 3];
        double d;
        l = sqrt((double)u.x * u.x + (double)u.y * u.y + (double)u.z * u.z);
        d = l > 0.0 ? phong__dot3d(u, c) / l : 1.0;
        d = acos(d > 1.0 ? 1.0 : d < -1.0 ? -1.0 : d);
        r = d > r ? d : r;
    }
    return r;
}

/* Every facet at the vertex passes the test against nonzero s when s lies
 * within `safe` rad of the cap holding all of them (triangle inequality):
 * safe = acos(cos_crease + 1e-5) leaves a margin far above the float
 * test's error (a few 2^-24 for normals of length 1 +- 2^-22). */
PHONG__FN int phong__crease_all(phong_vec3 s, const double *c, double r, double safe) {
    double l = sqrt((double)s.x * s.x + (double)s.y * s.y + (double)s.z * s.z);
    double d = phong__dot3d(s, c) / l;
    return safe > 0.0 && acos(d > 1.0 ? 1.0 : d < -1.0 ? -1.0 : d) + r <= safe;
}

/* Corner normals at welded vertex v. order[lo, hi) are its corners sorted
 * by normal bits; grp, pend and key are workspace of hi - lo entries. */
PHONG__FN void phong__vertex_normals(const phong__normals_ctx *k, int v, const int *order, int *grp,
                                     int *pend, uint32_t *key, phong_vec3 *cn) {
    int i, g, ng = 0, q = 0, zero, lo = k->start[v], hi = k->start[v + 1];
    double c[3], r, safe = 0.0;
    phong_vec3 total, none = phong_v3(0.0f, 0.0f, 0.0f);
    if (lo == hi)
        return;
    for (i = lo; i < hi; i++)
        if (i == lo || !phong__same_fn(k, order[i - 1], order[i]))
            grp[ng++] = i;
    /* no crease: |dot| <= 1 + 2^-20 always passes >= -2, one sum for all */
    total = phong__crease_sum(k, v, none, 1);
    if (k->cos_crease < -1.5f) {
        for (g = 0; g < ng; g++)
            phong__group_set(order, grp, g, ng, hi, total, cn);
        return;
    }
    r = phong__normal_cap(k, order, grp, ng, c, &zero);
    if ((double)k->cos_crease + 1e-5 < 1.0 && (!zero || 0.0f >= k->cos_crease))
        safe = acos((double)k->cos_crease + 1e-5);
    for (g = 0; g < ng; g++) {
        phong_vec3 s = k->fn[order[grp[g]] / 3];
        if (s.x == 0.0f && s.y == 0.0f && s.z == 0.0f) /* dot = +-0 for every facet */
            phong__group_set(order, grp, g, ng, hi, 0.0f >= k->cos_crease ? total : none, cn);
        else if (phong__crease_all(s, c, r, safe))
            phong__group_set(order, grp, g, ng, hi, total, cn);
        else
            pend[q++] = g;
    }
    if (q > PHONG__CREASE_QUERIES) {
        phong__crease_cells(k, v, order, grp, ng, pend, q, key, cn);
        return;
    }
    for (i = 0; i < q; i++)
        phong__group_set(order, grp, pend[i], ng, hi,
                         phong__crease_sum(k, v, k->fn[order[grp[pend[i]]] / 3], 0), cn);
}

/* Every corner's normal (cn); order and grp are workspace of 3 nt ints. */
PHONG__FN phong_error phong__corner_normals(const phong_mesh *m, const int *weld,
                                            const phong_vec3 *fn, const float *fw, float cos_crease,
                                            const int *faces, const int *start, int *order,
                                            int *grp, phong_vec3 *cn) {
    int i, nc = 3 * m->triangle_count;
    int *pend = (int *)PHONG_MALLOC((size_t)nc * sizeof(int));
    uint32_t *key = (uint32_t *)PHONG_MALLOC((size_t)nc * sizeof(uint32_t));
    phong__normals_ctx k;
    if (!pend || !key) {
        PHONG_FREE(pend);
        PHONG_FREE(key);
        return PHONG_ERROR_OUT_OF_MEMORY;
    }
    k.indices = m->indices;
    k.weld = weld;
    k.fn = fn;
    k.fw = fw;
    k.faces = faces;
    k.start = start;
    k.cos_crease = cos_crease;
    for (i = 0; i < nc; i++)
        order[i] = i;
    phong__heapsort(order, nc, phong__cmp_corner_fn, &k);
    for (i = 0; i < m->vertex_count; i++)
        phong__vertex_normals(&k, i, order, grp + start[i], pend + start[i], key + start[i], cn);
    PHONG_FREE(pend);
    PHONG_FREE(key);
    return PHONG_OK;
}

/* weld[v]: the lowest vertex id at v's position (ids: scratch of vertex_count). */
PHONG__FN void phong__weld(const phong_mesh *m, int *ids, int *weld) {
    int i, nv = m->vertex_count;
    for (i = 0; i < nv; i++)
        ids[i] = i;
    phong__heapsort(ids, nv, phong__cmp_vertex_pos, m->positions);
    for (i = 0; i < nv; i++)
        weld[ids[i]] = (i > 0 && phong__finite3(m->positions[ids[i]]) &&
                        phong__finite3(m->positions[ids[i - 1]]) &&
                        !phong__cmp3(m->positions[ids[i - 1]], m->positions[ids[i]]))
                           ? weld[ids[i - 1]]
                           : ids[i];
}

/* Facet normals fn and the weight fw of each corner (0 for a facet with a
 * non-finite vertex, which so counts for nothing). */
PHONG__FN void phong__facet_weights(const phong_mesh *m, phong_normal_weight weight, phong_vec3 *fn,
                                    float *fw) {
    int t, k;
    for (t = 0; t < m->triangle_count; t++) {
        const unsigned *q = m->indices + 3 * t;
        phong_vec3 a = m->positions[q[0]], b = m->positions[q[1]], c = m->positions[q[2]];
        phong_vec3 cr = phong_cross(phong_sub(b, a), phong_sub(c, a));
        int bad = !phong__finite3(a) || !phong__finite3(b) || !phong__finite3(c);
        fn[t] = bad ? phong_v3(0.0f, 0.0f, 0.0f) : phong_normalize(cr);
        for (k = 0; k < 3; k++) {
            float w = 1.0f;
            if (weight == PHONG_NORMALS_AREA)
                w = 0.5f * phong_length(cr);
            else if (weight == PHONG_NORMALS_ANGLE)
                w = phong__corner_angle(m->positions[q[k]], m->positions[q[(k + 1) % 3]],
                                        m->positions[q[(k + 2) % 3]]);
            fw[3 * t + k] = bad ? 0.0f : w;
        }
    }
}

/* The corners around each welded vertex as compressed rows: faces[start[v]
 * .. start[v + 1]) (ids: scratch of vertex_count). */
PHONG__FN void phong__corner_rows(const phong_mesh *m, const int *weld, int *ids, int *start,
                                  int *faces) {
    int i, nv = m->vertex_count, nc = 3 * m->triangle_count;
    for (i = 0; i <= nv; i++)
        start[i] = 0;
    for (i = 0; i < nc; i++)
        start[weld[m->indices[i]] + 1]++;
    for (i = 0; i < nv; i++)
        start[i + 1] += start[i];
    for (i = 0; i < nv; i++)
        ids[i] = start[i];
    for (i = 0; i < nc; i++)
        faces[ids[weld[m->indices[i]]]++] = i;
}

/* One output vertex per distinct (input vertex, corner normal): cornerv[c]
 * for each corner c; returns their count (order: scratch of 3 triangles). */
PHONG__FN int phong__corner_vertices(const phong_mesh *m, const phong_vec3 *cn, int *order,
                                     int *cornerv) {
    phong__corner_ctx cctx;
    int i, nout = 0, nc = 3 * m->triangle_count;
    for (i = 0; i < nc; i++)
        order[i] = i;
    cctx.indices = m->indices;
    cctx.normals = cn;
    phong__heapsort(order, nc, phong__cmp_corner, &cctx);
    for (i = 0; i < nc; i++) {
        int c = order[i];
        if (i > 0 && phong__cmp_corner(order[i - 1], c, &cctx) < 0 &&
            m->indices[order[i - 1]] == m->indices[c] && !phong__cmp3(cn[order[i - 1]], cn[c]))
            cornerv[c] = cornerv[order[i - 1]];
        else
            cornerv[c] = nout++;
    }
    return nout;
}

/* Vertex normals. Vertices at the same position are welded first (a UV
 * sphere repeats positions along its seam and at its poles), so "the facets
 * sharing a vertex" means sharing a point in space, as the course intends. */
/* skip_bad: facets with a non-finite vertex count for nothing (the draw skips
 * them) instead of failing the whole mesh. */
PHONG__FN phong_error phong__mesh_normals(const phong_mesh *m, phong_mesh *out,
                                          phong_normal_weight weight, float crease_angle,
                                          int skip_bad) {
    int nv, nt, nc, i, nout;
    int *weld = NULL, *ids = NULL, *start = NULL, *faces = NULL, *order = NULL, *cornerv = NULL;
    phong_vec3 *fn = NULL, *cn = NULL;
    float *fw = NULL, cos_crease;
    phong_error e = PHONG_OK;
    if (!m || !out || m == out || !m->positions || !m->indices || m->vertex_count <= 0 ||
        m->triangle_count <= 0 || (unsigned)weight > (unsigned)PHONG_NORMALS_ANGLE ||
        !(crease_angle >= 0.0f && crease_angle <= 3.14159274f))
        return PHONG_ERROR_INVALID_ARGUMENT;
    nv = m->vertex_count;
    nt = m->triangle_count;
    if (nv > PHONG_MAX_MESH_SIZE ||
        nt > PHONG_MAX_MESH_SIZE) /* the limits of phong__mesh_alloc and phong_draw */
        return PHONG_ERROR_BAD_SIZE;
    nc = 3 * nt; /* <= 3 PHONG_MAX_MESH_SIZE < INT_MAX */
    for (i = 0; i < nc; i++)
        if (m->indices[i] >= (unsigned)nv)
            return PHONG_ERROR_BAD_INDEX;
    for (i = 0; i < nv && !skip_bad; i++)
        if (!phong__finite3(m->positions[i]))
            return PHONG_ERROR_NON_FINITE;
    cos_crease = crease_angle > 0.0f ? cosf(crease_angle) : -2.0f;
    weld = (int *)PHONG_MALLOC((size_t)nv * sizeof(int));
    ids = (int *)PHONG_MALLOC((size_t)nv * sizeof(int));
    start = (int *)PHONG_MALLOC(((size_t)nv + 1) * sizeof(int));
    faces = (int *)PHONG_MALLOC((size_t)nc * sizeof(int));
    order = (int *)PHONG_MALLOC((size_t)nc * sizeof(int));
    cornerv = (int *)PHONG_MALLOC((size_t)nc * sizeof(int));
    fn = (phong_vec3 *)PHONG_MALLOC((size_t)nt * sizeof(phong_vec3));
    fw = (float *)PHONG_MALLOC((size_t)nc * sizeof(float));
    cn = (phong_vec3 *)PHONG_MALLOC((size_t)nc * sizeof(phong_vec3));
    if (!weld || !ids || !start || !faces || !order || !cornerv || !fn || !fw || !cn) {
        e = PHONG_ERROR_OUT_OF_MEMORY;
        goto done;
    }
    phong__weld(m, ids, weld);
    phong__facet_weights(m, weight, fn, fw);
    phong__corner_rows(m, weld, ids, start, faces);
    /* each corner's normal: the weighted facets around it within the crease angle */
    e = phong__corner_normals(m, weld, fn, fw, cos_crease, faces, start, order, cornerv, cn);
    if (e != PHONG_OK)
        goto done;
    nout = phong__corner_vertices(m, cn, order, cornerv);
    e = phong__mesh_alloc(out, nout, nt, 1, m->colors != NULL);
    if (e != PHONG_OK)
        goto done;
    for (i = 0; i < nc; i++) {
        int v = cornerv[i];
        unsigned src = m->indices[i];
        out->indices[i] = (unsigned)v;
        out->positions[v] = m->positions[src];
        out->normals[v] = cn[i];
        if (m->colors)
            out->colors[v] = m->colors[src];
    }
done:
    PHONG_FREE(weld);
    PHONG_FREE(ids);
    PHONG_FREE(start);
    PHONG_FREE(faces);
    PHONG_FREE(order);
    PHONG_FREE(cornerv);
    PHONG_FREE(fn);
    PHONG_FREE(fw);
    PHONG_FREE(cn);
    return e;
}

PHONGDEF phong_error phong_mesh_normals(const phong_mesh *m, phong_mesh *out,
                                        phong_normal_weight weight, float crease_angle) {
    return phong__mesh_normals(m, out, weight, crease_angle, 0);
}

#ifndef PHONG_NO_OBJ
/* ---- OBJ meshes ------------------------------------------------------------------- */

#ifndef PHONG_NO_STDIO /* defined with the file writers */
PHONG__FN phong_error phong__read_text(const char *path, size_t max_bytes, char **text, size_t *len,
                                       char *msg, size_t msg_size, unsigned long *nul_line);
#endif

#define PHONG__OBJ_NO_NORMAL 0xffffffffu

/* A usemtl statement of a model load: the triangle it starts at and the
 * material's name in the text. */
typedef struct phong__obj_use {
    size_t first;
    const char *name;
    size_t len;
} phong__obj_use;

typedef struct phong__obj_parser {
    int line;
    phong_obj_error *err;
    phong_vec3 *v; /* positions */
    size_t nv, cap_v;
    phong_vec3 *vc; /* their colours (none, or one a position) */
    size_t nvc, cap_vc;
    phong_vec3 *vn; /* normals */
    size_t nvn, cap_vn;
    size_t nvt;
    unsigned *corners; /* (v, vn) pairs, 3 corners per triangle */
    size_t ncorners, cap_corners;
    int all_normals;
    /* model loads only (phong_obj_parse ignores usemtl and mtllib) */
    int model;
    phong__obj_use *uses;
    size_t nuses, cap_uses;
    const char *libs; /* the last mtllib statement's names, and their end */
    const char *libs_end;
    int libs_line;
} phong__obj_parser;

PHONG__FN phong_error phong__obj_fail(phong__obj_parser *p, phong_error code, const char *fmt, ...)
#if defined(__GNUC__) || defined(__clang__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

PHONG__FN phong_error phong__obj_fail(phong__obj_parser *p, phong_error code, const char *fmt,
                                      ...) {
    if (p->err) {
        va_list ap;
        p->err->line = p->line;
        va_start(ap, fmt);
        vsnprintf(p->err->message, sizeof p->err->message, fmt, ap);
        va_end(ap);
    }
    return code;
}

/* A printable copy of a token for messages: at most 24 bytes, others as '?'. */
PHONG__FN const char *phong__obj_show(const char *s, const char *e, char *buf, size_t n) {
    size_t i = 0, max = n - 1 < 24 ? n - 1 : 24;
    for (; s < e && i < max; s++, i++)
        buf[i] = (*s >= 0x20 && *s < 0x7f) ? *s : '?';
    if (s < e && i >= 3) {
        buf[i - 3] = buf[i - 2] = buf[i - 1] = '.';
    }
    buf[i] = '\0';
    return buf;
}

PHONG__FN int phong__obj_space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/* Next whitespace-separated token of [*s, e): sets *ts, *te; 0 at the end. */
PHONG__FN int phong__obj_token(const char **s, const char *e, const char **ts, const char **te) {
    const char *c = *s;
    while (c < e && phong__obj_space(*c))
        c++;
    if (c == e) {
        *s = c;
        return 0;
    }
    *ts = c;
    while (c < e && !phong__obj_space(*c))
        c++;
    *te = c;
    *s = c;
    return 1;
}

PHONG__FN int phong__obj_is(const char *s, const char *e, const char *word) {
    size_t n = strlen(word);
    return (size_t)(e - s) == n && memcmp(s, word, n) == 0;
}

/* Decimal number syntax check: [+-] (digits [. digits*] | . digits) [e [+-] digits]. */
PHONG__FN int phong__obj_number_syntax(const char *s, const char *e) {
    int digits = 0;
    if (s < e && (*s == '+' || *s == '-'))
        s++;
    while (s < e && *s >= '0' && *s <= '9')
        s++, digits++;
    if (s < e && *s == '.') {
        s++;
        while (s < e && *s >= '0' && *s <= '9')
            s++, digits++;
    }
    if (!digits)
        return 0;
    if (s < e && (*s == 'e' || *s == 'E')) {
        int edigits = 0;
        s++;
        if (s < e && (*s == '+' || *s == '-'))
            s++;
        while (s < e && *s >= '0' && *s <= '9')
            s++, edigits++;
        if (!edigits)
            return 0;
    }
    return s == e;
}

/* Any length is read exactly and rounded once, decimal to float (strtof:
 * correctly rounded, where decimal to double to float could round twice),
 * whatever the program's locale: strtof takes the locale's decimal point
 * ("," in much of Europe, two bytes in ps_AF), so the '.' is replaced by it
 * first. So 3.4028235e38 (FLT_MAX's %.8g) is FLT_MAX, and a value past
 * FLT_MAX's rounding range is refused as not finite. */
PHONGDEF int phong_parse_float(const char *s, const char *e, float *out) {
    const struct lconv *lc = localeconv();
    const char *dp = lc && lc->decimal_point && lc->decimal_point[0] ? lc->decimal_point : ".";
    size_t n = (size_t)(e - s), dn = strlen(dp), k, m = 0;
    char small[80], *buf = small, *end;
    float f;
    if (!phong__obj_number_syntax(s, e))
        return 0;
    if (n + dn + 1 > sizeof small && !(buf = (char *)PHONG_MALLOC(n + dn + 1)))
        return -1;
    for (k = 0; k < n; k++) { /* the syntax has at most one '.' */
        if (s[k] == '.') {
            memcpy(buf + m, dp, dn);
            m += dn;
        } else
            buf[m++] = s[k];
    }
    buf[m] = '\0';
    f = strtof(buf, &end);
    k = (size_t)(end - buf);
    if (buf != small)
        PHONG_FREE(buf);
    if (k != m || !(f - f == 0.0f)) /* stopped short, or past FLT_MAX */
        return -1;
    *out = f;
    return 1;
}

/* 3 when text starts with a UTF-8 byte order mark (which editors may put
 * first and which is not part of the first statement), else 0. */
PHONG__FN size_t phong__obj_bom(const char *text, size_t len) {
    return text && len >= 3 && memcmp(text, "\xEF\xBB\xBF", 3) == 0 ? 3 : 0;
}

PHONG__FN int phong__obj_grow(void **ptr, size_t *cap, size_t need, size_t elem) {
    size_t ncap;
    void *np;
    if (need <= *cap)
        return 1;
    ncap = *cap ? *cap : 64;
    while (ncap < need) {
        if (ncap > SIZE_MAX / 2)
            return 0;
        ncap *= 2;
    }
    if (ncap > SIZE_MAX / elem || !(np = PHONG_MALLOC(ncap * elem)))
        return 0;
    if (*cap) /* no realloc: PHONG_MALLOC and PHONG_FREE are the allocator */
        memcpy(np, *ptr, *cap * elem);
    PHONG_FREE(*ptr);
    *ptr = np;
    *cap = ncap;
    return 1;
}

/* v / vn: reads min..max numbers after the keyword. */
/* Between min and max numbers after keyword kw, into out; their count to *n.
 * `counts` words the counts allowed, for the message. */
PHONG__FN phong_error phong__obj_numbers(phong__obj_parser *p, const char *s, const char *e,
                                         const char *kw, int min, int max, const char *counts,
                                         float *out, int *n) {
    const char *ts, *te;
    char show[32];
    *n = 0;
    while (phong__obj_token(&s, e, &ts, &te)) {
        int r;
        if (*n == max)
            return phong__obj_fail(p, PHONG_ERROR_FORMAT,
                                   "expected %s numbers after '%s', got more", counts, kw);
        r = phong_parse_float(ts, te, &out[*n]);
        if (r == 0)
            return phong__obj_fail(p, PHONG_ERROR_FORMAT, "expected a number after '%s', got '%s'",
                                   kw, phong__obj_show(ts, te, show, sizeof show));
        if (r < 0)
            return phong__obj_fail(p, PHONG_ERROR_NON_FINITE,
                                   "number '%s' after '%s' is not a finite float",
                                   phong__obj_show(ts, te, show, sizeof show), kw);
        (*n)++;
    }
    if (*n < min)
        return phong__obj_fail(p, PHONG_ERROR_FORMAT, "expected %d numbers after '%s'", min, kw);
    return PHONG_OK;
}

/* An OBJ index (nonzero integer, sign allowed) resolved against count elements
 * defined so far; *out is 0-based. what names the element for messages. */
PHONG__FN phong_error phong__obj_index(phong__obj_parser *p, const char *s, const char *e,
                                       size_t count, const char *what, const char *whats,
                                       unsigned *out) {
    int neg = 0;
    long long v = 0;
    const char *c = s;
    char show[32];
    if (c < e && (*c == '-' || *c == '+'))
        neg = *c++ == '-';
    if (c == e)
        return phong__obj_fail(p, PHONG_ERROR_FORMAT, "expected a %s index, got '%s'", what,
                               phong__obj_show(s, e, show, sizeof show));
    for (; c < e; c++) {
        if (*c < '0' || *c > '9')
            return phong__obj_fail(p, PHONG_ERROR_FORMAT, "expected a %s index, got '%s'", what,
                                   phong__obj_show(s, e, show, sizeof show));
        if (v <= (long long)PHONG_OBJ_MAX_VERTICES * 4)
            v = v * 10 + (*c - '0');
    }
    if (v == 0)
        return phong__obj_fail(p, PHONG_ERROR_BAD_INDEX,
                               "%s index 0 is invalid (indices start at 1)", what);
    if ((unsigned long long)v > (unsigned long long)count) {
        if (v > (long long)PHONG_OBJ_MAX_VERTICES * 4)
            return phong__obj_fail(p, PHONG_ERROR_BAD_INDEX, "%s index '%s' out of range (%lu %s)",
                                   what, phong__obj_show(s, e, show, sizeof show),
                                   (unsigned long)count, whats);
        return phong__obj_fail(p, PHONG_ERROR_BAD_INDEX, "%s index %s%lld out of range (%lu %s)",
                               what, neg ? "-" : "", v, (unsigned long)count, whats);
    }
    *out = (unsigned)(neg ? (long long)count - v : v - 1);
    return PHONG_OK;
}

/* One face corner: v, v/vt, v//vn, v/vt/vn. */
PHONG__FN phong_error phong__obj_corner(phong__obj_parser *p, const char *s, const char *e,
                                        unsigned *vi, unsigned *ni) {
    const char *a = s, *b;
    phong_error r;
    unsigned ti;
    char show[32];
    int slashes = 0;
    for (b = s; b < e; b++)
        slashes += *b == '/';
    if (slashes > 2)
        return phong__obj_fail(p, PHONG_ERROR_FORMAT,
                               "expected v, v/vt, v//vn or v/vt/vn, got '%s'",
                               phong__obj_show(s, e, show, sizeof show));
    b = a;
    while (b < e && *b != '/')
        b++;
    r = phong__obj_index(p, a, b, p->nv, "vertex", "vertices", vi);
    if (r != PHONG_OK)
        return r;
    *ni = PHONG__OBJ_NO_NORMAL;
    if (b == e)
        return PHONG_OK;
    a = ++b; /* after the first '/' */
    while (b < e && *b != '/')
        b++;
    if (b == a && b == e) /* "v/": no texture index and no second '/' */
        return phong__obj_fail(p, PHONG_ERROR_FORMAT,
                               "expected v, v/vt, v//vn or v/vt/vn, got '%s'",
                               phong__obj_show(s, e, show, sizeof show));
    if (b > a) {
        r = phong__obj_index(p, a, b, p->nvt, "texture", "texture coordinates", &ti);
        if (r != PHONG_OK)
            return r;
    }
    if (b == e)
        return PHONG_OK;
    a = b + 1; /* after the second '/', which is the last */
    return phong__obj_index(p, a, e, p->nvn, "normal", "normals", ni);
}

PHONG__FN phong_error phong__obj_face(phong__obj_parser *p, const char *s, const char *e) {
    const char *ts, *te;
    unsigned first[2] = {0, 0}, prev[2] = {0, 0}, cur[2];
    long n = 0;
    while (phong__obj_token(&s, e, &ts, &te)) {
        phong_error r = phong__obj_corner(p, ts, te, &cur[0], &cur[1]);
        if (r != PHONG_OK)
            return r;
        if (cur[1] == PHONG__OBJ_NO_NORMAL)
            p->all_normals = 0;
        if (n >= 2) {
            if (p->ncorners / 3 >= (size_t)PHONG_OBJ_MAX_TRIANGLES)
                return phong__obj_fail(p, PHONG_ERROR_BAD_SIZE, "more than %ld triangles",
                                       (long)PHONG_OBJ_MAX_TRIANGLES);
            if (!phong__obj_grow((void **)&p->corners, &p->cap_corners, 2 * (p->ncorners + 3),
                                 sizeof(unsigned)))
                return phong__obj_fail(p, PHONG_ERROR_OUT_OF_MEMORY, "out of memory");
            memcpy(&p->corners[2 * p->ncorners], first, sizeof first);
            memcpy(&p->corners[2 * p->ncorners + 2], prev, sizeof prev);
            memcpy(&p->corners[2 * p->ncorners + 4], cur, sizeof cur);
            p->ncorners += 3;
        }
        if (n == 0)
            memcpy(first, cur, sizeof cur);
        memcpy(prev, cur, sizeof cur);
        n++;
    }
    if (n < 3)
        return phong__obj_fail(p, PHONG_ERROR_FORMAT, "face needs at least 3 vertices, got %ld", n);
    return PHONG_OK;
}

/* A `v` (3 numbers, or 4 with w, checked and dropped) or `vn` (3) line's
 * vector, appended to *arr (count *n, capacity *cap). */
/* Appends v to *arr (n of cap), within the reader's vertex limit. */
PHONG__FN phong_error phong__obj_push(phong__obj_parser *p, phong_vec3 v, phong_vec3 **arr,
                                      size_t *n, size_t *cap, const char *plural) {
    if (*n >= (size_t)PHONG_OBJ_MAX_VERTICES)
        return phong__obj_fail(p, PHONG_ERROR_BAD_SIZE, "more than %ld %s",
                               (long)PHONG_OBJ_MAX_VERTICES, plural);
    if (!phong__obj_grow((void **)arr, cap, *n + 1, sizeof(phong_vec3)))
        return phong__obj_fail(p, PHONG_ERROR_OUT_OF_MEMORY, "out of memory");
    (*arr)[(*n)++] = v;
    return PHONG_OK;
}

/* `vn x y z`. */
PHONG__FN phong_error phong__obj_normal(phong__obj_parser *p, const char *s, const char *e) {
    float x[3];
    int n;
    phong_error r = phong__obj_numbers(p, s, e, "vn", 3, 3, "3", x, &n);
    return r != PHONG_OK ? r
                         : phong__obj_push(p, phong_v3(x[0], x[1], x[2]), &p->vn, &p->nvn,
                                           &p->cap_vn, "normals");
}

/* `v x y z [w]`, or `v x y z r g b` (a vertex colour, as MeshLab writes it):
 * w is ignored, the colour kept as the vertex's Cd. Every v line has a
 * colour or none does. */
PHONG__FN phong_error phong__obj_vertex(phong__obj_parser *p, const char *s, const char *e) {
    float x[6];
    int n, colored;
    phong_error r = phong__obj_numbers(p, s, e, "v", 3, 6, "3, 4 or 6", x, &n);
    if (r != PHONG_OK)
        return r;
    if (n == 5)
        return phong__obj_fail(p, PHONG_ERROR_FORMAT,
                               "expected 3, 4 or 6 numbers after 'v', got 5");
    colored = n == 6;
    if (p->nv > 0 && colored != (p->nvc > 0))
        return phong__obj_fail(p, PHONG_ERROR_FORMAT,
                               "vertex colours: a colour on every 'v' line or on none");
    if (colored && !(x[3] >= 0.0f && x[4] >= 0.0f && x[5] >= 0.0f))
        return phong__obj_fail(p, PHONG_ERROR_FORMAT, "a vertex colour must be >= 0");
    r = phong__obj_push(p, phong_v3(x[0], x[1], x[2]), &p->v, &p->nv, &p->cap_v, "vertices");
    if (r == PHONG_OK && colored)
        r = phong__obj_push(p, phong_v3(x[3], x[4], x[5]), &p->vc, &p->nvc, &p->cap_vc, "vertices");
    return r;
}

/* The rest of a statement, blanks trimmed at both ends: a material's name
 * (names with spaces are kept whole); 0 when empty. */
PHONG__FN int phong__obj_rest(const char *s, const char *e, const char **ns, size_t *n) {
    while (s < e && phong__obj_space(*s))
        s++;
    while (e > s && phong__obj_space(e[-1]))
        e--;
    *ns = s;
    *n = (size_t)(e - s);
    return s < e;
}

/* `usemtl NAME`: the triangles from here on are NAME's. */
PHONG__FN phong_error phong__obj_usemtl(phong__obj_parser *p, const char *s, const char *e) {
    phong__obj_use u;
    if (!phong__obj_rest(s, e, &u.name, &u.len))
        return phong__obj_fail(p, PHONG_ERROR_FORMAT, "expected a material name after 'usemtl'");
    if (u.len >= PHONG_MTL_NAME_MAX)
        return phong__obj_fail(p, PHONG_ERROR_FORMAT, "material name longer than %d bytes",
                               PHONG_MTL_NAME_MAX - 1);
    u.first = p->ncorners / 3;
    if (p->nuses > 0 && p->uses[p->nuses - 1].first == u.first) { /* no face since the last */
        p->uses[p->nuses - 1] = u;
        return PHONG_OK;
    }
    if (!phong__obj_grow((void **)&p->uses, &p->cap_uses, p->nuses + 1, sizeof u))
        return phong__obj_fail(p, PHONG_ERROR_OUT_OF_MEMORY, "out of memory");
    p->uses[p->nuses++] = u;
    return PHONG_OK;
}

PHONG__FN phong_error phong__obj_line(phong__obj_parser *p, const char *s, const char *e) {
    const char *ks, *ke;
    const char *hash = (const char *)memchr(s, '#', (size_t)(e - s));
    if (hash)
        e = hash;
    if (!phong__obj_token(&s, e, &ks, &ke))
        return PHONG_OK; /* blank or comment */
    if (phong__obj_is(ks, ke, "v"))
        return phong__obj_vertex(p, s, e);
    if (phong__obj_is(ks, ke, "vn"))
        return phong__obj_normal(p, s, e);
    if (phong__obj_is(ks, ke, "vt")) {
        if (p->nvt >= (size_t)PHONG_OBJ_MAX_VERTICES)
            return phong__obj_fail(p, PHONG_ERROR_BAD_SIZE, "more than %ld texture coordinates",
                                   (long)PHONG_OBJ_MAX_VERTICES);
        p->nvt++;
    } else if (phong__obj_is(ks, ke, "f")) {
        return phong__obj_face(p, s, e);
    } else if (p->model && phong__obj_is(ks, ke, "usemtl")) {
        return phong__obj_usemtl(p, s, e);
    } else if (p->model && phong__obj_is(ks, ke, "mtllib")) {
        if (!phong__obj_token(&s, e, &ks, &ke))
            return phong__obj_fail(p, PHONG_ERROR_FORMAT, "expected a file name after 'mtllib'");
        p->libs = ks;
        p->libs_end = e;
        p->libs_line = p->line;
    }
    /* every other statement is ignored */
    return PHONG_OK;
}

/* Stable counting sort of the corners in `in` by key(corner) < nkeys into
 * `out`; count has nkeys + 1 entries. */
static void phong__obj_sort(const phong__obj_parser *p, const unsigned *in, unsigned *out,
                            size_t *count, size_t nkeys, int by_normal) {
    size_t i, sum = 0;
    memset(count, 0, (nkeys + 1) * sizeof *count);
    for (i = 0; i < p->ncorners; i++)
        count[p->corners[2 * in[i] + (unsigned)by_normal]]++;
    for (i = 0; i <= nkeys; i++) { /* counts to first places */
        size_t c = count[i];
        count[i] = sum;
        sum += c;
    }
    for (i = 0; i < p->ncorners; i++)
        out[count[p->corners[2 * in[i] + (unsigned)by_normal]]++] = in[i];
}

/* One output vertex per distinct (v, vn) corner pair, numbered in the order
 * of their first corners: idx[corner] its number, outv/outn its v and vn;
 * returns the count, or (size_t)-1 out of memory. Sorting the corners by vn
 * and then, stably, by v brings equal pairs together in corner order (two
 * counting sorts): linear time whatever the file, where a hash of the
 * pairs could be aimed (distinct pairs made to collide). */
PHONG__FN size_t phong__obj_pairs(const phong__obj_parser *p, unsigned *idx, unsigned *outv,
                                  unsigned *outn) {
    size_t n = p->ncorners, keys = p->nv > p->nvn ? p->nv : p->nvn, i, nout = 0;
    unsigned *a = (unsigned *)PHONG_MALLOC(n * sizeof(unsigned));
    unsigned *b = (unsigned *)PHONG_MALLOC(n * sizeof(unsigned));
    size_t *count = (size_t *)PHONG_MALLOC((keys + 1) * sizeof(size_t));
    if (a && b && count) {
        for (i = 0; i < n; i++)
            a[i] = (unsigned)i;
        phong__obj_sort(p, a, b, count, p->nvn, 1);
        phong__obj_sort(p, b, a, count, p->nv, 0);
        /* b[corner]: the first corner of its pair's run (the run is in corner order) */
        for (i = 0; i < n; i++) {
            const unsigned *c = p->corners + 2 * a[i], *prev = p->corners + 2 * a[i - (i > 0)];
            b[a[i]] = i > 0 && c[0] == prev[0] && c[1] == prev[1] ? b[a[i - 1]] : a[i];
        }
        for (i = 0; i < n; i++) { /* a first corner comes before the others of its pair */
            if (b[i] == (unsigned)i) {
                outv[nout] = p->corners[2 * i];
                outn[nout] = p->corners[2 * i + 1];
                idx[i] = (unsigned)nout++;
            } else
                idx[i] = idx[b[i]];
        }
    } else
        nout = (size_t)-1;
    PHONG_FREE(a);
    PHONG_FREE(b);
    PHONG_FREE(count);
    return nout;
}

/* The vertices of a file whose every corner names a normal: one per
 * distinct (v, vn) pair, into *pos and *nor (allocated), *nout of them. */
PHONG__FN phong_error phong__obj_build_pairs(phong__obj_parser *p, unsigned *idx, phong_vec3 **pos,
                                             phong_vec3 **nor, phong_vec3 **col, size_t *nout) {
    size_t i, n;
    unsigned *outv, *outn;
    phong_error e = PHONG_OK;
    outv = (unsigned *)PHONG_MALLOC(p->ncorners * sizeof(unsigned));
    outn = (unsigned *)PHONG_MALLOC(p->ncorners * sizeof(unsigned));
    n = outv && outn ? phong__obj_pairs(p, idx, outv, outn) : (size_t)-1;
    if (n == (size_t)-1)
        e = PHONG_ERROR_OUT_OF_MEMORY;
    else if (n > (size_t)PHONG_OBJ_MAX_VERTICES) {
        p->line = 0;
        e = phong__obj_fail(p, PHONG_ERROR_BAD_SIZE, "more than %ld distinct (v, vn) pairs",
                            (long)PHONG_OBJ_MAX_VERTICES);
    } else {
        *pos = (phong_vec3 *)PHONG_MALLOC(n * sizeof(phong_vec3));
        *nor = (phong_vec3 *)PHONG_MALLOC(n * sizeof(phong_vec3));
        *col = p->nvc ? (phong_vec3 *)PHONG_MALLOC(n * sizeof(phong_vec3)) : NULL;
        e = *pos && *nor && (*col || !p->nvc) ? PHONG_OK : PHONG_ERROR_OUT_OF_MEMORY;
        for (i = 0; e == PHONG_OK && i < n; i++) {
            (*pos)[i] = p->v[outv[i]];
            (*nor)[i] = p->vn[outn[i]];
            if (*col)
                (*col)[i] = p->vc[outv[i]];
        }
        *nout = n;
    }
    PHONG_FREE(outv);
    PHONG_FREE(outn);
    return e;
}

/* Builds the output mesh from the parsed arrays. */
PHONG__FN phong_error phong__obj_build(phong__obj_parser *p, phong_mesh *mesh) {
    size_t i, nout = 0, ntri = p->ncorners / 3;
    phong_vec3 *pos = NULL, *nor = NULL, *col = NULL;
    unsigned *idx;
    phong_error e = PHONG_ERROR_OUT_OF_MEMORY;
    if (ntri == 0) {
        p->line = 0; /* the file's fault, not a line's */
        return phong__obj_fail(p, PHONG_ERROR_FORMAT, "no faces ('f' lines) in the file");
    }
    idx = (unsigned *)PHONG_MALLOC(p->ncorners * sizeof(unsigned));
    if (idx && (!p->all_normals || p->nvn == 0)) {
        /* normals dropped: the v lines in order */
        pos = (phong_vec3 *)PHONG_MALLOC(p->nv * sizeof(phong_vec3));
        col = p->nvc ? (phong_vec3 *)PHONG_MALLOC(p->nv * sizeof(phong_vec3)) : NULL;
        if (pos && (col || !p->nvc)) {
            memcpy(pos, p->v, p->nv * sizeof(phong_vec3));
            if (col)
                memcpy(col, p->vc, p->nv * sizeof(phong_vec3));
            for (i = 0; i < p->ncorners; i++)
                idx[i] = p->corners[2 * i];
            nout = p->nv;
            e = PHONG_OK;
        }
    } else if (idx)
        e = phong__obj_build_pairs(p, idx, &pos, &nor, &col, &nout);
    if (e != PHONG_OK) {
        PHONG_FREE(pos);
        PHONG_FREE(nor);
        PHONG_FREE(col);
        PHONG_FREE(idx);
        if (e != PHONG_ERROR_OUT_OF_MEMORY)
            return e; /* already described */
        p->line = 0;
        return phong__obj_fail(p, PHONG_ERROR_OUT_OF_MEMORY, "out of memory");
    }
    mesh->positions = pos;
    mesh->normals = nor;
    mesh->colors = col;
    mesh->vertex_count = (int)nout;
    mesh->indices = idx;
    mesh->triangle_count = (int)ntri;
    return PHONG_OK;
}

/* Starts a parse: *p ready, *err and *mesh cleared. */
PHONG__FN void phong__obj_begin(phong__obj_parser *p, phong_mesh *mesh, phong_obj_error *err) {
    memset(p, 0, sizeof *p);
    p->err = err;
    p->all_normals = 1;
    if (err) {
        err->line = 0;
        err->message[0] = '\0';
    }
    if (mesh)
        memset(mesh, 0, sizeof *mesh);
}

/* Reads every statement of the text, then builds the mesh. */
PHONG__FN phong_error phong__obj_read(phong__obj_parser *p, const char *text, size_t len,
                                      phong_mesh *mesh) {
    const char *s = text, *end;
    phong_error r = PHONG_OK;
    if (!mesh || (!text && len))
        return phong__obj_fail(p, PHONG_ERROR_INVALID_ARGUMENT, "invalid argument");
    end = text ? text + len : text; /* no arithmetic on a null pointer (len 0) */
    if (text)
        s += phong__obj_bom(text, len);
    while (s && s < end) {
        const char *nl = (const char *)memchr(s, '\n', (size_t)(end - s));
        const char *le = nl ? nl : end;
        if (p->line == INT_MAX)
            return phong__obj_fail(p, PHONG_ERROR_BAD_SIZE, "too many lines");
        p->line++;
        r = phong__obj_line(p, s, le);
        if (r != PHONG_OK)
            return r;
        s = nl ? nl + 1 : end;
    }
    return phong__obj_build(p, mesh);
}

PHONG__FN void phong__obj_end(phong__obj_parser *p) {
    PHONG_FREE(p->v);
    PHONG_FREE(p->vc);
    PHONG_FREE(p->vn);
    PHONG_FREE(p->corners);
    PHONG_FREE(p->uses);
}

PHONGDEF phong_error phong_obj_parse(const char *text, size_t len, phong_mesh *mesh,
                                     phong_obj_error *err) {
    phong__obj_parser p;
    phong_error r;
    phong__obj_begin(&p, mesh, err);
    r = phong__obj_read(&p, text, len, mesh);
    phong__obj_end(&p);
    return r;
}

#ifndef PHONG_NO_STDIO
PHONGDEF phong_error phong_obj_load(const char *path, phong_mesh *mesh, phong_obj_error *err) {
    char *buf = NULL, scratch[128];
    size_t len = 0;
    unsigned long nul_line = 0;
    phong_error r;
    if (mesh)
        memset(mesh, 0, sizeof *mesh);
    if (err) {
        err->line = 0;
        err->message[0] = '\0';
    }
    if (!path || !mesh) {
        if (err)
            snprintf(err->message, sizeof err->message, "invalid argument");
        return PHONG_ERROR_INVALID_ARGUMENT;
    }
    r = phong__read_text(path, PHONG_OBJ_MAX_FILE, &buf, &len, err ? err->message : scratch,
                         err ? sizeof err->message : sizeof scratch, &nul_line);
    if (r != PHONG_OK) {
        if (err) /* a NUL's line where every other line goes */
            err->line = nul_line <= (unsigned long)INT_MAX ? (int)nul_line : 0;
        return r;
    }
    r = phong_obj_parse(buf, len, mesh, err);
    PHONG_FREE(buf);
    return r;
}

#endif

/* ---- OBJ models: MTL materials and usemtl groups ---------------------------- */

/* What a model load read and does not draw: counted by kind (the first
 * PHONG__REPORT_KINDS kinds named, the rest counted). */
#define PHONG__REPORT_KINDS 12

typedef struct phong__report {
    char what[PHONG__REPORT_KINDS][48];
    int count[PHONG__REPORT_KINDS];
    int kinds, total;
} phong__report;

PHONG__FN void phong__report_add(phong__report *r, const char *what) {
    int k;
    r->total++;
    for (k = 0; k < r->kinds; k++)
        if (strcmp(r->what[k], what) == 0) {
            r->count[k]++;
            return;
        }
    if (r->kinds == PHONG__REPORT_KINDS)
        return;
    snprintf(r->what[r->kinds], sizeof r->what[0], "%s", what);
    r->count[r->kinds++] = 1;
}

/* "map_Kd x3, illum 7 x1", and "..." for what does not fit. */
PHONG__FN void phong__report_text(const phong__report *r, char *out, size_t n) {
    size_t at = 0;
    int k, shown = 0;
    out[0] = '\0';
    for (k = 0; k < r->kinds; k++) {
        char item[72];
        int len = snprintf(item, sizeof item, "%s%s x%d", at ? ", " : "", r->what[k], r->count[k]);
        if (len < 0 || at + (size_t)len + 6 > n)
            break;
        memcpy(out + at, item, (size_t)len + 1);
        at += (size_t)len;
        shown += r->count[k];
    }
    if (shown < r->total)
        snprintf(out + at, n - at, "%s...", at ? ", " : "");
}

/* An MTL material as read, before phong_material_from_mtl maps it. */
typedef struct phong__mtl_read {
    phong_vec3 ka, kd, ks;
    float ns;
    int illum;
} phong__mtl_read;

typedef struct phong__mtl_list {
    phong_obj_material *mat;
    phong__mtl_read *in;
    size_t n, cap_mat, cap_in;
} phong__mtl_list;

/* Ka, Kd, Ks, Ke: r [g b] (g and b equal r when left out), each within a
 * material colour's bounds. */
PHONG__FN phong_error phong__mtl_color(phong__obj_parser *q, const char *s, const char *e,
                                       const char *kw, phong__report *rep, phong_vec3 *out) {
    const char *ts, *te, *at = s;
    float x[3];
    int n;
    phong_error r;
    if (phong__obj_token(&at, e, &ts, &te) &&
        (phong__obj_is(ts, te, "spectral") || phong__obj_is(ts, te, "xyz"))) {
        char what[48];
        snprintf(what, sizeof what, "%.4s %s", kw, *ts == 's' ? "spectral" : "xyz");
        phong__report_add(rep, what);
        return PHONG_OK;
    }
    r = phong__obj_numbers(q, s, e, kw, 1, 3, "1 or 3", x, &n);
    if (r != PHONG_OK)
        return r;
    if (n == 2)
        return phong__obj_fail(q, PHONG_ERROR_FORMAT, "expected 1 or 3 numbers after '%s', got 2",
                               kw);
    if (n == 1)
        x[1] = x[2] = x[0];
    if (!(phong__coef_ok(x[0]) && phong__coef_ok(x[1]) && phong__coef_ok(x[2])))
        return phong__obj_fail(q, PHONG_ERROR_FORMAT, "'%s' must be from 0 to %g", kw,
                               (double)PHONG__MAX_COEF); /* a material's colour's bounds */
    *out = phong_v3(x[0], x[1], x[2]);
    return PHONG_OK;
}

/* One number after kw, within [lo, hi]. */
PHONG__FN phong_error phong__mtl_number(phong__obj_parser *q, const char *s, const char *e,
                                        const char *kw, float lo, float hi, float *out) {
    int n;
    phong_error r = phong__obj_numbers(q, s, e, kw, 1, 1, "1", out, &n);
    if (r == PHONG_OK && !(*out >= lo && *out <= hi) && hi == FLT_MAX)
        return phong__obj_fail(q, PHONG_ERROR_FORMAT, "'%s' must be >= %g", kw, (double)lo);
    if (r == PHONG_OK && !(*out >= lo && *out <= hi))
        return phong__obj_fail(q, PHONG_ERROR_FORMAT, "'%s' must be from %g to %g", kw, (double)lo,
                               (double)hi);
    return r;
}

/* `newmtl NAME`: a material with the defaults. */
PHONG__FN phong_error phong__mtl_new(phong__obj_parser *q, phong__mtl_list *L, const char *s,
                                     const char *e) {
    const char *name;
    size_t n;
    if (!phong__obj_rest(s, e, &name, &n))
        return phong__obj_fail(q, PHONG_ERROR_FORMAT, "expected a material name after 'newmtl'");
    if (n >= PHONG_MTL_NAME_MAX)
        return phong__obj_fail(q, PHONG_ERROR_FORMAT, "material name longer than %d bytes",
                               PHONG_MTL_NAME_MAX - 1);
    if (L->n >= PHONG_MTL_MAX_MATERIALS)
        return phong__obj_fail(q, PHONG_ERROR_BAD_SIZE, "more than %d materials",
                               PHONG_MTL_MAX_MATERIALS);
    if (!phong__obj_grow((void **)&L->mat, &L->cap_mat, L->n + 1, sizeof *L->mat) ||
        !phong__obj_grow((void **)&L->in, &L->cap_in, L->n + 1, sizeof *L->in))
        return phong__obj_fail(q, PHONG_ERROR_OUT_OF_MEMORY, "out of memory");
    memset(&L->mat[L->n], 0, sizeof *L->mat);
    memcpy(L->mat[L->n].name, name, n);
    L->in[L->n].ka = phong_v3(0.0f, 0.0f, 0.0f);
    L->in[L->n].kd = phong_v3(0.8f, 0.8f, 0.8f);
    L->in[L->n].ks = phong_v3(0.0f, 0.0f, 0.0f);
    L->in[L->n].ns = 0.0f;
    L->in[L->n].illum = 2;
    L->n++;
    return PHONG_OK;
}

/* illum N: 0-2 drawn, 3-10 reported and drawn as 2. */
PHONG__FN phong_error phong__mtl_illum(phong__obj_parser *q, const char *s, const char *e,
                                       phong__report *rep, int *illum) {
    float v;
    phong_error r = phong__mtl_number(q, s, e, "illum", 0.0f, 10.0f, &v);
    if (r != PHONG_OK)
        return r;
    if (v != (float)(int)v)
        return phong__obj_fail(q, PHONG_ERROR_FORMAT, "'illum' must be a whole number");
    *illum = (int)v;
    if (*illum > 2) {
        char what[48];
        snprintf(what, sizeof what, "illum %d (drawn as 2)", *illum);
        phong__report_add(rep, what);
        *illum = 2;
    }
    return PHONG_OK;
}

/* d (dissolve) and Tr (1 - d): kept opaque, so anything but opaque is reported. */
PHONG__FN phong_error phong__mtl_opacity(phong__obj_parser *q, const char *s, const char *e, int tr,
                                         phong__report *rep) {
    const char *ts, *te, *at = s;
    float v;
    phong_error r;
    if (!tr && phong__obj_token(&at, e, &ts, &te) && phong__obj_is(ts, te, "-halo")) {
        phong__report_add(rep, "d -halo");
        return PHONG_OK;
    }
    r = phong__mtl_number(q, s, e, tr ? "Tr" : "d", 0.0f, 1.0f, &v);
    if (r == PHONG_OK && v != (tr ? 0.0f : 1.0f))
        phong__report_add(rep, tr ? "Tr > 0 (drawn opaque)" : "d < 1 (drawn opaque)");
    return r;
}

PHONG__FN phong_error phong__mtl_line(phong__obj_parser *q, phong__mtl_list *L, phong__report *rep,
                                      const char *s, const char *e) {
    const char *ks, *ke;
    const char *hash = (const char *)memchr(s, '#', (size_t)(e - s));
    phong__mtl_read *m;
    char show[32];
    if (hash)
        e = hash;
    if (!phong__obj_token(&s, e, &ks, &ke))
        return PHONG_OK;
    if (phong__obj_is(ks, ke, "newmtl"))
        return phong__mtl_new(q, L, s, e);
    if (L->n == 0)
        return phong__obj_fail(q, PHONG_ERROR_FORMAT, "expected 'newmtl' before '%s'",
                               phong__obj_show(ks, ke, show, sizeof show));
    m = &L->in[L->n - 1];
    if (phong__obj_is(ks, ke, "Ka"))
        return phong__mtl_color(q, s, e, "Ka", rep, &m->ka);
    if (phong__obj_is(ks, ke, "Kd"))
        return phong__mtl_color(q, s, e, "Kd", rep, &m->kd);
    if (phong__obj_is(ks, ke, "Ks"))
        return phong__mtl_color(q, s, e, "Ks", rep, &m->ks);
    if (phong__obj_is(ks, ke, "Ns"))
        return phong__mtl_number(q, s, e, "Ns", 0.0f, FLT_MAX, &m->ns);
    if (phong__obj_is(ks, ke, "illum"))
        return phong__mtl_illum(q, s, e, rep, &m->illum);
    if (phong__obj_is(ks, ke, "d") || phong__obj_is(ks, ke, "Tr"))
        return phong__mtl_opacity(q, s, e, *ks == 'T', rep);
    if (phong__obj_is(ks, ke, "Ke")) {
        phong_vec3 ke3 = phong_v3(0.0f, 0.0f, 0.0f);
        phong_error r = phong__mtl_color(q, s, e, "Ke", rep, &ke3);
        if (r == PHONG_OK && (ke3.x != 0.0f || ke3.y != 0.0f || ke3.z != 0.0f))
            phong__report_add(rep, "Ke (emission)");
        return r;
    }
    /* no effect on illum 0-2 (the index of refraction, the transmission
     * filter of a transparent body, a reflection map's sharpness) */
    if (phong__obj_is(ks, ke, "Ni") || phong__obj_is(ks, ke, "Tf") ||
        phong__obj_is(ks, ke, "sharpness"))
        return PHONG_OK;
    phong__report_add(rep, phong__obj_show(ks, ke, show, sizeof show)); /* maps and the rest */
    return PHONG_OK;
}

/* Parses an MTL text into L. On an error, *err says "label:LINE: message"
 * with err->line = at (the OBJ line that named the file, or 0). */
PHONG__FN phong_error phong__mtl_parse(const char *text, size_t len, const char *label,
                                       phong__mtl_list *L, phong__report *rep, phong_obj_error *err,
                                       int at) {
    phong__obj_parser q;
    phong_obj_error qe;
    const char *s = text + phong__obj_bom(text, len), *end = text + len;
    phong_error r = PHONG_OK;
    memset(&q, 0, sizeof q);
    q.err = &qe;
    while (s < end && r == PHONG_OK) {
        const char *nl = (const char *)memchr(s, '\n', (size_t)(end - s));
        if (q.line == INT_MAX)
            r = phong__obj_fail(&q, PHONG_ERROR_BAD_SIZE, "too many lines");
        else {
            q.line++;
            r = phong__mtl_line(&q, L, rep, s, nl ? nl : end);
        }
        s = nl ? nl + 1 : end;
    }
    if (r != PHONG_OK && err) {
        err->line = at;
        snprintf(err->message, sizeof err->message, "%.24s:%d: %.88s", label, q.line, qe.message);
    }
    return r;
}

/* A material by name: the index of its last definition, or -1. */
typedef struct phong__mtl_key {
    const char *name;
    int index;
} phong__mtl_key;

static int phong__mtl_key_cmp(const void *a, const void *b) {
    const phong__mtl_key *x = (const phong__mtl_key *)a, *y = (const phong__mtl_key *)b;
    int c = strcmp(x->name, y->name);
    return c ? c : (x->index > y->index) - (x->index < y->index);
}

/* Compares the NUL-terminated key with the n bytes of name. */
PHONG__FN int phong__mtl_name_cmp(const char *key, const char *name, size_t n) {
    int c = strncmp(key, name, n);
    return c ? c : key[n] != '\0';
}

PHONG__FN int phong__mtl_find(const phong__mtl_key *keys, size_t n, const char *name, size_t len) {
    size_t lo = 0, hi = n; /* the first key above name */
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (phong__mtl_name_cmp(keys[mid].name, name, len) <= 0)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo > 0 && phong__mtl_name_cmp(keys[lo - 1].name, name, len) == 0 ? keys[lo - 1].index
                                                                            : -1;
}

/* The groups: runs of triangles between usemtl statements, neighbours of
 * one material merged; names no MTL defines reported. */
PHONG__FN phong_error phong__model_groups(const phong__obj_parser *p, const phong__mtl_list *L,
                                          phong__report *rep, phong_obj_model *m) {
    size_t ntri = (size_t)m->mesh.triangle_count, k, n = 0;
    phong__mtl_key *keys = (phong__mtl_key *)PHONG_MALLOC((L->n + 1) * sizeof *keys);
    m->groups = (phong_obj_group *)PHONG_MALLOC((p->nuses + 1) * sizeof *m->groups);
    if (!keys || !m->groups) {
        PHONG_FREE(keys);
        return PHONG_ERROR_OUT_OF_MEMORY;
    }
    for (k = 0; k < L->n; k++) {
        keys[k].name = L->mat[k].name;
        keys[k].index = (int)k;
    }
    qsort(keys, L->n, sizeof *keys, phong__mtl_key_cmp);
    for (k = 0; k <= p->nuses; k++) { /* k = 0: the triangles before any usemtl */
        const phong__obj_use *u = k ? &p->uses[k - 1] : NULL;
        size_t first = u ? u->first : 0, end = k < p->nuses ? p->uses[k].first : ntri;
        int mat = u ? phong__mtl_find(keys, L->n, u->name, u->len) : -1;
        if (u && mat < 0) {
            char what[48], show[32];
            snprintf(what, sizeof what, "usemtl '%.20s' (not defined)",
                     phong__obj_show(u->name, u->name + u->len, show, 20));
            phong__report_add(rep, what);
        }
        if (end == first)
            continue;
        if (n > 0 && m->groups[n - 1].material == mat) {
            m->groups[n - 1].triangle_count += (int)(end - first);
            continue;
        }
        memset(&m->groups[n], 0, sizeof m->groups[n]);
        m->groups[n].first_triangle = (int)first;
        m->groups[n].triangle_count = (int)(end - first);
        m->groups[n++].material = mat;
    }
    m->group_count = (int)n;
    PHONG_FREE(keys);
    return PHONG_OK;
}

/* Renumbers the vertices group by group, each group's contiguous (a vertex
 * of several groups once in each), and points each group's mesh at them. */
PHONG__FN phong_error phong__model_vertices(phong_obj_model *m) {
    phong_mesh *me = &m->mesh, out = phong_mesh_defaults();
    size_t nv = (size_t)me->vertex_count, nc = 3 * (size_t)me->triangle_count, total = 0, c;
    int *last = (int *)PHONG_MALLOC(nv * sizeof(int));
    unsigned *renum = (unsigned *)PHONG_MALLOC(nv * sizeof(unsigned));
    phong_error e = PHONG_ERROR_OUT_OF_MEMORY;
    int g;
    if (last && renum) {
        for (c = 0; c < nv; c++)
            last[c] = -1;
        for (g = 0; g < m->group_count; g++) { /* count */
            const phong_obj_group *G = &m->groups[g];
            for (c = 3 * (size_t)G->first_triangle;
                 c < 3 * (size_t)(G->first_triangle + G->triangle_count); c++)
                if (last[me->indices[c]] != g) {
                    last[me->indices[c]] = g;
                    total++;
                }
        }
        e = total > (size_t)PHONG_MAX_MESH_SIZE
                ? PHONG_ERROR_BAD_SIZE
                : phong__mesh_alloc(&out, (int)total, me->triangle_count, me->normals != NULL,
                                    me->colors != NULL);
        m->group_indices = (unsigned *)PHONG_MALLOC(nc * sizeof(unsigned));
        if (e == PHONG_OK && !m->group_indices)
            e = PHONG_ERROR_OUT_OF_MEMORY;
    }
    if (e == PHONG_OK) {
        unsigned next = 0;
        for (c = 0; c < nv; c++)
            last[c] = -1;
        for (g = 0; g < m->group_count; g++) {
            phong_obj_group *G = &m->groups[g];
            G->first_vertex = (int)next;
            for (c = 3 * (size_t)G->first_triangle;
                 c < 3 * (size_t)(G->first_triangle + G->triangle_count); c++) {
                unsigned v = me->indices[c];
                if (last[v] != g) {
                    last[v] = g;
                    renum[v] = next;
                    out.positions[next] = me->positions[v];
                    if (me->normals)
                        out.normals[next] = me->normals[v];
                    if (me->colors)
                        out.colors[next] = me->colors[v];
                    next++;
                }
                out.indices[c] = renum[v];
                m->group_indices[c] = renum[v] - (unsigned)G->first_vertex;
            }
            G->vertex_count = (int)next - G->first_vertex;
            G->mesh.positions = out.positions + G->first_vertex;
            G->mesh.normals = out.normals ? out.normals + G->first_vertex : NULL;
            G->mesh.colors = out.colors ? out.colors + G->first_vertex : NULL;
            G->mesh.vertex_count = G->vertex_count;
            G->mesh.indices = m->group_indices + 3 * (size_t)G->first_triangle;
            G->mesh.triangle_count = G->triangle_count;
        }
        phong_mesh_free(me);
        *me = out;
    } else
        phong_mesh_free(&out);
    PHONG_FREE(last);
    PHONG_FREE(renum);
    return e;
}

/* The model from the parsed OBJ (its mesh built) and the MTL materials. */
PHONG__FN phong_error phong__model_build(const phong__obj_parser *p, phong__mtl_list *L,
                                         phong__report *rep, phong_obj_model *m,
                                         phong_obj_error *err) {
    phong_error e = PHONG_OK;
    size_t k;
    if (!m->mesh.normals) { /* those phong_draw would make, for the whole mesh */
        phong_mesh tmp;
        e = phong__mesh_normals(&m->mesh, &tmp, PHONG_NORMALS_MEAN, 0.0f, 1);
        if (e == PHONG_OK) {
            phong_mesh_free(&m->mesh);
            m->mesh = tmp;
        }
    }
    for (k = 0; k < L->n; k++) {
        const phong__mtl_read *in = &L->in[k];
        L->mat[k].material = phong_material_from_mtl(in->ka, in->kd, in->ks, in->ns, in->illum);
        L->mat[k].illum = in->illum;
    }
    if (e == PHONG_OK)
        e = phong__model_groups(p, L, rep, m);
    if (e == PHONG_OK)
        e = phong__model_vertices(m);
    if (e != PHONG_OK) {
        if (err) {
            err->line = 0;
            snprintf(err->message, sizeof err->message, "%s", phong_error_string(e));
        }
        return e;
    }
    m->materials = L->mat; /* the model's now */
    m->material_count = (int)L->n;
    L->mat = NULL;
    m->unsupported = rep->total;
    phong__report_text(rep, m->unsupported_list, sizeof m->unsupported_list);
    return PHONG_OK;
}

#ifndef PHONG_NO_STDIO
/* MTL file [ts, te) of an mtllib statement, relative to the OBJ's folder
 * (dir bytes of obj_path) unless absolute, parsed into L: 1 when it could
 * be read (*r the parse's result), else 0 (nothing done). */
PHONG__FN int phong__mtl_file(const phong__obj_parser *p, const char *obj_path, size_t dir,
                              const char *ts, const char *te, phong__mtl_list *L,
                              phong__report *rep, phong_obj_error *err, phong_error *r) {
    size_t n = (size_t)(te - ts), at = *ts == '/' ? 0 : dir, len = 0;
    char *path = (char *)PHONG_MALLOC(at + n + 1), *text = NULL, msg[96], name[32];
    unsigned long nul = 0;
    int read;
    if (!path) {
        *r = PHONG_ERROR_OUT_OF_MEMORY;
        return 1;
    }
    memcpy(path, obj_path, at);
    memcpy(path + at, ts, n);
    path[at + n] = '\0';
    read =
        phong__read_text(path, PHONG_OBJ_MAX_FILE, &text, &len, msg, sizeof msg, &nul) == PHONG_OK;
    if (read)
        *r = phong__mtl_parse(text, len, phong__obj_show(ts, te, name, sizeof name), L, rep, err,
                              p->libs_line);
    PHONG_FREE(text);
    PHONG_FREE(path);
    return read;
}

/* The MTL files of the last mtllib statement: its names, or the whole rest
 * of the line where that is one file (a name with spaces); one that cannot
 * be read is reported, not an error. */
PHONG__FN phong_error phong__mtl_files(const phong__obj_parser *p, const char *obj_path,
                                       phong__mtl_list *L, phong__report *rep,
                                       phong_obj_error *err) {
    const char *s = p->libs, *ts, *te, *slash = strrchr(obj_path, '/'), *ws;
    size_t dir, wn;
    phong_error r = PHONG_OK;
#ifdef _WIN32
    const char *bs = strrchr(obj_path, '\\');
    slash = bs && (!slash || bs > slash) ? bs : slash;
#endif
    dir = slash ? (size_t)(slash - obj_path) + 1 : 0;
    if (!s)
        return PHONG_OK;
    if (phong__obj_rest(s, p->libs_end, &ws, &wn) &&
        (memchr(ws, ' ', wn) || memchr(ws, '\t', wn)) &&
        phong__mtl_file(p, obj_path, dir, ws, ws + wn, L, rep, err, &r))
        return r;
    while (r == PHONG_OK && phong__obj_token(&s, p->libs_end, &ts, &te))
        if (!phong__mtl_file(p, obj_path, dir, ts, te, L, rep, err, &r)) {
            char what[48], show[32];
            snprintf(what, sizeof what, "mtllib '%.20s' (unreadable)",
                     phong__obj_show(ts, te, show, 20));
            phong__report_add(rep, what);
        }
    return r;
}
#endif

/* The OBJ text, then its materials: from mtl (NULL: none) or, with
 * obj_path, from the files its mtllib statement names. */
PHONG__FN phong_error phong__model_read(const char *obj, size_t len, const char *mtl,
                                        size_t mtl_len, const char *obj_path,
                                        phong_obj_model *model, phong_obj_error *err) {
    phong__obj_parser p;
    phong__mtl_list L;
    phong__report rep;
    phong_error r;
    memset(&L, 0, sizeof L);
    memset(&rep, 0, sizeof rep);
    (void)obj_path; /* unused without stdio */
    if (model)
        memset(model, 0, sizeof *model);
    phong__obj_begin(&p, model ? &model->mesh : NULL, err);
    p.model = 1;
    if (!model || (!mtl && mtl_len))
        r = phong__obj_fail(&p, PHONG_ERROR_INVALID_ARGUMENT, "invalid argument");
    else
        r = phong__obj_read(&p, obj, len, &model->mesh);
#ifndef PHONG_NO_STDIO
    if (r == PHONG_OK && obj_path)
        r = phong__mtl_files(&p, obj_path, &L, &rep, err);
#endif
    if (r == PHONG_OK && mtl)
        r = phong__mtl_parse(mtl, mtl_len, "MTL", &L, &rep, err, 0);
    if (r == PHONG_OK)
        r = phong__model_build(&p, &L, &rep, model, err);
    phong__obj_end(&p);
    PHONG_FREE(L.mat);
    PHONG_FREE(L.in);
    if (r != PHONG_OK && model)
        phong_obj_model_free(model);
    return r;
}

PHONGDEF phong_error phong_obj_parse_model(const char *obj, size_t obj_len, const char *mtl,
                                           size_t mtl_len, phong_obj_model *model,
                                           phong_obj_error *err) {
    return phong__model_read(obj, obj_len, mtl, mtl_len, NULL, model, err);
}

#ifndef PHONG_NO_STDIO
PHONGDEF phong_error phong_obj_load_model(const char *path, phong_obj_model *model,
                                          phong_obj_error *err) {
    char *buf = NULL;
    size_t len = 0;
    unsigned long nul_line = 0;
    phong_obj_error local;
    phong_error r;
    phong_obj_error *e = err ? err : &local;
    if (model)
        memset(model, 0, sizeof *model);
    e->line = 0;
    snprintf(e->message, sizeof e->message, "invalid argument");
    if (!path || !model)
        return PHONG_ERROR_INVALID_ARGUMENT;
    r = phong__read_text(path, PHONG_OBJ_MAX_FILE, &buf, &len, e->message, sizeof e->message,
                         &nul_line);
    if (r != PHONG_OK) {
        e->line = nul_line <= (unsigned long)INT_MAX ? (int)nul_line : 0;
        return r;
    }
    r = phong__model_read(buf, len, NULL, 0, path, model, e);
    PHONG_FREE(buf);
    return r;
}
#endif

PHONGDEF void phong_obj_model_free(phong_obj_model *model) {
    if (!model)
        return;
    phong_mesh_free(&model->mesh);
    PHONG_FREE(model->groups);
    PHONG_FREE(model->materials);
    PHONG_FREE(model->group_indices);
    memset(model, 0, sizeof *model);
}

PHONGDEF phong_error phong_draw_model(phong_target *t, const phong_obj_model *model,
                                      const phong_material *fallback, const phong_lighting *env,
                                      const phong_render *r, phong_stats *stats) {
    phong_lighting constant = phong_lighting_defaults(); /* illum 0: Kd alone */
    int g;
    if (!model || !env || (model->group_count > 0 && !model->groups))
        return PHONG_ERROR_INVALID_ARGUMENT;
    constant.ambient = phong_v3(1.0f, 1.0f, 1.0f);
    for (g = 0; g < model->group_count; g++) { /* every material first: nothing drawn on error */
        int k = model->groups[g].material;
        const phong_material *mat = k >= 0 ? &model->materials[k].material : fallback;
        phong_error e = mat ? phong_lighting_validate(env, mat) : PHONG_ERROR_INVALID_ARGUMENT;
        if (e != PHONG_OK)
            return e;
    }
    for (g = 0; g < model->group_count; g++) {
        int k = model->groups[g].material;
        const phong_material *mat = k >= 0 ? &model->materials[k].material : fallback;
        const phong_lighting *lit = k >= 0 && model->materials[k].illum == 0 ? &constant : env;
        phong_error e = phong_draw(t, &model->groups[g].mesh, mat, lit, r, stats);
        if (e != PHONG_OK)
            return e;
    }
    return PHONG_OK;
}
#endif /* PHONG_NO_OBJ */

/* ---- draw: shared state ------------------------------------------------------
 * A draw runs: validate (every argument, once) -> prepare (matrices, lights to
 * eye space, the feature mask, the span kernel) -> vertex stage (transform,
 * normals, Gouraud lighting, outcodes, snapped screen positions) -> triangle
 * setup (clip against near, far and a guard band, cull, reject degenerates;
 * binning to tiles in a job) -> tile raster (exact integer edge walking, top-left
 * rule, depth test, plane equations) -> span shading -> target. The sections
 * below hold the per-pixel pieces first (shared state, lighting, spans, the
 * scanline raster, clipping), then the stages in pipeline order. */

/* What the per-pixel lighting of one draw needs (chosen once per draw). */
#define PHONG__F_SPEC  1u  /* some ks * Cs is non-zero */
#define PHONG__F_LOCAL 2u  /* local viewer: v from the position */
#define PHONG__F_POS   4u  /* some light is positional */
#define PHONG__F_BEAM  8u  /* some light has a spot or cone */
#define PHONG__F_ATTEN 16u /* some light is attenuated */
#define PHONG__F_BLINN 32u /* half-vector specular */
/* 64u was two-sided lighting: it is per facet now (phong__tri.nsign), in every kernel */
#define PHONG__F_VCOLOR 128u /* per-vertex diffuse colour */
#define PHONG__F_ALL    255u

#define PHONG__GUARD    2.0f /* clip x and y at +-2 w: screen within [-W/2, 3W/2] */
#define PHONG__SUB      256  /* sub-pixel steps: coordinates snap to 1/256 pixel */
#define PHONG__MAX_VARY 9    /* eye position, normal, colour */

typedef struct phong__shader {
    const phong__prepared_light *lights;
    int light_count;
    phong__surface surf; /* with the material's Cd */
    phong_vec3 ambient;  /* Cd (ka Ia) with the material's Cd, or ca (ka Ia) */
    phong_vec3 ka_ia;    /* ka * Ia, for per-vertex Cd */
    int ambient_own;     /* the material's ca: the ambient term ignores vertex colours */
    float kd;
    unsigned feat; /* what this scene needs (PHONG__F_*) */
    int two_sided;
    int powi;        /* m is a small integer: pow by squaring */
    unsigned powi_e; /* that integer */
    float pow_floor; /* x^m < FLT_MIN below this */
} phong__shader;

/* A vertex ready for setup: snapped position, depth, 1/w and varyings. */
typedef struct phong__screen_vertex {
    int32_t x, y; /* 1/256 pixel; |x|, |y| < 2^24 inside the guard band */
    float z, iw;  /* depth in [0, 1] (before clamping), 1/w */
    const float *a;
} phong__screen_vertex;

/* A vertex after the vertex stage. */
typedef struct phong__vertex_out {
    double clip[4];           /* mvp * position in double: exact products of floats */
    float a[PHONG__MAX_VARY]; /* eye position (Gouraud: lit colour), unit eye normal, Cd */
} phong__vertex_out;

/* What triangle setup reads of a vertex, apart from the rest: setup (twice
 * in a job: binning, then each tile) touches a third of the bytes, and
 * culled triangles, half of a closed mesh, touch nothing else. */
typedef struct phong__vertex_screen {
    phong__screen_vertex s; /* screen position when the vertex is inside (code 0) */
    unsigned code;          /* clip planes outside; PHONG__NONFINITE if not finite */
} phong__vertex_screen;

/* ---- draw: span kernels --------------------------------------------------------
 * The per-pixel work (depth test, interpolation, lighting, stores) is one
 * source, at the end of this file, that phong.h reads once per instruction
 * set by including itself, once per row of the list below: plain C (one
 * lane), SSE2, NEON or SIMD128 (4 lanes), AVX2 (8) and AVX-512 (16), each at
 * its register width (see "the vector layer" there). On x86 with GCC 8+ or
 * Clang 7+ the SSE2 kernels are the build's own and the AVX2 and AVX-512
 * kernels are built through target pragmas from a plain build; each draw
 * takes the widest the CPU runs (phong__isa), PHONG_ISA narrows the choice.
 * No pass lets the compiler contract a*b+c into a
 * fused multiply-add (the pragmas below), and every primitive is the same
 * operation on each lane, so every path gives the same bits. */

/* The instruction sets, one row each, narrowest first:
 *   X(number, name, layer, lanes, vectors in flight, whether the CPU has it)
 * Row 0 is the build's own and always there; a later row is taken where the
 * CPU has it and every row before it. The name is what phong_isa() returns
 * and PHONG_ISA takes, and ends the names of the row's kernels
 * (phong__span_flat_avx2, ...); the layer is the row's block in the vector
 * layer. Vectors in flight (PHONG__G) as measured (bench, Phong at 64 and
 * 256 segments, 1024x1024 and 256x256): more lets the exponent chains and
 * square roots of different fragments overlap, but wastes more lanes in a
 * triangle's last group and spills more; 4 at 1, 4 and 8 lanes (AVX2 has 16
 * registers), 3 at 16. A new instruction set is a row here and its block in
 * the vector layer. */
#define PHONG__LAYER_C       0
#define PHONG__LAYER_SSE2    1
#define PHONG__LAYER_AVX2    2
#define PHONG__LAYER_AVX512  3
#define PHONG__LAYER_NEON    4
#define PHONG__LAYER_SIMD128 5
#if !defined(PHONG_NO_SIMD) && (defined(__GNUC__) || defined(__clang__)) && \
    (defined(__x86_64__) || defined(__i386__)) && defined(__SSE2__)
#define PHONG__SSE2        1
#define PHONG__ISA_BASE(X) X(0, sse2, PHONG__LAYER_SSE2, 4, 4, 1)
#if !defined(PHONG_NO_DISPATCH) && (defined(__OPTIMIZE__) || defined(PHONG_DISPATCH)) && \
    (defined(__clang__) ? __clang_major__ >= 7 : __GNUC__ >= 8)
#define PHONG__ISA_WIDER(X)                                             \
    X(1, avx2, PHONG__LAYER_AVX2, 8, 4, __builtin_cpu_supports("avx2")) \
    X(2, avx512, PHONG__LAYER_AVX512, 16, 3, __builtin_cpu_supports("avx512f"))
#endif
#elif !defined(PHONG_NO_SIMD) && (defined(__GNUC__) || defined(__clang__)) && \
    defined(__aarch64__) && defined(__ARM_NEON) && defined(__BYTE_ORDER__) && \
    __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
#define PHONG__NEON        1 /* every AArch64 CPU has it */
#define PHONG__ISA_BASE(X) X(0, neon, PHONG__LAYER_NEON, 4, 4, 1)
#elif !defined(PHONG_NO_SIMD) && defined(__clang__) && defined(__wasm_simd128__)
#define PHONG__SIMD128     1 /* built with -msimd128: the engine must have it */
#define PHONG__ISA_BASE(X) X(0, simd128, PHONG__LAYER_SIMD128, 4, 4, 1)
#else
#define PHONG__ISA_BASE(X) X(0, c, PHONG__LAYER_C, 1, 4, 1)
#endif
#ifndef PHONG__ISA_WIDER
#define PHONG__ISA_WIDER(X)
#endif
#define PHONG__ISAS(X)                                PHONG__ISA_BASE(X) PHONG__ISA_WIDER(X)
#define PHONG__ISA_ONE(i, name, layer, lanes, g, has) +1
#define PHONG__ISA_COUNT                              (0 PHONG__ISAS(PHONG__ISA_ONE))

#ifdef __cplusplus
} /* system headers outside the extern "C" block */
#endif
#ifdef PHONG__SSE2
#include <emmintrin.h> /* the wider sets use builtins: <immintrin.h> would cost a fifth of the build */
#elif defined(PHONG__NEON)
#include <arm_neon.h>
#elif defined(PHONG__SIMD128)
#include <wasm_simd128.h>
#endif
#include <stdlib.h> /* getenv */
#ifdef __cplusplus
extern "C" {
#endif

/* A triangle after setup: plane equations a(x, y) = a0 + dadx (x - ix) +
 * dady (y - iy), evaluated at each pixel centre directly (no running sums),
 * so a pixel's value does not depend on where its span or tile starts. */
typedef struct phong__tri {
    int ix, iy;           /* reference pixel (its centre is the planes' origin) */
    float z0, dzdx, dzdy; /* depth */
    float w0, dwdx, dwdy; /* 1/w (perspective); 1 and 0 for affine */
    float wmin, wmax;     /* range of 1/w over the vertices: interpolants stay inside */
    float a0[PHONG__MAX_VARY], dadx[PHONG__MAX_VARY], dady[PHONG__MAX_VARY];
    float nsign;            /* -1: two-sided and back-facing, lit with -n; else 1 */
    phong_vec3 flat;        /* flat shading colour */
    unsigned char flat8[4]; /* and as stored in rgba8 */
} phong__tri;

/* Phong shading's fragments that passed the depth test, waiting to be shaded:
 * their offsets from the triangle's reference pixel and their pixel index
 * (below 2^28: PHONG_MAX_TARGET_SIZE squared). Room for two groups of
 * vectors shaded together at every width (G W: 4 to 48 fragments); a full
 * buffer is shaded a whole group at a time and the rest kept. */
#define PHONG__FRAGS      128
#define PHONG__MS_RUN     256         /* multisampled pixels depth tested, then shaded, together */
#define PHONG__PART_ALIKE 0x80000000u /* a queued pixel's samples were all its colour */
typedef struct phong__frags {
    int n;
    float fx[PHONG__FRAGS], fy[PHONG__FRAGS];
    int32_t at[PHONG__FRAGS];
    /* multisampling: pixels some but not all samples of which passed, and
     * those samples (PHONG__PART_ALIKE: the others took the pixel's colour
     * and alpha, kept here), waiting for their colour; two runs' worth */
    int np;
    int32_t part[2 * PHONG__MS_RUN];
    unsigned part_mask[2 * PHONG__MS_RUN];
    float part_rgb[3 * 2 * PHONG__MS_RUN];
    unsigned char part_alpha[2 * PHONG__MS_RUN];
} phong__frags;

/* One row of a multisampled triangle: each sample's span, inside the
 * scissor, repeated over 16 lanes as the sample tests read them (written by
 * the walk a batch of rows ahead, so their vector loads find them in cache,
 * not in the store queue), and the columns in some sample's span and in
 * every one's. */
typedef struct phong__sample_row {
    int32_t xa[PHONG_MAX_SAMPLES], xb[PHONG_MAX_SAMPLES]; /* lane l: sample l % n's */
    int h0, h1;                                           /* [h0, h1): some sample's */
    int in0, in1;                                         /* [in0, in1): every sample's */
} phong__sample_row;

/* What the sample tests of one row of a multisampled triangle read (the
 * multisampling section fills it, phong__sample_tests runs it). Lane l of a
 * vector of samples is sample l % n of pixel l / n, so the per-sample values
 * stand repeated over 16 lanes, the widest vector's (PHONG_MAX_SAMPLES). */
typedef struct phong__ms_row {
    float po[PHONG_MAX_SAMPLES];   /* the lane's pixel and its sample's x offset, from the pixel */
    float oy[PHONG_MAX_SAMPLES];   /* its sample's y offset */
    int32_t pj[PHONG_MAX_SAMPLES]; /* the lane's pixel */
    const int32_t *xa, *xb; /* its sample's span on the row, lane by lane (phong__sample_row) */
    float z0, dzdy, fy;     /* the depth plane's, and the row's offset from the reference pixel */
    int in0, in1;           /* the columns in every sample's span */
    float dzdx;
    int n, test, write; /* samples; the depth test and write (with sample depths) */
    float *sd, *depth;
    const float *rgb;
    unsigned char *state;
    const unsigned char *rgba8;
    phong__frags *frags; /* where the partly covered pixels wait */
} phong__ms_row;

/* A row's pixels of which all samples passed, and none did. */
typedef struct phong__ms_count {
    int nfull, nzero;
} phong__ms_count;
typedef void (*phong__sample_fn)(phong__ms_row *R, unsigned *mask, size_t row, int p0, int p1,
                                 int ix, phong__ms_count *n);
PHONG__FN void phong__ms_part(phong__ms_row *R, size_t i, unsigned mk);

/* Flat shading's lighting of n facets: the a[] of facet j's vertices at
 * fa[3 j .. 3 j + 2] (eye position, normal, Cd, as phong__vertex_out), the sign of its
 * normal nsign[j]; its colour to rgb[3 j .. 3 j + 2]. */
typedef void (*phong__facet_light_fn)(const phong__shader *sh, const float *const *fa,
                                      const float *nsign, float *rgb, int n);

typedef struct phong__ctx phong__ctx;
/* The spans of rows y .. y + n - 1: row y + i covers [x[2 i], x[2 i + 1]),
 * empty when x[2 i] >= x[2 i + 1] (a triangle's rows at once, so the kernel
 * reads the triangle once for them all); shading the first n buffered
 * fragments (Phong). */
typedef void (*phong__span_fn)(phong__ctx *c, const phong__tri *tr, int y, int n, const int *x);
typedef void (*phong__shade_fn)(phong__ctx *c, const phong__tri *tr, int n);

struct phong__ctx {
    phong_target *t;
    const phong__shader *sh;
    int x0, y0, x1, y1; /* scissor */
    int affine, depth_test, depth_write;
    int row0; /* pixel row y is buffer row y - row0 (0 but for a one-row scratch target) */
    long pixels;
    phong__shade_fn shade;              /* the draw's Phong kernel */
    phong__frags *frags;                /* the caller's, shared by a scratch context */
    const float *flat_rgb;              /* non-NULL: the next triangle's flat colour, lit already */
    phong__sample_fn sample_tests;      /* the draw's, for a multisampled target */
    phong__resolve_fn resolve;          /* and its resolve of partly covered pixels */
    phong__facet_light_fn light_facets; /* flat shading's, for a triangle lit when drawn */
};

#define PHONG__MODE_FLAT    0
#define PHONG__MODE_GOURAUD 1
#define PHONG__MODE_PHONG   2

/* Stores one pixel's colour in every colour buffer the target has. */
static inline void phong__store(phong_target *t, size_t i, float r, float g, float b) {
    if (t->rgb) {
        t->rgb[3 * i] = r;
        t->rgb[3 * i + 1] = g;
        t->rgb[3 * i + 2] = b;
    }
    if (t->rgba8)
        phong__to8_pixel(t->rgba8 + 4 * i, r, g, b, t->srgb, 255);
}

/* The next row's depth and colour where this span lies, asked for ahead:
 * the next span of the triangle starts near it, and a cache miss there would
 * otherwise wait on this span's work. Not for a target whose colour and
 * depth fit in a core's L2 (1 MB): there the asking only costs (256x256
 * Gouraud: 2%). */
static inline void phong__prefetch_row(const phong_target *t, size_t next, int y, int xa, int xb) {
#if defined(__GNUC__) || defined(__clang__)
    if (y >= t->height || (size_t)t->width * (size_t)t->height <= ((size_t)1 << 17))
        return;
    if (t->depth) {
        __builtin_prefetch(t->depth + next + (size_t)xa, 1);
        __builtin_prefetch(t->depth + next + (size_t)(xb - 1), 1);
    }
    if (t->rgba8) {
        __builtin_prefetch(t->rgba8 + 4 * (next + (size_t)xa), 1);
        __builtin_prefetch(t->rgba8 + 4 * (next + (size_t)(xb - 1)), 1);
    }
#else
    (void)t, (void)next, (void)y, (void)xa, (void)xb;
#endif
}

/* The kernels' rare lanes, out of line: lanes whose squared length under- or
 * overflows, exponents that are not small integers, peak exponents, sRGB and
 * float stores. They work on the lanes in `bits` of arrays of at most 16
 * floats (a vector stored), so every instruction set shares them and no
 * kernel carries a copy per lane. */
#if defined(__GNUC__) || defined(__clang__)
#define PHONG__LANES_FN static __attribute__((noinline, unused))
#else
#define PHONG__LANES_FN static
#endif

/* phong_normalize of each lane (x, y, z). */
PHONG__LANES_FN void phong__normalize_lanes(float *x, float *y, float *z, unsigned bits) {
    int i;
    for (i = 0; bits; i++, bits >>= 1)
        if (bits & 1u) {
            phong_vec3 u = phong_normalize(phong_v3(x[i], y[i], z[i]));
            x[i] = u.x;
            y[i] = u.y;
            z[i] = u.z;
        }
}

/* The direction (x, y, z) to a light made unit, its length into d and the
 * factor f 1, or 0 where the light sits at the point. */
PHONG__LANES_FN void phong__incident_lanes(float *x, float *y, float *z, float *d, float *f,
                                           unsigned bits) {
    int i;
    for (i = 0; bits; i++, bits >>= 1)
        if (bits & 1u) {
            phong_vec3 v = phong_v3(x[i], y[i], z[i]), u = phong_normalize(v);
            d[i] = phong_length(v);
            x[i] = u.x;
            y[i] = u.y;
            z[i] = u.z;
            f[i] = d[i] > 0.0f ? 1.0f : 0.0f;
        }
}

/* out = x^e: phong__pow1m (x is q = 1 - cos then) when peak, else phong__pow01;
 * the other lanes 0. */
PHONG__LANES_FN void phong__pow_lanes(float *out, const float *x, float e, int peak, int n,
                                      unsigned bits) {
    int i;
    for (i = 0; i < n; i++, bits >>= 1)
        out[i] = !(bits & 1u) ? 0.0f : peak ? phong__pow1m(x[i], e) : phong__pow01(x[i], e);
}

/* A peak exponent's specular base, q = 1 - cos from the unit vectors in
 * double (phong__spec_q); the other lanes 0. v: n, l, v, each x, y, z. */
PHONG__LANES_FN void phong__spec_q_lanes(float *q, const float *nx, const float *ny,
                                         const float *nz, const float *lx, const float *ly,
                                         const float *lz, const float *vx, const float *vy,
                                         const float *vz, int blinn, int n, unsigned bits) {
    int i;
    for (i = 0; i < n; i++, bits >>= 1)
        q[i] = !(bits & 1u)
                   ? 0.0f
                   : phong__spec_q(phong_v3(nx[i], ny[i], nz[i]), phong_v3(lx[i], ly[i], lz[i]),
                                   phong_v3(vx[i], vy[i], vz[i]), blinn);
}

/* Colours through phong__store: pixel p0 + i for lane i when at is NULL,
 * else pixel at[i]. */
PHONG__LANES_FN void phong__store_lanes(phong_target *t, size_t p0, const int32_t *at,
                                        const float *r, const float *g, const float *b,
                                        unsigned bits) {
    int i;
    for (i = 0; bits; i++, bits >>= 1)
        if (bits & 1u)
            phong__store(t, at ? (size_t)at[i] : p0 + (size_t)i, r[i], g[i], b[i]);
}

/* Float colours only (rgb), as phong__store_lanes. */
PHONG__LANES_FN void phong__store_rgb_lanes(float *rgb, size_t p0, const int32_t *at,
                                            const float *r, const float *g, const float *b,
                                            unsigned bits) {
    int i;
    for (i = 0; bits; i++, bits >>= 1)
        if (bits & 1u) {
            float *o = rgb + 3 * (at ? (size_t)at[i] : p0 + (size_t)i);
            o[0] = r[i];
            o[1] = g[i];
            o[2] = b[i];
        }
}

/* The largest sample-colour index the vector resolve gathers with (its
 * indices are 32-bit); above it, pixel by pixel. A test lowers it. */
#ifndef PHONG__GATHER_LIMIT
#define PHONG__GATHER_LIMIT 0x7fffffffu
#endif

/* The resolve's rare lanes (phong__resolve_list): pixels at[i] for the
 * lanes in `bits`, rgba8 of the sRGB-encoded means r, g, b with alpha a[i],
 * or (those in `straight`: straight alpha, or a target too large for the
 * vector resolve's 32-bit indices) the whole scalar resolve. Out of line, compiled
 * outside the kernel passes: the scalar code may not be contracted into a
 * pass's fused multiply-adds. */
PHONG__LANES_FN void phong__resolve_lanes(phong_target *t, const int32_t *at, const float *r,
                                          const float *g, const float *b, const int32_t *a,
                                          unsigned bits, unsigned straight) {
    int i;
    for (i = 0; bits; i++, bits >>= 1, straight >>= 1) {
        if (!(bits & 1u))
            continue;
        if (straight & 1u) {
            phong__resolve_pixel(t->sample_rgb, t->sample_depth, t->sample_alpha, t->rgb, t->depth,
                                 t->rgba8, t->srgb, (size_t)at[i], (size_t)t->samples);
            continue;
        }
        phong__to8_pixel(t->rgba8 + 4 * (size_t)at[i], r[i], g[i], b[i], 1, (unsigned char)a[i]);
    }
}

/* The Phong kernels, one per constant feature mask, the narrowest that covers
 * a scene's needs taken (the last is general). A light's own kind (positional,
 * spot, attenuated), Blinn and vertex colours are branches uniform over the
 * vectors: the general kernel runs the benchmark's spot and point lights in
 * 1.6 % (AVX2) to 3.6 % (SSE2) more instructions than one specialised for
 * them, which would cost a seventh of the implementation's build. Kernel 0,
 * directional lights only, saves 4 % (AVX2) to 9 % (SSE2) of the one-light
 * frame's instructions against the general kernel. */
#define PHONG__KERNELS(X)                \
    X(0, PHONG__F_SPEC | PHONG__F_LOCAL) \
    X(1, PHONG__F_ALL)
#define PHONG__KERNEL_COUNT 2

/* A vertex's outcode when its position, normal or colour is not finite. */
#define PHONG__NONFINITE 0x80000000u

/* Gouraud's lighting of n vertices, whose a[0..8] lie `stride` floats apart
 * and outcodes `code_stride` unsigneds apart (phong__vertex_out, phong__vertex_screen). */
typedef void (*phong__vertex_light_fn)(const phong__shader *sh, float *a, size_t stride,
                                       const unsigned *code, size_t code_stride, int n);

/* The kernels of one instruction set: each kernel pass ends with its own
 * (phong__kernels_sse2, ...), and phong__kernels_of takes the draw's. */
typedef struct phong__kernels {
    phong__span_fn flat, gouraud, phong; /* phong: the depth test, fragments packed */
    phong__shade_fn shade[PHONG__KERNEL_COUNT];
    phong__vertex_light_fn light_vertices;
    phong__facet_light_fn light_facets;
    phong__fill_fn fill;
    phong__sample_fn sample_tests;
    phong__resolve_fn resolve;
} phong__kernels;

/* A kernel pass's functions are templates (PHONG__TEMPLATE). Its
 * number is its row's (PHONG__KERNEL_PASS), which picks its lanes, vectors
 * in flight, layer and suffix from the row. */
#define PHONG__CAT2(a, b)                                 a##b
#define PHONG__CAT(a, b)                                  PHONG__CAT2(a, b)
#define PHONG__V(name)                                    PHONG__CAT(name, PHONG__SUFFIX)
#define PHONG__PASS_W(i, name, layer, lanes, g, has)      +((i) == PHONG__KERNEL_PASS ? (lanes) : 0)
#define PHONG__PASS_G(i, name, layer, lanes, g, has)      +((i) == PHONG__KERNEL_PASS ? (g) : 0)
#define PHONG__PASS_LAYER(i, name, layer, lanes, g, has)  +((i) == PHONG__KERNEL_PASS ? (layer) : 0)
#define PHONG__PASS_SUFFIX(i, name, layer, lanes, g, has) _##name,
#define PHONG__PICK_0(a, ...)                             a
#define PHONG__PICK_1(a, b, ...)                          b
#define PHONG__PICK_2(a, b, c, ...)                       c
#define PHONG__PICK_3(a, b, c, d, ...)                    d
#define PHONG__PICK(k, list)                              PHONG__CAT(PHONG__PICK_, k)(list)
#ifndef PHONG_HEADER_FILE
#define PHONG_HEADER_FILE "phong.h"
#endif
#define PHONG__KERNEL_PASS 0
#include PHONG_HEADER_FILE
#undef PHONG__KERNEL_PASS
#if PHONG__ISA_COUNT > 1
#define PHONG__KERNEL_PASS 1
#include PHONG_HEADER_FILE
#undef PHONG__KERNEL_PASS
#endif
#if PHONG__ISA_COUNT > 2
#define PHONG__KERNEL_PASS 2
#include PHONG_HEADER_FILE
#undef PHONG__KERNEL_PASS
#endif
#if PHONG__ISA_COUNT > 3
#define PHONG__KERNEL_PASS 3
#include PHONG_HEADER_FILE
#undef PHONG__KERNEL_PASS
#endif
#if PHONG__ISA_COUNT > 4
#error "phong.h: more instruction-set rows than kernel passes above"
#endif

#define PHONG__ISA_KERNELS(i, name, layer, lanes, g, has) &phong__kernels_##name,
#define PHONG__ISA_NAME(i, name, layer, lanes, g, has)    #name,
#define PHONG__ISA_DETECT(i, name, layer, lanes, g, has) \
    if (best + 1 == (i) && (has))                        \
        best = (i);
#define PHONG__ISA_NAMED(i, name, layer, lanes, g, has) \
    if (s && !strcmp(s, #name))                         \
        want = (i);

PHONG__FN const phong__kernels *phong__kernels_of(unsigned isa) {
    static const phong__kernels *const k[] = {PHONG__ISAS(PHONG__ISA_KERNELS)};
    return k[isa < PHONG__ISA_COUNT ? isa : 0];
}

/* The kernels' instruction set for this draw: the widest the CPU has, or a
 * narrower one named by the environment variable PHONG_ISA (a row's name; a
 * wider one than the CPU has is not taken, other values are ignored). Read
 * at every draw: the library keeps no state. */
PHONG__FN unsigned phong__isa(void) {
    const char *s = getenv("PHONG_ISA");
    int best = 0, want = PHONG__ISA_COUNT - 1;
    PHONG__ISAS(PHONG__ISA_DETECT)
    PHONG__ISAS(PHONG__ISA_NAMED)
    return (unsigned)(want < best ? want : best);
}

PHONG__FN phong__fill_fn phong__fill_of(void) {
    return phong__kernels_of(phong__isa())->fill;
}

PHONG__FN phong__resolve_fn phong__resolve_of(void) {
    return phong__kernels_of(phong__isa())->resolve;
}

PHONGDEF const char *phong_isa(void) {
    static const char *const names[] = {PHONG__ISAS(PHONG__ISA_NAME)};
    return names[phong__isa()];
}

/* The number of the narrowest Phong kernel whose mask covers what the scene needs. */
PHONG__FN int phong__phong_kernel_id(unsigned need) {
#define PHONG__KERNEL_PICK(id, mask)      \
    if ((need & ~(unsigned)(mask)) == 0u) \
        return id;
    PHONG__KERNELS(PHONG__KERNEL_PICK)
#undef PHONG__KERNEL_PICK
    return PHONG__KERNEL_COUNT - 1;
}

/* Shades what the fragment buffer still holds: at the end of each triangle
 * (a triangle's fragments are never shaded with another's planes). */
static inline void phong__flush(phong__ctx *c, const phong__tri *tr) {
    if (c->frags->n)
        c->shade(c, tr, c->frags->n);
}

/* ---- draw: validate ------------------------------------------------------------
 * Every argument is checked once, before anything is written. *rs receives the
 * render state with the whole-target scissor resolved. */

static inline int phong__mat_is_zero(const phong_mat4 *m) {
    int i;
    for (i = 0; i < 16; i++)
        if (m->m[i] != 0.0f)
            return 0;
    return 1;
}

static inline int phong__mat_finite(const phong_mat4 *m) {
    int i;
    for (i = 0; i < 16; i++)
        if (!phong__finite(m->m[i]))
            return 0;
    return 1;
}

/* proj * view * model in double: the float matrices' products keep their
 * precision, so clip coordinates of huge positions are not garbage. */
PHONG__FN void phong__mvp_double(const phong_mat4 *p, const phong_mat4 *v, const phong_mat4 *m,
                                 double out[16]) {
    double vm[16];
    int r, c, k;
    for (c = 0; c < 4; c++)
        for (r = 0; r < 4; r++) {
            double s = 0.0;
            for (k = 0; k < 4; k++)
                s += (double)v->m[k * 4 + r] * m->m[c * 4 + k];
            vm[c * 4 + r] = s;
        }
    for (c = 0; c < 4; c++)
        for (r = 0; r < 4; r++) {
            double s = 0.0;
            for (k = 0; k < 4; k++)
                s += (double)p->m[k * 4 + r] * vm[c * 4 + k];
            out[c * 4 + r] = s;
        }
}

/* Counts in range and the arrays they need (the indices are checked later). */
static inline int phong__mesh_shape_ok(const phong_mesh *m) {
    return m->vertex_count >= 0 && m->triangle_count >= 0 &&
           m->vertex_count <= PHONG_MAX_MESH_SIZE && m->triangle_count <= PHONG_MAX_MESH_SIZE &&
           (m->vertex_count == 0 || m->positions) && (m->triangle_count == 0 || m->indices);
}

PHONGDEF size_t phong_draw_scratch_bytes(const phong_mesh *mesh, int light_count) {
    size_t nv, nl;
    if (!mesh || light_count < 0 || !phong__mesh_shape_ok(mesh))
        return 0; /* what phong_draw rejects as PHONG_ERROR_INVALID_ARGUMENT */
    nv = (size_t)mesh->vertex_count;
    nl = (size_t)light_count;
    return nv * (sizeof(phong__vertex_out) + sizeof(phong__vertex_screen)) +
           nl * sizeof(phong__prepared_light) + 1;
}

/* Whether every index is below nv. Blocks of a fixed length without an exit
 * let compilers vectorise the test (a job runs it on one thread before the
 * work splits: 6 million indices at 1024 segments). */
static inline int phong__indices_ok(const unsigned *ix, size_t n, unsigned nv) {
    size_t i = 0, k;
    for (; n - i >= 1024; i += 1024) {
        unsigned bad = 0;
        for (k = 0; k < 1024; k++)
            bad |= (unsigned)(ix[i + k] >= nv);
        if (bad)
            return 0;
    }
    for (; i < n; i++)
        if (ix[i] >= nv)
            return 0;
    return 1;
}

/* The render state a draw runs with: *r (all 0 for NULL), an all-0 scissor
 * meaning the whole target. */
static inline void phong__render_state(const phong_target *t, const phong_render *r,
                                       phong_render *rs) {
    if (r)
        *rs = *r;
    else
        memset(rs, 0, sizeof *rs);
    if (rs->x0 == 0 && rs->y0 == 0 && rs->x1 == 0 && rs->y1 == 0) {
        rs->x1 = t->width;
        rs->y1 = t->height;
    }
}

PHONG__FN phong_error phong__validate(const phong_target *t, const phong_mesh *mesh,
                                      const phong_material *mat, const phong_lighting *env,
                                      const phong_render *r, phong_render *rs) {
    phong_error e;
    if (!t || !mesh || !mat || !env)
        return PHONG_ERROR_INVALID_ARGUMENT;
    phong__render_state(t, r, rs);
    if (!phong__size_ok(t->width, t->height))
        return PHONG_ERROR_BAD_SIZE;
    if (!phong__samples_ok(t))
        return PHONG_ERROR_INVALID_ARGUMENT;
    if (!phong__mesh_shape_ok(mesh))
        return PHONG_ERROR_INVALID_ARGUMENT;
    if ((unsigned)rs->shading > (unsigned)PHONG_SHADING_PHONG ||
        (unsigned)rs->cull > (unsigned)PHONG_CULL_FRONT ||
        (rs->flags & ~(PHONG_AFFINE | PHONG_NO_DEPTH_TEST | PHONG_NO_DEPTH_WRITE | PHONG_GENERIC)))
        return PHONG_ERROR_INVALID_ARGUMENT;
    {
        phong_lighting seen = *env; /* the draw reads neither eye nor view_direction */
        seen.eye = seen.view_direction = phong_v3(0.0f, 0.0f, 0.0f);
        e = phong_lighting_validate(&seen, mat);
    }
    if (e != PHONG_OK)
        return e;
    if (!phong__mat_finite(&rs->model) || !phong__mat_finite(&rs->view) ||
        !phong__mat_finite(&rs->projection))
        return PHONG_ERROR_NON_FINITE;
    if (rs->x0 < 0 || rs->y0 < 0 || rs->x1 > t->width || rs->y1 > t->height || rs->x0 > rs->x1 ||
        rs->y0 > rs->y1)
        return PHONG_ERROR_INVALID_ARGUMENT;
    if (!phong__indices_ok(mesh->indices, 3 * (size_t)mesh->triangle_count,
                           (unsigned)mesh->vertex_count))
        return PHONG_ERROR_BAD_INDEX;
    return PHONG_OK;
}

/* A draw with no triangle or an empty scissor writes nothing. */
static inline int phong__draw_is_empty(const phong_mesh *mesh, const phong_render *rs) {
    return mesh->triangle_count == 0 || rs->x0 == rs->x1 || rs->y0 == rs->y1;
}

/* ---- draw: prepare ---------------------------------------------------------------
 * Matrices, the mesh's normals, the lights in eye space, what the scene needs
 * (the feature mask), the span kernel for it and the shader constants: worked
 * out once per draw and only read afterwards, so later stages can share it. */

typedef struct phong__prepared_draw {
    phong_target *t;
    const phong_mesh *mesh; /* the mesh drawn: with vertex normals when the mode needs them */
    phong_mesh tmp;         /* mean-rule normals made for a mesh without them */
    phong_render rs;        /* the render state, defaults resolved */
    phong_mat4 view, mv, nm;
    double mvp[16]; /* proj * view * model in double (phong__mvp_double) */
    phong_vec3 cd;  /* the material's Cd */
    int mv_affine, mode, nvary;
    phong__shader sh;
    phong__span_fn span;                   /* the draw's span kernel */
    phong__shade_fn shade;                 /* and for Phong shading its fragment kernel */
    phong__vertex_light_fn light_vertices; /* Gouraud's lighting at the vertices */
    phong__facet_light_fn light_facets;    /* flat shading's, at the facets */
    phong__sample_fn sample_tests;         /* a multisampled target's depth tests */
    phong__resolve_fn resolve;             /* and resolve */
    phong__vertex_out *vx;                 /* the vertex stage's output, one per vertex of mesh */
    phong__vertex_screen *vs; /* and its screen positions, apart (phong__vertex_screen) */
} phong__prepared_draw;

/* The normal matrix of a model-view: its inverse transpose where that exists
 * in float, else (a singular matrix: a flattening, a planar shadow; or one so
 * near it that the inverse overflows) the cofactor matrix, the inverse
 * transpose times the determinant, scaled to a largest entry of 1 and signed
 * as the determinant (a mirror keeps its normals outward). The directions are
 * the same where both exist; normals are renormalised after it, and a normal
 * the matrix flattens to zero lights as a zero normal does. */
static phong_mat4 phong__normal_matrix(phong_mat4 mv) {
    phong_mat4 inv, nm;
    double m[16], adj[16], det, big = 0.0;
    int i;
    if (phong_mat4_inverse(mv, &inv))
        return phong_mat4_transpose(inv);
    for (i = 0; i < 16; i++)
        m[i] = phong__finite(mv.m[i]) ? mv.m[i] : 0.0; /* a non-finite one fails the vertex */
    det = phong__adjugate4(m, adj);
    for (i = 0; i < 16; i++)
        big = fabs(adj[i]) > big ? fabs(adj[i]) : big;
    if (!(big > 0.0) || big - big != 0.0) { /* rank 1 or 0: every normal flattened to 0 */
        memset(&nm, 0, sizeof nm);
        return nm;
    }
    big = (det < 0.0 ? -1.0 : 1.0) / big;
    for (i = 0; i < 16; i++) /* transposed: the cofactors themselves */
        nm.m[i] = (float)(adj[4 * (i % 4) + i / 4] * big);
    return nm;
}

/* Matrices, shading mode, and the mesh to draw. On error nothing is left allocated. */
PHONG__FN phong_error phong__prepare_geometry(phong__prepared_draw *p, phong_target *t,
                                              const phong_mesh *mesh, const phong_render *rs) {
    phong_mat4 model, proj;
    phong_error e;
    memset(p, 0, sizeof *p);
    p->t = t;
    p->mesh = mesh;
    p->rs = *rs;
    p->mode = rs->shading == PHONG_SHADING_FLAT      ? PHONG__MODE_FLAT
              : rs->shading == PHONG_SHADING_GOURAUD ? PHONG__MODE_GOURAUD
                                                     : PHONG__MODE_PHONG;
    p->nvary = p->mode == PHONG__MODE_FLAT ? 0 : p->mode == PHONG__MODE_GOURAUD ? 3 : 9;
    model = phong__mat_is_zero(&rs->model) ? phong_mat4_identity() : rs->model;
    p->view = phong__mat_is_zero(&rs->view) ? phong_mat4_identity() : rs->view;
    proj = phong__mat_is_zero(&rs->projection) ? phong_mat4_identity() : rs->projection;
    p->mv = phong_mat4_mul(p->view, model);
    phong__mvp_double(&proj, &p->view, &model, p->mvp);
    p->mv_affine =
        p->mv.m[3] == 0.0f && p->mv.m[7] == 0.0f && p->mv.m[11] == 0.0f && p->mv.m[15] == 1.0f;
    p->nm = phong__normal_matrix(p->mv);
    if (p->mode != PHONG__MODE_FLAT && !mesh->normals) {
        e = phong__mesh_normals(mesh, &p->tmp, PHONG_NORMALS_MEAN, 0.0f, 1);
        if (e != PHONG_OK)
            return e;
        p->mesh = &p->tmp;
    }
    return PHONG_OK;
}

/* Lights to eye space (into pl), the feature mask, shader constants, kernel. */
PHONG__FN void phong__prepare_shading(phong__prepared_draw *p, const phong_material *mat,
                                      const phong_lighting *env, phong__prepared_light *pl) {
    phong__shader *sh = &p->sh;
    unsigned need = 0;
    int i;
    for (i = 0; i < env->light_count; i++) {
        phong_light L = env->lights[i];
        L.direction = phong_mat4_direction(p->view, L.direction);
        L.position = phong_mat4_point(p->view, L.position);
        L.axis = phong_mat4_direction(p->view, L.axis);
        pl[i] = phong__prepare_light(&L);
        if (pl[i].positional) {
            need |= PHONG__F_POS;
            if (pl[i].beam)
                need |= PHONG__F_BEAM;
            if (pl[i].attenuation != PHONG_ATTEN_NONE)
                need |= PHONG__F_ATTEN;
        }
    }
    memset(sh, 0, sizeof *sh);
    p->cd = mat->cd;
    sh->lights = pl;
    sh->light_count = env->light_count;
    /* adding +0 turns a -0 input into +0, so every kernel stores the same zero */
    sh->surf.kd_cd = phong_add(phong_scale(mat->cd, mat->kd), phong_v3(0.0f, 0.0f, 0.0f));
    sh->surf.ks_cs = phong_add(phong_scale(mat->cs, mat->ks), phong_v3(0.0f, 0.0f, 0.0f));
    sh->surf.m = mat->m;
    sh->surf.blinn = env->specular == PHONG_SPECULAR_BLINN;
    sh->ka_ia = phong_scale(env->ambient, mat->ka);
    sh->ambient = phong__ambient_term(phong__ambient_color(mat), sh->ka_ia);
    sh->ambient_own = phong__ambient_own(mat);
    sh->kd = mat->kd;
    sh->two_sided = env->two_sided != 0;
    sh->powi = phong__powi_ok(mat->m);
    sh->powi_e = sh->powi ? (unsigned)mat->m : 0u;
    /* a hair above FLT_MIN^(1/m), so that every kept power is a normal float */
    sh->pow_floor = sh->powi ? powf(FLT_MIN, 1.0f / mat->m) * 1.0001f : 0.0f;
    if (sh->surf.ks_cs.x != 0.0f || sh->surf.ks_cs.y != 0.0f || sh->surf.ks_cs.z != 0.0f)
        need |= PHONG__F_SPEC;
    if (env->viewer == PHONG_VIEWER_LOCAL)
        need |= PHONG__F_LOCAL;
    if (sh->surf.blinn && (need & PHONG__F_SPEC))
        need |= PHONG__F_BLINN;
    if (p->mesh->colors)
        need |= PHONG__F_VCOLOR;
    sh->feat = need;
    {
        const phong__kernels *k = phong__kernels_of(phong__isa());
        p->span = p->mode == PHONG__MODE_FLAT      ? k->flat
                  : p->mode == PHONG__MODE_GOURAUD ? k->gouraud
                                                   : k->phong;
        p->shade =
            k->shade[phong__phong_kernel_id((p->rs.flags & PHONG_GENERIC) ? PHONG__F_ALL : need)];
        p->light_vertices = k->light_vertices;
        p->light_facets = k->light_facets;
        p->sample_tests = k->sample_tests;
        p->resolve = k->resolve;
    }
}

/* ---- draw: vertex stage ----------------------------------------------------------
 * Per vertex: clip and eye position, the eye-space normal (phong__normal_matrix),
 * Gouraud lighting (phong__light_vertices, in the span kernels' instruction
 * set), the outcode and, inside the view volume, the snapped
 * screen position. Vertices are independent, so any split into ranges gives
 * the same records. */

#define PHONG__PLANES 6

/* Signed distance to a clip plane, in double: with float, 2w + y for
 * w = 1, y = -1e9 rounds the 2 away and the cut lands far off the plane. */
static inline double phong__plane_dist(const double p[4], int plane) {
    switch (plane) {
    case 0:
        return p[3] + p[2]; /* near: z >= -w */
    case 1:
        return p[3] - p[2]; /* far: z <= w */
    case 2:
        return PHONG__GUARD * p[3] + p[0];
    case 3:
        return PHONG__GUARD * p[3] - p[0];
    case 4:
        return PHONG__GUARD * p[3] + p[1];
    default:
        return PHONG__GUARD * p[3] - p[1];
    }
}

static inline unsigned phong__outcode(const double p[4]) {
    unsigned code = 0;
    int k;
    for (k = 0; k < PHONG__PLANES; k++)
        if (!(phong__plane_dist(p, k) >= 0.0))
            code |= 1u << k;
    /* w must be positive to divide; near and far together imply w >= 0 */
    if (!(p[3] > 0.0))
        code |= 1u << PHONG__PLANES;
    return code;
}

/* Nearest 1/256 pixel (ties up), without a libm call: |v| < 2^16 here. */
static inline int32_t phong__round_fixed(double v) {
    double f = v * PHONG__SUB + 0.5;
    int32_t i = (int32_t)f; /* truncates toward zero */
    return i - (f < (double)i);
}

/* The target's size and guard band in double, worked out once per draw. */
typedef struct phong__viewport {
    double w, h, xlo, xhi, ylo, yhi;
} phong__viewport;

static inline phong__viewport phong__viewport_of(const phong_target *t) {
    phong__viewport k;
    k.w = t->width;
    k.h = t->height;
    /* inside the guard band but for rounding; the clamp (NaN to the low end)
     * keeps the fixed-point budget whatever w was */
    k.xlo = -0.5 * t->width - 2.0;
    k.xhi = 1.5 * t->width + 2.0;
    k.ylo = -0.5 * t->height - 2.0;
    k.yhi = 1.5 * t->height + 2.0;
    return k;
}

/* Screen position of a clip-space point inside the guard band (w > 0). */
static inline void phong__to_screen_k(const phong__viewport *k, const double p[4], const float *a,
                                      phong__screen_vertex *o) {
    double iw = 1.0 / p[3];
    double sx = (p[0] * iw * 0.5 + 0.5) * k->w;
    double sy = (0.5 - p[1] * iw * 0.5) * k->h;
    sx = sx > k->xlo ? (sx < k->xhi ? sx : k->xhi) : k->xlo;
    sy = sy > k->ylo ? (sy < k->yhi ? sy : k->yhi) : k->ylo;
    o->x = phong__round_fixed(sx);
    o->y = phong__round_fixed(sy);
    o->z = (float)(p[2] * iw * 0.5 + 0.5);
    o->iw = (float)iw;
    o->a = a;
}

static inline void phong__to_screen(const phong_target *t, const double p[4], const float *a,
                                    phong__screen_vertex *o) {
    phong__viewport k = phong__viewport_of(t);
    phong__to_screen_k(&k, p, a, o);
}

/* The largest perspective-divided value (1/w, and a varying times 1/w; the
 * varying alone when affine) a vertex may bring to its triangle's planes.
 * Larger ones would overflow the planes' floats (a gradient is a difference
 * over as little as 1/65536 of a pixel's area, across a guard band of some
 * 50,000 pixels, evaluated as far away) and give NaN pixels from finite
 * input: such a vertex counts as non-finite. */
#define PHONG__PERSPECTIVE_MAX 1e24

static inline int phong__perspective_ok(const phong__screen_vertex *s, int nvary, int affine) {
    double iw = affine ? 1.0 : (double)s->iw; /* > 0 inside the view volume */
    float big = 0.0f;
    int k;
    for (k = 0; k < nvary; k++) { /* (NaN varyings are caught before) */
        float x = fabsf(s->a[k]);
        big = x > big ? x : big;
    }
    return iw <= PHONG__PERSPECTIVE_MAX && (double)big * iw <= PHONG__PERSPECTIVE_MAX;
}

/* The stage for one shading mode, flat or Phong (Gouraud lights these records
 * afterwards); called with a constant mode, so flat's copy makes no normals. */
PHONG__TEMPLATE void phong__vertex_range(const phong__prepared_draw *pp, int first, int last,
                                         const int mode) {
    const phong_mesh *me = pp->mesh;
    phong__vertex_out *vx = pp->vx;
    phong__vertex_screen *vs = pp->vs;
    double m[16]; /* local copies: the stores to vx cannot alias them, so no reloads */
    float mv[16];
    const phong__viewport scr = phong__viewport_of(pp->t); /* once, not per vertex */
    const int affine = (pp->rs.flags & PHONG_AFFINE) != 0;
    int i;
    memcpy(m, pp->mvp, sizeof m);
    memcpy(mv, pp->mv.m, sizeof mv);
    for (i = first; i < last; i++) {
        phong__vertex_out *o = &vx[i];
        phong_vec3 p = me->positions[i], pe, n, col;
        double px = p.x, py = p.y, pz = p.z;
        float fin;
        int ok;
        o->clip[0] = m[0] * px + m[4] * py + m[8] * pz + m[12];
        o->clip[1] = m[1] * px + m[5] * py + m[9] * pz + m[13];
        o->clip[2] = m[2] * px + m[6] * py + m[10] * pz + m[14];
        o->clip[3] = m[3] * px + m[7] * py + m[11] * pz + m[15];
        pe = phong_v3(mv[0] * p.x + mv[4] * p.y + mv[8] * p.z + mv[12],
                      mv[1] * p.x + mv[5] * p.y + mv[9] * p.z + mv[13],
                      mv[2] * p.x + mv[6] * p.y + mv[10] * p.z + mv[14]);
        if (!pp->mv_affine)
            pe = phong_mat4_point(pp->mv, p);
        n = me->normals && mode != PHONG__MODE_FLAT ? phong_mat4_direction(pp->nm, me->normals[i])
                                                    : phong_v3(0.0f, 0.0f, 0.0f);
        col = me->colors ? me->colors[i] : pp->cd;
        /* x - x is 0 for finite x and NaN otherwise, and a NaN survives the sum.
         * A non-finite position shows in clip (Inf * 0 is NaN too); clip beyond
         * FLT_MAX counts as an overflow (the clipper's products rely on it). */
        fin =
            (pe.x - pe.x) + (pe.y - pe.y) + (pe.z - pe.z) + (n.x - n.x) + (n.y - n.y) + (n.z - n.z);
        ok = fin == 0.0f && fabs(o->clip[0]) <= FLT_MAX && fabs(o->clip[1]) <= FLT_MAX &&
             fabs(o->clip[2]) <= FLT_MAX && fabs(o->clip[3]) <= FLT_MAX &&
             (!me->colors || phong__coef3_ok(col));
        if (mode != PHONG__MODE_FLAT)
            n = phong__normalize3(n);
        o->a[0] = pe.x;
        o->a[1] = pe.y;
        o->a[2] = pe.z;
        o->a[3] = n.x;
        o->a[4] = n.y;
        o->a[5] = n.z;
        o->a[6] = col.x;
        o->a[7] = col.y;
        o->a[8] = col.z;
        vs[i].code = ok ? phong__outcode(o->clip) : PHONG__NONFINITE;
        if (vs[i].code == 0) {
            phong__to_screen_k(&scr, o->clip, o->a, &vs[i].s);
            if (mode == PHONG__MODE_PHONG && pp->mode == PHONG__MODE_PHONG &&
                !phong__perspective_ok(&vs[i].s, pp->nvary, affine))
                vs[i].code = PHONG__NONFINITE;
        }
    }
}

/* Gouraud vertices are prepared as Phong's (eye position, unit normal, Cd),
 * then lit by the span kernels' instruction set, a run at a time while the
 * run is in the L1 cache. */
PHONG__FN void phong__vertex_stage(const phong__prepared_draw *pp, int first, int last) {
    int i, end;
    if (pp->mode == PHONG__MODE_FLAT) {
        phong__vertex_range(pp, first, last, PHONG__MODE_FLAT);
        return;
    }
    for (i = first; i < last; i = end) {
        end = last - i > 256 ? i + 256 : last;
        phong__vertex_range(pp, i, end, PHONG__MODE_PHONG);
        if (pp->mode == PHONG__MODE_GOURAUD) {
            int k, affine = (pp->rs.flags & PHONG_AFFINE) != 0;
            pp->light_vertices(&pp->sh, pp->vx[i].a, sizeof(phong__vertex_out) / sizeof(float),
                               &pp->vs[i].code, sizeof(phong__vertex_screen) / sizeof(unsigned),
                               end - i);
            for (k = i; k < end; k++) /* the lit colours are what the planes take */
                if (pp->vs[k].code == 0 && !phong__perspective_ok(&pp->vs[k].s, 3, affine))
                    pp->vs[k].code = PHONG__NONFINITE;
        }
    }
}

/* ---- draw: clipping ------------------------------------------------------------
 * A triangle that is not wholly inside is clipped in the screen plane, in 2D
 * homogeneous coordinates (x, y, w) of its clip-space vertices V0, V1, V2. Its
 * edge lines are L_i = V_j x V_k; an NDC point s = (X, Y, 1) is inside iff
 * sigma L_i.s >= 0 for all i (sigma = sign det[V0 V1 V2]), and its clip-space
 * barycentrics are L_i.s / sum_k L_k.s, so near and far are half-planes too:
 * sigma sum_i (w_i +- z_i) L_i.s >= 0. The visible part is the guard square
 * [-2, 2]^2 (exact corners) cut by these five lines, evaluated at points of
 * size <= 2: full precision whatever the magnitude of the input, and nothing
 * is divided by a w <= 0. Each new vertex is the meet of its two lines; on a
 * triangle edge it depends on that edge alone (the 2x2 minors below are
 * exactly antisymmetric), and a meet of two edges is the original vertex as
 * the fast path projects it, so neighbours stay watertight. */

/* A cut uncertain by more than this many pixels is counted (phong_stats.imprecise). */
#define PHONG__ROUGH_PX 0.5

/* a d - b c to a few ulps (the products' errors recovered with fma), and
 * exactly antisymmetric: swapping the two products, or negating a and b,
 * negates the result bit for bit. The products are fma(., ., 0) so that no
 * compiler contracts them into the subtraction. */
static inline double phong__minor(double a, double d, double b, double c) {
    double p = fma(a, d, 0.0), q = fma(b, c, 0.0);
    return (p - q) + (fma(a, d, -p) - fma(b, c, -q));
}

static inline void phong__cross3(const double a[3], const double b[3], double out[3]) {
    out[0] = phong__minor(a[1], b[2], a[2], b[1]);
    out[1] = phong__minor(a[2], b[0], a[0], b[2]);
    out[2] = phong__minor(a[0], b[1], a[1], b[0]);
}

static inline double phong__dot_s(const double l[3], double x, double y) {
    return l[0] * x + l[1] * y + l[2];
}

/* Lines of the clipper: 0-2 the edges (L_i opposite vertex i), 3 near, 4 far,
 * 5-8 the guard square X >= -2, X <= 2, Y >= -2, Y <= 2. */
#define PHONG__LINES 9

typedef struct phong__clipper {
    const double *v[3];        /* clip positions (x, y, z, w) of the triangle */
    double e[3][3];            /* edge lines L_i, unscaled (barycentrics) */
    double nr[3];              /* near line, unscaled: depth is nr.s / (2 det) */
    double h[PHONG__LINES][3]; /* all lines, inside >= 0, scaled by a power of 2 */
    double det;
    double tol; /* NDC distance beyond which an uncertain cut is counted */
    int rough;  /* a decision or cut of this triangle is uncertain beyond tol */
} phong__clipper;

/* A polygon vertex: NDC position and the lines of its incoming and outgoing edges. */
typedef struct phong__poly_vertex {
    double x, y;
    int in, out;
    int rough; /* a near or far meet placed less precisely than the clipper's tol */
} phong__poly_vertex;

/* Error bound of the clipper's sums, as a fraction of the sum of their
 * terms' sizes, from the double clip coordinates as given: the edge lines
 * are within 2 ulps (phong__minor), w +- z within 1, the three-term sums of
 * products and their evaluation at s add at most 8 more; 2^-49 = 16 ulps
 * covers it. The vertex stage's own rounding is not included. */
#define PHONG__GAMMA 1.7763568394002505e-15 /* 2^-49 */

/* Is the cut by line l, whose value has an error of at most b anywhere in
 * the guard square, uncertain there by more than tol? Not when the line's
 * uncertain band misses the square (every point is decided the same way);
 * otherwise when the band is wider than tol (b / max |l0|, |l1| > tol). */
static inline int phong__cut_rough(const double l[3], double b, double tol) {
    double g = fabs(l[0]) > fabs(l[1]) ? fabs(l[0]) : fabs(l[1]);
    if (l[2] - 2.0 * (fabs(l[0]) + fabs(l[1])) > b || l[2] + 2.0 * (fabs(l[0]) + fabs(l[1])) < -b)
        return 0;
    return !(b <= tol * g);
}

/* Whether the sign of det (which side is inside) or the near and far cuts
 * that `planes` asks for are uncertain beyond c->tol: the bounds of their
 * sums, from the sizes of the terms that produced them. */
PHONG__FN int phong__clipper_rough(const phong__clipper *c, const double far[3], unsigned planes) {
    double bd = 0.0, bn = 0.0;
    int i;
    for (i = 0; i < 3; i++) {
        double u = fabs(c->v[i][3]) + fabs(c->v[i][2]);
        bn += u * (2.0 * fabs(c->e[i][0]) + 2.0 * fabs(c->e[i][1]) + fabs(c->e[i][2]));
        bd += fabs(c->v[0][i < 2 ? i : 3]) * fabs(c->e[0][i]);
    }
    if (!(fabs(c->det) > PHONG__GAMMA * bd)) /* 0 too, unless every term was 0 */
        return bd > 0.0;
    return ((planes & 1u) && phong__cut_rough(c->nr, PHONG__GAMMA * bn, c->tol)) ||
           ((planes & 2u) && phong__cut_rough(far, PHONG__GAMMA * bn, c->tol));
}

/* Scales a line by a power of two so its largest coefficient is about 1
 * (exact, and the same for l and -l). */
PHONG__FN void phong__line_scale(double l[3]) {
    double m = fabs(l[0]) > fabs(l[1]) ? fabs(l[0]) : fabs(l[1]);
    int ex, k;
    m = m > fabs(l[2]) ? m : fabs(l[2]);
    if (m == 0.0)
        return;
    (void)frexp(m, &ex);
    for (k = 0; k < 3; k++)
        l[k] = ldexp(l[k], -ex);
}

/* The lines of one triangle; returns 0 when its plane passes through the eye
 * (det = 0: nothing to draw). Clip coordinates are at most FLT_MAX, so no
 * product here overflows or underflows a double. c->rough tells whether the
 * near and far cuts in `planes`, or det's sign, are uncertain beyond tol. */
PHONG__FN int phong__clipper_init(phong__clipper *c, const double *v0, const double *v1,
                                  const double *v2, unsigned planes, double tol) {
    static const double guard[4][3] = {{1, 0, 2}, {-1, 0, 2}, {0, 1, 2}, {0, -1, 2}};
    double p[3][3], sigma;
    int i, k;
    c->v[0] = v0;
    c->v[1] = v1;
    c->v[2] = v2;
    c->tol = tol;
    for (i = 0; i < 3; i++) {
        p[i][0] = c->v[i][0];
        p[i][1] = c->v[i][1];
        p[i][2] = c->v[i][3];
    }
    for (i = 0; i < 3; i++)
        phong__cross3(p[(i + 1) % 3], p[(i + 2) % 3], c->e[i]);
    c->det = p[0][0] * c->e[0][0] + p[0][1] * c->e[0][1] + p[0][2] * c->e[0][2];
    c->rough = 0;
    if (!(c->det != 0.0)) {
        c->rough = phong__clipper_rough(c, c->e[0], 0u); /* a zero that is only rounding? */
        return 0;
    }
    sigma = c->det > 0.0 ? 1.0 : -1.0;
    for (k = 0; k < 3; k++) {
        c->nr[k] = 0.0;
        c->h[4][k] = 0.0;
        for (i = 0; i < 3; i++) {
            c->nr[k] += (c->v[i][3] + c->v[i][2]) * c->e[i][k];
            c->h[4][k] += (c->v[i][3] - c->v[i][2]) * c->e[i][k];
        }
        for (i = 0; i < 3; i++)
            c->h[i][k] = sigma * c->e[i][k];
        c->h[3][k] = sigma * c->nr[k];
        c->h[4][k] *= sigma;
    }
    c->rough = phong__clipper_rough(c, c->h[4], planes);
    for (i = 0; i < 5; i++)
        phong__line_scale(c->h[i]);
    memcpy(c->h[5], guard, sizeof guard);
    return 1;
}

/* Is the meet of edge a with near (b = 3) or far (4) at NDC o, w = pw,
 * placed less precisely than c->tol? Its x, y, w are u_k V_j - u_j V_k,
 * with errors of at most GAMMA (U_k |V_j| + U_j |V_k|), U = |w| + |z|. */
PHONG__FN int phong__meet_rough(const phong__clipper *c, int a, int b, const phong__poly_vertex *o,
                                double pw) {
    const double *vj = c->v[(a + 1) % 3], *vk = c->v[(a + 2) % 3];
    double uj = fabs(vj[3]) + fabs(vj[2]), uk = fabs(vk[3]) + fabs(vk[2]), e[3];
    int i;
    (void)b;
    for (i = 0; i < 3; i++) {
        int k = i < 2 ? i : 3;
        e[i] = PHONG__GAMMA * (uk * fabs(vj[k]) + uj * fabs(vk[k]));
    }
    if (!(fabs(pw) > e[2]))
        return 1;
    return !((e[0] + fabs(o->x) * e[2]) <= c->tol * (fabs(pw) - e[2]) &&
             (e[1] + fabs(o->y) * e[2]) <= c->tol * (fabs(pw) - e[2]));
}

/* Where lines a and b meet. Two edges meet at their common vertex, an edge
 * meets near or far where that edge's clip-space segment does (a function of
 * the edge's endpoints alone); other pairs by the cross product. *vert is set
 * to the original vertex index, or -1. */
PHONG__FN void phong__meet(const phong__clipper *c, int a, int b, phong__poly_vertex *o,
                           int *vert) {
    double p[3];
    *vert = -1;
    if (a > b) {
        int s = a;
        a = b;
        b = s;
    }
    o->rough = 0;
    if (b < 3 && c->v[3 - a - b][3] > 0.0) {
        const double *v = c->v[3 - a - b];
        *vert = 3 - a - b;
        o->x = v[0] / v[3];
        o->y = v[1] / v[3];
        return;
    }
    if (a < 3 && (b == 3 || b == 4)) { /* P = u_k V_j - u_j V_k, u = w + z (near) or w - z */
        const double *vj = c->v[(a + 1) % 3], *vk = c->v[(a + 2) % 3];
        double uj = b == 3 ? vj[3] + vj[2] : vj[3] - vj[2];
        double uk = b == 3 ? vk[3] + vk[2] : vk[3] - vk[2];
        p[0] = phong__minor(uk, vj[0], uj, vk[0]);
        p[1] = phong__minor(uk, vj[1], uj, vk[1]);
        p[2] = phong__minor(uk, vj[3], uj, vk[3]);
    } else {
        phong__cross3(c->h[a], c->h[b], p);
    }
    if (p[2] != 0.0) {
        o->x = p[0] / p[2];
        o->y = p[1] / p[2];
    } /* else parallel but for rounding: keep the position the caller set */
    o->rough = a < 3 && (b == 3 || b == 4) && phong__meet_rough(c, a, b, o, p[2]);
}

/* Clips the guard square by lines 0-4 (near and far only when `planes` has
 * them). Returns the vertex count; vert[i] is the original vertex or -1. */
PHONG__FN int phong__clip_poly(const phong__clipper *c, unsigned planes, phong__poly_vertex *poly,
                               int *vert) {
    static const double sq[4][2] = {{-2, -2}, {2, -2}, {2, 2}, {-2, 2}};
    static const int sq_in[4] = {5, 7, 6, 8}, sq_out[4] = {7, 6, 8, 5};
    phong__poly_vertex tmp[12];
    int tv[12], n = 4, i, line;
    for (i = 0; i < 4; i++) {
        poly[i].x = sq[i][0];
        poly[i].y = sq[i][1];
        poly[i].in = sq_in[i];
        poly[i].out = sq_out[i];
        poly[i].rough = 0;
        vert[i] = -1;
    }
    for (line = 0; line < 5 && n > 0; line++) {
        int m = 0;
        if (line >= 3 && !(planes & (1u << (line - 3))))
            continue;
        for (i = 0; i < n; i++) {
            const phong__poly_vertex *a = &poly[i], *b = &poly[(i + 1) % n];
            double da =
                a->in == line || a->out == line ? 0.0 : phong__dot_s(c->h[line], a->x, a->y);
            double db =
                b->in == line || b->out == line ? 0.0 : phong__dot_s(c->h[line], b->x, b->y);
            int ain = da >= 0.0, bin = db >= 0.0;
            if (ain && m < 12) {
                tv[m] = vert[i];
                tmp[m++] = *a;
            }
            if (ain != bin && m < 12) {
                tmp[m] = *a; /* the fallback position if the lines are parallel */
                tmp[m].in = ain ? a->out : line;
                tmp[m].out = ain ? line : a->out;
                phong__meet(c, a->out, line, &tmp[m], &tv[m]);
                m++;
            }
        }
        n = m > 9 ? 9 : m; /* a convex polygon gains one vertex a line: 4 + 5 */
        memcpy(poly, tmp, (size_t)n * sizeof *poly);
        memcpy(vert, tv, (size_t)n * sizeof *vert);
    }
    return n;
}

/* Screen position and attributes of a new polygon vertex at NDC (x, y):
 * barycentrics beta_i = L_i.s / sum L_k.s, 1/w = sum L_k.s / det and depth
 * (z / w + 1) / 2 = nr.s / (2 det). `va` are the triangle's varyings; the
 * new ones go to `a`. Rounding can leave the point a hair outside, where
 * sum L_k.s has the wrong sign: the barycentrics are then clamped to >= 0
 * and renormalised, so everything stays finite. */
PHONG__FN void phong__clip_vertex(const phong_target *t, const phong__clipper *c, double x,
                                  double y, const float *const va[3], int nvary, float *a,
                                  phong__screen_vertex *o) {
    double l[3], sum = 0.0, beta[3], iw, sx, sy;
    double xlo = -0.5 * t->width - 2.0, xhi = 1.5 * t->width + 2.0;
    double ylo = -0.5 * t->height - 2.0, yhi = 1.5 * t->height + 2.0;
    int i, k;
    for (i = 0; i < 3; i++) {
        l[i] = phong__dot_s(c->e[i], x, y);
        sum += l[i];
    }
    iw = sum / c->det;
    if (!(iw > 0.0)) { /* precision ran out at the triangle's horizon */
        sum = 0.0;
        for (i = 0; i < 3; i++) {
            l[i] = c->det > 0.0 ? (l[i] > 0.0 ? l[i] : 0.0) : (l[i] < 0.0 ? l[i] : 0.0);
            sum += l[i];
        }
        iw = 0.0;
    }
    for (i = 0; i < 3; i++)
        beta[i] = sum != 0.0 ? l[i] / sum : 1.0 / 3.0;
    for (k = 0; k < nvary; k++)
        a[k] = (float)(beta[0] * va[0][k] + beta[1] * va[1][k] + beta[2] * va[2][k]);
    sx = (x * 0.5 + 0.5) * t->width;
    sy = (0.5 - y * 0.5) * t->height;
    sx = sx > xlo ? (sx < xhi ? sx : xhi) : xlo;
    sy = sy > ylo ? (sy < yhi ? sy : yhi) : ylo;
    o->x = phong__round_fixed(sx);
    o->y = phong__round_fixed(sy);
    o->z = (float)(phong__dot_s(c->nr, x, y) / (2.0 * c->det));
    o->iw = (float)iw;
    o->a = a;
}

/* Clips one triangle (clip positions and varyings of its vertices, `planes`
 * the near/far bits needed) to at most 9 screen vertices in cs, new varyings in av. Returns the
 * count, or -1 when the triangle's plane passes through the eye. *rough is
 * set when a cut of it is uncertain by more than PHONG__ROUGH_PX pixels. */
PHONG__FN int phong__clip_tri(const phong_target *t, const double *const clip[3],
                              const float *const va[3], unsigned planes, int nvary,
                              phong__screen_vertex *cs, float (*av)[PHONG__MAX_VARY], int *rough) {
    phong__clipper c;
    phong__poly_vertex poly[12];
    int vert[12], n, i, size = t->width > t->height ? t->width : t->height;
    if (!phong__clipper_init(&c, clip[0], clip[1], clip[2], planes, 2.0 * PHONG__ROUGH_PX / size)) {
        *rough = c.rough;
        return -1;
    }
    n = phong__clip_poly(&c, planes, poly, vert);
    *rough = c.rough;
    for (i = 0; i < n; i++) {
        *rough |= poly[i].rough;
        if (vert[i] >= 0)
            phong__to_screen(t, clip[vert[i]], va[vert[i]], &cs[i]);
        else
            phong__clip_vertex(t, &c, poly[i].x, poly[i].y, va, nvary, av[i], &cs[i]);
    }
    return n;
}

/* ---- draw: triangle setup ---------------------------------------------------------
 * Per triangle: the outcodes choose between the cached screen vertices and
 * clipping; then culling and degenerate rejection for each piece of the
 * (clipped) polygon, a fan from its first vertex. What comes out depends on
 * that triangle alone, so setup can run on any range, any number of times. */

/* First row whose centre is at or below fixed-point y. */
static inline int phong__first_row(int64_t y) {
    int64_t q = y - PHONG__SUB / 2; /* ceil(q / SUB) */
    return (int)(q >= 0 ? (q + PHONG__SUB - 1) / PHONG__SUB : -((-q) / PHONG__SUB));
}

static inline int phong__clampi(int64_t v, int lo, int hi) {
    return v < lo ? lo : v > hi ? hi : (int)v;
}

/* Twice the signed area in 1/256 units; y points down, so counter-clockwise
 * (front facing) triangles have negative area here. */
static inline int64_t phong__area(const phong__screen_vertex *v0, const phong__screen_vertex *v1,
                                  const phong__screen_vertex *v2) {
    return (int64_t)(v1->x - v0->x) * (v2->y - v0->y) - (int64_t)(v2->x - v0->x) * (v1->y - v0->y);
}

/* The triangle's edge vectors, 1 / its area and the reference pixel's
 * centre from vertex 0, for the plane of each attribute. */
typedef struct phong__plane_in {
    double e1x, e1y, e2x, e2y, inv, rx, ry;
} phong__plane_in;

/* The plane of values v0, v1, v2 at the vertices: its value at the
 * reference pixel's centre and its x and y gradients. */
static inline void phong__plane(const phong__plane_in *g, double v0, double v1, double v2,
                                float *out0, float *outx, float *outy) {
    double d1 = v1 - v0, d2 = v2 - v0;
    double gx = (d1 * g->e2y - d2 * g->e1y) * g->inv, gy = (d2 * g->e1x - d1 * g->e2x) * g->inv;
    *out0 = (float)(v0 + gx * g->rx + gy * g->ry);
    *outx = (float)gx;
    *outy = (float)gy;
}

/* Plane equations from the snapped vertices, so covered centres never extrapolate. */
static inline void phong__setup_planes(const phong__ctx *c, const phong__screen_vertex *v[3],
                                       int64_t area, int nvary, phong__tri *tr) {
    double sx[3], sy[3];
    phong__plane_in pg;
    int i, k;
    for (i = 0; i < 3; i++) {
        sx[i] = (double)v[i]->x / PHONG__SUB;
        sy[i] = (double)v[i]->y / PHONG__SUB;
    }
    pg.e1x = sx[1] - sx[0];
    pg.e1y = sy[1] - sy[0];
    pg.e2x = sx[2] - sx[0];
    pg.e2y = sy[2] - sy[0];
    pg.inv = 1.0 / ((double)area / ((double)PHONG__SUB * PHONG__SUB));
    /* reference pixel: the one holding vertex 0 (floor of a fixed-point value) */
    tr->ix = (int)((v[0]->x - (v[0]->x < 0 ? PHONG__SUB - 1 : 0)) / PHONG__SUB);
    tr->iy = (int)((v[0]->y - (v[0]->y < 0 ? PHONG__SUB - 1 : 0)) / PHONG__SUB);
    pg.rx = ((double)tr->ix * PHONG__SUB + PHONG__SUB / 2 - v[0]->x) / PHONG__SUB;
    pg.ry = ((double)tr->iy * PHONG__SUB + PHONG__SUB / 2 - v[0]->y) / PHONG__SUB;
    phong__plane(&pg, v[0]->z, v[1]->z, v[2]->z, &tr->z0, &tr->dzdx, &tr->dzdy);
    if (nvary == 0) {
        tr->w0 = tr->wmin = tr->wmax = 1.0f;
        tr->dwdx = tr->dwdy = 0.0f;
    } else if (c->affine) {
        tr->w0 = tr->wmin = tr->wmax = 1.0f;
        tr->dwdx = tr->dwdy = 0.0f;
        for (k = 0; k < nvary; k++)
            phong__plane(&pg, v[0]->a[k], v[1]->a[k], v[2]->a[k], &tr->a0[k], &tr->dadx[k],
                         &tr->dady[k]);
    } else {
        float w0 = v[0]->iw, w1 = v[1]->iw, w2 = v[2]->iw;
        phong__plane(&pg, w0, w1, w2, &tr->w0, &tr->dwdx, &tr->dwdy);
        tr->wmin = phong__minf(w0, phong__minf(w1, w2));
        tr->wmax = phong__maxf(w0, phong__maxf(w1, w2));
        for (k = 0; k < nvary; k++)
            phong__plane(&pg, (double)v[0]->a[k] * w0, (double)v[1]->a[k] * w1,
                         (double)v[2]->a[k] * w2, &tr->a0[k], &tr->dadx[k], &tr->dady[k]);
    }
    /* a back face lit two-sided: the normal's planes negated, which gives the
     * negated normal at every pixel exactly (a Gouraud vertex's colour, nvary 3,
     * has no normal to flip) */
    for (k = 3; tr->nsign < 0.0f && k < 6 && k < nvary; k++) {
        tr->a0[k] = -tr->a0[k];
        tr->dadx[k] = -tr->dadx[k];
        tr->dady[k] = -tr->dady[k];
    }
}

/* The sign of a triangle's normal: two-sided lighting is per facet, as
 * OpenGL: clockwise on screen (area > 0) is seen from behind, lit with -n. */
static inline float phong__nsign(const phong__shader *sh, int64_t area) {
    return sh->two_sided && area > 0 ? -1.0f : 1.0f;
}

/* A flat triangle's colour, as the rgb and rgba8 buffers take it. */
static inline void phong__flat_set(const float *rgb, const phong_target *t, phong__tri *out) {
    out->flat = phong_v3(rgb[0], rgb[1], rgb[2]);
    phong__to8_pixel(out->flat8, rgb[0], rgb[1], rgb[2], t->srgb, 255);
}

/* The flat colour of a facet, lit when its triangle is drawn (a clipped
 * one, which waits in no queue): the kernels' facet lighting of one facet,
 * so its bits are those of the queued facets. */
static inline void phong__flat_color(const phong__ctx *c, const phong__vertex_out *a,
                                     const phong__vertex_out *b, const phong__vertex_out *v,
                                     phong__tri *out) {
    const float *fa[3];
    float rgb[3];
    fa[0] = a->a;
    fa[1] = b->a;
    fa[2] = v->a;
    c->light_facets(c->sh, fa, &out->nsign, rgb, 1);
    phong__flat_set(rgb, c->t, out);
}

#define PHONG__T_DRAWN      0
#define PHONG__T_NONFINITE  1
#define PHONG__T_OUTSIDE    2
#define PHONG__T_CULLED     3
#define PHONG__T_DEGENERATE 4

typedef struct phong__poly {
    const phong__vertex_out *facet[3]; /* the mesh triangle's vertices (flat colour) */
    const phong__screen_vertex *v[9];  /* the screen polygon */
    int64_t area[7]; /* doubled area of piece (v0, v[k+1], v[k+2]); 0: not drawn */
    int n;
    int imprecise;              /* clipped where double precision ran out (see phong__clip_tri) */
    int cut;                    /* v[] points into cs, not at the mesh's screen vertices */
    phong__screen_vertex cs[9]; /* clipping's screen vertices and the varyings of the new ones */
    float av[9][PHONG__MAX_VARY];
} phong__poly;

static inline int phong__culled(const phong_render *rs, int64_t area) {
    return (rs->cull == PHONG_CULL_BACK && area > 0) || (rs->cull == PHONG_CULL_FRONT && area < 0);
}

/* A triangle with some vertex outside the view volume: clip, then snap. */
PHONG__FN int phong__setup_clipped(const phong__prepared_draw *p, unsigned any, phong__poly *o) {
    const double *cp[3];
    const float *va[3];
    int k, nv, drawn = 0, culled = 0;
    for (k = 0; k < 3; k++) {
        cp[k] = o->facet[k]->clip;
        va[k] = o->facet[k]->a;
    }
    nv = phong__clip_tri(p->t, cp, va, any & 3u, PHONG__MAX_VARY, o->cs, o->av, &o->imprecise);
    if (nv < 0) /* the triangle's plane passes through the eye */
        return PHONG__T_DEGENERATE;
    if (nv < 3)
        return PHONG__T_OUTSIDE;
    o->n = nv;
    for (k = 0; k < nv; k++) {
        o->v[k] = &o->cs[k];
        if (!phong__perspective_ok(&o->cs[k], p->nvary, (p->rs.flags & PHONG_AFFINE) != 0))
            return PHONG__T_NONFINITE;
    }
    for (k = 0; k + 2 < nv; k++) {
        int64_t area = phong__area(o->v[0], o->v[k + 1], o->v[k + 2]);
        if (area != 0 && phong__culled(&p->rs, area)) {
            culled = 1;
            area = 0;
        }
        drawn |= area != 0;
        o->area[k] = area;
    }
    return drawn ? PHONG__T_DRAWN : culled ? PHONG__T_CULLED : PHONG__T_DEGENERATE;
}

/* Triangle i: its fate (PHONG__T_*), and when drawn, the polygon in *o.
 * The common case first (every vertex inside, screen positions cached):
 * culled and degenerate triangles store nothing but o->imprecise. */
static inline int phong__triangle_setup(const phong__prepared_draw *p, int i, phong__poly *o) {
    const unsigned *q = p->mesh->indices + 3 * (size_t)i;
    const phong__vertex_screen *s0 = &p->vs[q[0]], *s1 = &p->vs[q[1]], *s2 = &p->vs[q[2]];
    unsigned any = s0->code | s1->code | s2->code;
    o->imprecise = 0;
    o->cut = any != 0;
    if (any == 0) {
        int64_t area = phong__area(&s0->s, &s1->s, &s2->s);
        if (area == 0)
            return PHONG__T_DEGENERATE;
        if (phong__culled(&p->rs, area))
            return PHONG__T_CULLED;
        o->v[0] = &s0->s;
        o->v[1] = &s1->s;
        o->v[2] = &s2->s;
        o->area[0] = area;
        o->n = 3;
    }
    o->facet[0] = &p->vx[q[0]];
    o->facet[1] = &p->vx[q[1]];
    o->facet[2] = &p->vx[q[2]];
    if (any == 0)
        return PHONG__T_DRAWN;
    if (any & PHONG__NONFINITE)
        return PHONG__T_NONFINITE;
    if (s0->code & s1->code & s2->code)
        return PHONG__T_OUTSIDE;
    return phong__setup_clipped(p, any, o);
}

static inline void phong__count_fate(phong_stats *st, int fate, int imprecise) {
    st->imprecise += imprecise != 0;
    if (fate == PHONG__T_DRAWN) /* the others are one counter each */
        return;
    if (fate == PHONG__T_CULLED)
        st->culled++;
    else if (fate == PHONG__T_DEGENERATE)
        st->degenerate++;
    else if (fate == PHONG__T_OUTSIDE)
        st->clipped++;
    else
        st->non_finite++;
}

/* The pixels whose centres the polygon's bounding box, grown by lo below and
 * hi above (in 1/256 pixel), holds within the scissor: [b[0], b[2]) x
 * [b[1], b[3]); 0 when there are none. The span ends of phong__raster never
 * leave the box of lo = hi = 0. */
/* The pixels of phong__poly_box for the fixed-point box [x0, x1] x [y0, y1]. */
static inline int phong__box_pixels(int64_t x0, int64_t y0, int64_t x1, int64_t y1,
                                    const phong_render *rs, int64_t lo, int64_t hi, int b[4]) {
    b[0] = phong__clampi(phong__first_row(x0 - lo), rs->x0, rs->x1);
    b[1] = phong__clampi(phong__first_row(y0 - lo), rs->y0, rs->y1);
    b[2] = phong__clampi(phong__first_row(x1 + hi), rs->x0, rs->x1);
    b[3] = phong__clampi(phong__first_row(y1 + hi), rs->y0, rs->y1);
    return b[0] < b[2] && b[1] < b[3];
}

static inline int phong__poly_box(const phong__poly *o, const phong_render *rs, int64_t lo,
                                  int64_t hi, int b[4]) {
    int64_t x0 = o->v[0]->x, x1 = x0, y0 = o->v[0]->y, y1 = y0;
    int k;
    for (k = 1; k < o->n; k++) {
        x0 = o->v[k]->x < x0 ? o->v[k]->x : x0;
        x1 = o->v[k]->x > x1 ? o->v[k]->x : x1;
        y0 = o->v[k]->y < y0 ? o->v[k]->y : y0;
        y1 = o->v[k]->y > y1 ? o->v[k]->y : y1;
    }
    return phong__box_pixels(x0, y0, x1, y1, rs, lo, hi, b);
}

/* ---- draw: scanline rasterization --------------------------------------------
 * Vertices are in 1/256-pixel fixed point. A pixel (x, y) is covered when its
 * centre is inside; a centre on an edge belongs to the triangle whose interior
 * lies to its right or below (top-left rule). Each edge gives, for row y, the
 * first pixel whose centre is not left of it: ceil(x_edge - 1/2), computed
 * exactly with 64-bit integers and stepped with quotient and remainder, so the
 * two triangles of a shared edge agree on every row: watertight, no overlap. */

typedef struct phong__edge {
    int64_t q, r;   /* current pixel and remainder: A = q B + r, r in (-B, 0] */
    int64_t sq, sr; /* per-row step of A, as sq B + sr, sr in [0, B) */
    int64_t b;
} phong__edge;

/* floor(a / b) and the remainder, b > 0, |a| < 2^53. a and b are exact in
 * double and every integer up to 2^53 too, so the rounded quotient f, a
 * monotone function of a / b, lies between F = floor(a / b) and F + 1; its
 * truncation then is F or F + 1 (for f < 0 it rounds up, but never past
 * F + 1), and one integer step corrects it. This is several times cheaper
 * than a 64-bit integer division, and truncation needs no libm call. */
static inline void phong__floordiv(int64_t a, int64_t b, int64_t *q, int64_t *r) {
    int64_t qq = (int64_t)((double)a / (double)b), rr = a - qq * b;
    if (rr < 0) { /* qq was F + 1 */
        qq -= 1;
        rr += b;
    }
    *q = qq;
    *r = rr;
}

/* Edge from (xa, ya) to (xb, yb), ya < yb, positioned at row y, to be
 * walked for `rows` rows (the step is only worked out when there are two). */
static inline void phong__edge_init(phong__edge *e, int64_t xa, int64_t ya, int64_t xb, int64_t yb,
                                    int y, int rows) {
    int64_t dx = xb - xa, dy = yb - ya, yc = (int64_t)y * PHONG__SUB + PHONG__SUB / 2;
    int64_t a = (xa - PHONG__SUB / 2) * dy + (yc - ya) * dx;
    e->b = (int64_t)PHONG__SUB * dy;
    phong__floordiv(a, e->b, &e->q, &e->r);
    if (e->r != 0) { /* ceil */
        e->q += 1;
        e->r -= e->b;
    }
    if (rows > 1)
        phong__floordiv((int64_t)PHONG__SUB * dx, e->b, &e->sq, &e->sr);
    else
        e->sq = e->sr = 0;
}

static inline void phong__edge_step(phong__edge *e) {
    e->q += e->sq;
    e->r += e->sr;
    if (e->r > 0) {
        e->q += 1;
        e->r -= e->b;
    }
}

#define PHONG__ROWS 32 /* rows whose span ends are worked out together */

/* The first pixel right of the left and of the right edge on n rows from
 * their current one, into x[2 i] and x[2 i + 1]; the edges are left at the
 * row after. No call in the loop: both edges stay in registers. */
static inline void phong__edge_run(phong__edge *left, phong__edge *right, int n, int *x) {
    int64_t lq = left->q, lr = left->r, lsq = left->sq, lsr = left->sr, lb = left->b;
    int64_t rq = right->q, rr = right->r, rsq = right->sq, rsr = right->sr, rb = right->b;
    int i;
    for (i = 0; i < n; i++) {
        int64_t lc, rc;
        x[2 * i] = (int)lq; /* inside the guard band: |q| < 2^16 */
        x[2 * i + 1] = (int)rq;
        /* the carries without a branch: they follow the slope's fraction,
         * which no predictor guesses */
        lr += lsr;
        lc = lr > 0;
        lq += lsq + lc;
        lr = lc ? lr - lb : lr;
        rr += rsr;
        rc = rr > 0;
        rq += rsq + rc;
        rr = rc ? rr - rb : rr;
    }
    left->q = lq;
    left->r = lr;
    right->q = rq;
    right->r = rr;
}

/* The edges of a triangle sorted by y (top, mid, bot): the long edge top ->
 * bot and the short ones top -> mid and mid -> bot, each positioned at the
 * first row it bounds (with samples, at the first row of the triangle).
 *
 * Samples are offsets of the same edges: a sample at (dx, dy) from its
 * pixel centre is covered exactly when the triangle moved by (-dx, -dy)
 * covers the centre, and offsets are multiples of 1/16 pixel, so the move is
 * exact in 1/256-pixel units. Moved, an edge (DX, DY) has the numerator A +
 * c_k of phong__edge_init, c_k = dy DX - dx DY; with c_k = C_k B + R_k, R_k
 * in [0, B), and A = q B + r, r in (-B, 0], sample k's first pixel is q +
 * C_k + (r + R_k > 0): one walk for every sample count, exact, the top-left
 * rule and watertightness per sample (llvmpipe's triangle template does the
 * same with constant sample offsets of its edge values). */
typedef struct phong__sample_walk {
    /* sample k: its rows [ys_k, ye_k), split at ym_k, and its offsets C_k,
     * R_k on the long edge and the short ones (edge 0, 1, 2) */
    int ys_k[PHONG_MAX_SAMPLES], ym_k[PHONG_MAX_SAMPLES], ye_k[PHONG_MAX_SAMPLES];
    int64_t oc[3][PHONG_MAX_SAMPLES], orr[3][PHONG_MAX_SAMPLES];
} phong__sample_walk;

typedef struct phong__walk {
    phong__edge long_edge, short_edge[2];
    int ys, ym, ye; /* rows [ys, ye) in the scissor; one sample: [ys, ym) take short_edge[0] */
    int short_left; /* 1: the short edges are the left ones */
    phong__sample_walk *ws; /* with samples, theirs (else NULL) */
} phong__walk;

/* The vertices top to bottom. By y alone: of two vertices on one row, either
 * may come first (their edge walks no row, and the other two edges are the
 * same, for every sample). */
PHONG__TEMPLATE void phong__walk_sort(const phong__screen_vertex *v[3],
                                      const phong__screen_vertex **top,
                                      const phong__screen_vertex **mid,
                                      const phong__screen_vertex **bot) {
    const phong__screen_vertex *a = v[0], *b = v[1], *e = v[2], *sw;
    if (b->y < a->y)
        sw = a, a = b, b = sw;
    if (e->y < b->y) {
        sw = b, b = e, e = sw;
        if (b->y < a->y)
            sw = a, a = b, b = sw;
    }
    *top = a;
    *mid = b;
    *bot = e;
}

/* Each sample's rows (the first rows of its moved vertices; pat NULL: the
 * pixel centre alone) and the rows some sample has, inside the scissor rows
 * [y0, y1), into ys, ye. Returns whether there are any. */
PHONG__TEMPLATE int phong__walk_rows_of(phong__walk *w, const phong__screen_vertex *top,
                                        const phong__screen_vertex *mid,
                                        const phong__screen_vertex *bot, const signed char *pat,
                                        int y0, int y1, const int S) {
    phong__sample_walk *ws = w->ws;
    int k, lo = y1, hi = y0;
    if (S == 1) {
        lo = phong__first_row(top->y);
        hi = phong__first_row(bot->y);
        w->ym = phong__first_row(mid->y);
    }
    for (k = 0; S > 1 && k < S; k++) {
        const int64_t dy = 16 * (int64_t)pat[2 * k + 1];
        ws->ys_k[k] = phong__first_row((int64_t)top->y - dy);
        ws->ym_k[k] = phong__first_row((int64_t)mid->y - dy);
        ws->ye_k[k] = phong__first_row((int64_t)bot->y - dy);
        lo = ws->ys_k[k] < lo ? ws->ys_k[k] : lo;
        hi = ws->ye_k[k] > hi ? ws->ye_k[k] : hi;
    }
    w->ys = lo > y0 ? lo : y0;
    w->ye = hi < y1 ? hi : y1;
    return w->ys < w->ye;
}

/* Edge a -> b at row y for `rows` rows, and each sample's C_k, R_k on it.
 * An edge within one row (a->y == b->y) walks no row of any sample: zeroed. */
PHONG__TEMPLATE void phong__walk_edge(phong__walk *w, int j, phong__edge *e,
                                      const phong__screen_vertex *a, const phong__screen_vertex *b,
                                      const signed char *pat, int y, int rows, const int S) {
    const int64_t ex = (int64_t)b->x - a->x, ey = (int64_t)b->y - a->y;
    int k;
    if (S == 1) { /* one sample walks an edge only when it has rows */
        phong__edge_init(e, a->x, a->y, b->x, b->y, y, rows);
        return;
    }
    if (ey <= 0) {
        memset(e, 0, sizeof *e);
        for (k = 0; k < S; k++)
            w->ws->oc[j][k] = w->ws->orr[j][k] = 0;
        return;
    }
    phong__edge_init(e, a->x, a->y, b->x, b->y, y, rows);
    for (k = 0; k < S; k++) {
        const int64_t dx = 16 * (int64_t)pat[2 * k], dy = 16 * (int64_t)pat[2 * k + 1];
        phong__floordiv(dy * ex - dx * ey, e->b, &w->ws->oc[j][k], &w->ws->orr[j][k]);
    }
}

PHONG__TEMPLATE void phong__walk_init(phong__walk *w, const phong__screen_vertex *top,
                                      const phong__screen_vertex *mid,
                                      const phong__screen_vertex *bot, const signed char *pat,
                                      const int S) {
    /* is the middle vertex left of the long edge (top -> bottom)? */
    int64_t side = (int64_t)(bot->x - top->x) * (mid->y - top->y) -
                   (int64_t)(mid->x - top->x) * (bot->y - top->y);
    /* one sample: the short edges from their first row; samples switch from
     * one to the other on rows of their own, so theirs start at ys */
    int ya = S > 1 ? w->ys : w->ym > w->ys ? w->ym : w->ys;
    int yb = S > 1 ? w->ye : w->ym < w->ye ? w->ym : w->ye;
    w->short_left = side > 0;
    phong__walk_edge(w, 0, &w->long_edge, top, bot, pat, w->ys, w->ye - w->ys, S);
    memset(w->short_edge, 0, sizeof w->short_edge); /* an empty part's edge is never walked */
    if (w->ys < yb)
        phong__walk_edge(w, 1, &w->short_edge[0], top, mid, pat, w->ys, yb - w->ys, S);
    if (ya < w->ye)
        phong__walk_edge(w, 2, &w->short_edge[1], mid, bot, pat, ya, w->ye - ya, S);
}

/* The span ends of rows [y, y + n), n <= PHONG__ROWS: row y + i covers
 * [x[2 i], x[2 i + 1]) before the scissor. One sample. */
static inline void phong__walk_rows(phong__walk *w, int y, int n, int *x) {
    int k = w->ym - y; /* rows above the middle vertex */
    k = k < 0 ? 0 : k > n ? n : k;
    if (k > 0)
        phong__edge_run(w->short_left ? &w->short_edge[0] : &w->long_edge,
                        w->short_left ? &w->long_edge : &w->short_edge[0], k, x);
    if (k < n)
        phong__edge_run(w->short_left ? &w->short_edge[1] : &w->long_edge,
                        w->short_left ? &w->long_edge : &w->short_edge[1], n - k, x + 2 * k);
}


/* Sample k's first pixel on edge j at its current row. */
static inline int64_t phong__walk_x(const phong__walk *w, const phong__edge *e, int j, int k) {
    return e->q + w->ws->oc[j][k] + (e->r + w->ws->orr[j][k] > 0);
}

/* Each sample's spans on rows [y, y + n) into s[0 .. n), the edges left at
 * the row after. */
static inline void phong__walk_samples(phong__walk *w, const phong__ctx *c, int y, int n,
                                       phong__sample_row *s, const int S) {
    int i, k, l;
    for (i = 0; i < n; i++, y++) {
        int h0 = c->x1, h1 = c->x0, in0 = c->x0, in1 = c->x1;
        for (k = 0; k < S; k++) {
            const int j = y < w->ws->ym_k[k] ? 1 : 2; /* the short edge of the sample's row */
            const phong__edge *e = j == 1 ? &w->short_edge[0] : &w->short_edge[1];
            int xa = c->x0, xb = c->x0;
            if (y >= w->ws->ys_k[k] && y < w->ws->ye_k[k]) {
                xa = phong__clampi(w->short_left ? phong__walk_x(w, e, j, k)
                                                 : phong__walk_x(w, &w->long_edge, 0, k),
                                   c->x0, c->x1);
                xb = phong__clampi(w->short_left ? phong__walk_x(w, &w->long_edge, 0, k)
                                                 : phong__walk_x(w, e, j, k),
                                   c->x0, c->x1);
            }
            for (l = k; l < PHONG_MAX_SAMPLES; l += S) { /* lane l: sample l % S */
                s[i].xa[l] = xa;
                s[i].xb[l] = xb;
            }
            in0 = xa > in0 ? xa : in0;
            in1 = xb < in1 ? xb : in1;
            if (xa < xb) {
                h0 = xa < h0 ? xa : h0;
                h1 = xb > h1 ? xb : h1;
            }
        }
        s[i].h0 = h0;
        s[i].h1 = h1;
        s[i].in0 = in0;
        s[i].in1 = in1;
        phong__edge_step(&w->long_edge);
        phong__edge_step(&w->short_edge[0]);
        phong__edge_step(&w->short_edge[1]);
    }
}

/* ---- draw: multisampling ------------------------------------------------------------
 * The walk gives each row's sample spans (phong__walk_samples); here each
 * row's samples are depth tested on the vector layer (phong__sample_tests,
 * at the kernels' width), the span kernel shades the pixels some sample
 * passed once, at their centres, in place (rgb and rgba8, no depth), and
 * then a pixel all of whose samples passed is stored as a one-sample pixel
 * is (state 2: its colour in rgb and rgba8); the passing samples of the
 * others take that colour once their triangle is shaded, and those pixels
 * are resolved then, a vector of pixels at a time (phong__resolve_list),
 * while their samples are in cache. A target of one sample never comes
 * here. */

#define PHONG__MS_REACH 128 /* farthest sample from its centre, 8/16 pixel, in 1/256 */

/* Pixel i, some but not all of whose samples (mk) passed, queued for its
 * triangle's colour: where the pixel's colour and alpha stood for every
 * sample (states 0 and 2) they are kept for the others, which take them
 * when the triangle settles (its samples' memory, asked for before the
 * tests, has arrived by then). State 1 till then. */
PHONG__FN void phong__ms_part(phong__ms_row *R, size_t i, unsigned mk) {
    phong__frags *F = R->frags;
    const int j = F->np++;
    F->part[j] = (int32_t)i;
    F->part_mask[j] = mk;
    if (R->state[i] == 0 || R->state[i] == 2) {
        F->part_mask[j] |= PHONG__PART_ALIKE;
        memcpy(F->part_rgb + 3 * j, R->rgb + 3 * i, 3 * sizeof(float));
        F->part_alpha[j] = R->rgba8 ? R->rgba8[4 * i + 3] : 255;
    }
    R->state[i] = 1;
}

/* A multisampled triangle once it reaches a sample: what its tests read,
 * and the target as the span kernel sees it (rgb and rgba8, no depth: the
 * samples have theirs). */
#define PHONG__MS_ROWS 8 /* rows whose sample spans are worked out together */
typedef struct phong__ms_triangle {
    phong__sample_walk ws;
    phong__sample_row rows[PHONG__MS_ROWS];
    phong__ms_row R;
    phong_target view;
    phong__ctx vc;
} phong__ms_triangle;

static inline void phong__ms_begin(const phong__ctx *c, const phong__tri *tr,
                                   const signed char *pat, phong__ms_triangle *m, const int S) {
    phong_target *t = c->t;
    phong__ms_row *R = &m->R;
    int l;
    R->n = S;
    for (l = 0; l < PHONG_MAX_SAMPLES; l++) { /* lane l: sample l % S of pixel l / S */
        R->pj[l] = l / S;
        R->po[l] = (float)(l / S) + (float)pat[2 * (l % S)] / 16.0f; /* exact */
        R->oy[l] = (float)pat[2 * (l % S) + 1] / 16.0f;
    }
    R->dzdx = tr->dzdx;
    R->z0 = tr->z0;
    R->dzdy = tr->dzdy;
    R->sd = t->sample_depth;
    R->depth = t->depth;
    R->rgb = t->rgb;
    R->state = t->sample_state;
    R->rgba8 = t->rgba8;
    R->frags = c->frags;
    R->test = R->sd && c->depth_test;
    R->write = R->sd && c->depth_write;
    memset(&m->view, 0, sizeof m->view);
    m->view.width = t->width;
    m->view.height = t->height;
    m->view.rgb = t->rgb;
    m->view.rgba8 = t->rgba8;
    m->view.srgb = t->srgb;
    m->vc = *c;
    m->vc.t = &m->view;
}

/* Asks for the sample colours and alphas of pixels [a, b) of a row, for writing: the
 * pixels not in every sample's span, which are mostly partly covered, so
 * their colours (a cache line or three each, rarely touched) are wanted
 * after the depth tests and the kernel; the misses overlap that work. */
static inline void phong__ms_prefetch(const phong_target *t, size_t row, int a, int b, size_t ns) {
#if defined(__GNUC__) || defined(__clang__)
    int x;
    for (x = a; x < b; x++) {
        const size_t i = row + (size_t)x;
        const char *p = (const char *)(t->sample_rgb + 3 * i * ns);
        size_t o;
        for (o = 0; o < 12 * ns; o += 64) /* each line of the pixel's, the last one too */
            __builtin_prefetch(p + o, 1);
        __builtin_prefetch(p + 12 * ns - 1, 1);
        if (t->sample_alpha)
            __builtin_prefetch(t->sample_alpha + i * ns, 1);
    }
#else
    (void)t, (void)row, (void)a, (void)b, (void)ns;
#endif
}

/* The colour of the waiting partly covered pixels (shaded first: the
 * kernel's fragments are flushed) into the samples that passed, the others
 * filled where they were alike, and the pixels resolved while their samples
 * are in cache (at the end of the draw, read again, they were not: 4
 * samples, Phong seg 64, 1024x1024 took 10.1 ms a frame, not 9.0). */
static inline void phong__ms_settle(phong__ctx *c, phong__ms_triangle *m, const phong__tri *tr,
                                    const int S) {
    phong_target *t = c->t;
    phong__frags *F = c->frags;
    const size_t ns = (size_t)S;
    long written = 0;
    size_t k;
    int j;
    phong__flush(&m->vc, tr);
    for (j = 0; j < F->np; j++) {
        const size_t i = (size_t)F->part[j];
        const unsigned mk = F->part_mask[j], alike = mk & PHONG__PART_ALIKE;
        const float *const nc = t->rgb + 3 * i, *const oc = F->part_rgb + 3 * j;
        float *const p = t->sample_rgb + 3 * i * ns;
        unsigned char *const a = t->sample_alpha && t->rgba8 ? t->sample_alpha + i * ns : NULL;
        for (k = 0; k < ns; k++) { /* a float at a time: the resolve gathers floats */
            if (mk >> k & 1u) {
                p[3 * k] = nc[0];
                p[3 * k + 1] = nc[1];
                p[3 * k + 2] = nc[2];
                written++;
            } else if (alike) {
                p[3 * k] = oc[0];
                p[3 * k + 1] = oc[1];
                p[3 * k + 2] = oc[2];
            }
            if (a) /* coverage: a draw's samples 255, the others kept */
                a[k] = mk >> k & 1u ? 255 : alike ? F->part_alpha[j] : a[k];
        }
        t->sample_state[i] = 3;
    }
    c->resolve(t, F->part, F->np); /* the samples' memory is in cache: now, once a triangle */
    F->np = 0;
    c->pixels += written;
}

/* The pixels [p0, p1) of row y: the samples' depth tests (which queue the
 * partly covered pixels for their colour), the span kernel on the runs of
 * pixels some sample passed. */
static inline void phong__ms_run(phong__ctx *c, phong__ms_triangle *m, const phong__tri *tr,
                                 phong__span_fn span, int y, int p0, int p1, const int S) {
    unsigned mask[PHONG__MS_RUN];
    phong_target *t = c->t;
    const size_t row = (size_t)y * (size_t)t->width;
    const int a = m->R.in0 < p0 ? p0 : m->R.in0 > p1 ? p1 : m->R.in0; /* [a, b): in every */
    const int b = m->R.in1 < a ? a : m->R.in1 > p1 ? p1 : m->R.in1;   /* sample's span */
    phong__frags *F = c->frags;
    phong__ms_count n;
    int x;
    phong__ms_prefetch(t, row, p0, a, (size_t)S);
    phong__ms_prefetch(t, row, b, p1, (size_t)S);
    n.nfull = n.nzero = 0;
    if (F->np + (p1 - p0) > (int)(sizeof F->part / sizeof F->part[0]))
        phong__ms_settle(c, m, tr, S); /* room for every pixel of the run */
    c->sample_tests(&m->R, mask, row, p0, p1, tr->ix, &n);
    for (x = p0; n.nzero > 0 && x < p1;) { /* the runs of pixels some sample passed */
        int x1 = x;
        while (x1 < p1 && mask[x1 - p0])
            x1++;
        if (x1 > x) {
            const int run[2] = {x, x1};
            span(&m->vc, tr, y, 1, run);
        }
        x = x1 + 1;
    }
    if (n.nzero == 0) { /* the common case: one run */
        const int run[2] = {p0, p1};
        span(&m->vc, tr, y, 1, run);
    }
    c->pixels += (long)n.nfull * S;
}

/* Rows [y, y + n) of a triangle, s their sample spans. */
static inline void phong__ms_rows(phong__ctx *c, phong__ms_triangle *m, const phong__tri *tr,
                                  phong__span_fn span, int y, int n, const phong__sample_row *s,
                                  const int S) {
    phong__ms_row *R = &m->R;
    int i, p0;
    for (i = 0; i < n; i++) {
        const float fy = (float)(y + i - tr->iy);
        if (s[i].h0 >= s[i].h1)
            continue;
        R->fy = fy;
        R->xa = s[i].xa;
        R->xb = s[i].xb;
        R->in0 = s[i].in0;
        R->in1 = s[i].in1;
        for (p0 = s[i].h0; p0 < s[i].h1; p0 += PHONG__MS_RUN)
            phong__ms_run(c, m, tr, span, y + i, p0,
                          s[i].h1 - p0 < PHONG__MS_RUN ? s[i].h1 : p0 + PHONG__MS_RUN, S);
    }
}


/* ---- draw: tile raster -----------------------------------------------------------
 * Rasterizes set-up polygons inside one scissor rectangle (a tile, or the
 * whole draw). Planes are evaluated at each pixel centre, so a pixel's bits
 * do not depend on the rectangle it was drawn in. */

/* Clamps span ends to the scissor when the triangle leaves it: a left end
 * right of the scissor, or a right end left of it, makes the span empty. */
static inline void phong__clip_spans(const phong__ctx *c, int n, int *x) {
    int i;
    for (i = 0; i < n; i++) {
        x[2 * i] = x[2 * i] > c->x0 ? x[2 * i] : c->x0;
        x[2 * i + 1] = x[2 * i + 1] < c->x1 ? x[2 * i + 1] : c->x1;
    }
}

/* Whether some span end can leave the scissor's columns: every end is a
 * column between those of the leftmost and the rightmost vertex. */
static inline int phong__walk_clips(const phong__ctx *c, const phong__screen_vertex *a,
                                    const phong__screen_vertex *b, const phong__screen_vertex *e) {
    int32_t xl = a->x < b->x ? a->x : b->x, xr = a->x < b->x ? b->x : a->x;
    xl = e->x < xl ? e->x : xl;
    xr = e->x > xr ? e->x : xr;
    return phong__first_row(xl) < c->x0 || phong__first_row(xr) > c->x1;
}

/* Sets up and rasterizes one triangle of non-zero area on a target of S
 * samples (1, 4, 8, 16; a constant in each instance): the one walk. `facet`
 * (flat shading) names the original triangle's vertices: its colour, and
 * the planes, are set up only once the triangle is known to reach a pixel
 * (or a sample). ms: room for the samples' state (NULL for one sample). */
PHONG__TEMPLATE void phong__raster_s(phong__ctx *c, const phong__screen_vertex *v[3], int64_t area,
                                     int nvary, phong__span_fn span,
                                     const phong__vertex_out *const *facet, phong__ms_triangle *ms,
                                     const int S) {
    const signed char *pat = S > 1 ? phong__ms_pattern(S) : NULL;
    const int rows = S > 1 ? PHONG__MS_ROWS : PHONG__ROWS;
    const phong__screen_vertex *top, *mid, *bot;
    int i, n, y, clip, ready = 0, x[2 * PHONG__ROWS];
    phong__walk w;
    phong__tri tr;
    phong__screen_vertex vb[3];
    const phong__screen_vertex *vbp[3];
    w.ws = S > 1 ? &ms->ws : NULL;
    phong__walk_sort(v, &top, &mid, &bot); /* rows first: a triangle between two */
    if (!phong__walk_rows_of(&w, top, mid, bot, pat, c->y0, c->y1, S)) /* centres costs */
        return;                                                        /* nothing more */
    /* a Gouraud vertex keeps its back's colour in its normal slots (a[3..5]) */
    tr.nsign = phong__nsign(c->sh, area);
    if (tr.nsign < 0.0f && nvary == 3) {
        for (i = 0; i < 3; i++) {
            vb[i] = *v[i];
            vb[i].a = v[i]->a + 3;
            vbp[i] = &vb[i];
        }
        v = vbp;
    }
    phong__walk_init(&w, top, mid, bot, pat, S);
    clip = S == 1 && phong__walk_clips(c, top, mid, bot); /* samples clamp their own */
    for (y = w.ys; y < w.ye; y += n) {
        n = w.ye - y < rows ? w.ye - y : rows;
        if (S > 1) {
            phong__walk_samples(&w, c, y, n, ms->rows, S);
        } else {
            phong__walk_rows(&w, y, n, x);
            if (clip)
                phong__clip_spans(c, n, x);
        }
        i = 0;
        if (!ready) { /* only at the first covered pixel are the planes set up */
            while (i < n && (S > 1 ? ms->rows[i].h0 >= ms->rows[i].h1 : x[2 * i] >= x[2 * i + 1]))
                i++;
            if (i == n)
                continue;
            phong__setup_planes(c, v, area, nvary, &tr);
            if (facet)
                phong__flat_color(c, facet[0], facet[1], facet[2], &tr);
            else if (c->flat_rgb)
                phong__flat_set(c->flat_rgb, c->t, &tr);
            if (S > 1)
                phong__ms_begin(c, &tr, pat, ms, S);
            ready = 1;
        }
        if (S > 1)
            phong__ms_rows(c, ms, &tr, span, y + i, n - i, ms->rows + i, S);
        else
            span(c, &tr, y + i, n - i, x + 2 * i);
    }
    if (ready && S > 1)
        phong__ms_settle(c, ms, &tr, S);
    else if (ready)
        phong__flush(c, &tr);
}

/* The walk's multisampled instances, out of line: one call per triangle. */
PHONG__FN void phong__raster_ms(phong__ctx *c, const phong__screen_vertex *v[3], int64_t area,
                                int nvary, phong__span_fn span,
                                const phong__vertex_out *const *facet) {
    phong__ms_triangle ms;
    if (c->t->samples == 4)
        phong__raster_s(c, v, area, nvary, span, facet, &ms, 4);
    else if (c->t->samples == 8)
        phong__raster_s(c, v, area, nvary, span, facet, &ms, 8);
    else
        phong__raster_s(c, v, area, nvary, span, facet, &ms, 16);
}

static inline void phong__raster(phong__ctx *c, const phong__screen_vertex *v[3], int64_t area,
                                 int nvary, phong__span_fn span,
                                 const phong__vertex_out *const *facet) {
    if (c->t->samples > 1) /* the one test of multisampling per triangle */
        phong__raster_ms(c, v, area, nvary, span, facet);
    else
        phong__raster_s(c, v, area, nvary, span, facet, NULL, 1);
}

static inline void phong__ctx_init(phong__ctx *c, const phong__prepared_draw *p,
                                   phong__frags *frags, int x0, int y0, int x1, int y1) {
    memset(c, 0, sizeof *c);
    c->t = p->t;
    c->sh = &p->sh;
    c->x0 = x0;
    c->y0 = y0;
    c->x1 = x1;
    c->y1 = y1;
    c->affine = (p->rs.flags & PHONG_AFFINE) != 0;
    c->depth_test = !(p->rs.flags & PHONG_NO_DEPTH_TEST);
    c->depth_write = !(p->rs.flags & PHONG_NO_DEPTH_WRITE);
    c->shade = p->shade;
    c->frags = frags;
    c->flat_rgb = NULL;
    c->sample_tests = p->sample_tests;
    c->resolve = p->resolve;
    c->light_facets = p->light_facets;
    frags->n = frags->np = 0;
}

static inline void phong__raster_poly(phong__ctx *c, const phong__prepared_draw *p,
                                      const phong__poly *o) {
    const phong__vertex_out *const *facet = p->mode == PHONG__MODE_FLAT ? o->facet : NULL;
    int k;
    for (k = 0; k + 2 < o->n; k++)
        if (o->area[k] != 0) {
            const phong__screen_vertex *sv[3];
            sv[0] = o->v[0];
            sv[1] = o->v[k + 1];
            sv[2] = o->v[k + 2];
            phong__raster(c, sv, o->area[k], p->nvary, p->span, facet);
        }
}

static inline void phong__add_stats(phong_stats *to, const phong_stats *st) {
    if (!to)
        return;
    to->triangles += st->triangles;
    to->culled += st->culled;
    to->clipped += st->clipped;
    to->degenerate += st->degenerate;
    to->non_finite += st->non_finite;
    to->pixels += st->pixels;
    to->imprecise += st->imprecise;
}

/* ---- draw: the whole draw on one thread --------------------------------------------- */

/* Flat triangles wait here, up to PHONG__FACETS, so that their colours are lit
 * together in the kernels' vectors; clipped ones (whose vertices are the
 * setup's, not the mesh's) and a full queue flush it first, so triangles are
 * still drawn in their order. A draw and a job's tile each keep one. */
#define PHONG__FACETS 64
typedef struct phong__facets {
    const float *fa[3 * PHONG__FACETS];
    const phong__screen_vertex *v[3 * PHONG__FACETS];
    int64_t area[PHONG__FACETS];
    float nsign[PHONG__FACETS], rgb[3 * PHONG__FACETS];
    int n;
} phong__facets;

static inline void phong__facets_flush(phong__ctx *c, const phong__prepared_draw *p,
                                       phong__facets *q) {
    int j;
    if (!q->n)
        return;
    p->light_facets(&p->sh, q->fa, q->nsign, q->rgb, q->n);
    for (j = 0; j < q->n; j++) {
        c->flat_rgb = q->rgb + 3 * j;
        phong__raster(c, q->v + 3 * j, q->area[j], p->nvary, p->span, NULL);
    }
    c->flat_rgb = NULL;
    q->n = 0;
}

/* A whole flat triangle into the queue: its facet's vertices, its screen
 * vertices and (doubled) area. */
static inline void phong__facets_push(phong__ctx *c, const phong__prepared_draw *p,
                                      phong__facets *q, const phong__vertex_out *const facet[3],
                                      const phong__screen_vertex *const v[3], int64_t area) {
    int k;
    for (k = 0; k < 3; k++) {
        q->fa[3 * q->n + k] = facet[k]->a;
        q->v[3 * q->n + k] = v[k];
    }
    q->area[q->n] = area;
    q->nsign[q->n] = phong__nsign(c->sh, area);
    if (++q->n == PHONG__FACETS)
        phong__facets_flush(c, p, q);
}

/* A drawn triangle's polygon: queued when it is flat and whole. */
static inline void phong__draw_poly(phong__ctx *c, const phong__prepared_draw *p,
                                    const phong__poly *o, phong__facets *q) {
    if (p->mode != PHONG__MODE_FLAT || o->cut) {
        phong__facets_flush(c, p, q);
        phong__raster_poly(c, p, o);
        return;
    }
    phong__facets_push(c, p, q, o->facet, o->v, o->area[0]);
}

PHONGDEF phong_error phong_draw(phong_target *t, const phong_mesh *mesh, const phong_material *mat,
                                const phong_lighting *env, const phong_render *r,
                                phong_stats *stats) {
    phong_render rs;
    phong__prepared_draw p;
    phong__ctx ctx;
    phong__frags frags; /* Phong fragments waiting to be shaded */
    phong__facets facets;
    phong__poly poly;
    phong_stats st;
    phong_error e;
    size_t bytes;
    void *mem;
    int i, owned = 0;
    e = phong__validate(t, mesh, mat, env, r, &rs);
    if (e != PHONG_OK)
        return e;
    memset(&st, 0, sizeof st);
    st.triangles = mesh->triangle_count;
    if (phong__draw_is_empty(mesh, &rs)) {
        phong__add_stats(stats, &st);
        return PHONG_OK;
    }
    e = phong__prepare_geometry(&p, t, mesh, &rs);
    if (e != PHONG_OK)
        return e;
    /* working memory: transformed vertices, then the eye-space lights */
    bytes = phong_draw_scratch_bytes(p.mesh, env->light_count);
    mem = rs.scratch;
    if (!mem || rs.scratch_bytes < bytes || (uintptr_t)mem % sizeof(double) != 0) {
        mem = PHONG_MALLOC(bytes);
        owned = 1;
    }
    if (!mem) {
        phong_mesh_free(&p.tmp);
        return PHONG_ERROR_OUT_OF_MEMORY;
    }
    p.vx = (phong__vertex_out *)mem;
    p.vs = (phong__vertex_screen *)(void *)(p.vx + p.mesh->vertex_count);
    phong__prepare_shading(&p, mat, env,
                           (phong__prepared_light *)(void *)(p.vs + p.mesh->vertex_count));
    phong__vertex_stage(&p, 0, p.mesh->vertex_count);
    phong__ctx_init(&ctx, &p, &frags, rs.x0, rs.y0, rs.x1, rs.y1);
    facets.n = 0;
    for (i = 0; i < p.mesh->triangle_count; i++) {
        int fate = phong__triangle_setup(&p, i, &poly);
        phong__count_fate(&st, fate, poly.imprecise);
        if (fate == PHONG__T_DRAWN)
            phong__draw_poly(&ctx, &p, &poly, &facets);
    }
    phong__facets_flush(&ctx, &p, &facets);
    st.pixels = ctx.pixels;
    phong__add_stats(stats, &st);
    if (owned)
        PHONG_FREE(mem);
    phong_mesh_free(&p.tmp);
    return PHONG_OK;
}

/* ---- draw: jobs for the caller's threads --------------------------------------------
 * phong_job_* runs the same stages apart, for one object or a frame of them
 * (their vertices and triangles numbered object after object). Triangle
 * setup appends each triangle that reaches a pixel to the bin of every tile
 * its bounding box touches, one set of bins per part (triangle range), so a
 * tile walks its triangles in submission order: part 0's bin, then part 1's,
 * and so on. A bin is a chain of 64-byte blocks from its part's arena, sized
 * when the job begins; a part whose arena runs out is marked, and its tiles
 * then set up every triangle of the part again and keep those that touch
 * them: slower, the same pixels. phong_job_next hands parts and tiles out in
 * runs, one a thread. */

#define PHONG__BIN_N 14

typedef struct phong__bin_block {
    int32_t next, count;
    int32_t tri[PHONG__BIN_N];
} phong__bin_block;

typedef struct phong__part {
    phong_stats st;       /* setup's counters for this range */
    int first, last;      /* triangles [first, last) */
    int32_t *head, *tail; /* per tile: first and last block, -1 for none */
    phong__bin_block *blocks;
    int32_t used, capacity;
    int overflow;
    int32_t vertices_done, triangles_done; /* this part's phases have run (atomic) */
} phong__part;

/* A thread's run of parts or tiles for phong_job_next: [start, end), taken from
 * the front by its owner and from the back by threads whose runs are done;
 * one 64-byte line a thread, so the owners' counters share no line. */
typedef struct phong__thread_run {
    int32_t front, back, start, end;
    int32_t pad[12];
} phong__thread_run;

#define PHONG__JOB_LIVE 0x70686a62u /* from phong_job_begin until phong_job_end */

/* One object of a job, prepared. The job numbers the vertices and triangles
 * of its objects one object after another: the object's own vertex i is the
 * job's first_vertex + i, its triangle i the job's first_triangle + i. */
typedef struct phong__job_draw {
    phong__prepared_draw p;
    int empty; /* nothing to draw: no triangle or an empty scissor */
    int first_vertex, vertices, first_triangle, triangles;
    void *own; /* its vertices' memory, when the normals made for it outgrew the layout's */
} phong__job_draw;

struct phong_job {
    unsigned live;
    phong_target *t;
    phong__job_draw *draw;
    int draws, vertices, triangles; /* the objects, and all their vertices and triangles */
    int parts, tile_w, tile_h, tiles_x, tiles_y, threads;
    uint64_t band_of; /* ceil(2^32 / tile_h): the band of row y is (y band_of) >> 32 */
    phong__part *part;
    phong__thread_run *run; /* per phase and thread: run[phase * threads + thread] */
    int32_t *claimed;       /* per part (twice: vertices, triangles) and tile: handed out */
    long *pixels;           /* per tile */
    /* per triangle: its doubled screen area when setup drew it unclipped,
     * else 0 (tiles set those up again: clipped, or never binned) */
    int64_t *area;
    void *owned; /* the memory phong_job_begin allocated, or NULL */
};

/* Where each piece of a job's memory lies; objects: the objects' lights and
 * vertices, one object after another (phong__object_bytes). */
typedef struct phong__job_layout {
    size_t draws, part, heads, blocks, pixels, runs, claimed, area, objects, total;
    int parts, threads, tile_w, tile_h, tiles;
} phong__job_layout;

static inline size_t phong__align16(size_t n) {
    return (n + 15u) & ~(size_t)15u;
}

static inline uint64_t phong__up16(uint64_t n) {
    return (n + 15u) & ~(uint64_t)15u;
}

/* Bytes of one object's eye-space lights and vertex-stage output in a job,
 * laid out in that order: lights, phong__vertex_out, phong__vertex_screen. */
static inline uint64_t phong__object_bytes(int64_t nv, int64_t nl) {
    return phong__up16((uint64_t)nl * sizeof(phong__prepared_light)) +
           phong__up16((uint64_t)nv * sizeof(phong__vertex_out)) +
           phong__up16((uint64_t)nv * sizeof(phong__vertex_screen));
}

/* Blocks of a part of nt triangles: one a tile, and room for three tiles a triangle. */
static inline size_t phong__part_blocks(int64_t nt, int tiles) {
    return (size_t)tiles + (size_t)((3 * nt + PHONG__BIN_N - 1) / PHONG__BIN_N);
}

static inline int64_t phong__range(int64_t n, int k, int parts) {
    return n * k / parts;
}

/* int32s of one part's heads and tails, padded to a 64-byte line: threads
 * binning different parts never write the same cache line. */
static inline size_t phong__heads_stride(int tiles) {
    return ((size_t)tiles * 2 + 15u) & ~(size_t)15u;
}

/* The job's vertices, triangles and objects' bytes for count objects; 0 when
 * one is missing or has a negative count. */
PHONG__FN int phong__objects_size(const phong_object *o, int count, int64_t *nv, int64_t *nt,
                                  uint64_t *bytes) {
    int k;
    *nv = *nt = 0;
    *bytes = 0;
    if (!o || count < 1)
        return 0;
    for (k = 0; k < count; k++) {
        const phong_mesh *m = o[k].mesh;
        if (!m || !o[k].lighting || m->vertex_count < 0 || m->triangle_count < 0 ||
            o[k].lighting->light_count < 0)
            return 0;
        *nv += m->vertex_count;
        *nt += m->triangle_count;
        *bytes += phong__object_bytes(m->vertex_count, o[k].lighting->light_count);
    }
    return 1;
}

/* 0 when the tiling is invalid or the sizes overflow; nv and nt are the
 * job's vertices and triangles, draws its objects, objects their bytes. */
PHONG__FN size_t phong__job_layout_of(const phong_target *t, int64_t nv, int64_t nt, int draws,
                                      uint64_t objects, const phong_job_desc *d,
                                      phong__job_layout *L) {
    uint64_t n, blocks = 0;
    int k;
    memset(L, 0, sizeof *L);
    if (!t || !phong__size_ok(t->width, t->height) || nv < 0 || nt < 0 ||
        nv > PHONG_MAX_MESH_SIZE || nt > PHONG_MAX_MESH_SIZE || draws < 1 ||
        draws > PHONG_MAX_MESH_SIZE)
        return 0;
    if (d && (d->tile_width < 0 || d->tile_height < 0 || d->parts < 0 ||
              d->parts > PHONG_MAX_PARTS || d->threads < 0 || d->threads > PHONG_MAX_PARTS))
        return 0;
    L->parts = d && d->parts > 0 ? d->parts : 1;
    L->threads = d && d->threads > 0 ? d->threads : L->parts;
    L->tile_w = d && d->tile_width > 0 && d->tile_width < t->width ? d->tile_width : t->width;
    L->tile_h = d && d->tile_height > 0 && d->tile_height < t->height ? d->tile_height : t->height;
    L->tiles = ((t->width + L->tile_w - 1) / L->tile_w) * ((t->height + L->tile_h - 1) / L->tile_h);
    for (k = 0; k < L->parts; k++)
        blocks += phong__part_blocks(
            phong__range(nt, k + 1, L->parts) - phong__range(nt, k, L->parts), L->tiles);
    if (blocks > (uint64_t)INT32_MAX)
        return 0;
    n = phong__align16(sizeof(struct phong_job));
    L->draws = (size_t)n;
    n += phong__align16((size_t)draws * sizeof(phong__job_draw));
    L->part = (size_t)n;
    n += phong__align16((size_t)L->parts * sizeof(phong__part));
    L->heads = (size_t)n;
    n += (size_t)L->parts * phong__heads_stride(L->tiles) * sizeof(int32_t) + 64u;
    L->blocks = (size_t)n;
    n += blocks * sizeof(phong__bin_block);
    L->pixels = (size_t)n;
    n += phong__align16((size_t)L->tiles * sizeof(long));
    L->runs = (size_t)n;
    n += (3u * (size_t)L->threads + 1u) * sizeof(phong__thread_run); /* one spare to align them */
    L->claimed = (size_t)n;
    n += phong__align16((2u * (size_t)L->parts + (size_t)L->tiles) * sizeof(int32_t));
    L->area = (size_t)n;
    n += phong__up16((uint64_t)nt * sizeof(int64_t));
    L->objects = (size_t)n;
    n += objects;
    if (n > (uint64_t)SIZE_MAX / 2) /* a size a 32-bit machine cannot hold */
        return 0;
    L->total = (size_t)n;
    return L->total;
}

PHONGDEF size_t phong_job_bytes(const phong_target *t, const phong_mesh *mesh, int light_count,
                                const phong_job_desc *d) {
    phong__job_layout L;
    if (!mesh || mesh->vertex_count < 0 || mesh->triangle_count < 0 || light_count < 0)
        return 0;
    return phong__job_layout_of(t, mesh->vertex_count, mesh->triangle_count, 1,
                                phong__object_bytes(mesh->vertex_count, light_count), d, &L);
}

PHONGDEF size_t phong_job_frame_bytes(const phong_target *t, const phong_object *objects, int count,
                                      const phong_job_desc *d) {
    phong__job_layout L;
    int64_t nv, nt;
    uint64_t bytes;
    if (!phong__objects_size(objects, count, &nv, &nt, &bytes))
        return 0;
    return phong__job_layout_of(t, nv, nt, count, bytes, d, &L);
}

/* Lays the job out in mem (L->total bytes) and points its parts at their bins. */
PHONG__FN phong_job *phong__job_place(unsigned char *mem, const phong__job_layout *L,
                                      phong_target *t, int64_t nt) {
    phong_job *job = (phong_job *)(void *)mem;
    phong__bin_block *blocks = (phong__bin_block *)(void *)(mem + L->blocks);
    /* on a 64-byte boundary (the layout keeps 64 bytes spare for it) */
    int32_t *heads =
        (int32_t *)(void *)(mem + L->heads + (64u - (uintptr_t)(mem + L->heads) % 64u) % 64u);
    int k;
    memset(job, 0, sizeof *job);
    job->t = t;
    job->draw = (phong__job_draw *)(void *)(mem + L->draws);
    job->triangles = (int)nt;
    job->parts = L->parts;
    job->threads = L->threads;
    job->run = (phong__thread_run *)(void *)(mem + L->runs +
                                             (64u - (uintptr_t)(mem + L->runs) % 64u) % 64u);
    job->claimed = (int32_t *)(void *)(mem + L->claimed);
    for (k = 0; k < 3 * L->threads; k++) { /* runs of the claims' indices */
        phong__thread_run *R = &job->run[k];
        int ph = k / L->threads, i = k % L->threads, n = ph < 2 ? L->parts : L->tiles;
        int base = ph * L->parts;
        memset(R, 0, sizeof *R);
        R->start = R->front = base + (int32_t)phong__range(n, i, L->threads);
        R->end = R->back = base + (int32_t)phong__range(n, i + 1, L->threads);
    }
    memset(job->claimed, 0, (2u * (size_t)L->parts + (size_t)L->tiles) * sizeof(int32_t));
    job->tile_w = L->tile_w;
    job->tile_h = L->tile_h;
    job->tiles_x = (t->width + L->tile_w - 1) / L->tile_w;
    job->tiles_y = (t->height + L->tile_h - 1) / L->tile_h;
    /* exact for y tile_h < 2^32 (both at most 16384): floor(y / tile_h); 2^32 for 1 */
    job->band_of = (((uint64_t)1 << 32) + (uint64_t)L->tile_h - 1) / (uint64_t)L->tile_h;
    job->part = (phong__part *)(void *)(mem + L->part);
    job->pixels = (long *)(void *)(mem + L->pixels);
    job->area = (int64_t *)(void *)(mem + L->area);
    for (k = 0; k < L->parts; k++) {
        phong__part *P = &job->part[k];
        memset(P, 0, sizeof *P);
        P->first = (int)phong__range(nt, k, L->parts);
        P->last = (int)phong__range(nt, k + 1, L->parts);
        P->head = heads + (size_t)k * phong__heads_stride(L->tiles);
        P->tail = P->head + L->tiles;
        P->blocks = blocks;
        P->capacity = (int32_t)phong__part_blocks(P->last - P->first, L->tiles);
        blocks += P->capacity;
    }
    memset(job->pixels, 0, (size_t)L->tiles * sizeof(long));
    return job;
}

/* Frees what preparing the job's first n objects allocated. */
PHONG__FN void phong__job_unprepare(phong_job *job, int n) {
    int k;
    for (k = 0; k < n; k++) {
        phong_mesh_free(&job->draw[k].p.tmp);
        if (job->draw[k].own)
            PHONG_FREE(job->draw[k].own);
    }
}

/* Prepares object k (validated) as job draw k, its lights and vertices at
 * *at (phong__object_bytes of its mesh), numbered from *nv and *nt on. */
PHONG__FN phong_error phong__job_prepare(phong_job *job, int k, const phong_object *o,
                                         unsigned char **at, int64_t *nv, int64_t *nt) {
    phong__job_draw *D = &job->draw[k];
    const phong_mesh *mesh = o->mesh;
    unsigned char *lights = *at, *vmem;
    int64_t n = mesh->vertex_count;
    phong_render rs;
    phong_error e;
    memset(D, 0, sizeof *D);
    phong__render_state(job->t, o->render, &rs); /* validated before */
    D->first_vertex = (int)*nv;
    D->first_triangle = (int)*nt;
    D->triangles = mesh->triangle_count;
    *nt += mesh->triangle_count;
    vmem = lights + phong__up16((uint64_t)o->lighting->light_count * sizeof(phong__prepared_light));
    *at += phong__object_bytes(n, o->lighting->light_count);
    D->p.t = job->t;
    D->p.mesh = mesh;
    D->p.rs = rs;
    D->empty = phong__draw_is_empty(mesh, &rs);
    if (D->empty)
        return PHONG_OK;
    e = phong__prepare_geometry(&D->p, job->t, mesh, &rs); /* in place: p.mesh may be &p.tmp */
    if (e != PHONG_OK)
        return e;
    n = D->p.mesh->vertex_count;
    if (n > mesh->vertex_count) { /* made normals split vertices: memory of its own */
        vmem = (unsigned char *)PHONG_MALLOC((size_t)phong__object_bytes(n, 0));
        if (!vmem)
            return PHONG_ERROR_OUT_OF_MEMORY;
        D->own = vmem;
    }
    D->p.vx = (phong__vertex_out *)(void *)vmem;
    D->p.vs = (phong__vertex_screen *)(void *)(vmem + phong__up16((uint64_t)n *
                                                                  sizeof(phong__vertex_out)));
    phong__prepare_shading(&D->p, o->material, o->lighting,
                           (phong__prepared_light *)(void *)lights);
    D->vertices = (int)n;
    *nv += n;
    return *nv > PHONG_MAX_MESH_SIZE ? PHONG_ERROR_BAD_SIZE : PHONG_OK;
}

PHONGDEF phong_error phong_job_begin_frame(phong_job **out, phong_target *t,
                                           const phong_object *objects, int count,
                                           const phong_job_desc *d) {
    phong__job_layout L;
    phong_job *job;
    phong_error e = PHONG_OK;
    unsigned char *mem, *at;
    int64_t nv, nt;
    uint64_t bytes;
    int k;
    if (!out)
        return PHONG_ERROR_INVALID_ARGUMENT;
    *out = NULL;
    if (!objects || count < 1)
        return PHONG_ERROR_INVALID_ARGUMENT;
    for (k = 0; k < count; k++) {
        phong_render rs;
        e = phong__validate(t, objects[k].mesh, objects[k].material, objects[k].lighting,
                            objects[k].render, &rs);
        if (e != PHONG_OK)
            return e;
    }
    if (!phong__objects_size(objects, count, &nv, &nt, &bytes) ||
        !phong__job_layout_of(t, nv, nt, count, bytes, d, &L))
        return PHONG_ERROR_INVALID_ARGUMENT;
    mem = d ? (unsigned char *)d->memory : NULL;
    if (!mem || d->memory_bytes < L.total || (uintptr_t)mem % sizeof(double) != 0)
        mem = (unsigned char *)PHONG_MALLOC(L.total);
    if (!mem)
        return PHONG_ERROR_OUT_OF_MEMORY;
    job = phong__job_place(mem, &L, t, nt);
    job->owned = !d || mem != (unsigned char *)d->memory ? mem : NULL;
    at = mem + L.objects;
    nv = nt = 0;
    for (k = 0; k < count && e == PHONG_OK; k++)
        e = phong__job_prepare(job, k, &objects[k], &at, &nv, &nt);
    if (e != PHONG_OK) {
        phong__job_unprepare(job, k);
        if (job->owned)
            PHONG_FREE(job->owned);
        return e;
    }
    job->draws = count;
    job->vertices = (int)nv;
    job->live = PHONG__JOB_LIVE;
    *out = job;
    return PHONG_OK;
}

PHONGDEF phong_error phong_job_begin(phong_job **job, phong_target *t, const phong_mesh *mesh,
                                     const phong_material *mat, const phong_lighting *env,
                                     const phong_render *r, const phong_job_desc *d) {
    phong_object o;
    o.mesh = mesh;
    o.material = mat;
    o.lighting = env;
    o.render = r;
    return phong_job_begin_frame(job, t, &o, 1, d);
}

/* 32-bit atomics: the phase flags, and phong_job_next's counters. Without
 * them (PHONG__STEAL 0) a thread touches only its own run's counters, and
 * the flags are ordered by the caller's barriers, so plain ones do. */
#if defined(__GNUC__) || defined(__clang__)
#define PHONG__STEAL 1
static inline int32_t phong__atomic_add(int32_t *p, int32_t v) {
    return __atomic_fetch_add(p, v, __ATOMIC_RELAXED);
}
static inline int32_t phong__atomic_load(int32_t *p) {
    return __atomic_load_n(p, __ATOMIC_RELAXED);
}
static inline int32_t phong__atomic_swap(int32_t *p, int32_t v) {
    return __atomic_exchange_n(p, v, __ATOMIC_ACQ_REL);
}
static inline void phong__atomic_store(int32_t *p, int32_t v) {
    __atomic_store_n(p, v, __ATOMIC_RELEASE);
}
#elif defined(_MSC_VER)
#include <intrin.h>
#define PHONG__STEAL 1
static inline int32_t phong__atomic_add(int32_t *p, int32_t v) {
    return (int32_t)_InterlockedExchangeAdd((volatile long *)p, (long)v);
}
static inline int32_t phong__atomic_load(int32_t *p) {
    return (int32_t)_InterlockedOr((volatile long *)p, 0);
}
static inline int32_t phong__atomic_swap(int32_t *p, int32_t v) {
    return (int32_t)_InterlockedExchange((volatile long *)p, (long)v);
}
static inline void phong__atomic_store(int32_t *p, int32_t v) {
    (void)_InterlockedExchange((volatile long *)p, (long)v);
}
#else
#define PHONG__STEAL 0
static inline int32_t phong__atomic_add(int32_t *p, int32_t v) {
    int32_t old = *p;
    *p = old + v;
    return old;
}
static inline int32_t phong__atomic_load(int32_t *p) {
    return *p;
}
static inline int32_t phong__atomic_swap(int32_t *p, int32_t v) {
    int32_t old = *p;
    *p = v;
    return old;
}
static inline void phong__atomic_store(int32_t *p, int32_t v) {
    *p = v;
}
#endif

/* Whether a job is live and every part has run phase 1 (vertices) or 2
 * (triangles) before; phase 0 asks only that no part has run triangles. */
static inline int phong__job_ready(phong_job *job, int phase) {
    int k;
    if (!job || job->live != PHONG__JOB_LIVE)
        return 0;
    for (k = 0; k < job->parts; k++) {
        phong__part *P = &job->part[k];
        if (phase == 0 ? phong__atomic_load(&P->triangles_done)
                       : !phong__atomic_load(phase == 1 ? &P->vertices_done : &P->triangles_done))
            return 0;
    }
    return 1;
}

PHONGDEF int phong_job_tile_count(const phong_job *job) {
    return job ? job->tiles_x * job->tiles_y : 0;
}

PHONGDEF int phong_job_part_count(const phong_job *job) {
    return job ? job->parts : 0;
}

/* The draw that holds the job's vertex (by 0) or triangle (by 1) index i:
 * the last whose first is at most i (objects with none hold none). */
PHONG__FN int phong__job_draw_at(const phong_job *job, int64_t i, int by) {
    int lo = 0, hi = job->draws - 1;
    while (lo < hi) {
        int mid = lo + (hi - lo + 1) / 2;
        const phong__job_draw *D = &job->draw[mid];
        if ((by ? D->first_triangle : D->first_vertex) <= i)
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo;
}

PHONGDEF phong_error phong_job_vertices(phong_job *job, int part) {
    int64_t a, b;
    int k;
    if (!phong__job_ready(job, 0) || part < 0 || part >= job->parts)
        return PHONG_ERROR_INVALID_ARGUMENT;
    phong__atomic_store(&job->part[part].vertices_done, 1);
    a = phong__range(job->vertices, part, job->parts);
    b = phong__range(job->vertices, part + 1, job->parts);
    for (k = phong__job_draw_at(job, a, 0); k < job->draws && job->draw[k].first_vertex < b; k++) {
        const phong__job_draw *D = &job->draw[k];
        int64_t lo = a > D->first_vertex ? a : D->first_vertex;
        int64_t hi = b < D->first_vertex + D->vertices ? b : D->first_vertex + D->vertices;
        if (lo < hi)
            phong__vertex_stage(&D->p, (int)(lo - D->first_vertex), (int)(hi - D->first_vertex));
    }
    return PHONG_OK;
}

/* The pixels a set-up polygon can reach (a sample's reach further when multisampled). */
static inline int phong__job_box(const phong__prepared_draw *p, const phong__poly *o, int b[4]) {
    if (p->t->samples > 1) /* the pixels some sample of which the box can hold */
        return phong__poly_box(o, &p->rs, PHONG__MS_REACH, PHONG__MS_REACH + 1, b);
    return phong__poly_box(o, &p->rs, 0, 0, b);
}

/* Appends triangle i to the bins of the tiles that box b touches. */
PHONG__FN void phong__bin(phong_job *job, phong__part *P, const int b[4], int i) {
    int tx, ty, tx0 = b[0] / job->tile_w, tx1 = (b[2] - 1) / job->tile_w;
    int ty0 = b[1] / job->tile_h, ty1 = (b[3] - 1) / job->tile_h;
    for (ty = ty0; ty <= ty1; ty++)
        for (tx = tx0; tx <= tx1; tx++) {
            int tile = ty * job->tiles_x + tx;
            int32_t blk = P->tail[tile];
            if (blk < 0 || P->blocks[blk].count == PHONG__BIN_N) {
                int32_t nb = P->used++;
                if (nb >= P->capacity) {
                    P->overflow = 1;
                    return;
                }
                P->blocks[nb].next = -1;
                P->blocks[nb].count = 0;
                if (blk < 0)
                    P->head[tile] = nb;
                else
                    P->blocks[blk].next = nb;
                P->tail[tile] = blk = nb;
            }
            P->blocks[blk].tri[P->blocks[blk].count++] = i;
        }
}

/* Setup and binning of triangle i the general way: clipped or not, any tiles. */
PHONG__FN void phong__job_triangle(phong_job *job, phong__part *P, const phong__job_draw *D,
                                   int i) {
    phong__poly poly;
    int b[4];
    int fate = phong__triangle_setup(&D->p, i - D->first_triangle, &poly);
    phong__count_fate(&P->st, fate, poly.imprecise);
    job->area[i] = fate == PHONG__T_DRAWN && !poly.cut ? poly.area[0] : 0;
    if (fate == PHONG__T_DRAWN && !P->overflow && phong__job_box(&D->p, &poly, b))
        phong__bin(job, P, b, i);
}

static inline int32_t phong__min3i(int32_t a, int32_t b, int32_t c) {
    return a < b ? (a < c ? a : c) : (b < c ? b : c);
}

static inline int32_t phong__max3i(int32_t a, int32_t b, int32_t c) {
    return a > b ? (a > c ? a : c) : (b > c ? b : c);
}

/* Triangles [i, end) of draw D: those wholly inside the view volume (the
 * most) set up and binned here in line, with what phong__job_triangle does
 * for them (the same fates, areas and bins), when the tiles are bands of
 * one sample; the others as that does. */
PHONG__FN void phong__job_triangles_of(phong_job *job, phong__part *P, const phong__job_draw *D,
                                       int i, int end) {
    const phong__prepared_draw *p = &D->p;
    const unsigned *q = p->mesh->indices + 3 * (size_t)(i - D->first_triangle);
    const phong__vertex_screen *vs = p->vs;
    const phong_render *rs = &p->rs;
    const int bands = job->tiles_x == 1 && p->t->samples <= 1;
    for (; i < end; i++, q += 3) {
        const phong__vertex_screen *s0 = &vs[q[0]], *s1 = &vs[q[1]], *s2 = &vs[q[2]];
        int64_t area;
        int b[4];
        if (!bands || (s0->code | s1->code | s2->code) != 0) {
            phong__job_triangle(job, P, D, i);
            continue;
        }
        area = phong__area(&s0->s, &s1->s, &s2->s);
        job->area[i] = 0;
        if (area == 0 || phong__culled(rs, area)) {
            P->st.degenerate += area == 0;
            P->st.culled += area != 0;
            continue;
        }
        job->area[i] = area;
        /* phong__poly_box's pixels; a band's triangles are those that hold rows of it */
        if (phong__box_pixels(phong__min3i(s0->s.x, s1->s.x, s2->s.x),
                              phong__min3i(s0->s.y, s1->s.y, s2->s.y),
                              phong__max3i(s0->s.x, s1->s.x, s2->s.x),
                              phong__max3i(s0->s.y, s1->s.y, s2->s.y), rs, 0, 0, b) &&
            !P->overflow) {
            int t0 = (int)(((uint64_t)b[1] * job->band_of) >> 32); /* b[1] >= 0 */
            int t1 = (int)(((uint64_t)(b[3] - 1) * job->band_of) >> 32);
            int32_t blk = P->tail[t0];
            if (t0 == t1 && blk >= 0 && P->blocks[blk].count < PHONG__BIN_N)
                P->blocks[blk].tri[P->blocks[blk].count++] = i; /* the common case */
            else
                phong__bin(job, P, b, i);
        }
    }
}

PHONGDEF phong_error phong_job_triangles(phong_job *job, int part) {
    phong__part P; /* a local copy, its results written back once: parts share lines */
    int i, k, tiles;
    if (!phong__job_ready(job, 1) || part < 0 || part >= job->parts)
        return PHONG_ERROR_INVALID_ARGUMENT;
    P = job->part[part];
    tiles = job->tiles_x * job->tiles_y;
    memset(&P.st, 0, sizeof P.st);
    for (i = 0; i < 2 * tiles; i++)
        P.head[i] = -1; /* heads and tails */
    P.used = 0;
    P.overflow = 0;
    /* the part's triangles draw by draw (an empty draw's are counted as
     * submitted only, as phong_draw counts them) */
    for (i = P.first, k = phong__job_draw_at(job, P.first, 1); i < P.last; k++) {
        const phong__job_draw *D = &job->draw[k];
        int end =
            D->first_triangle + D->triangles < P.last ? D->first_triangle + D->triangles : P.last;
        if (!D->empty && i < end)
            phong__job_triangles_of(job, &P, D, i, end);
        i = end;
    }
    job->part[part].st = P.st;
    job->part[part].used = P.used;
    job->part[part].overflow = P.overflow;
    phong__atomic_store(&job->part[part].triangles_done, 1);
    return PHONG_OK;
}

/* A tile's walk over the job's triangles, in the job's order: one draw's
 * context at a time, each set up when its first triangle comes. */
typedef struct phong__tile_walk {
    phong__ctx ctx;
    phong__frags frags;
    phong__facets facets;
    int draw, live;     /* the draw the context is for (-1: none yet); it meets the tile */
    int end;            /* the job's triangle after that draw's last */
    int x0, y0, x1, y1; /* the tile */
    long pixels;
} phong__tile_walk;

/* Ends the walk's current draw and starts draw k (or none, k < 0). */
PHONG__FN void phong__tile_switch(phong_job *job, phong__tile_walk *W, int k) {
    const phong_render *rs;
    if (W->draw >= 0 && W->live) {
        phong__facets_flush(&W->ctx, &job->draw[W->draw].p, &W->facets);
        W->pixels += W->ctx.pixels;
    }
    W->draw = k;
    W->live = 0;
    W->end = k < 0 ? 0 : job->draw[k].first_triangle + job->draw[k].triangles;
    if (k < 0 || job->draw[k].empty)
        return;
    rs = &job->draw[k].p.rs;
    phong__ctx_init(&W->ctx, &job->draw[k].p, &W->frags, W->x0 > rs->x0 ? W->x0 : rs->x0,
                    W->y0 > rs->y0 ? W->y0 : rs->y0, W->x1 < rs->x1 ? W->x1 : rs->x1,
                    W->y1 < rs->y1 ? W->y1 : rs->y1);
    W->facets.n = 0;
    W->live = W->ctx.x0 < W->ctx.x1 && W->ctx.y0 < W->ctx.y1;
}

/* Job triangle i into the tile; scan: a triangle of a part whose bins ran
 * out, drawn only when it is drawn at all and reaches the tile. */
static inline void phong__tile_triangle(phong_job *job, phong__tile_walk *W, int i, int scan) {
    const phong__job_draw *D;
    phong__poly poly;
    int b[4];
    if (i >= W->end) { /* the next draw with triangle i */
        int k = W->draw < 0 ? 0 : W->draw;
        while (i >= job->draw[k].first_triangle + job->draw[k].triangles)
            k++;
        phong__tile_switch(job, W, k);
    }
    if (!W->live)
        return;
    D = &job->draw[W->draw];
    if (!scan && job->area[i] != 0) { /* drawn unclipped: setup's result again, from its area */
        const unsigned *q = D->p.mesh->indices + 3 * (size_t)(i - D->first_triangle);
        const phong__screen_vertex *v[3];
        const phong__vertex_out *facet[3];
        int k;
        for (k = 0; k < 3; k++) {
            v[k] = &D->p.vs[q[k]].s;
            facet[k] = &D->p.vx[q[k]];
        }
        if (D->p.mode == PHONG__MODE_FLAT)
            phong__facets_push(&W->ctx, &D->p, &W->facets, facet, v, job->area[i]);
        else
            phong__raster(&W->ctx, v, job->area[i], D->p.nvary, D->p.span, NULL);
        return;
    }
    if (phong__triangle_setup(&D->p, i - D->first_triangle, &poly) != PHONG__T_DRAWN)
        return;
    if (scan && !(phong__job_box(&D->p, &poly, b) && b[0] < W->ctx.x1 && b[2] > W->ctx.x0 &&
                  b[1] < W->ctx.y1 && b[3] > W->ctx.y0))
        return;
    phong__draw_poly(&W->ctx, &D->p, &poly, &W->facets);
}

PHONGDEF phong_error phong_job_tile(phong_job *job, int tile) {
    phong__tile_walk W;
    int k;
    if (!phong__job_ready(job, 2) || tile < 0 || tile >= job->tiles_x * job->tiles_y)
        return PHONG_ERROR_INVALID_ARGUMENT;
    W.draw = -1;
    W.live = 0;
    W.end = 0;
    W.pixels = 0;
    W.x0 = tile % job->tiles_x * job->tile_w;
    W.y0 = tile / job->tiles_x * job->tile_h;
    W.x1 = W.x0 + job->tile_w < job->t->width ? W.x0 + job->tile_w : job->t->width;
    W.y1 = W.y0 + job->tile_h < job->t->height ? W.y0 + job->tile_h : job->t->height;
    for (k = 0; k < job->parts; k++) {
        const phong__part *P = &job->part[k];
        int32_t blk;
        int i;
        if (P->overflow) {
            for (i = P->first; i < P->last; i++)
                phong__tile_triangle(job, &W, i, 1);
            continue;
        }
        for (blk = P->head[tile]; blk >= 0; blk = P->blocks[blk].next)
            for (i = 0; i < P->blocks[blk].count; i++)
                phong__tile_triangle(job, &W, P->blocks[blk].tri[i], 0);
    }
    phong__tile_switch(job, &W, -1);
    job->pixels[tile] = W.pixels;
    return PHONG_OK;
}

/* The last claim of the run of runs[0..threads) with the most left, or -1
 * when every run is done. Thieves take from the back, so a run's taken
 * claims are a front and a back part, and one both ends reach is decided by
 * its flag. */
PHONG__FN int phong__steal(phong_job *job, phong__thread_run *runs) {
    for (;;) {
        int k, best = -1;
        int32_t most = 0, i;
        for (k = 0; k < job->threads; k++) {
            phong__thread_run *V = &runs[k];
            int32_t left = phong__atomic_load(&V->back) - phong__atomic_load(&V->front);
            if (left > most) {
                most = left;
                best = k;
            }
        }
        if (best < 0)
            return -1;
        i = phong__atomic_add(&runs[best].back, -1) - 1;
        if (i >= runs[best].start && phong__atomic_swap(&job->claimed[i], 1) == 0)
            return i;
    }
}

/* Why runs: bands next to each other in memory cost more on two cores than
 * on one. A core's prefetchers run on past the end of its band into the
 * next (several KB of each buffer), so each boundary between two threads'
 * bands moves lines from one core to the other and back every frame;
 * contiguous runs have one such boundary a thread, not one a band. */
PHONGDEF int phong_job_next(phong_job *job, phong_job_phase phase, int thread) {
    phong__thread_run *runs, *R;
    int32_t i = -1, base;
    if ((phase != PHONG_JOB_VERTICES && phase != PHONG_JOB_TRIANGLES && phase != PHONG_JOB_TILES) ||
        !phong__job_ready(job, (int)phase) || thread < 0 || thread >= job->threads)
        return -1;
    runs = job->run + (size_t)phase * (size_t)job->threads;
    R = &runs[thread];
    if (phong__atomic_load(&R->front) < R->end) {
        i = phong__atomic_add(&R->front, 1);
        if (i >= R->end || phong__atomic_swap(&job->claimed[i], 1) != 0)
            i = -1; /* the rest of the run went to thieves */
    }
    if (i < 0 && PHONG__STEAL)
        i = phong__steal(job, runs);
    base = (int32_t)phase * job->parts; /* claims: vertex parts, triangle parts, tiles */
    return i < 0 ? -1 : (int)(i - base);
}

PHONGDEF void phong_job_end(phong_job *job, phong_stats *stats) {
    phong_stats st;
    void *owned;
    int k, tiles;
    if (!job || job->live != PHONG__JOB_LIVE)
        return;
    job->live = 0; /* a job in the caller's memory answers nothing from now on */
    memset(&st, 0, sizeof st);
    st.triangles = job->triangles;
    for (k = 0; k < job->parts; k++) {
        const phong__part *P = &job->part[k];
        st.culled += P->st.culled;
        st.clipped += P->st.clipped;
        st.degenerate += P->st.degenerate;
        st.non_finite += P->st.non_finite;
        st.imprecise += P->st.imprecise;
    }
    tiles = job->tiles_x * job->tiles_y;
    for (k = 0; k < tiles; k++)
        st.pixels += job->pixels[k];
    phong__add_stats(stats, &st);
    phong__job_unprepare(job, job->draws);
    owned = job->owned;
    if (owned)
        PHONG_FREE(owned);
}

#ifndef PHONG_NO_STDIO
/* ---- image files ------------------------------------------------------------------ */

/* Bytes of a file name (without its directory) that file systems take: the
 * POSIX NAME_MAX of Linux, the BSDs, macOS and Windows. */
#define PHONG__NAME_MAX 255

/* "PATH.XXXXXXXX.part" for the writer's temporary file, the name (after the
 * last '/') cut where needed so that it fits PHONG__NAME_MAX. The exclusive
 * create makes it unique; the hex digits, mixed (FNV-1a) from salt, the
 * attempt, the clock and the address of a local (it differs between
 * threads), only make a collision and so a retry unlikely. NULL: no memory. */
PHONG__FN char *phong__tmp_name(const char *path, unsigned attempt, unsigned salt) {
    size_t plen = strlen(path), base = 0, i;
    char *name = (char *)PHONG_MALLOC(plen + 15);
    uint32_t h = 2166136261u;
    const void *where = &h;
    time_t now = time(NULL);
    clock_t ticks = clock();
    unsigned char b[sizeof where + sizeof now + sizeof ticks + 2 * sizeof(unsigned)];
    if (!name)
        return NULL;
    memcpy(b, &where, sizeof where);
    memcpy(b + sizeof where, &now, sizeof now);
    memcpy(b + sizeof where + sizeof now, &ticks, sizeof ticks);
    memcpy(b + sizeof where + sizeof now + sizeof ticks, &attempt, sizeof attempt);
    memcpy(b + sizeof b - sizeof salt, &salt, sizeof salt);
    for (i = 0; i < sizeof b; i++)
        h = (h ^ b[i]) * 16777619u;
    for (i = 0; i < plen; i++)
        base = path[i] == '/' ? i + 1 : base;
    if (plen - base > PHONG__NAME_MAX - 14) /* room for ".XXXXXXXX.part" */
        plen = base + PHONG__NAME_MAX - 14;
    memcpy(name, path, plen);
    name[plen] = '.';
    for (i = 0; i < 8; i++)
        name[plen + 1 + i] = "0123456789abcdef"[(h >> (28 - 4 * i)) & 15u];
    memcpy(name + plen + 9, ".part", 6);
    return name;
}

#ifdef PHONG__POSIX_IO
#ifdef PHONG__HAVE_LSTAT
#ifndef S_ISVTX
#define S_ISVTX 01000 /* POSIX's sticky bit, where strict modes hide its name */
#endif
/* Whether the kernel's protection would let the caller follow the link at
 * path (lst its lstat): a link in a sticky, world-writable directory (/tmp)
 * is followed only when the caller or the directory's owner owns it, so a
 * link another user planted there cannot redirect a write (Linux's
 * fs.protected_symlinks, the default on Debian and most systems). */
PHONG__FN int phong__link_followable(const char *path, const struct stat *lst) {
    struct stat dst;
    size_t i, cut = 0;
    char *dir;
    int ok;
    for (i = 0; path[i]; i++)
        cut = path[i] == '/' ? i : cut; /* the last '/' past the first character */
    dir = (char *)PHONG_MALLOC(cut + 2);
    if (!dir)
        return 0;
    if (cut == 0 && path[0] != '/')
        memcpy(dir, ".", 2);
    else {
        memcpy(dir, path, cut ? cut : 1);
        dir[cut ? cut : 1] = '\0';
    }
    ok = stat(dir, &dst) == 0;
    PHONG_FREE(dir);
    if (!ok)
        return 0;
    if (!(dst.st_mode & S_ISVTX) || !(dst.st_mode & S_IWOTH))
        return 1;
    return lst->st_uid == geteuid() || lst->st_uid == dst.st_uid;
}
#endif

/* Where a write to path lands: the last file of a chain of symbolic links
 * (a relative target is relative to its link's directory), so the links
 * stay links; path itself when it is no link. */
PHONG__FN phong_error phong__resolve_links(const char *path, char **out) {
    size_t n = strlen(path);
    char *cur = (char *)PHONG_MALLOC(n + 1);
    *out = NULL;
    if (!cur)
        return PHONG_ERROR_OUT_OF_MEMORY;
    memcpy(cur, path, n + 1);
#ifdef PHONG__HAVE_LSTAT
    {
        int hops;
        for (hops = 0; hops < 40; hops++) { /* 40, as Linux: past it the chain is a loop */
            struct stat st;
            char link[4096];
            ssize_t got;
            size_t dir = 0, i, len;
            char *next;
            if (lstat(cur, &st) != 0 || !S_ISLNK(st.st_mode))
                break;
            if (!phong__link_followable(cur, &st)) {
                PHONG_FREE(cur);
                errno = EACCES;
                return PHONG_ERROR_IO;
            }
            got = readlink(cur, link, sizeof link);
            if (got <= 0 || (size_t)got >= sizeof link) {
                PHONG_FREE(cur);
                if (got >= 0)
                    errno = ENAMETOOLONG;
                return PHONG_ERROR_IO;
            }
            len = (size_t)got;
            for (i = 0; link[0] != '/' && cur[i]; i++)
                dir = cur[i] == '/' ? i + 1 : dir;
            next = (char *)PHONG_MALLOC(dir + len + 1);
            if (!next) {
                PHONG_FREE(cur);
                return PHONG_ERROR_OUT_OF_MEMORY;
            }
            memcpy(next, cur, dir);
            memcpy(next + dir, link, len);
            next[dir + len] = '\0';
            PHONG_FREE(cur);
            cur = next;
        }
        if (hops == 40) {
            PHONG_FREE(cur);
            errno = ELOOP; /* the failed call's reason, as open() would give it */
            return PHONG_ERROR_IO;
        }
    }
#endif
    *out = cur;
    return PHONG_OK;
}

/* write(2) until all n bytes are out, through signals and short writes. */
PHONG__FN int phong__write_all(int fd, const unsigned char *p, size_t n) {
    while (n > 0) {
        ssize_t w = write(fd, p, n < ((size_t)1 << 30) ? n : ((size_t)1 << 30));
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return 0;
        p += w;
        n -= (size_t)w;
    }
    return 1;
}

/* Writes header and data to the open fd and closes it; 1 when all went out. */
PHONG__FN int phong__write_fd(int fd, const char *header, size_t hlen, const unsigned char *data,
                              size_t n) {
    int ok =
        phong__write_all(fd, (const unsigned char *)header, hlen) && phong__write_all(fd, data, n);
    return close(fd) == 0 && ok;
}

/* phong__write_fd to a pipe, FIFO or socket. Writing to one whose reader has
 * gone raises SIGPIPE, whose default action ends the process: a library
 * returns an error instead. The write runs with SIGPIPE blocked in this
 * thread (the signal goes to the thread that wrote), so write() fails with
 * EPIPE (PHONG_ERROR_IO); a SIGPIPE the write left pending is taken back
 * before the caller's mask returns, one pending before is left alone. */
PHONG__FN int phong__write_piped(int fd, const char *header, size_t hlen, const unsigned char *data,
                                 size_t n) {
#ifdef PHONG__SIGPIPE_GUARD
    phong__sigset pipe_set, old, pending;
    int ok, was_pending, why, sig;
    sigemptyset(&pipe_set);
    sigaddset(&pipe_set, SIGPIPE);
    was_pending = sigpending(&pending) == 0 && sigismember(&pending, SIGPIPE) == 1;
    if (phong__sigmask(PHONG__SIG_BLOCK, &pipe_set, &old) != 0)
        return phong__write_fd(fd, header, hlen, data, n);
    ok = phong__write_fd(fd, header, hlen, data, n);
    why = errno;
    if (!ok && !was_pending && sigpending(&pending) == 0 && sigismember(&pending, SIGPIPE) == 1)
        (void)sigwait(&pipe_set, &sig); /* ours: pending, so it returns at once */
    (void)phong__sigmask(PHONG__SIG_SETMASK, &old, NULL);
    errno = why;
    return ok;
#else
    return phong__write_fd(fd, header, hlen, data, n);
#endif
}

/* A regular file (or none yet) is replaced atomically: a temporary created
 * exclusively next to it, with the old file's permissions, then renamed over
 * it. A device or FIFO cannot be replaced, so it is written in place. Links
 * are followed first. */
PHONG__FN phong_error phong__write_file(const char *path, const char *header, size_t hlen,
                                        const unsigned char *data, size_t n) {
    char *target, *tmp = NULL;
    struct stat st;
    int fd = -1, ok, exists;
    unsigned attempt;
    phong_error e;
    if (!path || !*path)
        return PHONG_ERROR_INVALID_ARGUMENT;
    if ((e = phong__resolve_links(path, &target)) != PHONG_OK)
        return e;
    exists = stat(target, &st) == 0;
    if (exists && !S_ISREG(st.st_mode)) {
        do
            fd = open(target, O_WRONLY | O_NOCTTY);
        while (fd < 0 && errno == EINTR);
        PHONG_FREE(target);
        if (fd < 0)
            return PHONG_ERROR_IO;
        return phong__write_piped(fd, header, hlen, data, n) ? PHONG_OK : PHONG_ERROR_IO;
    }
    for (attempt = 0; attempt < 100 && fd < 0; attempt++) {
        if (tmp)
            PHONG_FREE(tmp);
        tmp = phong__tmp_name(target, attempt, (unsigned)getpid());
        if (!tmp)
            break;
        fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOCTTY, 0666);
        if (fd < 0 && errno != EEXIST && errno != EINTR)
            break; /* the directory is missing or not writable: no point retrying */
    }
    e = tmp ? PHONG_ERROR_IO : PHONG_ERROR_OUT_OF_MEMORY;
#ifdef PHONG__HAVE_FCHMOD
    if (fd >= 0 && exists) /* the replacement keeps the file's permissions (0600 stays 0600) */
        (void)fchmod(fd, st.st_mode & 07777);
#endif
    ok = fd >= 0 && phong__write_fd(fd, header, hlen, data, n);
    if (ok && rename(tmp, target) != 0)
        ok = 0;
    if (!ok && fd >= 0) {
        int why = errno; /* the failed call's reason, for the caller */
        unlink(tmp);     /* ours: created exclusively above */
        errno = why;
    }
    if (tmp)
        PHONG_FREE(tmp);
    PHONG_FREE(target);
    return ok ? PHONG_OK : e;
}
#else
/* ISO C has no exclusive create before C11's "x" mode (and Windows' CRT has
 * it only in the UCRT); without it a name seen not to exist is taken. */
PHONG__FN FILE *phong__fopen_new(const char *name) {
#if defined(_WIN32) && ((defined(_MSC_VER) && _MSC_VER >= 1900) || defined(_UCRT))
#define PHONG__FOPEN_X 1
#elif !defined(_WIN32) && ((defined(__STDC_VERSION__) && __STDC_VERSION__ >= 201112L) || \
                           (defined(__cplusplus) && __cplusplus >= 201703L))
#define PHONG__FOPEN_X 1
#endif
#ifdef PHONG__FOPEN_X
    return fopen(name, "wbx");
#else
    FILE *f = fopen(name, "rb");
    if (f) {
        fclose(f);
        return NULL;
    }
    return fopen(name, "wb");
#endif
}

/* Writes through a temporary file renamed into place: never a partial `path`. */
PHONG__FN phong_error phong__write_file(const char *path, const char *header, size_t hlen,
                                        const unsigned char *data, size_t n) {
    char *tmp = NULL;
    FILE *f = NULL;
    unsigned attempt;
    int ok;
    if (!path || !*path)
        return PHONG_ERROR_INVALID_ARGUMENT;
    for (attempt = 0; attempt < 16 && !f; attempt++) {
        if (tmp)
            PHONG_FREE(tmp);
        if (!(tmp = phong__tmp_name(path, attempt, 0u)))
            return PHONG_ERROR_OUT_OF_MEMORY;
        f = phong__fopen_new(tmp);
    }
    ok = f && fwrite(header, 1, hlen, f) == hlen && fwrite(data, 1, n, f) == n;
    ok = f && fclose(f) == 0 && ok;
#ifdef _WIN32
    if (ok && rename(tmp, path) != 0) /* Windows' rename does not replace a file */
        ok = remove(path) == 0 && rename(tmp, path) == 0;
#else
    ok = ok && rename(tmp, path) == 0;
#endif
    if (!ok && f) {
        int why = errno;
        remove(tmp);
        errno = why;
    }
    PHONG_FREE(tmp);
    return ok ? PHONG_OK : PHONG_ERROR_IO;
}
#endif

PHONGDEF phong_error phong_write_bytes(const char *path, const void *data, size_t n) {
    if (!data && n)
        return PHONG_ERROR_INVALID_ARGUMENT;
    return phong__write_file(path, "", 0, (const unsigned char *)data, n);
}

PHONGDEF phong_error phong_write_ppm_rgb8(const char *path, const unsigned char *rgb, int width,
                                          int height) {
    char hdr[64];
    int hl;
    if (!rgb || !phong__size_ok(width, height))
        return rgb ? PHONG_ERROR_BAD_SIZE : PHONG_ERROR_INVALID_ARGUMENT;
    hl = snprintf(hdr, sizeof hdr, "P6\n%d %d\n255\n", width, height);
    return phong__write_file(path, hdr, (size_t)hl, rgb, (size_t)width * (size_t)height * 3);
}

PHONGDEF phong_error phong_write_ppm(const char *path, const phong_target *t) {
    size_t n, i;
    unsigned char *buf;
    phong_error e;
    if (!t || (!t->rgb && !t->rgba8))
        return PHONG_ERROR_INVALID_ARGUMENT;
    if (!phong__size_ok(t->width, t->height))
        return PHONG_ERROR_BAD_SIZE;
    n = (size_t)t->width * (size_t)t->height;
    buf = (unsigned char *)PHONG_MALLOC(n * 3);
    if (!buf)
        return PHONG_ERROR_OUT_OF_MEMORY;
    for (i = 0; i < n; i++) {
        int k;
        for (k = 0; k < 3; k++)
            buf[3 * i + (size_t)k] = t->rgba8 ? t->rgba8[4 * i + (size_t)k]
                                              : phong__to8(t->rgb[3 * i + (size_t)k], t->srgb);
    }
    e = phong_write_ppm_rgb8(path, buf, t->width, t->height);
    PHONG_FREE(buf);
    return e;
}

PHONGDEF phong_error phong_write_pfm(const char *path, const phong_target *t) {
    char hdr[64];
    int hl, x, y, k;
    size_t n;
    unsigned char *buf;
    phong_error e;
    if (!t || !t->rgb)
        return PHONG_ERROR_INVALID_ARGUMENT;
    if (!phong__size_ok(t->width, t->height))
        return PHONG_ERROR_BAD_SIZE;
    n = (size_t)t->width * (size_t)t->height;
    buf = (unsigned char *)PHONG_MALLOC(n * 12);
    if (!buf)
        return PHONG_ERROR_OUT_OF_MEMORY;
    /* little-endian (negative scale), rows bottom to top */
    for (y = 0; y < t->height; y++)
        for (x = 0; x < t->width * 3; x++) {
            float v = t->rgb[(size_t)(t->height - 1 - y) * (size_t)t->width * 3 + (size_t)x];
            uint32_t u;
            unsigned char *o = buf + ((size_t)y * (size_t)t->width * 3 + (size_t)x) * 4;
            memcpy(&u, &v, 4);
            for (k = 0; k < 4; k++)
                o[k] = (unsigned char)(u >> (8 * k));
        }
    hl = snprintf(hdr, sizeof hdr, "PF\n%d %d\n-1.0\n", t->width, t->height);
    e = phong__write_file(path, hdr, (size_t)hl, buf, n * 12);
    PHONG_FREE(buf);
    return e;
}

/* Next header integer of a PPM, skipping white space and # comments. */
PHONG__FN int phong__ppm_int(FILE *f, long *out) {
    int ch;
    long v = 0, digits = 0;
    for (;;) {
        ch = fgetc(f);
        if (ch == '#') {
            while (ch != '\n' && ch != EOF)
                ch = fgetc(f);
        } else if (ch != ' ' && ch != '\t' && ch != '\n' && ch != '\r') {
            break;
        }
    }
    while (ch >= '0' && ch <= '9') {
        if (v > 100000000L)
            return 0;
        v = v * 10 + (ch - '0');
        digits++;
        ch = fgetc(f);
    }
    if (!digits || (ch != ' ' && ch != '\t' && ch != '\n' && ch != '\r'))
        return 0;
    *out = v;
    return 1;
}

PHONGDEF phong_error phong_read_ppm(const char *path, unsigned char **rgb, int *width,
                                    int *height) {
    FILE *f;
    long w, h, maxv;
    size_t n;
    unsigned char *buf;
    if (!path || !rgb || !width || !height)
        return PHONG_ERROR_INVALID_ARGUMENT;
    *rgb = NULL;
    f = fopen(path, "rb");
    if (!f)
        return PHONG_ERROR_IO;
    if (fgetc(f) != 'P' || fgetc(f) != '6' || !phong__ppm_int(f, &w) || !phong__ppm_int(f, &h) ||
        !phong__ppm_int(f, &maxv) || maxv != 255) {
        int io = ferror(f) != 0; /* a directory, say: it opens, but cannot be read */
        fclose(f);
        return io ? PHONG_ERROR_IO : PHONG_ERROR_FORMAT;
    }
    if (w <= 0 || h <= 0 || w > PHONG_MAX_TARGET_SIZE || h > PHONG_MAX_TARGET_SIZE) {
        fclose(f);
        return PHONG_ERROR_BAD_SIZE;
    }
    n = (size_t)w * (size_t)h * 3;
    buf = (unsigned char *)PHONG_MALLOC(n);
    if (!buf) {
        fclose(f);
        return PHONG_ERROR_OUT_OF_MEMORY;
    }
    if (fread(buf, 1, n, f) != n) {
        int io = ferror(f) != 0;
        PHONG_FREE(buf);
        fclose(f);
        return io ? PHONG_ERROR_IO : PHONG_ERROR_FORMAT;
    }
    fclose(f);
    *rgb = buf;
    *width = (int)w;
    *height = (int)h;
    return PHONG_OK;
}

/* phong_read_text; with nul_line, the line of a NUL goes there (1-based,
 * else 0) and not into msg. */
PHONG__FN phong_error phong__read_text(const char *path, size_t max_bytes, char **text, size_t *len,
                                       char *msg, size_t msg_size, unsigned long *nul_line) {
    /* At most max_bytes + 1 bytes are ever read: one past the limit tells a
     * file of exactly max_bytes (accepted) from a longer one or an endless
     * device such as /dev/zero (refused without reading on). */
    size_t limit = max_bytes < SIZE_MAX ? max_bytes + 1 : SIZE_MAX;
    FILE *f;
    char *buf = NULL;
    size_t n = 0, cap = 0, got;
    if (!path || !text || !len || (!msg && msg_size)) {
        if (text)
            *text = NULL;
        return PHONG_ERROR_INVALID_ARGUMENT;
    }
    *text = NULL;
    *len = 0;
    f = fopen(path, "rb");
    if (!f) {
        snprintf(msg, msg_size, "cannot open the file");
        return PHONG_ERROR_IO;
    }
    do {
        if (n == cap) {
            char *nb;
            size_t ncap =
                cap ? (cap <= limit / 2 ? cap * 2 : limit) : (limit < 65536 ? limit : 65536);
            nb = (char *)PHONG_MALLOC(ncap);
            if (nb && n)
                memcpy(nb, buf, n);
            PHONG_FREE(buf);
            if (!nb) {
                fclose(f);
                snprintf(msg, msg_size, "out of memory");
                return PHONG_ERROR_OUT_OF_MEMORY;
            }
            buf = nb;
            cap = ncap;
        }
        got = fread(buf + n, 1, cap - n, f);
        if (got > 0 && memchr(buf + n, '\0', got)) { /* binary: refused at its first NUL */
            const char *z = (const char *)memchr(buf + n, '\0', got), *c;
            unsigned long line = 1;
            for (c = buf; c < z; c++)
                line += *c == '\n';
            PHONG_FREE(buf);
            fclose(f);
            if (nul_line) {
                *nul_line = line;
                snprintf(msg, msg_size, "a NUL byte: not a text file");
            } else
                snprintf(msg, msg_size, "line %lu: a NUL byte: not a text file", line);
            return PHONG_ERROR_FORMAT;
        }
        n += got;
    } while (got > 0 && n < limit);
    if (n > max_bytes || ferror(f)) {
        int too_big = n > max_bytes;
        PHONG_FREE(buf);
        fclose(f);
        if (too_big)
            snprintf(msg, msg_size, "file larger than %lu bytes", (unsigned long)max_bytes);
        else
            snprintf(msg, msg_size, "read error");
        return too_big ? PHONG_ERROR_BAD_SIZE : PHONG_ERROR_IO;
    }
    fclose(f);
    *text = buf;
    *len = n;
    return PHONG_OK;
}

PHONGDEF phong_error phong_read_text(const char *path, size_t max_bytes, char **text, size_t *len,
                                     char *msg, size_t msg_size) {
    return phong__read_text(path, max_bytes, text, len, msg, msg_size, NULL);
}

#ifndef PHONG_NO_PNG
/* ---- PNG files ------------------------------------------------------------------
 * 8 bits a channel, no interlace. Each row takes the filter (none, sub, up,
 * average, Paeth) whose bytes, read as signed, sum smallest in magnitude (the
 * usual encoders' rule), and the rows are deflated (RFC 1951) as LZ77 over
 * a 32 KB window, matches found through hash chains with one step of lazy
 * matching, in blocks with their own Huffman codes; data that does not shrink
 * is stored instead. CRC-32 (ISO 3309, as PNG specifies) guards each chunk,
 * Adler-32 the zlib stream. Made in memory, written by phong__write_file like
 * every other image. */

/* The PNG file being made: its memory (sized up front, exactly), the CRC
 * table and the running sums. */
typedef struct phong__png {
    unsigned char *buf;
    size_t n, cap;
    uint32_t table[256];
    uint32_t crc, adler_a, adler_b;
} phong__png;

PHONG__FN void phong__png_raw(phong__png *o, const unsigned char *p, size_t n) {
    if (n > o->cap - o->n)
        n = o->cap - o->n;  /* cannot happen: the size is worked out first */
    if (p != o->buf + o->n) /* the deflated stream is made in place */
        memcpy(o->buf + o->n, p, n);
    o->n += n;
}

/* Bytes of the current chunk: into the file and into its CRC (reflected
 * polynomial 0xEDB88320). */
PHONG__FN void phong__png_put(phong__png *o, const unsigned char *p, size_t n) {
    size_t i;
    phong__png_raw(o, p, n);
    for (i = 0; i < n; i++)
        o->crc = o->table[(o->crc ^ p[i]) & 0xFFu] ^ (o->crc >> 8);
}

PHONG__FN void phong__png_be32(unsigned char *b, uint32_t v) {
    b[0] = (unsigned char)(v >> 24);
    b[1] = (unsigned char)(v >> 16);
    b[2] = (unsigned char)(v >> 8);
    b[3] = (unsigned char)v;
}

/* A chunk: its length, then type and data under the CRC, then the CRC. */
PHONG__FN void phong__png_begin(phong__png *o, const char *type, uint32_t length) {
    unsigned char b[4];
    phong__png_be32(b, length);
    phong__png_raw(o, b, 4);
    o->crc = 0xFFFFFFFFu;
    phong__png_put(o, (const unsigned char *)type, 4);
}

PHONG__FN void phong__png_end(phong__png *o) {
    unsigned char b[4];
    phong__png_be32(b, o->crc ^ 0xFFFFFFFFu);
    phong__png_raw(o, b, 4);
}

/* The uncompressed data into the Adler-32 sums (mod 65521; 5552 bytes is
 * the most that cannot overflow 32 bits between reductions). */
PHONG__FN void phong__png_sum(phong__png *o, const unsigned char *p, size_t n) {
    size_t i = 0;
    while (i < n) {
        size_t end = i + 5552 < n ? i + 5552 : n;
        for (; i < end; i++) {
            o->adler_a += p[i];
            o->adler_b += o->adler_a;
        }
        o->adler_a %= 65521u;
        o->adler_b %= 65521u;
    }
}

/* ---- deflate: LZ77 and Huffman codes (RFC 1951) ---- */
#define PHONG__DEFL_WINDOW 32768
#define PHONG__DEFL_SYMS   32768 /* symbols a block */
#define PHONG__DEFL_CHAIN  128   /* candidates tried a position */
#define PHONG__DEFL_NICE   128   /* a match this long is taken at once */
#define PHONG__DEFL_LAZY   16    /* a shorter one waits to see the next position's */
#define PHONG__DEFL_GOOD   8     /* past one this long, the next position tries a quarter */

typedef struct phong__deflate {
    unsigned char *out;
    size_t n, cap;
    uint64_t acc;
    int bits, full;
    size_t ins;                       /* the next position to enter the chains */
    int32_t head[PHONG__DEFL_WINDOW]; /* newest position of each hash */
    int32_t prev[PHONG__DEFL_WINDOW]; /* the one before it, by position mod the window */
    uint16_t len[PHONG__DEFL_SYMS];   /* a literal's byte, or a match's length */
    uint16_t dist[PHONG__DEFL_SYMS];  /* 0 for a literal, else the match's distance */
    int nsym;
    uint32_t lfreq[286], dfreq[30];
} phong__deflate;

static const uint16_t phong__defl_lbase[29] = {3,  4,  5,  6,   7,   8,   9,   10,  11, 13,
                                               15, 17, 19, 23,  27,  31,  35,  43,  51, 59,
                                               67, 83, 99, 115, 131, 163, 195, 227, 258};
static const unsigned char phong__defl_lextra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                                     2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
static const uint16_t phong__defl_dbase[30] = {
    1,   2,   3,   4,   5,   7,    9,    13,   17,   25,   33,   49,   65,    97,    129,
    193, 257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
static const unsigned char phong__defl_dextra[30] = {0, 0, 0,  0,  1,  1,  2,  2,  3,  3,
                                                     4, 4, 5,  5,  6,  6,  7,  7,  8,  8,
                                                     9, 9, 10, 10, 11, 11, 12, 12, 13, 13};

/* The code (0-based from 257) of a match length, and of a distance. */
static inline int phong__defl_log2(unsigned v) { /* floor, v > 0 */
    int b = 0;
    while (v >>= 1)
        b++;
    return b;
}
static inline int phong__defl_lcode(int len) { /* 3..258: codes of 4 lengths each past 10 */
    int e, m = len - 3;
    if (len == 258)
        return 28;
    if (m < 8)
        return m;
    e = phong__defl_log2((unsigned)m) - 2; /* extra bits */
    return 4 * e + 4 + ((m >> e) & 3);
}
static inline int phong__defl_dcode(int d) { /* 1..32768: two codes a power of two past 4 */
    int b, m = d - 1;
    if (m < 4)
        return m;
    b = phong__defl_log2((unsigned)m);
    return 2 * b + ((m >> (b - 1)) & 1);
}

/* n bits of v, least significant first; past the buffer's end only `full`. */
static inline void phong__defl_put(phong__deflate *D, uint32_t v, int n) {
    D->acc |= (uint64_t)v << D->bits;
    D->bits += n;
    while (D->bits >= 8) {
        if (D->n < D->cap)
            D->out[D->n++] = (unsigned char)D->acc;
        else
            D->full = 1;
        D->acc >>= 8;
        D->bits -= 8;
    }
}

/* Huffman code lengths for n symbols of the given frequencies, none over
 * limit: the two lightest trees merged (the lower index first on a tie)
 * until one is left; if it is too deep, the frequencies are halved (never
 * to 0) and the code built again. At least two symbols get a code, so
 * every code is complete. */
PHONG__FN void phong__huff_lengths(const uint32_t *freq, int n, int limit, unsigned char *len) {
    uint32_t f[286], w[2 * 286];
    int parent[2 * 286], leaf[286], i, used = 0;
    unsigned char alive[2 * 286];
    for (i = 0; i < n; i++)
        used += (f[i] = freq[i]) != 0;
    for (i = 0; i < n && used < 2; i++)
        if (!f[i]) {
            f[i] = 1;
            used++;
        }
    for (;;) {
        int nodes = 0, m, deepest = 0;
        for (i = 0; i < n; i++) {
            leaf[i] = f[i] ? nodes : -1;
            if (f[i]) {
                w[nodes] = f[i];
                parent[nodes] = -1;
                alive[nodes++] = 1;
            }
        }
        for (m = nodes; m < 2 * nodes - 1; m++) {
            int a = -1, b = -1, j;
            for (j = 0; j < m; j++) {
                if (!alive[j])
                    continue;
                if (a < 0 || w[j] < w[a]) {
                    b = a;
                    a = j;
                } else if (b < 0 || w[j] < w[b]) {
                    b = j;
                }
            }
            w[m] = w[a] + w[b];
            parent[m] = -1;
            alive[m] = 1;
            alive[a] = alive[b] = 0;
            parent[a] = parent[b] = m;
        }
        for (i = 0; i < n; i++) {
            int d = 0, k = leaf[i];
            while (k >= 0 && parent[k] >= 0) {
                k = parent[k];
                d++;
            }
            len[i] = (unsigned char)d;
            deepest = d > deepest ? d : deepest;
        }
        if (deepest <= limit)
            return;
        for (i = 0; i < n; i++)
            if (f[i])
                f[i] = (f[i] >> 1) + 1;
    }
}

/* The canonical codes of the lengths (RFC 1951 3.2.2), bit-reversed: the
 * writer puts bits least significant first, a code most significant first. */
PHONG__FN void phong__huff_codes(const unsigned char *len, int n, uint16_t *code) {
    int count[16], next[16], i, c = 0;
    memset(count, 0, sizeof count);
    for (i = 0; i < n; i++)
        count[len[i]]++;
    count[0] = 0;
    for (i = 1; i < 16; i++) {
        c = (c + count[i - 1]) << 1;
        next[i] = c;
    }
    for (i = 0; i < n; i++) {
        unsigned v = len[i] ? (unsigned)next[len[i]]++ : 0u, r = 0;
        int k;
        for (k = 0; k < len[i]; k++, v >>= 1)
            r = (r << 1) | (v & 1u);
        code[i] = (uint16_t)r;
    }
}

/* The block of the symbols gathered so far, with its own codes: the code
 * lengths run-length coded (16: repeat the last 3-6 times, 17 and 18: 3-10
 * and 11-138 zeros) under a code of their own. */
PHONG__FN void phong__defl_block(phong__deflate *D, int last) {
    static const unsigned char order[19] = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                            11, 4,  12, 3, 13, 2, 14, 1, 15};
    unsigned char all[286 + 30], rs[286 + 30], rx[286 + 30], cl[19];
    uint16_t lcode[286], dcode[30], ccode[19];
    uint32_t cfreq[19];
    int nlit = 286, ndist = 30, ncl = 19, nr = 0, i, k;
    D->lfreq[256]++; /* the end of the block */
    phong__huff_lengths(D->lfreq, 286, 15, all);
    phong__huff_lengths(D->dfreq, 30, 15, all + 286);
    while (nlit > 257 && !all[nlit - 1])
        nlit--;
    while (ndist > 1 && !all[286 + ndist - 1])
        ndist--;
    memmove(all + nlit, all + 286, (size_t)ndist);
    phong__huff_codes(all, nlit, lcode);
    phong__huff_codes(all + nlit, ndist, dcode);
    memset(cfreq, 0, sizeof cfreq);
    for (i = 0; i < nlit + ndist; i += k) {
        const unsigned char v = all[i];
        for (k = 1; i + k < nlit + ndist && all[i + k] == v; k++) {
        }
        if (v == 0 && k >= 11) {
            k = k < 138 ? k : 138;
            rs[nr] = 18, rx[nr++] = (unsigned char)(k - 11);
        } else if (v == 0 && k >= 3) {
            rs[nr] = 17, rx[nr++] = (unsigned char)(k - 3);
        } else if (v != 0 && k >= 4) {
            k = k < 7 ? k : 7; /* the value once, then 16 for 3-6 more */
            rs[nr] = v, rx[nr++] = 0;
            rs[nr] = 16, rx[nr++] = (unsigned char)(k - 4);
        } else {
            k = 1;
            rs[nr] = v, rx[nr++] = 0;
        }
    }
    for (i = 0; i < nr; i++)
        cfreq[rs[i]]++;
    phong__huff_lengths(cfreq, 19, 7, cl);
    phong__huff_codes(cl, 19, ccode);
    while (ncl > 4 && !cl[order[ncl - 1]])
        ncl--;
    phong__defl_put(D, (uint32_t)last, 1);
    phong__defl_put(D, 2u, 2); /* dynamic codes */
    phong__defl_put(D, (uint32_t)(nlit - 257), 5);
    phong__defl_put(D, (uint32_t)(ndist - 1), 5);
    phong__defl_put(D, (uint32_t)(ncl - 4), 4);
    for (i = 0; i < ncl; i++)
        phong__defl_put(D, cl[order[i]], 3);
    for (i = 0; i < nr; i++) {
        phong__defl_put(D, ccode[rs[i]], cl[rs[i]]);
        if (rs[i] >= 16)
            phong__defl_put(D, rx[i], rs[i] == 16 ? 2 : rs[i] == 17 ? 3 : 7);
    }
    for (i = 0; i < D->nsym; i++) {
        const int v = D->len[i], d = D->dist[i];
        if (!d) {
            phong__defl_put(D, lcode[v], all[v]);
        } else {
            const int lc = phong__defl_lcode(v), dc = phong__defl_dcode(d);
            phong__defl_put(D, lcode[257 + lc], all[257 + lc]);
            phong__defl_put(D, (uint32_t)(v - phong__defl_lbase[lc]), phong__defl_lextra[lc]);
            phong__defl_put(D, dcode[dc], all[nlit + dc]);
            phong__defl_put(D, (uint32_t)(d - phong__defl_dbase[dc]), phong__defl_dextra[dc]);
        }
    }
    phong__defl_put(D, lcode[256], all[256]);
    D->nsym = 0;
    memset(D->lfreq, 0, sizeof D->lfreq);
    memset(D->dfreq, 0, sizeof D->dfreq);
}

/* How many of the first `most` bytes of a and b agree (eight at a time
 * where the byte order lets the lowest differing byte be found by its bits). */
static inline size_t phong__defl_common(const unsigned char *a, const unsigned char *b,
                                        size_t most) {
    size_t l = 0;
#if (defined(__GNUC__) || defined(__clang__)) && defined(__BYTE_ORDER__) && \
    __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    for (; l + 8 <= most; l += 8) {
        uint64_t x, y;
        memcpy(&x, a + l, 8);
        memcpy(&y, b + l, 8);
        if (x != y)
            return l + (size_t)(__builtin_ctzll(x ^ y) >> 3);
    }
#endif
    while (l < most && a[l] == b[l])
        l++;
    return l;
}

static inline uint32_t phong__defl_hash(const unsigned char *p) {
    return (((uint32_t)p[0] << 10) ^ ((uint32_t)p[1] << 5) ^ p[2]) & (PHONG__DEFL_WINDOW - 1);
}

/* The longest match for position i among the chained earlier positions (at
 * least 3 bytes, else 0; `chain` candidates at most), its distance in *dist;
 * enters every position before i into the chains first. */
PHONG__FN int phong__defl_match(phong__deflate *D, const unsigned char *in, size_t n, size_t i,
                                int chain, int *dist) {
    const size_t most = n - i < 258 ? n - i : 258;
    int32_t c;
    int best = 2;
    for (; D->ins < i && D->ins + 3 <= n; D->ins++) {
        const uint32_t h = phong__defl_hash(in + D->ins);
        D->prev[D->ins & (PHONG__DEFL_WINDOW - 1)] = D->head[h];
        D->head[h] = (int32_t)D->ins;
    }
    if (most < 3)
        return 0;
    c = D->head[phong__defl_hash(in + i)];
    while (c >= 0 && i - (size_t)c <= PHONG__DEFL_WINDOW && chain-- > 0) {
        const unsigned char *a = in + c, *b = in + i;
        int32_t next;
        if (a[best] == b[best] && a[0] == b[0] && a[1] == b[1]) {
            const size_t l = phong__defl_common(a, b, most);
            if ((int)l > best) {
                best = (int)l;
                *dist = (int)(i - (size_t)c);
                if (l >= most || l >= PHONG__DEFL_NICE)
                    break;
            }
        }
        next = D->prev[c & (PHONG__DEFL_WINDOW - 1)];
        if (next >= c) /* the slot was taken by a newer position: the chain ends */
            break;
        c = next;
    }
    return best >= 3 ? best : 0;
}

static inline void phong__defl_symbol(phong__deflate *D, int v, int d) {
    D->len[D->nsym] = (uint16_t)v;
    D->dist[D->nsym++] = (uint16_t)d;
    if (d) {
        D->lfreq[257 + phong__defl_lcode(v)]++;
        D->dfreq[phong__defl_dcode(d)]++;
    } else {
        D->lfreq[v]++;
    }
}

/* in[0 .. n) deflated into D->out; D->full when it did not fit. */
PHONG__FN void phong__deflate_all(phong__deflate *D, const unsigned char *in, size_t n) {
    size_t i = 0;
    int k;
    for (k = 0; k < PHONG__DEFL_WINDOW; k++)
        D->head[k] = -1;
    while (i < n && !D->full) {
        int d = 0, len = phong__defl_match(D, in, n, i, PHONG__DEFL_CHAIN, &d);
        if (len && len < PHONG__DEFL_LAZY && i + 1 < n) { /* one step lazy: a longer one next? */
            int d2 = 0, len2 = phong__defl_match(D, in, n, i + 1,
                                                 len >= PHONG__DEFL_GOOD ? PHONG__DEFL_CHAIN / 4
                                                                         : PHONG__DEFL_CHAIN,
                                                 &d2);
            if (len2 > len) {
                phong__defl_symbol(D, in[i++], 0);
                len = len2;
                d = d2;
            }
        }
        if (D->nsym >= PHONG__DEFL_SYMS - 1)
            phong__defl_block(D, 0);
        if (len) {
            phong__defl_symbol(D, len, d);
            i += (size_t)len;
        } else {
            phong__defl_symbol(D, in[i++], 0);
        }
        if (D->nsym >= PHONG__DEFL_SYMS - 1)
            phong__defl_block(D, 0);
    }
    phong__defl_block(D, 1);
    if (D->bits)
        phong__defl_put(D, 0u, 8 - D->bits);
}

/* a + b - c's nearest of a, b, c (ties to a, then b): the Paeth predictor. */
static inline int phong__paeth(int a, int b, int c) {
    const int pa = b > c ? b - c : c - b, pb = a > c ? a - c : c - a; /* |p - a|, |p - b| */
    const int pc = a + b > 2 * c ? a + b - 2 * c : 2 * c - a - b;     /* |p - c| */
    const int bc = pb <= pc ? b : c;
    return pa <= pb && pa <= pc ? a : bc;
}

/* The rows of w pixels (the first bpp of each pixel's ch bytes), each with
 * its filter byte and its bytes filtered, into out; work has room for 7
 * rows (the row, the one above, the five filtered forms). */
PHONG__FN void phong__png_filter(const unsigned char *px, int w, int h, int ch, int bpp,
                                 unsigned char *out, unsigned char *work) {
    const size_t rb = (size_t)bpp * (size_t)w, b = (size_t)bpp;
    unsigned char *cur = work, *up = work + rb, *f[5];
    int y, x, t;
    for (t = 0; t < 5; t++)
        f[t] = work + (size_t)(2 + t) * rb;
    memset(up, 0, rb); /* the row above the first is zeros */
    for (y = 0; y < h; y++, out += 1 + rb) {
        const unsigned char *src = px + (size_t)y * (size_t)w * (size_t)ch;
        unsigned long sum[5] = {0, 0, 0, 0, 0}, best;
        unsigned char *tmp;
        size_t i;
        int pick = 0;
        for (x = 0; x < w; x++)
            memcpy(cur + (size_t)x * b, src + (size_t)x * (size_t)ch, b);
        for (i = 0; i < b; i++) { /* the first pixel: left and upper left are 0 */
            f[1][i] = cur[i];
            f[2][i] = (unsigned char)(cur[i] - up[i]);
            f[3][i] = (unsigned char)(cur[i] - (up[i] >> 1));
            f[4][i] = f[2][i]; /* Paeth of (0, u, 0) is u */
        }
        for (i = b; i < rb; i++) {
            const int l = cur[i - b], u = up[i], ul = up[i - b];
            f[1][i] = (unsigned char)(cur[i] - l);
            f[2][i] = (unsigned char)(cur[i] - u);
            f[3][i] = (unsigned char)(cur[i] - ((l + u) >> 1));
            f[4][i] = (unsigned char)(cur[i] - phong__paeth(l, u, ul));
        }
        memcpy(f[0], cur, rb);
        for (t = 0; t < 5; t++)
            for (i = 0; i < rb; i++) { /* the bytes as signed, in magnitude */
                const int v = (signed char)f[t][i];
                sum[t] += (unsigned long)(v < 0 ? -v : v);
            }
        best = sum[0];
        for (t = 1; t < 5; t++)
            if (sum[t] < best) {
                best = sum[t];
                pick = t;
            }
        out[0] = (unsigned char)pick;
        memcpy(out + 1, f[pick], rb);
        tmp = up;
        up = cur;
        cur = tmp;
    }
}


#define PHONG__PNG_BLOCK 65535u /* the largest stored deflate block */

/* The size of raw bytes in stored blocks, their 5-byte heads included. */
static inline size_t phong__png_stored_size(size_t raw) {
    return raw + 5u * ((raw + PHONG__PNG_BLOCK - 1) / PHONG__PNG_BLOCK);
}

/* The IDAT chunk: zlib header, the filtered rows f (raw bytes) as the
 * deflate stream z (zn bytes), or in stored blocks when z is NULL, then
 * their Adler-32. */
PHONG__FN void phong__png_idat(phong__png *o, const unsigned char *f, size_t raw,
                               const unsigned char *z, size_t zn) {
    static const unsigned char zhead[2] = {0x78, 0x9C}; /* deflate, 32K window, no dict */
    size_t done = 0;
    unsigned char b[5];
    o->adler_a = 1;
    o->adler_b = 0;
    phong__png_begin(o, "IDAT", (uint32_t)(2u + (z ? zn : phong__png_stored_size(raw)) + 4u));
    phong__png_put(o, zhead, 2);
    if (z)
        phong__png_put(o, z, zn);
    while (!z && done < raw) { /* stored blocks: BFINAL, BTYPE 00, LEN, ~LEN, the bytes */
        const size_t block = raw - done < PHONG__PNG_BLOCK ? raw - done : PHONG__PNG_BLOCK;
        b[0] = (unsigned char)(done + block == raw);
        b[1] = (unsigned char)(block & 0xFFu);
        b[2] = (unsigned char)(block >> 8);
        b[3] = (unsigned char)(~block & 0xFFu);
        b[4] = (unsigned char)((~block >> 8) & 0xFFu);
        phong__png_put(o, b, 5);
        phong__png_put(o, f + done, block);
        done += block;
    }
    phong__png_sum(o, f, raw);
    phong__png_be32(b, (o->adler_b << 16) | o->adler_a);
    phong__png_put(o, b, 4);
    phong__png_end(o);
}

/* 1 when some pixel of n RGBA pixels has an alpha other than 255. */
PHONG__FN int phong__png_has_alpha(const unsigned char *rgba, size_t n) {
    size_t i;
    for (i = 0; i < n; i++)
        if (rgba[4 * i + 3] != 255)
            return 1;
    return 0;
}

PHONGDEF phong_error phong_write_png_pixels(const char *path, const unsigned char *pixels,
                                            int width, int height, int channels) {
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
    unsigned char ihdr[13], *f, *rows;
    size_t raw, n, zn = 0;
    uint32_t k, v, j;
    int bpp;
    phong__png o;
    phong__deflate *D;
    phong_error e;
    if (!pixels || (channels != 3 && channels != 4))
        return PHONG_ERROR_INVALID_ARGUMENT;
    if (!phong__size_ok(width, height)) /* the IDAT length stays far below 2^31 */
        return PHONG_ERROR_BAD_SIZE;
    n = (size_t)width * (size_t)height;
    bpp = channels == 4 && phong__png_has_alpha(pixels, n) ? 4 : 3;
    raw = (size_t)height * (1u + (size_t)bpp * (size_t)width);
    memset(&o, 0, sizeof o);
    /* signature, IHDR, IDAT (zlib head, the stream at most stored, Adler-32), IEND */
    o.cap = 8u + 25u + 12u + 2u + phong__png_stored_size(raw) + 4u + 12u;
    o.buf = (unsigned char *)PHONG_MALLOC(o.cap);
    f = (unsigned char *)PHONG_MALLOC(raw);
    rows = (unsigned char *)PHONG_MALLOC(7u * 4u * (size_t)width);
    D = (phong__deflate *)PHONG_MALLOC(sizeof *D);
    if (!o.buf || !f || !rows || !D) {
        PHONG_FREE(o.buf);
        PHONG_FREE(f);
        PHONG_FREE(rows);
        PHONG_FREE(D);
        return PHONG_ERROR_OUT_OF_MEMORY;
    }
    for (k = 0; k < 256; k++) {
        for (v = k, j = 0; j < 8; j++)
            v = (v & 1u) ? 0xEDB88320u ^ (v >> 1) : v >> 1;
        o.table[k] = v;
    }
    phong__png_filter(pixels, width, height, channels, bpp, f, rows);
    PHONG_FREE(rows);
    /* the stream goes where the file's stored blocks would: past the IDAT head */
    memset(D, 0, sizeof *D);
    D->out = o.buf + 8u + 25u + 8u + 2u;
    D->cap = phong__png_stored_size(raw);
    phong__deflate_all(D, f, raw);
    zn = D->full ? 0 : D->n;
    phong__png_raw(&o, sig, 8);
    phong__png_be32(ihdr, (uint32_t)width);
    phong__png_be32(ihdr + 4, (uint32_t)height);
    ihdr[8] = 8;                                 /* bit depth */
    ihdr[9] = (unsigned char)(bpp == 4 ? 6 : 2); /* colour type: RGBA or RGB */
    ihdr[10] = ihdr[11] = ihdr[12] = 0;          /* deflate, filter method 0, no interlace */
    phong__png_begin(&o, "IHDR", 13);
    phong__png_put(&o, ihdr, 13);
    phong__png_end(&o);
    /* the deflated bytes already stand where phong__png_idat puts them */
    phong__png_idat(&o, f, raw, zn ? D->out : NULL, zn);
    PHONG_FREE(D);
    PHONG_FREE(f);
    phong__png_begin(&o, "IEND", 0);
    phong__png_end(&o);
    e = o.n == 8u + 25u + 12u + 2u + (zn ? zn : phong__png_stored_size(raw)) + 4u + 12u
            ? phong__write_file(path, "", 0, o.buf, o.n)
            : PHONG_ERROR_IO;
    PHONG_FREE(o.buf);
    return e;
}

PHONGDEF phong_error phong_write_png(const char *path, const phong_target *t) {
    size_t n, i;
    unsigned char *buf;
    phong_error e;
    if (!t || (!t->rgb && !t->rgba8))
        return PHONG_ERROR_INVALID_ARGUMENT;
    if (t->rgba8)
        return phong_write_png_pixels(path, t->rgba8, t->width, t->height, 4);
    if (!phong__size_ok(t->width, t->height))
        return PHONG_ERROR_BAD_SIZE;
    n = (size_t)t->width * (size_t)t->height * 3;
    buf = (unsigned char *)PHONG_MALLOC(n);
    if (!buf)
        return PHONG_ERROR_OUT_OF_MEMORY;
    for (i = 0; i < n; i++) /* as phong_write_ppm: saturated, encoded when srgb is set */
        buf[i] = phong__to8(t->rgb[i], t->srgb);
    e = phong_write_png_pixels(path, buf, t->width, t->height, 3);
    PHONG_FREE(buf);
    return e;
}
#endif /* PHONG_NO_PNG */
#endif /* PHONG_NO_STDIO */

#endif /* PHONG_NO_RASTER */

#if defined(__clang__) /* the build's own contraction again, for what follows */
#pragma float_control(pop)
#elif defined(__GNUC__)
#pragma GCC pop_options
#elif defined(_MSC_VER)
#pragma fp_contract(on)
#else
#pragma STDC FP_CONTRACT DEFAULT
#endif

#ifdef __cplusplus
}
#endif
#endif /* PHONG__IMPLEMENTED */
#endif /* PHONG_IMPLEMENTATION */

/* =========================================================================
 * The span kernels' source, read once per instruction set: the section
 * "draw: span kernels" includes this file again with PHONG__KERNEL_PASS
 * defined, PHONG__W (lanes), PHONG__G (vectors in flight) and PHONG__SUFFIX
 * set, so every name below ends in that instruction set's suffix
 * (phong__span_flat_avx2, ...). The vector layer comes first; everything
 * after it is written once, against it.
 * ========================================================================= */
#if defined(PHONG_IMPLEMENTATION) && defined(PHONG__KERNEL_PASS) && !defined(PHONG_NO_RASTER)

/* The pass's row: its lanes, vectors in flight, layer and suffix. */
#define PHONG__W      (0 PHONG__ISAS(PHONG__PASS_W))
#define PHONG__G      (0 PHONG__ISAS(PHONG__PASS_G))
#define PHONG__LAYER  (0 PHONG__ISAS(PHONG__PASS_LAYER))
#define PHONG__SUFFIX PHONG__PICK(PHONG__KERNEL_PASS, PHONG__ISAS(PHONG__PASS_SUFFIX))

/* The pass's names, each ending in its instruction set's suffix. */
#define phong__vf                PHONG__V(phong__vf)
#define phong__vi                PHONG__V(phong__vi)
#define phong__v_set             PHONG__V(phong__v_set)
#define phong__v_seti            PHONG__V(phong__v_seti)
#define phong__v_lt              PHONG__V(phong__v_lt)
#define phong__v_le              PHONG__V(phong__v_le)
#define phong__v_gt              PHONG__V(phong__v_gt)
#define phong__v_ge              PHONG__V(phong__v_ge)
#define phong__v_ne              PHONG__V(phong__v_ne)
#define phong__v_ramp            PHONG__V(phong__v_ramp)
#define phong__v_rampi           PHONG__V(phong__v_rampi)
#define phong__v_sel             PHONG__V(phong__v_sel)
#define phong__v_and             PHONG__V(phong__v_and)
#define phong__v_max             PHONG__V(phong__v_max)
#define phong__v_min             PHONG__V(phong__v_min)
#define phong__v_sqrt            PHONG__V(phong__v_sqrt)
#define phong__v_bits            PHONG__V(phong__v_bits)
#define phong__v_trunc           PHONG__V(phong__v_trunc)
#define phong__v_lane            PHONG__V(phong__v_lane)
#define phong__v_set_lane        PHONG__V(phong__v_set_lane)
#define phong__v_loadn           PHONG__V(phong__v_loadn)
#define phong__v_storem          PHONG__V(phong__v_storem)
#define phong__v_storen          PHONG__V(phong__v_storen)
#define phong__v_loadm           PHONG__V(phong__v_loadm)
#define phong__span_pair         PHONG__V(phong__span_pair)
#define phong__v_rgba_words      PHONG__V(phong__v_rgba_words)
#define phong__v_alpha_words     PHONG__V(phong__v_alpha_words)
#define phong__v_scatter         PHONG__V(phong__v_scatter)
#define phong__v_as_f            PHONG__V(phong__v_as_f)
#define phong__v_count           PHONG__V(phong__v_count)
#define phong__v_load            PHONG__V(phong__v_load)
#define phong__v_gather          PHONG__V(phong__v_gather)
#define phong__v_as_i            PHONG__V(phong__v_as_i)
#define phong__v_min_groups      PHONG__V(phong__v_min_groups)
#define phong__v_swap            PHONG__V(phong__v_swap)
#define phong__v_perm            PHONG__V(phong__v_perm)
#define phong__v_store           PHONG__V(phong__v_store)
#define phong__vec3_group        PHONG__V(phong__vec3_group)
#define phong__lanes             PHONG__V(phong__lanes)
#define phong__frag_group        PHONG__V(phong__frag_group)
#define phong__normalize         PHONG__V(phong__normalize)
#define phong__powi              PHONG__V(phong__powi)
#define phong__pow_m             PHONG__V(phong__pow_m)
#define phong__pow01_v           PHONG__V(phong__pow01_v)
#define phong__beam              PHONG__V(phong__beam)
#define phong__incident_pos      PHONG__V(phong__incident_pos)
#define phong__incident          PHONG__V(phong__incident)
#define phong__specular          PHONG__V(phong__specular)
#define phong__shade_group       PHONG__V(phong__shade_group)
#define phong__viewer            PHONG__V(phong__viewer)
#define phong__add_lights        PHONG__V(phong__add_lights)
#define phong__ambient           PHONG__V(phong__ambient)
#define phong__to8_words         PHONG__V(phong__to8_words)
#define phong__store_frags       PHONG__V(phong__store_frags)
#define phong__span_in           PHONG__V(phong__span_in)
#define phong__span_run          PHONG__V(phong__span_run)
#define phong__span_vector       PHONG__V(phong__span_vector)
#define phong__span_flat_gouraud PHONG__V(phong__span_flat_gouraud)
#define phong__span_flat         PHONG__V(phong__span_flat)
#define phong__span_gouraud      PHONG__V(phong__span_gouraud)
#define phong__span_pack         PHONG__V(phong__span_pack)
#define phong__pack_row          PHONG__V(phong__pack_row)
#define phong__vary              PHONG__V(phong__vary)
#define phong__varying           PHONG__V(phong__varying)
#define phong__depth_clamp       PHONG__V(phong__depth_clamp)
#define phong__shade_frags       PHONG__V(phong__shade_frags)
#define phong__light_eye         PHONG__V(phong__light_eye)
#define phong__put_vertex_rgb    PHONG__V(phong__put_vertex_rgb)
#define phong__sample_in         PHONG__V(phong__sample_in)
#define phong__sample_depths     PHONG__V(phong__sample_depths)
#define phong__sample_step       PHONG__V(phong__sample_step)
#define phong__sample_whole      PHONG__V(phong__sample_whole)
#define phong__sample_run        PHONG__V(phong__sample_run)
#define phong__sample_tests      PHONG__V(phong__sample_tests)
#define phong__resolve_list      PHONG__V(phong__resolve_list)
#define phong__resolve_group     PHONG__V(phong__resolve_group)
#define phong__resolve_alpha     PHONG__V(phong__resolve_alpha)

/* ---- the vector layer --------------------------------------------------------
 * The one section that names an instruction set or a width: below it, the
 * pass is written against phong__vf and phong__vi alone. First the pass's
 * instruction set for its functions, and no contraction of a*b+c into a
 * fused multiply-add (so every path rounds alike). Real #pragma lines: GCC
 * 12 drops an optimize pragma that comes through _Pragma. */
#if defined(__clang__)
#if PHONG__LAYER == PHONG__LAYER_AVX2
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#define PHONG__PASS_TARGET 1 /* popped at the pass's end */
#elif PHONG__LAYER == PHONG__LAYER_AVX512
#pragma clang attribute push(__attribute__((target("avx512f,avx2"))), apply_to = function)
#define PHONG__PASS_TARGET 1
#endif
#pragma float_control(push)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC push_options
#if PHONG__LAYER == PHONG__LAYER_AVX2
#pragma GCC target("avx2")
#elif PHONG__LAYER == PHONG__LAYER_AVX512
#pragma GCC target("avx512f,avx2")
#endif
#pragma GCC optimize("fp-contract=off")
#endif

/* phong__vf holds PHONG__W floats, phong__vi PHONG__W int32 lanes (a mask:
 * all bits set or none). Arithmetic is the C operators (GCC and Clang vector
 * extensions; plain float and int32_t at one lane); the rest is here. Each
 * primitive is the same operation on every lane whatever the width, so one
 * lane gives the same bits at every width. */
#if PHONG__W == 1
typedef float phong__vf;
typedef int32_t phong__vi;
#define PHONG__MASK(c) (-(int32_t)(c)) /* a comparison as a mask */
#else
typedef float phong__vf __attribute__((vector_size(4 * PHONG__W)));
typedef int32_t phong__vi __attribute__((vector_size(4 * PHONG__W)));
#define PHONG__MASK(c) ((phong__vi)(c))
#endif
#define PHONG__LANES ((1u << PHONG__W) - 1u) /* every lane, as bits */

PHONG__TEMPLATE phong__vf phong__v_set(float s) { /* s - 0 is s, -0 too: a broadcast, no add */
    phong__vf z = {0};
    return s - z;
}
PHONG__TEMPLATE phong__vi phong__v_seti(int32_t s) {
    phong__vi z = {0};
    return z + s;
}
PHONG__TEMPLATE phong__vi phong__v_lt(phong__vf a, phong__vf b) {
    return PHONG__MASK(a < b);
}
PHONG__TEMPLATE phong__vi phong__v_le(phong__vf a, phong__vf b) {
    return PHONG__MASK(a <= b);
}
PHONG__TEMPLATE phong__vi phong__v_gt(phong__vf a, phong__vf b) {
    return PHONG__MASK(a > b);
}
PHONG__TEMPLATE phong__vi phong__v_ge(phong__vf a, phong__vf b) {
    return PHONG__MASK(a >= b);
}
PHONG__TEMPLATE phong__vi phong__v_ne(phong__vf a, phong__vf b) {
    return PHONG__MASK(a != b);
}

#if PHONG__W == 1
PHONG__TEMPLATE phong__vf phong__v_ramp(void) {
    return 0.0f;
}
PHONG__TEMPLATE phong__vi phong__v_rampi(void) {
    return 0;
}
/* m ? a : b and m ? a : 0, lane by lane */
PHONG__TEMPLATE phong__vf phong__v_sel(phong__vi m, phong__vf a, phong__vf b) {
    return m ? a : b;
}
PHONG__TEMPLATE phong__vf phong__v_and(phong__vi m, phong__vf a) {
    return m ? a : 0.0f;
}
/* a > b ? a : b and a < b ? a : b: b where either is NaN (as maxps, minps) */
PHONG__TEMPLATE phong__vf phong__v_max(phong__vf a, phong__vf b) {
    return a > b ? a : b;
}
PHONG__TEMPLATE phong__vf phong__v_min(phong__vf a, phong__vf b) {
    return a < b ? a : b;
}
PHONG__TEMPLATE phong__vf phong__v_sqrt(phong__vf v) {
    return sqrtf(v);
}
PHONG__TEMPLATE unsigned phong__v_bits(phong__vi m) { /* bit i set when lane i is */
    return m != 0;
}
PHONG__TEMPLATE phong__vi phong__v_trunc(phong__vf v) { /* float to int32, toward 0 */
    return (int32_t)v;
}
PHONG__TEMPLATE float phong__v_lane(phong__vf v, int i) {
    (void)i;
    return v;
}
PHONG__TEMPLATE void phong__v_set_lane(phong__vf *v, int i, float s) {
    (void)i;
    *v = s;
}
/* The first n lanes (1 to PHONG__W) of p, the others 0: nothing past them read. */
PHONG__TEMPLATE phong__vf phong__v_loadn(const void *p, int n) {
    float v;
    (void)n;
    memcpy(&v, p, sizeof v);
    return v;
}
/* v into the lanes of m at p; m has no lane past the first n (1 to PHONG__W),
 * and no other lane is written. */
PHONG__TEMPLATE void phong__v_storem(void *p, phong__vf v, phong__vi m, int n) {
    (void)n;
    if (m)
        memcpy(p, &v, sizeof v);
}
PHONG__TEMPLATE int phong__v_count(unsigned bits) { /* lanes set */
    return (int)bits;
}
PHONG__TEMPLATE phong__vf phong__v_as_f(phong__vi v) {
    float f;
    memcpy(&f, &v, sizeof f);
    return f;
}
PHONG__TEMPLATE phong__vi phong__v_as_i(phong__vf v) {
    int32_t i;
    memcpy(&i, &v, sizeof i);
    return i;
}
/* Lane i of the result is base[idx[i]]. */
PHONG__TEMPLATE phong__vf phong__v_gather(const float *base, phong__vi idx) {
    return base[idx];
}
/* Bytes r, g, b (0..255 each) and alpha 255 as the rgba8 word of a pixel:
 * packed in memory order, whatever the machine's byte order. */
PHONG__TEMPLATE phong__vi phong__v_rgba_words(phong__vi r, phong__vi g, phong__vi b) {
    unsigned char px[4];
    int32_t w;
    px[0] = (unsigned char)r;
    px[1] = (unsigned char)g;
    px[2] = (unsigned char)b;
    px[3] = 255;
    memcpy(&w, px, 4);
    return w;
}
/* rgba8 words w with their alpha byte a (0..255). */
PHONG__TEMPLATE phong__vi phong__v_alpha_words(phong__vi w, phong__vi a) {
    unsigned char px[4];
    memcpy(px, &w, 4);
    px[3] = (unsigned char)a;
    memcpy(&w, px, 4);
    return w;
}
#else
/* The lanes' numbers as constants: a loop setting lane i (as Clang compiles
 * it for WebAssembly) stores and reloads the vector at every lane. */
#if PHONG__W == 4
#define PHONG__RAMP \
    { 0, 1, 2, 3 }
#elif PHONG__W == 8
#define PHONG__RAMP \
    { 0, 1, 2, 3, 4, 5, 6, 7 }
#else
#define PHONG__RAMP \
    { 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15 }
#endif
PHONG__TEMPLATE phong__vf phong__v_ramp(void) {
    const phong__vf r = PHONG__RAMP;
    return r;
}
PHONG__TEMPLATE phong__vi phong__v_rampi(void) {
    const phong__vi r = PHONG__RAMP;
    return r;
}
#undef PHONG__RAMP
PHONG__TEMPLATE phong__vf phong__v_sel(phong__vi m, phong__vf a, phong__vf b) {
    return (phong__vf)((m & (phong__vi)a) | (~m & (phong__vi)b));
}
PHONG__TEMPLATE phong__vf phong__v_and(phong__vi m, phong__vf a) {
    return (phong__vf)(m & (phong__vi)a);
}
PHONG__TEMPLATE float phong__v_lane(phong__vf v, int i) {
    return v[i];
}
PHONG__TEMPLATE void phong__v_set_lane(phong__vf *v, int i, float s) {
    (*v)[i] = s;
}
PHONG__TEMPLATE phong__vf phong__v_as_f(phong__vi v) {
    return (phong__vf)v;
}
PHONG__TEMPLATE phong__vi phong__v_as_i(phong__vf v) {
    return (phong__vi)v;
}
/* The rgba8 words of the lanes (little-endian: every vector layer's CPU is). */
PHONG__TEMPLATE phong__vi phong__v_rgba_words(phong__vi r, phong__vi g, phong__vi b) {
    return r | (g << 8) | (b << 16) | (int32_t)0xff000000u;
}
PHONG__TEMPLATE phong__vi phong__v_alpha_words(phong__vi w, phong__vi a) {
    typedef uint32_t phong__vu __attribute__((vector_size(4 * PHONG__W)));
    return (phong__vi)(((phong__vu)w & 0x00ffffffu) | ((phong__vu)a << 24));
}
PHONG__TEMPLATE int phong__v_count(unsigned bits) {
#if PHONG__LAYER == PHONG__LAYER_SSE2 /* x86-64's baseline has no popcnt: GCC would call libgcc */
    static const unsigned char n[16] = {0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4};
    return n[bits & 15u];
#else
    return __builtin_popcount(bits);
#endif
}
#endif
/* The words of w's lanes in `live` to words at[i] of p: a lane at a time,
 * which measured faster (SSE2, AVX2) or as fast (AVX-512, also against its
 * scatter) as a vector store where the lanes run on, taken by a branch that
 * the row ends of packed fragments make unpredictable. */
PHONG__TEMPLATE void phong__v_scatter(void *p, const int32_t *at, phong__vi w, unsigned live) {
    int32_t x[PHONG__W];
    int i;
    memcpy(x, &w, sizeof x);
    for (i = 0; i < PHONG__W; i++)
        if (live >> i & 1u)
            memcpy((char *)p + 4 * (size_t)at[i], &x[i], 4);
}

/* Every lane from p, and to p: an unaligned load and store. */
PHONG__TEMPLATE phong__vf phong__v_load(const void *p) {
    phong__vf v;
    memcpy(&v, p, sizeof v);
    return v;
}
PHONG__TEMPLATE void phong__v_store(void *p, phong__vf v) {
    memcpy(p, &v, sizeof v);
}

#if PHONG__W == 4 /* SSE2, NEON, SIMD128 */
/* Lane i of the result is lane idx[i] of v (SSE2 has no variable permute;
 * the sample tests need it only where a vector holds several pixels). */
PHONG__TEMPLATE phong__vf phong__v_perm(phong__vf v, phong__vi idx) {
    phong__vf r;
    int i;
    for (i = 0; i < 4; i++)
        r[i] = v[idx[i] & 3];
    return r;
}
PHONG__TEMPLATE phong__vf phong__v_gather(const float *base, phong__vi idx) {
    const phong__vf r = {base[idx[0]], base[idx[1]], base[idx[2]], base[idx[3]]};
    return r;
}
#endif

#if PHONG__LAYER == PHONG__LAYER_SSE2
/* Lane i of the result is lane i ^ d of v (d 1 or 2). */
PHONG__TEMPLATE phong__vf phong__v_swap(phong__vf v, int d) {
    return d == 1 ? (phong__vf)_mm_shuffle_ps((__m128)v, (__m128)v, _MM_SHUFFLE(2, 3, 0, 1))
                  : (phong__vf)_mm_shuffle_ps((__m128)v, (__m128)v, _MM_SHUFFLE(1, 0, 3, 2));
}
PHONG__TEMPLATE phong__vf phong__v_max(phong__vf a, phong__vf b) {
    return (phong__vf)_mm_max_ps((__m128)a, (__m128)b);
}
PHONG__TEMPLATE phong__vf phong__v_min(phong__vf a, phong__vf b) {
    return (phong__vf)_mm_min_ps((__m128)a, (__m128)b);
}
PHONG__TEMPLATE phong__vf phong__v_sqrt(phong__vf v) {
    return (phong__vf)_mm_sqrt_ps((__m128)v);
}
PHONG__TEMPLATE unsigned phong__v_bits(phong__vi m) {
    return (unsigned)_mm_movemask_ps((__m128)m);
}
PHONG__TEMPLATE phong__vi phong__v_trunc(phong__vf v) {
    return (phong__vi)_mm_cvttps_epi32((__m128)v);
}
PHONG__TEMPLATE phong__vf phong__v_loadn(const void *p, int n) {
    const float *f = (const float *)p;
    __m128 v;
    if (n >= 4)
        return (phong__vf)_mm_loadu_ps(f);
    if (n == 1)
        return (phong__vf)_mm_load_ss(f);
    v = _mm_loadl_pi(_mm_setzero_ps(), (const __m64 *)p);
    return (phong__vf)(n == 2 ? v : _mm_movelh_ps(v, _mm_load_ss(f + 2)));
}
/* The first n lanes of v (1 to 3) to p. */
PHONG__TEMPLATE void phong__v_storen(void *p, phong__vf v, int n) {
    float *f = (float *)p;
    if (n == 1) {
        _mm_store_ss(f, (__m128)v);
        return;
    }
    _mm_storel_pi((__m64 *)p, (__m128)v);
    if (n == 3)
        _mm_store_ss(f + 2, _mm_movehl_ps((__m128)v, (__m128)v));
}
#elif PHONG__LAYER == PHONG__LAYER_NEON    /* AArch64: arm_neon.h where no operator does it */
PHONG__TEMPLATE phong__vf phong__v_swap(phong__vf v, int d) {
    const float32x4_t x = (float32x4_t)v;
    return d == 1 ? (phong__vf)vrev64q_f32(x) : (phong__vf)vextq_f32(x, x, 2);
}
/* fmax and fmin give the number where one is NaN (vmaxq the NaN); the
 * layer's max and min give b, as maxps does: a compare and a select. */
PHONG__TEMPLATE phong__vf phong__v_max(phong__vf a, phong__vf b) {
    return phong__v_sel(PHONG__MASK(a > b), a, b);
}
PHONG__TEMPLATE phong__vf phong__v_min(phong__vf a, phong__vf b) {
    return phong__v_sel(PHONG__MASK(a < b), a, b);
}
PHONG__TEMPLATE phong__vf phong__v_sqrt(phong__vf v) {
    return (phong__vf)vsqrtq_f32((float32x4_t)v);
}
PHONG__TEMPLATE unsigned phong__v_bits(phong__vi m) {
    const uint32x4_t bit = {1u, 2u, 4u, 8u};
    return vaddvq_u32(vandq_u32((uint32x4_t)m, bit));
}
PHONG__TEMPLATE phong__vi phong__v_trunc(phong__vf v) { /* lanes in int32's range: as cvttps */
    return (phong__vi)vcvtq_s32_f32((float32x4_t)v);
}
#elif PHONG__LAYER == PHONG__LAYER_SIMD128 /* WebAssembly, wasm_simd128.h */
PHONG__TEMPLATE phong__vf phong__v_swap(phong__vf v, int d) {
    return d == 1 ? (phong__vf)wasm_i32x4_shuffle((v128_t)v, (v128_t)v, 1, 0, 3, 2)
                  : (phong__vf)wasm_i32x4_shuffle((v128_t)v, (v128_t)v, 2, 3, 0, 1);
}
/* pmax(b, a) is b < a ? a : b, and pmin(b, a) a < b ? a : b: maxps, minps. */
PHONG__TEMPLATE phong__vf phong__v_max(phong__vf a, phong__vf b) {
    return (phong__vf)wasm_f32x4_pmax((v128_t)b, (v128_t)a);
}
PHONG__TEMPLATE phong__vf phong__v_min(phong__vf a, phong__vf b) {
    return (phong__vf)wasm_f32x4_pmin((v128_t)b, (v128_t)a);
}
PHONG__TEMPLATE phong__vf phong__v_sqrt(phong__vf v) {
    return (phong__vf)wasm_f32x4_sqrt((v128_t)v);
}
PHONG__TEMPLATE unsigned phong__v_bits(phong__vi m) {
    return (unsigned)wasm_i32x4_bitmask((v128_t)m);
}
PHONG__TEMPLATE phong__vi phong__v_trunc(phong__vf v) {
    return (phong__vi)wasm_i32x4_trunc_sat_f32x4((v128_t)v);
}
#endif
#if PHONG__LAYER == PHONG__LAYER_SIMD128 /* loads and stores of 4 and 8 bytes */
PHONG__TEMPLATE phong__vf phong__v_loadn(const void *p, int n) {
    v128_t v;
    if (n >= 4)
        return phong__v_load(p);
    if (n == 1)
        return (phong__vf)wasm_v128_load32_zero(p);
    v = wasm_v128_load64_zero(p);
    return (phong__vf)(n == 2 ? v : wasm_v128_load32_lane((const float *)p + 2, v, 2));
}
PHONG__TEMPLATE void phong__v_storen(void *p, phong__vf v, int n) {
    if (n == 1) {
        wasm_v128_store32_lane(p, (v128_t)v, 0);
        return;
    }
    wasm_v128_store64_lane(p, (v128_t)v, 0);
    if (n == 3)
        wasm_v128_store32_lane((float *)p + 2, (v128_t)v, 2);
}
#endif
#if PHONG__LAYER == PHONG__LAYER_NEON
/* The lanes by constant numbers: a variable one goes through memory. */
PHONG__TEMPLATE phong__vf phong__v_loadn(const void *p, int n) {
    const float *f = (const float *)p;
    phong__vf v = {0};
    if (n >= 4)
        return phong__v_load(p);
    v[0] = f[0];
    if (n > 1)
        v[1] = f[1];
    if (n > 2)
        v[2] = f[2];
    return v;
}
PHONG__TEMPLATE void phong__v_storen(void *p, phong__vf v, int n) {
    float *f = (float *)p;
    f[0] = v[0];
    if (n > 1)
        f[1] = v[1];
    if (n > 2)
        f[2] = v[2];
}
#endif
#if PHONG__W == 4
/* No 4-lane layer has a masked store that is not slow: the first n lanes
 * (1 to 4) are written, those outside m with what they held. */
PHONG__TEMPLATE void phong__v_storem(void *p, phong__vf v, phong__vi m, int n) {
    if (n >= 4 && phong__v_bits(m) == 15u) {
        phong__v_store(p, v);
        return;
    }
    v = phong__v_sel(m, v, phong__v_loadn(p, n));
    if (n >= 4)
        phong__v_store(p, v);
    else
        phong__v_storen(p, v, n);
}
#endif
#if PHONG__LAYER == \
    PHONG__LAYER_AVX2 /* AVX2, on the builtins that GCC's and Clang's intrinsics wrap */
PHONG__TEMPLATE phong__vf phong__v_perm(phong__vf v, phong__vi idx) {
    return __builtin_ia32_permvarsf256(v, idx);
}
PHONG__TEMPLATE phong__vf phong__v_gather(const float *base, phong__vi idx) {
    const phong__vf zero = {0}, all = (phong__vf)(zero == zero);
#if defined(__clang__)
    return __builtin_ia32_gatherd_ps256(zero, base, idx, all, 4);
#else
    return __builtin_ia32_gathersiv8sf(zero, base, idx, all, 4);
#endif
}
PHONG__TEMPLATE phong__vf phong__v_max(phong__vf a, phong__vf b) {
    return __builtin_ia32_maxps256(a, b);
}
PHONG__TEMPLATE phong__vf phong__v_min(phong__vf a, phong__vf b) {
    return __builtin_ia32_minps256(a, b);
}
PHONG__TEMPLATE phong__vf phong__v_sqrt(phong__vf v) {
    return __builtin_ia32_sqrtps256(v);
}
PHONG__TEMPLATE unsigned phong__v_bits(phong__vi m) {
    return (unsigned)__builtin_ia32_movmskps256((phong__vf)m);
}
PHONG__TEMPLATE phong__vi phong__v_trunc(phong__vf v) {
    return __builtin_ia32_cvttps2dq256(v);
}
PHONG__TEMPLATE phong__vf phong__v_loadn(const void *p, int n) { /* reads only lanes < n */
    return __builtin_ia32_maskloadps256((const phong__vf *)p, PHONG__MASK(phong__v_rampi() < n));
}
PHONG__TEMPLATE void phong__v_storem(void *p, phong__vf v, phong__vi m, int n) {
    (void)n;
    __builtin_ia32_maskstoreps256((phong__vf *)p, m, v);
}
/* The lanes of m at p, the others 0 and not read. With PHONG__V_ANY_MASK
 * (here and at 16 lanes) this and phong__v_storem take any lanes, not only
 * the first n: the spans may then put two rows in one vector. */
#define PHONG__V_ANY_MASK 1
PHONG__TEMPLATE phong__vf phong__v_loadm(const void *p, phong__vi m) {
    return __builtin_ia32_maskloadps256((const phong__vf *)p, m);
}
#elif PHONG__LAYER == \
    PHONG__LAYER_AVX512 /* AVX-512 (F), on builtins as AVX2; all lanes, current rounding */
#define PHONG__ALL16 ((unsigned short)0xffff)
#if defined(__clang__)
#define PHONG__ALL16S PHONG__ALL16
#else
#define PHONG__ALL16S ((short)-1) /* the type some of GCC's builtins declare */
#endif
PHONG__TEMPLATE phong__vf phong__v_perm(phong__vf v, phong__vi idx) {
#if defined(__clang__)
    return __builtin_ia32_permvarsf512(v, idx);
#else
    return __builtin_ia32_permvarsf512_mask(v, idx, v, PHONG__ALL16);
#endif
}
PHONG__TEMPLATE phong__vf phong__v_gather(const float *base, phong__vi idx) {
    const phong__vf zero = {0};
    return __builtin_ia32_gathersiv16sf(zero, base, idx, PHONG__ALL16S, 4);
}
PHONG__TEMPLATE phong__vf phong__v_max(phong__vf a, phong__vf b) {
#if defined(__clang__)
    return __builtin_ia32_maxps512(a, b, 4);
#else
    return __builtin_ia32_maxps512_mask(a, b, a, PHONG__ALL16S, 4);
#endif
}
PHONG__TEMPLATE phong__vf phong__v_min(phong__vf a, phong__vf b) {
#if defined(__clang__)
    return __builtin_ia32_minps512(a, b, 4);
#else
    return __builtin_ia32_minps512_mask(a, b, a, PHONG__ALL16S, 4);
#endif
}
PHONG__TEMPLATE phong__vf phong__v_sqrt(phong__vf v) {
#if defined(__clang__)
    return __builtin_ia32_sqrtps512(v, 4);
#else
    return __builtin_ia32_sqrtps512_mask(v, v, PHONG__ALL16S, 4);
#endif
}
PHONG__TEMPLATE unsigned phong__v_bits(phong__vi m) { /* the lanes below zero: sign bits */
    const phong__vi zero = {0};
    return (unsigned)__builtin_ia32_cmpd512_mask(m, zero, 1, PHONG__ALL16);
}
PHONG__TEMPLATE phong__vi phong__v_trunc(phong__vf v) {
    const phong__vi zero = {0};
    return __builtin_ia32_cvttps2dq512_mask(v, zero, PHONG__ALL16S, 4);
}
PHONG__TEMPLATE phong__vf phong__v_loadn(const void *p, int n) {
    const phong__vf zero = {0};
    return __builtin_ia32_loadups512_mask((const float *)p, zero, (unsigned short)((1u << n) - 1u));
}
PHONG__TEMPLATE void phong__v_storem(void *p, phong__vf v, phong__vi m, int n) {
    (void)n;
    __builtin_ia32_storeups512_mask((float *)p, v, (unsigned short)phong__v_bits(m));
}
#define PHONG__V_ANY_MASK 1
PHONG__TEMPLATE phong__vf phong__v_loadm(const void *p, phong__vi m) {
    const phong__vf zero = {0};
    return __builtin_ia32_loadups512_mask((const float *)p, zero, (unsigned short)phong__v_bits(m));
}
#endif

#if PHONG__W == 1
PHONG__TEMPLATE phong__vf phong__v_perm(phong__vf v, phong__vi idx) {
    (void)idx;
    return v;
}
PHONG__TEMPLATE phong__vf phong__v_swap(phong__vf v, int d) {
    (void)d;
    return v;
}
#elif PHONG__W > 4
PHONG__TEMPLATE phong__vf phong__v_swap(phong__vf v, int d) { /* lane i ^ d, d < W */
    return phong__v_perm(v, phong__v_rampi() ^ d);
}
#endif
/* The least of each aligned group of g lanes (g a power of two up to W),
 * in every lane of the group: exact in any order, for numbers. */
PHONG__TEMPLATE phong__vf phong__v_min_groups(phong__vf v, int g) {
    int d;
    for (d = 1; d < g && d < PHONG__W; d *= 2)
        v = phong__v_min(v, phong__v_swap(v, d));
    return v;
}

/* ---- per-fragment lighting on PHONG__G vectors -------------------------------
 * The same operations, lane by lane, as phong__light_term on the eye-space
 * point; G vectors side by side, so the long dependency chains of different
 * fragments (square roots, divisions, the power by squaring) overlap. `feat`
 * is a constant in each kernel: with PHONG__F_ALL every choice is made at run
 * time, a narrower mask compiles the unneeded work away, and both give the
 * same bits, because what is left out is a multiplication by 1 or an addition
 * of 0. Lanes not in `live` are padding: computed, never stored, and never
 * given the careful scalar paths. */

/* A vector and its lanes, for the out-of-line lane helpers. */
typedef union phong__lanes {
    phong__vf v;
    float f[PHONG__W];
} phong__lanes;

typedef struct phong__vec3_group {
    phong__vf x[PHONG__G], y[PHONG__G], z[PHONG__G];
} phong__vec3_group;

typedef struct phong__frag_group {
    phong__vf px[PHONG__G], py[PHONG__G], pz[PHONG__G]; /* eye position */
    phong__vf nx[PHONG__G], ny[PHONG__G], nz[PHONG__G]; /* normal */
    phong__vf dr[PHONG__G], dg[PHONG__G], db[PHONG__G]; /* vertex colour */
    phong__vf r[PHONG__G], g[PHONG__G], b[PHONG__G];    /* the result */
    unsigned live[PHONG__G];                            /* lanes that are fragments */
} phong__frag_group;

/* In place, with phong_normalize's exact result: v * (1 / sqrt(v.v)) when
 * v.v is a normal float, the careful scalar path for the rare other lanes. */
PHONG__TEMPLATE void phong__normalize(phong__vf *x, phong__vf *y, phong__vf *z,
                                      const unsigned *live) {
    const phong__vf one = phong__v_set(1.0f), lo = phong__v_set(FLT_MIN);
    const phong__vf hi = phong__v_set(FLT_MAX);
    int g;
    for (g = 0; g < PHONG__G; g++) {
        phong__vf d;
        if (!live[g]) /* padding of a triangle's last group: zeros, left so */
            continue;
        d = x[g] * x[g] + y[g] * y[g] + z[g] * z[g];
        phong__vi ok = phong__v_ge(d, lo) & phong__v_le(d, hi);
        phong__vf inv = phong__v_sel(ok, one / phong__v_sqrt(phong__v_sel(ok, d, one)), one);
        unsigned bad = live[g] & ~phong__v_bits(ok);
        if (bad) {
            phong__lanes a[3];
            a[0].v = x[g], a[1].v = y[g], a[2].v = z[g];
            phong__normalize_lanes(a[0].f, a[1].f, a[2].f, bad);
            x[g] = a[0].v, y[g] = a[1].v, z[g] = a[2].v;
        }
        x[g] *= inv;
        y[g] *= inv;
        z[g] *= inv;
    }
}

/* x^e for an integer e by squaring, as phong__powi01 after a clamp to
 * [0, 1] (NaN to 0): lanes whose power would fall below FLT_MIN are zeroed
 * up front (at `floor`), which keeps every square a normal float. */
PHONG__TEMPLATE void phong__powi(phong__vf *out, const phong__vf *x, unsigned e, float floor) {
    const phong__vf zero = phong__v_set(0.0f), one = phong__v_set(1.0f);
    const phong__vf fl = phong__v_set(floor), tiny = phong__v_set(FLT_MIN);
    phong__vf b[PHONG__G];
    int g;
    for (g = 0; g < PHONG__G; g++) {
        b[g] = phong__v_min(phong__v_max(x[g], zero), one);
        b[g] = phong__v_and(phong__v_gt(b[g], fl), b[g]);
        out[g] = one;
    }
    for (;;) {
        if (e & 1u)
            for (g = 0; g < PHONG__G; g++)
                out[g] *= b[g];
        e >>= 1;
        if (!e)
            break;
        for (g = 0; g < PHONG__G; g++)
            b[g] *= b[g];
    }
    for (g = 0; g < PHONG__G; g++)
        out[g] = phong__v_and(phong__v_ge(out[g], tiny), out[g]);
}

/* The material's power of the specular base (phong__pow01; phong__pow1m of
 * q = 1 - cos when m > PHONG__PEAK_EXP), lane by lane where not an integer. */
PHONG__TEMPLATE void phong__pow_m(const phong__shader *sh, phong__vf *out, const phong__vf *x,
                                  const unsigned *live) {
    int g;
    if (sh->powi) {
        phong__powi(out, x, sh->powi_e, sh->pow_floor);
        return;
    }
    for (g = 0; g < PHONG__G; g++) {
        phong__lanes a[2];
        a[0].v = x[g];
        phong__pow_lanes(a[1].f, a[0].f, sh->surf.m, sh->surf.m > PHONG__PEAK_EXP, PHONG__W,
                         live[g]);
        out[g] = a[1].v;
    }
}

/* phong__pow01(x, e) on one vector by the same operations: repeated squaring
 * for an integer e (phong__powi01), powf lane by lane otherwise. */
PHONG__TEMPLATE phong__vf phong__pow01_v(phong__vf x, float e, unsigned live) {
    const phong__vf zero = phong__v_set(0.0f), one = phong__v_set(1.0f);
    const phong__vf tiny = phong__v_set(FLT_MIN);
    phong__vf r = one, p = x;
    unsigned b;
    if (e == 0.0f)
        return one;
    if (!phong__powi_ok(e)) {
        phong__lanes a[2];
        a[0].v = x;
        phong__pow_lanes(a[1].f, a[0].f, e, 0, PHONG__W, live);
        return a[1].v;
    }
    for (b = (unsigned)e; b; b >>= 1) {
        if (b & 1u)
            r *= p;
        p *= p;
        p = phong__v_and(phong__v_ge(p, tiny), p);
    }
    r = phong__v_and(phong__v_ge(r, tiny), r);
    r = phong__v_sel(phong__v_ge(x, one), one, r);
    return phong__v_and(phong__v_gt(x, zero), r);
}

/* The scalar phong__beam (and phong__atten_factor) with the same operations lane by lane, for the
 * lanes where f is not 0 (0: the light sits at the point); d is the distance, l the unit direction
 * to the light. */
PHONG__TEMPLATE phong__vf phong__beam(const phong__prepared_light *L, phong__vf lx, phong__vf ly,
                                      phong__vf lz, phong__vf d, phong__vf f, unsigned live,
                                      unsigned feat) {
    const phong__vf zero = phong__v_set(0.0f), one = phong__v_set(1.0f);
    phong__vf g = one;
    phong__vi keep = phong__v_ne(f, zero);
    if ((feat & PHONG__F_BEAM) && L->beam) {
        /* a is the angle between the axis and the ray light -> point (-l) */
        phong__vf rx = lx * -1.0f, ry = ly * -1.0f, rz = lz * -1.0f;
        phong__vf cx = rx - L->axis.x, cy = ry - L->axis.y, cz = rz - L->axis.z;
        phong__vf c2 = cx * cx + cy * cy + cz * cz; /* 2 - 2 cos a */
        if (L->beam & PHONG_BEAM_CONE)
            keep &= phong__v_le(c2, phong__v_set(L->cone_chord2));
        if ((L->beam & PHONG_BEAM_SPOT) && L->spot_exponent > PHONG__PEAK_EXP) {
            phong__lanes a[2];
            a[0].v = 0.5f * c2; /* q = 1 - cos a */
            phong__pow_lanes(a[1].f, a[0].f, L->spot_exponent, 1, PHONG__W,
                             live & phong__v_bits(keep));
            g = a[1].v;
        } else if (L->beam & PHONG_BEAM_SPOT) {
            phong__vf ca = rx * L->axis.x + ry * L->axis.y + rz * L->axis.z;
            keep &= phong__v_ge(ca, zero); /* behind the light: 0 */
            g = phong__pow01_v(ca, L->spot_exponent, live);
        }
    }
    if ((feat & PHONG__F_ATTEN) && L->attenuation == PHONG_ATTEN_INVERSE) {
        phong__vf a = phong__v_set(L->atten);
        g *= phong__v_sel(phong__v_ge(a, d), one, a / d); /* min(1, atten/D); also D = 0 */
    } else if ((feat & PHONG__F_ATTEN) && L->attenuation == PHONG_ATTEN_QUADRATIC) {
        phong__vf q = L->c1 + d * (L->c2 + L->c3 * d); /* Horner, as the scalar */
        g *= phong__v_sel(phong__v_gt(q, one), one / q, one);
    }
    return phong__v_and(keep, g);
}

/* A positional light: the unit vector l to it and its factor f (spot or cone
 * times attenuation, 0 when the light sits at the point); distances whose
 * square under- or overflows take the careful scalar path. */
PHONG__TEMPLATE void phong__incident_pos(const phong__prepared_light *L, const phong__frag_group *P,
                                         unsigned feat, phong__vec3_group *l, phong__vf *f) {
    const phong__vf one = phong__v_set(1.0f), lo = phong__v_set(FLT_MIN);
    const phong__vf hi = phong__v_set(FLT_MAX);
    int g;
    for (g = 0; g < PHONG__G; g++) {
        phong__vf d2, d, inv;
        phong__vi ok;
        unsigned bad;
        if (!P->live[g]) { /* padding: no light */
            l->x[g] = l->y[g] = l->z[g] = f[g] = phong__v_set(0.0f);
            continue;
        }
        l->x[g] = L->pos.x - P->px[g];
        l->y[g] = L->pos.y - P->py[g];
        l->z[g] = L->pos.z - P->pz[g];
        d2 = l->x[g] * l->x[g] + l->y[g] * l->y[g] + l->z[g] * l->z[g];
        ok = phong__v_ge(d2, lo) & phong__v_le(d2, hi);
        d = phong__v_sqrt(phong__v_sel(ok, d2, one));
        inv = phong__v_sel(ok, one / d, one);
        l->x[g] *= inv;
        l->y[g] *= inv;
        l->z[g] *= inv;
        f[g] = one;
        bad = P->live[g] & ~phong__v_bits(ok);
        if (bad) {
            phong__lanes a[5];
            a[0].v = l->x[g], a[1].v = l->y[g], a[2].v = l->z[g], a[3].v = d, a[4].v = f[g];
            phong__incident_lanes(a[0].f, a[1].f, a[2].f, a[3].f, a[4].f, bad);
            l->x[g] = a[0].v, l->y[g] = a[1].v, l->z[g] = a[2].v, d = a[3].v, f[g] = a[4].v;
        }
        if ((feat & (PHONG__F_BEAM | PHONG__F_ATTEN)) &&
            (L->beam || L->attenuation != PHONG_ATTEN_NONE))
            f[g] = phong__beam(L, l->x[g], l->y[g], l->z[g], d, f[g], P->live[g], feat);
    }
}

/* The incident light of one light: unit vector l to it and factor f. */
PHONG__TEMPLATE void phong__incident(const phong__prepared_light *L, const phong__frag_group *P,
                                     unsigned feat, phong__vec3_group *l, phong__vf *f) {
    int g;
    if ((feat & PHONG__F_POS) && L->positional) {
        phong__incident_pos(L, P, feat, l, f);
        return;
    }
    for (g = 0; g < PHONG__G; g++) { /* directional: the same for every fragment */
        l->x[g] = phong__v_set(L->dir.x);
        l->y[g] = phong__v_set(L->dir.y);
        l->z[g] = phong__v_set(L->dir.z);
        f[g] = phong__v_set(1.0f);
    }
}

/* The specular power sp of one light: (r.v)^m (EQ 6), (n.h)^m for Blinn, or
 * from q = 1 - cos per lane for a peak exponent, as phong__light_term. */
PHONG__TEMPLATE void phong__specular(const phong__shader *sh, const phong__frag_group *P,
                                     unsigned feat, const phong__vec3_group *l,
                                     const phong__vec3_group *v, const phong__vf *nl,
                                     phong__vf *sp) {
    const int blinn = (feat & PHONG__F_BLINN) && sh->surf.blinn;
    phong__vf t[PHONG__G];
    int g;
    if (sh->surf.m > PHONG__PEAK_EXP) {
        for (g = 0; g < PHONG__G; g++) {
            phong__lanes a[9], q;
            a[0].v = P->nx[g], a[1].v = P->ny[g], a[2].v = P->nz[g];
            a[3].v = l->x[g], a[4].v = l->y[g], a[5].v = l->z[g];
            a[6].v = v->x[g], a[7].v = v->y[g], a[8].v = v->z[g];
            phong__spec_q_lanes(q.f, a[0].f, a[1].f, a[2].f, a[3].f, a[4].f, a[5].f, a[6].f, a[7].f,
                                a[8].f, blinn, PHONG__W, P->live[g]);
            t[g] = q.v;
        }
    } else if (blinn) {
        phong__vec3_group h;
        for (g = 0; g < PHONG__G; g++) {
            h.x[g] = l->x[g] + v->x[g];
            h.y[g] = l->y[g] + v->y[g];
            h.z[g] = l->z[g] + v->z[g];
        }
        phong__normalize(h.x, h.y, h.z, P->live);
        for (g = 0; g < PHONG__G; g++)
            t[g] = P->nx[g] * h.x[g] + P->ny[g] * h.y[g] + P->nz[g] * h.z[g];
    } else {
        for (g = 0; g < PHONG__G; g++) {
            /* r = 2 n (n.l) - l (EQ 6), and r.v */
            phong__vf k2 = 2.0f * nl[g];
            phong__vf rx = P->nx[g] * k2 - l->x[g], ry = P->ny[g] * k2 - l->y[g];
            phong__vf rz = P->nz[g] * k2 - l->z[g];
            t[g] = rx * v->x[g] + ry * v->y[g] + rz * v->z[g];
        }
    }
    phong__pow_m(sh, sp, t, P->live);
}

/* The viewer v of every lane: toward the eye from the eye-space position
 * (local viewer), else +Z. */
PHONG__TEMPLATE void phong__viewer(const phong__shader *sh, const phong__frag_group *P,
                                   unsigned feat, phong__vec3_group *v) {
    const int local = (feat & PHONG__F_LOCAL) && (sh->feat & PHONG__F_LOCAL);
    const phong__vf zero = phong__v_set(0.0f), one = phong__v_set(1.0f);
    int g;
    for (g = 0; g < PHONG__G; g++) {
        v->x[g] = local ? -P->px[g] : zero;
        v->y[g] = local ? -P->py[g] : zero;
        v->z[g] = local ? -P->pz[g] : one;
    }
    if (local)
        phong__normalize(v->x, v->y, v->z, P->live);
}

/* Each light's Ij f (kd Cd n.l + ks Cs sp), added in light order to the
 * lanes of (r, g, b) it lights (n.l > 0, f != 0): the one vector form of the
 * equation's light part, for fragments and for Gouraud's vertices. */
PHONG__TEMPLATE void phong__add_lights(const phong__shader *sh, const phong__frag_group *P,
                                       unsigned feat, const phong__vec3_group *v, phong__vf *r,
                                       phong__vf *gr, phong__vf *b) {
    const int vcolor = (feat & PHONG__F_VCOLOR) && (sh->feat & PHONG__F_VCOLOR);
    const phong__vf zero = phong__v_set(0.0f);
    int li, g;
    for (li = 0; li < sh->light_count; li++) {
        const phong__prepared_light *L = &sh->lights[li];
        phong__vec3_group l;
        phong__vf f[PHONG__G], nl[PHONG__G], sp[PHONG__G];
        phong__incident(L, P, feat, &l, f);
        for (g = 0; g < PHONG__G; g++)
            nl[g] = P->nx[g] * l.x[g] + P->ny[g] * l.y[g] + P->nz[g] * l.z[g];
        if (feat & PHONG__F_SPEC)
            phong__specular(sh, P, feat, &l, v, nl, sp);
        for (g = 0; g < PHONG__G; g++) {
            phong__vi lit = phong__v_gt(nl[g], zero) & phong__v_ne(f[g], zero);
            /* kd Cd n.l (+ ks Cs sp); kd Cd per fragment where the vertices carry Cd */
            phong__vf kr = (vcolor ? P->dr[g] * sh->kd : phong__v_set(sh->surf.kd_cd.x)) * nl[g];
            phong__vf kg = (vcolor ? P->dg[g] * sh->kd : phong__v_set(sh->surf.kd_cd.y)) * nl[g];
            phong__vf kb = (vcolor ? P->db[g] * sh->kd : phong__v_set(sh->surf.kd_cd.z)) * nl[g];
            if (feat & PHONG__F_SPEC) {
                kr = kr + sh->surf.ks_cs.x * sp[g];
                kg = kg + sh->surf.ks_cs.y * sp[g];
                kb = kb + sh->surf.ks_cs.z * sp[g];
            }
            r[g] += phong__v_and(lit, (L->ij.x * f[g]) * kr);
            gr[g] += phong__v_and(lit, (L->ij.y * f[g]) * kg);
            b[g] += phong__v_and(lit, (L->ij.z * f[g]) * kb);
        }
    }
}

/* The ka Cd Ia term of group g's lanes (Cd per lane where the vertices carry
 * it and the material has no ambient colour of its own). */
PHONG__TEMPLATE void phong__ambient(const phong__shader *sh, const phong__frag_group *P,
                                    unsigned feat, int g, phong__vf *r, phong__vf *gr,
                                    phong__vf *b) {
    const int vcolor = (feat & PHONG__F_VCOLOR) && (sh->feat & PHONG__F_VCOLOR) && !sh->ambient_own;
    *r = vcolor ? P->dr[g] * sh->ka_ia.x : phong__v_set(sh->ambient.x);
    *gr = vcolor ? P->dg[g] * sh->ka_ia.y : phong__v_set(sh->ambient.y);
    *b = vcolor ? P->db[g] * sh->ka_ia.z : phong__v_set(sh->ambient.z);
}

/* The equation for a group of fragments: the viewer v, the ambient term,
 * then each light's Ij f (kd Cd n.l + ks Cs sp) added to the lanes it lights
 * (n.l > 0, f != 0). */
PHONG__TEMPLATE void phong__shade_group(const phong__shader *sh, phong__frag_group *P,
                                        unsigned feat) {
    phong__vec3_group v;
    int g;
    phong__normalize(P->nx, P->ny, P->nz, P->live);
    phong__viewer(sh, P, feat, &v);
    for (g = 0; g < PHONG__G; g++)
        phong__ambient(sh, P, feat, g, &P->r[g], &P->g[g], &P->b[g]);
    phong__add_lights(sh, P, feat, &v, P->r, P->g, P->b);
}

/* ---- vertex and facet lighting (Gouraud, flat) ---------------------------------------- */

/* The equation at W G vertices whose eye position, unit normal and Cd are in
 * P: phong_shade's operations in its order (the lights' terms summed from
 * zero, then added to the ambient term), lane by lane, so the colours are
 * its bits at the point (tests/test_lighting.c). Out of line: the front and the back call one copy.
 */
PHONG__FN void phong__light_eye(const phong__shader *sh, phong__frag_group *P) {
    phong__vf sr[PHONG__G], sg[PHONG__G], sb[PHONG__G], ar, ag, ab;
    phong__vec3_group v;
    int g;
    phong__viewer(sh, P, PHONG__F_ALL, &v);
    for (g = 0; g < PHONG__G; g++)
        sr[g] = sg[g] = sb[g] = phong__v_set(0.0f);
    phong__add_lights(sh, P, PHONG__F_ALL, &v, sr, sg, sb);
    for (g = 0; g < PHONG__G; g++) {
        phong__ambient(sh, P, PHONG__F_ALL, g, &ar, &ag, &ab);
        P->r[g] = ar + sr[g];
        P->g[g] = ag + sg[g];
        P->b[g] = ab + sb[g];
    }
}

/* Stores the colours of the live lanes of group g at a[o .. o + 2] of their
 * vertices, k the group's first vertex. */
PHONG__TEMPLATE void phong__put_vertex_rgb(const phong__frag_group *P, int g, float *a,
                                           size_t stride, int k, int o) {
    phong__lanes r, gg, b;
    int i;
    r.v = P->r[g], gg.v = P->g[g], b.v = P->b[g];
    for (i = 0; i < PHONG__W; i++)
        if (P->live[g] >> i & 1u) {
            float *d = a + (size_t)(k + g * PHONG__W + i) * stride + o;
            d[0] = r.f[i], d[1] = gg.f[i], d[2] = b.f[i];
        }
}

/* Each vertex's a[0..8] (eye position, unit normal, Cd) becomes its lit
 * colour in a[0..2] and, two-sided, the colour of its back (lit with -n) in
 * a[3..5], else zeros there; a vertex that is not finite takes its Cd, its
 * normal left (as the vertex stage did before it lit by vectors). */
PHONG__FN void PHONG__V(phong__light_vertices)(const phong__shader *sh, float *a, size_t stride,
                                               const unsigned *code, size_t code_stride, int n) {
    int k, g, i, j;
    for (k = 0; k < n; k += PHONG__W * PHONG__G) {
        phong__frag_group P;
        phong__lanes in[9];
        for (g = 0; g < PHONG__G; g++) {
            P.live[g] = 0;
            for (i = 0; i < PHONG__W; i++) {
                const int at = k + g * PHONG__W + i;
                for (j = 0; j < 9; j++)
                    in[j].f[i] = at < n ? a[(size_t)at * stride + (size_t)j] : 0.0f;
                if (at < n && code[(size_t)at * code_stride] != PHONG__NONFINITE)
                    P.live[g] |= 1u << i;
                else if (at < n)
                    memcpy(a + (size_t)at * stride, a + (size_t)at * stride + 6, 3 * sizeof(float));
            }
            P.px[g] = in[0].v, P.py[g] = in[1].v, P.pz[g] = in[2].v;
            P.nx[g] = in[3].v, P.ny[g] = in[4].v, P.nz[g] = in[5].v;
            P.dr[g] = in[6].v, P.dg[g] = in[7].v, P.db[g] = in[8].v;
        }
        phong__light_eye(sh, &P);
        for (g = 0; g < PHONG__G; g++) {
            phong__put_vertex_rgb(&P, g, a, stride, k, 0);
            P.nx[g] = -P.nx[g], P.ny[g] = -P.ny[g], P.nz[g] = -P.nz[g];
            if (!sh->two_sided)
                P.r[g] = P.g[g] = P.b[g] = phong__v_set(0.0f);
        }
        if (sh->two_sided)
            phong__light_eye(sh, &P);
        for (g = 0; g < PHONG__G; g++)
            phong__put_vertex_rgb(&P, g, a, stride, k, 3);
    }
}

/* The facets' centroids (a + (b + c)) (1/3), unit normals of (b - a) x (c - a)
 * (times nsign) and mean Cd, lane by lane, then lit by phong__light_eye:
 * phong_shade's bits at the centroid, W G facets at a time (a triangle lit
 * when drawn is a call with one facet). */
PHONG__FN void PHONG__V(phong__light_facets)(const phong__shader *sh, const float *const *fa,
                                             const float *nsign, float *rgb, int n) {
    const phong__vf third = phong__v_set(1.0f / 3.0f);
    int k, g, i, j, v;
    for (k = 0; k < n; k += PHONG__W * PHONG__G) {
        phong__frag_group P;
        phong__lanes sg[PHONG__G]; /* nsign */
        for (g = 0; g < PHONG__G; g++) {
            phong__lanes in[3][6]; /* per vertex: position, Cd */
            phong__vf e1[3], e2[3], mean[6];
            P.live[g] = 0;
            for (i = 0; i < PHONG__W; i++) {
                const int at = k + g * PHONG__W + i;
                for (v = 0; v < 3; v++)
                    for (j = 0; j < 6; j++)
                        in[v][j].f[i] = at < n ? fa[3 * at + v][j < 3 ? j : j + 3] : 0.0f;
                sg[g].f[i] = at < n ? nsign[at] : 1.0f;
                P.live[g] |= (unsigned)(at < n) << i;
            }
            for (j = 0; j < 6; j++) /* ctr = (pa + (pb + pc)) / 3, cd alike */
                mean[j] = (in[0][j].v + (in[1][j].v + in[2][j].v)) * third;
            for (j = 0; j < 3; j++) {
                e1[j] = in[1][j].v - in[0][j].v;
                e2[j] = in[2][j].v - in[0][j].v;
            }
            P.px[g] = mean[0], P.py[g] = mean[1], P.pz[g] = mean[2];
            P.dr[g] = mean[3], P.dg[g] = mean[4], P.db[g] = mean[5];
            P.nx[g] = e1[1] * e2[2] - e1[2] * e2[1]; /* phong_cross */
            P.ny[g] = e1[2] * e2[0] - e1[0] * e2[2];
            P.nz[g] = e1[0] * e2[1] - e1[1] * e2[0];
        }
        phong__normalize(P.nx, P.ny, P.nz, P.live); /* phong_normalize's bits */
        for (g = 0; g < PHONG__G; g++)
            P.nx[g] *= sg[g].v, P.ny[g] *= sg[g].v, P.nz[g] *= sg[g].v;
        phong__light_eye(sh, &P);
        for (g = 0; g < PHONG__G; g++)
            phong__put_vertex_rgb(&P, g, rgb, 3, k, 0);
    }
}

/* ---- colours to the target ------------------------------------------------------- */

/* Linear colours as rgba8 words: saturated (NaN to 0) and rounded, as
 * phong__to8, alpha 255. */
PHONG__TEMPLATE phong__vi phong__to8_words(phong__vf r, phong__vf g, phong__vf b) {
    const phong__vf zero = phong__v_set(0.0f), one = phong__v_set(1.0f);
    const phong__vf half = phong__v_set(0.5f);
    phong__vi r8 = phong__v_trunc(phong__v_min(phong__v_max(r, zero), one) * 255.0f + half);
    phong__vi g8 = phong__v_trunc(phong__v_min(phong__v_max(g, zero), one) * 255.0f + half);
    phong__vi b8 = phong__v_trunc(phong__v_min(phong__v_max(b, zero), one) * 255.0f + half);
    return phong__v_rgba_words(r8, g8, b8);
}

/* The colours of the lanes in `live` to pixels at[0..W): rgba8 words for a
 * linear target, sRGB and float through phong__store. */
PHONG__TEMPLATE void phong__store_frags(phong_target *t, const int32_t *at, unsigned live,
                                        phong__vf r, phong__vf g, phong__vf b) {
    float c[3][PHONG__W];
    int i;
    if (t->rgba8 && !t->srgb) {
        phong__v_scatter(t->rgba8, at, phong__to8_words(r, g, b), live);
        if (!t->rgb)
            return;
    }
    memcpy(c[0], &r, sizeof c[0]);
    memcpy(c[1], &g, sizeof c[1]);
    memcpy(c[2], &b, sizeof c[2]);
    if (t->rgba8 && t->srgb) {
        phong__store_lanes(t, 0, at, c[0], c[1], c[2], live);
        return;
    }
    if (!t->rgb)
        return;
    for (i = 0; i < PHONG__W; i++) /* float colours: the multisampled targets' common case */
        if (live >> i & 1u) {
            float *o = t->rgb + 3 * (size_t)at[i];
            o[0] = c[0][i];
            o[1] = c[1][i];
            o[2] = c[2][i];
        }
}

/* A depth plane's value as the depth buffer takes and tests it: clamped to
 * [0, 1], NaN to 0. The one clamp of spans, packed fragments and samples;
 * the test is phong__v_lt(z, stored). */
PHONG__TEMPLATE phong__vf phong__depth_clamp(phong__vf z) {
    return phong__v_min(phong__v_max(z, phong__v_set(0.0f)), phong__v_set(1.0f));
}

/* ---- flat and Gouraud spans ---------------------------------------------------------
 * A vector of pixels at a time along the span: the depth test, then the
 * colour (one per facet, or interpolated) stored where it passed; a span is
 * contiguous, so the stores are whole vectors. */

/* What a flat or Gouraud span reads, once per span into locals: a store
 * through a buffer may alias anything, so fields read through the context and
 * the triangle would be loaded again for every vector. */
typedef struct phong__span_in {
    phong_target *t;
    float *depth, *rgb; /* NULL: no depth test (write), no float colour */
    unsigned char *rgba8;
    int test, write, srgb;
    int32_t flat8;                                      /* the flat colour as stored in rgba8 */
    const float *flat;                                  /* and in rgb */
    float zr, dzdx, wr, dwdx, wlo, whi, ar[3], dadx[3]; /* the row's planes */
} phong__span_in;

/* One vector of n pixels (1 to W) from pixel p0, fx their offsets from the
 * reference pixel. `common` (a constant): the target is rgba8 and depth,
 * linear, tested and written, nothing else. Returns the pixels written. */
PHONG__TEMPLATE long phong__span_vector(const phong__span_in *s, size_t p0, phong__vf fx, int n,
                                        int mode, int common) {
    const phong__vf zero = phong__v_set(0.0f), one = phong__v_set(1.0f);
    const int test = common || s->test, write = common || s->write;
    const int srgb = !common && s->srgb;
    unsigned char *const rgba8 = s->rgba8;
    float *const rgb = common ? NULL : s->rgb;
    phong__vf z = phong__depth_clamp(s->zr + s->dzdx * fx);
    phong__vi m = PHONG__MASK(phong__v_rampi() < n);
    phong__vf r, g, b;
    unsigned bits;
    int i;
    if (test)
        m &= phong__v_lt(z, phong__v_loadn(s->depth + p0, n));
    bits = phong__v_bits(m);
    if (!bits)
        return 0;
    if (write)
        phong__v_storem(s->depth + p0, z, m, n);
    if (mode == PHONG__MODE_FLAT) {
        if (common || rgba8)
            phong__v_storem(rgba8 + 4 * p0, phong__v_as_f(phong__v_seti(s->flat8)), m, n);
        for (i = 0; rgb && i < PHONG__W; i++)
            if (bits >> i & 1u)
                memcpy(rgb + 3 * (p0 + (size_t)i), s->flat, sizeof(float) * 3);
        return phong__v_count(bits);
    }
    {
        phong__vf w = one / phong__v_min(phong__v_max(s->wr + s->dwdx * fx, phong__v_set(s->wlo)),
                                         phong__v_set(s->whi));
        r = (s->ar[0] + s->dadx[0] * fx) * w;
        g = (s->ar[1] + s->dadx[1] * fx) * w;
        b = (s->ar[2] + s->dadx[2] * fx) * w;
    }
    if ((common || rgba8) && !srgb) /* which clamps below at 0 itself */
        phong__v_storem(rgba8 + 4 * p0, phong__v_as_f(phong__to8_words(r, g, b)), m, n);
    if (rgb || srgb) {
        phong__lanes cl[3];
        r = phong__v_max(r, zero); /* interpolation can undershoot 0 by a rounding */
        g = phong__v_max(g, zero);
        b = phong__v_max(b, zero);
        cl[0].v = r, cl[1].v = g, cl[2].v = b;
        if (srgb)
            phong__store_lanes(s->t, p0, NULL, cl[0].f, cl[1].f, cl[2].f, bits);
        else
            phong__store_rgb_lanes(rgb, p0, NULL, cl[0].f, cl[1].f, cl[2].f, bits);
    }
    return phong__v_count(bits);
}

/* The vectors of a span [xa, xb) from pixel row + xa on. */
PHONG__TEMPLATE long phong__span_run(const phong__span_in *s, size_t row, int xa, int xb,
                                     phong__vf fx, int mode, int common) {
    long written = 0;
    int x;
    for (x = xa; x < xb; x += PHONG__W, fx += (float)PHONG__W)
        written += phong__span_vector(s, row + (size_t)x, fx, xb - x < PHONG__W ? xb - x : PHONG__W,
                                      mode, common);
    return written;
}

#ifdef PHONG__V_ANY_MASK
/* Two short spans, x[0..1] of buffer row `row` (pixel row y) and x[2..3] of
 * the next, 1 to W/2 pixels each, as one vector: the first in the low half of
 * the lanes, the second in the high half (the common target: rgba8 and depth,
 * tested and written). Each lane takes phong__span_vector's operations, its
 * own row's planes worked out in the lane, so the bits are those of two
 * vectors; a 256x256 span is 2 pixels, and a vector of 8 or 16 was mostly
 * empty. Gouraud only: a flat span costs too little for the pairing to pay
 * (256x256 flat took 5% longer, Gouraud 7% less). */
PHONG__TEMPLATE long phong__span_pair(const phong__span_in *s, const phong__tri *tr, size_t row,
                                      int width, int y, const int *x, int mode) {
    const int h = PHONG__W / 2;
    const phong__vf one = phong__v_set(1.0f);
    const phong__vi lane = phong__v_rampi(), hi = PHONG__MASK(lane >= h);
    const phong__vf fy =
        phong__v_sel(hi, phong__v_set((float)(y + 1 - tr->iy)), phong__v_set((float)(y - tr->iy)));
    const phong__vf fx = phong__v_sel(hi, phong__v_set((float)(x[2] - tr->ix - h)),
                                      phong__v_set((float)(x[0] - tr->ix))) +
                         phong__v_ramp();
    const size_t p0 = row + (size_t)x[0], p1 = row + (size_t)width + (size_t)x[2] - (size_t)h;
    const phong__vi lo_m = PHONG__MASK(lane < x[1] - x[0]) & ~hi;
    const phong__vi hi_m = PHONG__MASK(lane - h < x[3] - x[2]) & hi;
    const phong__vf z = phong__depth_clamp((tr->z0 + tr->dzdy * fy) + s->dzdx * fx);
    phong__vi m = (lo_m & phong__v_lt(z, phong__v_loadm(s->depth + p0, lo_m))) |
                  (hi_m & phong__v_lt(z, phong__v_loadm(s->depth + p1, hi_m)));
    phong__vi px = phong__v_seti(s->flat8);
    const unsigned bits = phong__v_bits(m);
    if (!bits)
        return 0;
    phong__v_storem(s->depth + p0, z, m & ~hi, h);
    phong__v_storem(s->depth + p1, z, m & hi, PHONG__W);
    if (mode != PHONG__MODE_FLAT) {
        const phong__vf w = one / phong__v_min(phong__v_max((tr->w0 + tr->dwdy * fy) + s->dwdx * fx,
                                                            phong__v_set(s->wlo)),
                                               phong__v_set(s->whi));
        px = phong__to8_words(((tr->a0[0] + tr->dady[0] * fy) + s->dadx[0] * fx) * w,
                              ((tr->a0[1] + tr->dady[1] * fy) + s->dadx[1] * fx) * w,
                              ((tr->a0[2] + tr->dady[2] * fy) + s->dadx[2] * fx) * w);
    }
    phong__v_storem(s->rgba8 + 4 * p0, phong__v_as_f(px), m & ~hi, h);
    phong__v_storem(s->rgba8 + 4 * p1, phong__v_as_f(px), m & hi, PHONG__W);
    return phong__v_count(bits);
}
#endif

/* The flat or Gouraud spans of rows y .. y + n - 1 (phong__span_fn), the
 * common target on a path of its own; the triangle's constants read once. */
PHONG__TEMPLATE void phong__span_flat_gouraud(phong__ctx *c, const phong__tri *tr, int y, int n,
                                              const int *x, int mode) {
    phong_target *t = c->t;
    phong__span_in s;
    int i, k, common;
    s.t = t;
    s.depth = t->depth;
    s.rgb = t->rgb;
    s.rgba8 = t->rgba8;
    s.test = t->depth && c->depth_test;
    s.write = t->depth && c->depth_write;
    s.srgb = t->srgb;
    memcpy(&s.flat8, tr->flat8, 4);
    s.flat = &tr->flat.x;
    s.dzdx = tr->dzdx;
    s.dwdx = tr->dwdx;
    s.wlo = tr->wmin;
    s.whi = tr->wmax;
    for (k = 0; k < 3; k++)
        s.dadx[k] = tr->dadx[k];
    common = s.test && s.write && s.rgba8 && !s.rgb && !s.srgb;
    for (i = 0; i < n; i++) {
        const int xa = x[2 * i], xb = x[2 * i + 1], yi = y + i;
        const size_t row = (size_t)(yi - c->row0) * (size_t)t->width;
        const float fy = (float)(yi - tr->iy);
        const phong__vf fx = (float)(xa - tr->ix) + phong__v_ramp(); /* whole numbers: exact */
        if (xa >= xb)
            continue;
#ifdef PHONG__V_ANY_MASK
        if (common && mode != PHONG__MODE_FLAT && i + 1 < n && xb - xa <= PHONG__W / 2 &&
            x[2 * i + 2] < x[2 * i + 3] && x[2 * i + 3] - x[2 * i + 2] <= PHONG__W / 2 &&
            t->width >= PHONG__W / 2) {
            c->pixels += phong__span_pair(&s, tr, row, t->width, yi, x + 2 * i, mode);
            i++; /* the next row's span is done too */
            continue;
        }
#endif
        s.zr = tr->z0 + tr->dzdy * fy;
        s.wr = tr->w0 + tr->dwdy * fy;
        for (k = 0; k < 3; k++)
            s.ar[k] = tr->a0[k] + tr->dady[k] * fy;
        phong__prefetch_row(t, row + (size_t)t->width, yi - c->row0 + 1, xa, xb);
        if (common)
            c->pixels += phong__span_run(&s, row, xa, xb, fx, mode, 1);
        else
            c->pixels += phong__span_run(&s, row, xa, xb, fx, mode, 0);
    }
}

PHONG__FN void phong__span_flat(phong__ctx *c, const phong__tri *tr, int y, int n, const int *x) {
    phong__span_flat_gouraud(c, tr, y, n, x, PHONG__MODE_FLAT);
}
PHONG__FN void phong__span_gouraud(phong__ctx *c, const phong__tri *tr, int y, int n,
                                   const int *x) {
    phong__span_flat_gouraud(c, tr, y, n, x, PHONG__MODE_GOURAUD);
}

/* ---- Phong: packed fragments ------------------------------------------------------
 * A span's pixels are depth-tested (and their depth written) a vector at a
 * time; those that pass join the context's fragment buffer, rows of one
 * triangle together, and are shaded PHONG__G vectors at a time when the
 * buffer fills and when the triangle ends. A triangle does not overlap
 * itself, so shading after all its tests gives the bits of shading at once;
 * short spans no longer leave lanes empty. */

/* The depth test of span [xa, xb) of row y; the passing pixels to the buffer. */
PHONG__TEMPLATE void phong__pack_row(phong__ctx *c, const phong__tri *tr, int y, int xa, int xb) {
    phong_target *t = c->t;
    phong__frags *F = c->frags;
    const size_t row = (size_t)(y - c->row0) * (size_t)t->width;
    const float fy = (float)(y - tr->iy), zr = tr->z0 + tr->dzdy * fy;
    const phong__vi lane = phong__v_rampi();
    float *const depth = t->depth;
    /* in locals: the stores below could alias the context and the triangle */
    const int test = depth && c->depth_test, write = depth && c->depth_write;
    const float dzdx = tr->dzdx;
    phong__vf fx = (float)(xa - tr->ix) + phong__v_ramp();
    long pixels = 0;
    int x, i;
    phong__prefetch_row(t, row + (size_t)t->width, y - c->row0 + 1, xa, xb);
    for (x = xa; x < xb; x += PHONG__W, fx += (float)PHONG__W) {
        const int n = xb - x < PHONG__W ? xb - x : PHONG__W;
        const size_t p0 = row + (size_t)x;
        phong__vf z = phong__depth_clamp(zr + dzdx * fx);
        phong__vi m = PHONG__MASK(lane < n);
        unsigned bits;
        if (test)
            m &= phong__v_lt(z, phong__v_loadn(depth + p0, n));
        bits = phong__v_bits(m);
        if (!bits)
            continue;
        if (write)
            phong__v_storem(depth + p0, z, m, n);
        pixels += phong__v_count(bits);
        if ((bits & (bits + 1u)) == 0u) {      /* the first lanes (the common case): the whole */
            phong__vi at = (int32_t)p0 + lane; /* vector, the lanes past them overwritten next */
            phong__vf vy = phong__v_set(fy);
            memcpy(F->fx + F->n, &fx, sizeof fx);
            memcpy(F->fy + F->n, &vy, sizeof vy);
            memcpy(F->at + F->n, &at, sizeof at);
            F->n += phong__v_count(bits);
        } else {
            for (i = 0; i < PHONG__W; i++)
                if (bits >> i & 1u) {
                    F->fx[F->n] = phong__v_lane(fx, i);
                    F->fy[F->n] = fy;
                    F->at[F->n] = (int32_t)p0 + i;
                    F->n++;
                }
        }
        if (F->n > PHONG__FRAGS - PHONG__W) /* no room for another vector */
            c->shade(c, tr, F->n - F->n % (PHONG__W * PHONG__G));
    }
    c->pixels += pixels;
}

/* The rows y .. y + n - 1 (phong__span_fn): each non-empty span tested and packed. */
PHONG__FN void phong__span_pack(phong__ctx *c, const phong__tri *tr, int y, int n, const int *x) {
    int i;
    for (i = 0; i < n; i++)
        if (x[2 * i] < x[2 * i + 1])
            phong__pack_row(c, tr, y + i, x[2 * i], x[2 * i + 1]);
}

/* Varying j at fragments (fx, fy) from the reference pixel, times w: the
 * plane as a span evaluates it, (a0 + dady fy) + dadx fx. */
PHONG__TEMPLATE phong__vf phong__varying(const phong__tri *tr, int j, phong__vf fx, phong__vf fy,
                                         phong__vf w) {
    return ((tr->a0[j] + tr->dady[j] * fy) + tr->dadx[j] * fx) * w;
}

/* The varyings of the group of fragments from k on, perspective-correct
 * (divided by the clamped 1/w): eye position, normal (whose planes setup
 * negates for a back face lit two-sided) and, when the vertices carry one,
 * colour. Each is
 * (a0 + dady fy) + dadx fx, as at a span's pixels. */
PHONG__TEMPLATE void phong__vary(const phong__shader *sh, const phong__tri *tr,
                                 const phong__frags *F, int k, unsigned feat,
                                 phong__frag_group *P) {
    const phong__vf one = phong__v_set(1.0f), zero = phong__v_set(0.0f);
    const phong__vf wlo = phong__v_set(tr->wmin), whi = phong__v_set(tr->wmax);
    const int vcolor = (feat & PHONG__F_VCOLOR) && (sh->feat & PHONG__F_VCOLOR);
    int g;
    for (g = 0; g < PHONG__G; g++) {
        phong__vf fx, fy, w;
        if (!P->live[g]) { /* padding of a triangle's last group */
            P->px[g] = P->py[g] = P->pz[g] = zero;
            P->nx[g] = P->ny[g] = P->nz[g] = zero;
            P->dr[g] = P->dg[g] = P->db[g] = zero;
            continue;
        }
        memcpy(&fx, F->fx + k + g * PHONG__W, sizeof fx);
        memcpy(&fy, F->fy + k + g * PHONG__W, sizeof fy);
        w = one / phong__v_min(phong__v_max((tr->w0 + tr->dwdy * fy) + tr->dwdx * fx, wlo), whi);
        P->px[g] = phong__varying(tr, 0, fx, fy, w);
        P->py[g] = phong__varying(tr, 1, fx, fy, w);
        P->pz[g] = phong__varying(tr, 2, fx, fy, w);
        P->nx[g] = phong__varying(tr, 3, fx, fy, w);
        P->ny[g] = phong__varying(tr, 4, fx, fy, w);
        P->nz[g] = phong__varying(tr, 5, fx, fy, w);
        if (vcolor) {
            P->dr[g] = phong__v_max(phong__varying(tr, 6, fx, fy, w), zero);
            P->dg[g] = phong__v_max(phong__varying(tr, 7, fx, fy, w), zero);
            P->db[g] = phong__v_max(phong__varying(tr, 8, fx, fy, w), zero);
        }
    }
}

/* Shades the first n fragments of the buffer (whole groups, or all of them
 * when the triangle ends) and keeps the rest for later. */
PHONG__TEMPLATE void phong__shade_frags(phong__ctx *c, const phong__tri *tr, int n, unsigned feat) {
    phong__frags *F = c->frags;
    int k, g, i;
    for (i = n; i % PHONG__W; i++) { /* a last, partial vector: the reference pixel */
        F->fx[i] = 0.0f;
        F->fy[i] = 0.0f;
    }
    for (k = 0; k < n; k += PHONG__W * PHONG__G) {
        phong__frag_group P;
        for (g = 0; g < PHONG__G; g++) {
            const int left = n - k - g * PHONG__W;
            P.live[g] = left >= PHONG__W ? PHONG__LANES : left > 0 ? (1u << left) - 1u : 0u;
        }
        phong__vary(c->sh, tr, F, k, feat, &P);
        phong__shade_group(c->sh, &P, feat);
        for (g = 0; g < PHONG__G; g++)
            if (P.live[g])
                phong__store_frags(c->t, F->at + k + g * PHONG__W, P.live[g], P.r[g], P.g[g],
                                   P.b[g]);
    }
    F->n -= n;
    if (!F->n) /* the end of a triangle: nothing kept */
        return;
    memmove(F->fx, F->fx + n, sizeof(float) * (size_t)F->n);
    memmove(F->fy, F->fy + n, sizeof(float) * (size_t)F->n);
    memmove(F->at, F->at + n, sizeof(int32_t) * (size_t)F->n);
}

/* ---- samples: coverage and depth tests -------------------------------------------
 * The pixels [p0, p1) of a multisampled row, a vector of samples at a time:
 * lane l is sample l % S of pixel l / S (S <= W), or a pixel's samples fill
 * S / W vectors. A sample is covered when its pixel is in the sample's span;
 * it passes when it is covered and nearer than its own depth, or than its
 * pixel's where the pixel is cleared (state 0: the clear writes no sample).
 * Depth is the spans' plane, clamp and test, at the sample. A pixel all of
 * whose samples passed becomes a one-sample pixel (state 2, its depth the
 * samples' nearest); one some passed goes to phong__ms_part. */

/* What every step reads, in locals: a byte store could alias the row's fields. */
typedef struct phong__sample_in {
    float *sd;
    const float *depth;
    const unsigned char *state;
    float dzdx;
    int test, write;
} phong__sample_in;

/* The depths vector v of a step's samples is tested against: their own,
 * or their pixel's where the pixel is cleared (state 0: the clear wrote no
 * sample; a draw's first triangle over a pixel), those lanes in *cleared. */
PHONG__TEMPLATE phong__vf phong__sample_depths(const phong__sample_in *in, size_t i, int v, int np,
                                               phong__vi pj, phong__vi *cleared, const int S) {
    const int px = S > PHONG__W ? 1 : PHONG__W / S, nl = np * S < PHONG__W ? np * S : PHONG__W;
    const float *const sd = in->sd + i * (size_t)S + (size_t)(v * PHONG__W);
    uint32_t words = 0; /* the pixels' states, a byte each, the first lowest */
    unsigned bits, live;
    int j;
    if (px == 1) {
        *cleared = phong__v_seti(-(int32_t)(in->state[i] == 0));
        return in->state[i] == 0 ? phong__v_set(in->depth[i]) : phong__v_load(sd);
    }
    for (j = 0; j < np; j++)
        words |= (uint32_t)in->state[i + (size_t)j] << (8 * j);
    *cleared = PHONG__MASK(((phong__v_seti((int32_t)words) >> (pj * 8)) & 255) == 0);
    live = nl < 32 ? (1u << nl) - 1u : ~0u;
    bits = phong__v_bits(*cleared) & live;
    if (bits == live) /* the pixel's depth, lane by lane */
        return phong__v_perm(phong__v_loadn(in->depth + i, np), pj);
    if (!bits)
        return nl < PHONG__W ? phong__v_loadn(sd, nl) : phong__v_load(sd);
    return phong__v_sel(*cleared, phong__v_perm(phong__v_loadn(in->depth + i, np), pj),
                        nl < PHONG__W ? phong__v_loadn(sd, nl) : phong__v_load(sd));
}

/* One step: the np pixels from pixel x (buffer index i), vector v of nv at
 * fo[v] (each lane's offset from the reference column). The passing
 * samples as bits; in *zmin, lane j S of pixel j's group: the nearest of
 * its samples' depths afterwards (and of 1), as the resolve takes it. The
 * sample depths are written where a sample passed or the pixel has depths
 * of its own: a cleared pixel no sample passed keeps its memory as it was. */
PHONG__TEMPLATE unsigned phong__sample_step(const phong__sample_in *in, const phong__vf *zr,
                                            const phong__vf *fo, const phong__vi *xa,
                                            const phong__vi *xb, const phong__vi *pj, int x,
                                            size_t i, int np, phong__vf *zmin, const int S) {
    const int nv = S > PHONG__W ? S / PHONG__W : 1, px = S > PHONG__W ? 1 : PHONG__W / S;
    const int nl = np * S < PHONG__W ? np * S : PHONG__W, tail = nv == 1 && np < px;
    const phong__vf one = phong__v_set(1.0f);
    const phong__vi live = PHONG__MASK(phong__v_rampi() < nl);
    phong__vf mn = one, out[PHONG_MAX_SAMPLES];
    phong__vi cleared = phong__v_seti(0);
    unsigned bits = 0u;
    int v, j;
    for (v = 0; v < nv; v++) {
        const phong__vf z = phong__depth_clamp(zr[v] + in->dzdx * fo[v]);
        const phong__vi xv = phong__v_seti(x) + pj[v];
        phong__vi pass = PHONG__MASK(xv >= xa[v]) & PHONG__MASK(xv < xb[v]);
        phong__vf d = one;
        if (tail)
            pass &= live;
        if (in->sd)
            d = phong__sample_depths(in, i, v, np, pj[v], &cleared, S);
        if (in->test)
            pass &= phong__v_lt(z, d);
        out[v] = in->write ? phong__v_sel(pass, z, d) : d;
        mn = phong__v_min(out[v], mn);
        bits |= phong__v_bits(pass) << (v * PHONG__W);
    }
    *zmin = phong__v_min_groups(mn, S < PHONG__W ? S : PHONG__W);
    if (!in->sd)
        return bits;
    if (nv > 1) { /* one pixel: all its vectors or none */
        if (bits || !phong__v_bits(cleared))
            for (v = 0; v < nv; v++)
                phong__v_store(in->sd + i * (size_t)S + (size_t)(v * PHONG__W), out[v]);
        return bits;
    }
    { /* the lanes to write, as bits: not those of cleared pixels no sample passed */
        const unsigned full = (1u << S) - 1u, lb = (1u << nl) - 1u;
        unsigned any = 0u, sm;
        for (j = 0; j < np; j++)
            any |= (bits >> (j * S) & full) ? full << (j * S) : 0u;
        sm = (~phong__v_bits(cleared) | any) & lb;
        if (sm == PHONG__LANES)
            phong__v_store(in->sd + i * (size_t)S, out[0]);
        else if (sm)
            phong__v_storem(
                in->sd + i * (size_t)S, out[0],
                PHONG__MASK(((phong__v_seti((int32_t)sm) >> phong__v_rampi()) & 1) != 0), nl);
    }
    return bits;
}

/* Vectors of one whole-pixel block (phong__sample_whole). */
#define PHONG__SAMPLE_BLOCK 2

/* The PHONG__SAMPLE_BLOCK vectors of pixels from buffer index i (S <= W:
 * W / S pixels a vector), inside every sample's span, the depth tested and
 * written: when the pixels are all cleared or all hold sample depths of
 * their own and every sample passes (a triangle's interior, the most of a
 * multisampled frame), what phong__sample_step and the run's bookkeeping
 * make of them (their sample depths, state 2, the nearest of the samples
 * and 1 as the pixel's depth, masks full), and 1; else 0, nothing written. */
PHONG__TEMPLATE int phong__sample_whole(const phong__sample_in *in, phong__vf zr, phong__vf fo,
                                        phong__vi pj, size_t i, unsigned *mask,
                                        unsigned char *state, float *depth, const int S) {
    const int px = PHONG__W / S, n = PHONG__SAMPLE_BLOCK * px;
    const phong__vf one = phong__v_set(1.0f);
    phong__vf z[PHONG__SAMPLE_BLOCK];
    float *const sd = in->sd + i * (size_t)S;
    unsigned any = 0, own = 1;
    int g, j;
    for (j = 0; j + 4 <= n; j += 4) { /* the states: all 0, or all 2 or 3; four a word */
        uint32_t w;
        memcpy(&w, in->state + i + (size_t)j, 4);
        any |= w;
        own &= (w | 0x01010101u) == 0x03030303u;
    }
    for (; j < n; j++) { /* and the rest a byte each: none past the block */
        const unsigned st = in->state[i + (size_t)j];
        any |= st;
        own &= (st | 1u) == 3u;
    }
    if (any && !own)
        return 0;
    for (g = 0; g < PHONG__SAMPLE_BLOCK; g++) {
        const phong__vf zg = phong__depth_clamp(zr + in->dzdx * (fo + (float)(g * px)));
        const phong__vf d =
            any ? phong__v_load(sd + g * PHONG__W)
                : phong__v_perm(phong__v_loadn(depth + i + (size_t)(g * px), px), pj);
        if (phong__v_bits(phong__v_lt(zg, d)) != PHONG__LANES)
            return 0;
        z[g] = zg;
    }
    for (g = 0; g < PHONG__SAMPLE_BLOCK; g++) {
        const phong__vf zmin = phong__v_min_groups(phong__v_min(z[g], one), S);
        phong__v_store(sd + g * PHONG__W, z[g]);
        for (j = 0; j < px; j++) {
            const size_t k = i + (size_t)(g * px + j);
            depth[k] = phong__v_lane(zmin, j * S);
            state[k] = 2;
        }
    }
    for (j = 0; j < n; j++)
        mask[j] = (1u << S) - 1u;
    return 1;
}

/* The tests of pixels [p0, p1) of buffer row `row` (ix: the reference
 * column), each pixel's mask of passing samples to mask[x - p0], the
 * pixels all passed and none did counted, the others queued (phong__ms_part). */
PHONG__TEMPLATE void phong__sample_run(phong__ms_row *R, unsigned *mask, size_t row, int p0, int p1,
                                       int ix, phong__ms_count *cnt, const int S) {
    const int nv = S > PHONG__W ? S / PHONG__W : 1, px = S > PHONG__W ? 1 : PHONG__W / S;
    const unsigned full = (1u << S) - 1u;
    phong__vf zr[PHONG_MAX_SAMPLES], fo[PHONG_MAX_SAMPLES];
    phong__vi xa[PHONG_MAX_SAMPLES], xb[PHONG_MAX_SAMPLES], pj[PHONG_MAX_SAMPLES];
    unsigned char *const state = R->state;
    float *const depth = R->depth;
    phong__sample_in in;
    int v, x, j, nfull = 0, nzero = 0;
    /* [whole_at, whole_end): the pixels in every sample's span, where whole
     * blocks are tried (one sample vector a pixel or more: never) */
    const int whole_n = S <= PHONG__W ? PHONG__SAMPLE_BLOCK * (PHONG__W / S) : 0;
    int whole_at = R->in0 > p0 ? R->in0 : p0;
    const int whole_end = !whole_n || !R->sd || !R->test || !R->write ? whole_at
                          : R->in1 < p1                               ? R->in1
                                                                      : p1;
    in.sd = R->sd;
    in.depth = depth;
    in.state = state;
    in.dzdx = R->dzdx;
    in.test = R->test;
    in.write = R->write;
    for (v = 0; v < nv; v++) { /* lanes v W .. v W + W - 1 of the row's values */
        phong__vf po, oy;
        memcpy(&oy, R->oy + v * PHONG__W, sizeof oy);
        zr[v] = R->z0 + R->dzdy * (R->fy + oy); /* the row's depth at the reference column */
        memcpy(&xa[v], R->xa + v * PHONG__W, sizeof xa[v]);
        memcpy(&xb[v], R->xb + v * PHONG__W, sizeof xb[v]);
        memcpy(&po, R->po + v * PHONG__W, sizeof po);
        memcpy(&pj[v], R->pj + v * PHONG__W, sizeof pj[v]);
        fo[v] = (float)(p0 - ix) + po; /* multiples of 1/16 under 2^17: exact, */
    }                                  /* and so is each step of px */
    for (x = p0; x < p1; x += px) {
        const int np = p1 - x < px ? p1 - x : px;
        const size_t i = row + (size_t)x;
        phong__vf zmin;
        unsigned bits;
        if (whole_n && x >= whole_at && x + whole_n <= whole_end) { /* a block of whole pixels */
            if (phong__sample_whole(&in, zr[0], fo[0], pj[0], i, mask + (x - p0), state, depth,
                                    S)) {
                fo[0] += (float)whole_n;
                nfull += whole_n;
                x += whole_n - px;
                continue;
            }
            whole_at = x + whole_n; /* not here: the next block, after the steps */
        }
        bits = phong__sample_step(&in, zr, fo, xa, xb, pj, x, i, np, &zmin, S);
        for (v = 0; v < nv; v++)
            fo[v] += (float)px;
        for (j = 0; j < np; j++) {
            const unsigned mk = bits >> (j * S) & full;
            mask[x + j - p0] = mk;
            if (mk == full) {
                state[i + (size_t)j] = 2;
                if (in.sd)
                    depth[i + (size_t)j] = phong__v_lane(zmin, j * S);
                nfull++;
            } else if (mk) {
                phong__ms_part(R, i + (size_t)j, mk);
            } else {
                nzero++;
            }
        }
    }
    cnt->nfull += nfull;
    cnt->nzero += nzero;
}

/* A phong__sample_fn: the count a constant in each instance. */
PHONG__FN void phong__sample_tests(phong__ms_row *R, unsigned *mask, size_t row, int p0, int p1,
                                   int ix, phong__ms_count *cnt) {
    if (R->n == 4)
        phong__sample_run(R, mask, row, p0, p1, ix, cnt, 4);
    else if (R->n == 8)
        phong__sample_run(R, mask, row, p0, p1, ix, cnt, 8);
    else
        phong__sample_run(R, mask, row, p0, p1, ix, cnt, 16);
}

/* ---- samples: the resolve --------------------------------------------------------
 * Pixels at[0 .. n) of a multisampled target, whose samples are written, a
 * vector of pixels at a time: phong__resolve_pixel's operations lane by
 * lane (the pairwise sums in sample order, the mean, the saturation and
 * rounding of phong__to8, the alphas' rounded mean, the nearest depth), so
 * the bits are the same; the samples are gathered, their misses overlap. */

/* The lanes' alphas (S of them each at sa + S at[l]): their rounded mean,
 * and in *differ the lanes whose alphas are not all one value. */
PHONG__TEMPLATE phong__vi phong__resolve_alpha(const unsigned char *sa, phong__vi at,
                                               unsigned *differ, const int S) {
    const phong__vi b = phong__v_seti(255), words = at * (S / 4);
    phong__vi sum = phong__v_seti(0), same = phong__v_seti(-1), first = phong__v_seti(0);
    int w, k;
    for (w = 0; w < S / 4; w++) { /* four alphas a word */
        const phong__vi a =
            phong__v_as_i(phong__v_gather((const float *)(const void *)sa, words + w));
        if (w == 0)
            first = a & b; /* all alike or not: any one of them will do */
        for (k = 0; k < 32; k += 8) {
            same &= PHONG__MASK((a >> k & b) == first);
            sum += a >> k & b;
        }
    }
    *differ = phong__v_bits(~same);
    return (sum + S / 2) >> (S == 4 ? 2 : S == 8 ? 3 : 4); /* / S */
}

/* Up to W pixels, at[0 .. m). */
PHONG__TEMPLATE void phong__resolve_group(phong_target *t, const int32_t *at, int m, const int S) {
    const phong__vf inv = phong__v_set(1.0f / (float)S); /* exact */
    const phong__vi pix = phong__v_as_i(phong__v_loadn(at, m)), base = pix * (3 * S);
    const unsigned live = PHONG__LANES >> (PHONG__W - m);
    phong__vf r[PHONG_MAX_SAMPLES], g[PHONG_MAX_SAMPLES], b[PHONG_MAX_SAMPLES];
    float lr[PHONG__W], lg[PHONG__W], lb[PHONG__W];
    unsigned differ = 0u;
    int k, h, l;
    for (k = 0; k < S; k++) {
        r[k] = phong__v_gather(t->sample_rgb, base + 3 * k);
        g[k] = phong__v_gather(t->sample_rgb, base + (3 * k + 1));
        b[k] = phong__v_gather(t->sample_rgb, base + (3 * k + 2));
    }
    for (h = S / 2; h > 0; h /= 2)
        for (k = 0; k < h; k++) { /* sample k = samples 2k + 2k+1 */
            r[k] = r[2 * k] + r[2 * k + 1];
            g[k] = g[2 * k] + g[2 * k + 1];
            b[k] = b[2 * k] + b[2 * k + 1];
        }
    r[0] *= inv;
    g[0] *= inv;
    b[0] *= inv;
    memcpy(lr, &r[0], sizeof lr);
    memcpy(lg, &g[0], sizeof lg);
    memcpy(lb, &b[0], sizeof lb);
    for (l = 0; l < m; l++) {
        float *const o = t->rgb + 3 * (size_t)at[l];
        o[0] = lr[l];
        o[1] = lg[l];
        o[2] = lb[l];
    }
    if (t->rgba8) {
        const phong__vi a = t->sample_alpha ? phong__resolve_alpha(t->sample_alpha, pix, &differ, S)
                                            : phong__v_seti(255);
        differ &= live;
        if (!t->srgb) /* the common target: whole words, alpha in the high byte */
            phong__v_scatter(t->rgba8, at,
                             phong__v_alpha_words(phong__to8_words(r[0], g[0], b[0]), a),
                             live & ~differ);
        if (t->srgb || differ) { /* sRGB, straight alpha: a lane at a time */
            int32_t al[PHONG__W];
            memcpy(al, &a, sizeof al);
            phong__resolve_lanes(t, at, lr, lg, lb, al, t->srgb ? live : differ, differ);
        }
    }
    if (t->sample_depth) {
        const phong__vi at_s = pix * S;
        phong__vf z = phong__v_gather(t->sample_depth, at_s);
        for (k = 1; k < S; k++) {
            const phong__vf zk = phong__v_gather(t->sample_depth, at_s + k);
            z = phong__v_sel(phong__v_lt(zk, z), zk, z);
        }
        memcpy(lr, &z, sizeof lr);
        for (l = 0; l < m; l++)
            t->depth[at[l]] = lr[l];
    }
}

/* A phong__resolve_fn: the count a constant in each instance. */
PHONG__FN void phong__resolve_list(phong_target *t, const int32_t *at, int n) {
    int k;
    if ((uint64_t)t->width * (uint64_t)t->height * 3u * (uint64_t)t->samples >
        PHONG__GATHER_LIMIT) {
        for (k = 0; k < n; k++) /* the gathers' indices would not fit: one by one */
            phong__resolve_lanes(t, at + k, NULL, NULL, NULL, NULL, 1u, 1u);
        return;
    }
    for (k = 0; k < n; k += PHONG__W) {
        const int m = n - k < PHONG__W ? n - k : PHONG__W;
        if (t->samples == 4)
            phong__resolve_group(t, at + k, m, 4);
        else if (t->samples == 8)
            phong__resolve_group(t, at + k, m, 8);
        else
            phong__resolve_group(t, at + k, m, 16);
    }
}

/* A phong__fill_fn: whole vectors, then the words left. */
PHONG__FN void PHONG__V(phong__fill)(void *p, size_t n, uint32_t w) {
    const phong__vi v = phong__v_seti((int32_t)w);
    unsigned char *o = (unsigned char *)p;
    size_t i = 0;
    for (; i + PHONG__W <= n; i += PHONG__W)
        memcpy(o + 4 * i, &v, sizeof v);
    for (; i < n; i++)
        memcpy(o + 4 * i, &w, 4);
}

/* One shading kernel per constant feature mask (Mesa's s_tritemp idea: one
 * template, instantiated with the features fixed; the last is general). */
#define PHONG__SHADE_FN(id, mask)                                                             \
    PHONG__FN void PHONG__V(phong__shade_##id)(phong__ctx * c, const phong__tri *tr, int n) { \
        phong__shade_frags(c, tr, n, (mask));                                                 \
    }
PHONG__KERNELS(PHONG__SHADE_FN)
#undef PHONG__SHADE_FN

/* This instruction set's kernels, as phong__kernels_of hands them out. */
#define PHONG__SHADE_ENTRY(id, mask) PHONG__V(phong__shade_##id),
static const phong__kernels PHONG__V(phong__kernels) = {phong__span_flat,
                                                        phong__span_gouraud,
                                                        phong__span_pack,
                                                        {PHONG__KERNELS(PHONG__SHADE_ENTRY)},
                                                        PHONG__V(phong__light_vertices),
                                                        PHONG__V(phong__light_facets),
                                                        PHONG__V(phong__fill),
                                                        phong__sample_tests,
                                                        phong__resolve_list};
#undef PHONG__SHADE_ENTRY

/* The pass's renames stay: the next pass defines them again, the same. */
#undef PHONG__MASK
#undef PHONG__LANES
#undef PHONG__ALL16
#undef PHONG__ALL16S
#undef PHONG__W
#undef PHONG__G
#undef PHONG__LAYER
#undef PHONG__SUFFIX
#if defined(__clang__)
#pragma float_control(pop)
#ifdef PHONG__PASS_TARGET
#pragma clang attribute pop
#undef PHONG__PASS_TARGET
#endif
#elif defined(__GNUC__)
#pragma GCC pop_options
#endif
#endif /* PHONG__KERNEL_PASS */

/*
------------------------------------------------------------------------------
This software is available under 2 licenses -- choose whichever you prefer.
------------------------------------------------------------------------------
ALTERNATIVE A - MIT License
Copyright (c) 2026 the phong.h authors
Permission is hereby granted, free of charge, to any person obtaining a copy of
this software and associated documentation files (the "Software"), to deal in
the Software without restriction, including without limitation the rights to
use, copy, modify, merge, publish, distribute, sublicense, and/or sell copies
of the Software, and to permit persons to whom the Software is furnished to do
so, subject to the following conditions:
The above copyright notice and this permission notice shall be included in all
copies or substantial portions of the Software.
THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR
IMPLIED, INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY,
FITNESS FOR A PARTICULAR PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL THE
AUTHORS OR COPYRIGHT HOLDERS BE LIABLE FOR ANY CLAIM, DAMAGES OR OTHER
LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR OTHERWISE, ARISING FROM,
OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER DEALINGS IN THE
SOFTWARE.
------------------------------------------------------------------------------
ALTERNATIVE B - Public Domain (www.unlicense.org)
This is free and unencumbered software released into the public domain.
Anyone is free to copy, modify, publish, use, compile, sell, or distribute this
software, either in source code form or as a compiled binary, for any purpose,
commercial or non-commercial, and by any means.
In jurisdictions that recognize copyright laws, the author or authors of this
software dedicate any and all copyright interest in the software to the public
domain. We make this dedication for the benefit of the public at large and to
the detriment of our heirs and successors. We intend this dedication to be an
overt act of relinquishment in perpetuity of all present and future rights to
this software under copyright law.
THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR
IMPLIED, INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY,
FITNESS FOR A PARTICULAR PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL THE
AUTHORS BE LIABLE FOR ANY CLAIM, DAMAGES OR OTHER LIABILITY, WHETHER IN AN
ACTION OF CONTRACT, TORT OR OTHERWISE, ARISING FROM, OUT OF OR IN CONNECTION
WITH THE SOFTWARE OR THE USE OR OTHER DEALINGS IN THE SOFTWARE.
------------------------------------------------------------------------------
*/
