"""``rotorsim motor-fmu DRIVE.toml -o FILE.fmu``: a drive file's torque-speed curve as an FMI 2.0 co-simulation FMU
(rotorsim.cosim.motor_fmu), for a torque-driven rotor FMU to co-simulate with."""
from __future__ import annotations

from ..cosim.motor_fmu import build_motor_fmu
from ..drive.files import load_drive
from .common import print_json, writable_target


def register(sub) -> None:
    p = sub.add_parser("motor-fmu", help="export a drive file's torque-speed curve as an FMI 2.0 co-simulation FMU")
    p.add_argument("drive", metavar="DRIVE.toml", help="the drive file (docs/torque-drive.md, section 3)")
    p.add_argument("-o", "--out", required=True, metavar="FILE.fmu", help="the FMU to write")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.set_defaults(run=run_motor_fmu)


def run_motor_fmu(args) -> int:
    out = writable_target("-o", args.out, (".fmu",))
    drive = load_drive(args.drive)
    path = build_motor_fmu(out, drive)
    doc = {"drive": drive.name, "type": drive.kind, "fmu": str(path), "inputs": ["speed"],
           "outputs": ["torque", "motor_torque", "supply"]}
    if args.json:
        print_json(doc)
    else:
        print(f"{drive.name} ({drive.kind} drive) written to {path}: input speed (rad/s), outputs torque, "
              "motor_torque (N m) and supply")
    return 0
