"""A problem's s-expressions, checked against its domain: every fault, with a code.

    (define (problem N) SECTIONS...) --lint_problem(domain)--> (reasons, objects)

The parser stops at the first fault and says it in words; a model fixing
its reply is better served by every fault at once, each with a stable code
(``unknown-predicate``, ``wrong-arity``, ``untyped-object``, ...).  So this
walks the sections a model writes (:domain, :requirements, :objects, :init,
:goal) and checks names, arities and types against the domain, collecting
reasons.  It reads only what it recognises and never raises: whatever shape
it does not know is left to the parser, which runs after it and has the
last word.  The walk is iterative, so no nesting can exhaust the stack.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterator, Optional

from .. import ir
from ..features import EXPANSIONS, expand, used_features
from ..pddl.context import NAME_RE, NUMBER_RE, location
from ..pddl.parser import REQUIREMENTS
from ..pddl.sexp import SExp, SList
from ..perceive.types import TypeTree
from ..reasons import Reason
from .extract import REPLY

#: Words that read as PDDL syntax where a name stands (connectives,
#: quantifiers, effect and metric keywords, time specifiers, PDDL3 modal
#: operators, the type words); an object so named confuses readers.
KEYWORDS = frozenset("""
    define domain problem object either number and or not imply exists forall when
    assign increase decrease scale-up scale-down minimize maximize total-time at over
    start end all preference is-violated always sometime within at-most-once
    sometime-after sometime-before always-within hold-during hold-after
""".split())

#: Most reasons reported for one reply; the rest are counted in a last one.
MAX_REASONS = 24

_COMPARISONS = ("<", "<=", ">", ">=")
_ARITH = frozenset(ir.ARITH_OPS)


@dataclass(frozen=True)
class DeclaredObject:
    name: str
    type: ir.TypeRef  # as written; None when untyped


def lint_problem(top: SList, domain: ir.Domain) -> tuple[tuple[Reason, ...],
                                                         tuple[DeclaredObject, ...]]:
    """Every fault of ``top`` against ``domain`` (in source order, at most
    ``MAX_REASONS``), and the objects it declares, for the detector check."""
    lint = _Lint(domain)
    sections = _sections(top)
    lint.domain_name(sections.get(":domain"))
    lint.requirements(sections.get(":requirements"))
    lint.objects(sections.get(":objects"))
    lint.init(sections.get(":init"))
    lint.goal(sections.get(":goal"), top)
    return _capped(lint.reasons), tuple(lint.declared)


def _sections(top: SList) -> dict[str, SList]:
    """The first section of each keyword (a repeated one is the parser's to refuse)."""
    out: dict[str, SList] = {}
    for node in top[2:] if isinstance(top, SList) else ():
        if isinstance(node, SList) and node and isinstance(node[0], str):
            out.setdefault(node[0].lower(), node)
    return out


def _capped(reasons: list[Reason]) -> tuple[Reason, ...]:
    if len(reasons) <= MAX_REASONS:
        return tuple(reasons)
    rest = len(reasons) - MAX_REASONS + 1
    kept = reasons[:MAX_REASONS - 1]
    codes = sorted({r.code for r in reasons[MAX_REASONS - 1:]})
    return tuple(kept) + (Reason(
        "check", "more-faults",
        f"There are {rest} more faults like these ({', '.join(codes)}); fix the ones above "
        "and check the rest of the problem the same way.",
        details={"count": rest, "codes": codes}),)


def _unwrap_fact(item: SExp) -> Optional[SList]:
    """The fact of an :init entry: ``(at T F)`` and ``(not F)`` give ``F``;
    ``None`` when the entry is no list headed by a name."""
    for _ in range(2):
        if not (isinstance(item, SList) and item and isinstance(item[0], str)):
            return None
        head = item[0].lower()
        if head == "at" and len(item) == 3 and isinstance(item[1], str) \
                and NUMBER_RE.match(item[1]):
            item = item[2]
        elif head == "not" and len(item) == 2:
            item = item[1]
        else:
            return item
    return item if isinstance(item, SList) and item and isinstance(item[0], str) else None


def _names(items, limit: int = 12) -> str:
    items = list(items)
    shown = ", ".join(items[:limit])
    return shown + (f" and {len(items) - limit} more" if len(items) > limit else "") or "none"


def _text(node: SExp, limit: int = 60) -> str:
    """A node as the model wrote it, cut at ``limit`` characters (built
    iteratively and lazily: a node may be deep or huge)."""
    parts: list[str] = []
    size, stack = 0, [node]
    while stack and size <= limit:
        item = stack.pop()
        if isinstance(item, SList):
            stack.append(")")
            for j in range(len(item) - 1, -1, -1):
                stack.append(item[j])
                if j:
                    stack.append(" ")
            item = "("
        parts.append(str(item))
        size += len(str(item))
    text = "".join(parts)
    return text if size <= limit and not stack else text[:limit] + "..."


@dataclass
class _Lint:
    domain: ir.Domain
    reasons: list[Reason] = field(default_factory=list)
    declared: list[DeclaredObject] = field(default_factory=list)

    def __post_init__(self) -> None:
        d = self.domain
        self.tree = TypeTree.of(d)
        self.typed = bool(d.types) or any(c.type is not None for c in d.constants)
        self.types = {t.name.lower(): t.name for t in d.types}
        self.predicates = {p.name.lower(): p for p in d.predicates}
        self.functions = {f.name.lower(): f for f in d.functions}
        self.constants = {c.name.lower(): c for c in d.constants}
        self.named: dict[str, DeclaredObject] = {}

    def fail(self, node: SExp, code: str, message: str, **details) -> None:
        where = location(REPLY, node)
        at = f"{where.file}:{where.line}:{where.col}" if where.line else ""
        self.reasons.append(Reason("check", code, message, at, details))

    # -- :domain and :requirements ------------------------------------------

    def domain_name(self, node: Optional[SList]) -> None:
        if node is None or len(node) != 2 or not isinstance(node[1], str):
            return  # missing or malformed: the parser says so
        if node[1].lower() != self.domain.name.lower():
            self.fail(node[1], "wrong-domain",
                      f"The problem names domain '{node[1]}', but its domain is "
                      f"'{self.domain.name}'; write (:domain {self.domain.name}).",
                      found=str(node[1]), expected=self.domain.name)

    def requirements(self, node: Optional[SList]) -> None:
        if node is None:
            return
        allowed = expand(self.domain.requirements) | used_features(self.domain) | {":strips"}
        declared = " ".join(self.domain.requirements) or "none"
        for flag in node[1:]:
            if not isinstance(flag, str) or flag.lower() not in REQUIREMENTS:
                self.fail(flag, "unknown-requirement",
                          f"'{_text(flag)}' is not a PDDL requirement; use only the domain's "
                          f"requirements ({declared}) or none.", found=_text(flag))
                continue
            lacking = [f for f in EXPANSIONS.get(flag.lower(), (flag.lower(),)) if f not in allowed]
            if lacking:
                asks = "" if lacking == [flag.lower()] else f", which asks for {' '.join(lacking)},"
                self.fail(flag, "unsupported-requirement",
                          f"The problem declares {flag}{asks} but the domain "
                          f"'{self.domain.name}' does not (it declares {declared}); remove it "
                          "from :requirements.",
                          requirement=str(flag), lacking=lacking,
                          domain_requirements=list(self.domain.requirements))

    # -- :objects ------------------------------------------------------------

    def objects(self, node: Optional[SList]) -> None:
        if node is None:
            return
        items, pending, i = node[1:], [], 0  # pending: (token, declare it?)
        while i < len(items):
            item = items[i]
            if item == "-":
                if i + 1 >= len(items) or not pending:
                    self.fail(item, "missing-type",
                              "A '-' in :objects must stand between object names and their "
                              "type, as in 'a b - block'.")
                    i += 1
                    continue
                tref = self._type_of(items[i + 1])
                for tok, declare in pending:
                    if declare:
                        self._declare(tok, tref)
                pending, i = [], i + 2
                continue
            if isinstance(item, str):
                pending.append((item, self._object_name(item)))
            else:
                self.fail(item, "bad-object",
                          f":objects holds '{_text(item)}' where an object name belongs; list "
                          "names and types only, as in 'a b - block'.", found=_text(item))
            i += 1
        for tok, declare in pending:
            if not declare:
                continue
            if self.typed:
                self.fail(tok, "untyped-object",
                          f"Object '{tok}' has no type; write it as '{tok} - TYPE' with one of "
                          f"the domain's types ({_names(sorted(self.types.values()))}).",
                          object=str(tok))
            self._declare(tok, None)

    def _object_name(self, item: str) -> bool:
        """Report a badly named object; whether to declare it (a misnamed one
        is still an object: its uses are not "unknown" and it counts for the
        detector; a duplicate or a constant is not declared again)."""
        key = item.lower()
        if key in self.constants:
            self.fail(item, "object-is-constant",
                      f"Object '{item}' is already a constant of the domain; do not declare "
                      "it again in :objects.", object=item)
            return False
        if key in self.named:
            self.fail(item, "duplicate-object",
                      f"Object '{item}' is declared twice in :objects; declare each object "
                      "once, with one type.", object=item)
            return False
        if key in KEYWORDS:
            self.fail(item, "keyword-object",
                      f"Object '{item}' is named like the PDDL keyword '{key}'; rename it, "
                      f"e.g. '{key}1' or a name saying what it is.", object=item)
        elif not NAME_RE.match(item):
            self.fail(item, "bad-name",
                      f"'{item}' is not a PDDL name; an object name starts with a letter and "
                      "holds only letters, digits, '-' and '_'.", object=item)
        self.named[key] = DeclaredObject(item, None)  # typed by _declare
        return True

    def _type_of(self, node: SExp) -> ir.TypeRef:
        """The type written after '-', or ``None`` after reporting it unknown."""
        if not self.typed:
            self.fail(node, "unknown-type",
                      f"The domain declares no types, so objects take none; list the names "
                      f"alone, without '- {_text(node)}'.", type=_text(node), known=[])
            return None
        either = isinstance(node, SList)
        if either and not (len(node) > 1 and isinstance(node[0], str)
                           and node[0].lower() == "either"):
            self.fail(node, "unknown-type",
                      f"'{_text(node)}' is not a type; after '-' write one of the domain's "
                      f"types ({_names(sorted(self.types.values()))}).", type=_text(node),
                      known=sorted(self.types.values()))
            return None
        known = []
        for name in node[1:] if either else (node,):
            if isinstance(name, str) and (name.lower() in self.types or name.lower() == ir.OBJECT):
                known.append(self.types.get(name.lower(), ir.OBJECT))
            else:
                self.fail(name, "unknown-type",
                          f"Type '{_text(name)}' is not a type of the domain; use one of "
                          f"{_names(sorted(self.types.values()))}.", type=_text(name),
                          known=sorted(self.types.values()))
                return None
        return ir.Either(tuple(known)) if either else known[0]

    def _declare(self, tok: str, tref: ir.TypeRef) -> None:
        obj = DeclaredObject(str(tok), tref)
        self.named[tok.lower()] = obj
        self.declared.append(obj)

    # -- :init -----------------------------------------------------------------

    def init(self, node: Optional[SList]) -> None:
        if node is None:
            return
        for item in node[1:]:
            fact = _unwrap_fact(item)
            if fact is None:
                self.fail(item, "bad-init",
                          f"'{_text(item)}' in :init is not a fact; write facts such as "
                          "(on a b), one per list.", found=_text(item))
            elif fact[0].lower() == "=" and len(fact) == 3 and isinstance(fact[1], SList):
                self._function(fact[1], {}, ground=True)
                if isinstance(fact[2], str) and not NUMBER_RE.match(fact[2]):
                    self._term(fact[2], fact, 1, None, {}, ground=True)
            else:
                self._atom(fact, {}, ground=True)

    # -- :goal -----------------------------------------------------------------

    def goal(self, node: Optional[SList], top: SList) -> None:
        if node is None or len(node) < 2:
            self.fail(node if node is not None else top, "missing-goal",
                      "The problem has no goal; write (:goal (and ...)) with the facts the "
                      "instruction asks for.")
            return
        if sum(1 for _ in self._goal_atoms(node[1])) == 0:
            self.fail(node, "empty-goal",
                      "The goal asks for nothing; write (:goal (and ...)) with the facts the "
                      "instruction asks for.")

    def _goal_atoms(self, root: SExp) -> Iterator[SList]:
        """Check every atom and function term of a goal; yield the atoms."""
        stack: list[tuple[SExp, dict]] = [(root, {})]
        while stack:
            node, bound = stack.pop()
            if not isinstance(node, SList) or not node:
                continue
            head = node[0].lower() if isinstance(node[0], str) else None
            if head in ("and", "or", "not", "imply"):
                stack.extend((child, bound) for child in reversed(node[1:]))
            elif head in ("exists", "forall") and len(node) == 3 and isinstance(node[1], SList):
                inner = dict(bound)
                inner.update((v.lower(), v) for v in node[1] if isinstance(v, str) and v.startswith("?"))
                stack.append((node[2], inner))
            elif head == "preference" and len(node) >= 2:
                stack.append((node[-1], bound))
            elif head in _COMPARISONS or (head == "=" and self._numeric(node)):
                yield node  # a numeric condition asks for something too
                self._numeric_terms(node[1:], bound)
            elif head == "=":
                for i, arg in enumerate(node[1:]):
                    self._term(arg, node, i, None, bound, ground=False)
                yield node
            elif head is not None:
                self._atom(node, bound, ground=False)
                yield node
            else:
                self.fail(node, "bad-goal",
                          f"'{_text(node)}' in the goal is not a condition; write facts such "
                          "as (on a b), joined with (and ...).", found=_text(node))

    def _numeric(self, node: SList) -> bool:
        return any(isinstance(a, SList) or (isinstance(a, str) and NUMBER_RE.match(a))
                   for a in node[1:])

    def _numeric_terms(self, items, bound: dict) -> None:
        stack = list(items)
        while stack:
            node = stack.pop()
            if not isinstance(node, SList) or not node or not isinstance(node[0], str):
                continue
            if node[0] in _ARITH:
                stack.extend(node[1:])
            else:
                self._function(node, bound, ground=False)

    # -- atoms, function terms and their arguments ----------------------------

    def _atom(self, node: SList, bound: dict, ground: bool) -> None:
        name = node[0]
        decl = self.predicates.get(name.lower())
        if decl is None:
            hint = (f" ('{name}' is a function: compare it, as in (>= ({name} ...) 2))"
                    if name.lower() in self.functions else "")
            self.fail(node, "unknown-predicate",
                      f"'{_text(node)}' uses '{name}', which is not a predicate of the domain"
                      f"{hint}; use one of {_names(sorted(p.name for p in self.domain.predicates))}.",
                      predicate=str(name), known=sorted(p.name for p in self.domain.predicates))
            return
        self._arguments(node, decl.name, decl.params, "predicate", bound, ground)

    def _function(self, node: SList, bound: dict, ground: bool) -> None:
        name = node[0] if node and isinstance(node[0], str) else None
        decl = self.functions.get(name.lower()) if name else None
        if decl is None:
            self.fail(node, "unknown-function",
                      f"'{_text(node)}' uses '{_text(name or node)}', which is not a function "
                      f"of the domain; use one of "
                      f"{_names(sorted(f.name for f in self.domain.functions))}.",
                      function=_text(name or node),
                      known=sorted(f.name for f in self.domain.functions))
            return
        self._arguments(node, decl.name, decl.params, "function", bound, ground)

    def _arguments(self, node: SList, name: str, params, kind: str, bound: dict,
                   ground: bool) -> None:
        args = node[1:]
        if len(args) != len(params):
            signature = " ".join([name, *(f"{p.name} - {p.type}" if isinstance(p.type, str)
                                          else p.name for p in params)])
            self.fail(node, "wrong-arity",
                      f"'{_text(node)}' gives {len(args)} argument(s), but the {kind} '{name}' "
                      f"takes {len(params)}: ({signature}).",
                      **{kind: name, "expected": len(params), "found": len(args)})
            return
        for i, (arg, param) in enumerate(zip(args, params)):
            self._term(arg, node, i, param.type, bound, ground)

    def _term(self, arg: SExp, node: SList, i: int, want: ir.TypeRef, bound: dict,
              ground: bool) -> None:
        if not isinstance(arg, str):
            self.fail(arg, "bad-term",
                      f"Argument {i + 1} of '{_text(node)}' is a list; arguments are object "
                      "names.", found=_text(arg))
            return
        if arg.startswith("?"):
            if ground:
                self.fail(arg, "non-ground-init",
                          f"The initial fact '{_text(node)}' holds the variable '{arg}'; "
                          "initial facts name objects only.", variable=str(arg))
            elif arg.lower() not in bound:
                self.fail(arg, "unbound-variable",
                          f"'{_text(node)}' uses the variable '{arg}' outside any forall or "
                          "exists; name an object instead.", variable=str(arg))
            return
        obj = self.named.get(arg.lower()) or self.constants.get(arg.lower())
        if obj is None:
            self.fail(arg, "unknown-object",
                      f"'{_text(node)}' names '{arg}', which is neither an object of the "
                      "problem nor a constant of the domain; declare it in :objects, or use "
                      "a declared one.", object=str(arg))
            return
        if want is None or not self.typed or obj.type is None:
            return
        have = obj.type.types if isinstance(obj.type, ir.Either) else (obj.type,)
        if not any(self.tree.is_a(t, want) for t in have):
            wanted = " or ".join(want.types) if isinstance(want, ir.Either) else want
            self.fail(arg, "wrong-type",
                      f"Argument {i + 1} of '{_text(node)}' must be a {wanted}, but '{arg}' is "
                      f"a {' or '.join(have)}; use an object of type {wanted} there.",
                      object=str(arg), expected=str(wanted), found=" or ".join(have))
