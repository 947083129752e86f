"""owl2pddl's command line: argument parsing, output and exit codes only.

Exit codes (also in the README):

    0  success
    1  a check failed: roundtrip found a difference, lint found problems,
       or the consistency gate refused to compile
    2  bad input: unreadable or invalid PDDL or KB, unknown id, bad usage
    3  internal error: a bug in owl2pddl (please report it with the traceback)
    4  the pipeline spent its retry budget: every artefact is written and it
       asks for the user's help (``problem``/``run``)

Nothing heavy is imported at start-up: each command imports what it needs,
so ``owl2pddl --help`` answers at once.
"""
from __future__ import annotations

import argparse
import logging
import sys
from pathlib import Path
from typing import Optional, Sequence

from .commands._common import add_endpoint_options as _endpoint_options
from .inputs import DEFAULT_MAX_BYTES

EXIT_OK, EXIT_CHECK_FAILED, EXIT_BAD_INPUT, EXIT_INTERNAL, EXIT_NEEDS_HELP = 0, 1, 2, 3, 4



def _options(args: argparse.Namespace):
    from .driver import Options

    return Options(max_input_bytes=args.max_input_bytes, check=not getattr(args, "no_check", False))


def _annotations(path: Optional[str]) -> tuple[Optional[dict], Optional[dict]]:
    """(glosses, grounding) from ``--glosses FILE.json``: a bare
    ``{kind: {name: text}}`` table of glosses, or a meta.json that holds
    them under "glosses" and the predicates' geometric grounding under
    "grounding" (what the offline backend reads)."""
    if path is None:
        return None, None
    import json

    from .driver import read_text
    from .errors import Owl2PddlError

    try:
        doc = json.loads(read_text(path))
    except ValueError as exc:
        raise Owl2PddlError(f"not valid JSON: {exc}", path) from None
    if not isinstance(doc, dict):
        raise Owl2PddlError("expected a JSON object: {kind: {name: text}}, or a meta.json with "
                            "'glosses' (and 'grounding')", path)
    if "glosses" not in doc and "grounding" not in doc:
        return doc, None
    grounding = doc.get("grounding")
    if grounding is not None and not (isinstance(grounding, dict)
                                      and all(isinstance(v, str) for v in grounding.values())):
        raise Owl2PddlError("'grounding' must map predicate names to relation names "
                            "(e.g. {\"on\": \"resting-on\"})", path)
    return doc.get("glosses"), grounding


def _cmd_import(args: argparse.Namespace) -> int:
    from .driver import import_pddl

    glosses, grounding = _annotations(args.glosses)
    report = import_pddl(_open_kb(args, args.kb), args.domain_file, args.problem_files,
                         kb_id=args.as_id, description=args.description, replace=args.replace,
                         glosses=glosses, grounding=grounding, options=_options(args))
    problems = f" with {len(report.problems)} problem(s)" if report.problems else ""
    print(f"imported {report.kb_id}{problems} into {args.kb} ({report.triples} triples)")
    return EXIT_OK


def _cmd_compile(args: argparse.Namespace) -> int:
    from .driver import compile_kb, compile_loaded, load_kb

    kb = _open_kb(args, args.kb or _bundled())
    if args.instruction is None:
        compiled = compile_kb(kb, args.domain, args.problem, _options(args))
    else:
        loaded = load_kb(kb, _options(args))  # read once: for selection, then compiling
        selection, refusal = _select(args, loaded)
        if refusal:
            print(refusal, file=sys.stderr)
            return EXIT_CHECK_FAILED
        kb_id = selection.best.kb_id
        print(f"owl2pddl: selected {kb_id} ({selection.best.score:.3f})", file=sys.stderr)
        compiled = compile_loaded(loaded, kb_id, args.problem, _options(args))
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


def _bundled() -> str:
    from .kb.bundle import bundled_kb_path

    return str(bundled_kb_path())


def _select(args: argparse.Namespace, loaded):
    """The selection for ``args.instruction`` over the KB ``loaded``
    (``driver.LoadedKB``), and the message saying why nothing fits
    (``None`` when a domain does)."""
    from .driver import select_loaded

    label = args.kb or "the bundled KB"
    selection = select_loaded(loaded, args.instruction, top=args.top, threshold=args.threshold)
    if selection.fits:
        return selection, None
    if not selection.candidates:
        return selection, f"owl2pddl: {label} holds no domains"
    best = selection.candidates[0]
    return selection, (f"owl2pddl: no domain in {label} fits the instruction: the closest, "
                       f"{best.kb_id}, scores {best.score:.3f}, below the threshold "
                       f"{selection.threshold:.3f} (lower it with --threshold to accept it)")


def _cmd_select(args: argparse.Namespace) -> int:
    from .driver import load_kb

    loaded = load_kb(_open_kb(args, args.kb or _bundled()), _options(args))
    selection, refusal = _select(args, loaded)
    if args.json:
        import json

        print(json.dumps(selection.to_dict(), indent=1))
    else:
        for rank, candidate in enumerate(selection.candidates, 1):
            print(f"{rank}. {candidate.kb_id} {candidate.score:.3f}")
    if refusal:
        print(refusal, file=sys.stderr)
        return EXIT_CHECK_FAILED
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


def _cmd_lint(args: argparse.Namespace) -> int:
    from .errors import Owl2PddlError
    from .check.report import Finding, Report, format_report
    from .lint import LintOptions, lint_kb

    options = LintOptions(reason=not args.no_reason, cache=not args.no_cache)
    reports, unreadable = [], False
    for kb in args.kbs:
        try:
            reports.append(lint_kb(kb, args.domain, options, max_bytes=args.max_input_bytes,
                                   update=args.kb_update, timeout=args.kb_timeout))
        except Owl2PddlError as exc:
            unreadable = True
            where = exc.where if exc.where and exc.where != kb else ""  # file:line, or nothing more
            reports.append(Report((Finding(file=kb, check="load", code="unreadable",
                                           message=exc.message, focus=where),), (kb,)))
    report = sum(reports[1:], reports[0])
    sys.stdout.write(format_report(report, args.format))
    if unreadable:
        return EXIT_BAD_INPUT
    return EXIT_OK if report.ok else EXIT_CHECK_FAILED


def _selection_options(p: argparse.ArgumentParser, *, top: bool) -> None:
    """--threshold (and --top): the options of domain selection."""
    p.add_argument("--threshold", type=float, metavar="X",
                   help="the least score a domain needs to fit (default 0.19); below it "
                        "nothing is selected and the exit code is 1")
    if top:
        p.add_argument("--top", type=_at_least_one, default=3, metavar="K",
                       help="how many domains to list, best first (default 3)")
    else:
        p.set_defaults(top=1)


def _open_kb(args: argparse.Namespace, location: str):
    """The KB at ``location`` as the options say to reach it."""
    from .kb.backend import open_kb

    return open_kb(location, update=args.kb_update, timeout=args.kb_timeout,
                   max_bytes=args.max_input_bytes)


def _at_least_one(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, not {value}")
    return value


def build_parser() -> argparse.ArgumentParser:
    from . import __version__

    parser = argparse.ArgumentParser(
        prog="owl2pddl",
        description="Keep PDDL planning domains in an OWL knowledge graph and compile them "
                    "losslessly to PDDL and Unified Planning.",
        epilog="exit codes: 0 ok, 1 check failed, 2 bad input, 3 internal error, "
               "4 retry budget spent (the pipeline asks for help)")
    parser.add_argument("--version", action="version", version=f"owl2pddl {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help="log each stage and its time")
    parser.add_argument("--max-input-bytes", type=int, default=DEFAULT_MAX_BYTES, metavar="N",
                        help="refuse input files larger than N bytes (default: 128 MiB)")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = sub.add_parser("import", help="store a PDDL domain (and problems) in a KB file")
    p.add_argument("domain_file", metavar="DOMAIN.pddl")
    p.add_argument("problem_files", metavar="PROBLEM.pddl", nargs="*")
    p.add_argument("--kb", required=True, metavar="KB",
                   help="the KB file (created if missing; Turtle, RDF/XML or N-Triples), "
                        "or a SPARQL query endpoint URL")
    _endpoint_options(p)
    p.add_argument("--as", dest="as_id", metavar="ID", help="KB id of the domain (default: its PDDL name)")
    p.add_argument("--description", metavar="TEXT", help="a plain-words description of the domain")
    p.add_argument("--replace", action="store_true", help="overwrite a domain already stored under ID")
    p.add_argument("--glosses", metavar="FILE.json",
                   help="plain-word glosses to store as rdfs:comment: {kind: {name: text}} for "
                        "kinds types, predicates, functions, constants, actions; or a meta.json "
                        "holding them under 'glosses' and the predicates' geometric grounding "
                        "(what the offline backend reads) under 'grounding'")
    p.set_defaults(run=_cmd_import)

    p = sub.add_parser("compile", help="write PDDL for a domain (and a problem) stored in a KB")
    p.add_argument("--kb", metavar="KB",
                   help="a KB file, or a SPARQL query endpoint URL (default: the bundled robot domains)")
    _endpoint_options(p)
    which = p.add_mutually_exclusive_group(required=True)
    which.add_argument("--domain", metavar="ID", help="KB id of the domain")
    which.add_argument("--instruction", metavar="TEXT",
                       help="compile the domain that best fits this instruction (see select)")
    _selection_options(p, top=False)
    p.add_argument("--problem", metavar="NAME", help="PDDL name of a problem of that domain")
    p.add_argument("-o", "--output", metavar="DIR",
                   help="write DIR/domain.pddl (and DIR/problem.pddl); default: print to stdout")
    p.add_argument("--no-check", action="store_true",
                   help="skip the consistency gate (SHACL shapes and HermiT) before compiling")
    p.set_defaults(run=_cmd_compile)

    p = sub.add_parser("select", help="rank the KB's domains for a plain-words instruction")
    p.add_argument("instruction", metavar="INSTRUCTION", help="what the robot should do, in words")
    p.add_argument("--kb", metavar="KB",
                   help="a KB file, or a SPARQL query endpoint URL (default: the bundled robot domains)")
    _endpoint_options(p)
    _selection_options(p, top=True)
    p.add_argument("--json", action="store_true", help="print the ranking as JSON")
    p.set_defaults(run=_cmd_select)

    p = sub.add_parser("lint", help="check KBs: SHACL shapes, OWL DL reasoning, trial compile")
    p.add_argument("kbs", metavar="KB", nargs="+", help="KB files or SPARQL query endpoint URLs")
    _endpoint_options(p)
    p.add_argument("--domain", metavar="ID", action="append",
                   help="check only this domain (and its problems); repeatable")
    p.add_argument("--format", choices=("text", "json", "github"), default="text",
                   help="text for people, json for tools, github for workflow annotations")
    p.add_argument("--no-reason", action="store_true", help="skip HermiT (no Java needed)")
    p.add_argument("--no-cache", action="store_true",
                   help="check everything afresh: neither read nor write the verdicts cached under "
                        "$OWL2PDDL_CACHE_DIR")
    p.set_defaults(run=_cmd_lint)

    p = sub.add_parser("roundtrip", help="import into a temporary KB, compile back, compare")
    p.add_argument("domain_file", metavar="DOMAIN.pddl")
    p.add_argument("problem_files", metavar="PROBLEM.pddl", nargs="*")
    p.set_defaults(run=_cmd_roundtrip)

    from .commands import register_all

    register_all(sub)
    return parser


def main(argv: Optional[Sequence[str]] = None) -> int:
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.DEBUG if args.verbose else logging.WARNING,
                        format="owl2pddl: %(message)s", stream=sys.stderr)
    from .errors import CheckFailed, Owl2PddlError

    try:
        return args.run(args)
    except CheckFailed as exc:
        from .check.report import format_text

        sys.stderr.write(format_text(exc.report))
        print(str(exc), file=sys.stderr)
        return EXIT_CHECK_FAILED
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
