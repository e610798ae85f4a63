"""What a user waits for: `generate` end to end, and the server's round trip (a benchmark, not a test).

    python eval/generate_speed.py [--repeats 7] [--out eval/results/generate_speed.md]

Timed on this machine, warm, for "wave goodbye" at 4 s with seeds 0, 1, ...:
- ``generate`` with every default check (up to 8 draws judged by their words, the balance
  projection, the standing check), with the standing check's analytic screen
  (``sim.validate.support_margin``) and with the PyBullet replay for every draw (the screen off),
  in alternating runs, the same seeds; whether both keep the same draws;
- ``generate`` with ``physics=False``, and one draw at 1000 sampler steps (the machine's own
  ratio against the default 8);
- ``POST /generate`` to a running ``textmotion serve`` (a new process on a free local port),
  round trip, and 4 concurrent clients.
Medians of ``--repeats``. CPU timings unless a GPU is present.
"""

from __future__ import annotations

import argparse
import json
import socket
import statistics
import subprocess
import sys
import time
import urllib.request
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import torch

from textmotion import atomic
from textmotion.api import TextMotionModel
from textmotion.sim import validate

PROMPT, SECONDS = "wave goodbye", 4.0


def timed(fn, repeats: int) -> tuple[float, list]:
    times, results = [], []
    for i in range(repeats):
        started = time.perf_counter()
        results.append(fn(i))
        times.append(time.perf_counter() - started)
    return statistics.median(times), results


def post(url: str, body: dict) -> dict:
    request = urllib.request.Request(
        url, data=json.dumps(body).encode(), headers={"Content-Type": "application/json"}, method="POST"
    )
    with urllib.request.urlopen(request, timeout=120) as r:
        return json.loads(r.read())


def server_figures(repeats: int) -> tuple[float, float, int]:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    proc = subprocess.Popen([sys.executable, "-m", "textmotion", "serve", "--port", str(port)], stdout=subprocess.PIPE)
    url = f"http://127.0.0.1:{port}"
    try:
        for _ in range(240):
            try:
                urllib.request.urlopen(f"{url}/health", timeout=2)
                break
            except OSError:
                time.sleep(0.5)
        body = {"text": PROMPT, "duration": SECONDS}
        post(f"{url}/generate", {**body, "seed": 0})  # the server's first request
        one, _ = timed(lambda i: post(f"{url}/generate", {**body, "seed": i}), repeats)
        started = time.perf_counter()
        with ThreadPoolExecutor(4) as pool:
            answers = list(pool.map(lambda i: post(f"{url}/generate", {**body, "seed": i}), range(4)))
        four = time.perf_counter() - started
        return one, four, sum(len(a["motions"]) == 1 for a in answers)
    finally:
        proc.terminate()
        proc.wait(timeout=30)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--repeats", type=int, default=7)
    p.add_argument("--out", type=Path, default=Path("eval/results/generate_speed.md"))
    args = p.parse_args()

    model = TextMotionModel()
    run = lambda i, **kw: model.generate(PROMPT, duration=SECONDS, seed=i, **kw)[0]  # noqa: E731
    for i in range(3):  # warm: the trace, the encoder, PyBullet's first world
        run(i)
    screen = validate.SCREEN_MARGIN_M
    with_screen, without = [], []
    same = True
    for r in range(args.repeats):  # alternating, the same seeds
        validate.SCREEN_MARGIN_M = screen
        a = timed(lambda i, seed=r: run(seed), 1)
        validate.SCREEN_MARGIN_M = float("inf")  # no draw passes the screen: every one is replayed
        b = timed(lambda i, seed=r: run(seed), 1)
        with_screen.append(a[0])
        without.append(b[0])
        same &= bool(np.array_equal(a[1][0].positions, b[1][0].positions))
    validate.SCREEN_MARGIN_M = screen
    no_physics, _ = timed(lambda i: run(i, physics=False), args.repeats)
    one_draw, _ = timed(lambda i: run(i, candidates=1, balance=False), args.repeats)
    thousand, _ = timed(lambda i: run(i, candidates=1, balance=False, steps=1000), 2)
    server, four, served = server_figures(args.repeats)
    device = "GPU" if torch.cuda.is_available() else f"CPU ({torch.get_num_threads()} threads)"
    result = {
        "device": device,
        "generate_s": statistics.median(with_screen),
        "generate_replay_every_draw_s": statistics.median(without),
        "same_motions": same,
        "generate_no_physics_s": no_physics,
        "one_draw_s": one_draw,
        "one_draw_1000_steps_s": thousand,
        "server_round_trip_s": server,
        "server_four_concurrent_s": four,
        "server_four_concurrent_served": served,
    }
    ms = {k: 1000 * v for k, v in result.items() if isinstance(v, float)}
    lines = [
        f'`generate("{PROMPT}", duration={SECONDS:g})` end to end, measured by `python eval/generate_speed.py` '
        f"({device}, {time.strftime('%Y-%m-%d %H:%M')}), medians of {args.repeats} warm runs:",
        "",
        "| what | ms |",
        "|---|---|",
        f"| every default check, the standing screen on | {ms['generate_s']:.0f} |",
        f"| every default check, every draw replayed in PyBullet (alternating with the row above) "
        f"| {ms['generate_replay_every_draw_s']:.0f} |",
        f"| `physics=False` | {ms['generate_no_physics_s']:.0f} |",
        f"| one draw, no checks (`candidates=1, balance=False`) | {ms['one_draw_s']:.0f} |",
        f"| one draw at 1000 sampler steps | {ms['one_draw_1000_steps_s']:.0f} "
        f"({thousand / one_draw:.0f}x the default 8 steps) |",
        f"| `POST /generate` to `textmotion serve`, round trip | {ms['server_round_trip_s']:.0f} |",
        f"| 4 concurrent clients, all answered (queued, one at a time) | {ms['server_four_concurrent_s']:.0f} "
        f"({served} of 4 served) |",
        "",
        f"The screen on and off kept the same motions for the same seeds: {'yes' if same else 'no'}.",
    ]
    atomic.write_results(args.out, lines, result)


if __name__ == "__main__":
    main()
