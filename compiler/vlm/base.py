"""The one interface every VLM backend implements, and how backends are found.

A backend is any object with a ``name`` and a ``complete(request) -> str``
method.  It is made by a factory registered under the entry-point group
``owl2pddl.vlm``; the factory takes keyword options (strings, from the CLI's
``--vlm-option KEY=VALUE`` or from Python) and returns the backend::

    [project.entry-points."owl2pddl.vlm"]
    mymodel = "mypackage.vlm:make_backend"

A backend raises :class:`VlmError` (an ``Owl2PddlError``: one line, where
and what) when the model cannot be asked, never a bare library exception;
a reply that is wrong is not an error here: the problem checks judge it.

Any backend can be wrapped by :func:`owl2pddl.vlm.recording.record`,
which writes each call's prompt hash and reply to a JSON Lines file that
the ``replay`` backend gives back, so a run can be re-run exactly.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Mapping, Optional, Protocol, runtime_checkable

from ..errors import Owl2PddlError

ENTRY_POINT_GROUP = "owl2pddl.vlm"


class VlmError(Owl2PddlError):
    """The model could not be asked, or did not answer in its wire format.

    ``transient`` marks a failure of the transport that asking again later
    may mend (no answer within the timeout, connection lost, 5xx or 429
    after every retry): the evaluation retries such an item on its next
    run instead of scoring the model 0.  Everything else (a refusal, a 4xx,
    an answer that is not the wire format) is the model's answer."""

    def __init__(self, message: str, where: Optional[str] = None, *, transient: bool = False):
        super().__init__(message, where)
        self.transient = transient


@dataclass(frozen=True)
class VlmRequest:
    """What a backend is asked.

    ``prompt`` and ``image`` (encoded bytes, e.g. PNG, of type
    ``image_mime``) are all that a remote model sees.  ``context`` carries
    structured inputs for backends that do not read text (the offline
    baseline): ``domain`` (IR), ``kb_id``, ``instruction``, ``observation``
    (a :class:`owl2pddl.perceive.Observation`), ``attempt`` (1-based).
    ``context`` is not part of the prompt and never sent anywhere."""

    prompt: str
    image: Optional[bytes] = None
    image_mime: str = "image/png"
    context: Mapping[str, Any] = field(default_factory=dict, compare=False, hash=False)


@runtime_checkable
class VlmBackend(Protocol):
    name: str

    def complete(self, request: VlmRequest) -> str:
        """The model's reply text for ``request``."""


def _entry_points() -> dict[str, Any]:
    from importlib.metadata import entry_points

    return {ep.name: ep for ep in entry_points(group=ENTRY_POINT_GROUP)}


def available_backends() -> tuple[str, ...]:
    """The names of every backend installed, sorted."""
    return tuple(sorted(_entry_points()))


def load_backend(name: str, **options: Any) -> VlmBackend:
    """Make the backend registered as ``name`` with ``options``."""
    eps = _entry_points()
    if name not in eps:
        known = ", ".join(sorted(eps)) or "none"
        raise VlmError(f"no VLM backend named {name!r} is installed (installed: {known})",
                       "--vlm")
    factory: Callable[..., VlmBackend] = eps[name].load()
    return factory(**options)
