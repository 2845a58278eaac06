/* A deterministic stand-in for libFuzzer (gcc, no clang needed): feeds a target RUNS inputs of
 * pseudo-random bytes (splitmix64 from SEED), each up to 4 KiB.
 *
 * Usage: driver [runs] [seed] [part/parts]
 *            the random inputs (FUZZ_DUMP=file: each input is written there before it runs, so
 *            after an abort the file holds the finding); with part/parts (e.g. 1/2) only the
 *            inputs r with r % parts == part: processes side by side share one stream
 *        driver FILE...   runs the target on each file (a crash input, as libFuzzer's) */
#include <ctype.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static uint64_t next(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static int run_files(int argc, char **argv)
{
    static uint8_t buffer[1 << 20];
    int a;
    for (a = 1; a < argc; ++a) {
        FILE *f = fopen(argv[a], "rb");
        size_t size;
        if (!f) {
            perror(argv[a]);
            return 2;
        }
        size = fread(buffer, 1, sizeof(buffer), f);
        fclose(f);
        LLVMFuzzerTestOneInput(buffer, size);
    }
    printf("%d inputs\n", argc - 1);
    return 0;
}

int main(int argc, char **argv)
{
    static uint8_t buffer[4096];
    const char *dump = getenv("FUZZ_DUMP");
    long runs, r, done = 0, part = 0, parts = 1;
    uint64_t state;
    if (argc > 1 && !isdigit((unsigned char)argv[1][0])) return run_files(argc, argv);
    runs = argc > 1 ? atol(argv[1]) : 2000;
    state = argc > 2 ? strtoull(argv[2], NULL, 10) : 1;
    if (argc > 3 && (sscanf(argv[3], "%ld/%ld", &part, &parts) != 2 || parts < 1 || part < 0 || part >= parts)) {
        fprintf(stderr, "part/parts: %s\n", argv[3]);
        return 2;
    }
    for (r = 0; r < runs; ++r) {
        const size_t size = (size_t)(next(&state) % sizeof(buffer));
        size_t i;
        for (i = 0; i < size; ++i) buffer[i] = (uint8_t)next(&state);
        if (r % parts != part) continue;
        if (dump && *dump) {
            FILE *f = fopen(dump, "wb");
            if (f) {
                fwrite(buffer, 1, size, f);
                fclose(f);
            }
        }
        LLVMFuzzerTestOneInput(buffer, size);
        ++done;
    }
    printf("%ld inputs\n", done);
    return 0;
}
