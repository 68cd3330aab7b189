/* DEVOGE (engine/numerics/schemes/devoge.py) as a plain C loop — a benchmark baseline.
 *
 * De Vogelaere's half-step scheme with modal damping, on diagonal data; the choc forces
 * of forces.h (DEVOGE refuses the fluid film: dry chocs). Two force evaluations per step;
 * the choc history advances at each, as in the kernel. Same operations in the same
 * order; see forces.h for the arguments and devoge.py for the formulas.
 */
#include "forces.h"

/* F(t) + F_NL(q, v) into f; the choc history advances. -1, or the excitation out of
 * its range. */
static int total_force(const Problem *p, double t, const double *q, const double *v,
                       double *state, double *trial, double *mass, double *out, double *f)
{
    int bad = excitation(p, t, f);
    if (bad >= 0) return bad;
    for (int j = 0; j < p->n; j++) mass[j] = 1.0;
    choc_forces(p, q, v, v, state, trial, f, mass, out);
    memcpy(state, trial, (size_t)p->nc * N_STATE * sizeof(double));
    return -1;
}

int devoge_reference(SCHEME_ARGS)
{
    Problem p = SCHEME_PROBLEM;
    Archive arc = SCHEME_ARCHIVE;
    (void)diag; (void)mats; (void)rparams; (void)iparams; (void)nmax_iter; (void)resi_rela;
    if (check_problem(&p) || has_fluid(&p)) return STATUS_UNSUPPORTED;
    const double *m = coef + C_MASS * n, *w2 = coef + C_OMEGA2 * n, *c = coef + C_DAMP * n;
    double h = dt;
    double *work = calloc((size_t)(17 * n + 2 * nc * N_STATE + nc * N_OUT + 1),
                          sizeof(double));
    if (!work) return STATUS_NO_MEMORY;
    double *q1 = work, *v1 = q1 + n, *f1 = v1 + n, *f2 = f1 + n, *q3 = f2 + n, *v3 = q3 + n;
    double *f3 = v3 + n, *q4 = f3 + n, *v4 = q4 + n, *f4 = v4 + n, *vstar = f4 + n;
    double *g1 = vstar + n, *g2 = g1 + n, *g3 = g2 + n, *r4 = g3 + n, *r6 = r4 + n;
    double *mass = r6 + n, *state = mass + n, *trial = state + nc * N_STATE;
    double *out = trial + nc * N_STATE;
    int status = STATUS_OK;
    int64_t step = 0, evaluations = 0;
    reset_states(&p, q, v, state);
    evaluations++;
    if (total_force(&p, t0, q, v, state, trial, mass, out, f2) >= 0) {
        free(work);
        return STATUS_OUT_OF_RANGE;
    }
    for (int j = 0; j < n; j++) {
        f1[j] = f2[j];
        g2[j] = f2[j] / m[j] - w2[j] * q[j];
        q1[j] = q[j] - (h / 2.0) * v[j] + (h * h / 8.0) * (g2[j] - c[j] * v[j]);
        g1[j] = f1[j] / m[j] - w2[j] * q1[j];
        v1[j] = ((4.0 + h * c[j]) * v[j] - h * (g1[j] + g2[j])) / (4.0 - h * c[j]);
        a[j] = g2[j] - c[j] * v[j];
    }
    archive_row(&arc, &p, t0, 0, h, q, v, a, out);
    for (int j = 0; j < n; j++) {
        r4[j] = 4.0 / (4.0 + h * c[j]);
        r6[j] = 6.0 / (6.0 + h * c[j]);
    }
    double t = t0 + h / 2.0;
    while (step < n_steps) {
        for (int j = 0; j < n; j++) {
            q3[j] = q[j] + (h / 2.0) * v[j] + (h * h / 24.0) * (
                4.0 * g2[j] - g1[j] - c[j] * (4.0 * v[j] - v1[j]));
            vstar[j] = (q3[j] - q[j]) / (h / 2.0);
        }
        evaluations++;
        if (total_force(&p, t, q3, vstar, state, trial, mass, out, f3) >= 0) {
            status = STATUS_OUT_OF_RANGE;
            break;
        }
        for (int j = 0; j < n; j++) {
            g3[j] = f3[j] / m[j] - w2[j] * q3[j];
            v3[j] = r4[j] * (v[j] + (h / 4.0) * (g2[j] + g3[j] - c[j] * v[j]));
            q4[j] = q[j] + h * v[j] + (h * h / 6.0) * (
                g2[j] + 2.0 * g3[j] - c[j] * (v[j] + 2.0 * v3[j]));
            vstar[j] = (q4[j] - q3[j]) / (h / 2.0);
        }
        t = t + h / 2.0;
        evaluations++;
        if (total_force(&p, t, q4, vstar, state, trial, mass, out, f4) >= 0) {
            status = STATUS_OUT_OF_RANGE;
            break;
        }
        int finite = 1;
        for (int j = 0; j < n; j++) {
            double g4 = f4[j] / m[j] - w2[j] * q4[j];
            v4[j] = r6[j] * (
                v[j] + (h / 6.0) * (g4 + 4.0 * g3[j] + g2[j] - c[j] * (4.0 * v3[j] + v[j])));
            a[j] = g4 - c[j] * v4[j];
            g1[j] = g3[j];
            g2[j] = g4;
            q1[j] = q3[j];
            v1[j] = v3[j];
            f1[j] = f3[j];
            q[j] = q4[j];
            v[j] = v4[j];
            f2[j] = f4[j];
            if (!(bounded(q[j]) && bounded(v[j]) && bounded(a[j]))) finite = 0;
        }
        if (!finite) { status = STATUS_NON_FINITE; break; }
        step++;
        if (step % archive_every == 0 || step == n_steps)
            archive_row(&arc, &p, t, step, h, q, v, a, out);
        t = t + h / 2.0;
    }
    counts[K_STEPS] = step;
    counts[K_REJECTED] = 0;
    counts[K_EVALUATIONS] = evaluations;
    counts[K_ROWS] = arc.rows;
    free(work);
    return status;
}
