"""Pieces shared by the commands: argument types, rotor loading, JSON and table output."""
from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
from pathlib import Path

import numpy as np

from ..assembly import Model, assemble
from ..beam import THEORIES
from ..elements import SCHEMES
from ..errors import InputError
from ..io import load_rotor
from ..model import Rotor
from .messages import note
from .units_args import speed_text, speeds_text, unit_of  # noqa: F401  (speeds_text: one row format for every command)

#: --modes when not given, for the commands that take it.
DEFAULT_MODES = 4


class UsageError(InputError):
    """A command-line argument that cannot be used."""


# Argument types raise argparse.ArgumentTypeError: argparse then prints their own message after the
# flag ("argument --dt: expected a number > 0, got '0'") instead of "invalid finite_float value".

def positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected an integer >= 1, got {text!r}")
    return value


def finite_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return value


def positive_float(text: str) -> float:
    """A finite number > 0 (a time step, an excitation's amplitude)."""
    value = finite_float(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"expected a number > 0, got {text!r}")
    return value


def add_gravity_arg(parser, what: str) -> None:
    """``--gravity [G]``: gravity along -y (m/s^2); the flag alone is standard gravity, absent none."""
    from ..static import STANDARD_GRAVITY  # here: only the commands that take it

    parser.add_argument("--gravity", type=finite_float, nargs="?", const=STANDARD_GRAVITY, default=0.0,
                        metavar="G", help=f"gravity along -y (m/s^2; the flag alone: {STANDARD_GRAVITY}) {what}")


def add_rotor_args(parser, modes: bool | int = True) -> None:
    """ROTOR.toml, --scheme, --json and (unless ``modes`` is False) --modes with default ``modes``
    (True: :data:`DEFAULT_MODES`)."""
    parser.add_argument("rotor", metavar="ROTOR.toml", help="rotor file (TOML, SI units)")
    parser.add_argument("--scheme", choices=SCHEMES, default="consistent",
                        help="mass and gyroscopic matrices (default: consistent)")
    parser.add_argument("--beam", choices=THEORIES, default=None,
                        help="shaft element theory, overriding the rotor file's [beam] theory "
                             "(the file's default: timoshenko)")
    if modes is not False:
        default = DEFAULT_MODES if modes is True else int(modes)
        parser.add_argument("--modes", type=positive_int, default=None,
                            help=f"number of modes (default: {default})")
        parser.set_defaults(default_modes=default)
    parser.add_argument("--json", action="store_true", help="machine-readable output on stdout")


def command_range(args) -> tuple[float, float] | None:
    """The spin speeds (rad/s) a command asks about, as (lowest, highest): ``--speed``, ``--sweep FROM TO``,
    ``--max-speed`` (from 0), ``--from``/``--to``, ``--spin``, a drive's top speed (``runup --drive``, from
    --from or 0); None without any > 0.  Journal
    supports without their own ``speeds`` are tabulated over it (:mod:`rotorsim.journal.support`)."""
    values: list[float] = []
    for name in ("speed", "max_speed", "start", "stop", "spin", "drive_top"):
        value = getattr(args, name, None)
        if value is not None:
            values += [float(v) for v in (value if isinstance(value, list) else [value])]
    sweep = getattr(args, "sweep", None)
    if sweep is not None:
        values += [float(sweep[0]), float(sweep[1])]
    if getattr(args, "max_speed", None) is not None or (getattr(args, "drive_top", None) is not None
                                                         and getattr(args, "start", None) is None):
        values.append(0.0)
    values = [v for v in values if math.isfinite(v) and v >= 0]
    return (min(values), max(values)) if values and max(values) > 0 else None


def load_rotor_args(args) -> Rotor:
    """The rotor file of ``args.rotor``, with ``--beam`` (when given) overriding its beam theory; journal
    supports tabulated over the command's speeds (:func:`command_range`)."""
    rotor = load_rotor(args.rotor, command_range(args))
    return rotor.with_beam(theory=args.beam) if getattr(args, "beam", None) else rotor


def load_model(args) -> Model:
    return assemble(load_rotor_args(args), args.scheme)


def model_doc(model: Model) -> dict:
    """What a result's JSON says of the model: the rotor's name, the mass scheme, the beam options, when
    it has journal supports how their tables were computed (:func:`journals_doc`), and with digital AMBs their
    ``sample_period`` (s: the damped modes and the steady response are then the sampled system's)."""
    doc: dict = {"rotor": model.rotor.name, "scheme": model.scheme, "beam": beam_doc(model.rotor)}
    journals = journals_doc(model.rotor)
    if journals:
        doc["journals"] = journals
    if (period := sample_period(model)) is not None:
        doc["sample_period"] = period
    return doc


def sample_period(model: Model) -> float | None:
    """The digital AMBs' one sample period (s), None without them (or with several: the sampled analysis refuses
    those, naming them, where it is asked for)."""
    from ..amb_sampled import period_of

    try:
        return period_of(model)
    except InputError:
        return None


def sampled_text(model: Model) -> str:
    """" of the sampled system (...)" for a model with digital AMBs, else "": what its damped modes and steady
    response are of."""
    period = sample_period(model)
    return "" if period is None else f" of the sampled system (digital AMBs sampling every {period:.4g} s)"


def journals_doc(rotor: Rotor) -> list[dict]:
    """Each journal support's bearing (geometry, lubricant, load used, model), the speeds its table was
    computed at and its eccentricity ratio and attitude angle there."""
    return [{"support": i, "at": s.at, **s.journal.bearing.as_dict(), "load": s.journal.load,
             "speeds": s.journal.speeds.tolist(), "eccentricity": s.journal.eccentricity.tolist(),
             "attitude_deg": s.journal.attitude_deg.tolist()}
            for i, s in enumerate(rotor.supports, 1) if s.journal is not None]


def beam_doc(rotor: Rotor) -> dict:
    """The beam options and each section's Poisson ratio and shear coefficient, as JSON records them."""
    doc = rotor.beam.as_dict()
    doc["sections"] = [{"nu": s.material.poisson, "tapered": s.tapered,
                        "shear_coefficient": _kappa_doc(s, rotor.beam) if rotor.beam.shear else None}
                       for s in rotor.sections]
    return doc


def _kappa_doc(section, beam) -> float | list[float]:
    """A section's shear coefficient: one number, or one per element where a taper changes the elements'
    inner / outer diameter ratio (each element takes its mid-element ratio, rotorsim.taper)."""
    kappas = section.element_kappas(beam).tolist()
    return kappas[0] if len(set(kappas)) == 1 else kappas


def sweep_speeds(sweep, unit: str) -> np.ndarray:
    """The speeds of ``--sweep FROM TO POINTS`` (already in rad/s), checked: POINTS an integer >= 2, FROM < TO."""
    start, stop, points = sweep
    if points < 2 or points != int(points):
        raise UsageError(f"--sweep: POINTS must be an integer >= 2, got {points:g}")
    if not start < stop:
        raise UsageError(f"--sweep: needs FROM < TO, got {speed_text(start, unit)} to {speed_text(stop, unit)}")
    return np.linspace(start, stop, int(points))


def speeds_from_args(args) -> np.ndarray:
    """The spin speeds of ``--speed W ...`` or ``--sweep FROM TO POINTS`` (:func:`sweep_speeds`; already in
    rad/s), every one >= 0."""
    unit = unit_of(args)
    speeds = np.array(args.speed, dtype=float) if args.speed is not None else sweep_speeds(args.sweep, unit)
    if np.any(speeds < 0):
        raise UsageError(f"spin speeds must be >= 0, got {speed_text(float(speeds.min()), unit)}")
    return speeds


def default_modes(args) -> int:
    """--modes as given, else the command's default (uncapped: for commands without a model at hand)."""
    return args.modes if args.modes is not None else args.default_modes


def check_modes(args, model: Model) -> int:
    """The number of modes to compute, also set as ``args.modes``: an explicit --modes beyond the model
    is an error; the default is capped to what the model has, with a note."""
    most = model.n_dof - 1
    if args.modes is None:
        args.modes = min(args.default_modes, most)
        if args.modes < args.default_modes:
            note(args, f"the model of {args.rotor} has {model.n_dof} DOF: {args.modes} mode"
                       f"{'s' if args.modes > 1 else ''} instead of the default {args.default_modes}")
    elif args.modes > most:
        raise UsageError(f"--modes {args.modes}: the model of {args.rotor} has only {model.n_dof} DOF; "
                         f"ask for at most {most}")
    return args.modes


def missing_text(found: int, asked: int, ratio: float) -> str:
    """Why fewer whirl speeds than asked for exist at ``ratio`` ("" when none is missing).

    >>> missing_text(1, 4, 1.0)
    '(3 of 4 missing: M - nG is not positive definite at n = +1, those modes have no whirl speed there)'
    """
    if found >= asked:
        return ""
    return (f"({asked - found} of {asked} missing: M - nG is not positive definite at n = {ratio:+g}, "
            "those modes have no whirl speed there)")


def _clean(value):
    if isinstance(value, np.ndarray):
        return [_clean(v) for v in value.tolist()]
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (float, np.floating)):
        return None if not math.isfinite(value) else float(value)
    if isinstance(value, np.integer):
        return int(value)
    return value


def print_json(doc: dict) -> None:
    """JSON on stdout; NaN becomes null (absent whirl speeds)."""
    json.dump(_clean(doc), sys.stdout, indent=1)
    sys.stdout.write("\n")


def writable_target(flag: str, path, suffixes: tuple[str, ...]) -> Path:
    """Check an output file before any work: its suffix, its folder, and that it is not a folder."""
    path = Path(path)
    if path.suffix not in suffixes:
        raise UsageError(f"{flag} {path}: choose a {' or '.join(suffixes)} file")
    if path.is_dir():
        raise UsageError(f"{flag} {path}: is a folder, not a file")
    if not path.parent.is_dir():
        raise UsageError(f"{flag} {path}: folder {path.parent} does not exist")
    try:   # a folder that exists but takes no files (read-only, a system folder): say so now, not mid-run
        with tempfile.TemporaryFile(dir=path.parent):
            pass
    except OSError as err:
        raise UsageError(f"{flag} {path}: cannot write in folder {path.parent} ({err.strerror})") from None
    return path
