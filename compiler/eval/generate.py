"""The one door from the evaluation to the pipeline (``eval --vlm NAME``).

    suite item + backend name --owl2pddl.tree.run_item--> Prediction

The contract asked of the pipeline, in one call::

    run_item(scene_dir: Path, *, vlm: str, out_dir: Path,
             vlm_options: dict[str, str]) -> outcome

where ``outcome`` has ``problem_text`` (the last problem the pipeline
produced, ``None`` when it produced none), optionally ``domain_text`` (the
domain it used) and ``reasons`` (structured reasons, stage order).

What counts as the system's answer, and what does not: a domain selection
that refuses the instruction, a model that refuses or answers nonsense,
every attempt spent on bad replies -- all are predictions of nothing and
score 0.  When no attempt gave a problem and one of them could not reach
the model (a ``transient`` transport failure), the item gets no result, so
the next run asks again.  The
pipeline writes its artefacts (prompts, replies, attempts) under
``out_dir``.  Nothing else of the pipeline is used here, so wiring it means
changing this module only.
"""
from __future__ import annotations

from pathlib import Path

from ..errors import Owl2PddlError
from .score import Prediction
from .suite import SuiteItem


class PipelineUnavailable(Owl2PddlError):
    """The pipeline cannot be called (not installed, or not wired yet)."""


def generate(item: SuiteItem, vlm: str, out_dir: Path, *, select: bool = False,
             **options) -> Prediction:
    """Run the pipeline on ``item`` with the VLM backend ``vlm``; with
    ``select`` it picks the domain from the instruction (step 1), else it is
    given the item's domain."""
    from ..pipeline import NoDomainFits
    from ..reasons import Reason
    from ..vlm.base import VlmError

    run_item = _run_item()
    try:
        outcome = run_item(item.dir, vlm=vlm, out_dir=out_dir,
                           domain_id=None if select else item.domain, **options)
    except NoDomainFits as exc:  # the system's answer: no domain, so no problem (scores 0)
        return Prediction(None, source=str(out_dir), reasons=(
            Reason("select", "no-domain-fits", exc.message, where=exc.where or ""),))
    if getattr(outcome, "problem_text", None) is None:
        transient = [r for r in getattr(outcome, "reasons", ()) or ()
                     if (r.details or {}).get("transient")]
        if transient:  # the model could not be reached: try the item again on the next run
            raise VlmError(transient[-1].message, transient[-1].where or None, transient=True)
    return Prediction(
        problem_text=getattr(outcome, "problem_text", None),
        domain_text=getattr(outcome, "domain_text", None),
        source=str(out_dir),
        reasons=tuple(getattr(outcome, "reasons", ()) or ()) if getattr(
            outcome, "problem_text", None) is None else ())


def _run_item():
    try:
        from .. import tree as pipeline
    except ImportError as exc:
        raise PipelineUnavailable(f"the pipeline cannot be imported ({exc}); score files "
                                  "made elsewhere with --predictions DIR", "eval --vlm") from None
    run_item = getattr(pipeline, "run_item", None)
    if run_item is None:
        raise PipelineUnavailable("owl2pddl.tree has no run_item(scene_dir, vlm=, out_dir=) "
                                  "yet; score files made elsewhere with --predictions DIR",
                                  "eval --vlm")
    return run_item
