"""Noise schedule and samplers, in the shape of the diffusers schedulers: ``set_timesteps(n)``,
then ``step(x0_prediction, i, sample)`` for each of the chosen timesteps in turn.

The model predicts clean motion x0 (see ``model.py``); both samplers here are deterministic
and work from that prediction directly.
"""

from __future__ import annotations

import math

import torch


def cosine_alphas_cumprod(num_steps: int = 1000, s: float = 0.008) -> torch.Tensor:
    """The cosine schedule of Nichol & Dhariwal (2021): alpha_bar(t) = cos^2(((t/T + s)/(1 + s)) pi/2)."""
    t = torch.linspace(0, num_steps, num_steps + 1, dtype=torch.float64) / num_steps
    f = torch.cos((t + s) / (1 + s) * math.pi / 2) ** 2
    alphas = (f[1:] / f[:-1]).clamp(min=1e-4, max=1.0)  # clamp as in the paper: no step removes all signal
    return torch.cumprod(alphas, 0).float()


class Schedule:
    def __init__(self, num_train_steps: int = 1000):
        self.num_train_steps = num_train_steps
        self.alphas_cumprod = cosine_alphas_cumprod(num_train_steps)

    def add_noise(self, x0: torch.Tensor, noise: torch.Tensor, t: torch.Tensor) -> torch.Tensor:
        ab = self.alphas_cumprod.to(x0.device)[t].view(-1, *([1] * (x0.dim() - 1)))
        return ab.sqrt() * x0 + (1 - ab).sqrt() * noise


class _Sampler:
    def __init__(self, schedule: Schedule):
        self.schedule = schedule
        self.timesteps = torch.empty(0, dtype=torch.long)

    def step(self, x0: torch.Tensor, i: int, sample: torch.Tensor) -> torch.Tensor:
        """The sample at the next of ``timesteps`` from the one at step ``i`` and its x0 prediction."""
        raise NotImplementedError

    def set_timesteps(self, num_steps: int) -> None:
        if not 1 <= num_steps <= self.schedule.num_train_steps:
            raise ValueError(f"steps must be in 1..{self.schedule.num_train_steps}, got {num_steps}")
        # "trailing" spacing as in diffusers: evenly spaced from the noisiest training step, the
        # last at n / num_steps - 1, from where the final step lands on the clean sample; spacing
        # down to t = 0 instead would spend the last model call on a sample with no noise left
        n = self.schedule.num_train_steps
        self.timesteps = (torch.round(torch.arange(n, 0, -n / num_steps)) - 1).long()[:num_steps]

    def _ab(self, i: int) -> torch.Tensor:
        """alpha_bar after step i (1.0 past the last step: the clean sample)."""
        if i + 1 >= len(self.timesteps):
            return torch.tensor(1.0)
        return self.schedule.alphas_cumprod[self.timesteps[i + 1]]


class DDIMSampler(_Sampler):
    """DDIM with eta = 0 (Song et al. 2021): deterministic, first order."""

    def step(self, x0: torch.Tensor, i: int, sample: torch.Tensor) -> torch.Tensor:
        ab_t = self.schedule.alphas_cumprod[self.timesteps[i]]
        ab_prev = self._ab(i)
        eps = (sample - ab_t.sqrt() * x0) / (1 - ab_t).sqrt()
        return ab_prev.sqrt() * x0 + (1 - ab_prev).sqrt() * eps


class DPMSolverPP2M(_Sampler):
    """DPM-Solver++(2M) (Lu et al. 2022), data-prediction form: second order from the previous
    step's x0 prediction, which keeps 10-20 steps close to many-step quality."""

    def set_timesteps(self, num_steps: int) -> None:
        super().set_timesteps(num_steps)
        self._prev_x0: torch.Tensor | None = None
        self._prev_h: float | None = None

    @staticmethod
    def _lambda(ab: torch.Tensor) -> float:
        return 0.5 * math.log(float(ab) / (1 - float(ab)))

    def step(self, x0: torch.Tensor, i: int, sample: torch.Tensor) -> torch.Tensor:
        ab_t, ab_next = self.schedule.alphas_cumprod[self.timesteps[i]], self._ab(i)
        if float(ab_next) >= 1.0:  # the last step lands on the prediction itself
            return x0
        sigma_t, sigma_n = (1 - ab_t).sqrt(), (1 - ab_next).sqrt()
        alpha_n = ab_next.sqrt()
        h = self._lambda(ab_next) - self._lambda(ab_t)
        d = x0
        if self._prev_x0 is not None and self._prev_h is not None:
            r = self._prev_h / h
            d = (1 + 1 / (2 * r)) * x0 - (1 / (2 * r)) * self._prev_x0
        self._prev_x0, self._prev_h = x0, h
        return (sigma_n / sigma_t) * sample - alpha_n * math.expm1(-h) * d


SAMPLERS = {"ddim": DDIMSampler, "dpmpp": DPMSolverPP2M}
