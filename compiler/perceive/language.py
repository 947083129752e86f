"""A controlled-language instruction -> placements (what goes where).

    text --lex (lexicon)--> lexemes --parse--> (Placement, ...)

The language, where NP is a noun phrase and PREP a preposition::

    instruction := clause ((SEP | CONJ) clause)*
    clause      := FILLER* [VERB [PARTICLE]] NP-list LINK*
                 | CLEAR NP                              (clear the red block)
                 | nothing COPULA PREP NP                (make sure nothing is on X)
                 | BUILD a tower [INTRO] NP (PREP NP)+
                 | BUILD a tower of NP-list ORDER        (... from the bottom up)
                 | VERB NP-list so that                  (the clauses after say it)
    LINK        := PREP NP | FROM NP | in one tower | COPULA | ADVERB | PARTICLE
    NP-list     := NP (CONJ NP)*
    NP          := it | them | everything | nothing | the table
                 | [DET | QUANT [DET]] [WHOLE] [PARTITIVE] ADJ* HEAD [of NP]
                 | ADJ+                                  ("red" for the red block)
    HEAD        := NOUN | one | tower | side of the table | ...
    PREP        := on | onto | on top of | in | into | inside | to | ...

A chain ``A on B on C`` reads as ``A on B`` and ``B on C``; after a
clause's target, ``and`` starts a new clause whose verb may be left out
("put the apple in the bowl and the pear in the basket").  Anything else is
refused with the word that could not be read (:class:`InstructionError`).
Which objects a phrase means, and which predicate a preposition asks for,
is decided later, against the scene (``owl2pddl.perceive.goal``).
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Optional

from ..errors import Owl2PddlError
from ..reasons import Reason
from .lexicon import Lexeme, Lexicon

BUILD_VERBS = frozenset({"build", "make", "form", "create", "assemble", "erect", "construct"})
HOLD_VERBS = frozenset({"pick", "take", "grab", "lift"})
CONTENT = ("LABEL", "NOUN", "ONE", "TOWER", "POSITION", "SIZE", "TABLE", "TABLE_PART")


class InstructionError(Owl2PddlError):
    """An instruction the offline baseline cannot turn into a goal; ``reason``
    is the structured reason (stage ``parse`` for words and grammar,
    ``detect`` for objects the scene does not hold, ``check`` for a relation
    the domain has no predicate for)."""

    def __init__(self, reason: Reason):
        super().__init__(reason.message, "instruction")
        self.reason = reason


def refuse(stage: str, code: str, message: str, **details) -> InstructionError:
    return InstructionError(Reason(stage, code, message, "instruction", details))


@dataclass(frozen=True)
class NounPhrase:
    """What a phrase says of the objects it means.  ``kind``: ``objects``,
    ``tower``, ``pronoun``, ``table``, ``table-part`` (the left side of the
    table), ``everything`` or ``nothing``; ``quant``: ``the``
    (exactly one, or all when plural), ``a`` (one of), ``all``, ``both``."""

    text: str
    kind: str = "objects"
    quant: str = "the"
    head: Optional[str] = None
    plural: bool = False
    labels: tuple[str, ...] = ()
    position: str = ""
    size: str = ""
    members: tuple["NounPhrase", ...] = ()  # a conjunction: the union
    source: Optional["NounPhrase"] = None  # "from X"


@dataclass(frozen=True)
class Placement:
    """``theme`` is to end up ``prep`` (``on``, ``in``, ``to``) ``target``;
    ``clear`` asks that nothing be on ``target`` (the theme is then
    ``everything``)."""

    theme: NounPhrase
    prep: str
    target: NounPhrase


def parse_instruction(text: str, lexicon: Lexicon) -> tuple[Placement, ...]:
    """The placements ``text`` asks for, or an :class:`InstructionError`."""
    lexemes = lexicon.lex(text)
    if isinstance(lexemes, str):
        raise refuse("parse", "unknown-word",
                     f"cannot read '{lexemes}' in the instruction '{text.strip()}': it is no word of "
                     f"the domain's vocabulary (objects: {', '.join(lexicon.nouns)}; "
                     f"labels seen: {', '.join(lexicon.labels) or 'none'})",
                     word=lexemes, instruction=text)
    placements = _Parser(lexemes, text).instruction()
    if not placements:
        raise refuse("parse", "no-goal", f"the instruction '{text.strip()}' says nothing about "
                     "where anything should go", instruction=text)
    return placements


class _Parser:
    """Recursive descent written as loops over the lexemes: no rule calls
    itself, so no instruction, however long, can hit Python's limit."""

    def __init__(self, lexemes: tuple[Lexeme, ...], text: str):
        self.lx, self.i, self.text = lexemes, 0, text.strip()
        self.last_head: Optional[str] = None
        self.last_theme: Optional[NounPhrase] = None
        self.held: Optional[NounPhrase] = None  # "pick up X" waiting for "put it ..."

    # -- cursor -------------------------------------------------------------
    def peek(self, *kinds: str, at: int = 0) -> Optional[Lexeme]:
        j = self.i + at
        if j < len(self.lx) and (not kinds or self.lx[j].has(*kinds)):
            return self.lx[j]
        return None

    def take(self, *kinds: str) -> Optional[Lexeme]:
        lexeme = self.peek(*kinds)
        if lexeme is not None:
            self.i += 1
        return lexeme

    def fail(self, expected: str) -> InstructionError:
        found = f"'{self.lx[self.i].text}'" if self.i < len(self.lx) else "the end"
        return refuse("parse", "unexpected-word", f"cannot read the instruction '{self.text}': "
                      f"expected {expected}, found {found}", expected=expected, position=self.i)

    # -- clauses ------------------------------------------------------------
    def instruction(self) -> tuple[Placement, ...]:
        out: list[Placement] = []
        while self.i < len(self.lx):
            while self.take("SEP", "CONJ", "FILLER"):
                pass
            if self.i < len(self.lx):
                out.extend(self.clause())
        if self.held is not None:
            raise refuse("parse", "no-target", f"the instruction '{self.text}' says to pick up "
                         f"{self.held.text} but not where to put it", phrase=self.held.text)
        return tuple(out)

    def clause(self) -> list[Placement]:
        while self.take("FILLER"):
            pass
        if self.peek("CLEAR") and not self.peek("VERB"):
            self.take("CLEAR")
            target = self.np()
            self.end_of_clause()
            return [Placement(NounPhrase("everything", "everything", "all", plural=True),
                              "clear", target)]
        verb = self.take("VERB") if self.peek("VERB") else None
        while verb is not None and self.take("PARTICLE"):
            pass
        if verb is not None and verb.text in BUILD_VERBS and self.peek("DET", "TOWER"):
            return self.build()
        theme = self.np_list()
        links, sources = self.links()
        if not links and self.peek("INTRO") and self.peek("INTRO").text in ("so that", "such that"):
            self.take("INTRO")  # "stack the blocks so that ...": the clauses after say it
            return []
        self.end_of_clause()
        if theme.kind == "pronoun":
            theme = self.resolve_pronoun(theme)
        if theme.kind == "nothing":
            if len(links) != 1:
                raise self.fail("'nothing is on X'")
            return [Placement(theme, "clear", links[0][1])]
        if sources and not links:
            if theme.kind == "everything" or theme.quant in ("all", "both"):
                return [Placement(theme, "clear", sources[-1])]  # "take every disk off X"
        if not links:
            if verb is not None and verb.text in HOLD_VERBS:
                self.held, self.last_theme = theme, theme
                return []
            raise refuse("parse", "no-target", f"the instruction '{self.text}' does not say where "
                         f"{theme.text} should go", phrase=theme.text)
        self.last_theme = theme
        if sources and theme.kind == "tower":
            theme = replace(theme, source=sources[0])
        return _chain(theme, links)

    def links(self) -> tuple[list[tuple[str, NounPhrase]], list[NounPhrase]]:
        """``(PREP NP | FROM NP | in one tower | adverb)*`` after a theme."""
        links: list[tuple[str, NounPhrase]] = []
        sources: list[NounPhrase] = []
        while self.peek("PREP", "FROM", "AS_PILE", "FILLER", "COPULA", "PARTICLE"):
            if self.take("FILLER", "COPULA", "AS_PILE", "PARTICLE"):
                continue
            if self.take("FROM"):
                sources.append(self.np())
                continue
            prep = self.take("PREP").get("PREP").value
            links.append((prep, self.np()))
        return links, sources

    def build(self) -> list[Placement]:
        """``build a tower with A on B on C`` or ``... of C, B and A from the
        bottom up``."""
        tower = self.np()
        if tower.kind != "tower":
            raise self.fail("'a tower' after the verb")
        self.take("INTRO")
        first = self.np_list()
        if first.members:
            order = self.take("ORDER")
            if order is None:
                raise self.fail("'from the bottom up' or 'from the top down' after the list")
            self.end_of_clause()
            pieces = list(first.members)
            if "top" in order.text.split()[:2] or order.text.endswith("down"):
                pieces.reverse()  # now bottom first
            return [Placement(upper, "on", lower) for lower, upper in zip(pieces, pieces[1:])]
        links = []
        while self.peek("PREP"):
            links.append((self.take("PREP").get("PREP").value, self.np()))
        if not links:
            raise self.fail("a tower described as 'A on top of B on top of C'")
        self.end_of_clause()
        return _chain(first, links)

    def end_of_clause(self) -> None:
        if self.i < len(self.lx) and not self.peek("SEP", "CONJ", "FILLER"):
            raise self.fail("a preposition (on, in, to, ...), 'and' or the end")

    def resolve_pronoun(self, np: NounPhrase) -> NounPhrase:
        if self.last_theme is None:
            raise refuse("parse", "dangling-pronoun", f"'{np.text}' in '{self.text}' refers to "
                         "nothing said before it", phrase=np.text)
        self.held = None
        return self.last_theme

    # -- noun phrases ---------------------------------------------------------
    def np_list(self) -> NounPhrase:
        members = [self.np()]
        while self.peek("CONJ") and not self.peek("VERB", "SEP", at=1) and self.peek(at=1):
            self.take("CONJ")
            members.append(self.np())
        if len(members) == 1:
            return members[0]
        text = " and ".join(m.text for m in members)
        return NounPhrase(text, "objects", "all", plural=True, members=tuple(members))

    def np(self) -> NounPhrase:
        start = self.i
        if self.take("PRON"):
            return NounPhrase(self.lx[start].text, "pronoun")
        if self.take("EVERYTHING"):
            return NounPhrase("everything", "everything", "all", plural=True)
        if self.take("NOTHING"):
            return NounPhrase("nothing", "nothing", "all", plural=True)
        np = self.simple_np()
        if np.kind == "tower" and self.peek("INTRO") and self.peek("INTRO").text == "of" \
                and self.peek("NOUN", "DET", "QUANT", at=1):
            self.take("INTRO")  # "the tower of disks": one level, never "of" again
            np = replace(np, head=self.simple_np().head)
        return replace(np, text=" ".join(x.text for x in self.lx[start:self.i]))

    def simple_np(self) -> NounPhrase:
        """``[DET | QUANT [DET]] [WHOLE] [PARTITIVE] ADJ* HEAD``."""
        quant = self.determiners()
        self.take("WHOLE")
        partitive = self.take("PARTITIVE") is not None
        content = []
        while self.peek(*CONTENT) and not (content and self.peek("VERB") and not self.peek("NOUN")):
            content.append(self.take(*CONTENT))
        if not content:
            raise self.fail("an object (a noun such as "
                            + ("'block'" if self.last_head is None else f"'{self.last_head}'")
                            + ", a label, 'one')")
        return self.noun(content, quant, partitive)

    def determiners(self) -> str:
        quant = ""
        while True:
            q = self.take("QUANT")
            if q is not None:
                quant = "both" if q.text.startswith("both") else "all"
                continue
            d = self.take("DET")
            if d is None:
                return quant or "the"
            if not quant:
                quant = "a" if d.text in ("a", "an") else "the"

    def noun(self, content: list[Lexeme], quant: str, partitive: bool) -> NounPhrase:
        *mods, last = content
        head_reading = last.get("NOUN", "ONE", "TOWER", "TABLE", "TABLE_PART")
        if head_reading is None:
            mods, head_reading = content, None
        labels, position, size = [], "", ""
        for m in mods:
            if m.has("LABEL"):
                labels.append(m.get("LABEL").value)
            elif m.has("POSITION"):
                position = m.get("POSITION").value
            elif m.has("SIZE"):
                size = m.get("SIZE").value
            else:
                raise refuse("parse", "unexpected-word", f"cannot read '{m.text}' before "
                             f"'{last.text}' in '{self.text}': expected a colour, a label, a "
                             "position (left, middle, right) or a size (smallest, largest)",
                             word=m.text)
        plural = quant in ("all", "both") or partitive
        np = NounPhrase("", "objects", quant, None, plural, tuple(labels), position, size)
        if head_reading is None:
            return np
        if head_reading.kind == "TABLE":
            return replace(np, kind="table")
        if head_reading.kind == "TABLE_PART":
            return replace(np, kind="table-part")
        if head_reading.kind == "TOWER":
            return replace(np, kind="tower", plural=False)
        if head_reading.kind == "ONE":
            return replace(np, head=self.last_head, plural=plural or last.text == "ones")
        self.last_head = head_reading.value
        return replace(np, head=head_reading.value, plural=plural or head_reading.plural)


def _chain(theme: NounPhrase, links: list[tuple[str, NounPhrase]]) -> list[Placement]:
    """``A p1 B p2 C`` -> A p1 B, B p2 C."""
    out, subject = [], theme
    for prep, target in links:
        out.append(Placement(subject, prep, target))
        subject = target
    return out
