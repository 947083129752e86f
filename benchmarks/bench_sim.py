"""Benchmark of the simulation stages: scene build, settle, render, detect.

    python benchmarks/bench_sim.py [--repeat N] [--accuracy SEEDS] [--json FILE]

For each domain and for 4 to 16 movable objects (Hanoi: 4 to 8 disks),
``N`` seeded layouts are built in fresh pybullet worlds and timed stage by
stage: building the bodies, settling them, rendering the 640x480 frame
(RGB, depth, segmentation; ER_TINY_RENDERER), running the classical
detector on it, and the whole ``generate`` call (layout draws, checks and
the ground-truth problem included).  The peer, measured in the same run,
is pybullet with nothing but the table: building that world and rendering
it.  Ratios are against that peer; times are medians in milliseconds.

``--accuracy SEEDS`` adds the detector's accuracy on SEEDS scenes per
domain and variant: how many scenes it counts every class right in, how
many colours it names right, and how far its centres lie from the true
ones (each true body paired with the nearest detection of its class).
"""
from __future__ import annotations

import argparse
import json
import math
import random
import statistics
import time
from collections import Counter

from owl2pddl.perceive.base import Observation, count_by_class
from owl2pddl.perceive.classical import ClassicalDetector
from owl2pddl.sim import scene as scenes
from owl2pddl.sim.layout import LayoutFailed
from owl2pddl.sim.render import render, scene_camera
from owl2pddl.sim.spec import SceneSpec
from owl2pddl.sim.truth import kb_domain
from owl2pddl.sim.world import build_world

COUNTS = {"blocksworld": (4, 8, 12, 16), "object-arrangement": (4, 8, 12, 16),
          "hanoi": (4, 6, 8)}


def ms(start: float) -> float:
    return (time.perf_counter() - start) * 1000


def peer(repeat: int, camera) -> dict:
    """pybullet alone: an empty table, built and rendered."""
    build, draw = [], []
    for _ in range(repeat):
        start = time.perf_counter()
        world = build_world(SceneSpec("none", "plain", 0, ()))
        build.append(ms(start))
        start = time.perf_counter()
        render(world, camera)
        draw.append(ms(start))
        world.close()
    return {"build_ms": statistics.median(build), "render_ms": statistics.median(draw)}


def stages(domain: str, count: int, repeat: int, camera) -> dict:
    builder = scenes.BUILDERS[domain]
    detector = ClassicalDetector(t.name for t in kb_domain(domain).types)
    times = {k: [] for k in ("build_ms", "settle_ms", "render_ms", "detect_ms", "generate_ms")}
    for seed in range(repeat):
        rng = random.Random(seed)
        while True:
            try:
                draft = builder.draft(rng, "plain", count)
                break
            except LayoutFailed:
                continue
        start = time.perf_counter()
        world = build_world(draft.spec)
        times["build_ms"].append(ms(start))
        start = time.perf_counter()
        world.settle()
        times["settle_ms"].append(ms(start))
        start = time.perf_counter()
        frame = render(world, camera)
        times["render_ms"].append(ms(start))
        world.close()
        start = time.perf_counter()
        detector.detect(Observation(frame.rgb, frame.depth, None, camera))
        times["detect_ms"].append(ms(start))
        start = time.perf_counter()
        scenes.generate(domain, "plain", seed, count)
        times["generate_ms"].append(ms(start))
    return {k: round(statistics.median(v), 1) for k, v in times.items()}


def accuracy(domain: str, variant: str, seeds: int) -> dict:
    detector = ClassicalDetector(t.name for t in kb_domain(domain).types)
    counted = named = pairs = 0
    errors = []
    for seed in range(seeds):
        s = scenes.generate(domain, variant, seed)
        found = detector.detect(Observation(s.frame.rgb, s.frame.depth, None, s.camera))
        bodies = [b for b in s.spec.bodies() if b.shape != "region"]
        counted += count_by_class(found) == dict(sorted(Counter(b.cls for b in bodies).items()))
        near = sorted((math.dist(d.position, b.position), i, j) for i, d in enumerate(found)
                      for j, b in enumerate(bodies) if d.cls == b.cls)
        used_d, used_b = set(), set()
        for dist, i, j in near:
            if i not in used_d and j not in used_b:
                used_d.add(i)
                used_b.add(j)
                errors.append(dist * 100)
                named += found[i].label == bodies[j].colour
                pairs += 1
    errors.sort()
    return {"domain": domain, "variant": variant, "scenes": seeds, "counts_right": counted,
            "labels_right": named, "pairs": pairs,
            "error_mean_cm": round(statistics.fmean(errors), 2),
            "error_p95_cm": round(errors[int(0.95 * (len(errors) - 1))], 2),
            "error_max_cm": round(errors[-1], 2)}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="layouts per point (default 5)")
    parser.add_argument("--accuracy", type=int, metavar="SEEDS", default=0,
                        help="also measure the detector's accuracy on SEEDS scenes per "
                             "domain and variant")
    parser.add_argument("--json", metavar="FILE", help="also write the figures as JSON")
    args = parser.parse_args()
    camera = scene_camera()
    for domain in COUNTS:
        kb_domain(domain)  # compile the KB's domains first: not part of any stage
    peer(2, camera)  # warm up: the first pybullet client and render pay for loading
    base = peer(max(args.repeat, 5), camera)
    print(f"peer (empty table): build {base['build_ms']:.1f} ms, render {base['render_ms']:.1f} ms")
    print(f"{'domain':20s} {'n':>3s} {'build':>8s} {'settle':>8s} {'render':>8s} {'x peer':>7s} "
          f"{'detect':>8s} {'x peer':>7s} {'generate':>9s}")
    rows = []
    for domain, counts in COUNTS.items():
        for n in counts:
            row = stages(domain, n, args.repeat, camera)
            row.update(domain=domain, objects=n,
                       render_x_peer=round(row["render_ms"] / base["render_ms"], 2),
                       detect_x_peer=round(row["detect_ms"] / base["render_ms"], 2))
            rows.append(row)
            print(f"{domain:20s} {n:3d} {row['build_ms']:8.1f} {row['settle_ms']:8.1f} "
                  f"{row['render_ms']:8.1f} {row['render_x_peer']:7.2f} {row['detect_ms']:8.1f} "
                  f"{row['detect_x_peer']:7.2f} {row['generate_ms']:9.1f}")
    found = []
    if args.accuracy:
        print(f"{'domain':20s} {'variant':7s} {'counts':>7s} {'colours':>9s} "
              f"{'mean cm':>8s} {'p95 cm':>7s} {'max cm':>7s}")
        for domain in COUNTS:
            for variant in scenes.VARIANTS:
                a = accuracy(domain, variant, args.accuracy)
                found.append(a)
                print(f"{domain:20s} {variant:7s} {a['counts_right']:3d}/{a['scenes']:<3d} "
                      f"{a['labels_right']:4d}/{a['pairs']:<4d} {a['error_mean_cm']:8.2f} "
                      f"{a['error_p95_cm']:7.2f} {a['error_max_cm']:7.2f}")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump({"peer": base, "rows": rows, "accuracy": found}, fh, indent=1)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
