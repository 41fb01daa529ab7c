/* obj.c: the Wavefront OBJ and MTL loader. It reads the file a line at a time, keeps the
 * v and vn arrays, welds each distinct (position, normal) pair of face corners into one
 * mesh vertex through a hash table, fan-triangulates polygons, and names the file, line
 * and column of anything it cannot accept.
 *
 * The subset and the choices made where the format is loose:
 *   - v x y z, v x y z w (w ignored), and the common colour extension v x y z r g b. If any
 *     vertex has a colour the mesh gets colours, and vertices without one are white.
 *   - vn (normalized on reading; vn 0 0 0 stays zero), vt (counted for index checks only).
 *   - f with 3 or more corners v, v/vt, v//vn or v/vt/vn, fan-triangulated (0, k, k+1).
 *     A positive index k is the k-th element defined so far (1-based, so an index may not
 *     point forwards); a negative one counts back from the last (-1 is the last); 0 is an
 *     error. If every corner of every face has a normal, vertices are the distinct
 *     (position, normal) pairs; otherwise the normals are ignored, vertices are the
 *     distinct positions, and the normals are computed (lum_mesh_compute_vertex_normals).
 *     Vertices come in the order faces first use them; unused positions are dropped.
 *   - mtllib FILE... (relative to the OBJ's folder unless absolute; each file loaded once),
 *     usemtl NAME (must name a material already loaded; triangles before the first usemtl
 *     get material -1, "the object's own material"). Names are single tokens.
 *   - Every other statement (o, g, s, l, p, vp, cstype, ...) is ignored. A '#' that starts
 *     a token starts a comment. A UTF-8 byte order mark is skipped. Columns count bytes.
 *   - Numbers are read with strtod, which must consume the whole token, in the C locale
 *     (the caller must not change LC_NUMERIC); nan, inf, hexadecimal (0x...) and values
 *     outside float's range are errors. Backslash line continuation is not supported.
 *   - Limits, checked before anything grows: a line of at most OBJ_LINE_MAX bytes, a file
 *     of at most OBJ_FILE_MAX bytes, no NUL byte, LUM_MAX_MESH_VERTICES positions, normals
 *     and mesh vertices, LUM_MAX_MESH_TRIANGLES triangles, OBJ_MAX_MATERIALS materials.
 *
 * MTL: newmtl NAME, then Ka, Kd, Ks, Ke (r g b, or one grey value), Ns (shininess, finite
 * and >= 0, not clamped), d (alpha in [0, 1]) and Tr (= 1 - d); every other statement
 * (illum, Ni, map_*, ...) is ignored. A material starts as lum_material_default(); the last
 * definition of a name wins.
 */
#define _POSIX_C_SOURCE 200809L
#include "lumina/mesh.h"

#include <errno.h>
#include <float.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define OBJ_LINE_MAX 65536       /* bytes in one line, without its newline */
#define OBJ_FILE_MAX (1LL << 30) /* 1 GiB */
#define OBJ_CHUNK 65536          /* fread granularity */
#define OBJ_MAX_MATERIALS 65536
#define OBJ_MAX_LIBRARIES 256 /* distinct mtllib files */
#define OBJ_PATH_MAX 4096

/* ---- reading lines ---- */

typedef struct {
    FILE *fp;         /* NULL when reading from memory */
    const char *path; /* as messages name it */
    char *chunk;      /* from memory: the caller's text, not owned */
    size_t chunk_pos, chunk_len;
    char *line; /* OBJ_LINE_MAX + 2 bytes: the current line, its '\r', a NUL */
    size_t line_len;
    int line_no;
    long long bytes;
} reader;

static void reader_close(reader *r)
{
    if (r->fp) {
        fclose(r->fp);
        free(r->chunk);
    }
    free(r->line);
    memset(r, 0, sizeof *r);
}

/* Take ownership of fp (closed on failure too) and check the file's size up front. */
static bool reader_init(reader *r, FILE *fp, const char *path, lum_error *err)
{
    memset(r, 0, sizeof *r);
    r->fp = fp;
    r->path = path;
    struct stat st;
    if (fstat(fileno(fp), &st) == 0) {
        if (S_ISDIR(st.st_mode)) {
            reader_close(r);
            return lum_fail(err, LUM_EXIT_BAD_INPUT, path, 0, 0, "cannot read: %s",
                            strerror(EISDIR));
        }
        if (S_ISREG(st.st_mode) && (long long)st.st_size > OBJ_FILE_MAX) {
            reader_close(r);
            return lum_fail(err, LUM_EXIT_BAD_INPUT, path, 0, 0,
                            "file is larger than 1 GiB (%lld bytes)", (long long)st.st_size);
        }
    }
    r->chunk = malloc(OBJ_CHUNK);
    r->line = malloc(OBJ_LINE_MAX + 2);
    if (!r->chunk || !r->line) {
        reader_close(r);
        return lum_fail_oom(err, path);
    }
    return true;
}

/* Read `length` bytes of text from memory (borrowed, not copied; no NUL needed at the end).
 * The text is the one chunk, so lines and limits behave as for a file of those bytes. */
static bool reader_init_memory(reader *r, const char *text, size_t length, const char *path,
                               lum_error *err)
{
    memset(r, 0, sizeof *r);
    r->path = path;
    if (length > (size_t)OBJ_FILE_MAX)
        return lum_fail(err, LUM_EXIT_BAD_INPUT, path, 0, 0,
                        "file is larger than 1 GiB (%zu bytes)", length);
    r->chunk = (char *)text; /* only read: memchr and memcpy */
    r->chunk_len = length;
    r->bytes = (long long)length;
    r->line = malloc(OBJ_LINE_MAX + 2);
    if (!r->line)
        return lum_fail_oom(err, path);
    return true;
}

static int line_too_long(const reader *r, lum_error *err)
{
    lum_fail(err, LUM_EXIT_BAD_INPUT, r->path, r->line_no, OBJ_LINE_MAX + 1,
             "line longer than %d bytes", OBJ_LINE_MAX);
    return -1;
}

/* Read the next line into r->line (without "\n" or "\r\n"). 1: a line, 0: end of file,
 * -1: error (too long, NUL byte, over 1 GiB, read failure). */
static int reader_next(reader *r, lum_error *err)
{
    bool any = false;
    r->line_len = 0;
    r->line_no++;
    for (;;) {
        if (r->chunk_pos == r->chunk_len) {
            size_t got = r->fp ? fread(r->chunk, 1, OBJ_CHUNK, r->fp) : 0;
            if (got == 0) {
                if (r->fp && ferror(r->fp)) {
                    lum_fail(err, LUM_EXIT_BAD_INPUT, r->path, r->line_no, 0, "read error: %s",
                             strerror(errno));
                    return -1;
                }
                if (!any)
                    return 0;
                break; /* a last line without a newline */
            }
            r->chunk_pos = 0;
            r->chunk_len = got;
            r->bytes += (long long)got;
            if (r->bytes > OBJ_FILE_MAX) { /* a pipe or device: no size known up front */
                lum_fail(err, LUM_EXIT_BAD_INPUT, r->path, r->line_no, 0,
                         "file is larger than 1 GiB");
                return -1;
            }
        }
        any = true;
        const char *start = r->chunk + r->chunk_pos;
        const size_t avail = r->chunk_len - r->chunk_pos;
        const char *nl = memchr(start, '\n', avail);
        const size_t seg = nl ? (size_t)(nl - start) : avail;
        /* A NUL first (within the length limit), so a binary file is named as such. */
        const size_t room = OBJ_LINE_MAX + 1 - r->line_len; /* + 1: room for a '\r' */
        const char *nul = memchr(start, '\0', seg < room ? seg : room);
        if (nul) {
            lum_fail(err, LUM_EXIT_BAD_INPUT, r->path, r->line_no,
                     (int)(r->line_len + (size_t)(nul - start)) + 1,
                     "NUL byte (is this a binary file?)");
            return -1;
        }
        if (seg > room)
            return line_too_long(r, err);
        memcpy(r->line + r->line_len, start, seg);
        r->line_len += seg;
        r->chunk_pos += seg + (nl ? 1 : 0);
        if (nl)
            break;
    }
    if (r->line_len > 0 && r->line[r->line_len - 1] == '\r')
        r->line_len--;
    if (r->line_len > OBJ_LINE_MAX)
        return line_too_long(r, err);
    if (r->line_no == 1 && r->line_len >= 3 && memcmp(r->line, "\xEF\xBB\xBF", 3) == 0)
        memset(r->line, ' ', 3); /* the UTF-8 byte order mark; columns stay byte offsets */
    r->line[r->line_len] = '\0';
    return 1;
}

/* ---- tokens ---- */

typedef struct {
    char *text; /* NUL-terminated inside the line buffer */
    int column; /* 1-based byte column */
} token;

typedef struct {
    char *line, *p;
} cursor;

static cursor cursor_start(reader *r)
{
    return (cursor){r->line, r->line};
}

static bool is_blank(char c)
{
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

/* The next whitespace-separated token, NUL-terminated in place; false at the end of the
 * line or at a '#' starting a token (the rest is a comment). */
static bool next_token(cursor *c, token *t)
{
    while (is_blank(*c->p))
        c->p++;
    if (*c->p == '\0' || *c->p == '#')
        return false;
    t->text = c->p;
    t->column = (int)(c->p - c->line) + 1;
    while (*c->p != '\0' && !is_blank(*c->p))
        c->p++;
    if (*c->p != '\0')
        *c->p++ = '\0';
    return true;
}

/* A token shortened to 32 bytes with control bytes shown as '?', for messages. */
typedef struct {
    char text[40];
} quoted;

static quoted quote(const char *s)
{
    quoted q;
    size_t n = 0;
    for (; n < 32 && s[n] != '\0'; n++) {
        const unsigned char ch = (unsigned char)s[n];
        q.text[n] = (ch < 0x20 || ch == 0x7f) ? '?' : (char)ch;
    }
    q.text[n] = '\0';
    if (s[n] != '\0')
        memcpy(q.text + n, "...", 4);
    return q;
}

static bool fail_at(lum_error *err, const reader *r, int column, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* A status-2 error at (line, column) of the file r reads. */
static bool fail_at(lum_error *err, const reader *r, int column, const char *fmt, ...)
{
    char message[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(message, sizeof message, fmt, ap);
    va_end(ap);
    return lum_fail(err, LUM_EXIT_BAD_INPUT, r->path, r->line_no, column, "%s", message);
}

/* ---- numbers and indices ---- */

/* A float: strtod must consume the whole token, and the value must be finite as a float. */
static bool parse_float(const reader *r, const token *t, float *out, lum_error *err)
{
    const char *digits = t->text + (t->text[0] == '+' || t->text[0] == '-');
    if (digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X')) /* strtod reads hex */
        return fail_at(err, r, t->column, "malformed number '%s' (hexadecimal is not accepted)",
                       quote(t->text).text);
    char *end;
    errno = 0;
    const double d = strtod(t->text, &end);
    if (end == t->text || *end != '\0')
        return fail_at(err, r, t->column, "malformed number '%s'", quote(t->text).text);
    if (isnan(d) || (isinf(d) && errno != ERANGE))
        return fail_at(err, r, t->column, "number '%s' is not finite", quote(t->text).text);
    if (!(fabs(d) <= FLT_MAX))
        return fail_at(err, r, t->column, "number '%s' is out of range for a float",
                       quote(t->text).text);
    *out = (float)d;
    return true;
}

/* Up to `max` numbers from the rest of the line; a further token is an error at that token.
 * Returns how many were read, or -1 on error. */
static int parse_numbers(cursor *c, const reader *r, const token *keyword, float *values, int max,
                         lum_error *err)
{
    int n = 0;
    token t;
    while (next_token(c, &t)) {
        if (n == max) {
            fail_at(err, r, t.column, "too many numbers after '%s' (at most %d)", keyword->text,
                    max);
            return -1;
        }
        if (!parse_float(r, &t, &values[n], err))
            return -1;
        n++;
    }
    return n;
}

typedef struct {
    const char *name;   /* "vertex" */
    const char *plural; /* "vertices" */
} index_kind;

static const index_kind KIND_VERTEX = {"vertex", "vertices"};
static const index_kind KIND_TEXCOORD = {"texture coordinate", "texture coordinates"};
static const index_kind KIND_NORMAL = {"normal", "normals"};

/* OBJ's index rule: k > 0 is the k-th element defined so far (1-based), k < 0 counts back
 * from the last one defined (-1 is the last), 0 is invalid. text is [+-]digits. */
static bool resolve_index(const reader *r, const char *text, int column, index_kind kind,
                          long long count, int *out, lum_error *err)
{
    const char *p = text;
    const bool negative = (*p == '-');
    if (*p == '-' || *p == '+')
        p++;
    if (*p < '0' || *p > '9')
        return fail_at(err, r, column, "malformed %s index '%s'", kind.name, quote(text).text);
    long long k = 0;
    for (; *p >= '0' && *p <= '9'; p++)
        if (k <= LLONG_MAX / 20) /* saturate: anything this large is out of range anyway */
            k = k * 10 + (*p - '0');
    if (*p != '\0')
        return fail_at(err, r, column, "malformed %s index '%s'", kind.name, quote(text).text);
    if (k == 0)
        return fail_at(err, r, column, "%s index 0 is invalid (OBJ indices start at 1)", kind.name);
    const long long resolved = negative ? count - k : k - 1;
    if (resolved < 0 || resolved >= count)
        return fail_at(err, r, column, "%s index %s out of range: %lld %s defined so far",
                       kind.name, quote(text).text, count, count == 1 ? kind.name : kind.plural);
    *out = (int)resolved;
    return true;
}

/* ---- the loader's state ---- */

/* Welding: the first mesh vertex made from a position is its "head" (position_vertex), found
 * by a direct look-up; the further (position, normal) pairs of a position, fewer and rarer,
 * go into an open-addressing hash table. Each face corner then touches memory near the
 * previous one in the usual file, where a hash of every pair would miss the cache. The key
 * is kept in the slot, so probing reads one cache line, not the vertex arrays. */
typedef struct {
    int32_t position, normal;
    uint32_t vertex; /* vertex index + 1; 0 marks an empty slot */
} vertex_slot;

typedef struct {
    vertex_slot *slots;
    uint32_t capacity; /* 0 or a power of two, at least twice count */
    uint32_t count;
} vertex_table;

typedef struct {
    int32_t *slots; /* material index + 1; 0 is an empty slot */
    uint32_t capacity;
} name_table;

typedef struct {
    const char *path; /* the OBJ as given */

    lum_vec3 *positions;      /* v */
    lum_vec4 *colors;         /* NULL until the first v with a colour */
    int32_t *position_vertex; /* the head vertex of each position, -1 before its first use */
    int position_count, position_cap;
    lum_vec3 *normals; /* vn, normalized */
    int normal_count, normal_cap;
    long long texcoord_count; /* vt */

    /* Mesh vertices: the (position, normal) index pair of each; normal -1 when absent. */
    int32_t *vertex_position, *vertex_normal;
    int vertex_count, vertex_cap;
    vertex_table table;
    bool all_normals; /* every face corner so far had a normal index */

    uint32_t *indices;      /* 3 per triangle */
    int *triangle_material; /* one per triangle, -1 before the first usemtl */
    int triangle_count, triangle_cap;
    bool any_usemtl;
    int current_material;

    lum_named_material *materials;
    int material_count, material_cap;
    name_table names;
    char **libraries; /* resolved paths of the mtllib files loaded */
    int library_count;
} obj_state;

static void state_free(obj_state *s)
{
    free(s->positions);
    free(s->colors);
    free(s->position_vertex);
    free(s->normals);
    free(s->vertex_position);
    free(s->vertex_normal);
    free(s->table.slots);
    free(s->indices);
    free(s->triangle_material);
    free(s->materials);
    free(s->names.slots);
    for (int i = 0; i < s->library_count; i++)
        free(s->libraries[i]);
    free(s->libraries);
    memset(s, 0, sizeof *s);
}

/* The capacity after growing one that is full: doubling from 256. The callers' limits
 * (at most 3 * 2^24 elements) keep it far from INT_MAX. */
static int grown(int capacity)
{
    return capacity ? 2 * capacity : 256;
}

/* realloc for count elements of size bytes (count > 0). */
static void *resize(void *p, int count, size_t size)
{
    return realloc(p, (size_t)count * size);
}

/* ---- v, vn ---- */

static const lum_vec4 WHITE = {1.0f, 1.0f, 1.0f, 1.0f};

/* v x y z [w] | v x y z r g b */
static bool parse_vertex(obj_state *s, const reader *r, cursor *c, const token *kw, lum_error *err)
{
    float x[6];
    const int n = parse_numbers(c, r, kw, x, 6, err);
    if (n < 0)
        return false;
    if (n != 3 && n != 4 && n != 6)
        return fail_at(err, r, kw->column,
                       "'v' takes x y z, x y z w or x y z r g b; got %d number%s", n,
                       n == 1 ? "" : "s");
    if (s->position_count >= LUM_MAX_MESH_VERTICES)
        return fail_at(err, r, kw->column, "too many vertices (the limit is %d)",
                       LUM_MAX_MESH_VERTICES);
    if (s->position_count == s->position_cap) {
        const int cap = grown(s->position_cap);
        lum_vec3 *p = resize(s->positions, cap, sizeof *p);
        if (!p)
            return lum_fail_oom(err, s->path);
        s->positions = p;
        int32_t *h = resize(s->position_vertex, cap, sizeof *h);
        if (!h)
            return lum_fail_oom(err, s->path);
        s->position_vertex = h;
        if (s->colors) {
            lum_vec4 *q = resize(s->colors, cap, sizeof *q);
            if (!q)
                return lum_fail_oom(err, s->path);
            s->colors = q;
        }
        s->position_cap = cap;
    }
    if (n == 6 && !s->colors) { /* the first coloured vertex: the earlier ones are white */
        s->colors = malloc((size_t)s->position_cap * sizeof *s->colors);
        if (!s->colors)
            return lum_fail_oom(err, s->path);
        for (int i = 0; i < s->position_count; i++)
            s->colors[i] = WHITE;
    }
    s->positions[s->position_count] = lum_vec3_make(x[0], x[1], x[2]);
    s->position_vertex[s->position_count] = -1;
    if (s->colors)
        s->colors[s->position_count] = n == 6 ? lum_vec4_make(x[3], x[4], x[5], 1.0f) : WHITE;
    s->position_count++;
    return true;
}

/* vn x y z */
static bool parse_normal(obj_state *s, const reader *r, cursor *c, const token *kw, lum_error *err)
{
    float x[3];
    const int n = parse_numbers(c, r, kw, x, 3, err);
    if (n < 0)
        return false;
    if (n != 3)
        return fail_at(err, r, kw->column, "'vn' takes 3 numbers; got %d", n);
    if (s->normal_count >= LUM_MAX_MESH_VERTICES)
        return fail_at(err, r, kw->column, "too many normals (the limit is %d)",
                       LUM_MAX_MESH_VERTICES);
    if (s->normal_count == s->normal_cap) {
        const int cap = grown(s->normal_cap);
        lum_vec3 *p = resize(s->normals, cap, sizeof *p);
        if (!p)
            return lum_fail_oom(err, s->path);
        s->normals = p;
        s->normal_cap = cap;
    }
    s->normals[s->normal_count++] = lum_vec3_normalize(lum_vec3_make(x[0], x[1], x[2]));
    return true;
}

/* ---- welding face corners into vertices ---- */

/* splitmix64's finalizer over the pair: every input bit affects every output bit. */
static uint32_t hash_pair(int32_t position, int32_t normal)
{
    uint64_t x = ((uint64_t)(uint32_t)position << 32) | (uint32_t)(normal + 1);
    x ^= x >> 30;
    x *= 0xbf58476d1ce4e5b9ULL;
    x ^= x >> 27;
    x *= 0x94d049bb133111ebULL;
    x ^= x >> 31;
    return (uint32_t)x;
}

/* The slot holding (position, normal), or the empty slot where it belongs (linear probing). */
static vertex_slot *table_slot(const vertex_table *table, int32_t position, int32_t normal)
{
    const uint32_t mask = table->capacity - 1;
    uint32_t h = hash_pair(position, normal) & mask;
    for (;;) {
        vertex_slot *slot = &table->slots[h];
        if (slot->vertex == 0 || (slot->position == position && slot->normal == normal))
            return slot;
        h = (h + 1) & mask;
    }
}

/* Double the table (at least 1024 slots) and re-insert every vertex that is not a head. */
static bool table_grow(obj_state *s)
{
    const uint32_t cap = s->table.capacity ? 2 * s->table.capacity : 1024;
    vertex_slot *slots = calloc(cap, sizeof *slots);
    if (!slots)
        return false;
    free(s->table.slots);
    s->table.slots = slots;
    s->table.capacity = cap;
    for (int v = 0; v < s->vertex_count; v++) {
        const int32_t p = s->vertex_position[v], n = s->vertex_normal[v];
        if (s->position_vertex[p] != v)
            *table_slot(&s->table, p, n) = (vertex_slot){p, n, (uint32_t)v + 1};
    }
    return true;
}

/* The mesh vertex of (position, normal), made on first use. t is the corner, for messages. */
static bool weld_vertex(obj_state *s, const reader *r, const token *t, int32_t position,
                        int32_t normal, uint32_t *out, lum_error *err)
{
    const int32_t head = s->position_vertex[position];
    if (head >= 0 && s->vertex_normal[head] == normal) {
        *out = (uint32_t)head;
        return true;
    }
    vertex_slot *slot = NULL;
    if (head >= 0) {
        if (2ULL * ((uint64_t)s->table.count + 1) > s->table.capacity && !table_grow(s))
            return lum_fail_oom(err, s->path);
        slot = table_slot(&s->table, position, normal);
        if (slot->vertex != 0) {
            *out = slot->vertex - 1;
            return true;
        }
    }
    if (s->vertex_count >= LUM_MAX_MESH_VERTICES)
        return fail_at(err, r, t->column, "too many distinct vertices (the limit is %d)",
                       LUM_MAX_MESH_VERTICES);
    if (s->vertex_count == s->vertex_cap) {
        const int cap = grown(s->vertex_cap);
        int32_t *p = resize(s->vertex_position, cap, sizeof *p);
        if (!p)
            return lum_fail_oom(err, s->path);
        s->vertex_position = p;
        int32_t *q = resize(s->vertex_normal, cap, sizeof *q);
        if (!q)
            return lum_fail_oom(err, s->path);
        s->vertex_normal = q;
        s->vertex_cap = cap;
    }
    const int v = s->vertex_count++;
    s->vertex_position[v] = position;
    s->vertex_normal[v] = normal;
    if (slot) {
        *slot = (vertex_slot){position, normal, (uint32_t)v + 1};
        s->table.count++;
    } else {
        s->position_vertex[position] = v;
    }
    *out = (uint32_t)v;
    return true;
}

static bool add_triangle(obj_state *s, const reader *r, const token *t, uint32_t a, uint32_t b,
                         uint32_t c, lum_error *err)
{
    if (s->triangle_count >= LUM_MAX_MESH_TRIANGLES)
        return fail_at(err, r, t->column, "too many triangles (the limit is %d)",
                       LUM_MAX_MESH_TRIANGLES);
    if (s->triangle_count == s->triangle_cap) {
        const int cap = grown(s->triangle_cap);
        uint32_t *p = resize(s->indices, 3 * cap, sizeof *p);
        if (!p)
            return lum_fail_oom(err, s->path);
        s->indices = p;
        int *q = resize(s->triangle_material, cap, sizeof *q);
        if (!q)
            return lum_fail_oom(err, s->path);
        s->triangle_material = q;
        s->triangle_cap = cap;
    }
    uint32_t *idx = &s->indices[3 * s->triangle_count];
    idx[0] = a;
    idx[1] = b;
    idx[2] = c;
    s->triangle_material[s->triangle_count++] = s->current_material;
    return true;
}

/* ---- f ---- */

typedef struct {
    int position, normal; /* normal -1 when the corner has none */
} corner;

/* One corner: v, v/vt, v//vn or v/vt/vn, each index resolved against the counts so far. */
static bool parse_face_corner(const obj_state *s, const reader *r, const token *t, corner *out,
                              lum_error *err)
{
    char *part[3] = {t->text, NULL, NULL};
    int parts = 1;
    for (char *p = t->text; *p != '\0'; p++) {
        if (*p != '/')
            continue;
        if (parts == 3)
            return fail_at(err, r, t->column + (int)(p - t->text),
                           "face corner has more than three parts (v/vt/vn)");
        *p = '\0';
        part[parts++] = p + 1;
    }
    const int col[3] = {t->column, part[1] ? t->column + (int)(part[1] - t->text) : 0,
                        part[2] ? t->column + (int)(part[2] - t->text) : 0};
    if (*part[0] == '\0')
        return fail_at(err, r, col[0], "face corner has no vertex index");
    if (!resolve_index(r, part[0], col[0], KIND_VERTEX, s->position_count, &out->position, err))
        return false;
    if (parts == 2 && *part[1] == '\0')
        return fail_at(err, r, col[1], "missing texture coordinate index after '/'");
    if (parts >= 2 && *part[1] != '\0') {
        int unused;
        if (!resolve_index(r, part[1], col[1], KIND_TEXCOORD, s->texcoord_count, &unused, err))
            return false;
    }
    out->normal = -1;
    if (parts == 3) {
        if (*part[2] == '\0')
            return fail_at(err, r, col[2], "missing normal index after '/'");
        if (!resolve_index(r, part[2], col[2], KIND_NORMAL, s->normal_count, &out->normal, err))
            return false;
    }
    return true;
}

/* f c0 c1 c2 ... cn: the fan (c0, c1, c2), (c0, c2, c3), ..., (c0, cn-1, cn). */
static bool parse_face(obj_state *s, const reader *r, cursor *c, const token *kw, lum_error *err)
{
    uint32_t first = 0, previous = 0;
    int corners = 0;
    token t;
    while (next_token(c, &t)) {
        corner k = {0, -1};
        uint32_t v = 0;
        if (!parse_face_corner(s, r, &t, &k, err) ||
            !weld_vertex(s, r, &t, k.position, k.normal, &v, err))
            return false;
        if (k.normal < 0)
            s->all_normals = false;
        if (corners == 0)
            first = v;
        else if (corners >= 2 && !add_triangle(s, r, &t, first, previous, v, err))
            return false;
        previous = v;
        corners++;
    }
    if (corners < 3)
        return fail_at(err, r, kw->column, "face has %d corner%s; a face needs at least 3", corners,
                       corners == 1 ? "" : "s");
    return true;
}

/* ---- materials ---- */

/* FNV-1a, 32 bits. */
static uint32_t hash_name(const char *name)
{
    uint32_t h = 2166136261u;
    for (const unsigned char *p = (const unsigned char *)name; *p; p++)
        h = (h ^ *p) * 16777619u;
    return h;
}

/* The slot holding `name`, or the empty slot where it belongs. */
static uint32_t name_slot(const obj_state *s, const char *name)
{
    const uint32_t mask = s->names.capacity - 1;
    uint32_t h = hash_name(name) & mask;
    while (s->names.slots[h] != 0 && strcmp(s->materials[s->names.slots[h] - 1].name, name) != 0)
        h = (h + 1) & mask;
    return h;
}

/* The material called name, -1 if none. */
static int find_material(const obj_state *s, const char *name)
{
    if (s->names.capacity == 0)
        return -1;
    const int32_t slot = s->names.slots[name_slot(s, name)];
    return slot - 1;
}

/* Point the name of material m at m, replacing an earlier material of that name. */
static void name_insert(obj_state *s, int m)
{
    s->names.slots[name_slot(s, s->materials[m].name)] = m + 1;
}

/* A new material called name (already length-checked), as lum_material_default(). */
static bool add_material(obj_state *s, const reader *r, const token *t, lum_error *err)
{
    if (s->material_count >= OBJ_MAX_MATERIALS)
        return fail_at(err, r, t->column, "too many materials (the limit is %d)",
                       OBJ_MAX_MATERIALS);
    if (s->material_count == s->material_cap) {
        const int cap = grown(s->material_cap);
        lum_named_material *p = resize(s->materials, cap, sizeof *p);
        if (!p)
            return lum_fail_oom(err, r->path);
        s->materials = p;
        s->material_cap = cap;
    }
    if (2U * ((uint32_t)s->material_count + 1) > s->names.capacity) {
        const uint32_t cap = s->names.capacity ? 2 * s->names.capacity : 64;
        int32_t *slots = calloc(cap, sizeof *slots);
        if (!slots)
            return lum_fail_oom(err, r->path);
        free(s->names.slots);
        s->names.slots = slots;
        s->names.capacity = cap;
        for (int m = 0; m < s->material_count; m++) /* in order, so the last one wins */
            name_insert(s, m);
    }
    lum_named_material *m = &s->materials[s->material_count];
    memset(m, 0, sizeof *m);
    memcpy(m->name, t->text, strlen(t->text) + 1);
    m->material = lum_material_default();
    name_insert(s, s->material_count++);
    return true;
}

/* The one name after newmtl or usemtl; false with an error if it is missing, followed by
 * another token, or too long. */
static bool parse_name(const reader *r, cursor *c, const token *kw, token *name, lum_error *err)
{
    if (!next_token(c, name))
        return fail_at(err, r, kw->column, "'%s' needs a material name", kw->text);
    token extra;
    if (next_token(c, &extra))
        return fail_at(err, r, extra.column,
                       "unexpected '%s' after the material name (names are one word)",
                       quote(extra.text).text);
    if (strlen(name->text) >= LUM_NAME_MAX)
        return fail_at(err, r, name->column, "material name longer than %d bytes",
                       LUM_NAME_MAX - 1);
    return true;
}

/* Ka/Kd/Ks/Ke r g b, or one grey value for all three. */
static bool parse_mtl_color(const reader *r, cursor *c, const token *kw, lum_vec3 *out,
                            lum_error *err)
{
    float x[3];
    const int n = parse_numbers(c, r, kw, x, 3, err);
    if (n < 0)
        return false;
    for (int i = 0; i < n && i < 3; i++)
        if (fabsf(x[i]) > LUM_COLOR_MAX)
            return fail_at(err, r, kw->column, "'%s' colour component %g is beyond +-%g", kw->text,
                           (double)x[i], (double)LUM_COLOR_MAX);
    if (n == 1)
        *out = lum_vec3_splat(x[0]);
    else if (n == 3)
        *out = lum_vec3_make(x[0], x[1], x[2]);
    else
        return fail_at(err, r, kw->column, "'%s' takes r g b or one grey value; got %d numbers",
                       kw->text, n);
    return true;
}

/* Ns, d, Tr: exactly one number in [min, max]. */
static bool parse_mtl_scalar(const reader *r, cursor *c, const token *kw, float min, float max,
                             float *out, lum_error *err)
{
    token t;
    if (!next_token(c, &t))
        return fail_at(err, r, kw->column, "'%s' needs a number", kw->text);
    float x;
    if (!parse_float(r, &t, &x, err))
        return false;
    if (x < min || x > max)
        return fail_at(err, r, t.column, "'%s' must be in [%g, %g], got %s", kw->text, (double)min,
                       (double)max, quote(t.text).text);
    token extra;
    if (next_token(c, &extra))
        return fail_at(err, r, extra.column, "too many numbers after '%s' (at most 1)", kw->text);
    *out = x;
    return true;
}

/* One MTL line; *current is the material this file's statements apply to (-1 before its
 * first newmtl). */
static bool parse_mtl_line(obj_state *s, reader *r, int *current, lum_error *err)
{
    cursor c = cursor_start(r);
    token kw;
    if (!next_token(&c, &kw))
        return true;
    const char *k = kw.text;
    if (strcmp(k, "newmtl") == 0) {
        token name;
        if (!parse_name(r, &c, &kw, &name, err) || !add_material(s, r, &name, err))
            return false;
        *current = s->material_count - 1;
        return true;
    }
    const bool known = strcmp(k, "Ka") == 0 || strcmp(k, "Kd") == 0 || strcmp(k, "Ks") == 0 ||
                       strcmp(k, "Ke") == 0 || strcmp(k, "Ns") == 0 || strcmp(k, "d") == 0 ||
                       strcmp(k, "Tr") == 0;
    if (!known)
        return true; /* illum, Ni, map_Kd, bump, ... */
    if (*current < 0)
        return fail_at(err, r, kw.column, "'%s' before any 'newmtl'", k);
    lum_material *m = &s->materials[*current].material;
    if (strcmp(k, "Ka") == 0)
        return parse_mtl_color(r, &c, &kw, &m->ambient, err);
    if (strcmp(k, "Kd") == 0)
        return parse_mtl_color(r, &c, &kw, &m->diffuse, err);
    if (strcmp(k, "Ks") == 0)
        return parse_mtl_color(r, &c, &kw, &m->specular, err);
    if (strcmp(k, "Ke") == 0)
        return parse_mtl_color(r, &c, &kw, &m->emission, err);
    if (strcmp(k, "Ns") == 0)
        return parse_mtl_scalar(r, &c, &kw, 0.0f, FLT_MAX, &m->shininess, err);
    if (strcmp(k, "d") == 0) /* dissolve: the opacity */
        return parse_mtl_scalar(r, &c, &kw, 0.0f, 1.0f, &m->alpha, err);
    float transparency; /* Tr: alpha = 1 - Tr */
    if (!parse_mtl_scalar(r, &c, &kw, 0.0f, 1.0f, &transparency, err))
        return false;
    m->alpha = 1.0f - transparency;
    return true;
}

static bool load_mtl(obj_state *s, FILE *fp, const char *path, lum_error *err)
{
    reader r;
    if (!reader_init(&r, fp, path, err))
        return false;
    int rc, current = -1;
    bool ok = true;
    while (ok && (rc = reader_next(&r, err)) > 0)
        ok = parse_mtl_line(s, &r, &current, err);
    reader_close(&r);
    return ok && rc == 0;
}

/* name relative to the OBJ's folder (the part of its path up to the last '/'), or as is
 * if absolute. False if the result does not fit. */
static bool resolve_library_path(const char *obj_path, const char *name, char *out, size_t size)
{
    const char *slash = strrchr(obj_path, '/');
    const int dir_len = (name[0] == '/' || !slash) ? 0 : (int)(slash - obj_path) + 1;
    const int n = snprintf(out, size, "%.*s%s", dir_len, obj_path, name);
    return n >= 0 && (size_t)n < size;
}

/* mtllib FILE...: each file loaded once, in order. */
static bool parse_mtllib(obj_state *s, const reader *r, cursor *c, const token *kw, lum_error *err)
{
    token t;
    int files = 0;
    while (next_token(c, &t)) {
        files++;
        char path[OBJ_PATH_MAX];
        if (!resolve_library_path(s->path, t.text, path, sizeof path))
            return fail_at(err, r, t.column, "material library path too long");
        bool loaded = false;
        for (int i = 0; i < s->library_count && !loaded; i++)
            loaded = strcmp(s->libraries[i], path) == 0;
        if (loaded)
            continue;
        if (s->library_count >= OBJ_MAX_LIBRARIES)
            return fail_at(err, r, t.column, "too many material libraries (the limit is %d)",
                           OBJ_MAX_LIBRARIES);
        char **list = realloc(s->libraries, ((size_t)s->library_count + 1) * sizeof *list);
        if (!list)
            return lum_fail_oom(err, s->path);
        s->libraries = list;
        if (!(s->libraries[s->library_count] = strdup(path)))
            return lum_fail_oom(err, s->path);
        const char *stored = s->libraries[s->library_count++];
        FILE *fp = fopen(stored, "rb");
        if (!fp) {
            const int e = errno;
            return fail_at(err, r, t.column, "cannot open material library '%s': %s",
                           quote(stored).text, strerror(e));
        }
        struct stat st; /* named here, at the mtllib, rather than by the library's reader */
        if (fstat(fileno(fp), &st) == 0 && S_ISDIR(st.st_mode)) {
            fclose(fp);
            return fail_at(err, r, t.column, "material library '%s' is a directory",
                           quote(stored).text);
        }
        if (!load_mtl(s, fp, stored, err))
            return false;
    }
    if (files == 0)
        return fail_at(err, r, kw->column, "'mtllib' needs a file name");
    return true;
}

/* usemtl NAME: the following faces use that (already loaded) material. */
static bool parse_usemtl(obj_state *s, const reader *r, cursor *c, const token *kw, lum_error *err)
{
    token name;
    if (!next_token(c, &name))
        return fail_at(err, r, kw->column, "'usemtl' needs a material name");
    token extra;
    if (next_token(c, &extra))
        return fail_at(err, r, extra.column,
                       "unexpected '%s' after the material name (names are one word)",
                       quote(extra.text).text);
    const int m = find_material(s, name.text);
    if (m < 0)
        return fail_at(err, r, name.column, "unknown material '%s'%s", quote(name.text).text,
                       s->library_count ? "" : " (no mtllib before it)");
    s->current_material = m;
    s->any_usemtl = true;
    return true;
}

/* ---- the OBJ file ---- */

static bool parse_obj_line(obj_state *s, reader *r, lum_error *err)
{
    cursor c = cursor_start(r);
    token kw;
    if (!next_token(&c, &kw))
        return true; /* blank or a comment */
    const char *k = kw.text;
    if (strcmp(k, "v") == 0)
        return parse_vertex(s, r, &c, &kw, err);
    if (strcmp(k, "vn") == 0)
        return parse_normal(s, r, &c, &kw, err);
    if (strcmp(k, "vt") == 0) {
        s->texcoord_count++;
        return true;
    }
    if (strcmp(k, "f") == 0)
        return parse_face(s, r, &c, &kw, err);
    if (strcmp(k, "mtllib") == 0)
        return parse_mtllib(s, r, &c, &kw, err);
    if (strcmp(k, "usemtl") == 0)
        return parse_usemtl(s, r, &c, &kw, err);
    return true; /* o, g, s, l, p, vp, cstype, ... */
}

/* Every line of the OBJ that r reads (closed here). */
static bool parse_obj_lines(obj_state *s, reader *r, lum_error *err)
{
    int rc;
    bool ok = true;
    while (ok && (rc = reader_next(r, err)) > 0)
        ok = parse_obj_line(s, r, err);
    reader_close(r);
    return ok && rc == 0;
}

static bool parse_obj_file(obj_state *s, lum_error *err)
{
    FILE *fp = fopen(s->path, "rb");
    if (!fp)
        return lum_fail(err, LUM_EXIT_BAD_INPUT, s->path, 0, 0, "cannot open: %s", strerror(errno));
    reader r;
    return reader_init(&r, fp, s->path, err) && parse_obj_lines(s, &r, err);
}

/* Some face lacked a normal: weld by position alone. Vertex v (a (position, normal) pair)
 * becomes the vertex of its position, numbered in order of first use. */
static bool weld_by_position(obj_state *s, lum_error *err)
{
    int *first_use = malloc(((size_t)s->position_count + 1) * sizeof *first_use);
    uint32_t *remap = malloc(((size_t)s->vertex_count + 1) * sizeof *remap);
    if (!first_use || !remap) {
        free(first_use);
        free(remap);
        return lum_fail_oom(err, s->path);
    }
    for (int p = 0; p < s->position_count; p++)
        first_use[p] = -1;
    int n = 0;
    for (int v = 0; v < s->vertex_count; v++) {
        const int p = s->vertex_position[v];
        if (first_use[p] < 0) {
            first_use[p] = n;
            s->vertex_position[n] = p; /* n <= v: compacting in place */
            s->vertex_normal[n] = -1;
            n++;
        }
        remap[v] = (uint32_t)first_use[p];
    }
    for (long long i = 0; i < 3LL * s->triangle_count; i++)
        s->indices[i] = remap[s->indices[i]];
    s->vertex_count = n;
    free(first_use);
    free(remap);
    return true;
}

/* The mesh from the welded vertices; the index and material arrays move into it. */
static bool build_mesh(obj_state *s, lum_mesh *out, lum_error *err)
{
    if (s->triangle_count == 0)
        return lum_fail(err, LUM_EXIT_BAD_INPUT, s->path, 0, 0, "no faces ('f' statements)");
    if (!s->all_normals && !weld_by_position(s, err))
        return false;
    lum_mesh m;
    if (!lum_mesh_alloc(&m, s->vertex_count, 0, s->colors != NULL, err))
        return false;
    free(m.indices);
    m.indices = s->indices;
    m.triangle_count = s->triangle_count;
    s->indices = NULL;
    if (s->any_usemtl) {
        m.triangle_material = s->triangle_material;
        s->triangle_material = NULL;
    }
    for (int v = 0; v < m.vertex_count; v++) {
        const int p = s->vertex_position[v];
        m.positions[v] = s->positions[p];
        if (m.colors)
            m.colors[v] = s->colors[p];
        if (s->all_normals)
            m.normals[v] = s->normals[s->vertex_normal[v]];
    }
    if (!s->all_normals)
        lum_mesh_compute_vertex_normals(&m);
    *out = m;
    return true;
}

/* lum_obj_load and lum_obj_parse: from the file `path`, or from text[0..length) if text. */
static bool obj_load(const char *path, const char *text, size_t length, lum_mesh *out,
                     lum_named_material **materials, int *material_count, lum_error *err)
{
    memset(out, 0, sizeof *out);
    if (materials)
        *materials = NULL;
    if (material_count)
        *material_count = 0;
    if (!path || !path[0])
        return lum_fail(err, LUM_EXIT_BAD_INPUT, NULL, 0, 0, "no OBJ file name given");
    obj_state s = {0};
    s.path = path;
    s.all_normals = true;
    s.current_material = -1;
    reader r;
    const bool parsed =
        text ? reader_init_memory(&r, text, length, path, err) && parse_obj_lines(&s, &r, err)
             : parse_obj_file(&s, err);
    const bool ok = parsed && build_mesh(&s, out, err);
    if (ok) {
        if (material_count)
            *material_count = s.material_count;
        if (materials && s.material_count > 0) {
            *materials = s.materials;
            s.materials = NULL;
        }
    }
    state_free(&s);
    return ok;
}

bool lum_obj_load(const char *path, lum_mesh *out, lum_named_material **materials,
                  int *material_count, lum_error *err)
{
    return obj_load(path, NULL, 0, out, materials, material_count, err);
}

bool lum_obj_parse(const char *text, size_t length, const char *name, lum_mesh *out,
                   lum_named_material **materials, int *material_count, lum_error *err)
{
    if (!text)
        text = "";
    return obj_load(name, text, length, out, materials, material_count, err);
}
