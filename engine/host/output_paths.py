"""Safety of the files a run writes, checked before any file is opened.

A user's files are sacred: a result path that is also an input (the deck, the .export,
the mesh, any ``D`` file) would be truncated before being read, so it is refused; a
result that cannot be written (its folder is missing, it is a directory) is refused
too, instead of being dropped. Both are checked up front, so a refused run has touched
nothing. Two paths name the same file when they resolve to the same path or, for
existing files, to the same inode (hard links, symbolic links, ``./x`` vs ``x``).
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Mapping
from pathlib import Path

from ressort.base.diagnostics import DeckError, Diagnostic, Span

#: what a result is called → (its path, where it is named: an .export line, or None)
Results = Mapping[str, tuple[Path, Span | None]]


def identity(path: Path) -> tuple[str, tuple[int, int] | None]:
    """What a path names, resolved once: its real path (``..``, symlinked folders and
    links followed) and, for a file that exists, its device and inode (hard links)."""
    real = os.path.realpath(path)
    try:
        status = os.stat(real)
    except (OSError, ValueError):
        return real, None
    return real, (status.st_dev, status.st_ino)


def same_file(a: Path, b: Path, known: dict[str, tuple] | None = None) -> bool:
    """True when ``a`` and ``b`` name one file (same inode, or same real path).
    ``known``: identities already resolved (a suite compares every pair of its files:
    each is resolved once, not once per pair)."""
    if known is None:
        (real_a, inode_a), (real_b, inode_b) = identity(a), identity(b)
    else:
        (real_a, inode_a), (real_b, inode_b) = _known(a, known), _known(b, known)
    if inode_a is not None and inode_b is not None:
        return inode_a == inode_b
    return real_a == real_b


def _known(path: Path, known: dict[str, tuple]) -> tuple:
    key = os.fspath(path)
    if key not in known:
        known[key] = identity(path)
    return known[key]


def refuse_results_that_are_inputs(inputs: Iterable[Path], results: Results) -> None:
    """``E-OUTPUT-IS-INPUT`` for every result (``what → path``) that names an input file,
    and ``E-OUTPUT-CLASH`` for two results that name one file."""
    inputs = [Path(p) for p in inputs]
    problems: list[Diagnostic] = []
    named = list(results.items())
    for what, (path, where) in named:
        for source in inputs:
            if same_file(path, source):
                problems.append(Diagnostic(
                    "E-OUTPUT-IS-INPUT", f"the {what} '{path}' is also an input of the run "
                    f"('{source}'): writing it would destroy it", where,
                    hint="give the result its own file name; nothing was written"))
                break
    for index, (what, (path, where)) in enumerate(named):
        for other_what, (other, _) in named[:index]:
            if same_file(path, other):
                problems.append(Diagnostic(
                    "E-OUTPUT-CLASH", f"the {what} and the {other_what} are the same file "
                    f"'{path}': one would overwrite the other", where,
                    hint="give each result its own file name"))
    if problems:
        raise DeckError(problems)


def refuse_unwritable(results: Results, *, create_folders: Iterable[Path] = ()) -> None:
    """``E-IO`` for every result whose folder is missing (unless listed in
    ``create_folders``, e.g. ``--out``) or that is a directory, or not writable."""
    creatable = {Path(p).absolute() for p in create_folders}
    problems: list[Diagnostic] = []
    for what, (path, where) in results.items():
        folder = path.absolute().parent
        if path.is_dir():
            reason = "it is a directory"
        elif folder in creatable:
            continue
        elif not folder.is_dir():
            reason = f"its folder '{folder}' does not exist"
        elif path.exists() and not os.access(path, os.W_OK):
            reason = "it is not writable"
        elif not path.exists() and not os.access(folder, os.W_OK | os.X_OK):
            reason = f"its folder '{folder}' is not writable"
        else:
            continue
        problems.append(Diagnostic("E-IO", f"cannot write the {what} '{path}': {reason}", where,
                                   hint="check the path (relative paths start at the .export "
                                        "file's folder) and its permissions"))
    if problems:
        raise DeckError(problems)


def unique_results_path(path: Path, taken: set[Path]) -> Path:
    """``path``, or ``stem.2.h5``, ``stem.3.h5``... when an earlier run of the same suite
    already writes there (two decks named alike in one ``--out`` folder, one deck spelled
    ``sub/../case.comm`` and ``case.comm``, or reached through a symlinked folder)."""
    candidate, number = path, 1
    while Path(os.path.realpath(candidate)) in taken:
        number += 1
        candidate = path.with_name(f"{path.stem}.{number}{path.suffix}")
    taken.add(Path(os.path.realpath(candidate)))
    return candidate


#: one case of a suite, as the suite checks it: (its name, its inputs, its results)
SuiteCase = tuple[str, list[Path], Results]


def refuse_files_shared_by_cases(cases: list[SuiteCase], suite_results: Results) -> None:
    """One rule for a suite, run one case after the other or in parallel: no case writes a
    file that another case reads or writes (``E-OUTPUT-IS-INPUT``, ``E-OUTPUT-CLASH``),
    and no result of the suite itself (``--junit``) is a file of any case. Checked before
    any case runs: a refused suite has touched nothing. The results files (``.h5``) are
    left out between cases: each case gets its own (``stem.2.h5``, ``stem.N/``)."""
    problems: list[Diagnostic] = []
    known: dict[str, tuple] = {}  # no file changes while this runs: resolved once each
    for index, (name, _, results) in enumerate(cases):
        for what, (path, where) in results.items():
            for other_name, other_inputs, _ in cases[:index] + cases[index + 1:]:
                source = next((p for p in other_inputs if same_file(path, p, known)), None)
                if source is not None:
                    problems.append(Diagnostic(
                        "E-OUTPUT-IS-INPUT", f"the {what} '{path}' of the case '{name}' is an "
                        f"input of the case '{other_name}' ('{source}'): writing it would "
                        "destroy it", where, hint="give the result its own file name; "
                        "nothing was run"))
                    break
            for other_name, _, other_results in cases[index + 1:]:
                for other_what, (other, _) in other_results.items():
                    if what == other_what == "results file":
                        continue
                    if same_file(path, other, known):
                        problems.append(Diagnostic(
                            "E-OUTPUT-CLASH", f"the {what} of the case '{name}' and the "
                            f"{other_what} of the case '{other_name}' are the same file "
                            f"'{path}': one case would overwrite the other's", where,
                            hint="give each case its own result files; nothing was run"))
    for what, (path, where) in suite_results.items():
        for name, inputs, results in cases:
            clash = next((p for p in [*inputs, *(r for r, _ in results.values())]
                          if same_file(path, p, known)), None)
            if clash is not None:
                problems.append(Diagnostic(
                    "E-OUTPUT-IS-INPUT", f"the {what} '{path}' is a file of the case "
                    f"'{name}' ('{clash}'): writing it would destroy it", where,
                    hint="give the report its own file name; nothing was run"))
                break
    if problems:
        raise DeckError(problems)
