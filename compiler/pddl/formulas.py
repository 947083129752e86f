"""Located s-expressions -> IR formulas, effects, numeric expressions and
typed lists (stage 2 of the front end, the part shared by domains and
problems).

One function per PDDL construct; each checks what it reads against the
``Scope`` (declared names, arities, what the context allows) and fails with
a located "expected X, found Y" message.
"""
from __future__ import annotations

from typing import Callable, Optional

from .. import ir
from .context import (
    NUMBER_RE, NameTable, Scope, check_name, check_variable, describe,
    expect_arity, expect_list, is_keyword, lookup,
)
from .sexp import SExp, SList

# ---------------------------------------------------------------------------
# Typed lists:  a b - t c - (either u v) d   (untyped names only at the end)


def typed_list(items: SExp, scope: Scope, *, variables: bool, kind: str,
               resolve_type: Optional[Callable] = None) -> tuple[tuple[SExp, ir.TypedName], ...]:
    """Read a typed list of names (or of ``?variables``).  Returns each
    entry with the token it came from, so callers can locate duplicates."""
    items = expect_list(items, f"a list of {kind}s", scope)
    resolve = resolve_type or (lambda node: type_ref(node, scope))
    out: list[tuple[SExp, ir.TypedName]] = []
    pending: list[tuple[SExp, str]] = []
    i = 0
    while i < len(items):
        node = items[i]
        if node == "-":
            if not pending:
                scope.fail(node, f"expected a {kind} before '-', found none")
            if i + 1 >= len(items):
                scope.fail(node, "expected a type after '-', found the end of the list")
            tref = resolve(items[i + 1])
            out.extend((tok, ir.TypedName(name, tref)) for tok, name in pending)
            pending = []
            i += 2
            continue
        name = check_variable(node, scope) if variables else check_name(node, kind, scope)
        pending.append((node, name))
        i += 1
    out.extend((tok, ir.TypedName(name, None)) for tok, name in pending)
    return tuple(out)


def type_ref(node: SExp, scope: Scope) -> ir.TypeRef:
    """A declared type name or ``(either t1 t2 ...)``."""
    if isinstance(node, SList):
        if not node or not is_keyword(node[0], "either") or len(node) < 2:
            scope.fail(node, f"expected a type or (either TYPE...), found {describe(node)}")
        return ir.Either(tuple(_type_name(t, scope) for t in node[1:]))
    return _type_name(node, scope)


def _type_name(node: SExp, scope: Scope) -> str:
    if is_keyword(node, ir.OBJECT) and ir.OBJECT not in scope.types:
        return str(node)
    return lookup(scope.types, node, "type", scope)


def parameters(items: SExp, scope: Scope, kind: str = "parameter") -> tuple[ir.TypedName, ...]:
    """A variable list, refusing a name used twice in it."""
    entries = typed_list(items, scope, variables=True, kind=kind)
    seen = NameTable(kind, scope)
    for tok, tn in entries:
        seen.add(tok, tn.name, tn.name)
    return tuple(tn for _, tn in entries)


def bind(scope: Scope, variables: tuple[ir.TypedName, ...]) -> Scope:
    return scope.with_variables({v.name.lower(): v.name for v in variables})


# ---------------------------------------------------------------------------
# Terms and numeric expressions


def term(node: SExp, scope: Scope) -> ir.Term:
    if isinstance(node, SList):
        scope.fail(node, f"expected a variable or an object name, found {describe(node)} "
                         "(object fluents as terms are not supported)")
    if node.startswith("?"):
        return ir.Var(lookup(scope.variables, node, "variable", scope))
    return ir.Const(lookup(scope.objects, node, "constant or object", scope))


def atom(node: SList, scope: Scope) -> ir.Atom:
    decl = lookup(scope.predicates, node[0], "predicate", scope)
    expect_arity(node, len(decl.params), f"predicate '{decl.name}'", scope)
    return ir.Atom(decl.name, tuple(term(a, scope) for a in node[1:]))


def fluent(node: SExp, scope: Scope) -> ir.FuncTerm:
    node = expect_list(node, "a function term such as (f ?x)", scope, min_len=1)
    decl = lookup(scope.functions, node[0], "function", scope)
    expect_arity(node, len(decl.params), f"function '{decl.name}'", scope)
    return ir.FuncTerm(decl.name, tuple(term(a, scope) for a in node[1:]))


def number(node: SExp, scope: Scope) -> ir.NumberLit:
    if not isinstance(node, str) or not NUMBER_RE.match(node):
        scope.fail(node, f"expected a number, found {describe(node)}")
    return ir.NumberLit(str(node))


def num_expr(node: SExp, scope: Scope) -> ir.NumExpr:
    if isinstance(node, str):
        if is_keyword(node, "?duration") and scope.durative:
            return ir.DurationVar()
        if NUMBER_RE.match(node):
            return ir.NumberLit(str(node))
        scope.fail(node, f"expected a number, (f ...) or an arithmetic expression, found {describe(node)}")
    if not node:
        scope.fail(node, "expected a numeric expression, found '()'")
    head = node[0]
    if isinstance(head, str) and head in ir.ARITH_OPS:
        if len(node) < 2 or (len(node) == 2 and head != "-"):
            scope.fail(node, f"'{head}' takes at least 2 operands, found {len(node) - 1}")
        return ir.Arith(str(head), tuple(num_expr(a, scope) for a in node[1:]))
    return fluent(node, scope)


def metric_expr(node: SExp, scope: Scope) -> ir.NumExpr:
    """A numeric expression as ``:metric`` allows it: also ``(total-time)``
    and ``(is-violated NAME)``."""
    if isinstance(node, SList) and node and is_keyword(node[0], "total-time"):
        expect_arity(node, 0, "total-time", scope)
        return ir.TotalTime()
    if isinstance(node, SList) and node and is_keyword(node[0], "is-violated"):
        expect_arity(node, 1, "is-violated", scope)
        return ir.IsViolated(check_name(node[1], "preference", scope))
    if isinstance(node, SList) and node and isinstance(node[0], str) and node[0] in ir.ARITH_OPS:
        if len(node) < 2 or (len(node) == 2 and node[0] != "-"):
            scope.fail(node, f"'{node[0]}' takes at least 2 operands, found {len(node) - 1}")
        return ir.Arith(str(node[0]), tuple(metric_expr(a, scope) for a in node[1:]))
    return num_expr(node, scope)


# ---------------------------------------------------------------------------
# Goal descriptions


def formula(node: SExp, scope: Scope) -> ir.Formula:
    node = expect_list(node, "a condition such as (p ?x) or (and ...)", scope)
    if not node:
        return ir.And(())
    head = node[0]
    if not isinstance(head, str):
        scope.fail(head, f"expected a predicate or a connective, found {describe(head)}")
    key = head.lower()
    if _is_timed(node, scope):
        return _timed(node, scope)
    handler = _CONNECTIVES.get(key)
    if handler is not None:
        return handler(node, scope)
    if key in ir.MODAL_OPS and scope.modal:
        return _modal(node, scope)
    if key == "preference":
        return _preference(node, scope)
    return atom(node, scope)


def _is_timed(node: SList, scope: Scope) -> bool:
    """``(at start GD)``, ``(at end GD)``, ``(over all GD)``; an ``at`` whose
    second item is not a time specifier is the predicate ``at``."""
    if len(node) != 3 or not isinstance(node[2], SList):
        return False
    if is_keyword(node[0], "at") and is_keyword(node[1], "start", "end"):
        return scope.durative or scope.modal
    return is_keyword(node[0], "over") and is_keyword(node[1], "all") and scope.durative


def _timed(node: SList, scope: Scope) -> ir.Formula:
    when = node[1].lower()
    if scope.modal and not scope.durative:
        if when != "end":
            scope.fail(node, "expected (at end GD) in :constraints, found 'at start'")
        return ir.Modal("at-end", (), (formula(node[2], scope),))
    return ir.Timed(when, formula(node[2], scope))


def _nary(cls):
    def parse(node: SList, scope: Scope):
        return cls(tuple(formula(a, scope) for a in node[1:]))
    return parse


def _not(node: SList, scope: Scope) -> ir.Not:
    expect_arity(node, 1, "not", scope)
    return ir.Not(formula(node[1], scope))


def _imply(node: SList, scope: Scope) -> ir.Imply:
    expect_arity(node, 2, "imply", scope)
    return ir.Imply(formula(node[1], scope), formula(node[2], scope))


def _quantifier(cls):
    def parse(node: SList, scope: Scope):
        expect_arity(node, 2, str(node[0]).lower(), scope)
        variables = parameters(node[1], scope, kind="variable")
        return cls(variables, formula(node[2], bind(scope, variables)))
    return parse


def _equals_or_compare(node: SList, scope: Scope) -> ir.Formula:
    expect_arity(node, 2, "=", scope)
    left, right = node[1], node[2]
    if isinstance(left, str) and isinstance(right, str) and not (
            NUMBER_RE.match(left) or NUMBER_RE.match(right) or is_keyword(left, "?duration")):
        return ir.Equals(term(left, scope), term(right, scope))
    return _compare(node, scope)


def _compare(node: SList, scope: Scope) -> ir.Comparison:
    expect_arity(node, 2, str(node[0]), scope)
    return ir.Comparison(str(node[0]), num_expr(node[1], scope), num_expr(node[2], scope))


def _preference(node: SList, scope: Scope) -> ir.Preference:
    if not scope.preferences:
        scope.fail(node, "preferences are allowed only in a precondition, a goal or :constraints")
    if len(node) == 3:
        return ir.Preference(check_name(node[1], "preference", scope), formula(node[2], scope))
    expect_arity(node, 1, "preference", scope)
    return ir.Preference(None, formula(node[1], scope))


def _modal(node: SList, scope: Scope) -> ir.Modal:
    op = node[0].lower()
    n_numbers, n_formulas = ir.MODAL_OPS[op]
    expect_arity(node, n_numbers + n_formulas, op, scope)
    numbers = tuple(number(a, scope) for a in node[1:1 + n_numbers])
    args = tuple(formula(a, scope) for a in node[1 + n_numbers:])
    return ir.Modal(op, numbers, args)


_CONNECTIVES = {
    "and": _nary(ir.And),
    "or": _nary(ir.Or),
    "not": _not,
    "imply": _imply,
    "exists": _quantifier(ir.Exists),
    "forall": _quantifier(ir.Forall),
    "=": _equals_or_compare,
    "<": _compare, "<=": _compare, ">": _compare, ">=": _compare,
}

# ---------------------------------------------------------------------------
# Effects


def effect(node: SExp, scope: Scope) -> ir.Effect:
    node = expect_list(node, "an effect such as (p ?x), (not (p ?x)) or (and ...)", scope)
    if not node:
        return ir.AndEffect(())
    head = node[0]
    if not isinstance(head, str):
        scope.fail(head, f"expected a predicate or an effect keyword, found {describe(head)}")
    key = head.lower()
    if scope.durative and _is_timed(node, scope):
        if key == "over":
            scope.fail(node, "expected (at start EFFECT) or (at end EFFECT), found 'over all'")
        return ir.TimedEffect(node[1].lower(), effect(node[2], scope))
    if key == "and":
        return ir.AndEffect(tuple(effect(a, scope) for a in node[1:]))
    if key == "not":
        expect_arity(node, 1, "not", scope)
        inner = expect_list(node[1], "an atom to delete", scope, min_len=1)
        return ir.DelEffect(atom(inner, scope))
    if key == "when":
        expect_arity(node, 2, "when", scope)
        return ir.When(formula(node[1], scope), effect(node[2], scope))
    if key == "forall":
        expect_arity(node, 2, "forall", scope)
        variables = parameters(node[1], scope, kind="variable")
        return ir.ForallEffect(variables, effect(node[2], bind(scope, variables)))
    if key in ir.NUMERIC_EFFECT_OPS:
        expect_arity(node, 2, key, scope)
        return ir.NumericEffect(key, fluent(node[1], scope), num_expr(node[2], scope))
    return ir.AddEffect(atom(node, scope))
