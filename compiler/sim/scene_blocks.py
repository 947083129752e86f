"""Blocksworld scenes: coloured cubes on the table, some in towers.

Variants
    plain  3-5 blocks of distinct colours, all on the table
    LO     10-12 blocks of distinct colours, all on the table
    MO     5-8 blocks where one or two colours repeat (2-4 blocks each),
           at least two colours once; one or two short towers
    R      4-7 blocks of distinct colours, one or two towers of 2-3 blocks

Naming: a block is named by its colour when every colour appears once
(``red``, ``blue``, as in the bundled example problems); otherwise blocks
are ``b1`` .. ``bn``, numbered tower by tower from left to right as seen in
the image (by the y of the tower's base), bottom to top within a tower.
The robot is ``arm``; it holds nothing.
"""
from __future__ import annotations

import random
from typing import Mapping, Optional

from . import catalogue
from .instructions import Goal
from .layout import NoGoal, place
from .relations import level, on_table, support
from .spec import Body, Draft, SceneSpec, yaw_quat
from .truth import atom
from .world import Pose

DOMAIN = "blocksworld"
ROBOT = "arm"
COUNTS = {"plain": (3, 5), "LO": (10, 12), "MO": (5, 8), "R": (4, 7)}
MIN_OBJECTS = 2
MAX_OBJECTS = 16
MAX_TOWER = 4


def draft(rng: random.Random, variant: str, count: Optional[int] = None) -> Draft:
    n = count if count is not None else rng.randint(*COUNTS[variant])
    colours = _colours(rng, variant, n)
    towers = _towers(rng, variant, n)
    edge = catalogue.BLOCK_EDGE
    taken, placed = [], []
    for tower in towers:
        foot = place(rng, (edge / 2, edge / 2), taken, margin=0.035)
        taken.append(foot)
        placed.append((foot, tower))
    placed.sort(key=lambda ft: (ft[0].cy, ft[0].cx))
    unique = len(set(colours)) == len(colours)
    bodies, intended, number = [], {atom("handempty", ROBOT)}, 0
    for foot, tower in placed:
        below = None
        for level_, index in enumerate(tower):
            number += 1
            name = colours[index] if unique else f"b{number}"
            yaw = foot.yaw + (rng.uniform(-0.15, 0.15) if level_ else 0.0)
            jitter = (rng.uniform(-0.003, 0.003), rng.uniform(-0.003, 0.003)) if level_ else (0, 0)
            z = edge * (level_ + 0.5) + 0.0005 * (level_ + 1)
            bodies.append(Body(name, "block", "box", catalogue.BLOCK.size,
                               (foot.cx + jitter[0], foot.cy + jitter[1], z), yaw_quat(yaw),
                               colours[index], catalogue.BLOCK_MASS))
            intended.add(atom("on", name, below) if below else atom("ontable", name))
            below = name
        intended.add(atom("clear", below))
    spec = SceneSpec(DOMAIN, variant, 0, tuple(bodies))
    return Draft(spec, frozenset(intended))


def _colours(rng: random.Random, variant: str, n: int) -> list[str]:
    hues = list(catalogue.HUES)
    if variant == "MO" and n >= 4:
        repeats = [rng.randint(2, min(4, n - 2))]
        if n - repeats[0] >= 4 and rng.random() < 0.5:
            repeats.append(2)
        singles = n - sum(repeats)
        picked = rng.sample(hues, len(repeats) + min(singles, len(hues) - len(repeats)))
        colours = [c for c, k in zip(picked, repeats) for _ in range(k)] + picked[len(repeats):]
        colours += [rng.choice(hues) for _ in range(n - len(colours))]
    elif n <= len(hues):
        colours = rng.sample(hues, n)
    else:
        colours = rng.sample(hues, len(hues)) + [rng.choice(hues) for _ in range(n - len(hues))]
    rng.shuffle(colours)
    return colours


def _towers(rng: random.Random, variant: str, n: int) -> list[list[int]]:
    """Block indices grouped into towers, bottom first."""
    order = list(range(n))
    if variant in ("plain", "LO") or n < 2:
        return [[i] for i in order]
    towers, i = [], 0
    for _ in range(rng.randint(1, 2)):
        height = rng.randint(2, 3 if variant == "R" else 2)
        if n - i < height:
            break
        towers.append(order[i:i + height])
        i += height
    return towers + [[j] for j in order[i:]]


def facts(spec: SceneSpec, poses: Mapping[str, Pose]) -> Optional[frozenset]:
    """on / ontable / clear from the settled geometry; None when a block is
    tilted or rests on no single thing."""
    blocks = [o.name for o in spec.objects]
    out = {atom("handempty", ROBOT)}
    for body in spec.objects:
        pose = poses[body.name]
        if not level(pose, body.size):
            return None
        if on_table(pose):
            out.add(atom("ontable", body.name))
            continue
        under = support(body.name, poses, blocks)
        if under is None:
            return None
        out.add(atom("on", body.name, under))
    covered = {a.args[1].name for a in out if a.predicate == "on"}
    out |= {atom("clear", b) for b in blocks if b not in covered}
    return frozenset(out)


def objects(spec: SceneSpec) -> list[tuple[str, str]]:
    return [(ROBOT, "robot")] + [(o.name, "block") for o in spec.objects]


def goal(rng: random.Random, spec: SceneSpec, state: frozenset, domain) -> Goal:
    """A goal not yet true in ``state``, of a kind the variant allows."""
    colour = {o.name: o.colour for o in spec.objects}
    counts = {c: list(colour.values()).count(c) for c in colour.values()}
    named = sorted((n for n in colour if counts[colour[n]] == 1), key=lambda n: colour[n])
    kinds = {"plain": ["stack", "tower"], "LO": ["stack", "tower"],
             "R": ["stack", "tower", "table", "clear"], "MO": ["all-table", "stack", "tower"]}
    kinds = list(kinds[spec.variant])
    rng.shuffle(kinds)
    for kind in kinds:
        made = _make(kind, rng, named, colour, state)
        if made is not None and not set(made.facts) <= state:
            return made
    raise NoGoal(f"no goal fits the blocksworld scene {spec.variant}/{spec.seed}")


def _make(kind: str, rng: random.Random, named: list[str], colour: dict, state) -> Optional[Goal]:
    if kind == "stack":
        pairs = [(a, b) for a in named for b in named if a != b and atom("on", a, b) not in state]
        if pairs:
            top, bottom = rng.choice(pairs)
            return Goal(kind, (("top", colour[top]), ("bottom", colour[bottom])),
                        (atom("on", top, bottom),))
    if kind == "tower" and len(named) >= 3:
        tower = rng.sample(named, min(len(named), rng.choice((3, 3, 4))))
        return Goal(kind, (("tower", tuple(colour[b] for b in tower)),),
                    tuple(atom("on", a, b) for a, b in zip(tower, tower[1:])))
    if kind in ("table", "clear"):
        fact = "ontable" if kind == "table" else "clear"
        open_ = [b for b in named if atom(fact, b) not in state]
        if open_:
            block = rng.choice(open_)
            return Goal(kind, (("block", colour[block]),), (atom(fact, block),))
    if kind == "all-table":
        shared = sorted({c for n, c in colour.items()
                         if list(colour.values()).count(c) > 1 and atom("ontable", n) not in state})
        if shared:
            pick = rng.choice(shared)
            return Goal(kind, (("colour", pick),),
                        tuple(atom("ontable", n) for n, c in colour.items() if c == pick))
    return None
