"""``:requirements`` of a UP problem, derived from its ``ProblemKind``.

The table is UP's own ``PDDLWriter`` one, so that both writers declare the
same flags, with one addition: ``forall`` effects need
``:conditional-effects`` (PDDL 1.2 puts them there; UP's writer omits it).
"""
from __future__ import annotations

import unified_planning.model as upm

#: (requirement, the ProblemKind features any of which calls for it), in
#: the order UP's writer emits them.
REQUIREMENT_FEATURES: tuple[tuple[str, tuple[str, ...]], ...] = (
    (":negative-preconditions", ("NEGATIVE_CONDITIONS",)),
    (":disjunctive-preconditions", ("DISJUNCTIVE_CONDITIONS",)),
    (":equality", ("EQUALITIES",)),
    (":numeric-fluents", ("INT_FLUENTS", "REAL_FLUENTS", "FLUENTS_IN_ACTIONS_COST")),
    (":conditional-effects", ("CONDITIONAL_EFFECTS", "FORALL_EFFECTS")),
    (":existential-preconditions", ("EXISTENTIAL_CONDITIONS",)),
    (":constraints", ("TRAJECTORY_CONSTRAINTS", "STATE_INVARIANTS")),
    (":universal-preconditions", ("UNIVERSAL_CONDITIONS",)),
    (":durative-actions", ("CONTINUOUS_TIME", "DISCRETE_TIME")),
    (":duration-inequalities", ("DURATION_INEQUALITIES",)),
    (":action-costs", ("ACTIONS_COST", "PLAN_LENGTH")),
)


def requirements_of(problem: upm.Problem, typed: bool) -> tuple[str, ...]:
    """``:strips``, ``:typing`` when ``typed``, then the table's flags, then
    ``:timed-initial-literals`` (``:timed-initial-effects`` when a timed
    effect sets a number), as UP's writer does."""
    features_present = set(problem.kind.features)
    out = [":strips"] + ([":typing"] if typed else [])
    out += [req for req, features in REQUIREMENT_FEATURES
            if features_present & set(features)]
    if "TIMED_EFFECTS" in features_present:
        numeric = any(not e.fluent.type.is_bool_type()
                      for el in problem.timed_effects.values() for e in el)
        out.append(":timed-initial-effects" if numeric else ":timed-initial-literals")
    return tuple(out)
