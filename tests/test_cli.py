"""The command line as a user runs it: import, compile, roundtrip, exit
codes, messages, atomic KB writes, and the README's quick start."""
from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from owl2pddl.cli import main

from conftest import REPO, corpus_pairs

EXAMPLE = REPO / "examples" / "blocksworld"
PAIRS = corpus_pairs()
IDS = [p[0] for p in PAIRS]


def run(capsys, *argv: str) -> tuple[int, str, str]:
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


# --- the corpus -------------------------------------------------------------


@pytest.mark.parametrize("name,domain_file,problem_files", PAIRS, ids=IDS)
def test_roundtrip_loses_nothing_on_the_corpus(capsys, name, domain_file, problem_files):
    code, out, err = run(capsys, "roundtrip", domain_file, *problem_files)
    assert (code, err) == (0, ""), out + err
    assert out.startswith("roundtrip ok")


@pytest.mark.parametrize("name,domain_file,problem_files", PAIRS, ids=IDS)
def test_compile_import_compile_is_byte_identical(capsys, tmp_path, name, domain_file, problem_files):
    problem = problem_files[-1]
    kb1, kb2 = tmp_path / "kb1.ttl", tmp_path / "kb2.ttl"
    assert run(capsys, "import", domain_file, problem, "--kb", kb1, "--as", "x")[0] == 0
    pname = _problem_name(problem)
    assert run(capsys, "compile", "--kb", kb1, "--domain", "x", "--problem", pname, "-o", tmp_path / "a")[0] == 0
    a_dom, a_prob = tmp_path / "a" / "domain.pddl", tmp_path / "a" / "problem.pddl"
    assert run(capsys, "import", a_dom, a_prob, "--kb", kb2, "--as", "x")[0] == 0
    assert run(capsys, "compile", "--kb", kb2, "--domain", "x", "--problem", pname, "-o", tmp_path / "b")[0] == 0
    assert (tmp_path / "b" / "domain.pddl").read_bytes() == a_dom.read_bytes()
    assert (tmp_path / "b" / "problem.pddl").read_bytes() == a_prob.read_bytes()


def _problem_name(path: Path) -> str:
    return re.search(r"\(\s*problem\s+([^\s)]+)", path.read_text(), re.I).group(1)


def test_two_domains_with_one_name_live_side_by_side_under_as(capsys, tmp_path, corpus):
    transports = [p for p in corpus if p[0].startswith("transport")]
    kb = tmp_path / "kb.ttl"
    for i, (_, dom, probs) in enumerate(transports):
        assert run(capsys, "import", dom, *probs, "--kb", kb, "--as", f"transport{i}")[0] == 0
    for i, (_, dom, _) in enumerate(transports):
        code, out, _ = run(capsys, "compile", "--kb", kb, "--domain", f"transport{i}")
        assert code == 0
        from owl2pddl.pddl.parser import parse_domain
        assert parse_domain(out) == parse_domain(dom.read_text())


# --- import ---------------------------------------------------------------


def test_importing_the_same_files_twice_gives_byte_identical_turtle(capsys, tmp_path):
    files = [EXAMPLE / "domain.pddl", EXAMPLE / "p01.pddl"]
    for kb in ("a.ttl", "b.ttl"):
        assert run(capsys, "import", *files, "--kb", tmp_path / kb)[0] == 0
    assert (tmp_path / "a.ttl").read_bytes() == (tmp_path / "b.ttl").read_bytes()


def test_an_existing_id_is_refused_unless_replace(capsys, tmp_path):
    kb = tmp_path / "kb.ttl"
    assert run(capsys, "import", EXAMPLE / "domain.pddl", "--kb", kb)[0] == 0
    before = kb.read_bytes()
    code, _, err = run(capsys, "import", EXAMPLE / "domain.pddl", "--kb", kb)
    assert code == 2 and "blocksworld" in err and "--replace" in err
    assert kb.read_bytes() == before
    code, _, _ = run(capsys, "import", EXAMPLE / "domain.pddl", EXAMPLE / "p02.pddl", "--kb", kb, "--replace")
    assert code == 0
    assert run(capsys, "compile", "--kb", kb, "--domain", "blocksworld", "--problem", "p02")[0] == 0


def test_a_failed_import_leaves_the_kb_as_it_was(capsys, tmp_path):
    kb = tmp_path / "kb.ttl"
    assert run(capsys, "import", EXAMPLE / "domain.pddl", EXAMPLE / "p01.pddl", "--kb", kb)[0] == 0
    before = kb.read_bytes()
    bad = tmp_path / "bad.pddl"
    bad.write_text("(define (problem bad) (:domain blocksworld) (:init (on a)))")
    code, _, err = run(capsys, "import", EXAMPLE / "domain.pddl", bad, "--kb", kb, "--as", "other")
    assert code == 2 and err.count("\n") == 1
    assert kb.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.pddl", "kb.ttl"]  # no temp left


# --- compile --------------------------------------------------------------


def test_compile_writes_domain_and_problem_files(capsys, tmp_path):
    kb = tmp_path / "kb.ttl"
    run(capsys, "import", EXAMPLE / "domain.pddl", EXAMPLE / "p01.pddl", EXAMPLE / "p02.pddl", "--kb", kb)
    code, out, _ = run(capsys, "compile", "--kb", kb, "--domain", "blocksworld", "--problem", "P01",
                       "-o", tmp_path / "out")
    assert code == 0 and "domain.pddl" in out
    assert "(define (problem p01)" in (tmp_path / "out" / "problem.pddl").read_text()
    assert "(:action unstack" in (tmp_path / "out" / "domain.pddl").read_text()


@pytest.mark.parametrize("argv,message", [
    (["--domain", "nosuch"], r"nosuch"),
    (["--domain", "blocksworld", "--problem", "p99"], r"p99"),
])
def test_compile_of_an_unknown_id_is_a_clear_error(capsys, tmp_path, argv, message):
    kb = tmp_path / "kb.ttl"
    run(capsys, "import", EXAMPLE / "domain.pddl", EXAMPLE / "p01.pddl", "--kb", kb)
    code, _, err = run(capsys, "compile", "--kb", kb, *argv)
    assert code == 2 and re.search(message, err) and err.count("\n") == 1


def test_compile_of_a_missing_kb_is_a_clear_error(capsys, tmp_path):
    code, _, err = run(capsys, "compile", "--kb", tmp_path / "none.ttl", "--domain", "x")
    assert code == 2 and err == f"{tmp_path / 'none.ttl'}: error: no such knowledge base file\n"


# --- bad input, exit codes, start-up ----------------------------------------


def test_bad_pddl_exits_2_with_one_line_and_no_traceback(tmp_path):
    bad = tmp_path / "d.pddl"
    bad.write_text("(define (domain d)\n  (:predicates (p ?x)\n")
    proc = subprocess.run([sys.executable, "-m", "owl2pddl.cli", "roundtrip", str(bad)],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr == f"{bad}:2:3: error: unbalanced parentheses: this '(' is never closed\n"


def test_a_missing_file_exits_2(capsys, tmp_path):
    code, _, err = run(capsys, "roundtrip", tmp_path / "nope.pddl")
    assert code == 2 and err == f"{tmp_path / 'nope.pddl'}: error: cannot read file: No such file or directory\n"


def test_help_is_fast_and_imports_nothing_heavy():
    probe = ("import sys, contextlib, io\n"
             "from owl2pddl.cli import main\n"
             "with contextlib.redirect_stdout(io.StringIO()):\n"
             "    try: main(['--help'])\n"
             "    except SystemExit: pass\n"
             "heavy = {'torch', 'pybullet', 'owlready2', 'pyshacl', 'rdflib', 'unified_planning',"
             " 'lark', 'sentence_transformers', 'jpype'}\n"
             "print(sorted(heavy & set(sys.modules)))\n")
    proc = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, check=True)
    assert proc.stdout.strip() == "[]"


# --- the README's quick start ---------------------------------------------


def _demo_commands() -> list[list[str]]:
    """The owl2pddl commands of ``make demo``, joined across line breaks,
    with the Makefile's ``$(DEMO_SCENE)`` filled in."""
    text = (REPO / "Makefile").read_text().replace("\\\n", " ")
    scene = re.search(r"^DEMO_SCENE \?= (.*)$", text, re.M).group(1)
    block = text.split("\ndemo:", 1)[1].split("\n\n", 1)[0].replace("$(DEMO_SCENE)", scene)
    return [shlex.split(line.strip())[1:] for line in block.splitlines()
            if line.strip().startswith("$(BIN)/owl2pddl")]


@pytest.mark.slow
def test_the_quick_start_demo_commands_work(capsys, tmp_path, monkeypatch):
    """make demo: a scene, then the main job on it, executed to its goal."""
    import json

    readme = (REPO / "README.md").read_text()
    assert "make demo" in readme and "make test" in readme
    commands = _demo_commands()
    assert [c[0] for c in commands] == ["scene", "run"]
    monkeypatch.chdir(tmp_path)
    for argv in commands:
        code, out, err = run(capsys, *argv)
        assert code == 0, err
    assert json.loads((tmp_path / "out" / "run" / "run.json").read_text())["status"] == "done"
    execution = json.loads((tmp_path / "out" / "run" / "attempt-01" / "execution.json").read_text())
    assert execution["ok"] and execution["ground_truth_goal_reached"]
    assert (tmp_path / "out" / "run" / "execution.gif").read_bytes()[:6] == b"GIF89a"


# --- compile --instruction ---------------------------------------------------


def test_compile_by_instruction_reads_the_kb_once_and_compiles_the_selected_domain(capsys, tmp_path,
                                                                                  monkeypatch):
    from test_select import BagOfWords

    from owl2pddl import select
    from owl2pddl.kb import store

    monkeypatch.setenv("OWL2PDDL_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(select, "load_encoder", lambda model=None: BagOfWords())
    kb = tmp_path / "kb.ttl"
    run(capsys, "import", EXAMPLE / "domain.pddl", EXAMPLE / "p01.pddl", "--kb", kb,
        "--description", "A robot arm stacks and unstacks blocks on a table.")
    loads = []
    real = store.load_kb
    monkeypatch.setattr(store, "load_kb", lambda *a, **k: loads.append(a) or real(*a, **k))
    code, out, err = run(capsys, "compile", "--kb", kb, "--instruction", "stack the blocks on the table",
                         "--threshold", "0", "--problem", "p01")
    assert code == 0, err
    assert err.startswith("owl2pddl: selected blocksworld (") and len(loads) == 1
    code, alone, _ = run(capsys, "compile", "--kb", kb, "--domain", "blocksworld", "--problem", "p01")
    assert code == 0 and out == alone


def test_lint_of_a_missing_kb_file_is_unreadable_input(capsys, tmp_path):
    code, out, _ = run(capsys, "lint", "--no-reason", tmp_path / "none.ttl")
    assert code == 2
    missing = tmp_path / "none.ttl"
    assert out.splitlines()[0] == f"{missing}: error: [load/unreadable] no such knowledge base file"
