"""What a prompt asks for, before any motion is made: its segments, and for each the kind of
action, side, count, tempo and size, or a refusal that says why this body cannot do it.

``interpret(text)`` reads a prompt with the shipped classifier (``classifier.py``) and the word
rules (``textmotion.words``); ``generate``, ``sequence`` and ``edit`` refuse through it
(``UnknownActionError``), and ``textmotion explain`` prints it.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import asdict, dataclass, field, replace
from typing import TYPE_CHECKING

import numpy as np

from .. import words
from ..errors import UnknownActionError
from ..kinds import BOTH_WAYS, KINDS, ONE_FOOT, KindSpec, moved_joints
from ..robot import BODY_PARTS, JOINT_NAMES
from ..timing import MAX_DURATION, MAX_SEGMENTS, MAX_TOTAL, MIN_DURATION
from . import segments
from .negatives import REASONS

if TYPE_CHECKING:
    from .beyond import Beyond
    from .negation import Negation
    from .wording import Correction

NEAREST = 3  # known actions a refusal names
# refusals by rule, beside the classifier's (``negatives.REASONS``) and ``beyond``'s phrases
CONFLICT = "same_joints"  # two simultaneous actions that need the same joints
ONLY_FORBIDS = "only_forbids"  # the words only say what not to do
BOTH = "both"  # "both" for a kind done with one limb while the other holds the body
TOO_MANY = "count"  # more repetitions than fit one segment
HELD = "held"  # a hold of the joints the action needs ("jump without moving your legs")
ON_THE_SPOT = "on_the_spot"  # backward travel asked of a kind done on the spot ("march backwards")
LENGTH = "length"  # a length said in words beyond what one segment lasts ("wave for a minute")
LINE = 200  # characters of a segment a line of ``explain`` or a refusal shows
# words that name no action of their own: a segment whose other words are not understood names none
_FUNCTION_WORDS = frozenset(
    ("the", "and", "for", "with", "your", "you", "his", "her", "their", "its", "this", "that", "them", "then")
    + ("please", "can", "could", "would", "will", "just", "now", "some")
)
# the classifier's reasons that a rule's phrase (``beyond``) overrides: where the words hold one, it
# names the very phrase, and these reasons are guesses at it ("look over your shoulder": a shrug)
_GUESSED_OVER_A_RULE = (None, "spin", "hip_abduction", "not_an_action", "acrobatics", "shoulder_elevation")
UNSURE = 0.5  # the classifier's confidence below which a kind beside words not understood is refused
UNREAD = 0.9  # ... and a kind read from no word understood ("blorp the flurb": a boxing at 53%)
SECOND_ACTION = 0.95  # the classifier's confidence in each half of "A and B" that makes B a second action
HALF_SURE = 0.9  # ... or, where "A and B" read whole is less sure than the half, in that half
# "and" between two clauses, not after a word that carries the motion on ("lean forward and pull the
# oars back", "back and forth", "nice and slow") nor between the two words of a pair ("up and down",
# "down and up", "left and right"): "stand up and wave" and "turn left and wave" are two actions
_AND = re.compile(r"\s+\band\b\s+(?!then\b)", re.I)
_CARRIES_ON = frozenset(("back", "in", "over", "again", "nice", "on", "forward", "forwards"))
_PAIRED = _CARRIES_ON | frozenset(
    ("up", "down", "left", "right", "out", "off", "forth", "front", "side", "backward", "backwards", "slow", "easy")
    + ("to", "fro", "hands", "knees")  # "to and fro", "on hands and knees": no clause ends at "to" or "hands"
)
# ... but travel forward ends its clause: "walk forward and sit down" is two actions, where "lean
# forward and bow" is one
_TRAVELS_FORWARD = re.compile(rf"\b{words.verbs(words.ON_FOOT, words.GOING)}(?: \w+)? forwards?$", re.I)


# a clause of going somewhere ("walk up to the box", "go over to the door")
_GOES_TO = re.compile(
    rf"\b{words.verbs(words.ON_FOOT, words.GOING)}(?: (?:up|over|across|back|straight))? (?:to|towards?|into)\b", re.I
)


_SIDE_LIMB = re.compile(r"\b(?:your|the|his|her|their) (?:left|right) (arm|hand|leg|foot|fist)\b", re.I)


_OBJECT_OPENS = frozenset({"your", "the", "both", "his", "her", "their", "my", "a", "an", "it", "them", "this", "that"})


def _sharing_the_object(halves: list[str]) -> list[str]:
    """Two verbs of one object ("raise and lower your arms"): the first takes the second's object,
    without its count ("raise your arms", "lower your arms three times"); "raise" alone read as
    rising onto the toes, at the same time as the arms moved."""
    from .wording import verb_of, verbs

    first, second = halves
    rest = second.split()
    said = [w.lower() for w in (first.strip(), rest[0] if rest else "")]
    if len(first.split()) != 1 or len(rest) < 2 or not all(w in verbs() or verb_of(w) for w in said):
        return halves
    if rest[1].lower() not in _OBJECT_OPENS:  # a particle is no object ("crouch and jump up")
        return halves
    thing = " ".join(rest[1:])
    counted = words.count_phrase(thing)
    thing = re.sub(r"\s+", " ", thing.replace(counted, "")).strip() if counted else thing
    return [f"{first.strip()} {thing}", second]


def _and_halves(segment: str) -> list[str]:
    """``segment`` cut at each "and" that joins two clauses (``_AND``, ``_CARRIES_ON``, ``_PAIRED``)."""
    halves, start = [], 0
    for m in _AND.finditer(segment):
        before, after = re.findall(r"\w+", segment[: m.start()])[-1:], re.findall(r"\w+", segment[m.end() :])[:1]
        word = before[0].lower() if before else ""
        carries_on = word in _CARRIES_ON and not _TRAVELS_FORWARD.search(segment[start : m.start()])
        if carries_on or (word in _PAIRED and after and after[0].lower() in _PAIRED):
            continue
        halves.append(segment[start : m.start()])
        start = m.end()
    return [*halves, segment[start:]]


@dataclass(frozen=True)
class Track:
    """One of a segment's actions at the same time ("walk while waving"): its words, what they
    read as, and the joints it drives (``tracks.assign_joints``)."""

    text: str
    kind: str | None  # None only where a refusal was overridden (``allow_unknown``)
    side: str | None
    joints: list[str]
    count: int | None = None  # repetitions its words name ("walk while waving twice": the wave's 2)

    def describe(self) -> str:
        """'wave (right, 2 times) on right_arm'."""
        mods = [m for m in (self.side, self.count and f"{self.count} time{'s' if self.count != 1 else ''}") if m]
        return f"{self.kind}{' (' + ', '.join(mods) + ')' if mods else ''} on {_parts(self.joints)}"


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
    tracks: list[Track] = field(default_factory=list)  # actions at the same time ("walk while waving")
    why: str = ""  # the refusal in words, when refused
    direction: str | None = None  # "backward", "in_place", "forward" (kinds that travel), or None
    # a backward travel of a kind the model never drew backwards: its forward draw, played backwards
    played_back: bool = False
    holds: list[str] = field(default_factory=list)  # joints held at rest ("without moving your arms")
    said: str = ""  # the segment as written (``text`` is what the model reads)
    corrections: list[str] = field(default_factory=list)  # misspellings read as words: "'wvae' -> 'wave'"
    negated: list[str] = field(default_factory=list)  # what the words forbid, and how it is done
    ignored: list[str] = field(default_factory=list)  # words nothing here reads ("zombie")
    seconds: float | None = None  # how long the words ask it to last ("for 5 seconds"), if they do
    metres: float | None = None  # how far the words ask it to go ("walk 2 meters"), if they do
    stays: bool = False  # its deepest pose is kept to the end ("squat and hold it": ``KindSpec.holds_deepest``)

    @property
    def refused(self) -> bool:
        return self.kind is None

    @property
    def written(self) -> str:
        """The segment as the user wrote it."""
        return self.said or self.text

    @property
    def shown(self) -> str:
        """``written`` as a line of ``explain`` or a refusal shows it (``LINE`` characters at most)."""
        return _shown(self.written, LINE)

    def joints(self) -> list[str]:
        """The joints this segment moves: its kind's (``kinds.moved_joints``), its tracks', or,
        refused, those its words name (``segments.moved_joints``)."""
        if self.tracks:
            moved = {j for t in self.tracks for j in t.joints}
        elif self.kind is not None:
            moved = set(moved_joints(self.kind, self.side))
        else:
            moved = segments.moved_joints(self.text)
        return [j for j in JOINT_NAMES if j in moved]

    def describe(self) -> str:
        """One line: 'wave (right, 3 times, slow) 97%' or 'refused: ... (nearest: ...)'."""
        if self.refused:
            nearest = f" (nearest known: {', '.join(self.nearest)})" if self.nearest else ""
            return f"{self.shown!r}: refused, {self.why}{nearest}" + self.notes()
        travel = self.direction and self.direction.replace("_", " ") + (", played back" if self.played_back else "")
        held = self.holds and f"{_parts(self.holds)} held at rest"
        if self.tracks:
            also = "".join(f", {m}" for m in (travel, held, self.seconds and f"{self.seconds:g} s") if m)
            at_once = "; ".join(t.describe() for t in self.tracks)
            return f"{self.shown!r}: at the same time {at_once}{also}" + self.notes()
        mods = [
            m
            for m in (
                self.side,
                f"{self.count} time{'s' if self.count != 1 else ''}" if self.count else None,
                self.metres and f"{self.metres:.3g} m",
                self.seconds and f"{self.seconds:.3g} s",
                self.tempo,
                self.size,
                travel,
                held,
                self.stays and "held at its deepest",
            )
            if m
        ]
        line = f"{self.shown!r}: {self.kind}{' (' + ', '.join(mods) + ')' if mods else ''}, {self.confidence:.0%}"
        return line + self.notes()

    def notes(self) -> str:
        """What else became of the words: corrections, what they forbid, what nothing read."""
        notes = [f"read {c}" for c in self.corrections] + [f"forbids {g}" for g in self.negated]
        if self.text != self.written:
            notes.insert(0, f"the model reads {_shown(self.text, LINE)!r}")
        if self.ignored:
            notes.append(f"not understood: {', '.join(repr(w) for w in self.ignored)}")
        return "".join(f"\n    {n}" for n in notes)

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class _Said:
    """A segment's words, read before the classifier: what is left to do, what is forbidden."""

    said: str  # as written
    text: str  # spelling corrected, as the imperative
    rest: str  # what is left to do once the forbidden is taken out ("" where nothing is)
    classified: str  # what the classifier reads
    said_as: str  # what the model reads: what is left to do, in the captions' words
    corrections: tuple[Correction, ...]
    negations: list[Negation]
    beyond: Beyond | None  # a phrase this body cannot do
    ignored: list[str]
    length: tuple[str, float] | None  # the words that ask how long, and the seconds


class Interpreter:
    """The classifier and the word rules over a text encoder."""

    def __init__(self, encoder, path=None, backward_kinds: Iterable[str] = ()) -> None:
        """``backward_kinds``: the kinds the model learned to draw travelling backwards (its
        checkpoint's ``backward_kinds``); "walk backwards" goes to the model as written for
        those, and as the forward action played backwards for any other."""
        from .classifier import KindClassifier

        self.encoder = encoder
        self.classifier, self.info = KindClassifier.load(path, encoder)
        self.kinds = KINDS
        self.backward_kinds = frozenset(backward_kinds)
        self._known: frozenset[str] | None = None

    def read(self, texts: list[str]) -> list[Reading]:
        """One reading per segment text; a segment of actions at the same time gets ``tracks``."""
        from .tracks import split_tracks

        out: list[Reading | None] = []
        for text, parts in zip(texts, [split_tracks(t) for t in texts], strict=True):
            out.append(_at_once(text, self._read(parts)) if len(parts) > 1 else None)
        plain = [t for t, r in zip(texts, out, strict=False) if r is None]
        readings = iter(self._read(plain))
        return [r if r is not None else next(readings) for r in out]

    def _read(self, texts: list[str]) -> list[Reading]:
        from .classifier import REFUSE_AT

        if not texts:
            return []
        said = [self._words(t) for t in texts]
        # the classifier reads what is left to do; a prompt that only forbids ("don't move") is read
        # whole, so that standing still is told from a refused "do not wave"
        pooled = np.stack([e.pooled for e in self.encoder.encode([w.classified for w in said])])
        probs = self.classifier.probabilities(pooled)
        n = len(self.classifier.kinds)
        out = []
        for w, p in zip(said, probs, strict=True):
            order = np.argsort(-p[:n])
            nearest = [self.classifier.kinds[i] for i in order[:NEAREST]]
            refusal = float(p[n:].sum())
            reason = self.classifier.labels[n + int(np.argmax(p[n:]))] if refusal > REFUSE_AT else None
            kind = None if reason else nearest[0]
            reading = Reading(
                w.said_as,
                kind,
                refusal if reason else float(p[order[0]]),
                nearest=nearest,
                said=w.said,
                corrections=[str(c) for c in w.corrections],
                negated=[g.describe() for g in w.negations],
                ignored=w.ignored,
                seconds=w.length[1] if w.length else None,
            )
            out.append(self._refuse(reading, w, reason) or self._modify(reading, w))
        return out

    def _words(self, text: str) -> _Said:
        from . import wording
        from .beyond import beyond
        from .negation import negations
        from .segments import FILLER

        w = wording.read(text, self._known_words())
        # how long is said of the whole segment, and is no part of the action's words
        length = words.length(w.text)
        w = replace(w, text=words.without_length(w.text)) if length else w
        rest, negs = negations(w.text)
        if negs:  # "okay, don't do anything": what is left is only an address or politeness
            rest = ", ".join(p for p in re.split(r"\s*,\s*", rest) if p and not FILLER.match(p))
        # a distance names no kind either ("walk back 2 meters" read as a toe touch with it)
        # ... nor an end left open ("wave until I say stop" read as standing still), nor an angle
        said = rest if negs and rest else w.text
        classified = wording.renamed(words.without_angle(words.without_open_end(words.without_distance(said))))
        vocab = wording.read_words()
        # whole words of three letters or more ("i'd" is no word to name) of what is left to do: a
        # forbidden phrase is accounted for whole, its "but" and "without" included; a form of a
        # template verb is that verb ("jogging": jog)
        found = re.findall(r"(?<!')\b[a-z]{3,}\b(?!')", rest.lower())
        ignored = [_shown(t) for t in found if t not in vocab and wording.verb_of(t) is None]
        # a manner nothing here reads is no action's word either ("wave your arms frantically" read
        # as a hug): the kind is read without it, and it is named
        manner = [t for t in ignored if t.endswith("ly")]
        if manner:
            classified = re.sub(rf"\s*\b(?:{'|'.join(map(re.escape, manner))})\b", "", classified, flags=re.I).strip()
        said_as = wording.renamed(rest or w.text)
        return _Said(text, w.text, rest, classified, said_as, w.corrections, negs, beyond(w.text), ignored, length)

    def _known_words(self) -> frozenset[str]:
        """The text encoder's whole words: real words, never corrected as misspellings."""
        if self._known is None:
            self._known = frozenset(w for w in self.encoder.vocabulary() if w.isalpha())
        return self._known

    def _refuse(self, r: Reading, w: _Said, reason: str | None) -> Reading | None:
        """``r`` refused where its words ask what this body cannot do or name nothing it knows,
        with the reason naming the phrase; None where it is not refused."""

        def refused(key: str, why: str) -> Reading:  # a rule is sure; the classifier as sure as it is
            return _refused(r, key, why, r.confidence if key == reason else 1.0)

        if w.beyond is not None and reason in _GUESSED_OVER_A_RULE:
            return refused(w.beyond.key, f"{w.beyond.phrase!r}: {w.beyond.why}")
        if w.negations and not w.rest and (reason is not None or r.kind != "idle"):
            phrases = ", ".join(repr(g.phrase) for g in w.negations)
            return refused(ONLY_FORBIDS, f"the words only say what not to do ({phrases}): nothing is asked to move")
        unknown = ", ".join(repr(t) for t in w.ignored)
        if reason is not None:
            if w.ignored:  # a reason read beside words not understood is a guess at them
                return refused(reason, f"did not understand {unknown}")
            return refused(reason, REASONS[reason])
        understood = set(re.findall(r"\b[a-z]{3,}\b", (w.rest or w.text).lower())) - set(w.ignored) - _FUNCTION_WORDS
        if w.ignored and r.confidence < (UNSURE if understood else UNREAD):
            # the words not understood are likelier what was asked than a kind read at a guess
            # ("a person hula hoops": a bicep curl at 43%); the encoder knows words the rules do
            # not ("do the breaststroke" is a swim at 99%)
            return _refused(r, "not_an_action", f"did not understand {unknown}", 1.0 - r.confidence)
        return None

    def _modify(self, r: Reading, w: _Said) -> Reading:
        """``r`` with the side, count, tempo, size, direction and holds its words name, or
        refused where one of them is more than this body or this kind can do."""
        # one method: what is read first decides what comes after (the side decides the joints a
        # hold may not clash with, and the text the model reads), so they are read in one order
        from ..kinds import needed_joints, spec

        assert r.kind is not None
        # a kind done both ways is its one-sided kind where the words name one side ("twist to the
        # right": a turn), and that kind is it where they name both ("turn left, then right")
        text = w.rest or w.text
        named = len(words.sides_named(text))
        kind = spec(r.kind).one_side if named == 1 else BOTH_WAYS.get(r.kind) if named == 2 else None
        r = replace(r, kind=kind or r.kind)
        assert r.kind is not None
        k = spec(r.kind)
        # the side, count, tempo and size of what is done, not of what is forbidden ("raise your left
        # arm but not your right", "jump but not too high", "walk without hurrying"); the way of the whole
        tempo = words.tempo(text)
        direction = words.direction(w.text) if k.travels else None
        far, seconds, too_long = _how_long(k, w, text, tempo, direction, r.seconds)
        if too_long:
            return _refused(r, LENGTH, too_long)

        # an action of one arm may be done by both (``modifiers``: the right arm's draw mirrored), so
        # its words read "both" as a raise's do: "with both hands", and "your hands" with no side named
        one_arm = k.part == "arm" and k.sides != (None,)
        side = words.side(text, (*k.sides, "both") if one_arm and "both" not in k.sides else k.sides)
        free = _the_free_arm(w.negations) if side is None and one_arm else None
        side = free or side  # "wave but not with your right hand": the other hand
        support = words.support_side(text) if k.stands_on_side else None
        if support is not None:
            side = support[0]
        if words.both(text) and side != "both" and k.sides != (None,):
            # a kick, a step, a lunge: one leg moves while the other holds the body
            return _refused(r, BOTH, f"'both' for {r.kind}: it is done with one leg while the other holds the body")
        count = words.count(text) if k.counts else None
        if count is not None and count > max(k.counts) * MAX_SEGMENTS:
            most = max(k.counts)
            why = f"{count} repetitions of {r.kind}: at most {most * MAX_SEGMENTS} fit one prompt "
            why += f"({MAX_SEGMENTS} segments of {most})"
            return _refused(r, TOO_MANY, why)
        # "squat", "do a squat": one; "do some squats" and "jump for ten seconds" the library's default
        singular = count is None and bool(k.counts) and k.default_count[0] == 1
        singular = singular and not words.several(text) and not w.length
        if singular:
            count = 1
        if not k.travels and (back := words.travel_back(text)):
            return _refused(
                r,
                ON_THE_SPOT,
                f"{back!r}: {r.kind.replace('_', ' ')} is done on the spot; walking, running, stepping "
                "and jumping travel backwards",
            )
        held = sorted({j for g in w.negations if g.part for j in BODY_PARTS[g.part]})
        # standing still holds every joint at rest already: a hold asks nothing more of it
        needs = set(needed_joints(r.kind, side)) if r.kind != "idle" else set()
        clash = [g for g in w.negations if g.part and set(BODY_PARTS[g.part]) & needs]
        if clash:
            part = (clash[0].part or "").replace("_", " ")
            return _refused(r, HELD, f"{r.kind} needs the {part}, which {clash[0].phrase!r} holds still")
        unsaid = _unsaid(k, text, side, named)
        text = words.without_return(r.text) if k.travels else r.text
        text = words.without_distance(text) if far else text
        stays = words.stays(text)
        if stays and k.holds_deepest:  # the model learnt no holds: the draw is cut at its deepest
            text = words.without_stays(text)
        elif stays and k.default_count[1] > 1:  # "wave and hold it": an action that repeats has no pose to keep
            unsaid.append(stays)
        if singular and k.default_count[1] > 1:
            # the model learnt "punch" without a number as the library's one or two: the one is
            # said in the captions' words
            text = f"{text.rstrip(' ?!.')} once"
        played_back = direction == "backward" and r.kind not in self.backward_kinds
        if played_back:  # the forward action is drawn and played backwards (``modifiers``)
            text = words.without_direction(text)
        if k.mirrored(side):
            text = words.one_arm(text)
        if free:
            text = words.on_the_side(text, free)
        if support is not None and support[1]:  # its captions name the leg it stands on, not the lifted one
            text = f"stand on your {side} leg and raise the other knee"
        return replace(
            r,
            text=text,
            side=side,
            count=count,
            tempo=tempo,
            size=words.size(text),
            direction=direction if direction or not far else "forward",
            seconds=seconds,
            metres=far[1] if far else None,
            played_back=played_back,
            holds=[j for j in JOINT_NAMES if j in held],
            stays=bool(stays) and k.holds_deepest,
            ignored=[*r.ignored, *(u for u in unsaid if u)],
        )

    def second_actions(self, segments: list[str]) -> tuple[list[str], dict[str, Reading]]:
        """The segments with a second action joined by a plain "and" made explicit, so that it is
        never dropped: "crouch and jump" (both need the legs) becomes two segments, one after the
        other; "clap and jump" (arms and legs) actions at the same time; "jump and spin in the air"
        a segment of its own, which is then refused by name. Both halves must each name an action
        with confidence (``SECOND_ACTION``), and a half that only says how the body stays ("and
        wait", "and hold") is no second action. Also the readings it made on the way of the
        segments it returns (the halves, or the whole), so that none is read again; a segment whose
        other half is no action has the action's (``_one_action``): "wave and wait" is the wave,
        "walk to the door and knock" the walk, with 'knock' named as not understood."""
        from .segments import resolve_ellipsis, resolve_pronouns
        from .tracks import split_tracks

        pairs = {
            i: halves
            for i, s in enumerate(segments)
            if len(split_tracks(s)) == 1 and len(halves := _and_halves(s)) == 2
        }
        # each half as read on its own: "raise your left arm and lower it" lowers the left arm
        # and the limb said alone in the second ("... and your left hand once"); a way or a pace
        # alone after "and" is of the action ("gently and slowly")
        said = {
            i: resolve_pronouns(resolve_ellipsis(_sharing_the_object(halves), limbs_only=True))
            for i, halves in pairs.items()
        }
        readings = iter(self._read([t for i, halves in said.items() for t in (*halves, segments[i])]))
        out: list[str] = []
        # the readings made here of the segments returned, so that no segment is read again
        resolved: dict[str, Reading] = {}
        for i, segment in enumerate(segments):
            if i not in pairs:
                out.append(segment)
                continue
            a, b, whole = next(readings), next(readings), next(readings)
            texts, read = self._pair(segment, pairs[i], said[i], (a, b), whole)
            out.extend(texts)
            resolved.update(zip(texts, read, strict=False))  # none for a segment of two tracks, read later
        return out, resolved

    def _pair(
        self, segment: str, halves: list[str], said: list[str], read: tuple[Reading, Reading], whole: Reading
    ) -> tuple[list[str], list[Reading]]:
        """What "A and B" (``segment``, cut into ``halves``, each ``said`` with its pronouns resolved
        and ``read``; ``whole`` read whole) becomes: its segments and their readings, or one segment
        of two actions at the same time, with no reading yet (``read`` gives it its tracks)."""
        from ..kinds import needed_joints
        from .beyond import KEYS
        from .segments import AIRBORNE, BENT, HOLD_POSE, LANDING, ends_the_bend, forbids_only

        (first, second), (a, b) = halves, read
        across = whole.refused and whole.reason in KEYS
        if across and not any(r.refused and r.reason == whole.reason for r in (a, b)):
            return [segment], [whole]  # a phrase this body cannot do, across the "and" ("turn and walk back")
        if LANDING.match(second.strip()) and AIRBORNE.search(first):  # "jump and land": the jump
            return [said[0]], [replace(a, said=whole.written)]
        if (
            forbids_only(first)
            or forbids_only(second)
            or (ends_the_bend(second) and BENT.search(first))
            or HOLD_POSE.match(words.without_length(second).strip())
        ):
            # a hold, the way back up from a bend ("squat down and stand back up"), or the pose
            # held at the end ("raise your arms and hold them there", "bow and hold it for 3 seconds")
            return [segment], [whole]
        # a half refused for a body part this robot lacks, not one that only says what the hand
        # holds ("hold the mug in your hand and drink") or names nothing
        named = [
            r.refused and r.reason not in ("not_an_action", "hands") and r.confidence >= SECOND_ACTION for r in (a, b)
        ]
        if any(named) and not all(r.refused for r in (a, b)):
            return said, [a, b]  # the refused half is refused by name
        if gesture := _raised_for(a, b):
            return [gesture], [replace(self._read([gesture])[0], said=whole.written)]
        if a.kind is not None and a.kind == b.kind and (twice := self._one_kind_twice(said, (a, b), whole)):
            return twice
        if one := _one_action(a, b, first, second, whole):
            return [segment], [one]
        if _GOES_TO.search(first) and a.kind in KINDS and KINDS[a.kind].travels and _an_action(b):
            # "walk up to the box and push it": the way there comes first, whatever it goes to
            return said, [a, b]
        if a.kind != b.kind and all(_an_action(r) or _confirmed(r, whole) or _surer(r, whole) for r in (a, b)):
            assert a.kind is not None and b.kind is not None
            shared = set(needed_joints(a.kind, a.side)) & set(needed_joints(b.kind, b.side))
            if shared and all(_an_action(r) for r in (a, b)):
                return said, [a, b]
            if not shared:
                return [f"{segment} at the same time"], []
            # a guess on the same joints may be the one action told in two ("hold up your hand and sway it")
        if whole.refused and not across and all(r.kind in KINDS and not r.refused for r in (a, b)):
            # read whole as what this body lacks, though each half reads as what it has ("lift your
            # arms up and stretch" was refused for abduction): the halves, in turn
            return said, [a, b]
        return [segment], [_naming_the_rest(whole, (a, b), (first, second))]

    def _one_kind_twice(
        self, said: list[str], read: tuple[Reading, Reading], whole: Reading
    ) -> tuple[list[str], list[Reading]] | None:
        """ "A and B" of one kind (``said``, ``read``), as segments and readings: both arms at once
        ("raise your right arm and your left arm"), each side in turn ("wave your right hand twice
        and your left hand once"), or one way, then the other ("take two steps forward and one step
        back" was two steps back); None where it is one action told in two."""
        a, b = read
        assert a.kind is not None
        limbs = all(_SIDE_LIMB.search(t) for t in said)  # each half names its arm or hand, not a way
        if limbs and {a.side, b.side} == {"left", "right"}:
            if "both" in KINDS[a.kind].sides and a.count == b.count:
                together = _SIDE_LIMB.sub(r"both \1s", said[0], count=1)
                return [together], [replace(self._read([together])[0], said=whole.written)]
            return said, [a, b]
        if a.direction and b.direction and a.direction != b.direction:
            return said, [a, b]
        return None

    def check(self, texts: list[str]) -> list[Reading]:
        """``read``, raising ``UnknownActionError`` for the first refused text."""
        return Plan(" ".join(texts), self.read(texts)).check().readings


@dataclass(frozen=True)
class Plan:
    """A prompt read once (``TextMotionModel.plan``): one reading per segment, what ``explain``
    prints and what ``generate`` draws from, so the words are not read again on the way."""

    text: str
    readings: list[Reading]

    def check(self) -> Plan:
        """The plan, or ``UnknownActionError`` for its first refused segment."""
        for r in self.readings:
            if r.refused:
                nearest = f"; nearest actions it knows: {', '.join(r.nearest)}" if r.nearest else ""
                why = r.why.removeprefix(f"{r.shown!r}: ")  # a rule's reason names the phrase: once is enough
                raise UnknownActionError(
                    f"cannot do {r.shown!r}: {why}{nearest} (--force / allow_unknown=True generates anyway)",
                    r.nearest,
                    r.reason,
                )
        return self


def back_up(readings: list[Reading]) -> list[Reading]:
    """A sequence's readings with a stand-up that follows an action ending on its feet joined to
    that action: after a bow or a toe touch the body stands again by the action's own end ("touch
    your toes, then stand back up" is the toe touch, as "squat down and stand back up" is one
    squat), where a stand-up's draws start seated."""
    out: list[Reading] = []
    seated = False  # since a sit-down, until a stand-up ("sit down, then wave, then stand up")
    for r in readings:
        starts_seated = r.kind is not None and KINDS[r.kind].seated == "starts" and not r.tracks
        if starts_seated and out and out[-1].kind is not None and not seated:
            out[-1] = replace(out[-1], said=f"{out[-1].written}, then {r.written}")
            continue
        if r.kind is not None:
            seated = KINDS[r.kind].seated == "ends" or (seated and KINDS[r.kind].seated != "starts")
        out.append(r)
    return out


def _on_one_arm(r: Reading) -> Reading:
    """A part at the same time of an action of one arm whose words name no arm, done by the right
    arm (the joints ``kinds.needed_joints`` gives it), and said so to the model: a draw of "wave"
    alone waves either arm, and the other part's draw drives the left ("sit down and wave")."""
    if r.kind is None or r.side is not None or KINDS[r.kind].part != "arm" or "right" not in KINDS[r.kind].sides:
        return r
    return replace(r, side="right", text=words.on_the_side(r.text, "right"))


def _unsaid(k: KindSpec, text: str, side: str | None, named: int) -> list[str | None]:
    """The words ``text`` asks of kind ``k`` that its motion does not do, to be named: "march
    forward" is done on the spot, so the word is not in the motion, and said so; so is a count for
    a kind that is not counted ("walk three steps", "stand still twice"), one leg asked of a kind
    the library does on two ("hop on one foot": a jump), one limb of a kind done with both or with
    no side ("clap with your right hand", "bow to the left"; ``named``: how many sides the words
    name), both arms of a kind that moves none ("nod with both hands"), the way back of a kick
    ("kick backwards": the library's legs kick and lunge forward) and a distance of a kind that
    keeps to the spot ("run 5 meters"), a speed, which the model has no word for but its tempo
    ("walk at 0.5 m/s"), an end left open ("until I say stop"): a motion has its length, a
    count that is no whole number ("jump 1.5 times") and an angle ("raise your arm by 30
    degrees"), which an action script sets. None where a rule finds nothing."""
    unsaid = [] if k.travels else [words.travel_ahead(text)]
    unsaid += [words.both_arms(text)] if not set(BODY_PARTS["arms"]) & set(moved_joints(k.name, side)) else []
    unsaid += [words.backwards(text)] if k.part == "legs" and not k.travels else []
    unsaid += [] if k.counts else [words.count_phrase(text)]
    unsaid += [] if k.infeasible == ONE_FOOT else [words.one_leg(text)]
    one_side = words.side_phrase(text) if named == 1 else None  # "left and right": both ways
    unsaid += [] if "left" in k.sides else [words.with_side(text) or one_side]
    unsaid += [] if k.pace else [(words.distance(text) or ("",))[0]]
    return [*unsaid, words.speed(text), words.open_ended(text), words.fraction_count(text), words.angle(text)]


def _the_free_arm(negations: list) -> str | None:
    """The side of the one arm the words do not hold ("but not with your right hand": left), or None."""
    held = {g.part for g in negations} & {"left_arm", "right_arm"}
    return words.OTHER_SIDE[held.pop().removesuffix("_arm")] if len(held) == 1 else None


def _at_once(text: str, sub: list[Reading]) -> Reading:
    """The reading of ``text``, a segment of actions at the same time read part by part (``sub``):
    each a ``Track`` on the joints it is given (``tracks.assign_joints``), or the segment refused
    for its first refused part or for two parts that need the same joints."""
    from .tracks import TrackConflict, assign_joints

    # "wave while standing still": a track that only says how the body stands is no action; nor is
    # standing on the foot a one-foot action stands on ("kick with your right leg while standing
    # on your left foot")
    acting = [r for r in sub if r.kind != "idle" and not _stands_for(r, sub)]
    if acting and len(acting) < len(sub):
        sub = acting
        if len(sub) == 1:
            return replace(sub[0], said=text)
    refused = next((r for r in sub if r.refused), None)
    if refused is not None:
        why = f"{refused.text!r}: {refused.why}"
        return Reading(text, None, refused.confidence, reason=refused.reason, nearest=refused.nearest, why=why)
    sub = [_on_one_arm(r) for r in sub]
    for r in sub:  # a track is one segment: its count cannot go on in another
        if r.kind is not None and r.count is not None and r.count > max(KINDS[r.kind].counts, default=r.count):
            most = max(KINDS[r.kind].counts)
            why = f"{r.written!r}: {_too_many(r.kind, r.count, most, 'one segment')}"
            return Reading(text, None, 1.0, reason=TOO_MANY, nearest=r.nearest, why=why)
    try:
        joints = assign_joints([(r.text, r.kind, r.side) for r in sub if r.kind is not None])
    except TrackConflict as e:
        return Reading(text, None, 1.0, reason=CONFLICT, why=str(e))
    first = sub[0]
    return Reading(
        text,
        first.kind,
        min(r.confidence for r in sub),
        side=first.side,
        count=first.count,
        tempo=first.tempo,
        size=first.size,
        nearest=first.nearest,
        direction=next((r.direction for r in sub if r.direction), None),
        played_back=next((r.played_back for r in sub if r.direction), False),
        holds=[j for j in JOINT_NAMES if any(j in r.holds for r in sub)],
        said=text,
        corrections=[c for r in sub for c in r.corrections],
        negated=[g for r in sub for g in r.negated],
        ignored=[w for r in sub for w in r.ignored],
        seconds=max((r.seconds for r in sub if r.seconds), default=None),
        tracks=[Track(r.text, r.kind, r.side, j, r.count) for r, j in zip(sub, joints, strict=True)],
    )


def _how_long(
    k: KindSpec, w: _Said, text: str, tempo: str | None, direction: str | None, seconds: float | None
) -> tuple[tuple[str, float] | None, float | None, str | None]:
    """The distance the words ask of kind ``k`` (the phrase, metres), the seconds the segment
    lasts (the length said, or the distance at the kind's pace, by its tempo or way: "walk 2
    meters" is 8 s of walking), and why that is refused where it is beyond a prompt (None where
    it is not)."""
    far = words.distance(text) if k.pace else None
    pace = k.pace.get(tempo or ("backward" if direction == "backward" else None), k.pace.get(None))
    seconds = far[1] / pace if far and pace else seconds
    if seconds is None or MIN_DURATION <= seconds <= MAX_TOTAL:
        return far, seconds, None
    asked = far[0] if far else w.length[0] if w.length else ""
    took = f" ({seconds:.1f} s at {pace:g} m/s)" if far else ""
    return far, seconds, f"{asked!r}{took}: a prompt lasts {MIN_DURATION:g} to {MAX_TOTAL:g} s"


def _too_many(kind: str, count: int, most: int, where: str) -> str:
    """Why ``count`` repetitions of ``kind`` are refused: at most ``most`` fit ``where``."""
    return (
        f"{count} repetitions of {kind}: at most {most} fit {where}; ask for them in parts "
        f'("{kind.replace("_", " ")} {most} times, then ...")'
    )


def in_parts(readings: list[Reading]) -> list[Reading]:
    """The readings with a count beyond what one segment holds done in consecutive segments, as
    evenly as they go ("squat 10 times": five squats, then five more; the model learnt at most
    five in a clip), each said to the model in the captions' words; refused where the prompt
    would then take more than ``MAX_SEGMENTS``."""
    from .plain import plain_text

    out: list[Reading] = []
    for r in readings:
        n = _parts_for(r)
        if n == 1:
            out.append(r)
            continue
        for i in range(n):
            part = replace(r, said=f"{r.written} ({i + 1} of {n})")
            if r.count is not None:
                part = replace(part, count=r.count // n + (i < r.count % n))
                part = replace(part, text=plain_text(part) or part.text)
            if r.seconds is not None:  # "march in place for 20 seconds", "walk 5 meters"
                metres = None if r.metres is None else r.metres / n
                part = replace(part, seconds=r.seconds / n, metres=metres)
            out.append(part)
    if len(out) <= MAX_SEGMENTS:
        return out
    return [_refused(r, TOO_MANY, _beyond_one(r)) if _parts_for(r) > 1 else r for r in readings]


def _parts_for(r: Reading) -> int:
    """The consecutive segments ``r``'s count and length take (``in_parts``): 1 where one holds
    them; a segment of actions at the same time is one."""
    if r.kind is None or r.tracks:
        return 1
    most = max(KINDS[r.kind].counts, default=0)
    by_count = -(-r.count // most) if r.count and most else 1
    return max(by_count, -int(-(r.seconds or 0) // MAX_DURATION), 1)


def _beyond_one(r: Reading) -> str:
    """Why ``r`` is refused in a prompt too long to go on in parts."""
    assert r.kind is not None
    most = max(KINDS[r.kind].counts, default=0)
    if r.count and most and r.count > most:
        return _too_many(r.kind, r.count, most, "one segment of a longer prompt")
    return f"{r.seconds:g} s: one segment of a longer prompt lasts at most {MAX_DURATION:g} s"


def _refused(r: Reading, reason: str, why: str, confidence: float = 1.0) -> Reading:
    """``r`` refused for ``reason`` (``why`` in words)."""
    return replace(r, kind=None, reason=reason, why=why, confidence=confidence)


def _stands_for(r: Reading, others: list[Reading]) -> bool:
    """Whether ``r`` (a balance on one foot) is only the stance of a one-foot action among
    ``others`` done with the other leg (or a leg the words do not name)."""
    if r.kind != "balance":
        return False
    other = words.OTHER_SIDE.get(r.side or "")
    return any(
        o is not r
        and o.kind in KINDS
        and KINDS[o.kind].infeasible == ONE_FOOT
        and o.kind != "balance"
        and (o.side is None or r.side is None or o.side == other)
        for o in others
    )


def _shown(words: str, most: int = 40) -> str:
    """Words as a message names them: a 10 000-letter word is not echoed whole."""
    return words if len(words) <= most else f"{words[:most]}... ({len(words)} characters)"


def _sure(r: Reading) -> bool:
    return r.confidence >= SECOND_ACTION


def _one_action(a: Reading, b: Reading, first: str, second: str, whole: Reading) -> Reading | None:
    """The reading of "A and B" where one half is an action and the other only says how the body
    stays or surely names nothing this body does; None where it stays as read whole (``whole``).

    "wave and wait" reads whole as standing still: it is the wave, the wait its end ("fold your arms
    and wait" reads whole as the folding already; "stand up and wait" is standing). "walk to the
    door and knock" is the walk, with 'knock' named as not understood."""
    from .segments import FILLER

    for action, other, said in ((a, b, second.strip()), (b, a, first.strip())):
        if not _an_action(action):
            continue
        done = whole if whole.kind == action.kind else replace(action, said=whole.written)
        if other.kind == "idle" and _sure(other):
            stood = whole.kind == "idle" and action.kind != "stand_up"
            return done if stood else None
        if other.reason == "not_an_action" and _sure(other) and not FILLER.match(said):
            return _naming(done, said)
    return None


def _naming_the_rest(whole: Reading, read: tuple[Reading, Reading], halves: tuple[str, str]) -> Reading:
    """Where "A and B" reads whole as one half's action, the other half named as not understood where it
    is no part of that action: refused, or a guess on other joints ("walk and say hello" is the walk
    with 'say hello' named, where "hold up your hand and sway it" is one wave)."""
    from ..kinds import needed_joints
    from .segments import FILLER

    if whole.kind not in KINDS:
        return whole
    kept = set(needed_joints(whole.kind, whole.side))
    for r, other, said in ((read[0], read[1], halves[1]), (read[1], read[0], halves[0])):
        if r.kind != whole.kind or other.kind == whole.kind or FILLER.match(said.strip()):
            continue
        if other.kind not in KINDS or not kept & set(needed_joints(other.kind, other.side)):
            return _naming(whole, said.strip())
    return whole


def _naming(r: Reading, phrase: str) -> Reading:
    """``r`` with ``phrase`` among the words it names as not understood, once."""
    return replace(r, ignored=list(dict.fromkeys([*r.ignored, phrase])))


def _raised_for(a: Reading, b: Reading) -> str | None:
    """The words of "raise your left hand and wave" as the one gesture they ask for ("wave with
    your left hand"): an arm raised on a side the words name, then a gesture that lifts its arm
    (``KindSpec.lifts_arm``) and names no side of its own; None for any other pair."""
    if a.kind != "raise" or a.side is None or not _sure(a) or not _sure(b) or b.side is not None:
        return None
    if b.kind not in KINDS or not KINDS[b.kind].lifts_arm:
        return None
    return f"{b.text} with {'both hands' if a.side == 'both' else f'your {a.side} hand'}"


def _an_action(r: Reading) -> bool:
    """Whether a half of "A and B" names an action of its own: not a way of standing ("and wait")."""
    return r.kind not in (None, "idle") and _sure(r)


def _surer(half: Reading, whole: Reading) -> bool:
    """Whether a half read at a near-sure guess (``HALF_SURE``) reads surer than "A and B" read whole
    does: "crouch down and look around" is a turn at 70% whole, its halves a squat at 100% and a
    look around at 95%, so the whole is no one action the halves tell in two."""
    return half.kind not in (None, "idle") and half.confidence >= HALF_SURE and half.confidence > whole.confidence


def _confirmed(half: Reading, whole: Reading) -> bool:
    """Whether a half read at a guess names the action that "A and B" surely reads as whole: "stand
    up and stretch" is a stretch whole and "stretch" alone one at 76%; the stand, on other joints,
    is then a second action, not a part of the stretch."""
    return half.kind not in (None, "idle") and half.kind == whole.kind and _sure(whole)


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
