"""Rerun recordings of motions: the robot in 3D (Rerun's own URDF loader, joint transforms sent
in bulk with ``send_columns``), the 14 joint angles as named time series with their limits, the
prompt as a text document, validation results where validation ran, several samples side by side,
and a blueprint that lays it all out. Timeline ``time`` is in seconds at the motion's fps.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..grounding import Grounded, ground
from ..motion import Motion, MotionError
from ..robot import JOINT_NAMES, LOWER, STANDING_PELVIS_HEIGHT, UPPER, forward_kinematics, sole_corners, urdf_path

SPACING = 0.9  # metres between samples shown side by side (along y)
GHOST = [200, 205, 215, 110]  # RGBA of the reference drawn over an execution, translucent
TIMELINE = "time"
# the joint plots, one view per limb: each joint with only its own limits
LIMBS = {
    "legs": [n for n in JOINT_NAMES if "hip" in n or "knee" in n or "ankle" in n],
    "left_arm": ["l_shoulder_pitch", "l_shoulder_yaw", "l_elbow_pitch"],
    "right_arm": ["r_shoulder_pitch", "r_shoulder_yaw", "r_elbow_pitch"],
    "torso_and_head": ["waist_yaw", "neck_pitch"],
}
LIMB_OF = {name: limb for limb, names in LIMBS.items() for name in names}


@dataclass
class _Root:
    """A sample's pelvis in the recording's world, per frame."""

    position: np.ndarray  # [T, 3]
    rotation: np.ndarray  # [T, 3, 3]


def can_spawn() -> bool:
    """A viewer opens only with a display and never on CI."""
    return bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")) and not os.environ.get("CI")


def _blueprint(motions: list[Motion], validated: bool, roots: list[np.ndarray], play: bool = True):
    import rerun.blueprint as rrb

    n = len(motions)
    # the legends would cover the curves (each joint's two limits are series too): names show on hover
    limb_views = [
        rrb.TimeSeriesView(
            origin=f"sample_{i}/joints/{limb}",
            name=f"{limb.replace('_', ' ')}" + (f", sample {i}" if n > 1 else ""),
            plot_legend=rrb.PlotLegend(visible=False),
        )
        for i in range(n)
        for limb in LIMBS
    ]
    side: list[rrb.View] = [rrb.TextDocumentView(origin="prompt", name="prompt and understanding")]
    if validated:
        side.append(rrb.TextDocumentView(origin="validation_table", name="validation"))
        side.append(rrb.TextLogView(origin="validation", name="validation events"))
    # a camera that frames every sample's whole body over its whole path, from the front-left
    path = np.concatenate(roots)
    lo, hi = path.min(0) - [0.4, 0.5, STANDING_PELVIS_HEIGHT], path.max(0) + [0.4, 0.5, 0.8]
    centre = (lo + hi) / 2
    extent = hi - lo
    # far enough that the bodies' extent fills about 80% of the 3D panel's height (the viewer's
    # field of view is about 55 degrees; the panel is about 1.7 times as wide as it is high)
    distance = max(extent[2] / (0.8 * 1.04), max(extent[0], extent[1]) / (0.8 * 1.04 * 1.7))
    direction = np.array([1.5, 1.1, 0.35]) / np.linalg.norm([1.5, 1.1, 0.35])
    eye = rrb.EyeControls3D(
        kind=rrb.Eye3DKind.Orbital,
        position=centre + direction * distance,
        look_target=centre,
        eye_up=[0.0, 0.0, 1.0],
    )
    robot = rrb.Spatial3DView(origin="/", name="robot", contents=["+ /**", "- /sample_*/joints/**"], eye_controls=eye)
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(robot, *side, row_shares=[4] + [1] * len(side)),
            rrb.Grid(*limb_views) if n == 1 else rrb.Tabs(*limb_views),
            column_shares=[3, 2],
        ),
        rrb.BlueprintPanel(state="collapsed"),
        rrb.SelectionPanel(state="collapsed"),
        rrb.TimePanel(
            timeline=TIMELINE, play_state="playing" if play else "paused", loop_mode="all", state="collapsed"
        ),
    )


def _log_sample(
    rec, i: int, motion: Motion, grounded: Grounded, y: float, validation=None, ghost: bool = False
) -> None:
    """Sample ``i``'s body at ``y`` along the side axis, its joint plots and its checks; ``ghost``:
    drawn as a translucent ghost, the reference over the body that executed it."""
    import rerun as rr
    from rerun.urdf import UrdfTree

    prefix = f"sample_{i}"
    tree = UrdfTree.from_file_path(
        urdf_path(),
        entity_path_prefix=prefix,
        frame_prefix=f"{prefix}/",
        static_transform_entity_path=f"{prefix}/tf_static",
    )
    tree.log_urdf_to_recording(rec)
    if ghost:
        _log_ghost(rec, tree)
    offset = np.array([0.0, y, 0.0])
    # this sample's pelvis in the world, at its place, where the grounded motion puts it and
    # pitched as it pitches it (a squat goes down, a walk moves forward, a bow tips over the feet)
    root = _Root(grounded.root_position + offset, grounded.root_rotation)
    half = grounded.root_pitch / 2
    quaternions = np.stack([np.zeros_like(half), np.sin(half), np.zeros_like(half), np.cos(half)], axis=1)
    times = rr.TimeColumn(TIMELINE, duration=motion.times)
    # the frames on every row, as the joints' are: a static pair beside temporal poses placed
    # only the first sample's body
    n = motion.num_frames
    rec.send_columns(
        f"{prefix}/root",
        indexes=[times],
        columns=rr.Transform3D.columns(
            translation=root.position,
            quaternion=quaternions,
            parent_frame=["tf#/"] * n,
            child_frame=[f"{prefix}/pelvis"] * n,
        ),
    )
    for joint in tree.joints():
        if joint.joint_type == "fixed":
            continue
        values = motion.positions[:, JOINT_NAMES.index(joint.name)].astype(np.float64)
        rec.send_columns(
            f"{prefix}/transforms/{joint.name}",
            indexes=[times],
            columns=joint.compute_transform_columns(values.tolist(), clamp=False),
        )
    _log_joint_plots(rec, prefix, motion, times)
    if validation is not None:
        _log_validation(rec, prefix, i, motion, validation, root)


def _log_joint_plots(rec, prefix: str, motion: Motion, times) -> None:
    """Each joint's angle as a series under ``prefix``, grouped by limb, with its two limits."""
    import rerun as rr

    for j, name in enumerate(JOINT_NAMES):
        path = f"{prefix}/joints/{LIMB_OF[name]}/{name}"
        rec.log(path, rr.SeriesLines(names=name, widths=2.0), static=True)
        rec.send_columns(
            path, indexes=[times], columns=rr.Scalars.columns(scalars=motion.positions[:, j].astype(np.float64))
        )
        for bound, value in (("lower", LOWER[j]), ("upper", UPPER[j])):
            limit = f"{prefix}/joints/{LIMB_OF[name]}/limits/{name}_{bound}"
            rec.log(
                limit, rr.SeriesLines(names=f"{name} {bound} limit", colors=[150, 150, 150], widths=0.5), static=True
            )
            rec.send_columns(
                limit,
                indexes=[rr.TimeColumn(TIMELINE, duration=motion.times[[0, -1]])],
                columns=rr.Scalars.columns(scalars=[float(value)] * 2),
            )


def _log_ghost(rec, tree) -> None:
    """The URDF's visuals in ``tree`` as a translucent ghost (their colours and fill mode written over)."""
    import rerun as rr

    from ..robot import load_robot

    def ghost(kind: str):
        wire = rr.components.FillMode.TransparentFillMajorWireframe  # a translucent body, its edges drawn
        if kind == "box":
            return rr.Boxes3D.from_fields(colors=[GHOST], fill_mode=wire)
        if kind == "cylinder":
            return rr.Cylinders3D.from_fields(colors=[GHOST], fill_mode=wire)
        return rr.Ellipsoids3D.from_fields(colors=[GHOST], fill_mode=wire)  # the URDF's spheres

    for link in load_robot().links:
        for path in tree.get_visual_geometry_paths(link.name):
            rec.log(path, ghost(link.geometry[0]), static=True)


def _validation_table(reports: list) -> str:
    """Markdown: every check of every sample with its figures, failures in bold."""
    lines = ["| sample | check | result | figures |", "|---|---|---|---|"]
    for i, report in enumerate(reports):
        for c in report.checks:
            result = "pass" if c.passed else "**FAIL**"
            lines.append(f"| {i} | {c.name} | {result} | {c.summary} |")
        lines.append(f"| {i} | **all** | {'pass' if report.passed else '**FAIL**'} | |")
    return "\n".join(lines)


def _prompt_document(motions: list[Motion]) -> str:
    """Markdown: the prompt, what it was understood as, and the segments."""
    m = motions[0]
    lines = [f"## {m.text or '(no text)'}", ""]
    for r in m.metadata.get("understanding", []):
        if r.get("kind") is None:
            lines.append(f"- **{r['text']}**: refused, {r.get('why', '')}")
            continue
        mods = ", ".join(
            str(v)
            for v in (r.get("side"), f"{r['count']} times" if r.get("count") else None, r.get("tempo"), r.get("size"))
            if v
        )
        tracks = "; ".join(f"{t['kind']} on {len(t['joints'])} joints" for t in r.get("tracks", []))
        lines.append(
            f"- **{r['text']}**: {r['kind']}"
            + (f" ({mods})" if mods else "")
            + (f", at the same time: {tracks}" if tracks else "")
        )
    for seg in m.metadata.get("segments", []):
        lines.append(f"- segment *{seg['text']}*: {seg['start_frame'] / m.fps:.2f}-{seg['end_frame'] / m.fps:.2f} s")
    if _is_execution(motions):
        shown = "the reference (sample 0, a translucent ghost) over what the robot did in physics (sample 1)"
    else:
        shown = f"{len(motions)} sample{'s' if len(motions) > 1 else ''}"
    lines.append(f"\n{m.duration:.2f} s at {m.fps:g} fps; {shown}")
    return "\n".join(lines)


def _is_execution(motions: list[Motion]) -> bool:
    """Whether the motions are an execution: the reference, then what the robot did (with the
    pelvis physics gave it)."""
    return len(motions) == 2 and "pelvis" in motions[1].metadata


def _log_validation(rec, prefix: str, i: int, motion: Motion, report, root: _Root) -> None:
    import rerun as rr

    level = rr.TextLogLevel.INFO if report.passed else rr.TextLogLevel.WARN
    for check in report.checks:
        rec.log(
            "validation",
            rr.TextLog(
                f"sample {i} {check.name}: {'ok' if check.passed else 'FAIL'} - {check.summary}",
                level=rr.TextLogLevel.INFO if check.passed else rr.TextLogLevel.ERROR,
            ),
            static=True,
        )
    rec.log("validation", rr.TextLog(f"sample {i}: {'PASS' if report.passed else 'FAIL'}", level=level), static=True)
    # centre of mass over time, with the frames where links collide marked
    com = forward_kinematics(motion.positions, root.position, root.rotation)["com"]
    times = rr.TimeColumn(TIMELINE, duration=motion.times)
    rec.send_columns(
        f"{prefix}/com", indexes=[times], columns=rr.Points3D.columns(positions=com).partition([1] * len(com))
    )
    rec.log(f"{prefix}/com", rr.Points3D.from_fields(radii=0.03, colors=[255, 200, 0]), static=True)
    # the support polygon: both soles' outlines under the centre of mass, frame by frame
    soles = _sole_outlines(motion, root)
    rec.send_columns(
        f"{prefix}/support",
        indexes=[times],
        columns=rr.LineStrips3D.columns(strips=soles.reshape(-1, 5, 3)).partition([2] * len(soles)),
    )
    rec.log(f"{prefix}/support", rr.LineStrips3D.from_fields(colors=[255, 200, 0], radii=0.005), static=True)
    kinematic = report.check("kinematic").details
    _mark_on_body(rec, prefix, motion, root, kinematic)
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
        if seat := standing.get("seat"):  # the box the replay put behind a seated motion
            depth, width, top = seat["depth_m"], seat["width_m"], seat["top_m"]
            rec.log(
                f"{prefix}/seat",
                rr.Boxes3D(
                    centers=[[seat["front_x_m"] - depth / 2, root.position[0, 1], top / 2]],
                    half_sizes=[[depth / 2, width / 2, top / 2]],
                    colors=[120, 120, 160],
                    fill_mode="solid",
                ),
                static=True,
            )
        if standing.get("fell"):
            rr.set_time(TIMELINE, duration=float(standing["fell_at_s"]), recording=rec)
            rec.log("validation", rr.TextLog(f"sample {i}: fell on the floating base", level=rr.TextLogLevel.ERROR))


def _mark_on_body(rec, prefix: str, motion: Motion, root: _Root, kinematic: dict) -> None:
    """Red points on the links a kinematic check failed on, at the frames it failed (the colliding
    pair, or the link below the ground), so the failure shows on the body as well as in the log."""
    import rerun as rr

    from ..robot import link_transforms, load_robot

    names = [link.name for link in load_robot().links]
    _, pos = link_transforms(motion.positions, root.position, root.rotation)
    marks: dict[int, list[np.ndarray]] = {}
    for pair, frames in kinematic.get("self_collisions", {}).items():
        for f in frames:
            marks.setdefault(f, []).extend(pos[f, names.index(link)] for link in pair.split("-") if link in names)
    for link, frames in kinematic.get("below_ground", {}).items():
        for f in frames:
            if link in names:
                marks.setdefault(f, []).append(pos[f, names.index(link)])
    for f in sorted(marks):
        rr.set_time(TIMELINE, duration=float(motion.times[f]), recording=rec)
        rec.log(f"{prefix}/failures", rr.Points3D(np.array(marks[f]), radii=0.05, colors=[230, 40, 40]))


def _sole_outlines(motion: Motion, root: _Root) -> np.ndarray:
    """Closed outlines [T, 2 feet, 5, 3] of the soles, the pelvis at ``root``."""
    corners = sole_corners(motion.positions, root.position, root.rotation)
    return np.concatenate([corners, corners[:, :, :1]], axis=2)


def log_motions(
    motions: list[Motion],
    path: str | Path | None = None,
    spawn: bool = False,
    validation: list | None = None,
    name: str = "textmotion",
    play: bool = True,
    fall_time_s: float | None = None,
) -> None:
    """Record motions (several samples of one prompt side by side) to ``path`` and/or a viewer;
    ``play``: the viewer starts playing, looped (else paused at the start). A motion whose
    metadata holds the ``pelvis`` that physics gave it (``textmotion execute``) stands where it
    was, not where grounding would put it. Two motions of an execution (the reference, then what
    the robot did) stand in one place, the reference a translucent ghost over the executed body, with
    their joint tracking error as a series and ``fall_time_s`` a marker."""
    import rerun as rr

    if not motions:
        raise MotionError("nothing to record")
    if spawn and not can_spawn():
        raise MotionError(
            "--rerun-spawn needs a display (and is never done on CI); use --rerun out.rrd and open it later"
        )
    rec = rr.RecordingStream(name)
    grounded = [_executed(m) or ground(m) for m in motions]
    execution = _is_execution(motions)
    # samples side by side; an execution's reference over the body that executed it
    ys = [0.0 if execution else -SPACING * i for i in range(len(motions))]
    roots = [g.root_position + [0.0, y, 0.0] for g, y in zip(grounded, ys, strict=True)]
    blueprint = _blueprint(motions, validation is not None, roots, play)
    if path is not None:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        rec.save(path, default_blueprint=blueprint)
    if spawn:
        rec.spawn(default_blueprint=blueprint)
    rec.log("/", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    rec.log("prompt", rr.TextDocument(_prompt_document(motions), media_type=rr.MediaType.MARKDOWN), static=True)
    if validation:
        rec.log(
            "validation_table",
            rr.TextDocument(_validation_table(validation), media_type=rr.MediaType.MARKDOWN),
            static=True,
        )
    for i, m in enumerate(motions):
        _log_sample(rec, i, m, grounded[i], ys[i], validation[i] if validation else None, ghost=execution and i == 0)
    if execution:
        reference, executed = motions
        n = min(reference.num_frames, executed.num_frames)
        error = np.sqrt(((reference.positions[:n] - executed.positions[:n]) ** 2).mean(1)).astype(np.float64)
        rec.log("execution/tracking_error", rr.SeriesLines(names="joint RMSE (rad)", widths=2.0), static=True)
        rec.send_columns(
            "execution/tracking_error",
            indexes=[rr.TimeColumn(TIMELINE, duration=executed.times[:n])],
            columns=rr.Scalars.columns(scalars=error),
        )
        if fall_time_s is not None:
            rr.set_time(TIMELINE, duration=fall_time_s, recording=rec)
            rec.log("execution/events", rr.TextLog("fell", level=rr.TextLogLevel.WARN))
    rec.flush()
    rec.disconnect()


def _executed(motion: Motion) -> Grounded | None:
    """The pelvis physics gave an executed motion (x, height change, pitch per frame), if any."""
    pelvis = motion.metadata.get("pelvis")
    if pelvis is None:
        return None
    p = np.asarray(pelvis, dtype=np.float64)
    position = np.stack([p[:, 0], np.zeros(len(p)), p[:, 1] + STANDING_PELVIS_HEIGHT], axis=1)
    return Grounded(position, p[:, 2], np.full((len(p), 2), 0.5))


def key_time(motion: Motion) -> float:
    """Seconds into ``motion`` of its pose furthest from the first (summed over the joints): where a
    still picture shows the action rather than the rest pose it starts and ends in."""
    q = motion.positions.astype(np.float64)
    return float(motion.times[int(np.argmax(np.abs(q - q[0]).sum(1)))])


def recording_of(file: str | Path, folder: Path, play: bool = True, fps: float | None = None) -> Path:
    """``file`` itself if it is a recording (.rrd), else a recording of the motion file in
    ``folder`` (resampled to ``fps`` where given)."""
    file = Path(file)
    if not file.exists():
        raise MotionError(f"{file}: no such file")
    if file.suffix == ".rrd":
        return file
    out = folder / f"{file.stem}.rrd"
    motion = Motion.load(file)
    log_motions([motion if fps is None else motion.resample(fps)], path=out, play=play)
    return out


def view(file: str | Path) -> None:
    """Open a motion file (.npz/.csv/.json) or a recording (.rrd) in the Rerun viewer."""
    import subprocess
    import sys
    import tempfile

    if not can_spawn():
        raise MotionError("the viewer needs a display (DISPLAY is not set)")
    with tempfile.TemporaryDirectory() as folder:
        subprocess.run([sys.executable, "-m", "rerun", str(recording_of(file, Path(folder)))], check=False)
