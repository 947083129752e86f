"""Benchmark of plan execution with the Panda arm: time per action as the
scene grows from 4 to 16 objects.

    python benchmarks/bench_sim_exec.py [--repeat N] [--json FILE]

For each count, ``N`` seeded scenes are generated and a plan executed in a
fresh world:

* blocksworld (``LO`` layouts, every block on the table): a hand-made plan
  that stacks the blocks in pairs, ``pick-up x`` then ``stack x y``, so the
  plan has as many actions as there are blocks;
* object-arrangement (``LO`` layouts): the planner's plan for the scene's
  own goal (scenes whose plan fails are counted, not timed).

The peer, measured in the same run, is pybullet alone: the same scene with
the arm mounted, stepped ``stepSimulation`` after ``stepSimulation`` for as
many steps as the execution ran, with nothing else.  The ratio says what
the executor adds to the physics: IK, collision checks, grasp and spot
search, reading the state back after each action.  Times are medians, in
milliseconds.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import statistics
import time

from owl2pddl import ir
from owl2pddl.plan import PlanStep, solve
from owl2pddl.pddl.parser import parse_problem
from owl2pddl.sim.execute import execute_plan, kb_grounding
from owl2pddl.sim.mount import mount_arm
from owl2pddl.sim.scene import generate
from owl2pddl.sim.truth import kb_domain
from owl2pddl.sim.world import build_world

COUNTS = (4, 8, 12, 16)


def pair_plan(scene) -> tuple[PlanStep, ...]:
    names = sorted(o.name for o in scene.spec.objects)
    plan = []
    for top, bottom in zip(names[0::2], names[1::2]):
        plan += [PlanStep("pick-up", ("arm", top)), PlanStep("stack", ("arm", top, bottom))]
    return tuple(plan)


def bare_steps(scene, steps: int) -> float:
    """Seconds for ``steps`` bare stepSimulation calls in the same scene."""
    import pybullet as p

    with build_world(scene.spec) as world:
        mount_arm(world)
        start = time.perf_counter()
        for _ in range(steps):
            p.stepSimulation(physicsClientId=world.client)
        return time.perf_counter() - start


def run(domain_id: str, count: int, repeat: int) -> dict:
    domain, grounding = kb_domain(domain_id), kb_grounding(domain_id)
    per_action, per_step, ratios, ok, actions, failed = [], [], [], 0, 0, 0
    for seed in range(repeat):
        scene = generate(domain_id, "LO", seed, count)
        problem = parse_problem(scene.problem_text, f"{scene.name}.pddl", domain)
        if domain_id == "blocksworld":
            plan = pair_plan(scene)
            goal = tuple(ir.Atom("on", (ir.Const(s.args[1]), ir.Const(s.args[2])))
                         for s in plan if s.action == "stack")
            problem = dataclasses.replace(problem, goal=ir.And(goal))
        else:
            found = solve(domain, problem, timeout=60)
            if not found.ok:
                failed += 1
                continue
            plan = found.steps
        with build_world(scene.spec) as world:
            start = time.perf_counter()
            result = execute_plan(world, domain, plan, problem=problem, grounding=grounding)
            took = time.perf_counter() - start
        done = len(result.outcomes)
        ok += result.ok
        actions += done
        peer = bare_steps(scene, result.sim_steps)
        per_action.append(took * 1000 / max(done, 1))
        per_step.append(took * 1e6 / max(result.sim_steps, 1))
        ratios.append(took / peer if peer > 0 else float("nan"))
    return {"domain": domain_id, "objects": count, "runs": len(per_action), "ok": ok,
            "no_plan": failed, "actions": actions,
            "ms_per_action": round(statistics.median(per_action), 1) if per_action else None,
            "us_per_sim_step": round(statistics.median(per_step), 1) if per_step else None,
            "ratio_vs_bare_steps": round(statistics.median(ratios), 2) if ratios else None}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--domains", default="blocksworld,object-arrangement")
    ap.add_argument("--json", help="also write the rows as JSON here")
    args = ap.parse_args(argv)
    rows = []
    print(f"{'domain':20} {'objs':>4} {'runs':>4} {'ok':>3} {'acts':>5} {'ms/action':>10} "
          f"{'us/step':>8} {'x bare':>7}")
    for domain_id in args.domains.split(","):
        for count in COUNTS:
            row = run(domain_id, count, args.repeat)
            rows.append(row)
            print(f"{row['domain']:20} {row['objects']:>4} {row['runs']:>4} {row['ok']:>3} "
                  f"{row['actions']:>5} {row['ms_per_action'] or '-':>10} "
                  f"{row['us_per_sim_step'] or '-':>8} {row['ratio_vs_bare_steps'] or '-':>7}",
                  flush=True)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(rows, fh, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
