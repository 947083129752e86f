"""The main job, ``owl2pddl run --scene DIR``, end to end with the offline
backend: a generated scene, its plan executed by the Panda in pybullet, and
the scene's own ground-truth goal checked on the simulated state."""
from __future__ import annotations

import json

import pytest

from owl2pddl.cli import main
from owl2pddl.sim.scene import generate, write_scene

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def scene_dir(tmp_path_factory):
    folder = tmp_path_factory.mktemp("scene") / "blocksworld-plain-1"
    write_scene(generate("blocksworld", "plain", 1), folder)
    return folder


def test_run_executes_the_plan_and_reaches_the_scene_goal(scene_dir, tmp_path, capsys):
    rc = main(["run", "--scene", str(scene_dir), "--domain", "blocksworld", "--no-check",
               "-o", str(tmp_path / "out"), "--quiet"])
    captured = capsys.readouterr()
    assert rc == 0, captured.err
    assert captured.out.startswith("(") and captured.out.rstrip().splitlines()[-1].startswith("; cost")
    assert "pybullet build time" not in captured.out  # pybullet's banner goes to stderr
    execution = json.loads((tmp_path / "out" / "attempt-01" / "execution.json").read_text())
    assert execution["ok"] and execution["completed"] and execution["ground_truth_goal_reached"]
    run = json.loads((tmp_path / "out" / "run.json").read_text())
    assert run["status"] == "done" and run["executed"] is True
    # The offline backend's problem is the scene's ground truth.
    assert (tmp_path / "out" / "problem.pddl").read_text() == (scene_dir / "problem.pddl").read_text()


def test_a_grasp_lost_mid_action_is_perceived_and_planned_again(scene_dir, tmp_path):
    """The first lift drops the block: the step fails (never a false
    success), the tree looks again, re-prompts and finishes the job."""
    from owl2pddl import tree
    from owl2pddl.kb.backend import open_kb
    from owl2pddl.kb.bundle import bundled_kb_path
    from owl2pddl.perceive.classical import ClassicalDetector
    from owl2pddl.pipeline import Artefacts, Config, RunState, inputs_from_scene
    from owl2pddl.sim.executor import SceneExecutor
    from owl2pddl.vlm.base import load_backend

    dropped = []

    def slip_once(phase, arm):
        if phase == "lift" and not dropped:
            dropped.append(phase)
            arm.drop()

    executor = SceneExecutor(scene_dir, on_phase=slip_once)
    kb = str(bundled_kb_path())
    state = RunState(Config(kb, load_backend("offline"), domain_id="blocksworld",
                            detector=ClassicalDetector(), check_gate=False, executor=executor,
                            graph=open_kb(kb).read_all()),
                     inputs_from_scene(scene_dir), Artefacts(tmp_path / "out"))
    try:
        outcome = tree.run(state, tree.STAGES_RUN)
    finally:
        executor.close()
    assert dropped, "the fault was never injected"
    first = json.loads((tmp_path / "out" / "attempt-01" / "execution.json").read_text())
    assert not first["ok"] and first["reasons"][0]["stage"] == "execute"
    assert outcome.ok, outcome.state.reasons
    assert outcome.state.attempt == 2
    second = json.loads((tmp_path / "out" / "attempt-02" / "execution.json").read_text())
    assert second["ok"] and second["ground_truth_goal_reached"]
    assert "[execute/" in (tmp_path / "out" / "attempt-02" / "prompt.txt").read_text()


def test_scene_and_run_print_nothing_on_stderr_with_quiet(tmp_path):
    """pybullet prints a build banner on stderr when first imported; in a
    fresh process `owl2pddl scene` and `owl2pddl run --quiet` leave stderr
    empty (the banner is swallowed at the import)."""
    import subprocess
    import sys

    scene = tmp_path / "scene"
    made = subprocess.run([sys.executable, "-m", "owl2pddl.cli", "scene", "--domain", "blocksworld",
                           "--variant", "plain", "--seed", "1", "-o", str(scene)],
                          capture_output=True, text=True, timeout=300)
    assert made.returncode == 0 and made.stderr == "", made.stderr
    ran = subprocess.run([sys.executable, "-m", "owl2pddl.cli", "run", "--scene", str(scene),
                          "--no-check", "--quiet", "-o", str(tmp_path / "out")],
                         capture_output=True, text=True, timeout=300)
    assert ran.returncode == 0 and ran.stderr == "", ran.stderr
