"""Knowledge-base files: one RDF file holding any number of domains and
problems.

The format follows the suffix: ``.ttl`` Turtle (the default for new KBs),
``.nt`` N-Triples, ``.rdf``/``.owl``/``.xml`` RDF/XML.  Saving is atomic (a
temporary file in the same directory, fsync, ``os.replace``: a failure at
any point leaves the old file as it was) and deterministic (the same graph
gives the same bytes in every format; see ``turtle``).

Every function returns a new graph and leaves its input untouched.  A
domain stored under ``kb_id`` owns every triple whose subject or object lies
below ``KB_BASE/<kb_id>/``, its problems included, which is what removing or
replacing it deletes.
"""
from __future__ import annotations

import itertools
import os
from pathlib import Path
from typing import Iterable, Mapping, Optional, Union
from xml.sax import SAXParseException

from rdflib import Graph, Literal, URIRef
from rdflib.exceptions import ParserError
from rdflib.plugins.parsers.notation3 import BadSyntax

from .. import ir
from .. import vocab as V
from ..errors import KBError
from ..fsutil import atomic_write_bytes
from ..inputs import DEFAULT_MAX_BYTES, check_xml_entities, read_limited
from .extract import list_problems
from .glosses import gloss_triples
from .grounding import grounding_triples
from .index import GraphIndex
from .iri import check_kb_id, domain_iri, domain_prefix, problem_iri, under
from .populate import domain_triples, problem_triples
from .turtle import canonical_labels, serialize_turtle, sorted_ntriples

PathLike = Union[str, "os.PathLike[str]"]

FORMATS = {".ttl": "turtle", ".nt": "nt", ".rdf": "xml", ".owl": "xml", ".xml": "xml"}


def kb_format(path: PathLike) -> str:
    """The rdflib format name for a KB file, from its suffix."""
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise KBError(f"unknown KB file type '{suffix}': expected one of "
                      f"{', '.join(FORMATS)}", file=str(path))
    return FORMATS[suffix]


def new_kb() -> Graph:
    """An empty KB graph with the owl2pddl prefixes bound."""
    graph = Graph()
    for prefix, namespace in V.PREFIXES.items():
        graph.bind(prefix, namespace)
    return graph


def load_kb(path: PathLike, *, max_bytes: int = DEFAULT_MAX_BYTES) -> Graph:
    """The graph stored at ``path``; an empty KB if there is no such file.
    Files over ``max_bytes`` and unsafe RDF/XML (external or nested
    entities) are refused before parsing (see ``owl2pddl.inputs``)."""
    path = Path(path)
    fmt = kb_format(path)
    graph = new_kb()
    if not path.exists():
        return graph
    data = read_limited(path, max_bytes)
    if fmt == "xml":
        check_xml_entities(data, str(path), max_bytes)
    try:
        graph.parse(data=data, format=fmt, publicID=path.resolve().as_uri())
    except BadSyntax as error:
        raise KBError(f"syntax error: {error._why}", file=f"{path}:{error.lines + 1}") from None
    except SAXParseException as error:
        raise KBError(f"syntax error: {error.getMessage()}",
                      file=f"{path}:{error.getLineNumber()}:{error.getColumnNumber()}") from None
    except ParserError as error:
        raise KBError(f"syntax error: {error}", file=_locate(path, str(error))) from None
    except (ValueError, UnicodeDecodeError) as error:
        raise KBError(f"cannot read the KB: {error}", file=str(path)) from None
    return graph


def _locate(path: Path, message: str) -> str:
    """``path:line`` of the line an N-Triples message quotes, if found."""
    quoted = message.partition(": ")[2].strip()
    if quoted:
        with open(path, encoding="utf-8", errors="replace") as lines:
            for number, line in enumerate(lines, 1):
                if quoted in line:
                    return f"{path}:{number}"
    return str(path)


def serialize_kb(graph: Graph, fmt: str = "turtle") -> bytes:
    """``graph`` in ``fmt`` (an rdflib format name of ``FORMATS``), the same
    bytes for the same graph."""
    if fmt == "turtle":
        return serialize_turtle(graph)
    if fmt == "nt":
        return sorted_ntriples(graph)
    if fmt == "xml":
        ordered = new_kb()  # rdflib writes in insertion order: make it canonical
        ordered.addN((s, p, o, ordered) for s, p, o in sorted(canonical_labels(graph)))
        return ordered.serialize(format="xml", encoding="utf-8")
    raise KBError(f"unknown KB format '{fmt}'")


def save_kb(graph: Graph, path: PathLike) -> None:
    """Write ``graph`` to ``path`` atomically, in the format of its suffix,
    creating the folder if needed.  An OS failure is a ``KBError``; the old
    file, if any, is then as it was and no temporary file is left."""
    path = Path(path)
    data = serialize_kb(graph, kb_format(path))
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write_bytes(path, data)
    except OSError as error:
        raise KBError(f"cannot write the KB: {error.strerror or error}", file=str(path)) from None


# ---------------------------------------------------------------------------
# Editing a KB


def holds_domain(graph: Graph, kb_id: str) -> bool:
    return (domain_iri(kb_id), V.RDF.type, V.PlanningDomain) in graph


def import_into(graph: Graph, kb_id: str, domain: ir.Domain,
                problems: Iterable[ir.Problem] = (), description: Optional[str] = None,
                replace: bool = False, glosses: Optional[Mapping] = None,
                grounding: Optional[Mapping] = None) -> Graph:
    """A new graph: ``graph`` plus ``domain`` and ``problems`` under
    ``kb_id``, with ``glosses`` (``{kind: {name: text}}``) as rdfs:comment
    and ``grounding`` (``{predicate: relation}``, see ``kb.grounding``) as
    o2p:groundedBy.
    An id already in use is refused unless ``replace``, which first removes
    the old domain with all its problems."""
    check_kb_id(kb_id)
    problems = tuple(problems)
    _check_unique([p.name for p in problems], kb_id)
    occupied = _occupies(graph, domain_prefix(kb_id))
    if occupied and not replace:
        raise KBError(f"the KB already holds a domain with id '{kb_id}'; "
                      "--replace would overwrite it and its problems")
    triples = domain_triples(domain, kb_id, description)
    for position, problem in enumerate(problems):
        triples += problem_triples(problem, kb_id)
        triples.append((problem_iri(kb_id, problem.name), V.hasPosition, Literal(position)))
    out = _copy(graph, without=domain_prefix(kb_id) if occupied else None, extra=triples)
    for triple in gloss_triples(out, kb_id, glosses or {}):
        out.add(triple)
    for triple in grounding_triples(out, kb_id, grounding or {}):
        out.add(triple)
    return out


def import_problem(graph: Graph, kb_id: str, problem: ir.Problem, replace: bool = False) -> Graph:
    """A new graph: ``graph`` plus ``problem`` for the stored domain
    ``kb_id``, after its other problems (or in the place of the one with
    its name, if ``replace``)."""
    check_kb_id(kb_id)
    if not holds_domain(graph, kb_id):
        raise KBError(f"no domain with id '{kb_id}' in the KB to add problem '{problem.name}' to")
    index = GraphIndex(graph)
    names = list_problems(index, kb_id)
    clash = [n for n in names if n.lower() == problem.name.lower()]
    if clash and not replace:
        raise KBError(f"domain '{kb_id}' already has a problem named '{clash[0]}'; "
                      "--replace would overwrite it")
    node = problem_iri(kb_id, problem.name)
    old = index.objects(node, V.hasPosition)
    position = old[0] if old else Literal(1 + max(
        (p.value for n in names for p in index.objects(problem_iri(kb_id, n), V.hasPosition)),
        default=-1))
    triples = problem_triples(problem, kb_id) + [(node, V.hasPosition, position)]
    return _copy(graph, without=str(node) if clash else None, extra=triples)


def remove_domain(graph: Graph, kb_id: str) -> Graph:
    """A new graph without domain ``kb_id`` and its problems."""
    check_kb_id(kb_id)
    if not _occupies(graph, domain_prefix(kb_id)):
        raise KBError(f"no domain with id '{kb_id}' in the KB")
    return _copy(graph, without=domain_prefix(kb_id))


def remove_problem(graph: Graph, kb_id: str, name: str) -> Graph:
    """A new graph without problem ``name`` (case-insensitive) of ``kb_id``."""
    check_kb_id(kb_id)
    if not holds_domain(graph, kb_id):
        raise KBError(f"no domain with id '{kb_id}' in the KB")
    if name.lower() not in [n.lower() for n in list_problems(graph, kb_id)]:
        raise KBError(f"domain '{kb_id}' has no problem named '{name}'")
    return _copy(graph, without=str(problem_iri(kb_id, name)))


def _check_unique(names, kb_id: str) -> None:
    seen: dict[str, str] = {}
    for name in names:
        if name.lower() in seen:
            raise KBError(f"two problems for '{kb_id}' are named '{seen[name.lower()]}' "
                          f"and '{name}'; a KB finds a problem by its name")
        seen[name.lower()] = name


def _occupies(graph: Graph, prefix: str) -> bool:
    return any(isinstance(s, URIRef) and under(s, prefix) for s in graph.subjects(unique=True))


def _copy(graph: Graph, without: Optional[str] = None, extra=()) -> Graph:
    """A copy of ``graph`` less every triple touching an IRI at or below
    ``without``, plus the triples ``extra``."""
    def kept(term) -> bool:
        return not (isinstance(term, URIRef) and under(term, without))

    triples = graph if without is None else (t for t in graph if kept(t[0]) and kept(t[2]))
    result = new_kb()
    result.addN((s, p, o, result) for s, p, o in itertools.chain(triples, extra))
    return result
