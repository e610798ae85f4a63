"""Phrases that ask for what this body lacks, found by rule: travel that turns or goes sideways,
spins, leaning sideways or back, kneeling, crawling, lying or sitting on the floor, looking over a
shoulder, an arm out to the side, hips circled, crossed legs, hops on one foot, standing on the
heels, and ground that is not flat (stairs, slopes, ladders). Their words are few and fixed ("in a
circle", "sideways", "spin", "kneel", "stairs"), so a rule names the very phrase in the refusal,
where the classifier would only name a reason.

A forward lean is a bow (``wording.RENAMES``); a sideways lean needs a roll joint the waist and
hips do not have; the library has no backward lean.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from .. import words
from .negatives import REASONS

_TRAVEL = words.verbs(words.ON_FOOT, words.GOING, ("shuffle", "dance"))
RULES: tuple[tuple[str, re.Pattern[str]], ...] = (
    (
        "turning travel",
        re.compile(
            rf"\b{_TRAVEL}(?: \w+)?? (?:(?:around )?in (?:a )?circles?|in a loop|in loops|in a zig-?zag|in a square|"
            r"in a figure (?:of )?eight|around (?:the room|a corner|in a circle))"
            r"|\b(?:u-?turn|zig-?zag\w*|turn(?:ing)? (?:all the way |yourself )?around|about[- ]face|"
            r"walk(?:ing)? in a circle|turn(?:ing)? while walking|walk and turn|"
            # turning to go back the way it came: "turns to the right and walks back"
            r"turn\w*(?: (?:to the |to your )?(?:left|right))? (?:and|then|and then) (?:walk|go|head|come)\w* back)\b",
            re.I,
        ),
    ),
    (
        "sideways travel",
        re.compile(
            rf"\b(?:{_TRAVEL}|slide|sidle|strafe)\w*(?: \w+)?? "
            r"(?:sideways|to the (?:left|right)(?! (?:foot|leg|arm|hand))|leftward|rightward|to one side|to the side|"
            r"diagonally|diagonal)\b"
            r"|\b(?:side ?steps?|sidesteps?|side-steps?|shuffle sideways|crab ?walk\w*|grapevine|side shuffle)\b",
            re.I,
        ),
    ),
    (
        "spin",
        re.compile(
            r"\b(?:spin|spins|spinning|spun|twirl\w*|pirouette\w*|whirl|whirls|whirling)\b"
            r"(?: (?:around|in the air|in place|on the spot))?",
            re.I,
        ),
    ),
    (
        "sideways lean",
        re.compile(
            r"\b(?:lean\w*|bend\w*|tilt\w*|tip\w*) (?:your (?:body|torso|upper body) )?(?:over )?"
            r"(?:to (?:the|your) (?:left|right)(?: side)?|sideways|to one side|to the side|left|right)\b"
            r"(?!\s+(?:now|away|here|there|after|then|back)\b)"
            r"|\bside bends?\b",
            re.I,
        ),
    ),
    (
        "backward lean",
        # the trunk's, not the head's ("tilt your head back" looks up), nor a way back ("bend back up")
        re.compile(
            r"\b(?:lean\w*|bend\w*|arch\w*|tilt\w*|tip\w*) (?:your (?:body|torso|upper body|trunk) )?"
            r"(?:far |slightly |all the way )?(?:back|backwards?)\b(?! up| down| to| into| and forth| again)"
            r"|\b(?:arch\w* (?:your |the )?back|back ?bends?)\b",
            re.I,
        ),
    ),
    (
        "on the floor",
        re.compile(
            # not the swimming stroke ("swim the front crawl", "crawl through the water"), nor a bounce
            # "up and down on your knees"
            r"\b(?:(?<!front )(?<!australian )(?<!the )crawl\w*(?! stroke| through (?:the )?water)|kneel\w*|"
            r"on (?:your |his |her |their )?hands and knees|on all fours|"
            r"\b(?:get|gets|getting|go|goes|going|(?<!up and )down|drop|drops|fall|falls|stay|stays) on "
            r"(?:one|both|your|his|her|their) knees?|(?:lie|lies|lying|lay|lays) (?:down|flat|on (?:the|your) \w+)|"
            # the exercises done lying or on the hands ("do a sit up" was a sit down)
            # (the nouns: "press up onto your toes" and "sit up straight" are no exercise)
            r"(?:push|press|sit)-ups?|(?:push|press|sit) ?ups|pushups?|situps?|(?<=\ba )(?:push|press|sit) up|"
            r"crunch(?:es)?|planks?|burpees?)\b",
            re.I,
        ),
    ),
    (
        # a joint named as the robot names it ("move r_shoulder_pitch to -1.5"): a joint's target is
        # an action script's business, not a sentence's (it was read as a throw)
        "joint target",
        re.compile(r"\b(?:waist_yaw|[lr]_(?:hip|knee|ankle|shoulder|elbow)_(?:pitch|yaw)|neck_pitch)\b", re.I),
    ),
    (
        # sitting where there is no seat: the classifier names flips and handstands
        "sitting on the floor",
        re.compile(r"\bsit\w*(?: down)? on the (?:floor|ground)\b", re.I),
    ),
    (
        # the classifier takes the shoulder for a shrug
        "head turned",
        re.compile(
            r"\blook\w* (?:back )?(?:over|behind) (?:your|his|her|their|one|the) (?:left |right )?shoulders?\b", re.I
        ),
    ),
    (
        # an arm held or raised out to a side, which the classifier takes for a point
        "arm to the side",
        re.compile(
            r"\b(?:arms?|hands?)(?: straight)? out (?:to|at) (?:the|your|each|either|both) sides?\b|"
            r"\b(?:arms?|hands?) (?:straight )?(?:sideways|to the sides?)\b",
            re.I,
        ),
    ),
    (
        # ... and hips circled for a throw or a twist
        "hips circled",
        re.compile(
            r"\bhula[- ]?hoop\w*|\bhip (?:circles?|rolls?|thrusts?)|\b(?:circle|roll|rotate|swivel|gyrate)\w* "
            r"(?:your |his |her |their |the )?hips in (?:a )?circles?|\bgyrat\w*",
            re.I,
        ),
    ),
    (
        # the classifier takes a sitting or a crossing of the legs for the sitting or the arms'
        "legs crossed",
        re.compile(
            r"\b(?:cross[- ]?legged|(?:legs|ankles) crossed|cross\w* (?:your |his |her |their |the |one )?"
            r"(?:legs?|ankles?))\b",
            re.I,
        ),
    ),
    (
        # ... a hop on one foot for a step with that foot, or a jump on both
        "one-foot hop",
        re.compile(
            r"\b(?:hop|hops|hopping|hopped|jump|jumps|jumping|jumped)(?: \w+)?? on "
            r"(?:(?:one|a single|just one) (?:foot|leg)|"
            r"(?:your |the |his |her |their )?(?:left|right)(?: foot| leg)?)\b"
            # ... not the lift of one foot to stand on the other ("hop on one foot and hold")
            r"(?! and (?:hold|balance|stay|freeze))",
            re.I,
        ),
    ),
    (
        # ... and standing on the heels for tiptoeing
        "on the heels",
        # (a bounce "on your heels" is the library's bounce)
        re.compile(
            r"\b(?:(?<!bounce )(?<!bounces )(?<!bouncing )on (?:your |his |her |their |the |its )?heels|"
            r"heel[- ]walk\w*)\b",
            re.I,
        ),
    ),
    (
        "not flat ground",
        # "up the steps" is a stair, "three steps up" a count of steps on the flat
        re.compile(
            r"\b(?:climb\w*(?: (?:up|down|over|onto|into))?(?: (?:the|a|some|your) \w+)?|"
            r"(?:up|down) (?:the |a |some |a flight of )?(?:steps|stairs?|staircases?|stairways?|hill|hills|"
            r"slopes?|ramps?|inclines?|mountain)|"
            r"stairs?|staircases?|stairways?|upstairs|downstairs|uphill|downhill|ladders?)\b",
            re.I,
        ),
    ),
)


def _key(rule: str) -> str:
    """A rule's refusal reason key: "turning travel" -> "turning_travel"."""
    return rule.replace(" ", "_")


KEYS = frozenset(_key(rule) for rule, _ in RULES)  # the refusals' reason keys of every rule
WHY = {
    "turning travel": "the legs only pitch: there is no hip yaw to turn while travelling",
    "sideways travel": "the hips only pitch: there is no hip roll or abduction to travel sideways",
    "spin": "the waist turns at most 45 degrees either way and the feet cannot pivot: no spins or turning around",
    "sideways lean": "the waist only turns and the hips only pitch: there is no roll to lean or bend sideways",
    "on the floor": "this body stands, steps and sits: kneeling, crawling and lying down are beyond it",
    "head turned": REASONS["neck_yaw"],
    "joint target": "a joint is set to an angle by an action script (`textmotion script`), not by words",
    "sitting on the floor": "this body sits on a seat: the hips flex at most 1.2 rad, too little to sit on the floor",
    "arm to the side": REASONS["shoulder_abduction"],
    "hips circled": "the hips only pitch and the waist only turns: there is no roll to circle the hips",
    "legs crossed": "the hips only pitch: there is no hip roll or yaw to cross the legs",
    "one-foot hop": "none of the actions this body has learnt hops on one foot: the weight would have to move "
    "sideways over that foot, and there is no hip roll",
    "on the heels": "the soles are rigid and flat: on the heels the weight rests on their back edge, and none of the "
    "actions this body has learnt stands there",
    "not flat ground": "the motions are made for a flat floor: there are no stairs, slopes or ladders to climb in "
    "this robot's world",
    "backward lean": "the hips extend only 0.5 rad behind upright and there is no backward lean among the actions "
    "this body has learnt (a lean forward is a bow)",
}


@dataclass(frozen=True)
class Beyond:
    """A phrase of the prompt this body cannot do, and why."""

    phrase: str
    rule: str  # a key of ``WHY``

    @property
    def why(self) -> str:
        return WHY[self.rule]

    @property
    def key(self) -> str:
        """The refusal's reason key (``KEYS``)."""
        return _key(self.rule)


def beyond(text: str) -> Beyond | None:
    """The first phrase of ``text`` this body cannot do by rule, or None."""
    for rule, pattern in RULES:
        m = pattern.search(text)
        if m:
            return Beyond(m.group(0), rule)
    return None
