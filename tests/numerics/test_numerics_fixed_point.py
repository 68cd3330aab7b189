"""The added-mass fixed point (fluid_film.md §5) and the single-pass initial
acceleration (§6), on one mode where everything can be written down by hand."""

from __future__ import annotations

import numpy as np
import pytest

from ressort.numerics.cases import seed_choc
from ressort.numerics.driver import integrate, run_in_memory
from ressort.numerics.errors import FixedPointDivergence
from ressort.numerics.problem import TransientProblem

M, K, LAM = 25.0, 24674.0, 10.0
A, B, C, D = -0.08325, 0.07493, -0.9996e-6, -0.1665
Q0, V0, DT = 0.001, -0.05, 1.0e-5


def problem(nmax_iter=500, resi_rela=1e-26, n_steps=1) -> TransientProblem:
    """The seed's film on a free oscillation: no excitation, q0 = 1 mm, v0 = −5 cm/s."""
    return TransientProblem(np.array([M]), np.array([K]), np.zeros(1), 0.0, DT, n_steps,
                            chocs=[seed_choc(1)], q0=np.array([Q0]), v0=np.array([V0]),
                            lam=LAM, nmax_iter=nmax_iter, resi_rela=resi_rela)


def other_forces(q, v):
    """R: every force but the added-mass one (d = 0.005 + q, vn = v)."""
    d = 0.005 + q
    return B * (v / d) ** 2 + C * v / d ** 3 + D * v * abs(v) / d ** 2 - K * q, -A / d


def iterate(a, q, v):
    """One evaluation from the iterate a: (R + (λ−1) m_a a) / (m + λ m_a)."""
    rest, added = other_forces(q, v)
    return (rest + (LAM - 1.0) * added * a) / (M + LAM * added)


def test_initial_acceleration_is_one_evaluation_from_zero():
    result = run_in_memory(problem(), chunk_rows=10)
    assert result.q[0, 0] == Q0 and result.v[0, 0] == V0
    assert result.a[0, 0] == pytest.approx(iterate(0.0, Q0, V0), rel=1e-12)
    rest, added = other_forces(Q0, V0)
    # ... which is not the converged value (m + m_a) a = R
    assert abs(result.a[0, 0] - rest / (M + added)) > 0.5 * abs(rest / (M + added))


def test_converged_acceleration_solves_the_implicit_equation():
    result = run_in_memory(problem(), chunk_rows=10)
    q1, v1 = result.q[1, 0], result.v[1, 0]
    assert v1 == V0 + DT * result.a[0, 0] and q1 == Q0 + DT * v1  # EULER, new v
    rest, added = other_forces(q1, v1)
    assert result.a[1, 0] == pytest.approx(rest / (M + added), rel=1e-11)


def test_non_convergence_raises_after_delivering_the_archive():
    delivered = []
    with pytest.raises(FixedPointDivergence) as raised:
        integrate(problem(nmax_iter=2, resi_rela=1e-12, n_steps=5),
                  lambda chunk: delivered.append(chunk.t.copy()))
    failure = raised.value
    assert failure.t == pytest.approx(DT)
    assert failure.iterations == 2
    a0 = iterate(0.0, Q0, V0)
    v1 = V0 + DT * a0
    q1 = Q0 + DT * v1
    a1 = iterate(a0, q1, v1)
    a2 = iterate(a1, q1, v1)
    assert failure.residual == pytest.approx((a2 - a1) ** 2 / a2 ** 2, rel=1e-8)
    assert failure.residual > 1e-12
    assert "t = 1e-05" in str(failure) and "2 iterations" in str(failure)
    assert len(delivered) == 1 and list(delivered[0]) == [0.0]  # order 0 was saved


def test_stopping_test_uses_sums_of_squares():
    """With Σ(Δa)²/Σa² = r after the first iteration, RESI_RELA between r and √r stops
    there (a norm test ‖Δa‖/‖a‖ ≤ RESI_RELA would not), a smaller one iterates on."""
    a0 = iterate(0.0, Q0, V0)
    v1 = V0 + DT * a0
    q1 = Q0 + DT * v1
    a1 = iterate(a0, q1, v1)
    ratio = (a1 - a0) ** 2 / a1 ** 2
    assert 1e-4 < ratio < 1.0
    loose = ratio ** 0.75  # ratio < loose < √ratio
    assert ratio < loose < ratio ** 0.5
    stops_at_once = run_in_memory(problem(nmax_iter=50, resi_rela=loose))
    assert stops_at_once.a[1, 0] == pytest.approx(a1, rel=1e-10)
    goes_on = run_in_memory(problem(nmax_iter=50, resi_rela=ratio ** 1.25))
    assert goes_on.a[1, 0] != pytest.approx(a1, rel=1e-6)
    exact = other_forces(q1, v1)[0] / (M + other_forces(q1, v1)[1])
    assert abs(goes_on.a[1, 0] - exact) < abs(a1 - exact)


def test_without_fluid_there_is_one_evaluation_per_step():
    """A dry choc never iterates: the acceleration is exact for the state."""
    dry = TransientProblem(np.array([M]), np.array([K]), np.zeros(1), 0.0, DT, 3,
                           q0=np.array([Q0]), v0=np.array([V0]), archive_every=1,
                           nmax_iter=1, resi_rela=0.0)
    result = run_in_memory(dry)
    for row in range(4):
        assert result.a[row, 0] == pytest.approx(-K * result.q[row, 0] / M, rel=1e-15)
