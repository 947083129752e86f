"""The classical detector on generated scenes: it finds every object of
every class, with its colour, within a couple of centimetres, from the RGB
image, depth and camera only."""
from __future__ import annotations

import json
import math
from collections import Counter
from functools import lru_cache

import pytest

pytest.importorskip("pybullet")

from owl2pddl.perceive.base import CameraModel, Detector, Observation, count_by_class  # noqa: E402
from owl2pddl.perceive.classical import ClassicalDetector  # noqa: E402
from owl2pddl.sim.scene import DOMAINS, VARIANTS, generate, write_scene  # noqa: E402
from owl2pddl.sim.truth import kb_domain  # noqa: E402

#: How far a detected centre may lie from the true one (m).
TOLERANCE = 0.02


@lru_cache(maxsize=None)
def scene(domain: str, variant: str, seed: int):
    return generate(domain, variant, seed)


@lru_cache(maxsize=None)
def detector(domain: str) -> ClassicalDetector:
    return ClassicalDetector(t.name for t in kb_domain(domain).types)


def observe(s, segmentation=None) -> Observation:
    return Observation(s.frame.rgb, s.frame.depth, segmentation, s.camera)


def truth(s) -> list:
    return [b for b in s.spec.bodies() if b.shape != "region"]


def matched(detections, bodies) -> list[tuple[float, object, object]]:
    """Each true body paired with the nearest unused detection of its class."""
    pairs = sorted((math.dist(d.position, b.position), i, j)
                   for i, d in enumerate(detections) for j, b in enumerate(bodies)
                   if d.cls == b.cls)
    used_d, used_b, out = set(), set(), []
    for dist, i, j in pairs:
        if i not in used_d and j not in used_b:
            used_d.add(i)
            used_b.add(j)
            out.append((dist, detections[i], bodies[j]))
    return out


@pytest.mark.parametrize("domain", DOMAINS)
@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("seed", (0, 1))
def test_counts_colours_and_positions_match_the_scene(domain, variant, seed):
    s = scene(domain, variant, seed)
    found = detector(domain).detect(observe(s))
    bodies = truth(s)
    assert count_by_class(found) == dict(sorted(Counter(b.cls for b in bodies).items()))
    pairs = matched(found, bodies)
    assert len(pairs) == len(bodies)
    for dist, d, b in pairs:
        assert dist <= TOLERANCE, (b.name, d.position, b.position)
        assert d.label == b.colour, b.name


def test_a_stack_of_one_colour_is_split_by_depth():
    """Three red blocks in one tower look like one red column; its height
    says it is three blocks."""
    from owl2pddl.sim import catalogue
    from owl2pddl.sim.render import render, scene_camera
    from owl2pddl.sim.spec import Body, SceneSpec
    from owl2pddl.sim.world import build_world

    e = catalogue.BLOCK_EDGE
    blocks = tuple(Body(f"b{i + 1}", "block", "box", catalogue.BLOCK.size,
                        (0.0, 0.05, e * (i + 0.5) + 0.0005 * (i + 1)), colour="red", mass=0.1)
                   for i in range(3))
    blocks += (Body("b4", "block", "box", catalogue.BLOCK.size, (0.05, -0.15, e / 2),
                    colour="red", mass=0.1),)
    camera = scene_camera()
    with build_world(SceneSpec("blocksworld", "MO", 0, blocks)) as world:
        assert world.settle()
        frame = render(world, camera)
    found = ClassicalDetector(["block"]).detect(Observation(frame.rgb, frame.depth, None, camera))
    assert [d.label for d in found] == ["red"] * 4
    heights = sorted(round(d.position[2] / e - 0.5) for d in found)
    assert heights == [0, 0, 1, 2]
    for dist, _, _ in matched(list(found), list(blocks)):
        assert dist <= TOLERANCE


def test_a_block_that_the_block_on_it_half_hides_is_one_block():
    """Seen from the side, the purple block under magenta shows its front
    face and a sliver of its side face beside magenta: two purple pieces,
    one block (they used to be counted as two purple blocks)."""
    s = scene("blocksworld", "R", 29)
    found = detector("blocksworld").detect(observe(s))
    bodies = truth(s)
    assert sorted(d.label for d in found) == sorted(b.colour for b in bodies)
    for dist, d, b in matched(list(found), bodies):
        assert dist <= TOLERANCE, (b.name, d.position, b.position)


def test_two_blocks_of_one_colour_side_by_side_stay_two():
    from owl2pddl.sim import catalogue
    from owl2pddl.sim.render import render, scene_camera
    from owl2pddl.sim.spec import Body, SceneSpec
    from owl2pddl.sim.world import build_world

    e = catalogue.BLOCK_EDGE
    blocks = tuple(Body(f"b{i + 1}", "block", "box", catalogue.BLOCK.size,
                        (0.0 + (e + 0.001) * i, 0.05, e / 2), colour="red", mass=0.1)
                   for i in range(2))
    camera = scene_camera()
    with build_world(SceneSpec("blocksworld", "MO", 0, blocks)) as world:
        assert world.settle()
        frame = render(world, camera)
    found = ClassicalDetector(["block"]).detect(Observation(frame.rgb, frame.depth, None, camera))
    assert [d.label for d in found] == ["red", "red"]
    for dist, _, _ in matched(list(found), list(blocks)):
        assert dist <= TOLERANCE


def test_same_colour_hanoi_disks_are_told_apart_by_size():
    s = scene("hanoi", "MO", 0)
    disks = [d for d in detector("hanoi").detect(observe(s)) if d.cls == "disk"]
    true = sorted(o.size[0] for o in s.spec.objects)
    assert sorted(d.size[0] for d in disks) == pytest.approx(true, abs=0.004)


def test_reads_a_scene_folder_as_written(tmp_path):
    import numpy as np
    from PIL import Image

    s = scene("object-arrangement", "R", 0)
    write_scene(s, tmp_path)
    loaded = Observation(np.asarray(Image.open(tmp_path / "rgb.png").convert("RGB")),
                         np.load(tmp_path / "depth.npy"), None,
                         CameraModel.from_dict(json.loads((tmp_path / "camera.json").read_text())))
    assert detector("object-arrangement").detect(loaded) == detector("object-arrangement").detect(observe(s))


def test_ignores_the_segmentation_mask_and_orders_its_answer():
    import numpy as np

    s = scene("blocksworld", "R", 0)
    plain = detector("blocksworld").detect(observe(s))
    scrambled = np.random.default_rng(0).integers(-1, 50, s.frame.segmentation.shape, dtype=np.int32)
    assert detector("blocksworld").detect(observe(s, scrambled)) == plain
    assert detector("blocksworld").detect(observe(s)) == plain
    keys = [(d.cls, d.label, round(d.position[1], 3), round(d.position[0], 3), round(d.position[2], 3))
            for d in plain]
    assert keys == sorted(keys)
    assert isinstance(ClassicalDetector(), Detector)


def test_without_depth_it_names_colour_blobs():
    s = scene("blocksworld", "plain", 0)
    found = detector("blocksworld").detect(Observation(s.frame.rgb))
    assert sorted(d.label for d in found) == sorted(o.colour for o in s.spec.objects)
    assert all(d.cls == "block" and d.position is None for d in found)
