"""The independent solution of decks/beam_choc_stop: the deck's six-mode system,
integrated with scipy's DOP853 (rtol 1e-11), restarted at every contact switch.

Inputs are read from the deck's results file (modes, generalized mass and stiffness,
projected force, mode shapes at midspan), so the check is of the time integration and
the contact force, not of the modes (tests/test_beams.py checks those).
Run as a script to print the reference values written in the deck.
"""

from __future__ import annotations

import sys
from pathlib import Path

import h5py
import numpy as np
from scipy.integrate import solve_ivp

F0, FREQ, GAP, K_CONTACT = 20.0, 15.0, 0.002, 1.0e5
INSTANTS = (0.05, 0.1, 0.15, 0.2, 0.25, 0.3)


def modal_system(results: Path) -> tuple[np.ndarray, ...]:
    """(mass, stiffness, force, shape of DZ at midspan) per mode, from the results file."""
    with h5py.File(results, "r") as store:
        concepts = store["concepts"]
        mass = np.diag(concepts["MGEN/values"][()])
        stiffness = np.diag(concepts["KGEN/values"][()])
        force = concepts["FGEN/values"][()]
        numbering = concepts["NUM"]
        nodes = numbering["dof_node"][()]
        components = [c.decode() if isinstance(c, bytes) else str(c)
                      for c in numbering["dof_component"][()]]
        row = next(i for i, (n, c) in enumerate(zip(nodes, components, strict=True))
                   if n == 5 and c == "DZ")  # N6, the midspan node
        shape = concepts["MODES/DEPL"][()][:, row]
    return mass, stiffness, force, shape


def solve(results: Path) -> np.ndarray:
    mass, stiffness, force, shape = modal_system(results)
    grid = np.arange(0.0, 0.31 + 1e-12, 1e-4)
    table = F0 * np.sin(2 * np.pi * FREQ * grid)  # the deck's tabulated, linearly interpolated
    n = len(mass)

    def rhs(t, y, contact):
        q, v = y[:n], y[n:]
        z = shape @ q
        push = np.interp(t, grid, table) * force
        if contact:
            push = push - K_CONTACT * (abs(z) - GAP) * np.sign(z) * shape
        return np.concatenate([v, (push - stiffness * q) / mass])

    def entering(t, y, contact):
        return abs(shape @ y[:n]) - GAP
    entering.terminal, entering.direction = True, 1.0

    def leaving(t, y, contact):
        return abs(shape @ y[:n]) - GAP
    leaving.terminal, leaving.direction = True, -1.0

    t, y, out = 0.0, np.zeros(2 * n), []
    pending = list(INSTANTS)
    contact = False
    while pending:
        run = solve_ivp(rhs, (t, pending[-1]), y, method="DOP853", rtol=1e-11, atol=1e-14,
                        events=leaving if contact else entering, args=(contact,),
                        dense_output=True, max_step=1e-3)
        end = run.t[-1]
        while pending and pending[0] <= end:
            out.append(shape @ run.sol(pending.pop(0))[:n])
        t, y = end, run.y[:, -1]
        if run.status == 1:  # a contact switch: restart on the other side
            contact = not contact
    return np.asarray(out)


if __name__ == "__main__":
    print([repr(float(v)) for v in solve(Path(sys.argv[1]))])
