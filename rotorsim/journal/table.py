"""A journal bearing's coefficients tabulated against spin speed, at its equilibrium under its load.

For each speed Omega (ascending; each equilibrium starts from the previous one) the dimensionless load
w = W / (Omega mu R L (R/C)^2) (:attr:`JournalBearing.force_scale`) fixes the equilibrium
(:func:`rotorsim.journal.equilibrium.carried`), and the eight coefficients follow from K = -df/de and
B = -df/dv (:mod:`rotorsim.journal.film`):

    k = Omega mu R L (R/C)^2 K / C,    c = mu R L (R/C)^2 B / C,

in bearing axes x horizontal, y up, the rotor file's sign convention (f_x = -(kxx x + kxy y) - ...).
The friction power is T Omega with T = (mu Omega R^3 L / C) times the dimensionless torque.  The
result becomes a :class:`~rotorsim.model.BearingTable` (PCHIP in speed, as typed tables are).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..bearings import COEFFICIENTS
from ..model import BearingTable
from .equilibrium import EPS_MAX, LiftOffError, carried
from .short import ShortFilm
from .spec import JournalBearing


def film_model(bearing: JournalBearing):
    """The film model the bearing asks for (its length ratio L/D, and for the finite model its grid)."""
    ratio = bearing.length / bearing.diameter
    if bearing.model == "short":
        return ShortFilm(ratio)
    from .finite import FiniteFilm  # here: the short model needs no sparse solver
    return FiniteFilm(ratio, bearing.grid, bearing.cavitation)


@dataclass(frozen=True, eq=False)
class JournalTable:
    """Per speed (rad/s): Sommerfeld number, eccentricity ratio, attitude angle (deg), journal position
    x, y (m, from the bearing centre), minimum film (m), friction power (W), largest pressure (Pa), and the
    coefficients (N/m, N s/m) by name; ``lift_off``: the speed (rad/s) below which the film cannot carry the
    load (:func:`lift_off_speed`)."""

    bearing: JournalBearing
    load: float
    lift_off: float
    speeds: np.ndarray
    sommerfeld: np.ndarray
    eccentricity: np.ndarray
    attitude_deg: np.ndarray
    x: np.ndarray
    y: np.ndarray
    min_film: np.ndarray
    power_loss: np.ndarray
    max_pressure: np.ndarray
    coefficients: dict

    def bearing_table(self) -> BearingTable:
        """The coefficients as the rotor's speed-dependent bearing table."""
        one = len(self.speeds) == 1
        values: dict[str, Any] = {name: float(self.coefficients[name][0]) if one
                                  else tuple(float(v) for v in self.coefficients[name]) for name in COEFFICIENTS}
        return BearingTable(**values, speed=() if one else tuple(float(s) for s in self.speeds))


def lift_off_speed(bearing: JournalBearing, load: float, film=None) -> float:
    """The speed (rad/s) below which the film cannot carry ``load`` (N): where the equilibrium reaches
    eps = EPS_MAX (w Omega is constant: Omega = W / (force_scale |f(EPS_MAX)|))."""
    film = film or film_model(bearing)
    return load / (bearing.force_scale * float(np.linalg.norm(film.state(EPS_MAX, 0.0).force)))


def tabulate(bearing: JournalBearing, speeds, load: float, film=None, lift_off: float | None = None) -> JournalTable:
    """The bearing's equilibrium and coefficients at each of ``speeds`` (rad/s, > 0, ascending) under
    ``load`` (N, along ``bearing.load_angle``).  Raises :class:`LiftOffError` naming the lift-off speed when
    a speed is below it (``lift_off``: that speed when the caller has it already, :func:`lift_off_speed`)."""
    speeds = np.asarray(speeds, dtype=float)
    film = film or film_model(bearing)
    lowest = lift_off_speed(bearing, load, film) if lift_off is None else lift_off
    if speeds[0] < lowest:
        raise LiftOffError(f"at {speeds[0]:g} rad/s the film cannot carry the {load:g} N load: the journal lifts "
                           f"off at {lowest:.6g} rad/s (eccentricity ratio {EPS_MAX} there); tabulate from above it")
    angle = np.radians(bearing.load_angle)
    rows, guess, active = [], None, None
    for speed in speeds:
        w = load / (speed * bearing.force_scale)
        eq = carried(film, w, angle, guess, active)
        guess, active = eq.eps, eq.state.active
        rows.append((eq, speed))
    scale_k = np.array([speed * bearing.force_scale / bearing.clearance for _, speed in rows])
    scale_c = bearing.force_scale / bearing.clearance
    k = np.array([eq.state.stiffness for eq, _ in rows]) * scale_k[:, None, None]
    c = np.array([eq.state.damping for eq, _ in rows]) * scale_c
    coefficients = {"kxx": k[:, 0, 0], "kxy": k[:, 0, 1], "kyx": k[:, 1, 0], "kyy": k[:, 1, 1],
                    "cxx": c[:, 0, 0], "cxy": c[:, 0, 1], "cyx": c[:, 1, 0], "cyy": c[:, 1, 1]}
    torque = np.array([eq.state.friction for eq, _ in rows]) * bearing.mu * speeds * bearing.radius**3 \
        * bearing.length / bearing.clearance
    p_scale = bearing.mu * speeds * (bearing.radius / bearing.clearance) ** 2
    return JournalTable(
        bearing, float(load), float(lowest), speeds,
        sommerfeld=np.array([1 / (np.pi * load / (speed * bearing.force_scale)) for _, speed in rows]),
        eccentricity=np.array([eq.eps for eq, _ in rows]),
        attitude_deg=np.degrees([eq.attitude for eq, _ in rows]),
        x=np.array([eq.position[0] for eq, _ in rows]) * bearing.clearance,
        y=np.array([eq.position[1] for eq, _ in rows]) * bearing.clearance,
        min_film=np.array([eq.state.min_film for eq, _ in rows]) * bearing.clearance,
        power_loss=torque * speeds,
        max_pressure=np.array([eq.state.max_pressure for eq, _ in rows]) * p_scale,
        coefficients=coefficients)
