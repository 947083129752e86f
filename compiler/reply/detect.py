"""A problem's objects, compared per class with what the detector saw.

    objects + {class: count} --compare_counts(domain)--> reasons, notes

An object counts toward its type and every ancestor of it in the domain's
hierarchy, so a detector that says ``fruit: 3`` is matched by an apple, a
banana and an orange; a class may be named at any level.  Only the
problem's own objects count (a domain constant is no thing in the scene).
"""
from __future__ import annotations

from typing import Mapping, Sequence

from .. import ir
from ..perceive.types import TypeTree
from ..reasons import Reason
from .lint import DeclaredObject, _names


def compare_counts(objects: Sequence[DeclaredObject], domain: ir.Domain,
                   detected: Mapping[str, int]) -> tuple[tuple[Reason, ...], tuple[Reason, ...]]:
    """(faults, notes): an ``extra-objects`` or ``missing-objects`` fault per
    class whose count differs; an ``unknown-class`` note per class that is
    no type of the domain (the detector's vocabulary is not the model's
    fault, so it blocks nothing)."""
    tree = TypeTree.of(domain)
    spelling = {t.name.lower(): t.name for t in domain.types}
    spelling.setdefault(ir.OBJECT, ir.OBJECT)
    faults, notes = [], []
    for cls in sorted(detected, key=str.lower):
        seen = detected[cls]
        if isinstance(seen, bool) or not isinstance(seen, int) or seen < 0:
            raise ValueError(f"detected count for {cls!r} must be a non-negative int, not {seen!r}")
        if cls.lower() not in tree:
            notes.append(Reason(
                "detect", "unknown-class",
                f"The detector's class '{cls}' is no type of the domain, so its {seen} "
                "object(s) were not compared.", details={"class": cls, "detected": seen}))
            continue
        name = spelling.get(cls.lower(), cls)
        members = [o.name for o in objects if _is_a(tree, o.type, cls)]
        if len(members) > seen:
            faults.append(Reason(
                "detect", "extra-objects",
                f"The problem declares {len(members)} {name} object(s) ({_names(members)}), "
                f"but the detector sees {seen} in the image; keep only the {name} objects that "
                f"are in the scene ({len(members) - seen} too many).",
                details={"class": name, "declared": len(members), "detected": seen,
                         "objects": members, "extra": len(members) - seen}))
        elif len(members) < seen:
            listed = f" ({_names(members)})" if members else ""
            faults.append(Reason(
                "detect", "missing-objects",
                f"The detector sees {seen} {name} object(s) in the image, but the problem "
                f"declares {len(members)}{listed}; add the {seen - len(members)} missing one(s), "
                f"typed {name} or a type below it, with their facts in :init.",
                details={"class": name, "declared": len(members), "detected": seen,
                         "objects": members, "missing": seen - len(members)}))
    return tuple(faults), tuple(notes)


def _is_a(tree: TypeTree, tref: ir.TypeRef, cls: str) -> bool:
    """An object typed ``tref`` counts toward ``cls``; an untyped object is
    an ``object`` only, and an ``(either ...)`` one counts where all of its
    members do (it is certainly a ``cls`` only then)."""
    if tref is None:
        return cls.lower() == ir.OBJECT
    members = tref.types if isinstance(tref, ir.Either) else (tref,)
    return all(tree.is_a(t, cls) for t in members)
