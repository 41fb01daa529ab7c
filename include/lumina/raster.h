/* lumina/raster.h: the pipeline from shaded vertices to pixels, one stage a file.
 *
 *   vertex.c  run the vertex shader on every vertex              -> lum_clip_vertex
 *   clip.c    clip each triangle in homogeneous clip space        -> a convex polygon
 *   setup.c   divide, viewport, snap, edge equations, cull        -> lum_setup_triangle
 *   raster.c  8x8 blocks, coverage, depth test, fragment batches  -> the framebuffer
 *   draw.c    runs the four for one draw call
 *
 * Conventions (stated once, here):
 *   - window space: x right, y DOWN, origin at the top-left corner of the image (PNG row
 *     order), pixel (i, j) has its centre at (i + 0.5, j + 0.5), as D3D11 section 3.3.1;
 *   - fixed-point raster: vertices snapped to 1/2^subpixel_bits of a pixel, round to
 *     nearest even (D3D11 section 3.4.1), edge functions exact in 64-bit integers;
 *   - fill rule: top-left (D3D11 section 3.4.2.1): a pixel centre exactly on an edge belongs
 *     to the triangle if the edge is a top edge (horizontal, above the interior) or a left
 *     edge, so triangles sharing an edge cover each pixel exactly once;
 *   - front faces are counter-clockwise as seen on screen (OpenGL's GL_CCW, y up);
 *   - depth is reversed-Z: z/w in [0, 1], 1 at the near plane and falling towards 0 with
 *     distance (near / distance under an infinite far plane), a float per pixel, cleared to
 *     0, test GREATER (the nearer surface has the larger depth), interpolated linearly in
 *     screen space; varyings perspective-correctly. Why reversed: docs/accuracy.md, "Depth
 *     precision" (the smallest separation that does not z-fight, measured both ways).
 */
#ifndef LUMINA_RASTER_H
#define LUMINA_RASTER_H

#include <stdint.h>

#include "lumina/error.h"
#include "lumina/options.h"
#include "lumina/shader.h"

/* The largest image: 16384 x 16384 (1 GiB of colour and depth; checked before allocation). */
#define LUM_MAX_IMAGE_SIZE 16384

/* Guard band: after clipping, every window coordinate lies in [-G, G] with
 * G = LUM_GUARD_BAND_PIXELS, so a snapped coordinate needs at most
 * log2(G) + subpixel_bits + 1 = 16 + 8 + 1 = 25 bits, and an edge function (the difference
 * of two products of 26-bit differences) at most 2 * 26 + 1 = 53 bits: exact in int64_t
 * with 10 bits to spare. Triangles reaching further out are clipped against the guard-band
 * planes in clip space (clip.c, in double); setup drops any vertex that rounding still left
 * beyond 2G (55 bits), so the edge functions never overflow. */
#define LUM_GUARD_BAND_PIXELS 65536

typedef struct {
    int width, height;
    uint8_t *rgba; /* width * height * 4, row 0 at the top */
    float *depth;  /* width * height, z/w in [0, 1], 1 nearest (reversed-Z) */
} lum_framebuffer;

/* framebuffer.c */
bool lum_framebuffer_init(lum_framebuffer *fb, int width, int height, lum_error *err);
void lum_framebuffer_free(lum_framebuffer *fb);
/* The cleared depth: 0, the far plane's (or infinitely far under an infinite far plane). */
#define LUM_DEPTH_CLEAR 0.0f

/* Fill colour (clamped and quantized like any fragment) and depth LUM_DEPTH_CLEAR. */
void lum_framebuffer_clear(lum_framebuffer *fb, lum_vec4 color);
/* round(clamp(c, 0, 1) * 255): NaN becomes 0, so no NaN ever reaches a pixel. Inline: the
 * raster loop calls it four times per fragment. The two steps are apart so that a batch
 * can run each in its own loop, which the compiler vectorizes (raster.c's store_batch). */
static inline float lum_clamp_channel(float c)
{
    /* Written so that NaN fails the first comparison and becomes 0; two selects one after
     * the other (not nested), which vectorize. */
    float nonnegative = c > 0.0f ? c : 0.0f;
    return nonnegative < 1.0f ? nonnegative : 1.0f;
}
static inline uint8_t lum_round_channel(float clamped)
{
    return (uint8_t)(clamped * 255.0f + 0.5f);
}
static inline uint8_t lum_quantize_channel(float c)
{
    return lum_round_channel(lum_clamp_channel(c));
}
void lum_framebuffer_store(lum_framebuffer *fb, int x, int y, lum_vec4 color);

/* What each stage did during one draw (or a whole frame, summed). */
typedef struct {
    long vertices_shaded;
    long vertices_position_only; /* of those, given only their clip position (flat shading) */
    long triangles_in;
    long triangles_discarded_nonfinite; /* NaN or infinite clip coordinates */
    long triangles_outside;             /* trivially outside one clip plane */
    long triangles_clipped;             /* crossed a clip plane and were cut */
    long clip_triangles_out;            /* pieces made by clipping */
    long triangles_zero_area;           /* degenerate after snapping */
    long triangles_culled;              /* back or front face culling */
    long triangles_rasterized;
    long blocks_visited, blocks_rejected, blocks_accepted_whole;
    long fragments_covered, fragments_passed_depth; /* every fragment that passes is shaded */
    /* with lum_draw_call.measure_time: seconds spent in each stage */
    double seconds_vertex, seconds_clip, seconds_setup, seconds_raster;
} lum_stats;

/* ---- vertex stage output, clip stage in/out: lum_clip_vertex (shader.h) ---- */

/* Run the vertex shader on each of `count` vertices (vertex.c); with `full` (one flag a
 * vertex, or NULL for all) only on the flagged ones, and the program's position function on
 * the others, whose varyings are set to 0 (clipping interpolates them; nothing shows them). */
void lum_shade_vertices(const lum_program *p, const lum_vertex_in *in, int count,
                        const uint8_t *full, lum_clip_vertex *out);

/* provoking[v] = 1 if vertex v is the last (provoking) vertex of one of the triangles, else 0,
 * for the vertex_count vertices; indices out of range are skipped, as the draw skips them.
 * Returns how many are marked. */
int lum_mark_provoking_vertices(const uint32_t *indices, int triangle_count, int vertex_count,
                                uint8_t *provoking);

/* Enough for a triangle clipped by every plane clip.c uses (3 + one per plane). */
#define LUM_CLIP_MAX_VERTICES 12

typedef struct {
    bool far_plane;         /* clip 0 <= z <= w (finite far), or only z <= w */
    float guard_x, guard_y; /* |x| <= guard_x * w, |y| <= guard_y * w keeps the guard band */
} lum_clip_planes;

/* The clip planes for a viewport of width x height pixels. */
lum_clip_planes lum_clip_planes_for_viewport(int width, int height, bool finite_far);

/* Clip the triangle against z <= w (near), z >= 0 (far, if enabled), the guard band and
 * w > 0. Writes the convex polygon (in the triangle's winding) to out and returns its vertex
 * count, 0 if nothing is left; *clipped tells whether any plane cut the triangle. When none
 * did (nearly every triangle), out is not written and 3 is returned: the polygon is `in`
 * itself, which the caller draws without a copy. Vertices
 * inside all planes are copied bit-exactly; a new vertex on edge AB is computed from one
 * fixed endpoint of the edge (the inside one; for the w > 0 plane the outside one, which
 * lies near w = 0), so clipping AB and BA gives identical bits (no cracks between
 * neighbours). Varyings are interpolated in clip space, which is perspective-correct. */
int lum_clip_triangle(const lum_clip_vertex *const in[3], const lum_clip_planes *planes,
                      int varying_count, lum_clip_vertex out[LUM_CLIP_MAX_VERTICES], bool *clipped);

/* ---- setup stage ---- */

/* One edge function, positive inside the triangle.
 * Fixed path: E(X, Y) = a X + b Y + c over snapped coordinates (units of 2^-subpixel_bits),
 * exact in int64_t. Float path: E(x, y) = fa (x - fx) + fb (y - fy) in pixels, with (fx, fy)
 * a vertex of the edge, in single precision and unsnapped (for study: it is not exact). */
typedef struct {
    int64_t a, b, c;
    int64_t bias; /* 0 for top-left edges, 1 otherwise: covered iff E - bias >= 0 */
    float fa, fb, fx, fy;
    bool top_left;
} lum_edge;

typedef struct {
    lum_raster_mode mode;
    int subpixel_bits;
    /* Window position of each vertex after the viewport transform, in pixels (float path)
     * and snapped (fixed path). Edge k is opposite vertex k: from v[k+1] to v[k+2]. */
    double wx[3], wy[3];
    int64_t sx[3], sy[3];
    lum_edge edge[3];
    double inv_area2; /* 1 / (twice the signed area), in the units of the edges */
    float z[3];       /* window depth z/w per vertex */
    float inv_w[3];   /* 1/w per vertex, for perspective-correct varyings */
    const float *varyings[3];
    const float *provoking; /* FLAT varyings come from here (the original triangle's last vertex) */
    bool front_facing;
    bool clipped; /* a piece of a triangle that clipping cut (set by draw.c) */
    /* Bit j set: the edge from vertex j to vertex j+1 is on the outline of the clipped
     * polygon, not a diagonal of the fan draw.c splits it into (set by draw.c; all three
     * for an unclipped triangle). The wireframe AOV draws only these. */
    unsigned outline_edges;
    int min_x, min_y, max_x, max_y; /* pixel bounding box, clamped to the viewport, inclusive */
} lum_setup_triangle;

typedef enum {
    LUM_SETUP_OK,
    LUM_SETUP_ZERO_AREA,
    LUM_SETUP_CULLED,
    LUM_SETUP_OUTSIDE_VIEWPORT
} lum_setup_result;

/* Snap a window coordinate to 2^-bits of a pixel, round to nearest even. */
int64_t lum_snap(double window_coord, int subpixel_bits);

/* Set up the triangle (a, b, c) for a viewport of width x height. */
lum_setup_result lum_setup(lum_setup_triangle *t, const lum_clip_vertex *a,
                           const lum_clip_vertex *b, const lum_clip_vertex *c,
                           const float *provoking, int width, int height, lum_raster_mode mode,
                           int subpixel_bits, lum_cull cull);

/* Whether the pixel centre (px, py) is covered, by the exact rule of the triangle's mode. */
bool lum_setup_covers(const lum_setup_triangle *t, int px, int py);

/* ---- raster stage ---- */
typedef struct {
    bool depth_test; /* GREATER (reversed-Z); false: every covered fragment passes */
    bool depth_write;
} lum_depth_state;

/* a + b + c with the largest term added last: float addition is commutative, so the sum
 * depends only on the three values, not on which vertex is which, and a triangle's depth
 * does not change when its vertices are listed in another order (tests/test_hard_raster.c).
 * The depth of a fragment is lum_depth_sum(lambda_0 z_0, lambda_1 z_1, lambda_2 z_2). */
static inline float lum_depth_sum(float a, float b, float c)
{
    if (a > c) {
        float s = a;
        a = c;
        c = s;
    }
    if (b > c) {
        float s = b;
        b = c;
        c = s;
    }
    return (a + b) + c;
}

/* Screen-space barycentric weights of pixel (x, y) in t: lambda_k = E_k(p) / E_k(v_k). */
void lum_raster_barycentrics(const lum_setup_triangle *t, int x, int y, float lambda[3]);

/* Perspective-correct weights from screen-space ones:
 *   mu_k = (lambda_k / w_k) / sum_j (lambda_j / w_j)   (GL 2.1 eq. 3.8). */
void lum_raster_perspective_weights(const lum_setup_triangle *t, const float lambda[3],
                                    float mu[3]);

/* The varyings of one fragment with weights lambda, by each varying's qualifier. */
void lum_raster_interpolate(const lum_setup_triangle *t, const lum_program *p,
                            const float lambda[3], float out[LUM_MAX_VARYINGS]);

/* Optional observers of a draw, for the tools that show what the rasterizer does (AOVs,
 * the pixel probe, --stats): NULL in a plain render, so the raster loop pays one pointer
 * test per block. triangle_id is the index of the triangle in the draw call (the pieces
 * of a clipped triangle share it). */
typedef struct {
    void *ctx;
    /* each triangle that setup accepted, before it is rasterized */
    void (*triangle)(void *ctx, const lum_setup_triangle *t, int triangle_id);
    /* each 8x8 block with covered pixels: bit j*8+i is pixel (bx+i, by+j); `passed` are
     * those that passed the depth test and were shaded */
    void (*block)(void *ctx, const lum_setup_triangle *t, const lum_program *p, int triangle_id,
                  int bx, int by, uint64_t covered, uint64_t passed);
} lum_raster_hooks;

void lum_raster_triangle(lum_framebuffer *fb, const lum_setup_triangle *t, const lum_program *p,
                         lum_depth_state depth, int triangle_id, const lum_raster_hooks *hooks,
                         lum_stats *stats);

/* The part of lum_raster_triangle inside the screen tile [x0, x1] x [y0, y1] (inclusive,
 * sides multiples of 8 or the viewport's edges), for the threaded draw: no hooks, and the
 * triangle is not counted in stats->triangles_rasterized (the caller counts it once). */
void lum_raster_triangle_in_tile(lum_framebuffer *fb, const lum_setup_triangle *t,
                                 const lum_program *p, lum_depth_state depth, int x0, int y0,
                                 int x1, int y1, lum_stats *stats);

/* ---- one draw call (draw.c) ---- */
typedef struct lum_thread_pool lum_thread_pool;

/* The memory a draw call works in, kept from one call to the next: a frame drawn again
 * allocates nothing and touches no new pages (freed, the shaded-vertex array of a large mesh
 * went back to the kernel each frame and every page of it faulted again, which cost more
 * than shading it). Start it zeroed; lum_draw grows it to what a call needs; free it with
 * lum_draw_scratch_free. One draw at a time may use a scratch. */
typedef struct {
    lum_clip_vertex *shaded; /* the vertex stage's output, one per vertex */
    int shaded_capacity;
    uint8_t *provoking; /* per vertex: a triangle's provoking vertex (flat programs only) */
    int provoking_capacity;
    /* the threaded draw's buffers (draw.c): set-up triangles, clip pieces' vertices, and
     * the lists of triangles per screen tile */
    lum_setup_triangle *pending;
    int pending_capacity;
    lum_clip_vertex *clip_pool;
    int clip_pool_capacity;
    int *tile_first;
    int tile_first_capacity;
    int *tile_tris;
    int tile_tris_capacity;
} lum_draw_scratch;

void lum_draw_scratch_free(lum_draw_scratch *s);

typedef struct {
    const lum_vertex_in *vertices;
    int vertex_count;
    const uint32_t *indices; /* 3 per triangle */
    int triangle_count;
    lum_program program;
    lum_raster_mode raster;
    int subpixel_bits;
    lum_cull cull;
    bool finite_far; /* whether to clip against the far plane */
    lum_depth_state depth;
    const lum_raster_hooks *hooks; /* NULL, or observers (above) */
    bool
        measure_time; /* fill the stats' per-stage seconds (costs a clock read per stage and triangle) */
    /* Threads for the vertex stage and the screen tiles, or NULL for one. With hooks the
     * draw runs on one thread (the observers see triangles in order). The image is the
     * same for any number of threads. */
    lum_thread_pool *pool;
    /* Memory kept across calls (above), or NULL: the call allocates its own and frees it. */
    lum_draw_scratch *scratch;
} lum_draw_call;

/* Shade, clip, set up and rasterize every triangle of the call. False (err filled) only if
 * memory for the shaded vertices (or the threaded draw's buffers) cannot be had. */
bool lum_draw(lum_framebuffer *fb, const lum_draw_call *call, lum_stats *stats, lum_error *err);

#endif
