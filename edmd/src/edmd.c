/* edmd.c: see edmd.h for the model and the algorithm. */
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


/* ---------------------------------------------------------------------------------------- */
/* event queue: a ladder queue (W. T. Tang, R. S. M. Goh, I. L.-J. Thng, ACM TOMACS 15, 175,
 * 2005) of (key, disk) entries, one live entry per disk, with lazy deletion.
 * - Top: an unsorted list of the keys beyond the ladder's range (appended in O(1)).
 * - Rungs: rung 0 spreads a part of Top over up to QFAN buckets of equal width; a bucket of
 *   rung r with more than QTHRESH entries is spread over the buckets of a finer rung r + 1
 *   when its time comes; buckets are unsorted lists.
 * - Bottom: the current bucket of the last rung, sorted by (key, disk); pops come from it.
 * An update appends the disk's new key where it belongs and leaves the old entry behind; an
 * entry whose key is no longer its disk's key is dropped when it reaches the front. So every
 * update writes one place that is in cache (a bucket tail of <= QFAN buckets per rung, or Top's
 * tail), entries move in streaming passes (Top -> rung 0 -> ... -> Bottom, each pass reading
 * and appending in order), and the next events' disks are known in advance and prefetched.
 * The order is exactly by (key, disk index), as a heap would give: buckets split time by a
 * monotone function of the key, so the event order, and the trajectory, do not depend on how
 * the keys are spread. Infinite keys wait in a list of their own.                          */
/* ---------------------------------------------------------------------------------------- */
static inline void q_log_reset(qlog_t *g) { *g = (qlog_t){-1, -1, 0, 0}; }

static int q_newblock(edmd_t *s) {
    int k = s->qfree;
    if (k >= 0) {
        s->qfree = s->qpool[k].next;
        if (s->qfree >= 0) PREFETCH(&s->qpool[s->qfree]); /* the next one asked for: a miss */
    } else {
        if (s->qpool_n == s->qpool_cap) {
            /* on huge pages like the disks' records: blocks are visited at random */
            int cap = s->qpool_cap > 0 ? 2 * s->qpool_cap : (s->n > 2048 ? 2 * s->n / QSLOTS : 256);
            qblock_t *p = big_alloc((size_t)cap * sizeof(qblock_t));
            if (!p) {
                s->qerr = EDMD_ERR_ALLOC;
                return -1;
            }
            if (s->qpool_n > 0) memcpy(p, s->qpool, (size_t)s->qpool_n * sizeof(qblock_t));
            free(s->qpool);
            s->qpool = p;
            s->qpool_cap = cap;
        }
        k = s->qpool_n++;
    }
    s->qpool[k].next = -1;
    return k;
}

static void q_append(edmd_t *s, qlog_t *g, double key, int disk) {
    if (g->tail < 0 || g->fill == QSLOTS) {
        int k = q_newblock(s);
        if (k < 0) return;
        if (g->tail < 0)
            g->head = k;
        else
            s->qpool[g->tail].next = k;
        g->tail = k;
        g->fill = 0;
    }
    qblock_t *b = &s->qpool[g->tail];
    b->key[g->fill] = key;
    b->disk[g->fill] = disk;
    g->fill++;
    g->cnt++;
}

/* for each entry of list g: slot p of block k */
#define Q_FOR_EACH(s, g, k, p)                                                                    \
    for (int k = (g)->head; k >= 0; k = (s)->qpool[k].next)                                       \
        for (int p = 0, p##_end = (k == (g)->tail) ? (g)->fill : QSLOTS; p < p##_end; p++)

/* give the blocks of list g back */
static void q_release(edmd_t *s, qlog_t *g) {
    if (g->head >= 0) {
        s->qpool[g->tail].next = s->qfree;
        s->qfree = g->head;
    }
    q_log_reset(g);
}

/* bucket of key in rung g, clamped to the rung (monotone in the key) */
static inline int q_index(const qrung_t *g, double key) {
    double x = (key - g->start) * g->rw;
    if (!(x > 0.0)) return 0;
    if (x >= (double)g->nbk) return g->nbk - 1;
    return (int)x;
}

static inline int q_ent_less(qent_t a, qent_t b) {
    return a.key < b.key || (a.key == b.key && a.disk < b.disk);
}

/* slide Bottom's live part down to index 0 */
static void q_bottom_compact(edmd_t *s) {
    if (s->bot_pos == 0) return;
    memmove(s->bot, s->bot + s->bot_pos, (size_t)(s->bot_n - s->bot_pos) * sizeof(qent_t));
    s->bot_n -= s->bot_pos;
    s->bot_pf = s->bot_pf > s->bot_pos ? s->bot_pf - s->bot_pos : 0;
    s->bot_pos = 0;
}

static void q_bottom_insert(edmd_t *s, double key, int disk) {
    if (s->bot_n == s->bot_cap) {
        if (s->bot_pos > 0) {
            q_bottom_compact(s);
        } else {
            int cap = 2 * s->bot_cap;
            qent_t *p = realloc(s->bot, (size_t)cap * sizeof(qent_t));
            if (!p) {
                s->qerr = EDMD_ERR_ALLOC;
                return;
            }
            s->bot = p;
            s->bot_cap = cap;
        }
    }
    qent_t e = {key, disk};
    int lo = s->bot_pos, hi = s->bot_n; /* first entry not less than e */
    while (lo < hi) {
        int mid = (lo + hi) / 2;
        if (q_ent_less(s->bot[mid], e))
            lo = mid + 1;
        else
            hi = mid;
    }
    memmove(s->bot + lo + 1, s->bot + lo, (size_t)(s->bot_n - lo) * sizeof(qent_t));
    s->bot[lo] = e;
    s->bot_n++;
    if (lo < s->bot_pf) s->bot_pf++; /* the disk just predicted is in cache */
}

/* enter disk i under its key */
static void q_push(edmd_t *s, int i) {
    double key = s->q[i].key;
    if (!(key < INFINITY)) {
        if (s->qinf.cnt > 2 * s->n + 64) { /* mostly left-behind entries: start afresh */
            s->qrebuild = 1;
            return;
        }
        q_append(s, &s->qinf, key, i);
        return;
    }
    if (s->nr == 0 || key >= s->top_start) {
        q_append(s, &s->qtop, key, i);
        return;
    }
    for (int r = 0; r < s->nr; r++) {
        qrung_t *g = &s->rung[r];
        int j = q_index(g, key);
        if (j > g->cur) {
            q_append(s, &g->bk[j], key, i);
            return;
        }
        /* j <= cur: in the bucket now spread over rung r + 1 (or in Bottom) */
    }
    q_bottom_insert(s, key, i);
}

static int q_ent_cmp(const void *a, const void *b) {
    qent_t x = *(const qent_t *)a, y = *(const qent_t *)b;
    return q_ent_less(x, y) ? -1 : q_ent_less(y, x) ? 1 : 0;
}

/* the entries of list g, sorted, appended to Bottom (their keys are all later than Bottom's) */
static int q_to_bottom(edmd_t *s, qlog_t *g) {
    q_bottom_compact(s);
    int live = s->bot_n;
    if (live + g->cnt > s->bot_cap) {
        int cap = s->bot_cap;
        while (cap < live + g->cnt) cap *= 2;
        qent_t *p = realloc(s->bot, (size_t)cap * sizeof(qent_t));
        if (!p) return s->qerr = EDMD_ERR_ALLOC;
        s->bot = p;
        s->bot_cap = cap;
    }
    qent_t *b = s->bot + live;
    int m = 0;
    Q_FOR_EACH(s, g, k, p) {
        qent_t e = {s->qpool[k].key[p], s->qpool[k].disk[p]};
        if (s->qdrop && s->q[e.disk].key != e.key) continue;
        int j = m++;
        if (m <= 64) /* insertion sort while small */
            for (; j > 0 && q_ent_less(e, b[j - 1]); j--) b[j] = b[j - 1];
        b[j] = e;
    }
    if (m > 64) qsort(b, (size_t)m, sizeof(qent_t), q_ent_cmp);
    s->bot_n = live + m;
    q_release(s, g);
    return EDMD_OK;
}

/* spread list src over a new rung (index s->nr) covering [start, start + nbk w) */
static void q_spread(edmd_t *s, qlog_t *src, double start, double w, int nbk) {
    qrung_t *g = &s->rung[s->nr++];
    g->start = start;
    g->w = (w > 0.0 && isfinite(w)) ? w : 1.0;
    g->rw = 1.0 / g->w;
    g->nbk = nbk;
    g->cur = -1;
    for (int j = 0; j < nbk; j++) q_log_reset(&g->bk[j]);
    Q_FOR_EACH(s, src, k, p) {
        double key = s->qpool[k].key[p];
        int d = s->qpool[k].disk[p];
        if (s->qdrop && s->q[d].key != key) continue; /* left behind: drop it now */
        q_append(s, &g->bk[q_index(g, key)], key, d);
    }
    q_release(s, src);
}

static inline int q_fan(int cnt) {
    int nbk = cnt / QPER;
    return nbk < 2 ? 2 : nbk > QFAN ? QFAN : nbk;
}

/* Rung 0 from Top: the keys up to twice their mean distance from the earliest; the rest stays
 * in Top. This bounds the time the ladder spans, and so how many left-behind entries it holds
 * (the keys of a run have a long tail: disks that will not meet anything for a long time). */
static void q_from_top(edmd_t *s) {
    double lo = INFINITY, hi = -INFINITY, sum = 0.0;
    Q_FOR_EACH(s, &s->qtop, k, p) {
        double key = s->qpool[k].key[p];
        if (key < lo) lo = key;
        if (key > hi) hi = key;
        sum += key;
    }
    double mean = sum / s->qtop.cnt, cut = lo + 2.0 * (mean - lo);
    /* many equal keys can round the mean below lo: the rung would take no key, and Top be
     * spread again for ever; it takes at least the keys equal to lo */
    if (!(cut > lo)) cut = nextafter(lo, INFINITY);
    qlog_t all = s->qtop;
    q_log_reset(&s->qtop);
    if (!(cut < hi)) {
        s->top_start = nextafter(hi, INFINITY);
    } else { /* keys >= top_start go back to Top */
        s->top_start = cut;
        qlog_t keep;
        q_log_reset(&keep);
        Q_FOR_EACH(s, &all, k, p) {
            double key = s->qpool[k].key[p];
            q_append(s, key >= cut ? &s->qtop : &keep, key, s->qpool[k].disk[p]);
        }
        q_release(s, &all);
        all = keep;
        hi = cut;
    }
    int nbk = q_fan(all.cnt);
    q_spread(s, &all, lo, (hi - lo) / nbk, nbk);
}

/* append the next bucket of the ladder to Bottom; 0 if no finite key is left in the ladder */
static int q_refill(edmd_t *s) {
    for (;;) {
        if (s->qerr) return 0;
        if (s->nr == 0) {
            if (s->qtop.cnt == 0) return 0;
            q_from_top(s);
            continue;
        }
        qrung_t *g = &s->rung[s->nr - 1];
        int j = g->cur + 1;
        while (j < g->nbk && g->bk[j].cnt == 0) j++;
        if (j >= g->nbk) { /* rung used up; so is the parent's bucket it was spread from */
            s->nr--;
            continue;
        }
        g->cur = j;
        qlog_t *src = &g->bk[j];
        if (src->cnt <= QTHRESH || s->nr == QRUNGS) {
            q_to_bottom(s, src);
            for (int k = j + 1; k < g->nbk && k < j + 4; k++) /* the next bucket's first block */
                if (g->bk[k].cnt > 0) {
                    PREFETCH(&s->qpool[g->bk[k].head]);
                    break;
                }
            return 1; /* (possibly nothing, if every entry was left behind) */
        }
        int nbk = q_fan(src->cnt);
        q_spread(s, src, g->start + j * g->w, g->w / nbk, nbk);
    }
}

/* empty queue, then every disk's key entered */
static void q_init(edmd_t *s) {
    s->qpool_n = 0;
    s->qfree = -1;
    q_log_reset(&s->qtop);
    q_log_reset(&s->qinf);
    s->nr = 0;
    s->top_start = INFINITY;
    s->bot_pos = s->bot_n = s->bot_pf = 0;
    s->qrebuild = 0;
    for (int i = 0; i < s->n; i++) q_push(s, i);
}

static inline int row_index(const edmd_t *s, int cy) {
    if (s->walls == EDMD_WALL_PERIODIC) return (cy + s->ny) % s->ny;
    return (cy < 0 || cy >= s->ny) ? -1 : cy;
}

/* request disk i's two records (its event comes QAHEAD pops later) */
PREFETCHER q_prefetch_disk(const edmd_t *s, int i) {
    PREFETCH(&s->q[i]);
    PREFETCH(&s->d[i]);
}

/* The cell whose 3x3 neighbourhood disk i's next event reads: the one it enters if the event
 * is a cell crossing, else its own. Reads i's two records. */
static inline int q_event_cell(const edmd_t *s, int i) {
    const sched_t *q = &s->q[i];
    int c = s->d[i].cell;
    if (q->tcross > q->ev.t) return c;
    int cx = c % s->nx, cy = c / s->nx;
    switch (q->dcross) {
    case DIR_XP: cx = (cx + 1) % s->nx; break;
    case DIR_XM: cx = (cx + s->nx - 1) % s->nx; break;
    case DIR_YP: cy = cy + 1 < s->ny ? cy + 1 : (s->walls == EDMD_WALL_PERIODIC ? 0 : cy); break;
    default: cy = cy > 0 ? cy - 1 : (s->walls == EDMD_WALL_PERIODIC ? s->ny - 1 : cy); break;
    }
    return cy * s->nx + cx;
}

static inline int q_is_pair(const edmd_t *s, int i) {
    return s->q[i].ev.t < s->q[i].tcross && s->q[i].ev.type == EV_PAIR;
}

/* Two pops before disk i's event (its records requested QAHEAD - 2 pops ago are in cache by
 * now): request the cell heads of the neighbourhood the event reads (for a collision, of both
 * partners': 5 x 5 cells around i), and the partner's records */
PREFETCHER q_prefetch_heads(const edmd_t *s, int i) {
    int pair = q_is_pair(s, i), w = pair ? 2 : 1;
    int c = q_event_cell(s, i), cx = c % s->nx, cy = c / s->nx;
    int x0 = cx >= w ? cx - w : 0, x1 = cx + w < s->nx ? cx + w : s->nx - 1;
    for (int oy = -w; oy <= w; oy++) {
        int ry = row_index(s, cy + oy);
        if (ry < 0) continue;
        PREFETCH(&s->head[ry * s->nx + x0]);
        PREFETCH(&s->head[ry * s->nx + x1]);
    }
    if (pair) {
        PREFETCH(&s->d[s->q[i].ev.partner]);
        PREFETCH(&s->q[s->q[i].ev.partner]);
    }
}

/* the first disk of each cell of the 3 x 3 around cell c (the heads are in cache) */
PREFETCHER q_prefetch_around(const edmd_t *s, int c) {
    int cx = c % s->nx, cy = c / s->nx;
    for (int oy = -1; oy <= 1; oy++) {
        int ry = row_index(s, cy + oy);
        if (ry < 0) continue;
        for (int ox = -1; ox <= 1; ox++) {
            int j = s->head[ry * s->nx + (cx + ox + s->nx) % s->nx];
            if (j >= 0) PREFETCH(&s->d[j]);
        }
    }
}

/* One pop before disk i's event: request the first disk of each cell of the neighbourhood
 * its prediction will read */
PREFETCHER q_prefetch_cells(const edmd_t *s, int i) { q_prefetch_around(s, q_event_cell(s, i)); }

/* the disk with the earliest (key, index); -1 if every key is infinite. q_consume takes it. */
static int q_top(edmd_t *s) {
    if (s->qrebuild) q_init(s);
    for (;;) {
        /* keep QAHEAD entries ahead in Bottom, across bucket boundaries, so that the disks'
         * records are requested that many pops before they are needed */
        if (s->bot_n - s->bot_pos <= QAHEAD && !q_refill(s) && s->bot_pos == s->bot_n) return -1;
        for (; s->bot_pf < s->bot_n && s->bot_pf <= s->bot_pos + QAHEAD; s->bot_pf++)
            q_prefetch_disk(s, s->bot[s->bot_pf].disk);
        if (s->bot_pos == s->bot_n) continue; /* the bucket held only left-behind entries */
        qent_t e = s->bot[s->bot_pos];
        if (s->q[e.disk].key == e.key) {
            if (s->qdeep) {
                if (s->bot_pos + 2 < s->bot_n) q_prefetch_heads(s, s->bot[s->bot_pos + 2].disk);
                if (s->bot_pos + 1 < s->bot_n) q_prefetch_cells(s, s->bot[s->bot_pos + 1].disk);
            }
            return e.disk;
        }
        s->bot_pos++; /* left behind by an update */
    }
}

static inline void q_consume(edmd_t *s) { s->bot_pos++; }

/* ---------------------------------------------------------------------------------------- */
/* cells                                                                                    */
/* ---------------------------------------------------------------------------------------- */
static inline int cell_of(const edmd_t *s, double x, double y) {
    int cx = (int)floor(x / s->cw);
    int cy = (int)floor((y - s->ylo) / s->ch);
    if (cx < 0) cx = 0;
    if (cx >= s->nx) cx = s->nx - 1;
    if (cy < 0) cy = 0;
    if (cy >= s->ny) cy = s->ny - 1;
    return cy * s->nx + cx;
}

static void cell_insert(edmd_t *s, int i, int c) {
    s->d[i].cell = c;
    s->q[i].prev = -1;
    s->d[i].next = s->head[c];
    if (s->head[c] >= 0) s->q[s->head[c]].prev = i;
    s->head[c] = i;
}

static void cell_remove(edmd_t *s, int i) {
    int nx = s->d[i].next;
    if (s->q[i].prev >= 0)
        s->d[s->q[i].prev].next = nx;
    else
        s->head[s->d[i].cell] = nx;
    if (nx >= 0) s->q[nx].prev = s->q[i].prev;
}

/* Wrap into the box only when outside it, so that wrapping is idempotent: a state written at a
 * checkpoint and read back is bit-identical to the synchronized state it came from. */
static inline double wrap_x(const edmd_t *s, double x) {
    if (x >= 0.0 && x < s->L) return x;
    x = fmod(x, s->L);
    return (x < 0.0) ? x + s->L : x;
}

static inline double wrap_y(const edmd_t *s, double y) {
    if (s->walls != EDMD_WALL_PERIODIC || (y >= -0.5 * s->H && y < 0.5 * s->H)) return y;
    y = fmod(y + 0.5 * s->H, s->H);
    if (y < 0.0) y += s->H;
    return y - 0.5 * s->H;
}

/* ---------------------------------------------------------------------------------------- */
/* free flight                                                                              */
/* ---------------------------------------------------------------------------------------- */
static inline void advance(edmd_t *s, int i, double t) {
    double dt = t - s->d[i].tl;
    if (dt != 0.0) {
        s->d[i].x += (s->d[i].vx - s->U + 0.5 * s->g * dt) * dt;
        s->d[i].vx += s->g * dt;
        s->d[i].y += s->d[i].vy * dt;
        s->d[i].tl = t;
    }
}

/* Time to reach the upper boundary at distance D >= 0 ahead (x + v t + (a/2) t^2 = x + D),
 * a >= 0; INFINITY if never. D is clamped by the caller so that round-off never makes a disk
 * "cross back" into the cell it just left. */
static double reach_up(double v, double a, double D) {
    if (a == 0.0) return (v > 0.0) ? D / v : INFINITY;
    double sq = sqrt(v * v + 2.0 * a * D);
    return (v > 0.0) ? 2.0 * D / (v + sq) : (sq - v) / a; /* stable in both cases */
}

/* Time to reach the lower boundary at distance D <= 0 (behind), a >= 0; INFINITY if never. */
static double reach_down(double v, double a, double D) {
    if (v >= 0.0) return INFINITY;
    double disc = v * v + 2.0 * a * D;
    if (disc < 0.0) return INFINITY; /* turns round before reaching it */
    return -2.0 * D / (sqrt(disc) - v);
}

/* ---------------------------------------------------------------------------------------- */
/* prediction                                                                               */
/* ---------------------------------------------------------------------------------------- */
static inline double wrap_dx(const edmd_t *s, double dx) {
    if (dx > 0.5 * s->L) return dx - s->L;
    if (dx < -0.5 * s->L) return dx + s->L;
    return dx;
}

static inline double wrap_dy(const edmd_t *s, double dy) {
    if (s->walls != EDMD_WALL_PERIODIC) return dy;
    if (dy > 0.5 * s->H) return dy - s->H;
    if (dy < -0.5 * s->H) return dy + s->H;
    return dy;
}

/* disk i's position and velocity at time s->t (lazily: the stored state is not changed) */
typedef struct {
    double x, y, vx, vy;
} kin_t;

static inline kin_t kin_now(const edmd_t *s, int i) {
    double dt = s->t - s->d[i].tl;
    return (kin_t){s->d[i].x + (s->d[i].vx - s->U + 0.5 * s->g * dt) * dt, s->d[i].y + s->d[i].vy * dt,
                   s->d[i].vx + s->g * dt, s->d[i].vy};
}

/* contact time from time s->t of a disk in state a (at s->t) with disk j (advanced lazily);
 * INFINITY if none, or if it cannot come before s->t + R: the root c / (-b + sqrt(disc)) is at
 * least c / (-2 b), so when c (1 - 1e-9) >= -2 b R the root, as computed in floating point
 * (within a few ulp), is >= R and the caller's test s->t + dt < s->t + R would fail anyway;
 * skipping the square root then changes no result, bit for bit. */
static inline double pair_time(const edmd_t *s, kin_t a, int j, double R) {
    kin_t b_ = kin_now(s, j);
    double dx = wrap_dx(s, a.x - b_.x), dy = wrap_dy(s, a.y - b_.y);
    double dvx = a.vx - b_.vx, dvy = a.vy - b_.vy;
    double b = dx * dvx + dy * dvy;
    if (b >= 0.0) return INFINITY; /* separating */
    double v2 = dvx * dvx + dvy * dvy;
    double c = dx * dx + dy * dy - 1.0;
    if (c <= 0.0) return 0.0; /* round-off overlap while approaching: collide now */
    if (c * (1.0 - 1e-9) >= -2.0 * b * R) return INFINITY;
    double disc = b * b - v2 * c;
    if (disc <= 0.0) return INFINITY;
    return c / (-b + sqrt(disc)); /* smaller root, stable form */
}

/* real roots of t^3 + a t^2 + b t + c; returns how many, sorted */
static int cubic_roots(double a, double b, double c, double *r) {
    double Q = (a * a - 3.0 * b) / 9.0, R = (2.0 * a * a * a - 9.0 * a * b + 27.0 * c) / 54.0;
    double Q3 = Q * Q * Q;
    int k;
    if (R * R < Q3) {
        double th = acos(R / sqrt(Q3)), m = -2.0 * sqrt(Q);
        r[0] = m * cos(th / 3.0) - a / 3.0;
        r[1] = m * cos((th + 2.0 * EDMD_PI) / 3.0) - a / 3.0;
        r[2] = m * cos((th - 2.0 * EDMD_PI) / 3.0) - a / 3.0;
        k = 3;
    } else {
        double A = -copysign(cbrt(fabs(R) + sqrt(R * R - Q3)), R);
        double B = (A != 0.0) ? Q / A : 0.0;
        r[0] = A + B - a / 3.0;
        k = 1;
    }
    for (int i = 0; i < k; i++) /* polish */
        for (int it = 0; it < 2; it++) {
            double x = r[i], f = ((x + a) * x + b) * x + c, d = (3.0 * x + 2.0 * a) * x + b;
            if (d != 0.0) r[i] = x - f / d;
        }
    for (int i = 0; i < k; i++)
        for (int j = i + 1; j < k; j++)
            if (r[j] < r[i]) {
                double tmp = r[i];
                r[i] = r[j];
                r[j] = tmp;
            }
    return k;
}

/* f(t) = |D + v t + (g/2) t^2 e_x|^2 - 1: first root in (0, T] where f falls through 0 */
static double quartic_first_root(double Dx, double Dy, double vx, double vy, double g, double T) {
    double c4 = 0.25 * g * g, c3 = g * vx, c2 = vx * vx + vy * vy + g * Dx,
           c1 = 2.0 * (Dx * vx + Dy * vy), c0 = Dx * Dx + Dy * Dy - 1.0;
#define FQ(t) ((((c4 * (t) + c3) * (t) + c2) * (t) + c1) * (t) + c0)
#define DQ(t) (((4.0 * c4 * (t) + 3.0 * c3) * (t) + 2.0 * c2) * (t) + c1)
    if (c0 <= 0.0) return (c1 < 0.0) ? 0.0 : INFINITY; /* overlapping: collide if approaching */
    double pts[5];
    int np = 0;
    pts[np++] = 0.0;
    if (g != 0.0) {
        double cr[3];
        int k = cubic_roots(3.0 * c3 / (4.0 * c4), 2.0 * c2 / (4.0 * c4), c1 / (4.0 * c4), cr);
        for (int i = 0; i < k; i++)
            if (cr[i] > 0.0 && cr[i] < T) pts[np++] = cr[i];
    } else if (c2 > 0.0) {
        double tm = -c1 / (2.0 * c2);
        if (tm > 0.0 && tm < T) pts[np++] = tm;
    }
    pts[np++] = T;
    double fa = c0;
    for (int i = 1; i < np; i++) {
        double a = pts[i - 1], b = pts[i], fb = FQ(b);
        if (fa > 0.0 && fb <= 0.0) { /* monotone decreasing bracket: safeguarded Newton */
            double t = a;
            for (int it = 0; it < 200 && b - a > 1e-15 * (1.0 + b); it++) {
                double f = FQ(t), d = DQ(t);
                double tn = (d < 0.0) ? t - f / d : 0.5 * (a + b);
                if (!(tn > a && tn < b)) tn = 0.5 * (a + b);
                if (FQ(tn) > 0.0)
                    a = tn;
                else
                    b = tn;
                if (fabs(tn - t) <= 1e-15 * (1.0 + fabs(tn))) {
                    /* Newton has converged, maybe from the side where f <= 0 (then a never
                     * moved: returning it would put the contact early, even at the start);
                     * close the bracket round tn */
                    double h = 4e-15 * (1.0 + fabs(tn));
                    if (tn - h > a && FQ(tn - h) > 0.0) a = tn - h;
                    if (tn + h < b && FQ(tn + h) <= 0.0) b = tn + h;
                    if (b - a <= 1e-14 * (1.0 + b)) break;
                    tn = 0.5 * (a + b); /* not closed (a flat stretch of f): go on bisecting */
                }
                t = tn;
            }
            return a; /* f(a) > 0: contact not yet passed */
        }
        fa = fb;
    }
    return INFINITY;
#undef FQ
#undef DQ
}

/* max(a, 0) and min(a, 0) without a call into libm (GCC keeps fmax a call without
 * -ffinite-math-only); they differ from fmax and fmin only in the sign of a zero */
static inline double pos_part(double a) { return a > 0.0 ? a : 0.0; }
static inline double neg_part(double a) { return a < 0.0 ? a : 0.0; }

/* time to the next cell crossing of disk i (advanced to s->t), and its direction */
static double cell_time(const edmd_t *s, int i, int *dir) {
    int c = s->d[i].cell, cx = c % s->nx, cy = c / s->nx;
    double x = s->d[i].x, y = s->d[i].y, vx = s->d[i].vx - s->U, vy = s->d[i].vy;
    double best = INFINITY, t;
    t = reach_up(vx, s->g, pos_part((cx + 1) * s->cw - x));
    if (t < best) {
        best = t;
        *dir = DIR_XP;
    }
    t = reach_down(vx, s->g, neg_part(cx * s->cw - x));
    if (t < best) {
        best = t;
        *dir = DIR_XM;
    }
    if (vy > 0.0 && (s->walls == EDMD_WALL_PERIODIC || cy < s->ny - 1)) {
        t = pos_part(s->ylo + (cy + 1) * s->ch - y) / vy;
        if (t < best) {
            best = t;
            *dir = DIR_YP;
        }
    } else if (vy < 0.0 && (s->walls == EDMD_WALL_PERIODIC || cy > 0)) {
        t = neg_part(s->ylo + cy * s->ch - y) / vy;
        if (t < best) {
            best = t;
            *dir = DIR_YM;
        }
    }
    return best;
}

/* pair events of disk i with the disks of one cell */
static inline void scan_cell(const edmd_t *s, int i, kin_t a, int cell, event_t *e) {
    for (int j = s->head[cell]; j >= 0; j = s->d[j].next) {
        if (j == i) continue;
        double dt = pair_time(s, a, j, e->t - s->t);
        if (s->t + dt < e->t) *e = (event_t){s->t + dt, EV_PAIR, j, s->d[j].count};
    }
}

/* how far the lab frame is ahead of the moving frame at time t (not wrapped) */
static inline double frame_shift(const edmd_t *s, double t) {
    return s->U != 0.0 ? s->U * (t - s->tf) : 0.0;
}

/* lab x of a frame position x, given the shift wrapped into [0, L) */
static inline double lab_x(const edmd_t *s, double x, double off) {
    return s->U == 0.0 ? x : wrap_x(s, x + off);
}

/* rough-wall disks in reach of disk i (in a wall row) up to time T ahead. The wall disks are
 * fixed in the lab: in the moving frame they sweep -U T while the disk stays in its cell, so
 * the cell's range is widened by that (in the lab, by U T ahead). */
static void scan_wall_disks(const edmd_t *s, int i, int cx, int cy, double T, event_t *e) {
    if (e->t - s->t < T) T = e->t - s->t;
    double off = wrap_x(s, frame_shift(s, s->t));
    double xlo = (cx - 1) * s->cw + off, xhi = (cx + 2) * s->cw + off;
    double xl = lab_x(s, s->d[i].x, off);
    if (s->U > 0.0) xhi += s->U * T;
    if (s->U < 0.0) xlo += s->U * T;
    int k0 = (int)floor(xlo / s->sw - 0.5), k1 = (int)ceil(xhi / s->sw - 0.5);
    if (k1 - k0 >= s->nw) k1 = k0 + s->nw - 1; /* the whole wall: each disk once */
    double reachable = sqrt(s->d[i].vx * s->d[i].vx + s->d[i].vy * s->d[i].vy) * T + 0.5 * s->g * T * T;
    for (int side = 0; side < 2; side++) {
        if (s->ny > 1 && side != (cy == 0 ? 0 : 1)) continue; /* one wall row per side */
        double ywall = side ? 0.5 * s->H : -0.5 * s->H;
        for (int k = k0; k <= k1; k++) {
            int kk = ((k % s->nw) + s->nw) % s->nw;
            double Dx = wrap_dx(s, xl - (kk + 0.5) * s->sw), Dy = s->d[i].y - ywall;
            if (sqrt(Dx * Dx + Dy * Dy) - 1.0 > reachable) continue;
            double t = quartic_first_root(Dx, Dy, s->d[i].vx, s->d[i].vy, s->g, T);
            if (s->t + t < e->t) *e = (event_t){s->t + t, EV_WALLDISK, kk + side * s->nw, 0};
        }
    }
}

/* wall events of disk i: flat walls exactly; rough-wall disks (only a disk in a wall row can
 * reach them) up to time T ahead */
static inline void scan_walls(const edmd_t *s, int i, double T, event_t *e) {
    if (s->walls == EDMD_WALL_BOUNCE) {
        double half = 0.5 * s->H - 0.5, vy = s->d[i].vy;
        double t = INFINITY;
        if (vy > 0.0) t = (half - s->d[i].y) / vy;
        if (vy < 0.0) t = (-half - s->d[i].y) / vy;
        if (t < 0.0) t = 0.0;
        if (s->t + t < e->t) *e = (event_t){s->t + t, EV_BOUNCE, vy > 0.0 ? 1 : 0, 0};
        return;
    }
    int c = s->d[i].cell, cy = c / s->nx;
    if (s->walls == EDMD_WALL_ROUGH && (cy == 0 || cy == s->ny - 1))
        scan_wall_disks(s, i, c % s->nx, cy, T, e);
}

static inline void set_key(edmd_t *s, int i) {
    s->q[i].key = (s->q[i].ev.t < s->q[i].tcross) ? s->q[i].ev.t : s->q[i].tcross;
    if (!s->qoff) q_push(s, i);
}

static double next_crossing(edmd_t *s, int i) {
    int dir = -1;
    double tcell = cell_time(s, i, &dir);
    s->q[i].tcross = s->t + tcell;
    s->q[i].dcross = dir;
    return tcell;
}

/* full prediction: the earliest collision with every neighbour, and the next crossing */
static void predict(edmd_t *s, int i) {
    advance(s, i, s->t);
    event_t e = {INFINITY, EV_NONE, -1, 0};
    double tcell = next_crossing(s, i);
    int c = s->d[i].cell, cx = c % s->nx, cy = c / s->nx;
    int small = s->nx < 3 || s->ny < 3;
    int cells[9], nc = 0;
    for (int oy = -1; oy <= 1; oy++) {
        int ry = row_index(s, cy + oy);
        if (ry < 0) continue;
        for (int ox = -1; ox <= 1; ox++) {
            cells[nc++] = ry * s->nx + (cx + ox + s->nx) % s->nx;
            if (small && s->nx < 3 && ox == 0) break; /* do not visit a column twice */
        }
        if (small && s->ny < 3 && oy == 0 && s->walls == EDMD_WALL_PERIODIC) break;
    }
    /* start every neighbour cell's first load at once: at large N each is a cache miss, and
     * walking the lists one after the other would wait for them in series */
    for (int k = 0; k < nc; k++) {
        int j = s->head[cells[k]];
        if (j >= 0) PREFETCH(&s->d[j]);
    }
    kin_t a = kin_now(s, i);
    for (int k = 0; k < nc; k++) scan_cell(s, i, a, cells[k], &e);
    scan_walls(s, i, tcell, &e);
    s->q[i].ev = e;
    set_key(s, i);
}

/* after a cell crossing: keep the collision already predicted (still exact unless its partner
 * collided since), add the cells that just came into the 3x3 neighbourhood, and the walls */
static void predict_after_crossing(edmd_t *s, int i, int dir) {
    event_t e = s->q[i].ev;
    if (s->nx < 3 || s->ny < 3 || e.type == EV_WALLDISK ||
        (e.type == EV_PAIR && s->d[e.partner].count != e.pcount)) {
        predict(s, i);
        return;
    }
    double tcell = next_crossing(s, i);
    int c = s->d[i].cell, cx = c % s->nx, cy = c / s->nx;
    kin_t a = kin_now(s, i);
    if (dir == DIR_XP || dir == DIR_XM) {
        int col = (cx + (dir == DIR_XP ? 1 : -1) + s->nx) % s->nx;
        for (int oy = -1; oy <= 1; oy++) {
            int ry = row_index(s, cy + oy);
            if (ry >= 0) scan_cell(s, i, a, ry * s->nx + col, &e);
        }
    } else {
        int ry = row_index(s, cy + (dir == DIR_YP ? 1 : -1));
        if (ry >= 0)
            for (int ox = -1; ox <= 1; ox++) scan_cell(s, i, a, ry * s->nx + (cx + ox + s->nx) % s->nx, &e);
    }
    if (s->walls == EDMD_WALL_ROUGH) scan_walls(s, i, tcell, &e);
    s->q[i].ev = e;
    set_key(s, i);
}

/* ---------------------------------------------------------------------------------------- */
/* event processing                                                                         */
/* ---------------------------------------------------------------------------------------- */
/* Collisional momentum flux across y, Irving-Kirkwood style: the momentum dp given to the upper
 * partner crosses every height between the two centres, so each bin gets dp times the length of
 * the centre-to-centre segment inside it (in y), with the sign of the segment's direction.
 * Dissipation and the collision count go to the bin of the contact point. yj: lower-or-upper
 * partner j's y; dy = y_i - y_j; (dpx, dpy): momentum given to i. */
static void accumulate_collision(edmd_t *s, double yj, double dy, double dpx, double dpy,
                                 double diss, int count) {
    double h = s->H / s->nbin, y0 = -0.5 * s->H;
    double lo = dy > 0 ? yj : yj + dy, hi = dy > 0 ? yj + dy : yj, sg = dy > 0 ? 1.0 : -1.0;
    int b0 = (int)floor((lo - y0) / h), b1 = (int)floor((hi - y0) / h);
    for (int b = b0; b <= b1; b++) {
        if (b < 0 || b >= s->nbin) continue;
        double a = fmax(lo, y0 + b * h), c = fmin(hi, y0 + (b + 1) * h);
        if (c <= a) continue;
        double *row = s->acc + (size_t)b * EDMD_ACC_FIELDS;
        row[EDMD_ACC_FLUX_XY] += sg * dpx * (c - a);
        row[EDMD_ACC_FLUX_YY] += sg * dpy * (c - a);
    }
    int bc = (int)floor((yj + 0.5 * dy - y0) / h);
    if (count && bc >= 0 && bc < s->nbin) {
        double *row = s->acc + (size_t)bc * EDMD_ACC_FIELDS;
        row[EDMD_ACC_DISSIPATION] += diss;
        row[EDMD_ACC_COLLISIONS] += 1.0;
    }
}

static void collide_pair(edmd_t *s, int i, int j) {
    advance(s, i, s->t);
    advance(s, j, s->t);
    double dx = wrap_dx(s, s->d[i].x - s->d[j].x), dy = wrap_dy(s, s->d[i].y - s->d[j].y);
    double d = sqrt(dx * dx + dy * dy);
    double nx = dx / d, ny = dy / d;
    double vn = (s->d[i].vx - s->d[j].vx) * nx + (s->d[i].vy - s->d[j].vy) * ny;
    if (vn < 0.0) {
        double e = s->r;
        if (e < 1.0 && (s->t - s->d[i].tcoll < s->tc || s->t - s->d[j].tcoll < s->tc)) {
            e = 1.0;
            s->st.tc_elastic += 1.0;
        }
        double dp = 0.5 * (1.0 + e) * vn; /* momentum given by j to i is -dp n (m = 1) */
        s->d[i].vx -= dp * nx;
        s->d[i].vy -= dp * ny;
        s->d[j].vx += dp * nx;
        s->d[j].vy += dp * ny;
        s->st.virial += -dp * d;                         /* r_ij . dp_i = d * (-dp) > 0 */
        s->st.dissipated += 0.25 * (1.0 - e * e) * vn * vn; /* (m_eff/2)(1 - e^2) vn^2 */
        if (s->nbin > 0)
            accumulate_collision(s, s->d[j].y, dy, -dp * nx, -dp * ny,
                                 0.25 * (1.0 - e * e) * vn * vn, 1);
        s->st.pair_collisions += 1.0;
        s->d[i].tcoll = s->d[j].tcoll = s->t;
    }
    s->d[i].count++;
    s->d[j].count++;
}

static void collide_walldisk(edmd_t *s, int i, int k) {
    advance(s, i, s->t);
    int side = k >= s->nw;
    double xk = ((k % s->nw) + 0.5) * s->sw, yk = side ? 0.5 * s->H : -0.5 * s->H;
    double dx = wrap_dx(s, lab_x(s, s->d[i].x, wrap_x(s, frame_shift(s, s->t))) - xk), dy = s->d[i].y - yk;
    double d = sqrt(dx * dx + dy * dy), nx = dx / d, ny = dy / d;
    double vn = s->d[i].vx * nx + s->d[i].vy * ny;
    if (vn < 0.0) {
        s->d[i].vx -= 2.0 * vn * nx;
        s->d[i].vy -= 2.0 * vn * ny;
        s->st.wall_collisions += 1.0;
        /* the momentum the wall takes crosses every height between the disk and the wall line */
        if (s->nbin > 0) accumulate_collision(s, yk, dy, -2.0 * vn * nx, -2.0 * vn * ny, 0.0, 0);
        s->st.wall_impulse += fabs(2.0 * vn * ny);
    }
    s->d[i].count++;
}

static void bounce(edmd_t *s, int i) {
    advance(s, i, s->t);
    if (s->nbin > 0) { /* the wall line is d/2 beyond the centre */
        double yw = s->d[i].vy > 0 ? 0.5 * s->H : -0.5 * s->H;
        accumulate_collision(s, yw, s->d[i].y - yw, -2.0 * s->d[i].vx, -2.0 * s->d[i].vy, 0.0, 0);
    }
    s->st.wall_collisions += 1.0;
    s->st.wall_impulse += fabs(2.0 * s->d[i].vy);
    s->d[i].vx = -s->d[i].vx;
    s->d[i].vy = -s->d[i].vy;
    s->d[i].count++;
}

static int cross_cell(edmd_t *s, int i, int dir) {
    advance(s, i, s->t);
    int c = s->d[i].cell, cx = c % s->nx, cy = c / s->nx;
    switch (dir) {
    case DIR_XP:
        cx++;
        if (cx == s->nx) {
            cx = 0;
            s->d[i].x -= s->L;
        }
        break;
    case DIR_XM:
        cx--;
        if (cx < 0) {
            cx = s->nx - 1;
            s->d[i].x += s->L;
        }
        break;
    case DIR_YP:
        cy++;
        if (cy == s->ny) {
            if (s->walls != EDMD_WALL_PERIODIC) return EDMD_ERR_ESCAPED;
            cy = 0;
            s->d[i].y -= s->H;
        }
        break;
    default:
        cy--;
        if (cy < 0) {
            if (s->walls != EDMD_WALL_PERIODIC) return EDMD_ERR_ESCAPED;
            cy = s->ny - 1;
            s->d[i].y += s->H;
        }
        break;
    }
    cell_remove(s, i);
    cell_insert(s, i, cy * s->nx + cx);
    s->st.cell_crossings += 1.0;
    return EDMD_OK;
}

static int reframe(edmd_t *s, double t);

int edmd_run(edmd_t *s, double t_stop, int64_t max_events) {
    int64_t done = 0;
    while (max_events <= 0 || done < max_events) {
        int i = q_top(s);
        if (s->qerr) return s->qerr;
        if (i < 0) break;
        double t = s->q[i].key;
        if (s->check_order)
            for (int j = 0; j < s->n; j++)
                if (s->q[j].key < t || (s->q[j].key == t && j < i)) return EDMD_ERR_ORDER;
        if (!(t <= t_stop)) break;
        if (t > s->frame_next) { /* (every event up to frame_next is done) */
            int rc = reframe(s, s->frame_next);
            if (rc != EDMD_OK) return rc;
            continue;
        }
        if (t > s->t)
            s->same_t = 0;
        else if (++s->same_t > 100 * (int64_t)s->n + 1000)
            return EDMD_ERR_STUCK; /* (before the event is taken: the state stays consistent) */
        q_consume(s);
        if (t > s->t) s->t = t; /* never go back in time (round-off) */
        done++;
        s->st.events += 1.0;
        if (s->q[i].tcross <= s->q[i].ev.t) {
            int dir = s->q[i].dcross;
            int rc = cross_cell(s, i, dir);
            if (rc != EDMD_OK) return rc;
            predict_after_crossing(s, i, dir);
            continue;
        }
        event_t e = s->q[i].ev;
        switch (e.type) {
        case EV_PAIR:
            if (s->d[e.partner].count != e.pcount) {
                s->st.stale += 1.0;
                predict(s, i);
                break;
            }
            if (s->qdeep) q_prefetch_around(s, s->d[e.partner].cell); /* for its prediction */
            collide_pair(s, i, e.partner);
            predict(s, i);
            predict(s, e.partner);
            break;
        case EV_WALLDISK:
            collide_walldisk(s, i, e.partner);
            predict(s, i);
            break;
        case EV_BOUNCE:
            bounce(s, i);
            predict(s, i);
            break;
        default:
            predict(s, i);
            break;
        }
        if (!isfinite(s->d[i].vx) || !isfinite(s->d[i].vy)) return EDMD_ERR_NAN;
        if (s->qerr) return s->qerr;
    }
    return (max_events > 0 && done >= max_events) ? EDMD_MAX_EVENTS : EDMD_OK;
}

/* ---------------------------------------------------------------------------------------- */
/* setup                                                                                    */
/* ---------------------------------------------------------------------------------------- */
/* Store the disks in cell order (row by row; within a cell by the caller's index), so that the
 * disks a prediction visits lie in three short runs of memory instead of up to ~20 random
 * places: at N = 10^6 the records are far larger than the caches. The order is a function of
 * the state alone, so a run restored from a checkpoint continues bit for bit. */
static int renumber(edmd_t *s) {
    int n = s->n, nc = s->nx * s->ny;
    disk_t *nd = big_alloc((size_t)n * sizeof(disk_t));
    int *nid = malloc((size_t)n * sizeof(int));
    int *inv = malloc((size_t)n * sizeof(int));
    int *start = calloc((size_t)nc + 1, sizeof(int));
    if (!nd || !nid || !inv || !start) {
        free(nd);
        free(nid);
        free(inv);
        free(start);
        return EDMD_ERR_ALLOC;
    }
    for (int i = 0; i < n; i++) { /* each disk's cell, kept in the record for rebuild */
        inv[s->id[i]] = i;
        s->d[i].cell = cell_of(s, s->d[i].x, s->d[i].y);
        start[s->d[i].cell + 1]++;
    }
    for (int c = 0; c < nc; c++) start[c + 1] += start[c];
    for (int e = 0; e < n; e++) {
        int i = inv[e], k = start[s->d[i].cell]++;
        nd[k] = s->d[i];
        nid[k] = e;
    }
    free(s->d);
    free(s->id);
    free(inv);
    free(start);
    s->d = nd;
    s->id = nid;
    return EDMD_OK;
}

static int rebuild(edmd_t *s) {
    int rc = renumber(s);
    if (rc != EDMD_OK) return rc;
    for (int c = 0; c < s->nx * s->ny; c++) s->head[c] = -1;
    for (int i = s->n - 1; i >= 0; i--) cell_insert(s, i, s->d[i].cell); /* set by renumber */
    for (int i = 0; i < s->n; i++) {
        s->q[i].ev = (event_t){INFINITY, EV_NONE, -1, 0};
        s->q[i].tcross = s->q[i].key = INFINITY;
        s->q[i].dcross = -1;
    }
    s->qoff = 1; /* predict every disk, then enter all keys at once */
    for (int i = 0; i < s->n; i++) predict(s, i);
    s->qoff = 0;
    q_init(s);
    return s->qerr;
}

edmd_t *edmd_create(int n, double L, double H, int walls, double restitution, double gravity,
                    double tc, const double *pos, const double *vel, double t0, int *err) {
    *err = EDMD_ERR_ARGS;
    if (n < 1 || !(L >= 1.0) || !(H >= 1.0) || !(restitution > 0.0 && restitution <= 1.0) ||
        !(tc >= 0.0) || !(gravity >= 0.0 && isfinite(gravity)) || walls < 0 || walls > 2)
        return NULL;
    edmd_t *s = calloc(1, sizeof *s);
    if (!s) {
        *err = EDMD_ERR_ALLOC;
        return NULL;
    }
    s->n = n;
    s->L = L;
    s->H = H;
    s->walls = walls;
    s->r = restitution;
    s->g = gravity;
    s->tc = tc;
    s->t = t0;
    s->U = 0.0;
    s->tf = t0;
    s->frame_dt = 0.0;
    s->frame_next = INFINITY;
    double ymin = -0.5 * H, span = H;
    s->nx = (int)floor(L);
    s->ny = (int)floor(span);
    if (s->nx < 1) s->nx = 1;
    if (s->ny < 1) s->ny = 1;
    s->cw = L / s->nx;
    s->ch = span / s->ny;
    s->ylo = ymin;
    s->nw = (int)ceil(L - 1e-9);
    s->sw = L / s->nw;
    size_t nd = (size_t)n;
    s->d = big_alloc(nd * sizeof(disk_t));
    if (s->d) memset(s->d, 0, nd * sizeof(disk_t));
    s->q = big_alloc(nd * sizeof(sched_t));
    s->id = malloc(nd * sizeof(int));
    s->rung = malloc(QRUNGS * sizeof(qrung_t));
    s->qdrop = n <= 16384;
    s->qdeep = !s->qdrop;
    s->bot_cap = 256;
    s->bot = malloc((size_t)s->bot_cap * sizeof(qent_t));
    s->head = big_alloc((size_t)s->nx * (size_t)s->ny * sizeof(int));
    if (!s->d || !s->q || !s->id || !s->rung || !s->bot || !s->head) {
        edmd_destroy(s);
        *err = EDMD_ERR_ALLOC;
        return NULL;
    }
    for (int i = 0; i < n; i++) {
        s->d[i].x = wrap_x(s, pos[2 * i]);
        s->d[i].y = wrap_y(s, pos[2 * i + 1]);
        s->d[i].vx = vel[2 * i];
        s->d[i].vy = vel[2 * i + 1];
        s->d[i].tl = t0;
        s->d[i].tcoll = -INFINITY;
        s->id[i] = i;
        if (!isfinite(s->d[i].x) || !isfinite(s->d[i].y) || !isfinite(s->d[i].vx) ||
            !isfinite(s->d[i].vy) || fabs(s->d[i].y) > 0.5 * H) {
            edmd_destroy(s);
            *err = EDMD_ERR_ARGS;
            return NULL;
        }
    }
    s->st.since = t0;
    int rc = rebuild(s);
    if (rc != EDMD_OK) {
        edmd_destroy(s);
        *err = rc;
        return NULL;
    }
    double gap = edmd_min_gap(s, t0);
    if (!(gap >= -1e-9)) {  /* NaN: the check itself ran out of memory */
        edmd_destroy(s);
        *err = isnan(gap) ? EDMD_ERR_ALLOC : EDMD_ERR_OVERLAP;
        return NULL;
    }
    *err = EDMD_OK;
    return s;
}

void edmd_destroy(edmd_t *s) {
    if (!s) return;
    free(s->d);
    free(s->q);
    free(s->id);
    free(s->rung);
    free(s->bot);
    free(s->qpool);
    free(s->head);
    free(s->acc);
    free(s);
}

double edmd_time(const edmd_t *s) { return s->t; }
int edmd_count(const edmd_t *s) { return s->n; }

/* positions and velocities at time t, disk i written at place map[i] (NULL: at i); x in the
 * lab (lab != 0) or in the moving frame */
static void state_to(const edmd_t *s, double t, const int *map, double *pos, double *vel,
                     int lab) {
    double off = lab ? frame_shift(s, t) : 0.0;
    for (int i = 0; i < s->n; i++) {
        double dt = t - s->d[i].tl;
        double x = s->d[i].x + (s->d[i].vx - s->U + 0.5 * s->g * dt) * dt;
        double y = s->d[i].y + s->d[i].vy * dt;
        int e = map ? map[i] : i;
        if (pos) {
            pos[2 * e] = wrap_x(s, off != 0.0 ? x + off : x);
            pos[2 * e + 1] = wrap_y(s, y);
        }
        if (vel) {
            vel[2 * e] = s->d[i].vx + s->g * dt;
            vel[2 * e + 1] = s->d[i].vy;
        }
    }
}

void edmd_state(const edmd_t *s, double t, double *pos, double *vel) {
    state_to(s, t, s->id, pos, vel, 1);
}

static int double_cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* the (upper) median of the lab vx: the frame velocity that minimises sum |vx - U|, i.e. the
 * rate of cell crossings along x if the disks flew straight. Sorting a copy costs O(N log N)
 * once per frame interval, far below the events of that interval. */
static int median_vx(const edmd_t *s, double *out) {
    double *v = malloc((size_t)s->n * sizeof(double));
    if (!v) return EDMD_ERR_ALLOC;
    for (int i = 0; i < s->n; i++) v[i] = s->d[i].vx;
    qsort(v, (size_t)s->n, sizeof(double), double_cmp);
    *out = v[s->n / 2];
    free(v);
    return EDMD_OK;
}

/* Move every disk to time t into the lab frame, choose the frame afresh (frame_dt > 0: moving
 * with the median vx; else the lab), and rebuild every event. The result is a function of the
 * lab state at t alone, as edmd_state reports it: a run created from that state continues bit
 * for bit. */
static int reframe(edmd_t *s, double t) {
    double off = frame_shift(s, t);
    s->t = t;
    for (int i = 0; i < s->n; i++) {
        advance(s, i, t);
        /* as edmd_state and edmd_create do */
        s->d[i].x = wrap_x(s, off != 0.0 ? s->d[i].x + off : s->d[i].x);
        s->d[i].y = wrap_y(s, s->d[i].y);
    }
    s->U = 0.0;
    s->tf = t;
    s->frame_next = INFINITY;
    if (s->frame_dt > 0.0) {
        int rc = median_vx(s, &s->U);
        if (rc != EDMD_OK) return rc;
        if (!isfinite(s->U)) s->U = 0.0;
        double k = floor(t / s->frame_dt) + 1.0;
        s->frame_next = k * s->frame_dt;
        if (!(s->frame_next > t)) s->frame_next = (k + 1.0) * s->frame_dt;
    }
    return rebuild(s);
}

int edmd_synchronize(edmd_t *s, double t) {
    if (t < s->t) return EDMD_ERR_ARGS;
    return reframe(s, t);
}

int edmd_set_frame(edmd_t *s, double interval) {
    if (!(interval >= 0.0 && isfinite(interval))) return EDMD_ERR_ARGS;
    s->frame_dt = interval;
    return reframe(s, s->t);
}

double edmd_frame_velocity(const edmd_t *s) { return s->U; }

void edmd_get_last_collision(const edmd_t *s, double *t_last) {
    for (int i = 0; i < s->n; i++) t_last[s->id[i]] = s->d[i].tcoll;
}

void edmd_set_last_collision(edmd_t *s, const double *t_last) {
    for (int i = 0; i < s->n; i++) s->d[i].tcoll = t_last[s->id[i]];
}

void edmd_get_stats(const edmd_t *s, edmd_stats_t *out) { *out = s->st; }

void edmd_check_order(edmd_t *s, int on) { s->check_order = on != 0; }

void edmd_reset_stats(edmd_t *s) {
    memset(&s->st, 0, sizeof s->st);
    s->st.since = s->t;
}

int edmd_set_bins(edmd_t *s, int nbin) {
    free(s->acc);
    s->acc = NULL;
    s->nbin = 0;
    if (nbin <= 0) return EDMD_OK;
    s->acc = calloc((size_t)nbin * EDMD_ACC_FIELDS, sizeof(double));
    if (!s->acc) return EDMD_ERR_ALLOC;
    s->nbin = nbin;
    return EDMD_OK;
}

void edmd_get_bins(const edmd_t *s, double *out) {
    if (s->nbin > 0) memcpy(out, s->acc, (size_t)s->nbin * EDMD_ACC_FIELDS * sizeof(double));
}

double edmd_min_gap(const edmd_t *s, double t) {
    double *p = malloc((size_t)s->n * 2 * sizeof(double));
    if (!p) return NAN;
    state_to(s, t, NULL, p, NULL, 0); /* in the frame of the cells */
    double off = frame_shift(s, t);
    double best = INFINITY;
    for (int i = 0; i < s->n; i++) {
        int c = cell_of(s, p[2 * i], p[2 * i + 1]), cx = c % s->nx, cy = c / s->nx;
        for (int oy = -1; oy <= 1; oy++) {
            int ry = row_index(s, cy + oy);
            if (ry < 0) continue;
            for (int ox = -1; ox <= 1; ox++) {
                int nx_ = (cx + ox + s->nx) % s->nx;
                for (int j = s->head[ry * s->nx + nx_]; j >= 0; j = s->d[j].next) {
                    if (j <= i) continue;
                    double dx = wrap_dx(s, p[2 * i] - p[2 * j]);
                    double dy = wrap_dy(s, p[2 * i + 1] - p[2 * j + 1]);
                    double g = sqrt(dx * dx + dy * dy) - 1.0;
                    if (g < best) best = g;
                }
            }
        }
        if (s->walls == EDMD_WALL_ROUGH) {
            double yw = p[2 * i + 1] > 0 ? 0.5 * s->H : -0.5 * s->H;
            double xl = off != 0.0 ? wrap_x(s, p[2 * i] + off) : p[2 * i]; /* the wall's frame */
            int k = (int)floor(xl / s->sw);
            for (int kk = k - 2; kk <= k + 2; kk++) {
                int m = ((kk % s->nw) + s->nw) % s->nw;
                double dx = wrap_dx(s, xl - (m + 0.5) * s->sw), dy = p[2 * i + 1] - yw;
                double g = sqrt(dx * dx + dy * dy) - 1.0;
                if (g < best) best = g;
            }
        } else if (s->walls == EDMD_WALL_BOUNCE) {
            double g = (0.5 * s->H - fabs(p[2 * i + 1])) - 0.5;
            if (g < best) best = g;
        }
    }
    free(p);
    return best;
}

int edmd_abi_version(void) { return EDMD_ABI_VERSION; }
int edmd_stats_size(void) { return (int)sizeof(edmd_stats_t); }
int edmd_acc_fields(void) { return EDMD_ACC_FIELDS; }

int edmd_wall_model(const char *name) {
    static const char *const names[EDMD_WALL_MODELS] = {"rough", "bounce-back", "periodic"};
    for (int i = 0; i < EDMD_WALL_MODELS; i++)
        if (name && strcmp(name, names[i]) == 0) return i;
    return -1;
}

const char *edmd_error_message(int code) {
    switch (code) {
    case EDMD_OK: return "ok";
    case EDMD_MAX_EVENTS: return "stopped at the event budget";
    case EDMD_ERR_ALLOC: return "out of memory";
    case EDMD_ERR_ARGS:
        return "invalid arguments (box, restitution, tc, or a disk outside the channel)";
    case EDMD_ERR_OVERLAP: return "the initial configuration has overlapping disks";
    case EDMD_ERR_ESCAPED: return "a disk left the channel through a wall";
    case EDMD_ERR_NAN: return "a velocity became NaN or infinite";
    case EDMD_ERR_ORDER:
        return "the event queue gave an event out of order (internal error)";
    case EDMD_ERR_STUCK:
        return "time stopped advancing: over 100 N + 1000 events in a row at one time "
               "(internal error: please report the scene and seed)";
    default: return "unknown error";
    }
}
