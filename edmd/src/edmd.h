/*
 * edmd: event-driven molecular dynamics of smooth inelastic hard disks in a gravity-driven
 * channel (MODEL.md section 6). Pure C11, no global state, no I/O: the Python binding in
 * edmd/_core.py owns files, sampling and checkpoints.
 *
 * Units: disk diameter 1, mass 1. Gravity g along +x; x periodic on [0, L).
 * y in [-H/2, H/2]: walls (EDMD_WALL_ROUGH: fixed disks of diameter 1 centred on y = +-H/2 at
 * spacing L/ceil(L) <= 1; EDMD_WALL_BOUNCE: flat walls at y = +-H/2, v -> -v on contact) or
 * periodic (EDMD_WALL_PERIODIC).
 *
 * Free flight between events is exact: x(t) = x + vx t + g t^2/2, y(t) = y + vy t.
 * Pair collisions: relative motion is free (both disks fall alike), so the contact time is the
 * root of a quadratic. Wall-disk collisions: the fixed disk does not fall, so the contact time is
 * the first root of a quartic, searched only up to the particle's next cell crossing.
 * Events: one per particle (its earliest), kept in a ladder queue (O(1) amortized updates);
 * an event with a partner carries the partner's collision count at prediction, and is discarded
 * as stale when popped if that count changed. Cells of side >= 1 with cell-crossing events.
 * Moving frame (edmd_set_frame): the cells, and so the cell crossings, may move along x with a
 * velocity U chosen from the state (the median vx): in a plug flow most disks then cross no
 * cell boundary along x. The physics is the same in every frame (the rough wall's disks are
 * fixed in the lab, and are found there); velocities are always lab velocities.
 * Inelastic collapse: TC model (a collision is elastic if either partner collided less than tc
 * ago). Round-off overlaps: an overlapping pair that approaches collides at once.
 */
#ifndef EDMD_H
#define EDMD_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Bumped whenever a struct, an enum or a signature below changes: the binding (edmd/_core.py)
 * refuses a library of another version. */
#define EDMD_ABI_VERSION 5

enum { EDMD_WALL_ROUGH = 0, EDMD_WALL_BOUNCE = 1, EDMD_WALL_PERIODIC = 2, EDMD_WALL_MODELS = 3 };

enum {
    EDMD_OK = 0,
    EDMD_MAX_EVENTS = 1,       /* edmd_run stopped at the event budget */
    EDMD_ERR_ALLOC = -1,
    EDMD_ERR_ARGS = -2,
    EDMD_ERR_OVERLAP = -3,     /* initial configuration overlaps */
    EDMD_ERR_ESCAPED = -4,     /* a disk left the channel (should never happen) */
    EDMD_ERR_NAN = -5,
    EDMD_ERR_ORDER = -6,       /* edmd_check_order: an event came out of the queue too early */
    EDMD_ERR_STUCK = -7        /* time stopped: over 100 n + 1000 events in a row at one time
                                * (an event that changes nothing predicted again; a bug) */
};

/* Statistics accumulated since creation or the last edmd_reset_stats. */
typedef struct {
    double events;          /* all processed events, including stale ones */
    double stale;           /* events discarded as stale */
    double pair_collisions;
    double wall_collisions; /* wall disks or flat walls */
    double cell_crossings;  /* all cell crossings, along x and along y */
    double cell_crossings_y; /* those along y (across the flow) */
    double tc_elastic;      /* pair collisions made elastic by the TC guard */
    double virial;          /* sum over pair collisions of r_ij . dp_i  (units m d^2/t) */
    double wall_impulse;    /* sum over wall collisions of |dp_y| (both walls) */
    double dissipated;      /* kinetic energy lost in collisions */
    double since;           /* simulation time when the accumulation started */
} edmd_stats_t;

typedef struct edmd edmd_t;

/* Create a simulation. pos, vel: 2n doubles (x0, y0, x1, y1, ...), y measured from the
 * channel centre. t0: initial time. gravity >= 0 (along +x). Returns NULL and sets *err on failure. */
edmd_t *edmd_create(int n, double L, double H, int walls, double restitution, double gravity,
                    double tc, const double *pos, const double *vel, double t0, int *err);
void edmd_destroy(edmd_t *s);

/* Process events up to time t_stop (events at t > t_stop are left) or until max_events
 * events have been processed (max_events <= 0: no limit). */
int edmd_run(edmd_t *s, double t_stop, int64_t max_events);

double edmd_time(const edmd_t *s);
int edmd_count(const edmd_t *s);

/* Positions and velocities extrapolated to time t >= edmd_time (state is not modified).
 * x is wrapped into [0, L). */
void edmd_state(const edmd_t *s, double t, double *pos, double *vel);

/* Move every disk to time t (>= current time), then rebuild all events from scratch. The run
 * continues bit for bit as a run restored at t from the synchronized state would. */
int edmd_synchronize(edmd_t *s, double t);

/* Moving frame: with interval > 0 the cells move along x with the median vx of the disks,
 * chosen afresh now and at every multiple of interval in time (each a synchronize: every disk
 * moved to that time and every event rebuilt); interval = 0: the lab frame (the default).
 * Positions and velocities in and out are lab values in every case. EDMD_ERR_ARGS for an
 * interval that is negative or not finite. */
int edmd_set_frame(edmd_t *s, double interval);
double edmd_frame_velocity(const edmd_t *s); /* U: cells move at U along x */

/* Time of each disk's last collision (TC model); get/set for checkpoints. */
void edmd_get_last_collision(const edmd_t *s, double *t_last);
void edmd_set_last_collision(edmd_t *s, const double *t_last);

void edmd_get_stats(const edmd_t *s, edmd_stats_t *out);
void edmd_reset_stats(edmd_t *s);

/* Per-bin accumulators across y, for measuring constitutive relations: nbin equal bins over
 * [-H/2, H/2]; for each bin, summed since edmd_set_bins: the collisional flux of x- and
 * y-momentum across y times the bin height (divide by L h dt for the stress), the energy
 * dissipated and the number of pair collisions whose contact point lies in the bin. */
enum { EDMD_ACC_FLUX_XY = 0, EDMD_ACC_FLUX_YY, EDMD_ACC_DISSIPATION, EDMD_ACC_COLLISIONS,
       EDMD_ACC_FIELDS };
int edmd_set_bins(edmd_t *s, int nbin);            /* (re)start; 0 turns them off */
void edmd_get_bins(const edmd_t *s, double *out);  /* nbin x EDMD_ACC_FIELDS doubles */

/* Smallest pair distance (and wall-disk distance) minus the diameter, over all neighbours, at
 * time t >= edmd_time: negative means overlap; NaN if memory for it could not be had. */
double edmd_min_gap(const edmd_t *s, double t);

/* The binding's checks on load: the ABI version, sizeof(edmd_stats_t), EDMD_ACC_FIELDS; the
 * wall model of a name ("rough", "bounce-back", "periodic"; -1 for an unknown name) and the
 * message of an error code (never NULL). */
int edmd_abi_version(void);
int edmd_stats_size(void);
int edmd_acc_fields(void);
int edmd_wall_model(const char *name);
const char *edmd_error_message(int code);

/* For tests of the event queue: with on != 0, edmd_run checks at every event, by a scan of all
 * disks, that the disk it pops has the smallest (key, index), as a binary heap would give, and
 * stops with EDMD_ERR_ORDER otherwise. O(n) per event. */
void edmd_check_order(edmd_t *s, int on);

/* For tests of the contact-time roots against an independent method: the real roots of
 * t^3 + a t^2 + b t + c, sorted, into r (returns how many), and the first time in (0, T] at
 * which a disk at offset (Dx, Dy) from a fixed wall disk, moving at (vx, vy) and falling with
 * g along x, touches it (f(t) = |D + v t + g t^2 e_x / 2|^2 - 1 falls through 0; 0 if
 * overlapping and approaching; infinity if none). The very functions the engine uses. */
int edmd_cubic_roots(double a, double b, double c, double r[3]);
double edmd_quartic_first_root(double Dx, double Dy, double vx, double vy, double g, double T);

#ifdef __cplusplus
}
#endif
#endif
