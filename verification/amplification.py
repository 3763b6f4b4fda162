"""The amplification factor of each critical-speed check: measured from its run-ups, predicted by the damping.

Measured: the API 684 AF (:mod:`rotorsim.diagnostics.api684`) of the tracked
component of each run at the observed node: order 1/|n| (1X for n = +-1,
the order the excitation of ratio n has), forward for forward checks and
backward for backward ones (:func:`rotorsim.diagnostics.track_run`).  None
when the response does not fall to 1/sqrt(2) of its peak inside the window.

Predicted: 1/(2 zeta) (light damping; docs/diagnostics.md, section 4), zeta of
the damped mode (:func:`rotorsim.amb_sampled.damped_modes`: the sampled system's
with digital AMBs) at the critical spin speed
whose whirl is in the check's direction and whose damped frequency is closest
to the critical whirl frequency.  None, with the reason, when that mode is
not damped (zeta <= 0: an undamped or an unstable mode has no finite AF).

A sweep fast compared with the mode's decay broadens and lowers the peak, so
the measured AF falls below 1/(2 zeta); on the damped Example 2 (zeta = 1 %)
the verifier's default sweep reads AF ~ 36 against 50 (docs/diagnostics.md).
"""
from __future__ import annotations

from dataclasses import dataclass

from rotorsim.amb_sampled import damped_modes
from rotorsim.assembly import Model
from rotorsim.diagnostics import DiagnosticsError, track_run, track_summary
from rotorsim.simulation import RunupResult
from rotorsim.speed_system import whirls


@dataclass(frozen=True)
class Amplification:
    """Measured AF of the run-up and the run-down (None: no half-power points), the predicted
    1/(2 zeta) (None: ``reason`` says why) and the zeta of the damped mode it came from."""

    measured_up: float | None
    measured_down: float | None
    predicted: float | None
    zeta: float
    reason: str | None = None

    @property
    def measured(self) -> float | None:
        """The mean of the two runs' AF (either alone if the other has none; None if neither)."""
        found = [a for a in (self.measured_up, self.measured_down) if a is not None]
        return sum(found) / len(found) if found else None

    @property
    def error_pct(self) -> float | None:
        """Measured (mean) against predicted, in %."""
        if self.measured is None or self.predicted is None:
            return None
        return 100 * (self.measured / self.predicted - 1)

    def to_dict(self) -> dict:
        return {"measured_af": self.measured, "measured_af_runs": [self.measured_up, self.measured_down],
                "predicted_af": self.predicted, "af_error_pct": self.error_pct, "af_zeta": self.zeta,
                **({} if self.reason is None else {"af_reason": self.reason})}


def damped_zeta(model: Model, spin: float, whirl: float, modes: int, direction: str | None = None) -> float:
    """zeta of the damped mode at ``spin`` (rad/s) whose damped frequency is closest to ``whirl``,
    among those whirling in ``direction`` (all if None or if none does)."""
    found = damped_modes(model, spin, modes)
    pick = [m for m in found if whirls(m.direction, direction)] or list(found)
    return min(pick, key=lambda m: abs(m.frequency - whirl)).damping_ratio


def measured_af(run: RunupResult, node: int, ratio: float, direction: str) -> float | None:
    """The AF of the order-1/|ratio| ``direction`` component of ``run`` at ``node`` (None for a run too short
    to track)."""
    try:
        summary = track_summary(track_run(run, node, order=1 / abs(ratio)))
    except DiagnosticsError:
        return None
    return summary[direction]["amplification_factor"]


def amplification(model: Model, runs: tuple[RunupResult, RunupResult], node: int, spin: float, ratio: float,
                  direction: str, modes: int) -> Amplification:
    """The AF of one check: its two ``runs`` at ``node`` against the damped mode at ``spin``."""
    zeta = damped_zeta(model, spin, spin / abs(ratio), modes, direction)
    up, down = (measured_af(r, node, ratio, direction) for r in runs)
    if zeta <= 0:
        return Amplification(up, down, None, zeta, f"the damped mode has zeta = {zeta:.3g} <= 0: no finite AF")
    return Amplification(up, down, 1 / (2 * zeta), zeta)
