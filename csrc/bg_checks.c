/*
 * bg_checks.c -- the argument checks declared in bg_checks.h (broadcast inputs, per-point
 * calls on coefficient tables, grid ranges), moved unchanged from the generated C kernels'
 * templates.  Part of bikegen's C sources (csrc/), plain C99.
 */
#include "bg_checks.h"

#include <stddef.h>

int bg_check_broadcast(int64_t n, int64_t rows, int64_t width, const double *x, int optional)
{
    if (optional && rows == 0) return BG_STATUS_OK;
    if (rows != 1 && rows != n) return BG_STATUS_SIZE;
    if (x == NULL) return BG_STATUS_NULL;
    if (!bg_finite(x, rows * width)) return BG_STATUS_NONFINITE;
    return BG_STATUS_OK;
}

/* table[d * width + positive] > 0 for every design d (nothing when positive < 0). */
static int bg_check_positive(int64_t ndesigns, const double *table, int64_t width,
                             int64_t positive)
{
    int64_t i;
    if (positive < 0) return BG_STATUS_OK;
    for (i = 0; i < ndesigns; ++i) {
        if (!(table[i * width + positive] > 0.0)) return BG_STATUS_DOMAIN;
    }
    return BG_STATUS_OK;
}

int bg_check_points(int64_t npts, int64_t ndesigns, const double *table, int64_t width,
                    int64_t positive, const int64_t *design, const double *v)
{
    int64_t i;
    int rc;
    if (npts < 0 || ndesigns < 0) return BG_STATUS_SIZE;
    if (npts == 0) return BG_STATUS_OK;
    if (table == NULL || design == NULL || v == NULL) return BG_STATUS_NULL;
    if (!bg_finite(table, ndesigns * width)) return BG_STATUS_NONFINITE;
    rc = bg_check_positive(ndesigns, table, width, positive);
    if (rc != BG_STATUS_OK) return rc;
    for (i = 0; i < npts; ++i) {
        if (design[i] < 0 || design[i] >= ndesigns) return BG_STATUS_INDEX;
        if (!isfinite(v[i])) return BG_STATUS_NONFINITE;
    }
    return BG_STATUS_OK;
}

int bg_check_grid(int64_t ndesigns, const double *table, int64_t width, int64_t positive,
                  int64_t nv, const double *v, int64_t first, int64_t count)
{
    int rc;
    if (ndesigns < 0 || nv < 0 || first < 0 || count < 0) return BG_STATUS_SIZE;
    if (count == 0) return BG_STATUS_OK;
    if (table == NULL || v == NULL) return BG_STATUS_NULL;
    if (ndesigns == 0 || nv == 0 || first > ndesigns * nv - count) return BG_STATUS_INDEX;
    if (!bg_finite(table, ndesigns * width)) return BG_STATUS_NONFINITE;
    rc = bg_check_positive(ndesigns, table, width, positive);
    if (rc != BG_STATUS_OK) return rc;
    if (!bg_finite(v, nv)) return BG_STATUS_NONFINITE;
    return BG_STATUS_OK;
}
