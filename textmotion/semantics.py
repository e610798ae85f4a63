"""Rule checks of what each motion kind means in joint space.

These are the foundation issue's table, written as code: the synthetic library must always
satisfy them (tested), and the evaluator scores generated motions with them (semantic and side
accuracy, repetition counts). Each check returns the list of conditions that failed; an empty
list means the motion is that kind, on that side.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .failure import Failure
from .motion import Motion
from .robot import BODY_PARTS, JOINT_INDEX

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


def local_swings(x: np.ndarray, threshold: float, fps: float, window: float = 1.0, relative: float = 0.6) -> int:
    """Swings of at least ``threshold`` that are also ``relative`` times the signal's range within
    ``window`` seconds either side: a swing is judged against its neighbours, so a small wiggle
    riding on a slow rise counts where it stands out, and the half swings into and out of an
    oscillation do not count, wherever in the clip they are."""
    w = round(window * fps)
    n = 0
    for start, end, size in zigzag(x, threshold):
        lo, hi = max(0, start - w), min(len(x), end + w + 1)
        n += abs(size) >= relative * float(np.ptp(x[lo:hi]))
    return n


def _events(start: np.ndarray, end: np.ndarray, window: int) -> int:
    """How many times a frame of ``end`` follows one of ``start`` within ``window`` frames, each
    ``start`` frame used once (a repetition needs a new start after the last end)."""
    count, last = 0, -1
    for j in np.flatnonzero(end):
        i0 = max(0, j - window, last + 1)
        if start[i0:j].any():
            count += 1
            last = int(j)
    return count


def _corr(a: np.ndarray, b: np.ndarray) -> float:
    if np.std(a) < 1e-6 or np.std(b) < 1e-6:
        return 0.0
    return float(np.corrcoef(a, b)[0, 1])


class _Q:
    """Joint access by short names: q["l_hip_pitch"], q.arm("left") -> (pitch, yaw, elbow)."""

    def __init__(self, motion: Motion, count: int | None = None, direction: str | None = None):
        self.p = motion.positions.astype(np.float64)
        self.fps = motion.fps
        self.count = count
        self.backward = direction == "backward"  # a travel done backwards ("step back")

    def reps(self, default: int) -> int:
        """The repetitions a check asks for: the count the words named, else the kind's minimum."""
        return default if self.count is None else self.count

    def frames(self, seconds: float) -> int:
        return round(seconds * self.fps)

    def __getitem__(self, name: str) -> np.ndarray:
        return self.p[:, JOINT_INDEX[name]]

    def arm(self, side: str | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        s = _sided(side)[0]
        return self[f"{s}_shoulder_pitch"], self[f"{s}_shoulder_yaw"], self[f"{s}_elbow_pitch"]

    def leg(self, side: str | None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        s = _sided(side)[0]
        return self[f"{s}_hip_pitch"], self[f"{s}_knee_pitch"], self[f"{s}_ankle_pitch"]


def _sided(side: str | None) -> str:
    """The side of a check of a sided kind ("wave", "kick"): those always get one."""
    if side is None:
        raise ValueError("this kind's check needs a side (left or right)")
    return side


def _other(side: str | None) -> str:
    return "right" if _sided(side) == "left" else "left"


def _need(failures: list[Failure], ok: bool | np.bool_, what: str, about: str | None = None) -> None:
    """``what`` failed unless ``ok``; ``about``: the body part (``robot.BODY_PARTS``) the condition
    is about, where it is not the kind's own (a walk's "arms swing opposite to the legs")."""
    if not ok:
        failures.append(Failure("words", what, tuple(BODY_PARTS[about]) if about else ()))


def _only(ok: bool | np.bool_, what: str) -> list[Failure]:
    """A check of one condition: ``what`` failed unless ``ok``."""
    f: list[Failure] = []
    _need(f, ok, what)
    return f


CHECKS: dict[str, Callable[[_Q, str | None], list[Failure]]] = {}


def _check(name: str):
    def register(fn):
        CHECKS[name] = fn
        return fn

    return register


def _wave_cycles(q: _Q, side: str | None) -> int:
    sp, sy, el = q.arm(side)
    up = sp <= -1.0
    if up.sum() < 2:
        return 0
    return max(oscillations(sy[up], 0.3), oscillations(el[up], 0.3))


@_check("wave")
def _wave(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    sp, _, _ = q.arm(side)
    _need(f, (sp <= -1.0).mean() >= HELD, f"{side} shoulder_pitch <= -1.0 held")
    _need(f, _wave_cycles(q, side) >= q.reps(2), f">= {q.reps(2)} oscillations of the {side} shoulder_yaw or elbow")
    _need(f, q.arm(_other(side))[0].min() > -0.8, f"{_other(side)} arm stays down", f"{_other(side)}_arm")
    return f


@_check("raise")
def _raise(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    arms = ["left", "right"] if side == "both" else [side]
    for s in arms:
        _need(f, (q.arm(s)[0] <= -1.4).mean() >= HELD, f"{s} shoulder_pitch <= -1.4 held")
    if side != "both":
        _need(f, q.arm(_other(side))[0].min() > -0.8, f"{_other(side)} arm stays down", f"{_other(side)}_arm")
    return f


@_check("lower")
def _lower(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    tail = slice(int(0.6 * len(q.p)), None)
    for s in ["left", "right"] if side == "both" else [side]:
        _need(f, q.arm(s)[0][tail].min() >= -0.45, f"{s} arm at the side over the last 40%")
    return f


@_check("point")
def _point(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    sp, _, el = q.arm(side)
    _need(
        f,
        ((sp >= -1.95) & (sp <= -1.15) & (el <= 0.45)).mean() >= HELD,
        f"{side} shoulder_pitch in [-1.95, -1.15] with elbow <= 0.45, held",
    )
    _need(f, q.arm(_other(side))[0].min() > -0.8, f"{_other(side)} arm stays down", f"{_other(side)}_arm")
    return f


@_check("reach_up")
def _reach_up(q: _Q, side: str | None) -> list[Failure]:
    (lp, _, le), (rp, _, re) = q.arm("left"), q.arm("right")
    both = (lp <= -1.7) & (rp <= -1.7) & (le <= 0.5) & (re <= 0.5)
    return _only(both.mean() >= 0.25, "both shoulder_pitch <= -1.7 with elbows <= 0.5")


def _clap_cycles(q: _Q, side: str) -> int:
    _, sy, el = q.arm(side)
    return max(oscillations(sy, 0.2), oscillations(el, 0.2))


@_check("clap")
def _clap(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    lp, rp = q.arm("left")[0], q.arm("right")[0]
    _need(f, ((lp <= -0.9) & (rp <= -0.9)).mean() >= HELD, "both shoulder_pitch <= -0.9 held")
    _need(
        f,
        min(_clap_cycles(q, "left"), _clap_cycles(q, "right")) >= q.reps(3),
        f">= {q.reps(3)} closing/opening cycles of both arms",
    )
    return f


def _punches(q: _Q, side: str | None) -> int:
    """Elbow extensions from >= 1.0 to <= 0.4 within 0.4 s with the shoulder at <= -1.0."""
    sp, _, el = q.arm(side)
    window = round(0.4 * q.fps)
    count, last = 0, -window
    for j in np.flatnonzero((el <= 0.4) & (sp <= -1.0)):
        i0 = max(0, j - window)
        bent = np.flatnonzero(el[i0:j] >= 1.0)
        if len(bent) and (sp[i0 + bent[-1] : j + 1] <= -1.0).all() and i0 + bent[-1] > last:
            count += 1
            last = int(j)
    return count


@_check("punch")
def _punch(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    _need(
        f,
        _punches(q, side) >= q.reps(1),
        f"{q.reps(1)} x {side} elbow from >= 1.0 to <= 0.4 within 0.4 s, shoulder <= -1.0",
    )
    _need(f, _punches(q, _other(side)) == 0, f"no {_other(side)} punch", f"{_other(side)}_arm")
    return f


def _gait(q: _Q, f: list[Failure]) -> None:
    (lh, lk, _), (rh, rk, _) = q.leg("left"), q.leg("right")
    _need(f, _corr(lh, rh) <= -0.4, "hips in anti-phase (correlation <= -0.4)")
    for s, h in (("left", lh), ("right", rh)):
        _need(f, oscillations(h, 0.35) >= 2, f"{s} hip >= 2 strides of range >= 0.35")
    _need(f, min(lk.max(), rk.max()) >= 0.4, "knees >= 0.4 in swing")
    _need(
        f,
        _corr(lh, q["l_shoulder_pitch"]) >= 0.3 and _corr(rh, q["r_shoulder_pitch"]) >= 0.3,
        "arms swing opposite to the legs",
        "arms",
    )


@_check("walk")
def _walk(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    _gait(q, f)
    return f


@_check("march")
def _march(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    _gait(q, f)
    (lh, lk, _), (rh, rk, _) = q.leg("left"), q.leg("right")
    _need(f, min(lh.max(), rh.max()) >= 0.9, "hips >= 0.9 at the top")
    _need(f, min(lk.max(), rk.max()) >= 1.1, "knees >= 1.1 at the top")
    return f


def _squats(q: _Q) -> int:
    return oscillations((q["l_knee_pitch"] + q["r_knee_pitch"]) / 2, 0.6)


@_check("squat")
def _squat(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    (lh, lk, _), (rh, rk, _) = q.leg("left"), q.leg("right")
    _need(f, ((lk >= 1.0) & (rk >= 1.0) & (lh >= 0.7) & (rh >= 0.7)).any(), "knees >= 1.0 and hips >= 0.7 together")
    _need(f, _corr(lk, rk) >= 0.8, "knees symmetric (correlation >= 0.8)")
    _need(f, _squats(q) >= q.reps(1), f">= {q.reps(1)} descents of >= 0.6")
    return f


def _kicks(q: _Q, side: str | None) -> int:
    """Rises of the kicking hip to >= 0.9 from below 0.3."""
    hip = q.leg(side)[0]
    return _events(hip < 0.3, hip >= 0.9, q.frames(1.0))


@_check("kick")
def _kick(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    hip = q.leg(side)[0]
    speed = np.diff(hip) * q.fps
    _need(f, hip.max() >= 0.9, f"{side} hip reaches >= 0.9")
    _need(f, speed.max() >= 2.5, f"{side} hip at >= 2.5 rad/s")
    if q.count is not None:  # the table's kick says nothing of how many; a named count does
        _need(f, _kicks(q, side) >= q.count, f">= {q.count} kicks")
    _need(f, np.ptp(q.leg(_other(side))[0]) < 0.4, f"{_other(side)} hip moves < 0.4")
    return f


def _first_above(x: np.ndarray, value: float) -> float:
    idx = np.flatnonzero(x > value)
    return float(idx[0]) if len(idx) else float("inf")


# (swing, reach), rad: a step's hip swings at least this far and ends this far in front, or for a
# step back, behind (the hips extend only 0.5 rad)
_STEP_HIP = {False: (0.4, 0.3), True: (0.25, 0.25)}


def _step_hip(q: _Q, side: str) -> np.ndarray:
    """The ``side`` hip's pitch the way the steps go: negated for a step back."""
    return -q.leg(side)[0] if q.backward else q.leg(side)[0]


def _steps(q: _Q) -> int:
    """Swings of either hip that end with the foot set down: swings of ``_STEP_HIP``'s size the way
    the steps go that end as far in front (behind, for a step back)."""
    swing, reach = _STEP_HIP[q.backward]
    hips = (_step_hip(q, s) for s in ("left", "right"))
    return sum(1 for hip in hips for _, end, size in zigzag(hip, swing) if size > 0 and hip[end] >= reach)


@_check("step")
def _step(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    hip, knee, _ = q.leg(side)
    other = q.leg(_other(side))[0]
    reach = _STEP_HIP[q.backward][1]
    lead = _first_above(_step_hip(q, _sided(side)), reach)
    passed = -reach if q.backward else reach
    _need(f, lead < _first_above(_step_hip(q, _other(side)), reach), f"{side} hip passes {passed} first")
    _need(f, knee.max() >= 0.25, f"{side} knee bends >= 0.25")
    _need(f, max(hip.max(), other.max()) < 1.0, "hips stay < 1.0")
    if q.count is not None:
        _need(f, _steps(q) >= q.count, f">= {q.count} steps")
    return f


@_check("balance")
def _balance(q: _Q, side: str | None) -> list[Failure]:
    sh, sk, _ = q.leg(side)
    oh, ok, _ = q.leg(_other(side))
    held = (sh <= 0.35) & (sk <= 0.35) & (oh >= 0.5) & (ok >= 0.6)
    return _only(held.mean() >= HELD, f"stand on the {side} leg with the other lifted, held")


def _nods(q: _Q) -> int:
    return oscillations(q["neck_pitch"], 0.25)


@_check("nod")
def _nod(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    _need(f, _nods(q) >= q.reps(2), f">= {q.reps(2)} neck oscillations of >= 0.25")
    _need(f, np.ptp(q["neck_pitch"]) >= 0.35, "neck range >= 0.35")
    return f


def _held_beyond(q: _Q, joint: str, positive: bool, limit: float = 0.35) -> list[Failure]:
    """The joint held at >= ``limit`` (``positive``) or <= -``limit``."""
    x = q[joint]
    held = (x >= limit) if positive else (x <= -limit)
    return _only(held.mean() >= HELD, f"{joint} {'>= ' if positive else '<= -'}{limit:g} held")


@_check("look")
def _look(q: _Q, side: str | None) -> list[Failure]:
    return _held_beyond(q, "neck_pitch", side == "down")


@_check("turn")
def _turn(q: _Q, side: str | None) -> list[Failure]:
    return _held_beyond(q, "waist_yaw", side == "left")


def _twists(q: _Q) -> int:
    return oscillations(q["waist_yaw"], 0.4)


@_check("twist")
def _twist(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    waist = q["waist_yaw"]
    _need(f, len(zigzag(waist, 0.4)) >= 2, ">= 2 waist swings of >= 0.4")
    _need(f, np.ptp(waist) >= 0.6, "waist range >= 0.6")
    if q.count is not None:
        _need(f, _twists(q) >= q.count, f">= {q.count} twists")
    return f


def _bows(q: _Q) -> int:
    hips = (q["l_hip_pitch"] + q["r_hip_pitch"]) / 2
    return _events(hips < 0.2, hips >= 0.45, q.frames(3.0))


@_check("bow")
def _bow(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    (lh, lk, _), (rh, rk, _) = q.leg("left"), q.leg("right")
    bowed = (lh >= 0.45) & (rh >= 0.45) & (lk <= 0.4) & (rk <= 0.4)
    _need(f, bowed.mean() >= 0.2, "hips >= 0.45 with knees <= 0.4 for >= 20% of the clip")
    if q.count is not None:
        _need(f, _bows(q) >= q.count, f">= {q.count} bows")
    _need(f, bowed.any() and q["neck_pitch"][bowed].mean() >= 0.2, "head down while bowed")
    return f


@_check("idle")
def _idle(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    _need(f, np.ptp(q.p, axis=0).max() <= 0.2, "every joint's range <= 0.2")
    _need(f, np.abs(q.p).max() <= 0.35, "every joint within 0.35 of zero")
    return f


def _jumps(q: _Q) -> int:
    """Crouches followed within 0.7 s by a push-off (knees straight, ankles extended)."""
    (_, lk, la), (_, rk, ra) = q.leg("left"), q.leg("right")
    crouch = (lk >= 0.7) & (rk >= 0.7)
    push = (lk <= 0.3) & (rk <= 0.3) & (la <= -0.3) & (ra <= -0.3)
    return _events(crouch, push, q.frames(0.7))


@_check("jump")
def _jump(q: _Q, side: str | None) -> list[Failure]:
    n = q.reps(1)
    return _only(_jumps(q) >= n, f"{n} x (knees >= 0.7, then within 0.7 s knees <= 0.3 with ankles <= -0.3)")


def _arm_swings(q: _Q) -> int:
    return min(oscillations(q["l_shoulder_pitch"], 0.3), oscillations(q["r_shoulder_pitch"], 0.3))


@_check("swing_arms")
def _swing_arms(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    lp, rp = q["l_shoulder_pitch"], q["r_shoulder_pitch"]
    _need(f, _corr(lp, rp) <= -0.4, "shoulders in anti-phase (correlation <= -0.4)")
    _need(f, min(len(zigzag(lp, 0.3)), len(zigzag(rp, 0.3))) >= 2, ">= 2 swings of each arm")
    if q.count is not None:
        _need(f, _arm_swings(q) >= q.count, f">= {q.count} arm swings")
    _need(f, max(np.ptp(q["l_hip_pitch"]), np.ptp(q["r_hip_pitch"])) < 0.25, "hips move < 0.25", "legs")
    return f


@_check("dance")
def _dance(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    _need(f, len(zigzag(q["waist_yaw"], 0.4)) >= 2, ">= 2 waist swings of >= 0.4")
    _need(
        f,
        min(len(zigzag(q["l_knee_pitch"], 0.2)), len(zigzag(q["r_knee_pitch"], 0.2))) >= 3,
        ">= 3 knee bounces",
        "legs",
    )
    _need(f, _corr(q["l_shoulder_pitch"], q["r_shoulder_pitch"]) <= -0.2, "arms pump in anti-phase", "arms")
    return f


# -- the everyday kinds -------------------------------------------------------------------------


def _arm_down(q: _Q, side: str) -> bool:
    return bool(q.arm(side)[0].min() > -0.8)


def _rises(x: np.ndarray, threshold: float) -> int:
    return sum(1 for _, _, size in zigzag(x, threshold) if size > 0)


@_check("run")
def _run(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    (lh, lk, _), (rh, rk, _) = q.leg("left"), q.leg("right")
    seconds = len(q.p) / q.fps
    _need(f, _corr(lh, rh) <= -0.4, "hips in anti-phase (correlation <= -0.4)")
    for s, h in (("left", lh), ("right", rh)):
        _need(f, _rises(h, 0.25) >= 1.1 * seconds, f"{s} hip >= 1.1 strides per second (peaks of >= 0.25)")
    _need(f, min(lk.max(), rk.max()) >= 1.2, "both knees >= 1.2 in swing")
    _need(f, ((q["l_elbow_pitch"] >= 0.9) & (q["r_elbow_pitch"] >= 0.9)).mean() >= 0.6, "both elbows >= 0.9 for >= 60%")
    return f


def _standing(q: _Q, frames: slice) -> bool:
    legs = [q[n][frames] for n in ("l_hip_pitch", "r_hip_pitch", "l_knee_pitch", "r_knee_pitch")]
    return bool(max(x.max() for x in legs) <= 0.35)


def _seated(q: _Q, frames: slice) -> bool:
    return bool(
        min(q["l_hip_pitch"][frames].min(), q["r_hip_pitch"][frames].min()) >= 1.0
        and min(q["l_knee_pitch"][frames].min(), q["r_knee_pitch"][frames].min()) >= 1.2
    )


@_check("sit_down")
def _sit_down(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    n = len(q.p)
    _need(f, _standing(q, slice(0, int(0.15 * n))), "standing over the first 15%")
    _need(f, _seated(q, slice(int(0.7 * n), None)), "seated over the last 30% (hips >= 1.0, knees >= 1.2)")
    return f


@_check("stand_up")
def _stand_up(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    n = len(q.p)
    _need(f, _seated(q, slice(0, int(0.15 * n))), "seated over the first 15% (hips >= 1.0, knees >= 1.2)")
    _need(f, _standing(q, slice(int(0.7 * n), None)), "standing over the last 30%")
    return f


@_check("lunge")
def _lunge(q: _Q, side: str | None) -> list[Failure]:
    fh, fk, _ = q.leg(side)
    bh, bk, _ = q.leg(_other(side))
    held = (fh >= 0.7) & (fk >= 0.8) & (bh <= -0.1) & (bk >= 0.5)
    return _only(
        held.mean() >= 0.2,
        f"{side} leg in front (hip >= 0.7, knee >= 0.8), the other behind (hip <= -0.1, knee >= 0.5), for >= 20%",
    )


def _wiggles(q: _Q, side: str | None, held: np.ndarray, threshold: float) -> int:
    """Back-and-forth swings of the elbow or the forearm's twist while ``held``."""
    _, sy, el = q.arm(side)
    if held.sum() < 2:
        return 0
    return max(len(zigzag(el[held], threshold)), len(zigzag(sy[held], threshold))) // 2


@_check("salute")
def _salute(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    sp, _, el = q.arm(side)
    held = (sp <= -1.3) & (el >= 1.8)
    _need(f, held.mean() >= HELD, f"{side} shoulder_pitch <= -1.3 with elbow >= 1.8, held")
    # one swing in and one out are the salute itself; more is a repeated movement
    _need(f, _wiggles(q, side, held, 0.12) < 2, "the hand steady at the brow (no repeated movement >= 0.12)")
    _need(f, _arm_down(q, _other(side)), f"{_other(side)} arm stays down", f"{_other(side)}_arm")
    return f


@_check("scratch_head")
def _scratch_head(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    sp, _, el = q.arm(side)
    held = (sp <= -1.5) & (el >= 1.5)
    _need(f, held.mean() >= HELD, f"{side} shoulder_pitch <= -1.5 with elbow >= 1.5, held")
    _need(f, _wiggles(q, side, held, 0.12) >= 3, ">= 3 small oscillations (>= 0.12) of the elbow or shoulder_yaw")
    _need(f, _arm_down(q, _other(side)), f"{_other(side)} arm stays down", f"{_other(side)}_arm")
    return f


@_check("cross_arms")
def _cross_arms(q: _Q, side: str | None) -> list[Failure]:
    held = np.ones(len(q.p), dtype=bool)
    for s in ("left", "right"):
        sp, sy, el = q.arm(s)
        held &= (el >= 1.7) & (sp >= -1.3) & (sp <= -0.1) & (sy <= -0.3)
    return _only(held.mean() >= HELD, "both elbows >= 1.7, shoulder_pitch in [-1.3, -0.1], shoulder_yaw <= -0.3, held")


def _throws(q: _Q, side: str | None) -> int:
    """Wind-ups (shoulder <= -1.6, elbow >= 1.0) released (shoulder >= -0.9, elbow <= 0.6) within
    0.5 s at a shoulder speed of >= 5 rad/s."""
    sp, _, el = q.arm(side)
    speed = np.abs(np.gradient(sp)) * q.fps
    fast = np.convolve(speed >= 5.0, np.ones(q.frames(0.5)), mode="same") > 0
    return _events((sp <= -1.6) & (el >= 1.0), (sp >= -0.9) & (el <= 0.6) & fast, q.frames(0.5))


@_check("throw")
def _throw(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    _need(f, _throws(q, side) >= q.reps(1), f"{q.reps(1)} x {side} arm from a wind-up to a release within 0.5 s")
    _need(f, _throws(q, _other(side)) == 0, f"no {_other(side)} throw", f"{_other(side)}_arm")
    return f


@_check("drink")
def _drink(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    sp, _, el = q.arm(side)
    _need(
        f,
        ((sp >= -1.2) & (sp <= -0.2) & (el >= 2.0)).mean() >= 0.3,
        f"{side} shoulder_pitch in [-1.2, -0.2] with elbow >= 2.0 for >= 30%",
    )
    other = _other(side)
    osp, _, oel = q.arm(other)
    _need(f, osp.min() > -0.8 and oel.max() <= 1.2, f"{other} arm down with its elbow <= 1.2", f"{other}_arm")
    return f


def _box_punches(q: _Q) -> int:
    """Punches of the weaker arm: elbow from >= 1.0 to <= 0.5 within 0.4 s, the arm raised."""
    counts = []
    for s in ("left", "right"):
        sp, _, el = q.arm(s)
        counts.append(_events(el >= 1.0, (el <= 0.5) & (sp <= -1.0), q.frames(0.4)))
    return min(counts)


@_check("box")
def _box(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    lp, rp = q.arm("left")[0], q.arm("right")[0]
    guard = (lp <= -0.7) & (rp <= -0.7)
    _need(f, guard.mean() >= 0.6, "both shoulder_pitch <= -0.7 for >= 60% (guard)")
    _need(f, _box_punches(q) >= q.reps(2), f">= {q.reps(2)} punches per arm (elbow >= 1.0 to <= 0.5 within 0.4 s)")
    alternating = guard.sum() > 2 and _corr(q["l_elbow_pitch"][guard], q["r_elbow_pitch"][guard]) <= -0.2
    _need(f, alternating, "arms alternate (elbow correlation <= -0.2 in the guard)")
    return f


def _strokes(q: _Q, side: str) -> int:
    return (local_swings(q.arm(side)[0], 1.0, q.fps, window=1.5) + 1) // 2


@_check("swim")
def _swim(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    lp, rp = q.arm("left")[0], q.arm("right")[0]
    _need(f, min(np.ptp(lp), np.ptp(rp)) >= 2.2, "each shoulder_pitch sweeps >= 2.2")
    _need(f, min(_strokes(q, "left"), _strokes(q, "right")) >= 2, ">= 2 stroke cycles per arm")
    _need(f, _corr(lp, rp) <= -0.3, "arms alternate (correlation <= -0.3)")
    return f


def _pulls(q: _Q) -> int:
    sp = (q["l_shoulder_pitch"] + q["r_shoulder_pitch"]) / 2
    return sum(1 for _, _, size in zigzag(sp, 0.5) if size > 0)


@_check("row")
def _row(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    _need(f, _corr(q["l_shoulder_pitch"], q["r_shoulder_pitch"]) >= 0.7, "shoulders in phase (correlation >= 0.7)")
    _need(f, _pulls(q) >= q.reps(2), f">= {q.reps(2)} pulls (shoulder swings >= 0.5)")
    for s in ("left", "right"):
        el = q.arm(s)[2]
        _need(f, el.max() >= 1.3 and el.min() <= 0.6, f"{s} elbow reaches >= 1.3 and <= 0.6")
    _need(f, max(np.ptp(q["l_hip_pitch"]), np.ptp(q["r_hip_pitch"])) >= 0.25, "hips lean (range >= 0.25)", "legs")
    return f


def _stomps(q: _Q, side: str | None) -> int:
    hip, knee, _ = q.leg(side)
    return _events((hip >= 0.45) & (knee >= 0.7), knee <= 0.3, q.frames(0.35))


@_check("stomp")
def _stomp(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    _need(
        f,
        _stomps(q, side) >= q.reps(1),
        f"{q.reps(1)} x {side} hip >= 0.45 with knee >= 0.7, then knee <= 0.3 within 0.35 s",
    )
    _need(f, np.ptp(q.leg(_other(side))[0]) < 0.3, f"{_other(side)} hip moves < 0.3")
    return f


def _taps(q: _Q, side: str | None) -> int:
    return (local_swings(q.leg(side)[2], 0.2, q.fps) + 1) // 2


@_check("tap_foot")
def _tap_foot(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    _need(f, _taps(q, side) >= q.reps(3), f">= {q.reps(3)} {side} ankle oscillations of >= 0.2")
    legs = [q[f"{s}_{j}_pitch"] for s in "lr" for j in ("hip", "knee")]
    _need(f, max(np.ptp(x) for x in legs) < 0.25, "hips and knees move < 0.25")
    _need(f, np.ptp(q.leg(_other(side))[2]) < 0.15, f"{_other(side)} ankle moves < 0.15")
    return f


@_check("tiptoe")
def _tiptoe(q: _Q, side: str | None) -> list[Failure]:
    # upright (hips <= 0.3) as well: a bow's flat feet also tip the ankles back past -0.3
    held = (
        (q["l_ankle_pitch"] <= -0.3)
        & (q["r_ankle_pitch"] <= -0.3)
        & (q["l_knee_pitch"] <= 0.35)
        & (q["r_knee_pitch"] <= 0.35)
        & (q["l_hip_pitch"] <= 0.3)
        & (q["r_hip_pitch"] <= 0.3)
    )
    return _only(held.mean() >= HELD, "both ankles <= -0.3 with knees <= 0.35 and hips <= 0.3, held")


def _toe_touches(q: _Q) -> int:
    hips = (q["l_hip_pitch"] + q["r_hip_pitch"]) / 2
    return _events(hips < 0.4, hips >= 1.0, q.frames(3.0))


@_check("touch_toes")
def _touch_toes(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    down = (
        (q["l_hip_pitch"] >= 1.0)
        & (q["r_hip_pitch"] >= 1.0)
        & (q["l_knee_pitch"] <= 0.35)
        & (q["r_knee_pitch"] <= 0.35)
        & (q["l_shoulder_pitch"] <= -1.0)
        & (q["r_shoulder_pitch"] <= -1.0)
    )
    _need(f, down.mean() >= 0.2, "hips >= 1.0, knees <= 0.35 and shoulder_pitch <= -1.0 together for >= 20%")
    _need(f, _toe_touches(q) >= q.reps(1), f">= {q.reps(1)} reaches down")
    return f


def _curls(q: _Q, side: str | None) -> int:
    arms = ["left", "right"] if side == "both" else [side]
    return min(_events(q.arm(s)[2] <= 0.6, q.arm(s)[2] >= 1.8, q.frames(2.0)) for s in arms)


@_check("bicep_curl")
def _bicep_curl(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    arms = ["left", "right"] if side == "both" else [side]
    _need(f, _curls(q, side) >= q.reps(2), f">= {q.reps(2)} curls (elbow from <= 0.6 to >= 1.8)")
    for s in arms:
        sp = q.arm(s)[0]
        _need(f, sp.min() >= -0.7 and sp.max() <= 0.5, f"{s} shoulder_pitch within [-0.7, 0.5]")
    if side != "both":
        _need(f, _arm_down(q, _other(side)), f"{_other(side)} arm stays down", f"{_other(side)}_arm")
    return f


def _pushes(q: _Q) -> int:
    window = q.frames(0.6)
    reach = (q["l_shoulder_pitch"] <= -1.1) & (q["r_shoulder_pitch"] <= -1.1)
    bent = (q["l_elbow_pitch"] >= 1.2) & (q["r_elbow_pitch"] >= 1.2)
    straight = (q["l_elbow_pitch"] <= 0.4) & (q["r_elbow_pitch"] <= 0.4) & reach
    return _events(bent, straight, window)


@_check("push")
def _push(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    _need(f, _pushes(q) >= q.reps(1), f"{q.reps(1)} x both elbows >= 1.2 to <= 0.4 within 0.6 s, shoulders <= -1.1")
    _need(f, _corr(q["l_elbow_pitch"], q["r_elbow_pitch"]) >= 0.6, "elbows in phase (correlation >= 0.6)")
    _need(f, max(np.ptp(q["l_hip_pitch"]), np.ptp(q["r_hip_pitch"])) < 0.2, "hips still (< 0.2)", "legs")
    return f


def _beckons(q: _Q, side: str | None) -> int:
    sp, _, el = q.arm(side)
    held = (sp >= -1.0) & (sp <= -0.3)
    return len(zigzag(el[held], 0.4)) // 2 if held.sum() > 1 else 0


@_check("beckon")
def _beckon(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    sp, sy, _ = q.arm(side)
    _need(f, ((sp >= -1.0) & (sp <= -0.3)).mean() >= HELD, f"{side} shoulder_pitch in [-1.0, -0.3], held")
    _need(f, _beckons(q, side) >= q.reps(2), f">= {q.reps(2)} elbow oscillations of >= 0.4")
    _need(f, np.ptp(sy) <= 0.35, f"{side} shoulder_yaw range <= 0.35")
    _need(f, _arm_down(q, _other(side)), f"{_other(side)} arm stays down", f"{_other(side)}_arm")
    return f


@_check("hug")
def _hug(q: _Q, side: str | None) -> list[Failure]:
    held = np.ones(len(q.p), dtype=bool)
    for s in ("left", "right"):
        sp, sy, el = q.arm(s)
        held &= (sp >= -1.8) & (sp <= -0.9) & (el >= 0.5) & (el <= 1.7) & (sy <= -0.2)
    return _only(
        held.mean() >= HELD, "both shoulder_pitch in [-1.8, -0.9], elbows in [0.5, 1.7], shoulder_yaw <= -0.2, held"
    )


def _bounces(q: _Q) -> int:
    return (local_swings((q["l_knee_pitch"] + q["r_knee_pitch"]) / 2, 0.15, q.fps) + 1) // 2


@_check("bounce")
def _bounce(q: _Q, side: str | None) -> list[Failure]:
    f: list[Failure] = []
    lk, rk = q["l_knee_pitch"], q["r_knee_pitch"]
    _need(f, _corr(lk, rk) >= 0.8, "knees in phase (correlation >= 0.8)")
    _need(f, _bounces(q) >= q.reps(3), f">= {q.reps(3)} knee bends of >= 0.15")
    _need(f, max(lk.max(), rk.max()) < 0.9, "knees never >= 0.9")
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
    "jump": lambda q, side: _jumps(q),
    "kick": _kicks,
    "bow": lambda q, side: _bows(q),
    "step": lambda q, side: _steps(q),
    "stomp": _stomps,
    "tap_foot": _taps,
    "throw": _throws,
    "box": lambda q, side: _box_punches(q),
    "push": lambda q, side: _pushes(q),
    "bicep_curl": _curls,
    "beckon": _beckons,
    "row": lambda q, side: _pulls(q),
    "touch_toes": lambda q, side: _toe_touches(q),
    "bounce": lambda q, side: _bounces(q),
}


def check(
    motion: Motion, kind: str, side: str | None = None, count: int | None = None, direction: str | None = None
) -> list[Failure]:
    """Conditions of ``kind`` (on ``side``) that ``motion`` fails; empty when it is that motion.
    ``count``: the repetitions the words named, asked for instead of the kind's minimum;
    ``direction``: "backward" for a travel done backwards (a step back sets the foot down behind;
    how far the pelvis goes is ``modifiers``' rule)."""
    if kind not in CHECKS:
        raise KeyError(f"unknown kind {kind!r}; known: {', '.join(sorted(CHECKS))}")
    return CHECKS[kind](_Q(motion, count, direction), side)


def count(motion: Motion, kind: str, side: str | None = None, direction: str | None = None) -> int:
    """How many repetitions of ``kind`` the motion shows (kinds with a counter only)."""
    return COUNTERS[kind](_Q(motion, None, direction), side)


def opposite_side(kind: str, side: str | None) -> str | None:
    return {"left": "right", "right": "left", "up": "down", "down": "up"}.get(side or "")
