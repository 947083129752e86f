"""The controlled language's words: a fixed closed class (verbs,
prepositions, determiners, quantifiers) plus the nouns and adjectives of one
domain and one scene.

    Lexicon.build(domain, glosses, labels)   every phrase with its readings
    lexicon.lex(text)                        -> (Lexeme, ...), or a refusal

Nouns are the domain's type names, singular and plural (``table-area`` is
also ``table area``), plus the head noun of each type's gloss where no
other type claims it (``peg``: "a vertical rod ..." gives ``rod``).
Adjectives are the labels the detector gave (colours), positions (left,
middle, right) and sizes (smallest, largest).  A word may have several
readings (``orange`` the fruit and the colour, ``stack`` the verb and the
pile); the parser picks one from its place in the phrase.  Matching is
longest-phrase-first, so ``on top of`` is one preposition.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Iterable, Mapping, Optional

from .. import ir
from .types import TypeTree


@dataclass(frozen=True)
class Reading:
    kind: str  # see CLOSED_CLASS and Lexicon.build
    value: str = ""
    plural: bool = False


@dataclass(frozen=True)
class Lexeme:
    text: str
    readings: tuple[Reading, ...]

    def has(self, *kinds: str) -> bool:
        return any(r.kind in kinds for r in self.readings)

    def get(self, *kinds: str) -> Optional[Reading]:
        return next((r for r in self.readings if r.kind in kinds), None)


#: Prepositions -> the relation class they ask for (see language.PREPOSITIONS).
PREPOSITION_PHRASES = {
    "on": "on", "onto": "on", "on to": "on", "upon": "on", "atop": "on", "on top of": "on",
    "on the top of": "on", "over": "on", "on top": "on",
    "in": "in", "into": "in", "in to": "in", "inside": "in", "inside of": "in", "within": "in",
    "to": "to", "over to": "to", "across to": "to", "onto the top of": "on",
}

_CLOSED = {
    "VERB": ("put", "place", "set", "stack", "move", "drop", "transfer", "bring", "get", "lay",
             "pile", "position", "shift", "carry", "relocate", "deposit", "pack", "load", "store",
             "insert", "rebuild", "stand", "leave", "return", "sort", "tidy", "build", "make",
             "form", "create", "assemble", "erect", "construct", "pick", "take", "grab", "lift",
             "collect", "gather", "slide", "restack", "remove"),
    "CLEAR": ("clear", "empty", "clear off", "free up", "unload"),
    "PARTICLE": ("up", "down", "back", "away"),
    "FILLER": ("please", "kindly", "now", "carefully", "gently", "can you", "could you",
               "would you", "will you", "i want you to", "i would like you to", "go ahead and",
               "for me", "robot", "first", "finally", "so", "just", "all the way", "directly",
               "neatly", "make sure", "make sure that", "ensure", "ensure that",
               "see to it that", "see that"),
    "COPULA": ("is", "are", "sits", "sit", "stands", "lies", "lie", "rests", "rest", "ends up",
               "end up", "is placed", "are placed", "will be", "should be", "must be"),
    "NOTHING": ("nothing", "no block", "no disk", "no object", "no item"),
    "DET": ("the", "a", "an", "this", "that", "these", "those"),
    "QUANT": ("all", "every", "each", "both", "all of", "each of", "every one of", "both of"),
    "WHOLE": ("whole", "entire", "complete", "full"),
    "PARTITIVE": ("piece of", "pieces of", "item of", "items of", "bit of", "bits of",
                  "kind of", "kinds of", "type of", "types of", "sort of", "sorts of"),
    "ONE": ("one", "ones"),
    "PRON": ("it", "them"),
    "TOWER": ("tower", "towers", "stack", "stacks", "pile", "piles"),
    "AS_PILE": ("in one tower", "into one tower", "in a single tower", "into a single tower",
                "as one tower", "as a single tower", "as a tower", "in a tower", "into a tower",
                "in one stack", "into one stack", "into a single stack", "in one pile",
                "into one pile"),
    "ORDER": ("from the bottom up", "from bottom to top", "bottom to top", "from the bottom",
              "bottom up", "from the top down", "from top to bottom", "top to bottom", "top down"),
    "TABLE": ("table", "table top", "tabletop", "table surface"),
    "TABLE_PART": ("side of the table", "part of the table", "end of the table",
                   "half of the table", "area of the table", "of the table", "side of the tabletop"),
    "EVERYTHING": ("everything",),
    "FROM": ("from", "off", "off of", "away from"),
    "INTRO": ("with", "where", "of", "in which", "so that", "such that", "like", ":"),
    "CONJ": ("and", ",", "as well as", "plus", ", and"),
    "SEP": ("then", ";", ".", "and then", ", then", "after that", "next", ", and then"),
    "POSITION": ("left", "right", "middle", "centre", "center", "leftmost", "rightmost",
                 "central", "middle left", "middle right", "centre left", "centre right",
                 "center left", "center right"),
    "SIZE": ("smallest", "largest", "biggest", "small", "big", "large", "smaller", "larger",
             "bigger", "medium", "tiny", "huge"),
}

_IRREGULAR = {"knife": "knives", "shelf": "shelves", "leaf": "leaves", "loaf": "loaves",
              "person": "people", "mouse": "mice", "cutlery": "cutlery", "fish": "fish",
              "tomato": "tomatoes", "potato": "potatoes", "dice": "dice", "die": "dice"}


def plural(word: str) -> str:
    if word in _IRREGULAR:
        return _IRREGULAR[word]
    if re.search(r"(s|x|z|ch|sh)$", word):
        return word + "es"
    if re.search(r"[^aeiou]y$", word):
        return word[:-1] + "ies"
    return word + "s"


def words(text: str) -> tuple[str, ...]:
    """Lower-case words, hyphens split, punctuation ``, ; . :`` kept as words."""
    text = text.lower().replace("\u2019", "'").replace("'s ", " ")
    text = re.sub(r"([,;.:])", r" \1 ", text)
    return tuple(re.sub(r"[^a-z0-9,;.: ]+", " ", text).split())


def gloss_head(gloss: str) -> Optional[str]:
    """The head noun of a gloss like "a vertical rod standing on ...": the
    last word before the first comma, preposition, relative or participle
    (``standing``; ``ring`` and ``string`` are nouns),
    after an article (``or`` and ``and`` join adjectives: "a woven or wire
    basket"); ``None`` where the gloss does not start that way."""
    ws = words(gloss)
    if not ws or ws[0] not in ("a", "an", "the"):
        return None
    stop = {",", ".", ";", ":", "with", "that", "which", "on", "in", "of", "for", "to", "from",
            "above", "below", "beside", "where", "usually", "often", "is"}
    head = None
    for w in ws[1:]:
        if w in stop or (w.endswith("ing") and len(w) > 6 and head is not None):
            break
        if w not in ("or", "and", "a", "an", "the"):
            head = w
    return head


@dataclass(frozen=True)
class Lexicon:
    phrases: Mapping[tuple[str, ...], tuple[Reading, ...]]
    nouns: tuple[str, ...]  # for messages
    labels: tuple[str, ...]

    @classmethod
    def build(cls, domain: ir.Domain, glosses: Mapping[str, str] = None,
              labels: Iterable[str] = ()) -> "Lexicon":
        """The words for ``domain`` (type glosses ``{type: text}``) in a
        scene whose objects carry ``labels``."""
        table: dict[tuple[str, ...], list[Reading]] = {}

        def add(phrase: str | tuple, reading: Reading) -> None:
            key = words(phrase) if isinstance(phrase, str) else phrase
            entry = table.setdefault(key, [])
            if reading not in entry:
                entry.append(reading)

        for kind, phrases in _CLOSED.items():
            for phrase in phrases:
                add(phrase, Reading(kind, phrase))
        for phrase, relation in PREPOSITION_PHRASES.items():
            add(phrase, Reading("PREP", relation))
        tree = TypeTree.of(domain)
        types = [t for t in tree.names if t != ir.OBJECT] + [ir.OBJECT]
        for t in types:
            ws = words(t)
            add(ws, Reading("NOUN", t))
            add(ws[:-1] + (plural(ws[-1]),), Reading("NOUN", t, plural=True))
        add(("thing",), Reading("NOUN", ir.OBJECT))
        add(("things",), Reading("NOUN", ir.OBJECT, plural=True))
        for head, t in _gloss_nouns(tree, glosses or {}).items():
            add((head,), Reading("NOUN", t))
            add((plural(head),), Reading("NOUN", t, plural=True))
        labels = sorted({lab.lower() for lab in labels if lab})
        for label in labels:
            add(words(label), Reading("LABEL", label))
        nouns = tuple(sorted(t for t in types if t != ir.OBJECT))
        return cls({k: tuple(v) for k, v in table.items()}, nouns, tuple(labels))

    def lex(self, text: str) -> tuple[Lexeme, ...] | str:
        """The lexemes of ``text``, longest phrase first; or the first word
        no phrase starts with (a string) when the text leaves the language."""
        ws = words(text)
        longest = max((len(k) for k in self.phrases), default=1)
        out, i = [], 0
        while i < len(ws):
            for n in range(min(longest, len(ws) - i), 0, -1):
                readings = self.phrases.get(ws[i:i + n])
                if readings:
                    out.append(Lexeme(" ".join(ws[i:i + n]), readings))
                    i += n
                    break
            else:
                return ws[i]
        return tuple(out)


def _gloss_nouns(tree: TypeTree, glosses: Mapping[str, str]) -> dict[str, str]:
    """Gloss head nouns that name exactly one type and are no type's name."""
    claimed: dict[str, set[str]] = {}
    for t, gloss in glosses.items():
        head = gloss_head(gloss)
        if head and t.lower() in tree:
            claimed.setdefault(head, set()).add(t.lower())
    taken = {w for t in tree.names for w in words(t)} | set(_CLOSED_WORDS)
    return {h: next(iter(ts)) for h, ts in sorted(claimed.items())
            if len(ts) == 1 and h not in taken and h != next(iter(ts))}


_CLOSED_WORDS = {w for phrases in _CLOSED.values() for p in phrases for w in words(p)}
