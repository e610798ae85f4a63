"""``Motion``: a joint-angle trajectory in the robot's joint order, its file formats,
resampling, and the joint-limit projection that every generated motion passes through."""

from __future__ import annotations

import csv
import io
import json
import math
import zipfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import atomic
from .errors import TextMotionError
from .robot import JOINT_NAMES, LOWER, NUM_JOINTS, UPPER, VELOCITY_LIMIT

FORMATS = (".npz", ".csv", ".json")
# metadata with one row per frame, resampled with the joints: the pelvis physics gave an executed
# motion (``sim.track_ppo.execute``: x, height change, pitch)
PER_FRAME = ("pelvis",)


class MotionError(TextMotionError):
    """A motion file or array that cannot be a valid 14-joint motion; the message says why."""


@dataclass
class Motion:
    """Joint positions ``[T, 14]`` (float32, radians, robot joint order) sampled at ``fps``."""

    positions: np.ndarray
    fps: float
    text: str = ""
    metadata: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.positions = np.asarray(self.positions, dtype=np.float32)
        if self.positions.ndim != 2 or self.positions.shape[1] != NUM_JOINTS:
            raise MotionError(f"positions must have shape [T, {NUM_JOINTS}], got {list(self.positions.shape)}")
        if self.positions.shape[0] < 2:
            raise MotionError(f"a motion needs at least 2 frames, got {self.positions.shape[0]}")
        if not np.isfinite(self.positions).all():
            bad = np.argwhere(~np.isfinite(self.positions))[0]
            raise MotionError(f"non-finite value at frame {bad[0]}, joint {JOINT_NAMES[bad[1]]}")
        if not (isinstance(self.fps, (int, float)) and math.isfinite(self.fps) and self.fps > 0):
            raise MotionError(f"fps must be a positive number, got {self.fps!r}")
        self.fps = float(self.fps)

    @property
    def num_frames(self) -> int:
        return self.positions.shape[0]

    @property
    def duration(self) -> float:
        """Seconds covered: frame i is at i / fps, and each frame lasts 1 / fps."""
        return self.num_frames / self.fps

    @property
    def times(self) -> np.ndarray:
        return np.arange(self.num_frames) / self.fps

    def joint(self, name: str) -> np.ndarray:
        return self.positions[:, JOINT_NAMES.index(name)]

    def velocities(self) -> np.ndarray:
        """Finite-difference joint velocities [T, 14] in rad/s (first frame repeats the second)."""
        v = np.diff(self.positions, axis=0) * self.fps
        return np.concatenate([v[:1], v], axis=0)

    def resample(self, fps: float) -> Motion:
        """The same motion at another frame rate, by cubic spline through the frames, and linearly
        between the two frames where the spline would move a joint faster than its velocity
        limit: a smooth curve through a ramp at the limit that stops overshoots it (by up to a
        third), while a straight line is never faster than its frames. A motion whose frames keep
        the velocity limits keeps them at any rate. Metadata per frame (``PER_FRAME``) is
        resampled linearly."""
        if fps == self.fps:
            return Motion(self.positions.copy(), self.fps, self.text, dict(self.metadata))
        n = max(2, round(self.num_frames * fps / self.fps))
        h = 1.0 / self.fps
        t_new = np.minimum(np.arange(n) / fps, self.times[-1])
        q = self.positions.astype(np.float64)
        c = natural_spline(q, h)
        interval = np.clip((t_new / h).astype(int), 0, len(q) - 2)
        dt = (t_new - interval * h)[:, None]
        out = ((c[0, interval] * dt + c[1, interval]) * dt + c[2, interval]) * dt + c[3, interval]
        too_fast = _peak_speed(c, h) > VELOCITY_LIMIT  # [intervals, J]
        if too_fast.any():
            linear = q[interval] + (q[interval + 1] - q[interval]) * dt / h
            out = np.where(too_fast[interval], linear, out)
        metadata = dict(self.metadata)
        for key in PER_FRAME:
            if key in metadata:
                rows = np.asarray(metadata[key], dtype=np.float64)
                frames = np.arange(len(rows)) / self.fps
                metadata[key] = np.stack([np.interp(t_new, frames, c) for c in rows.T], axis=1).tolist()
        return Motion(out, fps, self.text, metadata)

    # -- files -------------------------------------------------------------------------------

    def save(self, path: str | Path) -> Path:
        """Write atomically; the format follows the suffix (.npz, .csv or .json)."""
        path = Path(path)
        suffix = path.suffix.lower()
        if suffix not in FORMATS:
            raise MotionError(f"{path}: unknown motion format {suffix!r}; use one of {', '.join(FORMATS)}")
        if suffix == ".npz":

            def write(tmp: Path) -> None:
                with open(tmp, "wb") as f:
                    np.savez(
                        f,
                        positions=self.positions,
                        fps=np.float64(self.fps),
                        joint_names=np.array(JOINT_NAMES),
                        text=np.array(self.text),
                        metadata=np.array(json.dumps(self.metadata)),
                    )

            atomic.write_with(path, write)
        elif suffix == ".csv":
            atomic.write_text(path, self._to_csv())
        else:
            atomic.write_text(path, json.dumps(self.to_dict()))
        return path

    def to_dict(self) -> dict[str, Any]:
        """The ``.json`` file's object: fps, text, joint_names, metadata and positions ([T][14] rad)."""
        return {
            "fps": self.fps,
            "text": self.text,
            "joint_names": list(JOINT_NAMES),
            "metadata": self.metadata,
            "positions": self.positions.tolist(),
        }

    def _to_csv(self) -> str:
        out = io.StringIO()
        # Comment lines carry what a CSV row cannot; the first non-comment line is the header.
        out.write(f"# fps: {self.fps!r}\n# text: {json.dumps(self.text)}\n")
        if self.metadata:
            out.write(f"# metadata: {json.dumps(self.metadata)}\n")
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(("time", *JOINT_NAMES))
        for t, row in zip(self.times, self.positions, strict=False):
            # float32 -> repr of the float is exact, so the round trip is lossless
            writer.writerow([repr(float(t))] + [repr(float(v)) for v in row])
        return out.getvalue()

    @classmethod
    def load(cls, path: str | Path, joint_map: dict[str, str] | None = None) -> Motion:
        """Read a motion file. ``joint_map`` renames the file's joints to the robot's
        (source name -> robot name); unmapped extra columns are ignored."""
        path = Path(path)
        suffix = path.suffix.lower()
        if path.is_dir():
            raise MotionError(f"{path}: is a folder, not a motion file ({', '.join(FORMATS)})")
        if suffix not in FORMATS:
            raise MotionError(f"{path}: unknown motion format {suffix!r}; use one of {', '.join(FORMATS)}")
        try:
            if suffix == ".npz":
                with np.load(path, allow_pickle=False) as z:
                    names = [str(n) for n in z["joint_names"]] if "joint_names" in z else list(JOINT_NAMES)
                    if "fps" not in z:
                        raise MotionError(f"{path}: missing key 'fps'")
                    if z["fps"].shape != ():
                        raise MotionError(
                            f"{path}: 'fps' must be one number, got an array of shape {list(z['fps'].shape)}"
                        )
                    positions, fps = z["positions"], float(z["fps"])
                    text = str(z["text"]) if "text" in z else ""
                    metadata = json.loads(str(z["metadata"])) if "metadata" in z else {}
            elif suffix == ".json":
                d = json.loads(path.read_text(encoding="utf-8"))
                if not isinstance(d, dict):
                    raise MotionError(
                        f"{path}: a motion .json holds an object with 'fps' and 'positions', not a {type(d).__name__}"
                    )
                names = d.get("joint_names", list(JOINT_NAMES))
                positions, fps = np.asarray(d["positions"], dtype=np.float64), d["fps"]
                text, metadata = d.get("text", ""), d.get("metadata", {})
            else:
                positions, fps, names, text, metadata = _read_csv(path)
        except MotionError:
            raise
        except (OSError, KeyError, ValueError, TypeError, EOFError, zipfile.BadZipFile) as e:
            # "pickled": numpy's words for a file that is not an .npz it wrote
            why = "not a NumPy .npz archive" if "pickled" in str(e) else str(e) or type(e).__name__
            raise MotionError(f"{path}: cannot read motion: {why}") from None
        try:
            positions = np.asarray(positions, dtype=np.float64)
        except (TypeError, ValueError):
            raise MotionError(f"{path}: positions must be numbers (radians)") from None
        positions = _reorder(positions, names, joint_map, path)
        try:
            return cls(positions, fps, text, metadata)
        except MotionError as e:
            raise MotionError(f"{path}: {e}") from None


def _read_csv(path: Path) -> tuple[np.ndarray, float, list[str], str, dict]:
    comments: dict[str, str] = {}
    rows = []
    with open(path, newline="", encoding="utf-8") as f:
        lines = [line for line in f if line.strip()]
    body = []
    for line in lines:
        if line.startswith("#"):
            key, _, value = line[1:].partition(":")
            comments[key.strip()] = value.strip()
        else:
            body.append(line)
    reader = csv.reader(body)
    header = next(reader, None)
    if not header or header[0].strip() != "time":
        raise MotionError(f"{path}: the header must start with 'time', got {header[:1] if header else 'nothing'}")
    for lineno, row in enumerate(reader, start=2):
        if len(row) != len(header):
            raise MotionError(f"{path}: data row {lineno} has {len(row)} columns, the header {len(header)}")
        rows.append([float(v) for v in row])
    if len(rows) < 2:
        raise MotionError(f"{path}: a motion needs at least 2 frames, got {len(rows)}")
    data = np.asarray(rows)
    if "fps" in comments:
        fps = float(comments["fps"])
    else:  # plain CSV from elsewhere: the frame rate follows from the time column
        dt = np.diff(data[:, 0])
        if not (dt > 0).all():
            raise MotionError(f"{path}: the time column must increase")
        fps = 1.0 / float(np.median(dt))
    text = json.loads(comments["text"]) if "text" in comments else ""
    metadata = json.loads(comments["metadata"]) if "metadata" in comments else {}
    return data[:, 1:], fps, [h.strip() for h in header[1:]], text, metadata


def _reorder(positions: np.ndarray, names: list[str], joint_map: dict[str, str] | None, path: Path) -> np.ndarray:
    if positions.ndim != 2 or positions.shape[1] != len(names):
        raise MotionError(f"{path}: positions have shape {list(positions.shape)} but {len(names)} joint names")
    if joint_map:
        names = [joint_map.get(n, n) for n in names]
    if list(names) == list(JOINT_NAMES):
        return positions
    missing = [n for n in JOINT_NAMES if n not in names]
    if missing:
        unknown = [n for n in names if n not in JOINT_NAMES]
        raise MotionError(
            f"{path}: missing joints {missing}"
            + (f"; unknown joints {unknown} (map them with a joint map)" if unknown else "")
        )
    return positions[:, [names.index(n) for n in JOINT_NAMES]]


# -- joint-limit projection ---------------------------------------------------------------------


@dataclass
class ProjectionReport:
    """What :func:`project` changed."""

    frames_changed: int
    num_frames: int
    max_change: float  # rad, over all joints and frames
    position_clipped: int  # joint-frames outside the position limits
    velocity_clipped: int  # joint-frames faster than the velocity limits
    per_joint_max_change: dict[str, float]

    @property
    def share_changed(self) -> float:
        return self.frames_changed / max(1, self.num_frames)

    def summary(self) -> str:
        if self.frames_changed == 0:
            return "projection: no change (already within limits)"
        worst = max(self.per_joint_max_change, key=lambda j: self.per_joint_max_change[j])
        return (
            f"projection: changed {self.frames_changed}/{self.num_frames} frames "
            f"({100 * self.share_changed:.1f}%), max {self.max_change:.3f} rad ({worst}); "
            f"{self.position_clipped} position and {self.velocity_clipped} velocity clips"
        )

    def to_dict(self) -> dict[str, Any]:
        return {
            "frames_changed": self.frames_changed,
            "num_frames": self.num_frames,
            "share_changed": self.share_changed,
            "max_change_rad": self.max_change,
            "position_clipped": self.position_clipped,
            "velocity_clipped": self.velocity_clipped,
            "per_joint_max_change_rad": self.per_joint_max_change,
        }


# Motions made at the model's frame rate (a sample, a seam) keep within this share of the velocity
# limits, so that the resampling to the output rate keeps them smooth (a spline) rather than
# straight where a spline would be faster than the limits (``Motion.resample``).
RESAMPLE_SPEED = 0.85
# Relative slack on the velocity bound: a step that was clipped to the bound in float64 and then
# stored as float32 must not count as a violation the next time (idempotence).
VELOCITY_SLACK = 1e-4


def _solve_141(rhs: np.ndarray) -> np.ndarray:
    """x [n, J] with (x[i-1] + 4 x[i] + x[i+1]) = rhs[i] (x[-1] = x[n] = 0): the spline's
    tridiagonal system by the Thomas algorithm, linear in n where a dense solve is cubic (a minute
    of 100-fps capture is 6000 frames)."""
    n = len(rhs)
    diag = np.empty(n)  # the diagonal after elimination
    d = np.array(rhs, dtype=np.float64)
    diag[0] = 4.0
    for i in range(1, n):
        diag[i] = 4.0 - 1.0 / diag[i - 1]
        d[i] -= d[i - 1] / diag[i - 1]
    x = np.empty_like(d)
    x[-1] = d[-1] / diag[-1]
    for i in range(n - 2, -1, -1):
        x[i] = (d[i] - x[i + 1]) / diag[i]
    return x


def natural_spline(q: np.ndarray, h: float) -> np.ndarray:
    """Coefficients [4, intervals, J] (highest power first, in the time since each interval's
    start) of the natural cubic spline through frames ``q`` [T, J] ``h`` seconds apart: scipy's
    ``CubicSpline(bc_type="natural")``, without the second of a cold start that importing scipy's
    interpolation costs."""
    curvature = np.zeros_like(q)  # second derivatives at the frames; natural: zero at the ends
    if len(q) > 2:
        curvature[1:-1] = _solve_141(6.0 / h**2 * (q[2:] - 2.0 * q[1:-1] + q[:-2]))
    a, b = curvature[:-1], curvature[1:]
    return np.stack([(b - a) / (6.0 * h), a / 2.0, (q[1:] - q[:-1]) / h - h * (2.0 * a + b) / 6.0, q[:-1]])


def _peak_speed(c: np.ndarray, h: float) -> np.ndarray:
    """The fastest |dq/dt| [intervals, J] of a piecewise cubic with coefficients ``c`` [4, intervals,
    J] (highest power first) over intervals of ``h`` seconds: at an end or where the derivative, a
    quadratic, turns."""
    a, b, d = 3 * c[0], 2 * c[1], c[2]
    ends = np.maximum(np.abs(d), np.abs(a * h * h + b * h + d))
    with np.errstate(divide="ignore", invalid="ignore"):
        u = np.where(a != 0, -b / (2 * a), -1.0)
    inside = (u > 0) & (u < h)
    turn = np.where(inside, np.abs(d - b * b / (4 * np.where(a != 0, a, 1.0))), 0.0)
    return np.maximum(ends, turn)


def limit_steps(q: np.ndarray, fps: float, velocity_scale: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Joint angles [..., T, J] (any leading batch dimensions) onto the position limits and the
    per-frame steps onto ``velocity_scale`` times the velocity limits, in float64, with where
    each bound was hit (bool, same shape). See ``project``."""
    q = np.asarray(q, dtype=np.float64)
    step = VELOCITY_LIMIT.astype(np.float64) * velocity_scale / fps
    lo, hi = LOWER.astype(np.float64), UPPER.astype(np.float64)
    pos_clip = (q < lo) | (q > hi)
    vel_clip = np.zeros_like(pos_clip)
    clipped = np.clip(q, lo, hi)
    out = clipped.copy()
    # Frames are projected one after another, but only where the result can differ from the
    # position clip: while every trajectory is on its clipped self, the next frame is too unless
    # it is too far from it. The sampler projects every step's prediction, most of them valid, so
    # this skips nearly all of a clip the frame-by-frame loop would walk.
    far = np.abs(q[..., 1:, :] - clipped[..., :-1, :]) > step * (1 + VELOCITY_SLACK)
    starts = 1 + np.flatnonzero(far.reshape(-1, *far.shape[-2:]).any(axis=(0, 2)))
    t, frames = (int(starts[0]) if len(starts) else q.shape[-2]), q.shape[-2]
    while t < frames:
        delta = q[..., t, :] - out[..., t - 1, :]
        fast = np.abs(delta) > step * (1 + VELOCITY_SLACK)
        vel_clip[..., t, :] = fast
        out[..., t, :] = np.clip(np.where(fast, out[..., t - 1, :] + np.sign(delta) * step, q[..., t, :]), lo, hi)
        if np.array_equal(out[..., t, :], clipped[..., t, :]):  # back on the clip: skip to the next jump
            later = starts[starts > t]
            t = int(later[0]) if len(later) else frames
        else:
            t += 1
    return out, pos_clip, vel_clip


def low_pass(positions: np.ndarray, fps: float, cutoff_hz: float, half_span_s: float = 0.32) -> np.ndarray:
    """``positions`` [..., T, J] through a zero-phase low-pass filter along time: a Hamming-windowed
    sinc of ``half_span_s`` either side (17 taps at 25 fps; there, at 6 Hz, its gain is within
    0.5% of 1 up to 3 Hz, 0.97 at 4 Hz and under 3% from 8 Hz). Each end is extended by its point
    reflection, so the first and last frames, and the slope into them, stay as they were. The
    filter's sum is one, so a still joint stays still; ``cutoff_hz`` 0 changes nothing.
    (numpy rather than scipy.signal, whose import alone costs a cold ``sample`` a second.)"""
    half = min(round(half_span_s * fps), positions.shape[-2] - 1)
    if cutoff_hz <= 0 or half < 1:
        return positions
    n = np.arange(-half, half + 1)
    taps = 2 * cutoff_hz / fps * np.sinc(2 * cutoff_hz / fps * n) * np.hamming(2 * half + 1)
    taps /= taps.sum()
    x = positions.astype(np.float64)
    head = 2 * x[..., :1, :] - x[..., half:0:-1, :]
    tail = 2 * x[..., -1:, :] - x[..., -2 : -half - 2 : -1, :]
    padded = np.concatenate([head, x, tail], axis=-2)
    return (np.lib.stride_tricks.sliding_window_view(padded, 2 * half + 1, axis=-2) @ taps).astype(positions.dtype)


def project(motion: Motion, velocity_scale: float = 1.0) -> tuple[Motion, ProjectionReport]:
    """Clamp positions to the joint limits and per-frame steps to the velocity limits.

    A single forward pass: each frame is first moved at most ``v_max / fps`` from the previous
    (projected) frame, then into the position limits. Both sets contain the previous frame, so
    the result satisfies both bounds, never jumps, is a no-op on a valid motion and idempotent.
    """
    q = motion.positions.astype(np.float64)
    out, pos_clip, vel_clip = limit_steps(q, motion.fps, velocity_scale)
    changed = out != q
    out32 = out.astype(np.float32)
    # Keep untouched values bit-exact (no float64 round trip noise on a valid motion).
    out32[~changed] = motion.positions[~changed]
    diff = np.abs(out - q)
    report = ProjectionReport(
        frames_changed=int(changed.any(axis=1).sum()),
        num_frames=len(q),
        max_change=float(diff.max()),
        position_clipped=int(pos_clip.sum()),
        velocity_clipped=int(vel_clip.sum()),
        per_joint_max_change={n: float(diff[:, i].max()) for i, n in enumerate(JOINT_NAMES)},
    )
    return Motion(out32, motion.fps, motion.text, dict(motion.metadata)), report


def pad_motions(motions: list[np.ndarray], multiple: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """Joint angles of several lengths as one batch: [B, T, J] float32, each padded by holding its
    last pose (natural content, to be masked out) to the longest length rounded up to
    ``multiple``, and the [B, T] mask of the real frames."""
    n = -(-max(len(m) for m in motions) // multiple) * multiple
    x = np.empty((len(motions), n, motions[0].shape[1]), dtype=np.float32)
    mask = np.zeros((len(motions), n), dtype=bool)
    for k, m in enumerate(motions):
        x[k, : len(m)] = m
        x[k, len(m) :] = m[-1]
        mask[k, : len(m)] = True
    return x, mask
