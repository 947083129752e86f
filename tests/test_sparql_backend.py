"""Both KB backends, a file and a real SPARQL endpoint (Oxigraph), pass one
suite: import, list, compile to the same bytes, replace, refuse, fail
without a trace.  Then the corpus through both, and endpoints that refuse
or never answer."""
from __future__ import annotations

import re
import socket
import threading
import time
from dataclasses import dataclass
from typing import Callable

import pytest
from rdflib import Graph, Literal, URIRef

from owl2pddl import vocab as V
from owl2pddl.cli import main
from owl2pddl.driver import Options, compile_graph, compile_kb, import_ir, read_pddl
from owl2pddl.errors import KBError
from owl2pddl.kb import store
from owl2pddl.kb.backend import FileKB, open_kb
from owl2pddl.kb.extract import list_domains, list_problems
from owl2pddl.kb.glosses import read_glosses
from owl2pddl.kb.index import GraphIndex
from owl2pddl.kb.sparql import Endpoint, SparqlKB, insert_data, sparql_term, update_url_for
from owl2pddl.pddl.writer import write_domain, write_problem

from conftest import REPO
from oxigraph_server import clean_endpoint, free_port, oxigraph_server  # noqa: F401 (fixtures)
from test_kb_roundtrip import BLOCKS, KITCHEN, KITCHEN_PROBLEM, KITCHEN_PROBLEM_2

EXAMPLE = REPO / "examples" / "blocksworld"
#: Any PNG will do for `problem --image`: the KB is read before anything is asked.
PIXEL = REPO / "examples" / "eval-offline" / "given" / "table.png"
QUICK = Options(check=False)


@dataclass
class Target:
    """One KB under test: where it is, and how to make its next write fail."""

    location: str
    sabotage: Callable  # (monkeypatch) -> None: the next write fails midway

    def open(self):
        return open_kb(self.location)

    def triples(self) -> set:
        return set(self.open().read_all())

    def add(self, triples) -> None:
        """Triples written by another tool, not by owl2pddl."""
        knowledge = self.open()
        if isinstance(knowledge, SparqlKB):
            knowledge.endpoint.update(insert_data(triples))
        else:
            graph = knowledge.read_all()
            graph.addN((s, p, o, graph) for s, p, o in triples)
            store.save_kb(graph, knowledge.path)


def _sabotage_file(monkeypatch):
    def fail_fsync(fd):
        raise OSError("fsync failed")

    monkeypatch.setattr(store.os, "fsync", fail_fsync)


def _sabotage_endpoint(monkeypatch):
    """Append operations that fail when run (the second CREATE of one
    graph), after the DELETE and INSERT of the request have been applied:
    the store must roll the whole request back."""
    update = Endpoint.update

    def failing(self, text):
        update(self, text + " ;\nCREATE GRAPH <urn:owl2pddl:test> ;\nCREATE GRAPH <urn:owl2pddl:test>")

    monkeypatch.setattr(Endpoint, "update", failing)


@pytest.fixture(params=["file", "sparql"])
def kb(request, tmp_path) -> Target:
    if request.param == "file":
        return Target(str(tmp_path / "kb.ttl"), _sabotage_file)
    return Target(request.getfixturevalue("clean_endpoint"), _sabotage_endpoint)


def blocks_pddl():
    return read_pddl(EXAMPLE / "domain.pddl", [EXAMPLE / "p01.pddl", EXAMPLE / "p02.pddl"])


def expected_triples(*imports) -> set:
    """The triples of a KB file made by these ``import_into`` calls."""
    graph = Graph()
    for args in imports:
        graph = store.import_into(graph, *args)
    return set(graph)


# ---------------------------------------------------------------------------
# One suite, both backends


def test_open_kb_picks_the_backend(kb):
    assert isinstance(kb.open(), SparqlKB if kb.location.startswith("http") else FileKB)
    assert kb.open().location == kb.location


def test_import_then_list_domains_and_problems(kb):
    knowledge = kb.open()
    assert knowledge.import_domain("kitchen", KITCHEN, (KITCHEN_PROBLEM, KITCHEN_PROBLEM_2)) > 0
    knowledge.import_domain("bw", BLOCKS)
    assert knowledge.domains() == ["bw", "kitchen"]
    assert knowledge.problems("kitchen") == [KITCHEN_PROBLEM.name, KITCHEN_PROBLEM_2.name]
    assert knowledge.problems("bw") == []
    assert kb.triples() == expected_triples(("kitchen", KITCHEN, (KITCHEN_PROBLEM, KITCHEN_PROBLEM_2)),
                                            ("bw", BLOCKS))


def test_import_reports_the_size_of_the_kb(kb):
    first = kb.open().import_domain("bw", BLOCKS)
    total = kb.open().import_domain("kitchen", KITCHEN, (KITCHEN_PROBLEM,))
    assert first == len(expected_triples(("bw", BLOCKS)))
    assert total == len(kb.triples())


def test_compile_gives_the_canonical_bytes(kb):
    domain, problems = blocks_pddl()
    import_ir(kb.location, domain, problems, options=QUICK)
    import_ir(kb.location, KITCHEN, (KITCHEN_PROBLEM,), kb_id="kitchen", options=QUICK)
    for problem in problems:
        compiled = compile_kb(kb.location, "blocksworld", problem.name, QUICK)
        assert compiled.domain_text == write_domain(domain)
        assert compiled.problem_text == write_problem(problem)


def test_read_holds_what_the_domain_owns_and_every_domain_id(kb):
    kb.open().import_domain("kitchen", KITCHEN, (KITCHEN_PROBLEM,))
    kb.open().import_domain("bw", BLOCKS)
    graph = kb.open().read("bw")
    assert expected_triples(("bw", BLOCKS)) <= set(graph)
    assert (URIRef(V.KB_BASE + "kitchen/domain"), V.kbId, Literal("kitchen")) in graph


def test_glosses_are_stored_with_the_domain(kb):
    glosses = {"predicates": {"on": "one block lies on another"}, "actions": {"stack": "put down"}}
    kb.open().import_domain("bw", BLOCKS, glosses=glosses)
    assert read_glosses(kb.open().read("bw"), "bw") == glosses


def test_replace_leaves_no_triple_of_the_old_domain(kb):
    kb.open().import_domain("k", KITCHEN, (KITCHEN_PROBLEM, KITCHEN_PROBLEM_2))
    kb.open().import_domain("bw", BLOCKS)
    kb.open().import_domain("k", BLOCKS, replace=True)
    assert kb.triples() == expected_triples(("bw", BLOCKS), ("k", BLOCKS))
    assert compile_graph(kb.open().read("k"), "k").domain_text == write_domain(BLOCKS)


def test_an_existing_id_is_refused_without_replace(kb):
    kb.open().import_domain("bw", BLOCKS)
    before = kb.triples()
    message = "the KB already holds a domain with id 'bw'; --replace would overwrite it and its problems"
    with pytest.raises(KBError, match=re.escape(message)):
        kb.open().import_domain("bw", KITCHEN)
    assert kb.triples() == before


def test_a_failed_import_leaves_nothing_behind(kb, monkeypatch):
    kb.open().import_domain("bw", BLOCKS)
    before = kb.triples()
    kb.sabotage(monkeypatch)
    with pytest.raises(KBError):
        kb.open().import_domain("kitchen", KITCHEN, (KITCHEN_PROBLEM,))
    assert kb.triples() == before


def test_a_failed_replace_keeps_the_old_domain(kb, monkeypatch):
    kb.open().import_domain("bw", BLOCKS)
    before = kb.triples()
    kb.sabotage(monkeypatch)
    with pytest.raises(KBError):
        kb.open().import_domain("bw", KITCHEN, (KITCHEN_PROBLEM,), replace=True)
    assert kb.triples() == before


def test_invalid_input_is_refused_before_anything_is_written(kb):
    kb.open().import_domain("bw", BLOCKS)
    before = kb.triples()
    with pytest.raises(KBError, match="invalid KB id"):
        kb.open().import_domain("9lives", KITCHEN)
    with pytest.raises(KBError, match="a KB finds a problem by its name"):
        kb.open().import_domain("kitchen", KITCHEN, (KITCHEN_PROBLEM, KITCHEN_PROBLEM))
    assert kb.triples() == before


def test_remove_domain_keeps_the_others(kb):
    kb.open().import_domain("kitchen", KITCHEN, (KITCHEN_PROBLEM,))
    kb.open().import_domain("bw", BLOCKS)
    kb.open().remove_domain("kitchen")
    assert kb.triples() == expected_triples(("bw", BLOCKS))
    with pytest.raises(KBError, match=re.escape("no domain with id 'kitchen' in the KB")):
        kb.open().remove_domain("kitchen")


def test_remove_and_replace_delete_what_others_wrote_below_the_prefix(kb):
    """Ownership is by IRI: a stray node below bw/ (tied to nothing, so an
    endpoint's ``read`` skips it) and a link into bw/ from outside both go
    with the domain."""
    stray = (URIRef(V.KB_BASE + "bw/note"), V.RDFS.comment, Literal("by hand"))
    inbound = (URIRef("urn:x:robot"), V.RDFS.seeAlso, URIRef(V.KB_BASE + "bw/domain"))
    outside = (URIRef("urn:x:robot"), V.RDFS.label, Literal("keeps"))
    kb.open().import_domain("bw", BLOCKS)
    kb.add([stray, inbound, outside])
    kb.open().import_domain("bw", BLOCKS, replace=True)
    assert kb.triples() == expected_triples(("bw", BLOCKS)) | {outside}
    kb.add([stray, inbound])
    kb.open().remove_domain("bw")
    assert kb.triples() == {outside}


@pytest.mark.slow
def test_the_gate_passes_on_both(kb):
    """The consistency gate over what ``read`` gives: the whole file, or the
    domain's part of the endpoint (other domains' ids included)."""
    domain, problems = blocks_pddl()
    import_ir(kb.location, KITCHEN, (KITCHEN_PROBLEM,), kb_id="kitchen", options=QUICK)
    import_ir(kb.location, domain, problems, options=QUICK)
    compiled = compile_kb(kb.location, "blocksworld", "p01")
    assert compiled.domain_text == write_domain(domain)


def test_an_unknown_domain_or_problem_is_the_same_error(kb):
    kb.open().import_domain("kitchen", KITCHEN, (KITCHEN_PROBLEM,))
    with pytest.raises(KBError) as unknown_domain:
        compile_kb(kb.location, "bw", options=QUICK)
    assert str(unknown_domain.value) == "error: no domain with id 'bw' in the KB (domains: kitchen)"
    with pytest.raises(KBError) as unknown_problem:
        compile_kb(kb.location, "kitchen", "nope", QUICK)
    assert str(unknown_problem.value) == (
        f"kitchen: error: no problem named 'nope' (problems of kitchen: {KITCHEN_PROBLEM.name})")


def test_awkward_literals_survive(kb):
    text = 'say "hi" \\ back\\slash \\u0041 \\U0001F600 tab\tnew\nline \r\x01\x7f é 😀 } .'
    kb.open().import_domain("bw", BLOCKS, description=text)
    found = {o for s, p, o in kb.open().read("bw") if p == V.PLAN.hasDomainDescription}
    assert found == {Literal(text)}


def test_the_cli_imports_into_and_compiles_from_the_kb(kb, capsys, tmp_path):
    args = ["import", EXAMPLE / "domain.pddl", EXAMPLE / "p01.pddl", "--kb", kb.location]
    assert main([str(a) for a in args]) == 0
    assert capsys.readouterr().out.startswith(f"imported blocksworld with 1 problem(s) into {kb.location} (")
    assert main([str(a) for a in args]) == 2
    assert "already holds a domain with id 'blocksworld'" in capsys.readouterr().err
    out = tmp_path / "out"
    assert main(["compile", "--kb", kb.location, "--domain", "blocksworld", "--problem", "p01",
                 "--no-check", "-o", str(out)]) == 0
    domain, problems = blocks_pddl()
    assert (out / "domain.pddl").read_text() == write_domain(domain)
    assert (out / "problem.pddl").read_text() == write_problem(problems[0])


# ---------------------------------------------------------------------------
# The corpus through both: the same bytes


@pytest.mark.slow
def test_the_corpus_compiles_to_the_same_bytes_from_a_file_and_an_endpoint(corpus, clean_endpoint, tmp_path):
    path = tmp_path / "corpus.ttl"
    graph = store.new_kb()
    endpoint = open_kb(clean_endpoint, timeout=60)
    for name, domain_file, problem_files in corpus:
        domain, problems = read_pddl(domain_file, problem_files)
        graph += store.import_into(Graph(), name, domain, problems)  # disjoint: one import each
        endpoint.import_domain(name, domain, problems)
    store.save_kb(graph, path)
    whole = open_kb(path).read_all()
    assert set(endpoint.read_all()) == set(whole)
    assert endpoint.domains() == list_domains(whole) == sorted(p[0] for p in corpus)
    whole_index, owned = GraphIndex(whole), _by_owner(whole)
    for name, _, problem_files in corpus:
        mine = endpoint.read(name)
        assert owned[name] <= set(mine)
        names = list_problems(mine, name)
        assert names == list_problems(whole_index, name) and len(names) == len(problem_files)
        mine = GraphIndex(mine)
        for problem in [None, *names]:
            assert compile_graph(mine, name, problem) == compile_graph(whole_index, name, problem), \
                (name, problem)


def _by_owner(graph) -> dict[str, set]:
    """kb id -> the triples it owns (``iri.under``), in one pass."""
    owned: dict[str, set] = {}
    for triple in graph:
        for term in (triple[0], triple[2]):
            if isinstance(term, URIRef) and term.startswith(V.KB_BASE):
                owned.setdefault(term[len(V.KB_BASE):].partition("/")[0], set()).add(triple)
    return owned


# ---------------------------------------------------------------------------
# Endpoints: URLs, failures, timeouts


@pytest.mark.parametrize("query,update", [
    ("http://localhost:7878/query", "http://localhost:7878/update"),
    ("http://h:3030/ds/query", "http://h:3030/ds/update"),
    ("http://h:3030/ds/sparql", "http://h:3030/ds/update"),
    ("http://h:3030/ds", "http://h:3030/ds"),
    ("https://h/graphdb/repositories/kb", "https://h/graphdb/repositories/kb/statements"),
    ("http://h:7200/repositories/kb/", "http://h:7200/repositories/kb/statements"),
])
def test_the_update_endpoint_is_derived_from_the_query_endpoint(query, update):
    assert update_url_for(query) == update
    assert open_kb(query).endpoint.update_url == update


def test_an_explicit_update_endpoint_wins(clean_endpoint):
    base = clean_endpoint.rsplit("/", 1)[0]
    knowledge = open_kb(f"{base}/query", update=f"{base}/nowhere")
    with pytest.raises(KBError, match=re.escape(f"{base}/nowhere: error: the SPARQL endpoint refused the update: HTTP 404")):
        knowledge.import_domain("bw", BLOCKS)
    assert open_kb(clean_endpoint).domains() == []
    with pytest.raises(KBError, match="an update endpoint goes with a SPARQL endpoint"):
        open_kb("kb.ttl", update=f"{base}/update")
    with pytest.raises(KBError, match="timeout must be a positive number of seconds, not 0"):
        open_kb(clean_endpoint, timeout=0)


def test_a_bad_update_is_the_servers_first_line(clean_endpoint):
    knowledge = open_kb(clean_endpoint)
    with pytest.raises(KBError) as failure:
        knowledge.endpoint.update("INSERT DATA { this is not SPARQL }")
    message = str(failure.value)
    assert message.startswith(f"{knowledge.endpoint.update_url}: error: the SPARQL endpoint refused the update: HTTP 400")
    assert "\n" not in message


def test_a_closed_port_is_refused_at_once():
    url = f"http://127.0.0.1:{free_port()}/query"
    start = time.monotonic()
    with pytest.raises(KBError, match=re.escape(f"{url}: error: cannot query the SPARQL endpoint: connection refused")):
        open_kb(url, timeout=5).domains()
    assert time.monotonic() - start < 5


@pytest.fixture
def silent_server():
    """A server that accepts connections, reads, and never answers."""
    listener = socket.socket()
    listener.bind(("127.0.0.1", 0))
    listener.listen(8)
    listener.settimeout(0.1)
    stop, held = threading.Event(), []

    def serve():
        while not stop.is_set():
            try:
                connection, _ = listener.accept()
                connection.settimeout(0.1)
                held.append(connection)
            except OSError:
                pass
            for connection in held:
                try:
                    connection.recv(65536)
                except OSError:
                    pass

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{listener.getsockname()[1]}/query"
    stop.set()
    thread.join(timeout=5)
    for connection in held:
        connection.close()
    listener.close()


@pytest.mark.parametrize("action", ["query", "update"])
def test_a_server_that_never_answers_times_out(silent_server, action):
    knowledge = open_kb(silent_server, timeout=0.5)
    start = time.monotonic()
    with pytest.raises(KBError) as failure:
        if action == "query":
            knowledge.domains()
        else:
            knowledge.endpoint.update("INSERT DATA { <urn:a> <urn:b> <urn:c> }")
    assert time.monotonic() - start < 5
    assert re.fullmatch(rf"http://127\.0\.0\.1:\d+/(query|update): error: cannot {action} the SPARQL "
                        r"endpoint: no answer within 0\.5 s \(timed out\)", str(failure.value))


def test_an_answer_over_the_limit_is_refused(clean_endpoint):
    open_kb(clean_endpoint).import_domain("bw", BLOCKS)
    with pytest.raises(KBError, match="over the input limit of 1000 bytes"):
        open_kb(clean_endpoint, max_bytes=1000).read("bw")


def test_sparql_terms_escape_what_both_grammars_share():
    assert sparql_term(Literal('a"b\\c\nd\x01')) == '"a\\"b\\\\c\\nd\\u0001"'
    assert sparql_term(Literal("x", lang="en")) == '"x"@en'
    assert sparql_term(Literal(3)) == '"3"^^<http://www.w3.org/2001/XMLSchema#integer>'
    with pytest.raises(KBError, match="cannot be written in SPARQL"):
        sparql_term(URIRef("urn:x:a b"))


# ---------------------------------------------------------------------------
# The command line's --kb-update and --kb-timeout


def test_the_cli_takes_the_update_endpoint_and_timeout_it_is_given(clean_endpoint, capsys, tmp_path,
                                                                   monkeypatch):
    monkeypatch.setenv("OWL2PDDL_CACHE_DIR", str(tmp_path / "cache"))
    base = clean_endpoint.rsplit("/", 1)[0]
    files = [str(EXAMPLE / "domain.pddl"), str(EXAMPLE / "p01.pddl")]
    assert main(["import", *files, "--kb", clean_endpoint, "--kb-update", f"{base}/nowhere"]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{base}/nowhere: error: the SPARQL endpoint refused the update: HTTP 404")
    assert err.count("\n") == 1 and open_kb(clean_endpoint).domains() == []
    assert main(["import", *files, "--kb", clean_endpoint, "--kb-update", f"{base}/update",
                 "--kb-timeout", "5"]) == 0
    capsys.readouterr()
    assert main(["compile", "--kb", clean_endpoint, "--kb-timeout", "5", "--domain", "blocksworld",
                 "--problem", "p01"]) == 0
    domain, problems = blocks_pddl()
    assert capsys.readouterr().out == write_domain(domain) + "\n" + write_problem(problems[0])
    assert main(["lint", "--no-reason", "--kb-timeout", "5", clean_endpoint]) == 0
    assert capsys.readouterr().out.startswith("0 error(s), 0 warning(s) in SHACL shapes on 1 domain(s)")
    # The pipeline commands read the same KB through the same options.
    assert main(["prompt", "--instruction", "stack the blocks", "--kb", clean_endpoint,
                 "--kb-timeout", "5", "--domain", "blocksworld", "--no-check"]) == 0
    assert "(:action pick-up" in capsys.readouterr().out
    assert main(["compile", "--kb", str(tmp_path / "kb.ttl"), "--kb-update", f"{base}/update",
                 "--domain", "blocksworld"]) == 2
    assert "an update endpoint goes with a SPARQL endpoint, not a KB file" in capsys.readouterr().err


COMMANDS = {  # each command that opens a KB, with the rest of its arguments
    "import": lambda kb: ["import", str(EXAMPLE / "domain.pddl"), "--kb", kb],
    "compile": lambda kb: ["compile", "--kb", kb, "--domain", "blocksworld"],
    "select": lambda kb: ["select", "stack the blocks", "--kb", kb],
    "lint": lambda kb: ["lint", kb],
    "prompt": lambda kb: ["prompt", "--instruction", "stack the blocks", "--kb", kb,
                          "--domain", "blocksworld", "--no-check"],
    "problem": lambda kb: ["problem", "--image", str(PIXEL), "--instruction", "stack the blocks",
                           "--kb", kb, "--domain", "blocksworld", "--no-check", "--quiet",
                           "--detector", "none"],
}


def _one_line_error(capsys, command: str, argv: list) -> str:
    code = main(argv)
    out, err = capsys.readouterr()
    assert code == 2
    if command == "lint":  # lint reports on stdout, each KB on its own line
        (line, summary) = out.splitlines()
        assert summary.startswith("1 error(s)")
        return line
    assert out == "" and err.count("\n") == 1
    return err.rstrip("\n")


@pytest.mark.parametrize("command", COMMANDS)
def test_an_endpoint_that_refuses_connections_is_one_line_and_exit_2(command, capsys, tmp_path,
                                                                    monkeypatch):
    monkeypatch.chdir(tmp_path)  # `problem` writes its artefacts under ./owl2pddl-out
    url = f"http://127.0.0.1:{free_port()}/query"
    line = _one_line_error(capsys, command, COMMANDS[command](url) + ["--kb-timeout", "5"])
    assert line.startswith(f"{url}: error: ")
    assert line.endswith("cannot query the SPARQL endpoint: connection refused (is the server running?)")


@pytest.mark.parametrize("command", COMMANDS)
def test_an_endpoint_that_never_answers_times_out_after_kb_timeout(command, silent_server, capsys,
                                                                   tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    line = _one_line_error(capsys, command, COMMANDS[command](silent_server) + ["--kb-timeout", "0.5"])
    assert line.startswith(f"{silent_server}: error: ")
    assert line.endswith("cannot query the SPARQL endpoint: no answer within 0.5 s (timed out)")


@pytest.mark.parametrize("value", ["0", "-1", "soon", "inf"])
def test_kb_timeout_must_be_a_positive_number_of_seconds(value, capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["compile", "--kb", "http://127.0.0.1:1/query", "--domain", "x", "--kb-timeout", value])
    assert exit_.value.code == 2
    assert "--kb-timeout" in capsys.readouterr().err
