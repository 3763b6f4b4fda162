"""A torque-driven rotor FMU: its drive in ``resources/drive.bin`` and the drive's variables.

An FMU exported with a drive (:func:`rotorsim.fmu.export.build_fmu` with ``drive=``; ``rotorsim fmu ROTOR.toml
--drive DRIVE.toml``) steps the spin speed as a state, with the scheme of :mod:`rotorsim.drive.stepper`
(``c/model_drive.c``; docs/torque-drive.md): ``speed`` and ``angle`` are outputs, the Real input ``torque``
(N m, held over a communication step, default 0) is added to the drive's net torque, the outputs
``motor_torque``, ``unbalance_torque`` and ``spin_acceleration`` report the spin, and the drive's numbers are
parameters: the curve's (dc: ``stall_torque``, ``no_load_speed``; induction: ``breakdown_torque``,
``synchronous_speed``, ``breakdown_slip``; a table's points are in the resource), ``load_torque``, ``drag``,
``inertia`` (the TOTAL polar inertia J: the rotor's J_p and the motor's), ``ramp``, ``start_supply`` and
``start_speed`` W0.  The Integer parameter ``drive_curve`` (1 dc, 2 table, 3 induction) says which curve it
is and cannot be changed.  Only the complex path: a rotor on bearings and forces other than one unbalance
are refused at export (:func:`check_drivable`).  Ports (``ports=``) take a magnetic bearing's forces as the
prescribed-speed FMU's do.  Its output buffer's rows end with the spin's
columns (rotorsim.fmu.variables.DRIVE_BUFFER_COLUMNS).  Without the file the FMU is the
prescribed-speed one, unchanged.

``resources/drive.bin``, format version 1, little-endian (``c/resource_drive.c`` reads it)::

    offset  bytes  type          field
    0       8      char[8]       magic b"ROTORDRV"
    8       4      uint32        version = 1
    12      4      uint32        curve: 1 dc, 2 table, 3 induction
    16      4      uint32        n_points: a table's (>= 2), else 0
    20      4      uint32        file_bytes: the whole file, CRC included
    24      48     char[48]      guid, NUL padded: the one of rotor.bin (the files belong together)
    72      72     float64[9]    defaults: curve numbers a, b, c (0 where the curve has fewer), load_torque,
                                 drag, inertia, ramp, start_supply, start_speed
    144            float64[n_points]          speed (rad/s, strictly increasing)
                   float64[n_points - 1][4]   the PCHIP pieces of the table: on [speed[i], speed[i+1]]
                                 c0 d^3 + c1 d^2 + c2 d + c3, d = Omega - speed[i] (scipy's PchipInterpolator,
                                 as rotorsim.drive.curves.TableCurve); Omega clamped to the table
    end - 4 4      uint32        CRC-32 (zlib.crc32) of every byte before it

A reader meeting another version refuses the file, naming both versions.
"""
from __future__ import annotations

import struct
import zlib
from dataclasses import dataclass

import numpy as np

from ..assembly import Model
from ..drive.curves import DCMotor, Drive, InductionMotor, TableCurve
from ..excitation import Unbalance
from . import variables as v
from .errors import FMUInputError, ResourceError
from .variables import Variable

MAGIC = b"ROTORDRV"
VERSION = 1
HEADER = struct.Struct("<8sIIII48s9d")
assert HEADER.size == 144
#: drive_curve's values.
CURVE_CODES = {"dc": 1, "table": 2, "induction": 3}
#: The parameters of each curve's numbers, at CURVE_A, CURVE_B, CURVE_C.
CURVE_PARAMETERS = {c.KIND: c.PARAMETERS for c in (DCMotor, TableCurve, InductionMotor)}
COMMON = ("load_torque", "drag", "inertia", "ramp", "start_supply", "start_speed")
#: Units of the drive's variables, beside model_description.UNITS.
UNITS = {"N.m": {"kg": "1", "m": "2", "s": "-2"}, "N.m.s": {"kg": "1", "m": "2", "s": "-1"},
         "kg.m2": {"kg": "1", "m": "2"}, "rad/s2": {"rad": "1", "s": "-2"}}
_DESCRIPTIONS = {
    "stall_torque": ("N.m", "DC motor: T = stall_torque (s - W / no_load_speed), s the supply fraction"),
    "no_load_speed": ("rad/s", "DC motor: the speed at which its torque falls to 0 at full supply"),
    "breakdown_torque": ("N.m", "induction motor (Kloss): T = 2 T_b x x_b / (x^2 + x_b^2), x = s W_s - W"),
    "synchronous_speed": ("rad/s", "induction motor: W_s at full supply (moves with s: constant V/f)"),
    "breakdown_slip": (None, "induction motor: x_b = breakdown_slip W_s (0 .. 1)"),
    "load_torque": ("N.m", "constant load torque against the spin"),
    "drag": ("N.m.s", "viscous drag: drag W against the spin"),
    "inertia": ("kg.m2", "the TOTAL polar inertia J of the spin: the rotor's J_p and the motor's own"),
    "ramp": ("s", "the supply fraction s rises linearly from start_supply to 1 over ramp seconds from the start "
                  "(0: full supply from the start)"),
    "start_supply": (None, "the supply fraction at the start (0 .. 1), with a ramp"),
    "start_speed": ("rad/s", "the spin speed W0 at the start (the rotor at rest laterally)"),
}


@dataclass(frozen=True)
class DriveParameters:
    """The drive's parameter values of a torque-driven FMU (their names are the modelDescription's)."""

    kind: str
    curve: tuple[float, float, float]
    load_torque: float
    drag: float
    inertia: float
    ramp: float
    start_supply: float
    start_speed: float

    @classmethod
    def of(cls, drive: Drive, inertia: float, start_speed: float) -> DriveParameters:
        """The parameters of ``drive`` with total polar inertia ``inertia`` (kg m^2), from ``start_speed``."""
        c = drive.curve
        numbers = [getattr(c, name) for name in c.PARAMETERS]
        curve = tuple(float(x) for x in numbers) + (0.0,) * (3 - len(numbers))
        return cls(drive.kind, (curve[0], curve[1], curve[2]), float(drive.load_torque), float(drive.drag),
                   float(inertia), float(drive.ramp), float(drive.start_supply), float(start_speed))

    def values(self) -> dict[str, float]:
        """{name: value} of the FMU's drive parameters (the curve's named as its kind names them)."""
        named = dict(zip(CURVE_PARAMETERS[self.kind], self.curve, strict=False))
        return named | {name: float(getattr(self, name)) for name in COMMON}

    def real_values(self) -> dict[int, float]:
        """{value reference: value} of the FMU's drive parameters."""
        return dict(zip(_vrs(self.kind), self.values().values(), strict=True))


def _vrs(kind: str) -> list[int]:
    return [v.CURVE_A + k for k in range(len(CURVE_PARAMETERS[kind]))] + [v.LOAD_TORQUE + k for k in range(6)]


def drive_variables(params: DriveParameters) -> list[Variable]:
    """The torque input, the drive's outputs and parameters (module docstring), in modelDescription order."""
    code = CURVE_CODES[params.kind]
    out = [Variable("torque", v.TORQUE, "Real", "input", "N.m",
                    "external torque on the spin, added to the drive's net torque (held over a communication step; "
                    "no input derivative)"),
           Variable("motor_torque", v.MOTOR_TORQUE, "Real", "output", "N.m",
                    "the drive's motor torque T(W, s(t)) at the current speed"),
           Variable("unbalance_torque", v.UNBALANCE_TORQUE, "Real", "output", "N.m",
                    "the unbalance's reaction torque on the spin, -me Im(z''_d e^{-j (phi + phase)})"),
           Variable("spin_acceleration", v.SPIN_ACCELERATION, "Real", "output", "rad/s2",
                    "the spin acceleration dW/dt")]
    for (name, value), vr in zip(params.values().items(), _vrs(params.kind), strict=True):
        unit, text = _DESCRIPTIONS[name]
        out.append(Variable(name, vr, "Real", "parameter", unit, text, start=value))
    out.append(Variable("drive_curve", v.DRIVE_CURVE, "Integer", "parameter", None,
                        f"the drive's curve: 1 dc, 2 table (points in resources/drive.bin), 3 induction; this FMU's "
                        f"is {code} ({params.kind}) and cannot be changed", min=code, max=code, start=code))
    return out


def check_drivable(model: Model, excitations) -> None:
    """Refuse what a torque-driven FMU does not take (one line, naming it)."""
    if model.bearings:
        raise FMUInputError("a torque-driven FMU needs a rotor without bearings (the complex path); this rotor has "
                            "bearings: run it with rotorsim's python engine", "drive")
    other = [type(e).__name__ for e in excitations if not isinstance(e, Unbalance)]
    if other:
        raise FMUInputError(f"a torque-driven FMU takes an unbalance only (its reaction torque is the spin's load), "
                            f"got {other[0]}", "excitation")
    if len(excitations) > 1:
        raise FMUInputError(f"a torque-driven FMU carries one unbalance, got {len(excitations)}: run several with "
                            "rotorsim's python engine", "excitation")


def pack_drive(drive: Drive, params: DriveParameters, guid: str) -> bytes:
    """``resources/drive.bin`` of ``drive`` with defaults ``params``, for the rotor.bin of ``guid``."""
    if isinstance(drive.curve, TableCurve):
        speed, pieces = np.asarray(drive.curve.speed, dtype=float), drive.curve.pieces
        body = speed.astype("<f8").tobytes() + pieces.astype("<f8").tobytes()
        points = len(speed)
    else:
        body, points = b"", 0
    reals = [*params.curve] + [float(getattr(params, name)) for name in COMMON]
    size = HEADER.size + len(body) + 4
    data = HEADER.pack(MAGIC, VERSION, CURVE_CODES[params.kind], points, size, guid.encode("ascii"), *reals) + body
    return data + struct.pack("<I", zlib.crc32(data))


def unpack_drive(data: bytes) -> dict:
    """The content of a drive.bin: ``curve`` (its kind), ``guid``, ``defaults`` {name: value}, ``speed``, ``pieces``;
    its framing (magic, version, length, CRC) checked."""
    if len(data) < HEADER.size + 4:
        raise ResourceError(f"truncated: {len(data)} bytes, a drive header needs {HEADER.size + 4}")
    magic, version, code, points, size, guid, *reals = HEADER.unpack_from(data)
    if magic != MAGIC:
        raise ResourceError(f"not a rotorsim drive resource (magic {magic!r}, expected {MAGIC!r})")
    if version != VERSION:
        raise ResourceError(f"Expected drive format version {VERSION} but was {version}")
    kinds = {c: k for k, c in CURVE_CODES.items()}
    if code not in kinds:
        raise ResourceError(f"unknown drive curve {code} (1 dc, 2 table, 3 induction)")
    pieces = max(points - 1, 0)
    expected = HEADER.size + 8 * points + 32 * pieces + 4
    if size != expected or len(data) != expected:
        raise ResourceError(f"Expected {expected} bytes but the header says {size} and there are {len(data)}")
    if zlib.crc32(data[:-4]) != struct.unpack_from("<I", data, len(data) - 4)[0]:
        raise ResourceError("corrupt (CRC-32 mismatch)")
    kind = kinds[code]
    names = list(CURVE_PARAMETERS[kind]) + list(COMMON)
    values = reals[:len(CURVE_PARAMETERS[kind])] + reals[3:]
    return {"curve": kind, "guid": guid.rstrip(b"\0").decode("ascii"),
            "defaults": dict(zip(names, values, strict=True)),
            "speed": np.frombuffer(data, "<f8", points, HEADER.size).copy(),
            "pieces": np.frombuffer(data, "<f8", 4 * pieces, HEADER.size + 8 * points).reshape(pieces, 4).copy()}
