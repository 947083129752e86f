"""Perception: what a detector sees in the camera image.

The interface is here (:mod:`owl2pddl.perceive.base`); the built-in
classical-vision detector and the offline scene grounding live beside it.
"""
from .base import CameraModel, Detection, Detector, Observation, count_by_class

__all__ = ["CameraModel", "Detection", "Detector", "Observation", "count_by_class"]
