"""``owl2pddl run``: the whole tree, image + instruction -> domain -> prompt
-> problem -> checks -> plan -> execution in the simulation."""
from __future__ import annotations

from ._common import add_detector_options, add_kb_options, add_tree_options, add_vlm_options


def register(sub) -> None:
    p = sub.add_parser("run", help="the whole pipeline: scene (or image) and instruction to an "
                                   "executed plan, with the offline backend by default")
    source = p.add_mutually_exclusive_group(required=True)
    source.add_argument("--scene", metavar="DIR",
                        help="a scene folder (see owl2pddl scene): image, depth, camera, "
                             "instruction; the plan is executed in its simulation")
    source.add_argument("--image", metavar="IMG", help="a camera image; plans but executes nothing")
    p.add_argument("--instruction", metavar="TEXT",
                   help="what the robot should do (default: the scene's instruction.txt)")
    add_kb_options(p)
    add_vlm_options(p)
    add_detector_options(p, default="classical")
    p.add_argument("--planner", metavar="NAME",
                   help="a UP planner by name (default: what the KB or the domain's features suggest)")
    p.add_argument("--plan-timeout", type=float, default=60.0, metavar="S",
                   help="seconds the planner may take per attempt (default 60)")
    p.add_argument("--no-execute", action="store_true", help="stop once a plan is found")
    p.add_argument("--gif", metavar="FILE.gif", help="save the execution as an animated GIF")
    add_tree_options(p)
    p.set_defaults(run=run)


def run(args) -> int:
    from .. import tree
    from ..errors import Owl2PddlError
    from ..pipeline import inputs_from_image, inputs_from_scene
    from ._common import finish
    from .problem import _state

    executor = None
    if args.scene:
        inputs = inputs_from_scene(args.scene, args.instruction)
        if not args.no_execute:
            from ..sim.executor import SceneExecutor

            executor = SceneExecutor(args.scene, gif=args.gif)
    else:
        if not args.instruction:
            raise Owl2PddlError("--image needs --instruction", "run")
        inputs = inputs_from_image(args.image, args.instruction)
    state = _state(args, inputs, executor)
    if args.print_tree:
        print(tree.describe(tree.build(state, tree.STAGES_RUN)))
    try:
        outcome = tree.run(state, tree.STAGES_RUN)
    finally:
        if executor is not None:
            executor.close()
    if outcome.ok:
        from ..plan import format_ipc

        state.out.write("problem.pddl", state.check.text)
        state.out.write("plan.txt", format_ipc(state.plan.steps, state.plan.cost, state.plan.unit_cost))
        print(format_ipc(state.plan.steps, state.plan.cost, state.plan.unit_cost), end="")
    return finish(args, outcome, tree.STAGES_RUN)
