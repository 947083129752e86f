"""Geometry -> relations -> the domain's facts.

    objects (name, class, box) --relation_facts--> {(relation, names)}
    relations + o2p:groundedBy  --predicate_facts--> (ir.Atom, ...)

The first step decides, with tolerances, which relations of the fixed
vocabulary (:data:`owl2pddl.kb.grounding.RELATIONS`) hold between
axis-aligned boxes; it knows nothing of any domain.  The second maps each
relation onto every predicate grounded by it, keeping the atoms whose
arguments have the predicate's parameter types, so that ``(on ?x - block
?y - block)`` takes the blocks resting on blocks and ``(on ?d - disk ?x -
place)`` also the bottom disk resting on its peg.

Each object's *support* is found once, as a person would say it: the
object whose top touches its bottom, under its centre (the highest if
several); else a rod (a peg) that passes through it while it lies at the
rod's foot.  Everything else is read off supports and footprints.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Mapping, Optional

from .. import ir
from ..kb.grounding import Grounding
from .types import TypeTree

Vec = tuple[float, float, float]


@dataclass(frozen=True)
class Tolerances:
    """How near is touching, in metres.  ``contact``: a bottom this close to
    a top rests on it; ``footprint``: slack around a footprint when asking
    whether a centre lies over it or a footprint within it; ``size``: how
    much wider one object must be than another to count as larger (0: any
    measured difference, the order the naming ranks sizes by; a domain that
    compares sizes has objects made to differ); ``table``: the table top's
    height (``None``: the lowest bottom seen)."""

    contact: float = 0.015
    footprint: float = 0.01
    size: float = 0.0
    table: Optional[float] = None


@dataclass(frozen=True)
class SceneObject:
    """One named object of the scene: its domain type (lower-case), its
    label (a colour, say), its box (``lo``, ``hi`` corners), whether the
    domain may move it, and whether a gripper holds it."""

    name: str
    cls: str
    label: str
    lo: Vec
    hi: Vec
    movable: bool = True
    held: bool = False

    @property
    def centre(self) -> Vec:
        return tuple((a + b) / 2 for a, b in zip(self.lo, self.hi))

    @property
    def width(self) -> float:
        return max(self.hi[0] - self.lo[0], self.hi[1] - self.lo[1])

    @property
    def area(self) -> float:
        return (self.hi[0] - self.lo[0]) * (self.hi[1] - self.lo[1])


def box(position: Vec, size: Vec) -> tuple[Vec, Vec]:
    """The corners of a box centred at ``position`` with extents ``size``."""
    lo = tuple(p - s / 2 for p, s in zip(position, size))
    hi = tuple(p + s / 2 for p, s in zip(position, size))
    return lo, hi


Fact = tuple[str, tuple[str, ...]]


def relation_facts(objects: Iterable[SceneObject], agents: Iterable[str] = (),
                   tol: Tolerances = Tolerances()) -> frozenset[Fact]:
    """Every relation of the vocabulary that holds among ``objects`` and the
    ``agents`` (gripper owners, not seen: they hold what is marked held)."""
    objects = tuple(objects)
    agents = tuple(agents)
    table = tol.table if tol.table is not None else min((o.lo[2] for o in objects), default=0.0)
    support = {o.name: _support(o, objects, tol) for o in objects}
    inside = {(o.name, c.name) for o in objects for c in objects if _inside(o, c, tol)}
    contained = {x for x, _ in inside}
    facts: set[Fact] = {("inside", pair) for pair in inside}
    for o in objects:
        s = support[o.name]
        if s is not None:
            facts.add(("resting-on", (o.name, s.name)))
        if o.held:
            facts.update(("holds", (a, o.name)) for a in agents)
            continue
        if o.name in contained:
            continue
        on_table = s is None and o.lo[2] <= table + tol.contact
        if on_table:
            facts.add(("on-table", (o.name,)))
        for place in objects:
            if place is not o and (s is place or (on_table and _flat_under(o, place, table, tol))):
                facts.add(("on-surface", (o.name, place.name)))
    burdened = {s.name for s in support.values() if s is not None} | {c for _, c in inside}
    facts.update(("top-clear", (o.name,)) for o in objects
                 if o.name not in burdened and not o.held)
    if not any(o.held for o in objects):
        facts.update(("gripper-empty", (a,)) for a in agents)
    for a in objects:
        for b in objects:
            if a is not b and _larger(a, b, tol):
                facts.add(("larger-than", (a.name, b.name)))
                facts.add(("smaller-than", (b.name, a.name)))
    return frozenset(facts)


def _over(centre: Vec, o: SceneObject, slack: float) -> bool:
    """Whether ``centre`` lies over ``o``'s footprint grown by ``slack``."""
    return all(o.lo[k] - slack <= centre[k] <= o.hi[k] + slack for k in (0, 1))


def _support(o: SceneObject, objects, tol: Tolerances) -> Optional[SceneObject]:
    """What ``o`` rests on: the highest top touching its bottom under its
    centre, of an object that starts below it; else a taller, narrower rod
    through it at whose foot it lies."""
    if o.held:
        return None
    under = [s for s in objects if s is not o and s.lo[2] < o.lo[2]
             and abs(s.hi[2] - o.lo[2]) <= _contact(o, s, tol)
             and _over(o.centre, s, tol.footprint) and not _inside(s, o, tol)]
    if under:
        return max(under, key=lambda s: (s.hi[2], -_distance2(o, s), s.name))
    rods = [r for r in objects if r is not o and _is_rod(r) and _within(r, o)
            and r.hi[2] > o.hi[2] + tol.contact and abs(r.lo[2] - o.lo[2]) <= tol.contact]
    return min(rods, key=lambda r: (_distance2(o, r), r.name)) if rods else None


def _is_rod(r: SceneObject) -> bool:
    """Upright and slender: at least three times as tall as it is wide."""
    return r.hi[2] - r.lo[2] >= 3 * r.width


def _within(inner: SceneObject, outer: SceneObject) -> bool:
    """``inner``'s footprint lies inside ``outer``'s."""
    return all(outer.lo[k] <= inner.lo[k] and inner.hi[k] <= outer.hi[k] for k in (0, 1))


def _contact(a: SceneObject, b: SceneObject, tol: Tolerances) -> float:
    """Touching distance for ``a`` on ``b``: ``tol.contact``, but under half
    the thinner one's height, so that thin disks are not read as touching
    the disk two below."""
    return min(tol.contact, 0.45 * min(a.hi[2] - a.lo[2], b.hi[2] - b.lo[2]))


def _distance2(a: SceneObject, b: SceneObject) -> float:
    return sum((p - q) ** 2 for p, q in zip(a.centre[:2], b.centre[:2]))


def _inside(o: SceneObject, c: SceneObject, tol: Tolerances) -> bool:
    """``o``'s footprint lies within ``c``'s, which is wider, with its bottom
    and its centre below the rim (an apple may stick out of a shallow bowl;
    a peg through a disk is not in it)."""
    return (o is not c and c.area > o.area and c.width > o.width
            and all(c.lo[k] - tol.footprint <= o.lo[k] and o.hi[k] <= c.hi[k] + tol.footprint
                    for k in (0, 1))
            and c.lo[2] - tol.contact <= o.lo[2] < c.hi[2] - tol.contact
            and o.centre[2] < c.hi[2])


def _flat_under(o: SceneObject, place: SceneObject, table: float, tol: Tolerances) -> bool:
    """``place`` is a flat region of the table top (a table area) under
    ``o``'s centre."""
    return (place.hi[2] - place.lo[2] <= 2 * tol.contact and place.hi[2] <= table + tol.contact
            and _over(o.centre, place, 0.0))


def _larger(a: SceneObject, b: SceneObject, tol: Tolerances) -> bool:
    if a.movable != b.movable:
        return b.movable  # a fixed support takes every movable object
    return a.width > b.width + tol.size


# ---------------------------------------------------------------------------
# relations -> the domain's predicates


def predicate_facts(facts: Iterable[Fact], grounding: Mapping[str, Grounding],
                    domain: ir.Domain, types: Mapping[str, str]) -> tuple[ir.Atom, ...]:
    """The atoms of ``domain``'s predicates that ``facts`` make true through
    ``grounding``, keeping those whose arguments fit the parameter types
    (``types``: object name -> its type).  Sorted by predicate, then args."""
    tree = TypeTree.of(domain)
    decls = {p.name.lower(): p for p in domain.predicates}
    by_relation: dict[str, list[tuple[str, tuple]]] = {}
    for rel, args in facts:
        by_relation.setdefault(rel, []).append(args)
    atoms = set()
    for name, g in grounding.items():
        decl = decls.get(name.lower())
        if decl is None:
            continue
        for rargs in by_relation.get(g.relation, ()):
            args = g.predicate_args(rargs)
            if all(a in types and tree.is_a(types[a], p.type) for a, p in zip(args, decl.params)):
                atoms.add((decl.name, args))
    return tuple(ir.Atom(p, tuple(ir.Const(a) for a in args)) for p, args in sorted(atoms))


def movable_types(domain: ir.Domain, grounding: Mapping[str, Grounding]) -> frozenset[str]:
    """The types the domain can move: those of the object placed by a
    resting-on, on-surface, inside or on-table predicate, or held by holds,
    and every type below them."""
    tree = TypeTree.of(domain)
    roles = {"resting-on": 0, "on-surface": 0, "inside": 0, "on-table": 0, "holds": 1}
    decls = {p.name.lower(): p for p in domain.predicates}
    out: set[str] = set()
    for name, g in grounding.items():
        decl = decls.get(name.lower())
        if decl is None or g.relation not in roles:
            continue
        param = decl.params[g.order[roles[g.relation]]]
        if isinstance(param.type, str):
            out.update(tree.below(param.type))
        elif isinstance(param.type, ir.Either):
            for t in param.type.types:
                out.update(tree.below(t))
    return frozenset(out)


def agents_for(domain: ir.Domain, grounding: Mapping[str, Grounding]) -> tuple[str, ...]:
    """The types of the agents the domain's gripper relations name
    (``holds``' agent role, ``gripper-empty``'s), sorted."""
    decls = {p.name.lower(): p for p in domain.predicates}
    out = set()
    for name, g in grounding.items():
        decl = decls.get(name.lower())
        if decl is not None and g.relation in ("holds", "gripper-empty"):
            t = decl.params[g.order[0]].type
            if isinstance(t, str):
                out.add(t)
    return tuple(sorted(out))
