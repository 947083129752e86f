"""Plan execution: a Franka Panda performs a plan in the pybullet world.

    World + domain + plan steps --execute_plan--> ExecutionResult
      for each step:  ground the action --primitives.primitive_for--> pick | place | move | none
                      check its observable preconditions in the simulated state
                      run the motion (robot.Panda)        settle
                      read the state back --observe.observed_facts--> facts
                      every observable add effect holds, no observable delete effect does
      at the end:     facts (observed + unobservable ones tracked from the plan) |= goal?

The first step whose motion fails (an unreachable pose, an object that
slipped, no room to set it down) or whose effects are not seen in the
simulation stops the run with a structured reason (stage ``execute``);
the world is left as the failure left it, so the caller can perceive again
and plan from there (pass the same ``arm`` to continue with it).  A run
never reports success unless every step's observable effects were seen and
the goal holds in the facts read back at the end.

What the motion of a step is comes from the action's effects and the
domain's geometric grounding, never from the action's name (see
:mod:`owl2pddl.sim.primitives`).  Predicates with no grounding cannot be
seen; their atoms are tracked from the problem's init through the plan's
effects, and they are what the goal check adds to the observed facts.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any, Mapping, Optional, Sequence

from .. import ir
from ..reasons import Reason
from .mount import mount_arm
from .observe import format_atom
from .primitives import GroundAtom
from .robot import Panda, PhaseHook
from .steps import ExecOptions, StepOutcome, StepRunner

__all__ = ["ExecOptions", "ExecutionResult", "StepOutcome", "execute_plan", "kb_grounding",
           "mount_arm", "object_types"]


@dataclass(frozen=True)
class ExecutionResult:
    """``completed``: every step ran and its effects were seen.
    ``goal_reached``: the goal holds in ``facts`` (``None``: no goal given).
    ``facts`` are sorted atoms, written ``(pred arg ...)``."""

    outcomes: tuple[StepOutcome, ...]
    facts: tuple[str, ...]
    completed: bool
    goal_reached: Optional[bool]
    unmet_goal: tuple[str, ...] = ()
    reasons: tuple[Reason, ...] = ()
    sim_steps: int = 0
    frames: int = 0
    atoms: frozenset = field(default=frozenset(), compare=False, repr=False)

    @property
    def ok(self) -> bool:
        return self.completed and self.goal_reached is not False

    @property
    def failed_step(self) -> Optional[int]:
        return next((o.index for o in self.outcomes if not o.ok), None)

    def to_dict(self) -> dict:
        return {"ok": self.ok, "completed": self.completed, "goal_reached": self.goal_reached,
                "steps": [o.to_dict() for o in self.outcomes], "facts": list(self.facts),
                "unmet_goal": list(self.unmet_goal),
                "reasons": [r.to_dict() for r in self.reasons], "sim_steps": self.sim_steps,
                "frames": self.frames}


def execute_plan(world, domain: ir.Domain, steps: Sequence[Any], *,
                 problem: Optional[ir.Problem] = None,
                 grounding: Optional[Mapping[str, Any]] = None,
                 options: ExecOptions = ExecOptions(), arm: Optional[Panda] = None,
                 on_phase: Optional[PhaseHook] = None, gif: Optional[str] = None) -> ExecutionResult:
    """Run ``steps`` (objects with ``.action`` and ``.args``, such as
    :class:`owl2pddl.plan.PlanStep`) in ``world`` with a Panda arm.

    ``problem`` gives the goal, the object types and the facts no geometry
    can see; without it the types come from the scene and there is no goal
    to check.  ``grounding`` defaults to the bundled KB's ``o2p:groundedBy``
    annotations of ``domain``.  ``arm`` continues with an arm already
    mounted (after a re-plan); ``on_phase`` is called at the start of every
    motion phase; ``gif`` saves the run as an animated GIF."""
    from .goal import failed_conjuncts, goal_holds
    from .record import Recorder

    grounding = dict(grounding) if grounding is not None else kb_grounding(domain.name)
    steps = tuple(steps)
    types = object_types(world, problem, domain, steps)
    recorder = Recorder(world, options.record) if gif else None
    if arm is None:
        named = {a.lower() for step in steps for a in step.args}
        focus = [b.name for b in world.spec.bodies() if b.name.lower() in named] or None
        arm = mount_arm(world, options.arm, options.reach, focus=focus)
    arm.on_phase = on_phase
    arm.on_step = recorder.tick if recorder else None
    run = StepRunner(world, domain, grounding, types, arm, options, problem)
    start = arm.steps
    outcomes: list[StepOutcome] = []
    for index, step in enumerate(steps):
        outcomes.append(run.step(index, step.action, tuple(step.args)))
        if not outcomes[-1].ok:
            break
    completed = len(outcomes) == len(steps) and all(o.ok for o in outcomes)
    atoms = run.facts()
    reasons = [o.reason for o in outcomes if o.reason is not None]
    goal_reached, unmet = None, ()
    if problem is not None:
        objects = _object_ancestors(domain, types)
        goal_reached = goal_holds(problem.goal, atoms, objects)
        unmet = tuple(_formula_text(f) for f in failed_conjuncts(problem.goal, atoms, objects))
        if completed and not goal_reached:
            reasons.append(Reason("execute", "goal-not-reached",
                                  f"every step did what it promised, but the goal does not hold: "
                                  f"{' '.join(unmet)} is not true in the simulation", "goal",
                                  {"unmet": list(unmet)}))
    frames = 0
    if recorder is not None:
        recorder.grab()
        frames = len(recorder.frames)
        recorder.save(gif)
    arm.on_step = None
    return ExecutionResult(tuple(outcomes), tuple(sorted(format_atom(a) for a in atoms)),
                           completed, goal_reached, unmet, tuple(reasons), arm.steps - start,
                           frames, frozenset(atoms))


@lru_cache(maxsize=None)
def kb_grounding(domain_id: str) -> dict:
    """The ``o2p:groundedBy`` annotations of ``domain_id`` in the bundled KB."""
    from ..kb.backend import open_kb
    from ..kb.bundle import bundled_kb_path
    from ..kb.grounding import read_grounding

    graph = open_kb(str(bundled_kb_path())).read_all()
    return read_grounding(graph, domain_id)


def object_types(world, problem: Optional[ir.Problem], domain: Optional[ir.Domain] = None,
                 steps: Sequence[Any] = ()) -> dict[str, str]:
    """Object name (lower-case) -> PDDL type: the problem's declarations,
    then the scene's classes for bodies the problem does not declare, then
    (for names neither declares: the arm, when there is no problem) the
    type of the action parameter a plan step passes the name to."""
    types = {b.name.lower(): b.cls.lower() for b in world.spec.bodies()}
    if problem is not None:
        for obj in problem.objects:
            types[obj.name.lower()] = _type_name(obj.type)
    actions = {a.name.lower(): a for a in domain.actions} if domain is not None else {}
    for step in steps:
        action = actions.get(step.action.lower())
        for param, arg in zip(action.parameters if action else (), step.args):
            types.setdefault(arg.lower(), _type_name(param.type))
    return types


def _type_name(type_ref: ir.TypeRef) -> str:
    if isinstance(type_ref, str):
        return type_ref.lower()
    if isinstance(type_ref, ir.Either):
        return type_ref.types[0].lower()
    return ir.OBJECT


def _object_ancestors(domain: ir.Domain, types: Mapping[str, str]) -> dict[str, tuple[str, ...]]:
    from ..perceive.types import TypeTree

    tree = TypeTree.of(domain)
    return {o: tuple(sorted(tree.ancestors(t))) for o, t in types.items()}


def _formula_text(formula: ir.Formula) -> str:
    if isinstance(formula, ir.Atom):
        return format_atom(GroundAtom(formula.predicate.lower(),
                                      tuple(a.name.lower() for a in formula.args)))
    if isinstance(formula, ir.Not) and isinstance(formula.arg, ir.Atom):
        return f"(not {_formula_text(formula.arg)})"
    return f"({type(formula).__name__.lower()} ...)"
