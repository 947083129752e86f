"""IR effects, durative conditions and durations -> Unified Planning parts.

UP keeps an action's effects as a flat list: each effect is one assignment
(``fluent := value``, ``+=``, ``-=``) with its own condition, ``forall``
variables and, in a durative action, its own time point.  The IR keeps the
PDDL tree.  Flattening, as UP's ``PDDLReader`` does it:

    (and E1 E2)                  ->  effects(E1) ++ effects(E2)
    (when C E)                   ->  effects(E) under C ∧ (enclosing conditions),
                                     simplified; dropped when that is FALSE
    (forall (?v - t) E)          ->  effects(E) with ?v added to ``forall``
    (at start E) / (at end E)    ->  effects(E) at that time point
    (p t..)  (not (p t..))       ->  p(t..) := true / false
    (assign|increase|decrease f e)

Durative conditions are split the same way: ``(and ...)`` into its parts,
``(forall (?v) (at start C))`` into ``Forall(C, v)`` at start.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable, Optional

import unified_planning.model as upm
from unified_planning.model import FNode

from owl2pddl import ir
from owl2pddl.errors import Owl2PddlError, UnsupportedFeature
from owl2pddl.up.lower_expr import TARGET, TIME_SPEC_TEXT, ExprLowerer, Scope, Symbols


@dataclass(frozen=True)
class EffectSpec:
    """One flat UP effect, not yet added to its action.

    ``timing`` is ``"start"``/``"end"`` in a durative action, ``None`` in an
    instantaneous one; ``op`` is ``assign``, ``increase`` or ``decrease``;
    ``condition`` is already simplified and never FALSE.
    """

    timing: Optional[str]
    op: str
    fluent: FNode
    value: FNode
    condition: FNode
    forall: tuple[upm.Variable, ...] = ()


@dataclass(frozen=True)
class _Context:
    """What encloses an effect node: conditions and variables met on the
    way down, the time point (``timing``) and, for ``(when (at T C) E)``,
    the time its condition is read at (``cond_timing``).

    UP's reader simplifies the condition of an untimed ``when`` but not that
    of ``(when (at T C) ...)``; the flag next to each condition records which,
    so that both readings agree node for node."""

    scope: Scope
    conditions: tuple[tuple[FNode, bool], ...] = ()  # (condition, simplify it?)
    forall: tuple[upm.Variable, ...] = ()
    timing: Optional[str] = None
    cond_timing: Optional[str] = None


class EffectLowerer:
    """Flattens one action's effect tree into ``EffectSpec`` s.

    ``durative`` says whether time points are required (durative action) or
    forbidden (instantaneous action).  One ``_effect_<kind>`` method per
    effect kind; each either emits specs or returns the children to visit.
    """

    def __init__(self, symbols: Symbols, where: str, durative: bool):
        self._sym = symbols
        self._em = symbols.env.expression_manager
        self._where = where
        self._durative = durative
        self._exprs = ExprLowerer(symbols, where)
        self._visitors: dict[type, Callable] = {
            ir.AndEffect: self._effect_and,
            ir.When: self._effect_when,
            ir.ForallEffect: self._effect_forall,
            ir.TimedEffect: self._effect_timed,
            ir.AddEffect: self._effect_add,
            ir.DelEffect: self._effect_del,
            ir.NumericEffect: self._effect_numeric,
        }

    def lower(self, effect: ir.Effect, scope: Scope) -> list[EffectSpec]:
        """The flat effects, in source order (depth first)."""
        out: list[EffectSpec] = []
        work: list[tuple[ir.Effect, _Context]] = [(effect, _Context(scope))]
        while work:
            node, ctx = work.pop()
            visitor = self._visitors.get(type(node))
            if visitor is None:
                raise Owl2PddlError(f"not an effect: {type(node).__name__}", self._where)
            children = visitor(node, ctx, out)
            work.extend(reversed(children))
        return out

    # -- structure ---------------------------------------------------------

    def _effect_and(self, node: ir.AndEffect, ctx: _Context, out: list) -> list:
        return [(child, ctx) for child in node.args]

    def _effect_when(self, node: ir.When, ctx: _Context, out: list) -> list:
        condition, cond_timing, simplify = node.condition, ctx.cond_timing, True
        if isinstance(condition, ir.Timed):
            if not self._durative or condition.when == "all":
                raise UnsupportedFeature(
                    f"a conditional effect read {TIME_SPEC_TEXT[condition.when]}", TARGET,
                    self._where)
            condition, cond_timing, simplify = condition.body, condition.when, False
            self._check_times(cond_timing, ctx.timing)
        lowered = self._exprs.lower(condition, ctx.scope)
        return [(node.effect, replace(ctx, conditions=ctx.conditions + ((lowered, simplify),),
                                      cond_timing=cond_timing))]

    def _effect_forall(self, node: ir.ForallEffect, ctx: _Context, out: list) -> list:
        scope = dict(ctx.scope)
        variables = list(ctx.forall)
        for tn in node.variables:
            variable = self._sym.variable(tn, self._where)
            scope[tn.name] = self._em.VariableExp(variable)
            variables.append(variable)
        return [(node.effect, replace(ctx, scope=scope, forall=tuple(variables)))]

    def _effect_timed(self, node: ir.TimedEffect, ctx: _Context, out: list) -> list:
        if not self._durative:
            raise Owl2PddlError(f"(at {node.when} ...) in an instantaneous action", self._where)
        if ctx.timing is not None:
            raise Owl2PddlError("nested (at ...) effects", self._where)
        if node.when not in ("start", "end"):
            raise UnsupportedFeature(f"an effect {TIME_SPEC_TEXT.get(node.when, node.when)}",
                                     TARGET, self._where)
        self._check_times(ctx.cond_timing, node.when)
        return [(node.effect, replace(ctx, timing=node.when))]

    def _check_times(self, cond_timing: Optional[str], timing: Optional[str]) -> None:
        if cond_timing is not None and timing is not None and cond_timing != timing:
            raise UnsupportedFeature(
                f"a conditional effect {TIME_SPEC_TEXT[timing]} whose condition is read "
                f"{TIME_SPEC_TEXT[cond_timing]}", TARGET, self._where)

    # -- leaves ------------------------------------------------------------

    def _effect_add(self, node: ir.AddEffect, ctx: _Context, out: list) -> list:
        self._emit(out, ctx, "assign", node.atom, self._em.TRUE())
        return []

    def _effect_del(self, node: ir.DelEffect, ctx: _Context, out: list) -> list:
        self._emit(out, ctx, "assign", node.atom, self._em.FALSE())
        return []

    def _effect_numeric(self, node: ir.NumericEffect, ctx: _Context, out: list) -> list:
        if node.op not in ("assign", "increase", "decrease"):
            raise UnsupportedFeature(f"{node.op} effects", TARGET, self._where)
        value = self._exprs.lower(node.value, ctx.scope)
        self._emit(out, ctx, node.op, node.fluent, value)
        return []

    def _emit(self, out: list, ctx: _Context, op: str, target, value: FNode) -> None:
        if self._durative and ctx.timing is None:
            raise UnsupportedFeature("an effect without (at start/at end) in a durative action",
                                     TARGET, self._where)
        condition = self._condition(ctx)
        if condition.is_false():
            return  # never applies; UP's reader drops it as well
        fluent = self._exprs.lower(target, ctx.scope)
        out.append(EffectSpec(ctx.timing, op, fluent, value, condition, ctx.forall))


    def _condition(self, ctx: _Context) -> FNode:
        if not ctx.conditions:
            return self._em.TRUE()
        if len(ctx.conditions) == 1:
            condition, simplify = ctx.conditions[0]
            return condition.simplify() if simplify else condition
        return self._em.And(*(c for c, _ in ctx.conditions)).simplify()


def lower_conditions(symbols: Symbols, where: str, condition: Optional[ir.Formula],
                     scope: Scope) -> list[tuple[upm.TimeInterval, FNode]]:
    """A durative action's condition as ``(interval, condition)`` pairs.

        (and C1 C2)                    -> conditions(C1) ++ conditions(C2)
        (forall (?v - t) C)            -> conditions(C), each wrapped in Forall(., v)
        (at start C) | (at end C)      -> C at that time point
        (over all C)                   -> C on the open interval (start, end)
    """
    if condition is None:
        return []
    em = symbols.env.expression_manager
    exprs = ExprLowerer(symbols, where)
    out: list[tuple[upm.TimeInterval, FNode]] = []
    work: list[tuple[ir.Formula, Scope, tuple[upm.Variable, ...]]] = [(condition, scope, ())]
    while work:
        node, node_scope, variables = work.pop()
        if isinstance(node, ir.And):
            work.extend((arg, node_scope, variables) for arg in reversed(node.args))
        elif isinstance(node, ir.Forall):
            inner = dict(node_scope)
            new = [symbols.variable(tn, where) for tn in node.variables]
            inner.update((tn.name, em.VariableExp(v)) for tn, v in zip(node.variables, new))
            work.append((node.body, inner, variables + tuple(new)))
        elif isinstance(node, ir.Timed):
            lowered = exprs.lower(node.body, node_scope)
            out.append((_interval(node.when), em.Forall(lowered, *variables) if variables else lowered))
        else:
            raise UnsupportedFeature(
                "a condition without (at start/at end/over all) in a durative action",
                TARGET, where)
    return out


def _interval(when: str) -> upm.TimeInterval:
    if when == "start":
        return upm.TimePointInterval(upm.StartTiming())
    if when == "end":
        return upm.TimePointInterval(upm.EndTiming())
    if when == "all":
        return upm.OpenTimeInterval(upm.StartTiming(), upm.EndTiming())
    raise Owl2PddlError(f"unknown time specifier {when!r}")


def lower_duration(symbols: Symbols, where: str, duration: Optional[ir.Formula],
                   scope: Scope) -> upm.DurationInterval:
    """``(= ?duration e)`` is a fixed duration; ``(and (>= ?duration l)
    (<= ?duration u))`` (``>``/``<`` for open ends, either order) an
    interval.  Nothing else has a UP form."""
    if duration is None or duration == ir.And(()):
        raise UnsupportedFeature("a durative action without a duration constraint", TARGET,
                                 where)
    exprs = ExprLowerer(symbols, where)
    parts = duration.args if isinstance(duration, ir.And) else (duration,)
    bounds = [_duration_bound(part, where) for part in parts]
    if len(bounds) == 1 and bounds[0][0] == "=":
        return upm.FixedDuration(exprs.lower(bounds[0][1], scope))
    lower = [b for b in bounds if b[0] in (">", ">=")]
    upper = [b for b in bounds if b[0] in ("<", "<=")]
    if len(lower) != 1 or len(upper) != 1 or len(bounds) != 2:
        raise UnsupportedFeature("a duration constraint other than (= ?duration e) or one "
                                 "lower and one upper bound", TARGET, where)
    (lop, lexpr), (uop, uexpr) = lower[0], upper[0]
    return upm.DurationInterval(exprs.lower(lexpr, scope), exprs.lower(uexpr, scope),
                                lop == ">", uop == "<")


_FLIPPED = {"<": ">", "<=": ">=", ">": "<", ">=": "<=", "=": "="}


def _duration_bound(part: ir.Formula, where: str) -> tuple[str, ir.NumExpr]:
    """``(op ?duration e)`` or ``(op e ?duration)`` as ``(op, e)`` read with
    ``?duration`` on the left."""
    if isinstance(part, ir.Timed):
        raise UnsupportedFeature(f"a duration constraint {TIME_SPEC_TEXT[part.when]}",
                                 TARGET, where)
    if isinstance(part, ir.Comparison):
        if isinstance(part.left, ir.DurationVar):
            return part.op, part.right
        if isinstance(part.right, ir.DurationVar):
            return _FLIPPED[part.op], part.left
    raise UnsupportedFeature("a duration constraint not comparing ?duration", TARGET, where)
