"""The scripted-synthetic motion kinds: a small key-pose program and caption templates per kind.

Every program draws its timing, amplitude, holds and phase at random and honours the
modifiers it is given (side, count, speed, size), so that the words of a caption and the motion
agree. ``textmotion.semantics`` states in joint space what each kind must look like; the tests
check that every program always satisfies it.

Caption templates use ``{side}`` (left/right/up/down), ``{arm}``, ``{hand}``, ``{leg}`` and ``{foot}``
(e.g. "your left arm", "both arms"). The last ``HELD_OUT`` templates of each kind never appear in
training data: they measure generalisation to unseen phrasings. For kinds with a side, those
held-out templates name the side, so side accuracy can be measured on them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .timeline import Timeline

HELD_OUT = 3
SPEED_FACTOR = {"slow": (1.5, 1.8), None: (0.9, 1.1), "fast": (0.55, 0.68)}


@dataclass
class Params:
    """The modifiers of one clip, and the random source its program draws from."""

    rng: np.random.Generator
    side: str | None = None
    count: int = 1
    speed: str | None = None  # "slow", "fast" or None
    size: str | None = None  # "small", "big" or None
    speed_factor: float = 1.0

    def dur(self, low: float, high: float) -> float:
        """A movement duration in seconds, scaled by the tempo."""
        return float(self.rng.uniform(low, high)) * self.speed_factor

    def u(self, low: float, high: float) -> float:
        return float(self.rng.uniform(low, high))


@dataclass
class Kind:
    name: str
    program: Callable[[Timeline, Params], None]
    templates: list[str]
    sides: tuple[str | None, ...] = (None,)
    counts: tuple[int, ...] = ()  # counts a caption may name; empty when counting makes no sense
    default_count: tuple[int, int] = (1, 1)  # inclusive range when the caption names none
    speeds: tuple[str, ...] = ("slow", "fast")
    sizes: dict[str, list[str]] = field(default_factory=dict)  # size -> phrases


KINDS: dict[str, Kind] = {}


def kind(name: str, templates: list[str], **options) -> Callable:
    def register(program: Callable[[Timeline, Params], None]) -> Callable:
        if len(templates) < 15:
            raise ValueError(f"kind {name!r} needs at least 15 caption templates")
        KINDS[name] = Kind(name, program, templates, **options)
        return program
    return register


def _arm(side: str) -> tuple[str, str, str]:
    s = side[0]
    return f"{s}_shoulder_pitch", f"{s}_shoulder_yaw", f"{s}_elbow_pitch"


def _leg(side: str) -> tuple[str, str, str]:
    s = side[0]
    return f"{s}_hip_pitch", f"{s}_knee_pitch", f"{s}_ankle_pitch"


def _other(side: str) -> str:
    return "right" if side == "left" else "left"


def _arms(side: str) -> list[str]:
    return ["left", "right"] if side == "both" else [side]


ARM_SIDES = ("left", "right")


# -- arm kinds --------------------------------------------------------------------------------

@kind("wave", [
    "wave with {hand}", "wave {hand}", "wave hello with {hand}", "wave goodbye with {hand}",
    "give a friendly wave with {hand}", "wave goodbye", "say hi with a wave", "wave hello",
    "greet someone by waving {hand}", "wave at me", "raise {hand} and wave", "wave bye bye",
    "lift {hand} and wave it side to side", "wave your hand in greeting", "say goodbye by waving",
    "flag someone down with {hand}", "signal hello by waving {hand}", "wave to the crowd with {hand}",
], sides=ARM_SIDES, counts=(2, 3, 4), default_count=(2, 4), sizes={"small": ["slightly", "a little"], "big": ["big", "enthusiastically"]})
def _wave(tl: Timeline, p: Params) -> None:
    sp, sy, el = _arm(p.side)
    amp = {"small": (0.2, 0.26), None: (0.3, 0.45), "big": (0.5, 0.6)}[p.size]
    a = p.u(*amp)
    center = p.u(-0.1, 0.3)
    tl.hold(p.u(0.1, 0.4))
    tl.move(p.dur(0.5, 0.8), **{sp: p.u(-1.9, -1.35), el: p.u(0.5, 1.2), sy: center - a})
    for _ in range(p.count):
        tl.move(p.dur(0.22, 0.35), **{sy: center + a})
        tl.move(p.dur(0.22, 0.35), **{sy: center - a})
    tl.move(p.dur(0.5, 0.8), **{sp: p.u(-0.1, 0.05), sy: p.u(-0.05, 0.05), el: p.u(0.05, 0.2)})
    tl.hold(p.u(0.1, 0.3))


@kind("raise", [
    "raise {arm}", "lift {arm}", "put {arm} up", "raise {arm} up high", "hold {arm} up",
    "lift {arm} above your head", "put {arm} in the air", "raise {arm} over your head",
    "stick {arm} up", "reach {arm} to the sky", "raise your hand", "hands up", "put your hand up",
    "lift {arm} straight up", "raise {arm} toward the ceiling", "get {arm} up in the air",
    "bring {arm} up above your head", "elevate {arm} overhead",
], sides=("left", "right", "both"), sizes={"big": ["as high as you can", "all the way up"]})
def _raise(tl: Timeline, p: Params) -> None:
    low = -1.97 if p.size == "big" else -1.85
    high = -1.9 if p.size == "big" else -1.5
    tl.hold(p.u(0.1, 0.5))
    start, duration = tl.t, p.dur(0.6, 1.1)
    for side in _arms(p.side):
        sp, sy, el = _arm(side)
        tl.move(duration, at=start, **{sp: p.u(low, high), el: p.u(0.0, 0.3), sy: p.u(-0.2, 0.2)})
    tl.hold(p.u(1.2, 2.5))


@kind("lower", [
    "lower {arm}", "put {arm} down", "bring {arm} down", "drop {arm}", "lower {arm} to your side",
    "let {arm} fall to your side", "put your hand down", "arms down", "rest {arm} at your side",
    "bring {arm} back down", "return {arm} to your side", "relax {arm} down", "take {arm} down",
    "lower your raised arm", "let {arm} hang down", "move {arm} down to your side",
    "bring {arm} down to your hip", "drop {arm} back to rest",
], sides=("left", "right", "both"))
def _lower(tl: Timeline, p: Params) -> None:
    arms = _arms(p.side)
    for side in arms:  # start from a raised arm, as after "raise"
        sp, sy, el = _arm(side)
        tl.start_at(**{sp: p.u(-1.9, -1.4), el: p.u(0.0, 0.4), sy: p.u(-0.2, 0.2)})
    tl.hold(p.u(0.2, 0.5))
    start, duration = tl.t, p.dur(0.7, 1.1)
    for side in arms:
        sp, sy, el = _arm(side)
        tl.move(duration, at=start, **{sp: p.u(-0.1, 0.08), el: p.u(0.05, 0.2), sy: p.u(-0.05, 0.05)})
    tl.hold(max(p.u(1.0, 2.0), 0.9 * tl.t))


@kind("point", [
    "point forward with {hand}", "point with {hand}", "point at something with {hand}",
    "point ahead with {hand}", "point in front of you", "point over there", "show me where it is",
    "point straight ahead using {hand}", "indicate the direction with {hand}",
    "point your finger forward", "aim {arm} at the target", "point to the door",
    "stretch {arm} out and point", "point at the screen with {hand}", "point the way with {arm}",
    "extend {arm} and point", "point toward the sign with {hand}", "gesture forward with {arm} extended",
], sides=ARM_SIDES)
def _point(tl: Timeline, p: Params) -> None:
    sp, sy, el = _arm(p.side)
    tl.hold(p.u(0.1, 0.4))
    tl.move(p.dur(0.5, 0.9), **{sp: p.u(-1.8, -1.3), el: p.u(0.0, 0.3), sy: p.u(-0.2, 0.2)})
    tl.hold(p.u(1.5, 2.5))
    if p.rng.random() < 0.5:
        tl.move(p.dur(0.5, 0.8), **{sp: p.u(-0.1, 0.05), el: p.u(0.05, 0.2), sy: 0.0})
        tl.hold(p.u(0.1, 0.3))


@kind("reach_up", [
    "reach up", "reach for the sky", "stretch up high", "reach up with both hands", "reach for the ceiling",
    "stretch your arms overhead", "reach up as if grabbing a shelf", "stretch toward the sky",
    "reach high above your head", "extend both arms straight up", "stretch up tall", "reach upward",
    "grab something from a high shelf", "reach both hands to the ceiling", "put both arms straight up",
    "stand tall and reach up", "stretch both arms toward the ceiling", "reach way up high",
], sizes={"big": ["on your toes", "as high as you can"]})
def _reach_up(tl: Timeline, p: Params) -> None:
    tl.hold(p.u(0.1, 0.4))
    targets = {}
    for side in ARM_SIDES:
        sp, sy, el = _arm(side)
        targets.update({sp: p.u(-1.97, -1.82), el: p.u(0.0, 0.3), sy: p.u(-0.15, 0.15)})
    if p.size == "big":  # rise on the toes
        targets.update(l_ankle_pitch=p.u(-0.45, -0.3), r_ankle_pitch=p.u(-0.45, -0.3))
    tl.move(p.dur(0.7, 1.1), **targets)
    tl.hold(p.u(1.3, 2.5))
    if p.rng.random() < 0.5:
        rest = {}
        for side in ARM_SIDES:
            sp, sy, el = _arm(side)
            rest.update({sp: p.u(-0.1, 0.05), el: p.u(0.05, 0.2), sy: 0.0})
        tl.move(p.dur(0.7, 1.0), **rest, l_ankle_pitch=0.0, r_ankle_pitch=0.0)


@kind("clap", [
    "clap", "clap your hands", "give a round of applause", "applaud", "clap along",
    "clap your hands together", "give me a clap", "clap for the team", "put your hands together",
    "clap to the beat", "clap in front of you", "clap like you are at a concert", "cheer and clap",
    "do some clapping", "bring your hands together and clap", "applaud the performance",
    "give a big hand", "clap for the winner",
], counts=(3, 4, 5), default_count=(3, 5), sizes={"big": ["loudly", "enthusiastically"]})
def _clap(tl: Timeline, p: Params) -> None:
    tl.hold(p.u(0.1, 0.3))
    pitch, elbow = p.u(-1.45, -1.1), p.u(0.6, 1.0)
    swing = p.u(0.35, 0.5) if p.size == "big" else p.u(0.22, 0.35)
    up = {}
    for side in ARM_SIDES:
        sp, sy, el = _arm(side)
        up.update({sp: pitch + p.u(-0.05, 0.05), el: elbow, sy: swing})
    tl.move(p.dur(0.5, 0.8), **up)
    for _ in range(p.count):
        closed = {_arm(s)[1]: -swing for s in ARM_SIDES}
        closed.update({_arm(s)[2]: elbow + 0.15 for s in ARM_SIDES})
        tl.move(p.dur(0.15, 0.25), **closed)
        opened = {_arm(s)[1]: swing for s in ARM_SIDES}
        opened.update({_arm(s)[2]: elbow for s in ARM_SIDES})
        tl.move(p.dur(0.15, 0.25), **opened)
    down = {}
    for side in ARM_SIDES:
        sp, sy, el = _arm(side)
        down.update({sp: p.u(-0.1, 0.05), el: p.u(0.05, 0.2), sy: 0.0})
    tl.move(p.dur(0.5, 0.8), **down)
    tl.hold(p.u(0.1, 0.3))


@kind("punch", [
    "punch with {hand}", "throw a punch with {hand}", "punch forward with {hand}", "jab with {hand}",
    "throw a jab", "punch", "box", "strike forward with {hand}", "do a straight punch with {hand}",
    "hit the punching bag", "throw a straight {side} punch", "punch the air", "give a quick jab",
    "punch ahead with {arm}", "throw a {side} jab", "deliver a punch with {hand}",
    "punch straight out with {hand}", "hit forward with a {side} punch",
], sides=ARM_SIDES, counts=(1, 2, 3), default_count=(1, 2), speeds=("fast",))
def _punch(tl: Timeline, p: Params) -> None:
    sp, sy, el = _arm(p.side)
    tl.hold(p.u(0.1, 0.3))
    guard = {sp: p.u(-1.3, -1.1), el: p.u(1.5, 2.0), sy: p.u(-0.2, 0.1)}
    tl.move(p.dur(0.4, 0.6) if p.speed != "fast" else 0.35, **guard)
    for _ in range(p.count):
        tl.hold(p.u(0.1, 0.25))
        extend = p.u(0.12, 0.16) if p.speed == "fast" else p.u(0.18, 0.28)
        tl.move(extend, **{sp: p.u(-1.65, -1.45), el: p.u(0.0, 0.2)})
        tl.hold(p.u(0.05, 0.15))
        tl.move(p.u(0.25, 0.4), **guard)
    tl.move(p.dur(0.5, 0.7), **{sp: p.u(-0.1, 0.05), el: p.u(0.05, 0.2), sy: 0.0})
    tl.hold(p.u(0.1, 0.3))


@kind("swing_arms", [
    "swing your arms", "swing your arms back and forth", "swing both arms", "loosen up by swinging your arms",
    "swing your arms forward and back", "do arm swings", "swing your arms like a pendulum",
    "warm up with some arm swings", "let your arms swing", "pump your arms", "swing your arms alternately",
    "swing one arm forward and the other back", "move your arms back and forth", "swing arms loosely",
    "swing your arms to warm up", "rock your arms to and fro", "alternate your arms forward and back",
    "swing your arms in opposite directions",
], counts=(2, 3, 4), default_count=(2, 4), sizes={"small": ["slightly", "gently"], "big": ["big", "as far as you can"]})
def _swing_arms(tl: Timeline, p: Params) -> None:
    amp = {"small": (0.35, 0.45), None: (0.5, 0.8), "big": (0.9, 1.1)}[p.size]
    a = p.u(*amp)
    tl.hold(p.u(0.1, 0.3))
    for i in range(p.count):
        for sign in (1, -1):
            tl.move(p.dur(0.35, 0.5), l_shoulder_pitch=-sign * a, r_shoulder_pitch=sign * a,
                    l_elbow_pitch=p.u(0.1, 0.4), r_elbow_pitch=p.u(0.1, 0.4))
    tl.move(p.dur(0.35, 0.5), l_shoulder_pitch=0.0, r_shoulder_pitch=0.0)
    tl.hold(p.u(0.1, 0.3))


# -- leg kinds ---------------------------------------------------------------------------------

def _gait(tl: Timeline, p: Params, hip: tuple[float, float], knee: tuple[float, float], arm: float, half: float) -> None:
    """Walk or march in place: the hips alternate, each knee bends as its leg swings forward,
    each arm swings with the opposite leg. Keys sit where each joint turns (zero velocity)."""
    (hip_back, hip_front), (knee_stance, knee_swing) = hip, knee
    # The knee must bend and straighten within one half-step: slow the gait rather than the knee.
    half = max(half, 2 * 1.875 * (knee_swing - knee_stance) / 8.5, 1.875 * (hip_front - hip_back) / 7.0)
    t = tl.t + p.u(0.1, 0.3)
    lead = p.rng.choice(ARM_SIDES)
    order = [lead, _other(lead)]
    for i in range(2 * p.count):
        front, back = order[i % 2], order[(i + 1) % 2]
        hf, kf, _ = _leg(front)
        hb, kb, _ = _leg(back)
        tl.key(t + half / 2, **{kf: knee_swing + p.u(-0.05, 0.05)})  # mid-swing: knee at its peak
        tl.key(t + half, **{hf: hip_front + p.u(-0.05, 0.05), hb: hip_back + p.u(-0.03, 0.03),
                            kf: knee_stance, kb: knee_stance,
                            _arm(back)[0]: -arm, _arm(front)[0]: arm * 0.5})
        t += half
    tl.t = t
    tl.move(p.dur(0.4, 0.6), l_hip_pitch=0.0, r_hip_pitch=0.0, l_knee_pitch=0.05, r_knee_pitch=0.05,
            l_shoulder_pitch=0.0, r_shoulder_pitch=0.0)
    tl.hold(p.u(0.1, 0.3))


@kind("walk", [
    "walk", "walk forward", "walk in place", "take a walk", "walk ahead", "stroll forward",
    "walk a few steps", "start walking", "go for a walk", "walk straight", "walk normally",
    "keep walking", "walk along", "walk at a steady pace", "walk on the spot",
    "take some steps forward", "walk across the room", "step along at walking pace",
], default_count=(2, 4), sizes={"small": ["with small steps"], "big": ["with long strides"]})
def _walk(tl: Timeline, p: Params) -> None:
    reach = {"small": (0.25, 0.3), None: (0.3, 0.45), "big": (0.5, 0.6)}[p.size]
    front = p.u(*reach)
    _gait(tl, p, hip=(-p.u(0.17, 0.25), front), knee=(p.u(0.05, 0.15), p.u(0.55, 0.9)),
          arm=p.u(0.3, 0.5), half=p.dur(0.45, 0.6))


@kind("march", [
    "march", "march in place", "march like a soldier", "march on the spot", "march forward",
    "do a military march", "march with high knees", "lift your knees high and march",
    "march in a parade", "stomp in place with high knees", "march to the beat", "do high knees",
    "march proudly", "march like a toy soldier", "raise your knees high while marching",
    "march along", "parade march on the spot", "march with your knees up high",
], default_count=(3, 4))
def _march(tl: Timeline, p: Params) -> None:
    _gait(tl, p, hip=(p.u(-0.05, 0.05), p.u(0.95, 1.15)), knee=(p.u(0.05, 0.15), p.u(1.2, 1.4)),
          arm=p.u(0.7, 0.9), half=p.dur(0.5, 0.65))


@kind("squat", [
    "squat", "do a squat", "squat down", "do some squats", "bend your knees and squat",
    "squat down and stand back up", "crouch down and stand up", "do a deep knee bend", "sit back into a squat",
    "lower yourself into a squat", "squat like lifting weights", "drop into a squat", "get low and come back up",
    "bend your legs and go down", "do a bodyweight squat", "squat down low then rise",
    "perform a squat", "do knee bends",
], counts=(1, 2, 3), default_count=(1, 2), sizes={"big": ["deep", "as low as you can"]})
def _squat(tl: Timeline, p: Params) -> None:
    tl.hold(p.u(0.1, 0.4))
    for _ in range(p.count):
        hip = p.u(1.0, 1.15) if p.size == "big" else p.u(0.8, 1.0)
        knee = hip + p.u(0.3, 0.45)
        # Feet stay flat: foot pitch = hip - knee + ankle = 0.
        arms = p.u(-1.5, -1.1)
        tl.move(p.dur(0.8, 1.1), l_hip_pitch=hip, r_hip_pitch=hip, l_knee_pitch=knee, r_knee_pitch=knee,
                l_ankle_pitch=knee - hip, r_ankle_pitch=knee - hip,
                l_shoulder_pitch=arms, r_shoulder_pitch=arms)
        tl.hold(p.u(0.1, 0.4))
        tl.move(p.dur(0.8, 1.1), l_hip_pitch=0.0, r_hip_pitch=0.0, l_knee_pitch=0.05, r_knee_pitch=0.05,
                l_ankle_pitch=0.0, r_ankle_pitch=0.0, l_shoulder_pitch=0.0, r_shoulder_pitch=0.0)
        tl.hold(p.u(0.1, 0.3))


@kind("kick", [
    "kick with {foot}", "kick forward with {leg}", "kick {leg} out", "do a front kick with {leg}",
    "kick the ball with {foot}", "kick", "kick a ball", "kick forward", "give a kick with {leg}",
    "swing {leg} up in a kick", "do a {side} front kick", "kick high with {leg}", "kick the door open",
    "punt the ball with {foot}", "throw a kick with {leg}", "snap a kick forward with {leg}",
    "do a {side} snap kick", "kick straight ahead with {foot}",
], sides=ARM_SIDES, speeds=("fast",), sizes={"big": ["high", "as high as you can"]})
def _kick(tl: Timeline, p: Params) -> None:
    hip, knee, ankle = _leg(p.side)
    tl.hold(p.u(0.2, 0.5))
    tl.move(p.dur(0.3, 0.45), **{hip: p.u(0.3, 0.45), knee: p.u(0.9, 1.3)})  # chamber
    top = p.u(1.1, 1.19) if p.size == "big" else p.u(0.95, 1.1)
    tl.move(0.22 if p.speed == "fast" else p.u(0.26, 0.32), **{hip: top, knee: p.u(0.0, 0.2), ankle: p.u(-0.4, -0.2)})
    tl.hold(p.u(0.0, 0.15))
    tl.move(p.dur(0.5, 0.7), **{hip: 0.0, knee: 0.05, ankle: 0.0})
    tl.hold(p.u(0.2, 0.5))


@kind("step", [
    "step forward with {foot}", "take a step with {foot}", "step {leg} forward", "take one step forward",
    "step forward", "take a step", "step ahead", "put {foot} forward", "move {foot} one step ahead",
    "step out with {leg}", "take a step forward leading with {foot}", "step in front with {foot}",
    "make a step", "step forward using {leg}", "lead with {foot} and step forward",
    "take a single step with {leg}", "step out front with {foot}", "place {foot} one step ahead",
], sides=ARM_SIDES)
def _step(tl: Timeline, p: Params) -> None:
    hip, knee, ankle = _leg(p.side)
    ohip, oknee, oankle = _leg(_other(p.side))
    tl.hold(p.u(0.2, 0.5))
    lift = p.dur(0.3, 0.45)
    tl.move(lift, **{hip: p.u(0.5, 0.65), knee: p.u(0.4, 0.6)})
    tl.move(p.dur(0.3, 0.45), **{hip: p.u(0.32, 0.42), knee: p.u(0.05, 0.12), ankle: p.u(0.0, 0.1),
                                ohip: -p.u(0.2, 0.3), oankle: p.u(0.1, 0.25)})
    tl.hold(p.u(0.6, 1.5))


@kind("balance", [
    "balance on {leg}", "stand on {leg}", "stand on one leg", "balance on one foot", "lift one leg and balance",
    "stand on {foot}", "hold a one legged stance on {leg}", "do a flamingo pose on {leg}",
    "balance like a flamingo", "lift your other leg and stand on {leg}", "stand on one foot and hold it",
    "shift your weight onto {leg} and lift the other", "balance with your weight on {leg}",
    "keep your balance on {leg}", "stand only on {foot}", "hold yourself up on {leg} alone",
    "lift the other foot and stand on {foot}", "balance on {foot} with the other knee up",
], sides=ARM_SIDES)
def _balance(tl: Timeline, p: Params) -> None:
    hip, knee, ankle = _leg(_other(p.side))  # the lifted leg
    tl.hold(p.u(0.2, 0.4))
    arms = {"l_shoulder_pitch": p.u(-0.9, -0.4), "r_shoulder_pitch": p.u(-0.9, -0.4)}
    tl.move(p.dur(0.6, 0.9), **{hip: p.u(0.6, 1.0), knee: p.u(0.8, 1.4), ankle: p.u(-0.2, 0.2)}, **arms)
    tl.hold(p.u(1.8, 3.0))
    if p.rng.random() < 0.4:
        tl.move(p.dur(0.6, 0.9), **{hip: 0.0, knee: 0.05, ankle: 0.0}, l_shoulder_pitch=0.0, r_shoulder_pitch=0.0)


@kind("jump", [
    "jump", "jump up", "jump in place", "do a jump", "hop up", "jump straight up", "leap up",
    "jump as high as possible", "spring up into the air", "do a vertical jump", "jump once",
    "bounce up off the ground", "jump for joy", "do a standing jump", "take a leap into the air",
    "push off and jump", "jump up off both feet", "launch yourself upward",
])
def _jump(tl: Timeline, p: Params) -> None:
    tl.hold(p.u(0.2, 0.4))
    hip, knee = p.u(0.6, 0.85), p.u(1.0, 1.3)
    arms = p.u(0.3, 0.6)  # arms swing back during the crouch
    tl.move(p.dur(0.45, 0.65), l_hip_pitch=hip, r_hip_pitch=hip, l_knee_pitch=knee, r_knee_pitch=knee,
            l_ankle_pitch=min(knee - hip, 0.45), r_ankle_pitch=min(knee - hip, 0.45),
            l_shoulder_pitch=arms, r_shoulder_pitch=arms)
    tl.hold(p.u(0.05, 0.15))
    push = p.u(-0.6, -0.4)
    tl.move(p.u(0.25, 0.32), l_hip_pitch=0.0, r_hip_pitch=0.0, l_knee_pitch=0.02, r_knee_pitch=0.02,
            l_ankle_pitch=push, r_ankle_pitch=push, l_shoulder_pitch=-p.u(1.2, 1.8), r_shoulder_pitch=-p.u(1.2, 1.8))
    tl.hold(p.u(0.1, 0.2))
    land_h, land_k = p.u(0.3, 0.5), p.u(0.5, 0.8)
    tl.move(p.u(0.25, 0.35), l_hip_pitch=land_h, r_hip_pitch=land_h, l_knee_pitch=land_k, r_knee_pitch=land_k,
            l_ankle_pitch=land_k - land_h, r_ankle_pitch=land_k - land_h)
    tl.move(p.dur(0.5, 0.7), l_hip_pitch=0.0, r_hip_pitch=0.0, l_knee_pitch=0.05, r_knee_pitch=0.05,
            l_ankle_pitch=0.0, r_ankle_pitch=0.0, l_shoulder_pitch=0.0, r_shoulder_pitch=0.0)
    tl.hold(p.u(0.2, 0.4))


# -- head and torso kinds -----------------------------------------------------------------------

@kind("nod", [
    "nod", "nod your head", "nod yes", "nod in agreement", "give a nod", "nod along", "say yes with your head",
    "nod your head up and down", "bob your head", "agree by nodding", "nod approvingly", "nod to say yes",
    "move your head up and down", "nod at me", "show agreement with a nod", "nod your head yes",
    "give an approving nod", "tip your head down and up",
], counts=(2, 3, 4), default_count=(2, 3), sizes={"small": ["slightly", "a little"], "big": ["deeply", "firmly"]})
def _nod(tl: Timeline, p: Params) -> None:
    amp = {"small": (0.4, 0.46), None: (0.5, 0.62), "big": (0.68, 0.76)}[p.size]
    start = tl.value("neck_pitch")
    tl.hold(p.u(0.1, 0.4))
    for _ in range(p.count):
        tl.move(p.dur(0.22, 0.32), neck_pitch=start + p.u(*amp))
        tl.move(p.dur(0.22, 0.32), neck_pitch=start + p.u(-0.05, 0.02))
    tl.hold(p.u(0.2, 0.5))


def _hold_away(tl: Timeline, p: Params, joint: str, sign: int, magnitude: tuple[float, float, float],
               out: tuple[float, float], back: tuple[float, float]) -> None:
    """Move one joint away from rest, hold it there, and (30% of clips) bring it back. ``magnitude``
    is (low, high, big): a big clip draws from [high, big], any other from [low, high]."""
    low, high, big = magnitude
    mag = p.u(high, big) if p.size == "big" else p.u(low, high)
    tl.hold(p.u(0.1, 0.4))
    tl.move(p.dur(*out), **{joint: sign * mag})
    tl.hold(p.u(1.5, 2.5))
    if p.rng.random() < 0.3:
        tl.move(p.dur(*back), **{joint: 0.0})


@kind("look", [
    "look {side}", "look {side} for a moment", "tilt your head {side}", "turn your gaze {side}",
    "look {side} please", "glance {side}", "point your head {side}", "face {side}",
    "lift your chin", "look at your feet", "look up at the sky", "tip your head {side}",
    "gaze {side}", "look straight {side}", "raise or lower your head to look {side}",
    "cast your eyes {side}", "turn your face {side}", "direct your gaze {side}",
], sides=("up", "down"), sizes={"big": ["as far as you can"]})
def _look(tl: Timeline, p: Params) -> None:
    # templates that name no side imply it: "lift your chin" and "look up at the sky" are up,
    # "look at your feet" is down (fixed in CAPTION_SIDE below)
    _hold_away(tl, p, "neck_pitch", 1 if p.side == "down" else -1, (0.45, 0.65, 0.76), (0.5, 0.8), (0.5, 0.8))


@kind("turn", [
    "turn {side}", "turn to the {side}", "turn your body {side}", "twist your torso to the {side}",
    "rotate to your {side}", "turn your upper body to the {side}", "face to the {side}", "look over your {side} shoulder",
    "turn around a bit", "swivel to the {side}", "rotate your waist to the {side}", "turn your chest {side}",
    "pivot your torso {side}", "turn toward the {side} side", "rotate your trunk to the {side}",
    "twist {side} at the waist", "turn your shoulders to the {side}", "swing your torso round to the {side}",
], sides=ARM_SIDES, sizes={"big": ["as far as you can"]})
def _turn(tl: Timeline, p: Params) -> None:
    _hold_away(tl, p, "waist_yaw", 1 if p.side == "left" else -1, (0.45, 0.68, 0.76), (0.6, 1.0), (0.6, 0.9))


@kind("twist", [
    "twist", "twist your torso", "twist side to side", "twist at the waist", "rotate your torso back and forth",
    "do some torso twists", "twist left and right", "swing your hips side to side", "do the twist",
    "loosen your back with twists", "rotate your upper body from side to side", "turn your waist back and forth",
    "twist your body left and right", "do waist rotations", "twist your trunk side to side",
    "do a seated style twist standing up", "swivel your torso back and forth", "alternate turning left and right",
], counts=(2, 3), default_count=(2, 3), sizes={"small": ["slightly", "gently"], "big": ["as far as you can"]})
def _twist(tl: Timeline, p: Params) -> None:
    amp = {"small": (0.33, 0.4), None: (0.45, 0.62), "big": (0.66, 0.76)}[p.size]
    a = p.u(*amp)
    first = 1 if p.rng.random() < 0.5 else -1
    tl.hold(p.u(0.1, 0.3))
    for _ in range(p.count):
        tl.move(p.dur(0.5, 0.8), waist_yaw=first * a)
        tl.move(p.dur(0.5, 0.8), waist_yaw=-first * a)
    tl.move(p.dur(0.4, 0.6), waist_yaw=0.0)
    tl.hold(p.u(0.1, 0.3))


@kind("bow", [
    "bow", "take a bow", "bow down", "bow politely", "make a bow", "bow to the audience", "bow your head and body",
    "give a respectful bow", "bend forward in a bow", "bow in greeting", "bow like a butler",
    "do a polite bow", "bow deeply", "bow to show respect", "lean forward and bow",
    "give a formal bow", "bow at the waist", "bend over in a courteous bow",
], sizes={"big": ["deeply", "low"]})
def _bow(tl: Timeline, p: Params) -> None:
    hip = p.u(0.7, 0.8) if p.size == "big" else p.u(0.5, 0.7)
    knee = p.u(0.0, 0.12)
    tl.hold(p.u(0.2, 0.4))
    tl.move(p.dur(0.8, 1.1), l_hip_pitch=hip, r_hip_pitch=hip, l_knee_pitch=knee, r_knee_pitch=knee,
            l_ankle_pitch=knee - hip, r_ankle_pitch=knee - hip, neck_pitch=p.u(0.3, 0.6))
    tl.hold(p.u(0.8, 1.5))
    tl.move(p.dur(0.8, 1.1), l_hip_pitch=0.0, r_hip_pitch=0.0, l_knee_pitch=0.05, r_knee_pitch=0.05,
            l_ankle_pitch=0.0, r_ankle_pitch=0.0, neck_pitch=0.0)
    tl.hold(p.u(0.2, 0.4))


@kind("idle", [
    "stand still", "stand", "do nothing", "stay still", "stand at rest", "wait", "stand and wait",
    "remain standing", "hold still", "stand quietly", "freeze", "keep still", "just stand there",
    "relax and stand", "stand in a neutral pose", "pause and stand calmly", "stay where you are without moving",
    "rest in a standing position",
], speeds=())
def _idle(tl: Timeline, p: Params) -> None:
    # a slight breathing-like sway of the head and arms
    for _ in range(int(p.rng.integers(1, 3))):
        tl.move(p.u(1.0, 2.0), neck_pitch=p.u(-0.06, 0.06), l_elbow_pitch=p.u(0.05, 0.15), r_elbow_pitch=p.u(0.05, 0.15))
    tl.hold(p.u(0.5, 1.5))


@kind("dance", [
    "dance", "dance a little", "bust a move", "do a little dance", "dance to the music", "groove",
    "boogie", "show me your dance moves", "dance happily", "party dance", "do a fun dance",
    "celebrate with a dance", "get down and dance", "dance like nobody is watching", "move to the rhythm",
    "do a happy dance", "dance in place", "shake it to the beat",
], default_count=(2, 3))
def _dance(tl: Timeline, p: Params) -> None:
    """Bounce the knees, swing the waist and pump the arms in time: twist plus swing_arms, bent knees.
    The arms pump in front of the body with the elbows well bent: swung back, a forearm would sweep
    through the pelvis as the waist turns."""
    a, arm, knee = p.u(0.35, 0.55), p.u(0.6, 1.0), p.u(0.35, 0.55)
    tl.hold(p.u(0.1, 0.3))
    for _ in range(p.count):
        for sign in (1, -1):
            start, half = tl.t, p.dur(0.35, 0.45)
            tl.move(half, at=start, waist_yaw=sign * a, l_shoulder_pitch=-sign * arm * 0.8 - 0.55,
                    r_shoulder_pitch=sign * arm * 0.8 - 0.55, l_elbow_pitch=p.u(1.0, 1.6), r_elbow_pitch=p.u(1.0, 1.6))
            tl.move(half / 2, at=start, l_knee_pitch=knee, r_knee_pitch=knee, l_hip_pitch=knee / 2, r_hip_pitch=knee / 2)
            tl.move(half / 2, at=start + half / 2, l_knee_pitch=0.1, r_knee_pitch=0.1, l_hip_pitch=0.05, r_hip_pitch=0.05)
    tl.move(p.dur(0.4, 0.6), waist_yaw=0.0, l_shoulder_pitch=0.0, r_shoulder_pitch=0.0,
            l_elbow_pitch=0.1, r_elbow_pitch=0.1)
    tl.hold(p.u(0.1, 0.3))


# Templates that name no side but imply one.
CAPTION_SIDE = {("look", "lift your chin"): "up", ("look", "look up at the sky"): "up",
                ("look", "look at your feet"): "down"}
