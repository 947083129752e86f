"""Reasoner verdicts cached by the content they were reached on.

A module's verdict (consistent or not, its unsatisfiable classes, the
inferred types of its objects, the localised findings) depends only on the
exact triples HermiT was given, so it is stored under a SHA-256 of them:
the TBox's source and the module's canonical N-Triples (sorted lines,
blank nodes relabelled canonically: ``kb.turtle.sorted_ntriples``).  An
unchanged domain is then never reasoned over again, and adding a domain to
a KB of fifteen reasons over the new one only.

One JSON file per verdict, ``DIR/<key>.json``, written atomically.  DIR is
``$OWL2PDDL_CACHE_DIR``, else ``$XDG_CACHE_HOME/owl2pddl/reason``, else
``~/.cache/owl2pddl/reason`` (``Cache.default``).  A file that cannot be
read or decoded is a miss (and is rewritten); a cache that cannot be
written is skipped.  Neither ever fails a check.
"""
from __future__ import annotations

import hashlib
import json
import logging
import os
import re
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Mapping, Optional

from ..fsutil import atomic_write_bytes
from .report import Finding

log = logging.getLogger("owl2pddl")

#: Bump when what a verdict means or holds changes: old files become misses.
CACHE_VERSION = 1
_KEY_RE = re.compile(r"[0-9a-f]{64}\Z")


def content_key(*documents: bytes) -> str:
    """The cache key of a verdict on ``documents`` (length-prefixed, so
    moving bytes from one document to the next changes it)."""
    digest = hashlib.sha256(f"owl2pddl reason v{CACHE_VERSION} hermit\n".encode())
    for document in documents:
        digest.update(f"{len(document)}\n".encode())
        digest.update(document)
    return digest.hexdigest()


@dataclass(frozen=True)
class ModuleVerdict:
    """What reasoning over one module found.  ``findings`` carry no file
    name (the same module may sit in several KB files); ``hermit_calls``
    and ``seconds`` are the runs that judged it, a run shared by a batch of
    modules counting for each."""

    consistent: bool
    unsatisfiable: tuple[str, ...] = ()
    inferred_types: Mapping[str, frozenset[str]] = field(default_factory=dict)
    findings: tuple[Finding, ...] = ()
    hermit_calls: int = 0
    seconds: float = 0.0

    def to_json(self, key: str) -> bytes:
        doc = {
            "version": CACHE_VERSION, "key": key, "consistent": self.consistent,
            "unsatisfiable": list(self.unsatisfiable),
            "inferred_types": {ind: sorted(classes) for ind, classes in sorted(self.inferred_types.items())},
            "findings": [asdict(f) for f in self.findings],
            "hermit_calls": self.hermit_calls, "seconds": self.seconds,
        }
        return (json.dumps(doc, indent=1, sort_keys=True) + "\n").encode("utf-8")

    @classmethod
    def from_json(cls, data: bytes, key: str) -> "ModuleVerdict":
        """The verdict in ``data``; ``ValueError`` unless it is a whole,
        current verdict stored under ``key``."""
        try:
            doc = json.loads(data.decode("utf-8"))
            if doc["version"] != CACHE_VERSION or doc["key"] != key:
                raise ValueError("another version or key")
            types = {_text(ind): frozenset(_texts(classes)) for ind, classes in doc["inferred_types"].items()}
            findings = tuple(_finding(f) for f in doc["findings"])
            if not isinstance(doc["consistent"], bool):
                raise ValueError("consistent is not a boolean")
            return cls(doc["consistent"], tuple(_texts(doc["unsatisfiable"])), types, findings,
                       int(doc["hermit_calls"]), float(doc["seconds"]))
        except (KeyError, TypeError, AttributeError, UnicodeDecodeError, json.JSONDecodeError) as error:
            raise ValueError(f"not a verdict: {error}") from None


def _text(value) -> str:
    if not isinstance(value, str):
        raise TypeError(f"expected a string, found {type(value).__name__}")
    return value


def _texts(values) -> list[str]:
    if not isinstance(values, list):
        raise TypeError(f"expected a list, found {type(values).__name__}")
    return [_text(v) for v in values]


def _finding(doc) -> Finding:
    fields = dict(doc)
    for name in ("breadcrumb", "related"):
        fields[name] = tuple(_texts(fields.get(name, [])))
    for name in ("file", "check", "code", "message", "focus", "severity", "domain"):
        _text(fields[name])
    return Finding(**fields)


class Cache:
    """Verdicts under one directory, one JSON file per content key."""

    def __init__(self, directory: str | os.PathLike):
        self.directory = Path(directory)

    @classmethod
    def default(cls, environ: Optional[Mapping[str, str]] = None) -> "Cache":
        """The cache where the environment says (see the module doc)."""
        env = os.environ if environ is None else environ
        if env.get("OWL2PDDL_CACHE_DIR"):
            return cls(Path(env["OWL2PDDL_CACHE_DIR"]).expanduser())
        xdg = env.get("XDG_CACHE_HOME", "")
        base = Path(xdg) if xdg and Path(xdg).is_absolute() else Path.home() / ".cache"
        return cls(base / "owl2pddl" / "reason")

    def path(self, key: str) -> Path:
        if not _KEY_RE.match(key):
            raise ValueError(f"not a cache key: {key!r}")
        return self.directory / f"{key}.json"

    def get(self, key: str) -> Optional[ModuleVerdict]:
        path = self.path(key)
        try:
            data = path.read_bytes()
        except OSError:
            return None
        try:
            return ModuleVerdict.from_json(data, key)
        except ValueError as error:
            log.debug("ignoring the broken cache file %s (%s)", path, error)
            return None

    def put(self, key: str, verdict: ModuleVerdict) -> None:
        path = self.path(key)
        try:
            atomic_write_bytes(path, verdict.to_json(key))
        except OSError as error:
            log.debug("cannot write the cache file %s (%s)", path, error)
