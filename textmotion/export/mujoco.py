"""MuJoCo export: the robot as MJCF, compiled from the shipped URDF by MuJoCo's own loader, and a
motion as a ``qpos`` trajectory that MuJoCo replays.

MuJoCo turns the URDF's base link into the world body; the export puts it back as a ``pelvis``
body with a free joint, adds a floor, a site at each point of ``robot.POINTS`` (head, hands,
sole centres) and one position actuator per joint (control range = the joint's limits, force
range = its effort limit, ``kp`` = effort / ``FULL_EFFORT_ERROR``). The trajectory is [T, 21]:
the grounded root (``grounding.ground``: position, then the pitch as a w-x-y-z quaternion),
then the 14 joint angles in MuJoCo's joint order (``qpos_names``).
"""

from __future__ import annotations

import tempfile
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from .. import atomic
from ..errors import TextMotionError
from ..extras import require
from ..grounding import ground
from ..motion import Motion
from ..robot import EFFORT_LIMIT, JOINT_INDEX, JOINT_NAMES, POINTS, STANDING_PELVIS_HEIGHT, load_robot, urdf_path


class ExportError(TextMotionError):
    pass


def _mujoco():
    """The ``mujoco`` module, or a one-line error saying how to get it (it is an optional extra)."""
    require("mujoco", "MuJoCo export", "mujoco")
    import mujoco

    return mujoco


FULL_EFFORT_ERROR = 0.2  # rad: a position error this large asks for the joint's full effort
MODEL_FILE, TRAJECTORY_FILE = "humanoid14.xml", "trajectory.npz"


def mjcf() -> str:
    """The robot as MJCF text (floating pelvis, floor, sites, position actuators)."""
    mujoco = _mujoco()

    model = mujoco.MjModel.from_xml_path(str(urdf_path()))
    with tempfile.TemporaryDirectory() as folder:  # MuJoCo writes the compiled model only to a file
        mujoco.mj_saveLastXML(str(Path(folder) / "urdf.xml"), model)
        root = ET.fromstring((Path(folder) / "urdf.xml").read_text())
    world = root.find("worldbody")
    if world is None:
        raise ExportError("MuJoCo compiled the URDF into an MJCF without a worldbody")
    pelvis_link = load_robot().links[0]
    pelvis = ET.Element("body", name="pelvis", pos=f"0 0 {STANDING_PELVIS_HEIGHT}")
    ET.SubElement(pelvis, "freejoint", name="root")
    ET.SubElement(
        pelvis,
        "inertial",
        pos=" ".join(map(str, pelvis_link.com)),
        mass=str(pelvis_link.mass),
        diaginertia=" ".join(map(str, pelvis_link.inertia)),
    )
    for child in list(world):
        world.remove(child)
        pelvis.append(child)
    ET.SubElement(world, "geom", name="floor", type="plane", size="10 10 0.1", rgba="0.8 0.8 0.8 1")
    world.append(pelvis)
    bodies = {b.get("name"): b for b in root.iter("body")}
    for point, (link, offset) in POINTS.items():
        ET.SubElement(bodies[link], "site", name=point, pos=" ".join(f"{v:g}" for v in offset), size="0.01")
    actuators = ET.SubElement(root, "actuator")
    joints = {j.name: j for j in load_robot().joints}
    for name in JOINT_NAMES:
        j = joints[name]
        effort = float(EFFORT_LIMIT[JOINT_INDEX[name]])
        ET.SubElement(
            actuators,
            "position",
            name=name,
            joint=name,
            kp=f"{effort / FULL_EFFORT_ERROR:g}",
            ctrlrange=f"{j.lower:g} {j.upper:g}",
            forcerange=f"{-effort:g} {effort:g}",
        )
    ET.indent(root)
    return ET.tostring(root, encoding="unicode")


def qpos_names(model) -> list[str]:
    """The joint names in MuJoCo's qpos order after the 7 free-joint coordinates."""
    mujoco = _mujoco()

    names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_JOINT, i) for i in range(model.njnt)]
    return sorted((n for n in names if n != "root"), key=lambda n: model.jnt_qposadr[model.joint(n).id])


def trajectory(motion: Motion, model) -> np.ndarray:
    """qpos [T, nq] replaying ``motion`` on ``model`` (from ``mjcf``)."""
    g = ground(motion)
    q = np.zeros((motion.num_frames, model.nq))
    q[:, :3] = g.root_position
    q[:, 3] = np.cos(g.root_pitch / 2)  # w-x-y-z: a rotation about y
    q[:, 5] = np.sin(g.root_pitch / 2)
    for name in JOINT_NAMES:
        q[:, model.jnt_qposadr[model.joint(name).id]] = motion.positions[:, JOINT_INDEX[name]]
    return q


def export_mujoco(motion: Motion, out: str | Path) -> tuple[Path, Path]:
    """Write ``out/humanoid14.xml`` and ``out/trajectory.npz`` (qpos, time, fps, qpos_names)."""
    mujoco = _mujoco()

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    text = mjcf()
    model = mujoco.MjModel.from_xml_string(text)
    qpos = trajectory(motion, model)
    atomic.write_text(out / MODEL_FILE, text)

    def save(tmp: Path) -> None:
        with open(tmp, "wb") as f:
            np.savez(
                f,
                qpos=qpos,
                time=motion.times,
                fps=np.float64(motion.fps),
                text=np.array(motion.text),
                qpos_names=np.array(
                    ["root_x", "root_y", "root_z", "root_qw", "root_qx", "root_qy", "root_qz", *qpos_names(model)]
                ),
            )

    atomic.write_with(out / TRAJECTORY_FILE, save)
    return out / MODEL_FILE, out / TRAJECTORY_FILE
