/* ADAPT_ORDRE2 / ADAPT_ORDRE1 of the nonlinear modal transient, written as a plain C loop.
 *
 * Benchmark baseline only (compiled with the system compiler and loaded with ctypes):
 * the algorithm of engine/numerics/schemes/adaptive.py — centred differences, the step
 * from the apparent frequency of the motion, rejections (step / COEF_DIVI_PAS), growth
 * after five quiet steps, the fluid-film fixed point at every attempt, the archive grid —
 * with the same operations in the same order, no numba and no Python in the loop. The
 * force evaluation is the EULER baseline's (same data layout, problem.KernelData;
 * diagonal matrices; every obstacle, fluid film, boundary layer, dry contact; no
 * friction). The benchmark checks it gives the compiled kernel's numbers bit for bit
 * (final state, accepted and rejected steps, evaluations, archive) before timing it.
 *
 * Archived records go to a ring of `capacity` rows, as the driver reuses its buffers.
 */
#include "euler_reference.c"

#define DBL_EPS 2.220446049250313e-16    /* DBL_EPSILON, the reference's r8prem */
#define DBL_TINY 2.2250738585072014e-308 /* smallest normal double, its r8miem */
#define M_PI_VALUE 3.141592653589793     /* Python's math.pi */

/* Accelerations at (q, v) into a_out: one evaluation, or the added-mass fixed point
 * from a_start. Returns 0, 1 (diverged) or 3 (non-finite); counts the evaluations. */
static int fixed_point(const Problem *p, const double *q, const double *v,
                       const double *a_start, const double *fext, const double *state,
                       double *trial, double *r, double *mass, double *out, double *a_new,
                       int iterate, int64_t nmax_iter, double resi_rela, double *a_out,
                       int64_t *evaluations)
{
    int n = p->n;
    memcpy(a_out, a_start, n * sizeof(double));
    int64_t iterations = iterate ? nmax_iter : 1;
    for (int64_t k = 0; k < iterations; k++) {
        double change = 0.0, size = 0.0;
        evaluate(p, q, v, a_out, fext, state, trial, r, mass, out, a_new);
        (*evaluations)++;
        for (int j = 0; j < n; j++) {
            double diff = a_new[j] - a_out[j];
            change += diff * diff;
            size += a_new[j] * a_new[j];
        }
        if (!isfinite(size)) return 3;
        memcpy(a_out, a_new, n * sizeof(double));
        if (!iterate || change <= resi_rela * size) return 0;
    }
    return 1;
}

/* sqrt(max(eps, max_j |a2_j - a_j| / b_j)) / 2pi, b_j = max(vmin_j dt2, |q2_j - q_j|). */
static double apparent_frequency(int n, const double *q, const double *q2, const double *a,
                                 const double *a2, const double *vmin, double dt2)
{
    double ratio = DBL_EPS;
    for (int j = 0; j < n; j++) {
        double b = fmax(vmin[j] * dt2, fabs(q2[j] - q[j]));
        if (b <= DBL_TINY) b = DBL_EPS;
        double value = fabs(a2[j] - a[j]) / b;
        if (value > ratio) ratio = value;
    }
    return sqrt(ratio) / (2.0 * M_PI_VALUE);
}

static void record(int64_t row, double t, int64_t order, double dt, int n, const double *q,
                   const double *v, const double *a, double *out_t, int64_t *out_order,
                   double *out_dt, double *out_q, double *out_v, double *out_a)
{
    out_t[row] = t;
    out_order[row] = order;
    out_dt[row] = dt;
    memcpy(out_q + row * n, q, n * sizeof(double));
    memcpy(out_v + row * n, v, n * sizeof(double));
    memcpy(out_a + row * n, a, n * sizeof(double));
}

/* Runs the whole transient. q, v are updated in place; vp and a receive the final
 * predicted velocity and acceleration; counts = (accepted, rejected, evaluations,
 * forced, records). Returns 0, or 1 (fixed point diverged), 2 (excitation out of
 * range), 3 (non-finite), 10 (step too small), -1 (unsupported problem), -2 (out of
 * memory). The archive ring keeps the last `capacity` records (t, order, dt, q, vp, a). */
int adaptive_reference(int n, int nc, int ne, const double *diag, const int64_t *exc_table,
                       const double *exc_coef, const double *exc_vectors, const double *exc_x,
                       const double *exc_y, const int64_t *flags, const double *params,
                       const double *modes, const double *geometry, const double *shape,
                       double t0, double dt, int64_t nmax_iter, double resi_rela,
                       double dtmax, double dtmin, double cmp, double cdp, double nper,
                       double dtarch, double tfin, int64_t nrmax, int order1, int vmin_maxi,
                       int64_t slots, double *q, double *v, double *vp, double *a,
                       int64_t *counts, int64_t capacity, double *out_t, int64_t *out_order,
                       double *out_dt, double *out_q, double *out_v, double *out_a)
{
    Problem p = {n, nc, ne, diag, exc_table, exc_coef, exc_vectors, exc_x, exc_y,
                 flags, params, modes, geometry, shape};
    int fluid = 0, status = 0;
    for (int i = 0; i < nc; i++) {
        if (flags[i * N_FLAGS + F_FRICTION] == 1) return -1;
        if (flags[i * N_FLAGS + F_FLUID] == 1) fluid = 1;
    }
    double *work = calloc((size_t)(10 * n + 2 * nc * N_STATE + nc * N_OUT + 1),
                          sizeof(double));
    if (!work) return -2;
    double *fext = work, *r = fext + n, *mass = r + n, *a_new = mass + n;
    double *q2 = a_new + n, *v2 = q2 + n, *vp2 = v2 + n, *a2 = vp2 + n, *vmin = a2 + n;
    double *state = vmin + n, *trial = state + nc * N_STATE, *out = trial + nc * N_STATE;
    int64_t accepted = 0, rejected = 0, evaluations = 0, forced = 0, rows = 0, quiet = 0;
    double kin[5][3];
    double t = t0;
    for (int i = 0; i < nc; i++) {
        kinematics(&p, i, q, v, v, 0, kin);
        for (int k = 0; k < 3; k++) state[i * N_STATE + S_ANCHOR + k] = kin[2][k];
    }
    if (excitation(&p, t, fext) >= 0) { free(work); return 2; }
    for (int j = 0; j < n; j++) { a[j] = 0.0; vp[j] = v[j]; vmin[j] = 1.0e-15; }
    status = fixed_point(&p, q, v, a, fext, state, trial, r, mass, out, a_new, 0, 1,
                         resi_rela, a2, &evaluations);
    if (status) { free(work); return status; }
    memcpy(a, a2, n * sizeof(double));
    memcpy(state, trial, nc * N_STATE * sizeof(double));
    record(rows++ % capacity, t, 0, dt, n, q, vp, a, out_t, out_order, out_dt, out_q, out_v,
           out_a);
    double dt1 = 0.0, dt2 = dt, tarch = t0 + dtarch, dt_current = 0.0;
    while (t < tfin) {
        double err = 100.0;
        int64_t nr = 0;
        if (t + dt2 > tfin) dt2 = tfin - t;
        while (err > 1.0 && nr < nrmax) {
            double pas1 = 0.5 * (dt1 + dt2);
            if (order1 && dt1 == 0.0) pas1 = dt2;
            double pas2 = 0.5 * dt2;
            for (int j = 0; j < n; j++) {
                v2[j] = v[j] + a[j] * pas1;
                q2[j] = q[j] + dt2 * v2[j];
                vp2[j] = order1 ? v2[j] : v2[j] + pas2 * a[j];
            }
            if (excitation(&p, t + dt2, fext) >= 0) { status = 2; goto done; }
            status = fixed_point(&p, q2, vp2, a, fext, state, trial, r, mass, out, a_new,
                                 fluid, nmax_iter, resi_rela, a2, &evaluations);
            if (status) goto done;
            err = nper * apparent_frequency(n, q, q2, a, a2, vmin, dt2) * dt2;
            if (err > 1.0) {
                dt2 = dt2 / cdp;
                rejected++;
            }
            if (dt2 <= dtmin && fabs(tfin - (t + dt2)) > DBL_EPS) { status = 10; goto done; }
            nr++;
        }
        if (err > 1.0 && nr == nrmax) forced++;
        memcpy(state, trial, nc * N_STATE * sizeof(double));
        dt1 = dt2;
        double t2 = t + dt2;
        if (err < 0.75) {
            if (quiet == 5) {
                dt2 = fmin(cmp * dt2, dtmax);
                quiet = 4;
            }
            quiet++;
        } else {
            quiet = 0;
        }
        if (t + dt2 > tfin) dt2 = tfin - t;
        accepted++;
        if (t <= tarch && tarch <= t2 && rows < slots) {
            if (t2 - tarch <= tarch - t)
                record(rows++ % capacity, t2, accepted, dt1, n, q2, vp2, a2, out_t,
                       out_order, out_dt, out_q, out_v, out_a);
            else
                record(rows++ % capacity, t, accepted - 1, dt_current, n, q, vp, a, out_t,
                       out_order, out_dt, out_q, out_v, out_a);
            tarch += dtarch;
        }
        if (vmin_maxi) {
            for (int j = 0; j < n; j++) vmin[j] = fmax(vmin[j], 0.01 * fabs(v2[j]));
        } else {
            double norm = 0.0;
            for (int j = 0; j < n; j++) norm += v2[j] * v2[j];
            norm = 0.01 * sqrt(norm);
            for (int j = 0; j < n; j++) vmin[j] = norm;
        }
        memcpy(q, q2, n * sizeof(double));
        memcpy(v, v2, n * sizeof(double));
        memcpy(vp, vp2, n * sizeof(double));
        memcpy(a, a2, n * sizeof(double));
        dt_current = dt1;
        t = t2;
    }
    while (rows < slots)
        record(rows++ % capacity, t, accepted, dt1, n, q, vp, a, out_t, out_order, out_dt,
               out_q, out_v, out_a);
done:
    counts[0] = accepted;
    counts[1] = rejected;
    counts[2] = evaluations;
    counts[3] = forced;
    counts[4] = rows;
    free(work);
    return status;
}
