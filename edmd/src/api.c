/* api.c: setup, state, moving frame, accumulators, checks: the rest of the API
 * of edmd.h.
 * Part of the one translation unit edmd.c (it #includes the parts in order, so that
 * the compiler inlines across them as before); not compiled on its own. */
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
    double off = lab_offset(s, t); /* as the wall-disk search takes it */
    double best = INFINITY;
    for (int i = 0; i < s->n; i++) {
        int cells[9], nc = neighbour_cells(s, cell_of(s, p[2 * i], p[2 * i + 1]), cells);
        for (int k = 0; k < nc; k++) {
            for (int j = s->head[cells[k]]; j >= 0; j = s->d[j].next) {
                if (j <= i) continue;
                double dx = wrap_dx(s, p[2 * i] - p[2 * j]);
                double dy = wrap_dy(s, p[2 * i + 1] - p[2 * j + 1]);
                double g = sqrt(dx * dx + dy * dy) - 1.0;
                if (g < best) best = g;
            }
        }
        if (s->walls == EDMD_WALL_ROUGH) {
            double yw = p[2 * i + 1] > 0 ? 0.5 * s->H : -0.5 * s->H;
            double xl = lab_x(s, p[2 * i], off); /* the wall's frame */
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

int edmd_cubic_roots(double a, double b, double c, double r[3]) { return cubic_roots(a, b, c, r); }
double edmd_quartic_first_root(double Dx, double Dy, double vx, double vy, double g, double T) {
    return quartic_first_root(Dx, Dy, vx, vy, g, T);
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

