"""Placements -> goal atoms over the scene's objects.

    (Placement, ...) + objects + initial relations --goal_atoms--> (ir.Atom, ...)

Each noun phrase is resolved against the scene: its noun through the
class hierarchy ("fruits": every object whose type is below ``fruit``), its
adjectives through labels (colours), positions along the camera's
left-right axis and sizes; ``the`` asks for exactly one object (or all of
them when plural), ``a`` for one, ``both`` for two.  A preposition names a
relation class (``in`` -> inside; ``on`` -> resting-on or on-surface; ``to``
-> any of them), and the predicate is the one grounded by such a relation
whose parameter types take the two objects.

Moving a tower keeps its order and puts its bottom on the target; several
objects put *on* one target form a pile, ordered largest at the bottom
where the domain grounds a size relation, else refused as ambiguous.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

from .. import ir
from ..kb.grounding import Grounding
from .language import NounPhrase, Placement, refuse
from .relations import SceneObject
from .types import TypeTree

#: Preposition class -> the relations it may mean, in order of preference.
PREPOSITIONS = {
    "on": ("resting-on", "on-surface"),
    "in": ("inside",),
    "to": ("resting-on", "on-surface", "inside"),
}
_STACKING = "resting-on"
_SMALL = {"smallest", "small", "smaller", "tiny"}
_LARGE = {"largest", "biggest", "big", "large", "larger", "bigger", "huge"}


@dataclass(frozen=True)
class GoalContext:
    """What resolution needs: the domain, its grounding, the scene's objects
    with their initial relations, and the camera's rightward direction in
    the world frame (for left / middle / right)."""

    domain: ir.Domain
    grounding: Mapping[str, Grounding]
    objects: tuple[SceneObject, ...]
    facts: frozenset
    right: tuple[float, float, float] = (0.0, 1.0, 0.0)


_TABLE = SceneObject("~table", "~table", "", (0.0,) * 3, (0.0,) * 3, movable=False)


def goal_atoms(placements: Sequence[Placement], ctx: GoalContext) -> tuple[ir.Atom, ...]:
    """The goal atoms, in the order the instruction gives them, each once."""
    resolver = _Resolver(ctx)
    where: dict[str, tuple] = {}
    atoms: list[ir.Atom] = []
    for placement in placements:
        for atom, obj, target in resolver.placement(placement):
            if obj in where and where[obj] != target:
                raise refuse("parse", "contradiction", f"the instruction puts {obj} both "
                             f"{where[obj][0]} {where[obj][1]} and {target[0]} {target[1]}",
                             object=obj)
            where[obj] = target
            if atom not in atoms:
                atoms.append(atom)
    return tuple(atoms)


class _Resolver:
    def __init__(self, ctx: GoalContext):
        self.ctx = ctx
        self.tree = TypeTree.of(ctx.domain)
        self.decls = {p.name.lower(): p for p in ctx.domain.predicates}
        self.support = {a[0]: a[1] for r, a in ctx.facts if r == _STACKING}
        self.by_name = {o.name: o for o in ctx.objects}

    # -- placements ---------------------------------------------------------
    def placement(self, p: Placement) -> list[tuple[ir.Atom, str, tuple]]:
        """(atom, object placed, (relation, target)) for each object placed."""
        target = self.one(p.target, "a target")
        if p.prep == "clear":
            return [self.clear(target, p)]
        if p.theme.kind == "tower":
            return self.move_tower(self.tower(p.theme), p, target)
        themes = self.objects(p.theme)
        if target in themes:
            raise refuse("parse", "self-placement", f"'{p.theme.text}' includes "
                         f"{target.name}, which cannot go {p.prep} itself")
        if target is _TABLE:
            return [self.on_table(o, p) for o in themes]
        placed = [self.relate(o, p.prep, target, p) for o in themes]
        if len(themes) > 1 and any(self.grounding_of(a).relation == _STACKING for a, _, _ in placed):
            return self.pile(themes, p, target)
        return placed

    def relate(self, obj: SceneObject, prep: str, target: SceneObject,
               p: Placement) -> tuple[ir.Atom, str, tuple]:
        for relation in PREPOSITIONS[prep]:
            for name, g in self.ctx.grounding.items():
                if g.relation != relation or name.lower() not in self.decls:
                    continue
                args = g.predicate_args((obj.name, target.name))
                decl = self.decls[name.lower()]
                if all(self.tree.is_a(self.by_name[a].cls, q.type) for a, q in zip(args, decl.params)):
                    atom = ir.Atom(decl.name, tuple(ir.Const(a) for a in args))
                    return atom, obj.name, (prep, target.name)
        raise refuse("check", "no-predicate", f"'{p.theme.text} {prep} {p.target.text}': the "
                     f"domain has no predicate for a {obj.cls} {prep} a {target.cls} "
                     f"(relations {', '.join(PREPOSITIONS[prep])})", theme=obj.name,
                     target=target.name)

    def on_table(self, obj: SceneObject, p: Placement) -> tuple[ir.Atom, str, tuple]:
        for name, g in self.ctx.grounding.items():
            decl = self.decls.get(name.lower())
            if g.relation == "on-table" and decl and self.tree.is_a(obj.cls, decl.params[0].type):
                return ir.Atom(decl.name, (ir.Const(obj.name),)), obj.name, ("on", "the table")
        raise refuse("check", "no-predicate", f"'{p.theme.text} on the table': the domain has "
                     f"no predicate for a {obj.cls} standing on the table (relation on-table); "
                     "name the place instead", theme=obj.name)

    def clear(self, target: SceneObject, p: Placement) -> tuple[ir.Atom, str, tuple]:
        for name, g in self.ctx.grounding.items():
            decl = self.decls.get(name.lower())
            if g.relation == "top-clear" and decl and self.tree.is_a(target.cls, decl.params[0].type):
                return ir.Atom(decl.name, (ir.Const(target.name),)), "~clear " + target.name, \
                    ("clear", target.name)
        raise refuse("check", "no-predicate", f"'{p.target.text}': the domain has no predicate "
                     f"saying that nothing is on a {target.cls} (relation top-clear)",
                     target=target.name)

    def grounding_of(self, atom: ir.Atom) -> Grounding:
        return next(g for n, g in self.ctx.grounding.items() if n.lower() == atom.predicate.lower())

    def move_tower(self, tower: list[SceneObject], p: Placement, target: SceneObject):
        """The bottom goes on the target; every other piece stays on the one
        below it."""
        if target in tower:
            raise refuse("parse", "self-placement", f"the tower cannot go onto its own "
                         f"{target.name}")
        out = [self.relate(tower[0], p.prep, target, p) if target is not _TABLE
               else self.on_table(tower[0], p)]
        out += [self.relate(upper, "on", lower, p) for lower, upper in zip(tower, tower[1:])]
        return out

    def pile(self, themes: list[SceneObject], p: Placement, target: SceneObject):
        """Several objects *on* one target: a tower on it, in the order of the
        tower they already form, else largest at the bottom."""
        sized = any(g.relation in ("larger-than", "smaller-than")
                    for g in self.ctx.grounding.values())
        order = next((t for t in self.towers() if set(t) == set(themes)), None)
        if order is None and not sized:
            raise refuse("parse", "ambiguous-order", f"'{p.theme.text} {p.prep} "
                         f"{p.target.text}': in which order should they be stacked? say "
                         "'A on top of B on top of C'", theme=p.theme.text)
        if order is None:
            order = sorted(themes, key=lambda o: (-o.width, o.name))
        return self.move_tower(list(order), p, target)

    # -- noun phrases ---------------------------------------------------------
    def one(self, np: NounPhrase, role: str) -> SceneObject:
        if np.kind == "table":
            return self.table_place(np)
        if np.kind == "tower":
            return self.tower(np)[-1]  # onto a tower: onto its top
        found = self.objects(np)
        if len(found) != 1:
            names = ", ".join(o.name for o in found)
            raise refuse("detect", "ambiguous", f"'{np.text}' as {role} could be any of "
                         f"{names}; name one", phrase=np.text, candidates=names)
        return found[0]

    def table_place(self, np: NounPhrase) -> SceneObject:
        if any(g.relation == "on-table" for g in self.ctx.grounding.values()):
            return _TABLE
        tables = [o for o in self.ctx.objects if "table" in o.cls.split("-")]
        if len(tables) == 1:
            return tables[0]
        raise refuse("detect", "ambiguous", f"'{np.text}': the domain has no on-table "
                     "predicate and the scene has "
                     f"{'no' if not tables else len(tables)} table places; name one",
                     phrase=np.text)

    def objects(self, np: NounPhrase) -> list[SceneObject]:
        if np.members:
            out: list[SceneObject] = []
            for member in np.members:
                out += [o for o in self.objects(member) if o not in out]
            return out
        if np.kind == "everything":
            return [o for o in self.ctx.objects if o.movable]
        if np.kind == "tower":
            return self.tower(np)
        if np.kind == "table":
            raise refuse("parse", "table-theme", "the table cannot be moved")
        if np.kind == "nothing":
            raise refuse("parse", "nothing", f"'{np.text}' names no object")
        if np.kind == "table-part":
            if not np.position:
                raise refuse("parse", "table-part", f"'{np.text}': which part of the table? "
                             "(the left side, the centre, the right side)", phrase=np.text)
            parts = [o for o in self.ctx.objects if "table" in o.cls.split("-")]
            return self.count(self.select(parts, np), np)
        found = [o for o in self.ctx.objects
                 if (np.head is None or self.tree.is_a(o.cls, np.head))
                 and all(lab in o.label.split() or lab == o.label for lab in np.labels)]
        found = self.select(found, np)
        return self.count(found, np)

    def select(self, found: list[SceneObject], np: NounPhrase) -> list[SceneObject]:
        """Narrow by position (left ... right, as seen in the image) and by
        size (smallest ... largest)."""
        for word, key in ((np.position, self.across), (np.size, lambda o: o.width)):
            if not word or not found:
                continue
            ranked = sorted(found, key=lambda o: (key(o), o.name))
            index = _rank(word, len(ranked))
            if index is None:
                raise refuse("detect", "ambiguous", f"'{np.text}': of {len(ranked)} objects "
                             f"none is the {word} one", phrase=np.text)
            found = [ranked[index]]
        return found

    def across(self, o: SceneObject) -> float:
        return sum(c * r for c, r in zip(o.centre, self.ctx.right))

    def count(self, found: list[SceneObject], np: NounPhrase) -> list[SceneObject]:
        what = np.text
        if not found:
            have = ", ".join(sorted({f"{o.label} {o.cls}".strip() for o in self.ctx.objects}))
            raise refuse("detect", "not-seen", f"'{what}': no such object in the scene "
                         f"(it holds: {have or 'nothing'})", phrase=what)
        if np.quant == "both" and len(found) != 2:
            raise refuse("detect", "count", f"'{what}' names {len(found)} objects, not two",
                         phrase=what)
        if not np.plural and len(found) > 1:
            names = ", ".join(o.name for o in found)
            raise refuse("detect", "ambiguous", f"'{what}' could be any of {names}; name one",
                         phrase=what, candidates=names)
        return found

    # -- towers ---------------------------------------------------------------
    def towers(self) -> list[list[SceneObject]]:
        """Every pile of movable objects, bottom first: two or more, or one
        on a fixed support (a disk alone on its peg)."""
        movable = {o.name for o in self.ctx.objects if o.movable}
        above: dict[str, str] = {}
        for upper, lower in self.support.items():
            if upper in movable and lower in movable:
                above[lower] = upper
        out = []
        for bottom in sorted(n for n in movable if self.support.get(n) not in movable):
            pile, seen = [bottom], {bottom}
            while pile[-1] in above and above[pile[-1]] not in seen:
                pile.append(above[pile[-1]])
                seen.add(pile[-1])
            if len(pile) > 1 or self.support.get(bottom) is not None:
                out.append([self.by_name[n] for n in pile])
        return out

    def tower(self, np: NounPhrase) -> list[SceneObject]:
        towers = [t for t in self.towers()
                  if np.head is None or all(self.tree.is_a(o.cls, np.head) for o in t)]
        if np.source is not None:
            base = self.one(np.source, "the tower's place")
            towers = [t for t in towers if self.support.get(t[0].name) == base.name]
        if len(towers) != 1:
            raise refuse("detect", "ambiguous" if towers else "not-seen",
                         f"'{np.text}': the scene has {len(towers)} towers"
                         + ("; say which (from the ... peg)" if towers else ""), phrase=np.text)
        return towers[0]


def _rank(word: str, n: int) -> int | None:
    """The index ``word`` picks among ``n`` objects sorted left to right (or
    small to large): the ends, the middle of an odd count, the second from
    either end for middle-left / middle-right of four or more."""
    w = word.replace("center", "centre").replace("central", "centre").replace("middle", "centre")
    if w in ("left", "leftmost") or w in _SMALL:
        return 0
    if w in ("right", "rightmost") or w in _LARGE:
        return n - 1
    if w in ("centre", "medium"):
        return n // 2 if n % 2 == 1 else None
    if w == "centre left":
        return 1 if n >= 4 else None
    if w == "centre right":
        return n - 2 if n >= 4 else None
    return None


def read_goal(instruction: str, ctx: GoalContext,
              type_glosses: Mapping[str, str] | None = None) -> tuple[ir.Atom, ...]:
    """``instruction`` as goal atoms over ``ctx``'s objects: lexicon (the
    domain's types, their glosses, the labels seen), parse, resolve."""
    from .language import parse_instruction
    from .lexicon import Lexicon

    lexicon = Lexicon.build(ctx.domain, type_glosses, [o.label for o in ctx.objects])
    return goal_atoms(parse_instruction(instruction, lexicon), ctx)
