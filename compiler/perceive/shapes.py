"""Shape models for the classical detector: how well a cluster of points
fits a kind of object, and the objects it then holds.

A *cluster* is a group of 3D points of one colour that touch (see
``cloud.voxel_components``).  A *model* says what a class looks like: its
colours, its kind of shape and its nominal size.  For each kind there is a
cost (how badly the cluster fits; 0 is perfect) and an explanation (the
objects the cluster is, with their positions):

    cube       a block; a cluster as tall as k blocks is k stacked blocks
    ring       a Hanoi disk; a cluster k disks tall is split into k slices
               around the peg's axis, each with its own radius
    rod        a peg: a thin vertical cylinder standing on the table
    sphere     fruit: a least-squares sphere through the points
    long       an elongated thing lying down (banana, carrot, cutlery)
    upright    a cylinder standing up (plate, cup, mug): its top face
    container  an open box: its rim
    shelf      a board on legs: its top

Positions are the centre of the object, in the world frame; heights that
the camera cannot see (the hidden bottom of an object in a container) come
from the model's nominal size.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from .base import Detection
from .cloud import box_extents, fit_circle, fit_circle_radius, fit_sphere

KINDS = ("cube", "ring", "rod", "sphere", "long", "upright", "container", "shelf")
#: How deep below a cluster's top its "top band" reaches (m).
BAND = 0.006


@dataclass(frozen=True)
class Model:
    """What a class looks like.  ``size`` is (length, width, height) as the
    object stands or lies, metres; for rings, (smallest, largest diameter,
    thickness)."""

    cls: str
    colours: tuple[str, ...]
    kind: str
    size: tuple[float, float, float]


@dataclass
class Cluster:
    """Points of one colour that touch.  Heights are percentiles so that a
    stray pixel does not move them."""

    colour: str
    points: Any
    pixels: int = 0
    z_top: float = field(init=False)
    z_bot: float = field(init=False)

    def __post_init__(self):
        import numpy as np

        z = self.points[:, 2]
        self.z_top = float(np.percentile(z, 99))
        self.z_bot = float(np.percentile(z, 1))
        self.pixels = self.pixels or len(self.points)

    def top(self, band: float = BAND):
        return self.points[self.points[:, 2] >= self.z_top - band]

    def roundness(self, band: float = BAND) -> float:
        """How much bigger the top band's bounding box grows when turned by
        45 degrees from its tightest fit: about 1 for a disc, 2 for a
        square (whose diagonal then spans it)."""
        import numpy as np

        xy = self.top(band)[:, :2]
        _, yaw, (a, b) = box_extents(xy)
        turn = yaw + math.pi / 4
        u = xy @ np.array([math.cos(turn), math.sin(turn)])
        v = xy @ np.array([-math.sin(turn), math.cos(turn)])
        (u0, u1), (v0, v1) = np.percentile(u, [1, 99]), np.percentile(v, [1, 99])
        return float((u1 - u0) * (v1 - v0) / max(a * b, 1e-8))

    def footprint(self, band: float | None = None):
        """(centre xy, yaw, (length, width)) of all points or the top band."""
        pts = self.points if band is None else self.top(band)
        return box_extents(pts[:, :2])


def _log_ratio(measured: float, nominal: float) -> float:
    return abs(math.log(max(measured, 1e-4) / max(nominal, 1e-4)))


def _pair_cost(lw: tuple[float, float], nominal: tuple[float, float], weight: float = 1.0) -> float:
    (l, w), (nl, nw) = sorted(lw, reverse=True), sorted(nominal, reverse=True)
    return _log_ratio(l, nl) + weight * _log_ratio(w, nw)


def cost(cluster: Cluster, model: Model, z0: float, axes=None) -> float:
    """How badly ``cluster`` fits ``model`` (0: as drawn).  ``axes``, the
    pegs' positions when known, lets a ring (a disk) fit only where a peg
    passes through it."""
    l, w, h = model.size
    if model.kind == "cube":
        _, _, lw = cluster.footprint(BAND)
        square = 0.0 if cluster.roundness() > 1.5 else 1.0
        return _pair_cost(lw, (l, w)) + square + _off_grid(cluster, h, z0)
    if model.kind == "ring":
        _, _, (a, b) = cluster.footprint()
        wide = 0.0 if l * 0.8 <= max(a, b) <= w * 1.2 else 1.0
        round_ = 0.0 if cluster.roundness() < 1.3 else 1.0
        threaded = 0.0 if axes is None or _near_axis(cluster, axes, w) else 1.0
        return wide + round_ + threaded + _off_grid(cluster, h, z0)
    if model.kind == "rod":
        _, _, lw = cluster.footprint()
        return _log_ratio(min(lw), l) * 0.5 + (0.0 if cluster.z_top - z0 > 0.03 else 1.0)
    if model.kind == "sphere":
        if len(cluster.points) < 8:
            return 10.0
        _, r, residual = fit_sphere(cluster.points)
        return _log_ratio(2 * r, l) + residual / max(r, 1e-3)
    if model.kind in ("long", "container", "shelf"):
        _, _, lw = cluster.footprint()
        return _pair_cost(lw, (l, w), 0.5 if model.kind == "long" else 1.0)
    if model.kind == "upright":
        _, _, lw = cluster.footprint(BAND)
        return _pair_cost(lw, (l, w)) + (0.0 if cluster.roundness() < 1.3 else 1.0)
    raise ValueError(f"unknown shape kind {model.kind!r}")


def _off_grid(cluster: Cluster, unit: float, z0: float) -> float:
    """How far the cluster's height is from a whole number of ``unit``-tall
    layers resting on the table or on other layers (0 to 0.5)."""
    base = z0 + unit * round((cluster.z_bot - z0) / unit)
    layers = (cluster.z_top - base) / unit
    return abs(layers - max(1, round(layers)))


def _score(c: float) -> float:
    return round(max(0.05, min(1.0, 1.0 - c)), 3)


def _round(v) -> tuple[float, ...]:
    return tuple(round(float(x), 4) + 0.0 for x in v)


def explain(cluster: Cluster, model: Model, z0: float) -> list[Detection]:
    """The objects a (non-stacking) cluster is: rod, sphere, long, upright,
    container, shelf."""
    l, w, h = model.size
    c = cost(cluster, model, z0)
    if model.kind == "rod":
        x, y = fit_circle_radius(cluster.points[:, :2], l / 2)
        tall = cluster.z_top - z0
        return [Detection(model.cls, cluster.colour, _round((x, y, z0 + tall / 2)),
                          _round((l, w, tall)), _score(c))]
    if model.kind == "sphere":
        centre, r, _ = fit_sphere(cluster.points)
        return [Detection(model.cls, cluster.colour, _round(centre), _round((2 * r,) * 3),
                          _score(c))]
    if model.kind in ("long", "container", "shelf"):
        centre, yaw, (a, b) = cluster.footprint(None if model.kind == "long" else 0.008)
        return [Detection(model.cls, cluster.colour, _round((*centre, cluster.z_top - h / 2)),
                          _round((*_axis_aligned(a, b, yaw), h)), _score(c),
                          {"length": round(a, 4), "width": round(b, 4), "yaw": round(yaw, 3)})]
    if model.kind == "upright":
        top = cluster.top()
        x, y, r = fit_circle(top[:, :2]) if len(top) >= 8 else (*top[:, :2].mean(axis=0), l / 2)
        if abs(2 * r - l) > 0.3 * l:  # a poor circle: fall back to the face's centre
            x, y = top[:, :2].mean(axis=0)
        return [Detection(model.cls, cluster.colour, _round((x, y, cluster.z_top - h / 2)),
                          _round((l, w, h)), _score(c))]
    raise ValueError(f"{model.kind} clusters are explained together, not one by one")


def _axis_aligned(length: float, width: float, yaw: float) -> tuple[float, float]:
    """World x and y extents of a ``length`` x ``width`` rectangle turned by ``yaw``."""
    c, s = abs(math.cos(yaw)), abs(math.sin(yaw))
    return c * length + s * width, s * length + c * width


def explain_rings(cluster: Cluster, model: Model, z0: float, axes: list) -> list[Detection]:
    """A cluster of disk points, split into disks of the model's thickness
    around its axis (a peg's, or a fitted circle's centre), bottom first."""
    import numpy as np

    t = model.size[2]
    x, y = _axis(cluster, axes, model.size[1])
    if math.hypot(*(cluster.footprint()[0] - (x, y))) > model.size[1]:
        return []  # no circle fits the points: not a disk after all
    base = z0 + t * round((cluster.z_bot - z0) / t)
    count = max(1, round((cluster.z_top - base) / t))
    pts = cluster.points
    radial = np.hypot(pts[:, 0] - x, pts[:, 1] - y)
    out = []
    for i in range(count):
        lo, hi = base + i * t, base + (i + 1) * t
        # The side only: at a slice's ends lie the faces it shares with
        # the disks above and below, as wide as the wider of the two.
        inside = (pts[:, 2] >= lo + 0.2 * t) & (pts[:, 2] <= hi - 0.2 * t)
        r = float(np.percentile(radial[inside], 98)) if inside.sum() >= 5 else float("nan")
        if not math.isfinite(r):
            continue
        fit = abs(((cluster.z_top - base) / t) - count)
        out.append(Detection(model.cls, cluster.colour, _round((x, y, lo + t / 2)),
                             _round((2 * r, 2 * r, t)), _score(fit), {"radius": round(r, 4)}))
    return out


def _near_axis(cluster: Cluster, axes, largest: float):
    """The nearest of ``axes`` within the largest radius of the cluster's
    centre, or None."""
    centre, _, _ = cluster.footprint()
    near = [(math.hypot(ax - centre[0], ay - centre[1]), (ax, ay)) for ax, ay in axes]
    near = [n for n in near if n[0] <= largest / 2]
    return min(near)[1] if near else None


def _axis(cluster: Cluster, axes: list, largest: float) -> tuple[float, float]:
    """The nearest peg axis under the cluster, else a circle through its points."""
    axis = _near_axis(cluster, axes, largest)
    if axis is not None:
        return axis
    cx, cy, _ = fit_circle(cluster.points[:, :2])
    return cx, cy


def explain_cubes(clusters: list[Cluster], model: Model, z0: float) -> list[Detection]:
    """Blocks: each cluster is as many blocks as it is tall; clusters
    stacked over one another share the axis of the column's top face."""
    edge = model.size[2]
    columns: list[tuple[float, float, float]] = []  # (x, y, lowest base so far)
    out = []
    pieces = [piece for cluster in clusters for piece in _side_by_side(cluster, edge)]
    for cluster in sorted(pieces, key=lambda c: (-c.z_top, c.colour, c.footprint()[0][1])):
        if cluster.z_top - cluster.z_bot < edge / 2:  # its top face alone shows: one block
            base = z0 + edge * max(0, round((cluster.z_top - z0) / edge) - 1)
        else:
            base = z0 + edge * round((cluster.z_bot - z0) / edge)
        count = max(1, round((cluster.z_top - base) / edge))
        centre, _, _ = cluster.footprint()
        column = next((i for i, (x, y, b) in enumerate(columns)
                       if math.hypot(x - centre[0], y - centre[1]) < edge
                       and abs(b - (base + count * edge)) < edge / 2), None)
        if column is None:
            (x, y), _, _ = cluster.footprint(BAND)
            columns.append((x, y, base))
        else:
            x, y, _ = columns[column]
            columns[column] = (x, y, base)
        fit = abs((cluster.z_top - base) / edge - count)
        out += [Detection(model.cls, cluster.colour, _round((x, y, base + edge * (i + 0.5))),
                          _round((edge, edge, edge)), _score(fit)) for i in range(count)]
    return out


def _side_by_side(cluster: Cluster, edge: float) -> list[Cluster]:
    """``cluster`` cut into the blocks that stand side by side in it: a
    footprint as many edges long and wide as it holds blocks each way (two
    red blocks touching look like one red slab), cut evenly along its
    rectangle's axes.  A cluster one block wide is itself."""
    import numpy as np

    centre, yaw, (length, width) = cluster.footprint()
    n, m = max(1, round(length / edge)), max(1, round(width / edge))
    if n == m == 1:
        return [cluster]
    xy = cluster.points[:, :2] - centre
    u = xy @ np.array([math.cos(yaw), math.sin(yaw)])
    v = xy @ np.array([-math.sin(yaw), math.cos(yaw)])
    i = np.clip(((u / length + 0.5) * n).astype(int), 0, n - 1)
    j = np.clip(((v / width + 0.5) * m).astype(int), 0, m - 1)
    cells = [cluster.points[(i == a) & (j == b)] for a in range(n) for b in range(m)]
    return [Cluster(cluster.colour, pts) for pts in cells if len(pts)]
