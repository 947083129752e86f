"""The bundled knowledge base: the robot domains we wrote, shipped in the
wheel and used when no ``--kb`` is given.

Sources live in ``ontologies/domains/<id>/`` (``domain.pddl``, problems
``p*.pddl``, ``meta.json`` with the description, glosses and the geometric
grounding of predicates, see ``grounding``); the KB built
from them is committed as ``ontologies/robots.ttl`` so that a user needs no
build step.  ``python -m owl2pddl.kb.bundle`` rebuilds it; a test checks
that the committed file is exactly what the sources give.
"""
from __future__ import annotations

import json
import sys
from importlib import resources
from pathlib import Path

from rdflib import Graph

from ..errors import KBError

BUNDLED_NAME = "robots.ttl"


def bundled_kb_path() -> Path:
    return Path(str(resources.files("owl2pddl.ontologies").joinpath(BUNDLED_NAME)))


def domain_sources() -> Path:
    return Path(str(resources.files("owl2pddl.ontologies").joinpath("domains")))


def build_bundled_kb(sources: Path | None = None) -> Graph:
    """Import every ``sources/<id>/`` folder, in id order, into a new KB."""
    from ..driver import read_pddl
    from .store import import_into, new_kb

    sources = sources or domain_sources()
    graph = new_kb()
    for folder in sorted(p for p in sources.iterdir() if (p / "domain.pddl").is_file()):
        meta = _meta(folder)
        problems = sorted(folder.glob("p*.pddl"))
        domain, parsed = read_pddl(str(folder / "domain.pddl"), [str(p) for p in problems])
        graph = import_into(graph, meta["id"], domain, parsed, description=meta["description"],
                            glosses=meta.get("glosses"), grounding=meta.get("grounding"))
    return graph


def _meta(folder: Path) -> dict:
    path = folder / "meta.json"
    try:
        meta = json.loads(path.read_text("utf-8"))
    except (OSError, ValueError) as exc:
        raise KBError(f"cannot read the domain's meta.json: {exc}", file=str(path)) from None
    if meta.get("id") != folder.name or not meta.get("description"):
        raise KBError("meta.json needs the folder's name as 'id' and a 'description'", file=str(path))
    return meta


def main() -> int:
    from .store import save_kb

    target = Path(sys.argv[1]) if len(sys.argv) > 1 else bundled_kb_path()
    save_kb(build_bundled_kb(), target)
    print(f"wrote {target}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
