"""The ground-truth problem of a scene, checked against the KB's domain.

    KB (bundled) --compile_kb--> domain text --parse_domain--> ir.Domain   (once per domain)
    objects + facts + goal --ir.Problem--> write_problem --parse_problem--> checked text

The text is written by the canonical writer and read back by the PDDL front
end against the domain compiled from the bundled KB, so a fact that names
an undeclared predicate or object, or has the wrong arity, fails here and
not in a planner; :func:`check_types` adds what the front end leaves to
planners: every argument's type must fit the predicate's parameter.
"""
from __future__ import annotations

import re
from functools import lru_cache
from typing import Iterable

from .. import ir


@lru_cache(maxsize=None)
def kb_domain(domain_id: str) -> ir.Domain:
    """The domain ``domain_id`` of the bundled KB, compiled and parsed."""
    from ..driver import Options, compile_kb
    from ..kb.bundle import bundled_kb_path
    from ..pddl.parser import parse_domain

    compiled = compile_kb(str(bundled_kb_path()), domain_id, options=Options(check=False))
    return parse_domain(compiled.domain_text, f"{domain_id}/domain.pddl")


def supertypes(domain: ir.Domain) -> dict[str, tuple[str, ...]]:
    """Type -> itself and every type above it (``object`` last)."""
    parent = {t.name: t.parent for t in domain.types}
    out = {}
    for name in [*parent, ir.OBJECT]:
        chain, seen, node = [], set(), name
        while isinstance(node, str) and node not in seen:
            chain.append(node)
            seen.add(node)
            node = parent.get(node) or (ir.OBJECT if node != ir.OBJECT else None)
        out[name] = tuple(chain)
    return out


def subtypes(domain: ir.Domain, name: str) -> frozenset[str]:
    """``name`` and every type below it."""
    ups = supertypes(domain)
    return frozenset(t for t, chain in ups.items() if name in chain)


def natural_key(name: str):
    """Sort ``b2`` before ``b10``."""
    return [int(part) if part.isdigit() else part for part in re.split(r"(\d+)", name)]


def build_problem(name: str, domain: ir.Domain, objects: Iterable[tuple[str, str]],
                  init: Iterable[ir.Atom], goal: Iterable[ir.Atom]) -> ir.Problem:
    """A problem with objects grouped by type in the domain's declaration
    order (then by name) and facts sorted: the order carries no meaning."""
    order = {t.name: i for i, t in enumerate(domain.types)}
    objs = sorted(set(objects), key=lambda o: (order.get(o[1], len(order)), natural_key(o[0])))
    facts = sorted(set(init), key=_atom_key)
    goals = sorted(set(goal), key=_atom_key)
    return ir.Problem(name, domain.name, (), tuple(ir.TypedName(n, t) for n, t in objs),
                      tuple(facts), ir.And(tuple(goals)))


def _atom_key(atom: ir.Atom):
    return (atom.predicate, [natural_key(a.name) for a in atom.args])


def problem_text(problem: ir.Problem, domain: ir.Domain) -> str:
    """Canonical PDDL for ``problem``, after reading it back against
    ``domain`` and checking every fact's types."""
    from ..pddl.parser import parse_problem
    from ..pddl.writer import write_problem

    text = write_problem(problem)
    parsed = parse_problem(text, f"{problem.name}/problem.pddl", domain)
    check_types(parsed, domain)
    return text


def check_types(problem: ir.Problem, domain: ir.Domain) -> None:
    """Every argument of every init and goal atom has a type at or below
    the predicate's parameter type.  A failure is a bug in the generator,
    so it raises ``ValueError``."""
    ups = supertypes(domain)
    types = {o.name: o.type for o in problem.objects}
    params = {p.name: p.params for p in domain.predicates}
    goal = problem.goal.args if isinstance(problem.goal, ir.And) else (problem.goal,)
    for atom in [*problem.init, *goal]:
        for arg, param in zip(atom.args, params[atom.predicate]):
            if param.type is not None and param.type not in ups.get(types[arg.name], ()):
                raise ValueError(f"{problem.name}: ({atom.predicate} ...) takes a {param.type} "
                                 f"for {param.name}, but {arg.name} is a {types[arg.name]}")


def atom(predicate: str, *names: str) -> ir.Atom:
    return ir.Atom(predicate, tuple(ir.Const(n) for n in names))
