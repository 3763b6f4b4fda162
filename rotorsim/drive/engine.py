"""Torque-driven runs in numpy: the spin speed a state, the drive's torque the input (docs/torque-drive.md).

A :class:`DrivenRequest` is a :class:`rotorsim.simulation.RunRequest` (its time grid, observed nodes,
excitations, gravity; its profile only gives the duration and the start speed W0) and a
:class:`~rotorsim.drive.curves.Drive`.  :class:`DrivenEngine` integrates it with
:class:`rotorsim.drive.stepper.DrivenStepper` on the same internal steps as the prescribed-speed
engines, and returns a :class:`DrivenResult`: the usual :class:`~rotorsim.simulation.RunupResult`
(with the simulated speed and angle) and the drive's samples and energy balance.

Examples
--------
>>> from rotorsim.model import Disc, Material, Rotor, Section, Support
>>> from rotorsim.assembly import assemble
>>> from rotorsim.excitation import Unbalance
>>> from rotorsim.drive.curves import DCMotor, Drive
>>> rotor = Rotor("shaft", (Section(0.6, 4, Material(2e11, 7810.0), diameter=0.015),),
...               supports=(Support(0.0), Support(0.6)), discs=(Disc(0.3, 1.0, 0.005, 0.01),))
>>> req = DrivenRequest.of(assemble(rotor), Drive(DCMotor(0.5, 400.0)), [Unbalance(0.3, 1e-5)],
...                        duration=0.2, dt=1e-3)
>>> run = DrivenEngine().run(req)
>>> bool(run.run.speed[-1] > 0), bool(run.energy_balance_error < 1e-3)
(True, True)
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..assembly import Model
from ..errors import SimulationError
from ..excitation import Unbalance
from ..profiles import SpeedProfile
from ..simulation import Progress, RunInterrupted, RunRequest, RunRequestError, RunupResult, progress_stride
from ..transient import Recorder, internal_steps, weight_force
from .bearing_stepper import DrivenBearingStepper
from .curves import Drive, DriveError
from .stepper import DrivenStepper, SpinState, Unbalances


@dataclass(frozen=True, eq=False)
class DrivenRequest:
    """A torque-driven run: ``request`` (time grid, excitations, observed nodes, gravity; start speed W0 =
    its profile's), ``drive``, and ``inertia`` J = the rotor's J_p + the drive's own (kg m^2)."""

    request: RunRequest
    drive: Drive
    inertia: float

    @classmethod
    def of(cls, model: Model, drive: Drive, excitations, duration: float, dt: float, start: float = 0.0,
           observe=None, snapshots: int = 0, sample_every: int = 1, gravity: float = 0.0) -> DrivenRequest:
        """Check a torque-driven run: only unbalances drive it (their reaction torque is what the spin feels),
        and the drive must start at ``start``.  A rotor on bearings steps in real interleaved coordinates
        (:mod:`rotorsim.drive.bearing_stepper`)."""
        excitations = list(excitations)
        other = [type(e).__name__ for e in excitations if not isinstance(e, Unbalance)]
        if other:
            raise RunRequestError(f"a torque-driven run takes unbalances only (their reaction torque is the spin's "
                                  f"load), got {other[0]}", "excitation")
        if not (np.isfinite(start) and start >= 0):
            raise RunRequestError(f"the start speed must be >= 0, got {start!r} rad/s", "drive")
        profile = SpeedProfile.constant(float(start), float(duration))
        request = RunRequest.of(model, profile, excitations, dt, observe, snapshots, sample_every, gravity=gravity)
        inertia = drive.total_inertia(model.rotor)
        if not inertia > 0:
            raise DriveError(f"the polar inertia must be > 0, got {inertia!r} kg m^2 (rotor and motor)")
        drive.check_start(float(start))
        return cls(request, drive, inertia)


@dataclass(frozen=True, eq=False)
class DrivenResult:
    """A torque-driven run.  ``run``: the samples (speed and angle simulated); at the same samples the
    motor torque, the supply fraction, the spin acceleration (rad/s^2) and the unbalances' reaction torque
    (N m).  At the energy checkpoints ``balance_t`` (about 200 over the run, and its end): ``drive_work``, the
    motor's work (J) until then, ``losses``, the work of load, drag and stationary damping, and ``energy``,
    the energy of docs/torque-drive.md.  ``beyond_table``:
    the highest speed reached beyond a table drive's last speed (its torque held there), or None."""

    run: RunupResult
    motor_torque: np.ndarray
    supply: np.ndarray
    accel: np.ndarray
    unbalance_torque: np.ndarray
    balance_t: np.ndarray
    drive_work: np.ndarray
    losses: np.ndarray
    energy: np.ndarray
    inertia: float
    beyond_table: float | None = None

    @classmethod
    def without_balance(cls, run: RunupResult, motor_torque, supply, accel, unbalance_torque, inertia: float,
                        beyond_table: float | None) -> DrivenResult:
        """The result of an engine that does not integrate the energy (the FMU's, libcosim's): no checkpoints."""
        empty = np.zeros(0)
        return cls(run, motor_torque, supply, accel, unbalance_torque, empty, empty.copy(), empty.copy(),
                   empty.copy(), inertia, beyond_table)

    @property
    def energy_balance_error(self) -> float:
        """max over the checkpoints of |W_drive - W_losses - (E - E_0)|, relative to the largest of W_drive and
        the energies involved: the integrator's energy error (second order in the step)."""
        gap = self.drive_work - self.losses - (self.energy - self.energy[0])
        scale = max(float(np.abs(self.drive_work).max()), float(np.abs(self.energy - self.energy[0]).max()), 1e-300)
        return float(np.abs(gap).max() / scale)


class DrivenEngine:
    """The numpy engine of torque-driven runs; it holds nothing between runs."""

    def run(self, driven: DrivenRequest, progress: Progress | None = None) -> DrivenResult:
        request, drive = driven.request, driven.drive
        model = request.model
        points, samples = request.communication_points(), request.sample_times()
        t, h, _ = internal_steps(points, request.dt)
        t = np.concatenate([[0.0], t])
        unbalances = [e for e in request.excitations if isinstance(e, Unbalance)]    # all of them (DrivenRequest.of)
        unb = Unbalances.of([model.z_dof(n) for n in request.force_nodes], [e.me for e in unbalances],
                            [e.phase for e in unbalances])
        kind = DrivenBearingStepper if model.bearings else DrivenStepper
        stepper = kind(model, drive, driven.inertia, unb, weight_force(request), request.gravity, request.dt)
        z = np.zeros(model.n_dof, dtype=complex)
        state = stepper.start(z, z.copy(), float(request.profile.omega[0]), 0.0, 0.0)
        rec = _Recorder(request, len(samples), stepper)
        sample_at = {int(k): n for n, k in enumerate(np.searchsorted(t, samples))}
        total = len(t) - 1
        every = progress_stride(total)
        work = spin = damp = 0.0                  # the integrals up to t_k (damp: up to t_{k-1}, see below)
        power, resisting = _powers(drive, state, 0.0)
        d_prev = stepper.dissipation(state)
        rec.record(0, state, 0.0)
        rec.balance(0.0, state, 0.0, 0.0)
        top = state.speed
        try:
            for k in range(1, total + 1):
                hk = float(h[k - 1])
                state, d = stepper.step(state, float(t[k]), hk)    # d: the damping's power at t_{k-1}
                if k >= 2:
                    damp += 0.5 * float(h[k - 2]) * (d_prev + d)
                    d_prev = d
                new, res = _powers(drive, state, float(t[k]))
                work += 0.5 * hk * (power + new)
                spin += 0.5 * hk * (resisting + res)
                power, resisting = new, res
                top = max(top, state.speed)
                if k in sample_at:
                    rec.record(sample_at[k], state, float(t[k]))
                if k % every == 0 or k == total:
                    if not np.isfinite(state.speed):
                        raise _diverged(float(t[k]))
                    lost = spin + damp + 0.5 * hk * (d_prev + stepper.dissipation(state))
                    rec.balance(float(t[k]), state, work, lost)
                    if progress is not None:
                        progress(k, total)
        except KeyboardInterrupt as stop:    # keep the samples computed so far
            raise RunInterrupted(rec.result(samples, top).run.truncated(rec.count)) from stop
        return rec.result(samples, top)


def _diverged(t: float) -> SimulationError:
    return SimulationError(f"the torque-driven run is no longer finite at t = {t:.6g} s")


def _powers(drive: Drive, s: SpinState, t: float) -> tuple[float, float]:
    """The motor's power, and the power the load torque and the drag take, at a state (W)."""
    w = s.speed
    return drive.motor_torque(w, t) * w, (drive.load_torque + drive.drag * w) * w


class _Recorder:
    """The samples of a torque-driven run: the lateral ones (:class:`rotorsim.transient.Recorder`) and the spin's."""

    def __init__(self, request: RunRequest, n: int, stepper: DrivenStepper):
        self.lateral = Recorder(request, n)
        self.stepper = stepper
        self.cols_of = {name: np.zeros(n) for name in ("speed", "angle", "torque", "supply", "accel", "unbalance")}
        self.checks: list[tuple[float, float, float, float]] = []     # (t, drive work, losses, energy)

    @property
    def count(self) -> int:
        return self.lateral.count

    def balance(self, t: float, s: SpinState, work: float, lost: float) -> None:
        """An energy checkpoint: the work and losses up to t, and the energy at t."""
        self.checks.append((t, work, lost, self.stepper.energy(s)))

    def record(self, n: int, s: SpinState, t: float) -> None:
        drive, c = self.stepper.drive, self.cols_of
        c["speed"][n], c["angle"][n], c["accel"][n] = s.speed, s.angle, s.accel
        c["torque"][n], c["supply"][n] = drive.motor_torque(s.speed, t), drive.supply(t)
        c["unbalance"][n] = self.stepper.unbalance_torque(s)
        self.lateral.record(n, s.z)          # last: it counts the sample

    def result(self, samples: np.ndarray, top: float) -> DrivenResult:
        c, m = self.cols_of, self.count
        beyond = self.stepper.drive.beyond_table(top)
        run = self.lateral.result(samples, c["speed"], c["angle"])
        if m < len(samples):
            run = run.truncated(m)
        checks = np.array(self.checks, dtype=float).reshape(-1, 4)
        return DrivenResult(run, c["torque"][:m], c["supply"][:m], c["accel"][:m], c["unbalance"][:m],
                            checks[:, 0], checks[:, 1], checks[:, 2], checks[:, 3], self.stepper.inertia, beyond)
