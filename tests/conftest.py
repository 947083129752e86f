"""Shared test fixtures: where the IPC corpus lies, and its pairs.

The corpus is test data, not part of the product: it sits beside the
checkout at ../shared/corpus (override with OWL2PDDL_CORPUS).
"""
from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

REPO = Path(__file__).resolve().parent.parent


def corpus_dir() -> Path:
    return Path(os.environ.get("OWL2PDDL_CORPUS", REPO.parent / "shared" / "corpus"))


def corpus_pairs() -> list[tuple[str, Path, list[Path]]]:
    """(name, domain file, problem files) for every corpus folder, sorted."""
    root = corpus_dir()
    if not root.is_dir():
        return []
    pairs = []
    for folder in sorted(p for p in root.iterdir() if p.is_dir()):
        domains = sorted(folder.glob("domain.pddl")) or sorted(folder.glob("*domain.pddl"))
        if not domains:
            continue
        problems = sorted(p for p in folder.glob("*.pddl") if p not in domains)
        pairs.append((folder.name, domains[0], problems))
    return pairs


def require_corpus() -> None:
    if not corpus_pairs():
        pytest.skip(f"IPC corpus not found at {corpus_dir()} (set OWL2PDDL_CORPUS)")


@pytest.fixture(scope="session")
def corpus():
    require_corpus()
    return corpus_pairs()


# Property tests: a few hundred examples per CI run, fewer while developing.
_QUIET = [HealthCheck.too_slow, HealthCheck.data_too_large]
settings.register_profile("ci", max_examples=300, deadline=None, suppress_health_check=_QUIET)
settings.register_profile("dev", max_examples=100, deadline=None, suppress_health_check=_QUIET)
settings.load_profile("ci" if os.environ.get("CI") else "dev")
