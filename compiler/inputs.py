"""Guards on untrusted input files, applied before any parser sees them.

* a size limit (``max_bytes``, configurable from the CLI): a file over it
  is refused with a message, not read;
* RDF/XML's DTD: external entities (``SYSTEM``/``PUBLIC``) and parameter
  entities are refused, so no local file or URL is ever read; internal
  entities are allowed only without nesting and only while their total
  expansion stays within the size limit, so an entity-expansion bomb
  ("billion laughs") is refused before expat spends minutes on it.
  Protégé's harmless ``<!ENTITY owl "http://...">`` abbreviations pass.
"""
from __future__ import annotations

import os
import re
from pathlib import Path

from .errors import Owl2PddlError

DEFAULT_MAX_BYTES = 128 * 2**20

_DOCTYPE = re.compile(rb"<!DOCTYPE\b[^\[>]*\[(?P<subset>.*?)\]\s*>", re.S)
_EXTERNAL_DTD = re.compile(rb"<!DOCTYPE\s+[^\s\[>]+\s+(SYSTEM|PUBLIC)\b")
_ENTITY = re.compile(
    rb"<!ENTITY\s+(?P<param>%\s+)?(?P<name>[^\s\"'>]+)\s+"
    rb"(?P<value>\"[^\"]*\"|'[^']*'|SYSTEM\b|PUBLIC\b)", re.S)


def check_size(path: str | os.PathLike, max_bytes: int = DEFAULT_MAX_BYTES) -> None:
    """Refuse a file larger than ``max_bytes`` before reading it."""
    try:
        size = Path(path).stat().st_size
    except OSError as exc:
        raise Owl2PddlError(f"cannot read file: {exc.strerror}", str(path)) from None
    if size > max_bytes:
        raise Owl2PddlError(f"file is {size} bytes, over the input limit of {max_bytes} bytes "
                            "(raise it with --max-input-bytes)", str(path))


def read_limited(path: str | os.PathLike, max_bytes: int = DEFAULT_MAX_BYTES) -> bytes:
    check_size(path, max_bytes)
    try:
        return Path(path).read_bytes()
    except OSError as exc:
        raise Owl2PddlError(f"cannot read file: {exc.strerror}", str(path)) from None


def check_xml_entities(data: bytes, file: str, max_bytes: int = DEFAULT_MAX_BYTES) -> None:
    """Refuse unsafe DTD entity declarations in an XML document."""
    external = _EXTERNAL_DTD.search(data, 0, 1 << 20)  # a prolog sits at the start
    if external:
        raise _refuse(data, external.start(), file, "an external DTD is refused "
                      "(owl2pddl never reads files or URLs named by a document)")
    doctype = _DOCTYPE.search(data, 0, 1 << 20)
    if doctype is None:
        if b"<!ENTITY" in data[: 1 << 20]:
            raise _refuse(data, data.index(b"<!ENTITY"), file, "an entity declaration outside "
                          "a readable DOCTYPE is refused")
        return
    sizes: dict[bytes, int] = {}
    for m in _ENTITY.finditer(doctype.group("subset")):
        at = doctype.start("subset") + m.start()
        value = m.group("value")
        if m.group("param"):
            raise _refuse(data, at, file, "parameter entities are refused")
        if value in (b"SYSTEM", b"PUBLIC"):
            raise _refuse(data, at, file, f"external entity '{m.group('name').decode(errors='replace')}' "
                          "is refused (owl2pddl never reads files or URLs named by a document)")
        if b"&" in value or b"%" in value:
            raise _refuse(data, at, file, f"entity '{m.group('name').decode(errors='replace')}' "
                          "refers to other entities; nested entities are refused (entity expansion)")
        sizes[m.group("name")] = len(value) - 2
    expanded = len(data) + sum(data.count(b"&" + name + b";") * size for name, size in sizes.items())
    if expanded > max_bytes:
        raise Owl2PddlError(f"entities would expand the document to {expanded} bytes, over the "
                            f"input limit of {max_bytes} bytes", file)


def _refuse(data: bytes, offset: int, file: str, why: str) -> Owl2PddlError:
    line = data.count(b"\n", 0, offset) + 1
    return Owl2PddlError(f"unsafe XML: {why}", f"{file}:{line}")
