"""Benchmark of the compiler core, reported against Unified Planning's
PDDLReader measured in the same run.

For every corpus pair (and the growing transport instances in scale/):
parse, populate, extract and write time, triples per domain and problem,
peak traced memory of the whole cycle, and the ratio of UP's parse time to
ours on the same files (higher is better for us; the aim is >= 10).

    python benchmarks/bench_compiler.py [--repeat N] [--json FILE]

Times are the best of N runs (default 3), in milliseconds.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
import time
import tracemalloc
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests"))

from conftest import corpus_dir, corpus_pairs  # noqa: E402

from owl2pddl.kb.extract import extract_domain, extract_problem  # noqa: E402
from owl2pddl.kb.populate import populate_domain, populate_problem  # noqa: E402
from owl2pddl.pddl.parser import parse_domain, parse_problem  # noqa: E402
from owl2pddl.pddl.writer import write_domain, write_problem  # noqa: E402


def best_ms(fn, repeat: int) -> tuple[float, object]:
    best, value = float("inf"), None
    for _ in range(repeat):
        start = time.perf_counter()
        value = fn()
        best = min(best, time.perf_counter() - start)
    return best * 1000, value


def populate(d, p, kb_id: str):
    g = populate_domain(d, kb_id)
    if p is not None:
        g += populate_problem(p, kb_id)
    return g


def cycle(dtext: str, ptext: str | None, kb_id: str):
    d = parse_domain(dtext)
    p = parse_problem(ptext, domain=d) if ptext is not None else None
    g = populate(d, p, kb_id)
    d2 = extract_domain(g, kb_id)
    p2 = extract_problem(g, kb_id, p.name) if p is not None else None
    return write_domain(d2), (write_problem(p2) if p2 is not None else None)


def up_parse_ms(domain_file: Path, problem_file: Path | None, repeat: int) -> float | None:
    from unified_planning.io import PDDLReader

    def run():
        reader = PDDLReader()
        if problem_file is None:
            return reader.parse_problem(str(domain_file))
        return reader.parse_problem(str(domain_file), str(problem_file))

    try:
        ms, _ = best_ms(run, repeat)
    except Exception:  # UP rejects this file: no ratio
        return None
    return ms


def measure(label: str, domain_file: Path, problem_file: Path | None, repeat: int) -> dict:
    dtext = domain_file.read_text()
    ptext = problem_file.read_text() if problem_file else None
    kb_id = "bench"
    parse_ms, d = best_ms(lambda: parse_domain(dtext), repeat)
    pparse_ms, p = best_ms(lambda: parse_problem(ptext, domain=d), repeat) if ptext else (0.0, None)
    pop_ms, g = best_ms(lambda: populate(d, p, kb_id), repeat)
    dtriples = len(populate_domain(d, kb_id))
    ptriples = len(g) - dtriples if p else 0
    ext_ms, (d2, p2) = best_ms(lambda: (extract_domain(g, kb_id),
                                        extract_problem(g, kb_id, p.name) if p else None), repeat)
    write_ms, _ = best_ms(lambda: (write_domain(d2), write_problem(p2) if p2 else None), repeat)
    tracemalloc.start()
    cycle(dtext, ptext, kb_id)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    up_ms = up_parse_ms(domain_file, problem_file, repeat)
    ours = parse_ms + pparse_ms
    return {
        "pair": label, "init_facts": len(p.init) if p else 0,
        "parse_ms": round(ours, 2), "populate_ms": round(pop_ms, 2),
        "extract_ms": round(ext_ms, 2), "write_ms": round(write_ms, 2),
        "domain_triples": dtriples, "problem_triples": ptriples,
        "peak_mib": round(peak / 2**20, 1),
        "up_parse_ms": None if up_ms is None else round(up_ms, 1),
        "up_over_ours": None if up_ms is None else round(up_ms / ours, 1),
    }


def rows(repeat: int) -> list[dict]:
    out = []
    for name, domain_file, problems in corpus_pairs():
        for pf in problems:
            label = name if len(problems) == 1 else f"{name}/{pf.stem}"
            out.append(measure(label, domain_file, pf, repeat))
    return out


COLUMNS = ("pair", "init_facts", "parse_ms", "populate_ms", "extract_ms", "write_ms",
           "domain_triples", "problem_triples", "peak_mib", "up_parse_ms", "up_over_ours")


def table(results: list[dict]) -> str:
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    for r in results:
        lines.append("| " + " | ".join("-" if r[c] is None else str(r[c]) for c in COLUMNS) + " |")
    ratios = [r["up_over_ours"] for r in results if r["up_over_ours"]]
    if ratios:
        total_up = sum(r["up_parse_ms"] for r in results if r["up_over_ours"])
        total_us = sum(r["parse_ms"] for r in results if r["up_over_ours"])
        lines.append("")
        lines.append(f"UP PDDLReader / owl2pddl parse time over the {len(ratios)} pairs UP reads: "
                     f"total {total_up / total_us:.1f}x, per pair min {min(ratios)}x, "
                     f"max {max(ratios)}x")
    return "\n".join(lines)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--json", metavar="FILE")
    args = ap.parse_args()
    if not corpus_pairs():
        print(f"no corpus at {corpus_dir()} (set OWL2PDDL_CORPUS)", file=sys.stderr)
        return 2
    results = rows(args.repeat)
    print(f"owl2pddl compiler benchmark ({os.cpu_count()} cpus, best of {args.repeat})\n")
    print(table(results))
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
