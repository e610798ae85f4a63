"""The 21 everyday kinds beside the foundation's 22: run, sit_down, stand_up, lunge, salute,
scratch_head, cross_arms, throw, drink, box, swim, row, stomp, tap_foot, tiptoe, touch_toes,
bicep_curl, push, beckon, hug and bounce.

Written like ``kinds.py``: every program draws timing, amplitude and holds at random and honours
its modifiers; ``textmotion.semantics`` states what each must look like. Kinds that are easy to
confuse are kept apart in joint space: a salute holds the hand still at the brow, a head scratch
wiggles it higher up, a drink holds the forearm folded in front of the mouth; a beckon curls the
forearm of a half-raised arm where a wave swings a high one; a push extends both arms forward
with the hips still, a row pulls them back with the hips leaning.
"""

from __future__ import annotations

from ..kinds import ARM_SIDES
from .kinds import Params, _arm, _arms, _both, _leg, _other, _stand, kind
from .posture import flat_ankle, over_feet
from .timeline import Timeline


def _arms_down(p: Params, sides=ARM_SIDES) -> dict[str, float]:
    rest: dict[str, float] = {}
    for side in sides:
        sp, sy, el = _arm(side)
        rest.update({sp: p.u(-0.1, 0.05), sy: p.u(-0.05, 0.05), el: p.u(0.05, 0.2)})
    return rest


def _maybe_return(tl: Timeline, p: Params, share: float, duration: tuple[float, float], **pose: float) -> None:
    """Go back to rest in ``share`` of the clips (the others end holding the pose)."""
    if p.rng.random() < share:
        tl.move(p.dur(*duration), **pose)
        tl.hold(p.u(0.1, 0.3))


# -- legs and whole body --------------------------------------------------------------------------


@kind("run")
def _run(tl: Timeline, p: Params) -> None:
    """Run in place: each leg's knee folds up and comes down within one stride, the two legs half a
    stride apart, elbows bent at about 90 degrees pumping opposite to the legs."""
    period = p.u(0.58, 0.7) * p.speed_factor**0.3  # a fast run shortens the stride's time a little
    knee_up = p.u(1.6, 1.85) if p.size == "big" else p.u(1.3, 1.6)
    hip_front = p.u(0.6, 0.75) if p.size == "big" else p.u(0.4, 0.6)
    elbow = p.u(1.2, 1.6)
    tl.move(p.u(0.25, 0.35), l_elbow_pitch=elbow, r_elbow_pitch=elbow)
    t0 = tl.t
    for i in range(p.count):
        for side, offset in (("left", 0.0), ("right", 0.5)):
            hip, knee, ankle = _leg(side)
            sp = _arm(_other(side))[0]
            t = t0 + (i + offset) * period
            tl.key(
                t + period / 2,
                **{
                    hip: hip_front + p.u(-0.05, 0.05),
                    knee: knee_up + p.u(-0.05, 0.05),
                    ankle: p.u(-0.1, 0.1),
                    sp: -p.u(0.5, 0.7),
                },
            )
            tl.key(
                t + period, **{hip: -p.u(0.1, 0.2), knee: p.u(0.1, 0.25), ankle: p.u(-0.2, -0.05), sp: p.u(0.2, 0.4)}
            )
    tl.t = t0 + (p.count + 0.5) * period
    tl.move(p.u(0.3, 0.4), **_stand(tl, p, l_shoulder_pitch=0.0, r_shoulder_pitch=0.0))
    tl.hold(p.u(0.05, 0.15))


SEATED = {"hip": (1.1, 1.19), "knee": (1.25, 1.35)}


def _seated(tl: Timeline, p: Params) -> dict[str, float]:
    """Perched on the front of a seat with the weight over flat feet, arms down. This body's hips
    flex at most 1.2 rad, so a seat under level thighs would tip its trunk back and its centre of
    mass behind the heels, where it could not stand up again: the thighs slope down to the knees
    instead and the pelvis leans in (``over_feet``), as people sit just before they rise."""
    legs = {}
    for side in ARM_SIDES:
        hip, knee, _ = _leg(side)
        legs.update({hip: p.u(*SEATED["hip"]), knee: p.u(*SEATED["knee"])})
    return over_feet(tl, **legs, **_arms_down(p))


@kind("sit_down")
def _sit_down(tl: Timeline, p: Params) -> None:
    tl.hold(p.u(0.5, 0.9))
    tl.move(p.dur(1.2, 1.7), **_seated(tl, p))
    tl.hold(p.u(1.8, 2.8))


@kind("stand_up")
def _stand_up(tl: Timeline, p: Params) -> None:
    tl.start_at(**_seated(tl, p))
    tl.hold(p.u(0.5, 0.9))
    tl.move(p.dur(1.2, 1.7), **_stand(tl, p, **_arms_down(p)))
    tl.hold(p.u(1.5, 2.5))


@kind("lunge")
def _lunge(tl: Timeline, p: Params) -> None:
    """Front leg (the side named) bent and forward, back leg behind with its knee bent and heel up."""
    fh, fk, fa = _leg(p.side)
    bh, bk, ba = _leg(_other(p.side))
    depth = p.u(1.0, 1.15) if p.size == "big" else p.u(0.8, 1.0)
    knee = depth + p.u(0.1, 0.3)
    tl.hold(p.u(0.2, 0.5))
    tl.move(
        p.dur(0.9, 1.3),
        **{
            fh: depth,
            fk: knee,
            fa: min(knee - depth, 0.45),
            bh: -p.u(0.2, 0.35),
            bk: p.u(0.65, 0.95),
            ba: -p.u(0.2, 0.35),
        },
    )
    tl.hold(p.u(1.0, 2.0))
    _maybe_return(tl, p, 0.6, (0.9, 1.2), **_stand(tl, p))


@kind("stomp")
def _stomp(tl: Timeline, p: Params) -> None:
    hip, knee, ankle = _leg(p.side)
    standing_hip, standing_knee, standing_ankle = (tl.value(j) for j in _leg(_other(p.side)))
    # the standing leg's lean: the stamping foot lands as flat as it stands
    lean = standing_ankle - flat_ankle(standing_hip, standing_knee, 0.0)
    tl.hold(p.u(0.2, 0.4))
    for _ in range(p.count):
        top = p.u(0.7, 0.9) if p.size == "big" else p.u(0.55, 0.75)
        tl.move(p.dur(0.3, 0.4), **{hip: top, knee: top + p.u(0.3, 0.45), ankle: p.u(-0.1, 0.1)})
        tl.hold(p.u(0.05, 0.15))
        h, k = p.u(-0.02, 0.03), p.u(0.04, 0.1)
        tl.move(p.u(0.2, 0.26), **{hip: h, knee: k, ankle: flat_ankle(h, k, lean)})
        tl.hold(p.dur(0.25, 0.45))


@kind("tap_foot")
def _tap_foot(tl: Timeline, p: Params) -> None:
    """Toes up and down on one foot, heel on the ground: only that ankle moves."""
    ankle = _leg(p.side)[2]
    down = tl.value(ankle)  # flat on the floor, as it stands
    up = down + (p.u(0.24, 0.3) if p.size == "small" else p.u(0.3, 0.38))
    tl.hold(p.u(0.2, 0.4))
    for _ in range(p.count):
        tl.move(p.dur(0.15, 0.25), **{ankle: up})
        tl.move(p.dur(0.15, 0.25), **{ankle: down + p.u(-0.02, 0.02)})
    tl.hold(p.u(0.2, 0.5))


@kind("tiptoe")
def _tiptoe(tl: Timeline, p: Params) -> None:
    rise = p.u(-0.6, -0.5) if p.size == "big" else p.u(-0.5, -0.36)
    tl.hold(p.u(0.2, 0.4))
    tl.move(
        p.dur(0.6, 0.9), l_ankle_pitch=rise, r_ankle_pitch=rise, l_knee_pitch=p.u(0.0, 0.1), r_knee_pitch=p.u(0.0, 0.1)
    )
    tl.hold(p.u(1.5, 2.8))
    _maybe_return(tl, p, 0.4, (0.5, 0.8), **_stand(tl, p))


@kind("touch_toes")
def _touch_toes(tl: Timeline, p: Params) -> None:
    """Fold at the hips with straight knees and reach the hands down past the knees; the hips move
    back so the body stays over the feet."""
    tl.hold(p.u(0.2, 0.4))
    for _ in range(p.count):
        hip = p.u(1.15, 1.19) if p.size == "big" else p.u(1.1, 1.19)
        reach = p.u(-1.6, -1.2)
        tl.move(
            p.dur(0.9, 1.3),
            **over_feet(
                tl,
                l_hip_pitch=hip,
                r_hip_pitch=hip,
                l_knee_pitch=p.u(0.05, 0.25),
                r_knee_pitch=p.u(0.05, 0.25),
                l_shoulder_pitch=reach,
                r_shoulder_pitch=reach,
                neck_pitch=p.u(0.2, 0.5),
            ),
        )
        tl.hold(p.u(1.0, 1.6))
        tl.move(p.dur(0.9, 1.3), **_stand(tl, p, l_shoulder_pitch=0.0, r_shoulder_pitch=0.0, neck_pitch=0.0))
        tl.hold(p.u(0.1, 0.3))


@kind("bounce")
def _bounce(tl: Timeline, p: Params) -> None:
    """Small springy knee bends of both legs together, feet flat."""
    depth = p.u(0.25, 0.3) if p.size == "small" else p.u(0.3, 0.6)
    tl.hold(p.u(0.1, 0.3))
    for _ in range(p.count):
        k = depth + p.u(-0.02, 0.02)
        tl.move(p.dur(0.2, 0.3), **over_feet(tl, **_both(knee_pitch=k, hip_pitch=k / 2)))
        # up again with the centre of mass where it was: moved fore and aft at this pace, it would
        # throw the centre of pressure off the feet
        tl.move(p.dur(0.2, 0.3), **_stand(tl, p))
    tl.hold(p.u(0.1, 0.3))


# -- arms ---------------------------------------------------------------------------------------


@kind("salute")
def _salute(tl: Timeline, p: Params) -> None:
    """The hand snaps to the brow (upper arm raised, forearm folded in) and stays still."""
    sp, sy, el = _arm(p.side)
    tl.hold(p.u(0.2, 0.5))
    tl.move(p.dur(0.4, 0.6), **{sp: p.u(-1.7, -1.45), el: p.u(1.95, 2.25), sy: p.u(-0.35, -0.1)})
    tl.hold(p.u(1.5, 2.5))
    _maybe_return(tl, p, 0.6, (0.4, 0.7), **_arms_down(p, [p.side]))


@kind("scratch_head")
def _scratch_head(tl: Timeline, p: Params) -> None:
    """The hand goes up on top of the head and rubs: small quick elbow and forearm wiggles."""
    sp, sy, el = _arm(p.side)
    elbow, yaw = p.u(1.75, 1.95), p.u(-0.2, 0.1)
    tl.hold(p.u(0.2, 0.4))
    tl.move(p.dur(0.5, 0.8), **{sp: p.u(-1.9, -1.65), el: elbow, sy: yaw})
    tl.hold(p.u(0.1, 0.3))
    for _ in range(int(p.rng.integers(4, 7))):
        a = p.u(0.1, 0.14)
        tl.move(p.dur(0.12, 0.2), **{el: elbow + a, sy: yaw + a})
        tl.move(p.dur(0.12, 0.2), **{el: elbow - a, sy: yaw - a})
    tl.move(p.u(0.1, 0.2), **{el: elbow, sy: yaw})
    tl.hold(p.u(0.2, 0.5))
    _maybe_return(tl, p, 0.5, (0.5, 0.8), **_arms_down(p, [p.side]))


def _hold_arms(
    tl: Timeline,
    p: Params,
    pitch: tuple[float, float],
    elbow: tuple[float, float],
    yaw_in: tuple[float, float],
    back: float,
) -> None:
    """Both arms into a pose (shoulder pitch, elbow, forearms turned in by ``yaw_in``), held, and
    back to rest in ``back`` of the clips."""
    tl.hold(p.u(0.2, 0.4))
    pose = {}
    for side in ARM_SIDES:
        sp, sy, el = _arm(side)
        pose.update({sp: p.u(*pitch), el: p.u(*elbow), sy: -p.u(*yaw_in)})
    tl.move(p.dur(0.7, 1.0), **pose)
    tl.hold(p.u(1.8, 3.0))
    _maybe_return(tl, p, back, (0.6, 0.9), **_arms_down(p))


@kind("cross_arms")
def _cross_arms(tl: Timeline, p: Params) -> None:
    """Forearms folded and turned in across the chest, one over the other."""
    _hold_arms(tl, p, pitch=(-0.75, -0.45), elbow=(1.9, 2.2), yaw_in=(0.45, 0.7), back=0.3)


@kind("throw")
def _throw(tl: Timeline, p: Params) -> None:
    """Overarm: wind up with the arm high and the elbow bent, whip it forward and down as the
    elbow straightens (the release), follow through, come back."""
    sp, sy, el = _arm(p.side)
    tl.hold(p.u(0.2, 0.4))
    for _ in range(p.count):
        tl.move(p.dur(0.5, 0.7), **{sp: p.u(-1.95, -1.75), el: p.u(1.3, 1.8), sy: p.u(0.0, 0.3)})
        tl.hold(p.u(0.1, 0.3))
        tl.move(p.u(0.26, 0.32), **{sp: p.u(-0.75, -0.4), el: p.u(0.1, 0.35), sy: p.u(-0.2, 0.1)})
        tl.move(p.dur(0.3, 0.5), **{sp: p.u(-0.3, 0.0)})
        tl.hold(p.u(0.1, 0.3))
    tl.move(p.dur(0.4, 0.6), **_arms_down(p, [p.side]))
    tl.hold(p.u(0.1, 0.3))


@kind("drink")
def _drink(tl: Timeline, p: Params) -> None:
    """A cup to the mouth: upper arm forward and down, forearm folded up to the face, a sip held."""
    sp, sy, el = _arm(p.side)
    tl.hold(p.u(0.2, 0.4))
    tl.move(p.dur(0.5, 0.7), **{sp: p.u(-0.6, -0.4), el: p.u(1.2, 1.5)})
    tl.move(p.dur(0.5, 0.7), **{sp: p.u(-0.95, -0.7), el: p.u(2.1, 2.35), sy: p.u(-0.3, -0.1)})
    tl.hold(p.u(1.2, 2.2))
    tl.move(p.dur(0.5, 0.7), **{sp: p.u(-0.6, -0.4), el: p.u(1.2, 1.5)})
    _maybe_return(tl, p, 0.6, (0.4, 0.6), **_arms_down(p, [p.side]))


@kind("box")
def _box(tl: Timeline, p: Params) -> None:
    """A guard with both fists up, then alternating straight punches (``count`` per arm)."""
    guard = {}
    for side in ARM_SIDES:
        sp, sy, el = _arm(side)
        guard.update({sp: p.u(-1.3, -1.05), el: p.u(1.6, 1.9), sy: p.u(-0.3, -0.1)})
    tl.hold(p.u(0.1, 0.3))
    tl.move(p.dur(0.4, 0.6), **guard)
    lead = str(p.rng.choice(ARM_SIDES))
    for i in range(2 * p.count):
        sp, _, el = _arm(lead if i % 2 == 0 else _other(lead))
        tl.move(p.u(0.13, 0.17) if p.speed == "fast" else p.u(0.16, 0.22), **{sp: p.u(-1.6, -1.4), el: p.u(0.05, 0.25)})
        tl.hold(p.u(0.03, 0.08))
        tl.move(p.u(0.2, 0.28), **{sp: guard[sp], el: guard[el]})
    tl.hold(p.u(0.2, 0.5))
    _maybe_return(tl, p, 0.5, (0.5, 0.7), **_arms_down(p))


@kind("swim")
def _swim(tl: Timeline, p: Params) -> None:
    """Front crawl: the arms windmill in opposition, from overhead to behind the hip."""
    top, back = p.u(-1.97, -1.85), p.u(0.45, 0.6)
    half = p.dur(0.65, 0.8)
    tl.hold(p.u(0.1, 0.3))
    tl.move(
        p.dur(0.6, 0.8),
        l_shoulder_pitch=top,
        r_shoulder_pitch=back,
        l_elbow_pitch=p.u(0.1, 0.3),
        r_elbow_pitch=p.u(0.3, 0.6),
    )
    for i in range(2 * p.count):
        up, down = ("right", "left") if i % 2 == 0 else ("left", "right")
        start = tl.t
        tl.move(half, at=start, **{_arm(up)[0]: top, _arm(up)[2]: p.u(0.1, 0.3)})
        tl.move(half, at=start, **{_arm(down)[0]: back, _arm(down)[2]: p.u(0.3, 0.6)})
    tl.move(p.dur(0.6, 0.8), **_arms_down(p))
    tl.hold(p.u(0.1, 0.3))


@kind("row")
def _row(tl: Timeline, p: Params) -> None:
    """Pull the oars: reach forward leaning from the hips with straight arms, then lean back and
    pull the hands to the chest, both arms together."""
    tl.hold(p.u(0.1, 0.3))
    for _ in range(p.count):
        reach, lean, bend = p.u(-1.45, -1.2), p.u(0.4, 0.55), p.u(0.2, 0.3)
        catch = {
            "l_shoulder_pitch": reach,
            "r_shoulder_pitch": reach,
            "l_elbow_pitch": p.u(0.1, 0.3),
            "r_elbow_pitch": p.u(0.1, 0.3),
        }
        for side in ARM_SIDES:
            hip, knee, _ = _leg(side)
            catch.update({hip: lean, knee: bend})
        tl.move(p.dur(0.6, 0.9), **over_feet(tl, **catch))
        pull = p.u(1.6, 1.9)
        # the pull leans back only to nearly upright, over the feet: thrown back, the trunk's
        # swing would carry the centre of pressure behind the heels
        hips = p.u(0.08, 0.14)
        tl.move(
            p.dur(0.7, 1.0),
            **over_feet(
                tl,
                l_shoulder_pitch=p.u(-0.35, -0.1),
                r_shoulder_pitch=p.u(-0.35, -0.1),
                l_elbow_pitch=pull,
                r_elbow_pitch=pull,
                l_hip_pitch=hips,
                r_hip_pitch=hips,
                l_knee_pitch=p.u(0.03, 0.08),
                r_knee_pitch=p.u(0.03, 0.08),
            ),
        )
    tl.move(p.dur(0.5, 0.7), **_stand(tl, p, **_arms_down(p)))
    tl.hold(p.u(0.1, 0.3))


@kind("bicep_curl")
def _bicep_curl(tl: Timeline, p: Params) -> None:
    """Upper arm at the side, the forearm curls up to the shoulder and lowers again."""
    tl.hold(p.u(0.1, 0.3))
    arms = _arms(p.side)
    start = tl.t
    for side in arms:
        sp, sy, el = _arm(side)
        tl.move(p.u(0.2, 0.3), at=start, **{sp: p.u(-0.35, 0.0), sy: p.u(-0.1, 0.1), el: p.u(0.1, 0.35)})
    for _ in range(p.count):
        start, up, down = tl.t, p.dur(0.45, 0.7), p.dur(0.45, 0.7)
        top = p.u(2.0, 2.3)
        for side in arms:
            tl.move(up, at=start, **{_arm(side)[2]: top})
        start = tl.t
        for side in arms:
            tl.move(down, at=start, **{_arm(side)[2]: p.u(0.1, 0.35)})
    tl.hold(p.u(0.1, 0.3))
    tl.move(p.u(0.3, 0.5), **_arms_down(p, arms))


@kind("push")
def _push(tl: Timeline, p: Params) -> None:
    """Both hands from the chest straight forward, arms together, the legs still."""
    tl.hold(p.u(0.1, 0.3))
    chest = {
        "l_shoulder_pitch": p.u(-0.9, -0.7),
        "r_shoulder_pitch": p.u(-0.9, -0.7),
        "l_elbow_pitch": p.u(1.6, 1.9),
        "r_elbow_pitch": p.u(1.6, 1.9),
    }
    tl.move(p.dur(0.5, 0.7), **chest)
    for _ in range(p.count):
        tl.hold(p.u(0.1, 0.25))
        sp, el = p.u(-1.6, -1.35), p.u(0.05, 0.25)
        tl.move(p.dur(0.3, 0.4), l_shoulder_pitch=sp, r_shoulder_pitch=sp, l_elbow_pitch=el, r_elbow_pitch=el)
        tl.hold(p.u(0.1, 0.3))
        tl.move(p.dur(0.4, 0.6), **chest)
    tl.move(p.dur(0.5, 0.7), **_arms_down(p))
    tl.hold(p.u(0.1, 0.3))


@kind("beckon")
def _beckon(tl: Timeline, p: Params) -> None:
    """'Come here': the arm half raised in front, the forearm curling in and out."""
    sp, sy, el = _arm(p.side)
    low = p.u(0.4, 0.7)
    tl.hold(p.u(0.1, 0.3))
    tl.move(p.dur(0.5, 0.7), **{sp: p.u(-0.85, -0.5), sy: p.u(-0.1, 0.15), el: low})
    for _ in range(p.count):
        tl.move(p.dur(0.25, 0.35), **{el: low + p.u(0.7, 1.0)})
        tl.move(p.dur(0.25, 0.35), **{el: low})
    tl.hold(p.u(0.1, 0.3))
    tl.move(p.dur(0.4, 0.6), **_arms_down(p, [p.side]))


@kind("hug")
def _hug(tl: Timeline, p: Params) -> None:
    """Both arms raised in front, elbows half bent and forearms turned in, as around a person."""
    _hold_arms(tl, p, pitch=(-1.5, -1.2), elbow=(0.9, 1.3), yaw_in=(0.35, 0.6), back=0.4)
