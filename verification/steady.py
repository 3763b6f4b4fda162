"""Predicted steady response versus time domain: ``verify --response`` (docs/forced-response.md, section 10).

For each spin speed W the frequency-domain prediction
(:class:`rotorsim.response.SteadySolver`) gives, at every probe, the parts
Z+ and Z- of the steady orbit z(t) = Z+ e^{jWt} + conj(Z-) e^{-jWt}: an
ellipse with semi-axes |Z+| + |Z-| and ||Z+| - |Z-||.  A run of the rotor at
constant spin W from rest, with the same unbalances, must settle on it.

1. Step.  Newmark's average acceleration is the trapezoidal rule, and the
   trapezoidal rule's steady state under a force e^{jWt} is *exactly* the
   continuous steady state at the warped frequency W' = (2/h) tan(Wh/2)
   (inertia and damping at W', the force, the gyroscopic and the bearing
   terms at W): y_n = Y e^{jWt_n} in (y_{n+1} - y_n)/h = A (y_{n+1} + y_n)/2
   + b (e^{jWt_{n+1}} + e^{jWt_n})/2 gives (2j/h) tan(Wh/2) Y = A Y + b.
   W'/W - 1 is about (Wh)^2/12 = 7.5e-5 at Wh = OMEGA_H, but near a
   resonance the response moves by about that over the damping ratio: on the
   anisotropic two-disc rotor with zeta = 8 % at 199 rad/s the run-up step
   alone puts the orbit 0.019 % and 0.099 deg off, the whole phase
   tolerance.  So the step starts at the run-up rule
   (:func:`rotorsim.timestep.default_dt`: Wh and the first natural frequency
   times h at most OMEGA_H) and is refined until the scheme's own error,
   computed exactly as the response at W' against the response at W, is at
   most :data:`SCHEME_SHARE` of each tolerance (error ~ h^2).  Then it is
   shortened to a whole number N of steps per revolution, so that the samples
   fall on the same spin angles every revolution (step 3).  A ``dt`` given by
   hand is used as it is (shortened to whole steps a revolution), and its
   scheme error reported.
2. Duration.  From rest the run is the steady state plus every free mode,
   each decaying as e^{-sigma t}, sigma = zeta omega of that damped mode
   (:func:`rotorsim.modal.modal`, the :data:`DECAY_MODES` lowest).  In the
   discrete run a mode s decays as |mu|^{t/h}, mu = (1 + hs/2) / (1 - hs/2)
   (a little slower than e^{Re(s) t}: by (omega h)^2 / 4), so the least
   decay rate sigma_min of those is taken on mu, and the run waits
   T = ln(1/:data:`SETTLE`) / sigma_min, until the transient is below 1e-5 of
   itself, then runs :data:`REVOLUTIONS` more revolutions to measure.  The
   higher modes start small (the steady state holds them nearly statically)
   and, on Rayleigh damping, decay faster.  A speed where a mode grows has no
   steady state: refused.  At most :data:`MAX_STEPS` steps a speed: beyond,
   the wait is cut short, and the check says so and how far the transient
   had decayed (e^{-sigma_min T}).
3. Measurement.  The observed parts are the run's 1X parts at the probe
   (:meth:`rotorsim.simulation.RunupResult.one_x`, demodulated with the exact
   spin angle over :data:`REVOLUTIONS` whole revolutions), taken at the centre
   of the last window: Z+ = Z_f, Z- = conj(Z_b).  With whole steps per
   revolution the window begins and ends on samples and the trapezoidal mean
   of e^{-2jWt} over it vanishes to roundoff, so the demodulation adds no
   error of its own; what remains is the scheme (step 1) and the transient
   left (step 2).  The same parts one window earlier give the *settling*: how
   much the measured orbit still changed over the last window (a transient
   that has not decayed shows there).
4. Verdict.  A check (one speed, one probe) passes when both semi-axes are
   within ``tolerance_pct`` (default 0.1 %) of the prediction, in percent of
   the predicted major semi-axis (a minor semi-axis can be zero: the line
   orbit where the whirl turns), the phase within ``phase_tolerance_deg``
   (default 0.1 deg) and the whirl direction is the same.  The phase error is
   the largest of arg(observed / predicted) over Z+ and Z- (the two circles,
   whose common phase is the orbit's time phase) and X = Z+ + Z-, Y = -j (Z+ -
   Z-) (the x and y phases of docs/forced-response.md), each counted where its
   predicted amplitude is at least :data:`PHASE_FLOOR` of the major semi-axis
   (the phase of a smaller part magnifies the orbit's error by the ratio).  A
   predicted orbit within the tolerance of a line (minor semi-axis below
   ``tolerance_pct`` of the major) has no whirl direction to compare.

Several unbalances: the numpy engine takes them in one run; the FMU takes one
unbalance a run, so it runs each alone on the same time grid and adds the
results (the model is linear and every run starts from rest).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace

import numpy as np

from rotorsim.amb_sampled import rotor_as_run
from rotorsim.assembly import Model, assemble
from rotorsim.errors import VerificationError
from rotorsim.excitation import Unbalance
from rotorsim.modal import DampedMode, modal
from rotorsim.model import Rotor
from rotorsim.profiles import SpeedProfile
from rotorsim.response import SteadyResponse, SteadySolver, orbit_direction, orbit_xy, semi_axes
from rotorsim.simulation import Engine, RunRequest, RunupResult, one_x_parts
from rotorsim.static import static_deflection
from rotorsim.timestep import check_step, default_dt
from rotorsim.transient import NumpyEngine
from rotorsim.units import SI, from_si

DEFAULT_TOLERANCE_PCT = 0.1
DEFAULT_PHASE_TOLERANCE_DEG = 0.1
#: The run waits until the slowest transient is down to this fraction of itself.
SETTLE = 1e-5
#: Whole revolutions of the measuring window (and of the 1X demodulation).
REVOLUTIONS = 4
#: The step is refined until the scheme's own error is at most this share of each tolerance.
SCHEME_SHARE = 0.1
#: Refinements of the step at most (each by the square root of the error's excess).
STEP_REFINEMENTS = 6
#: Steps a speed at most; beyond, the wait for the transient is cut short (and the check says so).
MAX_STEPS = 2_000_000
#: Damped modes whose decay sets the run's duration (``modes`` of :func:`verify_response`).
DECAY_MODES = 6
#: A part (Z+, Z-, X, Y) whose phase is compared is at least this fraction of the major semi-axis.
PHASE_FLOOR = 0.1
#: With gravity: the run's mean position (over the measured whole revolutions, where the 1X parts sum to 0)
#: must be the static deflection to this fraction of it, so the transient must fall further.
MEAN_TOLERANCE = 1e-6
GRAVITY_SETTLE = 1e-8


@dataclass(frozen=True)
class Parts:
    """The two parts of a steady orbit z(t) = Z+ e^{jWt} + conj(Z-) e^{-jWt} (m, complex)."""

    forward: complex
    backward: complex

    @property
    def major(self) -> float:
        return float(semi_axes(self.forward, self.backward)[0])

    @property
    def minor(self) -> float:
        return float(semi_axes(self.forward, self.backward)[1])

    @property
    def direction(self) -> str:
        return orbit_direction(abs(self.forward), abs(self.backward))

    def phasors(self) -> dict[str, complex]:
        """Z+, Z-, and X, Y: x(t) = Re(X e^{jWt}), y(t) = Re(Y e^{jWt})."""
        x, y = orbit_xy(self.forward, self.backward)
        return {"Z+": self.forward, "Z-": self.backward, "x": x, "y": y}


def axes_error_pct(predicted: Parts, observed: Parts) -> float:
    """The larger semi-axis error, signed, in percent of the predicted major semi-axis."""
    errors = (observed.major - predicted.major, observed.minor - predicted.minor)
    return 100 * max(errors, key=abs) / predicted.major


def _distance_pct(a: Parts, b: Parts, major: float) -> float:
    """max(|a+ - b+|, |a- - b-|) in % of ``major``."""
    return 100 * max(abs(a.forward - b.forward), abs(a.backward - b.backward)) / major


def phase_error_deg(predicted: Parts, observed: Parts) -> float:
    """The largest phase error (deg, signed) over the parts of at least PHASE_FLOOR of the major semi-axis."""
    floor = PHASE_FLOOR * predicted.major
    seen = observed.phasors()
    errors = [math.degrees(np.angle(seen[k] / p)) for k, p in predicted.phasors().items() if abs(p) >= floor]
    return max(errors, key=abs)


@dataclass(frozen=True, eq=False)
class SteadyRun:
    """The run of one spin speed: its step, its length and why, and the scheme's own error."""

    speed: float
    dt: float
    steps_per_revolution: int
    steps: int
    #: The wait for the transient (s) and how far the slowest one is down at its end (e^{-sigma_min T}).
    settle_time: float
    transient_left: float
    capped: bool
    least_damped: DampedMode
    #: The least discrete decay rate (1/s) and the mode it belongs to (1-based).
    decay_rate: float
    least_damped_mode: int
    #: The scheme's own error at this step, over the probes: semi-axes (% of major) and phase (deg).
    scheme_error_pct: float
    scheme_phase_deg: float
    #: The scheme's own steady state at each probe (the response at the warped frequency).
    scheme: tuple[Parts, ...] = field(default=(), repr=False)
    runs: int = 1
    wall_time: float = 0.0

    @property
    def duration(self) -> float:
        return self.steps * self.dt

    def to_dict(self) -> dict:
        m = self.least_damped
        return {"speed": self.speed, "dt": self.dt, "steps_per_revolution": self.steps_per_revolution,
                "steps": self.steps, "duration": self.duration, "settle_time": self.settle_time,
                "transient_left": self.transient_left, "capped": self.capped,
                "least_damped": {"mode": self.least_damped_mode, "direction": m.direction,
                                 "frequency": m.frequency, "damping_ratio": m.damping_ratio,
                                 "decay_rate": self.decay_rate},
                "scheme_error_pct": self.scheme_error_pct, "scheme_phase_deg": self.scheme_phase_deg,
                "runs": self.runs, "wall_time": self.wall_time}


@dataclass(frozen=True, eq=False)
class SteadyCheck:
    """One probe at one speed: the predicted and the observed orbit, the verdict and why."""

    speed: float
    at: float
    predicted: Parts
    observed: Parts
    #: The observed parts one window (REVOLUTIONS revolutions) earlier.
    before: Parts
    #: The steady state of the time scheme at this step (module docstring, step 1).
    scheme: Parts
    run: SteadyRun
    tolerance_pct: float
    phase_tolerance_deg: float
    #: z at the probe over the last revolution (for the run log; None: rebuilt without it).
    orbit: np.ndarray | None = field(default=None, repr=False)
    #: With gravity: the static deflection at the probe (rotorsim.static) and the run's mean position.
    static: complex | None = None
    mean: complex | None = None

    @property
    def mean_error(self) -> float | None:
        """|mean - static| / |static| (None without gravity)."""
        if self.static is None or self.mean is None:
            return None
        return abs(self.mean - self.static) / abs(self.static)

    @property
    def error_pct(self) -> float:
        return axes_error_pct(self.predicted, self.observed)

    @property
    def phase_error_deg(self) -> float:
        return phase_error_deg(self.predicted, self.observed)

    @property
    def settling_pct(self) -> float:
        """How much the measured parts changed over the last window, in % of the major semi-axis."""
        return _distance_pct(self.observed, self.before, self.predicted.major)

    @property
    def scheme_error_pct(self) -> float:
        """The step's own semi-axes error here (its steady state against the prediction, % of the major)."""
        return axes_error_pct(self.predicted, self.scheme)

    @property
    def scheme_phase_deg(self) -> float:
        """The step's own phase error here (deg)."""
        return phase_error_deg(self.predicted, self.scheme)

    @property
    def residual_pct(self) -> float:
        """How far the observed parts are from the scheme's own steady state, in % of the major semi-axis:
        what the transient and roundoff leave once the step's error is accounted for."""
        return _distance_pct(self.observed, self.scheme, self.predicted.major)

    @property
    def line(self) -> bool:
        """The predicted orbit is a line to within the tolerance: no whirl direction to compare."""
        return self.predicted.minor <= self.tolerance_pct / 100 * self.predicted.major

    @property
    def direction_agrees(self) -> bool:
        return self.line or self.predicted.direction == self.observed.direction

    @property
    def passed(self) -> bool:
        return bool(abs(self.error_pct) <= self.tolerance_pct and abs(self.phase_error_deg) <= self.phase_tolerance_deg
                    and self.direction_agrees and (self.mean_error is None or self.mean_error <= MEAN_TOLERANCE))

    @property
    def reasons(self) -> list[str]:
        """Why the check fails (empty when it passes): what is off, then what in the run explains it."""
        if self.passed:
            return []
        out = []
        if abs(self.error_pct) > self.tolerance_pct:
            out.append(f"semi-axes off by {self.error_pct:+.3g} % of the major (tolerance {self.tolerance_pct:g} %)")
        if abs(self.phase_error_deg) > self.phase_tolerance_deg:
            out.append(f"phase off by {self.phase_error_deg:+.3g} deg (tolerance {self.phase_tolerance_deg:g} deg)")
        if not self.direction_agrees:
            out.append(f"whirls {self.observed.direction}, predicted {self.predicted.direction}")
        if self.mean_error is not None and self.mean_error > MEAN_TOLERANCE:
            out.append(f"the orbit's centre is {self.mean_error:.2g} of the static deflection away from it "
                       f"(tolerance {MEAN_TOLERANCE:g})")
        run = self.run
        off = f"the run is {self.residual_pct:.3g} % of the major from the scheme's own steady state"
        if run.transient_left > 1.01 * SETTLE:
            why = f"capped at {run.steps:,} steps" if run.capped else f"waited only {run.settle_time:.3g} s"
            out.append(f"the start-up transient had not decayed ({why}: e^(-sigma t) = {run.transient_left:.2g} for "
                       f"mode {run.least_damped_mode}, the least damped): {off}, and its orbit still changed by "
                       f"{self.settling_pct:.3g} % over the last {REVOLUTIONS} revolutions")
        elif self.residual_pct > SCHEME_SHARE * self.tolerance_pct:
            out.append(f"{off} although the transient had decayed to {run.transient_left:.2g}: neither the step nor "
                       "the transient explains it")
        if (abs(self.scheme_error_pct) > SCHEME_SHARE * self.tolerance_pct
                or abs(self.scheme_phase_deg) > SCHEME_SHARE * self.phase_tolerance_deg):
            out.append(f"the step alone (dt = {run.dt:.3g} s, W h = {run.speed * run.dt:.3g}) puts the orbit "
                       f"{self.scheme_error_pct:+.3g} % / {self.scheme_phase_deg:+.3g} deg off (Newmark's frequency "
                       "warping): use a finer --dt")
        return out

    def to_dict(self) -> dict:
        p, o = self.predicted, self.observed
        return {"speed": self.speed, "at": self.at,
                "predicted_major": p.major, "observed_major": o.major,
                "predicted_minor": p.minor, "observed_minor": o.minor,
                "error_pct": self.error_pct, "phase_error_deg": self.phase_error_deg,
                "predicted_direction": p.direction, "observed_direction": o.direction,
                "predicted_forward": _complex(p.forward), "predicted_backward": _complex(p.backward),
                "observed_forward": _complex(o.forward), "observed_backward": _complex(o.backward),
                "scheme_error_pct": self.scheme_error_pct, "scheme_phase_deg": self.scheme_phase_deg,
                "residual_pct": self.residual_pct, "settling_pct": self.settling_pct, "line": self.line,
                "dt": self.run.dt, "duration": self.run.duration, "capped": self.run.capped,
                "transient_left": self.run.transient_left,
                **({} if self.static is None else {"static": _complex(self.static),
                                                   "mean": _complex(complex(self.mean or 0)),
                                                   "mean_error": self.mean_error}),
                "reasons": self.reasons, "pass": self.passed}


def _complex(value: complex) -> list[float]:
    """[re, im] (m) of a complex part, as JSON holds it."""
    return [float(value.real), float(value.imag)]


@dataclass(frozen=True, eq=False)
class SteadyReport:
    """The steady-response checks of one rotor at its speeds, each probe a check."""

    rotor: str
    scheme: str
    engine: str
    excitations: tuple[Unbalance, ...]
    tolerance_pct: float
    phase_tolerance_deg: float
    runs: tuple[SteadyRun, ...]
    checks: tuple[SteadyCheck, ...]
    wall_time: float
    gravity: float = 0.0

    @property
    def passed(self) -> bool:
        return all(c.passed for c in self.checks)

    def to_dict(self) -> dict:
        return {"rotor": self.rotor, "scheme": self.scheme, "engine": self.engine, "check": "response",
                "unbalances": [{"at": e.at, "me": e.me, "phase_deg": math.degrees(e.phase)} for e in self.excitations],
                "tolerance_pct": self.tolerance_pct, "phase_tolerance_deg": self.phase_tolerance_deg,
                "gravity": self.gravity,
                "runs": [r.to_dict() for r in self.runs], "checks": [c.to_dict() for c in self.checks],
                "pass": self.passed, "wall_time": self.wall_time}


def warped_frequency(speed: float, dt: float) -> float:
    """W' = (2/h) tan(W h / 2): the continuous frequency whose steady state Newmark's average acceleration
    gives under a force at W with step h (module docstring, step 1)."""
    return 2 / dt * math.tan(speed * dt / 2)


def whole_revolution_step(speed: float, dt: float) -> tuple[float, int]:
    """(h, N): the step of N = ceil(2 pi / (W dt)) steps a revolution, h = 2 pi / (W N) <= dt."""
    n = max(2, math.ceil(2 * math.pi / (speed * dt) - 1e-9))
    return 2 * math.pi / (speed * n), n


def _parts(solver: SteadySolver, speed: float, dofs, frequency: float | None = None) -> list[Parts]:
    forward, backward = solver.parts([speed], dofs, None if frequency is None else [frequency])
    return [Parts(complex(f), complex(b)) for f, b in zip(forward[0], backward[0], strict=True)]


def scheme_error(predicted: list[Parts], scheme: list[Parts]) -> tuple[float, float]:
    """The scheme's own error over the probes: the largest semi-axes error (% of the major) and phase error
    (deg) of its steady state ``scheme`` (at the warped frequency) against the prediction."""
    return (max((axes_error_pct(p, s) for p, s in zip(predicted, scheme, strict=True)), key=abs),
            max((phase_error_deg(p, s) for p, s in zip(predicted, scheme, strict=True)), key=abs))


def choose_step(model: Model, solver: SteadySolver, speed: float, dofs, predicted: list[Parts],
                tolerance_pct: float, phase_tolerance_deg: float, dt: float | None = None) -> tuple[float, int]:
    """(h, steps a revolution) for the run at ``speed`` (module docstring, step 1); ``dt`` given: that one,
    shortened to whole steps a revolution."""
    if dt is not None:
        return whole_revolution_step(speed, dt)
    step = default_dt(model, speed)
    for _ in range(STEP_REFINEMENTS):
        h, n = whole_revolution_step(speed, step)
        axes, phase = scheme_error(predicted, _parts(solver, speed, dofs, warped_frequency(speed, h)))
        excess = max(abs(axes) / (SCHEME_SHARE * tolerance_pct), abs(phase) / (SCHEME_SHARE * phase_tolerance_deg))
        if excess <= 1:
            break
        step = h / (1.05 * math.sqrt(excess))
    return h, n


def decay(model: Model, speed: float, dt: float, modes: int) -> tuple[float, int, DampedMode]:
    """(sigma_min, its mode number, the mode): the least decay rate of the scheme's free modes at ``speed``
    (module docstring, step 2).  A mode that does not decay: VerificationError."""
    found = modal(model, [speed], modes=modes)[0].modes
    s = np.array([m.eigenvalue for m in found])
    rates = -np.log(np.abs((1 + dt * s / 2) / (1 - dt * s / 2))) / dt
    k = int(np.argmin(rates))
    if not rates[k] > 0:
        m = found[k]
        raise VerificationError(f"at {speed:g} rad/s mode {k + 1} ({m.direction}, {m.frequency:.4g} rad/s) "
                                f"{'grows' if m.log_dec < 0 else 'does not decay'} (log decrement {m.log_dec:.3g}): "
                                "there is no steady state to verify")
    return float(rates[k]), k + 1, found[k]


def plan_run(model: Model, solver: SteadySolver, speed: float, dofs, predicted: list[Parts], tolerance_pct: float,
             phase_tolerance_deg: float, dt: float | None = None, modes: int = DECAY_MODES, settle: float = SETTLE,
             max_steps: int = MAX_STEPS) -> SteadyRun:
    """The step and length of the run at ``speed`` (module docstring, steps 1 and 2)."""
    h, n = choose_step(model, solver, speed, dofs, predicted, tolerance_pct, phase_tolerance_deg, dt)
    rate, mode, least = decay(model, speed, h, modes)
    window = n * REVOLUTIONS
    wait = math.ceil(math.log(1 / settle) / rate / h)
    capped = wait + window > max_steps
    if capped:
        wait = max(0, max_steps - window)
    scheme = _parts(solver, speed, dofs, warped_frequency(speed, h))
    axes, phase = scheme_error(predicted, scheme)
    return SteadyRun(float(speed), h, n, wait + window, wait * h, math.exp(-rate * wait * h), capped, least, rate,
                     mode, axes, phase, tuple(scheme))


def steady_run(engine: Engine, model: Model, run: SteadyRun, excitations, nodes, one_per_run: bool,
               progress=None, gravity: float = 0.0) -> RunupResult:
    """The run from rest at constant speed, every step sampled at ``nodes``; with ``one_per_run`` one run
    per unbalance, added (module docstring); ``gravity`` in the first run only."""
    profile = SpeedProfile.constant(run.speed, run.duration)
    groups = [[e] for e in excitations] if one_per_run else [list(excitations)]
    total: RunupResult | None = None
    for k, group in enumerate(groups):
        request = RunRequest.of(model, profile, group, run.dt, observe=nodes, gravity=gravity if k == 0 else 0.0)
        done = None if progress is None else (lambda i, n, k=k: progress(k * n + i, len(groups) * n))
        result = engine.run(request, done)
        total = result if total is None else replace(total, z=total.z + result.z)
    assert total is not None
    return total


def mean_position(result: RunupResult, node: int, n: int) -> complex:
    """The mean of z at ``node`` over the last window's whole revolutions (``n`` samples each): there the 1X
    parts sum to zero, so it is the orbit's centre."""
    z = result.z[-n * REVOLUTIONS:, result.column(node)]
    return complex(z.mean())


def measured(result: RunupResult, node: int, n: int) -> tuple[Parts, Parts, np.ndarray]:
    """(the parts over the last window, over the window before it, z over the last revolution) at ``node``
    of a run with ``n`` steps a revolution, sampled every step (module docstring, step 3)."""
    window = n * REVOLUTIONS
    tail = slice(max(0, len(result.t) - 2 * window - 1), None)
    angle, z = result.angle[tail], result.z[tail, result.column(node)]
    zf, zb = one_x_parts(angle, z, REVOLUTIONS)      # RunupResult.one_x, on the last two windows only
    last, before = len(angle) - 1 - window // 2, max(window // 2, len(angle) - 1 - 3 * window // 2)
    return (Parts(complex(zf[last]), complex(np.conj(zb[last]))),
            Parts(complex(zf[before]), complex(np.conj(zb[before]))), z[-n - 1:])


def check_arguments(speeds, tolerance_pct: float, phase_tolerance_deg: float) -> np.ndarray:
    """The speeds as an array: at least one, each finite and > 0; the tolerances > 0."""
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    if not len(speeds):
        raise VerificationError("give at least one spin speed")
    for w in speeds:
        if not (np.isfinite(w) and w > 0):
            raise VerificationError(f"spin speeds must be > 0 (an unbalance drives nothing at rest), got {w:g}")
    if not tolerance_pct > 0 or not phase_tolerance_deg > 0:
        raise VerificationError(f"tolerances must be > 0, got {tolerance_pct} % and {phase_tolerance_deg} deg")
    return speeds


@dataclass(frozen=True, eq=False)
class SteadyPlan:
    """Everything a verification decides before it runs: the model, the prediction at each probe and speed,
    and each speed's run.  Bad input is found here, before any run (:func:`plan_response`)."""

    rotor: Rotor
    model: Model
    excitations: tuple[Unbalance, ...]
    response: SteadyResponse
    runs: tuple[SteadyRun, ...]
    tolerance_pct: float
    phase_tolerance_deg: float
    gravity: float = 0.0

    def predicted(self, i: int) -> list[Parts]:
        """The predicted parts at every probe at the ``i``-th speed."""
        return [Parts(complex(p.forward_part[i]), complex(p.backward_part[i])) for p in self.response.probes]


def plan_response(rotor: Rotor, speeds, excitations, probes=None, scheme: str = "consistent",
                  modes: int = DECAY_MODES, tolerance_pct: float = DEFAULT_TOLERANCE_PCT,
                  phase_tolerance_deg: float = DEFAULT_PHASE_TOLERANCE_DEG, dt: float | None = None,
                  allow_coarse_step: bool = False, settle: float = SETTLE, max_steps: int = MAX_STEPS,
                  gravity: float = 0.0) -> SteadyPlan:
    """The prediction and the runs of :func:`verify_response` (its arguments and errors), nothing run yet;
    with ``gravity`` the transient must fall to :data:`GRAVITY_SETTLE` (the mean is checked to 1e-6).  Its engines
    (numpy, FMU) run digital AMBs as their continuous controllers: so does its prediction, with a warning."""
    rotor = rotor_as_run(rotor, None)
    if gravity:
        settle = min(settle, GRAVITY_SETTLE)
    speeds = check_arguments(speeds, tolerance_pct, phase_tolerance_deg)
    excitations = tuple(excitations)
    if not excitations or not all(isinstance(e, Unbalance) for e in excitations):
        raise VerificationError("the steady-response check takes one or more unbalances")
    model = assemble(rotor, scheme)
    solver = SteadySolver(model, excitations)
    response = solver.response(speeds, probes)
    dofs = [model.z_dof(p.node) for p in response.probes]
    if dt is not None:
        for w in speeds:
            check_step(model, dt, float(w), 1.0, allow_coarse_step)
    for probe in response.probes:
        for w, major in zip(speeds, probe.major, strict=True):
            if not major > 0:
                raise VerificationError(f"the predicted orbit at {probe.at:g} m is zero at {w:g} rad/s: nothing "
                                        "to compare; probe another node")
    plan = SteadyPlan(rotor, model, excitations, response, (), tolerance_pct, phase_tolerance_deg, float(gravity))
    runs = tuple(plan_run(model, solver, float(w), dofs, plan.predicted(i), tolerance_pct, phase_tolerance_deg,
                          dt, modes, settle, max_steps) for i, w in enumerate(speeds))
    return replace(plan, runs=runs)


def run_plan(plan: SteadyPlan, engine: Engine, engine_name: str, progress=None) -> SteadyReport:
    """Run each speed of ``plan`` on ``engine`` and compare (module docstring, steps 3 and 4);
    ``progress(label, done, total)`` is called during the runs."""
    start = time.perf_counter()
    nodes = [p.node for p in plan.response.probes]
    one_per_run = not isinstance(engine, NumpyEngine) and len(plan.excitations) > 1
    runs, checks = [], []
    for i, planned in enumerate(plan.runs):
        began = time.perf_counter()
        label = f"{planned.speed:g} rad/s"
        tick = None if progress is None else (lambda done, total, label=label: progress(label, done, total))
        result = steady_run(engine, plan.model, planned, plan.excitations, nodes, one_per_run, tick, plan.gravity)
        static = static_deflection(plan.model, plan.gravity, planned.speed).z if plan.gravity else None
        run = replace(planned, runs=len(plan.excitations) if one_per_run else 1, wall_time=time.perf_counter() - began)
        runs.append(run)
        for k, (probe, predicted) in enumerate(zip(plan.response.probes, plan.predicted(i), strict=True)):
            observed, before, orbit = measured(result, probe.node, run.steps_per_revolution)
            gravity = {} if static is None else {"static": complex(static[probe.node]),
                                                 "mean": mean_position(result, probe.node, run.steps_per_revolution)}
            checks.append(SteadyCheck(run.speed, probe.at, predicted, observed, before, run.scheme[k], run,
                                      plan.tolerance_pct, plan.phase_tolerance_deg, orbit, **gravity))
    return SteadyReport(plan.rotor.name, plan.model.scheme, engine_name, plan.excitations, plan.tolerance_pct,
                        plan.phase_tolerance_deg, tuple(runs), tuple(checks), time.perf_counter() - start,
                        plan.gravity)


def verify_response(rotor: Rotor, speeds, excitations, probes=None, scheme: str = "consistent",
                    engine: Engine | None = None, engine_name: str = "python", modes: int = DECAY_MODES,
                    tolerance_pct: float = DEFAULT_TOLERANCE_PCT,
                    phase_tolerance_deg: float = DEFAULT_PHASE_TOLERANCE_DEG, dt: float | None = None,
                    allow_coarse_step: bool = False, settle: float = SETTLE, max_steps: int = MAX_STEPS,
                    progress=None, gravity: float = 0.0) -> SteadyReport:
    """Check the steady response to ``excitations`` (unbalances) at each of ``speeds`` (rad/s) at the nodes
    at ``probes`` (m; default :func:`rotorsim.response.default_probes`) by runs at constant speed (module
    docstring) on ``engine`` (default: the numpy engine).  ``modes``: the damped modes whose decay sets
    each run's length; ``dt``: one step for every run instead of each run's own; ``settle`` and
    ``max_steps`` shorten the runs (a check that must fail).

    Raises
    ------
    InputError : an unbalance or probe off a node or at a pinned support (before any run).
    VerificationError : a speed <= 0, a non-positive tolerance, a speed where a mode grows.
    StepError : a ``dt`` too coarse for a speed (unless ``allow_coarse_step``).
    """
    plan = plan_response(rotor, speeds, excitations, probes, scheme, modes, tolerance_pct, phase_tolerance_deg,
                         dt, allow_coarse_step, settle, max_steps, gravity)
    return run_plan(plan, engine or NumpyEngine(), engine_name, progress)


HEADER = (f"{'speed':>10} {'at (m)':>7} {'major pred':>11} {'major obs':>11} {'minor pred':>11} {'minor obs':>11} "
          f"{'error %':>9} {'phase deg':>9} {'whirl pred/obs':>17}  verdict")


def _run_line(run: SteadyRun, unit: str) -> str:
    m = run.least_damped
    cap = (f"; CAPPED at {run.steps:,} steps: the transient is down to {run.transient_left:.2g} only"
           if run.capped else "")
    return (f"  at {float(from_si(run.speed, unit)):g} {unit}: dt {run.dt:.3g} s ({run.steps_per_revolution} a "
            f"revolution), {run.steps:,} steps = {run.duration:.3g} s: the transient of mode {run.least_damped_mode} "
            f"({m.direction}, zeta {100 * m.damping_ratio:.2f} %) decays to {run.transient_left:.1e} in "
            f"{run.settle_time:.3g} s, then {REVOLUTIONS} revolutions measured; step's own error "
            f"{run.scheme_error_pct:+.1e} % / {run.scheme_phase_deg:+.1e} deg{cap} ({run.wall_time:.2f} s)")


def format_steady_report(report: SteadyReport, unit: str = SI) -> str:
    """The report as a table, one line per (speed, probe) (speeds in ``unit``); under a failing check, why."""
    shown = ", ".join(f"{e.me:g} kg m at {e.at:g} m, {math.degrees(e.phase):g} deg" for e in report.excitations)
    lines = [f"{report.rotor} ({report.scheme}; engine: {report.engine}); steady response to {shown}; tolerance "
             f"{report.tolerance_pct:g} % on the semi-axes (of the major), {report.phase_tolerance_deg:g} deg on "
             f"phase; speeds in {unit}, amplitudes in m", HEADER]
    for c in report.checks:
        p, o = c.predicted, c.observed
        whirl = f"{p.direction}/{o.direction}" + (" (line)" if c.line else "")
        lines.append(f"{float(from_si(c.speed, unit)):>10.2f} {c.at:>7.4g} {p.major:>11.5e} {o.major:>11.5e} "
                     f"{p.minor:>11.5e} {o.minor:>11.5e} {c.error_pct:>+9.5f} {c.phase_error_deg:>+9.5f} "
                     f"{whirl:>17}  {'pass' if c.passed else 'FAIL'}")
        lines += [f"           FAIL: {reason}" for reason in c.reasons]
    lines += [_run_line(run, unit) for run in report.runs]
    verdict = "all checks pass" if report.passed else "some checks FAIL"
    count = len(report.checks)
    lines.append(f"{verdict} ({count} check{'' if count == 1 else 's'}, {report.wall_time:.1f} s)")
    return "\n".join(lines)
