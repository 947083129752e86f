"""The two-way name map between PDDL names and Unified Planning names.

PDDL keeps separate namespaces for types, predicates, functions, objects and
actions and is case-insensitive; Unified Planning puts types, fluents,
objects and actions in *one* case-sensitive namespace (``Problem.has_name``).
Each lowering therefore chooses names and records them here, so that a plan,
an error or a diagnostic on one side can name the item on the other.

Kinds recorded: ``domain``, ``problem``, ``type``, ``predicate``,
``function``, ``constant``, ``object`` and ``action``.  Parameters and
quantified variables are not recorded: their UP name is always their PDDL
name without the ``?``, lower-cased.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Iterable, Optional

from owl2pddl.errors import Owl2PddlError

KINDS = ("domain", "problem", "type", "predicate", "function", "constant", "object", "action")

#: Kinds that share Unified Planning's single namespace.
SHARED_KINDS = frozenset(("type", "predicate", "function", "constant", "object", "action"))

#: Kinds a ``Const`` reference may resolve to.
OBJECT_KINDS = ("constant", "object")

Entry = tuple[str, str, str]  # (kind, PDDL name, UP name)


@dataclass(frozen=True)
class NameMap:
    """PDDL name <-> UP name, per kind, in declaration order.

    Invariant: within a kind both directions are functions (no PDDL name has
    two UP names, no UP name two PDDL names); across the shared kinds no UP
    name occurs twice.
    """

    entries: tuple[Entry, ...] = ()
    _to_up: dict = field(init=False, repr=False, compare=False, hash=False)
    _to_pddl: dict = field(init=False, repr=False, compare=False, hash=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_to_up", {(k, p): u for k, p, u in self.entries})
        object.__setattr__(self, "_to_pddl", {(k, u): p for k, p, u in self.entries})

    def up_name(self, kind: str, pddl_name: str) -> Optional[str]:
        """The UP name of the PDDL item, or ``None`` when it is not mapped."""
        return self._to_up.get((kind, pddl_name))

    def pddl_name(self, kind: str, up_name: str) -> Optional[str]:
        """The PDDL name of the UP item, or ``None`` when it is not mapped."""
        return self._to_pddl.get((kind, up_name))

    def find_pddl(self, kinds: Iterable[str], up_name: str) -> Optional[tuple[str, str]]:
        """``(kind, PDDL name)`` of the first of ``kinds`` mapping ``up_name``."""
        for kind in kinds:
            name = self.pddl_name(kind, up_name)
            if name is not None:
                return kind, name
        return None


#: The namespace of each shared kind in PDDL, where constants and objects
#: share one and the others are apart.
PDDL_NAMESPACE = {"type": "type", "predicate": "predicate", "function": "function",
                  "constant": "object", "object": "object", "action": "action"}


class NameAllocator:
    """Chooses names on the target side and builds the ``NameMap``.

    A default spelling is made unique across all shared kinds (UP has one
    namespace, and UP's reader needs one in the PDDL it reads), suffixed
    ``_0``, ``_1``, ... when taken.  ``preferred`` names (from a caller's
    ``NameMap``) are kept as given; they must be unique across the shared
    kinds too, except with ``pddl_namespaces``, where PDDL's own separate
    namespaces are enough (a type and an object may both be ``cart``).
    A second declaration of the same source name in the same kind is an
    input error; with ``fold_source_case`` (PDDL sources) names differing
    only in case count as the same.
    """

    def __init__(self, reserved: Iterable[str] = (), fold_source_case: bool = False,
                 pddl_namespaces: bool = False):
        self._fold = fold_source_case
        self._pddl_namespaces = pddl_namespaces
        self._entries: list[Entry] = []
        self._by_source: dict[tuple[str, str], str] = {}
        self._folded: set[tuple[str, str]] = set()
        self._used: set[str] = set(reserved)
        self._used_in: set[tuple[str, str]] = set()  # (PDDL namespace, name)

    def allocate(self, kind: str, source: str, default: str, preferred: Optional[str] = None,
                 where: Optional[str] = None) -> str:
        """Record ``source`` (of ``kind``) and return its target name."""
        if (kind, self._key(source)) in self._folded:
            raise Owl2PddlError(f"{kind} {source!r} is declared twice", where)
        name = default if preferred is None else preferred
        if kind in SHARED_KINDS:
            name = self._claim(kind, source, name, preferred is not None, where)
        self._by_source[(kind, source)] = name
        self._folded.add((kind, self._key(source)))
        self._entries.append((kind, source, name))
        return name

    def _claim(self, kind: str, source: str, name: str, given: bool, where) -> str:
        namespace = PDDL_NAMESPACE[kind]
        taken = ((namespace, name) in self._used_in if given and self._pddl_namespaces
                 else name in self._used)
        if taken and given:
            raise Owl2PddlError(f"the name map gives {kind} {source!r} the name {name!r}, "
                                "which is already taken", where)
        if taken:
            name = _fresh(name, self._used)
        self._used.add(name)
        self._used_in.add((namespace, name))
        return name

    def _key(self, source: str) -> str:
        return source.lower() if self._fold else source

    def get(self, kind: str, source: str) -> Optional[str]:
        return self._by_source.get((kind, source))

    def entries(self) -> tuple[Entry, ...]:
        """``(kind, source name, target name)`` in allocation order."""
        return tuple(self._entries)

def _fresh(base: str, used: set[str]) -> str:
    """``base_0``, ``base_1``, ...: the first not in ``used``."""
    count = 0
    while f"{base}_{count}" in used:
        count += 1
    return f"{base}_{count}"


# ---------------------------------------------------------------------------
# PDDL spelling of an arbitrary UP name (used by ``from_up``)

#: Words a PDDL name must not be: where a name may stand, they would read
#: as syntax.  Temporal domains add the time specifiers, PDDL3 ones the
#: modal operators (as UP's ``PDDLWriter`` does it, with fewer words).
PDDL_RESERVED = frozenset("""
    define domain problem either number and or not imply exists forall when
    assign increase decrease scale-up scale-down minimize maximize total-time
""".split())
TEMPORAL_RESERVED = PDDL_RESERVED | {"start", "end", "all"}
MODAL_RESERVED = TEMPORAL_RESERVED | set(
    "preference is-violated always sometime within at-most-once sometime-after "
    "sometime-before always-within hold-during hold-after".split())

_PDDL_NAME = re.compile(r"[a-z][a-z0-9_-]*")


def pddl_spelling(up_name: str, reserved: frozenset = PDDL_RESERVED) -> str:
    """A valid, lower-case PDDL name close to ``up_name``.

    PDDL readers (UP's included) lower-case everything, so a name that keeps
    upper case could not be read back as itself; invalid characters become
    ``_``; a name not starting with a letter gets an ``x_`` prefix; a
    reserved word gets a trailing ``_``.
    """
    name = re.sub(r"[^a-z0-9_-]", "_", up_name.lower())
    if not name or not name[0].isalpha():
        name = f"x_{name}"
    while name in reserved:
        name = f"{name}_"
    assert _PDDL_NAME.fullmatch(name), name
    return name
