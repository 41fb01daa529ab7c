/* render.c: from a parsed scene to a finished framebuffer, one draw call per object (and
 * per material of an OBJ file). */
#include "lumina/render.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

lum_mat4 lum_scene_view_matrix(const lum_scene *scene)
{
    const lum_camera *c = &scene->camera;
    return lum_mat4_look_at(c->eye, c->target, c->up);
}

lum_mat4 lum_scene_projection_matrix(const lum_scene *scene)
{
    const lum_camera *c = &scene->camera;
    if (c->projection == LUM_PROJECTION_ORTHOGRAPHIC)
        return lum_mat4_ortho(c->left, c->right, c->bottom, c->top, c->near, c->far);
    return lum_mat4_perspective(c->fovy_deg, (float)scene->width / (float)scene->height, c->near,
                                c->far);
}

/* A light given in world space moves with the camera: its position (a point or, with w = 0,
 * a direction) and spot direction are multiplied by the view matrix, as glLightfv does with
 * the model-view matrix current when it is called after gluLookAt. */
static lum_light light_in_eye_space(const lum_scene_light *sl, const lum_mat4 *view)
{
    lum_light l = sl->light;
    if (sl->space == LUM_SPACE_WORLD) {
        l.position = lum_mat4_mul_vec4(view, l.position);
        l.spot_direction = lum_mat4_mul_direction(view, l.spot_direction);
    }
    lum_light_prepare(&l);
    return l;
}

static bool build_object_mesh(const lum_scene_object *o, lum_mesh *mesh,
                              lum_named_material **materials, int *material_count,
                              lum_error *err)
{
    *materials = NULL;
    *material_count = 0;
    switch (o->kind) {
    case LUM_OBJECT_CUBE: return lum_mesh_cube(mesh, o->size, err);
    case LUM_OBJECT_SPHERE:
        if (!lum_mesh_sphere(mesh, o->radius, o->parallels, o->meridians, o->noise,
                             o->noise_axis, o->seed, err))
            return false;
        /* The lab 09_3 colours are a formula over the sphere's grid (mesh.h). */
        return o->colors != LUM_SPHERE_COLORS_LAB09_3 ||
               lum_mesh_sphere_lab09_colors(mesh, o->parallels, o->meridians, err);
    case LUM_OBJECT_CYLINDER:
        return lum_mesh_cylinder(mesh, o->radius, o->height, o->segments, o->caps, err);
    case LUM_OBJECT_CONE: return lum_mesh_cone(mesh, o->radius, o->height, o->segments, o->caps, err);
    case LUM_OBJECT_PLANE: return lum_mesh_plane(mesh, o->size, o->segments, err);
    case LUM_OBJECT_OBJ: return lum_obj_load(o->path, mesh, materials, material_count, err);
    }
    return lum_fail(err, LUM_EXIT_FAILURE, NULL, o->line, 0, "unknown object kind");
}

static lum_vertex_in *vertex_inputs(const lum_mesh *mesh)
{
    lum_vertex_in *v = malloc((size_t)(mesh->vertex_count > 0 ? mesh->vertex_count : 1) * sizeof *v);
    if (!v)
        return NULL;
    for (int i = 0; i < mesh->vertex_count; i++) {
        v[i].position = mesh->positions[i];
        v[i].normal = mesh->normals[i];
        v[i].color = mesh->colors ? mesh->colors[i] : (lum_vec4){1, 1, 1, 1};
    }
    return v;
}

typedef struct {
    const lum_scene *scene;
    const lum_render_request *request;
    lum_framebuffer *fb;
    lum_stats *stats;
    lum_mat4 view, projection;
    const lum_light *lights;
    int object_index;
} frame;

/* The triangles of an OBJ split by material, each group with only the vertices it uses,
 * so that drawing G groups shades each vertex about once instead of G times:
 * triangles are bucketed by group with one counting pass, and each group's vertices are
 * gathered through a remap table stamped with the group, in O(vertices + triangles). */
typedef struct {
    int group_count;     /* material groups: group g + 1 holds material g, group 0 "none" */
    int *first;          /* group_count + 1 offsets into order */
    int *order;          /* triangle numbers, grouped */
    int *stamp;          /* per mesh vertex: the last group that gathered it */
    uint32_t *remap;     /* per mesh vertex: its index in that group */
    lum_vertex_in *vertices; /* the current group's vertices */
    uint32_t *indices;       /* the current group's triangles, 3 indices each */
} material_groups;

static void material_groups_free(material_groups *g)
{
    free(g->first);
    free(g->order);
    free(g->stamp);
    free(g->remap);
    free(g->vertices);
    free(g->indices);
}

/* The group of triangle i: its OBJ material + 1, or 0 (OpenGL's default material) for
 * "before any usemtl" and for anything out of range. */
static int group_of(const material_groups *g, const lum_mesh *mesh, int i)
{
    int k = mesh->triangle_material[i] + 1;
    return k >= 0 && k < g->group_count ? k : 0;
}

static bool material_groups_init(material_groups *g, const lum_mesh *mesh, int material_count)
{
    *g = (material_groups){.group_count = material_count + 1};
    size_t v = (size_t)(mesh->vertex_count > 0 ? mesh->vertex_count : 1);
    size_t t = (size_t)(mesh->triangle_count > 0 ? mesh->triangle_count : 1);
    g->first = calloc((size_t)g->group_count + 1, sizeof *g->first);
    g->order = malloc(t * sizeof *g->order);
    g->stamp = malloc(v * sizeof *g->stamp);
    g->remap = malloc(v * sizeof *g->remap);
    g->vertices = malloc(v * sizeof *g->vertices);
    g->indices = malloc(3 * t * sizeof *g->indices);
    int *next = malloc((size_t)g->group_count * sizeof *next); /* fill cursor per group */
    if (!g->first || !g->order || !g->stamp || !g->remap || !g->vertices || !g->indices ||
        !next) {
        free(next);
        material_groups_free(g);
        *g = (material_groups){0};
        return false;
    }
    /* counting sort by group: first[k + 1] counts group k, then prefix sums */
    for (int i = 0; i < mesh->triangle_count; i++)
        g->first[group_of(g, mesh, i) + 1]++;
    for (int k = 0; k < g->group_count; k++)
        g->first[k + 1] += g->first[k];
    for (int k = 0; k < g->group_count; k++)
        next[k] = g->first[k];
    for (int i = 0; i < mesh->triangle_count; i++)
        g->order[next[group_of(g, mesh, i)]++] = i;
    free(next);
    for (int i = 0; i < mesh->vertex_count; i++)
        g->stamp[i] = -1;
    return true;
}

/* Gather group k's triangles and vertices into g->indices and g->vertices. */
static void material_group_gather(material_groups *g, int k, const lum_mesh *mesh,
                                  const lum_vertex_in *all, int *vertex_count,
                                  int *triangle_count)
{
    int nv = 0, nt = 0;
    for (int j = g->first[k]; j < g->first[k + 1]; j++, nt++)
        for (int c = 0; c < 3; c++) {
            uint32_t i = mesh->indices[3 * g->order[j] + c];
            if (g->stamp[i] != k) {
                g->stamp[i] = k;
                g->remap[i] = (uint32_t)nv;
                g->vertices[nv++] = all[i];
            }
            g->indices[3 * nt + c] = g->remap[i];
        }
    *vertex_count = nv;
    *triangle_count = nt;
}

static bool draw_with_material(const frame *f, const lum_scene_object *o,
                               const lum_vertex_in *vertices, int vertex_count,
                               const lum_material *material, const uint32_t *indices,
                               int triangle_count, lum_error *err)
{
    const lum_scene *s = f->scene;
    lum_lighting_uniforms u = {0};
    u.transform.modelview = lum_mat4_mul(&f->view, &o->model);
    u.transform.mvp = lum_mat4_mul(&f->projection, &u.transform.modelview);
    lum_mat4_normal_matrix(&u.transform.modelview, &u.transform.normal_matrix);
    u.light_model = s->light_model;
    u.lights = f->lights;
    u.light_count = s->light_count;
    u.material = *material;
    u.color_material = o->color_material;
    u.output = f->request->output;
    u.output_light = f->request->output_light;
    lum_draw_call call = {
        .vertices = vertices,
        .vertex_count = vertex_count,
        .indices = indices,
        .triangle_count = triangle_count,
        .program = lum_program_lit(s->options.shading, &u),
        .raster = s->options.raster,
        .subpixel_bits = s->options.subpixel_bits,
        .cull = s->options.cull,
        .finite_far = isfinite(s->camera.far),
        .depth = {.depth_test = true, .depth_write = true},
        .hooks = f->request->hooks,
        .measure_time = f->request->measure_time,
    };
    if (f->request->before_draw)
        f->request->before_draw(f->request->ctx, f->object_index, &call);
    return lum_draw(f->fb, &call, f->stats, err);
}

static bool draw_object(const frame *f, const lum_scene_object *o, lum_error *err)
{
    lum_mesh built = {0}, faceted = {0};
    lum_named_material *obj_materials = NULL;
    int obj_material_count = 0;
    lum_vertex_in *vertices = NULL;
    bool ok = build_object_mesh(o, &built, &obj_materials, &obj_material_count, err);
    const lum_mesh *mesh = &built;
    if (ok && f->scene->options.normals == LUM_NORMALS_FACE) {
        ok = lum_mesh_with_face_normals(&built, &faceted, err);
        mesh = &faceted;
    }
    if (!ok && err && !err->file[0]) { /* a mesh's error: point at the object's statement */
        snprintf(err->file, sizeof err->file, "%s", f->scene->source);
        err->line = o->line;
    }
    if (ok && !(vertices = vertex_inputs(mesh)))
        ok = lum_fail_oom(err, NULL);

    /* The object's own `material` wins; else each OBJ material draws its own triangles, and
     * those before any usemtl (group -1) take OpenGL's default material. */
    lum_material fallback = o->material >= 0 ? f->scene->materials[o->material].material
                                             : lum_material_default();
    if (ok && (o->material >= 0 || !mesh->triangle_material)) {
        ok = draw_with_material(f, o, vertices, mesh->vertex_count, &fallback, mesh->indices,
                                mesh->triangle_count, err);
    } else if (ok) {
        material_groups groups;
        if (!material_groups_init(&groups, mesh, obj_material_count))
            ok = lum_fail_oom(err, NULL);
        for (int k = 0; ok && k < groups.group_count; k++) {
            int vertex_count, triangle_count;
            material_group_gather(&groups, k, mesh, vertices, &vertex_count, &triangle_count);
            const lum_material *m = k == 0 ? &fallback : &obj_materials[k - 1].material;
            if (triangle_count > 0)
                ok = draw_with_material(f, o, groups.vertices, vertex_count, m, groups.indices,
                                        triangle_count, err);
        }
        material_groups_free(&groups);
    }
    free(vertices);
    free(obj_materials);
    lum_mesh_free(&faceted);
    lum_mesh_free(&built);
    return ok;
}

bool lum_render_scene(const lum_scene *scene, lum_framebuffer *fb, lum_stats *stats,
                      lum_error *err)
{
    return lum_render_scene_with(scene, NULL, fb, stats, err);
}

bool lum_render_scene_with(const lum_scene *scene, const lum_render_request *request,
                           lum_framebuffer *fb, lum_stats *stats, lum_error *err)
{
    static const lum_render_request plain = {.output = LUM_OUTPUT_COLOR};
    if (!request)
        request = &plain;
    lum_stats local = {0};
    if (!stats)
        stats = &local;
    if (!lum_framebuffer_init(fb, scene->width, scene->height, err))
        return false;
    lum_framebuffer_clear(fb, scene->background);

    lum_light *lights = malloc((size_t)(scene->light_count > 0 ? scene->light_count : 1) *
                               sizeof *lights);
    if (!lights)
        return lum_fail_oom(err, NULL);
    frame f = {scene, request, fb, stats, lum_scene_view_matrix(scene),
               lum_scene_projection_matrix(scene), lights, 0};
    for (int i = 0; i < scene->light_count; i++)
        lights[i] = light_in_eye_space(&scene->lights[i], &f.view);

    bool ok = true;
    for (int i = 0; ok && i < scene->object_count; i++) {
        f.object_index = i;
        ok = draw_object(&f, &scene->objects[i], err);
    }
    free(lights);
    return ok;
}
