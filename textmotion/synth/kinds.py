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
from dataclasses import dataclass

import numpy as np

from ..kinds import ARM_SIDES, KindSpec, spec
from .phrasings import BACKWARD_TEMPLATES, MIN_TEMPLATES, TEMPLATES
from .posture import over_feet
from .timeline import Timeline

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
    direction: str | None = None  # "backward" for a kind that travels and has backward templates

    @property
    def backward(self) -> bool:
        return self.direction == "backward"

    def dur(self, low: float, high: float) -> float:
        """A movement duration in seconds, scaled by the tempo."""
        return float(self.rng.uniform(low, high)) * self.speed_factor

    def u(self, low: float, high: float) -> float:
        return float(self.rng.uniform(low, high))


@dataclass
class Kind:
    """A kind's facts (``textmotion.kinds``), its program and its caption templates."""

    spec: KindSpec
    program: Callable[[Timeline, Params], None]
    templates: list[str]
    # the templates of its backward travel; empty where its program only goes forward or on the spot
    backward_templates: list[str]

    @property
    def name(self) -> str:
        return self.spec.name


KINDS: dict[str, Kind] = {}


def kind(name: str) -> Callable:
    """Register the program of the kind ``name`` of the registry; its caption templates are
    ``phrasings.TEMPLATES[name]`` (and ``phrasings.BACKWARD_TEMPLATES[name]`` where its program
    honours ``Params.direction``)."""

    def register(program: Callable[[Timeline, Params], None]) -> Callable:
        templates = TEMPLATES[name]
        if len(templates) < MIN_TEMPLATES:
            raise ValueError(f"kind {name!r} needs at least {MIN_TEMPLATES} caption templates, has {len(templates)}")
        KINDS[name] = Kind(spec(name), program, templates, BACKWARD_TEMPLATES.get(name, []))
        return program

    return register


def _sided(side: str | None) -> str:
    """The side of a sided kind's program: ``draw_tags`` always gives those one."""
    if side is None:
        raise ValueError("this kind's program needs a side")
    return side


def _arm(side: str | None) -> tuple[str, str, str]:
    s = _sided(side)[0]
    return f"{s}_shoulder_pitch", f"{s}_shoulder_yaw", f"{s}_elbow_pitch"


def _leg(side: str | None) -> tuple[str, str, str]:
    s = _sided(side)[0]
    return f"{s}_hip_pitch", f"{s}_knee_pitch", f"{s}_ankle_pitch"


def _both(**angles: float) -> dict[str, float]:
    """``hip_pitch=0.9`` -> that joint of both sides (``l_hip_pitch``, ``r_hip_pitch``) at that angle."""
    return {f"{s}_{name}": angle for name, angle in angles.items() for s in "lr"}


def _stand(tl: Timeline, p: Params, **angles: float) -> dict[str, float]:
    """Keys for ``tl.move`` that bring the legs back to standing (knees a little bent) over the
    feet, with ``angles`` of the joints that move at the same time."""
    knees = {"l_knee_pitch": p.u(0.03, 0.08), "r_knee_pitch": p.u(0.03, 0.08)}
    return over_feet(tl, l_hip_pitch=0.0, r_hip_pitch=0.0, **knees, **angles)


def _other(side: str | None) -> str:
    return "right" if _sided(side) == "left" else "left"


def _arms(side: str | None) -> list[str]:
    return ["left", "right"] if side == "both" else [_sided(side)]


# -- arm kinds --------------------------------------------------------------------------------


@kind("wave")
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


@kind("raise")
def _raise(tl: Timeline, p: Params) -> None:
    low = -1.97 if p.size == "big" else -1.85
    high = -1.9 if p.size == "big" else -1.5
    tl.hold(p.u(0.1, 0.5))
    start, duration = tl.t, p.dur(0.6, 1.1)
    for side in _arms(p.side):
        sp, sy, el = _arm(side)
        tl.move(duration, at=start, **{sp: p.u(low, high), el: p.u(0.0, 0.3), sy: p.u(-0.2, 0.2)})
    tl.hold(p.u(1.2, 2.5))


@kind("lower")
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


@kind("point")
def _point(tl: Timeline, p: Params) -> None:
    sp, sy, el = _arm(p.side)
    tl.hold(p.u(0.1, 0.4))
    tl.move(p.dur(0.5, 0.9), **{sp: p.u(-1.8, -1.3), el: p.u(0.0, 0.3), sy: p.u(-0.2, 0.2)})
    tl.hold(p.u(1.5, 2.5))
    if p.rng.random() < 0.5:
        tl.move(p.dur(0.5, 0.8), **{sp: p.u(-0.1, 0.05), el: p.u(0.05, 0.2), sy: 0.0})
        tl.hold(p.u(0.1, 0.3))


@kind("reach_up")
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
        tl.move(p.dur(0.7, 1.0), **(_stand(tl, p, **rest) if p.size == "big" else rest))


@kind("clap")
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


@kind("punch")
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


@kind("swing_arms")
def _swing_arms(tl: Timeline, p: Params) -> None:
    amp = {"small": (0.35, 0.45), None: (0.5, 0.8), "big": (0.9, 1.1)}[p.size]
    a = p.u(*amp)
    tl.hold(p.u(0.1, 0.3))
    for _i in range(p.count):
        for sign in (1, -1):
            tl.move(
                p.dur(0.35, 0.5),
                l_shoulder_pitch=-sign * a,
                r_shoulder_pitch=sign * a,
                l_elbow_pitch=p.u(0.1, 0.4),
                r_elbow_pitch=p.u(0.1, 0.4),
            )
    tl.move(p.dur(0.35, 0.5), l_shoulder_pitch=0.0, r_shoulder_pitch=0.0)
    tl.hold(p.u(0.1, 0.3))


# -- leg kinds ---------------------------------------------------------------------------------


def _gait(
    tl: Timeline, p: Params, hip: tuple[float, float], knee: tuple[float, float], arm: float, half: float
) -> None:
    """Walk or march in place: the hips alternate, each knee bends as its leg swings (forward, or
    back for ``p.backward``, so that the planted foot's hip sweeps the other way and carries the
    pelvis with it), each arm swings with the opposite leg. Keys sit where each joint turns (zero
    velocity)."""
    (hip_back, hip_front), (knee_stance, knee_swing) = hip, knee
    # The knee must bend and straighten within one half-step: slow the gait rather than the knee.
    half = max(half, 2 * 1.875 * (knee_swing - knee_stance) / 8.5, 1.875 * (hip_front - hip_back) / 7.0)
    t = tl.t + p.u(0.1, 0.3)
    lead = p.rng.choice(ARM_SIDES)
    order = [lead, _other(lead)]
    for i in range(2 * p.count):
        swing, planted = order[i % 2], order[(i + 1) % 2]
        front, back = (planted, swing) if p.backward else (swing, planted)
        hf, _, _ = _leg(front)
        hb, _, _ = _leg(back)
        ks, kp = _leg(swing)[1], _leg(planted)[1]
        tl.key(t + half / 2, **{ks: knee_swing + p.u(-0.05, 0.05)})  # mid-swing: knee at its peak
        tl.key(
            t + half,
            **{
                hf: hip_front + p.u(-0.05, 0.05),
                hb: hip_back + p.u(-0.03, 0.03),
                ks: knee_stance,
                kp: knee_stance,
                _arm(back)[0]: -arm,
                _arm(front)[0]: arm * 0.5,
            },
        )
        t += half
    tl.t = t
    tl.move(
        p.dur(0.4, 0.6),
        l_hip_pitch=0.0,
        r_hip_pitch=0.0,
        l_knee_pitch=0.05,
        r_knee_pitch=0.05,
        l_shoulder_pitch=0.0,
        r_shoulder_pitch=0.0,
    )
    tl.hold(p.u(0.1, 0.3))


@kind("walk")
def _walk(tl: Timeline, p: Params) -> None:
    reach = {"small": (0.25, 0.3), None: (0.3, 0.45), "big": (0.5, 0.6)}[p.size]
    front = p.u(*reach)
    _gait(
        tl,
        p,
        hip=(-p.u(0.17, 0.25), front),
        knee=(p.u(0.05, 0.15), p.u(0.55, 0.9)),
        arm=p.u(0.3, 0.5),
        half=p.dur(0.45, 0.6),
    )


@kind("march")
def _march(tl: Timeline, p: Params) -> None:
    _gait(
        tl,
        p,
        hip=(p.u(-0.05, 0.05), p.u(0.95, 1.15)),
        knee=(p.u(0.05, 0.15), p.u(1.2, 1.4)),
        arm=p.u(0.7, 0.9),
        half=p.dur(0.5, 0.65),
    )


@kind("squat")
def _squat(tl: Timeline, p: Params) -> None:
    tl.hold(p.u(0.1, 0.4))
    for _ in range(p.count):
        hip = p.u(0.95, 1.05) if p.size == "big" else p.u(0.8, 0.95)
        knee = hip + p.u(0.3, 0.45)
        arms = p.u(-1.5, -1.1)  # reaching forward, as a counterweight
        # the trunk leans in over the knees as far as keeps the body over the feet
        tl.move(
            p.dur(0.8, 1.1),
            **over_feet(tl, fold=0.2, **_both(hip_pitch=hip, knee_pitch=knee, shoulder_pitch=arms)),
        )
        tl.hold(p.u(0.1, 0.4))
        tl.move(p.dur(0.8, 1.1), **_stand(tl, p, l_shoulder_pitch=0.0, r_shoulder_pitch=0.0))
        tl.hold(p.u(0.1, 0.3))


@kind("kick")
def _kick(tl: Timeline, p: Params) -> None:
    hip, knee, ankle = _leg(p.side)
    tl.hold(p.u(0.2, 0.5))
    for _ in range(p.count):
        tl.move(p.dur(0.3, 0.45), **{hip: p.u(0.3, 0.45), knee: p.u(0.9, 1.3)})  # chamber
        top = p.u(1.1, 1.19) if p.size == "big" else p.u(0.95, 1.1)
        tl.move(
            0.22 if p.speed == "fast" else p.u(0.26, 0.32), **{hip: top, knee: p.u(0.0, 0.2), ankle: p.u(-0.4, -0.2)}
        )
        tl.hold(p.u(0.0, 0.15))
        tl.move(p.dur(0.5, 0.7), **_stand(tl, p))
        tl.hold(p.u(0.2, 0.5))


@kind("step")
def _step(tl: Timeline, p: Params) -> None:
    """Steps forward from a standing start, leading with ``side``; more than one alternate legs.
    Backwards (``_step_back``), the leading foot is set down behind."""
    tl.hold(p.u(0.2, 0.5))
    for i in range(p.count):
        hip, knee, ankle = _leg(p.side if i % 2 == 0 else _other(p.side))
        ohip, oknee, oankle = _leg(_other(p.side) if i % 2 == 0 else p.side)
        if p.backward:
            _step_back(tl, p, (hip, knee, ankle), (ohip, oknee, oankle))
        else:
            tl.move(p.dur(0.3, 0.45), **{hip: p.u(0.5, 0.65), knee: p.u(0.4, 0.6)})
            tl.move(
                p.dur(0.3, 0.45),
                **{
                    hip: p.u(0.32, 0.42),
                    knee: p.u(0.05, 0.12),
                    ankle: p.u(0.0, 0.1),
                    ohip: -p.u(0.2, 0.3),
                    oknee: p.u(0.05, 0.12),
                    oankle: p.u(0.1, 0.25),
                },
            )
        tl.hold(p.u(0.6, 1.5) if i == p.count - 1 else p.u(0.1, 0.3))


def _step_back(tl: Timeline, p: Params, lead: tuple[str, str, str], other: tuple[str, str, str]) -> None:
    """One step back: the leading foot leaves the floor (a foot swept back while it still bears
    the weight would carry the pelvis forward), goes back as the standing leg's hip flexes, which
    carries the pelvis back over it, its ankle turning as much the other way to keep the sole
    flat, and is set down behind."""
    (hip, knee, ankle), (ohip, oknee, oankle) = lead, other
    # the ankle lifts the toes as the knee bends: a toe dipping below the standing sole would bear the weight
    tl.move(p.dur(0.15, 0.2), **{knee: p.u(0.6, 0.8), ankle: p.u(0.35, 0.45)})
    tl.move(
        p.dur(0.25, 0.35),
        **{hip: -p.u(0.1, 0.2), ohip: p.u(0.1, 0.15), oknee: p.u(0.05, 0.12), oankle: -p.u(0.0, 0.05)},
    )
    tl.move(
        p.dur(0.35, 0.5),
        **{
            hip: -p.u(0.36, 0.44),
            knee: p.u(0.05, 0.12),
            ankle: p.u(0.25, 0.35),
            ohip: p.u(0.32, 0.4),
            oknee: p.u(0.05, 0.12),
            oankle: -p.u(0.15, 0.22),
        },
    )


@kind("balance")
def _balance(tl: Timeline, p: Params) -> None:
    hip, knee, ankle = _leg(_other(p.side))  # the lifted leg
    tl.hold(p.u(0.2, 0.4))
    arms = {"l_shoulder_pitch": p.u(-0.9, -0.4), "r_shoulder_pitch": p.u(-0.9, -0.4)}
    tl.move(p.dur(0.6, 0.9), **{hip: p.u(0.6, 1.0), knee: p.u(0.8, 1.4), ankle: p.u(-0.2, 0.2)}, **arms)
    tl.hold(p.u(1.8, 3.0))
    if p.rng.random() < 0.4:
        tl.move(p.dur(0.6, 0.9), **_stand(tl, p, l_shoulder_pitch=0.0, r_shoulder_pitch=0.0))


@kind("jump")
def _jump(tl: Timeline, p: Params) -> None:
    tl.hold(p.u(0.1, 0.3))
    for _ in range(p.count):
        hip, knee = p.u(0.6, 0.85), p.u(1.0, 1.3)
        arms = p.u(0.3, 0.6)  # arms swing back during the crouch
        tl.move(
            p.dur(0.45, 0.65),
            **over_feet(tl, fold=0.2, **_both(hip_pitch=hip, knee_pitch=knee, shoulder_pitch=arms)),
        )
        tl.hold(p.dur(0.05, 0.12))
        push = p.u(-0.6, -0.4)
        tl.move(
            p.u(0.25, 0.32),
            l_hip_pitch=0.0,
            r_hip_pitch=0.0,
            l_knee_pitch=0.02,
            r_knee_pitch=0.02,
            l_ankle_pitch=push,
            r_ankle_pitch=push,
            l_shoulder_pitch=-p.u(1.2, 1.8),
            r_shoulder_pitch=-p.u(1.2, 1.8),
        )
        tl.hold(p.u(0.1, 0.2))
        land_h, land_k = p.u(0.3, 0.5), p.u(0.5, 0.65)
        tl.move(
            p.u(0.22, 0.3),
            **over_feet(tl, **_both(hip_pitch=land_h, knee_pitch=land_k)),
        )
        tl.move(p.dur(0.5, 0.7), **_stand(tl, p, l_shoulder_pitch=0.0, r_shoulder_pitch=0.0))
        tl.hold(p.dur(0.15, 0.35))


# -- head and torso kinds -----------------------------------------------------------------------


@kind("nod")
def _nod(tl: Timeline, p: Params) -> None:
    amp = {"small": (0.4, 0.46), None: (0.5, 0.62), "big": (0.68, 0.76)}[p.size]
    start = tl.value("neck_pitch")
    tl.hold(p.u(0.1, 0.4))
    for _ in range(p.count):
        tl.move(p.dur(0.22, 0.32), neck_pitch=start + p.u(*amp))
        tl.move(p.dur(0.22, 0.32), neck_pitch=start + p.u(-0.05, 0.02))
    tl.hold(p.u(0.2, 0.5))


def _hold_away(
    tl: Timeline,
    p: Params,
    joint: str,
    sign: int,
    magnitude: tuple[float, float, float],
    out: tuple[float, float],
    back: tuple[float, float],
) -> None:
    """Move one joint away from rest, hold it there, and (30% of clips) bring it back. ``magnitude``
    is (low, high, big): a big clip draws from [high, big], any other from [low, high]."""
    low, high, big = magnitude
    mag = p.u(high, big) if p.size == "big" else p.u(low, high)
    tl.hold(p.u(0.1, 0.4))
    tl.move(p.dur(*out), **{joint: sign * mag})
    tl.hold(p.u(1.5, 2.5))
    if p.rng.random() < 0.3:
        tl.move(p.dur(*back), **{joint: 0.0})


@kind("look")
def _look(tl: Timeline, p: Params) -> None:
    # templates that name no side may imply it ("lift your chin"): phrasings.IMPLIED_SIDE
    _hold_away(tl, p, "neck_pitch", 1 if p.side == "down" else -1, (0.45, 0.65, 0.76), (0.5, 0.8), (0.5, 0.8))


@kind("turn")
def _turn(tl: Timeline, p: Params) -> None:
    _hold_away(tl, p, "waist_yaw", 1 if p.side == "left" else -1, (0.45, 0.68, 0.76), (0.6, 1.0), (0.6, 0.9))


@kind("twist")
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


@kind("bow")
def _bow(tl: Timeline, p: Params) -> None:
    # a slow bow takes 2.6-4.1 s: four or five of them are quick nods of the trunk, so that they fit
    # one 10-s clip (people bow quickly when they bow again and again, too)
    pace = 1.0 if p.count <= 3 else 0.55
    tl.hold(p.u(0.2, 0.4))
    for _ in range(p.count):
        hip = p.u(0.7, 0.8) if p.size == "big" else p.u(0.5, 0.7)
        knee = p.u(0.0, 0.12)
        # the trunk tips forward over straight legs, the hips going back to keep the body over the feet
        tl.move(
            pace * p.dur(0.8, 1.1),
            **over_feet(tl, **_both(hip_pitch=hip, knee_pitch=knee), neck_pitch=p.u(0.3, 0.6)),
        )
        tl.hold(pace * p.u(0.8, 1.5))
        tl.move(pace * p.dur(0.8, 1.1), **_stand(tl, p, neck_pitch=0.0))
        tl.hold(p.u(0.2, 0.4))


@kind("idle")
def _idle(tl: Timeline, p: Params) -> None:
    # a slight breathing-like sway of the head and arms
    for _ in range(int(p.rng.integers(1, 3))):
        tl.move(
            p.u(1.0, 2.0), neck_pitch=p.u(-0.06, 0.06), l_elbow_pitch=p.u(0.05, 0.15), r_elbow_pitch=p.u(0.05, 0.15)
        )
    tl.hold(p.u(0.5, 1.5))


@kind("dance")
def _dance(tl: Timeline, p: Params) -> None:
    """Bounce the knees, swing the waist and pump the arms in time: twist plus swing_arms, bent knees.
    The arms pump in front of the body with the elbows well bent: swung back, a forearm would sweep
    through the pelvis as the waist turns."""
    a, arm, knee = p.u(0.35, 0.55), p.u(0.6, 1.0), p.u(0.35, 0.55)
    tl.hold(p.u(0.1, 0.3))
    for _ in range(p.count):
        for sign in (1, -1):
            start, half = tl.t, p.dur(0.35, 0.45)
            tl.move(
                half,
                at=start,
                waist_yaw=sign * a,
                l_shoulder_pitch=-sign * arm * 0.8 - 0.55,
                r_shoulder_pitch=sign * arm * 0.8 - 0.55,
                l_elbow_pitch=p.u(1.0, 1.6),
                r_elbow_pitch=p.u(1.0, 1.6),
            )
            tl.move(half / 2, at=start, **over_feet(tl, **_both(knee_pitch=knee, hip_pitch=knee / 2)))
            tl.move(half / 2, at=start + half / 2, **over_feet(tl, **_both(knee_pitch=0.1, hip_pitch=0.05)))
    tl.move(
        p.dur(0.4, 0.6), waist_yaw=0.0, l_shoulder_pitch=0.0, r_shoulder_pitch=0.0, l_elbow_pitch=0.1, r_elbow_pitch=0.1
    )
    tl.hold(p.u(0.1, 0.3))
