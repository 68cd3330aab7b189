"""The AST builder: Lark calls one method per grammar rule while it reduces.

Passed to Lark as ``transformer=``, so no concrete tree is ever built: each method gets
the already-built children (our nodes, or Lark tokens for terminals named in the
grammar) and returns our node. Spans come from the first and last child. The checks
that Python makes at compile time and that a grammar cannot express well (assignment
targets, argument and parameter order, repeated keywords, literals) are made here, at
the node, so the message points at the right place.

One builder serves every parse; ``reset`` gives it the file name and text of the next
one (the parser module serialises parses with a lock).
"""

from __future__ import annotations

from lark import Token

from ressort.base.diagnostics import Span
from ressort.syntax import ast
from ressort.syntax.literals import LiteralError, number_value, string_part
from ressort.syntax.problems import SyntaxProblem

# Binding strength of operators, loosest first (Python's precedence table).
_TERNARY, _OR, _AND, _NOT, _COMPARE = 0, 1, 2, 3, 4
_UNARY, _POWER, _AWAIT = 11, 12, 13
_INFIX: dict[str, tuple[int, str, str]] = {  # token type → (rank, operator, kind)
    "IF": (_TERNARY, "if", "ternary"), "ELSE": (_TERNARY, "else", "ternary"),
    "OR": (_OR, "or", "bool"), "AND": (_AND, "and", "bool"),
    "LESSTHAN": (_COMPARE, "<", "compare"), "MORETHAN": (_COMPARE, ">", "compare"),
    "EQEQUAL": (_COMPARE, "==", "compare"), "NOTEQUAL": (_COMPARE, "!=", "compare"),
    "LESSEQUAL": (_COMPARE, "<=", "compare"), "MOREEQUAL": (_COMPARE, ">=", "compare"),
    "IN": (_COMPARE, "in", "compare"), "IS": (_COMPARE, "is", "compare"),
    "VBAR": (5, "|", "binary"), "CIRCUMFLEX": (6, "^", "binary"),
    "AMPERSAND": (7, "&", "binary"), "LSHIFT": (8, "<<", "binary"),
    "RSHIFT": (8, ">>", "binary"), "PLUS": (9, "+", "binary"), "MINUS": (9, "-", "binary"),
    "STAR": (10, "*", "binary"), "SLASH": (10, "/", "binary"),
    "DSLASH": (10, "//", "binary"), "PERCENT": (10, "%", "binary"),
    "AT": (10, "@", "binary"), "POW": (_POWER, "**", "binary"),
}
_ARITHMETIC = frozenset(("PLUS", "MINUS", "STAR", "SLASH", "DSLASH", "PERCENT", "AT",
                         "VBAR", "CIRCUMFLEX", "AMPERSAND", "LSHIFT", "RSHIFT", "POW"))
_SIGNS = frozenset(("PLUS", "MINUS", "TILDE"))
_RADIX = frozenset("xXoObB")

_TARGET_WORDS = {
    ast.Call: "a function call", ast.Constant: "a literal", ast.FString: "an f-string",
    ast.Compare: "a comparison", ast.BoolOp: "an 'and'/'or' expression",
    ast.BinOp: "an expression", ast.UnaryOp: "an expression", ast.IfExp: "a conditional "
    "expression", ast.Lambda: "a lambda", ast.Dict: "a dict literal", ast.Set: "a set "
    "literal", ast.ListComp: "a list comprehension", ast.SetComp: "a set comprehension",
    ast.DictComp: "a dict comprehension", ast.GeneratorExp: "a generator expression",
    ast.NamedExpr: "a named expression", ast.Yield: "a yield expression",
    ast.Await: "an await expression", ast.Slice: "a slice",
}

# Markers passed between rules; never leave this module.
_ITEMS, _COMP = "items", "comp"


class AstBuilder:
    """Lark callbacks that build ``ressort.syntax.ast`` nodes; see the module docstring."""

    def __init__(self) -> None:
        self.reset("<deck>", "")

    def reset(self, filename: str, text: str) -> None:
        self.file = filename
        self.text = text
        self.functions: list[ast.FunctionDef | ast.Lambda] = []
        # id(node) → (open, close) tokens for expressions written in parentheses: their
        # own span excludes the parentheses, the span of an enclosing node includes them
        # (Python's convention).
        self.parenthesized: dict[int, tuple[Token, Token]] = {}
        self.suspensions: list[ast.Yield | ast.Await] = []

    # ------------------------------------------------------------------- spans

    def _span(self, first, last) -> Span:
        parenthesized = self.parenthesized
        if parenthesized:
            if not isinstance(first, Token) and id(first) in parenthesized:
                first = parenthesized[id(first)][0]
            if not isinstance(last, Token) and id(last) in parenthesized:
                last = parenthesized[id(last)][1]
        if isinstance(first, Token):
            line, col = first.line, first.column
        else:
            line, col = first.span.line, first.span.col
        if isinstance(last, Token):
            return Span(self.file, line, col, last.end_line, last.end_column)
        end = last.span
        return Span(self.file, line, col, end.end_line, end.end_col)

    def _token_span(self, token: Token) -> Span:
        return Span(self.file, token.line, token.column, token.end_line, token.end_column)

    def _problem(self, message: str, where, hint: str | None = None,
                 code: str = "E-SYNTAX") -> SyntaxProblem:
        span = where if isinstance(where, Span) else self._span(where, where)
        return SyntaxProblem(code, message, span, hint)

    # ------------------------------------------------------------------- shared shapes

    def _statements(self, c) -> list:
        """One flat statement list: a simple line (``a = 1; b = 2``) arrives as a list of
        its statements, a compound statement as one node. The module body and an
        indented suite are both made of such children. Bound to those rules by name
        below (an alias, not a call: Lark calls the rule methods once per reduction)."""
        body = []
        for item in c:
            if type(item) is list:
                body.extend(item)
            else:
                body.append(item)
        return body

    def _comma_list(self, c) -> list:
        """The items of a left-recursive ``x | x_list COMMA x`` rule (call arguments,
        display items, dict items): ``c`` is either the first item, or the list built
        so far, the comma token and the next item. Bound to those rules by name below."""
        if len(c) == 1:
            return c
        items = c[0]
        items.append(c[2])
        return items

    # ------------------------------------------------------------------- entry points

    module = _statements

    def expression(self, c):
        return c[0]

    # ------------------------------------------------------------------- simple statements

    def simple_line(self, c):
        return c

    suite = _statements

    def expr_stmt(self, c):
        value = c[0]
        if type(value) is ast.Starred:
            raise self._problem("a starred expression cannot stand alone here", value,
                                hint="write it inside a tuple or list, e.g. '*a, b'")
        return ast.ExprStmt(value=value, span=value.span)

    def assign(self, c):
        value = c[-1]
        targets = c[:-1]
        for target in targets:
            self._check_target(target, "assign to")
        if type(value) is ast.Starred:
            raise self._problem("a starred expression cannot stand alone here", value)
        return ast.Assign(targets=targets, value=value, span=self._span(c[0], value))

    def aug_assign(self, c):
        target, op, value = c
        if type(target) not in (ast.Name, ast.Attribute, ast.Subscript):
            raise self._problem(f"'{op}' cannot update {self._describe(target)}", target,
                                hint="augmented assignment needs a name, an attribute or "
                                     "an item as its target")
        return ast.AugAssign(target=target, op=str(op)[:-1], value=value,
                             span=self._span(target, value))

    def ann_assign(self, c):
        target, annotation, value = c
        if type(target) not in (ast.Name, ast.Attribute, ast.Subscript):
            what = "a tuple" if type(target) is ast.Tuple else self._describe(target)
            raise self._problem(f"cannot annotate {what}", target,
                                hint="only a single name, attribute or item can be annotated")
        return ast.AnnAssign(target=target, annotation=annotation, value=value,
                             span=self._span(target, value if value is not None else annotation))

    def del_stmt(self, c):
        keyword, target = c
        targets = target.elts if type(target) is ast.Tuple and not target.parenthesized \
            else [target]
        for item in targets:
            self._check_target(item, "delete", deleting=True)
        return ast.Delete(targets=targets, span=self._span(keyword, target))

    def pass_stmt(self, c):
        return ast.Pass(span=self._token_span(c[0]))

    def break_stmt(self, c):
        return ast.Break(span=self._token_span(c[0]))

    def continue_stmt(self, c):
        return ast.Continue(span=self._token_span(c[0]))

    def return_stmt(self, c):
        keyword, value = c
        return ast.Return(value=value, span=self._span(keyword, value if value else keyword))

    def raise_stmt(self, c):
        keyword, exc, cause = c
        last = cause or exc or keyword
        return ast.Raise(exc=exc, cause=cause, span=self._span(keyword, last))

    def global_stmt(self, c):
        return ast.Global(names=[str(n) for n in c[1:]], span=self._span(c[0], c[-1]))

    def nonlocal_stmt(self, c):
        return ast.Global(names=[str(n) for n in c[1:]], nonlocal_=True,
                          span=self._span(c[0], c[-1]))

    def assert_stmt(self, c):
        keyword, test, msg = c
        return ast.Assert(test=test, msg=msg, span=self._span(keyword, msg or test))

    def import_stmt(self, c):
        return ast.Import(names=c[1:], span=self._span(c[0], c[-1]))

    def dotted_name(self, c):
        return ast.Alias(name=".".join(c), span=self._span(c[0], c[-1]))

    def dotted_as_name(self, c):
        alias, asname = c
        if asname is not None:
            alias.asname = str(asname)
            alias.span = self._span(alias, asname)
        return alias

    def import_source(self, c):
        level = 0
        module = ""
        for item in c:
            if isinstance(item, Token):
                level += len(item)
            else:
                module = item.name
        return level, module

    def import_from(self, c):
        keyword, (level, module), _, names = c
        last = names[-1]
        if isinstance(last, Token):
            names = names[:-1]
        return ast.ImportFrom(module=module, names=names, level=level,
                              span=self._span(keyword, last))

    def import_all(self, c):
        return [ast.Alias(name="*", span=self._token_span(c[0]))]

    def import_names(self, c):
        if isinstance(c[0], Token):  # parenthesised: keep the ')' for the span's end
            return c[1:-1] + [c[-1]]
        return c

    def import_as_name(self, c):
        name, asname = c
        return ast.Alias(name=str(name), asname=str(asname) if asname is not None else None,
                         span=self._span(name, asname or name))

    # ------------------------------------------------------------------- compound statements

    def if_stmt(self, c):
        keyword, test, body = c[0], c[1], c[2]
        orelse = c[-1] or []
        for clause in reversed(c[3:-1]):
            clause.orelse = orelse
            if orelse:
                clause.span = self._span(clause, orelse[-1])
            orelse = [clause]
        last = orelse[-1] if orelse else body[-1]
        return ast.If(test=test, body=body, orelse=orelse, span=self._span(keyword, last))

    def elif_clause(self, c):
        keyword, test, body = c
        return ast.If(test=test, body=body, span=self._span(keyword, body[-1]))

    def else_clause(self, c):
        return c[0]

    def finally_clause(self, c):
        return c[0]

    def while_stmt(self, c):
        keyword, test, body, orelse = c
        orelse = orelse or []
        last = orelse[-1] if orelse else body[-1]
        return ast.While(test=test, body=body, orelse=orelse, span=self._span(keyword, last))

    def for_stmt(self, c):
        keyword, target, iterable, body, orelse = c
        self._check_target(target, "assign to")
        orelse = orelse or []
        last = orelse[-1] if orelse else body[-1]
        return ast.For(target=target, iter=iterable, body=body, orelse=orelse,
                       span=self._span(keyword, last))

    def try_stmt(self, c):
        keyword, body = c[0], c[1]
        handlers = c[2:-2]
        orelse, final = c[-2] or [], c[-1] or []
        for handler in handlers[:-1]:
            if handler.type is None:
                raise self._problem("a bare 'except:' must be the last except clause", handler)
        last = (final or orelse or handlers[-1:] or body)[-1]
        return ast.Try(body=body, handlers=handlers, orelse=orelse, finalbody=final,
                       span=self._span(keyword, last))

    def try_finally(self, c):
        keyword, body, final = c
        return ast.Try(body=body, finalbody=final, span=self._span(keyword, final[-1]))

    def except_bare(self, c):
        keyword, body = c
        return ast.ExceptHandler(body=body, span=self._span(keyword, body[-1]))

    def except_type(self, c):
        keyword, kind, body = c
        return ast.ExceptHandler(type=kind, body=body, span=self._span(keyword, body[-1]))

    def except_as(self, c):
        keyword, kind, name, body = c
        return ast.ExceptHandler(type=kind, name=str(name), body=body,
                                 span=self._span(keyword, body[-1]))

    def with_stmt(self, c):
        keyword, items, body = c[0], c[1:-1], c[-1]
        return ast.With(items=items, body=body, span=self._span(keyword, body[-1]))

    def with_item(self, c):
        context, target = c
        if target is not None:
            self._check_target(target, "assign to")
        return ast.WithItem(context=context, target=target,
                            span=self._span(context, target or context))

    def funcdef(self, c):
        keyword, name, params, returns, body = c
        if params is None:
            params = ast.Parameters(params=[], span=self._empty_after(name))
        node = ast.FunctionDef(name=str(name), params=params, body=body, returns=returns,
                               span=self._span(keyword, body[-1]))
        self.functions.append(node)
        return node

    def classdef(self, c):
        keyword, name, body = c[0], c[1], c[-1]
        arguments = c[3] if len(c) == 6 else None
        bases, keywords = self._arguments(arguments) if arguments is not None else ([], [])
        return ast.ClassDef(name=str(name), bases=bases, keywords=keywords, body=body,
                            span=self._span(keyword, body[-1]))

    def decorated(self, c):
        node = c[-1]
        node.decorators = [expr for _, expr in c[:-1]]
        return node  # as in Python, the span starts at 'def' / 'class', not at the '@'


    def decorator(self, c):
        return c[0], c[1]

    def async_stmt(self, c):
        keyword, node = c
        node.is_async = True
        node.span = self._span(keyword, node)
        return node

    # ------------------------------------------------------------------- parameters

    def parameters(self, c):
        return self._parameters(c, "function definition")

    def lambda_parameters(self, c):
        return self._parameters(c, "lambda")

    def param(self, c):
        name, annotation, default = c
        return ast.Param(name=str(name), default=default, annotation=annotation,
                         span=self._span(name, annotation or name))

    def lparam(self, c):
        name, default = c
        return ast.Param(name=str(name), default=default, span=self._token_span(name))

    def star_param(self, c):
        star, name, annotation = c
        if name is None:
            return ("*", star)
        return ast.Param(name=str(name), annotation=annotation, kind="varargs",
                         span=self._span(name, annotation or name))

    def lstar_param(self, c):
        return self.star_param([c[0], c[1], None])

    def dstar_param(self, c):
        star, name, annotation = c
        return ast.Param(name=str(name), annotation=annotation, kind="varkw",
                         span=self._span(name, annotation or name))

    def ldstar_param(self, c):
        return self.dstar_param([c[0], c[1], None])

    def slash_param(self, c):
        return ("/", c[0])

    def _parameters(self, items, where: str) -> ast.Parameters:
        params: list[ast.Param] = []
        star = slash = defaults = False
        bare_star = None
        names: set[str] = set()
        for index, item in enumerate(items):
            if type(item) is tuple:
                mark, token = item
                if mark == "/":
                    if slash:
                        raise self._problem("'/' may appear only once", token)
                    if star:
                        raise self._problem("'/' must come before '*'", token)
                    if not params:
                        raise self._problem("at least one parameter must come before '/'",
                                            token)
                    for param in params:
                        param.kind = "posonly"
                    slash = True
                else:
                    if star:
                        raise self._problem("'*' may appear only once", token)
                    star = True
                    bare_star = token
                continue
            if item.name in names:
                raise self._problem(f"duplicate parameter '{item.name}' in {where}", item)
            names.add(item.name)
            if item.kind == "varkw":
                if index != len(items) - 1:
                    raise self._problem("no parameter may follow a '**' parameter", items[index + 1]
                                        if type(items[index + 1]) is not tuple
                                        else items[index + 1][1])
            elif item.kind == "varargs":
                if star:
                    raise self._problem("'*' may appear only once", item)
                star = True
            elif star:
                item.kind = "kwonly"
                bare_star = None
            elif item.default is not None:
                defaults = True
            elif defaults:
                raise self._problem(f"parameter '{item.name}' without a default follows a "
                                    "parameter with a default", item,
                                    hint="give it a default, or move it before the "
                                         "parameters that have one")
            params.append(item)
        if bare_star is not None:
            raise self._problem("a bare '*' must be followed by named parameters", bare_star)
        first, last = items[0], items[-1]
        first = first[1] if type(first) is tuple else first
        last = last[1] if type(last) is tuple else last
        return ast.Parameters(params=params, span=self._span(first, last))

    def _empty_after(self, token: Token) -> Span:
        return Span(self.file, token.end_line, token.end_column, token.end_line,
                    token.end_column)

    # ------------------------------------------------------------------- expressions

    def bare_tuple(self, c):
        return ast.Tuple(elts=c[0::2], parenthesized=False, span=self._span(c[0], c[-1]))

    def star_expr(self, c):
        star, value = c
        return ast.Starred(value=value, span=self._span(star, value))

    def yield_expr(self, c):
        keyword, value = c
        node = ast.Yield(value=value, span=self._span(keyword, value or keyword))
        self.suspensions.append(node)
        return node

    def yield_from(self, c):
        keyword, value = c
        node = ast.Yield(value=value, is_from=True, span=self._span(keyword, value))
        self.suspensions.append(node)
        return node

    def walrus(self, c):
        name, value = c
        target = ast.Name(id=str(name), span=self._token_span(name))
        return ast.NamedExpr(target=target, value=value, span=self._span(name, value))

    def ifexp(self, c):
        body, test, orelse = c
        return ast.IfExp(test=test, body=body, orelse=orelse, span=self._span(body, orelse))

    def lambdef(self, c):
        keyword, params, body = c
        if params is None:
            params = ast.Parameters(params=[], span=self._empty_after(keyword))
        node = ast.Lambda(params=params, body=body, span=self._span(keyword, body))
        self.functions.append(node)
        return node

    def test(self, c):
        return self._operators(c)

    def disj(self, c):
        return self._operators(c)

    def arith(self, c):
        return self._operators(c)

    def _operators(self, c):
        """Build the tree of a flat operator list (see the grammar's 'test' rule)."""
        n = len(c)
        if n == 3 and c[1].type in _ARITHMETIC:  # the common 'a + b'
            left, op, right = c
            if not isinstance(left, Token):
                return ast.BinOp(op=str(op), left=left, right=right,
                                 span=self._span(left, right))
        elif n == 2 and c[0].type in _SIGNS:  # the common '-1.5'
            op, operand = c
            return ast.UnaryOp(op=str(op), operand=operand, span=self._span(op, operand))
        operands: list = []
        ops: list[tuple] = []  # (precedence, operator, token, kind)
        expect_operand = True
        i = 0
        while i < n:
            item = c[i]
            i += 1
            if not isinstance(item, Token):
                operands.append(item)
                expect_operand = False
                continue
            kind = item.type
            if expect_operand:
                self._push_prefix(item, ops, c[i - 2] if i >= 2 else None)
                continue
            if kind == "NOT":
                i += 1  # 'not' 'in'
                entry = (_COMPARE, "not in", item, "compare")
            else:
                rank, op, how = _INFIX[kind]
                entry = (rank, op, item, how)
            rank, op = entry[0], entry[1]
            if rank == _TERNARY:
                while ops and ops[-1][0] > _TERNARY:
                    self._reduce(operands, ops)
                if op == "if" and ops and ops[-1][1] == "if":
                    raise self._problem("a conditional expression inside the condition of "
                                        "another must be in parentheses", item)
                if op == "else" and (not ops or ops[-1][1] != "if"):
                    raise self._problem("'else' without a matching 'if' in this expression",
                                        item)
            elif rank == _POWER:  # right-associative
                while ops and ops[-1][0] > rank:
                    self._reduce(operands, ops)
            elif rank <= _COMPARE:  # and/or/comparisons chain at their own level
                while ops and ops[-1][0] > rank:
                    self._reduce(operands, ops)
            else:
                while ops and ops[-1][0] >= rank:
                    self._reduce(operands, ops)
            ops.append(entry)
            expect_operand = True
        while ops:
            self._reduce(operands, ops)
        return operands[0]

    def _push_prefix(self, token: Token, ops: list, before) -> None:
        """A prefix operator (not, +, -, ~, await), or the 'not' of 'is not'."""
        last = ops[-1] if ops else None
        if token.type == "NOT":
            if last is not None and last[2] is before and last[1] == "is":
                ops[-1] = (_COMPARE, "is not", last[2], "compare")
                return
            if last is not None and last[3] not in ("bool", "ternary") and last[1] != "not":
                raise self._problem(f"'not' cannot follow '{last[1]}' without parentheses",
                                    token, hint=f"write {last[1]} (not ...)")
            ops.append((_NOT, "not", token, "prefix"))
            return
        if last is not None and last[1] == "await" and last[3] == "prefix":
            raise self._problem(f"'{token}' cannot follow 'await'", token,
                                hint="'await' applies to a name, a call, an item or an "
                                     "attribute")
        if token.type == "AWAIT":
            ops.append((_AWAIT, "await", token, "prefix"))
        else:
            ops.append((_UNARY, str(token), token, "prefix"))

    def _reduce(self, operands: list, ops: list) -> None:
        rank, op, token, kind = ops.pop()
        if kind == "prefix":
            operand = operands.pop()
            span = self._span(token, operand)
            if op == "await":
                node = ast.Await(value=operand, span=span)
                self.suspensions.append(node)
            else:
                node = ast.UnaryOp(op=op, operand=operand, span=span)
            operands.append(node)
        elif kind == "ternary":
            if op == "if":
                raise self._problem("expected 'else' after the condition of this 'if'", token,
                                    hint="a conditional expression reads 'a if condition "
                                         "else b'")
            ops.pop()  # its 'if'
            orelse = operands.pop()
            test = operands.pop()
            body = operands.pop()
            operands.append(ast.IfExp(test=test, body=body, orelse=orelse,
                                      span=self._span(body, orelse)))
        elif kind == "binary":
            right = operands.pop()
            left = operands.pop()
            operands.append(ast.BinOp(op=op, left=left, right=right,
                                      span=self._span(left, right)))
        else:  # a chain of comparisons, or of one boolean operator
            chain = [op]
            while ops and ops[-1][0] == rank:
                chain.append(ops.pop()[1])
            chain.reverse()
            cut = len(operands) - len(chain) - 1
            values = operands[cut:]
            del operands[cut:]
            span = self._span(values[0], values[-1])
            if kind == "compare":
                node = ast.Compare(left=values[0], ops=chain, comparators=values[1:],
                                   span=span)
            else:
                node = ast.BoolOp(op=op, values=values, span=span)
            operands.append(node)

    def call(self, c):
        func, open_, arguments, close = c
        args, keywords = self._arguments(arguments) if arguments is not None else ([], [])
        if len(args) == 1 and type(arguments[0]) is tuple:  # f(x for x in y)
            args[0].span = self._span(open_, close)  # as in Python
        return ast.Call(func=func, args=args, keywords=keywords, span=self._span(func, close))

    def subscript(self, c):
        value, _, index, close = c
        return ast.Subscript(value=value, index=index, span=self._span(value, close))

    def attribute(self, c):
        value, name = c
        return ast.Attribute(value=value, attr=str(name), span=self._span(value, name))

    def subscripts(self, c):
        if len(c) == 1:
            return c[0]
        return ast.Tuple(elts=c[0::2], parenthesized=False, span=self._span(c[0], c[-1]))

    def slice2(self, c):
        lower, colon, upper = c
        return ast.Slice(lower=lower, upper=upper,
                         span=self._span(lower or colon, upper or colon))

    def slice3(self, c):
        lower, colon, upper, colon2, step = c
        return ast.Slice(lower=lower, upper=upper, step=step,
                         span=self._span(lower or colon, step or colon2))

    # ------------------------------------------------------------------- call arguments

    arguments = _comma_list

    def arguments_comma(self, c):
        items = c[0]
        if len(items) == 1 and type(items[0]) is tuple:
            raise self._problem("a generator expression followed by a comma must be in "
                                "parentheses", items[0][1])
        return items

    def _arguments(self, c):
        """Split call arguments into positional ones and keywords; check their order."""
        args: list[ast.Expr] = []
        keywords: list[ast.Keyword] = []
        names: set[str] = set()
        keyword_seen = unpack_seen = False
        for item in c:
            kind = type(item)
            if kind is ast.Keyword:
                if item.name is None:
                    unpack_seen = True
                else:
                    if item.name in names:
                        raise self._problem(f"keyword argument repeated: {item.name}",
                                            item.name_span,
                                            hint="each keyword may be given only once in a "
                                                 "call")
                    names.add(item.name)
                    keyword_seen = True
                keywords.append(item)
            elif kind is ast.Starred:
                if unpack_seen:
                    raise self._problem("'*' unpacking cannot follow '**' unpacking", item)
                args.append(item)
            elif kind is tuple:
                node = item[1]
                if len(c) > 1:
                    raise self._problem("a generator expression must be in parentheses "
                                        "when it is not the only argument", node)
                args.append(node)
            else:
                if unpack_seen:
                    raise self._problem("a positional argument cannot follow '**' unpacking",
                                        item)
                if keyword_seen:
                    raise self._problem("a positional argument cannot follow keyword "
                                        "arguments", item,
                                        hint="put positional arguments first, or give this "
                                             "one a keyword")
                args.append(item)
        return args, keywords

    def positional_arg(self, c):
        return c[0]

    def genexp_arg(self, c):
        elt, generators = c
        return ("genexp", ast.GeneratorExp(elt=elt, generators=generators,
                                           span=self._span(elt, generators[-1])))

    def keyword_arg(self, c):
        name, _, value = c
        name_span = self._token_span(name)
        return ast.Keyword(name=str(name), value=value, name_span=name_span,
                           span=self._span(name, value))

    def star_arg(self, c):
        star, value = c
        return ast.Starred(value=value, span=self._span(star, value))

    def dstar_arg(self, c):
        star, value = c
        return ast.Keyword(name=None, value=value, span=self._span(star, value))

    # ------------------------------------------------------------------- displays

    def paren(self, c):
        open_, body, close = c
        if body is None:
            return ast.Tuple(elts=[], span=self._span(open_, close))
        if type(body) is not tuple:  # a yield expression
            self.parenthesized[id(body)] = (open_, close)
            return body
        if body[0] is _COMP:
            return ast.GeneratorExp(elt=body[1], generators=body[2],
                                    span=self._span(open_, close))
        _, elts, comma = body
        if comma:
            return ast.Tuple(elts=elts, span=self._span(open_, close))
        inner = elts[0]
        if type(inner) is ast.Starred:
            raise self._problem("a starred expression cannot stand alone in parentheses",
                                inner, hint="add a comma to make a tuple: (*a,)")
        self.parenthesized[id(inner)] = (open_, close)
        return inner

    def yield_body(self, c):
        return c[0]

    def list_display(self, c):
        open_, body, close = c
        span = self._span(open_, close)
        if body is None:
            return ast.List(elts=[], span=span)
        if body[0] is _COMP:
            return ast.ListComp(elt=body[1], generators=body[2], span=span)
        return ast.List(elts=body[1], span=span)

    def brace_display(self, c):
        open_, body, close = c
        span = self._span(open_, close)
        if body is None:
            return ast.Dict(items=[], span=span)
        kind = body[0]
        if kind == "dict":
            return ast.Dict(items=body[1], span=span)
        if kind == "dictcomp":
            return ast.DictComp(key=body[1], value=body[2], generators=body[3], span=span)
        if kind is _COMP:
            return ast.SetComp(elt=body[1], generators=body[2], span=span)
        return ast.Set(elts=body[1], span=span)

    items = _comma_list

    def items_body(self, c):
        elts = c[0]
        return (_ITEMS, elts, len(elts) > 1)

    def items_body_comma(self, c):
        return (_ITEMS, c[0], True)

    dict_items = _comma_list

    def comp_body(self, c):
        return (_COMP, c[0], c[1])

    def dict_body(self, c):
        return ("dict", c[0])

    def dictcomp_body(self, c):
        return ("dictcomp", c[0], c[1], c[2])

    def kv_item(self, c):
        key, value = c
        return ast.DictItem(key=key, value=value, span=self._span(key, value))

    def dstar_item(self, c):
        star, value = c
        return ast.DictItem(key=None, value=value, span=self._span(star, value))

    def comprehension(self, c):
        generators: list[ast.Comprehension] = []
        for item in c:
            if type(item) is ast.Comprehension:
                generators.append(item)
            else:
                current = generators[-1]
                current.ifs.append(item)
                current.span = self._span(current, item)
        return generators

    def comp_for(self, c):
        is_async, keyword, target, iterable = c
        self._check_target(target, "assign to")
        return ast.Comprehension(target=target, iter=iterable, is_async=is_async is not None,
                                 span=self._span(is_async or keyword, iterable))

    def comp_if(self, c):
        return c[0]

    # ------------------------------------------------------------------- atoms

    def name(self, c):
        token = c[0]
        return ast.Name(id=str(token), span=Span(self.file, token.line, token.column,
                                                 token.end_line, token.end_column))

    def number(self, c):
        token = c[0]
        text = str(token)
        # Fast path for the plain decimal floats that fill long VALE lists; everything
        # else (ints, prefixes, underscores, suffixes, Python 2 forms) goes the full way.
        if ("." in text or "e" in text or "E" in text) and text[-1] not in "jJlL" \
                and text[1:2] not in _RADIX and "_" not in text:
            value = float(text)
        else:
            try:
                value = number_value(text)
            except LiteralError as error:
                raise self._problem(error.message, token, error.hint, error.code) from None
        return ast.Constant(value=value, text=text, span=Span(
            self.file, token.line, token.column, token.end_line, token.end_column))

    def string(self, c):
        token = c[0]
        try:
            part = string_part(token)
        except LiteralError as error:
            raise self._problem(error.message, token, error.hint, error.code) from None
        span = Span(self.file, token.line, token.column, token.end_line, token.end_column)
        if part.is_fstring:
            return ast.FString(text=str(token), span=span)
        return ast.Constant(value=part.value, text=str(token), span=span)

    def strings(self, c):
        parts = []
        for token in c:
            try:
                parts.append(string_part(token))
            except LiteralError as error:
                raise self._problem(error.message, token, error.hint, error.code) from None
        first, last = c[0], c[-1]
        span = self._span(first, last)
        text = str(first) if len(c) == 1 else self.text[first.start_pos:last.end_pos]
        kinds = {part.is_bytes for part in parts}
        if len(kinds) > 1:
            raise self._problem("bytes and str literals cannot be joined", span,
                                hint="make them all b'...' or all plain strings")
        if any(part.is_fstring for part in parts):
            return ast.FString(text=text, span=span)
        if len(parts) == 1:
            value = parts[0].value
        else:
            value = (b"" if parts[0].is_bytes else "").join(part.value for part in parts)
        return ast.Constant(value=value, text=text, span=span)

    def ellipsis(self, c):
        return ast.Constant(value=Ellipsis, text="...", span=self._token_span(c[0]))

    def const_none(self, c):
        return ast.Constant(value=None, text="None", span=self._token_span(c[0]))

    def const_true(self, c):
        return ast.Constant(value=True, text="True", span=self._token_span(c[0]))

    def const_false(self, c):
        return ast.Constant(value=False, text="False", span=self._token_span(c[0]))

    # ------------------------------------------------------------------- target checks

    def _check_target(self, node, verb: str, deleting: bool = False, nested: bool = False):
        kind = type(node)
        if kind is ast.Name or kind is ast.Attribute or kind is ast.Subscript:
            return
        if kind is ast.Tuple or kind is ast.List:
            starred = 0
            for elt in node.elts:
                if type(elt) is ast.Starred:
                    if deleting:
                        raise self._problem("cannot delete a starred expression", elt)
                    starred += 1
                    if starred > 1:
                        raise self._problem("only one starred target is allowed in an "
                                            "assignment", elt)
                    self._check_target(elt.value, verb, deleting, nested=True)
                else:
                    self._check_target(elt, verb, deleting, nested=True)
            return
        if kind is ast.Starred:
            raise self._problem("a starred assignment target must be in a list or tuple",
                                node, hint="add a comma: '*a, = ...'")
        hint = "to name a result, write NAME = COMMAND(...)" if kind is ast.Call else None
        raise self._problem(f"cannot {verb} {self._describe(node)}", node, hint=hint)

    @staticmethod
    def _describe(node) -> str:
        if type(node) is ast.Constant:
            value = node.value
            if value is None or value is True or value is False or value is Ellipsis:
                return node.text
        return _TARGET_WORDS.get(type(node), "this expression")
