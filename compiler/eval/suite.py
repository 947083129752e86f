"""A suite: the items an evaluation scores, read from a folder.

    SUITE/ --read_suite--> Suite(items: SuiteItem...)

Items are scene folders (format in :mod:`owl2pddl.sim`): each holds
``scene.json`` (``{"format": 1, "domain": KB id, "variant": ...}``),
``instruction.txt`` and the ground truth ``problem.pddl`` (``rgb.png`` and
the rest are read by the pipeline, not here).  Which folders are items:

* ``SUITE/suite.json`` when present: ``{"format": 1, "items": [...]}``, each
  entry a folder path relative to the suite, or ``{"id": ID, "path": DIR}``;
  listed order is the suite's order;
* otherwise every direct subfolder holding a ``scene.json``, sorted by name.

An item's id is its folder name (or the listed ``id``): letters, digits,
``.``, ``_`` and ``-``, unique in the suite, since it names files.
"""
from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from ..errors import Owl2PddlError

_ID = re.compile(r"[A-Za-z0-9][A-Za-z0-9._-]*\Z")
DEFAULT_VARIANT = "plain"


@dataclass(frozen=True)
class SuiteItem:
    id: str
    dir: Path
    domain: str  # KB id
    variant: str
    instruction: str
    problem_text: str  # the ground truth
    problem_file: Path


@dataclass(frozen=True)
class Suite:
    root: Path
    items: tuple[SuiteItem, ...]


def read_suite(root: str | Path) -> Suite:
    """The suite under ``root``; a broken item is an error naming its file."""
    root = Path(root)
    if not root.is_dir():
        raise Owl2PddlError("not a folder (expected a suite of scene folders)", str(root))
    listed = _listed(root)
    if listed is None:
        listed = [(p.name, p) for p in sorted(root.iterdir(), key=lambda p: p.name)
                  if p.is_dir() and (p / "scene.json").is_file()]
    items, seen = [], set()
    for item_id, folder in listed:
        if not _ID.match(item_id):
            raise Owl2PddlError(f"item id '{item_id}' may hold only letters, digits, '.', '_' "
                                "and '-' (it names files)", str(folder))
        if item_id in seen:
            raise Owl2PddlError(f"item id '{item_id}' appears twice in the suite", str(root))
        seen.add(item_id)
        items.append(read_item(folder, item_id))
    if not items:
        raise Owl2PddlError("no items: expected subfolders holding scene.json, "
                            "or a suite.json listing them", str(root))
    return Suite(root, tuple(items))


def _listed(root: Path) -> Optional[list[tuple[str, Path]]]:
    path = root / "suite.json"
    if not path.is_file():
        return None
    doc = _json(path)
    entries = doc.get("items") if isinstance(doc, dict) else None
    if not isinstance(entries, list):
        raise Owl2PddlError('expected {"format": 1, "items": [...]}', str(path))
    out = []
    for n, entry in enumerate(entries):
        if isinstance(entry, str):
            folder = root / entry
            out.append((folder.name, folder))
        elif isinstance(entry, dict) and isinstance(entry.get("path"), str):
            folder = root / entry["path"]
            out.append((str(entry.get("id", folder.name)), folder))
        else:
            raise Owl2PddlError(f"items[{n}]: expected a folder path or "
                                '{"id": ID, "path": DIR}', str(path))
    return out


def read_item(folder: Path, item_id: Optional[str] = None) -> SuiteItem:
    scene = _json(folder / "scene.json")
    where = str(folder / "scene.json")
    if not isinstance(scene, dict) or not isinstance(scene.get("domain"), str):
        raise Owl2PddlError('expected an object with "domain": KB id', where)
    if scene.get("format", 1) != 1:
        raise Owl2PddlError(f"unknown scene format {scene.get('format')!r} (expected 1)", where)
    variant = scene.get("variant", DEFAULT_VARIANT)
    if not isinstance(variant, str) or not variant:
        raise Owl2PddlError('"variant" must be a non-empty string', where)
    problem_file = folder / "problem.pddl"
    return SuiteItem(
        id=item_id or folder.name, dir=folder, domain=scene["domain"], variant=variant,
        instruction=_text(folder / "instruction.txt").strip(),
        problem_text=_text(problem_file), problem_file=problem_file)


def _text(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise Owl2PddlError("missing (every item needs scene.json, instruction.txt and "
                            "problem.pddl)", str(path)) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise Owl2PddlError(f"cannot read: {exc}", str(path)) from None


def _json(path: Path):
    try:
        return json.loads(_text(path))
    except ValueError as exc:
        raise Owl2PddlError(f"not valid JSON: {exc}", str(path)) from None
