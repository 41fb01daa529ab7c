/* lumina/render.h: a whole scene to a framebuffer. Builds the camera matrices, moves the
 * lights to eye space, builds each object's mesh (face or vertex normals as the options say),
 * picks the lighting program for the shading mode once per draw, and draws. */
#ifndef LUMINA_RENDER_H
#define LUMINA_RENDER_H

#include "lumina/raster.h"
#include "lumina/scene.h"

/* The camera's view and projection matrices for an image of the scene's size. */
lum_mat4 lum_scene_view_matrix(const lum_scene *scene);
lum_mat4 lum_scene_projection_matrix(const lum_scene *scene);

/* Render into fb, which this initializes to the scene's size (free it with
 * lum_framebuffer_free, also after a failure). stats may be NULL. */
bool lum_render_scene(const lum_scene *scene, lum_framebuffer *fb, lum_stats *stats,
                      lum_error *err);

/* What the tools that look inside a render (inspect.h, probe.h) ask of it. */
typedef struct {
    lum_shading_output output; /* LUM_OUTPUT_COLOR for the image itself, else one AOV */
    int output_light;          /* the light of the attenuation and spot outputs */
    const lum_raster_hooks *hooks; /* raster observers, or NULL */
    bool measure_time;         /* per-stage seconds in the stats */
    /* Called before each draw call, with the index of the object it draws (the call's
     * program.uniforms is a lum_lighting_uniforms); may be NULL. */
    void (*before_draw)(void *ctx, int object_index, const lum_draw_call *call);
    void *ctx;
} lum_render_request;

/* lum_render_scene with a request (NULL: the plain image). */
bool lum_render_scene_with(const lum_scene *scene, const lum_render_request *request,
                           lum_framebuffer *fb, lum_stats *stats, lum_error *err);

#endif
