"""The controlled-language goal parser: every instruction template of the
scene generator, reasonable variations, and clear refusals."""
from __future__ import annotations

import pytest

from owl2pddl.kb.bundle import bundled_kb_path
from owl2pddl.kb.extract import extract_domain
from owl2pddl.kb.glosses import read_glosses
from owl2pddl.kb.grounding import read_grounding
from owl2pddl.kb.store import load_kb
from owl2pddl.perceive.goal import GoalContext, read_goal
from owl2pddl.perceive.language import InstructionError, parse_instruction
from owl2pddl.perceive.lexicon import Lexicon, gloss_head, plural
from owl2pddl.perceive.relations import SceneObject, box, movable_types, relation_facts
from owl2pddl.sim.instructions import TEMPLATES, Goal, wordings
from owl2pddl.sim.truth import atom


@pytest.fixture(scope="module")
def kb():
    return load_kb(bundled_kb_path())


class World:
    """A hand-built scene of one bundled domain, and its goal reader."""

    def __init__(self, kb, kb_id, rows):
        self.domain = extract_domain(kb, kb_id)
        self.grounding = read_grounding(kb, kb_id)
        self.glosses = read_glosses(kb, kb_id).get("types", {})
        movable = movable_types(self.domain, self.grounding)
        self.objects = tuple(SceneObject(n, c, lab, *box(p, s), movable=c in movable)
                             for n, c, lab, p, s in rows)
        self.facts = relation_facts(self.objects, ())

    def goal(self, text: str) -> set[str]:
        ctx = GoalContext(self.domain, self.grounding, self.objects, self.facts)
        return {"(" + " ".join((a.predicate, *(t.name for t in a.args))) + ")"
                for a in read_goal(text, ctx, self.glosses)}

    def refusal(self, text: str) -> InstructionError:
        with pytest.raises(InstructionError) as caught:
            self.goal(text)
        return caught.value


E = 0.045
CUBE = (E, E, E)


@pytest.fixture(scope="module")
def blocks(kb):
    # red on blue; green, orange and two pink blocks alone
    return World(kb, "blocksworld", [
        ("red", "block", "red", (0.0, -0.2, 1.5 * E), CUBE),
        ("blue", "block", "blue", (0.0, -0.2, 0.5 * E), CUBE),
        ("green", "block", "green", (0.0, 0.0, 0.5 * E), CUBE),
        ("orange", "block", "orange", (0.0, 0.1, 0.5 * E), CUBE),
        ("b5", "block", "pink", (0.1, 0.2, 0.5 * E), CUBE),
        ("b6", "block", "pink", (-0.1, 0.2, 0.5 * E), CUBE)])


def disk(name, rank, level, y, label):
    r = 0.02 + 0.007 * rank
    return (name, "disk", label, (-0.04, y, 0.01 + 0.02 * level), (2 * r, 2 * r, 0.02))


PEGS = [(f"peg-{w}", "peg", "", (-0.04, y, 0.1), (0.012, 0.012, 0.2))
        for w, y in (("left", -0.24), ("middle-left", -0.08), ("middle-right", 0.08),
                     ("right", 0.24))]


@pytest.fixture(scope="module")
def hanoi(kb):
    # four pegs; d4 (bottom), d3, d2, d1 on the left one
    return World(kb, "hanoi", PEGS + [disk("d1", 0, 3, -0.24, "red"), disk("d2", 1, 2, -0.24, "blue"),
                                      disk("d3", 2, 1, -0.24, "green"),
                                      disk("d4", 3, 0, -0.24, "cyan")])


@pytest.fixture(scope="module")
def spread(kb):
    # d3 (bottom), d2, d1 on the left peg; d4 alone on the right peg
    return World(kb, "hanoi", PEGS + [disk("d1", 0, 2, -0.24, "red"), disk("d2", 1, 1, -0.24, "blue"),
                                      disk("d3", 2, 0, -0.24, "green"),
                                      disk("d4", 3, 0, 0.24, "cyan")])


@pytest.fixture(scope="module")
def kitchen(kb):
    return World(kb, "object-arrangement", [
        ("apple1", "apple", "red", (0.0, -0.3, 0.036), (0.072,) * 3),
        ("banana1", "banana", "yellow", (0.1, 0.0, 0.016), (0.17, 0.036, 0.032)),
        ("carrot1", "carrot", "orange", (-0.1, 0.0, 0.014), (0.14, 0.028, 0.028)),
        ("fork1", "fork", "azure", (0.1, 0.3, 0.004), (0.17, 0.026, 0.008)),
        ("fork2", "fork", "azure", (-0.1, 0.3, 0.004), (0.17, 0.026, 0.008)),
        ("knife1", "knife", "silver", (0.0, 0.35, 0.004), (0.19, 0.022, 0.008)),
        ("bowl1", "bowl", "blue", (0.1, -0.15, 0.025), (0.22, 0.22, 0.05)),
        ("basket1", "basket", "magenta", (-0.1, 0.15, 0.03), (0.26, 0.2, 0.06)),
        ("shelf1", "shelf", "black", (-0.35, 0.0, 0.065), (0.18, 0.7, 0.13)),
        ("table-left", "table-area", "", (0.0, -0.27, 0.0), (0.4, 0.27, 0.0)),
        ("table-centre", "table-area", "", (0.0, 0.0, 0.0), (0.4, 0.27, 0.0)),
        ("table-right", "table-area", "", (0.0, 0.27, 0.0), (0.4, 0.27, 0.0))])


# ---------------------------------------------------------------------------
# every wording of every goal kind the generator writes means its goal

CASES = {
    "stack": ("blocks", (("top", "green"), ("bottom", "orange")), [("on", "green", "orange")]),
    "tower": ("blocks", (("tower", ("green", "orange", "blue")),),
              [("on", "green", "orange"), ("on", "orange", "blue")]),
    "table": ("blocks", (("block", "red"),), [("ontable", "red")]),
    "clear": ("blocks", (("block", "blue"),), [("clear", "blue")]),
    "all-table": ("blocks", (("colour", "pink"),), [("ontable", "b5"), ("ontable", "b6")]),
    "tower-to": ("hanoi", (("peg", "middle-right"),),
                 [("on", "d4", "peg-middle-right"), ("on", "d3", "d4"), ("on", "d2", "d3"),
                  ("on", "d1", "d2")]),
    "gather": ("spread", (("peg", "middle-left"),),
               [("on", "d4", "peg-middle-left"), ("on", "d3", "d4"), ("on", "d2", "d3"),
                ("on", "d1", "d2")]),
    "disk-to": ("hanoi", (("disk", "smallest"), ("peg", "middle-left")),
                [("on", "d1", "peg-middle-left")]),
    "clear-peg": ("spread", (("peg", "right"),), [("clear", "peg-right")]),
    "class-in": ("kitchen", (("singular", "piece of fruit"), ("plural", "fruits"),
                             ("container", "bowl")),
                 [("in", "apple1", "bowl1"), ("in", "banana1", "bowl1")]),
    "items-in": ("kitchen", (("items", ("the apple", "the carrot", "the knife")),
                             ("container", "basket")),
                 [("in", "apple1", "basket1"), ("in", "carrot1", "basket1"),
                  ("in", "knife1", "basket1")]),
    "class-on": ("kitchen", (("singular", "piece of cutlery"), ("plural", "pieces of cutlery"),
                             ("place", "the shelf")),
                 [("on", "fork1", "shelf1"), ("on", "fork2", "shelf1"), ("on", "knife1", "shelf1")]),
    "items-on": ("kitchen", (("items", ("the banana", "the apple")),
                             ("place", "the right side of the table")),
                 [("on", "banana1", "table-right"), ("on", "apple1", "table-right")]),
}


def test_every_goal_kind_of_the_generator_is_covered():
    assert set(CASES) == set(TEMPLATES)


@pytest.mark.parametrize("kind", sorted(CASES))
def test_every_wording_means_the_goal(kind, request):
    world_name, slots, facts = CASES[kind]
    world = request.getfixturevalue(world_name)
    goal = Goal(kind, slots, tuple(atom(*f) for f in facts))
    expected = {"(" + " ".join(f) + ")" for f in facts}
    texts = wordings(goal)
    assert len(texts) == len(TEMPLATES[kind])
    for text in texts:
        assert world.goal(text) == expected, text


# ---------------------------------------------------------------------------
# variations


@pytest.mark.parametrize("text, expected", [
    ("stack the red block on the green block", {"(on red green)"}),
    ("Please put the red block onto the green one.", {"(on red green)"}),
    ("put red on top of green", {"(on red green)"}),
    ("place the red block upon the green block", {"(on red green)"}),
    ("put the red block on the green block, then the orange block on the red one",
     {"(on red green)", "(on orange red)"}),
    ("put the red block on the green block and the orange block on the red block",
     {"(on red green)", "(on orange red)"}),
    ("pick up the orange block and put it on the blue block", {"(on orange blue)"}),
    ("build a tower with orange on top of green on top of red", {"(on orange green)",
                                                                 "(on green red)"}),
    ("make a tower of red, green and orange from the top down", {"(on red green)",
                                                                 "(on green orange)"}),
    ("stack the blocks so that green is on orange and orange is on blue",
     {"(on green orange)", "(on orange blue)"}),
    ("move the tower onto the orange block", {"(on blue orange)", "(on red blue)"}),
    ("put the orange block on the tower", {"(on orange red)"}),  # onto its top
    ("put both pink blocks on the table", {"(ontable b5)", "(ontable b6)"}),
    ("make sure nothing is on top of the blue block", {"(clear blue)"}),
    ("take everything off the blue block", {"(clear blue)"}),
])
def test_blocks_variations(blocks, text, expected):
    assert blocks.goal(text) == expected


@pytest.mark.parametrize("text, expected", [
    ("move the whole tower to the middle-left peg",
     {"(on d4 peg-middle-left)", "(on d3 d4)", "(on d2 d3)", "(on d1 d2)"}),
    ("move the tower from the left peg to the middle right peg",
     {"(on d4 peg-middle-right)", "(on d3 d4)", "(on d2 d3)", "(on d1 d2)"}),
    ("put the largest disk on the middle-left peg", {"(on d4 peg-middle-left)"}),
    ("put the red disk onto the rightmost peg", {"(on d1 peg-right)"}),
    ("transfer all the rings onto the middle-left rod",  # glosses: ring = disk, rod = peg
     {"(on d4 peg-middle-left)", "(on d3 d4)", "(on d2 d3)", "(on d1 d2)"}),
])
def test_hanoi_variations(hanoi, text, expected):
    assert hanoi.goal(text) == expected


@pytest.mark.parametrize("text, expected", [
    ("move the tower from the left peg to the middle-right peg",
     {"(on d3 peg-middle-right)", "(on d2 d3)", "(on d1 d2)"}),
    ("place the blue disk on the cyan one", {"(on d2 d4)"}),
    ("empty the left peg", {"(clear peg-left)"}),
    ("stack all the disks on the left peg",  # largest at the bottom
     {"(on d4 peg-left)", "(on d3 d4)", "(on d2 d3)", "(on d1 d2)"}),
])
def test_hanoi_spread_variations(spread, text, expected):
    assert spread.goal(text) == expected


def test_the_tower_is_ambiguous_when_the_disks_are_spread(spread):
    error = spread.refusal("move the whole tower to the middle-left peg")
    assert (error.reason.code, error.reason.message) == (
        "ambiguous", "'the whole tower': the scene has 2 towers; say which (from the ... peg)")


@pytest.mark.parametrize("text, expected", [
    ("put all the fruits in the bowl", {"(in apple1 bowl1)", "(in banana1 bowl1)"}),
    ("put all the food inside the basket", {"(in apple1 basket1)", "(in banana1 basket1)",
                                             "(in carrot1 basket1)"}),
    ("put every piece of cutlery in the bowl", {"(in fork1 bowl1)", "(in fork2 bowl1)",
                                                "(in knife1 bowl1)"}),
    ("place each fork into the basket", {"(in fork1 basket1)", "(in fork2 basket1)"}),
    ("put the forks on the shelf", {"(on fork1 shelf1)", "(on fork2 shelf1)"}),
    ("place the apple and the banana in the basket", {"(in apple1 basket1)",
                                                      "(in banana1 basket1)"}),
    ("put the apple, the banana and the carrot into the bowl",
     {"(in apple1 bowl1)", "(in banana1 bowl1)", "(in carrot1 bowl1)"}),
    ("put the apple in the bowl and the carrot on the shelf", {"(in apple1 bowl1)",
                                                               "(on carrot1 shelf1)"}),
    ("move the knife to the centre of the table", {"(on knife1 table-centre)"}),
    ("put the banana on the left side of the table", {"(on banana1 table-left)"}),
    ("move the carrot to the bowl", {"(in carrot1 bowl1)"}),
])
def test_kitchen_variations(kitchen, text, expected):
    assert kitchen.goal(text) == expected


# ---------------------------------------------------------------------------
# refusals: one line, the word or phrase, a stable code


@pytest.mark.parametrize("text, stage, code, words", [
    ("fly the red block to the moon", "parse", "unknown-word", "cannot read 'fly'"),
    ("put the purple block on the red block", "parse", "unknown-word", "cannot read 'purple'"),
    ("put the block on the red block", "detect", "ambiguous", "could be any of"),
    ("put the pink block on the red block", "detect", "ambiguous", "b5, b6"),
    ("put the red block", "parse", "no-target", "does not say where"),
    ("pick up the red block", "parse", "no-target", "not where to put it"),
    ("put it on the red block", "parse", "dangling-pronoun", "refers to nothing"),
    ("put the red block on the green block, then red on orange", "parse", "contradiction",
     "puts red both on green and on orange"),
    ("stack all the pink blocks on the green block", "parse", "ambiguous-order",
     "in which order"),
    ("make a tower of red, green and orange", "parse", "unexpected-word",
     "expected 'from the bottom up'"),
    ("put the red block on on the green block", "parse", "unexpected-word",
     "expected an object"),
    ("", "parse", "no-goal", "says nothing"),
])
def test_blocks_refusals(blocks, text, stage, code, words):
    error = blocks.refusal(text)
    assert (error.reason.stage, error.reason.code) == (stage, code)
    assert words in error.reason.message and "\n" not in str(error)
    assert str(error).startswith("instruction: error: ")


def test_a_relation_the_domain_has_no_predicate_for_is_refused(kitchen):
    error = kitchen.refusal("put the bowl on the shelf")
    assert (error.reason.stage, error.reason.code) == ("check", "no-predicate")
    assert "no predicate for a bowl on a shelf" in error.reason.message
    error = kitchen.refusal("put the apple on the table")  # three table areas: which?
    assert error.reason.code == "ambiguous"


def test_a_noun_known_by_its_gloss_but_absent_from_the_scene(kitchen):
    error = kitchen.refusal("put the vegetables in the crate")  # a box, by its gloss: none here
    assert (error.reason.stage, error.reason.code) == ("detect", "not-seen")
    assert "'the crate': no such object in the scene" in error.reason.message


def test_the_top_of_a_tower_cannot_go_on_the_tower(blocks):
    assert blocks.refusal("put the red block on the tower").reason.code == "self-placement"


def test_hanoi_refuses_an_unsaid_peg_position(hanoi):
    assert hanoi.refusal("move the tower to the middle peg").reason.code == "ambiguous"  # 4 pegs


# ---------------------------------------------------------------------------
# the lexicon


def test_plurals_and_gloss_nouns():
    assert [plural(w) for w in ("block", "box", "knife", "cherry", "dish", "tomato", "cutlery")] \
        == ["blocks", "boxes", "knives", "cherries", "dishes", "tomatoes", "cutlery"]
    assert gloss_head("a vertical rod standing on the puzzle base") == "rod"
    assert gloss_head("a woven or wire basket") == "basket"
    assert gloss_head("a cube-shaped toy block, usually told apart by its colour") == "block"
    assert gloss_head("anything a disk can rest on") is None


def test_a_word_can_be_a_colour_and_a_fruit(kb):
    domain = extract_domain(kb, "object-arrangement")
    lexicon = Lexicon.build(domain, {}, ["orange"])
    (placement,) = parse_instruction("put the orange in the bowl", lexicon)
    assert (placement.theme.head, placement.theme.labels) == ("orange", ())
    (placement,) = parse_instruction("put the orange carrot in the bowl", lexicon)
    assert (placement.theme.head, placement.theme.labels) == ("carrot", ("orange",))


def test_a_long_instruction_does_not_hit_the_recursion_limit(blocks):
    text = " and ".join(["put the red block on the green block"] * 3000)
    assert blocks.goal(text) == {"(on red green)"}


def test_deeply_nested_phrases_are_refused_not_a_recursion_error(blocks):
    text = "move " + "the tower of " * 2000 + "blocks onto the green block"
    assert blocks.refusal(text).reason.code == "unexpected-word"
