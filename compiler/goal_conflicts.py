"""Which goal facts block a problem the planner proved unsolvable.

    problem + solvable(problem') --plan each goal conjunct alone, then pairs--> Reasons

Relaxed reachability names a goal fact no actions can ever make true; it
cannot see goals that are reachable one by one but not together (one
object asked to be in two places, a gripper asked to hold something that
must also lie in a box).  When the planner proved there is no plan and the
relaxation found nothing, this asks the planner again about each goal
conjunct alone and then about pairs (those sharing an object first), on
problems that differ only in their goal, within a bounded number of calls.
``solvable`` answers True, False (proved unsolvable) or None (no verdict).
"""
from __future__ import annotations

from dataclasses import replace
from itertools import combinations
from typing import Callable, Optional

from . import ir
from .pddl.layout import render
from .pddl.writer import to_sexp
from .reasons import Reason

#: Most planner calls spent on one explanation.
MAX_CALLS = 12

Solvable = Callable[[ir.Problem], Optional[bool]]


def find_conflicts(problem: ir.Problem, solvable: Solvable, *,
                   max_calls: int = MAX_CALLS) -> tuple[Reason, ...]:
    """Goal conjuncts that are unsolvable alone (``unreachable-goal``), else
    pairs that are unsolvable together (``conflicting-goals``); empty when
    no call within ``max_calls`` shows one."""
    parts = ir.conjuncts(problem.goal)
    if len(parts) < 2:
        return ()
    calls = 0
    alone = []
    for part in parts:
        if calls >= max_calls:
            return tuple(alone)
        calls += 1
        if solvable(replace(problem, goal=part)) is False:
            alone.append(_alone(part))
    if alone:
        return tuple(alone)
    pairs = sorted(combinations(range(len(parts)), 2),
                   key=lambda ij: (not _share(parts[ij[0]], parts[ij[1]]), ij))
    found = []
    for i, j in pairs:
        if calls >= max_calls:
            break
        calls += 1
        if solvable(replace(problem, goal=ir.And((parts[i], parts[j])))) is False:
            found.append(_together(parts[i], parts[j]))
    return tuple(found)


def _constants(f: ir.Formula) -> set[str]:
    names, stack = set(), [f]
    while stack:
        node = stack.pop()
        if isinstance(node, ir.Const):
            names.add(node.name)
        elif isinstance(node, tuple):
            stack.extend(node)
        elif hasattr(node, "__dataclass_fields__"):
            stack.extend(getattr(node, k) for k in node.__dataclass_fields__)
    return names


def _share(a: ir.Formula, b: ir.Formula) -> bool:
    return bool(_constants(a) & _constants(b))


def _text(f: ir.Formula) -> str:
    return " ".join(render(to_sexp(f)).split())


def _alone(part: ir.Formula) -> Reason:
    text = _text(part)
    return Reason("plan", "unreachable-goal",
                  f"The goal {text} cannot be reached from :init even on its own (the planner "
                  "proved it); check that :init describes the scene and that the goal asks for "
                  "what the instruction says.",
                  details={"fact": text, "by": "planner"})


def _together(a: ir.Formula, b: ir.Formula) -> Reason:
    ta, tb = _text(a), _text(b)
    return Reason("plan", "conflicting-goals",
                  f"The goals {ta} and {tb} cannot hold at the same time, though each can be "
                  "reached alone; keep only what the instruction asks for (an object cannot be "
                  "in two places at once).",
                  details={"facts": [ta, tb]})
