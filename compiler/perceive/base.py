"""The detector interface (step 3.2 of the PlanOwl pipeline).

A detector takes an :class:`Observation` (an RGB image, optionally depth,
segmentation and the camera model) and returns :class:`Detection` records.
``cls`` names an ontology class in the domain's vocabulary, lower-case as
PDDL spells types (``block``, ``apple``, ``bowl``); the problem checks
compare the objects a problem declares per class with
:func:`count_by_class` of the detections, resolving subclasses through the
KB's class hierarchy.

Plug-in detectors (Grounded-SAM 2 and the like) implement the same
protocol; nothing here imports numpy at module import time.
"""
from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from typing import Any, Iterable, Mapping, Optional, Protocol, runtime_checkable


@dataclass(frozen=True)
class CameraModel:
    """A pinhole camera: image size, vertical field of view, near/far planes,
    and the 4x4 view and projection matrices as pybullet returns them
    (column-major, 16 floats each)."""

    width: int
    height: int
    fov_deg: float
    near: float
    far: float
    view_matrix: tuple[float, ...]
    projection_matrix: tuple[float, ...]

    def to_dict(self) -> dict:
        return {"width": self.width, "height": self.height, "fov_deg": self.fov_deg,
                "near": self.near, "far": self.far, "view_matrix": list(self.view_matrix),
                "projection_matrix": list(self.projection_matrix)}

    @classmethod
    def from_dict(cls, doc: Mapping[str, Any]) -> "CameraModel":
        return cls(int(doc["width"]), int(doc["height"]), float(doc["fov_deg"]),
                   float(doc["near"]), float(doc["far"]),
                   tuple(float(x) for x in doc["view_matrix"]),
                   tuple(float(x) for x in doc["projection_matrix"]))


@dataclass(frozen=True)
class Observation:
    """One camera frame.  ``rgb`` is an HxWx3 uint8 array; ``depth`` an HxW
    float array of metres (or None); ``segmentation`` an HxW int array of
    body ids (or None: a real camera has none)."""

    rgb: Any
    depth: Any = None
    segmentation: Any = None
    camera: Optional[CameraModel] = None


@dataclass(frozen=True)
class Detection:
    """One object seen: its class, an instance label where the detector can
    tell one (a colour, say), its 3D position in the world frame (metres) and
    its axis-aligned size where estimated, and a confidence in [0, 1]."""

    cls: str
    label: str = ""
    position: Optional[tuple[float, float, float]] = None
    size: Optional[tuple[float, float, float]] = None
    score: float = 1.0
    attributes: Mapping[str, Any] = field(default_factory=dict, compare=False, hash=False)


@runtime_checkable
class Detector(Protocol):
    name: str

    def detect(self, observation: Observation) -> tuple[Detection, ...]:
        """Every object seen in ``observation``, in a deterministic order."""


# A detector may also define ``for_domain(domain) -> Detector``: the same
# detector told the domain's vocabulary (its types), so that it looks for
# those classes only.  The pipeline calls it, where it exists, once the
# domain is known.


def count_by_class(detections: Iterable[Detection]) -> dict[str, int]:
    """How many objects of each class were seen, sorted by class."""
    counts = Counter(d.cls for d in detections)
    return dict(sorted(counts.items()))
