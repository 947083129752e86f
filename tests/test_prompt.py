"""The VLM prompt: a pure function of its inputs, with every section the
paper's Figures 6 and 7 name, for every bundled domain."""
from __future__ import annotations

import dataclasses

import pytest

from owl2pddl.errors import Owl2PddlError
from owl2pddl.kb.backend import open_kb
from owl2pddl.kb.bundle import bundled_kb_path
from owl2pddl.kb.extract import extract_domain, list_domains
from owl2pddl.pddl.parser import parse_domain
from owl2pddl.pddl.writer import write_domain
from owl2pddl.prompt import PromptInputs, inputs_for, render
from owl2pddl.reasons import Reason

GRAPH = open_kb(str(bundled_kb_path())).read_all()
DOMAINS = list_domains(GRAPH)


def _inputs(kb_id: str, **extra) -> PromptInputs:
    domain = extract_domain(GRAPH, kb_id)
    return inputs_for(GRAPH, kb_id, domain, write_domain(domain), "put all the fruits in the bowl",
                      **extra)


@pytest.mark.parametrize("kb_id", DOMAINS)
def test_prompt_holds_the_domain_its_glosses_and_the_instruction(kb_id):
    inputs = _inputs(kb_id)
    text = render(inputs)
    # The domain file, verbatim, in a pddl block: a model can copy its names.
    block = text.split("```pddl\n", 1)[1].split("```", 1)[0]
    assert parse_domain(block, "<prompt>") == extract_domain(GRAPH, kb_id)
    # Every gloss the KB holds is stated, under its own name.
    for kind, entries in inputs.glosses.items():
        for name, gloss in entries.items():
            assert f"- `{name}`: {gloss}" in text, (kind, name)
    assert '"put all the fruits in the bowl"' in text
    assert "previous answer" not in text and "detector found" not in text


def test_prompt_is_a_pure_function_of_its_inputs():
    a, b = _inputs("object-arrangement"), _inputs("object-arrangement")
    assert render(a) == render(b)
    reordered = dataclasses.replace(a, glosses={k: dict(reversed(list(v.items())))
                                                for k, v in reversed(list(a.glosses.items()))},
                                    detected={"bowl": 1, "apple": 2})
    same = dataclasses.replace(a, detected={"apple": 2, "bowl": 1})
    assert render(reordered) == render(same)
    assert render(a).endswith("code block.\n") and "  \n" not in render(a)


def test_recovery_section_states_each_reason_and_the_previous_file():
    reasons = (Reason("detect", "extra-objects", "You declared 4 apples; the detector sees 3.",
                      details={"class": "apple"}),
               Reason("parse", "syntax", "A ')' is missing at the end of :init.", "reply:7:3"))
    text = render(_inputs("object-arrangement", reasons=reasons, attempt=2, budget=3,
                          detected={"apple": 3, "bowl": 1},
                          previous_problem="(define (problem p) (:domain object-arrangement))"))
    assert "refused (attempt 1 of 3)" in text
    assert "- [detect/extra-objects]: You declared 4 apples; the detector sees 3." in text
    assert "- [parse/syntax] at reply:7:3: A ')' is missing at the end of :init." in text
    assert "- 3 × `apple`" in text and "- 1 × `bowl`" in text
    assert "(define (problem p) (:domain object-arrangement))" in text
    # The recovery section comes after the instruction, the final ask last.
    assert text.index("## The instruction") < text.index("## Your previous answer")
    assert text.rstrip().endswith("in one ```pddl code block.")


def test_a_user_template_folder_overrides_one_file(tmp_path):
    (tmp_path / "task.j2").write_text("Write a PDDL problem for {{ domain_name }}.\n")
    text = render(_inputs("hanoi"), template_dir=tmp_path)
    assert text.startswith("Write a PDDL problem for hanoi.\n")
    assert "## The planning domain" in text  # the rest is the bundled template


def test_template_faults_are_one_line_errors(tmp_path):
    with pytest.raises(Owl2PddlError, match="no prompt template named 'nope.j2'"):
        render(_inputs("hanoi"), template="nope.j2")
    (tmp_path / "bad.j2").write_text("{% if %}\n")
    with pytest.raises(Owl2PddlError, match=r"bad.j2:1: error: template syntax error"):
        render(_inputs("hanoi"), template="bad.j2", template_dir=tmp_path)
    (tmp_path / "typo.j2").write_text("{{ instrucion }}\n")
    with pytest.raises(Owl2PddlError, match="unknown input"):
        render(_inputs("hanoi"), template="typo.j2", template_dir=tmp_path)
