"""Colour names for pixels: twelve hues and three greys.

Shading multiplies a surface's colour by a brightness factor; it changes
value (V) but not hue (H) or saturation (S).  So a saturated pixel is named
by its hue alone, the nearest of twelve 30-degree steps, and an unsaturated
one by its brightness: white, silver, grey (the table's) or black.  The
thresholds assume brightness factors between about 0.6 (surfaces turned
away from the light) and 0.95 (surfaces facing it), as the scene camera's
light gives.
"""
from __future__ import annotations

#: Hue names, index i centred on 30 * i degrees.
HUES = ("red", "orange", "yellow", "lime", "green", "mint",
        "cyan", "azure", "blue", "purple", "magenta", "pink")
GREYS = ("white", "silver", "grey", "black")
#: Every name a pixel can get, by its code in :func:`label_pixels`.
NAMES = HUES + GREYS
#: Saturation above which a pixel counts as coloured.
MIN_SATURATION = 0.4
#: Brightness thresholds of the greys: white >= 0.48 > silver >= 0.3 > grey >= 0.13 > black.
GREY_LEVELS = (0.48, 0.3, 0.13)


def label_pixels(rgb):
    """HxWx3 uint8 -> HxW int codes into :data:`NAMES`."""
    import numpy as np

    c = np.asarray(rgb, dtype=np.float64) / 255.0
    r, g, b = c[..., 0], c[..., 1], c[..., 2]
    v = c.max(axis=-1)
    delta = v - c.min(axis=-1)
    s = np.where(v > 0, delta / np.maximum(v, 1e-9), 0.0)
    safe = np.maximum(delta, 1e-9)
    h = np.where(v == r, ((g - b) / safe) % 6,
                 np.where(v == g, (b - r) / safe + 2, (r - g) / safe + 4)) / 6.0
    hue_code = np.rint(h * 12).astype(np.int64) % 12
    white, silver, grey = GREY_LEVELS
    grey_code = np.where(v >= white, 12, np.where(v >= silver, 13, np.where(v >= grey, 14, 15)))
    coloured = (s >= MIN_SATURATION) & (v >= 0.08)
    return np.where(coloured, hue_code, grey_code)


def code_of(name: str) -> int:
    return NAMES.index(name)
