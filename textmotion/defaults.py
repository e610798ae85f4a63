"""The sampler's settings that every entry point shares (the API, the CLI's options, the server),
in a module that imports neither numpy nor torch, so that the CLI can show them without loading
either (``textmotion --version`` and ``--help`` start in a fraction of a second)."""

# DPM-Solver++ steps: fewer cost less, but their first draws are worse, and the candidates then
# cost more draws. Without guidance a step is one UNet pass (simultaneous tracks use
# TRACK_GUIDANCE).
DEFAULT_STEPS = 8
DEFAULT_GUIDANCE = 1.0
DEFAULT_SAMPLER = "dpmpp"
# the samplers of ``diffusion.schedule.SAMPLERS`` (a test keeps the two equal)
SAMPLER_NAMES = ("ddim", "dpmpp")
# Every raw draw passes a zero-phase low-pass filter at this frequency (``motion.low_pass``): the
# sampler's frames jitter where the data's are smooth (mean jerk 82.8 rad/s^3 on the held-out
# captions against the data's 44.1), and the fastest actions (a quick clap, a foot tap, a throw's
# release) live below 4 Hz, which it keeps whole (a Gaussian of the same jerk cut a 3-Hz move by 11%).
LOW_PASS_HZ = 6.0
# At most this many draws per motion asked for: one first, and where it fails the rule checks of
# what the words asked (``choice``), the rest in one batch, keeping the first that passes.
DEFAULT_CANDIDATES = 8
# Simultaneous tracks ("walk while waving") are each sampled with this classifier-free guidance
# unless one is given: each track's text must drive its joints against the others' (chosen on the
# simultaneous prompts of eval/compose_eval.py).
TRACK_GUIDANCE = 3.0
