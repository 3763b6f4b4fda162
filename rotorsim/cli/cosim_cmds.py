"""``rotorsim amb-fmu``, ``rotorsim system`` and ``rotorsim cosim``: co-simulation of a rotor with
its magnetic-bearing controllers."""
from __future__ import annotations

import argparse
import warnings

from ..amb_sampled import digital_ambs
from ..cosim.amb_fmu import build_amb_fmu
from ..cosim.engine import step_nanoseconds
from ..cosim.ports import amb_supports
from ..cosim.system import build_system, read_system
from ..errors import RotorWarning
from .common import UsageError, add_rotor_args, finite_float, load_model, print_json, writable_target
from .diagnostics_args import add_diagnostics_args
from .excitation_args import add_excitation_args, excitation_from_args, parse_excitation
from .fmu_cmds import internal_step
from .runlogs import add_log_args
from .units_args import add_units_arg


def register(sub) -> None:
    p = sub.add_parser("amb-fmu", help="export a magnetic-bearing PD controller as an FMI 2.0 co-simulation FMU")
    p.add_argument("--kp", type=finite_float, required=True, help="proportional gain (N/m)")
    p.add_argument("--kd", type=finite_float, required=True, help="derivative gain (N s/m)")
    p.add_argument("--ks", type=finite_float, default=0.0, help="the actuator's negative stiffness (N/m, default 0)")
    p.add_argument("--sample-period", type=finite_float, default=0.0, metavar="T",
                   help="a digital controller: sample, filter and hold its command every T s (default 0: continuous)")
    p.add_argument("--lowpass", type=finite_float, default=0.0, metavar="HZ",
                   help="the digital controller's first-order low-pass cutoff (Hz, below 1/(2T); default 0: none)")
    p.add_argument("-o", "--out", required=True, metavar="FILE.fmu", help="the FMU to write")
    p.add_argument("--json", action="store_true", help="machine-readable output on stdout")
    p.set_defaults(run=run_amb_fmu)

    p = sub.add_parser("system", help="write the rotor file's system as SSP 1.0: the rotor FMU with a port "
                       "at each amb support, one controller FMU per AMB")
    add_rotor_args(p, modes=False)
    p.add_argument("-o", "--out", required=True, metavar="FILE.ssp", help="the SSP package to write")
    add_excitation_args(p)
    p.add_argument("--internal-step", type=finite_float, metavar="H",
                   help="the rotor FMU's internal step (s; default: omega h = 0.03 for the two lowest modes)")
    p.add_argument("--drive", metavar="DRIVE.toml",
                   help="a torque-driven system instead: the torque-driven rotor FMU and the drive's FMU "
                        "(docs/torque-drive.md, section 8)")
    p.add_argument("--from", dest="start", type=finite_float, metavar="W0",
                   help="--drive: the spin speed at the start (in --units; default 0)")
    add_units_arg(p, "start")
    p.set_defaults(run=run_system_cmd)

    p = sub.add_parser("cosim", help="run an SSP system of `rotorsim system` in libcosim over a speed ramp")
    p.add_argument("ssp", metavar="SYSTEM.ssp", help="the package written by `rotorsim system`")
    p.add_argument("--from", dest="start", type=finite_float, metavar="W0",
                   help="spin speed at the start (in --units; a torque-driven system starts at its own)")
    p.add_argument("--to", dest="stop", type=finite_float, metavar="W1",
                   help="spin speed at the end (in --units; not for a torque-driven system)")
    how = p.add_mutually_exclusive_group()
    how.add_argument("--rate", type=finite_float, metavar="A", help="sweep rate (--units per second, > 0)")
    how.add_argument("--duration", type=finite_float, metavar="T", help="duration (s)")
    p.add_argument("--communication-step", type=finite_float, metavar="H",
                   help="libcosim's step (s, whole nanoseconds; default: the largest step at which the loop "
                        "analysis finds every mode stable and the run's modes accurate)")
    p.add_argument("--allow-unstable", action="store_true",
                   help="run a communication step the loop analysis finds unstable (with a warning)")
    p.add_argument("--no-compensation", action="store_true",
                   help="controllers without the delay compensation (by default each extrapolates the motion it "
                        "receives over the master's 1.5-step delay: numerics, not a real controller's behaviour)")
    p.add_argument("--out", metavar="FILE", help="write the response (.csv or .npz)")
    p.add_argument("--json", action="store_true", help="machine-readable output on stdout")
    add_diagnostics_args(p)
    add_log_args(p)
    add_units_arg(p, "start", "stop", "operating_range", rates=("rate",))
    p.set_defaults(run=run_cosim, table=None)


def run_amb_fmu(args) -> int:
    out = writable_target("--out", args.out, (".fmu",))
    build_amb_fmu(out, kp=args.kp, kd=args.kd, ks=args.ks, sample_period=args.sample_period, lowpass=args.lowpass)
    doc = {"fmu": str(out), "kp": args.kp, "kd": args.kd, "ks": args.ks, "stiffness": args.kp - args.ks,
           "sample_period": args.sample_period, "lowpass": args.lowpass}
    if args.json:
        print_json(doc)
    else:
        print(f"AMB controller FMU written to {out} (kp = {args.kp:g} N/m, kd = {args.kd:g} N s/m, "
              f"ks = {args.ks:g} N/m: stiffness {args.kp - args.ks:g} N/m)")
    return 0


def run_system_cmd(args) -> int:
    if args.drive is None and args.start is not None:
        raise UsageError("--from belongs to --drive (a speed-ramp system gets its speeds from `rotorsim cosim`)")
    model = load_model(args)
    out = writable_target("--out", args.out, (".ssp",))
    excitation, node = excitation_from_args(args, model)
    step = internal_step(args, model)
    if args.drive is not None:
        return _driven_system(args, model, excitation, node, step, out)
    at = float(model.node_positions[node])
    build_system(model, out, [excitation], internal_step=step,
                 notes={"excitation": args.excitation, "amplitude": args.amplitude, "at": at})
    ambs = [float(model.node_positions[n]) for n, _ in amb_supports(model)]
    digital = bool(digital_ambs(model))
    loop = _loop_at_rest(model, step) if ambs and not digital else None
    if digital:
        from ..amb_sampled import sampled_modes
        loop = {**sampled_modes(model, 0.0, 4).as_dict(), "sampled": True}
    doc = {"rotor": model.rotor.name, "ssp": str(out), "ambs_at": ambs, "excitation": args.excitation,
           "node_at": at, "internal_step": step, "loop": loop}
    if args.json:
        print_json(doc)
        return 0
    print(f"{model.rotor.name}: system written to {out} (rotor FMU with {len(ambs)} ports, "
          f"{len(ambs)} AMB controller FMUs; internal step {step:.3g} s)")
    if loop is not None:
        verdict = "stable" if loop["stable"] else (f"UNSTABLE: a mode at {loop['growth_frequency']:.6g} rad/s grows "
                                                   f"at {loop['growth_rate']:.4g} 1/s")
        if digital:
            print(f"  digital controllers: the co-simulation is the sampled system, at rest {verdict} (spectral "
                  f"radius {loop['spectral_radius']:.6f}; `rotorsim modal` gives its modes); `rotorsim cosim` steps "
                  "it at a divisor of their sample period")
        else:
            print(f"  co-simulated loop at rest, communication step {step:.3g} s, controllers as written "
                  f"(uncompensated): {verdict} (spectral radius {loop['spectral_radius']:.6f}); the largest stable "
                  f"step is {loop['largest_stable_step']:.3g} s (`rotorsim cosim` compensates and analyses its "
                  "run's speeds)")
    return 0


def _driven_system(args, model, excitation, node: int, step: float, out) -> int:
    """``system --drive``: the torque-driven rotor FMU and the drive's FMU (rotorsim.cosim.driven_system)."""
    from ..cosim.driven_system import build_driven_system
    from ..drive.curves import DriveError
    from ..drive.files import load_drive

    if args.excitation != "unbalance":
        raise UsageError(f"--excitation {args.excitation}: a torque-driven system takes an unbalance")
    from .drive_cmds import check_drive_range
    from .units_args import unit_of

    drive = load_drive(args.drive)
    start = args.start or 0.0
    check_drive_range(model, drive, start, unit_of(args), args.drive)
    try:
        build_driven_system(model, out, [excitation], drive, start, internal_step=step)
    except DriveError as err:
        raise UsageError(f"{args.drive}: drive: {err}") from None
    at = float(model.node_positions[node])
    ambs = [float(model.node_positions[n]) for n, _ in amb_supports(model)]
    doc = {"rotor": model.rotor.name, "ssp": str(out), "drive": drive.name, "drive_type": drive.kind,
           "start_speed": start, "node_at": at, "internal_step": step, "ambs_at": ambs}
    if args.json:
        print_json(doc)
        return 0
    controllers = f", and {len(ambs)} AMB controller FMUs at its ports" if ambs else ""
    print(f"{model.rotor.name}: torque-driven system written to {out} (the rotor FMU, its speed an output and its "
          f"torque an input, and the {drive.kind} drive's FMU{controllers}; internal step {step:.3g} s); run it "
          f"with `rotorsim cosim {out} --duration T`")
    return 0


def _loop_at_rest(model, step: float) -> dict:
    """The co-simulated loop at rest at the package's internal step, its controllers as the package holds them
    (uncompensated: `rotorsim cosim` sets their lead for its run), and its largest stable step."""
    from ..cosim.loop import LoopSearch

    search = LoopSearch(model, step, [0.0])
    return {**search.at(step).as_dict(), "communication_step": step, "largest_stable_step": search.largest().step}


def run_cosim(args) -> int:
    from ..cosim.engine import PackageEngine
    from ..profiles import ProfileError, SpeedProfile
    from .time_cmds import ramp_error, run_and_report

    info = read_system(args.ssp)
    if "drive" in info.notes:
        return _run_driven_package(args, info)
    if args.start is None or args.stop is None:
        raise UsageError("give --from W0 and --to W1 (the speed ramp of the run)")
    if args.rate is None and args.duration is None:
        raise UsageError("give --rate A or --duration T")
    try:
        profile = SpeedProfile.ramp(args.start, args.stop, rate=args.rate, duration=args.duration)
    except ProfileError as err:
        raise UsageError(ramp_error(args, err)) from None
    out = writable_target("--out", args.out, (".csv", ".npz")) if args.out else None
    model = info.model
    choice, lines, loop = communication_step(args, model, info.internal_step, profile)
    H = choice.step
    notes = info.notes
    kind = notes.get("excitation", "unbalance")
    excitation = parse_excitation(kind, notes.get("at", 0.0), notes.get("amplitude"))
    run_args = argparse.Namespace(**vars(args), rotor=args.ssp, scheme=model.scheme, engine="cosim", excitation=kind)
    return run_and_report(run_args, "cosim", model, profile, excitation, model.rotor.node_at(excitation.at), H, out,
                          lambda: PackageEngine(args.ssp, H, lead=choice.lead),
                          extra={"communication_step": H, "compensation": choice.lead > 0, "loop": loop},
                          lines=lines)


def _run_driven_package(args, info) -> int:
    """``cosim`` of a torque-driven package: its drive from its own start speed for --duration, reported as
    ``runup --drive`` reports (rotorsim.cli.drive_cmds)."""
    from ..cosim.driven_system import read_driven_system
    from .drive_cmds import run_driven

    for flag, given in (("--from", args.start), ("--to", args.stop), ("--rate", args.rate)):
        if given is not None:
            raise UsageError(f"{flag}: {args.ssp} is torque-driven: its speed comes from the torque balance, from its "
                             "own start speed; give --duration T")
    if args.duration is None or args.duration <= 0:
        raise UsageError(f"{args.ssp} is torque-driven: give --duration T (s, > 0)")
    system = read_driven_system(args.ssp, info)
    model = system.model
    excitation = system.unbalance
    node = model.rotor.node_at(excitation.at)
    if args.communication_step is not None and not 0 < args.communication_step <= args.duration:
        raise UsageError(f"--communication-step must be > 0 and at most --duration ({args.duration:g} s), got "
                         f"{args.communication_step!r}")
    if args.no_compensation:
        raise UsageError("--no-compensation: the controllers of a torque-driven package are always compensated")
    H = None if args.communication_step is None else step_nanoseconds(args.communication_step) * 1e-9
    run_args = argparse.Namespace(**{**vars(args), "start": system.start_speed}, rotor=args.ssp, scheme=model.scheme,
                                  engine="cosim", excitation="unbalance", amplitude=excitation.me, drive=args.ssp,
                                  dt=system.internal_step, allow_coarse_step=True, capture_band=None,
                                  capture_time=None, gravity=0.0)
    return run_driven(run_args, model, excitation, node, system.drive, package=args.ssp, communication_step=H)


def communication_step(args, model, internal_step: float, profile):
    """The step of a cosim run, the lines that say why, and the JSON of the loop analysed at it
    (rotorsim.cosim.loop), at the profile's speeds (rotorsim.cosim.loop.run_speeds), the controllers compensating
    the delay unless --no-compensation: by default the largest step both stable and accurate for the modes up
    to the run's top speed; a given one refused when unstable (unless --allow-unstable), warned of when
    inaccurate.  Digital controllers: :func:`_digital_step`."""
    if digital_ambs(model):
        return _digital_step(args, model, internal_step, profile)
    choice, lines = _continuous_step(args, model, internal_step, profile)
    return choice, lines, choice.as_dict() if choice.analyses else None


def _continuous_step(args, model, internal_step: float, profile):
    from ..cosim import loop as lp

    if not amb_supports(model):          # no controllers: no loop, the package's own step
        step = step_nanoseconds(internal_step if args.communication_step is None else args.communication_step) * 1e-9
        return lp.StepChoice(step, ()), ("no controllers in the package: no co-simulated loop to analyse",)
    speeds, top = lp.run_speeds(profile.omega)
    search = lp.LoopSearch(model, internal_step, speeds, lead_steps=0.0 if args.no_compensation else lp.COMPENSATION)
    if args.communication_step is None:
        choice = search.at(step_nanoseconds(search.largest(top).step) * 1e-9)    # libcosim's whole nanoseconds
        return choice, (f"communication step {choice.step:.3g} s, chosen by the loop analysis: stable (spectral "
                        f"radius {choice.worst.spectral_radius:.6f}), every mode up to {top:.4g} rad/s within "
                        f"{lp.FREQUENCY_TOLERANCE:.0e} in frequency and {lp.DAMPING_TOLERANCE:.0%} in damping ratio "
                        f"({_worst_error(choice, top)}); {_compensation(choice)}",)
    choice = search.at(step_nanoseconds(args.communication_step) * 1e-9)
    if not choice.stable:
        worst = choice.worst
        largest = search.largest(start=args.communication_step)
        _unstable(args, lp.unstable_text(f"--communication-step {args.communication_step:.3g} s: the co-simulated "
                                         "loop", worst) + f"; the largest stable step is {largest.step:.3g} s")
    elif not choice.accurate(top):
        warnings.warn(RotorWarning(f"--communication-step {args.communication_step:.3g} s is stable but not "
                                   f"accurate: {_worst_error(choice, top)}", "inaccurate step"), stacklevel=2)
    return choice, (f"communication step {choice.step:.3g} s: loop {'stable' if choice.stable else 'UNSTABLE'} "
                    f"(spectral radius {choice.worst.spectral_radius:.6f}); {_worst_error(choice, top)}; "
                    f"{_compensation(choice)}",)


#: What the co-simulation of digital controllers is compared with.
SAMPLED = "the sampled system's"


def _digital_step(args, model, internal_step: float, profile):
    """The communication step of a package with digital controllers, the lines that say why, and the loop's JSON.

    The sampled system (rotorsim.amb_sampled: the machine, with its physical delay) is analysed at the run's
    speeds and refused when unstable (unless --allow-unstable).  The step is rotorsim.cosim.digital's: by default
    the largest T / N at which the co-simulation keeps the sampled system's modes; a given one refused when it makes
    the co-simulation unstable, warned of when inaccurate, and, when it does not divide T, run unanalysed (its
    samples fall inside steps).  The controllers compensate the master's delay on the actuator's ks z only."""
    from ..amb_sampled import period_of
    from ..cosim import loop as lp
    from ..cosim.digital import digital_choice, divides_period, sampled_machine

    T = period_of(model)
    speeds, top = lp.run_speeds(profile.omega)
    sampled, machine = sampled_machine(model, speeds)
    if not machine.stable:
        _unstable(args, lp.unstable_text(f"the sampled system (digital AMBs every {T:.4g} s)", machine)
                  + "; a shorter sample_period or a higher lowpass stabilises it")
    lead_steps = 0.0 if args.no_compensation else lp.COMPENSATION
    given = None if args.communication_step is None else step_nanoseconds(args.communication_step) * 1e-9
    sampled_doc = machine.as_dict()
    if given is not None and not divides_period(T, given):
        warnings.warn(RotorWarning(f"--communication-step {given:.4g} s does not divide the controllers' sample "
                                   f"period {T:.4g} s: their samples fall inside steps, on held inputs (not "
                                   "analysed)", "digital step"), stacklevel=2)
        choice = lp.StepChoice(given, (), lead_steps * given)
        return choice, (f"digital controllers sampling every {T:.4g} s: communication step {given:.3g} s, not a "
                        "divisor of T: the co-simulation is not analysed",), \
            {"stable": None, "reference": "sampled system", "sampled": sampled_doc, "lead": choice.lead}
    choice = digital_choice(model, internal_step, profile.omega, lead_steps, step=given, sampled=sampled)
    if given is not None and not choice.stable:
        worst = choice.worst
        default = digital_choice(model, internal_step, profile.omega, lead_steps, sampled=sampled).step
        _unstable(args, lp.unstable_text(f"--communication-step {given:.3g} s: the co-simulation of the digital "
                                         "controllers", worst) + f" where the sampled system is stable; the default "
                  f"step is {default:.3g} s")
    error = _worst_error(choice, top, SAMPLED)
    if given is not None and choice.stable and not choice.accurate(top):
        warnings.warn(RotorWarning(f"--communication-step {given:.3g} s is stable but not accurate: {error}",
                                   "inaccurate step"), stacklevel=2)
    how = "given" if given is not None else "chosen by the analysis"
    loop = {**choice.as_dict(), "reference": "sampled system", "sampled": sampled_doc}
    return choice, (f"digital controllers sampling every {T:.4g} s: the machine is the sampled system, "
                    f"{'stable' if machine.stable else 'UNSTABLE'} (spectral radius {machine.spectral_radius:.6f}); "
                    f"communication step {choice.step:.3g} s = T/{round(T / choice.step)} ({how}): the co-simulation "
                    f"{'stable' if choice.stable else 'UNSTABLE'}, {error}; "
                    f"{_compensation(choice)} on the actuators' ks z",), loop


def _unstable(args, text: str) -> None:
    """Refuse an unstable run (one line) unless --allow-unstable, then warn."""
    if not args.allow_unstable:
        raise UsageError(text + " (--allow-unstable runs it anyway)")
    warnings.warn(RotorWarning(text + "; run anyway (--allow-unstable)", "unstable step"), stacklevel=3)


def _compensation(choice) -> str:
    if not choice.lead:
        return "controllers uncompensated"
    return f"controllers compensating the delay (lead {choice.lead:.3g} s)"


def _worst_error(choice, top: float, reference: str = "the continuous model's") -> str:
    """The largest co-simulated damping ratio error of the modes up to ``top`` rad/s (the first always), against
    ``reference``."""
    modes = [(m, a.speed) for a in choice.analyses for i, m in enumerate(a.modes) if i == 0 or m.frequency <= top]
    m, speed = max(modes, key=lambda pair: abs(pair[0].damping_error))
    return (f"mode at {m.frequency:.4g} rad/s (spin {speed:.4g} rad/s): damping ratio {m.cosim_damping_ratio:.4g} "
            f"co-simulated against {reference} {m.damping_ratio:.4g} ({m.damping_error:+.1%}), frequency "
            f"{m.frequency_error:+.1e}")
