"""The consistency gate and ``owl2pddl lint``: the three checks a KB must
pass before it is compiled, each returning a ``Report``.

    validate (SHACL)    the structure the compiler relies on
    reason (HermiT)     OWL DL consistency and class satisfiability
    trial compile       extract -> write -> parse back, per domain and problem

``lint_kb`` lints the KB at a location, ``lint_graph`` a graph; ``gate``
runs the first two over the one domain being compiled.  Nothing here
prints or exits.

Every check works per module (``check.reason_modules``: one domain with
its problems, cut once for all three) and caches each module's verdict by
its content (``check.cache``), so an unchanged domain is judged once.  On
top, ``lint_kb`` stores the whole report under the KB file's bytes:
linting an unchanged file reads and hashes it, and parses nothing.  The
checks run one after the other: HermiT in a second thread beside SHACL
measured no faster on two busy cores (the JVM takes the second one).
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Optional, Sequence

from .check.report import Finding, Report, merge
from .errors import Owl2PddlError
from .inputs import DEFAULT_MAX_BYTES
from .timing import timing

#: Bump when what a stored lint report or trial compile holds changes.
LINT_CACHE_TAG, COMPILE_CACHE_TAG = "lint v1", "compile v1"


@dataclass(frozen=True)
class LintOptions:
    shacl: bool = True
    reason: bool = True
    compile: bool = True
    #: read and write cached verdicts (``check.cache.Cache.default()``)
    cache: bool = True


def lint_kb(location: str, domains: Optional[Sequence[str]] = None,
            options: LintOptions = LintOptions(), *, max_bytes: int = DEFAULT_MAX_BYTES,
            update: Optional[str] = None, timeout: Optional[float] = None) -> Report:
    """Every check over the KB at ``location``: a file, or a SPARQL
    endpoint (``update`` and ``timeout`` as for ``kb.backend.open_kb``).
    A file must exist.  A file linted before, byte for byte, with the same
    options and the same owl2pddl, gives the stored report without being
    parsed."""
    from .kb.backend import FileKB, open_kb

    cache = _cache(options)
    kb = open_kb(location, update=update, timeout=timeout, max_bytes=max_bytes)
    if not isinstance(kb, FileKB):
        with timing("load kb"):
            graph = kb.read_all()
        return lint_graph(graph, location, domains, options, cache=cache)
    with timing("lint: read and hash the KB file"):
        data = kb.data()
        key = _file_key(location, data, domains, options)
    record = cache.get_findings(key, "lint") if cache is not None else None
    if record is not None:
        return Report(tuple(replace(f, file=location) for f in record.findings),
                      record.checked + (location,))
    with timing("load kb"):
        graph = kb.read_all()
    report = lint_graph(graph, location, domains, options, cache=cache)
    if cache is not None:
        stored = _storable(report, location)
        if stored is not None and kb.data() == data:  # the file did not change meanwhile
            cache.put_findings(key, "lint", stored)
    return report


def lint_graph(graph, kb_file: str, domains: Optional[Sequence[str]] = None,
               options: LintOptions = LintOptions(), *, cache=None) -> Report:
    """Every check over ``graph`` (restricted to ``domains`` if given),
    with verdicts read from and written to ``cache`` (a ``check.cache.Cache``)."""
    from .check.reason_modules import split_kb
    from .kb.tbox import load_tbox

    known = stored_ids(graph)
    if domains:
        missing = [d for d in domains if d not in known]
        if missing:
            raise Owl2PddlError(f"no domain {', '.join(missing)} in the KB "
                                f"(it holds: {', '.join(known) or 'none'})", kb_file)
        graph = _restrict(graph, domains)
    ids = list(domains) if domains else known
    with timing("lint: cut into modules"):
        split = split_kb(graph, load_tbox())
    reports = []
    if options.shacl:
        with timing("validate (SHACL)"):
            reports.append(_validate(graph, kb_file, split, cache, len(ids)))
    if options.reason:
        with timing("reason (HermiT)"):
            reports.append(_reason(graph, kb_file, cache, split))
    if options.compile:
        with timing("trial compile"):
            reports.append(trial_compile_split(graph, split, kb_file, ids, cache))
    return merge(reports) + Report(checked=(kb_file,))


def gate(graph, kb_file: str, kb_id: str) -> Report:
    """What ``owl2pddl compile`` checks before it compiles ``kb_id``."""
    from .check.cache import Cache

    return lint_graph(graph, kb_file, [kb_id], LintOptions(compile=False), cache=Cache.default())


def stored_ids(graph) -> list[str]:
    """The KB ids of the domains in ``graph``, sorted: each ``o2p:kbId`` of
    a ``plan:PlanningDomain``, whether or not its IRI agrees (SHACL's
    ``DomainIriShape`` reports one that does not; ``extract.list_domains``
    refuses the KB)."""
    from . import vocab as V

    return sorted({str(i) for d in graph.subjects(V.RDF.type, V.PlanningDomain)
                   for i in graph.objects(d, V.kbId)})


def _cache(options: LintOptions):
    if not options.cache:
        return None
    from .check.cache import Cache

    return Cache.default()


def _file_key(location: str, data: bytes, domains, options: LintOptions) -> str:
    """The key of a lint report on a KB file's bytes ``data``: the bytes,
    how they are read (the suffix picks the format), what is checked, and
    ``code_fingerprint()``."""
    from .check.cache import code_fingerprint, tagged_key

    what = (f"suffix={Path(location).suffix.lower()} domains={','.join(sorted(domains or ()))} "
            f"shacl={options.shacl} reason={options.reason} compile={options.compile}")
    return tagged_key(LINT_CACHE_TAG, code_fingerprint(), what.encode("utf-8"), data)


def _storable(report: Report, location: str):
    """``report`` as a record that holds no file name, or ``None`` when the
    file name is part of what a finding says (the record would not fit
    the same bytes under another name)."""
    from .check.cache import StoredFindings

    findings = []
    for f in report.findings:
        if f.file != location or any(location in text for text in (f.message, f.focus, *f.breadcrumb,
                                                                      *f.related)):
            return None
        findings.append(replace(f, file=""))
    checked = report.checked[:-1] if report.checked[-1:] == (location,) else None
    return None if checked is None else StoredFindings(tuple(findings), checked)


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


def _validate(graph, kb_file: str, split, cache, domains: int) -> Report:
    from .check.validate import validate_split

    return validate_split(graph, split, kb_file=kb_file, cache=cache, domains=domains)


def _reason(graph, kb_file: str, cache, split) -> Report:
    """HermiT, with verdicts cached by content hash: an unchanged domain is
    not reasoned over again."""
    from .check.reason import reason

    return reason(graph, kb_file=kb_file, cache=cache, split=split).report


def trial_compile_split(graph, split, kb_file: str, ids: Sequence[str], cache=None) -> Report:
    """``trial_compile`` of ``ids``, module by module of ``split``, each
    module's findings read from and written to ``cache``: a domain's
    extraction reads its own module only."""
    from .check.cache import StoredFindings, code_fingerprint, tagged_key

    from .kb.index import as_index

    wanted, covered = set(ids), set()
    todo, findings = [], []
    for module, document in zip(split.modules, split.documents):
        mine = [d for d in module.domains if d in wanted]
        if not mine:
            continue
        covered.update(mine)
        key = tagged_key(COMPILE_CACHE_TAG, code_fingerprint(), ",".join(mine).encode("utf-8"),
                         split.aside_document, document)
        record = cache.get_findings(key, "compile") if cache is not None else None
        if record is None:
            todo.append((module, mine, key))
        else:
            findings.extend(replace(f, file=kb_file) for f in record.findings)
    whole = as_index(graph) if len(todo) > 1 else None  # one module: index it alone
    for module, mine, key in todo:
        data = whole if whole is not None else _module_graph(module, split)
        record = StoredFindings(trial_compile(data, "", mine).findings)
        if cache is not None:
            cache.put_findings(key, "compile", record)
        findings.extend(replace(f, file=kb_file) for f in record.findings)
    rest = [d for d in ids if d not in covered]  # an id no module's IRIs carry
    if rest:
        findings.extend(trial_compile(whole if whole is not None else graph, kb_file, rest).findings)
    return Report(tuple(findings))


def _module_graph(module, split):
    from rdflib import Graph

    graph = Graph()
    graph.addN((s, p, o, graph) for s, p, o in module.triples + split.aside)
    return graph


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
