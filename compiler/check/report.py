"""Findings: what a check reports instead of raising.

A wrong input is a report, not a crash (pySHACL's ``validate`` returns
conforms + results the same way).  Every check returns a ``Report``; only a
broken tool or broken shapes raise.  The formatters here are the only place
findings become text, JSON or GitHub workflow annotations.
"""
from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from typing import Iterable

ERROR, WARNING = "error", "warning"


@dataclass(frozen=True, order=True)
class Finding:
    """One problem found in a KB.

    ``check`` names the check that found it (``reason``, ``shacl``,
    ``compile``); ``code`` is a stable identifier of the invariant (e.g. the
    SHACL shape's local name, ``inconsistent``, ``unsatisfiable-class``);
    ``focus`` the CURIE of the offending node; ``breadcrumb`` the path from
    the domain down to it where known; ``related`` other IRIs involved (e.g.
    the axioms or individuals of an inconsistency)."""

    file: str
    check: str
    code: str
    message: str
    focus: str = ""
    breadcrumb: tuple[str, ...] = ()
    related: tuple[str, ...] = ()
    severity: str = ERROR
    domain: str = ""

    def where(self) -> str:
        crumbs = " > ".join(self.breadcrumb) if self.breadcrumb else self.focus
        return ": ".join(p for p in (self.file, crumbs) if p)


@dataclass(frozen=True)
class Report:
    findings: tuple[Finding, ...] = ()
    checked: tuple[str, ...] = field(default=())  # what was checked, for the summary

    @property
    def ok(self) -> bool:
        return not any(f.severity == ERROR for f in self.findings)

    def __add__(self, other: "Report") -> "Report":
        return Report(self.findings + other.findings, self.checked + other.checked)


def merge(reports: Iterable[Report]) -> Report:
    out = Report()
    for r in reports:
        out = out + r
    return out


def sorted_findings(findings: Iterable[Finding]) -> list[Finding]:
    """Deterministic order: by file, domain, check, focus, code, message."""
    return sorted(set(findings), key=lambda f: (f.file, f.domain, f.check, f.focus, f.code, f.message))


def format_text(report: Report) -> str:
    lines = []
    for f in sorted_findings(report.findings):
        related = f" (involves {', '.join(f.related)})" if f.related else ""
        node = f" at {f.focus}" if f.breadcrumb and f.focus else ""
        lines.append(f"{f.where()}: {f.severity}: [{f.check}/{f.code}] {_one_line(f.message)}"
                     f"{node}{related}")
    errors = sum(f.severity == ERROR for f in report.findings)
    warnings = len(report.findings) - errors
    summary = f"{errors} error(s), {warnings} warning(s)"
    if report.checked:
        summary += f" in {', '.join(report.checked)}"
    return "\n".join([*lines, summary]) + "\n"


def format_json(report: Report) -> str:
    doc = {"ok": report.ok, "checked": list(report.checked),
           "findings": [asdict(f) for f in sorted_findings(report.findings)]}
    return json.dumps(doc, indent=2, sort_keys=True) + "\n"


def format_github(report: Report) -> str:
    """GitHub workflow commands: ``::error file=F,title=T::message``."""
    lines = []
    for f in sorted_findings(report.findings):
        title = f"owl2pddl {f.check}/{f.code}"
        where = " > ".join(f.breadcrumb) if f.breadcrumb else f.focus
        message = f"{where}: {f.message}" if where else f.message
        lines.append(f"::{f.severity} file={_prop(f.file)},title={_prop(title)}::{_data(message)}")
    return "\n".join(lines) + ("\n" if lines else "")


def _one_line(text: str) -> str:
    return " ".join(text.split())


def _data(text: str) -> str:
    # GitHub's escaping of a workflow command's message.
    return _one_line(text).replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def _prop(text: str) -> str:
    return _data(text).replace(":", "%3A").replace(",", "%2C")


FORMATTERS = {"text": format_text, "json": format_json, "github": format_github}


def format_report(report: Report, fmt: str = "text") -> str:
    return FORMATTERS[fmt](report)

