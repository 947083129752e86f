"""Structured reasons: why a stage of the pipeline refused its input.

A reason travels, unchanged, from the check that found it to the recovery
section of the next prompt, to the run's saved artefacts and to the exit
code.  It is data, never a formatted string: ``message`` is the one sentence
a person (or a model) reads; ``code`` is the stable id that tests and tools
match on; ``details`` carries what the message was made from.

Stages, in pipeline order: ``select`` (no domain of the KB fits the
instruction), ``extract`` (no PDDL in the reply), ``parse``
(syntax), ``check`` (against the domain), ``detect`` (against what the
detector saw), ``plan`` (no plan found, with reachability facts),
``validate`` (the plan failed UP's validator), ``execute`` (the simulation
did not do what the action promised).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping

STAGES = ("select", "extract", "parse", "check", "detect", "plan", "validate", "execute")


@dataclass(frozen=True)
class Reason:
    stage: str
    code: str
    message: str
    where: str = ""
    details: Mapping[str, Any] = field(default_factory=dict, compare=False, hash=False)

    def __post_init__(self) -> None:
        if self.stage not in STAGES:
            raise ValueError(f"unknown stage {self.stage!r}; one of {', '.join(STAGES)}")

    def to_dict(self) -> dict:
        out = {"stage": self.stage, "code": self.code, "message": self.message}
        if self.where:
            out["where"] = self.where
        if self.details:
            out["details"] = dict(self.details)
        return out

    @classmethod
    def from_dict(cls, doc: Mapping[str, Any]) -> "Reason":
        return cls(doc["stage"], doc["code"], doc["message"], doc.get("where", ""),
                   dict(doc.get("details", {})))

    def __str__(self) -> str:
        where = f"{self.where}: " if self.where else ""
        return f"{where}{self.stage}/{self.code}: {self.message}"
