"""``owl2pddl eval``: score a suite the way the paper does, and stricter.

    owl2pddl eval SUITE (--predictions DIR | --vlm NAME) -o OUT [--jobs N]
                  [--planner NAME] [--timeout S] [--no-plan]

Writes per-item artefacts under ``OUT/items/<id>/`` and the table (rows
domain x variant) as ``OUT/table.{md,csv,json,png}``; prints the Markdown
table.  Rerunning the same command reuses finished items.  Exit 0 when every
item has a result, 1 when some could not be asked (the model was not
reached; rerun to retry them), 2 on bad input.  A refusal (no domain fits,
the model refuses, no reply parses) is a result: it scores 0.  Metrics: docs/metrics.md.
"""
from __future__ import annotations

import argparse
import sys


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "eval", help="score generated problems against a suite's ground truth (paper Table 2)",
        description="Score problem files against a suite's ground truth: F1 over objects, "
                    "initial and goal facts, F_syn and F_plan as in the paper, and the "
                    "stricter F_plan_gt, equivalence and name-aligned F1 (docs/metrics.md).")
    p.add_argument("suite", metavar="SUITE",
                   help="a folder of scene folders (scene.json, instruction.txt, problem.pddl), "
                        "or one with a suite.json listing them")
    source = p.add_mutually_exclusive_group(required=True)
    source.add_argument("--predictions", metavar="DIR",
                        help="score problem files made by any system: DIR/<item-id>.pddl or "
                             "DIR/<item-id>/problem.pddl (with an optional domain.pddl beside it)")
    source.add_argument("--vlm", metavar="NAME",
                        help="run the pipeline on each item with this VLM backend (e.g. offline)")
    p.add_argument("--vlm-option", metavar="KEY=VALUE", action="append", default=[],
                   help="an option for the VLM backend; repeatable")
    p.add_argument("--select", action="store_true",
                   help="with --vlm: let the pipeline select each item's domain from its "
                        "instruction (default: give it the suite's domain, as the paper's "
                        "Table 2 does)")
    p.add_argument("-o", "--output", required=True, metavar="OUT",
                   help="folder for per-item results and the tables (a rerun resumes in it)")
    p.add_argument("--jobs", type=_at_least_one, default=1, metavar="N",
                   help="items scored at once (default 1)")
    p.add_argument("--planner", metavar="NAME", help="the planner for F_plan (default: plan's own)")
    p.add_argument("--timeout", type=float, default=60.0, metavar="S",
                   help="seconds per planner call (default 60)")
    p.add_argument("--no-plan", action="store_true",
                   help="skip planning: F_plan and F_plan_gt are left empty")
    p.set_defaults(run=run)


def _at_least_one(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, not {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, not {value}")
    return value


def run(args: argparse.Namespace) -> int:
    from ..eval.report import table, to_markdown, write_reports
    from ..eval.runner import PipelineSource, PredictionsDir, RunOptions, run_suite
    from ..eval.score import ScoreOptions
    from ..eval.suite import read_suite

    suite = read_suite(args.suite)
    if args.predictions is not None:
        source = PredictionsDir(args.predictions, max_bytes=args.max_input_bytes)
    else:
        from ._common import vlm_options

        source = PipelineSource(args.vlm, vlm_options=vlm_options(args.vlm_option),
                                select=args.select)
    options = RunOptions(jobs=args.jobs, score=ScoreOptions(
        plan=not args.no_plan, planner=args.planner, timeout=args.timeout))
    with _progress(len(suite.items)) as progress:
        summary = run_suite(suite, source, args.output, options, progress=progress)
    result = table(summary.results)
    written = write_reports(result, args.output)
    sys.stdout.write(to_markdown(result))
    print(f"owl2pddl eval: {summary.scored} item(s) scored, {summary.reused} reused, "
          f"{len(summary.failed)} left for a rerun; wrote "
          + ", ".join(str(p) for p in written), file=sys.stderr)
    if summary.failed:
        item, why = summary.failed[0]
        print(f"owl2pddl eval: {len(summary.failed)} item(s) could not be asked (first: {item}: "
              f"{why}); they are not in the tables: rerun the same command to retry them",
              file=sys.stderr)
        return 1
    return 0


class _progress:
    """A tqdm bar on stderr when it is a terminal, else one line per item."""

    def __init__(self, total: int):
        self.total, self.bar = total, None

    def __enter__(self):
        if sys.stderr.isatty():
            try:
                from tqdm import tqdm
            except ImportError:
                tqdm = None
            if tqdm is not None:
                self.bar = tqdm(total=self.total, unit="item", file=sys.stderr, desc="eval")
        return self.update

    def update(self, done: int, total: int, item: str) -> None:
        if self.bar is not None:
            self.bar.update(done - self.bar.n)
        elif item:
            print(f"owl2pddl eval: [{done}/{total}] {item}", file=sys.stderr)

    def __exit__(self, *exc) -> None:
        if self.bar is not None:
            self.bar.close()
