"""Where things go on the table: seeded rejection sampling of footprints.

Every draw comes from the ``random.Random`` passed in, in a fixed order, so
a seed always gives the same layout.  Footprints are kept ``margin`` apart
so that no two objects touch: a detector can then tell them apart in 3D
even when they share a colour.
"""
from __future__ import annotations

import math
import random
from typing import Callable, Optional, Sequence

from .spec import Footprint, footprint_inside, footprints_overlap

#: Where blocks and pegs may stand on the table (xmin, xmax, ymin, ymax),
#: metres: what the scene camera sees whole.
WORKSPACE = (-0.22, 0.24, -0.42, 0.42)


class LayoutFailed(Exception):
    """No free place was found for a footprint (the caller tries again)."""


class NoGoal(LayoutFailed):
    """A drawn scene admits no goal of its variant's kinds that the arm can
    carry out (the caller draws another scene)."""


def place(rng: random.Random, half: tuple[float, float], taken: Sequence[Footprint],
          area: Sequence[float] = WORKSPACE, margin: float = 0.03, tries: int = 200,
          yaw: Optional[float] = None,
          accept: Optional[Callable[[Footprint], bool]] = None) -> Footprint:
    """A footprint of half extents ``half`` inside ``area``, at least
    ``margin`` from every one in ``taken``; ``yaw`` None draws one.
    ``accept`` may refuse a candidate that passes (the hand would find no
    room to grasp it, say); it is asked only about those that pass."""
    xmin, xmax, ymin, ymax = area
    for _ in range(tries):
        angle = rng.uniform(0.0, math.pi) if yaw is None else yaw
        c, s = abs(math.cos(angle)), abs(math.sin(angle))
        ex, ey = c * half[0] + s * half[1], s * half[0] + c * half[1]
        if xmax - xmin < 2 * ex or ymax - ymin < 2 * ey:
            continue
        x = rng.uniform(xmin + ex, xmax - ex)
        y = rng.uniform(ymin + ey, ymax - ey)
        candidate = Footprint(x, y, half[0], half[1], angle)
        if not footprint_inside(candidate, xmin, xmax, ymin, ymax):
            continue
        grown = candidate.grown(margin / 2)
        if all(not footprints_overlap(grown, t.grown(margin / 2)) for t in taken) \
                and (accept is None or accept(candidate)):
            return candidate
    raise LayoutFailed(f"no room for a {2 * half[0]:.2f} x {2 * half[1]:.2f} m footprint")


# --- the object-arrangement workcell ------------------------------------
#
# A fixed Panda reaches some 0.3 to 0.78 m from its base, less than the whole
# table the camera sees.  Object-arrangement scenes are laid out for an arm
# standing behind them (as the camera sees it), on the table's centre line:
# every item, the shelf board and every container lies in a band of
# distances from that base, so one base reaches the whole scene (the
# executor's mount finds it: every body is in front of it).

#: Where the arm's base is meant to stand (x, y).
ARM_BASE = (-0.62, 0.0)
#: The band of distances from ``ARM_BASE`` that holds every item's centre
#: and every spot a goal may put an item on (inside the arm's reach by a few
#: centimetres each way, for a base a little off ``ARM_BASE``).
REACH = (0.33, 0.74)
#: Where object-arrangement bodies may stand (xmin, xmax, ymin, ymax): in
#: front of the arm's base (by the room its foot needs) and in the camera's
#: view; the band above cuts it down further.
TABLE = (ARM_BASE[0] + 0.13, 0.14, -0.5, 0.5)


def in_reach(x: float, y: float, band: tuple[float, float] = REACH) -> bool:
    """(x, y) lies in ``band`` around the arm's base."""
    return band[0] <= math.dist((x, y), ARM_BASE) <= band[1]


def shadow(foot: Footprint, height: float) -> Footprint:
    """The part of the table top behind a body of ``height`` on ``foot``
    that the body hides from the scene camera: a strip beyond the body, away
    from the camera, as wide as the body and as long as the shadow its top
    casts from the camera's eye.  Whatever lies there shows in pieces (a
    knife behind a mug shows as two short black things) or not at all."""
    from .render import EYE

    dx, dy = foot.cx - EYE[0], foot.cy - EYE[1]
    away = math.hypot(dx, dy) or 1.0
    radius = math.hypot(foot.hx, foot.hy)
    length = (away + radius) * height / max(EYE[2] - height, 1e-3) + 0.01
    ux, uy = dx / away, dy / away
    middle = radius + length / 2
    return Footprint(foot.cx + ux * middle, foot.cy + uy * middle, length / 2, radius,
                     math.atan2(uy, ux))
