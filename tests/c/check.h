/* Assertions of the C runtime's unit tests (tests/c/test_*.c): each failed check prints where
 * and what, and counts; check_report() prints the tally and gives main's exit status.
 *
 *   CHECK(cond)                      cond must hold
 *   CHECK_INT(got, want)             integers equal
 *   CHECK_NEAR(got, want, tol)       |got - want| <= tol * max(1, |want|)  (NaN fails)
 *   CHECK_ARRAY_NEAR(n, got, want, tol, what)   CHECK_NEAR entrywise; prints the worst entry
 */
#ifndef CHECK_H
#define CHECK_H

#include <math.h>
#include <stdio.h>

static int check_failed_ = 0;
static int check_total_ = 0;

static inline int check_true_(int ok, const char *what, const char *file, int line)
{
    ++check_total_;
    if (!ok) {
        ++check_failed_;
        printf("%s:%d: FAILED: %s\n", file, line, what);
    }
    return ok;
}

static inline int check_int_(long got, long want, const char *what, const char *file, int line)
{
    ++check_total_;
    if (got != want) {
        ++check_failed_;
        printf("%s:%d: FAILED: %s: got %ld, want %ld\n", file, line, what, got, want);
        return 0;
    }
    return 1;
}

static inline double check_scaled_error_(double got, double want)
{
    const double scale = fabs(want) > 1.0 ? fabs(want) : 1.0;
    const double err = fabs(got - want) / scale;
    return err == err ? err : HUGE_VAL; /* NaN counts as the largest error */
}

static inline int check_near_(double got, double want, double tol, const char *what,
                              const char *file, int line)
{
    const double err = check_scaled_error_(got, want);
    ++check_total_;
    if (!(err <= tol)) {
        ++check_failed_;
        printf("%s:%d: FAILED: %s: got %.17g, want %.17g (error %.3g > %.3g)\n", file, line,
               what, got, want, err, tol);
        return 0;
    }
    return 1;
}

static inline int check_array_near_(int n, const double *got, const double *want, double tol,
                                    const char *what, const char *file, int line)
{
    double worst = 0.0;
    int i, at = 0;
    for (i = 0; i < n; ++i) {
        const double err = check_scaled_error_(got[i], want[i]);
        if (!(err <= worst)) {
            worst = err;
            at = i;
        }
    }
    ++check_total_;
    if (!(worst <= tol)) {
        ++check_failed_;
        printf("%s:%d: FAILED: %s: entry %d of %d: got %.17g, want %.17g (error %.3g > %.3g)\n",
               file, line, what, at, n, got[at], want[at], worst, tol);
        return 0;
    }
    return 1;
}

/* The tally; 0 when every check passed (main's exit status). */
static inline int check_report(const char *name)
{
    printf("%s: %d checks, %d failed\n", name, check_total_, check_failed_);
    return check_failed_ != 0;
}

#define CHECK(cond) check_true_((cond) != 0, #cond, __FILE__, __LINE__)
#define CHECK_INT(got, want) check_int_((long)(got), (long)(want), #got " == " #want, __FILE__, \
                                        __LINE__)
#define CHECK_NEAR(got, want, tol) check_near_((got), (want), (tol), #got " ~ " #want, __FILE__, \
                                               __LINE__)
#define CHECK_ARRAY_NEAR(n, got, want, tol, what) \
    check_array_near_((n), (got), (want), (tol), (what), __FILE__, __LINE__)

#endif
