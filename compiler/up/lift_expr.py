"""Unified Planning expressions -> IR formulas and numeric expressions.

A ``DagWalker`` with one ``walk_<kind>`` method per ``OperatorKind``; a kind
PDDL has no form for raises ``UnsupportedFeature`` naming it.  The inverse
of ``lower_expr`` up to what UP does not keep:

* ``b < a`` was ``(< b a)`` or ``(> a b)``: it becomes ``(< b a)``;
* ``-1 * e`` becomes ``(* -1 e)`` (``(- e)`` reads back as the same node);
* ``Int(5)`` is written ``5``; a ``Real`` is written as its exact decimal
  expansion (``3/2`` -> ``1.5``); a ``Real`` with no finite decimal
  expansion (``1/3``) has no PDDL number and raises;
* TRUE is ``(and)`` and FALSE ``(or)``.
"""
from __future__ import annotations

from decimal import Decimal, localcontext
from fractions import Fraction
from typing import Callable, Optional

import unified_planning.model as upm
from unified_planning.model import FNode
from unified_planning.model.walkers.dag import DagWalker

from owl2pddl import ir
from owl2pddl.errors import UnsupportedFeature

SOURCE = "PDDL"

class PddlNames:
    """The PDDL spelling of every UP item an expression may name.

    ``fluents`` and ``objects`` map UP names to PDDL names; ``parameters``
    maps UP parameter names to PDDL variable names (with ``?``) for the
    action being lifted; ``variable`` spells a quantified variable and
    ``type_ref`` a UP type (``None`` in an untyped domain)."""

    def __init__(self, fluents: dict[str, str], objects: dict[str, str],
                 parameters: dict[str, str], variable: Callable[[upm.Variable], str],
                 type_ref: Callable[[upm.Type], Optional[str]]):
        self.fluents, self.objects, self.parameters = fluents, objects, parameters
        self.variable, self.type_ref = variable, type_ref

    def for_parameters(self, parameters: dict[str, str]) -> "PddlNames":
        return PddlNames(self.fluents, self.objects, parameters, self.variable, self.type_ref)


def decimal_text(value: Fraction, where: Optional[str]) -> str:
    """The exact decimal spelling of ``value``; raises when there is none."""
    den = value.denominator
    for prime in (2, 5):
        while den % prime == 0:
            den //= prime
    if den != 1:
        raise UnsupportedFeature(f"the number {value} (no finite decimal form)", SOURCE, where)
    if value.denominator == 1:
        return str(value.numerator)
    with localcontext() as ctx:
        ctx.prec = len(str(value.numerator)) + len(str(value.denominator)) + 5
        text = format(Decimal(value.numerator) / Decimal(value.denominator), "f")
    return text


class ExprLifter(DagWalker):
    """``FNode`` -> IR node, memoized per node (one instance per action:
    parameter spellings are per action)."""

    def __init__(self, names: PddlNames, where: Optional[str]):
        super().__init__()
        self.names = names
        self._where = where

    def lift(self, expression: FNode):
        return self.walk(expression)

    def _unsupported(self, what: str):
        raise UnsupportedFeature(what, SOURCE, self._where)

    def walk_error(self, expression: FNode, **kwargs):
        self._unsupported(f"the expression kind {expression.node_type.name}")

    # -- connectives -------------------------------------------------------

    def walk_and(self, expression: FNode, args, **kwargs):
        return ir.And(tuple(args))

    def walk_or(self, expression: FNode, args, **kwargs):
        return ir.Or(tuple(args))

    def walk_not(self, expression: FNode, args, **kwargs):
        return ir.Not(args[0])

    def walk_implies(self, expression: FNode, args, **kwargs):
        return ir.Imply(args[0], args[1])

    def walk_iff(self, expression: FNode, args, **kwargs):
        self._unsupported("Iff (PDDL has no equivalence connective)")

    def _typed_variables(self, expression: FNode) -> tuple[ir.TypedName, ...]:
        return tuple(ir.TypedName(self.names.variable(v), self.names.type_ref(v.type))
                     for v in expression.variables())

    def walk_exists(self, expression: FNode, args, **kwargs):
        return ir.Exists(self._typed_variables(expression), args[0])

    def walk_forall(self, expression: FNode, args, **kwargs):
        return ir.Forall(self._typed_variables(expression), args[0])

    # -- atoms, terms ------------------------------------------------------

    def walk_fluent_exp(self, expression: FNode, args, **kwargs):
        fluent = expression.fluent()
        for arg in args:
            if not isinstance(arg, (ir.Var, ir.Const)):
                self._unsupported(f"a non-constant argument of {fluent.name}")
        name = self.names.fluents[fluent.name]
        if fluent.type.is_bool_type():
            return ir.Atom(name, tuple(args))
        return ir.FuncTerm(name, tuple(args))

    def walk_param_exp(self, expression: FNode, args, **kwargs):
        return ir.Var(self.names.parameters[expression.parameter().name])

    def walk_variable_exp(self, expression: FNode, args, **kwargs):
        return ir.Var(self.names.variable(expression.variable()))

    def walk_object_exp(self, expression: FNode, args, **kwargs):
        return ir.Const(self.names.objects[expression.object().name])

    def walk_timing_exp(self, expression: FNode, args, **kwargs):
        self._unsupported("a timing expression")

    def walk_dot(self, expression: FNode, args, **kwargs):
        self._unsupported("multi-agent dot expressions")

    # -- constants ---------------------------------------------------------

    def walk_bool_constant(self, expression: FNode, args, **kwargs):
        return ir.And(()) if expression.bool_constant_value() else ir.Or(())

    def walk_int_constant(self, expression: FNode, args, **kwargs):
        return ir.NumberLit(str(expression.int_constant_value()))

    def walk_real_constant(self, expression: FNode, args, **kwargs):
        return ir.NumberLit(decimal_text(Fraction(expression.real_constant_value()), self._where))

    # -- arithmetic and relations ------------------------------------------

    def walk_plus(self, expression: FNode, args, **kwargs):
        return ir.Arith("+", tuple(args))

    def walk_minus(self, expression: FNode, args, **kwargs):
        return ir.Arith("-", tuple(args))

    def walk_times(self, expression: FNode, args, **kwargs):
        return ir.Arith("*", tuple(args))

    def walk_div(self, expression: FNode, args, **kwargs):
        return ir.Arith("/", tuple(args))

    def walk_le(self, expression: FNode, args, **kwargs):
        return ir.Comparison("<=", args[0], args[1])

    def walk_lt(self, expression: FNode, args, **kwargs):
        return ir.Comparison("<", args[0], args[1])

    def walk_equals(self, expression: FNode, args, **kwargs):
        left, right = expression.arg(0), expression.arg(1)
        if left.type.is_user_type() or right.type.is_user_type():
            if not all(isinstance(a, (ir.Var, ir.Const)) for a in args):
                self._unsupported("equality on object-valued fluents")
            return ir.Equals(args[0], args[1])
        return ir.Comparison("=", args[0], args[1])

    # -- PDDL3 trajectory constraints --------------------------------------

    def _modal(self, op: str, args):
        return ir.Modal(op, (), tuple(args))

    def walk_always(self, expression: FNode, args, **kwargs):
        return self._modal("always", args)

    def walk_sometime(self, expression: FNode, args, **kwargs):
        return self._modal("sometime", args)

    def walk_sometime_before(self, expression: FNode, args, **kwargs):
        return self._modal("sometime-before", args)

    def walk_sometime_after(self, expression: FNode, args, **kwargs):
        return self._modal("sometime-after", args)

    def walk_at_most_once(self, expression: FNode, args, **kwargs):
        return self._modal("at-most-once", args)

