/* Shared by the C test programs: counting checks and printing "N passed, N failed". */
#ifndef BIKEGEN_TEST_CHECK_H
#define BIKEGEN_TEST_CHECK_H

#include <stdio.h>

static int passed = 0, failed = 0;

static void check(int ok, const char *what, double got, double want)
{
    if (ok) {
        ++passed;
    } else {
        ++failed;
        printf("FAIL %s: got %.17g want %.17g\n", what, got, want);
    }
}

#endif /* BIKEGEN_TEST_CHECK_H */
