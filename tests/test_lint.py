"""``owl2pddl lint`` and the consistency gate of ``owl2pddl compile``, run
as a user runs them: real SHACL shapes, real HermiT, real files."""
from __future__ import annotations

import json
import shutil
from pathlib import Path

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


# ---------------------------------------------------------------------------
# Every broken KB of the shapes and reasoner tests, through the command line

from test_reason import BROKEN, broken_verdicts, needs_hermit  # noqa: E402
from test_shapes import BREAKS, tiny_kb  # noqa: E402


def lint_json(capsys, *argv) -> tuple[int, dict]:
    code = main(["lint", "--format", "json", *map(str, argv)])
    return code, json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("case", BREAKS, ids=[b.name for b in BREAKS])
def test_each_broken_kb_of_the_shapes_fails_lint_with_its_own_code(case, tmp_path, cache, capsys):
    graph = tiny_kb()
    case.edit(graph)
    path = tmp_path / "kb.ttl"
    save_kb(graph, path)
    code, doc = lint_json(capsys, "--no-reason", path)
    assert code == 1 and doc["ok"] is False
    assert {f["code"] for f in doc["findings"] if f["check"] == "shacl"} == {case.code}
    assert any(f["focus"] == case.focus for f in doc["findings"] if f["code"] == case.code)
    assert {f["file"] for f in doc["findings"]} == {str(path)}


@needs_hermit
@pytest.mark.parametrize("breaker, base, focus, words", BROKEN, ids=[b[0].__name__ for b in BROKEN])
def test_each_broken_kb_of_the_reasoner_fails_lint_with_its_finding(breaker, base, focus, words, tmp_path,
                                                                   tmp_path_factory, monkeypatch, capsys):
    # HermiT's verdicts shared with test_reason, which reasons over the same KBs
    monkeypatch.setenv("OWL2PDDL_CACHE_DIR", str(broken_verdicts(tmp_path_factory).directory))
    graph = base()
    breaker(graph)
    path = tmp_path / "kb.ttl"
    save_kb(graph, path)
    code, doc = lint_json(capsys, path)
    assert code == 1 and doc["ok"] is False
    (mine,) = [f for f in doc["findings"] if f["check"] == "reason"]
    assert (mine["code"], mine["focus"]) == ("inconsistent", focus)
    assert all(word in mine["message"] for word in words), mine["message"]


# ---------------------------------------------------------------------------
# The cache: what a second lint does not do again


def _refuse(what):
    def refuse(*args, **kwargs):
        raise AssertionError(f"{what} ran")
    return refuse


@needs_hermit
def test_linting_an_unchanged_file_again_parses_and_checks_nothing(kb, cache, capsys, monkeypatch):
    import pyshacl

    from owl2pddl.check import reason_hermit
    from owl2pddl.kb import store

    misname(kb)
    code, first = lint_json(capsys, kb)
    assert code == 1 and first["findings"]
    monkeypatch.setattr(store, "load_kb", _refuse("parsing the KB"))
    monkeypatch.setattr(pyshacl, "validate", _refuse("pySHACL"))
    monkeypatch.setattr(reason_hermit, "run_hermit", _refuse("HermiT"))
    assert lint_json(capsys, kb) == (code, first)
    copy = kb.with_name("copy.ttl")  # the same bytes under another name
    shutil.copyfile(kb, copy)
    code, doc = lint_json(capsys, copy)
    assert code == 1 and {f["file"] for f in doc["findings"]} == {str(copy)}
    assert [dict(f, file="") for f in doc["findings"]] == [dict(f, file="") for f in first["findings"]]


@needs_hermit
def test_editing_one_domain_checks_that_domain_again_only(tmp_path, cache, capsys, monkeypatch):
    import pyshacl

    from owl2pddl.check import reason_hermit
    from owl2pddl.check.reason_modules import kb_id_of

    path = tmp_path / "kb.ttl"
    for kb_id in ("a", "b"):
        assert main(["import", str(EXAMPLE / "domain.pddl"), str(EXAMPLE / "p01.pddl"),
                     "--kb", str(path), "--as", kb_id]) == 0
    assert main(["lint", str(path)]) == 0
    graph = load_kb(path)
    graph.set((URIRef(f"{V.KB_BASE}b/action/stack"), V.pddlName, Literal("9 stack")))
    save_kb(graph, path)
    validated, reasoned = [], []
    real_validate, real_hermit = pyshacl.validate, reason_hermit.run_hermit

    def validate(data, **kwargs):
        validated.append(sorted({kb_id_of(s) for s in data.subjects() if kb_id_of(s)}))
        return real_validate(data, **kwargs)

    def hermit(documents, **kwargs):
        reasoned.append(len(documents))
        return real_hermit(documents, **kwargs)

    monkeypatch.setattr(pyshacl, "validate", validate)
    monkeypatch.setattr(reason_hermit, "run_hermit", hermit)
    capsys.readouterr()
    code, doc = lint_json(capsys, path)
    assert code == 1 and {f["domain"] for f in doc["findings"]} == {"b"}
    assert validated == [["b"]] and reasoned == [2]  # the TBox and b's module, once


def test_no_cache_reads_and_writes_no_verdict(kb, tmp_path, cache, capsys):
    misname(kb)
    assert main(["lint", "--no-reason", "--no-cache", str(kb)]) == 1
    assert not (tmp_path / "cache").exists()
    assert main(["lint", "--no-reason", str(kb)]) == 1
    assert (tmp_path / "cache").exists()


def test_the_code_fingerprint_covers_every_module_lint_runs(kb, tmp_path):
    """A stored verdict is keyed by the judging code (``check.cache``); a
    module that linting loads but the fingerprint leaves out could change
    the findings without changing the key."""
    import subprocess
    import sys

    from owl2pddl.check.cache import fingerprint_files

    probe = ("import json, sys\n"
             "from owl2pddl.cli import main\n"
             f"main(['lint', '--no-cache', {str(kb)!r}])\n"
             "print(json.dumps(sorted((n, m.__file__) for n, m in list(sys.modules.items())\n"
             "      if n.startswith('owl2pddl') and getattr(m, '__file__', None))))\n")
    proc = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    loaded = json.loads(proc.stdout.splitlines()[-1])
    covered = {Path(str(f)).resolve() for _, f in fingerprint_files()}
    # the command line formats a report (after the cache); shapes and
    # ontologies are data packages, their files covered one by one
    unjudging = ("owl2pddl.cli", "owl2pddl.commands", "owl2pddl.shapes", "owl2pddl.ontologies")
    outside = {file for name, file in loaded
               if Path(file).resolve() not in covered
               and not any(name == u or name.startswith(u + ".") for u in unjudging)}
    assert not outside, sorted(map(str, outside))
