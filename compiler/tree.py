"""The behavior tree of the paper's Figure 4, built with py_trees.

    PlanOwl (sequence)
    ├── Generate DF                       select + compile the domain
    ├── Detect                            the detector's counts per class
    └── Recovery (budget N)               retry: FAILURE -> RUNNING, N attempts
        └── Attempt (selector)
            ├── Pipeline (sequence)
            │   ├── Generate Prompt
            │   ├── Changed Prompt        ask only when the prompt changed
            │   │   └── Generate PF       the VLM writes the problem file
            │   ├── Check PF              extract, parse, domain, detector counts
            │   ├── Compute Plan          planner + UP's validator
            │   └── Execute               (when an executor is given)
            └── Re-prompt (fails)         carry the reasons into the next prompt

Each leaf calls one stage of :mod:`owl2pddl.pipeline` on the shared
:class:`~owl2pddl.pipeline.RunState`.  The Recovery node is py_trees'
``Retry`` decorator: the paper's recovery node (as in Nav2) retries its main
child after the recovery child has run, which is what Retry over a selector
whose last child records the failure and fails does.  When the budget is
spent the tree fails and :func:`run` reports ``needs-help``.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable, Optional

from .pipeline import (RunState, check_problem, compute_plan, execute, generate_domain,
                       generate_problem, generate_prompt, perceive, recover, summary)

STAGES_PROBLEM = ("prompt", "problem", "check")
STAGES_PLAN = STAGES_PROBLEM + ("plan",)
STAGES_RUN = STAGES_PLAN + ("execute",)


@dataclass(frozen=True)
class Outcome:
    status: str  # "done" or "needs-help"
    state: RunState

    @property
    def ok(self) -> bool:
        return self.status == "done"


def build(state: RunState, stages=STAGES_PLAN):
    """The tree for ``state``; ``stages`` says how far an attempt goes."""
    import py_trees
    from py_trees.composites import Selector, Sequence
    from py_trees.decorators import Retry

    leaf = _leaf_class()
    attempt_steps = [leaf("Generate Prompt", generate_prompt, state),
                     _changed_prompt(state, leaf("Generate PF", generate_problem, state)),
                     leaf("Check PF", check_problem, state)]
    if "plan" in stages:
        attempt_steps.append(leaf("Compute Plan", compute_plan, state))
    if "execute" in stages and state.config.executor is not None:
        attempt_steps.append(leaf("Execute", execute, state))
    attempt = Selector("Attempt", memory=True, children=[
        Sequence("Pipeline", memory=True, children=attempt_steps),
        leaf("Re-prompt", recover, state, fails=True)])
    root = Sequence("PlanOwl", memory=True, children=[
        leaf("Generate DF", generate_domain, state),
        leaf("Detect", perceive, state),
        Retry(f"Recovery (budget {state.config.budget})", attempt, state.config.budget)])
    return py_trees.trees.BehaviourTree(root)


def describe(tree) -> str:
    """The tree as text, for ``--print-tree`` and ``tree.txt``."""
    import py_trees

    return py_trees.display.ascii_tree(tree.root)


def run(state: RunState, stages=STAGES_PLAN, *, max_ticks: int = 1000) -> Outcome:
    """Tick the tree until it succeeds or fails; write ``tree.txt`` and
    ``run.json``.  ``needs-help`` means the retry budget is spent."""
    import py_trees

    tree = build(state, stages)
    state.out.write("tree.txt", describe(tree))
    status = py_trees.common.Status
    for _ in range(max_ticks):
        tree.tick()
        if tree.root.status != status.RUNNING:
            break
    done = tree.root.status == status.SUCCESS
    outcome = Outcome("done" if done else "needs-help", state)
    state.out.write_json("run.json", summary(state, outcome.status))
    return outcome


def _changed_prompt(state: RunState, child):
    """The Changed-Prompt decorator (ViPlan): tick ``child`` only when the
    prompt differs from the one the current reply answers."""
    import py_trees
    from py_trees.behaviour import Behaviour

    Status = py_trees.common.Status

    class ChangedPrompt(py_trees.decorators.Decorator):
        skipped = False

        def tick(self):
            self.skipped = state.reply is not None and state.prompt == state.answered_prompt
            if self.skipped:
                self.feedback_message = "prompt unchanged: the previous reply stands"
                yield from Behaviour.tick(self)
            else:
                yield from super().tick()

        def update(self):
            return Status.SUCCESS if self.skipped else self.decorated.status

    return ChangedPrompt("Changed Prompt", child)


_LEAF: Optional[type] = None


def _leaf_class():
    """A py_trees leaf that calls one stage: SUCCESS when it returns true.
    (Made on first use, so importing this module does not import py_trees.)"""
    global _LEAF
    if _LEAF is None:
        import py_trees

        Status = py_trees.common.Status

        class Stage(py_trees.behaviour.Behaviour):
            def __init__(self, name: str, fn: Callable[[RunState], bool], state: RunState,
                         fails: bool = False):
                super().__init__(name)
                self.fn, self.state, self.fails = fn, state, fails

            def update(self):
                start = time.perf_counter()
                try:
                    ok = self.fn(self.state)
                finally:
                    times = self.state.stage_seconds
                    times[self.name] = times.get(self.name, 0.0) + time.perf_counter() - start
                if not ok and self.state.reasons:
                    self.feedback_message = str(self.state.reasons[0])
                return Status.FAILURE if (self.fails or not ok) else Status.SUCCESS

        _LEAF = Stage
    return _LEAF


@dataclass(frozen=True)
class ItemOutcome:
    """What :func:`run_item` made: the last problem file the tree produced
    (``None`` when none parsed), the domain it used, and why it stopped."""

    status: str
    problem_text: Optional[str]
    domain_text: Optional[str]
    reasons: tuple


_GRAPHS: dict = {}


def run_item(scene_dir, *, vlm: str, out_dir, vlm_options: Optional[dict] = None,
             kb: Optional[str] = None, budget: int = 3, stages=STAGES_PLAN,
             detector: str = "classical", domain_id: Optional[str] = None) -> ItemOutcome:
    """The tree on one scene folder, without execution: what the evaluation
    harness scores (``owl2pddl eval --vlm NAME``).  The KB is read once per
    process; the consistency gate is left to ``owl2pddl lint``."""
    from pathlib import Path

    from .kb.backend import open_kb
    from .kb.bundle import bundled_kb_path
    from .pipeline import Artefacts, Config, inputs_from_scene
    from .vlm.base import load_backend

    kb = kb or str(bundled_kb_path())
    if kb not in _GRAPHS:
        _GRAPHS[kb] = open_kb(kb).read_all()
    found = None
    if detector == "classical":
        from .perceive.classical import ClassicalDetector

        found = ClassicalDetector()
    config = Config(kb, load_backend(vlm, **(vlm_options or {})), domain_id=domain_id,
                    detector=found, budget=budget, check_gate=False, graph=_GRAPHS[kb])
    state = RunState(config, inputs_from_scene(scene_dir), Artefacts(Path(out_dir)))
    outcome = run(state, stages)
    text = state.check.text if state.check is not None else None
    if text is None:  # the last attempt did not parse: the latest one that did
        for n in range(state.attempt, 0, -1):
            path = Path(out_dir) / f"attempt-{n:02d}" / "problem.pddl"
            if path.is_file():
                text = path.read_text(encoding="utf-8")
                break
    return ItemOutcome(outcome.status, text, state.domain_text, state.reasons)
