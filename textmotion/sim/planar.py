"""The robot in PyBullet with its pelvis held in the sagittal plane, as the tracking environments
simulate it: the legs only pitch, so the body cannot balance sideways, and the pelvis hangs on x
and z sliders and a pitch hinge (as Walker2D's does). PD position motors capped at the URDF's
effort limits drive the joints at ``CONTROL_HZ``, physics runs ``SUBSTEPS`` times as fast, and
the dynamics can be randomised (friction, link masses, motor strength, action latency, pushes).
"""

from __future__ import annotations

import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from .. import atomic
from ..robot import EFFORT_LIMIT, JOINT_NAMES, LOWER, NUM_JOINTS, STANDING_PELVIS_HEIGHT, UPPER, urdf_path
from . import POSITION_GAIN, VELOCITY_GAIN

CONTROL_HZ = 50
SUBSTEPS = 4  # physics at 200 Hz


@lru_cache(maxsize=1)
def planar_urdf() -> str:
    """The robot's URDF with the pelvis hung on x/z sliders and a pitch hinge (written once)."""
    root = ET.parse(urdf_path()).getroot()

    def link(name: str) -> ET.Element:
        el = ET.Element("link", name=name)
        inertial = ET.SubElement(el, "inertial")
        ET.SubElement(inertial, "mass", value="0.01")
        ET.SubElement(inertial, "inertia", ixx="1e-5", iyy="1e-5", izz="1e-5", ixy="0", ixz="0", iyz="0")
        return el

    def joint(name: str, kind: str, parent: str, child: str, axis: str, lo: float, hi: float) -> ET.Element:
        el = ET.Element("joint", name=name, type=kind)
        ET.SubElement(el, "parent", link=parent)
        ET.SubElement(el, "child", link=child)
        ET.SubElement(el, "origin", xyz="0 0 0", rpy="0 0 0")
        ET.SubElement(el, "axis", xyz=axis)
        ET.SubElement(el, "limit", lower=str(lo), upper=str(hi), effort="0", velocity="100")
        return el

    extra = [
        link("world"),
        link("slide_x"),
        link("slide_z"),
        joint("root_x", "prismatic", "world", "slide_x", "1 0 0", -1000, 1000),
        joint("root_z", "prismatic", "slide_x", "slide_z", "0 0 1", -2, 3),
        joint("root_pitch", "revolute", "slide_z", "pelvis", "0 1 0", -3.14, 3.14),
    ]
    for i, el in enumerate(extra):
        root.insert(i, el)
    out = Path(tempfile.gettempdir()) / "textmotion-planar-humanoid14.urdf"
    # parallel environments write the same file: atomically, so none reads a half-written one
    atomic.write_with(out, lambda tmp: ET.ElementTree(root).write(tmp))
    return str(out)


@dataclass
class Randomization:
    friction: tuple[float, float] = (0.6, 1.2)
    mass_scale: tuple[float, float] = (0.9, 1.1)
    motor_strength: tuple[float, float] = (0.85, 1.0)
    latency_steps: tuple[int, int] = (0, 1)  # actions applied this many control steps late
    push_force: tuple[float, float] = (30.0, 80.0)  # N on the pelvis for 0.1 s, about every 3 s
    enabled: dict = field(
        default_factory=lambda: {"friction": True, "mass": True, "motor": True, "latency": True, "push": True}
    )


class PlanarRobot:
    """One PyBullet client holding the floor and the planar robot; ``root`` is (x, z, pitch), with
    z the pelvis height change from standing."""

    def __init__(self, gui: bool = False):
        from . import pybullet

        pb = self.pb = pybullet()
        self.client = c = pb.connect(pb.GUI if gui else pb.DIRECT)
        pb.setGravity(0, 0, -9.81, physicsClientId=c)
        pb.setTimeStep(1.0 / (CONTROL_HZ * SUBSTEPS), physicsClientId=c)
        self.plane = pb.createMultiBody(0, pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=c), physicsClientId=c)
        # the sliders' zero is the standing pelvis height: root_z is the height change from standing
        self.body = pb.loadURDF(planar_urdf(), [0, 0, STANDING_PELVIS_HEIGHT], useFixedBase=True, physicsClientId=c)
        names = [
            pb.getJointInfo(self.body, i, physicsClientId=c)[1].decode()
            for i in range(pb.getNumJoints(self.body, physicsClientId=c))
        ]
        self.root_index = [names.index(n) for n in ("root_x", "root_z", "root_pitch")]
        self.index = [names.index(n) for n in JOINT_NAMES]
        links = [pb.getJointInfo(self.body, i, physicsClientId=c)[12].decode() for i in range(len(names))]
        self.feet = [links.index(f) for f in ("l_foot", "r_foot")]
        self.base_mass = {i: pb.getDynamicsInfo(self.body, i, physicsClientId=c)[0] for i in range(len(names))}
        pb.setJointMotorControlArray(
            self.body, self.root_index, pb.VELOCITY_CONTROL, forces=[0, 0, 0], physicsClientId=c
        )

    def root(self) -> tuple[np.ndarray, np.ndarray]:
        s = self.pb.getJointStates(self.body, self.root_index, physicsClientId=self.client)
        return np.array([x[0] for x in s]), np.array([x[1] for x in s])

    def joints(self) -> tuple[np.ndarray, np.ndarray]:
        s = self.pb.getJointStates(self.body, self.index, physicsClientId=self.client)
        return np.array([x[0] for x in s]), np.array([x[1] for x in s])

    def torques(self) -> np.ndarray:
        """The torque each joint's motor applied in the last physics step (N m)."""
        s = self.pb.getJointStates(self.body, self.index, physicsClientId=self.client)
        return np.array([x[3] for x in s])

    def feet_down(self) -> tuple[bool, bool]:
        """Whether the (left, right) foot touches the floor."""
        touching = {cp[3] for cp in self.pb.getContactPoints(self.body, self.plane, physicsClientId=self.client)}
        return self.feet[0] in touching, self.feet[1] in touching

    def randomize(self, rng: np.random.Generator, rand: Randomization, on: dict) -> tuple[np.ndarray, int, int]:
        """New dynamics for an episode: (motor strength per joint, action latency in control steps,
        control steps between pushes or 0), drawn where ``on`` enables them, nominal otherwise."""
        pb, c = self.pb, self.client
        friction = rng.uniform(*rand.friction) if on.get("friction") else 0.9
        pb.changeDynamics(self.plane, -1, lateralFriction=friction, physicsClientId=c)
        for i, m in self.base_mass.items():
            scale = rng.uniform(*rand.mass_scale) if on.get("mass") else 1.0
            pb.changeDynamics(self.body, i, mass=m * scale, lateralFriction=friction, physicsClientId=c)
        strength = rng.uniform(*rand.motor_strength, NUM_JOINTS) if on.get("motor") else np.ones(NUM_JOINTS)
        latency = int(rng.integers(rand.latency_steps[0], rand.latency_steps[1] + 1)) if on.get("latency") else 0
        return strength, latency, int(3 * CONTROL_HZ) if on.get("push") else 0

    def place(self, root: np.ndarray, root_velocity: np.ndarray, q: np.ndarray, qd: np.ndarray) -> None:
        """Put the robot in a state: root (x, z, pitch) and its rates, joint angles and rates."""
        for i, p, v in zip(self.root_index, root, root_velocity, strict=True):
            self.pb.resetJointState(self.body, i, float(p), float(v), physicsClientId=self.client)
        for j, i in enumerate(self.index):
            self.pb.resetJointState(self.body, i, float(q[j]), float(qd[j]), physicsClientId=self.client)

    def drive(self, target: np.ndarray, target_velocity: np.ndarray, strength: np.ndarray, push: float = 0.0) -> None:
        """One control step: PD targets, then ``SUBSTEPS`` physics steps (``push``: N forward on
        the pelvis at each)."""
        pb, c = self.pb, self.client
        pb.setJointMotorControlArray(
            self.body,
            self.index,
            pb.POSITION_CONTROL,
            targetPositions=target.tolist(),
            targetVelocities=target_velocity.tolist(),
            forces=(EFFORT_LIMIT * strength).tolist(),
            positionGains=[POSITION_GAIN] * NUM_JOINTS,
            velocityGains=[VELOCITY_GAIN] * NUM_JOINTS,
            physicsClientId=c,
        )
        for _ in range(SUBSTEPS):
            if push:  # external forces last one physics step: apply it at each
                pb.applyExternalForce(
                    self.body, self.root_index[2], [push, 0, 0], [0, 0, 0], pb.WORLD_FRAME, physicsClientId=c
                )
            pb.stepSimulation(physicsClientId=c)

    def close(self) -> None:
        if self.client is not None:
            self.pb.disconnect(self.client)
            self.client = None


class PlanarEnv(gym.Env):
    """A Gymnasium environment on a ``PlanarRobot`` (``self.sim``), closed with it."""

    # Gymnasium's convention: metadata on the class (gymnasium.Env declares it so)
    metadata: dict[str, Any] = {"render_modes": ["human"], "render_fps": CONTROL_HZ}  # noqa: RUF012
    sim: PlanarRobot | None
    rand: Randomization
    strength: np.ndarray  # this episode's motor strength per joint
    latency: int  # control steps an action waits before it is applied
    push_every: int  # control steps between pushes (0: none)
    pending: list[np.ndarray]
    push: float
    push_left: int
    steps: int

    obs_noise: float  # std of the Gaussian noise on every observation

    def _noisy(self, obs: np.ndarray) -> np.ndarray:
        """``obs`` with the observation noise, where there is any."""
        if self.obs_noise:
            obs += self.np_random.normal(0, self.obs_noise, obs.shape).astype(np.float32)
        return obs

    def _act(self, action: np.ndarray, q: np.ndarray, qd: np.ndarray, scale: float) -> None:
        """One control step: the action (residuals in [-1, 1], times ``scale`` rad, applied
        ``latency`` steps late) on the reference targets ``q``, ``qd``, with a push due now."""
        assert self.sim is not None
        self.pending.append(np.clip(np.asarray(action, dtype=np.float64), -1, 1))
        applied = self.pending.pop(0) if len(self.pending) > self.latency else np.zeros(NUM_JOINTS)
        target = np.clip(q + scale * applied, LOWER, UPPER)
        if self.push_every and self.steps % self.push_every == self.push_every // 2:
            self.push = self.np_random.uniform(*self.rand.push_force) * self.np_random.choice([-1.0, 1.0])
            self.push_left = CONTROL_HZ // 10  # 0.1 s
        self.sim.drive(target, qd, self.strength, self.push if self.push_left else 0.0)
        self.push_left = max(0, self.push_left - 1)
        self.steps += 1

    def render(self):
        return None

    def close(self) -> None:
        if self.sim is not None:
            self.sim.close()
            self.sim = None


def register() -> None:
    """``textmotion/WalkTrack-v0`` and ``textmotion/TrackMotion-v0`` in Gymnasium's registry."""
    for name, entry in (
        ("textmotion/WalkTrack-v0", "textmotion.sim.walk_env:WalkTrackEnv"),
        ("textmotion/TrackMotion-v0", "textmotion.sim.track_env:TrackMotionEnv"),
    ):
        if name not in gym.registry:
            gym.register(name, entry_point=entry, max_episode_steps=None)
