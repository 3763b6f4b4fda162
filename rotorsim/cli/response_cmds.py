"""``rotorsim response``: the steady forced response to unbalances and synchronous forces (docs/forced-response.md).

JSON (SI, speeds in rad/s; with ``--units`` each speed field gets a converted sibling)::

    {"rotor", "scheme", "beam", "units", "speeds": [...],
     "unbalances": [{"at", "me", "phase_deg"}], "forces": [{"at", "amplitude", "phase_deg", "direction"}],
     "probes": [{"at", "x": {"amplitude": [...], "phase_deg": [...]}, "y": {...}, "major": [...],
                 "minor": [...], "tilt_deg": [...], "forward": [...], "backward": [...], "direction": [...]}],
     "peaks": [{"at", "speed", "amplitude", "half_power", "amplification_factor", "direction",
                "separation_margin"?}], "operating_range", "figures"}

with x(t) = amplitude cos(Omega t + phase) and the unbalances' phases measured from the same spin angle
(an unbalance at phase phi pulls along +x when Omega t + phi = 0).
"""
from __future__ import annotations

import argparse
import math

import numpy as np

from ..errors import InputError
from ..excitation import BackwardForce, RatioForce, Unbalance
from ..modal import DENSE_LIMIT
from ..response import SteadyResponse, SteadySolver
from ..response_peaks import ResponsePeak, peaks
from .common import (
    DEFAULT_MODES,
    UsageError,
    add_rotor_args,
    finite_float,
    load_model,
    model_doc,
    print_json,
    sampled_text,
    speeds_from_args,
    writable_target,
)
from .diagnostics_args import add_diagnostics_args, half_power_text, operating_range
from .messages import note
from .units_args import add_units_arg, speed_text, unit_of, with_units

#: Speed fields of the JSON (converted with --units).
SPEED_KEYS = ("speeds", "speed", "half_power", "operating_range", "critical")
FIGURE_SUFFIXES = (".png", ".pdf", ".svg")
#: Up to this many speeds the text output lists every speed; above it, the peaks and the largest amplitude.
TABLE_SPEEDS = 12


def register(sub) -> None:
    p = sub.add_parser("response", help="steady forced response to unbalances: Bode, polar, peaks, AF, "
                                        "separation margins")
    add_rotor_args(p, modes=False)
    p.add_argument("--unbalance", nargs="+", action="append", default=[], metavar="AT ME [PHASE_DEG]",
                   help="an unbalance me (kg m) at the node at AT (m), heavy spot at PHASE_DEG (default 0); "
                        "repeat for several")
    p.add_argument("--force", nargs="+", action="append", default=[], metavar="AT F [PHASE_DEG]",
                   help="a force F (N) rotating forward at spin speed at the node at AT; repeatable")
    p.add_argument("--backward-force", nargs="+", action="append", default=[], metavar="AT F [PHASE_DEG]",
                   help="a force F (N) rotating backward at spin speed (it drives backward whirl); repeatable")
    speeds = p.add_mutually_exclusive_group(required=True)
    speeds.add_argument("--sweep", type=finite_float, nargs=3, metavar=("FROM", "TO", "POINTS"),
                        help="POINTS equally spaced spin speeds from FROM to TO (in --units)")
    speeds.add_argument("--speed", type=finite_float, nargs="+", metavar="W", help="spin speeds (in --units)")
    p.add_argument("--probe", type=finite_float, nargs="+", metavar="AT",
                   help="axial positions (m) of the nodes to report (default: every disc and unpinned support)")
    add_diagnostics_args(p)
    p.add_argument("--out", action="append", default=[], metavar="FILE",
                   help="write the Bode figure (.png, .pdf, .svg) or the table (.csv); repeatable")
    p.add_argument("--polar", metavar="FILE.png", help="also draw the polar plot (.png, .pdf, .svg)")
    p.add_argument("--log", metavar="FILE.rrd", help="write a Rerun recording: Bode and polar charts of each probe, "
                                                     "the peaks (docs/forced-response.md)")
    p.add_argument("--api617", type=finite_float, metavar="MCS_RPM",
                   help="an API 617 (8th ed.) unbalance response analysis for this maximum continuous speed (rpm, "
                        "whatever --units): the standard's unbalance at each forward mode in the sweep, the amplitude "
                        "limit and separation margins; needs --operating-range; exit 1 when it fails")
    add_units_arg(p, "speed", "operating_range", leading={"sweep": 2})
    p.set_defaults(run=run_response)


def _number(flag: str, text: str, what: str) -> float:
    """:func:`finite_float`, its refusal naming the flag and the value's part."""
    try:
        return finite_float(text)
    except argparse.ArgumentTypeError:
        raise UsageError(f"{flag}: {what} must be a finite number, got {text!r}") from None


def _excitation(flag: str, values: list[str]) -> tuple[object, dict]:
    """One --unbalance / --force / --backward-force (AT AMOUNT [PHASE_DEG]) and its JSON record (the phase
    as given, in degrees)."""
    amount_name = "ME" if flag == "--unbalance" else "F"
    if len(values) not in (2, 3):
        raise UsageError(f"{flag} {' '.join(values)}: expected AT {amount_name} [PHASE_DEG]")
    at = _number(flag, values[0], "AT")
    amount = _number(flag, values[1], amount_name)
    if amount <= 0:
        raise UsageError(f"{flag} {' '.join(values)}: {amount_name} must be > 0, got {values[1]}")
    degrees = _number(flag, values[2], "PHASE_DEG") if len(values) == 3 else 0.0
    phase = math.radians(degrees)
    if flag == "--unbalance":
        return Unbalance(at, amount, phase), {"at": at, "me": amount, "phase_deg": degrees}
    doc = {"at": at, "amplitude": amount, "phase_deg": degrees}
    if flag == "--force":
        return RatioForce(at, amount, 1.0, phase), {**doc, "direction": "forward"}
    return BackwardForce(at, amount, phase), {**doc, "direction": "backward"}


def excitations_from_args(args) -> tuple[list, list[dict], list[dict]]:
    """The excitations, and the JSON records of the unbalances and of the forces."""
    found = [(flag, *_excitation(flag, values))
             for flag, given in (("--unbalance", args.unbalance), ("--force", args.force),
                                 ("--backward-force", args.backward_force))
             for values in given]
    if not found:
        raise UsageError("give at least one --unbalance AT ME [PHASE_DEG] (or --force, --backward-force)")
    return ([e for _, e, _ in found], [d for f, _, d in found if f == "--unbalance"],
            [d for f, _, d in found if f != "--unbalance"])


def _probe_doc(probe) -> dict:
    return {"at": probe.at,
            "x": {"amplitude": np.abs(probe.x), "phase_deg": np.degrees(np.angle(probe.x))},
            "y": {"amplitude": np.abs(probe.y), "phase_deg": np.degrees(np.angle(probe.y))},
            "major": probe.major, "minor": probe.minor, "tilt_deg": probe.tilt_deg,
            "forward": probe.forward, "backward": probe.backward, "direction": probe.direction}


def _critical(model) -> np.ndarray:
    """The undamped synchronous critical speeds to mark on the Bode figure, where defined."""
    from ..synchronous import all_critical_speeds  # here: only a figure needs them

    try:
        return all_critical_speeds(model, DEFAULT_MODES).speeds
    except InputError:   # cross-coupled bearings: not defined
        return np.zeros(0)


def _peak_line(p: ResponsePeak, unit: str) -> str:
    af = p.amplification_factor
    line = (f"  peak at {p.at:g} m: {p.amplitude:.4g} m at {speed_text(p.speed, unit, 2)} ({p.direction}), "
            f"{half_power_text(p.half_power, unit).replace('in the run', 'before the next peak or the sweep end')}, "
            f"AF {'-' if af is None else format(af, '.3g')}")
    if p.margin is not None:
        m = p.margin
        verdict = {True: "meets", False: "FAILS", None: "cannot judge"}[m.meets]
        required = "-" if m.required_pct is None else f"{m.required_pct:.1f}"
        line += (f"; separation margin {m.margin_pct:.1f} % {m.position} the range "
                 f"(required {required} %: {verdict} API 617/684)")
    return line


def _text(model, response: SteadyResponse, found, unit: str) -> None:
    r = response
    print(f"{model.rotor.name} ({model.scheme}): steady forced response{sampled_text(model)} at {len(r.speeds)} "
          f"spin speed{'s' if len(r.speeds) > 1 else ''}")
    if len(r.speeds) <= TABLE_SPEEDS:
        for probe in r.probes:
            print(f"  at {probe.at:g} m:       speed        major (m)    minor (m)    x amp (m)  x phase   "
                  f"y amp (m)  y phase   whirl")
            for i, w in enumerate(r.speeds):
                x, y = probe.x[i], probe.y[i]
                print(f"    {speed_text(w, unit):>22s}  {probe.major[i]:11.4e}  {probe.minor[i]:11.4e}  "
                      f"{abs(x):11.4e} {np.degrees(np.angle(x)):7.2f}  {abs(y):11.4e} {np.degrees(np.angle(y)):7.2f}"
                      f"   {probe.direction[i]}")
    else:
        for probe in r.probes:
            i = int(np.argmax(probe.major))
            print(f"  at {probe.at:g} m: largest major semi-axis {probe.major[i]:.4g} m at "
                  f"{speed_text(r.speeds[i], unit)}")
    for p in found:
        print(_peak_line(p, unit))
    if not found and len(r.speeds) >= 3:
        print("  no peak inside the sweep")


def _api617_lines(analysis, unit: str) -> list[str]:
    from ..api617 import EDITION

    a = analysis
    lines = [f"  {EDITION}: MCS {a.mcs_rpm:g} rpm, journal load W = {a.journal_kg:.4g} kg, U = 6350 W/N = "
             f"{1e6 * a.modes[0].me:.4g} g mm, amplitude limit A1 = {1e6 * a.limit:.3g} um peak to peak"]
    for m in a.modes:
        worst_at, worst = max(m.peak_to_peak.items(), key=lambda item: item[1])
        lines.append(f"    mode at {speed_text(m.critical.speed, unit, 2)} ({m.critical.direction}): unbalance at "
                     f"{m.at:g} m; largest {1e6 * worst:.4g} um pk-pk at {worst_at:g} m "
                     f"({'within' if m.within_limit else 'ABOVE'} A1); "
                     f"separation margins {'met' if m.margins_met else 'NOT met'}: {'pass' if m.passed else 'FAIL'}")
    lines.append(f"  API 617: {'passes' if a.passed else 'FAILS'}")
    return lines


def _record(args, model, response, found, unit: str, path, critical) -> None:
    """The recording of ``--log``: the rotor, each probe's charts and arrays, the peaks, ``critical`` marked."""
    from .. import rrlog  # rerun loads only when a command logs
    from .runlogs import log_info

    info = log_info(args, model.rotor, {"engine": "frequency domain"})
    with rrlog.RunLog(path, "response", rrlog.slug(model.rotor.name), rrlog.utc_stamp(), info, path.stem) as log:
        rrlog.log_rotor(log, model.rotor)
        rrlog.log_response(log, response, found, unit, critical)


def _warn_unstable(args, model, speeds, unit: str) -> None:
    """A note where the sweep reaches speeds at which a damped mode grows (bearings' cross-coupling): there a
    run does not settle on the steady response."""
    if not model.bearings or len(speeds) < 2 or model.n_dof > DENSE_LIMIT:
        return
    from ..modal import instability_onset

    onset = instability_onset(model, float(speeds.min()), float(speeds.max()))
    if onset is not None:
        note(args, f"a damped mode grows from {speed_text(onset, unit)} (rotorsim modal): above it the rotor is "
                   "unstable, and the steady response is not what a run shows")


def run_response(args) -> int:
    model = load_model(args)
    excitations, unbalances, forces = excitations_from_args(args)
    speeds = speeds_from_args(args)
    ranges = operating_range(args)
    if args.api617 is not None and ranges is None:
        raise UsageError("--api617: needs --operating-range W_MIN W_MAX (the separation margins are from it)")
    if args.api617 is not None and not args.api617 > 0:
        raise UsageError(f"--api617: the maximum continuous speed must be > 0 rpm, got {args.api617:g}")
    from .eigen_cmds import DAMPED_LIMIT
    if args.api617 is not None and model.n_dof > DAMPED_LIMIT:
        raise UsageError(f"--api617: the damped critical speeds it places the unbalances by are computed for models "
                         f"of at most {DAMPED_LIMIT} DOF; {args.rotor} has {model.n_dof}")
    outs = [writable_target("--out", out, (*FIGURE_SUFFIXES, ".csv")) for out in args.out]
    polar = writable_target("--polar", args.polar, FIGURE_SUFFIXES) if args.polar else None
    log_path = writable_target("--log", args.log, (".rrd",)) if args.log else None
    unit = unit_of(args)
    solver = SteadySolver(model, excitations)
    response = solver.response(speeds, args.probe)
    if model.damped:
        found = peaks(response, solver, ranges)
    else:       # an undamped rotor's peaks are its critical speeds, of unbounded height: none to report
        found = ()
        note(args, "the rotor has no damping: its steady response is unbounded at its critical speeds, so no peak, "
                   "AF or separation margin is reported (`rotorsim critical` gives the speeds)")
    _warn_unstable(args, model, speeds, unit)
    analysis = None
    if args.api617 is not None:      # before any file is written: a refusal leaves nothing behind
        from ..api617 import api617_analysis
        analysis = api617_analysis(model, speeds, args.api617, ranges, args.probe)
    charted = log_path is not None or any(out.suffix != ".csv" for out in outs)
    critical = _critical(model) if charted else np.zeros(0)     # once, for the figures and the log alike
    figures = []
    for out in outs:
        if out.suffix == ".csv":
            from ..response_table import write_table
            write_table(response, out, model.rotor.name, unit)
        else:
            from ..plots import save_figure
            from ..response_plots import bode_figure
            save_figure(bode_figure(response, model.rotor.name, unit, found, critical, ranges), out)
        figures.append(str(out))
    if polar is not None:
        from ..plots import save_figure
        from ..response_plots import polar_figure
        save_figure(polar_figure(response, model.rotor.name, unit, found), polar)
        figures.append(str(polar))
    if log_path is not None:
        _record(args, model, response, found, unit, log_path, critical)
        figures.append(str(log_path))
    status = 0 if analysis is None or analysis.passed else 1
    if args.json:
        doc = {**model_doc(model), "speeds": response.speeds, "unbalances": unbalances, "forces": forces,
               "probes": [_probe_doc(p) for p in response.probes], "peaks": [p.to_dict() for p in found],
               "operating_range": list(ranges) if ranges else None, "figures": figures}
        if analysis is not None:
            doc["api617"] = analysis.to_dict()
        print_json(with_units(doc, unit, SPEED_KEYS))
        return status
    _text(model, response, found, unit)
    if analysis is not None:
        print("\n".join(_api617_lines(analysis, unit)))
    for f in figures:
        print(f"  -> {f}")
    return status
