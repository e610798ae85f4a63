"""The diffusion trainer: dataset -> text embeddings -> length-bucketed batches -> AdamW + EMA,
with atomic, resumable checkpoints (safetensors and JSON only) and a progress bar.

A run folder holds ``model.safetensors`` + ``config.json`` (the EMA weights, what sampling
uses) and ``train_state.safetensors`` (raw weights, optimiser moments, step and RNG state, all
in one file so that a kill between writes can never pair mismatched halves).
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import os
import time
import tomllib
from dataclasses import MISSING, asdict, dataclass, field, replace
from pathlib import Path
from typing import cast

import numpy as np
import torch

from . import atomic
from .dataset import ShardStream, is_sharded, load_dataset, load_entry, read_manifest
from .diffusion.model import ModelConfig, MotionDiffusion, caption_counts
from .diffusion.unet import resolve_activation
from .errors import TextMotionError
from .motion import pad_motions
from .text import TextEncoder, check_compatible, pad_tokens


@dataclass
class TrainConfig:
    steps: int = 12000
    batch_size: int = 64
    lr: float = 1e-3
    warmup: int = 300
    weight_decay: float = 0.0
    ema_decay: float = 0.999
    cond_drop: float = 0.1
    text_noise: float = 0.0  # std of the noise on the pooled text embedding (unit length)
    token_drop: float = 0.0  # share of caption tokens hidden from the cross-attention
    grad_clip: float = 1.0
    checkpoint_every: int = 500
    grad_accum: int = 1  # micro-batches per optimiser step (global batch = batch_size x grad_accum x ranks)
    seed: int = 0
    # the understanding classifier whose kind probabilities join the UNet's condition: "default"
    # (textmotion/assets/understanding.safetensors) or a path; "" conditions on the text alone
    understanding: str = ""
    model: ModelConfig = field(default_factory=ModelConfig)

    @classmethod
    def from_toml(cls, path: str | Path) -> TrainConfig:
        """A recipe, read strictly: a syntax error, an unknown key at any level, a value of the
        wrong type or out of range is a ``ConfigError`` naming the file and the key."""
        try:
            with open(path, "rb") as f:
                d = tomllib.load(f)
        except OSError as e:
            raise ConfigError(f"{path}: cannot read: {e.strerror or e}") from None
        except (tomllib.TOMLDecodeError, UnicodeDecodeError) as e:
            raise ConfigError(f"{path}: not valid TOML: {e}") from None
        return cls.from_dict(d, str(path))

    @classmethod
    def from_dict(cls, d: dict, where: str = "config") -> TrainConfig:
        model = d.get("model", {})
        if not isinstance(model, dict):
            raise ConfigError(f"{where}: [model] must be a table")
        settings = {k: v for k, v in d.items() if k != "model"}
        _check_fields(cls, settings, where, exclude={"model"})
        _check_fields(
            ModelConfig, model, f"{where} [model]", exclude={"encoder", "kind_labels", "kind_count", "text_dim"}
        )
        cfg = cls(**settings, model=ModelConfig.from_dict(model))
        for name, ok in (
            ("steps", cfg.steps >= 1),
            ("batch_size", cfg.batch_size >= 1),
            ("lr", cfg.lr > 0),
            ("warmup", cfg.warmup >= 0),
            ("grad_accum", cfg.grad_accum >= 1),
            ("checkpoint_every", cfg.checkpoint_every >= 1),
            ("ema_decay", 0 <= cfg.ema_decay < 1),
            ("cond_drop", 0 <= cfg.cond_drop < 1),
            ("weight_decay", cfg.weight_decay >= 0),
            ("grad_clip", cfg.grad_clip > 0),
        ):
            if not ok:
                raise ConfigError(f"{where}: {name} = {getattr(cfg, name)!r} is out of range")
        if not cfg.model.dims or not all(isinstance(c, int) and c > 0 for c in cfg.model.dims):
            raise ConfigError(f"{where} [model]: dims must be a list of positive integers, got {list(cfg.model.dims)}")
        try:
            resolve_activation(cfg.model.activation)
        except ValueError as e:
            raise ConfigError(f"{where} [model]: {e}") from None
        return cfg

    @classmethod
    def from_run(cls, out: str | Path) -> TrainConfig:
        """The recipe a run folder was trained with (what ``--resume`` uses when no config is given)."""
        state = Path(out) / "train_state.safetensors"
        from safetensors import safe_open

        try:
            with safe_open(str(state), "pt") as f:
                d = json.loads(f.metadata()["train_config"])
        except Exception as e:  # a missing, truncated or foreign file: safetensors has its own errors
            raise ConfigError(f"{state}: cannot read the run's saved recipe ({e}); give --config") from None
        model = d.pop("model")
        cfg = cls(**{k: v for k, v in d.items() if k in cls.__dataclass_fields__})
        cfg.model = ModelConfig.from_saved(model)
        return cfg


class ConfigError(TextMotionError):
    """A training recipe or option that cannot be used; the message names the file and key."""


def _check_fields(cls, d: dict, where: str, exclude: set[str]) -> None:
    """Every key of ``d`` a field of the dataclass ``cls``, of the type of its default."""
    fields = {name: f for name, f in cls.__dataclass_fields__.items() if name not in exclude}
    for key, value in d.items():
        if key not in fields:
            raise ConfigError(f"{where}: unknown setting {key!r}; known: {', '.join(sorted(fields))}")
        f = fields[key]
        default = f.default if f.default is not MISSING else f.default_factory()
        if isinstance(default, bool) or isinstance(value, bool):
            ok = type(value) is type(default)
        elif isinstance(default, float):
            ok = isinstance(value, (int, float))
        elif isinstance(default, (tuple, list)):
            ok = isinstance(value, list)
        else:
            ok = isinstance(value, type(default))
        if not ok:
            raise ConfigError(f"{where}: {key} must be a {type(default).__name__}, got {value!r}")


class ClipBank:
    """Training clips held in memory at the model's frame rate with their caption embeddings,
    batched by length."""

    def __init__(
        self,
        clips: list,
        fps: float,
        encoder: TextEncoder,
        max_tokens: int,
        frame_multiple: int,
        progress: bool = True,
        count_levels: int = 0,
    ):
        self.motions = [m.resample(fps).positions for m, _, _ in clips]
        self.captions = [texts for _, texts, _ in clips]
        unique = sorted({t for texts in self.captions for t in texts})
        self.counts = caption_counts(unique, count_levels)
        index = {t: i for i, t in enumerate(unique)}
        self.caption_ids = [[index[t] for t in texts] for texts in self.captions]
        embs = encoder.encode(unique, progress=progress)
        self.pooled = torch.from_numpy(np.stack([e.pooled for e in embs]))
        tokens, pad = pad_tokens([e.tokens for e in embs], max_tokens)
        self.tokens, self.pad = torch.from_numpy(tokens).half(), torch.from_numpy(pad)  # half: the bank stays small
        lengths = np.array([len(m) for m in self.motions])
        self.multiple = frame_multiple
        bucket = (lengths + 15) // 16  # similar lengths batch together: little padding
        self.buckets = [np.flatnonzero(bucket == b) for b in np.unique(bucket)]
        self.bucket_p = np.array([len(b) for b in self.buckets], dtype=np.float64)
        self.bucket_p /= self.bucket_p.sum()

    def __len__(self) -> int:
        return len(self.motions)

    def moments(self) -> tuple[int, np.ndarray, np.ndarray]:
        """Frames, per-joint mean and variance of the data, for the model's normalisation."""
        allq = np.concatenate(self.motions)
        return len(allq), allq.mean(0), allq.var(0)

    def batch(self, rng: np.random.Generator, size: int):
        bucket = self.buckets[rng.choice(len(self.buckets), p=self.bucket_p)]
        idx = rng.choice(bucket, size=size, replace=len(bucket) < size)
        caps = torch.tensor([self.caption_ids[i][rng.integers(len(self.caption_ids[i]))] for i in idx])
        x, mask = _pad_batch([self.motions[i] for i in idx], self.multiple)
        return x, mask, self.pooled[caps], self.tokens[caps].float(), self.pad[caps], self.counts[caps]


def _pad_batch(motions: list[np.ndarray], multiple: int) -> tuple[torch.Tensor, torch.Tensor]:
    """[B, T, J] motions padded to a multiple of the UNet's downsampling, and their [B, T] mask."""
    x, mask = pad_motions(motions, multiple)
    return torch.from_numpy(x), torch.from_numpy(mask)


class StreamBank:
    """A sharded dataset streamed through a buffer (``ShardStream``: this process's share), batched
    by length like ``ClipBank``; captions are embedded as they come (from the on-disk cache after
    the first epoch) and the most recent ones kept in memory."""

    def __init__(
        self,
        root: str | Path,
        fps: float,
        encoder: TextEncoder,
        max_tokens: int,
        frame_multiple: int,
        rank: int,
        world: int,
        seed: int,
        buffer: int = 2048,
        keep_captions: int = 20000,
        count_levels: int = 0,
    ):
        self.count_levels = count_levels
        self.stream = ShardStream(root, rank, world, seed)
        self.clips = iter(self.stream)
        self.fps, self.encoder, self.max_tokens, self.multiple = fps, encoder, max_tokens, frame_multiple
        self.buffer_size, self.keep = buffer, keep_captions
        self.buffer: dict[int, list[tuple[np.ndarray, list[str]]]] = {}
        self.captions: dict[str, tuple[np.ndarray, np.ndarray]] = {}  # pooled, tokens (float16)
        # normalisation from a fixed sample of the whole dataset: the same on every process
        entries = self.stream.entries
        pick = np.random.default_rng(0).choice(len(entries), size=min(2000, len(entries)), replace=False)
        sample = np.concatenate([load_entry(entries[i]).resample(fps).positions for i in pick])
        self.size = len(entries)
        self._moments = (len(sample) * self.size // len(pick), sample.mean(0), sample.var(0))

    def __len__(self) -> int:
        return self.size

    def moments(self) -> tuple[int, np.ndarray, np.ndarray]:
        """Frames (extrapolated from the sample), per-joint mean and variance of the sample."""
        return self._moments

    def _embed(self, texts: list[str]):
        new = [t for t in dict.fromkeys(texts) if t not in self.captions]
        for t, e in zip(new, self.encoder.encode(new) if new else [], strict=False):
            if len(self.captions) >= self.keep:
                self.captions.pop(next(iter(self.captions)))  # the oldest
            self.captions[t] = (e.pooled, e.tokens[: self.max_tokens].astype(np.float16))
        tokens, pad = pad_tokens([self.captions[t][1] for t in texts], self.max_tokens)
        pooled = np.stack([self.captions[t][0] for t in texts])
        return torch.from_numpy(pooled), torch.from_numpy(tokens), torch.from_numpy(pad)

    def batch(self, rng: np.random.Generator, size: int):
        while sum(len(v) for v in self.buffer.values()) < self.buffer_size:
            motion, texts, _ = next(self.clips)
            q = motion.resample(self.fps).positions.astype(np.float32)
            self.buffer.setdefault((len(q) + 15) // 16, []).append((q, texts))
        keys = sorted(self.buffer)
        counts = np.array([len(self.buffer[k]) for k in keys], dtype=np.float64)
        key = keys[rng.choice(len(keys), p=counts / counts.sum())]
        bucket = self.buffer[key]
        taken = [bucket.pop(int(rng.integers(len(bucket)))) for _ in range(min(size, len(bucket)))]
        if not bucket:
            del self.buffer[key]
        chosen = [taken[i] for i in rng.integers(len(taken), size=size)] if len(taken) < size else taken
        x, mask = _pad_batch([q for q, _ in chosen], self.multiple)
        captions = [texts[rng.integers(len(texts))] for _, texts in chosen]
        pooled, tokens, pad = self._embed(captions)
        return x, mask, pooled, tokens, pad, caption_counts(captions, self.count_levels)


class Mixture:
    """Several datasets as one: each batch comes from one of them, drawn by its share."""

    def __init__(self, banks: list, shares: list[float] | None = None):
        self.banks = banks
        p = np.array(shares if shares is not None else [len(b) for b in banks], dtype=np.float64)
        self.p = p / p.sum()

    def __len__(self) -> int:
        return sum(len(b) for b in self.banks)

    def stats(self) -> tuple[torch.Tensor, torch.Tensor]:
        """Per-joint mean and std over all datasets' frames (std at least 0.02 rad)."""
        n, mean, var = (np.array(v, dtype=np.float64) for v in zip(*(b.moments() for b in self.banks), strict=False))
        w = n / n.sum()
        mu = (w[:, None] * mean).sum(0)
        total = (w[:, None] * (var + (mean - mu) ** 2)).sum(0)
        return torch.from_numpy(mu).float(), torch.from_numpy(np.sqrt(total).clip(min=0.02)).float()

    def batch(self, rng: np.random.Generator, size: int):
        bank = self.banks[rng.choice(len(self.banks), p=self.p)] if len(self.banks) > 1 else self.banks[0]
        return bank.batch(rng, size)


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


def state_digest(model: torch.nn.Module) -> str:
    """sha256 over a model's tensors, to compare weights across processes."""
    h = hashlib.sha256()
    for name, tensor in sorted(model.state_dict().items()):
        h.update(name.encode())
        h.update(tensor.detach().cpu().contiguous().numpy().tobytes())
    return h.hexdigest()


def _resume_step(out: Path) -> int:
    from safetensors import safe_open

    path = out / "train_state.safetensors"
    if not path.exists():
        return 0
    with safe_open(str(path), "pt") as f:
        return int(f.metadata()["step"])


def get_lr(cfg: TrainConfig, step: int) -> float:
    """Linear warmup, then a cosine decay to 5% of ``cfg.lr``."""
    if step < cfg.warmup:
        return cfg.lr * (step + 1) / cfg.warmup
    progress = (step - cfg.warmup) / max(1, cfg.steps - cfg.warmup)
    return cfg.lr * (0.05 + 0.95 * 0.5 * (1 + math.cos(math.pi * min(1.0, progress))))


def save_state(path: Path, model, ema, opt, step: int, rng: np.random.Generator, meta: dict[str, str]) -> None:
    """A resumable run's state, atomically: the weights, their average, the optimiser moments, the
    step, the numpy and torch RNG, and the caller's ``meta`` (its recipe); ``load_state`` reads it."""
    from safetensors.torch import save_file

    tensors = {f"model.{k}": v.detach().cpu().contiguous() for k, v in model.state_dict().items()}
    tensors.update({f"ema.{k}": v.detach().cpu().contiguous() for k, v in ema.state_dict().items()})
    names = {id(p): n for n, p in model.named_parameters()}
    for group in opt.param_groups:
        for p in group["params"]:
            for key, value in opt.state.get(p, {}).items():
                if torch.is_tensor(value):
                    tensors[f"opt.{names[id(p)]}.{key}"] = value.detach().cpu().contiguous().reshape(value.shape)
    tensors["torch_rng"] = torch.get_rng_state()
    if torch.cuda.is_available() and torch.cuda.is_initialized():  # the diffusion noise on the GPU
        tensors["cuda_rng"] = torch.cuda.get_rng_state()
    meta = {"step": str(step), "rng": json.dumps(rng.bit_generator.state)} | meta
    atomic.write_with(path, lambda tmp: save_file(tensors, str(tmp), metadata=meta))


def load_state(path: Path, model, ema, opt, device) -> tuple[int, dict]:
    """Restore what ``save_state`` wrote into ``model``, ``ema`` and ``opt`` and torch's RNG; returns
    the step and the numpy RNG's state."""
    from safetensors import safe_open

    with safe_open(str(path), "pt", device=str(device)) as f:
        meta = f.metadata()
        tensors = {k: f.get_tensor(k) for k in f.keys()}  # noqa: SIM118 (safe_open is not iterable)
    torch.set_rng_state(tensors.pop("torch_rng").cpu())
    cuda_rng = tensors.pop("cuda_rng", None)
    if cuda_rng is not None and torch.device(device).type == "cuda":
        torch.cuda.set_rng_state(cuda_rng.cpu(), torch.device(device))
    model.load_state_dict({k[6:]: v for k, v in tensors.items() if k.startswith("model.")})
    ema.load_state_dict({k[4:]: v for k, v in tensors.items() if k.startswith("ema.")})
    params = dict(model.named_parameters())
    for key, value in tensors.items():
        if key.startswith("opt."):
            name, _, slot = key[4:].rpartition(".")
            opt.state[params[name]][slot] = value
    return int(meta["step"]), json.loads(meta["rng"])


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
    model = _new_model(cfg, encoder, init)
    progress = progress and rank == 0
    bank = _data(
        sources, cfg, encoder, model, rank, world, cfg.seed + (_resume_step(out) if resume else 0), mix, progress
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


def check_run_folder(
    out: Path, resume: bool = False, overwrite: bool = False, state_name: str = "train_state.safetensors"
) -> None:
    """Raise ``ConfigError`` where training into ``out`` would lose a run (it holds one, and
    neither ``resume`` nor ``overwrite`` says what to do with it) or would not do what was asked
    (``resume`` with no run to resume: no ``state_name``, the resumable state)."""
    state, weights = out / state_name, out / "model.safetensors"
    if resume and not state.exists():
        raise ConfigError(f"--resume: {out} holds no run to resume (no {state.name}); leave out --resume to start one")
    if not resume and not overwrite and (state.exists() or weights.exists()):
        raise ConfigError(f"{out} already holds a trained run: --resume continues it, --overwrite replaces it")


def refit_heads(
    model_path: str | Path,
    data: str | Path | list[str | Path],
    out: str | Path,
    text_encoder: str | Path | None = None,
    progress: bool = True,
    overwrite: bool = False,
) -> Path:
    """The checkpoint at ``model_path`` with its heads fitted again on ``data`` (``fit_duration_head``,
    ``fit_counted_head``), its duration head reading the count and the kind where the model is
    conditioned on them (``ModelConfig.duration_understanding``), written to ``out``; the UNet's
    weights are kept bit for bit. A model that reads the understanding's kind probabilities takes
    its recipe's classifier as it is now (``TrainConfig.understanding``: a refitted one reads
    phrasings better). ``progress`` prints the heads' figures, as ``train`` does. Returns the run
    folder; one that holds a run is replaced only with ``overwrite``."""
    check_run_folder(Path(out), overwrite=overwrite)
    loaded, saved = MotionDiffusion.load(model_path)
    encoder = TextEncoder(text_encoder)
    check_compatible(saved["encoder"], encoder.info)
    model = MotionDiffusion(replace(loaded.config, duration_understanding=True))
    kept = {k: v for k, v in loaded.state_dict().items() if not k.startswith("duration_head.")}
    missing, unexpected = model.load_state_dict(kept, strict=False)
    assert not unexpected and all(k.startswith("duration_head.") for k in missing), (missing, unexpected)
    understanding = (saved.get("train_config") or {}).get("understanding")
    if model.config.kind_labels and understanding:
        model.use_classifier(_classifier(understanding, encoder))
    heads = fit_heads(model, [data] if isinstance(data, (str, Path)) else list(data), encoder, progress)
    record = {k: saved[k] for k in ("data", "mix", "clips", "world_size", "train_config", "step") if k in saved}
    model.save(out, record | heads | {"heads_refit_from": str(model_path)})
    return Path(out)


def fit_heads(model: MotionDiffusion, sources: list[str | Path], encoder: TextEncoder, progress: bool) -> dict:
    """Fit the heads fitted after training (``fit_duration_head``, ``fit_counted_head``) on the
    captions of ``sources``, embedded once for both; returns their figures as a checkpoint
    records them, and with ``progress`` prints them."""
    captions = embed_captions(labelled_captions(sources), encoder)
    duration = fit_duration_head(model, captions)
    counted = fit_counted_head(model, captions)
    if progress:
        counted_error = duration["heldout_counted_error"]
        print(
            f"duration head: median error {100 * duration['train_error']:.1f}% on the training captions, "
            f"{100 * duration['heldout_error']:.1f}% held-out"
            + ("" if math.isnan(counted_error) else f" ({100 * counted_error:.1f}% of those naming a count)"),
            flush=True,
        )
        if counted is not None:
            print(
                f"counted head: {100 * counted['train_accuracy']:.1f}% of {counted['train_captions']} training "
                f"captions, {100 * counted['heldout_accuracy']:.1f}% of {counted['heldout_captions']} held-out",
                flush=True,
            )
    return {"duration_head": duration, "counted_head": counted}


def _new_model(cfg: TrainConfig, encoder: TextEncoder, init: str | Path | None) -> MotionDiffusion:
    """The model to train: loaded from ``init`` (fine-tuning; ``cfg.model`` becomes its config)
    or new from ``cfg.model``, with the understanding classifier's kind head where the recipe asks."""
    if init is not None:
        model, init_config = MotionDiffusion.load(init)
        check_compatible(init_config["encoder"], encoder.info)
        cfg.model = model.config
        return model
    cfg.model.encoder = encoder.info.to_dict()
    cfg.model.text_dim = encoder.info.dim
    classifier = None
    if cfg.understanding:
        classifier = _classifier(cfg.understanding, encoder)
        cfg.model.kind_labels, cfg.model.kind_count = tuple(classifier.labels), len(classifier.kinds)
    model = MotionDiffusion(cfg.model)
    if classifier is not None:
        model.use_classifier(classifier)
    return model


def _classifier(understanding: str | Path, encoder: TextEncoder):
    """The understanding classifier a recipe names ("default": the shipped one)."""
    from .understanding.classifier import KindClassifier

    return KindClassifier.load(None if understanding == "default" else understanding, encoder)[0]


def _data(
    sources: list[str | Path],
    cfg: TrainConfig,
    encoder: TextEncoder,
    model: MotionDiffusion,
    rank: int,
    world: int,
    stream_seed: int,
    mix: list[float] | None,
    progress: bool,
) -> Mixture:
    """The training batches: sharded datasets stream, the others are held in memory."""
    banks: list[StreamBank | ClipBank] = []
    for d in sources:
        if is_sharded(d):
            # after a resume the stream starts a fresh order (seed, step): no epoch bookkeeping
            banks.append(
                StreamBank(
                    d,
                    cfg.model.fps,
                    encoder,
                    cfg.model.max_tokens,
                    model.frame_multiple,
                    rank,
                    world,
                    stream_seed,
                    count_levels=cfg.model.count_levels,
                )
            )
        else:
            banks.append(
                ClipBank(
                    load_dataset(d, split="train"),
                    cfg.model.fps,
                    encoder,
                    cfg.model.max_tokens,
                    model.frame_multiple,
                    progress,
                    count_levels=cfg.model.count_levels,
                )
            )
    return Mixture(banks, mix)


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


def labelled_captions(sources: list[str | Path]) -> dict[str, list[tuple[str, dict, float]]]:
    """Every caption of the datasets' clips by split ("train", "heldout"): its text, its clip's
    tags and the clip's length in seconds (what the heads fitted after training learn from)."""
    rows: dict[str, list[tuple[str, dict, float]]] = {"train": [], "heldout": []}
    for d in sources:
        for e in read_manifest(d):
            frames = e.rows[1] - e.rows[0] if e.rows is not None else load_entry(e).num_frames
            split = "heldout" if e.tags.get("split") == "heldout" else "train"
            rows[split] += [(text, e.tags, frames / e.fps) for text in e.texts]
    return rows


@dataclass
class Captions:
    """One split's captions (``labelled_captions``) with their pooled embeddings, one row each."""

    texts: list[str]
    pooled: torch.Tensor  # [N, text_dim]
    named: torch.Tensor  # [N] bool: the words name the repetition count (the ``count_named`` tag)
    seconds: torch.Tensor  # [N] the clip's length

    def distinct(self) -> list[int]:
        """Row indices of the distinct texts in sorted order, each text's last row."""
        last = {t: i for i, t in enumerate(self.texts)}
        return [last[t] for t in sorted(last)]


def embed_captions(rows: dict[str, list[tuple[str, dict, float]]], encoder: TextEncoder) -> dict[str, Captions]:
    """``labelled_captions`` with their pooled embeddings, each distinct text encoded once, for
    both heads' fits."""
    out = {}
    for split, r in rows.items():
        texts = [t for t, _, _ in r]
        pooled = torch.from_numpy(encoder.pooled(texts))
        named = torch.tensor([bool(tags.get("count_named")) for _, tags, _ in r], dtype=torch.bool)
        seconds = torch.tensor([s for _, _, s in r], dtype=torch.float32)
        out[split] = Captions(texts, pooled, named, seconds)
    return out


def fit_counted_head(model: MotionDiffusion, captions: dict[str, Captions], steps: int = 300) -> dict | None:
    """Fit ``model.counted_head``, a logistic probe on the pooled text embedding, to whether each
    distinct caption (``embed_captions``) names its repetition count (the ``count_named`` tag of
    the synthetic data; clips without tags count as not named). Returns its accuracy on the
    training and held-out captions, or None (the head left as it was) when the data has no
    captions of one of the two classes."""
    train = captions["train"].distinct()
    x, y = captions["train"].pooled[train], captions["train"].named[train].float()
    if not 0 < y.sum() < len(y):
        return None
    head = torch.nn.Linear(x.shape[1], 1)
    for p in head.parameters():  # a convex problem: zero start, the same fit on every rank and run
        torch.nn.init.zeros_(p)
    opt = torch.optim.Adam(head.parameters(), lr=0.05)
    with torch.enable_grad():
        for _ in range(steps):  # full batch: tens of thousands of 384-d rows fit in one step
            opt.zero_grad()
            torch.nn.functional.binary_cross_entropy_with_logits(head(x)[:, 0], y).backward()
            opt.step()
    with torch.no_grad():
        model.counted_head.load_state_dict(head.state_dict())

    def accuracy(x: torch.Tensor, truth: torch.Tensor) -> float:
        if not len(x):
            return float("nan")
        return float(
            ((model.counted(x.to(model.counted_head.weight.device)).cpu() > 0.5) == truth.bool()).float().mean()
        )

    heldout = captions["heldout"].distinct()
    return {
        "train_captions": len(train),
        "train_accuracy": accuracy(x, y),
        "heldout_captions": len(heldout),
        "heldout_accuracy": accuracy(captions["heldout"].pooled[heldout], captions["heldout"].named[heldout]),
    }


def fit_duration_head(
    model: MotionDiffusion,
    captions: dict[str, Captions],
    steps: int = 2000,
    batch_size: int = 2048,
    lr: float = 3e-3,
    seed: int = 0,
) -> dict:
    """Fit ``model.duration_head`` to the log length of each caption's clip (``embed_captions``)
    from the clean pooled embedding and (``duration_features``) the count the words name and the
    kinds the classifier reads: Adam on batches drawn by ``seed``, from ``seed``'s initial
    weights, so every rank and run fits the same head (on the CPU, whatever the model's device).
    Returns the median relative error of the predicted length on the training and held-out
    captions, and on the held-out ones that name a count."""
    levels = model.config.count_levels
    device = next(model.parameters()).device

    def features(c: Captions) -> torch.Tensor:
        with torch.no_grad():  # (the kind probabilities come from the model's classifier copy, on its device)
            return model.duration_features(c.pooled.to(device), caption_counts(c.texts, levels).to(device)).cpu()

    train, heldout = captions["train"], captions["heldout"]
    x, seconds = features(train), train.seconds
    head = copy.deepcopy(model.duration_head).cpu().requires_grad_(True)
    generator = torch.Generator().manual_seed(seed)
    for layer in head:
        if isinstance(layer, torch.nn.Linear):  # the default initialisation, from the seed's stream
            bound = 1 / math.sqrt(layer.in_features)
            with torch.no_grad():
                layer.weight.uniform_(-bound, bound, generator=generator)
                layer.bias.uniform_(-bound, bound, generator=generator)
    opt = torch.optim.Adam(head.parameters(), lr=lr)
    with torch.enable_grad():
        for _ in range(steps):
            pick = torch.randint(len(x), (min(batch_size, len(x)),), generator=generator)
            opt.zero_grad()
            torch.nn.functional.mse_loss(head(x[pick])[:, 0], seconds[pick].log()).backward()
            opt.step()
    with torch.no_grad():
        model.duration_head.load_state_dict(head.state_dict())

    def error(x: torch.Tensor, seconds: torch.Tensor) -> float:
        if not len(x):
            return float("nan")
        with torch.no_grad():
            predicted = head(x)[:, 0].exp()
        return float(((predicted - seconds).abs() / seconds).median())

    held_x = features(heldout)
    return {
        "train_error": error(x, seconds),
        "heldout_error": error(held_x, heldout.seconds),
        "heldout_counted_error": error(held_x[heldout.named], heldout.seconds[heldout.named]),
    }


class _no_autocast:
    """A do-nothing context (CPU training, or DDP micro-batches that must sync)."""

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False
