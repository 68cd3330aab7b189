"""The one exception the front end raises internally for a located syntax problem.

Lexing, the AST builder and the post-parse checks raise ``SyntaxProblem`` at the point
where they see the problem; ``parser.parse`` turns it into a Diagnostic. It is never
seen outside ``ressort.syntax``.
"""

from __future__ import annotations

from ressort.base.diagnostics import Diagnostic, Span


class SyntaxProblem(Exception):
    """A syntax error found while building the AST: code, message, span, hint, notes."""

    def __init__(self, code: str, message: str, span: Span, hint: str | None = None,
                 notes: tuple[str, ...] = ()):
        super().__init__(message)
        self.code = code
        self.message = message
        self.span = span
        self.hint = hint
        self.notes = notes

    def diagnostic(self) -> Diagnostic:
        return Diagnostic(self.code, self.message, self.span, hint=self.hint, notes=self.notes)
