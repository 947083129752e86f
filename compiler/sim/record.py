"""An animated GIF of an execution, from the scene camera.

    every ``every``-th simulation step --render (scene camera, scaled)--> frame
    frames --save--> GIF (PIL, fixed palette per frame, no timestamps)

The view is the scene camera's (:func:`owl2pddl.sim.render.scene_camera`);
only the image size may be smaller, with the same field of view, so a
frame costs less.  The software renderer and PIL's GIF writer are both
deterministic: the same execution gives the same bytes.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any


@dataclass(frozen=True)
class RecordOptions:
    every: int = 48              # simulation steps between frames (0.2 s at 240 Hz)
    width: int = 320
    height: int = 240
    frame_ms: int = 100          # GIF frame duration
    max_frames: int = 600


class Recorder:
    """Collects frames of ``world`` from the scene camera; ``tick`` is the
    arm's step hook."""

    def __init__(self, world, options: RecordOptions = RecordOptions()):
        from .render import scene_camera

        import pybullet as p

        self.world = world
        self.options = options
        base = scene_camera()
        projection = p.computeProjectionMatrixFOV(base.fov_deg, options.width / options.height,
                                                  base.near, base.far)
        self.camera = replace(base, width=options.width, height=options.height,
                              projection_matrix=tuple(projection))
        self.frames: list[Any] = []
        self._count = 0

    def tick(self, _arm=None) -> None:
        self._count += 1
        if self._count % self.options.every == 0:
            self.grab()

    def grab(self) -> None:
        from .render import render

        if len(self.frames) < self.options.max_frames:
            self.frames.append(render(self.world, self.camera).rgb)

    def save(self, path: str | Path) -> Path:
        """Write the frames as a looping GIF (atomically)."""
        import io

        from PIL import Image

        from ..fsutil import atomic_write_bytes

        if not self.frames:
            self.grab()
        images = [Image.fromarray(f, mode="RGB").quantize(colors=128, method=Image.Quantize.MEDIANCUT,
                                                         dither=Image.Dither.NONE)
                  for f in self.frames]
        out = io.BytesIO()
        images[0].save(out, format="GIF", save_all=True, append_images=images[1:],
                       duration=self.options.frame_ms, loop=0, optimize=False)
        path = Path(path)
        atomic_write_bytes(path, out.getvalue())
        return path
