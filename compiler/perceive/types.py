"""A domain's type hierarchy, as the perception stages ask about it.

    TypeTree.of(domain)      parent links of ``(:types ...)``
    tree.is_a(t, ancestor)   ``t`` ⊑ ``ancestor`` (reflexive; ``object`` tops all)
    tree.below(t)            ``t`` and every type under it, sorted

An ``(either ...)`` parent counts as each of its members.  Names compare
case-insensitively, as PDDL names do.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

from .. import ir


@dataclass(frozen=True)
class TypeTree:
    names: tuple[str, ...]  # declared spellings, lower-cased, sorted, with "object"
    parents: Mapping[str, tuple[str, ...]]  # lower-cased type -> lower-cased parents

    @classmethod
    def of(cls, domain: ir.Domain) -> "TypeTree":
        parents: dict[str, set[str]] = {ir.OBJECT: set()}
        for decl in domain.types:
            members = (decl.parent.types if isinstance(decl.parent, ir.Either)
                       else (decl.parent or ir.OBJECT,))
            entry = parents.setdefault(decl.name.lower(), set())
            entry.update(m.lower() for m in members if m.lower() != decl.name.lower())
            for m in members:
                parents.setdefault(m.lower(), set() if m.lower() == ir.OBJECT else {ir.OBJECT})
        for name, entry in parents.items():
            if name != ir.OBJECT and not entry:
                entry.add(ir.OBJECT)
        return cls(tuple(sorted(parents)), {k: tuple(sorted(v)) for k, v in parents.items()})

    def __contains__(self, name: str) -> bool:
        return name.lower() in self.parents

    def ancestors(self, name: str) -> frozenset[str]:
        """``name`` and every type above it (walked iteratively: a cycle in a
        hierarchy cannot loop)."""
        found, todo = set(), [name.lower()]
        while todo:
            t = todo.pop()
            if t not in found:
                found.add(t)
                todo.extend(self.parents.get(t, ()))
        return frozenset(found | {ir.OBJECT})

    def is_a(self, name: str, ancestor: ir.TypeRef) -> bool:
        """Whether a value of type ``name`` may fill a slot typed ``ancestor``
        (``None``: untyped, anything)."""
        if ancestor is None:
            return True
        if isinstance(ancestor, ir.Either):
            return any(self.is_a(name, t) for t in ancestor.types)
        return ancestor.lower() in self.ancestors(name)

    def below(self, name: str) -> tuple[str, ...]:
        """``name`` and every type under it, sorted."""
        return tuple(t for t in self.names if name.lower() in self.ancestors(t))

    def leaves(self) -> tuple[str, ...]:
        """The types no other type names as parent, sorted."""
        inner = {p for ps in self.parents.values() for p in ps}
        return tuple(t for t in self.names if t not in inner)
