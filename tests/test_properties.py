"""Generated round trips: every stage that has a way back keeps the IR.

    parse(write(x)) == x              PDDL writer and front end
    write(parse(write(x))) == write(x)   the writer is canonical
    extract(populate(x)) == x         the knowledge base

``strategies.py`` draws well-formed IR over the whole of ``owl2pddl.ir``;
the last test checks that it really does.  The hypothesis profiles (300
examples when ``CI`` is set, 100 otherwise) live in ``conftest.py``.
"""
from __future__ import annotations

import pytest
from hypothesis import given, settings

from owl2pddl import ir
from owl2pddl.kb import extract, populate
from owl2pddl.pddl import parser, writer
from strategies import domain_and_problems, walk

KB_ID = "gen"

# A failing example repr()s the memoized strategies it came from; that is
# slow to say, not wrong.
pytestmark = pytest.mark.filterwarnings("ignore:Generating overly large repr")


# ---------------------------------------------------------------------------
# PDDL


@given(domain_and_problems())
def test_parse_inverts_write(pair):
    domain, problems = pair
    assert parser.parse_domain(writer.write_domain(domain), "gen-domain.pddl") == domain
    for problem in problems:
        text = writer.write_problem(problem)
        assert parser.parse_problem(text, "gen-problem.pddl", domain) == problem


@given(domain_and_problems())
def test_write_is_canonical(pair):
    domain, problems = pair
    text = writer.write_domain(domain)
    assert writer.write_domain(domain) == text
    assert writer.write_domain(parser.parse_domain(text, "gen-domain.pddl")) == text
    for problem in problems:
        text = writer.write_problem(problem)
        assert writer.write_problem(problem) == text
        again = parser.parse_problem(text, "gen-problem.pddl", domain)
        assert writer.write_problem(again) == text


# ---------------------------------------------------------------------------
# Knowledge base


@given(domain_and_problems())
def test_extract_inverts_populate_domain(pair):
    domain, _ = pair
    graph = populate.populate_domain(domain, KB_ID)
    assert extract.extract_domain(graph, KB_ID) == domain


@given(domain_and_problems())
def test_extract_inverts_populate_problem(pair):
    domain, problems = pair
    graph = populate.populate_domain(domain, KB_ID)
    for problem in problems:
        graph += populate.populate_problem(problem, KB_ID)
    for problem in problems:
        assert extract.extract_problem(graph, KB_ID, problem.name) == problem


# ---------------------------------------------------------------------------
# The strategies themselves


def test_strategies_reach_every_node_class():
    """Guards the strategies: a class they never draw is a class no
    property above tests.  Derandomized, so it cannot flake: some classes
    (``IsViolated``) come up in only a few percent of examples."""
    seen: set[type] = set()

    @settings(max_examples=300, database=None, derandomize=True)
    @given(domain_and_problems())
    def collect(pair):
        seen.update(type(node) for node in walk(pair))

    collect()
    assert seen == set(ir.NODE_CLASSES), sorted(
        c.__name__ for c in set(ir.NODE_CLASSES) ^ seen)
