"""Benchmark of ``owl2pddl lint``: KB files of 1, 5 and all 15 corpus
domains, each linted as a user meets it (``lint.lint_kb``, the stages
timed apart):

    cold     an empty verdict cache
    warm     the same file again (the whole report is read back: the file
             is read and hashed, not parsed)
    edited   one domain of the file changed (a PDDL name of one action): the
             file is parsed and cut into modules again, and only the edited
             domain is validated, reasoned over and compiled

then, for the largest KB, ``owl2pddl lint`` in a fresh process, cold and
warm (what the aim is about: Python's start and imports included), SHACL
time per domain (each module validated alone, uncached) and, with
``--shapes``, per shape on the whole KB (CPU seconds, best of two).

    python benchmarks/bench_lint.py [--sizes 1,5,15] [--shapes]

The aim from the issue: the 15-domain KB lints in under 10 s cold and
under 1 s warm.  Times are wall seconds on this machine; the ratios
(warm / cold, edited / cold) are measured in the same run.
"""
from __future__ import annotations

import argparse
import logging
import os
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests"))

from conftest import corpus_pairs  # noqa: E402

from rdflib import Literal  # noqa: E402

from owl2pddl import vocab as V  # noqa: E402
from owl2pddl.driver import read_pddl  # noqa: E402
from owl2pddl.kb.store import import_into, load_kb, new_kb, save_kb  # noqa: E402
from owl2pddl.lint import LintOptions, lint_kb  # noqa: E402

STAGES = {  # what lint.lint_kb logs -> a column
    "lint: read and hash the KB file": "read+hash", "load kb": "parse",
    "lint: cut into modules": "split", "validate (SHACL)": "SHACL",
    "reason (HermiT)": "HermiT", "trial compile": "compile",
}


class Stages(logging.Handler):
    """The stage times that ``owl2pddl.timing`` logs, by column."""

    def __init__(self):
        super().__init__(logging.DEBUG)
        self.seconds: dict[str, float] = {}

    def emit(self, record):
        args = record.args
        stage, seconds = args if isinstance(args, tuple) and len(args) == 2 else (None, 0)
        if stage in STAGES:
            column = STAGES[stage]
            self.seconds[column] = self.seconds.get(column, 0.0) + seconds


def build(n: int):
    graph = new_kb()
    pairs = [p for p in corpus_pairs() if p[0] != "scale"][:n]
    for name, domain_file, problems in pairs:
        domain, parsed = read_pddl(str(domain_file), [str(p) for p in problems])
        graph = import_into(graph, name, domain, parsed)
    return graph


def edit_one_domain(path: Path) -> str:
    """Rename one action of the first domain (a clean KB stays clean)."""
    graph = load_kb(path)
    action = min(graph.subjects(V.RDF.type, V.DomainAction))
    name = graph.value(action, V.pddlName)
    graph.set((action, V.pddlName, Literal(f"{name}-edited")))
    save_kb(graph, path)
    return str(action)


def lint_timed(path: Path, handler: Stages) -> tuple[float, dict, int]:
    handler.seconds = {}
    start = time.perf_counter()
    report = lint_kb(str(path), options=LintOptions())
    return time.perf_counter() - start, dict(handler.seconds), len(report.findings)


def cli_lint(path: Path, cache: Path) -> float:
    """Wall seconds of ``owl2pddl lint PATH`` in a new Python process."""
    import subprocess

    env = dict(os.environ, OWL2PDDL_CACHE_DIR=str(cache))
    start = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "owl2pddl.cli", "lint", str(path)], env=env,
                          capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if proc.returncode != 0:
        raise RuntimeError(f"lint failed: {proc.stdout}{proc.stderr}")
    return seconds


def per_domain_shacl(graph) -> list[tuple[str, int, float]]:
    """Each module of ``graph`` validated alone, uncached (what an edit of
    that domain costs in SHACL)."""
    from rdflib import Graph

    from owl2pddl.check.reason_modules import split_kb
    from owl2pddl.check.validate import validate
    from owl2pddl.kb.tbox import load_tbox

    split = split_kb(graph, load_tbox())
    rows = []
    for module in split.modules:
        data = Graph()
        data.addN((s, p, o, data) for s, p, o in module.triples + split.aside)
        start = time.perf_counter()
        validate(data)
        rows.append((module.label, len(module.triples), time.perf_counter() - start))
    return rows


def per_shape(graph) -> list[tuple[float, str]]:
    """CPU seconds of each named shape alone on ``graph`` (with the
    shapes it refers to), best of two."""
    import pyshacl
    from rdflib import BNode, Graph, URIRef
    from rdflib.namespace import RDF, SH

    from owl2pddl.check.validate import SHAPES_NS, _QueryOnce, shapes_graph
    from owl2pddl.recursion import deep_recursion

    shapes, data = shapes_graph(), _QueryOnce.view(graph)

    def closure(node, out):
        todo, seen = [node], set()
        while todo:
            n = todo.pop()
            if n not in seen:
                seen.add(n)
                for p, o in shapes.predicate_objects(n):
                    out.add((n, p, o))
                    if isinstance(o, BNode) or p in (SH["not"], SH.node):
                        todo.append(o)

    named = sorted({s for cls in (SH.NodeShape, SH.PropertyShape) for s in shapes.subjects(RDF.type, cls)
                    if isinstance(s, URIRef)})
    rows = []
    for shape in named:
        one = Graph()
        closure(URIRef("https://w3id.org/owl2pddl/shapes"), one)
        closure(shape, one)
        best = float("inf")
        for _ in range(2):
            start = time.process_time()
            with deep_recursion(100_000):
                pyshacl.validate(data, shacl_graph=one, advanced=True, inference="none",
                                 inplace=True, allow_warnings=True)
            best = min(best, time.process_time() - start)
        rows.append((best, str(shape)[len(SHAPES_NS):]))
    return sorted(rows, reverse=True)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="1,5,15")
    ap.add_argument("--shapes", action="store_true", help="also time each shape on the largest KB")
    args = ap.parse_args()
    handler = Stages()
    logger = logging.getLogger("owl2pddl")
    logger.addHandler(handler)
    logger.setLevel(logging.DEBUG)
    logger.propagate = False
    columns = list(dict.fromkeys(STAGES.values()))
    print(f"| domains | triples | run | total s | {' | '.join(c + ' s' for c in columns)} | vs cold |")
    print("|---|---|---|---|" + "---|" * len(columns) + "---|")
    largest = None
    with tempfile.TemporaryDirectory() as tmp:
        for n in (int(x) for x in args.sizes.split(",")):
            graph = build(n)
            largest = graph
            path = Path(tmp) / f"kb{n}.ttl"
            save_kb(graph, path)
            os.environ["OWL2PDDL_CACHE_DIR"] = str(Path(tmp) / f"cache{n}")
            cold = None
            for run in ("cold", "warm", "edited"):
                if run == "edited":
                    edit_one_domain(path)
                total, stages, findings = lint_timed(path, handler)
                cold = cold or total
                cells = " | ".join(f"{stages[c]:.2f}" if c in stages else "-" for c in columns)
                print(f"| {n} | {len(graph)} | {run} | {total:.3f} | {cells} | {total / cold:.3f} |",
                      flush=True)
                assert findings == 0, "a corpus KB lints clean"
        print("\nThe largest KB as a user runs it, `owl2pddl lint KB` in a fresh process:\n")
        print("| run | wall s |")
        print("|---|---|")
        cache = Path(tmp) / "cache-cli"
        for run in ("cold", "warm"):
            print(f"| {run} | {cli_lint(path, cache):.3f} |", flush=True)
    print("\nSHACL per domain, the", len(set(largest.objects(None, V.kbId))), "domain KB, uncached:\n")
    print("| domain | triples | SHACL s |")
    print("|---|---|---|")
    for label, triples, seconds in per_domain_shacl(largest):
        print(f"| {label} | {triples} | {seconds:.2f} |")
    if args.shapes:
        print("\nCPU seconds per shape on the largest KB (best of two):\n")
        rows = per_shape(largest)
        for seconds, name in rows:
            print(f"{seconds:7.3f}  {name}")
        print(f"{sum(s for s, _ in rows):7.3f}  (sum)")
    print(f"\n({os.cpu_count()} cpus, load average {os.getloadavg()[0]:.1f}; HermiT through owlready2, "
          "one JVM per reasoner call)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
