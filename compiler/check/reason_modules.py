"""A KB graph cut into modules that a reasoner can judge one at a time.

A *module* is one stored domain with its problems: every triple whose
subject or object lies below ``KB_BASE/<id>/`` (what ``kb.store`` says the
domain owns), plus the triples of other vocabularies connected to it (an
``ex:GrannySmith`` class, its restrictions, the individuals typed with it).
Triples that link two domains put both in one module; triples that touch no
domain at all (say ``plan:And rdfs:subClassOf ex:Thing``) are *shared* and
go into every module, as the TBox does.

Why judging modules one by one is sound: the planning TBox has no nominals,
so the disjoint union of models of TBox + module A and TBox + module B is a
model of TBox + A + B (the modules share no individual).  The whole KB is
consistent exactly when every module is, and an individual's inferred types
are the same in its module as in the whole KB.

Inside a module, ``partition`` separates the *schema* (class and property
axioms, with their blank nodes) from the *individuals*, one group of triples
per subject; localisation keeps the schema and searches over the groups.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Iterable, Mapping, Optional

from rdflib import BNode, Graph, URIRef
from rdflib.plugins.serializers.nt import _nt_row

from .. import vocab as V
from ..kb.turtle import sorted_ntriples

OWL, RDF, RDFS = V.OWL, V.RDF, V.RDFS
_VOCABULARY = (str(V.PLAN), str(V.O2P), str(OWL), str(RDF), str(RDFS), str(V.XSD))

#: rdf:type values that make their subject a schema term, not an individual.
SCHEMA_TYPES = frozenset({
    OWL.Class, RDFS.Class, OWL.Restriction, RDFS.Datatype, OWL.Ontology,
    OWL.ObjectProperty, OWL.DatatypeProperty, OWL.AnnotationProperty, RDF.Property,
    OWL.FunctionalProperty, OWL.InverseFunctionalProperty, OWL.TransitiveProperty,
    OWL.SymmetricProperty, OWL.AsymmetricProperty, OWL.ReflexiveProperty,
    OWL.IrreflexiveProperty, OWL.AllDisjointClasses, OWL.AllDisjointProperties,
})

#: Predicates whose subject is a class or a property.
SCHEMA_PREDICATES = frozenset({
    RDFS.subClassOf, OWL.equivalentClass, OWL.disjointWith, OWL.disjointUnionOf,
    OWL.complementOf, OWL.unionOf, OWL.intersectionOf, OWL.oneOf, OWL.onProperty,
    OWL.members, RDFS.subPropertyOf, OWL.equivalentProperty, OWL.inverseOf,
    OWL.propertyDisjointWith, OWL.propertyChainAxiom, RDFS.domain, RDFS.range,
    OWL.hasKey, OWL.onDatatype, OWL.withRestrictions,
})


@dataclass(frozen=True)
class Module:
    domains: tuple[str, ...]  # the KB ids it holds, sorted; () for shared triples alone
    triples: tuple[tuple, ...]

    @property
    def label(self) -> str:
        return "+".join(self.domains) or "(no domain)"

    def graph(self) -> Graph:
        graph = Graph()
        graph.addN((s, p, o, graph) for s, p, o in self.triples)
        return graph


def kb_id_of(term) -> str | None:
    """The id of the stored domain whose prefix holds ``term``, if any."""
    # str's own startswith: rdflib's URIRef.startswith costs ten times more
    if isinstance(term, URIRef) and str.startswith(term, _KB_BASE):
        return str.partition(term[_KB_BASE_LEN:], "/")[0] or None
    return None


_KB_BASE = str(V.KB_BASE)
_KB_BASE_LEN = len(_KB_BASE)


def split_modules(graph: Graph, tbox: Graph) -> list[Module]:
    """The modules of ``graph``, sorted by label.  Triples of ``tbox`` that
    ``graph`` repeats are dropped (the TBox is reasoned with anyway), and so
    is ``owl:imports``: owlready2 would try to fetch the import."""
    return list(split_kb(graph, tbox).modules)


@dataclass(frozen=True)
class KbSplit:
    """A KB cut into modules once, for every check that works per module.

    ``modules`` are ``split_modules``'s.  ``aside`` holds the triples the
    reasoner skips (TBox repeats and ``owl:imports``), which touch no
    domain; SHACL validates them with every module, as it would in the
    whole graph.  ``documents`` are the modules' canonical N-Triples, the
    content that the cached verdicts of every check are keyed by."""

    modules: tuple[Module, ...]
    aside: tuple[tuple, ...] = ()

    @cached_property
    def documents(self) -> tuple[bytes, ...]:
        return tuple(module_ntriples(m.triples) for m in self.modules)

    @cached_property
    def aside_document(self) -> bytes:
        return module_ntriples(self.aside)

    @cached_property
    def _domain_module(self) -> dict[str, int]:
        return {d: k for k, m in enumerate(self.modules) for d in m.domains}

    @cached_property
    def _node_modules(self) -> dict:
        """Node -> the modules whose triples name it (built on demand: only
        a finding on a foreign term or blank node asks)."""
        found: dict = {}
        for k, module in enumerate(self.modules):
            for s, _, o in module.triples:
                found.setdefault(s, set()).add(k)
                found.setdefault(o, set()).add(k)
        return found

    def module_of(self, node) -> Optional[int]:
        """The index of the one module that ``node`` belongs to: the one of
        its domain, else the one whose triples alone name it; ``None`` for
        a node of the vocabulary or of the shared triples, which every
        module (or none) holds."""
        kb_id = kb_id_of(node)
        if kb_id is not None:
            return self._domain_module.get(kb_id)
        if not isinstance(node, (URIRef, BNode)) or _anchor(node) is None:
            return None
        holders = self._node_modules.get(node, set())
        return next(iter(holders)) if len(holders) == 1 else None


def split_kb(graph: Graph, tbox: Graph) -> KbSplit:
    """``graph`` cut into modules (see the module doc), in one pass."""
    union = _UnionFind()
    owned: list[tuple[object, tuple]] = []
    shared: list[tuple] = []
    aside: list[tuple] = []
    memo: dict = {}  # term -> its anchor: a KB names few terms many times

    def anchor(term, predicate: bool = False):
        key = (term, predicate)
        if key not in memo:
            memo[key] = _anchor(term, predicate)
        return memo[key]

    for triple in graph:
        s, p, o = triple
        if p == OWL.imports:
            aside.append(triple)
            continue
        anchors = [a for a in (anchor(s), anchor(o), anchor(p, predicate=True)) if a]
        if not anchors:
            if triple in tbox:
                aside.append(triple)
            else:
                shared.append(triple)
            continue
        if kb_id_of(s) is None and kb_id_of(o) is None and triple in tbox:
            aside.append(triple)  # e.g. a TBox restriction's blank node, merged in with rdflib's +
            continue
        for other in anchors[1:]:
            union.join(anchors[0], other)
        owned.append((anchors[0], triple))
    by_root: dict[object, list[tuple]] = {}
    for anchor, triple in owned:
        by_root.setdefault(union.find(anchor), []).append(triple)
    domains: dict[object, set[str]] = {}
    for key in union.keys():
        if key[0] == "domain":
            domains.setdefault(union.find(key), set()).add(key[1])
    modules = []
    for root, triples in by_root.items():
        if root in domains:
            modules.append(Module(tuple(sorted(domains[root])), tuple(triples)))
        else:
            shared.extend(triples)  # foreign terms that no domain uses
    if shared:
        if not modules:
            return KbSplit((Module((), tuple(shared)),), tuple(aside))
        modules = [Module(m.domains, m.triples + tuple(shared)) for m in modules]
    return KbSplit(tuple(sorted(modules, key=lambda m: m.domains)), tuple(aside))


def module_ntriples(triples: Iterable[tuple]) -> bytes:
    """``kb.turtle.sorted_ntriples`` of ``triples`` (the same bytes),
    without building a graph when no blank node needs relabelling."""
    triples = tuple(triples)
    if any(isinstance(s, BNode) or isinstance(o, BNode) for s, _, o in triples):
        graph = Graph()
        graph.addN((s, p, o, graph) for s, p, o in triples)
        return sorted_ntriples(graph)
    lines = sorted(_nt_row(triple).rstrip("\n") for triple in triples)
    return ("\n".join(lines) + "\n").encode("utf-8")


def _anchor(term, predicate: bool = False):
    """What ties a triple to a module: its domain, or a foreign term."""
    kb_id = kb_id_of(term)
    if kb_id is not None:
        return ("domain", kb_id)
    if isinstance(term, BNode) and not predicate:
        return ("term", term)
    if isinstance(term, URIRef) and not str.startswith(term, _VOCABULARY) and term != V.ONTOLOGY_IRI:
        return ("term", term)
    return None


class _UnionFind:
    def __init__(self) -> None:
        self._parent: dict = {}

    def keys(self):
        return list(self._parent)

    def find(self, key):
        """The root of ``key``'s set, iteratively (a long foreign
        ``rdf:List`` makes a long chain), compressing the path walked."""
        root = self._parent.setdefault(key, key)
        while self._parent[root] != root:
            root = self._parent[root]
        while key != root:
            key, self._parent[key] = self._parent[key], root
        return root

    def join(self, a, b) -> None:
        ra, rb = self.find(a), self.find(b)
        if ra != rb:
            self._parent[max(ra, rb, key=repr)] = min(ra, rb, key=repr)


# ---------------------------------------------------------------------------
# Schema and individuals


@dataclass(frozen=True)
class Partition:
    schema: tuple[tuple, ...]  # class and property axioms, kept in every check
    groups: Mapping[str, tuple[tuple, ...]]  # individual (IRI or blank node label) -> its triples

    def triples(self, keys: Iterable[str]) -> list[tuple]:
        out = list(self.schema)
        for key in keys:
            out.extend(self.groups[key])
        return out


def subject_groups(triples: Iterable[tuple]) -> dict:
    """``triples`` by subject, a blank node's with the subject that refers
    to it (a restriction with its class, a list with its owner)."""
    by_subject: dict = {}
    referrers: dict = {}
    for triple in triples:
        s, _, o = triple
        by_subject.setdefault(s, []).append(triple)
        if isinstance(o, BNode) and o != s:
            referrers.setdefault(o, set()).add(s)
    grouped: dict = {}
    memo: dict = {}
    for s, group in by_subject.items():
        grouped.setdefault(_root(s, referrers, memo), []).extend(group)
    return grouped


def partition(triples: Iterable[tuple]) -> Partition:
    """The schema of ``triples`` and their individual groups, by IRI."""
    schema: list[tuple] = []
    groups: dict[str, tuple[tuple, ...]] = {}
    for root, group in subject_groups(triples).items():
        if any(_is_schema(t) for t in group if t[0] == root):
            schema.extend(group)
        else:
            groups[str(root)] = tuple(group)
    return Partition(tuple(schema), dict(sorted(groups.items())))


def _root(node, referrers, memo: dict):
    """The named subject above blank node ``node`` (the smallest, for a
    blank node shared by two), or the top blank node of its chain;
    ``memo`` keeps a long list's cells from being walked again."""
    path, on_path = [], set()
    while isinstance(node, BNode) and node in referrers and node not in memo and node not in on_path:
        path.append(node)
        on_path.add(node)
        node = min(referrers[node], key=lambda n: (isinstance(n, BNode), str(n)))
    root = memo.get(node, node)
    for cell in path:
        memo[cell] = root
    return root


def _is_schema(triple) -> bool:
    _, p, o = triple
    return p in SCHEMA_PREDICATES or (p == RDF.type and o in SCHEMA_TYPES)
