/* alloc_hook.c: the allocation failures test_alloc_fail injects. Linked (with
 * -Wl,--wrap=malloc,--wrap=calloc,--wrap=realloc,--wrap=free,--wrap=strdup) into one extra
 * build of the lumina command, lumina-failalloc, and nowhere else: every allocation the
 * program's own code makes goes through here, libraries' (libpng, libc) do not.
 *
 *   LUMINA_FAIL_ALLOC=N   the Nth allocation (1-based) fails, the others succeed (0 or
 *                         unset: none fails); every malloc, calloc, realloc and strdup counts
 *   LUMINA_ALLOC_REPORT=1 print "allocations: N" on stderr at exit
 *
 * At exit the blocks still allocated are counted; if any is, the program prints how many
 * and exits with status 99, so a leak on a failure path fails the test in any build, not
 * only under LeakSanitizer. Counters are atomic: the renderer may use threads.
 */
#include <stdatomic.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

void *__real_malloc(size_t size);
void *__real_calloc(size_t n, size_t size);
void *__real_realloc(void *p, size_t size);
void __real_free(void *p);
void *__wrap_malloc(size_t size);
void *__wrap_calloc(size_t n, size_t size);
void *__wrap_realloc(void *p, size_t size);
void __wrap_free(void *p);
char *__wrap_strdup(const char *s);

static atomic_long calls, live;
static long fail_from = -1; /* 0: not yet read from the environment */
static bool report;

static void at_exit(void)
{
    if (report)
        fprintf(stderr, "allocations: %ld\n", atomic_load(&calls));
    long n = atomic_load(&live);
    if (n != 0) {
        fprintf(stderr, "alloc_hook: %ld block(s) still allocated at exit\n", n);
        fflush(stderr);
        _exit(99);
    }
}

/* Whether this allocation must fail; reads the environment on the first call. */
static bool must_fail(void)
{
    if (fail_from < 0) {
        const char *e = getenv("LUMINA_FAIL_ALLOC");
        fail_from = e ? atol(e) : 0;
        const char *r = getenv("LUMINA_ALLOC_REPORT");
        report = r && *r == '1';
        atexit(at_exit);
    }
    long k = atomic_fetch_add(&calls, 1) + 1;
    return fail_from > 0 && k == fail_from;
}

void *__wrap_malloc(size_t size)
{
    if (must_fail())
        return NULL;
    void *p = __real_malloc(size);
    if (p)
        atomic_fetch_add(&live, 1);
    return p;
}

void *__wrap_calloc(size_t n, size_t size)
{
    if (must_fail())
        return NULL;
    void *p = __real_calloc(n, size);
    if (p)
        atomic_fetch_add(&live, 1);
    return p;
}

void *__wrap_realloc(void *p, size_t size)
{
    if (must_fail())
        return NULL; /* p stays valid, as realloc's failure leaves it */
    void *q = __real_realloc(p, size);
    if (q && !p)
        atomic_fetch_add(&live, 1);
    return q;
}

void __wrap_free(void *p)
{
    if (p)
        atomic_fetch_sub(&live, 1);
    __real_free(p);
}

char *__wrap_strdup(const char *s)
{
    size_t n = strlen(s) + 1;
    char *d = __wrap_malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}
