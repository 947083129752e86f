"""Plan steps (PDDL names) <-> a UP plan, and why UP's validator refused one.

    steps --to_up_plan(NameMap)--> SequentialPlan | reasons (unknown action, object, ...)
    refused plan --explain_failure (UP's sequential simulator)--> the first failing step
                                                                 or the unmet goals

UP's validator says only that a plan is invalid; a model, or the
evaluation replaying a plan on another problem, needs to know which step
failed and which of its conditions did not hold.  The simulator walks the
plan and names them, in PDDL names.  Every reason has stage ``validate``
and code ``invalid-plan``; ``details["fault"]`` says which kind.
"""
from __future__ import annotations

from typing import Optional, Sequence

from .reasons import Reason


def step_text(action: str, args: Sequence[str]) -> str:
    return "(" + " ".join((action, *args)) + ")"


def _fault(fault: str, message: str, step: Optional[int] = None, **details) -> Reason:
    where = f"plan step {step}" if step is not None else ""
    details = {"fault": fault, **({"step": step} if step is not None else {}), **details}
    return Reason("validate", "invalid-plan", message, where=where, details=details)


def to_up_plan(up_problem, names, steps) -> tuple[Optional[object], tuple[Reason, ...]]:
    """The UP plan of ``steps`` (names compared case-insensitively, as PDDL
    does), or the reasons a step names no action or object of the problem."""
    from unified_planning.exceptions import UPTypeError
    from unified_planning.plans import ActionInstance, SequentialPlan

    actions = {p.lower(): u for k, p, u in names.entries if k == "action"}
    objects = {p.lower(): u for k, p, u in names.entries if k in ("object", "constant")}
    instances, reasons = [], []
    for k, step in enumerate(steps, 1):
        text = step_text(step.action, step.args)
        up_name = actions.get(step.action.lower())
        if up_name is None:
            reasons.append(_fault("unknown-action", f"Step {k}, {text}, names no action of the "
                                  f"domain; its actions are {', '.join(sorted(a for a in actions))}.",
                                  k, action=step.action))
            continue
        action = up_problem.action(up_name)
        if len(step.args) != len(action.parameters):
            reasons.append(_fault("wrong-arity", f"Step {k}, {text}, gives {len(step.args)} "
                                  f"argument(s); action '{step.action}' takes "
                                  f"{len(action.parameters)}.", k, action=step.action))
            continue
        missing = [a for a in step.args if a.lower() not in objects]
        if missing:
            reasons.append(_fault("unknown-object", f"Step {k}, {text}, names "
                                  f"{', '.join(missing)}, which the problem does not declare.",
                                  k, objects=missing))
            continue
        try:
            instances.append(ActionInstance(
                action, tuple(up_problem.object(objects[a.lower()]) for a in step.args)))
        except UPTypeError:
            reasons.append(_fault("wrong-type", f"Step {k}, {text}, gives an object of the "
                                  f"wrong type to action '{step.action}'.", k, action=step.action))
    if reasons:
        return None, tuple(reasons)
    return SequentialPlan(instances, environment=up_problem.environment), ()


def explain_failure(up_problem, names, up_plan, steps) -> tuple[Reason, ...]:
    """The first step of ``up_plan`` that cannot be applied, with the
    conditions that do not hold before it; else the goals left unmet."""
    from unified_planning.exceptions import UPException

    env = up_problem.environment
    with env.factory.SequentialSimulator(problem=up_problem) as sim:
        state = sim.get_initial_state()
        for k, (ai, step) in enumerate(zip(up_plan.actions, steps), 1):
            try:
                unmet, why = sim.get_unsatisfied_conditions(state, ai)
                nxt = sim.apply(state, ai) if not unmet and why is None else None
            except UPException:  # an action that grounds to nothing, conflicting effects
                unmet, nxt = [], None
            if nxt is None:
                conditions = [pddl_text(c, names) for c in unmet]
                said = (f"{', '.join(conditions)} {'does' if len(conditions) == 1 else 'do'} not "
                        "hold" if conditions else "it conflicts with the state")
                return (_fault("inapplicable-step",
                               f"Step {k}, {step_text(step.action, step.args)}, cannot be applied: "
                               f"{said} after the steps before it.", k,
                               action=step.action, args=list(step.args), unsatisfied=conditions),)
            state = nxt
        goals = [pddl_text(g, names) for g in _unmet_goals(up_problem, sim, state)]
    return (_fault("goal-not-reached",
                   f"The plan ends without reaching the goal: {', '.join(goals) or 'a goal'} "
                   f"{'does' if len(goals) == 1 else 'do'} not hold after its last step.",
                   unsatisfied=goals),)


def _unmet_goals(up_problem, sim, state) -> list:
    """The conjuncts of the goal that do not hold in ``state`` (UP keeps a
    goal ``(and ...)`` whole; a model fixes its problem fact by fact)."""
    from unified_planning.model.walkers import StateEvaluator

    evaluator = StateEvaluator(up_problem)
    unmet = []
    for goal in sim.get_unsatisfied_goals(state):
        parts, stack = [], [goal]
        while stack:
            node = stack.pop()
            if node.is_and():
                stack.extend(reversed(node.args))
            else:
                parts.append(node)
        unmet.extend(p for p in parts if not evaluator.evaluate(p, state).bool_constant_value())
    return unmet


_OPS = {"is_and": "and", "is_or": "or", "is_not": "not", "is_implies": "imply",
        "is_equals": "=", "is_le": "<=", "is_lt": "<", "is_plus": "+", "is_minus": "-",
        "is_times": "*", "is_div": "/", "is_iff": "iff"}


def pddl_text(node, names) -> str:
    """A UP expression in the PDDL names of the IR (for messages)."""
    if node.is_fluent_exp():
        fluent = node.fluent().name
        found = names.find_pddl(("predicate", "function"), fluent)
        return step_text(found[1] if found else fluent, [pddl_text(a, names) for a in node.args])
    if node.is_object_exp():
        found = names.find_pddl(("object", "constant"), node.object().name)
        return found[1] if found else node.object().name
    if node.is_parameter_exp() or node.is_variable_exp():
        return "?" + (node.parameter().name if node.is_parameter_exp() else node.variable().name)
    if node.is_bool_constant():
        return "true" if node.bool_constant_value() else "false"
    if node.is_int_constant() or node.is_real_constant():
        return str(node.constant_value())
    for test, op in _OPS.items():
        if getattr(node, test)():
            return step_text(op, [pddl_text(a, names) for a in node.args])
    return str(node)
