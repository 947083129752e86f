"""Planning and plan validation through Unified Planning.

    domain + problem --to_up--> UP problem --OneshotPlanner(name)--> UP plan
                     --PlanValidator--> accepted plan --NameMap--> PlanSteps (PDDL names)

A plan is accepted only once UP's validator accepts it on the UP problem.
When there is no plan, the reasons say why: the planner's verdict and, from
relaxed reachability, the goal facts that can never hold.  Every outcome a
problem can cause is a ``PlanResult`` with reasons; only a planner name
that is not installed (a usage error) raises.

Plans as text are IPC plans: one ``(action arg ...)`` a line, then a
``; cost = N (unit cost)`` comment; ``plan_json`` is the same plan as a
deterministic document (no timings).
"""
from __future__ import annotations

import functools
import logging
import os
import re
import threading
import time
from dataclasses import dataclass, field
from typing import Optional, Sequence

from . import ir
from .errors import Owl2PddlError
from .pddl.context import NAME_RE
from .planners import check_planner, choose_planner, environment, installed_planners
from .reasons import Reason

__all__ = ["PlanResult", "PlanStep", "check_planner", "choose_planner", "format_ipc",
           "installed_planners", "plan_json", "read_ipc_plan", "solve", "validate"]

log = logging.getLogger(__name__)

#: UP's process-wide environment (one expression manager) is not safe to use
#: from two threads at once: planning and validation take turns, so callers
#: (eval --jobs N, the tree) may run everything else concurrently.
_UP_LOCK = threading.RLock()


def _one_at_a_time(fn):
    @functools.wraps(fn)
    def locked(*args, **kwargs):
        with _UP_LOCK:
            return fn(*args, **kwargs)
    return locked


@dataclass(frozen=True)
class PlanStep:
    """One action of a plan, named as the domain and problem name it in PDDL."""

    action: str
    args: tuple[str, ...] = ()


@dataclass(frozen=True)
class PlanResult:
    steps: Optional[tuple[PlanStep, ...]]  # None: no (valid) plan
    planner: str
    cost: Optional[float]  # the metric's value, else the number of steps
    reasons: tuple[Reason, ...]  # why there is no plan, or why it was refused
    seconds: float = field(default=0.0, compare=False)  # for reports only
    unit_cost: bool = True  # cost counts steps (no action-cost metric)

    @property
    def ok(self) -> bool:
        return self.steps is not None and not self.reasons


@_one_at_a_time
def solve(domain: ir.Domain, problem: ir.Problem, *, planner: Optional[str] = None,
          timeout: float = 60.0, kb_hint: Sequence[str] = ()) -> PlanResult:
    """Plan ``problem`` with ``planner`` (default: ``choose_planner(domain,
    kb_hint)``), for at most ``timeout`` seconds, and validate the plan."""
    from .up_bridge import to_up_with_names

    start = time.perf_counter()
    name = check_planner(planner) if planner is not None else choose_planner(domain, kb_hint)
    env = environment()

    def result(steps=None, cost=None, reasons=(), unit=True) -> PlanResult:
        return PlanResult(steps, name, cost, tuple(reasons), time.perf_counter() - start, unit)

    try:
        up_problem, names = to_up_with_names(domain, problem, environment=env)
    except Owl2PddlError as exc:
        return result(reasons=[Reason("plan", "unsupported-problem",
                                      f"The problem cannot be planned: {exc.message}.",
                                      where=exc.where or "")])
    engine = env.factory.engine(name)
    if not engine.supports(up_problem.kind):
        return result(reasons=[_unsupported(name, up_problem.kind)])
    outcome = _run_planner(name, up_problem, timeout)
    if isinstance(outcome, Reason):
        why = _unreachable(domain, problem)
        if not why and outcome.details.get("proven"):
            left = timeout - (time.perf_counter() - start)
            why = _conflicts(domain, problem, name, left)
        return result(reasons=[outcome, *why])
    steps = _steps_of(outcome, names)
    verdict = _validator_verdict(up_problem, outcome)
    if verdict.status.name != "VALID":
        reasons = validate(domain, problem, steps) or (Reason(
            "validate", "invalid-plan",
            f"UP's validator refused the plan of {name} ({verdict.status.name.lower()}).",
            details={"planner": name}),)
        return result(reasons=reasons)
    cost, unit = _cost(verdict, steps)
    return result(steps, cost, (), unit)


def _run_planner(name: str, up_problem, timeout: float):
    """The planner's plan, or the reason it gave none."""
    from unified_planning.engines import PlanGenerationResultStatus as Status
    from unified_planning.exceptions import UPException

    log.debug("planning with %s (timeout %.1f s)", name, timeout)
    try:
        with environment().factory.OneshotPlanner(name=name) as engine:
            _private_translation(engine)
            answer = engine.solve(up_problem, timeout=timeout)
    except (UPException, OSError) as exc:  # OSError: the planner's program would not run
        return Reason("plan", "planner-error", f"The planner {name} failed: {exc}.",
                      details={"planner": name})
    status = answer.status
    if status in (Status.SOLVED_SATISFICING, Status.SOLVED_OPTIMALLY) and answer.plan is not None:
        return answer.plan
    if status == Status.TIMEOUT:
        return Reason("plan", "planner-timeout",
                      f"The planner {name} found no plan within {timeout:g} s; the problem may "
                      "be unsolvable or too large: check that the goal asks only for what the "
                      "instruction says and that :init matches the scene.",
                      details={"planner": name, "timeout": timeout})
    if status in (Status.UNSOLVABLE_PROVEN, Status.UNSOLVABLE_INCOMPLETELY):
        proven = status == Status.UNSOLVABLE_PROVEN
        return Reason("plan", "no-plan",
                      f"The planner {name} {'proved that no plan exists' if proven else 'found no plan'}"
                      ": no sequence of actions reaches the goal from :init; check that the goal "
                      "facts can hold together (one object cannot be in two places) and that "
                      ":init describes the scene.",
                      details={"planner": name, "proven": proven})
    messages = "; ".join(m.message for m in answer.log_messages or ())[:300]
    return Reason("plan", "planner-error",
                  f"The planner {name} stopped with {status.name.lower()}"
                  f"{': ' + messages if messages else ''}.",
                  details={"planner": name, "status": status.name})


def _private_translation(engine) -> None:
    """Make a Fast Downward engine keep its translated task beside its plan.

    Fast Downward's driver writes the translated task to ``output.sas`` in
    the *working directory* and reads it back for the search; UP starts it
    there, giving only the PDDL and plan files a private temporary folder.
    Two runs at once in one folder (two processes planning side by side)
    then search each other's task, and the plan comes back naming objects
    of the other problem (UP: "The name spoon1 does not correspond to any
    item") or no plan at all.  The driver's ``--sas-file`` puts the task in
    the run's own folder, removed with it.  Engines other than Fast
    Downward's have no such command and are left alone."""
    base = getattr(engine, "_base_cmd", None)
    if base is None or not type(engine).__module__.startswith("up_fast_downward"):
        return

    def command(plan_filename: str) -> list[str]:
        cmd = list(base(plan_filename))
        sas = os.path.join(os.path.dirname(os.path.abspath(plan_filename)), "output.sas")
        return [*cmd[:2], "--sas-file", sas, *cmd[2:]]  # after the interpreter and the driver

    engine._base_cmd = command


def _unreachable(domain: ir.Domain, problem: ir.Problem) -> tuple[Reason, ...]:
    from .reachability import unreachable_goals

    return unreachable_goals(domain, problem)


def _conflicts(domain: ir.Domain, problem: ir.Problem, name: str,
               seconds: float) -> tuple[Reason, ...]:
    """Goal facts that block the problem, asking the planner about parts of
    the goal within ``seconds`` in all (see ``goal_conflicts``)."""
    from .goal_conflicts import MAX_CALLS, find_conflicts
    from .up_bridge import to_up

    if seconds < 1.0:
        return ()
    per_call = max(1.0, min(5.0, seconds / MAX_CALLS))

    def solvable(part: ir.Problem) -> Optional[bool]:
        outcome = _run_planner(name, to_up(domain, part, environment=environment()), per_call)
        if not isinstance(outcome, Reason):
            return True
        return False if outcome.details.get("proven") else None

    return find_conflicts(problem, solvable)


def _unsupported(name: str, kind) -> Reason:
    factory = environment().factory
    fitting = [n for n in installed_planners() if factory.engine(n).supports(kind)]
    return Reason("plan", "planner-unsupported",
                  f"The planner {name} cannot solve problems with these features "
                  f"({', '.join(sorted(kind.features))}); use one of: "
                  f"{', '.join(fitting) or 'none installed'}.",
                  details={"planner": name, "features": sorted(kind.features), "fitting": fitting})


def _steps_of(up_plan, names) -> tuple[PlanStep, ...]:
    """The UP plan in the PDDL names of the IR."""
    steps = []
    for ai in up_plan.actions:
        action = names.pddl_name("action", ai.action.name) or ai.action.name
        args = []
        for p in ai.actual_parameters:
            obj = p.object().name
            found = names.find_pddl(("object", "constant"), obj)
            args.append(found[1] if found else obj)
        steps.append(PlanStep(action, tuple(args)))
    return tuple(steps)


def _validator_verdict(up_problem, up_plan):
    with environment().factory.PlanValidator(problem_kind=up_problem.kind,
                                             plan_kind=up_plan.kind) as validator:
        return validator.validate(up_problem, up_plan)


def _cost(verdict, steps: tuple[PlanStep, ...]) -> tuple[float, bool]:
    """The metric's value where the problem has one, else the plan length."""
    from unified_planning.model.metrics import MinimizeActionCosts

    for metric, value in (verdict.metric_evaluations or {}).items():
        if isinstance(metric, MinimizeActionCosts):
            return float(value), False
    return float(len(steps)), True


@_one_at_a_time
def validate(domain: ir.Domain, problem: ir.Problem,
             steps: Sequence[PlanStep]) -> tuple[Reason, ...]:
    """Why ``steps`` is not a plan for ``problem`` (empty when UP's validator
    accepts it): a step naming an unknown action or object, the first step
    that cannot be applied with its unmet conditions, or the goals left
    unmet at the end."""
    from .up_bridge import to_up_with_names
    from .plan_check import explain_failure, to_up_plan

    env = environment()
    try:
        up_problem, names = to_up_with_names(domain, problem, environment=env)
    except Owl2PddlError as exc:
        return (Reason("validate", "unsupported-problem",
                       f"The problem cannot be given to UP's validator: {exc.message}."),)
    up_plan, reasons = to_up_plan(up_problem, names, steps)
    if reasons:
        return reasons
    if _validator_verdict(up_problem, up_plan).status.name == "VALID":
        return ()
    return explain_failure(up_problem, names, up_plan, steps)


# ---------------------------------------------------------------------------
# Plans as text and as JSON


def format_ipc(steps: Sequence[PlanStep], cost: Optional[float], unit_cost: bool = True) -> str:
    """The IPC plan format; ``cost`` ``None`` counts the steps."""
    lines = ["(" + " ".join((s.action, *s.args)) + ")" for s in steps]
    value = float(len(steps)) if cost is None else float(cost)
    shown = str(int(value)) if value.is_integer() else repr(value)
    lines.append(f"; cost = {shown} ({'unit' if unit_cost else 'general'} cost)")
    return "\n".join(lines) + "\n"


def plan_json(result: PlanResult) -> dict:
    """``result`` as a JSON document: the same result gives the same
    document (the time taken is left out)."""
    steps = None if result.steps is None else [
        {"action": s.action, "args": list(s.args)} for s in result.steps]
    return {"ok": result.ok, "planner": result.planner,
            "steps": steps, "length": None if steps is None else len(steps),
            "cost": result.cost, "cost_kind": "unit" if result.unit_cost else "general",
            "reasons": [r.to_dict() for r in result.reasons]}


_TIME = re.compile(r"\s*\d+(\.\d+)?\s*:\s*")
_DURATION = re.compile(r"\s*\[\s*\d+(\.\d+)?\s*\]\s*\Z")


def read_ipc_plan(text: str, filename: str) -> tuple[PlanStep, ...]:
    """Parse an IPC plan: ``(action arg ...)`` a line, ``;`` comments and
    blank lines skipped; a leading ``T:`` and a trailing ``[D]`` (temporal
    plans) are accepted and dropped.  A malformed line is an error naming
    ``filename:line:col``."""
    steps = []
    for number, raw in enumerate(text.splitlines(), 1):
        line = raw.split(";", 1)[0]
        if not line.strip():
            continue
        body = _TIME.sub("", line, count=1) if _TIME.match(line) else line
        body = _DURATION.sub("", body).strip()
        col = raw.find(body[:1]) + 1 if body else 1
        if not (body.startswith("(") and body.endswith(")")):
            raise Owl2PddlError(f"expected a step such as (stack a b), found {body[:40]!r}",
                                f"{filename}:{number}:{col}")
        words = body[1:-1].split()
        bad = [w for w in words if not NAME_RE.match(w)]
        if not words or bad:
            raise Owl2PddlError(f"expected (ACTION OBJECT ...) of PDDL names, found "
                                f"{body[:40]!r}", f"{filename}:{number}:{col}")
        steps.append(PlanStep(words[0], tuple(words[1:])))
    return tuple(steps)
