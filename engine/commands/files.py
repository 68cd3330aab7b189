"""File commands: DEFI_FICHIER, TEST_FICHIER and PRE_IDEAS.

DEFI_FICHIER attaches a file to a logical unit for the commands that write on it
(IMPR_TABLE, IMPR_FONCTION...). A deck's path is taken from the run's folder (where the
results file goes); it may not leave that folder nor name one of the run's inputs, and
the folders it names (the reference's ``./REPE_OUT``) are made there. TEST_FICHIER counts
and sums the numbers of a printed file as the reference code's macro reads them
(longtail_commands.md §8.2): each digit counts, also those of names.
"""

from __future__ import annotations

import hashlib
import re
from pathlib import Path
from typing import Any

import numpy as np

from ressort.base.outcomes import TestOutcome
from ressort.commands import implements
from ressort.commands.context import RunContext
from ressort.commands.testing import compare
from ressort.formats.ideas import native_text, read_universal
from ressort.host.inputs import SMALL_FILE_LIMIT
from ressort.syntax.source import read_source

#: the numbers of a line, in the three passes of the reference's macro (each pass removes
#: what it found): with an exponent (D for E), then decimals, then unsigned integers
_EXPONENT = re.compile(r"[-+]?[0-9.]+[eED][-+]?[0-9]+")
_DECIMAL = re.compile(r"[-+]?[0-9]+\.[0-9]*")
_INTEGER = re.compile(r"[0-9]+")
#: lines per chunk, as the macro reads them (a number never spans two chunks)
_CHUNK = 1000


def deck_file(ctx: RunContext, text: str, path: str) -> Path:
    """The file a deck names (FICHIER=): inside the run's folder, else refused."""
    folder = ctx.run_folder()
    given = Path(text)
    if given.is_absolute():
        ctx.error("E-FILE-OUTSIDE", f"'{text}' is an absolute path: a deck's files stay "
                  "inside the run's folder", hint="write a path relative to the run's "
                  "folder, such as './REPE_OUT/file.txt'", path=path)
    where = (folder / given).resolve()
    if where != folder and folder not in where.parents:
        ctx.error("E-FILE-OUTSIDE", f"'{text}' leads out of the run's folder ({folder})",
                  hint="write a path inside the run's folder", path=path)
    return where


@implements("DEFI_FICHIER")
def defi_fichier(args: dict[str, Any], ctx: RunContext) -> None:
    """ASSOCIER: unit → file for the rest of the run (its folder made; emptied with
    ACCES='NEW', kept with 'APPEND' and 'OLD'); without FICHIER, the file the run
    attached to that unit, else ``fort.<unit>`` in the run's folder, as the reference
    names it; LIBERER: the unit forgotten (the file stays)."""
    action = args.get("ACTION", "ASSOCIER")
    unit, text = args.get("UNITE"), args.get("FICHIER")
    if action == "RESERVER":
        ctx.error("E-NOT-SUPPORTED", "DEFI_FICHIER ACTION='RESERVER' is not supported",
                  path="DEFI_FICHIER / ACTION")
    if action == "LIBERER":
        if unit is None:
            target = deck_file(ctx, str(text), "DEFI_FICHIER / FICHIER")
            unit = next((u for u, p in ctx.units.items() if Path(p).resolve() == target),
                        None)
        if unit is None or ctx.units.pop(unit, None) is None:
            ctx.warn("W-FILE-NOT-ATTACHED", f"DEFI_FICHIER LIBERER: no file is attached to "
                     f"{'unit ' + str(unit) if unit is not None else repr(text)}",
                     path="DEFI_FICHIER")
        return
    if unit is None:
        ctx.error("E-NOT-SUPPORTED", "DEFI_FICHIER without UNITE (a free unit number returned "
                  "as a concept) is not supported", hint="give UNITE=n",
                  path="DEFI_FICHIER / FICHIER")
    if text is None:  # the unit alone: the file the run already gives it, else fort.n
        attached = ctx.units.get(unit)
        where = Path(attached).resolve() if attached is not None \
            else ctx.run_folder() / f"fort.{unit}"
    else:
        where = deck_file(ctx, str(text), "DEFI_FICHIER / FICHIER")
    if args.get("ACCES") == "OLD" and not where.exists():
        ctx.error("E-UNIT", f"DEFI_FICHIER ACCES='OLD': '{text}' does not exist",
                  path="DEFI_FICHIER / FICHIER")
    previous = ctx.units.get(unit)
    ctx.units[unit] = where
    ctx.output_path(unit)  # refused when it is one of the run's inputs
    if previous is not None and Path(previous).resolve() != where:
        ctx.info(f"DEFI_FICHIER: unit {unit} now designates {where} (was {previous})")
    where.parent.mkdir(parents=True, exist_ok=True)
    if args.get("ACCES", "NEW") == "NEW" and args.get("TYPE", "ASCII") == "ASCII":
        where.write_bytes(b"")  # a new file: what a previous run printed there is gone


def file_numbers(text: str, ignore: list[str]) -> tuple[list[float], str]:
    """The numbers of ``text`` as the reference's TEST_FICHIER reads them (lines that
    match an ``ignore`` expression dropped), and the text left without them."""
    patterns = [re.compile(expression) for expression in ignore]
    lines = [line for line in text.splitlines(keepends=True)
             if not any(p.search(line) for p in patterns)]
    numbers: list[float] = []
    rest: list[str] = []
    for start in range(0, len(lines), _CHUNK):
        chunk = "".join(lines[start:start + _CHUNK])
        for pattern in (_EXPONENT, _DECIMAL, _INTEGER):
            found = pattern.findall(chunk)
            numbers += [_number(n) for n in found]
            chunk = pattern.sub("", chunk)
        rest.append(chunk)
    return numbers, "".join(rest)


def _number(text: str) -> float:
    try:
        return float(text.replace("D", "E"))
    except ValueError:  # '1.2.3E4': digits and dots, as the macro's pattern takes them
        return 0.0


@implements("TEST_FICHIER")
def test_fichier(args: dict[str, Any], ctx: RunContext) -> None:
    """NB_VALE against the count of numbers (exactly), VALE_CALC (when not 0) against
    their sum (SOMM) or the sum of their absolute values (SOMM_ABS), VALE_CALC_K against
    the MD5 digest of the text left, without spaces."""
    text = str(args["FICHIER"])
    where = deck_file(ctx, text, "TEST_FICHIER / FICHIER")
    if any(Path(p).resolve() == where for p in ctx.units.values()):
        ctx.error("E-FILE-OPEN", f"TEST_FICHIER: '{text}' is still attached to a unit",
                  hint="release it first: DEFI_FICHIER(ACTION='LIBERER', UNITE=n)",
                  path="TEST_FICHIER / FICHIER")
    if not where.is_file():
        ctx.error("E-UNIT", f"TEST_FICHIER: '{text}' does not exist ({where})",
                  path="TEST_FICHIER / FICHIER")
    if where.stat().st_size > SMALL_FILE_LIMIT:
        ctx.error("E-FILE-TOO-LARGE", f"TEST_FICHIER: '{text}' is larger than "
                  f"{SMALL_FILE_LIMIT:,} bytes", path="TEST_FICHIER / FICHIER")
    content = where.read_text(encoding="utf-8", errors="replace")
    numbers, rest = file_numbers(content, list(args.get("EXPR_IGNORE") or ()))
    legend = str(args.get("LEGENDE") or "")
    spans = ctx.call.keyword_spans

    def record(what: str, value: Any, expected: Any, tolerance: float, criterion: str,
               keyword: str) -> None:
        if isinstance(expected, str):  # a digest: 1 when it matches
            ok = value == expected
            value, expected, error = int(ok), 1, 0.0 if ok else 1.0
        else:
            value, expected, error, ok = compare(value, [expected], tolerance, criterion)
        outcome = TestOutcome(
            span=ctx.current_span, command="TEST_FICHIER", what=f"{text} {what}",
            extracted={"FICHIER": text}, reference="NON_REGRESSION", legend=legend,
            value=value, expected=expected, error=error, tolerance=tolerance,
            criterion=criterion, ok=ok, expected_span=spans.get(f"TEST_FICHIER / {keyword}"),
            expected_keyword=keyword)
        ctx.tests.append(outcome)
        ctx.store.add_test(outcome)

    record("NB_VALE", len(numbers), int(args["NB_VALE"]), 0.0, "ABSOLU", "NB_VALE")
    expected = args.get("VALE_CALC")
    if expected:  # a VALE_CALC of 0 is not tested, as the reference's macro does
        absolute = args.get("TYPE_TEST", "SOMM") == "SOMM_ABS"
        total = sum(abs(n) for n in numbers) if absolute else sum(numbers)
        record("SOMM_ABS" if absolute else "SOMM", total, float(expected),
               float(args.get("TOLE_MACHINE", 1.0e-6)), str(args.get("CRITERE", "RELATIF")),
               "VALE_CALC")
    digest = args.get("VALE_CALC_K")
    if digest is not None:
        words = re.sub(r"\s", "", rest)
        record("MD5", hashlib.md5(words.encode("utf-8")).hexdigest(), str(digest), 0.0,
               "ABSOLU", "VALE_CALC_K")


@implements("PRE_IDEAS")
def pre_ideas(args: dict[str, Any], ctx: RunContext) -> None:
    """The universal file of UNITE_IDEAS written as a native mesh file on UNITE_MAILLAGE:
    the file attached to that unit, else a working file of the run's folder (``fort.n``,
    as the reference code names it) that the next LIRE_MAILLAGE of the unit reads."""
    source_unit, mesh_unit = int(args.get("UNITE_IDEAS", 19)), int(args.get("UNITE_MAILLAGE", 20))
    source = read_source(ctx.unit_path(source_unit, "I-DEAS universal file"))
    ctx.sources[source.path] = source
    mesh = read_universal(source)
    for warning in mesh.warnings:
        ctx.messages.append(warning)
        if ctx.on_message is not None:
            ctx.on_message(warning)
    if mesh_unit not in ctx.units:
        ctx.units[mesh_unit] = ctx.run_folder() / f"fort.{mesh_unit}"
    target = ctx.output_path(mesh_unit)
    assert target is not None
    Path(target).write_text(native_text(mesh), encoding="utf-8")
    ctx.info(f"PRE_IDEAS: {len(mesh.nodes)} node(s), {len(mesh.cells)} cell(s), "
             f"{len(mesh.groups)} group(s) written on unit {mesh_unit} ({target})")


# ============================================================================ IMPR_GENE

_MAX_PRINTED = 10_000_000  # generalized values one IMPR_GENE may print
_FIELDS = ("DEPL", "VITE", "ACCE")


def _d12(value: float) -> str:
    """Fortran's 1PD12.5: ``1.00000D+00``, the form TEST_FICHIER then reads."""
    return f"{float(value):12.5E}".replace("E", "D")


@implements("IMPR_GENE")
def impr_gene(args: dict[str, Any], ctx: RunContext) -> None:
    """Each GENE occurrence in the reference's layout (longtail_commands.md §8.4): a rule,
    the concept's line, then the vector (one line per generalized component: number,
    value and, with INFO_CMP_GENE, the modal basis, PROPRE and the frequency), for a
    tran_gene once per selected instant and field. Appended to the file of UNITE."""
    from ressort.base.concepts import GeneralizedTransient, GeneralizedVector
    from ressort.commands.output import write_unit

    lines: list[str] = []
    for number, occurrence in enumerate(args.get("GENE") or [], 1):
        path = f"IMPR_GENE / GENE[{number}]"
        concept = occurrence["RESU_GENE"]
        name = getattr(concept, "name", "") or ""
        # the concept's title (irtitr): its TITRE lines, else its name and type
        lines += ["", " " + "-" * 80,
                  *([f" {line}" for line in concept.title_lines] if concept.title_lines else
                    [f" CONCEPT  {name:<19}  DE TYPE  {concept.type_name.upper()}"])]
        on_model = _on_generalized_model(concept, occurrence)
        if on_model is not None:
            lines += on_model
        elif isinstance(concept, GeneralizedVector):
            lines += _vector_lines(concept.basis, concept.values, occurrence)
        elif isinstance(concept, GeneralizedTransient):
            lines += _transient_lines(concept, occurrence, ctx, path)
        else:
            ctx.error("E-NOT-SUPPORTED", f"IMPR_GENE of a {concept.type_name} is not "
                      "supported (vect_asse_gene and tran_gene are)",
                      path=f"{path} / RESU_GENE")
    write_unit(args.get("UNITE", 8), lines, ctx)


def _on_generalized_model(concept: Any, occurrence: dict[str, Any]) -> list[str] | None:
    """The lines of a vector or modes on a generalized model's numbering (None: other)."""
    from ressort.base.substructures import SubstructureNumbering

    numbering = getattr(concept, "numbering", None)
    if not isinstance(numbering, SubstructureNumbering):
        return None
    from ressort.commands.substructuring import printing

    if concept.type_name == "mode_gene":
        return printing.modes_lines(concept, occurrence)
    return printing.vector_lines(numbering, concept.values, occurrence)


def _vector_lines(basis: Any, values: Any, occurrence: dict[str, Any]) -> list[str]:
    """One generalized vector: every component, or those of NUME_CMP_GENE (a number
    beyond the last component prints nothing); with the history columns unless
    INFO_CMP_GENE='NON'. The components of a modal basis are its eigenmodes (PROPRE)."""
    history = occurrence.get("INFO_CMP_GENE", "OUI") != "NON"
    wanted = occurrence.get("NUME_CMP_GENE")
    chosen = set(wanted) if wanted is not None else None
    head = " NUME_CMP     VALEUR  " + ("  BASE_MODALE TYPE_MODE   FREQUENCE   APPLICATION"
                                      if history else "")
    lines = ["", head]
    basis_name = (getattr(basis, "name", "") or "")[:8]
    for im, value in enumerate(values, 1):
        if chosen is not None and im not in chosen:
            continue
        row = f"{im:5d} {_d12(value)}"
        if history:
            row += f" {basis_name:<8} {'PROPRE':<9} {_d12(basis.frequencies[im - 1])}"
        lines.append(row)
    return lines


def _transient_lines(result: Any, occurrence: dict[str, Any], ctx: RunContext,
                     path: str) -> list[str]:
    """A tran_gene: for each selected instant, each selected field's vector."""
    instants = np.asarray(result.instants, dtype=np.float64)
    orders = np.asarray(result.column("ORDRE"))
    indices = _selected_instants(instants, orders, occurrence, ctx, path)
    fields = list(occurrence.get("NOM_CHAM") or ()) or \
        ([] if occurrence.get("TOUT_CHAM") == "NON" else list(_FIELDS))
    modes = result.basis.n_modes
    if len(indices) * max(len(fields), 1) * modes > _MAX_PRINTED:
        ctx.error("E-IMPR-TOO-LARGE", f"IMPR_GENE would print {len(indices):,} instants of "
                  f"{modes} components", hint="choose instants with INST or NUME_ORDRE",
                  path=path)
    columns = {}
    for field in fields:
        if field not in _FIELDS:
            ctx.error("E-NOT-SUPPORTED", f"a tran_gene holds DEPL, VITE and ACCE, not "
                      f"{field}", path=f"{path} / NOM_CHAM")
        columns[field] = np.asarray(result.rows(field, np.asarray(indices, dtype=np.int64)))
    lines: list[str] = []
    for row, index in enumerate(indices):
        lines += ["", " ======>"]
        for field in fields:
            lines += ["", " ------>", f" VECTEUR GENERALISE DE NOM SYMBOLIQUE  {field}",
                      f" NUMERO D'ORDRE: {int(orders[index]):8d} INSTANT: "
                      f"{_d12(instants[index])}"]
            lines += _vector_lines(result.basis, columns[field][row], occurrence)
    return lines


def _selected_instants(instants: Any, orders: Any, occurrence: dict[str, Any],
                       ctx: RunContext, path: str) -> list[int]:
    """Rows of the instants an occurrence selects (all by default), in increasing order."""
    wanted_orders = occurrence.get("NUME_ORDRE")
    if occurrence.get("LIST_ORDRE") is not None:
        wanted_orders = [int(v) for v in occurrence["LIST_ORDRE"].values]
    if wanted_orders is not None:
        rows = []
        for order in wanted_orders:
            found = np.flatnonzero(orders == order)
            if found.size == 0:
                ctx.error("E-IMPR-ORDER", f"order {order} is not among the archived orders "
                          f"({int(orders[0])} to {int(orders[-1])})",
                          path=f"{path} / NUME_ORDRE")
            rows.append(int(found[0]))
        return sorted(set(rows))
    wanted = occurrence.get("INST")
    if occurrence.get("LIST_INST") is not None:
        wanted = list(occurrence["LIST_INST"].values)
    if wanted is None:
        return list(range(len(instants)))
    precision = float(occurrence.get("PRECISION", 1.0e-6))
    relative = occurrence.get("CRITERE", "RELATIF") == "RELATIF"
    rows = []
    for time in wanted:
        gap = np.abs(instants - time)
        tolerance = precision * abs(time) if relative and time != 0 else precision
        found = np.flatnonzero(gap <= tolerance)
        if found.size != 1:
            ctx.error("E-IMPR-INSTANT", f"{found.size} archived instants match INST={time}",
                      hint="adjust PRECISION/CRITERE", path=f"{path} / INST")
        rows.append(int(found[0]))
    return sorted(set(rows))
