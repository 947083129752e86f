"""``replay``: answers read from a file, one per call, in order.

``make_backend(path=FILE_OR_FOLDER, strict="true")``.  Call *n* gets the
*n*-th answer; one call past the last is a :class:`VlmError`.  Three forms:

1. **A recording** (JSON Lines, as :mod:`owl2pddl.vlm.recording` writes
   it), one record per call::

       {"call": 1, "prompt_sha256": "…", "image_sha256": null, "reply": "(define …)"}
       {"call": 2, "prompt_sha256": "…", "error": {"message": "HTTP 401 …", "where": "openai …"}}

   A record holds ``reply`` (a string) or ``error`` (what the recorded
   backend raised: it is raised again, same text).  Where a record holds
   ``prompt_sha256`` (hex SHA-256 of the prompt's UTF-8) or
   ``image_sha256`` (of the image bytes; ``null`` for no image), the call
   must bring that prompt or image (a recorded ``prompt`` text lets the
   error show the first line that differs): with ``strict=true`` (the default) a
   difference is a :class:`VlmError` (the experiment is not the one that
   was recorded); with ``strict=false`` it is logged as a warning and the
   answer given anyway.  Other fields (``attempt``, ``source``, ...) are
   kept for people and ignored.  A last line cut off by a crash while it
   was written is skipped with a warning; any other bad line is an error.

2. **A hand-written list**: a JSON document ``{"replies": ["…", "…"]}`` or
   just ``["…", "…"]``; an item is a reply string or a record as above.
   So a test can script "first reply wrong, second right".

3. **A folder** of ``reply-1.txt``, ``reply-2.txt``, ... (or
   ``reply-01.pddl``; numbers from 1 with no gap; other files ignored),
   each file one reply as it is.  Bytes that are not UTF-8 become U+FFFD
   (logged), so a hostile reply reaches the problem checks instead of
   stopping the run.
"""
from __future__ import annotations

import json
import logging
import re
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Optional

from ..errors import Owl2PddlError
from ..inputs import read_limited
from .base import VlmError, VlmRequest
from .http import parse_bool, reject_unknown
from .recording import image_sha256, prompt_sha256

log = logging.getLogger(__name__)

NAME = "replay"
_REPLY_FILE = re.compile(r"reply-(\d+)\.(txt|pddl)")
_UNCHECKED = object()


@dataclass(frozen=True)
class Answer:
    """One recorded answer: a reply or an error, with what it was asked."""

    where: str
    reply: Optional[str] = None
    error_message: Optional[str] = None
    error_where: Optional[str] = None
    prompt_sha256: Optional[str] = None
    image_sha256: Any = _UNCHECKED
    prompt: Optional[str] = None


class ReplayBackend:
    """Gives back ``answers`` in order, checking each call's prompt."""

    name = NAME

    def __init__(self, answers: tuple[Answer, ...], source: str, strict: bool = True):
        self.answers = answers
        self.source = source
        self.strict = strict
        self._next = 0
        self._lock = threading.Lock()

    def __repr__(self) -> str:
        return f"ReplayBackend({self.source!r}, {len(self.answers)} answers, strict={self.strict})"

    @property
    def used(self) -> int:
        """How many answers have been given."""
        return self._next

    def describe(self) -> dict:
        return {"backend": self.name, "path": self.source, "strict": self.strict}

    def complete(self, request: VlmRequest) -> str:
        with self._lock:
            call = self._next + 1
            if call > len(self.answers):
                raise VlmError(f"the recording holds {len(self.answers)} answer(s) and call {call} "
                               "asked for one more (record a longer run, or add a reply)",
                               self.source)
            self._next = call
        answer = self.answers[call - 1]
        self._check(answer, request, call)
        if answer.error_message is not None:
            raise VlmError(answer.error_message, answer.error_where)
        return answer.reply

    def _check(self, answer: Answer, request: VlmRequest, call: int) -> None:
        found = []
        if answer.prompt_sha256 is not None and answer.prompt_sha256 != prompt_sha256(request):
            where = _first_difference(answer.prompt, request.prompt)
            found.append(f"the prompt (sha256 {prompt_sha256(request)[:12]}..., recorded "
                         f"{answer.prompt_sha256[:12]}...{where})")
        if answer.image_sha256 is not _UNCHECKED and answer.image_sha256 != image_sha256(request):
            found.append(f"the image ({_short_hash(image_sha256(request))}, recorded "
                         f"{_short_hash(answer.image_sha256)})")
        if not found:
            return
        message = (f"call {call} differs from the recording in {' and '.join(found)}: the "
                   "experiment is not the one recorded")
        if self.strict:
            raise VlmError(message + " (strict=false replays it anyway)", answer.where)
        log.warning("%s: %s; replaying anyway (strict=false)", answer.where, message)


def _first_difference(recorded: Optional[str], asked: str) -> str:
    """``; line N: recorded '...', asked '...'`` where two prompts first differ."""
    if recorded is None:
        return ""
    old, new = recorded.split("\n"), asked.split("\n")
    for number, (was, now) in enumerate(zip(old, new), 1):
        if was != now:
            return f"; line {number}: recorded {was[:60]!r}, asked {now[:60]!r}"
    number = min(len(old), len(new)) + 1
    return f"; the {'recorded' if len(old) > len(new) else 'asked'} prompt goes on at line {number}"


def _short_hash(value: Optional[str]) -> str:
    return "none" if value is None else f"sha256 {value[:12]}..."


# --- reading the three forms ---

def load_answers(path: str | Path) -> tuple[Answer, ...]:
    """Every answer in ``path`` (a recording, a JSON list or a folder)."""
    source = Path(path)
    if source.is_dir():
        return _from_folder(source)
    try:
        data = read_limited(source)
    except Owl2PddlError as exc:
        raise VlmError(exc.message, exc.where) from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise VlmError(f"the byte at offset {exc.start} is not UTF-8 (a recording is UTF-8 JSON)",
                       f"{source}:{line}") from None
    try:
        document = json.loads(text)
    except RecursionError:
        raise VlmError("nests JSON too deeply to read", str(source)) from None
    except ValueError:
        return _from_lines(text, str(source))
    return _from_document(document, str(source))


def _from_document(document: Any, source: str) -> tuple[Answer, ...]:
    if isinstance(document, dict) and "replies" in document:
        document = document["replies"]
    elif isinstance(document, dict):
        document = [document]  # a recording of a single call
    if not isinstance(document, list):
        raise VlmError('expected {"replies": [...]}, a list of replies or JSON Lines records', source)
    return tuple(_answer(item, f"{source}: replies[{i}]") for i, item in enumerate(document))


def _from_lines(text: str, source: str) -> tuple[Answer, ...]:
    lines = text.split("\n")
    answers = []
    for number, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
        except (ValueError, RecursionError) as exc:
            if number == len(lines):  # no newline after it: cut off while being written
                log.warning("%s:%d: skipping the cut-off last record (the recording run "
                            "stopped while writing it)", source, number)
                break
            raise VlmError(f"not a JSON record: {exc}", f"{source}:{number}") from None
        answers.append(_answer(record, f"{source}:{number}"))
    return tuple(answers)


def _answer(item: Any, where: str) -> Answer:
    if isinstance(item, str):
        return Answer(where, reply=item)
    if not isinstance(item, dict):
        raise VlmError(f"expected a reply string or a record object, found {type(item).__name__}",
                       where)
    fields: dict[str, Any] = {}
    for key in ("prompt_sha256", "image_sha256", "prompt"):
        if key in item:
            value = item[key]
            if not (value is None or isinstance(value, str)):
                raise VlmError(f"{key} must be a string or null", where)
            fields[key] = value
    error = item.get("error")
    if isinstance(item.get("reply"), str):
        return Answer(where, reply=item["reply"], **fields)
    if isinstance(error, dict) and isinstance(error.get("message"), str):
        return Answer(where, error_message=error["message"], error_where=error.get("where"),
                      **fields)
    if isinstance(error, str):
        return Answer(where, error_message=error, **fields)
    raise VlmError('a record needs "reply" (a string) or "error"', where)


def _from_folder(folder: Path) -> tuple[Answer, ...]:
    numbered: dict[int, Path] = {}
    for file in sorted(folder.iterdir()):
        match = _REPLY_FILE.fullmatch(file.name)
        if not match or not file.is_file():
            continue
        number = int(match.group(1))
        if number in numbered:
            raise VlmError(f"{numbered[number].name} and {file.name} both hold reply {number}",
                           str(folder))
        numbered[number] = file
    if not numbered:
        raise VlmError("no reply-1.txt, reply-2.txt, ... files in the folder", str(folder))
    missing = sorted(set(range(1, max(numbered) + 1)) - set(numbered))
    if missing:
        raise VlmError(f"reply {missing[0]} is missing (replies are numbered from 1 with no gap)",
                       str(folder))
    return tuple(_reply_file(numbered[n]) for n in sorted(numbered))


def _reply_file(file: Path) -> Answer:
    try:
        data = read_limited(file)
    except Owl2PddlError as exc:
        raise VlmError(exc.message, exc.where) from None
    text = data.decode("utf-8", errors="replace")
    if "\ufffd" in text and b"\xef\xbf\xbd" not in data:
        log.warning("%s: bytes that are not UTF-8 were replaced by U+FFFD", file)
    return Answer(str(file), reply=text)


def make_backend(**options: Any) -> ReplayBackend:
    """The ``replay`` backend: ``path=`` (required), ``strict=`` (default true)."""
    reject_unknown(options, ("path", "strict"), NAME)
    if not options.get("path"):
        raise VlmError("replay needs path=FILE (a recording, a JSON list of replies, or a "
                       "folder of reply-N.txt)", NAME)
    path = Path(str(options["path"]))
    if not path.exists():
        raise VlmError("no such file or folder", str(path))
    strict = parse_bool(options.get("strict", True), "strict", NAME)
    return ReplayBackend(load_answers(path), str(path), strict=strict)
