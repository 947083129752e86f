"""Which ontology class stores which IR node, and which nodes a slot admits.

Shared by populate and extract so the two directions cannot drift: a tree
node has exactly one *kind class* (a leaf class of the TBox); an IR class
with an operator (``Comparison``, ``Arith``, ``NumericEffect``, ``Timed``,
``TimedEffect``, ``Modal``) has one kind class per operator.  Term
references (``Var`` in a numeric expression, ``Const`` as a fluent's value)
share ``o2p:TermReference``; what it points at says which.

A *slot* is the set of IR classes a position in a tree admits, following the
type annotations of ``owl2pddl.ir``.
"""
from __future__ import annotations

from types import MappingProxyType
from typing import Mapping, Optional

from rdflib import URIRef

from .. import ir
from .. import vocab as V

#: IR classes stored under one fixed kind class.
_FIXED: Mapping[type, URIRef] = MappingProxyType({
    ir.Atom: V.AtomicFormula, ir.Equals: V.Equality, ir.Not: V.Not,
    ir.And: V.And, ir.Or: V.Or, ir.Imply: V.Imply, ir.Exists: V.Exists,
    ir.Forall: V.Forall, ir.Preference: V.Preference,
    ir.AndEffect: V.ConjunctiveEffect, ir.AddEffect: V.AddEffect,
    ir.DelEffect: V.DeleteEffect, ir.When: V.ConditionalEffect,
    ir.ForallEffect: V.UniversalEffect,
    ir.NumberLit: V.NumberLiteral, ir.FuncTerm: V.FunctionTerm,
    ir.DurationVar: V.DurationVariable, ir.TotalTime: V.TotalTime,
    ir.IsViolated: V.IsViolated, ir.Var: V.TermReference, ir.Const: V.TermReference,
    ir.FluentInit: V.FluentInitialization, ir.TimedInit: V.TimedInitialLiteral,
})

#: IR classes whose kind class depends on an operator field.
_BY_OPERATOR: Mapping[type, tuple[str, Mapping[str, URIRef]]] = MappingProxyType({
    ir.Comparison: ("op", V.COMPARISON_CLASSES),
    ir.Arith: ("op", V.ARITH_CLASSES),
    ir.NumericEffect: ("op", V.NUMERIC_EFFECT_CLASSES),
    ir.Timed: ("when", V.TIMED_CONDITION_CLASSES),
    ir.TimedEffect: ("when", V.TIMED_EFFECT_CLASSES),
    ir.Modal: ("op", V.MODAL_CLASSES),
})


def _reverse() -> Mapping[URIRef, tuple[type, Optional[str]]]:
    table: dict[URIRef, tuple[type, Optional[str]]] = {}
    for cls, kind in _FIXED.items():
        if kind != V.TermReference:
            table[kind] = (cls, None)
    table[V.TermReference] = (ir.Var, None)  # refined by what it refers to
    for cls, (_, classes) in _BY_OPERATOR.items():
        for op, kind in classes.items():
            table[kind] = (cls, op)
    return MappingProxyType(table)


#: Kind class -> (IR class, operator or None).
IR_OF_KIND = _reverse()


def kind_class(node: object) -> Optional[URIRef]:
    """The kind class storing ``node``, or ``None`` for a value that is no
    tree node (or carries an operator the IR does not define)."""
    fixed = _FIXED.get(type(node))
    if fixed is not None:
        return fixed
    entry = _BY_OPERATOR.get(type(node))
    if entry is None:
        return None
    field, classes = entry
    return classes.get(getattr(node, field))


# ---------------------------------------------------------------------------
# Slots

FORMULA = frozenset({ir.Atom, ir.Equals, ir.Not, ir.And, ir.Or, ir.Imply, ir.Exists,
                     ir.Forall, ir.Comparison, ir.Preference, ir.Timed, ir.Modal})
EFFECT = frozenset({ir.AndEffect, ir.AddEffect, ir.DelEffect, ir.NumericEffect,
                    ir.When, ir.ForallEffect, ir.TimedEffect})
EXPRESSION = frozenset({ir.NumberLit, ir.FuncTerm, ir.Arith, ir.DurationVar,
                        ir.TotalTime, ir.IsViolated, ir.Var})
FUNCTION_TERM = frozenset({ir.FuncTerm})
NUMBER = frozenset({ir.NumberLit})
INIT = frozenset({ir.Atom, ir.Not, ir.FluentInit, ir.TimedInit})
TIMED_FACT = frozenset({ir.Atom, ir.Not, ir.FluentInit})
INIT_VALUE = frozenset({ir.NumberLit, ir.Const})

SLOT_NAMES: Mapping[frozenset, str] = MappingProxyType({
    FORMULA: "a condition", EFFECT: "an effect", EXPRESSION: "a numeric expression",
    FUNCTION_TERM: "a function term", NUMBER: "a number", INIT: "an initial fact",
    TIMED_FACT: "a literal or fluent value", INIT_VALUE: "a number or an object",
})


def kinds_of_slot(slot: frozenset) -> frozenset:
    """The kind classes that may fill ``slot``."""
    kinds = set()
    for cls in slot:
        if cls in _FIXED:
            kinds.add(_FIXED[cls])
        else:
            kinds.update(_BY_OPERATOR[cls][1].values())
    return frozenset(kinds)


# ---------------------------------------------------------------------------
# Breadcrumb labels

_KEYWORDS: Mapping[type, str] = MappingProxyType({
    ir.Atom: "atom", ir.Equals: "=", ir.Not: "not", ir.And: "and", ir.Or: "or",
    ir.Imply: "imply", ir.Exists: "exists", ir.Forall: "forall",
    ir.Preference: "preference", ir.AndEffect: "and", ir.AddEffect: "add",
    ir.DelEffect: "delete", ir.When: "when", ir.ForallEffect: "forall",
    ir.NumberLit: "number", ir.FuncTerm: "fluent", ir.DurationVar: "?duration",
    ir.TotalTime: "total-time", ir.IsViolated: "is-violated", ir.Var: "term",
    ir.Const: "term", ir.FluentInit: "=", ir.TimedInit: "at",
})
_TIMED_WORDS = {"start": "at-start", "end": "at-end", "all": "over-all"}


def keyword(cls: type, op: Optional[str] = None) -> str:
    """How a node of IR class ``cls`` (with operator ``op``) is named in a
    breadcrumb: ``and``, ``<=``, ``at-start``, ``increase`` ..."""
    if cls in (ir.Timed, ir.TimedEffect):
        return _TIMED_WORDS.get(op or "", str(op))
    if op is not None:
        return op
    return _KEYWORDS.get(cls, cls.__name__)


def label(word: str, name: Optional[str] = None) -> str:
    """``atom(on)``: a keyword with the name it carries, if any."""
    return f"{word}({name})" if name is not None else word
