"""The catalog as data: every command is described, the schemas are consistent, and the
generated reference (docs/commands.md) matches the catalog."""

from __future__ import annotations

from pathlib import Path

import pytest

from ressort import catalog
from ressort.catalog import CATALOG, command_family
from ressort.catalog.check import _convert, _is_in
from ressort.catalog.docgen import generate
from ressort.catalog.schema import CO, Block, Factor, Simple
from ressort.catalog.values import MISSING

ROOT = Path(__file__).resolve().parents[2]

REQUIRED = {
    "session": ("DEBUT", "POURSUITE", "FIN", "DETRUIRE"),
    "mesh": ("LIRE_MAILLAGE", "DEFI_GROUP"),
    "material": ("DEFI_MATERIAU", "AFFE_MATERIAU"),
    "model": ("AFFE_MODELE", "AFFE_CARA_ELEM", "AFFE_CHAR_MECA"),
    "assembly": ("CALC_MATR_ELEM", "CALC_VECT_ELEM", "NUME_DDL", "ASSE_MATRICE", "ASSE_VECTEUR",
                 "ASSEMBLAGE"),
    "modal": ("MODE_ITER_SIMULT",),
    "fields": ("CREA_CHAMP",),
    "projection": ("PROJ_BASE", "NUME_DDL_GENE", "PROJ_MATR_BASE", "PROJ_VECT_BASE"),
    "functions": ("DEFI_LIST_REEL", "DEFI_FONCTION", "FORMULE", "CALC_FONC_INTERP"),
    "dynamics": ("DEFI_OBSTACLE", "DYNA_TRAN_MODAL", "DYNA_VIBRA"),
    "restitution": ("REST_GENE_PHYS",),
    "testing": ("TEST_RESU", "TEST_FONCTION"),
    "output": ("IMPR_RESU", "IMPR_FONCTION"),
    "tables": ("CREA_TABLE", "CALC_TABLE", "IMPR_TABLE", "TEST_TABLE"),
    "postpro": ("RECU_FONCTION", "RECU_GENE", "POST_DYNA_MODA_T"),
    "calculus": ("CALC_FONCTION", "INFO_FONCTION", "DEFI_NAPPE", "LIRE_FONCTION",
                 "DEFI_LIST_ENTI"),
}


@pytest.mark.parametrize("family", sorted(REQUIRED))
def test_every_command_is_in_the_catalog_with_its_family(family):
    for name in REQUIRED[family]:
        assert name in CATALOG, name
        assert command_family(name) == family
        assert CATALOG[name].family == family
    assert (ROOT / "engine" / "catalog" / f"{family}.py").is_file()


def test_unknown_family_raises():
    with pytest.raises(KeyError):
        command_family("NOT_A_COMMAND")


# Older commands and keywords that a dialect rule rewrites before validation: the catalog
# and the executor only ever see modern decks, so they describe none of these.
REWRITTEN_COMMANDS = {"MACRO_PROJ_BASE": "macro-proj-base", "REST_BASE_PHYS": "rest-base-phys",
                      "MACRO_MATR_ASSE": "macro-matr-asse", "AFFE_CHAM_NO": "affe-cham-no"}
_OLD_TEST_VALUES = ("VALE", "VALE_I", "VALE_C", "VERSION")
REWRITTEN_KEYWORDS = {
    ("MODE_ITER_SIMULT",): ("MATR_A", "MATR_B", "MATR_C"),
    ("PROJ_BASE",): ("PROFIL",),
    ("PROJ_BASE", "MATR_ASSE_GENE"): ("PROFIL",),
    ("DYNA_TRAN_MODAL",): ("METHODE", "MASS_GENE", "RIGI_GENE", "AMOR_GENE", "AMOR_REDUIT",
                           "LIST_AMOR", "NMAX_ITER", "RESI_RELA", "LAMBDA"),
    ("DYNA_TRAN_MODAL", "EXCIT"): ("VECT_GENE", "NUME_MODE"),
    ("DYNA_TRAN_MODAL", "ETAT_INIT"): ("RESU_GENE", "DEPL_INIT_GENE", "VITE_INIT_GENE",
                                       "INIT_GENE"),
    ("DYNA_TRAN_MODAL", "CHOC"): ("NOEU_1", "NOEU_2"),
    ("TEST_RESU", "RESU"): _OLD_TEST_VALUES,
    ("TEST_RESU", "CHAM_NO"): _OLD_TEST_VALUES,
    ("TEST_RESU", "GENE"): _OLD_TEST_VALUES,
}


@pytest.mark.parametrize("old, rule", sorted(REWRITTEN_COMMANDS.items()))
def test_older_command_names_are_rewritten_not_described(old, rule):
    from ressort.commands import load_all
    from ressort.dialects.rules import BY_NAME

    assert old not in CATALOG and old not in load_all()
    assert old in BY_NAME[rule].before and old not in BY_NAME[rule].after


@pytest.mark.parametrize("where", sorted(REWRITTEN_KEYWORDS))
def test_older_keywords_are_rewritten_not_described(where):
    command, *factors = where
    entries = CATALOG[command].entries
    for name in factors:
        entries = next(e for e in _flat(entries) if e.name == name).entries
    declared = {e.name for e in _flat(entries)}
    assert declared and not declared & set(REWRITTEN_KEYWORDS[where]), where


def _levels(entries: tuple, ancestors: frozenset[str] = frozenset()):
    """Yield (entries of one level, names visible to its conditions)."""
    names = frozenset(e.name for e in _flat(entries))
    yield entries, names | ancestors
    for entry in _flat(entries):
        if isinstance(entry, Factor):
            yield from _levels(entry.entries, names | ancestors)


def _flat(entries: tuple):
    for entry in entries:
        if isinstance(entry, Block):
            yield from _flat(entry.entries)
        else:
            yield entry


def _blocks(entries: tuple):
    for entry in entries:
        if isinstance(entry, Block):
            yield entry
            yield from _blocks(entry.entries)


def _simples(entries: tuple):
    for entry in _flat(entries):
        if isinstance(entry, Simple):
            yield entry
        else:
            yield from _simples(entry.entries)


@pytest.mark.parametrize("name", sorted(CATALOG))
def test_rules_and_conditions_name_declared_keywords(name):
    command = CATALOG[name]
    for rule in command.rules:
        declared = {e.name for e in _flat(command.entries)}
        assert set(rule.keywords) <= declared, (name, rule.describe())
    for entries, visible in _levels(command.entries):
        level = {e.name for e in _flat(entries)}
        factors = [e for e in _flat(entries) if isinstance(e, Factor)]
        for block in _blocks(entries):
            assert set(block.condition.keywords()) <= visible, (name, block.condition.describe())
            for rule in block.rules:
                assert set(rule.keywords) <= level, (name, rule.describe())
        for factor in factors:
            inner = {e.name for e in _flat(factor.entries)}
            for rule in factor.rules:
                assert set(rule.keywords) <= inner, (name, factor.name, rule.describe())


@pytest.mark.parametrize("name", sorted(CATALOG))
def test_defaults_allowed_values_and_outputs_are_consistent(name):
    command = CATALOG[name]
    for simple in _simples(command.entries):
        if simple.default is not MISSING:
            defaults = simple.default if isinstance(simple.default, tuple) else (simple.default,)
            for value in defaults:
                assert any(_convert(t, value)[0] for t in simple.types), (name, simple.name)
                if simple.into is not None:
                    assert _is_in(value, simple.into), (name, simple.name, value)
            if simple.max is not None:
                assert len(defaults) <= simple.max, (name, simple.name)
        if isinstance(simple.unsupported, dict) and simple.into is not None:
            assert set(simple.unsupported) <= set(simple.into), (name, simple.name)
        if simple.produces is not None:
            assert CO in simple.types, (name, simple.name)
        if CO in simple.types:
            assert simple.produces is not None and command.kind == "macro", (name, simple.name)


def test_the_generated_reference_is_up_to_date():
    from ressort.catalog import _FAMILY_OF

    text = (ROOT / "docs" / "commands.md").read_text(encoding="utf-8")
    assert text == generate(CATALOG, _FAMILY_OF), \
        "run: python -m ressort.catalog.docgen > docs/commands.md"


def test_the_reference_documents_every_command_and_diagnostic_code():
    text = (ROOT / "docs" / "commands.md").read_text(encoding="utf-8")
    for name in CATALOG:
        assert f"### {name}\n" in text
    for code in ("E-CATALOG-UNKNOWN-KEYWORD", "E-CATALOG-CONCEPT-TYPE", "E-NOT-SUPPORTED",
                 "E-REUSE", "E-NAME-UNDEFINED", "E-CATALOG-POSITIONAL"):
        assert f"`{code}`" in text


def test_era_defaults_that_matter():
    """Defaults that changed across versions, as the catalog of the targeted era says."""
    dtm = CATALOG["DYNA_TRAN_MODAL"]
    schema_temps = next(e for e in dtm.entries if getattr(e, "name", "") == "SCHEMA_TEMPS")
    scheme = next(e for e in schema_temps.entries if getattr(e, "name", "") == "SCHEMA")
    assert scheme.default == "NEWMARK" and "EULER" in scheme.into
    bound = catalog.bind("TEST_RESU", {"CHAM_NO": {"CHAM_GD": _Concept(), "NOEUD": "N",
                                                   "NOM_CMP": "DX", "VALE_CALC": 1.0}})
    occurrence = bound["CHAM_NO"][0]
    assert occurrence["TOLE_MACHINE"] == 1.0e-6 and occurrence["CRITERE"] == "RELATIF"


class _Concept:
    type_name = "cham_no"
    name = "U"
