"""The fixed scene camera: 640x480 RGB, depth in metres, segmentation.

    World --render--> Frame(rgb uint8 HxWx3, depth float32 HxW m, segmentation int32 HxW)
    Frame --write_frame--> rgb.png, depth.npy, segmentation.npy, camera.json

The camera stands in front of the table (at +x, 60 degrees above the
horizontal) and looks back at the workspace, so the sides of stacked
blocks and disks show as well as their tops.  Rendering uses pybullet's
software ``ER_TINY_RENDERER`` (no display, no GPU) with no shadows and no
specular light: shading then only scales a surface's colour and leaves its
hue alone, which is what lets a detector tell colours apart.

Every output is a pure function of the world: the same world gives the
same PNG bytes (PIL writes no time stamps) and the same arrays.
"""
from __future__ import annotations

import io
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..perceive.base import CameraModel

WIDTH, HEIGHT = 640, 480
FOV_DEG = 42.0
NEAR, FAR = 0.1, 3.0
TARGET = (-0.11, 0.0, 0.0)
DISTANCE = 1.25
PITCH_DEG = 60.0
EYE = (TARGET[0] + DISTANCE * math.cos(math.radians(PITCH_DEG)), 0.0,
       DISTANCE * math.sin(math.radians(PITCH_DEG)))
#: Light from above and behind the camera, a little from the right.
LIGHT = {"lightDirection": [0.6, 0.25, 1.0], "lightColor": [1.0, 1.0, 1.0], "lightDistance": 2.0,
         "shadow": 0, "lightAmbientCoeff": 0.6, "lightDiffuseCoeff": 0.4,
         "lightSpecularCoeff": 0.0}


@dataclass(frozen=True)
class Frame:
    """One rendered image: ``rgb`` HxWx3 uint8, ``depth`` HxW float32
    metres along the optical axis, ``segmentation`` HxW int32 body ids
    (-1 where no body is seen)."""

    rgb: Any
    depth: Any
    segmentation: Any


def scene_camera() -> CameraModel:
    """The fixed camera every scene is rendered from."""
    from .bullet import pybullet

    p = pybullet()

    view = p.computeViewMatrix(list(EYE), list(TARGET), [0.0, 0.0, 1.0])
    projection = p.computeProjectionMatrixFOV(FOV_DEG, WIDTH / HEIGHT, NEAR, FAR)
    return CameraModel(WIDTH, HEIGHT, FOV_DEG, NEAR, FAR, tuple(view), tuple(projection))


def render(world, camera: CameraModel | None = None) -> Frame:
    """What ``camera`` (default: the scene camera) sees of ``world``."""
    import numpy as np
    import pybullet as p

    camera = camera or scene_camera()
    _, _, rgba, buffer, seg = p.getCameraImage(
        camera.width, camera.height, list(camera.view_matrix), list(camera.projection_matrix),
        renderer=p.ER_TINY_RENDERER, physicsClientId=world.client, **LIGHT)
    shape = (camera.height, camera.width)
    rgb = np.ascontiguousarray(np.reshape(np.asarray(rgba, dtype=np.uint8), (*shape, 4))[:, :, :3])
    depth = depth_metres(np.reshape(np.asarray(buffer, dtype=np.float64), shape), camera)
    segmentation = np.reshape(np.asarray(seg, dtype=np.int32), shape)
    return Frame(rgb, depth.astype(np.float32), segmentation)


def depth_metres(buffer, camera: CameraModel):
    """OpenGL depth-buffer values in [0, 1] -> distance along the optical
    axis in metres."""
    near, far = camera.near, camera.far
    return far * near / (far - (far - near) * buffer)


def png_bytes(rgb) -> bytes:
    """The RGB image as PNG, byte for byte the same for the same pixels."""
    from PIL import Image

    out = io.BytesIO()
    Image.fromarray(rgb, mode="RGB").save(out, format="PNG", optimize=False, compress_level=6)
    return out.getvalue()


def npy_bytes(array) -> bytes:
    import numpy as np

    out = io.BytesIO()
    np.save(out, array, allow_pickle=False)
    return out.getvalue()


def camera_json(camera: CameraModel) -> str:
    return json.dumps(camera.to_dict(), indent=1) + "\n"


def write_frame(folder: str | Path, frame: Frame, camera: CameraModel) -> list[Path]:
    """rgb.png, depth.npy, segmentation.npy and camera.json in ``folder``."""
    from ..fsutil import atomic_write_bytes, atomic_write_text

    folder = Path(folder)
    written = {"rgb.png": png_bytes(frame.rgb), "depth.npy": npy_bytes(frame.depth),
               "segmentation.npy": npy_bytes(frame.segmentation)}
    for name, data in written.items():
        atomic_write_bytes(folder / name, data)
    atomic_write_text(folder / "camera.json", camera_json(camera))
    return [folder / name for name in (*written, "camera.json")]


def project(camera: CameraModel, points):
    """World points (N x 3) -> pixel coordinates (N x 2: column, row) and
    their depth along the optical axis (N)."""
    import numpy as np

    view = np.asarray(camera.view_matrix, dtype=np.float64).reshape(4, 4).T
    proj = np.asarray(camera.projection_matrix, dtype=np.float64).reshape(4, 4).T
    pts = np.c_[np.asarray(points, dtype=np.float64), np.ones(len(points))]
    eye = pts @ view.T
    clip = eye @ proj.T
    ndc = clip[:, :3] / clip[:, 3:4]
    cols = (ndc[:, 0] + 1) / 2 * camera.width
    rows = (1 - ndc[:, 1]) / 2 * camera.height
    return np.c_[cols, rows], -eye[:, 2]
