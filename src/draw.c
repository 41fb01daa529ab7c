/* draw.c: one draw call through the pipeline: vertex shading, then per triangle clipping,
 * setup and rasterization. The provoking vertex of every piece a clipped triangle makes is
 * the original triangle's last vertex (GL_LAST_VERTEX_CONVENTION). */
#define _POSIX_C_SOURCE 199309L
#include "lumina/raster.h"

#include <stdlib.h>
#include <time.h>

static bool clip_position_is_finite(const lum_clip_vertex *v)
{
    return isfinite(v->position.x) && isfinite(v->position.y) && isfinite(v->position.z) &&
           isfinite(v->position.w);
}

/* Seconds on the monotonic clock, for --stats; only read when the call measures time. */
static double now(bool measure)
{
    if (!measure)
        return 0.0;
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void count_setup_result(lum_setup_result r, lum_stats *stats)
{
    if (r == LUM_SETUP_ZERO_AREA)
        stats->triangles_zero_area++;
    else if (r == LUM_SETUP_CULLED)
        stats->triangles_culled++;
    else if (r == LUM_SETUP_OUTSIDE_VIEWPORT)
        stats->triangles_outside++;
}

static void draw_piece(lum_framebuffer *fb, const lum_draw_call *call, const lum_clip_vertex *a,
                       const lum_clip_vertex *b, const lum_clip_vertex *c, const float *provoking,
                       int triangle_id, bool clipped, unsigned outline_edges,
                       lum_stats *stats)
{
    double t0 = now(call->measure_time);
    lum_setup_triangle t;
    lum_setup_result r = lum_setup(&t, a, b, c, provoking, fb->width, fb->height, call->raster,
                                   call->subpixel_bits, call->cull);
    double t1 = now(call->measure_time);
    stats->seconds_setup += t1 - t0;
    if (r != LUM_SETUP_OK) {
        count_setup_result(r, stats);
        return;
    }
    t.clipped = clipped;
    t.outline_edges = outline_edges;
    lum_raster_triangle(fb, &t, &call->program, call->depth, triangle_id, call->hooks, stats);
    stats->seconds_raster += now(call->measure_time) - t1;
}

bool lum_draw(lum_framebuffer *fb, const lum_draw_call *call, lum_stats *stats, lum_error *err)
{
    lum_clip_vertex *shaded = malloc((size_t)(call->vertex_count > 0 ? call->vertex_count : 1) *
                                     sizeof *shaded);
    if (!shaded)
        return lum_fail_oom(err, NULL);
    double t0 = now(call->measure_time);
    lum_shade_vertices(&call->program, call->vertices, call->vertex_count, shaded);
    stats->seconds_vertex += now(call->measure_time) - t0;
    stats->vertices_shaded += call->vertex_count;

    lum_clip_planes planes = lum_clip_planes_for_viewport(fb->width, fb->height, call->finite_far);
    for (int i = 0; i < call->triangle_count; i++) {
        const uint32_t *idx = &call->indices[3 * i];
        stats->triangles_in++;
        if (idx[0] >= (uint32_t)call->vertex_count || idx[1] >= (uint32_t)call->vertex_count ||
            idx[2] >= (uint32_t)call->vertex_count)
            continue; /* meshes are validated on load; a bad index is skipped, never read */
        const lum_clip_vertex *v[3] = {&shaded[idx[0]], &shaded[idx[1]], &shaded[idx[2]]};
        if (!clip_position_is_finite(v[0]) || !clip_position_is_finite(v[1]) ||
            !clip_position_is_finite(v[2])) {
            stats->triangles_discarded_nonfinite++;
            continue;
        }
        double t1 = now(call->measure_time);
        lum_clip_vertex poly[LUM_CLIP_MAX_VERTICES];
        bool clipped;
        int n = lum_clip_triangle(v, &planes, call->program.varying_count, poly, &clipped);
        stats->seconds_clip += now(call->measure_time) - t1;
        if (n < 3) {
            stats->triangles_outside++;
            continue;
        }
        const float *provoking = v[2]->varyings;
        if (!clipped) {
            draw_piece(fb, call, v[0], v[1], v[2], provoking, i, false, 7u, stats);
            continue;
        }
        stats->triangles_clipped++;
        /* The clipped polygon is convex: a fan from its first vertex covers it exactly.
         * Piece k's edges: poly0-polyk is the outline only for k = 1, polyk-polyk+1
         * always, polyk+1-poly0 only for the last piece. */
        for (int k = 1; k + 1 < n; k++) {
            stats->clip_triangles_out++;
            unsigned outline = 2u | (k == 1 ? 1u : 0u) | (k + 2 == n ? 4u : 0u);
            draw_piece(fb, call, &poly[0], &poly[k], &poly[k + 1], provoking, i, true, outline,
                       stats);
        }
    }
    free(shaded);
    return true;
}
