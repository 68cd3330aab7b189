/* NEWMARK (engine/numerics/schemes/newmark.py) as a plain C loop — a benchmark baseline.
 *
 * The diagonal path with modal damping (the one a modal transient with STOCKAGE='DIAG'
 * takes), linear: NEWMARK refuses chocs. The other paths (MATR_AMOR, full matrices)
 * are not written here: refused (return value -1). Same operations in the same order as
 * the kernel; see forces.h for the arguments and newmark.py for the formulas.
 */
#include "forces.h"

int newmark_reference(SCHEME_ARGS)
{
    Problem p = SCHEME_PROBLEM;
    Archive arc = SCHEME_ARCHIVE;
    (void)diag; (void)mats; (void)nmax_iter; (void)resi_rela;
    if (nc != 0 || iparams[I_PATH] != NEWMARK_DIAG_MODAL) return STATUS_UNSUPPORTED;
    const double *m = coef + C_MASS * n, *k = coef + C_STIFF * n, *c = coef + C_DAMP * n;
    const double *w2 = coef + C_OMEGA2 * n;
    double a0 = rparams[R_A0], a1 = rparams[R_A0 + 1], a2 = rparams[R_A0 + 2];
    double a3 = rparams[R_A0 + 3], a4 = rparams[R_A0 + 4], a5 = rparams[R_A0 + 5];
    double a6 = rparams[R_A0 + 6], a7 = rparams[R_A0 + 7];
    double *work = calloc((size_t)(3 * n + 1), sizeof(double));
    if (!work) return STATUS_NO_MEMORY;
    double *fext = work, *q_new = fext + n, *a_new = q_new + n;
    int status = STATUS_OK;
    int64_t step = 0;
    if (excitation(&p, t0, fext) >= 0) { free(work); return STATUS_OUT_OF_RANGE; }
    for (int i = 0; i < n; i++) a[i] = fext[i] / m[i] - w2[i] * q[i] - c[i] * v[i];
    archive_row(&arc, &p, t0, 0, dt, q, v, a, fext);
    double start = t0 + dt;
    for (step = 0; step < n_steps; step++) {
        double t_load = start + step * dt;
        if (excitation(&p, t_load, fext) >= 0) { status = STATUS_OUT_OF_RANGE; break; }
        for (int i = 0; i < n; i++) {
            double x1 = (a2 + a4 * c[i]) * m[i];
            double x2 = (a0 + a1 * c[i]) * m[i];
            double x3 = x2 + k[i];
            q_new[i] = (fext[i] + x1 * v[i] + a3 * m[i] * a[i] + a5 * c[i] * a[i]
                        + x2 * q[i]) / x3;
        }
        int finite = 1;
        for (int i = 0; i < n; i++) {
            a_new[i] = a0 * (q_new[i] - q[i] - dt * v[i]) - a3 * a[i];
            v[i] = v[i] + a6 * a[i] + a7 * a_new[i];
            q[i] = q_new[i];
            a[i] = a_new[i];
            if (!(bounded(q[i]) && bounded(v[i]) && bounded(a[i]))) finite = 0;
        }
        if (!finite) { status = STATUS_NON_FINITE; break; }
        double t = t0 + (step + 1) * dt;
        if ((step + 1) % archive_every == 0 || step + 1 == n_steps)
            archive_row(&arc, &p, t, step + 1, dt, q, v, a, fext);
    }
    counts[K_STEPS] = step;
    counts[K_REJECTED] = 0;
    counts[K_EVALUATIONS] = step + 1;
    counts[K_ROWS] = arc.rows;
    free(work);
    return status;
}
