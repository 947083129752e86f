"""Step 1 of the pipeline: the domain that fits a plain-words instruction.

Every domain of the KB is scored against the instruction and ranked:

    similarity(q, d) = cos(embed(q), embed(plan:hasDomainDescription of d))
    coverage(q, d)   = idf-weighted share of q's content words that d's own
                       vocabulary names (``select_lexical``)
    score(q, d)      = (1 - w) * similarity + w * coverage,  w = lexical_weight

``w = 0`` is the paper's pure SentenceBERT search.  The default ``w`` and
``threshold`` were fitted on one fixed half of ``tests/data/instructions.json``
(every other instruction of each domain) plus a list of off-topic requests,
and checked on the other half (see ``tests/test_select.py``).  When the best
score is below ``threshold`` no domain fits, and the ``Selection`` says so
rather than guessing.

A domain with no description scores ``similarity = 0`` and is ranked by its
vocabulary alone.  Ties are broken by KB id, and scores are rounded to six
places, so a ranking is the same from run to run.  The model is loaded on
first use only: importing this module imports neither torch nor numpy.
"""
from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Optional, Union

from rdflib import Graph

from . import vocab as V
from .errors import Owl2PddlError
from .kb.extract import list_domains
from .kb.iri import domain_iri
from .select_embed import DEFAULT_MODEL, EmbeddingCache, Encoder, cosine, embed_cached, load_encoder
from .select_lexical import LexicalIndex, lexical_index

__all__ = ["DEFAULT_MODEL", "DEFAULT_THRESHOLD", "LEXICAL_WEIGHT", "Candidate", "Selection",
           "Selector", "select"]

#: Weight of the lexical coverage in the score (0: embeddings only).
LEXICAL_WEIGHT = 0.40
#: Below this best score no domain fits.  On the scale of the default
#: weight; a pure-embedding ranking (``lexical_weight=0``) needs its own.
DEFAULT_THRESHOLD = 0.19

ModelLike = Union[None, str, Encoder]


@dataclass(frozen=True)
class Candidate:
    kb_id: str
    score: float
    similarity: float  # cosine of instruction and description embeddings
    coverage: float    # lexical coverage of the instruction by the domain's vocabulary


@dataclass(frozen=True)
class Selection:
    """The ``top`` best domains for ``instruction``, best first.  ``best``
    is the first unless its score is below ``threshold`` (no domain fits)."""

    instruction: str
    candidates: tuple[Candidate, ...]
    threshold: float
    model: str
    lexical_weight: float

    @property
    def best(self) -> Optional[Candidate]:
        if self.candidates and self.candidates[0].score >= self.threshold:
            return self.candidates[0]
        return None

    @property
    def fits(self) -> bool:
        return self.best is not None

    def to_dict(self) -> dict:
        return {
            "instruction": self.instruction,
            "selected": self.best.kb_id if self.best else None,
            "threshold": self.threshold, "model": self.model, "lexical_weight": self.lexical_weight,
            "candidates": [{"id": c.kb_id, "score": c.score, "similarity": c.similarity,
                            "coverage": c.coverage} for c in self.candidates],
        }


class Selector:
    """The domains of one KB, ready to rank instructions against: their
    vocabularies indexed and their descriptions embedded (from the cache
    where it has them) once, for any number of ``select`` calls."""

    def __init__(self, graph: Graph, *, model: ModelLike = None,
                 cache_dir: Union[None, str, os.PathLike] = None,
                 lexical_weight: float = LEXICAL_WEIGHT):
        if not 0.0 <= lexical_weight <= 1.0:
            raise ValueError(f"lexical_weight must lie in [0, 1], not {lexical_weight}")
        self.lexical_weight = lexical_weight
        self.encoder: Encoder = load_encoder(model) if model is None or isinstance(model, str) else model
        self.kb_ids = tuple(list_domains(graph))
        descriptions = {kb_id: _description(graph, kb_id) for kb_id in self.kb_ids}
        self.lexicon: LexicalIndex = lexical_index(graph, self.kb_ids)
        cache = EmbeddingCache(cache_dir) if cache_dir is not None else EmbeddingCache.default()
        described = [kb_id for kb_id in self.kb_ids if descriptions[kb_id]]
        vectors = embed_cached(self.encoder, [descriptions[k] for k in described], cache) if described else []
        self._vectors = dict(zip(described, vectors))

    def select(self, instruction: str, *, top: int = 3,
               threshold: float = DEFAULT_THRESHOLD) -> Selection:
        text = " ".join(instruction.split())
        if not text:
            raise Owl2PddlError("the instruction is empty: say what the robot should do")
        if top < 1:
            raise ValueError(f"top must be at least 1, not {top}")
        query = embed_cached(self.encoder, [text], None)[0] if self._vectors else None
        coverage = self.lexicon.coverage(text)
        w = self.lexical_weight
        ranked = []
        for kb_id in self.kb_ids:
            vector = self._vectors.get(kb_id)
            similarity = cosine(query, vector) if vector is not None else 0.0
            score = (1.0 - w) * similarity + w * coverage[kb_id]
            ranked.append(Candidate(kb_id, round(score, 6), round(similarity, 6), round(coverage[kb_id], 6)))
        ranked.sort(key=lambda c: (-c.score, c.kb_id))
        return Selection(text, tuple(ranked[:top]), threshold, self.encoder.name, w)


def select(graph: Graph, instruction: str, *, top: int = 3, threshold: float = DEFAULT_THRESHOLD,
           model: ModelLike = None, cache_dir: Union[None, str, os.PathLike] = None,
           lexical_weight: float = LEXICAL_WEIGHT) -> Selection:
    """Rank the domains of ``graph`` for ``instruction`` (see the module doc).

    ``model``: ``None`` for the bundled all-MiniLM-L6-v2, a sentence-
    transformers folder, or an ``Encoder``.  ``cache_dir``: where description
    embeddings are cached (default: ``$OWL2PDDL_CACHE_DIR/embeddings``, see
    ``select_embed``)."""
    selector = Selector(graph, model=model, cache_dir=cache_dir, lexical_weight=lexical_weight)
    return selector.select(instruction, top=top, threshold=threshold)


def _description(graph: Graph, kb_id: str) -> str:
    value = graph.value(domain_iri(kb_id), V.hasDomainDescription)
    return " ".join(str(value).split()) if value is not None else ""
