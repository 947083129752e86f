"""``owl2pddl lint`` and the consistency gate of ``owl2pddl compile``, run
as a user runs them: real SHACL shapes, real HermiT, real files."""
from __future__ import annotations

import json
import shutil

import pytest
from rdflib import Literal, URIRef

from owl2pddl.cli import main
from owl2pddl.kb.store import load_kb, save_kb
from owl2pddl import vocab as V

from conftest import REPO, corpus_pairs

EXAMPLE = REPO / "examples" / "blocksworld"
needs_java = pytest.mark.skipif(shutil.which("java") is None, reason="HermiT needs java on PATH")


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("OWL2PDDL_CACHE_DIR", str(tmp_path / "cache"))


@pytest.fixture
def kb(tmp_path, capsys):
    path = tmp_path / "kb.ttl"
    assert main(["import", str(EXAMPLE / "domain.pddl"), str(EXAMPLE / "p01.pddl"),
                 "--kb", str(path)]) == 0
    capsys.readouterr()
    return path


def clash(path):
    """Give object ``red`` of p01 a second, sibling type: block and robot
    are disjoint, so HermiT finds the KB inconsistent (SHACL does not)."""
    graph = load_kb(path)
    red = URIRef(f"{V.KB_BASE}blocksworld/problem/p01/object/red")
    graph.add((red, V.RDF.type, URIRef(f"{V.KB_BASE}blocksworld/type/robot")))
    save_kb(graph, path)


def misname(path):
    """An action name that is no PDDL identifier: a SHACL finding."""
    graph = load_kb(path)
    stack = URIRef(f"{V.KB_BASE}blocksworld/action/stack")
    graph.set((stack, V.pddlName, Literal("9 stack")))
    save_kb(graph, path)


@needs_java
def test_a_clean_kb_lints_clean(kb, cache, capsys):
    assert main(["lint", str(kb)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("0 error(s), 0 warning(s) in ") and str(kb) in out


@needs_java
def test_an_inconsistent_kb_is_a_finding_naming_the_individual(kb, cache, capsys):
    clash(kb)
    assert main(["lint", str(kb)]) == 1
    out = capsys.readouterr().out
    assert "[reason/inconsistent]" in out and "blocksworld:problem/p01/object/red" in out


def test_a_structural_break_is_a_shacl_finding_in_every_format(kb, cache, capsys):
    misname(kb)
    assert main(["lint", "--no-reason", str(kb)]) == 1
    text = capsys.readouterr().out
    assert "blocksworld:action/stack" in text and "[shacl/" in text
    assert main(["lint", "--no-reason", "--format", "json", str(kb)]) == 1
    doc = json.loads(capsys.readouterr().out)
    assert doc["ok"] is False and any(f["focus"] == "blocksworld:action/stack" for f in doc["findings"])
    assert main(["lint", "--no-reason", "--format", "github", str(kb)]) == 1
    lines = capsys.readouterr().out.splitlines()
    assert lines and all(line.startswith(f"::error file={kb},title=owl2pddl ") for line in lines)


def test_an_unreadable_kb_exits_2_and_the_others_are_still_linted(kb, tmp_path, cache, capsys):
    broken = tmp_path / "broken.ttl"
    broken.write_text("@prefix ex: <http://example.org/> .\nex:a ex:b .\n")
    assert main(["lint", "--no-reason", str(broken), str(kb)]) == 2
    out = capsys.readouterr().out
    assert f"{broken}: error: [load/unreadable]" in out or f"{broken}:2" in out
    assert out.rstrip().endswith(f"{broken}, {kb}") or (str(broken) in out and str(kb) in out)


def test_an_unknown_domain_is_bad_input(kb, cache, capsys):
    assert main(["lint", "--no-reason", "--domain", "nosuch", str(kb)]) == 2
    assert "no domain nosuch in the KB (it holds: blocksworld)" in capsys.readouterr().out


@needs_java
def test_the_gate_refuses_to_compile_with_exit_1_and_no_check_skips_it(kb, tmp_path, cache, capsys):
    clash(kb)
    out_dir = tmp_path / "out"
    assert main(["compile", "--kb", str(kb), "--domain", "blocksworld", "-o", str(out_dir)]) == 1
    err = capsys.readouterr().err
    assert "[reason/inconsistent]" in err and "--no-check" in err
    assert not out_dir.exists()
    assert main(["compile", "--kb", str(kb), "--domain", "blocksworld", "--no-check",
                 "-o", str(out_dir)]) == 0
    assert (out_dir / "domain.pddl").is_file()


@needs_java
@pytest.mark.slow
def test_every_kb_imported_from_the_corpus_lints_clean(tmp_path, cache, capsys):
    pairs = corpus_pairs()
    if not pairs:
        pytest.skip("no corpus")
    path = tmp_path / "corpus.ttl"
    for name, domain, problems in pairs:
        assert main(["import", str(domain), *map(str, problems), "--kb", str(path),
                     "--as", name.replace("/", "-")]) == 0
    capsys.readouterr()
    code = main(["lint", str(path)])
    out = capsys.readouterr().out
    assert code == 0, out
