"""The UNet traced by TorchScript, for sampling: the same function at less Python per pass.

A pass of the default UNet at batch 1 is about 550 small ATen ops, and in eager mode the Python
around each op is most of the pass on a CPU (2026-12-17, 2 cores: 7.7 ms eager, 4.4 ms traced).
``torch.jit.trace`` records the ops once; ``torch.jit.freeze`` then folds the weights into the
graph as constants, which also computes the FiLM layers' twelve identical activation(condition) once.
So a traced UNet is a snapshot of the weights it was traced with. Tracing costs about 0.4 s, what
some 130 passes save: worth it in a process that samples many motions, not in a one-off sample.

TorchScript is deprecated in favour of ``torch.compile`` and ``torch.export``, but neither fits
here: on a CPU ``torch.compile`` needs a C++ toolchain and tens of seconds to compile, and an
exported program still runs its ops from Python. The torch versions pyproject.toml allows have it.
"""

from __future__ import annotations

import warnings

import torch
from torch import nn

from .unet import Condition, CrossAttention, CrossContext, MotionUNet


def _flat(condition: Condition, layers: list[CrossAttention]) -> list[torch.Tensor]:
    """Each cross-attention layer's keys, values and mask, in ``layers``' order."""
    return [a for layer in layers for a in (*condition.contexts[layer].keys_values, condition.contexts[layer].keep)]


class _FlatUNet(nn.Module):
    """``MotionUNet.forward`` on tensors alone (a trace's inputs): the condition's text and clock,
    then ``_flat``'s tensors."""

    def __init__(self, unet: MotionUNet):
        super().__init__()
        self.unet = unet

    def forward(self, x: torch.Tensor, t: torch.Tensor, text: torch.Tensor, clock: torch.Tensor, *contexts):
        keyed = {
            layer: CrossContext((contexts[3 * i], contexts[3 * i + 1]), contexts[3 * i + 2])
            for i, layer in enumerate(self.unet.cross_layers)
        }
        return self.unet(x, t, Condition(text, clock, keyed))


class TracedUNet:
    """Called as ``MotionUNet.forward``; traces the UNet on the first call's inputs, and takes
    any batch size, length and caption length after."""

    def __init__(self, unet: MotionUNet):
        self.unet = unet
        self.graph: torch.jit.ScriptModule | None = None

    def __call__(self, x: torch.Tensor, t: torch.Tensor, condition: Condition) -> torch.Tensor:
        inputs = (x, t, condition.text, condition.clock, *_flat(condition, self.unet.cross_layers))
        if self.graph is None:
            flat = _FlatUNet(self.unet).eval()
            with warnings.catch_warnings():
                # the deprecation (above), and the tracer's note that group_norm's check of the
                # batch size becomes a constant: a check, not a value the graph computes with
                warnings.simplefilter("ignore", DeprecationWarning)
                warnings.simplefilter("ignore", torch.jit.TracerWarning)
                self.graph = torch.jit.freeze(torch.jit.trace(flat, inputs, check_trace=False))
        # without the profiling executor, which would profile and re-optimise the graph for every
        # new batch size and length (~50 ms each) and gains nothing on these ops
        with torch.jit.optimized_execution(False):
            return self.graph(*inputs)
