/* printf-style formatting into a buffer, without a heap and without a hosted C library.
 *
 * Why not newlib's printf: its floating-point conversions (_dtoa_r) take their big numbers from
 * malloc and its stdio buffers too, so it needs _sbrk, a heap. Here a double is converted
 * exactly: x = m 2^e is the integer m 2^e (e >= 0) or m 5^-e / 10^-e (e < 0), written in base
 * 10^9 limbs on the stack (the longest, the smallest subnormal, has 767 digits), then rounded to
 * nearest with ties to even at the requested place: the digits of glibc's printf, so the bare-
 * metal example prints what the hosted one prints for the same numbers. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "board.h"

#define LIMBS 90                 /* base 10^9: 810 digits */
#define MAX_PRECISION 400        /* longer requests are cut to this */
#define BODY (LIMBS * 9 + MAX_PRECISION + 16)

typedef struct {
    char *out;
    size_t size, len;            /* len counts what did not fit too (snprintf's return) */
} sink;

static void put(sink *s, char c)
{
    if (s->len + 1 < s->size) s->out[s->len] = c;
    s->len++;
}

static void put_n(sink *s, const char *text, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i) put(s, text[i]);
}

static void pad(sink *s, char c, long n)
{
    for (; n > 0; --n) put(s, c);
}

/* limb[0..*used) times m (m < 2^31), little-endian base 10^9. */
static void multiply(uint32_t *limb, int *used, uint32_t m)
{
    uint64_t carry = 0;
    int i;
    for (i = 0; i < *used; ++i) {
        const uint64_t v = (uint64_t)limb[i] * m + carry;
        limb[i] = (uint32_t)(v % 1000000000u);
        carry = v / 1000000000u;
    }
    while (carry && *used < LIMBS) {
        limb[(*used)++] = (uint32_t)(carry % 1000000000u);
        carry /= 1000000000u;
    }
}

/* The exact decimal digits of a finite x > 0: x = 0.d[0]d[1]...d[n-1] 10^point; returns n. */
static int exact_digits(double x, char *d, int *point)
{
    static const uint32_t pow5[14] = {1u, 5u, 25u, 125u, 625u, 3125u, 15625u, 78125u, 390625u,
                                      1953125u, 9765625u, 48828125u, 244140625u, 1220703125u};
    uint32_t limb[LIMBS];
    int e, used = 0, scale = 0, i, j, n = 0;
    uint64_t m = (uint64_t)ldexp(frexp(x, &e), 53);   /* x = m 2^(e - 53), exactly */
    e -= 53;
    while (m != 0 && (m & 1u) == 0) {                   /* fewer limbs to multiply */
        m >>= 1;
        ++e;
    }
    while (m) {
        limb[used++] = (uint32_t)(m % 1000000000u);
        m /= 1000000000u;
    }
    for (; e > 0; e -= e > 28 ? 28 : e) multiply(limb, &used, (uint32_t)1 << (e > 28 ? 28 : e));
    for (scale = -e; e < 0; e += -e > 13 ? 13 : -e) multiply(limb, &used, pow5[-e > 13 ? 13 : -e]);
    for (i = used - 1; i >= 0; --i) {
        char nine[9];
        uint32_t v = limb[i];
        for (j = 8; j >= 0; --j) {
            nine[j] = (char)('0' + v % 10u);
            v /= 10u;
        }
        for (j = 0; j < 9; ++j) {
            if (n == 0 && nine[j] == '0') continue;     /* no leading zeros */
            d[n++] = nine[j];
        }
    }
    *point = n - scale;
    return n;
}

/* d[0..n) rounded to its first k digits (k may be 0 or less), to nearest, ties to even; returns
 * the digits kept (trailing zeros may be left off: a digit past n reads as 0). */
static int round_digits(char *d, int n, int k, int *point)
{
    int i, up;
    if (k >= n) return n;
    if (k < 0) return 0;
    up = d[k] > '5';
    if (d[k] == '5') {
        up = k > 0 && (d[k - 1] - '0') % 2 == 1;        /* a tie: to the even digit */
        for (i = k + 1; i < n && !up; ++i) up = d[i] != '0';
    }
    if (!up) return k;
    for (i = k - 1; i >= 0 && d[i] == '9'; --i) {
    }
    if (i < 0) {                                        /* 99..9 -> 100..0 */
        d[0] = '1';
        ++*point;
        return 1;
    }
    d[i]++;
    return i + 1;
}

#define DIGIT(i) ((i) >= 0 && (i) < n ? d[i] : '0')

/* [-]ddd.ddd with prec decimals; returns its length in body. */
static int fixed(char *body, const char *d, int n, int point, int prec, int alt)
{
    int len = 0, i;
    if (point <= 0) body[len++] = '0';
    for (i = 0; i < point; ++i) body[len++] = DIGIT(i);
    if (prec > 0 || alt) body[len++] = '.';
    for (i = point; i < point + prec; ++i) body[len++] = DIGIT(i);
    return len;
}

/* d.ddde+XX with prec decimals. */
static int exponential(char *body, const char *d, int n, int point, int prec, int alt, char e)
{
    int len = 0, i, x = n ? point - 1 : 0;
    char digits[8];
    body[len++] = DIGIT(0);
    if (prec > 0 || alt) body[len++] = '.';
    for (i = 1; i <= prec; ++i) body[len++] = DIGIT(i);
    body[len++] = e;
    body[len++] = x < 0 ? '-' : '+';
    x = x < 0 ? -x : x;
    for (i = 0; x > 0 || i < 2; x /= 10) digits[i++] = (char)('0' + x % 10);
    while (i > 0) body[len++] = digits[--i];
    return len;
}

/* One floating-point conversion (f F e E g G) of x into body; returns its length. */
static int convert_double(char *body, double x, char conv, int prec, int alt)
{
    char d[LIMBS * 9];
    int n = 0, point = 1, len, i;
    const int upper = conv == 'F' || conv == 'E' || conv == 'G';
    if (isnan(x) || isinf(x)) {
        memcpy(body, isnan(x) ? (upper ? "NAN" : "nan") : (upper ? "INF" : "inf"), 3);
        return 3;
    }
    if (prec < 0) prec = 6;
    if (prec > MAX_PRECISION) prec = MAX_PRECISION;
    if (x != 0.0) n = exact_digits(fabs(x), d, &point);
    if (conv == 'f' || conv == 'F') {
        n = round_digits(d, n, point + prec, &point);
        return fixed(body, d, n, point, prec, alt);
    }
    if (conv == 'e' || conv == 'E') {
        n = round_digits(d, n, prec + 1, &point);
        return exponential(body, d, n, point, prec, alt, upper ? 'E' : 'e');
    }
    /* g: P significant digits; fixed when the exponent X is in [-4, P), else exponential */
    if (prec == 0) prec = 1;
    n = round_digits(d, n, prec, &point);
    i = n ? point - 1 : 0;
    if (i >= -4 && i < prec) len = fixed(body, d, n, point, prec - 1 - i, alt);
    else len = exponential(body, d, n, point, prec - 1, alt, upper ? 'E' : 'e');
    if (!alt && memchr(body, '.', (size_t)len)) {       /* no trailing zeros, nor a bare point */
        char *e = memchr(body, upper ? 'E' : 'e', (size_t)len);
        const int mantissa = e ? (int)(e - body) : len;
        int end = mantissa;
        while (body[end - 1] == '0') --end;
        if (body[end - 1] == '.') --end;
        memmove(body + end, body + mantissa, (size_t)(len - mantissa));
        len -= mantissa - end;
    }
    return len;
}

static int convert_integer(char *body, unsigned long long v)
{
    char digits[24];
    int i = 0, len = 0;
    do {
        digits[i++] = (char)('0' + v % 10u);
        v /= 10u;
    } while (v);
    while (i > 0) body[len++] = digits[--i];
    return len;
}

int board_vformat(char *buf, size_t size, const char *format, va_list ap)
{
    sink s;
    const char *p = format;
    s.out = buf;
    s.size = size;
    s.len = 0;
    while (*p) {
        char body[BODY], sign = 0, conv;
        const char *text = body;
        int left = 0, zero = 0, plus = 0, space = 0, alt = 0, width = 0, prec = -1, lng = 0;
        long len = 0;
        if (*p != '%') {
            put(&s, *p++);
            continue;
        }
        for (++p;; ++p) {
            if (*p == '-') left = 1;
            else if (*p == '0') zero = 1;
            else if (*p == '+') plus = 1;
            else if (*p == ' ') space = 1;
            else if (*p == '#') alt = 1;
            else break;
        }
        if (*p == '*') {
            width = va_arg(ap, int);
            if (width < 0) {
                left = 1;
                width = -width;
            }
            ++p;
        }
        for (; *p >= '0' && *p <= '9'; ++p) width = 10 * width + (*p - '0');
        if (*p == '.') {
            ++p;
            prec = 0;
            if (*p == '*') {
                prec = va_arg(ap, int);
                ++p;
            }
            for (; *p >= '0' && *p <= '9'; ++p) prec = 10 * prec + (*p - '0');
        }
        for (; *p == 'h' || *p == 'l' || *p == 'z'; ++p) lng += *p == 'l' ? 1 : *p == 'z' ? 3 : 0;
        conv = *p ? *p++ : '\0';
        switch (conv) {
        case 'd':
        case 'i': {
            const long long v = lng >= 3 ? (long long)va_arg(ap, size_t) : lng == 2 ? va_arg(ap, long long)
                                : lng == 1 ? va_arg(ap, long) : va_arg(ap, int);
            sign = v < 0 ? '-' : plus ? '+' : space ? ' ' : 0;
            len = convert_integer(body, v < 0 ? 0ull - (unsigned long long)v : (unsigned long long)v);
            break;
        }
        case 'u':
            len = convert_integer(body, lng >= 3 ? va_arg(ap, size_t) : lng == 2 ? va_arg(ap, unsigned long long)
                                  : lng == 1 ? va_arg(ap, unsigned long) : va_arg(ap, unsigned));
            break;
        case 'c':
            body[0] = (char)va_arg(ap, int);
            len = 1;
            break;
        case 's':
            text = va_arg(ap, const char *);
            if (!text) text = "(null)";
            while (text[len] && (prec < 0 || len < prec)) ++len;
            break;
        case 'f':
        case 'F':
        case 'e':
        case 'E':
        case 'g':
        case 'G': {
            const double v = va_arg(ap, double);
            sign = signbit(v) ? '-' : plus ? '+' : space ? ' ' : 0;   /* glibc's -nan too */
            len = convert_double(body, v, conv, prec, alt);
            zero = zero && isfinite(v);
            break;
        }
        case '%':
            body[0] = '%';
            len = 1;
            break;
        default:                                        /* not ours: as it stands */
            put(&s, '%');
            if (conv) put(&s, conv);
            continue;
        }
        width -= (int)len + (sign != 0);
        if (!left && !zero) pad(&s, ' ', width);
        if (sign) put(&s, sign);
        if (!left && zero) pad(&s, '0', width);
        put_n(&s, text, (size_t)len);
        if (left) pad(&s, ' ', width);
    }
    if (size) buf[s.len < size ? s.len : size - 1] = '\0';
    return (int)s.len;
}

int board_format(char *buf, size_t size, const char *format, ...)
{
    va_list ap;
    int n;
    va_start(ap, format);
    n = board_vformat(buf, size, format, ap);
    va_end(ap);
    return n;
}
