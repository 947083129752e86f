"""Where a KB lives: a file, or a SPARQL endpoint; one interface for both.

``open_kb(location)`` picks the backend: an ``http://`` or ``https://`` URL
is a SPARQL 1.1 query endpoint (``sparql.SparqlKB``), anything else a KB
file (``FileKB``, the format following the suffix, as in ``store``).  Both
hold the same triples and apply the same rules (``store`` validates for
both), so a KB imported into either compiles to the same bytes.

``read(kb_id)`` returns a graph in which ``extract`` finds the domain, its
problems and the ids of all stored domains: the whole KB for a file, only
that much for an endpoint.  Writes are all-or-nothing in both: an atomic
file replace, or one update request.

Opening a KB imports nothing heavy (rdflib comes with the first read), so
``lint`` can answer an unchanged file from its cache without rdflib.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import TYPE_CHECKING, Mapping, Optional, Protocol, Sequence, Union

from ..errors import KBError, Owl2PddlError
from ..inputs import DEFAULT_MAX_BYTES, read_limited
from ..timing import timing

if TYPE_CHECKING:  # rdflib is imported where a KB is read: opening one is cheap
    from rdflib import Graph

    from .. import ir

Location = Union[str, "os.PathLike[str]"]


class KnowledgeBase(Protocol):
    """What the driver and the CLI ask of a KB, whatever holds it."""

    location: str  # as the user named it, for messages

    def read(self, kb_id: str) -> "Graph":
        """A graph in which ``extract`` and the gate find domain ``kb_id``
        and its problems as in the whole KB, and the ``o2p:kbId`` of every
        stored domain: the whole KB for a file, only that much for an
        endpoint (``sparql.read_query``).  A KB file that does not exist
        is an error here."""

    def read_all(self) -> "Graph":
        """Every triple of the KB (an empty graph for a file not yet made)."""

    def domains(self) -> list[str]:
        """The stored domain ids, sorted (``extract.list_domains``)."""

    def problems(self, kb_id: str) -> list[str]:
        """The problem names of ``kb_id``, in stored order."""

    def import_domain(self, kb_id: str, domain: "ir.Domain", problems: Sequence["ir.Problem"] = (),
                      description: Optional[str] = None, replace: bool = False,
                      glosses: Optional[Mapping] = None, grounding: Optional[Mapping] = None) -> int:
        """Store ``domain`` and ``problems`` (and ``glosses``) under ``kb_id``
        (``store.import_into`` rules: an id in use is refused unless
        ``replace``); all or nothing.
        Returns the number of triples the KB then holds."""

    def remove_domain(self, kb_id: str) -> None:
        """Delete ``kb_id`` and its problems; all or nothing."""


def is_endpoint(location: Location) -> bool:
    return isinstance(location, str) and location.lower().startswith(("http://", "https://"))


def open_kb(location: Location, *, update: Optional[str] = None,
            timeout: Optional[float] = None,
            max_bytes: int = DEFAULT_MAX_BYTES) -> KnowledgeBase:
    """The KB at ``location``: a SPARQL query endpoint URL, or a file path.

    For an endpoint, ``update`` is the update endpoint (default: derived
    from the query URL, ``sparql.update_url_for``) and ``timeout`` the
    seconds to wait for it (default ``sparql.DEFAULT_TIMEOUT``; a file
    ignores it).  ``max_bytes`` bounds what is read: a file, or an
    endpoint's answer.  A KB opened already (a ``FileKB`` or ``SparqlKB``,
    with its own options) is returned as it is, so that the CLI can open
    one with the user's options and hand it to the driver."""
    if not isinstance(location, (str, os.PathLike)) and hasattr(location, "read_all"):
        if update is not None or timeout is not None:
            raise ValueError("the update endpoint and timeout of an opened KB are its own")
        return location
    if timeout is not None and not timeout > 0:
        raise KBError(f"the KB timeout must be a positive number of seconds, not {timeout}")
    if is_endpoint(location):
        from .sparql import DEFAULT_TIMEOUT, Endpoint, SparqlKB, update_url_for

        endpoint = Endpoint(location, update or update_url_for(location),
                            DEFAULT_TIMEOUT if timeout is None else timeout, max_bytes)
        return SparqlKB(endpoint)
    if update is not None:
        raise KBError("an update endpoint goes with a SPARQL endpoint, not a KB file",
                      file=str(location))
    return FileKB(location, max_bytes)


class FileKB:
    """A KB file: every read loads it whole, every write replaces it
    atomically (``store.load_kb`` / ``store.save_kb``)."""

    def __init__(self, path: Location, max_bytes: int = DEFAULT_MAX_BYTES):
        self.path = Path(path)
        self.location = str(path)
        self.max_bytes = max_bytes

    def data(self) -> bytes:
        """The file's bytes as they are now (what a cached verdict on the
        whole file is keyed by); the file must exist."""
        self._must_exist()
        return read_limited(self.path, self.max_bytes)

    def read(self, kb_id: str) -> "Graph":
        self._must_exist()
        return self.read_all()

    def read_all(self) -> "Graph":
        from . import store

        return store.load_kb(self.path, max_bytes=self.max_bytes)

    def domains(self) -> list[str]:
        from .extract import list_domains

        return list_domains(self.read_all())

    def problems(self, kb_id: str) -> list[str]:
        from .extract import list_problems

        return list_problems(self.read_all(), kb_id)

    def import_domain(self, kb_id: str, domain: "ir.Domain", problems: Sequence["ir.Problem"] = (),
                      description: Optional[str] = None, replace: bool = False,
                      glosses: Optional[Mapping] = None, grounding: Optional[Mapping] = None) -> int:
        from . import store

        with timing("load kb"):
            graph = self.read_all()
        with timing("populate"):
            graph = store.import_into(graph, kb_id, domain, problems, description=description,
                                      replace=replace, glosses=glosses,
                                      grounding=grounding)
        with timing("save kb"):
            store.save_kb(graph, self.path)
        return len(graph)

    def remove_domain(self, kb_id: str) -> None:
        from . import store

        store.save_kb(store.remove_domain(self.read_all(), kb_id), self.path)

    def _must_exist(self) -> None:
        if not self.path.is_file():
            raise Owl2PddlError("no such knowledge base file", self.location)
