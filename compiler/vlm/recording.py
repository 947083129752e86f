"""Record every call of a backend, so that ``replay`` can re-run it exactly.

``record(backend, path)`` wraps any backend; each ``complete`` call adds
one JSON line to ``path`` (the file is started empty when the wrapper is
made), whether the backend answered or raised :class:`VlmError`::

    {"attempt": 1, "call": 1, "image_mime": "image/png", "image_sha256": "...",
     "prompt": "You write PDDL ...", "prompt_sha256": "...", "reply": "(define ...)",
     "source": {"backend": "openai", "model": "...", ...}, "v": 1}
    {"call": 2, ..., "error": {"message": "HTTP 401 ...", "where": "openai ..."}, ...}

* ``prompt_sha256``/``image_sha256`` (``null`` without an image) let the
  replay check that it is asked the same questions; ``prompt`` is the
  prompt itself, so a difference can be shown (the image is not copied:
  it is the scene's own file);
* ``reply`` (or ``error``) is what the caller got; the replay gives it back;
* ``attempt`` is the request context's attempt number, when it has one;
* ``source`` is the backend's ``describe()`` (model, base URL, temperature),
  never its key.

Each record is written as one line with one ``write``, then flushed and
fsynced before ``complete`` returns, so a crash loses at most the record
being written and never an earlier one (``replay`` skips a cut-off last
line with a warning).  Keys are sorted and the text is ASCII: the same run
gives the same bytes.
"""
from __future__ import annotations

import hashlib
import json
import os
import threading
from pathlib import Path
from typing import Any, Optional

from .base import VlmBackend, VlmError, VlmRequest

FORMAT_VERSION = 1


def sha256_hex(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def prompt_sha256(request: VlmRequest) -> str:
    """The hash that ties a recorded reply to its prompt (UTF-8; a lone
    surrogate is hashed as its escape, never a crash)."""
    return sha256_hex(request.prompt.encode("utf-8", errors="backslashreplace"))


def image_sha256(request: VlmRequest) -> Optional[str]:
    return None if request.image is None else sha256_hex(request.image)


def record_line(record: dict) -> str:
    """One record as one line: sorted keys, ASCII escapes, newline-ended."""
    return json.dumps(record, sort_keys=True, ensure_ascii=True, separators=(", ", ": ")) + "\n"


class RecordingBackend:
    """``inner`` with every call written to ``path``; same ``name``."""

    def __init__(self, inner: VlmBackend, path: str | os.PathLike):
        self.inner = inner
        self.name = inner.name
        self.path = Path(path)
        self._calls = 0
        self._lock = threading.Lock()
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self.path.write_bytes(b"")
        except OSError as exc:
            raise VlmError(f"cannot write the recording: {exc.strerror}", str(self.path)) from None

    def __repr__(self) -> str:
        return f"RecordingBackend({self.inner!r}, {str(self.path)!r})"

    def complete(self, request: VlmRequest) -> str:
        with self._lock:  # one call at a time keeps the calls in file order
            self._calls += 1
            record = self._record_of(request)
            try:
                reply = self.inner.complete(request)
            except VlmError as exc:
                record["error"] = {"message": exc.message, "where": exc.where}
                self._append(record)
                raise
            record["reply"] = reply
            self._append(record)
            return reply

    def _record_of(self, request: VlmRequest) -> dict[str, Any]:
        record: dict[str, Any] = {
            "v": FORMAT_VERSION, "call": self._calls, "prompt_sha256": prompt_sha256(request),
            "prompt": request.prompt, "image_sha256": image_sha256(request),
            "image_mime": request.image_mime if request.image is not None else None}
        attempt = request.context.get("attempt") if request.context else None
        if isinstance(attempt, int):
            record["attempt"] = attempt
        describe = getattr(self.inner, "describe", None)
        if callable(describe):
            record["source"] = describe()
        return record

    def _append(self, record: dict) -> None:
        line = record_line(record).encode("ascii")
        try:
            with open(self.path, "ab") as fh:
                fh.write(line)
                fh.flush()
                os.fsync(fh.fileno())
        except OSError as exc:
            raise VlmError(f"cannot write the recording: {exc.strerror}", str(self.path)) from None


def record(backend: VlmBackend, path: str | os.PathLike) -> RecordingBackend:
    """``backend`` recording each call to ``path`` (started empty)."""
    return RecordingBackend(backend, path)
