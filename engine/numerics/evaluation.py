"""What every time scheme shares: the load, one evaluation of the accelerations, the
archive record (kernel code, fluid_film.md §5).

One evaluation: start from the unmodified masses and r = f_ext; every choc adds its
generalized force (and, for a fluid choc, its added mass to the masses and to r); then
``a_j = (r_j − c_j v_j − k_j q_j) / m_j`` — or ``M⁻¹ (r − C v − K q)`` for full
matrices. The evaluation reads the committed choc states and writes the trial ones
(``forces.py``'s state discipline); a scheme commits them once it accepts what it
evaluated. The fixed point of the added mass stops on sums of squares:
``Σ (a_new − a_old)² ≤ RESI_RELA · Σ a_new²`` (``sums_of_squares``).

Like ``forces.py``, every function runs compiled (numba) or as its plain-Python twin
(``_jit.py``); ``problem`` is the packed problem and ``work`` the workspace of
``kernel_arrays.py``.
"""

from __future__ import annotations

from . import layout as L
from ._jit import kernel
from .forces import choc_contribution
from .formula import run_program


@kernel
def interpolate(x, y, left, right, t):
    """Linear interpolation in a tabulated function; returns (value, defined).

    With EXCLU, an instant beyond an end by no more than rounding (1e-10 of the table's
    span, e.g. t = 7000 × 1e-4 = 0.7000000000000001 for a table ending at 0.7) takes the
    end value: refusing it would fail a run on its last step for no reason.
    """
    m = x.shape[0]
    last = m - 1
    slack = 1.0e-10 * max(abs(x[last] - x[0]), abs(x[last]), abs(x[0]))
    if t < x[0]:
        if left == L.PROL_EXCLU:
            if x[0] - t <= slack:
                return y[0], True
            return 0.0, False
        if left == L.PROL_CONSTANT or m == 1:
            return y[0], True
        return y[0] + (t - x[0]) * (y[1] - y[0]) / (x[1] - x[0]), True
    if t > x[last]:
        if right == L.PROL_EXCLU:
            if t - x[last] <= slack:
                return y[last], True
            return 0.0, False
        if right == L.PROL_CONSTANT or m == 1:
            return y[last], True
        return y[last] + (t - x[last]) * (y[last] - y[last - 1]) / (x[last] - x[last - 1]), True
    if m == 1:
        return y[0], True
    lo = 0
    hi = last
    while hi - lo > 1:  # largest lo with x[lo] <= t
        mid = (lo + hi) // 2
        if x[mid] <= t:
            lo = mid
        else:
            hi = mid
    return y[lo] + (t - x[lo]) * (y[lo + 1] - y[lo]) / (x[lo + 1] - x[lo]), True


@kernel
def excitation_force(t, problem, fext):
    """f_ext(t) = Σ_e g_e(t) F_e into ``fext``; returns the index of an excitation
    evaluated outside its range (prolongation EXCLU), or −1.

    With support motion (MULT_APPUI) the same multipliers also give the motion of the
    supports at the choc nodes, Σ_e w_e g_e(t), written into the choc geometry's drive
    rows for the evaluations at this instant: one evaluation of the user's functions per
    instant, for the load and for the choc kinematics alike (seismic.md)."""
    table = problem.exc_table
    vectors = problem.exc_vectors
    n = fext.shape[0]
    for j in range(n):
        fext[j] = 0.0
    drive = problem.choc_drive
    if drive.shape[4] > 0:  # support motion at the choc nodes (MULT_APPUI), this instant
        for i in range(drive.shape[0]):
            for row in range(6):
                for c in range(3):
                    problem.choc_geometry[i, L.G_DRIVE + row, c] = 0.0
    for e in range(vectors.shape[0]):
        g = problem.exc_coef[e]
        if table[e, L.E_KIND] == L.EXC_FUNCTION:
            start = table[e, L.E_START]
            stop = table[e, L.E_STOP]
            value, defined = interpolate(problem.exc_x[start:stop], problem.exc_y[start:stop],
                                         table[e, L.E_LEFT], table[e, L.E_RIGHT], t)
            if not defined:
                return e
            g = g * value
        elif table[e, L.E_KIND] == L.EXC_FORMULA:
            g = g * run_program(problem.exc_program, problem.exc_constants,
                                table[e, L.E_START], table[e, L.E_STOP], t, problem.exc_stack)
        for j in range(n):
            fext[j] += g * vectors[e, j]
        if drive.shape[4] > 0:
            for i in range(drive.shape[0]):
                for k in range(2):
                    for kind in range(3):
                        for c in range(3):
                            problem.choc_geometry[i, L.G_DRIVE + 3 * k + kind, c] += (
                                drive[i, k, kind, c, e] * g)
    return -1


@kernel
def accelerations(full, modal_diag, modal_full, q, v, r, mass, work, a_out):
    """Solve the equation of motion for the accelerations, given the right-hand side
    ``r`` (external + choc forces) and the (possibly added-mass modified) masses."""
    n = q.shape[0]
    if full == L.MATRICES_DIAGONAL:
        for j in range(n):
            a_out[j] = ((r[j] - modal_diag[L.M_DAMPING, j] * v[j]
                         - modal_diag[L.M_STIFFNESS, j] * q[j]) / mass[j])
        return
    if full == L.MATRICES_FULL_DIAGONAL:
        # the full formula below with its zero terms left out: subtracting or adding an
        # exact zero leaves a finite sum unchanged, and the leading ``0.0 +`` is what the
        # product sum starts from, so the result is the full path's, bit for bit
        # (``modal_full`` then holds the three diagonals only: shape (3, 1, n))
        for j in range(n):
            total = r[j] - (modal_full[L.M_DAMPING, 0, j] * v[j]
                            + modal_full[L.M_STIFFNESS, 0, j] * q[j])
            work[j] = total
            a_out[j] = 0.0 + modal_full[L.M_MASS, 0, j] * total
        return
    for j in range(n):
        total = r[j]
        for l in range(n):
            total -= (modal_full[L.M_DAMPING, j, l] * v[l]
                      + modal_full[L.M_STIFFNESS, j, l] * q[l])
        work[j] = total
    for j in range(n):
        total = 0.0
        for l in range(n):
            total += modal_full[L.M_MASS, j, l] * work[l]
        a_out[j] = total


@kernel
def evaluate(problem, modal_diag, modal_full, q, v, a, fext, chocs, work, a_out):
    """One evaluation of the accelerations at (q, v) into ``a_out``, the fluid forces
    using ``a``; ``chocs`` are the committed choc states, the trial ones and the choc
    columns go to ``work.trial`` and ``work.choc_out``.

    The matrices are passed apart from ``problem`` because RUNGE_KUTTA's initial
    acceleration uses its own (the damping left out, schemes.md §4.6); every other call
    passes ``problem.modal_diag`` and ``problem.modal_full``.
    """
    scratch = work.scratch
    evaluate_arrays(problem.full, modal_diag, modal_full, problem.choc_flags,
                    problem.choc_params, problem.choc_modes, problem.choc_geometry,
                    problem.added_mass_shape, q, v, a, fext, chocs, work.trial, scratch[1],
                    scratch[2], work.kin, work.choc_out, scratch[3], a_out)


@kernel(inline=False)
def evaluate_arrays(full, modal_diag, modal_full, choc_flags, choc_params, choc_modes,
                    choc_geometry, added_mass_shape, q, v, a, fext, chocs, trial, r, mass,
                    kin, choc_out, work, a_out):
    """``evaluate`` on the arrays it reads: a compiled function of its own, not inlined
    into its callers (its body is large and called from several places: inlined, it
    multiplied the compilation time, measured tenfold), and given only what it reads
    (numba passes a NamedTuple field by field, so the whole problem and workspace would
    add about a hundred values to every call: +2 to +7 % instructions per step)."""
    n = q.shape[0]
    for j in range(n):
        r[j] = fext[j]
        mass[j] = modal_diag[L.M_MASS, j]
    for i in range(chocs.shape[0]):
        choc_contribution(i, q, v, a, choc_flags, choc_params, choc_modes, choc_geometry,
                          added_mass_shape, chocs, trial, r, mass, kin, choc_out)
    accelerations(full, modal_diag, modal_full, q, v, r, mass, work, a_out)


@kernel
def commit(trial, state):
    """Accept the trial choc state of the last evaluation."""
    for i in range(state.shape[0]):
        for s in range(state.shape[1]):
            state[i, s] = trial[i, s]


@kernel
def sums_of_squares(a_new, a_old):
    """(Σ (a_new − a_old)², Σ a_new²) — the fixed-point stopping test's two sums."""
    change = 0.0
    size = 0.0
    for j in range(a_new.shape[0]):
        diff = a_new[j] - a_old[j]
        change += diff * diff
        size += a_new[j] * a_new[j]
    return change, size


@kernel
def has_fluid_choc(problem):
    """Whether a choc is fluid: then the accelerations are a fixed point (its added mass
    depends on them), else one evaluation."""
    for i in range(problem.choc_flags.shape[0]):
        if problem.choc_flags[i, L.F_FLUID] == 1:
            return True
    return False


@kernel
def store_record(archive, row, t, order, dt, q, v, a, choc_out):
    """Row ``row`` of the archive: the instant, its step number, the step that led to it
    (variable for the adaptive schemes: a results file says which step produced each
    instant), the state and the choc columns."""
    archive.t[row] = t
    archive.order[row] = order
    archive.dt[row] = dt
    for j in range(q.shape[0]):
        archive.q[row, j] = q[j]
        archive.v[row, j] = v[j]
        archive.a[row, j] = a[j]
    for i in range(choc_out.shape[0]):
        for k in range(choc_out.shape[1]):
            archive.choc[row, i, k] = choc_out[i, k]
