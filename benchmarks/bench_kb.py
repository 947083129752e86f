"""Benchmark of the two KB backends: ``compile`` from a KB file and from a
real Oxigraph SPARQL endpoint, for KBs of 1, 15 and 30 domains.

    python benchmarks/bench_kb.py [--repeat N]

The KBs: the bundled ``blocksworld`` alone; the bundled KB (15 robot
domains); the bundled KB plus the 15 IPC corpus domains (30).  Each is
saved as a Turtle file and loaded into a fresh ``oxigraph serve`` on
127.0.0.1 (the binary of the ``oxigraph`` package, started as the tests
start it: ``tests/oxigraph_server.py``).  Each run compiles
``blocksworld`` and its problem ``blocksworld-p01`` from both (``driver.compile_kb``
without the gate, so the numbers are the KB read, extraction and
writing): the first compile and the median of ``N`` more, in
milliseconds; ``x1`` is the growth over the 1-domain KB of the same
backend, ``endpoint/file`` the ratio of the medians in the same run.
Both must give the same bytes.

``select`` (model load, first query, warm query) is measured by
``benchmarks/bench_select.py``.
"""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests"))

from conftest import corpus_pairs  # noqa: E402
from oxigraph_server import _start, _stop, oxigraph_binary, post  # noqa: E402

from owl2pddl.driver import Options, compile_kb, read_pddl  # noqa: E402
from owl2pddl.kb.bundle import bundled_kb_path  # noqa: E402
from owl2pddl.kb.sparql import insert_data  # noqa: E402
from owl2pddl.kb.store import import_into, load_kb, remove_domain, save_kb  # noqa: E402

DOMAIN, PROBLEM = "blocksworld", "blocksworld-p01"
QUICK = Options(check=False)


def kbs():
    """(number of domains, graph) for the three KBs."""
    bundled = load_kb(bundled_kb_path())
    alone = bundled
    for kb_id in sorted({str(i) for i in bundled.objects(None, _kb_id())} - {DOMAIN}):
        alone = remove_domain(alone, kb_id)
    both = bundled
    for name, domain_file, problems in corpus_pairs():
        if name == "scale":
            continue
        domain, parsed = read_pddl(str(domain_file), [str(p) for p in problems])
        both = import_into(both, name, domain, parsed)
    return [(1, alone), (15, bundled), (_count(both), both)]


def _kb_id():
    from owl2pddl import vocab as V

    return V.kbId


def _count(graph) -> int:
    return len({str(i) for i in graph.objects(None, _kb_id())})


def timed_ms(fn) -> tuple[float, object]:
    start = time.perf_counter()
    value = fn()
    return (time.perf_counter() - start) * 1000, value


def measure(location: str, repeat: int):
    first, compiled = timed_ms(lambda: compile_kb(location, DOMAIN, PROBLEM, QUICK))
    runs = [timed_ms(lambda: compile_kb(location, DOMAIN, PROBLEM, QUICK))[0] for _ in range(repeat)]
    return first, statistics.median(runs), compiled


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    binary = oxigraph_binary()
    if binary is None:
        print("bench_kb: the oxigraph binary is not installed (pip install 'oxigraph>=0.5,<0.6')")
        return 2
    rows, base = [], {}
    with tempfile.TemporaryDirectory() as tmp:
        for n, graph in kbs():
            path = Path(tmp) / f"kb{n}.ttl"
            save_kb(graph, path)
            process, url = _start(binary, Path(tmp) / f"store{n}", Path(tmp) / f"server{n}.log")
            try:
                post(f"{url}/update", insert_data(graph), "application/sparql-update; charset=utf-8")
                file_first, file_median, from_file = measure(str(path), args.repeat)
                end_first, end_median, from_endpoint = measure(f"{url}/query", args.repeat)
            finally:
                _stop(process)
            if from_file != from_endpoint:
                raise RuntimeError(f"the {n}-domain KB compiles to other bytes from the endpoint")
            base.setdefault("file", file_median)
            base.setdefault("endpoint", end_median)
            rows.append((n, len(graph), path.stat().st_size, file_first, file_median, end_first, end_median))
    print(f"compile {DOMAIN} {PROBLEM} (no gate), ms; median of {args.repeat} after the first\n")
    print("| domains | triples | file bytes | file first | file median | file x1 "
          "| endpoint first | endpoint median | endpoint x1 | endpoint/file |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for n, triples, size, f_first, f_med, e_first, e_med in rows:
        print(f"| {n} | {triples} | {size} | {f_first:.0f} | {f_med:.0f} | {f_med / base['file']:.2f} "
              f"| {e_first:.0f} | {e_med:.0f} | {e_med / base['endpoint']:.2f} | {e_med / f_med:.2f} |")
    print(f"\n({os.cpu_count()} cpus, load average {os.getloadavg()[0]:.1f}; both compiles give the same "
          "bytes; Oxigraph on 127.0.0.1)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
