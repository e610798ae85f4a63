"""The sampler's settings that every entry point shares (the API, the CLI's options, the server),
in a module that imports neither numpy nor torch, so that the CLI can show them without loading
either (``textmotion --version`` and ``--help`` start in a fraction of a second)."""

# DPM-Solver++ steps. Fewer cost less and scored the same at the default settings (2026-12-17, 215
# held-out captions: 94.4% at 4, 5 and 6 steps, 93.5% at 8), but their first draws are worse
# (344 captions: 81.1% at 4, 83.1% at 5, 84.0% at 6, 85.5% at 8) and at 5 steps five throws came
# out right in 45% of the compose evaluation's draws against 100%. Without guidance a step is one
# UNet pass (guidance 1.5 gained nothing; simultaneous tracks use TRACK_GUIDANCE).
DEFAULT_STEPS = 8
DEFAULT_GUIDANCE = 1.0
DEFAULT_SAMPLER = "dpmpp"
# the samplers of ``diffusion.schedule.SAMPLERS`` (a test keeps the two equal)
SAMPLER_NAMES = ("ddim", "dpmpp")
# At most this many draws per motion asked for: one first, and where it fails the rule checks of
# what the words asked (``choice``), the rest in one batch, keeping the first that passes.
DEFAULT_CANDIDATES = 8
# Simultaneous tracks ("walk while waving") are each sampled with this classifier-free guidance
# unless one is given. It was chosen on the 22 simultaneous prompts of eval/compose_eval.py (4
# samples each, one draw: 45% of tracks right at guidance 1, 64% at 3, 66% at 4, 56% at 5) for an
# earlier checkpoint, and not re-tuned since: on 12 other prompts (2 samples each) the shipped
# model passed 13 of 24 at the default settings at guidance 3 and at 5 alike.
TRACK_GUIDANCE = 3.0
