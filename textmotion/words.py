"""The modifier words of a prompt, read by rule: side, count, tempo, size, direction and length.

These words are few and fixed ("left", "twice", "3 times", "slowly", "a little"), so rules read
them exactly where a learned head would only be nearly right; the kind of action, which people
say in endless ways, is the classifier's job (``classifier.py``).
"""

from __future__ import annotations

import re
from functools import lru_cache

NUMBERS = {
    "one": 1,
    "1": 1,
    "single": 1,
    "two": 2,
    "2": 2,
    "couple": 2,
    "three": 3,
    "3": 3,
    "four": 4,
    "4": 4,
    "five": 5,
    "5": 5,
    "six": 6,
    "6": 6,
    "seven": 7,
    "7": 7,
    "eight": 8,
    "8": 8,
    "nine": 9,
    "9": 9,
    "ten": 10,
    "10": 10,
    # beyond what fits a segment: read, so that the understanding refuses them by number
    "eleven": 11,
    "twelve": 12,
    "fifteen": 15,
    "twenty": 20,
    "thirty": 30,
    "fifty": 50,
    "hundred": 100,
    "dozen": 12,
}
_PHRASES = {"a couple of": 2, "a couple": 2, "a pair of": 2, "a single": 1, "a dozen": 12, "half a dozen": 6}
_PHRASES |= {"a hundred": 100, "one hundred": 100}
# Nouns a count may go with ("three squats", "a couple of claps", "five jabs").
COUNT_NOUNS = (
    "squats?|jumps?|hops?|nods?|claps?|waves?|kicks?|punch(?:es)?|jabs?|bows?|stomps?|steps?|strides?|"
    "(?:bicep )?curls?|(?:foot )?taps?|push(?:es)?|shoves?|throws?|pitches|reps?|repetitions?|times?|"
    "lunges?|salutes?|sips?"  # kinds done once: their number is named as not in the motion
)
_COUNT = [
    (re.compile(r"\b(?:just )?once\b", re.I), 1),
    (re.compile(r"\btwice\b", re.I), 2),
    (re.compile(r"\bthrice\b", re.I), 3),
]
# Words that may stand between a count and its noun ("four big claps", "3 jumping squats", "two
# quick left jabs"), up to two of them: adjectives of size, tempo and side, not nouns, so that
# "stand on one leg and squat" names no count.
COUNT_MODIFIERS = (
    "big|small|little|quick|fast|slow|short|long|deep|high|low|hard|soft|gentle|light|loud|tiny|huge|full|"
    "nice|good|strong|powerful|proper|jumping|left|right|side|front|forward|consecutive|successive|separate|rapid|"
    "more"
)
_NUMBER_NOUN = re.compile(
    # not the end of a fraction ("1.5 times" was five)
    r"(?<![\d.])\b(a couple(?: of)?|a pair of|a single|half a dozen|a dozen|(?:a|one) hundred|one|two|three|four|five|"
    r"six|seven|eight|nine|ten|"
    r"eleven|twelve|fifteen|twenty|thirty|fifty|[1-9]\d*)\s+(?:more\s+)?(?:(?:"
    + COUNT_MODIFIERS
    + r")\s+){0,2}(?:"
    + COUNT_NOUNS
    + r")\b",
    re.I,
)

# "right now", "right away", "all right" name no side: "lunge with your left leg right now" is a left lunge
OTHER_SIDE = {"left": "right", "right": "left"}  # the side a limb is not on: "the other" of the one named
_SIDE = re.compile(r"(?<!all )\b(left|right)\b(?!\s+(?:now|away|here|there|back|after|then|on)\b)", re.I)
_BOTH = re.compile(
    r"\b(both|two|left and right|right and left) (arms|hands|legs|feet)\b|\bboth\b", re.I
)  # "your left and right hands" are both
_PLURAL = re.compile(r"\b(arms|hands)\b", re.I)  # "lower your arms", "hands up": both, where no side is named
# the head's way: the word "up" or "down" where one is said ("tilt your chin down"), else what it
# goes to ("look at the sky") or how ("raise your head" is up, "lower" or "bow your head" down)
_UP_WORD = re.compile(r"\b(up|upward|upwards)\b", re.I)
_DOWN_WORD = re.compile(r"\b(down|downward|downwards|chin to (?:your |the )?chest)\b", re.I)
_UP = re.compile(r"\b(sky|ceiling|chin|stars|overhead|above|raise|raises|lift|lifts|head back(?:wards?)?)\b", re.I)
_DOWN = re.compile(r"\b(feet|floor|ground|shoes|lower|lowers|bow|bows|drop|drops|hang|hangs|head forwards?)\b", re.I)

TEMPO = {
    "slow": re.compile(r"\b(slow|slowly|slow motion|gently and slowly|leisurely|half[- ]speed)\b", re.I),
    "fast": re.compile(r"\b(quick|quickly|fast|rapidly|with speed|hurry|briskly|brisk|double[- ]speed)\b", re.I),
}
SIZE = {
    "small": re.compile(
        r"\b(slightly|a little|a bit|small|gently|lightly|softly|tiny|halfway|part of the way)\b", re.I
    ),
    "big": re.compile(
        r"\b(big|deep|deeply|high|as far as you can|as high as you can|as low as you can|all the way|"
        r"enthusiastically|loudly|hard|firmly|long strides|low|wildly|vigorously)\b",
        re.I,
    ),
}


def count(text: str) -> int | None:
    """How many times the words say, or None: "nod twice" 2, "do three squats" 3, "clap 4 times" 4,
    "jump 20 times" 20, "wave a few times" None."""
    found = _counted(text)
    return found[1] if found else None


def count_phrase(text: str) -> str | None:
    """The words that name the count ``count`` reads ("three steps", "twice"), or None."""
    found = _counted(text)
    return found[0] if found else None


_REPETITIONS = re.compile(r"\b(?:times?|reps?|repetitions?)$", re.I)
# sets of repetitions, as a gym counts them: "do 2 sets of 3 squats" is six
_NUMBER = r"(\d+|one|two|three|four|five|six|seven|eight|nine|ten)"
_SETS = re.compile(rf"\b{_NUMBER} sets? of {_NUMBER}\b", re.I)
# a count written as people write reps: "jump 3x", "clap x3"
_TIMES_X = re.compile(r"\b(?:([1-9]\d?) ?x|x ?([1-9]\d?))\b", re.I)


def _counted(text: str) -> tuple[str, int] | None:
    """(the words naming a count, the count), or None."""
    for pattern, n in _COUNT:
        if m := pattern.search(text):
            return m.group(0), n
    if m := _TIMES_X.search(text):
        return m.group(0), int(m.group(1) or m.group(2))
    if m := _SETS.search(text):
        return m.group(0), NUMBERS[m.group(1).lower()] * NUMBERS[m.group(2).lower()]
    found = list(_NUMBER_NOUN.finditer(text))
    if not found:  # "a few times", "several", "some" fix no number
        return None
    # "put one foot in front of the other 5 times", "take one step back 3 times": the times name
    # the repetitions, a number before the action's own noun describes one of them
    m = next((m for m in found if _REPETITIONS.search(m.group(0))), found[0])
    word = m.group(1).lower()
    return m.group(0), int(word) if word.isdigit() else _PHRASES.get(word) or NUMBERS[word]


# a length said in words: "for 5 seconds", "for a second", "for ten secs", "for 2.5 s", "for half
# a minute", "for a few seconds" (about three, as people mean it)
_UNITS = r"seconds?|secs?|s|minutes?|mins?"
_LENGTH = re.compile(
    # "clap 3 times in 5 seconds"; not "in a minute", which says when
    r"\s*\b(?:for|during|lasting|within|in(?! (?:a|an|half a|a few|a couple of)\b)) (?:about |around |roughly |some |"
    r"another |under |less than )?"
    r"(?P<n>\d+(?:\.\d+)?|a few|a couple of|half a|an?|"
    + "|".join(w for w in NUMBERS if not w.isdigit())
    + rf")\s*(?P<unit>{_UNITS})\b",
    re.I,
)
_VAGUE = {"a few": 3.0, "a couple of": 2.0, "half a": 0.5, "a": 1.0, "an": 1.0}
# ... or said with no "for" ("wait three seconds", "pause 2 seconds"): a number and the unit's
# word, not a rhythm ("nod every two seconds", "two seconds apart") nor a second one ("a second wave")
_BARE_LENGTH = re.compile(
    r"\s*\b(?<!every )(?<!in )(?<!within )(?P<n>\d+(?:\.\d+)?|"
    + "|".join(w for w in NUMBERS if not w.isdigit() and w not in ("a", "an", "one", "single"))
    + r")\s*(?P<unit>seconds|secs|minutes|mins)\b(?! apart| later| after| before| each| between| of)",
    re.I,
)


def length(text: str) -> tuple[str, float] | None:
    """(the words that ask how long, the seconds), or None: "march in place for 5 seconds" ->
    ("for 5 seconds", 5.0); "hold it for half a minute" -> ("for half a minute", 30.0)."""
    m = _LENGTH.search(text) or _BARE_LENGTH.search(text)
    if m is None:
        return None
    n = m.group("n").lower()
    amount = float(n) if n[0].isdigit() else _VAGUE.get(n) or float(NUMBERS[n])
    return m.group(0).strip(), amount * (60.0 if m.group("unit").lower().startswith("m") else 1.0)


# a distance said in words: "2 meters", "three metres", "1.5 m", "half a metre", "10 feet"
_DISTANCE_UNITS = {"m": 1.0, "meter": 1.0, "metre": 1.0, "cm": 0.01, "centimeter": 0.01, "centimetre": 0.01}
_DISTANCE_UNITS |= {"ft": 0.3048, "feet": 0.3048, "yard": 0.9144}  # "one foot" is a foot of the body
_DISTANCE = re.compile(
    # "jump with two feet", "land on both feet": the body's feet
    r"\s*\b(?:for |about |around |roughly )?(?<!with )(?<!on )(?<!using )(?<!your )(?P<n>\d+(?:\.\d+)?|half an?|an?|"
    + "|".join(w for w in NUMBERS if not w.isdigit())
    + r")\s*(?P<unit>m|cm|ft|feet|(?:centi)?met(?:er|re)s?|yards?)\b(?!\s*(?:/|per\b))(?: (?:away|far))?",
    re.I,
)
# a speed ("at 0.5 m/s", "at 3 km/h"): the model has no speed but its tempo words, so it is named
_SPEED = re.compile(
    r"\b(?:at |with )?(?:a speed of |a pace of )?\d+(?:\.\d+)?\s*"
    r"(?:m/s|km/h|kph|mph|(?:(?:kilo)?met(?:er|re)s?|miles|feet|ft) (?:per|an|a) (?:second|hour|minute))(?!\w)",
    re.I,
)


# an end the words leave open ("until I say stop", "forever"): a motion has its length, so it is named
_OPEN_ENDED = re.compile(
    r"\buntil (?:i|you|we|someone) (?:say|tell you|ask you)(?: (?:to )?stop| so| otherwise)?\b|"
    r"\b(?:forever|indefinitely|non-?stop|endlessly|continuously)\b",
    re.I,
)


def open_ended(text: str) -> str | None:
    """The words that leave a motion's end open ("until I say stop"), or None."""
    return _found(_OPEN_ENDED, text)


def without_open_end(text: str) -> str:
    """The words with an open end taken out."""
    return _without(_OPEN_ENDED, text)


# an angle ("to 90 degrees", "0.5 rad"): the model draws actions, not joint angles (an action
# script sets those), so it is named
_ANGLE = re.compile(r"(?:\b(?:to|by|at) )?-?\d+(?:\.\d+)?\s*(?:degrees?|deg|°|radians?|rad)(?!\w)", re.I)


def angle(text: str) -> str | None:
    """The words that ask an angle ("to 90 degrees"), or None."""
    return _found(_ANGLE, text)


def without_angle(text: str) -> str:
    """The words with an angle taken out."""
    return _without(_ANGLE, text)


_FRACTION_COUNT = re.compile(r"\b\d+\.\d+ (?:times|reps?|repetitions)\b", re.I)


def fraction_count(text: str) -> str | None:
    """A count that is no whole number ("jump 1.5 times"): named, as no repetition is half done."""
    return _found(_FRACTION_COUNT, text)


def speed(text: str) -> str | None:
    """The words that ask a speed ("at 0.5 m/s"), or None."""
    return _found(_SPEED, text)


def distance(text: str) -> tuple[str, float] | None:
    """(the words that ask how far, the metres), or None: "walk forward 2 meters" -> ("2 meters",
    2.0); "walk ten feet back" -> ("ten feet", 3.05). A foot of the body is no distance: a number
    comes first."""
    m = _DISTANCE.search(text)
    if m is None:
        return None
    n = m.group("n").lower()
    amount = float(n) if n[0].isdigit() else 0.5 if n.startswith("half") else 1.0 if n in ("a", "an") else NUMBERS[n]
    unit = m.group("unit").lower()
    unit = unit if unit == "feet" else unit.rstrip("s")
    return m.group(0).strip(), float(amount) * _DISTANCE_UNITS[unit]


def _without(pattern: re.Pattern[str], text: str) -> str:
    """``text`` with what ``pattern`` finds taken out and its spaces tidied, or ``text`` itself where
    nothing would be left."""
    return re.sub(r"\s+", " ", pattern.sub("", text)).strip(" ,") or text


def without_distance(text: str) -> str:
    """The words with the distance taken out (the captions the model learnt from say none)."""
    return _without(_DISTANCE, text)


def without_length(text: str) -> str:
    """The words with the length taken out (the captions the model learnt from say none)."""
    return _without(_BARE_LENGTH, _without(_LENGTH, text))


_OTHER_ARM = re.compile(r"\b(?:your|the) other (?:hand|arm|fist)\b", re.I)


def side(text: str, sides: tuple[str | None, ...]) -> str | None:
    """The side the words name among ``sides`` (those of the action's kind), or None."""
    if "both" in sides and _BOTH.search(text):
        return "both"
    found = _SIDE.findall(text)
    if found and found[-1].lower() in sides:
        return found[-1].lower()
    if not found and "left" in sides and _OTHER_ARM.search(text):  # the arm not done by default: the left
        return "left"
    if "both" in sides and not found and _PLURAL.search(text):
        return "both"
    if "up" in sides or "down" in sides:
        for ups, downs in ((_UP_WORD, _DOWN_WORD), (_UP, _DOWN)):
            up, down = ups.search(text), downs.search(text)
            if up and not down:
                return "up"
            if down and not up:
                return "down"
    return None


# the leg a balance stands on: named ("stand on your left leg", "weight on the right foot"), or the
# other of a leg the words lift ("lift your left knee", "with the right foot off the ground")
_STANDS_ON = re.compile(
    r"\b(?:stand\w*|balanc\w*|weight|stay\w*|rest\w*|support\w*|keep\w*|up|only|hold\w* yourself up) on "
    r"(?:(?:your|the|his|her|their|its|just|only) )*(left|right) (?:leg|foot)\b",
    re.I,
)
_LIFTS = re.compile(
    r"\b(?:lift\w*|rais\w*|pick\w* up|hold\w* up|bring\w* up|bend\w*|tuck\w*) (?:up )?"
    r"(?:your|the|his|her|their|its) (left|right) (?:knee|leg|foot)\b"
    r"|\b(left|right) (?:knee|leg|foot) (?:up|raised|lifted|in the air|off the (?:ground|floor))\b",
    re.I,
)


def support_side(text: str) -> tuple[str, bool] | None:
    """(the leg the words stand on, whether it was read as the other of a lifted leg), or None:
    "stand on your left leg and lift your right knee" ("left", False), "lift your left knee"
    ("right", True)."""
    if m := _STANDS_ON.search(text):
        return m.group(1).lower(), False
    if m := _LIFTS.search(text):
        lifted = (m.group(1) or m.group(2)).lower()
        return OTHER_SIDE[lifted], True
    return None


def tempo(text: str) -> str | None:
    for name, pattern in TEMPO.items():
        if pattern.search(text):
            return name
    return None


def size(text: str) -> str | None:
    for name, pattern in SIZE.items():
        if pattern.search(text):
            return name
    return None


# the verbs of going on foot, and those of going at all, which the rules of going on foot leave out
# ("move your arms backwards" goes nowhere): the one list of travel verbs every rule reads
ON_FOOT = ("walk", "run", "jog", "step", "stride", "jump", "hop", "leap", "march", "stroll", "skip", "trot", "stomp")
GOING = ("go", "move", "head", "travel")


def verbs(*groups: tuple[str, ...]) -> str:
    """A pattern of the verbs of ``groups``, in any form ("walks", "jogging")."""
    return rf"(?:{'|'.join(v for group in groups for v in group)})\w*"


# which way a motion travels; a travel verb must come before "back" ("step back", not "arms back")
_TRAVEL = verbs(ON_FOOT, GOING, ("back",))
# "walk back to the door", "go back towards the wall", "head back home": a return, which goes forward
_RETURNING = r" (?:to|towards?|into|home)\b"
_RETURN = rf"\b({_TRAVEL}) back(?={_RETURNING})"  # the verb kept as group 1
# what follows a "back" that goes nowhere backwards ("back and forth", "put your foot back down") or
# that returns
_NOT_BACKWARDS = rf"(?! and forth| down| up|{_RETURNING})"
_TRAVEL_BACK = rf"\b({_TRAVEL}) back\b(?! at){_NOT_BACKWARDS}"  # the verb kept as group 1
_BACKWARDS = r"\b(?:backwards|backward|in reverse|reversing)\b"
# said of the body going back: "back away", "backpedal", "a pace back", "put your foot back", a foot
# set down behind ("step your left foot out behind you")
_GOING_BACK = (
    r"\bback(?:s|ed|ing)? (?:yourself |himself |herself |themselves )?(?:up|away|off)\b"
    r"|\bretreat\w*|\bbackpedal\w*|\brearwards?\b"
    rf"|\b(?:paces?|strides?|foot|leg) back\b{_NOT_BACKWARDS}|\bstep\w*(?: \w+){{0,4}}? behind\b"
    r"|\breverse (?:your |the )?steps?\b"
)
DIRECTION = {
    "backward": re.compile(rf"{_BACKWARDS}|{_TRAVEL_BACK}|{_GOING_BACK}", re.I),
    "in_place": re.compile(r"\b(?:in place|on the spot|on the same spot|without (?:going|moving) anywhere)\b", re.I),
    # "go ahead and jump" only asks
    "forward": re.compile(rf"\b(?:forwards?|towards?|(?<!\bgo )ahead)\b|{_RETURN}", re.I),
}
# the plural that asks for several of a countable action without a number ("some squats", "a few
# jumps", "keep nodding", "jump repeatedly")
_SEVERAL = re.compile(
    r"\b(?:some|a few|several|many|multiple|repeatedly|again and again|over and over|up and down|a bunch of|lots of|"
    r"continuously|constantly|non-?stop|"
    r"keep \w+ing|a series of|a set of|in a row|times|reps|squats|jumps|hops|nods|claps|waves|kicks|punches|jabs|bows|"
    r"stomps|lunges|curls|taps|pushes|shoves|throws|pitches)\b",
    re.I,
)


def direction(text: str) -> str | None:
    """Which way the words say to travel: "backward", "in_place", "forward", or None."""
    for name, pattern in DIRECTION.items():
        if pattern.search(text):
            return name
    return None


# "march backwards": a verb of going on foot then, within three words, a word of backward travel
# (not "move your arms backwards", nor the "forward and backward" of a swing, which go nowhere)
_ON_FOOT = verbs(ON_FOOT)
_TRAVELLING_BACK = re.compile(rf"\b{_ON_FOOT}(?: \w+){{0,3}}? (?<!forward and ){_BACKWARDS}", re.I)


_TRAVELLING_AHEAD = re.compile(rf"\b{_ON_FOOT}(?: \w+){{0,3}}? (forwards?|ahead)\b(?! and)", re.I)


def travel_ahead(text: str) -> str | None:
    """The word that asks to travel forwards on foot ("march forward": "forward"), or None."""
    m = _TRAVELLING_AHEAD.search(text)
    return m.group(1) if m else None


_ONE_LEG = re.compile(
    r"\bon (?:one|a single|just one|only one|your (?:left|right)|the (?:left|right)) (?:foot|leg)\b", re.I
)


def unescaped(pattern: str) -> str:
    """A regular expression's text with its escapes taken out, so that the words it reads can be
    listed: "\\buntil" is "until", not "buntil", and "\\bso" is "so"."""
    return re.sub(r"\\[a-zA-Z]", " ", pattern)


def _found(pattern: re.Pattern[str], text: str) -> str | None:
    """The words of ``text`` that ``pattern`` finds first, or None."""
    m = pattern.search(text)
    return m.group(0) if m else None


_WITH_SIDE = re.compile(r"\b(?:with|using) (?:your|the|one) (?:left|right) (?:hand|arm|fist|foot|leg)\b", re.I)


def with_side(text: str) -> str | None:
    """The words that name one limb to do it with ("clap with your right hand"), or None."""
    return _found(_WITH_SIDE, text)


_SIDE_PHRASE = re.compile(rf"(?:\b(?:to|towards|on) (?:the|your) )?{_SIDE.pattern}", re.I)


_SIDE_WORD = re.compile(r"(?<!all )\b(left|right)\b(?!\s+(?:now|away)\b)", re.I)  # "then" may follow: "left then right"


def sides_named(text: str) -> set[str]:
    """The sides the words name, of left and right: "twist to the left" {left}, "left then right" both."""
    return {m.lower() for m in _SIDE_WORD.findall(text)}


def side_phrase(text: str) -> str | None:
    """The words that name a side, left or right ("to the right", "left"), or None."""
    return _found(_SIDE_PHRASE, text)


def one_leg(text: str) -> str | None:
    """The words that ask for it on one leg ("hop on one foot": "on one foot"), or None."""
    return _found(_ONE_LEG, text)


# the deepest pose kept once reached: "squat and hold it", "crouch down and stay there"; at the end of
# the words (or before their length: "bow and hold it for three seconds"), so that "hold your arms
# still" (a hold of joints) and "hold up your hand" (a raise) are not read as it
_STAYS = re.compile(
    r",?\s*\b(?:and |then )?(?:"
    r"hold(?:s|ing)?(?: (?:it|that|this|the (?:pose|position|stretch)))?(?: there| still| down| low)?|"
    r"stay(?:s|ing)? (?:there|down|low|down there|in (?:that|this|the) (?:pose|position))|"
    r"remain(?:s|ing)? (?:there|down|low)"
    r")(?=\s*(?:[,.!?]|\bfor\b|$))",
    re.I,
)


def stays(text: str) -> str | None:
    """The words that ask for the deepest pose to be kept ("squat and hold it": "and hold it"), or None."""
    m = _STAYS.search(text)
    return m.group(0).strip(" ,") if m else None


def without_stays(text: str) -> str:
    """The words with the hold of the pose taken out (the captions the model learnt from say none)."""
    return _without(_STAYS, text)


_BACKWARDS_WORD = re.compile(_BACKWARDS, re.I)


def backwards(text: str) -> str | None:
    """The word that says backwards ("kick backwards": "backwards"), or None."""
    return _found(_BACKWARDS_WORD, text)


def travel_back(text: str) -> str | None:
    """The phrase that asks to travel backwards ("march backwards", "march in reverse"), or None."""
    return _found(_TRAVELLING_BACK, text)


def both(text: str) -> bool:
    """Whether the words ask for both arms or legs: "wave with both hands", "both arms"."""
    return bool(_BOTH.search(text))


_ARMS_NAMED = re.compile(
    r"\b(?:with |using )?(?:both (?:of )?(?:your |the )?|(?:your |the )?(?:left and right|right and left) )"
    r"(?:hands|arms)\b",
    re.I,
)
_BOTH_ARMS = re.compile(rf"{_ARMS_NAMED.pattern}|\bboth\b", re.I)


def both_arms(text: str) -> str | None:
    """The words that name both arms ("with both hands", "using your left and right arms"), or None."""
    return _found(_ARMS_NAMED, text)


def one_arm(text: str) -> str:
    """The words with "both hands" as the right hand: what the model draws for an action of one
    arm that both are to do (the right arm's draw is mirrored onto the left)."""
    return re.sub(r"\s+", " ", _BOTH_ARMS.sub("with your right hand", text, count=1)).strip()


_ONE_LIMB = re.compile(r"\b(?:your|the|a|one|his|her|their) (arm|hand|fist)\b", re.I)
_TRAILING = re.compile(
    rf"\s+(?:{'|'.join(p.pattern for p in [*TEMPO.values(), *SIZE.values()])}|once\b|twice\b|thrice\b|"
    r"(?:\w+ )?times?\b|\d+ ?x\b)",
    re.I,
)


def on_the_side(text: str, side: str) -> str:
    """The words of an action of one arm that names none said of the ``side`` arm, as the captions
    say a side: "raise your arm" -> "raise your right arm", "wave hello twice" -> "wave hello with
    your right hand twice" (a count, tempo or size stays after the side, where captions put it)."""
    if _ONE_LIMB.search(text):
        return _ONE_LIMB.sub(lambda m: f"your {side} {m.group(1)}", text, count=1)
    cut = _TRAILING.search(text)
    at = cut.start() if cut else len(text.rstrip(" .!?"))
    return f"{text[:at]} with your {side} hand{text[at:]}"


def without_direction(text: str) -> str:
    """The words with "backwards" taken out: the forward action the model draws, to be played
    backwards ("walk backwards" -> "walk", "step back with your left foot" -> "step with your left foot")."""
    text = re.sub(rf"\s*{_BACKWARDS}", "", text, flags=re.I)
    text = re.sub(_TRAVEL_BACK, r"\1", text, flags=re.I)
    return re.sub(r"\s+", " ", text).strip(" ,") or text


def without_return(text: str) -> str:
    """The words of a return with its "back" taken out, as the captions say a forward travel to a
    place: a model that draws "walk back" backwards would walk backwards to the door
    ("walk back to the door" -> "walk to the door")."""
    return re.sub(_RETURN, r"\1", text, flags=re.I)


def several(text: str) -> bool:
    """Whether the words ask for more than one without a number: "do some squats", "keep jumping"."""
    return bool(_SEVERAL.search(text))


@lru_cache(maxsize=1)
def vocabulary() -> frozenset[str]:
    """The words these rules read, for the spelling correction (``understanding.wording``)."""
    sources = [
        p.pattern
        for p in (
            _SIDE,
            _BOTH,
            _PLURAL,
            _UP_WORD,
            _DOWN_WORD,
            _UP,
            _DOWN,
            _NUMBER_NOUN,
            _SETS,
            _SEVERAL,
            _OPEN_ENDED,
            _ANGLE,
            re.compile(_UNITS),  # not the rest of a length: "for" is also a misheard "four" ("jump for times")
            re.compile("|".join(f"{u}|{u}s" for u in _DISTANCE_UNITS)),  # a distance's units, not the rest of it
            *TEMPO.values(),
            *SIZE.values(),
            *DIRECTION.values(),
        )
    ]
    plain = [unescaped(s) for s in sources]
    return frozenset({w for s in plain for w in re.findall(r"\b[a-z]{3,}\b", s)} - {"ing"} | set(NUMBERS) - {"single"})
