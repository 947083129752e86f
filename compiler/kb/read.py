"""RDF trees and typed lists -> IR: the inside of ``extract``.

``TreeReader.read`` rebuilds the IR value of one tree, walking an explicit
stack: each kind method returns either a finished value (a leaf) or a
``_Pending`` (the children to read, and how to build the node from their
values), so depth costs no recursion.  A variable is in scope exactly when
the walk passed the quantifier or declaration that binds its individual;
an argument referring to anything else is refused.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping

from rdflib import URIRef

from .. import ir
from .. import vocab as V
from .crumbs import Crumb, fail, push
from .index import Reader
from .iri import curie
from .kinds import (
    EFFECT, EXPRESSION, FORMULA, FUNCTION_TERM, INIT_VALUE, IR_OF_KIND, NUMBER,
    SLOT_NAMES, TIMED_FACT, keyword, kinds_of_slot, label,
)

Scope = Mapping[URIRef, str]  # variable individual -> its name


@dataclass(frozen=True)
class Names:
    """What trees may refer to, by individual -> PDDL name."""

    predicates: Mapping[URIRef, str]
    functions: Mapping[URIRef, str]
    constants: Mapping[URIRef, str]  # domain constants, and a problem's objects
    types: Mapping[URIRef, str]  # the domain's type classes


class _Pending:
    """A node whose children are still to be read."""

    __slots__ = ("children", "build")

    def __init__(self, children: list, build: Callable[[list], object]):
        self.children = children  # (node, slot, scope, crumb) for each
        self.build = build


class TreeReader:
    def __init__(self, reader: Reader, names: Names):
        self._r = reader
        self._names = names
        self._slot_kinds = {slot: kinds_of_slot(slot) for slot in SLOT_NAMES}
        self._methods = {
            ir.Atom: self._atom, ir.Equals: self._equals, ir.Not: self._not,
            ir.And: self._junction, ir.Or: self._junction, ir.Imply: self._imply,
            ir.Exists: self._quantifier, ir.Forall: self._quantifier,
            ir.Comparison: self._comparison, ir.Preference: self._preference,
            ir.Timed: self._timed, ir.Modal: self._modal,
            ir.AndEffect: self._and_effect, ir.AddEffect: self._literal_effect,
            ir.DelEffect: self._literal_effect, ir.NumericEffect: self._numeric_effect,
            ir.When: self._when, ir.ForallEffect: self._forall_effect,
            ir.TimedEffect: self._timed_effect, ir.NumberLit: self._number,
            ir.FuncTerm: self._func_term, ir.Arith: self._arith,
            ir.DurationVar: self._leaf, ir.TotalTime: self._leaf,
            ir.IsViolated: self._is_violated, ir.Var: self._term_ref,
            ir.FluentInit: self._fluent_init, ir.TimedInit: self._timed_init,
        }

    # -- entry points -------------------------------------------------------

    def read(self, node, slot: frozenset, scope: Scope, crumb: Crumb):
        """The IR value of the tree rooted at ``node``, which fills ``slot``."""
        first = self._expand(node, slot, scope, crumb)
        if not isinstance(first, _Pending):
            return first
        stack = [(first, [])]
        while True:
            pending, done = stack[-1]
            if len(done) < len(pending.children):
                value = self._expand(*pending.children[len(done)])
                if isinstance(value, _Pending):
                    stack.append((value, []))
                else:
                    done.append(value)
                continue
            value = pending.build(done)
            stack.pop()
            if not stack:
                return value
            stack[-1][1].append(value)

    def variables(self, owner, link: URIRef, cls: URIRef, crumb: Crumb, word: str):
        """The typed list ``owner`` binds along ``link``, and the scope it adds."""
        entries, added = [], {}
        for i, var in enumerate(self._r.children(owner, link, V.hasArgumentIndex, crumb)):
            here = push(crumb, f"{word}[{i}]")
            self._r.enter(var, here)
            self._r.expect_type(var, cls, here)
            name = self._r.string(var, V.pddlName, here)
            entries.append(ir.TypedName(name, self.type_ref(var, here)))
            added[var] = name
        return tuple(entries), added

    def type_ref(self, node, crumb: Crumb, link: URIRef = V.declaredType) -> ir.TypeRef:
        named = self._r.optional(node, link, crumb)
        either = self._r.optional(node, V.eitherType, crumb)
        if named is not None and either is not None:
            fail(crumb, f"{curie(node)} has both {curie(link)} and {curie(V.eitherType)}")
        if named is not None:
            return self.type_name(named, crumb)
        if either is None:
            return None
        here = push(crumb, "either")
        self._r.enter(either, here)
        self._r.expect_type(either, V.EitherType, here)
        members = []
        for k, member in enumerate(self._r.children(either, V.hasMember, V.hasArgumentIndex, here)):
            at = push(crumb, f"either[{k}]")
            self._r.enter(member, at)
            self._r.expect_type(member, V.EitherMember, at)
            members.append(self.type_name(self._r.one(member, V.memberType, at), at))
        return ir.Either(tuple(members))

    def type_name(self, cls, crumb: Crumb) -> str:
        if cls == V.number:
            return "number"
        return self._lookup(self._names.types, cls, "type", crumb)

    # -- helpers ------------------------------------------------------------

    def _expand(self, node, slot, scope, crumb):
        self._r.enter(node, crumb)
        kind = self._r.kind(node, self._slot_kinds[slot], crumb, SLOT_NAMES[slot])
        cls, op = IR_OF_KIND[kind]
        return self._methods[cls](node, cls, op, slot, scope, crumb)

    def _lookup(self, table, target, what: str, crumb: Crumb) -> str:
        name = table.get(target)
        if name is None:
            fail(crumb, f"{curie(target)} is not a declared {what} of this domain")
        return name

    def _args(self, node, scope: Scope, crumb: Crumb) -> tuple:
        terms = []
        for i, arg in enumerate(self._r.children(node, V.hasArgument, V.hasArgumentIndex, crumb)):
            here = push(crumb, f"argument[{i}]")
            self._r.enter(arg, here)
            self._r.kind(arg, {V.TermReference}, here, "a term reference")
            terms.append(self._term(arg, scope, here))
        return tuple(terms)

    def _term(self, ref, scope: Scope, crumb: Crumb):
        target = self._r.one(ref, V.refersToTerm, crumb)
        if target in scope:
            return ir.Var(scope[target])
        if target in self._names.constants:
            return ir.Const(self._names.constants[target])
        fail(crumb, f"refers to {curie(target)}, which is not a variable in scope, "
                    "a constant of the domain or an object of the problem")

    def _operands(self, node, slot, scope, crumb, word, prop=V.hasOperand, start=0):
        kids = self._r.children(node, prop, V.hasPosition, push(crumb, word))
        return [(kid, slot, scope, push(crumb, f"{word}[{start + k}]")) for k, kid in enumerate(kids)]

    def _single(self, node, prop, slot, scope, crumb, word):
        return (self._r.one(node, prop, push(crumb, word)), slot, scope, push(crumb, word))

    # -- one method per node kind ---------------------------------------------

    def _atom(self, node, cls, op, slot, scope, crumb):
        name = self._lookup(self._names.predicates,
                            self._r.one(node, V.refersToPredicate, push(crumb, "atom")),
                            "predicate", push(crumb, "atom"))
        return ir.Atom(name, self._args(node, scope, push(crumb, label("atom", name))))

    def _equals(self, node, cls, op, slot, scope, crumb):
        args = self._args(node, scope, push(crumb, "="))
        if len(args) != 2:
            fail(push(crumb, "="), f"{curie(node)} has {len(args)} arguments, expected 2")
        return ir.Equals(*args)

    def _not(self, node, cls, op, slot, scope, crumb):
        return _Pending([self._single(node, V.hasOperand, FORMULA, scope, crumb, "not")],
                        lambda v: ir.Not(v[0]))

    def _junction(self, node, cls, op, slot, scope, crumb):
        kids = self._operands(node, FORMULA, scope, crumb, keyword(cls))
        return _Pending(kids, lambda v: cls(tuple(v)))

    def _imply(self, node, cls, op, slot, scope, crumb):
        return _Pending([self._single(node, V.hasAntecedent, FORMULA, scope, crumb, "imply[0]"),
                         self._single(node, V.hasConsequent, FORMULA, scope, crumb, "imply[1]")],
                        lambda v: ir.Imply(v[0], v[1]))

    def _quantifier(self, node, cls, op, slot, scope, crumb):
        word = keyword(cls)
        variables, added = self.variables(node, V.bindsVariable, V.QuantifiedVariable,
                                          push(crumb, word), "variable")
        body = self._single(node, V.hasBody, FORMULA, {**scope, **added}, crumb, word)
        return _Pending([body], lambda v: cls(variables, v[0]))

    def _comparison(self, node, cls, op, slot, scope, crumb):
        kids = self._operands(node, EXPRESSION, scope, crumb, op)
        if len(kids) != 2:
            fail(push(crumb, op), f"{curie(node)} has {len(kids)} operands, expected 2")
        return _Pending(kids, lambda v: ir.Comparison(op, v[0], v[1]))

    def _preference(self, node, cls, op, slot, scope, crumb):
        name = self._r.optional_string(node, V.preferenceName, push(crumb, "preference"))
        body = self._single(node, V.hasBody, FORMULA, scope, crumb, label("preference", name))
        return _Pending([body], lambda v: ir.Preference(name, v[0]))

    def _timed(self, node, cls, op, slot, scope, crumb):
        body = self._single(node, V.hasBody, FORMULA, scope, crumb, keyword(cls, op))
        return _Pending([body], lambda v: ir.Timed(op, v[0]))

    def _modal(self, node, cls, op, slot, scope, crumb):
        bounds = self._operands(node, NUMBER, scope, crumb, op, prop=V.hasNumericBound)
        args = self._operands(node, FORMULA, scope, crumb, op, start=len(bounds))
        n = len(bounds)
        return _Pending(bounds + args, lambda v: ir.Modal(op, tuple(v[:n]), tuple(v[n:])))

    def _and_effect(self, node, cls, op, slot, scope, crumb):
        return _Pending(self._operands(node, EFFECT, scope, crumb, "and"),
                        lambda v: ir.AndEffect(tuple(v)))

    def _literal_effect(self, node, cls, op, slot, scope, crumb):
        word = keyword(cls)
        at = push(crumb, word)
        name = self._lookup(self._names.predicates, self._r.one(node, V.assignsFluent, at),
                            "predicate", at)
        if self._r.boolean(node, V.assignsValue, at) != (cls is ir.AddEffect):
            fail(at, f"{curie(V.assignsValue)} of {curie(node)} contradicts its kind")
        return cls(ir.Atom(name, self._args(node, scope, push(crumb, label(word, name)))))

    def _numeric_effect(self, node, cls, op, slot, scope, crumb):
        return _Pending([self._single(node, V.hasFluentTerm, FUNCTION_TERM, scope, crumb, f"{op}[0]"),
                         self._single(node, V.hasValueExpression, EXPRESSION, scope, crumb, f"{op}[1]")],
                        lambda v: ir.NumericEffect(op, v[0], v[1]))

    def _when(self, node, cls, op, slot, scope, crumb):
        return _Pending([self._single(node, V.hasCondition, FORMULA, scope, crumb, "when[0]"),
                         self._single(node, V.hasBody, EFFECT, scope, crumb, "when[1]")],
                        lambda v: ir.When(v[0], v[1]))

    def _forall_effect(self, node, cls, op, slot, scope, crumb):
        variables, added = self.variables(node, V.bindsVariable, V.QuantifiedVariable,
                                          push(crumb, "forall"), "variable")
        body = self._single(node, V.hasBody, EFFECT, {**scope, **added}, crumb, "forall")
        return _Pending([body], lambda v: ir.ForallEffect(variables, v[0]))

    def _timed_effect(self, node, cls, op, slot, scope, crumb):
        body = self._single(node, V.hasBody, EFFECT, scope, crumb, keyword(cls, op))
        return _Pending([body], lambda v: ir.TimedEffect(op, v[0]))

    def _number(self, node, cls, op, slot, scope, crumb):
        return ir.NumberLit(self._r.string(node, V.lexicalForm, push(crumb, "number")))

    def _func_term(self, node, cls, op, slot, scope, crumb):
        at = push(crumb, "fluent")
        name = self._lookup(self._names.functions, self._r.one(node, V.refersToFunction, at),
                            "function", at)
        return ir.FuncTerm(name, self._args(node, scope, push(crumb, label("fluent", name))))

    def _arith(self, node, cls, op, slot, scope, crumb):
        return _Pending(self._operands(node, EXPRESSION, scope, crumb, op),
                        lambda v: ir.Arith(op, tuple(v)))

    def _leaf(self, node, cls, op, slot, scope, crumb):
        return cls()

    def _is_violated(self, node, cls, op, slot, scope, crumb):
        return ir.IsViolated(self._r.string(node, V.preferenceName, push(crumb, "is-violated")))

    def _term_ref(self, node, cls, op, slot, scope, crumb):
        term = self._term(node, scope, push(crumb, "term"))
        wanted = ir.Const if slot is INIT_VALUE else ir.Var
        if not isinstance(term, wanted):
            fail(push(crumb, "term"), f"{curie(node)} should refer to "
                                      f"{'an object' if wanted is ir.Const else 'a variable'}")
        return term

    def _fluent_init(self, node, cls, op, slot, scope, crumb):
        return _Pending([self._single(node, V.hasFluentTerm, FUNCTION_TERM, scope, crumb, "=[0]"),
                         self._single(node, V.hasValueExpression, INIT_VALUE, scope, crumb, "=[1]")],
                        lambda v: ir.FluentInit(v[0], v[1]))

    def _timed_init(self, node, cls, op, slot, scope, crumb):
        return _Pending([self._single(node, V.hasTime, NUMBER, scope, crumb, "at[0]"),
                         self._single(node, V.hasBody, TIMED_FACT, scope, crumb, "at[1]")],
                        lambda v: ir.TimedInit(v[0], v[1]))
