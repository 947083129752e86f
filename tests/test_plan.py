"""Planning through Unified Planning, plan validation, plan files and ``owl2pddl plan``.

Real planners on small bundled problems: Fast Downward (up-fast-downward)
for classical domains, ENHSP (up-enhsp, needs java) for numeric ones.
Each plan must pass UP's validator; corrupted plans are refused naming the
step that fails; unsolvable variants name the goal facts to blame.
"""
from __future__ import annotations

import json
import shutil
import subprocess
import sys

import pytest
from rdflib import Graph, Literal, URIRef

from owl2pddl import vocab as V
from owl2pddl.cli import main
from owl2pddl.errors import Owl2PddlError
from owl2pddl.kb.iri import domain_iri
from owl2pddl.pddl.parser import parse_domain, parse_problem
from owl2pddl.plan import (
    PlanResult, PlanStep, choose_planner, format_ipc, installed_planners, plan_json,
    read_ipc_plan, solve, validate,
)
from owl2pddl.planners import planner_hints

from conftest import REPO

DOMAINS = REPO / "ontologies" / "domains"
needs_java = pytest.mark.skipif(shutil.which("java") is None, reason="ENHSP needs java")


def load(kb_id: str, name: str = "p01", *edits: tuple[str, str]):
    domain = parse_domain((DOMAINS / kb_id / "domain.pddl").read_text(), kb_id)
    text = (DOMAINS / kb_id / f"{name}.pddl").read_text()
    for old, new in edits:
        assert old in text, old
        text = text.replace(old, new)
    return domain, parse_problem(text, name, domain)


@pytest.fixture(scope="module")
def blocks_plan():
    domain, problem = load("blocksworld")
    return domain, problem, solve(domain, problem)


# ---------------------------------------------------------------------------
# Solving


def test_a_blocksworld_plan_is_found_validated_and_in_pddl_names(blocks_plan):
    domain, problem, result = blocks_plan
    assert result.ok and result.planner == "fast-downward"
    assert result.reasons == () and result.unit_cost
    assert result.cost == len(result.steps) == 6
    actions = {a.name for a in domain.actions}
    objects = {o.name for o in problem.objects}
    assert all(s.action in actions and set(s.args) <= objects for s in result.steps)
    assert validate(domain, problem, result.steps) == ()


@pytest.mark.parametrize("kb_id", ["hanoi", "object-arrangement"])
def test_classical_bundled_problems_are_solved_and_validated(kb_id):
    domain, problem = load(kb_id)
    result = solve(domain, problem, timeout=30)
    assert result.ok, result.reasons
    assert validate(domain, problem, result.steps) == ()


@needs_java
def test_a_numeric_problem_goes_to_enhsp_and_is_validated():
    domain, problem = load("charging")
    assert choose_planner(domain) == "enhsp"
    result = solve(domain, problem, timeout=60)
    assert result.ok and result.planner == "enhsp"
    assert validate(domain, problem, result.steps) == ()


def test_a_planner_that_cannot_take_the_features_says_which_can():
    domain, problem = load("charging")
    result = solve(domain, problem, planner="fast-downward")
    assert result.steps is None
    (reason,) = result.reasons
    assert reason.code == "planner-unsupported" and "enhsp" in reason.details["fitting"]


def test_an_unknown_planner_is_an_error_listing_the_installed_ones():
    domain, problem = load("blocksworld")
    with pytest.raises(Owl2PddlError, match=r"unknown planner 'nope'; installed planners: .*fast-downward"):
        solve(domain, problem, planner="nope")
    assert "fast-downward" in installed_planners()


def test_an_unsolvable_problem_names_the_unreachable_goal_and_its_needs():
    domain, problem = load("hanoi", "p01", ("(on d3 peg-right)", "(on d3 d1)"))
    result = solve(domain, problem, timeout=30)
    assert result.steps is None and not result.ok
    assert [r.code for r in result.reasons] == ["no-plan", "unreachable-goal"]
    assert result.reasons[0].details["proven"]
    assert result.reasons[1].details["fact"] == "(on d3 d1)"
    assert result.reasons[1].details["needs"] == ["(smaller d1 d3)"]


def test_goals_that_cannot_hold_together_are_named_as_a_pair():
    # the arm holds the apple and the apple lies in the bowl: each alone is fine
    domain, problem = load("object-arrangement", "p01",
                           ("(in banana1 bowl1)\n    (in orange1 bowl1)", "(holding arm1 apple1)"))
    result = solve(domain, problem, timeout=30)
    assert result.steps is None
    assert [r.code for r in result.reasons] == ["no-plan", "conflicting-goals"]
    assert result.reasons[1].details["facts"] == ["(in apple1 bowl1)", "(holding arm1 apple1)"]


def test_a_planner_out_of_time_says_so():
    domain, problem = load("hanoi", "p02")
    result = solve(domain, problem, timeout=0.01)
    assert result.steps is None
    assert [r.code for r in result.reasons] == ["planner-timeout"]
    assert result.reasons[0].details["timeout"] == 0.01


# ---------------------------------------------------------------------------
# Validating plans (also plans made for another problem)


def test_a_plan_with_two_steps_swapped_is_refused_at_the_failing_step(blocks_plan):
    domain, problem, result = blocks_plan
    steps = list(result.steps)
    steps[2], steps[3] = steps[3], steps[2]  # stack blue before picking it up
    (reason,) = validate(domain, problem, steps)
    assert (reason.stage, reason.code) == ("validate", "invalid-plan")
    assert reason.details["fault"] == "inapplicable-step" and reason.details["step"] == 3
    assert reason.where == "plan step 3"
    assert reason.details["unsatisfied"] == ["(holding arm blue)"]
    assert "Step 3, (stack arm blue green)" in reason.message


def test_a_plan_cut_short_names_the_goal_left_unmet(blocks_plan):
    domain, problem, result = blocks_plan
    (reason,) = validate(domain, problem, result.steps[:-1])
    assert reason.details == {"fault": "goal-not-reached", "unsatisfied": ["(on red blue)"]}


def test_steps_naming_what_the_problem_lacks_are_refused_each():
    domain, problem = load("blocksworld")
    steps = [PlanStep("fly", ("arm",)), PlanStep("STACK", ("arm", "red")),
             PlanStep("stack", ("arm", "red", "purple")), PlanStep("stack", ("red", "arm", "blue"))]
    faults = [(r.details["fault"], r.details["step"]) for r in validate(domain, problem, steps)]
    assert faults == [("unknown-action", 1), ("wrong-arity", 2), ("unknown-object", 3),
                      ("wrong-type", 4)]


def test_a_plan_for_one_problem_is_checked_on_another(blocks_plan):
    _, _, result = blocks_plan
    domain, other = load("blocksworld", "p02")
    reasons = validate(domain, other, result.steps)
    assert reasons and all(r.stage == "validate" for r in reasons)


def test_names_in_a_plan_compare_case_insensitively(blocks_plan):
    domain, problem, result = blocks_plan
    shouted = [PlanStep(s.action.upper(), tuple(a.upper() for a in s.args)) for s in result.steps]
    assert validate(domain, problem, shouted) == ()


# ---------------------------------------------------------------------------
# Choosing a planner, with the KB's advice


def test_the_default_planner_follows_the_domains_features():
    assert choose_planner(load("blocksworld")[0]) == "fast-downward"


@needs_java
def test_kb_hints_are_followed_where_installed_and_fitting():
    blocks, charging = load("blocksworld")[0], load("charging")[0]
    assert choose_planner(blocks, ["LAMA"]) == "fast-downward"  # an IPC name, aliased
    assert choose_planner(blocks, ["no-such-planner", "enhsp"]) == "enhsp"
    assert choose_planner(charging, ["fast-downward"]) == "enhsp"  # it cannot do numbers
    domain, problem = load("blocksworld")
    assert solve(domain, problem, kb_hint=["ENHSP"]).planner == "enhsp"


def test_planner_hints_are_read_from_the_kb_best_first():
    graph, node = Graph(), domain_iri("blocksworld")
    planners = {name: URIRef(f"https://example.org/planner/{name}") for name in ("lama", "ff", "bfws")}
    graph.add((node, V.hasLowRelevancePlanner, planners["bfws"]))
    graph.add((node, V.hasHighRelevancePlanner, planners["lama"]))
    graph.add((planners["lama"], V.RDFS.label, Literal("LAMA")))
    graph.add((node, V.hasMediumRelevancePlanner, planners["ff"]))
    assert planner_hints(graph, "blocksworld") == ("LAMA", "ff", "bfws")
    assert planner_hints(graph, "hanoi") == ()


# ---------------------------------------------------------------------------
# Plan files


def test_the_ipc_format_reads_back_to_the_same_steps(blocks_plan):
    _, _, result = blocks_plan
    text = format_ipc(result.steps, result.cost)
    assert text.splitlines()[0] == "(unstack arm red blue)"
    assert text.endswith("; cost = 6 (unit cost)\n")
    assert read_ipc_plan(text, "plan.txt") == result.steps
    assert format_ipc((), None) == "; cost = 0 (unit cost)\n"
    assert format_ipc(result.steps[:1], 2.5, unit_cost=False).endswith("; cost = 2.5 (general cost)\n")


def test_plan_files_from_other_tools_are_read():
    text = "; found by a planner\n\n0.000: (Pick-Up arm red) [1.000]\n1: (stack arm red blue)  ; go\n"
    assert read_ipc_plan(text, "p.txt") == (PlanStep("Pick-Up", ("arm", "red")),
                                            PlanStep("stack", ("arm", "red", "blue")))


@pytest.mark.parametrize("text, where", [
    ("(pick-up arm red)\npick-up arm red\n", "p.txt:2:1"),
    ("(pick-up arm red\n", "p.txt:1:1"),
    ("  ()\n", "p.txt:1:3"),
    ("(pick-up (arm) red)\n", "p.txt:1:1"),
])
def test_a_malformed_plan_file_is_an_error_with_its_place(text, where):
    with pytest.raises(Owl2PddlError) as caught:
        read_ipc_plan(text, "p.txt")
    assert caught.value.where == where


def test_plan_json_is_deterministic_and_holds_no_timing(blocks_plan):
    _, _, result = blocks_plan
    slower = PlanResult(result.steps, result.planner, result.cost, result.reasons, seconds=99.0)
    assert plan_json(slower) == plan_json(result)
    doc = plan_json(result)
    assert doc["ok"] and doc["length"] == 6 and doc["cost_kind"] == "unit"
    assert doc["steps"][0] == {"action": "unstack", "args": ["arm", "red", "blue"]}
    assert json.loads(json.dumps(doc)) == doc


# ---------------------------------------------------------------------------
# owl2pddl plan


def _files(kb_id: str, name: str = "p01"):
    return str(DOMAINS / kb_id / "domain.pddl"), str(DOMAINS / kb_id / f"{name}.pddl")


def test_cli_prints_the_plan_and_writes_plan_files(tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["plan", *_files("blocksworld"), "-o", str(out)]) == 0
    captured = capsys.readouterr()
    assert captured.out.endswith("; cost = 6 (unit cost)\n")
    assert "planning with fast-downward" in captured.err
    assert (out / "plan.txt").read_text() == captured.out
    doc = json.loads((out / "plan.json").read_text())
    assert doc["ok"] and doc["planner"] == "fast-downward" and len(doc["steps"]) == 6


def test_cli_without_a_plan_exits_1_with_reasons_on_stderr(tmp_path, capsys):
    problem = tmp_path / "bad.pddl"
    text = (DOMAINS / "hanoi" / "p01.pddl").read_text().replace("(on d3 peg-right)", "(on d3 d1)")
    problem.write_text(text)
    out = tmp_path / "out"
    assert main(["plan", _files("hanoi")[0], str(problem), "-o", str(out), "--timeout", "30"]) == 1
    captured = capsys.readouterr()
    assert captured.out == ""
    lines = [l for l in captured.err.splitlines() if "/" in l and ": " in l]
    assert any("plan/no-plan" in l for l in lines)
    assert any("plan/unreachable-goal" in l and "(on d3 d1)" in l for l in lines)
    assert not (out / "plan.txt").exists()
    doc = json.loads((out / "plan.json").read_text())
    assert not doc["ok"] and doc["steps"] is None
    assert [r["code"] for r in doc["reasons"]] == ["no-plan", "unreachable-goal"]


@pytest.mark.parametrize("args, message", [
    (["plan", "no-such-domain.pddl", "no-such-problem.pddl"], "cannot read file"),
    (["plan", *_files("blocksworld"), "--planner", "nope"], "unknown planner 'nope'"),
])
def test_cli_bad_input_exits_2(args, message, capsys):
    assert main(args) == 2
    assert message in capsys.readouterr().err


def test_cli_invalid_pddl_exits_2_naming_the_place(tmp_path, capsys):
    problem = tmp_path / "p.pddl"
    problem.write_text("(define (problem p) (:domain blocksworld) (:init (levitating red)))")
    assert main(["plan", _files("blocksworld")[0], str(problem)]) == 2
    assert f"{problem}:1:" in capsys.readouterr().err


def test_cli_refuses_a_timeout_that_is_not_positive(capsys):
    with pytest.raises(SystemExit) as caught:
        main(["plan", *_files("blocksworld"), "--timeout", "0"])
    assert caught.value.code == 2


def test_importing_the_command_and_the_checks_loads_no_planner():
    code = ("import sys, owl2pddl.commands.plan, owl2pddl.problem_check, owl2pddl.plan_check, "
            "owl2pddl.goal_conflicts; "
            "print(sorted(m for m in ('unified_planning', 'tarski', 'rdflib') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
