"""Which PDDL features a domain or problem uses, derived from its content.

Declared ``:requirements`` are unreliable in real files (the IPC corpus uses
negative preconditions or ``or`` under ``:adl``, or without declaring them),
so stages that accept a subset of PDDL ask this module what a value really
uses, and name the feature when they refuse it.

    used_features(domain, problems) -> frozenset of requirement flags
"""
from __future__ import annotations

import dataclasses
from typing import Iterable, Iterator, Optional

from . import ir

#: Canonical order of requirement flags, as the PDDL 3.1 BNF lists them.
ORDER = (
    ":strips", ":typing", ":negative-preconditions", ":disjunctive-preconditions",
    ":equality", ":existential-preconditions", ":universal-preconditions",
    ":conditional-effects", ":numeric-fluents", ":object-fluents", ":durative-actions",
    ":duration-inequalities", ":derived-predicates", ":timed-initial-literals",
    ":preferences", ":constraints", ":action-costs",
)

#: What each shorthand flag stands for.
EXPANSIONS = {
    ":adl": (":strips", ":typing", ":negative-preconditions", ":disjunctive-preconditions",
             ":equality", ":existential-preconditions", ":universal-preconditions",
             ":conditional-effects"),
    ":quantified-preconditions": (":existential-preconditions", ":universal-preconditions"),
    ":fluents": (":numeric-fluents", ":object-fluents"),
}


def expand(flags: Iterable[str]) -> frozenset[str]:
    """Declared flags with shorthands (``:adl``, ``:fluents``) expanded."""
    out: set[str] = set()
    for flag in flags:
        flag = flag.lower()
        out.add(flag)
        out.update(EXPANSIONS.get(flag, ()))
    return frozenset(out)


def used_features(domain: ir.Domain, problems: Iterable[ir.Problem] = ()) -> frozenset[str]:
    """Requirement flags (never shorthands) that the content needs;
    ``:strips`` is always among them."""
    found = {":strips"}
    if domain.types or _any_typed(domain):
        found.add(":typing")
    for node, context in _walk_domain(domain, problems):
        flag = _flag(node, context)
        if flag:
            found.add(flag)
    return frozenset(found)


def ordered(flags: Iterable[str]) -> tuple[str, ...]:
    flags = set(flags)
    return tuple(f for f in ORDER if f in flags)


def _any_typed(domain: ir.Domain) -> bool:
    names = [*domain.constants, *(p for d in domain.predicates for p in d.params)]
    return any(n.type is not None for n in names)


def _flag(node, context: str) -> Optional[str]:
    if isinstance(node, ir.Not) and context == "condition":
        return ":negative-preconditions"
    if isinstance(node, (ir.Or, ir.Imply)):
        return ":disjunctive-preconditions"
    if isinstance(node, ir.Equals):
        return ":equality"
    if isinstance(node, ir.Exists):
        return ":existential-preconditions"
    if isinstance(node, ir.Forall):
        return ":universal-preconditions"
    if isinstance(node, (ir.When, ir.ForallEffect)):
        return ":conditional-effects"
    if isinstance(node, ir.Comparison) and context == "duration":
        return ":duration-inequalities" if node.op != "=" else None
    if isinstance(node, ir.FuncTerm) and context == "init":
        return None
    if isinstance(node, (ir.Comparison, ir.Arith, ir.FuncTerm, ir.NumericEffect)):
        return ":action-costs" if context == "cost" else ":numeric-fluents"
    if isinstance(node, (ir.DurativeAction, ir.DurationVar)):
        return ":durative-actions"
    if isinstance(node, ir.DerivedPredicate):
        return ":derived-predicates"
    if isinstance(node, ir.TimedInit):
        return ":timed-initial-literals"
    if isinstance(node, (ir.Preference, ir.IsViolated)):
        return ":preferences"
    if isinstance(node, ir.Modal):
        return ":constraints"
    if isinstance(node, ir.Either):
        return ":typing"
    return None


def _walk_domain(domain: ir.Domain, problems: Iterable[ir.Problem]) -> Iterator[tuple[object, str]]:
    """Every node with the kind of place it stands in: a condition, an
    effect on ``total-cost`` (action costs) or anything else."""
    cost_functions = {f.name.lower() for f in domain.functions if f.name.lower() == "total-cost"}
    roots: list[tuple[object, str]] = [(s, "other") for s in domain.structures]
    roots += [(domain.constraints, "condition")] if domain.constraints is not None else []
    for p in problems:
        # Values of fluents in :init and the metric say nothing by themselves:
        # the actions' use of a fluent decides numeric fluents vs action costs.
        roots += [(e, "init") for e in p.init]
        roots += [(x, "condition") for x in (p.goal, p.constraints) if x is not None]
        roots += [(p.metric, "init")] if p.metric is not None else []
    stack = list(reversed(roots))
    while stack:
        node, context = stack.pop()
        if isinstance(node, ir.NumericEffect) and node.fluent.name.lower() in cost_functions:
            context = "cost"
        yield node, context
        for child, child_context in _children(node, context):
            stack.append((child, child_context))


#: Fields that hold a condition wherever they stand (a ``When``'s condition too).
_CONDITION_FIELDS = {"precondition", "condition", "body", "goal"}


def _children(node, context: str) -> Iterator[tuple[object, str]]:
    if not dataclasses.is_dataclass(node):
        return
    for f in dataclasses.fields(node):
        value = getattr(node, f.name)
        child_context = "condition" if f.name in _CONDITION_FIELDS else context
        if f.name == "duration" or (context == "duration" and not isinstance(node, ir.Timed)):
            child_context = "duration"
        if isinstance(node, (ir.Action, ir.DurativeAction)) and f.name == "effect":
            child_context = "effect"
        values = value if isinstance(value, tuple) else (value,)
        for v in values:
            if dataclasses.is_dataclass(v):
                yield v, child_context
