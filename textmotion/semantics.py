"""Rule checks of what each motion kind means in joint space.

These are the foundation issue's table, written as code: the synthetic library must always
satisfy them (tested), and the evaluator scores generated motions with them (semantic and side
accuracy, repetition counts). Each check returns the list of conditions that failed; an empty
list means the motion is that kind, on that side.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .motion import Motion
from .robot import JOINT_INDEX

HELD = 0.4  # "held" = for at least this share of the clip


def zigzag(x: np.ndarray, threshold: float) -> list[tuple[int, int, float]]:
    """Monotone swings of at least ``threshold``: (start frame, end frame, signed size).

    A swing ends where the signal turns back by at least ``threshold`` (hysteresis), so noise
    smaller than the threshold never splits or adds swings.
    """
    swings: list[tuple[int, int, float]] = []
    if len(x) == 0:
        return swings
    lo_i = hi_i = 0
    trend = 0  # 0 until the first swing is found, then +1 rising or -1 falling
    pivot = 0
    for i in range(1, len(x)):
        v = x[i]
        if trend == 0:
            if v > x[hi_i]:
                hi_i = i
            if v < x[lo_i]:
                lo_i = i
            if x[hi_i] - x[lo_i] >= threshold:
                trend = 1 if hi_i > lo_i else -1
                pivot = lo_i if trend == 1 else hi_i
                ext = hi_i if trend == 1 else lo_i
        elif trend == 1:
            if v > x[ext]:
                ext = i
            elif x[ext] - v >= threshold:
                swings.append((pivot, ext, float(x[ext] - x[pivot])))
                pivot, ext, trend = ext, i, -1
        else:
            if v < x[ext]:
                ext = i
            elif v - x[ext] >= threshold:
                swings.append((pivot, ext, float(x[ext] - x[pivot])))
                pivot, ext, trend = ext, i, 1
    if trend != 0 and abs(x[ext] - x[pivot]) >= threshold:
        swings.append((pivot, ext, float(x[ext] - x[pivot])))
    return swings


def oscillations(x: np.ndarray, threshold: float, relative: float = 0.6) -> int:
    """Back-and-forth repetitions: swings of at least ``threshold`` and of ``relative`` times the
    signal's range (so the half swings into and out of an oscillation do not count), paired."""
    if len(x) < 2:
        return 0
    swings = zigzag(x, max(threshold, relative * float(np.ptp(x))))
    return (len(swings) + 1) // 2


def _corr(a: np.ndarray, b: np.ndarray) -> float:
    if np.std(a) < 1e-6 or np.std(b) < 1e-6:
        return 0.0
    return float(np.corrcoef(a, b)[0, 1])


class _Q:
    """Joint access by short names: q["l_hip_pitch"], q.arm("left") -> (pitch, yaw, elbow)."""

    def __init__(self, motion: Motion):
        self.p = motion.positions.astype(np.float64)
        self.fps = motion.fps

    def __getitem__(self, name: str) -> np.ndarray:
        return self.p[:, JOINT_INDEX[name]]

    def arm(self, side: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        s = side[0]
        return self[f"{s}_shoulder_pitch"], self[f"{s}_shoulder_yaw"], self[f"{s}_elbow_pitch"]

    def leg(self, side: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        s = side[0]
        return self[f"{s}_hip_pitch"], self[f"{s}_knee_pitch"], self[f"{s}_ankle_pitch"]


def _other(side: str) -> str:
    return "right" if side == "left" else "left"


def _need(failures: list[str], ok: bool, what: str) -> None:
    if not ok:
        failures.append(what)


CHECKS: dict[str, Callable[[_Q, str | None], list[str]]] = {}


def _check(name: str):
    def register(fn):
        CHECKS[name] = fn
        return fn
    return register


def _wave_cycles(q: _Q, side: str) -> int:
    sp, sy, el = q.arm(side)
    up = sp <= -1.0
    if up.sum() < 2:
        return 0
    return max(oscillations(sy[up], 0.3), oscillations(el[up], 0.3))


@_check("wave")
def _wave(q: _Q, side: str | None) -> list[str]:
    f: list[str] = []
    sp, _, _ = q.arm(side)
    _need(f, (sp <= -1.0).mean() >= HELD, f"{side} shoulder_pitch <= -1.0 held")
    _need(f, _wave_cycles(q, side) >= 2, f">= 2 oscillations of the {side} shoulder_yaw or elbow")
    _need(f, q.arm(_other(side))[0].min() > -0.8, f"{_other(side)} arm stays down")
    return f


@_check("raise")
def _raise(q: _Q, side: str | None) -> list[str]:
    f: list[str] = []
    arms = ["left", "right"] if side == "both" else [side]
    for s in arms:
        _need(f, (q.arm(s)[0] <= -1.4).mean() >= HELD, f"{s} shoulder_pitch <= -1.4 held")
    if side != "both":
        _need(f, q.arm(_other(side))[0].min() > -0.8, f"{_other(side)} arm stays down")
    return f


@_check("lower")
def _lower(q: _Q, side: str | None) -> list[str]:
    f: list[str] = []
    tail = slice(int(0.6 * len(q.p)), None)
    for s in (["left", "right"] if side == "both" else [side]):
        _need(f, q.arm(s)[0][tail].min() >= -0.45, f"{s} arm at the side over the last 40%")
    return f


@_check("point")
def _point(q: _Q, side: str | None) -> list[str]:
    f: list[str] = []
    sp, _, el = q.arm(side)
    _need(f, ((sp >= -1.95) & (sp <= -1.15) & (el <= 0.45)).mean() >= HELD,
          f"{side} shoulder_pitch in [-1.95, -1.15] with elbow <= 0.45, held")
    _need(f, q.arm(_other(side))[0].min() > -0.8, f"{_other(side)} arm stays down")
    return f


@_check("reach_up")
def _reach_up(q: _Q, side: str | None) -> list[str]:
    (lp, _, le), (rp, _, re) = q.arm("left"), q.arm("right")
    both = (lp <= -1.7) & (rp <= -1.7) & (le <= 0.5) & (re <= 0.5)
    return [] if both.mean() >= 0.25 else ["both shoulder_pitch <= -1.7 with elbows <= 0.5"]


def _clap_cycles(q: _Q, side: str) -> int:
    _, sy, el = q.arm(side)
    return max(oscillations(sy, 0.2), oscillations(el, 0.2))


@_check("clap")
def _clap(q: _Q, side: str | None) -> list[str]:
    f: list[str] = []
    lp, rp = q.arm("left")[0], q.arm("right")[0]
    _need(f, ((lp <= -0.9) & (rp <= -0.9)).mean() >= HELD, "both shoulder_pitch <= -0.9 held")
    _need(f, min(_clap_cycles(q, "left"), _clap_cycles(q, "right")) >= 3, ">= 3 closing/opening cycles of both arms")
    return f


def _punches(q: _Q, side: str) -> int:
    """Elbow extensions from >= 1.0 to <= 0.4 within 0.4 s with the shoulder at <= -1.0."""
    sp, _, el = q.arm(side)
    window = int(round(0.4 * q.fps))
    count, last = 0, -window
    for j in np.flatnonzero((el <= 0.4) & (sp <= -1.0)):
        i0 = max(0, j - window)
        bent = np.flatnonzero(el[i0:j] >= 1.0)
        if len(bent) and (sp[i0 + bent[-1]:j + 1] <= -1.0).all() and i0 + bent[-1] > last:
            count += 1
            last = j
    return count


@_check("punch")
def _punch(q: _Q, side: str | None) -> list[str]:
    f: list[str] = []
    _need(f, _punches(q, side) >= 1, f"{side} elbow from >= 1.0 to <= 0.4 within 0.4 s, shoulder <= -1.0")
    _need(f, _punches(q, _other(side)) == 0, f"no {_other(side)} punch")
    return f


def _gait(q: _Q, f: list[str]) -> None:
    (lh, lk, _), (rh, rk, _) = q.leg("left"), q.leg("right")
    _need(f, _corr(lh, rh) <= -0.4, "hips in anti-phase (correlation <= -0.4)")
    for s, h in (("left", lh), ("right", rh)):
        _need(f, oscillations(h, 0.35) >= 2, f"{s} hip >= 2 strides of range >= 0.35")
    _need(f, min(lk.max(), rk.max()) >= 0.4, "knees >= 0.4 in swing")
    _need(f, _corr(lh, q["l_shoulder_pitch"]) >= 0.3 and _corr(rh, q["r_shoulder_pitch"]) >= 0.3,
          "arms swing opposite to the legs")


@_check("walk")
def _walk(q: _Q, side: str | None) -> list[str]:
    f: list[str] = []
    _gait(q, f)
    return f


@_check("march")
def _march(q: _Q, side: str | None) -> list[str]:
    f: list[str] = []
    _gait(q, f)
    (lh, lk, _), (rh, rk, _) = q.leg("left"), q.leg("right")
    _need(f, min(lh.max(), rh.max()) >= 0.9, "hips >= 0.9 at the top")
    _need(f, min(lk.max(), rk.max()) >= 1.1, "knees >= 1.1 at the top")
    return f


def _squats(q: _Q) -> int:
    return oscillations((q["l_knee_pitch"] + q["r_knee_pitch"]) / 2, 0.6)


@_check("squat")
def _squat(q: _Q, side: str | None) -> list[str]:
    f: list[str] = []
    (lh, lk, _), (rh, rk, _) = q.leg("left"), q.leg("right")
    _need(f, ((lk >= 1.0) & (rk >= 1.0) & (lh >= 0.7) & (rh >= 0.7)).any(), "knees >= 1.0 and hips >= 0.7 together")
    _need(f, _corr(lk, rk) >= 0.8, "knees symmetric (correlation >= 0.8)")
    _need(f, _squats(q) >= 1, "a descent of >= 0.6")
    return f


@_check("kick")
def _kick(q: _Q, side: str | None) -> list[str]:
    f: list[str] = []
    hip = q.leg(side)[0]
    speed = np.diff(hip) * q.fps
    _need(f, hip.max() >= 0.9, f"{side} hip reaches >= 0.9")
    _need(f, speed.max() >= 2.5, f"{side} hip at >= 2.5 rad/s")
    _need(f, np.ptp(q.leg(_other(side))[0]) < 0.4, f"{_other(side)} hip moves < 0.4")
    return f


def _first_above(x: np.ndarray, value: float) -> float:
    idx = np.flatnonzero(x > value)
    return float(idx[0]) if len(idx) else float("inf")


@_check("step")
def _step(q: _Q, side: str | None) -> list[str]:
    f: list[str] = []
    hip, knee, _ = q.leg(side)
    other = q.leg(_other(side))[0]
    lead = _first_above(hip, 0.3)
    _need(f, lead < _first_above(other, 0.3), f"{side} hip passes 0.3 first")
    _need(f, knee.max() >= 0.25, f"{side} knee bends >= 0.25")
    _need(f, max(hip.max(), other.max()) < 1.0, "hips stay < 1.0")
    return f


@_check("balance")
def _balance(q: _Q, side: str | None) -> list[str]:
    sh, sk, _ = q.leg(side)
    oh, ok, _ = q.leg(_other(side))
    held = (sh <= 0.35) & (sk <= 0.35) & (oh >= 0.5) & (ok >= 0.6)
    return [] if held.mean() >= HELD else [f"stand on the {side} leg with the other lifted, held"]


def _nods(q: _Q) -> int:
    return oscillations(q["neck_pitch"], 0.25)


@_check("nod")
def _nod(q: _Q, side: str | None) -> list[str]:
    f: list[str] = []
    _need(f, _nods(q) >= 2, ">= 2 neck oscillations of >= 0.25")
    _need(f, np.ptp(q["neck_pitch"]) >= 0.35, "neck range >= 0.35")
    return f


def _held_beyond(q: _Q, joint: str, positive: bool, limit: float = 0.35) -> list[str]:
    """The joint held at >= ``limit`` (``positive``) or <= -``limit``."""
    x = q[joint]
    held = (x >= limit) if positive else (x <= -limit)
    return [] if held.mean() >= HELD else [f"{joint} {'>= ' if positive else '<= -'}{limit:g} held"]


@_check("look")
def _look(q: _Q, side: str | None) -> list[str]:
    return _held_beyond(q, "neck_pitch", side == "down")


@_check("turn")
def _turn(q: _Q, side: str | None) -> list[str]:
    return _held_beyond(q, "waist_yaw", side == "left")


def _twists(q: _Q) -> int:
    return oscillations(q["waist_yaw"], 0.4)


@_check("twist")
def _twist(q: _Q, side: str | None) -> list[str]:
    f: list[str] = []
    waist = q["waist_yaw"]
    _need(f, len(zigzag(waist, 0.4)) >= 2, ">= 2 waist swings of >= 0.4")
    _need(f, np.ptp(waist) >= 0.6, "waist range >= 0.6")
    return f


@_check("bow")
def _bow(q: _Q, side: str | None) -> list[str]:
    f: list[str] = []
    (lh, lk, _), (rh, rk, _) = q.leg("left"), q.leg("right")
    bowed = (lh >= 0.45) & (rh >= 0.45) & (lk <= 0.4) & (rk <= 0.4)
    _need(f, bowed.mean() >= 0.2, "hips >= 0.45 with knees <= 0.4 for >= 20% of the clip")
    _need(f, bowed.any() and q["neck_pitch"][bowed].mean() >= 0.2, "head down while bowed")
    return f


@_check("idle")
def _idle(q: _Q, side: str | None) -> list[str]:
    f: list[str] = []
    _need(f, np.ptp(q.p, axis=0).max() <= 0.2, "every joint's range <= 0.2")
    _need(f, np.abs(q.p).max() <= 0.35, "every joint within 0.35 of zero")
    return f


@_check("jump")
def _jump(q: _Q, side: str | None) -> list[str]:
    crouch = np.flatnonzero((q["l_knee_pitch"] >= 0.7) & (q["r_knee_pitch"] >= 0.7))
    push = (q["l_knee_pitch"] <= 0.3) & (q["r_knee_pitch"] <= 0.3) & (q["l_ankle_pitch"] <= -0.3) & (q["r_ankle_pitch"] <= -0.3)
    window = int(round(0.7 * q.fps))
    for i in crouch:
        if push[i:i + window + 1].any():
            return []
    return ["knees >= 0.7, then within 0.7 s knees <= 0.3 with ankles <= -0.3"]


def _arm_swings(q: _Q) -> int:
    return min(oscillations(q["l_shoulder_pitch"], 0.3), oscillations(q["r_shoulder_pitch"], 0.3))


@_check("swing_arms")
def _swing_arms(q: _Q, side: str | None) -> list[str]:
    f: list[str] = []
    lp, rp = q["l_shoulder_pitch"], q["r_shoulder_pitch"]
    _need(f, _corr(lp, rp) <= -0.4, "shoulders in anti-phase (correlation <= -0.4)")
    _need(f, min(len(zigzag(lp, 0.3)), len(zigzag(rp, 0.3))) >= 2, ">= 2 swings of each arm")
    _need(f, max(np.ptp(q["l_hip_pitch"]), np.ptp(q["r_hip_pitch"])) < 0.25, "hips move < 0.25")
    return f


@_check("dance")
def _dance(q: _Q, side: str | None) -> list[str]:
    f: list[str] = []
    _need(f, len(zigzag(q["waist_yaw"], 0.4)) >= 2, ">= 2 waist swings of >= 0.4")
    _need(f, min(len(zigzag(q["l_knee_pitch"], 0.2)), len(zigzag(q["r_knee_pitch"], 0.2))) >= 3, ">= 3 knee bounces")
    _need(f, _corr(q["l_shoulder_pitch"], q["r_shoulder_pitch"]) <= -0.2, "arms pump in anti-phase")
    return f


# Repetitions each countable kind shows, for "twice" / "three times".
COUNTERS: dict[str, Callable[[_Q, str | None], int]] = {
    "wave": lambda q, side: _wave_cycles(q, side),
    "clap": lambda q, side: min(_clap_cycles(q, "left"), _clap_cycles(q, "right")),
    "punch": lambda q, side: _punches(q, side),
    "squat": lambda q, side: _squats(q),
    "nod": lambda q, side: _nods(q),
    "twist": lambda q, side: _twists(q),
    "swing_arms": lambda q, side: _arm_swings(q),
}


def check(motion: Motion, kind: str, side: str | None = None) -> list[str]:
    """Conditions of ``kind`` (on ``side``) that ``motion`` fails; empty when it is that motion."""
    if kind not in CHECKS:
        raise KeyError(f"unknown kind {kind!r}; known: {', '.join(sorted(CHECKS))}")
    return CHECKS[kind](_Q(motion), side)


def count(motion: Motion, kind: str, side: str | None = None) -> int:
    """How many repetitions of ``kind`` the motion shows (kinds with a counter only)."""
    return COUNTERS[kind](_Q(motion), side)


def opposite_side(kind: str, side: str | None) -> str | None:
    return {"left": "right", "right": "left", "up": "down", "down": "up"}.get(side or "", None)
