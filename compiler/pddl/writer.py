"""IR -> canonical PDDL text.

Canonical means: the same IR always gives the same bytes, and everything the
IR keeps is written back — domain and problem names, requirement flags,
declaration order, parameter names, the spelling of every declaration.
Sections come in the order of the PDDL BNF; within a section, source order.
Comments and the source's own line breaks are not kept.

    IR --to_sexp--> nested tuples of tokens --layout.render--> text
"""
from __future__ import annotations

from typing import Callable, Iterable

from .. import ir
from .layout import SExp, render


def write_domain(domain: ir.Domain) -> str:
    sections: list[SExp] = [("define", ("domain", domain.name))]
    if domain.requirements:
        sections.append((":requirements", *domain.requirements))
    if domain.types:
        sections.append((":types", *_typed_names((t.name, t.parent) for t in domain.types)))
    if domain.constants:
        sections.append((":constants", *_typed(domain.constants)))
    if domain.predicates:
        sections.append((":predicates", *(_signature(p.name, p.params) for p in domain.predicates)))
    if domain.functions:
        sections.append((":functions", *_functions(domain.functions)))
    if domain.constraints is not None:
        sections.append((":constraints", to_sexp(domain.constraints)))
    sections.extend(_structure(s) for s in domain.structures)
    return _document(sections)


def write_problem(problem: ir.Problem) -> str:
    sections: list[SExp] = [("define", ("problem", problem.name)),
                            (":domain", problem.domain_name)]
    if problem.requirements:
        sections.append((":requirements", *problem.requirements))
    if problem.objects:
        sections.append((":objects", *_typed(problem.objects)))
    sections.append((":init", *(to_sexp(e) for e in problem.init)))
    if problem.goal is not None:
        sections.append((":goal", to_sexp(problem.goal)))
    if problem.constraints is not None:
        sections.append((":constraints", to_sexp(problem.constraints)))
    if problem.metric is not None:
        sections.append((":metric", problem.metric.direction, to_sexp(problem.metric.expr)))
    return _document(sections)


def _document(sections: list[SExp]) -> str:
    """``(define (KIND NAME)`` then one section per block, then ``)``."""
    head = "(" + render(sections[0][0]) + " " + render(sections[0][1])
    body = ["  " + render(s, 2) for s in sections[1:]]
    return "\n".join([head, *body]) + "\n)\n"


# ---------------------------------------------------------------------------
# Declarations


def _type_sexp(t: ir.TypeRef) -> SExp:
    return ("either", *t.types) if isinstance(t, ir.Either) else t


def _typed_names(entries: Iterable[tuple[str, ir.TypeRef]]) -> list[SExp]:
    """``a b - t c - u d``: one token per run of names of one type, so a long
    list breaks between runs, never inside one; untyped names (which the IR
    keeps last) are written bare."""
    return _runs(entries)


def _runs(entries: Iterable[tuple[str, ir.TypeRef]]) -> list[SExp]:
    out: list[SExp] = []
    run: list[str] = []
    current: ir.TypeRef = None
    for text, tref in entries:
        if run and tref != current:
            out.append(_run(run, current))
            run = []
        run.append(text)
        current = tref
    if run:
        out.append(_run(run, current))
    return out


def _run(run: list[str], tref: ir.TypeRef) -> str:
    if tref is None:
        return " ".join(run)
    return " ".join(run) + " - " + render(_type_sexp(tref))


def _typed(names: Iterable[ir.TypedName]) -> list[SExp]:
    return _typed_names((n.name, n.type) for n in names)


def _signature(name: str, params: tuple[ir.TypedName, ...]) -> SExp:
    return (name, *_typed(params))


def _functions(functions: tuple[ir.FunctionDecl, ...]) -> list[SExp]:
    """One function per item; the last of a run of one type carries its
    ``- type``, as in ``(f ?x) (g) - number``."""
    out: list[SExp] = []
    for i, f in enumerate(functions):
        sig = render(_signature(f.name, f.params))
        last_of_run = i + 1 == len(functions) or functions[i + 1].type != f.type
        out.append(sig + " - " + render(_type_sexp(f.type)) if last_of_run and f.type else sig)
    return out


def _structure(s: ir.Structure) -> SExp:
    if isinstance(s, ir.DerivedPredicate):
        return (":derived", _signature(s.predicate, s.params), to_sexp(s.body))
    fields: list[SExp] = [":parameters", tuple(_typed(s.parameters))]
    if isinstance(s, ir.DurativeAction):
        kind = ":durative-action"
        parts = ((":duration", s.duration), (":condition", s.condition), (":effect", s.effect))
    else:
        kind = ":action"
        parts = ((":precondition", s.precondition), (":effect", s.effect))
    for key, value in parts:
        if value is not None:
            fields.extend((key, to_sexp(value)))
    return (kind, s.name, *fields)


# ---------------------------------------------------------------------------
# Formulas, effects and expressions: one template per node kind.
#
# A template is a tuple of tokens and child nodes (or a plain token for a
# leaf); ``to_sexp`` fills in the children bottom-up with an explicit stack.


def _names(variables: tuple[ir.TypedName, ...]) -> SExp:
    return tuple(_typed(variables))


def _timed_head(when: str) -> tuple[str, str]:
    return ("over", "all") if when == "all" else ("at", when)


_TEMPLATES: dict[type, Callable[..., SExp]] = {
    ir.Var: lambda n: n.name,
    ir.Const: lambda n: n.name,
    ir.NumberLit: lambda n: n.text,
    ir.DurationVar: lambda n: "?duration",
    ir.TotalTime: lambda n: ("total-time",),
    ir.IsViolated: lambda n: ("is-violated", n.preference),
    ir.FuncTerm: lambda n: (n.name, *n.args),
    ir.Arith: lambda n: (n.op, *n.args),
    ir.Atom: lambda n: (n.predicate, *n.args),
    ir.Equals: lambda n: ("=", n.left, n.right),
    ir.Not: lambda n: ("not", n.arg),
    ir.And: lambda n: ("and", *n.args) if n.args else (),
    ir.Or: lambda n: ("or", *n.args),
    ir.Imply: lambda n: ("imply", n.left, n.right),
    ir.Exists: lambda n: ("exists", _names(n.variables), n.body),
    ir.Forall: lambda n: ("forall", _names(n.variables), n.body),
    ir.Comparison: lambda n: (n.op, n.left, n.right),
    ir.Preference: lambda n: ("preference", n.name, n.body) if n.name else ("preference", n.body),
    ir.Timed: lambda n: (*_timed_head(n.when), n.body),
    ir.Modal: lambda n: ("at", "end", *n.args) if n.op == "at-end" else (n.op, *n.numbers, *n.args),
    ir.AndEffect: lambda n: ("and", *n.args) if n.args else (),
    ir.AddEffect: lambda n: n.atom,
    ir.DelEffect: lambda n: ("not", n.atom),
    ir.NumericEffect: lambda n: (n.op, n.fluent, n.value),
    ir.When: lambda n: ("when", n.condition, n.effect),
    ir.ForallEffect: lambda n: ("forall", _names(n.variables), n.effect),
    ir.TimedEffect: lambda n: ("at", n.when, n.effect),
    ir.FluentInit: lambda n: ("=", n.fluent, n.value),
    ir.TimedInit: lambda n: ("at", n.time, n.fact),
}


def _template(node) -> SExp:
    try:
        make = _TEMPLATES[type(node)]
    except KeyError:
        raise TypeError(f"the PDDL writer has no rule for {type(node).__name__}") from None
    return make(node)


def _is_node(x) -> bool:
    return not isinstance(x, (str, tuple))


def to_sexp(root) -> SExp:
    """Formula / effect / expression / init element -> s-expression."""
    done: dict[int, SExp] = {}
    keep_alive = []  # ids stay unique only while the nodes live
    stack = [root]
    while stack:
        node = stack[-1]
        if id(node) in done:
            stack.pop()
            continue
        tmpl = _template(node)
        if isinstance(tmpl, str):
            done[id(node)] = tmpl
        elif _is_node(tmpl):  # AddEffect delegates to its atom
            if id(tmpl) not in done:
                stack.append(tmpl)
                continue
            done[id(node)] = done[id(tmpl)]
        else:
            pending = [c for c in tmpl if _is_node(c) and id(c) not in done]
            if pending:
                stack.extend(pending)
                continue
            done[id(node)] = tuple(done[id(c)] if _is_node(c) else c for c in tmpl)
        keep_alive.append(node)
        stack.pop()
    return done[id(root)]
