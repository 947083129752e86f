"""The pipeline's executor for a scene folder: the plan runs in the scene's
own simulation, and a failure comes back with a fresh camera frame.

    scene folder --generate(domain, variant, seed)--> settled spec --build_world--> World
    plan --execute_plan (Panda)--> ExecutionResult
         + the ground-truth goal of the folder's problem.pddl checked on the
           same read-back facts (a wrong problem cannot pass for a right one)
         + on failure: render the world as it is now, to perceive again

The world is rebuilt from the scene's (domain, variant, seed): generation is
deterministic, and the rebuilt scene's problem must equal the folder's
``problem.pddl`` byte for byte, else the folder was edited or not made by
``owl2pddl scene`` and there is no simulation to run it in.  The world and
the arm persist across attempts, so a re-plan continues from the state the
failure left.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

from ..errors import Owl2PddlError
from ..reasons import Reason


@dataclass(frozen=True)
class SceneExecution:
    """One execution: ``result`` (an ExecutionResult), whether the folder's
    ground-truth goal holds afterwards, and the frame seen after a failure."""

    result: Any
    truth_goal_reached: Optional[bool]
    observation: Any = None
    image: Optional[bytes] = None
    gif: Optional[str] = None
    extra_reasons: tuple[Reason, ...] = field(default=())

    @property
    def ok(self) -> bool:
        return self.result.ok and self.truth_goal_reached is not False

    @property
    def reasons(self) -> tuple[Reason, ...]:
        return tuple(self.result.reasons) + self.extra_reasons

    def to_dict(self) -> dict:
        doc = self.result.to_dict()
        doc["ok"] = self.ok
        doc["ground_truth_goal_reached"] = self.truth_goal_reached
        doc["reasons"] = [r.to_dict() for r in self.reasons]
        if self.gif:
            doc["gif"] = self.gif
        return doc


class SceneExecutor:
    """Executes plans in the simulation of one scene folder."""

    def __init__(self, scene_dir: str | Path, gif: Optional[str] = None, on_phase=None):
        self.scene_dir = Path(scene_dir)
        self.gif = gif
        self.on_phase = on_phase  # called at each motion phase: for fault injection
        self.world = None
        self.arm = None
        self.runs = 0
        self._truth = None

    def execute(self, domain, problem, steps) -> SceneExecution:
        from .execute import _object_ancestors, execute_plan, mount_arm, object_types
        from .goal import goal_holds

        world = self._world()
        if self.arm is None:
            self.arm = mount_arm(world)
        self.runs += 1
        gif = self._gif_path()
        result = execute_plan(world, domain, steps, problem=problem, arm=self.arm, gif=gif,
                              on_phase=self.on_phase)
        truth = self._truth_problem(domain)
        truth_ok, extra = None, ()
        if truth is not None:
            types = object_types(world, truth, domain, steps)
            truth_ok = goal_holds(truth.goal, result.atoms, _object_ancestors(domain, types))
            if result.ok and not truth_ok:
                extra = (Reason("execute", "ground-truth-goal-not-reached",
                                "the plan reached the goal of the problem file, but not the goal "
                                "of the scene: the problem file's goal does not say what the "
                                "instruction asks", "goal"),)
        if result.ok and truth_ok is not False:
            return SceneExecution(result, truth_ok, gif=gif)
        observation, image = self._look()
        return SceneExecution(result, truth_ok, observation, image, gif, extra)

    def close(self) -> None:
        if self.world is not None:
            self.world.close()
            self.world = None

    # -- helpers ------------------------------------------------------------

    def _world(self):
        if self.world is None:
            from .world import build_world

            self.world = build_world(_rebuilt(self.scene_dir).spec)
            self.world.settle()
        return self.world

    def _truth_problem(self, domain):
        path = self.scene_dir / "problem.pddl"
        if self._truth is None and path.is_file():
            from ..pddl.parser import parse_problem

            self._truth = parse_problem(path.read_text(encoding="utf-8"), str(path), domain)
        return self._truth

    def _gif_path(self) -> Optional[str]:
        if not self.gif:
            return None
        if self.runs == 1:
            return self.gif
        path = Path(self.gif)
        return str(path.with_name(f"{path.stem}-{self.runs}{path.suffix}"))

    def _look(self):
        from ..perceive.base import Observation
        from .render import png_bytes, render, scene_camera

        camera = scene_camera()
        frame = render(self.world, camera)
        return Observation(frame.rgb, frame.depth, None, camera), png_bytes(frame.rgb)


def _rebuilt(scene_dir: Path):
    """The scene of ``scene_dir``, generated again from its seed."""
    from .scene import generate

    try:
        doc = json.loads((scene_dir / "scene.json").read_text(encoding="utf-8"))
        domain, variant, seed = doc["domain"], doc["variant"], int(doc["seed"])
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise Owl2PddlError(f"cannot rebuild the simulation: scene.json has no domain, variant "
                            f"and seed ({exc})", str(scene_dir)) from None
    wanted = (scene_dir / "problem.pddl").read_text(encoding="utf-8") \
        if (scene_dir / "problem.pddl").is_file() else None
    count = len(doc.get("objects", ()))
    for objects in (None, count):
        scene = generate(domain, variant, seed, objects)
        if wanted is None or scene.problem_text == wanted:
            return scene
    raise Owl2PddlError("cannot rebuild the simulation: generating "
                        f"{domain}/{variant}/seed {seed} again does not give this folder's "
                        "problem.pddl (the folder was edited, or made by another version)",
                        str(scene_dir))
