"""A run's files: the resumable training state (safetensors: weights, optimiser moments, step and
RNG in one file), its digest, and the guard that keeps a run from being overwritten."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np
import torch

from .. import atomic
from .config import ConfigError


def state_digest(model: torch.nn.Module) -> str:
    """sha256 over a model's tensors, to compare weights across processes."""
    h = hashlib.sha256()
    for name, tensor in sorted(model.state_dict().items()):
        h.update(name.encode())
        h.update(tensor.detach().cpu().contiguous().numpy().tobytes())
    return h.hexdigest()


def resume_step(out: Path) -> int:
    from safetensors import safe_open

    path = out / "train_state.safetensors"
    if not path.exists():
        return 0
    with safe_open(str(path), "pt") as f:
        return int(f.metadata()["step"])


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
