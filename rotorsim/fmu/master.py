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
from ..profiles import SpeedProfile
from ..simulation import Progress, RunRequest, RunupResult, progress_stride, result_of
from . import variables as v
from .errors import FMUInputError
from .export import build_fmu, library
from .parameters import FMUParameters
from .resource import model_bands, node_dof_map, unpack
from .slave import RotorSlave, observed_nodes, output_vrs_of, unzipped_resource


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
    """Run ``request`` on an instantiated FMU of its model (reset first, so a slave serves many runs)."""
    if request.initial is not None:
        raise FMUInputError("the FMU starts at rest: a request with an initial state runs on the numpy engine",
                            "initial")
    params = FMUParameters.of(request)
    profile = request.profile
    t = request.communication_points()
    samples = request.sample_times()
    is_sample = np.isin(t, samples)
    speed = profile.speed(t)
    slope = profile.accel((t[:-1] + t[1:]) / 2)
    n_nodes = request.model.rotor.n_nodes
    read = slave.reader([v.ANGLE] + output_vrs_of(slave.description, request.nodes))
    raw = np.zeros((len(samples), len(read.array)))   # angle, x, y per node: one row per sample
    shape_read = slave.reader(output_vrs_of(slave.description, range(n_nodes))) if request.snapshots else None
    snap_at = request.snapshot_samples()
    shapes_t, shapes = [], []
    steps = len(t) - 1
    every = progress_stride(steps)
    # Python floats and bools in the loop: numpy scalars cost more per step than the FMU's internal step.
    times, speeds, slopes, sampled = t.tolist(), speed.tolist(), slope.tolist(), is_sample.tolist()
    slave.reset()
    slave.set_parameters(params.real_values(), params.integer_values())
    slave.initialize(0.0, times[-1], speeds[0], slopes[0])
    n = 0
    with slave.checked():
        for k in range(steps + 1):
            if k:
                if k > 1 and slopes[k - 1] != slopes[k - 2]:   # the FMU recomputes its acceleration then
                    slave.set_speed(speeds[k - 1], slopes[k - 1])
                slave.step(times[k - 1], times[k] - times[k - 1])
                if progress is not None and k % every == 0:
                    progress(k, steps)
            if not sampled[k]:
                continue
            raw[n] = read.read()
            if shape_read is not None and n in snap_at:
                out = shape_read.read()
                shapes_t.append(times[k])
                shapes.append(out[0::2] + 1j * out[1::2])
            n += 1
        slave.fmu.terminate()
    angle, zrec = raw[:, 0], raw[:, 1::2] + 1j * raw[:, 2::2]
    return result_of(request, samples, profile.speed(samples), angle, zrec, shapes_t, shapes)


class FMUEngine:
    """The FMU engine (:class:`rotorsim.simulation.Engine`), owned by its caller (one command, one
    verification, one worker).

    It keeps one extracted, instantiated FMU per (model, nodes read) and sets the
    run's excitations, damping and internal step as parameters for each run;
    :meth:`close` (or leaving it as a context manager) frees them.
    """

    def __init__(self) -> None:
        self.binary: bytes | None = None
        self._slaves: dict[tuple[Model, tuple[int, ...]], RotorSlave] = {}
        self._tmp = tempfile.TemporaryDirectory(prefix="rotorsim-engine-")

    def run(self, request: RunRequest, progress: Progress | None = None) -> RunupResult:
        return run_on(self._slave(request), request, progress)

    def _slave(self, request: RunRequest) -> RotorSlave:
        key = (request.model, tuple(request.wanted_nodes().tolist()))
        if key not in self._slaves:
            if self.binary is None:
                self.binary = library()
            path = Path(self._tmp.name) / f"rotor{len(self._slaves)}.fmu"
            build_fmu(request.model, path, request.excitations, observe=key[1], internal_step=request.dt,
                      binary=self.binary)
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
