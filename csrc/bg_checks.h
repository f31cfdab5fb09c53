/*
 * bg_checks.h -- finiteness and the argument checks shared by the entry points
 * of the generated C kernels (batch sizes, NULL pointers, broadcast rows,
 * per-design coefficient tables, design indices, grids of points).
 *
 * Each check returns BG_STATUS_OK or the first status (bg_status.h) that
 * applies, in the order documented at each function; the entry points return
 * it unchanged.  No allocation, no global state.  Part of bikegen's C sources
 * (csrc/), plain C99; no reference beyond the C99 standard (isfinite, 7.12.3.2).
 */
#ifndef BG_CHECKS_H
#define BG_CHECKS_H

#include <math.h>
#include <stdint.h>

#include "bg_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* 1 when all n values x[0 .. n-1] are finite, else 0 (also 1 for n <= 0).  Inline: the
   kernels call it on every point's results. */
static inline int bg_finite(const double *x, int64_t n)
{
    int64_t i;
    for (i = 0; i < n; ++i) {
        if (!isfinite(x[i])) {
            return 0;
        }
    }
    return 1;
}

/* Row i of a broadcast array of `rows` rows of `width` values: row 0 when rows == 1. */
static inline const double *bg_row(const double *x, int64_t rows, int64_t i, int64_t width)
{
    return x + (rows == 1 ? 0 : i) * width;
}

/* The same for an optional broadcast array: `zero` (a row of defaults) when rows == 0. */
static inline const double *bg_row_or(const double *x, int64_t rows, int64_t i, int64_t width,
                                      const double *zero)
{
    return rows == 0 ? zero : bg_row(x, rows, i, width);
}

/* A broadcast input of n points: rows (of width values each) must be 1 or n, or 0 when
   optional (then x may be NULL); x not NULL; all values finite.  SIZE, NULL, NONFINITE. */
int bg_check_broadcast(int64_t n, int64_t rows, int64_t width, const double *x, int optional);

/* A per-point call on a table of per-design coefficients (ndesigns rows of width values):
   npts, ndesigns >= 0 (SIZE); nothing more when npts == 0; table, design, v not NULL (NULL);
   table finite (NONFINITE); table[d * width + positive] > 0 for every design d when
   positive >= 0 (DOMAIN); then per point, design[i] in [0, ndesigns) (INDEX) and v[i] finite
   (NONFINITE). */
int bg_check_points(int64_t npts, int64_t ndesigns, const double *table, int64_t width,
                    int64_t positive, const int64_t *design, const double *v);

/* A range of points first .. first + count - 1 of the ndesigns x nv grid (design j / nv at
   v[j % nv]): counts >= 0 (SIZE); nothing more when count == 0; table, v not NULL (NULL);
   ndesigns, nv > 0 and the range inside the grid (INDEX); table finite (NONFINITE); the
   positive column as in bg_check_points (DOMAIN); v finite (NONFINITE). */
int bg_check_grid(int64_t ndesigns, const double *table, int64_t width, int64_t positive,
                  int64_t nv, const double *v, int64_t first, int64_t count);

#ifdef __cplusplus
}
#endif

#endif /* BG_CHECKS_H */
