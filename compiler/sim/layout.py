"""Where things go on the table: seeded rejection sampling of footprints.

Every draw comes from the ``random.Random`` passed in, in a fixed order, so
a seed always gives the same layout.  Footprints are kept ``margin`` apart
so that no two objects touch: a detector can then tell them apart in 3D
even when they share a colour.
"""
from __future__ import annotations

import math
import random
from typing import Optional, Sequence

from .spec import Footprint, footprint_inside, footprints_overlap

#: Where objects may stand on the table (xmin, xmax, ymin, ymax), metres:
#: what the scene camera sees whole, the shelf strip at the back excluded.
WORKSPACE = (-0.22, 0.24, -0.42, 0.42)
#: The strip at the back where a shelf stands.
SHELF_STRIP = (-0.44, -0.26)


class LayoutFailed(Exception):
    """No free place was found for a footprint (the caller tries again)."""


def place(rng: random.Random, half: tuple[float, float], taken: Sequence[Footprint],
          area: Sequence[float] = WORKSPACE, margin: float = 0.03, tries: int = 200,
          yaw: Optional[float] = None) -> Footprint:
    """A footprint of half extents ``half`` inside ``area``, at least
    ``margin`` from every one in ``taken``; ``yaw`` None draws one."""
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
        if all(not footprints_overlap(grown, t.grown(margin / 2)) for t in taken):
            return candidate
    raise LayoutFailed(f"no room for a {2 * half[0]:.2f} x {2 * half[1]:.2f} m footprint")
