"""The table as a grouped bar chart (PNG), drawn with PIL.

    Table --to_png--> PNG bytes

One group of bars per row (domain/variant), one bar per metric of
``PLOTTED`` (the paper's five, then F_plan_gt and equivalence), on a 0-100
axis.  matplotlib is not a dependency; PIL is.  The same table gives the
same bytes: fixed sizes, colours and font, and PNG written without
timestamps or other metadata.
"""
from __future__ import annotations

import io

from .report import COLUMNS, Table

PLOTTED = ("f1_objects", "f1_init", "f1_goal", "f_plan", "f_syn", "f_plan_gt", "equivalence")
# Colour-blind-safe palette (Okabe-Ito), one colour per plotted metric.
PALETTE = ((0, 114, 178), (86, 180, 233), (0, 158, 115), (230, 159, 0), (240, 228, 66),
           (213, 94, 0), (204, 121, 167))
BAR, GAP, PLOT_H = 12, 22, 300
LEFT, RIGHT, TOP, BOTTOM = 48, 16, 56, 56


def to_png(t: Table) -> bytes:
    from PIL import Image, ImageDraw, ImageFont

    font = ImageFont.load_default()
    index = {k: i for i, (k, _) in enumerate(COLUMNS)}
    headings = dict(COLUMNS)
    group_w = BAR * len(PLOTTED) + GAP
    width = max(LEFT + group_w * max(len(t.rows), 1) + RIGHT, 640)
    height = TOP + PLOT_H + BOTTOM
    image = Image.new("RGB", (width, height), "white")
    draw = ImageDraw.Draw(image)
    base = TOP + PLOT_H
    for tick in range(0, 101, 20):  # axis and grid
        y = base - tick * PLOT_H // 100
        draw.line([(LEFT, y), (width - RIGHT, y)], fill=(225, 225, 225))
        draw.text((LEFT - 6, y), str(tick), fill="black", font=font, anchor="rm")
    draw.line([(LEFT, TOP), (LEFT, base)], fill="black")
    for g, row in enumerate(t.rows):
        x0 = LEFT + GAP // 2 + g * group_w
        for b, key in enumerate(PLOTTED):
            value = row.values[index[key]]
            if value is None:
                continue
            top = base - round(value * PLOT_H / 100)
            x = x0 + b * BAR
            draw.rectangle([(x, top), (x + BAR - 2, base)], fill=PALETTE[b])
        centre = x0 + BAR * len(PLOTTED) // 2
        draw.text((centre, base + 6), row.domain, fill="black", font=font, anchor="ma")
        draw.text((centre, base + 22), row.variant, fill=(90, 90, 90), font=font, anchor="ma")
    x = LEFT
    for b, key in enumerate(PLOTTED):  # legend, one line across the top
        draw.rectangle([(x, 14), (x + 10, 24)], fill=PALETTE[b])
        draw.text((x + 14, 19), headings[key], fill="black", font=font, anchor="lm")
        x += 20 + round(draw.textlength(headings[key], font=font))
    draw.text((LEFT, TOP - 16), "solution quality (%)", fill=(90, 90, 90), font=font, anchor="lm")
    buf = io.BytesIO()
    image.save(buf, format="PNG", optimize=False, compress_level=9)
    return buf.getvalue()
