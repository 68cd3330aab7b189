"""Material commands: DEFI_MATERIAU (ELAS) and AFFE_MATERIAU.

Facts from the reference code's version 11 stable catalog (2013, ``cataSTA11``) as far
as the structural decks use them: ELAS with E, NU (mandatory), RHO, ALPHA, AMOR_ALPHA,
AMOR_BETA, AMOR_HYST. AMOR_ALPHA multiplies the stiffness and AMOR_BETA the mass in
Rayleigh damping (elements.md §5). The many other behaviours of DEFI_MATERIAU are
recognised and reported as not supported.
"""

from __future__ import annotations

from ressort.catalog.common import cells, everything, info
from ressort.catalog.schema import (
    AU_MOINS_UN,
    MANY,
    REAL,
    UN_PARMI,
    Command,
    Factor,
    Simple,
)

_ONLY_ELAS = "Ressort computes the linear elastic behaviour ELAS only"
_OTHER_BEHAVIOURS = ("ELAS_FO", "ELAS_FLUI", "ELAS_ORTH", "ELAS_ISTR", "THER", "ECRO_LINE",
                     "TRACTION", "DIS_CONTACT", "DIS_ECRO_CINE", "ROUSSELIER", "VISCOCHAB",
                     "CIN1_CHAB", "LEMAITRE", "FLUENDO3D", "ECRO_PUIS", "PRAGER",
                     "MONO_VISC1", "FLUIDE", "ELAS_COQUE", "AMOR_HYST_FO")

DEFI_MATERIAU = Command(
    "DEFI_MATERIAU",
    Factor(
        "ELAS",
        Simple("E", REAL, mandatory=True, val_min=0.0, doc="Young's modulus"),
        Simple("NU", REAL, mandatory=True, val_min=-1.0, val_max=0.5, doc="Poisson's ratio"),
        Simple("RHO", REAL, doc="density (needed by every mass matrix)"),
        Simple("ALPHA", REAL, doc="thermal expansion; no effect in Ressort"),
        Simple("AMOR_ALPHA", REAL, doc="Rayleigh damping: coefficient of the stiffness"),
        Simple("AMOR_BETA", REAL, doc="Rayleigh damping: coefficient of the mass"),
        Simple("AMOR_HYST", REAL, doc="hysteretic damping; no effect on real matrices"),
        Simple("TEMP_DEF_ALPHA", REAL, doc="no effect in Ressort"),
        Simple("PRECISION", REAL, default=1.0, doc="no effect in Ressort"),
        Simple("K_DESSIC", REAL, default=0.0, doc="no effect in Ressort"),
        Simple("B_ENDOGE", REAL, default=0.0, doc="no effect in Ressort"),
        doc="isotropic linear elasticity"),
    *(Factor(name, open=True, unsupported=_ONLY_ELAS) for name in _OTHER_BEHAVIOURS),
    Simple("MATER", "mater", unsupported="extending a material (MATER=) is not supported"),
    info(default=None),
    result="mater",
    rules=(AU_MOINS_UN("ELAS", *_OTHER_BEHAVIOURS),),
    doc="Define a material (here: isotropic linear elasticity, ELAS).")

AFFE_MATERIAU = Command(
    "AFFE_MATERIAU",
    Simple("MAILLAGE", "maillage", doc="the mesh"),
    Simple("MODELE", "modele", doc="the model (its mesh is used)"),
    Factor("AFFE", everything(), *cells(),
           Simple("MATER", "mater", mandatory=True, max=MANY,
                  doc="the material (one per occurrence in Ressort)"),
           Simple("TEMP_REF", REAL, doc="reference temperature; no effect in Ressort"),
           max=MANY, status="o",
           rules=(UN_PARMI("TOUT", "GROUP_MA", "MAILLE"),),
           doc="materials per part of the mesh; a later occurrence overrides an earlier one"),
    Factor("AFFE_VARC", max=MANY, open=True,
           unsupported="command variables (temperature fields...) are not supported"),
    Factor("AFFE_COMPOR", max=MANY, open=True,
           unsupported="behaviour assignments (AFFE_COMPOR) are not supported"),
    result="cham_mater",
    rules=(AU_MOINS_UN("MAILLAGE", "MODELE"),),
    doc="Assign materials to the cells of a mesh.")

COMMANDS = (DEFI_MATERIAU, AFFE_MATERIAU)
