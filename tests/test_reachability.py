"""Relaxed reachability: which goal facts can never hold, and what they need.

No planner runs here.  Every bundled problem is relaxed-solvable; broken
variants name their unreachable facts and the facts those would need; and
on the domains tarski can read, the reached facts agree with a delete-free
exploration built on tarski's own reader and grounding, an independent
implementation.
"""
from __future__ import annotations

import pytest

from owl2pddl.pddl.parser import parse_domain, parse_problem
from owl2pddl.reachability import explore, render, unreachable_goals

from conftest import REPO

DOMAINS = REPO / "ontologies" / "domains"
PAIRS = sorted((d.name, p.stem) for d in DOMAINS.iterdir() if (d / "domain.pddl").is_file()
               for p in d.glob("p*.pddl"))


def load(kb_id: str, name: str = "p01", *edits: tuple[str, str]):
    domain = parse_domain((DOMAINS / kb_id / "domain.pddl").read_text(), kb_id)
    text = (DOMAINS / kb_id / f"{name}.pddl").read_text()
    for old, new in edits:
        assert old in text, old
        text = text.replace(old, new)
    return domain, parse_problem(text, name, domain)


@pytest.mark.parametrize("kb_id, name", PAIRS)
def test_every_bundled_problem_is_relaxed_solvable(kb_id, name):
    domain, problem = load(kb_id, name)
    result = explore(domain, problem)
    assert result.complete
    assert unreachable_goals(domain, problem) == ()


def test_a_goal_needing_a_static_fact_names_it():
    # d1 is the smallest disk: nothing may go on it, since (smaller d1 d3) is false
    domain, problem = load("hanoi", "p01", ("(on d3 peg-right)", "(on d3 d1)"))
    (reason,) = unreachable_goals(domain, problem)
    assert (reason.stage, reason.code) == ("plan", "unreachable-goal")
    assert reason.details == {"fact": "(on d3 d1)", "positive": True, "actions": ["move"],
                              "needs": ["(smaller d1 d3)"]}
    assert "(on d3 d1)" in reason.message and "(smaller d1 d3)" in reason.message


def test_a_goal_no_action_adds_says_so():
    domain, problem = load("hanoi", "p01", ("(on d3 peg-right)", "(on d3 peg-right) (smaller d1 d3)"))
    (reason,) = unreachable_goals(domain, problem)
    assert reason.details["fact"] == "(smaller d1 d3)" and reason.details["actions"] == []
    assert "no action makes 'smaller' true" in reason.message


def test_a_negative_goal_on_a_fact_no_action_deletes():
    domain, problem = load("hanoi", "p01", ("(on d3 peg-right)", "(on d3 peg-right) (not (smaller d2 d1))"))
    (reason,) = unreachable_goals(domain, problem)
    assert reason.details["fact"] == "(not (smaller d2 d1))" and not reason.details["positive"]


def test_a_missing_object_shows_in_what_the_goal_needs():
    # the model forgot the robot arm: nothing can be picked up
    domain, problem = load("object-arrangement", "p01", ("arm1 - arm", ""), ("(handempty arm1)", ""))
    reasons = unreachable_goals(domain, problem)
    assert [r.details["fact"] for r in reasons] == [
        "(in apple1 bowl1)", "(in banana1 bowl1)", "(in orange1 bowl1)"]
    assert reasons[0].details["needs"] == ["an object of type arm", "(holding ?a apple1)"]


def test_conditional_and_universal_effects_are_followed():
    # a bin's litter is disposed of when the bin is emptied (forall ... when in-bin)
    goal = "(in-bin wrapper2 kitchen-bin))))"
    domain, problem = load("cleaning", "p01", (goal, goal[:-3] + " (disposed wrapper1))))"))
    assert unreachable_goals(domain, problem) == ()
    assert ("disposed", ("wrapper1",)) in explore(domain, problem).reached
    # without a bin in the kitchen nothing reaches a bin, and the reason says what is missing
    domain, problem = load("cleaning", "p01", ("(in-bin wrapper1 kitchen-bin)\n", "(disposed wrapper1)\n"),
                           (goal, ")))"), ("(bin-in kitchen-bin kitchen)", ""))
    (reason,) = unreachable_goals(domain, problem)
    assert reason.details["actions"] == ["empty-bin"]
    assert reason.details["needs"] == ["(bin-in ?b ?a)", "(in-bin wrapper1 ?b)"]


def test_numeric_conditions_are_relaxed_not_refused():
    domain, problem = load("charging", "p01")
    assert unreachable_goals(domain, problem) == ()
    domain, problem = load("charging", "p01", ("(has-dock dock-room)", ""))
    assert unreachable_goals(domain, problem) == ()  # reachable, if not solvable: over-approximate


def test_goals_reachable_alone_but_not_together_are_not_claimed():
    domain, problem = load("object-arrangement", "p01",
                           ("(in orange1 bowl1)", "(in orange1 bowl1) (holding arm1 apple1)"))
    assert unreachable_goals(domain, problem) == ()


def test_a_forall_goal_is_expanded_over_its_objects():
    domain, problem = load("blocksworld", "p01",
                           ("(on red blue))))", "(on red blue) (forall (?b - block) (on ?b ?b)))))"))
    facts = [r.details["fact"] for r in unreachable_goals(domain, problem)]
    assert facts == []  # (on b b) is delete-free reachable: stack ?x ?x has no (not (= ...))
    domain, problem = load("hanoi", "p01",
                           ("(on d3 peg-right)", "(forall (?d - disk) (on ?d d1))"))
    facts = [r.details["fact"] for r in unreachable_goals(domain, problem)]
    assert facts == ["(on d1 d1)", "(on d2 d1)", "(on d3 d1)"]


def test_a_problem_too_large_for_the_budget_claims_nothing():
    domain, problem = load("hanoi", "p01", ("(on d3 peg-right)", "(on d3 d1)"))
    assert not explore(domain, problem, budget=10).complete


# ---------------------------------------------------------------------------
# An independent check: delete-free exploration on tarski's reader and grounding

TARSKI_READABLE = ["blocksworld", "hanoi", "gripper-rooms", "delivery", "object-arrangement",
                   "table-setting", "kitchen", "drawers", "sorting", "shelf-stocking"]


def _tarski_reached(kb_id: str, name: str) -> set:
    """Facts reached by relaxed exploration over tarski's model: each action
    grounded by tarski's naive grounding, applied once its positive
    preconditions are reached, its add effects added.  Only for domains
    whose preconditions are conjunctions of literals and whose effects
    are unconditional, which the domains above are."""
    from tarski.fstrips import AddEffect
    from tarski.grounding import NaiveGroundingStrategy
    from tarski.io import PDDLReader
    from tarski.syntax import Atom, CompoundFormula, Connective
    from tarski.syntax.transform.substitutions import create_substitution, substitute_expression

    reader = PDDLReader(raise_on_error=True, strict_with_requirements=False)
    reader.parse_domain_string((DOMAINS / kb_id / "domain.pddl").read_text())
    problem = reader.parse_instance_string((DOMAINS / kb_id / f"{name}.pddl").read_text())

    def key(atom):
        return atom.predicate.name, tuple(str(t) for t in atom.subterms)

    def positive(formula):
        if isinstance(formula, Atom):
            return [formula]
        assert isinstance(formula, CompoundFormula)
        if formula.connective == Connective.Not:
            return []
        assert formula.connective == Connective.And
        return [a for sub in formula.subformulas for a in positive(sub)]

    reached = {key(a) for a in problem.init.as_atoms()}
    groundings = NaiveGroundingStrategy(problem).ground_actions()
    changed = True
    while changed:
        changed = False
        for aname, action in problem.actions.items():
            needs = positive(action.precondition)
            for binding in groundings[aname]:
                sub = create_substitution(action.parameters, binding)
                if all(key(substitute_expression(a, sub)) in reached for a in needs):
                    for eff in action.effects:
                        if isinstance(eff, AddEffect):
                            fact = key(substitute_expression(eff.atom, sub))
                            if fact not in reached:
                                reached.add(fact)
                                changed = True
    return reached


@pytest.mark.parametrize("kb_id", TARSKI_READABLE)
def test_reached_facts_agree_with_an_exploration_over_tarski(kb_id):
    domain, problem = load(kb_id, "p01")
    ours = {(p.lower(), tuple(a.lower() for a in args)) for p, args in explore(domain, problem).reached}
    assert ours == _tarski_reached(kb_id, "p01")


def test_render_writes_a_fact_as_pddl():
    assert render(("on", ("a", "b"))) == "(on a b)"
    assert render(("handempty", ())) == "(handempty)"
