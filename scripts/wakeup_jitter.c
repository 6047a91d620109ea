/* How late a thread that sleeps 1 ms wakes up on this machine: the floor under any
 * latency figure of the live graph (every hop is a thread woken by the kernel).
 *   gcc -O2 -o /tmp/wakeup_jitter scripts/wakeup_jitter.c && /tmp/wakeup_jitter 10
 * prints p50, p99, p99.9 and max of the lateness over 10 s of 1 ms sleeps.  No ROS, no
 * Python: what the machine (here, a VM whose idle vCPUs the host must wake) allows. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int ascending(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv) {
    double seconds = argc > 1 ? atof(argv[1]) : 10.0;
    int n = (int)(seconds * 1000.0);
    if (n < 100) {
        fprintf(stderr, "wakeup_jitter: need at least 0.1 s\n");
        return 2;
    }
    double *late_ms = malloc((size_t)n * sizeof *late_ms);
    if (!late_ms) return 1;
    const struct timespec one_ms = {0, 1000000};
    int over2 = 0;
    for (int i = 0; i < n; i++) {
        double t0 = now_s();
        nanosleep(&one_ms, NULL);
        late_ms[i] = (now_s() - t0 - 1e-3) * 1e3;
        over2 += late_ms[i] > 2.0;
    }
    qsort(late_ms, (size_t)n, sizeof *late_ms, ascending);
    printf("%d sleeps of 1 ms: late by p50 %.3f, p99 %.3f, p99.9 %.3f, max %.3f ms; "
           "%d (%.1f %%) more than 2 ms late\n", n, late_ms[n / 2], late_ms[n * 99 / 100],
           late_ms[n * 999 / 1000], late_ms[n - 1], over2, 100.0 * over2 / n);
    free(late_ms);
    return 0;
}
