import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from textmotion.motion import VELOCITY_SLACK, Motion, MotionError, limit_steps, project
from textmotion.robot import JOINT_NAMES, LOWER, UPPER, VELOCITY_LIMIT


def _random_motion(seed=0, frames=120, fps=50.0):
    rng = np.random.default_rng(seed)
    return Motion(
        rng.uniform(LOWER, UPPER, size=(frames, 14)), fps, "wave goodbye", {"tags": {"kind": "wave", "count": 2}}
    )


@pytest.mark.parametrize("suffix", [".npz", ".csv", ".json"])
def test_lossless_round_trip(tmp_path, suffix):
    m = _random_motion()
    back = Motion.load(m.save(tmp_path / f"m{suffix}"))
    assert back.positions.dtype == np.float32
    np.testing.assert_array_equal(back.positions, m.positions)
    assert back.fps == m.fps and back.text == m.text and back.metadata == m.metadata


def test_npz_keys(tmp_path):
    path = _random_motion().save(tmp_path / "m.npz")
    with np.load(path) as z:
        assert {"positions", "fps", "joint_names", "text"} <= set(z.files)
        assert tuple(z["joint_names"]) == JOINT_NAMES


def test_csv_header_and_plain_csv_with_other_order(tmp_path):
    m = _random_motion(frames=20)
    text = m.save(tmp_path / "m.csv").read_text()
    header = next(line for line in text.splitlines() if not line.startswith("#"))
    assert header.split(",") == ["time", *JOINT_NAMES]
    # a plain CSV from elsewhere: joints in another order, no comments, fps from the time column
    order = list(reversed(JOINT_NAMES))
    rows = ["time," + ",".join(order)]
    for i, row in enumerate(m.positions):
        rows.append(",".join([str(i / 25)] + [repr(float(row[JOINT_NAMES.index(n)])) for n in order]))
    (tmp_path / "plain.csv").write_text("\n".join(rows))
    back = Motion.load(tmp_path / "plain.csv")
    assert back.fps == pytest.approx(25.0)
    np.testing.assert_array_equal(back.positions, m.positions)


def test_joint_map_renames(tmp_path):
    m = _random_motion(frames=10)
    other = {n: f"J{i}" for i, n in enumerate(JOINT_NAMES)}
    rows = ["time," + ",".join(other[n] for n in JOINT_NAMES)]
    rows += [",".join([str(i / 50)] + [repr(float(v)) for v in r]) for i, r in enumerate(m.positions)]
    (tmp_path / "j.csv").write_text("\n".join(rows))
    with pytest.raises(MotionError, match="missing joints"):
        Motion.load(tmp_path / "j.csv")
    back = Motion.load(tmp_path / "j.csv", joint_map={v: k for k, v in other.items()})
    np.testing.assert_array_equal(back.positions, m.positions)


def test_bad_motions_are_refused(tmp_path):
    with pytest.raises(MotionError, match=r"\[T, 14\]"):
        Motion(np.zeros((10, 13)), 50)
    bad = np.zeros((10, 14))
    bad[3, 5] = np.nan
    with pytest.raises(MotionError, match="frame 3"):
        Motion(bad, 50)
    with pytest.raises(MotionError, match="fps"):
        Motion(np.zeros((10, 14)), 0)
    with pytest.raises(MotionError, match="unknown motion format"):
        _random_motion().save(tmp_path / "m.txt")
    (tmp_path / "broken.npz").write_bytes(b"not a zip")
    with pytest.raises(MotionError, match="cannot read"):
        Motion.load(tmp_path / "broken.npz")
    with pytest.raises(MotionError, match="is a folder"):
        Motion.load(tmp_path)


def test_resample_keeps_the_curve():
    t = np.arange(200) / 50
    q = np.zeros((200, 14))
    q[:, 0] = 0.5 * np.sin(2 * np.pi * 0.5 * t)
    m = Motion(q, 50)
    r = m.resample(20)
    assert r.num_frames == 80 and r.fps == 20
    np.testing.assert_allclose(r.positions[:, 0], 0.5 * np.sin(2 * np.pi * 0.5 * r.times), atol=2e-3)
    back = r.resample(50)
    assert abs(back.duration - m.duration) < 1e-9


def test_resampling_an_executed_motion_resamples_its_pelvis_with_it():
    t = np.arange(100) / 50
    pelvis = np.stack([0.3 * t, np.zeros(100), 0.1 * t], axis=1)  # x, height change, pitch per frame
    executed = Motion(np.zeros((100, 14)), 50, "walk", {"pelvis": pelvis.tolist()})
    r = executed.resample(10)
    assert len(r.metadata["pelvis"]) == r.num_frames == 20
    np.testing.assert_allclose(np.array(r.metadata["pelvis"])[:, 0], 0.3 * r.times, atol=1e-9)


def test_the_natural_spline_is_scipys():
    from scipy.interpolate import CubicSpline

    from textmotion.motion import natural_spline

    q = np.cumsum(np.random.default_rng(0).normal(0.0, 0.02, (40, 14)), axis=0)
    for frames in (2, 3, 40):
        reference = CubicSpline(np.arange(frames) / 25, q[:frames], axis=0, bc_type="natural")
        np.testing.assert_allclose(natural_spline(q[:frames], 1 / 25), reference.c, atol=1e-9)


def test_resampling_keeps_frames_within_the_velocity_limits_within_them():
    from textmotion.motion import RESAMPLE_SPEED
    from textmotion.robot import VELOCITY_LIMIT

    # ramps at the limits' working share that start, stop and reverse at once, as a seam blend
    # or the sampler's projection leaves them: a spline through them would overshoot by a third
    rng = np.random.default_rng(0)
    speed = rng.choice([-1.0, 0.0, 1.0], size=(60, 14)) * RESAMPLE_SPEED * VELOCITY_LIMIT
    m = Motion(np.cumsum(speed / 25, axis=0), 25)
    for fps in (30, 50, 60, 100):
        steps = np.abs(np.diff(m.resample(fps).positions, axis=0)) * fps
        assert (steps <= VELOCITY_LIMIT * (1 + 1e-5)).all(), fps


def test_projection_clamps_and_limits_velocity_without_jumps():
    q = np.zeros((50, 14))
    q[25:, 1] = 1.0
    q[:, 2] = -0.5  # a step in the hip, knee below its limit
    out, report = project(Motion(q, 50))
    v = np.abs(np.diff(out.positions, axis=0)) * 50
    assert (v <= VELOCITY_LIMIT * (1 + 1e-3)).all()
    assert (out.positions >= LOWER).all() and (out.positions <= UPPER).all()
    assert report.velocity_clipped > 0 and report.position_clipped == 50
    assert out.positions[-1, 1] == pytest.approx(1.0)  # reaches the target, later


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.sampled_from([(40, 14), (3, 60, 14), (2, 2, 30, 14)]), st.floats(0.01, 0.5))
def test_limit_steps_is_the_frame_by_frame_projection(seed, shape, scale):
    """The batched projection that skips frames already on their clip gives what moving each
    frame from the projected one before gives, jumps, bound hits and all."""
    rng = np.random.default_rng(seed)
    q = np.cumsum(rng.normal(0.0, scale, size=shape), axis=-2)
    q[..., shape[-2] // 2 :, :] += rng.normal(0.0, 1.0, size=shape[-1])  # a jump half way
    step, lo, hi = VELOCITY_LIMIT.astype(np.float64) / 25.0, LOWER.astype(np.float64), UPPER.astype(np.float64)
    expected = np.empty_like(q)
    expected[..., 0, :] = np.clip(q[..., 0, :], lo, hi)
    for t in range(1, shape[-2]):
        delta = q[..., t, :] - expected[..., t - 1, :]
        fast = np.abs(delta) > step * (1 + VELOCITY_SLACK)  # a step within rounding of the limit is kept
        moved = np.where(fast, expected[..., t - 1, :] + np.sign(delta) * step, q[..., t, :])
        expected[..., t, :] = np.clip(moved, lo, hi)
    out, position_hit, velocity_hit = limit_steps(q, 25.0)
    np.testing.assert_allclose(out, expected, atol=1e-9)
    assert (position_hit == ((q < LOWER) | (q > UPPER))).all()
    assert velocity_hit.any()


motions = st.builds(
    lambda a, fps: Motion(a, fps),
    arrays(np.float32, st.tuples(st.integers(2, 40), st.just(14)), elements=st.floats(-4, 4, width=32)),
    st.sampled_from([10.0, 25.0, 50.0, 120.0]),
)


@settings(max_examples=60, deadline=None)
@given(motions)
def test_projection_is_idempotent_and_valid(m):
    once, _ = project(m)
    twice, report = project(once)
    np.testing.assert_array_equal(once.positions, twice.positions)
    assert report.frames_changed == 0
    assert (once.positions >= LOWER).all() and (once.positions <= UPPER).all()


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(2, 200), st.floats(0.0, 0.99))
def test_projection_is_a_no_op_on_a_valid_motion(seed, frames, speed):
    """A random walk inside the limits whose steps stay under the velocity limits."""
    rng = np.random.default_rng(seed)
    fps = 50.0
    steps = rng.uniform(-1, 1, size=(frames, 14)) * VELOCITY_LIMIT / fps * speed
    q = np.clip(rng.uniform(LOWER, UPPER) + np.cumsum(steps, axis=0), LOWER, UPPER)
    m = Motion(q, fps)
    out, report = project(m)
    assert report.summary().startswith("projection: no change")
    np.testing.assert_array_equal(out.positions, m.positions)


def test_the_low_pass_keeps_an_action_and_its_ends_and_removes_frame_jitter():
    from textmotion.motion import low_pass

    t = np.arange(100) / 25.0
    action = 0.4 * np.sin(2 * np.pi * 3.0 * t) + 0.3 * t  # a 3-Hz move on a drift
    jitter = 0.02 * np.cos(np.pi * 25.0 * t)  # frame-to-frame alternation, at 12.5 Hz
    x = np.stack([action + jitter, np.full_like(t, 0.7)], axis=1)[None].repeat(2, 0)  # [2, 100, 2]
    y = low_pass(x, 25.0, 6.0)
    assert y.shape == x.shape
    np.testing.assert_allclose(y[:, [0, -1]], x[:, [0, -1]], atol=1e-12)  # the ends stay
    np.testing.assert_allclose(y[..., 1], 0.7)  # a still joint stays still
    inner = slice(10, 90)
    assert np.abs(y[0, inner, 0] - action[inner]).max() < 0.01  # the move kept, the jitter gone
    assert np.array_equal(low_pass(x, 25.0, 0.0), x)
    assert low_pass(x[:, :3], 25.0, 6.0).shape == (2, 3, 2)  # a clip shorter than the filter
