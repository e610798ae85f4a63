"""The heads fitted after the diffusion loss: whether the words name a count, and how long the
action takes (``refit_heads`` on a trained model)."""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, replace
from pathlib import Path

import torch

from ..dataset import load_entry, read_manifest
from ..diffusion.model import MotionDiffusion, caption_counts
from ..text import TextEncoder, check_compatible
from .state import check_run_folder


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
        model.use_classifier(understanding_classifier(understanding, encoder))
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


def understanding_classifier(understanding: str | Path, encoder: TextEncoder):
    """The understanding classifier a recipe names ("default": the shipped one)."""
    from ..understanding.classifier import KindClassifier

    return KindClassifier.load(None if understanding == "default" else understanding, encoder)[0]
