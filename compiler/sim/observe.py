"""The simulated state as the domain's facts.

    World (poses, AABBs) + what the arm holds --scene_objects--> SceneObjects
    SceneObjects --perceive.relations.relation_facts--> {(relation, names)}
    relations + o2p:groundedBy --perceive.relations.predicate_facts--> atoms

This is the same geometry -> relations -> predicates reading the offline
perception stage uses (:mod:`owl2pddl.perceive.relations`), fed with the
simulator's exact boxes instead of detections, so "what the executor saw
after an action" and "what perception would write into a problem" use one
definition of resting-on, inside, top-clear, held and the rest.

A table area (a ``region`` body, with no pybullet body) is a flat box at
the table top over its bounds.  Fixtures (mass 0) are not movable, which
is what makes a peg larger than every disk.
"""
from __future__ import annotations

from typing import Iterable, Mapping, Optional

from .. import ir
from .primitives import GroundAtom


def scene_objects(world, held: Optional[str] = None) -> tuple:
    """One :class:`~owl2pddl.perceive.relations.SceneObject` per body of
    ``world.spec`` (fixtures first), the ``held`` one marked held."""
    from ..perceive.relations import SceneObject

    out = []
    for body in world.spec.bodies():
        if body.shape == "region":
            xmin, xmax, ymin, ymax = body.bounds
            lo, hi = (xmin, ymin, 0.0), (xmax, ymax, 0.0)
        else:
            pose = world.pose(body.name)
            lo, hi = pose.lo, pose.hi
        name = body.name.lower()
        out.append(SceneObject(name, body.cls.lower(), body.colour, tuple(lo), tuple(hi),
                               movable=body.mass > 0, held=held is not None and name == held.lower()))
    return tuple(out)


def observed_facts(world, domain: ir.Domain, grounding: Mapping[str, object],
                   types: Mapping[str, str], agents: Iterable[str],
                   held: Optional[str] = None) -> frozenset[GroundAtom]:
    """Every atom of a grounded predicate of ``domain`` that holds in
    ``world`` now.  ``types`` maps object names to their PDDL types (the
    problem's objects); ``agents`` names the arm(s) of the problem."""
    from ..perceive.relations import Tolerances, predicate_facts, relation_facts

    relations = relation_facts(scene_objects(world, held), tuple(a.lower() for a in agents),
                               Tolerances(table=0.0))
    atoms = predicate_facts(relations, grounding, domain, {k.lower(): v for k, v in types.items()})
    return frozenset(GroundAtom(a.predicate.lower(), tuple(t.name.lower() for t in a.args))
                     for a in atoms)


def agent_objects(domain: ir.Domain, grounding: Mapping[str, object],
                  types: Mapping[str, str]) -> tuple[str, ...]:
    """The objects that play a gripper's owner: those whose type fits the
    agent parameter of a predicate grounded by ``holds`` or
    ``gripper-empty``.  Sorted."""
    from ..perceive.types import TypeTree

    tree = TypeTree.of(domain)
    decls = {p.name.lower(): p for p in domain.predicates}
    slots = []
    for name, g in grounding.items():
        decl = decls.get(name.lower())
        if decl is not None and g.relation in ("holds", "gripper-empty"):
            slots.append(decl.params[g.order[0]].type)
    return tuple(sorted(o for o, t in types.items() if any(tree.is_a(t, s) for s in slots)))


def format_atom(atom: GroundAtom) -> str:
    return "(" + " ".join((atom.predicate, *atom.args)) + ")"
