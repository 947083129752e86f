"""A detector that reports a list of detections given up front.

For a user whose perception runs elsewhere (a ROS node, Grounded-SAM 2 in
another process) and who hands owl2pddl its output as JSON, and for
experiments that fix what the detector saw.  The file is a JSON list of
objects ``{"class": "apple", "label": "red", "position": [x, y, z],
"size": [x, y, z], "score": 0.9}`` (only ``class`` is required), or
``{"detections": [...]}``.
"""
from __future__ import annotations

import json
from pathlib import Path
from typing import Iterable

from ..errors import Owl2PddlError
from .base import Detection, Observation


class ListedDetector:
    name = "listed"

    def __init__(self, detections: Iterable[Detection]):
        self.detections = tuple(detections)

    def detect(self, observation: Observation) -> tuple[Detection, ...]:
        return self.detections

    @classmethod
    def from_file(cls, path: str | Path) -> "ListedDetector":
        where = str(path)
        try:
            doc = json.loads(Path(path).read_text(encoding="utf-8"))
        except OSError as exc:
            raise Owl2PddlError(f"cannot read the detections: {exc.strerror}", where) from None
        except ValueError as exc:
            raise Owl2PddlError(f"the detections are not valid JSON: {exc}", where) from None
        items = doc.get("detections") if isinstance(doc, dict) else doc
        if not isinstance(items, list):
            raise Owl2PddlError("want a JSON list of detections (or {\"detections\": [...]})", where)
        return cls(_detection(item, f"{where}[{i}]") for i, item in enumerate(items))


def _detection(item, where: str) -> Detection:
    if not isinstance(item, dict) or not isinstance(item.get("class"), str) or not item["class"]:
        raise Owl2PddlError('a detection needs a "class" string', where)

    def vector(key):
        value = item.get(key)
        if value is None:
            return None
        if not (isinstance(value, list) and len(value) == 3
                and all(isinstance(x, (int, float)) for x in value)):
            raise Owl2PddlError(f'"{key}" must be a list of three numbers', where)
        return tuple(float(x) for x in value)

    score = item.get("score", 1.0)
    if not isinstance(score, (int, float)) or not 0 <= score <= 1:
        raise Owl2PddlError('"score" must be a number in [0, 1]', where)
    return Detection(item["class"].lower(), str(item.get("label", "")), vector("position"),
                     vector("size"), float(score))
