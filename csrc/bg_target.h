/*
 * bg_target.h -- BG_TARGET_CLONES: a hot function compiled twice, for the AVX2 instruction set
 * and for the x86-64 baseline, the version chosen once at load time from the CPU (GCC's
 * target_clones attribute, resolved through glibc's ifunc; GCC manual, "Common Function
 * Attributes").  The two versions give bit-identical results: the kernels are compiled with
 * -ffp-contract=off (no fused multiply-add), so either encoding performs the same IEEE
 * operations in the same order.  Elsewhere (other compilers, architectures, C libraries), or
 * with -DBG_NO_TARGET_CLONES, the macro is empty and the function is compiled once.  Part of
 * bikegen's C sources (csrc/), plain C99 otherwise.
 */
#ifndef BG_TARGET_H
#define BG_TARGET_H

#include <stddef.h>
#include <math.h>     /* a C library header: defines __GLIBC__ with glibc */

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) \
    && defined(__GLIBC__) && (__GNUC__ >= 6) && !defined(BG_NO_TARGET_CLONES)
#define BG_TARGET_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define BG_TARGET_CLONES
#endif

#endif /* BG_TARGET_H */
