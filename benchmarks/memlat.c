/* Memory latency of this machine, for reading the EDMD scaling figures (benchmarks/README.md).
 *
 *   gcc -O2 -o /tmp/memlat benchmarks/memlat.c && for m in 1 4 16 64 256; do /tmp/memlat $m; done
 *
 * For an array of MB mebibytes (one 64-byte line per element, on transparent huge pages like
 * the EDMD's arrays): the time of a dependent random load (a pointer chase through a random
 * cycle: nothing overlaps) and of an independent random load (the core keeps many in flight).
 */
#define _DEFAULT_SOURCE
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/mman.h>
#include <time.h>

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static uint64_t rng = 88172645463325252ull;
static uint64_t next_random(void) { /* xorshift64 */
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return rng;
}

int main(int argc, char **argv) {
    if (argc != 2 || atoi(argv[1]) < 1) {
        fprintf(stderr, "usage: memlat MB\n");
        return 2;
    }
    size_t n = (size_t)atoi(argv[1]) * 1024 * 1024 / 64, bytes = n * 64;
    size_t *a = aligned_alloc((size_t)2 << 20, bytes), *perm = malloc(n * sizeof *perm);
    if (!a || !perm) {
        fprintf(stderr, "out of memory\n");
        return 1;
    }
    madvise(a, bytes, MADV_HUGEPAGE);
    for (size_t i = 0; i < n; i++) perm[i] = i;
    for (size_t i = n - 1; i > 0; i--) { /* Fisher-Yates */
        size_t j = next_random() % (i + 1), t = perm[i];
        perm[i] = perm[j];
        perm[j] = t;
    }
    for (size_t i = 0; i < n; i++) {
        a[perm[i] * 8] = perm[(i + 1) % n]; /* one random cycle through all lines */
        a[perm[i] * 8 + 1] = 1;
    }
    const size_t steps = 20000000;
    size_t k = perm[0];
    double t0 = now();
    for (size_t s = 0; s < steps; s++) k = a[k * 8];
    double dep = (now() - t0) / steps;
    size_t sum = 0;
    t0 = now();
    for (size_t s = 0; s < steps; s++) sum += a[perm[s % n] * 8 + 1];
    double ind = (now() - t0) / steps;
    printf("%5s MiB: dependent load %6.1f ns, independent load %5.1f ns (check %zu %zu)\n",
           argv[1], dep * 1e9, ind * 1e9, k % 2, sum % 2);
    free(a);
    free(perm);
    return 0;
}
