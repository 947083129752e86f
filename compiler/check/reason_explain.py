"""Why a set of statements contradicts the ontology, in plain words.

HermiT says only *that* an ontology is inconsistent.  Localisation finds a
small inconsistent set of individuals; the rules here read the told axioms
(TBox plus the module's own class axioms) and the set's triples and say
which axiom it breaks, e.g. "bw:action/stack/pre is both a plan:And and a
plan:Or, which the ontology declares disjoint".  The same rules run over a
whole module first to propose *suspects*, which the search tries before
bisecting blindly; HermiT has the last word either way, so a rule that
misfires costs one reasoner call, never a wrong verdict.

The rules look one step around a node (its asserted types, the domains and
ranges of its links, the ``allValuesFrom`` of its parents' classes), which
covers the axiom kinds of ``planning.ttl``: disjoint classes, functional
and inverse functional properties, cardinalities, ``hasValue``,
``allValuesFrom``, irreflexive and asymmetric properties and datatype
ranges.  A contradiction they cannot name is reported with the individuals
HermiT needed, and no reason.
"""
from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations
from typing import Iterable, Iterator, Optional

from rdflib import BNode, Graph, Literal, URIRef

from .. import vocab as V
from ..kb.iri import curie as iri_curie

OWL, RDF, RDFS, XSD = V.OWL, V.RDF, V.RDFS, V.XSD
_TYPE = RDF.type  # rdflib namespaces resolve attributes slowly: look them up once
_FUNCTIONAL, _INVERSE_FUNCTIONAL = OWL.FunctionalProperty, OWL.InverseFunctionalProperty
_IRREFLEXIVE, _ASYMMETRIC = OWL.IrreflexiveProperty, OWL.AsymmetricProperty

_CARDINALITY = {
    OWL.cardinality: "exactly", OWL.qualifiedCardinality: "exactly",
    OWL.maxCardinality: "max", OWL.maxQualifiedCardinality: "max",
    OWL.minCardinality: "min", OWL.minQualifiedCardinality: "min",
}
_INTEGER_BOUNDS = {  # datatype -> (least, greatest) value
    XSD.integer: (None, None), XSD.nonNegativeInteger: (0, None), XSD.positiveInteger: (1, None),
    XSD.nonPositiveInteger: (None, 0), XSD.negativeInteger: (None, -1),
    XSD.long: (-2**63, 2**63 - 1), XSD.int: (-2**31, 2**31 - 1),
    XSD.short: (-2**15, 2**15 - 1), XSD.byte: (-128, 127),
    XSD.unsignedLong: (0, 2**64 - 1), XSD.unsignedInt: (0, 2**32 - 1),
    XSD.unsignedShort: (0, 2**16 - 1), XSD.unsignedByte: (0, 255),
}


def curie(term) -> str:
    if isinstance(term, Literal):
        return str(term)
    if isinstance(term, BNode):
        return f"_:{term}"
    return iri_curie(str(term))


def _listing(terms) -> str:
    names = sorted(curie(t) for t in terms)
    return ", ".join(names[:-1]) + " and " + names[-1] if len(names) > 1 else "".join(names)


@dataclass(frozen=True)
class Restriction:
    prop: URIRef
    kind: str  # "exactly", "max", "min", "value" or "only"
    value: object  # the number, the required value, or the filler class


@dataclass(frozen=True)
class Explanation:
    focus: object  # the node the message is about
    message: str
    nodes: frozenset  # the individuals the reason involves
    terms: tuple  # the classes and properties whose axioms it uses
    rank: int = 0  # the rule's place in ``_RULES``: earlier rules say more


class Axioms:
    """The told axioms of the TBox and a module's schema, indexed."""

    def __init__(self, tbox: Graph, schema: Iterable[tuple] = ()):
        local = Graph()
        local.addN((s, p, o, local) for s, p, o in schema)
        self.supers: dict = {}
        self.restrictions: dict = {}
        self.disjoint: dict = {}
        self.domain: dict = {}
        self.range: dict = {}
        self.datatype_range: dict = {}
        self.super_props: dict = {}
        self.kinds: dict = {}
        self._from_kb: set = set()
        for graph, from_kb in ((tbox, False), (local, True)):
            self._read(graph, from_kb)
        self._ancestors: dict = {}
        self._ordered: dict = {}
        self._prop_ancestors: dict = {}

    def _read(self, graph: Graph, from_kb: bool) -> None:
        add = lambda table, key, value: table.setdefault(key, set()).add(value)  # noqa: E731
        for s, p, o in graph:
            if not isinstance(s, URIRef):
                continue
            if p in (RDFS.subClassOf, OWL.equivalentClass):
                if isinstance(o, URIRef):
                    add(self.supers, s, o)
                    if p == OWL.equivalentClass:
                        add(self.supers, o, s)
                elif isinstance(o, BNode):
                    restriction = _restriction(graph, o)
                    if restriction is not None:
                        self.restrictions.setdefault(s, []).append(restriction)
            elif p == OWL.disjointWith and isinstance(o, URIRef):
                self._disjoint(s, o, from_kb)
            elif p == RDFS.subPropertyOf and isinstance(o, URIRef):
                add(self.super_props, s, o)
            elif p == RDFS.domain and isinstance(o, URIRef):
                add(self.domain, s, o)
            elif p == RDFS.range and isinstance(o, URIRef):
                add(self.datatype_range if o.startswith(str(XSD)) else self.range, s, o)
            elif p == _TYPE and o in (_FUNCTIONAL, _INVERSE_FUNCTIONAL, _IRREFLEXIVE, _ASYMMETRIC):
                add(self.kinds, s, o)
        for group in graph.subjects(RDF.type, OWL.AllDisjointClasses):
            for lst in graph.objects(group, OWL.members):
                members = [m for m in graph.items(lst) if isinstance(m, URIRef)]
                for a, b in combinations(members, 2):
                    self._disjoint(a, b, from_kb)

    def _disjoint(self, a, b, from_kb: bool) -> None:
        self.disjoint.setdefault(a, set()).add(b)
        self.disjoint.setdefault(b, set()).add(a)
        if from_kb:
            self._from_kb.add(frozenset((a, b)))

    def ancestors(self, cls) -> frozenset:
        """``cls`` and its told superclasses, transitively."""
        return _closure(cls, self.supers, self._ancestors)

    def ordered_ancestors(self, cls) -> tuple:
        found = self._ordered.get(cls)
        if found is None:
            found = self._ordered[cls] = tuple(sorted(self.ancestors(cls), key=str))
        return found

    def prop_ancestors(self, prop) -> frozenset:
        return _closure(prop, self.super_props, self._prop_ancestors)

    def has_kind(self, prop, kind) -> Optional[URIRef]:
        """The first super-property of ``prop`` (itself included) of ``kind``."""
        found = [q for q in self.prop_ancestors(prop) if kind in self.kinds.get(q, ())]
        return min(found, key=str) if found else None

    def who_declares(self, a, b) -> str:
        return "the KB" if frozenset((a, b)) in self._from_kb else "the ontology"


def _closure(start, edges: dict, memo: dict) -> frozenset:
    found = memo.get(start)
    if found is None:
        seen, todo = set(), [start]
        while todo:
            term = todo.pop()
            if term not in seen:
                seen.add(term)
                todo.extend(edges.get(term, ()))
        found = memo[start] = frozenset(seen)
    return found


def _restriction(graph: Graph, node: BNode) -> Optional[Restriction]:
    prop = graph.value(node, OWL.onProperty)
    if not isinstance(prop, URIRef):
        return None
    for p, kind in _CARDINALITY.items():
        value = graph.value(node, p)
        if isinstance(value, Literal) and isinstance(value.value, int):
            return Restriction(prop, kind, value.value)
    value = graph.value(node, OWL.hasValue)
    if value is not None:
        return Restriction(prop, "value", value)
    filler = graph.value(node, OWL.allValuesFrom)
    if isinstance(filler, URIRef):
        return Restriction(prop, "only", filler)
    return None


# ---------------------------------------------------------------------------
# Facts about individuals and the rules over them


class Facts:
    """The links of a set of individual triples, both ways."""

    def __init__(self, triples: Iterable[tuple]):
        self.out: dict = {}
        self.inc: dict = {}
        self._types: dict = {}
        for s, p, o in triples:
            self.out.setdefault(s, []).append((p, o))
            if p == _TYPE and isinstance(o, URIRef):
                self._types.setdefault(s, []).append(o)
            elif not isinstance(o, Literal):
                self.inc.setdefault(o, []).append((s, p))

    def nodes(self) -> list:
        return sorted(set(self.out) | set(self.inc), key=str)

    def asserted(self, x) -> list:
        return self._types.get(x, [])


class _Rules:
    def __init__(self, facts: Facts, axioms: Axioms):
        self.f, self.ax = facts, axioms
        self._types: dict = {}
        self._only = frozenset(r.prop for rs in axioms.restrictions.values() for r in rs if r.kind == "only")

    def all(self, x) -> Iterator[Explanation]:
        for rank, rule in enumerate((self.datatype, self.has_value, self.disjoint, self.irreflexive,
                                     self.asymmetric, self.functional, self.cardinality,
                                     self.inverse_functional)):
            for e in rule(x):
                yield Explanation(e.focus, e.message, e.nodes, e.terms, rank)

    def types(self, x) -> dict:
        """A node's classes: class -> (the class it was found as, why, the
        nodes that reason needs); ``_why`` puts ``why`` in words.  Memoized:
        every rule asks."""
        expanded = self._types.get(x)
        if expanded is None:
            found = self._found(x)
            expanded = self._types[x] = {cls: (cls, why, extra) for cls, (why, extra) in found.items()}
            for cls, (why, extra) in found.items():
                for a in self.ax.ordered_ancestors(cls):
                    if a not in expanded:
                        expanded[a] = (cls, why, extra)
        return expanded

    def _found(self, x) -> dict:
        ax, found = self.ax, {cls: ((), frozenset()) for cls in self.f.asserted(x)}
        for p, _ in self.f.out.get(x, ()):
            for q in ax.prop_ancestors(p):
                for cls in ax.domain.get(q, ()):
                    if cls not in found:
                        found[cls] = (("subject", p), frozenset())
        for s, p in self.f.inc.get(x, ()):
            chain = ax.prop_ancestors(p)
            for q in chain:
                for cls in ax.range.get(q, ()):
                    if cls not in found:
                        found[cls] = (("value", p, s), frozenset({s}))
            if not chain & self._only:
                continue
            for parent in self.f.asserted(s):
                for a in ax.ancestors(parent):
                    for r in ax.restrictions.get(a, ()):
                        if r.kind == "only" and r.prop in chain and r.value not in found:
                            found[r.value] = (("value", p, s, parent), frozenset({s}))
        return found

    def _phrase(self, cls, via) -> str:
        found_as, why, _ = via
        reasons = ([f"as a {curie(found_as)}"] if found_as != cls else []) + ([_why(why)] if why else [])
        return f"a {curie(cls)}" + (f" ({'; '.join(reasons)})" if reasons else "")

    def _values(self, x, prop) -> list:
        """The distinct values of ``x`` along ``prop`` and its sub-properties."""
        values = []
        for p, o in self.f.out.get(x, ()):
            if prop in self.ax.prop_ancestors(p) and not any(_same(o, v) for v in values):
                values.append(o)
        return values

    def datatype(self, x):
        for p, o in self.f.out.get(x, ()):
            if not isinstance(o, Literal):
                continue
            for q in self.ax.prop_ancestors(p):
                for dt in sorted(self.ax.datatype_range.get(q, ()), key=str):
                    if not _fits(o, dt):
                        given = curie(o.datatype or XSD.string)
                        yield Explanation(x, f"the {curie(p)} of {curie(x)} is {o!s} ({given}), "
                                             f"which is not a {curie(dt)}", frozenset({x}), (p, dt))

    def has_value(self, x):
        for cls, via in self.types(x).items():
            for r in self.ax.restrictions.get(cls, ()):
                if r.kind != "value" or self.ax.has_kind(r.prop, _FUNCTIONAL) is None:
                    continue
                for w in self._values(x, r.prop):
                    if not _same(w, r.value):
                        text = (f"{curie(x)} is {self._phrase(cls, via)}, whose {curie(r.prop)} "
                                f"must be {curie(r.value)}, but it is {curie(w)}")
                        yield Explanation(x, text, frozenset({x}) | via[2], (cls, r.prop))

    def disjoint(self, x):
        types = self.types(x)
        pairs = {tuple(sorted((a, b), key=curie)) for a in types
                 for b in self.ax.disjoint.get(a, ()) if b in types}
        for a, b in sorted(pairs, key=lambda pair: (curie(pair[0]), curie(pair[1]))):
            whom = self.ax.who_declares(a, b)
            text = (f"{curie(x)} is both {self._phrase(a, types[a])} and "
                    f"{self._phrase(b, types[b])}, which {whom} declares disjoint")
            yield Explanation(x, text, frozenset({x}) | types[a][2] | types[b][2], (a, b))

    def irreflexive(self, x):
        for p, o in self.f.out.get(x, ()):
            q = self.ax.has_kind(p, _IRREFLEXIVE) if o == x else None
            if q is not None:
                yield Explanation(x, f"{curie(x)} is its own {curie(p)}, but {curie(q)} is irreflexive "
                                     "(nothing is related to itself by it)", frozenset({x}), (p, q))

    def asymmetric(self, x):
        for p, y in self.f.out.get(x, ()):
            q = self.ax.has_kind(p, _ASYMMETRIC)
            if y == x or q is None:
                continue
            for p2, z in self.f.out.get(y, ()):
                if z == x and q in self.ax.prop_ancestors(p2):
                    text = (f"{curie(x)} and {curie(y)} are related both ways ({curie(p)}, {curie(p2)}), "
                            f"but {curie(q)} is asymmetric")
                    yield Explanation(x, text, frozenset({x, y}), (p, q))

    def functional(self, x):
        props = {q for p, _ in self.f.out.get(x, ()) for q in self.ax.prop_ancestors(p)
                 if _FUNCTIONAL in self.ax.kinds.get(q, ())}
        for q in sorted(props, key=str):
            values = self._values(x, q)
            if len(values) > 1:
                yield Explanation(x, f"{curie(x)} has {len(values)} values for {curie(q)}, which is "
                                     f"functional (at most one): {_listing(values)}",
                                  frozenset({x}) | _individuals(values), (q,))

    def cardinality(self, x):
        for cls, via in self.types(x).items():
            for r in self.ax.restrictions.get(cls, ()):
                if r.kind not in ("exactly", "max"):
                    continue
                values = self._values(x, r.prop)
                if len(values) > r.value:
                    bound = f"no {curie(r.prop)}" if r.value == 0 else \
                        f"{'exactly' if r.kind == 'exactly' else 'at most'} {r.value} {curie(r.prop)}"
                    text = (f"{curie(x)} is {self._phrase(cls, via)}, which has {bound}, "
                            f"but it has {len(values)}: {_listing(values)}")
                    yield Explanation(x, text, frozenset({x}) | _individuals(values) | via[2], (cls, r.prop))

    def inverse_functional(self, x):
        by_prop: dict = {}
        for s, p in self.f.inc.get(x, ()):
            q = self.ax.has_kind(p, _INVERSE_FUNCTIONAL)
            if q is not None:
                by_prop.setdefault(q, {}).setdefault(s, p)
        for q in sorted(by_prop, key=str):
            parents = by_prop[q]
            if len(parents) > 1:
                links = [f"{curie(s)} (by {curie(parents[s])})" for s in sorted(parents, key=str)]
                apart = self._apart(sorted(parents, key=str))
                yield Explanation(x, f"{curie(x)} is reached by {curie(q)} from {len(parents)} nodes, "
                                     f"{', '.join(links)}, but {curie(q)} is inverse functional "
                                     f"(a node has one parent){apart}",
                                  frozenset({x, *parents}), (q,))

    def _apart(self, parents) -> str:
        """Why the parents cannot be one node, where the rules see it."""
        for s1, s2 in combinations(parents, 2):
            t1, t2 = self.types(s1), self.types(s2)
            for a in sorted(t1, key=curie):
                for b in sorted(self.ax.disjoint.get(a, ()) & set(t2), key=curie):
                    return (f"; they cannot be one node: {curie(s1)} is a {curie(a)} "
                            f"and {curie(s2)} a {curie(b)}")
            for p, v in self.f.out.get(s1, ()):
                q = self.ax.has_kind(p, _FUNCTIONAL)
                for p2, w in self.f.out.get(s2, ()) if q is not None else ():
                    if q == self.ax.has_kind(p2, _FUNCTIONAL) and not _same(v, w):
                        return (f"; they cannot be one node: their {curie(q)} differ "
                                f"({curie(v)} and {curie(w)})")
        return ""


def _why(why: tuple) -> str:
    """The words for how a class was found (``_Rules._found``)."""
    if why[0] == "subject":
        return f"as the subject of {curie(why[1])}"
    text = f"as the {curie(why[1])} of {curie(why[2])}"
    return f"{text}, a {curie(why[3])}" if len(why) > 3 else text


def _individuals(values) -> frozenset:
    return frozenset(v for v in values if not isinstance(v, Literal))


def _same(a, b) -> bool:
    if a == b:
        return True
    if isinstance(a, Literal) and isinstance(b, Literal) and a.value is not None:
        return a.datatype == b.datatype and a.value == b.value
    return False


def _fits(value: Literal, datatype) -> bool:
    """Whether ``value`` lies in ``datatype``; unknown datatypes fit."""
    if datatype == XSD.string:
        return value.datatype in (None, XSD.string) and not value.language
    if datatype == XSD.boolean:
        return value.datatype == XSD.boolean and isinstance(value.value, bool)
    if datatype in _INTEGER_BOUNDS:
        number = value.value
        if value.datatype not in _INTEGER_BOUNDS or not isinstance(number, int) or isinstance(number, bool):
            return False
        low, high = _INTEGER_BOUNDS[datatype]
        return (low is None or number >= low) and (high is None or number <= high)
    return True


# ---------------------------------------------------------------------------
# Entry points


def explain(conflict: Iterable, triples: Iterable[tuple], axioms: Axioms) -> Optional[Explanation]:
    """The reason that involves most of ``conflict`` (individuals found
    inconsistent together, with their ``triples``), or ``None``."""
    wanted = frozenset(str(node) for node in conflict)
    facts = Facts(triples)
    rules = _Rules(facts, axioms)
    best, best_key = None, None
    for x in facts.nodes():
        for e in rules.all(x):
            named = {str(node) for node in e.nodes}
            key = (len(named & wanted), -e.rank, str(x) in wanted, -len(named))
            if best_key is None or key > best_key:
                best, best_key = e, key
    return best


def suspects(triples: Iterable[tuple], axioms: Axioms) -> list[frozenset]:
    """The node sets the rules flag in a whole module, in node order."""
    facts = Facts(triples)
    rules = _Rules(facts, axioms)
    return [e.nodes for x in facts.out for e in rules.all(x)]


def explain_unsatisfiable(cls: URIRef, axioms: Axioms, unsatisfiable) -> tuple[str, tuple]:
    """Why ``cls`` can have no instances, and the classes the reason names."""
    above = axioms.ancestors(cls)
    for a in sorted(above, key=curie):
        for b in sorted(axioms.disjoint.get(a, ()) & above, key=curie):
            if curie(a) < curie(b):
                return (f"{curie(cls)} is a subclass of both {curie(a)} and {curie(b)}, which "
                        f"{axioms.who_declares(a, b)} declares disjoint, so it can have no instances",
                        (a, b))
    for parent in sorted(axioms.supers.get(cls, ()), key=curie):
        if str(parent) in unsatisfiable and parent != cls:
            return (f"{curie(cls)} is a subclass of {curie(parent)}, which can have no instances",
                    (parent,))
    return (f"HermiT finds that {curie(cls)} can have no instances (it is equivalent to owl:Nothing)", ())
