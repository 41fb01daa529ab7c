/* test_raster.c: setup, clipping and rasterization, checked without any scene or lighting.
 *
 * Triangles are given directly in window coordinates (pixels, y down) through clip vertices
 * with w = 1, and drawn with tiny programs: a coverage counter, a depth writer, a varying
 * probe. The fixed-point rasterizer is compared bit for bit with a slow reference written
 * here from the rules alone (64-bit edge functions at every pixel centre).
 */
#define _GNU_SOURCE
#include <fenv.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lumina/raster.h"

#define W 64
#define H 64

/* ---- test programs ---------------------------------------------------------------- */

/* Uniforms of the counting program: one counter per pixel, +1 per fragment shaded. */
typedef struct {
    int width;
    int *count;
    float *last_varying; /* varying 0 of the last fragment at each pixel */
} counter_uniforms;

static lum_vec4 passthrough_vs(const void *u, const lum_vertex_in *in, float *out)
{
    (void)u;
    /* position.xy carries clip x, y; position.z clip z; color.x the clip w; normal.x is
     * varying 0, so tests can set positions and one varying directly. */
    out[0] = in->normal.x;
    return (lum_vec4){in->position.x, in->position.y, in->position.z, in->color.x};
}

static void counting_fs(const void *uniforms, const lum_fragment_batch *b, lum_vec4 *out)
{
    const counter_uniforms *u = uniforms;
    for (int i = 0; i < b->count; i++) {
        u->count[b->y[i] * u->width + b->x[i]]++;
        if (u->last_varying)
            u->last_varying[b->y[i] * u->width + b->x[i]] = b->varying[0][i];
        out[i] = (lum_vec4){1, 1, 1, 1};
    }
}

static lum_program counting_program(const counter_uniforms *u, lum_interp interp)
{
    lum_program p = {passthrough_vs, counting_fs, u, 1, {interp}};
    return p;
}

/* A vertex at window position (wx, wy), depth z, clip w, carrying varying value v. */
static lum_vertex_in window_vertex(double wx, double wy, float z, float w, float v, int width,
                                   int height)
{
    double ndc_x = 2.0 * wx / width - 1.0, ndc_y = 1.0 - 2.0 * wy / height;
    lum_vertex_in r = {0};
    r.position = (lum_vec3){(float)(ndc_x * w), (float)(ndc_y * w), z * w};
    r.color.x = w;
    r.normal.x = v;
    return r;
}

typedef struct {
    lum_framebuffer fb;
    int *count;
    counter_uniforms u;
} target;

static void target_init(target *t, int width, int height)
{
    assert_true(lum_framebuffer_init(&t->fb, width, height, NULL));
    lum_framebuffer_clear(&t->fb, (lum_vec4){0, 0, 0, 1});
    t->count = calloc((size_t)width * height, sizeof *t->count);
    assert_non_null(t->count);
    t->u = (counter_uniforms){width, t->count, NULL};
}

static void target_free(target *t)
{
    lum_framebuffer_free(&t->fb);
    free(t->count);
    free(t->u.last_varying);
}

/* Draw triangles given as window-space vertex triples, no depth test. */
static void draw_window_triangles(target *t, const double (*xy)[2], int triangle_count,
                                  lum_raster_mode mode, int bits)
{
    int n = triangle_count * 3;
    lum_vertex_in *v = malloc(sizeof *v * (size_t)n);
    uint32_t *idx = malloc(sizeof *idx * (size_t)n);
    assert_non_null(v);
    assert_non_null(idx);
    for (int i = 0; i < n; i++) {
        v[i] = window_vertex(xy[i][0], xy[i][1], 0.5f, 1.0f, 0.0f, t->fb.width, t->fb.height);
        idx[i] = (uint32_t)i;
    }
    lum_draw_call call = {
        .vertices = v, .vertex_count = n, .indices = idx, .triangle_count = triangle_count,
        .program = counting_program(&t->u, LUM_INTERP_SMOOTH), .raster = mode,
        .subpixel_bits = bits, .cull = LUM_CULL_NONE, .finite_far = true,
        .depth = {.depth_test = false, .depth_write = false},
    };
    lum_stats stats = {0};
    assert_true(lum_draw(&t->fb, &call, &stats, NULL));
    free(v);
    free(idx);
}

static int count_value(const target *t, int value)
{
    int n = 0;
    for (int i = 0; i < t->fb.width * t->fb.height; i++)
        n += t->count[i] == value;
    return n;
}

/* ---- the reference rasterizer -------------------------------------------------------- */

/* orient2d over snapped coordinates, exact in 64 bits: positive when c is to the right of
 * a->b on a y-down screen... whichever sign; the reference only needs consistency. */
static int64_t orient(int64_t ax, int64_t ay, int64_t bx, int64_t by, int64_t cx, int64_t cy)
{
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
}

/* D3D11's top-left rule, written from its text: with the triangle made clockwise on a
 * y-down screen (positive orient), a top edge is exactly horizontal and goes right
 * (dy == 0, dx > 0), a left edge goes up (dy < 0). */
static bool reference_top_left(int64_t ax, int64_t ay, int64_t bx, int64_t by)
{
    return (ay == by && bx > ax) || by < ay;
}

static bool reference_covers(const int64_t sx[3], const int64_t sy[3], int bits, int px, int py)
{
    int64_t x[3] = {sx[0], sx[1], sx[2]}, y[3] = {sy[0], sy[1], sy[2]};
    int64_t area = orient(x[0], y[0], x[1], y[1], x[2], y[2]);
    if (area == 0)
        return false;
    if (area < 0) { /* make it clockwise on screen */
        int64_t tx = x[1], ty = y[1];
        x[1] = x[2]; y[1] = y[2];
        x[2] = tx; y[2] = ty;
    }
    int64_t one = (int64_t)1 << bits;
    int64_t cx = px * one + one / 2, cy = py * one + one / 2;
    for (int k = 0; k < 3; k++) {
        int a = k, b = (k + 1) % 3;
        int64_t e = orient(x[a], y[a], x[b], y[b], cx, cy);
        if (e < 0 || (e == 0 && !reference_top_left(x[a], y[a], x[b], y[b])))
            return false;
    }
    return true;
}

/* ---- tests --------------------------------------------------------------------------- */

/* lum_snap rounds to nearest, ties to even, for negative coordinates too (exact). */
static void test_snap_ties_to_even(void **state)
{
    (void)state;
    assert_int_equal(lum_snap(0.5 / 256, 8), 0);
    assert_int_equal(lum_snap(1.5 / 256, 8), 2);
    assert_int_equal(lum_snap(2.5 / 256, 8), 2);
    assert_int_equal(lum_snap(-0.5 / 256, 8), 0);
    assert_int_equal(lum_snap(-1.5 / 256, 8), -2);
    assert_int_equal(lum_snap(3.0 + 1.0 / 512, 8), 768);   /* 768.5 -> 768 */
    assert_int_equal(lum_snap(-7.0 - 3.0 / 512, 8), -1794); /* -1793.5 -> -1794 */
    assert_int_equal(lum_snap(10.3, 4), 165);              /* 164.8 -> 165 */
}

/* The 5x5 square split on its diagonal: T1 = (0,0),(5,0),(5,5) covers 15 pixels and
 * T2 = (0,5),(0,0),(5,5) covers 10 (the diagonal's 5 centres are on T1's left edge):
 * union 25, overlap 0 (exact). */
static void test_top_left_square_diagonal(void **state)
{
    (void)state;
    for (int mode = 0; mode < 2; mode++) {
        target t1, t2;
        target_init(&t1, 5, 5);
        target_init(&t2, 5, 5);
        const double a[3][2] = {{0, 0}, {5, 0}, {5, 5}}, b[3][2] = {{0, 5}, {0, 0}, {5, 5}};
        draw_window_triangles(&t1, a, 1, (lum_raster_mode)mode, 8);
        draw_window_triangles(&t2, b, 1, (lum_raster_mode)mode, 8);
        assert_int_equal(count_value(&t1, 1), 15);
        assert_int_equal(count_value(&t2, 1), 10);
        for (int i = 0; i < 25; i++)
            assert_int_equal(t1.count[i] + t2.count[i], 1);
        target_free(&t1);
        target_free(&t2);
    }
}

/* A fan of n triangles around a centre exactly on a pixel centre (and moved by +-1
 * sub-pixel step): every pixel whose centre is inside the fan's polygon is drawn exactly
 * once, none twice (exact). The polygon is a regular n-gon of radius 20 px. */
static void test_fan_watertight(void **state)
{
    (void)state;
    const int sizes[] = {6, 7, 16, 33, 64};
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        for (int dx = -1; dx <= 1; dx++)
            for (int dy = -1; dy <= 1; dy++) {
                int n = sizes[s];
                double cx = 32.5 + dx / 256.0, cy = 32.5 + dy / 256.0;
                double(*xy)[2] = malloc(sizeof *xy * 3 * (size_t)n);
                assert_non_null(xy);
                for (int k = 0; k < n; k++) {
                    double a0 = 2 * M_PI * k / n, a1 = 2 * M_PI * (k + 1) / n;
                    xy[3 * k][0] = cx;
                    xy[3 * k][1] = cy;
                    xy[3 * k + 1][0] = cx + 20 * cos(a0);
                    xy[3 * k + 1][1] = cy + 20 * sin(a0);
                    xy[3 * k + 2][0] = cx + 20 * cos(a1);
                    xy[3 * k + 2][1] = cy + 20 * sin(a1);
                }
                target t;
                target_init(&t, W, H);
                draw_window_triangles(&t, (const double(*)[2])xy, n, LUM_RASTER_FIXED, 8);
                assert_int_equal(count_value(&t, 2), 0);
                /* the centre pixel, and every pixel well inside the polygon, exactly once */
                assert_int_equal(t.count[32 * W + 32], 1);
                double inner = 20 * cos(M_PI / n) - 1.0;
                for (int y = 0; y < H; y++)
                    for (int x = 0; x < W; x++)
                        if (hypot(x + 0.5 - cx, y + 0.5 - cy) < inner)
                            assert_int_equal(t.count[y * W + x], 1);
                target_free(&t);
                free(xy);
            }
    }
}

/* Two triangles sharing an edge at random sub-pixel positions: their union is covered
 * exactly once (exact), for 500 seeded quads: no pixel twice, and exactly the pixels the
 * reference gives either triangle (no holes). */
static void test_shared_edge_random_quads(void **state)
{
    (void)state;
    srand(12345);
    for (int iter = 0; iter < 500; iter++) {
        double q[4][2];
        /* a convex quad: four points on a circle at increasing angles */
        double r = 5 + rand() % 25, cx = 32 + (rand() % 256) / 256.0, cy = 32 + (rand() % 256) / 256.0;
        double a = (rand() % 1000) / 1000.0;
        for (int k = 0; k < 4; k++) {
            double ang = a + k * M_PI / 2 + ((rand() % 100) / 100.0 - 0.5);
            q[k][0] = cx + r * cos(ang);
            q[k][1] = cy + r * sin(ang);
        }
        const double tris[6][2] = {{q[0][0], q[0][1]}, {q[1][0], q[1][1]}, {q[2][0], q[2][1]},
                                   {q[0][0], q[0][1]}, {q[2][0], q[2][1]}, {q[3][0], q[3][1]}};
        target t;
        target_init(&t, W, H);
        draw_window_triangles(&t, tris, 2, LUM_RASTER_FIXED, 8);
        assert_int_equal(count_value(&t, 2), 0);
        int64_t sx[2][3], sy[2][3];
        for (int k = 0; k < 6; k++) {
            sx[k / 3][k % 3] = lum_snap(tris[k][0], 8);
            sy[k / 3][k % 3] = lum_snap(tris[k][1], 8);
        }
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++)
                assert_int_equal(t.count[y * W + x], reference_covers(sx[0], sy[0], 8, x, y) ||
                                                         reference_covers(sx[1], sy[1], 8, x, y));
        target_free(&t);
    }
}

/* Huge triangles: clip-space vertices at +-1e5, +-1e9 and +-1e12 times w (w = 1 and 7)
 * around the view go through guard-band clipping in double: every pixel of the 64x64
 * viewport is covered exactly once, with no overflow (the sanitizer build checks that). */
static void test_huge_triangle_covers_viewport_once(void **state)
{
    (void)state;
    const double scales[] = {1e5, 3e4 * 16, 1e9, 1e12};
    for (size_t s = 0; s < sizeof scales / sizeof scales[0]; s++)
        for (int wi = 0; wi < 2; wi++) {
            float w = wi ? 7.0f : 1.0f, g = (float)scales[s];
            lum_vertex_in v[3] = {0};
            const float xy[3][2] = {{-g, -g}, {g, -g}, {0.1f, g}};
            for (int k = 0; k < 3; k++) {
                v[k].position = (lum_vec3){xy[k][0] * w, xy[k][1] * w, 0.5f * w};
                v[k].color.x = w;
            }
            uint32_t idx[3] = {0, 1, 2};
            target t;
            target_init(&t, W, H);
            lum_draw_call call = {
                .vertices = v, .vertex_count = 3, .indices = idx, .triangle_count = 1,
                .program = counting_program(&t.u, LUM_INTERP_SMOOTH), .raster = LUM_RASTER_FIXED,
                .subpixel_bits = 8, .finite_far = true,
                .depth = {.depth_test = false, .depth_write = false},
            };
            lum_stats stats = {0};
            assert_true(lum_draw(&t.fb, &call, &stats, NULL));
            assert_int_equal(stats.triangles_clipped, 1);
            if (count_value(&t, 1) != W * H)
                fail_msg("scale %g, w %g: %d of %d pixels covered once", scales[s], w,
                         count_value(&t, 1), W * H);
            target_free(&t);
        }
}

/* The real rasterizer against the reference on 3000 seeded random triangles of every size
 * (sub-pixel to larger than the viewport), on the grid and off it, at 8 and 4 bits (exact). */
static void test_matches_reference_rasterizer(void **state)
{
    (void)state;
    srand(2024);
    for (int iter = 0; iter < 3000; iter++) {
        int bits = iter % 2 ? 8 : 4;
        double scale = iter % 5 == 0 ? 0.5 : iter % 5 == 1 ? 4 : iter % 5 == 2 ? 30 : 150;
        double tri[3][2];
        for (int k = 0; k < 3; k++) {
            double cx = W / 2.0, cy = H / 2.0;
            tri[k][0] = cx + ((rand() % 20001) / 10000.0 - 1.0) * scale;
            tri[k][1] = cy + ((rand() % 20001) / 10000.0 - 1.0) * scale;
            if (iter % 7 == 0) { /* exactly on pixel centres */
                tri[k][0] = floor(tri[k][0]) + 0.5;
                tri[k][1] = floor(tri[k][1]) + 0.5;
            }
        }
        target t;
        target_init(&t, W, H);
        draw_window_triangles(&t, tri, 1, LUM_RASTER_FIXED, bits);
        int64_t sx[3], sy[3];
        for (int k = 0; k < 3; k++) {
            sx[k] = lum_snap(tri[k][0], bits);
            sy[k] = lum_snap(tri[k][1], bits);
        }
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                int expected = reference_covers(sx, sy, bits, x, y);
                if (t.count[y * W + x] != expected)
                    fail_msg("triangle %d (%.6f,%.6f) (%.6f,%.6f) (%.6f,%.6f) bits %d: pixel "
                             "(%d,%d) drawn %d times, reference %d",
                             iter, tri[0][0], tri[0][1], tri[1][0], tri[1][1], tri[2][0],
                             tri[2][1], bits, x, y, t.count[y * W + x], expected);
            }
        target_free(&t);
    }
}

/* The float path (unsnapped single-precision edge functions) on 2000 seeded triangles whose
 * vertices lie on the 1/256 grid, so that snapping does not move them: it covers exactly
 * the pixels of the exact reference except where a pixel centre lies within 0.01 px of an
 * edge but not on it (float rounding of E near 0; the count of such disagreements is
 * printed). Centres exactly on an edge (distance 0, exact in double on this grid) must
 * follow the top-left rule like the fixed path. */
static double distance_to_segment_line(const double a[2], const double b[2], double px,
                                       double py)
{
    double dx = b[0] - a[0], dy = b[1] - a[1];
    return fabs(dx * (py - a[1]) - dy * (px - a[0])) / hypot(dx, dy);
}

static void test_float_path_matches_reference_away_from_edges(void **state)
{
    (void)state;
    srand(99);
    int near_edge_disagreements = 0;
    for (int iter = 0; iter < 2000; iter++) {
        double scale = iter % 3 == 0 ? 3 : iter % 3 == 1 ? 25 : 120;
        double tri[3][2];
        for (int k = 0; k < 3; k++)
            for (int c = 0; c < 2; c++)
                tri[k][c] = iter % 4 == 0 /* on pixel centres: edges through centres, ties */
                                ? floor(32 + ((rand() % 20001) / 10000.0 - 1.0) * scale) + 0.5
                                : floor((32 + ((rand() % 20001) / 10000.0 - 1.0) * scale) * 256) /
                                      256;
        target t;
        target_init(&t, W, H);
        draw_window_triangles(&t, tri, 1, LUM_RASTER_FLOAT, 8);
        int64_t sx[3], sy[3];
        for (int k = 0; k < 3; k++) {
            sx[k] = lum_snap(tri[k][0], 8);
            sy[k] = lum_snap(tri[k][1], 8);
        }
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                int expected = reference_covers(sx, sy, 8, x, y);
                if (t.count[y * W + x] == expected)
                    continue;
                double d = 1e9;
                for (int k = 0; k < 3; k++)
                    d = fmin(d, distance_to_segment_line(tri[k], tri[(k + 1) % 3], x + 0.5, y + 0.5));
                if (d > 0.01 || d == 0.0)
                    fail_msg("float path, triangle %d: pixel (%d,%d) drawn %d times, reference "
                             "%d, %.4f px from the nearest edge",
                             iter, x, y, t.count[y * W + x], expected, d);
                near_edge_disagreements++;
            }
        target_free(&t);
    }
    print_message("float path: %d pixels within 0.01 px of an edge differ from the exact rule\n",
                  near_edge_disagreements);
}

/* Zero-area after snapping: (0,0), (1/256,100), (2/256,200) are collinear on the grid:
 * no pixel, no FP exception (exact). */
static void test_collinear_after_snapping_draws_nothing(void **state)
{
    (void)state;
    target t;
    target_init(&t, W, 256);
    const double tri[3][2] = {{10, 0}, {10 + 1 / 256.0, 100}, {10 + 2 / 256.0, 200}};
    draw_window_triangles(&t, tri, 1, LUM_RASTER_FIXED, 8);
    assert_int_equal(count_value(&t, 0), W * 256);
    target_free(&t);
}

/* Depth LESS: of two overlapping triangles the nearer wins whatever the drawing order. */
static void test_depth_test_less(void **state)
{
    (void)state;
    for (int order = 0; order < 2; order++) {
        target t;
        target_init(&t, 16, 16);
        t.u.last_varying = calloc(16 * 16, sizeof(float));
        lum_vertex_in v[6];
        float zs[2] = {0.25f, 0.75f}, ids[2] = {1.0f, 2.0f};
        for (int k = 0; k < 2; k++) {
            int tri = order ? 1 - k : k;
            v[3 * k] = window_vertex(0, 0, zs[tri], 1, ids[tri], 16, 16);
            v[3 * k + 1] = window_vertex(16, 0, zs[tri], 1, ids[tri], 16, 16);
            v[3 * k + 2] = window_vertex(0, 16, zs[tri], 1, ids[tri], 16, 16);
        }
        uint32_t idx[6] = {0, 1, 2, 3, 4, 5};
        lum_draw_call call = {
            .vertices = v, .vertex_count = 6, .indices = idx, .triangle_count = 2,
            .program = counting_program(&t.u, LUM_INTERP_FLAT), .raster = LUM_RASTER_FIXED,
            .subpixel_bits = 8, .finite_far = true,
            .depth = {.depth_test = true, .depth_write = true},
        };
        lum_stats stats = {0};
        assert_true(lum_draw(&t.fb, &call, &stats, NULL));
        assert_float_equal(t.u.last_varying[2 * 16 + 2], 1.0f, 0.0f); /* the z = 0.25 one */
        assert_float_equal(t.fb.depth[2 * 16 + 2], 0.25f, 1e-6f);
        target_free(&t);
    }
}

/* Perspective-correct interpolation: a quad whose left edge has w = 1 and u = 0 and right
 * edge w = 9 and u = 1. At screen parameter s (0 at the left edge, 1 at the right)
 *   u(s) = (s / 9) / ((1 - s) / 1 + s / 9),   so u(1/2) = 0.1 where affine gives 0.5;
 * every covered pixel within 1e-5 of the double-precision value. */
static void test_perspective_correct_interpolation(void **state)
{
    (void)state;
    const int w = 101, h = 32;
    target t;
    target_init(&t, w, h);
    t.u.last_varying = calloc((size_t)w * h, sizeof(float));
    lum_vertex_in v[4] = {
        window_vertex(0, 0, 0.5f, 1, 0, w, h), window_vertex(w, 0, 0.5f, 9, 1, w, h),
        window_vertex(w, h, 0.5f, 9, 1, w, h), window_vertex(0, h, 0.5f, 1, 0, w, h)};
    uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
    lum_draw_call call = {
        .vertices = v, .vertex_count = 4, .indices = idx, .triangle_count = 2,
        .program = counting_program(&t.u, LUM_INTERP_SMOOTH), .raster = LUM_RASTER_FIXED,
        .subpixel_bits = 8, .finite_far = true,
        .depth = {.depth_test = false, .depth_write = false},
    };
    lum_stats stats = {0};
    assert_true(lum_draw(&t.fb, &call, &stats, NULL));
    assert_int_equal(count_value(&t, 1), w * h);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            double s = (x + 0.5) / w;
            double exact = (s / 9) / ((1 - s) + s / 9);
            assert_float_equal(t.u.last_varying[y * w + x], exact, 1e-5);
        }
    /* the middle column's centre is s = 0.5 exactly: u = 0.1 */
    assert_float_equal(t.u.last_varying[10 * w + 50], 0.1f, 1e-6);
    target_free(&t);
}

/* Raster observer for the clipping test: counts the pieces and their outline edges. */
typedef struct {
    int pieces, outline_edges;
} piece_count;

static void count_pieces(void *ctx, const lum_setup_triangle *t, int triangle_id)
{
    (void)triangle_id;
    piece_count *c = ctx;
    c->pieces++;
    c->outline_edges += __builtin_popcount(t->outline_edges);
}

/* Near-plane clipping of a triangle that crosses the camera plane. A perspective camera
 * (fovy 90, near 0.1, far 100) sees the triangle with eye-space vertices (-1,-1,-2),
 * (1,-1,-2) and (0,1,+1): the last is behind the eye. Without clipping its projection would
 * flip across the screen. The reference is the same triangle cut at z_eye = -0.1 in double
 * by hand, drawn as a quad of vertices all in front: the two images agree except for at most
 * a few pixels along the cut (float rounding of the new vertices), and nothing is drawn in
 * the top rows where the mirrored triangle would land. */
static void test_near_plane_clipping(void **state)
{
    (void)state;
    const int w = 64, h = 64;
    lum_mat4 proj = lum_mat4_perspective(90, 1, 0.1f, 100);
    lum_vec3 tri[3] = {{-1, -1, -2}, {1, -1, -2}, {0, 1, 1}};
    /* the cut: on edge p -> q at z = -0.1, t = (-0.1 - zp) / (zq - zp) */
    lum_vec3 cut[2];
    for (int k = 0; k < 2; k++) {
        double t = (-0.1 - tri[k].z) / (tri[2].z - tri[k].z);
        cut[k] = (lum_vec3){(float)(tri[k].x + t * (tri[2].x - tri[k].x)),
                            (float)(tri[k].y + t * (tri[2].y - tri[k].y)), -0.1f};
    }
    lum_vec3 quad[4] = {tri[0], tri[1], cut[1], cut[0]};
    target a, b;
    target_init(&a, w, h);
    target_init(&b, w, h);
    for (int pass = 0; pass < 2; pass++) {
        lum_vertex_in v[4];
        int n = pass == 0 ? 3 : 4;
        for (int k = 0; k < n; k++) {
            lum_vec3 p = pass == 0 ? tri[k] : quad[k];
            lum_vec4 c = lum_mat4_mul_vec4(&proj, (lum_vec4){p.x, p.y, p.z, 1});
            v[k] = (lum_vertex_in){{c.x, c.y, c.z}, {0, 0, 0}, {c.w, 0, 0, 0}};
        }
        uint32_t idx[6] = {0, 1, 2, 0, 2, 3};
        target *t = pass == 0 ? &a : &b;
        lum_draw_call call = {
            .vertices = v, .vertex_count = n, .indices = idx, .triangle_count = n - 2,
            .program = counting_program(&t->u, LUM_INTERP_SMOOTH), .raster = LUM_RASTER_FIXED,
            .subpixel_bits = 8, .finite_far = true,
            .depth = {.depth_test = false, .depth_write = false},
        };
        piece_count pc = {0};
        lum_raster_hooks hooks = {.ctx = &pc, .triangle = count_pieces};
        call.hooks = &hooks;
        lum_stats stats = {0};
        assert_true(lum_draw(&t->fb, &call, &stats, NULL));
        /* one vertex cut off: a quad, drawn as 2 pieces whose outline is the quad's 4 edges
         * (the fan diagonal is not outline); the reference quad is 2 triangles of 3 each */
        if (pass == 0) {
            assert_int_equal(stats.triangles_clipped, 1);
            assert_int_equal(pc.pieces, 2);
            assert_int_equal(pc.outline_edges, 4);
        } else {
            assert_int_equal(pc.outline_edges, 6);
        }
    }
    int differ = 0, drawn = 0;
    for (int i = 0; i < w * h; i++) {
        assert_true(a.count[i] <= 1);
        differ += a.count[i] != b.count[i];
        drawn += a.count[i];
    }
    assert_true(drawn > 500);
    assert_true(differ <= 4);
    target_free(&a);
    target_free(&b);
}

/* A triangle wholly behind the camera draws nothing; one with a NaN vertex is discarded
 * and changes nothing (exact). */
static void test_behind_camera_and_nan_draw_nothing(void **state)
{
    (void)state;
    lum_mat4 proj = lum_mat4_perspective(60, 1, 0.1f, 100);
    lum_vec3 behind[3] = {{-1, -1, 2}, {1, -1, 2}, {0, 1, 3}};
    lum_vertex_in v[6];
    for (int k = 0; k < 3; k++) {
        lum_vec4 c = lum_mat4_mul_vec4(&proj, (lum_vec4){behind[k].x, behind[k].y, behind[k].z, 1});
        v[k] = (lum_vertex_in){{c.x, c.y, c.z}, {0, 0, 0}, {c.w, 0, 0, 0}};
    }
    v[3] = window_vertex(0, 0, 0.5f, 1, 0, 32, 32);
    v[4] = window_vertex(32, 0, 0.5f, 1, 0, 32, 32);
    v[5] = window_vertex(0, 32, 0.5f, 1, 0, 32, 32);
    v[5].position.x = NAN;
    target t;
    target_init(&t, 32, 32);
    uint32_t idx[6] = {0, 1, 2, 3, 4, 5};
    lum_draw_call call = {
        .vertices = v, .vertex_count = 6, .indices = idx, .triangle_count = 2,
        .program = counting_program(&t.u, LUM_INTERP_SMOOTH), .raster = LUM_RASTER_FIXED,
        .subpixel_bits = 8, .finite_far = true,
        .depth = {.depth_test = true, .depth_write = true},
    };
    lum_stats stats = {0};
    assert_true(lum_draw(&t.fb, &call, &stats, NULL));
    assert_int_equal(count_value(&t, 0), 32 * 32);
    assert_int_equal(stats.triangles_outside, 1);
    assert_int_equal(stats.triangles_discarded_nonfinite, 1);
    target_free(&t);
}

/* Facing and culling: front faces wind counter-clockwise on screen; cull modes drop the
 * right ones in both raster paths (exact). */
static void test_cull_modes(void **state)
{
    (void)state;
    /* (0,0),(0,8),(8,0) on a y-down screen is counter-clockwise as seen: a front face */
    const double ccw[3][2] = {{0, 0}, {0, 8}, {8, 0}};
    lum_setup_triangle st;
    lum_vertex_in in[3];
    lum_clip_vertex cv[3] = {0};
    for (int k = 0; k < 3; k++) {
        in[k] = window_vertex(ccw[k][0], ccw[k][1], 0.5f, 1, 0, 8, 8);
        cv[k].position = (lum_vec4){in[k].position.x, in[k].position.y, in[k].position.z, 1};
    }
    assert_int_equal(lum_setup(&st, &cv[0], &cv[1], &cv[2], cv[2].varyings, 8, 8,
                               LUM_RASTER_FIXED, 8, LUM_CULL_NONE), LUM_SETUP_OK);
    assert_true(st.front_facing);
    assert_int_equal(lum_setup(&st, &cv[0], &cv[1], &cv[2], cv[2].varyings, 8, 8,
                               LUM_RASTER_FIXED, 8, LUM_CULL_FRONT), LUM_SETUP_CULLED);
    assert_int_equal(lum_setup(&st, &cv[0], &cv[1], &cv[2], cv[2].varyings, 8, 8,
                               LUM_RASTER_FIXED, 8, LUM_CULL_BACK), LUM_SETUP_OK);
    assert_int_equal(lum_setup(&st, &cv[0], &cv[2], &cv[1], cv[1].varyings, 8, 8,
                               LUM_RASTER_FIXED, 8, LUM_CULL_BACK), LUM_SETUP_CULLED);
    assert_int_equal(lum_setup(&st, &cv[0], &cv[2], &cv[1], cv[1].varyings, 8, 8,
                               LUM_RASTER_FLOAT, 8, LUM_CULL_BACK), LUM_SETUP_CULLED);
}

/* Translating a triangle by whole pixels moves its coverage mask exactly (exact). */
static void test_translation_invariance(void **state)
{
    (void)state;
    const double tri[3][2] = {{10.3, 7.9}, {30.77, 12.01}, {17.5, 28.125}};
    const double moved[3][2] = {{13.3, 0.9}, {33.77, 5.01}, {20.5, 21.125}}; /* +3, -7 */
    target a, b;
    target_init(&a, W, H);
    target_init(&b, W, H);
    draw_window_triangles(&a, tri, 1, LUM_RASTER_FIXED, 8);
    draw_window_triangles(&b, moved, 1, LUM_RASTER_FIXED, 8);
    for (int y = 7; y < H; y++)
        for (int x = 0; x + 3 < W; x++)
            assert_int_equal(a.count[y * W + x], b.count[(y - 7) * W + x + 3]);
    target_free(&a);
    target_free(&b);
}

int main(void)
{
    feenableexcept(FE_INVALID | FE_DIVBYZERO | FE_OVERFLOW);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_snap_ties_to_even),
        cmocka_unit_test(test_top_left_square_diagonal),
        cmocka_unit_test(test_fan_watertight),
        cmocka_unit_test(test_shared_edge_random_quads),
        cmocka_unit_test(test_huge_triangle_covers_viewport_once),
        cmocka_unit_test(test_matches_reference_rasterizer),
        cmocka_unit_test(test_float_path_matches_reference_away_from_edges),
        cmocka_unit_test(test_collinear_after_snapping_draws_nothing),
        cmocka_unit_test(test_depth_test_less),
        cmocka_unit_test(test_perspective_correct_interpolation),
        cmocka_unit_test(test_near_plane_clipping),
        cmocka_unit_test(test_behind_camera_and_nan_draw_nothing),
        cmocka_unit_test(test_cull_modes),
        cmocka_unit_test(test_translation_invariance),
    };
    return cmocka_run_group_tests_name("raster", tests, NULL, NULL);
}
