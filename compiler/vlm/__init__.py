"""VLM backends: prompt text + image -> reply text, behind one interface.

Built in: ``openai`` (any OpenAI-compatible chat-completions endpoint),
``gemini`` (Google's generateContent REST API), ``replay`` (answers from a
recorded file) and ``offline`` (no model at all: perception + geometry +
a controlled-language goal parser; a baseline).  Others plug in through the
entry-point group ``owl2pddl.vlm``; see :mod:`owl2pddl.vlm.base`.
"""
from .base import VlmBackend, VlmError, VlmRequest, available_backends, load_backend

__all__ = ["VlmBackend", "VlmError", "VlmRequest", "available_backends", "load_backend"]
