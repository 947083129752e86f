"""The classical-vision detector: colour and shape segmentation, no learning.

    rgb --colour.label_pixels--> a colour name per pixel
    depth + camera --cloud.backproject--> a 3D point per pixel
    points above the table plane, one colour at a time --voxel_components--> clusters
    cluster --shapes.cost over the models of that colour--> best model
    model + cluster --shapes.explain*--> Detection(s) with 3D positions

It reads only what a real RGB-D camera gives: the colour image, the depth
image and the camera's calibration.  It never looks at a segmentation mask
or at the scene description.  What it knows is the *object models* of
:data:`MODELS`: each class's colours, kind of shape and nominal size (the
kit of objects it is set up for, as any classical detector is).

Stacks are split with depth: a block cluster as tall as three blocks is
three blocks, a Hanoi column is cut into disk-thick slices around its
peg, each slice getting the radius the points show.  Pass ``classes`` (a
domain's type names) to consider only those models: colour alone then
tells most classes apart, shape and size the rest (an apple from a
tomato, an orange from a carrot, a lemon from a banana).  With every model
at once it is a best effort: shape alone has to tell a block from a piece
of fruit, and a cup looks much like three disks.

Without depth or a camera model the detector still finds and names
objects by colour in the image (one per colour blob; stacks of one colour
count once) and gives no positions.
"""
from __future__ import annotations

import math

from dataclasses import dataclass
from typing import Iterable, Optional

from .base import Detection, Observation
from .colour import HUES, NAMES, label_pixels
from .shapes import Cluster, Model, cost, explain, explain_cubes, explain_rings

#: The object kit.  Sizes: (length, width, height) as the object stands or
#: lies; rings: (smallest diameter, largest diameter, thickness).
MODELS: tuple[Model, ...] = (
    Model("block", HUES, "cube", (0.045, 0.045, 0.045)),
    Model("disk", HUES, "ring", (0.04, 0.14, 0.02)),
    Model("peg", ("white",), "rod", (0.012, 0.012, 0.2)),
    Model("apple", ("red",), "sphere", (0.072, 0.072, 0.072)),
    Model("tomato", ("red",), "sphere", (0.05, 0.05, 0.05)),
    Model("orange", ("orange",), "sphere", (0.074, 0.074, 0.074)),
    Model("pear", ("lime",), "sphere", (0.066, 0.066, 0.066)),
    Model("lemon", ("yellow",), "long", (0.085, 0.052, 0.052)),
    Model("banana", ("yellow",), "long", (0.17, 0.036, 0.032)),
    Model("carrot", ("orange",), "long", (0.14, 0.028, 0.028)),
    Model("cucumber", ("green",), "long", (0.17, 0.044, 0.044)),
    Model("fork", ("azure",), "long", (0.17, 0.026, 0.008)),
    Model("knife", ("black",), "long", (0.19, 0.022, 0.008)),
    Model("spoon", ("purple",), "long", (0.15, 0.034, 0.008)),
    Model("plate", ("white",), "upright", (0.15, 0.15, 0.015)),
    Model("cup", ("pink",), "upright", (0.066, 0.066, 0.06)),
    Model("mug", ("cyan",), "upright", (0.076, 0.076, 0.095)),
    Model("bowl", ("blue",), "container", (0.22, 0.22, 0.05)),
    Model("basket", ("magenta",), "container", (0.26, 0.2, 0.06)),
    Model("box", ("mint",), "container", (0.24, 0.22, 0.07)),
    Model("shelf", ("silver",), "shelf", (0.18, 0.7, 0.13)),
)


@dataclass(frozen=True)
class DetectorOptions:
    """Thresholds: how far above the table a point must be to count as an
    object (m), the voxel size that decides what touches (m), and the least
    number of pixels a cluster needs."""

    above: float = 0.003
    voxel: float = 0.006
    min_pixels: int = 25


class ClassicalDetector:
    """Colour and shape segmentation over RGB (and depth, when given)."""

    name = "classical"

    def __init__(self, classes: Optional[Iterable[str]] = None,
                 models: tuple[Model, ...] = MODELS, options: DetectorOptions = DetectorOptions()):
        wanted = None if classes is None else set(classes)
        self.models = tuple(m for m in models if wanted is None or m.cls in wanted)
        self.options = options

    def for_domain(self, domain) -> "ClassicalDetector":
        """This detector told the domain's classes (its types): it then
        looks only for those, which is what makes its counts exact."""
        return ClassicalDetector([t.name.lower() for t in domain.types], MODELS, self.options)

    def detect(self, observation: Observation) -> tuple[Detection, ...]:
        if observation.depth is None or observation.camera is None:
            found = self._detect_2d(observation.rgb)
        else:
            found = self._detect_3d(observation)
        return tuple(sorted(found, key=_order))

    # -- with depth: 3D clusters ------------------------------------------

    def _detect_3d(self, observation: Observation) -> list[Detection]:
        import numpy as np

        from .cloud import backproject, support_height

        camera = observation.camera
        depth = np.asarray(observation.depth, dtype=np.float64)
        points = backproject(depth, camera)
        valid = np.isfinite(depth) & (depth < camera.far * 0.999) & (depth > camera.near)
        z0 = support_height(points[..., 2], valid)
        foreground = valid & (points[..., 2] > z0 + self.options.above)
        codes = label_pixels(observation.rgb)
        clusters = self._clusters(points, codes, foreground)
        # Pegs first: a disk is only a disk where a peg passes through it.
        rods = [m for m in self.models if m.kind == "rod"]
        axes = [d.position[:2] for c in clusters for m in rods if c.colour in m.colours
                and self._best(c, z0, None) is m for d in explain(c, m, z0)]
        assigned: dict[Model, list[Cluster]] = {}
        for cluster in clusters:
            assigned.setdefault(self._best(cluster, z0, axes), []).append(cluster)
        return self._explain(assigned, z0)

    def _best(self, cluster: Cluster, z0: float, axes) -> Model:
        candidates = [m for m in self.models if cluster.colour in m.colours]
        return min(candidates, key=lambda m: cost(cluster, m, z0, axes))

    def _clusters(self, points, codes, foreground) -> list[Cluster]:
        from .cloud import voxel_components

        colours = {c for m in self.models for c in m.colours}
        out = []
        for code, name in enumerate(NAMES):
            if name not in colours:
                continue
            mask = foreground & (codes == code)
            if mask.sum() < self.options.min_pixels:
                continue
            pts = points[mask]
            labels = voxel_components(pts, self.options.voxel)
            for k in range(int(labels.max()) + 1 if len(labels) else 0):
                members = pts[labels == k]
                if len(members) >= self.options.min_pixels:
                    out.append(Cluster(name, members))
        return out

    def _explain(self, assigned: dict, z0: float) -> list[Detection]:
        out: list[Detection] = []
        rods = [m for m in assigned if m.kind == "rod"]
        for model in rods:
            for cluster in assigned[model]:
                out += explain(cluster, model, z0)
        axes = [d.position[:2] for d in out]
        for model, clusters in sorted(assigned.items(), key=lambda mc: mc[0].cls):
            if model.kind == "rod":
                continue
            if model.kind == "cube":
                out += explain_cubes(_merged(clusters, model, level=True), model, z0)
            elif model.kind == "ring":
                for cluster in clusters:
                    out += explain_rings(cluster, model, z0, axes)
            elif model.kind in ("container", "shelf"):
                for cluster in _merged(clusters, model):
                    out += explain(cluster, model, z0)
            else:
                for cluster in clusters:
                    out += explain(cluster, model, z0)
        return out

    # -- without depth: colour blobs in the image --------------------------

    def _detect_2d(self, rgb) -> list[Detection]:
        import numpy as np

        from .cloud import image_components

        codes = label_pixels(rgb)
        background = np.bincount(codes.reshape(-1)).argmax()  # the table's colour
        out = []
        for code, name in enumerate(NAMES):
            candidates = [m for m in self.models if name in m.colours]
            if code == background or not candidates:
                continue
            labels = image_components(codes == code)
            sizes = np.bincount(labels[labels >= 0].reshape(-1)) if (labels >= 0).any() else []
            for k, size in enumerate(sizes):
                if size >= self.options.min_pixels:
                    out.append(Detection(candidates[0].cls, name, None, None, 0.5,
                                         {"pixels": int(size)}))
        return out


def _merged(clusters: list[Cluster], model: Model, level: bool = False) -> list[Cluster]:
    """Pieces of one body that something in front of it cut apart, joined
    again: pieces join while together they still fit the model's footprint
    (with a fifth to spare) or, with ``level``, while they are of one
    colour, their heights overlap and together they are no wider than the
    top's diagonal (the two sides of a block that the block on top of it
    half hides; two blocks of one colour in one column stay two)."""
    import numpy as np

    limit = sorted(model.size[:2], reverse=True)
    groups: list[Cluster] = []
    for cluster in sorted(clusters, key=lambda c: (-len(c.points), c.colour)):
        for i, group in enumerate(groups):
            if level and (group.colour != cluster.colour
                          or min(group.z_top, cluster.z_top) <= max(group.z_bot, cluster.z_bot)):
                continue
            joined = Cluster(group.colour, np.concatenate([group.points, cluster.points]))
            if level:  # two faces of a block make an L: no wider than its top's diagonal
                fits = _width(joined.points) <= 1.1 * math.hypot(*limit)
            else:
                _, _, lw = joined.footprint()
                fits = all(m <= 1.2 * n for m, n in zip(sorted(lw, reverse=True), limit))
            if fits:
                groups[i] = joined
                break
        else:
            groups.append(cluster)
    return groups


def _width(points) -> float:
    """The largest horizontal extent of ``points`` over directions 2 degrees
    apart (their diameter, to within a twentieth of a percent)."""
    import numpy as np

    angles = np.radians(np.arange(0, 180, 2))
    along = points[:, :2] @ np.stack([np.cos(angles), np.sin(angles)])
    return float((along.max(axis=0) - along.min(axis=0)).max())


def _order(d: Detection):
    pos = d.position or (0.0, 0.0, 0.0)
    return (d.cls, d.label, round(pos[1], 3), round(pos[0], 3), round(pos[2], 3))
