"""The one HTTP client of the remote VLM backends (standard library only).

``post_json`` sends one JSON request and returns the decoded JSON answer,
or raises :class:`VlmError` with one line that names the endpoint, the
HTTP status and the server's own error message.  What it guarantees:

* **Time bounds.**  ``timeout`` seconds for the connection and for each
  read, and an attempt whose answer is still arriving ``timeout`` seconds
  after it was sent is cut off (a server trickling bytes cannot hold a run).
* **Bounded retries, deterministic waits.**  Connection errors, timeouts,
  a body cut short, HTTP 408, 429 and 5xx are tried again, at most
  ``max_retries`` times.  The wait before retry *n* (0-based) is
  ``min(backoff_max, backoff_base * 2**n)``: no jitter, so a run's
  schedule is reproducible.  On 429 and 503 a ``Retry-After`` header
  (seconds or an HTTP date) replaces that wait; one longer than
  ``max_wait`` is not sat out but reported at once.
* **Clear refusals.**  Any other status (401, 400, 404, a redirect, ...)
  is not retried: the error says the status, the server's message and
  what to check.
* **Bounded, decoded bodies.**  An answer over ``max_response_bytes``
  (8 MiB by default) is refused; bytes that are not UTF-8 become U+FFFD,
  never a crash; a 2xx answer that is not JSON, or is cut-off JSON, is a
  :class:`VlmError`.
* **Secrets stay secret.**  A key travels only in request headers.  Every
  message this module writes (errors, log lines) is scrubbed of the
  secrets the caller names, including a key that a server echoes back in
  its error body; URLs are shown without user info or query string.
  Redirects are refused, so a key is never forwarded to another host.

Options (strings, shared by the HTTP backends): ``timeout`` (seconds, 60),
``max_retries`` (2), ``backoff_base`` (1 s), ``backoff_max`` (30 s),
``max_wait`` (120 s), ``max_response_bytes`` (8388608).

Logging: logger ``owl2pddl.vlm.http``, one debug line per attempt and one
warning per retry; headers and bodies are never logged.
"""
from __future__ import annotations

import email.utils
import http.client
import json
import logging
import math
import time
import urllib.error
import urllib.parse
import urllib.request
from dataclasses import dataclass
from datetime import datetime, timezone
from typing import Any, Callable, Iterable, Mapping, MutableMapping, Optional

from .base import VlmError

log = logging.getLogger(__name__)

MIB = 2**20
RETRY_STATUSES = frozenset({408, 429}) | frozenset(range(500, 600))
RETRY_AFTER_STATUSES = frozenset({429, 503})
_CHUNK = 64 * 1024


class Secret:
    """A credential that never shows itself: ``repr``/``str`` give ``***``.
    Only :meth:`reveal` (called where a header is built) gives the value."""

    __slots__ = ("_value",)

    def __init__(self, value: str):
        self._value = value

    def reveal(self) -> str:
        return self._value

    def __repr__(self) -> str:
        return "'***'"

    __str__ = __repr__

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Secret) and other._value == self._value

    def __hash__(self) -> int:
        return hash(("Secret", self._value))


@dataclass(frozen=True)
class HttpSettings:
    """How patient the client is; all from backend options (strings)."""

    timeout: float = 60.0
    max_retries: int = 2
    backoff_base: float = 1.0
    backoff_max: float = 30.0
    max_wait: float = 120.0
    max_response_bytes: int = 8 * MIB

    def backoff(self, retry: int) -> float:
        """The wait before retry number ``retry`` (0-based), when the
        server does not say how long to wait."""
        return min(self.backoff_max, self.backoff_base * (2.0 ** retry))


OPTION_NAMES = ("timeout", "max_retries", "backoff_base", "backoff_max", "max_wait",
                "max_response_bytes")


def take_settings(options: MutableMapping[str, Any], where: str) -> HttpSettings:
    """Pop the HTTP options out of ``options`` into :class:`HttpSettings`."""
    d = HttpSettings()
    return HttpSettings(
        timeout=parse_float(options.pop("timeout", d.timeout), "timeout", where, positive=True),
        max_retries=parse_int(options.pop("max_retries", d.max_retries), "max_retries", where),
        backoff_base=parse_float(options.pop("backoff_base", d.backoff_base), "backoff_base", where),
        backoff_max=parse_float(options.pop("backoff_max", d.backoff_max), "backoff_max", where),
        max_wait=parse_float(options.pop("max_wait", d.max_wait), "max_wait", where),
        max_response_bytes=parse_int(options.pop("max_response_bytes", d.max_response_bytes),
                                     "max_response_bytes", where, positive=True))


# --- option parsing (options arrive as strings from --vlm-option KEY=VALUE) ---

#: The options every chat backend takes besides the HTTP ones.
CHAT_OPTIONS = ("model", "base_url", "api_key", "temperature", "max_tokens", "seed", "sleep")


def chat_options(options: Mapping[str, Any], where: str, *, model_env: str,
                 base_url_env: str, default_base_url: str, key_env: Iterable[str],
                 no_key: str) -> dict[str, Any]:
    """The options a chat backend shares, read and checked: ``model``
    (option, ``model_env``, then ``OWL2PDDL_VLM_MODEL``), ``base_url``
    (option, ``base_url_env``, then ``default_base_url``), ``api_key``
    (option, then the first of ``key_env`` set; required only for the
    vendor's own URL, where ``no_key`` is the error), the sampling options
    and the HTTP settings.  Keyword arguments for the backend's class."""
    import os

    options = dict(options)
    settings = take_settings(options, where)
    model = options.get("model") or os.environ.get(model_env) or os.environ.get("OWL2PDDL_VLM_MODEL")
    if not model:
        raise VlmError("no model named: pass model=NAME (--vlm-option model=NAME) or set "
                       "OWL2PDDL_VLM_MODEL", where)
    base_url = check_base_url(options.get("base_url") or os.environ.get(base_url_env)
                              or default_base_url, "base_url", where)
    key = options.get("api_key") or next((os.environ[k] for k in key_env if os.environ.get(k)), None)
    if key is None and base_url == default_base_url:
        raise VlmError(no_key, where)
    sleep = options.get("sleep")
    return {
        "model": str(model), "base_url": base_url, "api_key": Secret(str(key)) if key else None,
        "temperature": parse_optional(options.get("temperature", 0.0), parse_float, "temperature", where),
        "max_tokens": parse_optional(options.get("max_tokens"), parse_int, "max_tokens", where),
        "seed": parse_optional(options.get("seed"), parse_int, "seed", where),
        "settings": settings, "sleep": sleep if sleep is not None else time.sleep}


def parse_float(value: Any, name: str, where: str, positive: bool = False) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise VlmError(f"option {name}={value!r} is not a number", where) from None
    if not math.isfinite(number) or number < 0 or (positive and number == 0):
        raise VlmError(f"option {name}={value!r} must be a {'positive' if positive else 'non-negative'} "
                       "finite number", where)
    return number


def parse_int(value: Any, name: str, where: str, positive: bool = False) -> int:
    try:
        number = int(str(value).strip()) if not isinstance(value, int) else value
    except ValueError:
        raise VlmError(f"option {name}={value!r} is not a whole number", where) from None
    if number < 0 or (positive and number == 0):
        raise VlmError(f"option {name}={value!r} must be {'positive' if positive else 'non-negative'}",
                       where)
    return number


def parse_bool(value: Any, name: str, where: str) -> bool:
    if isinstance(value, bool):
        return value
    text = str(value).strip().lower()
    if text in ("1", "true", "yes", "on"):
        return True
    if text in ("0", "false", "no", "off"):
        return False
    raise VlmError(f"option {name}={value!r} is not true or false", where)


def parse_optional(value: Any, parse: Callable[[Any, str, str], Any], name: str, where: str) -> Any:
    """``None`` for an absent option or one written ``none``; else ``parse(value)``."""
    if value is None or (isinstance(value, str) and value.strip().lower() in ("", "none", "null")):
        return None
    return parse(value, name, where)


def reject_unknown(options: Mapping[str, Any], known: Iterable[str], where: str) -> None:
    """Refuse options the backend does not know (a typo must not pass silently)."""
    unknown = sorted(set(options) - set(known))
    if unknown:
        raise VlmError(f"unknown option(s) {', '.join(unknown)} (known: {', '.join(sorted(known))})",
                       where)


# --- text hygiene ---

def scrub(text: str, secrets: Iterable[Optional[Secret]]) -> str:
    """``text`` with every secret's value replaced by ``***``."""
    for secret in secrets:
        if secret is not None and secret.reveal():
            text = text.replace(secret.reveal(), "***")
    return text


def public_url(url: str) -> str:
    """``url`` without user info, query or fragment: safe to show and log."""
    parts = urllib.parse.urlsplit(url)
    host = parts.hostname or ""
    if parts.port:
        host = f"{host}:{parts.port}"
    return urllib.parse.urlunsplit((parts.scheme, host, parts.path, "", ""))


def check_base_url(url: str, name: str, where: str) -> str:
    """``url`` without a trailing slash, refused unless it is a plain
    http(s) URL: user info or a query could hold a credential, and a base
    URL is shown in errors and recordings (a key goes in ``api_key=``)."""
    parts = urllib.parse.urlsplit(url.strip())
    if parts.scheme not in ("http", "https") or not parts.hostname:
        raise VlmError(f"option {name}={public_url(url)!r} is not an http:// or https:// URL", where)
    if parts.username is not None or parts.password is not None or parts.query or parts.fragment:
        raise VlmError(f"option {name}={public_url(url)!r} must not carry user info, a query or a "
                       "fragment (pass a key as api_key=)", where)
    return url.strip().rstrip("/")


def canonical_json(doc: Any) -> bytes:
    """The request body: sorted keys, no spaces, ASCII: the same request
    is the same bytes on every run."""
    return json.dumps(doc, sort_keys=True, separators=(",", ":"), ensure_ascii=True).encode("ascii")


def retry_after_seconds(value: Optional[str], now: Optional[datetime] = None) -> Optional[float]:
    """Seconds asked for by a ``Retry-After`` header (delta-seconds or an
    HTTP date); ``None`` if absent or unreadable."""
    if value is None:
        return None
    text = value.strip()
    try:
        seconds = float(text)
    except ValueError:
        try:
            when = email.utils.parsedate_to_datetime(text)
        except (TypeError, ValueError, IndexError):
            return None
        if when.tzinfo is None:
            when = when.replace(tzinfo=timezone.utc)
        seconds = (when - (now or datetime.now(timezone.utc))).total_seconds()
    if not math.isfinite(seconds):
        return None
    return max(0.0, seconds)


def server_message(text: str) -> str:
    """The human message inside an error body: OpenAI's and Gemini's
    ``{"error": {"message": ...}}``, Ollama's ``{"error": "..."}``,
    FastAPI's ``{"detail": ...}``; else the start of the text."""
    try:
        doc = json.loads(text)
    except ValueError:
        doc = None
    if isinstance(doc, list) and doc:
        doc = doc[0]
    if isinstance(doc, dict):
        for key in ("error", "detail", "message"):
            found = doc.get(key)
            if isinstance(found, dict):
                found = found.get("message") or found.get("status") or found
            if found:
                return _short(found if isinstance(found, str) else json.dumps(found, sort_keys=True))
    return _short(text) or "(empty body)"


def _short(text: str, limit: int = 300) -> str:
    text = " ".join(text.split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


# --- the request loop ---

@dataclass(frozen=True)
class _Answer:
    status: int
    reason: str
    headers: Any
    body: bytes


class _Retryable(Exception):
    """An attempt failed in a way worth trying again."""

    def __init__(self, message: str, wait: Optional[float] = None):
        super().__init__(message)
        self.message = message
        self.wait = wait


class _Refused(Exception):
    """An attempt failed in a way that trying again would not mend."""


class _NoRedirect(urllib.request.HTTPRedirectHandler):
    """Redirects are refused: a POST would lose its body, and the key
    header would travel to whatever host the server names."""

    def redirect_request(self, req, fp, code, msg, headers, newurl):
        return None



def post_json(url: str, body: Mapping[str, Any], headers: Mapping[str, str],
              settings: HttpSettings, *, where: str, secrets: Iterable[Optional[Secret]] = (),
              hint: Callable[[int], str] = lambda status: "",
              sleep: Callable[[float], None] = time.sleep) -> Any:
    """POST ``body`` as JSON to ``url``; the decoded JSON answer.

    ``where`` starts every error line (e.g. ``openai``); ``secrets`` are
    scrubbed from every message; ``hint(status)`` adds what to check to a
    refusal; ``sleep`` waits between attempts (tests pass one that records)."""
    secrets = tuple(secrets)
    data = canonical_json(body)
    shown = public_url(url)
    place = scrub(f"{where} {shown}", secrets)
    attempts = settings.max_retries + 1
    for attempt in range(attempts):
        log.debug("%s: attempt %d/%d, %d bytes", place, attempt + 1, attempts, len(data))
        try:
            answer = _attempt(url, data, headers, settings, secrets)
            if answer.status in RETRY_STATUSES:
                raise _Retryable(_status_line(answer, secrets), _asked_wait(answer, place, settings,
                                                                            secrets))
        except _Refused as failure:
            raise VlmError(str(failure), place) from None
        except _Retryable as failure:
            if attempt + 1 == attempts:
                raise VlmError(f"{failure.message} (gave up after {attempts} attempt"
                               f"{'s' if attempts > 1 else ''})", place, transient=True) from None
            wait = settings.backoff(attempt) if failure.wait is None else failure.wait
            log.warning("%s: %s; retry %d/%d in %.2f s", place, failure.message, attempt + 1,
                        settings.max_retries, wait)
            sleep(wait)
            continue
        if not 200 <= answer.status < 300:
            extra = hint(answer.status)
            raise VlmError(_status_line(answer, secrets) + (f" ({extra})" if extra else ""), place)
        return _decode_json(answer, place, secrets)
    raise AssertionError("unreachable: the loop returns or raises")


def _attempt(url: str, data: bytes, headers: Mapping[str, str], settings: HttpSettings,
             secrets: tuple) -> _Answer:
    """One request and its whole answer (any status); ``_Retryable`` for
    failures of the connection; ``_Refused`` for an answer too large."""
    request = urllib.request.Request(url, data=data, method="POST", headers={
        "Content-Type": "application/json", "Accept": "application/json", **headers})
    deadline = time.monotonic() + settings.timeout
    try:
        try:
            opener = urllib.request.build_opener(_NoRedirect)  # per call: reads *_proxy now
            response = opener.open(request, timeout=settings.timeout)
        except urllib.error.HTTPError as refused:
            response = refused  # a status outside 2xx; its body is the server's message
        with response:
            body = _read_capped(response, settings, deadline)
            status = response.status if hasattr(response, "status") else response.code
            return _Answer(status, getattr(response, "reason", "") or "", response.headers, body)
    except _Refused:
        raise
    except (TimeoutError, _Deadline):
        raise _Retryable(f"no answer within timeout={settings.timeout:g} s") from None
    except urllib.error.URLError as exc:
        if isinstance(exc.reason, TimeoutError):
            raise _Retryable(f"no answer within timeout={settings.timeout:g} s") from None
        raise _Retryable(scrub(f"cannot connect: {exc.reason}", secrets)) from None
    except http.client.IncompleteRead as exc:
        raise _Retryable(f"the answer was cut short after {len(exc.partial)} bytes") from None
    except (http.client.HTTPException, OSError) as exc:
        raise _Retryable(scrub(f"connection failed: {type(exc).__name__}: {exc}", secrets)) from None


class _Deadline(Exception):
    pass


def _read_capped(response: Any, settings: HttpSettings, deadline: float) -> bytes:
    cap = settings.max_response_bytes
    declared = response.headers.get("Content-Length")
    if declared and declared.strip().isdigit() and int(declared) > cap:
        raise _Refused(f"the answer is {int(declared)} bytes, over the limit of {cap} bytes "
                       "(option max_response_bytes=)")
    read = getattr(response, "read1", None) or response.read
    chunks, total = [], 0
    while True:
        if time.monotonic() > deadline:
            raise _Deadline()
        chunk = read(_CHUNK)
        if not chunk:
            if declared and declared.strip().isdigit() and total < int(declared):
                raise http.client.IncompleteRead(b"".join(chunks), int(declared) - total)
            return b"".join(chunks)
        total += len(chunk)
        if total > cap:
            raise _Refused(f"the answer is over the limit of {cap} bytes (option max_response_bytes=)")
        chunks.append(chunk)


def _status_line(answer: _Answer, secrets: tuple) -> str:
    message = server_message(answer.body.decode("utf-8", errors="replace"))
    if 300 <= answer.status < 400:
        target = answer.headers.get("Location")
        message = f"redirects to {public_url(target)}; use that address as base_url" if target \
            else "redirect refused"
    reason = f" {answer.reason}" if answer.reason else ""
    return scrub(f"HTTP {answer.status}{reason}: {message}", secrets)


def _asked_wait(answer: _Answer, place: str, settings: HttpSettings, secrets: tuple) -> Optional[float]:
    """The server's ``Retry-After`` on 429/503, if it gave one we can sit out."""
    if answer.status not in RETRY_AFTER_STATUSES:
        return None
    wait = retry_after_seconds(answer.headers.get("Retry-After"))
    if wait is not None and wait > settings.max_wait:
        raise VlmError(f"{_status_line(answer, secrets)}; the server asks to retry after "
                       f"{wait:g} s, longer than max_wait={settings.max_wait:g} s", place,
                       transient=True)
    return wait


def _decode_json(answer: _Answer, place: str, secrets: tuple) -> Any:
    text = answer.body.decode("utf-8", errors="replace")
    kind = (answer.headers.get("Content-Type") or "").split(";")[0].strip().lower()
    if kind and not (kind == "application/json" or kind.endswith("+json")):
        raise VlmError(scrub(f"the answer has content type {kind!r}, not JSON: {_short(text, 120)}",
                             secrets), place)
    try:
        return json.loads(text)
    except ValueError as exc:
        raise VlmError(f"the answer is not valid JSON (cut off?): {exc} in {len(answer.body)} bytes",
                       place) from None
    except RecursionError:
        raise VlmError("the answer nests JSON too deeply to read", place) from None
