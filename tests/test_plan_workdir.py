"""Planning keeps its files to itself: Fast Downward's translated task does
not go to the caller's working directory.

Regression: two processes planning in one folder shared ``output.sas``, so
one searched the other's task and got back a plan naming objects of the
other problem (UP: "The name spoon1 does not correspond to any item"), or
no plan for a solvable problem.  A folder named ``output.sas`` where the
task would be written stands in for the other process deterministically.
"""
from __future__ import annotations

from owl2pddl.pddl.parser import parse_domain, parse_problem
from owl2pddl.plan import installed_planners, solve

import pytest

from conftest import REPO

DOMAINS = REPO / "ontologies" / "domains"


@pytest.mark.skipif("fast-downward" not in installed_planners(), reason="needs up-fast-downward")
def test_fast_downward_does_not_use_the_working_directory(tmp_path, monkeypatch):
    domain = parse_domain((DOMAINS / "blocksworld" / "domain.pddl").read_text(), "blocksworld")
    problem = parse_problem((DOMAINS / "blocksworld" / "p01.pddl").read_text(), "p01", domain)
    (tmp_path / "output.sas").mkdir()  # another run's task, as far as a translator can tell
    monkeypatch.chdir(tmp_path)
    result = solve(domain, problem, planner="fast-downward")
    assert result.ok, result.reasons
    assert sorted(p.name for p in tmp_path.iterdir()) == ["output.sas"]
    assert not any((tmp_path / "output.sas").iterdir())
