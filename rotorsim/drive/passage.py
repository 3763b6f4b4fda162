"""Did the drive take the rotor through its critical speeds?  The verdict of a torque-driven run.

For each forward critical speed W_c the run comes near, the *band* is W_c (1 -+ b) (b = ``band``,
default 5 %):

- the rotor *passes* W_c when its speed, having entered the band from below, leaves it above;
  ``time_to_pass`` is the time from entering to leaving, ``mean_power`` and ``peak_power`` the motor's
  power over that time (what crossing the critical costs);
- it is *captured* at W_c (the Sommerfeld effect) when, over the last ``capture_time`` of the run
  (default: its last quarter), with the drive at full supply (its ramp over), the speed held steady
  (varying by less than :data:`STEADY` of W_c) inside W_c's band, although the drive alone would run
  past it: its *free speed* (where its net torque at full supply falls to zero,
  :meth:`rotorsim.drive.curves.Drive.free_speed`) is above the band.  The motor's torque is spent on the
  vibration, not on speed;
- it has *settled* at the drive's own top speed when it held steady at full supply but not so (no band
  holds it, or the drive's free speed is inside or below the band it is in);
- otherwise the run ended before deciding (``captured`` false, ``time_to_pass`` None: run it longer).

A critical speed whose band the run starts in or above is not judged.  ``held_share`` reports the
vibration's share of the motor's torque over the last ``capture_time`` (the unbalances' reaction torque
over the motor's), whatever the verdict.

>>> t = np.linspace(0.0, 10.0, 1001)
>>> p = passages(t, 90.0 + 2.0 * t, np.full_like(t, 0.5), np.zeros_like(t), np.ones_like(t), [100.0])
>>> p.captured, round(p.crossings[0].time_to_pass, 12)      # in the band 95 .. 105 from t = 2.5 to 7.5 s
(False, 5.0)
>>> rise = np.minimum(80.0 + 10.0 * t, 97.0)                 # up to 97 rad/s by t = 1.7 s, then held
>>> held = passages(t, rise, np.full_like(t, 2.0), np.full_like(t, -1.9), np.ones_like(t), [100.0], free_speed=150.0)
>>> held.captured, held.captured_near, held.settled_at
(True, 100.0, None)
>>> own = passages(t, rise, np.full_like(t, 0.1), np.zeros_like(t), np.ones_like(t), [100.0], free_speed=97.0)
>>> own.captured, own.settled_at
(False, 97.0)
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: The half-width of the band around a critical speed, as a fraction of it.
BAND = 0.05
#: The dwell that makes a capture, as a fraction of the run's duration (the last quarter).
CAPTURE_FRACTION = 0.25
#: A held speed varies over the dwell by less than this fraction of the critical speed.
STEADY = 0.01


@dataclass(frozen=True)
class Crossing:
    """One critical speed met by the run: when its band was entered and left (None: not left)."""

    critical: float
    entered: float
    left: float | None
    mean_power: float
    peak_power: float

    @property
    def time_to_pass(self) -> float | None:
        return None if self.left is None else self.left - self.entered

    def to_dict(self) -> dict:
        return {"critical": self.critical, "entered": self.entered, "left": self.left,
                "time_to_pass": self.time_to_pass, "mean_power": self.mean_power, "peak_power": self.peak_power}


@dataclass(frozen=True)
class Passage:
    """The verdict of one run: its crossings in order, whether it was captured (at which critical) or settled at the
    drive's own top speed, the drive's free speed (None: unknown or unbounded) and the vibration's share."""

    crossings: tuple[Crossing, ...]
    captured_near: float | None
    band: float
    capture_time: float
    final_speed: float
    held_share: float
    settled_at: float | None = None
    free_speed: float | None = None

    @property
    def captured(self) -> bool:
        return self.captured_near is not None

    @property
    def time_to_pass(self) -> float | None:
        """The time to pass the first critical speed the run met (None: not passed, or none met)."""
        return self.crossings[0].time_to_pass if self.crossings else None


def passages(t: np.ndarray, speed: np.ndarray, motor_torque: np.ndarray, unbalance_torque: np.ndarray,
             supply: np.ndarray, criticals, band: float = BAND, capture_time: float | None = None,
             free_speed: float | None = None) -> Passage:
    """The crossings and the verdict of a run sampled at ``t`` (speed rad/s, motor and unbalance torque N m, supply
    fraction), for the forward critical speeds ``criticals`` (rad/s) and the drive's ``free_speed`` (module
    docstring)."""
    if capture_time is None:
        capture_time = CAPTURE_FRACTION * float(t[-1] - t[0])
    judged = sorted(float(w) for w in criticals if w * (1 - band) > speed[0])
    power = motor_torque * speed
    crossings = []
    for wc in judged:
        low, high = wc * (1 - band), wc * (1 + band)
        inside = np.flatnonzero(speed >= low)
        if not len(inside):
            break
        i = int(inside[0])
        above = np.flatnonzero(speed[i:] > high)
        j = i + int(above[0]) if len(above) else None
        span = slice(i, (j if j is not None else len(t) - 1) + 1)
        crossings.append(Crossing(wc, _at(t, speed, i, low), None if j is None else _at(t, speed, j, high),
                                  float(np.mean(power[span])), float(np.max(power[span]))))
        if j is None:
            break
    last = t >= t[-1] - capture_time
    motor = float(np.mean(motor_torque[last]))
    share = float(-np.mean(unbalance_torque[last]) / motor) if motor > 0 else 0.0
    held = speed[last]
    level = float(np.mean(held))
    captured = settled = None
    if t[-1] - t[0] >= capture_time and np.all(supply[last] >= 1.0) and np.ptp(held) < STEADY * max(level, 1e-300):
        holding = [wc for wc in judged if wc * (1 - band) <= level < wc * (1 + band)]
        if holding and (free_speed is None or free_speed > holding[0] * (1 + band)):
            captured = holding[0]
        else:
            settled = level
    return Passage(tuple(crossings), captured, band, float(capture_time), float(speed[-1]), share, settled,
                   free_speed)


def _at(t, speed, i: int, level: float) -> float:
    """The time the speed reached ``level`` between samples i - 1 and i (linear between them)."""
    if i == 0 or speed[i] == speed[i - 1]:
        return float(t[i])
    return float(t[i - 1] + (t[i] - t[i - 1]) * (level - speed[i - 1]) / (speed[i] - speed[i - 1]))
