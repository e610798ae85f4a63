"""A prompt in the words the understanding reads: spelling corrected, chat shorthand spelt out,
and a third-person caption ("a person waves his right hand") put as the imperative ("wave your
right hand"), the field's captions and a robot's commands being the same request.

A word is corrected only when it is neither in the captions' vocabulary nor an English word the
text encoder knows whole (its WordPiece vocabulary), and a vocabulary word lies within one edit
(two for words of six letters or more, transpositions counting one: rapidfuzz's OSA distance):
"wvae" -> wave, "rigth" -> right, "twise" -> twice. A real word is left alone, except a number
misheard before a count noun ("tree times" -> three times). ``explain`` shows every correction.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache

from rapidfuzz import fuzz, process
from rapidfuzz.distance import OSA

from .. import words

# shorthand people type to a robot, spelt out before anything else reads the words
ADDING = ("too", "also", "as well")  # words that say an action is done once more ("then your right too")
# words that only address the robot or soften the request ("could you kindly wave", "hey buddy, nod"):
# read, so never named as not understood nor corrected
# ("would you mind", "could you possibly", "i'd love to see your best")
POLITE: tuple[str, ...] = ("kindly", "buddy", "pal", "mate", "friend", "dude", "sir", "madam", "bot", "mind")
POLITE += ("possibly", "perhaps", "maybe", "love", "best", "always", "bro", "immediately", "instantly")
# words that only strengthen the tempo or size said beside them ("jump really high", "wave super fast")
INTENSIFIERS = ("really", "super", "extra", "extremely", "incredibly")
# words that only ask for the action named after them ("execute a bow", "demonstrate a squat")
REQUEST: tuple[str, ...] = ("execute", "executes", "demonstrate", "demonstrates", "exhibit", "exhibits", "carry", "out")
REQUEST += ("mimic", "mimics", "mimicking", "imitate", "imitates", "imitating", "simulate", "simulates")
REQUEST += ("imagine", "teach")
# words that say when an action sets in, and add nothing to it ("starts jogging", "begins to wave")
ASPECT = ("start", "starts", "started", "starting", "begin", "begins", "began", "beginning", "continue", "continues")
SHORTHAND = {"ur": "your", "u": "you", "pls": "please", "plz": "please", "thx": "thanks", "r": "right", "l": "left"}
SHORTHAND |= {"gimme": "give me", "lemme": "let me", "wanna": "want to", "gonna": "going to"}
SHORTHAND |= {"rite": "right"}  # a real word, so no misspelling, but a side before a limb
# negations typed without their apostrophe: spelt "dont", "don" was the nearest word, and the jump was done
SHORTHAND |= {"dont": "don't", "doesnt": "doesn't", "didnt": "didn't", "wont": "won't", "cant": "can't"}
# a verb said again and again ("jump jump jump"): as many times as it is said
_REPEATED = re.compile(r"\b([a-z]+)((?:[\s,!]+\1\b)+)", re.I)
_TIMES_SAID = {2: "twice", 3: "three times", 4: "four times", 5: "five times"}


def _as_times(m: re.Match) -> str:
    said = 1 + len(re.findall(r"[a-z]+", m.group(2), re.I))
    verb = m.group(1)
    if verb.lower() not in verbs() or said not in _TIMES_SAID:
        return m.group(0)
    return f"{verb} {_TIMES_SAID[said]}"


# a number typed for the word it sounds like, before a person ("wave 2 me", "dance 4 us")
_NUMBER_FOR = {"2": "to", "4": "for"}
_NUMBER_WORD = re.compile(r"\b([24])(?= (?:me|us|you|him|her|them|everyone)\b)", re.I)
NUMBER_WORDS = ("one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten")
# the words people use for the one doing it in a caption ("a person", "the man", "someone", "she")
SUBJECT = re.compile(
    r"^(?:(?:a|an|the|this|that) (?:person|man|woman|human|figure|guy|girl|boy|child|kid|individual|subject|"
    r"character|dancer|athlete|robot|humanoid|people)|someone|somebody|he|she|they"
    # captions written tersely drop the article ("person walks forward", "man jumps twice")
    r"|(?:person|man|woman|guy|girl|boy|child|kid)(?= \w+s\b))"
    r"(?: (?:is|are|then|now|also|first|should|will|must|shall|can|would|could|has to|needs to))*"
    r"(?P<how>(?: [a-z]+ly)*)\s+",
    re.I,
)
# what stands between a caption's clauses: where one ends, so that the manner said before its verb
# ("a person slowly walks forward") goes after the verb's words ("walk forward slowly"), as the
# imperative says it, and where the next opens with its verb
_CLAUSE_BREAK = r",|;|\b(?:and|then|while|before|after)\b"
_CLAUSE_END = re.compile(_CLAUSE_BREAK, re.I)
_POSSESSIVE = {"his": "your", "her": "your", "their": "your", "its": "your"}
_POSSESSIVE |= {"himself": "yourself", "herself": "yourself", "themselves": "yourself", "itself": "yourself"}
_POSSESSIVE_WORD = re.compile(r"\b(" + "|".join(_POSSESSIVE) + r")\b", re.I)
# a person's possessive before a limb: outside a caption "her" may be no possessive ("hug her")
_LIMB_POSSESSIVE = re.compile(
    r"\b(?:his|her|their)(?= (?:(?:left|right|other) )?(?:arms?|hands?|legs?|foot|feet|knees?|head|fists?|toes)\b"
    r"| (?:left|right)\b)",
    re.I,
)
_CLAUSE_START = re.compile(rf"(^|(?:{_CLAUSE_BREAK})\s+)([a-z]+)", re.I)
_WORD = re.compile(r"[A-Za-z]+")
# a word with an apostrophe: its pieces ("don" of "don't") are no words a misspelling was meant as
_APOSTROPHED = re.compile(r"[A-Za-z]+(?:'[A-Za-z]+)+")
_AFTER_NUMBER = re.compile(rf"\b(?:\d+|{'|'.join(NUMBER_WORDS)})\s+$", re.I)
_GERUND = re.compile(r"^(\w+?)(e?)ing$", re.I)
# how a request that is the whole prompt may open: "please ...", "could you ..."
_ASKED = r"^(?:please |(?:could|can|would|will) you (?:please )?)?"
# a number of steps, as many as a prompt's segments hold ("walk forward ten steps": two segments of five)
_STEPS = "|".join(w for w in words.NUMBERS if not w.isdigit() and words.NUMBERS[w] <= 40) + r"|[1-9]\d?"


# actions said in words the captions do not use for them, read as the words they do use: a
# forward lean is a bow; going, moving or backing away is a walk backwards; the head or chin moved
# down and up (either order) is a nod; the arms reached or stretched forward (no side named) are
# held out in front, as a point is ("forward" alone reads as a walk)
RENAMES = (
    (
        re.compile(
            r"\b(?:(?:reach|stretch|extend)\w* (?:(?:out )?(?:your |both |the )?(?:arms|hands) )?(?:out )?"
            r"(?:forwards?|ahead|straight ahead|straight out|in front)|"
            r"(?:hold|put|stick)\w* (?:out )?(?:your |both |the )?(?:arms|hands) (?:straight )?"
            r"(?:out (?:in front|forwards?)|forwards?))\b"
            # not where the reach is part of another action: "reach forward and pull back" (row),
            # "stretch forward to your toes", "extend both arms forward in a push"
            r"(?! (?:and|to|in a|into|for)\b)",
            re.I,
        ),
        "reach out in front",
    ),
    (
        re.compile(
            r"\b(?:move|bob|bring|tilt|tip|dip)\w* (?:your |the )?(?:head|chin) "
            r"(?:down and (?:back )?up|up and down)\b",
            re.I,
        ),
        "nod",
    ),
    (re.compile(r"\blean\w* (?:your (?:body|torso|upper body) )?(?:forwards?|over|in)\b", re.I), "bow"),
    # the head tipped back or forward is the neck's pitch, up or down (read as a shake, refused)
    (
        re.compile(r"\b(?:tilt|tip|throw|lean|put|move|drop)\w* (?:your |the )?head (?:back(?:wards?)?)\b", re.I),
        "look up",
    ),
    (re.compile(r"\b(?:tilt|tip|lean|move|drop|bend|bow|lower)\w* (?:your |the )?head forwards?\b", re.I), "look down"),
    # a side said alone after an arm's verb is that arm ("raise the left" read as a turn)
    (
        re.compile(
            r"\b(raise|raises|lower|lowers|lift|lifts|drop|drops|wave|waves) (?:the|your) (left|right)(?: one)?\b"
            r"(?! (?:arm|hand|leg|foot|knee|fist|side|shoulder))",
            re.I,
        ),
        r"\1 your \2 arm",
    ),
    # the arms said with no verb: held out in front (a point), or down at the sides (both were
    # refused for abduction)
    (
        re.compile(r"^(?:your |both |both your )?(?:arms|hands) (?:straight )?out (?:in front|forwards?)\b", re.I),
        "reach out in front",
    ),
    (
        re.compile(
            r"^(?:put |bring |drop )?(?:your |both |both your )?(?:arms|hands) (?:down )?(?:by|at|to) your sides?\b",
            re.I,
        ),
        "lower your arms",
    ),
    # the head inclined is tilted; a look up or down "toward the sign" is the look, not a point at it
    # (read as a point)
    (re.compile(r"\bincline\w* (your |the )?head\b", re.I), r"tilt \1head"),
    (
        re.compile(r"\b(look\w* (?:up|down|upwards?|downwards?)) (?:toward|towards) (?:the |a |your )?\w+\b", re.I),
        r"\1",
    ),
    # a greeting said is waved, a yes nodded and a no a shake of the head ("say goodbye" was refused
    # as no movement); a high five is a hand raised high (refused for fingers, which it does not need)
    (re.compile(r"\bsay(?:s|ing)? (hi|hello|hey|goodbye|good-bye|bye|bye-bye|farewell)\b", re.I), r"wave \1"),
    # ... and so is a greeting said alone, as to a person ("hello", "bye bye": refused, or standing still)
    (
        re.compile(
            r"^(?:hi|hello|hey there|hiya|howdy|greetings|good (?:morning|afternoon|evening)|bye|bye[- ]bye|"
            r"goodbye|good[- ]bye|farewell|see you(?: later| soon)?|so long)(?: (?:robot|everyone|there|friend|buddy))?"
            r"\s*[!.]*$",
            re.I,
        ),
        r"wave \g<0>",
    ),
    (re.compile(r"\bsay(?:s|ing)? yes\b", re.I), "nod yes"),
    (re.compile(r"\bsay(?:s|ing)? no\b|^no[!.]*$", re.I), "shake your head no"),
    (
        re.compile(
            r"\b(?:(?:give|gives|giving|do|does) (?:me |us |someone |him |her |them )?an? )?high[- ]?fives?\b", re.I
        ),
        "raise your hand up high",
    ),
    (re.compile(r"\bhalt\b", re.I), "stop"),
    # repetition said as "over and over" (a "wave over" read as a beckon)
    (re.compile(r"\b(?:over and over|again and again)(?: again)?\b", re.I), "repeatedly"),
    # a curtsy is the bow it ends in (it was corrected to "curls"); going back is travel backwards
    # (refused as turning around), not going back to a place, nor a limb's ("as the other goes back")
    (re.compile(r"\b(?:curtsy|curtsey|curtsies|curtseys|curtsied|curtsying)\b", re.I), "bow"),
    (
        re.compile(
            r"(?:^|(?<=, )|(?<=and )|(?<=then )|(?<=please )|(?<=you )|(?<=now )|(?<=to ))"
            r"(?:go|goes|going|move|moves|moving) back(?:wards?)?\b(?! (?:to|into|and|home)\b)",
            re.I,
        ),
        "walk backwards",
    ),
    # waving someone over asks them to come: a beckon, not a wave
    (re.compile(r"\bwave\w* (?:me|us|someone|somebody|them|him|her|people) over\b", re.I), "beckon"),
    # the neck does not turn, the waist does: looking around is turning it one way and the other
    (re.compile(r"\blook\w* around\b", re.I), "look left and right"),
    # a cheer alone is applause, as the captions' "cheer the players with a clap"
    (
        re.compile(
            rf"{_ASKED}cheer(?:s|ing)?(?: (?:for me|for us|loudly|along|(?:for|on) (?:your|the|my|our|his|her|their) "
            r"(?:team|side|players?|friends?)))?$",
            re.I,
        ),
        "cheer with a clap",
    ),
    # ... and a cheer with the arms up is the arms raised (read as a hug)
    (
        re.compile(r"\bcheer\w* with (?:both |your |both your )?(?:arms|hands) (?:up|raised|in the air)\b", re.I),
        "raise both arms up",
    ),
    # peering is a look (read as a beckon)
    (re.compile(r"\bpeer(?:s|ed|ing)?\b", re.I), "look"),
    # travel said as going somewhere is a walk ("make your way across the room", "go over to the
    # table": read as a point, a row, or refused for hands); "go into a squat" is no travel
    (re.compile(r"\b(?:make|makes|making) (?:your|my|his|her|their|its) way\b", re.I), "walk"),
    (
        re.compile(
            # "head" the verb, not the body part ("turn your head to the left" was a walk)
            r"\b(?<!your )(?<!the )(?<!his )(?<!her )(?<!their )(?<!my )"
            r"(?:go|goes|going|head|heads|heading)( over| up| back)? (to|towards?|across)\b"
            r"(?! (?:sleep|bed)\b)",
            re.I,
        ),
        r"walk\1 \2",
    ),
    (re.compile(r"\b(?:approach|approaches|approaching)\b", re.I), "walk towards"),
    (
        re.compile(
            rf"{_ASKED}(?:go|move|head|get|back|retreat|step)\w*(?: \w+)?? (?:backwards?|back up)\b|"
            rf"{_ASKED}(?:back(?:ing)? (?:yourself )?up|back (?:away|off)|retreat\w*|backpedal\w*|"
            r"reverse (?:your steps|course|direction)|(?:walk|move|go)\w* in reverse)\b",
            re.I,
        ),
        "walk backwards",
    ),
    # a gait swings its arms of itself: "walk forward with your arms swinging" ("... swinging your
    # arms naturally") is the walk (read whole it was an arm swing, and the walk was dropped)
    (
        re.compile(
            rf"\b({words.verbs(words.ON_FOOT)}\b[^,;]*?),? (?:with (?:your |the |both )?arms "
            r"(?:swinging|swaying|pumping|moving)|(?:swinging|swaying|pumping) (?:your |the |both )?arms)"
            r"(?: (?:naturally|freely|loosely|at your sides|by your sides))?\b",
            re.I,
        ),
        r"\1",
    ),
    # a knee brought up on a side the words name is a balance on the other leg, whatever the words
    # say of how high ("lift your right knee up to your chest" read as a march, its side dropped)
    (
        re.compile(
            rf"{_ASKED}(?:lift|raise|bring|pull|draw)\w* (?:up )?(your (?:left|right) knee)(?: up)?"
            r"(?: (?:high|to(?:wards)? your (?:chest|waist|hips?|belly)))*$",
            re.I,
        ),
        r"lift \1",
    ),
    (re.compile(rf"{_ASKED}(?:lift|raise)\w* a (leg|knee)\b", re.I), r"lift one \1"),  # was a kick at 63%
    # a number of steps is a count of steps, not words a walk leaves undone ("walk forward four steps")
    (
        re.compile(rf"\b(?:walk|step)\w* (forwards?|backwards?|back|ahead) ((?:{_STEPS}) steps?)\b", re.I),
        r"take \2 \1",
    ),
    (
        re.compile(rf"\b(?:walk|step)\w* (?:for )?((?:{_STEPS}) steps?)\b", re.I),
        r"take \1",
    ),
    # a run of a few steps is a run, not a walk ("run a few steps" read as a walk at 97%)
    (
        re.compile(
            r"\b((?:run|jog|sprint)\w*(?: forwards?| backwards?| ahead| in place)?) "
            r"(?:a few|a couple of|some|several) (?:steps|strides)\b",
            re.I,
        ),
        r"\1",
    ),
    # steps with no number are a walk: a step is one by the library's default, so "take a few steps
    # back" was one step back
    (re.compile(r"\b(?:take|make|do)\w* (?:a few|some|several) (?:more )?steps\b", re.I), "walk"),
    # the arms lifted in front are raised forward (read as the arms out to the sides, refused)
    (
        re.compile(
            r"\blift\w* (?:up )?(your|both|the) (arms|hands) (?:up )?"
            r"(?:in front(?: of (?:you|them|him|her))?|forwards?)\b",
            re.I,
        ),
        r"raise \1 \2 in front of you",
    ),
)


def renamed(text: str) -> str:
    """``text`` with an action said in other words than the captions' put in theirs (``RENAMES``)."""
    for pattern, put in RENAMES:
        text = pattern.sub(put, text)
    return text


@dataclass(frozen=True)
class Correction:
    """A word of the prompt read as another: ``word`` as typed, ``to`` as read."""

    word: str
    to: str

    def __str__(self) -> str:
        return f"{self.word!r} -> {self.to!r}"


@dataclass(frozen=True)
class Wording:
    """A prompt as the understanding reads it."""

    text: str  # the words read
    corrections: tuple[Correction, ...] = ()  # misspellings and shorthand, in order
    third_person: bool = False  # a caption's subject ("a person ...") was dropped


@lru_cache(maxsize=1)
def vocabulary() -> dict[str, int]:
    """Every word of the caption templates (backward travel's too), the refusal phrasings and the
    modifier rules, with how often the templates use it (ties between corrections go to the
    commoner word)."""
    from collections import Counter

    from .. import synth
    from ..kinds import KINDS
    from ..synth.phrasings import BACKWARD_TEMPLATES, TEMPLATES
    from .negation import PATTERNS
    from .negatives import NEGATIVES
    from .segments import FILLER

    counts: Counter[str] = Counter()
    for texts in [*TEMPLATES.values(), *BACKWARD_TEMPLATES.values(), *NEGATIVES.values()]:
        for t in texts:
            counts.update(w.lower() for w in _WORD.findall(_APOSTROPHED.sub(" ", t)))
    # the words the captions are framed and modified with ("thrice", "could you", "at a slow pace")
    framing = [
        synth.SPEED_WORDS,
        synth.COUNT_WORDS,
        synth.NUMBER_WORDS,
        synth.UNCOUNTED_WORDS,
        synth.NOUNS,
        synth.PREFIXES,
        synth.SUFFIXES,
        [k.sizes for k in KINDS.values()],
    ]
    said = [*KINDS, *NUMBER_WORDS, *words.vocabulary(), *_POSSESSIVE, *ADDING, *POLITE, *INTENSIFIERS]
    said += [*ASPECT, *REQUEST, SUBJECT.pattern, FILLER.pattern]  # "when you're done, bow"
    said += [p.pattern for p in PATTERNS]  # the words of negation: "never stop waving"
    extra = words.unescaped(" ".join([*said, _strings(framing)]))
    counts.update(w.lower() for w in _WORD.findall(_APOSTROPHED.sub(" ", extra.replace("_", " "))))
    return dict(counts)


def _words_of(patterns: list[str]) -> set[str]:
    """The lower-case words of regular expressions (``words.unescaped``)."""
    return {w.lower() for w in _WORD.findall(words.unescaped(" ".join(patterns)))}


@lru_cache(maxsize=1)
def read_words() -> frozenset[str]:
    """The words the understanding reads: ``vocabulary`` and the rare words of the rules that read
    words as others ("curtsy") or refuse them ("pushups", "sidle"). None of these is corrected,
    but only the vocabulary's are what a misspelling is corrected to: "sinle" is single, not sidle."""
    from .beyond import RULES

    return frozenset(vocabulary()) | _words_of([p.pattern for p, _ in RENAMES] + [p.pattern for _, p in RULES])


def _strings(value: object) -> str:
    """Every string inside nested lists, tuples and dicts (keys and values), joined by spaces."""
    if isinstance(value, str):
        return value
    if isinstance(value, dict):
        return " ".join(_strings(k) + " " + _strings(v) for k, v in value.items())
    if isinstance(value, (list, tuple, set)):
        return " ".join(_strings(v) for v in value)
    return ""


@lru_cache(maxsize=1)
def verbs() -> frozenset[str]:
    """The verbs that open the caption templates ("wave", "run", "sit") and the phrasings of what
    this body cannot do ("kneel", "crawl", "shrug"): a clause's first word. A caption's "kneels"
    is "kneel", refused for what it is, not a misspelt "knees"."""
    from ..synth.phrasings import BACKWARD_TEMPLATES, TEMPLATES
    from .negatives import NEGATIVES

    refusals = [texts for reason, texts in NEGATIVES.items() if reason != "not_an_action"]
    templates = [*TEMPLATES.values(), *BACKWARD_TEMPLATES.values()]
    firsts = {t.split()[0].lower() for texts in [*templates, *refusals] for t in texts}
    # a gerund opens no imperative ("boxing", "dancing"), but "bring" and "swing" are verbs
    return frozenset(w for w in firsts if not (w.endswith("ing") and firsts & {w[:-3], w[:-3] + "e", w[:-4]}))


COMMON = 3  # uses in the templates that make a word common enough to be the one a swap was meant as


def _nearest(word: str) -> str | None:
    """The vocabulary word ``word`` was most likely meant as, or None."""
    vocab = vocabulary()
    limit = 1 if len(word) < 6 else 2
    found = process.extract(word, vocab.keys(), scorer=OSA.distance, score_cutoff=limit, limit=None)
    # two edits away, only a word that keeps both ends ("scartch": scratch; "cardio" is no "cards")
    found = [f for f in found if f[1] < 2 or (f[0][0], f[0][-1]) == (word[0], word[-1])]
    if not found:
        return None
    # among equally near words, a common word of the same letters swapped ("boht": both, not
    # boot; "haed": head, not hand; "odwn": down; not "plaace": palace), then the one that
    # keeps the first and last letters ("twise": twice, not twist), then an action's verb ("kiks":
    # kicks, not kids), then the length ("lfet": left, not let), then the likelier spelling, then
    # the commoner word
    return min(
        found,
        key=lambda f: (
            f[1],
            not (sorted(f[0]) == sorted(word) and vocab[f[0]] >= COMMON),
            (f[0][0] != word[0]) + (f[0][-1] != word[-1]),
            f[0] not in verbs() and verb_of(f[0]) is None,
            abs(len(f[0]) - len(word)),
            -fuzz.ratio(word, f[0]),
            -vocab[f[0]],
        ),
    )[0]


def _count_word(word: str) -> str | None:
    """The number word ``word`` sounds or looks like ("tree" -> three, "to" -> two), or None (a
    word the modifier rules read, "few", "many", is no misheard number)."""
    from ..words import vocabulary as modifier_words

    if word in NUMBER_WORDS or word in modifier_words():
        return None
    near = [n for n in NUMBER_WORDS if OSA.distance(word, n) <= 1]
    return near[0] if len(near) == 1 else None


def imperative(clause: str, of: Callable[[str], str | None]) -> str:
    """The clause with its first word as the verb the templates open with, where ``of`` (``verb_of``,
    ``gerund_verb``) finds one: "waving your hand" -> "wave your hand"; other words stay."""
    m = re.match(r"\s*([a-z]+)", clause, re.I)
    if not m:
        return clause
    verb = of(m.group(1))
    return clause if verb is None else clause[: m.start(1)] + verb + clause[m.end(1) :]


def gerund_verb(word: str) -> str | None:
    """The template verb ``word`` is the gerund of ("waving" -> wave, "running" -> run), or None."""
    g = _GERUND.match(word.lower())
    if not g:
        return None
    stem = g.group(1) + g.group(2)
    return next((s for s in (stem, stem + "e", stem[:-1]) if s in verbs()), None)


def verb_of(word: str) -> str | None:
    """The template verb ``word`` is a form of ("waves", "waving", "dances" -> dance), or None
    where it is the verb itself or none."""
    w, known = word.lower(), verbs()
    if w in known:
        return None
    return next((s for s in _third_person_stems(w) if s in known), None) or gerund_verb(w)


def _third_person_stems(word: str) -> list[str]:
    """What ``word`` would be without a third-person or past ending: "dances" -> dance (also
    "danc"), "clapped" -> clap."""
    stems = [word[:-3] + "y"] if word.endswith("ies") else []
    stems += [word[:-2]] if word.endswith("es") else []
    stems += [word[:-1]] if word.endswith("s") else []
    # ... or the past a caption may be told in ("waved", "jumped", "clapped")
    return stems + ([word[:-1], word[:-2], word[:-3]] if word.endswith("ed") else [])


def read(text: str, known_words: frozenset[str] = frozenset()) -> Wording:
    """``text`` as the understanding reads it. ``known_words`` are real words never corrected
    (the text encoder's whole-word vocabulary)."""
    corrections: list[Correction] = []
    vocab = read_words()

    def fix(m: re.Match) -> str:
        word = m.group(0)
        low = word.lower()
        if low in SHORTHAND and not (low in ("r", "l", "rite") and not _side_context(text, m.end())):
            corrections.append(Correction(word, SHORTHAND[low]))
            return SHORTHAND[low]
        # where the words around it say what it must be, a real word too is a misspelling: a side
        # before a limb ("your let arm", "the ight hand"), "times" after a number ("3 ties")
        if (meant := _meant_here(low, text, m)) is not None:
            corrections.append(Correction(word, meant))
            return meant
        # a form of a template verb ("crouches", "lowers") is the verb, not a misspelling of another
        # word, and the third person of a real word is no misspelling ("limps" is not "lips")
        real = low in known_words or any(len(s) >= 4 and s in known_words for s in _third_person_stems(low))
        if len(low) < 3 or low in vocab or real or verb_of(low):
            return word
        to = _nearest(low)
        # a caption's verb misspelt ("stnads"): the verb within fewer edits of the stem than any
        # word of the whole ("stars", two edits away)
        stem = _nearest(low[:-1]) if low.endswith("s") and len(low) > 4 else None
        if (
            stem is not None
            and stem in verbs()
            and (to is None or OSA.distance(low[:-1], stem) < OSA.distance(low, to))
        ):
            to = stem + "s"
        if to is None:
            return word
        corrections.append(Correction(word, to))
        return to

    fixed = _numbers_read(_WORD.sub(fix, text), corrections)
    subject = SUBJECT.match(fixed.strip())
    if subject is None:
        # a later clause of a caption, its subject left in the first ("a person walks forward and
        # then turns around"): a clause opens with its verb's third-person form only there, and a
        # limb's possessive is the caption's ("a man waves his left hand, then his right hand")
        fixed = _LIMB_POSSESSIVE.sub("your", fixed)
        fixed = imperative(fixed, lambda w: verb_of(w) if w.lower().endswith("s") else None)
        return Wording(fixed, tuple(corrections))
    rest = yours(_manner_after_verb(fixed.strip()[subject.end() :], subject.group("how").strip()))
    rest = _CLAUSE_START.sub(lambda m: m.group(1) + (verb_of(m.group(2)) or m.group(2)), rest)
    return Wording(rest, tuple(corrections), third_person=True)


def _numbers_read(text: str, corrections: list[Correction]) -> str:
    """``text`` with its numbers as the words they were meant as, each correction added to
    ``corrections``: a digit for the word it sounds like ("wave 2 me"), a verb said again and again
    as a count ("jump jump jump"), a number misheard before "times" ("tree times")."""

    def number_fix(m: re.Match) -> str:
        word = _NUMBER_FOR[m.group(1)]
        corrections.append(Correction(m.group(1), word))
        return word

    def count_fix(m: re.Match) -> str:
        to = _count_word(m.group(1).lower())
        if to is None:
            return m.group(0)
        corrections.append(Correction(m.group(1), to))
        return f"{to} {m.group(2)}"

    text = _REPEATED.sub(_as_times, _NUMBER_WORD.sub(number_fix, text))
    # only before "times": "a right kick" names a side, not eight kicks
    return re.sub(r"\b([a-z]+) (times)\b", count_fix, text, flags=re.I)


def _manner_after_verb(clause: str, how: str) -> str:
    """``clause`` with the manner said before its verb (``how``: "slowly") after the verb's words,
    where the imperative says it: "walks forward, then turns" -> "walks forward slowly, then turns"."""
    if not how:
        return clause
    end = _CLAUSE_END.search(clause)
    at = end.start() if end else len(clause)
    return f"{clause[:at].rstrip()} {how} {clause[at:]}".strip()


# the person's place after a preposition: "in front of them" is in front of the robot
# ("behind her head" is her head: a possessive)
_PLACE_OF = re.compile(
    r"\b(in front of|behind|above|over|beside|next to|around|below|under) (?:him|her|them)\b"
    r"(?! (?:(?:left|right|own) )?(?:head|back|neck|body|face|chest|waist|hips?|shoulders?|arms?|hands?|legs?|"
    r"feet|foot|knees?|ears?)\b)",
    re.I,
)


def yours(text: str) -> str:
    """A caption's possessives as the imperative says them: "their left arm" -> "your left arm",
    "in front of them" -> "in front of you"."""
    text = _PLACE_OF.sub(r"\1 you", text)
    return _POSSESSIVE_WORD.sub(lambda m: _POSSESSIVE[m.group(1).lower()], text)


_SIDES = ("left", "right")
_LIMB_AFTER = re.compile(r"\s+(?:arms?|hands?|legs?|foot|feet|knees?|fists?|elbows?|side)\b", re.I)
_OWNER_BEFORE = re.compile(r"\b(?:your|the|his|her|their|my|ur)\s+$", re.I)
_BOTH_BEFORE = re.compile(r"\bboth\s+$", re.I)
_LIMBS = ("arms", "arm", "hands", "hand", "legs", "leg", "feet", "foot", "head", "knees", "knee", "fists", "elbows")


def _meant_here(low: str, text: str, m: re.Match) -> str | None:
    """The word ``low`` (at ``m`` in ``text``) must be where it stands, misspelt: a side, one edit
    from "left" or "right", between a possessive and a limb ("your let arm"), and "times", one
    edit away, after a number ("3 ties"); None elsewhere and for those words spelt right."""
    if low in (*_SIDES, "times") or len(low) < 3:
        return None
    owned = _OWNER_BEFORE.search(text[: m.start()])
    if _LIMB_AFTER.match(text, m.end()) and owned:
        near = [side for side in _SIDES if OSA.distance(low, side) <= 1]
        return near[0] if len(near) == 1 else None
    # a limb after a possessive ("raise your ars", "both rms"), where the word is none of the captions'
    if (owned or _BOTH_BEFORE.search(text[: m.start()])) and low not in vocabulary():
        near = [limb for limb in _LIMBS if OSA.distance(low, limb) <= 1]
        kept = [limb for limb in near if (limb[0], limb[-1]) == (low[0], low[-1])]  # "ars": arms, not arm
        return (kept or near)[0] if len(kept or near) == 1 else None
    if _AFTER_NUMBER.search(text[: m.start()]) and OSA.distance(low, "times") <= 1:
        return "times"
    return None


def _side_context(text: str, end: int) -> bool:
    """Whether a lone "r" or "l" stands for a side: "raise ur r arm", "kick w/ l leg"."""
    return bool(re.match(r"\s+(?:arm|hand|leg|foot|side)\b", text[end:], re.I))
