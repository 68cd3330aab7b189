/* RUNGE_KUTTA_54 (Dormand–Prince) and RUNGE_KUTTA_32 (Bogacki–Shampine),
 * engine/numerics/schemes/runge_kutta.py, as a plain C loop — a benchmark baseline.
 *
 * Embedded pairs, FSAL, the higher-order solution propagated, the step controlled by
 * the error estimate; the choc forces of forces.h on diagonal data (RUNGE_KUTTA refuses
 * the fluid film: dry chocs); the choc history advances at every stage, rejected
 * attempts included, as in the kernel. Same operations in the same order (the tableaux
 * are the kernel's, as the compiler rounds the same fractions); see forces.h for the
 * arguments and runge_kutta.py for the formulas.
 */
#include "forces.h"

#define EPS 2.220446049250313e-16

static const double DP_C[7] = {0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0};
static const double DP_A[7][6] = {
    {0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0},
    {44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0},
    {19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0},
    {9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0},
    {35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0}};
static const double DP_E[7] = {71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0,
                               -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0};
static const double BS_C[7] = {0.0, 1.0 / 2.0, 3.0 / 4.0, 1.0, 0.0, 0.0, 0.0};
static const double BS_A[7][6] = {
    {0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {1.0 / 2.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.0, 3.0 / 4.0, 0.0, 0.0, 0.0, 0.0},
    {2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0, 0.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}};
static const double BS_E[7] = {7.0 / 24.0 - 2.0 / 9.0, 1.0 / 4.0 - 1.0 / 3.0,
                               1.0 / 3.0 - 4.0 / 9.0, 1.0 / 8.0, 0.0, 0.0, 0.0};

static double max3(double x, double y, double z)
{
    double m = x;
    if (y > m) m = y;
    if (z > m) m = z;
    return m;
}

int runge_kutta_reference(SCHEME_ARGS)
{
    Problem p = SCHEME_PROBLEM;
    Archive arc = SCHEME_ARCHIVE;
    (void)mats; (void)n_steps; (void)archive_every; (void)nmax_iter; (void)resi_rela;
    if (check_problem(&p) || has_fluid(&p)) return STATUS_UNSUPPORTED;
    int rk54 = iparams[I_RK54] == 1, capped = iparams[I_CAP] == 1;
    const double (*ca)[6] = rk54 ? DP_A : BS_A;
    const double *cc = rk54 ? DP_C : BS_C, *ce = rk54 ? DP_E : BS_E;
    int stages = rk54 ? 6 : 3;
    double power = rk54 ? 1.0 / 6.0 : 0.25;
    double tol = rparams[R_TOL], dtmax = rparams[R_DTMAX], dtmin = rparams[R_DTMIN];
    double tfin = rparams[R_TFIN], floor_ = 100.0 * EPS;
    double *work = calloc((size_t)(19 * n + 2 * nc * N_STATE + nc * N_OUT + 1),
                          sizeof(double));
    if (!work) return STATUS_NO_MEMORY;
    double *kq = work, *kv = kq + 7 * n, *qs = kv + 7 * n, *vs = qs + n, *fext = vs + n;
    double *r = fext + n, *mass = r + n, *state = mass + n, *trial = state + nc * N_STATE;
    double *out = trial + nc * N_STATE;
    int status = STATUS_OK;
    int64_t steps = 0, rejected = 0, evaluations = 0;
    double t = t0, h = dt;
    if (capped && h > dtmax) h = dtmax;
    if (h < dtmin) h = dtmin;
    reset_states(&p, q, v, state);
    if (excitation(&p, t, fext) >= 0) { free(work); return STATUS_OUT_OF_RANGE; }
    /* the start's damping is coef's (zero for modal damping) */
    evaluate(&p, coef, q, v, v, fext, state, trial, r, mass, out, a);
    memcpy(state, trial, (size_t)nc * N_STATE * sizeof(double));
    evaluations++;
    archive_row(&arc, &p, t, 0, h, q, v, a, out);
    while (t < tfin) {
        if (t + h >= tfin) h = tfin - t;
        memcpy(kq, v, n * sizeof(double));
        memcpy(kv, a, n * sizeof(double));
        for (int s = 1; s <= stages; s++) {
            for (int j = 0; j < n; j++) {
                double dq = 0.0, dv = 0.0;
                for (int k = 0; k < s; k++) {
                    double c = ca[s][k];
                    dq += c * kq[k * n + j];
                    dv += c * kv[k * n + j];
                }
                qs[j] = q[j] + h * dq;
                vs[j] = v[j] + h * dv;
            }
            double t_stage = t + cc[s] * h;
            evaluations++;
            if (excitation(&p, t_stage, fext) >= 0) { status = STATUS_OUT_OF_RANGE; break; }
            evaluate(&p, p.diag, qs, vs, vs, fext, state, trial, r, mass, out, kv + s * n);
            memcpy(state, trial, (size_t)nc * N_STATE * sizeof(double));
            memcpy(kq + s * n, vs, n * sizeof(double));
        }
        if (status) break;
        double total = 0.0;
        for (int j = 0; j < n; j++) {
            double eq = 0.0, ev = 0.0;
            for (int k = 0; k <= stages; k++) {
                double e = ce[k];
                eq += e * kq[k * n + j];
                ev += e * kv[k * n + j];
            }
            eq = h * eq;
            ev = h * ev;
            double sq = tol * max3(fabs(qs[j]), fabs(q[j]), floor_);
            double sv = tol * max3(fabs(vs[j]), fabs(v[j]), floor_);
            total += (eq / sq) * (eq / sq) + (ev / sv) * (ev / sv);
        }
        double err = sqrt(total / (2.0 * n));
        if (floor_ > err) err = floor_;
        if (!isfinite(err)) { status = STATUS_NON_FINITE; break; }
        if (err < 1.0 || h <= dtmin) {
            memcpy(q, qs, n * sizeof(double));
            memcpy(v, vs, n * sizeof(double));
            memcpy(a, kv + stages * n, n * sizeof(double));
            t = t + h;
            steps++;
            archive_row(&arc, &p, t, steps, h, q, v, a, out);
        } else {
            rejected++;
        }
        double h_try = 0.9 * h * pow(1.0 / err, power);
        if (h_try > 5.0 * h) h = 5.0 * h;
        else if (h_try < 0.2 * h) h = 0.2 * h;
        else h = h_try;
        if (h <= dtmin && fabs(tfin - (t + h)) > EPS && t < tfin) {
            status = STATUS_STEP_TOO_SMALL;
            break;
        }
        if (capped && h > dtmax) h = dtmax;
    }
    counts[K_STEPS] = steps;
    counts[K_REJECTED] = rejected;
    counts[K_EVALUATIONS] = evaluations;
    counts[K_ROWS] = arc.rows;
    free(work);
    return status;
}
