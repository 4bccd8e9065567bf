/* hgvopt (private) — the library's allocator: malloc / calloc / realloc /
 * free behind one door, so that tests can make any allocation fail and see
 * that nothing leaks (tests/test_alloc.c walks every allocation of a call
 * and checks that each failure ends in HGV_ERR_NOMEM with every block
 * freed). Memory from these functions must be released with hgv_free.
 *
 * The fault injector is always compiled in: a few relaxed atomic operations
 * per allocation, nothing next to the work an allocation does. */
#ifndef HGV_ALLOC_H
#define HGV_ALLOC_H

#include <stddef.h>

/* As malloc, calloc (n * size checked for overflow), realloc and free,
 * except that a size of 0 is taken as 1, so NULL always means failure. A
 * failed hgv_realloc leaves p allocated and unchanged. */
void *hgv_malloc(size_t size);
void *hgv_calloc(size_t n, size_t size);
void *hgv_realloc(void *p, size_t size);
void hgv_free(void *p);

/* Fault injection, for tests only (the counters are atomic, but with
 * several threads allocating, which call is "call n + 1" is up to the
 * scheduler). After hgv_alloc_fail_after(n, sticky) the next
 * n allocation calls (hgv_malloc, hgv_calloc, hgv_realloc) succeed and call
 * n + 1 fails — and, when sticky is non-zero, every call after it too.
 * n < 0 turns injection off (the default). Restarts hgv_alloc_count and
 * hgv_alloc_failures (not hgv_alloc_live). */
void hgv_alloc_fail_after(long n, int sticky);
/* Allocation calls since the last hgv_alloc_fail_after (failed ones included). */
long hgv_alloc_count(void);
/* Injected failures since the last hgv_alloc_fail_after. */
long hgv_alloc_failures(void);
/* Blocks allocated by hgv_malloc / hgv_calloc / hgv_realloc(NULL, ...) and
 * not yet passed to hgv_free, since the process started. */
long hgv_alloc_live(void);

#endif
