"""Room for the hand: what a top-down grasp needs kept clear around an object.

    body (shape, size, pose) --grasps.grasp_candidates--> grasps
    grasp --hand_space--> three boxes, each a footprint and the height it starts at:
        fingers  both fingers, open, and the gap between them   from the fingertips up
        palm     the hand, 21 cm along the closing direction     from the palm's underside up
        wrist    the wrist above the hand                        from 10 cm above the TCP up
    Room: every solid placed so far (a footprint and its top) and, for
          every object, its grasps that no solid blocks yet

A solid blocks a box when their footprints overlap and the solid's top
reaches above the box's bottom; an object never blocks its own grasps.
A layout that adds a body only while every object keeps at least one clear
grasp (and the new body has one) leaves the executor a grasp to find
(``Panda.check_pose`` still decides): long thin items lie far enough from
container walls, the shelf and tall neighbours for the palm, low ones may
lie under another item's palm but not between its fingers.  The same test,
with the palm raised as a release may raise it, says whether a goal's
items fit where the goal puts them (``fit_items``), among boxes as the
executor's search for free spots sees them.

Plain geometry (no pybullet); the hand's sizes are ``owl2pddl.sim.robot``'s.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Optional, Sequence

from . import catalogue
from .grasps import footprint, grasp_candidates
from .robot import (FINGER_DEPTH, FINGER_HALF_WIDTH, FINGER_OPEN, HAND_HALF_LENGTH,
                    HAND_HALF_WIDTH, PALM_ABOVE_TCP, TIP_BELOW_TCP, WRIST_ABOVE_TCP, WRIST_HALF,
                    ArmOptions, Motion)
from .spec import Body, Footprint, footprints_overlap

#: Kept between the hand's boxes and any solid, sideways and below (m).  The
#: vertical one is less than the 3 mm the executor keeps the fingertips above
#: an object's support, so the support itself never blocks.
SIDE = 0.008
BELOW = 0.002
#: How much higher a release may hold the palm than the grasp it was picked
#: with (the executor lets the object drop the rest, see ``ExecOptions.drops``).
RELEASE_RISE = 0.03


@dataclass(frozen=True)
class Solid:
    """Part of a body: a footprint on the table and the height of its top."""

    owner: str
    foot: Footprint
    top: float


@dataclass(frozen=True)
class HandSpace:
    """The boxes one grasp of one object fills: ``(footprint, bottom z)``."""

    boxes: tuple[tuple[Footprint, float], ...]

    def blocked_by(self, solid: Solid, owner: str) -> bool:
        """``solid`` is in the way of this grasp of ``owner`` (never one of
        ``owner``'s own: the object sits between the fingers, under the palm)."""
        if solid.owner == owner:
            return False
        return any(solid.top > bottom - BELOW and _overlap(foot, solid.foot)
                   for foot, bottom in self.boxes)


def hand_space(grasp, rise: float = 0.0) -> HandSpace:
    """The fingers, palm and wrist boxes of ``grasp`` (a ``grasps.Grasp``),
    the palm and wrist ``rise`` higher (a release from higher up).  The
    fingers stay where the grasp puts them: set down where the fingers do
    not fit beside it, an object could not be picked up again, and the
    executor packs a container less tightly than this test does."""
    x, y, z = grasp.position
    opening = min(FINGER_OPEN, grasp.width / 2 + ArmOptions().grasp_margin)
    # A footprint's own y axis is the direction the fingers close in.
    fingers = Footprint(x, y, FINGER_HALF_WIDTH + SIDE, opening + FINGER_DEPTH + SIDE, grasp.yaw)
    palm = Footprint(x, y, HAND_HALF_WIDTH + SIDE, HAND_HALF_LENGTH + SIDE, grasp.yaw)
    wrist = Footprint(x, y, WRIST_HALF + SIDE, WRIST_HALF + SIDE, grasp.yaw)
    return HandSpace(((fingers, z - TIP_BELOW_TCP), (palm, z + rise + PALM_ABOVE_TCP),
                      (wrist, z + rise + WRIST_ABOVE_TCP)))


def body_top(body: Body) -> float:
    """The world height of a body's top, as it lies or stands."""
    return body.position[2] + standing_height(body) / 2


def standing_height(body: Body) -> float:
    """How tall the body is as it lies or stands (its AABB's height)."""
    x, y, _, _ = body.orientation
    lying = body.shape in ("cylinder", "capsule") and abs(x) + abs(y) > 0.5
    return body.size[0] if lying or body.shape == "sphere" else body.size[2]


def solids(body: Body) -> tuple[Solid, ...]:
    """What of ``body`` the hand must miss: a container's four walls and
    floor, a shelf's board (its legs stand under it), any other body's
    footprint."""
    (cx, cy, cz), (sx, sy, sz) = body.position, body.size
    if body.shape == "open-box":
        t, top = catalogue.WALL, cz + sz / 2
        return (Solid(body.name, Footprint(cx, cy, sx / 2, sy / 2), cz - sz / 2 + t),
                Solid(body.name, Footprint(cx + sx / 2 - t / 2, cy, t / 2, sy / 2), top),
                Solid(body.name, Footprint(cx - sx / 2 + t / 2, cy, t / 2, sy / 2), top),
                Solid(body.name, Footprint(cx, cy + sy / 2 - t / 2, sx / 2, t / 2), top),
                Solid(body.name, Footprint(cx, cy - sy / 2 + t / 2, sx / 2, t / 2), top))
    if body.shape == "shelf":
        return (Solid(body.name, Footprint(cx, cy, sx / 2, sy / 2), cz + sz / 2),)
    if body.shape == "region":
        return ()
    length, width, heading = footprint(body.shape, body.size, body.orientation)
    return (Solid(body.name, Footprint(cx, cy, length / 2, width / 2, heading), body_top(body)),)


def spaces(body: Body, rise: float = 0.0) -> tuple[HandSpace, ...]:
    """The hand's space at every grasp the executor would try on ``body``."""
    top = body_top(body)
    grasps = grasp_candidates(body.shape, body.size, body.position, body.orientation,
                              top - standing_height(body), top)
    if isinstance(grasps, Motion):
        return ()
    return tuple(hand_space(g, rise) for g in grasps)


class Room:
    """The solids placed so far and, per movable object, its clear grasps."""

    def __init__(self):
        self.solids: list[Solid] = []
        self.clear: dict[str, tuple[HandSpace, ...]] = {}

    def copy(self) -> "Room":
        other = Room()
        other.solids, other.clear = list(self.solids), dict(self.clear)
        return other

    def admits(self, body: Body, rise: float = 0.0) -> Optional[dict]:
        """What adding ``body`` would leave clear (``{name: grasps}``), or
        ``None`` when it would block every grasp of an object, or has none
        clear itself (fixtures need none)."""
        new = solids(body)
        left = {}
        for name, grasps in self.clear.items():
            kept = tuple(g for g in grasps if not any(g.blocked_by(s, name) for s in new))
            if not kept:
                return None
            left[name] = kept
        if body.mass > 0:
            own = tuple(g for g in spaces(body, rise)
                        if not any(g.blocked_by(s, body.name) for s in self.solids))
            if not own:
                return None
            left[body.name] = own
        return left

    def add(self, body: Body, left: Optional[dict] = None) -> None:
        """Add ``body`` (``left``: what :meth:`admits` said)."""
        if left is None:
            left = self.admits(body)
            if left is None:
                raise ValueError(f"{body.name} leaves some object no grasp")
        self.solids.extend(solids(body))
        self.clear = left

    def remove(self, name: str) -> None:
        """Take a movable body away (what its solids blocked is not given back:
        the room only ever errs on the tight side)."""
        self.solids = [s for s in self.solids if s.owner != name]
        self.clear.pop(name, None)


def room_of(bodies: Iterable[Body]) -> Room:
    """A room holding ``bodies`` as they are, fixtures first; an object
    whose grasps are already all blocked has none clear."""
    bodies = sorted(bodies, key=lambda b: b.mass > 0)
    room = Room()
    for body in bodies:
        room.solids.extend(solids(body))
    for body in bodies:
        if body.mass > 0:
            room.clear[body.name] = tuple(
                g for g in spaces(body) if not any(g.blocked_by(s, body.name) for s in room.solids))
    return room


def overlaps_any(body: Body, room: Room, gap: float, ignore: Sequence[str] = ()) -> bool:
    """``body``'s bounding box comes within ``gap`` of the bounding box of a
    solid of another body (``ignore``: the ones it may overlap, such as the
    container it is in).  Boxes, not footprints: the executor looks for
    free spots among axis-aligned boxes, and a turned banana's box is much
    larger than the banana."""
    mine = [_box(s.foot) for s in solids(body)]
    return any(s.owner != body.name and s.owner not in ignore
               and _boxes_apart(m, _box(s.foot)) < gap for s in room.solids for m in mine)


def _box(f: Footprint) -> tuple[float, float, float, float]:
    xs, ys = zip(*f.corners())
    return min(xs), max(xs), min(ys), max(ys)


def _boxes_apart(a, b) -> float:
    """How far apart two boxes are along the axis they are furthest apart
    on (negative: they overlap)."""
    return max(a[0] - b[1], b[0] - a[1], a[2] - b[3], b[2] - a[3])


def _overlap(a: Footprint, b: Footprint) -> bool:
    reach = math.hypot(a.hx, a.hy) + math.hypot(b.hx, b.hy)
    if abs(a.cx - b.cx) > reach or abs(a.cy - b.cy) > reach:
        return False
    return footprints_overlap(a, b)


def fit_items(room: Room, movers: Sequence[Body], rect: Sequence[float], floor: float,
              moved, gap: float = 0.015, step: float = 0.02, allowed=None) -> bool:
    """Whether ``movers`` (bodies in ``room``) can be set down one after
    another on ``rect`` (xmin, xmax, ymin, ymax) at height ``floor``, each
    clear of every solid by ``gap`` and with a clear release (the hand up to
    ``RELEASE_RISE`` higher than a grasp), while every mover not yet moved
    keeps a clear grasp where it is.  ``moved(body, x, y, yaw, floor)`` is
    the body set down there; ``allowed(x, y)`` may veto a centre (out of
    the arm's reach, say).  Spots are tried on a ``step`` grid, two yaws
    for an oblong footprint, largest mover first: a greedy test that errs
    on the side of "no"."""
    room = room.copy()
    room.clear = {b.name: room.clear.get(b.name, ()) for b in movers}
    if not all(room.clear.values()):
        return False
    order = sorted(movers, key=lambda b: (-_area(b), b.name))
    for body in order:
        room.remove(body.name)
        spot = _first_spot(room, body, rect, floor, moved, gap, step, allowed)
        if spot is None:
            return False
        placed, left = spot
        left.pop(placed.name, None)  # set down for good: never grasped again
        room.add(placed, left)
    return True


def _first_spot(room: Room, body: Body, rect, floor, moved, gap, step, allowed):
    length, width, _ = footprint(body.shape, body.size, body.orientation)
    yaws = (0.0, math.pi / 2) if length > width + 1e-3 else (0.0,)
    for yaw in yaws:
        ex = abs(math.cos(yaw)) * length / 2 + abs(math.sin(yaw)) * width / 2
        ey = abs(math.sin(yaw)) * length / 2 + abs(math.cos(yaw)) * width / 2
        xs = _grid(rect[0] + ex, rect[1] - ex, step)
        ys = _grid(rect[2] + ey, rect[3] - ey, step)
        for x in xs:
            for y in ys:
                if allowed is not None and not allowed(x, y):
                    continue
                candidate = moved(body, x, y, yaw, floor)
                if overlaps_any(candidate, room, gap, ignore=_holders(room, candidate)):
                    continue
                left = room.admits(candidate, RELEASE_RISE)
                if left is not None:
                    return candidate, left
    return None


def _holders(room: Room, body: Body) -> tuple[str, ...]:
    """The bodies whose floor ``body``'s footprint may overlap: those whose
    first solid (a container's floor, a shelf's board) it stands on or in."""
    bottom = body.position[2] - standing_height(body) / 2
    firsts = {}
    for s in room.solids:
        firsts.setdefault(s.owner, s)
    return tuple(sorted(name for name, s in firsts.items()
                        if abs(s.top - bottom) < 0.004 and _overlap(s.foot, solids(body)[0].foot)))


def _grid(lo: float, hi: float, step: float) -> list[float]:
    if hi < lo:
        return []
    n = int(math.floor((hi - lo) / step)) + 1
    return [lo + (hi - lo) * (i / (n - 1) if n > 1 else 0.5) for i in range(n)]


def _area(body: Body) -> float:
    length, width, _ = footprint(body.shape, body.size, body.orientation)
    return length * width
