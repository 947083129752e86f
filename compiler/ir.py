"""The intermediate representation: the one form every stage passes around.

Every node is a frozen dataclass holding only tuples, strings and other nodes,
so nodes are immutable, hashable and compare by structure.  Printing lives in
``owl2pddl.pddl.writer``, never in ``__str__``.

Invariants the front end establishes and every other stage may rely on:

* names keep the spelling of their *declaration*; every reference to a
  predicate, function, type, constant, object or variable is spelled as it
  was declared (PDDL names are case-insensitive, so a use spelled ``ON`` of a
  predicate declared ``on`` is stored as ``on``);
* variables carry their leading ``?``;
* numbers keep their lexical form (``NumberLit("5.0")`` is not ``"5"``);
* order is source order wherever PDDL gives order a meaning or a reader
  expects it back (parameters, arguments, declarations, conjuncts);
* in a typed list (types, constants, objects, parameters, variables) the
  untyped names (``type`` / ``parent`` ``None``) can only come last, as in
  PDDL, where ``a b - t c`` types ``a`` and ``b`` and leaves ``c`` untyped;
* a missing section is ``None`` (or an empty tuple for declaration lists);
  an explicitly empty formula ``()`` is ``And(())``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Union

# ---------------------------------------------------------------------------
# Types and typed names

#: The implicit root of every PDDL type hierarchy.
OBJECT = "object"


@dataclass(frozen=True)
class Either:
    """``(either t1 t2 ...)``: a value of any of the listed types."""

    types: tuple[str, ...]


#: The type of a parameter, constant or object: ``None`` when the source
#: wrote no type at all (untyped PDDL), a type name, or an ``Either``.
TypeRef = Optional[Union[str, Either]]


@dataclass(frozen=True)
class TypeDecl:
    """One entry of ``(:types ...)``.  ``parent`` is ``None`` when the source
    gave no supertype (``object`` is implied)."""

    name: str
    parent: TypeRef = None


@dataclass(frozen=True)
class TypedName:
    """A parameter, bound variable, constant or object with its type."""

    name: str
    type: TypeRef = None


# ---------------------------------------------------------------------------
# Terms and numeric expressions


@dataclass(frozen=True)
class Var:
    name: str  # with the leading "?"


@dataclass(frozen=True)
class Const:
    """A constant of the domain or an object of the problem."""

    name: str


Term = Union[Var, Const]


@dataclass(frozen=True)
class NumberLit:
    text: str  # lexical form, e.g. "5", "0.25", "-3"


@dataclass(frozen=True)
class FuncTerm:
    """A numeric fluent applied to terms: ``(fuel ?v)``, ``(total-cost)``."""

    name: str
    args: tuple[Term, ...] = ()


@dataclass(frozen=True)
class Arith:
    """``(op e1 e2 ...)`` for op in ``+ - * /``; a one-operand ``-`` negates."""

    op: str
    args: tuple["NumExpr", ...]


@dataclass(frozen=True)
class DurationVar:
    """``?duration`` inside a durative action."""


@dataclass(frozen=True)
class TotalTime:
    """``(total-time)`` in a metric."""


@dataclass(frozen=True)
class IsViolated:
    """``(is-violated NAME)`` in a PDDL3 metric."""

    preference: str


NumExpr = Union[NumberLit, FuncTerm, Arith, DurationVar, TotalTime, IsViolated]

ARITH_OPS = ("+", "-", "*", "/")
COMPARISON_OPS = ("<", "<=", ">", ">=", "=")

# ---------------------------------------------------------------------------
# Goal descriptions (conditions)


@dataclass(frozen=True)
class Atom:
    predicate: str
    args: tuple[Term, ...] = ()


@dataclass(frozen=True)
class Equals:
    """``(= t1 t2)`` between two terms (the ``:equality`` requirement)."""

    left: Term
    right: Term


@dataclass(frozen=True)
class Not:
    arg: "Formula"


@dataclass(frozen=True)
class And:
    args: tuple["Formula", ...]


@dataclass(frozen=True)
class Or:
    args: tuple["Formula", ...]


@dataclass(frozen=True)
class Imply:
    left: "Formula"
    right: "Formula"


@dataclass(frozen=True)
class Exists:
    variables: tuple[TypedName, ...]
    body: "Formula"


@dataclass(frozen=True)
class Forall:
    variables: tuple[TypedName, ...]
    body: "Formula"


@dataclass(frozen=True)
class Comparison:
    """``(op e1 e2)`` over numeric expressions, op in ``COMPARISON_OPS``."""

    op: str
    left: NumExpr
    right: NumExpr


@dataclass(frozen=True)
class Preference:
    """PDDL3 ``(preference [NAME] GD)``; ``name`` is ``None`` when anonymous."""

    name: Optional[str]
    body: "Formula"


#: ``at start`` / ``at end`` / ``over all`` in durative actions.
TIME_SPECS = ("start", "end", "all")


@dataclass(frozen=True)
class Timed:
    """``(at start GD)``, ``(at end GD)``, ``(over all GD)`` in a durative
    condition or duration constraint; ``when`` is one of ``TIME_SPECS``."""

    when: str
    body: "Formula"


#: PDDL3 modal operators of ``:constraints``, with how many numbers lead
#: their arguments and how many formulas follow.
MODAL_OPS: dict[str, tuple[int, int]] = {
    "at-end": (0, 1),  # written "at end" inside :constraints
    "always": (0, 1),
    "sometime": (0, 1),
    "within": (1, 1),
    "at-most-once": (0, 1),
    "sometime-after": (0, 2),
    "sometime-before": (0, 2),
    "always-within": (1, 2),
    "hold-during": (2, 1),
    "hold-after": (1, 1),
}


@dataclass(frozen=True)
class Modal:
    """A PDDL3 trajectory constraint ``(op n... GD...)``."""

    op: str
    numbers: tuple[NumberLit, ...]
    args: tuple["Formula", ...]


Formula = Union[
    Atom, Equals, Not, And, Or, Imply, Exists, Forall, Comparison,
    Preference, Timed, Modal,
]

# ---------------------------------------------------------------------------
# Effects

NUMERIC_EFFECT_OPS = ("assign", "increase", "decrease", "scale-up", "scale-down")


@dataclass(frozen=True)
class AndEffect:
    args: tuple["Effect", ...]


@dataclass(frozen=True)
class AddEffect:
    atom: Atom


@dataclass(frozen=True)
class DelEffect:
    """``(not ATOM)`` as an effect."""

    atom: Atom


@dataclass(frozen=True)
class NumericEffect:
    """``(op (f t...) expr)`` for op in ``NUMERIC_EFFECT_OPS``."""

    op: str
    fluent: FuncTerm
    value: NumExpr


@dataclass(frozen=True)
class When:
    condition: Formula
    effect: "Effect"


@dataclass(frozen=True)
class ForallEffect:
    variables: tuple[TypedName, ...]
    effect: "Effect"


@dataclass(frozen=True)
class TimedEffect:
    """``(at start EFF)`` / ``(at end EFF)`` in a durative action."""

    when: str  # "start" or "end"
    effect: "Effect"


Effect = Union[AndEffect, AddEffect, DelEffect, NumericEffect, When, ForallEffect, TimedEffect]

# ---------------------------------------------------------------------------
# Domain


@dataclass(frozen=True)
class PredicateDecl:
    name: str
    params: tuple[TypedName, ...] = ()


@dataclass(frozen=True)
class FunctionDecl:
    """A numeric (or, in PDDL 3.1, object) fluent.  ``type`` is ``None`` when
    the source gave none (``number`` implied), else ``"number"`` or a type."""

    name: str
    params: tuple[TypedName, ...] = ()
    type: TypeRef = None


@dataclass(frozen=True)
class Action:
    name: str
    parameters: tuple[TypedName, ...] = ()
    precondition: Optional[Formula] = None
    effect: Optional[Effect] = None


@dataclass(frozen=True)
class DurativeAction:
    name: str
    parameters: tuple[TypedName, ...] = ()
    duration: Optional[Formula] = None  # over Comparison/Timed/And with DurationVar
    condition: Optional[Formula] = None
    effect: Optional[Effect] = None


@dataclass(frozen=True)
class DerivedPredicate:
    """``(:derived (p ?x - t ...) GD)``."""

    predicate: str
    params: tuple[TypedName, ...]
    body: Formula


Structure = Union[Action, DurativeAction, DerivedPredicate]


@dataclass(frozen=True)
class Domain:
    name: str
    requirements: tuple[str, ...] = ()  # as declared, with the colon
    types: tuple[TypeDecl, ...] = ()
    constants: tuple[TypedName, ...] = ()
    predicates: tuple[PredicateDecl, ...] = ()
    functions: tuple[FunctionDecl, ...] = ()
    constraints: Optional[Formula] = None
    structures: tuple[Structure, ...] = ()  # actions and axioms, source order

    @property
    def actions(self) -> tuple[Union[Action, DurativeAction], ...]:
        return tuple(s for s in self.structures if not isinstance(s, DerivedPredicate))

    @property
    def derived(self) -> tuple[DerivedPredicate, ...]:
        return tuple(s for s in self.structures if isinstance(s, DerivedPredicate))


# ---------------------------------------------------------------------------
# Problem


@dataclass(frozen=True)
class FluentInit:
    """``(= (f c...) VALUE)`` in ``:init``; VALUE is a number or an object."""

    fluent: FuncTerm
    value: Union[NumberLit, Const]


@dataclass(frozen=True)
class TimedInit:
    """A timed initial literal ``(at TIME LITERAL)``."""

    time: NumberLit
    fact: Union[Atom, Not, FluentInit]


InitElement = Union[Atom, Not, FluentInit, TimedInit]


@dataclass(frozen=True)
class Metric:
    direction: str  # "minimize" or "maximize"
    expr: NumExpr


@dataclass(frozen=True)
class Problem:
    name: str
    domain_name: str
    requirements: tuple[str, ...] = ()
    objects: tuple[TypedName, ...] = ()
    init: tuple[InitElement, ...] = ()
    goal: Optional[Formula] = None
    constraints: Optional[Formula] = None
    metric: Optional[Metric] = None


#: Every node class, for walkers that must fail loudly on an unknown kind.
NODE_CLASSES = (
    Either, TypeDecl, TypedName, Var, Const, NumberLit, FuncTerm, Arith,
    DurationVar, TotalTime, IsViolated, Atom, Equals, Not, And, Or, Imply,
    Exists, Forall, Comparison, Preference, Timed, Modal, AndEffect,
    AddEffect, DelEffect, NumericEffect, When, ForallEffect, TimedEffect,
    PredicateDecl, FunctionDecl, Action, DurativeAction, DerivedPredicate,
    Domain, FluentInit, TimedInit, Metric, Problem,
)


def conjuncts(formula: Optional[Formula]) -> list[Formula]:
    """The conjuncts of ``formula``, nested ``and`` flattened, in source
    order (iteratively): what a goal or precondition asks for outright.
    ``None`` (no goal) has none."""
    out, stack = [], [formula] if formula is not None else []
    while stack:
        node = stack.pop()
        if isinstance(node, And):
            stack.extend(reversed(node.args))
        else:
            out.append(node)
    return out
