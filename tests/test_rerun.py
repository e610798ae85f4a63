import numpy as np
import pytest
from rerun.chunk import RrdReader

from textmotion.cli import main
from textmotion.robot import JOINT_NAMES
from textmotion.sim.validate import validate
from textmotion.synth import sample_clip
from textmotion.viz.rerun import LIMB_OF, log_motions


def _chunks(path):
    out = {}
    for c in RrdReader(str(path)).stream():
        out.setdefault(str(c.entity_path), []).append(c.to_record_batch())
    return out


def _column(batches, name):
    return np.concatenate(
        [np.asarray(b.column(name).to_pylist(), dtype=object) for b in batches if name in b.schema.names]
    )


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    path = tmp_path_factory.mktemp("rrd") / "wave.rrd"
    motions = [sample_clip(np.random.default_rng(i), kind="wave").motion for i in range(2)]
    log_motions(motions, path=path, validation=[validate(m, standing=False) for m in motions])
    return path, motions, _chunks(path)


def test_recording_has_robot_joint_series_prompt_and_checks(recording):
    _, _motions, chunks = recording
    assert "/prompt" in chunks and "/validation" in chunks
    for i in range(2):
        assert any(p.startswith(f"/sample_{i}/humanoid14/visual_geometries") for p in chunks), "URDF geometry"
        assert f"/sample_{i}/com" in chunks and f"/sample_{i}/support" in chunks
        for name in JOINT_NAMES:
            assert f"/sample_{i}/joints/{LIMB_OF[name]}/{name}" in chunks
            assert f"/sample_{i}/joints/{LIMB_OF[name]}/limits/{name}_lower" in chunks
    assert "/validation_table" in chunks


def test_joint_series_have_one_value_per_frame_over_the_motion(recording):
    _, motions, chunks = recording
    for i, m in enumerate(motions):
        batches = [b for b in chunks[f"/sample_{i}/joints/left_arm/l_shoulder_pitch"] if "time" in b.schema.names]
        values = np.concatenate([np.concatenate(b.column("Scalars:scalars").to_pylist()) for b in batches])
        times = np.concatenate([np.asarray(b.column("time").cast("int64").to_pylist()) for b in batches]) / 1e9
        assert len(values) == m.num_frames
        np.testing.assert_allclose(values, m.joint("l_shoulder_pitch"), atol=1e-6)
        assert times.min() == pytest.approx(0.0) and times.max() == pytest.approx(m.times[-1], abs=1e-6)


def test_robot_transforms_change_over_time(recording):
    _, motions, chunks = recording
    moving = JOINT_NAMES[int(np.ptp(motions[0].positions, axis=0).argmax())]
    batches = chunks[f"/sample_0/transforms/{moving}"]
    quats = [
        q for b in batches for q in b.column(next(n for n in b.schema.names if "quaternion" in n.lower())).to_pylist()
    ]
    assert len(quats) == motions[0].num_frames
    assert len({tuple(np.round(np.ravel(q), 4)) for q in quats}) > 10


def test_each_sample_stands_in_its_own_place_with_its_frames_on_every_pose(recording):
    # the frames written once beside temporal poses placed only the first body in the viewer
    from textmotion.viz.rerun import SPACING

    _, motions, chunks = recording
    for i, m in enumerate(motions):
        (batch,) = [b for b in chunks[f"/sample_{i}/root"] if "time" in b.schema.names]
        names = batch.schema.names
        child = next(n for n in names if "child_frame" in n)
        translation = next(n for n in names if "translation" in n.lower())
        assert {str(np.ravel(f)[0]) for f in batch.column(child).to_pylist()} == {f"sample_{i}/pelvis"}
        ys = np.array([np.ravel(t)[1] for t in batch.column(translation).to_pylist()])
        assert len(ys) == m.num_frames and np.allclose(ys, -SPACING * i)


def test_the_robot_goes_down_in_a_squat(tmp_path):
    squat = sample_clip(np.random.default_rng(0), kind="squat").motion
    log_motions([squat], path=tmp_path / "squat.rrd")
    batches = [b for b in _chunks(tmp_path / "squat.rrd")["/sample_0/root"] if "time" in b.schema.names]
    name = next(n for n in batches[0].schema.names if "translation" in n.lower())
    heights = np.array([np.ravel(t)[2] for b in batches for t in b.column(name).to_pylist()])
    assert len(heights) == squat.num_frames and heights.max() - heights.min() > 0.15


def test_a_bow_tips_the_pelvis_over_the_feet_as_the_grounding_does(tmp_path):
    from textmotion.grounding import ground

    bow = sample_clip(np.random.default_rng(0), kind="bow").motion
    log_motions([bow], path=tmp_path / "bow.rrd")
    batches = [b for b in _chunks(tmp_path / "bow.rrd")["/sample_0/root"] if "time" in b.schema.names]
    name = next(n for n in batches[0].schema.names if "quaternion" in n.lower())
    pitch = np.array(
        [2 * np.arctan2(np.ravel(q)[1], np.ravel(q)[3]) for b in batches for q in b.column(name).to_pylist()]
    )
    np.testing.assert_allclose(pitch, ground(bow).root_pitch, atol=1e-5)
    assert pitch.max() > 0.3


def test_a_seated_motion_is_shown_on_its_seat(tmp_path):
    sit = sample_clip(np.random.default_rng(0), kind="sit_down").motion
    report = validate(sit)
    log_motions([sit], path=tmp_path / "sit.rrd", validation=[report])
    (batch,) = [b for b in _chunks(tmp_path / "sit.rrd")["/sample_0/seat"] if "Boxes3D:half_sizes" in b.schema.names]
    seat = report.check("standing").details["seat"]
    assert np.ravel(batch.column("Boxes3D:half_sizes").to_pylist())[2] == pytest.approx(seat["top_m"] / 2)


def test_cli_records_and_never_spawns_without_a_display(tmp_path, monkeypatch, capsys):
    clip = sample_clip(np.random.default_rng(0), kind="nod").motion.save(tmp_path / "nod.npz")
    assert main(["validate", str(clip), "--rerun", str(tmp_path / "v.rrd")]) == 0
    assert (tmp_path / "v.rrd").stat().st_size > 0
    monkeypatch.delenv("DISPLAY", raising=False)
    assert main(["validate", str(clip), "--rerun-spawn"]) == 2
    assert "display" in capsys.readouterr().err
    assert main(["view", str(clip)]) == 2


@pytest.mark.slow
def test_a_screenshot_of_the_viewer_shows_the_recording(tmp_path):
    import shutil

    from textmotion.viz.screenshot import BROWSERS, screenshot

    if not any(shutil.which(b) for b in BROWSERS):
        pytest.skip("Chromium is not installed (Debian: apt-get install chromium)")
    from PIL import Image

    wave = sample_clip(np.random.default_rng(0), kind="wave", side="left").motion
    log_motions([wave], path=tmp_path / "wave.rrd", play=False)
    png = screenshot(tmp_path / "wave.rrd", tmp_path / "wave.png", size=(1200, 700))
    image = np.asarray(Image.open(png).convert("RGB"), dtype=np.float64)
    assert image.shape[1] == 1200 and image.shape[0] > 500  # headless Chromium's viewport: the window less its frame
    assert image.std() > 20  # the viewer drew panels and plots, not one blank colour


def test_a_recording_that_plays_as_it_opens_has_no_time_to_step_to(tmp_path):
    from textmotion.cli import main

    wave = sample_clip(np.random.default_rng(0), kind="wave").motion
    log_motions([wave], path=tmp_path / "wave.rrd")  # as --rerun saves it: playing
    assert main(["view", str(tmp_path / "wave.rrd"), "--screenshot", str(tmp_path / "w.png"), "--time", "1"]) == 2
    assert not (tmp_path / "w.png").exists()


def test_a_screenshot_of_a_recording_that_is_not_there_says_so(tmp_path, capsys):
    from textmotion.cli import main

    assert main(["view", str(tmp_path / "none.rrd"), "--screenshot", str(tmp_path / "n.png")]) == 2
    assert "none.rrd: no such file" in capsys.readouterr().err  # at once, no viewer started


def test_an_execution_shows_the_reference_as_a_translucent_ghost_over_the_executed_body(tmp_path):
    from textmotion.sim.track_ppo import PDTargets, execute
    from textmotion.viz.rerun import GHOST

    reference = sample_clip(np.random.default_rng(0), kind="wave").motion
    run = execute(reference, PDTargets())
    log_motions([run.reference, run.motion], path=tmp_path / "execution.rrd", fall_time_s=run.fall_time_s)
    chunks = _chunks(tmp_path / "execution.rrd")
    for i in range(2):  # one place for both
        (batch,) = [b for b in chunks[f"/sample_{i}/root"] if "time" in b.schema.names]
        translation = next(n for n in batch.schema.names if "translation" in n.lower())
        assert np.allclose([np.ravel(t)[1] for t in batch.column(translation).to_pylist()], 0.0)

    def ghosted(i: int) -> list[bool]:
        """Per visual of sample ``i``: whether a write gives it the ghost's colour and a fill mode."""
        ghost = int.from_bytes(bytes(GHOST), "big")  # Rerun's packed RGBA
        out = []
        for path in (p for p in chunks if p.startswith(f"/sample_{i}/humanoid14/visual_geometries")):
            writes = [b for b in chunks[path] if any(n.endswith(":fill_mode") for n in b.schema.names)]
            colors = [
                np.ravel(b.column(next(n for n in b.schema.names if n.endswith(":colors"))).to_pylist()) for b in writes
            ]
            out.append(any(list(c) == [ghost] for c in colors))
        return out

    assert ghosted(0) and all(ghosted(0))
    assert not any(ghosted(1))  # the executed body keeps the URDF's solid colours
