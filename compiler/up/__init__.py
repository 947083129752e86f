"""The bridge between the IR and Unified Planning (UP), both ways.

    to_up(domain, problem)  -> unified_planning.model.Problem
    from_up(up_problem)     -> (ir.Domain, ir.Problem)

``to_up`` builds what UP's own ``PDDLReader`` builds from the same PDDL;
``from_up`` builds IR that our writer turns into PDDL which that reader
reads back as the same ``Problem``.  The ``*_with_names`` variants also
return the ``NameMap`` between PDDL and UP names, and accept one to keep
names stable across a round trip.  What each direction keeps and loses is
stated in ``lower.py`` and ``lift.py``; ``pddl_normal_form`` states what
any PDDL text loses of a UP problem.
"""
from owl2pddl.up.lift import FromUpOptions, from_up, from_up_with_names
from owl2pddl.up.lower import to_up, to_up_with_names
from owl2pddl.up.names import NameMap
from owl2pddl.up.normal_form import pddl_normal_form

__all__ = ["FromUpOptions", "NameMap", "from_up", "from_up_with_names", "pddl_normal_form",
           "to_up", "to_up_with_names"]
