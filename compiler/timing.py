"""Stage timing: each stage of the driver runs inside ``timing(name)``,
which logs its wall time at debug level (``owl2pddl -v`` shows them)."""
from __future__ import annotations

import logging
import time
from contextlib import contextmanager
from typing import Iterator

log = logging.getLogger("owl2pddl")


@contextmanager
def timing(stage: str) -> Iterator[None]:
    start = time.perf_counter()
    try:
        yield
    finally:
        log.debug("%-28s %8.3f s", stage, time.perf_counter() - start)
