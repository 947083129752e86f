"""Canonical layout of s-expressions (the last step of the writer).

An s-expression is a ``str`` or a tuple of s-expressions.  A list is printed
on one line when it fits in the width left at its indentation; otherwise its
head (and, for a few forms, its first arguments) stays on the first line and
every further item goes on a line of its own, indented two spaces.  The
rule depends only on the tree, so the same tree always prints the same
bytes.  Both passes are iterative: formulas nested thousands deep print
without touching the recursion limit.
"""
from __future__ import annotations

from typing import Union

SExp = Union[str, tuple]

WIDTH = 88
INDENT = 2

#: How many items after the head stay on the head's line when a list breaks,
#: e.g. ``(:action NAME`` and ``(forall (?x - t)``.
_KEEP_ON_HEAD_LINE = {
    "define": 1, ":action": 1, ":durative-action": 1, ":derived": 1,
    "forall": 1, "exists": 1, "when": 1, "preference": 1, "at": 1, "over": 1,
}


#: Declaration sections print one entry a line whenever they hold two or more.
_ALWAYS_BREAK = frozenset({":types", ":constants", ":predicates", ":functions",
                           ":objects", ":init"})


def render(sexp: SExp, indent: int = 0) -> str:
    sizes = _flat_sizes(sexp)
    out: list[str] = []
    # Work items: ("open", node, indent) lays out a node; a plain str is text.
    stack: list = [("node", sexp, indent)]
    while stack:
        item = stack.pop()
        if isinstance(item, str):
            out.append(item)
            continue
        _, node, col = item
        if isinstance(node, str):
            out.append(node)
        elif len(node) == 0 or (sizes[id(node)] <= WIDTH - col
                                and not (len(node) > 2 and node[0] in _ALWAYS_BREAK)):
            out.append(_flat(node))
        else:
            stack.extend(reversed(_broken(node, col)))
    return "".join(out)


def _broken(node: tuple, col: int) -> list:
    """The work items of a list that does not fit on one line."""
    keep = _KEEP_ON_HEAD_LINE.get(node[0], 0) if isinstance(node[0], str) else 0
    if node[0] == ":action" or node[0] == ":durative-action":
        return _broken_action(node, col)
    head = node[: 1 + keep]
    items: list = ["("]
    for i, part in enumerate(head):
        items.extend(([" "] if i else []) + [("node", part, col + 1)])
    for part in node[1 + keep:]:
        items.extend(["\n" + " " * (col + INDENT), ("node", part, col + INDENT)])
    items.append(")")
    return items


def _broken_action(node: tuple, col: int) -> list:
    """``:key value`` pairs of an action each on a line of their own."""
    items: list = ["(", node[0], " ", ("node", node[1], col)]
    rest = node[2:]
    inner = col + INDENT
    for key, value in zip(rest[0::2], rest[1::2]):
        items.extend(["\n" + " " * inner, key, " ", ("node", value, inner + len(key) + 1)])
    items.append(")")
    return items


def _flat(node: SExp) -> str:
    """One-line text of ``node``, built without recursion."""
    parts: list[str] = []
    stack: list = [node]
    while stack:
        item = stack.pop()
        if isinstance(item, str):
            parts.append(item)
        elif isinstance(item, _Close):
            parts.append(")")
        else:
            parts.append("(")
            stack.append(_CLOSE)
            for i in range(len(item) - 1, -1, -1):
                stack.append(item[i])
                if i:
                    stack.append(" ")
    return "".join(parts)


class _Close:
    __slots__ = ()


_CLOSE = _Close()


def _flat_sizes(root: SExp) -> dict[int, int]:
    """Width of the one-line form of every list, keyed by ``id``."""
    sizes: dict[int, int] = {}
    stack: list = [(root, False)]
    while stack:
        node, done = stack.pop()
        if isinstance(node, str):
            continue
        if done:
            inner = sum(len(c) if isinstance(c, str) else sizes[id(c)] for c in node)
            sizes[id(node)] = inner + max(len(node) - 1, 0) + 2
            continue
        stack.append((node, True))
        stack.extend((c, False) for c in node if not isinstance(c, str))
    return sizes
