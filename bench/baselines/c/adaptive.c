/* ADAPT_ORDRE2 / ADAPT_ORDRE1 (engine/numerics/schemes/adaptive.py) as a plain C loop —
 * a benchmark baseline.
 *
 * Centred differences with the step chosen from the apparent frequency of the motion:
 * rejections (step / COEF_DIVI_PAS, at most NMAX_ITER_PAS per step), growth by
 * COEF_MULT_PAS after five quiet steps, the fluid-film fixed point at every attempt, the
 * archive grid (the closer end of the step that crosses each archive instant; the
 * slots left at the end get the final state). The choc forces are those of forces.h;
 * the parameters come from setup.prepare (rparams, iparams). Same operations in the
 * same order as the kernel, so that it reproduces it bit for bit.
 * The archived velocity is the predicted one (vp), as the kernel's.
 */
#include "forces.h"

#define DBL_EPS 2.220446049250313e-16     /* DBL_EPSILON, the reference's r8prem */
#define DBL_TINY 2.2250738585072014e-308  /* smallest normal double, its r8miem */
#define PI_VALUE 3.141592653589793        /* Python's math.pi */

/* Accelerations at (q, v) into a_out: one evaluation, or the added-mass fixed point
 * from a_start. Returns STATUS_OK, STATUS_DIVERGED or STATUS_NON_FINITE. */
static int fixed_point(const Problem *p, const double *diag, const double *q,
                       const double *v, const double *a_start, const double *fext,
                       double *state, double *trial, double *r, double *mass,
                       double *out, double *a_new, int iterate, int64_t nmax_iter,
                       double resi_rela, double *a_out, int64_t *evaluations)
{
    int n = p->n;
    memcpy(a_out, a_start, n * sizeof(double));
    int64_t iterations = iterate ? nmax_iter : 1;
    for (int64_t k = 0; k < iterations; k++) {
        double change = 0.0, size = 0.0;
        evaluate(p, diag, q, v, a_out, fext, state, trial, r, mass, out, a_new);
        (*evaluations)++;
        for (int j = 0; j < n; j++) {
            double diff = a_new[j] - a_out[j];
            change += diff * diff;
            size += a_new[j] * a_new[j];
        }
        if (!isfinite(size)) return STATUS_NON_FINITE;
        memcpy(a_out, a_new, n * sizeof(double));
        if (!iterate || change <= resi_rela * size) return STATUS_OK;
    }
    return STATUS_DIVERGED;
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
    return sqrt(ratio) / (2.0 * PI_VALUE);
}

int adaptive_reference(SCHEME_ARGS)
{
    Problem p = SCHEME_PROBLEM;
    Archive arc = SCHEME_ARCHIVE;
    (void)n_steps; (void)archive_every; (void)coef; (void)mats;
    if (check_problem(&p)) return STATUS_UNSUPPORTED;
    int fluid = has_fluid(&p);
    double dtmax = rparams[R_DTMAX], dtmin = rparams[R_DTMIN], cmp = rparams[R_CMP];
    double cdp = rparams[R_CDP], nper = rparams[R_NPER], dtarch = rparams[R_DTARCH];
    double tfin = rparams[R_TFIN];
    int64_t nrmax = iparams[I_NRMAX], slots = iparams[I_SLOTS];
    int order1 = iparams[I_ORDER1] == 1, vmin_maxi = iparams[I_VMIN_MAXI] == 1;
    double *work = calloc((size_t)(10 * n + 2 * nc * N_STATE + 2 * nc * N_OUT + 1),
                          sizeof(double));
    if (!work) return STATUS_NO_MEMORY;
    double *fext = work, *r = fext + n, *mass = r + n, *a_new = mass + n;
    double *q2 = a_new + n, *v2 = q2 + n, *vp2 = v2 + n, *a2 = vp2 + n, *vp = a2 + n;
    double *vmin = vp + n, *state = vmin + n, *trial = state + nc * N_STATE;
    double *out = trial + nc * N_STATE, *saved = out + nc * N_OUT;
    int64_t accepted = 0, rejected = 0, evaluations = 0, quiet = 0;
    int status = STATUS_OK;
    double t = t0;
    reset_states(&p, q, v, state);
    if (excitation(&p, t, fext) >= 0) { free(work); return STATUS_OUT_OF_RANGE; }
    for (int j = 0; j < n; j++) { a[j] = 0.0; vp[j] = v[j]; vmin[j] = 1.0e-15; }
    /* ONE evaluation, no iteration (as EULER) */
    status = fixed_point(&p, diag, q, v, a, fext, state, trial, r, mass, out, a_new, 0, 1,
                         resi_rela, a2, &evaluations);
    if (status) { free(work); return status; }
    memcpy(a, a2, n * sizeof(double));
    memcpy(state, trial, nc * N_STATE * sizeof(double));
    memcpy(saved, out, nc * N_OUT * sizeof(double));
    /* the trial save array starts at zero in every run: no crush (links/__init__.py) */
    for (int i = 0; i < nc; i++) state[i * N_STATE + S_CRUSH] = 0.0;
    archive_row(&arc, &p, t, 0, dt, q, vp, a, saved);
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
            if (excitation(&p, t + dt2, fext) >= 0) { status = STATUS_OUT_OF_RANGE; goto done; }
            status = fixed_point(&p, diag, q2, vp2, a, fext, state, trial, r, mass, out,
                                 a_new, fluid, nmax_iter, resi_rela, a2, &evaluations);
            if (status) goto done;
            /* every attempt moves the choc history, a rejected one too */
            memcpy(state, trial, nc * N_STATE * sizeof(double));
            err = nper * apparent_frequency(n, q, q2, a, a2, vmin, dt2) * dt2;
            if (err > 1.0) {
                dt2 = dt2 / cdp;
                rejected++;
            }
            if (dt2 <= dtmin && fabs(tfin - (t + dt2)) > DBL_EPS) {
                status = STATUS_STEP_TOO_SMALL;
                goto done;
            }
            nr++;
        }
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
        if (t <= tarch && tarch <= t2 && arc.rows < slots) {
            if (t2 - tarch <= tarch - t)
                archive_row(&arc, &p, t2, accepted, dt1, q2, vp2, a2, out);
            else
                archive_row(&arc, &p, t, accepted - 1, dt_current, q, vp, a, saved);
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
        copy_saved_slots(nc, out, saved);  /* the reference's 14-real copy */
        dt_current = dt1;  /* the step that led to the current state */
        t = t2;
    }
    while (arc.rows < slots) archive_row(&arc, &p, t, accepted, dt1, q, vp, a, saved);
done:
    counts[K_STEPS] = accepted;
    counts[K_REJECTED] = rejected;
    counts[K_EVALUATIONS] = evaluations;
    counts[K_ROWS] = arc.rows;
    free(work);
    return status;
}
