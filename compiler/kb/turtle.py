"""Canonical Turtle: the same graph always gives the same bytes.

rdflib's Turtle serializer is slow on knowledge-base sized graphs (about
4 s for 33,000 triples) and promises no order, so KBs are written here:

* ``@base`` is ``KB_BASE``, and KB individuals are written relative to it
  (``<bw/action/stack>``) where the relative form is unambiguous;
* the prefixes of ``vocab.PREFIXES`` are declared, sorted, and used where
  the local name is a plain word;
* subjects sorted by IRI, then predicates (``a`` first), then objects
  (IRIs, then blank nodes, then literals, by text);
* blank nodes, which populate never makes, are relabelled canonically first
  (``rdflib.compare.to_canonical_graph``), so determinism holds for them too.

The output is plain Turtle 1.1 that any parser reads back to the same graph.
"""
from __future__ import annotations

import re
from typing import Iterable

from rdflib import BNode, Graph, Literal, URIRef
from rdflib.compare import to_canonical_graph

from .. import vocab as V

_RELATIVE_RE = re.compile(r"[A-Za-z0-9_~%-][A-Za-z0-9_.~%-]*(/[A-Za-z0-9_.~%-]+)*\Z")
_LOCAL_RE = re.compile(r"[A-Za-z_][A-Za-z0-9_-]*\Z")
_INTEGER_RE = re.compile(r"-?(0|[1-9][0-9]*)\Z")
_IRI_UNSAFE = set('<>"{}|^`\\') | {chr(c) for c in range(0x21)}
_TYPE = V.RDF.type
_STRING_ESCAPES = {'"': '\\"', "\\": "\\\\", "\n": "\\n", "\r": "\\r", "\t": "\\t",
                   "\b": "\\b", "\f": "\\f"}


def serialize_turtle(graph: Graph) -> bytes:
    """``graph`` as canonical Turtle, UTF-8 encoded."""
    by_subject = _group(graph)
    if by_subject is None:  # blank nodes: relabel them canonically first
        by_subject = _group(to_canonical_graph(graph), allow_blank=True)
    lines = [f"@base <{V.KB_BASE}> ."]
    lines += [f"@prefix {p}: <{ns}> ." for p, ns in sorted(V.PREFIXES.items())]
    lines.append("")
    written: dict = {}  # term -> its Turtle text; IRIs repeat a lot
    for subject in sorted(by_subject, key=_term_key):
        lines.append(_statement(subject, by_subject[subject], written))
    return ("\n".join(lines) + "\n").encode("utf-8")


def _group(graph: Graph, allow_blank: bool = False):
    """Subject -> predicate -> objects; ``None`` if a blank node turns up
    and ``allow_blank`` is false."""
    by_subject: dict = {}
    for s, p, o in graph:
        if not allow_blank and (isinstance(s, BNode) or isinstance(o, BNode)):
            return None
        by_predicate = by_subject.get(s)
        if by_predicate is None:
            by_predicate = by_subject[s] = {}
        by_predicate.setdefault(p, []).append(o)
    return by_subject


def _statement(subject, predicates: dict, written: dict) -> str:
    def text(term) -> str:
        found = written.get(term)
        if found is None:
            found = written[term] = _term(term)
        return found

    parts = []
    for predicate in sorted(predicates, key=_predicate_key):
        name = "a" if predicate == _TYPE else text(predicate)
        objects = predicates[predicate]
        if len(objects) > 1:
            objects = sorted(objects, key=_term_key)
        parts.append(f"{name} {', '.join(text(o) for o in objects)}")
    return f"{text(subject)} " + " ;\n    ".join(parts) + " .\n"


def _predicate_key(predicate) -> tuple:
    return (predicate != _TYPE, str(predicate))


def _term_key(term) -> tuple:
    if isinstance(term, URIRef):
        return (0, str(term), "", "")
    if isinstance(term, BNode):
        return (1, str(term), "", "")
    return (2, str(term), str(term.datatype or ""), term.language or "")


def _term(term) -> str:
    if isinstance(term, URIRef):
        return _iri(str(term))
    if isinstance(term, BNode):
        return f"_:{term}"
    if isinstance(term, Literal):
        return _literal(term)
    raise TypeError(f"cannot write {term!r} in Turtle")


def _iri(iri: str) -> str:
    if iri.startswith(V.KB_BASE):
        rest = iri[len(V.KB_BASE):]
        segments = rest.split("/")
        if _RELATIVE_RE.match(rest) and not {".", ".."} & set(segments) and ":" not in segments[0]:
            return f"<{rest}>"
    for prefix, namespace in V.PREFIXES.items():
        if iri.startswith(namespace) and _LOCAL_RE.match(iri[len(namespace):]):
            return f"{prefix}:{iri[len(namespace):]}"
    return "<" + "".join(f"\\u{ord(c):04X}" if c in _IRI_UNSAFE else c for c in iri) + ">"


def _literal(literal: Literal) -> str:
    lexical = str(literal)
    if literal.datatype == V.XSD.integer and _INTEGER_RE.match(lexical):
        return lexical
    if literal.datatype == V.XSD.boolean and lexical in ("true", "false"):
        return lexical
    text = '"' + "".join(_STRING_ESCAPES.get(c, c if c >= " " else f"\\u{ord(c):04X}")
                         for c in lexical) + '"'
    if literal.language:
        return f"{text}@{literal.language}"
    if literal.datatype is not None:  # even xsd:string, which rdflib keeps apart
        return f"{text}^^{_iri(str(literal.datatype))}"
    return text


def canonical_labels(graph: Graph) -> Graph:
    """``graph``, or, if it has blank nodes, a copy with them relabelled
    canonically (so their labels no longer depend on how it was built)."""
    if any(isinstance(s, BNode) or isinstance(o, BNode) for s, _, o in graph):
        return to_canonical_graph(graph)
    return graph


def sorted_ntriples(graph: Graph) -> bytes:
    """``graph`` as N-Triples, one statement a line, lines sorted."""
    text = canonical_labels(graph).serialize(format="nt", encoding="utf-8").decode("utf-8")
    lines: Iterable[str] = sorted(line for line in text.splitlines() if line.strip())
    return ("\n".join(lines) + "\n").encode("utf-8")
