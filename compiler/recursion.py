"""Room for legitimately deep recursion, in one place.

Deeply nested formulas are legal PDDL, and some libraries we call (rdflib's
SPARQL engine inside pyshacl) recurse once per level.  CPython 3.11+ keeps
pure Python calls off the C stack, so a higher limit for the duration of
one stage is safe; the old limit is restored afterwards.
"""
from __future__ import annotations

import sys
from contextlib import contextmanager
from typing import Iterator


@contextmanager
def deep_recursion(limit: int) -> Iterator[None]:
    old = sys.getrecursionlimit()
    sys.setrecursionlimit(max(old, limit))
    try:
        yield
    finally:
        sys.setrecursionlimit(old)
