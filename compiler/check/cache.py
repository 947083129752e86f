"""Verdicts cached by the content they were reached on.

A module's verdict (consistent or not, its unsatisfiable classes, the
inferred types of its objects, the localised findings) depends only on the
exact triples HermiT was given, so it is stored under a SHA-256 of them:
the TBox's source and the module's canonical N-Triples (sorted lines,
blank nodes relabelled canonically: ``kb.turtle.sorted_ntriples``).  An
unchanged domain is then never reasoned over again, and adding a domain to
a KB of fifteen reasons over the new one only.

The other checks of ``owl2pddl lint`` are cached the same way, as
``StoredFindings`` under a kind of their own: ``shacl`` (the SHACL findings
on one module), ``compile`` (the trial compile of one module's domains) and
``lint`` (the whole report on one KB file's bytes, so that linting an
unchanged file parses nothing).  Their keys hold ``code_fingerprint()``
too: the judging code, the shapes, the TBox and the versions of the
libraries that judge, since the findings and their wording follow from
all of them.

One JSON file per verdict, ``DIR/<key>.json`` for HermiT's and
``DIR/<kind>/<key>.json`` for the others, written atomically.  DIR is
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
from functools import lru_cache
from importlib import metadata, resources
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
    return tagged_key(f"reason v{CACHE_VERSION} hermit", *documents)


def tagged_key(tag: str, *documents: bytes) -> str:
    """A SHA-256 key of ``documents`` for verdicts of the kind ``tag`` names
    (with its version): keys of two kinds never meet."""
    digest = hashlib.sha256(f"owl2pddl {tag}\n".encode())
    for document in documents:
        digest.update(f"{len(document)}\n".encode())
        digest.update(document)
    return digest.hexdigest()


#: The libraries whose version a finding may follow (pySHACL's SPARQL
#: engine is rdflib's).
_JUDGES = ("rdflib", "pyshacl", "owlready2")
#: The code that judges a KB: these subpackages whole, and the modules of
#: the package's top level that they import (a test checks that linting
#: loads no other module of owl2pddl than these and the CLI's).
JUDGING_PACKAGES = ("check", "kb", "pddl")
JUDGING_MODULES = ("__init__.py", "errors.py", "fsutil.py", "inputs.py", "ir.py", "lint.py",
                   "recursion.py", "timing.py", "vocab.py")


def fingerprint_files() -> list[tuple[str, object]]:
    """(name, file) for every file ``code_fingerprint`` reads, by name."""
    package = Path(__file__).resolve().parent.parent
    files = [(name, package / name) for name in JUDGING_MODULES]
    for sub in JUDGING_PACKAGES:
        files += [(str(p.relative_to(package)), p) for p in (package / sub).rglob("*")
                  if p.is_file() and "__pycache__" not in p.parts and p.suffix != ".pyc"]
    shapes = resources.files("owl2pddl.shapes")
    files += [(f"shapes/{e.name}", e) for e in shapes.iterdir() if e.name.endswith(".ttl")]
    files.append(("ontologies/planning.ttl", resources.files("owl2pddl.ontologies").joinpath("planning.ttl")))
    return sorted(files, key=lambda item: item[0])


@lru_cache(maxsize=1)
def code_fingerprint() -> bytes:
    """What a lint verdict depends on besides the KB: the judging code
    (``fingerprint_files``: the source, the grammar, the shapes, the TBox)
    and the versions of ``_JUDGES``.  Reading them takes a few
    milliseconds; an edit, even to a message, then reads as a new key,
    never as a stale verdict."""
    digest = hashlib.sha256(b"owl2pddl code\n")
    for name, path in fingerprint_files():
        data = path.read_bytes()
        digest.update(f"{name}\n{len(data)}\n".encode())
        digest.update(data)
    for judge in _JUDGES:
        try:
            version = metadata.version(judge)
        except metadata.PackageNotFoundError:
            version = "absent"
        digest.update(f"{judge} {version}\n".encode())
    return digest.hexdigest().encode()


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


@dataclass(frozen=True)
class StoredFindings:
    """What a check other than HermiT found on some content: ``findings``
    (with no file name, put back on reading) and ``checked`` (the report's
    summary parts, for a whole lint)."""

    findings: tuple[Finding, ...] = ()
    checked: tuple[str, ...] = ()

    def to_json(self, key: str, kind: str) -> bytes:
        doc = {"version": CACHE_VERSION, "kind": kind, "key": key,
               "findings": [asdict(f) for f in self.findings], "checked": list(self.checked)}
        return (json.dumps(doc, indent=1, sort_keys=True) + "\n").encode("utf-8")

    @classmethod
    def from_json(cls, data: bytes, key: str, kind: str) -> "StoredFindings":
        """The record in ``data``; ``ValueError`` unless it is a whole,
        current record of ``kind`` stored under ``key``."""
        try:
            doc = json.loads(data.decode("utf-8"))
            if doc["version"] != CACHE_VERSION or doc["key"] != key or doc["kind"] != kind:
                raise ValueError("another version, key or kind")
            return cls(tuple(_finding(f) for f in doc["findings"]), tuple(_texts(doc["checked"])))
        except (KeyError, TypeError, AttributeError, UnicodeDecodeError, json.JSONDecodeError) as error:
            raise ValueError(f"not a stored report: {error}") from None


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

    def path(self, key: str, kind: str = "") -> Path:
        if not _KEY_RE.match(key):
            raise ValueError(f"not a cache key: {key!r}")
        if kind and not _KIND_RE.match(kind):
            raise ValueError(f"not a cache kind: {kind!r}")
        return (self.directory / kind if kind else self.directory) / f"{key}.json"

    def get(self, key: str) -> Optional[ModuleVerdict]:
        return self._read(key, "", ModuleVerdict.from_json, key)

    def put(self, key: str, verdict: ModuleVerdict) -> None:
        self._write(self.path(key), verdict.to_json(key))

    def get_findings(self, key: str, kind: str) -> Optional[StoredFindings]:
        return self._read(key, kind, StoredFindings.from_json, key, kind)

    def put_findings(self, key: str, kind: str, record: StoredFindings) -> None:
        self._write(self.path(key, kind), record.to_json(key, kind))

    def _read(self, key: str, kind: str, decode, *args):
        path = self.path(key, kind)
        try:
            data = path.read_bytes()
        except OSError:
            return None
        try:
            return decode(data, *args)
        except ValueError as error:
            log.debug("ignoring the broken cache file %s (%s)", path, error)
            return None

    def _write(self, path: Path, data: bytes) -> None:
        try:
            atomic_write_bytes(path, data)
        except OSError as error:
            log.debug("cannot write the cache file %s (%s)", path, error)


_KIND_RE = re.compile(r"[a-z]+\Z")
