"""Predicted damping versus time domain: free decay (or growth) of each damped mode at constant speed.

For each of the ``modes`` lowest damped modes at spin speed W
(:func:`rotorsim.modal.modal`: s = -sigma + j omega_d, log decrement
delta = 2 pi sigma / omega_d):

1. Shape: the null vector of the quadratic pencil at the predicted root,
   Q(s) = s^2 M + s (C_f - j W G) + K_f for a rotor whose bearings do not
   couple z with conj(z), else the doubled (z, conj z) pencil of
   docs/bearings.md, W = [Z_a; Z_b] (its smallest right singular vector).
2. Run: the rotor at constant speed W, no force, from the mode's own state
   z0 = Z_a + conj(Z_b), v0 = s Z_a + conj(s) conj(Z_b) (Z_b = 0 on the z
   pencil), the :class:`rotorsim.simulation.RunRequest`'s ``initial``; every
   node observed, every step sampled, :data:`CYCLES` damped periods with
   omega_d h = :data:`rotorsim.timestep.OMEGA_H`.
3. Measurement, from the samples alone (:mod:`verification.decay`): the
   modal coordinate q(t) = z0^H z(t) / z0^H z0 over all nodes; Re q and
   Im q are damped sinusoids, so they obey one real recursion
   r[n+1] = p1 r[n] + p2 r[n-1]; least squares over both gives (p1, p2),
   the root mu of mu^2 = p1 mu + p2 with Im mu > 0 gives the observed
   s = ln(mu) / H, its frequency |Im s| and log decrement
   -2 pi Re s / |Im s|.  (Newmark's average acceleration maps the continuous
   root s to mu = (1 + h s / 2) / (1 - h s / 2); at omega h = 0.03 that moves
   the frequency by about (omega h)^2 / 12 = 7.5e-5, well inside the
   tolerance.)  The check keeps q (its ``trace``) for the run log, where
   ``rotorsim inspect`` fits it again.

A check passes when the observed frequency is within ``frequency_tolerance_pct``
(default 0.2 %) of the prediction, |observed - predicted log decrement| is
within max(:data:`LOG_DEC_ABSOLUTE`, :data:`LOG_DEC_RELATIVE` |predicted|), and
a mode predicted unstable (negative log decrement, beyond that tolerance) is
observed to grow, a stable one to decay.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as la

from rotorsim.amb_sampled import rotor_as_run
from rotorsim.assembly import Model, assemble
from rotorsim.errors import VerificationError
from rotorsim.modal import DampedMode, modal
from rotorsim.model import Rotor
from rotorsim.profiles import SpeedProfile
from rotorsim.simulation import Engine, RunRequest, RunupResult
from rotorsim.speed_system import SpeedSystem
from rotorsim.timestep import OMEGA_H
from rotorsim.transient import NumpyEngine
from rotorsim.units import SI, from_si

from .decay import DecayTrace, frequency_and_log_dec, modal_coordinate

DEFAULT_FREQUENCY_TOLERANCE_PCT = 0.2
LOG_DEC_ABSOLUTE = 0.005
LOG_DEC_RELATIVE = 0.03
#: Damped periods of each free run.
CYCLES = 20
#: Peak |z| of the initial modal state (m); the model is linear, so only the scale of the numbers.
AMPLITUDE = 1e-4


@dataclass(frozen=True, eq=False)
class DampingCheck:
    """One mode at one speed: predicted and observed damped frequency (rad/s) and log decrement."""

    mode: int
    speed: float
    direction: str
    predicted_frequency: float
    observed_frequency: float
    predicted_log_dec: float
    observed_log_dec: float
    frequency_tolerance_pct: float
    dt: float
    duration: float
    #: The modal coordinate of the free run and its fitted root (None: rebuilt without it).
    trace: DecayTrace | None = field(default=None, repr=False)

    @property
    def frequency_error_pct(self) -> float:
        return 100 * (self.observed_frequency / self.predicted_frequency - 1)

    @property
    def log_dec_error(self) -> float:
        """observed - predicted log decrement (absolute)."""
        return self.observed_log_dec - self.predicted_log_dec

    @property
    def log_dec_tolerance(self) -> float:
        return max(LOG_DEC_ABSOLUTE, LOG_DEC_RELATIVE * abs(self.predicted_log_dec))

    @property
    def growth_agrees(self) -> bool:
        """Predicted growth (decay) is observed as growth (decay); a marginal prediction agrees with either."""
        if abs(self.predicted_log_dec) <= self.log_dec_tolerance:
            return True
        return (self.observed_log_dec < 0) == (self.predicted_log_dec < 0)

    @property
    def passed(self) -> bool:
        return bool(abs(self.frequency_error_pct) <= self.frequency_tolerance_pct
                    and abs(self.log_dec_error) <= self.log_dec_tolerance and self.growth_agrees)

    def to_dict(self) -> dict:
        return {"mode": self.mode, "speed": self.speed, "direction": self.direction,
                "predicted_frequency": self.predicted_frequency, "observed_frequency": self.observed_frequency,
                "frequency_error_pct": self.frequency_error_pct,
                "predicted_log_dec": self.predicted_log_dec, "observed_log_dec": self.observed_log_dec,
                "log_dec_error": self.log_dec_error, "log_dec_tolerance": self.log_dec_tolerance,
                "predicted_stable": self.predicted_log_dec >= 0, "observed_growth": self.observed_log_dec < 0,
                "pass": self.passed, "dt": self.dt, "duration": self.duration}


@dataclass(frozen=True, eq=False)
class DampingReport:
    """The damping checks of one rotor at one spin speed."""

    rotor: str
    scheme: str
    engine: str
    speed: float
    frequency_tolerance_pct: float
    checks: tuple[DampingCheck, ...]
    wall_time: float

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)

    def to_dict(self) -> dict:
        return {"rotor": self.rotor, "scheme": self.scheme, "engine": self.engine, "check": "damping",
                "speed": self.speed, "frequency_tolerance_pct": self.frequency_tolerance_pct,
                "log_dec_tolerance": {"absolute": LOG_DEC_ABSOLUTE, "relative": LOG_DEC_RELATIVE},
                "checks": [c.to_dict() for c in self.checks], "pass": self.passed, "wall_time": self.wall_time}


def mode_state(model: Model, speed: float, mode: DampedMode) -> tuple[np.ndarray, np.ndarray]:
    """(z0, v0) of the free motion of ``mode`` alone at ``speed`` (module docstring, step 1 and 2)."""
    s = mode.eigenvalue
    _, _, vh = la.svd(SpeedSystem.of(model, speed).pencil(s).toarray())
    w = vh[-1].conj()
    n = model.n_dof
    za, zb = (w[:n], w[n:]) if len(w) > n else (w, np.zeros(n, dtype=complex))
    z0, v0 = za + zb.conj(), s * za + np.conj(s) * zb.conj()
    scale = AMPLITUDE / np.abs(z0).max()
    return z0 * scale, v0 * scale


def decay_trace(model: Model, result: RunupResult, z0: np.ndarray) -> DecayTrace:
    """The modal coordinate of a free run (every node observed) that started from ``z0`` (free DOF),
    with its fitted root (module docstring, step 3)."""
    nodes, _ = model.expand(z0)
    return DecayTrace.of(result.t, modal_coordinate(result.z, nodes[result.nodes]),
                         float(result.t[1] - result.t[0]))


def free_run(engine: Engine, model: Model, speed: float, mode: DampedMode) -> tuple[RunupResult, DecayTrace,
                                                                                   float, float]:
    """The free run of ``mode`` at ``speed``: the result, its decay trace, its step and its duration."""
    dt = OMEGA_H / mode.frequency
    duration = CYCLES * 2 * np.pi / mode.frequency
    initial = mode_state(model, speed, mode)
    request = RunRequest.of(model, SpeedProfile.constant(speed, duration), [], dt,
                            observe=range(model.rotor.n_nodes), initial=initial)
    result = engine.run(request)
    return result, decay_trace(model, result, initial[0]), dt, duration


def verify_damping(rotor: Rotor, speed: float, modes: int = 2, scheme: str = "consistent",
                   frequency_tolerance_pct: float = DEFAULT_FREQUENCY_TOLERANCE_PCT, engine: Engine | None = None,
                   engine_name: str = "python", on_run=None) -> DampingReport:
    """Check the damped frequency and log decrement of the ``modes`` lowest modes at spin ``speed`` (rad/s)
    by free runs in time (module docstring).  ``on_run(check, result)`` is called after each run."""
    if not (np.isfinite(speed) and speed >= 0):
        raise VerificationError(f"speed must be finite and >= 0, got {speed}")
    if not frequency_tolerance_pct > 0:
        raise VerificationError(f"frequency tolerance must be > 0 %, got {frequency_tolerance_pct}")
    engine = engine or NumpyEngine()
    start = time.perf_counter()
    rotor = rotor_as_run(rotor, engine)       # digital AMBs: the free runs and modal's modes are the continuous ones
    model = assemble(rotor, scheme)
    predicted = modal(model, [speed], modes=modes)[0].modes
    if len(predicted) < modes:
        raise VerificationError(f"only {len(predicted)} whirling modes at {speed:g} rad/s, {modes} asked for")
    checks = []
    for k, mode in enumerate(predicted, 1):
        result, trace, dt, duration = free_run(engine, model, speed, mode)
        frequency, log_dec = frequency_and_log_dec(trace.s)
        check = DampingCheck(k, float(speed), mode.direction, mode.frequency, frequency, mode.log_dec, log_dec,
                             frequency_tolerance_pct, dt, duration, trace)
        if on_run is not None:
            on_run(check, result)
        checks.append(check)
    return DampingReport(rotor.name, scheme, engine_name, float(speed), frequency_tolerance_pct, tuple(checks),
                         time.perf_counter() - start)


HEADER = (f"{'mode':>4} {'direction':>9} {'freq pred':>10} {'freq obs':>10} {'error %':>8} "
          f"{'logdec pred':>11} {'logdec obs':>11} {'error':>9}  verdict")


def format_damping_report(report: DampingReport, unit: str = SI) -> str:
    """The report as a table (the spin speed and the frequencies in ``unit``)."""
    lines = [f"{report.rotor} ({report.scheme}; engine: {report.engine}); damping at "
             f"{from_si(report.speed, unit):g} {unit}; tolerance {report.frequency_tolerance_pct:g} % on frequency, "
             f"max({LOG_DEC_ABSOLUTE:g}, {100 * LOG_DEC_RELATIVE:g} %) on log decrement; frequencies in {unit}", HEADER]
    for c in report.checks:
        predicted, observed = from_si([c.predicted_frequency, c.observed_frequency], unit)
        lines.append(f"{c.mode:>4} {c.direction:>9} {predicted:>10.3f} {observed:>10.3f} "
                     f"{c.frequency_error_pct:>+8.4f} {c.predicted_log_dec:>11.5f} {c.observed_log_dec:>11.5f} "
                     f"{c.log_dec_error:>+9.2e}  {'pass' if c.passed else 'FAIL'}"
                     + ("  (grows)" if c.observed_log_dec < 0 else ""))
    verdict = "all checks pass" if report.passed else "some checks FAIL"
    lines.append(f"{verdict} ({len(report.checks)} checks, {report.wall_time:.1f} s)")
    return "\n".join(lines)
