"""``gemini``: Google's native ``generateContent`` REST API.

One POST to ``{base_url}/{api_version}/models/{model}:generateContent``
per request, the key in the ``x-goog-api-key`` header (never in the URL,
so it never lands in a proxy's or server's access log).  The request holds
one user turn whose parts are ``{"text": prompt}`` and, with an image,
``{"inline_data": {"mime_type": ..., "data": base64}}``; the reply is the
text of ``candidates[0].content.parts`` (thought parts left out).  A prompt
blocked (``promptFeedback.blockReason``) or an answer stopped by a filter
(``finishReason`` SAFETY, RECITATION, BLOCKLIST, PROHIBITED_CONTENT, SPII,
IMAGE_SAFETY) is a :class:`VlmError` naming the reason; an answer cut at
``MAX_TOKENS`` is returned as it is (the problem checks judge it).

Options (``make_backend(**options)``; strings from ``--vlm-option K=V``),
each falling back to the environment:

=================== ====================================== =========================================
option              environment                            default
=================== ====================================== =========================================
``model``           ``OWL2PDDL_GEMINI_MODEL``,             required (``gemini-2.0-flash`` or
                    ``OWL2PDDL_VLM_MODEL``                 ``models/gemini-2.0-flash``)
``api_key``         ``GEMINI_API_KEY``, ``GOOGLE_API_KEY`` required for Google's own host
``base_url``        ``OWL2PDDL_GEMINI_BASE_URL``           ``https://generativelanguage.googleapis.com``
``api_version``                                            ``v1beta`` (or the end of base_url)
``temperature``                                            ``0`` (reproducible); ``none`` leaves it out
``max_tokens``                                             not sent (``maxOutputTokens``)
``seed``                                                   not sent
``timeout``, ...                                           see :mod:`owl2pddl.vlm.http`
=================== ====================================== =========================================

From Python, ``sleep=`` also takes the function that waits between retries.
"""
from __future__ import annotations

import base64
import re
import time
import urllib.parse
from dataclasses import dataclass, field
from typing import Any, Callable, Optional

from .base import VlmError, VlmRequest
from .http import (CHAT_OPTIONS, OPTION_NAMES, HttpSettings, Secret, chat_options, post_json,
                   public_url, reject_unknown)

NAME = "gemini"
DEFAULT_BASE_URL = "https://generativelanguage.googleapis.com"
STOPPED = frozenset({"SAFETY", "RECITATION", "BLOCKLIST", "PROHIBITED_CONTENT", "SPII",
                     "IMAGE_SAFETY"})
_OPTIONS = CHAT_OPTIONS + ("api_version",) + OPTION_NAMES
_VERSION = re.compile(r"v\d+(alpha|beta)?\d*")


@dataclass(frozen=True)
class GeminiBackend:
    """A generateContent client; stateless, so safe to share."""

    model: str
    api_key: Optional[Secret] = None
    base_url: str = DEFAULT_BASE_URL
    api_version: str = "v1beta"
    temperature: Optional[float] = 0.0
    max_tokens: Optional[int] = None
    seed: Optional[int] = None
    settings: HttpSettings = HttpSettings()
    sleep: Callable[[float], None] = field(default=time.sleep, repr=False, compare=False)
    name: str = NAME

    @property
    def url(self) -> str:
        model = urllib.parse.quote(self.model.removeprefix("models/"), safe="-._~")
        return f"{self.base_url}/{self.api_version}/models/{model}:generateContent"

    def describe(self) -> dict:
        """What a recording keeps about this backend (never the key)."""
        return {"backend": self.name, "base_url": public_url(self.base_url), "model": self.model,
                "temperature": self.temperature, "max_tokens": self.max_tokens, "seed": self.seed}

    def body(self, request: VlmRequest) -> dict:
        """The generateContent request for ``request`` (JSON-ready)."""
        parts: list = [{"text": request.prompt}]
        if request.image is not None:
            parts.append({"inline_data": {"mime_type": request.image_mime,
                                          "data": base64.b64encode(request.image).decode("ascii")}})
        config = {"temperature": self.temperature, "maxOutputTokens": self.max_tokens,
                  "seed": self.seed}
        body: dict = {"contents": [{"role": "user", "parts": parts}]}
        config = {k: v for k, v in config.items() if v is not None}
        if config:
            body["generationConfig"] = config
        return body

    def complete(self, request: VlmRequest) -> str:
        headers = {"x-goog-api-key": self.api_key.reveal()} if self.api_key else {}
        answer = post_json(self.url, self.body(request), headers, self.settings, where=self.name,
                           secrets=(self.api_key,), hint=_hint, sleep=self.sleep)
        return reply_text(answer, f"{self.name} {public_url(self.url)}")


def reply_text(answer: Any, where: str) -> str:
    """The text of ``candidates[0]``; a :class:`VlmError` for a blocked
    prompt, a filtered answer, or an answer without text."""
    if not isinstance(answer, dict):
        raise VlmError("the answer is not a JSON object (not a generateContent answer?)", where)
    feedback = answer.get("promptFeedback")
    if isinstance(feedback, dict) and feedback.get("blockReason"):
        raise VlmError(f"Gemini blocked the prompt: blockReason {feedback['blockReason']}"
                       f"{_ratings(feedback)}", where)
    candidates = answer.get("candidates")
    if not isinstance(candidates, list) or not candidates or not isinstance(candidates[0], dict):
        raise VlmError("the answer has no candidates[0] (not a generateContent answer?)", where)
    candidate = candidates[0]
    finish = candidate.get("finishReason")
    if finish in STOPPED:
        raise VlmError(f"Gemini stopped the answer: finishReason {finish}{_ratings(candidate)}", where)
    content = candidate.get("content")
    parts = content.get("parts") if isinstance(content, dict) else None
    texts = [part["text"] for part in parts or () if isinstance(part, dict)
             and isinstance(part.get("text"), str) and not part.get("thought")]
    if not texts:
        why = f" (finishReason {finish})" if finish else ""
        raise VlmError(f"the answer's candidates[0] holds no text{why}", where)
    return "".join(texts)


def _ratings(holder: dict) -> str:
    """The safety ratings that were not NEGLIGIBLE, as ``; CATEGORY=LEVEL``."""
    ratings = holder.get("safetyRatings")
    flagged = sorted(f"{r.get('category')}={r.get('probability')}" for r in ratings or ()
                     if isinstance(r, dict) and r.get("probability") not in (None, "NEGLIGIBLE"))
    return f" ({', '.join(flagged)})" if flagged else ""


def _hint(status: int) -> str:
    if status in (400, 401, 403):
        return "check the request and api_key= or GEMINI_API_KEY"
    if status == 404:
        return "check model= and base_url="
    return ""


def make_backend(**options: Any) -> GeminiBackend:
    """The ``gemini`` backend from options (see the module docstring)."""
    reject_unknown(options, _OPTIONS, NAME)
    common = chat_options(
        {k: v for k, v in options.items() if k != "api_version"}, NAME,
        model_env="OWL2PDDL_GEMINI_MODEL", base_url_env="OWL2PDDL_GEMINI_BASE_URL",
        default_base_url=DEFAULT_BASE_URL, key_env=("GEMINI_API_KEY", "GOOGLE_API_KEY"),
        no_key="no API key for Gemini: set GEMINI_API_KEY or pass api_key=")
    base_url, version = common.pop("base_url"), str(options.get("api_version") or "v1beta")
    path_end = urllib.parse.urlsplit(base_url).path.rpartition("/")[2]
    if _VERSION.fullmatch(path_end) and "api_version" not in options:
        base_url, version = base_url[: -len(path_end) - 1], path_end  # written as .../v1beta
    if not _VERSION.fullmatch(version):
        raise VlmError(f"option api_version={version!r} is not an API version like v1beta", NAME)
    return GeminiBackend(base_url=base_url, api_version=version, **common)
