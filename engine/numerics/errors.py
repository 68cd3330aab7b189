"""Failures of a transient computation, as exceptions carrying the numbers.

The numerics layer knows nothing of decks: it raises these; the command layer turns
them into ``ressort.base.diagnostics.Diagnostic`` values located at the deck command. Every
one of them is raised *after* the results archived so far have been delivered to the
caller's callback, so they can still be saved.
"""

from __future__ import annotations


class TransientError(Exception):
    """Base class: the time integration stopped at instant ``t``."""

    def __init__(self, message: str, t: float) -> None:
        super().__init__(message)
        self.t = t


class FixedPointDivergence(TransientError):
    """The added-mass fixed point did not converge within ``iterations`` iterations.

    ``residual`` is the last ratio Σ(Δa)² / Σa² (compare with RESI_RELA).
    """

    def __init__(self, t: float, iterations: int, residual: float) -> None:
        super().__init__(
            f"the fluid-film fixed point did not converge at t = {t:.12g} after "
            f"{iterations} iterations (residual {residual:.6g})",
            t,
        )
        self.iterations = iterations
        self.residual = residual


class ExcitationOutOfRange(TransientError):
    """A multiplier function with PROL_GAUCHE/PROL_DROITE='EXCLU' was evaluated outside
    its abscissae. ``excitation`` is the 0-based index of the excitation."""

    def __init__(self, t: float, excitation: int) -> None:
        super().__init__(
            f"the multiplier function of excitation {excitation + 1} is evaluated at "
            f"t = {t:.12g}, outside its definition range (prolongation EXCLU)",
            t,
        )
        self.excitation = excitation


class NonFiniteState(TransientError):
    """The accelerations became infinite or NaN (usually: time step far too large)."""

    def __init__(self, t: float) -> None:
        super().__init__(f"the generalized accelerations are not finite at t = {t:.12g}", t)


class ProblemError(ValueError):
    """The problem description is inconsistent (shapes, unsupported combination)."""


class StepTooSmall(TransientError):
    """An adaptive scheme (ADAPT_*, RUNGE_KUTTA_*) needed a step at or below PAS_MINI
    before reaching INST_FIN (the reference's ALGORITH5_23)."""

    def __init__(self, t: float, step: float, minimum: float, scheme: str) -> None:
        super().__init__(
            f"{scheme}: the time step fell to {step:.6g} s at t = {t:.12g}, at or below the "
            f"minimal step PAS_MINI = {minimum:.6g} s",
            t,
        )
        self.step = step
        self.minimum = minimum
