"""The one door from the evaluation to the pipeline (``eval --vlm NAME``).

    suite item + backend name --owl2pddl.tree.run_item--> Prediction

The contract asked of the pipeline, in one call::

    run_item(scene_dir: Path, *, vlm: str, out_dir: Path,
             vlm_options: dict[str, str]) -> outcome

where ``outcome`` has ``problem_text`` (the last problem the pipeline
produced, ``None`` when it produced none), optionally ``domain_text`` (the
domain it used) and ``reasons`` (structured reasons, stage order).  The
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
    run_item = _run_item()
    outcome = run_item(item.dir, vlm=vlm, out_dir=out_dir,
                       domain_id=None if select else item.domain, **options)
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
