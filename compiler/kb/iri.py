"""The IRI scheme of knowledge-base individuals.

Every individual of the domain stored under ``kb_id`` lives below the prefix
``KB_BASE + kb_id + "/"``; a problem's individuals live below its own IRI.
An IRI is a function of the kb id and the structural path to the node, never
random::

    bw/domain                          the plan:PlanningDomain
    bw/type/block                      the OWL class of PDDL type "block"
    bw/action/stack                    an action; .../param/x its parameter ?x
    bw/action/stack/precondition       its plan:ActionPrecondition section
    bw/action/stack/pre                the root formula; .../pre/1/0 the
                                       first child of its second child
    bw/action/stack/pre/1/arg/0        an argument node
    bw/problem/p1/object/a             an object of problem p1
    bw/problem/p1/init/17              its 18th initial fact

A path segment is the lower-cased PDDL name (PDDL names are
case-insensitive) with every character outside ``[a-z0-9_-]`` percent-encoded
as UTF-8, so segments are injective on lower-cased names and never contain
``~``.  Where one scope holds the same lower-cased name twice (invalid PDDL,
but representable in the IR) the later ones get ``~2``, ``~3``, ...
(``LocalNames``), which no encoded name can collide with.
"""
from __future__ import annotations

import re

from rdflib import URIRef

from ..errors import KBError
from ..vocab import KB_BASE, PREFIXES

KB_ID_RE = re.compile(r"[A-Za-z][A-Za-z0-9_.-]*\Z")
_SAFE = frozenset("abcdefghijklmnopqrstuvwxyz0123456789_-")


def check_kb_id(kb_id: str) -> str:
    """``kb_id`` itself if it is a valid KB id, else a ``KBError``."""
    if not isinstance(kb_id, str) or not KB_ID_RE.match(kb_id):
        raise KBError(f"invalid KB id {kb_id!r}: expected a letter followed by "
                      "letters, digits, '_', '.' or '-'")
    return kb_id


def segment(name: str) -> str:
    """The IRI path segment of a PDDL name: lower-cased, percent-encoded."""
    out = []
    for char in name.lower():
        if char in _SAFE:
            out.append(char)
        else:
            out.extend(f"%{byte:02X}" for byte in char.encode("utf-8"))
    return "".join(out) or "%00"  # an empty name still gets a segment


def variable_segment(name: str) -> str:
    """A variable's segment drops its leading ``?``."""
    return segment(name[1:] if name.startswith("?") else name)


def requirement_segment(name: str) -> str:
    """A requirement's segment drops its leading ``:``."""
    return segment(name[1:] if name.startswith(":") else name)


def domain_prefix(kb_id: str) -> str:
    return f"{KB_BASE}{kb_id}/"


def domain_iri(kb_id: str) -> URIRef:
    return URIRef(domain_prefix(kb_id) + "domain")


def problem_iri(kb_id: str, name: str) -> URIRef:
    return URIRef(f"{domain_prefix(kb_id)}problem/{segment(name)}")


def under(iri: str, prefix: str) -> bool:
    """Whether ``iri`` is ``prefix`` itself or a path below it."""
    text, base = str(iri), prefix.rstrip("/")  # str(): a URIRef never equals a str
    return text == base or text.startswith(base + "/")


class LocalNames:
    """Hands out distinct path segments within one scope (one list of
    declarations, one parameter list, ...), in the order asked."""

    def __init__(self) -> None:
        self._taken: set[str] = set()

    def allocate(self, base: str) -> str:
        local, n = base, 1
        while local in self._taken:
            n += 1
            local = f"{base}~{n}"
        self._taken.add(local)
        return local


def curie(iri: str) -> str:
    """A short name for messages: ``bw:action/stack`` for a KB individual,
    ``plan:And`` for an ontology term, else ``<iri>``."""
    if iri.startswith(KB_BASE):
        kb_id, _, rest = iri[len(KB_BASE):].partition("/")
        return f"{kb_id}:{rest}"
    for prefix, namespace in PREFIXES.items():
        if iri.startswith(namespace):
            return f"{prefix}:{iri[len(namespace):]}"
    return f"<{iri}>"
