"""Where a held object can be set down: free spots and the height below.

    area (a rectangle) + the object's footprint + obstacles --free_spots--> (x, y), ...
    (x, y) + footprint --support_height--> z of the highest surface under it

A spot is free when the object's footprint, grown by a small gap,
overlaps no obstacle's footprint (whether the hand fits there too is the
executor's collision check).  Candidates lie on a fixed grid
and are tried nearest-first from a preferred point (ties broken by
coordinates), so the same scene always gives the same spot.

The height under a spot is found with downward rays (the centre and the
four corners of the footprint), so a container's floor, a shelf board, the
top of a stack and the table are found alike.  A ray that hits a body the
object passes through (a Hanoi ring passes through its rod) is cast again
from just below that hit.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Iterator, Sequence

Rect = tuple[float, float, float, float]  # xmin, xmax, ymin, ymax
#: How far inside a table area's bounds an object is set down (m): a round
#: one that rolls a little on release still has its centre in the area.
REGION_INSET = 0.02
Box = tuple[tuple[float, float, float], tuple[float, float, float]]  # AABB lo, hi


@dataclass(frozen=True)
class SpotOptions:
    grid: float = 0.01          # m between candidate centres
    gap: float = 0.01  # m kept free between the object and its neighbours
    max_candidates: int = 20000


def free_spots(area: Rect, size_xy: Sequence[float], obstacles: Iterable[Box],
               prefer: Sequence[float], options: SpotOptions = SpotOptions(),
               allowed=None) -> Iterator[tuple[float, float]]:
    """The free centres for an object ``size_xy`` wide whose whole
    footprint stays in ``area``, nearest ``prefer`` first; ``allowed(x, y)``
    may veto a candidate (out of the arm's reach, say)."""
    hx, hy = size_xy[0] / 2, size_xy[1] / 2
    xmin, xmax, ymin, ymax = area[0] + hx, area[1] - hx, area[2] + hy, area[3] - hy
    if xmin > xmax or ymin > ymax:
        return
    room = options.gap
    boxes = [((lo[0] - room - hx, lo[1] - room - hy), (hi[0] + room + hx, hi[1] + room + hy))
             for lo, hi in obstacles]
    candidates = []
    nx = int(math.floor((xmax - xmin) / options.grid)) + 1
    ny = int(math.floor((ymax - ymin) / options.grid)) + 1
    if nx * ny > options.max_candidates:  # a huge area: a coarser grid
        scale = math.sqrt(nx * ny / options.max_candidates)
        nx, ny = max(1, int(nx / scale)), max(1, int(ny / scale))
    for i in range(nx):
        x = xmin + (xmax - xmin) * (i / (nx - 1) if nx > 1 else 0.5)
        for j in range(ny):
            y = ymin + (ymax - ymin) * (j / (ny - 1) if ny > 1 else 0.5)
            candidates.append(((x - prefer[0]) ** 2 + (y - prefer[1]) ** 2,
                               round(x, 6), round(y, 6)))
    candidates.sort()
    for _, x, y in candidates:
        if any(lo[0] < x < hi[0] and lo[1] < y < hi[1] for lo, hi in boxes):
            continue
        if allowed is not None and not allowed(x, y):
            continue
        yield (x, y)


def support_height(client: int, centre: Sequence[float], size_xy: Sequence[float],
                   from_z: float, passes_through: frozenset[int] = frozenset(),
                   floor: float = 0.0) -> float:
    """The highest surface under a footprint ``size_xy`` centred at
    ``centre``, looking down from ``from_z``; ``floor`` when nothing is hit.
    Bodies in ``passes_through`` are not surfaces."""
    import pybullet as p

    hx, hy = size_xy[0] / 2 * 0.8, size_xy[1] / 2 * 0.8  # corners a little inside the edge
    points = [(centre[0] + dx, centre[1] + dy)
              for dx, dy in ((0, 0), (hx, hy), (-hx, hy), (-hx, -hy), (hx, -hy))]
    best = floor
    for x, y in points:
        top = from_z
        for _ in range(8):
            hit = p.rayTest((x, y, top), (x, y, floor - 0.01), physicsClientId=client)[0]
            if hit[0] < 0:
                break
            z = hit[3][2]
            if hit[0] in passes_through:
                top = z - 1e-4
                continue
            best = max(best, z)
            break
    return best


def rect_of(box: Box, shrink: float = 0.0) -> Rect:
    lo, hi = box
    return (lo[0] + shrink, hi[0] - shrink, lo[1] + shrink, hi[1] - shrink)
