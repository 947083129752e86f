"""RDF -> IR: read a stored domain or problem back, refusing broken graphs.

For every IR value ``d`` and ``p`` (well formed, as the front end makes
them)::

    extract_domain(populate_domain(d, id), id) == d
    extract_problem(populate_domain(d, id) + populate_problem(p, id), id, p.name) == p

The graph is indexed once per call (pass a ``GraphIndex`` to share one
index between calls).  Nothing is assumed about IRIs beyond the domain's
(``KB_BASE/<id>/domain``): every other node is found by following links,
and a missing or dangling link, two values for a functional link, an index
gap, a node of unknown kind or owned by another domain or problem is a
``KBError`` whose breadcrumb leads from the domain to the node.  Only
asserted triples are read; ``rdfs:subClassOf`` axioms and anything a
reasoner may add (inferred types) are ignored -- except that
``extract_problem`` takes ``object_types``, the PDDL types a reasoner
inferred for objects that declare none (``check.reason.inferred_object_types``).
"""
from __future__ import annotations

from typing import Mapping, Optional, Union

from rdflib import Graph, URIRef

from .. import ir
from .. import vocab as V
from ..errors import KBError
from .crumbs import Crumb, fail, push
from .index import GraphIndex, Reader, as_index
from .iri import check_kb_id, curie, domain_iri
from .kinds import EFFECT, EXPRESSION, FORMULA, INIT
from .read import Names, TreeReader

GraphLike = Union[Graph, GraphIndex]

_STRUCTURE_KINDS = (V.InstantaneousAction, V.DurativeAction, V.DerivedPredicate)


def list_domains(graph: GraphLike) -> list[str]:
    """The ids of the domains stored in ``graph``, sorted."""
    index = as_index(graph)
    ids = []
    for node in index.subjects_of_type(V.PlanningDomain):
        values = index.objects(node, V.kbId)
        if not values:
            continue  # a PlanOnto domain owl2pddl did not store
        kb_id = str(values[0])
        if len(values) > 1 or node != domain_iri(kb_id):
            raise KBError(f"{curie(node)} does not match its {curie(V.kbId)} {values[0]!s}")
        ids.append(kb_id)
    return sorted(ids)


def list_problems(graph: GraphLike, kb_id: str) -> list[str]:
    """The names of the problems of domain ``kb_id``, in stored order
    (``o2p:hasPosition``; problems without one follow, by name)."""
    reader = _DomainReader(as_index(graph), kb_id)
    return [name for name, _ in reader.problems()]


def extract_domain(graph: GraphLike, kb_id: str) -> ir.Domain:
    return _DomainReader(as_index(graph), kb_id).domain()


def extract_problem(graph: GraphLike, kb_id: str, name: str,
                    object_types: Optional[Mapping[str, str]] = None) -> ir.Problem:
    """Problem ``name`` (compared case-insensitively) of domain ``kb_id``.

    ``object_types`` (object name -> PDDL type) types the objects that
    declare no type, as a reasoner inferred them; such an object may then
    be a ``plan:ProblemObject`` by inference only (the range of
    ``plan:hasObject``).  Declared types always win."""
    domain = _DomainReader(as_index(graph), kb_id)
    for found, node in domain.problems():
        if found.lower() == name.lower():
            return _ProblemReader(domain, node, object_types or {}).problem()
    known = ", ".join(n for n, _ in domain.problems()) or "none"
    raise KBError(f"no problem named '{name}' (problems of {kb_id}: {known})", breadcrumb=[kb_id])


def _section(reader: Reader, trees: TreeReader, owner, prop, cls, slot, scope, crumb, word):
    """The tree of ``owner``'s section along ``prop``, or ``None``."""
    section = reader.optional(owner, prop, crumb)
    if section is None:
        return None
    here = push(crumb, word)
    reader.enter(section, here)
    reader.expect_type(section, cls, here)
    return trees.read(reader.one(section, V.hasRootNode, here), slot, scope, here)


def _requirements(reader: Reader, owner, crumb: Crumb) -> tuple[str, ...]:
    flags = []
    for i, node in enumerate(reader.children(owner, V.hasRequirement, V.hasPosition, crumb)):
        here = push(crumb, f"requirement[{i}]")
        reader.enter(node, here)
        reader.expect_type(node, V.DomainRequirement, here)
        flags.append(reader.string(node, V.pddlName, here))
    return tuple(flags)


class _DomainReader:
    """Reads the domain ``kb_id``: its declarations first (what trees refer
    to), then, on demand, its structures."""

    def __init__(self, index: GraphIndex, kb_id: str):
        self._kb_id = check_kb_id(kb_id)
        self.index = index
        self.iri = domain_iri(kb_id)
        if V.PlanningDomain not in index.objects(self.iri, V.RDF.type):
            known = ", ".join(list_domains(index)) or "none"
            raise KBError(f"no domain with id '{kb_id}' in the KB (domains: {known})")
        self._r = Reader(index, V.belongsToDomain, self.iri)
        self.crumb: Crumb = (kb_id, None)
        self.names = self._declarations()

    def _declarations(self) -> Names:
        r, crumb = self._r, self.crumb
        types = {cls: r.string(cls, V.pddlName, push(crumb, curie(cls)))
                 for cls in self.index.objects(self.iri, V.definesType)}
        self._trees = TreeReader(r, Names({}, {}, {}, types))
        self._constants = self._typed_entries(V.hasConstant, V.DomainConstant, "constant")
        self._predicates = self._signatures(V.hasPredicate, V.DomainPredicate, "predicate")
        self._functions = self._signatures(V.hasFunction, V.Function, "function")
        return Names(
            predicates={node: decl.name for node, decl in self._predicates},
            functions={node: decl.name for node, decl in self._functions},
            constants={node: entry.name for node, entry in self._constants},
            types=types)

    def _typed_entries(self, prop, cls, word) -> list:
        entries = []
        for i, node in enumerate(self._r.children(self.iri, prop, V.hasPosition, self.crumb)):
            here = push(self.crumb, f"{word}[{i}]")
            self._r.enter(node, here)
            self._r.expect_type(node, cls, here)
            name = self._r.string(node, V.pddlName, here)
            entries.append((node, ir.TypedName(name, self._trees.type_ref(node, here))))
        return entries

    def _signatures(self, prop, cls, word) -> list:
        decls = []
        for i, node in enumerate(self._r.children(self.iri, prop, V.hasPosition, self.crumb)):
            here = push(self.crumb, f"{word}[{i}]")
            self._r.enter(node, here)
            self._r.expect_type(node, cls, here)
            name = self._r.string(node, V.pddlName, here)
            at = push(self.crumb, f"{self._kb_id}:{name}")
            params, _ = self._trees.variables(node, V.hasParameter, V.SignatureParameter, at, "parameter")
            if cls == V.Function:
                decls.append((node, ir.FunctionDecl(name, params, self._trees.type_ref(node, at))))
            else:
                decls.append((node, ir.PredicateDecl(name, params)))
        return decls

    def problems(self) -> list[tuple[str, URIRef]]:
        found = []
        for node in self.index.objects(self.iri, V.hasProblem):
            here = push(self.crumb, curie(node))
            if V.PlanningProblem not in self.index.objects(node, V.RDF.type):
                fail(here, f"{curie(node)} should be a {curie(V.PlanningProblem)}")
            name = self._r.string(node, V.pddlName, here)
            positioned = self.index.objects(node, V.hasPosition)
            key = (0, self._r.integer(node, V.hasPosition, here)) if positioned else (1, 0)
            found.append((key, name.lower(), name, node))
        return [(name, node) for _, _, name, node in sorted(found)]

    def domain(self) -> ir.Domain:
        r, trees = self._r, TreeReader(self._r, self.names)
        return ir.Domain(
            name=r.string(self.iri, V.pddlName, self.crumb),
            requirements=_requirements(r, self.iri, self.crumb),
            types=self._type_declarations(),
            constants=tuple(entry for _, entry in self._constants),
            predicates=tuple(decl for _, decl in self._predicates),
            functions=tuple(decl for _, decl in self._functions),
            constraints=_section(r, trees, self.iri, V.hasTrajectoryConstraints,
                                 V.TrajectoryConstraints, FORMULA, {}, self.crumb, "constraints"),
            structures=self._structures(trees))

    def _type_declarations(self) -> tuple[ir.TypeDecl, ...]:
        decls = []
        for i, node in enumerate(self._r.children(self.iri, V.hasTypeDeclaration, V.hasPosition, self.crumb)):
            here = push(self.crumb, f"type[{i}]")
            self._r.enter(node, here)
            self._r.expect_type(node, V.TypeDeclaration, here)
            name = self._trees.type_name(self._r.one(node, V.declaresType, here), here)
            decls.append(ir.TypeDecl(name, self._trees.type_ref(node, here, V.parentType)))
        return tuple(decls)

    def _structures(self, trees: TreeReader) -> tuple:
        links = (V.hasAction, V.hasDerivedPredicate)
        out = []
        for i, (node, link) in enumerate(self._r.ordered(self.iri, links, V.hasPosition, self.crumb)):
            here = push(self.crumb, f"structure[{i}]")
            self._r.enter(node, here)
            kind = self._r.one_of_types(node, _STRUCTURE_KINDS, here)
            if (kind == V.DerivedPredicate) != (link == V.hasDerivedPredicate):
                fail(here, f"{curie(node)} is a {curie(kind)} linked by {curie(link)}")
            if kind == V.DerivedPredicate:
                out.append(self._derived(trees, node))
            else:
                out.append(self._action(trees, node, kind == V.DurativeAction))
        return tuple(out)

    def _action(self, trees: TreeReader, node, durative: bool):
        r = self._r
        name = r.string(node, V.pddlName, push(self.crumb, curie(node)))
        crumb: Crumb = (f"{self._kb_id}:{name}", None)
        params, scope = trees.variables(node, V.hasParameter, V.ActionParameter, crumb, "parameter")

        def section(prop, cls, slot, word):
            return _section(r, trees, node, prop, cls, slot, scope, crumb, word)

        effect = section(V.hasEffect, V.ActionEffect, EFFECT, "effect")
        if not durative:
            return ir.Action(name, params, section(V.hasPrecondition, V.ActionPrecondition,
                                                   FORMULA, "precondition"), effect)
        return ir.DurativeAction(
            name, params,
            section(V.hasDurationConstraint, V.DurationConstraint, FORMULA, "duration"),
            section(V.hasPrecondition, V.ActionPrecondition, FORMULA, "condition"), effect)

    def _derived(self, trees: TreeReader, node) -> ir.DerivedPredicate:
        r = self._r
        at = push(self.crumb, curie(node))
        target = r.one(node, V.derivesPredicate, at)
        name = self.names.predicates.get(target)
        if name is None:
            fail(at, f"{curie(target)} is not a declared predicate of this domain")
        crumb: Crumb = (f"{self._kb_id}:{name}", None)
        params, scope = trees.variables(node, V.hasParameter, V.DerivedParameter, crumb, "parameter")
        body = trees.read(r.one(node, V.hasRootNode, crumb), FORMULA, scope, push(crumb, "body"))
        return ir.DerivedPredicate(name, params, body)


class _ProblemReader:
    def __init__(self, domain: _DomainReader, node: URIRef, object_types: Mapping[str, str]):
        self._iri = node
        self._object_types = object_types
        self._r = Reader(domain.index, V.belongsToProblem, node)
        name = self._r.string(node, V.pddlName, domain.crumb)
        self._crumb: Crumb = (f"{domain.crumb[0]}:{name}", None)
        self._name = name
        self._domain = domain

    def problem(self) -> ir.Problem:
        r, crumb, iri = self._r, self._crumb, self._iri
        declared = self._domain.names
        trees = TreeReader(r, declared)
        objects = []
        for i, node in enumerate(r.children(iri, V.hasObject, V.hasPosition, crumb)):
            here = push(crumb, f"object[{i}]")
            r.enter(node, here)
            objects.append((node, self._object(trees, node, here)))
        names = Names(declared.predicates, declared.functions,
                      {**declared.constants, **{n: e.name for n, e in objects}}, declared.types)
        trees = TreeReader(r, names)
        return ir.Problem(
            name=self._name,
            domain_name=r.string(iri, V.domainName, crumb),
            requirements=_requirements(r, iri, crumb),
            objects=tuple(entry for _, entry in objects),
            init=self._init(trees),
            goal=_section(r, trees, iri, V.hasGoalState, V.GoalState, FORMULA, {}, crumb, "goal"),
            constraints=_section(r, trees, iri, V.hasTrajectoryConstraints,
                                 V.TrajectoryConstraints, FORMULA, {}, crumb, "constraints"),
            metric=self._metric(trees))

    def _object(self, trees: TreeReader, node, here) -> ir.TypedName:
        r, inferred = self._r, None
        if self._object_types and not (r.index.objects(node, V.declaredType)
                                       or r.index.objects(node, V.eitherType)):
            inferred = self._object_types.get(r.string(node, V.pddlName, here))
            if inferred is not None and inferred not in self._domain.names.types.values():
                fail(here, f"inferred type '{inferred}' is not a type of this domain")
        if inferred is None:
            r.expect_type(node, V.ProblemObject, here)
        name = r.string(node, V.pddlName, here)
        return ir.TypedName(name, trees.type_ref(node, here) if inferred is None else inferred)

    def _init(self, trees: TreeReader) -> tuple:
        r, crumb = self._r, self._crumb
        state = r.one(self._iri, V.hasInitialState, crumb)
        here = push(crumb, "init")
        r.enter(state, here)
        r.expect_type(state, V.InitialState, here)
        return tuple(trees.read(node, INIT, {}, push(crumb, f"init[{i}]"))
                     for i, node in enumerate(r.children(state, V.hasInitialFact, V.hasPosition, here)))

    def _metric(self, trees: TreeReader):
        r = self._r
        node = r.optional(self._iri, V.hasMetric, self._crumb)
        if node is None:
            return None
        here = push(self._crumb, "metric")
        r.enter(node, here)
        kind = r.one_of_types(node, tuple(V.METRIC_CLASSES.values()), here)
        direction = next(d for d, cls in V.METRIC_CLASSES.items() if cls == kind)
        expr = trees.read(r.one(node, V.hasValueExpression, here), EXPRESSION, {}, here)
        return ir.Metric(direction, expr)
