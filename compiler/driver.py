"""The stages in order, one call each: the table of contents of owl2pddl.

    read PDDL -> parse (IR) -> populate (RDF) -> save KB        import_pddl
    load KB -> extract (IR) -> write PDDL                       compile_kb
    parse -> populate -> save -> load -> extract -> compare     roundtrip

Every stage is timed at debug level.  Nothing here prints or exits; the CLI
formats what these functions return or raise.
"""
from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass
from typing import Optional, Sequence

from . import ir
from .errors import Owl2PddlError
from .inputs import DEFAULT_MAX_BYTES, read_limited
from .timing import timing


@dataclass(frozen=True)
class Options:
    """What a run may read: passed down, never read from globals."""

    max_input_bytes: int = DEFAULT_MAX_BYTES
    check: bool = True  # run the consistency gate (SHACL + HermiT) before compiling


DEFAULTS = Options()


@dataclass(frozen=True)
class Compiled:
    domain_text: str
    problem_text: Optional[str] = None


@dataclass(frozen=True)
class ImportReport:
    kb_id: str
    problems: tuple[str, ...]
    triples: int


@dataclass(frozen=True)
class RoundtripReport:
    difference: Optional[str]  # None: nothing was lost

    @property
    def ok(self) -> bool:
        return self.difference is None


def read_text(path: str | os.PathLike, options: Options = DEFAULTS) -> str:
    """A PDDL file as text, or a one-line error naming the file."""
    data = read_limited(path, options.max_input_bytes)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise Owl2PddlError(f"not UTF-8 text (byte {exc.start})", f"{path}:{line}") from None


def read_pddl(domain_file: str, problem_files: Sequence[str] = (),
              options: Options = DEFAULTS) -> tuple[ir.Domain, list[ir.Problem]]:
    from .pddl.parser import parse_domain, parse_problem

    with timing("parse domain"):
        domain = parse_domain(read_text(domain_file, options), str(domain_file))
    with timing(f"parse {len(problem_files)} problem(s)"):
        problems = [parse_problem(read_text(p, options), str(p), domain) for p in problem_files]
    return domain, problems


def import_pddl(kb_path: str, domain_file: str, problem_files: Sequence[str] = (), *,
                kb_id: Optional[str] = None, description: Optional[str] = None,
                replace: bool = False, glosses=None, grounding=None,
                options: Options = DEFAULTS) -> ImportReport:
    """Store a domain (and problems) read from PDDL files in a KB file."""
    domain, problems = read_pddl(domain_file, problem_files, options)
    return import_ir(kb_path, domain, problems, kb_id=kb_id, description=description,
                     replace=replace, glosses=glosses, grounding=grounding, options=options)


def import_ir(kb_path: str, domain: ir.Domain, problems: Sequence[ir.Problem] = (), *,
              kb_id: Optional[str] = None, description: Optional[str] = None,
              replace: bool = False, glosses=None, grounding=None,
                options: Options = DEFAULTS) -> ImportReport:
    """Store IR in the KB file at ``kb_path`` (created if missing).  The
    file is replaced atomically, so a failure leaves it as it was."""
    from .kb.backend import open_kb

    kb_id = kb_id or domain.name
    kb = open_kb(kb_path, max_bytes=options.max_input_bytes)
    triples = kb.import_domain(kb_id, domain, problems, description=description,
                               replace=replace, glosses=glosses, grounding=grounding)
    return ImportReport(kb_id, tuple(p.name for p in problems), triples)


@dataclass(frozen=True)
class LoadedKB:
    """A KB read once, for every stage that asks it: its location (for
    messages) and its graph."""

    location: str
    graph: object  # an rdflib Graph


def compile_kb(kb_path, kb_id: str, problem_name: Optional[str] = None,
               options: Options = DEFAULTS) -> Compiled:
    """``kb_id`` (and ``problem_name``) of the KB at ``kb_path`` (a path, a
    URL, or a KB that ``kb.backend.open_kb`` opened) as PDDL, after the
    consistency gate unless ``options.check`` is off."""
    kb = _open(kb_path, options)
    with timing("load kb"):
        graph = kb.read(kb_id)
    return compile_loaded(LoadedKB(kb.location, graph), kb_id, problem_name, options)


def compile_loaded(kb: LoadedKB, kb_id: str, problem_name: Optional[str] = None,
                   options: Options = DEFAULTS) -> Compiled:
    """``compile_kb`` over a KB already read."""
    if options.check:
        check_kb(kb.graph, kb.location, kb_id)
    return compile_graph(kb.graph, kb_id, problem_name)


def load_kb(kb_path, options: Options = DEFAULTS) -> LoadedKB:
    """Every triple of the KB at ``kb_path`` (as for ``compile_kb``): what
    selection reads, and compiling the selected domain reads again from."""
    kb = _open(kb_path, options)
    with timing("load kb"):
        return LoadedKB(kb.location, kb.read_all())


def select_domain(kb_path, instruction: str, *, top: int = 3,
                  threshold: Optional[float] = None, options: Options = DEFAULTS):
    """Step 1: the KB's domains ranked for ``instruction``, as a
    ``select.Selection`` (``fits`` is false when none scores ``threshold``)."""
    return select_loaded(load_kb(kb_path, options), instruction, top=top, threshold=threshold)


def select_loaded(kb: LoadedKB, instruction: str, *, top: int = 3,
                  threshold: Optional[float] = None):
    """``select_domain`` over a KB already read (``compile --instruction``
    then compiles the selected domain from the same graph)."""
    from .select import DEFAULT_THRESHOLD, select

    with timing("select domain"):
        return select(kb.graph, instruction, top=top,
                      threshold=DEFAULT_THRESHOLD if threshold is None else threshold)


def _open(kb_path, options: Options):
    from .kb.backend import open_kb

    return open_kb(kb_path, max_bytes=options.max_input_bytes)


def check_kb(graph, kb_file: str, kb_id: str) -> None:
    """The gate: SHACL and HermiT must agree the domain is consistent and
    well formed, else ``CheckFailed`` with their report."""
    from .errors import CheckFailed, KBError
    from .kb.extract import list_domains
    from .lint import gate

    if kb_id not in list_domains(graph):
        raise KBError(f"no domain '{kb_id}' in the KB (it holds: "
                      f"{', '.join(list_domains(graph)) or 'none'})", file=kb_file)
    with timing("consistency gate"):
        report = gate(graph, kb_file, kb_id)
    if not report.ok:
        raise CheckFailed(report, kb_file)


def compile_graph(graph, kb_id: str, problem_name: Optional[str] = None) -> Compiled:
    from .kb.extract import extract_domain, extract_problem
    from .pddl.writer import write_domain, write_problem

    with timing("extract domain"):
        domain = extract_domain(graph, kb_id)
    with timing("write domain"):
        domain_text = write_domain(domain)
    if problem_name is None:
        return Compiled(domain_text)
    with timing("extract problem"):
        problem = extract_problem(graph, kb_id, problem_name)
    with timing("write problem"):
        return Compiled(domain_text, write_problem(problem))


def roundtrip(domain_file: str, problem_files: Sequence[str] = (),
              options: Options = DEFAULTS) -> RoundtripReport:
    """Import into a temporary KB file, compile back, and compare the IR
    (everything PDDL means) and the canonical text (every byte we write)."""
    from .diff import first_difference
    from .pddl.parser import parse_domain, parse_problem
    from .pddl.writer import write_domain, write_problem

    domain, problems = read_pddl(domain_file, problem_files, options)
    with tempfile.TemporaryDirectory(prefix="owl2pddl-") as tmp:
        kb = os.path.join(tmp, "kb.ttl")
        report = import_ir(kb, domain, problems)
        quick = Options(options.max_input_bytes, check=False)  # lossless-ness only
        compiled = [compile_kb(kb, report.kb_id, options=quick)]
        compiled += [compile_kb(kb, report.kb_id, p.name, quick) for p in problems]
    with timing("compare"):
        back = parse_domain(compiled[0].domain_text, "<compiled domain>")
        diff = first_difference(domain, back, "domain")
        if diff is None and compiled[0].domain_text != write_domain(domain):
            diff = "domain: the compiled text differs from the canonical text of the original"
        for original, c in zip(problems, compiled[1:]):
            if diff is not None:
                break
            back_p = parse_problem(c.problem_text, "<compiled problem>", back)
            diff = first_difference(original, back_p, f"problem {original.name}")
            if diff is None and c.problem_text != write_problem(original):
                diff = f"problem {original.name}: the compiled text differs from the canonical text"
    return RoundtripReport(diff)
