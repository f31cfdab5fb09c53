/*
 * bg_status.h -- the status codes returned by the numerical routines of csrc/.
 *
 * Their values are those of the public error codes of the generated headers
 * (BG_ERR_* of bikegen_whipple.h, BG_WNL_ERR_* of bikegen_whipple_nonlinear.h,
 * BG_PLANT_ERR_* of bikegen_plant.h), so a status can be returned through an
 * entry point unchanged; each generated C file checks the correspondence at
 * compile time.  Part of bikegen's C sources (csrc/), plain C99.
 */
#ifndef BG_STATUS_H
#define BG_STATUS_H

#define BG_STATUS_OK 0
#define BG_STATUS_NULL 1          /* a required pointer is NULL */
#define BG_STATUS_SIZE 2          /* a count or dimension is not allowed */
#define BG_STATUS_NONFINITE 3     /* an input is NaN or infinite */
#define BG_STATUS_DOMAIN 4        /* input outside the domain, or a non-finite result */
#define BG_STATUS_INDEX 5         /* an index is out of range */
#define BG_STATUS_SINGULAR 6      /* a linear system is singular to working precision */
#define BG_STATUS_CONVERGENCE 7   /* an iteration did not converge */
#define BG_STATUS_ARGUMENT 8      /* bad method, tolerance, step or time grid */
#define BG_STATUS_MAX_STEPS 9     /* an integrator needed more than the allowed steps */
#define BG_STATUS_STEP_SIZE 10    /* the step size fell below the resolution of t */

/* Compile-time check that a public error code has the value of a status:
   BG_STATUS_SAME(BG_ERR_NULL, BG_STATUS_NULL); at file scope. */
#define BG_STATUS_SAME(code, status) \
    typedef char bg_status_check_##code[((code) == (status)) ? 1 : -1]

#endif /* BG_STATUS_H */
