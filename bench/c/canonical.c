/* Times whipple_canonical and whipple_canonical_many against the careful
 * hand-written Appendix A (careful.c), each in its own translation unit,
 * all compiled -O2, in interleaved rounds: prints the median time of the
 * anchor and the median ratios. Run by benches/perf.rs, which writes the
 * bicycles (26 doubles each, whipple_parameters' order) to the file named
 * by the first argument. */

#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "whipple.h"

void careful_canonical(const whipple_parameters *p, double m[4], double c1[4], double k0[4],
                       double k2[4]);

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e9 + t.tv_nsec;
}

static volatile double sink;
static double (*out)[4][4];
static whipple_parameter_lanes *lanes;
static double (*lane_out)[4][4][WHIPPLE_LANES];

static void run_careful(const whipple_parameters *p, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        careful_canonical(&p[i], out[i][0], out[i][1], out[i][2], out[i][3]);
    }
}

static void run_generated(const whipple_parameters *p, size_t n)
{
    size_t i;
    for (i = 0; i < n; i++) {
        whipple_canonical(&p[i], out[i][0], out[i][1], out[i][2], out[i][3]);
    }
}

static void run_many(const whipple_parameters *p, size_t n)
{
    whipple_canonical_many(n, p, out);
}

/* The chunks were gathered once, as a study that keeps them would. */
static void run_chunks(const whipple_parameters *p, size_t n)
{
    (void)p;
    whipple_canonical_chunks(n / WHIPPLE_LANES, lanes, lane_out);
    out[n - 1][0][3] = lane_out[n / WHIPPLE_LANES - 1][0][3][WHIPPLE_LANES - 1];
}

/* Nanoseconds per bicycle of `f` over the pool, repeated for 5 ms. */
static double time_per(void (*f)(const whipple_parameters *, size_t), const whipple_parameters *p,
                       size_t n)
{
    double start = now(), t;
    size_t done = 0;
    do {
        f(p, n);
        sink += out[n - 1][0][3];
        done += n;
        t = now();
    } while (t - start < 5e6);
    return (t - start) / done;
}

static int by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    enum { ROUNDS = 41 };
    double anchor[ROUNDS], scalar[ROUNDS], many[ROUNDS], chunks[ROUNDS], worst = 0.0;
    whipple_parameters *p;
    double (*check)[4][4];
    size_t n, i, k;
    FILE *f;
    if (argc != 2 || !(f = fopen(argv[1], "rb"))) {
        fprintf(stderr, "usage: canonical BICYCLES.bin\n");
        return 2;
    }
    fseek(f, 0, SEEK_END);
    n = (size_t)ftell(f) / sizeof *p;
    rewind(f);
    p = malloc(n * sizeof *p);
    out = malloc(n * sizeof *out);
    check = malloc(n * sizeof *check);
    lanes = malloc((n / WHIPPLE_LANES + 1) * sizeof *lanes);
    lane_out = malloc((n / WHIPPLE_LANES + 1) * sizeof *lane_out);
    if (n < WHIPPLE_LANES || n % WHIPPLE_LANES || !p || !out || !check || !lanes || !lane_out ||
        fread(p, sizeof *p, n, f) != n) {
        fprintf(stderr, "cannot read %s\n", argv[1]);
        return 2;
    }
    fclose(f);
    /* The batch must give exactly the scalar results. */
    run_generated(p, n);
    memcpy(check, out, n * sizeof *out);
    run_many(p, n);
    for (i = 0; i < n; i++) {
        for (k = 0; k < 16; k++) {
            if (((double *)out[i])[k] != ((double *)check[i])[k]) {
                fprintf(stderr, "whipple_canonical_many differs from whipple_canonical\n");
                return 1;
            }
        }
    }
    for (i = 0; i < n / WHIPPLE_LANES; i++) {
        whipple_gather(p + i * WHIPPLE_LANES, WHIPPLE_LANES, &lanes[i]);
    }
    whipple_canonical_chunks(n / WHIPPLE_LANES, lanes, lane_out);
    for (i = 0; i < n; i++) {
        for (k = 0; k < 16; k++) {
            if (lane_out[i / WHIPPLE_LANES][k / 4][k % 4][i % WHIPPLE_LANES] != ((double *)check[i])[k]) {
                fprintf(stderr, "whipple_canonical_chunks differs from whipple_canonical\n");
                return 1;
            }
        }
    }
    /* And agree with the anchor. */
    run_careful(p, n);
    for (i = 0; i < n; i++) {
        for (k = 0; k < 16; k++) {
            double a = ((double *)out[i])[k], b = ((double *)check[i])[k];
            double d = a == b ? 0.0 : (a > b ? a - b : b - a) / (a > 0 ? a : -a);
            worst = d > worst ? d : worst;
        }
    }
    for (i = 0; i < ROUNDS; i++) {
        anchor[i] = time_per(run_careful, p, n);
        scalar[i] = time_per(run_generated, p, n) / anchor[i];
        many[i] = time_per(run_many, p, n) / anchor[i];
        chunks[i] = time_per(run_chunks, p, n) / anchor[i];
    }
    qsort(chunks, ROUNDS, sizeof chunks[0], by_value);
    qsort(anchor, ROUNDS, sizeof anchor[0], by_value);
    qsort(scalar, ROUNDS, sizeof scalar[0], by_value);
    qsort(many, ROUNDS, sizeof many[0], by_value);
    printf("%.3f %.4f %.4f %.4f %.4f %.4f %.4f %.4f %.4f %.4f %.2e\n", anchor[ROUNDS / 2],
           scalar[ROUNDS / 2], scalar[ROUNDS / 4], scalar[3 * ROUNDS / 4], many[ROUNDS / 2],
           many[ROUNDS / 4], many[3 * ROUNDS / 4], chunks[ROUNDS / 2], chunks[ROUNDS / 4],
           chunks[3 * ROUNDS / 4], worst);
    return 0;
}
