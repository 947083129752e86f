"""How often the main job succeeds on generated scenes, per domain and variant.

    python benchmarks/sim_success.py [--seeds N] [--first S] [--domains A,B]
                                     [--variants V,W] [--jobs J] [--json FILE]

For every domain, variant and seed a scene folder is generated
(``owl2pddl scene``), and the behaviour tree of ``owl2pddl run --scene DIR
--domain ID --no-check`` runs on it in this process: the offline backend
with the classical detector writes the problem, the planner plans, and the
Panda executes the plan in the folder's own simulation
(``owl2pddl.sim.executor.SceneExecutor``, as ``owl2pddl run`` does).  Three
things are counted per scene:

* ``problem``  -- the offline backend's first problem is the folder's
  ground-truth ``problem.pddl``, byte for byte (but for the case of the
  problem's name);
* ``executed`` -- the first attempt's execution (``attempt-01/execution.json``)
  is ``ok`` and reaches the folder's ground-truth goal: the plan did it, with
  no re-plan;
* ``done``     -- the run ended ``done`` (re-plans after a failure allowed,
  within the usual budget of 3 attempts) with the ground-truth goal reached.

The table gives each as ``passed/scenes`` and the rows' total; scenes that
failed are listed below it with the first reason.  Scenes are independent,
so ``--jobs`` runs them in that many processes.
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

DOMAINS = ("blocksworld", "hanoi", "object-arrangement")
VARIANTS = ("plain", "LO", "MO", "R")


def run_scene(task: tuple[str, str, int]) -> dict:
    """Generate one scene and run the main job on it; what came of it."""
    domain, variant, seed = task
    from owl2pddl import tree
    from owl2pddl.kb.bundle import bundled_kb_path
    from owl2pddl.perceive.classical import ClassicalDetector
    from owl2pddl.pipeline import Artefacts, Config, RunState, inputs_from_scene
    from owl2pddl.sim.executor import SceneExecutor
    from owl2pddl.sim.scene import generate, scene_name, write_scene
    from owl2pddl.vlm.base import load_backend

    start = time.perf_counter()
    row = {"domain": domain, "variant": variant, "seed": seed, "problem": False,
           "executed": False, "done": False, "reason": ""}
    with tempfile.TemporaryDirectory(prefix="sim-success-") as tmp:
        # The problem's name comes from the folder's: name it as the scene.
        folder, out = Path(tmp) / scene_name(domain, variant, seed), Path(tmp) / "out"
        try:
            write_scene(generate(domain, variant, seed), folder)
        except Exception as exc:  # a scene that cannot be made counts as a failure
            row["reason"] = f"scene: {exc}"
            return row
        kb = str(bundled_kb_path())
        executor = SceneExecutor(folder)
        config = Config(kb, load_backend("offline"), domain_id=domain,
                        detector=ClassicalDetector(), check_gate=False, executor=executor,
                        graph=_graph(kb))
        state = RunState(config, inputs_from_scene(folder), Artefacts(out))
        try:
            outcome = tree.run(state, tree.STAGES_RUN)
        finally:
            executor.close()
        truth = (folder / "problem.pddl").read_text(encoding="utf-8")
        first = out / "attempt-01"
        row["problem"] = _same_problem(_read(first / "problem.pddl"), truth)
        execution = _json(first / "execution.json")
        row["executed"] = bool(execution.get("ok") and execution.get("ground_truth_goal_reached"))
        last = _json(out / f"attempt-{state.attempt:02d}" / "execution.json")
        row["done"] = bool(outcome.ok and last.get("ground_truth_goal_reached"))
        if not row["executed"]:
            reasons = execution.get("reasons") or [r.to_dict() for r in state.reasons]
            row["reason"] = _first_reason(reasons) or outcome.status
    row["seconds"] = round(time.perf_counter() - start, 2)
    return row


_GRAPHS: dict = {}


def _graph(kb: str):
    if kb not in _GRAPHS:
        from owl2pddl.kb.backend import open_kb

        _GRAPHS[kb] = open_kb(kb).read_all()
    return _GRAPHS[kb]


def _read(path: Path) -> str | None:
    return path.read_text(encoding="utf-8") if path.is_file() else None


def _same_problem(text: str | None, truth: str) -> bool:
    """Byte for byte the same, but for the case of the problem's name on
    the first line (PDDL names are case-insensitive, and the pipeline
    writes the folder's name in lower case)."""
    if text is None:
        return False
    head, _, rest = text.partition("\n")
    truth_head, _, truth_rest = truth.partition("\n")
    return head.lower() == truth_head.lower() and rest == truth_rest


def _json(path: Path) -> dict:
    return json.loads(path.read_text(encoding="utf-8")) if path.is_file() else {}


def _first_reason(reasons: list) -> str:
    if not reasons:
        return ""
    r = reasons[0]
    return f"{r.get('stage')}/{r.get('code')}: {r.get('where', '')} {r.get('message', '')}"[:200]


def table(rows: list[dict], domains, variants) -> str:
    def share(subset: list[dict], key: str) -> str:
        return f"{sum(r[key] for r in subset)}/{len(subset)}"

    lines = [f"{'domain':20} {'variant':7} {'problem':>9} {'executed':>9} {'done':>9}"]
    for domain in domains:
        for variant in variants:
            subset = [r for r in rows if r["domain"] == domain and r["variant"] == variant]
            if subset:
                lines.append(f"{domain:20} {variant:7} {share(subset, 'problem'):>9} "
                             f"{share(subset, 'executed'):>9} {share(subset, 'done'):>9}")
    total = len(rows) or 1
    lines.append(f"{'all':20} {'':7} {share(rows, 'problem'):>9} {share(rows, 'executed'):>9} "
                 f"{share(rows, 'done'):>9}")
    lines.append(f"{'rate':20} {'':7} {sum(r['problem'] for r in rows) / total:>9.1%} "
                 f"{sum(r['executed'] for r in rows) / total:>9.1%} "
                 f"{sum(r['done'] for r in rows) / total:>9.1%}")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=20, help="seeds per domain and variant")
    ap.add_argument("--first", type=int, default=0, help="the first seed")
    ap.add_argument("--domains", default=",".join(DOMAINS))
    ap.add_argument("--variants", default=",".join(VARIANTS))
    ap.add_argument("--jobs", type=int, default=1, help="processes to run scenes in")
    ap.add_argument("--json", help="also write one row per scene as JSON here")
    args = ap.parse_args(argv)
    domains, variants = args.domains.split(","), args.variants.split(",")
    tasks = [(d, v, s) for d in domains for v in variants
             for s in range(args.first, args.first + args.seeds)]
    start = time.perf_counter()
    if args.jobs > 1:
        import multiprocessing

        with multiprocessing.get_context("spawn").Pool(args.jobs) as pool:
            rows = pool.map(run_scene, tasks, chunksize=1)
    else:
        rows = [run_scene(t) for t in tasks]
    print(table(rows, domains, variants))
    failed = [r for r in rows if not (r["problem"] and r["executed"])]
    for r in failed:
        print(f"  {r['domain']} {r['variant']} {r['seed']}: problem {'ok' if r['problem'] else 'DIFFERS'}"
              f", {r['reason'] or 'executed'}")
    print(f"{len(rows)} scenes in {time.perf_counter() - start:.0f} s", file=sys.stderr)
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=1) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
