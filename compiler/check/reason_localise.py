"""Shrink an inconsistent module to a minimal inconsistent set of individuals.

The module's schema (class and property axioms) and the TBox stay in every
check; the search runs over the individual groups of ``reason_modules.partition``
(one per subject), asking HermiT about subsets.  OWL is monotonic, so a
subset found inconsistent stays inconsistent in any superset.

1. Suspects first.  The rules of ``reason_explain`` flag nodes that look
   contradictory (two disjoint types, two values of a functional property,
   ...).  If HermiT finds the flagged groups inconsistent, the search goes
   on inside them only: a handful of small, fast checks.
2. Otherwise, or after that, ``_Search.shrink`` halves the candidates,
   sorted by IRI (so a tree and its parts stay together), and drops them
   one at a time once at most four are left:

       shrink(B, C) = C                          if |C| = 1
                    = shrink(B, C1)              if B + C1 is inconsistent
                    = shrink(B, C2)              if B + C2 is inconsistent
                    = shrink(B + D2, C1) + D2    where D2 = shrink(B + C1, C2)

   (the last line is QuickXplain's, for a conflict split by the halving).
   The result is subset-minimal: dropping any group makes it consistent.

Before a blind search (and after a guided one that ends on one group the
rules cannot explain) one check asks whether the schema alone contradicts
the TBox; if so the same search runs over the schema's subjects instead.

Every check starts a JVM, so the checks are counted; at ``max_calls`` the
search stops and reports the smallest set it has seen inconsistent.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

from .reason_explain import Axioms, explain, suspects
from .reason_modules import Partition, subject_groups

#: (triples) -> whether TBox + triples is consistent; one HermiT run.
Check = Callable[[list], bool]


@dataclass(frozen=True)
class Conflict:
    groups: tuple[str, ...]  # individuals inconsistent together (with the schema)
    triples: tuple[tuple, ...]  # their triples (the schema's left out)
    calls: int  # HermiT runs the search made
    complete: bool  # False: the call budget ran out, ``groups`` is not minimal
    schema_only: bool = False  # the module's schema contradicts the TBox by itself


#: Up to this many candidates, ``drop_each`` instead of halving.
_SMALL = 4


class _OutOfCalls(Exception):
    pass


class _Search:
    def __init__(self, check: Check, part: Partition, max_calls: int, with_schema: bool = True):
        self._check, self._part, self._max = check, part, max_calls
        self._with_schema = with_schema
        self.calls = 0
        self.best: tuple[str, ...] | None = None

    def consistent(self, keys: Sequence[str]) -> bool:
        if self.calls >= self._max:
            raise _OutOfCalls
        self.calls += 1
        triples = self._part.triples(keys) if self._with_schema else \
            [t for key in keys for t in self._part.groups[key]]
        if self._check(triples):
            return True
        if self.best is None or len(keys) < len(self.best):
            self.best = tuple(keys)
        return False

    def shrink(self, base: list, cands: list) -> list:
        """A minimal part of ``cands`` that contradicts ``base`` (consistent)."""
        if len(cands) <= 1:
            return cands
        if len(cands) <= _SMALL:
            return self.drop_each(base, cands)
        half = len(cands) // 2
        first, second = cands[:half], cands[half:]
        if not self.consistent(base + first):
            return self.shrink(base, first)
        if not self.consistent(base + second):
            return self.shrink(base, second)
        d2 = self.shrink(base + first, second)
        return self.shrink(base + d2, first) + d2

    def drop_each(self, base: list, cands: list) -> list:
        """Drop each group in turn, keeping it out when the rest still
        contradict: one check per group, cheaper than halving when most of
        a small set is needed (as a flagged set usually is)."""
        kept = list(cands)
        for key in list(cands):
            rest = [k for k in kept if k != key]
            if rest and not self.consistent(base + rest):  # base alone is consistent
                kept = rest
        return kept


def localise(check: Check, part: Partition, axioms: Axioms, *, max_calls: int = 25,
             guided: bool = True) -> Conflict:
    """A minimal inconsistent set of ``part``'s groups; the whole module is
    known to be inconsistent (the caller's HermiT run said so).  Without
    ``guided`` the suspects are not tried (for measuring the plain search)."""
    search = _Search(check, part, max_calls)
    every = list(part.groups)
    try:
        flagged = _flagged(part, axioms) if guided else []
        if flagged and len(flagged) < len(every) and not search.consistent(flagged):
            found = search.shrink([], flagged)
            if len(found) <= 1 and not _explained(found, part, axioms) and not search.consistent([]):
                return _schema_conflict(check, part, search.calls, max_calls)
        elif not search.consistent([]):  # one check first spares a blind search
            return _schema_conflict(check, part, search.calls, max_calls)
        else:
            found = search.shrink([], every)
        return _conflict(part, found, search.calls, True)
    except _OutOfCalls:
        return _conflict(part, search.best or every, search.calls, False)


def _conflict(part: Partition, keys, calls: int, complete: bool, schema_only: bool = False) -> Conflict:
    keys = sorted(keys)
    return Conflict(tuple(keys), tuple(t for key in keys for t in part.groups[key]),
                    calls, complete, schema_only)


def _flagged(part: Partition, axioms: Axioms) -> list[str]:
    individual_triples = [t for group in part.groups.values() for t in group]
    keys = {str(node) for nodes in suspects(individual_triples, axioms) for node in nodes}
    return [key for key in part.groups if key in keys]


def _explained(found: list, part: Partition, axioms: Axioms) -> bool:
    """Whether the rules see why the one group ``found`` is contradictory
    (else the schema may be to blame, which one more check tells)."""
    return bool(found) and explain(found, part.groups[found[0]], axioms) is not None


def _schema_conflict(check: Check, part: Partition, used: int, max_calls: int) -> Conflict:
    """The schema alone contradicts the TBox: search its subjects instead."""
    groups = subject_groups(part.schema)
    schema = Partition((), {str(k): tuple(v) for k, v in sorted(groups.items(), key=lambda i: str(i[0]))})
    search = _Search(check, schema, max(1, max_calls - used), with_schema=False)
    try:
        found = search.shrink([], list(schema.groups))
        return _conflict(schema, found, used + search.calls, True, schema_only=True)
    except _OutOfCalls:
        return _conflict(schema, search.best or list(schema.groups), used + search.calls, False,
                         schema_only=True)
