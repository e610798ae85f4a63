"""Training throughput (samples/s) with 1 and 2 processes on this machine (torchrun, gloo on CPUs).

    python eval/ddp_throughput.py --data data/synthetic [--sharded data/synthetic_shards] [--steps 150]

Runs the default recipe's model for a few steps in each setting (in memory, and streamed from
shards when ``--sharded`` is given); samples/s counts every rank's batch. A benchmark, not a test.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from textmotion import atomic


def run(data: Path, procs: int, steps: int, threads: int) -> float:
    recipe = Path(__file__).parent.parent / "train" / "default.toml"
    with tempfile.TemporaryDirectory() as tmp:
        cfg = Path(tmp) / "cfg.toml"
        cfg.write_text(
            recipe.read_text()
            .replace("steps = 7000", f"steps = {steps}")
            .replace("checkpoint_every = 250", f"checkpoint_every = {steps}")
            .replace("warmup = 300", "warmup = 10")
        )
        cmd = ["-m", "textmotion", "train", "--data", str(data), "--config", str(cfg), "--out", str(Path(tmp) / "run")]
        if procs > 1:
            cmd = ["-m", "torch.distributed.run", "--nproc_per_node", str(procs), "--master_port", "29531", *cmd]
        env = dict(os.environ, OMP_NUM_THREADS=str(threads))
        subprocess.run([sys.executable, *cmd], check=True, env=env, capture_output=True)
        log = [json.loads(line) for line in (Path(tmp) / "run" / "log.jsonl").read_text().splitlines()]
    # time between the first and last logged step excludes start-up and caption loading
    (a, b) = log[0], log[-1]
    return (b["step"] - a["step"]) * 64 * procs / (b["time_s"] - a["time_s"])


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", type=Path, required=True)
    p.add_argument("--sharded", type=Path, help="the same data written with --shard-size, to measure streaming")
    p.add_argument("--steps", type=int, default=150)
    p.add_argument("--out", type=Path, default=Path("eval/results/ddp_throughput.md"))
    args = p.parse_args()
    lines = ["| processes | threads each | data | samples/s | wall (s, with start-up) |", "|---|---|---|---|---|"]
    print("\n".join(lines))
    settings = [(args.data, "in memory", 1, 2), (args.data, "in memory", 1, 1), (args.data, "in memory", 2, 1)]
    if args.sharded:
        settings += [(args.sharded, "streamed shards", 1, 2), (args.sharded, "streamed shards", 2, 1)]
    for data, label, procs, threads in settings:
        started = time.time()
        rate = run(data, procs, args.steps, threads)
        lines.append(f"| {procs} | {threads} | {label} | {rate:.0f} | {time.time() - started:.0f} |")
        print(lines[-1], flush=True)
    atomic.write_text(args.out, "\n".join(lines) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
