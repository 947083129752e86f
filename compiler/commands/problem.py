"""``owl2pddl problem``: image + instruction -> a checked PDDL problem file
(steps 1-3 of the tree, with recovery; no planning)."""
from __future__ import annotations

from ._common import add_detector_options, add_kb_options, add_tree_options, add_vlm_options


def register(sub) -> None:
    p = sub.add_parser("problem", help="write a checked PDDL problem file from an image and an "
                                       "instruction (with re-prompting)")
    p.add_argument("--image", required=True, metavar="IMG", help="the camera image (PNG or JPEG)")
    p.add_argument("--instruction", required=True, metavar="TEXT", help="what the robot should do")
    add_kb_options(p)
    add_vlm_options(p)
    add_detector_options(p, default="none")
    p.add_argument("--plan", action="store_true",
                   help="also plan, and re-prompt when no plan is found")
    add_tree_options(p)
    p.set_defaults(run=run)


def run(args) -> int:
    from .. import tree
    from ..pipeline import inputs_from_image
    from ._common import finish

    inputs = inputs_from_image(args.image, args.instruction)
    stages = tree.STAGES_PLAN if args.plan else tree.STAGES_PROBLEM
    state = _state(args, inputs)
    if args.print_tree:
        print(tree.describe(tree.build(state, stages)))
    outcome = tree.run(state, stages)
    if outcome.ok:
        state.out.write("problem.pddl", state.check.text)
        print(state.check.text, end="")
    return finish(args, outcome, stages)


def _state(args, inputs, executor=None):
    from pathlib import Path

    from ..pipeline import Artefacts, Config, RunState
    from ._common import kb_location, progress, vlm_backend

    from ._common import detector

    config = Config(kb_location(args), vlm_backend(args), domain_id=args.domain, detector=detector(args),
                    kb_update=args.kb_update, kb_timeout=args.kb_timeout,
                    planner=getattr(args, "planner", None),
                    plan_timeout=getattr(args, "plan_timeout", 60.0), budget=args.budget,
                    template_dir=args.template_dir, check_gate=not args.no_check,
                    threshold=args.threshold, executor=executor, progress=progress(args))
    return RunState(config, inputs, Artefacts(Path(args.output)))
