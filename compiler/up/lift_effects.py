"""UP durations, time points and effects -> IR (the parts of ``from_up``
that deal with one action's timing and effect list).

UP keeps effects flat; ``wrap_effect`` rebuilds the PDDL nesting for one
group of effects sharing time, ``forall`` variables and condition:

    (forall (vars) (when (at T c) (at T (and e1 .. en))))

each layer only where it applies (PDDL 2.1 puts the time inside ``when``).
"""
from __future__ import annotations

from typing import Optional

import unified_planning.model as upm
from unified_planning.model import FNode
from unified_planning.model.timing import TimepointKind

from owl2pddl import ir
from owl2pddl.errors import UnsupportedFeature
from owl2pddl.up.lift_expr import SOURCE, ExprLifter


def duration_formula(lifter: ExprLifter, duration: upm.DurationInterval) -> ir.Formula:
    """``(= ?duration e)`` for a closed point interval, else both bounds."""
    lower, upper = lifter.lift(duration.lower), lifter.lift(duration.upper)
    if duration.lower == duration.upper and not duration.is_left_open() \
            and not duration.is_right_open():
        return ir.Comparison("=", ir.DurationVar(), lower)
    return ir.And((
        ir.Comparison(">" if duration.is_left_open() else ">=", ir.DurationVar(), lower),
        ir.Comparison("<" if duration.is_right_open() else "<=", ir.DurationVar(), upper)))


def time_point(timing: upm.Timing, where: str) -> str:
    """``start`` or ``end`` for the action's own start/end, no delay."""
    if timing.delay == 0 and timing.timepoint.container is None:
        if timing.timepoint.kind == TimepointKind.START:
            return "start"
        if timing.timepoint.kind == TimepointKind.END:
            return "end"
    raise UnsupportedFeature(f"a condition or effect at {timing} (PDDL has only at start "
                             "and at end)", SOURCE, where)


def time_specs(interval: upm.TimeInterval, where: str) -> tuple[str, ...]:
    lower, upper = time_point(interval.lower, where), time_point(interval.upper, where)
    if lower == upper:
        if interval.is_left_open() or interval.is_right_open():
            raise UnsupportedFeature(f"the empty interval {interval}", SOURCE, where)
        return (lower,)
    if (lower, upper) != ("start", "end"):
        raise UnsupportedFeature(f"the interval {interval}", SOURCE, where)
    return (("start",) if not interval.is_left_open() else ()) + ("all",) + \
        (("end",) if not interval.is_right_open() else ())


def base_effect(lifter: ExprLifter, effect, where: str) -> ir.Effect:
    """The effect without its condition, variables and time."""
    target = lifter.lift(effect.fluent)
    if effect.is_increase() or effect.is_decrease():
        return ir.NumericEffect("increase" if effect.is_increase() else "decrease", target,
                                lifter.lift(effect.value))
    if not effect.is_assignment():
        raise UnsupportedFeature("continuous effects", SOURCE, where)
    if isinstance(target, ir.Atom):
        if not effect.value.is_bool_constant():
            raise UnsupportedFeature(f"assigning the expression {effect.value} to a predicate",
                                     SOURCE, where)
        return ir.AddEffect(target) if effect.value.bool_constant_value() else ir.DelEffect(target)
    value = lifter.lift(effect.value)
    if isinstance(value, ir.Const):
        raise UnsupportedFeature(f"assigning the object {effect.value} to a fluent (the IR "
                                 "has no form for it)", SOURCE, where)
    return ir.NumericEffect("assign", target, value)


def wrap_effect(lifter: ExprLifter, when: Optional[str], forall, condition: FNode,
          bases: list) -> ir.Effect:
    """``(forall (vars) (when (at T c) (at T (and bases))))``, each layer
    only where it applies."""
    body = bases[0] if len(bases) == 1 else ir.AndEffect(tuple(bases))
    if when is not None:
        body = ir.TimedEffect(when, body)
    if not condition.is_true():
        lifted = lifter.lift(condition)
        body = ir.When(ir.Timed(when, lifted) if when is not None else lifted, body)
    if forall:
        variables = tuple(ir.TypedName(lifter.names.variable(v), lifter.names.type_ref(v.type))
                          for v in forall)
        body = ir.ForallEffect(variables, body)
    return body
