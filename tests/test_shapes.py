"""SHACL shapes: valid KBs conform, each broken KB reports its invariant.

Tiers: the shapes themselves (SHACL-SHACL, every shape documented, the kind
lists agree with ``owl2pddl.kb.kinds``); every KB populated from the IPC
corpus and the bundled domains conforms; then one named example per
invariant, a valid KB (``TINY`` and its problem) broken by one rdflib edit,
with the finding's code, focus and message pinned.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import pytest
from rdflib import BNode, Graph, Literal, URIRef
from rdflib.namespace import RDF, RDFS, SH, XSD

pyshacl = pytest.importorskip("pyshacl", reason="SHACL validation needs pySHACL")

from owl2pddl import ir
from owl2pddl import vocab as V
from owl2pddl.check.report import format_text
from owl2pddl.check.validate import SHAPES_NS, shapes_graph, validate
from owl2pddl.kb import kinds
from owl2pddl.kb.populate import populate_domain, populate_problem
from owl2pddl.pddl.parser import parse_domain, parse_problem

from conftest import REPO, corpus_pairs

SHP = SHAPES_NS

# ---------------------------------------------------------------------------
# The shapes themselves


def test_the_shapes_conform_to_shacl_shacl():
    conforms, _, text = pyshacl.validate(shapes_graph(), shacl_graph=shapes_graph(), meta_shacl=True,
                                         advanced=True, inference="none")
    assert conforms, text


def _named_shapes() -> list[URIRef]:
    graph = shapes_graph()
    return sorted({s for cls in (SH.NodeShape, SH.PropertyShape)
                   for s in graph.subjects(RDF.type, cls)})


def test_every_shape_is_named_in_the_shapes_namespace_with_a_message_and_a_comment():
    graph = shapes_graph()
    shapes = _named_shapes()
    assert len(shapes) > 40
    for shape in shapes:
        assert isinstance(shape, URIRef) and str(shape).startswith(SHP), shape
        assert graph.value(shape, SH.message) is not None, f"{shape} has no sh:message"
        assert graph.value(shape, RDFS.comment) is not None, f"{shape} has no rdfs:comment"


def test_every_property_shape_of_a_group_has_its_own_message():
    # A result's sh:sourceShape may be such a blank property shape: it must
    # say what is wrong itself, not fall back to pySHACL's generic text.
    graph = shapes_graph()
    for shape in _named_shapes():
        for part in graph.objects(shape, SH.property):
            assert isinstance(part, BNode)
            assert graph.value(part, SH.message) is not None, f"a property shape of {shape} has no message"


def test_every_targeted_shape_is_named_or_part_of_a_named_group():
    graph = shapes_graph()
    targets = (SH.targetClass, SH.targetNode, SH.targetObjectsOf, SH.targetSubjectsOf, SH.target)
    for target in targets:
        for shape in graph.subjects(target, None):
            if isinstance(shape, BNode):
                parents = list(graph.subjects(SH.property, shape))
                assert len(parents) == 1 and str(parents[0]).startswith(SHP), shape


def _in_list(shape: URIRef) -> set:
    graph = shapes_graph()
    return set(graph.items(graph.value(shape, SH["in"])))


def test_the_kind_lists_agree_with_the_kinds_module():
    assert _in_list(URIRef(SHP + "TreeNodeKindShape")) == set(kinds.IR_OF_KIND)
    slots = {
        "ConditionSlotShape": kinds.FORMULA, "WhenConditionSlotShape": kinds.FORMULA,
        "EffectSlotShape": kinds.EFFECT, "ExpressionSlotShape": kinds.EXPRESSION,
        "FluentTermSlotShape": kinds.FUNCTION_TERM, "NumberSlotShape": kinds.NUMBER,
        "InitialFactSlotShape": kinds.INIT, "TimedFactSlotShape": kinds.TIMED_FACT,
        "FluentValueSlotShape": kinds.INIT_VALUE,
    }
    for name, slot in slots.items():
        assert _in_list(URIRef(SHP + name)) == set(kinds.kinds_of_slot(slot)), name


# ---------------------------------------------------------------------------
# Valid KBs conform


def _kb(domain_file: Path, problem_files, kb_id: str) -> Graph:
    domain = parse_domain(domain_file.read_text(), str(domain_file))
    graph = populate_domain(domain, kb_id)
    for path in problem_files:
        graph += populate_problem(parse_problem(path.read_text(), str(path), domain), kb_id)
    return graph


def _assert_conforms(graph: Graph) -> None:
    report = validate(graph)
    assert not report.findings, format_text(report)


@pytest.mark.parametrize("name", [p[0] for p in corpus_pairs()])
def test_every_corpus_kb_conforms(name):
    _, domain_file, problem_files = next(p for p in corpus_pairs() if p[0] == name)
    _assert_conforms(_kb(domain_file, problem_files, "ipc"))


BUNDLED = sorted(p for p in (REPO / "ontologies" / "domains").iterdir() if p.is_dir())


@pytest.mark.parametrize("folder", BUNDLED, ids=[p.name for p in BUNDLED])
def test_every_bundled_kb_conforms(folder):
    _assert_conforms(_kb(folder / "domain.pddl", sorted(folder.glob("p*.pddl")), folder.name))


def test_an_untyped_domain_may_leave_every_parameter_untyped():
    domain = ir.Domain("u", predicates=(ir.PredicateDecl("p", (ir.TypedName("?x"),)),),
                       structures=(ir.Action("a", (ir.TypedName("?x"),),
                                             precondition=ir.Atom("p", (ir.Var("?x"),))),))
    _assert_conforms(populate_domain(domain, "u"))


def test_a_formula_5000_deep_validates_without_recursion_error():
    body = ir.Atom("p", (ir.Var("?x"),))
    for _ in range(5000):
        body = ir.Not(body)
    domain = ir.Domain("deep", predicates=(ir.PredicateDecl("p", (ir.TypedName("?x"),)),),
                       structures=(ir.Action("a", (ir.TypedName("?x"),), precondition=body),))
    _assert_conforms(populate_domain(domain, "deep"))


# ---------------------------------------------------------------------------
# The named example and its breaks

TINY = """(define (domain tiny)
  (:requirements :strips :typing :negative-preconditions :disjunctive-preconditions
                 :existential-preconditions :numeric-fluents :equality)
  (:types block table - object)
  (:constants floor - table)
  (:predicates (on ?x - block ?y - block) (clear ?x - block) (holding ?x - block)
               (handempty) (at ?x - block ?t - table))
  (:functions (weight ?x - block))
  (:action pick
    :parameters (?x - block ?y - block)
    :precondition (and (on ?x ?y) (clear ?x) (not (holding ?y)) (imply (handempty) (clear ?y))
                       (exists (?z - block) (on ?z ?x)) (>= (weight ?x) 1) (not (= ?x ?y)))
    :effect (and (holding ?x) (not (on ?x ?y)) (clear ?y) (increase (weight ?x) 1)))
  (:action drop
    :parameters (?x - block)
    :precondition (holding ?x)
    :effect (and (at ?x floor) (not (holding ?x)))))
"""
TINY_PROBLEM = """(define (problem t1) (:domain tiny)
  (:objects a b - block t - table)
  (:init (on a b) (clear a) (handempty) (= (weight a) 2) (= (weight b) 3))
  (:goal (and (holding a) (at b floor))))
"""
_BASE: list[Graph] = []


def tiny_kb() -> Graph:
    """``TINY`` stored as ``tiny`` with its problem, and again as ``tiny2``
    (another domain, whose declarations a break can point at)."""
    if not _BASE:
        domain = parse_domain(TINY, "tiny.pddl")
        problem = parse_problem(TINY_PROBLEM, "t1.pddl", domain)
        _BASE.append(populate_domain(domain, "tiny") + populate_problem(problem, "tiny")
                     + populate_domain(domain, "tiny2"))
    copy = Graph()
    copy += _BASE[0]
    return copy


def n(path: str) -> URIRef:
    return URIRef(f"{V.KB_BASE}{path}")


def test_the_example_conforms():
    _assert_conforms(tiny_kb())


def _set(graph: Graph, node: str, prop, value) -> None:
    graph.set((n(node), prop, value))


def _drop_node(graph: Graph, node: str) -> None:
    graph.remove((n(node), None, None))
    graph.remove((None, None, n(node)))


def _add_node(graph: Graph, node: str, parent: str, link, kind, **values) -> None:
    graph.add((n(parent), link, n(node)))
    graph.add((n(node), RDF.type, kind))
    graph.add((n(node), V.belongsToDomain, n("tiny/domain")))
    for prop, value in values.items():
        graph.add((n(node), getattr(V, prop), value))


def _move(graph: Graph, parent: str, link, old: str, new: str) -> None:
    graph.remove((n(parent), link, n(old)))
    graph.add((n(parent), link, n(new)))


PICK = "tiny/action/pick"


@dataclass(frozen=True)
class Break:
    name: str
    edit: Callable[[Graph], None]
    code: str
    focus: str  # the CURIE of the broken node
    message: str  # a regex the finding's message must match


BREAKS = [
    Break("an argument indexed 2 where 1 is expected",
          lambda g: _set(g, f"{PICK}/pre/0/arg/1", V.hasArgumentIndex, Literal(2)),
          "ArgumentIndexShape", "tiny:action/pick/pre/0",
          r"^the plan:hasArgumentIndex values of the 2 o2p:hasArgument children of this node run "
          r"from 0 to 2 with 2 distinct value\(s\); expected 0\.\.1, each once$"),
    Break("two arguments with index 0",
          lambda g: _set(g, f"{PICK}/pre/0/arg/1", V.hasArgumentIndex, Literal(0)),
          "ArgumentIndexShape", "tiny:action/pick/pre/0",
          r"run from 0 to 0 with 1 distinct value\(s\); expected 0\.\.1"),
    Break("two operands at position 0",
          lambda g: _set(g, f"{PICK}/pre/1", V.hasPosition, Literal(0)),
          "PositionShape", "tiny:action/pick/pre",
          r"^the 7 operand children of this node carry 7 o2p:hasPosition value\(s\) from 0 to 6, "
          r"6 distinct; expected one each, 0\.\.6$"),
    Break("an operand without its position",
          lambda g: g.remove((n(f"{PICK}/eff/2"), V.hasPosition, None)),
          "PositionShape", "tiny:action/pick/eff",
          r"carry 3 o2p:hasPosition value\(s\)"),
    Break("an index that is not a non-negative integer",
          lambda g: _set(g, "tiny/predicate/clear", V.hasPosition, Literal("second")),
          "PositionValueShape", "tiny:predicate/clear",
          r"exactly one o2p:hasPosition, a non-negative integer"),
    Break("an atom with one argument for a binary predicate",
          lambda g: _drop_node(g, f"{PICK}/pre/0/arg/1"),
          "ArityShape", "tiny:action/pick/pre/0",
          r"^this node has 1 argument\(s\), but tiny:predicate/on takes 2$"),
    Break("a function term without its argument",
          lambda g: _drop_node(g, f"{PICK}/pre/5/0/arg/0"),
          "ArityShape", "tiny:action/pick/pre/5/0",
          r"has 0 argument\(s\), but tiny:function/weight takes 1"),
    Break("an argument naming another action's parameter",
          lambda g: _set(g, f"{PICK}/pre/0/arg/0", V.refersToTerm, n("tiny/action/drop/param/x")),
          "TermScopeShape", "tiny:action/pick/pre/0/arg/0",
          r"names tiny:action/drop/param/x, which is not in scope here"),
    Break("a quantified variable used outside its quantifier",
          lambda g: _set(g, f"{PICK}/pre/1/arg/0", V.refersToTerm, n(f"{PICK}/pre/4/var/z")),
          "TermScopeShape", "tiny:action/pick/pre/1/arg/0", r"names tiny:action/pick/pre/4/var/z"),
    Break("a constant of another domain",
          lambda g: _set(g, "tiny/action/drop/eff/0/arg/1", V.refersToTerm, n("tiny2/constant/floor")),
          "TermScopeShape", "tiny:action/drop/eff/0/arg/1", r"names tiny2:constant/floor"),
    Break("a term reference naming a predicate",
          lambda g: _set(g, f"{PICK}/pre/0/arg/0", V.refersToTerm, n("tiny/predicate/on")),
          "TermKindShape", "tiny:predicate/on",
          r"^a term reference names this declaration \(o2p:refersToTerm\)"),
    Break("a not with two operands",
          lambda g: _add_node(g, f"{PICK}/pre/2/1", f"{PICK}/pre/2", V.hasOperand, V.AtomicFormula,
                              refersToPredicate=n("tiny/predicate/handempty")),
          "NotShape", "tiny:action/pick/pre/2", r"^a not must have exactly one operand"),
    Break("an imply without its consequent",
          lambda g: g.remove((n(f"{PICK}/pre/3"), V.hasConsequent, None)),
          "ImplyShape", "tiny:action/pick/pre/3", r"exactly one consequent \(o2p:hasConsequent\)"),
    Break("an untyped parameter in a typed domain",
          lambda g: g.remove((n(f"{PICK}/param/y"), V.declaredType, None)),
          "TypedDomainShape", "tiny:action/pick/param/y", r"^this domain declares types"),
    Break("an action named 9x",
          lambda g: _set(g, "tiny/action/drop", V.pddlName, Literal("9x")),
          "IdentifierShape", "tiny:action/drop", r'^"9x" is not a PDDL name'),
    Break("a predicate name with a space",
          lambda g: _set(g, "tiny/predicate/clear", V.pddlName, Literal("is clear")),
          "IdentifierShape", "tiny:predicate/clear", r'^"is clear" is not a PDDL name'),
    Break("a variable named without its question mark",
          lambda g: _set(g, f"{PICK}/param/x", V.pddlName, Literal("x")),
          "VariableNameShape", "tiny:action/pick/param/x", r'^"x" is not a variable name'),
    Break("an unknown requirement",
          lambda g: _set(g, "tiny/requirement/typing", V.pddlName, Literal(":types")),
          "RequirementNameShape", "tiny:requirement/typing", r'^":types" is not a PDDL requirement'),
    Break("two predicates named alike",
          lambda g: _set(g, "tiny/predicate/clear", V.pddlName, Literal("ON")),
          "DistinctNameShape", "tiny:domain",
          r"^tiny:predicate/on and tiny:predicate/clear are both named|"
          r"^tiny:predicate/clear and tiny:predicate/on are both named"),
    Break("a part of domain tiny marked as belonging to tiny2",
          lambda g: _set(g, f"{PICK}/pre/0/arg/0", V.belongsToDomain, n("tiny2/domain")),
          "OwnerShape", "tiny:action/pick/pre/0/arg/0",
          r"must have the plan:belongsToDomain of the node that links to it with o2p:hasArgument"),
    Break("a formula whose root is also the operand of a not below it",
          lambda g: _move(g, f"{PICK}/pre/2", V.hasOperand, f"{PICK}/pre/2/0", f"{PICK}/pre"),
          "FormulaCycleShape", "tiny:action/pick/pre", r"form a cycle through it"),
    Break("an atom shared by an imply and an and",
          lambda g: (g.add((n(f"{PICK}/pre"), V.hasOperand, n(f"{PICK}/pre/3/0"))),
                     g.add((n(f"{PICK}/pre/3/0"), V.hasPosition, Literal(7)))),
          "SingleParentShape", "tiny:action/pick/pre/3/0", r"^this condition is the child of several nodes"),
    Break("a type hierarchy with a cycle",
          lambda g: (_set(g, "tiny/type-declaration/0", V.parentType, n("tiny/type/table")),
                     _set(g, "tiny/type-declaration/1", V.parentType, n("tiny/type/block"))),
          "TypeCycleShape", "tiny:type/block", r"its own ancestor"),
    Break("a problem object typed with another domain's type class",
          lambda g: g.add((n("tiny/problem/t1/object/a"), RDF.type, n("tiny2/type/block"))),
          "ObjectTypeShape", "tiny:problem/t1/object/a",
          r"^this object or constant is an instance of tiny2:type/block, a type class of "
          r"tiny2:domain, but it belongs to tiny:domain"),
    Break("a parameter declared with another domain's type",
          lambda g: _set(g, f"{PICK}/param/x", V.declaredType, n("tiny2/type/block")),
          "TypeScopeShape", "tiny:action/pick/param/x", r"^tiny2:type/block is not a type of this node's domain"),
    Break("a variable in an initial fact",
          lambda g: _set(g, "tiny/problem/t1/init/0/arg/0", V.refersToTerm, n(f"{PICK}/param/x")),
          "GroundInitShape", "tiny:problem/t1/init/0/arg/0",
          r"refers to the variable tiny:action/pick/param/x, but \(:init \.\.\.\) is ground"),
    Break("an atom without its predicate",
          lambda g: g.remove((n(f"{PICK}/pre/1"), V.refersToPredicate, None)),
          "AtomShape", "tiny:action/pick/pre/1", r"^an atom must name exactly one predicate"),
    Break("an atom naming another domain's predicate",
          lambda g: _set(g, f"{PICK}/pre/1", V.refersToPredicate, n("tiny2/predicate/clear")),
          "DeclarationScopeShape", "tiny:action/pick/pre/1",
          r"names tiny2:predicate/clear, a predicate or function of tiny2:domain"),
    Break("a condition where an effect belongs",
          lambda g: _add_node(g, f"{PICK}/eff/4", f"{PICK}/eff", V.hasOperand, V.And, hasPosition=Literal(4)),
          "EffectSlotShape", "tiny:action/pick/eff", r"^an effect slot of this node holds a plan:And"),
    Break("a node of two kinds",
          lambda g: g.add((n(f"{PICK}/pre"), RDF.type, V.Or)),
          "TreeNodeKindShape", "tiny:action/pick/pre", r"exactly one rdf:type, a kind class"),
    Break("an add effect that assigns false",
          lambda g: _set(g, f"{PICK}/eff/0", V.assignsValue, Literal(False)),
          "LiteralValueShape", "tiny:action/pick/eff/0", r'must be true, not "false"'),
    Break("a number written 1e3",
          lambda g: _set(g, f"{PICK}/pre/5/1", V.lexicalForm, Literal("1e3")),
          "NumberLiteralShape", "tiny:action/pick/pre/5/1", r"such as 5, -3 or 0\.25"),
    Break("a problem stated for another domain name",
          lambda g: _set(g, "tiny/problem/t1", V.domainName, Literal("blocks")),
          "ProblemDomainNameShape", "tiny:problem/t1",
          r"^the problem says \(:domain blocks\), but it belongs to the domain named tiny$"),
    Break("a domain whose IRI does not match its id",
          lambda g: _set(g, "tiny/domain", V.kbId, Literal("tiny3")),
          "DomainIriShape", "tiny:domain", r"under o2p:kbId tiny3 must have the IRI "),
    Break("a problem without an initial state",
          lambda g: g.remove((n("tiny/problem/t1"), V.hasInitialState, None)),
          "ProblemPartKindShape", "tiny:problem/t1", r"exactly one initial state"),
]


@pytest.mark.parametrize("case", BREAKS, ids=[b.name for b in BREAKS])
def test_a_broken_kb_reports_its_invariant(case):
    graph = tiny_kb()
    case.edit(graph)
    report = validate(graph)
    codes = {f.code for f in report.findings}
    assert codes == {case.code}, format_text(report)
    mine = [f for f in report.findings if f.focus == case.focus]
    assert mine, f"no finding on {case.focus}:\n{format_text(report)}"
    assert all(f.check == "shacl" and f.severity == "error" for f in report.findings)
    assert any(re.search(case.message, f.message) for f in mine), format_text(report)
    assert not report.ok


def test_there_are_at_least_twenty_breaks_with_distinct_codes():
    assert len(BREAKS) >= 20
    assert len({b.code for b in BREAKS}) >= 20


def test_a_finding_names_its_domain_and_the_way_down_to_its_node():
    graph = tiny_kb()
    _set(graph, f"{PICK}/pre/0/arg/0", V.refersToTerm, n("tiny/action/drop/param/x"))
    (finding,) = validate(graph, kb_file="kb.ttl").findings
    assert finding.domain == "tiny"
    assert finding.file == "kb.ttl"
    assert finding.breadcrumb == ("tiny", "action(pick)", "precondition", "and",
                                  "atom(on)[0]", "term[0]")
    assert finding.where() == "kb.ttl: tiny > action(pick) > precondition > and > atom(on)[0] > term[0]"


def test_a_finding_in_a_problem_leads_from_the_domain_through_the_problem():
    graph = tiny_kb()
    _set(graph, "tiny/problem/t1/init/0/arg/0", V.refersToTerm, n(f"{PICK}/param/x"))
    (finding,) = validate(graph).findings
    assert finding.breadcrumb == ("tiny", "problem(t1)", "init", "atom(on)[0]", "term[0]")
    assert finding.related == ("tiny:action/pick/param/x",)


def test_the_report_is_deterministic_and_sorted():
    graph = tiny_kb()
    _drop_node(graph, f"{PICK}/pre/0/arg/1")
    _set(graph, "tiny/action/drop", V.pddlName, Literal("9x"))
    _set(graph, "tiny/predicate/clear", V.pddlName, Literal("is clear"))
    first, second = validate(graph), validate(graph)
    assert first == second
    keys = [(f.file, f.domain, f.check, f.focus, f.code, f.message) for f in first.findings]
    assert keys == sorted(keys) and len(keys) == 3


def test_validation_leaves_the_graph_as_it_was():
    graph = tiny_kb()
    _set(graph, "tiny/action/drop", V.pddlName, Literal("9x"))
    before = set(graph)
    validate(graph)
    assert set(graph) == before


def test_domains_limits_the_check_to_those_domains():
    graph = tiny_kb()
    _set(graph, "tiny2/action/drop", V.pddlName, Literal("9x"))
    assert validate(graph, domains=["tiny"]).ok
    report = validate(graph, domains=["tiny2"])
    assert [f.focus for f in report.findings] == ["tiny2:action/drop"]
    assert report.checked == ("SHACL shapes on 1 domain(s)",)


# ---------------------------------------------------------------------------
# Module by module, cached: what ``owl2pddl lint`` runs


def _split(graph: Graph):
    from owl2pddl.check.reason_modules import split_kb
    from owl2pddl.kb.tbox import load_tbox

    return split_kb(graph, load_tbox())


def _without_file(report):
    return sorted((f.code, f.focus, f.message, f.breadcrumb, f.related, f.domain) for f in report.findings)


@pytest.mark.parametrize("case", BREAKS, ids=[b.name for b in BREAKS])
def test_module_by_module_validation_finds_what_the_whole_graph_gives(case, tmp_path):
    from owl2pddl.check.cache import Cache
    from owl2pddl.check.validate import validate_split

    graph = tiny_kb()
    case.edit(graph)
    whole = validate(graph, kb_file="kb.ttl")
    split = _split(graph)
    first = validate_split(graph, split, kb_file="kb.ttl", cache=Cache(tmp_path))
    again = validate_split(graph, split, kb_file="kb.ttl", cache=Cache(tmp_path))
    assert _without_file(first) == _without_file(whole) == _without_file(again)
    assert {f.file for f in again.findings} == {"kb.ttl"}


def test_a_cached_module_is_not_validated_again_and_an_edited_one_is(tmp_path, monkeypatch):
    from owl2pddl.check.cache import Cache
    from owl2pddl.check.reason_modules import kb_id_of
    from owl2pddl.check.validate import validate_split

    graph = tiny_kb()
    split = _split(graph)
    assert [m.domains for m in split.modules] == [("tiny",), ("tiny2",)]
    assert validate_split(graph, split, cache=Cache(tmp_path)).ok
    assert len(list((tmp_path / "shacl").glob("*.json"))) == 2
    runs = []
    real = pyshacl.validate

    def counted(data, **kwargs):
        runs.append(sorted({kb_id_of(s) for s in data.subjects() if kb_id_of(s)}))
        return real(data, **kwargs)

    monkeypatch.setattr(pyshacl, "validate", counted)
    assert validate_split(graph, split, cache=Cache(tmp_path)).ok and runs == []
    _set(graph, "tiny2/action/drop", V.pddlName, Literal("9x"))
    report = validate_split(graph, _split(graph), cache=Cache(tmp_path))
    assert runs == [["tiny2"]]  # tiny is unchanged: read back, not validated
    assert [(f.code, f.focus) for f in report.findings] == [("IdentifierShape", "tiny2:action/drop")]
