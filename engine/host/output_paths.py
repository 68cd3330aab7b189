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


def same_file(a: Path, b: Path) -> bool:
    """True when ``a`` and ``b`` name one file (same resolved path, or same inode)."""
    try:
        if a.exists() and b.exists():
            return os.path.samefile(a, b)
    except OSError:
        pass
    return a.resolve() == b.resolve()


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
    already writes there (two decks named alike, results in one ``--out`` folder)."""
    candidate, number = path, 1
    while candidate.absolute() in taken:
        number += 1
        candidate = path.with_name(f"{path.stem}.{number}{path.suffix}")
    taken.add(candidate.absolute())
    return candidate
