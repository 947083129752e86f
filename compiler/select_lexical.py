"""Lexical evidence for domain selection: how much of an instruction the
domain's own vocabulary names.

A domain's vocabulary is what its ontology spells out: the names of its
types (the whole type hierarchy, so ``apple``, ``fruit``, ``bowl``),
predicates, functions, constants and actions, split at ``-`` and ``_``,
and the words of their ``rdfs:label`` and ``rdfs:comment`` glosses.  The
description is left out on purpose: the embedding already reads it.

    coverage(q, d) = sum(idf(t) for t in words(q) if t in vocabulary(d))
                     / sum(idf(t) for t in words(q))

over the distinct content words of ``q`` (stop words dropped, lightly
stemmed, a colour name read as the word ``colour`` too: "the azure block"
asks for a domain whose objects are told apart by colour, whichever hue
it names), with the BM25 idf over the KB's domains,
``idf(t) = ln(1 + (N - df(t) + 0.5) / (df(t) + 0.5))``; a word no domain
uses counts with ``df = 0`` and so dilutes every domain alike.  Coverage
lies in [0, 1]: 0 when no content word is the domain's, 1 when every one
is.  Pure Python; nothing here imports numpy or torch.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Iterable, Mapping

from rdflib import Graph
from rdflib.namespace import RDFS

from .kb.glosses import declarations

# Function words and the politeness and quantity words of requests: they
# say nothing about which domain an instruction is for.  A general English
# list, not one fitted to the labelled instructions.
STOPWORDS = frozenset("""
a about above after again against all almost also although always am among an and another any
anything are around as at be because been before being below beside besides between both but by
can cannot could did do does doing done down during each either else enough etc even ever every
few for from further get gets getting go goes going got had has have having he her here hers
herself him himself his how however i if in into is it its itself just let lets like may me
might mine more most much must my myself near neither next no nor not now of off often on once
one only onto or other others otherwise our ours ourselves out over own per perhaps please quite
rather really same shall she should since so some something somewhere still such than that the
their theirs them themselves then there these they this those though through thus to together
too toward towards two three four five six seven eight nine ten under until up upon us very via
want was we well were what whatever when whenever where whether which while who whoever whole
whom whose why will with within without would yes yet you your yours yourself yourselves
""".split())

_WORD = re.compile(r"[a-z]+")

# English colour terms (the basic ones and the common names of hues, as in
# a paint chart), read as the concept ``colour``.  Those with another
# everyday reading (a fruit, a herb, a metal) keep their own word too.
COLOURS = frozenset("""
red green blue yellow black white grey gray brown purple pink cyan magenta azure teal turquoise
navy violet indigo crimson scarlet maroon beige tan khaki ivory aqua fuchsia lavender
""".split())
COLOURS_TOO = frozenset("orange lime mint olive lemon peach plum gold silver bronze cream".split())
COLOUR = "colour"


def stem(word: str) -> str:
    """A light suffix stripper, enough to match ``boxes``/``box``,
    ``knives``/``knife``, ``batteries``/``battery``, ``sorting``/``sorted``/
    ``sort``, ``wiping``/``wipe`` (so both sides must go through it)."""
    for suffix, repl in (("ies", "y"), ("ves", "f"), ("es", ""), ("s", "")):
        if word.endswith(suffix) and len(word) - len(suffix) >= 3:
            if suffix == "es" and not re.search(r"(sh|ch|x|z|ss|o)es$", word):
                continue
            if suffix == "s" and word.endswith(("ss", "us", "is")):
                continue
            word = word[: -len(suffix)] + repl
            break
    for suffix in ("ing", "ed"):
        if word.endswith(suffix) and len(word) - len(suffix) >= 3:
            word = word[: -len(suffix)]
            if word[-1] == word[-2] and word[-1] not in "lsz":
                word = word[:-1]  # cutting -> cut, stopped -> stop
            break
    if word.endswith("fe") and len(word) > 3:
        word = word[:-1]  # knife -> knif, as knives -> knif
    elif word.endswith("e") and len(word) > 3:
        word = word[:-1]  # wipe -> wip, as wiping -> wip
    return word


def words(text: str) -> list[str]:
    """The content words of ``text``, lower-cased and stemmed, in order; a
    colour name as ``colour`` (and, if it has another reading, as itself)."""
    out = []
    for w in _WORD.findall(text.lower()):
        if len(w) <= 1 or w in STOPWORDS:
            continue
        if w in COLOURS or w == "color" or w == "colors":
            out.append(COLOUR)
            continue
        if w in COLOURS_TOO:
            out.append(COLOUR)
        out.append(stem(w))
    return out


def domain_vocabulary(graph: Graph, kb_id: str) -> frozenset[str]:
    """The stemmed words of the names and glosses of what ``kb_id`` declares."""
    found: set[str] = set()
    for nodes in declarations(graph, kb_id).values():
        for name, node in nodes.items():
            found.update(words(name.replace("-", " ").replace("_", " ")))
            for prop in (RDFS.label, RDFS.comment):
                for text in graph.objects(node, prop):
                    found.update(words(str(text)))
    return frozenset(found)


@dataclass(frozen=True)
class LexicalIndex:
    """The vocabularies of a KB's domains and the idf of every word in them."""

    vocabularies: Mapping[str, frozenset[str]]
    idf: Mapping[str, float]
    unseen_idf: float

    @classmethod
    def build(cls, vocabularies: Mapping[str, Iterable[str]]) -> "LexicalIndex":
        vocabularies = {kb_id: frozenset(v) for kb_id, v in sorted(vocabularies.items())}
        n = len(vocabularies)
        df: dict[str, int] = {}
        for vocabulary in vocabularies.values():
            for word in vocabulary:
                df[word] = df.get(word, 0) + 1
        idf = {word: _idf(n, count) for word, count in sorted(df.items())}
        return cls(vocabularies, idf, _idf(n, 0))

    def coverage(self, instruction: str) -> dict[str, float]:
        """``{kb_id: coverage}`` of ``instruction`` (see the module doc)."""
        query = sorted(set(words(instruction)))
        weights = {w: self.idf.get(w, self.unseen_idf) for w in query}
        total = sum(weights.values())
        if not total:
            return {kb_id: 0.0 for kb_id in self.vocabularies}
        return {kb_id: sum(weights[w] for w in query if w in vocabulary) / total
                for kb_id, vocabulary in self.vocabularies.items()}


def _idf(n: int, df: int) -> float:
    return math.log(1.0 + (n - df + 0.5) / (df + 0.5))


def lexical_index(graph: Graph, kb_ids: Iterable[str]) -> LexicalIndex:
    return LexicalIndex.build({kb_id: domain_vocabulary(graph, kb_id) for kb_id in kb_ids})
