/* The EULER time loop of the nonlinear modal transient, written as a plain C loop.
 *
 * Benchmark baseline only (bench/kernel_bench.py and bench/scheme_reference_bench.py
 * compile it with the system compiler and load it with ctypes): the same algorithm as
 * engine/numerics/schemes/euler.py and forces.py — same data layout (ProblemArrays),
 * same operations in the same order, same number of evaluations per step — written the
 * way a C programmer would write it, with no numba and no Python in the loop. The
 * benchmarks check that it gives the compiled kernel's numbers bit for bit before they
 * time anything. The force evaluation is shared with the other schemes' baselines
 * (forces.h: diagonal matrices, every obstacle, fluid film, boundary layer,
 * dry contact, Coulomb friction).
 *
 * Archived rows go to a ring of `capacity` rows, as the driver reuses its buffers.
 */
#include "forces.h"

static int euler_run(const Problem *p, double t0, double dt, int64_t n_steps,
                     int64_t archive_every, int64_t nmax_iter, double resi_rela, double *q,
                     double *v, double *a, Archive *arc, int64_t *counts)
{
    int n = p->n, nc = p->nc, status = 0;
    if (check_problem(p)) return STATUS_UNSUPPORTED;
    int fluid = has_fluid(p);
    double *work = calloc((size_t)(4 * n + 2 * nc * N_STATE + nc * N_OUT + 1), sizeof(double));
    if (!work) return STATUS_NO_MEMORY;
    double *fext = work, *r = fext + n, *mass = r + n, *a_new = mass + n;
    double *state = a_new + n, *trial = state + nc * N_STATE, *out = trial + nc * N_STATE;
    int64_t evaluations = 0, step;
    reset_states(p, q, v, state);
    if (excitation(p, t0, fext) >= 0) { free(work); return STATUS_OUT_OF_RANGE; }
    for (int j = 0; j < n; j++) a[j] = 0.0;
    evaluate(p, p->diag, q, v, a, fext, state, trial, r, mass, out, a_new);
    evaluations++;
    memcpy(a, a_new, n * sizeof(double));
    memcpy(state, trial, nc * N_STATE * sizeof(double));
    archive_row(arc, p, t0, 0, dt, q, v, a, out);
    double t = t0;
    for (step = 1; step <= n_steps; step++) {
        for (int j = 0; j < n; j++) {
            v[j] = v[j] + dt * a[j];
            q[j] = q[j] + dt * v[j];
        }
        t = t + dt; /* accumulated, as the reference's loop does */
        if (excitation(p, t, fext) >= 0) { status = STATUS_OUT_OF_RANGE; break; }
        int64_t iterations = fluid ? nmax_iter : 1;
        int converged = !fluid;
        for (int64_t it = 0; it < iterations; it++) {
            double change = 0.0, size = 0.0;
            evaluate(p, p->diag, q, v, a, fext, state, trial, r, mass, out, a_new);
            evaluations++;
            for (int j = 0; j < n; j++) {
                double diff = a_new[j] - a[j];
                change += diff * diff;
                size += a_new[j] * a_new[j];
            }
            if (!isfinite(size)) { status = STATUS_NON_FINITE; break; }
            memcpy(a, a_new, n * sizeof(double));
            if (fluid && change <= resi_rela * size) { converged = 1; break; }
        }
        if (status) break;
        if (!converged) { status = STATUS_DIVERGED; break; }
        memcpy(state, trial, nc * N_STATE * sizeof(double));
        if (step % archive_every == 0 || step == n_steps)
            archive_row(arc, p, t, step, dt, q, v, a, out);
    }
    if (counts) {
        counts[K_STEPS] = step - 1;
        counts[K_REJECTED] = 0;
        counts[K_EVALUATIONS] = evaluations;
        counts[K_ROWS] = arc->rows;
    }
    free(work);
    return status;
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
    Problem p = SCHEME_PROBLEM;
    Archive arc = {capacity, 0, out_t, out_order, NULL, out_q, out_v, out_a, out_choc};
    return euler_run(&p, t0, dt, n_steps, archive_every, nmax_iter, resi_rela, q, v, a,
                     &arc, NULL);
}

/* The same, with the arguments every scheme's baseline takes (forces.h). */
int euler_scheme(SCHEME_ARGS)
{
    Problem p = SCHEME_PROBLEM;
    Archive arc = SCHEME_ARCHIVE;
    (void)coef; (void)mats; (void)rparams; (void)iparams;
    return euler_run(&p, t0, dt, n_steps, archive_every, nmax_iter, resi_rela, q, v, a,
                     &arc, counts);
}
