"""Knowledge base round trips: IR -> populate -> extract -> the same IR.

Named examples first (``KITCHEN`` and its problems use every node class of
``owl2pddl.ir``; ``BLOCKS`` is broken link by link to pin the error texts),
then scoping and the IRI scheme, deep formulas, and the IPC corpus.  The
generated (hypothesis) round trips live in ``test_properties.py``.
"""
from __future__ import annotations

import re
from dataclasses import fields, is_dataclass

import pytest
from rdflib import BNode, Graph, Literal, URIRef

from owl2pddl import ir
from owl2pddl import vocab as V
from owl2pddl.errors import KBError
from owl2pddl.kb.extract import extract_domain, extract_problem, list_domains, list_problems
from owl2pddl.kb.populate import populate_domain, populate_problem
from owl2pddl.ir import (
    Action, AddEffect, And, AndEffect, Arith, Atom, Comparison, Const, DelEffect,
    DerivedPredicate, Domain, DurationVar, DurativeAction, Either, Equals, Exists,
    FluentInit, Forall, ForallEffect, FuncTerm, FunctionDecl, Imply, IsViolated, Metric,
    Modal, Not, NumberLit, NumericEffect, Or, PredicateDecl, Preference, Problem,
    Timed, TimedEffect, TimedInit, TotalTime, TypeDecl, TypedName, Var, When,
)

N = NumberLit
x, y, t, to, frm = Var("?x"), Var("?y"), Var("?t"), Var("?to"), Var("?from")
ready = Atom("ready")


def fuel(term) -> FuncTerm:
    return FuncTerm("fuel", (term,))


DRIVE = Action(
    "Drive",
    (TypedName("?t", "truck"), TypedName("?from", "place"), TypedName("?to", "place")),
    precondition=And((
        Atom("at", (t, frm)),
        Not(Equals(frm, to)),
        Or((ready, Imply(ready, Exists((TypedName("?q", "place"),),
                                       Atom("linked", (Var("?q"), to)))))),
        Comparison(">=", fuel(t), Arith("+", (N("1.50"), Arith("-", (N("05"),))))),
        Forall((TypedName("?z", Either(("place", "truck"))),),
               Atom("linked", (Var("?z"), Const("depot")))),
        Preference(None, ready),
    )),
    effect=AndEffect((
        DelEffect(Atom("at", (t, frm))),
        AddEffect(Atom("at", (t, to))),
        NumericEffect("decrease", fuel(t), Arith("*", (N("2"), fuel(t)))),
        NumericEffect("increase", FuncTerm("total-cost"), N("1")),
        When(ready, AndEffect((NumericEffect("assign", FuncTerm("where", (t,)), to),))),
        ForallEffect((TypedName("?o", "truck"),),
                     When(ready, NumericEffect("scale-up", fuel(Var("?o")), N("-0.5")))),
        NumericEffect("scale-down", fuel(t), Arith("/", (N("1e3"), N("4")))),
    )),
)

REFUEL = DurativeAction(
    "refuel", (TypedName("?t", "truck"),),
    duration=And((
        Comparison("=", DurationVar(), Arith("-", (N("10"), fuel(t)))),
        Timed("start", Comparison("<=", DurationVar(), N("20"))),
    )),
    condition=And((
        Timed("start", Atom("at", (t, Const("depot")))),
        Timed("all", ready),
        Timed("end", Not(ready)),
    )),
    effect=AndEffect((
        TimedEffect("start", DelEffect(ready)),
        TimedEffect("end", AndEffect((AddEffect(ready),
                                      NumericEffect("increase", fuel(t), DurationVar())))),
        When(Timed("end", ready), TimedEffect("end", AddEffect(ready))),
    )),
)

REACH_1 = DerivedPredicate("reach", (TypedName("?x", "place"),),
                           Atom("linked", (x, Const("depot"))))
REACH_2 = DerivedPredicate("reach", (TypedName("?x", "place"),), Exists(
    (TypedName("?y", "place"),), And((Atom("linked", (x, y)), Atom("reach", (y,))))))

KITCHEN = Domain(
    name="Kitchen",
    requirements=(":strips", ":TYPING", ":durative-actions"),
    types=(TypeDecl("vehicle"), TypeDecl("truck", "vehicle"), TypeDecl("place", "object"),
           TypeDecl("Site", Either(("place", "vehicle")))),
    constants=(TypedName("depot", "place"), TypedName("anything", Either(("truck", "place"))),
               TypedName("plain")),
    predicates=(
        PredicateDecl("at", (TypedName("?v", "vehicle"), TypedName("?p", "place"))),
        PredicateDecl("ready"),
        PredicateDecl("linked", (TypedName("?a"), TypedName("?b"))),
        PredicateDecl("reach", (TypedName("?x", "place"),)),
    ),
    functions=(
        FunctionDecl("fuel", (TypedName("?v", "vehicle"),), "number"),
        FunctionDecl("total-cost"),
        FunctionDecl("where", (TypedName("?v", "truck"),), "place"),
    ),
    constraints=And((
        Modal("always", (), (ready,)),
        Preference("p1", Modal("within", (N("10"),), (ready,))),
        Modal("hold-during", (N("1"), N("2.5")), (ready,)),
        Modal("sometime-after", (), (ready, Not(ready))),
        Forall((TypedName("?t", "truck"),),
               Modal("at-end", (), (Atom("at", (t, Const("depot"))),))),
    )),
    structures=(REACH_1, DRIVE, REFUEL,
                Action("noop", effect=AndEffect(())),
                Action("idle", precondition=And(())),
                REACH_2),
)

KITCHEN_PROBLEM = Problem(
    name="kp", domain_name="KITCHEN", requirements=(":numeric-fluents",),
    objects=(TypedName("t1", "truck"), TypedName("Depot2", "place"),
             TypedName("e", Either(("truck", "place"))), TypedName("x")),
    init=(
        Atom("at", (Const("t1"), Const("depot"))),
        Not(ready),
        FluentInit(fuel(Const("t1")), N("5.0")),
        FluentInit(FuncTerm("where", (Const("t1"),)), Const("Depot2")),
        TimedInit(N("10"), ready),
        TimedInit(N("12.5"), Not(ready)),
        TimedInit(N("3"), FluentInit(FuncTerm("total-cost"), N("0"))),
    ),
    goal=And((Atom("at", (Const("t1"), Const("Depot2"))),
              Preference("late", Forall((TypedName("?p", "place"),),
                                        Atom("reach", (Var("?p"),)))))),
    constraints=And((
        Modal("at-most-once", (), (ready,)),
        Modal("sometime", (), (ready,)),
        Modal("sometime-before", (), (ready, Not(ready))),
        Modal("always-within", (N("5"),), (ready, Not(ready))),
        Modal("hold-after", (N("3"),), (ready,)),
    )),
    metric=Metric("minimize", Arith("+", (TotalTime(), IsViolated("late"),
                                          Arith("*", (N("2"), FuncTerm("total-cost")))))),
)

#: A second problem of KITCHEN with an object of the same name.
KITCHEN_PROBLEM_2 = Problem(
    name="kp2", domain_name="Kitchen", objects=(TypedName("t1", "truck"),),
    goal=Atom("at", (Const("t1"), Const("depot"))),
    metric=Metric("maximize", N("0")))

BLOCKS = Domain(
    name="blocks", requirements=(":strips",),
    predicates=(PredicateDecl("on", (TypedName("?x"), TypedName("?y"))),
                PredicateDecl("clear", (TypedName("?x"),)),
                PredicateDecl("holding", (TypedName("?x"),))),
    structures=(
        Action("stack", (TypedName("?x"), TypedName("?y")),
               And((Atom("holding", (x,)), Atom("clear", (y,)))),
               AndEffect((DelEffect(Atom("holding", (x,))), AddEffect(Atom("on", (x, y)))))),
        Action("unstack", (TypedName("?x"), TypedName("?y")),
               And((Atom("on", (x, y)), Atom("clear", (x,)))),
               AndEffect((AddEffect(Atom("holding", (x,))), DelEffect(Atom("on", (x, y)))))),
    ))


def nodes(*roots):
    """Every IR node below ``roots``, iteratively."""
    stack = list(roots)
    while stack:
        node = stack.pop()
        if isinstance(node, tuple):
            stack.extend(node)
        elif is_dataclass(node):
            yield node
            stack.extend(getattr(node, f.name) for f in fields(node))


def same(a, b) -> bool:
    """Structural equality without recursion (``==`` recurses once per level)."""
    stack = [(a, b)]
    while stack:
        left, right = stack.pop()
        if type(left) is not type(right):
            return False
        if isinstance(left, tuple):
            if len(left) != len(right):
                return False
            stack.extend(zip(left, right))
        elif is_dataclass(left):
            stack.extend((getattr(left, f.name), getattr(right, f.name)) for f in fields(left))
        elif left != right:
            return False
    return True


def deep_not(depth: int) -> ir.Formula:
    formula: ir.Formula = ready
    for _ in range(depth):
        formula = Not(formula)
    return formula


# ---------------------------------------------------------------------------
# Helpers

KB = V.KB_BASE


def iri(path: str) -> URIRef:
    return URIRef(KB + path)


def blocks_graph() -> Graph:
    return populate_domain(BLOCKS, "bw")


def kitchen_graph() -> Graph:
    return (populate_domain(KITCHEN, "kitchen", "trucks, places and fuel")
            + populate_problem(KITCHEN_PROBLEM, "kitchen")
            + populate_problem(KITCHEN_PROBLEM_2, "kitchen"))


def raises_kb(graph, pattern: str, kb_id: str = "bw"):
    """Extraction of ``kb_id`` fails with a message matching ``pattern``
    (a literal text, not a regex)."""
    with pytest.raises(KBError, match=re.escape(pattern)):
        extract_domain(graph, kb_id)


# ---------------------------------------------------------------------------
# Named examples


def test_examples_use_every_node_class():
    used = {type(node) for node in nodes(KITCHEN, KITCHEN_PROBLEM, KITCHEN_PROBLEM_2)}
    assert set(ir.NODE_CLASSES) <= used, set(ir.NODE_CLASSES) - used


def test_kitchen_domain_round_trips():
    assert extract_domain(populate_domain(KITCHEN, "kitchen"), "kitchen") == KITCHEN


def test_kitchen_problems_round_trip():
    graph = kitchen_graph()
    assert extract_problem(graph, "kitchen", "kp") == KITCHEN_PROBLEM
    assert extract_problem(graph, "kitchen", "KP2") == KITCHEN_PROBLEM_2  # any case
    assert extract_domain(graph, "kitchen") == KITCHEN


def test_blocks_round_trips():
    assert extract_domain(blocks_graph(), "bw") == BLOCKS


@pytest.mark.parametrize("text", ["5.0", "05", "-0.5", "1e3", "0.250", "-0"])
def test_numbers_keep_their_lexical_form(text):
    problem = Problem("p", "Kitchen", init=(FluentInit(fuel(Const("depot")), N(text)),))
    graph = populate_domain(KITCHEN, "k") + populate_problem(problem, "k")
    assert extract_problem(graph, "k", "p").init[0].value.text == text
    literal = graph.value(iri("k/problem/p/init/0/1"), V.lexicalForm)
    assert str(literal) == text and literal.datatype is None  # a plain string


def test_description_and_syntax_are_kept_on_the_domain_node_only():
    graph = populate_domain(BLOCKS, "bw", "stack blocks", syntax="(define (domain blocks))")
    assert graph.value(iri("bw/domain"), V.hasDomainDescription) == Literal("stack blocks")
    assert graph.value(iri("bw/domain"), V.hasSyntax) == Literal("(define (domain blocks))")
    assert len(list(graph.subjects(V.hasSyntax, None))) == 1
    assert extract_domain(graph, "bw") == BLOCKS


def test_list_domains_and_problems():
    graph = kitchen_graph() + blocks_graph()
    assert list_domains(graph) == ["bw", "kitchen"]
    assert list_problems(graph, "kitchen") == ["kp", "kp2"]  # no position: by name
    assert list_problems(graph, "bw") == []


def test_duplicate_names_are_kept_apart():
    """Invalid PDDL, but the IR can hold it: nothing is lost or merged."""
    domain = Domain("d", constants=(TypedName("a"), TypedName("A")),
                    predicates=(PredicateDecl("p", (TypedName("?x"), TypedName("?X"))),),
                    structures=(Action("go", (TypedName("?x"), TypedName("?x"))),
                                Action("GO")))
    graph = populate_domain(domain, "d")
    assert extract_domain(graph, "d") == domain
    assert (iri("d/constant/a~2"), V.pddlName, Literal("A")) in graph
    assert (iri("d/action/go~2"), V.pddlName, Literal("GO")) in graph


# ---------------------------------------------------------------------------
# The IRI scheme and scoping


def test_iris_follow_the_structural_path():
    graph = blocks_graph()
    assert (iri("bw/action/stack"), V.hasPrecondition, iri("bw/action/stack/precondition")) in graph
    assert (iri("bw/action/stack/precondition"), V.hasRootNode, iri("bw/action/stack/pre")) in graph
    assert (iri("bw/action/stack/pre"), V.hasOperand, iri("bw/action/stack/pre/1")) in graph
    assert (iri("bw/action/stack/pre/1/arg/0"), V.refersToTerm, iri("bw/action/stack/param/y")) in graph
    assert (iri("bw/action/stack/eff/1"), V.assignsFluent, iri("bw/predicate/on")) in graph


def test_no_blank_nodes_and_every_part_belongs_to_its_owner():
    graph = kitchen_graph()
    assert not [t for triple in graph for t in triple if isinstance(t, BNode)]
    domain, problems = iri("kitchen/domain"), {iri("kitchen/problem/kp"), iri("kitchen/problem/kp2")}
    for node in set(graph.subjects(V.RDF.type, None)):
        if (node, V.RDF.type, V.OWL.Class) in graph or node == domain or node in problems:
            continue
        owner = graph.value(node, V.belongsToDomain) or graph.value(node, V.belongsToProblem)
        assert owner == domain or owner in problems, node
        problem_part = str(node).startswith(KB + "kitchen/problem/")
        assert (graph.value(node, V.belongsToProblem) is not None) == problem_part, node


def test_two_domains_with_the_same_action_do_not_collide():
    other = Domain("blocks2", predicates=BLOCKS.predicates, structures=BLOCKS.structures[:1])
    graph = blocks_graph() + populate_domain(other, "bw2")
    assert extract_domain(graph, "bw") == BLOCKS
    assert extract_domain(graph, "bw2") == other
    assert iri("bw/action/stack") != iri("bw2/action/stack")


def test_two_problems_with_the_same_object_do_not_collide():
    graph = kitchen_graph()
    mine = iri("kitchen/problem/kp/object/t1")
    theirs = iri("kitchen/problem/kp2/object/t1")
    assert (mine, V.RDF.type, V.ProblemObject) in graph
    assert (theirs, V.RDF.type, V.ProblemObject) in graph
    assert extract_problem(graph, "kitchen", "kp2").objects == (TypedName("t1", "truck"),)


def test_an_object_named_like_its_type_does_not_collide():
    domain = Domain("tidy", types=(TypeDecl("robot"),),
                    predicates=(PredicateDecl("free", (TypedName("?r", "robot"),)),))
    problem = Problem("p", "tidy", objects=(TypedName("robot", "robot"),),
                      init=(Atom("free", (Const("robot"),)),))
    graph = populate_domain(domain, "tidy") + populate_problem(problem, "tidy")
    robot_object, robot_type = iri("tidy/problem/p/object/robot"), iri("tidy/type/robot")
    assert (robot_object, V.RDF.type, robot_type) in graph
    assert (robot_type, V.RDF.type, V.OWL.Class) in graph
    assert extract_problem(graph, "tidy", "p") == problem


def test_variables_are_scoped_per_action_and_quantifier():
    graph = blocks_graph()
    assert (iri("bw/action/stack/pre/0/arg/0"), V.refersToTerm, iri("bw/action/stack/param/x")) in graph
    assert (iri("bw/action/unstack/pre/0/arg/0"), V.refersToTerm, iri("bw/action/unstack/param/x")) in graph
    # an inner ?x shadows the parameter ?x
    shadow = Action("a", (TypedName("?x"),), Exists((TypedName("?x"),), Atom("clear", (x,))))
    domain = Domain("s", predicates=BLOCKS.predicates, structures=(shadow,))
    graph = populate_domain(domain, "s")
    assert (iri("s/action/a/pre/0/arg/0"), V.refersToTerm, iri("s/action/a/pre/var/x")) in graph
    assert extract_domain(graph, "s") == domain


def test_pddl_types_are_classes_with_safe_disjointness():
    graph = populate_domain(KITCHEN, "k")
    truck, vehicle, place, site = (iri(f"k/type/{n}") for n in ("truck", "vehicle", "place", "site"))
    root = iri("k/type/object")
    assert (truck, V.RDFS.subClassOf, vehicle) in graph
    assert (root, V.RDFS.subClassOf, V.PDDLObject) in graph
    assert (site, V.pddlName, Literal("Site")) in graph
    assert (iri("k/constant/depot"), V.RDF.type, place) in graph
    # place and vehicle are members of an either parent: not declared disjoint
    assert not set(graph.triples((None, V.OWL.disjointWith, None)))
    siblings = Domain("z", types=(TypeDecl("a"), TypeDecl("b"), TypeDecl("c", "a"), TypeDecl("d", "a")))
    pairs = {(str(s)[len(KB) + 7:], str(o)[len(KB) + 7:])
             for s, _, o in populate_domain(siblings, "z").triples((None, V.OWL.disjointWith, None))}
    assert pairs == {("a", "b"), ("c", "d")}


# ---------------------------------------------------------------------------
# Deep formulas


def test_a_formula_5000_deep_round_trips():
    domain = Domain("deep", predicates=(PredicateDecl("ready"),),
                    structures=(Action("a", precondition=deep_not(5000)),))
    back = extract_domain(populate_domain(domain, "deep"), "deep")
    assert same(back, domain)


def test_a_deep_effect_and_expression_round_trip():
    expr: ir.NumExpr = N("1")
    for _ in range(3000):
        expr = Arith("-", (expr,))
    effect: ir.Effect = NumericEffect("increase", FuncTerm("total-cost"), expr)
    for _ in range(3000):
        effect = When(ready, effect)
    domain = Domain("deep", predicates=(PredicateDecl("ready"),),
                    functions=(FunctionDecl("total-cost"),),
                    structures=(Action("a", effect=effect),))
    assert same(extract_domain(populate_domain(domain, "deep"), "deep"), domain)


# ---------------------------------------------------------------------------
# Broken graphs: refused, with a breadcrumb from the domain to the node


def test_missing_predicate_link():
    graph = blocks_graph()
    graph.remove((iri("bw/action/stack/pre/1"), V.refersToPredicate, None))
    raises_kb(graph, "bw:stack > precondition > and[1] > atom: error: missing link: "
                     "bw:action/stack/pre/1 has no o2p:refersToPredicate")


def test_argument_pointing_at_nothing():
    graph = blocks_graph()
    arg = iri("bw/action/stack/pre/1/arg/0")
    graph.set((arg, V.refersToTerm, iri("bw/action/stack/param/nobody")))
    raises_kb(graph, "bw:stack > precondition > and[1] > atom(clear) > argument[0]: error: "
                     "refers to bw:action/stack/param/nobody, which is not a variable in scope")


def test_argument_pointing_at_a_variable_of_another_action():
    graph = blocks_graph()
    graph.set((iri("bw/action/stack/pre/1/arg/0"), V.refersToTerm, iri("bw/action/unstack/param/y")))
    raises_kb(graph, "bw:stack > precondition > and[1] > atom(clear) > argument[0]: error: "
                     "refers to bw:action/unstack/param/y, which is not a variable in scope")


def test_argument_without_a_term():
    graph = blocks_graph()
    graph.remove((iri("bw/action/stack/eff/1/arg/1"), V.refersToTerm, None))
    raises_kb(graph, "bw:stack > effect > and[1] > add(on) > argument[1]: error: missing link: "
                     "bw:action/stack/eff/1/arg/1 has no o2p:refersToTerm")


def test_index_gap():
    graph = blocks_graph()
    graph.set((iri("bw/action/stack/eff/1/arg/1"), V.hasArgumentIndex, Literal(2)))
    raises_kb(graph, "bw:stack > effect > and[1] > add(on): error: plan:hasArgumentIndex of the "
                     "o2p:hasArgument children of bw:action/stack/eff/1 are [0, 2], expected 0..1")


def test_operand_without_position():
    graph = blocks_graph()
    graph.remove((iri("bw/action/stack/pre/1"), V.hasPosition, None))
    raises_kb(graph, "bw:stack > precondition > and: error: missing link: "
                     "bw:action/stack/pre/1 has no o2p:hasPosition")


def test_node_of_unknown_kind():
    graph = blocks_graph()
    graph.remove((iri("bw/action/stack/pre/1"), V.RDF.type, None))
    graph.add((iri("bw/action/stack/pre/1"), V.RDF.type, V.O2P.Bogus))
    raises_kb(graph, "bw:stack > precondition > and[1] > bw:action/stack/pre/1: error: "
                     "node of unknown kind (types: o2p:Bogus); expected a condition")


def test_node_of_the_wrong_kind_for_its_slot():
    graph = blocks_graph()
    graph.set((iri("bw/action/stack/pre/1"), V.RDF.type, V.AddEffect))
    raises_kb(graph, "bw:stack > precondition > and[1] > bw:action/stack/pre/1: error: "
                     "expected a condition, found o2p:AddEffect")


def test_node_with_two_kinds():
    graph = blocks_graph()
    graph.add((iri("bw/action/stack/pre"), V.RDF.type, V.Or))
    raises_kb(graph, "bw:stack > precondition > bw:action/stack/pre: error: node has 2 kinds")


def test_two_values_for_a_functional_link():
    graph = blocks_graph()
    graph.add((iri("bw/action/stack/pre/1"), V.refersToPredicate, iri("bw/predicate/on")))
    raises_kb(graph, "bw:stack > precondition > and[1] > atom: error: "
                     "bw:action/stack/pre/1 has 2 values for o2p:refersToPredicate, expected one")


def test_dangling_root():
    graph = blocks_graph()
    graph.set((iri("bw/action/stack/precondition"), V.hasRootNode, iri("bw/action/stack/nothing")))
    raises_kb(graph, "bw:stack > precondition: error: dangling link: "
                     "bw:action/stack/nothing is not described in the KB")


def test_dangling_operand():
    graph = blocks_graph()
    graph.add((iri("bw/action/stack/pre"), V.hasOperand, iri("bw/action/stack/pre/9")))
    raises_kb(graph, "bw:stack > precondition > and: error: dangling link: "
                     "bw:action/stack/pre/9 is not described in the KB")


def test_node_with_two_parents():
    graph = blocks_graph()
    graph.set((iri("bw/action/unstack/precondition"), V.hasRootNode, iri("bw/action/stack/pre")))
    raises_kb(graph, "bw:unstack > precondition: error: bw:action/stack/pre is reached twice")


def test_cycle_is_refused_not_followed():
    domain = Domain("c", predicates=(PredicateDecl("ready"),),
                    structures=(Action("a", precondition=Not(Not(ready))),))
    graph = populate_domain(domain, "c")
    graph.set((iri("c/action/a/pre/0"), V.hasOperand, iri("c/action/a/pre")))
    raises_kb(graph, "c:a > precondition > not > not: error: c:action/a/pre is reached twice", "c")


def test_node_of_another_domain():
    other = populate_domain(BLOCKS, "other")
    graph = blocks_graph() + other
    graph.set((iri("bw/action/stack/pre/1"), V.refersToPredicate, iri("other/predicate/clear")))
    raises_kb(graph, "bw:stack > precondition > and[1] > atom: error: "
                     "other:predicate/clear is not a declared predicate of this domain")
    graph = blocks_graph() + other
    graph.set((iri("bw/action/stack/precondition"), V.hasRootNode, iri("other/action/stack/pre")))
    raises_kb(graph, "bw:stack > precondition: error: other:action/stack/pre should belong to "
                     "bw:domain (plan:belongsToDomain), found other:domain")


def test_assigned_value_contradicting_the_kind():
    graph = blocks_graph()
    graph.set((iri("bw/action/stack/eff/1"), V.assignsValue, Literal(False)))
    raises_kb(graph, "bw:stack > effect > and[1] > add: error: plan:assignsValue of "
                     "bw:action/stack/eff/1 contradicts its kind")


def test_literal_of_the_wrong_type():
    graph = blocks_graph()
    graph.set((iri("bw/action/stack/pre/1"), V.hasPosition, Literal("one")))
    raises_kb(graph, "bw:stack > precondition > and: error: o2p:hasPosition of "
                     "bw:action/stack/pre/1 must be a non-negative integer, found one")


def test_unknown_domain_and_problem():
    graph = blocks_graph()
    with pytest.raises(KBError, match=re.escape("no domain with id 'nope' in the KB (domains: bw)")):
        extract_domain(graph, "nope")
    with pytest.raises(KBError, match=re.escape("bw: error: no problem named 'p9' (problems of bw: none)")):
        extract_problem(graph, "bw", "p9")


def test_problem_referring_to_what_the_domain_lacks():
    problem = Problem("p", "blocks", objects=(TypedName("a"),), init=(Atom("ontable", (Const("a"),)),))
    graph = blocks_graph() + populate_problem(problem, "bw")
    with pytest.raises(KBError, match=re.escape(
            "bw:p > init[0] > atom: error: bw:predicate/ontable is not a declared predicate")):
        extract_problem(graph, "bw", "p")


# ---------------------------------------------------------------------------
# Populate refuses what it cannot store


def test_unbound_variable_is_refused():
    bad = Action("stack", (TypedName("?x"),), Atom("on", (x, Var("?z"))))
    with pytest.raises(KBError, match=re.escape(
            "bw:stack > precondition > atom(on) > argument[1]: error: variable ?z is not bound here")):
        populate_domain(Domain("blocks", predicates=BLOCKS.predicates, structures=(bad,)), "bw")


def test_undeclared_predicate_is_refused():
    bad = Action("stack", (), Atom("nope"))
    with pytest.raises(KBError, match=re.escape("undeclared predicate 'nope'")):
        populate_domain(Domain("blocks", predicates=BLOCKS.predicates, structures=(bad,)), "bw")


def test_ill_typed_ir_is_a_type_error():
    bad = Action("stack", (), AddEffect(Atom("clear")))  # an effect as a precondition
    with pytest.raises(TypeError, match="expected a condition here, found AddEffect"):
        populate_domain(Domain("blocks", predicates=BLOCKS.predicates, structures=(bad,)), "bw")


@pytest.mark.parametrize("kb_id", ["", "1bw", "b w", "bw/x", "bw#"])
def test_invalid_kb_ids_are_refused(kb_id):
    with pytest.raises(KBError, match="invalid KB id"):
        populate_domain(BLOCKS, kb_id)


# ---------------------------------------------------------------------------
# The IPC corpus


def _parser():
    return pytest.importorskip("owl2pddl.pddl.parser", reason="PDDL front end not built yet")


@pytest.mark.slow
def test_corpus_round_trips(corpus):
    parser = _parser()
    for name, domain_file, problem_files in corpus:
        domain = parser.parse_domain(domain_file.read_text(), str(domain_file))
        graph = populate_domain(domain, "c")
        assert extract_domain(graph, "c") == domain, name
        for problem_file in problem_files:
            problem = parser.parse_problem(problem_file.read_text(), str(problem_file), domain)
            both = graph + populate_problem(problem, "c")
            assert extract_problem(both, "c", problem.name) == problem, problem_file


@pytest.mark.slow
def test_extraction_of_the_largest_scale_instance_is_lossless(corpus):
    """The ~1,600-fact instance comes back whole (its speed is measured by
    benchmarks/bench_compiler.py, not here: tests do not time things)."""
    parser = _parser()
    scale = next((pair for pair in corpus if pair[0] == "scale"), None)
    if scale is None:
        pytest.skip("no scale/ folder in the corpus")
    _, domain_file, problem_files = scale
    domain = parser.parse_domain(domain_file.read_text(), str(domain_file))
    biggest = max(problem_files, key=lambda p: p.stat().st_size)
    problem = parser.parse_problem(biggest.read_text(), str(biggest), domain)
    graph = populate_domain(domain, "t") + populate_problem(problem, "t")
    assert extract_problem(graph, "t", problem.name) == problem
