/* Bytes -> a hostile call sequence: the fuzz targets' shared decoder.
 *
 * A target reads an operation (one byte) and its arguments from the input: each double is a
 * hostile value from a table (NaN, infinities, huge, denormal, zero, negative) or a plausible
 * value with a perturbation, as the next byte says; so both libFuzzer's mutations and a plain
 * random stream reach every branch of the solvers' checks. */
#ifndef FUZZ_INPUT_H
#define FUZZ_INPUT_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

typedef struct {
    const uint8_t *data;
    size_t size, at;
} fuzz_input;

static uint8_t fuzz_byte(fuzz_input *in)
{
    return in->at < in->size ? in->data[in->at++] : 0;
}

static int fuzz_more(const fuzz_input *in)
{
    return in->at < in->size;
}

/* A double near `plausible`, or a hostile one. */
static double fuzz_double(fuzz_input *in, double plausible)
{
    static const double hostile[] = {0.0, -0.0, 1e-310, -1e-310, 1e300, -1e300, 1e15, -1e15,
                                     1e6, -1e6, -1.0, 1.0, 100.0, -100.0};
    const uint8_t b = fuzz_byte(in);
    if (b < 16) {
        switch (b) {
        case 0: return NAN;
        case 1: return INFINITY;
        case 2: return -INFINITY;
        default: return hostile[(b - 3) % (sizeof(hostile) / sizeof(hostile[0]))];
        }
    }
    if (b < 32) {   /* raw bits */
        double v;
        uint8_t raw[8];
        int i;
        for (i = 0; i < 8; ++i) raw[i] = fuzz_byte(in);
        memcpy(&v, raw, sizeof(v));
        return v;
    }
    return plausible * (1.0 + ((double)b - 144.0) / 256.0);   /* within about +-45% */
}

static void fuzz_doubles(fuzz_input *in, double *v, const double *plausible, int n)
{
    int i;
    for (i = 0; i < n; ++i) v[i] = fuzz_double(in, plausible[i]);
}

static int fuzz_all_finite(const double *v, int n)
{
    int i;
    for (i = 0; i < n; ++i) {
        if (!isfinite(v[i])) return 0;
    }
    return 1;
}

#endif
