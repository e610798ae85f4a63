"""Rerun recordings of motions: the robot in 3D (Rerun's own URDF loader, joint transforms sent
in bulk with ``send_columns``), the 14 joint angles as named time series with their limits, the
prompt as a text document, validation results where validation ran, several samples side by side,
and a blueprint that lays it all out. Timeline ``time`` is in seconds at the motion's fps.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from ..motion import Motion, MotionError
from ..robot import (JOINT_NAMES, LOWER, STANDING_PELVIS_HEIGHT, UPPER, forward_kinematics, sole_corners,
                     urdf_path)

SPACING = 0.9  # metres between samples shown side by side (along y)
TIMELINE = "time"


def can_spawn() -> bool:
    """A viewer opens only with a display and never on CI."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")) and not os.environ.get("CI")


def _blueprint(n: int, validated: bool):
    import rerun.blueprint as rrb

    plots = [rrb.TimeSeriesView(origin=f"sample_{i}/joints", name=f"joints, sample {i}") for i in range(n)]
    side = [rrb.TextDocumentView(origin="prompt", name="prompt")]
    if validated:
        side.append(rrb.TextLogView(origin="validation", name="validation"))
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(rrb.Spatial3DView(origin="/", name="robot", contents=["+ /**", "- /sample_*/joints/**"]),
                         *side, row_shares=[3] + [1] * len(side)),
            rrb.Tabs(*plots) if n > 1 else plots[0],
            column_shares=[3, 2]),
        collapse_panels=True)


def _log_sample(rec, i: int, motion: Motion, validation=None) -> None:
    import rerun as rr
    from rerun.urdf import UrdfTree

    prefix = f"sample_{i}"
    tree = UrdfTree.from_file_path(urdf_path(), entity_path_prefix=prefix, frame_prefix=f"{prefix}/",
                                   static_transform_entity_path=f"{prefix}/tf_static")
    tree.log_urdf_to_recording(rec)
    offset = np.array([0.0, -SPACING * i, STANDING_PELVIS_HEIGHT])
    # place this sample's root frame in the world, beside the others
    rec.log(f"{prefix}/root", rr.Transform3D(translation=offset, parent_frame="tf#/", child_frame=f"{prefix}/pelvis"),
            static=True)
    times = rr.TimeColumn(TIMELINE, duration=motion.times)
    for joint in tree.joints():
        if joint.joint_type == "fixed":
            continue
        values = motion.positions[:, JOINT_NAMES.index(joint.name)].astype(np.float64)
        rec.send_columns(f"{prefix}/transforms/{joint.name}", indexes=[times],
                         columns=joint.compute_transform_columns(values, clamp=False))
    for j, name in enumerate(JOINT_NAMES):
        path = f"{prefix}/joints/{name}"
        rec.log(path, rr.SeriesLines(names=name, widths=2.0), static=True)
        rec.send_columns(path, indexes=[times], columns=rr.Scalars.columns(scalars=motion.positions[:, j].astype(np.float64)))
        for bound, value in (("lower", LOWER[j]), ("upper", UPPER[j])):
            limit = f"{prefix}/joints/limits/{name}_{bound}"
            rec.log(limit, rr.SeriesLines(names=f"{name} {bound} limit", colors=[150, 150, 150], widths=0.5), static=True)
            rec.send_columns(limit, indexes=[rr.TimeColumn(TIMELINE, duration=motion.times[[0, -1]])],
                             columns=rr.Scalars.columns(scalars=[float(value)] * 2))
    if validation is not None:
        _log_validation(rec, prefix, i, motion, validation, offset)


def _log_validation(rec, prefix: str, i: int, motion: Motion, report, offset: np.ndarray) -> None:
    import rerun as rr

    level = rr.TextLogLevel.INFO if report.passed else rr.TextLogLevel.WARN
    for check in report.checks:
        rec.log("validation", rr.TextLog(f"sample {i} {check.name}: {'ok' if check.passed else 'FAIL'} - {check.summary}",
                                         level=rr.TextLogLevel.INFO if check.passed else rr.TextLogLevel.ERROR), static=True)
    rec.log("validation", rr.TextLog(f"sample {i}: {'PASS' if report.passed else 'FAIL'}", level=level), static=True)
    # centre of mass over time, with the frames where links collide marked
    com = forward_kinematics(motion.positions)["com"] - np.array([0, 0, STANDING_PELVIS_HEIGHT]) + offset
    times = rr.TimeColumn(TIMELINE, duration=motion.times)
    rec.send_columns(f"{prefix}/com", indexes=[times],
                     columns=rr.Points3D.columns(positions=com).partition([1] * len(com)))
    rec.log(f"{prefix}/com", rr.Points3D.from_fields(radii=0.03, colors=[255, 200, 0]), static=True)
    # the support polygon: both soles' outlines under the centre of mass, frame by frame
    soles = _sole_outlines(motion) + offset - np.array([0, 0, STANDING_PELVIS_HEIGHT])
    rec.send_columns(f"{prefix}/support", indexes=[times],
                     columns=rr.LineStrips3D.columns(strips=soles.reshape(-1, 5, 3)).partition([2] * len(soles)))
    rec.log(f"{prefix}/support", rr.LineStrips3D.from_fields(colors=[255, 200, 0], radii=0.005), static=True)
    kinematic = report.check("kinematic").details
    for pair, frames in kinematic.get("self_collisions", {}).items():
        for f in frames:
            rr.set_time(TIMELINE, duration=float(motion.times[f]), recording=rec)
            rec.log("validation", rr.TextLog(f"sample {i}: self-collision {pair}", level=rr.TextLogLevel.ERROR))
    for link, frames in kinematic.get("below_ground", {}).items():
        for f in frames:
            rr.set_time(TIMELINE, duration=float(motion.times[f]), recording=rec)
            rec.log("validation", rr.TextLog(f"sample {i}: {link} below the ground", level=rr.TextLogLevel.ERROR))
    if any(c.name == "standing" for c in report.checks):
        standing = report.check("standing").details
        if standing.get("fell"):
            rr.set_time(TIMELINE, duration=float(standing["fell_at_s"]), recording=rec)
            rec.log("validation", rr.TextLog(f"sample {i}: fell on the floating base", level=rr.TextLogLevel.ERROR))


def _sole_outlines(motion: Motion) -> np.ndarray:
    """Closed outlines [T, 2 feet, 5, 3] of the soles, pelvis at standing height."""
    corners = sole_corners(motion.positions)
    return np.concatenate([corners, corners[:, :, :1]], axis=2)


def log_motions(motions: list[Motion], path: str | Path | None = None, spawn: bool = False, validation: list | None = None,
                name: str = "textmotion") -> None:
    """Record motions (several samples of one prompt side by side) to ``path`` and/or a viewer."""
    import rerun as rr

    if not motions:
        raise MotionError("nothing to record")
    if spawn and not can_spawn():
        raise MotionError("--rerun-spawn needs a display (and is never done on CI); use --rerun out.rrd and open it later")
    rec = rr.RecordingStream(name)
    blueprint = _blueprint(len(motions), validation is not None)
    if path is not None:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        rec.save(path, default_blueprint=blueprint)
    if spawn:
        rec.spawn(default_blueprint=blueprint)
    rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    texts = sorted({m.text for m in motions if m.text})
    rec.log("prompt", rr.TextDocument("\n".join(texts) or "(no text)"), static=True)
    for i, m in enumerate(motions):
        _log_sample(rec, i, m, validation[i] if validation else None)
    rec.flush()
    rec.disconnect()


def view(file: str | Path) -> None:
    """Open a motion file (.npz/.csv/.json) or a recording (.rrd) in the Rerun viewer."""
    import subprocess
    import sys
    import tempfile

    file = Path(file)
    if not file.exists():
        raise MotionError(f"{file}: no such file")
    if not can_spawn():
        raise MotionError("the viewer needs a display (DISPLAY is not set)")
    if file.suffix != ".rrd":
        out = Path(tempfile.mkdtemp()) / f"{file.stem}.rrd"
        log_motions([Motion.load(file)], path=out)
        file = out
    subprocess.run([sys.executable, "-m", "rerun", str(file)], check=False)
