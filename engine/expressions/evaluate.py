"""Safe evaluation of deck expressions over our AST — never Python's eval.

Used by the interpreter for every value in a deck and by FORMULE for its expression
string. Only the constructs below are evaluated; anything else is reported as
``E-NOT-SUPPORTED`` at its location. Names resolve in the caller's mapping first, then
in the math names that decks see as if ``from math import *`` had run.
"""

from __future__ import annotations

import math
import operator
import re
import reprlib
import sys
from collections.abc import Callable, Mapping
from types import MappingProxyType
from typing import Any

from ressort.base.concepts import Table
from ressort.base.diagnostics import DeckError, Diagnostic, Span
from ressort.expressions import arrays
from ressort.expressions.arrays import ndarray as _ndarray
from ressort.expressions.concept_methods import ConceptMethodError, concept_method, table_cell
from ressort.expressions.methods import method_of
from ressort.expressions.modules import PRELOADED_MODULES
from ressort.syntax import ast

_MAX_INT_EXPONENT = 10_000
_MAX_SEQUENCE = 10_000_000  # items of a list, characters of a string, iterations of a call
_MAX_INT_BITS = 100_000  # about 30 000 decimal digits
_MAX_STEPS = 1_000_000  # iterations of a comprehension (each one interpreted)


class SizeCapExceeded(Exception):
    """A value or a computation beyond the caps; located by the evaluator (``E-EVAL``)."""


def _too_large(what: str) -> SizeCapExceeded:
    return SizeCapExceeded(f"{what} too large for a deck")


def _check_int_bits(bits: float) -> None:
    if bits > _MAX_INT_BITS:
        raise _too_large(f"an integer of about {int(bits):,} bits is")


def _bounded(iterable: Any) -> Any:
    """``iterable``, refused up front when it is known to be too long, else counted."""
    if isinstance(iterable, range | list | tuple | str | dict | set | frozenset | bytes):
        size = _length(iterable)
        if size > _MAX_SEQUENCE:
            raise _too_large(f"a sequence of {size:,} items is")
        return iterable
    return _counted(iter(iterable))


def _length(sized: Any) -> int:
    try:
        return len(sized)
    except OverflowError:  # a range longer than sys.maxsize
        return sys.maxsize


def _counted(iterator: Any):
    for count, item in enumerate(iterator):
        if count >= _MAX_SEQUENCE:
            raise _too_large(f"a sequence of more than {_MAX_SEQUENCE:,} items is")
        yield item


def _consumer(function: Callable[..., Any]) -> Callable[..., Any]:
    """``function`` with its first argument (an iterable) bounded; ``min(a, b)`` untouched."""
    def bounded(*args: Any, **kwargs: Any) -> Any:
        if len(args) == 1:
            return function(_bounded(args[0]), **kwargs)
        if args and function in (sum, math.fsum, math.prod):
            return function(_bounded(args[0]), *args[1:], **kwargs)
        return function(*args, **kwargs)

    bounded.__name__ = bounded.__qualname__ = function.__name__
    bounded.__doc__ = function.__doc__
    return bounded


def _log2_factorial(n: float) -> float:
    return math.lgamma(n + 1) / math.log(2) if n > 0 else 0.0


def _factorial(n: Any) -> int:
    if isinstance(n, int) and n > 0:
        _check_int_bits(_log2_factorial(n))
    return math.factorial(n)


def _comb(n: Any, k: Any) -> int:
    if isinstance(n, int) and isinstance(k, int) and 0 <= k <= n:
        _check_int_bits(_log2_factorial(n) - _log2_factorial(k) - _log2_factorial(n - k))
    return math.comb(n, k)


def _perm(n: Any, k: Any = None) -> int:
    if isinstance(n, int) and (k is None or isinstance(k, int)) and n >= 0:
        k = n if k is None else k
        if 0 <= k <= n:
            _check_int_bits(_log2_factorial(n) - _log2_factorial(n - k))
    return math.perm(n, k)


def _prod(iterable: Any, *, start: Any = 1) -> Any:
    result = start
    for item in _bounded(iterable):
        result = result * item
        if isinstance(result, int):
            _check_int_bits(result.bit_length())
    return result


def _lcm(*integers: Any) -> int:
    if len(integers) > _MAX_SEQUENCE:
        raise _too_large(f"a call with {len(integers):,} arguments is")
    result = 1
    for value in integers:
        result = math.lcm(result, value)
        _check_int_bits(result.bit_length())
    return result


_BOUNDED_MATH: dict[str, Callable[..., Any]] = {
    "factorial": _factorial, "comb": _comb, "perm": _perm, "prod": _prod, "lcm": _lcm,
    "fsum": _consumer(math.fsum),
}

#: the public names of math, as if ``from math import *`` had run (read-only)
MATH_NAMES: Mapping[str, Any] = MappingProxyType({
    name: _BOUNDED_MATH.get(name, getattr(math, name))
    for name in dir(math) if not name.startswith("_")
})


class MathModule:
    """What ``import math`` gives a deck: the public names of math, read-only.

    The real module is never handed to a deck: ``math.__setattr__`` would let it change
    ``math`` for the whole process (and the engine, which uses it too).
    """

    __slots__ = ()

    def __repr__(self) -> str:
        return "<module 'math'>"


MATH_MODULE = MathModule()

def _round(number: Any, ndigits: Any = None) -> Any:
    """``round``, with the value Python gives for a huge ``ndigits`` computed without
    the power of ten it would build (``round(1, -10**9)``: 10 to the 10⁹ first)."""
    if isinstance(ndigits, int) and not isinstance(ndigits, bool) and \
            isinstance(number, int | float) and abs(ndigits) > 4 * _MAX_INT_EXPONENT:
        if ndigits > 0 or (isinstance(number, float) and not math.isfinite(number)):
            return round(number, 400 if ndigits > 0 else -400)
        return type(number)(0) * number if isinstance(number, float) else 0
    return round(number, ndigits)


def _map(function: Any, *iterables: Any) -> list:
    """``map`` as a list, the same in the deck's Python 2 and 3 (the decks wrap it in
    ``list(...)`` anyway, dialect_modern.md §3.1); each iterable is bounded."""
    if not iterables:
        raise TypeError("map() needs a function and at least one iterable")
    # map stops at the shortest iterable, as Python 3's does
    columns = [_bounded(i) for i in iterables]
    return [function(*items) for items in zip(*columns, strict=False)]


def _filter(function: Any, iterable: Any) -> list:
    """``filter`` as a list (``None``: keep the true items), bounded like ``map``."""
    test = bool if function is None else function
    return [item for item in _bounded(iterable) if test(item)]


BUILTIN_FUNCTIONS: dict[str, Callable[..., Any]] = {
    "abs": abs, "min": _consumer(min), "max": _consumer(max), "int": int, "float": float,
    "len": len, "range": range, "round": _round, "sum": _consumer(sum), "str": str,
    "bool": bool, "list": _consumer(list), "tuple": _consumer(tuple), "dict": _consumer(dict),
    "zip": zip, "enumerate": enumerate, "sorted": _consumer(sorted), "reversed": reversed,
    "complex": complex, "divmod": divmod, "any": _consumer(any), "all": _consumer(all),
    "set": _consumer(set), "repr": repr, "map": _map, "filter": _filter,
}

CONSTANT_NAMES: dict[str, Any] = {"True": True, "False": False, "None": None}

_BINARY: dict[str, Callable[[Any, Any], Any]] = {
    "+": operator.add, "-": operator.sub, "*": operator.mul, "/": operator.truediv,
    "//": operator.floordiv, "%": operator.mod, "**": operator.pow,
    "<<": operator.lshift, ">>": operator.rshift, "&": operator.and_, "|": operator.or_,
    "^": operator.xor,
}

_COMPARE: dict[str, Callable[[Any, Any], bool]] = {
    "<": operator.lt, ">": operator.gt, "==": operator.eq, "!=": operator.ne,
    "<=": operator.le, ">=": operator.ge,
    "in": lambda a, b: a in b, "not in": lambda a, b: a not in b,
    "is": operator.is_, "is not": operator.is_not,
}

def _repeated_size(left: Any, right: Any) -> int:
    """Length of ``left * right`` when it repeats a str/list/tuple, else 0."""
    for sequence, count in ((left, right), (right, left)):
        if isinstance(sequence, str | list | tuple) and isinstance(count, int):
            return len(sequence) * count
    return 0


_FORMAT_FIELD = re.compile(rb"%(?:\([^)]*\))?[#0 +-]*(\*|\d+)?(?:\.(\*|\d*))?[hlL]?(.)")


def _check_binary(op: str, left: Any, right: Any) -> None:
    """Refuse, before computing it, a result beyond the caps (integer bits, items)."""
    if type(left) is bool or type(right) is bool:
        return
    if isinstance(left, int) and isinstance(right, int):
        if op == "**" and right > 0 and abs(left) > 1:
            if right > _MAX_INT_EXPONENT:
                raise _too_large("an integer power is")
            _check_int_bits(left.bit_length() * right)
        elif op == "<<" and left != 0:
            if right > _MAX_INT_BITS:
                raise _too_large("an integer shift is")
            _check_int_bits(left.bit_length() + right)
        elif op == "*":
            _check_int_bits(left.bit_length() + right.bit_length())
        return
    if op == "*":
        if _repeated_size(left, right) > _MAX_SEQUENCE:
            raise _too_large(f"a sequence of more than {_MAX_SEQUENCE:,} items is")
    elif op == "+" and isinstance(left, str | list | tuple | bytes) \
            and isinstance(right, str | list | tuple | bytes):
        if len(left) + len(right) > _MAX_SEQUENCE:
            raise _too_large(f"a sequence of more than {_MAX_SEQUENCE:,} items is")
    elif op == "%" and isinstance(left, str | bytes):
        _check_format(left, right)


def _check_format(template: str | bytes, values: Any) -> None:
    """``'%0999999999d' % 1``: widths and precisions (also ``*`` ones) within the caps."""
    data = template.encode("utf-8", "surrogatepass") if isinstance(template, str) else template
    given = list(values) if isinstance(values, tuple) else [values]
    position = 0
    for match in _FORMAT_FIELD.finditer(data):
        for part in match.group(1), match.group(2):
            if part == b"*":
                size = given[position] if position < len(given) else 0
                position += 1
            else:
                size = int(part) if part else 0
            if isinstance(size, int) and abs(size) > _MAX_SEQUENCE:
                raise _too_large(f"a formatted field of {abs(size):,} characters is")
        if match.group(3) != b"%":
            position += 1


def fail(code: str, message: str, span: Span | None, hint: str | None = None) -> DeckError:
    return DeckError(Diagnostic(code, message, span, hint=hint))


class Evaluator:
    """Evaluates expressions; ``call`` may take over calls (the interpreter runs commands).

    ``call(node, evaluator)`` returns ``NotImplemented`` to let the evaluator handle the
    call itself (whitelisted functions and callable values such as formulas).
    """

    def __init__(self, names: Mapping[str, Any],
                 call: Callable[[ast.Call, Evaluator], Any] | None = None,
                 python: int = 3,
                 on_division: Callable[[ast.BinOp, Any, Any, Any, Any], None] | None = None):
        self.names = names
        self.call_hook = call
        # Python 2 (the decks' language up to 2013) floor-divides int / int; see
        # engine/dialects/division.py. ``on_division(node, left, right, used, other)``
        # hears of each int / int whose value differs between the two languages.
        self.python = python
        self.on_division = on_division

    def lookup(self, name: str, span: Span) -> Any:
        if name in self.names:
            return self.names[name]
        for table in (CONSTANT_NAMES, MATH_NAMES, BUILTIN_FUNCTIONS, PRELOADED_MODULES):
            if name in table:
                return table[name]
        import difflib

        known = list(self.names) + list(MATH_NAMES)
        close = difflib.get_close_matches(name, known, n=1)
        raise fail("E-NAME-UNDEFINED", f"name '{name}' is not defined", span,
                   hint=f"did you mean '{close[0]}'?" if close else
                   "define it before use (NAME = value)")

    def __call__(self, node: ast.Expr) -> Any:
        method = getattr(self, "eval_" + type(node).__name__, None)
        if method is None:
            raise fail("E-NOT-SUPPORTED",
                       f"{_describe(node)} is not supported in a deck expression", node.span,
                       hint="Ressort evaluates a safe subset of Python: arithmetic, names, "
                            "calls of math functions, literals, subscripts, comparisons")
        try:
            return method(node)
        except DeckError:
            raise
        except (SizeCapExceeded, arrays.ArrayCapExceeded) as exc:
            raise fail("E-EVAL", str(exc), node.span,
                       hint="decks compute with numbers and lists of values, not with "
                            "gigabytes; the caps are listed in docs/diagnostics.md") from None
        except ZeroDivisionError:
            raise fail("E-EVAL", "division by zero", node.span) from None
        except RecursionError:
            raise fail("E-EVAL", "recursion too deep (a deck function calls itself without "
                       "end?)", node.span) from None
        except MemoryError:
            raise fail("E-MEMORY", "not enough memory to evaluate this expression (the "
                       "run's memory budget, --max-memory, is spent)", node.span,
                       hint="decks build lists of values, not gigabytes") from None
        except (TypeError, ValueError, OverflowError, IndexError, KeyError,
                AttributeError) as exc:
            raise fail("E-EVAL", f"cannot evaluate this expression: {exc}", node.span) from None

    # -- leaves
    def eval_Constant(self, node: ast.Constant) -> Any:
        return node.value

    def eval_Name(self, node: ast.Name) -> Any:
        return self.lookup(node.id, node.span)

    # -- operators
    def eval_UnaryOp(self, node: ast.UnaryOp) -> Any:
        value = self(node.operand)
        if node.op == "-" and isinstance(value, _ndarray):
            return arrays.negative(value)
        if node.op == "-":
            return -value
        if node.op == "+":
            return +value
        if node.op == "not":
            return not value
        if node.op == "~":
            return ~value
        raise fail("E-NOT-SUPPORTED", f"operator '{node.op}'", node.span)

    def eval_BinOp(self, node: ast.BinOp) -> Any:
        function = _BINARY.get(node.op)
        if function is None:
            raise fail("E-NOT-SUPPORTED", f"operator '{node.op}' is not supported", node.span)
        left, right = self(node.left), self(node.right)
        if isinstance(left, _ndarray) or isinstance(right, _ndarray):  # inline: a hot path
            return arrays.binary(node.op, function, left, right)
        _check_binary(node.op, left, right)
        if node.op == "/" and isinstance(left, int) and isinstance(right, int):
            return self._integer_division(node, left, right)
        result = function(left, right)
        if node.op == "%" and isinstance(result, str | bytes) and len(result) > _MAX_SEQUENCE:
            raise fail("E-EVAL", f"a formatted text of {len(result):,} characters is too "
                       f"large for a deck (at most {_MAX_SEQUENCE:,})", node.span)
        if node.op == "%" and isinstance(result, str):  # '%c' % 55296: a lone surrogate
            problem = text_problem(result)
            if problem is not None:
                raise fail("E-EVAL", problem, node.span,
                           hint="build text from whole characters (%c takes 0 to 0x10FFFF, "
                                "surrogates excluded)")
        return result

    def _integer_division(self, node: ast.BinOp, left: int, right: int) -> int | float:
        floor, true = left // right, left / right
        used, other = (floor, true) if self.python == 2 else (true, floor)
        if floor != true and self.on_division is not None:
            self.on_division(node, left, right, used, other)
        return used

    def eval_Attribute(self, node: ast.Attribute) -> Any:
        base = self(node.value)
        if base is MATH_MODULE and node.attr in MATH_NAMES:
            return MATH_NAMES[node.attr]
        if base is MATH_MODULE:
            raise fail("E-IMPORT", f"math has no public name '{node.attr}'", node.span)
        try:
            if isinstance(base, arrays.NumpyView):
                return arrays.module_attribute(base, node.attr)
            if arrays.is_array(base):
                return arrays.array_attribute(base, node.attr)
            if isinstance(base, list | dict | str):
                return method_of(base, node.attr, _MAX_SEQUENCE, _too_large)
            method = concept_method(base, node.attr)
            if method is not None:
                return _located(method, node)
        except AttributeError as error:
            raise fail("E-NOT-SUPPORTED", str(error), node.span,
                       hint="the names a deck may use are listed in docs/language.md"
                       ) from None
        raise fail("E-NOT-SUPPORTED", "attribute access (methods of concepts or modules) is "
                   "not supported", node.span,
                   hint="decks may call the methods of their own lists, dicts, strings and "
                        "arrays, and the names of math and numpy listed in docs/language.md")

    def eval_BoolOp(self, node: ast.BoolOp) -> Any:
        value: Any = None
        for operand in node.values:
            value = self(operand)
            if (node.op == "and") != bool(value):
                return value
        return value

    def eval_Compare(self, node: ast.Compare) -> Any:
        left = self(node.left)
        for op, comparator in zip(node.ops, node.comparators, strict=True):
            right = self(comparator)
            if (isinstance(left, _ndarray) or isinstance(right, _ndarray)) \
                    and op not in ("in", "not in"):
                if len(node.ops) > 1:
                    raise fail("E-EVAL", "a chained comparison of arrays has no single "
                               "truth value", node.span, hint="compare once: a >= b")
                arrays.broadcast_size(left, right)
                return arrays.checked(_COMPARE[op](left, right))  # an array of booleans
            if op in ("in", "not in") and isinstance(right, range) \
                    and type(left) not in (int, bool):  # range scans every item then
                _bounded(right)
            if not _COMPARE[op](left, right):
                return False
            left = right
        return True

    def eval_IfExp(self, node: ast.IfExp) -> Any:
        return self(node.body) if self(node.test) else self(node.orelse)

    # -- containers
    def eval_Tuple(self, node: ast.Tuple) -> tuple:
        return tuple(self._elements(node.elts))

    def eval_List(self, node: ast.List) -> list:
        return self._elements(node.elts)

    def eval_Set(self, node: ast.Set) -> set:
        return set(self._elements(node.elts))

    def eval_Dict(self, node: ast.Dict) -> dict:
        result: dict = {}
        for item in node.items:
            if item.key is None:
                result.update(self(item.value))
            else:
                result[self(item.key)] = self(item.value)
        return result

    def _elements(self, elements: list[ast.Expr]) -> list:
        values: list = []
        for element in elements:
            if isinstance(element, ast.Starred):
                values.extend(self(element.value))
            else:
                values.append(self(element))
        return values

    def eval_Subscript(self, node: ast.Subscript) -> Any:
        base, index = self(node.value), self(node.index)
        if isinstance(base, _ndarray):
            arrays.check_subscript(base, index)
            return arrays.checked(base[index])
        if isinstance(base, Table):
            try:
                return table_cell(base, index)
            except ConceptMethodError as error:
                raise fail("E-TABLE-CELL", str(error), node.span) from None
        return base[index]

    def eval_Slice(self, node: ast.Slice) -> slice:
        part = lambda e: None if e is None else self(e)  # noqa: E731
        return slice(part(node.lower), part(node.upper), part(node.step))

    def eval_ListComp(self, node: ast.ListComp) -> list:
        return list(self._comprehension(node.elt, node.generators))

    def eval_GeneratorExp(self, node: ast.GeneratorExp) -> list:
        return list(self._comprehension(node.elt, node.generators))

    def eval_SetComp(self, node: ast.SetComp) -> set:
        return set(self._comprehension(node.elt, node.generators))

    def _comprehension(self, element: ast.Expr, generators: list[ast.Comprehension]):
        scope = dict(self.names)
        inner = Evaluator(scope, self.call_hook, self.python, self.on_division)
        steps = [0]

        def produce(level: int):
            if level == len(generators):
                yield inner(element)
                return
            generator = generators[level]
            iterable = inner(generator.iter)
            iterated(iterable, "loop over", generator.iter.span)
            if isinstance(iterable, range | list | tuple | str | dict | set) \
                    and steps[0] + _length(iterable) > _MAX_STEPS:
                raise fail("E-EVAL", f"a comprehension of more than {_MAX_STEPS:,} steps is "
                           "too large for a deck", generator.iter.span)
            for item in iterable:
                steps[0] += 1
                if steps[0] > _MAX_STEPS:
                    raise fail("E-EVAL", f"a comprehension of more than {_MAX_STEPS:,} "
                               "steps is too large for a deck", generator.iter.span)
                bind_target(generator.target, item, scope)
                if all(inner(condition) for condition in generator.ifs):
                    yield from produce(level + 1)

        return produce(0)

    # -- calls
    def eval_Call(self, node: ast.Call) -> Any:
        if self.call_hook is not None:
            result = self.call_hook(node, self)
            if result is not NotImplemented:
                return result
        function = self(node.func)
        if not callable(function) or isinstance(function, type) and function not in (
                int, float, str, bool, list, tuple, dict, set, range, complex, zip, enumerate,
                reversed):
            raise fail("E-EVAL", f"'{_describe(node.func)}' cannot be called", node.func.span)
        return function(*self._elements(node.args), **self.keywords(node.keywords))

    def keywords(self, keywords: list[ast.Keyword]) -> dict[str, Any]:
        """``name=value`` arguments (and ``**mapping``) of a call, evaluated in order."""
        values: dict[str, Any] = {}
        for keyword in keywords:
            if keyword.name is None:
                mapping = self(keyword.value)
                if not isinstance(mapping, Mapping) or \
                        not all(isinstance(key, str) for key in mapping):
                    raise fail("E-EVAL", f"** needs a dict whose keys are keyword names, "
                               f"not {_kind(mapping)}", keyword.value.span,
                               hint="write **{'NAME': value}")
                values.update(mapping)
            else:
                values[keyword.name] = self(keyword.value)
        return values


def _located(method: Any, node: ast.Attribute) -> Any:
    """A concept method whose bad arguments are an E-EVAL at the call (not a traceback)."""
    def call(*args: Any, **kwargs: Any) -> Any:
        try:
            return method(*args, **kwargs)
        except (ConceptMethodError, TypeError) as error:
            raise fail("E-EVAL", f"{node.attr}(): {error}", node.span,
                       hint="the concept methods and their arguments are listed in "
                            "docs/language.md") from None
    return call


def iterated(value: Any, what: str, span: Span | None) -> Any:
    """``iter(value)``, or ``E-EVAL`` at ``span`` when it cannot be iterated (``for i in 5``,
    ``a, b = 1``, a loop over a mesh)."""
    try:
        return iter(value)
    except TypeError:
        raise fail("E-EVAL", f"cannot {what} {_kind(value)}: it is not a sequence", span,
                   hint="loop over a list, a tuple or a range") from None


def _kind(value: Any) -> str:
    """``an int (5)``, ``a dict ({1: 2})``, ``a Mesh``: what a value is, shortly."""
    name = type(value).__name__
    kind = f"a{'n' if name[:1].lower() in 'aeiou' else ''} {name}"
    if isinstance(value, int | float | complex | str | bool | dict | list | tuple):
        text = reprlib.repr(value)
        return f"{kind} ({text})"
    return kind


def text_problem(text: str) -> str | None:
    """Why ``text`` cannot be written anywhere (a lone surrogate: ``'%c' % 55296``)."""
    if text.isascii():
        return None
    try:
        text.encode("utf-8")
    except UnicodeEncodeError as error:
        return (f"the text holds {text[error.start]!r}, half of a surrogate pair, which no "
                "file can hold")
    return None


def bind_target(target: ast.Expr, value: Any, scope: dict[str, Any],
                evaluator: Evaluator | None = None) -> None:
    """Assign ``value`` to a Name target, unpack it into a Tuple/List of names, or (with
    the ``evaluator`` of the container and index) store it into an item or a slice of a
    deck's own list, dict or array."""
    if isinstance(target, ast.Name):
        scope[target.id] = value
    elif isinstance(target, (ast.Tuple, ast.List)):
        values = (list(_bounded(iterated(value, "unpack", target.span)))
                  if not arrays.is_array(value) else list(value))
        if len(values) != len(target.elts):
            raise fail("E-EVAL", f"cannot unpack {len(values)} values into {len(target.elts)}",
                       target.span)
        for element, item in zip(target.elts, values, strict=True):
            bind_target(element, item, scope, evaluator)
    elif isinstance(target, ast.Subscript) and evaluator is not None:
        container, index = evaluator(target.value), evaluator(target.index)
        try:
            store_item(container, index, value)
        except (SizeCapExceeded, arrays.ArrayCapExceeded) as error:
            raise fail("E-EVAL", str(error), target.span) from None
        except (TypeError, ValueError, IndexError, KeyError) as error:
            raise fail("E-EVAL", f"cannot assign this item: {error}", target.span) from None
    else:
        raise fail("E-NOT-SUPPORTED", f"assignment to {_describe(target)} is not supported",
                   target.span)


def store_item(container: Any, index: Any, value: Any) -> None:
    """``container[index] = value`` for a deck's own list, dict or array only (never a
    concept's data), within the caps: a slice may not grow a list beyond them."""
    if arrays.is_array(container):
        arrays.set_item(container, index, value)
    elif isinstance(container, list):
        if isinstance(index, slice):
            items = list(_bounded(value))
            removed = len(range(*index.indices(len(container))))
            if len(container) - removed + len(items) > _MAX_SEQUENCE:
                raise _too_large(f"a list of more than {_MAX_SEQUENCE:,} items is")
            container[index] = items
        else:
            container[index] = value
    elif isinstance(container, dict):
        if len(container) >= _MAX_SEQUENCE and index not in container:
            raise _too_large(f"a dict of more than {_MAX_SEQUENCE:,} items is")
        container[index] = value
    else:
        raise TypeError(f"items of a {type(container).__name__} cannot be assigned in a deck "
                        "(only those of its own lists, dicts and arrays)")


def delete_item(container: Any, index: Any) -> None:
    """``del container[index]`` for a deck's own list or dict."""
    if isinstance(container, list | dict):
        del container[index]
    else:
        raise TypeError(f"items of a {type(container).__name__} cannot be deleted in a deck")


def evaluate(expr: ast.Expr, names: Mapping[str, Any]) -> Any:
    """Evaluate ``expr`` with ``names`` in scope (no command calls)."""
    return Evaluator(names)(expr)


def _describe(node: ast.Node) -> str:
    kinds = {
        "Lambda": "a lambda", "Attribute": "attribute access", "FString": "an f-string",
        "DictComp": "a dict comprehension", "NamedExpr": "an assignment expression",
        "Yield": "yield", "Await": "await", "Starred": "a starred expression",
    }
    if isinstance(node, ast.Name):
        return node.id
    return kinds.get(type(node).__name__, type(node).__name__)
