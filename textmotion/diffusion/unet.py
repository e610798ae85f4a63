"""A 1D temporal UNet over joint trajectories [B, 14, T], conditioned by FiLM and cross-attention.

After Diffusion Policy's ConditionalUnet1D: residual blocks of Conv1d-GroupNorm-Mish (or SiLU)
whose features are scaled and shifted (FiLM) by a vector made of the diffusion-time embedding and
the pooled sentence embedding. Pooled MiniLM embeddings of "left" and "right" variants of a caption
have cosine ~0.98, so the coarse levels also cross-attend to the caption's token embeddings,
where the side and count words keep their own vectors.

Convolutions alone cannot count: a frame in the middle of a clip does not know where in the clip
it lies, so "nod twice" and "nod three times" differ only in words the network cannot place in
time. The input therefore carries a clock (sines and cosines of the frame's phase within its own
clip's length), the clip length joins the FiLM condition, and the coarsest level attends to itself
across the whole clip.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import cast

import torch
import torch.nn.functional as F
from torch import nn

from ..robot import NUM_JOINTS


def timestep_embedding(t: torch.Tensor, dim: int) -> torch.Tensor:
    half = dim // 2
    freqs = torch.exp(-math.log(10000.0) * torch.arange(half, device=t.device) / half)
    args = t.float()[:, None] * freqs[None]
    return torch.cat([args.sin(), args.cos()], dim=-1)


def clock(length: torch.Tensor, frames: int, bands: int) -> torch.Tensor:
    """[B, 2 * bands, frames]: sin and cos of pi * k * (frame / length) for k = 1..bands, the
    phase of each frame within its clip of ``length`` frames (padding frames run past 1)."""
    phase = torch.arange(frames, device=length.device)[None] / length.float()[:, None]
    args = math.pi * phase[:, None, :] * torch.arange(1, bands + 1, device=length.device)[None, :, None]
    return torch.cat([args.sin(), args.cos()], dim=1)


# The UNet's nonlinearity. Mish is Diffusion Policy's; SiLU's forward and backward cost a fifth of
# Mish's on a CPU (2026-12-18, 2 cores: a training step of the default widths 10-14% less,
# eval/results/train_step.md).
ACTIVATIONS: dict[str, type[nn.Module]] = {"mish": nn.Mish, "silu": nn.SiLU}


def resolve_activation(name: str) -> type[nn.Module]:
    """The nonlinearity ``name`` names in ``ACTIVATIONS``; any other name is a ValueError."""
    if name not in ACTIVATIONS:
        raise ValueError(f"activation must be one of {sorted(ACTIVATIONS)}, got {name!r}")
    return ACTIVATIONS[name]


def _groups(channels: int) -> int:
    return 8 if channels % 8 == 0 else 1


class ConvBlock(nn.Sequential):
    def __init__(self, c_in: int, c_out: int, kernel: int, act: type[nn.Module]):
        super().__init__(
            nn.Conv1d(c_in, c_out, kernel, padding=kernel // 2), nn.GroupNorm(_groups(c_out), c_out), act()
        )


class ResBlock(nn.Module):
    """Two conv blocks; the condition scales and shifts the features between them (FiLM)."""

    def __init__(self, c_in: int, c_out: int, cond_dim: int, kernel: int, act: type[nn.Module]):
        super().__init__()
        self.block1 = ConvBlock(c_in, c_out, kernel, act)
        self.block2 = ConvBlock(c_out, c_out, kernel, act)
        self.film = nn.Sequential(act(), nn.Linear(cond_dim, 2 * c_out))
        self.skip = nn.Conv1d(c_in, c_out, 1) if c_in != c_out else nn.Identity()

    def forward(self, x: torch.Tensor, cond: torch.Tensor) -> torch.Tensor:
        h = self.block1(x)
        scale, shift = self.film(cond)[..., None].chunk(2, dim=1)
        h = h * (1 + scale) + shift
        return self.block2(h) + self.skip(x)


@dataclass
class CrossContext:
    """One cross-attention layer's view of the caption tokens."""

    keys_values: tuple[torch.Tensor, torch.Tensor]  # [B, heads, L, C / heads] each
    keep: torch.Tensor  # [B, 1, 1, L]: True where a token is not padding


@dataclass
class Condition:
    """The part of the UNet's input that stays the same over a sample's steps (the text, the
    clip length, the clock, what the attention layers read of the tokens), computed once by
    ``MotionUNet.condition`` and not again at every step."""

    text: torch.Tensor  # [B, cond_dim]: the FiLM condition from the text, clip length and extra
    clock: torch.Tensor  # [B, 2 * clock_bands, T]: each frame's phase within its clip
    contexts: dict[CrossAttention, CrossContext]  # each cross-attention layer's keys and values


class Attention(nn.Module):
    """Multi-head attention of queries [B, T, C] over a context [B, L, D] (the queries themselves
    when ``context_dim`` is None), with the parameters and checkpoint names of
    ``nn.MultiheadAttention`` and its initialisation. Written out on
    ``F.scaled_dot_product_attention`` because the module's checks of a padding mask import
    sympy on their first call, most of a second of a cold ``textmotion sample``."""

    def __init__(self, channels: int, heads: int = 4, context_dim: int | None = None):
        super().__init__()
        self.heads = heads
        self.out_proj = nn.Linear(channels, channels)
        if context_dim is None:
            self.in_proj_weight = nn.Parameter(torch.empty(3 * channels, channels))
            nn.init.xavier_uniform_(self.in_proj_weight)
        else:
            self.q_proj_weight = nn.Parameter(torch.empty(channels, channels))
            self.k_proj_weight = nn.Parameter(torch.empty(channels, context_dim))
            self.v_proj_weight = nn.Parameter(torch.empty(channels, context_dim))
            for w in (self.q_proj_weight, self.k_proj_weight, self.v_proj_weight):
                nn.init.xavier_uniform_(w)
        self.in_proj_bias = nn.Parameter(torch.zeros(3 * channels))
        nn.init.zeros_(self.out_proj.bias)

    def _heads(self, x: torch.Tensor) -> torch.Tensor:
        """[B, N, C] -> [B, heads, N, C / heads]."""
        return x.unflatten(-1, (self.heads, -1)).transpose(1, 2)

    def keys_values(self, context: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """The keys and values [B, heads, L, C / heads] of a context [B, L, D] (cross-attention)."""
        _, bk, bv = self.in_proj_bias.chunk(3)
        return self._heads(F.linear(context, self.k_proj_weight, bk)), self._heads(
            F.linear(context, self.v_proj_weight, bv)
        )

    def forward(
        self,
        x: torch.Tensor,
        keys_values: tuple[torch.Tensor, torch.Tensor] | None = None,
        keep: torch.Tensor | None = None,
    ) -> torch.Tensor:
        """x [B, T, C] attends to ``keys_values`` (``keys_values(context)``; None: to itself),
        where ``keep`` [B, 1, 1, L] (None: everywhere). Returns [B, T, C]."""
        if keys_values is None:
            q, k, v = (self._heads(a) for a in F.linear(x, self.in_proj_weight, self.in_proj_bias).chunk(3, dim=-1))
        else:
            q, (k, v) = self._heads(F.linear(x, self.q_proj_weight, self.in_proj_bias[: x.shape[-1]])), keys_values
        out = F.scaled_dot_product_attention(q, k, v, attn_mask=keep)
        return self.out_proj(out.transpose(1, 2).flatten(2))


class CrossAttention(nn.Module):
    """Motion features (queries) attend to the caption's token embeddings (keys, values)."""

    def __init__(self, channels: int, text_dim: int, heads: int = 4):
        super().__init__()
        self.norm = nn.GroupNorm(_groups(channels), channels)
        self.attn = Attention(channels, heads, context_dim=text_dim)

    def context(self, tokens: torch.Tensor, pad: torch.Tensor) -> CrossContext:
        """What this layer attends to: the keys and values of the tokens [B, L, text_dim], and
        where they are not padding (``pad`` [B, L], True: padding)."""
        return CrossContext(self.attn.keys_values(tokens), ~pad[:, None, None, :])

    def forward(self, x: torch.Tensor, context: CrossContext) -> torch.Tensor:
        return x + self.attn(self.norm(x).transpose(1, 2), context.keys_values, context.keep).transpose(1, 2)


class SelfAttention(nn.Module):
    """Every frame of the coarsest level attends to all others: the whole clip in one view."""

    def __init__(self, channels: int, heads: int = 4):
        super().__init__()
        self.norm = nn.GroupNorm(_groups(channels), channels)
        self.attn = Attention(channels, heads)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return x + self.attn(self.norm(x).transpose(1, 2)).transpose(1, 2)


class MotionUNet(nn.Module):
    """Predicts clean motion x0 [B, J, T] from noisy motion, diffusion time, clip length and text.

    ``T`` must be a multiple of 2 ** (len(dims) - 1).
    """

    def __init__(
        self,
        joints: int = NUM_JOINTS,
        text_dim: int = 384,
        dims: tuple[int, ...] = (32, 64, 128),
        cond_dim: int = 128,
        kernel: int = 5,
        attention_levels: int = 2,
        clock_bands: int = 8,
        activation: str = "mish",
    ):
        super().__init__()
        act = resolve_activation(activation)
        self.downsample = 2 ** (len(dims) - 1)
        self.clock_bands = clock_bands
        self.time_mlp = nn.Sequential(nn.Linear(cond_dim, cond_dim * 2), act(), nn.Linear(cond_dim * 2, cond_dim))
        self.length_mlp = nn.Sequential(nn.Linear(cond_dim, cond_dim), act(), nn.Linear(cond_dim, cond_dim))
        self.text_mlp = nn.Sequential(nn.Linear(text_dim, cond_dim), act(), nn.Linear(cond_dim, cond_dim))
        self.cond_dim = cond_dim
        full = 2 * cond_dim
        self.down = nn.ModuleList()
        c_prev = joints + 2 * clock_bands
        n = len(dims)
        for i, c in enumerate(dims):
            attend = i >= n - attention_levels
            self.down.append(
                nn.ModuleList(
                    [
                        ResBlock(c_prev, c, full, kernel, act),
                        ResBlock(c, c, full, kernel, act),
                        CrossAttention(c, text_dim) if attend else nn.Identity(),
                        nn.Conv1d(c, c, 3, stride=2, padding=1) if i < n - 1 else nn.Identity(),
                    ]
                )
            )
            c_prev = c
        self.mid = nn.ModuleList(
            [
                ResBlock(dims[-1], dims[-1], full, kernel, act),
                SelfAttention(dims[-1]),
                CrossAttention(dims[-1], text_dim),
                ResBlock(dims[-1], dims[-1], full, kernel, act),
            ]
        )
        self.up = nn.ModuleList()
        for i in reversed(range(n - 1)):
            attend = i >= n - attention_levels
            self.up.append(
                nn.ModuleList(
                    [
                        nn.ConvTranspose1d(dims[i + 1], dims[i + 1], 4, stride=2, padding=1),
                        ResBlock(dims[i + 1] + dims[i], dims[i], full, kernel, act),
                        ResBlock(dims[i], dims[i], full, kernel, act),
                        CrossAttention(dims[i], text_dim) if attend else nn.Identity(),
                    ]
                )
            )
        self.final = nn.Sequential(ConvBlock(dims[0], dims[0], kernel, act), nn.Conv1d(dims[0], joints, 1))
        # (a plain list, not registered twice; walking the module tree per sample costs a millisecond)
        self.cross_layers = [m for m in self.modules() if isinstance(m, CrossAttention)]

    def condition(
        self,
        length: torch.Tensor,
        frames: int,
        pooled: torch.Tensor,
        tokens: torch.Tensor,
        token_pad: torch.Tensor,
        extra: torch.Tensor | None = None,
    ) -> Condition:
        """The condition of clips of ``frames`` frames whose first ``length`` [B] are motion (the
        rest is padding), captioned by ``pooled`` [B, text_dim] and ``tokens`` [B, L, text_dim]
        (``token_pad`` [B, L], True: padding); ``extra`` [B, cond_dim]: more condition, added to
        the text's (the kind of action, when known)."""
        text = self.text_mlp(pooled) + self.length_mlp(timestep_embedding(length, self.cond_dim))
        if extra is not None:
            text = text + extra
        return Condition(
            text, clock(length, frames, self.clock_bands), {m: m.context(tokens, token_pad) for m in self.cross_layers}
        )

    def forward(self, x: torch.Tensor, t: torch.Tensor, condition: Condition) -> torch.Tensor:
        """x0 [B, J, T] predicted from noisy motion ``x`` [B, J, T] at diffusion time ``t`` [B]."""
        cond = torch.cat([self.time_mlp(timestep_embedding(t, self.cond_dim)), condition.text], dim=-1)
        contexts = condition.contexts
        skips = []
        h = torch.cat([x, condition.clock], dim=1)
        for res1, res2, attn, down in cast(list[nn.ModuleList], self.down):
            h = res2(res1(h, cond), cond)
            if isinstance(attn, CrossAttention):
                h = attn(h, contexts[attn])
            skips.append(h)
            h = down(h)
        res1, self_attn, mid_attn, res2 = self.mid
        h = res2(mid_attn(self_attn(res1(h, cond)), contexts[cast(CrossAttention, mid_attn)]), cond)
        skips.pop()  # the deepest level's features are already h
        for up, res1, res2, attn in cast(list[nn.ModuleList], self.up):
            h = up(h)
            h = res2(res1(torch.cat([h, skips.pop()], dim=1), cond), cond)
            if isinstance(attn, CrossAttention):
                h = attn(h, contexts[attn])
        return self.final(h)
