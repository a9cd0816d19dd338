/* flight.c: cells, free flight, the cubic and quartic roots of the contact times,
 * and the prediction of each disk's next event.
 * Part of the one translation unit edmd.c (it #includes the parts in order, so that
 * the compiler inlines across them as before); not compiled on its own. */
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

/* the earliest pair event found so far: absolute time and partner (-1: none) */
typedef struct {
    double t;
    int j;
} near_t;

/* Pair events of disk i (state a at s->t) with the disks of one cell (each advanced lazily):
 * the earliest contact before e.t, if any. sx: what minimum imaging adds to x_i - x_j for
 * every disk of that cell (0 or -+L: the cell's column wrapped round the box), or NAN to
 * image each pair by itself (boxes too narrow for a column to tell, see column_shift).
 * A pair whose contact cannot come before e.t is skipped before the square root: the root
 * c / (-b + sqrt(disc)) is at least c / (-2 b), so when c (1 - 1e-9) >= -2 b R (R = e.t - t)
 * the root, as computed in floating point (within a few ulp), is >= R and the test
 * t + dt < e.t would fail anyway; skipping it changes no result, bit for bit. */
static inline near_t scan_cell(const edmd_t *s, int i, kin_t a, double sx, int cell, near_t e) {
    const double t = s->t, U = s->U, hg = 0.5 * s->g, g = s->g;
    const disk_t *d = s->d;
    for (int j = s->head[cell]; j >= 0; j = d[j].next) {
        if (j == i) continue;
        double dtj = t - d[j].tl;
        double bx = d[j].x + (d[j].vx - U + hg * dtj) * dtj, by = d[j].y + d[j].vy * dtj;
        double dx = a.x - bx;
        dx = (sx == sx) ? dx + sx : wrap_dx(s, dx);
        double dy = wrap_dy(s, a.y - by);
        double dvx = a.vx - (d[j].vx + g * dtj), dvy = a.vy - d[j].vy;
        double b = dx * dvx + dy * dvy;
        double c = dx * dx + dy * dy - 1.0, dt;
        /* one branch for the two tests (approaching; cannot be later than the best so far),
         * evaluated without short-circuit: each alone is a coin toss to the predictor */
        if (!((b < 0.0) & (c * (1.0 - 1e-9) < -2.0 * b * (e.t - t)))) continue;
        if (c <= 0.0) {
            dt = 0.0; /* round-off overlap while approaching: collide now */
        } else {
            double v2 = dvx * dvx + dvy * dvy, disc = b * b - v2 * c;
            if (disc <= 0.0) continue;
            dt = c / (-b + sqrt(disc)); /* smaller root, stable form */
        }
        if (t + dt < e.t) e = (near_t){t + dt, j};
    }
    return e;
}

/* What minimum imaging adds to x_i - x_j for a disk j in column col, i in column cx: -L if col
 * is cx + 1 wrapped round the right edge, +L if cx - 1 round the left, else 0. Exact only when
 * the box is at least 5 columns wide (then every pair of adjacent columns is less than L / 2
 * apart unwrapped, more than L / 2 wrapped); NAN otherwise (scan_cell images each pair). */
static inline double column_shift(const edmd_t *s, int cx, int col) {
    if (s->nx < 5) return NAN;
    if (col == cx) return 0.0;
    if (cx == s->nx - 1 && col == 0) return -s->L;
    if (cx == 0 && col == s->nx - 1) return s->L;
    return 0.0;
}

/* the pair event found, as an event (EV_NONE if none) */
static inline event_t pair_event(const edmd_t *s, near_t e) {
    if (e.j < 0) return (event_t){e.t, EV_NONE, -1, 0};
    return (event_t){e.t, EV_PAIR, e.j, s->d[e.j].count};
}

/* how far the lab frame is ahead of the moving frame at time t (not wrapped) */
static inline double frame_shift(const edmd_t *s, double t) {
    return s->U != 0.0 ? s->U * (t - s->tf) : 0.0;
}

/* that shift wrapped into [0, L): the offset lab_x takes */
static inline double lab_offset(const edmd_t *s, double t) { return wrap_x(s, frame_shift(s, t)); }

/* lab x of a frame position x, given the shift wrapped into [0, L) (lab_offset) */
static inline double lab_x(const edmd_t *s, double x, double off) {
    return s->U == 0.0 ? x : wrap_x(s, x + off);
}

/* rough-wall disks in reach of disk i (in a wall row) up to time T ahead. The wall disks are
 * fixed in the lab: in the moving frame they sweep -U T while the disk stays in its cell, so
 * the cell's range is widened by that (in the lab, by U T ahead). */
static void scan_wall_disks(const edmd_t *s, int i, int cx, int cy, double T, event_t *e) {
    if (e->t - s->t < T) T = e->t - s->t;
    double off = lab_offset(s, s->t);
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
    double tcell = next_crossing(s, i);
    int cells[9], nc = neighbour_cells(s, s->d[i].cell, cells), cx = s->d[i].cell % s->nx;
    /* start every neighbour cell's first load at once: at large N each is a cache miss, and
     * walking the lists one after the other would wait for them in series */
    for (int k = 0; k < nc; k++) {
        int j = s->head[cells[k]];
        if (j >= 0) PREFETCH(&s->d[j]);
    }
    kin_t a = kin_now(s, i);
    near_t e = {INFINITY, -1};
    for (int k = 0; k < nc; k++)
        e = scan_cell(s, i, a, column_shift(s, cx, cells[k] % s->nx), cells[k], e);
    event_t ev = pair_event(s, e);
    scan_walls(s, i, tcell, &ev);
    s->q[i].ev = ev;
    set_key(s, i);
}

/* after a cell crossing: keep the collision already predicted (still exact unless its partner
 * collided since), add the cells that just came into the 3x3 neighbourhood, and the walls */
static void predict_after_crossing(edmd_t *s, int i, int dir) {
    event_t ev = s->q[i].ev;
    if (s->nx < 3 || s->ny < 3 || ev.type == EV_WALLDISK ||
        (ev.type == EV_PAIR && s->d[ev.partner].count != ev.pcount)) {
        predict(s, i);
        return;
    }
    double tcell = next_crossing(s, i);
    int c = s->d[i].cell, cx = c % s->nx, cy = c / s->nx;
    kin_t a = kin_now(s, i);
    /* the pair event kept, if it is one (a kept flat-wall bounce stays unless a pair comes
     * before it; rough-wall disks are scanned afresh below) */
    near_t e = {ev.t, ev.type == EV_PAIR ? ev.partner : -1};
    if (dir == DIR_XP || dir == DIR_XM) {
        int col = (cx + (dir == DIR_XP ? 1 : -1) + s->nx) % s->nx;
        double sx = column_shift(s, cx, col);
        for (int oy = -1; oy <= 1; oy++) {
            int ry = row_index(s, cy + oy);
            if (ry >= 0) e = scan_cell(s, i, a, sx, ry * s->nx + col, e);
        }
    } else {
        int ry = row_index(s, cy + (dir == DIR_YP ? 1 : -1));
        if (ry >= 0)
            for (int ox = -1; ox <= 1; ox++) {
                int col = (cx + ox + s->nx) % s->nx;
                e = scan_cell(s, i, a, column_shift(s, cx, col), ry * s->nx + col, e);
            }
    }
    if (e.j != (ev.type == EV_PAIR ? ev.partner : -1) || e.t != ev.t) ev = pair_event(s, e);
    if (s->walls == EDMD_WALL_ROUGH) scan_walls(s, i, tcell, &ev);
    s->q[i].ev = ev;
    set_key(s, i);
}
