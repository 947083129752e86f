"""A pybullet world built from a :class:`~owl2pddl.sim.spec.SceneSpec`.

    SceneSpec --build_world--> World (DIRECT client, name -> body id)
    World --settle--> resting poses --snapshot--> name -> Pose (with AABBs)

The world runs headless (``pybullet.DIRECT``), with a fixed time step and
deterministic contact ordering, so the same spec settles to the same poses
bit for bit.  Each world owns its own client: close it (or use ``with``)
when done.  Later stages (the executor) add bodies of their own through
``world.client`` and register them in ``world.bodies``.

pybullet is imported inside the functions, never at module level.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Optional

from . import catalogue
from .spec import Body, Quat, SceneSpec, Vec3

TIME_STEP = 1.0 / 240.0
GRAVITY = -9.81
#: Steps to settle a freshly built scene, and how still "settled" is (m/s).
SETTLE_STEPS = 360
STILL = 1e-3
TABLE = "table"


@dataclass(frozen=True)
class Pose:
    """A body's read-back state: centre, orientation and world AABB."""

    position: Vec3
    orientation: Quat
    lo: Vec3
    hi: Vec3

    @property
    def centre(self) -> Vec3:
        return tuple((a + b) / 2 for a, b in zip(self.lo, self.hi))


class World:
    """A built scene: the pybullet client id, the body id of every named
    body (``"table"`` included), and the spec it was built from."""

    def __init__(self, client: int, bodies: dict[str, int], spec: SceneSpec):
        self.client = client
        self.bodies = bodies
        self.spec = spec

    def __enter__(self) -> "World":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        import pybullet as p

        if self.client is not None and p.isConnected(self.client):
            p.disconnect(self.client)
        self.client = None

    def step(self, steps: int = 1) -> None:
        import pybullet as p

        for _ in range(steps):
            p.stepSimulation(physicsClientId=self.client)

    def settle(self, steps: int = SETTLE_STEPS, still: float = STILL) -> bool:
        """Step until every movable body is still (or ``steps`` ran out);
        true when the scene came to rest."""
        for _ in range(0, steps, 24):
            self.step(24)
            if self.max_speed() < still:
                return True
        return self.max_speed() < still

    def max_speed(self) -> float:
        import pybullet as p

        fastest = 0.0
        for body in self.spec.objects:
            linear, angular = p.getBaseVelocity(self.bodies[body.name], physicsClientId=self.client)
            fastest = max(fastest, max(abs(v) for v in linear),
                          max(abs(w) for w in angular) * 0.05)
        return fastest

    def pose(self, name: str) -> Pose:
        import pybullet as p

        body = self.bodies[name]
        position, orientation = p.getBasePositionAndOrientation(body, physicsClientId=self.client)
        lo, hi = p.getAABB(body, physicsClientId=self.client)
        return Pose(tuple(position), tuple(orientation), tuple(lo), tuple(hi))

    def snapshot(self) -> dict[str, Pose]:
        """Every named body's pose, by name (regions have none)."""
        return {name: self.pose(name) for name in sorted(self.bodies)}

    def settled_spec(self) -> SceneSpec:
        """The spec with the objects where they now are."""
        poses = {o.name: self.pose(o.name) for o in self.spec.objects}
        return self.spec.moved({name: (pose.position, pose.orientation) for name, pose in poses.items()})


def build_world(spec: SceneSpec) -> World:
    """A fresh DIRECT client holding the table and every body of ``spec``."""
    from .bullet import pybullet

    p = pybullet()

    client = p.connect(p.DIRECT)
    try:
        p.resetSimulation(physicsClientId=client)
        p.setPhysicsEngineParameter(fixedTimeStep=TIME_STEP, numSolverIterations=50,
                                    deterministicOverlappingPairs=1, physicsClientId=client)
        p.setGravity(0, 0, GRAVITY, physicsClientId=client)
        bodies = {TABLE: _table(client)}
        for body in spec.bodies():
            if body.shape != "region":
                bodies[body.name] = _make_body(client, body)
        _let_rods_through_rings(client, spec, bodies)
        return World(client, bodies, spec)
    except BaseException:
        p.disconnect(client)
        raise


def _table(client: int) -> int:
    cx, cy = catalogue.TABLE_CENTRE
    sx, sy, sz = catalogue.TABLE_SIZE
    table = Body(TABLE, TABLE, "box", (sx, sy, sz), (cx, cy, -sz / 2))
    return _create(client, table, _parts(table), catalogue.TABLE_COLOUR)


def _make_body(client: int, body: Body) -> int:
    import pybullet as p

    colour = catalogue.PALETTE[body.colour] if body.colour else (0.8, 0.8, 0.8)
    uid = _create(client, body, _parts(body), colour)
    round_ = body.shape in ("sphere", "cylinder", "capsule", "ring")
    p.changeDynamics(uid, -1, lateralFriction=0.9, restitution=0.0,
                     rollingFriction=0.002 if round_ else 0.0,
                     spinningFriction=0.002 if round_ else 0.0,
                     linearDamping=0.04, angularDamping=0.1, physicsClientId=client)
    return uid


#: A part of a body: (geometry, dimensions, offset from the body centre).
Part = tuple[str, tuple[float, ...], Vec3]


def _parts(body: Body) -> list[Part]:
    """The primitives a body is made of, offsets relative to its centre."""
    sx, sy, sz = body.size
    if body.shape == "box":
        return [("box", (sx / 2, sy / 2, sz / 2), (0.0, 0.0, 0.0))]
    if body.shape == "sphere":
        return [("sphere", (sx / 2,), (0.0, 0.0, 0.0))]
    if body.shape in ("cylinder", "ring", "rod"):
        return [("cylinder", (sx / 2, sz), (0.0, 0.0, 0.0))]
    if body.shape == "capsule":
        return [("capsule", (sx / 2, sz - sx), (0.0, 0.0, 0.0))]
    if body.shape == "open-box":
        return _open_box(sx, sy, sz, catalogue.WALL)
    if body.shape == "shelf":
        return _shelf(sx, sy, sz, catalogue.SHELF_BOARD)
    raise ValueError(f"{body.name}: a {body.shape} has no parts")


def _open_box(sx: float, sy: float, sz: float, t: float) -> list[Part]:
    """A floor and four walls, all inside the ``sx`` x ``sy`` x ``sz`` box."""
    wall_h = (sz - t) / 2
    z = t / 2
    return [("box", (sx / 2, sy / 2, t / 2), (0.0, 0.0, -sz / 2 + t / 2)),
            ("box", (t / 2, sy / 2, wall_h), (sx / 2 - t / 2, 0.0, z)),
            ("box", (t / 2, sy / 2, wall_h), (-sx / 2 + t / 2, 0.0, z)),
            ("box", (sx / 2 - t, t / 2, wall_h), (0.0, sy / 2 - t / 2, z)),
            ("box", (sx / 2 - t, t / 2, wall_h), (0.0, -sy / 2 + t / 2, z))]


def _shelf(sx: float, sy: float, sz: float, board: float) -> list[Part]:
    """A board whose top is the body's top, on four legs down to its bottom."""
    leg = 0.015
    leg_h = (sz - board) / 2
    legs = [("box", (leg / 2, leg / 2, leg_h), (x * (sx / 2 - leg), y * (sy / 2 - leg), -board / 2))
            for x in (-1, 1) for y in (-1, 1)]
    return [("box", (sx / 2, sy / 2, board / 2), (0.0, 0.0, sz / 2 - board / 2)), *legs]


def _create(client: int, body: Body, parts: list[Part], rgb) -> int:
    import pybullet as p

    geoms = {"box": p.GEOM_BOX, "sphere": p.GEOM_SPHERE, "cylinder": p.GEOM_CYLINDER,
             "capsule": p.GEOM_CAPSULE}
    if len(parts) == 1:
        kind, dims, _ = parts[0]
        collision = p.createCollisionShape(geoms[kind], physicsClientId=client, **_dims(kind, dims, False))
        visual = p.createVisualShape(geoms[kind], rgbaColor=[*rgb, 1.0], physicsClientId=client,
                                     **_dims(kind, dims, True))
    else:
        kinds = [geoms[k] for k, _, _ in parts]
        halves = [list(d) for _, d, _ in parts]
        offsets = [list(o) for _, _, o in parts]
        collision = p.createCollisionShapeArray(shapeTypes=kinds, halfExtents=halves,
                                                collisionFramePositions=offsets, physicsClientId=client)
        visual = p.createVisualShapeArray(shapeTypes=kinds, halfExtents=halves,
                                          visualFramePositions=offsets, physicsClientId=client)
    uid = p.createMultiBody(baseMass=body.mass, baseCollisionShapeIndex=collision,
                            baseVisualShapeIndex=visual, basePosition=list(body.position),
                            baseOrientation=list(body.orientation), physicsClientId=client)
    if len(parts) > 1:
        p.changeVisualShape(uid, -1, rgbaColor=[*rgb, 1.0], physicsClientId=client)
    return uid


def _dims(kind: str, dims: tuple[float, ...], visual: bool) -> dict:
    if kind == "box":
        return {"halfExtents": list(dims)}
    if kind == "sphere":
        return {"radius": dims[0]}
    # pybullet spells a cylinder's or capsule's length "height" for collision
    # shapes and "length" for visual ones.
    return {"radius": dims[0], ("length" if visual else "height"): dims[1]}


def _let_rods_through_rings(client: int, spec: SceneSpec, bodies: Mapping[str, int]) -> None:
    """A ring (a disk with a hole) is threaded on rods (pegs): the two never
    collide, so a disk slides down its peg and rests on what lies below."""
    import pybullet as p

    rods = [b.name for b in spec.bodies() if b.shape == "rod"]
    rings = [b.name for b in spec.bodies() if b.shape == "ring"]
    for rod in rods:
        for ring in rings:
            p.setCollisionFilterPair(bodies[rod], bodies[ring], -1, -1, 0, physicsClientId=client)


def body_names(world: World, ids: Optional[set[int]] = None) -> dict[int, str]:
    """Body id -> name (the inverse of ``world.bodies``), optionally only
    for ``ids``: what a segmentation mask's values mean."""
    return {uid: name for name, uid in world.bodies.items() if ids is None or uid in ids}
