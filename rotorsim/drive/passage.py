"""Did the drive take the rotor through its critical speeds?  The verdict of a torque-driven run.

For each forward critical speed W_c the run comes near, the *band* is W_c (1 -+ b) (b = ``band``,
default 5 %):

- the rotor *passes* W_c when its speed, having entered the band from below, leaves it above;
  ``time_to_pass`` is the time from entering to leaving, ``mean_power`` and ``peak_power`` the motor's
  power over that time (what crossing the critical costs);
- it is *captured* below W_c (the Sommerfeld effect) when, over the last ``capture_time`` of the run
  (default: its last quarter), with the drive at full supply (its ramp over), the speed held steady
  (varying by less than :data:`STEADY` of W_c) below the top of W_c's band while the vibration took
  at least :data:`HELD` of the motor's torque (the unbalances' reaction torque): the motor's torque is
  spent on the vibration, not on speed.  W_c is the lowest critical speed whose band's top is above
  the held speed.  A speed held where the vibration takes little (the motor's own no-load speed, or
  its load) is not a capture;
- otherwise the run ended before deciding (``captured`` false, ``time_to_pass`` None: run it longer).

>>> t = np.linspace(0.0, 10.0, 1001)
>>> p = passages(t, 90.0 + 2.0 * t, np.full_like(t, 0.5), np.zeros_like(t), np.ones_like(t), [100.0])
>>> p.captured, round(p.crossings[0].time_to_pass, 12)      # in the band 95 .. 105 from t = 2.5 to 7.5 s
(False, 5.0)
>>> held = passages(t, np.full_like(t, 97.0), np.full_like(t, 2.0), np.full_like(t, -1.9), np.ones_like(t), [100.0])
>>> held.captured, held.captured_near
(True, 100.0)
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
#: ... while the vibration takes at least this fraction of the motor's torque.
HELD = 0.5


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
    """The verdict of one run: its crossings in order, and whether it was captured (and below which critical)."""

    crossings: tuple[Crossing, ...]
    captured_near: float | None
    band: float
    capture_time: float
    final_speed: float
    held_share: float        # the vibration's share of the motor's torque over the last capture_time

    @property
    def captured(self) -> bool:
        return self.captured_near is not None

    @property
    def time_to_pass(self) -> float | None:
        """The time to pass the first critical speed the run met (None: not passed, or none met)."""
        return self.crossings[0].time_to_pass if self.crossings else None


def passages(t: np.ndarray, speed: np.ndarray, motor_torque: np.ndarray, unbalance_torque: np.ndarray,
             supply: np.ndarray, criticals, band: float = BAND, capture_time: float | None = None) -> Passage:
    """The crossings and the capture verdict of a run sampled at ``t`` (speed rad/s, motor and unbalance torque
    N m, supply fraction), for the forward critical speeds ``criticals`` (rad/s; module docstring)."""
    if capture_time is None:
        capture_time = CAPTURE_FRACTION * float(t[-1] - t[0])
    power = motor_torque * speed
    crossings = []
    for wc in sorted(float(w) for w in criticals):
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
    next_up = [float(w) for w in sorted(criticals) if w * (1 + band) > held.max()]
    captured = None
    if (next_up and t[-1] - t[0] >= capture_time and np.all(supply[last] >= 1.0) and share >= HELD
            and np.ptp(held) < STEADY * next_up[0]):
        captured = next_up[0]
    return Passage(tuple(crossings), captured, band, float(capture_time), float(speed[-1]), share)


def _at(t, speed, i: int, level: float) -> float:
    """The time the speed reached ``level`` between samples i - 1 and i (linear between them)."""
    if i == 0 or speed[i] == speed[i - 1]:
        return float(t[i])
    return float(t[i - 1] + (t[i] - t[i - 1]) * (level - speed[i - 1]) / (speed[i] - speed[i - 1]))
