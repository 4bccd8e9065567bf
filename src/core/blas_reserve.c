/* The BLAS work buffer, claimed before Ipopt runs (colloc_impl.h).
 *
 * OpenBLAS maps a 128 MiB work buffer on its first level-3 call, deep
 * inside MUMPS's factorisation, and when that mmap fails (a ulimit -v
 * address-space limit) it retries forever at full CPU. So before the
 * first solve of the process: check that the address space for the
 * buffer is there (HGV_ERR_NOMEM if not), then make the BLAS claim it with
 * one small dgemm while it is; OpenBLAS keeps the buffer for later calls.
 * A BLAS without dgemm_ in the process, or one that needs no buffer, is
 * left alone. */
#include "core/colloc_impl.h"

#include <dlfcn.h>
#include <string.h>
#include <sys/mman.h>

#define BLAS_BUFFER ((size_t)136 << 20) /* OpenBLAS 0.3: 128 MiB + alignment (it tries up to 129 MiB) */
#define N 128                            /* above OpenBLAS's small-matrix path, which takes no buffer */

typedef void dgemm_fn(const char *, const char *, const int *, const int *, const int *, const double *,
                      const double *, const int *, const double *, const int *, const double *, double *,
                      const int *);

static int claimed;

hgv_status hgv_blas_reserve(hgv_error *err)
{
    if (claimed) return HGV_OK;
    void *sym = dlsym(RTLD_DEFAULT, "dgemm_");
    dgemm_fn *dgemm = NULL;
    memcpy(&dgemm, &sym, sizeof dgemm); /* POSIX: a data pointer from dlsym to a function pointer */
    if (!dgemm) return claimed = 1, HGV_OK;
    void *probe = mmap(NULL, BLAS_BUFFER, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (probe == MAP_FAILED)
        return hgv_error_set(err, HGV_ERR_NOMEM, "hgv_colloc_solve",
                             "no memory for the linear algebra's work buffer (%zu MiB of address space)",
                             BLAS_BUFFER >> 20);
    munmap(probe, BLAS_BUFFER);
    static double a[N * N], b[N * N], c[N * N]; /* zeros: the product is only for the buffer */
    const int n = N;
    const double one = 1.0, zero = 0.0;
    dgemm("N", "N", &n, &n, &n, &one, a, &n, b, &n, &zero, c, &n);
    claimed = 1;
    return HGV_OK;
}
