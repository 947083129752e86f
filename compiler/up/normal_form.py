"""``pddl_normal_form``: a UP problem as it comes back from any PDDL text.

UP holds some distinctions that no PDDL text can carry; UP's ``PDDLReader``
always reads such a text the same one way.  ``pddl_normal_form(p)`` applies
exactly those rewrites to a copy of ``p``, so that the round-trip property
of ``from_up`` can be stated as an equality:

    PDDLReader(write(from_up(p))) == pddl_normal_form(p)

for ``p`` whose names are already valid lower-case PDDL names, whose
booleans default to false, and whose real constants are not integral (a
``Real`` 5 reads back as ``Int`` 5).  The rewrites:

    preconditions [c1, .., cn]              ->  [And(c1, .., cn)]       (n > 1)
    goals [g1, .., gn]                      ->  [And(g1, .., gn)]       (n > 1)
    trajectory constraints [t1, .., tn]     ->  [And(t1, .., tn).simplify()], TRUE ones dropped
    instantaneous effect condition c        ->  c.simplify()
    durative condition on [start, end]      ->  at start + over all + at end
        (half-open intervals likewise, without the open end)
    action costs {a: c}, default d          ->  {a: c, and every b with d != 0: d}, default 0
    minimize plan length                    ->  action costs {every a: 1}, default 0
        (UP's reader never makes MinimizeSequentialPlanLength)
    timed effect at GlobalStartTiming(t)    ->  at StartTiming(t)
    boolean grounding without a value       ->  false (closed world)
"""
from __future__ import annotations

import unified_planning.model as upm
from unified_planning.model.fluent import get_all_fluent_exp
from unified_planning.model.metrics import MinimizeActionCosts, MinimizeSequentialPlanLength
from unified_planning.model.timing import TimepointKind


def pddl_normal_form(problem: upm.Problem) -> upm.Problem:
    """A normalized copy of ``problem``; the input is left unchanged."""
    out = problem.clone()
    em = out.environment.expression_manager
    for action in out.actions:
        if isinstance(action, upm.DurativeAction):
            _split_intervals(action)
        else:
            _conjoin_preconditions(action, em)
            _simplify_effect_conditions(action)
    _conjoin_goals(out, em)
    _conjoin_constraints(out, em)
    _fold_default_cost(out, em)
    _false_by_default(out, em)
    _start_timed_effects(out)
    return out


def _conjoin_preconditions(action: upm.InstantaneousAction, em) -> None:
    if len(action.preconditions) > 1:
        conjunction = em.And(*action.preconditions)
        action.clear_preconditions()
        action.add_precondition(conjunction)


def _simplify_effect_conditions(action: upm.InstantaneousAction) -> None:
    effects = list(action.effects)
    action.clear_effects()
    for e in effects:
        condition = e.condition.simplify()
        if condition.is_false():
            continue
        method = (action.add_increase_effect if e.is_increase() else
                  action.add_decrease_effect if e.is_decrease() else action.add_effect)
        method(e.fluent, e.value, condition, forall=e.forall)


def _conjoin_goals(problem: upm.Problem, em) -> None:
    if len(problem.goals) > 1:
        conjunction = em.And(*problem.goals)
        problem.clear_goals()
        problem.add_goal(conjunction)


def _conjoin_constraints(problem: upm.Problem, em) -> None:
    constraints = [c for c in problem.trajectory_constraints if not c.is_true()]
    problem.clear_trajectory_constraints()
    if len(constraints) > 1:
        problem.add_trajectory_constraint(em.And(*constraints))
    elif constraints:
        problem.add_trajectory_constraint(constraints[0])


def _split_intervals(action: upm.DurativeAction) -> None:
    """Each condition on an interval from start to end becomes the point and
    open-interval conditions PDDL writes for it."""
    start, end = upm.StartTiming(), upm.EndTiming()
    items = [(i, c) for i, cl in action.conditions.items() for c in cl]
    action.clear_conditions()
    for interval, condition in items:
        if interval.lower == interval.upper or (interval.lower, interval.upper) != (start, end):
            action.add_condition(interval, condition)
            continue
        if not interval.is_left_open():
            action.add_condition(start, condition)
        action.add_condition(upm.OpenTimeInterval(start, end), condition)
        if not interval.is_right_open():
            action.add_condition(end, condition)


def _fold_default_cost(problem: upm.Problem, em) -> None:
    """Runs after the actions were rewritten: a rewritten action hashes anew,
    so the metric's own dict is looked up by action name."""
    metrics = problem.quality_metrics
    if len(metrics) == 1 and isinstance(metrics[0], MinimizeSequentialPlanLength):
        listed, default = {a.name: em.Int(1) for a in problem.actions}, em.Int(0)
    elif len(metrics) == 1 and isinstance(metrics[0], MinimizeActionCosts):
        listed = {a.name: c for a, c in metrics[0].costs.items()}
        default = metrics[0].default
    else:
        return
    costs = {}
    for action in problem.actions:
        cost = listed.get(action.name, default)
        if cost is None:
            return  # not a valid metric; nothing PDDL could say about it
        if action.name in listed or not (cost.is_constant() and cost.constant_value() == 0):
            costs[action] = cost
    problem.clear_quality_metrics()
    problem.add_quality_metric(MinimizeActionCosts(costs, em.Int(0), environment=problem.environment))


def _false_by_default(problem: upm.Problem, em) -> None:
    """PDDL's closed world: a boolean grounding with no value is false."""
    for fluent in problem.fluents:
        if fluent.type.is_bool_type() and fluent not in problem.fluents_defaults:
            for fluent_exp in get_all_fluent_exp(problem, fluent):
                if fluent_exp not in problem.explicit_initial_values:
                    problem.set_initial_value(fluent_exp, em.FALSE())


def _start_timed_effects(problem: upm.Problem) -> None:
    """UP's reader puts timed initial literals at ``StartTiming(t)``.  UP has
    no public way to remove a timed effect, hence the private dict."""
    moved = {}
    for timing, effects in problem.timed_effects.items():
        if timing.timepoint.kind == TimepointKind.GLOBAL_START:
            timing = upm.StartTiming(timing.delay)
        moved.setdefault(timing, []).extend(effects)
    problem._timed_effects = moved
