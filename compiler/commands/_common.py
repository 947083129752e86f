"""Options and steps shared by the pipeline commands (prompt, problem, run)."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

EXIT_OK, EXIT_CHECK_FAILED, EXIT_BAD_INPUT, EXIT_NEEDS_HELP = 0, 1, 2, 4


def add_kb_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--kb", metavar="KB",
                   help="a KB file, or a SPARQL query endpoint URL (default: the bundled robot domains)")
    p.add_argument("--domain", metavar="ID",
                   help="KB id of the domain (default: the one that best fits the instruction)")
    p.add_argument("--threshold", type=float, metavar="X",
                   help="the least selection score a domain needs when --domain is not given")
    p.add_argument("--no-check", action="store_true",
                   help="skip the consistency gate (SHACL shapes and HermiT) on the domain")
    add_endpoint_options(p)


def add_endpoint_options(p: argparse.ArgumentParser) -> None:
    """--kb-update and --kb-timeout: how to reach a KB behind a SPARQL endpoint."""
    p.add_argument("--kb-update", metavar="URL",
                   help="the SPARQL update endpoint of the KB (default: derived from the query URL, "
                        ".../query -> .../update, .../repositories/R -> .../repositories/R/statements)")
    p.add_argument("--kb-timeout", type=_seconds, metavar="SECONDS",
                   help="how long to wait for the SPARQL endpoint: to connect, and for each answer "
                        "(default 10; a KB file ignores it)")


def _seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, not {text!r}") from None
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a positive number of seconds, not {text}")
    return value


def add_vlm_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--vlm", metavar="NAME", default="offline",
                   help="the VLM backend: offline (default; no model service), openai, gemini, "
                        "replay, or any installed under the entry-point group owl2pddl.vlm")
    p.add_argument("--vlm-option", metavar="KEY=VALUE", action="append", default=[],
                   help="an option for the backend, e.g. model=gpt-4o, base_url=http://..., "
                        "path=replies.json (repeatable; keys come from the environment too)")
    p.add_argument("--record", metavar="FILE.jsonl",
                   help="record every prompt and reply, for --vlm replay --vlm-option path=FILE")


def add_detector_options(p: argparse.ArgumentParser, default: str) -> None:
    p.add_argument("--detector", metavar="NAME", choices=("none", "classical"), default=default,
                   help="compare the problem's objects with what a detector sees: none or "
                        f"classical (colour and shape segmentation; default: {default})")
    p.add_argument("--detections", metavar="FILE.json",
                   help="what a detector outside owl2pddl saw: a JSON list of "
                        '{"class", "label", "position", "size", "score"} (overrides --detector)')


def detector(args):
    if getattr(args, "detections", None):
        from ..perceive.listed import ListedDetector

        return ListedDetector.from_file(args.detections)
    if getattr(args, "detector", "none") == "classical":
        from ..perceive.classical import ClassicalDetector

        return ClassicalDetector()
    return None


def add_tree_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("-o", "--output", metavar="DIR", default="owl2pddl-out",
                   help="where every artefact goes (default: ./owl2pddl-out)")
    p.add_argument("--budget", type=_positive, default=3, metavar="N",
                   help="attempts at the problem file, the first included (default 3)")
    p.add_argument("--interactive", action="store_true",
                   help="when the budget is spent, let me edit the problem file and go on")
    p.add_argument("--print-tree", action="store_true", help="print the behavior tree first")
    p.add_argument("--template-dir", metavar="DIR",
                   help="prompt templates to use before the bundled ones (override one file)")
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")


def _positive(text: str) -> int:
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, not {value}")
    return value


def kb_location(args) -> str:
    from ..kb.bundle import bundled_kb_path

    return args.kb or str(bundled_kb_path())


def vlm_options(pairs) -> dict[str, str]:
    """``--vlm-option KEY=VALUE`` pairs as a dict (a later key wins)."""
    from ..errors import Owl2PddlError

    options = {}
    for item in pairs:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise Owl2PddlError(f"--vlm-option wants KEY=VALUE, not {item!r}", "--vlm-option")
        options[key.strip()] = value
    return options


def vlm_backend(args):
    """The backend named by --vlm, with its --vlm-option pairs, recorded
    when --record is given."""
    from ..vlm.base import load_backend

    backend = load_backend(args.vlm, **vlm_options(args.vlm_option))
    if getattr(args, "record", None):
        from ..vlm.recording import RecordingBackend

        backend = RecordingBackend(backend, args.record)
    return backend


def progress(args):
    if getattr(args, "quiet", False):
        return lambda message: None
    return lambda message: print(f"owl2pddl: {message}", file=sys.stderr, flush=True)


def finish(args, outcome, stages) -> int:
    """Print where things are; with --interactive, let the user fix the
    problem file when the budget is spent."""
    from ..pipeline import retry_with_problem

    state, say = outcome.state, progress(args)
    out = Path(args.output)
    if not outcome.ok and args.interactive:
        while True:
            target = out / "problem.pddl"
            if not target.exists():
                state.out.write("problem.pddl", state.check.text if state.check and state.check.text
                                else (state.reply or ""))
            for reason in state.reasons:
                print(f"owl2pddl: {reason}", file=sys.stderr)
            answer = input(f"owl2pddl: the retry budget is spent. Edit {target} and press Enter "
                           f"to check it again, or type q to stop: ")
            if answer.strip().lower() in ("q", "quit"):
                break
            if retry_with_problem(state, target.read_text(encoding="utf-8"), stages):
                from ..pipeline import summary

                outcome = type(outcome)("done", state)
                state.out.write_json("run.json", summary(state, "done-by-user"))
                break
    if outcome.ok:
        say(f"done in {state.attempt} attempt(s); artefacts in {out}")
        return EXIT_OK
    for reason in state.reasons:
        print(f"owl2pddl: {reason}", file=sys.stderr)
    latest = next((out / state.out.attempt(n) / "problem.pddl" for n in range(state.attempt, 0, -1)
                   if (out / state.out.attempt(n) / "problem.pddl").is_file()), None)
    fix = f"fix {latest} by hand" if latest else f"write {out}/problem.pddl by hand"
    print(f"owl2pddl: the retry budget ({state.config.budget}) is spent: every prompt, reply, "
          f"problem file and reason is in {out}; please help: {fix} (or rerun with "
          f"--interactive)", file=sys.stderr)
    return EXIT_NEEDS_HELP
