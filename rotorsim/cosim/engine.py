"""The system engine: an SSP package run in libcosim (DNV's Open Simulation Platform, libcosimpy).

libcosim's fixed-step master steps every FMU from t_k to t_k + H, then copies
each output to the inputs it is connected to; an input therefore holds, over
a step, the value its source had at the start of the step before.  Around a
rotor port and its controller the loop delay is two communication steps:
the force the rotor applies at t_{k+1} was computed from its motion at
t_{k-1} (docs/cosim.md derives the phase lag and its effect on a PD bearing).

The rotor's ``speed`` is driven from a :class:`~rotorsim.profiles.SpeedProfile`
through libcosim's override manipulator, one value per step: the profile's
speed at the step's midpoint, so the spin angle at every communication point
is exact for piecewise-linear profiles (libcosim sets no input derivatives:
within a step the FMU's dOmega/dt term is 0).  The rotor's observed outputs are
recorded by a time-series observer; the run is a
:class:`~rotorsim.simulation.RunupResult` like any engine's.

libcosimpy is imported when a run starts (the ``[cosim]`` extra).
"""
from __future__ import annotations

import math
import tempfile
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..amb_sampled import digital_ambs
from ..errors import FMUError, InputError
from ..profiles import SpeedProfile
from ..simulation import RunInterrupted, RunRequest, RunRequestError, RunupResult, progress_stride, snapshot_steps
from .digital import digital_choice
from .loop import COMPENSATION, run_choice
from .ports import amb_supports
from .system import ROTOR, build_system, read_system

#: libcosim counts time in integer nanoseconds.
NANOSECONDS = 1_000_000_000


class CosimError(FMUError, RuntimeError):
    """A libcosim call that failed: names the FMU (instance), the variable or step, and libcosim's message."""


def step_nanoseconds(communication_step: float) -> int:
    """The communication step in libcosim's integer nanoseconds, rounded down (at least 1 ns).

    >>> step_nanoseconds(9.8924e-05)
    98924
    """
    if not (communication_step > 0 and math.isfinite(communication_step)):
        raise InputError(f"communication_step must be > 0, got {communication_step!r}")
    if communication_step * NANOSECONDS < 1:
        raise InputError(f"communication_step must be >= 1 ns (libcosim's clock), got {communication_step!r} s")
    return int(math.floor(communication_step * NANOSECONDS * (1 + 1e-12)))


class CosimRun:
    """One libcosim execution of a package: slave indices, value references, manipulator, observer."""

    def __init__(self, ssp: Path, step_ns: int, steps: int):
        from libcosimpy.CosimExecution import CosimExecution
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
        from libcosimpy.CosimManipulator import CosimManipulator
        from libcosimpy.CosimObserver import CosimObserver

        log_output_level(CosimLogLevel.FATAL)   # libcosim logs to stderr; its messages reach CosimError instead
        try:
            self.execution = CosimExecution.from_ssp_file(str(ssp), step_size=step_ns)
        except AssertionError as err:
            raise CosimError(f"libcosim cannot load {ssp}: {_last_error()} ({err})") from None
        infos = self.execution.slave_infos()
        self.index = {infos[i].name.decode(): infos[i].index for i in range(self.execution.num_slaves())}
        self.rotor = self.index[ROTOR]
        self.vr = {v.name.decode(): v.reference for v in self.execution.slave_variables(self.rotor)}
        self.manipulator = CosimManipulator.create_override()
        self.observer = CosimObserver.create_time_series(buffer_size=steps + 2)
        self.execution.add_manipulator(self.manipulator)
        self.execution.add_observer(self.observer)

    def set_lead(self, lead: float) -> None:
        """Every AMB controller's ``lead`` (s), before the run starts (its initial value)."""
        for name, index in self.index.items():
            if name.startswith("amb"):          # rotorsim.cosim.system.amb_name: the controllers, not a drive
                vr = {v.name.decode(): v.reference for v in self.execution.slave_variables(index)}["lead"]
                if not self.execution.real_initial_value(index, vr, lead):
                    raise CosimError(f"{name}.lead: libcosim cannot set it to {lead!r}: {_last_error()}")

    def record(self, names: list[str]) -> None:
        from libcosimpy.CosimEnums import CosimVariableType

        for name in names:
            if not self.observer.start_time_series(self.rotor, self.vr[name], CosimVariableType.REAL):
                raise CosimError(f"{ROTOR}.{name}: libcosim cannot observe it: {_last_error()}")

    def set_speed(self, value: float) -> None:
        if not self.manipulator.slave_real_values(self.rotor, [self.vr["speed"]], [value]):
            raise CosimError(f"{ROTOR}.speed: libcosim cannot set it to {value!r}: {_last_error()}")

    def step(self, t: float, n: int = 1) -> None:
        if not self.execution.step(n):
            raise CosimError(f"libcosim step at t = {t:.9g} s failed: {_last_error()}")

    def samples(self, name: str, steps: int) -> np.ndarray:
        _, _, values = self.observer.time_series_real_samples(self.rotor, self.vr[name], 1, steps)
        if len(values) != steps:
            raise CosimError(f"{ROTOR}.{name}: libcosim returned {len(values)} samples, {steps} expected")
        return np.array(values)


def _last_error() -> str:
    from libcosimpy._internal import get_last_error_message

    return get_last_error_message() or "no message"


def run_system(ssp, profile: SpeedProfile, communication_step: float, progress=None, observe=None,
               snapshots: int = 0, lead: float = 0.0) -> RunupResult:
    """Run a package of :func:`~rotorsim.cosim.system.build_system` in libcosim over ``profile``.

    The result samples every communication point t_k = k H from 0 (at rest) to the profile's end
    (covering it), H = ``communication_step`` rounded down to whole nanoseconds; ``result.dt`` is
    the rotor FMU's internal step.  ``observe``: the nodes to record (default: all the package's
    rotor FMU observes); ``snapshots``: whole-shaft snapshots, when the package observes every node
    (else none are kept); ``lead``: every AMB controller's extrapolation of the motion it receives (s; the
    delay compensation of docs/cosim.md section 6, 0: none).

    Raises
    ------
    CosimError : libcosim failed to load the package, set the speed, observe or step (the message
        names the FMU instance and the variable or time, with libcosim's message).
    """
    info = read_system(ssp)
    step_ns = step_nanoseconds(communication_step)
    H = step_ns / NANOSECONDS
    steps = int(math.ceil(profile.duration / H - 1e-9))
    run = CosimRun(Path(ssp), step_ns, steps)
    if lead:
        run.set_lead(lead)
    model = info.model
    every_node = set(info.observed) == set(range(model.rotor.n_nodes))
    recorded = info.observed if every_node and snapshots else sorted(set(observe or info.observed))
    missing = sorted(set(recorded) - set(info.observed))
    if missing:
        raise InputError(f"observe: the package's rotor FMU has no outputs for nodes {missing} "
                         f"(it observes {info.observed})")
    names = ["angle"] + [f"{axis}_{node}" for node in recorded for axis in ("x", "y")]
    run.record(names)
    t = np.arange(steps + 1) * H
    midpoint = profile.speed(t[:-1] + H / 2)
    every = progress_stride(steps)
    done = 0
    try:
        for k in range(steps):
            run.set_speed(float(midpoint[k]))
            run.step(float(t[k]))
            done = k + 1
            if progress is not None and done % every == 0:
                progress(done, steps)
    except KeyboardInterrupt as stop:   # keep the steps done so far
        raise RunInterrupted(_result(run, info, names, recorded, observe, t, profile, snapshots if every_node else 0,
                                     steps, done).truncated(done + 1)) from stop
    return _result(run, info, names, recorded, observe, t, profile, snapshots if every_node else 0, steps, steps)


def _result(run, info, names, recorded, observe, t, profile, snapshots: int, steps: int, done: int) -> RunupResult:
    """The run's result from libcosim's observer after ``done`` of its ``steps`` steps (samples after
    ``done`` are zeros: the caller truncates them)."""
    model = info.model
    series = {name: np.zeros(steps + 1) for name in names}
    for name in names if done else ():
        series[name][1:done + 1] = run.samples(name, done)
    z_all = np.stack([series[f"x_{n}"] + 1j * series[f"y_{n}"] for n in recorded], axis=1)
    nodes = np.array(sorted(set(observe or info.observed)), dtype=int)
    z = z_all[:, [recorded.index(n) for n in nodes]]
    snap = [k for k in sorted(snapshot_steps(steps, snapshots)) if k <= done]
    return RunupResult(model.rotor.name, model.scheme, t, profile.speed(t), series["angle"], nodes,
                       model.node_positions[nodes], z, t[snap], z_all[snap].reshape(len(snap), model.rotor.n_nodes),
                       info.internal_step)


class PackageEngine:
    """The Engine protocol (``run(request, progress)``) on one package of
    :func:`~rotorsim.cosim.system.build_system`: the request's profile, nodes and snapshots; its model
    must be the package's.  Samples every ``sample_every`` communication steps of ``communication_step``
    (default: the package's internal step); ``lead``: the controllers' delay compensation (s, 0: none)."""

    #: Digital AMB controllers run sampled, as the machine's (verification.verify predicts the sampled system).
    samples_controllers = True

    def __init__(self, ssp, communication_step: float | None = None, lead: float = 0.0):
        self.ssp = Path(ssp)
        self.communication_step = communication_step
        self.lead = lead

    def __enter__(self) -> PackageEngine:
        return self

    def __exit__(self, *exc) -> None:
        return None

    def run(self, request: RunRequest, progress=None) -> RunupResult:
        if request.initial is not None:
            raise RunRequestError("the co-simulation starts at rest: a request with an initial state runs on "
                                  "the numpy engine", "initial")
        H = self.communication_step or read_system(self.ssp).internal_step
        try:
            result = run_system(self.ssp, request.profile, H, progress, observe=request.nodes.tolist(),
                                snapshots=request.snapshots, lead=self.lead)
        except RunInterrupted as stop:
            raise RunInterrupted(_sampled(stop.result, request.sample_every)) from stop
        return _sampled(result, request.sample_every)


def _sampled(result: RunupResult, every: int) -> RunupResult:
    """Every ``every``-th sample of a run (and its last), as the request asked."""
    if every == 1:
        return result
    keep = np.unique(np.r_[np.arange(0, len(result.t), every), len(result.t) - 1])
    return replace(result, t=result.t[keep], speed=result.speed[keep], angle=result.angle[keep], z=result.z[keep])


class CosimEngine:
    """The Engine protocol through libcosim for any model: each run writes the model's system
    (:func:`~rotorsim.cosim.system.build_system`, the AMBs as controller FMUs; internal step the
    request's ``dt``) and runs it with :class:`PackageEngine`.  The communication step is
    ``communication_step`` when given (rounded down to whole nanoseconds); by default the loop analysis
    chooses it (:func:`rotorsim.cosim.loop.run_choice`, at the profile's lowest, highest and breakpoint speeds): the
    largest step up to ``dt`` that is stable and accurate for the modes up to the run's top speed; with digital
    controllers the step of :func:`rotorsim.cosim.digital.digital_choice`, the largest divisor of their sample period
    at which the co-simulation keeps the sampled system's modes.  The
    controllers compensate the loop's delay (``lead`` = ``lead_steps`` steps; by default
    :data:`rotorsim.cosim.loop.COMPENSATION`, 0: uncompensated)."""

    samples_controllers = True

    def __init__(self, communication_step: float | None = None, lead_steps: float = COMPENSATION):
        self.communication_step = communication_step
        self.lead_steps = lead_steps

    def __enter__(self) -> CosimEngine:
        return self

    def __exit__(self, *exc) -> None:
        return None

    def step_for(self, request: RunRequest) -> float:
        """The communication step of ``request``'s run (see the class docstring)."""
        if self.communication_step is not None:
            return step_nanoseconds(self.communication_step) / NANOSECONDS
        if not amb_supports(request.model):     # no controllers: no loop, one internal step per step
            return step_nanoseconds(request.dt) / NANOSECONDS
        if digital_ambs(request.model):          # digital controllers: a step dividing their sample period
            choice = digital_choice(request.model, request.dt, request.profile.omega, self.lead_steps)
            return step_nanoseconds(choice.step) / NANOSECONDS
        choice = run_choice(request.model, request.dt, request.profile.omega, self.lead_steps, start=request.dt)
        return step_nanoseconds(choice.step) / NANOSECONDS

    def run(self, request: RunRequest, progress=None) -> RunupResult:
        step = self.step_for(request)
        with tempfile.TemporaryDirectory(prefix="rotorsim-cosim-") as tmp:
            ssp = build_system(request.model, Path(tmp) / "system.ssp", request.excitations,
                               observe=request.wanted_nodes().tolist(), internal_step=request.dt)
            return PackageEngine(ssp, step, lead=self.lead_steps * step).run(request, progress)
