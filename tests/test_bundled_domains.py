"""The bundled knowledge base's domains (ontologies/domains/<id>/).

Every folder holds domain.pddl, problems p01.pddl, p02.pddl, ... and
meta.json (id, description, a gloss for every declared name).  The fast
checks read them with owl2pddl's own front end; the slow ones solve every
problem with a planner through Unified Planning and validate the plan:
Fast Downward for the classical domains, ENHSP (package ``up-enhsp``, needs
``java``) for the numeric ones.  tests/data/instructions.json, the labelled
instruction -> domain set for retrieval, is checked here too.
"""
from __future__ import annotations

import importlib.util
import json
import re
import shutil
from pathlib import Path

import pytest

from owl2pddl.pddl.parser import parse_domain, parse_problem
from owl2pddl.pddl.writer import write_domain, write_problem

from conftest import REPO

DOMAINS = REPO / "ontologies" / "domains"
INSTRUCTIONS = REPO / "tests" / "data" / "instructions.json"

EXPECTED_IDS = {
    "blocksworld", "hanoi", "object-arrangement", "gripper-rooms", "kitchen",
    "drawers", "sorting", "pouring", "table-setting", "delivery",
    "shelf-stocking", "cleaning", "packing", "charging", "laundry",
}
#: Lowercase words joined by single hyphens: a valid PDDL name.
NAME = re.compile(r"^[a-z][a-z0-9]*(-[a-z0-9]+)*$")
GLOSS_KINDS = ("types", "predicates", "functions", "actions", "constants")


def folders() -> list[Path]:
    return sorted(p for p in DOMAINS.iterdir() if p.is_dir()) if DOMAINS.is_dir() else []


def problems_of(folder: Path) -> list[Path]:
    return sorted(folder.glob("p[0-9]*.pddl"))


def all_problems() -> list[tuple[str, str]]:
    return [(f.name, p.name) for f in folders() for p in problems_of(f)]


def read_domain(folder: Path):
    return parse_domain((folder / "domain.pddl").read_text(), str(folder / "domain.pddl"))


def declared(domain) -> dict[str, set[str]]:
    """The names the domain declares, by gloss kind."""
    return {
        "types": {t.name for t in domain.types},
        "predicates": {p.name for p in domain.predicates},
        "functions": {f.name for f in domain.functions},
        "actions": {a.name for a in domain.actions},
        "constants": {c.name for c in domain.constants},
    }


def is_numeric(domain) -> bool:
    return bool(domain.functions)


folder_ids = pytest.mark.parametrize("folder", folders(), ids=lambda p: p.name)


# --- layout ---------------------------------------------------------------


def test_every_expected_domain_is_bundled():
    assert {f.name for f in folders()} == EXPECTED_IDS


@folder_ids
def test_folder_has_domain_meta_and_two_problems(folder):
    assert (folder / "domain.pddl").is_file()
    assert (folder / "meta.json").is_file()
    names = [p.name for p in problems_of(folder)]
    assert "p01.pddl" in names and "p02.pddl" in names
    extra = sorted(p.name for p in folder.iterdir()
                   if p.name not in {"domain.pddl", "meta.json"} and p.name not in names)
    assert not extra, f"unexpected files in {folder.name}: {extra}"


# --- the PDDL reads, round-trips and is well named --------------------------


@folder_ids
def test_domain_parses_and_round_trips(folder):
    d = read_domain(folder)
    assert d.name == folder.name
    assert ":typing" in d.requirements
    assert parse_domain(write_domain(d)) == d


@folder_ids
def test_no_name_is_declared_twice(folder):
    d = read_domain(folder)
    for kind, names in (("types", [t.name for t in d.types]),
                        ("predicates", [p.name for p in d.predicates]),
                        ("functions", [f.name for f in d.functions]),
                        ("actions", [a.name for a in d.actions]),
                        ("constants", [c.name for c in d.constants])):
        assert len(names) == len(set(names)), f"{kind} declared twice: {names}"


@folder_ids
def test_domain_names_are_lowercase_hyphenated(folder):
    d = read_domain(folder)
    for kind, names in declared(d).items():
        for name in names:
            assert NAME.match(name), f"{kind} name {name!r} is not lowercase-hyphenated"


@folder_ids
def test_domain_is_typed_throughout(folder):
    d = read_domain(folder)
    typed = [*d.constants, *(p for pred in d.predicates for p in pred.params),
             *(p for f in d.functions for p in f.params),
             *(p for a in d.actions for p in a.parameters)]
    untyped = [t.name for t in typed if t.type is None]
    assert not untyped, f"untyped names: {untyped}"


@folder_ids
def test_problems_parse_and_round_trip(folder):
    d = read_domain(folder)
    for path in problems_of(folder):
        p = parse_problem(path.read_text(), str(path), d)
        assert p.domain_name == d.name
        assert p.goal is not None
        assert parse_problem(write_problem(p), str(path), d) == p
        for obj in p.objects:
            assert NAME.match(obj.name), f"{path.name}: object {obj.name!r}"
            assert obj.type is not None, f"{path.name}: untyped object {obj.name!r}"


@folder_ids
def test_p02_is_larger_than_p01(folder):
    d = read_domain(folder)
    p1, p2 = (parse_problem((folder / n).read_text(), n, d) for n in ("p01.pddl", "p02.pddl"))
    assert len(p2.objects) > len(p1.objects) or len(p2.init) > len(p1.init)


# --- meta.json --------------------------------------------------------------


@folder_ids
def test_meta_names_the_folder_and_describes_the_domain(folder):
    meta = json.loads((folder / "meta.json").read_text())
    assert {"id", "description", "glosses"} <= set(meta) <= {"id", "description", "glosses",
                                                              "grounding"}
    assert meta["id"] == folder.name
    desc = meta["description"].strip()
    sentences = [s for s in re.split(r"(?<=[.!?])\s+", desc) if s]
    assert 2 <= len(sentences) <= 4, f"{len(sentences)} sentences"


@folder_ids
def test_meta_glosses_every_declared_name_and_nothing_else(folder):
    glosses = json.loads((folder / "meta.json").read_text())["glosses"]
    assert set(glosses) == set(GLOSS_KINDS)
    for kind, names in declared(read_domain(folder)).items():
        given = set(glosses[kind])
        assert not names - given, f"{kind} without a gloss: {sorted(names - given)}"
        assert not given - names, f"glosses for undeclared {kind}: {sorted(given - names)}"
        for name, text in glosses[kind].items():
            assert isinstance(text, str) and len(text.strip()) >= 5, f"{kind} {name}: {text!r}"


@folder_ids
def test_predicate_and_action_glosses_name_their_arguments(folder):
    d = read_domain(folder)
    glosses = json.loads((folder / "meta.json").read_text())["glosses"]
    for kind, decls in (("predicates", d.predicates), ("actions", d.actions),
                        ("functions", d.functions)):
        for decl in decls:
            params = decl.params if kind != "actions" else decl.parameters
            text = glosses[kind][decl.name]
            missing = [p.name for p in params
                       if not re.search(re.escape(p.name) + r"(?![\w-])", text)]
            assert not missing, f"{kind} {decl.name}: gloss does not mention {missing}"


# --- instructions.json ------------------------------------------------------


def test_instructions_are_labelled_with_bundled_domains():
    rows = json.loads(INSTRUCTIONS.read_text())
    assert isinstance(rows, list) and len(rows) >= 90
    for row in rows:
        assert set(row) == {"instruction", "domain"}
        assert row["domain"] in EXPECTED_IDS
        assert row["instruction"].strip()
    texts = [r["instruction"].strip().lower() for r in rows]
    assert len(texts) == len(set(texts)), "duplicate instructions"
    counts = {i: sum(r["domain"] == i for r in rows) for i in EXPECTED_IDS}
    assert min(counts.values()) >= 6, counts


def test_instructions_do_not_quote_the_descriptions():
    rows = json.loads(INSTRUCTIONS.read_text())
    descriptions = {f.name: json.loads((f / "meta.json").read_text())["description"].lower()
                    for f in folders()}
    for row in rows:
        words = re.findall(r"[a-z']+", row["instruction"].lower())
        grams = {" ".join(words[i:i + 6]) for i in range(len(words) - 5)}
        desc = descriptions[row["domain"]]
        assert not any(g in desc for g in grams), row["instruction"]


# --- the rules: after a legal prefix, a forbidden step is refused ------------

#: (folder, problem, legal prefix, forbidden step, a step that is legal
#: after the same prefix): the forbidden one breaks exactly one rule.
RULES = [
    ("blocksworld", "p01.pddl", [], "(pick-up arm blue)", "(unstack arm red blue)"),
    ("blocksworld", "p01.pddl", ["(unstack arm red blue)"],
     "(stack arm red red)", "(stack arm red green)"),
    ("hanoi", "p01.pddl", ["(move d1 d2 peg-right)"],
     "(move d2 d3 d1)", "(move d2 d3 peg-middle)"),
    ("hanoi", "p01.pddl", [], "(move d2 d3 peg-middle)", "(move d1 d2 peg-middle)"),
    ("object-arrangement", "p01.pddl", [],
     "(put-in arm1 apple1 bowl1)", "(pick arm1 apple1 table-centre)"),
    ("object-arrangement", "p01.pddl", ["(pick arm1 apple1 table-centre)"],
     "(pick arm1 banana1 table-centre)", "(put-in arm1 apple1 bowl1)"),
    ("gripper-rooms", "p02.pddl",
     ["(walk robby lounge study)", "(grasp robby left-hand book1 study)",
      "(grasp robby right-hand book2 study)"],
     "(grasp robby left-hand book3 study)", "(walk robby study lounge)"),
    ("gripper-rooms", "p02.pddl", ["(walk robby lounge study)"],
     "(grasp robby left-hand teddy lounge)", "(grasp robby left-hand book1 study)"),
    ("kitchen", "p01.pddl", ["(go chef worktop fridge)"],
     "(go chef worktop board1)", "(take chef tomato1 fridge)"),
    ("kitchen", "p02.pddl",
     ["(go chef worktop fridge)", "(take chef egg1 fridge)", "(go chef fridge hob)",
      "(put chef egg1 hob)", "(cook chef egg1 hob)", "(take chef egg1 hob)",
      "(go chef hob board1)", "(put chef egg1 board1)"],
     "(chop chef egg1 board1)", "(take chef egg1 board1)"),
    ("drawers", "p01.pddl", ["(pick-from-surface helper scissors desk)"],
     "(put-inside helper scissors top-drawer)", "(place-on-surface helper scissors desk)"),
    ("drawers", "p01.pddl", ["(pick-from-surface helper scissors desk)"],
     "(open-unit helper top-drawer)", "(place-on-surface helper scissors desk)"),
    ("sorting", "p01.pddl", ["(grab sorter brick1 conveyor)"],
     "(drop-by-colour sorter brick1 blue-bin blue)", "(drop-by-colour sorter brick1 red-bin red)"),
    ("pouring", "p01.pddl", [], "(pour-all jug1 glass1 juice)", "(pour-until-full jug1 glass1 juice)"),
    ("pouring", "p02.pddl", [], "(pour-all milk-bottle mug1 milk)", "(tip-into-sink mug1 tea)"),
    ("pouring", "p02.pddl", [], "(pour-all milk-bottle milk-bottle milk)",
     "(pour-all milk-bottle small-jug milk)"),
    ("table-setting", "p02.pddl", ["(fetch waiter fork1 dish-rack)"],
     "(lay-cutlery waiter fork1 seat-head)", "(lay-cutlery waiter fork1 seat-left)"),
    ("table-setting", "p02.pddl", ["(fetch waiter plate2 cupboard)"],
     "(lay-plate waiter plate2 seat-left)", "(lay-plate waiter plate2 seat-head)"),
    ("delivery", "p01.pddl", [],
     "(drive-through courier office-door corridor office-4)",
     "(drive-through courier reception-door corridor reception)"),
    ("delivery", "p01.pddl", [],
     "(unlock courier office-door office-key corridor office-4)",
     "(drive-through courier reception-door corridor reception)"),
    ("delivery", "p01.pddl", ["(drive-through courier mail-door corridor mailroom)"],
     "(drive-through courier reception-door corridor reception)", "(load courier parcel1 mailroom)"),
    ("shelf-stocking", "p01.pddl", ["(walk stocker backroom canned-aisle)"],
     "(cut-open stocker carton1 backroom)", "(walk stocker canned-aisle backroom)"),
    ("shelf-stocking", "p01.pddl", [],
     "(unpack stocker soup1 carton1 backroom)", "(cut-open stocker carton1 backroom)"),
    ("shelf-stocking", "p01.pddl",
     ["(cut-open stocker carton1 backroom)", "(unpack stocker soup1 carton1 backroom)"],
     "(shelve stocker soup1 middle-shelf backroom)", "(walk stocker backroom canned-aisle)"),
    ("cleaning", "p02.pddl", ["(go cleaner office kitchen)"],
     "(pick-up-litter cleaner scrap1 office)", "(wipe cleaner counter1 kitchen)"),
    ("cleaning", "p01.pddl", ["(pick-up-litter cleaner wrapper1 kitchen)"],
     "(wipe cleaner counter1 kitchen)", "(throw-away cleaner wrapper1 kitchen-bin kitchen)"),
    ("packing", "p02.pddl", ["(pack toolbox box-a)", "(pack pan box-a)"],
     "(pack iron box-a)", "(pack iron box-b)"),
    ("packing", "p02.pddl", [], "(pack-fragile vase box-a)", "(add-padding box-a)"),
    ("packing", "p02.pddl", ["(seal box-a)"], "(pack pan box-a)", "(pack pan box-b)"),
    ("charging", "p01.pddl",
     ["(drive rover dock-lab-route dock-room lab)", "(inspect rover lab)"],
     "(drive rover lab-hall-route lab hallway)", "(inspect rover lab)"),
    ("charging", "p01.pddl", ["(recharge rover dock-room)", "(drive rover dock-lab-route dock-room lab)"],
     "(recharge rover dock-room)", "(drive rover dock-lab-route lab dock-room)"),
    ("charging", "p01.pddl", ["(drive rover dock-lab-route dock-room lab)"],
     "(recharge rover lab)", "(inspect rover lab)"),
    ("laundry", "p01.pddl", ["(pick-up helper shirt1 hamper1)", "(lay-down helper shirt1 table1)"],
     "(fold helper shirt1 table1)", "(pick-up helper shirt1 table1)"),
]


def _steps(problem, reader, texts):
    if not texts:
        return []
    return list(reader.parse_plan_string(problem, "\n".join(texts) + "\n").actions)


@pytest.mark.parametrize(("folder_name", "problem_name", "prefix", "bad", "good"), RULES,
                         ids=[f"{r[0]}:{r[3]}" for r in RULES])
def test_domain_refuses_a_forbidden_step(folder_name, problem_name, prefix, bad, good):
    pytest.importorskip("unified_planning")
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import SequentialSimulator, get_environment

    get_environment().credits_stream = None
    folder = DOMAINS / folder_name
    reader = PDDLReader()
    problem = reader.parse_problem(str(folder / "domain.pddl"), str(folder / problem_name))
    with SequentialSimulator(problem=problem) as sim:
        def run(texts):
            state = sim.get_initial_state()
            for step, text in zip(_steps(problem, reader, texts), texts):
                assert sim.is_applicable(state, step), f"prefix step {text} is not applicable"
                state = sim.apply(state, step)
            return state

        state = run(prefix)
        assert not sim.is_applicable(state, _steps(problem, reader, [bad])[0]), f"{bad} was allowed"
        assert sim.is_applicable(state, _steps(problem, reader, [good])[0]), f"{good} was refused"


# --- solvable: a planner finds a plan and UP validates it ---------------------


def _enhsp_missing() -> str | None:
    if importlib.util.find_spec("up_enhsp") is None:
        return "numeric domain needs the ENHSP planner: pip install up-enhsp"
    if shutil.which("java") is None:
        return "numeric domain needs ENHSP, which needs java on PATH"
    return None


@pytest.mark.slow
@pytest.mark.parametrize(("folder_name", "problem_name"), all_problems(),
                         ids=[f"{f}/{p}" for f, p in all_problems()])
def test_problem_is_solvable_and_the_plan_validates(folder_name, problem_name):
    up = pytest.importorskip("unified_planning")
    from unified_planning.engines import PlanGenerationResultStatus, ValidationResultStatus
    from unified_planning.io import PDDLReader
    from unified_planning.shortcuts import OneshotPlanner, PlanValidator

    up.shortcuts.get_environment().credits_stream = None
    folder = DOMAINS / folder_name
    if is_numeric(read_domain(folder)):
        reason = _enhsp_missing()
        if reason:
            pytest.skip(reason)
        planner = "enhsp"
    else:
        if importlib.util.find_spec("up_fast_downward") is None:
            pytest.skip("classical domain needs Fast Downward: pip install up-fast-downward")
        planner = "fast-downward"

    problem = PDDLReader().parse_problem(str(folder / "domain.pddl"), str(folder / problem_name))
    with OneshotPlanner(name=planner) as engine:
        result = engine.solve(problem, timeout=60)
    assert result.status in (PlanGenerationResultStatus.SOLVED_SATISFICING,
                             PlanGenerationResultStatus.SOLVED_OPTIMALLY), result.status
    assert result.plan is not None and len(result.plan.actions) > 0
    with PlanValidator(problem_kind=problem.kind) as validator:
        check = validator.validate(problem, result.plan)
    assert check.status == ValidationResultStatus.VALID, check
