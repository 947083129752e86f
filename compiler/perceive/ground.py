"""Detections -> the named objects of a problem and its initial state.

    detections (+ table regions) --boxes--> SceneObjects
        --relation_facts--> relations --naming--> named objects
        --predicate_facts (o2p:groundedBy)--> init atoms

Only detections whose class is a type of the domain become objects; the
others (a puzzle base, a table the detector reports) still count as
geometry, so a disk lying on an unnamed base is not read as lying on the
table.  Table areas have no body a camera could see: they come as
*regions* (name, type, bounds on the table top) from the workcell's
configuration (see ``owl2pddl.vlm.offline``).  The agents (the robot arm)
are not seen either: one per type that a gripper relation (``holds``,
``gripper-empty``) names; a detection whose ``attributes`` say ``"held":
true`` is in its gripper (a camera alone cannot tell, a robot's state can).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Mapping, Sequence

from .. import ir
from ..errors import Owl2PddlError
from ..kb.grounding import Grounding
from .base import Detection
from .naming import agent_name, name_objects
from .relations import (SceneObject, Tolerances, agents_for, box, movable_types, predicate_facts,
                        relation_facts)
from .types import TypeTree


@dataclass(frozen=True)
class Region:
    """A named area of the table top: ``bounds`` = (xmin, xmax, ymin, ymax)."""

    name: str
    cls: str
    bounds: tuple[float, float, float, float]


@dataclass(frozen=True)
class GroundedScene:
    objects: tuple[SceneObject, ...]  # the domain's objects, regions included, by name
    agents: tuple[tuple[str, str], ...]  # (name, type)
    facts: frozenset  # every relation that holds, objects by name
    init: tuple[ir.Atom, ...]

    def types(self) -> dict[str, str]:
        return {o.name: o.cls for o in self.objects} | dict(self.agents)


class DetectionError(Owl2PddlError):
    """Detections the offline grounding cannot use (no position or size)."""


def ground_scene(detections: Sequence[Detection], domain: ir.Domain,
                 grounding: Mapping[str, Grounding], *, type_glosses: Mapping[str, str] = None,
                 regions: Iterable[Region] = (), tol: Tolerances = Tolerances(),
                 right: tuple[float, float, float] = (0.0, 1.0, 0.0)) -> GroundedScene:
    tree = TypeTree.of(domain)
    movable = movable_types(domain, grounding)
    sized = _sized_types(domain, grounding, tree)
    known = [d for d in detections if d.cls.lower() in tree and d.cls.lower() != ir.OBJECT]
    background = [d for d in detections if d not in known]
    boxes = [_box(d, f"~{k}", tree, movable) for k, d in enumerate(known)]
    others = [_box(d, f"~bg{k}", None, movable) for k, d in enumerate(background)]
    table = tol.table if tol.table is not None else min((o.lo[2] for o in boxes + others),
                                                       default=0.0)
    places = [SceneObject(r.name, r.cls.lower(), "", (r.bounds[0], r.bounds[2], table),
                          (r.bounds[1], r.bounds[3], table), movable=False) for r in regions]
    draft = relation_facts(boxes + others, (), tol)
    support = {a[0]: a[1] for rel, a in draft if rel == "resting-on"}

    def across(o: SceneObject) -> float:
        return sum(c * r for c, r in zip(o.centre, right))

    by_name = {o.name: o for o in boxes + others}

    def pile_key(o: SceneObject):
        base, level = o, 0
        while support.get(base.name) in by_name and level < len(by_name):
            base, level = by_name[support[base.name]], level + 1
        return (across(base), base.centre[0], level)

    names = name_objects(boxes, movable=lambda c: c in movable, sized=lambda c: c in sized,
                         one_kind=len(movable) == 1, across=across, width=lambda o: o.width, pile_key=pile_key)
    named = [SceneObject(n, o.cls, o.label, o.lo, o.hi, o.movable, o.held)
             for n, o in zip(names, boxes)] + places
    taken = {o.name for o in named}
    agents = []
    for t in agents_for(domain, grounding):
        agents.append((agent_name(t, type_glosses or {}, taken), t))
        taken.add(agents[-1][0])
    facts = relation_facts(named + others, [a for a, _ in agents], Tolerances(
        tol.contact, tol.footprint, tol.size, table))
    objects = tuple(sorted(named, key=lambda o: o.name))
    scene = GroundedScene(objects, tuple(agents), facts, ())
    init = predicate_facts(facts, grounding, domain, scene.types())
    return GroundedScene(objects, tuple(agents), facts, init)


def _box(d: Detection, name: str, tree, movable) -> SceneObject:
    if d.position is None or d.size is None:
        raise DetectionError(f"the detector gave the {d.cls} {d.label} no "
                             f"{'position' if d.position is None else 'size'}; the offline "
                             "grounding needs both (a depth image and the camera model, as a "
                             "scene folder has)", "detections")
    cls = d.cls.lower()
    lo, hi = box(tuple(d.position), tuple(d.size))
    held = bool(d.attributes.get("held", False)) if d.attributes else False
    return SceneObject(name, cls, (d.label or "").lower(), lo, hi, movable=cls in movable,
                       held=held)


def _sized_types(domain: ir.Domain, grounding: Mapping[str, Grounding], tree) -> frozenset[str]:
    """Types that fill a size-comparing predicate, and every type below them."""
    decls = {p.name.lower(): p for p in domain.predicates}
    out: set[str] = set()
    for name, g in grounding.items():
        decl = decls.get(name.lower())
        if decl is None or g.relation not in ("larger-than", "smaller-than"):
            continue
        for param in decl.params:
            if isinstance(param.type, str):
                out.update(tree.below(param.type))
    return frozenset(out)
