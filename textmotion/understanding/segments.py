"""A prompt's segments, one action each, in the order they are to happen.

Split at the words that sequence clauses ("then", "after that", "finally", ...) and at commas and
semicolons; a short piece that names no action ("robot", "please", "for me") joins its neighbour
instead of becoming a segment of its own (``segments``, given a test of whether a piece names an
action), a lone "and" is dropped, and "it" and "them" take the limb last named.
"""

from __future__ import annotations

import re
from collections.abc import Callable

from .. import words
from ..errors import TextMotionError
from ..robot import BODY_PARTS
from ..words import OTHER_SIDE

_WORDS = {  # words that make a segment move a body part
    "arms": r"\b(arms?|hands?|wave|waving|clap|applaud|punch|jab|point|reach|raise|lift|lower|box|salute|scratch|throw|"
    r"drink|sip|curl|push|shove|beckon|hug|swim|row|fists?)\b",
    "legs": r"\b(legs?|foot|feet|knees?|step|walk|march|kick|squat|jump|hop|balance|bow|crouch|dance|run|jog|sit|stand|"
    r"lunge|stomp|tap|toes|tiptoe|bounce|seat)\b",
    "waist": r"\b(turn|twist|rotate|torso|waist|swivel|dance)\b",
    "head": r"\b(nod|head|look|glance|gaze|chin|bow)\b",
}
_SPLIT = re.compile(
    r"\s*(,?\s*\band then\b|,?\s*\bthen\b|,?\s*\bafter that\b|,?\s*\bafterwards\b|,?\s*\bnext\b|"
    r",?\s*\bfinally\b|,?\s*\bfollowed by\b|"
    # "start with a wave and end with a bow", "first clap, second wave, third bow"
    r",?\s*\band (?:then )?(?:end|finish)(?: off| up)? (?:with|by)\b|"
    r",\s*(?:second(?:ly)?|third(?:ly)?|fourth(?:ly)?|lastly|last of all)\b,?|;|,|"
    # the end of a sentence ("wave! nod? bow.": the wave and the bow were dropped)
    r"[.!?…]+(?=\s))\s*",
    re.I,
)
_FIRST = re.compile(r"^\s*(?:first(?:ly)?|to start|start by|(?:start|begin)(?: off)? (?:with|by))\s*,?\s*", re.I)
_LAST = re.compile(r"^(?:finish|end)(?: off| up)? (?:with|by)\s+", re.I)  # "..., then finish with a bow"
FILLER = re.compile(
    r"^(?:robot|hey robot|hey|hey there|please|now|okay|ok|alright|all right|for me|thanks|thank you|go ahead|"
    r"right now|again|come on|so|well|yes|yeah|sure|great|cool|good|nice|"
    r"(?:and )?(?:when|once) (?:you(?:'re| are) )?(?:done|finished)(?: with that)?|"
    # politeness and a greeting before the request ("if you don't mind, wave"; "hey there robot,
    # dance": the greeting alone is a wave)
    r"if you (?:don't|do not) mind|if you (?:can|could|would|please)|if possible|when(?:ever)? you(?:'re| are) ready|"
    r"(?:please )?(?:could|can|would|will) you|(?:could|can|would|will) you please|"
    r"(?:hi|hello|hey|hiya|howdy|greetings|good (?:morning|afternoon|evening))(?: there)?"
    r"(?: robot| buddy| friend| pal| everyone)?|"
    # a role said before the request ("you are a soldier, salute")
    r"(?:you are|you're|imagine you(?:'re| are)|pretend you(?:'re| are)|pretend to be|be) (?:a|an|the) \w+)$",
    re.I,
)
FILLER_WORDS = 3  # a piece of more words than this is a clause, whatever it says
# a piece after a comma that starts like this qualifies the clause before it ("take three steps,
# leading with your left foot"), unless a sequencing word introduced it
# or that only says how often or how fast ("wave with your left hand, three times")
MODIFIER = re.compile(
    r"^(?:leading|using|with|keeping|like|as if|as though)\b"
    r"|^(?:(?:just )?(?:once|twice|thrice|(?:\w+|a couple of|a few) times)|slowly|quickly|fast|gently)"
    r"(?: (?:please|slowly|quickly|fast|gently|more|again))*$",
    re.I,
)
# a piece that only finishes the bend before it ("squat down low then rise", "crouch low then come
# up") or takes its verb the other way ("turn left then right then left") is part of that action,
# even after "then"; "sit down, then stand up" and "sit down, then rise" stay two
RETURN = re.compile(
    r"^(?:rises?|stands?(?! up\b)|comes? (?:back )?up|straightens? up|gets? back up|"
    r"straightens? (?:them|your (?:knees|legs)|(?:the|both) (?:knees|legs)))\b",
    re.I,
)
_STANDS_UP = re.compile(r"^stands? (?:back )?up\b", re.I)
BENT = re.compile(r"\b(?:squat|crouch|sink|lower your body|bend|dip|duck)\w*\b", re.I)
# ... and the landing of a jump ("jump in the air and land"), which is the jump's own end
LANDING = re.compile(
    r"^(?:lands?|landing|comes? (?:back )?down|touch(?:es)? down)"
    r"(?: (?:on (?:both|your|the) feet|on the (?:floor|ground)|softly|gently|safely|again))*\s*$",
    re.I,
)
AIRBORNE = re.compile(r"\b(?:jump|hop|leap|bound)\w*\b", re.I)
# the pose held at the end of the action before it ("raise your arms and hold them there"): no
# second action ("hold them" alone reads as a hug)
HOLD_POSE = re.compile(
    r"^(?:hold|keep|stay)\w*(?: (?:it|them|that|this|the pose|that pose|the position|your arms?|your legs?))?"
    r"(?: (?:there|still|steady|in place|in position|up|down|low|for a (?:moment|second|while)))?\s*$",
    re.I,
)
OTHER_WAY = re.compile(r"^(?:(?:to the |back to the )?(?:left|right)|the other way)(?: again)?$", re.I)
CONNECTIVE = re.compile(r"^(?:and|and now|then|so|also|and also)$", re.I)  # dropped where a split leaves them alone
LEADING_AND = re.compile(r"^(?:and|and also|and now)\s+", re.I)  # a list's last item: "walk, turn, and stop"
# a clause of what goes on meanwhile said first ("while walking, wave", "as you march, clap"): it is
# of the action after it, at the same time
WHILE_FIRST = re.compile(r"^(?:while|whilst|as you|at the same time as)\b", re.I)
# "after" and "before" say which of two clauses comes first, whichever the words say first: "bow
# after you wave", "after waving, bow", "before you bow, wave" and "wave before you bow" all wave
# first ("bow after you wave" was a bow, the wave dropped; "before jumping, squat" jumped first)
_SINCE = r"(?:right |just )?(?:after (?!that\b|this\b|which\b)(?:you(?:'ve| have)? )?|once you(?:'ve| have)? )"
_UNTIL = r"(?:right |just )?before (?:you )?"
_OPENS_AFTER = re.compile(rf"^{_SINCE}(?P<clause>.+)$", re.I)
_OPENS_BEFORE = re.compile(rf"^{_UNTIL}(?P<clause>.+)$", re.I)
_THEN_AFTER = re.compile(rf"^(?P<then>.+?) {_SINCE}(?P<first>.+)$", re.I)
_FIRST_BEFORE = re.compile(rf"^(?P<first>.+?) {_UNTIL}(?P<then>.+)$", re.I)


class SegmentError(TextMotionError):
    pass


def _pieces(text: str) -> list[tuple[str, bool]]:
    """(piece, whether a sequencing word such as "then" introduced it) in order."""
    out, sequenced = [], False
    # "&", "+" and a slash between words join as "and" does ("wave & nod" was the nod alone; not "m/s")
    text = re.sub(r"\s+[&+]\s+|(?<=[a-z]{2})/(?=[a-z]{2})", " and ", text or "", flags=re.I)
    for i, chunk in enumerate(_SPLIT.split(_FIRST.sub("", text))):
        if i % 2:  # a separator: words ("then") mark the next piece as a clause of its own
            sequenced = bool(re.search(r"[a-z]", chunk, re.I))
            continue
        piece = chunk.strip(" .!")
        if piece and not CONNECTIVE.match(piece):
            piece = _LAST.sub("", LEADING_AND.sub("", piece))
            out.append((piece, sequenced))
        sequenced = False
    return _in_order(out)


def ends_the_bend(piece: str) -> bool:
    """Whether ``piece`` only finishes a bend (``RETURN``), or stands up as often as the bend is
    to be done ("squat down, then stand up three times": three squats, the count was dropped)."""
    return bool(RETURN.match(piece) or (_STANDS_UP.match(piece) and words.count(piece)))


def _in_order(pieces: list[tuple[str, bool]]) -> list[tuple[str, bool]]:
    """The pieces in the order "after" and "before" say: a piece that opens with "before" comes
    after the next one, and a piece "B after A" ("A before B") is A, then B."""
    out: list[tuple[str, bool]] = []
    later: tuple[str, bool] | None = None  # a "before ..." piece, to come after the next one
    for piece, sequenced in pieces:
        if m := _OPENS_BEFORE.match(piece):
            later = (m["clause"], True)
            continue
        if m := _OPENS_AFTER.match(piece):
            out.append((m["clause"], sequenced))
        elif (m := _THEN_AFTER.match(piece)) or (m := _FIRST_BEFORE.match(piece)):
            out += [(m["first"], sequenced), (m["then"], True)]
        else:
            out.append((piece, sequenced))
        if later:
            out.append(later)
            later = None
    return out + ([later] if later else [])


def split_prompt(text: str) -> list[str]:
    """'raise your right arm, then step forward; finally lower it' -> three segments."""
    parts = [p for p, _ in _pieces(text)]
    if not parts:
        raise SegmentError("the prompt is empty")
    return parts


def segments(text: str, is_action: Callable[[list[str]], list[bool]]) -> list[str]:
    """The prompt's segments: ``split_prompt``'s pieces, where a short piece that names no action
    (address words, politeness: "robot", "please", "for me") and that no sequencing word
    introduced joins the next piece, or the previous one at the end: "robot, wave hello" is one
    segment; a piece that qualifies the one before it (``MODIFIER``: "..., leading with your left
    foot") or only finishes it (``RETURN`` after a bend, ``OTHER_WAY``: "crouch low then come up",
    "turn left then right") joins that one, and what goes on meanwhile said first (``WHILE_FIRST``:
    "while walking, wave") joins the action after it. ``is_action`` tells which pieces name an action."""
    pieces = _pieces(text)
    if not pieces:
        raise SegmentError("the prompt is empty")
    # a piece that only forbids ("don't move your arms, just nod") goes with the action it limits
    flags = [sequenced or not (FILLER.match(p) or forbids_only(p)) for p, sequenced in pieces]
    unsure = [i for i, f in enumerate(flags) if f and not pieces[i][1] and len(pieces[i][0].split()) <= FILLER_WORDS]
    for i, ok in zip(unsure, is_action([pieces[i][0] for i in unsure]), strict=False):
        flags[i] = ok
    out: list[str] = []
    pending = meanwhile = ""
    for (part, sequenced), action in zip(pieces, flags, strict=False):
        if WHILE_FIRST.match(part) and not meanwhile:
            meanwhile = part
            continue
        if meanwhile and action:
            part, meanwhile = f"{part} {meanwhile}", ""
        if out and not pending and not sequenced and (MODIFIER.match(part) or forbids_only(part)):
            out[-1] = f"{out[-1]}, {part}"
        elif out and not pending and (OTHER_WAY.match(part) or (ends_the_bend(part) and BENT.search(out[-1]))):
            out[-1] = f"{out[-1]} then {part}"
        elif action and out and not pending and not sequenced and (items := _list_end(part)):
            out += items  # "wave, nod and bow": a list's items one after the other
        elif action:
            out.append(f"{pending}, {part}" if pending else part)
            pending = ""
        else:
            pending = f"{pending}, {part}" if pending else part
    pending = ", ".join(p for p in (pending, meanwhile) if p)
    if pending:
        if out:
            out[-1] = f"{out[-1]}, {pending}"
        else:
            out.append(pending)
    return resolve_pronouns(resolve_ellipsis(each_side(there_and_back(out))))


_LIST_END = re.compile(r"^(?P<a>[^,]+?) and (?P<b>[^,]+)$", re.I)


def _list_end(piece: str) -> list[str]:
    """The last two items of a list ("wave, nod and bow": "nod and bow") where ``piece`` is one:
    two clauses that each open with a verb, and no phrase this body cannot do across the "and"
    ("walk forward, turn and walk back"); otherwise none."""
    from .beyond import beyond
    from .wording import verb_of, verbs

    m = _LIST_END.match(piece)
    if m is None or beyond(piece):
        return []
    items = [m["a"], m["b"]]
    opening = [item.split()[0].lower() for item in items]
    return items if all(w in verbs() or verb_of(w) for w in opening) else []


# "walk forward and backward", "run back and forth": travel one way, then the other
_THERE_AND_BACK = re.compile(
    r"^(?P<verb>.*?\b(?:walk|run|jog|step|stride|jump|hop|stroll|pac(?=e|ing))\w*)\s+"
    r"(?:forwards? and (?:then )?back(?:wards?)?|back and forth|forth and back)\b(?P<rest>.*)$",
    re.I,
)


def there_and_back(segments: list[str]) -> list[str]:
    """A segment that travels there and back ("walk forward and backward") as two segments, one
    each way ("walk forward", "walk backward"), so that neither direction is dropped."""
    out: list[str] = []
    for seg in segments:
        m = _THERE_AND_BACK.match(seg)
        out += [f"{m['verb']} {way}{m['rest']}" for way in ("forward", "backward")] if m else [seg]
    return out


# "with each leg", and legs named both ways: one stands while the other acts ("kick with your left
# and right legs"), where two arms act at once
_EACH = re.compile(
    r"\b(?:(with|using|on) )?(?:each (leg|foot|arm|hand)\b|"
    r"(?:your |the )?(?:left and right|right and left) (leg|foot)s?\b|"
    r"(?:your |the )?(?:left and right|right and left) (feet)\b)",
    re.I,
)


def each_side(segments: list[str]) -> list[str]:
    """A segment done "with each leg" as two, the left's and then the right's ("do 2 lunges with
    each leg": two with the left, then two with the right); "both" is at the same time."""
    out: list[str] = []
    for seg in segments:
        m = _EACH.search(seg)
        if m is None:
            out.append(seg)
            continue
        sides = ("right", "left") if re.search("right and left", m[0], re.I) else ("left", "right")
        limb = m[2] or m[3] or "foot"  # "with your left and right feet": a foot each
        using = f"{m[1]} " if m[1] else ""  # "stomp each foot twice": the foot is the verb's own
        out += [f"{seg[: m.start()]}{using}your {side} {limb}{seg[m.end() :]}" for side in sides]
    return out


def forbids_only(piece: str) -> bool:
    """Whether ``piece`` only says what not to do ("don't move your arms", "keep your head still")."""
    from .negation import negations

    rest, forbidden = negations(piece)
    return bool(forbidden) and not rest


def moved_joints(segment: str) -> set[str]:
    """Joints a segment is about; pronoun-only segments ('lower it') move the arms."""
    s = segment.lower()
    joints: set[str] = set()
    for part, pattern in _WORDS.items():
        if re.search(pattern, s):
            joints |= set(BODY_PARTS[part])
    return joints or set(BODY_PARTS["arms"])


# a segment that names only the limb: "with the right leg ...", "your right", "his right hand"
# a count said before the limb ("then twice with your left") belongs to the verb taken, as after it
_COUNTED = r"(?:once|twice|thrice|again|(?:one|two|three|four|five|\d+) times)"
_TIMES = rf"{_COUNTED} "
_ONLY_LIMB = re.compile(
    rf"^(?:{_TIMES})?(?:with|using) (?:the|your|his|her|their) (?:left|right|other)\b"
    rf"|^(?:{_TIMES})?(?:the|your|his|her|their) (?:left|right|other)(?: (?:one|arm|hand|leg|foot|knee|fist))?"
    rf"(?: too| as well)?(?: {_COUNTED})?$",
    re.I,
)
# how many times, said before or after the rest of a segment ("quickly twice")
_WITH_COUNT = re.compile(rf"^(?:(?P<before>{_COUNTED}) )?(?P<rest>.*?)(?: (?P<after>{_COUNTED}))?$", re.I)


# a segment that says only which way ("walk forward, then backward"), how many steps with it
# ("... and then backward two steps"): the travel before it, back
_ONLY_WAY = re.compile(
    rf"^(?:(?:\w+|a) steps? )?(?:backwards?|back|forwards?|ahead)(?: (?:\w+|a) steps?)?(?: again)?(?: {_COUNTED})?$",
    re.I,
)
# ... or only how fast ("walk slowly and then speed up"): the action before it, at that pace
_ONLY_PACE = {
    "fast": re.compile(
        r"^(?:speeds? up|speeding up|go(?:es)? faster|(?:(?:a bit|a little|much) )?(?:faster|quicker)|"
        r"(?:more )?(?:quickly|rapidly)|fast)$",
        re.I,
    ),
    "slowly": re.compile(
        r"^(?:slows? down|slowing down|go(?:es)? slower|(?:(?:a bit|a little|much) )?slower|(?:more )?slowly|slow)$",
        re.I,
    ),
}


# a segment that only says "again" ("once more", "two more times", "do it again", "repeat that
# twice"): the action before it once more, as often as it says ("once more" was a beckon)
_MORE = r"(?P<times>once|twice|thrice|one more time|(?:\w+|a couple of|a few) (?:more )?times)"
_AGAIN = re.compile(
    rf"^(?=\w)(?:(?:do|repeat) (?:it|that|this|the same)|repeat|(?:the )?same)?\s*{_MORE}?"
    r"(?:\s*(?:more|again|once more))?$",
    re.I,
)
_NOW = re.compile(r"^(?:and )?now\s+", re.I)
_ONE_LIMB = re.compile(r"\b(?:one|a single) (arm|hand|leg|foot)\b", re.I)
_THE_OTHER = re.compile(r"^(?:(?:with|using) )?the other(?: one| (?:arm|hand|leg|foot))?$", re.I)
# the head's other way said alone after a look ("look up and then down")
_ONLY_UP_DOWN = re.compile(rf"^(?:up|down|upwards?|downwards?)(?: again| {_COUNTED})?$", re.I)
_LOOKS = re.compile(r"^(?:look|glance|gaze|peer|stare|tilt)\w*$", re.I)
_LIMB_NAMED = re.compile(r"\b(left|right) (arm|hand|leg|foot|knee|fist)\b", re.I)
_DONE_WITH = re.compile(
    r"\b(?P<using>with|using) (?:the|your|his|her|their) (?P<side>left|right)"
    r"(?: (?P<limb>arm|hand|leg|foot|knee|fist))?\b",
    re.I,
)
_SIDE_WORD = re.compile(r"\b(left|right|other)\b", re.I)
_SIDE_ALONE = re.compile(r"\b(left|right|other)(?: one)?( too| as well)?$", re.I)


def resolve_ellipsis(segments: list[str], limbs_only: bool = False) -> list[str]:
    """'kick with the left leg, then with the right leg', 'wave your left hand, then your right': a
    segment that names only the limb, the way ('walk forward, then backward') or the pace ('then
    speed up'), takes the verb of the one before it ('kick with the right leg', 'wave your
    right', 'walk backward', 'walk fast'), a
    caption's verb after its subject ('a man waves his left hand then his right hand': 'waves his
    right hand')."""
    from .wording import SUBJECT

    out: list[str] = []
    for seg in segments:
        if out and (again := _AGAIN.match(seg.strip())):
            out.append(_once_more(out[-1], again["times"]))
            continue
        if out and _THE_OTHER.match(seg.strip()) and (one := _ONE_LIMB.search(out[-1])):
            # "raise one arm, then the other": the right, then the left ("the other" had no side)
            out[-1] = f"{out[-1][: one.start()]}your right {one[1]}{out[-1][one.end() :]}"
            seg = f"your left {one[1]}"
        bare = _NOW.sub("", seg)  # "..., now the left"
        before = SUBJECT.sub("", out[-1]).split() if out else []
        looked = bool(before) and bool(_LOOKS.match(before[0])) and bool(_ONLY_UP_DOWN.match(bare.strip()))
        alone = _ONLY_LIMB.match(bare) or (not limbs_only and (_ONLY_WAY.match(bare.strip()) or looked))
        seg = bare if alone else seg
        counted = _WITH_COUNT.match(seg.strip())
        assert counted is not None  # every text matches it
        paces = {} if limbs_only else _ONLY_PACE
        pace = next((p for p, pattern in paces.items() if pattern.match(counted.group("rest"))), None)
        if out and (alone or pace) and before:
            times = counted.group("before") or counted.group("after")
            seg = f"{before[0]} {seg}" if not pace else f"{before[0]} {pace}" + (f" {times}" if times else "")
            if alone and (done_with := _DONE_WITH.search(out[-1])) and (side := _SIDE_WORD.search(bare)):
                # "perform a kick with the left leg, then the right leg": what was done with the limb
                # before, with this one ("perform the right leg" was a balance)
                done = _WITH_COUNT.match(SUBJECT.sub("", out[-1][: done_with.start()]).strip())
                assert done is not None  # every text matches it
                said = side.group(1).lower()
                said = OTHER_SIDE[done_with["side"].lower()] if said == "other" else said
                named = _LIMB_NAMED.search(bare)
                limb = named.group(2) if named else done_with["limb"]  # none: "punch with the left"
                seg = f"{done['rest']} {done_with['using']} the {said}" + (f" {limb}" if limb else "")
                seg += f" {times}" if times else ""
            # "raise your right arm, then your left": the limb too ("raise your left" read as a
            # turn), and "the other" is the other side
            if (limb := _LIMB_NAMED.search(out[-1])) and (side := _SIDE_ALONE.search(seg)):
                said = side.group(1).lower()
                said = OTHER_SIDE[limb.group(1).lower()] if said == "other" else said
                seg = f"{seg[: side.start()]}{said} {limb.group(2)}{side.group(2) or ''}"
        out.append(seg)
    return out


def _once_more(segment: str, times: str | None) -> str:
    """``segment`` again: as often as ``times`` says ("two more times": two times), or as before."""
    if times is None:
        return segment
    rest = _WITH_COUNT.match(segment.strip())
    assert rest is not None  # every text matches it
    times = re.sub(r"\bmore\b ?", "", times.lower()).replace("one time", "once")
    return f"{rest.group('rest')} {times}"


def resolve_pronouns(segments: list[str]) -> list[str]:
    """'lower it' after 'raise your right arm, then step forward with the left foot' becomes
    'lower your right arm': arm verbs take the last arm named, verbs that move a limb the last limb,
    and any other keeps its pronoun ("catch it" is the ball's)."""
    # a caption's limb is "their left arm", its verbs "puts it down" ("a person raises their left
    # arm and then puts it down"): the limb is taken as "your ..." and the verb in any form
    from .wording import read, yours

    limb = re.compile(
        r"\b((?:your|the|his|her|their|its) (?:left|right) (arm|hand|leg|foot)"
        r"|(?:both|your|his|her|their) (arms|hands))\b",
        re.I,
    )
    arm_verbs = re.compile(r"\b(lower|raise|lift|drop|put|wave|point|hold|keep)(?:s|es|ed|ing)?\b", re.I)
    # verbs that move the limb they take; any other takes a thing ("throw a ball, then catch it")
    limb_verbs = re.compile(
        r"\b(shake|swing|sway|wiggle|wag|flap|circle|pump|roll|move|bend|straighten|stretch|extend|bring|kick|stomp|tap|"
        r"rotate|twist|flex)(?:s|es|ed|ing)?\b",
        re.I,
    )
    out, last, last_arm = [], None, None
    for seg in segments:
        # the limb as the words meant it: "raise ur rigth arm and then lower it" lowers the right arm
        # (the misspelt limb was found nowhere, and "lower it" was read as a lunge)
        found = list(limb.finditer(read(seg).text))
        if found:
            last = yours(found[-1].group(1))
            arms = [yours(m.group(1)) for m in found if (m.group(2) or "").lower() in ("arm", "hand") or m.group(3)]
            last_arm = arms[-1] if arms else last_arm
        elif re.search(r"\b(it|them)\b", seg, re.I):
            ref = (last_arm or last) if arm_verbs.search(seg) else last if limb_verbs.search(seg) else None
            if ref:
                seg = re.sub(r"\b(it|them)\b", ref, seg, count=1, flags=re.I)
        out.append(seg)
    return out
