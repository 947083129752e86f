"""What the structural parser knows at a point in a file: the file name for
locations, the declared names in scope, and which constructs are allowed
there.  A ``Scope`` is immutable; entering a quantifier or a durative action
makes a new one.

Every table maps the lower-cased name (PDDL names are case-insensitive) to
the declaration, whose spelling is what the IR keeps.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Mapping, NoReturn

from .. import ir
from ..errors import PddlError, SourceLocation
from .sexp import SExp, SList

NAME_RE = re.compile(r"[A-Za-z][A-Za-z0-9_\-]*\Z")
NUMBER_RE = re.compile(r"-?[0-9]+(\.[0-9]+)?\Z")

def _empty() -> Mapping:
    return MappingProxyType({})


@dataclass(frozen=True)
class Scope:
    file: str
    types: Mapping[str, str] = field(default_factory=_empty)
    predicates: Mapping[str, ir.PredicateDecl] = field(default_factory=_empty)
    functions: Mapping[str, ir.FunctionDecl] = field(default_factory=_empty)
    objects: Mapping[str, str] = field(default_factory=_empty)  # constants, and a problem's objects
    variables: Mapping[str, str] = field(default_factory=_empty)
    durative: bool = False  # "at start", "over all", "?duration" allowed
    modal: bool = False  # PDDL3 trajectory constraints allowed
    preferences: bool = False

    def where(self, node: SExp) -> SourceLocation:
        return location(self.file, node)

    def fail(self, node: SExp, message: str) -> NoReturn:
        raise PddlError(message, self.where(node))

    def with_variables(self, names: Mapping[str, str]) -> "Scope":
        merged = dict(self.variables)
        merged.update(names)
        return replace(self, variables=MappingProxyType(merged))


def location(file: str, node: SExp) -> SourceLocation:
    if isinstance(node, SList):
        return SourceLocation(file, node.line, node.col)
    return SourceLocation(file, getattr(node, "line", 0) or 0, getattr(node, "column", 0) or 0)


def describe(node: SExp) -> str:
    """How a found item is named in an "expected X, found Y" message."""
    if isinstance(node, SList):
        if not node:
            return "'()'"
        head = node[0]
        return f"a list starting with '{head}'" if isinstance(head, str) else "a nested list"
    return f"'{node}'"


def lookup(table: Mapping, node: SExp, kind: str, scope: Scope):
    """Resolve a name against ``table`` or fail naming what is declared."""
    if not isinstance(node, str):
        scope.fail(node, f"expected a {kind} name, found {describe(node)}")
    found = table.get(node.lower())
    if found is None:
        known = ", ".join(sorted(_spelling(v) for v in table.values())) or "none"
        scope.fail(node, f"undeclared {kind} '{node}' (declared: {_clip(known)})")
    return found


def _spelling(value) -> str:
    return value if isinstance(value, str) else value.name


def _clip(text: str, limit: int = 120) -> str:
    return text if len(text) <= limit else text[: limit - 3] + "..."


def check_name(node: SExp, kind: str, scope: Scope) -> str:
    if not isinstance(node, str) or not NAME_RE.match(node):
        scope.fail(node, f"expected a {kind} name (a letter, then letters, digits, '-' or '_'), "
                         f"found {describe(node)}")
    return str(node)


def check_variable(node: SExp, scope: Scope) -> str:
    if not isinstance(node, str) or not node.startswith("?") or not NAME_RE.match(node[1:]):
        scope.fail(node, f"expected a variable such as '?x', found {describe(node)}")
    return str(node)


@dataclass
class NameTable:
    """Collects declarations of one namespace, refusing duplicates."""

    kind: str
    scope: Scope
    entries: dict = field(default_factory=dict)

    first: dict = field(default_factory=dict)

    def add(self, node: SExp, name: str, value) -> None:
        key = name.lower()
        if key in self.entries:
            where = self.first.get(key)
            at = f" (first declared at {where.line}:{where.col})" if where else ""
            self.scope.fail(node, f"duplicate {self.kind} '{name}'{at}")
        self.entries[key] = value
        self.first[key] = self.scope.where(node)

    def frozen(self) -> Mapping:
        return MappingProxyType(dict(self.entries))


def expect_list(node: SExp, what: str, scope: Scope, min_len: int = 0) -> SList:
    if not isinstance(node, SList):
        scope.fail(node, f"expected {what}, found {describe(node)}")
    if len(node) < min_len:
        scope.fail(node, f"expected {what}, found {describe(node)} with too few items")
    return node


def expect_arity(node: SList, count: int, what: str, scope: Scope) -> None:
    """``node`` is ``(head arg...)`` and must have ``count`` arguments."""
    if len(node) - 1 != count:
        noun = "argument" if count == 1 else "arguments"
        scope.fail(node, f"{what} takes {count} {noun}, found {len(node) - 1}")


def is_keyword(node: SExp, *words: str) -> bool:
    return isinstance(node, str) and node.lower() in words
