"""Which motion a plan step asks of the arm, read from the action's effects.

No table of action names: a step is grounded (its parameters replaced by
its arguments) and its effects are read through the domain's geometric
grounding (``o2p:groundedBy``, see :mod:`owl2pddl.kb.grounding`)::

    adds holds(agent, x)                                  -> pick x
    adds resting-on(x, y) | on-surface(x, p) | inside(x, c) | on-table(x)
        and x is held before (a holds(_, x) precondition
        or a deleted holds(_, x))                         -> place x there
        and x is not held before                          -> move x there
                                                             (a pick, then a place)
    none of these                                         -> no motion

so a new domain of the same kind (a gripper that lifts things and puts them
on, into or onto something) works as soon as its predicates are annotated.

What this cannot express, and refuses with an ``unsupported-action`` reason
rather than guessing: an action that puts two different objects somewhere
at once, or that places one object in two places; effects under ``when`` or
``forall`` (their truth depends on the state, not on the step); a place
into a relation other than the four above.  Actions whose effects touch no
geometric relation (bookkeeping, a static fact) need no motion; their
effects are checked only where a relation can observe them.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Optional, Sequence, Union

from .. import ir
from ..reasons import Reason

#: Relations whose add effect says where an object ends up.
PLACING = ("resting-on", "on-surface", "inside", "on-table")


@dataclass(frozen=True)
class GroundAtom:
    """A predicate applied to object names (lower-case, as facts are kept)."""

    predicate: str
    args: tuple[str, ...]


@dataclass(frozen=True)
class GroundAction:
    """One plan step with its parameters substituted: the positive
    precondition atoms, the add and the delete effects."""

    name: str
    args: tuple[str, ...]
    pre: tuple[GroundAtom, ...]
    adds: tuple[GroundAtom, ...]
    dels: tuple[GroundAtom, ...]


@dataclass(frozen=True)
class Primitive:
    """``kind`` is ``pick``, ``place``, ``move`` (pick then place) or
    ``none``.  ``obj`` is the object moved; ``relation`` and ``target`` say
    where it goes (``target`` is ``None`` for ``on-table`` and ``pick``)."""

    kind: str
    obj: str = ""
    relation: str = ""
    target: Optional[str] = None


def ground_action(domain: ir.Domain, name: str, args: Sequence[str]) -> Union[GroundAction, Reason]:
    """The step ``(name args...)`` of ``domain`` with its parameters bound,
    or a reason when the action is unknown, the arity wrong or its effect
    beyond plain add/delete lists."""
    action = next((a for a in domain.actions if a.name.lower() == name.lower()), None)
    where = f"({name} {' '.join(args)})"
    if action is None or not isinstance(action, ir.Action):
        return Reason("execute", "unknown-action", f"domain '{domain.name}' has no action '{name}'",
                      where)
    if len(action.parameters) != len(args):
        return Reason("execute", "wrong-arity",
                      f"'{action.name}' takes {len(action.parameters)} argument(s), the step gives "
                      f"{len(args)}", where)
    binding = {p.name.lower(): a.lower() for p, a in zip(action.parameters, args)}
    try:
        pre = tuple(_bind(a, binding) for a in _positive_atoms(action.precondition))
        adds, dels = _effect_lists(action.effect)
    except _Unsupported as exc:
        return Reason("execute", "unsupported-action", f"'{action.name}': {exc}", where)
    return GroundAction(action.name, tuple(a.lower() for a in args), pre,
                        tuple(_bind(a, binding) for a in adds), tuple(_bind(a, binding) for a in dels))


def primitive_for(step: GroundAction, grounding: Mapping[str, object]) -> Union[Primitive, Reason]:
    """The motion ``step`` asks for, through ``grounding`` (``{predicate:
    Grounding}`` with ``.relation`` and ``.relation_args``)."""
    where = f"({step.name} {' '.join(step.args)})"

    def relations(atoms):
        out = []
        for atom in atoms:
            g = _lookup(grounding, atom.predicate)
            if g is not None:
                out.append((g.relation, tuple(g.relation_args(atom.args))))
        return out

    adds = relations(step.adds)
    placing = [(rel, args) for rel, args in adds if rel in PLACING]
    picked = {args[1] for rel, args in adds if rel == "holds"}
    held_before = {args[1] for rel, args in relations(step.pre) + relations(step.dels)
                   if rel == "holds"}
    if len({args[0] for _, args in placing}) > 1 or len(placing) > 1:
        return Reason("execute", "unsupported-action",
                      f"'{step.name}' puts {len(placing)} objects or places at once; a single arm "
                      "moves one object to one place", where,
                      {"placing": [[rel, *args] for rel, args in placing]})
    if placing:
        relation, args = placing[0]
        obj, target = args[0], (args[1] if len(args) > 1 else None)
        return Primitive("place" if obj in held_before else "move", obj, relation, target)
    if len(picked) > 1:
        return Reason("execute", "unsupported-action",
                      f"'{step.name}' picks up {len(picked)} objects at once", where)
    if picked:
        return Primitive("pick", picked.pop(), "holds")
    return Primitive("none")


class _Unsupported(Exception):
    pass


def _lookup(grounding: Mapping[str, object], predicate: str):
    for name, g in grounding.items():
        if name.lower() == predicate:
            return g
    return None


def _positive_atoms(formula: Optional[ir.Formula]) -> list[ir.Atom]:
    """The atoms a precondition asserts outright (top-level conjunction);
    anything else in it does not decide the motion and is skipped."""
    return [node for node in ir.conjuncts(formula) if isinstance(node, ir.Atom)]


def _effect_lists(effect: Optional[ir.Effect]) -> tuple[list[ir.Atom], list[ir.Atom]]:
    adds, dels, stack = [], [], [effect] if effect is not None else []
    while stack:
        node = stack.pop()
        if isinstance(node, ir.AndEffect):
            stack.extend(reversed(node.args))
        elif isinstance(node, ir.AddEffect):
            adds.append(node.atom)
        elif isinstance(node, ir.DelEffect):
            dels.append(node.atom)
        elif isinstance(node, ir.NumericEffect):
            continue  # a cost or a counter: nothing the arm does
        else:
            raise _Unsupported(f"a {type(node).__name__} effect depends on the state; only plain "
                               "add and delete effects are executed")
    return adds, dels


def _bind(atom: ir.Atom, binding: Mapping[str, str]) -> GroundAtom:
    args = []
    for term in atom.args:
        if isinstance(term, ir.Var):
            args.append(binding[term.name.lower()])
        else:
            args.append(term.name.lower())
    return GroundAtom(atom.predicate.lower(), tuple(args))
