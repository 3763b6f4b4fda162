"""``rotorsim runup ROTOR.toml --drive DRIVE.toml --duration T [--from W0]``: a torque-driven run-up.

The drive's torque-speed curve drives the spin (rotorsim.drive); the run's speed comes out of the torque
balance.  The summary says whether the rotor passed its forward critical speeds (and how long each took,
at what power) or was captured at one (the Sommerfeld effect; rotorsim.drive.passage).

Two engines: ``python`` (the default: rotorsim.drive.engine, with the energy balance) and ``fmu``
(rotorsim.fmu.driven: the torque-driven rotor FMU, the same run to roundoff, no energy balance: its
``energy_balance_error`` is null).
"""
from __future__ import annotations

import sys
import time
import warnings

import numpy as np

from ..campbell import critical_speeds
from ..drive.curves import DriveError
from ..drive.engine import DrivenEngine, DrivenRequest, DrivenResult
from ..drive.passage import BAND, passages
from ..drive.stationary import stationary
from ..errors import InputError, RotorWarning
from ..simulation import SPARSE_SAMPLES, RunInterrupted
from ..synchronous import all_critical_speeds
from ..timestep import StepError, check_step, default_dt, speed_limit
from .common import UsageError, model_doc, print_json, writable_target
from .messages import note
from .progress import ProgressBar
from .runlogs import Session
from .units_args import speed_text, unit_of, with_units

#: Speed fields of the torque-driven JSON (converted with --units).
DRIVE_SPEED_KEYS = ("start_speed", "final_speed", "top_speed", "captured_near", "critical", "peak_speed",
                    "predicted_speed_error", "settled_at", "free_speed",
                    "critical_speeds", "beyond_table", "at", "held_at")
#: Forward critical speeds the verdict looks at.
MODES = 4
#: The engines of a torque-driven run; the first is the default (the only one with the energy balance).
DRIVEN_ENGINES = ("fmu", "python", "cosim")   # the first is the default, where it runs the rotor


def driven_engine(args, model) -> str:
    """--engine, or by default the torque-driven FMU (as for prescribed run-ups), except on a rotor with bearings,
    which only the python engine drives (a note says so)."""
    if args.engine is not None:
        return args.engine
    if model.bearings:
        note(args, "a torque-driven rotor on bearings runs on the python engine (the torque-driven FMU takes no "
                   "bearings)")
        return "python"
    return DRIVEN_ENGINES[0]


def check_driven_args(args) -> None:
    """What a torque-driven run-up refuses on its command line (before anything is read or run)."""
    for flag, given in (("--to", args.stop is not None), ("--rate", args.rate is not None),
                        ("--table", args.table is not None)):
        if given:
            raise UsageError(f"{flag}: with --drive the speed comes from the torque balance; give --duration T "
                             "(and --from W0)")
    if args.duration is None:
        raise UsageError("--drive needs --duration T (s): how long the drive runs")
    if args.duration <= 0:
        raise UsageError(f"--duration must be > 0, got {args.duration!r}")
    if args.excitation != "unbalance":
        raise UsageError(f"--excitation {args.excitation}: a torque-driven run takes an unbalance (its reaction "
                         "torque is what the drive works against)")
    if args.engine not in (None, *DRIVEN_ENGINES):
        raise UsageError(f"--engine {args.engine}: torque-driven runs take the {', '.join(DRIVEN_ENGINES)} engines")
    if args.capture_time is not None and args.capture_time >= args.duration:
        raise UsageError(f"--capture-time {args.capture_time:g} s must be shorter than the run (--duration "
                         f"{args.duration:g} s): a capture is a speed held over the run's last part")
    if args.capture_band is not None and not 0 < args.capture_band < 100:
        raise UsageError(f"--capture-band must be between 0 and 100 (%), got {args.capture_band!r}")
    if args.start is not None and args.start < 0:
        raise UsageError(f"--from: the start speed must be >= 0, got {speed_text(args.start, unit_of(args))}")


def run_driven(args, model, excitation, node: int, drive, package=None, communication_step: float | None = None) -> int:
    """Run ``drive`` (the file of --drive) on ``model`` and report it (module docstring).  With ``package`` (a
    system of rotorsim.cosim.driven_system) the run is that package in libcosim at ``communication_step``."""
    unit = unit_of(args)
    start_speed = args.start or 0.0
    try:
        drive.check_start(start_speed)
    except DriveError as err:
        raise UsageError(f"{args.drive}: drive: {err} (from {speed_text(start_speed, unit)})") from None
    top = check_drive_range(model, drive, start_speed, unit, args.drive)
    dt = args.dt if args.dt is not None else default_dt(model, top, 1.0)
    if args.dt is not None:
        try:
            check_step(model, dt, top, 1.0, args.allow_coarse_step)
        except StepError as err:
            raise UsageError(f"--dt: {err.detail}; --allow-coarse-step runs it anyway") from None
    out = writable_target("--out", args.out, (".csv", ".npz")) if args.out else None
    engine = args.engine = driven_engine(args, model)
    if engine in ("fmu", "cosim") and model.bearings:
        raise UsageError(f"--engine {engine}: the torque-driven FMU takes a rotor without bearings; this one has "
                         "bearings: use --engine python")
    H, lead, loop = dt, 0.0, None
    if engine == "cosim":          # with AMBs the loop analysis chooses the step, over the run's speeds
        from ..cosim.driven_system import driven_step
        try:
            H, lead, loop = driven_step(model, dt, [start_speed, top], given=communication_step)
        except InputError as err:
            raise UsageError(f"{args.rotor}: {err}") from None
    criticals = forward_criticals(model)
    predicted = stationary(model, drive, [excitation], criticals, start_speed)
    start = time.perf_counter()
    with Session(args, "runup", model.rotor, {"engine": engine, "excitation": "unbalance",
                                               "drive": str(args.drive)}) as logs:
        every = 1 if logs.records or out is not None else SPARSE_SAMPLES
        driven = DrivenRequest.of(model, drive, [excitation], args.duration, dt, start_speed,
                                  snapshots=logs.snapshots, sample_every=every, gravity=getattr(args, "gravity", 0.0))
        logs.open()
        label = f"{drive.name} ({drive.kind}) from {speed_text(start_speed, unit)}"
        try:
            with ProgressBar("run-up") as bar:
                result = _run(engine, driven, bar.update, package, H, lead)
        except RunInterrupted as stop:
            kept = _save(logs, out, label, stop.result, None)
            if kept:
                print(f"rotorsim: interrupted at t = {stop.result.t[-1]:.6g} s of {args.duration:.6g} s: "
                      f"{len(stop.result.t)} samples kept in {kept}, marked partial", file=sys.stderr)
            raise
        run = result.run
        _save(logs, out, label, run, result)
        verdict = passages(run.t, run.speed, result.motor_torque, result.unbalance_torque, result.supply, criticals,
                           args.capture_band / 100 if args.capture_band is not None else BAND, args.capture_time,
                           drive.free_speed(start_speed))
        if logs.records:
            logs.record_drive(drive, result, verdict, node, drive_doc(drive, result, verdict, start_speed, criticals,
                                                                      predicted))
    wall = time.perf_counter() - start
    if result.beyond_table is not None:
        warnings.warn(RotorWarning(f"{args.drive}: the speed reached {speed_text(result.beyond_table, unit)}, beyond "
                                   "the torque table's last speed: the torque was held at its last value there",
                                   "drive-table"), stacklevel=2)
    t_pk, w_pk, a_pk = run.peak(node, refine=every > 1)
    if engine == "cosim":              # the rotor FMU steps ceil(H / dt) times a communication step
        from ..cosim.loop import internal_steps
        dt = H / internal_steps(H, dt)
    doc = {**model_doc(model), "engine": engine, "excitation": "unbalance", "me": excitation.me,
           "node_at": float(model.node_positions[node]), "duration": args.duration, "dt": dt,
           "steps": int(round(run.t[-1] / dt)), "sample_every": every, "peak_amplitude": a_pk, "peak_speed": w_pk,
           "peak_time": t_pk, "wall_time": wall, "out": str(out) if out else None, "log": logs.written,
           "figures": [str(f) for f in logs.figures],
           "drive": drive_doc(drive, result, verdict, start_speed, criticals, predicted)}
    if engine == "cosim":
        doc["cosim"] = {**cosim_doc(drive, result, H), "lead": lead,
                        "loop": None if loop is None else loop.as_dict()}
    if args.json:
        print_json(with_units(doc, unit, DRIVE_SPEED_KEYS))
        return 0
    print(f"{model.rotor.name} ({model.scheme}, {engine}): {drive.name}, a {drive.kind} drive, J = "
          f"{result.inertia:.4g} kg m^2, unbalance {excitation.me:g} kg m at {doc['node_at']:g} m; "
          f"{doc['steps']} steps of {dt:.3g} s in {wall:.2f} s")
    if engine == "cosim":
        c = doc["cosim"]
        print(f"  co-simulated with the drive's FMU in libcosim, communication step {H:.3g} s: the torque the rotor "
              f"gets is of a speed {c['delay_steps']:g} steps old; predicted coupling error up to "
              f"{speed_text(c['predicted_speed_error'], unit, 4)} in speed")
        if loop is not None:
            worst = loop.worst
            print(f"  with the AMB controllers as FMUs: the loop {'stable' if loop.stable else 'UNSTABLE'} over "
                  f"{speed_text(min(a.speed for a in loop.analyses), unit)} to "
                  f"{speed_text(max(a.speed for a in loop.analyses), unit)} (spectral radius "
                  f"{worst.spectral_radius:.6f}), the controllers' lead {lead:.3g} s")
    for line in verdict_lines(doc["drive"], unit):
        print(f"  {line}")
    print(f"  peak |z| = {a_pk:.4g} m at spin speed {speed_text(w_pk, unit, 2)} (t = {t_pk:.3f} s)")
    if out is not None:
        print(f"  response written to {out}")
    if logs.written:
        print(f"  log written to {logs.written}")
    for figure in logs.figures:
        print(f"  figure written to {figure}")
    return 0


def check_drive_range(model, drive, start: float, unit: str, where) -> float:
    """The drive's top speed (its curve's, or the start), refused (one line naming ``where``) beyond the model's
    valid range."""
    top = max(drive.curve.top_speed(), start)
    limit = speed_limit(model)
    if top > limit:
        raise UsageError(f"{where}: the drive can reach {speed_text(top, unit)}, beyond the model's valid range "
                         f"(up to {speed_text(limit, unit)}, a third of its highest natural frequency); refine the "
                         "mesh")
    return top


def forward_criticals(model) -> np.ndarray:
    """The forward critical speeds the verdict looks at: the fixed-ratio ones, or on bearings the synchronous ones
    whirling forward (none where cross-coupling leaves them undefined)."""
    modes = min(MODES, max(1, model.n_dof - 2))
    if not model.bearings:
        return critical_speeds(model, modes).forward
    try:
        return all_critical_speeds(model, modes).forward
    except InputError:
        return np.zeros(0)


def _run(engine: str, driven: DrivenRequest, progress, package=None, communication_step: float = 0.0,
         lead: float = 0.0) -> DrivenResult:
    """The run on the numpy engine, through the torque-driven FMU, or co-simulated with the drive's FMU (and any AMB
    controllers' FMUs, ``lead`` their compensation) in libcosim (``package``, or one built for the run, at
    ``communication_step``)."""
    if engine == "python":
        return DrivenEngine().run(driven, progress)
    if engine == "cosim":
        return _cosim(driven, progress, package, communication_step, lead)
    from ..fmu.master import FMUEngine
    with FMUEngine() as fmu:
        return fmu.run_driven(driven, progress)


def _cosim(driven: DrivenRequest, progress, package, communication_step: float, lead: float) -> DrivenResult:
    import tempfile
    from pathlib import Path

    from ..cosim.driven_system import build_driven_system, run_driven_system

    request = driven.request
    duration = request.profile.duration
    if package is not None:
        return run_driven_system(package, duration, communication_step, progress, lead)
    with tempfile.TemporaryDirectory(prefix="rotorsim-drive-") as tmp:
        ssp = build_driven_system(request.model, Path(tmp) / "driven.ssp", request.excitations, driven.drive,
                                  float(request.profile.omega[0]), observe=request.nodes.tolist(),
                                  internal_step=request.dt)
        return run_driven_system(ssp, duration, communication_step, progress, lead)


def cosim_doc(drive, result, communication_step: float) -> dict:
    """A co-simulated run's step and its predicted coupling error (rotorsim.cosim.driven_system.coupling_error)."""
    from ..cosim.driven_system import SPEED_DELAY, coupling_error

    error = coupling_error(drive, result.inertia, communication_step, result.run.t, result.run.speed)
    return {"communication_step": communication_step, "delay_steps": SPEED_DELAY,
            "predicted_speed_error": float(np.abs(error).max())}


def energy_balance_error(result: DrivenResult) -> float | None:
    """The run's energy balance error, None from an engine without energy checkpoints (the FMU's)."""
    return result.energy_balance_error if len(result.balance_t) else None


def drive_doc(drive, result, verdict, start_speed: float, criticals, predicted) -> dict:
    """The run's ``"drive"`` JSON block (``predicted``: the quasi-static prediction, rotorsim.drive.stationary)."""
    return {"name": drive.name, "type": drive.kind, "inertia": result.inertia, "load_torque": drive.load_torque,
            "drag": drive.drag, "ramp": drive.ramp, "start_speed": start_speed,
            "captured": verdict.captured, "captured_near": verdict.captured_near,
            "time_to_pass": verdict.time_to_pass, "final_speed": verdict.final_speed,
            "top_speed": float(result.run.speed.max()), "final_torque": float(result.motor_torque[-1]),
            "energy_balance_error": energy_balance_error(result), "band": verdict.band,
            "capture_time": verdict.capture_time, "vibration_share": verdict.held_share,
            "critical_speeds": [float(w) for w in criticals],
            "crossings": [c.to_dict() for c in verdict.crossings], "beyond_table": result.beyond_table,
            "settled_at": verdict.settled_at, "free_speed": verdict.free_speed,
            "quasi_static": [p.to_dict() for p in predicted]}


def verdict_lines(doc: dict, unit: str) -> list[str]:
    """The verdict in words: each crossing, the capture, the final speed and the energy balance."""
    lines = []
    for c in doc["crossings"]:
        at = speed_text(c["critical"], unit)
        if c["left"] is not None:
            lines.append(f"passed the critical speed {at} in {c['time_to_pass']:.3g} s (t = {c['entered']:.3f} .. "
                         f"{c['left']:.3f} s), motor power {c['mean_power']:.4g} W mean, {c['peak_power']:.4g} W peak")
        elif not doc["captured"]:
            lines.append(f"within {doc['band']:.0%} of the critical speed {at} at the end (entered at t = "
                         f"{c['entered']:.3f} s), not passed: run longer")
    if doc["captured"]:
        lines.append(f"CAPTURED at the critical speed {speed_text(doc['captured_near'], unit)}: the speed held "
                     f"steady inside its band at full supply for the last {doc['capture_time']:.3g} s, although the "
                     f"drive alone would run on; the vibration took {doc['vibration_share']:.0%} of the motor's "
                     "torque; a stronger drive is needed to pass it")
    elif doc["settled_at"] is not None:
        lines.append(f"settled at {speed_text(doc['settled_at'], unit, 2)}, the drive's own top speed (its net torque "
                     "at full supply falls to zero there), not held by a critical speed")
    elif not doc["crossings"]:
        lines.append("met no forward critical speed")
    for p in doc["quasi_static"]:
        at, worst = speed_text(p["critical"], unit), speed_text(p["at"], unit, 2)
        free = p["free_speed"]
        if free is not None and free <= p["critical"]:
            lines.append(f"quasi-static prediction at {at}: the drive's own top speed {speed_text(free, unit, 2)} is "
                         "below it: it is never reached")
        elif p["passes"]:
            lines.append(f"quasi-static prediction at {at}: the drive's net torque is at least {p['margin']:.3g}x the "
                         f"vibration's (at {worst}): a slow drive passes")
        else:
            need = f"; it needs {1 / p['margin']:.3g}x the torque to pass" if p["margin"] > 0 else ""
            lines.append(f"quasi-static prediction at {at}: the drive's net torque falls to {p['margin']:.3g}x the "
                         f"vibration's (at {worst}): a slow drive is held at {speed_text(p['held_at'], unit, 2)}{need}")
    error = doc["energy_balance_error"]
    balance = ("no energy balance (only the python engine integrates it)" if error is None
               else f"energy balance {error:.1e} of the drive's work")
    lines.append(f"final speed {speed_text(doc['final_speed'], unit, 2)}, motor torque {doc['final_torque']:.4g} N m; "
                 f"{balance}")
    return lines


def _save(logs: Session, out, label: str, run, result) -> str:
    """Write the run to --out (with the drive's columns when it finished) and log it."""
    if out is not None:
        from ..responsefile import write_response
        extra = None if result is None else {"motor_torque": result.motor_torque, "supply": result.supply,
                                             "accel": result.accel, "unbalance_torque": result.unbalance_torque}
        write_response(run, out, extra)
    logs.record_run(label, run, 1.0)
    return " and ".join(str(f) for f in (out, logs.written) if f is not None)
