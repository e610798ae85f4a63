"""What a prompt asks for, before any motion is made: its segments, and for each the kind of
action, side, count, tempo and size, or a refusal that says why this body cannot do it.

``interpret(text)`` reads a prompt with the shipped classifier (``classifier.py``) and the word
rules (``words.py``); ``generate``, ``sequence`` and ``edit`` refuse through it
(``UnknownActionError``), and ``textmotion explain`` prints it.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from ..errors import UnknownActionError
from . import words
from .negatives import REASONS

NEAREST = 3  # known actions a refusal names


@dataclass
class Reading:
    """The understanding of one segment of a prompt."""

    text: str
    kind: str | None  # None when refused
    confidence: float  # the classifier's probability of ``kind`` (or of refusing)
    side: str | None = None
    count: int | None = None  # repetitions the words name, if any
    tempo: str | None = None  # "slow", "fast" or None
    size: str | None = None  # "small", "big" or None
    reason: str | None = None  # a key of negatives.REASONS when refused
    nearest: list[str] = field(default_factory=list)

    @property
    def refused(self) -> bool:
        return self.kind is None

    def describe(self) -> str:
        """One line: 'wave (right, 3 times, slow) 97%' or 'refused: ... (nearest: ...)'."""
        if self.refused:
            return f"{self.text!r}: refused, {REASONS[self.reason]} (nearest known: {', '.join(self.nearest)})"
        mods = [m for m in (self.side, f"{self.count} time{'s' if self.count != 1 else ''}" if self.count else None,
                            self.tempo, self.size) if m]
        return f"{self.text!r}: {self.kind}{' (' + ', '.join(mods) + ')' if mods else ''}, {self.confidence:.0%}"

    def to_dict(self) -> dict:
        return asdict(self)


class Interpreter:
    """The classifier and the word rules over a text encoder."""

    def __init__(self, encoder, path=None):
        from ..synth import KINDS
        from .classifier import KindClassifier

        self.encoder = encoder
        self.classifier, self.info = KindClassifier.load(path, encoder)
        self.kinds = KINDS

    def read(self, texts: list[str]) -> list[Reading]:
        from .classifier import REFUSE_AT

        if not texts:
            return []
        pooled = np.stack([e.pooled for e in self.encoder.encode(texts)])
        probs = self.classifier.probabilities(pooled)
        n = len(self.classifier.kinds)
        out = []
        for text, p in zip(texts, probs):
            order = np.argsort(-p[:n])
            nearest = [self.classifier.kinds[i] for i in order[:NEAREST]]
            refusal = float(p[n:].sum())
            if refusal > REFUSE_AT:
                reason = self.classifier.labels[n + int(np.argmax(p[n:]))]
                out.append(Reading(text, None, refusal, reason=reason, nearest=nearest))
                continue
            kind = nearest[0]
            out.append(Reading(text, kind, float(p[order[0]]), side=words.side(text, self.kinds[kind].sides),
                               count=words.count(text) if self.kinds[kind].counts else None,
                               tempo=words.tempo(text), size=words.size(text), nearest=nearest))
        return out

    def check(self, texts: list[str]) -> list[Reading]:
        """``read``, raising ``UnknownActionError`` for the first refused text."""
        readings = self.read(texts)
        for r in readings:
            if r.refused:
                raise UnknownActionError(
                    f"cannot do {r.text!r}: {REASONS[r.reason]}; nearest actions it knows: {', '.join(r.nearest)} "
                    "(--force / allow_unknown=True generates anyway)", r.nearest, r.reason)
        return readings


__all__ = ["Interpreter", "Reading", "UnknownActionError", "words"]
