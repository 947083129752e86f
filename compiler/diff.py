"""The first difference between two IR values, as a path into the tree.

``roundtrip`` uses it to say exactly what a cycle lost:
``domain.structures[2].precondition.args[1]: expected Atom(...), found ...``.
Iterative and never calls a node's ``==`` (which recurses), so formulas
nested thousands deep compare fine.
"""
from __future__ import annotations

import dataclasses
from typing import Any, Optional


def first_difference(expected: Any, found: Any, root: str = "") -> Optional[str]:
    """``None`` when the values are equal, else where and how they differ."""
    stack = [(root, expected, found)]
    while stack:
        path, a, b = stack.pop()
        if a is b:
            continue
        if type(a) is not type(b):
            return _say(path, a, b)
        if dataclasses.is_dataclass(a):
            fields = [f.name for f in dataclasses.fields(a)]
            for name in reversed(fields):
                stack.append((f"{path}.{name}" if path else name, getattr(a, name), getattr(b, name)))
        elif isinstance(a, tuple):
            if len(a) != len(b):
                return f"{path}: expected {len(a)} items, found {len(b)}"
            for i in range(len(a) - 1, -1, -1):
                stack.append((f"{path}[{i}]", a[i], b[i]))
        elif a != b:  # a leaf: str, number, None
            return _say(path, a, b)
    return None


def _say(path: str, a: Any, b: Any) -> str:
    return f"{path or 'value'}: expected {_short(a)}, found {_short(b)}"


def _short(value: Any, limit: int = 100) -> str:
    try:
        text = repr(value)
    except RecursionError:  # a deeply nested node: its kind must do
        text = f"{type(value).__name__}(...)"
    return text if len(text) <= limit else text[: limit - 3] + "..."
