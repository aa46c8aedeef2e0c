/* The whipple analysis from C: the benchmark bicycle's eigenvalues at 0-10
 * m/s, its weave and capsize speeds and its self-stable range, then a
 * parameter file of the user's (or the error that says what is wrong with
 * it). Build the library and this program with
 *
 *     cargo build --release -p whipple-capi
 *     cc -std=c99 -Wall -Wextra -Icapi/include examples/c/analysis.c \
 *         target/release/libwhipple_capi.a -lpthread -ldl -lm -o analysis
 *
 * and run ./analysis [FILE]. It exits 1 when a call fails. */
#include <math.h>
#include <stdio.h>

#include "whipple_analysis.h"

#define SPEEDS 11

/* Prints this thread's last error after a failed call and returns 1. */
static int failed(const char *what, int status)
{
    char message[512];
    whipple_bike_last_error(message, sizeof message);
    fprintf(stderr, "%s: %s: %s\n", what, whipple_bike_status_name(status), message);
    return 1;
}

static int report(const whipple_bike *bike)
{
    double speeds[SPEEDS], re[6 * SPEEDS], im[6 * SPEEDS], v_w, v_c;
    whipple_speed_range ranges[4];
    size_t n, count, i, j;
    int status;
    for (i = 0; i < SPEEDS; i++) {
        speeds[i] = (double)i;
    }
    if ((status = whipple_bike_model(bike, NULL, &n, NULL)) != WHIPPLE_BIKE_OK) {
        return failed("model", status);
    }
    status = whipple_bike_eigenvalues(bike, speeds, SPEEDS, re, im, 6 * SPEEDS);
    if (status != WHIPPLE_BIKE_OK) {
        return failed("eigenvalues", status);
    }
    printf("  v [m/s]  eigenvalues [1/s]\n");
    for (i = 0; i < SPEEDS; i++) {
        printf("%9.3f", speeds[i]);
        for (j = 0; j < 2 * n; j++) {
            printf("  %+10.6f%+10.6fi", re[2 * n * i + j], im[2 * n * i + j]);
        }
        printf("\n");
    }
    status = whipple_bike_weave_speed(bike, &v_w);
    if (status == WHIPPLE_BIKE_OK) {
        printf("weave speed    %.12f m/s\n", v_w);
    } else if (status != WHIPPLE_BIKE_ERROR_UNSUPPORTED) {
        return failed("weave speed", status);
    }
    status = whipple_bike_capsize_speed(bike, &v_c);
    if (status == WHIPPLE_BIKE_OK) {
        printf("capsize speed  %.12f m/s\n", v_c);
    } else if (status != WHIPPLE_BIKE_ERROR_UNSUPPORTED) {
        return failed("capsize speed", status);
    }
    status = whipple_bike_stable_speeds(bike, INFINITY, ranges, 4, &count);
    if (status != WHIPPLE_BIKE_OK) {
        return failed("stable speeds", status);
    }
    for (i = 0; i < count; i++) {
        if (ranges[i].bounded) {
            printf("self-stable    %.12f < v < %.12f m/s\n", ranges[i].low, ranges[i].high);
        } else {
            printf("self-stable    v > %.12f m/s\n", ranges[i].low);
        }
    }
    if (count == 0) {
        printf("self-stable    at no speed\n");
    }
    return 0;
}

int main(int argc, char **argv)
{
    whipple_bike *bike = NULL;
    char message[512];
    int status, bad;
    printf("whipple %s\n", whipple_bike_version());
    if ((status = whipple_bike_benchmark(&bike)) != WHIPPLE_BIKE_OK) {
        return failed("benchmark", status);
    }
    printf("benchmark\n");
    bad = report(bike);
    whipple_bike_free(bike);
    if (bad || argc < 2) {
        return bad;
    }
    status = whipple_bike_read(argv[1], 0, &bike, message, sizeof message);
    if (status != WHIPPLE_BIKE_OK) {
        fprintf(stderr, "%s\n", message);
        return 1;
    }
    printf("\n%s\n", argv[1]);
    bad = report(bike);
    whipple_bike_free(bike);
    return bad;
}
