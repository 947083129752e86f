"""The metrics, one pure function each; definitions in ``docs/metrics.md``.

The paper (PlanOwl, section "Metrics", Table 2) scores a generated problem
by F1 over its objects (O), initial facts (I) and goal facts (G), by F_syn
and by F_plan.  Beside them, stricter ones of ours: F_plan_gt (the plan
also solves the ground truth), equivalence up to renaming, and F1 after
aligning object names.  Every function takes parsed facts
(:class:`~owl2pddl.eval.facts.ProblemFacts`) or ``None`` for a prediction
that does not parse, which scores 0.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Sequence

from .. import ir
from ..reasons import Reason
from .align import Alignment, align, labels
from .facts import ProblemFacts
from .iso import DEFAULT_BUDGET, UNDECIDED, Verdict, isomorphism


@dataclass(frozen=True)
class F1Score:
    """Counts behind one F1: ``true`` = T_r, ``predicted`` = T_ta, ``truth`` = T_tr.
    ``parsed`` is false for a prediction that does not parse (scores 0)."""

    true: int
    predicted: int
    truth: int
    parsed: bool = True

    @property
    def precision(self) -> float:
        if not self.parsed:
            return 0.0
        if self.predicted == 0:
            return 1.0 if self.truth == 0 else 0.0
        return self.true / self.predicted

    @property
    def recall(self) -> float:
        if not self.parsed:
            return 0.0
        if self.truth == 0:
            return 1.0 if self.predicted == 0 else 0.0
        return self.true / self.truth

    @property
    def f1(self) -> float:
        p, r = self.precision, self.recall
        return 0.0 if p + r == 0 else 2 * p * r / (p + r)

    def to_dict(self) -> dict:
        return {"true": self.true, "predicted": self.predicted, "truth": self.truth,
                "parsed": self.parsed}


def f1_score(predicted: Optional[frozenset], truth: frozenset) -> F1Score:
    """Eq. (1) of the paper's Metrics section: F1 = 2pr/(p+r), p = T_r/T_ta,
    r = T_r/T_tr, with T_r the predicted items found in the ground truth,
    T_ta the items predicted and T_tr the ground-truth items.  Items are
    sets, so a duplicate counts once.  Both sets empty: p = r = 1 (nothing
    to find, nothing claimed); one empty: the other ratio's 0/0 is 0.
    ``predicted=None`` (no parse) scores 0."""
    if predicted is None:
        return F1Score(0, 0, len(truth), parsed=False)
    return F1Score(len(predicted & truth), len(predicted), len(truth))


def f1_objects(generated: Optional[ProblemFacts], truth: ProblemFacts) -> F1Score:
    """F1 over objects (O, paper Table 2): an object is found when the same
    name is declared with the same type."""
    return f1_score(None if generated is None else frozenset(generated.objects),
                    frozenset(truth.objects))


def f1_init(generated: Optional[ProblemFacts], truth: ProblemFacts) -> F1Score:
    """F1 over initial-state facts (I, paper Table 2), exact names."""
    return f1_score(None if generated is None else generated.section("init"), truth.section("init"))


def f1_goal(generated: Optional[ProblemFacts], truth: ProblemFacts) -> F1Score:
    """F1 over goal conjuncts (G, paper Table 2), exact names."""
    return f1_score(None if generated is None else generated.section("goal"), truth.section("goal"))


def f_syn(problem_parses: bool, domain_parses: bool) -> float:
    """F_syn = 0.5·F_syn(problem) + 0.5·F_syn(domain) (paper, Metrics, item 2):
    each term is 1 when that file is parsed (and, for the problem, checked
    against the domain) without error, else 0."""
    return 0.5 * bool(problem_parses) + 0.5 * bool(domain_parses)


def f_plan(plan_result) -> int:
    """F_plan (paper, Metrics, item 1): 1 when the planner found a plan for
    the generated problem and UP's validator confirms it is executable and
    reaches the generated goal (``plan.PlanResult.ok``), else 0."""
    return int(plan_result is not None and plan_result.ok)


def aligned_facts(generated: ProblemFacts, truth: ProblemFacts,
                  pins: frozenset[str]) -> tuple[ProblemFacts, Alignment]:
    """The generated facts renamed by the alignment (ours: "aligned F1"):
    objects matched to ground-truth objects by a bipartite assignment that
    maximises shared facts take the matched names before F1 is taken."""
    alignment = align(generated, truth, pins)
    return generated.renamed(alignment.mapping), alignment


def f_plan_gt(steps: Optional[Sequence], alignment: Optional[Alignment], truth: ProblemFacts,
              domain: ir.Domain, problem: ir.Problem) -> tuple[int, tuple[Reason, ...]]:
    """F_plan_gt (ours): 1 when the plan found for the generated problem,
    its objects renamed to the ground truth by the alignment, is valid on
    the ground-truth problem and reaches its goal (``plan.validate`` finds
    nothing), else 0, with the validator's reasons."""
    if steps is None or alignment is None:
        return 0, ()
    from ..plan import PlanStep, validate

    spelling = dict(truth.names)
    constants = {c.name.casefold(): c.name for c in domain.constants}
    mapping = alignment.mapping
    renamed = []
    for step in steps:
        args = []
        for arg in step.args:
            key = arg.casefold()
            if key in constants:
                args.append(constants[key])
            elif mapping.get(key) in spelling:
                args.append(spelling[mapping[key]])
            else:
                return 0, (Reason("validate", "unmatched-object",
                                  f"the plan uses '{arg}', which no ground-truth object matches",
                                  details={"step": f"({step.action} {' '.join(step.args)})"}),)
        renamed.append(PlanStep(step.action, tuple(args)))
    reasons = tuple(validate(domain, problem, tuple(renamed)))
    return (0 if reasons else 1), reasons


def equivalence(generated: Optional[ProblemFacts], truth: ProblemFacts, pins: frozenset[str],
                budget: Optional[int] = None) -> Verdict:
    """Equivalence (ours): 1 when a bijection between generated and
    ground-truth objects that keeps each object's type and pinned name
    words maps the generated init and goal facts exactly onto the ground
    truth's.  Decided by :func:`owl2pddl.eval.iso.isomorphism`; past
    ``budget`` refinements (default: one per object, what interchangeable
    objects need, plus ``DEFAULT_BUDGET``) the verdict is "undecided" and
    scores 0."""
    if generated is None:
        return Verdict("different")
    if budget is None:
        budget = DEFAULT_BUDGET + len(truth.objects)
    return isomorphism(generated, truth, labels(generated, pins), labels(truth, pins), budget)


def equivalence_score(verdict: Verdict) -> int:
    return int(verdict.equivalent)


__all__ = [
    "F1Score", "f1_score", "f1_objects", "f1_init", "f1_goal", "f_syn", "f_plan",
    "aligned_facts", "f_plan_gt", "equivalence", "equivalence_score", "UNDECIDED",
]
