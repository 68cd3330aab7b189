"""Parse speed on a realistic 100 000-line deck (generated here, our own text), side by
side with Python's own ``ast.parse`` of the same text.

Run: ``python -m bench.parse_bench [lines]``. Our parser and ``ast.parse`` are timed in
turns (CPU time, best of 3 each); prints both, the rate in lines per second and the
ratio (target: at most 2x ``ast.parse``). Not a test: the figure depends on the machine.
"""

from __future__ import annotations

import ast as python_ast
import gc
import sys
import time

from ressort.syntax.parser import parse

_HEADER = """\
# -*- coding: utf-8 -*-
# Benchmark deck written for Ressort: a chain of discrete oscillators with shocks.
DEBUT(CODE=_F(NIV_PUB_WEB='INTERNET'), DEBUG=_F(SDVERI='OUI'))

MAIL = LIRE_MAILLAGE(UNITE=20, FORMAT='ASTER')
MAIL = DEFI_GROUP(reuse=MAIL, MAILLAGE=MAIL,
                  CREA_GROUP_MA=_F(NOM='TOUT', TOUT='OUI'),)
FREQ = 3.876
OMEGA = 2. * pi * FREQ
"""

_BLOCK = """\
# ---- oscillator {i}: stiffness, mass and obstacle
K{i} = 24674.E0 * (1.0 + {i} * 1.E-5)
M{i} = .5 + 0.25 * {i}
CARA{i} = AFFE_CARA_ELEM(MODELE=MODELE,
                        DISCRET=(_F(CARA='K_T_D_N', GROUP_MA='RESS{i}',
                                    VALE=(K{i}, 0., 0.),),
                                 _F(CARA='M_T_D_N', GROUP_MA='MASS{i}', VALE=M{i}),
                                 ),
                        )
FONC{i} = DEFI_FONCTION(NOM_PARA='INST', PROL_GAUCHE='CONSTANT',
                        VALE=(0.0, 0.0,
                              0.1, -0.9996E-6,
                              0.2, 1.5e-3,
                              0.3, 2e10,),
                        )
SINUS{i} = FORMULE(NOM_PARA='INST', VALE='AMPL*sin(OMEGA*INST) ')
PROJ_BASE(BASE=MODES, STOCKAGE='DIAG',
          MATR_ASSE_GENE=(_F(MATRICE=CO("MGEN{i}"), MATR_ASSE=MASS),
                          _F(MATRICE=CO("KGEN{i}"), MATR_ASSE=STIFF)),)
for j, coef in enumerate([0.1, 0.2, 0.3]):
    if j > 0 and coef < 1.0:
        TAB{i} = coef * K{i} ** 2 / (M{i} + j)
    else:
        TAB{i} = 0.
TEST_RESU(RESU=_F(RESULTAT=TRAN{i}, NUME_ORDRE=10, NOM_CHAM='DEPL', NOEUD='N{i}',
                  NOM_CMP='DX', VALE_CALC=1.23456789E-2, TOLE_MACHINE=1.E-6,
                  CRITERE='RELATIF', REFERENCE='ANALYTIQUE', VALE_REFE=0.012345),)
"""


def make_deck(lines: int) -> str:
    """A deck of about ``lines`` lines built from repeated realistic blocks."""
    parts = [_HEADER]
    count = _HEADER.count("\n")
    i = 0
    while count < lines:
        block = _BLOCK.format(i=i)
        parts.append(block)
        count += block.count("\n")
        i += 1
    parts.append("FIN()\n")
    return "".join(parts)


TARGET = 2.0


def main() -> None:
    lines = int(sys.argv[1]) if len(sys.argv) > 1 else 100_000
    deck = make_deck(lines)
    actual = deck.count("\n")
    start = time.perf_counter()
    parse("x = 1\n")  # grammar load, not part of the figure
    load = time.perf_counter() - start
    ours = theirs = float("inf")
    statements = 0
    for _ in range(3):  # interleaved: both see the same machine load
        start = time.process_time()
        module = parse(deck, "bench.comm")
        ours = min(ours, time.process_time() - start)
        statements = len(module.body)
        del module
        gc.collect()
        start = time.process_time()
        python_ast.parse(deck, "bench.comm")
        theirs = min(theirs, time.process_time() - start)
        gc.collect()
    ratio = ours / theirs
    verdict = "meets" if ratio <= TARGET else "does NOT meet"
    print(f"grammar load: {load * 1000:.0f} ms")
    print(f"{actual} lines, {len(deck)} characters, {statements} statements")
    print(f"ours: {ours * 1000:.0f} ms CPU ({actual / ours:,.0f} lines/s); "
          f"ast.parse: {theirs * 1000:.0f} ms CPU; ratio {ratio:.2f}x — {verdict} the "
          f"target (at most {TARGET:.0f}x)")


if __name__ == "__main__":
    main()
