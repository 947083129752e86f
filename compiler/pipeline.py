"""Steps 1-4 of PlanOwl as stage functions over one run state.

    instruction --select--> domain id --compile--> domain IR + text   generate_domain
    observation --detector--> detections, counts per class            perceive
    domain + glosses + instruction + reasons --Jinja--> prompt        generate_prompt
    prompt + image --VLM--> reply                                     generate_problem
    reply --extract, parse, check, compare counts--> problem | reasons check_problem
    domain + problem --planner + validator--> plan | reasons          compute_plan
    plan --executor--> final state, goal check | reasons              execute
    reasons --> the next attempt's prompt                             recover

Each stage reads and writes a :class:`RunState` (the behavior tree's
blackboard, :mod:`owl2pddl.tree`) and returns whether it succeeded; a
refusal leaves structured reasons in ``state.reasons``.  Every artefact
(prompts, replies, problem files, reasons, plans) is written under the run's
output folder as soon as it exists, atomically, so a run that stops (or is
stopped) leaves everything behind.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Optional, Protocol

from .errors import Owl2PddlError
from .reasons import Reason
from .timing import timing


class NoDomainFits(Owl2PddlError):
    """Step 1 found no domain in the KB close enough to the instruction:
    the system's answer for this input, not a fault of the run."""


class Executor(Protocol):
    """Runs a plan (in a simulation or on a robot).  The outcome has ``ok``,
    ``reasons`` (stage "execute") and, optionally, ``observation``: a new
    camera frame to perceive again from after a failure."""

    def execute(self, domain, problem, steps) -> Any: ...


@dataclass(frozen=True)
class Inputs:
    """What the robot perceives and hears: the instruction, the camera image
    (encoded bytes) and, where there is one, the frame as arrays for
    detectors (:class:`owl2pddl.perceive.Observation`)."""

    instruction: str
    image: Optional[bytes] = None
    image_mime: str = "image/png"
    observation: Any = None
    scene_dir: Optional[Path] = None


@dataclass(frozen=True)
class Config:
    kb: str  # a KB file, or a SPARQL query endpoint URL
    vlm: Any  # a VlmBackend
    domain_id: Optional[str] = None  # None: select it from the instruction
    detector: Any = None  # a Detector, or None: no object check
    planner: Optional[str] = None
    plan_timeout: float = 60.0
    budget: int = 3  # attempts at the problem file, the first included
    template_dir: Optional[str] = None
    check_gate: bool = True  # the consistency gate before compiling the domain
    threshold: Optional[float] = None
    executor: Optional[Executor] = None
    kb_update: Optional[str] = None  # the endpoint's update URL (default: derived)
    kb_timeout: Optional[float] = None  # seconds to wait for the endpoint
    graph: Any = field(default=None, compare=False)  # the KB already read, to skip reading it
    progress: Callable[[str], None] = field(default=lambda message: None, compare=False)


class Artefacts:
    """The run's output folder: ``domain.pddl``, ``attempt-NN/`` with
    ``prompt.txt``, ``reply.txt``, ``problem.pddl``, ``reasons.json``,
    ``plan.txt``, ``plan.json``, ``execution.json``; and ``run.json``."""

    def __init__(self, root: Path):
        self.root = Path(root)

    def write(self, relative: str, text: str) -> Path:
        from .fsutil import atomic_write_text

        path = self.root / relative
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_text(path, text)
        return path

    def write_json(self, relative: str, doc: Any) -> Path:
        return self.write(relative, json.dumps(doc, indent=1, sort_keys=True) + "\n")

    @staticmethod
    def attempt(n: int) -> str:
        return f"attempt-{n:02d}"


@dataclass
class RunState:
    """The blackboard: what the stages have made so far."""

    config: Config
    inputs: Inputs
    out: Artefacts
    kb_id: Optional[str] = None
    selection_score: Optional[float] = None
    graph: Any = None
    domain: Any = None  # ir.Domain
    domain_text: Optional[str] = None
    detector: Any = None  # the config's detector, told the domain's classes
    detections: Optional[tuple] = None
    detected: dict = field(default_factory=dict)
    attempt: int = 1
    prompt: Optional[str] = None
    answered_prompt: Optional[str] = None  # the prompt ``reply`` answers
    reply: Optional[str] = None
    check: Any = None  # problem_check.ProblemCheck
    plan: Any = None  # plan.PlanResult
    execution: Any = None
    reasons: tuple[Reason, ...] = ()  # why the current attempt failed
    previous_reasons: tuple[Reason, ...] = ()  # stated in the next prompt
    previous_problem: Optional[str] = None
    history: list = field(default_factory=list)
    #: Seconds spent in each tree node, summed over attempts (for benchmarks
    #: and -v; never written to the artefacts, which stay deterministic).
    stage_seconds: dict = field(default_factory=dict)

    @property
    def attempt_dir(self) -> str:
        return Artefacts.attempt(self.attempt)

    def fail(self, *reasons: Reason) -> bool:
        self.reasons = tuple(reasons)
        self.out.write_json(f"{self.attempt_dir}/reasons.json", [r.to_dict() for r in reasons])
        return False


# ---------------------------------------------------------------------------
# Stages


def generate_domain(state: RunState) -> bool:
    """Step 1: select the domain (unless given) and compile it from the KB."""
    from .kb.backend import open_kb
    from .kb.extract import extract_domain
    from .pddl.writer import write_domain

    cfg = state.config
    if cfg.graph is None:
        cfg.progress(f"reading the knowledge base {cfg.kb}...")
    graph = cfg.graph if cfg.graph is not None else open_kb(
        cfg.kb, update=cfg.kb_update, timeout=cfg.kb_timeout).read_all()
    kb_id = cfg.domain_id
    if kb_id is None:
        from .select import DEFAULT_THRESHOLD, select

        cfg.progress("selecting the domain for the instruction...")
        with timing("select domain"):
            selection = select(graph, state.inputs.instruction, top=3,
                               threshold=DEFAULT_THRESHOLD if cfg.threshold is None else cfg.threshold)
        if not selection.fits:
            best = selection.candidates[0] if selection.candidates else None
            raise NoDomainFits("no domain in the KB fits the instruction" + (
                f" (the closest, {best.kb_id}, scores {best.score:.3f}, below "
                f"{selection.threshold:.3f}; name one with --domain)" if best else ""), cfg.kb)
        kb_id, state.selection_score = selection.best.kb_id, selection.best.score
    if cfg.check_gate:
        from .driver import check_kb

        cfg.progress(f"checking {kb_id} (SHACL, HermiT)...")
        check_kb(graph, cfg.kb, kb_id)
    with timing("extract domain"):
        state.domain = extract_domain(graph, kb_id)
    state.kb_id, state.graph = kb_id, graph
    state.domain_text = write_domain(state.domain)
    state.out.write("domain.pddl", state.domain_text)
    return True


def perceive(state: RunState) -> bool:
    """Step 3.2's first half: what the detector sees, counted per class.
    With no detector or no frame there is nothing to compare against."""
    detector, observation = state.config.detector, state.inputs.observation
    if detector is not None and hasattr(detector, "for_domain"):
        detector = detector.for_domain(state.domain)
    state.detector = detector
    if detector is None or observation is None:
        state.detections, state.detected = None, {}
        return True
    from .perceive.base import count_by_class

    with timing("detect"):
        state.detections = tuple(detector.detect(observation))
    state.detected = count_by_class(state.detections)
    state.out.write_json("detections.json", [
        {"class": d.cls, "label": d.label, "position": d.position, "size": d.size,
         "score": d.score} for d in state.detections])
    return True


def generate_prompt(state: RunState) -> bool:
    """Step 2: the prompt, with the recovery section from the second attempt."""
    from .prompt import inputs_for, render

    inputs = inputs_for(state.graph, state.kb_id, state.domain, state.domain_text,
                        state.inputs.instruction, detected=state.detected,
                        reasons=state.previous_reasons, previous_problem=state.previous_problem,
                        attempt=state.attempt, budget=state.config.budget)
    state.prompt = render(inputs, template_dir=state.config.template_dir)
    state.out.write(f"{state.attempt_dir}/prompt.txt", state.prompt)
    return True


def generate_problem(state: RunState) -> bool:
    """Step 3.1: ask the VLM.  Guarded by the Changed-Prompt decorator, so an
    unchanged prompt is not asked again."""
    from .vlm.base import VlmError, VlmRequest

    cfg = state.config
    cfg.progress(f"asking {cfg.vlm.name} for the problem file (attempt {state.attempt})...")
    request = VlmRequest(state.prompt, state.inputs.image, state.inputs.image_mime, context={
        "domain": state.domain, "kb_id": state.kb_id, "instruction": state.inputs.instruction,
        "observation": state.inputs.observation, "scene_dir": state.inputs.scene_dir,
        "detector": state.detector, "graph": state.graph, "attempt": state.attempt})
    try:
        with timing("vlm"):
            state.reply = cfg.vlm.complete(request)
    except VlmError as exc:  # no answer this time: a failed attempt, not a crash
        state.reply, state.answered_prompt, state.check = None, None, None
        details = {"backend": cfg.vlm.name}
        if exc.transient:
            details["transient"] = True
        return state.fail(Reason("extract", "no-answer",
                                 f"{cfg.vlm.name} gave no answer: {exc.message}",
                                 exc.where or "", details))
    state.answered_prompt = state.prompt
    state.out.write(f"{state.attempt_dir}/reply.txt", state.reply)
    return True


def check_problem(state: RunState) -> bool:
    """Step 3.2's second half: the reply as a problem of the domain, with the
    detector's counts."""
    from .problem_check import check_reply

    with timing("check problem"):
        state.check = check_reply(state.reply, state.domain, detected=state.detected or None)
    if state.check.text is not None:
        state.out.write(f"{state.attempt_dir}/problem.pddl", state.check.text)
    if not state.check.ok:
        return state.fail(*state.check.reasons)
    return True


def compute_plan(state: RunState) -> bool:
    """Step 4: plan, and accept the plan only once UP's validator has."""
    from .plan import format_ipc, plan_json, solve
    from .planners import planner_hints

    cfg = state.config
    cfg.progress(f"planning with {cfg.planner or 'the default planner'}...")
    with timing("plan"):
        state.plan = solve(state.domain, state.check.problem, planner=cfg.planner,
                           timeout=cfg.plan_timeout, kb_hint=planner_hints(state.graph, state.kb_id))
    state.out.write_json(f"{state.attempt_dir}/plan.json", plan_json(state.plan))
    if not state.plan.ok:
        return state.fail(*state.plan.reasons)
    state.out.write(f"{state.attempt_dir}/plan.txt", format_ipc(state.plan.steps, state.plan.cost,
                                                                  state.plan.unit_cost))
    return True


def execute(state: RunState) -> bool:
    """Step 5: run the plan; a mismatch between what an action promised and
    what happened is a reason to perceive and plan again."""
    cfg = state.config
    if cfg.executor is None:
        return True
    cfg.progress(f"executing {len(state.plan.steps)} action(s)...")
    with timing("execute"):
        state.execution = cfg.executor.execute(state.domain, state.check.problem, state.plan.steps)
    to_dict = getattr(state.execution, "to_dict", None)
    if to_dict is not None:
        state.out.write_json(f"{state.attempt_dir}/execution.json", to_dict())
    if not state.execution.ok:
        return state.fail(*state.execution.reasons)
    return True


def recover(state: RunState) -> bool:
    """Record the failed attempt and carry its reasons into the next prompt.
    After an execution failure the scene has changed: perceive it again.
    Once the budget is spent there is no next attempt: the reasons stay."""
    state.history.append(_attempt_record(state))
    if state.attempt >= state.config.budget:
        return False
    state.previous_reasons = state.reasons
    state.previous_problem = state.check.text if state.check is not None else None
    new_frame = getattr(state.execution, "observation", None) if state.execution else None
    if new_frame is not None:
        image = getattr(state.execution, "image", None)
        state.inputs = Inputs(state.inputs.instruction, image or state.inputs.image,
                              state.inputs.image_mime, new_frame, state.inputs.scene_dir)
        perceive(state)
    state.attempt += 1
    state.reasons, state.check, state.plan, state.execution = (), None, None, None
    return True


def _attempt_record(state: RunState) -> dict:
    return {"attempt": state.attempt, "reasons": [r.to_dict() for r in state.reasons]}


def summary(state: RunState, status: str) -> dict:
    """``run.json``: what happened, for people and tools."""
    doc = {"status": status, "kb_id": state.kb_id, "instruction": state.inputs.instruction,
           "vlm": getattr(state.config.vlm, "name", None), "budget": state.config.budget,
           "attempts": state.attempt, "history": state.history}
    if state.selection_score is not None:
        doc["selection_score"] = round(state.selection_score, 6)
    if state.plan is not None and state.plan.ok:
        doc["plan_length"] = len(state.plan.steps)
        doc["planner"] = state.plan.planner
    if state.execution is not None:
        doc["executed"] = bool(state.execution.ok)
    return doc


# ---------------------------------------------------------------------------
# Inputs from files


def inputs_from_image(image: str | Path, instruction: str) -> Inputs:
    """A camera image file (PNG or JPEG) and the instruction."""
    path = Path(image)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise Owl2PddlError(f"cannot read the image: {exc.strerror}", str(path)) from None
    mime, rgb = _decode_image(data, str(path))
    from .perceive.base import Observation

    return Inputs(instruction, data, mime, Observation(rgb))


def inputs_from_scene(scene_dir: str | Path, instruction: Optional[str] = None) -> Inputs:
    """A scene folder (format in :mod:`owl2pddl.sim`): its image, depth and
    camera, and its instruction unless one is given.  The segmentation mask
    and scene.json are not read: a real camera has neither."""
    from .perceive.base import CameraModel, Observation

    root = Path(scene_dir)
    if not (root / "rgb.png").is_file():
        raise Owl2PddlError("not a scene folder: it has no rgb.png", str(root))
    if instruction is None:
        try:
            instruction = (root / "instruction.txt").read_text(encoding="utf-8").strip()
        except OSError:
            raise Owl2PddlError("the scene has no instruction.txt; give --instruction",
                                str(root)) from None
    data = (root / "rgb.png").read_bytes()
    mime, rgb = _decode_image(data, str(root / "rgb.png"))
    depth = camera = None
    if (root / "depth.npy").is_file():
        import numpy

        depth = numpy.load(root / "depth.npy", allow_pickle=False)
    if (root / "camera.json").is_file():
        camera = CameraModel.from_dict(json.loads((root / "camera.json").read_text("utf-8")))
    return Inputs(instruction, data, mime, Observation(rgb, depth, None, camera), root)


def _decode_image(data: bytes, where: str):
    import io

    import numpy
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(io.BytesIO(data)) as image:
            mime = Image.MIME.get(image.format or "", "image/png")
            rgb = numpy.asarray(image.convert("RGB"))
    except (UnidentifiedImageError, OSError) as exc:
        raise Owl2PddlError(f"not an image PIL can read: {exc}", where) from None
    return mime, rgb


def retry_with_problem(state: RunState, text: str, stages) -> bool:
    """The user's own problem file, checked, planned (and executed) like a
    reply: what ``--interactive`` does once the budget is spent."""
    state.reply, state.answered_prompt = text, state.prompt
    steps = [check_problem]
    if "plan" in stages:
        steps.append(compute_plan)
    if "execute" in stages:
        steps.append(execute)
    ok = all(step(state) for step in steps)
    state.history.append({"attempt": state.attempt, "by": "user",
                          "reasons": [r.to_dict() for r in state.reasons] if not ok else []})
    return ok
