"""The IR <-> Unified Planning bridge: the public entry points.

The implementation lives in ``owl2pddl.up`` (one module per direction);
this module is the stable name the rest of owl2pddl imports.
"""
from owl2pddl.up import (
    FromUpOptions, NameMap, from_up, from_up_with_names, pddl_normal_form, to_up,
    to_up_with_names,
)

__all__ = ["FromUpOptions", "NameMap", "from_up", "from_up_with_names", "pddl_normal_form",
           "to_up", "to_up_with_names"]
