/* board/board_format.c, the bare-metal example's printf-style formatting, against the host C
 * library's snprintf (glibc: exact conversions, ties to even): the same text for doubles of every
 * kind (random bit patterns: subnormals, huge, NaN, infinities; values near the example's
 * figures; halfway cases) in the formats main.c uses and more, and for its integers and strings;
 * and snprintf's contract at a short buffer. */
#include <stdint.h>
#include <string.h>

#include "board/board_format.c"
#include "check.h"

static uint64_t state = 88172645463325252ULL;

static uint64_t next(void)
{
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return state;
}

static int same(const char *format, double x)
{
    char want[1200], got[1200];
    snprintf(want, sizeof(want), format, x);
    board_format(got, sizeof(got), format, x);
    if (strcmp(want, got) != 0) {
        printf("%s of %a: libc [%s], board [%s]\n", format, x, want, got);
        return 0;
    }
    return 1;
}

int main(void)
{
    static const char *const formats[] = {"%.17g", "%g", "%.6g", "%14.6f", "%10.4f", "%.6f",
                                          "%e", "%.3e", "%-12.3f|", "%+.0f", "%.0f", "%.1f",
                                          "%020.5f", "%G", "%.10g", "%f", "%.25e", "% .2E"};
    static const double special[] = {0.0, -0.0, 0.5, 1.5, 2.5, -2.5, 0.125, 0.375, 9.9999995,
                                     999999.5, 1e-5, 0.0001, 123456.0, 1234567.0, 5e-324,
                                     2.2250738585072014e-308, 1.7976931348623157e308, 1e22,
                                     43.333333333333336, 0.1, 0.2, 0.3};
    const int nf = (int)(sizeof(formats) / sizeof(*formats));
    int i, f, ok = 1;
    char buf[8], wide[128];
    for (i = 0; i < 20000; ++i) {
        const uint64_t bits = next();
        double x;
        if (i % 3 == 0) memcpy(&x, &bits, sizeof(x));   /* any double: NaNs, subnormals, huge */
        else if (i % 3 == 1) x = (double)(next() % 2000001) / 1000.0 - 1000.0;   /* figures */
        else x = ldexp((double)(bits >> 11), (int)(next() % 80) - 100);
        for (f = 0; f < nf; ++f) {
            if (fabs(x) > 1e30 && strchr(formats[f], 'f')) continue;   /* long, and no harder */
            ok &= same(formats[f], x);
        }
    }
    for (i = 0; i < (int)(sizeof(special) / sizeof(*special)); ++i)
        for (f = 0; f < nf; ++f) ok &= same(formats[f], special[i]) & same(formats[f], -special[i]);
    ok &= same("%f", NAN) & same("%g", -NAN) & same("%8.3f", INFINITY) & same("%e", -INFINITY);
    CHECK(ok);
    board_format(wide, sizeof(wide), "%-20s|%10s|%.3s|%-12.12s|%d|%5d|%-5d|%llu|%u|%%|%c|%zu",
                 "estimator R1", "p99", "abcdef", "R1234567890123", -42, 7, 7,
                 18446744073709551615ULL, 3u, 'x', (size_t)12);
    CHECK(strcmp(wide, "estimator R1        |       p99|abc|R12345678901|-42|    7|7    |"
                       "18446744073709551615|3|%|x|12") == 0);
    CHECK_INT(board_format(buf, sizeof(buf), "%s and %d", "longer", 12345), 16);
    CHECK(strcmp(buf, "longer ") == 0);   /* cut, NUL-terminated, the full length returned */
    CHECK_INT(board_format(buf, 0, "%d", 5), 1);
    return check_report("board_format");
}
