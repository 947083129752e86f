"""What each class looks like in the simulator: shape, size and colour.

The colours are chosen so that a camera can tell them apart under any
shading: twelve saturated hues 30 degrees apart (shading scales a colour,
it does not turn its hue), and three grey levels for the few things that
have no hue.  The table is a dark grey of its own.  Within one domain no
two classes that look alike share a colour, so a classical detector can
tell them apart by colour first and shape second (see
``owl2pddl.perceive.classical``).

Sizes are chosen for a Franka Panda gripper (at most 8 cm open) and for the
scene camera (about 1.7 mm per pixel on the table).
"""
from __future__ import annotations

import colorsys
from dataclasses import dataclass

#: The twelve hues, in order around the colour wheel (degrees = 30 * index).
HUES = ("red", "orange", "yellow", "lime", "green", "mint",
        "cyan", "azure", "blue", "purple", "magenta", "pink")


def _hue(index: int) -> tuple[float, float, float]:
    return tuple(round(c, 4) for c in colorsys.hsv_to_rgb(index / 12, 0.85, 0.9))


#: Palette name -> RGB albedo in [0, 1].
PALETTE: dict[str, tuple[float, float, float]] = {
    **{name: _hue(i) for i, name in enumerate(HUES)},
    "white": (0.95, 0.95, 0.95),
    "silver": (0.42, 0.42, 0.42),
    "black": (0.1, 0.1, 0.1),
}

TABLE_COLOUR = (0.28, 0.28, 0.3)
#: The table top: centre and full size.  It is larger than the camera's view,
#: so every pixel shows the table or something on it.
TABLE_CENTRE = (-0.25, 0.0)
TABLE_SIZE = (2.4, 2.6, 0.05)


@dataclass(frozen=True)
class Look:
    """How a class is built: a shape from ``spec.SHAPES``, its full size in
    its own frame, its colour, and whether it lies on its side (cylinders
    and capsules only)."""

    shape: str
    size: tuple[float, float, float]
    colour: str = ""
    lying: bool = False


# --- blocksworld -----------------------------------------------------------

BLOCK_EDGE = 0.045
BLOCK = Look("box", (BLOCK_EDGE, BLOCK_EDGE, BLOCK_EDGE))
BLOCK_MASS = 0.1

# --- hanoi -----------------------------------------------------------------

DISK_THICKNESS = 0.02
DISK_MIN_RADIUS = 0.02
DISK_RADIUS_STEP = 0.007
DISK_MASS = 0.08
PEG = Look("rod", (0.012, 0.012, 0.2), "white")


def disk_radius(rank: int) -> float:
    """The radius of the ``rank``-th smallest disk (rank 0 is the smallest)."""
    return DISK_MIN_RADIUS + DISK_RADIUS_STEP * rank


# --- object-arrangement ----------------------------------------------------

#: Items, by PDDL type.  Long items lie on their side; containers are open
#: boxes; the shelf is a board on legs standing on the table.
ITEMS: dict[str, Look] = {
    "apple": Look("sphere", (0.072, 0.072, 0.072), "red"),
    "tomato": Look("sphere", (0.05, 0.05, 0.05), "red"),
    "orange": Look("sphere", (0.074, 0.074, 0.074), "orange"),
    "pear": Look("sphere", (0.066, 0.066, 0.066), "lime"),
    "lemon": Look("capsule", (0.052, 0.052, 0.085), "yellow", lying=True),
    "banana": Look("box", (0.17, 0.036, 0.032), "yellow"),
    "carrot": Look("cylinder", (0.028, 0.028, 0.14), "orange", lying=True),
    "cucumber": Look("cylinder", (0.044, 0.044, 0.17), "green", lying=True),
    "fork": Look("box", (0.17, 0.026, 0.008), "azure"),
    "knife": Look("box", (0.19, 0.022, 0.008), "black"),
    "spoon": Look("box", (0.15, 0.034, 0.008), "purple"),
    "plate": Look("cylinder", (0.15, 0.15, 0.015), "white"),
    "cup": Look("cylinder", (0.066, 0.066, 0.06), "pink"),
    "mug": Look("cylinder", (0.076, 0.076, 0.095), "cyan"),
}
ITEM_MASS = 0.1

CONTAINERS: dict[str, Look] = {
    "bowl": Look("open-box", (0.22, 0.22, 0.05), "blue"),
    "basket": Look("open-box", (0.26, 0.2, 0.06), "magenta"),
    "box": Look("open-box", (0.24, 0.22, 0.07), "mint"),
}
#: Floor and wall thickness of an open box.
WALL = 0.01

#: The shelf: depth (x), width (y), height of its top; a board on four legs,
#: short enough to stand wholly within the arm's reach among the items.
SHELF = Look("shelf", (0.18, 0.4, 0.13), "silver")
SHELF_BOARD = 0.015
