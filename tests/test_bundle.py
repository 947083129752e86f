"""The bundled KB: built from ontologies/domains, committed, the default."""
from __future__ import annotations

import json

import pytest

from owl2pddl.cli import main
from owl2pddl.errors import KBError
from owl2pddl.kb.bundle import build_bundled_kb, bundled_kb_path, domain_sources
from owl2pddl.kb.extract import list_domains
from owl2pddl.kb.glosses import read_glosses
from owl2pddl.kb.store import load_kb, serialize_kb

IDS = sorted(p.name for p in domain_sources().iterdir() if (p / "domain.pddl").is_file())


@pytest.fixture(scope="module")
def bundled():
    return load_kb(bundled_kb_path())


def test_the_committed_kb_is_exactly_what_the_sources_build():
    assert serialize_kb(build_bundled_kb()) == bundled_kb_path().read_bytes(), \
        "ontologies/robots.ttl is stale: run python -m owl2pddl.kb.bundle"


def test_it_holds_the_fifteen_robot_domains(bundled):
    assert len(IDS) == 15 and list_domains(bundled) == IDS


@pytest.mark.parametrize("kb_id", IDS)
def test_every_gloss_of_meta_json_is_stored_as_a_comment(bundled, kb_id):
    meta = json.loads((domain_sources() / kb_id / "meta.json").read_text())
    stored = read_glosses(bundled, kb_id)
    expected = {kind: {k.lower(): " ".join(v.split()) for k, v in entries.items()}
                for kind, entries in meta["glosses"].items() if entries}
    assert {kind: {k.lower(): v for k, v in e.items()} for kind, e in stored.items()} == expected


def test_compile_without_kb_uses_the_bundled_domains(capsys):
    assert main(["compile", "--domain", "blocksworld", "--no-check"]) == 0
    assert "(define (domain blocksworld)" in capsys.readouterr().out


def test_a_gloss_for_an_undeclared_name_is_refused(tmp_path, capsys):
    src = domain_sources() / "blocksworld"
    glosses = tmp_path / "g.json"
    glosses.write_text(json.dumps({"predicates": {"levitating": "floats"}}))
    code = main(["import", str(src / "domain.pddl"), "--kb", str(tmp_path / "kb.ttl"),
                 "--glosses", str(glosses)])
    assert code == 2
    assert capsys.readouterr().err == ("blocksworld:glosses: error: gloss for undeclared "
                                       "predicate 'levitating'\n")
    assert not (tmp_path / "kb.ttl").exists()


@pytest.mark.parametrize("kb_id", ["blocksworld", "hanoi", "object-arrangement"])
def test_import_of_a_meta_json_stores_its_grounding_as_the_bundle_does(tmp_path, kb_id, bundled):
    """A user KB built with `import --glosses meta.json` perceives scenes as
    the bundled one does: the same o2p:groundedBy on the same predicates."""
    from owl2pddl.kb.grounding import read_grounding

    src = domain_sources() / kb_id
    kb = tmp_path / "kb.ttl"
    assert main(["import", str(src / "domain.pddl"), "--kb", str(kb), "--as", kb_id,
                 "--glosses", str(src / "meta.json")]) == 0
    mine = load_kb(kb)
    assert read_grounding(mine, kb_id) == read_grounding(bundled, kb_id) != {}
    assert read_glosses(mine, kb_id) == read_glosses(bundled, kb_id)


def test_a_grounding_by_an_unknown_relation_is_refused(tmp_path, capsys):
    src = domain_sources() / "blocksworld"
    meta = tmp_path / "meta.json"
    meta.write_text(json.dumps({"glosses": {}, "grounding": {"on": "levitating-above"}}))
    code = main(["import", str(src / "domain.pddl"), "--kb", str(tmp_path / "kb.ttl"),
                 "--glosses", str(meta)])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and "levitating-above" in err, err
    assert not (tmp_path / "kb.ttl").exists()
