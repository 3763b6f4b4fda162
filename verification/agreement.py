"""Eigen prediction versus time domain: run up and down through each predicted critical speed.

For each mode k and ratio n: the fixed-ratio solve predicts the critical spin
speed Omega = |n| omega_k(n); the excitation that drives ratio n (unbalance
for n = +1, a backward force for n = -1, a force at Omega/n otherwise) acts at
the node where the mode moves most (unless one is named); a run-up and a
run-down through a window clear of the other critical speeds of that ratio
(:mod:`verification.sweep`) each find the spin speed of the largest orbit
(sampled every :data:`~rotorsim.simulation.SPARSE_SAMPLES` steps, the peak
refined by a parabola through the largest sample and its neighbours),
and their mean, which cancels the first-order sweep shift, is compared with
what the damped model says a run-up must show (:mod:`verification.expectation`):
the peak of the steady response to the check's own excitation at its node,
beside the undamped and the damped critical speeds; the window is centred on
that peak.  A failing check says why (:attr:`Check.reasons`).  Each check also
reports the amplification factor of its two runs next to 1/(2 zeta) of the
damped mode (:mod:`verification.amplification`; not part of the verdict).

``reference="same"`` simulates the very matrices the prediction came from
(a check of the fixed-ratio method itself); ``"refined"`` simulates the
consistent model with every element split in four (a check of how good a
lumped or coarse prediction is).

The verifier needs damping, wherever it sits (Rayleigh, dampers, magnetic
bearings, bearing damping): an undamped rotor has no finite resonance peak and
is rejected with :class:`VerificationError`, asking for some.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from typing import NamedTuple

import numpy as np

from rotorsim.amb_sampled import rotor_as_run
from rotorsim.assembly import Model, assemble
from rotorsim.campbell import CampbellDiagram, CriticalSpeeds, campbell
from rotorsim.diagnostics.api684 import AF_NO_MARGIN
from rotorsim.eigen import RatioSolver
from rotorsim.errors import VerificationError
from rotorsim.excitation import DEFAULT_FORCE, DEFAULT_ME, for_ratio
from rotorsim.model import Rotor
from rotorsim.profiles import SpeedProfile
from rotorsim.simulation import SPARSE_SAMPLES, Engine, RunInterrupted, RunRequest, RunupResult, force_node
from rotorsim.timestep import check_step
from rotorsim.transient import NumpyEngine

from . import bearing_checks
from .amplification import Amplification, amplification
from .expectation import Expectation, expect
from .sweep import SweepPlan, plan, scaled

DEFAULT_TOLERANCE_PCT = 0.5
#: A peak within this fraction of the window's span from either end fails the check.
EDGE_FRACTION = 0.05
REFINE_FACTOR = 4
REFERENCES = ("same", "refined")
#: Excitation amplitudes: unbalance me (kg m); force amplitude (N).  The model is linear.
UNBALANCE_ME = DEFAULT_ME
FORCE_AMPLITUDE = DEFAULT_FORCE


class CheckId(NamedTuple):
    """Which check a run belongs to: mode k (1-based) at ratio n."""

    mode: int
    ratio: float

    @property
    def title(self) -> str:
        return f"mode {self.mode}, n = {self.ratio:+g}"


@dataclass(frozen=True, eq=False)
class Check:
    """One mode at one ratio: prediction, the two run-ups, the verdict."""

    mode: int
    ratio: float
    predicted: float
    damping_ratio: float
    expected: float
    observed_up: float
    observed_down: float
    tolerance_pct: float
    at: float
    plan: SweepPlan
    runs: tuple[RunupResult, RunupResult] = field(repr=False)
    #: Bearing rotors only (:mod:`verification.bearing_checks`): the predicted whirl direction and
    #: the observed one (the larger 1X part at the peaks).
    whirl: str | None = None
    observed_direction: str | None = None
    #: The AF measured from the two runs against 1/(2 zeta) of the damped mode (:mod:`verification.amplification`).
    af: Amplification | None = None
    #: The damped critical speed (None: not found) and what ``expected`` came from (:mod:`verification.expectation`).
    damped: float | None = None
    expected_source: str | None = None

    @property
    def direction(self) -> str:
        if self.whirl is not None:
            return self.whirl
        return "forward" if self.ratio > 0 else "backward"

    @property
    def observed(self) -> float:
        return (self.observed_up + self.observed_down) / 2

    @property
    def error_pct(self) -> float:
        """Observed mean peak speed against the damping-shifted prediction, in %."""
        return 100 * (self.observed / self.expected - 1)

    @property
    def damping_shift_pct(self) -> float:
        return 100 * (self.expected / self.predicted - 1)

    @property
    def peaks_inside(self) -> bool:
        """Both peaks lie inside the sweep window, clear of its ends (a peak at an end is the
        start-up transient or a neighbouring mode, not this resonance)."""
        span = self.plan.high - self.plan.low
        return all(EDGE_FRACTION < (w - self.plan.low) / span < 1 - EDGE_FRACTION
                   for w in (self.observed_up, self.observed_down))

    @property
    def passed(self) -> bool:
        return not self.reasons

    @property
    def reasons(self) -> list[str]:
        """Why the check fails, one sentence each (empty when it passes)."""
        out = []
        span = self.plan.high - self.plan.low
        for run, w in (("run-up", self.observed_up), ("run-down", self.observed_down)):
            if not EDGE_FRACTION < (w - self.plan.low) / span < 1 - EDGE_FRACTION:
                out.append(f"the {run}'s peak at {w:.6g} rad/s lies at an end of the window [{self.plan.low:.6g}, "
                           f"{self.plan.high:.6g}] rad/s (within {100 * EDGE_FRACTION:g} % of its span): it is not "
                           "this resonance's peak")
        if not abs(self.error_pct) <= self.tolerance_pct:
            out.append(f"the mean peak {self.observed:.6g} rad/s is {self.error_pct:+.3f} % from the expected "
                       f"{self.expected:.6g} rad/s, beyond the tolerance {self.tolerance_pct:g} %")
        if self.observed_direction not in (None, self.direction):
            out.append(f"the runs whirl {self.observed_direction} at their peaks, the mode {self.direction}")
        return out

    def to_dict(self) -> dict:
        return {"mode": self.mode, "ratio": self.ratio, "direction": self.direction,
                "predicted": self.predicted, "observed_up": self.observed_up,
                "observed_down": self.observed_down, "observed": self.observed,
                "error_pct": self.error_pct, "pass": self.passed, "peaks_inside": self.peaks_inside,
                "damping_ratio": self.damping_ratio, "damping_shift_pct": self.damping_shift_pct,
                "expected_peak": self.expected, "expected_source": self.expected_source,
                "damped_critical": self.damped, "reasons": self.reasons, "node_at": self.at,
                "window": [self.plan.low, self.plan.high], "rate": self.plan.rate, "dt": self.plan.dt,
                "sweep_shift_pct": 100 * self.plan.sweep_shift,
                **({} if self.observed_direction is None else {"observed_direction": self.observed_direction}),
                **({} if self.af is None else self.af.to_dict())}


@dataclass(frozen=True)
class Skipped:
    """A critical speed not run: its mode is critically damped (API 684: AF < 2.5), or the damped model
    gives its response no peak, so no run-up can locate one; ``reason`` says which."""

    mode: int
    ratio: float
    direction: str
    predicted: float
    damped: float | None
    damping_ratio: float
    reason: str

    def to_dict(self) -> dict:
        return {"mode": self.mode, "ratio": self.ratio, "direction": self.direction, "predicted": self.predicted,
                "damped_critical": self.damped, "damping_ratio": self.damping_ratio, "reason": self.reason}


#: A mode this damped (zeta) is critically damped in API 684's sense (AF = 1 / (2 zeta) < 2.5): not run.
CRITICALLY_DAMPED = 1 / (2 * AF_NO_MARGIN)


def skip_reason(expected: Expectation) -> str | None:
    """Why a check with this expectation is not run (None: it is)."""
    if expected.zeta >= CRITICALLY_DAMPED:
        return (f"critically damped (zeta {100 * expected.zeta:.1f} %, AF 1/(2 zeta) = {1 / (2 * expected.zeta):.2f} "
                f"< {AF_NO_MARGIN:g}, API 684): no resonance peak for a run-up to find")
    if expected.source != "steady response":
        return "the damped model's steady response has no peak near this critical speed for a run-up to find"
    return None


@dataclass(frozen=True, eq=False)
class Report:
    """All checks of one verification, with the Campbell diagram (and its critical speeds) of the
    prediction they checked."""

    rotor: str
    scheme: str
    reference: str
    engine: str
    tolerance_pct: float
    checks: tuple[Check, ...]
    wall_time: float
    campbell: CampbellDiagram | None = field(default=None, repr=False)    # None: rebuilt from a log, or bearings
    skipped: tuple[Skipped, ...] = ()

    @property
    def critical(self) -> CriticalSpeeds | None:
        """The predicted critical speeds (forward, backward) of the model checked (None on bearings)."""
        return self.campbell.critical if self.campbell is not None else None

    @property
    def passed(self) -> bool:
        """Every check run passes, and at least one was run (a report of skipped checks alone verifies nothing)."""
        return bool(self.checks) and all(c.passed for c in self.checks)

    def to_dict(self) -> dict:
        return {"rotor": self.rotor, "scheme": self.scheme, "reference": self.reference,
                "engine": self.engine, "tolerance_pct": self.tolerance_pct,
                "checks": [c.to_dict() for c in self.checks], "skipped": [s.to_dict() for s in self.skipped],
                "pass": self.passed, "wall_time": self.wall_time}


def _simulation_model(rotor: Rotor, scheme: str, reference: str, prediction: Model) -> Model:
    if reference not in REFERENCES:
        raise VerificationError(f"reference must be one of {', '.join(REFERENCES)}, got {reference!r}")
    return prediction if reference == "same" else assemble(rotor.refined(REFINE_FACTOR), "consistent")


def _mode_node(model: Model, shape: np.ndarray, at: float | None) -> float:
    """Axial position of the excitation: ``at`` if given, else where |z| of the mode is largest."""
    if at is not None:
        return float(model.node_positions[force_node(model, at, item="node")])
    z, _ = model.expand(shape)
    if not np.any(z):
        raise VerificationError("the mode has no lateral displacement at any free node: "
                                "a force cannot excite it (refine the mesh)")
    return float(model.node_positions[int(np.argmax(np.abs(z)))])


def _check_damped(model: Model) -> None:
    if not model.damped:
        raise VerificationError(
            f"rotor '{model.rotor.name}' has no damping: a resonance peak needs some; add "
            "[damping] alpha/beta (about 1 % modal damping works well), damped supports or bearing damping")


def _run(engine: Engine, model: Model, spin_from: float, spin_to: float, sweep: SweepPlan, excitation, progress,
         sampling: dict):
    node = model.rotor.node_at(excitation.at)
    profile = SpeedProfile.ramp(spin_from, spin_to, rate=sweep.rate)
    request = RunRequest.of(model, profile, [excitation], sweep.dt, observe=[node], **sampling)
    result = engine.run(request, progress)
    return result, result.peak(node, refine=True)[1]


def verify(rotor: Rotor, scheme: str = "consistent", modes: int = 2, ratios=(1.0, -1.0),
           reference: str = "same", tolerance_pct: float = DEFAULT_TOLERANCE_PCT, engine: Engine | None = None,
           engine_name: str = "python", node: float | None = None, progress=None, on_run=None,
           sample_every: int = SPARSE_SAMPLES, snapshots: int = 0,
           dt: float | None = None, allow_coarse_step: bool = False, rate_scale: float = 1.0) -> Report:
    """Verify the critical speeds of ``modes`` modes at each ratio by run-ups.

    ``engine`` simulates the runs (a :class:`rotorsim.simulation.Engine`; default the numpy
    engine).  ``progress(label, done, total)`` is called while each run goes;
    ``on_run(check, direction, result)`` when each run ends (``check`` a :class:`CheckId`,
    ``direction`` "up" or "down"), also with the partial result of a run stopped by Ctrl-C
    (:class:`rotorsim.simulation.RunInterrupted`, raised on).  ``sample_every`` and ``snapshots``
    go to each run's request: the peak needs only every 10th sample (refined), a recording of the
    runs may want all.
    With digital AMB controllers the prediction is of the sampled system when the engine samples them (libcosim's),
    else, with a warning, of the continuous machine the engine runs (:func:`rotorsim.amb_sampled.rotor_as_run`).
    ``dt`` replaces each run's own step; it passes :func:`rotorsim.timestep.check_step`
    (``allow_coarse_step``).  ``rate_scale`` multiplies each planned sweep rate: a slower sweep
    (``rate_scale`` < 1) costs time but reads the amplification factor closer to 1/(2 zeta).
    """
    engine = engine or NumpyEngine()
    start = time.perf_counter()
    rotor = rotor_as_run(rotor, engine)     # digital AMBs on an engine that cannot sample them: predict what it runs
    prediction = assemble(rotor, scheme)
    _check_damped(prediction)
    if not tolerance_pct > 0:
        raise VerificationError(f"tolerance must be > 0 %, got {tolerance_pct}")
    if not 0 < rate_scale < float("inf"):
        raise VerificationError(f"rate_scale must be > 0 and finite, got {rate_scale}")
    simulation = _simulation_model(rotor, scheme, reference, prediction)
    sampling = {"sample_every": sample_every, "snapshots": snapshots}
    checker = _bearing_checks if prediction.bearings else _ratio_checks
    step = (dt, allow_coarse_step, rate_scale)
    skipped: list[Skipped] = []
    checks = checker(prediction, simulation, modes, ratios, tolerance_pct, engine, node, progress, on_run, sampling,
                     step, skipped)
    diagram = None if prediction.bearings else campbell(prediction, modes)
    return Report(rotor.name, scheme, reference, engine_name, tolerance_pct, tuple(checks),
                  time.perf_counter() - start, diagram, tuple(skipped))


def _stepped(simulation: Model, sweep: SweepPlan, n: float, step: tuple) -> SweepPlan:
    """``sweep`` with its rate times the caller's ``rate_scale`` and the caller's step (``step = (dt,
    allow_coarse_step, rate_scale)``) if one is given (checked by :func:`rotorsim.timestep.check_step`
    at the sweep's top speed), else its own."""
    dt, allow_coarse_step, rate_scale = step
    sweep = scaled(sweep, rate_scale)
    if dt is None:
        return sweep
    check_step(simulation, dt, sweep.high, n, allow_coarse_step)
    return replace(sweep, dt=dt)


def _sweeps(check: CheckId, sweep: SweepPlan, go, progress, on_run) -> dict:
    """{"up": go(w0, w1, progress), "down": ...} through ``sweep``, each result handed to on_run."""
    runs = {}
    for direction, (w0, w1) in (("up", (sweep.low, sweep.high)), ("down", (sweep.high, sweep.low))):
        label = f"{check.title} {direction}"
        try:
            runs[direction] = go(w0, w1, progress and (lambda d, t, lb=label: progress(lb, d, t)))
        except RunInterrupted as stop:     # the samples up to Ctrl-C are handed on too (``partial``)
            if on_run is not None:
                on_run(check, direction, stop.result)
            raise
        if on_run is not None:
            on_run(check, direction, runs[direction][0])
    return runs


def _bearing_checks(prediction: Model, simulation: Model, modes: int, ratios, tolerance_pct: float, engine,
                    node: float | None, progress, on_run, sampling: dict, step: tuple,
                    skipped: list[Skipped]) -> list[Check]:
    """The ``modes`` lowest synchronous critical speeds, each by an unbalance run-up and run-down
    (:mod:`verification.bearing_checks`); those not run go to ``skipped``."""
    if any(abs(float(n)) != 1 for n in ratios):
        raise VerificationError(f"ratios {list(ratios)}: on bearings only the synchronous critical speeds "
                                "(ratio 1, backward-dominated ones included) are verified")
    found = bearing_checks.critical_speeds(prediction, modes)
    checks = []
    for k, crit in enumerate(found[:modes]):
        at = _mode_node(prediction, bearing_checks.orbit_shape(crit), node)
        force = bearing_checks.excitation(crit, at, UNBALANCE_ME, FORCE_AMPLITUDE)
        spins = [c.speed for c in found]
        expected = expect(prediction, force, at, crit.speed, bearing_checks.ratio(crit), crit.direction, spins,
                          2 * modes + 2)
        if (reason := skip_reason(expected)) is not None:
            skipped.append(Skipped(k + 1, bearing_checks.ratio(crit), crit.direction, crit.speed, expected.damped,
                                   expected.zeta, reason))
            continue
        others = [s for j, s in enumerate(spins) if j != k]
        sweep = _stepped(simulation, plan(expected.peak, bearing_checks.ratio(crit), expected.zeta, others), 1.0,
                         step)

        def go(w0, w1, report, sweep=sweep, force=force):
            return bearing_checks.run(engine, simulation, w0, w1, sweep, force, report, sampling)

        n = bearing_checks.ratio(crit)
        runs = _sweeps(CheckId(k + 1, n), sweep, go, progress, on_run)
        (up, w_up, d_up), (down, w_down, d_down) = runs["up"], runs["down"]
        observed = d_up if d_up == d_down else "mixed"
        af = amplification(prediction, (up, down), simulation.rotor.node_at(at), crit.speed, n, crit.direction,
                           2 * modes + 2)
        checks.append(Check(k + 1, n, crit.speed, expected.zeta, expected.peak, w_up, w_down,
                            tolerance_pct, at, sweep, (up, down), crit.direction, observed, af, expected.damped,
                            expected.source))
    return checks


def _ratio_checks(prediction: Model, simulation: Model, modes: int, ratios, tolerance_pct: float, engine,
                  node: float | None, progress, on_run, sampling: dict, step: tuple,
                  skipped: list[Skipped]) -> list[Check]:
    """Each of ``modes`` modes at each ratio of an isotropic rotor (the module docstring); those not run go to
    ``skipped``."""
    solver = RatioSolver(prediction)
    checks = []
    for n in ratios:
        whirl = solver.solve(float(n), max(1, min(modes + 2, prediction.n_dof - 2)))
        if len(whirl.speeds) < modes:
            raise VerificationError(f"ratio {n:g}: only {len(whirl.speeds)} modes have a whirl speed, "
                                    f"{modes} asked for")
        spins = list(abs(n) * whirl.speeds)
        for k in range(modes):
            shape = whirl.shapes[:, k]
            at = _mode_node(prediction, shape, node)
            amplitude = UNBALANCE_ME if n == 1 else FORCE_AMPLITUDE
            excitation = for_ratio(float(n), at, amplitude)
            direction = "forward" if n > 0 else "backward"
            expected = expect(prediction, excitation, at, float(spins[k]), float(n), direction, spins, 2 * modes + 2)
            if (reason := skip_reason(expected)) is not None:
                skipped.append(Skipped(k + 1, float(n), direction, float(spins[k]), expected.damped, expected.zeta,
                                       reason))
                continue
            others = [s for j, s in enumerate(spins) if j != k]
            sweep = _stepped(simulation, plan(expected.peak, n, expected.zeta, others), float(n), step)

            def go(w0, w1, report, sweep=sweep, excitation=excitation):
                return _run(engine, simulation, w0, w1, sweep, excitation, report, sampling)

            runs = _sweeps(CheckId(k + 1, float(n)), sweep, go, progress, on_run)
            (up, w_up), (down, w_down) = runs["up"], runs["down"]
            af = amplification(prediction, (up, down), simulation.rotor.node_at(at), float(spins[k]), float(n),
                               "forward" if n > 0 else "backward", 2 * modes + 2)
            checks.append(Check(k + 1, float(n), float(spins[k]), expected.zeta, expected.peak,
                                w_up, w_down, tolerance_pct, at, sweep, (up, down), af=af, damped=expected.damped,
                                expected_source=expected.source))
    return checks
