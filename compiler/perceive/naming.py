"""PDDL names for what the detector saw: deterministic, and the names the
scene generator and the bundled example problems give where names carry
meaning.

    detections + domain --name_objects--> (name, detection), ...

The convention, applied class by class (all orders are as seen in the
image, left to right, then front to back):

* a class the domain can move and compares by size (its type fills a
  larger-than or smaller-than predicate): numbered by size from the
  smallest, ``d1`` ... (Hanoi disks);
* else, a movable class with two or more objects whose labels (colours)
  are all different and used by no other object: the label, ``red``;
* else, a fixed class (a fixture the domain never moves) with two to five
  objects: ``CLASS-POSITION`` with the positions the instructions use
  (``peg-left``, ``peg-middle-left``, ``peg-middle``, ...);
* else ``PREFIXk``, numbered pile by pile (a pile's base from left to
  right, then bottom to top).

``PREFIX`` is the class's first letter where the domain has only one
movable class (``b1``, ``d1``, as in classic problems), else the class name
(``apple1``, ``bowl1``).  Agents (the robot) are named by the head noun of
their type's gloss when it differs from the type's name (a ``robot`` glossed
"a robot arm ..." is ``arm``), else ``TYPE1``.
"""
from __future__ import annotations

from typing import Callable, Mapping, Optional, Sequence

from .lexicon import gloss_head

POSITIONS = {2: ("left", "right"), 3: ("left", "middle", "right"),
             4: ("left", "middle-left", "middle-right", "right"),
             5: ("left", "middle-left", "middle", "middle-right", "right")}


def name_objects(items: Sequence, *, movable: Callable[[str], bool],
                 sized: Callable[[str], bool], one_kind: bool, across: Callable,
                 width: Callable, pile_key: Callable) -> list[str]:
    """One name per item (in the items' order).  ``items`` have ``.cls`` and
    ``.label``; ``one_kind``: the domain has a single movable type;
    ``across(item)`` is its left-right coordinate, ``width(item)`` its size,
    ``pile_key(item)`` the sort key of its place in its pile."""
    classes = sorted({i.cls for i in items})
    labels = [i.label for i in items]
    names: dict[int, str] = {}
    for cls in classes:
        members = [k for k, i in enumerate(items) if i.cls == cls]
        prefix = cls[0] if one_kind and movable(cls) else cls
        own = [items[k].label for k in members]
        if movable(cls) and sized(cls):
            order = sorted(members, key=lambda k: (width(items[k]), across(items[k]), k))
            names.update((k, f"{prefix}{n}") for n, k in enumerate(order, 1))
        elif (movable(cls) and len(members) > 1 and all(own) and len(set(own)) == len(own)
              and all(labels.count(lab) == 1 for lab in own)):
            names.update((k, items[k].label) for k in members)
        elif not movable(cls) and len(members) in POSITIONS:
            order = sorted(members, key=lambda k: (across(items[k]), k))
            names.update((k, f"{cls}-{w}") for w, k in zip(POSITIONS[len(members)], order))
        else:
            order = sorted(members, key=lambda k: (pile_key(items[k]), k))
            names.update((k, f"{prefix}{n}") for n, k in enumerate(order, 1))
    return _unique([names[k] for k in range(len(items))])


def _unique(names: list[str]) -> list[str]:
    """Names as given, a clash (a label spelled like another name) suffixed."""
    seen: dict[str, int] = {}
    out = []
    for name in names:
        seen[name] = seen.get(name, 0) + 1
        out.append(name if seen[name] == 1 else f"{name}-{seen[name]}")
    return out


def agent_name(type_name: str, glosses: Mapping[str, str], taken: set[str]) -> str:
    """The agent of type ``type_name``: its gloss's head noun, else ``TYPE1``."""
    head: Optional[str] = gloss_head(glosses.get(type_name, "")) if glosses else None
    if head and head != type_name.lower() and head not in taken:
        return head
    return f"{type_name}1"
