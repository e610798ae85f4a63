"""What a prompt forbids: "do not wave", "no jumping", "stop waving", "X without moving your
arms", "X but keep your head still", "X instead of Y".

A forbidden action is not performed; a forbidden movement of a body part ("without moving your
arms", "keep your head still", "don't move your legs") is a hold: those joints stay at rest while
the rest of the prompt is done. ``negations`` returns the words left to do and what was forbidden,
each with the phrase as written, so that ``explain`` can say where every word went.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from ..words import COUNT_NOUNS

# the words for a body part a hold keeps at rest, as ``robot.BODY_PARTS`` keys
PARTS = {
    "left arm": "left_arm",
    "left hand": "left_arm",
    "right arm": "right_arm",
    "right hand": "right_arm",
    "arms": "arms",
    "arm": "arms",
    "hands": "arms",
    "hand": "arms",
    "head": "head",
    "neck": "head",
    "legs": "legs",
    "leg": "legs",
    "feet": "legs",
    "knees": "legs",
    "waist": "waist",
    "torso": "waist",
    "hips": "waist",
    "upper body": "waist",
    "back": "waist",
    "shoulders": "arms",
}
_PART = r"(?:your |the |his |her |their )?(?P<part>" + "|".join(sorted(PARTS, key=len, reverse=True)) + r")\b"
# verbs that, negated with a body part, forbid moving it ("without swinging your arms")
_MOVE = r"(?:mov|us|swing|bend|lift|rais|turn|tilt|bob|flex|shak|wav|bring|put)\w*"
# where a forbidden phrase ends: a clause boundary, or the words of how often or how fast the
# rest is done ("bounce without leaving the floor 4 times gently")
_END = (
    r"(?=\s*(?:[,;.!?]|\bjust\b|\bbut\b|\bonly\b|\binstead\b|\band\b|\bwhile\b|\bas you\b|$|"
    # ... but "not too fast" forbids the pace
    r"\b(?:\w+|a couple of) times\b|(?<!\btoo )(?<!\bso )(?<!\bvery )\b(?:once|twice|thrice|slowly|quickly|gently|"
    r"rapidly|fast)\b))"
)
PATTERNS = (
    # "but keep your head still", "keeping your legs straight"
    re.compile(
        r"(?:\b(?:but|and|while)\s+)?\b(?:keep|keeping|hold|holding)\s+" + _PART + r"\s+"
        r"(?:perfectly |completely |totally )?(?:still|steady|at rest|in place|fixed|motionless|"
        # "hold your arms straight out in front" is no hold but an action: a point
        r"straight(?! (?:out|up|ahead|forward|in front|above))|down|at your sides?|relaxed|planted|flat|"
        r"on the (?:ground|floor))\b",
        re.I,
    ),
    # "without moving your arms", "without jumping", "instead of waving", "rather than walk"
    re.compile(r"\b(?:without|instead of|rather than)\s+(?P<what>[^,;.!]+?)" + _END, re.I),
    # "do not wave", "don't move your arms", "never jump", "not your head"
    re.compile(
        # ... but "never stop waving", "don't stop" ask to keep on: no negation
        r"(?:^|(?<=[,;])|\b(?:but|and|then|please|just|while)\b)\s*(?:do not|don't|dont|never|no need to|not|avoid)\s+"
        r"(?!stop\w*\s+\w+ing\b)(?P<what>[^,;.!]+?)" + _END,
        re.I,
    ),
    # "stop waving": the action not done ("never stop waving" keeps on)
    re.compile(r"(?:^|(?<=[,;])|\b(?:but|and|then|now)\b)\s*stop\s+(?P<what>\w+ing\b[^,;.!]*?)" + _END, re.I),
    # "jump 0 times": the action not done
    re.compile(r"\b(?P<what>[a-z]+)(?: \w+)?? (?:0|zero|no) times\b", re.I),
    # "no jumping", "no arms", "no squats", "zero jumps"
    re.compile(rf"\b(?:no|zero)\s+(?:more\s+)?(?P<what>\w+ing|arms|hands|legs|head|(?:{COUNT_NOUNS}))\b", re.I),
)
_LEFTOVER = re.compile(
    r"^(?:[\s,;.!]|\b(?:just|only|but|instead|and|then|please|simply|while(?: you(?: are)?)?|as you)\b)+"
    r"|(?:[\s,;]|\b(?:and|but|while)\b)+$",
    re.I,
)


@dataclass(frozen=True)
class Negation:
    """One thing the words forbid."""

    phrase: str  # as written: "do not wave", "without moving your arms"
    part: str | None  # the ``robot.BODY_PARTS`` part held at rest, or None: an action not done

    def describe(self) -> str:
        done = f"{self.part.replace('_', ' ')} held at rest" if self.part else "not done"
        return f"{self.phrase!r}: {done}"


def _part_of(what: str) -> str | None:
    """The body part a forbidden movement names ("moving your arms" -> arms, "with your right
    hand" -> right_arm), or None."""
    m = re.match(rf"^(?:{_MOVE}\s+|(?:with|using)\s+)?{_PART}\s*$", what.strip(), re.I) or re.match(
        rf"^{_MOVE}\s+{_PART}", what.strip(), re.I
    )
    return PARTS[m.group("part").lower()] if m else None


def negations(text: str) -> tuple[str, list[Negation]]:
    """(the words left to do, what they forbid): "don't move your arms, just nod" -> ("nod",
    [arms held]); "do not wave" -> ("", [wave not done])."""
    found: list[Negation] = []
    rest = text
    for pattern in PATTERNS:
        for m in list(pattern.finditer(rest)):
            if "part" in m.groupdict() and m.group("part") and "what" not in m.groupdict():
                found.append(Negation(m.group(0).strip(), PARTS[m.group("part").lower()]))
            else:
                found.append(Negation(m.group(0).strip(), _part_of(m.group("what"))))
        rest = pattern.sub(" ", rest)
    rest = re.sub(r"\s+", " ", rest)
    rest = re.sub(r"\s*,(?:\s*,)+", ",", rest)
    return _LEFTOVER.sub("", rest.strip()).strip(), found
