/* shaders.c: the built-in lighting programs (flat, Gouraud, Phong), plain C callbacks over
 * the lum_lighting_uniforms block. All three call lum_light_evaluate, the same equation. */
#include "lumina/shader.h"

/* Varying layout of the per-vertex programs (flat, Gouraud): the lit colour. */
enum { VERTEX_LIT_R, VERTEX_LIT_G, VERTEX_LIT_B, VERTEX_LIT_A, VERTEX_LIT_COUNT };
/* Varying layout of the per-fragment program (Phong). */
enum {
    PHONG_P_X, PHONG_P_Y, PHONG_P_Z,         /* eye-space position */
    PHONG_N_X, PHONG_N_Y, PHONG_N_Z,         /* eye-space normal */
    PHONG_C_R, PHONG_C_G, PHONG_C_B, PHONG_C_A, /* vertex colour, only with colour material */
    PHONG_COUNT_WITH_COLOR
};
#define PHONG_COUNT_WITHOUT_COLOR PHONG_C_R

lum_material lum_material_with_vertex_color(const lum_material *m, lum_color_material mode,
                                            lum_vec4 c)
{
    lum_material r = *m;
    lum_vec3 rgb = {c.x, c.y, c.z};
    switch (mode) {
    case LUM_COLOR_MATERIAL_EMISSION: r.emission = rgb; break;
    case LUM_COLOR_MATERIAL_AMBIENT: r.ambient = rgb; break;
    case LUM_COLOR_MATERIAL_DIFFUSE: r.diffuse = rgb; r.alpha = c.w; break;
    case LUM_COLOR_MATERIAL_SPECULAR: r.specular = rgb; break;
    case LUM_COLOR_MATERIAL_AMBIENT_AND_DIFFUSE:
        r.ambient = rgb;
        r.diffuse = rgb;
        r.alpha = c.w;
        break;
    case LUM_COLOR_MATERIAL_NONE: break;
    }
    return r;
}

static float clamp01(float v)
{
    return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; /* NaN -> 0 */
}

static lum_vec4 clip_position(const lum_transform_uniforms *t, lum_vec3 p)
{
    return lum_mat4_mul_vec4(&t->mvp, (lum_vec4){p.x, p.y, p.z, 1.0f});
}

/* Flat and Gouraud: the whole equation at the vertex, clamped there, as OpenGL clamps the
 * lit colour per vertex before interpolating it (GL 2.1 section 2.14). */
static lum_vec4 lit_per_vertex_vs(const void *uniforms, const lum_vertex_in *in, float *out)
{
    const lum_lighting_uniforms *u = uniforms;
    lum_vec3 p_eye = lum_mat4_mul_point(&u->transform.modelview, in->position);
    lum_vec3 n_eye = lum_mat3_mul_vec3(&u->transform.normal_matrix, in->normal);
    lum_material m = lum_material_with_vertex_color(&u->material, u->color_material, in->color);
    lum_vec3 c = lum_light_evaluate(&u->light_model, u->lights, u->light_count, &m, p_eye, n_eye);
    out[VERTEX_LIT_R] = clamp01(c.x);
    out[VERTEX_LIT_G] = clamp01(c.y);
    out[VERTEX_LIT_B] = clamp01(c.z);
    out[VERTEX_LIT_A] = clamp01(m.alpha);
    return clip_position(&u->transform, in->position);
}

static void interpolated_color_fs(const void *uniforms, const lum_fragment_batch *b,
                                  lum_vec4 *out)
{
    (void)uniforms;
    for (int i = 0; i < b->count; i++)
        out[i] = (lum_vec4){b->varying[VERTEX_LIT_R][i], b->varying[VERTEX_LIT_G][i],
                            b->varying[VERTEX_LIT_B][i], b->varying[VERTEX_LIT_A][i]};
}

/* Phong: pass the eye-space position and the unit normal; interpolation shortens the
 * normal between vertices, so the fragment stage normalizes it again (in lum_light_evaluate). */
static lum_vec4 phong_vs(const void *uniforms, const lum_vertex_in *in, float *out)
{
    const lum_lighting_uniforms *u = uniforms;
    lum_vec3 p_eye = lum_mat4_mul_point(&u->transform.modelview, in->position);
    lum_vec3 n_eye =
        lum_vec3_normalize(lum_mat3_mul_vec3(&u->transform.normal_matrix, in->normal));
    out[PHONG_P_X] = p_eye.x;
    out[PHONG_P_Y] = p_eye.y;
    out[PHONG_P_Z] = p_eye.z;
    out[PHONG_N_X] = n_eye.x;
    out[PHONG_N_Y] = n_eye.y;
    out[PHONG_N_Z] = n_eye.z;
    if (u->color_material != LUM_COLOR_MATERIAL_NONE) {
        out[PHONG_C_R] = in->color.x;
        out[PHONG_C_G] = in->color.y;
        out[PHONG_C_B] = in->color.z;
        out[PHONG_C_A] = in->color.w;
    }
    return clip_position(&u->transform, in->position);
}

static void phong_fs(const void *uniforms, const lum_fragment_batch *b, lum_vec4 *out)
{
    const lum_lighting_uniforms *u = uniforms;
    const float(*v)[LUM_FRAGMENT_BATCH] = b->varying;
    bool vertex_color = u->color_material != LUM_COLOR_MATERIAL_NONE;
    for (int i = 0; i < b->count; i++) {
        lum_vec3 p = {v[PHONG_P_X][i], v[PHONG_P_Y][i], v[PHONG_P_Z][i]};
        lum_vec3 n = {v[PHONG_N_X][i], v[PHONG_N_Y][i], v[PHONG_N_Z][i]};
        lum_material m = u->material;
        if (vertex_color)
            m = lum_material_with_vertex_color(
                &u->material, u->color_material,
                (lum_vec4){v[PHONG_C_R][i], v[PHONG_C_G][i], v[PHONG_C_B][i], v[PHONG_C_A][i]});
        lum_vec3 c = lum_light_evaluate(&u->light_model, u->lights, u->light_count, &m, p, n);
        out[i] = (lum_vec4){c.x, c.y, c.z, m.alpha};
    }
}

lum_program lum_program_lit(lum_shading shading, const lum_lighting_uniforms *uniforms)
{
    lum_program p = {0};
    p.uniforms = uniforms;
    if (shading == LUM_SHADING_PHONG) {
        p.vertex = phong_vs;
        p.fragment = phong_fs;
        p.varying_count = uniforms->color_material != LUM_COLOR_MATERIAL_NONE
                              ? PHONG_COUNT_WITH_COLOR
                              : PHONG_COUNT_WITHOUT_COLOR;
        for (int k = 0; k < p.varying_count; k++)
            p.interp[k] = LUM_INTERP_SMOOTH;
        return p;
    }
    p.vertex = lit_per_vertex_vs;
    p.fragment = interpolated_color_fs;
    p.varying_count = VERTEX_LIT_COUNT;
    for (int k = 0; k < p.varying_count; k++)
        p.interp[k] = shading == LUM_SHADING_FLAT ? LUM_INTERP_FLAT : LUM_INTERP_SMOOTH;
    return p;
}
