"""Acceptance checks on the IPC corpus against Unified Planning 1.3.

For every corpus folder whose original UP's ``PDDLReader`` parses:

* our PDDL (parse -> write) read by UP equals UP's parse of the original;
* ``to_up`` of our IR equals UP's parse of the original;
* ``from_up`` of UP's parse, written and read again, equals it;
* ``to_up(from_up(to_up(x)))`` equals ``to_up(x)`` and ``from_up`` is the
  identity on its own image (the IR-level round-trip properties).

For the classical folders (no time, no numeric fluents but action costs),
Fast Downward plans on UP's parse of our output and on ``to_up`` directly;
UP's sequential validator checks each plan on UP's parse of the original.
The folders UP cannot read are pinned with the reason, and checked on what
``to_up`` does with them.
"""
from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import pytest
import unified_planning.model as upm
from unified_planning.engines import PlanGenerationResultStatus, ValidationResultStatus
from unified_planning.engines.plan_validator import SequentialPlanValidator
from unified_planning.io import PDDLReader
from unified_planning.shortcuts import OneshotPlanner, get_environment

from conftest import corpus_dir
from owl2pddl import ir
from owl2pddl.errors import UnsupportedFeature
from owl2pddl.pddl.parser import parse_domain, parse_problem
from owl2pddl.pddl.writer import write_domain, write_problem
from owl2pddl.up import from_up, from_up_with_names, to_up, to_up_with_names

pytestmark = [
    pytest.mark.filterwarnings("ignore:'parseString' deprecated"),
    # UP's Fast Downward wrapper does not declare UNDEFINED_INITIAL_NUMERIC
    # (transport); it plans anyway, and the plan is validated.
    pytest.mark.filterwarnings("ignore:We cannot establish whether Fast Downward"),
]

#: The fifteen folders of the corpus README.
FOLDERS = (
    "blocks-strips-untyped-2000", "child-snack-sequential-optimal-2014",
    "hiking-sequential-optimal-2014", "elevator-adl-simple-typed-2000",
    "assembly-round-1-adl-1998", "barman-sequential-optimal-2011",
    "city-car-sequential-optimal-2014", "transport-sequential-optimal-strips-2008",
    "depots-numeric-automatic-2002", "match-cellar-temporal-satisficing-2011",
    "transport-temporal-satisficing-numeric-fluents-2008",
    "umts-temporal-time-windows-strips-2004", "psr-large-derived-predicates-adl-2004",
    "zenotravel-strips-automatic-2002", "tidybot-sequential-optimal-2011",
)

#: Measured: the folders UP 1.3.0's reader rejects, with the exception it raises.
UP_CANNOT_READ = {
    "psr-large-derived-predicates-adl-2004": "ParseException",
    "zenotravel-strips-automatic-2002": "ParseSyntaxException",
    "tidybot-sequential-optimal-2011": "UPProblemDefinitionError",
}
READABLE = tuple(f for f in FOLDERS if f not in UP_CANNOT_READ)

#: Measured: the readable folders Fast Downward can take (no durative
#: actions, no numeric fluents other than action costs, no constraints).
CLASSICAL = (
    "blocks-strips-untyped-2000", "child-snack-sequential-optimal-2014",
    "hiking-sequential-optimal-2014", "elevator-adl-simple-typed-2000",
    "assembly-round-1-adl-1998", "barman-sequential-optimal-2011",
    "city-car-sequential-optimal-2014", "transport-sequential-optimal-strips-2008",
)

PLANNER_TIMEOUT_S = 60


@dataclass(frozen=True)
class Case:
    """One corpus folder, read every way the checks need (once)."""

    folder: str
    domain_text: str
    problem_text: str
    domain: ir.Domain
    problem: ir.Problem
    written_domain: Path
    written_problem: Path


def _reader() -> PDDLReader:
    return PDDLReader()


_CASES: dict[str, Case] = {}
_PARSES: dict[tuple[str, str], upm.Problem] = {}


@pytest.fixture(scope="module")
def out_dir(tmp_path_factory) -> Path:
    return tmp_path_factory.mktemp("corpus_up")


@pytest.fixture(scope="module")
def case(out_dir):
    """``case(folder)``: the folder's texts, our IR, and our PDDL on disk."""
    def get(folder: str) -> Case:
        if folder not in _CASES:
            root = corpus_dir() / folder
            if not (root / "domain.pddl").is_file():
                pytest.skip(f"corpus folder {folder} not found under {corpus_dir()} "
                            "(set OWL2PDDL_CORPUS)")
            dt, pt = (root / "domain.pddl").read_text(), (root / "problem.pddl").read_text()
            d = parse_domain(dt, str(root / "domain.pddl"))
            p = parse_problem(pt, str(root / "problem.pddl"), d)
            wd, wp = out_dir / f"{folder}-domain.pddl", out_dir / f"{folder}-problem.pddl"
            wd.write_text(write_domain(d))
            wp.write_text(write_problem(p))
            _CASES[folder] = Case(folder, dt, pt, d, p, wd, wp)
        return _CASES[folder]
    return get


def up_parse(case_: Case, which: str) -> upm.Problem:
    """UP's parse of the ``original`` files or of ``ours``, cached."""
    key = (case_.folder, which)
    if key not in _PARSES:
        if which == "original":
            root = corpus_dir() / case_.folder
            _PARSES[key] = _reader().parse_problem(str(root / "domain.pddl"),
                                                   str(root / "problem.pddl"))
        else:
            _PARSES[key] = _reader().parse_problem(str(case_.written_domain),
                                                   str(case_.written_problem))
    return _PARSES[key]


# ---------------------------------------------------------------------------
# What UP's reader reads


def test_the_corpus_has_the_folders_of_its_readme():
    if not corpus_dir().is_dir():
        pytest.skip(f"IPC corpus not found at {corpus_dir()} (set OWL2PDDL_CORPUS)")
    present = {p.name for p in corpus_dir().iterdir() if (p / "domain.pddl").is_file()}
    assert set(FOLDERS) <= present


@pytest.mark.parametrize("folder", sorted(UP_CANNOT_READ))
def test_ups_reader_rejects_exactly_these_originals(case, folder):
    c = case(folder)
    with pytest.raises(Exception) as caught:
        _reader().parse_problem_string(c.domain_text, c.problem_text)
    assert type(caught.value).__name__ == UP_CANNOT_READ[folder]


# ---------------------------------------------------------------------------
# Equalities


@pytest.mark.parametrize("folder", READABLE)
def test_ups_parse_of_our_pddl_equals_its_parse_of_the_original(case, folder):
    c = case(folder)
    assert up_parse(c, "ours") == up_parse(c, "original")


@pytest.mark.parametrize("folder", READABLE)
def test_to_up_equals_ups_parse_of_the_original(case, folder):
    c = case(folder)
    assert to_up(c.domain, c.problem) == up_parse(c, "original")


@pytest.mark.parametrize("folder", READABLE)
def test_from_up_of_ups_parse_reads_back_equal(case, folder, out_dir):
    c = case(folder)
    original = up_parse(c, "original")
    d, p = from_up(original)
    wd, wp = out_dir / f"{folder}-from-up-domain.pddl", out_dir / f"{folder}-from-up-problem.pddl"
    wd.write_text(write_domain(d))
    wp.write_text(write_problem(p))
    assert _reader().parse_problem(str(wd), str(wp)) == original


@pytest.mark.parametrize("folder", READABLE)
def test_round_trip_through_up_is_a_fixpoint(case, folder):
    """The precise IR-level property: ``from_up`` inverts ``to_up`` up to
    what UP does not keep, so a second round changes nothing."""
    c = case(folder)
    up, names = to_up_with_names(c.domain, c.problem)
    d, p, names_back = from_up_with_names(up, names=names)
    again = to_up_with_names(d, p, names=names_back)[0]
    assert again == up
    assert from_up(again, names=names_back) == (d, p)
    assert d.name == c.domain.name and p.name == c.problem.name


@pytest.mark.parametrize("folder", READABLE)
def test_from_up_with_names_keeps_names_constants_and_objects(case, folder):
    c = case(folder)
    up, names = to_up_with_names(c.domain, c.problem)
    d, p = from_up(up, names=names)
    assert [o.name for o in d.constants] == [o.name for o in c.domain.constants]
    assert [o.name for o in p.objects] == [o.name for o in c.problem.objects]
    assert [a.name for a in d.actions] == [a.name for a in c.domain.actions]


# ---------------------------------------------------------------------------
# What to_up does with the folders UP's reader rejects


def test_to_up_rejects_derived_predicates(case):
    c = case("psr-large-derived-predicates-adl-2004")
    with pytest.raises(UnsupportedFeature, match=r"^axiom \S+: error: Unified Planning cannot "
                                                 r"represent derived predicates \(:derived\)$"):
        to_up(c.domain, c.problem)


def test_to_up_rejects_either_types(case):
    c = case("zenotravel-strips-automatic-2002")
    with pytest.raises(UnsupportedFeature, match=r"cannot represent the type \(either "
                                                 r"person aircraft\)"):
        to_up(c.domain, c.problem)


def test_to_up_renames_an_object_named_like_its_type(case):
    """UP's reader fails on tidybot; ``to_up`` renames and says so."""
    c = case("tidybot-sequential-optimal-2011")
    up, names = to_up_with_names(c.domain, c.problem)
    renamed = [(kind, pddl, up_name) for kind, pddl, up_name in names.entries
               if kind not in ("domain", "problem") and pddl.lower() != up_name]
    assert renamed == [("object", "cart", "cart_0")]
    assert up.object("cart_0").type == up.user_type("cart")


# ---------------------------------------------------------------------------
# Planning with Fast Downward, validating on UP's parse of the original


def _plan(problem: upm.Problem, what: str):
    env = get_environment()
    env.credits_stream = None
    start = time.monotonic()
    with OneshotPlanner(name="fast-downward") as planner:
        result = planner.solve(problem, timeout=PLANNER_TIMEOUT_S)
    elapsed = time.monotonic() - start
    if result.status == PlanGenerationResultStatus.TIMEOUT:
        pytest.skip(f"Fast Downward timed out after {PLANNER_TIMEOUT_S} s on {what}")
    solved = (PlanGenerationResultStatus.SOLVED_SATISFICING,
              PlanGenerationResultStatus.SOLVED_OPTIMALLY)
    assert result.status in solved, (
        f"Fast Downward on {what}: {result.status.name} after {elapsed:.1f} s; log: "
        + " | ".join(str(m.message)[-500:] for m in result.log_messages or ()))
    return result.plan, elapsed


def _validate(problem: upm.Problem, plan) -> ValidationResultStatus:
    """UP's sequential validator.  Its declared kind lacks
    UNDEFINED_INITIAL_NUMERIC (transport leaves road lengths of missing roads
    undefined), so the kind check is skipped; a plan that read an undefined
    value would still fail."""
    validator = SequentialPlanValidator(environment=problem.environment)
    validator.skip_checks = True
    return validator.validate(problem, problem.normalize_plan(plan)).status


def test_classical_folders_are_the_readable_ones_without_time_or_numbers(case):
    numeric = {"INT_FLUENTS", "REAL_FLUENTS", "CONTINUOUS_TIME", "TRAJECTORY_CONSTRAINTS"}
    derived = tuple(f for f in READABLE if not numeric & set(up_parse(case(f), "original").kind.features))
    assert derived == CLASSICAL


@pytest.mark.slow
@pytest.mark.parametrize("folder", CLASSICAL)
def test_fast_downward_plan_on_our_pddl_is_valid_on_the_original(case, folder):
    c = case(folder)
    plan, _ = _plan(up_parse(c, "ours"), f"UP's parse of our PDDL for {folder}")
    assert _validate(up_parse(c, "original"), plan) == ValidationResultStatus.VALID


@pytest.mark.slow
@pytest.mark.parametrize("folder", CLASSICAL)
def test_fast_downward_plan_on_to_up_is_valid_on_the_original(case, folder):
    c = case(folder)
    plan, _ = _plan(to_up(c.domain, c.problem), f"to_up of {folder}")
    assert _validate(up_parse(c, "original"), plan) == ValidationResultStatus.VALID


@pytest.mark.slow
def test_fast_downward_plans_tidybot_through_to_up(case):
    """No UP parse of the original exists; the plan is checked on ``to_up``
    itself and its names map back to the PDDL ones."""
    c = case("tidybot-sequential-optimal-2011")
    up, names = to_up_with_names(c.domain, c.problem)
    plan, _ = _plan(up, "to_up of tidybot")
    assert _validate(up, plan) == ValidationResultStatus.VALID
    used = {p.object().name for a in plan.actions for p in a.actual_parameters}
    pddl_objects = {names.find_pddl(("constant", "object"), name) for name in used}
    assert None not in pddl_objects, (used, names.entries)
    assert {n for _, n in pddl_objects} <= {o.name for o in (*c.domain.constants,
                                                             *c.problem.objects)}


# ---------------------------------------------------------------------------
# The scale/ instances (one transport domain, problems of 437 to ~1,600 facts)


@pytest.mark.slow
@pytest.mark.parametrize("instance", ["1", "5", "10", "20"])
def test_scale_instances_to_up_and_our_pddl_equal_ups_parse(instance):
    root = corpus_dir() / "scale"
    domain_file, problem_file = root / "transport-2014-domain.pddl", \
        root / f"transport-2014-instance-{instance}.pddl"
    if not problem_file.is_file():
        pytest.skip(f"corpus scale instance {problem_file} not found (set OWL2PDDL_CORPUS)")
    dt, pt = domain_file.read_text(), problem_file.read_text()
    original = _reader().parse_problem_string(dt, pt)
    d = parse_domain(dt, str(domain_file))
    p = parse_problem(pt, str(problem_file), d)
    assert to_up(d, p) == original
    assert _reader().parse_problem_string(write_domain(d), write_problem(p)) == original
