"""Features derived from content, not from the declared :requirements."""
from __future__ import annotations

import pytest

from owl2pddl.features import expand, ordered, used_features
from owl2pddl.pddl.parser import parse_domain, parse_problem




def features(domain_text: str, problem_text: str | None = None) -> tuple[str, ...]:
    d = parse_domain(domain_text)
    problems = [parse_problem(problem_text, domain=d)] if problem_text else []
    return ordered(used_features(d, problems) - {":strips"})


def test_untyped_strips_uses_nothing_more():
    assert features("(define (domain d) (:predicates (p ?x)) (:action a :parameters (?x) "
                    ":precondition (p ?x) :effect (not (p ?x))))") == ()


def test_a_negated_precondition_is_found_but_a_delete_effect_is_not_one():
    assert features("(define (domain d) (:predicates (p)) (:action a :precondition (not (p)) "
                    ":effect (p)))") == (":negative-preconditions",)


def test_cost_effects_are_action_costs_and_other_numeric_effects_are_fluents():
    costs = features("(define (domain d) (:functions (total-cost) (len)) (:predicates (p)) "
                     "(:action a :effect (and (p) (increase (total-cost) (len)))))")
    fluents = features("(define (domain d) (:functions (fuel)) (:predicates (p)) "
                       "(:action a :precondition (> (fuel) 1) :effect (decrease (fuel) 1)))")
    assert costs == (":action-costs",) and fluents == (":numeric-fluents",)


def test_durations_are_not_numeric_fluents_but_inequalities_are_named():
    fixed = features("(define (domain d) (:predicates (p)) (:durative-action a :parameters () "
                     ":duration (= ?duration 2) :condition (at start (p)) :effect (at end (not (p)))))")
    ranged = features("(define (domain d) (:predicates (p)) (:durative-action a :parameters () "
                      ":duration (<= ?duration 2) :condition (at start (p)) :effect (at end (p))))")
    assert fixed == (":durative-actions",)
    assert ranged == (":durative-actions", ":duration-inequalities")


def test_shorthands_expand():
    assert ":conditional-effects" in expand([":ADL"]) and ":numeric-fluents" in expand([":fluents"])


@pytest.mark.parametrize("name,undeclared", [
    ("hiking-sequential-optimal-2014", (":negative-preconditions",)),
    ("tidybot-sequential-optimal-2011", (":negative-preconditions",)),
    ("umts-temporal-time-windows-strips-2004", (":durative-actions", ":timed-initial-literals")),
    ("elevator-adl-simple-typed-2000", ()),
])
def test_corpus_files_use_what_they_do_not_declare(corpus, name, undeclared):
    _, dfile, pfiles = next(p for p in corpus if p[0] == name)
    d = parse_domain(dfile.read_text())
    used = used_features(d, [parse_problem(f.read_text(), domain=d) for f in pfiles])
    assert ordered(used - expand(d.requirements) - {":strips"}) == undeclared
