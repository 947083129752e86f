"""IR -> RDF: a domain or a problem as a graph of individuals.

``populate_domain(d, id)`` and ``populate_problem(p, id)`` return new graphs;
``extract`` reads them back to equal IR values.  The IRI scheme is described
in ``owl2pddl.kb.iri``; the ontology in ``ontologies/planning.ttl``.

What a graph holds, and in which form:

* one individual per declaration and per IR node, under the domain's prefix
  (a problem's under its own IRI), each with ``plan:belongsToDomain`` (or
  ``o2p:belongsToProblem``); no blank nodes;
* names in ``o2p:pddlName`` with their exact spelling; references resolved
  to the individual they name (a parameter, bound variable, constant,
  object, predicate, function), never by text;
* order as ``o2p:hasPosition`` (declarations, structures, operands, initial
  facts, requirements) or ``plan:hasArgumentIndex`` (arguments, parameters,
  variables, either members), 0-based and gapless;
* numbers as ``o2p:lexicalForm`` xsd:string literals, so ``"5.0"``,
  ``"05"`` and ``"-0.5"`` come back byte for byte (a numeric datatype would
  be normalized by RDF tools);
* requirements as ``plan:DomainRequirement`` individuals with the declared
  spelling (``:STRIPS`` stays ``:STRIPS``).

A problem refers to its domain's predicates, functions, constants and types
by the IRIs the domain's graph gives them; extraction needs both graphs.
"""
from __future__ import annotations

from typing import Optional

from rdflib import Graph, Literal, URIRef

from .. import ir
from .. import vocab as V
from .crumbs import push
from .emit import Refs, Sink, TreeWriter, TypeClasses, to_graph
from .hierarchy import write_type_classes
from .iri import (
    LocalNames, check_kb_id, domain_iri, domain_prefix, problem_iri,
    requirement_segment, segment,
)
from .kinds import EFFECT, EXPRESSION, FORMULA, INIT

#: Section property, section class, root segment, slot, for each section.
_PRECONDITION = (V.hasPrecondition, V.ActionPrecondition, "pre", FORMULA)
_EFFECT = (V.hasEffect, V.ActionEffect, "eff", EFFECT)
_CONDITION = (V.hasPrecondition, V.ActionPrecondition, "cond", FORMULA)
_DURATION = (V.hasDurationConstraint, V.DurationConstraint, "dur", FORMULA)
_GOAL = (V.hasGoalState, V.GoalState, "gd", FORMULA)
_CONSTRAINTS = (V.hasTrajectoryConstraints, V.TrajectoryConstraints, "con", FORMULA)
_SECTION_NAMES = {"pre": "precondition", "eff": "effect", "cond": "condition",
                  "dur": "duration", "gd": "goal", "con": "constraints"}


def populate_domain(domain: ir.Domain, kb_id: str, description: Optional[str] = None,
                    *, syntax: Optional[str] = None) -> Graph:
    """The graph of ``domain`` stored under ``kb_id``.  ``description``
    becomes ``plan:hasDomainDescription``; ``syntax``, if given, is kept
    verbatim as ``plan:hasSyntax`` (never computed here)."""
    return to_graph(domain_triples(domain, kb_id, description, syntax=syntax))


def populate_problem(problem: ir.Problem, kb_id: str, *, syntax: Optional[str] = None) -> Graph:
    """The graph of ``problem``, attached to the domain ``kb_id`` by
    ``plan:hasProblem``.  Merge it with the domain's graph to extract it."""
    return to_graph(problem_triples(problem, kb_id, syntax=syntax))


def domain_triples(domain: ir.Domain, kb_id: str, description: Optional[str] = None,
                   *, syntax: Optional[str] = None) -> list[tuple]:
    """The triples of ``populate_domain``, for callers that merge many."""
    check_kb_id(kb_id)
    return _DomainWriter(kb_id).write(domain, description, syntax)


def problem_triples(problem: ir.Problem, kb_id: str, *, syntax: Optional[str] = None) -> list[tuple]:
    """The triples of ``populate_problem``, for callers that merge many."""
    check_kb_id(kb_id)
    return _ProblemWriter(kb_id).write(problem, syntax)


def _write_requirements(sink: Sink, owner: URIRef, base: str, requirements) -> None:
    names = LocalNames()
    for i, flag in enumerate(requirements):
        iri = URIRef(f"{base}requirement/{names.allocate(requirement_segment(flag))}")
        sink.node(iri, V.DomainRequirement)
        sink.add(owner, V.hasRequirement, iri)
        sink.add(iri, V.pddlName, Literal(flag))
        sink.add(iri, V.hasPosition, Literal(i))


def _write_section(sink, trees, owner, base, section, formula, scope, crumb) -> None:
    """``owner`` --prop--> section ``BASE/NAME`` --hasRootNode--> ``BASE/ROOT``."""
    if formula is None:
        return
    prop, cls, root, slot = section
    name = _SECTION_NAMES[root]
    node = URIRef(f"{base}/{name}")
    sink.node(node, cls)
    sink.add(owner, prop, node)
    sink.add(node, V.hasRootNode, URIRef(f"{base}/{root}"))
    trees.write(formula, URIRef(f"{base}/{root}"), slot, scope, push(crumb, name))


class _DomainWriter:
    def __init__(self, kb_id: str):
        self._kb_id = kb_id
        self._prefix = domain_prefix(kb_id)
        self._iri = domain_iri(kb_id)
        self._sink = Sink(V.belongsToDomain, self._iri)
        self._types = TypeClasses(self._prefix)
        # writes typed lists of declarations, which refer to nothing
        self._decls = TreeWriter(self._sink, Refs(self._prefix, {}, {}, {}), self._types)

    def write(self, domain: ir.Domain, description, syntax) -> list[tuple]:
        sink, iri = self._sink, self._iri
        sink.add(iri, V.RDF.type, V.PlanningDomain)
        sink.add(iri, V.kbId, Literal(self._kb_id))
        sink.add(iri, V.pddlName, Literal(domain.name))
        if description is not None:
            sink.add(iri, V.hasDomainDescription, Literal(description))
        if syntax is not None:
            sink.add(iri, V.hasSyntax, Literal(syntax))
        _write_requirements(sink, iri, self._prefix, domain.requirements)
        self._type_declarations(domain.types)
        refs = Refs(self._prefix, predicates=self._predicates(domain.predicates),
                    functions=self._functions(domain.functions),
                    constants=self._constants(domain.constants))
        trees = TreeWriter(sink, refs, self._types)
        _write_section(sink, trees, iri, self._prefix.rstrip("/"), _CONSTRAINTS,
                       domain.constraints, {}, (self._kb_id, None))
        self._structures(trees, refs, domain.structures)
        write_type_classes(sink, self._types, domain.types, iri)
        return sink.triples

    def _declare(self, link: URIRef, path: str, cls, names: LocalNames, i: int, name: str):
        """A named declaration ``PREFIX/PATH/NAME`` at position ``i``."""
        node = URIRef(f"{self._prefix}{path}/{names.allocate(segment(name))}")
        self._sink.node(node, *cls)
        self._sink.add(self._iri, link, node)
        self._sink.add(node, V.pddlName, Literal(name))
        self._sink.add(node, V.hasPosition, Literal(i))
        return node

    def _type_declarations(self, decls) -> None:
        for decl in decls:  # declared spellings first
            self._types.ref(decl.name)
        for i, decl in enumerate(decls):
            node = URIRef(f"{self._prefix}type-declaration/{i}")
            self._sink.node(node, V.TypeDeclaration)
            self._sink.add(self._iri, V.hasTypeDeclaration, node)
            self._sink.add(node, V.hasPosition, Literal(i))
            self._sink.add(node, V.declaresType, self._types.ref(decl.name))
            self._decls.type_ref(node, decl.parent, V.parentType)

    def _constants(self, constants) -> dict:
        table: dict = {}
        names = LocalNames()
        for i, entry in enumerate(constants):
            cls = (V.DomainConstant, self._types.class_of(entry.type))
            node = self._declare(V.hasConstant, "constant", cls, names, i, entry.name)
            self._decls.type_ref(node, entry.type)
            table.setdefault(entry.name.lower(), node)
        return table

    def _predicates(self, predicates) -> dict:
        table: dict = {}
        names = LocalNames()
        for i, decl in enumerate(predicates):
            node = self._declare(V.hasPredicate, "predicate", (V.DomainPredicate,), names, i, decl.name)
            self._decls.bind(node, V.hasParameter, decl.params, V.SignatureParameter, {}, "param")
            table.setdefault(decl.name.lower(), node)
        return table

    def _functions(self, functions) -> dict:
        table: dict = {}
        names = LocalNames()
        for i, decl in enumerate(functions):
            node = self._declare(V.hasFunction, "function", (V.Function,), names, i, decl.name)
            self._decls.bind(node, V.hasParameter, decl.params, V.SignatureParameter, {}, "param")
            if decl.type == "number":
                self._sink.add(node, V.declaredType, V.number)
            else:
                self._decls.type_ref(node, decl.type)
            table.setdefault(decl.name.lower(), node)
        return table

    def _structures(self, trees: TreeWriter, refs: Refs, structures) -> None:
        actions, derived = LocalNames(), LocalNames()
        for i, item in enumerate(structures):
            if isinstance(item, ir.DerivedPredicate):
                self._derived(trees, refs, derived, i, item)
            elif isinstance(item, (ir.Action, ir.DurativeAction)):
                self._action(trees, actions, i, item)
            else:
                raise TypeError(f"expected an action or derived predicate, found {type(item).__name__}")

    def _action(self, trees: TreeWriter, names: LocalNames, i: int, action) -> None:
        durative = isinstance(action, ir.DurativeAction)
        kind = V.DurativeAction if durative else V.InstantaneousAction
        node = self._declare(V.hasAction, "action", (kind, V.DomainAction), names, i, action.name)
        scope = trees.bind(node, V.hasParameter, action.parameters, V.ActionParameter, {}, "param")
        crumb = (f"{self._kb_id}:{action.name}", None)
        if durative:
            sections = ((_DURATION, action.duration), (_CONDITION, action.condition),
                        (_EFFECT, action.effect))
        else:
            sections = ((_PRECONDITION, action.precondition), (_EFFECT, action.effect))
        for section, formula in sections:
            _write_section(self._sink, trees, node, str(node), section, formula, scope, crumb)

    def _derived(self, trees: TreeWriter, refs: Refs, names: LocalNames, i: int, rule) -> None:
        node = URIRef(f"{self._prefix}derived/{names.allocate(segment(rule.predicate))}")
        crumb = (f"{self._kb_id}:{rule.predicate}", None)
        self._sink.node(node, V.DerivedPredicate)
        self._sink.add(self._iri, V.hasDerivedPredicate, node)
        self._sink.add(node, V.hasPosition, Literal(i))
        self._sink.add(node, V.derivesPredicate, refs.predicate(rule.predicate, crumb))
        scope = trees.bind(node, V.hasParameter, rule.params, V.DerivedParameter, {}, "param")
        root = URIRef(f"{node}/body")
        self._sink.add(node, V.hasRootNode, root)
        trees.write(rule.body, root, FORMULA, scope, push(crumb, "body"))


class _ProblemWriter:
    def __init__(self, kb_id: str):
        self._kb_id = kb_id
        self._prefix = domain_prefix(kb_id)

    def write(self, problem: ir.Problem, syntax) -> list[tuple]:
        iri = problem_iri(self._kb_id, problem.name)
        sink = Sink(V.belongsToProblem, iri)
        sink.add(iri, V.RDF.type, V.PlanningProblem)
        sink.add(iri, V.belongsToDomain, domain_iri(self._kb_id))
        sink.add(domain_iri(self._kb_id), V.hasProblem, iri)
        sink.add(iri, V.pddlName, Literal(problem.name))
        sink.add(iri, V.domainName, Literal(problem.domain_name))
        if syntax is not None:
            sink.add(iri, V.hasSyntax, Literal(syntax))
        _write_requirements(sink, iri, f"{iri}/", problem.requirements)
        types = TypeClasses(self._prefix)  # the domain's classes; none written here
        refs = Refs(self._prefix, {}, {}, self._objects(sink, types, iri, problem.objects),
                    in_problem=True)
        trees = TreeWriter(sink, refs, types)
        crumb = (f"{self._kb_id}:{problem.name}", None)
        self._init(sink, trees, iri, problem.init, crumb)
        _write_section(sink, trees, iri, str(iri), _GOAL, problem.goal, {}, crumb)
        _write_section(sink, trees, iri, str(iri), _CONSTRAINTS, problem.constraints, {}, crumb)
        if problem.metric is not None:
            self._metric(sink, trees, iri, problem.metric, crumb)
        return sink.triples

    def _objects(self, sink: Sink, types: TypeClasses, iri: URIRef, objects) -> dict:
        table: dict = {}
        names = LocalNames()
        trees = TreeWriter(sink, Refs(self._prefix, {}, {}, {}), types)
        for i, entry in enumerate(objects):
            node = URIRef(f"{iri}/object/{names.allocate(segment(entry.name))}")
            sink.node(node, V.ProblemObject, types.class_of(entry.type))
            sink.add(iri, V.hasObject, node)
            sink.add(node, V.pddlName, Literal(entry.name))
            sink.add(node, V.hasPosition, Literal(i))
            trees.type_ref(node, entry.type)
            table.setdefault(entry.name.lower(), node)
        return table

    def _init(self, sink: Sink, trees: TreeWriter, iri: URIRef, init, crumb) -> None:
        state = URIRef(f"{iri}/init")
        sink.node(state, V.InitialState)
        sink.add(iri, V.hasInitialState, state)
        for i, element in enumerate(init):
            node = URIRef(f"{state}/{i}")
            sink.add(state, V.hasInitialFact, node)
            sink.add(node, V.hasPosition, Literal(i))
            trees.write(element, node, INIT, {}, push(crumb, f"init[{i}]"))

    def _metric(self, sink: Sink, trees: TreeWriter, iri: URIRef, metric: ir.Metric, crumb) -> None:
        cls = V.METRIC_CLASSES.get(metric.direction)
        if cls is None:
            raise TypeError(f"metric direction must be minimize or maximize, not {metric.direction!r}")
        node = URIRef(f"{iri}/metric")
        sink.node(node, cls)
        sink.add(iri, V.hasMetric, node)
        sink.add(node, V.hasValueExpression, URIRef(f"{node}/0"))
        trees.write(metric.expr, URIRef(f"{node}/0"), EXPRESSION, {}, push(crumb, "metric"))
