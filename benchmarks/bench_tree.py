"""Time per behavior-tree stage for the pipeline with the replay backend on
each bundled robot domain (so the model's own latency is excluded), and
process start to first output.

    python benchmarks/bench_tree.py [--repeat N]

Per domain: the tree runs twice on the domain's p01 (the reply is the right
problem file at once), stages Generate DF (KB already read), Detect (a
listed detector), Generate Prompt, Generate PF (replay), Check PF and Compute
Plan (the planner + UP's validator); the best of N runs is reported.  The
peer for each stage time is the same domain's Compute Plan, so a ratio
below 1 means the stage costs less than planning.  Start-up: `owl2pddl
plan --help` and the time to the first line `owl2pddl problem` prints,
against `python -c pass` measured in the same run.
"""
from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

STAGES = ("Generate DF", "Detect", "Generate Prompt", "Generate PF", "Check PF", "Compute Plan")


def stage_times(kb_id: str, graph, repeat: int) -> dict[str, float]:
    from owl2pddl import tree
    from owl2pddl.kb.bundle import bundled_kb_path, domain_sources
    from owl2pddl.kb.extract import extract_domain
    from owl2pddl.pddl.parser import parse_problem
    from owl2pddl.perceive.base import Detection
    from owl2pddl.perceive.listed import ListedDetector
    from owl2pddl.pipeline import Artefacts, Config, Inputs, RunState
    from owl2pddl.vlm.base import load_backend

    domain = extract_domain(graph, kb_id)
    text = (domain_sources() / kb_id / "p01.pddl").read_text()
    truth = parse_problem(text, "p01.pddl", domain)
    best: dict[str, float] = {}
    for _ in range(repeat):
        with tempfile.TemporaryDirectory() as tmp:
            replies = Path(tmp) / "replies.json"
            replies.write_text(json.dumps({"replies": [text]}))
            state = RunState(Config(str(bundled_kb_path()), load_backend("replay", path=str(replies)),
                                    domain_id=kb_id, check_gate=False, graph=graph,
                                    detector=ListedDetector(Detection(o.type) for o in truth.objects)),
                             Inputs("benchmark", observation=object()), Artefacts(Path(tmp) / "out"))
            outcome = tree.run(state, tree.STAGES_PLAN)
            assert outcome.ok, (kb_id, state.reasons)
            for stage in STAGES:
                value = state.stage_seconds.get(stage, 0.0)
                best[stage] = min(best.get(stage, value), value)
    return best


def first_output(cmd: list[str]) -> float:
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    proc.stdout.readline()
    elapsed = time.perf_counter() - start
    proc.kill()
    proc.wait()
    return elapsed


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    from owl2pddl.kb.backend import open_kb
    from owl2pddl.kb.bundle import bundled_kb_path
    from owl2pddl.kb.extract import list_domains

    graph = open_kb(str(bundled_kb_path())).read_all()
    print("| domain | " + " | ".join(STAGES) + " | prompt / plan |")
    print("|---|" + "---:|" * (len(STAGES) + 1))
    for kb_id in list_domains(graph):
        times = stage_times(kb_id, graph, args.repeat)
        cells = " | ".join(f"{1000 * times[s]:.1f} ms" for s in STAGES)
        ratio = times["Generate Prompt"] / times["Compute Plan"]
        print(f"| {kb_id} | {cells} | {ratio:.3f} |")
    exe = str(Path(sys.executable).with_name("owl2pddl"))
    peer = min(first_output([sys.executable, "-c", "print('x')"]) for _ in range(3))
    helped = min(first_output([exe, "plan", "--help"]) for _ in range(3))
    with tempfile.TemporaryDirectory() as tmp:
        from PIL import Image

        Image.new("RGB", (8, 8)).save(Path(tmp) / "i.png")
        (Path(tmp) / "r.json").write_text(json.dumps({"replies": ["(define"]}))
        problem = min(first_output([exe, "problem", "--image", str(Path(tmp) / "i.png"),
                                    "--instruction", "stack", "--domain", "blocksworld",
                                    "--no-check", "--vlm", "replay", "--vlm-option",
                                    f"path={Path(tmp) / 'r.json'}", "--budget", "1",
                                    "-o", str(Path(tmp) / "o")]) for _ in range(3))
    print(f"\nstart-up (first line of output): python -c {1000 * peer:.0f} ms; "
          f"owl2pddl plan --help {1000 * helped:.0f} ms ({helped / peer:.1f}x); "
          f"owl2pddl problem {1000 * problem:.0f} ms ({problem / peer:.1f}x)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
