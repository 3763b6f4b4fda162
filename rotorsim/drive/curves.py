"""A drive's torque-speed curve: what the motor gives at spin speed Omega and time t (docs/torque-drive.md).

Three curves, each at full supply and scaled by the supply fraction s(t) of its ramp
(:meth:`Drive.supply`: rising linearly from ``start_supply`` to 1 over ``ramp`` seconds):

- :class:`DCMotor`, the linear DC motor T = T_s (s - Omega / Omega_0): a lower armature voltage
  s V lowers the stall torque and the no-load speed alike, the slope -T_s / Omega_0 stays;
- :class:`TableCurve`, a measured T(Omega) (PCHIP through the points, shape-preserving), times s;
  beyond its last speed the torque holds its last value (:meth:`TableCurve.beyond` says so);
- :class:`InductionMotor`, Kloss's curve T = 2 T_b x x_b / (x^2 + x_b^2) in the slip speed
  x = s Omega_s - Omega, x_b = s_b Omega_s: a frequency converter at constant V/f moves the
  synchronous speed with s and keeps the breakdown torque and breakdown slip speed.

Each gives the torque and its derivative dT/dOmega (the run's step is linearly implicit in the
spin speed, rotorsim.drive.stepper).

>>> m = DCMotor(stall_torque=10.0, no_load_speed=200.0)
>>> m.torque(100.0, 1.0), m.slope(100.0, 1.0)
(5.0, -0.05)
>>> k = InductionMotor(breakdown_torque=20.0, synchronous_speed=300.0, breakdown_slip=0.2)
>>> round(k.torque(300.0 - 60.0, 1.0), 12)   # at the breakdown slip speed: the breakdown torque
20.0
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
from scipy.interpolate import PchipInterpolator
from scipy.optimize import brentq

from ..errors import InputError
from ..polar_inertia import polar_inertia


class DriveError(InputError):
    """A drive that cannot be used as given (names the key and the value)."""


def _positive(name: str, value: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (math.isfinite(value) and value > 0):
        raise DriveError(f"{name} must be finite and > 0, got {value!r}")
    return float(value)


def _non_negative(name: str, value: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (math.isfinite(value) and value >= 0):
        raise DriveError(f"{name} must be finite and >= 0, got {value!r}")
    return float(value)


@dataclass(frozen=True)
class DCMotor:
    """T = stall_torque (s - Omega / no_load_speed) (N m; speeds in rad/s)."""

    #: Its kind's name (drive files, FMUs) and its numbers, in order (the FMUs' curve parameters).
    KIND: ClassVar[str] = "dc"
    PARAMETERS: ClassVar[tuple[str, ...]] = ("stall_torque", "no_load_speed")

    stall_torque: float
    no_load_speed: float

    def __post_init__(self):
        _positive("stall_torque", self.stall_torque)
        _positive("no_load_speed", self.no_load_speed)

    def torque(self, speed: float, supply: float) -> float:
        return self.stall_torque * (supply - speed / self.no_load_speed)

    def slope(self, speed: float, supply: float) -> float:
        return -self.stall_torque / self.no_load_speed

    def top_speed(self) -> float:
        """The speed above which the curve gives no more torque (its no-load speed)."""
        return self.no_load_speed


@dataclass(frozen=True)
class InductionMotor:
    """Kloss's curve: breakdown_torque (N m) at slip breakdown_slip of synchronous_speed (rad/s)."""

    KIND: ClassVar[str] = "induction"
    PARAMETERS: ClassVar[tuple[str, ...]] = ("breakdown_torque", "synchronous_speed", "breakdown_slip")

    breakdown_torque: float
    synchronous_speed: float
    breakdown_slip: float

    def __post_init__(self):
        _positive("breakdown_torque", self.breakdown_torque)
        _positive("synchronous_speed", self.synchronous_speed)
        _positive("breakdown_slip", self.breakdown_slip)
        if self.breakdown_slip >= 1:
            raise DriveError(f"breakdown_slip must be < 1 (a fraction of the synchronous speed), "
                             f"got {self.breakdown_slip!r}")

    @property
    def _xb(self) -> float:
        return self.breakdown_slip * self.synchronous_speed

    def torque(self, speed: float, supply: float) -> float:
        x, xb = supply * self.synchronous_speed - speed, self._xb
        return 2 * self.breakdown_torque * x * xb / (x * x + xb * xb)

    def slope(self, speed: float, supply: float) -> float:
        x, xb = supply * self.synchronous_speed - speed, self._xb
        return -2 * self.breakdown_torque * xb * (xb * xb - x * x) / (x * x + xb * xb) ** 2

    def top_speed(self) -> float:
        return self.synchronous_speed


@dataclass(frozen=True)
class TableCurve:
    """T(Omega) through the points (``speed`` strictly increasing from <= 0 ... rad/s, ``torque`` N m)."""

    KIND: ClassVar[str] = "table"
    PARAMETERS: ClassVar[tuple[str, ...]] = ()         # its points go in an FMU's resource, not its parameters

    speed: tuple[float, ...]
    torque_values: tuple[float, ...]
    _curve: PchipInterpolator = field(init=False, repr=False, compare=False)
    _slope: PchipInterpolator = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        w = np.asarray(self.speed, dtype=float)
        t = np.asarray(self.torque_values, dtype=float)
        if w.ndim != 1 or len(w) < 2 or w.shape != t.shape:
            raise DriveError(f"speed and torque must be arrays of the same length (>= 2), got {len(w)} speeds and "
                             f"{len(t)} torques")
        if not (np.all(np.isfinite(w)) and np.all(np.isfinite(t))):
            raise DriveError("speed and torque must be finite numbers")
        falls = np.flatnonzero(np.diff(w) <= 0)
        if len(falls):
            i = int(falls[0])
            raise DriveError(f"speed must increase strictly, got speed[{i}] = {w[i]:g} then speed[{i + 1}] = "
                             f"{w[i + 1]:g} rad/s")
        if w[0] != 0:
            raise DriveError(f"speed must start at 0 (the drive starts from rest), got {w[0]:g} rad/s")
        curve = PchipInterpolator(w, t, extrapolate=False)
        object.__setattr__(self, "_curve", curve)
        object.__setattr__(self, "_slope", curve.derivative())

    @property
    def pieces(self) -> np.ndarray:
        """Its PCHIP's polynomial pieces (n_points - 1, 4), highest power first in the offset from each piece's
        first speed: what the FMUs evaluate (c/drive_curve.c)."""
        return np.ascontiguousarray(self._curve.c.T)

    def _clip(self, speed: float) -> float:
        return min(max(speed, self.speed[0]), self.speed[-1])

    def torque(self, speed: float, supply: float) -> float:
        return supply * float(self._curve(self._clip(speed)))

    def slope(self, speed: float, supply: float) -> float:
        if not self.speed[0] <= speed <= self.speed[-1]:
            return 0.0
        return supply * float(self._slope(speed))

    def top_speed(self) -> float:
        return self.speed[-1]

    def beyond(self, speed: float) -> bool:
        """True where the table says nothing: the torque is held at the end value there."""
        return not self.speed[0] <= speed <= self.speed[-1]


Curve = DCMotor | TableCurve | InductionMotor


@dataclass(frozen=True)
class Drive:
    """A motor and its load: ``curve``, the load torque (N m, constant, against the spin), the viscous drag
    (N m s), the motor's own polar inertia (kg m^2, added to the rotor's), and the supply ramp.

    The torque the rotor receives is curve(Omega, s(t)) - load_torque - drag Omega
    (:meth:`net_torque`)."""

    curve: Curve
    load_torque: float = 0.0
    drag: float = 0.0
    inertia: float = 0.0
    ramp: float = 0.0
    start_supply: float = 1.0
    name: str = "drive"

    def __post_init__(self):
        _non_negative("load_torque", self.load_torque)
        _non_negative("drag", self.drag)
        _non_negative("inertia", self.inertia)
        _non_negative("ramp", self.ramp)
        _non_negative("start_supply", self.start_supply)
        if self.start_supply > 1:
            raise DriveError(f"start_supply must be a fraction of the full supply (0 .. 1), got {self.start_supply!r}")
        if self.start_supply != 1.0 and self.ramp == 0:
            raise DriveError(f"start_supply = {self.start_supply!r} is where a supply ramp starts: give its ramp (s) "
                             "too")

    @property
    def kind(self) -> str:
        return self.curve.KIND

    def supply(self, t: float) -> float:
        """The supply fraction s(t): start_supply rising linearly to 1 over ``ramp`` seconds."""
        if self.ramp <= 0 or t >= self.ramp:
            return 1.0
        return self.start_supply + (1.0 - self.start_supply) * max(t, 0.0) / self.ramp

    def motor_torque(self, speed: float, t: float) -> float:
        """The motor's torque (N m) at ``speed`` (rad/s) and time ``t`` (s)."""
        return self.curve.torque(speed, self.supply(t))

    def net_torque(self, speed: float, t: float) -> tuple[float, float]:
        """The torque the rotor gets (motor - load - drag) and its derivative in the speed."""
        s = self.supply(t)
        return (self.curve.torque(speed, s) - self.load_torque - self.drag * speed,
                self.curve.slope(speed, s) - self.drag)

    def beyond_table(self, top: float) -> float | None:
        """``top`` (the highest speed a run reached) when the curve is a table that ends below it (its torque held
        at the end value there), else None."""
        return top if isinstance(self.curve, TableCurve) and self.curve.beyond(top) else None

    def total_inertia(self, rotor) -> float:
        """J: ``rotor``'s polar inertia (rotorsim.polar_inertia) and the motor's own (kg m^2)."""
        return polar_inertia(rotor) + self.inertia

    def full_supply_torque(self, speed: float) -> float:
        """The net torque (motor - load - drag) at ``speed`` at full supply (N m)."""
        return self.curve.torque(speed, 1.0) - self.load_torque - self.drag * speed

    def free_speed(self, start: float = 0.0) -> float | None:
        """The speed above ``start`` where the net torque at full supply falls to zero: where the bare rotor would
        settle (rad/s); None where it stays positive up to the curve's top speed (a table whose end torque exceeds
        the load: its held end value drives on)."""
        top = max(self.curve.top_speed(), start)
        net = self.full_supply_torque
        if net(top) > 0:
            return None
        grid = np.linspace(start, top, 201)
        values = np.array([net(w) for w in grid])
        first = int(np.flatnonzero(values <= 0)[0])
        if first == 0:
            return float(start)
        return float(brentq(net, grid[first - 1], grid[first], xtol=1e-12 * max(top, 1.0)))

    def check_start(self, speed: float) -> None:
        """Refuse a drive that can never start: its torque at ``speed`` at full supply does not exceed the load
        (a rotor started where the motor cannot hold it would run backwards)."""
        full = self.curve.torque(speed, 1.0)
        resisting = self.load_torque + self.drag * speed
        if full <= resisting and speed > 0:
            raise DriveError(f"the start speed {speed:g} rad/s is at or above the drive's own top speed (its torque "
                             f"at full supply, {full:.6g} N m, does not exceed the load, {resisting:.6g} N m): start "
                             "lower")
        if full <= resisting:
            raise DriveError(f"the motor's torque at {speed:g} rad/s at full supply, {full:.6g} N m, does not exceed "
                             f"the load ({resisting:.6g} N m): it can never start")
        start = self.motor_torque(speed, 0.0)
        if start < resisting:
            raise DriveError(f"the motor's torque at the start (supply {self.supply(0.0):g}, {speed:g} rad/s), "
                             f"{start:.6g} N m, is below the load ({resisting:.6g} N m): the rotor would turn "
                             "backwards; raise start_supply")
