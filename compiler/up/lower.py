"""IR -> Unified Planning: ``to_up``.

The target is the ``Problem`` that UP's own ``PDDLReader`` builds from the
PDDL text the IR stands for, so that ``to_up(parse(text)) ==
PDDLReader().parse_problem_string(text)`` wherever the reader accepts the
text.  Where the reader's choices are arbitrary, they are followed:

* names are lower-cased (the reader lower-cases the whole file); a name UP's
  single namespace already holds gets a ``_0``/``_1`` suffix (the reader
  fails instead), recorded in the returned ``NameMap``;
* the type ``object`` exists in UP only when something is untyped or typed
  ``object`` (or ``object`` is declared); it is then the root of every type;
* functions are ``RealType`` fluents; booleans default to false; numeric
  fluents have no default, so an undefined value stays undefined;
* ``(not p)`` in ``:init`` is dropped (closed world; the reader ignores it);
* a timed initial literal at ``t`` is a timed effect at ``StartTiming(t)``;
* ``(:metric minimize (total-time))`` is ``MinimizeMakespan``;
  ``(:metric minimize (total-cost))`` is ``MinimizeActionCosts`` (default
  0) when ``total-cost`` is used only as action costs, as the reader
  decides it; ``total-cost`` then is no fluent.

Where the reader fails or errs, ``to_up`` does what the PDDL means and the
result is UP's usual form: nested ``forall`` effects share one ``forall``
(the reader refuses them); nested ``when`` conditions are conjoined (the
reader keeps the inner one); an object or quantified variable may be
untyped (the reader fails); ``total-cost`` is read as action costs only if
each action increases it at most once, unconditionally, outside ``forall``.

Anything UP cannot represent raises ``UnsupportedFeature`` naming the item.
"""
from __future__ import annotations

import contextlib
from collections import OrderedDict
from dataclasses import dataclass
from fractions import Fraction
from typing import Iterator, Optional, Union

import unified_planning.model as upm
from unified_planning.environment import Environment, get_environment
from unified_planning.exceptions import (
    UPConflictingEffectsException, UPException, UPProblemDefinitionError,
)
from unified_planning.model import FNode
from unified_planning.model.metrics import (
    MaximizeExpressionOnFinalState, MinimizeActionCosts, MinimizeExpressionOnFinalState,
    MinimizeMakespan,
)

from owl2pddl import ir
from owl2pddl.errors import Owl2PddlError, UnsupportedFeature
from owl2pddl.up.lower_effects import EffectLowerer, EffectSpec, lower_conditions, lower_duration
from owl2pddl.up.lower_expr import MODAL_METHODS, TARGET, ExprLowerer, Symbols, number, up_var_name
from owl2pddl.up.names import NameAllocator, NameMap
from owl2pddl.up.scan import mentions, object_needed

TOTAL_COST = "total-cost"

UpAction = Union[upm.InstantaneousAction, upm.DurativeAction]


def to_up(domain: ir.Domain, problem: Optional[ir.Problem] = None, *,
          environment: Optional[Environment] = None) -> upm.Problem:
    """The UP ``Problem`` for ``domain`` (and ``problem``); see the module doc."""
    return to_up_with_names(domain, problem, environment=environment)[0]


def to_up_with_names(domain: ir.Domain, problem: Optional[ir.Problem] = None, *,
                     names: Optional[NameMap] = None,
                     environment: Optional[Environment] = None) -> tuple[upm.Problem, NameMap]:
    """``to_up`` and the names it chose.  ``names`` (e.g. from ``from_up``)
    fixes the UP name of the PDDL items it lists."""
    return _Lowering(domain, problem, names or NameMap(), get_environment(environment)).run()


@dataclass
class _PendingAction:
    """An action built but for its effects, which wait for the cost analysis."""

    action: UpAction
    effects: list[EffectSpec]
    where: str


class _Lowering:
    """One run of ``to_up``; the stages of ``run`` in order, each one method."""

    def __init__(self, domain: ir.Domain, problem: Optional[ir.Problem], names: NameMap,
                 env: Environment):
        self.domain, self.problem, self.names, self.env = domain, problem, names, env
        self.em, self.tm = env.expression_manager, env.type_manager
        self.sym = Symbols(env)
        self.alloc = NameAllocator(fold_source_case=True)

    def run(self) -> tuple[upm.Problem, NameMap]:
        self._reject_unsupported()
        up_problem = upm.Problem(self._problem_name(), self.env,
                                 initial_defaults={self.tm.BoolType(): self.em.FALSE()})
        self._declare_types(up_problem)
        fluents = self._declare_fluents()
        objects = self._declare_objects()
        pending = [self._action(structure) for structure in self.domain.actions]
        cost_mode = self._uses_action_costs(pending)
        for fluent in fluents:
            if not (cost_mode and fluent.name == self._total_cost_up_name()):
                up_problem.add_fluent(fluent)
        up_problem.add_objects(objects)
        costs = self._add_actions(up_problem, pending, cost_mode)
        if self.problem is not None:
            self._add_problem_part(up_problem, cost_mode, costs)
        return up_problem, NameMap(self.alloc.entries())

    # -- names -------------------------------------------------------------

    def _name(self, kind: str, pddl_name: str, where: Optional[str] = None) -> str:
        return self.alloc.allocate(kind, pddl_name, pddl_name.lower(),
                                   self.names.up_name(kind, pddl_name), where)

    def _problem_name(self) -> str:
        """UP keeps one name: the problem's, else the domain's (as the
        reader); the map pairs both PDDL names with it."""
        if self.problem is None:
            return self._name("domain", self.domain.name)
        name = self._name("problem", self.problem.name)
        self.alloc.allocate("domain", self.domain.name, name)
        return name

    # -- what UP cannot hold -----------------------------------------------

    def _reject_unsupported(self) -> None:
        if self.domain.derived:
            raise UnsupportedFeature("derived predicates (:derived)", TARGET,
                                     f"axiom {self.domain.derived[0].predicate}")
        for holder in (self.domain, self.problem):
            if holder is not None and holder.constraints is not None:
                _check_constraint_shape(holder.constraints, f"{_kind(holder)} {holder.name}")

    # -- declarations ------------------------------------------------------

    def _declare_types(self, up_problem: upm.Problem) -> None:
        """Types in declaration order, parents first, as the reader does:
        untyped or ``object``-typed use makes ``object`` the root of all."""
        needed = object_needed(self.domain, self.problem)
        parents: dict[str, Optional[str]] = {}
        for decl in self.domain.types:
            if isinstance(decl.parent, ir.Either):
                raise UnsupportedFeature(f"the type (either {' '.join(decl.parent.types)})",
                                         TARGET, f"type {decl.name}")
            parent = ir.OBJECT if decl.parent is None and needed else decl.parent
            parents[decl.name] = None if decl.name == ir.OBJECT else parent
        for name in parents:
            self._declare_type(up_problem, name, parents, needed)
        if needed and ir.OBJECT not in self.sym.types:
            self.sym.types[ir.OBJECT] = self._user_type(ir.OBJECT, None)

    def _declare_type(self, up_problem, name: str, parents: dict, needed: bool) -> None:
        if name in self.sym.types:
            return
        parent = parents[name]
        if parent is None or (parent == ir.OBJECT and not needed and parent not in parents):
            father = None
        elif parent in self.sym.types:
            father = self.sym.types[parent]
        elif parent in parents:
            if parent == name:
                raise Owl2PddlError(f"type {name!r} is declared a subtype of itself")
            self._declare_type(up_problem, parent, parents, needed)
            father = self.sym.types[parent]
        else:  # an undeclared parent becomes a root type
            father = self.sym.types[parent] = self._user_type(parent, None)
        self.sym.types[name] = self._user_type(name, father)
        # The reader's own call: a declared type stays even if nothing uses it.
        up_problem._add_user_type(self.sym.types[name])

    def _user_type(self, pddl_name: str, father: Optional[upm.Type]) -> upm.Type:
        return self.tm.UserType(self._name("type", pddl_name, f"type {pddl_name}"), father)

    def _signature(self, params: tuple[ir.TypedName, ...], where: str) -> OrderedDict:
        signature: OrderedDict = OrderedDict()
        for tn in params:
            up_name = up_var_name(tn.name)
            if up_name in signature:
                raise Owl2PddlError(f"parameter {tn.name} is declared twice", where)
            signature[up_name] = self.sym.type_of(tn.type, where)
        return signature

    def _declare_fluents(self) -> list[upm.Fluent]:
        fluents = []
        for decl in self.domain.predicates:
            where = f"predicate {decl.name}"
            fluents.append(self._fluent("predicate", decl.name, self.tm.BoolType(),
                                        decl.params, where))
        for decl in self.domain.functions:
            where = f"function {decl.name}"
            value_type = (self.tm.RealType() if decl.type in (None, "number")
                          else self.sym.type_of(decl.type, where))
            fluents.append(self._fluent("function", decl.name, value_type, decl.params, where))
        return fluents

    def _fluent(self, kind: str, name: str, value_type, params, where) -> upm.Fluent:
        fluent = upm.Fluent(self._name(kind, name, where), value_type,
                            self._signature(params, where), self.env)
        table = self.sym.predicates if kind == "predicate" else self.sym.functions
        table[name] = fluent
        return fluent

    def _declare_objects(self) -> list[upm.Object]:
        declared = [("constant", tn) for tn in self.domain.constants]
        if self.problem is not None:
            declared += [("object", tn) for tn in self.problem.objects]
        objects = []
        for kind, tn in declared:
            where = f"{kind} {tn.name}"
            if tn.name in self.sym.objects:
                raise Owl2PddlError(f"{tn.name!r} is declared twice", where)
            obj = upm.Object(self._name(kind, tn.name, where), self.sym.type_of(tn.type, where),
                             self.env)
            self.sym.objects[tn.name] = obj
            objects.append(obj)
        return objects

    # -- actions -----------------------------------------------------------

    def _action(self, structure: Union[ir.Action, ir.DurativeAction]) -> _PendingAction:
        where = f"action {structure.name}"
        with _located(where):
            name = self._name("action", structure.name, where)
            signature = self._signature(structure.parameters, where)
            durative = isinstance(structure, ir.DurativeAction)
            cls = upm.DurativeAction if durative else upm.InstantaneousAction
            action = cls(name, signature, self.env)
            scope = {tn.name: self.em.ParameterExp(action.parameter(up_var_name(tn.name)))
                     for tn in structure.parameters}
            if durative:
                _set_duration(action, lower_duration(self.sym, where, structure.duration, scope),
                              where)
                for interval, condition in lower_conditions(self.sym, where,
                                                            structure.condition, scope):
                    action.add_condition(interval, condition)
            elif structure.precondition is not None:
                action.add_precondition(ExprLowerer(self.sym, where).lower(
                    structure.precondition, scope))
            effects = ([] if structure.effect is None else
                       EffectLowerer(self.sym, where, durative).lower(structure.effect, scope))
        return _PendingAction(action, effects, where)

    def _add_actions(self, up_problem: upm.Problem, pending: list[_PendingAction],
                     cost_mode: bool) -> dict[UpAction, FNode]:
        """Adds the actions; in cost mode the ``total-cost`` increases become
        the returned costs instead of effects."""
        costs: dict[UpAction, FNode] = {}
        total_cost = self._total_cost_exp()
        for item in pending:
            cost = None
            with _located(item.where):
                for spec in item.effects:
                    if cost_mode and spec.fluent == total_cost:
                        cost = spec.value
                    else:
                        _add_effect(item.action, spec)
            if cost is not None:  # only now: an action hashes by its effects
                costs[item.action] = cost
            up_problem.add_action(item.action)
        return costs

    # -- action costs ------------------------------------------------------

    def _total_cost_up_name(self) -> Optional[str]:
        return self.alloc.get("function", self._total_cost_pddl_name() or "")

    def _total_cost_pddl_name(self) -> Optional[str]:
        for decl in self.domain.functions:
            if decl.name.lower() == TOTAL_COST and not decl.params:
                return decl.name
        return None

    def _total_cost_exp(self) -> Optional[FNode]:
        name = self._total_cost_pddl_name()
        return None if name is None else self.em.FluentExp(self.sym.functions[name])

    def _uses_action_costs(self, pending: list[_PendingAction]) -> bool:
        """UP's reading of ``total-cost`` as action costs: the metric is
        ``minimize (total-cost)``, ``total-cost`` starts at 0, and otherwise
        appears only in at most one unconditional increase per action, never
        in a condition, a value, a duration, a timed literal or the goal."""
        total_cost = self._total_cost_exp()
        p = self.problem
        if total_cost is None or p is None or p.metric is None or p.metric.direction != "minimize":
            return False
        if not (isinstance(p.metric.expr, ir.FuncTerm) and not p.metric.expr.args
                and p.metric.expr.name == self._total_cost_pddl_name()):
            return False
        if not self._cost_starts_at_zero() or any(
                mentions(init, self._total_cost_pddl_name()) for init in p.init
                if isinstance(init, ir.TimedInit)):
            return False
        if p.goal is not None and mentions(p.goal, self._total_cost_pddl_name()):
            return False
        return all(self._cost_only_increased(item, total_cost) for item in pending)

    def _cost_starts_at_zero(self) -> bool:
        name = self._total_cost_pddl_name()
        values = [init.value for init in self.problem.init
                  if isinstance(init, ir.FluentInit) and init.fluent.name == name]
        return bool(values) and isinstance(values[-1], ir.NumberLit) and \
            Fraction(values[-1].text) == 0

    def _fluents_in(self, node: FNode) -> set:
        return set(self.env.free_vars_extractor.get(node))

    def _cost_only_increased(self, item: _PendingAction, total_cost: FNode) -> bool:
        action = item.action
        if isinstance(action, upm.DurativeAction):
            bounds = (action.duration.lower, action.duration.upper)
            conditions = [c for cl in action.conditions.values() for c in cl]
        else:
            bounds, conditions = (), action.preconditions
        if any(total_cost in self._fluents_in(n) for n in (*bounds, *conditions)):
            return False
        cost_effects = [s for s in item.effects if s.fluent == total_cost]
        if len(cost_effects) > 1 or any(
                total_cost in self._fluents_in(s.value) | self._fluents_in(s.condition)
                for s in item.effects):
            return False
        return all(s.op == "increase" and s.condition.is_true() and not s.forall
                   for s in cost_effects)

    # -- the problem part --------------------------------------------------

    def _lower_goal(self, goal: ir.Formula) -> FNode:
        return ExprLowerer(self.sym, f"problem {self.problem.name}: goal").lower(goal, {})

    def _add_problem_part(self, up_problem: upm.Problem, cost_mode: bool,
                          costs: dict[UpAction, FNode]) -> None:
        where = f"problem {self.problem.name}"
        with _located(where):
            for init in self.problem.init:
                self._add_init(up_problem, init, cost_mode, where)
            if self.problem.goal is not None:
                up_problem.add_goal(self._lower_goal(self.problem.goal))
            for holder in (self.domain, self.problem):
                if holder.constraints is not None:
                    up_problem.add_trajectory_constraint(
                        ExprLowerer(self.sym, f"{where}: constraints").lower(holder.constraints, {}))
            metric = self._metric(cost_mode, costs, where)
            if metric is not None:
                up_problem.add_quality_metric(metric)

    def _add_init(self, up_problem: upm.Problem, init: ir.InitElement, cost_mode: bool,
                  where: str) -> None:
        exprs = ExprLowerer(self.sym, f"{where}: init")
        if isinstance(init, ir.Atom):
            up_problem.set_initial_value(exprs.lower(init, {}), self.em.TRUE())
        elif isinstance(init, ir.Not):
            return  # closed world: false already; UP's reader ignores it too
        elif isinstance(init, ir.FluentInit):
            if cost_mode and init.fluent.name == self._total_cost_pddl_name():
                return
            up_problem.set_initial_value(exprs.lower(init.fluent, {}),
                                         exprs.lower(init.value, {}))
        elif isinstance(init, ir.TimedInit):
            self._add_timed_init(up_problem, init, exprs, where)
        else:
            raise Owl2PddlError(f"not an initial fact: {type(init).__name__}", where)

    def _add_timed_init(self, up_problem, init: ir.TimedInit, exprs: ExprLowerer, where) -> None:
        time = number(self.env, init.time, where).constant_value()
        timing = upm.StartTiming(Fraction(time))
        fact = init.fact
        if isinstance(fact, ir.Atom):
            up_problem.add_timed_effect(timing, exprs.lower(fact, {}), self.em.TRUE())
        elif isinstance(fact, ir.Not) and isinstance(fact.arg, ir.Atom):
            up_problem.add_timed_effect(timing, exprs.lower(fact.arg, {}), self.em.FALSE())
        elif isinstance(fact, ir.FluentInit):
            up_problem.add_timed_effect(timing, exprs.lower(fact.fluent, {}),
                                        exprs.lower(fact.value, {}))
        else:
            raise Owl2PddlError(f"not a timed literal: {type(fact).__name__}", where)

    def _metric(self, cost_mode: bool, costs: dict, where: str):
        metric = self.problem.metric
        if metric is None:
            return None
        if metric.direction not in ("minimize", "maximize"):
            raise Owl2PddlError(f"unknown metric direction {metric.direction!r}", where)
        if isinstance(metric.expr, ir.TotalTime):
            if metric.direction == "maximize":
                raise UnsupportedFeature("maximizing (total-time)", TARGET, f"{where}: metric")
            return MinimizeMakespan(environment=self.env)
        if cost_mode:
            return MinimizeActionCosts(costs, self.em.Int(0), environment=self.env)
        expr = ExprLowerer(self.sym, f"{where}: metric").lower(metric.expr, {})
        cls = (MinimizeExpressionOnFinalState if metric.direction == "minimize"
               else MaximizeExpressionOnFinalState)
        return cls(expr, environment=self.env)


# ---------------------------------------------------------------------------
# Helpers


def _add_effect(action: UpAction, spec: EffectSpec) -> None:
    """Adds one flat effect with the API call matching its kind."""
    method = {"assign": "add_effect", "increase": "add_increase_effect",
              "decrease": "add_decrease_effect"}[spec.op]
    args = (spec.fluent, spec.value, spec.condition)
    if spec.timing is not None:
        timing = upm.StartTiming() if spec.timing == "start" else upm.EndTiming()
        args = (timing,) + args
    try:
        getattr(action, method)(*args, forall=spec.forall)
    except UPConflictingEffectsException as e:
        raise UnsupportedFeature(f"conflicting effects on {spec.fluent} ({e})", TARGET) from e


def _set_duration(action: upm.DurativeAction, duration: upm.DurationInterval, where: str):
    """UP refuses an interval it can see is empty; PDDL merely never applies
    such an action."""
    try:
        action.set_duration_constraint(duration)
    except UPProblemDefinitionError as e:
        raise UnsupportedFeature(f"an empty duration interval ({e})", TARGET, where) from e


@contextlib.contextmanager
def _located(where: str) -> Iterator[None]:
    """Turns UP's complaint about an ill-formed input into a located error."""
    try:
        yield
    except Owl2PddlError as e:
        if e.where is None:
            e.where = where
        raise
    except UPException as e:
        raise Owl2PddlError(str(e), where) from e


def _kind(holder: Union[ir.Domain, ir.Problem]) -> str:
    return "domain" if isinstance(holder, ir.Domain) else "problem"


def _check_constraint_shape(constraint: ir.Formula, where: str) -> None:
    """UP holds a constraint that is one modal operator, or an ``and`` /
    ``forall`` of them, each of always, sometime, sometime-before,
    sometime-after, at-most-once, with no modal operator nested inside."""
    parts = constraint.args if isinstance(constraint, ir.And) else (constraint,)
    for part in parts:
        body = part.body if isinstance(part, ir.Forall) else part
        if isinstance(body, ir.Preference):
            raise UnsupportedFeature("PDDL3 preferences", TARGET, where)
        if not isinstance(body, ir.Modal):
            raise UnsupportedFeature("a constraint that is not a PDDL3 modal operator",
                                     TARGET, where)
        if body.op not in MODAL_METHODS:
            raise UnsupportedFeature(f"the PDDL3 constraint {body.op}", TARGET, where)
