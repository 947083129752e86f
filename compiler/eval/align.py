"""Which generated object is which ground-truth object.

    generated facts, ground-truth facts --align--> Alignment (generated -> truth)

Used by the aligned F1 (``docs/metrics.md``, "Name alignment") and by
F_plan_gt, which replays the generated plan on the ground truth.  An
object's *label* is its type and the pinned words of its name (colours,
where the ground truth names objects by colour, see :func:`pin_words`);
labels are what a renaming must respect, here and in the equivalence check.
"""
from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from typing import Iterable, Mapping

from .. import ir
from .assign import max_weight_assignment
from .facts import ProblemFacts, name_words

#: Words that make an object name carry meaning a renaming must keep.
COLOUR_WORDS = frozenset({
    "red", "green", "blue", "yellow", "orange", "purple", "violet", "pink", "black",
    "white", "grey", "gray", "brown", "cyan", "magenta", "teal", "gold", "silver",
})

#: Prefix of a generated object no ground-truth object matched; no PDDL
#: name starts with it, so it never meets a ground-truth name.
UNMATCHED = "~"

Label = tuple[str, tuple[str, ...]]


def pin_words(truth: ProblemFacts, domain: ir.Domain | None = None,
              vocabulary: Iterable[str] = COLOUR_WORDS) -> frozenset[str]:
    """The words that pin object names for this item: vocabulary words that
    occur in the ground truth's object names, less the domain's type names
    (an ``orange`` typed ``orange`` is a fruit, not a colour)."""
    words = frozenset().union(*(name_words(n) for n, _ in truth.objects)) if truth.objects else frozenset()
    types = {t.name.casefold() for t in domain.types} if domain is not None else set()
    return (words & frozenset(vocabulary)) - types


def labels(facts: ProblemFacts, pins: frozenset[str]) -> dict[str, Label]:
    """Each object's label: (type, the sorted pinned words of its name)."""
    return {n: (t, tuple(sorted(name_words(n) & pins))) for n, t in facts.objects}


@dataclass(frozen=True)
class Alignment:
    pairs: tuple[tuple[str, str], ...]  # (generated, ground truth), case-folded, sorted
    unmatched: tuple[str, ...]  # generated objects matched to nothing, sorted

    @property
    def mapping(self) -> dict[str, str]:
        """The renaming of the generated problem: matched objects take their
        ground-truth name, the others ``~name``."""
        out = dict(self.pairs)
        out.update((g, UNMATCHED + g) for g in self.unmatched)
        return out


def align(generated: ProblemFacts, truth: ProblemFacts, pins: frozenset[str]) -> Alignment:
    """A one-to-one matching of generated to ground-truth objects that
    maximises shared fact incidences (Hungarian algorithm).

    The weight of a pair (g, t) is ``4·shared + 2·[same label] + [same name]``,
    where ``shared`` counts, as a multiset intersection, the positions the
    two objects fill in facts of the same section and shape whose objects
    carry the same labels.  Shared incidences dominate; label and name only
    break ties, so identical problems align by identity.  A pair of weight 0
    is not a match."""
    gen_labels, truth_labels = labels(generated, pins), labels(truth, pins)
    gen_inc = _incidences(generated, gen_labels)
    truth_inc = _incidences(truth, truth_labels)
    gen_names = [n for n, _ in generated.objects]
    truth_names = [n for n, _ in truth.objects]
    weights = [[_weight(g, t, gen_inc[g], truth_inc[t], gen_labels[g], truth_labels[t])
                for t in truth_names] for g in gen_names]
    chosen = max_weight_assignment(weights)
    pairs, unmatched = [], []
    for row, col in enumerate(chosen):
        if col is not None and weights[row][col] > 0:
            pairs.append((gen_names[row], truth_names[col]))
        else:
            unmatched.append(gen_names[row])
    return Alignment(tuple(sorted(pairs)), tuple(sorted(unmatched)))


def _incidences(facts: ProblemFacts, object_labels: Mapping[str, Label]) -> dict[str, Counter]:
    out: dict[str, Counter] = {n: Counter() for n, _ in facts.objects}
    for fact in facts.facts:
        context = tuple(object_labels[o] for o in fact.objects)
        for pos, obj in enumerate(fact.objects):
            out[obj][(fact.section, fact.shape, pos, context)] += 1
    return out


def _weight(g: str, t: str, g_inc: Counter, t_inc: Counter, g_label: Label, t_label: Label) -> int:
    shared = sum((g_inc & t_inc).values())
    return 4 * shared + 2 * (g_label == t_label) + (g == t)
