"""``textmotion/TrackMotion-v0``: a Gymnasium environment in which one policy tracks any motion in
PyBullet, DeepMimic-style, with the pelvis in the sagittal plane (``planar``).

The reference is a whole clip, not a looped stride: its joint angles and the grounded pelvis
(``textmotion.grounding``: x forward, height, pitch), followed by ``STAND_AFTER`` seconds of its
last pose, so a policy must also come to rest. The observation holds the robot's state and the
reference ``LOOKAHEAD`` frames ahead (joints and pelvis, the pelvis relative to the robot's), so
that one policy tracks any clip. The action is a bounded residual on the reference's PD
targets. Rewards: DeepMimic's pose, velocity, end-effector and pelvis terms. Episodes start at a
random time of a random clip in the reference's state (reference state initialisation), drawn
more often where the policy fell before (``Curriculum``, as BeyondMimic samples failures), and
end on a fall or a pelvis more than ``MAX_PELVIS_ERROR`` from the reference.

Observation (``OBS_DIM``): pelvis height change and pitch, their rates and the forward speed (5),
joint angles and 0.1 x rates (28), and for each look-ahead frame the reference joints (14) and
pelvis x (relative), height change and pitch (3). Action: 14 residuals in [-1, 1], times
``ACTION_SCALE`` rad.
"""

from __future__ import annotations

from dataclasses import dataclass

import gymnasium as gym
import numpy as np

from ..motion import Motion
from ..robot import NUM_JOINTS, STANDING_PELVIS_HEIGHT, forward_kinematics
from .planar import CONTROL_HZ, PlanarEnv, PlanarRobot, Randomization

ACTION_SCALE = 0.3
LOOKAHEAD = (1, 5, 10, 25)  # control steps ahead the observation shows the reference (up to 0.5 s)
STAND_AFTER = 1.0  # s of the last pose after each clip
MAX_PELVIS_ERROR = 0.5  # m: further than this from the reference's pelvis ends an episode
FALL_PITCH = 0.8  # rad of pelvis pitch off the reference's that ends an episode
FALL_DROP = 0.3  # m the pelvis may be below the reference's before the episode ends as a fall
OBS_DIM = 5 + 2 * NUM_JOINTS + len(LOOKAHEAD) * (NUM_JOINTS + 3)
_ENDS = ("l_hand", "r_hand", "l_foot", "r_foot")


@dataclass
class Clip:
    """A reference at ``CONTROL_HZ``: joints, their rates, the grounded pelvis and the end effectors."""

    q: np.ndarray  # [N, 14]
    qd: np.ndarray  # [N, 14]
    root: np.ndarray  # [N, 3] pelvis x (m, forward), height change from standing (m), pitch (rad)
    ends: np.ndarray  # [N, 4, 3] hands and feet relative to the pelvis
    name: str  # what it is, for the per-kind figures

    @property
    def frames(self) -> int:
        return len(self.q)


def clip(motion: Motion, name: str | None = None) -> Clip:
    """``motion`` as a reference: resampled to ``CONTROL_HZ``, grounded, with its last pose held
    ``STAND_AFTER`` seconds."""
    from ..grounding import ground

    m = motion.resample(CONTROL_HZ)
    q = m.positions.astype(np.float64)
    q = np.concatenate([q, np.repeat(q[-1:], int(STAND_AFTER * CONTROL_HZ), axis=0)])
    g = ground(Motion(q.astype(np.float32), CONTROL_HZ, m.text))
    root = np.stack([g.root_position[:, 0], g.root_position[:, 2] - STANDING_PELVIS_HEIGHT, g.root_pitch], axis=1)
    qd = np.gradient(q, axis=0) * CONTROL_HZ
    fk = forward_kinematics(q, root_position=np.zeros(3))
    ends = np.stack([fk[e] for e in _ENDS], axis=1)
    return Clip(q, qd, root, ends, name or m.text)


class Curriculum:
    """Where episodes start: each clip's start times in bins, drawn in proportion to how often
    episodes that started there fell (plus a floor, so every bin keeps being seen)."""

    BIN_S = 1.0
    FLOOR = 0.2

    def __init__(self, clips: list[Clip]):
        self.bins = [max(1, int(np.ceil(c.frames / (self.BIN_S * CONTROL_HZ)))) for c in clips]
        self.falls = [np.zeros(n) for n in self.bins]
        self.tries = [np.zeros(n) for n in self.bins]

    def draw(self, rng: np.random.Generator) -> tuple[int, int]:
        """(clip, bin) to start from."""
        weights = np.concatenate(
            [self.FLOOR + f / np.maximum(t, 1) for f, t in zip(self.falls, self.tries, strict=True)]
        )
        i = int(rng.choice(len(weights), p=weights / weights.sum()))
        offsets = np.cumsum([0, *self.bins])
        c = int(np.searchsorted(offsets, i, side="right") - 1)
        return c, i - int(offsets[c])

    def record(self, clip_index: int, bin_index: int, fell: bool) -> None:
        self.tries[clip_index][bin_index] += 1
        self.falls[clip_index][bin_index] += fell


class TrackMotionEnv(PlanarEnv):
    def __init__(
        self,
        clips: list[Clip],
        randomize: bool = False,
        obs_noise: float = 0.0,
        randomization: Randomization | None = None,
        curriculum: bool = True,
        render_mode: str | None = None,
    ):
        if not clips:
            raise ValueError("TrackMotionEnv needs at least one clip")
        self.clips = clips
        self.randomize = randomize
        self.rand = randomization or Randomization()
        self.obs_noise = obs_noise
        self.curriculum = Curriculum(clips) if curriculum else None
        self.render_mode = render_mode
        self.sim = PlanarRobot(gui=render_mode == "human")
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (OBS_DIM,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (NUM_JOINTS,), np.float32)
        self.clip_index, self.bin, self.t = 0, 0, 0
        self.pending: list[np.ndarray] = []
        self.strength, self.latency, self.push_every = np.ones(NUM_JOINTS), 0, 0
        self.push, self.push_left, self.steps = 0.0, 0, 0

    @property
    def ref(self) -> Clip:
        return self.clips[self.clip_index]

    def _at(self, offset: int = 0) -> int:
        return min(self.t + offset, self.ref.frames - 1)

    def _obs(self) -> np.ndarray:
        assert self.sim is not None
        (x, z, pitch), (vx, vz, vpitch) = self.sim.root()
        q, qd = self.sim.joints()
        ahead = []
        for k in LOOKAHEAD:
            f = self._at(k)
            rx, rz, rp = self.ref.root[f]
            ahead += [self.ref.q[f], [rx - x, rz, rp]]
        obs = np.concatenate([[z, pitch, vx, vz, vpitch], q, 0.1 * qd, *ahead]).astype(np.float32)
        return self._noisy(obs)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        assert self.sim is not None
        rng = self.np_random
        options = options or {}
        on = self.rand.enabled if self.randomize else {}
        self.strength, self.latency, self.push_every = self.sim.randomize(rng, self.rand, on)
        if "clip" in options:  # an execution: this clip from its start
            self.clip_index, self.bin, self.t = int(options["clip"]), -1, int(options.get("start", 0))
        elif self.curriculum is not None:
            self.clip_index, self.bin = self.curriculum.draw(rng)
            lo = int(self.bin * Curriculum.BIN_S * CONTROL_HZ)
            self.t = int(
                rng.integers(lo, max(lo + 1, min(self.ref.frames - 1, lo + int(Curriculum.BIN_S * CONTROL_HZ))))
            )
        else:
            self.clip_index, self.bin = int(rng.integers(len(self.clips))), -1
            self.t = int(rng.integers(self.ref.frames - 1))
        k = self.t
        rd = np.gradient(self.ref.root, axis=0)[k] * CONTROL_HZ
        # reference state initialisation, 5 mm up so the feet do not start inside the floor
        self.sim.place(self.ref.root[k] + [0.0, 0.005, 0.0], rd, self.ref.q[k], self.ref.qd[k])
        self.steps, self.pending, self.push, self.push_left = 0, [], 0.0, 0
        return self._obs(), {}

    def step(self, action: np.ndarray):
        assert self.sim is not None
        self.t = self._at(1)
        k = self.t
        self._act(action, self.ref.q[k], self.ref.qd[k], ACTION_SCALE)
        root, _ = self.sim.root()
        q, _ = self.sim.joints()
        error = root - self.ref.root[k]
        fell = bool(error[1] < -FALL_DROP or abs(error[2]) > FALL_PITCH)
        lost = bool(abs(error[0]) > MAX_PELVIS_ERROR)
        reward, info = self._reward(k, q, root)
        done = self.t >= self.ref.frames - 1
        if (fell or lost or done) and self.curriculum is not None and self.bin >= 0:
            self.curriculum.record(self.clip_index, self.bin, fell or lost)
        state = {"q": q, "root": root, "fell": fell, "lost": lost, "frame": k}
        return self._obs(), reward, fell or lost, done, info | state

    def _reward(self, k: int, q: np.ndarray, root: np.ndarray) -> tuple[float, dict]:
        assert self.sim is not None
        _, qd = self.sim.joints()
        pose = float(((q - self.ref.q[k]) ** 2).sum())
        vel = float(((qd - self.ref.qd[k]) ** 2).sum())
        fk = forward_kinematics(q, root_position=np.zeros(3))
        ends = float(((np.stack([fk[e][0] for e in _ENDS]) - self.ref.ends[k]) ** 2).sum())
        pelvis = float(((root - self.ref.root[k]) ** 2).sum())
        r = 0.5 * np.exp(-2 * pose) + 0.05 * np.exp(-0.1 * vel) + 0.15 * np.exp(-40 * ends) + 0.3 * np.exp(-10 * pelvis)
        return float(r), {"pose_error": pose, "pelvis_error": pelvis}
