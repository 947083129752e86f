"""Relaxed reachability: the goal facts no sequence of actions can make true.

    domain + problem --explore (delete relaxation, to a fixpoint)--> reached facts
                     --goal literals not reached--> Reasons (stage "plan", "unreachable-goal")

The relaxation ignores what actions undo, numeric conditions and negative
conditions on changing facts, so it over-approximates what can happen: a
fact it does not reach is certainly unreachable, and the problem certainly
unsolvable.  (The converse fails: goals that are reachable one by one may
still conflict, such as one object asked to be in two places.)  For each
unreachable fact the reason names the facts it would need, one level down:
the preconditions of the actions that would add it that are not reached.

Ground actions are found by joining each action's positive preconditions
with the facts reached so far (as Fast Downward's translator explores),
not by enumerating every combination of objects.  The exploration runs on
the IR.  tarski, the obvious library for it, cannot here: its
reachability needs clingo (not installed) and its reader fails on one of
the bundled domains (pouring: numeric fluents with ``:equality``); the
tests use tarski's reader as an independent check where it works.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Iterable, Iterator, Optional

from . import ir
from .perceive.types import TypeTree
from .reasons import Reason
from .recursion import deep_recursion

Fact = tuple[str, tuple[str, ...]]  # (predicate, object names), spelled as declared

#: Candidate bindings examined before the exploration gives up (it then
#: claims nothing is unreachable).  Robot problems need a few thousand.
BUDGET = 2_000_000

_RECURSION_LIMIT = 20_000  # formulas of a parsed domain may nest deeply


@dataclass(frozen=True)
class Exploration:
    reached: frozenset[Fact]  # every fact some relaxed plan makes true
    deletable: frozenset[Fact]  # every fact some reached action deletes
    complete: bool  # False when the budget ran out first


def explore(domain: ir.Domain, problem: ir.Problem, *, budget: int = BUDGET) -> Exploration:
    with deep_recursion(_RECURSION_LIMIT):
        return _Explorer(domain, problem, budget).run()


def unreachable_goals(domain: ir.Domain, problem: ir.Problem) -> tuple[Reason, ...]:
    """One reason per goal literal the relaxation cannot reach, in goal
    order; empty when every one is reachable (or the problem is too large
    to tell)."""
    with deep_recursion(_RECURSION_LIMIT):
        explorer = _Explorer(domain, problem, BUDGET)
        result = explorer.run()
        if not result.complete:
            return ()
        reasons = []
        for positive, fact in explorer.goal_literals(problem.goal):
            if positive and fact not in result.reached:
                reasons.append(explorer.explain(fact))
            elif not positive and fact in explorer.init and fact not in result.deletable:
                reasons.append(_undeletable(fact))
        return tuple(reasons)


def render(fact: Fact) -> str:
    return "(" + " ".join((fact[0], *fact[1])) + ")"


@dataclass(frozen=True)
class _Schema:
    """An action, a durative action (conditions and effects of all its
    time points together) or an axiom, as a rule of the exploration."""

    name: str
    params: tuple[ir.TypedName, ...]
    condition: Optional[ir.Formula]
    effect: Optional[ir.Effect]


def _schemas(domain: ir.Domain) -> tuple[_Schema, ...]:
    out = []
    for s in domain.structures:
        if isinstance(s, ir.Action):
            out.append(_Schema(s.name, s.parameters, s.precondition, s.effect))
        elif isinstance(s, ir.DurativeAction):
            out.append(_Schema(s.name, s.parameters, s.condition, s.effect))
        elif isinstance(s, ir.DerivedPredicate):
            head = ir.Atom(s.predicate, tuple(ir.Var(p.name) for p in s.params))
            out.append(_Schema(f"derived {s.predicate}", s.params, s.body, ir.AddEffect(head)))
        else:
            raise TypeError(f"unknown structure {type(s).__name__}")
    return tuple(out)


def _added_predicates(schemas: Iterable[_Schema]) -> frozenset[str]:
    found = set()
    for schema in schemas:
        for eff, _ in _effect_leaves(schema.effect):
            if isinstance(eff, (ir.AddEffect, ir.DelEffect)):
                found.add(eff.atom.predicate)
    return frozenset(found)


def _effect_leaves(effect: Optional[ir.Effect]) -> Iterator[tuple[ir.Effect, tuple]]:
    """Each simple effect with the ``When`` conditions and ``forall``
    variables above it (iteratively)."""
    stack = [(effect, ())] if effect is not None else []
    while stack:
        eff, above = stack.pop()
        if isinstance(eff, ir.AndEffect):
            stack.extend((e, above) for e in reversed(eff.args))
        elif isinstance(eff, ir.When):
            stack.append((eff.effect, above + (eff.condition,)))
        elif isinstance(eff, ir.ForallEffect):
            stack.append((eff.effect, above + (eff.variables,)))
        elif isinstance(eff, ir.TimedEffect):
            stack.append((eff.effect, above))
        else:
            yield eff, above


def _conjuncts(formula: Optional[ir.Formula]) -> Iterator[ir.Atom]:
    """The atoms a condition needs whatever else holds: those reached
    through ``and`` (and time specifiers) alone."""
    stack = [formula] if formula is not None else []
    while stack:
        f = stack.pop()
        if isinstance(f, ir.And):
            stack.extend(reversed(f.args))
        elif isinstance(f, ir.Timed):
            stack.append(f.body)
        elif isinstance(f, ir.Atom):
            yield f


@dataclass
class _Explorer:
    domain: ir.Domain
    problem: ir.Problem
    budget: int
    reached: set = field(default_factory=set)
    deletable: set = field(default_factory=set)
    index: dict = field(default_factory=dict)  # predicate -> set of argument tuples

    def __post_init__(self) -> None:
        self.schemas = _schemas(self.domain)
        self.static = {p.name for p in self.domain.predicates} - _added_predicates(self.schemas)
        self.tree = TypeTree.of(self.domain)
        self.objects = [*self.domain.constants, *self.problem.objects]
        self._domains: dict = {}
        self.init = frozenset(_init_facts(self.problem))
        for fact in self.init:
            self._add(fact)

    # -- the fixpoint ----------------------------------------------------------

    def run(self) -> Exploration:
        done: set = set()  # (schema, binding) whose effects have all fired
        changed = True
        while changed:
            changed = False
            for i, schema in enumerate(self.schemas):
                for env in self._bindings(schema.params, schema.condition):
                    key = (i, tuple(env[p.name] for p in schema.params))
                    if key in done or not self._holds(schema.condition, env):
                        continue
                    final = True
                    for kind, fact in self._effects(schema.effect, env):
                        if kind == "pending":
                            final = False
                        elif kind == "del":
                            self.deletable.add(fact)
                        elif fact not in self.reached:
                            self._add(fact)
                            changed = True
                    if final:
                        done.add(key)
                if self.budget < 0:
                    return Exploration(frozenset(self.reached), frozenset(self.deletable), False)
        return Exploration(frozenset(self.reached), frozenset(self.deletable), True)

    def _add(self, fact: Fact) -> None:
        self.reached.add(fact)
        self.index.setdefault(fact[0], set()).add(fact[1])

    # -- bindings --------------------------------------------------------------

    def domain_of(self, tref: ir.TypeRef) -> tuple[str, ...]:
        """The objects (and constants) that may fill a slot of type ``tref``."""
        key = tref
        if key not in self._domains:
            self._domains[key] = tuple(o.name for o in self.objects if self._fits(o.type, tref))
        return self._domains[key]

    def _fits(self, have: ir.TypeRef, want: ir.TypeRef) -> bool:
        if want is None:
            return True
        members = have.types if isinstance(have, ir.Either) else (have or ir.OBJECT,)
        return any(self.tree.is_a(t, want) for t in members)

    def _bindings(self, params: tuple[ir.TypedName, ...],
                  condition: Optional[ir.Formula]) -> Iterator[dict]:
        """Bindings of ``params`` that make every conjunct atom reached:
        joined over the reached facts (fewest candidates first), the
        parameters no conjunct binds enumerated over their types."""
        names = {p.name for p in params}
        atoms = [a for a in _conjuncts(condition)
                 if all(isinstance(t, ir.Const) or t.name in names for t in a.args)]
        atoms.sort(key=lambda a: len(self.index.get(a.predicate, ())))
        allowed = {p.name: frozenset(self.domain_of(p.type)) for p in params}
        partial: list[dict] = [{}]
        for atom in atoms:
            facts = list(self.index.get(atom.predicate, ()))
            self.budget -= len(facts) * len(partial)
            if self.budget < 0:
                return
            partial = [e for env in partial for args in facts
                       if (e := _match(atom.args, args, env, allowed)) is not None]
        for env in partial:
            free = [p for p in params if p.name not in env]
            for combo in itertools.product(*(self.domain_of(p.type) for p in free)):
                self.budget -= 1
                if self.budget < 0:
                    return
                yield {**env, **{p.name: o for p, o in zip(free, combo)}}

    def _all(self, variables: tuple[ir.TypedName, ...], env: dict) -> Iterator[dict]:
        for combo in itertools.product(*(self.domain_of(v.type) for v in variables)):
            self.budget -= 1
            yield {**env, **{v.name: o for v, o in zip(variables, combo)}}

    # -- relaxed truth -----------------------------------------------------------

    def _ground(self, atom: ir.Atom, env: dict) -> Fact:
        return atom.predicate, tuple(env[t.name] if isinstance(t, ir.Var) else t.name
                                     for t in atom.args)

    def _term(self, t: ir.Term, env: dict) -> str:
        return env[t.name] if isinstance(t, ir.Var) else t.name

    def _holds(self, f: Optional[ir.Formula], env: dict) -> bool:
        """Whether ``f`` can hold in the relaxation: exact for reached atoms,
        equality and negated static facts; true for negated changing
        facts, numeric comparisons and preferences (so never too strict)."""
        if f is None:
            return True
        if isinstance(f, ir.Atom):
            return self._ground(f, env) in self.reached
        if isinstance(f, ir.Equals):
            return self._term(f.left, env) == self._term(f.right, env)
        if isinstance(f, ir.Not):
            inner = f.arg
            if isinstance(inner, ir.Equals):
                return not self._holds(inner, env)
            if isinstance(inner, ir.Atom) and inner.predicate in self.static:
                return self._ground(inner, env) not in self.init
            return True
        if isinstance(f, ir.And):
            return all(self._holds(a, env) for a in f.args)
        if isinstance(f, ir.Or):
            return any(self._holds(a, env) for a in f.args)
        if isinstance(f, ir.Imply):
            return self._holds(ir.Not(f.left), env) or self._holds(f.right, env)
        if isinstance(f, ir.Exists):
            return any(self._holds(f.body, e) for e in self._all(f.variables, env))
        if isinstance(f, ir.Forall):
            return all(self._holds(f.body, e) for e in self._all(f.variables, env))
        if isinstance(f, ir.Timed):
            return self._holds(f.body, env)
        if isinstance(f, (ir.Comparison, ir.Preference, ir.Modal)):
            return True
        raise TypeError(f"unknown formula {type(f).__name__}")

    def _effects(self, eff: Optional[ir.Effect], env: dict) -> Iterator[tuple[str, Fact]]:
        """("add" | "del", fact) of each effect that fires; ("pending", ...)
        for a conditional effect whose condition does not hold yet."""
        if eff is None or isinstance(eff, ir.NumericEffect):
            return
        if isinstance(eff, ir.AndEffect):
            for e in eff.args:
                yield from self._effects(e, env)
        elif isinstance(eff, ir.AddEffect):
            yield "add", self._ground(eff.atom, env)
        elif isinstance(eff, ir.DelEffect):
            yield "del", self._ground(eff.atom, env)
        elif isinstance(eff, ir.When):
            if self._holds(eff.condition, env):
                yield from self._effects(eff.effect, env)
            else:
                yield "pending", ("", ())
        elif isinstance(eff, ir.ForallEffect):
            for e in self._all(eff.variables, env):
                yield from self._effects(eff.effect, e)
        elif isinstance(eff, ir.TimedEffect):
            yield from self._effects(eff.effect, env)
        else:
            raise TypeError(f"unknown effect {type(eff).__name__}")

    # -- goals and their explanation ----------------------------------------------

    def goal_literals(self, goal: Optional[ir.Formula]) -> list[tuple[bool, Fact]]:
        """The ground literals a goal needs whatever else holds (through
        ``and``, ``forall`` and time specifiers); disjunctions, existentials
        and numeric conditions name no single fact and are left out."""
        out: list[tuple[bool, Fact]] = []
        stack = [(goal, {})] if goal is not None else []
        while stack:
            f, env = stack.pop()
            if isinstance(f, ir.And):
                stack.extend((a, env) for a in reversed(f.args))
            elif isinstance(f, ir.Forall):
                stack.extend((f.body, e) for e in reversed(list(self._all(f.variables, env))))
            elif isinstance(f, ir.Timed):
                stack.append((f.body, env))
            elif isinstance(f, ir.Atom):
                out.append((True, self._ground(f, env)))
            elif isinstance(f, ir.Not) and isinstance(f.arg, ir.Atom):
                out.append((False, self._ground(f.arg, env)))
        return out

    def explain(self, fact: Fact) -> Reason:
        actions, needs = [], []
        for schema in self.schemas:
            for effect, above in _effect_leaves(schema.effect):
                if not (isinstance(effect, ir.AddEffect) and effect.atom.predicate == fact[0]):
                    continue
                # forall variables above the effect are bound by it as parameters are
                variables = schema.params + tuple(v for c in above if isinstance(c, tuple) for v in c)
                env = self._unify(variables, effect.atom.args, fact[1])
                if env is None:
                    continue
                if schema.name not in actions:
                    actions.append(schema.name)
                conditions = [schema.condition, *(c for c in above if not isinstance(c, tuple))]
                for need in self._unmet(variables, conditions, env):
                    if need not in needs:
                        needs.append(need)
        return _unreachable(fact, actions, needs)

    def _unify(self, params, args: tuple[ir.Term, ...], values: tuple[str, ...]) -> Optional[dict]:
        types = {p.name: p.type for p in params}
        env: dict = {}
        for t, value in zip(args, values):
            if isinstance(t, ir.Const):
                if t.name != value:
                    return None
            elif t.name in types:
                if env.setdefault(t.name, value) != value or value not in self.domain_of(types[t.name]):
                    return None
        return env

    def _unmet(self, params, conditions, env: dict) -> Iterator[str]:
        """The conjunct atoms, as far as ``env`` grounds them, that no
        reached fact matches; and "an object of type T" for a parameter no
        object can fill."""
        for p in params:
            if p.name not in env and not self.domain_of(p.type):
                yield f"an object of type {p.type}"
        for condition in conditions:
            for atom in _conjuncts(condition):
                pattern = tuple(env.get(t.name, t.name) if isinstance(t, ir.Var) else t.name
                                for t in atom.args)
                if not any(_fits_pattern(pattern, args) for args in self.index.get(atom.predicate, ())):
                    yield render((atom.predicate, pattern))


def _match(terms: tuple[ir.Term, ...], args: tuple[str, ...], env: dict,
           allowed: dict) -> Optional[dict]:
    """``env`` extended so that ``terms`` match the fact's ``args``, each
    new value of its parameter's type; ``None`` if they cannot."""
    out = None
    for t, value in zip(terms, args):
        if isinstance(t, ir.Const):
            if t.name != value:
                return None
            continue
        bound = (out or env).get(t.name)
        if bound is None:
            if value not in allowed[t.name]:
                return None
            out = dict(out or env)
            out[t.name] = value
        elif bound != value:
            return None
    return out if out is not None else env


def _fits_pattern(pattern: tuple[str, ...], args: tuple[str, ...]) -> bool:
    return all(p.startswith("?") or p == a for p, a in zip(pattern, args))


def _init_facts(problem: ir.Problem) -> Iterator[Fact]:
    """Positive initial atoms, timed ones included (they will happen)."""
    for element in problem.init:
        if isinstance(element, ir.TimedInit):
            element = element.fact
        if isinstance(element, ir.Atom):
            yield element.predicate, tuple(t.name for t in element.args)


def _unreachable(fact: Fact, actions: list[str], needs: list[str]) -> Reason:
    text = render(fact)
    if not actions:
        message = (f"The goal {text} can never hold: it is not true initially and no action "
                   f"makes '{fact[0]}' true for these objects; ask only for facts that hold in "
                   "the scene or that the domain's actions can bring about.")
    elif needs:
        message = (f"The goal {text} cannot be reached: the actions that would make it true "
                   f"({', '.join(actions)}) need {', '.join(needs)}, which cannot be reached "
                   "either; check that :init states these facts or that the goal is right.")
    else:
        message = (f"The goal {text} cannot be reached from the initial state by any actions "
                   f"({', '.join(actions)} could make it true, but not from this :init); check "
                   "that :init describes the scene.")
    return Reason("plan", "unreachable-goal", message,
                  details={"fact": text, "positive": True, "actions": actions, "needs": needs})


def _undeletable(fact: Fact) -> Reason:
    text = render(fact)
    return Reason("plan", "unreachable-goal",
                  f"The goal (not {text}) cannot be reached: {text} holds initially and no "
                  "action can make it false; drop it from the goal or correct :init.",
                  details={"fact": f"(not {text})", "positive": False, "actions": [], "needs": []})
