"""Are two problems the same up to a renaming of their objects?

    facts A, facts B, object labels --isomorphism--> equivalent | different | undecided

The fact graph of a problem is a labelled hypergraph: objects are nodes
carrying a label (type and pinned name words), facts are hyperedges
carrying their section and shape, with the objects in slot order.  Two
problems are equivalent when a bijection of objects that keeps labels maps
the fact set of one exactly onto the other's.

Search is individualisation-refinement, as in practical graph isomorphism
tools: colour refinement (1-dimensional Weisfeiler-Leman over hyperedges),
run on both graphs with one shared colour table, splits objects by how they
sit in facts; a colour class whose sizes differ between the graphs refutes
the branch; otherwise the smallest non-singleton class is split by pinning
its first object (by name) in A to each candidate in B in turn (explicit
stack, no recursion).  A leaf, where every class is a singleton, fixes the
bijection, which is then checked fact by fact, so a yes is always a proof.
Every choice follows sorted order, so the answer (and the mapping found) is
deterministic.  ``budget`` bounds the refinements (a problem of n interchangeable objects
needs n); past it the answer is ``undecided``.
"""
from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from typing import Hashable, Mapping, Optional

from .facts import ProblemFacts

EQUIVALENT, DIFFERENT, UNDECIDED = "equivalent", "different", "undecided"
DEFAULT_BUDGET = 2_000


@dataclass(frozen=True)
class Verdict:
    verdict: str  # EQUIVALENT, DIFFERENT or UNDECIDED
    mapping: tuple[tuple[str, str], ...] = ()  # A -> B, sorted, when equivalent
    refinements: int = 0  # the work spent (for benchmarks)

    @property
    def equivalent(self) -> bool:
        return self.verdict == EQUIVALENT


class _Graph:
    """One side, with objects and fact shapes interned to small ints."""

    def __init__(self, facts: ProblemFacts, labels: Mapping[str, Hashable],
                 label_ids: Mapping[Hashable, int], shape_ids: Mapping[tuple, int]):
        self.objects = sorted(n for n, _ in facts.objects)
        index = {n: i for i, n in enumerate(self.objects)}
        self.initial = [label_ids[labels[n]] for n in self.objects]
        self.incidence: list[list[tuple[int, int, tuple[int, ...]]]] = [[] for _ in self.objects]
        for fact in facts.facts:
            members = tuple(index[o] for o in fact.objects)
            sid = shape_ids[(fact.section, fact.shape)]
            for pos, i in enumerate(members):
                self.incidence[i].append((sid, pos, members))
        self.facts = facts.facts

    def signatures(self, colour: list[int]) -> list[tuple]:
        return [(colour[i], tuple(sorted((sid, pos, tuple(colour[m] for m in members))
                                         for sid, pos, members in self.incidence[i])))
                for i in range(len(self.objects))]


def isomorphism(a: ProblemFacts, b: ProblemFacts, labels_a: Mapping[str, Hashable],
                labels_b: Mapping[str, Hashable], budget: int = DEFAULT_BUDGET) -> Verdict:
    """Whether some label-preserving bijection of objects maps ``a``'s facts
    onto ``b``'s (see the module docstring)."""
    if (len(a.objects) != len(b.objects) or len(a.facts) != len(b.facts)
            or Counter(labels_a.values()) != Counter(labels_b.values())
            or Counter((f.section, f.shape) for f in a.facts)
            != Counter((f.section, f.shape) for f in b.facts)):
        return Verdict(DIFFERENT)
    label_ids = _intern(set(labels_a.values()) | set(labels_b.values()))
    shape_ids = _intern({(f.section, f.shape) for f in a.facts})
    ga, gb = _Graph(a, labels_a, label_ids, shape_ids), _Graph(b, labels_b, label_ids, shape_ids)
    stack = [(ga.initial, gb.initial)]
    spent = 0
    while stack:
        if spent >= budget:
            return Verdict(UNDECIDED, refinements=spent)
        spent += 1
        refined = _refine(ga, gb, *stack.pop())
        if refined is None:
            continue
        col_a, col_b, count = refined
        if count == len(ga.objects):
            mapping = _leaf(ga, gb, col_a, col_b)
            if mapping is not None:
                return Verdict(EQUIVALENT, tuple(sorted(mapping.items())), spent)
            continue
        sizes = Counter(col_a)
        target = min((size, c) for c, size in sizes.items() if size > 1)[1]
        first = col_a.index(target)  # objects are sorted by name
        fresh = count  # refined colours are 0 .. count-1
        branch_a = col_a.copy()
        branch_a[first] = fresh
        for j in reversed([j for j, c in enumerate(col_b) if c == target]):
            branch_b = col_b.copy()
            branch_b[j] = fresh
            stack.append((branch_a, branch_b))
    return Verdict(DIFFERENT, refinements=spent)


def _intern(keys: set) -> dict:
    """Small ints for hashable keys, numbered in a deterministic order."""
    return {k: i for i, k in enumerate(sorted(keys, key=repr))}


def _refine(ga: _Graph, gb: _Graph, col_a: list[int],
            col_b: list[int]) -> Optional[tuple[list[int], list[int], int]]:
    """Refine both colourings to a common stable one, or ``None`` when a
    colour class differs in size between the two graphs (no bijection)."""
    count = len(set(col_a) | set(col_b))
    while True:
        sig_a, sig_b = ga.signatures(col_a), gb.signatures(col_b)
        if Counter(sig_a) != Counter(sig_b):
            return None
        table = {s: i for i, s in enumerate(sorted(set(sig_a)))}
        col_a, col_b = [table[s] for s in sig_a], [table[s] for s in sig_b]
        if len(table) == count:
            return col_a, col_b, count
        count = len(table)


def _leaf(ga: _Graph, gb: _Graph, col_a: list[int], col_b: list[int]) -> Optional[dict[str, str]]:
    """The bijection a discrete colouring fixes, if it maps facts onto facts."""
    by_colour = {c: gb.objects[j] for j, c in enumerate(col_b)}
    mapping = {ga.objects[i]: by_colour[c] for i, c in enumerate(col_a)}
    if {f.renamed(mapping) for f in ga.facts} == gb.facts:
        return mapping
    return None
