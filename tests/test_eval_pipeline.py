"""``owl2pddl eval --vlm NAME``: the real pipeline on generated scenes.

What a user comparing systems depends on: the offline baseline scores what
it gets right; a system that refuses (no domain fits the instruction, the
model answers nonsense) is scored 0 and counted in the means, never left
out; only a model that cannot be reached leaves an item for a rerun."""
from __future__ import annotations

import json
import shutil
import socket
from pathlib import Path

import pytest

from owl2pddl.cli import main

pytest.importorskip("pybullet")

SCENES = (("blocksworld", "plain", 3), ("hanoi", "plain", 3))


@pytest.fixture(scope="module")
def scene_suite(tmp_path_factory) -> Path:
    from owl2pddl.sim.scene import generate, scene_name, write_scene

    root = tmp_path_factory.mktemp("suite")
    for domain, variant, seed in SCENES:
        write_scene(generate(domain, variant, seed), root / scene_name(domain, variant, seed))
    return root


def copy_suite(suite: Path, target: Path) -> Path:
    shutil.copytree(suite, target)
    return target


def results(out: Path) -> dict[str, dict]:
    return {p.parent.name: json.loads(p.read_text()) for p in sorted(out.glob("items/*/result.json"))}


def overall(out: Path) -> dict:
    """The table's last row: the mean over every item."""
    row = json.loads((out / "table.json").read_text())["rows"][-1]
    assert row["domain"] == "all"
    return row


def test_the_offline_backend_is_scored_on_every_item(tmp_path, scene_suite):
    out = tmp_path / "out"
    assert main(["eval", str(scene_suite), "--vlm", "offline", "-o", str(out), "--no-plan"]) == 0
    scored = results(out)
    assert len(scored) == len(SCENES)
    for item, doc in scored.items():
        assert doc["metrics"]["equivalence"] == 1.0, (item, doc["reasons"])
        assert (out / "items" / item / "pipeline" / "attempt-01" / "prompt.txt").is_file()


def test_a_domain_selection_that_refuses_scores_0_and_is_counted(tmp_path, scene_suite):
    suite = copy_suite(scene_suite, tmp_path / "suite")
    refused = sorted(p for p in suite.iterdir() if p.is_dir())[0]
    (refused / "instruction.txt").write_text("qwzx vlorp gnarfle\n")
    out = tmp_path / "out"
    assert main(["eval", str(suite), "--vlm", "offline", "--select", "-o", str(out),
                 "--no-plan"]) == 0
    scored = results(out)
    assert len(scored) == len(SCENES)  # in the tables, not left for a rerun
    doc = scored[refused.name]
    assert doc["reasons"][0]["stage"] == "select"
    assert doc["reasons"][0]["code"] == "no-domain-fits"
    assert all(v in (0.0, None) for v in doc["metrics"].values()), doc["metrics"]
    # The other item's domain is selected and scored as without --select.
    other = next(d for name, d in scored.items() if name != refused.name)
    assert other["metrics"]["equivalence"] == 1.0
    row = overall(out)
    assert row["n"] == len(SCENES)
    assert row["equivalence"] == pytest.approx(50.0)


def test_replies_that_never_parse_score_0(tmp_path, scene_suite):
    replies = tmp_path / "replies.json"
    replies.write_text(json.dumps({"replies": ["I cannot see any blocks."] * 3}))
    suite = copy_suite(scene_suite, tmp_path / "suite")
    for extra in sorted(p for p in suite.iterdir() if p.is_dir())[1:]:
        shutil.rmtree(extra)
    out = tmp_path / "out"
    assert main(["eval", str(suite), "--vlm", "replay", "--vlm-option", f"path={replies}",
                 "--vlm-option", "strict=false", "-o", str(out), "--no-plan"]) == 0
    (doc,) = results(out).values()
    assert doc["metrics"]["f1_objects"] == 0.0 and doc["metrics"]["f_syn"] == 0.0
    assert doc["reasons"], "a zero says why"


def _closed_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_model_that_cannot_be_reached_leaves_items_for_a_rerun(tmp_path, scene_suite, capsys):
    out = tmp_path / "out"
    args = ["eval", str(scene_suite), "--vlm", "openai", "-o", str(out), "--no-plan",
            "--vlm-option", f"base_url=http://127.0.0.1:{_closed_port()}/v1",
            "--vlm-option", "model=m", "--vlm-option", "api_key=k",
            "--vlm-option", "max_retries=0", "--vlm-option", "timeout=2"]
    assert main(args) == 1
    assert results(out) == {}
    err = capsys.readouterr().err
    assert "could not be asked" in err and "rerun" in err
    # The rerun asks again (nothing was stored as a score).
    assert main(args) == 1
    assert results(out) == {}
