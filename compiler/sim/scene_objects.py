"""Object-arrangement scenes: fruit, vegetables, cutlery and dishes on a
table with open containers (bowl, basket, box) and sometimes a shelf.

Variants
    plain  3-5 items of distinct classes on the table, 1-2 containers, maybe a shelf
    LO     10-12 items of distinct classes, one container, a shelf
    MO     5-8 items, one or two classes with 2-3 items each, 1-2 containers,
           maybe a shelf
    R      4-7 items of distinct classes, 2-3 containers, a shelf; 1-3 items
           start inside a container or on the shelf

The table top is split into three areas as seen in the image:
``table-left`` (y < -1/6 m), ``table-centre`` and ``table-right``
(y > 1/6 m); every scene declares all three, and an item on the table is
``on`` the area that holds its centre (items are kept clear of the borders).
A scene asked for more than 12 items has one container and no shelf.
Items are named by class and numbered from left to right (``apple1``,
``apple2``); containers ``bowl1``, ``basket1``, ``box1``; the shelf
``shelf1``; the arm ``arm1``, holding nothing.

Everything is laid out for the arm that will carry the goal out (see
``owl2pddl.sim.layout``: the object-arrangement workcell): every item, the
shelf and every container lies in reach of one base behind the scene; every
item leaves the open hand room to come down on it at some grasp
(``owl2pddl.sim.clearance``), as laid out and again as settled; and a goal
is drawn only if its items fit, one after another, where it puts them.
"""
from __future__ import annotations

import math
import random
from typing import Mapping, Optional

from . import catalogue
from .instructions import NOUNS, Goal, place_phrase
from .clearance import Room, fit_items, room_of, standing_height
from .layout import REACH, TABLE, LayoutFailed, NoGoal, in_reach, place, shadow
from .placing import REGION_INSET
from .relations import in_region, inside, on_table, rests_on
from .spec import Body, Draft, Footprint, SceneSpec, footprints_overlap, lying_quat, yaw_quat
from .truth import atom, subtypes
from .world import Pose

DOMAIN = "object-arrangement"
ARM = "arm1"
COUNTS = {"plain": (3, 5), "LO": (10, 12), "MO": (5, 8), "R": (4, 7)}
MIN_OBJECTS = 1
MAX_OBJECTS = 16
THIRD = (TABLE[3] - TABLE[2]) / 3
AREAS = (("table-left", TABLE[2], TABLE[2] + THIRD),
         ("table-centre", TABLE[2] + THIRD, TABLE[3] - THIRD),
         ("table-right", TABLE[3] - THIRD, TABLE[3]))
#: How deep the strip behind the shelf is that the camera cannot see (m).
SHADOW = 0.08
#: Bodies at least this tall hide what lies right behind them (m).
CASTS = 0.04
#: The arm's reach itself, for the corners of a container's floor.
ARM_REACH = (0.3, 0.78)
#: Items small enough to start inside a container or to share one.
SMALL = ("apple", "tomato", "orange", "pear", "lemon", "cup", "fork", "spoon", "carrot")
GROUPS = ("fruit", "vegetable", "cutlery", "dish")
#: The least height of an item that may start in a container: the palm then
#: clears the walls at some grasp (lower ones start on the shelf).
TALL_IN_CONTAINER = 0.045
#: How far below a container's rim the centre of an item put in it must be.
RIM_MARGIN = 0.003


def draft(rng: random.Random, variant: str, count: Optional[int] = None) -> Draft:
    n = count if count is not None else rng.randint(*COUNTS[variant])
    classes = _classes(rng, variant, n)
    crowded = n > 12  # then one container and no shelf: its place holds items
    if crowded or variant == "LO":
        kinds = 1
    else:
        kinds = rng.randint(2, 3) if variant == "R" else rng.randint(1, 2)
    containers = rng.sample(sorted(catalogue.CONTAINERS), kinds)
    shelf = (variant in ("LO", "R") or rng.random() < 0.5) and not crowded
    fixtures = [_area(name, y0, y1) for name, y0, y1 in AREAS]
    taken, room, sight = [], Room(), Sight()
    holders = [("shelf", catalogue.SHELF)] if shelf else []
    holders += [(cls, catalogue.CONTAINERS[cls]) for cls in sorted(containers)]
    for cls, look in holders:  # the shelf first: the largest
        half = (look.size[0] / 2, look.size[1] / 2)
        foot = place(rng, half, taken, area=TABLE, margin=0.04, yaw=0.0,
                     accept=lambda f, h=half: _holder_in_reach(f, h))
        taken.append(foot)
        if cls == "shelf":
            # The strip behind the shelf, which the camera cannot see.
            taken.append(Footprint(foot.cx - half[0] - SHADOW / 2, foot.cy, SHADOW / 2, half[1]))
        else:
            sight.add(foot, look.size[2], item=False)
        fixtures.append(Body(f"{cls}1", cls, look.shape, look.size,
                             (foot.cx, foot.cy, look.size[2] / 2), colour=look.colour))
        room.add(fixtures[-1])
    hosts = _hosts(rng, variant, classes, fixtures)
    # The largest first: they are the hardest to fit in once the table fills.
    order = sorted(range(n), key=lambda i: -math.prod(_half(catalogue.ITEMS[classes[i]])))
    items = [_place_item(rng, classes[i], hosts[i], taken, fixtures, room, sight, f"#{i}")
             for i in order]
    bodies, intended = _named(items)
    intended.add(atom("handempty", ARM))
    return Draft(SceneSpec(DOMAIN, variant, 0, tuple(bodies), tuple(fixtures)), frozenset(intended))


def _holder_in_reach(foot: Footprint, half: tuple[float, float]) -> bool:
    """The arm reaches the centre of a container or the shelf and every
    corner of its floor or board (a little inside its edge)."""
    inner = (half[0] - catalogue.WALL - 0.02, half[1] - catalogue.WALL - 0.02)
    return in_reach(foot.cx, foot.cy) and all(
        in_reach(foot.cx + sx * inner[0], foot.cy + sy * inner[1], ARM_REACH)
        for sx in (-1, 1) for sy in (-1, 1))


def _area(name: str, y0: float, y1: float) -> Body:
    x0, x1 = TABLE[0], TABLE[1]
    return Body(name, "table-area", "region", (x1 - x0, y1 - y0, 0.0),
                ((x0 + x1) / 2, (y0 + y1) / 2, 0.0), bounds=(x0, x1, y0, y1))


def _classes(rng: random.Random, variant: str, n: int) -> list[str]:
    kinds = sorted(catalogue.ITEMS)
    if variant == "MO" and n >= 4:
        repeated = rng.sample(kinds, 2 if n >= 6 else 1)
        out = [c for c in repeated for _ in range(rng.randint(2, 3))][:n - 1]
        rest = [k for k in kinds if k not in repeated]
        out += rng.sample(rest, min(n - len(out), len(rest)))
    else:
        out = rng.sample(kinds, min(n, len(kinds)))
    out += [rng.choice(kinds) for _ in range(n - len(out))]
    rng.shuffle(out)
    return out


def _hosts(rng: random.Random, variant: str, classes: list[str], fixtures: list[Body]) -> list[str]:
    """Where each item starts: an area name, a container or the shelf.  Only
    an item tall enough for the palm to clear a container's walls while the
    fingers close on it starts in a container; flat ones start on the shelf."""
    hosts = [""] * len(classes)
    if variant == "R":
        holders = [f.name for f in fixtures if f.shape in ("open-box", "shelf")]
        shelves = [f.name for f in fixtures if f.shape == "shelf"]
        small = [i for i, c in enumerate(classes) if c in SMALL]
        for i in rng.sample(small, min(len(small), rng.randint(1, 3))):
            tall = _item_height(classes[i]) >= TALL_IN_CONTAINER
            hosts[i] = rng.choice(holders if tall or not shelves else shelves)
    return hosts


def _item_height(cls: str) -> float:
    look = catalogue.ITEMS[cls]
    return look.size[0] if look.lying or look.shape == "sphere" else look.size[2]


class Sight:
    """What the camera cannot see so far: the shadows of the tall bodies
    placed (containers and items), and the items' footprints."""

    def __init__(self):
        self.shadows: list[Footprint] = []
        self.items: list[Footprint] = []

    def clear(self, foot: Footprint, height: float) -> bool:
        """An item of ``height`` on ``foot`` is seen whole, and hides none
        of the items placed so far."""
        if any(footprints_overlap(foot, s) for s in self.shadows):
            return False
        return height < CASTS or not any(footprints_overlap(shadow(foot, height), f)
                                         for f in self.items)

    def add(self, foot: Footprint, height: float, item: bool = True) -> None:
        if height >= CASTS:
            self.shadows.append(shadow(foot, height))
        if item:
            self.items.append(foot)


def _place_item(rng, cls: str, host: str, taken: list, fixtures: list[Body], room: Room,
                sight: Sight, key: str):
    """(class, host, predicate, footprint, floor height) of one item, placed
    where it leaves every item placed so far (and itself) a clear grasp and
    where the camera sees it and every item whole."""
    look = catalogue.ITEMS[cls]
    half = _half(look)
    height = _item_height(cls)
    accepted: list = []

    def graspable(floor: float, seen: bool = True):
        def accept(foot: Footprint) -> bool:
            if not in_reach(foot.cx, foot.cy) or (seen and not sight.clear(foot, floor + height)):
                return False
            body = _body(key, cls, foot, floor)
            left = room.admits(body)
            if left is not None:
                accepted[:] = [(body, left)]
            return left is not None
        return accept

    if host:
        holder = next(f for f in fixtures if f.name == host)
        (x0, x1, y0, y1), floor = _surface(holder)
        others = [t for t in taken if not _covers(holder, t)]
        # On the shelf an item stands above what could hide it on the table.
        table_level = holder.shape == "open-box"
        foot = place(rng, half, others, area=(x0, x1, y0, y1), margin=0.02,
                     accept=graspable(floor, table_level))
        taken.append(foot)
        room.add(*accepted[0])
        if table_level:
            sight.add(foot, floor + height)
        return cls, host, "in" if holder.shape == "open-box" else "on", foot, floor
    areas = list(AREAS)
    rng.shuffle(areas)
    for name, y0, y1 in areas:
        try:
            foot = place(rng, half, taken, area=(TABLE[0], TABLE[1], y0 + 0.01, y1 - 0.01),
                         margin=0.025, tries=300, accept=graspable(0.0))
        except LayoutFailed:
            continue
        taken.append(foot)
        room.add(*accepted[0])
        sight.add(foot, height)
        return cls, name, "on", foot, 0.0
    raise LayoutFailed(f"no room for a {cls}")


def _covers(holder: Body, foot: Footprint) -> bool:
    """``foot`` is the holder's own footprint (which items inside may overlap)."""
    return abs(foot.cx - holder.position[0]) < 1e-9 and abs(foot.cy - holder.position[1]) < 1e-9


def _surface(holder: Body) -> tuple[tuple[float, float, float, float], float]:
    """The free rectangle on or in a holder, and the height of its floor."""
    (cx, cy, cz), (sx, sy, sz) = holder.position, holder.size
    inset = catalogue.WALL + 0.01 if holder.shape == "open-box" else 0.01
    floor = cz - sz / 2 + catalogue.WALL if holder.shape == "open-box" else cz + sz / 2
    # The camera looks over a container's front (+x) wall: keep items behind it.
    front = 0.03 if holder.shape == "open-box" else 0.0
    return ((cx - sx / 2 + inset, cx + sx / 2 - inset - front,
             cy - sy / 2 + inset, cy + sy / 2 - inset), floor)


def _half(look: catalogue.Look) -> tuple[float, float]:
    sx, sy, sz = look.size
    if look.lying:
        return sz / 2, sx / 2
    return sx / 2, sy / 2


def _body(name: str, cls: str, foot: Footprint, floor: float) -> Body:
    look = catalogue.ITEMS[cls]
    if look.lying:
        orientation, height = lying_quat(foot.yaw), look.size[0]
    elif look.shape == "box":
        orientation, height = yaw_quat(foot.yaw), look.size[2]
    else:
        orientation, height = yaw_quat(0.0), look.size[2]
    return Body(name, cls, look.shape, look.size, (foot.cx, foot.cy, floor + height / 2 + 0.001),
                orientation, look.colour, catalogue.ITEM_MASS)


def _named(items) -> tuple[list[Body], set]:
    """Bodies named class + number, left to right; the facts they mean."""
    bodies, intended, numbers = [], set(), {}
    for cls, host, predicate, foot, floor in sorted(items, key=lambda it: (it[3].cy, it[3].cx)):
        numbers[cls] = numbers.get(cls, 0) + 1
        name = f"{cls}{numbers[cls]}"
        bodies.append(_body(name, cls, foot, floor))
        intended.add(atom(predicate, name, host))
    bodies.sort(key=lambda b: b.name)
    return bodies, intended


def facts(spec: SceneSpec, poses: Mapping[str, Pose]) -> Optional[frozenset]:
    containers = [f for f in spec.fixtures if f.shape == "open-box"]
    shelves = [f for f in spec.fixtures if f.shape == "shelf"]
    areas = [f for f in spec.fixtures if f.shape == "region"]
    out = {atom("handempty", ARM)}
    for body in spec.objects:
        pose = poses[body.name]
        if abs((pose.hi[2] - pose.lo[2]) - standing_height(body)) > 0.006:
            return None
        where = [c.name for c in containers if inside(pose, poses[c.name], catalogue.WALL)]
        where += [s.name for s in shelves if rests_on(pose, poses[s.name])]
        if on_table(pose):
            where += [a.name for a in areas if in_region(pose, a.bounds)]
        if len(where) != 1:
            return None
        out.add(atom("in" if where[0] in {c.name for c in containers} else "on",
                     body.name, where[0]))
    return frozenset(out)


def workable(spec: SceneSpec) -> bool:
    """The settled scene is one the arm can work in: every item's centre
    in reach of the arm's base, and a grasp of every item that leaves the
    hand clear (a ball that rolled a little while the scene settled may
    have closed the gap the layout left)."""
    room = room_of(spec.bodies())
    return all(in_reach(o.position[0], o.position[1], (REACH[0] - 0.01, REACH[1] + 0.01))
               and room.clear[o.name] for o in spec.objects)


def objects(spec: SceneSpec) -> list[tuple[str, str]]:
    return ([(ARM, "arm")] + [(o.name, o.cls) for o in spec.objects]
            + [(f.name, f.cls) for f in spec.fixtures])


def goal(rng: random.Random, spec: SceneSpec, state: frozenset, domain) -> Goal:
    kinds = {"plain": ["items-in", "items-on", "class-in"],
             "LO": ["class-in", "class-on", "items-in"],
             "MO": ["class-in", "class-in", "class-on"],
             "R": ["class-in", "items-on", "class-on"]}[spec.variant]
    order = [rng.choice(kinds)] + [k for k in ("class-in", "items-in", "items-on", "class-on")]
    for kind in order:
        made = _make(kind, rng, spec, state, domain)
        if made is not None and not set(made.facts) <= state:
            return made
    raise NoGoal(f"no goal fits the object-arrangement scene {spec.variant}/{spec.seed}")


def _make(kind: str, rng: random.Random, spec: SceneSpec, state, domain) -> Optional[Goal]:
    items = {o.name: o.cls for o in spec.objects}
    classes = list(items.values())
    containers = {f.name: f for f in spec.fixtures if f.shape == "open-box"}
    places = [f for f in spec.fixtures if f.shape in ("shelf", "region")]
    if kind.startswith("class"):
        groups = [g for g in (*GROUPS, *sorted(set(classes)))
                  if (g in GROUPS or classes.count(g) > 1)
                  and 1 <= len(_members(items, subtypes(domain, g))) <= 4]
        if not groups:
            return None
        group = rng.choice(groups)
        members = _members(items, subtypes(domain, group))
        singular, plural = NOUNS[group]
        slots = (("singular", singular), ("plural", plural))
    else:
        unique = sorted(n for n, c in items.items() if classes.count(c) == 1)
        if not unique:
            return None
        members = sorted(rng.sample(unique, min(len(unique), rng.choice((1, 2, 2, 3)))))
        slots = (("items", tuple(f"the {NOUNS[items[m]][0]}" for m in members)),)
    if kind.endswith("-in"):
        target = containers[rng.choice(sorted(containers))]
        if not goal_fits(spec, state, members, target, "in"):
            return None
        return Goal(kind, slots + (("container", NOUNS[target.cls][0]),),
                    tuple(atom("in", m, target.name) for m in members))
    target = rng.choice(places)
    if not goal_fits(spec, state, members, target, "on"):
        return None
    return Goal(kind, slots + (("place", place_phrase(target.name, target.cls)),),
                tuple(atom("on", m, target.name) for m in members))


def _members(items: dict[str, str], classes: frozenset) -> list[str]:
    return sorted(n for n, c in items.items() if c in classes)


def goal_fits(spec: SceneSpec, state: frozenset, members: list[str], target: Body,
              predicate: str) -> bool:
    """The arm can do it: every item the goal moves can be grasped where it
    is, and they all fit, one after another, where the goal puts them, each
    with room for the hand to let go; an item put in a container sits with
    its centre below the rim (else it is not seen to be in it)."""
    bodies = {b.name: b for b in spec.bodies()}
    movers = [bodies[m] for m in members if atom(predicate, m, target.name) not in state]
    if target.shape == "region":
        xmin, xmax, ymin, ymax = target.bounds
        rect = (xmin + REGION_INSET, xmax - REGION_INSET, ymin + REGION_INSET, ymax - REGION_INSET)
        floor = 0.0
    else:
        rect, floor = _surface(target)
    if target.shape == "open-box":
        rim = target.position[2] + target.size[2] / 2
        if any(floor + standing_height(b) / 2 > rim - RIM_MARGIN for b in movers):
            return False
    return fit_items(room_of(spec.bodies()), movers, rect, floor, _set_down, allowed=in_reach)


def _set_down(body: Body, x: float, y: float, yaw: float, floor: float) -> Body:
    """``body`` lying or standing at (x, y) on a floor at ``floor``, its
    long side along ``yaw``."""
    half = _half(catalogue.ITEMS[body.cls])
    return _body(body.name, body.cls, Footprint(x, y, half[0], half[1], yaw), floor)
