"""Which geometric relation makes each predicate of a domain true.

A predicate declaration may carry ``o2p:groundedBy``: the name of one
relation of the fixed vocabulary :data:`RELATIONS`, which a perception stage
can decide from what a detector sees (class, position, size).  This is what
lets the offline baseline write a problem for any annotated domain without
knowing the domain by name: ``(on ?x - block ?y - block)`` grounded by
``resting-on`` holds of every pair of blocks where the first sits on the
second.

The value is either a bare relation name, which takes the predicate's
parameters in their declared order, or an atom naming them in the
relation's order, for a predicate that lists its arguments the other way
round::

    "on": "resting-on"                  (on ?x ?y)     = resting-on(x, y)
    "below": "(resting-on ?y ?x)"        (below ?x ?y)  = resting-on(y, x)

Annotations are not PDDL: extraction ignores them and the round trip is
untouched.

    grounding_triples(graph, kb_id, grounding)   the triples to add (checked)
    read_grounding(graph, kb_id)                 {predicate: Grounding}
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

from rdflib import Literal

from .. import vocab as V
from ..errors import KBError
from .glosses import declarations


@dataclass(frozen=True)
class Relation:
    """One relation a perception stage can decide: its name, its argument
    roles in order, and what it means."""

    name: str
    roles: tuple[str, ...]
    meaning: str


#: The fixed relation vocabulary.  Its meaning is what
#: ``owl2pddl.perceive.relations`` computes from geometry.
RELATIONS: Mapping[str, Relation] = {r.name: r for r in (
    Relation("resting-on", ("object", "support"),
             "object sits directly on support, its bottom touching support's top; or support "
             "is a rod (a peg) through object and object is the lowest piece on it"),
    Relation("on-surface", ("object", "place"),
             "object stands on the place region or board (a table area, a shelf), "
             "not inside a container and not on another object"),
    Relation("inside", ("object", "container"),
             "object lies within container's footprint and below its rim"),
    Relation("top-clear", ("object",),
             "nothing rests on or lies inside object, and no gripper holds it"),
    Relation("on-table", ("object",),
             "object stands directly on the table top, on nothing else"),
    Relation("holds", ("agent", "object"),
             "the gripper of agent holds object, in the air"),
    Relation("gripper-empty", ("agent",), "the gripper of agent holds nothing"),
    Relation("larger-than", ("larger", "smaller"),
             "larger is wider than smaller; a fixed support (a peg, a place) that smaller "
             "can be put on counts as larger than every movable object"),
    Relation("smaller-than", ("smaller", "larger"), "the converse of larger-than"),
)}


@dataclass(frozen=True)
class Grounding:
    """``predicate`` holds of arguments ``a`` exactly when ``relation``
    holds of ``a[order[0]], a[order[1]], ...``."""

    predicate: str
    relation: str
    order: tuple[int, ...]

    def relation_args(self, args: tuple) -> tuple:
        """The relation's arguments for the predicate's ``args``."""
        return tuple(args[i] for i in self.order)

    def predicate_args(self, relation_args: tuple) -> tuple:
        """The predicate's arguments for the relation's ``relation_args``."""
        out = [None] * len(self.order)
        for role, index in enumerate(self.order):
            out[index] = relation_args[role]
        return tuple(out)


def parse_grounding(value: str, predicate: str, params: tuple[str, ...],
                    where: str = "") -> Grounding:
    """The grounding ``value`` gives predicate ``predicate`` with parameter
    names ``params`` (``?x`` spelling), or a ``KBError`` saying what is wrong."""
    crumbs = (where,) if where else ()
    text = " ".join(str(value).split())
    if text.startswith("(") and text.endswith(")"):
        name, *named = text[1:-1].split()
        lowered = [p.lower() for p in params]
        missing = [p for p in named if p.lower() not in lowered]
        if missing:
            raise KBError(f"grounding of '{predicate}' names {', '.join(missing)}, which is not "
                          f"a parameter of it (parameters: {' '.join(params) or 'none'})", crumbs)
        order = tuple(lowered.index(p.lower()) for p in named)
        if sorted(order) != list(range(len(params))):
            raise KBError(f"grounding '{text}' of '{predicate}' must name each of its "
                          f"parameters {' '.join(params)} once", crumbs)
    else:
        name, order = text, tuple(range(len(params)))
    relation = RELATIONS.get(name.lower())
    if relation is None:
        raise KBError(f"unknown grounding relation '{name}' for '{predicate}': expected one of "
                      f"{', '.join(RELATIONS)}", crumbs)
    if len(relation.roles) != len(order):
        raise KBError(f"'{predicate}' has {len(order)} parameter(s) but '{relation.name}' relates "
                      f"{len(relation.roles)} ({', '.join(relation.roles)})", crumbs)
    return Grounding(predicate, relation.name, order)


def _parameters(graph, node) -> tuple[str, ...]:
    """The parameter names of a predicate node, in argument order."""
    params = []
    for param in graph.objects(node, V.hasParameter):
        index = graph.value(param, V.hasArgumentIndex)
        params.append((int(index) if index is not None else 0, str(graph.value(param, V.pddlName))))
    return tuple(name for _, name in sorted(params))


def grounding_triples(graph, kb_id: str, grounding: Mapping[str, str]) -> list[tuple]:
    """``o2p:groundedBy`` triples for ``grounding`` (``{predicate: value}``),
    each value checked against the predicate's parameters."""
    predicates = declarations(graph, kb_id)["predicates"]
    triples = []
    for name, value in sorted(grounding.items()):
        node = predicates.get(name.lower())
        where = f"{kb_id}:grounding"
        if node is None:
            raise KBError(f"grounding for undeclared predicate '{name}'", (where,))
        parse_grounding(value, name, _parameters(graph, node), where)
        triples.append((node, V.groundedBy, Literal(" ".join(str(value).split()))))
    return triples


def read_grounding(graph, kb_id: str) -> dict[str, Grounding]:
    """``{predicate (declared spelling): Grounding}`` for every annotated
    predicate of ``kb_id``, sorted by name.  A domain with none cannot be
    grounded from a scene: that is a ``KBError`` saying how to add them."""
    out: dict[str, Grounding] = {}
    for node in declarations(graph, kb_id)["predicates"].values():
        value = graph.value(node, V.groundedBy)
        if value is not None:
            name = str(graph.value(node, V.pddlName))
            out[name] = parse_grounding(str(value), name, _parameters(graph, node),
                                        f"{kb_id}:{name}")
    if not out:
        raise KBError(f"domain '{kb_id}' has no o2p:groundedBy annotation on any predicate, so "
                      "its facts cannot be read from a scene; add a 'grounding' table "
                      "({predicate: relation}) to its meta.json", (kb_id,))
    return dict(sorted(out.items()))
