"""The training recipe: ``TrainConfig`` (a comment per field), read strictly from TOML, and ``ConfigError``."""

from __future__ import annotations

import json
import tomllib
from dataclasses import MISSING, dataclass, field
from pathlib import Path

from ..diffusion.model import ModelConfig
from ..diffusion.unet import resolve_activation
from ..errors import TextMotionError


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
