"""Our parser against Python's own: same verdict, same tree, same positions.

For every snippet (written for this test), Python's ``compile()`` decides whether it is
valid Python 3. We must accept exactly the valid ones, and for those our AST must have
the same shape, operators, values and source positions as Python's ``ast`` — an
independent oracle for precedence, associativity, chained comparisons, literals and
spans. Invalid snippets must give a DeckError with located diagnostics.
"""

from __future__ import annotations

import ast as pyast
import warnings

import pytest

from ressort.base.diagnostics import DeckError
from ressort.syntax import ast
from ressort.syntax.parser import parse

_BINOPS = {
    pyast.Add: "+", pyast.Sub: "-", pyast.Mult: "*", pyast.Div: "/", pyast.FloorDiv: "//",
    pyast.Mod: "%", pyast.Pow: "**", pyast.MatMult: "@", pyast.LShift: "<<",
    pyast.RShift: ">>", pyast.BitOr: "|", pyast.BitXor: "^", pyast.BitAnd: "&",
}
_UNARY = {pyast.USub: "-", pyast.UAdd: "+", pyast.Invert: "~", pyast.Not: "not"}
_COMPARE = {
    pyast.Lt: "<", pyast.Gt: ">", pyast.Eq: "==", pyast.NotEq: "!=", pyast.LtE: "<=",
    pyast.GtE: ">=", pyast.In: "in", pyast.NotIn: "not in", pyast.Is: "is",
    pyast.IsNot: "is not",
}


def _pos(node) -> tuple:
    return (node.lineno, node.col_offset + 1, node.end_lineno, node.end_col_offset + 1)


def _ours(node) -> tuple:
    s = node.span
    return (s.line, s.col, s.end_line, s.end_col)


def _params(args: pyast.arguments) -> list:
    """Python's arguments → [(name, kind, default, annotation)] in source order."""
    out = []
    positional = args.posonlyargs + args.args
    defaults = [None] * (len(positional) - len(args.defaults)) + list(args.defaults)
    for index, (arg, default) in enumerate(zip(positional, defaults, strict=True)):
        kind = "posonly" if index < len(args.posonlyargs) else "normal"
        out.append((arg, kind, default))
    if args.vararg:
        out.append((args.vararg, "varargs", None))
    for arg, default in zip(args.kwonlyargs, args.kw_defaults, strict=True):
        out.append((arg, "kwonly", default))
    if args.kwarg:
        out.append((args.kwarg, "varkw", None))
    return out


class Mismatch(AssertionError):
    pass


def same(py, ours, where="") -> None:
    """Assert that Python's node ``py`` and our node ``ours`` are the same tree."""
    if py is None or ours is None:
        if py is not ours:
            raise Mismatch(f"{where}: {py!r} vs {ours!r}")
        return
    if isinstance(py, list):
        if not isinstance(ours, list) or len(py) != len(ours):
            raise Mismatch(f"{where}: lists differ: {py!r} vs {ours!r}")
        for i, (a, b) in enumerate(zip(py, ours, strict=True)):
            same(a, b, f"{where}[{i}]")
        return
    name = type(py).__name__
    here = f"{where}/{name}"

    def check(condition, what=""):
        if not condition:
            raise Mismatch(f"{here}: {what} python={pyast.dump(py)[:200]} ours={ours!r}"[:900])

    def position():
        check(_pos(py) == _ours(ours), f"position {_pos(py)} != {_ours(ours)}")

    kind = type(py)
    # ---------------------------------------------------------------- statements
    if kind is pyast.Expr:
        check(type(ours) is ast.ExprStmt)
        position()
        same(py.value, ours.value, here)
    elif kind is pyast.Assign:
        check(type(ours) is ast.Assign)
        position()
        same(py.targets, ours.targets, here)
        same(py.value, ours.value, here)
    elif kind is pyast.AugAssign:
        check(type(ours) is ast.AugAssign and ours.op == _BINOPS[type(py.op)])
        position()
        same(py.target, ours.target, here)
        same(py.value, ours.value, here)
    elif kind is pyast.AnnAssign:
        check(type(ours) is ast.AnnAssign)
        position()
        same(py.target, ours.target, here)
        same(py.annotation, ours.annotation, here)
        same(py.value, ours.value, here)
    elif kind in (pyast.Pass, pyast.Break, pyast.Continue):
        check(type(ours).__name__ == name)
        position()
    elif kind is pyast.Return:
        check(type(ours) is ast.Return)
        position()
        same(py.value, ours.value, here)
    elif kind is pyast.Delete:
        check(type(ours) is ast.Delete)
        position()
        same(py.targets, ours.targets, here)
    elif kind in (pyast.Global, pyast.Nonlocal):
        check(type(ours) is ast.Global and ours.names == py.names
              and ours.nonlocal_ == (kind is pyast.Nonlocal))
        position()
    elif kind is pyast.Raise:
        check(type(ours) is ast.Raise)
        position()
        same(py.exc, ours.exc, here)
        same(py.cause, ours.cause, here)
    elif kind is pyast.Assert:
        check(type(ours) is ast.Assert)
        position()
        same(py.test, ours.test, here)
        same(py.msg, ours.msg, here)
    elif kind is pyast.Import:
        check(type(ours) is ast.Import)
        position()
        same(py.names, ours.names, here)
    elif kind is pyast.ImportFrom:
        check(type(ours) is ast.ImportFrom and ours.module == (py.module or "")
              and ours.level == py.level)
        position()
        same(py.names, ours.names, here)
    elif kind is pyast.alias:
        check(type(ours) is ast.Alias and ours.name == py.name and ours.asname == py.asname)
        position()
    elif kind is pyast.If:
        check(type(ours) is ast.If)
        position()
        same(py.test, ours.test, here)
        same(py.body, ours.body, here)
        same(py.orelse, ours.orelse, here)
    elif kind in (pyast.For, pyast.AsyncFor):
        check(type(ours) is ast.For and ours.is_async == (kind is pyast.AsyncFor))
        position()
        same(py.target, ours.target, here)
        same(py.iter, ours.iter, here)
        same(py.body, ours.body, here)
        same(py.orelse, ours.orelse, here)
    elif kind is pyast.While:
        check(type(ours) is ast.While)
        position()
        same(py.test, ours.test, here)
        same(py.body, ours.body, here)
        same(py.orelse, ours.orelse, here)
    elif kind in (pyast.With, pyast.AsyncWith):
        check(type(ours) is ast.With and ours.is_async == (kind is pyast.AsyncWith))
        position()
        check(len(py.items) == len(ours.items), "with items")
        for a, b in zip(py.items, ours.items, strict=True):
            same(a.context_expr, b.context, here)
            same(a.optional_vars, b.target, here)
        same(py.body, ours.body, here)
    elif kind is pyast.Try:
        check(type(ours) is ast.Try)
        position()
        same(py.body, ours.body, here)
        same(py.handlers, ours.handlers, here)
        same(py.orelse, ours.orelse, here)
        same(py.finalbody, ours.finalbody, here)
    elif kind is pyast.ExceptHandler:
        check(type(ours) is ast.ExceptHandler and ours.name == py.name)
        position()
        same(py.type, ours.type, here)
        same(py.body, ours.body, here)
    elif kind in (pyast.FunctionDef, pyast.AsyncFunctionDef):
        check(type(ours) is ast.FunctionDef and ours.name == py.name
              and ours.is_async == (kind is pyast.AsyncFunctionDef))
        position()
        same_params(py.args, ours.params, here)
        same(py.body, ours.body, here)
        same(py.decorator_list, ours.decorators, here)
        same(py.returns, ours.returns, here)
    elif kind is pyast.ClassDef:
        check(type(ours) is ast.ClassDef and ours.name == py.name)
        position()
        same(py.bases, ours.bases, here)
        same(py.keywords, ours.keywords, here)
        same(py.body, ours.body, here)
        same(py.decorator_list, ours.decorators, here)
    # ---------------------------------------------------------------- expressions
    elif kind is pyast.Name:
        check(type(ours) is ast.Name and ours.id == py.id)
        position()
    elif kind is pyast.Constant:
        check(type(ours) is ast.Constant, "constant")
        check(type(ours.value) is type(py.value) and ours.value == py.value
              or (py.value != py.value and ours.value != ours.value), "value")
        position()
    elif kind is pyast.JoinedStr:
        check(type(ours) is ast.FString)
        position()
    elif kind is pyast.UnaryOp:
        check(type(ours) is ast.UnaryOp and ours.op == _UNARY[type(py.op)])
        position()
        same(py.operand, ours.operand, here)
    elif kind is pyast.BinOp:
        check(type(ours) is ast.BinOp and ours.op == _BINOPS[type(py.op)], "binop")
        position()
        same(py.left, ours.left, here)
        same(py.right, ours.right, here)
    elif kind is pyast.BoolOp:
        check(type(ours) is ast.BoolOp
              and ours.op == ("and" if type(py.op) is pyast.And else "or"))
        position()
        same(py.values, ours.values, here)
    elif kind is pyast.Compare:
        check(type(ours) is ast.Compare and ours.ops == [_COMPARE[type(o)] for o in py.ops])
        position()
        same(py.left, ours.left, here)
        same(py.comparators, ours.comparators, here)
    elif kind is pyast.IfExp:
        check(type(ours) is ast.IfExp)
        position()
        same(py.test, ours.test, here)
        same(py.body, ours.body, here)
        same(py.orelse, ours.orelse, here)
    elif kind is pyast.Call:
        check(type(ours) is ast.Call)
        position()
        same(py.func, ours.func, here)
        same(py.args, ours.args, here)
        same(py.keywords, ours.keywords, here)
    elif kind is pyast.keyword:
        check(type(ours) is ast.Keyword and ours.name == py.arg)
        position()
        if py.arg is not None:
            s = ours.name_span
            check((s.line, s.col, s.end_col - s.col) == (py.lineno, py.col_offset + 1,
                                                           len(py.arg)), "name_span")
        same(py.value, ours.value, here)
    elif kind is pyast.Attribute:
        check(type(ours) is ast.Attribute and ours.attr == py.attr)
        position()
        same(py.value, ours.value, here)
    elif kind is pyast.Subscript:
        check(type(ours) is ast.Subscript)
        position()
        same(py.value, ours.value, here)
        same(py.slice, ours.index, here)
    elif kind is pyast.Slice:
        check(type(ours) is ast.Slice)
        position()
        same(py.lower, ours.lower, here)
        same(py.upper, ours.upper, here)
        same(py.step, ours.step, here)
    elif kind in (pyast.Tuple, pyast.List, pyast.Set):
        check(type(ours).__name__ == name)
        position()
        same(py.elts, ours.elts, here)
    elif kind is pyast.Dict:
        check(type(ours) is ast.Dict and len(ours.items) == len(py.keys))
        position()
        for key, value, item in zip(py.keys, py.values, ours.items, strict=True):
            same(key, item.key, here)
            same(value, item.value, here)
    elif kind in (pyast.ListComp, pyast.SetComp, pyast.GeneratorExp):
        check(type(ours).__name__ == name)
        position()
        same(py.elt, ours.elt, here)
        same_generators(py.generators, ours.generators, here)
    elif kind is pyast.DictComp:
        check(type(ours) is ast.DictComp)
        position()
        same(py.key, ours.key, here)
        same(py.value, ours.value, here)
        same_generators(py.generators, ours.generators, here)
    elif kind is pyast.Lambda:
        check(type(ours) is ast.Lambda)
        position()
        same_params(py.args, ours.params, here)
        same(py.body, ours.body, here)
    elif kind is pyast.NamedExpr:
        check(type(ours) is ast.NamedExpr)
        position()
        same(py.target, ours.target, here)
        same(py.value, ours.value, here)
    elif kind in (pyast.Yield, pyast.YieldFrom):
        check(type(ours) is ast.Yield and ours.is_from == (kind is pyast.YieldFrom))
        position()
        same(py.value, ours.value, here)
    elif kind is pyast.Await:
        check(type(ours) is ast.Await)
        position()
        same(py.value, ours.value, here)
    elif kind is pyast.Starred:
        check(type(ours) is ast.Starred)
        position()
        same(py.value, ours.value, here)
    else:  # pragma: no cover - a snippet used a construct this oracle does not know
        raise Mismatch(f"{here}: no comparison written for {name}")


def same_params(py: pyast.arguments, ours: ast.Parameters, where: str) -> None:
    expected = _params(py)
    if len(expected) != len(ours.params):
        raise Mismatch(f"{where}: parameters {pyast.dump(py)} vs {ours.params}")
    for (arg, kind, default), param in zip(expected, ours.params, strict=True):
        if (param.name, param.kind) != (arg.arg, kind) or _pos(arg) != _ours(param):
            raise Mismatch(f"{where}: parameter {arg.arg} {kind} {_pos(arg)} vs {param}")
        same(default, param.default, where)
        same(arg.annotation, param.annotation, where)


def same_generators(py: list, ours: list, where: str) -> None:
    if len(py) != len(ours):
        raise Mismatch(f"{where}: generators differ")
    for a, b in zip(py, ours, strict=True):
        if a.is_async != b.is_async:
            raise Mismatch(f"{where}: async comprehension")
        same(a.target, b.target, where)
        same(a.iter, b.iter, where)
        same(a.ifs, b.ifs, where)


def python_accepts(source: str) -> bool:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            compile(source, "<snippet>", "exec")
        except (SyntaxError, ValueError):
            return False
    return True


# ------------------------------------------------------------------------- the snippets

VALID = [
    # arithmetic, precedence, associativity
    "x = 1 + 2 * 3 - 4 / 5 // 6 % 7\n",
    "x = -2 ** 2\n", "x = 2 ** -1\n", "x = 2 ** 3 ** 2\n", "x = -a ** -b ** c\n",
    "x = (1 + 2) * 3\n", "x = a | b ^ c & d << e >> f + g\n", "x = a @ b\n",
    "x = ~a + -b - +c\n", "x = - - - a\n", "x = a * -b\n", "x = a ** -b * c\n",
    "x = 1 - 2 - 3\n", "x = a / b / c\n", "x = 2.*pi*FREQ\n",
    # numbers
    "x = (1., .5, 1.E-5, 24674.E0, 2e10, -0.9996E-6, 0x1F, 0o17, 0b101, 1_000, 1j, 2.5J)\n",
    "x = (0, 00, 0.0, 0e0, 1.e5, 0777.5, 09.5, 1_000.000_1, 0X_FF)\n",
    # strings
    "x = 'a' \"b\" '''c''' \"\"\"d\"\"\"\n", "x = 'a\\nb\\t\\x41\\u00e9\\N{DEGREE SIGN}\\101'\n",
    "x = r'\\d+' + R'\\n'\n", "x = b'abc' b'\\x00'\n", "x = u'abc'\n", "x = rb'\\x' + Br'y'\n",
    "x = f'{a}' 'b'\n", "x = 'it''s'\n", "x = ('a'\n     'b')\n", "x = '\\q'\n",
    "x = '''line1\nline2'''\n", "x = 'a\\\nb'\n", "x = \"\"\"\n  A*sin(B*INST)\n\"\"\"\n",
    # comparisons and booleans
    "x = a < b <= c == d != e > f >= g\n", "x = a in b not in c is d is not e\n",
    "x = a and b and c or d or e and f\n", "x = not a and not b or not not c\n",
    "x = not a == b\n", "x = a or b if c else d\n", "x = a if b else c if d else e\n",
    "x = a if (b if c else d) else e\n", "x = (a < b) < c\n", "x = (a and b) and c\n",
    "x = a if b else lambda: c\n", "x = lambda: a if b else c\n",
    "x = a < -b\n", "x = not -a\n",
    # calls, attributes, subscripts, slices
    "DEBUT(CODE=_F(NOM='X', NIV_PUB_WEB='INTERNET'), DEBUG=_F(SDVERI='OUI'))\n",
    "f(1, 2, *a, k=3, **kw)\n", "f(a=1, *b)\n", "f(*a, *b, **c, **d)\n", "f(x for x in y)\n",
    "f((x for x in y), 1)\n", "f(a,)\n", "f()\n", "a.b.c(d).e[f](g)\n", "x[1]\n",
    "x[1:2]\n", "x[:]\n", "x[::2]\n", "x[1:2:3]\n", "x[a, b]\n", "x[a,]\n", "x[1:2, ::3]\n",
    "x[:, 0]\n", "x[i][j]\n", "x = L[0] + L[-1]\n", "x = d['k'].attr\n", "f(x := 3)\n",
    # displays and comprehensions
    "x = ()\n", "x = (1,)\n", "x = (1, 2,)\n", "x = [1, 2, 3,]\n", "x = []\n", "x = {}\n",
    "x = {1, 2}\n", "x = {'a': 1, **b, 'c': 2,}\n", "x = [*a, *b]\n", "x = {*a}\n",
    "x = [i * 2 for i in range(10) if i % 2 if i > 3]\n",
    "x = [(i, j) for i in a for j in b if i != j]\n", "x = {k: v for k, v in d.items()}\n",
    "x = {i for i in s}\n", "x = (i for i in s)\n", "x = [i for i, in pairs]\n",
    "x = [y for y in (1, 2) if not y]\n", "x = [l for l in (lambda: 1, 2)]\n",
    # statements
    "x = y = z = 0\n", "a, b = b, a\n", "a, *b = c\n", "*a, b = c\n", "[a, b] = c\n",
    "(a, b), c = d\n", "x.y = 1\n", "x[0] = 1\n", "x += 1\n", "x.a -= 2\n", "x[0] **= 2\n",
    "x //= 2; y >>= 1; z |= 3\n", "x: int = 3\n", "x: int\n", "(x): int = 1\n",
    "del a, b[0], c.d\n", "del (a, b)\n", "del [a, b]\n", "pass\n", "assert x, 'msg'\n",
    "assert x > 0\n", "import os\n", "import os.path as p, sys\n",
    "from math import *\n", "from math import (pi,\n    sqrt, cos,)\n",
    "from . import x\n", "from ..a.b import c as d\n", "from ... import x\n",
    "global a, b\n", "x = 1; y = 2;\n", "x = 1 ;y = 2\n",
    "raise\n", "raise E\n", "raise E('x') from err\n",
    # compound statements
    "if a:\n    x = 1\nelif b:\n    x = 2\nelif c:\n    x = 3\nelse:\n    x = 4\n",
    "if a: x = 1\nelse: x = 2\n", "if x:\n    pass\n", "if (n := 10) > 5:\n    pass\n",
    "for i in range(3):\n    if i:\n        continue\n    break\nelse:\n    pass\n",
    "for i, (a, b) in enumerate(z):\n    pass\n", "for x in *a, *b:\n    pass\n",
    "while x > 0:\n    x -= 1\nelse:\n    y = 0\n",
    "try:\n    a\nexcept E as e:\n    b\nexcept (F, G):\n    c\nexcept:\n    d\n"
    "else:\n    e\nfinally:\n    f\n",
    "try:\n    a\nfinally:\n    b\n",
    "with open(f) as g, h:\n    pass\n", "with a as (b, c):\n    pass\n",
    "def f():\n    return\n", "def f(a, b=1, *c, d, e=2, **f):\n    return a\n",
    "def f(a, /, b, *, c):\n    pass\n", "def f(a: int, *b: str, **c: float) -> None:\n"
    "    pass\n", "def f(*, a=1):\n    pass\n", "def f(a=1, /, b=2):\n    pass\n",
    "def f(**kw,):\n    pass\n", "def f(a,):\n    pass\n",
    "@dec\n@dec2(x)\ndef f():\n    pass\n", "@a.b[c]\nclass A(B, metaclass=M):\n    x = 1\n",
    "class A:\n    def m(self):\n        return self\n", "class A():\n    pass\n",
    "def g():\n    x = yield\n    y = yield 1\n    yield from z\n    return (yield)\n",
    "def g():\n    global x\n    y = 1\n    def h():\n        nonlocal y\n", "f = lambda: 0\n",
    "f = lambda a, b=2, *c, d, **e: a\n", "f = lambda *, a: a\n",
    "async def f():\n    await x\n    async for i in y:\n        pass\n"
    "    async with z as w:\n        pass\n    return [i async for i in y]\n",
    "async def f():\n    x = await a ** 2\n    y = -await b\n",
    "def f():\n    for x in y:\n        try:\n            pass\n        finally:\n"
    "            continue\n",
    # layout: comments, blank lines, continuations, tabs, form feed
    "# comment\n\n   # indented comment\nx = 1  # trailing\n\n\n",
    "x = (1 +  # comment inside\n     2)\n", "x = 1 + \\\n    2\n",
    "if x:\n\ty = 1\n\tz = 2\n", "if x:\n    y = [\n1,\n  2]\n    z = 3\n",
    "if x:\n    pass\n    # comment at other indentation\n  # another\n    y = 1\n",
    "def f():\n    '''doc'''\n", "x = 1", "", "\n\n", "# only a comment",
    "if a:\n    if b:\n        pass\n", "if a:\n    if b:\n        pass\nx = 1\n",
    "\x0cx = 1\n", "x = [\n]\n", "x = 1\n\\\n\n",
]

INVALID = [
    "x = (1,\n", "f(a b)\n", "x = \n", "x = [1, 2)\n", "s = 'abc\n", "s = '''abc\n",
    "f(a=1, a=2)\n", "if x = 1:\n    pass\n", "if x:\npass\n", "  x = 1\n",
    "x = 1\n  y = 2\n", "else:\n    pass\n", "x = $\n", "def f(a=1, b):\n    pass\n",
    "return 1\n", "break\n", "continue\n", "yield x\n", "await x\n", "x = a if b\n",
    "x = a == not b\n", "x = a + not b\n", "x = - not a\n", "x = 1 +\n", "1 = x\n",
    "f() = 1\n", "x + 1 = 2\n", "(a, 1) = x\n", "a, *b, *c = d\n", "*a = b\n", "*a\n",
    "del f()\n", "del *a\n", "x() += 1\n", "(a, b) += 1\n", "a, b: int = 1\n",
    "f(x for x in y, 1)\n", "f(a=1, 2)\n", "f(**a, 1)\n", "f(**a, *b)\n",
    "def f(a, a):\n    pass\n", "def f(*):\n    pass\n", "def f(*, **k):\n    pass\n",
    "def f(**k, a):\n    pass\n", "def f(*a, *b):\n    pass\n", "def f(/, a):\n    pass\n",
    "def f(a, *, b, /):\n    pass\n", "lambda a, a: 1\n", "x = 0777\n", "x = 09\n",
    "x = 10L\n", "x = ur'a'\n", "x = `y`\n", "if a <> b:\n    pass\n", "print 'x'\n",
    "exec 'code'\n", "x = 0o8\n", "x = 0b2\n", "x = '\\x4'\n", "x = b'\u00e9'\n",
    "x = 'a' b'b'\n", "x = '\\N{NO SUCH NAME}'\n", "x = (*a)\n", "x = [1,,2]\n", "x = {**}\n",
    "for x in :\n    pass\n", "import\n", "from x import\n", "x = a if b if c else d else e\n",
    "x = [a for a in b if c if]\n", "x.1 = 2\n", "def = 1\n", "class = 3\n", "None = 1\n",
    "x = True = 1\n", "f(True=1)\n", "nonlocal x\n", "def f():\n    class A:\n"
    "        return 1\n", "for x in y:\n    def f():\n        break\n",
    "if x:\n        a = 1\n    b = 2\n", "if x:\n\ty = 1\n        z = 2\n",
    "try:\n    pass\n", "try:\n    pass\nexcept:\n    pass\nexcept E:\n    pass\n",
    "x = (1 2)\n", "x = 1 2\n", "x = a.\n", "x = ]\n", "x = )\n", "x = 1\n)\n",
    "x = {1: 2, 3}\n", "@dec\nx = 1\n", "def f()\n    pass\n", "class A\n    pass\n",
    "x = '''a''' '''\n", "x = 1 if 2 else\n", "x = lambda: yield\n", "f(a for a in b,)\n",
    "async def f():\n    await -x\n", "x = \u00a0 1\n", "x = \u2018a\u2019\n", "x = 1\x00\n",
    "x = [i for i in range(3)] = 1\n", "x = [l for l in lambda: 1, 2]\n", "(yield) = 1\n",
    "x = 3 = y\n", "x = a := 1\n",
]


@pytest.mark.parametrize("source", VALID)
def test_valid_python_parses_to_the_same_tree(source):
    assert python_accepts(source), f"the oracle rejects {source!r}; fix the snippet"
    module = parse(source, "<snippet>")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # e.g. an invalid escape kept as written
        expected = pyast.parse(source).body
    same(expected, module.body, "module")


@pytest.mark.parametrize("source", INVALID)
def test_invalid_python_is_a_located_diagnostic(source):
    assert not python_accepts(source), f"the oracle accepts {source!r}; fix the snippet"
    with pytest.raises(DeckError) as caught:
        parse(source, "<snippet>")
    for diagnostic in caught.value.diagnostics:
        assert diagnostic.span is not None and diagnostic.span.line >= 1
        assert diagnostic.span.col >= 1
        assert diagnostic.code.startswith("E-")
        assert diagnostic.code != "E-SYNTAX-INTERNAL", diagnostic.message
