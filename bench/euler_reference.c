/* The EULER time loop of the nonlinear modal transient, written as a plain C loop.
 *
 * Benchmark baseline only (bench/kernel_bench.py compiles it with the system compiler
 * and loads it with ctypes): the same algorithm as engine/numerics/reference.py and
 * forces.py — same data layout (problem.KernelData), same operations in the same
 * order, same number of evaluations per step — written the way a C programmer would
 * write it, with no numba and no Python in the loop. The benchmark checks that it gives
 * the compiled kernel's numbers bit for bit before it times anything.
 *
 * Diagonal generalized matrices; every obstacle type; fluid film, boundary layer and
 * dry contact. Friction is not written here (the benchmark cases have none): a problem
 * with friction is refused (return value -1).
 *
 * Archived rows go to a ring of `capacity` rows, as the driver reuses its buffers.
 */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

enum { PLAN_Y, PLAN_Z, CERCLE, BI_PLAN_Y, BI_PLAN_Z, BI_CERCLE };
enum { PROL_CONSTANT, PROL_LINEAIRE, PROL_EXCLU };
enum { E_KIND, E_START, E_STOP, E_LEFT, E_RIGHT, N_EXC };
enum { F_TYPE, F_TWO_NODES, F_FLUID, F_FRICTION, F_NODE2_MOVES, N_FLAGS };
enum { P_JEU, P_DIST1, P_DIST2, P_SIGN_Y, P_SIGN_Z, P_KN, P_CN, P_KT, P_CT, P_MU,
       P_ALPHA, P_BETA, P_CHI, P_DELTA, N_PARAMS };
enum { S_IN_LAYER, S_LAYER, S_STICK, S_ANCHOR, S_VT_PREV = 6, N_STATE = 8 };
enum { N_OUT = 6 };

typedef struct {
    int n, nc, ne;
    const double *diag;      /* (3, n): mass, stiffness, damping */
    const int64_t *exc_table;
    const double *exc_coef, *exc_vectors, *exc_x, *exc_y;
    const int64_t *flags;
    const double *params, *modes, *geometry, *shape;
} Problem;

static double interpolate(const double *x, const double *y, int64_t m, int64_t left,
                          int64_t right, double t, int *defined)
{
    int64_t last = m - 1, lo = 0, hi = last;
    double slack = fmax(fmax(fabs(x[last] - x[0]), fabs(x[last])), fabs(x[0])) * 1.0e-10;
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
static int excitation(const Problem *p, double t, double *fext)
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
static void kinematics(const Problem *p, int i, const double *q, const double *v,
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

static double distance(int64_t kind, double y1, double z1, double y2, double z2,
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

static double weight(double d, double layer)
{
    if (d >= layer) return 1.0;
    if (d <= 0.5 * layer) return 0.0;
    return (d - 0.5 * layer) / (0.5 * layer);
}

static double contact(double gap, double vn, double kn, double cn)
{
    double force = -kn * gap - cn * vn;
    return force > 0.0 ? force : 0.0;
}

static void add_force(const Problem *p, int i, double fx, double fy, double fz, double *r)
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

/* One evaluation of the accelerations (fluid forces from the previous a). */
static void evaluate(const Problem *p, const double *q, const double *v, const double *a,
                     const double *fext, const double *state, double *trial, double *r,
                     double *mass, double *out, double *a_new)
{
    int n = p->n;
    for (int j = 0; j < n; j++) { r[j] = fext[j]; mass[j] = p->diag[j]; }
    for (int i = 0; i < p->nc; i++) {
        const double *prm = p->params + i * N_PARAMS;
        const double *st = state + i * N_STATE;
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
        double fy = f_contact * cs, fz = f_contact * sn;
        tr[S_STICK] = 0.0;
        for (int k = 0; k < 3; k++) tr[S_ANCHOR + k] = kin[2][k];
        tr[S_VT_PREV] = tr[S_VT_PREV + 1] = 0.0;
        if (in_contact) add_force(p, i, 0.0, fy, fz, r);
        double *o = out + i * N_OUT;
        o[0] = f_fluid + f_contact;
        o[1] = d;
        o[2] = vn;
        o[3] = 0.0;
        o[4] = f_fluid * cs + fy;
        o[5] = f_fluid * sn + fz;
    }
    for (int j = 0; j < n; j++)
        a_new[j] = (r[j] - p->diag[2 * n + j] * v[j] - p->diag[n + j] * q[j]) / mass[j];
}

static void store(int64_t row, double t, int64_t order, int n, int nc, const double *q,
                  const double *v, const double *a, const double *out, double *out_t,
                  int64_t *out_order, double *out_q, double *out_v, double *out_a,
                  double *out_choc)
{
    out_t[row] = t;
    out_order[row] = order;
    memcpy(out_q + row * n, q, n * sizeof(double));
    memcpy(out_v + row * n, v, n * sizeof(double));
    memcpy(out_a + row * n, a, n * sizeof(double));
    memcpy(out_choc + row * nc * N_OUT, out, nc * N_OUT * sizeof(double));
}

/* Runs the whole transient. Returns 0, or 1 (fixed point diverged), 2 (excitation out
 * of range), 3 (non-finite), -1 (unsupported problem), -2 (out of memory). */
int euler_reference(int n, int nc, int ne, const double *diag, const int64_t *exc_table,
                    const double *exc_coef, const double *exc_vectors, const double *exc_x,
                    const double *exc_y, const int64_t *flags, const double *params,
                    const double *modes, const double *geometry, const double *shape,
                    double t0, double dt, int64_t n_steps, int64_t archive_every,
                    int64_t nmax_iter, double resi_rela, double *q, double *v, double *a,
                    int64_t capacity, double *out_t, int64_t *out_order, double *out_q,
                    double *out_v, double *out_a, double *out_choc)
{
    Problem p = {n, nc, ne, diag, exc_table, exc_coef, exc_vectors, exc_x, exc_y,
                 flags, params, modes, geometry, shape};
    int fluid = 0, status = 0;
    for (int i = 0; i < nc; i++) {
        if (flags[i * N_FLAGS + F_FRICTION] == 1) return -1;
        if (flags[i * N_FLAGS + F_FLUID] == 1) fluid = 1;
    }
    double *work = calloc((size_t)(4 * n + 2 * nc * N_STATE + nc * N_OUT + 1), sizeof(double));
    if (!work) return -2;
    double *fext = work, *r = fext + n, *mass = r + n, *a_new = mass + n;
    double *state = a_new + n, *trial = state + nc * N_STATE, *out = trial + nc * N_STATE;
    int64_t row = 0;
    double kin[5][3];
    for (int i = 0; i < nc; i++) {
        kinematics(&p, i, q, v, v, 0, kin);
        for (int k = 0; k < 3; k++) state[i * N_STATE + S_ANCHOR + k] = kin[2][k];
    }
    if (excitation(&p, t0, fext) >= 0) { free(work); return 2; }
    for (int j = 0; j < n; j++) a[j] = 0.0;
    evaluate(&p, q, v, a, fext, state, trial, r, mass, out, a_new);
    memcpy(a, a_new, n * sizeof(double));
    memcpy(state, trial, nc * N_STATE * sizeof(double));
    store(row++ % capacity, t0, 0, n, nc, q, v, a, out, out_t, out_order, out_q, out_v,
          out_a, out_choc);
    for (int64_t step = 1; step <= n_steps; step++) {
        for (int j = 0; j < n; j++) {
            v[j] = v[j] + dt * a[j];
            q[j] = q[j] + dt * v[j];
        }
        double t = t0 + step * dt;
        if (excitation(&p, t, fext) >= 0) { status = 2; break; }
        int64_t iterations = fluid ? nmax_iter : 1;
        int converged = !fluid;
        for (int64_t it = 0; it < iterations; it++) {
            double change = 0.0, size = 0.0;
            evaluate(&p, q, v, a, fext, state, trial, r, mass, out, a_new);
            for (int j = 0; j < n; j++) {
                double diff = a_new[j] - a[j];
                change += diff * diff;
                size += a_new[j] * a_new[j];
            }
            if (!isfinite(size)) { status = 3; break; }
            memcpy(a, a_new, n * sizeof(double));
            if (fluid && change <= resi_rela * size) { converged = 1; break; }
        }
        if (status) break;
        if (!converged) { status = 1; break; }
        memcpy(state, trial, nc * N_STATE * sizeof(double));
        if (step % archive_every == 0 || step == n_steps)
            store(row++ % capacity, t, step, n, nc, q, v, a, out, out_t, out_order, out_q,
                  out_v, out_a, out_choc);
    }
    free(work);
    return status;
}
