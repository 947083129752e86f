"""KB files and KB editing: load, save (atomic, deterministic), import,
replace and remove."""
from __future__ import annotations

import os
import random
import re

import pytest
from rdflib import BNode, Graph, Literal, URIRef

from owl2pddl import vocab as V
from owl2pddl.errors import KBError
from owl2pddl.kb import store
from owl2pddl.kb.extract import extract_domain, extract_problem, list_domains, list_problems
from owl2pddl.kb.store import (
    import_into, import_problem, load_kb, remove_domain, remove_problem, save_kb,
    serialize_kb,
)
from test_kb_roundtrip import BLOCKS, KITCHEN, KITCHEN_PROBLEM, KITCHEN_PROBLEM_2

KB = V.KB_BASE


def two_domain_kb() -> Graph:
    graph = import_into(Graph(), "kitchen", KITCHEN, (KITCHEN_PROBLEM, KITCHEN_PROBLEM_2),
                        description="trucks and fuel")
    return import_into(graph, "bw", BLOCKS)


def shuffled(graph: Graph) -> Graph:
    """The same triples, inserted in another order."""
    triples = list(graph)
    random.Random(7).shuffle(triples)
    copy = Graph()
    copy.addN((s, p, o, copy) for s, p, o in triples)
    return copy


# ---------------------------------------------------------------------------
# Loading and saving


def test_a_missing_file_is_an_empty_kb(tmp_path):
    assert len(load_kb(tmp_path / "none.ttl")) == 0


@pytest.mark.parametrize("suffix", [".ttl", ".nt", ".rdf", ".owl", ".xml"])
def test_save_then_load_gives_the_same_kb(tmp_path, suffix):
    graph = two_domain_kb()
    path = tmp_path / f"kb{suffix}"
    save_kb(graph, path)
    back = load_kb(path)
    assert set(back) == set(graph)
    assert extract_domain(back, "kitchen") == KITCHEN
    assert extract_problem(back, "kitchen", "kp") == KITCHEN_PROBLEM


@pytest.mark.parametrize("fmt", ["turtle", "nt", "xml"])
def test_the_same_graph_gives_the_same_bytes(fmt):
    graph = two_domain_kb()
    assert serialize_kb(graph, fmt) == serialize_kb(shuffled(graph), fmt)


def test_importing_twice_into_fresh_kbs_gives_identical_files(tmp_path):
    save_kb(two_domain_kb(), tmp_path / "a.ttl")
    save_kb(two_domain_kb(), tmp_path / "b.ttl")
    assert (tmp_path / "a.ttl").read_bytes() == (tmp_path / "b.ttl").read_bytes()


def test_turtle_is_compact_and_relative_to_the_kb_base():
    text = serialize_kb(import_into(Graph(), "bw", BLOCKS)).decode()
    assert text.startswith(f"@base <{KB}> .\n")
    assert "<bw/action/stack> a plan:DomainAction, o2p:InstantaneousAction ;" in text
    assert KB + "bw/" not in text


@pytest.mark.parametrize("fmt", ["turtle", "nt", "xml"])
def test_blank_nodes_are_written_canonically(fmt):
    graph = import_into(Graph(), "bw", BLOCKS)
    copy = shuffled(graph)
    for each in (graph, copy):
        note = BNode()
        each.add((URIRef(KB + "bw/domain"), V.RDFS.seeAlso, note))
        each.add((note, V.RDFS.comment, Literal("a note")))
    assert serialize_kb(graph, fmt) == serialize_kb(copy, fmt)


def test_literals_survive_a_file(tmp_path):
    graph = Graph()
    s = URIRef(KB + "x/thing")
    odd = ['5.0', '05', '-0.5', '1e3', 'tab\there', 'quote " and \\ back', 'line\nbreak',
           'ünïcode', '\x01control']
    for text in odd:
        graph.add((s, V.lexicalForm, Literal(text)))
    graph.add((s, V.hasPosition, Literal(3)))
    graph.add((s, V.assignsValue, Literal(False)))
    graph.add((s, V.RDFS.label, Literal("label", lang="en")))
    graph.add((s, V.RDFS.comment, Literal("typed", datatype=V.XSD.string)))
    graph.add((s, V.RDFS.seeAlso, URIRef("urn:x:a b")))  # an IRI needing escapes
    save_kb(graph, tmp_path / "kb.ttl")
    assert set(load_kb(tmp_path / "kb.ttl")) == set(graph)


def test_a_failing_serializer_leaves_the_old_file_untouched(tmp_path, monkeypatch):
    path = tmp_path / "kb.ttl"
    save_kb(import_into(Graph(), "bw", BLOCKS), path)
    before = path.read_bytes()

    def explode(graph):
        raise RuntimeError("disk on fire")

    monkeypatch.setattr(store, "serialize_turtle", explode)
    with pytest.raises(RuntimeError, match="disk on fire"):
        save_kb(two_domain_kb(), path)
    assert path.read_bytes() == before
    assert sorted(os.listdir(tmp_path)) == ["kb.ttl"]


def test_a_failure_mid_write_leaves_the_old_file_untouched(tmp_path, monkeypatch):
    path = tmp_path / "kb.ttl"
    save_kb(import_into(Graph(), "bw", BLOCKS), path)
    before = path.read_bytes()

    def fail_fsync(fd):
        raise OSError("fsync failed")

    monkeypatch.setattr(store.os, "fsync", fail_fsync)
    with pytest.raises(KBError, match=re.escape(f"{path}: error: cannot write the KB: fsync failed")):
        save_kb(two_domain_kb(), path)
    assert path.read_bytes() == before
    assert sorted(os.listdir(tmp_path)) == ["kb.ttl"]


def test_save_creates_the_folder(tmp_path):
    path = tmp_path / "out" / "deeper" / "kb.ttl"
    save_kb(import_into(Graph(), "bw", BLOCKS), path)
    assert extract_domain(load_kb(path), "bw") == BLOCKS


def test_an_unwritable_place_is_a_kb_error(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(KBError, match="cannot write the KB"):
        save_kb(Graph(), blocker / "kb.ttl")


@pytest.mark.parametrize("name, text, where", [
    ("kb.ttl", '@prefix a: <http://x/> .\n\na:b a:c .\n', "kb.ttl:3: error: syntax error: objectList expected"),
    ("kb.ttl", '@prefix a: <http://x/> .\na:b a:c "open .\n', "kb.ttl:2: error: syntax error: newline found in string literal"),
    ("kb.nt", '<http://x/a> <http://x/b> <http://x/c> .\n<http://x/a> <b> .\n', "kb.nt:2: error: syntax error: Invalid line"),
    ("kb.rdf", "<rdf:RDF xmlns:rdf='http://www.w3.org/1999/02/22-rdf-syntax-ns#'>\n<x>\n</rdf:RDF>", "kb.rdf:3:2: error: syntax error: mismatched tag"),
])
def test_syntax_errors_name_file_and_line(tmp_path, name, text, where):
    path = tmp_path / name
    path.write_text(text)
    with pytest.raises(KBError) as caught:
        load_kb(path)
    assert str(caught.value).startswith(f"{tmp_path}/{where}")


def test_unknown_suffix_is_refused(tmp_path):
    with pytest.raises(KBError, match=re.escape("unknown KB file type '.json'")):
        load_kb(tmp_path / "kb.json")


# ---------------------------------------------------------------------------
# Editing


def test_import_returns_a_new_graph():
    empty = Graph()
    graph = import_into(empty, "bw", BLOCKS)
    assert len(empty) == 0 and extract_domain(graph, "bw") == BLOCKS


def test_an_existing_id_is_refused_without_replace():
    graph = two_domain_kb()
    with pytest.raises(KBError, match=re.escape(
            "the KB already holds a domain with id 'bw'; --replace would overwrite it")):
        import_into(graph, "bw", KITCHEN)


def test_replace_removes_every_triple_of_the_old_domain_and_its_problems():
    graph = two_domain_kb()
    replaced = import_into(graph, "kitchen", BLOCKS, replace=True)
    assert extract_domain(replaced, "kitchen") == BLOCKS
    assert list_problems(replaced, "kitchen") == []
    assert set(replaced) == set(import_into(import_into(Graph(), "bw", BLOCKS), "kitchen", BLOCKS))


def test_remove_domain_keeps_the_others_intact():
    graph = two_domain_kb()
    removed = remove_domain(graph, "kitchen")
    assert list_domains(removed) == ["bw"]
    assert set(removed) == set(import_into(Graph(), "bw", BLOCKS))
    assert not [t for t in removed for term in t if str(term).startswith(KB + "kitchen/")]
    with pytest.raises(KBError, match="no domain with id 'kitchen'"):
        remove_domain(removed, "kitchen")


def test_problems_keep_their_stored_order():
    graph = import_into(Graph(), "kitchen", KITCHEN, (KITCHEN_PROBLEM_2, KITCHEN_PROBLEM))
    assert list_problems(graph, "kitchen") == ["kp2", "kp"]


def test_import_problem_appends_and_replaces():
    graph = import_into(Graph(), "kitchen", KITCHEN, (KITCHEN_PROBLEM_2,))
    graph = import_problem(graph, "kitchen", KITCHEN_PROBLEM)
    assert list_problems(graph, "kitchen") == ["kp2", "kp"]
    with pytest.raises(KBError, match=re.escape("already has a problem named 'kp'; --replace")):
        import_problem(graph, "kitchen", KITCHEN_PROBLEM)
    changed = KITCHEN_PROBLEM.__class__(**{**KITCHEN_PROBLEM.__dict__, "metric": None})
    graph = import_problem(graph, "kitchen", changed, replace=True)
    assert list_problems(graph, "kitchen") == ["kp2", "kp"]
    assert extract_problem(graph, "kitchen", "kp") == changed


def test_remove_problem():
    graph = two_domain_kb()
    graph = remove_problem(graph, "kitchen", "KP")
    assert list_problems(graph, "kitchen") == ["kp2"]
    assert extract_problem(graph, "kitchen", "kp2") == KITCHEN_PROBLEM_2
    assert extract_domain(graph, "kitchen") == KITCHEN


def test_problem_names_must_be_unique():
    with pytest.raises(KBError, match="two problems for 'kitchen' are named 'kp' and 'KP'"):
        import_into(Graph(), "kitchen", KITCHEN,
                    (KITCHEN_PROBLEM, KITCHEN_PROBLEM.__class__(**{**KITCHEN_PROBLEM.__dict__, "name": "KP"})))


def test_a_problem_needs_its_domain():
    with pytest.raises(KBError, match="no domain with id 'nope' in the KB to add problem 'kp' to"):
        import_problem(Graph(), "nope", KITCHEN_PROBLEM)
