"""A knowledge base behind a SPARQL 1.1 endpoint (Oxigraph, Fuseki, GraphDB).

The KB is the endpoint's default graph, holding exactly the triples a KB
file would hold, with the same ownership rule: domain ``kb_id`` owns every
triple whose subject or object is an IRI at or below ``KB_BASE/<kb_id>/``
(``iri.under``).  Everything goes over the SPARQL 1.1 Protocol with the
standard library: queries are POSTed as ``application/sparql-query``,
updates as ``application/sparql-update``.

Reads fetch one domain, by index lookups from its node, not the KB::

    read(id)     CONSTRUCT  every triple about d = KB_BASE/id/domain, its
                            problems, the types it defines, and each node
                            that belongs to d or to one of its problems
                            + (x a plan:PlanningDomain ; o2p:kbId i) for all x

For a KB that owl2pddl wrote, that is every triple the domain owns (the
corpus tests check it), so ``extract``, ``list_domains`` and the gate see
what they would see in the whole file and say the same.  Triples put below
the prefix by hand and tied to nothing are not read (``read_all`` and
lint see them), but removing or replacing the domain deletes them.

Writes are one update request each, which the store applies as one
transaction, so a failed import or removal leaves the KB as it was::

    import(id)   [DELETE what id owns ;]  INSERT DATA { the new triples }
    remove(id)   DELETE what id owns      (a FILTER on IRIs: a full scan)

Validation (ids, problem names, an occupied id without replace) is
``store``'s own, run on a probe graph (at most one triple whose subject id
owns), so both backends refuse the same input with the same words.  Between
the probe and the update another client may write; as with two processes
saving one KB file, the last writer wins.

Every request has a timeout (connecting, and each wait for data), and every
failure is one ``KBError`` naming the URL and the cause: refused, timed
out, or the HTTP status and the first line of the server's answer.
"""
from __future__ import annotations

import http.client
import json
import re
import socket
import urllib.error
import urllib.request
from dataclasses import dataclass
from typing import Iterable, Mapping, Optional, Sequence
from urllib.parse import urlsplit, urlunsplit

from rdflib import BNode, Graph, Literal, URIRef
from rdflib.exceptions import ParserError
from rdflib.plugins.parsers.notation3 import BadSyntax

from .. import __version__
from .. import ir
from .. import vocab as V
from ..errors import KBError
from ..inputs import DEFAULT_MAX_BYTES
from . import store
from .extract import list_domains, list_problems
from .iri import check_kb_id, domain_iri, domain_prefix

DEFAULT_TIMEOUT = 10.0  # seconds: connecting, and each wait for data

_QUERY = "application/sparql-query"
_UPDATE = "application/sparql-update; charset=utf-8"
_JSON = "application/sparql-results+json"
_GRAPH_TYPES = {"application/n-triples": "nt", "text/plain": "nt", "text/turtle": "turtle"}
_ACCEPT_GRAPH = "application/n-triples, text/turtle;q=0.5"


def update_url_for(query_url: str) -> str:
    """The update endpoint that goes with ``query_url``, by the stores'
    conventions: ``.../query`` or ``.../sparql`` -> ``.../update``
    (Oxigraph, Fuseki), ``.../repositories/R`` ->
    ``.../repositories/R/statements`` (GraphDB, RDF4J); anything else (a
    Fuseki dataset URL, which takes both) -> itself."""
    parts = urlsplit(query_url)
    path = parts.path.rstrip("/")
    head, _, last = path.rpartition("/")
    if last in ("query", "sparql"):
        path = f"{head}/update"
    elif head.endswith("/repositories"):
        path = f"{path}/statements"
    else:
        return query_url
    return urlunsplit((parts.scheme, parts.netloc, path, "", ""))


@dataclass(frozen=True)
class Endpoint:
    """The two URLs of one store, and how long to wait for it."""

    query_url: str
    update_url: str
    timeout: float = DEFAULT_TIMEOUT
    max_bytes: int = DEFAULT_MAX_BYTES

    def construct(self, query: str) -> Graph:
        body, content_type = self._post(self.query_url, query, _QUERY, _ACCEPT_GRAPH, "query")
        fmt = _GRAPH_TYPES.get(content_type)
        if fmt is None:
            raise KBError(f"the endpoint answered a CONSTRUCT with '{content_type}', "
                          "expected application/n-triples or text/turtle", file=self.query_url)
        graph = store.new_kb()
        try:
            graph.parse(data=body.decode("utf-8"), format=fmt)
        except (ParserError, BadSyntax, ValueError) as error:
            raise KBError(f"the endpoint's answer is not valid {fmt}: {_first_line(str(error))}",
                          file=self.query_url) from None
        return graph

    def select(self, query: str) -> list[dict]:
        """The solutions of a SELECT, each a dict of variable -> rdflib term."""
        body, _ = self._post(self.query_url, query, _QUERY, _JSON, "query")
        try:
            bindings = json.loads(body)["results"]["bindings"]
            return [{var: _term(value) for var, value in row.items()} for row in bindings]
        except (ValueError, KeyError, TypeError) as error:
            raise KBError(f"the endpoint's answer is not SPARQL JSON results: {error}",
                          file=self.query_url) from None

    def update(self, text: str) -> None:
        self._post(self.update_url, text, _UPDATE, "*/*", "update")

    def _post(self, url: str, text: str, content_type: str, accept: str, what: str):
        """The body and media type of the answer to one POST; any failure is
        a one-line ``KBError`` naming ``url``."""
        request = urllib.request.Request(url, data=text.encode("utf-8"), method="POST", headers={
            "Content-Type": content_type, "Accept": accept,
            "User-Agent": f"owl2pddl/{__version__}"})
        try:
            with urllib.request.urlopen(request, timeout=self.timeout) as response:
                body = response.read(self.max_bytes + 1)
                media = response.headers.get_content_type()
        except urllib.error.HTTPError as error:
            raise KBError(f"the SPARQL endpoint refused the {what}: {_http_failure(error)}",
                          file=url) from None
        except (urllib.error.URLError, OSError, http.client.HTTPException) as error:
            raise KBError(f"cannot {what} the SPARQL endpoint: {self._cause(error)}",
                          file=url) from None
        if len(body) > self.max_bytes:
            raise KBError(f"the answer is over the input limit of {self.max_bytes} bytes "
                          "(raise it with --max-input-bytes)", file=url)
        return body, media

    def _cause(self, error: BaseException) -> str:
        reason = getattr(error, "reason", error)
        if isinstance(reason, (TimeoutError, socket.timeout)):
            return f"no answer within {self.timeout:g} s (timed out)"
        if isinstance(reason, ConnectionRefusedError):
            return "connection refused (is the server running?)"
        if isinstance(reason, socket.gaierror):
            return f"unknown host ({reason.strerror})"
        if isinstance(reason, http.client.RemoteDisconnected):
            return "the server closed the connection without answering"
        if isinstance(reason, OSError) and reason.strerror:
            return reason.strerror
        return _first_line(str(reason)) or type(reason).__name__


def _http_failure(error: urllib.error.HTTPError) -> str:
    try:
        answer = _first_line(error.read(4096).decode("utf-8", "replace"))
    except (OSError, http.client.HTTPException):
        answer = ""
    status = f"HTTP {error.code} {error.reason}".rstrip()
    return f"{status}: {answer}" if answer else status


def _first_line(text: str) -> str:
    lines = [line.strip() for line in text.strip().splitlines() if line.strip()]
    return lines[0][:300] if lines else ""


def _term(value: dict):
    """An rdflib term from a SPARQL JSON results binding."""
    kind, text = value["type"], value["value"]
    if kind == "uri":
        return URIRef(text)
    if kind == "bnode":
        return BNode(text)
    return Literal(text, lang=value.get("xml:lang"), datatype=value.get("datatype"))


# ---------------------------------------------------------------------------
# Query text


def sparql_term(term) -> str:
    """``term`` as SPARQL (and N-Triples) text.  Strings use only the escapes
    both grammars share (control characters as ``\\uXXXX``), so no store's
    reading of ``\\u`` can change them."""
    if isinstance(term, URIRef):
        if _IRI_FORBIDDEN.search(term):
            raise KBError(f"the IRI <{term}> cannot be written in SPARQL")
        return f"<{term}>"
    if isinstance(term, BNode):
        return f"_:b{term}"
    if isinstance(term, Literal):
        quoted = '"' + _STRING_ESCAPE.sub(_escape, str(term)) + '"'
        if term.language:
            return f"{quoted}@{term.language}"
        if term.datatype is not None:
            return f"{quoted}^^{sparql_term(term.datatype)}"
        return quoted
    raise KBError(f"cannot write {term!r} in SPARQL")


_IRI_FORBIDDEN = re.compile(r'[\x00-\x20<>"{}|^`\\]')
_STRING_ESCAPE = re.compile(r'["\\\x00-\x1f\x7f]')
_ESCAPES = {'"': '\\"', "\\": "\\\\", "\n": "\\n", "\r": "\\r", "\t": "\\t",
            "\b": "\\b", "\f": "\\f"}


def _escape(match: re.Match) -> str:
    char = match.group()
    return _ESCAPES.get(char) or f"\\u{ord(char):04X}"


def _owned(var: str, prefix: str) -> str:
    """``iri.under(?var, prefix)`` as a SPARQL expression."""
    base = prefix.rstrip("/")
    return (f"(isIRI({var}) && (STR({var}) = {sparql_term(Literal(base))} || "
            f"STRSTARTS(STR({var}), {sparql_term(Literal(base + '/'))})))")


def _iri(term) -> str:
    return sparql_term(URIRef(term))


_DOMAIN_MARKERS = f"?d a {_iri(V.PlanningDomain)} ; {_iri(V.kbId)} ?id ."


def read_query(kb_id: str) -> str:
    """The triples about domain ``kb_id``, its problems, the types it
    defines and every node that belongs to it or to one of them, and the id
    triples of every domain.  Each part is an index lookup, so the cost
    follows the domain's size, not the store's (a FILTER over the IRIs of
    every triple would scan the store)."""
    node = _iri(domain_iri(check_kb_id(kb_id)))
    in_domain, in_problem = _iri(V.belongsToDomain), _iri(V.belongsToProblem)
    defines, has_problem = _iri(V.definesType), _iri(V.hasProblem)
    return (f"CONSTRUCT {{ ?s ?p ?o . {_DOMAIN_MARKERS} }}\nWHERE {{\n"
            f"  {{ {{ BIND({node} AS ?s) }}\n"
            f"    UNION {{ ?s {in_domain} {node} }}\n"
            f"    UNION {{ {node} {defines} ?s }}\n"
            f"    UNION {{ {node} {has_problem} ?s }}\n"
            f"    UNION {{ {node} {has_problem} ?problem . ?s {in_problem} ?problem }}\n"
            f"    ?s ?p ?o }}\n"
            f"  UNION {{ {_DOMAIN_MARKERS} }}\n}}")


def probe_query(kb_id: str) -> str:
    """One triple whose subject ``kb_id`` owns, if any (``store._occupies``)."""
    prefix = domain_prefix(check_kb_id(kb_id))
    return f"CONSTRUCT {{ ?s ?p ?o }} WHERE {{ ?s ?p ?o FILTER{_owned('?s', prefix)} }} LIMIT 1"


def delete_update(kb_id: str) -> str:
    """Every triple ``kb_id`` owns, deleted (``store._copy(without=...)``)."""
    prefix = domain_prefix(check_kb_id(kb_id))
    return (f"DELETE {{ ?s ?p ?o }} WHERE {{ ?s ?p ?o "
            f"FILTER({_owned('?s', prefix)} || {_owned('?o', prefix)}) }}")


def insert_data(triples: Iterable[tuple]) -> str:
    """``triples`` as one INSERT DATA, one triple a line, sorted."""
    written: dict = {}  # a KB repeats its IRIs and small literals often

    def text(term) -> str:
        found = written.get(term)
        if found is None:
            found = written[term] = sparql_term(term)
        return found

    lines = sorted(f"{text(s)} {text(p)} {text(o)} ." for s, p, o in triples)
    return "INSERT DATA {\n" + "\n".join(lines) + "\n}"


_DOMAINS_QUERY = f"SELECT ?d ?id WHERE {{ {_DOMAIN_MARKERS} }}"
_COUNT_QUERY = "SELECT (COUNT(*) AS ?n) WHERE { ?s ?p ?o }"


# ---------------------------------------------------------------------------
# The backend


class SparqlKB:
    """The ``backend.KnowledgeBase`` of a SPARQL endpoint's default graph."""

    def __init__(self, endpoint: Endpoint):
        self.endpoint = endpoint
        self.location = endpoint.query_url

    def read(self, kb_id: str) -> Graph:
        return self.endpoint.construct(read_query(kb_id))

    def read_all(self) -> Graph:
        return self.endpoint.construct("CONSTRUCT WHERE { ?s ?p ?o }")

    def domains(self) -> list[str]:
        markers = store.new_kb()
        for row in self.endpoint.select(_DOMAINS_QUERY):
            markers.add((row["d"], V.RDF.type, V.PlanningDomain))
            markers.add((row["d"], V.kbId, row["id"]))
        return list_domains(markers)

    def problems(self, kb_id: str) -> list[str]:
        return list_problems(self.read(kb_id), kb_id)

    def import_domain(self, kb_id: str, domain: ir.Domain, problems: Sequence[ir.Problem] = (),
                      description: Optional[str] = None, replace: bool = False,
                      glosses: Optional[Mapping] = None, grounding: Optional[Mapping] = None) -> int:
        probe = self.endpoint.construct(probe_query(kb_id))
        new = store.import_into(probe, kb_id, domain, problems, description=description,
                                replace=replace, glosses=glosses,
                                      grounding=grounding)
        steps = [delete_update(kb_id)] if len(probe) else []
        self.endpoint.update(" ;\n".join(steps + [insert_data(new)]))
        return self.size()

    def remove_domain(self, kb_id: str) -> None:
        store.remove_domain(self.endpoint.construct(probe_query(kb_id)), kb_id)
        self.endpoint.update(delete_update(kb_id))

    def size(self) -> int:
        """How many triples the KB holds."""
        rows = self.endpoint.select(_COUNT_QUERY)
        return int(rows[0]["n"]) if rows else 0
