"""One plan step in the simulation: check, move, settle, read back, compare.

    (action args) --ground_action--> GroundAction --primitive_for--> Primitive
    observed facts  |= observable preconditions?          (else: precondition-false)
    Primitive --pick / place / move on the Panda--> Motion (else: its code)
    settle; observed facts |= adds, and ⊭ any delete      (else: effect-not-observed)

"Observable" means the predicate has a geometric grounding; the rest are
tracked symbolically from the problem's init through each step's effects.
This module holds the machinery; :mod:`owl2pddl.sim.execute` is the stage.
"""
from __future__ import annotations

import dataclasses
import itertools
import math
from dataclasses import dataclass
from typing import Mapping, Optional

from .. import ir
from ..reasons import Reason
from .observe import agent_objects, format_atom, observed_facts
from .grasps import extent_after, footprint, grasp_candidates
from .placing import REGION_INSET, free_spots, rect_of, support_height
from .primitives import GroundAction, GroundAtom, Primitive, ground_action, primitive_for
from .record import RecordOptions
from .robot import RELEASE_OPENING, ArmOptions, Motion, Panda

OK = Motion(True)
#: How far to either side of its path the hand (and what it holds) may
#: sweep, for the height it travels at (m).
CORRIDOR = 0.15
#: How far beyond the scene's bodies a block may be set down on the table
#: when there is no free spot among them within reach (m).
ON_TABLE_WIDER = 0.12
#: Half the side of the square the arm's base stands on (m).
BASE_FOOT = 0.11
#: A settled scene moves slower than this (m/s), as the world defines it.
STILL = 1e-3


@dataclass(frozen=True)
class ExecOptions:
    """``reach``: the band of horizontal distances from the arm's base in
    which it sets objects down; ``settle_steps``: at most this many steps
    after an action for the scene to come to rest; ``spot_tries``: how many
    free spots to test for a collision-free release (at least
    ``spot_apart`` from one another), and ``drops`` the heights above the
    support (m) to release at, lowest first (each at every spot before the
    next), letting the object fall the rest; ``record``: GIF frames."""

    arm: ArmOptions = ArmOptions()
    settle_steps: int = 240
    check_preconditions: bool = True
    reach: tuple[float, float] = (0.3, 0.78)
    spot_tries: int = 24
    spot_apart: float = 0.03
    grasp_attempts: int = 3
    drops: tuple[float, ...] = (0.0, 0.015, 0.03, 0.045)
    record: RecordOptions = RecordOptions()


@dataclass(frozen=True)
class StepOutcome:
    """One executed (or refused) step: the primitive it became, whether the
    simulation shows its effects, and the reason when not."""

    index: int
    action: str
    args: tuple[str, ...]
    primitive: str
    ok: bool
    reason: Optional[Reason] = None
    missing: tuple[str, ...] = ()      # observable add effects not seen
    unexpected: tuple[str, ...] = ()   # observable delete effects still seen
    sim_steps: int = 0

    def to_dict(self) -> dict:
        out = {"index": self.index, "action": self.action, "args": list(self.args),
               "primitive": self.primitive, "ok": self.ok, "sim_steps": self.sim_steps}
        if self.reason is not None:
            out["reason"] = self.reason.to_dict()
        if self.missing:
            out["missing"] = list(self.missing)
        if self.unexpected:
            out["unexpected"] = list(self.unexpected)
        return out


class StepRunner:
    """The state of one execution: the world, the arm, the facts that no
    geometry shows, and how to read the rest."""

    def __init__(self, world, domain: ir.Domain, grounding: Mapping[str, object],
                 types: Mapping[str, str], arm: Panda, options: ExecOptions,
                 problem: Optional[ir.Problem]):
        self.world, self.domain, self.arm, self.options = world, domain, arm, options
        self.grounding = {k.lower(): v for k, v in grounding.items()}
        self.types = dict(types)
        self.agents = agent_objects(domain, grounding, types)
        self.bodies = {b.name.lower(): b for b in world.spec.bodies()}
        self.ids = {name.lower(): uid for name, uid in world.bodies.items()}
        base, _ = self._p().getBasePositionAndOrientation(arm.body, physicsClientId=world.client)
        self.base = (base[0], base[1])
        self.hidden = frozenset(
            GroundAtom(a.predicate.lower(), tuple(t.name.lower() for t in a.args))
            for a in (problem.init if problem is not None else ())
            if isinstance(a, ir.Atom) and a.predicate.lower() not in self.grounding)

    # -- reading --------------------------------------------------------
    def observe(self) -> frozenset[GroundAtom]:
        held = next((n for n, uid in self.ids.items()
                     if uid == self.arm.held and self.arm.is_holding(uid)), None)
        return observed_facts(self.world, self.domain, self.grounding, self.types, self.agents, held)

    def facts(self) -> frozenset[GroundAtom]:
        return self.observe() | self.hidden

    def observable(self, atom: GroundAtom) -> bool:
        return atom.predicate in self.grounding

    # -- one step -----------------------------------------------------------
    def step(self, index: int, action: str, args: tuple[str, ...]) -> StepOutcome:
        start = self.arm.steps
        where = f"step {index + 1}: ({' '.join((action, *args))})"

        def outcome(primitive: str, reason: Optional[Reason] = None, missing=(), unexpected=()):
            return StepOutcome(index, action, args, primitive, reason is None, reason,
                               tuple(missing), tuple(unexpected), self.arm.steps - start)

        ground = ground_action(self.domain, action, args)
        if isinstance(ground, Reason):
            return outcome("", _located(ground, where))
        prim = primitive_for(ground, self.grounding)
        if isinstance(prim, Reason):
            return outcome("", _located(prim, where))
        if self.options.check_preconditions:
            before = self.observe()
            false = [format_atom(a) for a in ground.pre if self.observable(a) and a not in before]
            if false:
                return outcome(prim.kind, Reason(
                    "execute", "precondition-false",
                    f"before the action, {' '.join(false)} does not hold in the simulation, so "
                    "it was not attempted", where, {"false": false}))
        motion = self.perform(prim)
        self.settle()
        after = self.observe()
        missing = [format_atom(a) for a in ground.adds if self.observable(a) and a not in after]
        unexpected = [format_atom(a) for a in ground.dels
                      if self.observable(a) and a in after and a not in ground.adds]
        if not motion.ok:
            return outcome(prim.kind, Reason(
                "execute", motion.code, f"{motion.message} (while the arm was in its "
                f"{motion.phase or 'first'} phase)", where,
                {"phase": motion.phase, **dict(motion.details), "missing": missing}),
                missing, unexpected)
        if missing or unexpected:
            said = [f"{' '.join(missing)} not seen"] if missing else []
            said += [f"{' '.join(unexpected)} still seen"] if unexpected else []
            return outcome(prim.kind, Reason(
                "execute", "effect-not-observed",
                f"after the {prim.kind}, the simulation does not show the action's effects: "
                f"{'; '.join(said)}", where, {"missing": missing, "unexpected": unexpected}),
                missing, unexpected)
        self.hidden = _apply(self.hidden, ground, self.observable)
        return outcome(prim.kind)

    def settle(self) -> None:
        for _ in range(0, self.options.settle_steps, 24):
            self.arm.settle(24)
            if self.world.max_speed() < STILL:
                return

    # -- motions --------------------------------------------------------------
    def perform(self, prim: Primitive) -> Motion:
        if prim.kind == "none":
            return OK
        if prim.kind in ("pick", "move"):
            motion = self.pick(prim.obj)
            if not motion.ok or prim.kind == "pick":
                return motion
        return self.place(prim)

    def pick(self, name: str) -> Motion:
        """Pick ``name`` with the first grasp at which the arm touches
        nothing else."""
        body = self.bodies.get(name)
        if body is None or name not in self.ids:
            return Motion(False, "unknown-object", f"there is no '{name}' in the scene")
        if body.mass <= 0:
            return Motion(False, "fixed-object", f"'{name}' is a fixture; the arm cannot lift it")
        pose = self.world.pose(body.name)
        grasps = grasp_candidates(body.shape, body.size, pose.position, pose.orientation,
                                  pose.lo[2], pose.hi[2], toward=self.base)
        if isinstance(grasps, Motion):
            return grasps
        others = self.obstacle_ids({name})
        verdicts, attempts, failed = [], 0, None
        for grasp in grasps:
            grasp = dataclasses.replace(grasp, yaw=self.arm.hand_yaw(grasp.yaw,
                                                                     at=grasp.position[:2]))
            verdicts.append(self.arm.check_pose(grasp.position, grasp.yaw, others,
                                                grasped=self.ids[name]))
            if verdicts[-1]:
                continue
            travel = self.travel_top({name}, (self.arm.tcp()[0][:2], grasp.position[:2]))
            above = (*grasp.position[:2], self.arm.approach_z(grasp.top, travel))
            if not self.arm.reachable(above, grasp.yaw):
                verdicts[-1] = "unreachable"
                continue
            motion = self.arm.pick(self.ids[name], grasp, travel)
            attempts += 1
            # A hand that came down wrong (it met something on the way, or
            # closed on nothing) backs off and tries the next grasp, as long
            # as the object is still where it was.
            moved = math.dist(self.world.pose(body.name).position, pose.position) > 0.01
            if (motion.ok or motion.phase not in ("approach", "descend", "grasp") or moved
                    or attempts >= self.options.grasp_attempts or self.arm.held is not None):
                return motion
            failed = motion
            self.arm.back_off(above[2])
        if failed is not None:
            return failed
        if all(v == "unreachable" for v in verdicts):
            return Motion(False, "unreachable",
                          f"'{name}' is out of the arm's reach ({len(grasps)} grasps tried)",
                          "approach", {"grasps": len(grasps)})
        return Motion(False, "blocked",
                      f"every grasp of '{name}' within reach ({verdicts.count('collision')} of "
                      f"{len(grasps)}) would touch another body", "approach",
                      {"grasps": len(grasps)})

    def place(self, prim: Primitive) -> Motion:
        """Set the held object down at the first spot for ``prim`` where
        the arm and the object, at the release pose, touch nothing else."""
        name = prim.obj
        if name not in self.ids or self.arm.held != self.ids[name]:
            return Motion(False, "not-held", f"the arm does not hold '{name}' to put it down",
                          "move")
        body = self.bodies[name]
        pose = self.world.pose(body.name)
        length, width, heading = footprint(body.shape, body.size, pose.orientation)
        travel = self.travel_top({name})
        through = {self.arm.body, self.ids[name]}
        if self.bodies[name].shape == "ring":  # a ring slides down over any rod
            through |= {self.ids[n] for n, b in self.bodies.items() if b.shape == "rod"}
        others = self.obstacle_ids({name} | ({prim.target} if prim.relation == "resting-on"
                                             else set()))
        tried, verdicts = 0, []
        # Squared with the table's axes either way first (a long item then
        # covers the least of a container or an area, leaving room for what
        # comes after), then as held, then turned a quarter.
        oblong = length > width + 1e-3
        # Held off its centre (a plate by its rim), a round object may be set
        # down with the hand on any of four sides of it.
        off_centre = not oblong and math.dist(self.arm.tcp()[0][:2], pose.position[:2]) > 0.01
        for turn in _turns(heading, oblong, off_centre):
            extent = extent_after(length, width, heading, turn)
            spots = self.spots(prim, extent, (pose.position[0], pose.position[1]))
            if isinstance(spots, Motion):
                return spots
            spots = list(itertools.islice(_spread(spots, self.options.spot_apart),
                                          self.options.spot_tries))
            tried += len(spots)
            yaws = [_wrap(self.arm.yaw() + turn) if off_centre
                    else self.arm.hand_yaw(self.arm.yaw() + turn, at=spot) for spot in spots]
            supports = [support_height(self.world.client, spot, extent, travel + 0.01,
                                       frozenset(through)) for spot in spots]
            out_of_reach: set[int] = set()
            # The lowest release at which nothing is touched, at any of the
            # spots: just above the support, or a little higher, letting the
            # object drop the rest (the palm may not reach down past a
            # container's rim).  Lowest first: an object let go of low is set
            # down gently, and where the fingers went down beside it, they
            # can go down again to pick it up.
            for drop in self.options.drops:
                for k, (spot, yaw, support) in enumerate(zip(spots, yaws, supports)):
                    if k in out_of_reach:
                        continue
                    tcp = (*self.arm.tcp_for(spot, yaw), self.arm.release_height(support) + drop)
                    verdicts.append(self.arm.check_pose(
                        tcp, yaw, others, finger_margin=RELEASE_OPENING + 0.002))
                    if not verdicts[-1]:
                        travel = self.travel_top({name}, (self.arm.tcp()[0][:2], tcp[:2]))
                        over = (*tcp[:2], self.arm.carry_z(support, travel))
                        if not self.arm.reachable(over, yaw):
                            verdicts[-1] = "unreachable"
                            out_of_reach.add(k)
                            continue
                        return self.arm.place(spot, support, travel, drop, yaw)
            if prim.relation == "resting-on":
                break  # one spot, the target's top: turning changes nothing there
        where = f"{_RELATION_WORDS.get(prim.relation, prim.relation)} {prim.target or 'the table'}"
        if verdicts and all(v == "unreachable" for v in verdicts):
            return Motion(False, "unreachable", f"putting '{name}' {where} is out of the arm's reach "
                          f"({tried} spots tried)", "move", {"tried": tried})
        return Motion(False, "no-room", f"no free spot within reach to put '{name}' {where} "
                      f"({tried} tried)", "move", {"tried": tried})

    def spots(self, prim: Primitive, size, here):
        """Candidate centres for the held object, best first."""
        name, target = prim.obj, prim.target
        if prim.relation == "resting-on":
            if target not in self.ids:
                return Motion(False, "unknown-object", f"there is no '{target}' to put it on")
            lo, hi = self._aabb(target)
            return iter([((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2)])
        if prim.relation == "on-table":
            area, prefer, skip = self.workspace(), here, {name}
            wider = self.workspace(ON_TABLE_WIDER)
        else:
            body = self.bodies.get(target or "")
            if body is None:
                return Motion(False, "unknown-object", f"there is no '{target}' to put it in or on")
            if body.shape == "region":
                xmin, xmax, ymin, ymax = body.bounds
                area = rect_of(((xmin, ymin, 0.0), (xmax, ymax, 0.0)), REGION_INSET)
            else:
                shrink = _wall() + 0.01 if prim.relation == "inside" else 0.0
                area = rect_of(self._aabb(target), shrink)
            # Nearest the arm first: in reach.  A container fills from the
            # corner nearest the arm, leaving room for what comes after.
            half = (size[0] / 2, size[1] / 2)
            xs, ys = (area[0] + half[0], area[1] - half[0]), (area[2] + half[1], area[3] - half[1])
            if prim.relation == "inside":
                prefer = (min(xs, key=lambda v: abs(v - self.base[0])),
                          min(ys, key=lambda v: abs(v - self.base[1])))
            else:  # the point of the area nearest the middle of the reach band
                middle = self._comfortable(((xs[0] + xs[1]) / 2, (ys[0] + ys[1]) / 2))
                prefer = (min(max(middle[0], xs[0]), xs[1]), min(max(middle[1], ys[0]), ys[1]))
            skip = {name, target}
        obstacles = [self._aabb(n) for n, b in self.bodies.items()
                     if n not in skip and b.shape != "region"]
        x, y = self.base  # the arm's own foot
        obstacles.append(((x - BASE_FOOT, y - BASE_FOOT, 0.0), (x + BASE_FOOT, y + BASE_FOOT, 0.3)))
        lo_r, hi_r = self.options.reach

        def within(x, y):
            return lo_r <= math.dist((x, y), self.base) <= hi_r

        found = free_spots(area, size, obstacles, prefer, allowed=within)
        if prim.relation != "on-table":
            return found
        # Among the bodies first; only when nothing there is free and in
        # reach, a little further out on the table.
        return _first_nonempty(found, free_spots(wider, size, obstacles, prefer, allowed=within))

    def _comfortable(self, towards) -> tuple[float, float]:
        """The point in the middle of the reach band, on the way from the
        arm's base towards ``towards``: near the band's edges the arm folds
        or stretches into poses it may not get out of."""
        lo, hi = self.options.reach
        dx, dy = towards[0] - self.base[0], towards[1] - self.base[1]
        norm = math.hypot(dx, dy) or 1.0
        r = (lo + hi) / 2
        return (self.base[0] + dx / norm * r, self.base[1] + dy / norm * r)

    def obstacle_ids(self, exclude: set[str]) -> list[int]:
        """Every body the arm must not touch: the scene's but ``exclude``,
        the table included, rods excluded (the arm passes through them)."""
        return [uid for n, uid in sorted(self.ids.items())
                if n not in exclude and uid != self.arm.body
                and (n not in self.bodies or self.bodies[n].shape != "rod")]

    def travel_top(self, exclude: set[str], path=None) -> float:
        """The highest top of every body but ``exclude`` and the table; with
        ``path`` (two xy points), only of the bodies within ``CORRIDOR`` of
        the straight line between them (what the hand passes over)."""
        tops = []
        for n, b in self.bodies.items():
            if n in exclude or b.shape == "region":
                continue
            lo, hi = self._aabb(n)
            if path is None or _near_segment((lo[0], hi[0], lo[1], hi[1]), *path, CORRIDOR):
                tops.append(hi[2])
        return max(tops, default=0.0)

    def workspace(self, grow: float = 0.05) -> tuple[float, float, float, float]:
        """Where the table may take an object: the scene's extent, grown by ``grow``."""
        rects = []
        for n, b in self.bodies.items():
            rects.append(tuple(b.bounds) if b.shape == "region" else rect_of(self._aabb(n)))
        return (min(r[0] for r in rects) - grow, max(r[1] for r in rects) + grow,
                min(r[2] for r in rects) - grow, max(r[3] for r in rects) + grow)

    def _aabb(self, name: str):
        pose = self.world.pose(self.bodies[name].name)
        return pose.lo, pose.hi

    def _p(self):
        import pybullet

        return pybullet


_RELATION_WORDS = {"inside": "into", "on-surface": "on", "resting-on": "on", "on-table": "on"}


def _turns(heading: float, oblong: bool, off_centre: bool = False) -> list[float]:
    """Hand turns to try when setting an object down: the two that square an
    oblong footprint with the x and y axes, then none and a quarter; the
    same turn (mod a half turn) once.  A footprint that is not oblong is
    set down as held, or, held off its centre, turned by quarters (the
    hand then comes down on another side of it)."""
    if not oblong:
        return [0.0, math.pi / 2, math.pi, -math.pi / 2] if off_centre else [0.0]
    out: list[float] = []
    for t in (-heading, math.pi / 2 - heading, 0.0, math.pi / 2):
        t = (t + math.pi / 2) % math.pi - math.pi / 2
        if all(abs(math.sin(t - u)) > 0.02 for u in out):
            out.append(t)
    return out


def _first_nonempty(*iterables):
    """The items of the first of ``iterables`` that has any."""
    for iterable in iterables:
        items = iter(iterable)
        first = next(items, None)
        if first is not None:
            yield first
            yield from items
            return


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2 * math.pi) - math.pi


def _spread(spots, apart: float):
    """``spots`` in their order, less those within ``apart`` of one already
    given: a few tries then cover more of the area than a cluster of
    neighbouring grid points, which a neighbour would block alike."""
    given: list = []
    for spot in spots:
        if all(math.dist(spot, g) >= apart for g in given):
            given.append(spot)
            yield spot


def _near_segment(rect, a, b, margin: float) -> bool:
    """Whether the segment ``a``-``b`` passes within ``margin`` of ``rect``
    (sampled every centimetre)."""
    n = max(1, int(math.dist(a, b) / 0.01))
    for i in range(n + 1):
        x, y = a[0] + (b[0] - a[0]) * i / n, a[1] + (b[1] - a[1]) * i / n
        if rect[0] - margin <= x <= rect[1] + margin and rect[2] - margin <= y <= rect[3] + margin:
            return True
    return False


def _wall() -> float:
    from .catalogue import WALL

    return WALL


def _located(reason: Reason, where: str) -> Reason:
    return Reason(reason.stage, reason.code, reason.message, where, reason.details)


def _apply(hidden: frozenset[GroundAtom], ground: GroundAction, observable) -> frozenset[GroundAtom]:
    """The unobservable atoms after ``ground``: its deletes, then its adds."""
    dels = {a for a in ground.dels if not observable(a)}
    adds = {a for a in ground.adds if not observable(a)}
    return frozenset((hidden - dels) | adds)
