"""The diffusion trainer: dataset -> text embeddings -> length-bucketed batches -> AdamW + EMA, on
one device or under DDP, with atomic, resumable checkpoints and a progress bar."""

from __future__ import annotations

import json
import math
import os
import time
from dataclasses import asdict, replace
from pathlib import Path
from typing import cast

import numpy as np
import torch

from .. import atomic
from ..diffusion.model import MotionDiffusion
from ..text import TextEncoder, check_compatible
from .config import ConfigError, TrainConfig
from .data import Mixture, backward_kinds, build_data
from .heads import fit_heads, understanding_classifier
from .state import check_run_folder, load_state, resume_step, save_state, state_digest


def _distributed() -> tuple[int, int]:
    """(rank, world size): under torchrun, join the process group (NCCL on GPUs, gloo on CPUs)."""
    import torch.distributed as dist

    world = int(os.environ.get("WORLD_SIZE", "1"))
    if world == 1:
        return 0, 1
    if not dist.is_initialized():
        dist.init_process_group("nccl" if torch.cuda.is_available() else "gloo")
    return dist.get_rank(), world


def _device(name: str | None) -> torch.device:
    if name:
        device = torch.device(name)
        if device.type == "cuda" and not torch.cuda.is_available():
            raise ConfigError(
                f"--device {name}: this machine has no CUDA device (this torch build: {torch.__version__})"
            )
        if device.type == "mps" and not torch.backends.mps.is_available():
            raise ConfigError(f"--device {name}: MPS is not available here")
        return device
    if torch.cuda.is_available():
        return torch.device("cuda", int(os.environ.get("LOCAL_RANK", "0")))
    return torch.device("cpu")


def get_lr(cfg: TrainConfig, step: int) -> float:
    """Linear warmup, then a cosine decay to 5% of ``cfg.lr``."""
    if step < cfg.warmup:
        return cfg.lr * (step + 1) / cfg.warmup
    progress = (step - cfg.warmup) / max(1, cfg.steps - cfg.warmup)
    return cfg.lr * (0.05 + 0.95 * 0.5 * (1 + math.cos(math.pi * min(1.0, progress))))


def train(
    data: str | Path | list[str | Path],
    out: str | Path,
    config: TrainConfig | None = None,
    resume: bool = False,
    init: str | Path | None = None,
    text_encoder: str | Path | None = None,
    device: str | None = None,
    progress: bool = True,
    mix: list[float] | None = None,
    overwrite: bool = False,
) -> Path:
    """Train (or fine-tune from ``init``) on one or more datasets; returns the run folder.
    ``mix`` (one share per dataset, default: by clip count) sets how often each dataset is drawn:
    a handful of motion-capture clips beside 18 000 synthetic ones would otherwise hardly be seen.
    A folder that holds a run is continued with ``resume`` or replaced with ``overwrite``, never
    replaced by default (``check_run_folder``)."""
    # one function: setup in the order it happens (recipe, data, devices, model, resume), then the
    # loop and the run's files; each step is a call, and split, the run's state would be passed on
    import torch.distributed as dist

    cfg = replace(config) if config else TrainConfig()  # the caller's config stays as it was
    cfg.model = replace(cfg.model)
    out = Path(out)
    check_run_folder(out, resume, overwrite)
    rank, world = _distributed()
    dev = _device(device)
    torch.manual_seed(cfg.seed)  # the same initial weights on every rank
    # one process keeps the seed's stream (so single-process runs resume exactly); ranks draw their own
    rng = np.random.default_rng(cfg.seed if world == 1 else [cfg.seed, rank])
    encoder = TextEncoder(text_encoder)
    sources = [data] if isinstance(data, (str, Path)) else list(data)
    if mix is not None and (len(mix) != len(sources) or min(mix) < 0 or sum(mix) <= 0):
        raise ConfigError(f"--mix needs one non-negative share per dataset ({len(sources)}), not all zero; got {mix}")
    model, init_info = _new_model(cfg, encoder, init)
    progress = progress and rank == 0
    bank = build_data(
        sources, cfg, encoder, model, rank, world, cfg.seed + (resume_step(out) if resume else 0), mix, progress
    )
    if init is None:
        model.mean, model.std = bank.stats()
    model.to(dev).train()
    ema = MotionDiffusion(cfg.model).to(dev)
    ema.load_state_dict(model.state_dict())
    ema.requires_grad_(False)
    opt = torch.optim.AdamW(model.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    if world > 1:
        torch.manual_seed(cfg.seed + rank)  # each rank its own diffusion noise
    step = 0
    if rank == 0:
        out.mkdir(parents=True, exist_ok=True)
        for stale in atomic.stale_temporaries(out):  # left by a run killed while writing
            stale.unlink()
        _repair_log(out / "log.jsonl")
    state_path = out / "train_state.safetensors"
    if resume and state_path.exists():
        step, rng_state = load_state(state_path, model, ema, opt, dev)
        if world == 1:
            rng.bit_generator.state = rng_state
        else:  # any world size can resume: each rank starts a fresh stream from (seed, rank, step)
            rng = np.random.default_rng([cfg.seed, rank, step])
            torch.manual_seed(cfg.seed + rank + step)
    extra = {
        "data": [str(d) for d in sources],
        # a fine-tune keeps what its model learned to draw backwards, and learns what its data adds
        "backward_kinds": sorted({*backward_kinds(sources), *init_info.get("backward_kinds", [])}),
        "mix": mix,
        "clips": len(bank),
        "world_size": world,
        "train_config": asdict(cfg) | {"model": None},
    }
    step, loss = _loop(model, ema, opt, bank, rng, cfg, step, dev, out, extra, rank, world, progress)
    heads = fit_heads(ema, sources, encoder, progress and rank == 0)  # on every rank: the replicas stay equal
    if rank == 0:
        ema.save(out, extra | {"step": step} | heads)
    if world > 1:
        print(f"rank {rank}/{world}: {step} steps, loss {loss:.4f}, weights {state_digest(ema)}", flush=True)
        dist.destroy_process_group()
    return out


def _new_model(cfg: TrainConfig, encoder: TextEncoder, init: str | Path | None) -> tuple[MotionDiffusion, dict]:
    """The model to train and what ``init``'s checkpoint records (empty for a new one): loaded
    from ``init`` (fine-tuning; ``cfg.model`` becomes its config) or new from ``cfg.model``, with
    the understanding classifier's kind head where the recipe asks."""
    if init is not None:
        model, init_config = MotionDiffusion.load(init)
        check_compatible(init_config["encoder"], encoder.info)
        cfg.model = model.config
        return model, init_config
    cfg.model.encoder = encoder.info.to_dict()
    cfg.model.text_dim = encoder.info.dim
    classifier = None
    if cfg.understanding:
        classifier = understanding_classifier(cfg.understanding, encoder)
        cfg.model.kind_labels, cfg.model.kind_count = tuple(classifier.labels), len(classifier.kinds)
    model = MotionDiffusion(cfg.model)
    if classifier is not None:
        model.use_classifier(classifier)
    return model, {}


@torch.no_grad()
def update_ema(ema: torch.nn.Module, model: torch.nn.Module, decay: float) -> None:
    """Move the averaged weights towards the model's; buffers (the normalisation) are copied."""
    for e, p in zip(ema.parameters(), model.parameters(), strict=True):
        e.lerp_(p, 1 - decay)
    for b_ema, b in zip(ema.buffers(), model.buffers(), strict=True):
        b_ema.copy_(b)


def _loop(
    model: MotionDiffusion,
    ema: MotionDiffusion,
    opt,
    bank: Mixture,
    rng: np.random.Generator,
    cfg: TrainConfig,
    step: int,
    dev,
    out: Path,
    extra: dict,
    rank: int,
    world: int,
    progress: bool,
) -> tuple[int, float]:
    """The optimisation loop from ``step`` to ``cfg.steps``, with the EMA, the log and the
    checkpoints; returns the last step and the smoothed loss."""
    # one function: the loop a reader follows in one sitting (nanoGPT's train.py): each step's
    # batch, update, EMA, log and checkpoint share its state; split, that state would be passed around
    import torch.distributed as dist
    from torch.nn.parallel import DistributedDataParallel
    from tqdm import tqdm

    net: torch.nn.Module = DistributedDataParallel(model) if world > 1 else model
    amp = torch.autocast("cuda", dtype=torch.bfloat16) if dev.type == "cuda" else _no_autocast()
    started, smoothed = time.time(), float("nan")
    bar = tqdm(total=cfg.steps, initial=step, desc="train", unit="step", disable=not progress, dynamic_ncols=True)
    try:
        while step < cfg.steps:
            for group in opt.param_groups:
                group["lr"] = get_lr(cfg, step)
            opt.zero_grad(set_to_none=True)
            value = 0.0
            for micro in range(cfg.grad_accum):
                x, mask, pooled, tokens, pad, count = (t.to(dev) for t in bank.batch(rng, cfg.batch_size))
                last = micro == cfg.grad_accum - 1
                # DDP averages gradients across ranks on the last micro-batch only
                sync = cast(DistributedDataParallel, net).no_sync() if world > 1 and not last else _no_autocast()
                with sync:
                    with amp:
                        loss = (
                            net(
                                x, mask, pooled, tokens, pad, cfg.cond_drop, cfg.text_noise, cfg.token_drop, count=count
                            )
                            / cfg.grad_accum
                        )
                    loss.backward()
                value += loss.item()
            torch.nn.utils.clip_grad_norm_(model.parameters(), cfg.grad_clip)
            opt.step()
            update_ema(ema, model, min(cfg.ema_decay, (1 + step) / (10 + step)))
            step += 1
            smoothed = value if math.isnan(smoothed) else 0.98 * smoothed + 0.02 * value
            bar.set_postfix(loss=f"{smoothed:.4f}", lr=f"{get_lr(cfg, step):.1e}")
            bar.update(1)
            if rank == 0 and step % 50 == 0:  # one line per write: a kill leaves at most a partial last line
                with open(out / "log.jsonl", "a") as f:
                    f.write(
                        json.dumps({"step": step, "loss": smoothed, "time_s": round(time.time() - started, 1)}) + "\n"
                    )
            if step % cfg.checkpoint_every == 0 or step == cfg.steps:
                if rank == 0:  # one writer; the others wait for it
                    ema.save(out, extra | {"step": step})
                    recipe = {"train_config": atomic.to_json(asdict(cfg)), "extra": atomic.to_json(extra)}
                    save_state(out / "train_state.safetensors", model, ema, opt, step, rng, recipe)
                if world > 1:
                    dist.barrier()
    finally:
        bar.close()
    return step, smoothed


def _repair_log(path: Path) -> None:
    """Create the run's log, or cut a partial last line a killed run left in it."""
    if not path.exists():
        path.touch()
        return
    data = path.read_bytes()
    if data and not data.endswith(b"\n"):
        atomic.write_with(path, lambda tmp: tmp.write_bytes(data[: data.rfind(b"\n") + 1]))


class _no_autocast:
    """A do-nothing context (CPU training, or DDP micro-batches that must sync)."""

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False
