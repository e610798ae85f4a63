"""Training data in memory or streamed from shards: length-bucketed batches of motions with their
caption embeddings, and the mix of several sources."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from ..dataset import ShardStream, is_sharded, load_dataset, load_entry, read_manifest
from ..diffusion.model import MotionDiffusion, caption_counts
from ..motion import pad_motions
from ..text import TextEncoder, pad_tokens
from .config import TrainConfig


def backward_kinds(sources: list[str | Path]) -> list[str]:
    """The kinds some clip of ``sources`` does travelling backwards (the ``direction`` tag of the
    synthetic library): a model trained on them draws "walk backwards" as it reads, where for any
    other kind the forward draw is played backwards (``modifiers``)."""
    return sorted(
        {str(e.tags["kind"]) for d in sources for e in read_manifest(d) if e.tags.get("direction") == "backward"}
    )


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


def build_data(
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
