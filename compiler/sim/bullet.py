"""pybullet, imported without its banner.

pybullet's C module prints ``pybullet build time: ...`` on the process's
standard error when it is first imported: a stray line in every
``owl2pddl scene`` or ``run``.  :func:`pybullet` imports it with file
descriptor 2 pointed at the null device for that moment only (an import
error still reaches the caller as an exception); every later ``import
pybullet`` gets the module already loaded, and prints nothing.  The
first import of each entry point (``build_world``, ``scene_camera``)
comes through here.
"""
from __future__ import annotations

import os
import sys


def pybullet():
    """The ``pybullet`` module, imported quietly the first time."""
    loaded = sys.modules.get("pybullet")
    if loaded is not None:
        return loaded
    sys.stderr.flush()
    saved = os.dup(2)
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 2)
            import pybullet as module
    finally:
        os.dup2(saved, 2)
        os.close(saved)
    return module
