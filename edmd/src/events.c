/* events.c: event processing (collisions, wall bounces, cell crossings) and the
 * event loop edmd_run.
 * Part of the one translation unit edmd.c (it #includes the parts in order, so that
 * the compiler inlines across them as before); not compiled on its own. */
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
    double dx = wrap_dx(s, lab_x(s, s->d[i].x, lab_offset(s, s->t)) - xk), dy = s->d[i].y - yk;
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
        s->st.cell_crossings_y += 1.0;
        cy++;
        if (cy == s->ny) {
            if (s->walls != EDMD_WALL_PERIODIC) return EDMD_ERR_ESCAPED;
            cy = 0;
            s->d[i].y -= s->H;
        }
        break;
    default: /* DIR_YM */
        s->st.cell_crossings_y += 1.0;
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
#ifdef EDMD_TIMERS
    double t0 = EDMD_STAMP();
#endif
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
            EDMD_TIME(s, TIM_REFRAME, t0);
            continue;
        }
        if (t > s->t)
            s->same_t = 0;
        else if (++s->same_t > 100 * (int64_t)s->n + 1000)
            return EDMD_ERR_STUCK; /* (before the event is taken: the state stays consistent) */
        q_consume(s);
        EDMD_TIME(s, TIM_POP, t0);
        if (t > s->t) s->t = t; /* never go back in time (round-off) */
        done++;
        s->st.events += 1.0;
        if (s->q[i].tcross <= s->q[i].ev.t) {
            int dir = s->q[i].dcross;
            int rc = cross_cell(s, i, dir);
            if (rc != EDMD_OK) return rc;
            predict_after_crossing(s, i, dir);
            EDMD_TIME(s, TIM_CROSS, t0);
            continue;
        }
        event_t e = s->q[i].ev;
        switch (e.type) {
        case EV_PAIR:
            if (s->d[e.partner].count != e.pcount) {
                s->st.stale += 1.0;
                predict(s, i);
                EDMD_TIME(s, TIM_STALE, t0);
                break;
            }
            if (s->qdeep) q_prefetch_around(s, s->d[e.partner].cell); /* for its prediction */
            collide_pair(s, i, e.partner);
            predict(s, i);
            predict(s, e.partner);
            EDMD_TIME(s, TIM_PAIR, t0);
            break;
        case EV_WALLDISK:
            collide_walldisk(s, i, e.partner);
            predict(s, i);
            EDMD_TIME(s, TIM_WALL, t0);
            break;
        case EV_BOUNCE:
            bounce(s, i);
            predict(s, i);
            EDMD_TIME(s, TIM_WALL, t0);
            break;
        default:
            predict(s, i);
            EDMD_TIME(s, TIM_OTHER, t0);
            break;
        }
        if (!isfinite(s->d[i].vx) || !isfinite(s->d[i].vy)) return EDMD_ERR_NAN;
        if (s->qerr) return s->qerr;
    }
    return (max_events > 0 && done >= max_events) ? EDMD_MAX_EVENTS : EDMD_OK;
}

#ifdef EDMD_TIMERS
/* timer build only: ticks (rdtsc, or ns elsewhere) and counts per kind, TIM_* order */
int edmd_timers(const edmd_t *s, double *ticks, double *counts) {
    for (int k = 0; k < EDMD_NTIMERS; k++) {
        ticks[k] = s->tim[k];
        counts[k] = s->ntim[k];
    }
    return EDMD_NTIMERS;
}
#endif
