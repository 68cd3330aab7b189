"""DYNA_VIBRA(BASE_CALCUL='PHYS', TYPE_CALCUL='TRAN'): the direct linear transient on the
physical dofs (the reference's DYNA_LINE_TRAN; seismic_phys_harm.md §2).

What is read here and what the schemes (``ressort.numerics.linear.transient``) do:
matrices and damping (§2.2), loads (§2.3), the time grid (§2.4), the initial state
(§2.5), archiving (§2.7) and the energy balance (§2.8). The result is a ``dyna_trans``
(``PhysicalTransient``) numbered from 0 (the initial state).

Decisions where the spec is silent or Ressort differs:

- Blocked dofs are eliminated, not dualised (see ``ressort.numerics.linear.constrained``):
  the solution is the same; an EXCIT by CHARGE moves its imposed values with its
  FONC_MULT. With VECT_ASSE only, the numbering's imposed values hold at every instant
  times the first occurrence's multiplier (the reference's assembled vector carries them
  on its Lagrange rows, times that vector's multiplier).
- A field excluded by CHAM_EXCLU is absent (NaN) at the ranks it is not written to;
  RECU_FONCTION skips those ranks.
- DIFF_CENTRE's half-step shift reaches every dof (C4: the reference's index offset is
  on a Lagrange equation, which Ressort's numbering does not have).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ressort.base.concepts import (
    AssembledMatrix,
    CharMeca,
    DofNumbering,
    NodalField,
    PhysicalTransient,
    Table,
)
from ressort.commands.assembly import assemble_vector
from ressort.commands.context import RunContext
from ressort.commands.functions import tabulate
from ressort.commands.selection import as_list
from ressort.numerics.linear.constrained import ConstrainedSolver, Constraints, SingularSystem
from ressort.numerics.linear.transient import (
    AdaptSettings,
    Group,
    PhysicalSystem,
    SchemeRefusal,
    State,
    adapt_ordre2,
    diff_centre,
    newmark,
    wilson,
)

FIELDS = ("DEPL", "VITE", "ACCE")
ENERGY_COLUMNS = ("NUME_REUSE", "INST", "TRAV_EXT", "ENER_CIN", "ENER_TOT", "TRAV_AMOR",
                  "TRAV_LIAI", "DISS_SCH")


def _path(ctx: RunContext, *parts: str) -> str:
    return " / ".join((ctx.current_command, *parts))


def same_numbering(a: DofNumbering, b: DofNumbering) -> bool:
    return a is b or (a.dofs == b.dofs and np.array_equal(a.blocked, b.blocked))


def check_numbering(ctx: RunContext, reference: DofNumbering, other: DofNumbering,
                    keyword: str) -> None:
    if not same_numbering(reference, other):
        ctx.error("E-DYNA-NUMBERING", f"{keyword} is not on the numbering of MATR_MASS",
                  hint="assemble the matrices and vectors with the same NUME_DDL",
                  path=_path(ctx, keyword))


# ----------------------------------------------------------------------------- loads


@dataclass
class PhysicalLoad:
    """F(t) = Σ g_i(t) V_i and the imposed motion of the blocked dofs."""

    vectors: np.ndarray  # (n_dofs, n_excitations)
    multipliers: list[Any]  # per excitation: a function/formula, or a constant
    imposed: np.ndarray  # per excitation: imposed values (n_dofs, n_excitations)
    ctx: RunContext

    def coefficients(self, t: float) -> np.ndarray:
        out = np.empty(len(self.multipliers))
        for i, g in enumerate(self.multipliers):
            out[i] = float(g) if isinstance(g, int | float) else \
                float(tabulate(g, np.asarray([t]), self.ctx)[0])
        return out

    def force(self, t: float) -> np.ndarray:
        if not self.multipliers:
            return np.zeros(self.vectors.shape[0])
        return self.vectors @ self.coefficients(t)

    def imposed_at(self, t: float) -> tuple[np.ndarray | None, float]:
        if not self.multipliers or not self.imposed.any():
            return None, 1.0
        c = self.coefficients(t)
        return self.imposed @ c, float(c[0])


def charge_vector(loads: list[CharMeca], numbering: DofNumbering, ctx: RunContext,
                  args: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    """A CHARGE's Neumann vector (nodal forces, gravity with the command's CHAM_MATER and
    CARA_ELEM) and its imposed values."""
    field = assemble_vector(loads, numbering, ctx, ctx.current_command,
                            args.get("CHAM_MATER"), args.get("CARA_ELEM")) if loads else None
    vector = np.zeros(len(numbering.dofs)) if field is None else field.values.copy()
    imposed = np.zeros(len(numbering.dofs))
    for load in loads:
        for (node, component), value in load.imposed.items():
            i = numbering.index(node, component)
            if i is not None:
                imposed[i] = value
    return vector, imposed


def physical_load(args: dict[str, Any], numbering: DofNumbering, ctx: RunContext,
                  scheme: str) -> PhysicalLoad:
    """EXCIT (§2.3): VECT_ASSE or CHARGE, times FONC_MULT, ACCE or COEF_MULT."""
    n = len(numbering.dofs)
    occurrences = args.get("EXCIT") or []
    vectors = np.zeros((n, len(occurrences)))
    imposed = np.zeros((n, len(occurrences)))
    multipliers: list[Any] = []
    kinds = {"VECT_ASSE" if "VECT_ASSE" in o else "CHARGE" for o in occurrences}
    if len(kinds) > 1:
        ctx.error("E-DYNA-EXCIT-MIX", "EXCIT mixes VECT_ASSE and CHARGE occurrences (the "
                  "reference allows it only for ONDE_PLANE loads)", path=_path(ctx, "EXCIT"),
                  hint="assemble the loads into vectors, or give them all as CHARGE")
    for i, occ in enumerate(occurrences):
        where = f"EXCIT[{i + 1}]"
        if "VECT_ASSE" in occ:
            field: NodalField = occ["VECT_ASSE"]
            check_numbering(ctx, numbering, field.numbering, f"{where} / VECT_ASSE")
            if np.iscomplexobj(field.values):
                ctx.error("E-DYNA-COMPLEX", "a transient load must be real; this VECT_ASSE "
                          "is complex", path=_path(ctx, where, "VECT_ASSE"))
            vectors[:, i] = field.values
            if i == 0:
                imposed[:, i] = np.where(numbering.blocked, numbering.imposed_values, 0.0)
        else:
            if args.get("MODELE") is None:
                ctx.error("E-DYNA-MODELE", "an EXCIT by CHARGE needs MODELE",
                          path=_path(ctx, where, "CHARGE"), hint="give MODELE=...")
            vectors[:, i], imposed[:, i] = charge_vector(as_list(occ["CHARGE"]), numbering,
                                                         ctx, args)
            if scheme != "NEWMARK" and np.any(np.abs(imposed[:, i]) > 2.220446049250313e-16):
                ctx.error("E-DYNA-IMPOSED", f"{scheme} does not take nonzero imposed "
                          "displacements (the reference accepts them with NEWMARK only)",
                          path=_path(ctx, where, "CHARGE"), hint="use SCHEMA='NEWMARK'")
        g = occ.get("FONC_MULT", occ.get("ACCE"))
        multipliers.append(g if g is not None else float(occ.get("COEF_MULT", 1.0)))
    return PhysicalLoad(vectors=vectors, multipliers=multipliers, imposed=imposed, ctx=ctx)


# ----------------------------------------------------------------------------- time grid


def _groups_of(instants: np.ndarray) -> list[Group]:
    """One group per run of equal steps (relative 1e-6): its step is the run's mean, its
    instants the list's own values."""
    steps = np.diff(instants)
    groups: list[Group] = []
    start = 0
    for k in range(1, steps.size + 1):
        if k == steps.size or abs(steps[k] - steps[start]) > 1e-6 * abs(steps[start]):
            count = k - start
            step = (instants[k] - instants[start]) / count
            groups.append(Group(step=float(step), instants=instants[start + 1:k + 1].copy()))
            start = k
    return groups


def time_groups(args: dict[str, Any], t_state: float | None,
                ctx: RunContext) -> tuple[float, list[Group]]:
    """t0 and the groups of steps (§2.4)."""
    inc = (args.get("INCREMENT") or [{}])[0]
    where = _path(ctx, "INCREMENT")
    if "LIST_INST" in inc:
        values = np.asarray(inc["LIST_INST"].values, dtype=np.float64)
        if values.size < 2:
            ctx.error("E-DYNA-LIST-INST", "INCREMENT / LIST_INST needs two instants at least",
                      path=f"{where} / LIST_INST")
        if np.any(np.diff(values) <= 0):
            ctx.error("E-DYNA-LIST-INST", "INCREMENT / LIST_INST must increase strictly",
                      path=f"{where} / LIST_INST")
        if "NUME_FIN" in inc:
            last = int(inc["NUME_FIN"])
            if last < 1:
                ctx.error("E-DYNA-NUME-FIN", f"NUME_FIN = {last}: at least one step is "
                          "needed", path=f"{where} / NUME_FIN")
            values = values[:last + 1]
        elif "INST_FIN" in inc:
            t_fin = float(inc["INST_FIN"])
            if t_fin < values[-1]:
                h = np.diff(values)
                hits = np.flatnonzero(np.abs(values - t_fin) <= np.concatenate(
                    [h[:1], h]) / 10.0)
                if hits.size == 0:
                    ctx.error("E-DYNA-INST-FIN", f"INST_FIN = {t_fin:.10g} is not an instant "
                              "of LIST_INST", path=f"{where} / INST_FIN",
                              hint="give an instant of the list")
                values = values[:int(hits[0]) + 1]
        if t_state is not None:
            h = np.diff(values)
            hits = np.flatnonzero(np.abs(values - t_state) <= np.concatenate(
                [h[:1], h]) / 10.0)
            if hits.size == 0:
                ctx.error("E-DYNA-REPRISE", f"the initial instant {t_state:.10g} is not an "
                          "instant of INCREMENT / LIST_INST", path=f"{where} / LIST_INST")
            values = values[int(hits[0]):]
            values[0] = t_state
        if values.size < 2:
            ctx.error("E-DYNA-LIST-INST", "no step to compute after the initial instant",
                      path=f"{where} / LIST_INST")
        return float(values[0]), _groups_of(values)
    step = float(inc["PAS"])
    if step <= 0:
        ctx.error("E-DYNA-PAS", f"PAS = {step:g} must be positive", path=f"{where} / PAS")
    t0 = t_state if t_state is not None else float(inc.get("INST_INIT", 0.0))
    if "INST_FIN" not in inc:
        ctx.error("E-DYNA-INST-FIN", "INCREMENT with PAS needs INST_FIN", path=where)
    count = int(round((float(inc["INST_FIN"]) - t0) / step))
    if count < 1:
        ctx.error("E-DYNA-INST-FIN", f"INST_FIN = {float(inc['INST_FIN']):.10g} leaves no "
                  f"step after {t0:.10g}", path=f"{where} / INST_FIN")
    return t0, [Group(step=step, instants=t0 + step * np.arange(1, count + 1))]


# ----------------------------------------------------------------------------- archive


def archived_steps(args: dict[str, Any], t0: float, instants: np.ndarray,
                   ctx: RunContext) -> np.ndarray:
    """Step numbers (1-based) archived (§2.7): every step, PAS_ARCH multiples, or the
    requested instants; the last step always."""
    occurrence = (args.get("ARCHIVAGE") or [{}])[0]
    n = instants.size
    if "PAS_ARCH" in occurrence:
        every = int(occurrence["PAS_ARCH"])
        if every < 1:
            ctx.error("E-DYNA-PAS-ARCH", f"PAS_ARCH = {every} must be 1 or more",
                      path=_path(ctx, "ARCHIVAGE", "PAS_ARCH"))
        chosen = set(range(every, n + 1, every))
    elif "INST" in occurrence or "LIST_INST" in occurrence:
        wanted = (np.atleast_1d(np.asarray(occurrence["INST"], dtype=np.float64))
                  if "INST" in occurrence else np.asarray(occurrence["LIST_INST"].values))
        criterion = str(occurrence.get("CRITERE", "RELATIF"))
        precision = float(occurrence.get("PRECISION", 1e-6))
        chosen = set()
        for k, tau in enumerate(wanted.tolist()):
            if k == 0 and abs(tau - t0) <= precision:
                continue
            limit = precision * abs(tau) if criterion == "RELATIF" else precision
            hits = np.flatnonzero(np.abs(instants - tau) <= limit)
            if hits.size != 1:
                ctx.error("E-DYNA-ARCH-INST", f"the archived instant {tau:.10g} matches "
                          f"{hits.size} computed instants (one is needed)",
                          path=_path(ctx, "ARCHIVAGE", "INST"),
                          hint="give instants of the time grid, or change PRECISION")
            chosen.add(int(hits[0]) + 1)
    else:
        chosen = set(range(1, n + 1))
    chosen.add(n)
    return np.asarray(sorted(chosen), dtype=np.int64)


class Archive:
    """The ranks being written: rank 0 = initial state, then the archived steps."""

    def __init__(self, size: int, excluded: set[str], count: int):
        self.excluded = excluded
        self.instants: list[float] = []
        self.fields = {name: np.full((count, size), np.nan) for name in FIELDS}
        self.rank = 0

    def store(self, t: float, state: State, last: bool = False) -> None:
        row = self.rank
        self.instants.append(t)
        for name, values in zip(FIELDS, (state.u, state.v, state.a), strict=True):
            if last or name not in self.excluded:
                self.fields[name][row] = values
        self.rank += 1

    def trimmed(self) -> dict[str, np.ndarray]:
        return {name: values[:self.rank] for name, values in self.fields.items()}


# ----------------------------------------------------------------------------- energies


class EnergyBalance:
    """PARA_CALC rows (§2.8), cumulated per computed step."""

    def __init__(self, system: PhysicalSystem, start: State, reuse: int):
        self.system = system
        self.reuse = reuse
        self.rows: list[tuple[float, ...]] = []
        self.totals = np.zeros(6)
        self.first_force = (system.stiffness @ start.u + system.mass @ start.a
                            + system.c_times(start.v))
        self.blocked = system.constraints.blocked_indices

    def _reaction(self, state: State) -> np.ndarray:
        """Bᵀλ on the blocked rows: the reaction the supports exert."""
        s = self.system
        if not self.blocked.size:
            return np.zeros(0)
        rows = (s.mass @ state.a + s.stiffness @ state.u + s.c_times(state.v)
                - state.force)
        return rows[self.blocked]

    def step(self, t: float, old: State, new: State, first: bool) -> None:
        s = self.system
        du, u_mean = new.u - old.u, 0.5 * (new.u + old.u)
        dv, v_mean = new.v - old.v, 0.5 * (new.v + old.v)
        f_old = self.first_force if first else old.force
        w_int = float(du @ (s.stiffness @ u_mean))
        e_cin = float(v_mean @ (s.mass @ dv))
        multiplier_work = 0.0
        if self.blocked.size:
            reaction = 0.5 * (self._reaction(old) + self._reaction(new))
            multiplier_work = float(reaction @ du[self.blocked])
        w_ext = multiplier_work + float(0.5 * (f_old + new.force) @ du)
        f_am_old = old.f_amor if old.f_amor.size else np.zeros_like(du)
        f_am_new = new.f_amor if new.f_amor.size else np.zeros_like(du)
        amor = float(du @ (0.5 * (f_am_old + f_am_new)))
        if s.damping is not None:
            amor += float(du @ (s.damping @ v_mean))
        liai = 0.0
        scheme = w_ext - e_cin - w_int - amor - liai
        self.totals += np.asarray([w_ext, e_cin, w_int, amor, liai, scheme])
        self.rows.append((float(self.reuse), t, *self.totals.tolist()))

    def table(self) -> Table:
        types = {name: ("I" if name == "NUME_REUSE" else "R") for name in ENERGY_COLUMNS}
        rows = [{name: (int(v) if name == "NUME_REUSE" else float(v))
                 for name, v in zip(ENERGY_COLUMNS, row, strict=True)} for row in self.rows]
        return Table(columns=list(ENERGY_COLUMNS), types=types, rows=rows,
                     title="PARA_CALC")


# ----------------------------------------------------------------------------- command


def _initial_state(args: dict[str, Any], system: PhysicalSystem, numbering: DofNumbering,
                   ctx: RunContext) -> tuple[State | None, PhysicalTransient | None, int]:
    """(state, previous result, its rank) from ETAT_INIT RESULTAT; or a state from
    DEPL/VITE/ACCE at an instant fixed later (t filled by the caller); or (None, ...)."""
    occurrence = (args.get("ETAT_INIT") or [None])[0]
    n = len(numbering.dofs)
    if occurrence is None:
        return None, None, -1
    if "RESULTAT" in occurrence:
        from ressort.store.views import read_back

        previous: PhysicalTransient = read_back(occurrence["RESULTAT"], ctx.store)
        if not same_numbering(previous.numbering, numbering):
            ctx.error("E-DYNA-NUMBERING", "ETAT_INIT / RESULTAT is not on the numbering of "
                      "MATR_MASS", path=_path(ctx, "ETAT_INIT", "RESULTAT"))
        orders = previous.order_numbers
        instants = np.asarray(previous.instants, dtype=np.float64)
        if "NUME_ORDRE" in occurrence:
            hits = np.flatnonzero(orders == int(occurrence["NUME_ORDRE"]))
            what = f"order {int(occurrence['NUME_ORDRE'])}"
        elif "INST_INIT" in occurrence:
            tau = float(occurrence["INST_INIT"])
            precision = float(occurrence.get("PRECISION", 1e-6))
            limit = precision * abs(tau) if occurrence.get("CRITERE", "RELATIF") == \
                "RELATIF" else precision
            hits = np.flatnonzero(np.abs(instants - tau) <= limit)
            what = f"instant {tau:.10g}"
        else:
            hits = np.asarray([instants.size - 1])
            what = "the last order"
        if hits.size == 0:
            ctx.error("E-DYNA-REPRISE", f"ETAT_INIT / RESULTAT has no {what}",
                      path=_path(ctx, "ETAT_INIT"))
        row = int(hits[0])
        vectors = []
        for name in FIELDS:
            values = np.asarray(previous.fields[name][row]) if name in previous.fields \
                else np.full(n, np.nan)
            if np.isnan(values).any():
                ctx.error("E-DYNA-REPRISE", f"ETAT_INIT / RESULTAT holds no {name} at "
                          f"{what} (CHAM_EXCLU?)", path=_path(ctx, "ETAT_INIT", "RESULTAT"))
            vectors.append(values.astype(np.float64))
        t = float(instants[row])
        state = State(t, *vectors, force=system.force(t))
        return state, previous, row
    fields = {}
    for name in FIELDS:
        field = occurrence.get(name)
        if field is None:
            continue
        check_numbering(ctx, numbering, field.numbering, f"ETAT_INIT / {name}")
        fields[name] = np.asarray(field.values, dtype=np.float64).copy()
    zeros = np.zeros(n)
    return State(np.nan, fields.get("DEPL", zeros.copy()), fields.get("VITE", zeros.copy()),
                 fields.get("ACCE", np.full(n, np.nan)), force=zeros), None, -1


def _initial_acceleration(system: PhysicalSystem, state: State, ctx: RunContext) -> None:
    """M a0 = F(t0) − K u0 − C v0 with the constraints (blocked dofs: a0 = 0)."""
    rhs = state.force - system.stiffness @ state.u - system.c_times(state.v) \
        - system.amortisation(state.v)
    try:
        state.a = ConstrainedSolver(system.mass, system.constraints).solve(rhs)
    except SingularSystem:
        ctx.error("E-DYNA-MASS-SINGULAR", "the initial acceleration cannot be computed: the "
                  "mass matrix is singular on the free dofs",
                  hint="give ETAT_INIT / ACCE, or put mass on every free dof",
                  path=_path(ctx, "ETAT_INIT"))


def _modal_damping(args: dict[str, Any], numbering: DofNumbering, ctx: RunContext):
    occurrence = (args.get("AMOR_MODAL") or [None])[0]
    if occurrence is None:
        return None
    basis = occurrence.get("MODE_MECA")
    if basis is None:
        ctx.error("E-DYNA-AMOR-MODAL", "AMOR_MODAL needs MODE_MECA", path=_path(
            ctx, "AMOR_MODAL"))
    count = min(int(occurrence.get("NB_MODE", 9999)), basis.n_modes)
    ratios = np.atleast_1d(np.asarray(occurrence.get("AMOR_REDUIT", (0.0,)), dtype=float))
    if ratios.size < count:
        ratios = np.concatenate([ratios, np.full(count - ratios.size, ratios[-1])])
    ratios = ratios[:count]
    stiffness = basis.stiffness
    if stiffness is None:
        ctx.error("E-DYNA-AMOR-MODAL", "the AMOR_MODAL basis has no stiffness matrix",
                  path=_path(ctx, "AMOR_MODAL", "MODE_MECA"))
    shapes = np.asarray(basis.shapes[:, :count], dtype=np.float64)
    b = np.asarray(stiffness.sparse @ shapes)
    b[numbering.blocked] = 0.0
    omega = 2.0 * math.pi * np.asarray(basis.frequencies[:count], dtype=np.float64)
    scale = 2.0 * ratios / (np.asarray(basis.mass_gene[:count]) * omega ** 3)

    def force(v: np.ndarray) -> np.ndarray:
        return b @ (scale * (b.T @ v))

    return force


def _check_support_motion(args: dict[str, Any], ctx: RunContext) -> None:
    """MULT_APPUI='OUI' (§1.10): the load stays VECT_ASSE × ACCE(t) and the unknowns are
    relative to the supports, so the drive changes nothing the transient integrates; its
    data are checked as the modal transient checks them (MODE_STAT holding the static
    mode of each support node in DIRECTION). The reference's absolute fields are never
    filled (§1.10), and none are made here. AMOR_MODAL, whose damping would act on the
    absolute velocity, is refused with it."""
    from ressort.commands.seismic import support_motions

    if not any(o.get("MULT_APPUI") == "OUI" for o in args.get("EXCIT") or []):
        return
    if args.get("AMOR_MODAL"):
        ctx.error("E-NOT-SUPPORTED", "AMOR_MODAL with MULT_APPUI on the physical basis (a "
                  "modal damping on the absolute velocity) is not supported",
                  path=_path(ctx, "AMOR_MODAL"), hint="give the damping as MATR_AMOR")
    support_motions(args, None, ctx)


def physical_transient(args: dict[str, Any], ctx: RunContext) -> PhysicalTransient:
    mass: AssembledMatrix = args["MATR_MASS"]
    stiffness: AssembledMatrix = args["MATR_RIGI"]
    damping: AssembledMatrix | None = args.get("MATR_AMOR")
    numbering = mass.numbering
    check_numbering(ctx, numbering, stiffness.numbering, "MATR_RIGI")
    if damping is not None:
        check_numbering(ctx, numbering, damping.numbering, "MATR_AMOR")
    for name, matrix in (("MATR_MASS", mass), ("MATR_RIGI", stiffness),
                         ("MATR_AMOR", damping)):
        if matrix is not None and np.iscomplexobj(matrix.sparse.data):
            ctx.error("E-DYNA-COMPLEX", f"{name} is complex: a transient takes real matrices",
                      path=_path(ctx, name))
    schema = (args.get("SCHEMA_TEMPS") or [{}])[0]
    scheme = str(schema.get("SCHEMA", "NEWMARK"))
    if damping is None:
        ctx.info("no damping matrix (MATR_AMOR): C = 0")
    constraints = Constraints.of(len(numbering.dofs), numbering.blocked, numbering.relations)
    if scheme in ("DIFF_CENTRE", "ADAPT_ORDRE2"):
        if mass.option != "MASS_MECA_DIAG":
            ctx.error("E-DYNA-MASS-DIAG", f"{scheme} needs a lumped mass matrix assembled "
                      "with OPTION='MASS_MECA_DIAG'", path=_path(ctx, "MATR_MASS"),
                      hint="assemble the mass with OPTION='MASS_MECA_DIAG', or use NEWMARK")
        if numbering.relations:
            ctx.error("E-DYNA-RELATIONS", f"{scheme} does not take linear relations "
                      "(LIAISON_DDL)", path=_path(ctx, "MATR_RIGI"), hint="use NEWMARK")
    load = physical_load(args, numbering, ctx, scheme)
    _check_support_motion(args, ctx)
    system = PhysicalSystem(
        mass=mass.sparse.tocsr(), stiffness=stiffness.sparse.tocsr(),
        damping=damping.sparse.tocsr() if damping is not None else None,
        constraints=constraints, force=load.force, imposed=load.imposed_at,
        modal_damping=_modal_damping(args, numbering, ctx))
    start, previous, previous_row = _initial_state(args, system, numbering, ctx)
    t_state = start.t if previous is not None else None
    if scheme == "ADAPT_ORDRE2":
        inc = (args.get("INCREMENT") or [{}])[0]
        if "PAS" not in inc:
            ctx.error("E-SCHEME-PAS", "ADAPT_ORDRE2 needs INCREMENT / PAS (and INST_FIN)",
                      path=_path(ctx, "INCREMENT"), hint="give PAS and INST_FIN")
        t0 = t_state if t_state is not None else float(inc.get("INST_INIT", 0.0))
        groups: list[Group] = []
    else:
        t0, groups = time_groups(args, t_state, ctx)
    if start is None:  # §2.5: no ETAT_INIT, everything 0 even when F(t0) ≠ 0
        n = len(numbering.dofs)
        start = State(t0, np.zeros(n), np.zeros(n), np.zeros(n), force=system.force(t0))
    elif previous is None:
        start.t = t0
        start.force = system.force(t0)
        if np.isnan(start.a).any():
            _initial_acceleration(system, start, ctx)
    start.f_amor = system.amortisation(start.v)
    reuse = previous is not None and ctx.call.target is not None and \
        previous.name == ctx.call.target
    excluded = {str(x) for x in as_list((args.get("ARCHIVAGE") or [{}])[0].get("CHAM_EXCLU"))}
    energy = EnergyBalance(system, start, 0) if args.get("ENERGIE") else None
    stop = ctx.stop_if_interrupted
    try:
        if scheme == "ADAPT_ORDRE2":
            result = _run_adapt(args, system, start, numbering, excluded, energy, ctx, stop)
        else:
            result = _run_fixed(args, scheme, schema, system, numbering, start, groups,
                                excluded,
                                energy, ctx, stop)
    except SchemeRefusal as refusal:
        ctx.error(refusal.code, refusal.message, hint=refusal.hint,
                  path=_path(ctx, "SCHEMA_TEMPS"))
    except SingularSystem as error:
        ctx.error("E-DYNA-SINGULAR", f"the iteration matrix is singular ({error})",
                  hint="check that every free dof has stiffness or mass",
                  path=_path(ctx, "MATR_RIGI"))
    if reuse:
        result = _continued(previous, previous_row, result)
    return result


def _run_fixed(args: dict[str, Any], scheme: str, schema: dict[str, Any],
               system: PhysicalSystem, numbering: DofNumbering, start: State,
               groups: list[Group], excluded: set[str],
               energy: EnergyBalance | None, ctx: RunContext, stop) -> PhysicalTransient:
    instants = np.concatenate([g.instants for g in groups])
    steps = archived_steps(args, start.t, instants, ctx)
    archive = Archive(len(start.u), excluded, steps.size + 1)
    archive.store(start.t, start)
    wanted = set(steps.tolist())
    last = int(instants.size)

    def sink(n: int, old: State, new: State) -> None:
        if energy is not None:
            energy.step(new.t, old, new, n == 1)
        if n in wanted and n != last:
            archive.store(new.t, new)

    if scheme == "NEWMARK":
        beta, gamma = float(schema.get("BETA", 0.25)), float(schema.get("GAMMA", 0.5))
        if beta == 0.0:
            ctx.error("E-DYNA-BETA", "NEWMARK with BETA = 0 is not defined (the reference "
                      "refuses it)", path=_path(ctx, "SCHEMA_TEMPS", "BETA"),
                      hint="use BETA > 0, or DIFF_CENTRE for an explicit scheme")
        if gamma < 0.5 or beta < 0.25 * (0.5 + gamma) * (0.5 * gamma):
            ctx.info(f"NEWMARK with BETA = {beta:g}, GAMMA = {gamma:g} is not "
                     "unconditionally stable")
        final = newmark(system, start, groups, beta, gamma, sink, stop)
        half = None
    elif scheme == "WILSON":
        final = wilson(system, start, groups, float(schema.get("THETA", 1.4)), sink, stop)
        half = None
    else:
        final, half = diff_centre(system, start, groups, sink, stop)
    if half is not None and "VITE" in excluded:  # §2.6 quirk: the half-step velocity
        final = State(final.t, final.u, half, final.a, final.force)
    archive.store(final.t, final, last=True)
    return _result(archive, numbering, energy)


def _run_adapt(args: dict[str, Any], system: PhysicalSystem, start: State,
               numbering: DofNumbering, excluded: set[str], energy: EnergyBalance | None,
               ctx: RunContext, stop) -> PhysicalTransient:
    inc = (args.get("INCREMENT") or [{}])[0]
    every = int((args.get("ARCHIVAGE") or [{}])[0].get("PAS_ARCH", 1))
    step = float(inc["PAS"])
    t_end = float(inc["INST_FIN"])
    settings = AdaptSettings(
        initial_step=step, t_end=t_end, coef_mult=float(inc.get("COEF_MULT_PAS", 1.1)),
        coef_divi=float(inc.get("COEF_DIVI_PAS", 1.3333334)),
        step_min=float(inc.get("PAS_MINI", step * float(inc.get("PAS_LIMI_RELA", 1e-6)))),
        points_per_period=int(inc.get("NB_POIN_PERIODE", 50)),
        max_tries=int(inc.get("NMAX_ITER_PAS", 16)),
        vite_min=str(as_list(inc.get("VITE_MIN", "NORM"))[0]), archive_every=every)
    expected = int(math.ceil((t_end - start.t) / (step * every))) + 2
    archive = Archive(len(start.u), excluded, expected + 1)
    archive.store(start.t, start)
    stored: list[tuple[float, State]] = []

    def sink(t: float, state: State) -> None:
        stored.append((t, state))

    components = [c for _, c in numbering.dofs]
    outcome = adapt_ordre2(system, start, settings, components, sink, stop)
    if outcome.warnings:
        ctx.warn("W-DYNA-ADAPT-ITER", f"ADAPT_ORDRE2 accepted {outcome.warnings} steps whose "
                 f"error was still above 1 after NMAX_ITER_PAS tries",
                 path=_path(ctx, "INCREMENT", "NMAX_ITER_PAS"))
    for k, (t, state) in enumerate(stored):
        if archive.rank >= archive.fields["DEPL"].shape[0]:
            break
        archive.store(t, state, last=k == len(stored) - 1)
    return _result(archive, numbering, energy)


def _result(archive: Archive, numbering: DofNumbering,
            energy: EnergyBalance | None) -> PhysicalTransient:
    result = PhysicalTransient(numbering=numbering, instants=np.asarray(
        archive.instants, dtype=np.float64), fields=archive.trimmed(), first_order=0)
    if energy is not None:
        result.tables["PARA_CALC"] = energy.table()
    return result


def _continued(previous: PhysicalTransient, row: int,
               result: PhysicalTransient) -> PhysicalTransient:
    """Reuse: the ranks up to the restart one, then the new ranks after it."""
    fields = {}
    for name in FIELDS:
        old = np.asarray(previous.fields.get(name, np.full((len(previous.instants),
                                                             result.fields[name].shape[1]),
                                                            np.nan)))[:row + 1]
        fields[name] = np.concatenate([old, result.fields[name][1:]])
    instants = np.concatenate([np.asarray(previous.instants)[:row + 1], result.instants[1:]])
    orders = np.concatenate([previous.order_numbers[:row + 1],
                             previous.order_numbers[row] + np.arange(1, len(result.instants))])
    merged = PhysicalTransient(numbering=result.numbering, instants=instants, fields=fields,
                               first_order=int(previous.order_numbers[0]), orders=orders)
    merged.tables.update(result.tables)
    return merged
