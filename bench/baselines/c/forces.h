/* What every plain-C baseline of a time scheme shares: the packed problem, the
 * excitation, the choc forces (fluid film, boundary layer, dry contact), one evaluation
 * of the accelerations and the archive ring.
 *
 * Benchmark baselines only (bench/scheme_reference_bench.py and bench/kernel_bench.py
 * compile them with the system compiler and load them with ctypes). The same algorithm
 * as engine/numerics/forces.py and evaluation.py — same data layout (ProblemArrays),
 * same operations in the same order — written the way a C programmer would write it.
 * Every function is static: each scheme's .c file includes this header and is compiled
 * into a library of its own.
 *
 * Diagonal generalized matrices; every obstacle type; fluid film, boundary layer, dry
 * contact and Coulomb friction (stick and slip, static and dynamic coefficients); the
 * FLAMBAGE and ANTI_SISM links (engine/numerics/links/).
 */
#ifndef RESSORT_REFERENCE_FORCES_H
#define RESSORT_REFERENCE_FORCES_H

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* every helper is static (one copy per scheme library); not every scheme uses each */
#define HELPER static __attribute__((unused))

enum { PLAN_Y, PLAN_Z, CERCLE, BI_PLAN_Y, BI_PLAN_Z, BI_CERCLE };
enum { PROL_CONSTANT, PROL_LINEAIRE, PROL_EXCLU };
enum { E_KIND, E_START, E_STOP, E_LEFT, E_RIGHT, N_EXC };
enum { F_TYPE, F_TWO_NODES, F_FLUID, F_FRICTION, F_NODE2_MOVES, F_LAW, N_FLAGS };
enum { LAW_CHOC, LAW_FLAMBAGE, LAW_ANTI_SISM };
enum { P_JEU, P_DIST1, P_DIST2, P_SIGN_Y, P_SIGN_Z, P_KN, P_CN, P_KT, P_CT, P_MU,
       P_ALPHA, P_BETA, P_CHI, P_DELTA, P_MU_STAT, P_CRUSH_INIT, P_FNOR_CRIT, P_FNOR_POST,
       P_KN_POST, P_K1, P_K2, P_FY, P_C, P_EXPONENT, P_XMAX, N_PARAMS };
enum { S_IN_LAYER, S_LAYER, S_STICK, S_ANCHOR, S_VT_PREV = 6, S_PRELOAD = 8, S_CRUSH = 10,
       N_STATE = 11 };
/* archive columns of a choc (layout.O_*) */
enum { O_FORCE_NORMAL, O_DISTANCE, O_VELOCITY_NORMAL, O_FORCE_LOCAL, O_FORCE_TANG = 6,
       O_VELOCITY_TANG = 8, O_POSITION_1 = 10, O_POSITION_2 = 13, O_STICK = 16,
       O_CONTACT = 17, O_CRUSH = 18, N_OUT = 19 };
#define SLIDE_VELOCITY_MIN 1.0e-6  /* layout.SLIDE_VELOCITY_MIN */

enum { STATUS_OK, STATUS_DIVERGED, STATUS_OUT_OF_RANGE, STATUS_NON_FINITE,
       STATUS_STEP_TOO_SMALL = 10, STATUS_UNSUPPORTED = -1, STATUS_NO_MEMORY = -2 };
/* the schemes' extra arrays (engine/numerics/schemes/codes.py): coef rows, real and
 * integer parameters */
enum { C_MASS, C_STIFF, C_DAMP, C_OMEGA2, N_COEF };
enum { R_A0 = 0, R_DTMAX = 8, R_DTMIN, R_CMP, R_CDP, R_NPER, R_DTARCH, R_TFIN, R_TOL,
       N_REAL };
enum { I_PATH, I_NRMAX, I_VMIN_MAXI, I_ORDER1, I_SLOTS, I_RK54, I_CAP, N_INT = 8 };
enum { NEWMARK_DIAG_MODAL, NEWMARK_DIAG_MATRIX, NEWMARK_FULL };
/* counts[] written by every scheme entry point */
enum { K_STEPS, K_REJECTED, K_EVALUATIONS, K_ROWS, N_COUNTS };

typedef struct {
    int n, nc, ne;
    const double *diag;      /* (3, n): mass, stiffness, damping */
    const int64_t *exc_table;
    const double *exc_coef, *exc_vectors, *exc_x, *exc_y;
    const int64_t *flags;
    const double *params, *modes, *geometry, *shape;
} Problem;

/* The arguments every scheme entry point takes, in this order (the harness passes them
 * so): the packed problem, its scalars, the scheme's extra arrays (setup.prepare; empty
 * for EULER), the state (q, v, a: in/out), the archive ring, and counts (out): accepted
 * steps, rejected attempts, evaluations of the accelerations. */
#define SCHEME_ARGS                                                                        \
    int n, int nc, int ne, const double *diag, const int64_t *exc_table,                   \
    const double *exc_coef, const double *exc_vectors, const double *exc_x,               \
    const double *exc_y, const int64_t *flags, const double *params, const double *modes, \
    const double *geometry, const double *shape, double t0, double dt, int64_t n_steps,   \
    int64_t archive_every, int64_t nmax_iter, double resi_rela, const double *coef,       \
    const double *mats, const double *rparams, const int64_t *iparams, double *q,         \
    double *v, double *a, int64_t capacity, double *out_t, int64_t *out_order,            \
    double *out_dt, double *out_q, double *out_v, double *out_a, double *out_choc,        \
    int64_t *counts
#define SCHEME_PROBLEM {n, nc, ne, diag, exc_table, exc_coef, exc_vectors, exc_x, exc_y, \
                        flags, params, modes, geometry, shape}
#define SCHEME_ARCHIVE {capacity, 0, out_t, out_order, out_dt, out_q, out_v, out_a, out_choc}

/* 0, or STATUS_UNSUPPORTED for a problem these baselines do not write: none left since
 * friction is written (full matrices never reach them: the harness refuses those). */
HELPER int check_problem(const Problem *p)
{
    (void)p;
    return 0;
}

HELPER int has_fluid(const Problem *p)
{
    for (int i = 0; i < p->nc; i++)
        if (p->flags[i * N_FLAGS + F_FLUID] == 1) return 1;
    return 0;
}

HELPER double interpolate(const double *x, const double *y, int64_t m, int64_t left,
                          int64_t right, double t, int *defined)
{
    int64_t last = m - 1, lo = 0, hi = last;
    double slack = 1.0e-10 * fmax(fmax(fabs(x[last] - x[0]), fabs(x[last])), fabs(x[0]));
    *defined = 1;
    if (t < x[0]) {
        if (left == PROL_EXCLU) {
            if (x[0] - t <= slack) return y[0];
            *defined = 0;
            return 0.0;
        }
        if (left == PROL_CONSTANT || m == 1) return y[0];
        return y[0] + (t - x[0]) * (y[1] - y[0]) / (x[1] - x[0]);
    }
    if (t > x[last]) {
        if (right == PROL_EXCLU) {
            if (t - x[last] <= slack) return y[last];
            *defined = 0;
            return 0.0;
        }
        if (right == PROL_CONSTANT || m == 1) return y[last];
        return y[last] + (t - x[last]) * (y[last] - y[last - 1]) / (x[last] - x[last - 1]);
    }
    if (m == 1) return y[0];
    while (hi - lo > 1) {
        int64_t mid = (lo + hi) / 2;
        if (x[mid] <= t) lo = mid; else hi = mid;
    }
    return y[lo] + (t - x[lo]) * (y[lo + 1] - y[lo]) / (x[lo + 1] - x[lo]);
}

/* f_ext(t); returns the index of an excitation out of its range, or -1. */
HELPER int excitation(const Problem *p, double t, double *fext)
{
    for (int j = 0; j < p->n; j++) fext[j] = 0.0;
    for (int e = 0; e < p->ne; e++) {
        const int64_t *row = p->exc_table + e * N_EXC;
        double g = p->exc_coef[e];
        if (row[E_KIND] == 1) {
            int defined;
            double value = interpolate(p->exc_x + row[E_START], p->exc_y + row[E_START],
                                       row[E_STOP] - row[E_START], row[E_LEFT],
                                       row[E_RIGHT], t, &defined);
            if (!defined) return e;
            g = g * value;
        }
        for (int j = 0; j < p->n; j++) fext[j] += g * p->exc_vectors[e * p->n + j];
    }
    return -1;
}

/* Local kinematics of choc i: pos1, pos2, rel, vel, acc (each 3). */
HELPER void kinematics(const Problem *p, int i, const double *q, const double *v,
                       const double *a, int with_acc, double kin[5][3])
{
    int n = p->n;
    int two = p->flags[i * N_FLAGS + F_TWO_NODES] == 1;
    int moves2 = p->flags[i * N_FLAGS + F_NODE2_MOVES] == 1;
    const double *g = p->geometry + i * 18;
    double glob[5][3] = {{0}};
    for (int c = 0; c < 3; c++) {
        const double *f1 = p->modes + ((i * 2 + 0) * 3 + c) * n;
        const double *f2 = p->modes + ((i * 2 + 1) * 3 + c) * n;
        double u1 = 0.0, w1 = 0.0, b1 = 0.0, u2 = 0.0, w2 = 0.0, b2 = 0.0;
        for (int j = 0; j < n; j++) {
            u1 += f1[j] * q[j];
            w1 += f1[j] * v[j];
            if (with_acc) b1 += f1[j] * a[j];
        }
        if (moves2)
            for (int j = 0; j < n; j++) {
                u2 += f2[j] * q[j];
                w2 += f2[j] * v[j];
                if (with_acc) b2 += f2[j] * a[j];
            }
        glob[0][c] = (g[3 * 3 + c] + u1) - g[5 * 3 + c];
        if (two) glob[1][c] = (g[4 * 3 + c] + u2) - g[5 * 3 + c];
        glob[3][c] = w1 - w2;
        glob[4][c] = b1 - b2;
    }
    for (int k = 0; k < 3; k++) {
        double p0 = g[k * 3], p1 = g[k * 3 + 1], p2 = g[k * 3 + 2];
        double x1 = p0 * glob[0][0] + p1 * glob[0][1] + p2 * glob[0][2];
        double x2 = two ? p0 * glob[1][0] + p1 * glob[1][1] + p2 * glob[1][2] : 0.0;
        kin[0][k] = x1;
        kin[1][k] = x2;
        kin[2][k] = two ? x1 - x2 : x1;
        kin[3][k] = p0 * glob[3][0] + p1 * glob[3][1] + p2 * glob[3][2];
        kin[4][k] = p0 * glob[4][0] + p1 * glob[4][1] + p2 * glob[4][2];
    }
}

HELPER double distance(int64_t kind, double y1, double z1, double y2, double z2,
                       const double *prm, double *cs, double *sn)
{
    double r, dy, dz;
    switch (kind) {
    case PLAN_Y: *cs = y1 < 0.0 ? 1.0 : -1.0; *sn = 0.0; return prm[P_JEU] - fabs(y1);
    case PLAN_Z: *cs = 0.0; *sn = z1 < 0.0 ? 1.0 : -1.0; return prm[P_JEU] - fabs(z1);
    case CERCLE:
        r = sqrt(y1 * y1 + z1 * z1);
        if (r == 0.0) { *cs = -1.0; *sn = 0.0; return prm[P_JEU]; }
        *cs = -y1 / r; *sn = -z1 / r; return prm[P_JEU] - r;
    case BI_PLAN_Y:
        *cs = -prm[P_SIGN_Y]; *sn = 0.0;
        return (y2 - y1) * prm[P_SIGN_Y] - prm[P_DIST1] - prm[P_DIST2];
    case BI_PLAN_Z:
        *cs = 0.0; *sn = -prm[P_SIGN_Z];
        return (z2 - z1) * prm[P_SIGN_Z] - prm[P_DIST1] - prm[P_DIST2];
    default:
        dy = y1 - y2; dz = z1 - z2; r = sqrt(dy * dy + dz * dz);
        if (r == 0.0) { *cs = 1.0; *sn = 0.0; return -prm[P_DIST1] - prm[P_DIST2]; }
        *cs = dy / r; *sn = dz / r; return r - prm[P_DIST1] - prm[P_DIST2];
    }
}

HELPER double weight(double d, double layer)
{
    if (d >= layer) return 1.0;
    if (d <= 0.5 * layer) return 0.0;
    return (d - 0.5 * layer) / (0.5 * layer);
}

HELPER double contact(double gap, double vn, double kn, double cn)
{
    double force = -kn * gap - cn * vn;
    return force > 0.0 ? force : 0.0;
}

HELPER void add_force(const Problem *p, int i, double fx, double fy, double fz, double *r)
{
    int n = p->n;
    const double *g = p->geometry + i * 18;
    const double *m1 = p->modes + (i * 2) * 3 * n, *m2 = m1 + 3 * n;
    double gx = g[0] * fx + g[3] * fy + g[6] * fz;
    double gy = g[1] * fx + g[4] * fy + g[7] * fz;
    double gz = g[2] * fx + g[5] * fy + g[8] * fz;
    for (int j = 0; j < n; j++) r[j] += m1[j] * gx + m1[n + j] * gy + m1[2 * n + j] * gz;
    if (p->flags[i * N_FLAGS + F_NODE2_MOVES] == 1)
        for (int j = 0; j < n; j++)
            r[j] += m2[j] * (-gx) + m2[n + j] * (-gy) + m2[2 * n + j] * (-gz);
}

/* Coulomb friction with stick and slip (forces.py friction_force): the tangential
 * force (ft1, ft2) along t1 = (0, -sin, cos) and t2 = local x; trial row written. */
HELPER void friction(double fn, const double *prm, const double *rel, const double *vel,
                     double cs, double sn, const double *st, double *tr, double *ft1,
                     double *ft2)
{
    double vt1 = -sn * vel[1] + cs * vel[2];
    double vt2 = vel[0];
    double speed = sqrt(vt1 * vt1 + vt2 * vt2);
    int reversal = vt1 * st[S_VT_PREV] + vt2 * st[S_VT_PREV + 1] < 0.0;
    double limit = prm[P_MU] * fn;  /* the sliding force; the stick threshold: P_MU_STAT */
    int sticking = st[S_STICK] == 1.0;
    int sliding = !sticking && speed > SLIDE_VELOCITY_MIN && !reversal;
    double f1 = 0.0, f2 = 0.0;
    if (!sliding) {
        double dx = rel[0] - st[S_ANCHOR];
        double dy = rel[1] - st[S_ANCHOR + 1];
        double dz = rel[2] - st[S_ANCHOR + 2];
        double dt1 = -sn * dy + cs * dz;
        double dt2 = dx;
        f1 = st[S_PRELOAD] - prm[P_KT] * dt1 - prm[P_CT] * vt1;
        f2 = st[S_PRELOAD + 1] - prm[P_KT] * dt2 - prm[P_CT] * vt2;
        if (sqrt(f1 * f1 + f2 * f2) <= prm[P_MU_STAT] * fn) {
            tr[S_STICK] = 1.0;
            for (int k = 0; k < 3; k++) tr[S_ANCHOR + k] = st[S_ANCHOR + k];
            tr[S_PRELOAD] = st[S_PRELOAD];
            tr[S_PRELOAD + 1] = st[S_PRELOAD + 1];
        } else {
            sliding = 1;
        }
    }
    if (sliding) {
        if (speed > 0.0) {
            f1 = -limit * vt1 / speed;
            f2 = -limit * vt2 / speed;
        } else {
            f1 = 0.0;
            f2 = 0.0;
        }
        tr[S_STICK] = 0.0;
        for (int k = 0; k < 3; k++) tr[S_ANCHOR + k] = rel[k];
        tr[S_PRELOAD] = f1;
        tr[S_PRELOAD + 1] = f2;
    }
    tr[S_VT_PREV] = vt1;
    tr[S_VT_PREV + 1] = vt2;
    *ft1 = f1;
    *ft2 = f2;
}

/* Initial choc state: outside the boundary layer, anchors at the relative positions. */
HELPER void reset_states(const Problem *p, const double *q, const double *v, double *state)
{
    double kin[5][3];
    for (int i = 0; i < p->nc; i++) {
        kinematics(p, i, q, v, v, 0, kin);
        for (int s = 0; s < N_STATE; s++) state[i * N_STATE + s] = 0.0;
        for (int k = 0; k < 3; k++) state[i * N_STATE + S_ANCHOR + k] = kin[2][k];
        state[i * N_STATE + S_CRUSH] = p->params[i * N_PARAMS + P_CRUSH_INIT];
    }
}

/* FLAMBAGE (links/flambage.py): the normal force for the penetration pen >= 0; the crush
 * updated in place. */
HELPER double flambage(double pen, double vn, const double *prm, double *crush)
{
    double k = prm[P_KN], fc = prm[P_FNOR_CRIT], fp = prm[P_FNOR_POST], kp = prm[P_KN_POST];
    if (*crush <= 0.0) {
        if (pen < 0.0) return 0.0;
        if (pen < fc / k) return k * pen;
        *crush = fc / k - fp / kp;
        if (*crush <= 0.0) *crush = 1.0e-20;
        return fc;
    }
    if (pen < *crush) return 0.0;
    if (vn > 0.0 || pen <= fp / kp + *crush) {
        double f = kp * (pen - *crush);
        return f > 0.0 ? f : 0.0;
    }
    *crush = pen - fp / kp;
    return fp;
}

/* ANTI_SISM (links/anti_sism.py): the device force at elongation d, rate vn. */
HELPER double anti_sism(double d, double vn, const double *prm)
{
    double ratio = prm[P_K1] * d / prm[P_FY];
    double f = -prm[P_K2] * d - (prm[P_K1] - prm[P_K2]) * d / sqrt(1.0 + ratio * ratio);
    if (vn != 0.0)
        f -= prm[P_C] * (vn > 0.0 ? 1.0 : -1.0) * pow(fabs(vn * d / prm[P_XMAX]), prm[P_EXPONENT]);
    return f;
}

/* A FLAMBAGE or ANTI_SISM link (forces.py link_contribution): force into r, archive row. */
HELPER void device_link(const Problem *p, int i, double d, double vn, double cs, double sn,
                        double kin[5][3], double *st, double *tr, double *r, double *o)
{
    const double *prm = p->params + i * N_PARAMS;
    double fn = 0.0;
    int in_contact = 1;
    o[O_CRUSH] = 0.0;
    if (p->flags[i * N_FLAGS + F_LAW] == LAW_FLAMBAGE) {
        double crush = st[S_CRUSH];
        if (d > 0.0) { in_contact = 0; vn = 0.0; }
        else fn = flambage(-d, vn, prm, &crush);
        st[S_CRUSH] = crush;  /* never rolled back */
        tr[S_CRUSH] = crush;
        o[O_CRUSH] = crush;
    } else {
        fn = anti_sism(d, vn, prm);
    }
    tr[S_STICK] = 0.0;
    for (int k = 0; k < 3; k++) tr[S_ANCHOR + k] = kin[2][k];
    tr[S_VT_PREV] = tr[S_VT_PREV + 1] = 0.0;
    tr[S_PRELOAD] = tr[S_PRELOAD + 1] = 0.0;
    double fy = fn * cs, fz = fn * sn;
    if (in_contact) add_force(p, i, 0.0, fy, fz, r);
    o[O_FORCE_NORMAL] = fn;
    o[O_DISTANCE] = d;
    o[O_VELOCITY_NORMAL] = vn;
    o[O_FORCE_LOCAL] = 0.0;
    o[O_FORCE_LOCAL + 1] = fy;
    o[O_FORCE_LOCAL + 2] = fz;
    for (int k = 0; k < 2; k++) { o[O_FORCE_TANG + k] = 0.0; o[O_VELOCITY_TANG + k] = 0.0; }
    for (int k = 0; k < 3; k++) {
        o[O_POSITION_1 + k] = kin[0][k];
        o[O_POSITION_2 + k] = kin[1][k];
    }
    o[O_STICK] = tr[S_STICK];
    o[O_CONTACT] = in_contact ? 1.0 : 0.0;
}

/* ADAPT's acceptance (links/save_slots.py): the reference's save array has 14 slots per
 * link stored slot by slot, and only its first 14 reals reach the accepted state. */
static const int SAVE_SLOT[N_OUT] = {0, -1, 6, -1, -1, -1, 1, 2, 7, 8, 3, 4, 5, 9, 10, 11,
                                     12, -1, 13};
HELPER void copy_saved_slots(int nc, const double *out, double *saved)
{
    for (int i = 0; i < nc; i++)
        for (int k = 0; k < N_OUT; k++)
            if (SAVE_SLOT[k] < 0 || SAVE_SLOT[k] * nc + i < 14)
                saved[i * N_OUT + k] = out[i * N_OUT + k];
}

/* Every choc's generalized force into r (and, for a fluid choc, its added mass into
 * mass and r; fluid forces from a); trial state and archive rows written. */
HELPER void choc_forces(const Problem *p, const double *q, const double *v, const double *a,
                        double *state, double *trial, double *r, double *mass,
                        double *out)
{
    int n = p->n;
    for (int i = 0; i < p->nc; i++) {
        const double *prm = p->params + i * N_PARAMS;
        double *st = state + i * N_STATE;
        double *tr = trial + i * N_STATE;
        int fluid = p->flags[i * N_FLAGS + F_FLUID] == 1;
        double kin[5][3], cs, sn, f_fluid = 0.0, f_contact = 0.0;
        int in_contact = 0;
        kinematics(p, i, q, v, a, fluid, kin);
        double d = distance(p->flags[i * N_FLAGS + F_TYPE], kin[0][1], kin[0][2], kin[1][1],
                            kin[1][2], prm, &cs, &sn);
        double vn = kin[3][1] * cs + kin[3][2] * sn;
        double kn = prm[P_KN];
        memcpy(tr, st, N_STATE * sizeof(double));
        if (p->flags[i * N_FLAGS + F_LAW] != LAW_CHOC) {
            device_link(p, i, d, vn, cs, sn, kin, st, tr, r, out + i * N_OUT);
            continue;
        }
        if (fluid) {
            double an = kin[4][1] * cs + kin[4][2] * sn;
            int in_layer = st[S_IN_LAYER] == 1.0;
            double layer = st[S_LAYER];
            if (d > 0.0) {
                double alpha = prm[P_ALPHA], ratio = vn / d;
                f_fluid = alpha * an / d + prm[P_BETA] * (ratio * ratio)
                          + prm[P_CHI] * vn / (d * d * d) + prm[P_DELTA] * vn * fabs(vn) / d / d;
                if (in_layer) {
                    if (d >= layer) { in_layer = 0; layer = 0.0; }
                } else {
                    layer = kn != 0.0 ? f_fluid / kn : 0.0;
                    if (d <= layer) in_layer = 1;
                }
                double w = weight(d, layer);
                f_fluid = f_fluid * w;
                add_force(p, i, 0.0, f_fluid * cs, f_fluid * sn, r);
                double coef = alpha * w;
                const double *shape = p->shape + i * n;
                for (int j = 0; j < n; j++) {
                    mass[j] = mass[j] - shape[j] * coef / d;
                    r[j] = r[j] - shape[j] * coef * a[j] / d;
                }
            }
            tr[S_IN_LAYER] = in_layer ? 1.0 : 0.0;
            tr[S_LAYER] = in_layer ? layer : 0.0;
            if (d <= layer) {
                in_contact = 1;
                f_contact = contact(d - layer, vn, kn, prm[P_CN]) * (1.0 - weight(d, layer));
            }
        } else if (d <= 0.0) {
            in_contact = 1;
            f_contact = contact(d, vn, kn, prm[P_CN]);
        }
        double fx = 0.0, fy = f_contact * cs, fz = f_contact * sn, ft1 = 0.0, ft2 = 0.0;
        if (in_contact && d <= 0.0 && p->flags[i * N_FLAGS + F_FRICTION] == 1) {
            friction(f_contact, prm, kin[2], kin[3], cs, sn, st, tr, &ft1, &ft2);
            fx = ft2;
            fy = fy - ft1 * sn;
            fz = fz + ft1 * cs;
        } else {  /* out of contact (or no friction): the friction state is reset */
            tr[S_STICK] = 0.0;
            for (int k = 0; k < 3; k++) tr[S_ANCHOR + k] = kin[2][k];
            tr[S_VT_PREV] = tr[S_VT_PREV + 1] = 0.0;
            tr[S_PRELOAD] = tr[S_PRELOAD + 1] = 0.0;
        }
        if (in_contact) add_force(p, i, fx, fy, fz, r);
        double *o = out + i * N_OUT;
        o[O_FORCE_NORMAL] = f_fluid + f_contact;
        o[O_DISTANCE] = d;
        o[O_VELOCITY_NORMAL] = vn;
        o[O_FORCE_LOCAL] = fx;
        o[O_FORCE_LOCAL + 1] = f_fluid * cs + fy;
        o[O_FORCE_LOCAL + 2] = f_fluid * sn + fz;
        o[O_FORCE_TANG] = ft1;
        o[O_FORCE_TANG + 1] = ft2;
        o[O_VELOCITY_TANG] = -sn * kin[3][1] + cs * kin[3][2];
        o[O_VELOCITY_TANG + 1] = kin[3][0];
        for (int k = 0; k < 3; k++) {
            o[O_POSITION_1 + k] = kin[0][k];
            o[O_POSITION_2 + k] = kin[1][k];
        }
        o[O_STICK] = tr[S_STICK];
        o[O_CONTACT] = in_contact ? 1.0 : 0.0;
        o[O_CRUSH] = 0.0;
    }
}

/* One evaluation of the accelerations at (q, v), fluid forces from a, with the diagonal
 * matrices diag (3, n): r and mass are work rows of n. */
HELPER void evaluate(const Problem *p, const double *diag, const double *q, const double *v,
                     const double *a, const double *fext, double *state, double *trial,
                     double *r, double *mass, double *out, double *a_new)
{
    int n = p->n;
    for (int j = 0; j < n; j++) { r[j] = fext[j]; mass[j] = diag[j]; }
    choc_forces(p, q, v, a, state, trial, r, mass, out);
    for (int j = 0; j < n; j++)
        a_new[j] = (r[j] - diag[2 * n + j] * v[j] - diag[n + j] * q[j]) / mass[j];
}

/* The archive: a ring of `capacity` rows, as the driver reuses its buffers. */
typedef struct {
    int64_t capacity, rows;
    double *t;
    int64_t *order;
    double *dt;  /* may be NULL (EULER's own entry point has no step column) */
    double *q, *v, *a, *choc;
} Archive;

HELPER void archive_row(Archive *arc, const Problem *p, double t, int64_t order, double dt,
                        const double *q, const double *v, const double *a, const double *out)
{
    int64_t row = arc->rows++ % arc->capacity;
    int n = p->n, nc = p->nc;
    arc->t[row] = t;
    arc->order[row] = order;
    if (arc->dt) arc->dt[row] = dt;
    memcpy(arc->q + row * n, q, n * sizeof(double));
    memcpy(arc->v + row * n, v, n * sizeof(double));
    memcpy(arc->a + row * n, a, n * sizeof(double));
    if (nc) memcpy(arc->choc + row * nc * N_OUT, out, nc * N_OUT * sizeof(double));
}

/* finite test of the scheme kernels (|x| < 1e300 for q, v, a) */
HELPER int bounded(double x)
{
    return fabs(x) < 1.0e300;
}

#endif
