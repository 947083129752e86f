"""The scene generator: domain, variant and seed -> a scene folder.

    seed --random.Random--> draft (bodies + the facts they mean)
         --build_world + settle--> settled poses --relations--> facts
         (a draft whose settled facts differ from its intent, whose
          objects the camera cannot see well, or, where the builder says
          so, that the arm could not work in as settled, is drawn again)
         --render--> frame;  facts --goal + wording--> instruction
         (a scene that admits no goal the arm can carry out is drawn again)
         --truth--> problem.pddl, checked against the KB's domain

Randomness comes only from one ``random.Random(seed)``, drawn in a fixed
order, and pybullet is deterministic for a fresh world, so the same
(domain, variant, seed, objects) always gives byte-identical files.

Besides the fields the scene-folder format fixes (see ``owl2pddl.sim``),
``scene.json`` records: ``"name"`` (the problem's name), ``"body"`` on each
object and fixture (its pybullet id: what ``segmentation.npy`` holds),
``"bounds"`` on table areas, ``"table"`` (its size, centre and body id),
``"goal"`` (the goal kind and its slots, see ``owl2pddl.sim.instructions``)
and ``"instruction"``.
"""
from __future__ import annotations

import json
import random
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional

from ..errors import Owl2PddlError
from ..perceive.base import CameraModel
from . import catalogue, scene_blocks, scene_hanoi, scene_objects
from .instructions import Goal, word
from .layout import LayoutFailed, NoGoal
from .spec import SceneSpec
from .truth import build_problem, kb_domain, problem_text

FORMAT = 1
VARIANTS = ("plain", "LO", "MO", "R")
BUILDERS = {m.DOMAIN: m for m in (scene_blocks, scene_hanoi, scene_objects)}
DOMAINS = tuple(BUILDERS)
MAX_ATTEMPTS = 60
#: The least share of its outline the camera must see of a body with
#: nothing on it, and the least number of pixels of any body (one under
#: another shows only its sides).
MIN_VISIBLE = 0.3
MIN_PIXELS = 120


class SceneError(Owl2PddlError):
    """A scene that cannot be made as asked (unknown domain, too many objects)."""


@dataclass(frozen=True)
class Scene:
    """A generated scene: the settled spec, pybullet body ids, the problem
    text, the goal and its wording, and the rendered frame."""

    name: str
    spec: SceneSpec
    body_ids: tuple[tuple[str, int], ...]
    problem_text: str
    goal: Goal
    instruction: str
    frame: Any
    camera: CameraModel
    attempts: int


def scene_name(domain: str, variant: str, seed: int) -> str:
    return f"{domain}-{variant}-{seed}"


def generate(domain: str, variant: str, seed: int, objects: Optional[int] = None) -> Scene:
    """The scene for ``seed``; ``objects`` fixes how many movable objects
    (blocks, disks, items) it holds, else the variant draws a number."""
    from .render import render, scene_camera
    from .world import build_world

    builder = _builder(domain, variant, objects)
    rng = random.Random(seed)
    camera = scene_camera()
    pddl_domain = kb_domain(domain)
    for attempt in range(1, MAX_ATTEMPTS + 1):
        try:
            draft = builder.draft(rng, variant, objects)
        except LayoutFailed:
            continue
        spec = SceneSpec(domain, variant, seed, draft.spec.objects, draft.spec.fixtures)
        with build_world(spec) as world:
            if not world.settle():
                continue
            poses = world.snapshot()
            state = builder.facts(spec, poses)
            if state != draft.intended:
                continue
            frame = render(world, camera)
            if not _visible(frame, camera, spec, poses, world.bodies):
                continue
            settled = world.settled_spec()
            ids = tuple(sorted(world.bodies.items()))
        if not getattr(builder, "workable", lambda _: True)(settled):
            continue
        name = scene_name(domain, variant, seed)
        try:
            goal = builder.goal(rng, settled, state, pddl_domain)
        except NoGoal:
            continue
        instruction = word(goal, rng)
        problem = build_problem(name, pddl_domain, builder.objects(settled), state, goal.facts)
        return Scene(name, settled, ids, problem_text(problem, pddl_domain), goal, instruction,
                     frame, camera, attempts=attempt)
    raise SceneError(f"no stable scene with every object in view and a goal the arm can carry "
                     f"out after {MAX_ATTEMPTS} layouts (try fewer objects or another seed)",
                     scene_name(domain, variant, seed))


def _builder(domain: str, variant: str, objects: Optional[int]):
    if domain not in BUILDERS:
        raise SceneError(f"no scene generator for domain '{domain}' "
                         f"(there are: {', '.join(DOMAINS)})")
    if variant not in VARIANTS:
        raise SceneError(f"unknown variant '{variant}' (expected one of {', '.join(VARIANTS)})")
    builder = BUILDERS[domain]
    if objects is not None and not builder.MIN_OBJECTS <= objects <= builder.MAX_OBJECTS:
        raise SceneError(f"a {domain} scene holds {builder.MIN_OBJECTS} to "
                         f"{builder.MAX_OBJECTS} objects, not {objects}")
    return builder


def _visible(frame, camera, spec: SceneSpec, poses, bodies) -> bool:
    """Every body with a shape shows ``MIN_PIXELS`` pixels, one with
    nothing on it at least ``MIN_VISIBLE`` of its outline (its AABB's
    projection), and none leaves the image."""
    import numpy as np

    from .relations import rests_on
    from .render import project

    ids, counts = np.unique(frame.segmentation, return_counts=True)
    seen = dict(zip(ids.tolist(), counts.tolist()))
    loaded = {b.name for b in spec.bodies() for o in spec.objects
              if o.name != b.name and b.name in poses and rests_on(poses[o.name], poses[b.name])}
    for body in spec.bodies():
        if body.shape == "region":
            continue
        pose = poses[body.name]
        corners = np.array([[x, y, z] for x in (pose.lo[0], pose.hi[0])
                            for y in (pose.lo[1], pose.hi[1]) for z in (pose.lo[2], pose.hi[2])])
        pixels, _ = project(camera, corners)
        if (pixels < 2).any() or (pixels[:, 0] > camera.width - 2).any() \
                or (pixels[:, 1] > camera.height - 2).any():
            return False
        outline = _hull_area(pixels)
        count = seen.get(bodies[body.name], 0)
        if count < MIN_PIXELS:
            return False
        if body.name not in loaded and count < MIN_VISIBLE * outline * _fill(body.shape):
            return False
    return True


def _fill(shape: str) -> float:
    """Roughly what share of its AABB's outline a shape covers."""
    return {"sphere": 0.6, "capsule": 0.7, "cylinder": 0.75, "ring": 0.75, "rod": 0.7,
            "shelf": 0.7}.get(shape, 0.85)


def _hull_area(points) -> float:
    """Area of the convex hull of 2D points (monotone chain)."""
    pts = sorted(map(tuple, points.tolist()))
    if len(pts) < 3:
        return 0.0

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    hull = lower[:-1] + upper[:-1]
    return abs(sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(hull, hull[1:] + hull[:1]))) / 2


def scene_json(scene: Scene) -> str:
    """The scene.json text (keys in a fixed order, 0.1 mm precision)."""
    ids = dict(scene.body_ids)
    spec = scene.spec
    cx, cy = catalogue.TABLE_CENTRE
    sx, sy, sz = catalogue.TABLE_SIZE
    doc = {"format": FORMAT, "name": scene.name, "domain": spec.domain, "variant": spec.variant,
           "seed": spec.seed,
           "objects": [o.to_dict(ids.get(o.name)) for o in spec.objects],
           "fixtures": [f.to_dict(ids.get(f.name)) for f in spec.fixtures],
           "table": {"size": [sx, sy, sz], "position": [cx, cy, -sz / 2], "body": ids.get("table")},
           "goal": scene.goal.to_dict(), "instruction": scene.instruction}
    return _json_lines(doc)


def _json_lines(doc: dict) -> str:
    """JSON with one top-level key per line and one body per line: easy to
    read and to diff, and the same bytes for the same scene."""
    def one(value) -> str:
        return json.dumps(value, separators=(", ", ": "))

    lines = []
    for key, value in doc.items():
        if isinstance(value, list) and value:
            inner = ",\n".join("  " + one(v) for v in value)
            lines.append(f" {one(key)}: [\n{inner}\n ]")
        else:
            lines.append(f" {one(key)}: {one(value)}")
    return "{\n" + ",\n".join(lines) + "\n}\n"


def write_scene(scene: Scene, folder: str | Path) -> list[Path]:
    """Write the scene folder: every file the format names."""
    from ..fsutil import atomic_write_text
    from .render import write_frame

    folder = Path(folder)
    written = write_frame(folder, scene.frame, scene.camera)
    for name, text in (("scene.json", scene_json(scene)),
                       ("instruction.txt", scene.instruction + "\n"),
                       ("problem.pddl", scene.problem_text)):
        atomic_write_text(folder / name, text)
        written.append(folder / name)
    return written
