"""Where the arm stands: a Panda on the table, outside the workspace.

    scene bodies (+ the ones a plan names) --base_pose--> (x, y), yaw --mount_arm--> Panda

A Panda with its hand pointing down reaches from about 0.3 m to 0.8 m of
its base (horizontally, at table height).  The base goes at an edge of the
scene's bodies -- behind them as the camera sees it, or at either side, or,
only when no other edge reaches everything, in front (where the arm would
hide the scene from the camera); a table area is no body, so the base may
stand on one.  Among those spots it takes the one that leaves fewest of the
bodies that matter out of the reach band, then keeps them deepest inside it
(ties: behind, then the sides).  The bodies that matter
are those a plan names (all bodies when none is given): a movable object by
its centre, a fixture (a container, a shelf, a table area) by its best free
spot for the largest object the plan moves, since anything put there may
go anywhere on it that is free.

A scene wider than the band in every direction has bodies no base can
reach; picking them is then an ``unreachable`` failure, reported as such.
"""
from __future__ import annotations

import math
from typing import Iterable, Optional

from .robot import ArmOptions, Panda, PhaseHook

Rect = tuple[float, float, float, float]
#: Free floor the base needs around its centre (m).
BASE_CLEARANCE = 0.12


def mount_arm(world, options: ArmOptions = ArmOptions(), reach: tuple[float, float] = (0.3, 0.78),
              on_phase: Optional[PhaseHook] = None, focus: Optional[Iterable[str]] = None,
              base: Optional[tuple[float, float, float]] = None) -> Panda:
    """Load a Panda into ``world`` at ``base`` (x, y, yaw) or at
    :func:`base_pose`; register it as ``world.bodies["panda"]`` and let it
    pass through pegs (rods)."""
    if base is None:
        (x, y), yaw = base_pose(world, reach, focus)
    else:
        x, y, yaw = base
    arm = Panda(world.client, (x, y, 0.0), yaw, options, on_phase=on_phase)
    world.bodies["panda"] = arm.body
    for body in world.spec.bodies():
        if body.shape == "rod":
            arm.pass_through(world.bodies[body.name])
    return arm


def base_pose(world, reach: tuple[float, float],
              focus: Optional[Iterable[str]] = None) -> tuple[tuple[float, float], float]:
    """The base position and yaw (facing the bodies that matter)."""
    rects = body_rects(world)
    movable = {b.name for b in world.spec.objects}
    regions = {b.name for b in world.spec.bodies() if b.shape == "region"}
    wanted = sorted(set(focus) & set(rects)) if focus else sorted(rects)
    solid = [r for n, r in rects.items() if n not in regions] or list(rects.values())
    xmin, xmax = min(r[0] for r in solid), max(r[1] for r in solid)
    ymin, ymax = min(r[2] for r in solid), max(r[3] for r in solid)
    cx, cy = (xmin + xmax) / 2, (ymin + ymax) / 2
    sides = ((lambda g, s: (xmin - g, cy + s)), (lambda g, s: (cx + s, ymin - g)),
             (lambda g, s: (cx + s, ymax + g)), (lambda g, s: (xmax + g, cy + s)))
    movers = {n for n in wanted if n in movable}
    size = max((max(rects[n][1] - rects[n][0], rects[n][3] - rects[n][2]) for n in movers),
               default=0.05)
    free = {n: _free_points(n, rects, regions, movers, size) for n in wanted if n not in movable}
    best = None
    for order, where in enumerate(sides):
        for k in range(70):
            for shift in (0.0, 0.1, -0.1, 0.2, -0.2):
                base = where(BASE_CLEARANCE + 0.01 * k, shift)
                if any(r[0] - BASE_CLEARANCE < base[0] < r[1] + BASE_CLEARANCE
                       and r[2] - BASE_CLEARANCE < base[1] < r[3] + BASE_CLEARANCE
                       for n, r in rects.items() if n not in regions):
                    continue
                depths = [_depth(rects[n], base, reach, free.get(n)) for n in wanted]
                misses = sum(1 for d in depths if d < 0)
                margin = min(depths)
                # In front the arm hides the scene from the camera: only when
                # nothing else reaches.
                key = (misses, order == 3, -round(margin, 4), order, abs(shift), k)
                if best is None or key < best[0]:
                    best = (key, base, [_centre(rects[n]) for n in wanted])
    _, base, points = best
    px = sum(p[0] for p in points) / len(points)
    py = sum(p[1] for p in points) / len(points)
    return base, math.atan2(py - base[1], px - base[0])


def body_rects(world) -> dict[str, Rect]:
    """The footprint of every scene body (a region by its bounds)."""
    out = {}
    for body in world.spec.bodies():
        if body.shape == "region":
            out[body.name] = tuple(body.bounds)
        else:
            pose = world.pose(body.name)
            out[body.name] = (pose.lo[0], pose.hi[0], pose.lo[1], pose.hi[1])
    return out


def _centre(r: Rect) -> tuple[float, float]:
    return ((r[0] + r[1]) / 2, (r[2] + r[3]) / 2)


def _free_points(name: str, rects: dict[str, Rect], regions: set[str], movers: set[str],
                 size: float) -> list[tuple[float, float]]:
    """Where a ``size``-wide object could go on or in fixture ``name``
    (every 4 cm): its footprint (a container's less its walls), less what
    other bodies cover.  The objects the plan moves are no obstacles."""
    from .catalogue import WALL
    from .placing import SpotOptions, free_spots

    r = rects[name]
    if name not in regions:
        r = (r[0] + WALL, r[1] - WALL, r[2] + WALL, r[3] - WALL)
    others = [((o[0], o[2], 0.0), (o[1], o[3], 0.0)) for n, o in rects.items()
              if n != name and n not in regions and n not in movers]
    return list(free_spots(r, (size, size), others, _centre(r), SpotOptions(grid=0.04)))


def _depth(r: Rect, base, reach: tuple[float, float], free) -> float:
    """How far inside the reach band (m; negative: outside) a movable
    object's centre lies (``free`` is None), or the best free spot of a
    fixture (its centre when it has none)."""
    points = free or [_centre(r)]
    return max(min(math.dist(base, p) - reach[0], reach[1] - math.dist(base, p)) for p in points)
