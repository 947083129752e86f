"""Does a goal hold in a set of facts?  (The closed-world check that ends
an execution.)

    facts: frozenset[GroundAtom]   every true atom, names lower-case
    goal:  ir.Formula              atoms, and, or, not, imply, =, and
                                   exists / forall over typed objects

A fact not in the set is false.  The walk is iterative, so a deeply nested
goal cannot hit the recursion limit; an unknown node kind (a numeric
comparison, a preference, a trajectory constraint) is an ``Owl2PddlError``
that names it, never a silent ``True``.
"""
from __future__ import annotations

from typing import Iterable, Mapping

from .. import ir
from ..errors import Owl2PddlError
from .primitives import GroundAtom


def goal_holds(goal: ir.Formula | None, facts: Iterable[GroundAtom],
               objects: Mapping[str, tuple[str, ...]] | None = None) -> bool:
    """``goal`` under ``facts``.  ``objects`` maps each object name to the
    types it belongs to (its own and every ancestor); it is needed only for
    quantifiers."""
    if goal is None:
        return True
    facts = frozenset(facts)
    objects = {k.lower(): tuple(t.lower() for t in v) for k, v in (objects or {}).items()}
    return _evaluate(goal, facts, objects, {})


def failed_conjuncts(goal: ir.Formula | None, facts: Iterable[GroundAtom],
                     objects: Mapping[str, tuple[str, ...]] | None = None) -> tuple[ir.Formula, ...]:
    """The top-level conjuncts of ``goal`` that do not hold (for a report)."""
    return tuple(p for p in ir.conjuncts(goal) if not goal_holds(p, facts, objects))


def _evaluate(root: ir.Formula, facts, objects, binding0) -> bool:
    # Post-order walk: a frame is (node, binding, children results so far).
    stack: list[tuple] = [(root, binding0, None)]
    results: list[bool] = []
    while stack:
        node, binding, pending = stack.pop()
        if isinstance(node, ir.Atom):
            results.append(GroundAtom(node.predicate.lower(), _args(node.args, binding)) in facts)
        elif isinstance(node, ir.Equals):
            left, right = _args((node.left, node.right), binding)
            results.append(left == right)
        elif isinstance(node, (ir.And, ir.Or, ir.Not, ir.Imply, ir.Exists, ir.Forall)):
            children = _children(node, binding, objects)
            if pending is None:
                stack.append((node, binding, len(children)))
                stack.extend((child, b, None) for child, b in reversed(children))
            else:
                values = results[len(results) - pending:] if pending else []
                del results[len(results) - pending:]
                results.append(_combine(node, values))
        else:
            raise Owl2PddlError(f"the goal check cannot evaluate a {type(node).__name__}; it "
                                "handles atoms, and, or, not, imply, =, exists and forall")
    return results[-1]


def _children(node, binding, objects) -> list[tuple]:
    if isinstance(node, (ir.And, ir.Or)):
        return [(a, binding) for a in node.args]
    if isinstance(node, ir.Not):
        return [(node.arg, binding)]
    if isinstance(node, ir.Imply):
        return [(node.left, binding), (node.right, binding)]
    out = []
    for values in _assignments(node.variables, objects):
        out.append((node.body, {**binding, **values}))
    return out


def _combine(node, values: list[bool]) -> bool:
    if isinstance(node, (ir.And, ir.Forall)):
        return all(values)
    if isinstance(node, (ir.Or, ir.Exists)):
        return any(values)
    if isinstance(node, ir.Not):
        return not values[0]
    return (not values[0]) or values[1]  # Imply


def _assignments(variables: tuple[ir.TypedName, ...], objects) -> list[dict]:
    out: list[dict] = [{}]
    for var in variables:
        wanted = _type_names(var.type)
        domain = sorted(o for o, types in objects.items() if wanted is None or wanted & set(types))
        out = [{**a, var.name.lower(): o} for a in out for o in domain]
    return out


def _type_names(type_ref: ir.TypeRef):
    if type_ref is None:
        return None
    if isinstance(type_ref, ir.Either):
        return {t.lower() for t in type_ref.types}
    return {type_ref.lower()} if type_ref.lower() != ir.OBJECT else None


def _args(terms, binding) -> tuple[str, ...]:
    out = []
    for term in terms:
        name = term.name.lower()
        out.append(binding.get(name, name) if isinstance(term, ir.Var) else name)
    return tuple(out)
