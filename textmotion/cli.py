"""The ``textmotion`` command. Each subcommand parses its options, calls the Python API and
turns known errors into a one-line message and exit code 2 (1 for a failed --strict check)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from .errors import TextMotionError, UnknownActionError
from .extras import require
from .timing import FPS, MAX_DURATION, MAX_TOTAL, MIN_DURATION

if TYPE_CHECKING:
    from .retarget import RetargetReport


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be positive, got {text}")
    return value


def _duration(text: str) -> float | None:
    """Seconds, or None for 'auto' (the model predicts the duration from the text)."""
    if text == "auto":
        return None
    try:
        return _positive(text)
    except argparse.ArgumentTypeError as e:
        raise argparse.ArgumentTypeError(
            f"{e}; give seconds ({MIN_DURATION:g} to {MAX_DURATION:g}) or 'auto'"
        ) from None


def _action_seconds(text: str) -> float:
    """Seconds of one action: ``timing.MIN_DURATION`` to ``MAX_DURATION``."""
    value = _positive(text)
    if not MIN_DURATION <= value <= MAX_DURATION:
        raise argparse.ArgumentTypeError(f"one action lasts {MIN_DURATION:g} to {MAX_DURATION:g} s, got {text}")
    return value


def _at_least(minimum: int):
    """An argparse type: an integer no smaller than ``minimum``."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be at least {minimum}, got {text}")
        return value

    return parse


_count = _at_least(1)
_natural = _at_least(0)


def _seed(text: str) -> int:
    """A random seed: an integer in 0 .. 2**63 - 1 (what torch and numpy take)."""
    value = _natural(text)
    if value >= 2**63:
        raise argparse.ArgumentTypeError(f"must be below 2**63, got {text}")
    return value


def _fps(text: str) -> float:
    from .timing import MAX_FPS, MIN_FPS

    value = _positive(text)
    if not MIN_FPS <= value <= MAX_FPS:
        raise argparse.ArgumentTypeError(f"must be in {MIN_FPS:g}..{MAX_FPS:g} frames per second, got {text}")
    return value


def _scale(text: str) -> float:
    """A finite number >= 0 (noise levels, motor strengths)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (value >= 0 and value < float("inf")):
        raise argparse.ArgumentTypeError(f"must be a finite number >= 0, got {text}")
    return value


def _parents_are_folders(path: Path) -> None:
    """The nearest existing parent of ``path`` is a folder (the rest can be made)."""
    for parent in path.parents:
        if parent.exists():
            if not parent.is_dir():
                raise argparse.ArgumentTypeError(f"{path}: {parent} is a file, not a folder")
            return


def _writable(path: Path) -> Path:
    """``path`` as an output file: not an existing folder, and its parent a folder (or creatable)."""
    if path.is_dir():
        raise argparse.ArgumentTypeError(f"{path} is a folder; name a file")
    _parents_are_folders(path)
    return path


def _suffixed(*suffixes: str, what: str):
    """An argparse type: a writable file name ending in one of ``suffixes``."""

    def parse(text: str) -> Path:
        path = Path(text)
        if path.suffix.lower() not in suffixes:
            raise argparse.ArgumentTypeError(f"{text}: {what}")
        return _writable(path)

    return parse


def _out_path(text: str) -> Path:
    from .motion import FORMATS

    return _suffixed(*FORMATS, what="use a .npz, .csv or .json file name")(text)


_rrd_path = _suffixed(".rrd", what="a Rerun recording's name ends in .rrd")
_image_path = _suffixed(".png", ".jpg", ".jpeg", ".pdf", ".svg", what="use a .png, .jpg, .pdf or .svg file name")
_safetensors_path = _suffixed(".safetensors", what="use a .safetensors file name")


def _folder_out(text: str) -> Path:
    """An output folder: not an existing file."""
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise argparse.ArgumentTypeError(f"{text} is a file; name a folder")
    _parents_are_folders(path)
    return path


def _device(text: str) -> str:
    import re

    if not re.fullmatch(r"cpu|cuda(:\d+)?|mps", text):
        raise argparse.ArgumentTypeError(f"unknown device {text!r}; use cpu, cuda, cuda:N or mps")
    return text


def _motor(text: str) -> tuple[str, float]:
    """JOINT=SCALE for --motor-strength."""
    from .robot import JOINT_NAMES

    name, sep, value = text.partition("=")
    if not sep:
        raise argparse.ArgumentTypeError(f"{text!r}: write JOINT=SCALE, e.g. l_knee_pitch=0.5")
    if name not in JOINT_NAMES:
        raise argparse.ArgumentTypeError(f"unknown joint {name!r}; joints: {', '.join(JOINT_NAMES)}")
    return name, _scale(value)


class _Parser(argparse.ArgumentParser):
    """argparse with its errors on one line (the usage stays with --help)."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message}\n")


# -- foundation commands ------------------------------------------------------------------------


def cmd_data_synth(args: argparse.Namespace) -> int:
    from .synth import write_dataset

    out = write_dataset(
        args.out, args.num, seed=args.seed, workers=args.workers, shard_size=args.shard_size, mode=args.mode
    )
    shards = f" in shards of {args.shard_size}" if args.shard_size else ""
    print(f"wrote {args.num} clips{shards} to {out} (manifest: {out / 'manifest.jsonl'})")
    return 0


def cmd_data_check(args: argparse.Namespace) -> int:
    from .dataset import check_dataset

    report = check_dataset(args.dir)
    for line in report.errors:
        print(f"error: {line}")
    for line in report.out_of_limits:
        print(f"{'error' if args.strict else 'warning'}: {line}")
    print(
        f"{report.clips} clips, {report.frames} frames; {len(report.errors)} errors, "
        f"{len(report.out_of_limits)} clips with values outside the limits"
    )
    return 0 if report.ok(args.strict) else 1


def _print_import(out: Path, reports: list[RetargetReport]) -> None:
    for r in reports:
        print(r.summary())
    print(f"wrote {len(reports)} clips to {out} (manifest: {out / 'manifest.jsonl'})")


def cmd_import_deepmimic(args: argparse.Namespace) -> int:
    from .mocap import import_deepmimic

    out, reports = import_deepmimic(
        args.files, args.out, text=args.text, fps=args.fps, shard_size=args.shard_size, mode=args.mode
    )
    _print_import(out, reports)
    return 0


def _name_map(path: Path, what: str) -> dict[str, str]:
    """A JSON object of names to names (a joint map, a bone map), or one line saying what is wrong."""
    try:
        mapping = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise TextMotionError(f"{path}: cannot read the {what}: {e}") from None
    if not isinstance(mapping, dict) or not all(isinstance(k, str) and isinstance(v, str) for k, v in mapping.items()):
        raise TextMotionError(f"{path}: a {what} is a JSON object of names to names")
    return mapping


def cmd_import_bvh(args: argparse.Namespace) -> int:
    from .mocap import import_bvh, read_captions

    out, reports = import_bvh(
        args.files,
        args.out,
        text=args.text,
        captions=read_captions(args.captions) if args.captions else None,
        bone_map=_name_map(args.bone_map, "bone map (role -> bone)") if args.bone_map else None,
        fps=args.fps,
        shard_size=args.shard_size,
        mode=args.mode,
    )
    _print_import(out, reports)
    return 0


def cmd_import_csv(args: argparse.Namespace) -> int:
    from .mocap import import_csv

    joint_map = _name_map(args.joint_map, "joint map (their joint -> ours)") if args.joint_map else None
    out, reports = import_csv(
        args.files, args.out, joint_map, args.text, fps=args.fps, shard_size=args.shard_size, mode=args.mode
    )
    _print_import(out, reports)
    return 0


def _data_parser(sub) -> None:
    """The parser of `data synth`, `data check` and the importers (`data import-bvh`, `-deepmimic`, `-csv`)."""
    data = sub.add_parser("data", help="make, import and check datasets").add_subparsers(
        dest="data_command", required=True, metavar="ACTION"
    )

    p = data.add_parser("synth", help="write a scripted-synthetic dataset")
    p.add_argument("--num", type=_count, default=20000)
    p.add_argument("--seed", type=_seed, default=0)
    p.add_argument("--workers", type=_count, default=None, help="processes (default: all cores)")
    _add_dataset_out(p)
    p.set_defaults(func=cmd_data_synth)

    p = data.add_parser("check", help="read a dataset folder and report every problem")
    p.add_argument("dir", type=Path)
    p.add_argument("--strict", action="store_true", help="values outside the limits are errors")
    p.set_defaults(func=cmd_data_check)

    p = data.add_parser("import-bvh", help="retarget BVH motion capture of any human skeleton into a dataset")
    p.add_argument("files", type=Path, nargs="+", metavar="FILE_OR_DIR", help=".bvh files, or folders of them")
    caption = p.add_mutually_exclusive_group()
    caption.add_argument("--text", help="caption for every clip (default: the file name's words)")
    caption.add_argument("--captions", type=Path, help="CSV of file,text rows: each clip's caption")
    p.add_argument("--bone-map", type=Path, help="JSON object: role (l_thigh, l_forearm, head, ...) -> bone name")
    p.add_argument("--fps", type=_fps, default=FPS)
    _add_dataset_out(p)
    p.set_defaults(func=cmd_import_bvh)

    p = data.add_parser("import-deepmimic", help="retarget DeepMimic motion files into a dataset")
    p.add_argument("files", type=Path, nargs="+")
    p.add_argument("--text", help="caption for every clip (default: from the file name, e.g. 'walk like a person')")
    p.add_argument("--fps", type=_fps, default=FPS)
    _add_dataset_out(p)
    p.set_defaults(func=cmd_import_deepmimic)

    p = data.add_parser("import-csv", help="import CSV clips (time column + joints) into a dataset")
    p.add_argument("files", type=Path, nargs="+")
    p.add_argument("--text", required=True, help="caption for the clips")
    p.add_argument("--joint-map", type=Path, help="JSON object: their joint name -> ours")
    p.add_argument("--fps", type=_fps, default=FPS)
    _add_dataset_out(p)
    p.set_defaults(func=cmd_import_csv)


def cmd_script(args: argparse.Namespace) -> int:
    from . import script

    _fresh(args, args.out)
    motion, report = script.render(script.load(args.file), fps=args.fps, text=args.text or "")
    motion.save(args.out)
    print(f"wrote {args.out}: {motion.num_frames} frames at {motion.fps:g} fps ({motion.duration:.2f} s)")
    print(report.summary())
    _after_motion(args, [motion])
    return 0


def _script_parser(sub) -> None:
    """The parser of `script`."""
    p = sub.add_parser("script", help="render an action script (JSON) into a motion")
    _add_overwrite(p)
    p.add_argument("file", type=Path)
    p.add_argument("--out", type=_out_path, required=True)
    p.add_argument("--fps", type=_fps, default=FPS)
    p.add_argument("--text", help="text stored with the motion")
    _add_viz(p)
    p.set_defaults(func=cmd_script)


def cmd_plot(args: argparse.Namespace) -> int:
    from .motion import Motion
    from .viz.plot import plot_filmstrip, plot_motion

    out = args.out or Path(args.file).with_suffix(".png")
    _fresh(args, out)
    motion = Motion.load(args.file)
    if args.filmstrip:
        plot_filmstrip(motion, out)
    else:
        plot_motion(motion, out)
    print(f"wrote {out}")
    return 0


def _plot_parser(sub) -> None:
    """The parser of `plot`."""
    p = sub.add_parser("plot", help="plot a motion file's joint curves to a PNG")
    _add_overwrite(p)
    p.add_argument("file", type=Path)
    p.add_argument("--out", type=_image_path, help="image file (.png, .jpg, .pdf, .svg; default: FILE with .png)")
    p.add_argument("--filmstrip", action="store_true", help="draw the robot at six instants instead of joint curves")
    p.set_defaults(func=cmd_plot)


def cmd_eval(args: argparse.Namespace) -> int:
    from .evaluation import evaluate, to_markdown

    result = evaluate(
        args.model,
        args.data,
        args.out,
        per_kind=args.per_kind,
        seed=args.seed,
        steps=args.steps,
        guidance=args.guidance,
        sampler=args.sampler,
        candidates=args.candidates,
        evaluator_path=args.evaluator,
    )
    print(to_markdown(result))
    print(f"wrote {args.out / 'results.md'} and {args.out / 'results.json'}")
    return 0


def _eval_parser(sub) -> None:
    """The parser of `eval`."""
    p = sub.add_parser("eval", help="score a model on a dataset's held-out captions")
    p.add_argument("--data", type=Path, required=True)
    p.add_argument("--out", type=_folder_out, default=Path("runs/eval"), help="results folder (default runs/eval)")
    p.add_argument("--per-kind", type=_count, default=20)
    p.add_argument("--seed", type=_seed, default=0)
    _add_sampling(p)
    p.add_argument("--evaluator", type=Path, help="a trained evaluator to reuse (default: train one into --out)")
    p.set_defaults(func=cmd_eval)


def cmd_validate(args: argparse.Namespace) -> int:
    require("sim", "validate", "pybullet")
    if args.execute:
        _require_walk("validate --execute")
    from .motion import Motion
    from .sim.report import format_report, write_json
    from .sim.validate import validate

    motions = [Motion.load(f) for f in args.files]
    standing = {"auto": None, "on": True, "off": False}[args.standing]
    reports = []
    for path, motion in zip(args.files, motions, strict=False):
        report = validate(motion, standing=standing, executed=args.execute)
        reports.append(report)
        print(format_report(report, title=str(path)))
    if args.json:
        write_json(reports, args.json)
        print(f"wrote {args.json}")
    if args.gui:
        from .sim.validate import replay_gui

        for motion in motions:
            replay_gui(motion)
    _after_motion(args, motions, validation=reports)
    return 1 if args.strict and not all(r.passed for r in reports) else 0


def _validate_parser(sub) -> None:
    """The parser of `validate`."""
    p = sub.add_parser("validate", help="check motions in PyBullet: limits, self-collision, ground, torque, balance")
    p.add_argument("files", type=Path, nargs="+")
    p.add_argument("--json", type=Path, help="write the machine-readable report here")
    p.add_argument("--strict", action="store_true", help="exit 1 when any check fails")
    p.add_argument(
        "--standing",
        choices=["auto", "on", "off"],
        default="auto",
        help="floating-base balance check (auto: skipped for locomotion)",
    )
    p.add_argument(
        "--execute",
        action="store_true",
        help="also execute it with the tracker in the sagittal plane (a fall fails the check; needs [walk])",
    )
    p.add_argument("--gui", action="store_true", help="replay in the PyBullet GUI (needs a display)")
    _add_viz(p, validate=False)
    p.set_defaults(func=cmd_validate)


def cmd_view(args: argparse.Namespace) -> int:
    require("viz", "the Rerun viewer", "rerun")
    from .viz.rerun import recording_of, view

    if args.screenshot is None:
        view(args.file)
        return 0
    import tempfile

    require("viz", "a screenshot of the viewer", "websockets")
    from .viz.screenshot import SCREENSHOT_FPS, screenshot

    _fresh(args, args.screenshot)
    at = args.time
    if at is None and args.file.suffix != ".rrd":
        from .motion import Motion
        from .viz.rerun import key_time

        at = key_time(Motion.load(args.file))
    with tempfile.TemporaryDirectory() as folder:
        # a motion file is recorded at the screenshot's rate, so that few steps of the cursor reach
        # ``at``; a recording opens as it was saved: playing
        recording = recording_of(args.file, Path(folder), play=False, fps=SCREENSHOT_FPS)
        saved = recording == args.file
        out = screenshot(recording, args.screenshot, at=at, fps=SCREENSHOT_FPS, playing=saved)
    print(f"wrote {out}")
    return 0


def _view_parser(sub) -> None:
    """The parser of `view`."""
    p = sub.add_parser("view", help="open a motion file or .rrd recording in the Rerun viewer, or save a screenshot")
    _add_overwrite(p)
    p.add_argument("file", type=Path)
    p.add_argument(
        "--screenshot",
        type=_suffixed(".png", what="a screenshot is a .png file"),
        help="render the viewer headless (Rerun's web viewer in Chromium) and save it here",
    )
    p.add_argument(
        "--time",
        type=_scale,
        help="seconds into the motion the screenshot shows (default for a motion file: its furthest pose from the "
        "first, where the action is; a recording plays as it opens and is taken paused where it happens to be)",
    )
    p.set_defaults(func=cmd_view)


def cmd_serve(args: argparse.Namespace) -> int:
    require("serve", "the server", "fastapi", "uvicorn")
    from .server import serve

    if args.host not in ("127.0.0.1", "localhost", "::1"):
        print(f"warning: serving on {args.host}: any machine that reaches it can use the model", file=sys.stderr)
    limits = {k: v for k, v in (("max_body_bytes", args.max_body), ("queue_timeout_s", args.queue_timeout)) if v}
    serve(args.model, args.host, args.port, **limits)
    return 0


def _port(text: str) -> int:
    value = _count(text)
    if value > 65535:
        raise argparse.ArgumentTypeError(f"a port is 1 to 65535, got {text}")
    return value


def _serve_parser(sub) -> None:
    """The parser of `serve` (its limits' defaults are the server's: ``server.MAX_BODY_BYTES``, ...)."""
    p = sub.add_parser("serve", help="a local HTTP server: POST /generate, POST /explain, GET /health")
    p.add_argument("--host", default="127.0.0.1", help="address to bind (default: this machine only)")
    p.add_argument("--port", type=_port, default=8000)
    _add_model(p)
    p.add_argument("--max-body", type=_count, help="largest request body, bytes (default 65536)")
    p.add_argument("--queue-timeout", type=_positive, help="seconds a request may wait, then 503 (default 30)")
    p.set_defaults(func=cmd_serve)


def _reference(path: Path | None):
    from .motion import Motion

    return Motion.load(path) if path else None


def _require_walk(what: str = "the walking policy") -> None:
    require("walk", what, "gymnasium", "stable_baselines3", "pybullet")


def cmd_walk_train(args: argparse.Namespace) -> int:
    _require_walk()
    from .api import TextMotionModel
    from .sim.walk_ppo import train_walk

    # the shipped model's own walks are trained on beside the synthetic ones
    generate = TextMotionModel().generate if args.model_walks and args.reference is None else None
    out = train_walk(
        args.out,
        timesteps=args.timesteps,
        n_envs=args.n_envs,
        reference=_reference(args.reference),
        randomize=not args.no_randomize,
        seed=args.seed,
        init=args.init,
        generate=generate,
        num_model_walks=args.model_walks,
        validate_every=args.validate_every,
        validation_episodes=args.validation_episodes,
    )
    print(
        f"policy written to {out / 'policy.zip'} (normalisation: {out / 'vecnormalize.json'}; "
        f"TensorBoard: {out / 'tb'}); "
        f"fewest validation falls: {out / 'best'}"
    )
    return 0


def _print_walk(result: dict) -> None:
    print(
        f"episodes {result['episodes']}: falls {result['falls']} ({100 * result['fall_rate']:.0f}%), "
        f"distance {result['mean_distance_m']:.2f} m, speed {result['mean_speed_mps']:.2f} m/s, "
        f"tracking RMSE {result['tracking_rmse_rad']:.3f} rad"
    )


def cmd_walk_run(args: argparse.Namespace) -> int:
    _require_walk()
    from .sim.walk_env import WalkTrackEnv
    from .sim.walk_ppo import load_policy, rollout

    _fresh(args, args.out)
    policy = load_policy(args.policy)
    env = WalkTrackEnv(
        _reference(args.reference), episode_seconds=args.seconds, render_mode="human" if args.gui else None
    )
    try:
        run = rollout(policy, env, args.seconds, seed=args.seed)
    finally:
        env.close()
    print(
        f"walked {run['distance_m']:.2f} m in {run['seconds']:.1f} s ({run['speed_mps']:.2f} m/s), "
        f"{'fell' if run['fell'] else 'no fall'}, tracking RMSE {run['tracking_rmse_rad']:.3f} rad"
    )
    if args.out:
        run["motion"].save(args.out)
        print(f"wrote the executed joint angles to {args.out}")
    _after_motion(args, [run["motion"]])
    return 0


def cmd_walk_eval(args: argparse.Namespace) -> int:
    from . import atomic

    _require_walk()
    from .sim.walk_ppo import evaluate_walk, load_policy

    faults = dict(args.motor_strength or [])
    result = evaluate_walk(
        load_policy(args.policy),
        episodes=args.episodes,
        seconds=args.seconds,
        randomize=args.randomize,
        reference=_reference(args.reference),
        obs_noise=args.obs_noise,
        motor_strength=faults,
        seed=args.seed,
    )
    _print_walk(result)
    if args.json:
        atomic.write_json(args.json, result)
        print(f"wrote {args.json}")
    return 0


def _walk_parser(sub) -> None:
    """The parser of `walk train`, `walk run`, `walk eval`."""
    walk = sub.add_parser("walk", help="the PPO walking policy: train, run, evaluate").add_subparsers(
        dest="walk_command", required=True, metavar="ACTION"
    )
    p = walk.add_parser("train", help="train a tracking policy with PPO")
    p.add_argument(
        "--timesteps", type=_count, default=2_200_000, help="environment steps (default: the shipped recipe's)"
    )
    p.add_argument("--n-envs", type=_count, help="environment processes (SubprocVecEnv; default: one per core)")
    p.add_argument("--out", type=_folder_out, default=Path("runs/walk"))
    p.add_argument(
        "--reference", type=Path, help="a walking motion file (default: synthetic and diffusion-model walks)"
    )
    p.add_argument(
        "--model-walks",
        type=_natural,
        default=32,
        help="walks sampled from the default diffusion model "
        "to train on beside the synthetic ones (default 32; 0: none)",
    )
    p.add_argument("--validate-every", type=_count, default=200_000, help="environment steps between validations")
    p.add_argument("--validation-episodes", type=_count, default=10, help="randomised episodes per validation")
    p.add_argument("--no-randomize", action="store_true", help="train without domain randomisation")
    p.add_argument(
        "--init", type=Path, metavar="POLICY", help="go on training this policy (folder or .zip) for --timesteps more"
    )
    p.add_argument("--seed", type=_seed, default=0)
    p.set_defaults(func=cmd_walk_train)

    for name, helptext in (("run", "run the policy once and report"), ("eval", "evaluate the policy over episodes")):
        p = walk.add_parser(name, help=helptext)
        p.add_argument("--policy", type=Path, help="policy.zip or its folder (default: the shipped policy)")
        p.add_argument("--reference", type=Path, help="a walking motion file to track")
        p.add_argument("--seconds", type=_positive, default=20.0)
        p.add_argument("--seed", type=_seed, default=0)
        if name == "run":
            _add_overwrite(p)
            p.add_argument("--gui", action="store_true", help="show PyBullet's GUI (needs a display)")
            p.add_argument("--out", type=_out_path, help="save the executed joint angles")
            _add_viz(p, validate=False)
            p.set_defaults(func=cmd_walk_run)
        else:
            p.add_argument("--episodes", type=_count, default=20)
            p.add_argument("--randomize", action="store_true", help="domain randomisation on")
            p.add_argument("--obs-noise", type=_scale, default=0.0, help="observation noise (std)")
            p.add_argument(
                "--motor-strength",
                type=_motor,
                nargs="*",
                metavar="JOINT=SCALE",
                help="weaken motors, e.g. l_knee_pitch=0.5",
            )
            p.add_argument("--json", type=Path)
            p.set_defaults(func=cmd_walk_eval)


def cmd_track_train(args: argparse.Namespace) -> int:
    _require_walk("the tracking policy")
    from .api import TextMotionModel
    from .sim.ppo import policy_files
    from .sim.track_ppo import check_run, references, train_tracker, validation_clips

    check_run(args.out, args.resume)  # before the samples are drawn
    if args.init is not None:
        policy_files(args.init)
    # the shipped model's own samples of every kind are trained on (the same ones when resumed)
    generate = None if args.no_model_samples else TextMotionModel().generate
    clips = references(generate=generate)
    out = train_tracker(
        args.out,
        timesteps=args.timesteps,
        n_envs=args.n_envs,
        clips=clips,
        randomize=not args.no_randomize,
        seed=args.seed,
        resume=args.resume,
        validate_every=args.validate_every,
        held_out=validation_clips(generate),
        init=args.init,
    )
    print(f"wrote {out}/policy.zip (best validated: {out}/best/policy.zip)")
    return 0


def cmd_execute(args: argparse.Namespace) -> int:
    _require_walk("execute")
    from . import atomic
    from .motion import Motion
    from .sim.track_ppo import default_tracker, execute, load_tracker

    _fresh(args, args.out, args.json)
    motion = Motion.load(args.file)
    policy = load_tracker(args.policy) if args.policy else default_tracker()
    result = execute(motion, policy, randomize=args.randomize, seed=args.seed)
    print(f"executed by {result.executed_by}")
    fell = f"fell at {result.fall_time_s:.2f} s" if result.fell else "stood to the end"
    print(
        f"{args.file}: executed {result.reference_s:.2f} s and 1 s of standing: {fell}; tracking RMSE "
        f"{result.tracking_rmse_rad:.3f} rad, pelvis error {result.pelvis_error_m:.3f} m"
    )
    if result.cause:
        print(f"  {result.cause}")
    if args.out:
        result.motion.save(args.out)
        print(f"wrote {args.out}: what the robot did")
    if args.json:
        atomic.write_json(args.json, result.to_dict())
    if args.rerun or args.rerun_spawn:
        require("viz", "a Rerun recording", "rerun")
        from .viz.rerun import log_motions

        motions = [result.reference, result.motion]
        log_motions(motions, path=args.rerun, spawn=args.rerun_spawn, fall_time_s=result.fall_time_s)
    return 1 if args.strict and result.fell else 0


def _track_parser(sub) -> None:
    """The parsers of `track train` and `execute`."""
    track = sub.add_parser("track", help="the PPO tracking policy that executes any motion").add_subparsers(
        dest="track_command", required=True, metavar="ACTION"
    )
    p = track.add_parser("train", help="train the tracking policy with PPO (resumable)")
    p.add_argument("--timesteps", type=_count, default=4_000_000, help="environment steps of the whole run")
    p.add_argument("--n-envs", type=_count, help="environment processes (default: one per core)")
    p.add_argument("--out", type=_folder_out, default=Path("runs/track"))
    p.add_argument("--resume", action="store_true", help="go on from the run's last checkpoint")
    p.add_argument(
        "--init",
        type=Path,
        help="go on training a saved policy in a new run (a run folder or its policy.zip; "
        "--timesteps counts its steps too)",
    )
    p.add_argument("--no-model-samples", action="store_true", help="train on the synthetic library only")
    p.add_argument("--validate-every", type=_count, default=250_000, help="environment steps between validations")
    p.add_argument("--no-randomize", action="store_true", help="train without domain randomisation")
    p.add_argument("--seed", type=_seed, default=0)
    p.set_defaults(func=cmd_track_train)

    p = sub.add_parser("execute", help="execute a motion in physics with the tracking policy and report")
    _add_overwrite(p)
    p.add_argument("file", type=Path)
    p.add_argument("--out", type=_out_path, help="save what the robot did (joint angles; the pelvis in metadata)")
    p.add_argument("--json", type=Path, help="write the report as JSON")
    p.add_argument("--policy", type=Path, help="policy.zip or its folder (default: the shipped policy)")
    p.add_argument("--randomize", action="store_true", help="randomised dynamics")
    p.add_argument("--seed", type=_seed, default=0)
    p.add_argument("--strict", action="store_true", help="exit 1 when the robot fell")
    _add_viz(p, validate=False)
    p.set_defaults(func=cmd_execute)


SLUG_CHARS = 60  # at 4 bytes a character and with "_N.npz", a name stays under the usual 255 bytes


def _slug(text: str) -> str:
    words = "".join(c if c.isalnum() else " " for c in text.lower()).split()
    return "_".join(words[:6])[:SLUG_CHARS].rstrip("_") or "motion"


def _print_understanding(readings: list) -> None:
    for r in readings:
        print(f"understood {r.describe()}")


def _print_timing(meta: dict) -> None:
    """What ``sample`` says of the prompt's timing: ignored words, segments, predicted or held lengths."""
    if meta["ignored"]:
        words = ", ".join(repr(w) for w in meta["ignored"])
        print(f"warning: not understood, so not in the motion: {words}", file=sys.stderr)
    if "lengthened" in meta:
        print(f"note: {meta['lengthened']}")
    if "length_overridden" in meta:
        print(f"note: the duration asked here is used, not the {meta['length_overridden']} the words say")
    if "segments" in meta:  # "raise your arm, then step forward"
        for seg in meta["segments"]:
            held = f", the last {seg['held_s']:.2f} s holding its final pose" if seg["held_s"] > 0 else ""
            print(
                f"segment {seg['text']!r}: {seg['duration_s']:.1f} s "
                f"(frames {seg['start_frame']}-{seg['end_frame']}){held}"
            )
        return
    if meta["duration_predicted"]:
        print(f"duration: {meta['duration_s']:.2f} s (predicted from the text)")
    elif any(r.get("seconds") for r in meta["understanding"]) and "length_overridden" not in meta:
        print(f"duration: {meta['duration_s']:.2f} s (as the words ask)")
    if meta["held_s"] > 0:
        print(
            f"the words name a count: {meta['duration_s'] - meta['held_s']:.2f} s of motion, "
            f"then the last pose held for {meta['held_s']:.2f} s"
        )


def _print_sample(m, path: Path) -> None:
    """One saved sample: where it went, the projection, balance, what it fails and its execution."""
    from .balance import BalanceReport

    proj = m.metadata["projection"]
    change = (
        "no change"
        if proj["frames_changed"] == 0
        else f"changed {100 * proj['share_changed']:.1f}% of frames, max {proj['max_change_rad']:.3f} rad"
    )
    print(f'{path}: "{m.text}" {m.num_frames} frames at {m.fps:g} fps ({m.duration:.2f} s); projection {change}')
    if "balance" in m.metadata:
        print(f"  {BalanceReport(**m.metadata['balance']).summary()}")
    if failed := m.metadata["checks"]["failed"]:
        print(f"  warning: the best of {m.metadata['checks']['candidates']} draws still fails: {'; '.join(failed)}")
    if run := m.metadata.get("execution"):
        done = f"fell at {run['fall_time_s']:.2f} s" if run["fell"] else "stood to the end"
        print(f"  executed by {run['executed_by']}: {done}, tracking RMSE {run['tracking_rmse_rad']:.3f} rad")
        if run.get("cause"):
            print(f"  {run['cause']}")


def cmd_sample(args: argparse.Namespace) -> int:
    from .api import TextMotionModel

    out = args.out or Path(f"{_slug(args.text)}.npz")
    n = args.num_samples
    paths = [out] if n == 1 else [out.with_name(f"{out.stem}_{i}{out.suffix}") for i in range(n)]
    _fresh(args, *paths)
    if args.execute:
        _require_walk("sample --execute")
    # one command, one prompt: tracing the UNet would cost more than its few passes save
    model = TextMotionModel(args.model, args.text_encoder, jit=False)
    plan = model.plan(args.text)  # read once: printed, then drawn from
    _print_understanding(plan.readings)
    motions = model.generate(
        plan,
        duration=args.duration,
        durations=args.durations,
        num_samples=args.num_samples,
        seed=args.seed,
        fps=args.fps,
        guidance=args.guidance,
        steps=args.steps,
        sampler=args.sampler,
        allow_unknown=args.force,
        balance=not args.no_balance,
        physics=not args.no_physics,
        candidates=args.candidates,
        execute=args.execute,
    )
    _print_timing(motions[0].metadata)
    for m, path in zip(motions, paths, strict=True):
        m.save(path)
        _print_sample(m, path)
    _after_motion(args, motions)
    return 0


def _sample_parser(sub) -> None:
    """The parser of `sample`."""
    p = sub.add_parser("sample", help="generate motions from text")
    _add_overwrite(p)
    p.add_argument("text")
    p.add_argument(
        "--duration",
        type=_duration,
        default=None,
        help=f"seconds (one action: {MIN_DURATION:g} to {MAX_DURATION:g}; a multi-part prompt: the total, "
        f"shared among its segments, at most {MAX_TOTAL:g}); "
        "default or 'auto': as long as the text's motions last in the data",
    )
    p.add_argument(
        "--durations",
        type=_positive,
        nargs="+",
        help="seconds per segment of a multi-part prompt (default: predicted per segment)",
    )
    p.add_argument(
        "--force",
        action="store_true",
        help="generate even when the prompt names no known action or one this body cannot do",
    )
    p.add_argument(
        "--no-balance",
        action="store_true",
        help="leave out the balance projection (the centre of mass kept over the feet, after the joint limits)",
    )
    p.add_argument(
        "--no-physics",
        action="store_true",
        help="choose among the draws by their words only, not also by the standing replay in PyBullet",
    )
    p.add_argument("--num-samples", type=_count, default=1)
    p.add_argument("--seed", type=_seed)
    _add_sampling(p)
    p.add_argument("--fps", type=_fps, default=FPS)
    p.add_argument(
        "--out", type=_out_path, help="motion file (default: the prompt's words .npz); N samples add _0.._N-1"
    )
    p.add_argument("--text-encoder", type=Path, help="a local sentence-transformers model folder")
    p.add_argument(
        "--execute",
        action="store_true",
        help="execute each motion with the tracking policy in physics and report; an action's draws are "
        "chosen by that execution (a draw the tracker falls with is passed over)",
    )
    _add_viz(p)
    p.set_defaults(func=cmd_sample)


def cmd_export(args: argparse.Namespace) -> int:
    from .export.mujoco import MODEL_FILE, TRAJECTORY_FILE
    from .motion import Motion

    _fresh(args, *([args.out] if args.format == "bvh" else [args.out / MODEL_FILE, args.out / TRAJECTORY_FILE]))
    motion = Motion.load(args.file)
    if args.format == "bvh":
        from .export.bvh import write_bvh

        if args.out.suffix.lower() != ".bvh":
            raise TextMotionError(f"--out {args.out}: a BVH file name ends in .bvh")
        print(f"wrote {write_bvh(motion, args.out)}: {motion.num_frames} frames, Y-up, centimetres")
    else:
        from .export.mujoco import export_mujoco

        if args.out.exists() and not args.out.is_dir():
            raise TextMotionError(f"--out {args.out} is a file; MuJoCo export writes a folder")
        model, trajectory = export_mujoco(motion, args.out)
        print(f"wrote {model} and {trajectory} (qpos [{motion.num_frames}, 21])")
    return 0


def _export_parser(sub) -> None:
    """The parser of `export`."""
    p = sub.add_parser("export", help="write a motion for other tools: BVH (Blender) or MuJoCo (MJCF + qpos)")
    _add_overwrite(p)
    p.add_argument("file", type=Path)
    p.add_argument("--format", choices=["bvh", "mujoco"], required=True)
    p.add_argument(
        "--out", type=lambda t: _writable(Path(t)), required=True, help="a .bvh file, or a folder for mujoco"
    )
    p.set_defaults(func=cmd_export)


def cmd_explain(args: argparse.Namespace) -> int:
    from .api import TextMotionModel

    readings = TextMotionModel(args.model, args.text_encoder).interpret(args.text)
    if args.json:
        print(json.dumps([r.to_dict() for r in readings], indent=2))
    else:
        _print_understanding(readings)
    return 3 if any(r.refused for r in readings) else 0


def _explain_parser(sub) -> None:
    """The parser of `explain`."""
    p = sub.add_parser(
        "explain",
        help="print what a prompt is understood as: segments, kind, side, count, tempo, "
        "size, or the refusal and why (exit 3 when refused)",
    )
    p.add_argument("text")
    p.add_argument("--json", action="store_true", help="print the understanding as JSON")
    _add_model(p)
    p.add_argument("--text-encoder", type=Path, help="a local sentence-transformers model folder")
    p.set_defaults(func=cmd_explain)


def cmd_understanding_fit(args: argparse.Namespace) -> int:
    from .text import TextEncoder, file_sha256
    from .understanding.classifier import FitConfig, fit

    _fresh(args, args.out)
    encoder = TextEncoder(args.text_encoder)
    model, report = fit(encoder, FitConfig(seed=args.seed))
    model.save(args.out, {"encoder": encoder.info.to_dict(), "report": report})
    for part in ("train", "heldout"):
        r = report[part]
        print(
            f"{part}: kind accuracy {100 * r['kind_accuracy']:.1f}% of {r['positives']} action prompts, "
            f"{100 * r['positives_refused']:.2f}% of them refused; {100 * r['negatives_refused']:.1f}% of "
            f"{r['negatives']} prompts to refuse refused"
        )
    print(f"wrote {args.out} (sha256 {file_sha256(Path(args.out))}: the pin of a shipped one)")
    return 0


def _understanding_parser(sub) -> None:
    """The parser of `understanding fit`."""
    understanding = sub.add_parser("understanding", help="the prompt classifier (kinds and refusals)").add_subparsers(
        dest="understanding_command", required=True, metavar="ACTION"
    )
    p = understanding.add_parser(
        "fit",
        help="train the classifier on the synthetic library's templates and the "
        "refusal phrasings; prints held-out figures",
    )
    p.add_argument("--out", type=_safetensors_path, required=True, help="the classifier file (.safetensors)")
    p.add_argument("--seed", type=_seed, default=0)
    p.add_argument("--text-encoder", type=Path, help="a local sentence-transformers model folder")
    _add_overwrite(p)
    p.set_defaults(func=cmd_understanding_fit)


def cmd_edit(args: argparse.Namespace) -> int:
    from .api import TextMotionModel
    from .motion import Motion

    if args.keep and args.end:
        raise TextMotionError(
            "--keep and --end do not go together: --keep edits FILE in place, --end in-betweens after it"
        )
    _fresh(args, args.out)
    model = TextMotionModel(args.model, jit=False)  # one edit: see cmd_sample
    motion = Motion.load(args.file)
    options = {"guidance": args.guidance, "steps": args.steps, "sampler": args.sampler, "candidates": args.candidates}
    if args.keep:
        out = model.edit(motion, args.text, keep=args.keep, seed=args.seed, **options)
        print(f'kept {", ".join(args.keep)} of {args.file}; generated the rest for "{args.text}"')
    else:  # in-betweening from the motion's last pose to the end pose
        end = Motion.load(args.end).positions[0] if args.end else None
        out = model.inbetween(
            args.text, args.duration, start=motion.positions[-1], end=end, seed=args.seed, fps=motion.fps, **options
        )
        print(f"in-between from the last pose of {args.file}" + (f" to the first of {args.end}" if args.end else ""))
    out.save(args.out)
    proj = out.metadata["projection"]
    print(
        f"wrote {args.out}: {out.num_frames} frames ({out.duration:.2f} s); projection changed "
        f"{100 * proj['share_changed']:.1f}% of frames"
    )
    _after_motion(args, [out])
    return 0


def _edit_parser(sub) -> None:
    """The parser of `edit`."""
    p = sub.add_parser("edit", help="edit a motion: keep body parts (--keep) or continue it to an end pose")
    _add_overwrite(p)
    p.add_argument("file", type=Path)
    p.add_argument("text")
    p.add_argument("--keep", nargs="+", help="body parts kept: arms, left_arm, right_arm, legs, waist, head, or joints")
    p.add_argument("--end", type=Path, help="without --keep: in-between from FILE's last pose to this file's first")
    p.add_argument(
        "--duration",
        type=_action_seconds,
        default=3.0,
        help=f"in-between length (s, {MIN_DURATION:g} to {MAX_DURATION:g})",
    )
    p.add_argument("--out", type=_out_path, required=True)
    p.add_argument("--seed", type=_seed)
    _add_sampling(p)
    _add_viz(p)
    p.set_defaults(func=cmd_edit)


def cmd_train(args: argparse.Namespace) -> int:
    from .api import default_model_path
    from .training import TrainConfig, refit_heads, train

    init = None
    if args.init:
        init = default_model_path() if args.init == "default" else Path(args.init)
    if args.heads_only:
        if init is None:
            raise TextMotionError("--heads-only fits the heads of a trained model: give it with --init")
        out = refit_heads(init, args.data, args.out, args.text_encoder, overwrite=args.overwrite)
    else:
        if args.config:
            config = TrainConfig.from_toml(args.config)
        elif args.resume and (args.out / "train_state.safetensors").exists():
            config = TrainConfig.from_run(args.out)  # the run's own recipe: a default one would not fit its weights
        else:
            config = TrainConfig()
        if args.steps:
            config.steps = args.steps
        if args.seed is not None:
            config.seed = args.seed
        if args.mix is not None and len(args.mix) != len(args.data):
            raise TextMotionError(f"--mix needs one share per --data ({len(args.data)}), got {len(args.mix)}")
        out = train(
            args.data,
            args.out,
            config,
            resume=args.resume,
            init=init,
            text_encoder=args.text_encoder,
            device=args.device,
            mix=args.mix,
            overwrite=args.overwrite,
        )
    print(f"model written to {out / 'model.safetensors'} (config: {out / 'config.json'})")
    return 0


def _train_parser(sub) -> None:
    """The parser of `train`."""
    p = sub.add_parser("train", help="train (or fine-tune) the diffusion model on datasets")
    p.add_argument("--data", type=Path, action="append", required=True, help="dataset folder (repeat to mix)")
    p.add_argument(
        "--mix",
        type=float,
        nargs="+",
        metavar="SHARE",
        help="how often each --data is drawn, in order (default: by clip count)",
    )
    p.add_argument("--out", type=_folder_out, required=True, help="run folder, e.g. runs/NAME")
    p.add_argument("--config", type=Path, help="a train/<name>.toml recipe")
    run = p.add_mutually_exclusive_group()
    run.add_argument("--resume", action="store_true", help="continue from the run folder's last checkpoint")
    run.add_argument("--overwrite", action="store_true", help="replace the run already in --out")
    p.add_argument("--init", help="start from a model: 'default' (the shipped one) or a checkpoint path")
    p.add_argument(
        "--heads-only",
        action="store_true",
        help="no training steps: fit the duration and counted heads of the --init model on --data again",
    )
    p.add_argument("--steps", type=_count, help="override the recipe's number of steps")
    p.add_argument("--seed", type=_seed)
    p.add_argument("--text-encoder", type=Path, help="a local sentence-transformers model folder")
    p.add_argument("--device", type=_device, help="cpu, cuda, cuda:N or mps (default: cuda when present)")
    p.set_defaults(func=cmd_train)


def cmd_distill(args: argparse.Namespace) -> int:
    from .api import resolve_model
    from .distill import DistillConfig, distill

    config = DistillConfig(student_steps=args.student_steps)
    if args.steps:
        config.steps = args.steps
    if args.seed is not None:
        config.seed = args.seed
    out = distill(
        resolve_model(args.model)[0], args.data, args.out, config, resume=args.resume, overwrite=args.overwrite
    )
    print(f"student written to {out / 'model.safetensors'}: sample with --model {out}")
    return 0


def _distill_parser(sub) -> None:
    """The parser of `distill`."""
    p = sub.add_parser("distill", help="distil a model into a few-step student (1 or 2 sampler steps)")
    p.add_argument("--data", type=Path, required=True, help="dataset folder whose training captions the teacher draws")
    p.add_argument("--out", type=_folder_out, required=True, help="run folder, e.g. runs/fast")
    _add_model(p, "the teacher: ")
    p.add_argument("--student-steps", type=_count, default=2, help="the student's sampler steps (default 2)")
    run = p.add_mutually_exclusive_group()
    run.add_argument("--resume", action="store_true", help="continue from the run folder's last checkpoint")
    run.add_argument("--overwrite", action="store_true", help="replace the run already in --out")
    p.add_argument("--steps", type=_count, help="optimisation steps (default 3000)")
    p.add_argument("--seed", type=_seed)
    p.set_defaults(func=cmd_distill)


def _after_motion(args: argparse.Namespace, motions: list, validation: list | None = None) -> None:
    """Shared tail of every command that produces motion: optional validation and Rerun log."""
    if getattr(args, "validate", False) and validation is None:
        from .sim.report import format_report
        from .sim.validate import validate

        validation = [validate(m) for m in motions]
        for i, report in enumerate(validation):
            print(format_report(report, title=f"sample {i}" if len(motions) > 1 else None))
    if getattr(args, "rerun", None) or getattr(args, "rerun_spawn", False):
        require("viz", "a Rerun recording", "rerun")
        from .viz.rerun import log_motions

        log_motions(motions, path=args.rerun, spawn=args.rerun_spawn, validation=validation)
        if args.rerun:
            print(f"wrote recording {args.rerun}")


def _add_overwrite(p: argparse.ArgumentParser) -> None:
    p.add_argument("--overwrite", action="store_true", help="replace output files that already exist")


def _fresh(args: argparse.Namespace, *paths: Path | None) -> None:
    """Refuse to replace a file the user has, unless ``--overwrite``."""
    if getattr(args, "overwrite", False):
        return
    for path in [*paths, getattr(args, "rerun", None)]:
        if path is not None and Path(path).is_file():
            raise TextMotionError(f"{path} exists: pass --overwrite to replace it")


def _add_viz(p: argparse.ArgumentParser, validate: bool = True) -> None:
    if validate:
        p.add_argument("--validate", action="store_true", help="check the result in PyBullet")
    p.add_argument("--rerun", type=_rrd_path, metavar="OUT.rrd", help="save a Rerun recording")
    p.add_argument("--rerun-spawn", action="store_true", help="open a Rerun viewer (needs a display)")


def _add_dataset_out(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", type=_folder_out, required=True, help="the dataset folder")
    mode = p.add_mutually_exclusive_group()
    mode.add_argument(
        "--overwrite",
        dest="mode",
        action="store_const",
        const="overwrite",
        default="new",
        help="replace the dataset already in --out",
    )
    mode.add_argument(
        "--append", dest="mode", action="store_const", const="append", help="add to the dataset already in --out"
    )
    _add_shard_size(p)


def _add_shard_size(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--shard-size",
        type=_count,
        metavar="CLIPS",
        help="write shards of this many clips (one .npy each; training streams them) instead of a file per clip",
    )


def _add_model(p: argparse.ArgumentParser, what: str = "") -> None:
    p.add_argument(
        "--model",
        help=f"{what}a checkpoint (run folder or model.safetensors) or a shipped model's name (default: 'default')",
    )


def _add_sampling(p: argparse.ArgumentParser) -> None:
    """The options of every command that samples the diffusion model."""
    from .defaults import (
        DEFAULT_CANDIDATES,
        DEFAULT_GUIDANCE,
        DEFAULT_SAMPLER,
        DEFAULT_STEPS,
        SAMPLER_NAMES,
        TRACK_GUIDANCE,
    )

    _add_model(p)
    p.add_argument(
        "--steps",
        type=_count,
        help=f"sampler steps (default: the model's own, {DEFAULT_STEPS} unless it was distilled)",
    )
    p.add_argument(
        "--guidance",
        type=float,
        help=f"classifier-free guidance scale (default {DEFAULT_GUIDANCE:g}: none; "
        f"{TRACK_GUIDANCE:g} for actions at the same time)",
    )
    p.add_argument(
        "--sampler", choices=SAMPLER_NAMES, help=f"default: the model's own ({DEFAULT_SAMPLER} unless it was distilled)"
    )
    p.add_argument(
        "--candidates",
        type=_count,
        default=DEFAULT_CANDIDATES,
        help="at most this many draws per motion: where a draw fails the rule checks of what the words "
        f"ask, more are drawn and the first that passes is kept (default {DEFAULT_CANDIDATES}; 1: the "
        "first draw as it is)",
    )


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="textmotion",
        description="Offline text-to-motion for a 14-joint humanoid.",
        epilog="exit codes: 0 done, 1 a --strict check failed, 2 bad input, 3 a refused prompt",
    )
    from . import __version__

    parser.add_argument("--version", action="version", version=f"textmotion {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND", parser_class=_Parser)
    _data_parser(sub)
    _sample_parser(sub)
    _explain_parser(sub)
    _understanding_parser(sub)
    _export_parser(sub)
    _validate_parser(sub)
    _eval_parser(sub)
    _edit_parser(sub)
    _train_parser(sub)
    _walk_parser(sub)
    _track_parser(sub)
    _script_parser(sub)
    _view_parser(sub)
    _plot_parser(sub)
    _serve_parser(sub)
    _distill_parser(sub)
    return parser


def _name(args: argparse.Namespace) -> str:
    """The subcommand as typed: "data import-csv", "walk eval", "sample"."""
    sub = getattr(args, f"{args.command}_command", None)
    return f"{args.command} {sub}" if sub else args.command


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    known = (TextMotionError, FileNotFoundError)
    try:
        return args.func(args)
    except UnknownActionError as e:
        print(f"textmotion {_name(args)}: refused: {e}", file=sys.stderr)
        return 3
    except known as e:
        print(f"textmotion {_name(args)}: error: {e}", file=sys.stderr)
        return 2
    except OSError as e:  # the file system said no (a full disk, a read-only folder): still one line
        print(f"textmotion {_name(args)}: error: {e.filename or ''}: {e.strerror or e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
