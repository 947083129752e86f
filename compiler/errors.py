"""One base exception, located subclasses, one formatter.

Every error a user can cause by bad input is an ``Owl2PddlError``; its
``str()`` is a single line that says where and what (and, where it helps,
what would be right).  The CLI prints that line and exits 2; nothing else
formats errors.

Locations come in two kinds:

* text (PDDL, Turtle): ``file:line:col``;
* graph (RDF has no lines): a breadcrumb of CURIEs from the domain down to
  the offending node, ``bw:stack > precondition > and[1] > atom(on)``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Sequence


@dataclass(frozen=True)
class SourceLocation:
    file: str
    line: int
    col: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}"


class Owl2PddlError(Exception):
    """Base of every error caused by input (not by a bug in owl2pddl)."""

    def __init__(self, message: str, where: Optional[str] = None):
        super().__init__(message)
        self.message = message
        self.where = where

    def __str__(self) -> str:
        return format_error(self.where, self.message)


def format_error(where: Optional[str], message: str) -> str:
    """The one formatter: ``WHERE: error: MESSAGE`` on one line."""
    text = " ".join(message.split())  # one line, whatever the message held
    return f"{where}: error: {text}" if where else f"error: {text}"


class PddlError(Owl2PddlError):
    """A PDDL input that is not well formed or not well typed."""

    def __init__(self, message: str, location: Optional[SourceLocation] = None):
        super().__init__(message, str(location) if location else None)
        self.location = location


class KBError(Owl2PddlError):
    """A knowledge base that cannot be read, or holds a broken structure.

    ``breadcrumb`` names the nodes from the domain (or problem) down to the
    offending one, as CURIEs or short labels."""

    def __init__(self, message: str, breadcrumb: Sequence[str] = (), file: Optional[str] = None):
        crumbs = " > ".join(breadcrumb)
        where = ": ".join(p for p in (file, crumbs) if p) or None
        super().__init__(message, where)
        self.breadcrumb = tuple(breadcrumb)
        self.file = file


class UnsupportedFeature(Owl2PddlError):
    """A construct that a target (e.g. Unified Planning) cannot represent."""

    def __init__(self, feature: str, target: str, where: Optional[str] = None):
        super().__init__(f"{target} cannot represent {feature}", where)
        self.feature = feature
        self.target = target


class CheckFailed(Owl2PddlError):
    """The consistency gate refused a KB: ``report`` holds the findings.
    Not bad input in the usual sense: the CLI exits 1 and prints them."""

    def __init__(self, report, where: Optional[str] = None):
        count = sum(1 for f in report.findings if f.severity == "error")
        super().__init__(f"the consistency gate found {count} error(s); "
                         "fix them, or compile with --no-check", where)
        self.report = report
