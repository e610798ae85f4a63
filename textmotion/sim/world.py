"""The PyBullet world the checks replay motions in, and the PD replay itself.

One world per thread and kind (pelvis fixed in the air, or free on a floor), built once and set
back to its saved start before each replay: building one (connect, plane, URDF) costs about as
much as replaying a second of motion. A thread's worlds are disconnected when the thread ends, so
that a long-running server's worker threads do not leave PyBullet clients behind. A seated
motion's seat is added for its replay and removed after it. ``Physics`` says how the world
steps; ``REPLAY`` is what the checks use.
"""

from __future__ import annotations

import os
import threading
import weakref
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from ..grounding import ground
from ..motion import Motion
from ..robot import EFFORT_LIMIT, JOINT_NAMES, NUM_JOINTS, STANDING_PELVIS_HEIGHT, urdf_path
from . import POSITION_GAIN, VELOCITY_GAIN, pybullet

SEAT_DEPTH, SEAT_WIDTH = 0.4, 0.5  # m: the seat box of seated motions (behind the robot)


@dataclass(frozen=True)
class Physics:
    """How a replay steps PyBullet."""

    hz: int  # physics steps per second
    solver_iterations: int  # of PyBullet's constraint solver per step (its default: 50)
    substeps: int = 1  # physics steps per control step: the motors' targets are set at hz / substeps

    def __post_init__(self) -> None:
        if self.hz < 50 or self.solver_iterations < 1 or self.substeps < 1 or self.hz % self.substeps:
            raise ValueError(
                f"physics at {self.hz} Hz, {self.solver_iterations} solver iterations, {self.substeps} substeps: "
                "need at least 50 Hz, one iteration and a whole number of substeps per second"
            )

    @property
    def control_hz(self) -> int:
        """Control steps per second."""
        return self.hz // self.substeps


# PyBullet's defaults, which the checks' thresholds were set under. Coarser stepping is cheaper
# but not the same physics: the position motors correct a share of their error per step, so fewer
# steps make weaker motors. Of 237 generated draws, 103 change verdict at 120 Hz (20 iterations),
# 33 at 240 Hz with 10 iterations, and 12 with the targets set once per 4 steps at 240 Hz, for 8%
# less time (eval/replay_physics.py, eval/results/replay_physics.md)
REPLAY = Physics(hz=240, solver_iterations=50)


class World:
    """A PyBullet DIRECT world with the robot and a ground plane; joints mapped by name."""

    def __init__(self, fixed: bool, floor: bool, physics: Physics):
        pb = pybullet()
        self.pb = pb
        self.physics = physics
        self.client = c = pb.connect(pb.DIRECT)
        pb.setGravity(0, 0, -9.81, physicsClientId=c)
        # each stepSimulation is a control step of ``substeps`` physics steps
        pb.setTimeStep(1.0 / physics.control_hz, physicsClientId=c)
        pb.setPhysicsEngineParameter(
            numSolverIterations=physics.solver_iterations, numSubSteps=physics.substeps, physicsClientId=c
        )
        plane = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=c)
        self.plane = pb.createMultiBody(0, plane, physicsClientId=c)
        self.seat: int | None = None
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
        self._start = pb.saveState(physicsClientId=c)
        weakref.finalize(self, _disconnect, pb, c, os.getpid())

    def reset(self, seat: tuple[float, float] | None = None) -> None:
        """Back to the state it was built in, with a seat (front edge x, top height: a box behind
        the robot) where one is given."""
        pb, c = self.pb, self.client
        if self.seat is not None:
            pb.removeBody(self.seat, physicsClientId=c)
            self.seat = None
        pb.restoreState(self._start, physicsClientId=c)
        if seat is not None:
            front, top = seat
            box = pb.createCollisionShape(
                pb.GEOM_BOX, halfExtents=[SEAT_DEPTH / 2, SEAT_WIDTH / 2, top / 2], physicsClientId=c
            )
            self.seat = pb.createMultiBody(0, box, basePosition=[front - SEAT_DEPTH / 2, 0, top / 2], physicsClientId=c)

    def set_pose(self, q: np.ndarray, qd: np.ndarray | None = None) -> None:
        for k, j in enumerate(self.index):
            self.pb.resetJointState(
                self.body, j, float(q[k]), float(qd[k]) if qd is not None else 0.0, physicsClientId=self.client
            )


def _disconnect(pb, client: int, pid: int) -> None:
    # a forked child holds a copy of its parent's worlds: the parent disconnects its own
    if os.getpid() == pid:
        pb.disconnect(physicsClientId=client)


# this thread's worlds, (process, fixed, floor, physics) -> world: a forked child must not step its
# parent's client, nor two threads one world; a thread's worlds go (and disconnect) with it
_LOCAL = threading.local()


def world(fixed: bool, floor: bool = True, physics: Physics = REPLAY, seat: tuple[float, float] | None = None) -> World:
    """This thread's world of that kind, set back to its start (with ``seat``)."""
    worlds: dict[tuple[int, bool, bool, Physics], World] = _LOCAL.__dict__.setdefault("worlds", {})
    key = (os.getpid(), fixed, floor, physics)
    if key not in worlds:
        worlds[key] = World(fixed, floor, physics)
    w = worlds[key]
    w.reset(seat)
    return w


def targets(motion: Motion, hz: int) -> tuple[np.ndarray, np.ndarray]:
    """Joint targets and target velocities at ``hz`` (linear between frames)."""
    t = np.arange(round(motion.duration * hz)) / hz
    velocities = motion.velocities()
    q = np.stack([np.interp(t, motion.times, motion.positions[:, j]) for j in range(NUM_JOINTS)], axis=1)
    qd = np.stack([np.interp(t, motion.times, velocities[:, j]) for j in range(NUM_JOINTS)], axis=1)
    return q, qd


def pd_replay(
    motion: Motion,
    fixed: bool,
    seat: tuple[float, float] | None = None,
    joints: bool = True,
    physics: Physics = REPLAY,
) -> Iterator[tuple[World, np.ndarray, np.ndarray | None, np.ndarray | None]]:
    """Track the motion with the position motors; yields per control step (world, q_target, q,
    torque), the last two None unless ``joints`` (reading them is a call per step)."""
    sim = world(fixed, floor=not fixed, physics=physics, seat=seat)
    pb, c = sim.pb, sim.client
    q_ref, qd_ref = targets(motion, physics.control_hz)
    sim.set_pose(q_ref[0], qd_ref[0])
    if not fixed:  # start from the grounded pose: soles on the floor, the pelvis pitched as they need
        g = ground(Motion(q_ref[:2].astype(np.float32), physics.control_hz, motion.text))
        pitch = float(g.root_pitch[0])
        pb.resetBasePositionAndOrientation(
            sim.body,
            [0, 0, float(g.root_position[0, 2]) + 0.002],
            [0, np.sin(pitch / 2), 0, np.cos(pitch / 2)],
            physicsClientId=c,
        )
    forces, kp, kd = EFFORT_LIMIT.tolist(), [POSITION_GAIN] * NUM_JOINTS, [VELOCITY_GAIN] * NUM_JOINTS
    for q, qd in zip(q_ref.tolist(), qd_ref.tolist(), strict=True):
        pb.setJointMotorControlArray(
            sim.body,
            sim.index,
            pb.POSITION_CONTROL,
            targetPositions=q,
            targetVelocities=qd,
            forces=forces,
            positionGains=kp,
            velocityGains=kd,
            physicsClientId=c,
        )
        pb.stepSimulation(physicsClientId=c)
        if joints:
            states = pb.getJointStates(sim.body, sim.index, physicsClientId=c)
            yield sim, np.asarray(q), np.array([s[0] for s in states]), np.array([s[3] for s in states])
        else:
            yield sim, np.asarray(q), None, None
