"""A problem as the evaluation sees it: its objects and its facts.

    ir.Problem --problem_facts--> ProblemFacts(objects, init facts, goal facts)

Every metric of :mod:`owl2pddl.eval.metrics` compares two ``ProblemFacts``.
A *fact* is one element of ``:init`` or one conjunct of ``:goal`` (nested
``and`` flattened), split into a *shape* -- the element with each problem
object replaced by a numbered slot -- and the objects that fill the slots in
order of first occurrence::

    (on red blue)  ->  Fact("init", ("Atom", "on", (slot 0, slot 1)), ("red", "blue"))

so renaming objects touches only ``objects``, and the same shape with the
same objects is the same fact.  Names are case-folded (PDDL names are
case-insensitive); domain constants stay literal parts of the shape.
Facts are kept in sets: a fact written twice counts once.
"""
from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass
from typing import Mapping

from .. import ir

#: The sections of a problem a fact comes from.
SECTIONS = ("init", "goal")

_NODE_CLASSES = frozenset(ir.NODE_CLASSES)


@dataclass(frozen=True, order=True)
class Fact:
    section: str  # "init" or "goal"
    shape: tuple  # the element with objects replaced by ("#", i)
    objects: tuple[str, ...]  # case-folded object names, slot order

    def renamed(self, mapping: Mapping[str, str]) -> "Fact":
        return Fact(self.section, self.shape, tuple(mapping.get(o, o) for o in self.objects))


@dataclass(frozen=True)
class ProblemFacts:
    """``objects`` maps each case-folded object name to its type label;
    ``names`` keeps the declared spelling (for plans and reports)."""

    objects: tuple[tuple[str, str], ...]  # (name, type label), declaration order
    facts: frozenset[Fact]
    names: tuple[tuple[str, str], ...] = ()  # (case-folded, as declared)

    @property
    def object_types(self) -> dict[str, str]:
        return dict(self.objects)

    def section(self, name: str) -> frozenset[Fact]:
        return frozenset(f for f in self.facts if f.section == name)

    def renamed(self, mapping: Mapping[str, str]) -> "ProblemFacts":
        """The same problem with objects renamed by ``mapping`` (names not
        in it are kept); the mapping must not merge two objects."""
        objects = tuple((mapping.get(n, n), t) for n, t in self.objects)
        if len({n for n, _ in objects}) != len(objects):
            raise ValueError("a renaming that merges objects")
        return ProblemFacts(objects, frozenset(f.renamed(mapping) for f in self.facts),
                            tuple((mapping.get(n, n), mapping.get(n, d)) for n, d in self.names))


EMPTY = ProblemFacts((), frozenset())


def type_label(type_ref: ir.TypeRef) -> str:
    """An object's declared type as one comparable string (untyped is ``object``)."""
    if type_ref is None:
        return ir.OBJECT
    if isinstance(type_ref, ir.Either):
        return "(either " + " ".join(sorted(t.casefold() for t in type_ref.types)) + ")"
    return type_ref.casefold()


def problem_facts(problem: ir.Problem) -> ProblemFacts:
    """Objects and facts of ``problem`` (see the module docstring)."""
    objects = tuple((o.name.casefold(), type_label(o.type)) for o in problem.objects)
    names = frozenset(n for n, _ in objects)
    facts = {_fact("init", element, names) for element in problem.init}
    facts |= {_fact("goal", conjunct, names) for conjunct in ir.conjuncts(problem.goal)}
    return ProblemFacts(objects, frozenset(facts), tuple(
        (o.name.casefold(), o.name) for o in problem.objects))


def _fact(section: str, node, objects: frozenset[str]) -> Fact:
    slots: dict[str, int] = {}
    shape = _shape(node, objects, slots)
    return Fact(section, shape, tuple(slots))


def _shape(root, objects: frozenset[str], slots: dict[str, int]) -> tuple:
    """``root`` as nested tuples, iteratively (deep formulas are legal).

    A node becomes ``(class name, field...)``; a ``Const`` naming a problem
    object becomes ``("#", slot)``, slots numbered in pre-order, left to
    right; strings are case-folded.  An unknown node kind is a bug: fail."""
    results: list = []
    stack: list = [(root, None)]
    while stack:
        node, arity = stack.pop()
        if arity is not None:  # all children of a finished node are on results
            children = results[len(results) - arity[1]:]
            del results[len(results) - arity[1]:]
            results.append((arity[0], *children))
        elif isinstance(node, ir.Const):
            name = node.name.casefold()
            if name in objects:
                results.append(("#", slots.setdefault(name, len(slots))))
            else:
                results.append(("const", name))
        elif isinstance(node, tuple):
            stack.append((None, ("()", len(node))))
            stack.extend((child, None) for child in reversed(node))
        elif isinstance(node, str):
            results.append(node.casefold())
        elif node is None or isinstance(node, (int, float, bool)):
            results.append(node)
        elif type(node) in _NODE_CLASSES:
            values = [getattr(node, f.name) for f in dataclasses.fields(node)]
            stack.append((None, (type(node).__name__, len(values))))
            stack.extend((child, None) for child in reversed(values))
        else:
            raise TypeError(f"no fact shape for {type(node).__name__}")
    (shape,) = results
    return shape


_WORD = re.compile(r"[a-z]+")


def name_words(name: str) -> frozenset[str]:
    """The alphabetic words of an object name: ``red_block2`` -> {red, block}."""
    return frozenset(_WORD.findall(name.casefold()))
