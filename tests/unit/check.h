/* check.h: the tiny assertion kit of the C tests. Each test program counts
 * its checks, prints every failure with its file and line, ends with
 * "NAME: N passed, N failed" and exits 1 if anything failed (77: skipped). */
#ifndef EMOLIP_CHECK_H
#define EMOLIP_CHECK_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int check_passed_;
static int check_failed_;

#define CHECK(cond)                                                           \
    do {                                                                      \
        if (cond) {                                                           \
            check_passed_++;                                                  \
        } else {                                                              \
            check_failed_++;                                                  \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__,  \
                    #cond);                                                   \
        }                                                                     \
    } while (0)

#define CHECK_MSG(cond, ...)                                                  \
    do {                                                                      \
        if (cond) {                                                           \
            check_passed_++;                                                  \
        } else {                                                              \
            check_failed_++;                                                  \
            fprintf(stderr, "%s:%d: check failed: %s: ", __FILE__, __LINE__,  \
                    #cond);                                                   \
            fprintf(stderr, __VA_ARGS__);                                     \
            fputc('\n', stderr);                                              \
        }                                                                     \
    } while (0)

#define CHECK_NEAR(a, b, tol)                                                 \
    do {                                                                      \
        double check_a_ = (a), check_b_ = (b);                                \
        CHECK_MSG(fabs(check_a_ - check_b_) <= (tol), "%.9g vs %.9g",         \
                  check_a_, check_b_);                                        \
    } while (0)

#define CHECK_STATUS(expr, want)                                              \
    do {                                                                      \
        int check_rc_ = (expr);                                               \
        CHECK_MSG(check_rc_ == (want), "status %d, want %d", check_rc_,       \
                  (int)(want));                                               \
    } while (0)

/* The substring needle must occur in haystack. */
#define CHECK_CONTAINS(haystack, needle)                                      \
    do {                                                                      \
        const char *check_h_ = (haystack);                                    \
        CHECK_MSG(check_h_ && strstr(check_h_, (needle)) != NULL,             \
                  "\"%s\" lacks \"%s\"", check_h_ ? check_h_ : "(null)",      \
                  (needle));                                                  \
    } while (0)

static inline int check_report(const char *name)
{
    printf("%s: %d passed, %d failed\n", name, check_passed_, check_failed_);
    return check_failed_ ? 1 : 0;
}

#endif
