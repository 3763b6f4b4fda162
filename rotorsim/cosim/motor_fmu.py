"""A drive as an FMI 2.0 co-simulation FMU: its torque-speed curve, for a torque-driven rotor FMU.

The curve of :mod:`rotorsim.drive.curves` at the input speed and the FMU's time (docs/torque-drive.md)::

    torque = motor(W, s(t)) - load_torque - drag W

Input ``speed`` (rad/s); outputs ``torque`` (the net torque the rotor receives, N m), ``motor_torque``
(N m) and ``supply`` (the ramp's fraction); fixed parameters ``load_torque``, ``drag``, ``ramp``,
``start_supply`` and the curve's own numbers (a DC motor's ``stall_torque`` and ``no_load_speed``, an
induction motor's ``breakdown_torque``, ``synchronous_speed`` and ``breakdown_slip``; a table's points are
in the resource).  The outputs follow the input directly (direct feedthrough, declared in
ModelStructure); a step only advances the time.  The C model is ``c/motor_model.c`` behind the rotor
FMU's own FMI layer (``c/fmi2_*.c``).

``resources/motor.txt`` carries the GUID, the type and the parameters' defaults, as text (numbers as
Python's ``repr`` writes them, read with '.' as the decimal point whatever the host's locale), and a
table's PCHIP pieces (scipy's ``PchipInterpolator.c``: ``x c0 c1 c2 c3`` per line, the last line the end
speed and the end torque)::

    rotorsim-motor 1
    guid <the modelDescription's guid>
    type dc
    load_torque 0.0
    ...

Examples
--------
>>> import tempfile, zipfile, pathlib
>>> from rotorsim.drive.curves import DCMotor, Drive
>>> with tempfile.TemporaryDirectory() as tmp:
...     path = build_motor_fmu(pathlib.Path(tmp) / "motor.fmu", Drive(DCMotor(4.5, 300.0)))
...     names = zipfile.ZipFile(path).namelist()
>>> "resources/motor.txt" in names, "sources/motor_model.c" in names
(True, True)
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..clibs import MOTOR_FMU
from ..drive.curves import Drive, TableCurve
from ..fmu.export import fixed_files, library, model_identifier, write_with_content_guid
from ..fmu.model_description import package_version, real_fmu_description

SOURCES = MOTOR_FMU.sources

#: (name, value reference, causality, unit, description); mirrors c/motor_model.c.
VARIABLES = (
    ("speed", 0, "input", "rad/s", "the rotor's spin speed"),
    ("torque", 1, "output", "N.m", "the net torque on the rotor: motor - load_torque - drag speed"),
    ("motor_torque", 2, "output", "N.m", "the motor's torque at the speed and the supply"),
    ("supply", 3, "output", "1", "the supply fraction s(t): start_supply rising to 1 over ramp"),
    ("load_torque", 4, "parameter", "N.m", "constant load torque, against the spin"),
    ("drag", 5, "parameter", "N.m.s", "viscous drag"),
    ("ramp", 6, "parameter", "s", "the supply's ramp time (0: full supply from t = 0)"),
    ("start_supply", 7, "parameter", "1", "the supply fraction at t = 0, with a ramp"),
    ("stall_torque", 8, "parameter", "N.m", "DC motor: torque at rest at full supply"),
    ("no_load_speed", 9, "parameter", "rad/s", "DC motor: speed of zero torque at full supply"),
    ("breakdown_torque", 10, "parameter", "N.m", "induction motor: Kloss's breakdown torque"),
    ("synchronous_speed", 11, "parameter", "rad/s", "induction motor: synchronous speed at full supply"),
    ("breakdown_slip", 12, "parameter", "1", "induction motor: slip of the breakdown torque"),
)
UNITS = {"rad/s": {"rad": "1", "s": "-1"}, "N.m": {"kg": "1", "m": "2", "s": "-2"},
         "N.m.s": {"kg": "1", "m": "2", "s": "-1"}, "s": {"s": "1"}}
#: The drive's own parameters (each curve's, its PARAMETERS, come first).
COMMON = ("load_torque", "drag", "ramp", "start_supply")


def motor_library() -> bytes:
    """The motor FMU's shared library, built at install time (``rotorsim.clibs.MOTOR_FMU``)."""
    return library(MOTOR_FMU, "motor FMU")


def parameters(drive: Drive) -> dict[str, float]:
    """The FMU's parameter values of ``drive``, in resource order."""
    own = {name: float(getattr(drive.curve, name)) for name in drive.curve.PARAMETERS}
    return {name: float(getattr(drive, name)) for name in COMMON} | own


def _table_lines(curve: TableCurve) -> str:
    speed, pieces = np.asarray(curve.speed, dtype=float), curve.pieces
    rows = [(x, *piece) for x, piece in zip(speed[:-1], pieces, strict=True)]
    rows.append((curve.speed[-1], 0.0, 0.0, 0.0, curve.torque_values[-1]))
    return f"points {len(rows)}\n" + "".join(" ".join(repr(float(v)) for v in row) + "\n" for row in rows)


def build_motor_fmu(path, drive: Drive, binary: bytes | None = None) -> Path:
    """Write ``drive`` as an FMU to ``path`` (atomically) and return the path (module docstring)."""
    path = Path(path)
    values = parameters(drive)
    ident = model_identifier(path)
    fixed = fixed_files(MOTOR_FMU, ident, binary, "motor FMU")
    table = _table_lines(drive.curve) if isinstance(drive.curve, TableCurve) else ""

    def files(guid: str) -> dict[str, bytes]:
        text = (f"rotorsim-motor 1\nguid {guid}\ntype {drive.kind}\n"
                + "".join(f"{k} {v!r}\n" for k, v in values.items()) + table)
        return {"modelDescription.xml": _model_description(guid, ident, drive, values),
                "resources/motor.txt": text.encode(), **fixed}

    return write_with_content_guid(path, files)


def _model_description(guid: str, identifier: str, drive: Drive, values: dict[str, float]) -> bytes:
    """The torques depend on the speed, the supply on time alone; as InitialUnknowns on the drive's parameters
    too (those of its curve, ``values``)."""
    params = list(values)
    outputs = {"torque": ["speed"], "motor_torque": ["speed"], "supply": []}
    return real_fmu_description(
        guid=guid, identifier=identifier, model_name=f"rotorsim drive: {drive.name}",
        description=f"a {drive.kind} drive's torque-speed curve: torque = motor - load - drag speed",
        sources=SOURCES, version=package_version(), units=UNITS,
        variables=[v for v in VARIABLES if v[2] != "parameter" or v[0] in values], starts=values,
        structure={"Outputs": outputs, "InitialUnknowns": {k: deps + params for k, deps in outputs.items()}})
