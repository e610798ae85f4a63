import json
import subprocess
import sys

import numpy as np
import pytest

from textmotion import script
from textmotion.cli import main
from textmotion.dataset import check_dataset, load_dataset
from textmotion.motion import Motion
from textmotion.synth import write_dataset


def run(*args):
    return subprocess.run([sys.executable, "-m", "textmotion", *args], capture_output=True, text=True)


def test_help_lists_the_commands():
    out = run("--help")
    assert out.returncode == 0
    for command in ("data", "script", "plot"):
        assert command in out.stdout


def test_data_check_passes_a_good_dataset_and_flags_every_problem(tmp_path, capsys):
    root = write_dataset(tmp_path / "d", 6, seed=0, workers=1, progress=False)
    assert check_dataset(root).ok(strict=True)
    assert len(load_dataset(root)) == len(load_dataset(root, split="train")) + len(
        [1 for _, _, t in load_dataset(root) if t["split"] == "heldout"]
    )
    lines = (root / "manifest.jsonl").read_text().splitlines()
    d = json.loads(lines[1])
    d["text"] = []
    lines[1] = json.dumps(d)  # line 2: missing text
    d = json.loads(lines[2])
    d["fps"] = -1
    lines[2] = json.dumps(d)  # line 3: bad fps
    lines[3] = "{not json"  # line 4: bad JSON
    np.savez(root / "clips/short.npz", positions=np.zeros((4, 14), np.float32), fps=50.0)
    lines.append(json.dumps({"file": "clips/short.npz", "text": "x", "fps": 50}))  # line 7: too short
    np.savez(root / "clips/thirteen.npz", positions=np.zeros((40, 13), np.float32), fps=50.0)
    lines.append(json.dumps({"file": "clips/thirteen.npz", "text": "x", "fps": 50}))  # line 8: 13 joints
    nan = np.zeros((40, 14), np.float32)
    nan[5, 2] = np.nan
    np.savez(root / "clips/nan.npz", positions=nan, fps=50.0)
    lines.append(json.dumps({"file": "clips/nan.npz", "text": "x", "fps": 50}))  # line 9: NaN
    far = np.zeros((40, 14), np.float32)
    far[:, 2] = 3.0
    np.savez(root / "clips/far.npz", positions=far, fps=50.0)
    lines.append(json.dumps({"file": "clips/far.npz", "text": "x", "fps": 50}))  # line 10: limits
    lines.append(json.dumps({"file": "clips/missing.npz", "text": "x", "fps": 50}))  # line 11: unreadable
    (root / "manifest.jsonl").write_text("\n".join(lines) + "\n")
    before = {p: p.stat().st_mtime_ns for p in root.rglob("*")}
    report = check_dataset(root)
    text = "\n".join(report.errors)
    for lineno, what in [
        (2, "missing text"),
        (3, "fps"),
        (4, "bad JSON"),
        (7, "too short"),
        (8, "14"),
        (9, "non-finite"),
        (11, "cannot read"),
    ]:
        assert f"manifest.jsonl:{lineno}:" in text and what in text, (lineno, text)
    assert len(report.out_of_limits) == 1 and "manifest.jsonl:10:" in report.out_of_limits[0]
    assert main(["data", "check", str(root)]) == 1
    assert {p: p.stat().st_mtime_ns for p in root.rglob("*")} == before  # never modifies the data


def test_data_check_only_flags_limits_under_strict(tmp_path):
    root = tmp_path / "d"
    (root / "clips").mkdir(parents=True)
    far = np.zeros((40, 14), np.float32)
    far[:, 2] = 3.0
    Motion(far, 50, "x").save(root / "clips/far.npz")
    (root / "manifest.jsonl").write_text(json.dumps({"file": "clips/far.npz", "text": "x", "fps": 50}) + "\n")
    assert main(["data", "check", str(root)]) == 0
    assert main(["data", "check", str(root), "--strict"]) == 1


def test_script_renders_minimum_jerk_and_projects(tmp_path):
    actions = [
        {"action": "MoveJoint", "params": {"joint_name": "r_shoulder_pitch", "target_angle": -1.5, "duration": 1.0}},
        {
            "action": "MoveMultipleJoints",
            "params": {"joint_angles": {"r_elbow_pitch": 1.0, "neck_pitch": 5.0}, "duration": 1.0},
        },
    ]
    motion, report = script.render(actions, fps=50)
    sp = motion.joint("r_shoulder_pitch")
    assert sp[50] == pytest.approx(-1.5, abs=1e-5)
    assert sp[25] == pytest.approx(-0.75, abs=1e-3)  # minimum jerk passes the midpoint at mid-time...
    assert abs(sp[5]) < 0.02  # ...but starts slowly, unlike a linear ramp (-0.15)
    assert motion.joint("neck_pitch").max() == pytest.approx(0.8)  # projected onto the limit
    assert report.position_clipped > 0
    path = tmp_path / "a.json"
    path.write_text(json.dumps(actions))
    assert main(["script", str(path), "--out", str(tmp_path / "m.npz")]) == 0
    assert Motion.load(tmp_path / "m.npz").num_frames == motion.num_frames


@pytest.mark.parametrize(
    "actions, message",
    [
        ([{"action": "Jump", "params": {}}], "action 0: unknown action 'Jump'"),
        (
            [{"action": "MoveJoint", "params": {"joint_name": "tail", "target_angle": 1, "duration": 1}}],
            "unknown joint 'tail'",
        ),
        (
            [{"action": "MoveJoint", "params": {"joint_name": "neck_pitch", "target_angle": 1, "duration": -1}}],
            "duration must be positive",
        ),
        ([{"action": "MoveJoint", "params": {"joint_name": "neck_pitch", "target_angle": 1}}], "missing 'duration'"),
        ([], "non-empty"),
    ],
)
def test_bad_scripts_name_the_problem_and_write_nothing(tmp_path, capsys, actions, message):
    path = tmp_path / "a.json"
    path.write_text(json.dumps(actions))
    assert main(["script", str(path), "--out", str(tmp_path / "m.npz")]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "m.npz").exists()


def test_bad_json_script_names_the_line(tmp_path, capsys):
    path = tmp_path / "a.json"
    path.write_text('[\n{"action": }]')
    assert main(["script", str(path), "--out", str(tmp_path / "m.npz")]) == 2
    assert "a.json:2:" in capsys.readouterr().err


def test_plot_writes_a_png(tmp_path):
    write_dataset(tmp_path / "d", 1, workers=1, progress=False)
    clip = next((tmp_path / "d/clips").glob("*.npz"))
    assert main(["plot", str(clip), "--out", str(tmp_path / "p.png")]) == 0
    assert (tmp_path / "p.png").read_bytes()[:4] == b"\x89PNG"


def test_stale_temporaries_are_the_ones_atomic_writes_leave(tmp_path):
    from textmotion import atomic

    stale = tmp_path / ".model.safetensors.a1b2c3d4.safetensors"  # as mkstemp names it
    for path in (stale, tmp_path / ".gitignore", tmp_path / "model.safetensors", tmp_path / ".notes.txt"):
        path.write_text("x")
    assert atomic.stale_temporaries(tmp_path) == [stale]
    atomic.write_text(tmp_path / "config.json", "{}")
    assert atomic.stale_temporaries(tmp_path) == [stale]  # a finished write leaves none
