"""Benchmark of ``owl2pddl lint``: KBs of 1, 5 and all 15 corpus domains,
cold (empty reasoner cache) and warm (second run, same cache), with the
SHACL, HermiT and trial-compile times apart.

    python benchmarks/bench_lint.py [--sizes 1,5,15]

The aim from the issue: the 15-domain KB lints in under 10 s cold and
under 1 s warm (SHACL is not cached, so "warm" is bounded by it).
"""
from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests"))

from conftest import corpus_pairs  # noqa: E402

from owl2pddl.check.cache import Cache  # noqa: E402
from owl2pddl.check.reason import reason  # noqa: E402
from owl2pddl.check.validate import validate  # noqa: E402
from owl2pddl.driver import read_pddl  # noqa: E402
from owl2pddl.kb.extract import list_domains  # noqa: E402
from owl2pddl.kb.store import import_into, new_kb  # noqa: E402
from owl2pddl.lint import trial_compile  # noqa: E402


def build(n: int):
    graph = new_kb()
    pairs = [p for p in corpus_pairs() if p[0] != "scale"][:n]
    for name, domain_file, problems in pairs:
        domain, parsed = read_pddl(str(domain_file), [str(p) for p in problems])
        graph = import_into(graph, name, domain, parsed)
    return graph


def timed(fn):
    start = time.perf_counter()
    value = fn()
    return time.perf_counter() - start, value


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="1,5,15")
    args = ap.parse_args()
    print("| domains | triples | run | SHACL s | HermiT s | trial compile s | total s |")
    print("|---|---|---|---|---|---|---|")
    for n in (int(x) for x in args.sizes.split(",")):
        graph = build(n)
        ids = list_domains(graph)
        with tempfile.TemporaryDirectory() as cache_dir:
            cache = Cache(Path(cache_dir))
            for run in ("cold", "warm"):
                t_shacl, _ = timed(lambda: validate(graph, kb_file="bench", domains=ids))
                t_reason, _ = timed(lambda: reason(graph, kb_file="bench", cache=cache))
                t_compile, _ = timed(lambda: trial_compile(graph, "bench", ids))
                total = t_shacl + t_reason + t_compile
                print(f"| {n} | {len(graph)} | {run} | {t_shacl:.2f} | {t_reason:.2f} | "
                      f"{t_compile:.2f} | {total:.2f} |", flush=True)
    print(f"\n({os.cpu_count()} cpus; HermiT through owlready2, one JVM per reasoner call)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
