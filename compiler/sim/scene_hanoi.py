"""Tower-of-Hanoi scenes: disks threaded on pegs standing on the table.

Variants
    plain  3 pegs, 3-5 disks of distinct colours in one tower
    LO     4-5 pegs, 6-7 disks of distinct colours in one tower (10-12 objects)
    MO     3 pegs, 4-5 disks all of one colour, told apart by size only
    R      3 pegs, 4-5 disks of distinct colours spread over two or three
           pegs, each peg's disks in legal order

Naming (as in the bundled example problems): disks ``d1`` (the smallest) to
``dn``; pegs ``peg-left``, ``peg-middle``, ``peg-right`` for three pegs,
``peg-left``, ``peg-middle-left``, ``peg-middle-right``, ``peg-right`` for
four, and ``peg-left``, ``peg-middle-left``, ``peg-middle``,
``peg-middle-right``, ``peg-right`` for five, left to right in the image.
A disk's ``on`` is the disk just below it, or its peg when it is the bottom
one; ``(smaller X D)`` holds when disk D is smaller than X, for every larger
disk X and every peg X (the domain's direction).
"""
from __future__ import annotations

import random
from typing import Mapping, Optional

from . import catalogue
from .instructions import Goal
from .layout import NoGoal
from .relations import level, on_table, support
from .spec import Body, Draft, SceneSpec
from .truth import atom
from .world import Pose

DOMAIN = "hanoi"
COUNTS = {"plain": (3, 5), "LO": (6, 7), "MO": (4, 5), "R": (4, 5)}
MIN_OBJECTS = 1
MAX_OBJECTS = 8
PEG_NAMES = {3: ("left", "middle", "right"),
             4: ("left", "middle-left", "middle-right", "right"),
             5: ("left", "middle-left", "middle", "middle-right", "right")}
PEG_X = -0.04
#: How far a disk's centre may lie from its peg's axis (m).
ON_AXIS = 0.006


def draft(rng: random.Random, variant: str, count: Optional[int] = None) -> Draft:
    n = count if count is not None else rng.randint(*COUNTS[variant])
    pegs = rng.randint(4, 5) if variant == "LO" else 3
    spacing = max(0.2 if pegs == 3 else 0.16, 2 * catalogue.disk_radius(n - 1) + 0.03)
    ys = [spacing * (i - (pegs - 1) / 2) for i in range(pegs)]
    peg_bodies = tuple(Body(f"peg-{word}", "peg", "rod", catalogue.PEG.size,
                            (PEG_X, y, catalogue.PEG.size[2] / 2), colour=catalogue.PEG.colour)
                       for word, y in zip(PEG_NAMES[pegs], ys))
    if variant == "MO":
        colours = [rng.choice(catalogue.HUES)] * n
    else:
        colours = rng.sample(catalogue.HUES, n) if n <= len(catalogue.HUES) else \
            [rng.choice(catalogue.HUES) for _ in range(n)]
    stacks = _stacks(rng, variant, n, pegs)
    bodies, intended = [], set()
    for peg, ranks in zip(peg_bodies, stacks):
        below = peg.name
        for height, rank in enumerate(sorted(ranks, reverse=True)):
            r = catalogue.disk_radius(rank)
            z = catalogue.DISK_THICKNESS * (height + 0.5) + 0.0005 * (height + 1)
            name = f"d{rank + 1}"
            bodies.append(Body(name, "disk", "ring", (2 * r, 2 * r, catalogue.DISK_THICKNESS),
                               (peg.position[0], peg.position[1], z), colour=colours[rank],
                               mass=catalogue.DISK_MASS))
            intended.add(atom("on", name, below))
            below = name
        intended.add(atom("clear", below))
    intended |= _smaller([p.name for p in peg_bodies], n)
    bodies.sort(key=lambda b: int(b.name[1:]))
    return Draft(SceneSpec(DOMAIN, variant, 0, tuple(bodies), peg_bodies), frozenset(intended))


def _stacks(rng: random.Random, variant: str, n: int, pegs: int) -> list[list[int]]:
    """Disk ranks (0 = smallest) per peg."""
    stacks = [[] for _ in range(pegs)]
    if variant != "R":
        stacks[rng.randrange(pegs)] = list(range(n))
        return stacks
    while sum(1 for s in stacks if s) < min(2, n):
        stacks = [[] for _ in range(pegs)]
        for rank in range(n):
            stacks[rng.randrange(pegs)].append(rank)
    return stacks


def _smaller(pegs: list[str], n: int) -> set:
    disks = [f"d{k + 1}" for k in range(n)]
    out = {atom("smaller", peg, d) for peg in pegs for d in disks}
    out |= {atom("smaller", big, small) for i, small in enumerate(disks) for big in disks[i + 1:]}
    return out


def facts(spec: SceneSpec, poses: Mapping[str, Pose]) -> Optional[frozenset]:
    disks = [o.name for o in spec.objects]
    pegs = [f.name for f in spec.fixtures]
    out = _smaller(pegs, len(disks))
    below_of = {}
    for body in spec.objects:
        pose = poses[body.name]
        if not level(pose, body.size):
            return None
        if on_table(pose):
            axis = [p for p in pegs if _on_axis(pose, poses[p])]
            if len(axis) != 1:
                return None
            below_of[body.name] = axis[0]
        else:
            under = support(body.name, poses, disks)
            if under is None or not _on_axis(pose, poses[under]):
                return None
            below_of[body.name] = under
    out |= {atom("on", d, b) for d, b in below_of.items()}
    covered = set(below_of.values())
    out |= {atom("clear", x) for x in [*pegs, *disks] if x not in covered}
    return frozenset(out)


def _on_axis(a: Pose, b: Pose) -> bool:
    (ax, ay, _), (bx, by, _) = a.centre, b.centre
    return (ax - bx) ** 2 + (ay - by) ** 2 <= ON_AXIS ** 2


def objects(spec: SceneSpec) -> list[tuple[str, str]]:
    return [(f.name, "peg") for f in spec.fixtures] + [(o.name, "disk") for o in spec.objects]


def goal(rng: random.Random, spec: SceneSpec, state: frozenset, domain) -> Goal:
    pegs = [f.name for f in spec.fixtures]
    disks = sorted((o.name for o in spec.objects), key=lambda d: int(d[1:]))
    colours = {o.name: o.colour for o in spec.objects}
    kinds = {"plain": ["tower-to", "tower-to", "disk-to"], "LO": ["tower-to"],
             "MO": ["tower-to", "disk-to", "clear-peg"],
             "R": ["gather", "gather", "disk-to", "clear-peg"]}[spec.variant]
    for kind in [rng.choice(kinds), "tower-to" if spec.variant != "R" else "gather"]:
        made = _make(kind, rng, pegs, disks, colours, state)
        if made is not None and not set(made.facts) <= state:
            return made
    raise NoGoal(f"no goal fits the hanoi scene {spec.variant}/{spec.seed}")


def _make(kind, rng, pegs, disks, colours, state) -> Optional[Goal]:
    word = {p: p[len("peg-"):] for p in pegs}
    if kind in ("tower-to", "gather"):
        target = rng.choice([p for p in pegs if atom("on", disks[-1], p) not in state])
        chain = [atom("on", disks[-1], target)]
        chain += [atom("on", small, big) for small, big in zip(disks, disks[1:])]
        return Goal(kind, (("peg", word[target]),), tuple(chain))
    if kind == "disk-to":
        empty = [p for p in pegs if atom("clear", p) in state]
        if not empty:
            return None
        target = rng.choice(empty)
        named = [(disk, w) for disk in disks for w, ok in (
            ("smallest", disk == disks[0]), ("largest", disk == disks[-1]),
            (colours[disk], list(colours.values()).count(colours[disk]) == 1)) if ok]
        disk, words = rng.choice(named)
        return Goal(kind, (("disk", words), ("peg", word[target])), (atom("on", disk, target),))
    if kind == "clear-peg":
        full = [p for p in pegs if atom("clear", p) not in state]
        target = rng.choice(full)
        return Goal(kind, (("peg", word[target]),), (atom("clear", target),))
    return None
