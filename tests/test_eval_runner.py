"""The evaluation harness end to end: suites read from folders, predictions
equal to the ground truth score 100, an empty predictions folder scores 0,
an interrupted run resumes without counting anything twice, --jobs does not
change the tables, and the CLI's outputs and exit codes."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from owl2pddl.cli import main
from owl2pddl.errors import Owl2PddlError
from owl2pddl.eval.report import COLUMNS, table, to_csv, to_json, to_markdown, write_reports
from owl2pddl.eval.runner import PredictionsDir, RunOptions, run_suite
from owl2pddl.eval.score import METRICS, Domains, ScoreOptions
from owl2pddl.eval.suite import read_suite

from conftest import REPO

DOMAINS = REPO / "ontologies" / "domains"
#: (item id, domain, example problem, variant): three domains, four variants.
ITEMS = [
    ("bw-1", "blocksworld", "p01", "plain"), ("bw-2", "blocksworld", "p02", "plain"),
    ("bw-3", "blocksworld", "p03", "plain"),
    ("hanoi-1", "hanoi", "p01", "plain"), ("hanoi-2", "hanoi", "p02", "plain"),
    ("oa-1", "object-arrangement", "p01", "plain"), ("oa-2", "object-arrangement", "p02", "LO"),
    ("oa-3", "object-arrangement", "p02", "MO"), ("oa-4", "object-arrangement", "p01", "R"),
]
NO_PLAN = RunOptions(score=ScoreOptions(plan=False))


def make_suite(root: Path, items=ITEMS) -> Path:
    """A suite folder built by hand from the bundled example problems."""
    for item_id, kb_id, name, variant in items:
        folder = root / item_id
        folder.mkdir(parents=True)
        (folder / "scene.json").write_text(json.dumps({"format": 1, "domain": kb_id,
                                                       "variant": variant}))
        (folder / "instruction.txt").write_text(f"solve {kb_id} {name}\n")
        shutil.copy(DOMAINS / kb_id / f"{name}.pddl", folder / "problem.pddl")
    return root


def copy_truths(suite: Path, out: Path, nested: bool = False) -> Path:
    out.mkdir()
    for folder in sorted(p for p in suite.iterdir() if p.is_dir()):
        target = out / folder.name / "problem.pddl" if nested else out / f"{folder.name}.pddl"
        target.parent.mkdir(exist_ok=True)
        shutil.copy(folder / "problem.pddl", target)
    return out


@pytest.fixture(scope="module")
def domains():
    return Domains()


@pytest.fixture
def suite(tmp_path):
    return make_suite(tmp_path / "suite")


def files(out: Path) -> dict[str, bytes]:
    return {n: (out / n).read_bytes() for n in ("table.md", "table.csv", "table.json", "table.png")}


# --- suites -------------------------------------------------------------------


def test_a_suite_is_its_scene_folders_sorted(suite):
    read = read_suite(suite)
    assert [i.id for i in read.items] == sorted(i[0] for i in ITEMS)
    oa2 = next(i for i in read.items if i.id == "oa-2")
    assert (oa2.domain, oa2.variant, oa2.instruction) == ("object-arrangement", "LO",
                                                          "solve object-arrangement p02")


def test_a_suite_json_lists_items_in_its_order(suite):
    (suite / "suite.json").write_text(json.dumps({"format": 1, "items": [
        "hanoi-1", {"id": "first-bw", "path": "bw-1"}]}))
    assert [i.id for i in read_suite(suite).items] == ["hanoi-1", "first-bw"]


def test_broken_suites_are_errors_naming_the_file(tmp_path, suite):
    (suite / "bw-1" / "problem.pddl").unlink()
    with pytest.raises(Owl2PddlError, match=r"bw-1/problem\.pddl: error: missing"):
        read_suite(suite)
    (tmp_path / "empty").mkdir()
    with pytest.raises(Owl2PddlError, match="no items"):
        read_suite(tmp_path / "empty")
    (suite / "suite.json").write_text(json.dumps({"items": ["../x y"]}))
    with pytest.raises(Owl2PddlError, match="item id 'x y'"):
        read_suite(suite)


# --- scoring a suite ----------------------------------------------------------


def test_the_ground_truth_as_predictions_scores_100_everywhere(tmp_path, suite, domains):
    for nested in (False, True):
        preds = copy_truths(suite, tmp_path / f"preds-{nested}", nested)
        summary = run_suite(read_suite(suite), PredictionsDir(preds), tmp_path / f"out-{nested}",
                            NO_PLAN, domains=domains)
        assert (summary.scored, summary.reused, summary.failed) == (len(ITEMS), 0, ())
        rows = table(summary.results).rows
        assert [(r.domain, r.variant) for r in rows] == [
            ("blocksworld", "plain"), ("hanoi", "plain"), ("object-arrangement", "plain"),
            ("object-arrangement", "LO"), ("object-arrangement", "MO"),
            ("object-arrangement", "R"), ("all", "")]
        for row in rows:
            assert {k: v for (k, _), v in zip(COLUMNS, row.values) if v is not None} == {
                k: 100.0 for k in METRICS if k not in ("f_plan", "f_plan_gt")}


def test_an_empty_predictions_folder_scores_0_without_crashing(tmp_path, suite, domains):
    (tmp_path / "none").mkdir()
    summary = run_suite(read_suite(suite), PredictionsDir(tmp_path / "none"), tmp_path / "out",
                        RunOptions(), domains=domains)  # planning on: nothing to plan
    assert summary.scored == len(ITEMS)
    for row in table(summary.results).rows:
        assert set(row.values) == {0.0}
    doc = json.loads((tmp_path / "out" / "items" / "bw-1" / "result.json").read_text())
    assert [r["code"] for r in doc["reasons"]] == ["no-prediction"]


def test_per_item_artefacts_are_written(tmp_path, suite, domains):
    preds = copy_truths(suite, tmp_path / "preds")
    (preds / "hanoi-2.pddl").write_text("(define (problem broken")
    run_suite(read_suite(suite), PredictionsDir(preds), tmp_path / "out", NO_PLAN, domains=domains)
    item = tmp_path / "out" / "items" / "hanoi-2"
    assert (item / "problem.pddl").read_text() == "(define (problem broken"
    doc = json.loads((item / "result.json").read_text())
    assert doc["metrics"]["f_syn_problem"] == 0.0 and doc["reasons"][0]["stage"] == "parse"


class _Interrupted(PredictionsDir):
    """Stops the run (as Ctrl-C would) when it reaches item ``stop``."""

    def __init__(self, root, stop: str):
        super().__init__(root)
        self.stop = stop

    def get(self, item, item_dir):
        if item.id == self.stop:
            raise KeyboardInterrupt
        return super().get(item, item_dir)


def test_an_interrupted_run_resumes_and_counts_each_item_once(tmp_path, suite, domains):
    preds = copy_truths(suite, tmp_path / "preds")
    (preds / "bw-2.pddl").write_text("(define (problem nope")  # a result that differs
    read = read_suite(suite)
    out = tmp_path / "out"
    with pytest.raises(KeyboardInterrupt):
        run_suite(read, _Interrupted(preds, stop="hanoi-2"), out, NO_PLAN, domains=domains)
    before = sorted(p.parent.name for p in out.glob("items/*/result.json"))
    # Suite order, stopped at hanoi-2 (the worker may have begun one more).
    assert before[:4] == ["bw-1", "bw-2", "bw-3", "hanoi-1"] and "hanoi-2" not in before
    assert len(before) < len(ITEMS) - 1
    resumed = run_suite(read, PredictionsDir(preds), out, NO_PLAN, domains=domains)
    assert (resumed.reused, resumed.scored) == (len(before), len(ITEMS) - len(before))
    assert [r["item"] for r in resumed.results] == [i.id for i in read.items]
    again = run_suite(read, PredictionsDir(preds), out, NO_PLAN, domains=domains)
    assert (again.reused, again.scored) == (len(ITEMS), 0)
    write_reports(table(resumed.results), out)
    fresh = tmp_path / "fresh"
    write_reports(table(run_suite(read, PredictionsDir(preds), fresh, NO_PLAN,
                                  domains=domains).results), fresh)
    assert files(out) == files(fresh)
    bw = table(resumed.results).rows[0]
    assert (bw.domain, bw.n) == ("blocksworld", 3)
    assert bw.values[0] == pytest.approx(200 / 3)


def test_a_changed_prediction_is_rescored_on_rerun(tmp_path, suite, domains):
    preds = copy_truths(suite, tmp_path / "preds")
    read, out = read_suite(suite), tmp_path / "out"
    run_suite(read, PredictionsDir(preds), out, NO_PLAN, domains=domains)
    (preds / "oa-1.pddl").write_text("")
    rerun = run_suite(read, PredictionsDir(preds), out, NO_PLAN, domains=domains)
    assert (rerun.reused, rerun.scored) == (len(ITEMS) - 1, 1)
    oa1 = next(r for r in rerun.results if r["item"] == "oa-1")
    assert oa1["metrics"]["f1_init"] == 0.0


def test_jobs_do_not_change_the_tables(tmp_path, suite, domains):
    preds = copy_truths(suite, tmp_path / "preds")
    (preds / "bw-1.pddl").write_text((preds / "bw-1.pddl").read_text().replace("red", "crimson"))
    (preds / "oa-3.pddl").unlink()
    read = read_suite(suite)
    tables = []
    for jobs in (1, 4):
        out = tmp_path / f"out-{jobs}"
        summary = run_suite(read, PredictionsDir(preds), out,
                            RunOptions(jobs=jobs, score=ScoreOptions(plan=False)), domains=domains)
        write_reports(table(summary.results), out)
        tables.append(files(out))
    assert tables[0] == tables[1]
    assert tables[0]["table.png"].startswith(b"\x89PNG")


def test_tables_in_three_formats_agree(tmp_path, suite, domains):
    preds = copy_truths(suite, tmp_path / "preds")
    (preds / "hanoi-1.pddl").unlink()
    t = table(run_suite(read_suite(suite), PredictionsDir(preds), tmp_path / "out", NO_PLAN,
                        domains=domains).results)
    doc = json.loads(to_json(t))
    hanoi = next(r for r in doc["rows"] if r["domain"] == "hanoi")
    assert (hanoi["n"], hanoi["f1_init"], hanoi["f_plan"]) == (2, 50.0, None)
    assert "| hanoi | plain | 2 | 50.0 | 50.0 | 50.0 |  | 50.0 |" in to_markdown(t)
    assert "hanoi,plain,2,50.0,50.0,50.0,,50.0," in to_csv(t)


# --- the command line ---------------------------------------------------------


def test_the_eval_command_writes_tables_and_prints_markdown(tmp_path, suite, capsys):
    preds = copy_truths(suite, tmp_path / "preds", nested=True)
    out = tmp_path / "out"
    code = main(["eval", str(suite), "--predictions", str(preds), "-o", str(out), "--no-plan",
                 "--jobs", "2"])
    printed, err = capsys.readouterr()
    assert code == 0, err
    assert printed == (out / "table.md").read_text()
    assert "9 item(s) scored, 0 reused" in err
    assert json.loads((out / "table.json").read_text())["rows"][-1]["f1_goal"] == 100.0


def test_the_eval_command_refuses_bad_input_in_one_line(tmp_path, suite, capsys):
    (suite / "bw-1" / "scene.json").write_text(json.dumps({"format": 1, "domain": "no-such"}))
    (tmp_path / "preds").mkdir()
    code = main(["eval", str(suite), "--predictions", str(tmp_path / "preds"), "-o",
                 str(tmp_path / "out"), "--no-plan"])
    err = capsys.readouterr().err
    assert code == 2 and "no-such" in err and len(err.strip().splitlines()) == 1
    with pytest.raises(SystemExit) as exit_:
        main(["eval", str(suite), "-o", str(tmp_path / "out")])  # neither source
    assert exit_.value.code == 2


@pytest.mark.slow
def test_planning_the_ground_truth_scores_100_on_f_plan_and_f_plan_gt(tmp_path, domains):
    suite = make_suite(tmp_path / "suite", [i for i in ITEMS if i[2] == "p01"])
    preds = copy_truths(suite, tmp_path / "preds")
    summary = run_suite(read_suite(suite), PredictionsDir(preds), tmp_path / "out",
                        RunOptions(jobs=2), domains=domains)
    for row in table(summary.results).rows:
        assert set(row.values) == {100.0}, row
    assert (tmp_path / "out" / "items" / "hanoi-1" / "plan.txt").read_text().startswith("(move")
