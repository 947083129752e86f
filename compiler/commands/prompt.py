"""``owl2pddl prompt``: print the VLM prompt for an instruction (step 2)."""
from __future__ import annotations

import sys

from ._common import EXIT_OK, add_kb_options


def register(sub) -> None:
    p = sub.add_parser("prompt", help="print the VLM prompt for an instruction (step 2)")
    p.add_argument("--instruction", required=True, metavar="TEXT", help="what the robot should do")
    add_kb_options(p)
    p.add_argument("--detected", metavar="CLASS=N", action="append", default=[],
                   help="a detector's count, stated in the prompt (repeatable)")
    p.add_argument("--template-dir", metavar="DIR",
                   help="prompt templates to use before the bundled ones (override one file)")
    p.add_argument("-o", "--output", metavar="FILE", help="write the prompt here, not to stdout")
    p.set_defaults(run=run)


def run(args) -> int:
    from ..errors import Owl2PddlError
    from ..pipeline import Artefacts, Config, Inputs, RunState, generate_domain, generate_prompt
    import tempfile

    detected = {}
    for item in args.detected:
        cls, sep, count = item.partition("=")
        if not sep or not count.strip().isdigit():
            raise Owl2PddlError(f"--detected wants CLASS=N, not {item!r}", "--detected")
        detected[cls.strip()] = int(count)
    from ._common import kb_location

    with tempfile.TemporaryDirectory(prefix="owl2pddl-prompt-") as tmp:
        state = RunState(Config(kb_location(args), vlm=None, kb_update=args.kb_update,
                                kb_timeout=args.kb_timeout, domain_id=args.domain,
                                template_dir=args.template_dir, check_gate=not args.no_check,
                                threshold=args.threshold),
                         Inputs(args.instruction), Artefacts(tmp))
        generate_domain(state)
        state.detected = detected
        generate_prompt(state)
    if args.output:
        from ..fsutil import atomic_write_text

        atomic_write_text(args.output, state.prompt)
        print(f"wrote {args.output} (domain {state.kb_id})", file=sys.stderr)
    else:
        sys.stdout.write(state.prompt)
    return EXIT_OK
