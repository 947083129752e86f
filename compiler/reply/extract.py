"""A model's reply -> the text of the one PDDL problem in it.

    reply (str | bytes) --decode--> text --scan parentheses--> candidates
                        --choose the last complete (define (problem ...)),
                          preferring those inside code fences--> text

A reply is untrusted: it may be chatter, code fences (```pddl, ```lisp,
```), several attempts, a domain instead of a problem, bytes that are not
UTF-8, or a megabyte of parentheses.  The scan is one linear pass over the
parentheses (comments skipped), with no recursion, so no reply can make it
slow or deep; a candidate nested deeper than ``MAX_NESTING`` is refused
here, which bounds the depth every later stage (parser, writer, UP) sees.
Nothing here raises on a reply: every refusal is a ``Reason``.
"""
from __future__ import annotations

import bisect
import re
import sys
from dataclasses import dataclass
from typing import Optional

from ..reasons import Reason

#: Deepest parenthesis nesting accepted in a problem.  A robot problem needs
#: fewer than ten levels; the bound keeps recursive stages far from Python's
#: recursion limit whatever the reply holds.
MAX_NESTING = 64

#: Longest reply scanned, and longest problem read out of it, in
#: characters.  A scene of a hundred objects needs some 10,000; the bounds
#: keep the parser's work (two passes of lark) to about a second.
MAX_REPLY_CHARS = 2_000_000
MAX_PROBLEM_CHARS = 200_000

#: Most attempts whose lines a note lists.
MAX_LISTED = 10

#: Where located reasons say a reply's positions are.
REPLY = "reply"

_WORD = re.compile(r"define", re.I)
_FENCE = re.compile(r"```")
_TOKEN = re.compile(r"[()]|;[^\n]*")
_DEFINE = re.compile(r"\(\s*define(?![^\s()])", re.I)
_KIND = re.compile(r"\(\s*define\s*\(\s*(problem|domain)(?![^\s()])", re.I)


@dataclass(frozen=True)
class Extracted:
    """The chosen problem text and where it starts in the reply (1-based),
    or ``text`` ``None`` and the reasons why there is none.  With a text,
    ``reasons`` are notes on the choice (several candidates), not faults."""

    text: Optional[str]
    line: int = 1
    col: int = 1
    reasons: tuple[Reason, ...] = ()

    def padded(self) -> str:
        """The text shifted to its place in the reply, so that a parser's
        line:col are the reply's own."""
        return "\n" * (self.line - 1) + " " * (self.col - 1) + (self.text or "")


@dataclass(frozen=True)
class _Candidate:
    start: int
    end: Optional[int]  # None: never closed
    kind: str  # "problem", "domain" or "other" (a define of neither)


def extract(reply: str | bytes) -> Extracted:
    text, reason = _decode(reply)
    if reason is None and len(text) > MAX_REPLY_CHARS:
        reason = Reason("extract", "too-large",
                        f"The reply is {len(text)} characters long, more than the "
                        f"{MAX_REPLY_CHARS} read; write only the problem file, which needs far less.",
                        details={"chars": len(text), "limit": MAX_REPLY_CHARS})
    if reason is not None:
        return Extracted(None, reasons=(reason,))
    candidates = _scan(text) if _WORD.search(text) else []
    problems = [c for c in candidates if c.kind == "problem"]
    complete = [c for c in problems if c.end is not None]
    if not complete:
        return Extracted(None, reasons=(_why_none(text, candidates, problems),))
    fenced = _fenced(text)
    inside = [c for c in complete if _within(fenced, c.start)]
    chosen = max(inside or complete, key=lambda c: c.end)
    lines = _Lines(text)
    line, col = lines.position(chosen.start)
    body = text[chosen.start:chosen.end]
    refusal = _refuse(body, lines, chosen.start)
    if refusal is not None:
        return Extracted(None, reasons=(refusal,))
    notes = ()
    if len(problems) > 1:
        notes = (_several(problems, lines, line, col, bool(inside)),)
    return Extracted(body, line, col, notes)


def _refuse(body: str, lines: "_Lines", start: int) -> Optional[Reason]:
    """Why the chosen problem is not read: too long, or nested too deep."""
    line, col = lines.position(start)
    if len(body) > MAX_PROBLEM_CHARS:
        return Reason("extract", "too-large",
                      f"The problem at line {line} is {len(body)} characters long, more than the "
                      f"{MAX_PROBLEM_CHARS} read; describe only the objects in the scene and the "
                      "facts the task needs.",
                      where=f"{REPLY}:{line}:{col}",
                      details={"chars": len(body), "limit": MAX_PROBLEM_CHARS})
    depth, deepest = _nesting(body)
    if depth > MAX_NESTING:
        dl, dc = lines.position(start + deepest)
        return Reason("parse", "too-deep",
                      f"The problem nests parentheses {depth} levels deep (at line {dl}, column "
                      f"{dc}), more than the {MAX_NESTING} accepted; a problem needs only a few "
                      "levels, e.g. (:goal (and (fact a b) (fact c d))).",
                      where=f"{REPLY}:{dl}:{dc}", details={"depth": depth, "limit": MAX_NESTING})
    return None


def _several(problems: list["_Candidate"], lines: "_Lines", line: int, col: int,
             fenced: bool) -> Reason:
    starts = [lines.position(c.start)[0] for c in problems[:MAX_LISTED]]
    more = f" and {len(problems) - MAX_LISTED} more" if len(problems) > MAX_LISTED else ""
    return Reason("extract", "several-problems",
                  f"The reply holds {len(problems)} (define (problem ...)) attempts (lines "
                  f"{', '.join(map(str, starts))}{more}); the one at line {line} was used (the "
                  f"last complete one{' in a code block' if fenced else ''}): write exactly one "
                  "problem.",
                  where=f"{REPLY}:{line}:{col}",
                  details={"count": len(problems), "lines": starts, "used_line": line})


def _decode(reply: str | bytes) -> tuple[str, Optional[Reason]]:
    if isinstance(reply, (bytes, bytearray, memoryview)):
        data = bytes(reply)
        try:
            text = data.decode("utf-8")
        except UnicodeDecodeError as exc:
            return "", _not_utf8(exc.start, data[exc.start:exc.start + 4])
    elif isinstance(reply, str):
        text = reply
        try:
            text.encode("utf-8")
        except UnicodeEncodeError as exc:  # lone surrogates from a lossy decoder
            return "", _not_utf8(exc.start, text[exc.start:exc.start + 1].encode("utf-8", "replace"))
    else:
        return "", Reason("extract", "no-pddl",
                          f"The reply is a {type(reply).__name__}, not text; write the problem "
                          "as PDDL text.", details={"type": type(reply).__name__})
    return text.lstrip("\ufeff"), None


def _not_utf8(offset: int, sample: bytes) -> Reason:
    return Reason("extract", "not-utf8",
                  f"The reply is not valid UTF-8 text (bad bytes {sample!r} at byte offset "
                  f"{offset}); write plain UTF-8 text with the PDDL problem.",
                  details={"offset": offset})


def _scan(text: str) -> list[_Candidate]:
    """Every ``(define ...)`` in ``text``: one pass over parentheses with a
    stack, so nested and unclosed attempts are all found in linear time."""
    stack: list[tuple[int, Optional[str]]] = []
    found: list[_Candidate] = []
    for m in _TOKEN.finditer(text):
        token = m.group()
        if token == "(":
            kind = None
            if _DEFINE.match(text, m.start()):
                named = _KIND.match(text, m.start())
                kind = named.group(1).lower() if named else "other"
            stack.append((m.start(), kind))
        elif token == ")" and stack:
            start, kind = stack.pop()
            if kind:
                found.append(_Candidate(start, m.end(), kind))
    found.extend(_Candidate(start, None, kind) for start, kind in stack if kind)
    return sorted(found, key=lambda c: c.start)


def _fenced(text: str) -> list[tuple[int, int]]:
    """The spans inside Markdown code fences (```), paired in order; an
    unclosed last fence runs to the end."""
    marks = [m.start() for m in _FENCE.finditer(text)]
    marks.append(len(text))
    return [(marks[i], marks[i + 1]) for i in range(0, len(marks) - 1, 2)]


def _within(spans: list[tuple[int, int]], offset: int) -> bool:
    i = bisect.bisect_right(spans, (offset, sys.maxsize)) - 1
    return i >= 0 and spans[i][0] <= offset < spans[i][1]


def _nesting(body: str) -> tuple[int, int]:
    """The deepest nesting of ``body`` and the offset where it is reached."""
    depth = deepest = at = 0
    for m in _TOKEN.finditer(body):
        if m.group() == "(":
            depth += 1
            if depth > deepest:
                deepest, at = depth, m.start()
        elif m.group() == ")":
            depth -= 1
    return deepest, at


def _why_none(text: str, candidates: list[_Candidate], problems: list[_Candidate]) -> Reason:
    if problems:  # only unclosed attempts
        line, col = _position(text, problems[-1].start)
        missing = _unclosed_count(text[problems[-1].start:])
        return Reason(
            "parse", "unclosed-problem",
            f"The (define (problem ...)) at line {line}, column {col} is never closed "
            f"({missing} ')' missing at the end); write the whole problem with balanced "
            "parentheses.",
            where=f"{REPLY}:{line}:{col}", details={"missing": missing})
    if any(c.kind == "domain" for c in candidates):
        return Reason(
            "extract", "domain-not-problem",
            "The reply holds a (define (domain ...)) but no (define (problem ...)); the domain "
            "is given: write only the problem file, with :objects, :init and :goal.",
            details={})
    if candidates:
        line, col = _position(text, candidates[-1].start)
        return Reason(
            "extract", "no-pddl",
            f"The (define ...) at line {line}, column {col} is not a problem; write "
            "(define (problem NAME) (:domain DOMAIN) (:objects ...) (:init ...) (:goal ...)).",
            where=f"{REPLY}:{line}:{col}", details={})
    return Reason(
        "extract", "no-pddl",
        "The reply holds no PDDL problem; write one, (define (problem NAME) (:domain DOMAIN) "
        "(:objects ...) (:init ...) (:goal ...)), in a ```pddl code block.",
        details={"chars": len(text)})


def _unclosed_count(text: str) -> int:
    depth = 0
    for m in _TOKEN.finditer(text):
        if m.group() == "(":
            depth += 1
        elif m.group() == ")":
            depth = max(0, depth - 1)
    return depth


def _position(text: str, offset: int) -> tuple[int, int]:
    """1-based (line, column) of ``offset``."""
    return _Lines(text).position(offset)


class _Lines:
    """Line starts of a text, for many offset -> (line, column) lookups in
    logarithmic time each."""

    def __init__(self, text: str):
        self.starts = [0] + [m.end() for m in re.finditer("\n", text)]

    def position(self, offset: int) -> tuple[int, int]:
        i = bisect.bisect_right(self.starts, offset) - 1
        return i + 1, offset - self.starts[i] + 1
