"""A real HTTP server on 127.0.0.1 that speaks the two VLM wire formats.

``VlmServer`` (a context manager; fixture ``vlm_server``) listens on a
free port in a background thread and answers

* ``POST /v1/chat/completions`` as an OpenAI-compatible server, and
* ``POST /v1beta/models/{model}:generateContent`` as Gemini,

checking each request the way those servers do (JSON body, required
fields, image parts that are valid base64 data, the key in
``Authorization: Bearer`` or ``x-goog-api-key``) and refusing a bad one
with the vendor's error body.  A wrong key is refused with a message that
echoes the key it received, as hostile as a real server can be.

Answers are scripted: ``server.script(a, b, ...)`` queues them, one per
request; unscripted requests get ``Reply("reply N")``.  Kinds:

``Reply(text)``                 a normal answer in the path's wire format
``Error(status, message, headers)``  the vendor's error body (429 + Retry-After, 500, 401, ...)
``Slow(seconds, then)``         wait, then answer ``then`` (beyond a client's timeout)
``Raw(body, status, content_type, content_length)``  exact bytes: cut-off JSON,
                                HTML, non-UTF-8, a huge body, a lying Content-Length
``Trickle(body, step, interval)``  a body sent a few bytes at a time (slow as a whole)
``Json(doc, status)``           any JSON document (a Gemini block, a refusal)
``Drop()``                      close the connection without answering

``server.requests`` lists every request received (``Seen``), in order, so
tests count retries on the server side.
"""
from __future__ import annotations

import base64
import binascii
import json
import re
import sys
import threading
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any, Iterator, Mapping, Optional, Union

import pytest

GEMINI_PATH = re.compile(r"/v1beta/models/(?P<model>[A-Za-z0-9._-]+):generateContent")
OPENAI_PATH = "/v1/chat/completions"


@dataclass(frozen=True)
class Reply:
    text: Union[str, list]  # a list: OpenAI content parts / Gemini parts, sent as they are
    finish: Optional[str] = None


@dataclass(frozen=True)
class Error:
    status: int
    message: str = "scripted failure"
    headers: Mapping[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Slow:
    seconds: float
    then: Any = None


@dataclass(frozen=True)
class Raw:
    body: bytes
    status: int = 200
    content_type: Optional[str] = "application/json"
    content_length: Optional[int] = -1  # -1: the true length; None: no header (read to close)


@dataclass(frozen=True)
class Trickle:
    """A 200 JSON answer sent ``step`` bytes every ``interval`` seconds:
    each read is quick, the whole answer is not."""

    body: bytes
    step: int = 1
    interval: float = 0.05


@dataclass(frozen=True)
class Json:
    doc: Any
    status: int = 200


@dataclass(frozen=True)
class Drop:
    pass


@dataclass(frozen=True)
class Seen:
    """One request as the server received it."""

    method: str
    path: str
    headers: Mapping[str, str]  # lower-case names
    body: bytes

    @property
    def json(self) -> Any:
        return json.loads(self.body)


class _Refusal(Exception):
    def __init__(self, status: int, message: str, vendor_status: str = "INVALID_ARGUMENT"):
        super().__init__(message)
        self.status, self.message, self.vendor_status = status, message, vendor_status


class _QuietServer(ThreadingHTTPServer):
    daemon_threads = True
    block_on_close = False

    errors: list

    def handle_error(self, request: Any, client_address: Any) -> None:
        """A client that hung up (its timeout, a dropped connection) is part
        of a script; anything else is a bug in the server, kept for the test."""
        error = sys.exc_info()[1]
        if not isinstance(error, (ConnectionError, TimeoutError)):
            self.errors.append(error)


class VlmServer:
    def __init__(self, api_key: Optional[str] = None):
        self.api_key = api_key
        self.requests: list[Seen] = []
        self._script: list[Any] = []
        self._lock = threading.Lock()
        self.stopping = threading.Event()
        self._httpd = _QuietServer(("127.0.0.1", 0), _handler_for(self))
        self._httpd.errors = self.errors = []
        self._thread = threading.Thread(target=self._httpd.serve_forever, args=(0.05,), daemon=True)

    @property
    def base_url(self) -> str:
        host, port = self._httpd.server_address[:2]
        return f"http://{host}:{port}"

    @property
    def openai_url(self) -> str:
        """The ``base_url`` an OpenAI client is given (``.../v1``)."""
        return f"{self.base_url}/v1"

    def script(self, *answers: Any) -> None:
        with self._lock:
            self._script.extend(answers)

    def __enter__(self) -> "VlmServer":
        self._thread.start()
        return self

    def __exit__(self, *exc: Any) -> None:
        self.stopping.set()
        self._httpd.shutdown()
        self._httpd.server_close()
        self._thread.join(timeout=10)

    # --- called from the handler thread ---

    def _take(self, seen: Seen) -> Any:
        with self._lock:
            self.requests.append(seen)
            return self._script.pop(0) if self._script else Reply(f"reply {len(self.requests)}")


def _handler_for(server: VlmServer) -> type:
    class Handler(BaseHTTPRequestHandler):
        protocol_version = "HTTP/1.0"  # one request per connection; a body without length ends at close

        def log_message(self, format: str, *args: Any) -> None:  # quiet
            pass

        def do_GET(self) -> None:
            self._send_json(405, {"error": {"message": "use POST"}})

        def do_POST(self) -> None:
            length = int(self.headers.get("Content-Length") or 0)
            seen = Seen("POST", self.path, {k.lower(): v for k, v in self.headers.items()},
                        self.rfile.read(length))
            answer = server._take(seen)
            gemini = GEMINI_PATH.fullmatch(self.path.split("?")[0])
            try:
                if gemini is None and self.path != OPENAI_PATH:
                    raise _Refusal(404, f"no route for {self.path}", "NOT_FOUND")
                if gemini:
                    _check_gemini(seen, server.api_key)
                else:
                    _check_openai(seen, server.api_key)
                self._answer(answer, bool(gemini))
            except _Refusal as refusal:
                self._error(refusal.status, refusal.message, {}, bool(gemini), refusal.vendor_status)
            except (BrokenPipeError, ConnectionResetError):
                pass  # the client gave up (its timeout): nothing to tell it

        def _answer(self, answer: Any, gemini: bool) -> None:
            while isinstance(answer, Slow):
                server.stopping.wait(answer.seconds)
                answer = answer.then if answer.then is not None else Reply("late reply")
            if isinstance(answer, Reply):
                self._send_json(200, _gemini_reply(answer) if gemini else _openai_reply(answer))
            elif isinstance(answer, Error):
                self._error(answer.status, answer.message, answer.headers, gemini)
            elif isinstance(answer, Json):
                self._send_json(answer.status, answer.doc)
            elif isinstance(answer, Raw):
                self._send(answer.status, answer.body, answer.content_type, answer.content_length)
            elif isinstance(answer, Trickle):
                self._send(200, b"", "application/json", len(answer.body))
                for start in range(0, len(answer.body), answer.step):
                    if server.stopping.wait(answer.interval):
                        return
                    self.wfile.write(answer.body[start:start + answer.step])
                    self.wfile.flush()
            elif isinstance(answer, Drop):
                self.close_connection = True
                self.connection.shutdown(2)
            else:
                raise TypeError(f"not a scripted answer: {answer!r}")

        def _error(self, status: int, message: str, headers: Mapping[str, str], gemini: bool,
                   vendor_status: str = "UNAVAILABLE") -> None:
            if gemini:
                doc = {"error": {"code": status, "message": message, "status": vendor_status}}
            else:
                doc = {"error": {"message": message, "type": "invalid_request_error",
                                 "param": None, "code": None}}
            self._send_json(status, doc, headers)

        def _send_json(self, status: int, doc: Any, headers: Mapping[str, str] = {}) -> None:
            self._send(status, json.dumps(doc).encode("utf-8"), "application/json", -1, headers)

        def _send(self, status: int, body: bytes, content_type: Optional[str],
                  content_length: Optional[int], headers: Mapping[str, str] = {}) -> None:
            self.send_response(status)
            if content_type is not None:
                self.send_header("Content-Type", content_type)
            if content_length is not None:
                self.send_header("Content-Length", str(len(body) if content_length < 0
                                                       else content_length))
            for name, value in headers.items():
                self.send_header(name, value)
            self.end_headers()
            self.wfile.write(body)
            self.wfile.flush()

    return Handler


# --- the two wire formats ---

def _openai_reply(reply: Reply) -> dict:
    return {"id": "chatcmpl-test", "object": "chat.completion", "created": 0, "model": "test",
            "choices": [{"index": 0, "finish_reason": reply.finish or "stop",
                         "message": {"role": "assistant", "content": reply.text}}],
            "usage": {"prompt_tokens": 1, "completion_tokens": 1, "total_tokens": 2}}


def _gemini_reply(reply: Reply) -> dict:
    parts = reply.text if isinstance(reply.text, list) else [{"text": reply.text}]
    return {"candidates": [{"content": {"role": "model", "parts": parts}, "index": 0,
                            "finishReason": reply.finish or "STOP"}],
            "usageMetadata": {"promptTokenCount": 1, "candidatesTokenCount": 1}}


def _body(seen: Seen) -> dict:
    if not seen.headers.get("content-type", "").startswith("application/json"):
        raise _Refusal(400, "Content-Type must be application/json")
    try:
        doc = json.loads(seen.body)
    except ValueError as exc:
        raise _Refusal(400, f"We could not parse the JSON body of your request: {exc}")
    if not isinstance(doc, dict):
        raise _Refusal(400, "the body must be a JSON object")
    return doc


def _b64(data: Any, where: str) -> bytes:
    try:
        return base64.b64decode(data, validate=True)
    except (binascii.Error, TypeError, ValueError):
        raise _Refusal(400, f"{where}: invalid base64 data")


def _check_openai(seen: Seen, key: Optional[str]) -> None:
    if key is not None:
        got = seen.headers.get("authorization", "")
        if got != f"Bearer {key}":
            raise _Refusal(401, f"Incorrect API key provided: {got.removeprefix('Bearer ')}. You "
                                "can find your API key at https://platform.openai.com/account/api-keys.")
    doc = _body(seen)
    if not isinstance(doc.get("model"), str) or not doc["model"]:
        raise _Refusal(400, "you must provide a model parameter")
    messages = doc.get("messages")
    if not isinstance(messages, list) or not messages:
        raise _Refusal(400, "'messages' must be a non-empty array")
    for i, message in enumerate(messages):
        content = message.get("content") if isinstance(message, dict) else None
        if not isinstance(message, dict) or message.get("role") not in ("system", "user", "assistant"):
            raise _Refusal(400, f"messages[{i}]: invalid role")
        if isinstance(content, str):
            continue
        if not isinstance(content, list):
            raise _Refusal(400, f"messages[{i}].content must be a string or an array")
        for j, part in enumerate(content):
            kind = part.get("type") if isinstance(part, dict) else None
            if kind == "text" and isinstance(part.get("text"), str):
                continue
            url = (part.get("image_url") or {}).get("url", "") if kind == "image_url" else ""
            match = re.fullmatch(r"data:(image/[a-z+.-]+);base64,(.+)", url, re.S)
            if not match:
                raise _Refusal(400, f"messages[{i}].content[{j}]: expected a text part or an "
                                    "image_url part with a data URL")
            _b64(match.group(2), f"messages[{i}].content[{j}]")


def _check_gemini(seen: Seen, key: Optional[str]) -> None:
    if key is not None:
        got = seen.headers.get("x-goog-api-key", "")
        if got != key:
            raise _Refusal(400, f"API key not valid. Please pass a valid API key. (got {got!r})",
                           "INVALID_ARGUMENT")
    doc = _body(seen)
    contents = doc.get("contents")
    if not isinstance(contents, list) or not contents:
        raise _Refusal(400, "* GenerateContentRequest.contents: contents is not specified")
    for i, content in enumerate(contents):
        parts = content.get("parts") if isinstance(content, dict) else None
        if not isinstance(parts, list) or not parts:
            raise _Refusal(400, f"contents[{i}].parts must not be empty")
        for j, part in enumerate(parts):
            inline = (part.get("inline_data") or part.get("inlineData")) if isinstance(part, dict) else None
            if isinstance(part, dict) and isinstance(part.get("text"), str):
                continue
            mime = inline.get("mime_type") or inline.get("mimeType") if isinstance(inline, dict) else None
            if not mime:
                raise _Refusal(400, f"contents[{i}].parts[{j}]: expected text or inline_data")
            _b64(inline.get("data"), f"contents[{i}].parts[{j}].inline_data")


@pytest.fixture
def vlm_server() -> Iterator[VlmServer]:
    with VlmServer() as server:
        yield server
    assert not server.errors, f"the test server failed: {server.errors!r}"
