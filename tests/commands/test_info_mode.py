"""INFO_MODE: Sturm counts per interval against closed forms and numpy's eigvalsh, the
moved bounds, the table, and a deck testing NB_MODE with TEST_TABLE."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest
from support.diagnostics import error_of
from support.structure import assembled, chain_structure, context, dis_t, mesh, run

from ressort.interpreter.pipeline import run_deck

TWO_PI = 2.0 * np.pi
DECKS = Path(__file__).resolve().parents[2] / "decks"


def _frequency(omega2: float) -> float:
    return np.sqrt(omega2) / TWO_PI


def test_counts_per_interval_match_the_closed_form():
    """The chain of support.structure: ω² = (3 ∓ √3)/2, i.e. 0.1595 and 0.3089 Hz."""
    ctx = context()
    model, cara, load = chain_structure(ctx)
    _, stiffness, mass = assembled(model, cara, (load,), ctx)
    low, high = (_frequency((3.0 - np.sqrt(3.0)) / 2.0), _frequency((3.0 + np.sqrt(3.0)) / 2.0))
    table = run("INFO_MODE", ctx, MATR_RIGI=stiffness, MATR_MASS=mass,
                FREQ=(0.0, 0.5 * (low + high), 1.0, 2.0))
    assert table.column("NB_MODE") == [1, 1, 0]
    assert table.columns[:2] == ["FREQ_MIN", "FREQ_MAX"] and table.columns[-1] == "NB_MODE"
    assert table.types["NB_MODE"] == "I" and table.column("CENTRE_R") == [None] * 3
    assert table.column("BORNE_MIN_EFFECT") == [0.0, 0.5 * (low + high), 1.0]


def test_counts_match_eigvalsh_on_a_random_chain():
    rng = np.random.default_rng(3)
    count = 8
    springs, masses = rng.uniform(1.0, 5.0, count), rng.uniform(0.5, 2.0, count)
    ctx = context()
    model = dis_t(mesh([(float(i), 0.0, 0.0) for i in range(count)],
                       segments=tuple((i, i + 1) for i in range(count - 1))), ctx)
    discret = [{"MAILLE": ("P1",), "CARA": "K_T_D_N", "VALE": (springs[0], 1.0, 1.0)}]
    discret += [{"MAILLE": (f"S{i}",), "CARA": "K_T_D_L", "VALE": (springs[i], 0.0, 0.0)}
                for i in range(1, count)]
    discret += [{"MAILLE": (f"P{i + 1}",), "CARA": "M_T_D_N", "VALE": (masses[i],)}
                for i in range(count)]
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=discret)
    load = run("AFFE_CHAR_MECA", ctx, MODELE=model,
               DDL_IMPO=[{"TOUT": "OUI", "DY": 0.0, "DZ": 0.0}])
    _, stiffness, mass = assembled(model, cara, (load,), ctx)
    k = np.diag(np.concatenate((springs[:1], np.zeros(count - 1))))
    for i in range(1, count):
        k[i - 1:i + 1, i - 1:i + 1] += springs[i] * np.array([[1.0, -1.0], [-1.0, 1.0]])
    scaled = k / np.sqrt(np.outer(masses, masses))
    frequencies = np.sqrt(np.linalg.eigvalsh(scaled)) / TWO_PI
    bounds = (0.0, 0.1, 0.2, 0.3, 0.5, 1.0)
    table = run("INFO_MODE", ctx, MATR_RIGI=stiffness, MATR_MASS=mass, FREQ=bounds)
    expected = [int(((frequencies >= a) & (frequencies < b)).sum())
                for a, b in zip(bounds, bounds[1:], strict=False)]
    assert table.column("NB_MODE") == expected and sum(expected) == count


def test_a_zero_lower_bound_on_a_free_structure_moves_below_the_rigid_mode():
    """Free-free pair (k = 6, masses 2 and 3): at f = 0 K is singular, the bound becomes
    −SEUIL_FREQ, so the rigid mode is counted with the flexible one."""
    ctx = context()
    model = dis_t(mesh([(0.0, 0.0, 0.0), (1.0, 0.0, 0.0)], segments=((0, 1),)), ctx)
    cara = run("AFFE_CARA_ELEM", ctx, MODELE=model, DISCRET=[
        {"MAILLE": ("S1",), "CARA": "K_T_D_L", "VALE": (6.0, 0.0, 0.0)},
        {"MAILLE": ("P1",), "CARA": "M_T_D_N", "VALE": (2.0,)},
        {"MAILLE": ("P2",), "CARA": "M_T_D_N", "VALE": (3.0,)}])
    load = run("AFFE_CHAR_MECA", ctx, MODELE=model,
               DDL_IMPO=[{"TOUT": "OUI", "DY": 0.0, "DZ": 0.0}])
    _, stiffness, mass = assembled(model, cara, (load,), ctx)
    table = run("INFO_MODE", ctx, MATR_RIGI=stiffness, MATR_MASS=mass, FREQ=(0.0, 1.0),
                COMPTAGE=[{"SEUIL_FREQ": 0.02}])
    assert table.column("NB_MODE") == [2]
    assert table.column("BORNE_MIN_EFFECT") == [pytest.approx(-0.02, rel=1e-12)]


def test_bad_frequencies_are_refused():
    ctx = context()
    model, cara, load = chain_structure(ctx)
    _, stiffness, mass = assembled(model, cara, (load,), ctx)
    code, message, _ = error_of(lambda: run("INFO_MODE", ctx, MATR_RIGI=stiffness,
                                            MATR_MASS=mass, FREQ=(1.0, 1.0)))
    assert code == "E-MODES-FREQ" and "increasing" in message


def test_a_deck_tests_nb_mode(tmp_path: Path) -> None:
    """mass_spring_1dof's mesh, one oscillator at 5 Hz per direction X and Y."""
    deck = tmp_path / "case.comm"
    deck.write_text("""DEBUT()
MESH = LIRE_MAILLAGE()
MODEL = AFFE_MODELE(MAILLAGE=MESH,
                    AFFE=_F(TOUT='OUI', PHENOMENE='MECANIQUE', MODELISATION='DIS_T'))
K5 = (2. * pi * 5.) ** 2 * 2.
CARA = AFFE_CARA_ELEM(MODELE=MODEL,
                      DISCRET=(_F(GROUP_MA='MASS', CARA='K_T_D_N', VALE=(K5, 4. * K5, 1.)),
                               _F(GROUP_MA='MASS', CARA='M_T_D_N', VALE=2.)))
FIXED = AFFE_CHAR_MECA(MODELE=MODEL, DDL_IMPO=_F(NOEUD='N1', DZ=0.))
ASSEMBLAGE(MODELE=MODEL, CARA_ELEM=CARA, CHARGE=FIXED, NUME_DDL=CO('NUM'),
           MATR_ASSE=(_F(MATRICE=CO('K'), OPTION='RIGI_MECA'),
                      _F(MATRICE=CO('M'), OPTION='MASS_MECA')))
COUNT = INFO_MODE(MATR_RIGI=K, MATR_MASS=M, FREQ=(0., 7., 12.),
                  SOLVEUR=_F(METHODE='MULT_FRONT'))
TEST_TABLE(TABLE=COUNT, NOM_PARA='NB_MODE', FILTRE=_F(NOM_PARA='FREQ_MIN', VALE=0.),
           VALE_CALC_I=1)
TEST_TABLE(TABLE=COUNT, NOM_PARA='NB_MODE', FILTRE=_F(NOM_PARA='FREQ_MAX', VALE=12.),
           VALE_CALC_I=1)
FIN()
""")
    shutil.copy(DECKS / "mass_spring_1dof.mail", tmp_path / "case.mail")
    result = run_deck(deck, {20: tmp_path / "case.mail"}, tmp_path / "case.h5")
    assert result.status == "ok", [m.message for m in result.messages]
    assert len(result.tests) == 2
