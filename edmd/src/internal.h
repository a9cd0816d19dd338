/* internal.h: types, the simulation record and small helpers shared by the parts of the
 * EDMD core (queue.c, flight.c, events.c, api.c); see edmd.h for the model and the
 * algorithm. Included once, by edmd.c. */
#ifndef EDMD_INTERNAL_H
#define EDMD_INTERNAL_H
#define _DEFAULT_SOURCE /* madvise */
#include "edmd.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#ifdef __linux__
#include <sys/mman.h>
#endif

#define EDMD_PI 3.14159265358979323846

enum { EV_NONE = 0, EV_PAIR, EV_WALLDISK, EV_BOUNCE };

/* Timer build only (-DEDMD_TIMERS; benchmarks/edmd_event_times.py compiles it, the package
 * never does): time stamps around each event, summed per kind of work. The pop is the queue's
 * (q_top, with its refills); each kind of event includes its predictions and their entry into
 * the queue. */
#ifdef EDMD_TIMERS
enum { TIM_POP = 0, TIM_PAIR, TIM_STALE, TIM_CROSS, TIM_WALL, TIM_OTHER, TIM_REFRAME,
       EDMD_NTIMERS };
#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#define EDMD_STAMP() ((double)__rdtsc())
#else
#include <time.h>
static inline double edmd_stamp_ns(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return 1e9 * (double)ts.tv_sec + (double)ts.tv_nsec;
}
#define EDMD_STAMP() edmd_stamp_ns()
#endif
#define EDMD_TIME(s, k, t0)                                                                       \
    do {                                                                                          \
        double now_ = EDMD_STAMP();                                                               \
        (s)->tim[k] += now_ - (t0);                                                               \
        (s)->ntim[k] += 1.0;                                                                      \
        (t0) = now_;                                                                              \
    } while (0)
#else
#define EDMD_TIME(s, k, t0) ((void)0)
#endif
/* cell-crossing directions */
enum { DIR_XM = 0, DIR_XP, DIR_YM, DIR_YP };

typedef struct {
    double t;
    int type;
    int partner;       /* disk index, wall-disk index (top walls offset by nw), or direction */
    uint64_t pcount;   /* partner's collision count at prediction (pairs only) */
} event_t;

/* The data a prediction reads of every neighbour, together: at N = 10^6 the arrays are far
 * larger than the caches and each neighbour visited costs one cache miss instead of seven. */
typedef struct {
    double x, y, vx, vy, tl; /* position and velocity at the disk's own time tl */
    double tcoll;            /* time of its last collision (TC model) */
    uint64_t count;          /* collisions so far: stale-event test */
    int cell, next;          /* its cell and the next disk in that cell's list */
} disk_t;
_Static_assert(sizeof(disk_t) == 64, "disk_t should fill one cache line");

/* What the event loop reads and writes of the disk it pops, together. */
typedef struct {
    double key;        /* min(ev.t, tcross): the queue key */
    double tcross;     /* time of the next cell crossing */
    event_t ev;        /* earliest predicted collision (pair or wall) */
    int dcross;        /* direction of the crossing */
    int prev;          /* previous disk in the cell list */
    int pad[4];        /* to a full cache line */
} sched_t;
_Static_assert(sizeof(sched_t) == 64, "sched_t should fill one cache line");

/* event queue (see below): entries (key, disk) in lists of 256-byte blocks */
/* QSLOTS entries per block; a rung has <= QFAN buckets of ~QPER entries; buckets of up to
 * QTHRESH go to Bottom; QAHEAD: how many pops ahead the disks' records are requested */
enum { QSLOTS = 21, QFAN = 1024, QPER = 8, QTHRESH = 48, QRUNGS = 8, QAHEAD = 5 };
typedef struct {
    double key[QSLOTS];
    int disk[QSLOTS];
    int next; /* next block of the list, -1 */
} qblock_t;
_Static_assert(sizeof(qblock_t) == 256, "qblock_t should fill four cache lines");
typedef struct {
    int head, tail, cnt, fill; /* first and last block, entries, entries in the last block */
} qlog_t;
typedef struct {
    double key;
    int disk;
} qent_t;
typedef struct {
    double start, w, rw; /* bucket j covers [start + j w, start + (j + 1) w); rw = 1 / w */
    int nbk, cur;    /* buckets; the one being consumed (spread further, or in Bottom) */
    qlog_t bk[QFAN];
} qrung_t;

struct edmd {
    int n;
    double L, H, r, g, tc;
    int walls;
    double t; /* current simulation time */
    /* Cells, positions and cell crossings live in a frame moving along x at velocity U
     * (edmd_set_frame): lab x = frame x + U (t - tf). Velocities are lab velocities. */
    double U, tf;
    double frame_dt;   /* the frame is chosen afresh at every multiple of frame_dt (0: U = 0) */
    double frame_next; /* the next such time */
    disk_t *d;         /* per disk: state, collision count, cell list (one cache line) */
    int *id;           /* the caller's index of each disk (disks are stored in cell order) */
    sched_t *q;        /* per disk: predicted events and queue key (one cache line) */
    /* event queue: ladder of (key, disk) entries */
    qblock_t *qpool;         /* blocks of all lists */
    int qpool_n, qpool_cap, qfree;
    qlog_t qtop, qinf;       /* Top (keys >= top_start), infinite keys */
    double top_start;
    qrung_t *rung;           /* QRUNGS rungs, nr in use */
    int nr;
    qent_t *bot;             /* Bottom: sorted; [bot_pos, bot_n) still to come */
    int bot_pos, bot_n, bot_cap;
    int bot_pf;              /* the disks of entries below bot_pf have been prefetched */
    int qoff;                /* keys are not entered (rebuild enters them all at once) */
    int qdrop;               /* drop left-behind entries whenever they are moved: only when
                              * the disks' records fit in L2 (n <= 16384: 2 MiB), else the
                              * check costs a cache miss each */
    int qdeep;               /* prefetch the next events' neighbourhoods (n > 16384: the
                              * records are not in L2) */
    int qrebuild;            /* too many left-behind infinite keys: enter all keys afresh */
    int qerr;                /* out of memory growing the queue */
    int check_order;         /* edmd_check_order */
    int64_t same_t;          /* events in a row at the current time */
    /* cells */
    int nx, ny;
    double cw, ch, ylo; /* cell width, height, y of the lower edge of row 0 */
    int *head;
    /* rough wall: nw disks per wall at x = (k + 1/2) sw, y = -+H/2 */
    int nw;
    double sw;
    edmd_stats_t st;
#ifdef EDMD_TIMERS
    double tim[EDMD_NTIMERS];  /* ticks spent per kind of work (benchmarks/edmd_event_times.py) */
    double ntim[EDMD_NTIMERS]; /* how many of each */
#endif
    /* per-bin accumulators across y (nbin = 0: off); see edmd_set_bins */
    int nbin;
    double *acc; /* nbin x EDMD_ACC_FIELDS */
};

#if defined(__GNUC__)
#define PREFETCH(p) __builtin_prefetch((p))
/* A function whose only effect is prefetches counts as pure to GCC, and a call of it whose
 * result is unused is deleted: such functions are inlined before that analysis runs. */
#define PREFETCHER static inline __attribute__((always_inline)) void
#else
#define PREFETCH(p) ((void)(p))
#define PREFETCHER static inline void
#endif

/* Per-disk arrays are read in event order, i.e. at random: at N = 10^6 they span hundreds of
 * 4 KiB pages more than the TLB holds. Large arrays are therefore 2 MiB aligned and, on Linux,
 * offered transparent huge pages. Free with free(). */
static void *big_alloc(size_t bytes) {
    const size_t huge = (size_t)2 << 20;
    if (bytes < 2 * huge) return malloc(bytes ? bytes : 1);
    size_t rounded = (bytes + huge - 1) / huge * huge;
    void *p = aligned_alloc(huge, rounded);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    if (p) madvise(p, rounded, MADV_HUGEPAGE);
#endif
    return p;
}



/* the row of cells at index cy, wrapped in a periodic box; -1 beyond a wall */
static inline int row_index(const edmd_t *s, int cy) {
    if (s->walls == EDMD_WALL_PERIODIC) return (cy + s->ny) % s->ny;
    return (cy < 0 || cy >= s->ny) ? -1 : cy;
}

/* The 3 x 3 neighbourhood of cell c, the one walk over it: the cells a disk in c can touch,
 * rows beyond a wall left out, and, in a box fewer than 3 cells wide (or a periodic one fewer
 * than 3 rows high), a wrapped column (row) not visited twice. Fills cells[], returns how many
 * (at most 9). Used by the prediction, the prefetching and the overlap check. */
static inline int neighbour_cells(const edmd_t *s, int c, int cells[9]) {
    int cx = c % s->nx, cy = c / s->nx, nc = 0;
    int small = s->nx < 3 || s->ny < 3;
    for (int oy = -1; oy <= 1; oy++) {
        int ry = row_index(s, cy + oy);
        if (ry < 0) continue;
        for (int ox = -1; ox <= 1; ox++) {
            cells[nc++] = ry * s->nx + (cx + ox + s->nx) % s->nx;
            if (small && s->nx < 3 && ox == 0) break; /* do not visit a column twice */
        }
        if (small && s->ny < 3 && oy == 0 && s->walls == EDMD_WALL_PERIODIC) break;
    }
    return nc;
}

#endif /* EDMD_INTERNAL_H */
