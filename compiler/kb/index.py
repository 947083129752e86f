"""One pass over a graph, then checked, located reads: the base of extract.

``GraphIndex`` maps subject -> predicate -> objects, built by iterating the
graph once, so extraction costs dictionary lookups instead of one query per
node.  ``Reader`` reads through it and turns every broken expectation
(missing link, two values for a functional link, a dangling or shared node,
an index gap, an unknown kind, a node owned by another domain or problem)
into a ``KBError`` located by a breadcrumb.
"""
from __future__ import annotations

from typing import Iterable, Optional

from rdflib import Graph, Literal, URIRef

from .. import vocab as V
from .crumbs import Crumb, fail, push
from .iri import curie
from .kinds import IR_OF_KIND

_EMPTY: tuple = ()


class GraphIndex:
    """Subject -> predicate -> list of objects, for the whole graph."""

    def __init__(self, graph: Graph):
        table: dict = {}
        for s, p, o in graph.triples((None, None, None)):
            by_predicate = table.get(s)
            if by_predicate is None:
                by_predicate = table[s] = {}
            values = by_predicate.get(p)
            if values is None:
                by_predicate[p] = [o]
            else:
                values.append(o)
        self._table = table

    def objects(self, subject, predicate) -> list:
        return self._table.get(subject, {}).get(predicate, _EMPTY)

    def described(self, subject) -> bool:
        return subject in self._table

    def subjects_of_type(self, cls: URIRef) -> list:
        return [s for s, by_predicate in self._table.items()
                if cls in by_predicate.get(V.RDF.type, _EMPTY)]


def as_index(graph) -> GraphIndex:
    """``graph`` itself if already indexed, else its index."""
    return graph if isinstance(graph, GraphIndex) else GraphIndex(graph)


class Reader:
    """Checked reads of the nodes owned by one domain or problem.

    ``enter`` is called once per node a walk reaches through a tree link;
    reaching a node twice means two parents (or a cycle) and is refused, so
    every walk terminates."""

    def __init__(self, index: GraphIndex, owner_link: URIRef, owner: URIRef):
        self.index = index
        self._owner_link = owner_link
        self._owner = owner
        self._visited: set = set()

    def enter(self, node, crumb: Crumb) -> None:
        if not isinstance(node, URIRef):
            fail(crumb, f"expected an individual, found the literal {str(node)!r}")
        if node in self._visited:
            fail(crumb, f"{curie(node)} is reached twice: a node has one parent")
        self._visited.add(node)
        if not self.index.described(node):
            fail(crumb, f"dangling link: {curie(node)} is not described in the KB")
        owners = self.index.objects(node, self._owner_link)
        if list(owners) != [self._owner]:
            found = ", ".join(curie(o) for o in owners) or "nothing"
            fail(crumb, f"{curie(node)} should belong to {curie(self._owner)} "
                        f"({curie(self._owner_link)}), found {found}")

    # -- links --------------------------------------------------------------

    def one(self, node, prop: URIRef, crumb: Crumb):
        values = self.index.objects(node, prop)
        if len(values) == 1:
            return values[0]
        if not values:
            fail(crumb, f"missing link: {curie(node)} has no {curie(prop)}")
        fail(crumb, f"{curie(node)} has {len(values)} values for {curie(prop)}, expected one")

    def optional(self, node, prop: URIRef, crumb: Crumb):
        values = self.index.objects(node, prop)
        if len(values) > 1:
            fail(crumb, f"{curie(node)} has {len(values)} values for {curie(prop)}, expected at most one")
        return values[0] if values else None

    def ordered(self, node, props: Iterable[URIRef], index_prop: URIRef, crumb: Crumb) -> list:
        """The (child, link) pairs of ``node`` along ``props``, sorted by
        ``index_prop``, which must run 0, 1, ... without gap or repeat."""
        pairs = [(child, prop) for prop in props for child in self.index.objects(node, prop)]
        if not pairs:
            return []
        for child, _ in pairs:
            if isinstance(child, URIRef) and not self.index.described(child):
                fail(crumb, f"dangling link: {curie(child)} is not described in the KB")
        keyed = sorted(((self.integer(child, index_prop, crumb), str(child), child, prop)
                        for child, prop in pairs))
        found = [k[0] for k in keyed]
        if found != list(range(len(pairs))):
            fail(crumb, f"{curie(index_prop)} of the {'/'.join(curie(p) for p in props)} "
                        f"children of {curie(node)} are {found}, expected 0..{len(pairs) - 1}")
        return [(child, prop) for _, _, child, prop in keyed]

    def children(self, node, prop: URIRef, index_prop: URIRef, crumb: Crumb) -> list:
        return [child for child, _ in self.ordered(node, (prop,), index_prop, crumb)]

    # -- literals -------------------------------------------------------------

    def string(self, node, prop: URIRef, crumb: Crumb) -> str:
        return self._string(node, prop, self.one(node, prop, crumb), crumb)

    def optional_string(self, node, prop: URIRef, crumb: Crumb) -> Optional[str]:
        value = self.optional(node, prop, crumb)
        return None if value is None else self._string(node, prop, value, crumb)

    def integer(self, node, prop: URIRef, crumb: Crumb) -> int:
        value = self.one(node, prop, crumb)
        number = value.value if isinstance(value, Literal) else None
        if not isinstance(number, int) or isinstance(number, bool) or number < 0:
            fail(crumb, f"{curie(prop)} of {curie(node)} must be a non-negative integer, found {value!s}")
        return number

    def boolean(self, node, prop: URIRef, crumb: Crumb) -> bool:
        value = self.one(node, prop, crumb)
        if not isinstance(value, Literal) or not isinstance(value.value, bool):
            fail(crumb, f"{curie(prop)} of {curie(node)} must be a boolean, found {value!s}")
        return value.value

    def _string(self, node, prop, value, crumb) -> str:
        if not isinstance(value, Literal) or value.language or value.datatype not in (None, V.XSD.string):
            fail(crumb, f"{curie(prop)} of {curie(node)} must be a plain string, found {value.n3()}")
        return str(value)

    # -- kinds ----------------------------------------------------------------

    def kind(self, node, allowed, crumb: Crumb, expected: str) -> URIRef:
        """The one kind class of tree node ``node``; it must be in ``allowed``."""
        kinds = [t for t in self.index.objects(node, V.RDF.type) if t in IR_OF_KIND]
        here = push(crumb, curie(node))
        if not kinds:
            types = ", ".join(curie(t) for t in self.index.objects(node, V.RDF.type)) or "none"
            fail(here, f"node of unknown kind (types: {types}); expected {expected}")
        if len(kinds) > 1:
            fail(here, f"node has {len(kinds)} kinds ({', '.join(curie(k) for k in kinds)}), expected one")
        if kinds[0] not in allowed:
            fail(here, f"expected {expected}, found {curie(kinds[0])}")
        return kinds[0]

    def expect_type(self, node, cls: URIRef, crumb: Crumb) -> None:
        if cls not in self.index.objects(node, V.RDF.type):
            fail(crumb, f"{curie(node)} should be a {curie(cls)}")

    def one_of_types(self, node, classes, crumb: Crumb) -> URIRef:
        """The one class among ``classes`` that ``node`` has."""
        found = [c for c in classes if c in self.index.objects(node, V.RDF.type)]
        if len(found) != 1:
            wanted = " or ".join(curie(c) for c in classes)
            fail(crumb, f"{curie(node)} should be exactly one of {wanted}")
        return found[0]
