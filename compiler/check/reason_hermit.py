"""The one place owl2pddl runs HermiT: N-Triples documents in, a verdict out.

owlready2 reads no Turtle, so callers hand over N-Triples (measured on the
16-folder corpus KB, 132,000 triples: N-Triples serializes in 0.6 s and
loads into owlready2 in 1.5 s, RDF/XML in 3.2 s and 1.7 s).  Each call
loads the documents into a fresh owlready2 ``World`` -- never the default
world, so no state outlives a call -- one ontology per document (blank
nodes of two documents stay apart), and runs HermiT with
``infer_property_values=False``.  What HermiT and owlready2 write is
captured into ``HermitOutcome.log``, never printed, and the temporary
file owlready2 hands HermiT lives in a private folder, removed after.

Tests count JVM starts by replacing ``run_hermit``; every caller reaches it
as ``reason_hermit.run_hermit`` for that reason.
"""
from __future__ import annotations

import contextlib
import io
import tempfile
import time
from dataclasses import dataclass, field
from typing import Mapping, Sequence

from .. import vocab as V
from ..errors import Owl2PddlError

_BUILTIN = (str(V.OWL), str(V.RDF), str(V.RDFS), str(V.XSD))


class ReasonerError(Owl2PddlError):
    """HermiT could not run (no Java, a Java error): a broken tool, not a
    finding about the KB."""


@dataclass(frozen=True)
class HermitOutcome:
    consistent: bool
    #: classes HermiT finds equivalent to owl:Nothing (empty if inconsistent)
    unsatisfiable: tuple[str, ...] = ()
    #: individual of o2p:PDDLObject -> every named class it belongs to
    inferred_types: Mapping[str, frozenset[str]] = field(default_factory=dict)
    seconds: float = 0.0
    log: str = ""


def run_hermit(documents: Sequence[bytes], *, want_types: bool = True) -> HermitOutcome:
    """HermiT's verdict on the union of the N-Triples ``documents``."""
    import owlready2  # imported here: only reasoning needs it (and Java)

    start = time.perf_counter()
    chatter = io.StringIO()
    world = owlready2.World()
    try:
        with _scratch_tempdir(), _jvm_options(), contextlib.redirect_stdout(chatter), \
                contextlib.redirect_stderr(chatter):
            for k, data in enumerate(documents):
                world.get_ontology(f"urn:owl2pddl:reason:part{k}#").load(
                    fileobj=io.BytesIO(data), format="ntriples")
            try:
                owlready2.sync_reasoner_hermit(world, infer_property_values=False, debug=0)
            except owlready2.OwlReadyInconsistentOntologyError:
                return HermitOutcome(False, seconds=time.perf_counter() - start,
                                     log=chatter.getvalue())
            except owlready2.OwlReadyJavaError as error:
                raise ReasonerError(f"HermiT failed: {_first_line(str(error))}") from None
            except FileNotFoundError as error:
                raise ReasonerError(f"HermiT needs Java, which was not found ({error})") from None
        unsatisfiable = tuple(sorted(
            c.iri for c in world.inconsistent_classes() if not c.iri.startswith(_BUILTIN)))
        types = _pddl_object_types(world, owlready2) if want_types else {}
        return HermitOutcome(True, unsatisfiable, types, time.perf_counter() - start,
                             chatter.getvalue())
    finally:
        world.close()


#: JVM options for HermiT's short runs: the client compiler alone and the
#: serial collector start and finish a few-second job about a quarter
#: sooner than the defaults (bench_lint).  ``OWL2PDDL_JAVA_OPTIONS``
#: replaces them (empty: the JVM's defaults, e.g. for a very large KB).
JAVA_OPTIONS = "-XX:TieredStopAtLevel=1 -XX:+UseSerialGC"


@contextlib.contextmanager
def _jvm_options():
    """Hand ``JAVA_OPTIONS`` to the ``java`` that owlready2 starts, through
    ``JDK_JAVA_OPTIONS`` (the launcher reads it; the user's own value is
    kept, after ours, so it wins)."""
    import os

    ours = os.environ.get("OWL2PDDL_JAVA_OPTIONS", JAVA_OPTIONS).strip()
    saved = os.environ.get("JDK_JAVA_OPTIONS")
    if ours:
        os.environ["JDK_JAVA_OPTIONS"] = f"{ours} {saved}" if saved else ours
    try:
        yield
    finally:
        if saved is None:
            os.environ.pop("JDK_JAVA_OPTIONS", None)
        else:
            os.environ["JDK_JAVA_OPTIONS"] = saved


@contextlib.contextmanager
def _scratch_tempdir():
    """Point ``tempfile`` at a private folder for the call, removed after.
    owlready2 writes HermiT's input to a temporary file that it deletes
    only when HermiT succeeds: every inconsistent check (localisation makes
    many) would leave one behind in /tmp."""
    saved = tempfile.tempdir
    with tempfile.TemporaryDirectory(prefix="owl2pddl-hermit-") as scratch:
        tempfile.tempdir = scratch
        try:
            yield
        finally:
            tempfile.tempdir = saved


def _first_line(text: str) -> str:
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    useful = [line for line in lines if "Exception" in line] or lines or ["no message"]
    return useful[0]


def _pddl_object_types(world, owlready2) -> dict[str, frozenset[str]]:
    """Every named class of every individual of o2p:PDDLObject, asserted or
    inferred, read from the quadstore (HermiT's realization adds each
    individual's direct types; the rest is the inferred hierarchy above)."""
    rdf_type, sub, equivalent = owlready2.rdf_type, owlready2.rdfs_subclassof, owlready2.owl_equivalentclass
    root = world._abbreviate(str(V.PDDLObject), False)
    if root is None:
        return {}
    below = {root} | set(world._get_obj_triples_transitive_po(sub, root))
    below |= {e for c in list(below) for e in world._get_obj_triples_transitive_sym(c, equivalent)}
    individuals = {s for c in below if c > 0 for s in world._get_obj_triples_po_s(rdf_type, c) if s > 0}
    above: dict[int, frozenset[int]] = {}

    def ancestors(cls: int) -> frozenset[int]:
        found = above.get(cls)
        if found is None:
            todo, seen = [cls], set()
            while todo:
                c = todo.pop()
                if c in seen:
                    continue
                seen.add(c)
                todo.extend(world._get_obj_triples_sp_o(c, sub))
                todo.extend(world._get_obj_triples_transitive_sym(c, equivalent))
            found = above[cls] = frozenset(seen)
        return found

    out: dict[str, frozenset[str]] = {}
    for ind in individuals:
        classes = set()
        for direct in world._get_obj_triples_sp_o(ind, rdf_type):
            if direct > 0:
                classes |= ancestors(direct)
        iris = {world._unabbreviate(c) for c in classes if c > 0}
        out[world._unabbreviate(ind)] = frozenset(i for i in iris if not i.startswith(_BUILTIN))
    return out
