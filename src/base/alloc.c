/* The library's allocator, with the test-only fault injector of alloc.h. */
#include "base/alloc.h"

#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>

static atomic_long calls;        /* allocation calls since the last arming */
static atomic_long failures;     /* injected failures since then */
static atomic_long live;         /* blocks handed out and not yet freed */
static atomic_long fail_at = -1; /* 0-based index of the first call to fail; -1: never */
static atomic_int fail_sticky;   /* fail every call from fail_at on, not only that one */

/* 1 when this allocation call is to fail (counts the call). */
static int injected(void)
{
    long at = atomic_load_explicit(&fail_at, memory_order_relaxed);
    long k = atomic_fetch_add_explicit(&calls, 1, memory_order_relaxed);
    if (at < 0 || k < at) return 0;
    if (k > at && !atomic_load_explicit(&fail_sticky, memory_order_relaxed)) return 0;
    atomic_fetch_add_explicit(&failures, 1, memory_order_relaxed);
    return 1;
}

/* p, counted as one more live block when it is one. */
static void *counted(void *p)
{
    if (p) atomic_fetch_add_explicit(&live, 1, memory_order_relaxed);
    return p;
}

void *hgv_malloc(size_t size)
{
    return injected() ? NULL : counted(malloc(size ? size : 1));
}

void *hgv_calloc(size_t n, size_t size)
{
    if (size && n > SIZE_MAX / size) return NULL; /* n * size overflows */
    if (!n || !size) n = size = 1;
    return injected() ? NULL : counted(calloc(n, size));
}

void *hgv_realloc(void *p, size_t size)
{
    if (!p) return hgv_malloc(size);
    return injected() ? NULL : realloc(p, size ? size : 1); /* the same live block, moved or not */
}

void hgv_free(void *p)
{
    if (!p) return;
    atomic_fetch_sub_explicit(&live, 1, memory_order_relaxed);
    free(p);
}

void hgv_alloc_fail_after(long n, int sticky)
{
    atomic_store(&fail_at, n < 0 ? -1 : n);
    atomic_store(&fail_sticky, sticky != 0);
    atomic_store(&calls, 0);
    atomic_store(&failures, 0);
}

long hgv_alloc_count(void)
{
    return atomic_load(&calls);
}

long hgv_alloc_failures(void)
{
    return atomic_load(&failures);
}

long hgv_alloc_live(void)
{
    return atomic_load(&live);
}
