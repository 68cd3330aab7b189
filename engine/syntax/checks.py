"""Checks that need to know where a statement sits: Python rejects at compile time a
``return`` outside a function, ``break``/``continue`` outside a loop, ``yield`` outside a
function, ``await`` outside an ``async def`` and ``nonlocal`` at module level. A deck
that contains one of them cannot have run, so the front end reports it with its place.

The walk visits statements only (expressions cannot contain statements), which keeps
it cheap on long decks; yields and awaits are collected by the builder and located
against the spans of the functions it built.
"""

from __future__ import annotations

from ressort.base.diagnostics import Span
from ressort.syntax import ast
from ressort.syntax.problems import SyntaxProblem


def check_module(body: list[ast.Stmt], functions: list, suspensions: list) -> None:
    """Raise SyntaxProblem for the first statement that is misplaced."""
    _walk(body, in_function=False, in_loop=False, at_module=True)
    if suspensions:
        _check_suspensions(functions, suspensions)


def _walk(body: list[ast.Stmt], in_function: bool, in_loop: bool, at_module: bool) -> None:
    for stmt in body:
        kind = type(stmt)
        if kind is ast.ExprStmt or kind is ast.Assign:
            continue
        if kind is ast.Return and not in_function:
            raise SyntaxProblem("E-SYNTAX", "'return' outside a function", stmt.span,
                                hint="'return' is only allowed inside a 'def'")
        if kind is ast.Break and not in_loop:
            raise SyntaxProblem("E-SYNTAX", "'break' outside a loop", stmt.span)
        if kind is ast.Continue and not in_loop:
            raise SyntaxProblem("E-SYNTAX", "'continue' outside a loop", stmt.span)
        if kind is ast.Global and stmt.nonlocal_ and at_module:
            raise SyntaxProblem("E-SYNTAX", "'nonlocal' is not allowed at module level",
                                stmt.span, hint="use 'global' at module level")
        if kind is ast.FunctionDef:
            _walk(stmt.body, in_function=True, in_loop=False, at_module=False)
        elif kind is ast.ClassDef:
            _walk(stmt.body, in_function=False, in_loop=False, at_module=False)
        elif kind is ast.For or kind is ast.While:
            _walk(stmt.body, in_function, True, at_module)
            _walk(stmt.orelse, in_function, in_loop, at_module)
        elif kind is ast.If:
            _walk(stmt.body, in_function, in_loop, at_module)
            _walk(stmt.orelse, in_function, in_loop, at_module)
        elif kind is ast.With:
            _walk(stmt.body, in_function, in_loop, at_module)
        elif kind is ast.Try:
            _walk(stmt.body, in_function, in_loop, at_module)
            for handler in stmt.handlers:
                _walk(handler.body, in_function, in_loop, at_module)
            _walk(stmt.orelse, in_function, in_loop, at_module)
            _walk(stmt.finalbody, in_function, in_loop, at_module)


def _contains(outer: Span, inner: Span) -> bool:
    return ((outer.line, outer.col) <= (inner.line, inner.col)
            and (inner.end_line, inner.end_col) <= (outer.end_line, outer.end_col))


def _check_suspensions(functions: list, suspensions: list) -> None:
    for node in suspensions:
        enclosing = [f for f in functions if _contains(f.span, node.span)]
        innermost = max(enclosing, key=lambda f: (f.span.line, f.span.col), default=None)
        if type(node) is ast.Yield:
            if innermost is None:
                raise SyntaxProblem("E-SYNTAX", "'yield' outside a function", node.span)
        elif innermost is None or type(innermost) is ast.Lambda or not innermost.is_async:
            raise SyntaxProblem("E-SYNTAX", "'await' outside an async function", node.span)
