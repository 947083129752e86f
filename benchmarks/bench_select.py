"""Benchmark of step 1, domain selection: what a user waits for.

    python benchmarks/bench_select.py [--repeat N] [--accuracy] [--json FILE]

Measured in this process: importing sentence-transformers (torch with it),
loading the model, building a ``Selector`` over the bundled KB with a cold
embedding cache (every description encoded and stored) and with a warm one
(read back), the first query and the median of ``N`` warm queries.  Then
the same as a user meets it: a fresh ``python`` process selecting once,
with a cold cache and with a warm one.  ``--accuracy`` adds top-1/top-3 of
pure embeddings and of the hybrid score on the labelled instructions, per
half of the fixed split and overall, over the bundled KB and over the
bundled KB plus the IPC corpus, with every miss.

Times are in milliseconds; the model runs on the CPU.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests"))

from owl2pddl.kb.bundle import bundled_kb_path  # noqa: E402
from owl2pddl.kb.store import load_kb  # noqa: E402
from owl2pddl.select import LEXICAL_WEIGHT, Selector  # noqa: E402

QUERY = "Put the apples and the bananas into the bowl."
OTHER = ["Set the table for two people.", "Sort these blocks by colour into the matching bins.",
         "Deliver this parcel to the office at the end of the corridor.",
         "Wash the dirty shirts and fold them once they're dry."]


def ms(start: float) -> float:
    return round((time.perf_counter() - start) * 1000, 1)


def in_process(repeat: int) -> dict:
    out = {}
    start = time.perf_counter()
    import sentence_transformers  # noqa: F401
    out["import_sentence_transformers_ms"] = ms(start)

    from owl2pddl.select_embed import load_encoder
    encoder = load_encoder()
    start = time.perf_counter()
    encoder._load()
    out["model_load_ms"] = ms(start)

    graph = load_kb(bundled_kb_path())
    with tempfile.TemporaryDirectory() as cache:
        start = time.perf_counter()
        selector = Selector(graph, cache_dir=cache)
        out["selector_cold_cache_ms"] = ms(start)  # 15 descriptions encoded and stored
        start = time.perf_counter()
        selector.select(QUERY)
        out["first_query_ms"] = ms(start)
        times = []
        for i in range(repeat):
            start = time.perf_counter()
            selector.select(OTHER[i % len(OTHER)] + f" ({i})")
            times.append(ms(start))
        out["warm_query_median_ms"] = statistics.median(times)
        start = time.perf_counter()
        Selector(graph, cache_dir=cache)
        out["selector_warm_cache_ms"] = ms(start)  # 15 descriptions read back
    return out


def end_to_end() -> dict:
    """A fresh process selecting once, as ``owl2pddl select`` will."""
    code = ("import time; t = time.perf_counter()\n"
            "from owl2pddl.kb.store import load_kb\n"
            "from owl2pddl.kb.bundle import bundled_kb_path\n"
            "from owl2pddl.select import select\n"
            "s = select(load_kb(bundled_kb_path()), %r)\n"
            "print(s.best.kb_id, round((time.perf_counter() - t) * 1000, 1))" % QUERY)
    out = {}
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, OWL2PDDL_CACHE_DIR=cache)
        for label in ("process_cold_cache_ms", "process_warm_cache_ms"):
            run = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                                 text=True, check=True)
            out[label] = float(run.stdout.split()[-1])
    return out


def accuracy() -> dict:
    from test_select import CORPUS_DESCRIPTIONS, INSTRUCTIONS, SPLIT
    from conftest import corpus_pairs
    from owl2pddl.driver import read_pddl
    from owl2pddl.kb.store import import_into

    bundled = load_kb(bundled_kb_path())
    both = bundled
    for name, domain_file, _ in corpus_pairs():
        if name in CORPUS_DESCRIPTIONS:
            both = import_into(both, name, read_pddl(str(domain_file))[0],
                               description=CORPUS_DESCRIPTIONS[name])
    report = {}
    with tempfile.TemporaryDirectory() as cache:
        for kb_name, graph in (("bundled", bundled), ("bundled+corpus", both)):
            for method, weight in (("pure", 0.0), ("hybrid", LEXICAL_WEIGHT)):
                selector = Selector(graph, cache_dir=cache, lexical_weight=weight)
                ranked = [[c.kb_id for c in selector.select(i["instruction"]).candidates]
                          for i in INSTRUCTIONS]
                gold = [i["domain"] for i in INSTRUCTIONS]
                row = {"domains": len(selector.kb_ids)}
                for part in ("tune", "held", "all"):
                    idx = [k for k, where in enumerate(SPLIT) if part in ("all", where)]
                    row[part] = {"top1": round(sum(ranked[k][0] == gold[k] for k in idx) / len(idx), 3),
                                 "top3": round(sum(gold[k] in ranked[k] for k in idx) / len(idx), 3),
                                 "n": len(idx)}
                row["misses"] = [f"[{SPLIT[k]}] {INSTRUCTIONS[k]['instruction']!r}: {gold[k]} -> {ranked[k]}"
                                 for k in range(len(gold)) if ranked[k][0] != gold[k]]
                report[f"{kb_name} {method}"] = row
    return report


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=20, help="warm queries to time (default 20)")
    parser.add_argument("--accuracy", action="store_true", help="also measure retrieval quality")
    parser.add_argument("--json", metavar="FILE", help="write the results as JSON")
    args = parser.parse_args()

    results = {"python": sys.version.split()[0], "cpus": os.cpu_count()}
    results.update(in_process(args.repeat))
    results.update(end_to_end())
    for key, value in results.items():
        print(f"{key:32} {value}")
    if args.accuracy:
        results["accuracy"] = accuracy()
        for name, row in results["accuracy"].items():
            parts = "  ".join(f"{p} {row[p]['top1']:.3f}/{row[p]['top3']:.3f} (n={row[p]['n']})"
                              for p in ("tune", "held", "all"))
            print(f"\n{name} ({row['domains']} domains), top-1/top-3: {parts}")
            for miss in row["misses"]:
                print(f"    miss {miss}")
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=1) + "\n", encoding="utf-8")
    return 0


if __name__ == "__main__":
    sys.exit(main())
