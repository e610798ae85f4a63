"""``textmotion/WalkTrack-v0``: a Gymnasium environment in which a policy tracks a walking
reference in PyBullet (DeepMimic-style imitation).

The legs have pitch joints only, so the body cannot balance sideways: the pelvis is held in the
sagittal plane (x and z translation and pitch), as in Walker2D, by three joints between the world
and the pelvis. The reference is one stride of a walking ``Motion`` looped by a phase variable;
its forward speed follows from the legs (the stance foot does not slide). Each episode draws its
reference from a pool (by default synthetic walks of normal and slow pace and several stride
lengths), so that the policy executes walks it was not trained on, such as the diffusion model's.

Observation: sin/cos of the phase, pelvis height, pitch and their rates, forward speed, the
reference's speed, joint positions and velocities, and the reference's next targets. Action:
residuals (scaled by ``ACTION_SCALE`` rad) added to the reference targets of PD position motors
capped at the URDF's effort limits. Reward: DeepMimic's pose, velocity, end-effector and root
terms, plus forward progress. Reference state initialisation, early termination on a fall, and switchable domain
randomisation (friction, link masses, motor strength, action latency, pushes) and observation noise.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import gymnasium as gym
import numpy as np

from ..errors import TextMotionError
from ..motion import Motion
from ..robot import JOINT_INDEX, NUM_JOINTS, STANDING_PELVIS_HEIGHT, forward_kinematics
from ..semantics import zigzag
from . import FALL_DROP
from .planar import CONTROL_HZ, PlanarEnv, PlanarRobot, Randomization

ACTION_SCALE = 0.3
FALL_PITCH = 0.8  # rad: an episode ends when the pelvis pitches this far (looser than the validator's fall tilt)
_ENDS = ("l_hand", "r_hand", "l_foot", "r_foot")


@dataclass
class Reference:
    """One looped stride: joint angles and velocities, pelvis height and forward speed, per frame."""

    q: np.ndarray  # [N, 14]
    qd: np.ndarray  # [N, 14]
    height: np.ndarray  # [N] pelvis height that keeps the lower foot on the ground
    speed: float  # m/s forward, from the stance foot
    ends: np.ndarray  # [N, 4, 3] hands and feet relative to the pelvis
    fps: float

    @property
    def period(self) -> float:
        return len(self.q) / self.fps


def stride(motion: Motion) -> Reference:
    """Cut one stride (left hip peak to the next) out of a walking motion and derive its root motion."""
    m = motion.resample(CONTROL_HZ)
    hip = m.joint("l_hip_pitch").astype(np.float64)
    peaks = [end for _, end, size in zigzag(hip, 0.2) if size > 0]
    if len(peaks) < 2:
        raise TextMotionError("the reference needs at least two strides of the left hip (is it a walk?)")
    a, b = peaks[len(peaks) // 2 - 1], peaks[len(peaks) // 2]
    q = m.positions[a:b].astype(np.float64)
    # close the loop: a generated stride rarely ends exactly where it began, and a jump in the
    # targets at every wrap would kick the robot; spread the mismatch over the stride
    q += (m.positions[b] - m.positions[a])[None] * -np.arange(len(q))[:, None] / len(q)
    qd = (np.roll(q, -1, axis=0) - q) * CONTROL_HZ
    fk = forward_kinematics(q, root_position=np.zeros(3))
    feet = np.stack([fk["l_foot"], fk["r_foot"]], axis=1)  # relative to the pelvis
    stance = feet[:, :, 2].argmin(axis=1)
    foot_x = feet[np.arange(len(q)), stance, 0]
    # the stance foot stays put, so the pelvis moves forward as fast as that foot moves back
    step = -(np.roll(foot_x, -1) - foot_x)
    step[np.roll(stance, -1) != stance] = np.nan  # support switches: no single stance foot
    speed = float(np.nanmean(step) * CONTROL_HZ)
    height = -feet[:, :, 2].min(axis=1)
    ends = np.stack([fk[e] for e in _ENDS], axis=1)
    return Reference(q, qd, height, speed, ends, CONTROL_HZ)


def default_reference() -> Motion:
    """A synthetic walk at normal pace (fixed seed), long enough to cut a stride from."""
    from ..synth import sample_clip

    return sample_clip(np.random.default_rng(7), kind="walk", count=4, speed=None, size=None).motion


def synthetic_walks(size: int = 32, seed: int = 7) -> list[Motion]:
    """Synthetic walks at normal and slow pace, with normal, small and long steps (quick walks,
    1.2-1.7 m/s at this size, are left out: a jog rather than a walk for a 1.5 m robot)."""
    from ..synth import sample_clip

    rng = np.random.default_rng(seed)
    walks = [default_reference()]
    while len(walks) < size:
        speed = [None, None, "slow"][len(walks) % 3]
        size_word = [None, None, "small", "big"][len(walks) % 4]
        walks.append(sample_clip(rng, kind="walk", count=4, speed=speed, size=size_word).motion)
    return walks


@lru_cache(maxsize=4)
def reference_pool(size: int = 32, seed: int = 7) -> tuple[Reference, ...]:
    """The strides of ``synthetic_walks``: the references an environment draws from by default."""
    return tuple(stride(m) for m in synthetic_walks(size, seed))


class WalkTrackEnv(PlanarEnv):
    def __init__(
        self,
        reference: Motion | list[Motion] | None = None,
        randomize: bool = False,
        obs_noise: float = 0.0,
        episode_seconds: float = 20.0,
        motor_strength: dict[str, float] | None = None,
        randomization: Randomization | None = None,
        render_mode: str | None = None,
    ):
        if reference is None:
            self.refs = reference_pool()
        else:
            self.refs = tuple(stride(m) for m in ([reference] if isinstance(reference, Motion) else reference))
        self.ref = self.refs[0]
        self.randomize = randomize
        self.rand = randomization or Randomization()
        self.obs_noise = obs_noise
        self.max_steps = int(episode_seconds * CONTROL_HZ)
        self.fault = np.ones(NUM_JOINTS)
        for name, scale in (motor_strength or {}).items():
            self.fault[JOINT_INDEX[name]] = scale
        self.render_mode = render_mode
        self.sim = PlanarRobot(gui=render_mode == "human")
        obs_dim = 2 + 6 + NUM_JOINTS * 3
        self.observation_space = gym.spaces.Box(-np.inf, np.inf, (obs_dim,), np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (NUM_JOINTS,), np.float32)
        self.strength = np.ones(NUM_JOINTS)
        self.pending: list[np.ndarray] = []

    # -- state ---------------------------------------------------------------------------------

    def _root(self) -> tuple[np.ndarray, np.ndarray]:
        assert self.sim is not None
        return self.sim.root()

    def _joints(self) -> tuple[np.ndarray, np.ndarray]:
        assert self.sim is not None
        return self.sim.joints()

    def _frame(self, offset: int = 0) -> int:
        return (self.phase_frame + offset) % len(self.ref.q)

    def _obs(self) -> np.ndarray:
        (_x, z, pitch), (vx, vz, vpitch) = self._root()
        q, qd = self._joints()
        phase = 2 * np.pi * self._frame() / len(self.ref.q)
        obs = np.concatenate(
            [
                [np.sin(phase), np.cos(phase), z - STANDING_PELVIS_HEIGHT, pitch, vx, vz, vpitch, self.ref.speed],
                q,
                0.1 * qd,
                self.ref.q[self._frame(1)],
            ]
        ).astype(np.float32)
        return self._noisy(obs)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        assert self.sim is not None
        rng = self.np_random
        on = self.rand.enabled if self.randomize else {}
        strength, self.latency, self.push_every = self.sim.randomize(rng, self.rand, on)
        self.strength = strength * self.fault
        self.ref = self.refs[int(rng.integers(len(self.refs)))]
        # reference state initialisation: start anywhere in the stride, in the reference's state
        self.phase_frame = int(rng.integers(len(self.ref.q))) if (options or {}).get("random_phase", True) else 0
        k = self._frame()
        self.sim.place(
            np.array([0.0, self.ref.height[k] - STANDING_PELVIS_HEIGHT + 0.005, 0.0]),
            np.array([self.ref.speed, 0.0, 0.0]),
            self.ref.q[k],
            self.ref.qd[k],
        )
        self.steps, self.pending = 0, []
        self.push, self.push_left = 0.0, 0
        return self._obs(), {}

    def step(self, action: np.ndarray):
        assert self.sim is not None
        self.phase_frame += 1
        k = self._frame()
        self._act(action, self.ref.q[k], self.ref.qd[k], ACTION_SCALE)
        obs = self._obs()
        reward, info = self._reward(k)
        root, _ = self._root()
        x, z, pitch = root
        q, _ = self._joints()
        fallen = z < -FALL_DROP or abs(pitch) > FALL_PITCH  # z: the pelvis against its standing height
        # the state a rollout records travels in info, so that wrapped environments pass it on
        state = {"x": x, "fallen": bool(fallen), "q": q, "root": root}
        return obs, reward, bool(fallen), self.steps >= self.max_steps, info | state

    def _reward(self, k: int) -> tuple[float, dict]:
        q, qd = self._joints()
        (_x, z, pitch), (vx, _, _) = self._root()
        pose = float(((q - self.ref.q[k]) ** 2).sum())
        vel = float(((qd - self.ref.qd[k]) ** 2).sum())
        fk = forward_kinematics(q, root_position=np.zeros(3))
        ends = float(((np.stack([fk[e][0] for e in _ENDS]) - self.ref.ends[k]) ** 2).sum())
        root = (z + STANDING_PELVIS_HEIGHT - self.ref.height[k]) ** 2 + pitch**2
        progress = (vx - self.ref.speed) ** 2
        r = (
            0.45 * np.exp(-2 * pose)
            + 0.05 * np.exp(-0.1 * vel)
            + 0.15 * np.exp(-40 * ends)
            + 0.15 * np.exp(-10 * root)
            + 0.2 * np.exp(-2 * progress)
        )
        return float(r), {"pose_error": pose, "vx": vx}
