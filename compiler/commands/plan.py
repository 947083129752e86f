"""``owl2pddl plan DOMAIN.pddl PROBLEM.pddl [-o DIR] [--planner NAME] [--timeout S]``

Plans with a UP planner, prints the validated plan to stdout in the IPC
format and, with ``-o``, writes ``DIR/plan.txt`` and ``DIR/plan.json``.
Exit 0: a plan was found and validated; 1: no plan (the reasons on stderr,
one a line; ``plan.json`` still says why); 2: bad input (unreadable or
invalid PDDL, an unknown planner).
"""
from __future__ import annotations

import argparse
import sys


def register(subparsers) -> None:
    p = subparsers.add_parser("plan", help="plan a PDDL problem with a UP planner; print the plan")
    p.add_argument("domain_file", metavar="DOMAIN.pddl")
    p.add_argument("problem_file", metavar="PROBLEM.pddl")
    p.add_argument("-o", "--output", metavar="DIR", help="also write DIR/plan.txt and DIR/plan.json")
    p.add_argument("--planner", metavar="NAME",
                   help="a UP planner by name, e.g. fast-downward or enhsp (default: Fast "
                        "Downward for classical domains, ENHSP for numeric ones)")
    p.add_argument("--timeout", type=_positive, default=60.0, metavar="S",
                   help="seconds the planner may take (default 60)")
    p.set_defaults(run=run)


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, not {text!r}") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be more than 0, not {text}")
    return value


def run(args: argparse.Namespace) -> int:
    import json
    from pathlib import Path

    from ..driver import Options, read_pddl
    from ..fsutil import atomic_write_text
    from ..plan import format_ipc, plan_json, solve
    from ..planners import check_planner, choose_planner

    options = Options(max_input_bytes=args.max_input_bytes)
    domain, (problem,) = read_pddl(args.domain_file, [args.problem_file], options)
    planner = check_planner(args.planner) if args.planner else choose_planner(domain)
    print(f"owl2pddl: planning with {planner} (timeout {args.timeout:g} s)...", file=sys.stderr)
    result = solve(domain, problem, planner=planner, timeout=args.timeout)
    text = format_ipc(result.steps, result.cost, result.unit_cost) if result.ok else None
    if args.output is not None:
        out = Path(args.output)
        if text is not None:
            atomic_write_text(out / "plan.txt", text)
        atomic_write_text(out / "plan.json",
                          json.dumps(plan_json(result), indent=2, sort_keys=True) + "\n")
    if text is None:
        for reason in result.reasons:
            print(f"owl2pddl: {reason}", file=sys.stderr)
        return 1
    sys.stdout.write(text)
    print(f"owl2pddl: {len(result.steps)} step(s), validated ({result.seconds:.1f} s)",
          file=sys.stderr)
    return 0
