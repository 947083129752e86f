"""``openai``: any OpenAI-compatible chat-completions endpoint.

One POST to ``{base_url}/chat/completions`` per request, with nothing but
the fields every compatible server reads (``model``, ``messages``,
``temperature``, and ``max_tokens``/``seed`` when given), so it works with
OpenAI, vLLM, Ollama (``http://localhost:11434/v1``), llama.cpp's server
(``http://localhost:8080/v1``), LM Studio (``http://localhost:1234/v1``)
and Gemini's OpenAI-compatible endpoint
(``https://generativelanguage.googleapis.com/v1beta/openai``).

The prompt is one user message; with an image its content is a text part
and an ``image_url`` part holding a ``data:<mime>;base64,...`` URL.  The
reply is ``choices[0].message.content``, a string or a list of text parts.

Options (``make_backend(**options)``; strings from ``--vlm-option K=V``),
each falling back to the environment:

=================== ======================================= ==========================
option              environment                             default
=================== ======================================= ==========================
``model``           ``OWL2PDDL_OPENAI_MODEL``,              required
                    ``OWL2PDDL_VLM_MODEL``
``base_url``        ``OPENAI_BASE_URL``                     ``https://api.openai.com/v1``
``api_key``         ``OPENAI_API_KEY``                      none (local servers need none;
                                                            required for api.openai.com)
``temperature``                                             ``0`` (reproducible); ``none``
                                                            leaves it out (models that refuse it)
``max_tokens``                                              not sent
``seed``                                                    not sent
``timeout``,                                                see :mod:`owl2pddl.vlm.http`
``max_retries``, ...
=================== ======================================= ==========================

From Python, ``sleep=`` also takes the function that waits between
retries (``time.sleep``; tests pass one that records the waits).

The key is sent only as ``Authorization: Bearer ...``; it never appears in
``repr()``, errors, logs or recordings.
"""
from __future__ import annotations

import base64
import json
import time
from dataclasses import dataclass, field
from typing import Any, Callable, Optional

from .base import VlmError, VlmRequest
from .http import (CHAT_OPTIONS, OPTION_NAMES, HttpSettings, Secret, chat_options, post_json,
                   public_url, reject_unknown, server_message)

NAME = "openai"
DEFAULT_BASE_URL = "https://api.openai.com/v1"
_OPTIONS = CHAT_OPTIONS + OPTION_NAMES


@dataclass(frozen=True)
class OpenAIBackend:
    """A chat-completions client; stateless, so safe to share."""

    model: str
    base_url: str = DEFAULT_BASE_URL
    api_key: Optional[Secret] = None
    temperature: Optional[float] = 0.0
    max_tokens: Optional[int] = None
    seed: Optional[int] = None
    settings: HttpSettings = HttpSettings()
    sleep: Callable[[float], None] = field(default=time.sleep, repr=False, compare=False)
    name: str = NAME

    def describe(self) -> dict:
        """What a recording keeps about this backend (never the key)."""
        return {"backend": self.name, "base_url": public_url(self.base_url), "model": self.model,
                "temperature": self.temperature, "max_tokens": self.max_tokens, "seed": self.seed}

    def body(self, request: VlmRequest) -> dict:
        """The chat-completions request for ``request`` (JSON-ready)."""
        content: Any = request.prompt
        if request.image is not None:
            content = [{"type": "text", "text": request.prompt},
                       {"type": "image_url", "image_url": {"url": data_url(request)}}]
        body: dict = {"model": self.model, "messages": [{"role": "user", "content": content}]}
        optional = {"temperature": self.temperature, "max_tokens": self.max_tokens, "seed": self.seed}
        body.update({k: v for k, v in optional.items() if v is not None})
        return body

    def complete(self, request: VlmRequest) -> str:
        headers = {"Authorization": f"Bearer {self.api_key.reveal()}"} if self.api_key else {}
        url = f"{self.base_url}/chat/completions"
        answer = post_json(url, self.body(request), headers, self.settings, where=self.name,
                           secrets=(self.api_key,), hint=_hint, sleep=self.sleep)
        return reply_text(answer, f"{self.name} {public_url(url)}")


def data_url(request: VlmRequest) -> str:
    return f"data:{request.image_mime};base64,{base64.b64encode(request.image).decode('ascii')}"


def reply_text(answer: Any, where: str) -> str:
    """``choices[0].message.content`` as one string; a :class:`VlmError`
    when the answer holds no reply (a refusal, a filter, an error body)."""
    if isinstance(answer, dict) and "error" in answer and not answer.get("choices"):
        raise VlmError(f"the server answered with an error: {server_message(json.dumps(answer))}", where)
    choices = answer.get("choices") if isinstance(answer, dict) else None
    if not isinstance(choices, list) or not choices or not isinstance(choices[0], dict):
        raise VlmError("the answer has no choices[0] (not a chat-completions answer?)", where)
    choice = choices[0]
    message = choice.get("message")
    if not isinstance(message, dict):
        raise VlmError("the answer's choices[0] has no message", where)
    if message.get("refusal"):
        raise VlmError(f"the model refused: {' '.join(str(message['refusal']).split())[:300]}", where)
    content = message.get("content")
    if isinstance(content, str):
        return content
    if isinstance(content, list):
        texts = [part.get("text") for part in content
                 if isinstance(part, dict) and part.get("type", "text") == "text"]
        if all(isinstance(t, str) for t in texts) and texts:
            return "".join(texts)
    finish = choice.get("finish_reason")
    why = f" (finish_reason {finish})" if finish else ""
    raise VlmError(f"the answer's choices[0].message holds no text content{why}", where)


def _hint(status: int) -> str:
    if status in (401, 403):
        return "check api_key= or OPENAI_API_KEY"
    if status == 404:
        return "check base_url= (it ends before /chat/completions, e.g. .../v1) and model="
    return ""


def make_backend(**options: Any) -> OpenAIBackend:
    """The ``openai`` backend from options (see the module docstring)."""
    reject_unknown(options, _OPTIONS, NAME)
    return OpenAIBackend(**chat_options(
        options, NAME, model_env="OWL2PDDL_OPENAI_MODEL", base_url_env="OPENAI_BASE_URL",
        default_base_url=DEFAULT_BASE_URL, key_env=("OPENAI_API_KEY",),
        no_key="no API key for api.openai.com: set OPENAI_API_KEY or pass api_key="))
