"""Torque-driven runs through the rotor FMU: a :class:`~rotorsim.drive.engine.DrivenRequest` in, a
:class:`~rotorsim.drive.engine.DrivenResult` out, with the meaning of the numpy
:class:`~rotorsim.drive.engine.DrivenEngine`.

The FMU is exported with the request's drive (:mod:`rotorsim.fmu.drive_fmu`); its parameters are set from
the request (the unbalance, damping, gravity, internal step = dt; the drive's numbers, the total inertia J
and the start speed W0).  The master steps it over the request's communication points (its samples): each
step of length L takes ceil(L / dt) equal internal steps of the scheme of rotorsim.drive.stepper
(``c/model_drive.c``), the internal steps of the numpy engine, so the runs agree to roundoff
(tests/test_drive_fmu.py: 1e-9).  At each sample it reads angle, the observed nodes' z, speed, spin
acceleration, motor torque and the unbalance's reaction torque, up to a buffer of samples in one fmi2DoStep
and one fmi2GetReal as a prescribed-speed run does (``c/model_buffer.c``); the supply fraction is the drive's
own (:meth:`rotorsim.drive.curves.Drive.supply`).

What differs from the numpy engine's result: no energy checkpoints (``balance_t`` and the work and energy
arrays are empty, so ``energy_balance_error`` is the numpy engine's only: the FMU does not integrate the
work), and ``beyond_table`` looks at the samples' speeds, not every internal step's.
"""
from __future__ import annotations

import numpy as np

from ..drive.engine import DrivenRequest, DrivenResult
from ..simulation import Progress, RunInterrupted, result_of
from . import variables as v
from .drive_fmu import DriveParameters, check_drivable
from .errors import FMUInputError
from .parameters import FMUParameters
from .sampling import SampledRun
from .slave import RotorSlave

#: What the master reads at each sample after the angle and the observed nodes' x, y: the buffered row's spin
#: columns (rotorsim.fmu.variables.DRIVE_BUFFER_COLUMNS), in its order.
SPIN_VRS = (v.SPEED, v.SPIN_ACCELERATION, v.MOTOR_TORQUE, v.UNBALANCE_TORQUE)


def check_driven(driven: DrivenRequest) -> None:
    """What the torque-driven FMU does not run (one line; rotorsim.fmu.drive_fmu.check_drivable)."""
    request = driven.request
    check_drivable(request.model, request.excitations)
    if request.initial is not None:
        raise FMUInputError("the FMU starts at rest: a request with an initial state runs on the numpy engine",
                            "initial")


def run_driven_on(slave: RotorSlave, driven: DrivenRequest, progress: Progress | None = None) -> DrivenResult:
    """Run ``driven`` on an instantiated torque-driven FMU of its model and drive (reset first).

    With an output buffer (``slave.buffer`` > 0) one fmi2DoStep and one fmi2GetReal carry up to ``slave.buffer``
    samples, each row the angle, the nodes' x, y and the spin columns (:mod:`rotorsim.fmu.sampling`, as a
    prescribed-speed run's); without one, every sample is a step and a read of the same values."""
    check_driven(driven)
    request, drive = driven.request, driven.drive
    params = FMUParameters.of(request)
    spin = DriveParameters.of(drive, driven.inertia, float(request.profile.omega[0]))
    run = SampledRun(slave, request, SPIN_VRS)
    slave.reset()
    slave.set_parameters(params.real_values() | spin.real_values(), run.integers(params.integer_values()))
    slave.initialize(0.0, float(run.t[-1]))
    try:
        run.run(np.zeros(len(run.t) - 1), progress)
    except KeyboardInterrupt as stop:   # keep the samples read so far (the next run resets the FMU)
        raise RunInterrupted(_result(driven, run).run.truncated(run.count)) from stop
    return _result(driven, run)


def _result(driven: DrivenRequest, run: SampledRun) -> DrivenResult:
    request, drive = driven.request, driven.drive
    speed, accel, torque, unbalance = run.raw[:, run.width - len(SPIN_VRS):].T
    shapes_t, shapes = run.kept_shapes()
    result = result_of(request, run.samples, speed, run.raw[:, 0], run.z(), shapes_t, shapes)
    supply = np.array([drive.supply(float(s)) for s in run.samples])
    return DrivenResult.without_balance(result, torque.copy(), supply, accel.copy(), unbalance.copy(), driven.inertia,
                                        drive.beyond_table(float(speed.max())))
