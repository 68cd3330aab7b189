"""Seismic loads: CALC_CHAR_SEISME.

Facts from the reference code's 2013 catalog (calc_char_seisme) and the spec
(seismic_phys_harm.md §1.3): MATR_MASS and DIRECTION are mandatory, exactly one of
MONO_APPUI and MODE_STAT; with MODE_STAT, exactly one of NOEUD and GROUP_NO names the
support nodes. DIRECTION takes 3 or 6 values (DX, DY, DZ, DRX, DRY, DRZ), normalised.
The excitation keywords of the transients (EXCIT / MULT_APPUI, MODE_STAT) are in
dynamics.py; their implementation is in commands/seismic.py.
"""

from __future__ import annotations

from ressort.catalog.common import title
from ressort.catalog.schema import (
    MANY,
    NODE,
    NODE_GROUP,
    REAL,
    TEXT,
    UN_PARMI,
    Block,
    Command,
    Present,
    Simple,
)

CALC_CHAR_SEISME = Command(
    "CALC_CHAR_SEISME",
    Simple("MATR_MASS", "matr_asse_depl_r", mandatory=True, doc="mass matrix M"),
    Simple("DIRECTION", REAL, mandatory=True, min=3, max=6,
           doc="direction of the ground motion (3 or 6 values, normalised)"),
    Simple("MONO_APPUI", TEXT, into=("OUI",),
           doc="one rigid support: F = −M Δ on every dof of the direction's components"),
    Simple("MODE_STAT", "mode_meca",
           doc="static modes (MODE_STATIQUE / MODE_STAT) of the support nodes"),
    Block(Present("MODE_STAT"),
          Simple("NOEUD", NODE, max=MANY, doc="the support nodes of this excitation"),
          Simple("GROUP_NO", NODE_GROUP, max=MANY, doc="... as groups"),
          rules=(UN_PARMI("NOEUD", "GROUP_NO"),)),
    title(),
    rules=(UN_PARMI("MONO_APPUI", "MODE_STAT"),),
    result="cham_no",
    doc="The seismic load vector: −M Δ (MONO_APPUI) or −M Ψ Δ of the support nodes "
        "(MODE_STAT), blocked dofs set to 0 in the second case.")

COMMANDS = (CALC_CHAR_SEISME,)
