"""NEWMARK's full path with a rotor whose speed varies (seismic_phys_harm.md §1.9 (d), §4.3).

With VITESSE_VARIABLE='OUI', MATR_AMOR and full generalized matrices, each step n → n+1
uses C̃ = C + Ω G and K̃ = K + Ω̇ K_G, with Ω, Ω̇ = VITE_ROTA, ACCE_ROTA at t_n, the step's
START (the load is taken at t_{n+1}), and solves

    (a0 M + K̃ + a1 C̃) q_{n+1} = f_{n+1} + M (a0 q + a2 v + a3 a) + C̃ (a1 q + a4 v + a5 a)

by Gaussian elimination with partial pivoting, rebuilt at every step (the reference
refactorises too; its LDU without pivoting agrees to round-off on these dominant-diagonal
matrices). The speeds are tabulated once by the caller on the step grid, in
``rparams[R_SPEEDS:]``: (Ω, Ω̇) at t0, then at the end of each step. The initial
acceleration uses the plain C and K (the reference's MDACCE), as NEWMARK's full path does.

The instant: seismic_phys_harm.md §4.3 reads t_{n+1}; sdll144a settles t_n (the matrices of
a step are those built at the end of the previous one): with t_n its printed value is
reproduced to 1e-10, with t_{n+1} it is 4e-6 off (beyond its 1e-6 tolerance).
"""

from __future__ import annotations

from .._jit import kernel
from . import codes as S


@kernel
def rotor_step(mats, rparams, step, fext, q, v, a, rhs, q_new):
    """q_{n+1} of step ``step`` (n, from 0) into ``q_new``; ``mats[NM_S_INV]`` is the
    scratch of the effective matrix."""
    n = q.shape[0]
    a0 = rparams[S.R_A0]
    a1 = rparams[S.R_A0 + 1]
    a2 = rparams[S.R_A0 + 2]
    a3 = rparams[S.R_A0 + 3]
    a4 = rparams[S.R_A0 + 4]
    a5 = rparams[S.R_A0 + 5]
    speed = rparams[S.R_SPEEDS + 2 * step]  # Ω, Ω̇ at the step's start (module doc)
    spin_up = rparams[S.R_SPEEDS + 2 * step + 1]
    s = mats[S.NM_S_INV]
    for i in range(n):
        total = fext[i]
        for j in range(n):
            c = mats[S.NM_DAMP, i, j] + speed * mats[S.NM_GYRO, i, j]
            m = mats[S.NM_MASS, i, j]
            s[i, j] = (a0 * m + mats[S.NM_K, i, j] + spin_up * mats[S.NM_RIGY, i, j]
                       + a1 * c)
            total += (m * (a0 * q[j] + a2 * v[j] + a3 * a[j])
                      + c * (a1 * q[j] + a4 * v[j] + a5 * a[j]))
        rhs[i] = total
    for k in range(n):  # forward elimination, partial pivoting
        pivot = k
        for i in range(k + 1, n):
            if abs(s[i, k]) > abs(s[pivot, k]):
                pivot = i
        if pivot != k:
            for j in range(n):
                held = s[k, j]
                s[k, j] = s[pivot, j]
                s[pivot, j] = held
            held = rhs[k]
            rhs[k] = rhs[pivot]
            rhs[pivot] = held
        for i in range(k + 1, n):
            factor = s[i, k] / s[k, k]
            if factor != 0.0:
                for j in range(k, n):
                    s[i, j] -= factor * s[k, j]
                rhs[i] -= factor * rhs[k]
    for i in range(n - 1, -1, -1):
        total = rhs[i]
        for j in range(i + 1, n):
            total -= s[i, j] * q_new[j]
        q_new[i] = total / s[i, i]
