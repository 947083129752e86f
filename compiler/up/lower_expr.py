"""IR formulas and numeric expressions -> Unified Planning expressions.

Every IR node maps to the expression UP's own ``PDDLReader`` builds for the
same PDDL text, so that ``to_up`` and the reader agree node for node:

* ``(and)``/``(or)`` of one argument is that argument, of none TRUE/FALSE
  (``ExpressionManager`` folds them);
* ``(> a b)`` is ``b < a`` and ``(>= a b)`` is ``b <= a`` (UP has only
  ``<``, ``<=``);
* ``(- e)`` is ``-1 * e``;
* a number is an ``Int`` when its value is integral (``5.0`` too), else a
  ``Real`` holding the exact ``Fraction``.

The walk is iterative (deep generated formulas must not hit Python's
recursion limit), with one ``_lower_<kind>`` method per node kind; a kind
without one is an error, never a silent drop.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Callable, Mapping, Optional

import unified_planning.model as upm
from unified_planning.environment import Environment
from unified_planning.model import FNode

from owl2pddl import ir
from owl2pddl.errors import Owl2PddlError, UnsupportedFeature

TARGET = "Unified Planning"

#: PDDL3 modal operators UP has, with their ``ExpressionManager`` method.
MODAL_METHODS = {
    "always": "Always",
    "sometime": "Sometime",
    "sometime-before": "SometimeBefore",
    "sometime-after": "SometimeAfter",
    "at-most-once": "AtMostOnce",
}

#: How PDDL writes each of ``ir.TIME_SPECS``.
TIME_SPEC_TEXT = {"start": "at start", "end": "at end", "all": "over all"}

_COMPARISONS = {"<": "LT", "<=": "LE", ">": "GT", ">=": "GE", "=": "Equals"}


@dataclass
class Symbols:
    """What a lowering has declared so far, keyed by PDDL spelling.

    ``types`` maps every PDDL type name (``object`` included when UP needs
    it) to its UP type; ``predicates`` and ``functions`` (PDDL keeps them
    apart) to UP fluents; ``objects`` constants and objects.
    """

    env: Environment
    types: dict[str, upm.Type] = field(default_factory=dict)
    predicates: dict[str, upm.Fluent] = field(default_factory=dict)
    functions: dict[str, upm.Fluent] = field(default_factory=dict)
    objects: dict[str, upm.Object] = field(default_factory=dict)

    def type_of(self, ref: ir.TypeRef, where: Optional[str]) -> upm.Type:
        """The UP type of a typed name; untyped means PDDL's ``object``."""
        if isinstance(ref, ir.Either):
            raise UnsupportedFeature(f"the type (either {' '.join(ref.types)})", TARGET, where)
        name = ir.OBJECT if ref is None else ref
        try:
            return self.types[name]
        except KeyError:
            raise Owl2PddlError(f"undeclared type {name!r}", where) from None

    def predicate(self, name: str, where: Optional[str]) -> upm.Fluent:
        try:
            return self.predicates[name]
        except KeyError:
            raise Owl2PddlError(f"undeclared predicate {name!r}", where) from None

    def function(self, name: str, where: Optional[str]) -> upm.Fluent:
        try:
            return self.functions[name]
        except KeyError:
            raise Owl2PddlError(f"undeclared function {name!r}", where) from None

    def obj(self, name: str, where: Optional[str]) -> upm.Object:
        try:
            return self.objects[name]
        except KeyError:
            raise Owl2PddlError(f"undeclared constant or object {name!r}", where) from None

    def variable(self, tn: ir.TypedName, where: Optional[str]) -> upm.Variable:
        """The UP variable of a quantified ``?x - t``: named ``x``, lower-cased."""
        return upm.Variable(up_var_name(tn.name), self.type_of(tn.type, where), self.env)


def up_var_name(pddl_name: str) -> str:
    """UP's name of a PDDL variable or parameter: no ``?``, lower case."""
    return pddl_name[1:].lower() if pddl_name.startswith("?") else pddl_name.lower()


def number(env: Environment, lit: ir.NumberLit, where: Optional[str]) -> FNode:
    """``Int`` when integral, else an exact ``Real`` (as UP's reader does)."""
    try:
        value = Fraction(lit.text)
    except (ValueError, ZeroDivisionError):
        raise Owl2PddlError(f"not a number: {lit.text!r}", where) from None
    em = env.expression_manager
    return em.Int(value.numerator) if value.denominator == 1 else em.Real(value)


#: Scope: PDDL variable name (with ``?``) -> the UP expression it stands for.
Scope = Mapping[str, FNode]

_Frame = tuple[object, Scope, bool]


class ExprLowerer:
    """Lowers one IR formula or numeric expression to an ``FNode``.

    ``where`` names the enclosing item for error messages (``action drive:
    precondition``).
    """

    def __init__(self, symbols: Symbols, where: Optional[str]):
        self._sym = symbols
        self._em = symbols.env.expression_manager
        self._where = where
        self._children: dict[type, Callable[[object], tuple]] = {
            ir.And: lambda n: n.args,
            ir.Or: lambda n: n.args,
            ir.Not: lambda n: (n.arg,),
            ir.Imply: lambda n: (n.left, n.right),
            ir.Exists: lambda n: (n.body,),
            ir.Forall: lambda n: (n.body,),
            ir.Atom: lambda n: n.args,
            ir.Equals: lambda n: (n.left, n.right),
            ir.Comparison: lambda n: (n.left, n.right),
            ir.FuncTerm: lambda n: n.args,
            ir.Arith: lambda n: n.args,
            ir.Modal: lambda n: n.args,
        }
        self._lowerers: dict[type, Callable[[object, list, Scope], FNode]] = {
            ir.And: self._lower_and,
            ir.Or: self._lower_or,
            ir.Not: self._lower_not,
            ir.Imply: self._lower_imply,
            ir.Exists: self._lower_exists,
            ir.Forall: self._lower_forall,
            ir.Atom: self._lower_atom,
            ir.Equals: self._lower_equals,
            ir.Comparison: self._lower_comparison,
            ir.FuncTerm: self._lower_func_term,
            ir.Arith: self._lower_arith,
            ir.Modal: self._lower_modal,
            ir.Var: self._lower_var,
            ir.Const: self._lower_const,
            ir.NumberLit: self._lower_number,
            ir.DurationVar: self._lower_duration_var,
            ir.TotalTime: self._lower_total_time,
            ir.IsViolated: self._lower_is_violated,
            ir.Preference: self._lower_preference,
            ir.Timed: self._lower_timed,
        }

    def lower(self, node: object, scope: Scope) -> FNode:
        """Post-order walk with an explicit stack; ``scope`` holds the action
        parameters and the variables of the enclosing quantifiers."""
        stack: list[_Frame] = [(node, scope, False)]
        done: list[FNode] = []
        while stack:
            current, current_scope, expanded = stack.pop()
            lowerer = self._lowerers.get(type(current))
            if lowerer is None:
                raise Owl2PddlError(f"not a formula or expression: {type(current).__name__}",
                                    self._where)
            children = self._children.get(type(current), lambda n: ())(current)
            if expanded or not children:
                args = done[len(done) - len(children):] if children else []
                del done[len(done) - len(children):]
                done.append(lowerer(current, args, current_scope))
                continue
            stack.append((current, current_scope, True))
            inner = self._inner_scope(current, current_scope)
            stack.extend((child, inner, False) for child in reversed(children))
        assert len(done) == 1
        return done[0]

    def _inner_scope(self, node: object, scope: Scope) -> Scope:
        if not isinstance(node, (ir.Exists, ir.Forall)):
            return scope
        inner = dict(scope)
        for tn in node.variables:
            inner[tn.name] = self._em.VariableExp(self._sym.variable(tn, self._where))
        return inner

    # -- connectives -------------------------------------------------------

    def _lower_and(self, node: ir.And, args: list, scope: Scope) -> FNode:
        return self._em.And(*args)

    def _lower_or(self, node: ir.Or, args: list, scope: Scope) -> FNode:
        return self._em.Or(*args)

    def _lower_not(self, node: ir.Not, args: list, scope: Scope) -> FNode:
        return self._em.Not(args[0])

    def _lower_imply(self, node: ir.Imply, args: list, scope: Scope) -> FNode:
        return self._em.Implies(args[0], args[1])

    def _quantified(self, node, scope: Scope) -> list[upm.Variable]:
        if not node.variables:
            raise UnsupportedFeature("a quantifier without variables", TARGET, self._where)
        return [self._sym.variable(tn, self._where) for tn in node.variables]

    def _lower_exists(self, node: ir.Exists, args: list, scope: Scope) -> FNode:
        return self._em.Exists(args[0], *self._quantified(node, scope))

    def _lower_forall(self, node: ir.Forall, args: list, scope: Scope) -> FNode:
        return self._em.Forall(args[0], *self._quantified(node, scope))

    # -- atoms and relations -----------------------------------------------

    def _lower_atom(self, node: ir.Atom, args: list, scope: Scope) -> FNode:
        return self._em.FluentExp(self._sym.predicate(node.predicate, self._where), args)

    def _lower_equals(self, node: ir.Equals, args: list, scope: Scope) -> FNode:
        return self._em.Equals(args[0], args[1])

    def _lower_comparison(self, node: ir.Comparison, args: list, scope: Scope) -> FNode:
        try:
            method = _COMPARISONS[node.op]
        except KeyError:
            raise Owl2PddlError(f"unknown comparison {node.op!r}", self._where) from None
        return getattr(self._em, method)(args[0], args[1])

    def _lower_modal(self, node: ir.Modal, args: list, scope: Scope) -> FNode:
        method = MODAL_METHODS.get(node.op)
        if method is None:
            raise UnsupportedFeature(f"the PDDL3 constraint {node.op}", TARGET, self._where)
        return getattr(self._em, method)(*args)

    # -- terms and numbers -------------------------------------------------

    def _lower_var(self, node: ir.Var, args: list, scope: Scope) -> FNode:
        try:
            return scope[node.name]
        except KeyError:
            raise Owl2PddlError(f"unbound variable {node.name}", self._where) from None

    def _lower_const(self, node: ir.Const, args: list, scope: Scope) -> FNode:
        return self._em.ObjectExp(self._sym.obj(node.name, self._where))

    def _lower_number(self, node: ir.NumberLit, args: list, scope: Scope) -> FNode:
        return number(self._sym.env, node, self._where)

    def _lower_func_term(self, node: ir.FuncTerm, args: list, scope: Scope) -> FNode:
        return self._em.FluentExp(self._sym.function(node.name, self._where), args)

    def _lower_arith(self, node: ir.Arith, args: list, scope: Scope) -> FNode:
        em = self._em
        if node.op == "-" and len(args) == 1:
            return em.Times(em.Int(-1), args[0])
        if node.op in ("+", "*"):
            return em.Plus(*args) if node.op == "+" else em.Times(*args)
        if node.op in ("-", "/") and len(args) == 2:
            return em.Minus(*args) if node.op == "-" else em.Div(*args)
        if node.op in ("-", "/"):
            raise UnsupportedFeature(f"'{node.op}' with {len(args)} operands", TARGET, self._where)
        raise Owl2PddlError(f"unknown arithmetic operator {node.op!r}", self._where)

    # -- what UP cannot hold here ------------------------------------------

    def _lower_duration_var(self, node, args: list, scope: Scope) -> FNode:
        raise UnsupportedFeature("?duration outside a duration constraint", TARGET, self._where)

    def _lower_total_time(self, node, args: list, scope: Scope) -> FNode:
        raise UnsupportedFeature("(total-time) inside an expression", TARGET, self._where)

    def _lower_is_violated(self, node, args: list, scope: Scope) -> FNode:
        raise UnsupportedFeature("PDDL3 preferences (is-violated)", TARGET, self._where)

    def _lower_preference(self, node, args: list, scope: Scope) -> FNode:
        raise UnsupportedFeature("PDDL3 preferences", TARGET, self._where)

    def _lower_timed(self, node: ir.Timed, args: list, scope: Scope) -> FNode:
        raise UnsupportedFeature(f"a timed condition ({TIME_SPEC_TEXT[node.when]} ...) nested "
                                 "in a formula", TARGET, self._where)
