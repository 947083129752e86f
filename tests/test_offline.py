"""The offline VLM backend: detections + geometry + the controlled-language
parser -> a problem file, with no model service.  End to end on generated
scene folders (the classical detector on the rendered image), and on
hand-given detections."""
from __future__ import annotations

import re

import pytest

from owl2pddl.eval.facts import problem_facts
from owl2pddl.kb.bundle import bundled_kb_path
from owl2pddl.kb.extract import extract_domain
from owl2pddl.kb.store import load_kb
from owl2pddl.pddl.parser import parse_problem
from owl2pddl.perceive.base import Detection, Observation
from owl2pddl.perceive.listed import ListedDetector
from owl2pddl.vlm.base import VlmError, VlmRequest, load_backend


@pytest.fixture(scope="module")
def kb():
    return load_kb(bundled_kb_path())


@pytest.fixture(scope="module")
def offline():
    return load_backend("offline")


def ask(backend, kb, kb_id, instruction, **context):
    domain = extract_domain(kb, kb_id)
    return backend.complete(VlmRequest("(the prompt is not read)", context={
        "domain": domain, "kb_id": kb_id, "instruction": instruction, "graph": kb, **context}))


def test_it_is_found_by_name(offline):
    assert offline.name == "offline"


E = 0.045


def cube(colour, x, y, level):
    return Detection("block", colour, (x, y, E * (level + 0.5)), (E, E, E))


def test_hand_given_detections_give_a_problem_that_parses(offline, kb):
    seen = ListedDetector([cube("red", 0.0, -0.1, 1), cube("blue", 0.0, -0.1, 0),
                           cube("green", 0.05, 0.12, 0)])
    text = ask(offline, kb, "blocksworld", "put the blue block on top of the green one",
               detector=seen, observation=Observation(rgb=None))
    assert text == """(define (problem blocksworld-offline)
  (:domain blocksworld)
  (:objects
    arm - robot
    blue green red - block)
  (:init
    (clear green)
    (clear red)
    (handempty arm)
    (on red blue)
    (ontable blue)
    (ontable green))
  (:goal (and (on blue green)))
)
"""
    parse_problem(text, "offline", extract_domain(kb, "blocksworld"))
    again = ask(offline, kb, "blocksworld", "put the blue block on top of the green one",
                detector=seen, observation=Observation(rgb=None))
    assert again == text  # deterministic


def test_repeated_colours_are_numbered_pile_by_pile(offline, kb):
    seen = ListedDetector([cube("red", 0.0, 0.2, 0), cube("red", 0.0, -0.2, 1),
                           cube("blue", 0.0, -0.2, 0), cube("green", 0.0, 0.0, 0)])
    text = ask(offline, kb, "blocksworld", "put every red block on the table",
               detector=seen, observation=Observation(rgb=None))
    # piles left to right (y), bottom to top: blue b1, red b2 on it; green b3; red b4
    assert "(on b2 b1)" in text and "(:goal (and (ontable b2) (ontable b4)))" in text


def test_regions_come_from_the_context(offline, kb):
    seen = ListedDetector([Detection("apple", "red", (0.0, -0.3, 0.036), (0.072,) * 3),
                           Detection("bowl", "blue", (0.0, 0.2, 0.025), (0.22, 0.22, 0.05))])
    regions = [{"name": "table-left", "class": "table-area", "bounds": [-0.2, 0.2, -0.4, -0.13]},
               {"name": "table-right", "class": "table-area", "bounds": [-0.2, 0.2, -0.13, 0.4]}]
    text = ask(offline, kb, "object-arrangement", "put the apple in the bowl", detector=seen,
               observation=Observation(rgb=None), regions=regions)
    assert "(on apple1 table-left)" in text and "(in apple1 bowl1)" in text
    assert "table-left table-right - table-area" in text and "arm1 - arm" in text


@pytest.mark.parametrize("context, message", [
    ({"instruction": "fly the block"}, r"offline: cannot read 'fly'"),
    ({"instruction": "put the red block on the blue block", "kb_id": "kitchen"},
     r"domain 'kitchen' has no o2p:groundedBy annotation"),
    ({"detector": ListedDetector([Detection("block", "red")])},
     r"the detector gave the block red no position"),
    ({"observation": None}, r"needs context\['observation'\] or context\['scene_dir'\]"),
])
def test_what_it_cannot_do_is_one_line_vlm_error(offline, kb, context, message):
    base = {"domain": extract_domain(kb, "blocksworld"), "kb_id": "blocksworld",
            "instruction": "put the red block on the blue block", "graph": kb,
            "detector": ListedDetector([cube("red", 0, 0, 0), cube("blue", 0.1, 0, 0)]),
            "observation": Observation(rgb=None)}
    with pytest.raises(VlmError, match=message) as caught:
        offline.complete(VlmRequest("", context={**base, **context}))
    assert "\n" not in str(caught.value)


def test_a_refused_instruction_carries_its_reason(offline, kb):
    with pytest.raises(VlmError) as caught:
        ask(offline, kb, "blocksworld", "put the block on the red block",
            detector=ListedDetector([cube("red", 0, 0, 0), cube("blue", 0.1, 0, 0)]),
            observation=Observation(rgb=None))
    assert (caught.value.reason.stage, caught.value.reason.code) == ("detect", "ambiguous")


def test_unknown_options_are_refused():
    with pytest.raises(VlmError, match="unknown option.*temperature"):
        load_backend("offline", temperature="0")
    with pytest.raises(VlmError, match="option contact wants a number"):
        load_backend("offline", contact="close")


# ---------------------------------------------------------------------------
# end to end on generated scenes: the rendered image, the classical detector


SCENES = [("blocksworld", "plain", 1), ("blocksworld", "MO", 2), ("hanoi", "plain", 1),
          ("hanoi", "R", 3), ("object-arrangement", "plain", 1), ("object-arrangement", "R", 2)]


@pytest.fixture(scope="module")
def scenes(tmp_path_factory):
    pytest.importorskip("pybullet")
    from owl2pddl.sim.scene import generate, write_scene

    root = tmp_path_factory.mktemp("scenes")
    out = {}
    for domain, variant, seed in SCENES:
        folder = root / f"{domain}-{variant}-{seed}"
        write_scene(generate(domain, variant, seed), folder)
        out[(domain, variant, seed)] = folder
    return out


def _without_name(text: str) -> str:
    return re.sub(r"\(problem [^)]*\)", "(problem)", text, count=1)


@pytest.mark.parametrize("domain, variant, seed", SCENES)
def test_the_problem_is_the_scenes_ground_truth(offline, kb, scenes, domain, variant, seed):
    folder = scenes[(domain, variant, seed)]
    instruction = (folder / "instruction.txt").read_text().strip()
    text = ask(offline, kb, domain, instruction, scene_dir=str(folder))
    truth = (folder / "problem.pddl").read_text()
    parsed = parse_problem(text, "offline", extract_domain(kb, domain))
    expected = parse_problem(truth, "truth", extract_domain(kb, domain))
    assert problem_facts(parsed) == problem_facts(expected), instruction
    assert _without_name(text) == _without_name(truth)
