"""``offline``: a problem file with no model service at all (a baseline).

    observation --detector--> detections --geometry + o2p:groundedBy--> objects, init
    instruction --controlled-language parser over the domain's words--> goal
    objects + init + goal --canonical writer--> the reply (PDDL text)

It reads no prompt: everything comes from ``request.context`` (see
:class:`owl2pddl.vlm.base.VlmRequest`):

``domain`` (ir.Domain), ``kb_id``, ``instruction``
    required.
``observation``
    the camera frame (:class:`owl2pddl.perceive.Observation`); when absent,
    ``scene_dir``'s ``rgb.png``, ``depth.npy`` and ``camera.json`` are read.
``detector``
    a :class:`~owl2pddl.perceive.Detector`; default the built-in classical one.
``graph``
    the KB graph, for the predicates' ``o2p:groundedBy`` annotations and the
    types' glosses; default the bundled KB.
``regions``
    the table areas, ``[{"name", "class", "bounds": [xmin, xmax, ymin, ymax]}]``:
    parts of the table top a domain names (``table-left``) have no body a
    camera could see, so they are workcell configuration, not perception.
    Else the ``regions`` option's JSON file, else the region fixtures of
    ``scene_dir/scene.json`` (only those are read from it: never an object).

What it can do is bounded by design: only domains whose predicates carry
geometric annotations, only instructions in the controlled language of
:mod:`owl2pddl.perceive.language`, and only what the detector reports.
What it cannot read is a :class:`VlmError` naming the word, object or
relation, with the structured reason as ``error.reason``.

Options (strings, ``--vlm-option KEY=VALUE``): ``regions`` (a JSON file as
above), ``contact``, ``footprint``, ``size``, ``table`` (tolerances in
metres, see :class:`owl2pddl.perceive.relations.Tolerances`).
"""
from __future__ import annotations

import json
import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any, Mapping, Optional

from ..errors import Owl2PddlError
from .base import VlmError, VlmRequest

NAME = "offline"
_OPTIONS = ("regions", "contact", "footprint", "size", "table")


def make_backend(**options: Any) -> "OfflineBackend":
    unknown = sorted(set(options) - set(_OPTIONS))
    if unknown:
        raise VlmError(f"unknown option(s) {', '.join(unknown)} for the offline backend "
                       f"(it takes {', '.join(_OPTIONS)})", "--vlm-option")
    from ..perceive.relations import Tolerances

    values = {}
    for key in ("contact", "footprint", "size", "table"):
        if options.get(key) not in (None, ""):
            try:
                values[key] = float(options[key])
            except ValueError:
                raise VlmError(f"option {key} wants a number of metres, not {options[key]!r}",
                               "--vlm-option") from None
    regions = _read_regions(options["regions"]) if options.get("regions") else None
    return OfflineBackend(Tolerances(**values), regions)


@dataclass(frozen=True)
class OfflineBackend:
    tolerances: Any
    regions: Optional[tuple] = None
    name: str = NAME

    def complete(self, request: VlmRequest) -> str:
        try:
            return self._problem(request.context)
        except VlmError:
            raise
        except Owl2PddlError as error:
            wrapped = VlmError(f"offline: {error.message}", error.where or "offline")
            wrapped.reason = getattr(error, "reason", None)
            raise wrapped from None

    def _problem(self, ctx: Mapping[str, Any]) -> str:
        from ..kb.glosses import read_glosses
        from ..kb.grounding import read_grounding
        from ..perceive.goal import GoalContext, read_goal
        from ..perceive.ground import ground_scene
        from ..pddl.parser import parse_problem
        from ..pddl.writer import write_problem
        from ..sim.truth import build_problem

        for key in ("domain", "kb_id", "instruction"):
            if not ctx.get(key):
                raise VlmError(f"the offline backend needs context['{key}']", "offline")
        domain, kb_id = ctx["domain"], ctx["kb_id"]
        graph = ctx.get("graph") if ctx.get("graph") is not None else _bundled_graph()
        scene_dir = Path(ctx["scene_dir"]) if ctx.get("scene_dir") else None
        observation = ctx.get("observation") or _observation(scene_dir)
        detector = ctx.get("detector") or _default_detector(domain)
        grounding = read_grounding(graph, kb_id)
        glosses = read_glosses(graph, kb_id).get("types", {})
        right = _right_axis(getattr(observation, "camera", None))
        scene = ground_scene(tuple(detector.detect(observation)), domain, grounding,
                             type_glosses=glosses, regions=self._regions(ctx, scene_dir),
                             tol=self.tolerances, right=right)
        goal = read_goal(ctx["instruction"], GoalContext(domain, grounding, scene.objects,
                                                         scene.facts, right), glosses)
        name = _problem_name(scene_dir, kb_id)
        problem = build_problem(name, domain, scene.types().items(), scene.init, goal)
        text = write_problem(problem)
        parse_problem(text, f"{name} (offline)", domain)  # the reply must read back
        return text

    def _regions(self, ctx: Mapping[str, Any], scene_dir: Optional[Path]):
        if ctx.get("regions") is not None:
            return _regions_from(ctx["regions"], "context['regions']")
        if self.regions is not None:
            return self.regions
        if scene_dir is not None and (scene_dir / "scene.json").is_file():
            doc = _json(scene_dir / "scene.json")
            fixtures = [f for f in doc.get("fixtures", []) if isinstance(f, dict) and "bounds" in f]
            return _regions_from(fixtures, str(scene_dir / "scene.json"))
        return ()


def _regions_from(items, where: str):
    from ..perceive.ground import Region

    out = []
    for k, item in enumerate(items):
        try:
            bounds = tuple(float(v) for v in item["bounds"])
            if len(bounds) != 4:
                raise ValueError
            out.append(Region(str(item["name"]), str(item["class"]), bounds))
        except (KeyError, TypeError, ValueError):
            raise VlmError('a region needs "name", "class" and "bounds": [xmin, xmax, ymin, ymax]',
                           f"{where}[{k}]") from None
    return tuple(out)


def _read_regions(path: str):
    doc = _json(Path(path))
    items = doc.get("regions", doc.get("fixtures", [])) if isinstance(doc, dict) else doc
    return _regions_from([i for i in items if isinstance(i, dict) and "bounds" in i], path)


def _json(path: Path):
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise VlmError(f"cannot read: {exc.strerror}", str(path)) from None
    except ValueError as exc:
        raise VlmError(f"not valid JSON: {exc}", str(path)) from None


def _observation(scene_dir: Optional[Path]):
    if scene_dir is None:
        raise VlmError("the offline backend needs context['observation'] or "
                       "context['scene_dir'] (a scene folder)", "offline")
    from ..pipeline import inputs_from_scene

    return inputs_from_scene(scene_dir, instruction="").observation


def _default_detector(domain):
    """The classical detector, told the domain's type names (its object kit
    narrowed to what the domain can name)."""
    try:
        from ..perceive.classical import ClassicalDetector
    except ImportError:
        raise VlmError("no detector given and the classical detector is not installed",
                       "offline") from None
    return ClassicalDetector(classes=[t.name.lower() for t in domain.types])


@lru_cache(maxsize=1)
def _bundled_graph():
    from ..kb.bundle import bundled_kb_path
    from ..kb.store import load_kb

    return load_kb(bundled_kb_path())


def _right_axis(camera) -> tuple[float, float, float]:
    """The camera's rightward direction in the world (the first row of the
    view matrix's rotation; pybullet's matrices are column-major), flattened
    onto the table; the world's +y without a camera."""
    if camera is None:
        return (0.0, 1.0, 0.0)
    m = camera.view_matrix
    x, y = m[0], m[4]
    norm = (x * x + y * y) ** 0.5
    return (x / norm, y / norm, 0.0) if norm > 1e-9 else (0.0, 1.0, 0.0)


def _problem_name(scene_dir: Optional[Path], kb_id: str) -> str:
    base = scene_dir.resolve().name if scene_dir is not None else f"{kb_id}-offline"
    name = re.sub(r"[^a-z0-9_-]+", "-", base.lower()).strip("-_")
    return name if name[:1].isalpha() else f"p-{name}" if name else "offline"
