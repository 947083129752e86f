"""PDDL text -> located s-expressions (stage 1 of the front end).

``read_sexps`` returns the top-level items of a file.  A list is an
``SList`` (a tuple that remembers where its ``(`` stood); a symbol is a lark
``Token`` (a ``str`` that remembers its line and column).  Lark's LALR
parser runs with an inline transformer, so no parse tree is built.
"""
from __future__ import annotations

from functools import lru_cache
from importlib import resources
from typing import Union

from ..errors import PddlError, SourceLocation


class SList(tuple):
    """A parenthesised list with the position of its opening parenthesis."""

    line: int
    col: int

    def __new__(cls, items, line: int, col: int):
        self = super().__new__(cls, items)
        self.line = line
        self.col = col
        return self


SExp = Union[SList, str]


@lru_cache(maxsize=1)
def _parser():
    import lark

    class _Build(lark.Transformer):
        def list(self, children):
            lpar = children[0]
            return SList(children[1:-1], lpar.line, lpar.column)

    grammar = resources.files(__package__).joinpath("sexp.lark").read_text()
    return lark.Lark(grammar, parser="lalr", lexer="basic", transformer=_Build())


def read_sexps(text: str, filename: str) -> list[SExp]:
    """Split ``text`` into its top-level s-expressions, or raise a located
    PddlError for an unbalanced parenthesis."""
    import lark

    try:
        return list(_parser().parse(text).children)
    except lark.exceptions.UnexpectedInput as exc:
        raise _bracket_error(text, filename, exc) from None


def _bracket_error(text: str, filename: str, exc) -> PddlError:
    """Name the parenthesis that has no partner: an unclosed ``(`` found by a
    scan that skips comments, else the stray ``)`` where lark stopped."""
    opened: list[tuple[int, int]] = []
    line, col = 1, 0
    in_comment = False
    for ch in text:
        col += 1
        if ch == "\n":
            line, col, in_comment = line + 1, 0, False
        elif in_comment:
            continue
        elif ch == ";":
            in_comment = True
        elif ch == "(":
            opened.append((line, col))
        elif ch == ")":
            if not opened:
                return PddlError("unbalanced parentheses: this ')' closes nothing",
                                 SourceLocation(filename, line, col))
            opened.pop()
    if opened:
        l, c = opened[-1]
        return PddlError("unbalanced parentheses: this '(' is never closed",
                         SourceLocation(filename, l, c))
    where = SourceLocation(filename, getattr(exc, "line", 0) or 0, getattr(exc, "column", 0) or 0)
    return PddlError(f"unexpected input: {exc.__class__.__name__}", where)
