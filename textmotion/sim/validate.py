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

The standing check and its screen are ``standing``; the world they replay in, and how it steps,
``world``; the kinematic checks run at the motion's own frame rate. Thresholds are in
``report.THRESHOLDS``.
"""

from __future__ import annotations

import numpy as np

from ..motion import Motion, MotionError
from ..robot import (
    EFFORT_LIMIT,
    JOINT_NAMES,
    LOWER,
    NUM_JOINTS,
    STANDING_PELVIS_HEIGHT,
    UPPER,
    VELOCITY_LIMIT,
    load_robot,
    sole_corners,
    urdf_path,
)
from ..stance import stance
from .report import THRESHOLDS, CheckResult, ValidationReport
from .standing import check_standing
from .world import pd_replay, world

# Contact meant by the motion: the forearms meet in a clap.
ALLOWED_CONTACTS = {frozenset(("l_forearm", "r_forearm"))}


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
    sim = world(fixed=True)
    pb, c = sim.pb, sim.client
    rise = rise_on_toes(motion.positions)
    neighbours = _neighbours()
    feet = {"l_foot", "r_foot"}
    collisions: dict[str, list[int]] = {}
    ground: dict[str, list[int]] = {}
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


def check_dynamic(motion: Motion) -> CheckResult:
    errors, torques = [], []
    for _, target, q, tau in pd_replay(motion, fixed=True):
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
    decides from the motion, off for locomotion); ``executed`` adds ``check_executed``. The
    standing replay has motors and no balance strategy: where the tracker executes a motion
    that the replay fails (a kick, a jump), the replay's failure is reported, not a verdict."""
    st = stance(motion)
    checks = [check_limits(motion), check_kinematic(motion), check_dynamic(motion)]
    if standing if standing is not None else st.kind != "locomotion":
        checks.append(check_standing(motion, st))
    if executed:
        run = check_executed(motion)
        if run.passed and not checks[-1].passed and checks[-1].name == "standing":
            replay = checks.pop()
            summary = f"the PD replay alone (no balance strategy): {replay.summary}; executed by the tracker instead"
            checks.append(CheckResult("standing", True, summary, replay.details | {"superseded_by": "executed"}))
        checks.append(run)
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
