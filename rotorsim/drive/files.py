"""Drive files (TOML, SI units): one ``[drive]`` table.

    [drive]
    type = "dc"                 # "dc", "table" or "induction"
    stall_torque = 4.0          # dc: T = stall_torque (s - Omega / no_load_speed), N m
    no_load_speed = 300.0       # rad/s
    # table:     speed = [0, 100, 200] (rad/s, increasing from 0), torque = [5, 4, 2] (N m)
    # induction: breakdown_torque (N m), synchronous_speed (rad/s), breakdown_slip (0 .. 1)
    load_torque = 0.0           # N m, constant, against the spin
    drag = 0.0                  # N m s, viscous
    inertia = 0.0               # kg m^2, the motor's own, added to the rotor's J_p
    ramp = 0.0                  # s: the supply rises linearly from start_supply to 1 over it
    start_supply = 1.0          # the supply fraction at t = 0 (0 .. 1), with a ramp
    name = "motor"              # optional

Every error is one line naming the file, ``drive`` and the key (:class:`DriveFileError`).
"""
from __future__ import annotations

import difflib
from pathlib import Path

from ..io import read_document
from .curves import DCMotor, Drive, DriveError, InductionMotor, TableCurve

CURVES = {DCMotor.KIND: (DCMotor, DCMotor.PARAMETERS),
          TableCurve.KIND: (TableCurve, ("speed", "torque")),          # a table's file keys are its points
          InductionMotor.KIND: (InductionMotor, InductionMotor.PARAMETERS)}
COMMON = ("load_torque", "drag", "inertia", "ramp", "start_supply")


class DriveFileError(DriveError):
    """A drive file that cannot be used; the message starts with the file name."""


def load_drive(path: str | Path) -> Drive:
    """The drive of a drive file (module docstring)."""
    path = Path(path)
    doc = read_document(path, "the drive file", DriveFileError)
    try:
        return drive_from_dict(doc, path.stem)
    except DriveError as err:
        raise DriveFileError(f"{path}: {err}") from None


def drive_from_dict(doc: dict, default_name: str = "drive") -> Drive:
    """The drive of a parsed drive file."""
    extra = [k for k in doc if k != "drive"]
    if extra:
        raise DriveError(f"unknown table or key '{extra[0]}' (a drive file has one [drive] table)")
    table = doc.get("drive")
    if not isinstance(table, dict):
        raise DriveError("no [drive] table")
    kind = table.get("type")
    if kind is None:
        raise DriveError(f"missing key 'type' (one of {', '.join(repr(k) for k in CURVES)})", "drive")
    if kind not in CURVES:
        raise DriveError(f"type must be one of {', '.join(repr(k) for k in CURVES)}, got {kind!r}", "drive")
    make, keys = CURVES[kind]
    allowed = ("type", "name", *keys, *COMMON)
    for key in table:
        if key not in allowed:
            close = difflib.get_close_matches(key, allowed, n=1, cutoff=0.5)
            hint = f" (did you mean '{close[0]}'?)" if close else f" (a {kind} drive takes: {', '.join(allowed)})"
            raise DriveError(f"unknown key '{key}'{hint}", "drive")
    missing = [k for k in keys if k not in table]
    if missing:
        raise DriveError(f"missing key '{missing[0]}' (a {kind} drive needs {', '.join(keys)})", "drive")
    try:
        if kind == "table":
            speed, torque = (_numbers(k, table[k]) for k in ("speed", "torque"))
            curve = make(speed, torque)
        else:
            curve = make(**{k: _number(k, table[k]) for k in keys})
        name = table.get("name", default_name)
        if not isinstance(name, str):
            raise DriveError(f"name must be a string, got {name!r}")
        return Drive(curve, name=name, **{k: _number(k, table[k]) for k in COMMON if k in table})
    except DriveError as err:
        raise err.within("drive") from None


def drive_to_dict(drive: Drive) -> dict:
    """The parsed drive file of ``drive`` (the inverse of :func:`drive_from_dict`).

    >>> d = Drive(DCMotor(4.5, 300.0), drag=1e-3, name="m")
    >>> drive_from_dict(drive_to_dict(d)) == d
    True
    """
    make, keys = CURVES[drive.kind]
    curve = drive.curve
    own = ({"speed": list(curve.speed), "torque": list(curve.torque_values)} if isinstance(curve, TableCurve)
           else {k: getattr(curve, k) for k in keys})
    return {"drive": {"type": drive.kind, "name": drive.name, **own, **{k: getattr(drive, k) for k in COMMON}}}


def _number(key: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise DriveError(f"{key} must be a number, got {value!r}")
    return float(value)


def _numbers(key: str, value) -> tuple[float, ...]:
    if not isinstance(value, list):
        raise DriveError(f"{key} must be an array of numbers, got {value!r}")
    return tuple(_number(key, v) for v in value)
