"""The IR <-> Unified Planning bridge: small named examples, per feature.

* ``to_up`` on hand-built IR, checked node by node against what the UP API
  builds for the same thing (and, where UP's reader reads the PDDL, against
  the reader);
* what UP cannot hold raises ``UnsupportedFeature``, message pinned;
* ``from_up`` on problems written with the UP API (and on UP's own example
  problems): write -> UP's reader gives back the problem up to
  ``pddl_normal_form``; ``to_up`` with the returned names gives it back
  exactly.
"""
from __future__ import annotations

import re
import warnings
from dataclasses import replace
from fractions import Fraction

import pytest
from hypothesis import HealthCheck, given, note, settings
import unified_planning.model as upm
from unified_planning.io import PDDLReader
from unified_planning.model.metrics import (
    MaximizeExpressionOnFinalState, MinimizeActionCosts, MinimizeExpressionOnFinalState,
    MinimizeMakespan,
)
from unified_planning.shortcuts import (
    GE, LT, And, BoolType, Equals, Exists, Forall, Iff, Implies, Int, Not, Or, Real, RealType,
    IntType, UserType, get_environment,
)

from owl2pddl import ir
from owl2pddl.errors import Owl2PddlError, UnsupportedFeature
from owl2pddl.pddl.writer import write_domain, write_problem
from owl2pddl.up import (
    FromUpOptions, NameMap, from_up, from_up_with_names, pddl_normal_form, to_up,
    to_up_with_names,
)
from owl2pddl.up.lift_expr import decimal_text
from owl2pddl.up.names import pddl_spelling
from strategies import domain_and_problems

pytestmark = pytest.mark.filterwarnings("ignore:'parseString' deprecated")

ENV = get_environment()
EM = ENV.expression_manager

# ---------------------------------------------------------------------------
# Builders for small IR examples

X, Y = ir.Var("?x"), ir.Var("?y")


def tn(name, type_=None):
    return ir.TypedName(name, type_)


def atom(p, *args):
    return ir.Atom(p, tuple(args))


def num(text):
    return ir.NumberLit(text)


def fterm(f, *args):
    return ir.FuncTerm(f, tuple(args))


def domain(**fields) -> ir.Domain:
    """A typed domain with types ``block < thing`` and predicates ``p``,
    ``q`` over blocks, unless ``fields`` say otherwise.  (Untyped entries
    come last in a typed list: the IR keeps them there.)"""
    base = dict(
        name="d",
        types=(ir.TypeDecl("block", "thing"), ir.TypeDecl("thing")),
        predicates=(ir.PredicateDecl("p", (tn("?b", "block"),)), ir.PredicateDecl("q")),
    )
    base.update(fields)
    return ir.Domain(**base)


def action(name="act", params=(tn("?x", "block"),), pre=None, eff=None):
    return ir.Action(name, tuple(params), pre, eff)


def problem(**fields) -> ir.Problem:
    base = dict(name="pb", domain_name="d", objects=(tn("b1", "block"), tn("b2", "block")),
                goal=atom("q"))
    base.update(fields)
    return ir.Problem(**base)


def read(domain_text: str, problem_text: str | None = None) -> upm.Problem:
    return PDDLReader().parse_problem_string(domain_text, problem_text)


def read_ir(d: ir.Domain, p: ir.Problem | None = None) -> upm.Problem:
    """UP's reader on our writer's text for the IR."""
    return read(write_domain(d), write_problem(p) if p is not None else None)


def only_action(up_problem: upm.Problem):
    (a,) = up_problem.actions
    return a


# ---------------------------------------------------------------------------
# to_up: types, objects, fluents


def test_typed_hierarchy_without_object_use_has_no_object_type():
    up = to_up(domain())
    thing, block = UserType("thing"), UserType("block", UserType("thing"))
    assert up.user_types == [thing, block]
    assert not up.has_type("object")


def test_untyped_use_makes_object_the_root_of_every_type():
    d = domain(predicates=(ir.PredicateDecl("p", (tn("?b"),)),))
    up = to_up(d)
    obj = UserType("object")
    assert up.user_types == [obj, UserType("thing", obj), UserType("block", UserType("thing", obj))]
    assert up.fluent("p").signature[0].type == obj
    assert up == read_ir(d)


def test_declared_object_type_is_the_root_even_when_unused():
    d = domain(types=(ir.TypeDecl("block", "thing"), ir.TypeDecl("thing", "object"),
                      ir.TypeDecl("object")))
    up = to_up(d)
    assert up.user_type("thing").father == UserType("object")
    assert up == read_ir(d)


def test_constants_and_objects_become_objects_and_the_map_tells_them_apart():
    d = domain(constants=(tn("table", "thing"),))
    up, names = to_up_with_names(d, problem())
    assert [o.name for o in up.all_objects] == ["table", "b1", "b2"]
    assert names.up_name("constant", "table") == "table"
    assert names.up_name("object", "b1") == "b1"
    assert names.pddl_name("problem", "pb") == "pb"


def test_predicates_are_bool_and_functions_real_fluents():
    d = domain(functions=(ir.FunctionDecl("f", (tn("?b", "block"),), "number"),
                          ir.FunctionDecl("g")))
    up = to_up(d)
    assert up.fluent("p").type == BoolType() and up.fluent("q").arity == 0
    assert up.fluent("f").type == RealType() and up.fluent("g").type == RealType()
    assert up.fluent("f").signature[0].name == "b"


def test_object_valued_function_is_a_user_type_fluent():
    d = domain(functions=(ir.FunctionDecl("loc", (tn("?b", "block"),), "thing"),))
    assert to_up(d).fluent("loc").type == UserType("thing")


def test_names_are_lower_cased_as_ups_reader_does():
    d = domain(predicates=(ir.PredicateDecl("On", (tn("?B", "block"),)),),
               structures=(action("Move", (tn("?B", "block"),), atom("On", ir.Var("?B"))),))
    up, names = to_up_with_names(d)
    assert up.fluent("on").signature[0].name == "b"
    assert names.up_name("action", "Move") == "move" and names.pddl_name("predicate", "on") == "On"


def test_a_name_ups_namespace_already_holds_is_suffixed():
    """PDDL lets an object share its type's name (tidybot); UP does not."""
    d = domain(types=(ir.TypeDecl("cart"),), predicates=())
    up, names = to_up_with_names(d, problem(objects=(tn("cart", "cart"),), goal=None))
    assert up.object("cart_0").type == UserType("cart")
    assert names.up_name("object", "cart") == "cart_0"
    assert names.pddl_name("object", "cart_0") == "cart"


def test_a_given_name_map_fixes_up_names():
    names = NameMap((("predicate", "p", "Pred"), ("type", "block", "Block")))
    up, _ = to_up_with_names(domain(), names=names)
    assert up.has_fluent("Pred") and up.has_type("Block")


def test_declaring_a_name_twice_is_an_input_error():
    d = domain(predicates=(ir.PredicateDecl("on"), ir.PredicateDecl("ON")))
    with pytest.raises(Owl2PddlError, match=r"predicate 'ON' is declared twice"):
        to_up(d)


# ---------------------------------------------------------------------------
# to_up: formulas


def lowered_precondition(pre: ir.Formula, **dom) -> upm.FNode:
    up = to_up(domain(structures=(action(pre=pre),), **dom))
    (p,) = only_action(up).preconditions
    return p


def up_param():
    return EM.ParameterExp(upm.Parameter("x", UserType("block", UserType("thing"))))


def up_p(arg):
    return EM.FluentExp(upm.Fluent("p", BoolType(), b=UserType("block", UserType("thing"))),
                        [arg])


Q = EM.FluentExp(upm.Fluent("q"))


@pytest.mark.parametrize("formula,expected", [
    (ir.And((atom("p", X), atom("q"))), lambda: And(up_p(up_param()), Q)),
    (ir.Or((atom("p", X), ir.Not(atom("q")))), lambda: Or(up_p(up_param()), Not(Q))),
    (ir.Imply(atom("q"), atom("p", X)), lambda: Implies(Q, up_p(up_param()))),
    (ir.And((atom("q"),)), lambda: Q),  # UP folds a one-argument and
])
def test_connectives(formula, expected):
    assert lowered_precondition(formula) == expected()


def test_quantifiers_bind_variables_named_without_the_question_mark():
    block = UserType("block", UserType("thing"))
    y = upm.Variable("y", block)
    pre = ir.Exists((tn("?y", "block"),), ir.Forall((tn("?z", "block"),), ir.And((
        atom("p", Y), ir.Not(ir.Equals(Y, ir.Var("?z")))))))
    z = upm.Variable("z", block)
    expected = Exists(Forall(And(up_p(EM.VariableExp(y)), Not(Equals(y, z))), z), y)
    assert lowered_precondition(pre) == expected


def test_a_quantified_variable_shadows_a_parameter():
    pre = ir.Exists((tn("?x", "block"),), atom("p", X))
    x = upm.Variable("x", UserType("block", UserType("thing")))
    assert lowered_precondition(pre) == Exists(up_p(EM.VariableExp(x)), x)


def test_comparisons_follow_up_which_has_only_lt_and_le():
    funcs = dict(functions=(ir.FunctionDecl("g", (), "number"),))
    g = EM.FluentExp(upm.Fluent("g", RealType()))
    gt = ir.Comparison(">", fterm("g"), num("1.5"))
    assert lowered_precondition(gt, **funcs) == LT(Real(Fraction(3, 2)), g)
    ge = ir.Comparison(">=", fterm("g"), ir.Arith("-", (num("3"),)))
    assert lowered_precondition(ge, **funcs) == GE(g, EM.Times(Int(-1), Int(3)))


@pytest.mark.parametrize("text,expected", [
    ("5", Int(5)), ("5.0", Int(5)), ("-3", Int(-3)), ("0.25", Real(Fraction(1, 4))),
])
def test_numbers_are_int_when_integral(text, expected):
    funcs = dict(functions=(ir.FunctionDecl("g", (), "number"),))
    g = EM.FluentExp(upm.Fluent("g", RealType()))
    assert lowered_precondition(ir.Comparison("=", fterm("g"), num(text)), **funcs) == \
        Equals(g, expected)


# ---------------------------------------------------------------------------
# to_up: effects


def lowered_effects(eff: ir.Effect, **dom) -> list[upm.Effect]:
    return list(only_action(to_up(domain(structures=(action(eff=eff),), **dom))).effects)


def test_add_and_delete_effects():
    effs = lowered_effects(ir.AndEffect((ir.AddEffect(atom("q")), ir.DelEffect(atom("p", X)))))
    assert [(str(e.fluent), e.value.is_true(), e.is_conditional()) for e in effs] == [
        ("q", True, False), ("p(x)", False, False)]


def test_when_conditions_are_simplified_as_ups_reader_does():
    eff = ir.When(ir.And((atom("q"), atom("q"))), ir.AddEffect(atom("p", X)))
    (e,) = lowered_effects(eff)
    assert e.condition == Q  # (and q q) simplified


def test_forall_effect_carries_its_variables():
    eff = ir.ForallEffect((tn("?y", "block"),), ir.When(atom("p", Y), ir.DelEffect(atom("p", Y))))
    (e,) = lowered_effects(eff)
    y = upm.Variable("y", UserType("block", UserType("thing")))
    assert e.forall == (y,) and e.condition == up_p(EM.VariableExp(y))


def test_numeric_effects():
    funcs = dict(functions=(ir.FunctionDecl("g", (), "number"),))
    effs = lowered_effects(ir.AndEffect((
        ir.NumericEffect("increase", fterm("g"), num("2")),
        ir.NumericEffect("decrease", fterm("g"), num("1")),
    )), **funcs)
    assert [(e.is_increase(), e.is_decrease(), e.value) for e in effs] == [
        (True, False, Int(2)), (False, True, Int(1))]
    (assign,) = lowered_effects(ir.NumericEffect("assign", fterm("g"), num("0.5")), **funcs)
    assert assign.is_assignment() and assign.value == Real(Fraction(1, 2))


# ---------------------------------------------------------------------------
# to_up: durative actions and timed initial literals


def durative(duration, condition=None, effect=None):
    return ir.DurativeAction("go", (tn("?x", "block"),), duration, condition, effect)


D = ir.DurationVar()


def test_fixed_duration_timed_conditions_and_effects():
    act = durative(
        ir.Comparison("=", D, num("5")),
        ir.And((ir.Timed("start", atom("q")), ir.Timed("all", atom("p", X)),
                ir.Forall((tn("?y", "block"),), ir.Timed("end", atom("p", Y))))),
        ir.AndEffect((ir.TimedEffect("start", ir.DelEffect(atom("q"))),
                      ir.When(ir.Timed("end", atom("p", X)), ir.TimedEffect("end", ir.AddEffect(atom("q")))))))
    d = domain(structures=(act,))
    up = to_up(d)
    go = only_action(up)
    assert go.duration == upm.FixedDuration(Int(5))
    assert set(go.conditions) == {upm.TimePointInterval(upm.StartTiming()),
                                  upm.OpenTimeInterval(upm.StartTiming(), upm.EndTiming()),
                                  upm.TimePointInterval(upm.EndTiming())}
    assert [str(e) for e in go.effects[upm.EndTiming()]] == ["if p(x) then q := true"]
    assert up == read_ir(d)


def test_duration_interval_in_either_order_and_open_ends():
    act = durative(ir.And((ir.Comparison("<", D, num("9")), ir.Comparison("<=", num("2"), D))),
                   effect=ir.TimedEffect("end", ir.AddEffect(atom("q"))))
    go = only_action(to_up(domain(structures=(act,))))
    assert go.duration == upm.DurationInterval(Int(2), Int(9), False, True)


def test_timed_initial_literals_are_timed_effects_at_start_timing():
    d = domain()
    p = problem(init=(ir.TimedInit(num("10"), atom("q")),
                      ir.TimedInit(num("11.5"), ir.Not(atom("p", ir.Const("b1"))))))
    up = to_up(d, p)
    assert {t: [str(e) for e in el] for t, el in up.timed_effects.items()} == {
        upm.StartTiming(10): ["q := true"], upm.StartTiming(Fraction(23, 2)): ["p(b1) := false"]}
    assert up == read_ir(d, p)


def test_negative_init_facts_are_dropped_and_numbers_may_stay_undefined():
    d = domain(functions=(ir.FunctionDecl("f", (tn("?b", "block"),), "number"),))
    p = problem(init=(ir.Not(atom("q")), ir.FluentInit(fterm("f", ir.Const("b1")), num("3"))))
    up = to_up(d, p)
    assert up.explicit_initial_values == {
        EM.FluentExp(up.fluent("f"), [up.object("b1")]): Int(3)}
    assert up.initial_value(EM.FluentExp(up.fluent("f"), [up.object("b2")])) is None
    assert up == read_ir(d, p)


# ---------------------------------------------------------------------------
# to_up: metrics and action costs

COST = ir.FunctionDecl("total-cost", (), "number")


def cost_domain(cost_effect=ir.NumericEffect("increase", fterm("total-cost"), num("2")), pre=None):
    return domain(functions=(COST,), structures=(
        action(pre=pre, eff=ir.AndEffect((ir.AddEffect(atom("q")), cost_effect))),
        action("free", eff=ir.AddEffect(atom("q")))))


def cost_problem(**fields):
    return problem(init=(ir.FluentInit(fterm("total-cost"), num("0")),),
                   metric=ir.Metric("minimize", fterm("total-cost")), **fields)


def test_total_cost_used_as_action_costs_becomes_minimize_action_costs():
    d, p = cost_domain(), cost_problem()
    up = to_up(d, p)
    assert not up.has_fluent("total-cost")
    (metric,) = up.quality_metrics
    assert isinstance(metric, MinimizeActionCosts)
    assert metric.costs == {up.action("act"): Int(2)} and metric.default == Int(0)
    assert up == read_ir(d, p)


def test_total_cost_read_in_a_precondition_stays_a_fluent():
    d = cost_domain(pre=ir.Comparison("<", fterm("total-cost"), num("9")))
    up = to_up(d, cost_problem())
    assert up.has_fluent("total-cost")
    assert isinstance(up.quality_metrics[0], MinimizeExpressionOnFinalState)
    assert up == read_ir(d, cost_problem())


@pytest.mark.parametrize("expr,direction,cls", [
    (ir.TotalTime(), "minimize", MinimizeMakespan),
    (fterm("g"), "minimize", MinimizeExpressionOnFinalState),
    (ir.Arith("+", (fterm("g"), num("1"))), "maximize", MaximizeExpressionOnFinalState),
])
def test_metrics(expr, direction, cls):
    d = domain(functions=(ir.FunctionDecl("g", (), "number"),))
    p = problem(init=(ir.FluentInit(fterm("g"), num("0")),), metric=ir.Metric(direction, expr))
    (metric,) = to_up(d, p).quality_metrics
    assert isinstance(metric, cls)


# ---------------------------------------------------------------------------
# to_up: what UP cannot represent


def unsupported(match: str):
    return pytest.raises(UnsupportedFeature, match=re.escape(match))


def test_derived_predicates_are_unsupported():
    d = domain(structures=(ir.DerivedPredicate("q", (), atom("p", ir.Const("b1"))),))
    with unsupported("axiom q: error: Unified Planning cannot represent derived predicates"):
        to_up(d)


def test_either_types_are_unsupported():
    d = domain(predicates=(ir.PredicateDecl("p", (tn("?b", ir.Either(("block", "thing"))),)),))
    with unsupported("predicate p: error: Unified Planning cannot represent the type "
                     "(either block thing)"):
        to_up(d)


def test_preferences_are_unsupported():
    p = problem(goal=ir.Preference("pref", atom("q")))
    with unsupported("problem pb: goal: error: Unified Planning cannot represent PDDL3 preferences"):
        to_up(domain(), p)


def test_modal_constraints_ups_lacks_are_unsupported():
    p = problem(constraints=ir.Modal("within", (num("3"),), (atom("q"),)))
    with unsupported("cannot represent the PDDL3 constraint within"):
        to_up(domain(), p)


def test_modal_constraints_up_has_become_trajectory_constraints():
    p = problem(constraints=ir.And((ir.Modal("always", (), (atom("q"),)),
                                    ir.Modal("sometime", (), (ir.Not(atom("q")),)))))
    (tc,) = to_up(domain(), p).trajectory_constraints
    assert tc == And(EM.Always(Q), EM.Sometime(Not(Q)))


def test_scale_effects_are_unsupported():
    eff = ir.NumericEffect("scale-up", fterm("g"), num("2"))
    d = domain(functions=(ir.FunctionDecl("g"),), structures=(action(eff=eff),))
    with unsupported("action act: error: Unified Planning cannot represent scale-up effects"):
        to_up(d)


def test_duration_outside_the_duration_constraint_is_unsupported():
    act = durative(ir.Comparison("=", D, num("5")), effect=ir.TimedEffect(
        "end", ir.NumericEffect("increase", fterm("g"), D)))
    d = domain(functions=(ir.FunctionDecl("g"),), structures=(act,))
    with unsupported("action go: error: Unified Planning cannot represent ?duration outside a "
                     "duration constraint"):
        to_up(d)


def test_one_sided_duration_constraints_are_unsupported():
    act = durative(ir.Comparison(">=", D, num("5")))
    with unsupported("a duration constraint other than (= ?duration e)"):
        to_up(domain(structures=(act,)))


def test_a_condition_read_at_another_time_than_its_effect_is_unsupported():
    act = durative(ir.Comparison("=", D, num("5")), effect=ir.When(
        ir.Timed("start", atom("q")), ir.TimedEffect("end", ir.AddEffect(atom("q")))))
    with unsupported("a conditional effect at end whose condition is read at start"):
        to_up(domain(structures=(act,)))


def test_an_untimed_condition_in_a_durative_action_is_unsupported():
    act = durative(ir.Comparison("=", D, num("5")), condition=atom("q"))
    with unsupported("a condition without (at start/at end/over all) in a durative action"):
        to_up(domain(structures=(act,)))


def test_maximizing_total_time_is_unsupported():
    with unsupported("maximizing (total-time)"):
        to_up(domain(), problem(metric=ir.Metric("maximize", ir.TotalTime())))


def test_an_undeclared_predicate_is_an_input_error_with_its_location():
    with pytest.raises(Owl2PddlError, match=r"action act: error: undeclared predicate 'r'"):
        to_up(domain(structures=(action(pre=atom("r")),)))


# ---------------------------------------------------------------------------
# from_up on problems written with the UP API


def robot_problem() -> upm.Problem:
    """UP's classic robot example, without battery, names in lower case."""
    location = UserType("location")
    robot_at = upm.Fluent("robot_at", BoolType(), l=location)
    connected = upm.Fluent("connected", BoolType(), l_from=location, l_to=location)
    move = upm.InstantaneousAction("move", l_from=location, l_to=location)
    l_from, l_to = move.parameters
    move.add_precondition(robot_at(l_from))
    move.add_precondition(Not(robot_at(l_to)))
    move.add_precondition(connected(l_from, l_to))
    move.add_effect(robot_at(l_from), False)
    move.add_effect(robot_at(l_to), True)
    p = upm.Problem("robot", initial_defaults={BoolType(): False})
    p.add_fluent(robot_at)
    p.add_fluent(connected)
    p.add_action(move)
    locations = [upm.Object(f"l{i}", location) for i in range(1, 4)]
    p.add_objects(locations)
    p.set_initial_value(robot_at(locations[0]), True)
    for a, b in zip(locations, locations[1:]):
        p.set_initial_value(connected(a, b), True)
    p.add_goal(robot_at(locations[-1]))
    return p


def blocks_problem() -> upm.Problem:
    """Blocks world with ``object`` as the root type, a constant and costs."""
    obj = UserType("object")
    block = UserType("block", obj)
    on = upm.Fluent("on", BoolType(), x=block, y=obj)
    clear = upm.Fluent("clear", BoolType(), x=obj)
    table = upm.Object("table", obj)
    move = upm.InstantaneousAction("move", b=block, src=obj, dst=obj)
    b, src, dst = move.parameters
    move.add_precondition(And(on(b, src), clear(b), clear(dst), Not(Equals(b, dst))))
    move.add_effect(on(b, dst), True)
    move.add_effect(on(b, src), False)
    move.add_effect(clear(src), True)
    move.add_effect(clear(dst), False, Not(Equals(dst, table)))
    p = upm.Problem("blocks", initial_defaults={BoolType(): False})
    for f in (on, clear):
        p.add_fluent(f)
    p.add_action(move)
    a, b_, c = (upm.Object(n, block) for n in "abc")
    p.add_objects([table, a, b_, c])
    for blk in (a, b_, c):
        p.set_initial_value(on(blk, table), True)
        p.set_initial_value(clear(blk), True)
    p.set_initial_value(clear(table), True)
    p.add_goal(And(on(a, b_), on(b_, c)))
    p.add_quality_metric(MinimizeActionCosts({move: Int(1)}, Int(0)))
    return p


def written_and_read(up_problem: upm.Problem) -> upm.Problem:
    return read_ir(*from_up(up_problem))


def test_from_up_robot_reads_back_as_its_normal_form():
    robot = robot_problem()
    assert written_and_read(robot) == pddl_normal_form(robot)
    assert written_and_read(robot) != robot  # three preconditions became one conjunction


def test_from_up_blocks_reads_back_equal():
    blocks = blocks_problem()
    assert written_and_read(blocks) == blocks
    d, p = from_up(blocks)
    assert [c.name for c in d.constants] == ["table"]  # an action mentions it
    assert [o.name for o in p.objects] == ["a", "b", "c"]
    assert d.requirements == (":strips", ":typing", ":negative-preconditions", ":equality",
                              ":conditional-effects", ":action-costs")


def test_from_up_plan_length_becomes_unit_action_costs():
    from unified_planning.model.metrics import MinimizeSequentialPlanLength
    robot = robot_problem()
    robot.add_quality_metric(MinimizeSequentialPlanLength())
    back = written_and_read(robot)
    assert back.quality_metrics == [MinimizeActionCosts({back.action("move"): Int(1)}, Int(0))]
    assert back == pddl_normal_form(robot)


def test_from_up_groups_effects_by_condition():
    d, _ = from_up(blocks_problem())
    (move,) = d.actions
    assert move.effect == ir.AndEffect((
        ir.AndEffect((ir.AddEffect(atom("on", ir.Var("?b"), ir.Var("?dst"))),
                      ir.DelEffect(atom("on", ir.Var("?b"), ir.Var("?src"))),
                      ir.AddEffect(atom("clear", ir.Var("?src"))))),
        ir.When(ir.Not(ir.Equals(ir.Var("?dst"), ir.Const("table"))),
                ir.DelEffect(atom("clear", ir.Var("?dst")))),
        ir.NumericEffect("increase", fterm("total-cost"), num("1"))))


def test_from_up_durative_closed_interval_is_written_as_three_conditions():
    location = UserType("location")
    at = upm.Fluent("at", BoolType(), l=location)
    go = upm.DurativeAction("go", a=location, b=location)
    a, b = go.parameters
    go.set_closed_duration_interval(2, Real(Fraction(7, 2)))
    go.add_condition(upm.ClosedTimeInterval(upm.StartTiming(), upm.EndTiming()), Not(at(b)))
    go.add_condition(upm.StartTiming(), at(a))
    go.add_effect(upm.StartTiming(), at(a), False)
    go.add_effect(upm.EndTiming(), at(b), True)
    p = upm.Problem("go", initial_defaults={BoolType(): False})
    p.add_fluent(at)
    p.add_action(go)
    l1, l2 = upm.Object("l1", location), upm.Object("l2", location)
    p.add_objects([l1, l2])
    p.set_initial_value(at(l1), True)
    p.add_timed_effect(upm.GlobalStartTiming(5), at(l1), False)
    p.add_goal(at(l2))
    p.add_quality_metric(MinimizeMakespan())
    d, pp = from_up(p)
    (action_,) = d.actions
    assert action_.duration == ir.And((ir.Comparison(">=", D, num("2")),
                                       ir.Comparison("<=", D, num("3.5"))))
    assert [c.when for c in action_.condition.args] == ["start", "all", "end", "start"]
    assert pp.init[-1] == ir.TimedInit(num("5"), ir.Not(atom("at", ir.Const("l1"))))
    assert written_and_read(p) == pddl_normal_form(p)


def test_from_up_names_are_spelt_for_pddl_and_mapped_back():
    robot = robot_problem()
    robot.name = "My Robot"
    robot.action("move").name = "Move"
    d, p, names = from_up_with_names(robot)
    assert (d.name, p.name, d.actions[0].name) == ("my_robot", "my_robot", "move")
    assert names.pddl_name("action", "Move") == "move"
    assert to_up_with_names(d, p, names=names)[0] == pddl_normal_form(robot)


@pytest.mark.parametrize("up_name,pddl", [
    ("Location", "location"), ("l 1", "l_1"), ("1st", "x_1st"), ("and", "and_"),
    ("at", "at"), ("robot-at", "robot-at"),
])
def test_pddl_spelling(up_name, pddl):
    assert pddl_spelling(up_name) == pddl


@pytest.mark.parametrize("value,text", [
    (Fraction(3, 2), "1.5"), (Fraction(-1, 8), "-0.125"), (Fraction(7), "7"),
    (Fraction(1, 1024), "0.0009765625"),
])
def test_decimal_text_is_exact(value, text):
    assert decimal_text(value, None) == text and Fraction(text) == value


# ---------------------------------------------------------------------------
# from_up: what PDDL cannot represent


def test_a_real_without_decimal_form_is_unsupported():
    p = robot_problem()
    g = upm.Fluent("g", RealType())
    p.add_fluent(g)
    p.set_initial_value(g, Real(Fraction(1, 3)))
    with unsupported("problem robot: error: PDDL cannot represent the number 1/3"):
        from_up(p)


def test_int_fluents_need_the_widening_option():
    p = robot_problem()
    p.add_fluent(upm.Fluent("count", IntType(0, 9)), default_initial_value=0)
    with unsupported("fluent count: error: PDDL cannot represent a fluent of type "
                     "integer[0, 9]"):
        from_up(p)
    d, pp = from_up(p, options=FromUpOptions(widen_numeric_types=True))
    assert d.functions == (ir.FunctionDecl("count", (), "number"),)
    assert ir.FluentInit(fterm("count"), num("0")) in pp.init


def test_iff_is_unsupported():
    p = robot_problem()
    p.add_goal(Iff(p.fluent("robot_at")(p.object("l1")), p.fluent("robot_at")(p.object("l2"))))
    with unsupported("PDDL cannot represent Iff"):
        from_up(p)


def test_assigning_an_expression_to_a_predicate_is_unsupported():
    p = robot_problem()
    move = p.action("move")
    move.add_effect(p.fluent("connected")(*move.parameters), p.fluent("robot_at")(move.parameters[0]))
    with unsupported("action move: error: PDDL cannot represent assigning the expression"):
        from_up(p)


def test_intermediate_effects_are_unsupported():
    location = UserType("location")
    at = upm.Fluent("at", BoolType(), l=location)
    go = upm.DurativeAction("go", a=location)
    go.set_fixed_duration(3)
    go.add_effect(upm.StartTiming(1), at(go.parameters[0]), True)
    p = upm.Problem("go")
    p.add_fluent(at, default_initial_value=False)
    p.add_action(go)
    with unsupported("action go: error: PDDL cannot represent a condition or effect at start + 1"):
        from_up(p)


def test_a_hierarchical_problem_is_unsupported():
    from unified_planning.model.htn import HierarchicalProblem
    with unsupported("PDDL cannot represent a HierarchicalProblem"):
        from_up(HierarchicalProblem("h"))


# ---------------------------------------------------------------------------
# from_up on UP's own example problems

EXAMPLES = None


def example_problems():
    global EXAMPLES
    if EXAMPLES is None:
        from unified_planning.test.examples import get_example_problems
        EXAMPLES = get_example_problems()
    return EXAMPLES


#: Measured with unified-planning 1.3.0: examples that need what PDDL lacks.
UNSUPPORTED_EXAMPLES = {
    "1d_movement": "processes and events",
    "basic_bool_fluent_param": "a parameter or object of type bool",
    "basic_numeric": "a fluent of type integer",
    "basic_oversubscription": "the quality metric oversubscription",
    "basic_with_default_values": "object-valued fluents",
    "durative_continuous_example": "continuous effects",
    "hierarchical_blocks_world_with_object": "a type named 'object' with a supertype",
    "htn-go": "a HierarchicalProblem",
    "robot": "a fluent of type real[0, 100]",
    "robot_fluent_of_user_type": "object-valued fluents",
    "robot_with_static_fluents_duration_timed_goals": "timed goals",
    "sched:basic": "a SchedulingProblem",
    "timed_connected_locations": "a condition or effect at start + 1",
}


def test_every_up_example_round_trips_or_is_unsupported():
    """For every example: either ``UnsupportedFeature`` (pinned for some), or
    UP's reader reads our text as ``to_up`` of our IR, and ``to_up`` with
    the returned names gives the example's normal form exactly."""
    supported = []
    for name, example in sorted(example_problems().items()):
        up = example.problem
        try:
            d, p, names = from_up_with_names(up)
        except UnsupportedFeature as e:
            assert name not in UNSUPPORTED_EXAMPLES or UNSUPPORTED_EXAMPLES[name] in str(e), name
            continue
        assert name not in UNSUPPORTED_EXAMPLES, name
        assert read_ir(d, p) == to_up(d, p), name
        assert to_up_with_names(d, p, names=names)[0] == pddl_normal_form(up), name
        supported.append(name)
    assert len(supported) >= 27  # measured: 27 of 66


def test_from_up_is_the_identity_on_its_own_image():
    """from_up(to_up(from_up(P))) == from_up(P), as IR, names carried."""
    for name in ("basic_conditional", "hierarchical_blocks_world", "matchcellar",
                 "robot_loader_adv", "safe_road", "locations_connected_cost_minimize",
                 "temporal_conditional", "basic_tils"):
        d, p, names = from_up_with_names(example_problems()[name].problem)
        again = to_up_with_names(d, p, names=names)[0]
        assert from_up(again, names=names) == (d, p), name


# ---------------------------------------------------------------------------
# Generated IR: to_up agrees with UP's reader, and from_up inverts to_up


def _without_axioms_and_constraints(domain: ir.Domain, problem):
    """Derived predicates and constraints make most drawn examples
    unsupported; without them (the predicates stay, as plain ones) far more
    examples reach the comparisons."""
    domain = replace(domain, constraints=None, structures=tuple(
        s for s in domain.structures if not isinstance(s, ir.DerivedPredicate)))
    return domain, (replace(problem, constraints=None) if problem is not None else None)


@settings(max_examples=150, deadline=None, suppress_health_check=list(HealthCheck))
@given(domain_and_problems())
def test_generated_ir_agrees_with_ups_reader_and_round_trips(pair):
    domain_, problems = pair
    d, p = _without_axioms_and_constraints(domain_, problems[0] if problems else None)
    try:
        up, names = to_up_with_names(d, p)
    except UnsupportedFeature:
        return
    texts = write_domain(d), write_problem(p) if p is not None else None
    note("\n".join(t for t in texts if t))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            reference = read(*texts)
    except Exception:  # UP's reader rejects more than UP can hold
        reference = None
    if reference is not None:
        assert up == reference
    try:
        d2, p2, names2 = from_up_with_names(up, names=names)
    except UnsupportedFeature:
        return
    assert to_up_with_names(d2, p2, names=names2)[0] == pddl_normal_form(up)
