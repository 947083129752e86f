"""A model's reply -> a problem IR checked against its domain, or the reasons why not.

    reply --extract--> problem text --read_sexps--> s-expressions
          --lint (domain: names, arities, types, requirements)--> faults
          --detector counts per class--> faults
          --parse_problem (the parser has the last word)--> ir.Problem --writer--> text

Every refusal is a ``Reason`` (stages ``extract``, ``parse``, ``check``,
``detect``) whose message is one sentence a model can act on; nothing in a
reply raises.  A prompt-injection text is only text: it gets the reason its
PDDL, or the lack of it, deserves.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Optional

from . import ir
from .errors import PddlError
from .pddl.parser import parse_problem
from .pddl.sexp import SList, read_sexps
from .pddl.writer import write_problem
from .reasons import Reason
from .reply.detect import compare_counts
from .reply.extract import REPLY, extract
from .reply.lint import lint_problem

__all__ = ["ProblemCheck", "check_reply", "extract_pddl"]


def extract_pddl(reply: str | bytes) -> tuple[Optional[str], tuple[Reason, ...]]:
    """The text of the last complete ``(define (problem ...))`` in ``reply``.
    Without one: ``None`` and why.  With one: the text and notes on the
    choice (a ``several-problems`` note when the reply held more attempts)."""
    got = extract(reply)
    return got.text, got.reasons


@dataclass(frozen=True)
class ProblemCheck:
    """``text`` and ``problem`` are set once the problem parsed (``text`` is
    the writer's canonical form); ``reasons`` are the faults, ``notes``
    what is worth knowing but blocks nothing."""

    text: Optional[str]
    problem: Optional[ir.Problem]
    reasons: tuple[Reason, ...]
    notes: tuple[Reason, ...] = ()

    @property
    def ok(self) -> bool:
        return self.problem is not None and not self.reasons

    def to_dict(self) -> dict:
        return {"ok": self.ok, "text": self.text,
                "reasons": [r.to_dict() for r in self.reasons],
                "notes": [r.to_dict() for r in self.notes]}


def check_reply(reply: str | bytes, domain: ir.Domain, *,
                detected: Optional[Mapping[str, int]] = None) -> ProblemCheck:
    """Check ``reply`` against ``domain`` and, with ``detected`` (a domain
    type name -> how many objects of it the detector saw), against the
    scene.  Faults of the domain check and of the detector are reported
    together, so one re-prompt can fix them all."""
    got = extract(reply)
    if got.text is None:
        return ProblemCheck(None, None, got.reasons)
    notes = got.reasons
    padded = got.padded()  # positions in reasons are the reply's own
    try:
        items = read_sexps(padded, REPLY)
    except PddlError as exc:
        return ProblemCheck(None, None, (_parse_reason(exc),), notes)
    top = items[0] if items and isinstance(items[0], SList) else SList((), got.line, got.col)
    faults, objects = lint_problem(top, domain)
    seen: tuple[Reason, ...] = ()
    if detected is not None:
        seen, detect_notes = compare_counts(objects, domain, detected)
        notes += detect_notes
    if faults:
        return ProblemCheck(None, None, faults + seen, notes)
    try:
        problem = parse_problem(padded, REPLY, domain)
    except PddlError as exc:
        return ProblemCheck(None, None, (_parse_reason(exc),) + seen, notes)
    return ProblemCheck(write_problem(problem), problem, seen, notes)


def _parse_reason(exc: PddlError) -> Reason:
    loc = exc.location
    at = f" at line {loc.line}, column {loc.col}" if loc and loc.line else ""
    message = " ".join(exc.message.split())
    return Reason("parse", "syntax",
                  f"The problem is not valid PDDL{at}: {message}; fix it there.",
                  where=str(loc) if loc and loc.line else "",
                  details={"line": loc.line if loc else 0, "col": loc.col if loc else 0,
                           "parser": message})
