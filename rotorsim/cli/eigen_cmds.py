"""``rotorsim whirl``, ``critical`` and ``campbell``."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..campbell import CriticalSpeeds, campbell
from ..eigen import RatioSolver
from ..errors import InputError
from ..excitation import DEFAULT_FORCE, DEFAULT_ME, BackwardForce, Unbalance
from ..modal import DENSE_LIMIT
from ..quadratic import SpeedSolver
from ..synchronous import CirculatoryError, SynchronousCriticalSpeeds, all_critical_speeds
from .common import (
    UsageError,
    add_rotor_args,
    check_modes,
    finite_float,
    load_model,
    missing_text,
    model_doc,
    print_json,
    sampled_text,
    writable_target,
)
from .messages import note
from .modal_cmds import bearing_campbell
from .units_args import add_units_arg, speed_text, speeds_text, unit_of, with_units

#: The speed fields of these commands' JSON (converted with --units).
SPEED_KEYS = ("whirl_speeds", "speed", "forward", "backward", "spin", "whirl", "max_speed")


def register(sub) -> None:
    p = sub.add_parser("whirl", help="whirl speeds at fixed spin/whirl ratios or fixed spin speeds")
    add_rotor_args(p)
    p.add_argument("--ratio", type=finite_float, nargs="+", metavar="N",
                   help="spin/whirl ratios n = Omega/omega (> 0 forward, < 0 backward; default: 0 1 -1)")
    p.add_argument("--speed", type=finite_float, nargs="+", metavar="W", help="spin speeds Omega (in --units)")
    add_units_arg(p, "speed")
    p.set_defaults(run=run_whirl)

    p = sub.add_parser("critical", help="forward (n = +1) and backward (n = -1) critical speeds")
    add_rotor_args(p)
    add_units_arg(p)
    p.set_defaults(run=run_critical)

    p = sub.add_parser("campbell", help="Campbell diagram by ratio sweep (PNG figure)")
    add_rotor_args(p)
    p.add_argument("--max-speed", type=finite_float, metavar="W",
                   help="highest spin speed shown (in --units; default: 1.25 x the highest critical speed)")
    p.add_argument("--points", type=int, default=50, help="ratios per direction (default: 50)")
    p.add_argument("--out", metavar="FILE.png", help="figure file (default: <rotor>-campbell.png)")
    add_units_arg(p, "max_speed")
    p.set_defaults(run=run_campbell)


def run_whirl(args) -> int:
    model = load_model(args)
    check_modes(args, model)
    if any(s < 0 for s in args.speed or ()):
        raise UsageError(f"--speed: spin speeds must be >= 0, got {speed_text(min(args.speed), unit_of(args))}")
    ratios = args.ratio if args.ratio is not None else ([] if args.speed else [0.0, 1.0, -1.0])
    doc: dict = {**model_doc(model), "units": "rad/s"}
    if ratios:
        # all ratios in one call: the compiled kernel (small models) or the reduced basis (large ones)
        table = RatioSolver(model).speeds(ratios, args.modes)
        found = [row[np.isfinite(row)] for row in table]
        doc["ratios"] = [{"n": n, "whirl_speeds": w, "missing": args.modes - len(w)}
                         for n, w in zip(ratios, found, strict=True)]
    if args.speed:
        by_speed = SpeedSolver(model)
        results = [by_speed.solve(w, args.modes) for w in args.speed]
        doc["speeds"] = [{"speed": r.speed, "forward": r.forward, "backward": r.backward} for r in results]
    unit = unit_of(args)
    if args.json:
        print_json(with_units(doc, unit, SPEED_KEYS))
        return 0
    print(f"{model.rotor.name} ({model.scheme}): whirl speeds in {unit}")
    for row in doc.get("ratios", []):
        print(f"  n = {row['n']:+7.3f}   {speeds_text(row['whirl_speeds'], unit)}  "
              f"{missing_text(len(row['whirl_speeds']), args.modes, row['n'])}".rstrip())
    for row in doc.get("speeds", []):
        print(f"  Omega = {speed_text(row['speed'], unit):>14s}   forward  {speeds_text(row['forward'], unit)}")
        print(f"  {'':22s} backward {speeds_text(row['backward'], unit)}")
    return 0


def _missing(crit: CriticalSpeeds | SynchronousCriticalSpeeds, modes: int) -> dict[str, int]:
    return {"forward": modes - len(crit.forward), "backward": modes - len(crit.backward)}


def _print_critical(crit: CriticalSpeeds | SynchronousCriticalSpeeds, modes: int, unit: str, label: str = "") -> None:
    for direction, speeds, n in (("forward ", crit.forward, 1.0), ("backward", crit.backward, -1.0)):
        print(f"  {direction} {label or f'(n = {n:+g})'}  {speeds_text(speeds, unit)}  "
              f"{missing_text(len(speeds), modes, n)}".rstrip())


#: Models up to this size get their damped critical speeds in `critical` and `response --api617`: those the
#: damped modes solve densely (robust; about 2 s for 8 of them at 96 DOF); larger ones would take many sparse
#: eigen solves.
DAMPED_LIMIT = DENSE_LIMIT


def _damped(model, count: int) -> list[dict]:
    """The damped critical speeds, each with the peak of the steady response to an unbalance (forward) or a
    backward force (backward) at the station of its largest orbit (None where that response has none)."""
    from ..damped_critical import damped_critical_speeds  # here: for damped or cross-coupled rotors only
    from ..response_peaks import peak_near

    found = damped_critical_speeds(model, count)
    docs = []
    for c in found:
        at = c.station(model)
        forward = c.direction != "backward"      # a planar mode: an unbalance drives it
        excitation = Unbalance(at, DEFAULT_ME) if forward else BackwardForce(at, DEFAULT_FORCE)
        try:
            # on an isotropic rotor a force drives one whirl only: the other's critical speeds do not bound the search
            others = [d.speed for d in found if not model.is_isotropic or d.direction == c.direction]
            peak = peak_near(model, excitation, at, c.speed, c.mode.damping_ratio, others)
        except InputError:     # singular: an undamped mode exactly there
            peak = None
        docs.append({**c.to_dict(), "at": at, "excitation": "unbalance" if forward else "backward force",
                     "peak": None if peak is None else {"speed": peak.speed, "amplitude": peak.amplitude,
                                                        "direction": peak.direction,
                                                        "amplification_factor": peak.amplification_factor}})
    return docs


def run_critical(args) -> int:
    model = load_model(args)
    check_modes(args, model)
    try:
        crit, undefined = all_critical_speeds(model, args.modes), None
    except CirculatoryError as err:      # cross-coupled bearings: no undamped critical speeds; the damped ones are
        crit, undefined = None, str(err)
    except InputError as err:            # e.g. a stiffness that is not positive definite: nothing to report
        raise UsageError(f"{args.rotor}: {err}") from None
    damped = None
    if model.damped or crit is None:
        if model.n_dof <= DAMPED_LIMIT:
            damped = _damped(model, 2 * args.modes)
        else:
            note(args, f"damped critical speeds are computed for models of at most {DAMPED_LIMIT} DOF (this one has "
                       f"{model.n_dof}): `rotorsim modal` shows its damped modes")
    unit = unit_of(args)
    if args.json:
        doc = {**model_doc(model), "units": "rad/s"}
        if crit is not None:
            doc.update({"forward": crit.forward, "backward": crit.backward,
                        "critical": [{"speed": c.speed, "direction": c.direction,
                                      "forward_fraction": c.forward_fraction} for c in crit.critical]})
            if not model.bearings:
                doc["missing"] = _missing(crit, args.modes)
        else:
            doc.update({"forward": None, "backward": None, "critical": None, "undamped_undefined": undefined})
        if damped is not None:
            doc["damped"] = damped
        print_json(with_units(doc, unit, SPEED_KEYS))
        return 0
    print(f"{model.rotor.name} ({model.scheme}): critical speeds in {unit}")
    if crit is None:
        print(f"  undamped: not defined: {str(undefined).split(';')[0]}")
    elif not model.bearings:
        _print_critical(crit, args.modes, unit)
    else:
        print("  synchronous (doubled z, conj z problem at n = 1), with whirl direction:")
        for c in crit.critical:
            print(f"  {speed_text(c.speed, unit):>14s}  {c.direction:8s} (forward fraction {c.forward_fraction:.3f})")
    if damped is not None:
        print(f"  damped{sampled_text(model)} (a damped mode whirls at the spin speed), with the steady response's "
              "peak (an unbalance, or a backward force, at the station of largest orbit):")
        for d in damped:
            p = d["peak"]
            af = "-" if p is None or p["amplification_factor"] is None else format(p["amplification_factor"], ".3g")
            peak = "no peak" if p is None else f"peak at {speed_text(p['speed'], unit, 2)} ({p['direction']}, AF {af})"
            print(f"  {speed_text(d['speed'], unit, 2):>14s}  {d['direction']:8s} zeta {d['damping_ratio']:.4f}  "
                  f"log dec {d['log_dec']:.4f}; {d['excitation']} at {d['at']:g} m: {peak}")
    return 0


def _branch_doc(b) -> dict:
    return {"mode": b.mode, "ratios": b.ratios, "spin": b.spin, "whirl": b.whirl}


def run_campbell(args) -> int:
    from ..plots import campbell_figure, save_figure  # matplotlib loads for this command only

    model = load_model(args)
    check_modes(args, model)
    if args.max_speed is not None and args.max_speed <= 0:
        raise UsageError(f"--max-speed must be > 0, got {speed_text(args.max_speed, unit_of(args))}")
    if args.points < 2:
        raise UsageError(f"--points must be >= 2, got {args.points}")
    out = writable_target("--out", args.out or f"{Path(args.rotor).stem}-campbell.png", (".png", ".pdf", ".svg"))
    if model.bearings:
        return bearing_campbell(args, model, out)
    diagram = campbell(model, args.modes, args.max_speed, args.points)
    unit = unit_of(args)
    save_figure(campbell_figure(diagram, unit), out)
    if args.json:
        print_json(with_units({**model_doc(model), "units": "rad/s",
                               "max_speed": diagram.max_speed, "figure": str(out),
                               "critical": {"forward": diagram.critical.forward,
                                            "backward": diagram.critical.backward,
                                            "missing": _missing(diagram.critical, args.modes)},
                               "forward": [_branch_doc(b) for b in diagram.forward],
                               "backward": [_branch_doc(b) for b in diagram.backward]}, unit, SPEED_KEYS))
        return 0
    print(f"{diagram.rotor} ({diagram.scheme}): Campbell diagram up to {speed_text(diagram.max_speed, unit)} "
          f"-> {out}")
    _print_critical(diagram.critical, args.modes, unit, "critical speeds")
    return 0
