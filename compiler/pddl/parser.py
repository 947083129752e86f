"""PDDL text -> IR: the front end.

    text --read_sexps--> located s-expressions --parse_domain/problem--> IR

Sections may come in any order; each may appear once.  Declarations are read
before the parts that use them, so a use is checked against every
declaration of the file wherever it stands.  The features accepted are the
whole of ``owl2pddl.ir``; anything else (``:length``, continuous effects,
object fluents as terms, ...) is a located error naming it.
"""
from __future__ import annotations

from dataclasses import replace
from types import MappingProxyType
from typing import Optional

from .. import ir
from ..errors import PddlError, SourceLocation
from ..recursion import deep_recursion
from .context import (
    NUMBER_RE, NameTable, Scope, check_name, describe, expect_arity, expect_list,
    is_keyword, lookup,
)
from .formulas import (
    atom, bind, effect, fluent, formula, metric_expr, number, parameters, term,
    type_ref, typed_list,
)
from .sexp import SExp, SList, read_sexps

REQUIREMENTS = (
    ":strips", ":typing", ":negative-preconditions", ":disjunctive-preconditions",
    ":equality", ":existential-preconditions", ":universal-preconditions",
    ":quantified-preconditions", ":conditional-effects", ":fluents",
    ":numeric-fluents", ":object-fluents", ":adl", ":durative-actions",
    ":duration-inequalities", ":continuous-effects", ":derived-predicates",
    ":timed-initial-literals", ":preferences", ":constraints", ":action-costs",
)

#: Formulas nest; the structural parser recurses once or twice per level.
_RECURSION_LIMIT = 20_000


def parse_domain(text: str, filename: str = "<domain>") -> ir.Domain:
    with deep_recursion(_RECURSION_LIMIT):
        top = _define(read_sexps(text, filename), "domain", filename)
        return _DomainReader(Scope(filename)).read(top)


def parse_problem(text: str, filename: str = "<problem>",
                  domain: Optional[ir.Domain] = None) -> ir.Problem:
    """Read a problem against its domain: every name is checked against the
    domain's declarations, so the domain is required."""
    if domain is None:
        raise TypeError("parse_problem needs the problem's domain (an ir.Domain)")
    with deep_recursion(_RECURSION_LIMIT):
        top = _define(read_sexps(text, filename), "problem", filename)
        return _ProblemReader(filename, domain).read(top)


def _define(items: list[SExp], kind: str, filename: str) -> SList:
    """The file holds exactly one ``(define (KIND NAME) ...)``."""
    scope = Scope(filename)
    if not items:
        raise PddlError(f"expected (define ({kind} NAME) ...), found an empty file",
                        SourceLocation(filename, 1, 1))
    top = expect_list(items[0], f"(define ({kind} NAME) ...)", scope, min_len=2)
    if not is_keyword(top[0], "define"):
        scope.fail(top, f"expected (define ({kind} NAME) ...), found {describe(top)}")
    header = expect_list(top[1], f"({kind} NAME)", scope, min_len=2)
    if not is_keyword(header[0], kind):
        scope.fail(header, f"expected ({kind} NAME), found {describe(header)}")
    expect_arity(header, 1, kind, scope)
    if len(items) > 1:
        scope.fail(items[1], f"expected the end of the file after the {kind}, found {describe(items[1])}")
    return top


def _sections(top: SList, scope: Scope, allowed: tuple[str, ...]) -> dict[str, list[SList]]:
    """Group ``(:keyword ...)`` sections; structures (actions, axioms) may
    repeat, every other section appears at most once."""
    found: dict[str, list[SList]] = {}
    for node in top[2:]:
        node = expect_list(node, "a section such as (:predicates ...)", scope, min_len=1)
        key = node[0].lower() if isinstance(node[0], str) else None
        if key not in allowed:
            scope.fail(node, f"unknown section {describe(node[0])}; expected one of {', '.join(allowed)}")
        if found.get(key) and key not in _REPEATABLE:
            scope.fail(node, f"duplicate section {node[0]}")
        found.setdefault(key, []).append(node)
    return found


_REPEATABLE = frozenset({":action", ":durative-action", ":derived"})


def _requirements(node: Optional[SList], scope: Scope) -> tuple[str, ...]:
    if node is None:
        return ()
    out = []
    for req in node[1:]:
        if not isinstance(req, str) or req.lower() not in REQUIREMENTS:
            scope.fail(req, f"unknown requirement {describe(req)}")
        out.append(str(req))
    return tuple(out)


def _one(sections: dict[str, list[SList]], key: str) -> Optional[SList]:
    nodes = sections.get(key)
    return nodes[0] if nodes else None


class _DomainReader:
    """Reads a domain in dependency order: types, constants, predicates and
    functions first, then the structures that use them."""

    SECTIONS = (":requirements", ":types", ":constants", ":predicates", ":functions",
                ":constraints", ":action", ":durative-action", ":derived")

    def __init__(self, scope: Scope):
        self.scope = scope

    def read(self, top: SList) -> ir.Domain:
        name = check_name(top[1][1], "domain", self.scope)
        sections = _sections(top, self.scope, self.SECTIONS)
        requirements = _requirements(_one(sections, ":requirements"), self.scope)
        types = self._types(_one(sections, ":types"))
        constants = self._constants(_one(sections, ":constants"))
        predicates = self._predicates(_one(sections, ":predicates"), sections.get(":derived", ()))
        functions = self._functions(_one(sections, ":functions"))
        constraints = _one(sections, ":constraints")
        structures = tuple(self._structure(n) for n in top[2:]
                           if n[0].lower() in _REPEATABLE)
        return ir.Domain(
            name=name, requirements=requirements, types=types, constants=constants,
            predicates=predicates, functions=functions,
            constraints=self._constraints(constraints), structures=structures)

    # -- declarations --------------------------------------------------------

    def _types(self, node: Optional[SList]) -> tuple[ir.TypeDecl, ...]:
        if node is None:
            return ()
        names = NameTable("type", self.scope)
        items = node[1:]
        for i, item in enumerate(items):
            after_dash = i > 0 and items[i - 1] == "-"
            if isinstance(item, str) and item != "-" and not after_dash:
                names.add(item, check_name(item, "type", self.scope), str(item))
        # A type named only as a supertype is declared by that use, as UP and
        # Fast Downward read it; "object" is always known.
        known = dict(names.entries)
        for i, item in enumerate(items):
            if i > 0 and items[i - 1] == "-" and isinstance(item, str):
                known.setdefault(item.lower(), check_name(item, "type", self.scope))
        known.setdefault(ir.OBJECT, ir.OBJECT)
        self.scope = replace(self.scope, types=MappingProxyType(known))
        entries = typed_list(SList(items, node.line, node.col), self.scope,
                             variables=False, kind="type")
        decls = tuple(ir.TypeDecl(tn.name, tn.type) for _, tn in entries)
        self._check_type_cycles(decls, node)
        return decls

    def _check_type_cycles(self, decls: tuple[ir.TypeDecl, ...], node: SList) -> None:
        parent = {d.name.lower(): d.parent.lower() for d in decls if isinstance(d.parent, str)}
        for start in parent:
            seen, cur = {start}, parent.get(start)
            while cur is not None:
                if cur in seen:
                    self.scope.fail(node, f"type '{start}' is its own supertype (a cycle in :types)")
                seen.add(cur)
                cur = parent.get(cur)

    def _constants(self, node: Optional[SList]) -> tuple[ir.TypedName, ...]:
        if node is None:
            return ()
        entries = typed_list(SList(node[1:], node.line, node.col), self.scope,
                             variables=False, kind="constant")
        table = NameTable("constant", self.scope)
        for tok, tn in entries:
            table.add(tok, tn.name, tn.name)
        self.scope = replace(self.scope, objects=table.frozen())
        return tuple(tn for _, tn in entries)

    def _predicates(self, node: Optional[SList], derived: list[SList]) -> tuple[ir.PredicateDecl, ...]:
        table = NameTable("predicate", self.scope)
        decls = []
        for item in (node[1:] if node is not None else ()):
            decl = self._signature(item, "predicate")
            table.add(item, decl.name, decl)
            decls.append(decl)
        # PDDL 2.2: a derived predicate is declared in :predicates like any other.
        for axiom in derived:
            head = expect_list(axiom[1] if len(axiom) > 1 else axiom, "(PREDICATE ?x ...)",
                               self.scope, min_len=1)
            if isinstance(head[0], str) and head[0].lower() not in table.entries:
                self.scope.fail(head[0], f"derived predicate '{head[0]}' is not declared in "
                                         ":predicates (declare it there with its parameters)")
        self.scope = replace(self.scope, predicates=table.frozen())
        return tuple(decls)

    def _signature(self, item: SExp, kind: str) -> ir.PredicateDecl:
        item = expect_list(item, f"a {kind} such as (on ?x ?y)", self.scope, min_len=1)
        name = check_name(item[0], kind, self.scope)
        params = parameters(SList(item[1:], item.line, item.col), self.scope)
        return ir.PredicateDecl(name, params)

    def _functions(self, node: Optional[SList]) -> tuple[ir.FunctionDecl, ...]:
        if node is None:
            return ()
        table = NameTable("function", self.scope)
        decls: list[ir.FunctionDecl] = []
        pending: list[tuple[SList, ir.PredicateDecl]] = []
        items, i = node[1:], 0
        while i < len(items):
            item = items[i]
            if item == "-":
                if not pending or i + 1 >= len(items):
                    self.scope.fail(item, "expected (f ...) - TYPE in :functions")
                ftype = self._function_type(items[i + 1])
                decls.extend(ir.FunctionDecl(s.name, s.params, ftype) for _, s in pending)
                pending, i = [], i + 2
                continue
            sig = self._signature(item, "function")
            table.add(item, sig.name, sig)
            pending.append((item, sig))
            i += 1
        decls.extend(ir.FunctionDecl(s.name, s.params, None) for _, s in pending)
        self.scope = replace(self.scope, functions=MappingProxyType(
            {d.name.lower(): d for d in decls}))
        return tuple(decls)

    def _function_type(self, node: SExp) -> ir.TypeRef:
        if is_keyword(node, "number"):
            return str(node)
        return type_ref(node, self.scope)

    def _constraints(self, node: Optional[SList]) -> Optional[ir.Formula]:
        if node is None:
            return None
        expect_arity(node, 1, ":constraints", self.scope)
        return formula(node[1], replace(self.scope, modal=True, preferences=True))

    # -- structures ----------------------------------------------------------

    def _structure(self, node: SList) -> ir.Structure:
        key = node[0].lower()
        if key == ":derived":
            return self._derived(node)
        return self._action(node, durative=(key == ":durative-action"))

    def _derived(self, node: SList) -> ir.DerivedPredicate:
        expect_arity(node, 2, ":derived", self.scope)
        head = self._signature(node[1], "derived predicate")
        decl = lookup(self.scope.predicates, node[1][0], "predicate", self.scope)
        if len(head.params) != len(decl.params):
            self.scope.fail(node[1], f"derived predicate '{decl.name}' is declared with "
                                     f"{len(decl.params)} parameters, found {len(head.params)}")
        name = decl.name
        return ir.DerivedPredicate(name, head.params, formula(node[2], bind(self.scope, head.params)))

    def _action(self, node: SList, durative: bool) -> ir.Structure:
        kind = ":durative-action" if durative else ":action"
        if len(node) < 2:
            self.scope.fail(node, f"expected ({kind} NAME :parameters (...) ...), found no name")
        name = check_name(node[1], "action", self.scope)
        keys = (":parameters", ":duration", ":condition", ":effect") if durative else \
               (":parameters", ":precondition", ":effect")
        fields = _keyword_fields(node, 2, keys, self.scope, f"action '{name}'")
        params = parameters(fields[":parameters"], self.scope) if ":parameters" in fields else ()
        scope = bind(replace(self.scope, durative=durative), params)
        if durative:
            return ir.DurativeAction(
                name, params,
                duration=_opt(fields.get(":duration"), formula, scope),
                condition=_opt(fields.get(":condition"), formula, replace(scope, preferences=True)),
                effect=_opt(fields.get(":effect"), effect, scope))
        return ir.Action(
            name, params,
            precondition=_opt(fields.get(":precondition"), formula, replace(scope, preferences=True)),
            effect=_opt(fields.get(":effect"), effect, scope))


def _opt(node: Optional[SExp], parse, scope: Scope):
    return None if node is None else parse(node, scope)


def _keyword_fields(node: SList, start: int, keys: tuple[str, ...], scope: Scope,
                    owner: str) -> dict[str, SExp]:
    """``:key value :key value ...`` with each key at most once."""
    fields: dict[str, SExp] = {}
    items = node[start:]
    for i in range(0, len(items), 2):
        key = items[i]
        if not isinstance(key, str) or key.lower() not in keys:
            scope.fail(key, f"expected one of {', '.join(keys)} in {owner}, found {describe(key)}")
        if key.lower() in fields:
            scope.fail(key, f"duplicate {key} in {owner}")
        if i + 1 >= len(items):
            scope.fail(key, f"expected a value after {key} in {owner}, found the end of the list")
        fields[key.lower()] = items[i + 1]
    return fields


class _ProblemReader:
    SECTIONS = (":domain", ":requirements", ":objects", ":init", ":goal",
                ":constraints", ":metric")

    def __init__(self, filename: str, domain: ir.Domain):
        self.domain = domain
        self.scope = _scope_of(domain, filename)

    def read(self, top: SList) -> ir.Problem:
        scope = self.scope
        name = check_name(top[1][1], "problem", scope)
        sections = _sections(top, scope, self.SECTIONS)
        domain_name = self._domain_name(_one(sections, ":domain"), top)
        requirements = _requirements(_one(sections, ":requirements"), scope)
        objects = self._objects(_one(sections, ":objects"))
        init = self._init(_one(sections, ":init"))
        goal = self._goal(_one(sections, ":goal"))
        constraints = _one(sections, ":constraints")
        if constraints is not None:
            expect_arity(constraints, 1, ":constraints", scope)
            constraints = formula(constraints[1], replace(self.scope, modal=True, preferences=True))
        return ir.Problem(name, domain_name, requirements, objects, init, goal,
                          constraints, self._metric(_one(sections, ":metric")))

    def _domain_name(self, node: Optional[SList], top: SList) -> str:
        if node is None:
            self.scope.fail(top, "expected a (:domain NAME) section, found none")
        expect_arity(node, 1, ":domain", self.scope)
        name = check_name(node[1], "domain", self.scope)
        if name.lower() != self.domain.name.lower():
            self.scope.fail(node[1], f"problem is for domain '{name}', "
                                     f"but the domain given is '{self.domain.name}'")
        return self.domain.name  # a reference: spelled as declared

    def _objects(self, node: Optional[SList]) -> tuple[ir.TypedName, ...]:
        if node is None:
            return ()
        entries = typed_list(SList(node[1:], node.line, node.col), self.scope,
                             variables=False, kind="object")
        table = NameTable("object", self.scope)
        table.entries.update(self.scope.objects)
        constants = set(table.entries)
        objects = []
        for tok, tn in entries:
            if tn.name.lower() in constants:
                self.scope.fail(tok, f"object '{tn.name}' is already a constant of the domain")
            table.add(tok, tn.name, tn.name)
            objects.append(tn)
        self.scope = replace(self.scope, objects=table.frozen())
        return tuple(objects)

    def _init(self, node: Optional[SList]) -> tuple[ir.InitElement, ...]:
        if node is None:
            return ()
        return tuple(self._init_element(item, timed_ok=True) for item in node[1:])

    def _init_element(self, item: SExp, timed_ok: bool) -> ir.InitElement:
        scope = self.scope
        item = expect_list(item, "an initial fact such as (on a b)", scope, min_len=1)
        head = item[0]
        if timed_ok and is_keyword(head, "at") and len(item) == 3 \
                and isinstance(item[2], SList) and _is_number(item[1]):
            return ir.TimedInit(number(item[1], scope), self._init_element(item[2], timed_ok=False))
        if is_keyword(head, "not"):
            expect_arity(item, 1, "not", scope)
            inner = expect_list(item[1], "an atom", scope, min_len=1)
            return ir.Not(self._ground_atom(inner))
        if is_keyword(head, "="):
            expect_arity(item, 2, "=", scope)
            value = item[2]
            if isinstance(value, str) and not _is_number(value):
                value = term(value, scope)
            else:
                value = number(value, scope)
            return ir.FluentInit(fluent(self._ground(item[1]), scope), value)
        return self._ground_atom(item)

    def _ground_atom(self, node: SList) -> ir.Atom:
        return atom(self._ground(node), self.scope)

    def _ground(self, node: SExp) -> SExp:
        """Initial facts name objects only: refuse a variable before lookup."""
        for arg in (node[1:] if isinstance(node, SList) else ()):
            if isinstance(arg, str) and arg.startswith("?"):
                self.scope.fail(arg, f"initial facts are ground: expected an object, found '{arg}'")
        return node

    def _goal(self, node: Optional[SList]) -> Optional[ir.Formula]:
        if node is None:
            return None
        expect_arity(node, 1, ":goal", self.scope)
        return formula(node[1], replace(self.scope, preferences=True))

    def _metric(self, node: Optional[SList]) -> Optional[ir.Metric]:
        if node is None:
            return None
        expect_arity(node, 2, ":metric", self.scope)
        if not is_keyword(node[1], "minimize", "maximize"):
            self.scope.fail(node[1], f"expected minimize or maximize, found {describe(node[1])}")
        return ir.Metric(node[1].lower(), metric_expr(node[2], self.scope))


def _is_number(node: SExp) -> bool:
    return isinstance(node, str) and bool(NUMBER_RE.match(node))


def _scope_of(domain: ir.Domain, filename: str) -> Scope:
    """The names a problem may use: its domain's."""
    types = {t.name.lower(): t.name for t in domain.types}
    types.setdefault(ir.OBJECT, ir.OBJECT)
    preds = {p.name.lower(): p for p in domain.predicates}
    return Scope(
        filename,
        types=MappingProxyType(types),
        predicates=MappingProxyType(preds),
        functions=MappingProxyType({f.name.lower(): f for f in domain.functions}),
        objects=MappingProxyType({c.name.lower(): c.name for c in domain.constants}))
