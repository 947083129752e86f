"""Which Unified Planning planner to run: installed ones, the KB's advice, the domain's features.

    installed_planners()              one-shot planners UP can load here
    planner_hints(graph, kb_id)       PlanOnto's has{High,Medium,Low}RelevancePlanner
    choose_planner(domain, hints)     the first hint that is installed and fits,
                                      else Fast Downward (classical) or ENHSP (numeric)

Planning uses UP's global environment with its credits stream turned off,
so no planner's advertisement lands on stdout, where ``owl2pddl plan``
prints the plan.  (A private ``Environment`` would leave the global one
alone, but UP 1.3's plan validator then mixes the two and fails.)
"""
from __future__ import annotations

from functools import lru_cache
from typing import Sequence

from . import ir
from .errors import Owl2PddlError

#: Planners preferred by default, in order; the first installed one that
#: supports the domain's features is taken.
DEFAULT_ORDER = ("fast-downward", "enhsp", "enhsp-any")

#: Other spellings of planner names, as a KB may hold them (PlanOnto names
#: planners as the IPC did).
ALIASES = {
    "fd": "fast-downward", "fastdownward": "fast-downward", "lama": "fast-downward",
    "lama-first": "fast-downward", "lama-2011": "fast-downward", "fast-downward-lama": "fast-downward",
    "fd-opt": "fast-downward-opt", "enhsp-2020": "enhsp", "enhsp-20": "enhsp",
}


@lru_cache(maxsize=1)
def environment():
    """The UP environment every planning call of owl2pddl uses."""
    from unified_planning.environment import get_environment

    env = get_environment()
    env.credits_stream = None
    return env


def installed_planners() -> tuple[str, ...]:
    """Names of the one-shot planners UP can load, in UP's order (meta
    engines such as ``oversubscription[...]`` left out: they need more than
    a problem)."""
    factory = environment().factory
    return tuple(n for n in factory.engines
                 if "[" not in n and factory.engine(n).is_oneshot_planner())


def normalise(name: str) -> str:
    """A planner name as UP spells it, from a KB's or a user's spelling."""
    key = "-".join(name.strip().lower().replace("_", " ").split())
    return ALIASES.get(key, key)


def check_planner(name: str) -> str:
    """``name`` as installed, or an error listing what is."""
    installed = installed_planners()
    if name in installed:
        return name
    if normalise(name) in installed:
        return normalise(name)
    raise Owl2PddlError(f"unknown planner '{name}'; installed planners: {', '.join(installed)}",
                        "planner")


def choose_planner(domain: ir.Domain, kb_hint: Sequence[str] = ()) -> str:
    """The planner for ``domain``: the first of ``kb_hint`` (planners the KB
    says suit it, best first) that is installed and supports the domain's
    features, else the first of ``DEFAULT_ORDER`` that does."""
    from .up_bridge import to_up

    kind = to_up(domain, environment=environment()).kind
    installed = installed_planners()
    factory = environment().factory
    fits = [n for n in installed if factory.engine(n).supports(kind)]
    for name in (*(normalise(h) for h in kb_hint), *DEFAULT_ORDER):
        if name in fits:
            return name
    if fits:
        return fits[0]
    raise Owl2PddlError(f"no installed planner supports domain '{domain.name}' (features: "
                        f"{', '.join(sorted(kind.features))}); installed: {', '.join(installed)}",
                        "planner")


def planner_hints(graph, kb_id: str) -> tuple[str, ...]:
    """The planners the KB relates domain ``kb_id`` to, high relevance
    first, each level sorted; a planner is named by its ``rdfs:label``, else
    by the last segment of its IRI."""
    from rdflib import URIRef

    from . import vocab as V
    from .kb.iri import domain_iri

    node = domain_iri(kb_id)
    out: list[str] = []
    for prop in (V.hasHighRelevancePlanner, V.hasMediumRelevancePlanner, V.hasLowRelevancePlanner):
        level = set()
        for planner in graph.objects(node, prop):
            label = next(iter(sorted(str(x) for x in graph.objects(planner, V.RDFS.label))), None)
            if label is None and isinstance(planner, URIRef):
                label = str(planner).rstrip("/#").replace("#", "/").rsplit("/", 1)[-1]
            if label:
                level.add(label)
        out.extend(name for name in sorted(level) if name not in out)
    return tuple(out)
