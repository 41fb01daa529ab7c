/* fuzz_scene.c: libFuzzer harness for the scene parser (make fuzz; docs/robustness.md).
 *
 * Each input is parsed by lum_scene_parse as a NUL-terminated copy. An input holding a NUL
 * byte is also written to a file and read by lum_scene_load, whose own check (an error at
 * the first NUL, with its line and column) is what a file with NUL bytes meets. Beyond "no
 * crash, no leak, no undefined behaviour" (ASan, UBSan) the harness checks what the parser
 * promises: an error is one status-2 line with a position inside the input, and a scene it
 * accepts has every value in range and finite camera matrices.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "lumina/render.h"
#include "lumina/scene.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char scene_path[4096];

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    const char *dir = getenv("TMPDIR");
    snprintf(scene_path, sizeof scene_path, "%s/lumina-fuzz-scene-%ld.scene",
             dir && *dir ? dir : "/tmp", (long)getpid());
    return 0;
}

#define CHECK(cond)                                                                       \
    do {                                                                                  \
        if (!(cond)) {                                                                    \
            fprintf(stderr, "fuzz_scene: check failed: %s (line %d)\n", #cond, __LINE__); \
            abort();                                                                      \
        }                                                                                 \
    } while (0)

/* One line, status 2 (1 only for memory), a position that exists in the input. */
static void check_error(const lum_error *err, size_t size)
{
    CHECK(err->status == LUM_EXIT_BAD_INPUT || err->status == LUM_EXIT_FAILURE);
    CHECK(err->message[0] != '\0');
    CHECK(strchr(err->message, '\n') == NULL && strchr(err->message, '\r') == NULL);
    CHECK(err->line >= 0 && (size_t)err->line <= size + 1);
    CHECK(err->column >= 0 && (size_t)err->column <= size + 2);
}

static bool finite4(const lum_mat4 *m)
{
    for (int k = 0; k < 16; k++)
        if (!isfinite(m->m[k]))
            return false;
    return true;
}

static void check_scene(const lum_scene *s)
{
    CHECK(s->width >= 1 && s->width <= 16384 && s->height >= 1 && s->height <= 16384);
    CHECK(s->light_count >= 0 && s->light_count <= LUM_MAX_LIGHTS);
    CHECK(s->material_count >= 0 && s->object_count >= 0);
    for (int i = 0; i < s->light_count; i++) {
        const lum_light *l = &s->lights[i].light;
        CHECK(l->spot_cutoff_deg == 180.0f ||
              (l->spot_cutoff_deg >= 0.0f && l->spot_cutoff_deg <= 90.0f));
        CHECK(l->spot_exponent >= 0.0f);
        CHECK(l->constant_attenuation >= 0.0f && l->linear_attenuation >= 0.0f &&
              l->quadratic_attenuation >= 0.0f);
        CHECK(l->constant_attenuation + l->linear_attenuation + l->quadratic_attenuation > 0.0f);
    }
    for (int i = 0; i < s->material_count; i++)
        CHECK(s->materials[i].material.shininess >= 0.0f);
    for (int i = 0; i < s->object_count; i++) {
        const lum_scene_object *o = &s->objects[i];
        CHECK(o->material >= -1 && o->material < s->material_count);
        CHECK(memchr(o->path, '\0', sizeof o->path) != NULL);
        CHECK(finite4(&o->model));
    }
    const lum_mat4 view = lum_scene_view_matrix(s), projection = lum_scene_projection_matrix(s);
    CHECK(finite4(&view));
    CHECK(finite4(&projection));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *text = malloc(size + 1);
    if (!text)
        return 0;
    memcpy(text, data, size);
    text[size] = '\0';
    lum_scene scene;
    lum_error err = {0};
    if (lum_scene_parse(text, "fuzz/input.scene", &scene, &err)) {
        check_scene(&scene);
        lum_scene_free(&scene);
    } else {
        check_error(&err, size);
    }
    free(text);

    if (memchr(data, '\0', size)) { /* the file loader's NUL check */
        FILE *f = fopen(scene_path, "wb");
        if (!f)
            return 0;
        const bool written = fwrite(data, 1, size, f) == size;
        if (fclose(f) != 0 || !written)
            return 0;
        lum_error file_err = {0};
        CHECK(!lum_scene_load(scene_path, &scene, &file_err));
        check_error(&file_err, size);
        CHECK(file_err.status == LUM_EXIT_BAD_INPUT && file_err.line >= 1);
        unlink(scene_path);
    }
    return 0;
}
