"""Torque-driven runs through the rotor FMU: a :class:`~rotorsim.drive.engine.DrivenRequest` in, a
:class:`~rotorsim.drive.engine.DrivenResult` out, with the meaning of the numpy
:class:`~rotorsim.drive.engine.DrivenEngine`.

The FMU is exported with the request's drive (:mod:`rotorsim.fmu.drive_fmu`); its parameters are set from
the request (the unbalance, damping, gravity, internal step = dt; the drive's numbers, the total inertia J
and the start speed W0).  The master steps it over the request's communication points (its samples): each
step of length L takes ceil(L / dt) equal internal steps of the scheme of rotorsim.drive.stepper
(``c/model_drive.c``), the internal steps of the numpy engine, so the runs agree to roundoff
(tests/test_drive_fmu.py: 1e-9).  At each sample it reads speed, angle, spin acceleration, motor torque,
the unbalance's reaction torque and the observed nodes' z; the supply fraction is the drive's own
(:meth:`rotorsim.drive.curves.Drive.supply`).

What differs from the numpy engine's result: no energy checkpoints (``balance_t`` and the work and energy
arrays are empty, so ``energy_balance_error`` is the numpy engine's only: the FMU does not integrate the
work), and ``beyond_table`` looks at the samples' speeds, not every internal step's.
"""
from __future__ import annotations

import numpy as np

from ..drive.engine import DrivenRequest, DrivenResult
from ..simulation import Progress, RunInterrupted, progress_stride, result_of
from . import variables as v
from .drive_fmu import DriveParameters, check_drivable
from .errors import FMUInputError
from .parameters import FMUParameters
from .slave import RotorSlave, output_vrs_of

#: What the master reads at each sample, before the observed nodes' x, y.
SPIN_VRS = (v.SPEED, v.ANGLE, v.SPIN_ACCELERATION, v.MOTOR_TORQUE, v.UNBALANCE_TORQUE)


def check_driven(driven: DrivenRequest) -> None:
    """What the torque-driven FMU does not run (one line; rotorsim.fmu.drive_fmu.check_drivable)."""
    request = driven.request
    check_drivable(request.model, request.excitations, (), 0)
    if request.initial is not None:
        raise FMUInputError("the FMU starts at rest: a request with an initial state runs on the numpy engine",
                            "initial")


def run_driven_on(slave: RotorSlave, driven: DrivenRequest, progress: Progress | None = None) -> DrivenResult:
    """Run ``driven`` on an instantiated torque-driven FMU of its model and drive (reset first)."""
    check_driven(driven)
    request, drive = driven.request, driven.drive
    params = FMUParameters.of(request)
    spin = DriveParameters.of(drive, driven.inertia, float(request.profile.omega[0]))
    t = request.communication_points()
    samples = request.sample_times()
    sampled = np.isin(t, samples).tolist()
    times = t.tolist()
    read = slave.reader(list(SPIN_VRS) + output_vrs_of(slave.description, request.nodes))
    raw = np.zeros((len(samples), len(read.array)))
    shape_read = slave.reader(output_vrs_of(slave.description, range(request.model.rotor.n_nodes))) \
        if request.snapshots else None
    snap_at = request.snapshot_samples()
    shapes_t: list[float] = []
    shapes: list[np.ndarray] = []
    steps = len(t) - 1
    every = progress_stride(steps)
    slave.reset()
    slave.set_parameters(params.real_values() | spin.real_values(), params.integer_values())
    slave.initialize(0.0, times[-1])

    def record(n: int, time: float) -> None:
        raw[n] = read.read()
        if shape_read is not None and n in snap_at:
            out = shape_read.read()
            shapes_t.append(time)
            shapes.append(out[0::2] + 1j * out[1::2])

    n = 0
    try:
        with slave.checked():
            record(0, times[0])
            n = 1
            for a in range(steps):
                slave.step(times[a], times[a + 1] - times[a])
                if sampled[a + 1]:
                    record(n, times[a + 1])
                    n += 1
                if progress is not None and (a + 1) % every == 0:
                    progress(a + 1, steps)
            slave.fmu.terminate()
    except KeyboardInterrupt as stop:   # keep the samples read so far (the next run resets the FMU)
        raise RunInterrupted(_result(driven, samples, raw, shapes_t, shapes).run.truncated(n)) from stop
    return _result(driven, samples, raw, shapes_t, shapes)


def _result(driven: DrivenRequest, samples: np.ndarray, raw: np.ndarray, shapes_t, shapes) -> DrivenResult:
    request, drive = driven.request, driven.drive
    speed, angle, accel, torque, unbalance = raw[:, :5].T
    z = raw[:, 5::2] + 1j * raw[:, 6::2]
    kept = min(len(shapes), len(shapes_t))
    run = result_of(request, samples, speed, angle, z, shapes_t[:kept], shapes[:kept])
    supply = np.array([drive.supply(float(s)) for s in samples])
    return DrivenResult.without_balance(run, torque.copy(), supply, accel.copy(), unbalance.copy(), driven.inertia,
                                        drive.beyond_table(float(speed.max())))
