"""BVH import: any human skeleton's capture retargeted as the DeepMimic importer retargets."""

from pathlib import Path

import numpy as np
import pybullet_data
import pytest
from bvh_fixtures import CMU_LAYOUT, MIXAMO_LAYOUT, RIGIFY_LAYOUT, write_from_deepmimic

from textmotion.bvh_import import bvh_pose, read_bvh
from textmotion.cli import main
from textmotion.dataset import check_dataset, load_dataset
from textmotion.mocap import caption_from_name, deepmimic_pose, import_bvh, retarget_deepmimic
from textmotion.motion import Motion
from textmotion.retarget import joint_angles
from textmotion.synth import sample_clip

MOTIONS = Path(pybullet_data.getDataPath()) / "data" / "motions"
LAYOUTS = {"cmu": CMU_LAYOUT, "mixamo": MIXAMO_LAYOUT, "rigify": RIGIFY_LAYOUT}


def _imported(folder: Path) -> list[Motion]:
    return [c[0] for c in load_dataset(folder)]


@pytest.mark.parametrize("clip", ["walk", "kick", "punch", "jump", "dance_a"])
@pytest.mark.parametrize("layout", LAYOUTS)
def test_a_capture_in_another_skeleton_reads_as_the_original(tmp_path, clip, layout):
    """CMU (Z-up, cm, T-pose, Z Y X), Mixamo (mixamorig:, Y-up, A-pose, Z X Y) and Blender metarig
    (thigh.L, m, X Y Z, no bone called head) files written from a DeepMimic capture give its joint
    angles, before any looping or resampling."""
    path = write_from_deepmimic(MOTIONS / f"humanoid3d_{clip}.txt", tmp_path / f"{clip}.bvh", LAYOUTS[layout])
    got = joint_angles(bvh_pose(read_bvh(path)))
    want = joint_angles(deepmimic_pose(MOTIONS / f"humanoid3d_{clip}.txt"))
    assert got.shape == want.shape
    assert np.abs(got - want).max() < 0.05


@pytest.mark.parametrize("layout", LAYOUTS)
def test_import_bvh_matches_import_deepmimic(tmp_path, layout):
    files = [
        write_from_deepmimic(MOTIONS / f"humanoid3d_{c}.txt", tmp_path / f"{c}_01.bvh", LAYOUTS[layout])
        for c in ("kick", "punch")
    ]
    assert main(["data", "import-bvh", *map(str, files), "--out", str(tmp_path / "bvh")]) == 0
    assert main(["data", "import-deepmimic", *(str(MOTIONS / f"humanoid3d_{c}.txt") for c in ("kick", "punch")),
                 "--out", str(tmp_path / "dm")]) == 0  # fmt: skip
    for got, want in zip(_imported(tmp_path / "bvh"), _imported(tmp_path / "dm"), strict=True):
        assert got.num_frames == want.num_frames
        assert np.abs(got.positions - want.positions).max() <= 0.05
    assert [c[1][0] for c in load_dataset(tmp_path / "bvh")] == ["kick", "punch"]  # captions from the file names
    assert check_dataset(tmp_path / "bvh").ok(strict=True)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_an_exported_motion_imports_back(tmp_path, seed):
    motion = sample_clip(np.random.default_rng(seed)).motion
    motion.save(tmp_path / "m.npz")
    assert main(["export", str(tmp_path / "m.npz"), "--format", "bvh", "--out", str(tmp_path / "m.bvh")]) == 0
    assert main(["data", "import-bvh", str(tmp_path / "m.bvh"), "--out", str(tmp_path / "ds"), "--text", "x"]) == 0
    back = _imported(tmp_path / "ds")[0]
    assert back.num_frames == motion.num_frames
    assert np.sqrt(((back.positions - motion.positions) ** 2).mean()) <= 0.01


def test_what_the_body_cannot_follow_is_reported(tmp_path):
    """The kick turns the pelvis over the support leg (154 degrees); the walk goes straight."""
    for clip, turns in (("kick", True), ("walk", False)):
        path = write_from_deepmimic(MOTIONS / f"humanoid3d_{clip}.txt", tmp_path / f"{clip}.bvh", CMU_LAYOUT)
        _, reports = import_bvh([path], tmp_path / clip, text=clip)
        assert (reports[0].lost["pelvis_turn"] > 0.5) is turns
        dm = retarget_deepmimic(MOTIONS / f"humanoid3d_{clip}.txt")[1]
        assert reports[0].lost == pytest.approx(dm.lost, abs=0.02)


def test_captions_from_text_a_csv_or_the_file_name(tmp_path):
    assert caption_from_name(Path("walk_fast_01.bvh")) == "walk fast"
    folder = tmp_path / "takes"
    folder.mkdir()
    for c in ("kick", "punch"):
        write_from_deepmimic(MOTIONS / f"humanoid3d_{c}.txt", folder / f"{c}_take2.bvh", MIXAMO_LAYOUT)
    (tmp_path / "captions.csv").write_text("file,text\nkick_take2.bvh,kick with your left leg\n")
    assert main(["data", "import-bvh", str(folder), "--captions", str(tmp_path / "captions.csv"),
                 "--out", str(tmp_path / "ds")]) == 0  # fmt: skip
    assert sorted(c[1][0] for c in load_dataset(tmp_path / "ds")) == ["kick with your left leg", "punch"]


def test_bad_bvh_input_is_one_line_and_exit_2(tmp_path, capsys):
    good = write_from_deepmimic(MOTIONS / "humanoid3d_kick.txt", tmp_path / "kick.bvh", CMU_LAYOUT)
    text = good.read_text()
    (tmp_path / "cut.bvh").write_text(text[:2000])  # cut inside the hierarchy
    (tmp_path / "short.bvh").write_text(text[: len(text) // 2])  # cut inside the frames
    (tmp_path / "odd.bvh").write_text(text.replace("LeftFoot", "LeftPaw"))
    cases = {
        "cut.bvh": "no MOTION section",
        "short.bvh": "expected 47 frames",
        "odd.bvh": "could not place the bones for l_thigh, l_shin, l_foot",
        "missing.bvh": "no such file",
    }
    for name, message in cases.items():
        assert main(["data", "import-bvh", str(tmp_path / name), "--out", str(tmp_path / "x"), "--text", "k"]) == 2
        err = capsys.readouterr().err
        assert message in err and err.count("\n") == 1
    (tmp_path / "map.json").write_text('{"l_foot": "LeftPaw"}')
    args = ["data", "import-bvh", str(tmp_path / "odd.bvh"), "--out", str(tmp_path / "y"), "--text", "k"]
    assert main([*args, "--bone-map", str(tmp_path / "map.json")]) == 0
    (tmp_path / "map.json").write_text('{"left_foot": "LeftPaw"}')
    assert main([*args, "--overwrite", "--bone-map", str(tmp_path / "map.json")]) == 2
    assert "unknown role 'left_foot'" in capsys.readouterr().err


REAL = Path(__file__).parent / "data" / "bvh"  # bvhtoolbox's example captures (MIT; README there)


def test_real_captures_of_other_skeletons(tmp_path):
    """A Mixamo walk that turns around (fingers, eyes, 'mixamorig:' names) and a MocapBank sit
    (LeftCollar, LeftShoulder, LeftElbow, LeftHip, LeftKnee, LeftAnkle) read as what they show."""
    _, reports = import_bvh(sorted(REAL.glob("*.bvh")), tmp_path / "real")
    assert check_dataset(tmp_path / "real").ok(strict=True)
    walk, sit = (c[0] for c in load_dataset(tmp_path / "real"))
    assert [c[1][0] for c in load_dataset(tmp_path / "real")] == [
        "mixamo walk turn around",
        "mocapbank sit down stand up",
    ]
    root = np.array(walk.metadata["root_position"])
    assert root[:, 0].max() - root[0, 0] > 0.5  # it goes forward, then comes back
    assert reports[0].lost["pelvis_turn"] > 0.5  # turning around: this body has no hip yaw
    for side in "lr":  # legs in anti-phase
        assert np.ptp(walk.joint(f"{side}_hip_pitch")) > 0.4 and walk.joint(f"{side}_knee_pitch").max() > 0.9
    assert np.corrcoef(walk.joint("l_hip_pitch"), walk.joint("r_hip_pitch"))[0, 1] < 0
    seated = slice(int(6 * sit.fps), int(10 * sit.fps))
    for side in "lr":
        assert (
            sit.joint(f"{side}_hip_pitch")[seated].mean() > 1.0 and sit.joint(f"{side}_knee_pitch")[seated].mean() > 1.5
        )
        assert sit.joint(f"{side}_knee_pitch")[:10].max() < 0.4  # standing at the start (knees at 0.33)
    root = np.array(sit.metadata["root_position"])
    assert root[:, 2].max() - root[:, 2].min() > 0.2  # the pelvis goes down and up again
