import numpy as np
import pytest

from textmotion.export.bvh import UNIT, write_bvh
from textmotion.grounding import foot_skating, ground
from textmotion.robot import forward_kinematics
from textmotion.synth import sample_clip


def _rot(axis: str, deg: np.ndarray) -> np.ndarray:
    a = np.radians(deg)
    c, s = np.cos(a), np.sin(a)
    r = np.zeros((*a.shape, 3, 3))
    i, j = {"X": (1, 2), "Y": (2, 0), "Z": (0, 1)}[axis]
    k = 3 - i - j
    r[..., k, k] = 1
    r[..., i, i], r[..., i, j], r[..., j, i], r[..., j, j] = c, -s, s, c
    return r


def _bvh_end_sites(path) -> dict[str, np.ndarray]:
    """World positions [T, 3] of every End Site, by an independent reader (the bvh package) and
    the BVH convention: world = parent @ translate(offset) @ rotations in channel order."""
    from bvh import Bvh

    with open(path) as f:
        doc = Bvh(f.read())
    frames = np.array(doc.frames, dtype=np.float64)
    t = len(frames)
    out = {}

    def visit(node, rot, pos, col):
        offset = np.array([float(v) for v in node["OFFSET"]])
        pos = pos + np.einsum("tij,j->ti", rot, offset)
        if node.value[0] == "End":  # an End Site: the point at the end of its parent
            out[node.parent.name] = pos / UNIT
            return col
        for ch in doc.joint_channels(node.name):
            if ch.endswith("position"):
                pos = pos + np.eye(3)["XYZ".index(ch[0])] * frames[:, col, None]
            else:
                rot = rot @ _rot(ch[0], frames[:, col])
            col += 1
        for child in list(node.filter("JOINT")) + list(node.filter("End")):
            col = visit(child, rot, pos, col)
        return col

    visit(doc.get_joint("pelvis"), np.broadcast_to(np.eye(3), (t, 3, 3)), np.zeros((t, 3)), 0)
    assert len(doc.frames) == t and doc.frame_time > 0
    return {k: np.stack([v[:, 2], v[:, 0], v[:, 1]], axis=1) for k, v in out.items()}  # back to robot axes


@pytest.mark.parametrize("kind", ["walk", "squat", "wave"])
def test_bvh_round_trip_matches_the_forward_kinematics(tmp_path, kind):
    motion = sample_clip(np.random.default_rng(0), kind=kind).motion
    path = write_bvh(motion, tmp_path / "m.bvh")
    g = ground(motion)
    fk = forward_kinematics(motion.positions, g.root_position, g.root_rotation)
    sites = _bvh_end_sites(path)
    for link, point in (
        ("l_forearm", "l_hand"),
        ("r_forearm", "r_hand"),
        ("l_foot", "l_foot"),
        ("r_foot", "r_foot"),
        ("head", "head"),
    ):
        assert np.abs(sites[link] - fk[point]).max() < 1e-3, point
    if kind == "walk":
        assert g.root_position[-1, 0] > 0.5  # the grounded root moves forward
    if kind == "squat":
        assert g.root_position[:, 2].min() < 0.65  # and goes down in a squat


def test_grounded_feet_stand_on_the_floor_and_do_not_slide_when_still():
    motion = sample_clip(np.random.default_rng(1), kind="squat").motion
    g = ground(motion)
    fk = forward_kinematics(motion.positions, g.root_position, g.root_rotation)
    assert abs(min(fk["l_foot"][:, 2].min(), fk["r_foot"][:, 2].min())) < 0.07
    assert foot_skating(motion, g) == 0.0


def test_mujoco_export_loads_replays_and_keeps_the_limits(tmp_path):
    mujoco = pytest.importorskip("mujoco")
    from textmotion.export.mujoco import export_mujoco
    from textmotion.robot import JOINT_NAMES, LOWER, UPPER

    motion = sample_clip(np.random.default_rng(0), kind="walk").motion
    xml, traj = export_mujoco(motion, tmp_path / "mj")
    model = mujoco.MjModel.from_xml_path(str(xml))
    assert model.nq == 21 and model.nu == 14
    for i, name in enumerate(JOINT_NAMES):
        np.testing.assert_allclose(model.jnt_range[model.joint(name).id], [LOWER[i], UPPER[i]], atol=1e-6)
    data = mujoco.MjData(model)
    qpos = np.load(traj)["qpos"]
    g = ground(motion)
    fk = forward_kinematics(motion.positions, g.root_position, g.root_rotation)
    for t in range(0, motion.num_frames, 7):
        data.qpos[:] = qpos[t]
        mujoco.mj_forward(model, data)
        for point in ("head", "l_hand", "r_hand", "l_foot", "r_foot"):
            assert np.abs(data.site(point).xpos - fk[point][t]).max() < 1e-3, (t, point)


BLENDER_SCRIPT = """
import builtins, json, sys
_open = builtins.open  # Debian's Blender 3.4 BVH importer opens files with mode "rU", gone in Python 3.11
builtins.open = lambda f, mode="r", *a, **k: _open(f, mode.replace("U", ""), *a, **k)
import bpy
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_anim.bvh(filepath=sys.argv[-2], global_scale=0.01, frame_start=1, use_fps_scale=False)
arm = [o for o in bpy.context.scene.objects if o.type == "ARMATURE"][0]
out = {}
for f in (1, 40, 90):
    bpy.context.scene.frame_set(f)
    out[f] = {b.name: list(arm.matrix_world @ b.head) for b in arm.pose.bones}
open(sys.argv[-1], "w").write(json.dumps(out))
"""


@pytest.mark.slow
def test_blender_imports_the_bvh_with_its_bones_where_our_links_are(tmp_path):
    import json
    import shutil
    import subprocess

    if shutil.which("blender") is None:
        pytest.skip("Blender is not installed (Debian: apt-get install blender)")
    from textmotion.robot import link_transforms, load_robot

    motion = sample_clip(np.random.default_rng(0), kind="walk").motion
    write_bvh(motion, tmp_path / "walk.bvh")
    (tmp_path / "import.py").write_text(BLENDER_SCRIPT)
    subprocess.run(
        [
            "blender",
            "-b",
            "--python",
            str(tmp_path / "import.py"),
            "--",
            str(tmp_path / "walk.bvh"),
            str(tmp_path / "heads.json"),
        ],
        check=True,
        capture_output=True,
        timeout=300,
    )
    heads = json.loads((tmp_path / "heads.json").read_text())
    g = ground(motion)
    _, pos = link_transforms(motion.positions, g.root_position, g.root_rotation)
    names = [link.name for link in load_robot().links]
    for frame, bones in heads.items():
        for name, head in bones.items():
            p = pos[int(frame) - 1, names.index(name)]
            # Blender is Z-up and its BVH importer faces the figure along -Y: (x, y, z) = robot (y, -x, z)
            assert np.abs(np.array(head) - [p[1], -p[0], p[2]]).max() < 1e-3, (frame, name)


def test_mujoco_export_without_mujoco_says_how_to_get_it(tmp_path, monkeypatch):
    import sys

    from textmotion.export.mujoco import export_mujoco
    from textmotion.extras import MissingExtraError

    monkeypatch.setitem(sys.modules, "mujoco", None)  # as on an install without the extra
    with pytest.raises(MissingExtraError, match=r"textmotion\[mujoco\]"):
        export_mujoco(sample_clip(np.random.default_rng(0), kind="wave").motion, tmp_path / "mj")
    assert not (tmp_path / "mj").exists()
