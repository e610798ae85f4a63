"""Sequences and editing through diffusion inpainting (in the spirit of DoubleTake / PriorMDM).

* ``sequence("raise your right arm, then step forward with the left foot, then lower it")``
  splits the prompt into segments, gives each the duration the model predicts for it (unless
  given), and generates them one after the other:
  each segment's first ``SEAM`` seconds are inpainted from the end of the previous one, so it
  starts where that one ended and blends smoothly; joints a segment's action does not move (its
  kind's, ``kinds.moved_joints``) keep the pose the previous segment left them in
  (an arm raised stays raised while the legs step; a run swings the arms too). A
  segment whose words name a count ("nod twice") and that is given more time than the action
  takes holds its last pose for the rest, as ``generate`` does.
* ``edit(motion, text, keep="legs")`` keeps some joints of a motion and generates the others.
* ``inbetween(text, start=pose, end=pose)`` generates a motion through fixed key poses.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

import numpy as np

from .errors import TextMotionError
from .motion import RESAMPLE_SPEED, Motion, project
from .robot import BODY_PARTS, JOINT_NAMES, VELOCITY_LIMIT
from .timing import FPS, MAX_DURATION, MIN_DURATION, hold_last

if TYPE_CHECKING:
    from .diffusion.model import MotionDiffusion
    from .understanding import Reading

SEAM = 0.4  # seconds of overlap that a segment inherits from the previous one


class ComposeError(TextMotionError):
    pass


class Sampler(Protocol):
    """What composing needs of a model (``api.TextMotionModel`` is one): raw samples at the
    model's frame rate, with parts of them fixed, and how long a counted action takes."""

    model: MotionDiffusion  # ``model.config.fps`` is its frame rate

    def sample_raw(
        self,
        text: str,
        frames: int,
        seed: int | None = None,
        guidance: float | None = None,
        steps: int | None = None,
        sampler: str | None = None,
        known: np.ndarray | None = None,
        known_mask: np.ndarray | None = None,
        candidates: int = 1,
        judge_from: int = 0,
        reading: Reading | None = None,
        lead_known_mask: np.ndarray | None = None,
    ) -> np.ndarray: ...

    def action_frames(self, text: str, duration: float, frames: int) -> int: ...


def seam_blend(raw: np.ndarray, seam: int, fps: float) -> tuple[np.ndarray, float]:
    """Join a segment to the previous one within the velocity limits, by construction: from the
    last inpainted frame (``seam - 1``, the previous segment's pose) every joint follows the new
    segment, moving at most ``RESAMPLE_SPEED`` times its velocity limit per frame until it has caught
    up with it (from then on the segment is untouched). Returns the blended segment and how long
    the catch-up took (seconds, the slowest joint)."""
    out = raw.astype(np.float64).copy()
    step = RESAMPLE_SPEED * VELOCITY_LIMIT.astype(np.float64) / fps
    behind = np.zeros(out.shape[1], dtype=bool)
    last = np.zeros(out.shape[1], dtype=int)
    for t in range(seam, len(out)):
        wanted = out[t] - out[t - 1]
        clipped = np.clip(wanted, -step, step)
        lagging = np.abs(wanted - clipped) > 1e-9
        if not lagging.any() and not behind.any():
            break
        out[t] = out[t - 1] + clipped
        behind = lagging
        last[lagging] = t
    return out.astype(raw.dtype), float((last.max() - seam + 1) / fps) if last.any() else 0.0


def _mask(frames: int, joints: list[str] | set[str]) -> np.ndarray:
    m = np.zeros((frames, len(JOINT_NAMES)), dtype=bool)
    for j in joints:
        m[:, JOINT_NAMES.index(j)] = True
    return m


def sequence(
    model: Sampler,
    text: str,
    readings: list[Reading],
    durations: list[float],
    seed: int | None = None,
    fps: float = FPS,
    candidates: int = 1,
    **kwargs,
) -> Motion:
    """One motion for the segments of ``text`` (their ``readings``), segment after segment
    (``durations`` seconds each, checked by the caller), projected onto the limits. Each segment
    moves the joints its action moves (``Reading.joints``), the others keep their pose, and it is
    the first of ``candidates`` draws that passes the rule checks of its reading (on its own frames)."""
    # one function: one loop over the segments, each inpainted from the seam the one before it
    # left; the seam, the held joints and the timeline are the loop's running state
    rng = np.random.default_rng(seed)
    mfps = model.model.config.fps
    seam = round(SEAM * mfps)
    pieces, bounds, held, catch_up = [], [], [], []
    prev = None
    total = 0
    segments = [r.text for r in readings]
    for seg, reading, dur in zip(segments, readings, durations, strict=True):
        frames = round(dur * mfps)
        # a named count keeps its own length within a longer segment; the pose is then held
        active = model.action_frames(seg, dur, frames)
        held.append((frames - active) / mfps)
        known = mask = seam_mask = None
        if prev is not None:
            known = np.repeat(prev[-1:], active + seam, axis=0)
            known[:seam] = prev[-seam:]
            seam_mask = np.zeros_like(known, dtype=bool)
            seam_mask[:seam] = True  # start where the previous segment ended
            rest = sorted(set(JOINT_NAMES) - set(reading.joints()))
            mask = seam_mask | _mask(active + seam, rest)  # body parts this segment does not move keep their pose
        lead = seam if prev is not None else 0
        raw = model.sample_raw(
            seg,
            active + lead,
            seed=int(rng.integers(2**31)),
            known=known,
            known_mask=mask,
            candidates=candidates,
            judge_from=lead,
            reading=reading,
            # the action reads its own chain, free of the held pose (crossed arms do not stop a nod)
            lead_known_mask=seam_mask,
            **kwargs,
        )
        raw = hold_last(raw, frames + lead)
        if prev is not None:
            raw, caught = seam_blend(raw, seam, mfps)
            catch_up.append(caught)
        new = raw if prev is None else raw[seam:]
        bounds.append((total, total + len(new)))
        total += len(new)
        pieces.append(new)
        prev = raw
    joined = Motion(np.concatenate(pieces), mfps, text).resample(fps)
    out, report = project(joined)
    scale = fps / mfps
    blends = [0.0, *catch_up]
    out.metadata = {
        "segments": [
            {
                "text": s,
                "duration_s": d,
                "held_s": h,
                "start_frame": round(a * scale),
                "end_frame": round(b * scale),
                "seam_blend_s": c,
            }
            # the words as written ("crouch"), not as the model read them ("crouch once")
            for s, d, h, (a, b), c in zip([r.written for r in readings], durations, held, bounds, blends, strict=False)
        ],
        "projection": report.to_dict(),
    }
    return out


def edit(
    model: Sampler, motion: Motion, text: str, keep: str | list[str] = "legs", seed: int | None = None, **kwargs
) -> Motion:
    """Keep the ``keep`` body parts (or joints) of ``motion`` and generate the rest from ``text``."""
    names = [keep] if isinstance(keep, str) else list(keep)
    joints: list[str] = []
    for n in names:
        if n in BODY_PARTS:
            joints += BODY_PARTS[n]
        elif n in JOINT_NAMES:
            joints.append(n)
        else:
            raise ComposeError(f"unknown body part or joint {n!r}; parts: {', '.join(BODY_PARTS)}")
    mfps = model.model.config.fps
    src = motion.resample(mfps)
    if not MIN_DURATION <= src.duration <= MAX_DURATION:
        raise ComposeError(
            f"the motion lasts {src.duration:.2f} s; editing takes {MIN_DURATION:g} to {MAX_DURATION:g} s"
        )
    raw = model.sample_raw(
        text, src.num_frames, seed=seed, known=src.positions, known_mask=_mask(src.num_frames, joints), **kwargs
    )
    out = Motion(raw, mfps, text).resample(motion.fps)
    # a length between two of the model's frames comes back a frame longer: the motion's length rules
    out = Motion(out.positions[: motion.num_frames].copy(), out.fps, out.text, out.metadata)
    keep_idx = [JOINT_NAMES.index(j) for j in joints]
    out.positions[:, keep_idx] = motion.positions[: out.num_frames, keep_idx]  # bit-exact, not resampled twice
    projected, report = project(out)
    projected.metadata = {"edited_from": motion.text, "kept": joints, "projection": report.to_dict()}
    return projected


def inbetween(
    model: Sampler,
    text: str,
    duration: float = 4.0,
    start: np.ndarray | None = None,
    end: np.ndarray | None = None,
    keys: dict[float, np.ndarray] | None = None,
    seed: int | None = None,
    fps: float = FPS,
    **kwargs,
) -> Motion:
    """A motion for ``text`` through fixed poses: ``start``/``end`` and ``keys`` {time s: pose [14]}."""
    mfps = model.model.config.fps
    frames = round(duration * mfps)
    known = np.zeros((frames, len(JOINT_NAMES)), dtype=np.float32)
    mask = np.zeros_like(known, dtype=bool)
    poses = dict(keys or {})
    if start is not None:
        poses[0.0] = start
    if end is not None:
        poses[duration] = end
    if not poses:
        raise ComposeError("give a start pose, an end pose or key poses")
    for t, pose in poses.items():
        i = int(np.clip(round(t * mfps), 0, frames - 1))
        known[i], mask[i] = np.asarray(pose, dtype=np.float32), True
    raw = model.sample_raw(text, frames, seed=seed, known=known, known_mask=mask, **kwargs)
    out, report = project(Motion(raw, mfps, text).resample(fps))
    out.metadata = {"key_times_s": sorted(poses), "projection": report.to_dict()}
    return out
