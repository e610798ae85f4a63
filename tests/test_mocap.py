"""Retargeting real motion capture (the DeepMimic clips shipped inside pybullet_data)."""

import json
from pathlib import Path

import numpy as np
import pybullet_data

from textmotion import semantics
from textmotion.cli import main
from textmotion.dataset import check_dataset, load_dataset
from textmotion.failure import texts
from textmotion.mocap import retarget_deepmimic
from textmotion.robot import JOINT_NAMES

MOTIONS = Path(pybullet_data.getDataPath()) / "data" / "motions"


def clip(name):
    return retarget_deepmimic(MOTIONS / f"humanoid3d_{name}.txt")[0]


def test_the_walk_is_a_walk():
    m = clip("walk")
    assert semantics.check(m, "walk") == []
    assert m.joint("l_knee_pitch").min() >= 0 and m.joint("l_knee_pitch").max() > 1.0  # knees bend positive
    assert m.duration >= 4.0  # one looping cycle, repeated


def test_the_kick_is_a_left_kick():
    """The left hip whips up to the limit at > 2.5 rad/s; the right, the support leg, stays
    flexed in a fighting crouch (range 0.97 rad, so the table's 'other hip < 0.4' does not hold)."""
    m = clip("kick")
    left, right = m.joint("l_hip_pitch"), m.joint("r_hip_pitch")
    fail = texts(semantics.check(m, "kick", "left"))
    assert fail == ["right hip moves < 0.4"]
    assert left.max() >= 0.9 and (np.diff(left) * m.fps).max() >= 2.5
    assert left.max() > right.max() + 0.3  # the left leg is the one kicking high
    assert (
        "left hip reaches >= 0.9" not in fail
        and semantics.check(m, "kick", "right")[0].text == "right hip reaches >= 0.9"
    )


def test_the_punch_is_a_right_punch():
    """The right elbow snaps from >= 1.0 to <= 0.4 within 0.4 s and ends with the arm raised in
    front (<= -1.0); the left elbow stays bent. The arm rises from the hip during the extension,
    so the table's 'shoulder <= -1.0 while extending' holds only at the end."""
    m = clip("punch")
    el, sp = m.joint("r_elbow_pitch"), m.joint("r_shoulder_pitch")
    window = int(0.4 * m.fps)
    ends = [j for j in np.flatnonzero(el <= 0.4) if (el[max(0, j - window) : j] >= 1.0).any()]
    assert ends and sp[ends[0] : ends[0] + window].min() <= -1.0
    assert m.joint("l_elbow_pitch").min() > 0.9


def test_signs_of_the_retargeting():
    walk = clip("walk")
    # hips swing forward positive (walk: range -0.15..0.59), arms swing opposite to the legs
    assert walk.joint("l_hip_pitch").max() > 0.5 and walk.joint("l_hip_pitch").min() > -0.3
    assert np.corrcoef(walk.joint("l_hip_pitch"), walk.joint("l_shoulder_pitch"))[0, 1] > 0.3


def test_cli_import_writes_a_valid_dataset_and_reports_clipping(tmp_path, capsys):
    files = [str(MOTIONS / f"humanoid3d_{n}.txt") for n in ("walk", "kick")]
    assert main(["data", "import-deepmimic", *files, "--out", str(tmp_path / "mocap")]) == 0
    out = capsys.readouterr().out
    assert "clipped" in out
    assert check_dataset(tmp_path / "mocap").ok(strict=True)
    clips = load_dataset(tmp_path / "mocap")
    assert [c[1][0] for c in clips] == ["walk like a person", "kick like a person"]
    (tmp_path / "bad.txt").write_text(json.dumps({"Frames": [[0.1, 1, 2]]}))
    assert main(["data", "import-deepmimic", str(tmp_path / "bad.txt"), "--out", str(tmp_path / "x")]) == 2
    assert "44 values" in capsys.readouterr().err


def test_csv_import_with_a_joint_map(tmp_path):
    m = clip("walk")
    names = {n: f"J_{n.upper()}" for n in JOINT_NAMES}
    rows = ["time," + ",".join(names.values())]
    rows += [",".join([f"{i / m.fps:.6f}"] + [repr(float(v)) for v in r]) for i, r in enumerate(m.positions)]
    (tmp_path / "w.csv").write_text("\n".join(rows))
    (tmp_path / "map.json").write_text(json.dumps({v: k for k, v in names.items()}))
    assert (
        main(
            [
                "data",
                "import-csv",
                str(tmp_path / "w.csv"),
                "--joint-map",
                str(tmp_path / "map.json"),
                "--text",
                "walk like me",
                "--out",
                str(tmp_path / "d"),
            ]
        )
        == 0
    )
    ((motion, texts, _),) = load_dataset(tmp_path / "d")
    assert texts == ["walk like me"] and semantics.check(motion, "walk") == []
