/* queue.c: the event queue (ladder queue with lazy deletion) and its prefetching.
 * Part of the one translation unit edmd.c (it #includes the parts in order, so that
 * the compiler inlines across them as before); not compiled on its own. */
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
    int cells[9], nc = neighbour_cells(s, c, cells);
    for (int k = 0; k < nc; k++) {
        int j = s->head[cells[k]];
        if (j >= 0) PREFETCH(&s->d[j]);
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

