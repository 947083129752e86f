"""Unified Planning -> IR: ``from_up``.

The IR is chosen so that our writer's PDDL, read by UP's ``PDDLReader``,
gives back the input problem, up to ``pddl_normal_form`` (what any PDDL
text loses; see ``normal_form.py``) and to names:

* every name is spelt as ``names.pddl_spelling`` makes it (lower case, no
  invalid characters), or as a given ``NameMap`` says; parameters and
  quantified variables are spelt ``?`` + that spelling;
* an object is a domain constant when an action mentions it (as UP's
  ``PDDLWriter`` decides), else a problem object;
* the type ``object`` is PDDL's root; when it is UP's only type the domain
  is untyped;
* action costs become ``(increase (total-cost) c)`` (``at end`` in a durative
  action) for every action whose cost is listed or non-zero, with
  ``(= (total-cost) 0)`` and ``(:metric minimize (total-cost))``;
* effects are grouped by (time, forall variables, condition) in order of
  first appearance; ``:requirements`` are derived from ``problem.kind``
  with the same table as UP's ``PDDLWriter``;
* the domain is named after the problem.

What PDDL cannot hold raises ``UnsupportedFeature``: other problem classes,
processes and events, timed goals, intermediate or continuous effects,
simulated effects, boolean assignments of non-constant values, integer
and bounded fluents (see ``FromUpOptions``), non-decimal rationals, several
quality metrics and metrics with no PDDL form, and object fluents beyond
their declaration, ``:init`` values and assignments of a variable (the IR
has no other form for them; UP's reader reads none of them).
"""
from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass
from fractions import Fraction
from typing import Optional, Union

import unified_planning.model as upm
from unified_planning.model import FNode
from unified_planning.model.fluent import get_all_fluent_exp
from unified_planning.model.metrics import (
    MaximizeExpressionOnFinalState, MinimizeActionCosts, MinimizeExpressionOnFinalState,
    MinimizeMakespan, MinimizeSequentialPlanLength,
)
from unified_planning.model.timing import TimepointKind

from owl2pddl import ir
from owl2pddl.errors import Owl2PddlError, UnsupportedFeature
from owl2pddl.up.lift_effects import base_effect, duration_formula, time_point, time_specs, wrap_effect
from owl2pddl.up.lift_expr import SOURCE, ExprLifter, PddlNames, decimal_text
from owl2pddl.up.names import (
    MODAL_RESERVED, OBJECT_KINDS, PDDL_RESERVED, TEMPORAL_RESERVED, NameAllocator, NameMap,
    pddl_spelling,
)
from owl2pddl.up.requirements import requirements_of

TOTAL_COST = "total-cost"

UpAction = Union[upm.InstantaneousAction, upm.DurativeAction]


@dataclass(frozen=True)
class FromUpOptions:
    """``widen_numeric_types``: write ``IntType`` and bounded ``RealType``
    fluents as plain PDDL numbers, dropping integrality and bounds (UP's
    reader reads them back as unbounded reals), instead of raising."""

    widen_numeric_types: bool = False


def from_up(problem: upm.Problem, *, names: Optional[NameMap] = None,
            options: FromUpOptions = FromUpOptions()) -> tuple[ir.Domain, ir.Problem]:
    """The IR domain and problem for ``problem``; see the module doc."""
    domain, pddl_problem, _ = from_up_with_names(problem, names=names, options=options)
    return domain, pddl_problem


def from_up_with_names(problem: upm.Problem, *, names: Optional[NameMap] = None,
                       options: FromUpOptions = FromUpOptions()
                       ) -> tuple[ir.Domain, ir.Problem, NameMap]:
    """``from_up`` and the names it chose; ``names`` (e.g. from ``to_up``)
    fixes the PDDL names of the UP items it lists."""
    return _Lifting(problem, names or NameMap(), options).run()


class _Lifting:
    """One run of ``from_up``; ``run`` lists the stages in order."""

    def __init__(self, problem: upm.Problem, names: NameMap, options: FromUpOptions):
        self.up, self.names, self.options = problem, names, options
        self.where = f"problem {problem.name}"

    def run(self) -> tuple[ir.Domain, ir.Problem, NameMap]:
        self._reject_unsupported()
        self.costs = self._action_costs()
        self.reserved = _reserved_words(self.up)
        constants = _objects_in_actions(self.up, self.costs)
        self._choose_names(constants)
        typed, types = self._types(constants)
        self.pddl = PddlNames(self.fluent_names, self.object_names, {},
                              _variable_name, lambda t: self._type_ref(t, typed))
        predicates, functions = self._fluents(typed)
        structures = tuple(self._action(a, typed) for a in self.up.actions)
        objects = [ir.TypedName(self.object_names[o.name], self._type_ref(o.type, typed))
                   for o in self.up.all_objects]
        is_constant = [self.object_kinds[o.name] == "constant" for o in self.up.all_objects]
        lifter = ExprLifter(self.pddl, self.where)
        domain = ir.Domain(
            name=self.domain_name, requirements=requirements_of(self.up, typed),
            types=types, constants=tuple(o for o, c in zip(objects, is_constant) if c),
            predicates=predicates, functions=functions, structures=structures)
        problem = ir.Problem(
            name=self.problem_name, domain_name=self.domain_name,
            objects=tuple(o for o, c in zip(objects, is_constant) if not c),
            init=self._init(lifter), goal=self._goal(lifter),
            constraints=self._constraints(lifter),
            metric=self._metric(lifter))
        entries = tuple((kind, pddl, up) for kind, up, pddl in self.alloc.entries())
        return domain, problem, NameMap(entries)

    # -- what PDDL cannot hold ---------------------------------------------

    def _reject_unsupported(self) -> None:
        if type(self.up) is not upm.Problem:
            raise UnsupportedFeature(f"a {type(self.up).__name__}", SOURCE, self.where)
        if self.up.processes or self.up.events:
            raise UnsupportedFeature("processes and events", SOURCE, self.where)
        if self.up.timed_goals:
            raise UnsupportedFeature("timed goals", SOURCE, self.where)
        if len(self.up.quality_metrics) > 1:
            raise UnsupportedFeature("more than one quality metric", SOURCE, self.where)
        for action in self.up.actions:
            if not isinstance(action, (upm.InstantaneousAction, upm.DurativeAction)) or \
                    isinstance(action, upm.SensingAction):
                raise UnsupportedFeature(f"a {type(action).__name__}", SOURCE,
                                         f"action {action.name}")

    def _action_costs(self) -> Optional[dict[str, FNode]]:
        """Action name -> cost, when the metric is about action costs; an
        action left out costs 0 (an explicit entry is kept, even 0).  The
        metric's dict is read by name: an action changed after the metric
        was made no longer hashes as its key."""
        metrics = self.up.quality_metrics
        metric = metrics[0] if len(metrics) == 1 else None
        em = self.up.environment.expression_manager
        if isinstance(metric, MinimizeSequentialPlanLength):
            return {a.name: em.Int(1) for a in self.up.actions}
        if not isinstance(metric, MinimizeActionCosts):
            return None
        listed = {a.name: c for a, c in metric.costs.items()}
        costs = {}
        for action in self.up.actions:
            cost = listed.get(action.name, metric.default)
            if cost is None:
                raise Owl2PddlError("the action-costs metric gives this action no cost",
                                    f"action {action.name}")
            if action.name in listed or not (cost.is_constant() and cost.constant_value() == 0):
                costs[action.name] = cost
        return costs

    # -- names -------------------------------------------------------------

    def _choose_names(self, constants: set[str]) -> None:
        """Types first (``object`` keeps its name), then fluents, objects and
        actions; ``total-cost`` is kept free when costs need it."""
        reserved = {ir.OBJECT}
        if self.costs is not None:
            reserved.add(TOTAL_COST)
        self.alloc = NameAllocator(reserved=reserved - {t.name for t in self.up.user_types},
                                   pddl_namespaces=True)
        name = self.up.name or "problem"
        self.domain_name = self.names.pddl_name("domain", name) or self._spell(name)
        self.problem_name = self.names.pddl_name("problem", name) or self._spell(name)
        self.alloc.allocate("domain", name, self.domain_name)
        self.alloc.allocate("problem", name, self.problem_name)
        self.type_names = {t.name: self._name("type", t.name) for t in self.up.user_types}
        self.fluent_names = {
            f.name: self._name("predicate" if f.type.is_bool_type() else "function", f.name)
            for f in self.up.fluents}
        self.object_kinds, self.object_names = {}, {}
        for obj in self.up.all_objects:
            given_kind, given_name = self.names.find_pddl(OBJECT_KINDS, obj.name) or (None, None)
            kind = "constant" if obj.name in constants or given_kind == "constant" else "object"
            self.object_kinds[obj.name] = kind
            self.object_names[obj.name] = self._name(kind, obj.name, given_name)
        self.action_names = {a.name: self._name("action", a.name) for a in self.up.actions}

    def _spell(self, up_name: str) -> str:
        return pddl_spelling(up_name, self.reserved)

    def _name(self, kind: str, up_name: str, preferred: Optional[str] = None) -> str:
        if preferred is None:
            preferred = self.names.pddl_name(kind, up_name)
        default = ir.OBJECT if (kind, up_name) == ("type", ir.OBJECT) else self._spell(up_name)
        return self.alloc.allocate(kind, up_name, default, preferred, f"{kind} {up_name}")

    # -- types -------------------------------------------------------------

    def _types(self, constants: set[str]) -> tuple[bool, tuple[ir.TypeDecl, ...]]:
        """Whether the domain is typed, and its ``:types``.

        Every root type is written ``- object`` (our writer needs untyped
        names last; UP's reader makes ``object`` a type only when something
        is typed with it).  UP's own ``object`` type, if any, must be the
        root of every other type; it is declared explicitly (last) when no
        declaration would otherwise make UP's reader create it."""
        user_types = self.up.user_types
        root = next((t for t in user_types if t.name == ir.OBJECT), None)
        if root is not None and root.father is not None:
            raise UnsupportedFeature("a type named 'object' with a supertype", SOURCE, "type object")
        others = [t for t in user_types if t is not root]
        if not others:
            return False, ()
        lone = [t.name for t in others if t.father is None]
        if root is not None and lone:
            raise UnsupportedFeature(
                f"the root types {', '.join(lone)} beside the type 'object' (PDDL puts every "
                "type under object)", SOURCE, f"type {lone[0]}")
        decls = tuple(ir.TypeDecl(self.type_names[t.name], ir.OBJECT if t.father is None
                                  else self.type_names[t.father.name]) for t in others)
        if root is not None and not self._object_typed_in_domain(root, constants):
            decls += (ir.TypeDecl(ir.OBJECT, None),)
        return True, decls

    def _object_typed_in_domain(self, root: upm.Type, constants: set[str]) -> bool:
        """Whether a predicate, function, constant or action parameter has
        type ``object``: then UP's reader creates the type by itself."""
        typed = [p.type for f in self.up.fluents for p in f.signature]
        typed += [o.type for o in self.up.all_objects if o.name in constants]
        typed += [p.type for a in self.up.actions for p in a.parameters]
        return root in typed

    def _type_ref(self, up_type: upm.Type, typed: bool) -> Optional[str]:
        if not up_type.is_user_type():
            raise UnsupportedFeature(f"a parameter or object of type {up_type} (PDDL has only "
                                     "user types there)", SOURCE, self.where)
        return self.type_names[up_type.name] if typed else None

    def _signature(self, parameters, typed: bool, where: str,
                   reserved: frozenset = frozenset()) -> tuple[dict[str, str], tuple]:
        """PDDL variable names for UP parameters, unique in their scope."""
        spelled: dict[str, str] = {}
        used = set(reserved)
        for p in parameters:
            base = _variable_spelling(p.name)
            name, count = base, 0
            while name in used:
                name, count = f"{base}_{count}", count + 1
            used.add(name)
            spelled[p.name] = name
        params = tuple(ir.TypedName(spelled[p.name], self._type_ref(p.type, typed))
                       for p in parameters)
        return spelled, params

    # -- fluents -----------------------------------------------------------

    def _fluents(self, typed: bool) -> tuple[tuple, tuple]:
        predicates, functions = [], []
        for fluent in self.up.fluents:
            where = f"fluent {fluent.name}"
            _, params = self._signature(fluent.signature, typed, where)
            name = self.fluent_names[fluent.name]
            if fluent.type.is_bool_type():
                predicates.append(ir.PredicateDecl(name, params))
            elif fluent.type.is_user_type():  # a PDDL 3.1 object fluent
                functions.append(ir.FunctionDecl(name, params, self.type_names[fluent.type.name]))
            else:
                self._check_numeric(fluent.type, where)
                functions.append(ir.FunctionDecl(name, params, "number"))
        if self.costs is not None:
            functions.append(ir.FunctionDecl(TOTAL_COST, (), "number"))
        return tuple(predicates), tuple(functions)

    def _check_numeric(self, value_type: upm.Type, where: str) -> None:
        if not (value_type.is_real_type() or value_type.is_int_type()):
            raise UnsupportedFeature(f"fluents of type {value_type}", SOURCE, where)
        exact = value_type.is_real_type() and value_type.lower_bound is None and \
            value_type.upper_bound is None
        if not exact and not self.options.widen_numeric_types:
            raise UnsupportedFeature(
                f"a fluent of type {value_type} (PDDL numbers are unbounded reals; "
                "FromUpOptions(widen_numeric_types=True) writes it as one)", SOURCE, where)

    # -- actions -----------------------------------------------------------

    def _action(self, action: UpAction, typed: bool) -> Union[ir.Action, ir.DurativeAction]:
        where = f"action {action.name}"
        durative = isinstance(action, upm.DurativeAction)
        reserved = frozenset({"?duration"}) if durative else frozenset()
        spelled, params = self._signature(action.parameters, typed, where, reserved)
        lifter = ExprLifter(self.pddl.for_parameters(spelled), where)
        name = self.action_names[action.name]
        if durative:
            return ir.DurativeAction(
                name, params, duration=duration_formula(lifter, action.duration),
                condition=self._durative_conditions(lifter, action, where),
                effect=self._effects(lifter, action, where))
        if action.simulated_effect is not None:
            raise UnsupportedFeature("simulated effects", SOURCE, where)
        return ir.Action(name, params, precondition=_conjunction(lifter, action.preconditions),
                         effect=self._effects(lifter, action, where))

    def _durative_conditions(self, lifter: ExprLifter, action: upm.DurativeAction,
                             where: str) -> Optional[ir.Formula]:
        """``(and (at start c) ...)``, one ``Timed`` per UP condition and time
        specifier; a closed interval [start, end] is at start, over all and
        at end, as UP's ``PDDLWriter`` writes it."""
        parts = []
        for interval, conditions in action.conditions.items():
            specs = time_specs(interval, where)
            parts += [ir.Timed(spec, lifter.lift(c)) for c in conditions for spec in specs]
        return ir.And(tuple(parts)) if parts else None

    def _effects(self, lifter: ExprLifter, action: UpAction, where: str) -> Optional[ir.Effect]:
        if isinstance(action, upm.DurativeAction):
            if action.continuous_effects:
                raise UnsupportedFeature("continuous effects", SOURCE, where)
            if action.simulated_effects:
                raise UnsupportedFeature("simulated effects", SOURCE, where)
            timed = [(time_point(t, where), e) for t, el in action.effects.items() for e in el]
        else:
            timed = [(None, e) for e in action.effects]
        groups: OrderedDict = OrderedDict()
        for when, effect in timed:
            key = (when, effect.forall, effect.condition)
            groups.setdefault(key, []).append(base_effect(lifter, effect, where))
        items = [wrap_effect(lifter, when, forall, condition, bases)
                 for (when, forall, condition), bases in groups.items()]
        if self.costs is not None and action.name in self.costs:
            cost = ir.NumericEffect("increase", ir.FuncTerm(TOTAL_COST),
                                    lifter.lift(self.costs[action.name]))
            items.append(ir.TimedEffect("end", cost) if isinstance(action, upm.DurativeAction)
                         else cost)
        return ir.AndEffect(tuple(items)) if items else None

    # -- the problem part --------------------------------------------------

    def _init(self, lifter: ExprLifter) -> tuple[ir.InitElement, ...]:
        """True atoms and numeric values (defaults made explicit), then the
        timed initial literals; false atoms are left to the closed world."""
        init: list[ir.InitElement] = []
        for fluent_exp, value in _initial_values(self.up).items():
            if value.is_bool_constant():
                if value.bool_constant_value():
                    init.append(lifter.lift(fluent_exp))
                continue
            if not value.is_constant():
                raise UnsupportedFeature("an initial value that is not a constant", SOURCE,
                                         self.where)
            init.append(ir.FluentInit(lifter.lift(fluent_exp), lifter.lift(value)))
        if self.costs is not None:
            init.append(ir.FluentInit(ir.FuncTerm(TOTAL_COST), ir.NumberLit("0")))
        for timing, effects in self.up.timed_effects.items():
            init += [self._timed_init(lifter, timing, e) for e in effects]
        return tuple(init)

    def _timed_init(self, lifter: ExprLifter, timing: upm.Timing, effect) -> ir.TimedInit:
        if timing.timepoint.kind not in (TimepointKind.GLOBAL_START, TimepointKind.START) \
                or timing.delay < 0:
            raise UnsupportedFeature(f"a timed effect at {timing}", SOURCE, self.where)
        if effect.is_conditional() or effect.is_forall() or not effect.is_assignment():
            raise UnsupportedFeature("a timed effect that is not a plain assignment", SOURCE,
                                     self.where)
        time = ir.NumberLit(decimal_text(Fraction(timing.delay), self.where))
        fact = lifter.lift(effect.fluent)
        if effect.value.is_bool_constant():
            return ir.TimedInit(time, fact if effect.value.bool_constant_value() else ir.Not(fact))
        if not effect.value.is_constant():
            raise UnsupportedFeature("a timed effect with a non-constant value", SOURCE, self.where)
        return ir.TimedInit(time, ir.FluentInit(fact, lifter.lift(effect.value)))

    def _constraints(self, lifter: ExprLifter) -> Optional[ir.Formula]:
        """The constraints' conjunction.  UP simplifies a constraint when it
        is added, possibly to TRUE (dropped: it says nothing, and UP's reader
        cannot read ``(:constraints ())``) or FALSE (no PDDL form)."""
        constraints = [c for c in self.up.trajectory_constraints if not c.is_true()]
        if any(c.is_false() for c in constraints):
            raise UnsupportedFeature("a trajectory constraint that simplified to false", SOURCE,
                                     self.where)
        return _conjunction(lifter, constraints)

    def _goal(self, lifter: ExprLifter) -> ir.Formula:
        """The goals' conjunction; ``(and)`` when there are none (UP's reader
        requires a goal section)."""
        return _conjunction(lifter, self.up.goals) or ir.And(())

    def _metric(self, lifter: ExprLifter) -> Optional[ir.Metric]:
        if not self.up.quality_metrics:
            return None
        metric = self.up.quality_metrics[0]
        if self.costs is not None:
            return ir.Metric("minimize", ir.FuncTerm(TOTAL_COST))
        if isinstance(metric, MinimizeMakespan):
            return ir.Metric("minimize", ir.TotalTime())
        if isinstance(metric, MinimizeExpressionOnFinalState):
            return ir.Metric("minimize", lifter.lift(metric.expression))
        if isinstance(metric, MaximizeExpressionOnFinalState):
            return ir.Metric("maximize", lifter.lift(metric.expression))
        raise UnsupportedFeature(f"the quality metric {metric}", SOURCE, self.where)


# ---------------------------------------------------------------------------
# Helpers


def _variable_name(variable: upm.Variable) -> str:
    return _variable_spelling(variable.name)


def _variable_spelling(up_name: str) -> str:
    """``?`` + the spelling; after a ``?`` no word is reserved."""
    return "?" + pddl_spelling(up_name, frozenset())


def _reserved_words(problem: upm.Problem) -> frozenset:
    if problem.trajectory_constraints:
        return MODAL_RESERVED
    if problem.timed_effects or any(isinstance(a, upm.DurativeAction) for a in problem.actions):
        return TEMPORAL_RESERVED
    return PDDL_RESERVED


def _conjunction(lifter: ExprLifter, conditions) -> Optional[ir.Formula]:
    """One formula for UP's list of conjuncts: ``None`` for none, the
    condition itself for one, else their ``and``."""
    lifted = [lifter.lift(c) for c in conditions]
    if not lifted:
        return None
    return lifted[0] if len(lifted) == 1 else ir.And(tuple(lifted))


def _initial_values(problem: upm.Problem) -> dict[FNode, FNode]:
    """Explicit initial values, then defaults for the groundings left unset.

    Unlike ``Problem.initial_values`` this does not write the defaults into
    the problem; a false boolean default is skipped (PDDL's closed world)."""
    values = dict(problem.explicit_initial_values)
    for fluent, default in problem.fluents_defaults.items():
        if default.is_bool_constant() and not default.bool_constant_value():
            continue
        for fluent_exp in get_all_fluent_exp(problem, fluent):
            values.setdefault(fluent_exp, default)
    return values


def _objects_in_actions(problem: upm.Problem, costs: Optional[dict]) -> set[str]:
    """Names of the objects some action mentions: PDDL needs them as
    ``:constants`` (UP's ``PDDLWriter`` decides the same way)."""
    roots: list[FNode] = list((costs or {}).values())
    for action in problem.actions:
        if isinstance(action, upm.DurativeAction):
            roots += [action.duration.lower, action.duration.upper]
            roots += [c for cl in action.conditions.values() for c in cl]
            effects = [e for el in action.effects.values() for e in el]
        else:
            roots += action.preconditions
            effects = action.effects
        roots += [n for e in effects for n in (e.fluent, e.value, e.condition)]
    names: set[str] = set()
    seen: set[int] = set()
    while roots:
        node = roots.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        if node.is_object_exp():
            names.add(node.object().name)
        roots.extend(node.args)
    return names
