"""The numpy a deck may use: an explicit allow-list over real numpy, with size caps.

Decks of the reference code post-process results with ``import numpy as NP``: arrays of
a function's values, arithmetic, comparisons, cumulated sums, where a condition holds.
Ressort gives them that, and nothing else: ``import numpy`` binds ``NUMPY``, a read-only
view whose names are those of ``FUNCTIONS`` and ``CONSTANTS`` (``numpy.linalg``: those of
``LINALG``); an array's attributes are those of ``ARRAY_ATTRIBUTES``. The real module is
never handed to a deck (no file, no OS, no ``numpy.lib``, no ``frombuffer``...). Arrays
hold numbers or booleans only (never Python objects), and no call or operation makes an
array of more than ``MAX_ITEMS`` items: sizes are checked before numpy allocates.

One behaviour of the numpy of 2013 is kept because decks rely on it: ``-`` between two
boolean arrays is their exclusive or (numpy 1.9 and later refuse it), and unary ``-`` of
a boolean array is its negation. The list is in docs/language.md ("numpy").
"""

from __future__ import annotations

import contextvars
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

ndarray = np.ndarray  # the type the evaluator tests its operands against

#: items of one array, at most (the cap on sequences of the rest of the language)
MAX_ITEMS = 10_000_000

#: array kinds a deck may hold: booleans, integers, reals, complex numbers
_KINDS = frozenset("biufc")


class ArrayCapExceeded(Exception):
    """An array beyond the caps, or of objects or text; located by the evaluator."""


class NumpyView:
    """What ``import numpy`` (or ``numpy.linalg``) gives a deck: the allowed names only.

    ``__slots__`` and no ``__getattr__``: a deck reaches the names through
    ``attribute`` only, never through Python's attribute machinery.
    """

    __slots__ = ("name", "names")

    def __init__(self, name: str, names: dict[str, Any]):
        self.name, self.names = name, names

    def __repr__(self) -> str:
        return f"<module '{self.name}' (the subset decks may use)>"


def _size_of(shape: Any) -> int:
    if isinstance(shape, bool):
        raise ArrayCapExceeded("an array size must be an integer, not a boolean")
    dims = (shape,) if isinstance(shape, int | np.integer) else tuple(shape)
    size = 1
    for dim in dims:
        if isinstance(dim, bool) or not isinstance(dim, int | np.integer):
            raise ArrayCapExceeded(f"an array dimension must be an integer, got {dim!r}")
        if dim < 0:
            raise ArrayCapExceeded(f"an array dimension cannot be negative ({dim})")
        size *= int(dim)
        if size > MAX_ITEMS:
            break
    return size


def _check_size(size: int) -> None:
    if size > MAX_ITEMS:
        raise ArrayCapExceeded(f"an array of {size:,} items is too large for a deck (at most "
                               f"{MAX_ITEMS:,})")


def checked(value: Any) -> Any:
    """``value`` (a numpy result) if it is numbers or booleans within the cap; numpy
    scalars become Python numbers, as the rest of a deck computes with them."""
    if isinstance(value, tuple):
        return tuple(checked(item) for item in value)
    if isinstance(value, np.ndarray):
        if value.dtype.kind not in _KINDS:
            raise ArrayCapExceeded("arrays hold numbers or booleans only (this one would "
                                   f"hold {value.dtype.kind!r} items)")
        _check_size(value.size)
        return value
    if isinstance(value, np.generic):
        return value.item()
    return value


def _dtype(value: Any) -> Any:
    """The dtype a deck may ask for: float, int, bool, complex (or their numpy names)."""
    allowed = {float: float, int: int, bool: bool, complex: complex,
               "float": float, "float64": float, "int": int, "int64": int, "bool": bool,
               "complex": complex, "complex128": complex, None: None}
    try:
        return allowed[value]
    except (KeyError, TypeError):
        raise ArrayCapExceeded(f"dtype {value!r} is not one a deck may use (float, int, "
                               "bool, complex)") from None


def _array_argument(value: Any) -> Any:
    """A deck's list, tuple or array, checked to hold numbers or booleans (never Python
    objects) and at most ``MAX_ITEMS`` of them before numpy sees it; passed unchanged
    (``concatenate([a, b])`` of arrays of different lengths stays valid)."""
    if isinstance(value, np.ndarray):
        return checked(value)
    if isinstance(value, list | tuple | range):
        _check_size(_items_of(value))
    return value


def _items_of(value: Any, budget: int = MAX_ITEMS) -> int:
    """How many numbers a (nested) sequence of numbers and arrays holds; beyond
    ``budget`` the count stops early. Anything but numbers, booleans and arrays of them
    is refused."""
    if isinstance(value, np.ndarray):
        checked(value)
        return int(value.size)
    if isinstance(value, bool | int | float | complex | np.number | np.bool_):
        return 1
    if isinstance(value, range):
        return len(value)
    if isinstance(value, list | tuple):
        total = 0
        for item in value:
            total += _items_of(item, budget - total)
            if total > budget:
                break
        return total
    raise ArrayCapExceeded(f"arrays hold numbers or booleans only, not "
                           f"{type(value).__name__} values")


def _wrap(function: Callable[..., Any], *, sizes: Callable[..., int] | None = None
          ) -> Callable[..., Any]:
    """``function`` of numpy with its array arguments checked, its result checked, and
    (``sizes``) the size of what it would allocate checked first."""
    def safe(*args: Any, **kwargs: Any) -> Any:
        if "dtype" in kwargs:
            kwargs["dtype"] = _dtype(kwargs["dtype"])
        for forbidden in ("out", "where", "like", "casting", "order", "subok"):
            if forbidden in kwargs:
                raise ArrayCapExceeded(f"the argument {forbidden}= is not available in a deck")
        if sizes is not None:
            _check_size(sizes(*args, **kwargs))
        values = [_array_argument(a) for a in args]
        return checked(function(*values, **kwargs))

    safe.__name__ = safe.__qualname__ = getattr(function, "__name__", "function")
    return safe


def _shape_size(shape: Any, *_: Any, **__: Any) -> int:
    return _size_of(shape)


def _arange_size(*args: Any, **_: Any) -> int:
    numbers = [float(a) for a in args[:3]]
    start, stop, step = (0.0, numbers[0], 1.0) if len(numbers) == 1 else \
        (numbers[0], numbers[1], numbers[2] if len(numbers) == 3 else 1.0)
    if step == 0 or not all(math.isfinite(n) for n in (start, stop, step)):
        return 0
    return max(0, math.ceil((stop - start) / step))


def _linspace_size(start: Any, stop: Any, num: Any = 50, *_: Any, **kwargs: Any) -> int:
    return _size_of(kwargs.get("num", num))


def _diff_size(array: Any, n: Any) -> int:
    """``diff(a, n)`` loops ``n`` times: ``n`` beyond the array's length is refused (its
    result would be empty anyway) rather than looped a billion times."""
    length = len(array) if isinstance(array, np.ndarray | list | tuple) else 0
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or not 0 <= n <= length:
        raise ArrayCapExceeded(f"diff(..., n={n!r}): n must be an integer from 0 to the "
                               f"array's length ({length})")
    return length


def _array(value: Any, dtype: Any = None) -> Any:
    return checked(np.array(_array_argument(value), dtype=_dtype(dtype)))


def _concatenate(arrays: Any, *args: Any, **kwargs: Any) -> Any:
    """``concatenate``: the total size is checked before numpy joins the arrays."""
    if not isinstance(arrays, list | tuple):
        raise ArrayCapExceeded("concatenate takes a list of arrays")
    _check_size(sum(_items_of(a) for a in arrays))
    return checked(np.concatenate(list(arrays), *args, **kwargs))


#: the numpy functions a deck may call (by name in the module view)
FUNCTIONS: dict[str, Callable[..., Any]] = {
    "array": _array, "asarray": _array,
    "zeros": _wrap(np.zeros, sizes=_shape_size), "ones": _wrap(np.ones, sizes=_shape_size),
    "arange": _wrap(np.arange, sizes=_arange_size),
    "linspace": _wrap(np.linspace, sizes=_linspace_size),
    **{name: _wrap(getattr(np, name)) for name in (
        "abs", "absolute", "sign", "sqrt", "exp", "log", "log10", "sin", "cos", "tan",
        "arcsin", "arccos", "arctan", "arctan2", "sinh", "cosh", "tanh", "floor", "ceil",
        "round", "fabs", "hypot", "maximum", "minimum", "sum", "cumsum", "prod", "cumprod",
        "mean", "std", "max", "min", "amax", "amin", "argmax", "argmin", "nonzero", "where",
        "dot", "transpose", "sort", "argsort", "interp", "all", "any",
        "logical_and", "logical_or", "logical_not", "logical_xor", "isnan", "isfinite",
        "real", "imag", "conj", "ravel", "shape", "size", "trapezoid", "count_nonzero")},
    "diff": _wrap(np.diff, sizes=lambda a, n=1, *_, **k: _diff_size(a, k.get("n", n))),
}
FUNCTIONS["trapz"] = FUNCTIONS["trapezoid"]  # the name of 2013

#: the folder a run's ``numpy.savetxt`` writes into (the run's output folder); None: the
#: call is checked and writes nothing (``ressort check``, unit tests)
SAVETXT_FOLDER: contextvars.ContextVar[Path | None] = contextvars.ContextVar(
    "SAVETXT_FOLDER", default=None)
#: the files the run reads (its deck parts and units), which savetxt never writes over
SAVETXT_INPUTS: contextvars.ContextVar[frozenset[Path]] = contextvars.ContextVar(
    "SAVETXT_INPUTS", default=frozenset())


def _savetxt(fname: Any, X: Any, fmt: Any = "%.18e", delimiter: Any = " ",  # noqa: N803
             newline: Any = "\n", header: Any = "", footer: Any = "",
             comments: Any = "# ") -> None:
    """``numpy.savetxt`` of a modern deck (dialect_modern.md §3.3): output only, into the
    run's output folder, under a plain file name (no folder, no '..'), never over a file
    the run reads."""
    if not isinstance(fname, str) or not fname or fname != Path(fname).name \
            or fname.startswith(".") or "\\" in fname:
        raise ArrayCapExceeded(f"savetxt writes a plain file name in the run's output "
                               f"folder, not {fname!r}")
    for name, value in (("fmt", fmt), ("delimiter", delimiter), ("newline", newline),
                        ("header", header), ("footer", footer), ("comments", comments)):
        if not isinstance(value, str):
            raise ArrayCapExceeded(f"savetxt's {name} must be a text")
    data = checked(np.asarray(X))
    if data.dtype.kind not in _KINDS or data.ndim > 2:
        raise ArrayCapExceeded("savetxt writes a 1-D or 2-D array of numbers")
    folder = SAVETXT_FOLDER.get()
    if folder is None:
        return None
    target = folder / fname
    if target.resolve() in SAVETXT_INPUTS.get():
        raise ArrayCapExceeded(f"savetxt does not write over {fname!r}: the run reads it")
    np.savetxt(target, data, fmt=fmt, delimiter=delimiter, newline=newline, header=header,
               footer=footer, comments=comments)
    return None


FUNCTIONS["savetxt"] = _savetxt
FUNCTIONS["concatenate"] = _concatenate
CONSTANTS: dict[str, Any] = {"pi": math.pi, "e": math.e, "inf": math.inf, "nan": math.nan,
                             "newaxis": None}
#: ``numpy.linalg``: what a small dense problem needs
LINALG: dict[str, Callable[..., Any]] = {
    name: _wrap(getattr(np.linalg, name)) for name in ("norm", "det", "solve", "inv")}
LINALG_VIEW = NumpyView("numpy.linalg", dict(LINALG))
NUMPY = NumpyView("numpy", {**FUNCTIONS, **CONSTANTS, "linalg": LINALG_VIEW})

#: what a deck may read of an array (methods are bound to it, their results checked)
ARRAY_ATTRIBUTES = frozenset({
    "shape", "size", "ndim", "T", "real", "imag", "astype", "sum", "cumsum", "prod",
    "mean", "max", "min", "argmax", "argmin", "nonzero", "tolist", "copy", "reshape",
    "transpose", "flatten", "ravel", "dot", "any", "all", "sort", "argsort", "std", "conj",
})

#: module names a deck may import: numpy and its linalg, as these views
MODULES = {"numpy": NUMPY, "numpy.linalg": LINALG_VIEW}


def module_attribute(view: NumpyView, name: str) -> Any:
    """``NP.name``: an allowed function or constant; anything else is refused."""
    try:
        return view.names[name]
    except KeyError:
        raise AttributeError(f"'{name}' is not among the numpy names a deck may use "
                             f"(see docs/language.md)") from None


def array_attribute(array: np.ndarray, name: str) -> Any:
    """``a.name`` of an allowed attribute; methods come back with checked results."""
    if name not in ARRAY_ATTRIBUTES:
        raise AttributeError(f"arrays have no attribute '{name}' a deck may use (see "
                             "docs/language.md)")
    if name == "astype":
        return lambda dtype: checked(array.astype(_dtype(dtype)))
    if name == "reshape":
        return lambda *shape: checked(array.reshape(*shape))
    value = getattr(array, name)
    if callable(value):
        method = value
        return lambda *args, **kwargs: checked(method(*[_array_argument(a) for a in args],
                                                      **kwargs))
    return checked(value)


def is_array(value: Any) -> bool:
    return isinstance(value, np.ndarray)


def broadcast_size(left: Any, right: Any) -> int:
    """Items of ``left op right`` when one is an array (checked before numpy computes)."""
    shapes = [np.shape(v) for v in (left, right)
              if isinstance(v, np.ndarray | list | tuple)]
    try:
        shape = np.broadcast_shapes(*shapes)
    except ValueError as error:
        raise ArrayCapExceeded(f"arrays of shapes {' and '.join(map(str, shapes))} do not "
                               f"combine ({error})") from None
    return _size_of(shape)


def binary(op: str, function: Callable[[Any, Any], Any], left: Any, right: Any) -> Any:
    """``left op right`` where one side is an array: the size checked first; ``-``
    between boolean arrays is their exclusive or, as numpy did until 2014."""
    _check_size(broadcast_size(left, right))
    for side in (left, right):
        if isinstance(side, list | tuple):
            _array_argument(side)
    if op == "-" and _boolean(left) and _boolean(right):
        return checked(np.logical_xor(left, right))
    return checked(function(left, right))


def negative(value: np.ndarray) -> Any:
    """``-a``: of a boolean array its negation (numpy until 2014), else the opposite."""
    return checked(np.logical_not(value) if value.dtype.kind == "b" else -value)


def _boolean(value: Any) -> bool:
    return isinstance(value, np.ndarray) and value.dtype.kind == "b" or \
        isinstance(value, bool | np.bool_)


def subscript_size(array: np.ndarray, index: Any) -> int:
    """An upper bound of the items of ``array[index]`` (an index array may repeat rows)."""
    parts = index if isinstance(index, tuple) else (index,)
    size = array.size
    for part in parts:
        if isinstance(part, np.ndarray | list) and np.ndim(part) >= 1 \
                and array.ndim >= 1 and array.shape[0]:
            rows = np.size(part) if np.asarray(part).dtype.kind != "b" else array.shape[0]
            size = max(size, rows * (array.size // array.shape[0]))
        elif part is None:
            continue
    return size


def check_subscript(array: np.ndarray, index: Any) -> None:
    _check_size(subscript_size(array, index))


def set_item(array: np.ndarray, index: Any, value: Any) -> None:
    """``a[index] = value``: numbers into an array of numbers (values are converted)."""
    array[index] = _array_argument(value) if isinstance(value, list | tuple) else value
