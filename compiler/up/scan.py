"""Questions ``to_up`` asks of the IR before lowering it: walks over whole
formulas and effects, iterative (no recursion limit), by dataclass fields.
"""
from __future__ import annotations

from typing import Iterator, Optional

from owl2pddl import ir


def object_needed(domain: ir.Domain, problem: Optional[ir.Problem]) -> bool:
    """Whether UP needs a type ``object``: something is untyped or typed
    ``object``.  UP's reader looks only at predicates, functions, constants
    and action parameters (and fails when an object or variable needs it)."""
    if any(f.type == ir.OBJECT for f in domain.functions):
        return True
    typed = [tn for decl in (*domain.predicates, *domain.functions) for tn in decl.params]
    typed += list(domain.constants)
    typed += [tn for action in domain.actions for tn in action.parameters]
    if problem is not None:
        typed += list(problem.objects)
    if any(tn.type in (None, ir.OBJECT) for tn in typed):
        return True
    return any(tn.type in (None, ir.OBJECT) for tn in quantified_names(domain, problem))


def quantified_names(domain: ir.Domain, problem: Optional[ir.Problem]) -> Iterator[ir.TypedName]:
    """Every variable bound by a quantifier or forall effect, anywhere."""
    roots: list = []
    for action in domain.actions:
        roots += [getattr(action, f, None) for f in ("precondition", "condition", "effect")]
    for holder in (domain, problem):
        if holder is not None:
            roots.append(holder.constraints)
    if problem is not None:
        roots.append(problem.goal)
    work = [r for r in roots if r is not None]
    while work:
        node = work.pop()
        if isinstance(node, (ir.Exists, ir.Forall, ir.ForallEffect)):
            yield from node.variables
        work.extend(sub_nodes(node))


def sub_nodes(node) -> list:
    """The formula and effect children of a node (not its terms)."""
    out = []
    for value in vars(node).values():
        items = value if isinstance(value, tuple) else (value,)
        out += [v for v in items if isinstance(v, ir.NODE_CLASSES)
                and not isinstance(v, (ir.TypedName, ir.Var, ir.Const, ir.NumberLit))]
    return out


def mentions(node, function_name: Optional[str]) -> bool:
    """Whether ``node`` refers to the function ``function_name``."""
    work = [node]
    while work:
        current = work.pop()
        if isinstance(current, ir.FuncTerm) and current.name == function_name:
            return True
        work.extend(sub_nodes(current))
    return False
