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

#endif
