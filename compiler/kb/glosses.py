"""Plain-word glosses of a domain's declarations, as ``rdfs:comment``.

A gloss says what a type, predicate, function, constant or action means in
words a person (or a vision-language model writing a problem from a camera
image) can check against what it sees.  Glosses are annotations: they are
not PDDL, so extraction ignores them and the round trip is untouched.

    gloss_triples(graph, kb_id, glosses)   the triples to add
    read_glosses(graph, kb_id)             {kind: {name: gloss}}
"""
from __future__ import annotations

from typing import Mapping

from rdflib import Literal, URIRef
from rdflib.namespace import RDFS

from .. import vocab as V
from ..errors import KBError
from .iri import domain_iri

#: The kinds of declaration a gloss can name, and the link from the domain.
KINDS = {
    "predicates": V.hasPredicate,
    "functions": V.hasFunction,
    "constants": V.hasConstant,
    "actions": V.hasAction,
}


def declarations(graph, kb_id: str) -> dict[str, dict[str, URIRef]]:
    """``{kind: {lower-cased name: node}}`` for the domain stored as ``kb_id``;
    types map to their OWL class."""
    domain = domain_iri(kb_id)
    out: dict[str, dict[str, URIRef]] = {kind: {} for kind in ("types", *KINDS)}
    for kind, link in KINDS.items():
        for node in graph.objects(domain, link):
            name = graph.value(node, V.pddlName)
            if name is not None:
                out[kind][str(name).lower()] = node
    for decl in graph.objects(domain, V.hasTypeDeclaration):
        cls = graph.value(decl, V.declaresType)
        name = graph.value(cls, V.pddlName) if cls is not None else None
        if name is not None:
            out["types"][str(name).lower()] = cls
    return out


def gloss_triples(graph, kb_id: str, glosses: Mapping[str, Mapping[str, str]]) -> list[tuple]:
    """``rdfs:comment`` triples for ``glosses`` (``{kind: {name: text}}``),
    refusing a gloss for a name the domain does not declare."""
    known = declarations(graph, kb_id)
    triples = []
    for kind, entries in sorted(glosses.items()):
        if kind not in known:
            raise KBError(f"unknown gloss kind '{kind}': expected one of {', '.join(known)}",
                          (f"{kb_id}:glosses",))
        for name, text in sorted(entries.items()):
            node = known[kind].get(name.lower())
            if node is None:
                raise KBError(f"gloss for undeclared {kind[:-1]} '{name}'", (f"{kb_id}:glosses",))
            triples.append((node, RDFS.comment, Literal(" ".join(text.split()), lang="en")))
    return triples


def read_glosses(graph, kb_id: str) -> dict[str, dict[str, str]]:
    """The glosses stored for ``kb_id``, keyed by the declared spelling."""
    out: dict[str, dict[str, str]] = {}
    for kind, nodes in declarations(graph, kb_id).items():
        for node in nodes.values():
            comment = graph.value(node, RDFS.comment)
            if comment is not None:
                out.setdefault(kind, {})[str(graph.value(node, V.pddlName))] = str(comment)
    return out
