"""A scene description: what stands where, before pybullet sees it.

A :class:`SceneSpec` is plain data (frozen dataclasses holding tuples), so
the generator can build it with nothing but ``random.Random`` and the world
builder (:mod:`owl2pddl.sim.world`) can turn it into pybullet bodies.  After
settling, the read-back poses give a new spec (:meth:`SceneSpec.moved`),
which is what ``scene.json`` records.

Conventions (the world frame, metres):

* the table top is the plane z = 0; x points away from the camera (the
  camera stands at +x and looks towards -x), y points to the right *as seen
  in the image*; "left" and "right" in instructions and PDDL names are
  always as seen in the image;
* ``size`` is a body's full extent along its own x, y, z axes; cylinders,
  capsules and rings have their axis along local z, so a lying cylinder is
  one whose orientation turns local z into the horizontal;
* ``position`` is the body's centre (the centre of its bounding box in its
  own frame, which is also its centre of mass); ``orientation`` a
  quaternion ``(x, y, z, w)``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Mapping, Optional

#: What a body is made of.  ``box``, ``sphere``, ``cylinder`` and ``capsule``
#: are single primitives; ``ring`` is a cylinder with a hole that ``rod``
#: bodies pass through (a Hanoi disk on its peg); ``open-box`` is a floor and
#: four walls (a container); ``shelf`` a board on four legs; ``region`` a
#: part of the table top with no body of its own (a table area).
SHAPES = ("box", "sphere", "cylinder", "capsule", "ring", "rod", "open-box", "shelf", "region")

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]
IDENTITY: Quat = (0.0, 0.0, 0.0, 1.0)


@dataclass(frozen=True)
class Body:
    """One thing in the scene.  ``name`` is its PDDL object name, ``cls`` its
    PDDL type (the domain's vocabulary), ``colour`` a palette name.
    ``mass`` 0 makes it static (a fixture); ``bounds`` is set for regions
    only: ``(xmin, xmax, ymin, ymax)``."""

    name: str
    cls: str
    shape: str
    size: Vec3
    position: Vec3
    orientation: Quat = IDENTITY
    colour: str = ""
    mass: float = 0.0
    bounds: Optional[tuple[float, float, float, float]] = None

    def __post_init__(self):
        if self.shape not in SHAPES:
            raise ValueError(f"unknown shape {self.shape!r} of {self.name!r}")

    def to_dict(self, body_id: Optional[int] = None) -> dict:
        doc = {"name": self.name, "class": self.cls, "colour": self.colour,
               "shape": self.shape, "size": _rounded(self.size),
               "position": _rounded(self.position), "orientation": _rounded(self.orientation, 6)}
        if self.bounds is not None:
            doc["bounds"] = _rounded(self.bounds)
        if body_id is not None:
            doc["body"] = body_id
        return doc


@dataclass(frozen=True)
class SceneSpec:
    """A whole scene: movable ``objects`` and static ``fixtures`` (pegs,
    containers, a shelf, table areas).  ``domain``, ``variant`` and ``seed``
    say where it came from."""

    domain: str
    variant: str
    seed: int
    objects: tuple[Body, ...]
    fixtures: tuple[Body, ...] = ()

    def bodies(self) -> tuple[Body, ...]:
        """Fixtures first, then objects: the order the world builds them in."""
        return self.fixtures + self.objects

    def moved(self, poses: Mapping[str, tuple[Vec3, Quat]]) -> "SceneSpec":
        """The same scene with the objects at ``poses`` (name -> pose)."""
        objects = tuple(replace(o, position=tuple(poses[o.name][0]),
                                orientation=tuple(poses[o.name][1]))
                        if o.name in poses else o for o in self.objects)
        return replace(self, objects=objects)


def _rounded(values, digits: int = 4) -> list[float]:
    """Round for the JSON record: 0.1 mm is far below anything the scene
    depends on, and it keeps the file readable and stable."""
    return [round(float(v), digits) + 0.0 for v in values]  # + 0.0: no "-0.0"


# ---------------------------------------------------------------------------
# Small rotations, in plain Python so that a spec needs no pybullet.


def quat_multiply(a: Quat, b: Quat) -> Quat:
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz)


def yaw_quat(yaw: float) -> Quat:
    """A turn by ``yaw`` radians about the vertical."""
    return (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def lying_quat(yaw: float) -> Quat:
    """Turns local z (a cylinder's axis) onto the horizontal, then by ``yaw``
    about the vertical: the axis ends up along (cos yaw, sin yaw, 0)."""
    pitch = (0.0, math.sin(math.pi / 4), 0.0, math.cos(math.pi / 4))
    return quat_multiply(yaw_quat(yaw), pitch)


@dataclass(frozen=True)
class Footprint:
    """A rectangle on the table: centre, half extents and yaw; what the
    layout keeps apart."""

    cx: float
    cy: float
    hx: float
    hy: float
    yaw: float = 0.0

    def corners(self) -> tuple[tuple[float, float], ...]:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return tuple((self.cx + c * dx - s * dy, self.cy + s * dx + c * dy)
                     for dx, dy in ((self.hx, self.hy), (-self.hx, self.hy),
                                    (-self.hx, -self.hy), (self.hx, -self.hy)))

    def grown(self, margin: float) -> "Footprint":
        return replace(self, hx=self.hx + margin, hy=self.hy + margin)


def footprints_overlap(a: Footprint, b: Footprint) -> bool:
    """Separating-axis test for two rectangles."""
    ca, cb = a.corners(), b.corners()
    for yaw in (a.yaw, a.yaw + math.pi / 2, b.yaw, b.yaw + math.pi / 2):
        ax, ay = math.cos(yaw), math.sin(yaw)
        pa = [x * ax + y * ay for x, y in ca]
        pb = [x * ax + y * ay for x, y in cb]
        if max(pa) < min(pb) or max(pb) < min(pa):
            return False
    return True


def footprint_inside(f: Footprint, xmin: float, xmax: float, ymin: float, ymax: float) -> bool:
    return all(xmin <= x <= xmax and ymin <= y <= ymax for x, y in f.corners())



@dataclass(frozen=True)
class Draft:
    """A scene as a builder lays it out, with the facts it means to hold
    once settled (checked against what the settled geometry shows)."""

    spec: SceneSpec
    intended: frozenset
