"""The consistency gate and ``owl2pddl lint``: the three checks a KB must
pass before it is compiled, each returning a ``Report``.

    validate (SHACL)    the structure the compiler relies on
    reason (HermiT)     OWL DL consistency and class satisfiability
    trial compile       extract -> write -> parse back, per domain and problem

``lint_graph`` runs all three over a KB; ``gate`` runs them over the one
domain being compiled.  Nothing here prints or exits.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Sequence

from .check.report import Finding, Report, merge
from .errors import Owl2PddlError
from .timing import timing


@dataclass(frozen=True)
class LintOptions:
    shacl: bool = True
    reason: bool = True
    compile: bool = True


def lint_graph(graph, kb_file: str, domains: Optional[Sequence[str]] = None,
               options: LintOptions = LintOptions()) -> Report:
    """Every check over ``graph`` (restricted to ``domains`` if given)."""
    from .kb.extract import list_domains

    known = list_domains(graph)
    if domains:
        missing = [d for d in domains if d not in known]
        if missing:
            raise Owl2PddlError(f"no domain {', '.join(missing)} in the KB "
                                f"(it holds: {', '.join(known) or 'none'})", kb_file)
        graph = _restrict(graph, domains)
    ids = list(domains) if domains else known
    reports = []
    if options.shacl:
        with timing("validate (SHACL)"):
            reports.append(_validate(graph, kb_file, ids))
    if options.reason:
        with timing("reason (HermiT)"):
            reports.append(_reason(graph, kb_file))
    if options.compile:
        with timing("trial compile"):
            reports.append(trial_compile(graph, kb_file, ids))
    return merge(reports) + Report(checked=(kb_file,))


def gate(graph, kb_file: str, kb_id: str) -> Report:
    """What ``owl2pddl compile`` checks before it compiles ``kb_id``."""
    return lint_graph(graph, kb_file, [kb_id], LintOptions(compile=False))


def _restrict(graph, domains: Sequence[str]):
    """The triples of ``domains`` (and their problems) only."""
    from rdflib import Graph

    from .kb.iri import domain_prefix

    prefixes = tuple(domain_prefix(d) for d in domains)
    out = Graph()
    for prefix, ns in graph.namespaces():
        out.bind(prefix, ns)
    for s, p, o in graph:
        if str(s).startswith(prefixes) or str(o).startswith(prefixes):
            out.add((s, p, o))
    return out


def _validate(graph, kb_file: str, ids: Sequence[str]) -> Report:
    from .check.validate import validate

    return validate(graph, kb_file=kb_file, domains=list(ids))


def _reason(graph, kb_file: str) -> Report:
    """HermiT, with verdicts cached by content hash: an unchanged domain is
    not reasoned over again."""
    from .check.cache import Cache
    from .check.reason import reason

    return reason(graph, kb_file=kb_file, cache=Cache.default()).report


def trial_compile(graph, kb_file: str, ids: Sequence[str]) -> Report:
    """Compile every domain and problem and read the PDDL back: what a
    user's ``owl2pddl compile`` would meet, as findings."""
    from .kb.extract import extract_domain, extract_problem, list_problems
    from .kb.index import as_index
    from .pddl.parser import parse_domain, parse_problem
    from .pddl.writer import write_domain, write_problem

    index = as_index(graph)
    findings = []
    for kb_id in ids:
        try:
            domain = extract_domain(index, kb_id)
            domain = parse_domain(write_domain(domain), f"<compiled {kb_id}>")
        except Owl2PddlError as exc:
            findings.append(_finding(kb_file, kb_id, exc))
            continue
        for name in list_problems(index, kb_id):
            try:
                problem = extract_problem(index, kb_id, name)
                parse_problem(write_problem(problem), f"<compiled {kb_id}/{name}>", domain)
            except Owl2PddlError as exc:
                findings.append(_finding(kb_file, kb_id, exc))
    return Report(tuple(findings))


def _finding(kb_file: str, kb_id: str, exc: Owl2PddlError) -> Finding:
    breadcrumb = tuple(getattr(exc, "breadcrumb", ()) or ())
    return Finding(file=kb_file, check="compile", code=type(exc).__name__, message=exc.message,
                   focus=breadcrumb[-1] if breadcrumb else (exc.where or ""),
                   breadcrumb=breadcrumb, domain=kb_id)
