"""RELA_EFFO_DEPL and RELA_EFFO_VITE: a force law of one nodal dof (longtail_nonlinear.md §5).

Each relation is attached to one dof (NOEUD, NOM_CMP) with ψ_j = mode j at that dof:

```
RELA_EFFO_DEPL:  x = Σ_j ψ_j q_j ;  f = RELATION(x) ;  F_j += ψ_j f
RELA_EFFO_VITE:  x = Σ_j ψ_j v_j ;  f = RELATION(x) ;  F_j += ψ_j f
```

f is *added* (the force the relation exerts on the structure); the velocity is the one
the scheme evaluates with (EULER's updated v, DEVOGE's provisional finite-difference
velocity, ADAPT's predicted vp2, a RUNGE_KUTTA stage's). The RELATION is a tabulated
function (linear interpolation with its prolongations) or a FORMULE of one parameter
(run as a postfix program, ``formula.py``), evaluated exactly at x. A tabulated
function with PROL='EXCLU' evaluated outside its abscissae gives a NaN force: the scheme
then stops with its non-finite-state status. Neither relation enters the stability
limit T_s. Order in one evaluation (§2.3): the link forces, every RELA_EFFO_DEPL in
occurrence order, then every RELA_EFFO_VITE.
"""

from __future__ import annotations

from .. import layout as L
from .._jit import kernel
from ..formula import run_program
from ..interpolation import interpolate


@kernel(inline=False)
def relation_value(e, x, table, rel_x, rel_y, program, constants, stack):
    """RELATION of relation ``e`` at ``x`` (NaN outside an EXCLU function's range).
    A compiled function of its own: relations and cracks call it from four places in
    a scheme, and inlined copies doubled EULER's compilation time."""
    start = table[e, L.R_START]
    stop = table[e, L.R_STOP]
    if table[e, L.R_FUNCTION] == L.EXC_FORMULA:
        return run_program(program, constants, start, stop, x, stack)
    value, defined = interpolate(rel_x[start:stop], rel_y[start:stop], table[e, L.R_LEFT],
                                 table[e, L.R_RIGHT], x)
    return value if defined else float("nan")


@kernel
def relation_forces(kind, q, v, table, shapes, rel_x, rel_y, program, constants, stack, r):
    """Add the generalized forces of every relation of ``kind`` (layout.REL_*) to ``r``,
    in occurrence order."""
    n = q.shape[0]
    for e in range(table.shape[0]):
        if table[e, L.R_KIND] != kind:
            continue
        x = 0.0
        for j in range(n):
            x += shapes[e, j] * (q[j] if kind == L.REL_DEPL else v[j])
        f = relation_value(e, x, table, rel_x, rel_y, program, constants, stack)
        for j in range(n):
            r[j] += shapes[e, j] * f
