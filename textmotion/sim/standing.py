"""The standing check: the free-floating PD replay of a motion on the floor, and the analytic
screen that passes the clear cases without it.

The replay starts from the grounded first pose (``world.pd_replay``) and asks, sample by sample,
whether the pelvis stays up and level, whether the centre of mass is over the support polygon of
the feet touching the floor, and how often the centre of pressure (from the contact forces) is
at the support's edge, where a foot starts to roll. A seated motion gets a seat behind the robot;
a motion on one leg is failed with its cause: this body has no hip roll, so it cannot bring its
weight over one foot. ``standing_failures`` is what generation judges draws by.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..failure import Failure
from ..motion import Motion
from ..robot import JOINT_NAMES, SOLE_CORNERS
from ..stance import Stance, stance
from .report import THRESHOLDS, CheckResult
from .world import REPLAY, SEAT_DEPTH, SEAT_WIDTH, Physics, pd_replay

PELVIS_BELOW = 0.1  # m: how far the seat's top lies below the pelvis origin of the seated pose
SEAT_FRONT = 0.05  # m: the seat's front edge ahead of the seated pelvis origin
SEAT_CLEAR = 0.03  # m: ... but at least this far behind the heels (a perched pelvis sits above them)
REPLAY_FAILED = "standing replay: "  # how a failure of the replay reads, among a draw's failures
GRAVITY = 9.81
# m: a motion on both feet whose centre of mass and zero-moment point stay this far inside the
# support passes the standing check without the replay (``standing_failures``). At 3 cm one of 81
# such first draws of held-out captions failed the replay (a bicep curl at 4.3 cm whose feet rocked:
# the centre of mass outside the contact 16% of the frames); none from 4.5 cm (eval/standing_screen.py)
SCREEN_MARGIN_M = 0.05
SCREEN_SMOOTHING_S = 0.05  # s: the Gaussian over the centre of mass before its acceleration is taken
# rad: legs that move more than this (a squat, touching the toes) swing the trunk's momentum past
# what the screen's cart-table model sees: such draws go to the replay whatever their margin
SCREEN_LEG_RANGE_RAD = 0.3
_LEG_JOINTS = [i for i, n in enumerate(JOINT_NAMES) if n.split("_", 1)[1] in ("hip_pitch", "knee_pitch", "ankle_pitch")]


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Convex hull of a few 2-D points, counter-clockwise (Andrew's monotone chain: the replay asks
    for one every sample, and scipy's Qhull costs a fifth of the replay on eight sole corners)."""
    pts = sorted(map(tuple, points.tolist()))

    def half(seq: list) -> list:
        chain: list = []
        for p in seq:
            while (
                len(chain) >= 2
                and (
                    (chain[-1][0] - chain[-2][0]) * (p[1] - chain[-2][1])
                    - (chain[-1][1] - chain[-2][1]) * (p[0] - chain[-2][0])
                )
                <= 0
            ):
                chain.pop()
            chain.append(p)
        return chain[:-1]

    return np.array(half(pts) + half(pts[::-1]))


def margin(point: np.ndarray, polygon: np.ndarray) -> float:
    """How far ``point`` lies inside a convex polygon (vertices counter-clockwise), m: its distance
    to the nearest edge's line, negative outside (for a convex polygon the nearest edge from
    inside is the nearest line). In plain floats: the replay asks for two every sample, on at
    most eight vertices, where numpy's per-call cost is most of the work."""
    px, py = float(point[0]), float(point[1])
    vertices = polygon.tolist()
    nearest = math.inf
    for (ax, ay), (bx, by) in zip(vertices, vertices[1:] + vertices[:1], strict=True):
        ex, ey = bx - ax, by - ay
        nearest = min(nearest, (ex * (py - ay) - ey * (px - ax)) / max(math.hypot(ex, ey), 1e-12))
    return nearest


def seat_for(st: Stance) -> tuple[float, float]:
    """(front edge x, top height) of a seat under the pelvis of a motion's seated frames, in the
    frame of its first grounded pose (where the standing replay starts). The seat stays clear of
    the legs: a box through the calves would push the robot off its feet."""
    root = st.grounded.root_position
    seated = root[st.on_seat]
    front = min(seated[:, 0].max() + SEAT_FRONT, float(np.nanmin(st.support_x[:, 0])) - SEAT_CLEAR)
    return float(front - root[0, 0]), float(max(0.1, seated[:, 2].min() - PELVIS_BELOW))


def sideways(st: Stance) -> float:
    """The most the centre of mass lies outside the support sideways while one foot bears the
    weight alone (m, 0 where it never does)."""
    alone = st.single.any(1)
    if not alone.any():
        return 0.0
    y, (right, left) = st.com[alone, 1], st.support_y[alone].T
    return float(np.maximum(0.0, np.maximum(right - y, y - left)).max())


@dataclass
class _Replayed:
    """What the standing replay read from PyBullet, per sample."""

    times: np.ndarray  # s
    height: np.ndarray  # m, the pelvis origin's
    tilt: np.ndarray  # rad, the pelvis's from upright
    com_margin: np.ndarray  # m, the centre of mass inside the feet's support (-inf: no support)
    cop_margin: np.ndarray  # m, the centre of pressure inside it (nan: no foot pressed)
    on_seat: np.ndarray  # bool: the robot touched the seat


def _replay(motion: Motion, seat: tuple[float, float] | None, physics: Physics) -> _Replayed:
    """The free-floating PD replay, sampled at about 50 Hz. The loop only reads PyBullet (the
    base, every link's centre of mass, the feet's frames, the floor contacts); the figures are
    worked out from those reads afterwards, in arrays where they can be."""
    from . import pybullet

    pb = pybullet()
    every = max(1, physics.control_hz // 50)
    steps: list[int] = []
    bases: list[tuple[float, float, float]] = []  # pelvis height, its quaternion's x and y
    coms: list[list] = []  # every link's centre of mass, the base's last
    feet_frames: list[list] = []  # each foot's position and quaternion
    contacts: list[list] = []  # (foot, normal force, x, y) of each floor contact of a foot
    seated: list[bool] = []
    for k, (sim, _, _, _) in enumerate(pd_replay(motion, fixed=False, seat=seat, joints=False, physics=physics)):
        c = sim.client
        if not steps:  # masses and the base's inertial offset are constant: read them once
            links = [j for j in sim.links if j != -1]  # the base last, as the masses are
            feet = [j for j in links if sim.links[j] in ("l_foot", "r_foot")]
            dynamics = {j: pb.getDynamicsInfo(sim.body, j, physicsClientId=c) for j in [*links, -1]}
            masses = np.array([dynamics[j][0] for j in [*links, -1]])
            j_of = {j: i for i, j in enumerate(links)}
        if k % every:
            continue
        pos, orn = pb.getBasePositionAndOrientation(sim.body, physicsClientId=c)
        # one read of every link and of every floor contact per sample, not one per link
        states = pb.getLinkStates(sim.body, links, physicsClientId=c)
        base = pb.multiplyTransforms(pos, orn, dynamics[-1][3], dynamics[-1][4])[0]
        steps.append(k)
        bases.append((pos[2], orn[0], orn[1]))
        coms.append([state[0] for state in states] + [base])
        feet_frames.append([(*states[j_of[j]][4], *states[j_of[j]][5]) for j in feet])
        floor = pb.getContactPoints(sim.body, sim.plane, physicsClientId=c)
        contacts.append([(feet.index(cp[3]), cp[9], *cp[6][:2]) for cp in floor if cp[3] in feet])
        seated.append(seat is not None and bool(pb.getContactPoints(sim.body, sim.seat, physicsClientId=c)))
    height, qx, qy = np.array(bases).T
    com = masses @ np.array(coms) / masses.sum()  # [S, 3]
    frames = np.array(feet_frames)  # [S, feet, 7]: position, quaternion
    corners = frames[..., None, :3] + np.einsum("sfij,cj->sfci", _rotation(frames[..., 3:]), SOLE_CORNERS)
    com_margin, cop_margin = np.full(len(steps), -np.inf), np.full(len(steps), np.nan)
    for i, touching in enumerate(contacts):
        if not touching:
            continue
        foot, force, x, y = np.array(touching).T
        hull = convex_hull(corners[i, np.unique(foot).astype(int), :, :2].reshape(-1, 2))
        com_margin[i] = margin(com[i, :2], hull)
        total = force.sum()
        if total > 0:
            cop_margin[i] = margin(np.array([force @ x, force @ y]) / total, hull)
    up_z = 1.0 - 2.0 * (qx**2 + qy**2)  # the pelvis's up axis, its world z
    return _Replayed(
        np.array(steps) / physics.control_hz,
        height,
        np.arccos(np.clip(up_z, -1, 1)),
        com_margin,
        cop_margin,
        np.array(seated, dtype=bool),
    )


def _rotation(q: np.ndarray) -> np.ndarray:
    """Rotation matrices [..., 3, 3] of unit quaternions [..., 4] (x, y, z, w: PyBullet's order)."""
    x, y, z, w = np.moveaxis(q, -1, 0)
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
        ],
        -2,
    )


def check_standing(motion: Motion, st: Stance | None = None, physics: Physics = REPLAY) -> CheckResult:
    """The free-floating replay: does the robot stay up, and where are its centre of mass and
    centre of pressure against the feet touching the floor, sample by sample."""
    st = st or stance(motion)
    seat = seat_for(st) if st.kind == "seated" else None
    r = _replay(motion, seat, physics)
    # where the grounded motion puts the pelvis, against its first pose (where the replay starts)
    root = st.grounded.root_position
    drop = np.interp(r.times, motion.times, root[:, 2] - root[0, 2]) + r.height[0] - r.height
    tilted = r.tilt - np.interp(r.times, motion.times, np.abs(st.grounded.root_pitch))
    down = np.flatnonzero((drop > THRESHOLDS["fall_drop_m"]) | (tilted > THRESHOLDS["fall_tilt_rad"]))
    fell_at = float(r.times[down[0]]) if len(down) else None
    # a CoM on the edge counts as inside (1e-9 m: the float error of a foot flat on the floor)
    share = float(np.mean(~r.on_seat & ~(r.com_margin >= -1e-9)))
    pressed = ~r.on_seat & ~np.isnan(r.cop_margin)
    edge = float(np.sum(r.cop_margin[pressed] < THRESHOLDS["cop_edge_m"]) / max(1, pressed.sum()))
    fell = fell_at is not None
    ok = not fell and share <= THRESHOLDS["com_outside_share"]
    summary = (f"fell at {fell_at:.2f} s" if fell else "stayed upright") + (
        f"; min pelvis height {r.height.min():.2f} m, max tilt {r.tilt.max():.2f} rad; "
        f"CoM outside support {100 * share:.0f}% "
        f"of frames; centre of pressure at the support's edge {100 * edge:.0f}% of frames"
    )
    if seat is not None:
        summary += f"; seat {seat[1]:.2f} m high behind the robot"
    details: dict[str, Any] = {
        "fell": fell,
        "fell_at_s": fell_at,
        "min_pelvis_height_m": float(r.height.min()),
        "max_tilt_rad": float(r.tilt.max()),
        "com_outside_share": share,
        "cop_at_edge_share": edge,
        "seat": None
        if seat is None
        else {"front_x_m": seat[0], "top_m": seat[1], "depth_m": SEAT_DEPTH, "width_m": SEAT_WIDTH},
    }
    if st.kind == "one_leg" and (off := sideways(st)) > 0:
        details["cause"] = (
            f"centre of mass {100 * off:.0f} cm outside the single-foot support, sideways: this body "
            "cannot shift its weight sideways (it has no hip roll)"
        )
        ok = False
        summary = f"{details['cause']}; {summary}"
    return CheckResult("standing", ok, summary, details)


def _smooth(x: np.ndarray, sigma_frames: float) -> np.ndarray:
    """``x`` [T, D] under a Gaussian of ``sigma_frames``, its ends held (as scipy's mode "nearest")."""
    radius = max(1, int(np.ceil(3 * sigma_frames)))
    kernel = np.exp(-0.5 * (np.arange(-radius, radius + 1) / sigma_frames) ** 2)
    kernel /= kernel.sum()
    padded = np.concatenate([np.repeat(x[:1], radius, 0), x, np.repeat(x[-1:], radius, 0)])
    return np.stack([np.convolve(padded[:, d], kernel, mode="valid") for d in range(x.shape[1])], axis=1)


def support_margin(motion: Motion, st: Stance) -> float | None:
    """How far inside the support (m, negative: outside) the centre of mass and the zero-moment
    point stay over the whole motion, for a motion that stands on both feet throughout with its
    legs nearly still (each leg joint within ``SCREEN_LEG_RANGE_RAD``); None for any other. The ZMP
    is the cart-table model's, from the grounded centre of mass smoothed over
    ``SCREEN_SMOOTHING_S``: ``com - z / g * com''``, which leaves out the angular momentum of the
    limbs (draws that swing the arms fast fail the replay with the ZMP up to 2 cm inside: hence
    the margin; eval/results/standing_screen.md)."""
    if st.kind != "standing" or not st.contact.all() or len(st.com) < 3:
        return None
    if np.ptp(motion.positions[:, _LEG_JOINTS], axis=0).max() > SCREEN_LEG_RANGE_RAD:
        return None
    fps = motion.fps
    # the motors track the motion through their own dynamics: its frame-to-frame jitter, which a
    # second difference turns into metres of ZMP, is not what the body feels
    com = _smooth(st.com, SCREEN_SMOOTHING_S * fps)
    acc = np.zeros_like(com[:, :2])
    acc[1:-1] = com[2:, :2] - 2 * com[1:-1, :2] + com[:-2, :2]
    zmp = com[:, :2] - com[:, 2:3] / GRAVITY * acc * fps**2
    edges = []
    for p in (st.com[:, :2], zmp):
        edges += [p[:, 0] - st.support_x[:, 0], st.support_x[:, 1] - p[:, 0]]
        edges += [p[:, 1] - st.support_y[:, 0], st.support_y[:, 1] - p[:, 1]]
    return float(np.min(edges))


def standing_failures(motion: Motion) -> list[Failure]:
    """What the standing replay finds wrong with ``motion``, in a line (none where it passes), for
    choosing among draws. Locomotion is not replayed (a gait's business, as in ``validate``); a
    draw of a two-footed kind that lifts a foot fails as ``validate`` fails it (the caller leaves
    out the kinds no draw of which could pass, ``kinds.INFEASIBLE``). A motion whose centre of mass and
    zero-moment point stay ``SCREEN_MARGIN_M`` inside the feet's support on both feet throughout,
    its legs nearly still, passes without the replay (``support_margin``; its verdicts against the replay's:
    ``eval/results/standing_screen.md``)."""
    st = stance(motion)
    if st.kind == "locomotion":
        return []
    margin = support_margin(motion, st)
    if margin is not None and margin >= SCREEN_MARGIN_M:
        return []
    return replay_failures(motion, st)


def replay_failures(motion: Motion, st: Stance) -> list[Failure]:
    """What the standing replay (``check_standing``) finds wrong, in a line; none where it passes."""
    r = check_standing(motion, st)
    if r.passed:
        return []
    d = r.details
    if "cause" in d:
        why = d["cause"]
    elif d["fell"]:
        why = f"fell at {d['fell_at_s']:.2f} s"
    else:
        why = f"centre of mass outside the support {100 * d['com_outside_share']:.0f}% of frames"
    return [Failure("physics", REPLAY_FAILED + why)]
