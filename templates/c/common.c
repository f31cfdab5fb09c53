/* 1 when all n values are finite, else 0 (templates/c/common.c, shared by the generated C). */
static int bg_finite(const double *x, int64_t n)
{
    int64_t i;
    for (i = 0; i < n; ++i) {
        if (!isfinite(x[i])) {
            return 0;
        }
    }
    return 1;
}
