"""Import pybullet without its banner.

pybullet's C extension prints ``pybullet build time: ...`` on stdout when
it is first imported, which would land in the middle of a plan printed to
stdout.  :func:`import_pybullet` imports it once with file descriptor 1
pointed at /dev/null; later ``import pybullet`` statements find it loaded.
"""
from __future__ import annotations

import os
import sys


def import_pybullet():
    if "pybullet" in sys.modules:
        return sys.modules["pybullet"]
    sys.stdout.flush()
    saved = os.dup(1)
    try:
        with open(os.devnull, "wb") as null:
            os.dup2(null.fileno(), 1)
            import pybullet
            _flush_c_stdout()  # the banner sits in C's buffer: flush it into /dev/null
    finally:
        os.dup2(saved, 1)
        os.close(saved)
    return pybullet


def _flush_c_stdout() -> None:
    try:
        import ctypes

        ctypes.CDLL(None).fflush(None)
    except (OSError, AttributeError):  # no C library to ask: the banner may show
        pass
