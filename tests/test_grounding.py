"""Geometry -> facts: the o2p:groundedBy annotations read from the KB, the
relations decided from boxes, and their mapping onto a domain's predicates."""
from __future__ import annotations

import pytest

from owl2pddl import ir
from owl2pddl import vocab as V
from owl2pddl.errors import KBError
from owl2pddl.kb.bundle import bundled_kb_path
from owl2pddl.kb.extract import extract_domain
from owl2pddl.kb.grounding import grounding_triples, parse_grounding, read_grounding
from owl2pddl.kb.store import import_into, load_kb, new_kb
from owl2pddl.pddl.parser import parse_domain
from owl2pddl.perceive.relations import (SceneObject, Tolerances, box, movable_types,
                                         predicate_facts, relation_facts)


@pytest.fixture(scope="module")
def kb():
    return load_kb(bundled_kb_path())


def atoms(facts) -> set[str]:
    return {"(" + " ".join((a.predicate, *(t.name for t in a.args))) + ")" for a in facts}


def objects(kb, kb_id, spec, held=()):
    """SceneObjects from (name, class, label, centre, size) rows, movable as
    the domain's grounding says."""
    domain = extract_domain(kb, kb_id)
    movable = movable_types(domain, read_grounding(kb, kb_id))
    return domain, tuple(SceneObject(n, c, lab, *box(p, s), movable=c in movable, held=n in held)
                         for n, c, lab, p, s in spec)


def facts_of(kb, kb_id, spec, agents=(), held=(), tol=Tolerances()):
    domain, objs = objects(kb, kb_id, spec, held)
    types = {o.name: o.cls for o in objs} | dict(agents)
    rel = relation_facts(objs, [a for a, _ in agents], tol)
    return atoms(predicate_facts(rel, read_grounding(kb, kb_id), domain, types))


# ---------------------------------------------------------------------------
# the annotations


def test_the_bundled_kb_grounds_the_three_scene_domains(kb):
    table = {k: {p: (g.relation, g.order) for p, g in read_grounding(kb, k).items()}
             for k in ("blocksworld", "hanoi", "object-arrangement")}
    assert table == {
        "blocksworld": {"clear": ("top-clear", (0,)), "handempty": ("gripper-empty", (0,)),
                        "holding": ("holds", (0, 1)), "on": ("resting-on", (0, 1)),
                        "ontable": ("on-table", (0,))},
        "hanoi": {"clear": ("top-clear", (0,)), "on": ("resting-on", (0, 1)),
                  "smaller": ("larger-than", (0, 1))},
        "object-arrangement": {"handempty": ("gripper-empty", (0,)), "holding": ("holds", (0, 1)),
                               "in": ("inside", (0, 1)), "on": ("on-surface", (0, 1))},
    }


def test_the_annotation_is_a_plain_string_on_the_predicate_node(kb):
    values = {str(o) for s, o in kb.subject_objects(V.groundedBy)
              if str(s).startswith(V.KB_BASE + "hanoi/")}
    assert values == {"resting-on", "top-clear", "larger-than"}


def test_a_domain_without_annotations_is_a_clear_error(kb):
    with pytest.raises(KBError, match=r"^kitchen: error: domain 'kitchen' has no o2p:groundedBy "
                                      r"annotation on any predicate.*'grounding' table"):
        read_grounding(kb, "kitchen")


BELOW = parse_domain("""(define (domain under) (:types thing)
  (:predicates (below ?x - thing ?y - thing) (free ?x - thing)))""")


def test_an_atom_value_reorders_the_arguments():
    graph = import_into(new_kb(), "under", BELOW)
    graph.addN((*t, graph) for t in grounding_triples(graph, "under",
                                                      {"below": "(resting-on ?y ?x)"}))
    g = read_grounding(graph, "under")["below"]
    assert (g.relation, g.order) == ("resting-on", (1, 0))
    assert g.relation_args(("a", "b")) == ("b", "a") and g.predicate_args(("b", "a")) == ("a", "b")
    top = SceneObject("top", "thing", "", *box((0, 0, 0.06), (0.04, 0.04, 0.04)))
    bottom = SceneObject("bottom", "thing", "", *box((0, 0, 0.02), (0.04, 0.04, 0.04)))
    facts = predicate_facts(relation_facts((top, bottom)), read_grounding(graph, "under"), BELOW,
                            {"top": "thing", "bottom": "thing"})
    assert atoms(facts) == {"(below bottom top)"}


@pytest.mark.parametrize("value, message", [
    ("hovering", r"unknown grounding relation 'hovering' for 'below': expected one of resting-on,"),
    ("top-clear", r"'below' has 2 parameter\(s\) but 'top-clear' relates 1 \(object\)"),
    ("(resting-on ?x ?z)", r"grounding of 'below' names \?z, which is not a parameter of it \(parameters: \?x \?y\)"),
    ("(resting-on ?x ?x)", r"grounding '\(resting-on \?x \?x\)' of 'below' must name each of its parameters \?x \?y once"),
])
def test_a_bad_value_is_refused_at_import(value, message):
    graph = import_into(new_kb(), "under", BELOW)
    with pytest.raises(KBError, match=r"^under:grounding: error: " + message):
        grounding_triples(graph, "under", {"below": value})


def test_grounding_an_undeclared_predicate_is_refused():
    graph = import_into(new_kb(), "under", BELOW)
    with pytest.raises(KBError, match="grounding for undeclared predicate 'levitating'"):
        grounding_triples(graph, "under", {"levitating": "resting-on"})


def test_parse_grounding_accepts_any_case_and_spacing():
    g = parse_grounding("  Resting-On ", "on", ("?x", "?y"))
    assert (g.relation, g.order) == ("resting-on", (0, 1))


# ---------------------------------------------------------------------------
# geometry -> facts

E = 0.045  # a block's edge
CUBE = (E, E, E)
ARM = (("arm", "robot"),)


def test_a_tower_and_a_lone_block(kb):
    spec = [("red", "block", "red", (0, 0, 1.5 * E), CUBE),
            ("blue", "block", "blue", (0.003, -0.004, 0.5 * E), CUBE),
            ("green", "block", "green", (0.1, 0.1, 0.5 * E), CUBE)]
    assert facts_of(kb, "blocksworld", spec, ARM) == {
        "(on red blue)", "(ontable blue)", "(ontable green)", "(clear red)", "(clear green)",
        "(handempty arm)"}


def test_a_block_held_in_the_air_is_held_not_clear_and_the_hand_is_full(kb):
    spec = [("red", "block", "red", (0, 0, 0.3), CUBE),
            ("blue", "block", "blue", (0.2, 0, 0.5 * E), CUBE)]
    assert facts_of(kb, "blocksworld", spec, ARM, held=("red",)) == {
        "(holding arm red)", "(ontable blue)", "(clear blue)"}


def test_a_block_hovering_or_beside_another_is_not_on_it(kb):
    spec = [("red", "block", "red", (0, 0, 1.5 * E + 0.03), CUBE),  # 3 cm gap
            ("blue", "block", "blue", (0, 0, 0.5 * E), CUBE),
            ("green", "block", "green", (0.1, 0, 1.5 * E), CUBE)]  # beside, at block height
    found = facts_of(kb, "blocksworld", spec, ARM)
    assert not {f for f in found if f.startswith("(on ")}
    assert "(ontable red)" not in found and "(clear blue)" in found


def test_the_table_height_may_be_given(kb):
    spec = [("red", "block", "red", (0, 0, 0.2 + 0.5 * E), CUBE)]
    assert "(ontable red)" in facts_of(kb, "blocksworld", spec, ARM)  # lowest bottom is the table
    assert "(ontable red)" not in facts_of(kb, "blocksworld", spec, ARM, tol=Tolerances(table=0.0))


def disk(name, rank, level, x=0.0, y=-0.2):
    r = 0.02 + 0.007 * rank
    return (name, "disk", "", (x, y, 0.01 + 0.02 * level), (2 * r, 2 * r, 0.02))


def peg(name, y):
    return (name, "peg", "", (0.0, y, 0.1), (0.012, 0.012, 0.2))


def test_hanoi_disks_on_pegs_and_the_size_order(kb):
    spec = [peg("peg-left", -0.2), peg("peg-middle", 0.0), peg("peg-right", 0.2),
            disk("d1", 0, 2), disk("d2", 1, 1), disk("d3", 2, 0)]
    found = facts_of(kb, "hanoi", spec)
    assert {f for f in found if not f.startswith("(smaller")} == {
        "(on d3 peg-left)", "(on d2 d3)", "(on d1 d2)",
        "(clear d1)", "(clear peg-middle)", "(clear peg-right)"}
    smaller = {f for f in found if f.startswith("(smaller")}
    assert smaller == {"(smaller d2 d1)", "(smaller d3 d1)", "(smaller d3 d2)"} | {
        f"(smaller {p} {d})" for p in ("peg-left", "peg-middle", "peg-right")
        for d in ("d1", "d2", "d3")}


def test_a_thin_disk_does_not_touch_the_disk_two_below(kb):
    spec = [peg("peg-left", -0.2), disk("d1", 0, 1), disk("d3", 2, 0)]
    spec[1] = ("d1", "disk", "", (0.0, -0.2, 0.03), (0.04, 0.04, 0.02))
    found = facts_of(kb, "hanoi", spec)
    assert "(on d1 d3)" in found and "(on d3 peg-left)" in found and "(on d1 peg-left)" not in found


def test_items_in_a_bowl_on_the_shelf_and_on_a_table_area(kb):
    spec = [("bowl1", "bowl", "", (0.0, 0.0, 0.025), (0.22, 0.22, 0.05)),
            ("apple1", "apple", "", (0.01, 0.02, 0.01 + 0.036), (0.072, 0.072, 0.072)),
            ("shelf1", "shelf", "", (-0.4, 0.0, 0.065), (0.18, 0.7, 0.13)),
            ("fork1", "fork", "", (-0.4, 0.1, 0.134), (0.17, 0.026, 0.008)),
            ("table-left", "table-area", "", (0.0, -0.4, 0.0), (0.5, 0.3, 0.0)),
            ("table-right", "table-area", "", (0.0, 0.4, 0.0), (0.5, 0.3, 0.0)),
            ("banana1", "banana", "", (0.05, 0.35, 0.016), (0.17, 0.036, 0.032)),
            ("pear1", "pear", "", (0.05, 0.35, 0.032 + 0.033), (0.066, 0.066, 0.066))]
    found = facts_of(kb, "object-arrangement", spec, (("arm1", "arm"),),
                     tol=Tolerances(table=0.0))
    # the pear rests on the banana: that is no fact of this domain
    assert found == {"(in apple1 bowl1)", "(on fork1 shelf1)", "(on banana1 table-right)",
                     "(handempty arm1)"}


def test_arguments_must_have_the_parameter_types():
    domain = parse_domain("""(define (domain d) (:types block cup)
      (:predicates (on ?x - block ?y - block)))""")
    from owl2pddl.kb.grounding import Grounding
    facts = {("resting-on", ("b1", "c1")), ("resting-on", ("b1", "b2"))}
    out = predicate_facts(facts, {"on": Grounding("on", "resting-on", (0, 1))}, domain,
                          {"b1": "block", "b2": "block", "c1": "cup"})
    assert out == (ir.Atom("on", (ir.Const("b1"), ir.Const("b2"))),)


def test_the_movable_types_follow_the_grounding(kb):
    domain = extract_domain(kb, "hanoi")
    assert movable_types(domain, read_grounding(kb, "hanoi")) == {"disk"}
    domain = extract_domain(kb, "object-arrangement")
    movable = movable_types(domain, read_grounding(kb, "object-arrangement"))
    assert {"apple", "fruit", "fork", "item"} <= movable and not {"bowl", "shelf"} & movable


def test_overlapping_boxes_side_by_side_are_not_inside_or_threaded(kb):
    """Regressions from generated scenes: a banana beside a lying cucumber
    (their boxes overlap) is not in it; a flat knife whose box covers a
    short lemon is not threaded on it as on a peg."""
    spec = [("banana1", "banana", "", (-0.0311, 0.3019, 0.0165), (0.1673, 0.0375, 0.032)),
            ("cucumber1", "cucumber", "", (-0.1028, 0.3208, 0.0233), (0.1684, 0.0406, 0.044)),
            ("knife1", "knife", "", (-0.0883, -0.3094, 0.0045), (0.1873, 0.0246, 0.008)),
            ("lemon1", "lemon", "", (-0.1671, -0.307, 0.0272), (0.0548, 0.0598, 0.052)),
            ("table-left", "table-area", "", (0.0, -0.28, 0.0), (0.46, 0.28, 0.0)),
            ("table-right", "table-area", "", (0.0, 0.28, 0.0), (0.46, 0.28, 0.0))]
    found = facts_of(kb, "object-arrangement", spec, (("arm1", "arm"),), tol=Tolerances(table=0.0))
    assert found == {"(on banana1 table-right)", "(on cucumber1 table-right)",
                     "(on knife1 table-left)", "(on lemon1 table-left)", "(handempty arm1)"}


def test_a_small_measured_difference_still_orders_sizes(kb):
    """Same-coloured disks whose widths the detector reads 0.5 mm apart."""
    spec = [peg("peg-left", -0.2), ("d2", "disk", "", (0, -0.2, 0.01), (0.0964, 0.0964, 0.02)),
            ("d1", "disk", "", (0, -0.2, 0.03), (0.0959, 0.0959, 0.02))]
    assert "(smaller d2 d1)" in facts_of(kb, "hanoi", spec)
    assert "(smaller d1 d2)" not in facts_of(kb, "hanoi", spec)
