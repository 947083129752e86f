"""Geometric relations between settled bodies, from their poses alone.

These are the tests the ground truth is decided by (and that an executor
can reuse to read the state back after an action): what rests directly on
what, what is inside which container, what stands on the table and in
which table area.  They look at world AABBs and centres only, so they work
for any shape, and a body that rests on nothing (toppled, leaning, in the
air) simply has no support.
"""
from __future__ import annotations

from typing import Mapping, Optional, Sequence

from .spec import Body
from .world import Pose

#: How far a bottom may be from the top it rests on (m): contact solvers
#: leave a millimetre or two of penetration or gap.
TOUCH = 0.006
TABLE_TOP = 0.0


def rests_on(a: Pose, b: Pose, tol: float = TOUCH) -> bool:
    """``a``'s bottom touches ``b``'s top and ``a``'s centre is above ``b``."""
    cx, cy, _ = a.centre
    return (abs(a.lo[2] - b.hi[2]) <= tol
            and b.lo[0] <= cx <= b.hi[0] and b.lo[1] <= cy <= b.hi[1])


def on_table(a: Pose, tol: float = TOUCH) -> bool:
    return abs(a.lo[2] - TABLE_TOP) <= tol


def level(pose: Pose, size: Sequence[float], tol: float = 0.004) -> bool:
    """The body is not tilted: its AABB is as tall as its own height, within
    ``tol`` (a block leaning on an edge has a taller one)."""
    return abs((pose.hi[2] - pose.lo[2]) - size[2]) <= tol


def inside(a: Pose, container: Pose, wall: float) -> bool:
    """``a``'s centre lies within the container's walls and its bottom below
    the rim: it is in the container, whatever it rests on there."""
    cx, cy, _ = a.centre
    lo, hi = container.lo, container.hi
    return (lo[0] + wall <= cx <= hi[0] - wall and lo[1] + wall <= cy <= hi[1] - wall
            and lo[2] - TOUCH <= a.lo[2] < hi[2])


def in_region(a: Pose, bounds: Sequence[float]) -> bool:
    """``a``'s centre lies within ``(xmin, xmax, ymin, ymax)``."""
    cx, cy, _ = a.centre
    xmin, xmax, ymin, ymax = bounds
    return xmin <= cx <= xmax and ymin <= cy <= ymax


def support(name: str, poses: Mapping[str, Pose], candidates: Sequence[str]) -> Optional[str]:
    """The one candidate ``name`` rests directly on, or None (none, or
    more than one: not a stable, readable state)."""
    found = [c for c in candidates if c != name and rests_on(poses[name], poses[c])]
    return found[0] if len(found) == 1 else None


def region_of(pose: Pose, regions: Sequence[Body]) -> Optional[str]:
    """The region (table area) whose bounds hold ``pose``'s centre."""
    found = [r.name for r in regions if in_region(pose, r.bounds)]
    return found[0] if len(found) == 1 else None
