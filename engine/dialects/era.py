"""When was a deck written? The dates its own constructs allow, so old defaults apply only
to decks that are recognisably old.

Some defaults of the reference code changed over the years and change the numbers
(dialects.md, top findings): the projected storage DIAG → PLEIN (2011-06-29), the shock
tangential damping 0 → computed (2009-05-13), the instant-lookup precision 1e-3 → 1e-6
(2008-10-06). A deck that omits the keyword computed with the default of the version it
was written for, so the upgrade writes that default out — but only when it can tell
the version. The deck's own text dates it:

- every dialect rule is the history of an old form, valid from one date to another
  (``Rule.valid``): a deck where the rule fires was written at most at that form's last
  date (and at least at its first one);
- some modern forms appeared at a known date (``MODERN_FORMS``): a deck using one was
  written at least then;
- Python 2 syntax dates nothing (every version up to 2013 ran Python 2).

The bounds are intersected into an interval. The deck is "of the old era" for a change
when the interval ends before it; "of the new era" when it starts on or after it; when
the interval straddles the change, the larger part of it decides (and the note says so).
A deck without any dated old form is modern: defaults are left to the modern catalog.
When the bounds contradict each other (an old deck partly modernised by hand), the old
forms decide: the parts written in the old syntax were written with the old defaults.
``--era`` (a date or a version number, also read from an .export's ``P version`` line)
overrides the estimate.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from datetime import date

from ressort.syntax import ast

OLDEST = "2001-01-01"
MODERN = "2013-09-27"

# First commit of each release line and the weekly tags the default changes fall
# between (dialects.md §0 and its tables).
VERSION_DATES: dict[str, str] = {
    "7.0": "2002-11-27", "7.1": "2003-04-23", "7.2": "2003-10-22", "7.3": "2004-04-29",
    "8.0": "2004-12-17", "8.1": "2005-06-08", "8.2": "2005-12-07", "8.3": "2006-06-09",
    "9.0": "2006-12-13", "9.1": "2007-06-13", "9.2": "2007-12-05", "9.3": "2008-06-11",
    "10.0": "2009-05-06", "10.1": "2009-12-02", "10.2": "2010-06-09", "10.3": "2010-12-01",
    "11.0": "2011-04-13", "11.1": "2011-12-07", "11.2": "2012-06-06", "11.3": "2012-12-12",
    "12.0": "2013-06-05",
    "9.3.13": "2008-10-01", "9.3.14": "2008-10-06", "9.3.16": "2008-10-15",
    "9.3.17": "2008-10-22", "10.0.2": "2009-05-12", "10.0.3": "2009-05-13",
    "10.1.6": "2010-01-13", "10.1.7": "2010-01-20", "11.0.8": "2011-05-23",
    "11.0.9": "2011-06-01", "11.0.12": "2011-06-22", "11.0.13": "2011-06-29",
    "11.0.16": "2011-07-27", "11.0.17": "2011-08-18", "11.1.8": "2012-02-08",
    "11.1.9": "2012-02-14", "11.2.5": "2012-07-03", "11.2.6": "2012-07-11",
    "11.2.18": "2012-10-11", "11.2.19": "2012-10-17", "12.0.12": "2013-09-26",
    # the lines after 2013 (dialect_modern.md §0): first commit of each line
    "12.1": "2013-12-10", "12.2": "2014-06-11", "12.3": "2014-12-10", "13.0": "2015-06-16",
    "13.1": "2015-12-14", "13.2": "2016-06-16", "13.3": "2016-12-14", "14.0": "2017-06-29",
    "14.1": "2017-12-14", "14.2": "2018-06-21", "14.3": "2019-02-15", "14.4": "2019-06-28",
    "15.0": "2019-06-28", "15.1": "2019-12-19", "15.2": "2020-06-16",
    "13.0.10": "2015-10-29", "13.0.11": "2015-10-30",
}
NEWEST = "2020-11-09"  # the newest catalog whose changes Ressort knows

# (command, keyword anywhere in its call or None, first date of the modern form)
MODERN_FORMS: tuple[tuple[str, str | None, str], ...] = (
    ("REST_GENE_PHYS", None, "2008-10-22"),
    ("DYNA_TRAN_MODAL", "SCHEMA_TEMPS", "2011-06-01"),
    ("DYNA_TRAN_MODAL", "MATR_MASS", "2011-06-01"),
    ("DYNA_TRAN_MODAL", "AMOR_MODAL", "2011-06-01"),
    ("DYNA_TRAN_MODAL", "FROTTEMENT", "2010-01-20"),
    ("DYNA_TRAN_MODAL", "PARA_LAME_FLUI", "2011-08-18"),
    ("DYNA_TRAN_MODAL", "VECT_ASSE_GENE", "2012-07-11"),
    ("DYNA_VIBRA", None, "2011-08-18"),
    ("DYNA_VIBRA", "VECT_ASSE_GENE", "2012-07-11"),
    ("PROJ_BASE", None, "2012-02-14"),
    ("ASSEMBLAGE", None, "2012-10-17"),
    ("MODE_ITER_SIMULT", "MATR_RIGI", "2012-09-27"),
    ("TEST_RESU", "VALE_CALC", "2012-10-11"),
    ("TEST_FONCTION", "VALE_CALC", "2012-10-11"),
)


class EraError(ValueError):
    """An --era value that is neither a date nor a known version."""


def era_date(text: str) -> str:
    """``2008``, ``2008-06``, ``2008-06-11`` or a version (``10.3``, ``11.0.8``, ``STA10.3``,
    ``NEW11``) → an ISO date. A version between the tags known here takes its line's date."""
    value = text.strip()
    if re.fullmatch(r"\d{4}(-\d{2}(-\d{2})?)?", value):
        parts = value.split("-") + ["01", "01"]
        try:
            return date(int(parts[0]), int(parts[1]), int(parts[2])).isoformat()
        except ValueError:
            raise EraError(f"'{text}' is not a date") from None
    found = re.search(r"(\d+)(?:\.(\d+))?(?:\.(\d+))?", value)
    if found is None or not re.fullmatch(r"[A-Za-z_]*\d+(\.\d+){0,2}[A-Za-z_]*", value):
        raise EraError(f"'{text}' is neither a date (YYYY[-MM[-DD]]) nor a version (10.3)")
    major, minor, patch = found.group(1), found.group(2) or "0", found.group(3)
    if patch is not None and f"{major}.{minor}.{patch}" in VERSION_DATES:
        return VERSION_DATES[f"{major}.{minor}.{patch}"]
    line = f"{major}.{minor}"
    if line in VERSION_DATES:
        return VERSION_DATES[line]
    if int(major) < 7:
        return OLDEST
    if int(major) > 15 or (int(major) == 15 and int(minor) > 2):
        return NEWEST
    if 12 <= int(major) <= 15:  # a stable branch (12.4, 13.4 ...): its line's last start
        lines = [v for v in VERSION_DATES if v.count(".") == 1
                 and v.split(".")[0] == major and int(v.split(".")[1]) <= int(minor)]
        if lines:
            return VERSION_DATES[max(lines, key=lambda v: int(v.split(".")[1]))]
    raise EraError(f"unknown version '{text}'")


@dataclass
class Era:
    """The dates a deck's constructs allow, and how an old default is decided."""

    low: str = OLDEST
    high: str = MODERN
    old_forms: list[str] = field(default_factory=list)  # rules that dated the deck
    modern_forms: list[str] = field(default_factory=list)
    given: str | None = None  # --era, or the .export's version

    def is_before(self, change: str) -> bool:
        """True when the deck was written for a version older than ``change``."""
        if self.given is not None:
            return self.given < change
        if not self.old_forms:
            return False
        if self.low > self.high:  # contradicting forms: the old ones decide (see above)
            return self.high < change
        if self.high < change:
            return True
        if self.low >= change:
            return False
        return _days(self.low, change) > _days(change, self.high)

    def is_after(self, change: str) -> bool:
        """True when the deck was written for a version at or after ``change``: given so,
        or one of its modern forms appeared then or later (and no old form contradicts)."""
        if self.given is not None:
            return self.given >= change
        if self.old_forms:
            return False
        return self.low >= change

    def describe(self) -> str:
        if self.given is not None:
            return f"the version given ({self.given})"
        if not self.old_forms and self.low > MODERN:
            return (f"written on or after {self.low} (dated by "
                    f"{', '.join(sorted(set(self.modern_forms)))})")
        if not self.old_forms:
            return "a modern deck (no dated older construct)"
        return (f"written between {self.low} and {self.high} (dated by "
                f"{', '.join(sorted(set(self.old_forms)))})")


def _days(first: str, second: str) -> int:
    return (date.fromisoformat(second) - date.fromisoformat(first)).days


def modern_bounds(module: ast.Module,
                  nodes: list[ast.Node] | None = None) -> list[tuple[str, str]]:
    """(form, first date) of each modern form the deck uses (``nodes``: the walk of
    ``module``, when the caller has it)."""
    found: list[tuple[str, str]] = []
    wanted = {command for command, _, _ in MODERN_FORMS}
    for node in ast.walk(module) if nodes is None else nodes:
        if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                and node.func.id in wanted):
            continue
        keywords = {k.name for k in ast.walk(node) if isinstance(k, ast.Keyword)}
        for command, keyword, first in MODERN_FORMS:
            if command == node.func.id and (keyword is None or keyword in keywords):
                found.append((f"{command}/{keyword}" if keyword else command, first))
    return found
