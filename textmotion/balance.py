"""The balance projection: after the joint-limit projection, keep the centre of mass over the feet.

Frame by frame the motion is grounded (``grounding``: the pelvis pitch and height that stand it on
the floor) and its centre of mass compared with the support of the soles on the floor, fore and
aft. Where it lies outside, or within ``MARGIN`` of an edge, the legs change by the least that
brings it back, by one of the two strategies people use: the ankles tip the legs over the feet
(a bow pushes the hips back), and the hips fold the trunk forward over the knees (a squat leans
in). The change is found by a coarse-to-fine search over both (the same for both legs, as the
frames it applies to stand on both feet), smoothed over time, and the joint limits, velocity
included, are projected again.

Only frames that stand on two flat feet are changed: on the toes the support is a line the
centre of mass cannot stay over, and on one foot it cannot get there sideways (this body has no
hip roll); walking is left to its gait and sitting to the seat. ``stance`` decides all of these
from the motion itself.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from .grounding import foot_pitch, pelvis_pitch
from .motion import Motion, project
from .robot import JOINT_INDEX, LOWER, UPPER, forward_kinematics, sole_corners
from .stance import TOUCH_HEIGHT, stance

MARGIN = 0.03  # m: the centre of mass is kept this far inside the support's front and back edges
FLAT = 0.05  # rad: a sole within this of level stands flat
ANKLES = [JOINT_INDEX["l_ankle_pitch"], JOINT_INDEX["r_ankle_pitch"]]
HIPS = [JOINT_INDEX["l_hip_pitch"], JOINT_INDEX["r_hip_pitch"]]
# the search: ankle and hip changes on a coarse grid, then a finer one around the best
ANKLE_RANGE, HIP_RANGE = (-0.8, 0.8), (-0.2, 1.0)  # rad
COARSE, FINE = 0.2, 0.05  # rad
HIP_COST = 2.0  # a hip radian costs this many ankle radians: the trunk's lean shows, the ankles' hardly
SMOOTH_S = 0.1  # s: std of the Gaussian that smooths the changes over time
SEARCH_HZ = 12.5  # frames per second the search runs at
PASSES = 3  # corrections, each against the zero-moment point of the motion as the last left it
# a motion whose centre of mass leaves the support in fewer of its two-footed frames than this is
# left alone: the standing replay holds such brief excursions, and changing the ankles of a motion
# that stands was seen to make it fall (lower, nod, raise)
LEAVE_BELOW = 0.05


@dataclass
class BalanceReport:
    """What the balance projection did to a motion."""

    stance: str  # what ``stance`` decided
    frames_changed: int
    num_frames: int
    max_change_rad: float
    mean_change_rad: float  # over the changed frames, hips and ankles
    outside_before: float  # share of the two-flat-feet frames with the centre of mass outside the support
    outside_after: float
    skipped: str = ""  # why nothing was done, if so

    def summary(self) -> str:
        if self.skipped:
            return f"balance: {self.skipped}"
        if self.frames_changed == 0:
            return f"balance: no change (the centre of mass stays over the feet; {self.stance})"
        return (
            f"balance: changed {self.frames_changed}/{self.num_frames} frames, max {self.max_change_rad:.3f} rad, "
            f"mean {self.mean_change_rad:.3f} rad; centre of mass outside the support "
            f"{100 * self.outside_before:.0f}% -> {100 * self.outside_after:.0f}% of two-footed frames"
        )

    def to_dict(self) -> dict:
        return asdict(self)


def support_offset(
    q: np.ndarray, support: np.ndarray, margin: float = 0.0, lead: np.ndarray | float = 0.0
) -> np.ndarray:
    """[N] how far the centre of mass, moved by ``lead`` (m, the dynamic term of the zero-moment
    point), lies beyond the support's front (+) or back (-) edge, less ``margin`` (0 inside), for
    poses [N, 14] grounded with these support shares [N, 2]."""
    n = len(q)
    pitch = pelvis_pitch(foot_pitch(q), support)
    c, s = np.cos(pitch), np.sin(pitch)
    rot = np.zeros((n, 3, 3))
    rot[:, 0, 0], rot[:, 0, 2], rot[:, 1, 1], rot[:, 2, 0], rot[:, 2, 2] = c, s, 1.0, -s, c
    zero = np.zeros((n, 3))
    corners = sole_corners(q, zero, rot).reshape(n, -1, 3)
    touching = corners[..., 2] <= corners[..., 2].min(1, keepdims=True) + TOUCH_HEIGHT
    back = np.where(touching, corners[..., 0], np.inf).min(1) + margin
    front = np.where(touching, corners[..., 0], -np.inf).max(1) - margin
    mid = (back + front) / 2
    back, front = np.minimum(back, mid), np.maximum(front, mid)  # narrower than the margins: its middle
    com = forward_kinematics(q, zero, rot)["com"][:, 0] + lead
    return np.where(com > front, com - front, np.where(com < back, com - back, 0.0))


def zmp_lead(com: np.ndarray, fps: float) -> np.ndarray:
    """[T] the zero-moment point's distance ahead of the centre of mass (m), from the grounded
    centre of mass's accelerations (the cart-table model): -z * x'' / (g + z'')."""
    dt = 1.0 / fps
    acc = np.gradient(np.gradient(com, dt, axis=0), dt, axis=0)
    acc = _smooth(acc, fps)
    return -com[:, 2] * acc[:, 0] / np.maximum(9.81 + acc[:, 2], 1.0)


def _search(
    q: np.ndarray,
    support: np.ndarray,
    lead: np.ndarray,
    centre: np.ndarray,
    step: float,
    span: tuple[tuple[float, float], tuple[float, float]],
) -> tuple[np.ndarray, np.ndarray]:
    """Per frame the (ankle, hip) change on a grid of ``step`` within ``span`` (per-frame
    [N, 2] ranges around ``centre`` [N, 2]) with the least cost that keeps the centre of mass
    inside the margins, or else the one nearest to inside."""
    n = len(q)
    best = np.full(n, np.inf)
    choice = np.zeros((n, 2))
    ankles = np.arange(span[0][0], span[0][1] + 1e-9, step)
    hips = np.arange(span[1][0], span[1][1] + 1e-9, step)
    for da in ankles:
        for dh in hips:
            d = centre + (da, dh)
            cand = q.copy()
            cand[:, ANKLES] += d[:, :1]
            cand[:, HIPS] += d[:, 1:]
            within = ((cand[:, ANKLES] >= LOWER[ANKLES]) & (cand[:, ANKLES] <= UPPER[ANKLES])).all(1) & (
                (cand[:, HIPS] >= LOWER[HIPS]) & (cand[:, HIPS] <= UPPER[HIPS])
            ).all(1)
            # level soles stay level: the change may not tip a foot onto its toes
            soles = foot_pitch(cand)
            level = (np.abs(soles + np.maximum(0.0, -soles)) <= FLAT).all(1)
            outside = np.abs(support_offset(cand, support, MARGIN, lead))
            cost = 100.0 * outside + np.abs(d[:, 0]) + HIP_COST * np.abs(d[:, 1])
            cost = np.where(within & level, cost, np.inf)
            better = cost < best
            best[better] = cost[better]
            choice[better] = d[better]
    return choice, best


def balance(motion: Motion) -> tuple[Motion, BalanceReport]:
    """``motion`` with its centre of mass kept over the feet (see the module docstring)."""
    # one function: the search, its smoothing and the report share the same per-frame masks
    # (which frames stand on two flat feet, which were outside before), read once here
    st = stance(motion)
    n = motion.num_frames
    if st.kind in ("locomotion", "one_leg"):
        why = "a gait balances by stepping" if st.kind == "locomotion" else "on one foot it would have to lean sideways"
        return motion, BalanceReport(st.kind, 0, n, 0.0, 0.0, 0.0, 0.0, skipped=f"left alone: {st.why}; {why}")
    q0 = motion.positions.astype(np.float64)
    support = st.grounded.support
    world_pitch = foot_pitch(q0) + st.grounded.root_pitch[:, None]
    two_flat = st.contact.all(1) & (np.abs(world_pitch) <= FLAT).all(1) & ~st.on_seat
    lead = zmp_lead(st.com, motion.fps)
    before = support_offset(q0, support, 0.0, lead) != 0
    share_before = float(before[two_flat].mean()) if two_flat.any() else 0.0

    def unchanged(why: str) -> tuple[Motion, BalanceReport]:
        return motion, BalanceReport(st.kind, 0, n, 0.0, 0.0, share_before, share_before, skipped=f"left alone: {why}")

    if share_before < LEAVE_BELOW:
        return unchanged(f"the centre of mass leaves the support in {100 * share_before:.0f}% of the frames")
    q = q0.copy()
    for k in range(PASSES):  # the dynamic term depends on the motion it corrects: a few passes
        if k:
            lead = zmp_lead(stance(Motion(q.astype(np.float32), motion.fps, motion.text)).com, motion.fps)
        # searched on every few frames (the change is smooth over SMOOTH_S), then interpolated
        every = max(1, int(motion.fps / SEARCH_HZ))
        todo = np.flatnonzero(two_flat & (support_offset(q, support, MARGIN, lead) != 0))
        todo = todo[todo % every == 0]
        if not len(todo):
            break
        sub, sup = q[todo], support[todo]
        coarse, _ = _search(sub, sup, lead[todo], np.zeros((len(todo), 2)), COARSE, (ANKLE_RANGE, HIP_RANGE))
        fine, cost = _search(sub, sup, lead[todo], coarse, FINE, ((-COARSE, COARSE), (-COARSE, COARSE)))
        found = np.where(np.isfinite(cost)[:, None], fine, 0.0)
        # frames in between take the change of their nearest searched neighbours; frames that
        # needed none keep none
        keys = np.flatnonzero(two_flat[::every]) * every
        values = np.zeros((len(keys), 2))
        values[np.searchsorted(keys, todo)] = found
        delta = (
            np.stack([np.interp(np.arange(n), keys, values[:, j]) for j in range(2)], axis=1)
            if len(keys)
            else np.zeros((n, 2))
        )
        delta = _smooth(delta, motion.fps) * two_flat[:, None]
        q[:, ANKLES] += delta[:, :1]
        q[:, HIPS] += delta[:, 1:]
    out, _ = project(Motion(q.astype(np.float32), motion.fps, motion.text, dict(motion.metadata)))
    change = np.abs(out.positions.astype(np.float64) - q0)[:, ANKLES + HIPS]
    changed = change.max(1) > 1e-6
    after = support_offset(out.positions.astype(np.float64), support, 0.0, zmp_lead(stance(out).com, motion.fps)) != 0
    share_after = float(after[two_flat].mean())
    if share_after >= share_before:  # the search found nothing better: the motion as it was
        return unchanged(f"no change found keeps the centre of mass over the feet better ({100 * share_after:.0f}%)")
    report = BalanceReport(
        st.kind,
        int(changed.sum()),
        n,
        float(change.max()),
        float(change[changed].mean()) if changed.any() else 0.0,
        share_before,
        share_after,
    )
    return out, report


def _smooth(delta: np.ndarray, fps: float) -> np.ndarray:
    """Gaussian smoothing over time (per column), so that frame-by-frame changes join up."""
    sigma = SMOOTH_S * fps
    radius = int(3 * sigma)
    if radius < 1 or not delta.any():
        return delta
    kernel = np.exp(-0.5 * (np.arange(-radius, radius + 1) / sigma) ** 2)
    kernel /= kernel.sum()
    padded = np.pad(delta, ((radius, radius), (0, 0)), mode="edge")
    return np.stack([np.convolve(padded[:, j], kernel, mode="valid") for j in range(delta.shape[1])], axis=1)
