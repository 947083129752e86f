"""One item scored: ground truth + prediction -> a result document.

    parse truth -> parse prediction -> F1 O/I/G -> F_syn -> align -> aligned F1
                -> equivalence -> plan (F_plan) -> replay on truth (F_plan_gt)

A prediction that is missing, or does not parse, scores 0 and says why in
``reasons``; only a broken suite item (its ground truth does not parse, its
domain is not in the KB) is an error.  The document is plain JSON data, the
same for the same input (but for the planner's ``seconds``).
"""
from __future__ import annotations

import threading
from dataclasses import dataclass
from typing import Optional

from .. import ir
from ..errors import Owl2PddlError
from ..reasons import Reason
from . import metrics
from .align import pin_words
from .facts import problem_facts
from .suite import SuiteItem

#: Bump when a metric's definition changes: older result files are rescored.
METRICS_VERSION = 1

#: The per-item metrics, in the table's column order.
PAPER_METRICS = ("f1_objects", "f1_init", "f1_goal", "f_plan", "f_syn")
OUR_METRICS = ("f_plan_gt", "equivalence", "f1_objects_aligned", "f1_init_aligned",
               "f1_goal_aligned")
METRICS = PAPER_METRICS + OUR_METRICS


@dataclass(frozen=True)
class ScoreOptions:
    plan: bool = True  # False: F_plan and F_plan_gt are not computed (None)
    planner: Optional[str] = None  # plan.solve's default when None
    timeout: float = 60.0  # seconds per planner call
    equivalence_budget: Optional[int] = None  # metrics.equivalence's default when None

    def to_dict(self) -> dict:
        return {"plan": self.plan, "planner": self.planner, "timeout": self.timeout,
                "equivalence_budget": self.equivalence_budget}


@dataclass(frozen=True)
class Prediction:
    """What a system produced for one item: the problem text (``None``:
    nothing) and, when it made its own, the domain text (``None``: the
    item's domain from the KB)."""

    problem_text: Optional[str]
    domain_text: Optional[str] = None
    source: str = ""  # where it was read from, for messages
    reasons: tuple[Reason, ...] = ()  # why nothing was produced


class Domains:
    """The KB's domains by id, compiled and parsed once each (thread-safe)."""

    def __init__(self, kb_path: Optional[str] = None):
        self.kb_path = kb_path
        self._lock = threading.Lock()
        self._cache: dict[str, tuple[str, ir.Domain]] = {}

    def get(self, kb_id: str) -> tuple[str, ir.Domain]:
        with self._lock:
            if kb_id not in self._cache:
                self._cache[kb_id] = self._compile(kb_id)
            return self._cache[kb_id]

    def _compile(self, kb_id: str) -> tuple[str, ir.Domain]:
        from ..driver import Options, compile_kb
        from ..kb.bundle import bundled_kb_path
        from ..pddl.parser import parse_domain

        kb = self.kb_path or str(bundled_kb_path())
        text = compile_kb(kb, kb_id, options=Options(check=False)).domain_text
        return text, parse_domain(text, f"<domain {kb_id}>")


def score_item(item: SuiteItem, prediction: Prediction, domains: Domains,
               options: ScoreOptions = ScoreOptions()) -> dict:
    """The result document of ``item`` (layout in docs/metrics.md)."""
    from ..pddl.parser import parse_domain, parse_problem

    _, truth_domain = domains.get(item.domain)
    truth_problem = parse_problem(item.problem_text, str(item.problem_file), truth_domain)
    truth = problem_facts(truth_problem)
    pins = pin_words(truth, truth_domain)
    reasons = list(prediction.reasons)
    domain_ok = problem_ok = False
    generated = domain = problem = None
    if prediction.problem_text is None:
        if not reasons:
            reasons.append(Reason("extract", "no-prediction", "no problem file was produced",
                                  where=prediction.source))
    else:
        domain, domain_ok = truth_domain, True
        if prediction.domain_text is not None:
            try:
                domain = parse_domain(prediction.domain_text, f"{prediction.source}:domain")
            except Owl2PddlError as exc:
                domain, domain_ok = None, False
                reasons.append(Reason("parse", "domain-syntax", exc.message, where=exc.where or ""))
        if domain is not None:
            try:
                problem = parse_problem(prediction.problem_text, prediction.source or item.id, domain)
                generated, problem_ok = problem_facts(problem), True
            except Owl2PddlError as exc:
                reasons.append(Reason("parse", "problem-syntax", exc.message, where=exc.where or ""))
    doc = {"format": 1, "item": item.id, "domain": item.domain, "variant": item.variant,
           "metrics_version": METRICS_VERSION, "source": prediction.source}
    values, counts, alignment = _fact_metrics(generated, truth, pins, options, doc)
    produced = prediction.problem_text is not None
    values["f_syn"] = metrics.f_syn(problem_ok, domain_ok) if produced else 0.0
    values["f_syn_problem"], values["f_syn_domain"] = float(problem_ok), float(domain_ok)
    values["f_plan"] = values["f_plan_gt"] = None
    doc["plan"] = None
    if options.plan:
        values["f_plan"] = values["f_plan_gt"] = 0.0
        if problem is not None:
            doc["plan"], plan_reasons = _plan(domain, problem, truth_domain, truth_problem,
                                              truth, alignment, options, values)
            reasons.extend(plan_reasons)
    doc.update(metrics={k: values[k] for k in sorted(values)}, counts=counts,
               reasons=[r.to_dict() for r in reasons])
    return doc


def _fact_metrics(generated, truth, pins: frozenset[str], options: ScoreOptions,
                  doc: dict) -> tuple[dict, dict, object]:
    """F1 exact and aligned, and equivalence; what was matched goes to ``doc``."""
    values, counts = {}, {}
    renamed = alignment = None
    doc["alignment"] = None
    if generated is not None:
        renamed, alignment = metrics.aligned_facts(generated, truth, pins)
        doc["alignment"] = {"pins": sorted(pins), "pairs": [list(p) for p in alignment.pairs],
                            "unmatched": list(alignment.unmatched)}
    for part, f1 in (("objects", metrics.f1_objects), ("init", metrics.f1_init),
                     ("goal", metrics.f1_goal)):
        exact, aligned = f1(generated, truth), f1(renamed, truth)
        values[f"f1_{part}"], values[f"f1_{part}_aligned"] = exact.f1, aligned.f1
        counts[part], counts[f"{part}_aligned"] = exact.to_dict(), aligned.to_dict()
    verdict = metrics.equivalence(generated, truth, pins, options.equivalence_budget)
    values["equivalence"] = float(metrics.equivalence_score(verdict))
    doc["equivalence"] = {"verdict": verdict.verdict, "mapping": [list(p) for p in verdict.mapping],
                          "refinements": verdict.refinements}
    return values, counts, alignment


def _plan(domain, problem, truth_domain, truth_problem, truth, alignment,
          options: ScoreOptions, values: dict) -> tuple[Optional[dict], list[Reason]]:
    """Plan the generated problem (F_plan), replay it on the truth (F_plan_gt).
    Reasons of the replay go in the plan document, not among the item's
    reasons: they are about the ground truth, not about the prediction."""
    try:
        from .. import plan
    except ImportError as exc:
        raise Owl2PddlError(f"planning is not available ({exc}); score without it with "
                            "--no-plan", "eval") from None
    # plan.solve and plan.validate take turns (UP's environment is shared);
    # an unknown planner name raises: a usage error, not a score.
    result = plan.solve(domain, problem, planner=options.planner, timeout=options.timeout)
    replay = ()
    if result.ok:
        score, replay = metrics.f_plan_gt(result.steps, alignment, truth, truth_domain,
                                          truth_problem)
        values["f_plan_gt"] = float(score)
    values["f_plan"] = float(metrics.f_plan(result))
    doc = {"planner": result.planner, "cost": result.cost, "seconds": round(result.seconds, 3),
           "steps": None if result.steps is None else
           [f"({' '.join((s.action, *s.args))})" for s in result.steps],
           "ground_truth_reasons": [r.to_dict() for r in replay]}
    return doc, list(result.reasons)
