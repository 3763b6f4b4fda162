"""A torque-driven rotor and its drive as two FMUs, co-simulated in libcosim (docs/torque-drive.md, section 8).

The package of :func:`build_driven_system` holds the torque-driven rotor FMU (``rotor``: its own drive
curve zero, ``inertia`` the rotor's and the motor's J, the spin driven by its input ``torque`` alone;
:mod:`rotorsim.fmu.drive_fmu`) and the drive FMU (``motor``: :mod:`rotorsim.cosim.motor_fmu`), connected::

    rotor.speed  ->  motor.speed
    motor.torque ->  rotor.torque

and, for a rotor on magnetic bearings, the rotor FMU has a port at each AMB and each AMB is its controller FMU
``amb<k>``, connected as :mod:`rotorsim.cosim.system` connects them: the drive and the controllers in one package.
Its communication step is then the loop analysis' (:func:`driven_step`), over the run's start speed and the
drive's top speed.

``resources/rotorsim.json`` holds the rotor (as in :mod:`rotorsim.cosim.system`) and, under
``notes["drive"]``, the drive file and the start speed.

**The coupling error.**  libcosim's fixed-step master reads the motor's torque of the speed it was given
at t_k after the motor's step, at t_{k+1}, and the rotor holds it over [t_{k+1}, t_{k+2}]: the torque the
rotor receives at t is T(W(t_k), t_{k+1}), of a speed on average 1.5 H old and a time 0.5 H old.  To first
order in H the co-simulated speed then differs from the continuous one by (:func:`coupling_error`)

    dW(t) = -(H / J) [ 1.5 (T(W(t), t) - T(W_0, 0)) - R(t) ],   R(t) = integral of dT/dt (at fixed W),

T the drive's net torque and R the part of its change the supply ramp makes: the loop's delay
integrated along the run.  A falling torque-speed curve (a DC motor's) makes the co-simulated rotor run
ahead: the torque it gets belongs to a slower, stronger moment.
"""
from __future__ import annotations

import json
import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..amb_sampled import digital_ambs, period_of
from ..assembly import Model
from ..drive.curves import Drive, TableCurve
from ..drive.engine import DrivenResult
from ..drive.files import drive_from_dict, drive_to_dict
from ..errors import InputError
from ..excitation import Unbalance
from ..fmu.export import build_fmu
from ..fmu.parameters import default_internal_step
from ..io import rotor_to_toml
from ..simulation import RunInterrupted, default_nodes, progress_stride
from .digital import digital_choice, divides_period, sampled_machine
from .engine import NANOSECONDS, CosimError, CosimRun, step_nanoseconds
from .loop import COMPENSATION, LoopSearch, StepChoice, run_choice, run_speeds, unstable_text
from .motor_fmu import build_motor_fmu
from .ports import amb_supports, without_ambs
from .ssp import Component, Connection, write_ssp
from .system import META, ROTOR, amb_components, read_system
from .system import connections as amb_connections

MOTOR = "motor"
#: The mean delay of the speed the rotor's torque belongs to, and of the time, in communication steps.
SPEED_DELAY, TIME_DELAY = 1.5, 0.5


def connections() -> list[Connection]:
    return [Connection(ROTOR, "speed", MOTOR, "speed"), Connection(MOTOR, "torque", ROTOR, "torque")]


def build_driven_system(model: Model, path, excitations, drive: Drive, start_speed: float = 0.0, observe=None,
                        internal_step: float | None = None,
                        binaries: tuple[bytes | None, bytes | None, bytes | None] = (None, None, None)) -> Path:
    """Write the package of ``model`` driven by ``drive`` from ``start_speed`` (module docstring), atomically;
    ``binaries``: the rotor's, the drive's and the AMB controllers' compiled libraries, when the caller keeps them."""
    drive.check_start(float(start_speed))
    step = default_internal_step(model) if internal_step is None else internal_step
    observed = sorted({int(i) for i in observe}) if observe is not None else default_nodes(model, excitations)
    # The rotor's own curve gives nothing: its spin takes the motor FMU's torque, on the whole J.
    external = Drive(TableCurve((0.0, 1.0), (0.0, 0.0)), inertia=drive.inertia, name="external")
    free, ports = without_ambs(model)
    with tempfile.TemporaryDirectory(prefix="rotorsim-ssp-") as tmp:
        rotor = build_fmu(free, Path(tmp) / "rotor.fmu", excitations, observe=observed, internal_step=step,
                          binary=binaries[0], drive=external, start_speed=float(start_speed), external=True,
                          ports=ports)
        motor = build_motor_fmu(Path(tmp) / "motor.fmu", drive, binary=binaries[1])
        ambs = amb_components(model, Path(tmp), binaries[2])
        unbalance = list(excitations)[0]          # the torque-driven FMU carries one (checked by build_fmu)
        notes = {"drive": drive_to_dict(drive), "start_speed": float(start_speed), "excitation": "unbalance",
                 "amplitude": unbalance.me, "at": unbalance.at}
        meta = {"rotor_toml": rotor_to_toml(model.rotor), "scheme": model.scheme, "observed": observed,
                "internal_step": step, "ports": ports, "notes": notes}
        return write_ssp(path, model.rotor.name, [Component(ROTOR, rotor), Component(MOTOR, motor), *ambs],
                         connections() + amb_connections(len(ports)), extra={META: json.dumps(meta, indent=1).encode()})


@dataclass(frozen=True)
class DrivenSystem:
    """What a driven package says: its model, the drive and the start speed, the rotor's internal step."""

    model: Model
    drive: Drive
    start_speed: float
    observed: list[int]
    internal_step: float
    unbalance: Unbalance

    @property
    def inertia(self) -> float:
        return self.drive.total_inertia(self.model.rotor)


def read_driven_system(path, info=None) -> DrivenSystem:
    """The drive, start speed and rotor of a package of :func:`build_driven_system` (InputError for another);
    ``info``: its :func:`rotorsim.cosim.system.read_system`, when the caller has read it already."""
    info = read_system(path) if info is None else info
    if "drive" not in info.notes:
        raise InputError(f"{path} is a rotorsim system without a drive (build_driven_system writes one)", "ssp")
    notes = info.notes
    return DrivenSystem(info.model, drive_from_dict(notes["drive"]), float(notes.get("start_speed", 0.0)),
                        info.observed, info.internal_step, Unbalance(float(notes["at"]), float(notes["amplitude"])))


def driven_step(model: Model, internal_step: float, speeds, lead_steps: float = COMPENSATION,
                given: float | None = None) -> tuple[float, float, StepChoice | None]:
    """The communication step of a driven package run over ``speeds`` (its start and its drive's top speed), the
    AMB controllers' lead (s) and the loop analysed there: without AMBs ``given`` or the rotor's internal step, no
    loop; with continuous ones the largest step from the internal step down that is stable and accurate
    (:func:`rotorsim.cosim.loop.run_choice`); with digital ones :func:`rotorsim.cosim.digital.digital_choice`.
    A ``given`` step is analysed, not changed (with digital controllers, one that does not divide their sample
    period runs unanalysed: loop None).

    Raises InputError for a sampled system (digital controllers) unstable over ``speeds``, naming its growing
    root, and for a loop the analysis finds unstable at the step (:func:`rotorsim.cosim.loop.unstable_text`)."""
    if not amb_supports(model):
        return (internal_step if given is None else given), 0.0, None
    speed_list, _ = run_speeds(speeds)
    if digital_ambs(model):
        sampled, machine = sampled_machine(model, speed_list)
        if not machine.stable:
            raise InputError(unstable_text(f"the sampled system (digital AMBs every {period_of(model):.4g} s)",
                                          machine))
        if given is not None and not divides_period(period_of(model), given):
            return given, lead_steps * given, None
        choice = digital_choice(model, internal_step, speeds, lead_steps, step=given, sampled=sampled)
    elif given is not None:
        choice = LoopSearch(model, internal_step, speed_list, lead_steps=lead_steps).at(given)
    else:
        choice = run_choice(model, internal_step, speeds, lead_steps, start=internal_step)
    if not choice.stable:
        raise InputError(unstable_text(f"the co-simulated loop at the communication step {choice.step:.3g} s",
                                      choice.worst))
    H = step_nanoseconds(choice.step) / NANOSECONDS
    return H, lead_steps * H, choice


def run_driven_system(ssp, duration: float, communication_step: float, progress=None,
                      lead: float = 0.0) -> DrivenResult:
    """Run a driven package in libcosim for ``duration`` s, sampled at every communication point (H rounded down
    to whole nanoseconds), its AMB controllers (if any) extrapolating their input by ``lead`` (s; the loop's
    delay compensation, :func:`driven_step`).  Its energy is not integrated: the result has no energy
    checkpoints."""
    system = read_driven_system(ssp)
    step_ns = step_nanoseconds(communication_step)
    H = step_ns / NANOSECONDS
    steps = int(math.ceil(duration / H - 1e-9))
    run = CosimRun(Path(ssp), step_ns, steps)
    if lead and amb_supports(system.model):
        run.set_lead(lead)
    motor_index = run.index[MOTOR]
    motor_vr = {v.name.decode(): v.reference for v in run.execution.slave_variables(motor_index)}
    rotor_names = ["speed", "angle", "unbalance_torque", "spin_acceleration"] + \
        [f"{axis}_{node}" for node in system.observed for axis in ("x", "y")]
    run.record(rotor_names)
    from libcosimpy.CosimEnums import CosimVariableType
    for name in ("motor_torque", "supply"):
        if not run.observer.start_time_series(motor_index, motor_vr[name], CosimVariableType.REAL):
            raise CosimError(f"{MOTOR}.{name}: libcosim cannot observe it")
    every = progress_stride(steps)
    done = 0
    try:
        for k in range(steps):
            run.step(k * H)
            done = k + 1
            if progress is not None and done % every == 0:
                progress(done, steps)
    except KeyboardInterrupt as stop:
        raise RunInterrupted(_result(run, system, rotor_names, motor_index, motor_vr, H, steps, done).run
                             .truncated(done + 1)) from stop
    return _result(run, system, rotor_names, motor_index, motor_vr, H, steps, steps)


def _result(run, system: DrivenSystem, names, motor_index, motor_vr, H: float, steps: int, done: int) -> DrivenResult:
    from ..simulation import RunupResult

    series = {name: np.zeros(steps + 1) for name in names + ["motor_torque", "supply"]}
    series["speed"][0] = system.start_speed
    for name in names if done else ():
        series[name][1:done + 1] = run.samples(name, done)
    for name in ("motor_torque", "supply") if done else ():
        _, _, values = run.observer.time_series_real_samples(motor_index, motor_vr[name], 1, done)
        series[name][1:done + 1] = values
    t = np.arange(steps + 1) * H
    drive = system.drive
    series["motor_torque"][0], series["supply"][0] = drive.motor_torque(system.start_speed, 0.0), drive.supply(0.0)
    start = _start(system)           # the observer's first sample is after the first step: the start, solved
    series["spin_acceleration"][0], series["unbalance_torque"][0] = start
    nodes = np.array(system.observed, dtype=int)
    z = np.stack([series[f"x_{n}"] + 1j * series[f"y_{n}"] for n in nodes], axis=1)
    model = system.model
    result = RunupResult(model.rotor.name, model.scheme, t, series["speed"], series["angle"], nodes,
                         model.node_positions[nodes], z, np.zeros(0), np.zeros((0, model.rotor.n_nodes)),
                         system.internal_step)
    return DrivenResult.without_balance(result, series["motor_torque"], series["supply"], series["spin_acceleration"],
                                        series["unbalance_torque"], system.inertia, None)


def _start(system: DrivenSystem) -> tuple[float, float]:
    """The spin acceleration and the unbalance's reaction torque at rest of the lateral motion at the start speed
    (the equations at h = 0, as both FMU and numpy engine solve them: rotorsim.drive.stepper)."""
    from ..drive.stepper import DrivenStepper, Unbalances

    model, u = system.model, system.unbalance
    dof = model.z_dof(model.rotor.node_at(u.at))
    stepper = DrivenStepper(model, system.drive, system.inertia, Unbalances.of([dof], [u.me], [u.phase]),
                            np.zeros(model.n_dof, dtype=complex), 0.0, system.internal_step)
    zero = np.zeros(model.n_dof, dtype=complex)
    state = stepper.start(zero, zero.copy(), system.start_speed, 0.0, 0.0)
    return state.accel, stepper.unbalance_torque(state)


def coupling_error(drive: Drive, inertia: float, communication_step: float, t: np.ndarray,
                   speed: np.ndarray) -> np.ndarray:
    """The co-simulated speed's first-order error dW(t) along a run sampled at ``t`` with ``speed`` (module
    docstring): the loop's delay of 1.5 H in speed and 0.5 H in time, integrated."""
    H = communication_step
    net = np.array([drive.net_torque(float(w), float(s))[0] for w, s in zip(speed, t, strict=True)])
    dt = 1e-7 * max(drive.ramp, 1.0)
    by_time = np.array([(drive.net_torque(float(w), float(s) + dt)[0] - now) / dt
                        for w, s, now in zip(speed, t, net, strict=True)])
    ramp = np.concatenate([[0.0], np.cumsum(0.5 * (by_time[1:] + by_time[:-1]) * np.diff(t))])
    return -(H / inertia) * (SPEED_DELAY * (net - net[0]) - (SPEED_DELAY - TIME_DELAY) * ramp)
