"""Physics checks of a motion in PyBullet before it goes near a robot.

1. limits      positions and velocities against the robot's limits;
2. kinematic   joints set frame by frame, pelvis fixed at standing height (raised only when both
               feet reach below the floor, as on the toes): self-collisions between
               links that are not neighbours (minus an allow-list of intended contacts, e.g. the
               forearms in a clap), links below the ground (feet: beyond a tolerance);
3. dynamic     pelvis fixed, PD torques in N m/rad within the URDF's effort limits: tracking RMSE,
               peak torque and share of time each motor saturates;
4. standing    floating base on the ground from the grounded first pose, same controller: does
               the pelvis stay up and level, is the centre of mass over the feet's support polygon
               frame by frame, and how often is the centre of pressure (from the contact forces)
               at the support's edge, where a foot starts to roll. Whether it runs, and with what,
               ``stance`` decides from the motion: skipped for locomotion (the feet take turns;
               balance is then a gait's business, see ``walk``), with a seat behind the robot for
               a motion that starts or ends seated, and for a motion on one leg with the cause
               named: this body has no hip roll, so it cannot bring its weight over one foot.

Physics runs at 240 Hz (PyBullet's default, stable for these gains); the kinematic checks run at
the motion's own frame rate. Thresholds are in ``THRESHOLDS``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..failure import Failure
from ..grounding import ground
from ..motion import Motion, MotionError
from ..robot import (
    EFFORT_LIMIT,
    JOINT_NAMES,
    LOWER,
    NUM_JOINTS,
    SOLE_CORNERS,
    STANDING_PELVIS_HEIGHT,
    UPPER,
    VELOCITY_LIMIT,
    load_robot,
    sole_corners,
    urdf_path,
)
from ..stance import Stance, stance
from . import FALL_DROP, POSITION_GAIN, VELOCITY_GAIN

THRESHOLDS = {
    "velocity_slack": 1.02,  # velocity limit violations beyond 2% (finite differences are noisy)
    # with the pelvis held at standing height a bent stance leg tips its toes into the floor a few
    # centimetres (a real robot would lower its pelvis): only deeper is a planted foot
    "foot_penetration_m": 0.06,
    "tracking_rmse_rad": 0.15,  # per joint, dynamic replay
    "saturation_share": 0.2,  # share of time a motor may sit at its effort limit
    "fall_drop_m": FALL_DROP,  # the pelvis this far below the grounded motion's: a fall
    "fall_tilt_rad": 0.6,  # the pelvis tilted this much beyond the grounded motion's pitch: a fall
    "com_outside_share": 0.1,  # share of frames the CoM may be outside the support polygon
    "cop_edge_m": 0.01,  # a centre of pressure this close to the support's edge: the foot starts to roll
}
# Contact meant by the motion: the forearms meet in a clap.
ALLOWED_CONTACTS = {frozenset(("l_forearm", "r_forearm"))}
SEAT_DEPTH, SEAT_WIDTH = 0.4, 0.5  # m: the seat box of seated motions (behind the robot)
PELVIS_BELOW = 0.1  # m: how far the seat's top lies below the pelvis origin of the seated pose
SEAT_FRONT = 0.05  # m: the seat's front edge ahead of the seated pelvis origin
SEAT_CLEAR = 0.03  # m: ... but at least this far behind the heels (a perched pelvis sits above them)
PHYSICS_HZ = 240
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


@dataclass
class CheckResult:
    name: str
    passed: bool
    summary: str
    details: dict = field(default_factory=dict)


@dataclass
class ValidationReport:
    text: str
    duration_s: float
    checks: list[CheckResult]
    stance: str = ""  # what ``stance`` decided: standing, seated, one_leg or locomotion
    stance_why: str = ""

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)

    def check(self, name: str) -> CheckResult:
        return next(c for c in self.checks if c.name == name)

    def to_dict(self) -> dict:
        return {
            "text": self.text,
            "duration_s": self.duration_s,
            "passed": self.passed,
            "stance": self.stance,
            "stance_why": self.stance_why,
            "thresholds": THRESHOLDS,
            "checks": [asdict(c) for c in self.checks],
        }


class _Sim:
    """A PyBullet DIRECT world with the robot and a ground plane; joints mapped by name."""

    def __init__(self, fixed: bool, floor: bool = True, seat: tuple[float, float] | None = None):
        from . import pybullet

        pb = pybullet()

        self.pb = pb
        self.client = pb.connect(pb.DIRECT)
        c = self.client
        pb.setGravity(0, 0, -9.81, physicsClientId=c)
        pb.setTimeStep(1.0 / PHYSICS_HZ, physicsClientId=c)
        plane = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=c)
        self.plane = pb.createMultiBody(0, plane, physicsClientId=c)
        self.seat = None
        if seat is not None:  # (front edge x, top height): a box behind the robot
            front, top = seat
            box = pb.createCollisionShape(
                pb.GEOM_BOX, halfExtents=[SEAT_DEPTH / 2, SEAT_WIDTH / 2, top / 2], physicsClientId=c
            )
            self.seat = pb.createMultiBody(0, box, basePosition=[front - SEAT_DEPTH / 2, 0, top / 2], physicsClientId=c)
        flags = pb.URDF_USE_SELF_COLLISION | pb.URDF_USE_SELF_COLLISION_EXCLUDE_PARENT
        self.body = pb.loadURDF(
            str(urdf_path()), [0, 0, STANDING_PELVIS_HEIGHT], useFixedBase=fixed, flags=flags, physicsClientId=c
        )
        n = pb.getNumJoints(self.body, physicsClientId=c)
        names = [pb.getJointInfo(self.body, i, physicsClientId=c)[1].decode() for i in range(n)]
        self.links = {i: pb.getJointInfo(self.body, i, physicsClientId=c)[12].decode() for i in range(n)}
        self.links[-1] = pb.getBodyInfo(self.body, physicsClientId=c)[0].decode()
        self.index = [names.index(j) for j in JOINT_NAMES]
        if not floor:  # the pelvis hangs at standing height: legs swing freely through the floor
            for link in range(-1, n):
                pb.setCollisionFilterPair(self.body, self.plane, link, -1, 0, physicsClientId=c)

    def set_pose(self, q: np.ndarray, qd: np.ndarray | None = None) -> None:
        for k, j in enumerate(self.index):
            self.pb.resetJointState(
                self.body, j, float(q[k]), float(qd[k]) if qd is not None else 0.0, physicsClientId=self.client
            )

    def close(self) -> None:
        self.pb.disconnect(self.client)


def _neighbours() -> set[frozenset[str]]:
    """Pairs of links joined directly or through links without collision geometry (the shoulders)."""
    robot = load_robot()
    parent = {j.child: j.parent for j in robot.joints}
    hollow = {"l_shoulder", "r_shoulder"}
    pairs = set()
    for child, p in parent.items():
        while p in hollow:
            p = parent[p]
        pairs.add(frozenset((child, p)))
    return pairs


def check_limits(motion: Motion) -> CheckResult:
    q = motion.positions
    below, above = q < LOWER - 1e-6, q > UPPER + 1e-6
    v = np.abs(np.diff(q, axis=0)) * motion.fps
    fast = v > VELOCITY_LIMIT * THRESHOLDS["velocity_slack"]
    joints = sorted(
        {JOINT_NAMES[j] for j in np.flatnonzero((below | above).any(0) | np.pad(fast, ((0, 1), (0, 0))).any(0))}
    )
    details = {
        "position_violations": int((below | above).sum()),
        "velocity_violations": int(fast.sum()),
        "max_velocity_ratio": float((v / VELOCITY_LIMIT).max()) if len(v) else 0.0,
        "joints": joints,
    }
    projection = motion.metadata.get("projection")
    if projection:  # the file came out of the projection: say what it changed on the way
        details["projection"] = projection
    ok = not details["position_violations"] and not details["velocity_violations"]
    summary = (
        "within limits"
        if ok
        else (
            f"{details['position_violations']} position and {details['velocity_violations']} "
            f"velocity violations ({', '.join(joints)})"
        )
    )
    return CheckResult("limits", ok, summary, details)


def rise_on_toes(positions: np.ndarray) -> np.ndarray:
    """Pelvis rise [T] that the kinematic replay allows: when both feet reach below the floor at
    standing height (a push-off or a reach onto the toes), a real robot rises with them, by the
    shallower foot's depth. A foot below the floor while the other stands on it is not lifted."""
    lowest = sole_corners(positions)[..., 2].min(axis=2)  # [T, 2 feet]
    return np.maximum(0.0, -lowest.max(axis=1))


def check_kinematic(motion: Motion, allowed: set[frozenset[str]] = ALLOWED_CONTACTS) -> CheckResult:
    sim = _Sim(fixed=True)
    pb, c = sim.pb, sim.client
    rise = rise_on_toes(motion.positions)
    neighbours = _neighbours()
    feet = {"l_foot", "r_foot"}
    collisions: dict[str, list[int]] = {}
    ground: dict[str, list[int]] = {}
    try:
        for t, q in enumerate(motion.positions):
            sim.set_pose(q)
            pb.resetBasePositionAndOrientation(
                sim.body, [0, 0, STANDING_PELVIS_HEIGHT + rise[t]], [0, 0, 0, 1], physicsClientId=c
            )
            pb.performCollisionDetection(physicsClientId=c)
            for cp in pb.getContactPoints(sim.body, sim.body, physicsClientId=c):
                a, b = sim.links[cp[3]], sim.links[cp[4]]
                pair = frozenset((a, b))
                if a == b or pair in neighbours or pair in allowed or cp[8] > 0:
                    continue
                collisions.setdefault("-".join(sorted(pair)), []).append(t)
            for cp in pb.getContactPoints(sim.body, sim.plane, physicsClientId=c):
                link = sim.links[cp[3]]
                depth = -cp[8]
                if (link in feet and depth > THRESHOLDS["foot_penetration_m"]) or (link not in feet and depth > 0):
                    ground.setdefault(link, []).append(t)
    finally:
        sim.close()

    def frames(d):
        return {k: sorted(set(v))[:20] for k, v in d.items()}  # first frames of each, for the report

    ok = not collisions and not ground
    parts = []
    if collisions:
        parts.append("self-collision " + ", ".join(f"{k} ({len(set(v))} frames)" for k, v in collisions.items()))
    if ground:
        parts.append("below ground " + ", ".join(f"{k} ({len(set(v))} frames)" for k, v in ground.items()))
    return CheckResult(
        "kinematic",
        ok,
        "; ".join(parts) or "no self-collision, nothing below the ground",
        {"self_collisions": frames(collisions), "below_ground": frames(ground)},
    )


def _targets(motion: Motion) -> tuple[np.ndarray, np.ndarray]:
    """Joint targets and target velocities at the physics rate (linear between frames)."""
    n = round(motion.duration * PHYSICS_HZ)
    t = np.arange(n) / PHYSICS_HZ
    velocities = motion.velocities()
    q = np.stack([np.interp(t, motion.times, motion.positions[:, j]) for j in range(NUM_JOINTS)], axis=1)
    qd = np.stack([np.interp(t, motion.times, velocities[:, j]) for j in range(NUM_JOINTS)], axis=1)
    return q, qd


def _pd_replay(motion: Motion, fixed: bool, seat: tuple[float, float] | None = None):
    """Track the motion with the position motors; yields per physics step (sim, q_target, q, torque)."""
    sim = _Sim(fixed=fixed, floor=not fixed, seat=seat)
    pb, c = sim.pb, sim.client
    q_ref, qd_ref = _targets(motion)
    sim.set_pose(q_ref[0], qd_ref[0])
    if not fixed:  # start from the grounded pose: soles on the floor, the pelvis pitched as they need
        g = ground(Motion(q_ref[:2].astype(np.float32), PHYSICS_HZ, motion.text))
        pitch = float(g.root_pitch[0])
        pb.resetBasePositionAndOrientation(
            sim.body,
            [0, 0, float(g.root_position[0, 2]) + 0.002],
            [0, np.sin(pitch / 2), 0, np.cos(pitch / 2)],
            physicsClientId=c,
        )
    try:
        for k in range(len(q_ref)):
            pb.setJointMotorControlArray(
                sim.body,
                sim.index,
                pb.POSITION_CONTROL,
                targetPositions=q_ref[k].tolist(),
                targetVelocities=qd_ref[k].tolist(),
                forces=EFFORT_LIMIT.tolist(),
                positionGains=[POSITION_GAIN] * NUM_JOINTS,
                velocityGains=[VELOCITY_GAIN] * NUM_JOINTS,
                physicsClientId=c,
            )
            pb.stepSimulation(physicsClientId=c)
            states = pb.getJointStates(sim.body, sim.index, physicsClientId=c)
            yield sim, q_ref[k], np.array([s[0] for s in states]), np.array([s[3] for s in states])
    finally:
        sim.close()


def check_dynamic(motion: Motion) -> CheckResult:
    errors, torques = [], []
    for _, target, q, tau in _pd_replay(motion, fixed=True):
        errors.append(target - q)
        torques.append(tau)
    err, torque = np.array(errors), np.array(torques)
    rmse = np.sqrt((err**2).mean(0))
    peak = np.abs(torque).max(0)
    saturated = (np.abs(torque) >= EFFORT_LIMIT * 0.999).mean(0)
    bad = [
        JOINT_NAMES[j]
        for j in range(NUM_JOINTS)
        if rmse[j] > THRESHOLDS["tracking_rmse_rad"] or saturated[j] > THRESHOLDS["saturation_share"]
    ]
    worst = int(np.argmax(rmse))
    summary = (
        f"tracking RMSE max {rmse[worst]:.3f} rad ({JOINT_NAMES[worst]}), peak torque "
        f"{(peak / EFFORT_LIMIT).max() * 100:.0f}% of limit" + (f"; poor tracking: {', '.join(bad)}" if bad else "")
    )
    return CheckResult(
        "dynamic",
        not bad,
        summary,
        {
            "tracking_rmse_rad": dict(zip(JOINT_NAMES, rmse.round(4).tolist(), strict=False)),
            "peak_torque_nm": dict(zip(JOINT_NAMES, peak.round(2).tolist(), strict=False)),
            "saturation_share": dict(zip(JOINT_NAMES, saturated.round(4).tolist(), strict=False)),
        },
    )


def _inside(point: np.ndarray, polygon: np.ndarray) -> bool:
    """Point in a convex polygon (vertices counter-clockwise)."""
    edges = np.roll(polygon, -1, axis=0) - polygon
    rel = point[None] - polygon
    return bool((edges[:, 0] * rel[:, 1] - edges[:, 1] * rel[:, 0] >= -1e-9).all())


def _hull(points: np.ndarray) -> np.ndarray:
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


def check_standing(motion: Motion, st: Stance | None = None) -> CheckResult:
    """The free-floating replay: does the robot stay up, and where are its centre of mass and
    centre of pressure against the feet touching the floor, sample by sample."""
    # one function: one pass over the replay, whose every sample reads the same PyBullet state
    # (base, links, contacts) into the same running figures; split, each part would re-read it
    from . import pybullet

    pb = pybullet()
    st = st or stance(motion)
    seat = seat_for(st) if st.kind == "seated" else None
    heights, tilts, outside, fell_at = [], [], 0, None
    samples, at_edge, pressed = 0, 0, 0
    # where the grounded motion puts the pelvis, against its first pose (where the replay starts)
    root = st.grounded.root_position
    want_height = root[:, 2] - root[0, 2]
    want_pitch = np.abs(st.grounded.root_pitch)
    every = max(1, PHYSICS_HZ // 50)
    dynamics = None
    for k, (sim, _, _, _) in enumerate(_pd_replay(motion, fixed=False, seat=seat)):
        if dynamics is None:  # masses and the base's inertial offset are constant: read them once
            links = [j for j in sim.links if j != -1]  # the base last, as the masses are
            feet = {j for j in links if sim.links[j] in ("l_foot", "r_foot")}
            dynamics = {j: pb.getDynamicsInfo(sim.body, j, physicsClientId=sim.client) for j in [*links, -1]}
            masses = np.array([dynamics[j][0] for j in [*links, -1]])
        if k % every:
            continue
        pos, orn = pb.getBasePositionAndOrientation(sim.body, physicsClientId=sim.client)
        up = np.array(pb.getMatrixFromQuaternion(orn)).reshape(3, 3)[:, 2]
        tilt = float(np.arccos(np.clip(up[2], -1, 1)))
        heights.append(pos[2])
        tilts.append(tilt)
        t = k / PHYSICS_HZ
        drop = np.interp(t, motion.times, want_height) + heights[0] - pos[2]
        if fell_at is None and (
            drop > THRESHOLDS["fall_drop_m"]
            or tilt - np.interp(t, motion.times, want_pitch) > THRESHOLDS["fall_tilt_rad"]
        ):
            fell_at = t
        # one read of every link and of every floor contact per sample, not one per link
        states = pb.getLinkStates(sim.body, links, physicsClientId=sim.client)
        contacts = pb.getContactPoints(sim.body, sim.plane, physicsClientId=sim.client)
        base = pb.multiplyTransforms(pos, orn, dynamics[-1][3], dynamics[-1][4])[0]
        com = masses @ np.array([state[0] for state in states] + [base]) / masses.sum()
        # support polygon: sole corners of the feet touching the ground
        support, forces = [], []
        for j, state in zip(links, states, strict=True):
            touching = [cp for cp in contacts if cp[3] == j]
            if j in feet and touching:
                turn = np.array(pb.getMatrixFromQuaternion(state[5])).reshape(3, 3)
                support += list((np.asarray(state[4]) + SOLE_CORNERS @ turn.T)[:, :2])
                forces += [(cp[9], cp[6][:2]) for cp in touching]
        samples += 1
        on_seat = seat is not None and bool(pb.getContactPoints(sim.body, sim.seat, physicsClientId=sim.client))
        hull = _hull(np.array(support)) if len(support) >= 3 else None
        if not on_seat and (hull is None or not _inside(com[:2], hull)):
            outside += 1
        total = sum(f for f, _ in forces)
        if hull is not None and total > 0 and not on_seat:  # the centre of pressure of the feet's contact forces
            pressed += 1
            cop = sum(f * np.array(p) for f, p in forces) / total
            at_edge += _edge_distance(cop, hull) < THRESHOLDS["cop_edge_m"]
    share = outside / max(1, samples)
    edge = at_edge / max(1, pressed)
    fell = fell_at is not None
    ok = not fell and share <= THRESHOLDS["com_outside_share"]
    summary = (f"fell at {fell_at:.2f} s" if fell else "stayed upright") + (
        f"; min pelvis height {min(heights):.2f} m, max tilt {max(tilts):.2f} rad; "
        f"CoM outside support {100 * share:.0f}% "
        f"of frames; centre of pressure at the support's edge {100 * edge:.0f}% of frames"
    )
    if seat is not None:
        summary += f"; seat {seat[1]:.2f} m high behind the robot"
    details: dict[str, Any] = {
        "fell": fell,
        "fell_at_s": fell_at,
        "min_pelvis_height_m": float(min(heights)),
        "max_tilt_rad": float(max(tilts)),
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


def _edge_distance(point: np.ndarray, polygon: np.ndarray) -> float:
    """Distance from a point inside a convex polygon to its nearest edge (m)."""
    a, b = polygon, np.roll(polygon, -1, axis=0)
    edge = b - a
    t = np.clip(((point - a) * edge).sum(1) / np.maximum((edge**2).sum(1), 1e-12), 0, 1)
    return float(np.linalg.norm(a + t[:, None] * edge - point, axis=1).min())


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


def check_executed(motion: Motion) -> CheckResult:
    """Whether the tracker (``track_ppo.default_tracker``: the shipped tracking policy, or the
    reference's PD targets where none is shipped) executes the motion and a second of standing
    after it without a fall, in the sagittal plane (``track_env``). Needs the ``walk`` extra."""
    from .track_ppo import execute

    run = execute(motion)
    fell = f"fell at {run.fall_time_s:.2f} s ({run.cause})" if run.fell else "stood to the end and 1 s after"
    summary = (
        f"executed by {run.executed_by} in the sagittal plane: {fell}; tracking RMSE "
        f"{run.tracking_rmse_rad:.3f} rad, pelvis error {run.pelvis_error_m:.3f} m"
    )
    return CheckResult("executed", not run.fell, summary, run.to_dict())


def validate(motion: Motion, standing: bool | None = None, executed: bool = False) -> ValidationReport:
    """All checks; ``standing`` forces the floating-base check on or off (default: what ``stance``
    decides from the motion, off for locomotion); ``executed`` adds ``check_executed``."""
    st = stance(motion)
    checks = [check_limits(motion), check_kinematic(motion), check_dynamic(motion)]
    if standing if standing is not None else st.kind != "locomotion":
        checks.append(check_standing(motion, st))
    if executed:
        checks.append(check_executed(motion))
    return ValidationReport(motion.text, motion.duration, checks, st.kind, st.why)


def replay_gui(motion: Motion) -> None:
    """Show the motion on the robot in PyBullet's GUI (real time, pelvis fixed). Needs a display."""
    import os
    import time

    from . import pybullet

    pb = pybullet()
    if not os.environ.get("DISPLAY"):
        raise MotionError("--gui needs a display (DISPLAY is not set)")
    client = pb.connect(pb.GUI)
    try:
        body = pb.loadURDF(str(urdf_path()), [0, 0, STANDING_PELVIS_HEIGHT], useFixedBase=True, physicsClientId=client)
        names = [pb.getJointInfo(body, i, physicsClientId=client)[1].decode() for i in range(NUM_JOINTS)]
        index = [names.index(j) for j in JOINT_NAMES]
        for q in motion.positions:
            for k, j in enumerate(index):
                pb.resetJointState(body, j, float(q[k]), physicsClientId=client)
            time.sleep(1.0 / motion.fps)
    finally:
        pb.disconnect(client)


def format_report(report: ValidationReport, title: str | None = None) -> str:
    head = f"{title}: " if title else ""
    lines = [f'{head}"{report.text}" ({report.duration_s:.2f} s): {"PASS" if report.passed else "FAIL"}']
    if report.stance:
        skipped = (
            "; standing replay skipped"
            if report.stance == "locomotion" and "standing" not in [c.name for c in report.checks]
            else ""
        )
        lines.append(f"  stance     {report.stance}: {report.stance_why}{skipped}")
    for c in report.checks:
        lines.append(f"  {c.name:<10} {'ok  ' if c.passed else 'FAIL'}  {c.summary}")
    return "\n".join(lines)


def write_json(reports: list[ValidationReport], path: str | Path) -> None:
    from .. import atomic

    data = reports[0].to_dict() if len(reports) == 1 else {"motions": [r.to_dict() for r in reports]}
    atomic.write_json(path, data)
