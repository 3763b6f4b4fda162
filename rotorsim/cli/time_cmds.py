"""``rotorsim runup`` and ``rotorsim verify``."""
from __future__ import annotations

import sys
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from ..assembly import Model, assemble
from ..campbell import CriticalSpeeds, campbell, critical_speeds
from ..eigen import RatioSolver
from ..errors import InputError
from ..profiles import ProfileError, SpeedProfile
from ..response import steady_curve
from ..responsefile import write_response
from ..simulation import SPARSE_SAMPLES, RunInterrupted, RunRequest
from ..synchronous import SynchronousCriticalSpeeds, all_critical_speeds
from ..timestep import StepError, check_step, default_dt, speed_limit
from ..units import to_si
from .common import (
    UsageError,
    add_gravity_arg,
    add_rotor_args,
    beam_doc,
    default_modes,
    finite_float,
    load_model,
    load_rotor_args,
    model_doc,
    positive_float,
    print_json,
    writable_target,
)
from .diagnostics_args import (
    add_diagnostics_args,
    growth,
    growth_lines,
    operating_range,
    order_tracking,
    print_order_tracking,
    stability,
)
from .engines import ENGINE_LABELS, ENGINES, open_engine
from .excitation_args import add_excitation_args, excitation_from_args
from .progress import ProgressBar
from .response_cmds import excitations_from_args
from .runlogs import Session, add_log_args
from .units_args import add_units_arg, rate_text, speed_range_text, speed_text, unit_of, with_units

#: Speed fields of the runup and verify JSON (converted with --units; a check's sweep "rate", rad/s^2, by
#: the same factor per second: "rate_rpm" is in rpm/s; a co-simulated check's "whirl" speed; the growth that
#: is not 1X: its speeds and whirl "frequency", the modal "onset" and the speed "range" it was sought in).
SPEED_KEYS = ("peak_speed", "predicted", "expected_peak", "damped_critical",
              "observed_up", "observed_down", "observed", "window",
              "half_power", "operating_range", "rate", "whirl", "from_speed", "end_speed", "frequency", "onset",
              "range")

#: Speed fields of the ``verify --damping`` JSON: the spin speed and the damped whirl frequencies.
DAMPING_SPEED_KEYS = ("speed", "predicted_frequency", "observed_frequency")

#: Speed fields of the ``verify --response`` JSON: the spin speeds and the least damped mode's frequency.
RESPONSE_SPEED_KEYS = ("speed", "frequency")

#: Modes shown in a run-up's Campbell diagram and critical speeds.
MODES = 4

def register(sub) -> None:
    p = sub.add_parser("runup", help="simulate a run-up (or run-down, or constant speed) in time")
    add_rotor_args(p, modes=False)
    p.add_argument("--from", dest="start", type=finite_float, metavar="W0",
                   help="spin speed at the start (in --units)")
    p.add_argument("--to", dest="stop", type=finite_float, metavar="W1",
                   help="spin speed at the end (in --units)")
    how = p.add_mutually_exclusive_group()
    how.add_argument("--rate", type=finite_float, metavar="A", help="sweep rate (--units per second, > 0)")
    how.add_argument("--duration", type=finite_float, metavar="T", help="duration (s)")
    how.add_argument("--table", metavar="FILE.csv",
                     help="speed profile as rows 't, speed' (s, speed in --units) instead of --from/--to")
    add_excitation_args(p)
    p.add_argument("--dt", type=positive_float, help="time step (s; default: omega h = 0.03 at the top speed)")
    _add_coarse_arg(p)
    p.add_argument("--engine", choices=ENGINES,
                   help=f"simulator (default: {ENGINES[0]}; with --drive also, except on bearings: python)")
    p.add_argument("--drive", metavar="DRIVE.toml",
                   help="torque-driven: the drive's torque-speed curve drives the spin for --duration T from "
                        "--from W0 (default 0); docs/torque-drive.md")
    p.add_argument("--capture-band", type=finite_float, metavar="PCT",
                   help="--drive: the band around a critical speed, in %% of it (default 5)")
    p.add_argument("--capture-time", type=positive_float, metavar="S",
                   help="--drive: how long a steady speed in the band makes a capture (default: the last quarter "
                        "of the run)")
    p.add_argument("--out", metavar="FILE", help="write the response (.csv or .npz)")
    add_gravity_arg(p, "in the run: the orbit whirls about the static deflection (rotorsim static)")
    add_diagnostics_args(p)
    add_log_args(p)
    add_units_arg(p, "start", "stop", "operating_range", rates=("rate",))
    p.set_defaults(run=run_runup)

    p = sub.add_parser("verify", help="check the predicted critical speeds by run-ups in time")
    add_rotor_args(p, modes=2)
    p.add_argument("--ratios", type=finite_float, nargs="+", default=[1.0, -1.0], metavar="N",
                   help="spin/whirl ratios to check (default: 1 -1)")
    p.add_argument("--reference", choices=("same", "refined"), default="same",
                   help="simulate the same matrices, or a consistent model refined 4x (default: same)")
    p.add_argument("--tolerance", type=finite_float, metavar="PCT",
                   help="allowed |error| in %% (default: 0.5; with --damping 0.2 on the damped frequency; with "
                        "--response 0.1 on the orbit's semi-axes)")
    mode = p.add_mutually_exclusive_group()
    mode.add_argument("--damping", action="store_true",
                      help="check each mode's damped frequency and log decrement at --speed by free runs instead")
    mode.add_argument("--response", action="store_true",
                      help="check the steady response to --unbalance at each --speed by runs at constant speed "
                           "instead: semi-axes within 0.1 %%, phase within 0.1 deg, whirl direction")
    p.add_argument("--speed", type=finite_float, nargs="+", metavar="W",
                   help="constant spin speed of the --damping check, or the speeds of --response (in --units)")
    p.add_argument("--unbalance", nargs="+", action="append", default=[], metavar="AT ME [PHASE_DEG]",
                   help="--response: an unbalance me (kg m) at the node at AT (m), heavy spot at PHASE_DEG "
                        "(default 0); repeat for several")
    p.add_argument("--probe", type=finite_float, nargs="+", metavar="AT",
                   help="--response: positions (m) of the nodes compared (default: every disc and unpinned support)")
    add_gravity_arg(p, "--response: in the runs; each orbit's centre must be the static deflection to 1e-6")
    p.add_argument("--node", type=finite_float, metavar="AT", help="excitation position (m; default: per mode)")
    p.add_argument("--dt", type=positive_float, help="time step of every run (s; default: omega h = 0.03 at the "
                   "top of each run's window)")
    _add_coarse_arg(p)
    p.add_argument("--rate-scale", type=finite_float, default=1.0, metavar="F",
                   help="multiply each planned sweep rate by F (< 1: slower runs whose measured AF comes "
                   "closer to 1/(2 zeta); default 1)")
    p.add_argument("--engine", choices=ENGINES, help=f"simulator (default: {ENGINES[0]}; with --damping python, "
                   "the only engine that starts from a modal state)")
    add_log_args(p)
    add_units_arg(p, "speed")
    p.set_defaults(run=run_verify)


def _add_coarse_arg(parser) -> None:
    parser.add_argument("--allow-coarse-step", action="store_true",
                        help="run a --dt with omega h > 0.3 anyway (its expected period error is shown)")


def _coarse_step(err: StepError) -> UsageError:
    return UsageError(f"--dt: {err.detail}; --allow-coarse-step runs it anyway")


def _read_table(path: str, unit: str) -> SpeedProfile:
    """The speed profile of a CSV of rows 't, speed' (s, ``unit``); '#' comments and one header row of names
    (as spreadsheets write them: ``t,speed``) are allowed."""
    try:
        lines = [line for line in Path(path).read_text().splitlines()
                 if line.strip() and not line.lstrip().startswith("#")]
    except OSError as err:
        raise UsageError(f"--table {path}: cannot read: {err.strerror or err}") from None
    except UnicodeDecodeError:
        raise UsageError(f"--table {path}: not a text file") from None
    if lines and not any(ch.isdigit() for ch in lines[0]):
        lines = lines[1:]          # a header row: names, no numbers
    if not lines:
        raise UsageError(f"--table {path}: no rows 't, speed' in it")
    try:
        rows = np.loadtxt(lines, delimiter=",", ndmin=2)
    except ValueError as err:
        raise UsageError(f"--table {path}: expected rows 't, speed' of numbers: {err}") from None
    if rows.shape[1] != 2:
        raise UsageError(f"--table {path}: expected 2 columns (t, speed), got {rows.shape[1]}")
    try:
        return SpeedProfile(rows[:, 0], to_si(rows[:, 1], unit))
    except ProfileError as err:
        raise UsageError(f"--table {path}: {err}") from None


def _profile(args) -> SpeedProfile:
    if args.table:
        if args.start is not None or args.stop is not None:
            raise UsageError("--table gives the whole speed profile: drop --from/--to")
        return _read_table(args.table, unit_of(args))
    if args.start is None or args.stop is None:
        raise UsageError("give --from W0 and --to W1 (or --table FILE)")
    if args.start < 0 or args.stop < 0:
        lowest = speed_text(min(args.start, args.stop), unit_of(args))
        raise UsageError(f"--from/--to: spin speeds must be >= 0, got {lowest}")
    if args.rate is None and args.duration is None:
        raise UsageError("give --rate A or --duration T (or --table FILE)")
    try:
        return SpeedProfile.ramp(args.start, args.stop, rate=args.rate, duration=args.duration)
    except ProfileError as err:
        raise UsageError(ramp_error(args, err)) from None


def ramp_error(args, err: ProfileError) -> str:
    """The one line for a ramp ``SpeedProfile.ramp`` refused: the flag, and a refused rate in --units per second."""
    if args.rate is None:
        return f"--duration: {err}"
    if args.rate <= 0:
        return f"--rate must be > 0, got {rate_text(args.rate, unit_of(args))}"
    return f"--rate: {err}"


def continuous_model(model: Model, engine: str) -> Model:
    """``model``, or, with digital AMBs and an engine that runs them continuous (not cosim; warned of), the
    continuous machine that engine simulates, so that what is predicted beside the run is of it too."""
    from ..amb_sampled import rotor_as_run

    rotor = model.rotor if engine == "cosim" else rotor_as_run(model.rotor, None)
    return model if rotor is model.rotor else assemble(rotor, model.scheme)


def run_runup(args) -> int:
    if args.drive is not None:
        from ..drive.files import load_drive
        from .drive_cmds import check_driven_args, run_driven
        check_driven_args(args)
        drive = load_drive(args.drive)
        args.drive_top = drive.curve.top_speed()      # journal supports are tabulated up to it (command_range)
        model = continuous_model(load_model(args), args.engine or "fmu")
        excitation, node = excitation_from_args(args, model)
        return run_driven(args, model, excitation, node, drive)
    if args.capture_band is not None or args.capture_time is not None:
        raise UsageError("--capture-band and --capture-time belong to --drive")
    args.engine = args.engine or ENGINES[0]
    model = continuous_model(load_model(args), args.engine)
    profile = _profile(args)
    top = float(profile.omega.max())
    limit = speed_limit(model)
    if top > limit:
        unit = unit_of(args)
        raise UsageError(f"spin speed {speed_text(top, unit)} is beyond the model's valid range (up to "
                         f"{speed_text(limit, unit)}, a third of its highest natural frequency); refine the mesh")
    excitation, node = excitation_from_args(args, model)
    dt = args.dt if args.dt is not None else default_dt(model, top, excitation.ratio)
    if args.dt is not None:
        try:
            check_step(model, dt, top, excitation.ratio, args.allow_coarse_step)
        except StepError as err:
            raise _coarse_step(err) from None
    out = writable_target("--out", args.out, (".csv", ".npz")) if args.out else None
    return run_and_report(args, "runup", model, profile, excitation, node, dt, out, lambda: open_engine(args.engine))


def run_and_report(args, command: str, model: Model, profile, excitation, node: int, dt: float, out,
                   engine_factory, extra: dict | None = None, lines: tuple[str, ...] = ()) -> int:
    """Run one request through ``engine_factory()`` (a context manager yielding an Engine), log it,
    write the response (if asked) and print the summary (``--json``: peak amplitude and speed overall
    and per observed node); shared by ``runup`` and ``cosim``.  ``extra``: keys the JSON adds (cosim's
    loop analysis), ``lines``: what the text summary adds after its first line."""
    rotor, unit = model.rotor, unit_of(args)
    ranges = operating_range(args)
    start = time.perf_counter()
    with Session(args, command, rotor, {"engine": args.engine, "excitation": args.excitation}) as logs:
        every = 1 if logs.records or out is not None else SPARSE_SAMPLES   # only the peak is needed
        request = RunRequest.of(model, profile, [excitation], dt, snapshots=logs.snapshots, sample_every=every,
                                gravity=getattr(args, "gravity", 0.0))
        logs.open()
        label = speed_range_text(profile.omega[0], profile.omega[-1], unit)
        try:
            with engine_factory() as engine, ProgressBar("run-up") as bar:
                result = engine.run(request, bar.update)
        except RunInterrupted as stop:    # Ctrl-C: what was computed goes to --out and the log, marked partial
            kept = _save(logs, out, label, stop.result, excitation.ratio)
            if kept:
                print(f"rotorsim: interrupted at t = {stop.result.t[-1]:.6g} s of {profile.duration:.6g} s: "
                      f"{len(stop.result.t)} samples kept in {kept}, marked partial", file=sys.stderr)
            raise
        _save(logs, out, label, result, excitation.ratio)   # first: a Ctrl-C in the predictions loses neither
        if logs.records:
            _record_predictions(logs, model, result, excitation, node)
        found = stability(model, profile.omega)
        grows = {int(n): growth(result, n, excitation.ratio) for n in result.nodes}
        seen = [{"at": float(p), "non_synchronous": grows[int(n)]}
                for n, p in zip(result.nodes, result.positions, strict=True)]
        logs.record_growth(result, found, seen, growth_lines(seen, found, "rad/s"))
    wall = time.perf_counter() - start
    peaks = {int(n): result.peak(n, refine=every > 1) for n in result.nodes}
    t_pk, w_pk, a_pk = peaks[node]
    summary = {**model_doc(model), "engine": args.engine,
               "excitation": args.excitation, "node_at": float(model.node_positions[node]),
               "duration": profile.duration, "dt": dt, "steps": int(round(result.t[-1] / dt)),
               "sample_every": every, "peak_amplitude": a_pk, "peak_speed": w_pk, "peak_time": t_pk,
               "wall_time": wall, "out": str(out) if out else None, "log": logs.written,
               "figures": [str(f) for f in logs.figures], "operating_range": list(ranges) if ranges else None,
               "nodes": [{"at": float(p), "peak_amplitude": peaks[int(n)][2], "peak_speed": peaks[int(n)][1],
                          "order_tracking": order_tracking(result, n, ranges),
                          "non_synchronous": grows[int(n)]}
                         for n, p in zip(result.nodes, result.positions, strict=True)],
               "stability": found.to_dict() if found is not None else None, **(extra or {})}
    if args.json:
        print_json(with_units(summary, unit, SPEED_KEYS))
        return 0
    print(f"{rotor.name} ({model.scheme}, {args.engine}): {args.excitation} at {summary['node_at']:g} m, "
          f"{summary['steps']} steps of {dt:.3g} s in {wall:.2f} s")
    for line in lines:
        print(f"  {line}")
    print(f"  peak |z| = {a_pk:.4g} m at spin speed {speed_text(w_pk, unit, 2)} (t = {t_pk:.3f} s)")
    print_order_tracking(summary["nodes"], unit)
    for line in growth_lines(summary["nodes"], found, unit):
        print(f"  {line}")
    if out is not None:
        print(f"  response written to {out}")
    _print_outputs(logs)
    return 0


def _save(logs: Session, out, label: str, result, ratio: float) -> str:
    """Write ``result`` to --out (if asked), then log it as a run; the files it is in, joined by "and"."""
    if out is not None:
        write_response(result, out)
    logs.record_run(label, result, ratio)
    return " and ".join(str(f) for f in (out, logs.written) if f is not None)


def _record_predictions(logs: Session, model: Model, result, excitation, node: int) -> None:
    """Hand the session the run-up's critical speeds, Campbell diagram, the speeds it drives and the steady
    response to its excitation at the node (drawn over its 1X tracks: the run-up's lag shows against it).

    A rotor on bearings has the synchronous critical speeds of the doubled problem (none where a bearing's
    cross-coupling makes them undefined) and no fixed-ratio Campbell diagram; its diagnostics (Bode, polar,
    cascade, |z| against speed) are recorded all the same."""
    modes = min(MODES, max(1, model.n_dof - 2))
    crit: CriticalSpeeds | SynchronousCriticalSpeeds
    if model.bearings:
        try:
            crit = all_critical_speeds(model, modes)
        except InputError:    # cross-coupled: no undamped synchronous critical speeds (rotorsim modal has the modes)
            crit = CriticalSpeeds(np.zeros(0), np.zeros(0))
        diagram = None
    else:
        crit = critical_speeds(model, modes)
        diagram = campbell(model, modes, 1.25 * float(max(result.speed.max(), 0.0)) or None)
    ratio = excitation.ratio
    steady = steady_curve(model, excitation, float(model.node_positions[node]), float(result.speed.min()),
                          float(result.speed.max()))
    logs.record_runup(result, node, crit, diagram, _marks(model, ratio, crit, modes, unit_of(logs.args)), steady)


def _marks(model: Model, ratio: float, crit, modes: int, unit: str) -> list[tuple[float, str]]:
    """The predicted critical spin speeds the excitation of ``ratio`` drives, as (speed in rad/s, label
    with the speed in ``unit``)."""
    if ratio == 1:
        return [(w, f"F{k} {speed_text(w, unit)}") for k, w in enumerate(crit.forward, 1)]
    if ratio == -1:
        return [(w, f"B{k} {speed_text(w, unit)}") for k, w in enumerate(crit.backward, 1)]
    if model.bearings:        # the fixed-ratio problem needs isotropic supports
        return []
    speeds = abs(ratio) * RatioSolver(model).solve(float(ratio), modes).speeds
    return [(w, f"n={ratio:+g} {k}: {speed_text(w, unit)}") for k, w in enumerate(speeds, 1)]


def _print_outputs(logs) -> None:
    if logs.written:
        print(f"  log written to {logs.written}")
    for figure in logs.figures:
        print(f"  figure written to {figure}")


def run_verify(args) -> int:
    # Only the command line imports verification (it imports rotorsim, never the reverse).
    from verification import VerificationError, format_report, verify

    rotor = load_rotor_args(args)
    if args.response:
        return run_verify_response(args, rotor)
    if args.unbalance or args.probe is not None or args.gravity:
        which = "--unbalance" if args.unbalance else "--probe" if args.probe is not None else "--gravity"
        raise UsageError(f"{which} belongs to --response (the critical-speed checks read |z| peaks, which the "
                         "static sag would bias)" if which == "--gravity" else f"{which} belongs to --response")
    if args.damping:
        return run_verify_damping(args, rotor)
    if args.speed is not None:
        raise UsageError("--speed is the spin speed of --damping or --response; the critical-speed check sweeps "
                         "its own")
    args.tolerance = 0.5 if args.tolerance is None else args.tolerance
    args.engine = args.engine or ENGINES[0]
    if args.tolerance <= 0:
        raise UsageError(f"--tolerance must be > 0, got {args.tolerance}")
    if any(n == 0 for n in args.ratios):
        raise UsageError("--ratios: 0 has no critical speed (it is the non-rotating case)")
    with Session(args, "verify", rotor, {"engine": args.engine, "reference": args.reference}) as logs:
        try:
            with open_engine(args.engine) as engine, ProgressBar("verify") as bar:
                report = verify(rotor, args.scheme, default_modes(args), args.ratios, args.reference,
                                args.tolerance, engine=engine, engine_name=ENGINE_LABELS.get(args.engine, args.engine),
                                node=args.node,
                                progress=lambda label, done, total: bar.update(done, total, label),
                                on_run=logs.on_run, snapshots=logs.snapshots,
                                sample_every=1 if logs.records else SPARSE_SAMPLES,
                                dt=args.dt, allow_coarse_step=args.allow_coarse_step, rate_scale=args.rate_scale)
        except VerificationError as err:
            raise UsageError(f"{args.rotor}: {err}") from None
        except StepError as err:
            raise _coarse_step(err) from None
        except KeyboardInterrupt:     # the runs done so far, and the one stopped, are in the log
            if logs.kept():
                print(f"rotorsim: interrupted before the verdict: {logs.kept()}", file=sys.stderr)
            raise
        logs.record_verification(report, format_report(report))
    delays = cosim_delays(rotor, report) if args.engine == "cosim" else None
    if args.json:
        extra = {"cosim_delay": delays} if delays is not None else {}
        print_json(with_units({**report.to_dict(), "beam": beam_doc(rotor), **extra, "log": logs.written,
                               "figures": [str(f) for f in logs.figures]}, unit_of(args), SPEED_KEYS))
    else:
        print(format_report(report, unit_of(args)))
        for d in delays or ():
            if "sample_period" in d:       # digital controllers
                parts = round(d["sample_period"] / d["communication_step"])
                print(f"  {d['check']}: H = {d['communication_step']:.4g} s = T/{parts} of the controllers' sample "
                      f"period T = {d['sample_period']:.4g} s; the master's delay on their commands (phase lag "
                      f"{d['phase_lag']:.3g} rad at {speed_text(d['whirl'], unit_of(args))}) leaves the sampled "
                      f"mode's damping ratio {d['damping_error']:+.2%}, frequency {d['frequency_error']:+.1e}")
                continue
            print(f"  {d['check']}: H = {d['communication_step']:.4g} s (the loop analysis' step), controllers "
                  f"compensating the 2H delay (lead {d['lead']:.3g} s, phase lag {d['phase_lag']:.3g} rad "
                  f"uncompensated at {speed_text(d['whirl'], unit_of(args))}); the co-simulated mode's damping "
                  f"ratio {d['damping_error']:+.2%}, frequency {d['frequency_error']:+.1e} of the continuous one")
        _print_outputs(logs)
    sys.stdout.flush()
    return 0 if report.passed else 1


def run_verify_damping(args, rotor) -> int:
    """``verify --damping``: the damped modes at --speed against free runs (verification.damping)."""
    from verification import VerificationError
    from verification.damping import DEFAULT_FREQUENCY_TOLERANCE_PCT, format_damping_report, verify_damping

    if args.speed is None or len(args.speed) != 1:
        raise UsageError("--damping needs one --speed W (the constant spin speed of the free runs)")
    if args.engine not in (None, "python"):
        raise UsageError(f"--damping runs from a modal initial state, which only the python engine takes; "
                         f"got --engine {args.engine}")
    tolerance = DEFAULT_FREQUENCY_TOLERANCE_PCT if args.tolerance is None else args.tolerance
    with Session(args, "verify", rotor, {"engine": "python", "check": "damping"}) as logs:
        try:
            report = verify_damping(rotor, args.speed[0], default_modes(args), args.scheme, tolerance)
        except VerificationError as err:
            raise UsageError(f"{args.rotor}: {err}") from None
        text = format_damping_report(report, unit_of(args))
        logs.record_damping(report, text)
    if args.json:
        print_json(with_units({**report.to_dict(), "beam": beam_doc(rotor), "log": logs.written,
                               "figures": [str(f) for f in logs.figures]}, unit_of(args), DAMPING_SPEED_KEYS))
    else:
        print(text)
        _print_outputs(logs)
    sys.stdout.flush()
    return 0 if report.passed else 1


def run_verify_response(args, rotor) -> int:
    """``verify --response``: the steady response at each --speed against runs at constant speed
    (verification.steady).  Bad input is found before any run (and nothing is written)."""
    from verification import VerificationError
    from verification.steady import DECAY_MODES, DEFAULT_TOLERANCE_PCT, format_steady_report, plan_response, run_plan

    unit = unit_of(args)
    if args.speed is None:
        raise UsageError("--response needs --speed W [W ...] (the constant spin speeds of the runs)")
    if not args.unbalance:
        raise UsageError("--response needs at least one --unbalance AT ME [PHASE_DEG]")
    if args.node is not None:
        raise UsageError("--node places the critical-speed check's excitation; --response takes --unbalance "
                         "and --probe")
    engine = args.engine or ENGINES[0]
    if engine not in ("fmu", "python"):
        raise UsageError(f"--response runs the fmu or the python engine (the model itself), got --engine {engine}")
    for w in args.speed:
        if w <= 0:
            raise UsageError(f"--speed: spin speeds must be > 0 (an unbalance drives nothing at rest), got "
                             f"{speed_text(w, unit)}")
    tolerance = DEFAULT_TOLERANCE_PCT if args.tolerance is None else args.tolerance
    if tolerance <= 0:
        raise UsageError(f"--tolerance must be > 0, got {tolerance}")
    excitations, _, _ = excitations_from_args(SimpleNamespace(unbalance=args.unbalance, force=[], backward_force=[]))
    try:
        plan = plan_response(rotor, args.speed, excitations, args.probe, args.scheme,
                             args.modes if args.modes is not None else DECAY_MODES, tolerance, dt=args.dt,
                             allow_coarse_step=args.allow_coarse_step, gravity=args.gravity)
    except VerificationError as err:
        raise UsageError(f"{args.rotor}: {err}") from None
    except StepError as err:
        raise _coarse_step(err) from None
    with Session(args, "verify", rotor, {"engine": engine, "check": "response"}) as logs:
        with open_engine(engine) as simulator, ProgressBar("verify") as bar:
            report = run_plan(plan, simulator, engine, lambda label, done, total: bar.update(done, total, label))
        text = format_steady_report(report, unit)
        logs.record_steady(report, text)
    if args.json:
        print_json(with_units({**report.to_dict(), "beam": beam_doc(rotor), "log": logs.written,
                               "figures": [str(f) for f in logs.figures]}, unit, RESPONSE_SPEED_KEYS))
    else:
        print(text)
        _print_outputs(logs)
    sys.stdout.flush()
    return 0 if report.passed else 1


def cosim_delays(rotor, report) -> list[dict]:
    """Per check of a co-simulated verification: the communication step the loop analysis chose for its runs
    (rotorsim.cosim.engine.CosimEngine: stable and accurate up to the window's top speed, the controllers
    compensating the delay), the lead, the uncompensated phase lag 2 W H, and the co-simulated damping ratio
    and frequency of the check's mode against the continuous model's (docs/cosim.md, section 6).  With digital
    controllers: the step dividing their sample period (rotorsim.cosim.digital), the sample period, the master's
    phase lag W H on their commands, and the errors against the sampled system's mode (section 7)."""
    from ..amb_sampled import digital_ambs, period_of
    from ..cosim.digital import digital_choice
    from ..cosim.engine import NANOSECONDS, step_nanoseconds
    from ..cosim.loop import COMPENSATION, run_choice

    model = assemble(rotor, report.scheme)
    digital = bool(digital_ambs(model))
    out = []
    for c in report.checks:
        whirl = c.predicted / abs(c.ratio)
        speeds = [c.plan.low, c.plan.high]
        choice = (digital_choice(model, c.plan.dt, speeds) if digital
                  else run_choice(model, c.plan.dt, speeds, start=c.plan.dt))
        step = step_nanoseconds(choice.step) / NANOSECONDS
        modes = [m for a in choice.analyses for m in a.modes]
        nearest = min(modes, key=lambda m: abs(m.frequency - whirl))
        doc = {"check": f"mode {c.mode}, n = {c.ratio:+g}", "whirl": whirl, "communication_step": step,
               "lead": COMPENSATION * step, "phase_lag": (1 if digital else 2) * whirl * step,
               "damping_error": nearest.damping_error, "frequency_error": nearest.frequency_error}
        if digital:
            doc["sample_period"] = period_of(model)
        out.append(doc)
    return out
