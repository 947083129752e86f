"""IR trees and typed lists -> triples: the inside of ``populate``.

``TreeWriter.write`` turns one formula, effect, expression or initial fact
into one individual per IR node, walking an explicit stack, so a formula
nested 5,000 deep costs no recursion.  Children are named by their slot in
the parent (``N/0``, ``N/1``, ...), arguments ``N/arg/i``, bound variables
``N/var/x``, and an ``(either ...)`` type ``OWNER/either``; ordered children
carry ``o2p:hasPosition``, arguments, variables and either members
``plan:hasArgumentIndex``.

Invariants: every node made here has exactly one kind class (see ``kinds``)
and one ``belongsToDomain``/``belongsToProblem`` link; a reference (to a
predicate, function, constant, object or variable) is resolved by its
lower-cased name, the innermost binding of a variable winning.  A value the
IR's type annotations do not allow in a slot is a ``TypeError`` (a bug of
the caller); an unbound variable or undeclared name is a ``KBError``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

from rdflib import Graph, Literal, URIRef

from .. import ir
from .. import vocab as V
from .crumbs import Crumb, fail, push, trail
from .iri import LocalNames, segment, variable_segment
from .kinds import (
    EFFECT, EXPRESSION, FORMULA, FUNCTION_TERM, INIT_VALUE, NUMBER, SLOT_NAMES,
    TIMED_FACT, keyword, kind_class, label,
)

Scope = Mapping[str, URIRef]  # lower-cased variable name -> variable individual


def to_graph(triples) -> Graph:
    """A new graph of ``triples`` with the owl2pddl prefixes bound."""
    graph = Graph()
    for prefix, namespace in V.PREFIXES.items():
        graph.bind(prefix, namespace)
    graph.addN((s, p, o, graph) for s, p, o in triples)
    return graph


class Sink:
    """The triples of one domain or one problem.  Every node made through
    ``node`` belongs to ``owner`` (via ``owner_link``)."""

    def __init__(self, owner_link: URIRef, owner: URIRef):
        self.triples: list[tuple] = []
        self._owner_link = owner_link
        self._owner = owner

    def add(self, s, p, o) -> None:
        self.triples.append((s, p, o))

    def node(self, iri: URIRef, *classes: URIRef) -> None:
        for cls in classes:
            self.triples.append((iri, V.RDF.type, cls))
        self.triples.append((iri, self._owner_link, self._owner))



class TypeClasses:
    """The PDDL type classes of one domain, keyed by lower-cased name, with
    the spelling first registered (declarations are registered first)."""

    def __init__(self, prefix: str):
        self._prefix = prefix
        self._spelling: dict[str, str] = {}

    def iri(self, name: str) -> URIRef:
        return URIRef(f"{self._prefix}type/{segment(name)}")

    def ref(self, name: str) -> URIRef:
        self._spelling.setdefault(name.lower(), name)
        return self.iri(name)

    def class_of(self, ref: ir.TypeRef) -> URIRef:
        """The class a constant or object of type ``ref`` is an instance
        of: its type, or ``object`` when untyped or ``(either ...)``."""
        return self.ref(ref) if isinstance(ref, str) else self.iri(ir.OBJECT)

    def spellings(self) -> Mapping[str, str]:
        return dict(self._spelling)


@dataclass(frozen=True)
class Refs:
    """What the names in a tree refer to, by lower-cased name.  In a problem
    (``in_problem``), a name it does not declare is the domain's, reached by
    its IRI; the domain graph must then hold it, or extraction refuses."""

    prefix: str
    predicates: Mapping[str, URIRef]
    functions: Mapping[str, URIRef]
    constants: Mapping[str, URIRef]
    in_problem: bool = False

    def predicate(self, name: str, crumb: Crumb) -> URIRef:
        return self._find(self.predicates, "predicate", name, crumb)

    def function(self, name: str, crumb: Crumb) -> URIRef:
        return self._find(self.functions, "function", name, crumb)

    def constant(self, name: str, crumb: Crumb) -> URIRef:
        return self._find(self.constants, "constant", name, crumb)

    def _find(self, table, what: str, name: str, crumb: Crumb) -> URIRef:
        found = table.get(name.lower())
        if found is not None:
            return found
        if self.in_problem:
            return URIRef(f"{self.prefix}{what}/{segment(name)}")
        known = ", ".join(sorted(table)) or "none"
        fail(crumb, f"undeclared {what} '{name}' (declared: {known})")


class TreeWriter:
    """Writes trees and typed lists of one domain or problem into a sink."""

    def __init__(self, sink: Sink, refs: Refs, types: TypeClasses):
        self._sink = sink
        self._refs = refs
        self._types = types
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
            ir.IsViolated: self._is_violated, ir.Var: self._term, ir.Const: self._term,
            ir.FluentInit: self._fluent_init, ir.TimedInit: self._timed_init,
        }

    # -- entry points -------------------------------------------------------

    def write(self, node, iri: URIRef, slot: frozenset, scope: Scope, crumb: Crumb) -> None:
        """Write the tree rooted at ``node`` as individual ``iri``."""
        stack = [(node, iri, slot, scope, crumb)]
        while stack:
            node, iri, slot, scope, crumb = stack.pop()
            kind = kind_class(node)
            if type(node) not in slot or kind is None:
                where = " > ".join(trail(crumb))
                raise TypeError(f"{where}: expected {SLOT_NAMES[slot]} here, "
                                f"found {type(node).__name__} {_operator(node)}".rstrip())
            self._sink.node(iri, kind)
            self._methods[type(node)](node, iri, scope, crumb, stack)

    def bind(self, owner: URIRef, link: URIRef, variables, cls: URIRef,
             scope: Scope, word: str) -> dict:
        """Declare ``variables`` as individuals ``OWNER/WORD/x`` of ``cls``
        and return ``scope`` extended by them (the first of a repeated name
        is the one referred to)."""
        inner = dict(scope)
        seen: set[str] = set()
        names = LocalNames()
        for i, entry in enumerate(variables):
            iri = URIRef(f"{owner}/{word}/{names.allocate(variable_segment(entry.name))}")
            self._sink.node(iri, cls)
            self._sink.add(owner, link, iri)
            self._sink.add(iri, V.hasArgumentIndex, Literal(i))
            self._sink.add(iri, V.pddlName, Literal(entry.name))
            self.type_ref(iri, entry.type)
            key = entry.name.lower()
            if key not in seen:
                seen.add(key)
                inner[key] = iri
        return inner

    def type_ref(self, owner: URIRef, ref: ir.TypeRef, link: URIRef = V.declaredType) -> None:
        """``owner`` declared with type ``ref``: a link to its class, or an
        ``o2p:EitherType`` node with ordered members, or nothing."""
        if ref is None:
            return
        if isinstance(ref, str):
            self._sink.add(owner, link, self._types.ref(ref))
            return
        if not isinstance(ref, ir.Either):
            raise TypeError(f"expected a type name or Either, found {type(ref).__name__}")
        either = URIRef(f"{owner}/either")
        self._sink.node(either, V.EitherType)
        self._sink.add(owner, V.eitherType, either)
        for k, name in enumerate(ref.types):
            member = URIRef(f"{either}/{k}")
            self._sink.node(member, V.EitherMember)
            self._sink.add(either, V.hasMember, member)
            self._sink.add(member, V.hasArgumentIndex, Literal(k))
            self._sink.add(member, V.memberType, self._types.ref(name))

    # -- helpers ------------------------------------------------------------

    def _child(self, stack, parent, k, link, node, slot, scope, crumb, position=None):
        iri = URIRef(f"{parent}/{k}")
        self._sink.add(parent, link, iri)
        if position is not None:
            self._sink.add(iri, V.hasPosition, Literal(position))
        stack.append((node, iri, slot, scope, crumb))

    def _args(self, owner: URIRef, args, scope: Scope, crumb: Crumb) -> None:
        for i, term in enumerate(args):
            arg = URIRef(f"{owner}/arg/{i}")
            self._sink.node(arg, V.TermReference)
            self._sink.add(owner, V.hasArgument, arg)
            self._sink.add(arg, V.hasArgumentIndex, Literal(i))
            self._sink.add(arg, V.refersToTerm,
                           self._resolve(term, scope, push(crumb, f"argument[{i}]")))

    def _resolve(self, term, scope: Scope, crumb: Crumb) -> URIRef:
        if isinstance(term, ir.Var):
            found = scope.get(term.name.lower())
            if found is None:
                fail(crumb, f"variable {term.name} is not bound here")
            return found
        if isinstance(term, ir.Const):
            return self._refs.constant(term.name, crumb)
        raise TypeError(f"expected a Var or Const, found {type(term).__name__}")

    # -- one method per node kind ---------------------------------------------

    def _atom(self, node, iri, scope, crumb, stack):
        here = push(crumb, label("atom", node.predicate))
        self._sink.add(iri, V.refersToPredicate, self._refs.predicate(node.predicate, here))
        self._args(iri, node.args, scope, here)

    def _equals(self, node, iri, scope, crumb, stack):
        self._args(iri, (node.left, node.right), scope, push(crumb, "="))

    def _not(self, node, iri, scope, crumb, stack):
        self._child(stack, iri, 0, V.hasOperand, node.arg, FORMULA, scope, push(crumb, "not"))

    def _junction(self, node, iri, scope, crumb, stack):
        word = keyword(type(node))
        for k, arg in enumerate(node.args):
            self._child(stack, iri, k, V.hasOperand, arg, FORMULA, scope,
                        push(crumb, f"{word}[{k}]"), position=k)

    def _imply(self, node, iri, scope, crumb, stack):
        self._child(stack, iri, 0, V.hasAntecedent, node.left, FORMULA, scope, push(crumb, "imply[0]"))
        self._child(stack, iri, 1, V.hasConsequent, node.right, FORMULA, scope, push(crumb, "imply[1]"))

    def _quantifier(self, node, iri, scope, crumb, stack):
        inner = self.bind(iri, V.bindsVariable, node.variables, V.QuantifiedVariable, scope, "var")
        self._child(stack, iri, 0, V.hasBody, node.body, FORMULA, inner,
                    push(crumb, keyword(type(node))))

    def _comparison(self, node, iri, scope, crumb, stack):
        for k, side in enumerate((node.left, node.right)):
            self._child(stack, iri, k, V.hasOperand, side, EXPRESSION, scope,
                        push(crumb, f"{node.op}[{k}]"), position=k)

    def _preference(self, node, iri, scope, crumb, stack):
        if node.name is not None:
            self._sink.add(iri, V.preferenceName, Literal(node.name))
        self._child(stack, iri, 0, V.hasBody, node.body, FORMULA, scope,
                    push(crumb, label("preference", node.name)))

    def _timed(self, node, iri, scope, crumb, stack):
        self._child(stack, iri, 0, V.hasBody, node.body, FORMULA, scope,
                    push(crumb, keyword(ir.Timed, node.when)))

    def _modal(self, node, iri, scope, crumb, stack):
        for k, number in enumerate(node.numbers):
            self._child(stack, iri, k, V.hasNumericBound, number, NUMBER, scope,
                        push(crumb, f"{node.op}[{k}]"), position=k)
        base = len(node.numbers)
        for k, arg in enumerate(node.args):
            self._child(stack, iri, base + k, V.hasOperand, arg, FORMULA, scope,
                        push(crumb, f"{node.op}[{base + k}]"), position=k)

    def _and_effect(self, node, iri, scope, crumb, stack):
        for k, arg in enumerate(node.args):
            self._child(stack, iri, k, V.hasOperand, arg, EFFECT, scope,
                        push(crumb, f"and[{k}]"), position=k)

    def _literal_effect(self, node, iri, scope, crumb, stack):
        atom = node.atom
        if not isinstance(atom, ir.Atom):
            raise TypeError(f"expected an Atom in {type(node).__name__}, found {type(atom).__name__}")
        here = push(crumb, label(keyword(type(node)), atom.predicate))
        self._sink.add(iri, V.assignsFluent, self._refs.predicate(atom.predicate, here))
        self._sink.add(iri, V.assignsValue, Literal(isinstance(node, ir.AddEffect)))
        self._args(iri, atom.args, scope, here)

    def _numeric_effect(self, node, iri, scope, crumb, stack):
        self._child(stack, iri, 0, V.hasFluentTerm, node.fluent, FUNCTION_TERM, scope,
                    push(crumb, f"{node.op}[0]"))
        self._child(stack, iri, 1, V.hasValueExpression, node.value, EXPRESSION, scope,
                    push(crumb, f"{node.op}[1]"))

    def _when(self, node, iri, scope, crumb, stack):
        self._child(stack, iri, 0, V.hasCondition, node.condition, FORMULA, scope, push(crumb, "when[0]"))
        self._child(stack, iri, 1, V.hasBody, node.effect, EFFECT, scope, push(crumb, "when[1]"))

    def _forall_effect(self, node, iri, scope, crumb, stack):
        inner = self.bind(iri, V.bindsVariable, node.variables, V.QuantifiedVariable, scope, "var")
        self._child(stack, iri, 0, V.hasBody, node.effect, EFFECT, inner, push(crumb, "forall"))

    def _timed_effect(self, node, iri, scope, crumb, stack):
        self._child(stack, iri, 0, V.hasBody, node.effect, EFFECT, scope,
                    push(crumb, keyword(ir.TimedEffect, node.when)))

    def _number(self, node, iri, scope, crumb, stack):
        self._sink.add(iri, V.lexicalForm, Literal(node.text))

    def _func_term(self, node, iri, scope, crumb, stack):
        here = push(crumb, label("fluent", node.name))
        self._sink.add(iri, V.refersToFunction, self._refs.function(node.name, here))
        self._args(iri, node.args, scope, here)

    def _arith(self, node, iri, scope, crumb, stack):
        for k, arg in enumerate(node.args):
            self._child(stack, iri, k, V.hasOperand, arg, EXPRESSION, scope,
                        push(crumb, f"{node.op}[{k}]"), position=k)

    def _leaf(self, node, iri, scope, crumb, stack):
        """``?duration`` and ``(total-time)`` are their kind and nothing more."""

    def _is_violated(self, node, iri, scope, crumb, stack):
        self._sink.add(iri, V.preferenceName, Literal(node.preference))

    def _term(self, node, iri, scope, crumb, stack):
        self._sink.add(iri, V.refersToTerm, self._resolve(node, scope, crumb))

    def _fluent_init(self, node, iri, scope, crumb, stack):
        self._child(stack, iri, 0, V.hasFluentTerm, node.fluent, FUNCTION_TERM, scope, push(crumb, "=[0]"))
        self._child(stack, iri, 1, V.hasValueExpression, node.value, INIT_VALUE, scope, push(crumb, "=[1]"))

    def _timed_init(self, node, iri, scope, crumb, stack):
        self._child(stack, iri, 0, V.hasTime, node.time, NUMBER, scope, push(crumb, "at[0]"))
        self._child(stack, iri, 1, V.hasBody, node.fact, TIMED_FACT, scope, push(crumb, "at[1]"))


def _operator(node) -> str:
    op = getattr(node, "op", None) or getattr(node, "when", None)
    return repr(op) if isinstance(op, str) else ""
