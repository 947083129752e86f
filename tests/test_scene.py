"""The scene generator: folders in the documented format, ground truth from
the simulated geometry and the KB's domain, wording from the templates,
and the same bytes for the same seed."""
from __future__ import annotations

import json
import random
import subprocess
import sys
from collections import Counter
from functools import lru_cache
from pathlib import Path

import pytest

pytest.importorskip("pybullet")

from owl2pddl import ir  # noqa: E402
from owl2pddl.errors import Owl2PddlError  # noqa: E402
from owl2pddl.pddl.parser import parse_problem  # noqa: E402
from owl2pddl.perceive.base import CameraModel  # noqa: E402
from owl2pddl.sim import instructions  # noqa: E402
from owl2pddl.sim.scene import DOMAINS, VARIANTS, SceneError, generate, write_scene  # noqa: E402
from owl2pddl.sim.truth import kb_domain  # noqa: E402

REPO = Path(__file__).resolve().parent.parent


@lru_cache(maxsize=None)
def scene(domain: str, variant: str, seed: int = 0, objects=None):
    return generate(domain, variant, seed, objects)


def parsed(s):
    return parse_problem(s.problem_text, "problem.pddl", kb_domain(s.spec.domain))


def facts(problem) -> set[tuple[str, ...]]:
    return {(a.predicate, *(t.name for t in a.args)) for a in problem.init}


def goal_facts(problem) -> set[tuple[str, ...]]:
    return {(a.predicate, *(t.name for t in a.args)) for a in problem.goal.args}


def by_type(problem) -> Counter:
    return Counter(o.type for o in problem.objects)


ALL = [(d, v) for d in DOMAINS for v in VARIANTS]


@pytest.mark.parametrize("domain,variant", ALL)
def test_problem_reads_back_against_the_kb_domain_and_means_the_instruction(domain, variant):
    s = scene(domain, variant)
    problem = parsed(s)
    assert problem.name == f"{domain}-{variant}-0"
    assert problem.domain_name == domain
    # The instruction is one wording of the goal kind, and the problem's goal
    # is exactly the goal's facts, not yet true at the start.
    assert s.instruction in instructions.wordings(s.goal)
    assert goal_facts(problem) == {(a.predicate, *(t.name for t in a.args)) for a in s.goal.facts}
    assert not goal_facts(problem) <= facts(problem)


@pytest.mark.parametrize("variant", VARIANTS)
def test_blocksworld_facts_describe_the_towers(variant):
    s = scene("blocksworld", variant)
    f = facts(parsed(s))
    blocks = [o.name for o in s.spec.objects]
    for b in blocks:  # every block stands on exactly one thing
        supports = [x for x in f if (x[0] == "ontable" and x[1] == b) or (x[0] == "on" and x[1] == b)]
        assert len(supports) == 1, (b, supports)
        covered = any(x[0] == "on" and x[2] == b for x in f)
        assert (("clear", b) in f) != covered
    assert ("handempty", "arm") in f
    z = {o.name: o.position[2] for o in s.spec.objects}
    for x in f:  # what is on what agrees with the settled heights
        if x[0] == "on":
            assert z[x[1]] == pytest.approx(z[x[2]] + 0.045, abs=0.004)


def test_variants_hold_what_they_promise():
    plain, lo, mo, r = (parsed(scene("blocksworld", v)) for v in VARIANTS)
    assert 3 <= by_type(plain)["block"] <= 5
    assert by_type(lo)["block"] >= 10
    colours = Counter(o.colour for o in scene("blocksworld", "MO").spec.objects)
    assert max(colours.values()) >= 2  # several blocks that look the same ...
    assert all(o.name.startswith("b") for o in scene("blocksworld", "MO").spec.objects)  # ... named b1..
    assert any(x[0] == "on" for x in facts(r))
    assert not any(x[0] == "on" for x in facts(plain))
    hanoi_lo = parsed(scene("hanoi", "LO"))
    assert len(hanoi_lo.objects) >= 10
    assert len({o.colour for o in scene("hanoi", "MO").spec.objects}) == 1
    hanoi_r = facts(parsed(scene("hanoi", "R")))
    assert sum(1 for p in ("peg-left", "peg-middle", "peg-right") if ("clear", p) not in hanoi_r) >= 2
    oa_lo = parsed(scene("object-arrangement", "LO"))
    assert sum(1 for o in scene("object-arrangement", "LO").spec.objects) >= 10
    assert by_type(oa_lo)["table-area"] == 3
    oa_mo = Counter(o.cls for o in scene("object-arrangement", "MO").spec.objects)
    assert max(oa_mo.values()) >= 2
    oa_r = facts(parsed(scene("object-arrangement", "R")))
    assert any(x[0] == "in" or (x[0] == "on" and x[2] == "shelf1") for x in oa_r)


def test_hanoi_smaller_points_the_domain_way():
    s = scene("hanoi", "plain")
    f = facts(parsed(s))
    disks = sorted(o.name for o in s.spec.objects)
    # (smaller X D): disk D is smaller than X; every peg takes every disk.
    assert ("smaller", "d2", "d1") in f and ("smaller", "d1", "d2") not in f
    assert all(("smaller", p, d) in f for p in ("peg-left", "peg-middle", "peg-right") for d in disks)
    radius = {o.name: o.size[0] for o in s.spec.objects}
    assert sorted(disks, key=radius.get) == sorted(disks, key=lambda d: int(d[1:]))
    bottom = [x for x in f if x[0] == "on" and x[2].startswith("peg-")]
    assert len(bottom) == 1 and bottom[0][1] == disks[-1]  # the largest at the bottom


def test_object_arrangement_places_every_item_once():
    s = scene("object-arrangement", "R")
    f = facts(parsed(s))
    for item in s.spec.objects:
        where = [x for x in f if x[0] in ("on", "in") and x[1] == item.name]
        assert len(where) == 1, (item.name, where)
    areas = {b.name: b.bounds for b in s.spec.fixtures if b.shape == "region"}
    for _, item, place in (x for x in f if x[0] == "on" and x[2] in areas):
        xmin, xmax, ymin, ymax = areas[place]
        pos = next(o.position for o in s.spec.objects if o.name == item)
        assert xmin <= pos[0] <= xmax and ymin <= pos[1] <= ymax


def test_ground_truth_comes_from_the_settled_geometry():
    """Move a block onto another in the simulation: the facts read back
    follow the bodies, not the layout the generator meant."""
    import pybullet as p

    from owl2pddl.sim import scene_blocks
    from owl2pddl.sim.world import build_world

    s = scene("blocksworld", "plain")
    top, bottom = s.spec.objects[0], s.spec.objects[1]
    with build_world(s.spec) as world:
        bx, by, bz = bottom.position
        p.resetBasePositionAndOrientation(world.bodies[top.name], [bx, by, bz + 0.047],
                                          bottom.orientation, physicsClientId=world.client)
        assert world.settle()
        state = scene_blocks.facts(s.spec, world.snapshot())
    assert ir.Atom("on", (ir.Const(top.name), ir.Const(bottom.name))) in state
    assert ir.Atom("clear", (ir.Const(bottom.name),)) not in state
    assert ir.Atom("ontable", (ir.Const(top.name),)) not in state


@pytest.mark.parametrize("domain,count", [("blocksworld", 4), ("blocksworld", 16),
                                          ("object-arrangement", 16), ("hanoi", 8)])
def test_four_to_sixteen_objects(domain, count):
    s = scene(domain, "plain", 1, count)
    assert len(s.spec.objects) == count
    parsed(s)


def test_scene_folder_format(tmp_path):
    import numpy as np
    from PIL import Image

    s = scene("object-arrangement", "R")
    written = write_scene(s, tmp_path)
    assert sorted(p.name for p in written) == sorted(
        ["rgb.png", "depth.npy", "segmentation.npy", "camera.json", "scene.json",
         "instruction.txt", "problem.pddl"])
    rgb = np.asarray(Image.open(tmp_path / "rgb.png"))
    assert rgb.shape == (480, 640, 3) and rgb.dtype == np.uint8
    depth = np.load(tmp_path / "depth.npy")
    assert depth.shape == (480, 640) and depth.dtype == np.float32
    assert 0.8 < float(depth.min()) and float(depth.max()) < 3.0  # metres from the camera
    seg = np.load(tmp_path / "segmentation.npy")
    assert seg.shape == (480, 640) and seg.dtype == np.int32
    camera = CameraModel.from_dict(json.loads((tmp_path / "camera.json").read_text()))
    assert (camera.width, camera.height) == (640, 480)
    doc = json.loads((tmp_path / "scene.json").read_text())
    assert (doc["format"], doc["domain"], doc["variant"], doc["seed"]) == (1, "object-arrangement", "R", 0)
    for body in doc["objects"] + doc["fixtures"]:
        assert {"name", "class", "colour", "shape", "size", "position", "orientation"} <= set(body)
    # The segmentation's ids are the bodies scene.json names.
    ids = {b["body"] for b in doc["objects"] + doc["fixtures"] if "body" in b} | {doc["table"]["body"]}
    assert set(np.unique(seg).tolist()) <= ids | {-1}
    assert all(b["body"] in set(np.unique(seg).tolist()) for b in doc["objects"])
    assert (tmp_path / "instruction.txt").read_text().count("\n") == 1
    assert (tmp_path / "problem.pddl").read_text() == s.problem_text


def test_same_seed_same_bytes_in_fresh_processes(tmp_path):
    def run(out: Path) -> dict[str, bytes]:
        cmd = [sys.executable, "-m", "owl2pddl.cli", "scene", "--domain", "all", "--variant", "R",
               "--seed", "4", "--count", "1", "--suite", str(out)]
        subprocess.run(cmd, check=True, capture_output=True, cwd=REPO)
        return {str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("*")) if p.is_file()}

    first, second = run(tmp_path / "a"), run(tmp_path / "b")
    assert len(first) == 3 * 7
    assert first == second
    # ... and the same as generating in this process, in fresh worlds.
    s = generate("hanoi", "R", 4)
    write_scene(s, tmp_path / "c")
    assert (tmp_path / "c" / "rgb.png").read_bytes() == first["hanoi-R-4/rgb.png"]
    assert (tmp_path / "c" / "problem.pddl").read_bytes() == first["hanoi-R-4/problem.pddl"]


def test_other_seeds_other_scenes():
    a, b = scene("blocksworld", "R", 0), scene("blocksworld", "R", 1)
    assert a.problem_text != b.problem_text or a.instruction != b.instruction


def test_every_goal_kind_has_three_wordings_that_fill():
    rng = random.Random(0)
    for kind, templates in instructions.TEMPLATES.items():
        assert len(templates) >= 3, kind
    tower = instructions.Goal("tower", (("tower", ("red", "blue", "green")),), ())
    assert instructions.wordings(tower) == (
        "build a tower with red on top of blue on top of green",
        "stack the blocks so that red is on blue and blue is on green",
        "make a tower of green, blue and red from the bottom up")
    items = instructions.Goal("items-in", (("items", ("the apple", "the banana")),
                                           ("container", "basket")), ())
    assert instructions.word(items, rng) in {"place the apple and the banana in the basket",
                                             "put the apple and the banana into the basket",
                                             "move the apple and the banana to the basket"}


def test_class_goals_expand_through_the_type_hierarchy():
    """'all the fruits' means every item whose type is below fruit."""
    found = None
    for seed in range(30):
        s = scene("object-arrangement", "plain", seed)
        if s.goal.kind == "class-in" and s.goal.slot("plural") == "fruits":
            found = s
            break
    assert found is not None
    fruit = {"apple", "banana", "orange", "lemon", "pear"}
    wanted = {o.name for o in found.spec.objects if o.cls in fruit}
    assert {a.args[0].name for a in found.goal.facts} == wanted


@pytest.mark.parametrize("args,message", [
    (("gripper", "plain", 0), "no scene generator for domain 'gripper'"),
    (("blocksworld", "XL", 0), "unknown variant 'XL'"),
    (("blocksworld", "plain", 0, 40), "holds 2 to 16 objects, not 40"),
])
def test_bad_requests_are_one_line_errors(args, message):
    with pytest.raises(SceneError, match=message) as info:
        generate(*args)
    assert isinstance(info.value, Owl2PddlError) and "\n" not in str(info.value)


def test_cli_writes_one_scene_and_refuses_bad_usage(tmp_path):
    from owl2pddl.cli import main

    assert main(["scene", "--domain", "blocksworld", "--variant", "LO", "--seed", "3",
                 "-o", str(tmp_path / "one")]) == 0
    assert (tmp_path / "one" / "problem.pddl").is_file()
    assert main(["scene", "--domain", "all", "-o", str(tmp_path / "two")]) == 2
    assert main(["scene", "--domain", "hanoi", "--objects", "0", "-o", str(tmp_path / "x")]) == 2


# ---------------------------------------------------------------------------
# Scenes the arm can work in


@pytest.mark.parametrize("variant", VARIANTS)
def test_object_arrangement_items_are_in_reach_with_room_for_the_hand(variant):
    """Every item lies in reach of the arm standing behind the scene, and
    leaves the open hand (21 cm along the way its fingers close) room to
    come down on it at some grasp: no container wall, shelf or tall
    neighbour under the palm, nothing between the fingers."""
    from owl2pddl.sim.clearance import room_of
    from owl2pddl.sim.layout import ARM_BASE, REACH

    s = scene("object-arrangement", variant)
    room = room_of(s.spec.bodies())
    for item in s.spec.objects:
        distance = ((item.position[0] - ARM_BASE[0]) ** 2 + (item.position[1] - ARM_BASE[1]) ** 2) ** 0.5
        assert REACH[0] - 0.01 <= distance <= REACH[1] + 0.01, item.name
        assert room.clear[item.name], f"{item.name}: no grasp leaves the hand clear"


@pytest.mark.parametrize("variant", VARIANTS)
def test_object_arrangement_items_are_not_hidden_behind_tall_things(variant):
    """No item on the table lies in what a tall item or a container hides
    from the camera (a knife behind a mug shows as two short black
    things, and the detector counts two knives)."""
    from owl2pddl.sim.clearance import body_top, solids
    from owl2pddl.sim.layout import shadow
    from owl2pddl.sim.scene_objects import CASTS
    from owl2pddl.sim.spec import footprints_overlap

    s = scene("object-arrangement", variant)
    low = [o for o in s.spec.objects if o.position[2] < 0.1]  # not on the shelf
    containers = [f for f in s.spec.fixtures if f.shape == "open-box"]
    for tall in [o for o in low if body_top(o) >= CASTS] + containers:
        hidden = shadow(solids(tall)[0].foot, tall.size[2] if tall in containers else body_top(tall))
        for item in low:
            if item.name != tall.name:
                assert not footprints_overlap(solids(item)[0].foot, hidden), (item.name, tall.name)


def test_room_for_the_hand_sees_walls_and_tall_neighbours():
    """A spoon beside a container wall or a mug has no clear grasp; in the
    open, or beside a fork (lower than the palm), it has."""
    import math

    from owl2pddl.sim import catalogue
    from owl2pddl.sim.clearance import room_of
    from owl2pddl.sim.spec import Body, yaw_quat

    def item(name, cls, x, y):
        """Lying along y (the fingers close along x), or standing."""
        look = catalogue.ITEMS[cls]
        z = (look.size[0] if look.lying else look.size[2]) / 2
        return Body(name, cls, look.shape, look.size, (x, y, z), yaw_quat(math.pi / 2),
                    look.colour, 0.1)

    bowl = catalogue.CONTAINERS["bowl"]
    container = Body("bowl1", "bowl", "open-box", bowl.size, (0.0, 0.0, bowl.size[2] / 2))
    spoon_x = bowl.size[0] / 2 + 0.04  # 4 cm from the wall
    assert not room_of([container, item("spoon1", "spoon", spoon_x, 0.0)]).clear["spoon1"]
    assert room_of([item("spoon1", "spoon", spoon_x, 0.0)]).clear["spoon1"]
    assert not room_of([item("spoon1", "spoon", 0.0, 0.0),
                        item("mug1", "mug", 0.07, 0.0)]).clear["spoon1"]
    assert room_of([item("spoon1", "spoon", 0.0, 0.0),
                    item("fork1", "fork", 0.09, 0.0)]).clear["spoon1"]


def test_a_goal_must_fit_where_it_puts_the_items():
    """Room on a container's floor for every item the goal puts in it (one
    after another, each with room for the hand to let go), and an item in a
    container sits below its rim, as perception decides "in"."""
    from owl2pddl.sim import catalogue, scene_objects
    from owl2pddl.sim.spec import Body

    def item(name, cls, x, y):
        look = catalogue.ITEMS[cls]
        z = (look.size[0] if look.lying else look.size[2]) / 2
        return Body(name, cls, look.shape, look.size, (x, y, z), colour=look.colour, mass=0.1)

    def box(name, cls, x, y):
        look = catalogue.CONTAINERS[cls]
        return Body(name, cls, "open-box", look.size, (x, y, look.size[2] / 2), colour=look.colour)

    bowl, crate = box("bowl1", "bowl", -0.2, -0.3), box("box1", "box", -0.2, 0.3)
    apples = [item(f"apple{k}", "apple", 0.05, -0.5 + 0.12 * k) for k in range(1, 7)]
    mug = item("mug1", "mug", -0.1, 0.0)
    spec = scene_objects.SceneSpec("object-arrangement", "plain", 0, (*apples, mug), (bowl, crate))
    state = frozenset()
    names = [a.name for a in apples]
    assert scene_objects.goal_fits(spec, state, names[:1], bowl, "in")
    assert not scene_objects.goal_fits(spec, state, names, bowl, "in")
    # A mug sticks out of the shallow bowl (not "in" it), not out of the box.
    assert not scene_objects.goal_fits(spec, state, ["mug1"], bowl, "in")
    assert scene_objects.goal_fits(spec, state, ["mug1"], crate, "in")


@pytest.mark.parametrize("domain,variant", ALL)
def test_the_goal_can_be_planned(domain, variant):
    """Goals are solvable by construction: the planner finds a plan."""
    from owl2pddl.plan import solve

    s = scene(domain, variant)
    found = solve(kb_domain(domain), parsed(s), timeout=60)
    assert found.ok, found.reasons
