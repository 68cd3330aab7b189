"""GENE_MATR_ALEA: one realisation of a random generalized matrix, or of a random
macro-element (its stiffness, mass or damping), drawn as the reference code drew it
(routines op0027, gematg, gamdev, gasdev and the supervisor's getran/iniran, 2013).

The model (Soize's nonparametric model): for a mean matrix A = Tᵀ T (Cholesky, T upper
triangular) of size n and a dispersion δ ≤ √((n+1)/(n+5)), the realisation is Tᵀ G T
with G = Uᵀ U, U upper triangular with p = (n+1)/δ², σ = 1/√p,
U_jj = σ √(2 V_j), V_j ~ Gamma((p − j + 1)/2) and U_ij = σ N_ij (i < j) standard normal.
The draws come in the reference's order: the n gamma variates (j = 1..n), then the
normal ones column by column (j = 2..n, i = 1..j−1).

The numbers are those of the reference. Its supervisor drew them from Python's
``random.Random(100)`` moved by ``jumpahead(INIT_ALEA)`` (``jumpahead(0)`` without
INIT_ALEA). The Mersenne Twister's integer seeding and ``random()`` are the same in
Python 3; ``jumpahead``, which Python 3 dropped, is rewritten here on the generator's
state, as the Python of the deck's version had it: Python 2.6 (the reference until
November 2013) called the C method with n itself; Python 2.7 (from 2013-11-06, when
the reference blessed its random decks again) first hashes n with the state (see
``_jump_ahead``). A deck dated from then on (``--era``, an .export's ``P version``) gets
the 2.7 stream. One stream serves the whole run (INIT_ALEA starts it again), and the
normal variates keep the second value of each polar pair for the next draw, across
commands, as gasdev's saved variables did.
"""

from __future__ import annotations

import hashlib
import math
import random
from typing import Any

import numpy as np

from ressort.base.concepts import GeneralizedMatrix
from ressort.base.substructures import MacroElement
from ressort.commands import implements
from ressort.commands.context import RunContext

CMD = "GENE_MATR_ALEA"
_N = 624  # the Mersenne Twister's state words
_SEED = 100  # the reference supervisor's Random(100)


#: the day the reference's Python went from 2.6 to 2.7 (its random decks blessed again)
PYTHON_27 = "2013-11-06"


class ReferenceStream:
    """The run's stream of pseudo-random numbers, as the reference's supervisor and its
    gasdev routine kept it. ``python27``: jumpahead as Python 2.7 had it."""

    def __init__(self, jump: int = 0, python27: bool = False) -> None:
        self.python27 = python27
        self.generator = _started(jump, python27)
        self.saved_normal: float | None = None

    def restart(self, jump: int) -> None:
        """iniran(jump): a new Random(100) moved by jumpahead(jump); gasdev's saved
        value is not touched (it is a routine's static variable)."""
        self.generator = _started(jump, self.python27)

    def uniform(self) -> float:
        return self.generator.random()

    def normal(self) -> float:
        """gasdev: the polar (Marsaglia) method; the first call of a pair returns v2·fac
        and keeps v1·fac for the next."""
        if self.saved_normal is not None:
            value, self.saved_normal = self.saved_normal, None
            return value
        while True:
            v1 = 2.0 * self.uniform() - 1.0
            v2 = 2.0 * self.uniform() - 1.0
            rsq = v1 * v1 + v2 * v2
            if 0.0 < rsq < 1.0:
                break
        fac = math.sqrt(-2.0 * math.log(rsq) / rsq)
        self.saved_normal = v1 * fac
        return v2 * fac

    def gamma(self, alpha: float) -> float:
        """gamdev: a Gamma(alpha) variate (alpha > 1) by rejection from a Cauchy
        envelope."""
        gamma2 = alpha - 1.0
        inverse = 1.0 / gamma2
        beta = math.sqrt(2.0 * alpha - 1.0)
        beta2 = 1.0 / beta ** 2
        f0 = 0.5 + (1.0 / math.pi) * math.atan2(-gamma2 / beta, 1.0)
        c1, c2 = 1.0 - f0, f0 - 0.5
        v, reference, y = -1.0, 0.0, 0.0
        while -v > reference:
            y = beta * math.tan(math.pi * (self.uniform() * c1 + c2)) + gamma2
            v = -math.log(self.uniform())
            reference = (math.log(1.0 + beta2 * (y - gamma2) ** 2)
                         + gamma2 * math.log(y * inverse) - y + gamma2)
        return y


def _started(jump: int, python27: bool) -> random.Random:
    generator = random.Random(_SEED)
    _jump_ahead(generator, int(jump), python27)
    return generator


def _jump_ahead(generator: random.Random, jump: int, python27: bool) -> None:
    """Python 2's ``Random.jumpahead(n)``: the C method (Modules/_randommodule.c) swaps
    each state word i = 623..2 with word n mod i, adds i + 1 to word i (modulo 2³²) and
    restarts the output at the end of the state. Python 2.7's Lib/random.py first turns
    n into int(sha512(repr(n) + repr(getstate())), 16), the state's repr being Python
    2's: ``(3, (w0L, ..., w623L, indexL), None)``, every word a long."""
    version, state, _ = generator.getstate()
    n = jump
    if python27:
        words = ", ".join(f"{w}L" for w in state)
        n = int(hashlib.sha512(f"{jump!r}({version}, ({words}), None)".encode()).hexdigest(),
                16)
    mt = list(state[:_N])
    for i in range(_N - 1, 1, -1):
        j = n % i
        mt[i], mt[j] = mt[j], mt[i]
    mt = [(w + i + 1) & 0xFFFFFFFF for i, w in enumerate(mt)]
    if not any(mt):
        mt[0] = 0x80000000
    generator.setstate((version, (*mt, _N), None))


def stream(ctx: RunContext) -> ReferenceStream:
    """The run's stream, started at the first draw (iniran(0), as getran does), with the
    Python of the deck's era."""
    if ctx.random_stream is None:
        era = ctx.options.era
        ctx.random_stream = ReferenceStream(0, python27=era is not None and era >= PYTHON_27)
    return ctx.random_stream


def realisation(mean: np.ndarray, delta: float, draws: ReferenceStream, ctx: RunContext,
                path: str) -> np.ndarray:
    """gematg: one realisation of a random symmetric positive definite matrix of mean
    ``mean`` and dispersion ``delta`` (its upper triangle is the data, as stored)."""
    n = mean.shape[0]
    bound = math.sqrt((n + 1.0) / (n + 5.0))
    if delta > bound:
        ctx.error("E-ALEA-DISPERSION", f"the dispersion {delta:g} exceeds √((n+1)/(n+5)) = "
                  f"{bound:.6g} for a matrix of size {n}", path=path,
                  hint="give a smaller coefficient of variation")
    p = (n + 1.0) / delta ** 2
    sigma = 1.0 / math.sqrt(p)
    u = np.zeros((n, n))
    for j in range(1, n + 1):
        u[j - 1, j - 1] = sigma * math.sqrt(2.0 * draws.gamma((p - j + 1.0) / 2.0))
    for j in range(2, n + 1):
        for i in range(1, j):
            u[i - 1, j - 1] = sigma * draws.normal()
    g = u.T @ u
    upper = np.triu(mean)
    try:
        t = np.linalg.cholesky(upper + np.triu(upper, 1).T).T  # mean = tᵀ t
    except np.linalg.LinAlgError:
        ctx.error("E-ALEA-NOT-DEFINITE", "the mean matrix is not positive definite: it has "
                  "no Cholesky factor", path=path,
                  hint="a random matrix of this model needs a positive definite mean")
    drawn = np.triu(t.T @ g @ t)
    return drawn + np.triu(drawn, 1).T


@implements(CMD)
def gene_matr_alea(args: dict[str, Any], ctx: RunContext) -> GeneralizedMatrix | MacroElement:
    mean = args["MATR_MOYEN"]
    draws = stream(ctx)
    if args.get("INIT_ALEA") is not None:
        draws.restart(int(args["INIT_ALEA"]))
    if isinstance(mean, MacroElement):
        def drawn(matrix: np.ndarray | None, keyword: str) -> np.ndarray | None:
            delta = float(args.get(keyword, 0.0))
            if matrix is None or delta <= 0.0:
                return None if matrix is None else matrix.copy()
            return realisation(np.asarray(matrix, dtype=np.float64), delta, draws, ctx,
                               f"{CMD} / {keyword}")

        if mean.damping is None and float(args.get("COEF_VAR_AMOR", 0.0)) > 0.0:
            ctx.warn("W-ALEA-NO-DAMPING", f"{mean.name} has no damping matrix: "
                     "COEF_VAR_AMOR draws nothing", path=f"{CMD} / COEF_VAR_AMOR")
        # in the reference's order: the stiffness, the mass, then the damping
        stiffness = drawn(mean.stiffness, "COEF_VAR_RIGI")
        mass = drawn(mean.mass, "COEF_VAR_MASS")
        damping = drawn(mean.damping, "COEF_VAR_AMOR")
        return MacroElement(basis=mean.basis, stiffness=stiffness, mass=mass, damping=damping)
    if not isinstance(mean, GeneralizedMatrix) or np.iscomplexobj(mean.values):
        ctx.error("E-NOT-SUPPORTED", "GENE_MATR_ALEA draws a real matrix projected on a modal "
                  "basis (PROJ_MATR_BASE) or a macro-element", path=f"{CMD} / MATR_MOYEN")
    if mean.storage != "PLEIN":
        ctx.error("E-ALEA-STORAGE", "the mean matrix must be stored full "
                  "(NUME_DDL_GENE STOCKAGE='PLEIN'), as the reference requires",
                  path=f"{CMD} / MATR_MOYEN")
    values = realisation(np.asarray(mean.values, dtype=np.float64),
                         float(args.get("COEF_VAR", 0.1)), draws, ctx, f"{CMD} / COEF_VAR")
    return GeneralizedMatrix(basis=mean.basis, values=values, storage=mean.storage)
