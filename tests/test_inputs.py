"""Unsafe or oversized input is refused before any parser reads it."""
from __future__ import annotations

import pytest

from owl2pddl.cli import main
from owl2pddl.errors import Owl2PddlError
from owl2pddl.kb.store import load_kb

SECRET = "TOP-SECRET-7f3a9c"
RDF_HEAD = ('<rdf:RDF xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#" '
            'xmlns:ex="http://example.org/">\n')


def xml(doctype: str, body: str) -> str:
    return (f'<?xml version="1.0"?>\n{doctype}\n{RDF_HEAD}'
            f'<rdf:Description rdf:about="http://example.org/a"><ex:p>{body}</ex:p>'
            '</rdf:Description>\n</rdf:RDF>\n')


def billion_laughs() -> str:
    decls, prev = ['<!ENTITY lol0 "lol">'], "lol0"
    for i in range(1, 10):
        decls.append(f'<!ENTITY lol{i} "{("&" + prev + ";") * 10}">')
        prev = f"lol{i}"
    return xml("<!DOCTYPE rdf:RDF [\n" + "\n".join(decls) + "\n]>", "&lol9;")


@pytest.fixture
def secret_file(tmp_path):
    path = tmp_path / "secret.txt"
    path.write_text(SECRET + "\n")
    return path


def hostile_files(tmp_path, secret_file):
    uri = secret_file.as_uri()
    cases = {
        "xxe.rdf": xml(f'<!DOCTYPE rdf:RDF [ <!ENTITY xxe SYSTEM "{uri}"> ]>', "&xxe;"),
        "xxe-public.rdf": xml(f'<!DOCTYPE rdf:RDF [ <!ENTITY xxe PUBLIC "-//x" "{uri}"> ]>', "&xxe;"),
        "external-dtd.rdf": xml(f'<!DOCTYPE rdf:RDF SYSTEM "{uri}">', "x"),
        "param.rdf": xml(f'<!DOCTYPE rdf:RDF [ <!ENTITY % p SYSTEM "{uri}"> %p; ]>', "x"),
        "laughs.rdf": billion_laughs(),
    }
    for name, text in cases.items():
        (tmp_path / name).write_text(text)
    return [tmp_path / name for name in cases]


@pytest.mark.parametrize("index,message", [
    (0, r"xxe\.rdf:2: error: unsafe XML: external entity 'xxe' is refused"),
    (1, r"xxe-public\.rdf:2: error: unsafe XML: external entity 'xxe' is refused"),
    (2, r"external-dtd\.rdf:2: error: unsafe XML: an external DTD is refused"),
    (3, r"param\.rdf:2: error: unsafe XML: parameter entities are refused"),
    (4, r"laughs\.rdf:4: error: unsafe XML: entity 'lol1' refers to other entities"),
])
def test_hostile_rdfxml_is_refused(tmp_path, secret_file, index, message):
    path = hostile_files(tmp_path, secret_file)[index]
    with pytest.raises(Owl2PddlError, match=message):
        load_kb(path)


def test_no_output_ever_shows_the_local_file(tmp_path, secret_file, capsys):
    for path in hostile_files(tmp_path, secret_file):
        for argv in (["compile", "--kb", str(path), "--domain", "x"],
                     ["import", str(tmp_path / "none.pddl"), "--kb", str(path)]):
            code = main(argv)
            out, err = capsys.readouterr()
            assert code == 2
            assert SECRET not in out + err


def test_harmless_namespace_entities_as_protege_writes_them_pass(tmp_path):
    path = tmp_path / "protege.rdf"
    path.write_text(xml('<!DOCTYPE rdf:RDF [ <!ENTITY ex "http://example.org/"> ]>', "&ex;"))
    graph = load_kb(path)
    assert "http://example.org/" in {str(o) for o in graph.objects()}


def test_a_file_over_the_size_limit_is_refused_unread(tmp_path, capsys):
    big = tmp_path / "big.pddl"
    big.write_text("(define (domain d))" + " " * 5000)
    code = main(["--max-input-bytes", "1000", "roundtrip", str(big)])
    assert code == 2
    assert capsys.readouterr().err == (f"{big}: error: file is 5019 bytes, over the input limit of "
                                       "1000 bytes (raise it with --max-input-bytes)\n")
    kb = tmp_path / "big.ttl"
    kb.write_text("#" * 2000)
    with pytest.raises(Owl2PddlError, match="over the input limit of 1000 bytes"):
        load_kb(kb, max_bytes=1000)


def test_turtle_syntax_errors_give_file_and_line(tmp_path):
    path = tmp_path / "kb.ttl"
    path.write_text("@prefix ex: <http://example.org/> .\nex:a ex:b ex:c .\nex:a ex:b .\n")
    with pytest.raises(Owl2PddlError, match=rf"^{path}:3: error: syntax error"):
        load_kb(path)


def test_rdfxml_syntax_errors_give_file_and_line(tmp_path):
    path = tmp_path / "kb.rdf"
    path.write_text(f'<?xml version="1.0"?>\n{RDF_HEAD}<rdf:Description>\n</rdf:RDF>\n')
    with pytest.raises(Owl2PddlError, match=rf"^{path}:4:\d+: error: syntax error"):
        load_kb(path)


def test_pddl_that_is_not_utf8_is_a_located_error(tmp_path, capsys):
    path = tmp_path / "d.pddl"
    path.write_bytes(b"(define (domain d)\n (:predicates (p\xff)))")
    assert main(["roundtrip", str(path)]) == 2
    assert capsys.readouterr().err == f"{path}:2: error: not UTF-8 text (byte 35)\n"
