"""OWL DL reasoning over a knowledge base: HermiT, through owlready2.

    reason(graph)  ->  ReasonResult(report, inferred_types, timing)

The KB is cut into modules, one stored domain with its problems each
(``reason_modules``: sound, as the TBox has no nominals), and each module
is judged with the TBox by HermiT (``reason_hermit``).  Modules not in the
cache are first judged together, in one JVM; only where that run finds a
contradiction or an unsatisfiable class are they split, by halves, down to
the modules to blame (every JVM start costs 1-2 s: the 15 corpus domains
take one run of 6 s together, 15 runs of 39 s apart).  A module judged
alone is

* consistent: its unsatisfiable classes become ``unsatisfiable-class``
  findings, and the inferred classes of its constants and objects go into
  ``inferred_types``;
* inconsistent: HermiT gives no cause, so ``reason_localise`` shrinks the
  module to a minimal inconsistent set of individuals (a bounded number of
  further runs) and ``reason_explain`` names the axiom they break, in one
  ``inconsistent`` finding per module.  Its inferred types are unknown.

Verdicts are cached per module by content (``cache``): a second ``reason``
over an unchanged KB starts no JVM, and a new domain costs one module.

``inferred_object_types`` turns the inferred classes of a problem's
untyped objects into PDDL types for ``kb.extract.extract_problem``.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, replace
from typing import Mapping, Optional

from rdflib import Graph, URIRef

from .. import vocab as V
from ..errors import KBError
from ..kb.index import as_index
from ..kb.iri import check_kb_id, curie, domain_iri
from ..kb.tbox import load_tbox, tbox_text
from ..timing import log, timing
from . import reason_hermit
from .cache import Cache, ModuleVerdict, content_key
from .reason_explain import Axioms, Explanation, explain, explain_unsatisfiable
from .reason_localise import Conflict, localise
from .reason_modules import KbSplit, Module, kb_id_of, module_ntriples as _ntriples, partition, split_kb
from .report import Finding, Report

CHECK = "reason"
_MAX_RELATED = 24


@dataclass(frozen=True)
class ReasonOptions:
    #: HermiT runs one module's localisation may make (each ~0.6-1 s of JVM)
    max_calls: int = 25
    #: try the nodes the explanation rules flag before bisecting blindly
    guided: bool = True


@dataclass(frozen=True)
class ReasonTiming:
    total_s: float
    hermit_s: float  # spent in HermiT runs (load, JVM, reasoning), this call
    hermit_calls: int  # runs this call made; 0 when every module was cached
    localise_s: float  # of hermit_s and the rest, spent localising
    modules: int
    cached: int  # modules answered from the cache


@dataclass(frozen=True)
class ReasonResult:
    report: Report
    #: constant or object individual -> every named class it belongs to,
    #: asserted or inferred (individuals of inconsistent modules are absent)
    inferred_types: Mapping[str, frozenset[str]]
    timing: ReasonTiming

    @property
    def consistent(self) -> bool:
        return not any(f.code == "inconsistent" for f in self.report.findings)


def reason(graph: Graph, *, kb_file: str = "", cache: Optional[Cache] = None,
           options: ReasonOptions = ReasonOptions(), split: Optional[KbSplit] = None) -> ReasonResult:
    """HermiT's findings on ``graph`` (a KB: any number of domains and
    problems), reusing and filling ``cache`` if given.  ``split`` is
    ``graph`` already cut into modules (``reason_modules.split_kb`` with the
    TBox), when the caller has cut it for other checks too."""
    start = time.perf_counter()
    tbox: Optional[Graph] = None
    if split is None:
        tbox = load_tbox()
        split = split_kb(graph, tbox)
    modules = split.modules
    tbox_source = tbox_text().encode("utf-8")
    verdicts: dict[str, ModuleVerdict] = {}
    pending = []
    with timing(f"reason: hash {len(modules)} module(s)"):
        for module, document in zip(modules, split.documents):
            key = content_key(tbox_source, document)
            found = cache.get(key) if cache is not None else None
            if found is None:
                pending.append((module, document, key))
            else:
                verdicts[module.label] = found
    cached = len(verdicts)
    judge = _Judge(tbox if tbox is not None else load_tbox(), options) if pending else None
    with timing(f"reason: HermiT over {len(pending)} module(s)"):
        if judge is not None:
            for (module, _, key), verdict in zip(pending, judge.batch([(m, d) for m, d, _ in pending])):
                verdicts[module.label] = verdict
                if cache is not None:
                    cache.put(key, verdict)
    findings: list[Finding] = []
    types: dict[str, frozenset[str]] = {}
    for module in modules:
        findings.extend(replace(f, file=kb_file) for f in verdicts[module.label].findings)
        types.update(verdicts[module.label].inferred_types)
    unique = tuple(dict.fromkeys(findings))  # a shared class is judged in every module
    report = Report(unique, (f"HermiT over {len(modules)} module(s)",))
    calls, hermit_s, localise_s = (judge.calls, judge.hermit_s, judge.localise_s) if judge else (0, 0.0, 0.0)
    stats = ReasonTiming(time.perf_counter() - start, hermit_s, calls, localise_s, len(modules), cached)
    return ReasonResult(report, types, stats)


def module_ntriples(module: Module) -> bytes:
    """``kb.turtle.sorted_ntriples`` of the module's triples (the same
    bytes), without building a graph when no blank node needs relabelling."""
    return _ntriples(module.triples)


class _Judge:
    """Runs HermiT on modules and turns what it says into findings."""

    def __init__(self, tbox: Graph, options: ReasonOptions):
        self._tbox = tbox
        self._tbox_doc = tbox.serialize(format="nt", encoding="utf-8")
        self._options = options
        self.calls = 0
        self.hermit_s = 0.0
        self.localise_s = 0.0

    def _run(self, documents: list, want_types: bool) -> reason_hermit.HermitOutcome:
        self.calls += 1
        outcome = reason_hermit.run_hermit([self._tbox_doc, *documents], want_types=want_types)
        self.hermit_s += outcome.seconds
        log.debug("HermiT run %d: %s in %.2f s%s", self.calls,
                  "consistent" if outcome.consistent else "inconsistent", outcome.seconds,
                  f"; it said: {outcome.log.strip()[:2000]}" if outcome.log.strip() else "")
        return outcome

    def _consistent(self, triples: list) -> bool:
        graph = Graph()
        graph.addN((s, p, o, graph) for s, p, o in triples)
        return self._run([graph.serialize(format="nt", encoding="utf-8")], False).consistent

    def batch(self, items: list) -> list[ModuleVerdict]:
        """Verdicts on (module, document) pairs, in order.  One JVM judges
        them all at once where they are all clean (consistent, no
        unsatisfiable class: then each is, the modules sharing no
        individual); otherwise the halves are judged apart, down to the
        modules to blame (group testing: few runs for one bad module)."""
        if len(items) <= 1:
            return [self.module(module, document) for module, document in items]
        start = time.perf_counter()
        outcome = self._run([document for _, document in items], True)
        if not outcome.consistent or outcome.unsatisfiable:
            half = len(items) // 2
            return self.batch(items[:half]) + self.batch(items[half:])
        seconds = time.perf_counter() - start
        return [ModuleVerdict(True, (), _own_types(outcome.inferred_types, module), (), 1, seconds)
                for module, _ in items]

    def module(self, module: Module, document: bytes) -> ModuleVerdict:
        calls, start = self.calls, time.perf_counter()
        outcome = self._run([document], True)
        if outcome.consistent:
            findings: tuple[Finding, ...] = ()
            if outcome.unsatisfiable:
                axioms = Axioms(self._tbox, partition(module.triples).schema)
                findings = tuple(_unsatisfiable(cls, axioms, outcome.unsatisfiable, module)
                                 for cls in outcome.unsatisfiable)
            return ModuleVerdict(True, outcome.unsatisfiable, outcome.inferred_types, findings,
                                 self.calls - calls, time.perf_counter() - start)
        localising = time.perf_counter()
        part = partition(module.triples)
        axioms = Axioms(self._tbox, part.schema)
        conflict = localise(self._consistent, part, axioms, max_calls=self._options.max_calls,
                            guided=self._options.guided)
        finding = _inconsistent(conflict, axioms, module)
        self.localise_s += time.perf_counter() - localising
        return ModuleVerdict(False, findings=(finding,), hermit_calls=self.calls - calls,
                             seconds=time.perf_counter() - start)


# ---------------------------------------------------------------------------
# Findings


def _own_types(types: Mapping[str, frozenset[str]], module: Module) -> dict[str, frozenset[str]]:
    """The part of a batch's inferred types about ``module``'s individuals."""
    subjects = {str(s) for s, _, _ in module.triples}
    return {ind: classes for ind, classes in types.items() if ind in subjects}


def _domain_of(iri: str, module: Module) -> str:
    return kb_id_of(URIRef(iri)) or (module.domains[0] if module.domains else "")


def _unsatisfiable(cls: str, axioms: Axioms, unsatisfiable, module: Module) -> Finding:
    message, terms = explain_unsatisfiable(URIRef(cls), axioms, set(unsatisfiable))
    return Finding(file="", check=CHECK, code="unsatisfiable-class", message=message,
                   focus=curie(cls), related=tuple(curie(str(t)) for t in terms),
                   domain=_domain_of(cls, module))


def _inconsistent(conflict: Conflict, axioms: Axioms, module: Module) -> Finding:
    groups = list(conflict.groups)
    reason = explain(groups, conflict.triples, axioms) if conflict.complete else None
    focus = str(reason.focus) if reason is not None else _hub(groups, conflict.triples)
    named = [g for g in groups if g != focus]
    if reason is not None:
        named += [str(n) for n in sorted(reason.nodes, key=str) if str(n) != focus]
        named += [str(t) for t in reason.terms]
    related = tuple(dict.fromkeys(_name(n) for n in named))
    message = _message(conflict, reason, groups, module)
    if len(related) > _MAX_RELATED:
        message += f" ({len(related) - _MAX_RELATED} more not listed)"
        related = related[:_MAX_RELATED]
    return Finding(file="", check=CHECK, code="inconsistent", message=message,
                   focus=_name(focus), related=related, domain=_domain_of(focus, module))


def _message(conflict: Conflict, reason: Optional[Explanation], groups, module: Module) -> str:
    shown = ", ".join(_name(g) for g in groups[:8]) + (", ..." if len(groups) > 8 else "")
    if conflict.schema_only:
        text = (f"the class and property axioms of {module.label} contradict the ontology "
                f"by themselves (those about {shown})")
    elif reason is not None:
        text = reason.message
    else:
        text = (f"the statements about {shown} contradict the ontology together "
                f"(HermiT finds them inconsistent; no simpler reason was found)")
    if not conflict.complete:
        text += (f"; the search stopped after {conflict.calls} reasoner calls, so these "
                 f"{len(groups)} individuals hold the contradiction but are not a minimal set")
    return text


def _hub(groups, triples) -> str:
    """The group that links to most of the others (the parent of a broken
    node, say), else the first."""
    members = set(groups)
    links = {g: 0 for g in groups}
    for s, _, o in triples:
        if str(s) in links and str(o) in members and str(o) != str(s):
            links[str(s)] += 1
    return max(sorted(groups), key=lambda g: links[g]) if groups else ""  # max keeps the first


def _name(iri: str) -> str:
    return curie(iri) if iri.startswith(("http://", "https://", "urn:")) else f"_:{iri}"


# ---------------------------------------------------------------------------
# Inferred PDDL types of untyped objects


def inferred_object_types(result: ReasonResult, graph, kb_id: str, problem_name: str) -> dict[str, str]:
    """Object name -> PDDL type, for each object of problem ``problem_name``
    of domain ``kb_id`` that declares no type (no ``o2p:declaredType``, no
    ``(either ...)``) but that reasoning puts in a type class of the domain
    other than ``object``: the most specific such class, by the domain's
    hierarchy.  Two incomparable ones are a ``KBError`` naming both.
    Pass the result to ``extract_problem(..., object_types=...)``."""
    index = as_index(graph)
    domain = domain_iri(check_kb_id(kb_id))
    type_names = {cls: str(names[0]) for cls in index.objects(domain, V.definesType)
                  if (names := index.objects(cls, V.pddlName))}
    problem = _problem_node(index, domain, kb_id, problem_name)
    out: dict[str, str] = {}
    for obj in index.objects(problem, V.hasObject):
        names = index.objects(obj, V.pddlName)
        if not names or index.objects(obj, V.declaredType) or index.objects(obj, V.eitherType):
            continue
        inferred = result.inferred_types.get(str(obj), frozenset())
        if str(V.ProblemObject) not in inferred:
            continue
        candidates = [cls for cls in type_names if str(cls) in inferred]
        most = _most_specific(candidates, index)
        if len(most) > 1:
            listed = " and ".join(f"'{type_names[c]}'" for c in sorted(most, key=str))
            raise KBError(f"object '{names[0]}' ({curie(obj)}) has no declared type and is inferred "
                          f"to be of the incomparable types {listed} of domain {kb_id}; "
                          "declare its type", breadcrumb=[kb_id, str(problem_name)])
        if most and type_names[most[0]].lower() != "object":
            out[str(names[0])] = type_names[most[0]]
    return out


def _problem_node(index, domain, kb_id: str, name: str):
    for node in index.objects(domain, V.hasProblem):
        if any(str(n).lower() == name.lower() for n in index.objects(node, V.pddlName)):
            return node
    raise KBError(f"no problem named '{name}' in domain {kb_id}", breadcrumb=[kb_id])


def _most_specific(classes, index) -> list:
    """The classes of ``classes`` with no strict subclass among them."""
    def above(cls) -> set:
        seen, todo = set(), [cls]
        while todo:
            c = todo.pop()
            if c not in seen:
                seen.add(c)
                todo.extend(index.objects(c, V.RDFS.subClassOf))
        return seen

    ancestors = {c: above(c) for c in classes}
    return sorted((c for c in classes
                   if not any(d != c and c in ancestors[d] and d not in ancestors[c] for d in classes)),
                  key=str)
