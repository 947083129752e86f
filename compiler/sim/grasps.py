"""Where a top-down parallel gripper can close on an object.

    shape + size + pose --grasp_candidates--> (Grasp, ...) best first | Motion (ungraspable)

The hand points straight down; only its yaw and where it closes vary.

* A box-like footprint (a box, a lying cylinder or capsule) is closed on
  across its narrow side, at its centre first, then shifted along its
  length (a long item next to a container wall can often be taken by its
  other end); a footprint narrow both ways may also be closed on the other
  way round.
* A round footprint (a sphere, an upright cylinder or ring) narrow enough
  for the hand is closed on across its centre at several yaws.  One too
  wide is pinched on a chord near its rim: the inner edge of each finger
  pad meets the rim where the chord is as long as the hand opens, on the
  side facing the arm first, then turned either way, all round the rim
  (a neighbour may leave only the far side free).

Each is also offered 1 and 2 cm higher while the fingertips still reach 1
cm down the object's side: the palm then clears a low wall beside it.
Candidates are plain geometry; the executor keeps the first one at which
the arm touches nothing else (``Panda.check_pose``).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence, Union

from .robot import MAX_GRASP_WIDTH, PALM_ABOVE_TCP, TIP_BELOW_TCP, Motion

#: Half the width of a finger pad along the direction it does not close in.
PAD = 0.012


@dataclass(frozen=True)
class Grasp:
    """Where the hand closes: the TCP position, the hand's yaw (the fingers
    close along the world direction (-sin yaw, cos yaw)), the width the
    fingers close on, and the object's world top z."""

    position: tuple[float, float, float]
    yaw: float
    width: float
    top: float


def grasp_candidates(shape: str, size: Sequence[float], position: Sequence[float],
                     orientation: Sequence[float], bottom: float, top: float,
                     toward: Sequence[float] = (0.0, 0.0)) -> Union[tuple[Grasp, ...], Motion]:
    """Grasps of a body of ``shape`` with full local ``size``, now at
    ``position``/``orientation`` with world ``bottom``/``top`` z, best
    first; ``toward`` is the arm's base.  ``Motion`` (``ungraspable``) when
    the hand is too narrow for it every way."""
    axes = local_axes(orientation)
    up = max(range(3), key=lambda k: (abs(axes[k][2]), -k))
    # Halfway up (at most 2 cm below the top), the palm clear of the top,
    # the fingertips clear of the support.
    z = min(bottom + (top - bottom) / 2, top - 0.02, top - PALM_ABOVE_TCP - 0.004)
    z = max(bottom + TIP_BELOW_TCP + 0.003, z)
    x, y = position[0], position[1]
    if shape == "sphere" or (shape in ("cylinder", "ring", "rod", "capsule") and up == 2):
        return _higher(_round(x, y, z, size[0] / 2, top, toward), top)
    out = []
    extents = sorted((size[k], k) for k in range(3) if k != up)
    for width, k in extents:
        if width > MAX_GRASP_WIDTH:
            continue
        (dx, dy), length = axes[k][:2], extents[-1][0] if k == extents[0][1] else extents[0][0]
        yaw = fold(math.atan2(-dx, dy))
        along = (math.cos(yaw), math.sin(yaw))  # the object's other horizontal axis
        reach = max(0.0, length / 2 - 0.025)
        for shift in (0.0, 0.02, -0.02, 0.04, -0.04, 0.06, -0.06):
            if abs(shift) <= reach:
                out.append(Grasp((x + along[0] * shift, y + along[1] * shift, z), yaw, width, top))
    return _higher(tuple(out), top) if out else ungraspable(extents[0][0])


def _higher(grasps, top: float):
    """The same grasps, then each 1 and 2 cm higher while the fingertips
    still reach 1 cm down the object's side (the palm then clears a low
    wall or a neighbour beside the object)."""
    if isinstance(grasps, Motion):
        return grasps
    out = list(grasps)
    for lift in (0.01, 0.02):
        out += [Grasp((g.position[0], g.position[1], g.position[2] + lift), g.yaw, g.width, g.top)
                for g in grasps if g.position[2] + lift <= top + TIP_BELOW_TCP - 0.01]
    return tuple(out)


def _round(x, y, z, radius, top, toward) -> Union[tuple[Grasp, ...], Motion]:
    if 2 * radius <= MAX_GRASP_WIDTH:
        return tuple(Grasp((x, y, z), fold(math.radians(a)), 2 * radius, top)
                     for a in (0, 90, 45, 135, 30, 60, 120, 150))
    chord = MAX_GRASP_WIDTH - 0.01
    offset = math.sqrt(radius ** 2 - (chord / 2) ** 2) + PAD
    facing = math.atan2(toward[1] - y, toward[0] - x)
    out = []
    for turn in (0, 30, -30, 60, -60, 90, -90, 120, -120, 150, -150, 180):
        a = facing + math.radians(turn)
        ux, uy = math.cos(a), math.sin(a)
        # The fingers close along (-uy, ux), across the offset direction.
        out.append(Grasp((x + ux * offset, y + uy * offset, z), fold(a), chord, top))
    return tuple(out)


def footprint(shape: str, size: Sequence[float], orientation: Sequence[float]):
    """An object's footprint as ``(length, width, heading)``: its extents
    along its two horizontal axes (longest first) and the heading of the
    long one.  A round footprint has heading 0 and equal extents."""
    axes = local_axes(orientation)
    up = max(range(3), key=lambda k: (abs(axes[k][2]), -k))
    if shape == "sphere" or (shape in ("cylinder", "ring", "rod", "capsule") and up == 2):
        return size[0], size[0], 0.0
    (long_, k), (short, _) = sorted(((size[k], k) for k in range(3) if k != up), reverse=True)
    return long_, short, math.atan2(axes[k][1], axes[k][0])


def extent_after(length: float, width: float, heading: float, turn: float) -> tuple[float, float]:
    """The axis-aligned extent (x, y) of a footprint turned by ``turn``."""
    c, s = abs(math.cos(heading + turn)), abs(math.sin(heading + turn))
    return (c * length + s * width, s * length + c * width)


def local_axes(q: Sequence[float]) -> tuple[tuple[float, float, float], ...]:
    """The world directions of a body's local x, y and z axes."""
    x, y, z, w = q
    return ((1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w)),
            (2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w)),
            (2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y)))


def fold(yaw: float) -> float:
    """The hand is symmetric under a half turn: keep its yaw in [-pi/2, pi/2)."""
    return (yaw + math.pi / 2) % math.pi - math.pi / 2


def ungraspable(width: float) -> Motion:
    return Motion(False, "ungraspable",
                  f"the object is {width * 100:.1f} cm across where the hand would close; the "
                  f"open hand takes at most {MAX_GRASP_WIDTH * 100:.1f} cm", "approach",
                  {"width": round(width, 4)})
