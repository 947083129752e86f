"""Plan execution with the Panda arm: plans reach their goals in generated
scenes, faults are failures (never successes), runs repeat exactly, and the
motion of a step comes from the action's effects."""
from __future__ import annotations

import dataclasses

import pytest

pytest.importorskip("pybullet")

from owl2pddl import ir  # noqa: E402
from owl2pddl.kb.grounding import parse_grounding  # noqa: E402
from owl2pddl.pddl.parser import parse_domain, parse_problem  # noqa: E402
from owl2pddl.plan import PlanStep  # noqa: E402
from owl2pddl.sim.execute import execute_plan, kb_grounding  # noqa: E402
from owl2pddl.sim.goal import goal_holds  # noqa: E402
from owl2pddl.sim.mount import mount_arm  # noqa: E402
from owl2pddl.sim.primitives import GroundAtom, ground_action, primitive_for  # noqa: E402
from owl2pddl.sim.scene import generate  # noqa: E402
from owl2pddl.sim.spec import Body, SceneSpec  # noqa: E402
from owl2pddl.sim.truth import kb_domain  # noqa: E402
from owl2pddl.sim.world import build_world  # noqa: E402

EDGE = 0.045


def steps(*lines: str) -> tuple[PlanStep, ...]:
    return tuple(PlanStep(line.split()[0], tuple(line.split()[1:])) for line in lines)


def with_goal(problem: ir.Problem, *atoms: str) -> ir.Problem:
    """``problem`` with the goal the test's plan is written for."""
    goal = tuple(ir.Atom(a.split()[0], tuple(ir.Const(x) for x in a.split()[1:])) for a in atoms)
    return dataclasses.replace(problem, goal=ir.And(goal))


def scene_problem(domain_id: str, variant: str, seed: int, objects: int):
    scene = generate(domain_id, variant, seed, objects)
    domain = kb_domain(domain_id)
    return scene, domain, parse_problem(scene.problem_text, f"{scene.name}.pddl", domain)


def facts_of(problem: ir.Problem, predicate: str) -> list[tuple[str, ...]]:
    return [tuple(t.name for t in a.args) for a in problem.init
            if isinstance(a, ir.Atom) and a.predicate == predicate]


# ---------------------------------------------------------------------------
# Hand-written plans on generated scenes


def test_blocksworld_scene_tower_is_built():
    scene, domain, problem = scene_problem("blocksworld", "plain", 1, 3)
    a, b, c = sorted(o.name for o in scene.spec.objects)
    plan = steps(f"pick-up arm {a}", f"stack arm {a} {b}", f"pick-up arm {c}", f"stack arm {c} {a}")
    goal = with_goal(problem, f"on {a} {b}", f"on {c} {a}")
    with build_world(scene.spec) as world:
        result = execute_plan(world, domain, plan, problem=goal,
                              grounding=kb_grounding("blocksworld"))
    assert result.ok, result.reasons
    assert [o.primitive for o in result.outcomes] == ["pick", "place", "pick", "place"]
    assert {f"(on {a} {b})", f"(on {c} {a})", f"(ontable {b})", f"(clear {c})",
            "(handempty arm)"} <= set(result.facts)


def test_hanoi_scene_tower_moves_to_another_peg():
    scene, domain, problem = scene_problem("hanoi", "plain", 2, 3)
    src = next(x for d, x in facts_of(problem, "on") if d == "d3")
    aux, dst = [p.name for p in scene.spec.fixtures if p.name != src][:2]
    plan = steps(f"move d1 d2 {dst}", f"move d2 d3 {aux}", f"move d1 {dst} d2",
                 f"move d3 {src} {dst}", f"move d1 d2 {src}", f"move d2 {aux} d3",
                 f"move d1 {src} d2")
    goal = with_goal(problem, f"on d3 {dst}", "on d2 d3", "on d1 d2")
    with build_world(scene.spec) as world:
        result = execute_plan(world, domain, plan, problem=goal, grounding=kb_grounding("hanoi"))
    assert result.ok, result.reasons
    assert all(o.primitive == "move" for o in result.outcomes)
    assert {f"(clear {src})", f"(clear {aux})", "(clear d1)"} <= set(result.facts)


def test_object_arrangement_scene_item_goes_in_and_comes_out():
    scene, domain, problem = scene_problem("object-arrangement", "plain", 3, 2)
    item, area = sorted(facts_of(problem, "on"))[0]
    container = next(f.name for f in scene.spec.fixtures if f.shape == "open-box")
    other = next(f.name for f in scene.spec.fixtures if f.shape == "region" and f.name != area)
    plan = steps(f"pick arm1 {item} {area}", f"put-in arm1 {item} {container}",
                 f"take-out arm1 {item} {container}", f"place arm1 {item} {other}")
    midway = with_goal(problem, f"in {item} {container}")
    final = with_goal(problem, f"on {item} {other}")
    grounding = kb_grounding("object-arrangement")
    with build_world(scene.spec) as world:
        arm = mount_arm(world, focus=[item, area, container, other])
        first = execute_plan(world, domain, plan[:2], problem=midway, grounding=grounding, arm=arm)
        assert first.ok, first.reasons
        second = execute_plan(world, domain, plan[2:], problem=final, grounding=grounding, arm=arm)
    assert second.ok, second.reasons
    assert [o.primitive for o in first.outcomes + second.outcomes] == ["pick", "place"] * 2
    assert f"(in {item} {container})" not in second.facts


@pytest.mark.parametrize("variant,seed", [("LO", 0), ("R", 1), ("R", 21)])
def test_object_arrangement_goal_is_carried_out_by_an_arm_mounted_for_the_whole_scene(
        variant, seed):
    """As ``owl2pddl run`` does it: one arm mounted for every body of the
    scene (not for the plan), the planner's plan for the scene's own goal.
    A crowded scene (long thin items among tall ones, containers, the
    shelf) is laid out for that: every item in reach of one base, with room
    for the hand to grasp it and room where the goal puts it.  (R 21 carries
    a tomato across the front of the base, where the detour point the path
    swings out to cannot be reached with the hand's yaw: the straight path
    is taken instead.)"""
    from owl2pddl.plan import solve
    from owl2pddl.sim.layout import ARM_BASE

    scene, domain, problem = scene_problem("object-arrangement", variant, seed, None)
    found = solve(domain, problem, timeout=60)
    assert found.ok, found.reasons
    with build_world(scene.spec) as world:
        arm = mount_arm(world)
        base = arm._base_xy
        result = execute_plan(world, domain, found.steps, problem=problem,
                              grounding=kb_grounding("object-arrangement"), arm=arm)
    assert result.ok, result.reasons
    assert base[0] < min(b.position[0] for b in scene.spec.objects)  # behind the scene
    assert abs(base[0] - ARM_BASE[0]) < 0.15 and abs(base[1] - ARM_BASE[1]) < 0.15


def test_the_wrist_stays_mid_range_for_a_target_to_one_side():
    """Of the two hand yaws that grip alike, the one chosen for a target
    well to the side of the arm's heading leaves joint 7 far from its
    limits (measured from the heading, it went past them)."""
    import math

    import pybullet as p

    from owl2pddl.sim.robot import LOWER, UPPER, Panda

    client = p.connect(p.DIRECT)
    try:
        arm = Panda(client, (0.0, 0.0, 0.0))
        for azimuth in (-1.2, -0.8, 0.0, 0.8, 1.2):
            target = (0.45 * math.cos(azimuth), 0.45 * math.sin(azimuth), 0.05)
            for yaw in (-1.5, -0.75, 0.0, 0.75, 1.5):
                chosen = arm.hand_yaw(yaw, at=target[:2])
                assert math.isclose(math.sin(2 * chosen), math.sin(2 * yaw), abs_tol=1e-9)
                q, error = arm._solve(target, chosen)
                assert error < 0.01
                assert LOWER[6] + 0.5 < q[6] < UPPER[6] - 0.5, (azimuth, yaw, q[6])
    finally:
        p.disconnect(client)


# ---------------------------------------------------------------------------
# A small world made by hand: three blocks in easy reach

BW_PROBLEM = """(define (problem three) (:domain blocksworld)
  (:objects arm - robot red green blue - block)
  (:init (ontable red) (ontable green) (ontable blue)
         (clear red) (clear green) (clear blue) (handempty arm))
  (:goal (and (on red green) (on blue red))))"""
TOWER = steps("pick-up arm red", "stack arm red green", "pick-up arm blue", "stack arm blue red")


def three_blocks() -> SceneSpec:
    def block(name, x, y):
        return Body(name, "block", "box", (EDGE,) * 3, (x, y, EDGE / 2 + 5e-4), colour=name,
                    mass=0.1)

    return SceneSpec("blocksworld", "plain", 0,
                     (block("red", 0.0, -0.12), block("green", 0.05, 0.0), block("blue", -0.05, 0.12)))


@pytest.fixture(scope="module")
def blocksworld():
    domain = kb_domain("blocksworld")
    return domain, parse_problem(BW_PROBLEM, "three.pddl", domain), kb_grounding("blocksworld")


def run_tower(blocksworld, **kwargs):
    domain, problem, grounding = blocksworld
    with build_world(three_blocks()) as world:
        world.settle()
        result = execute_plan(world, domain, TOWER, problem=problem, grounding=grounding, **kwargs)
        poses = {name: world.pose(name).position for name in ("red", "green", "blue")}
    return result, poses


def test_grasp_lost_during_the_lift_fails_that_step(blocksworld):
    def slip(phase, arm):
        if phase == "lift":
            arm.drop()

    result, poses = run_tower(blocksworld, on_phase=slip)
    assert not result.ok and not result.completed and result.goal_reached is False
    assert result.failed_step == 0 and len(result.outcomes) == 1
    reason = result.outcomes[0].reason
    assert (reason.stage, reason.code) == ("execute", "dropped")
    assert reason.where == "step 1: (pick-up arm red)"
    assert "(holding arm red)" in result.outcomes[0].missing
    assert "(holding arm red)" not in result.facts and poses["red"][2] < EDGE


def test_grasp_lost_while_carrying_fails_the_place(blocksworld):
    def slip(phase, arm):
        if phase == "move":
            arm.drop()

    result, _ = run_tower(blocksworld, on_phase=slip)
    assert not result.ok and result.failed_step == 1
    assert result.outcomes[0].ok and result.outcomes[1].reason.code == "dropped"
    assert "(on red green)" not in result.facts


def test_after_a_failure_the_caller_plans_again_from_what_is_seen(blocksworld):
    from owl2pddl.plan import solve

    domain, problem, grounding = blocksworld
    dropped = {"done": False}

    def slip_once(phase, arm):
        if phase == "lift" and not dropped["done"]:
            dropped["done"] = True
            arm.drop()

    with build_world(three_blocks()) as world:
        world.settle()
        arm = mount_arm(world)
        failed = execute_plan(world, domain, TOWER, problem=problem, grounding=grounding,
                              arm=arm, on_phase=slip_once)
        assert not failed.ok
        seen = tuple(ir.Atom(a.predicate, tuple(ir.Const(x) for x in a.args))
                     for a in sorted(failed.atoms, key=lambda a: (a.predicate, a.args)))
        again = solve(domain, dataclasses.replace(problem, init=seen))
        assert again.ok, again.reasons
        result = execute_plan(world, domain, again.steps, problem=problem, grounding=grounding,
                              arm=arm)
    assert result.ok, result.reasons


def test_out_of_reach_is_reported_as_unreachable(blocksworld):
    domain, problem, grounding = blocksworld
    with build_world(three_blocks()) as world:
        arm = mount_arm(world, base=(-1.1, -0.12, 0.0))  # red is 1.1 m away
        result = execute_plan(world, domain, TOWER, problem=problem, grounding=grounding, arm=arm)
    assert not result.ok and result.outcomes[0].reason.code == "unreachable"


def test_a_step_whose_preconditions_are_not_seen_is_not_attempted(blocksworld):
    domain, problem, grounding = blocksworld
    with build_world(three_blocks()) as world:
        result = execute_plan(world, domain, steps("unstack arm red green"), problem=problem,
                              grounding=grounding)
    outcome = result.outcomes[0]
    assert not result.ok and outcome.reason.code == "precondition-false"
    assert outcome.reason.details["false"] == ["(on red green)"] and outcome.sim_steps == 0


def test_same_plan_same_seed_gives_the_same_state_and_gif(tmp_path):
    from owl2pddl.sim.record import RecordOptions
    from owl2pddl.sim.steps import ExecOptions

    options = ExecOptions(record=RecordOptions(every=120, width=160, height=120))

    def run(gif):
        scene, domain, problem = scene_problem("blocksworld", "R", 4, 4)
        top = next(a for a, _ in facts_of(problem, "on"))
        free = sorted(b for (b,) in facts_of(problem, "clear") if b != top)[0]
        plan = steps(f"unstack arm {top} {next(y for x, y in facts_of(problem, 'on') if x == top)}",
                     f"stack arm {top} {free}")
        with build_world(scene.spec) as world:
            result = execute_plan(world, domain, plan, problem=with_goal(problem, f"on {top} {free}"),
                                  grounding=kb_grounding("blocksworld"), options=options, gif=gif)
            poses = {o.name: world.pose(o.name).position for o in scene.spec.objects}
        return result, poses

    first, poses1 = run(str(tmp_path / "a.gif"))
    second, poses2 = run(str(tmp_path / "b.gif"))
    assert first.ok, first.reasons
    assert first.facts == second.facts and poses1 == poses2
    assert first.sim_steps == second.sim_steps and first.frames == second.frames > 3
    gif = (tmp_path / "a.gif").read_bytes()
    assert gif[:6] == b"GIF89a" and gif == (tmp_path / "b.gif").read_bytes()


# ---------------------------------------------------------------------------
# A new domain of the same kind: its motions come from its effects

PILES = """(define (domain piles) (:requirements :strips :typing)
  (:types gripper piece)
  (:predicates (atop ?p - piece ?q - piece) (loose ?p - piece) (grabbed ?g - gripper ?p - piece)
               (free ?g - gripper) (top ?p - piece) (tidy))
  (:action grab :parameters (?g - gripper ?p - piece)
    :precondition (and (loose ?p) (top ?p) (free ?g))
    :effect (and (grabbed ?g ?p) (not (loose ?p)) (not (free ?g)) (not (top ?p))))
  (:action set-on :parameters (?g - gripper ?p - piece ?q - piece)
    :precondition (and (grabbed ?g ?p) (top ?q))
    :effect (and (atop ?p ?q) (free ?g) (top ?p) (not (grabbed ?g ?p)) (not (top ?q))))
  (:action declare-tidy :parameters () :effect (tidy)))"""
PILES_PROBLEM = """(define (problem two) (:domain piles)
  (:objects g - gripper red green - piece)
  (:init (loose red) (loose green) (top red) (top green) (free g))
  (:goal (and (atop red green) (tidy))))"""


@pytest.fixture(scope="module")
def piles():
    domain = parse_domain(PILES, "piles.pddl")
    params = {p.name: tuple(t.name for t in p.params) for p in domain.predicates}
    table = {"atop": "resting-on", "loose": "on-table", "grabbed": "holds",
             "free": "gripper-empty", "top": "top-clear"}
    grounding = {k: parse_grounding(v, k, params[k]) for k, v in table.items()}
    return domain, parse_problem(PILES_PROBLEM, "two.pddl", domain), grounding


def two_pieces() -> SceneSpec:
    spec = three_blocks()
    pieces = tuple(dataclasses.replace(b, cls="piece") for b in spec.objects if b.name != "blue")
    return dataclasses.replace(spec, domain="piles", objects=pieces)


def test_a_new_domain_runs_from_its_effects_and_annotations(piles):
    domain, problem, grounding = piles
    plan = steps("grab g red", "set-on g red green", "declare-tidy")
    with build_world(two_pieces()) as world:
        result = execute_plan(world, domain, plan, problem=problem, grounding=grounding)
    assert result.ok, result.reasons
    assert [o.primitive for o in result.outcomes] == ["pick", "place", "none"]
    assert "(tidy)" in result.facts and "(atop red green)" in result.facts


def test_a_goal_the_plan_does_not_reach_is_no_success(piles):
    domain, problem, grounding = piles
    with build_world(two_pieces()) as world:
        result = execute_plan(world, domain, steps("grab g red", "set-on g red green"),
                              problem=problem, grounding=grounding)
    assert result.completed and result.goal_reached is False and not result.ok
    assert result.unmet_goal == ("(tidy)",)
    assert result.reasons[-1].code == "goal-not-reached"


# ---------------------------------------------------------------------------
# Effects -> primitives, without a simulation


@pytest.mark.parametrize("domain_id, line, expected", [
    ("blocksworld", "pick-up r a", ("pick", "a", "holds", None)),
    ("blocksworld", "unstack r a b", ("pick", "a", "holds", None)),
    ("blocksworld", "stack r a b", ("place", "a", "resting-on", "b")),
    ("blocksworld", "put-down r a", ("place", "a", "on-table", None)),
    ("hanoi", "move d1 d2 peg-right", ("move", "d1", "resting-on", "peg-right")),
    ("object-arrangement", "pick a1 apple1 table-left", ("pick", "apple1", "holds", None)),
    ("object-arrangement", "put-in a1 apple1 bowl1", ("place", "apple1", "inside", "bowl1")),
    ("object-arrangement", "take-out a1 apple1 bowl1", ("pick", "apple1", "holds", None)),
    ("object-arrangement", "place a1 apple1 shelf1", ("place", "apple1", "on-surface", "shelf1")),
])
def test_the_effects_decide_the_primitive(domain_id, line, expected):
    name, *args = line.split()
    step = ground_action(kb_domain(domain_id), name, tuple(args))
    prim = primitive_for(step, kb_grounding(domain_id))
    assert (prim.kind, prim.obj, prim.relation, prim.target) == expected


def test_effects_a_single_arm_cannot_perform_are_refused():
    domain = parse_domain("""(define (domain odd) (:requirements :strips :conditional-effects)
      (:predicates (on ?x ?y) (holding ?x))
      (:action swap :parameters (?a ?b ?c) :effect (and (on ?a ?c) (on ?b ?c)))
      (:action maybe :parameters (?a ?b) :effect (when (holding ?a) (on ?a ?b))))""", "odd.pddl")
    grounding = {"on": parse_grounding("resting-on", "on", ("?x", "?y"))}
    two = primitive_for(ground_action(domain, "swap", ("a", "b", "c")), grounding)
    assert two.code == "unsupported-action" and "at once" in two.message
    conditional = ground_action(domain, "maybe", ("a", "b"))
    assert conditional.code == "unsupported-action" and "When" in conditional.message
    assert ground_action(domain, "fly", ()).code == "unknown-action"
    assert ground_action(domain, "swap", ("a",)).code == "wrong-arity"


def test_goal_check_is_closed_world_with_quantifiers():
    facts = {GroundAtom("on", ("a", "b")), GroundAtom("clear", ("a",))}
    objects = {"a": ("block",), "b": ("block",)}
    x = ir.TypedName("?x", "block")

    def on(*names):
        return ir.Atom("on", tuple(ir.Const(n) if not n.startswith("?") else ir.Var(n) for n in names))

    assert goal_holds(ir.And((on("a", "b"), ir.Not(on("b", "a")))), facts, objects)
    assert not goal_holds(on("b", "a"), facts, objects)
    assert goal_holds(ir.Exists((x,), on("?x", "b")), facts, objects)
    assert not goal_holds(ir.Forall((x,), ir.Atom("clear", (ir.Var("?x"),))), facts, objects)
    assert goal_holds(ir.Or((on("b", "a"), ir.Imply(on("b", "a"), on("a", "a")))), facts, objects)
