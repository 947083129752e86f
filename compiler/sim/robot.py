"""A Franka Panda arm in pybullet and its inverse-kinematics motion primitives.

The arm's URDF ships with pybullet's data (``franka_panda/panda.urdf``).  It
is loaded with a fixed base, and every motion is a straight Cartesian path of
the tool centre point (the ``panda_grasptarget`` link, between the
fingertips), or two through a point further out where the straight one would
pass close in front of the base, cut into short waypoints; each waypoint is solved with
``pybullet.calculateInverseKinematics`` (joint limits, ranges and a rest
pose for the null space, so the elbow stays up and the solution does not
wander between calls) and followed with joint position control.  The hand
always points straight down; only its yaw changes.

**How the grasp is made reliable.**  Friction between two simulated finger
pads and a block is fragile: a block slides out under acceleration or
spins about the contact line.  So a grasp is made in two parts: the fingers
close on the object with their motors, and *only if the object is then
between them* (both fingers touch it) a fixed constraint attaches the
object to the hand at its current relative pose.  The constraint carries
the object; opening the hand removes it.  A grasp that closes on nothing,
or on one side of an object, attaches nothing, so the caller sees a failed
grasp and never a phantom hold.  :meth:`Panda.drop` removes the
constraint and opens the hand, which is what a slipping object does; fault
tests call it from a phase hook.

Where the hand closes on an object is :mod:`owl2pddl.sim.grasps`'s
business; :meth:`Panda.check_pose` tells whether the arm (and what it holds)
would touch anything at a pose, so a caller can choose among grasps and
spots before it moves.

A pick is: approach (above the object), descend, grasp, lift.  A place is:
move (above the target, at travel height), descend, release, retreat.  Each
primitive returns a :class:`Motion` that says whether it did what it was
asked and, if not, why (``unreachable``, ``ungraspable``, ``grasp-missed``,
``dropped``), so the executor can turn it into a structured reason.

Nothing here imports pybullet at module import time; pybullet is imported
when a :class:`Panda` is made.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable, Mapping, Optional, Sequence

if TYPE_CHECKING:
    from .grasps import Grasp

#: Joint indices of the Panda URDF in pybullet_data.
ARM_JOINTS = (0, 1, 2, 3, 4, 5, 6)
FINGER_JOINTS = (9, 10)
TCP_LINK = 11  # panda_grasptarget
LOWER = (-2.9671, -1.8326, -2.9671, -3.1416, -2.9671, -0.0873, -2.9671)
UPPER = (2.9671, 1.8326, 2.9671, 0.0, 2.9671, 3.8223, 2.9671)
#: Elbow up, hand down, over the base's +x side: the rest pose of the null space.
REST = (0.0, -0.4, 0.0, -2.4, 0.0, 2.0, 0.785)
ARM_FORCES = (87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0)
FINGER_OPEN = 0.04      # m per finger: a 8 cm opening between the finger joints
TIP_BELOW_TCP = 0.012   # m: the fingertips reach this far below the TCP
PALM_ABOVE_TCP = 0.035  # m: the palm's underside is this far above the TCP
MAX_GRASP_WIDTH = 0.072  # m: the widest object the open hand can close on
RELEASE_OPENING = 0.006  # m per finger the hand opens to let go of an object
#: How far from the base (horizontally, m) a path passes at the least
#: where it crosses in front of the arm (see ``Panda._move``).
VIA_RADIUS = 0.48
#: The hand's yaw minus the arm's azimuth at which the wrist (joint 7) is
#: mid-range, the hand pointing down (see ``Panda.hand_yaw``).
WRIST_NEUTRAL = math.pi / 4
#: The hand's collision boxes with the hand pointing down (measured from the
#: URDF): the hand is 21 cm long along the direction the fingers close in and
#: 7 cm wide across it; each finger's outer face is 3 cm beyond its inner
#: one, and each finger is 3 cm wide across; the wrist (link 7) spans some
#: 19 cm, from 10 cm above the TCP.  What a layout must keep clear (see
#: ``owl2pddl.sim.clearance``).
HAND_HALF_LENGTH = 0.107
HAND_HALF_WIDTH = 0.036
FINGER_DEPTH = 0.03
FINGER_HALF_WIDTH = 0.015
WRIST_ABOVE_TCP = 0.1
WRIST_HALF = 0.095


@dataclass(frozen=True)
class ArmOptions:
    """How the arm moves.  With the defaults a pick or a place takes some
    500 to 900 simulation steps (2 to 4 s of simulated time at 240 Hz)."""

    waypoint_spacing: float = 0.05   # m between Cartesian waypoints
    max_steps_per_waypoint: int = 200
    joint_tolerance: float = 3e-3    # rad: a waypoint counts as reached
    reach_tolerance: float = 0.01    # m: TCP error allowed at a target
    ik_iterations: int = 100
    gripper_steps: int = 40
    grip_force: float = 40.0
    grasp_margin: float = 0.012      # m per side, the pre-grasp opening beyond the object
    clearance: float = 0.06          # m over the tallest thing on the way
    release_gap: float = 0.004       # m the object falls when released
    constraint_force: float = 300.0  # N the grasp constraint may exert
    position_gain: float = 0.08


@dataclass(frozen=True)
class Motion:
    """What a primitive did: ``ok``, or a stable ``code`` and a sentence."""

    ok: bool
    code: str = ""
    message: str = ""
    phase: str = ""
    details: Mapping[str, Any] = field(default_factory=dict, compare=False, hash=False)


OK = Motion(True)

#: Called at the start of every phase with the phase name and the arm;
#: fault tests use it to take a grasp away mid-action.
PhaseHook = Callable[[str, "Panda"], None]
#: Called after every simulation step (a recorder grabs frames from it).
StepHook = Callable[["Panda"], None]


class Panda:
    """One Panda arm in a pybullet client.  It owns its body, its grasp
    constraint and a count of the simulation steps it ran."""

    def __init__(self, client: int, base_position: Sequence[float], base_yaw: float = 0.0,
                 options: ArmOptions = ArmOptions(),
                 on_phase: Optional[PhaseHook] = None, on_step: Optional[StepHook] = None):
        import pybullet as p
        import pybullet_data

        self._p = p
        self.client = client
        self.options = options
        self.on_phase = on_phase
        self.on_step = on_step
        self.steps = 0
        self.held: Optional[int] = None
        self._constraint: Optional[int] = None
        self._hang = 0.0  # TCP z minus the held object's bottom z
        self._grip = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))  # the object in the TCP frame
        self._solved: list = []  # (target, yaw, joints) of recent good IK solutions
        self._base_yaw = base_yaw
        self._base_xy = (float(base_position[0]), float(base_position[1]))
        urdf = f"{pybullet_data.getDataPath()}/franka_panda/panda.urdf"
        orn = p.getQuaternionFromEuler((0.0, 0.0, base_yaw))
        self.body = p.loadURDF(urdf, tuple(base_position), orn, useFixedBase=True,
                               physicsClientId=client)
        for j, q in zip(ARM_JOINTS, REST):
            p.resetJointState(self.body, j, q, physicsClientId=client)
        for j in FINGER_JOINTS:
            p.resetJointState(self.body, j, FINGER_OPEN, physicsClientId=client)
            p.changeDynamics(self.body, j, lateralFriction=1.0, physicsClientId=client)
        self._hold_joints(REST)
        self._set_fingers(FINGER_OPEN)

    # -- reading the arm ------------------------------------------------
    def tcp(self) -> tuple[tuple[float, float, float], tuple[float, float, float, float]]:
        state = self._p.getLinkState(self.body, TCP_LINK, computeForwardKinematics=True,
                                     physicsClientId=self.client)
        return tuple(state[4]), tuple(state[5])

    def is_holding(self, body: int) -> bool:
        """True when ``body`` is attached to the hand and still where the
        attachment holds it (within 2 cm): a grasp that slipped is no hold."""
        if self.held != body or self._constraint is None:
            return False
        p, c = self._p, self.client
        pos, _ = p.getBasePositionAndOrientation(body, physicsClientId=c)
        tcp_pos, tcp_orn = self.tcp()
        expected, _ = p.multiplyTransforms(tcp_pos, tcp_orn, *self._grip, physicsClientId=c)
        return math.dist(pos, expected) < 0.02

    # -- primitives -------------------------------------------------------
    def pick(self, body: int, grasp: "Grasp", travel_z: float) -> Motion:
        """Approach, descend, grasp and lift ``body`` at ``grasp``;
        ``travel_z`` is the height every object on the way stays under."""
        if self.held is not None:
            return Motion(False, "hand-full", "the hand already holds an object", "approach")
        x, y, grasp_z = grasp.position
        yaw, width = grasp.yaw, grasp.width
        above = (x, y, self.approach_z(grasp.top, travel_z))
        opening = min(FINGER_OPEN, width / 2 + self.options.grasp_margin)
        for phase, step in (("approach", lambda: _chain(lambda: self._open_to(opening),
                                                        lambda: self._move(above, yaw))),
                            ("descend", lambda: self._move((x, y, grasp_z), yaw)),
                            ("grasp", lambda: self._grasp(body)),
                            ("lift", lambda: self._move(above, yaw))):
            self._phase(phase)
            motion = step()
            if not motion.ok:
                return _in_phase(motion, phase)
        if not self.is_holding(body):
            return Motion(False, "dropped", "the object was not in the hand after the lift", "lift")
        return OK

    def place(self, target_xy: Sequence[float], support_z: float, travel_z: float,
              drop: float = 0.0, yaw: Optional[float] = None) -> Motion:
        """Carry the held object's centre over ``target_xy`` at travel
        height (turning the hand to ``yaw`` there, if given), lower it until
        its bottom is just above ``support_z`` (and ``drop`` more), release,
        retreat."""
        if self.held is None:
            return Motion(False, "hand-empty", "the hand holds nothing to place", "move")
        body, now = self.held, self.yaw()
        yaw = now if yaw is None else yaw
        x, y = self.tcp_for(target_xy, yaw)
        carry_z = self.carry_z(support_z, travel_z)
        here = (*self.tcp()[0][:2], carry_z)
        over = (x, y, carry_z)
        down = (x, y, self.release_height(support_z) + drop)
        for phase, step in (("move", lambda: _chain(lambda: self._move(here, now),
                                                    lambda: self._move(here, yaw),
                                                    lambda: self._move(over, yaw))),
                            ("descend", lambda: self._move(down, yaw)),
                            ("release", lambda: self.release()),
                            ("retreat", lambda: self._move(over, yaw))):
            self._phase(phase)
            if phase in ("descend", "release") and not self.is_holding(body):
                return Motion(False, "dropped", "the object left the hand before it was set down",
                              phase)
            motion = step()
            if not motion.ok:
                return _in_phase(motion, phase)
        return OK

    def release(self) -> Motion:
        """Remove the grasp constraint and open each finger ``RELEASE_OPENING``
        wider than it holds the object: enough to let go, and no wider, so
        the fingers do not push a neighbour set down beside it (the hand
        opens as it needs at the next approach)."""
        if self._constraint is not None:
            self._p.removeConstraint(self._constraint, physicsClientId=self.client)
        now = [s[0] for s in self._p.getJointStates(self.body, FINGER_JOINTS,
                                                     physicsClientId=self.client)]
        self._constraint, self.held, self._hang = None, None, 0.0
        self._set_fingers(min(FINGER_OPEN, max(now) + RELEASE_OPENING))
        self._run(self.options.gripper_steps)
        return OK

    def drop(self) -> None:
        """Lose the grasp as a slipping object would: the constraint goes and
        the fingers open at once (no steps are run)."""
        if self._constraint is not None:
            self._p.removeConstraint(self._constraint, physicsClientId=self.client)
        self._constraint, self.held, self._hang = None, None, 0.0
        self._set_fingers(FINGER_OPEN)

    def pass_through(self, body: int) -> None:
        """Let the arm pass through ``body`` (a Hanoi peg: the hand model has
        no slot for a rod, so it would otherwise land on the rod's top)."""
        for link in range(-1, self._p.getNumJoints(self.body, physicsClientId=self.client)):
            self._p.setCollisionFilterPair(self.body, body, link, -1, 0,
                                           physicsClientId=self.client)

    def check_pose(self, target: Sequence[float], yaw: float, obstacles: Sequence[int],
                   margin: float = 0.001, grasped: Optional[int] = None,
                   finger_margin: Optional[float] = None) -> str:
        """``""`` when the hand can be at ``target`` with ``yaw`` and the arm
        (and the object it holds, carried along) stays ``margin`` away from
        every body in ``obstacles`` (the fingers ``finger_margin``, default
        ``margin``: room to open them there), and only the fingers come near
        ``grasped`` (the object about to be grasped); else ``"unreachable"``
        or ``"collision"``.  Nothing moves: the arm and the held object are
        put back exactly as they were."""
        p, c = self._p, self.client
        q, error = self._solve(target, yaw)
        if error > self.options.reach_tolerance:
            return "unreachable"
        saved = [p.getJointState(self.body, j, physicsClientId=c)[:2] for j in ARM_JOINTS]
        held_pose = None
        if self.held is not None:
            held_pose = p.getBasePositionAndOrientation(self.held, physicsClientId=c)
            held_speed = p.getBaseVelocity(self.held, physicsClientId=c)
        try:
            for j, v in zip(ARM_JOINTS, q):
                p.resetJointState(self.body, j, v, physicsClientId=c)
            # Every link but the base, which stands on the table.
            movers = [(self.body, link) for link in
                      range(p.getNumJoints(self.body, physicsClientId=c))]
            if held_pose is not None:
                tcp_pos, tcp_orn = self.tcp()
                pos, orn = p.multiplyTransforms(tcp_pos, tcp_orn, *self._grip, physicsClientId=c)
                p.resetBasePositionAndOrientation(self.held, pos, orn, physicsClientId=c)
                movers.append((self.held, -1))
            skip = {self.body, self.held}
            fingers = margin if finger_margin is None else finger_margin
            touching = any(p.getClosestPoints(
                               body, o, fingers if body == self.body and link in FINGER_JOINTS
                               else margin, linkIndexA=link, physicsClientId=c)
                           for body, link in movers for o in obstacles if o not in skip)
            if grasped is not None and not touching:
                touching = any(p.getClosestPoints(self.body, grasped, margin, linkIndexA=link,
                                                  physicsClientId=c)
                               for link in range(p.getNumJoints(self.body, physicsClientId=c))
                               if link not in FINGER_JOINTS)
            return "collision" if touching else ""
        finally:
            for j, (pos, vel) in zip(ARM_JOINTS, saved):
                p.resetJointState(self.body, j, pos, vel, physicsClientId=c)
            if held_pose is not None:
                p.resetBasePositionAndOrientation(self.held, *held_pose, physicsClientId=c)
                p.resetBaseVelocity(self.held, *held_speed, physicsClientId=c)

    def tcp_for(self, object_xy: Sequence[float], yaw: Optional[float] = None) -> tuple[float, float]:
        """Where the TCP goes (x, y) for the held object's centre to be at
        ``object_xy`` once the hand is turned to ``yaw`` (default: as it is);
        the object turns with the hand about the TCP."""
        (tx, ty, _), _ = self.tcp()
        obj, _ = self._p.getBasePositionAndOrientation(self.held, physicsClientId=self.client)
        turn = 0.0 if yaw is None else yaw - self.yaw()
        dx, dy = obj[0] - tx, obj[1] - ty
        c, s = math.cos(turn), math.sin(turn)
        return (object_xy[0] - (c * dx - s * dy), object_xy[1] - (s * dx + c * dy))

    def approach_z(self, top: float, travel_z: float) -> float:
        """The TCP height above an object whose top is ``top`` before the
        hand comes down on it (and after it lifts it)."""
        return max(travel_z + self.options.clearance + TIP_BELOW_TCP, top + 0.08)

    def carry_z(self, support_z: float, travel_z: float) -> float:
        """The TCP height the held object travels at."""
        return max(travel_z + self.options.clearance, support_z + 0.05) + self._hang

    def back_off(self, z: float) -> Motion:
        """Open the hand and rise straight up to ``z`` (after a failed
        approach, before another)."""
        self._open_to(FINGER_OPEN)
        (x, y, _), _ = self.tcp()
        return self._move((x, y, z), self.yaw())

    def hand_yaw(self, yaw: float, at: Optional[Sequence[float]] = None) -> float:
        """Of ``yaw`` and ``yaw`` + pi (the same grip: the hand is symmetric
        under a half turn), the one that keeps the wrist joint (joint 7)
        nearest the middle of its range for a hand at ``at`` (x, y).

        With the hand pointing down, joint 7 sits at about pi/4 minus the
        hand's yaw measured from the arm's azimuth (the direction from the
        base to ``at``; without ``at``, the base's heading), so the yaw
        ``WRIST_NEUTRAL`` from the azimuth leaves it a quarter turn and more
        either way.  Measured from the heading instead, a target well to one
        side could ask for a yaw past the joint's limit."""
        if at is None:
            aim = self._base_yaw
        else:
            aim = math.atan2(at[1] - self._base_xy[1], at[0] - self._base_xy[0])
        wrap = lambda a: (a + math.pi) % (2 * math.pi) - math.pi  # noqa: E731
        return min((wrap(yaw), wrap(yaw + math.pi)),
                   key=lambda y: (abs(wrap(y - aim - WRIST_NEUTRAL)), y))

    def reachable(self, target: Sequence[float], yaw: float) -> bool:
        return self._solve(target, yaw)[1] <= self.options.reach_tolerance

    def release_height(self, support_z: float) -> float:
        """The TCP height at which the held object's bottom is just above
        ``support_z``."""
        return support_z + self.options.release_gap + self._hang

    def yaw(self) -> float:
        """The hand's yaw: the heading of its x axis (the hand points down)."""
        x, y, z, w = self.tcp()[1]
        return math.atan2(2 * (x * y + z * w), 1 - 2 * (y * y + z * z))

    def settle(self, steps: int) -> None:
        """Let the world run with the arm holding still."""
        self._run(steps)

    # -- motion -------------------------------------------------------------
    def _move(self, target: Sequence[float], yaw: float) -> Motion:
        """Go to ``target``: in a straight line, or, where that line would
        pass close in front of the base (from one side of the arm to the
        other), through a point on the arc at a comfortable distance: close
        to its base the arm folds up, and a straight path there swings its
        links low and fast."""
        via = self._via(self.tcp()[0], target)
        # A point the hand cannot reach with this yaw (the wrist at its
        # limit there) is no detour: then the straight path it is.
        if via is not None and self.reachable(via, yaw):
            return _chain(lambda: self._straight(via, yaw), lambda: self._straight(target, yaw))
        return self._straight(target, yaw)

    def _via(self, start: Sequence[float], end: Sequence[float]) -> Optional[tuple]:
        """The point to pass through on the way from ``start`` to ``end``,
        or ``None`` when the straight line keeps ``VIA_RADIUS`` from the base
        (horizontally) or comes no closer than its ends do."""
        bx, by = self._base_xy
        sx, sy, ex, ey = start[0] - bx, start[1] - by, end[0] - bx, end[1] - by
        dx, dy = ex - sx, ey - sy
        length2 = dx * dx + dy * dy
        if length2 < 1e-6:
            return None
        t = min(1.0, max(0.0, -(sx * dx + sy * dy) / length2))
        cx, cy = sx + t * dx, sy + t * dy
        near = math.hypot(cx, cy)
        ends = min(math.hypot(sx, sy), math.hypot(ex, ey))
        if not 0.05 < t < 0.95 or near >= VIA_RADIUS or near > ends - 0.03 or near < 1e-6:
            return None
        scale = VIA_RADIUS / near
        z = max(start[2], end[2])
        return (bx + cx * scale, by + cy * scale, z)

    def _straight(self, target: Sequence[float], yaw: float) -> Motion:
        """Follow a straight TCP path to ``target`` through waypoints; refuse
        before moving when the target itself has no IK solution close enough."""
        q_goal, error = self._solve(target, yaw)
        if error > self.options.reach_tolerance:
            return Motion(False, "unreachable",
                          f"no arm pose puts the hand within {self.options.reach_tolerance * 100:.0f} cm "
                          f"of ({target[0]:.3f}, {target[1]:.3f}, {target[2]:.3f}); the best is "
                          f"{error * 100:.1f} cm off",
                          details={"target": [round(v, 4) for v in target], "error": round(error, 4)})
        start, _ = self.tcp()
        n = max(1, math.ceil(math.dist(start, target) / self.options.waypoint_spacing))
        for i in range(1, n + 1):
            # Each waypoint is solved from where the arm now is, so that the
            # joints move little between waypoints; the goal's own solution
            # (found from where the arm started) may lie on another branch
            # and is used only when that fails.
            point = tuple(s + (t - s) * i / n for s, t in zip(start, target))
            q, err = self._solve(point, yaw)
            if i == n and err > self.options.reach_tolerance:
                q = q_goal
            self._follow(q)
        error = math.dist(self.tcp()[0], target)
        if error > self.options.reach_tolerance:
            return Motion(False, "unreachable",
                          f"the hand stopped {error * 100:.1f} cm short of its target",
                          details={"target": [round(v, 4) for v in target], "error": round(error, 4)})
        return OK

    def _solve(self, target: Sequence[float], yaw: float) -> tuple[tuple[float, ...], float]:
        """IK for the hand pointing down at ``target`` with ``yaw``: solved
        from the arm's present pose, refined from its own answer, and again
        from the rest pose turned towards the target when that is not close
        enough (pybullet's IK is local).  Returns the joint angles and their
        error: the TCP's distance from ``target`` plus 2 cm per radian the
        hand is turned away from pointing down at ``yaw``.  The arm's joints
        are put back exactly as they were."""
        p, c = self._p, self.client
        saved = [p.getJointState(self.body, j, physicsClientId=c)[:2] for j in ARM_JOINTS]
        orn = p.getQuaternionFromEuler((math.pi, 0.0, yaw))
        ranges = tuple(u - lo for lo, u in zip(LOWER, UPPER))
        base, base_orn = p.getBasePositionAndOrientation(self.body, physicsClientId=c)
        aim = math.atan2(target[1] - base[1], target[0] - base[0]) \
            - p.getEulerFromQuaternion(base_orn)[2]
        aim = (aim + math.pi) % (2 * math.pi) - math.pi
        seeds = [tuple(s[0] for s in saved)]
        near = min(self._solved, default=None,
                   key=lambda m: math.dist(m[0], target) + 0.05 * abs(math.sin(m[1] - yaw)))
        if near is not None and math.dist(near[0], target) < 0.03:
            seeds.append(near[2])
        seeds.append((aim,) + REST[1:])
        best, best_error = seeds[0], math.inf
        for seed in seeds:
            for j, v in zip(ARM_JOINTS, seed):
                p.resetJointState(self.body, j, v, physicsClientId=c)
            for _ in range(3):
                q = p.calculateInverseKinematics(
                    self.body, TCP_LINK, tuple(target), orn, lowerLimits=LOWER, upperLimits=UPPER,
                    jointRanges=ranges, restPoses=REST, maxNumIterations=self.options.ik_iterations,
                    residualThreshold=1e-5, physicsClientId=c)[:len(ARM_JOINTS)]
                q = tuple(min(max(v, lo), hi) for v, lo, hi in zip(q, LOWER, UPPER))
                for j, v in zip(ARM_JOINTS, q):
                    p.resetJointState(self.body, j, v, physicsClientId=c)
                pos, now = self.tcp()
                turn = 2 * math.acos(min(1.0, abs(sum(a * b for a, b in zip(now, orn)))))
                error = math.dist(pos, target) + 0.02 * turn
                if error < best_error:
                    best, best_error = q, error
                if error < 1e-3:
                    break
            if best_error < self.options.reach_tolerance / 2:
                break
        for j, (pos, vel) in zip(ARM_JOINTS, saved):
            p.resetJointState(self.body, j, pos, vel, physicsClientId=c)
        if best_error <= self.options.reach_tolerance:
            # Remembered as a seed: a later solve near here (the same
            # target, checked earlier from elsewhere) starts from it.
            self._solved = (self._solved + [(tuple(target), yaw, best)])[-64:]
        return best, best_error

    def _follow(self, q: Sequence[float]) -> None:
        self._hold_joints(q)
        p, c = self._p, self.client
        for _ in range(self.options.max_steps_per_waypoint):
            self._run(1)
            now = [s[0] for s in p.getJointStates(self.body, ARM_JOINTS, physicsClientId=c)]
            if max(abs(a - b) for a, b in zip(now, q)) < self.options.joint_tolerance:
                return

    def _grasp(self, body: int) -> Motion:
        """Close the fingers; attach ``body`` as soon as both fingers touch
        it, holding them where they are (so a round rim is not squeezed out
        sideways); if they close without both touching it, attach nothing."""
        p, c = self._p, self.client
        self._set_fingers(0.0)
        touching = False
        for _ in range(self.options.gripper_steps * 2):
            self._run(1)
            touching = all(p.getContactPoints(self.body, body, j, -1, physicsClientId=c)
                           for j in FINGER_JOINTS)
            if touching:
                break
        if touching:
            now = [s[0] for s in p.getJointStates(self.body, FINGER_JOINTS, physicsClientId=c)]
            self._set_fingers(max(min(now) - 0.002, 0.0))
        if not touching:
            self._set_fingers(FINGER_OPEN)
            self._run(self.options.gripper_steps)
            return Motion(False, "grasp-missed", "the fingers closed without the object between them")
        tcp_pos, tcp_orn = self.tcp()
        pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=c)
        inv_pos, inv_orn = p.invertTransform(tcp_pos, tcp_orn)
        rel_pos, rel_orn = p.multiplyTransforms(inv_pos, inv_orn, pos, orn)
        self._constraint = p.createConstraint(
            self.body, TCP_LINK, body, -1, p.JOINT_FIXED, (0, 0, 0), rel_pos, (0, 0, 0),
            rel_orn, (0, 0, 0, 1), physicsClientId=c)
        p.changeConstraint(self._constraint, maxForce=self.options.constraint_force,
                           physicsClientId=c)
        self.held = body
        self._grip = (rel_pos, rel_orn)
        self._hang = tcp_pos[2] - p.getAABB(body, -1, physicsClientId=c)[0][2]
        return OK

    def _open_to(self, opening: float) -> Motion:
        self._set_fingers(opening)
        self._run(self.options.gripper_steps // 2)
        return OK

    def _hold_joints(self, q: Sequence[float]) -> None:
        self._p.setJointMotorControlArray(
            self.body, ARM_JOINTS, self._p.POSITION_CONTROL, targetPositions=tuple(q),
            forces=ARM_FORCES, positionGains=(self.options.position_gain,) * len(ARM_JOINTS),
            physicsClientId=self.client)

    def _set_fingers(self, opening: float) -> None:
        self._p.setJointMotorControlArray(
            self.body, FINGER_JOINTS, self._p.POSITION_CONTROL, targetPositions=(opening,) * 2,
            forces=(self.options.grip_force,) * 2, physicsClientId=self.client)

    def _run(self, steps: int) -> None:
        for _ in range(steps):
            self._p.stepSimulation(physicsClientId=self.client)
            self.steps += 1
            if self.on_step is not None:
                self.on_step(self)

    def _phase(self, phase: str) -> None:
        if self.on_phase is not None:
            self.on_phase(phase, self)


def _chain(*steps: Callable[[], Motion]) -> Motion:
    """Run ``steps`` in order up to the first that fails."""
    for step in steps:
        motion = step()
        if not motion.ok:
            return motion
    return OK


def _in_phase(motion: Motion, phase: str) -> Motion:
    return Motion(motion.ok, motion.code, motion.message, motion.phase or phase, motion.details)
