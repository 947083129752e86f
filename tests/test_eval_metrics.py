"""The evaluation metrics on hand-built cases: F1 over objects, init and goal
(with empty predictions, duplicated facts, case, renamed objects), F_syn,
name alignment, equivalence up to renaming (pins, types, refinement-blind
cases, the budget), the assignment solver, unparseable files, and F_plan /
F_plan_gt through the planner."""
from __future__ import annotations

import itertools
import random
import re

import pytest

from owl2pddl.eval import metrics
from owl2pddl.eval.align import align, pin_words
from owl2pddl.eval.assign import max_weight_assignment
from owl2pddl.eval.facts import problem_facts
from owl2pddl.eval.iso import DIFFERENT, EQUIVALENT, UNDECIDED
from owl2pddl.eval.score import Domains, Prediction, ScoreOptions, score_item
from owl2pddl.eval.suite import SuiteItem
from owl2pddl.pddl.parser import parse_domain, parse_problem

from conftest import REPO

DOMAINS = REPO / "ontologies" / "domains"
_PARSED: dict[str, object] = {}


def domain(kb_id: str):
    if kb_id not in _PARSED:
        _PARSED[kb_id] = parse_domain((DOMAINS / kb_id / "domain.pddl").read_text(), kb_id)
    return _PARSED[kb_id]


def example(kb_id: str, name: str = "p01") -> str:
    return (DOMAINS / kb_id / f"{name}.pddl").read_text()


def facts(text: str, kb_id: str = "blocksworld"):
    return problem_facts(parse_problem(text, "<test>", domain(kb_id)))


def bw(objects: str, init: str, goal: str) -> str:
    return (f"(define (problem t) (:domain blocksworld) (:objects {objects}) "
            f"(:init {init}) (:goal (and {goal})))")


def rename(text: str, mapping: dict[str, str]) -> str:
    """Whole-word renaming of object names in a problem text."""
    pattern = re.compile(r"(?<![\w-])(" + "|".join(map(re.escape, mapping)) + r")(?![\w-])")
    return pattern.sub(lambda m: mapping[m.group(1)], text)


TRUTH = bw("arm - robot a b c - block", "(handempty arm) (ontable a) (on b a) (clear b) "
           "(ontable c) (clear c)", "(on a c) (on b a)")


# --- F1 (paper eq. 1) --------------------------------------------------------


def test_f1_counts_true_predicted_and_truth_items():
    score = metrics.f1_score(frozenset("abcd"), frozenset("abxyz"))
    assert (score.true, score.predicted, score.truth) == (2, 4, 5)
    assert score.precision == pytest.approx(0.5) and score.recall == pytest.approx(0.4)
    assert score.f1 == pytest.approx(2 * 0.5 * 0.4 / 0.9)


def test_f1_of_empty_sets():
    assert metrics.f1_score(frozenset(), frozenset()).f1 == 1.0  # nothing to find, nothing claimed
    assert metrics.f1_score(frozenset(), frozenset("a")).f1 == 0.0  # an empty prediction
    assert metrics.f1_score(frozenset("a"), frozenset()).f1 == 0.0  # claims where there is nothing
    assert metrics.f1_score(frozenset("a"), frozenset("b")).f1 == 0.0
    unparsed = metrics.f1_score(None, frozenset())
    assert (unparsed.f1, unparsed.parsed) == (0.0, False)  # no parse scores 0, always


def test_identical_problems_score_one_on_every_part():
    truth = facts(TRUTH)
    for f1 in (metrics.f1_objects, metrics.f1_init, metrics.f1_goal):
        assert f1(truth, truth).f1 == 1.0


def test_duplicated_facts_count_once():
    doubled = bw("arm - robot a b c - block", "(handempty arm) (ontable a) (on b a) (on b a) "
                 "(clear b) (ontable c) (clear c) (clear c)", "(on a c) (on b a) (on a c)")
    score = metrics.f1_init(facts(doubled), facts(TRUTH))
    assert (score.true, score.predicted, score.truth, score.f1) == (6, 6, 6, 1.0)
    assert metrics.f1_goal(facts(doubled), facts(TRUTH)).f1 == 1.0


def test_an_empty_prediction_scores_zero_but_an_empty_truth_part_is_matched():
    empty = "(define (problem t) (:domain blocksworld) (:objects) (:init) (:goal (and)))"
    assert metrics.f1_objects(facts(empty), facts(TRUTH)).f1 == 0.0
    assert metrics.f1_init(facts(empty), facts(TRUTH)).f1 == 0.0
    assert metrics.f1_goal(facts(empty), facts(TRUTH)).f1 == 0.0
    no_init = bw("arm - robot a b c - block", "", "(on a c) (on b a)")
    assert metrics.f1_init(facts(no_init), facts(no_init)).f1 == 1.0


def test_missing_and_extra_facts_lower_precision_and_recall():
    guess = bw("arm - robot a b c - block", "(handempty arm) (ontable a) (on b a) (clear a)",
               "(on a c)")
    init = metrics.f1_init(facts(guess), facts(TRUTH))
    assert (init.true, init.predicted, init.truth) == (3, 4, 6)
    goal = metrics.f1_goal(facts(guess), facts(TRUTH))
    assert (goal.true, goal.predicted, goal.truth) == (1, 1, 2)
    assert goal.precision == 1.0 and goal.recall == 0.5


def test_objects_need_name_and_type():
    truth = facts(example("object-arrangement"), "object-arrangement")
    wrong_type = example("object-arrangement").replace("apple1 - apple", "apple1 - fruit")
    score = metrics.f1_objects(facts(wrong_type, "object-arrangement"), truth)
    assert (score.true, score.predicted, score.truth) == (6, 7, 7)


def test_names_compare_case_insensitively():
    shouted = bw("ARM - robot A B C - block", "(HANDEMPTY ARM) (ontable A) (on B A) (clear B) "
                 "(ontable C) (clear C)", "(on A C) (on B A)")
    for f1 in (metrics.f1_objects, metrics.f1_init, metrics.f1_goal):
        assert f1(facts(shouted), facts(TRUTH)).f1 == 1.0


def test_nested_goal_conjunctions_are_flattened():
    nested = TRUTH.replace("(:goal (and (on a c) (on b a)))", "(:goal (and (and (on a c)) (on b a)))")
    assert nested != TRUTH
    assert metrics.f1_goal(facts(nested), facts(TRUTH)).f1 == 1.0


def test_f_syn_weights_problem_and_domain_equally():
    assert metrics.f_syn(True, True) == 1.0
    assert metrics.f_syn(False, True) == metrics.f_syn(True, False) == 0.5
    assert metrics.f_syn(False, False) == 0.0


# --- renamed objects: alignment and equivalence ------------------------------

HANOI_RENAMES = {"d1": "small", "d2": "medium", "d3": "large", "peg-left": "pa",
                 "peg-middle": "pb", "peg-right": "pc"}


def test_renamed_objects_lose_exact_f1_but_align_and_are_equivalent():
    text = example("hanoi")
    truth, renamed = facts(text, "hanoi"), facts(rename(text, HANOI_RENAMES), "hanoi")
    assert metrics.f1_init(renamed, truth).f1 == 0.0
    pins = pin_words(truth, domain("hanoi"))
    aligned, alignment = metrics.aligned_facts(renamed, truth, pins)
    assert dict(alignment.pairs) == {v: k for k, v in HANOI_RENAMES.items()}
    for f1 in (metrics.f1_objects, metrics.f1_init, metrics.f1_goal):
        assert f1(aligned, truth).f1 == 1.0
    verdict = metrics.equivalence(renamed, truth, pins)
    assert verdict.verdict == EQUIVALENT
    assert dict(verdict.mapping) == {v: k for k, v in HANOI_RENAMES.items()}


def test_identical_problems_align_by_identity():
    truth = facts(example("object-arrangement", "p02"), "object-arrangement")
    alignment = align(truth, truth, frozenset())
    assert all(g == t for g, t in alignment.pairs) and not alignment.unmatched
    assert len(alignment.pairs) == len(truth.objects)


def test_colour_names_are_pinned():
    text = example("blocksworld")  # red, blue, green blocks
    truth = facts(text)
    pins = pin_words(truth, domain("blocksworld"))
    assert pins == {"red", "blue", "green"}
    plain = facts(rename(text, {"red": "b1", "blue": "b2", "green": "b3"}))
    assert metrics.equivalence(plain, truth, pins).verdict == DIFFERENT
    swapped = facts(rename(text, {"red": "blue", "blue": "red"}))
    assert metrics.equivalence(swapped, truth, pins).verdict == DIFFERENT
    described = facts(rename(text, {"red": "red-block", "blue": "blue_cube", "green": "green2"}))
    assert metrics.equivalence(described, truth, pins).verdict == EQUIVALENT
    aligned, _ = metrics.aligned_facts(described, truth, pins)
    assert metrics.f1_init(aligned, truth).f1 == 1.0


def test_a_type_name_is_not_a_pinned_colour():
    truth = facts(example("object-arrangement"), "object-arrangement")  # orange1 - orange
    assert pin_words(truth, domain("object-arrangement")) == frozenset()


def test_equivalence_respects_types_facts_and_object_count():
    truth = facts(TRUTH)
    other_fact = facts(TRUTH.replace("(on b a) (clear b)", "(on b c) (clear b)"))
    assert metrics.equivalence(other_fact, truth, frozenset()).verdict == DIFFERENT
    other_goal = facts(TRUTH.replace("(on a c) (on b a)))", "(on c a) (on b a)))"))
    assert metrics.equivalence(other_goal, truth, frozenset()).verdict == DIFFERENT
    swapped = facts(rename(TRUTH, {"a": "c", "c": "a"}))
    assert swapped != truth
    assert metrics.equivalence(swapped, truth, frozenset()).verdict == EQUIVALENT
    goal_as_init = facts(bw("arm - robot a b c - block", "(handempty arm) (ontable a) "
                            "(on b a) (clear b) (ontable c) (clear c) (on a c)", "(on b a)"))
    assert metrics.equivalence(goal_as_init, truth, frozenset()).verdict == DIFFERENT
    extra = facts(TRUTH.replace("a b c - block", "a b c d - block"))
    assert metrics.equivalence(extra, truth, frozenset()).verdict == DIFFERENT
    typed = facts(example("object-arrangement"), "object-arrangement")
    retyped = facts(example("object-arrangement").replace("carrot1 - carrot", "carrot1 - tomato"),
                    "object-arrangement")
    assert metrics.equivalence(retyped, typed, frozenset()).verdict == DIFFERENT
    assert metrics.equivalence(None, truth, frozenset()).verdict == DIFFERENT


def _cycles(*lengths: int, prefix: str = "x") -> str:
    """Blocks in directed `on` cycles: every block has one block on it and
    sits on one, so colour refinement alone cannot tell cycle lengths apart."""
    names, init = [], []
    for c, n in enumerate(lengths):
        ring = [f"{prefix}{c}-{i}" for i in range(n)]
        names += ring
        init += [f"(on {ring[i]} {ring[(i + 1) % n]})" for i in range(n)]
    return bw(f"arm - robot {' '.join(names)} - block", " ".join(init), "(handempty arm)")


def test_equivalence_decides_what_refinement_cannot():
    six = facts(_cycles(6))
    two_threes = metrics.equivalence(facts(_cycles(3, 3)), six, frozenset())
    assert two_threes.verdict == DIFFERENT
    assert two_threes.refinements > 1  # refinement alone saw no difference
    renamed = facts(_cycles(6, prefix="y"))
    verdict = metrics.equivalence(renamed, six, frozenset())
    assert verdict.verdict == EQUIVALENT
    mapping = dict(verdict.mapping)
    assert {f.renamed(mapping) for f in renamed.facts} == six.facts
    assert verdict.refinements > 1


def test_equivalence_is_deterministic_and_bounded():
    names = [f"b{i}" for i in range(30)]
    text = bw(f"arm - robot {' '.join(names)} - block", "(handempty arm) "
              + " ".join(f"(ontable {n}) (clear {n})" for n in names), "(on b0 b1)")
    shuffled = names[:]
    random.Random(7).shuffle(shuffled)
    other = facts(rename(text, dict(zip(names, (f"k{n[1:]}" for n in shuffled)))))
    truth = facts(text)
    first = metrics.equivalence(other, truth, frozenset())
    assert first.verdict == EQUIVALENT
    assert first == metrics.equivalence(other, truth, frozenset())
    assert first.refinements > 1  # 28 interchangeable blocks: one choice each
    assert metrics.equivalence(other, truth, frozenset(), budget=5).verdict == UNDECIDED


# --- the assignment solver ----------------------------------------------------


def _brute_force(weights):
    rows, cols = len(weights), len(weights[0])
    if rows <= cols:
        return max(sum(weights[r][c] for r, c in enumerate(p))
                   for p in itertools.permutations(range(cols), rows))
    return max(sum(weights[r][c] for c, r in enumerate(p))
               for p in itertools.permutations(range(rows), cols))


@pytest.mark.parametrize("shape", [(1, 1), (3, 3), (4, 4), (5, 5), (2, 5), (5, 3), (6, 6)])
def test_assignment_is_optimal(shape):
    rng = random.Random(sum(shape))
    for _ in range(25):
        weights = [[rng.randint(0, 9) for _ in range(shape[1])] for _ in range(shape[0])]
        chosen = max_weight_assignment(weights)
        cols = [c for c in chosen if c is not None]
        assert len(cols) == len(set(cols)) == min(shape)
        assert sum(weights[r][c] for r, c in enumerate(chosen) if c is not None) == _brute_force(weights)
        assert chosen == max_weight_assignment(weights)


def test_assignment_of_empty_matrices():
    assert max_weight_assignment([]) == []
    assert max_weight_assignment([[], []]) == [None, None]


# --- whole items: unparseable and missing predictions ------------------------


@pytest.fixture(scope="module")
def kb_domains():
    return Domains()


def _item(kb_id: str, name: str = "p01") -> SuiteItem:
    path = DOMAINS / kb_id / f"{name}.pddl"
    return SuiteItem(f"{kb_id}-{name}", path.parent, kb_id, "plain", "", path.read_text(), path)


NO_PLAN = ScoreOptions(plan=False)


def test_an_unparseable_prediction_scores_zero_with_a_parse_reason(kb_domains):
    for text in ("(define (problem", "", "(define (problem t) (:domain hanoi))",
                 TRUTH.replace("(clear b)", "(clear b b)"), "\ufffd\x00 binary"):
        doc = score_item(_item("blocksworld"), Prediction(text, source="p.pddl"), kb_domains, NO_PLAN)
        m = doc["metrics"]
        assert m["f_syn_problem"] == 0.0 and m["f_syn_domain"] == 1.0 and m["f_syn"] == 0.5
        assert all(m[k] == 0.0 for k in ("f1_objects", "f1_init", "f1_goal", "equivalence",
                                         "f1_objects_aligned", "f1_init_aligned", "f1_goal_aligned"))
        assert [r["code"] for r in doc["reasons"]] == ["problem-syntax"]


def test_a_missing_prediction_scores_zero_everywhere(kb_domains):
    doc = score_item(_item("hanoi"), Prediction(None, source="DIR/hanoi-p01.pddl"), kb_domains,
                     ScoreOptions())
    assert set(doc["metrics"].values()) == {0.0}
    assert [r["code"] for r in doc["reasons"]] == ["no-prediction"]


def test_an_unparseable_generated_domain_fails_both_syntax_checks(kb_domains):
    doc = score_item(_item("blocksworld"), Prediction(example("blocksworld"), "(define (domain"),
                     kb_domains, NO_PLAN)
    assert doc["metrics"]["f_syn"] == 0.0 and doc["metrics"]["f1_init"] == 0.0
    assert [r["code"] for r in doc["reasons"]] == ["domain-syntax"]


def test_the_ground_truth_scores_one_everywhere(kb_domains):
    doc = score_item(_item("object-arrangement", "p02"),
                     Prediction(example("object-arrangement", "p02")), kb_domains, NO_PLAN)
    assert {k: v for k, v in doc["metrics"].items() if v is not None} == {
        k: 1.0 for k in doc["metrics"] if k not in ("f_plan", "f_plan_gt")}
    assert doc["metrics"]["f_plan"] is None and doc["equivalence"]["verdict"] == EQUIVALENT


# --- F_plan and F_plan_gt (need compiler/plan.py and a planner) ---------------


@pytest.mark.slow
def test_f_plan_and_f_plan_gt_on_the_ground_truth_and_on_a_renaming(kb_domains):
    item = _item("hanoi")
    same = score_item(item, Prediction(example("hanoi")), kb_domains)["metrics"]
    assert (same["f_plan"], same["f_plan_gt"]) == (1.0, 1.0)
    renamed = score_item(item, Prediction(rename(example("hanoi"), HANOI_RENAMES)), kb_domains)
    assert (renamed["metrics"]["f_plan"], renamed["metrics"]["f_plan_gt"]) == (1.0, 1.0)
    assert any("small" in step for step in renamed["plan"]["steps"])


@pytest.mark.slow
def test_f_plan_gt_fails_a_solvable_problem_with_the_wrong_goal(kb_domains):
    wrong_goal = example("blocksworld").replace("(on blue green)\n    (on red blue)",
                                                "(on green blue)")
    assert wrong_goal != example("blocksworld")
    doc = score_item(_item("blocksworld"), Prediction(wrong_goal), kb_domains)
    assert (doc["metrics"]["f_plan"], doc["metrics"]["f_plan_gt"]) == (1.0, 0.0)
    assert doc["plan"]["ground_truth_reasons"]


@pytest.mark.slow
def test_f_plan_is_zero_for_an_unsolvable_problem(kb_domains):
    # The largest disk onto the smallest: no plan exists.
    impossible = example("hanoi").replace("(on d3 peg-right)", "(on d3 d1)")
    doc = score_item(_item("hanoi"), Prediction(impossible), kb_domains)
    assert (doc["metrics"]["f_plan"], doc["metrics"]["f_plan_gt"]) == (0.0, 0.0)
