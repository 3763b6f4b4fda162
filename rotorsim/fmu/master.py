"""A co-simulation master on fmpy: :class:`FMUEngine` runs a
:class:`~rotorsim.simulation.RunRequest` through the FMU, with the meaning of
the numpy engine (:mod:`rotorsim.transient`).

Communication points are the request's (:mod:`rotorsim.simulation`): the
samples t_n = n H (H = ``sample_every`` dt) plus the speed profile's
breakpoints; outputs are read at the samples.  At the start and wherever the
profile's slope changes (a breakpoint) the master sets the speed Omega(t_c)
and, with fmi2SetRealInputDerivatives, the slope of the segment that follows;
in between the FMU's speed follows that slope on its own, so it is the
profile's within every step, and the FMU recomputes its acceleration where
the slope changes.  The FMU takes ceil(L / dt) equal internal steps of its
Newmark scheme per communication step of length L, as the numpy engine does:
the runs are step for step the same (times, speeds, slopes, angles, scheme).
With the FMU's output buffer one fmi2DoStep spans up to B samples and stops at
each inside (``c/model_buffer.c``), the same internal steps as one
communication step a sample; one fmi2GetReal reads the block (:mod:`rotorsim.fmu.sampling`).

The FMU carries one force of each kind (unbalance, backward, ratio force).

Examples
--------
>>> from rotorsim.model import Material, Rotor, Section, Support, Disc
>>> from rotorsim.assembly import assemble
>>> from rotorsim.excitation import Unbalance
>>> from rotorsim.transient import simulate
>>> rotor = Rotor("shaft", (Section(0.6, 6, Material(2e11, 7810.0), diameter=0.015),),
...               supports=(Support(0.0), Support(0.6)), discs=(Disc(0.2, 1.0, 0.005, 0.01),))
>>> model, profile = assemble(rotor), SpeedProfile.ramp(100.0, 120.0, rate=200.0)
>>> fmu = simulate_fmu(model, profile, [Unbalance(0.2, 1e-4)], dt=1e-4)
>>> ref = simulate(model, profile, [Unbalance(0.2, 1e-4)], dt=1e-4)
>>> fmu.z.shape, bool(abs(fmu.z - ref.z).max() < 1e-9 * abs(ref.z).max())
((1001, 1), True)
"""
from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from ..assembly import Model
from ..drive.engine import DrivenRequest, DrivenResult
from ..profiles import SpeedProfile
from ..simulation import Progress, RunInterrupted, RunRequest, RunupResult, result_of
from .driven import check_driven, run_driven_on
from .errors import FMUInputError
from .export import build_fmu, default_buffer, library
from .parameters import FMUParameters
from .resource import model_bands, node_dof_map, unpack
from .sampling import SampledRun
from .slave import RotorSlave, observed_nodes, unzipped_resource


def check_fmu(fmu_path, model: Model, description, nodes) -> None:
    """The FMU at fmu_path must hold this model and have outputs for every node asked for."""
    data = unpack(unzipped_resource(fmu_path))
    ours = model_bands(model)
    differs = [name for name in ours if data.bands[name].shape != ours[name].shape
               or not np.array_equal(data.bands[name], ours[name])]
    if differs or not np.array_equal(data.node_dof, node_dof_map(model)):
        raise FMUInputError(f"fmu_path {fmu_path} holds another model ({', '.join(differs) or 'DOF map'} differ)")
    missing = sorted(set(int(i) for i in nodes) - set(observed_nodes(description)))
    if missing:
        raise FMUInputError(f"fmu_path {fmu_path} has no outputs for nodes {missing} "
                            f"(it observes {observed_nodes(description)})")


def run_on(slave: RotorSlave, request: RunRequest, progress: Progress | None = None) -> RunupResult:
    """Run ``request`` on an instantiated FMU of its model (reset first, so a slave serves many runs).

    With an output buffer (``slave.buffer`` > 0) one fmi2DoStep and one fmi2GetReal carry up to
    ``slave.buffer`` samples (:func:`rotorsim.fmu.sampling.blocks`); without one, every sample is a step and
    a read.
    """
    if request.initial is not None:
        raise FMUInputError("the FMU starts at rest: a request with an initial state runs on the numpy engine",
                            "initial")
    params = FMUParameters.of(request)
    profile = request.profile
    run = SampledRun(slave, request)
    t = run.t
    speed = profile.speed(t)
    slope = profile.accel((t[:-1] + t[1:]) / 2)
    # Python floats in the loop: numpy scalars cost more per step than the FMU's internal step.
    speeds, slopes = speed.tolist(), slope.tolist()
    slave.reset()
    slave.set_parameters(params.real_values(), run.integers(params.integer_values()))
    slave.initialize(0.0, float(t[-1]), speeds[0], slopes[0])

    def new_slope(a: int) -> None:
        if a and slopes[a] != slopes[a - 1]:   # the FMU recomputes its acceleration then
            slave.set_speed(speeds[a], slopes[a])

    def result() -> RunupResult:
        shapes_t, shapes = run.kept_shapes()
        return result_of(request, run.samples, profile.speed(run.samples), run.raw[:, 0], run.z(), shapes_t, shapes)

    try:
        run.run(slope, progress, new_slope)
    except KeyboardInterrupt as stop:   # keep the samples read so far (the next run resets the FMU)
        raise RunInterrupted(result().truncated(run.count)) from stop
    return result()


class FMUEngine:
    """The FMU engine (:class:`rotorsim.simulation.Engine`), owned by its caller (one command, one
    verification, one worker).

    It keeps one extracted, instantiated FMU per (model, nodes read) and sets the
    run's excitations, damping and internal step as parameters for each run;
    :meth:`close` (or leaving it as a context manager) frees them.  Its FMUs have an
    output buffer of ``buffer`` samples (default: ``export.default_buffer`` of the nodes
    read, 64 for up to 15 nodes); ``buffer=0``: none, one fmi2DoStep and one
    fmi2GetReal a sample.

    :meth:`run_driven` runs a torque-driven :class:`~rotorsim.drive.engine.DrivenRequest` on a
    torque-driven FMU of its model and drive (:mod:`rotorsim.fmu.driven`), with the same buffer, its rows
    carrying the spin's columns too.
    """

    def __init__(self, buffer: int | None = None) -> None:
        self.buffer = buffer
        self.binary: bytes | None = None
        self._slaves: dict[tuple, RotorSlave] = {}
        self._tmp = tempfile.TemporaryDirectory(prefix="rotorsim-engine-")

    def run(self, request: RunRequest, progress: Progress | None = None) -> RunupResult:
        return run_on(self._slave(request), request, progress)

    def run_driven(self, driven: DrivenRequest, progress: Progress | None = None) -> DrivenResult:
        """The torque-driven run ``driven`` through the FMU (rotorsim.fmu.driven: no energy checkpoints)."""
        check_driven(driven)
        return run_driven_on(self._slave(driven.request, driven), driven, progress)

    def _slave(self, request: RunRequest, driven: DrivenRequest | None = None) -> RotorSlave:
        nodes = tuple(request.wanted_nodes().tolist())
        key: tuple = (request.model, nodes) if driven is None else (request.model, nodes, driven.drive)
        if key not in self._slaves:
            if self.binary is None:
                self.binary = library()
            path = Path(self._tmp.name) / f"rotor{len(self._slaves)}.fmu"
            buffer = default_buffer(len(nodes), driven is not None) if self.buffer is None else self.buffer
            build_fmu(request.model, path, request.excitations, observe=nodes, internal_step=request.dt,
                      binary=self.binary, buffer=buffer, drive=None if driven is None else driven.drive,
                      start_speed=float(request.profile.omega[0]) if driven is not None else 0.0)
            self._slaves[key] = RotorSlave(path)
        return self._slaves[key]

    def close(self) -> None:
        for slave in self._slaves.values():
            slave.close()
        self._slaves.clear()
        self._tmp.cleanup()

    def __enter__(self) -> FMUEngine:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def simulate_fmu(model: Model, profile: SpeedProfile, excitations, dt: float, observe=None, snapshots: int = 0,
                 progress: Progress | None = None, fmu_path=None, sample_every: int = 1) -> RunupResult:
    """Run up from rest over the whole profile through the FMU, internal step ``dt``.

    Parameters
    ----------
    observe, snapshots, progress, sample_every : as in :func:`rotorsim.transient.simulate`.
    fmu_path : an FMU built by :func:`build_fmu` from the same model (default: build one in a temporary
        directory); it must observe the nodes asked for, and every node when ``snapshots`` > 0.

    Raises
    ------
    FMUCallError : an FMI call failed (names the function, carries the FMU's messages).
    RunRequestError, FMUInputError : arguments the run cannot use.
    """
    request = RunRequest.of(model, profile, excitations, dt, observe, snapshots, sample_every)
    if fmu_path is None:
        with FMUEngine() as engine:
            return engine.run(request, progress)
    with RotorSlave(fmu_path) as slave:
        check_fmu(fmu_path, model, slave.description, request.wanted_nodes())
        return run_on(slave, request, progress)
