"""What a physics check returns, the thresholds its verdicts use, and the report of all of them."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path

from . import FALL_DROP

THRESHOLDS = {
    "velocity_slack": 1.02,  # velocity limit violations beyond 2% (finite differences are noisy)
    # with the pelvis held at standing height a bent stance leg tips its toes into the floor a few
    # centimetres (a real robot would lower its pelvis): only deeper is a planted foot
    "foot_penetration_m": 0.06,
    "tracking_rmse_rad": 0.15,  # per joint, dynamic replay
    "saturation_share": 0.2,  # share of time a motor may sit at its effort limit
    "fall_drop_m": FALL_DROP,  # the pelvis this far below the grounded motion's: a fall
    "fall_tilt_rad": 0.6,  # the pelvis tilted this much beyond the grounded motion's pitch: a fall
    "com_outside_share": 0.1,  # share of frames the CoM may be outside the support polygon
    "cop_edge_m": 0.01,  # a centre of pressure this close to the support's edge: the foot starts to roll
}


@dataclass
class CheckResult:
    name: str
    passed: bool
    summary: str
    details: dict = field(default_factory=dict)


@dataclass
class ValidationReport:
    text: str
    duration_s: float
    checks: list[CheckResult]
    stance: str = ""  # what ``stance`` decided: standing, seated, one_leg or locomotion
    stance_why: str = ""

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)

    def check(self, name: str) -> CheckResult:
        return next(c for c in self.checks if c.name == name)

    def to_dict(self) -> dict:
        return {
            "text": self.text,
            "duration_s": self.duration_s,
            "passed": self.passed,
            "stance": self.stance,
            "stance_why": self.stance_why,
            "thresholds": THRESHOLDS,
            "checks": [asdict(c) for c in self.checks],
        }


def format_report(report: ValidationReport, title: str | None = None) -> str:
    head = f"{title}: " if title else ""
    lines = [f'{head}"{report.text}" ({report.duration_s:.2f} s): {"PASS" if report.passed else "FAIL"}']
    if report.stance:
        skipped = (
            "; standing replay skipped"
            if report.stance == "locomotion" and "standing" not in [c.name for c in report.checks]
            else ""
        )
        lines.append(f"  stance     {report.stance}: {report.stance_why}{skipped}")
    for c in report.checks:
        lines.append(f"  {c.name:<10} {'ok  ' if c.passed else 'FAIL'}  {c.summary}")
    return "\n".join(lines)


def write_json(reports: list[ValidationReport], path: str | Path) -> None:
    from .. import atomic

    data = reports[0].to_dict() if len(reports) == 1 else {"motions": [r.to_dict() for r in reports]}
    atomic.write_json(path, data)
