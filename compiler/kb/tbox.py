"""The shipped TBox, ``ontologies/planning.ttl``, for reasoners and tests."""
from __future__ import annotations

from importlib import resources

from rdflib import Graph


def tbox_text() -> str:
    """The Turtle text of the owl2pddl planning ontology."""
    return resources.files("owl2pddl.ontologies").joinpath("planning.ttl").read_text("utf-8")


def load_tbox() -> Graph:
    """The planning ontology as a new graph."""
    return Graph().parse(data=tbox_text(), format="turtle")
