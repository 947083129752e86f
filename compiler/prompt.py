"""Step 2 of the pipeline: the prompt for the VLM, rendered from Jinja2
templates in ``templates/``.

    (domain text, glosses, instruction, detections, reasons) -> prompt text

A prompt is a pure function of :class:`PromptInputs`: the same inputs give
the same bytes (glosses and counts are sorted, nothing reads a clock or the
environment).  ``problem.j2`` is the whole prompt; ``task.j2`` is its fixed
part and ``recovery.j2`` the section added after a refused answer.  A user
may pass another template folder: it is searched first, so overriding one
file is enough.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping, Optional, Sequence

from .errors import Owl2PddlError
from .reasons import Reason

DEFAULT_TEMPLATE = "problem.j2"

#: The gloss kinds in the order a prompt lists them, with their headings.
GLOSS_KINDS = (("types", "types"), ("constants", "constants"), ("predicates", "predicates"),
               ("functions", "functions"), ("actions", "actions"))


@dataclass(frozen=True)
class PromptInputs:
    """Everything a prompt is made of; nothing else reaches the template.

    ``glosses`` maps a kind (types, predicates, actions, ...) to name -> plain
    words, as :func:`owl2pddl.kb.glosses.read_glosses` returns them;
    ``detected`` maps a class to how many objects of it a detector saw;
    ``reasons`` are why the previous answer (``previous_problem``) was
    refused; ``attempt`` counts from 1."""

    kb_id: str
    domain_name: str
    domain_text: str
    instruction: str
    glosses: Mapping[str, Mapping[str, str]] = field(default_factory=dict)
    has_constants: bool = False
    detected: Mapping[str, int] = field(default_factory=dict)
    reasons: Sequence[Reason] = ()
    previous_problem: Optional[str] = None
    attempt: int = 1
    budget: int = 1


def render(inputs: PromptInputs, template: str = DEFAULT_TEMPLATE,
           template_dir: Optional[str | Path] = None) -> str:
    """The prompt text for ``inputs``."""
    env = _environment(str(template_dir) if template_dir else None)
    import jinja2

    try:
        tmpl = env.get_template(template)
    except jinja2.TemplateNotFound as exc:
        raise Owl2PddlError(f"no prompt template named {exc.name!r}",
                            str(template_dir or "templates")) from None
    except jinja2.TemplateSyntaxError as exc:
        raise Owl2PddlError(f"template syntax error: {exc.message}",
                            f"{exc.filename or exc.name}:{exc.lineno}") from None
    try:
        text = tmpl.render(**_variables(inputs))
    except jinja2.UndefinedError as exc:
        raise Owl2PddlError(f"template uses an unknown input: {exc.message}", template) from None
    return _tidy(text)


def _variables(inputs: PromptInputs) -> dict:
    glosses = []
    for kind, heading in GLOSS_KINDS:
        entries = inputs.glosses.get(kind) or {}
        if entries:
            glosses.append((heading, sorted(entries.items())))
    return {
        "kb_id": inputs.kb_id,
        "domain_name": inputs.domain_name,
        "domain_text": inputs.domain_text,
        "instruction": " ".join(inputs.instruction.split()),
        "glosses": glosses,
        "has_constants": inputs.has_constants,
        "detected": sorted(inputs.detected.items()),
        "reasons": list(inputs.reasons),
        "previous_problem": inputs.previous_problem,
        "attempt": inputs.attempt,
        "budget": inputs.budget,
    }


def _tidy(text: str) -> str:
    """No trailing spaces, no runs of blank lines, one final newline."""
    lines = [line.rstrip() for line in text.splitlines()]
    out: list[str] = []
    for line in lines:
        if line or (out and out[-1]):
            out.append(line)
    while out and not out[-1]:
        out.pop()
    return "\n".join(out) + "\n"


_ENVIRONMENTS: dict = {}


def _environment(template_dir: Optional[str]):
    if template_dir not in _ENVIRONMENTS:
        import jinja2

        loaders = [jinja2.FileSystemLoader(template_dir)] if template_dir else []
        loaders.append(jinja2.FileSystemLoader(str(_bundled_templates())))
        _ENVIRONMENTS[template_dir] = jinja2.Environment(
            loader=jinja2.ChoiceLoader(loaders), undefined=jinja2.StrictUndefined,
            trim_blocks=True, lstrip_blocks=True, keep_trailing_newline=True,
            autoescape=False)
    return _ENVIRONMENTS[template_dir]


def _bundled_templates() -> Path:
    from importlib.resources import files

    return Path(str(files("owl2pddl.templates")))


def inputs_for(graph, kb_id: str, domain, domain_text: str, instruction: str, **extra) -> PromptInputs:
    """:class:`PromptInputs` for a domain read from a KB ``graph`` (glosses
    from its rdfs:comment), plus ``extra`` fields."""
    from .kb.glosses import read_glosses

    return PromptInputs(kb_id=kb_id, domain_name=domain.name, domain_text=domain_text,
                        instruction=instruction, glosses=read_glosses(graph, kb_id),
                        has_constants=bool(domain.constants), **extra)
