"""The keywords of one command call or factor occurrence, and edits that keep the layout.

A rule sees ``DYNA_TRAN_MODAL(...)``, ``_F(...)`` and ``{'KEY': value}`` the same way,
as an ``ArgList``: named arguments with the regions (character offsets) of their name,
their value and the whole ``NAME=value``. The edit helpers produce ``TextEdit`` values
that touch as little text as possible — a rename replaces the name only, a move into a
factor keyword wraps the untouched text — so the rest of the user's formatting and
comments survives an upgrade.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass

from ressort.dialects.edits import LineIndex, TextEdit
from ressort.syntax import ast

FACTOR_CALL = "_F"


@dataclass
class Arg:
    """One ``NAME=value`` (or ``'NAME': value`` in a dict occurrence)."""

    name: str
    value: ast.Expr
    name_region: tuple[int, int]
    region: tuple[int, int]
    value_region: tuple[int, int]
    quote: str = ""  # the quote of a dict key; '' for a keyword argument


class Source:
    """The text of one pass, with offset helpers shared by rules."""

    def __init__(self, text: str):
        self.text = text
        self.lines = LineIndex(text)

    def region(self, node: ast.Node) -> tuple[int, int]:
        return self.lines.region(node.span)

    def text_of(self, node: ast.Node) -> str:
        start, end = self.region(node)
        return self.text[start:end]

    def starts_line(self, position: int) -> str | None:
        """The indentation before ``position`` if only blanks precede it on its line."""
        line_start = self.text.rfind("\n", 0, position) + 1
        before = self.text[line_start:position]
        return before if before.strip() == "" else None


class ArgList:
    """Named arguments of a call or dict literal, in source order."""

    def __init__(self, owner: ast.Call | ast.Dict, source: Source):
        self.owner = owner
        self.source = source
        self.args: list[Arg] = []
        self.is_dict = isinstance(owner, ast.Dict)
        regions: list[tuple[int, int]] = []
        if isinstance(owner, ast.Call):
            for positional in owner.args:
                regions.append(source.region(positional))
            for keyword in owner.keywords:
                regions.append(source.region(keyword))
                if keyword.name is None:
                    continue
                name_span = keyword.name_span or keyword.span
                self.args.append(Arg(keyword.name, keyword.value, source.lines.region(name_span),
                                     source.region(keyword), source.region(keyword.value)))
        else:
            for item in owner.items:
                regions.append(source.region(item))
                key = item.key
                if isinstance(key, ast.Constant) and isinstance(key.value, str):
                    quote = key.text[:1] if key.text[:1] in ("'", '"') else "'"
                    self.args.append(Arg(key.value, item.value, source.region(key),
                                         source.region(item), source.region(item.value),
                                         quote=quote))
        self.item_regions = sorted(regions)

    # ------------------------------------------------------------------- reading

    def get(self, name: str) -> Arg | None:
        for arg in self.args:
            if arg.name == name:
                return arg
        return None

    def has(self, *names: str) -> bool:
        return any(self.get(name) is not None for name in names)

    def names(self) -> list[str]:
        return [arg.name for arg in self.args]

    def text(self, arg: Arg) -> str:
        start, end = arg.region
        return self.source.text[start:end]

    def value_text(self, arg: Arg) -> str:
        start, end = arg.value_region
        return self.source.text[start:end]

    def literal(self, name: str) -> object | None:
        """The value of ``name`` when it is a plain literal (string or number), else None."""
        arg = self.get(name)
        if arg is not None and isinstance(arg.value, ast.Constant):
            return arg.value.value
        return None

    # ------------------------------------------------------------------- writing

    def keyword(self, name: str, value_text: str) -> str:
        return f"'{name}': {value_text}" if self.is_dict else f"{name}={value_text}"

    def factor(self, name: str, inner: str) -> str:
        """``NAME=_F(inner)`` (or ``'NAME': {inner}`` inside a dict occurrence)."""
        return f"'{name}': {{{inner}}}" if self.is_dict else f"{name}={FACTOR_CALL}({inner})"

    def rename(self, arg: Arg, new_name: str) -> TextEdit:
        start, end = arg.name_region
        new = f"{arg.quote}{new_name}{arg.quote}" if self.is_dict else new_name
        return TextEdit(start, end, new)

    def rename_all(self, new_names: Mapping[str, str]) -> list[TextEdit]:
        """Rename every argument whose name is a key of ``new_names`` (old → new name).

        The usual shape of a keyword-rename rule, written once: arguments not in the
        table are left alone, and the edits come in source order.
        """
        return [self.rename(arg, new_names[arg.name]) for arg in self.args
                if arg.name in new_names]

    def replace(self, arg: Arg, new: str) -> TextEdit:
        return TextEdit(arg.region[0], arg.region[1], new)

    def replace_value(self, arg: Arg, new: str) -> TextEdit:
        return TextEdit(arg.value_region[0], arg.value_region[1], new)

    def _open_position(self) -> int:
        """Just after the opening bracket of the argument list."""
        start, end = self.source.region(self.owner)
        if self.is_dict:
            return start + 1
        assert isinstance(self.owner, ast.Call)
        func_end = self.source.region(self.owner.func)[1]
        bracket = self.source.text.find("(", func_end, end)
        return (bracket if bracket >= 0 else func_end) + 1

    def insert_first(self, text: str, origin: tuple[int, int] | None = None) -> TextEdit:
        """Insert ``text`` as the first argument, on its own line if the first one is."""
        anchor = origin or self.source.region(self.owner)
        if not self.item_regions:
            position = self._open_position()
            return TextEdit(position, position, text, anchor)
        position = self.item_regions[0][0]
        indentation = self.source.starts_line(position)
        separator = ",\n" + indentation if indentation is not None else ", "
        return TextEdit(position, position, text + separator, anchor)

    def insert_before(self, arg: Arg, text: str) -> TextEdit:
        """Insert ``text`` just before ``arg``, on its own line if ``arg`` starts one."""
        position = arg.region[0]
        indentation = self.source.starts_line(position)
        separator = ",\n" + indentation if indentation is not None else ", "
        return TextEdit(position, position, text + separator, arg.region)

    def insert_after(self, arg: Arg, text: str) -> TextEdit:
        position = arg.region[1]
        return TextEdit(position, position, ", " + text, arg.region)

    def append(self, text: str, origin: tuple[int, int] | None = None) -> TextEdit:
        """Insert ``text`` as the last argument, on its own line if the last one is."""
        anchor = origin or self.source.region(self.owner)
        if not self.item_regions:
            position = self._open_position()
            return TextEdit(position, position, text, anchor)
        start, position = self.item_regions[-1]
        indentation = self.source.starts_line(start)
        separator = ",\n" + indentation if indentation is not None else ", "
        return TextEdit(position, position, separator + text, anchor)

    def _runs(self, chosen: list[Arg]) -> list[list[Arg]]:
        """``chosen`` grouped into runs of arguments adjacent in the source."""
        order = {id(arg): i for i, arg in enumerate(self.args)}
        ranked = sorted(chosen, key=lambda a: order[id(a)])
        runs: list[list[Arg]] = []
        for arg in ranked:
            if runs and order[id(runs[-1][-1])] + 1 == order[id(arg)]:
                runs[-1].append(arg)
            else:
                runs.append([arg])
        return runs

    def delete(self, chosen: list[Arg]) -> list[TextEdit]:
        """Remove arguments with their separating comma (and their line when alone on it)."""
        return [self._delete_run(run) for run in self._runs(chosen)]

    def _delete_run(self, run: list[Arg]) -> TextEdit:
        text = self.source.text
        start, end = run[0].region[0], run[-1].region[1]
        after = end
        while after < len(text) and text[after] in " \t\n":
            after += 1
        if after < len(text) and text[after] == ",":
            end = after + 1
            while end < len(text) and text[end] in " \t":
                end += 1
            indentation = self.source.starts_line(start)
            if indentation is not None and end < len(text) and text[end] == "\n":
                start -= len(indentation)
                end += 1
            return TextEdit(start, end, "", (start, end))
        before = start
        while before > 0 and text[before - 1] in " \t\n":
            before -= 1
        if before > 0 and text[before - 1] == ",":
            start = before - 1
        return TextEdit(start, end, "", (start, end))

    def move_into_factor(self, chosen: list[Arg], factor: str) -> list[TextEdit]:
        """Put the chosen arguments into a new factor keyword at the first one's place."""
        runs = self._runs(chosen)
        first = runs[0]
        start, end = first[0].region[0], first[-1].region[1]
        if len(runs) == 1:
            opening = self.factor(factor, "")[:-1]
            closing = self.factor(factor, "")[-1]
            return [TextEdit(start, start, opening, (start, end)),
                    TextEdit(end, end, closing, (start, end))]
        inner = ", ".join(self.text(arg) for run in runs for arg in run)
        edits = [TextEdit(start, end, self.factor(factor, inner))]
        edits += [self._delete_run(run) for run in runs[1:]]
        return edits


def occurrences(value: ast.Expr, source: Source) -> list[ArgList]:
    """The occurrences of a factor keyword's value: ``_F(...)``, a tuple/list of them, dicts.

    Values a rule cannot see through (a variable holding ``_F(...)``) give no occurrence.
    """
    if isinstance(value, ast.Call) and isinstance(value.func, ast.Name) \
            and value.func.id == FACTOR_CALL:
        return [ArgList(value, source)]
    if isinstance(value, ast.Dict):
        return [ArgList(value, source)]
    if isinstance(value, ast.Tuple | ast.List):
        found: list[ArgList] = []
        for element in value.elts:
            found += occurrences(element, source)
        return found
    return []


def command_calls_any(module: ast.Module) -> Iterator[ast.Call]:
    """Every call of a plain name (``NAME(...)``) anywhere in the deck, in walk order."""
    for node in ast.walk(module):
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name):
            yield node
