"""What a prompt asks for, before any motion is made: its segments, and for each the kind of
action, side, count, tempo and size, or a refusal that says why this body cannot do it.

``interpret(text)`` reads a prompt with the shipped classifier (``classifier.py``) and the word
rules (``textmotion.words``); ``generate``, ``sequence`` and ``edit`` refuse through it
(``UnknownActionError``), and ``textmotion explain`` prints it.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from .. import words
from ..errors import UnknownActionError
from ..kinds import moved_joints
from ..robot import JOINT_NAMES
from . import segments
from .negatives import REASONS

NEAREST = 3  # known actions a refusal names
CONFLICT = "same_joints"  # the refusal of two simultaneous actions that need the same joints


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
    reason: str | None = None  # a key of negatives.REASONS (or CONFLICT) when refused
    nearest: list[str] = field(default_factory=list)
    # actions at the same time ("walk while waving"): each track's text, kind, side and joints
    tracks: list[dict] = field(default_factory=list)
    why: str = ""  # the refusal in words, when refused

    @property
    def refused(self) -> bool:
        return self.kind is None

    def joints(self) -> list[str]:
        """The joints this segment moves: its kind's (``kinds.moved_joints``), its tracks', or,
        refused, those its words name (``segments.moved_joints``)."""
        if self.tracks:
            moved = {j for t in self.tracks for j in t["joints"]}
        elif self.kind is not None:
            moved = set(moved_joints(self.kind, self.side))
        else:
            moved = segments.moved_joints(self.text)
        return [j for j in JOINT_NAMES if j in moved]

    def describe(self) -> str:
        """One line: 'wave (right, 3 times, slow) 97%' or 'refused: ... (nearest: ...)'."""
        if self.refused:
            nearest = f" (nearest known: {', '.join(self.nearest)})" if self.nearest else ""
            return f"{self.text!r}: refused, {self.why}{nearest}"
        if self.tracks:
            return f"{self.text!r}: at the same time " + "; ".join(
                f"{t['kind']}{' (' + t['side'] + ')' if t['side'] else ''} on {_parts(t['joints'])}"
                for t in self.tracks
            )
        mods = [
            m
            for m in (
                self.side,
                f"{self.count} time{'s' if self.count != 1 else ''}" if self.count else None,
                self.tempo,
                self.size,
            )
            if m
        ]
        return f"{self.text!r}: {self.kind}{' (' + ', '.join(mods) + ')' if mods else ''}, {self.confidence:.0%}"

    def to_dict(self) -> dict:
        return asdict(self)


class Interpreter:
    """The classifier and the word rules over a text encoder."""

    def __init__(self, encoder, path=None):
        from ..kinds import KINDS
        from .classifier import KindClassifier

        self.encoder = encoder
        self.classifier, self.info = KindClassifier.load(path, encoder)
        self.kinds = KINDS

    def read(self, texts: list[str]) -> list[Reading]:
        """One reading per segment text; a segment of actions at the same time gets ``tracks``."""
        from .tracks import TrackConflict, assign_joints, split_tracks

        out: list[Reading | None] = []
        for text, parts in zip(texts, [split_tracks(t) for t in texts], strict=True):
            if len(parts) == 1:
                out.append(None)
                continue
            sub = self._read(parts)
            refused = next((r for r in sub if r.refused), None)
            if refused is not None:
                out.append(
                    Reading(
                        text,
                        None,
                        refused.confidence,
                        reason=refused.reason,
                        nearest=refused.nearest,
                        why=f"{refused.text!r}: {refused.why}",
                    )
                )
                continue
            try:
                joints = assign_joints([(r.text, r.kind, r.side) for r in sub if r.kind is not None])
            except TrackConflict as e:
                out.append(Reading(text, None, 1.0, reason=CONFLICT, why=str(e)))
                continue
            first = sub[0]
            out.append(
                Reading(
                    text,
                    first.kind,
                    min(r.confidence for r in sub),
                    side=first.side,
                    count=first.count,
                    tempo=first.tempo,
                    size=first.size,
                    nearest=first.nearest,
                    tracks=[
                        {"text": r.text, "kind": r.kind, "side": r.side, "joints": j}
                        for r, j in zip(sub, joints, strict=True)
                    ],
                )
            )
        plain = [t for t, r in zip(texts, out, strict=False) if r is None]
        readings = iter(self._read(plain))
        return [r if r is not None else next(readings) for r in out]

    def _read(self, texts: list[str]) -> list[Reading]:
        from .classifier import REFUSE_AT

        if not texts:
            return []
        pooled = np.stack([e.pooled for e in self.encoder.encode(texts)])
        probs = self.classifier.probabilities(pooled)
        n = len(self.classifier.kinds)
        out = []
        for text, p in zip(texts, probs, strict=False):
            order = np.argsort(-p[:n])
            nearest = [self.classifier.kinds[i] for i in order[:NEAREST]]
            refusal = float(p[n:].sum())
            if refusal > REFUSE_AT:
                reason = self.classifier.labels[n + int(np.argmax(p[n:]))]
                out.append(Reading(text, None, refusal, reason=reason, nearest=nearest, why=REASONS[reason]))
                continue
            kind = nearest[0]
            out.append(
                Reading(
                    text,
                    kind,
                    float(p[order[0]]),
                    side=words.side(text, self.kinds[kind].sides),
                    count=words.count(text) if self.kinds[kind].counts else None,
                    tempo=words.tempo(text),
                    size=words.size(text),
                    nearest=nearest,
                )
            )
        return out

    def check(self, texts: list[str]) -> list[Reading]:
        """``read``, raising ``UnknownActionError`` for the first refused text."""
        readings = self.read(texts)
        for r in readings:
            if r.refused:
                nearest = f"; nearest actions it knows: {', '.join(r.nearest)}" if r.nearest else ""
                raise UnknownActionError(
                    f"cannot do {r.text!r}: {r.why}{nearest} (--force / allow_unknown=True generates anyway)",
                    r.nearest,
                    r.reason,
                )
        return readings


def _parts(joints: list[str]) -> str:
    """Joint names said as body parts where a part is whole ("legs", "right_arm")."""
    from ..robot import BODY_PARTS

    rest, named = list(joints), []
    for part in ("arms", "legs", "left_arm", "right_arm", "head", "waist"):
        if set(BODY_PARTS[part]) <= set(rest):
            named.append(part)
            rest = [j for j in rest if j not in BODY_PARTS[part]]
    return ", ".join(named + rest)


__all__ = ["Interpreter", "Reading", "UnknownActionError", "words"]
