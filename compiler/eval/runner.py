"""Score a suite: every item once, concurrently, resumably.

    suite + source of predictions --score each item--> OUT/items/<id>/result.json
    OUT/items/*/result.json --report--> OUT/table.{md,csv,json,png}

Per item, under ``OUT/items/<id>/``: ``problem.pddl`` (the prediction as
scored), ``domain.pddl`` (when the system made its own), ``plan.txt``,
``pipeline/`` (the pipeline's artefacts, with ``--vlm``) and, written last
and atomically, ``result.json``.  A result file holds a key: the digest of
everything its score depends on (ground truth, prediction or backend name,
options, metrics version).  A rerun reuses each result whose key matches
and scores the rest, so an interrupted run picks up where it stopped; the
table is built from the result files, one per item id, so nothing is
counted twice.  ``jobs`` bounds how many items run at once (threads: the
work waits on planners and remote models).
"""
from __future__ import annotations

import hashlib
import json
from concurrent.futures import FIRST_EXCEPTION, ThreadPoolExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Optional, Protocol

from ..errors import Owl2PddlError
from ..fsutil import atomic_write_text
from .score import Domains, Prediction, ScoreOptions, score_item
from .suite import Suite, SuiteItem

RESULT = "result.json"


class Source(Protocol):
    """Where predictions come from: a folder, or the pipeline."""

    def key(self, item: SuiteItem) -> str:
        """What the prediction for ``item`` depends on, before producing it."""

    def get(self, item: SuiteItem, item_dir: Path) -> Prediction: ...


class PredictionsDir:
    """Problem files made by any system, by item id: ``DIR/<id>.pddl`` or
    ``DIR/<id>/problem.pddl`` (beside which ``DIR/<id>/domain.pddl``, when
    present, is the domain that system made).  A missing file is a missing
    prediction (scores 0); both forms at once is an error."""

    def __init__(self, root: str | Path, max_bytes: Optional[int] = None):
        self.root = Path(root)
        if not self.root.is_dir():
            raise Owl2PddlError("not a folder of predictions", str(self.root))
        self.max_bytes = max_bytes

    def _files(self, item: SuiteItem) -> tuple[Optional[Path], Optional[Path]]:
        flat, nested = self.root / f"{item.id}.pddl", self.root / item.id / "problem.pddl"
        if flat.is_file() and nested.is_file():
            raise Owl2PddlError(f"two predictions for item '{item.id}': {flat} and {nested}; "
                                "keep one", str(self.root))
        domain = self.root / item.id / "domain.pddl"
        problem = flat if flat.is_file() else nested if nested.is_file() else None
        return problem, (domain if domain.is_file() else None)

    def key(self, item: SuiteItem) -> str:
        problem, domain = self._files(item)
        return json.dumps([_digest_file(problem), _digest_file(domain)])

    def get(self, item: SuiteItem, item_dir: Path) -> Prediction:
        problem, domain = self._files(item)
        if problem is None:
            return Prediction(None, source=str(self.root / f"{item.id}.pddl"))
        return Prediction(self._read(problem), self._read(domain) if domain else None, str(problem))

    def _read(self, path: Path) -> str:
        from ..inputs import DEFAULT_MAX_BYTES, read_limited

        # Not UTF-8 is a prediction that does not parse, not an error of the run.
        return read_limited(path, self.max_bytes or DEFAULT_MAX_BYTES).decode("utf-8", "replace")


class PipelineSource:
    """Predictions made now by the pipeline with VLM backend ``vlm``."""

    def __init__(self, vlm: str, **options):
        self.vlm, self.options = vlm, options

    def key(self, item: SuiteItem) -> str:
        return json.dumps({"vlm": self.vlm, "options": self.options}, sort_keys=True)

    def get(self, item: SuiteItem, item_dir: Path) -> Prediction:
        from .generate import generate

        return generate(item, self.vlm, item_dir / "pipeline", **self.options)


@dataclass(frozen=True)
class RunSummary:
    results: tuple[dict, ...]  # suite order, items that have a result
    scored: int  # scored in this run
    reused: int  # results of an earlier run reused
    failed: tuple[tuple[str, str], ...] = ()  # (item id, why): no result, rerun to retry


@dataclass(frozen=True)
class RunOptions:
    jobs: int = 1
    score: ScoreOptions = field(default_factory=ScoreOptions)


Progress = Callable[[int, int, str], None]  # (done, total, item id)


def run_suite(suite: Suite, source: Source, out: str | Path, options: RunOptions = RunOptions(),
              *, domains: Optional[Domains] = None, progress: Optional[Progress] = None) -> RunSummary:
    """Score every item of ``suite`` not already scored under ``out``."""
    out, domains = Path(out), domains or Domains()
    if options.jobs < 1:
        raise Owl2PddlError(f"--jobs must be at least 1, not {options.jobs}")
    keys = {item.id: item_key(item, source, options.score) for item in suite.items}
    done = {item.id for item in suite.items if _load(out, item.id, keys[item.id]) is not None}
    pending = [item for item in suite.items if item.id not in done]
    _check_truths(pending, domains)
    total, count = len(suite.items), len(done)
    if progress:
        progress(count, total, "")
    failed: list[tuple[str, str]] = []
    # Not a with-block: on an error or Ctrl-C, queued items are dropped at
    # once; running ones finish (their results are whole files or none).
    pool = ThreadPoolExecutor(max_workers=options.jobs)
    try:
        futures = {pool.submit(_score_one, item, source, out, keys[item.id], domains,
                               options.score): item for item in pending}
        remaining = set(futures)
        while remaining:
            finished, remaining = wait(remaining, return_when=FIRST_EXCEPTION)
            for future in sorted(finished, key=lambda f: futures[f].id):
                error = future.exception()
                if isinstance(error, _SourceFailed):
                    failed.append((futures[future].id, str(error.cause)))
                elif error is not None:
                    raise error
                count += 1
                if progress:
                    progress(count, total, futures[future].id)
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
    results = tuple(r for r in (_load(out, i.id, keys[i.id]) for i in suite.items) if r is not None)
    return RunSummary(results, len(pending) - len(failed), len(done), tuple(sorted(failed)))


def item_key(item: SuiteItem, source: Source, options: ScoreOptions) -> str:
    """The digest of everything an item's result depends on."""
    from .score import METRICS_VERSION

    doc = {"metrics": METRICS_VERSION, "domain": item.domain, "variant": item.variant,
           "truth": item.problem_text, "source": source.key(item), "options": options.to_dict()}
    return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()


class _SourceFailed(Exception):
    """The source could not produce a prediction (a model call failed):
    the item gets no result, so a rerun tries it again."""

    def __init__(self, cause: Owl2PddlError):
        super().__init__(str(cause))
        self.cause = cause


def _score_one(item: SuiteItem, source: Source, out: Path, key: str, domains: Domains,
               options: ScoreOptions) -> None:
    from .generate import PipelineUnavailable

    item_dir = out / "items" / item.id
    try:
        prediction = source.get(item, item_dir)
    except PipelineUnavailable:
        raise
    except Owl2PddlError as exc:
        raise _SourceFailed(exc) from exc
    doc = score_item(item, prediction, domains, options)
    doc["key"] = key
    _write_artefacts(item_dir, prediction, doc)
    atomic_write_text(item_dir / RESULT, json.dumps(doc, indent=1, sort_keys=True) + "\n")


def _write_artefacts(item_dir: Path, prediction: Prediction, doc: dict) -> None:
    for name, text in (("problem.pddl", prediction.problem_text),
                       ("domain.pddl", prediction.domain_text)):
        if text is not None:
            atomic_write_text(item_dir / name, text)
    steps = (doc.get("plan") or {}).get("steps")
    if steps is not None:
        atomic_write_text(item_dir / "plan.txt", "".join(s + "\n" for s in steps))


def _load(out: Path, item_id: str, key: str) -> Optional[dict]:
    """The stored result of ``item_id`` if it was made with ``key``."""
    path = out / "items" / item_id / RESULT
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return doc if isinstance(doc, dict) and doc.get("key") == key else None


def _check_truths(items: list[SuiteItem], domains: Domains) -> None:
    """Fail before any model call when a ground truth does not parse."""
    from ..pddl.parser import parse_problem

    for item in items:
        parse_problem(item.problem_text, str(item.problem_file), domains.get(item.domain)[1])


def _digest_file(path: Optional[Path]) -> Optional[str]:
    if path is None:
        return None
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError:
        return None
