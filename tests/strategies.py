"""Hypothesis strategies for well-formed IR over the whole of ``owl2pddl.ir``.

Every value drawn here is one the PDDL front end could produce from valid
PDDL: names are PDDL identifiers that are not keywords, unique
(case-insensitively) within their namespace, and every reference is declared,
in scope, of the right arity and of a fitting type.  Names of different
namespaces may coincide (a type and an object both called ``Block``), as they
may in PDDL.

A ``Scope`` travels down the strategies and says what may be referred to at
that point.  Each node kind has its own small strategy; formulas and effects
recurse on an explicit ``depth`` so no drawn formula is deeper than
``MAX_DEPTH``.

IR values that valid PDDL cannot produce, and so are never drawn:

* a typed list (parameters, constants, objects, :types, :functions) with an
  untyped entry *before* a typed one: ``?x ?y - t`` types both, so untyped
  entries (type ``None``) can only come last;
* a ``Var`` as a numeric expression: the front end reads ``?x`` in a
  numeric place as an error, and ``Comparison("=", Var, Var)`` would print
  like ``Equals(Var, Var)`` anyway; nor a variable called ``?duration``,
  which a numeric place of a durative action reads as ``DurationVar()``;
* ``Timed`` outside durative conditions/durations and ``Modal`` outside
  constraints: ``Timed("end", g)`` and ``Modal("at-end", (), (g,))`` both
  print ``(at end g)``, so only the context tells them apart;
* ``AndEffect(())`` other than as a whole effect (``()`` or ``(and)``):
  the effect BNF has no ``and`` inside an ``and`` (``And(())`` and
  ``Or(())`` are drawn anywhere: ``(and)`` and ``(or)`` are valid GDs);
  quantifiers with no variables (``(exists () ...)`` reads back, but says
  nothing); preferences inside the condition of a ``when``;
* preference names that differ only in case (a reference could not say
  which spelling it meant).
"""
from __future__ import annotations

from dataclasses import dataclass, fields, is_dataclass, replace
from functools import lru_cache
from typing import Iterator

from hypothesis import strategies as st

from owl2pddl import ir

MAX_DEPTH = 3  # of a formula or effect below its section; sections add <= 1

# Strategies are built per scope; building (and validating) them afresh for
# every draw costs more than drawing, so the builders below are memoized.
memo = lru_cache(maxsize=4096)


KEYWORDS = frozenset("""
    define domain problem and or not imply exists forall when either at over
    start end all preference is-violated total-time number object minimize
    maximize assign increase decrease scale-up scale-down always sometime
    within at-most-once sometime-after sometime-before always-within
    hold-during hold-after at-end
""".split())

# A small pool of words makes shrunk examples readable and makes names of
# different namespaces collide now and then, as in real domains.
_WORDS = ("block", "Block", "on", "clear", "truck", "loc", "fuel",
          "total-cost", "a", "b", "x1", "in-city", "p_2", "ROBOT")

_LETTERS = "abcdefghijklmnopqrstuvwxyz"
_LETTERS += _LETTERS.upper()

# [A-Za-z][A-Za-z0-9_-]{0,7}, drawn faster than st.from_regex would.
names = st.one_of(
    st.sampled_from(_WORDS),
    st.builds("{}{}".format, st.sampled_from(_LETTERS),
              st.text(_LETTERS + "0123456789_-", max_size=7)),
).filter(lambda s: s.lower() not in KEYWORDS)

variable_names = st.one_of(
    st.sampled_from(("?x", "?y", "?Z", "?b", "?from", "?to-1")),
    names.map(lambda s: "?" + s),
).filter(lambda s: s.lower() != "?duration")

# Integers and decimals, as written: "3", "0.5", "12.25", "4.0", now and
# then with leading zeros ("007"), which the front end reads (no exponents:
# it does not).  Times and the bounds of modal operators are never negative;
# values may be ("-3" is one token, unlike the negation "(- 3)").
numbers = st.one_of(
    st.integers(0, 120).map(str),
    st.builds("{}.{}".format, st.integers(0, 20),
              st.text("0123456789", min_size=1, max_size=2)),
    st.text("0123456789", min_size=2, max_size=3).map(lambda d: "0" + d),
).map(ir.NumberLit)
values = st.one_of(numbers, numbers, numbers.map(lambda n: ir.NumberLit("-" + n.text)))


@memo
def fresh(pool, *, taken=frozenset(), min_size=0, max_size=3):
    """Names from ``pool``, distinct case-insensitively and not in ``taken``
    (a frozenset of lower-cased names)."""
    return st.lists(pool.filter(lambda s: s.lower() not in taken),
                    min_size=min_size, max_size=max_size, unique_by=str.lower)


def untyped_last(entries):
    """Move untyped entries behind the typed ones: PDDL can say nothing else."""
    return tuple([e for e in entries if e.type is not None]
                 + [e for e in entries if e.type is None])


# ---------------------------------------------------------------------------
# The scope


@dataclass(frozen=True)
class Scope:
    """What may be referred to where a node is drawn."""

    typed: bool
    types: tuple[ir.TypeDecl, ...] = ()
    predicates: tuple[ir.PredicateDecl, ...] = ()
    derived: frozenset[str] = frozenset()  # read by formulas, never changed
    functions: tuple[ir.FunctionDecl, ...] = ()  # numeric
    object_functions: tuple[ir.FunctionDecl, ...] = ()
    terms: tuple[tuple[ir.Term, ir.TypeRef], ...] = ()
    bound: frozenset[str] = frozenset()  # lower-cased variables in scope
    preference_names: tuple[str, ...] = ()
    duration: bool = False  # ?duration may appear in numeric values

    def with_variables(self, variables) -> "Scope":
        return replace(
            self,
            terms=self.terms + tuple((ir.Var(v.name), v.type) for v in variables),
            bound=self.bound | {v.name.lower() for v in variables})

    def ancestors(self, name: str) -> set[str]:
        """``name`` and its supertypes.  A type whose parent is an ``Either``
        is given no supertypes: whatever a checker makes of that, a term of
        such a type still fits a parameter of exactly that type."""
        parents = {t.name: t.parent for t in self.types}
        found = {name}
        while isinstance(parents.get(name), str):
            name = parents[name]
            found.add(name)
        return found

    def fits(self, have: ir.TypeRef, want: ir.TypeRef) -> bool:
        if want is None or want == ir.OBJECT:
            return True
        accepted = set(want.types if isinstance(want, ir.Either) else (want,))
        have_all = have.types if isinstance(have, ir.Either) else (have or ir.OBJECT,)
        return ir.OBJECT in accepted or all(self.ancestors(t) & accepted for t in have_all)

    def candidates(self, want: ir.TypeRef) -> tuple[ir.Term, ...]:
        return tuple(term for term, have in self.terms if self.fits(have, want))

    def applicable(self, decls):
        """The declarations whose every parameter some term in scope fits."""
        return tuple(d for d in decls if all(self.candidates(p.type) for p in d.params))

    @property
    def fluents(self) -> tuple[ir.PredicateDecl, ...]:
        return tuple(p for p in self.predicates if p.name not in self.derived)


def scope_of(domain: ir.Domain) -> Scope:
    """The scope of a problem of ``domain``: its declarations and constants."""
    def numeric(f):
        return f.type in (None, "number")

    return Scope(
        typed=bool(domain.types) or any(
            c.type is not None for c in domain.constants)
        or any(p.type is not None for d in domain.predicates for p in d.params),
        types=domain.types,
        predicates=domain.predicates,
        derived=frozenset(d.predicate for d in domain.derived),
        functions=tuple(f for f in domain.functions if numeric(f)),
        object_functions=tuple(f for f in domain.functions if not numeric(f)),
        terms=tuple((ir.Const(c.name), c.type) for c in domain.constants),
        preference_names=tuple(sorted({p.name for p in walk(domain)
                                       if isinstance(p, ir.Preference) and p.name})),
    )


# ---------------------------------------------------------------------------
# Types and typed names


@memo
def type_refs(scope: Scope):
    """A type for a parameter, constant or object (never ``None``)."""
    declared = [t.name for t in scope.types]
    plain = st.sampled_from(declared + [ir.OBJECT])
    if not declared:
        return plain
    either = st.lists(st.sampled_from(declared + [ir.OBJECT]), min_size=1, max_size=3,
                      unique=True).map(lambda ts: ir.Either(tuple(ts)))
    return st.one_of(plain, either)


@st.composite
def typed_names(draw, scope: Scope, pool, *, taken=frozenset(), min_size=0, max_size=3):
    """A typed list: in a typed scope mostly typed, untyped entries last."""
    chosen = draw(fresh(pool, taken=taken, min_size=min_size, max_size=max_size))
    if not scope.typed:
        return tuple(ir.TypedName(n) for n in chosen)
    return untyped_last(ir.TypedName(n, draw(optional_type_refs(scope))) for n in chosen)


@memo
def optional_type_refs(scope: Scope):
    return st.one_of(type_refs(scope), type_refs(scope), st.none())


@st.composite
def type_declarations(draw):
    """A type hierarchy: acyclic, with forward references, ``either``
    parents now and then, and types without a parent last."""
    chosen = draw(fresh(names, taken=frozenset({ir.OBJECT}), max_size=4))
    decls = []
    for i, name in enumerate(chosen):
        earlier = chosen[:i]
        options = [st.none(), st.just(ir.OBJECT)]
        if earlier:
            options += [st.sampled_from(earlier)] * 2 + [
                st.lists(st.sampled_from(earlier), min_size=1, max_size=2,
                         unique=True).map(lambda ts: ir.Either(tuple(ts)))]
        decls.append(ir.TypeDecl(name, draw(st.one_of(options))))
    shuffled = [decls[i] for i in draw(st.permutations(range(len(decls))))]
    return tuple([d for d in shuffled if d.parent is not None]
                 + [d for d in shuffled if d.parent is None])


@st.composite
def predicate_declarations(draw, scope: Scope):
    """Predicates; ``at`` among them now and then, as in logistics domains:
    its arguments are names, never a formula, so ``(at ?x ?y)`` cannot be
    read as ``(at start GD)`` or a timed initial literal."""
    chosen = draw(fresh(st.one_of(names, st.just("at")), min_size=1, max_size=4))
    return tuple(ir.PredicateDecl(n, draw(typed_names(scope, variable_names)))
                 for n in chosen)


@st.composite
def function_declarations(draw, scope: Scope):
    """Numeric fluents (type ``None`` or ``number``) and, in typed domains,
    now and then an object fluent; entries without a type last."""
    chosen = draw(fresh(names, max_size=3))
    kinds = [st.none(), st.just("number")]
    if scope.typed:
        kinds.append(st.sampled_from([t.name for t in scope.types] + [ir.OBJECT]))
    return tuple(sorted(
        (ir.FunctionDecl(n, draw(typed_names(scope, variable_names, max_size=2)),
                         draw(st.one_of(kinds)))
         for n in chosen),
        key=lambda f: f.type is None))


# ---------------------------------------------------------------------------
# Terms and numeric expressions


@st.composite
def applications(draw, scope: Scope, decls, make):
    """``make(name, args)`` for one of ``decls`` with fitting arguments."""
    decl = draw(st.sampled_from(scope.applicable(decls)))
    args = tuple(draw(st.sampled_from(scope.candidates(p.type))) for p in decl.params)
    return make(decl.name, args)


@memo
def func_terms(scope: Scope):
    return applications(scope, scope.functions, ir.FuncTerm)


@memo
def numeric_expressions(scope: Scope, depth: int = 1):
    leaves = [values]
    if scope.applicable(scope.functions):
        leaves.append(func_terms(scope))
    if scope.duration:
        leaves.append(st.just(ir.DurationVar()))
    if depth <= 0:
        return st.one_of(leaves)
    return st.one_of(leaves + [arith(scope, depth)])


@st.composite
def arith(draw, scope: Scope, depth: int):
    """``-`` takes one operand (negation) or two, ``/`` two, ``+``/``*`` 2-3."""
    op = draw(st.sampled_from(ir.ARITH_OPS))
    arity = {"-": st.sampled_from((2, 1)), "/": st.just(2)}.get(op, st.integers(2, 3))
    sub = numeric_expressions(scope, depth - 1)
    return ir.Arith(op, tuple(draw(sub) for _ in range(draw(arity))))


# ---------------------------------------------------------------------------
# Goal descriptions


@memo
def atoms(scope: Scope, decls=None):
    return applications(scope, scope.predicates if decls is None else decls, ir.Atom)


@st.composite
def equalities(draw, scope: Scope):
    terms = [t for t, _ in scope.terms]
    return ir.Equals(draw(st.sampled_from(terms)), draw(st.sampled_from(terms)))


@st.composite
def comparisons(draw, scope: Scope, ops=ir.COMPARISON_OPS):
    op = draw(st.sampled_from(ops))
    return ir.Comparison(op, draw(numeric_expressions(scope)),
                         draw(numeric_expressions(scope)))


@memo
def literals(scope: Scope):
    """The leaves of a goal description; a comparison of numbers is always
    possible, so there always is one."""
    leaves = []
    if scope.applicable(scope.predicates):
        leaves += [atoms(scope)] * 3
    if scope.terms:
        leaves.append(equalities(scope))
    return st.one_of(leaves + [comparisons(scope)])


@st.composite
def quantified(draw, scope: Scope, make, body):
    """``make(variables, body(inner_scope))`` with fresh bound variables."""
    variables = draw(typed_names(scope, variable_names, taken=scope.bound,
                                 min_size=1, max_size=2))
    return make(variables, draw(body(scope.with_variables(variables))))


def connectives(scope: Scope, depth: int, sub, recurse):
    """``and``/``or``/``not``/``imply``/quantifiers over ``sub``; ``recurse``
    builds the same kind of formula for a quantifier's body."""
    parts = st.lists(sub, min_size=1, max_size=3).map(tuple)
    return [
        sub.map(ir.Not),
        st.sampled_from((ir.And(()), ir.Or(()))),  # (and) is true, (or) false
        parts.map(ir.And),
        parts.map(ir.Or),
        st.builds(ir.Imply, sub, sub),
        quantified(scope, ir.Exists, lambda s: recurse(s, depth - 1)),
        quantified(scope, ir.Forall, lambda s: recurse(s, depth - 1)),
    ]


@memo
def goal_descriptions(scope: Scope, depth: int = MAX_DEPTH):
    if depth <= 0:
        return literals(scope)
    sub = goal_descriptions(scope, depth - 1)
    return st.one_of([literals(scope)] + connectives(scope, depth, sub, goal_descriptions))


def preferences(scope: Scope, body):
    name = st.sampled_from(scope.preference_names) if scope.preference_names else st.none()
    return st.builds(ir.Preference, st.one_of(st.none(), name, name), body)


def with_preferences(scope: Scope, depth: int, leaf, *, preferred=True):
    """PDDL3's ``pre-GD`` shape over ``leaf(scope, depth)``: ``and`` and
    ``forall`` of leaves, some wrapped in a preference if ``preferred``."""
    def build(scope, depth):
        here = leaf(scope, depth)
        options = [here, preferences(scope, here)] if preferred else [here]
        if depth > 0:
            options += [
                st.lists(build(scope, depth - 1), min_size=1, max_size=3)
                .map(lambda a: ir.And(tuple(a))),
                quantified(scope, ir.Forall, lambda s: build(s, depth - 1)),
            ]
        return st.one_of(options)
    return build(scope, depth)


@memo
def preconditions(scope: Scope):
    return with_preferences(scope, 1, lambda s, d: goal_descriptions(s, MAX_DEPTH - 1))


@memo
def timed_conditions(scope: Scope, preferred: bool = True):
    """A durative ``:condition``: ``at start``/``at end``/``over all``; no
    preferences in the condition of a ``when``."""
    def timed(s, d):
        return st.builds(ir.Timed, st.sampled_from(ir.TIME_SPECS),
                         goal_descriptions(s, MAX_DEPTH - 1))
    return with_preferences(scope, 1, timed, preferred=preferred)


@st.composite
def modals(draw, scope: Scope):
    op = draw(st.sampled_from(sorted(ir.MODAL_OPS)))
    n_numbers, n_formulas = ir.MODAL_OPS[op]
    gd = goal_descriptions(scope, MAX_DEPTH - 1)
    return ir.Modal(op, tuple(draw(numbers) for _ in range(n_numbers)),
                    tuple(draw(gd) for _ in range(n_formulas)))


@memo
def constraints(scope: Scope):
    return with_preferences(scope, 1, lambda s, d: modals(s))


@memo
def durations(scope: Scope):
    """``(= ?duration e)``, ``(at start (<= ?duration e))``, ``(and ...)``."""
    simple = st.builds(ir.Comparison, st.sampled_from(("=", "<=", ">=")),
                       st.just(ir.DurationVar()), numeric_expressions(scope))
    timed = st.builds(ir.Timed, st.sampled_from(("start", "end")), simple)
    one = st.one_of(simple, timed)
    return st.one_of(one, st.lists(one, min_size=1, max_size=2).map(
        lambda a: ir.And(tuple(a))))


def sections(body):
    """An optional section: missing, explicitly empty ``()``, or ``body``."""
    return st.one_of(st.none(), st.just(ir.And(())), body, body)


# ---------------------------------------------------------------------------
# Effects


@st.composite
def numeric_effects(draw, scope: Scope):
    return ir.NumericEffect(draw(st.sampled_from(ir.NUMERIC_EFFECT_OPS)),
                            draw(func_terms(scope)), draw(numeric_expressions(scope)))


@memo
def primitive_effects(scope: Scope):
    """Add, delete and numeric effects; ``None`` when nothing can change."""
    options = []
    if scope.applicable(scope.fluents):
        fluent_atoms = atoms(scope, scope.fluents)
        options += [fluent_atoms.map(ir.AddEffect), fluent_atoms.map(ir.DelEffect)]
    if scope.applicable(scope.functions):
        options.append(numeric_effects(scope))
    return st.one_of(options) if options else None


def conjunctions(sub, max_size=3):
    return st.lists(sub, min_size=1, max_size=max_size).map(
        lambda a: ir.AndEffect(tuple(a)))


@memo
def effects(scope: Scope, depth: int = 2):
    """``(and c-effect*)`` or a ``c-effect``: primitive, ``when`` over a
    conjunction of primitives, or ``forall`` over an effect."""
    prim = primitive_effects(scope)
    if prim is None:
        return None
    cond = st.one_of(prim, conjunctions(prim))
    options = [prim, st.builds(ir.When, goal_descriptions(scope, 2), cond)]
    if depth > 0:
        options.append(quantified(scope, ir.ForallEffect,
                                  lambda s: effects(s, depth - 1)))
    c_effect = st.one_of(options)
    return st.one_of(c_effect, conjunctions(c_effect))


@memo
def timed_effects(scope: Scope, depth: int = 1):
    """A durative ``:effect``: ``at start``/``at end`` effects, ``when`` with
    a timed condition, ``forall`` and ``and`` of those."""
    prim = primitive_effects(replace(scope, duration=True))
    if prim is None:
        return None
    timed = st.builds(ir.TimedEffect, st.sampled_from(("start", "end")),
                      st.one_of(prim, conjunctions(prim)))
    options = [timed, st.builds(ir.When, timed_conditions(scope, False), timed)]
    if depth > 0:
        options.append(quantified(scope, ir.ForallEffect,
                                  lambda s: timed_effects(s, depth - 1)))
    da_effect = st.one_of(options)
    return st.one_of(da_effect, conjunctions(da_effect))


def effect_sections(body):
    empty = st.just(ir.AndEffect(()))
    return st.one_of(st.none(), empty) if body is None else \
        st.one_of(st.none(), empty, body, body)


# ---------------------------------------------------------------------------
# Structures and the domain


@st.composite
def actions(draw, scope: Scope, name: str):
    params = draw(typed_names(scope, variable_names))
    inner = scope.with_variables(params)
    return ir.Action(name, params, draw(sections(preconditions(inner))),
                     draw(effect_sections(effects(inner))))


@st.composite
def durative_actions(draw, scope: Scope, name: str):
    params = draw(typed_names(scope, variable_names))
    inner = scope.with_variables(params)
    return ir.DurativeAction(
        name, params, draw(sections(durations(inner))),
        draw(sections(timed_conditions(inner))),
        draw(effect_sections(timed_effects(inner))))


@st.composite
def derived_predicates(draw, scope: Scope, decl: ir.PredicateDecl):
    """A rule for a declared predicate: its own variables, the declared types."""
    chosen = draw(fresh(variable_names, min_size=len(decl.params),
                        max_size=len(decl.params)))
    params = tuple(ir.TypedName(n, p.type) for n, p in zip(chosen, decl.params))
    body = goal_descriptions(scope.with_variables(params), MAX_DEPTH)
    return ir.DerivedPredicate(decl.name, params, draw(body))


@st.composite
def domains(draw):
    typed = draw(st.booleans())
    scope = Scope(typed=typed, types=draw(type_declarations()) if typed else ())
    constants = draw(typed_names(scope, names))
    predicates = draw(predicate_declarations(scope))
    functions = draw(function_declarations(scope))
    # A derived predicate may have several rules (their disjunction holds).
    derived = draw(st.lists(st.sampled_from(predicates), max_size=3))
    scope = replace(
        scope_of(ir.Domain("d", types=scope.types, constants=constants,
                           predicates=predicates, functions=functions)),
        typed=typed,
        derived=frozenset(d.name for d in derived),
        preference_names=tuple(draw(fresh(names, min_size=1, max_size=2))))

    structures = [draw(derived_predicates(scope, d)) for d in derived]
    for name in draw(fresh(names, max_size=3)):
        kind = draw(st.sampled_from((actions, durative_actions)))
        structures.append(draw(kind(scope, name)))
    order = draw(st.permutations(range(len(structures))))

    domain = ir.Domain(
        name=draw(names), types=scope.types, constants=constants,
        predicates=predicates, functions=functions,
        constraints=draw(st.one_of(st.none(), constraints(scope))),
        structures=tuple(structures[i] for i in order))
    return replace(domain, requirements=draw(requirement_lists(domain)))


# ---------------------------------------------------------------------------
# Problems


@st.composite
def init_elements(draw, scope: Scope):
    """One of: a ground atom, its negation, a fluent's value, a timed one."""
    options = []
    if scope.applicable(scope.fluents):
        fact = atoms(scope, scope.fluents)
        options += [fact, fact, fact.map(ir.Not)]
    if scope.applicable(scope.functions):
        options.append(st.builds(ir.FluentInit, func_terms(scope), values))
    for f in scope.applicable(scope.object_functions):
        if scope.candidates(f.type):
            options.append(st.builds(
                ir.FluentInit, applications(scope, (f,), ir.FuncTerm),
                st.sampled_from(scope.candidates(f.type))))
    if not options:
        return None
    untimed = st.one_of(options)
    return draw(st.one_of(untimed, untimed, st.builds(ir.TimedInit, numbers, untimed)))


def init_key(element):
    """Elements with one key would say the same or contradictory things."""
    if isinstance(element, ir.TimedInit):
        return element
    if isinstance(element, ir.Not):
        return element.arg
    if isinstance(element, ir.FluentInit):
        return element.fluent
    return element


@memo
def metric_expressions(scope: Scope, violable, depth: int = 1):
    leaves = [st.just(ir.TotalTime()), values]
    if violable:
        leaves.insert(0, st.sampled_from(violable).map(ir.IsViolated))
    if scope.applicable(scope.functions):
        leaves.append(func_terms(scope))
    if depth <= 0:
        return st.one_of(leaves)
    sub = metric_expressions(scope, violable, depth - 1)
    return st.one_of(leaves + [
        st.builds(ir.Arith, st.sampled_from(("+", "*")),
                  st.lists(sub, min_size=2, max_size=3).map(tuple)),
        st.builds(ir.Arith, st.just("-"), st.lists(sub, min_size=1, max_size=2).map(tuple)),
    ])


@memo
def metrics(scope: Scope, violable: tuple[str, ...]):
    """A metric: often ``(total-time)`` and, with named preferences about,
    PDDL3's usual weighted sum of ``(is-violated NAME)``."""
    expr = st.one_of(st.just(ir.TotalTime()), metric_expressions(scope, violable))
    if violable:
        violated = st.sampled_from(violable).map(ir.IsViolated)
        weighted = st.builds(lambda w, v: ir.Arith("*", (w, v)), numbers, violated)
        total = st.lists(st.one_of(weighted, violated), min_size=2, max_size=3)
        expr = st.one_of(violated, total.map(lambda a: ir.Arith("+", tuple(a))), expr)
    return st.builds(ir.Metric, st.sampled_from(("minimize", "maximize")), expr)


@st.composite
def problems(draw, domain: ir.Domain):
    scope = scope_of(domain)
    taken = frozenset(c.name.lower() for c in domain.constants)
    objects = draw(typed_names(scope, names, taken=taken, max_size=4))
    known = frozenset(p.lower() for p in scope.preference_names)
    scope = replace(
        scope,
        terms=scope.terms + tuple((ir.Const(o.name), o.type) for o in objects),
        preference_names=scope.preference_names
        + tuple(draw(fresh(names, taken=known, min_size=1, max_size=1))))

    init = []
    for element in draw(st.lists(init_elements(scope), max_size=5)):
        if element is not None and init_key(element) not in map(init_key, init):
            init.append(element)
    goal = draw(with_preferences(scope, 1, lambda s, d: goal_descriptions(s, MAX_DEPTH - 1)))
    problem = ir.Problem(
        # (:domain NAME) is a reference: the IR spells it as the domain does.
        name=draw(names), objects=objects,
        domain_name=domain.name,
        init=tuple(init), goal=goal,
        constraints=draw(st.one_of(st.none(), constraints(scope))))
    violable = tuple(sorted({n.name for n in walk(problem, domain)
                             if isinstance(n, ir.Preference) and n.name}))
    metric = metrics(scope, violable)
    problem = replace(problem, metric=draw(st.one_of(st.none(), metric, metric)))
    needed = set(required(problem)) - set(domain.requirements)
    return replace(problem, requirements=draw(ordered(sorted(needed))))


@st.composite
def domain_and_problems(draw):
    domain = draw(domains())
    found: list[ir.Problem] = []
    for _ in range(draw(st.integers(0, 2))):
        problem = draw(problems(domain))
        # Problem names are unique: a knowledge base finds a problem by name.
        if problem.name.lower() not in {p.name.lower() for p in found}:
            found.append(problem)
    return domain, tuple(found)


# ---------------------------------------------------------------------------
# Requirements, derived from the features a value uses


def walk(*roots) -> Iterator[object]:
    """Every IR node under ``roots`` (iteratively: deep values are fine)."""
    stack = list(roots)
    while stack:
        node = stack.pop()
        if isinstance(node, tuple):
            stack.extend(node)
        elif is_dataclass(node):
            yield node
            stack.extend(getattr(node, f.name) for f in fields(node))


def required(root) -> tuple[str, ...]:
    """The requirement flags that the features of ``root`` call for."""
    nodes = list(walk(root))
    kinds = {type(n) for n in nodes}
    flags = set()
    typed = any(isinstance(n, ir.TypedName) and n.type is not None for n in nodes)
    if typed or isinstance(root, ir.Domain) and root.types:
        flags.add(":typing")
    for kind, flag in (
            (ir.Equals, ":equality"), (ir.Or, ":disjunctive-preconditions"),
            (ir.Imply, ":disjunctive-preconditions"),
            (ir.Exists, ":existential-preconditions"),
            (ir.Forall, ":universal-preconditions"),
            (ir.When, ":conditional-effects"), (ir.ForallEffect, ":conditional-effects"),
            (ir.Comparison, ":numeric-fluents"), (ir.NumericEffect, ":numeric-fluents"),
            (ir.DurativeAction, ":durative-actions"),
            (ir.DerivedPredicate, ":derived-predicates"),
            (ir.TimedInit, ":timed-initial-literals"),
            (ir.Preference, ":preferences"), (ir.Modal, ":constraints")):
        if kind in kinds:
            flags.add(flag)
    if any(isinstance(n, ir.Not) for n in nodes):
        flags.add(":negative-preconditions")
    for f in getattr(root, "functions", ()):
        flags.add(":numeric-fluents" if f.type in (None, "number") else ":object-fluents")
    if any(isinstance(n, ir.Comparison) and isinstance(n.left, ir.DurationVar)
           and n.op != "=" for n in nodes):
        flags.add(":duration-inequalities")
    return tuple(sorted(flags))


@st.composite
def ordered(draw, flags):
    """``flags`` in some declared order (``:strips`` when there are none),
    now and then spelled in capitals (the writer keeps the spelling)."""
    if not flags:
        flags = draw(st.sampled_from(([], [":strips"])))
    return tuple(draw(st.sampled_from((f, f, f.upper()))) for f in draw(st.permutations(flags)))


def requirement_lists(domain: ir.Domain):
    return ordered(list(required(domain)))
