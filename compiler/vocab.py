"""Namespaces and ontology terms: the one module that spells an IRI.

``PLAN`` is the Planning Ontology (PlanOnto v2.0) namespace, which the PlanOwl
extension shares; ``O2P`` holds what owl2pddl adds for the rest of the IPC's
PDDL.  ``ontologies/planning.ttl`` declares every term listed here and
nothing else (``tests/test_ontology.py`` checks both directions).

The tables at the end map a PDDL operator, as the IR spells it, to the class
of the node that stores it.  Each table is a bijection.
"""
from __future__ import annotations

from types import MappingProxyType
from typing import Mapping

from rdflib import Namespace, URIRef
from rdflib.namespace import OWL, RDF, RDFS, XSD

__all__ = ["PLAN", "O2P", "KB_BASE", "ONTOLOGY_IRI", "OWL", "RDF", "RDFS", "XSD"]

PLAN = Namespace("https://purl.org/ai4s/ontology/planning#")
O2P = Namespace("https://w3id.org/owl2pddl/ontology#")

#: The ontology (TBox) IRI of ``ontologies/planning.ttl``.
ONTOLOGY_IRI = URIRef("https://w3id.org/owl2pddl/ontology")

#: Every KB individual lives under ``KB_BASE + kb_id + "/"``.
KB_BASE = "https://w3id.org/owl2pddl/kb/"

#: Prefixes bound in saved knowledge bases and used for CURIEs in messages.
PREFIXES: Mapping[str, str] = MappingProxyType({
    "plan": str(PLAN), "o2p": str(O2P), "owl": str(OWL), "rdf": str(RDF),
    "rdfs": str(RDFS), "xsd": str(XSD),
})

# ---------------------------------------------------------------------------
# PlanOnto v2.0 classes and properties (reused IRIs)

PlanningDomain = PLAN.PlanningDomain
PlanningProblem = PLAN.PlanningProblem
DomainAction = PLAN.DomainAction
ActionParameter = PLAN.ActionParameter
ActionPrecondition = PLAN.ActionPrecondition
ActionEffect = PLAN.ActionEffect
DomainPredicate = PLAN.DomainPredicate
DomainConstant = PLAN.DomainConstant
DomainRequirement = PLAN.DomainRequirement
ProblemObject = PLAN.ProblemObject
State = PLAN.State
InitialState = PLAN.InitialState
GoalState = PLAN.GoalState
Plan = PLAN.Plan
Planner = PLAN.Planner

hasAction = PLAN.hasAction
hasPredicate = PLAN.hasPredicate
hasParameter = PLAN.hasParameter
hasPrecondition = PLAN.hasPrecondition
hasEffect = PLAN.hasEffect
hasRequirement = PLAN.hasRequirement
hasConstant = PLAN.hasConstant
hasProblem = PLAN.hasProblem
hasObject = PLAN.hasObject
hasInitialState = PLAN.hasInitialState
hasGoalState = PLAN.hasGoalState
hasPlan = PLAN.hasPlan
hasHighRelevancePlanner = PLAN.hasHighRelevancePlanner
hasMediumRelevancePlanner = PLAN.hasMediumRelevancePlanner
hasLowRelevancePlanner = PLAN.hasLowRelevancePlanner

# PlanOwl extension (same namespace, as the paper extends PlanOnto)
FormulaNode = PLAN.FormulaNode
LogicalConnective = PLAN.LogicalConnective
And = PLAN.And
Or = PLAN.Or
Not = PLAN.Not
AtomicFormula = PLAN.AtomicFormula
AssignmentEffect = PLAN.AssignmentEffect

hasRootNode = PLAN.hasRootNode
assignsFluent = PLAN.assignsFluent
assignsValue = PLAN.assignsValue
belongsToDomain = PLAN.belongsToDomain
hasArgumentIndex = PLAN.hasArgumentIndex
hasDomainDescription = PLAN.hasDomainDescription
hasSyntax = PLAN.hasSyntax

# ---------------------------------------------------------------------------
# owl2pddl classes

# terms, types and declarations
PDDLObject = O2P.PDDLObject
Term = O2P.Term
Variable = O2P.Variable
QuantifiedVariable = O2P.QuantifiedVariable
SignatureParameter = O2P.SignatureParameter
DerivedParameter = O2P.DerivedParameter
TypeDeclaration = O2P.TypeDeclaration
EitherType = O2P.EitherType
EitherMember = O2P.EitherMember
number = O2P.number  # the individual standing for PDDL's built-in type "number"
Function = O2P.Function
ParameterizedElement = O2P.ParameterizedElement

# structures and sections
InstantaneousAction = O2P.InstantaneousAction
DurativeAction = O2P.DurativeAction
DerivedPredicate = O2P.DerivedPredicate
FormulaContainer = O2P.FormulaContainer
DurationConstraint = O2P.DurationConstraint
TrajectoryConstraints = O2P.TrajectoryConstraints
Metric = O2P.Metric
MinimizeMetric = O2P.MinimizeMetric
MaximizeMetric = O2P.MaximizeMetric

# conditions (goal descriptions)
Condition = O2P.Condition
Imply = O2P.Imply
QuantifiedFormula = O2P.QuantifiedFormula
Exists = O2P.Exists
Forall = O2P.Forall
Equality = O2P.Equality
NumericComparison = O2P.NumericComparison
LessThan = O2P.LessThan
LessThanOrEqual = O2P.LessThanOrEqual
GreaterThan = O2P.GreaterThan
GreaterThanOrEqual = O2P.GreaterThanOrEqual
NumericEquality = O2P.NumericEquality
Preference = O2P.Preference
TimedCondition = O2P.TimedCondition
AtStart = O2P.AtStart
AtEnd = O2P.AtEnd
OverAll = O2P.OverAll
TrajectoryConstraint = O2P.TrajectoryConstraint
AtEndConstraint = O2P.AtEndConstraint
Always = O2P.Always
Sometime = O2P.Sometime
Within = O2P.Within
AtMostOnce = O2P.AtMostOnce
SometimeAfter = O2P.SometimeAfter
SometimeBefore = O2P.SometimeBefore
AlwaysWithin = O2P.AlwaysWithin
HoldDuring = O2P.HoldDuring
HoldAfter = O2P.HoldAfter

# effects
Effect = O2P.Effect
ConjunctiveEffect = O2P.ConjunctiveEffect
PropositionalEffect = O2P.PropositionalEffect
AddEffect = O2P.AddEffect
DeleteEffect = O2P.DeleteEffect
NumericEffect = O2P.NumericEffect
AssignEffect = O2P.AssignEffect
IncreaseEffect = O2P.IncreaseEffect
DecreaseEffect = O2P.DecreaseEffect
ScaleUpEffect = O2P.ScaleUpEffect
ScaleDownEffect = O2P.ScaleDownEffect
ConditionalEffect = O2P.ConditionalEffect
UniversalEffect = O2P.UniversalEffect
TimedEffect = O2P.TimedEffect
AtStartEffect = O2P.AtStartEffect
AtEndEffect = O2P.AtEndEffect

# numeric expressions and term references
NumericExpression = O2P.NumericExpression
NumberLiteral = O2P.NumberLiteral
FunctionTerm = O2P.FunctionTerm
ArithmeticExpression = O2P.ArithmeticExpression
Sum = O2P.Sum
Difference = O2P.Difference
Product = O2P.Product
Quotient = O2P.Quotient
DurationVariable = O2P.DurationVariable
TotalTime = O2P.TotalTime
IsViolated = O2P.IsViolated
TermReference = O2P.TermReference

# initial state
InitialFact = O2P.InitialFact
FluentInitialization = O2P.FluentInitialization
TimedInitialLiteral = O2P.TimedInitialLiteral

# ---------------------------------------------------------------------------
# owl2pddl properties

# object properties: the domain and problem level
hasTypeDeclaration = O2P.hasTypeDeclaration
hasFunction = O2P.hasFunction
hasDerivedPredicate = O2P.hasDerivedPredicate
hasTrajectoryConstraints = O2P.hasTrajectoryConstraints
hasDurationConstraint = O2P.hasDurationConstraint
hasMetric = O2P.hasMetric
hasInitialFact = O2P.hasInitialFact
belongsToProblem = O2P.belongsToProblem
eitherType = O2P.eitherType
hasMember = O2P.hasMember
bindsVariable = O2P.bindsVariable
derivesPredicate = O2P.derivesPredicate

# object properties: formula trees (every one is a sub-property of hasChild)
hasChild = O2P.hasChild
hasOperand = O2P.hasOperand
hasAntecedent = O2P.hasAntecedent
hasConsequent = O2P.hasConsequent
hasBody = O2P.hasBody
hasCondition = O2P.hasCondition
hasArgument = O2P.hasArgument
hasFluentTerm = O2P.hasFluentTerm
hasValueExpression = O2P.hasValueExpression
hasNumericBound = O2P.hasNumericBound
hasTime = O2P.hasTime

# object properties: references out of a tree
refersToTerm = O2P.refersToTerm
refersToPredicate = O2P.refersToPredicate
refersToFunction = O2P.refersToFunction

# data properties
kbId = O2P.kbId
hasPosition = O2P.hasPosition
lexicalForm = O2P.lexicalForm
preferenceName = O2P.preferenceName
domainName = O2P.domainName

# annotation properties (they may point at classes without punning)
pddlName = O2P.pddlName
declaredType = O2P.declaredType
declaresType = O2P.declaresType
parentType = O2P.parentType
memberType = O2P.memberType
definesType = O2P.definesType
groundedBy = O2P.groundedBy  # a predicate's geometric relation (owl2pddl.kb.grounding)

# ---------------------------------------------------------------------------
# PDDL operators -> node classes


def _table(pairs: dict) -> Mapping[str, URIRef]:
    assert len(set(pairs.values())) == len(pairs), "operator tables are bijections"
    return MappingProxyType(pairs)


COMPARISON_CLASSES = _table({
    "<": LessThan, "<=": LessThanOrEqual, ">": GreaterThan,
    ">=": GreaterThanOrEqual, "=": NumericEquality,
})
ARITH_CLASSES = _table({"+": Sum, "-": Difference, "*": Product, "/": Quotient})
NUMERIC_EFFECT_CLASSES = _table({
    "assign": AssignEffect, "increase": IncreaseEffect, "decrease": DecreaseEffect,
    "scale-up": ScaleUpEffect, "scale-down": ScaleDownEffect,
})
TIMED_CONDITION_CLASSES = _table({"start": AtStart, "end": AtEnd, "all": OverAll})
TIMED_EFFECT_CLASSES = _table({"start": AtStartEffect, "end": AtEndEffect})
MODAL_CLASSES = _table({
    "at-end": AtEndConstraint, "always": Always, "sometime": Sometime,
    "within": Within, "at-most-once": AtMostOnce,
    "sometime-after": SometimeAfter, "sometime-before": SometimeBefore,
    "always-within": AlwaysWithin, "hold-during": HoldDuring, "hold-after": HoldAfter,
})
METRIC_CLASSES = _table({"minimize": MinimizeMetric, "maximize": MaximizeMetric})
