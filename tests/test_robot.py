import os
import shutil
import subprocess
import tempfile

import numpy as np
import pybullet as pb
import pytest

from textmotion import robot


def test_urdf_joints_match_the_python_spec():
    model = robot.load_robot()
    assert tuple(j.name for j in model.joints) == robot.JOINT_NAMES
    for i, j in enumerate(model.joints):
        assert j.lower == pytest.approx(float(robot.LOWER[i]), abs=1e-6)
        assert j.upper == pytest.approx(float(robot.UPPER[i]), abs=1e-6)
        assert j.velocity == pytest.approx(float(robot.VELOCITY_LIMIT[i]))
        assert j.effort == pytest.approx(float(robot.EFFORT_LIMIT[i]))
    assert 30 <= model.total_mass <= 60


def test_inertias_are_those_of_the_shapes():
    for link in robot.load_robot().links:
        kind, dims, _ = link.geometry
        m = link.mass
        if kind == "box":
            x, y, z = dims
            expect = [m * (y * y + z * z) / 12, m * (x * x + z * z) / 12, m * (x * x + y * y) / 12]
        elif kind == "cylinder":
            r, h = dims
            expect = [m * (3 * r * r + h * h) / 12] * 2 + [m * r * r / 2]
        else:
            expect = [2 * m * dims[0] ** 2 / 5] * 3
        np.testing.assert_allclose(link.inertia, expect, rtol=1e-4)


def test_height_and_standing_on_the_ground():
    fk = robot.forward_kinematics(np.zeros(14))
    assert fk["l_foot"][0, 2] == pytest.approx(0.0, abs=1e-9)
    top = fk["head"][0, 2] + 0.10
    assert 1.2 <= top <= 1.6


@pytest.mark.skipif(shutil.which("check_urdf") is None, reason="check_urdf (liburdfdom-tools) not installed")
def test_check_urdf_accepts_it():
    out = subprocess.run(["check_urdf", str(robot.urdf_path())], capture_output=True, text=True)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "Successfully Parsed XML" in out.stdout


def _load_in_pybullet_capturing_output():
    """PyBullet prints its warnings from C to fd 1/2; capture both while loading."""
    with tempfile.TemporaryFile(mode="w+") as capture:
        saved = os.dup(1), os.dup(2)
        os.dup2(capture.fileno(), 1)
        os.dup2(capture.fileno(), 2)
        try:
            client = pb.connect(pb.DIRECT)
            body = pb.loadURDF(str(robot.urdf_path()), physicsClientId=client, useFixedBase=True)
        finally:
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            os.close(saved[0])
            os.close(saved[1])
        capture.seek(0)
        return client, body, capture.read()


def test_pybullet_loads_without_warnings_and_fk_agrees():
    client, body, output = _load_in_pybullet_capturing_output()
    try:
        assert "warning" not in output.lower(), output
        assert pb.getNumJoints(body, physicsClientId=client) == 14
        # PyBullet numbers joints in its own tree order: map ours to its by name
        names = [pb.getJointInfo(body, i, physicsClientId=client)[1].decode() for i in range(14)]
        assert sorted(names) == sorted(robot.JOINT_NAMES)
        index = [names.index(n) for n in robot.JOINT_NAMES]
        for i, b in enumerate(index):
            info = pb.getJointInfo(body, b, physicsClientId=client)
            assert info[8] == pytest.approx(robot.LOWER[i], abs=1e-6) and info[9] == pytest.approx(
                robot.UPPER[i], abs=1e-6
            )
            assert info[10] == pytest.approx(robot.EFFORT_LIMIT[i]) and info[11] == pytest.approx(
                robot.VELOCITY_LIMIT[i]
            )
        rng = np.random.default_rng(0)
        poses = rng.uniform(robot.LOWER, robot.UPPER, size=(20, 14))
        root = np.array([0.3, -0.2, 0.9])
        pb.resetBasePositionAndOrientation(body, root, [0, 0, 0, 1], physicsClientId=client)
        rot, pos = robot.link_transforms(poses, root_position=root)
        fk = robot.forward_kinematics(poses, root_position=root)
        model = robot.load_robot()
        masses = np.array([link.mass for link in model.links])
        for t, q in enumerate(poses):
            for i, b in enumerate(index):
                pb.resetJointState(body, b, q[i], physicsClientId=client)
            com = masses[0] * (root + model.links[0].com)
            for i, b in enumerate(index):
                state = pb.getLinkState(body, b, computeForwardKinematics=True, physicsClientId=client)
                np.testing.assert_allclose(pos[t, i + 1], state[4], atol=1e-3)  # link frame
                np.testing.assert_allclose(
                    rot[t, i + 1], np.array(pb.getMatrixFromQuaternion(state[5])).reshape(3, 3), atol=1e-3
                )
                com = com + masses[i + 1] * np.array(state[0])  # inertial frame = centre of mass
            np.testing.assert_allclose(fk["com"][t], com / masses.sum(), atol=1e-3)
    finally:
        pb.disconnect(client)


def test_sign_conventions():
    """Each joint's positive direction, as the contract states it."""

    def fk(**angles):
        q = np.zeros(14)
        for k, v in angles.items():
            q[robot.JOINT_INDEX[k]] = v
        return robot.forward_kinematics(q)

    rest = fk()
    assert fk(l_hip_pitch=0.5)["l_foot"][0, 0] > rest["l_foot"][0, 0] + 0.1  # thigh swings forward
    assert fk(l_knee_pitch=1.0)["l_foot"][0, 0] < rest["l_foot"][0, 0] - 0.1  # knee bends backward
    assert fk(r_shoulder_pitch=-np.pi / 2)["r_hand"][0, 0] > 0.4  # arm horizontal in front
    up = fk(r_shoulder_pitch=-2.0)["r_hand"][0]
    assert up[2] > rest["head"][0, 2]  # above the head
    assert fk(l_elbow_pitch=1.5)["l_hand"][0, 0] > 0.1  # forearm forward
    assert fk(waist_yaw=0.5)["r_hand"][0, 0] > 0.05  # torso turns left: right shoulder comes forward
    assert fk(neck_pitch=0.5)["head"][0, 0] > 0.05  # head tilts forward, chin down
    # shoulder yaw turns a bent forearm outward on both sides
    assert fk(l_elbow_pitch=1.5, l_shoulder_yaw=0.5)["l_hand"][0, 1] > fk(l_elbow_pitch=1.5)["l_hand"][0, 1]
    assert fk(r_elbow_pitch=1.5, r_shoulder_yaw=0.5)["r_hand"][0, 1] < fk(r_elbow_pitch=1.5)["r_hand"][0, 1]
