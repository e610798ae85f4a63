"""What a user waits for, on this machine (a benchmark, not a test).

    python eval/benchmark.py [--student fast] [--repeats 7] [--out eval/results/benchmark.md]

Three figures for "wave goodbye" at 4 s, each for the default model at its sampler, for a distilled
student at its own (``--student``: the shipped ``fast`` or a run), and for the default at 1000 steps,
measured in the same run so that each comes with this machine's own ratio against 1000 steps:

- one draw: the sampler alone (``MotionDiffusion.sample``, batch 1, the prompt encoded), traced
  as the API runs it;
- ``generate`` end to end with every default check (up to 8 draws judged by their words, the
  balance projection, the standing check), the models alternating, the same seeds;
- ``POST /generate`` to a running ``textmotion serve`` (a new process on a free local port),
  round trip, and 4 concurrent clients;

then the cold ``textmotion sample`` wall time (a new process, the prompt's embedding cached,
textmotion's bytecode compiled first as ``pip install`` compiles it). Medians of ``--repeats``
warm runs (2 at 1000 steps). CPU timings unless a GPU is present.
"""

from __future__ import annotations

import argparse
import json
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.request
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import torch

import textmotion
from textmotion import atomic
from textmotion.api import TextMotionModel

PROMPT, SECONDS = "wave goodbye", 4.0
THOUSAND = 1000


def median_time(fn: Callable[[int], object], repeats: int) -> float:
    times = []
    for i in range(repeats):
        started = time.perf_counter()
        fn(i)
        times.append(time.perf_counter() - started)
    return statistics.median(times)


def one_draw(model: TextMotionModel, steps: int | None = None) -> Callable[[int], object]:
    """One draw of the sampler for the prompt, at the model's own sampler unless ``steps``."""
    pooled, tokens, pad = model._text_batch([PROMPT])
    frames = round(SECONDS * model.model.config.fps)
    sampling = model.sampling | ({} if steps is None else {"steps": steps})

    def draw(seed: int) -> object:
        generator = torch.Generator().manual_seed(seed)
        return model.model.sample(pooled, tokens, pad, frames, generator=generator, **sampling)

    for i in range(3):  # warm: the trace, oneDNN's kernels for the shape
        draw(i)
    return draw


def post(url: str, body: dict) -> dict:
    request = urllib.request.Request(
        url, data=json.dumps(body).encode(), headers={"Content-Type": "application/json"}, method="POST"
    )
    with urllib.request.urlopen(request, timeout=300) as r:
        return json.loads(r.read())


def server_figures(
    model: str | None, repeats: int, steps: int | None = None, concurrent: bool = True
) -> tuple[float, float, int]:
    """Round trip, and (``concurrent``) 4 concurrent clients' wall time and how many of them were
    answered (at 1000 steps the queue would outwait the server's timeout: not measured there)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    cmd = [sys.executable, "-m", "textmotion", "serve", "--port", str(port)]
    proc = subprocess.Popen(cmd + ([] if model is None else ["--model", str(model)]), stdout=subprocess.DEVNULL)
    url = f"http://127.0.0.1:{port}"
    try:
        for _ in range(240):
            try:
                urllib.request.urlopen(f"{url}/health", timeout=2)
                break
            except OSError:
                time.sleep(0.5)
        body = {"text": PROMPT, "duration": SECONDS} | ({} if steps is None else {"steps": steps})
        post(f"{url}/generate", {**body, "seed": 0})  # the server's first request
        one = median_time(lambda i: post(f"{url}/generate", {**body, "seed": i}), repeats)
        if not concurrent:
            return one, float("nan"), 0
        started = time.perf_counter()
        with ThreadPoolExecutor(4) as pool:
            answers = list(pool.map(lambda i: post(f"{url}/generate", {**body, "seed": i}), range(4)))
        return one, time.perf_counter() - started, sum(len(a["motions"]) == 1 for a in answers)
    finally:
        proc.terminate()
        proc.wait(timeout=30)


def cold_sample() -> float:
    """Seconds of a `textmotion sample` in a new process, the prompt's embedding cached."""
    subprocess.run([sys.executable, "-m", "compileall", "-q", str(Path(textmotion.__file__).parent)], check=True)
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, TEXTMOTION_CACHE=cache)
        cmd = [sys.executable, "-m", "textmotion", "sample", PROMPT, "--out", str(Path(cache) / "w.npz")]
        subprocess.run(cmd, check=True, env=env, capture_output=True)  # fills the cache
        started = time.perf_counter()
        subprocess.run([*cmd, "--overwrite"], check=True, env=env, capture_output=True)
        return time.perf_counter() - started


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument(
        "--student", default="fast", help="a distilled model to time beside the default (default: the shipped 'fast')"
    )
    p.add_argument("--repeats", type=int, default=7)
    p.add_argument("--out", type=Path, default=Path("eval/results/benchmark.md"))
    args = p.parse_args()

    teacher = TextMotionModel()
    models = {"default": teacher, "student": TextMotionModel(args.student)}
    paths = {"default": None, "student": args.student}
    names = {k: f"{m.sampling['sampler']}, {m.sampling['steps']} steps" for k, m in models.items()}
    draws = {k: one_draw(m) for k, m in models.items()}
    figures: dict[str, dict[str, float]] = {k: {} for k in [*models, "thousand"]}
    for k, draw in draws.items():
        figures[k]["one_draw_s"] = median_time(draw, 5 * args.repeats)
    figures["thousand"]["one_draw_s"] = median_time(one_draw(teacher, THOUSAND), 2)

    def run(model: TextMotionModel, seed: int, **kw) -> object:
        return model.generate(PROMPT, duration=SECONDS, seed=seed, **kw)

    for m in models.values():
        for i in range(3):  # warm: PyBullet's first world, the balance projection's first shapes
            run(m, i)
    ends: dict[str, list[float]] = {k: [] for k in models}
    for r in range(args.repeats):  # alternating, the same seeds
        for k, m in models.items():
            started = time.perf_counter()
            run(m, r)
            ends[k].append(time.perf_counter() - started)
    for k in models:
        figures[k]["generate_s"] = statistics.median(ends[k])
    figures["thousand"]["generate_s"] = median_time(lambda i: run(teacher, i, steps=THOUSAND), 2)
    for k in models:
        one, four, served = server_figures(paths[k], args.repeats)
        figures[k] |= {"server_s": one, "server_four_s": four, "server_four_served": served}
    figures["thousand"]["server_s"] = server_figures(None, 2, THOUSAND, concurrent=False)[0]
    cold = cold_sample()

    device = "GPU" if torch.cuda.is_available() else f"CPU ({torch.get_num_threads()} threads)"
    head = [f"{k} ({names[k]})" for k in models] + [f"default at {THOUSAND} steps"]
    ratio = lambda k, f: figures["thousand"][f] / figures[k][f]  # noqa: E731
    rows = [
        ("one draw of the sampler, batch 1", "one_draw_s"),
        ("`generate`, every default check", "generate_s"),
        ("`POST /generate` round trip", "server_s"),
    ]
    lines = [
        f'"{PROMPT}" at {SECONDS:g} s, measured by `python eval/benchmark.py` ({device}, '
        f"{time.strftime('%Y-%m-%d %H:%M')}), medians of {args.repeats} warm runs (2 at {THOUSAND} steps), ms:",
        "",
        "| | " + " | ".join(head) + " | " + " | ".join(f"{k}: {THOUSAND} steps / this" for k in models) + " |",
        "|---" * (len(head) + len(models) + 1) + "|",
    ]
    for label, f in rows:
        cells = [f"{1000 * figures[k][f]:.1f}" for k in [*models, "thousand"]]
        lines.append(
            f"| {label} | " + " | ".join(cells) + " | " + " | ".join(f"{ratio(k, f):.0f}x" for k in models) + " |"
        )
    lines += [""] + [
        f"4 concurrent clients of `textmotion serve` ({k}): answered in {1000 * figures[k]['server_four_s']:.0f} ms "
        f"({figures[k]['server_four_served']:g} of 4 served; one request is computed at a time, the rest queue)."
        for k in models
    ]
    lines += ["", f'Cold `textmotion sample "{PROMPT}"` (a new process, the embedding cached): {cold:.2f} s.']
    atomic.write_results(args.out, lines, {"device": device, "figures": figures, "samplers": names, "cold_s": cold})
    print("\n".join(lines))


if __name__ == "__main__":
    main()
