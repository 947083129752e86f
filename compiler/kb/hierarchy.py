"""A domain's PDDL types as OWL classes: subclass and disjointness axioms.

Each type is one class ``PREFIX/type/NAME``; the domain's ``object`` class
is a subclass of ``o2p:PDDLObject``, every other type a subclass of each
parent it is declared with (``object`` when it has none).  These axioms are
for reasoners only: extraction reads ``o2p:TypeDeclaration`` records, never
the class axioms, so a reasoner's inferences cannot change the IR.

Sibling types are disjoint in PDDL (an object has one declared type), so
siblings are declared ``owl:disjointWith`` each other, except where that
could be false or make a class unsatisfiable:

* a type declared with an ``(either ...)`` parent or with two different
  parents, and every member of such an ``either`` (``a - (either b c)`` may
  mean that ``a`` is below both ``b`` and ``c``);
* a type on a cycle of the hierarchy (the classes on it are equivalent);
* every type, when ``object`` itself is declared with a parent.
"""
from __future__ import annotations

from itertools import combinations
from typing import Iterator

from rdflib import Literal, URIRef

from .. import ir
from .. import vocab as V
from .emit import Sink, TypeClasses


def write_type_classes(sink: Sink, types: TypeClasses, decls, domain: URIRef) -> None:
    """Emit every registered type class of ``domain`` with its axioms."""
    types.ref(ir.OBJECT)  # registered last, so a declared spelling wins
    parents = _declared_parents(decls)
    spellings = types.spellings()
    for lc, spelling in spellings.items():
        cls = types.iri(spelling)
        sink.add(cls, V.RDF.type, V.OWL.Class)
        sink.add(cls, V.pddlName, Literal(spelling))
        sink.add(domain, V.definesType, cls)
        for parent in _superclasses(lc, parents.get(lc, ()), types):
            sink.add(cls, V.RDFS.subClassOf, parent)
    for a, b in _disjoint_pairs(spellings, parents):
        sink.add(types.iri(a), V.OWL.disjointWith, types.iri(b))


def _declared_parents(decls) -> dict[str, list]:
    """Lower-cased type name -> the parents its declarations name, with
    ``None`` (no parent written) read as ``object``."""
    parents: dict[str, list] = {}
    for decl in decls:
        parent = ir.OBJECT if decl.parent is None else decl.parent
        parents.setdefault(decl.name.lower(), []).append(parent)
    return parents


def _superclasses(lc: str, parents, types: TypeClasses) -> list[URIRef]:
    if lc == ir.OBJECT:
        named = [p for p in parents if isinstance(p, str) and p.lower() != ir.OBJECT]
        return [V.PDDLObject] + [types.iri(p) for p in named]
    if not parents:
        return [types.iri(ir.OBJECT)]
    return [types.iri(p if isinstance(p, str) else ir.OBJECT) for p in parents]


def _disjoint_pairs(spellings, parents) -> Iterator[tuple[str, str]]:
    """Pairs of sibling types (lower-cased) that are safely disjoint."""
    if any(p != ir.OBJECT for p in parents.get(ir.OBJECT, ())):
        return
    edges = {lc: {p.lower() for p in ps if isinstance(p, str)} for lc, ps in parents.items()}
    cyclic = {lc for lc in edges if lc in _ancestors(lc, edges)}
    in_either = {t.lower() for ps in parents.values() for p in ps
                 if isinstance(p, ir.Either) for t in p.types}
    groups: dict[str, list[str]] = {}
    for lc in spellings:
        declared = {p.lower() if isinstance(p, str) else p for p in parents.get(lc, [ir.OBJECT])}
        if lc == ir.OBJECT or lc in cyclic or lc in in_either or len(declared) != 1:
            continue
        (parent,) = declared
        if isinstance(parent, str):
            groups.setdefault(parent, []).append(lc)
    for siblings in groups.values():
        yield from combinations(sorted(siblings), 2)


def _ancestors(start: str, edges) -> set[str]:
    found: set[str] = set()
    todo = list(edges.get(start, ()))
    while todo:
        lc = todo.pop()
        if lc not in found:
            found.add(lc)
            todo.extend(edges.get(lc, ()))
    return found
