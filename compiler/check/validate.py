"""SHACL validation: the structural invariants of a knowledge base.

    validate(graph) -> Report of Findings, one per sh:ValidationResult

The shapes (``shapes/*.ttl``, loaded once) state the invariants that
extraction and the PDDL writer rely on, one named shape per invariant;
a finding's ``code`` is that shape's local name.  pySHACL runs over the
data graph as asserted (no RDFS/OWL inference, no TBox: extraction reads
asserted structure only) and in place, since no shape has a rule that
writes.  A wrong KB is a report; only broken shapes (or pySHACL) raise.

Where a finding comes from and what it says:

* ``focus`` is the CURIE of the result's focus node, ``related`` that of
  its value node when the value is another individual;
* ``message`` is the shape's sh:message with ``{$this}``, ``{$value}`` and
  ``{$path}`` filled in (pySHACL fills them for SPARQL constraints only)
  and every IRI written as a CURIE;
* ``breadcrumb`` leads from the domain down to the focus node, found by
  walking the part links (sections, declarations, tree links) upward.

``validate_split`` checks a KB module by module (``reason_modules``: a
domain with its problems, disconnected from the rest, so that a node's
findings depend on its module alone) and caches each module's findings by
its content (``cache``): an unchanged domain is not validated again.  The
modules not in the cache are validated together, in one pySHACL run, and
the findings shared out by their focus node.  Each SPARQL text of the
shapes is parsed once per process (``_QueryOnce``).
"""
from __future__ import annotations

import re
from dataclasses import replace
from functools import lru_cache
from importlib import resources
from typing import Optional

from rdflib import Graph, Literal, URIRef
from rdflib.namespace import OWL, RDF, SH

from .. import vocab as V
from ..recursion import deep_recursion
from ..kb.iri import curie, domain_prefix
from ..kb.kinds import IR_OF_KIND, keyword, label
from ..timing import timing
from .cache import Cache, StoredFindings, code_fingerprint, tagged_key
from .reason_modules import KbSplit
from .report import ERROR, WARNING, Finding, Report, sorted_findings

SHAPES_NS = "https://w3id.org/owl2pddl/shapes#"

#: rdflib evaluates a property path recursively, one level per tree level;
#: formulas thousands deep are legal (see owl2pddl.pddl.parser).
_RECURSION_LIMIT = 100_000

_PLACEHOLDER = re.compile(r"\{[$?](this|value|path)\}")
_IRI = re.compile(r"https?://[^\s,;()\[\]{}<>\"']+")


@lru_cache(maxsize=1)
def shapes_graph() -> Graph:
    """The union of the shipped shapes files, parsed once."""
    graph = Graph()
    for entry in sorted(resources.files("owl2pddl.shapes").iterdir(), key=lambda e: e.name):
        if entry.name.endswith(".ttl"):
            graph.parse(data=entry.read_text("utf-8"), format="turtle")
    return graph


def validate(graph: Graph, *, kb_file: str = "", domains: Optional[list[str]] = None) -> Report:
    """Check ``graph`` against the shapes.  ``domains`` (KB ids) limits the
    check to the triples of those domains and their problems (what the
    store says a domain owns); a reference into another domain then reads
    as undeclared."""
    stored = _kb_ids(graph)
    ids = sorted(domains) if domains is not None else stored
    data = graph if set(ids) >= set(stored) else _owned_by(graph, ids)
    findings = [f for _, f in _run_shapes(data, kb_file)]
    return Report(tuple(sorted_findings(_merged(findings))),
                  checked=(f"SHACL shapes on {len(ids)} domain(s)",))


#: Bump when what a stored SHACL verdict holds changes.
SHACL_CACHE_TAG = "shacl v1"


def validate_split(graph: Graph, split: KbSplit, *, kb_file: str = "",
                   cache: Optional[Cache] = None, domains: Optional[int] = None) -> Report:
    """``validate(graph)``, module by module of ``split`` (``graph`` cut by
    ``reason_modules.split_kb``), each module's findings read from and
    written to ``cache``.  The same findings as ``validate(graph)``: a
    module shares no node with another, only the vocabulary and the
    shared triples, which go with every module.  ``domains`` is how many
    domains the report says were checked (default: the modules' own)."""
    modules = split.modules
    keys = [tagged_key(SHACL_CACHE_TAG, code_fingerprint(), split.aside_document, document)
            for document in split.documents]
    found: dict[int, tuple[Finding, ...]] = {}
    if cache is not None:
        for k, key in enumerate(keys):
            record = cache.get_findings(key, "shacl")
            if record is not None:
                found[k] = record.findings
    pending = [k for k in range(len(modules)) if k not in found]
    loose: list[Finding] = []
    if pending:
        with timing(f"SHACL over {len(pending)} of {len(modules)} module(s)"):
            data = graph if len(pending) == len(modules) else _union(graph, split, pending)
            results = _run_shapes(data, "")
        mine: dict[int, list[Finding]] = {k: [] for k in pending}
        for focus, finding in results:
            k = split.module_of(focus)
            if k in mine:
                mine[k].append(finding)
            else:
                loose.append(finding)
        for k in pending:
            found[k] = tuple(sorted_findings(_merged(mine[k])))
            if cache is not None and not loose:  # each finding has its module: the verdicts stand alone
                cache.put_findings(keys[k], "shacl", StoredFindings(found[k]))
    findings = [replace(f, file=kb_file) for k in range(len(modules)) for f in found[k]]
    findings += [replace(f, file=kb_file) for f in _merged(loose)]
    if domains is None:
        domains = len({i for m in modules for i in m.domains})
    return Report(tuple(sorted_findings(findings)), checked=(f"SHACL shapes on {domains} domain(s)",))


def _union(graph: Graph, split: KbSplit, which: list[int]) -> Graph:
    """The triples of the modules ``which`` and the triples set aside."""
    data = Graph()
    for prefix, namespace in graph.namespaces():
        data.bind(prefix, namespace, override=True, replace=True)
    for k in which:
        data.addN((s, p, o, data) for s, p, o in split.modules[k].triples)
    data.addN((s, p, o, data) for s, p, o in split.aside)
    return data


def _run_shapes(data: Graph, kb_file: str) -> list[tuple[object, Finding]]:
    """pySHACL's results on ``data`` as (focus node, finding) pairs."""
    import pyshacl  # heavy; only validation needs it

    with deep_recursion(_RECURSION_LIMIT):
        _, results, _ = pyshacl.validate(
            _QueryOnce.view(data), shacl_graph=shapes_graph(), advanced=True, inference="none",
            inplace=True, allow_warnings=True)
    if not isinstance(results, Graph):  # pySHACL reports a broken shape this way
        raise RuntimeError(f"the SHACL shapes are broken: {results}")
    return _findings(results, data, kb_file)


class _QueryOnce(Graph):
    """A view of a graph (its store and identifier: the same triples, no
    copy) whose ``query`` parses and translates each SPARQL text once per
    process.  pySHACL queries the data graph with the same texts (each
    SPARQL target and constraint of the shapes) on every validation, and
    rdflib's parser takes a quarter of a second for them each time: most
    of what validating a small module costs."""

    @classmethod
    def view(cls, graph: Graph) -> Graph:
        if type(graph) is not Graph:  # a Dataset or another view: as it is
            return graph
        return cls(store=graph.store, identifier=graph.identifier,
                   namespace_manager=graph.namespace_manager)

    def query(self, query_object, processor="sparql", result="sparql", initNs=None,  # noqa: N803
              initBindings=None, use_store_provided=True, **kwargs):  # noqa: N803
        if isinstance(query_object, str):
            namespaces = initNs or dict(self.namespaces())
            query_object = _translated(query_object, tuple(sorted(namespaces.items())))
        return super().query(query_object, processor, result, initNs, initBindings,
                             use_store_provided, **kwargs)


@lru_cache(maxsize=256)
def _translated(text: str, namespaces: tuple):
    """The rdflib algebra of a SPARQL query (what ``prepareQuery`` makes)."""
    from rdflib.plugins.sparql.algebra import translateQuery
    from rdflib.plugins.sparql.parser import parseQuery

    return translateQuery(parseQuery(text), initNs=dict(namespaces))


def _kb_ids(graph: Graph) -> list[str]:
    return sorted(str(i) for d in graph.subjects(RDF.type, V.PlanningDomain)
                  for i in graph.objects(d, V.kbId))


def _owned_by(graph: Graph, ids: list[str]) -> Graph:
    """The triples whose subject or object lies below one of the domains
    (``owl2pddl.kb.store``: what removing those domains would delete)."""
    prefixes = tuple(domain_prefix(i) for i in ids)
    data = Graph()
    data.addN((s, p, o, data) for s, p, o in graph
              if str(s).startswith(prefixes) or isinstance(o, URIRef) and str(o).startswith(prefixes))
    return data


# ---------------------------------------------------------------------------
# Results -> findings


def _findings(results: Graph, data: Graph, kb_file: str) -> list[tuple[object, Finding]]:
    crumbs = _Breadcrumbs(data)
    shapes = shapes_graph()
    findings = []
    for result in results.subjects(RDF.type, SH.ValidationResult):
        focus = results.value(result, SH.focusNode)
        value = results.value(result, SH.value)
        trail = crumbs.trail(focus)
        findings.append((focus, Finding(
            file=kb_file, check="shacl",
            code=_code(shapes, results.value(result, SH.sourceShape)),
            message=_message(shapes, results, result, focus, value),
            focus=_show(focus), breadcrumb=trail,
            related=(curie(str(value)),) if isinstance(value, URIRef) and value != focus else (),
            severity=ERROR if results.value(result, SH.resultSeverity) == SH.Violation else WARNING,
            domain=crumbs.kb_id(focus))))
    return findings


def _merged(findings: list[Finding]) -> list[Finding]:
    """One finding per node and invariant: results that differ only in
    their value (sh:equals reports each differing value) share one, with
    all the values as ``related``."""
    merged: dict = {}
    for f in findings:
        key = replace(f, related=())
        merged[key] = merged.get(key, ()) + f.related
    return [replace(key, related=tuple(sorted(set(related)))) for key, related in merged.items()]


def _code(shapes: Graph, source) -> str:
    """The local name of the named shape that ``source`` is, or is part of
    (a blank property shape of a group, a member of an sh:or list)."""
    todo, seen = [source], set()
    while todo:
        node = todo.pop(0)
        if isinstance(node, URIRef) and str(node).startswith(SHAPES_NS):
            return str(node)[len(SHAPES_NS):]
        if node in seen:
            continue
        seen.add(node)
        todo.extend(shapes.subjects(None, node))
    raise ValueError(f"result from a shape outside {SHAPES_NS}: {source!r}")


def _message(shapes: Graph, results: Graph, result, focus, value) -> str:
    """The result's message; a SPARQL constraint's own (which pySHACL
    reports beside its shape's) wins, as it says more."""
    general = {str(m) for m in shapes.objects(results.value(result, SH.sourceShape), SH.message)}
    messages = sorted(str(m) for m in results.objects(result, SH.resultMessage))
    specific = [m for m in messages if m not in general]
    text = (specific or messages or ["violates a shape"])[0]
    path = results.value(result, SH.resultPath)
    fill = {"this": focus, "value": value, "path": path}
    text = _PLACEHOLDER.sub(lambda m: _show(fill[m.group(1)]), text)
    return _IRI.sub(lambda m: curie(m.group(0)), text)


def _show(term) -> str:
    if term is None:
        return "nothing"
    if isinstance(term, URIRef):
        return curie(str(term))
    if isinstance(term, Literal):
        return f'"{term}"'
    return str(term)


# ---------------------------------------------------------------------------
# Breadcrumbs

#: Links from a node to its parts; walked upward to find where a node is.
_PART_LINKS = (
    V.definesType, V.hasProblem, V.hasAction, V.hasDerivedPredicate, V.hasPredicate, V.hasFunction,
    V.hasConstant, V.hasTypeDeclaration, V.hasRequirement, V.hasObject,
    V.hasInitialState, V.hasGoalState, V.hasTrajectoryConstraints, V.hasMetric,
    V.hasPrecondition, V.hasEffect, V.hasDurationConstraint, V.hasParameter,
    V.bindsVariable, V.eitherType, V.hasMember, V.hasRootNode, V.hasInitialFact,
    V.hasOperand, V.hasAntecedent, V.hasConsequent, V.hasBody, V.hasCondition,
    V.hasArgument, V.hasFluentTerm, V.hasValueExpression, V.hasNumericBound, V.hasTime,
)
_SECTION_WORDS = {
    V.hasPrecondition: "precondition", V.hasEffect: "effect", V.hasDurationConstraint: "duration",
    V.hasGoalState: "goal", V.hasTrajectoryConstraints: "constraints",
    V.hasInitialState: "init", V.hasMetric: "metric",
}
_NAMED_WORDS = {
    V.PlanningProblem: "problem", V.DomainAction: "action", V.DomainPredicate: "predicate",
    V.Function: "function", V.DomainConstant: "constant", V.ProblemObject: "object",
    V.DomainRequirement: "requirement", V.ActionParameter: "parameter",
    V.SignatureParameter: "parameter", V.DerivedParameter: "parameter",
    V.QuantifiedVariable: "variable",
}


class _Breadcrumbs:
    """Where a node lies: its chain of parents, up to a domain.  The parent
    index is built on the first question (a conforming KB needs none)."""

    def __init__(self, data: Graph):
        self._data = data
        self._parents: Optional[dict] = None

    def trail(self, node) -> tuple[str, ...]:
        chain = self._chain(node)
        if not chain or V.PlanningDomain not in self._types(chain[0][0]):
            return ()
        return tuple(self._label(n, link) for n, link in chain)

    def kb_id(self, node) -> str:
        chain = self._chain(node)
        if chain:
            kb = self._data.value(chain[0][0], V.kbId)
            if kb is not None:
                return str(kb)
        text = str(node) if isinstance(node, URIRef) else ""
        return text[len(V.KB_BASE):].partition("/")[0] if text.startswith(V.KB_BASE) else ""

    def _chain(self, node) -> list:
        """(node, link from its parent) pairs, from the topmost ancestor
        down to ``node``; a cycle stops the walk."""
        if not isinstance(node, URIRef):
            return []
        if self._parents is None:
            self._parents = {}
            for p in _PART_LINKS:  # a section's link wins over a stray tree link
                for s, o in self._data.subject_objects(p):
                    self._parents.setdefault(o, (s, p))
        chain, seen = [], set()
        while node is not None and node not in seen:
            seen.add(node)
            parent, link_up = self._parents.get(node, (None, None))
            chain.append((node, link_up))
            node = parent
        chain.reverse()
        return chain

    def _types(self, node) -> set:
        return set(self._data.objects(node, RDF.type))

    def _label(self, node, link) -> str:
        data, types = self._data, self._types(node)
        if V.PlanningDomain in types:
            return str(data.value(node, V.kbId) or curie(str(node)))
        if link in _SECTION_WORDS:
            durative = link == V.hasPrecondition and V.DurativeAction in self._types(
                self._parents.get(node, (None,))[0])
            return "condition" if durative else _SECTION_WORDS[link]
        word = self._word(node, types)
        if link not in _ORDERED_LINKS or word.endswith(")") and link not in _TREE_LINKS:
            return word  # a declaration is known by its name
        index = data.value(node, V.hasPosition)
        index = data.value(node, V.hasArgumentIndex) if index is None else index
        return word if index is None else f"{word}[{index}]"

    def _word(self, node, types: set) -> str:
        data = self._data
        for cls, word in _NAMED_WORDS.items():
            if cls in types:
                return label(word, str(data.value(node, V.pddlName)))
        if V.DerivedPredicate in types:
            return label("derived", _name(data, data.value(node, V.derivesPredicate)))
        if V.TypeDeclaration in types:
            return "type-declaration"
        if OWL.Class in types:
            return label("type", _name(data, node))
        kinds = [t for t in types if t in IR_OF_KIND]
        if len(kinds) != 1:
            return curie(str(node))
        cls, op = IR_OF_KIND[kinds[0]]
        named = data.value(node, V.refersToPredicate) or data.value(node, V.assignsFluent) \
            or data.value(node, V.refersToFunction)
        return label(keyword(cls, op), _name(data, named) if named is not None else None)


#: Links whose children carry their index in the parent's list.
_ORDERED_LINKS = frozenset({
    V.hasAction, V.hasDerivedPredicate, V.hasPredicate, V.hasFunction, V.hasConstant,
    V.hasTypeDeclaration, V.hasRequirement, V.hasObject, V.hasParameter, V.bindsVariable,
    V.hasMember, V.hasInitialFact, V.hasOperand, V.hasArgument, V.hasNumericBound,
})


_TREE_LINKS = frozenset({V.hasInitialFact, V.hasOperand, V.hasArgument, V.hasNumericBound})


def _name(data: Graph, node) -> Optional[str]:
    name = data.value(node, V.pddlName) if node is not None else None
    return str(name) if name is not None else None
