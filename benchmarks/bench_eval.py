"""Benchmark of the evaluation harness (``owl2pddl eval``).

    python benchmarks/bench_eval.py [--items N] [--repeat K] [--plan] [--json FILE]

1. Scoring throughput with ``--predictions``: a suite of N items built from
   the bundled example problems of blocksworld, hanoi and
   object-arrangement (half the predictions with renamed objects, so the
   alignment and the equivalence search have work), scored without
   planning, with 1 and with 4 jobs; the peer is parsing the same ground
   truths and predictions alone, in the same run.  ``--plan`` adds a run
   with planning (needs compiler/plan.py and a planner).
2. The equivalence check's cost as the object count grows: blocksworld
   problems of n blocks in random towers against a shuffled renaming of
   themselves (equivalent), and n blocks all on the table (every block
   interchangeable: the search individualises n-1 times); the peer is the
   exact-name F1 (O, I, G) of the same pair.  Median of K runs.

Times are wall-clock on this machine; ratios are against the peer measured
in the same process.
"""
from __future__ import annotations

import argparse
import json
import random
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parent

from owl2pddl.eval import metrics  # noqa: E402
from owl2pddl.eval.facts import problem_facts  # noqa: E402
from owl2pddl.eval.runner import PredictionsDir, RunOptions, run_suite  # noqa: E402
from owl2pddl.eval.score import Domains, ScoreOptions  # noqa: E402
from owl2pddl.eval.suite import read_suite  # noqa: E402
from owl2pddl.pddl.parser import parse_domain, parse_problem  # noqa: E402

EXAMPLES = [(d, p) for d in ("blocksworld", "hanoi", "object-arrangement")
            for p in ("p01", "p02", "p03") if (REPO / "ontologies/domains" / d / f"{p}.pddl").is_file()]
RENAMES = {"hanoi": {"d1": "small", "d2": "medium", "peg-left": "start"},
           "object-arrangement": {"apple1": "the-apple", "arm1": "robot-arm"},
           "blocksworld": {"arm": "gripper"}}


def build(root: Path, n: int) -> tuple[Path, Path]:
    import re

    suite, preds = root / "suite", root / "preds"
    preds.mkdir(parents=True)
    for i in range(n):
        kb_id, name = EXAMPLES[i % len(EXAMPLES)]
        folder = suite / f"item-{i:04d}"
        folder.mkdir(parents=True)
        (folder / "scene.json").write_text(json.dumps({"format": 1, "domain": kb_id}))
        (folder / "instruction.txt").write_text("do it\n")
        text = (REPO / "ontologies/domains" / kb_id / f"{name}.pddl").read_text()
        (folder / "problem.pddl").write_text(text)
        if i % 2:
            for old, new in RENAMES[kb_id].items():
                text = re.sub(rf"(?<![\w-]){re.escape(old)}(?![\w-])", new, text)
        (preds / f"{folder.name}.pddl").write_text(text)
    return suite, preds


def throughput(n: int, plan: bool) -> dict:
    out = {}
    with tempfile.TemporaryDirectory(prefix="bench-eval-") as tmp:
        suite_dir, preds = build(Path(tmp), n)
        suite = read_suite(suite_dir)
        domains = Domains()
        for item in suite.items:  # compile each KB domain once, outside the timings
            domains.get(item.domain)
        start = time.perf_counter()
        for item in suite.items:
            domain = domains.get(item.domain)[1]
            parse_problem(item.problem_text, "truth", domain)
            parse_problem((preds / f"{item.id}.pddl").read_text(), "prediction", domain)
        parse_s = time.perf_counter() - start
        out["parse_only_items_per_s"] = round(n / parse_s, 1)
        runs = [("no_plan_jobs1", 1, False), ("no_plan_jobs4", 4, False)]
        if plan:
            runs.append(("plan_jobs4", 4, True))
        for label, jobs, with_plan in runs:
            target = Path(tmp) / f"out-{label}"
            start = time.perf_counter()
            summary = run_suite(suite, PredictionsDir(preds), target,
                                RunOptions(jobs=jobs, score=ScoreOptions(plan=with_plan)),
                                domains=domains)
            seconds = time.perf_counter() - start
            assert summary.scored == n
            out[f"{label}_items_per_s"] = round(n / seconds, 1)
            out[f"{label}_vs_parse_only"] = round(seconds / parse_s, 2)
            if label == "no_plan_jobs1":
                start = time.perf_counter()
                again = run_suite(suite, PredictionsDir(preds), target, RunOptions(
                    score=ScoreOptions(plan=False)), domains=domains)
                assert again.reused == n
                out["resume_all_done_items_per_s"] = round(n / (time.perf_counter() - start), 1)
        shutil.rmtree(tmp, ignore_errors=True)
    return out


_BW = None


def _bw_domain():
    global _BW
    if _BW is None:
        _BW = parse_domain((REPO / "ontologies/domains/blocksworld/domain.pddl").read_text())
    return _BW


def blocks(names: list[str], towers: list[list[int]]) -> str:
    init = ["(handempty arm)"]
    for tower in towers:
        init.append(f"(ontable {names[tower[0]]})")
        init += [f"(on {names[b]} {names[a]})" for a, b in zip(tower, tower[1:])]
        init.append(f"(clear {names[tower[-1]]})")
    goal = [f"(on {names[i]} {names[i + 1]})" for i in range(0, len(names) - 1, 3)]
    return (f"(define (problem b) (:domain blocksworld) (:objects arm - robot "
            f"{' '.join(names)} - block) (:init {' '.join(init)}) (:goal (and {' '.join(goal)})))")


def pair(n: int, symmetric: bool, seed: int):
    rng = random.Random(seed)
    order = list(range(n))
    if symmetric:
        towers = [[i] for i in order]
    else:
        rng.shuffle(order)
        towers, i = [], 0
        while i < n:
            k = rng.randint(1, 4)
            towers.append(order[i:i + k])
            i += k
    truth_names = [f"b{i}" for i in range(n)]
    perm = list(range(n))
    rng.shuffle(perm)
    other_names = [f"x{perm[i]}" for i in range(n)]
    domain = _bw_domain()
    truth = problem_facts(parse_problem(blocks(truth_names, towers), "t", domain))
    other = problem_facts(parse_problem(blocks(other_names, towers), "o", domain))
    if symmetric:  # the goal pins a few blocks; drop it so every block is alike
        truth = type(truth)(truth.objects, truth.section("init"), truth.names)
        other = type(other)(other.objects, other.section("init"), other.names)
    return other, truth


def median_s(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def equivalence_cost(sizes: list[int], repeat: int) -> list[dict]:
    rows = []
    for symmetric in (False, True):
        for n in sizes:
            other, truth = pair(n, symmetric, seed=n)
            verdict = metrics.equivalence(other, truth, frozenset(), budget=100_000)
            assert verdict.equivalent, (n, symmetric, verdict.verdict)
            f1_s = median_s(lambda: (metrics.f1_objects(other, truth), metrics.f1_init(other, truth),
                                     metrics.f1_goal(other, truth)), repeat)
            eq_s = median_s(lambda: metrics.equivalence(other, truth, frozenset(), budget=100_000),
                            repeat)
            al_s = median_s(lambda: metrics.aligned_facts(other, truth, frozenset()), repeat)
            rows.append({"case": "all on the table" if symmetric else "random towers",
                         "objects": n + 1, "facts": len(truth.facts),
                         "refinements": verdict.refinements,
                         "exact_f1_ms": round(f1_s * 1000, 3), "equivalence_ms": round(eq_s * 1000, 2),
                         "alignment_ms": round(al_s * 1000, 2),
                         "equivalence_vs_f1": round(eq_s / f1_s, 1),
                         "alignment_vs_f1": round(al_s / f1_s, 1)})
    return rows


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--items", type=int, default=90)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--sizes", default="5,10,20,40,80,160")
    parser.add_argument("--plan", action="store_true", help="also score with planning")
    parser.add_argument("--json", metavar="FILE")
    args = parser.parse_args(argv)
    result = {"throughput": throughput(args.items, args.plan),
              "equivalence": equivalence_cost([int(s) for s in args.sizes.split(",")], args.repeat)}
    print(f"scoring {args.items} items with --predictions:")
    for key, value in result["throughput"].items():
        print(f"  {key}: {value}")
    print("equivalence check vs exact-name F1 (same pair, median of "
          f"{args.repeat}):")
    for row in result["equivalence"]:
        print("  " + ", ".join(f"{k}={v}" for k, v in row.items()))
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
