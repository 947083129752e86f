"""owl2pddl's command line: argument parsing, output and exit codes only.

Exit codes (also in the README):

    0  success
    1  a check failed (roundtrip found a difference)
    2  bad input: unreadable or invalid PDDL or KB, unknown id, bad usage
    3  internal error: a bug in owl2pddl (please report it with the traceback)

Nothing heavy is imported at start-up: each command imports what it needs,
so ``owl2pddl --help`` answers at once.
"""
from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path
from typing import Optional, Sequence

from .inputs import DEFAULT_MAX_BYTES

EXIT_OK, EXIT_CHECK_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL = 0, 1, 2, 3


def _options(args: argparse.Namespace):
    from .driver import Options

    return Options(max_input_bytes=args.max_input_bytes)


def _cmd_import(args: argparse.Namespace) -> int:
    from .driver import import_pddl

    report = import_pddl(args.kb, args.domain_file, args.problem_files, kb_id=args.as_id,
                         description=args.description, replace=args.replace,
                         options=_options(args))
    problems = f" with {len(report.problems)} problem(s)" if report.problems else ""
    print(f"imported {report.kb_id}{problems} into {args.kb} ({report.triples} triples)")
    return EXIT_OK


def _cmd_compile(args: argparse.Namespace) -> int:
    from .driver import compile_kb

    compiled = compile_kb(args.kb, args.domain, args.problem, _options(args))
    if args.output is None:
        sys.stdout.write(compiled.domain_text)
        if compiled.problem_text is not None:
            sys.stdout.write("\n" + compiled.problem_text)
        return EXIT_OK
    out = Path(args.output)
    out.mkdir(parents=True, exist_ok=True)
    written = [_write(out / "domain.pddl", compiled.domain_text)]
    if compiled.problem_text is not None:
        written.append(_write(out / "problem.pddl", compiled.problem_text))
    print("wrote " + ", ".join(written))
    return EXIT_OK


def _write(path: Path, text: str) -> str:
    from .fsutil import atomic_write_text

    atomic_write_text(path, text)
    return str(path)


def _cmd_roundtrip(args: argparse.Namespace) -> int:
    from .driver import roundtrip

    files = [args.domain_file, *args.problem_files]
    report = roundtrip(args.domain_file, args.problem_files, _options(args))
    if report.ok:
        print(f"roundtrip ok: nothing lost ({', '.join(files)})")
        return EXIT_OK
    print(f"roundtrip lost information: {report.difference}")
    return EXIT_CHECK_FAILED


def build_parser() -> argparse.ArgumentParser:
    from . import __version__

    parser = argparse.ArgumentParser(
        prog="owl2pddl",
        description="Keep PDDL planning domains in an OWL knowledge graph and compile them "
                    "losslessly to PDDL and Unified Planning.",
        epilog="exit codes: 0 ok, 1 check failed, 2 bad input, 3 internal error")
    parser.add_argument("--version", action="version", version=f"owl2pddl {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help="log each stage and its time")
    parser.add_argument("--max-input-bytes", type=int, default=DEFAULT_MAX_BYTES, metavar="N",
                        help="refuse input files larger than N bytes (default: 128 MiB)")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = sub.add_parser("import", help="store a PDDL domain (and problems) in a KB file")
    p.add_argument("domain_file", metavar="DOMAIN.pddl")
    p.add_argument("problem_files", metavar="PROBLEM.pddl", nargs="*")
    p.add_argument("--kb", required=True, metavar="KB.ttl",
                   help="the KB file (created if missing; Turtle, RDF/XML or N-Triples)")
    p.add_argument("--as", dest="as_id", metavar="ID", help="KB id of the domain (default: its PDDL name)")
    p.add_argument("--description", metavar="TEXT", help="a plain-words description of the domain")
    p.add_argument("--replace", action="store_true", help="overwrite a domain already stored under ID")
    p.set_defaults(run=_cmd_import)

    p = sub.add_parser("compile", help="write PDDL for a domain (and a problem) stored in a KB")
    p.add_argument("--kb", required=True, metavar="KB.ttl")
    p.add_argument("--domain", required=True, metavar="ID", help="KB id of the domain")
    p.add_argument("--problem", metavar="NAME", help="PDDL name of a problem of that domain")
    p.add_argument("-o", "--output", metavar="DIR",
                   help="write DIR/domain.pddl (and DIR/problem.pddl); default: print to stdout")
    p.set_defaults(run=_cmd_compile)

    p = sub.add_parser("roundtrip", help="import into a temporary KB, compile back, compare")
    p.add_argument("domain_file", metavar="DOMAIN.pddl")
    p.add_argument("problem_files", metavar="PROBLEM.pddl", nargs="*")
    p.set_defaults(run=_cmd_roundtrip)
    return parser


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.DEBUG if args.verbose else logging.WARNING,
                        format="owl2pddl: %(message)s", stream=sys.stderr)
    from .errors import Owl2PddlError

    try:
        return args.run(args)
    except Owl2PddlError as exc:
        print(str(exc), file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("owl2pddl: interrupted", file=sys.stderr)
        return 130
    except Exception:  # a bug: say so, with the traceback to report
        import traceback
        traceback.print_exc()
        print("owl2pddl: internal error (a bug in owl2pddl); please report the traceback above",
              file=sys.stderr)
        return EXIT_INTERNAL


if __name__ == "__main__":
    sys.exit(main())
