"""A co-simulation master on fmpy: run-ups through the FMU, with the meaning of
:func:`rotorsim.transient.simulate`.

Communication points are t_n = n H (H = ``output_interval``, by default
``dt``) plus the speed profile's breakpoints.  At each point the master sets
the speed Omega(t_n) and, with fmi2SetRealInputDerivatives, the slope of the
profile's segment up to the next point, so the FMU's speed is the profile's
exactly within every step; the FMU takes ceil(H / dt) equal internal steps of
its Newmark scheme per step.  With H = dt the run is step for step the numpy
reference's (same times, speeds, slopes, angles and scheme).

Differences from the numpy engine: ``snapshots`` include t = 0, and the FMU
carries one force of each kind (unbalance, backward, ratio force).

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
from ..transient import RunupResult, TransientError, default_nodes, progress_stride, snapshot_steps
from . import variables as v
from .errors import FMUInputError
from .export import build_fmu, compile_binary
from .parameters import FMUParameters
from .resource import model_bands, node_dof_map, unpack
from .slave import RotorSlave, observed_nodes, output_vrs_of, unzipped_resource


def communication_points(profile: SpeedProfile, interval: float) -> np.ndarray:
    """n * interval up to the end of the profile (covering it), merged with the profile's breakpoints.

    A breakpoint within 1e-9 interval of a grid point is that grid point.
    """
    steps = int(np.ceil(profile.duration / interval - 1e-9))
    grid = np.arange(steps + 1) * interval
    at = np.clip(np.searchsorted(grid, profile.t), 1, len(grid) - 1)
    nearest = np.minimum(np.abs(grid[at] - profile.t), np.abs(grid[at - 1] - profile.t))
    return np.union1d(grid, profile.t[nearest > 1e-9 * interval])


def _check_steps(dt, output_interval) -> float:
    if not (dt > 0 and np.isfinite(dt)):
        raise TransientError(f"dt must be > 0, got {dt!r}")
    interval = dt if output_interval is None else output_interval
    if not (interval > 0 and np.isfinite(interval)):
        raise TransientError(f"output_interval must be > 0, got {output_interval!r}")
    return float(interval)


def _check_fmu(fmu_path, model: Model, description, nodes) -> None:
    """The FMU at fmu_path must hold this model and have outputs for every node asked for."""
    data = unpack(unzipped_resource(fmu_path))
    ours = model_bands(model)
    differs = [name for name in ours if data.bands[name].shape != ours[name].shape
               or not np.array_equal(data.bands[name], ours[name])]
    if differs or not np.array_equal(data.node_dof, node_dof_map(model)):
        raise FMUInputError(f"fmu_path {fmu_path} holds another model ({', '.join(differs) or 'DOF map'} differ)")
    missing = sorted(set(nodes) - set(observed_nodes(description)))
    if missing:
        raise FMUInputError(f"fmu_path {fmu_path} has no outputs for nodes {missing} "
                            f"(it observes {observed_nodes(description)})")


def simulate_fmu(model: Model, profile: SpeedProfile, excitations, dt: float, observe=None, snapshots: int = 0,
                 progress=None, fmu_path=None, output_interval: float | None = None,
                 binary: bytes | None = None) -> RunupResult:
    """Run up from rest over the whole profile through the FMU, internal step ``dt``.

    Parameters
    ----------
    observe, snapshots, progress : as in :func:`rotorsim.transient.simulate`.
    fmu_path : an FMU built by :func:`build_fmu` from the same model (default:
        build one in a temporary directory); it must observe the nodes asked
        for, and every node when ``snapshots`` > 0.
    output_interval : the communication step H (default ``dt``); results are
        recorded at every communication point (``result.t``), ``result.dt`` is ``dt``.
    binary : the FMU's compiled library (:func:`~rotorsim.fmu.export.compile_binary`) when
        building one; :class:`FMUEngine` keeps it for many runs.

    Raises
    ------
    FMUCallError : an FMI call failed (names the function, carries the FMU's messages).
    TransientError, FMUInputError : arguments the run cannot use.
    """
    interval = _check_steps(dt, output_interval)
    params = FMUParameters.of(model, excitations, dt)
    nodes = sorted({int(i) for i in observe}) if observe is not None else default_nodes(model, excitations)
    if any(not 0 <= i < model.rotor.n_nodes for i in nodes):
        raise FMUInputError(f"observe: nodes must be in [0, {model.rotor.n_nodes}), got {nodes}")
    wanted = list(range(model.rotor.n_nodes)) if snapshots else nodes
    with tempfile.TemporaryDirectory(prefix="rotorsim-run-") as tmp:
        if fmu_path is None:
            fmu_path = build_fmu(model, Path(tmp) / "rotor.fmu", excitations, observe=wanted, internal_step=dt,
                                 binary=binary)
        with RotorSlave(fmu_path) as slave:
            _check_fmu(fmu_path, model, slave.description, wanted)
            return _run(slave, model, profile, params, nodes, snapshots, progress, interval)


def _run(slave: RotorSlave, model: Model, profile: SpeedProfile, params: FMUParameters, nodes, snapshots,
         progress, interval) -> RunupResult:
    t = communication_points(profile, interval)
    speed = profile.speed(t)
    slope = profile.accel((t[:-1] + t[1:]) / 2)
    steps = len(t) - 1
    zrec = np.zeros((steps + 1, len(nodes)), dtype=complex)
    angle = np.zeros(steps + 1)
    read = slave.reader([v.ANGLE] + output_vrs_of(slave.description, nodes))
    shape_read = slave.reader(output_vrs_of(slave.description, range(model.rotor.n_nodes))) if snapshots else None
    snap_at = snapshot_steps(steps, snapshots)
    shapes_t, shapes = [], []
    every = progress_stride(steps)
    slave.set_parameters(params.real_values(), params.integer_values())
    slave.initialize(0.0, float(t[-1]), float(speed[0]), float(slope[0]))
    with slave.checked():
        for k in range(steps + 1):
            if k:
                if k > 1:
                    slave.set_speed(speed[k - 1], slope[k - 1])
                slave.step(t[k - 1], t[k] - t[k - 1])
            out = read.read()
            angle[k] = out[0]
            zrec[k] = out[1::2] + 1j * out[2::2]
            if k in snap_at:
                s = shape_read.read()
                shapes_t.append(t[k])
                shapes.append(s[0::2] + 1j * s[1::2])
            if progress is not None and k % every == 0 and k:
                progress(k, steps)
        slave.fmu.terminate()
    shapes_arr = np.array(shapes, dtype=complex).reshape(len(shapes), model.rotor.n_nodes)
    return RunupResult(model.rotor.name, model.scheme, t, speed, angle, np.array(nodes, dtype=int),
                       model.node_positions[nodes], zrec, np.array(shapes_t), shapes_arr, params.internal_step)


class FMUEngine:
    """:func:`simulate_fmu` for many runs: it compiles the FMU's library once, at its first run,
    and keeps it (the library does not depend on the model).  Owned by its caller, e.g. one
    command or one verification; ``engine(model, profile, excitations, dt, ...)``."""

    def __init__(self):
        self.binary: bytes | None = None

    def __call__(self, model: Model, profile: SpeedProfile, excitations, dt: float, **options) -> RunupResult:
        if self.binary is None and options.get("fmu_path") is None:
            self.binary = compile_binary()
        return simulate_fmu(model, profile, excitations, dt, binary=self.binary, **options)
