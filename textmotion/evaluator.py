"""A motion-text evaluator in the spirit of HumanML3D's: a motion encoder trained contrastively
against the (frozen) sentence embeddings, used to score generated motions.

R-precision ranks each motion's caption among 32 (top-1, top-3); FID compares the feature
distribution of generated motions with real ones; diversity is the mean feature distance of
random pairs; multimodality the mean distance between samples of one caption.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

from .errors import TextMotionError
from .motion import pad_motions
from .robot import NUM_JOINTS

FPS = 25.0
FEATURE_DIM = 128


class MotionEncoder(nn.Module):
    def __init__(self, text_dim: int = 384, width: int = 128):
        super().__init__()
        self.conv = nn.Sequential(
            nn.Conv1d(2 * NUM_JOINTS, width, 5, padding=2),
            nn.GELU(),
            nn.Conv1d(width, width, 5, padding=2, stride=2),
            nn.GELU(),
            nn.Conv1d(width, width, 5, padding=2, stride=2),
            nn.GELU(),
            nn.Conv1d(width, width, 3, padding=1),
            nn.GELU(),
        )
        self.motion_head = nn.Linear(2 * width, FEATURE_DIM)
        self.text_head = nn.Sequential(nn.Linear(text_dim, 256), nn.GELU(), nn.Linear(256, FEATURE_DIM))
        self.log_temp = nn.Parameter(torch.tensor(np.log(1 / 0.07), dtype=torch.float32))

    def motion_features(self, x: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
        """Unit features [B, F] of motions [B, T, J] (radians) with validity mask [B, T]."""
        vel = torch.cat([torch.zeros_like(x[:, :1]), x[:, 1:] - x[:, :-1]], dim=1) * FPS
        h = self.conv(torch.cat([x, vel * 0.1], dim=-1).transpose(1, 2))
        m = F.max_pool1d(mask[:, None].float(), 4, 4, ceil_mode=True)[:, :, : h.shape[-1]]
        mean = (h * m).sum(-1) / m.sum(-1).clamp(min=1)
        peak = (h + (m - 1) * 1e4).amax(-1)
        return F.normalize(self.motion_head(torch.cat([mean, peak], dim=-1)), dim=-1)

    def text_features(self, pooled: torch.Tensor) -> torch.Tensor:
        return F.normalize(self.text_head(pooled), dim=-1)


def pad_batch(motions: list[np.ndarray]) -> tuple[torch.Tensor, torch.Tensor]:
    x, mask = pad_motions(motions)
    return torch.from_numpy(x), torch.from_numpy(mask)


def train_evaluator(
    motions: list[np.ndarray],
    pooled: np.ndarray,
    kinds: list[str],
    steps: int = 1500,
    batch: int = 128,
    seed: int = 0,
    progress: bool = True,
) -> MotionEncoder:
    """Contrastive training (symmetric InfoNCE). Captions of the same kind count as positives'
    equals: their logits are masked out of the negatives, so paraphrases are not pushed apart."""
    from tqdm import tqdm

    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    model = MotionEncoder(pooled.shape[1])
    opt = torch.optim.AdamW(model.parameters(), lr=1e-3)
    text = torch.from_numpy(pooled)
    kind_ids = np.unique(kinds, return_inverse=True)[1]
    for _ in tqdm(range(steps), desc="evaluator", disable=not progress):
        idx = rng.choice(len(motions), size=batch, replace=False)
        x, mask = pad_batch([motions[i] for i in idx])
        fm, ft = model.motion_features(x, mask), model.text_features(text[idx])
        logits = fm @ ft.T * model.log_temp.exp().clamp(max=100)
        same = torch.from_numpy(kind_ids[idx][:, None] == kind_ids[idx][None]) & ~torch.eye(batch, dtype=torch.bool)
        logits = logits.masked_fill(same, -1e4)
        target = torch.arange(batch)
        loss = (F.cross_entropy(logits, target) + F.cross_entropy(logits.T, target)) / 2
        opt.zero_grad()
        loss.backward()
        opt.step()
    return model.eval()


def save_evaluator(model: MotionEncoder, path: str | Path) -> None:
    from safetensors.torch import save_file

    from . import atomic

    state = {k: v.contiguous() for k, v in model.state_dict().items()}
    atomic.write_with(
        path, lambda tmp: save_file(state, str(tmp), metadata={"text_dim": str(model.text_head[0].in_features)})
    )


def load_evaluator(path: str | Path) -> MotionEncoder:
    from safetensors import safe_open
    from safetensors.torch import load_file

    try:
        with safe_open(str(path), "pt") as f:
            text_dim = int(f.metadata()["text_dim"])
        model = MotionEncoder(text_dim)
        model.load_state_dict(load_file(str(path)))
    except Exception as e:  # safetensors' own error types, a missing key, mismatched shapes
        raise TextMotionError(f"{path}: not a textmotion evaluator ({type(e).__name__}: {str(e)[:80]})") from None
    return model.eval()


@torch.inference_mode()
def features(model: MotionEncoder, motions: list[np.ndarray], chunk: int = 256) -> np.ndarray:
    out = []
    for s in range(0, len(motions), chunk):
        x, mask = pad_batch(motions[s : s + chunk])
        out.append(model.motion_features(x, mask).numpy())
    return np.concatenate(out)


@torch.inference_mode()
def r_precision(
    model: MotionEncoder, motion_feats: np.ndarray, pooled: np.ndarray, pool: int = 32, seed: int = 0
) -> tuple[float, float]:
    """Share of motions whose own caption ranks first / in the top 3 among ``pool`` captions."""
    text = model.text_features(torch.from_numpy(pooled)).numpy()
    rng = np.random.default_rng(seed)
    order = rng.permutation(len(motion_feats))
    top1 = top3 = total = 0
    for s in range(0, len(order) - pool + 1, pool):
        idx = order[s : s + pool]
        sims = motion_feats[idx] @ text[idx].T
        rank = (sims > np.diag(sims)[:, None]).sum(1)
        top1 += int((rank < 1).sum())
        top3 += int((rank < 3).sum())
        total += pool
    return top1 / max(1, total), top3 / max(1, total)


def fid(a: np.ndarray, b: np.ndarray) -> float:
    from scipy import linalg

    mu1, mu2 = a.mean(0), b.mean(0)
    s1, s2 = np.cov(a, rowvar=False), np.cov(b, rowvar=False)
    covmean, _ = linalg.sqrtm(s1 @ s2, disp=False)
    return float(((mu1 - mu2) ** 2).sum() + np.trace(s1 + s2 - 2 * covmean.real))


def diversity(feats: np.ndarray, pairs: int = 300, seed: int = 0) -> float:
    rng = np.random.default_rng(seed)
    i, j = rng.integers(len(feats), size=(2, pairs))
    return float(np.linalg.norm(feats[i] - feats[j], axis=1).mean())


def multimodality(groups: list[np.ndarray]) -> float:
    """Mean pairwise feature distance among samples of the same caption."""
    d = []
    for g in groups:
        diff = g[:, None] - g[None]
        n = len(g)
        d.append(np.linalg.norm(diff, axis=-1).sum() / (n * (n - 1)))
    return float(np.mean(d))


__all__ = [
    "MotionEncoder",
    "diversity",
    "features",
    "fid",
    "load_evaluator",
    "multimodality",
    "r_precision",
    "save_evaluator",
    "train_evaluator",
]
