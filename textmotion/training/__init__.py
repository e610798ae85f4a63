"""Training the diffusion model: ``config`` (the recipe, ``TrainConfig``), ``data`` (length-bucketed
batches, in memory or streamed from shards), ``loop`` (``train``: AdamW + EMA on one device or
under DDP, with a progress bar), ``state`` (atomic, resumable run files: safetensors and JSON only)
and ``heads`` (the count and duration heads fitted after the diffusion loss).

A run folder holds ``model.safetensors`` + ``config.json`` (the EMA weights, what sampling uses)
and ``train_state.safetensors`` (raw weights, optimiser moments, step and RNG state, all in one
file so that a kill between writes can never pair mismatched halves).
"""

from .config import ConfigError, TrainConfig
from .data import ClipBank, Mixture, StreamBank
from .heads import embed_captions, fit_counted_head, fit_duration_head, labelled_captions, refit_heads
from .loop import get_lr, train, update_ema
from .state import check_run_folder, load_state, save_state, state_digest

__all__ = [
    "ClipBank",
    "ConfigError",
    "Mixture",
    "StreamBank",
    "TrainConfig",
    "check_run_folder",
    "embed_captions",
    "fit_counted_head",
    "fit_duration_head",
    "get_lr",
    "labelled_captions",
    "load_state",
    "refit_heads",
    "save_state",
    "state_digest",
    "train",
    "update_ema",
]
