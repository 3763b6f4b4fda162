"""``rotorsim modal``: damped modes of a rotor at fixed spin speeds, and their Campbell diagram."""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..modal import ModalResult, modal
from ..synchronous import all_critical_speeds
from .common import (
    add_rotor_args,
    check_modes,
    finite_float,
    load_model,
    model_doc,
    print_json,
    speeds_from_args,
    writable_target,
)
from .units_args import add_units_arg, speed_text, unit_of, with_units

#: Speed fields of the JSON (converted with --units): spin speeds and damped whirl frequencies.
SPEED_KEYS = ("speed", "frequency", "max_speed")


def register(sub) -> None:
    p = sub.add_parser("modal", help="damped modes at fixed spin speeds: frequency, log decrement, stability")
    add_rotor_args(p)
    speeds = p.add_mutually_exclusive_group(required=True)
    speeds.add_argument("--speed", type=finite_float, nargs="+", metavar="W", help="spin speeds Omega (in --units)")
    speeds.add_argument("--sweep", type=finite_float, nargs=3, metavar=("FROM", "TO", "POINTS"),
                        help="POINTS equally spaced spin speeds from FROM to TO (in --units)")
    p.add_argument("--out", metavar="FILE.png", help="also draw the Campbell diagram marked by log decrement")
    p.add_argument("--reduced", action="store_true",
                   help="solve all speeds from one residual-checked reduced basis: 3-4x faster on long sweeps; "
                        "only the modes it checks count for stability (docs/modal-reduced.md)")
    add_units_arg(p, "speed", leading={"sweep": 2})
    p.set_defaults(run=run_modal)


def _mode_doc(m) -> dict:
    return {"frequency": m.frequency, "damping_ratio": m.damping_ratio, "log_dec": m.log_dec,
            "forward_fraction": m.forward_fraction, "direction": m.direction, "stable": m.stable}


def _text(results: tuple[ModalResult, ...], unit: str) -> None:
    for r in results:
        print(f"  Omega = {speed_text(r.speed, unit):>14s}   {'stable' if r.stable else 'UNSTABLE'}")
        for k, m in enumerate(r.modes, 1):
            flag = "" if m.stable else "  unstable"
            print(f"    mode {k}  {speed_text(m.frequency, unit, 2):>16s}  zeta {m.damping_ratio:8.5f}  "
                  f"log dec {m.log_dec:8.4f}"
                  f"  {m.direction:8s} (forward fraction {m.forward_fraction:.3f}){flag}")


def _draw(results: tuple[ModalResult, ...], model, out, unit: str) -> None:
    from ..plots import modal_campbell_figure, save_figure  # matplotlib loads only for a figure

    try:   # the synchronous critical speeds, where defined (not for cross-coupled bearings)
        critical = all_critical_speeds(model, max(1, len(results[0].modes))).speeds
    except InputError:
        critical = np.zeros(0)
    save_figure(modal_campbell_figure(results, f"{model.rotor.name} ({model.scheme})", unit, critical), out)


def _speeds_doc(results: tuple[ModalResult, ...]) -> list[dict]:
    return [{"speed": r.speed, "stable": r.stable, "modes": [_mode_doc(m) for m in r.modes]} for r in results]


def _sampled(model, results):
    """With digital AMBs: the sampled system's modes at each speed (rotorsim.amb_sampled), else None."""
    from ..amb_sampled import digital_ambs, sampled_modes

    if not digital_ambs(model):
        return None
    return [sampled_modes(model, r.speed, len(r.modes), continuous=r.modes) for r in results]


def _sampled_text(model, sampled, unit: str) -> None:
    from ..amb_sampled import digital_ambs

    lowpass = sorted({s.lowpass for _, s in digital_ambs(model)})
    print(f"  with the AMBs' digital controllers (sample period {sampled[0].period:.4g} s, low-pass "
          f"{', '.join(f'{f:g} Hz' if f else 'none' for f in lowpass)}): the sampled system")
    for a in sampled:
        verdict = "stable" if a.stable else (f"UNSTABLE: a root at {speed_text(a.growth_frequency, unit, 1)} (within "
                                             f"the Nyquist frequency, aliased) grows at {a.growth_rate:.4g} 1/s")
        print(f"  Omega = {speed_text(a.speed, unit):>14s}   {verdict} (spectral radius {a.spectral_radius:.6f})")
        for k, m in enumerate(a.modes, 1):
            print(f"    mode {k}  {speed_text(m.cosim_frequency, unit, 2):>16s}  zeta {m.cosim_damping_ratio:8.5f}  "
                  f"(continuous {speed_text(m.frequency, unit, 2)}, zeta {m.damping_ratio:.5f})")


def bearing_campbell(args, model, out) -> int:
    """``rotorsim campbell`` of a rotor on bearings: damped modes at ``--points`` speeds, marked by log decrement.

    The default top speed is 1.25 x the highest damped frequency of the modes at rest.
    """
    top = args.max_speed or 1.25 * max(m.frequency for m in modal(model, [0.0], args.modes)[0].modes)
    results = modal(model, np.linspace(0.0, top, args.points), args.modes)
    unit = unit_of(args)
    _draw(results, model, out, unit)
    if args.json:
        print_json(with_units({**model_doc(model), "max_speed": top,
                               "figure": str(out), "speeds": _speeds_doc(results)}, unit, SPEED_KEYS))
        return 0
    unstable = [r.speed for r in results if not r.stable]
    print(f"{model.rotor.name} ({model.scheme}): damped Campbell diagram up to {speed_text(top, unit)} -> {out}")
    print(f"  unstable from {speed_text(unstable[0], unit)} (of the speeds swept)" if unstable
          else "  stable at every speed swept")
    return 0


def run_modal(args) -> int:
    model = load_model(args)
    check_modes(args, model)
    speeds = speeds_from_args(args)
    out = writable_target("--out", args.out, (".png", ".pdf", ".svg")) if args.out else None
    results = modal(model, speeds, args.modes, reduced=args.reduced)
    sampled = _sampled(model, results)
    unit = unit_of(args)
    if out is not None:
        _draw(results, model, out, unit)
    if args.json:
        doc = {**model_doc(model), "speeds": _speeds_doc(results)}
        if sampled is not None:
            doc["sampled"] = [a.as_dict() for a in sampled]
        if out is not None:
            doc["figure"] = str(out)
        print_json(with_units(doc, unit, SPEED_KEYS))
        return 0
    print(f"{model.rotor.name} ({model.scheme}): damped modes")
    _text(results, unit)
    if sampled is not None:
        _sampled_text(model, sampled, unit)
    if out is not None:
        print(f"  Campbell diagram -> {out}")
    return 0
