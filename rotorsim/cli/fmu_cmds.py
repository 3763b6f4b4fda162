"""``rotorsim fmu``: export the rotor as an FMI 2.0 co-simulation FMU."""
from __future__ import annotations

from ..drive.curves import DriveError
from ..drive.files import load_drive
from ..fmu.export import build_fmu
from ..fmu.parameters import default_internal_step
from .common import (
    UsageError,
    add_gravity_arg,
    add_rotor_args,
    finite_float,
    load_model,
    model_doc,
    positive_int,
    print_json,
    writable_target,
)
from .excitation_args import add_excitation_args, excitation_from_args


def register(sub) -> None:
    p = sub.add_parser("fmu", help="export the rotor as an FMI 2.0 co-simulation FMU (C, built at install time)")
    add_rotor_args(p, modes=False)
    p.add_argument("-o", "--out", required=True, metavar="FILE.fmu", help="the FMU to write")
    add_excitation_args(p)
    p.add_argument("--internal-step", type=finite_float, metavar="H",
                   help="default internal step (s; default: omega h = 0.03 for the two lowest modes)")
    p.add_argument("--port", type=finite_float, action="append", default=[], metavar="AT",
                   help="a port at this node (m): inputs port<k>_fx/fy, outputs port<k>_x/y/vx/vy (repeatable)")
    p.add_argument("--buffer", type=positive_int, default=0, metavar="B",
                   help="an output buffer: one fmi2DoStep returns up to B samples (parameter sample_every, "
                        "outputs samples_in_buffer and buffer<j>_*; docs/simulation.md); default none")
    add_gravity_arg(p, "as the default of the FMU's parameter gravity (default 0: none)")
    p.add_argument("--drive", metavar="DRIVE.toml",
                   help="a torque-driven FMU: the drive's curve drives the spin, speed becomes an output and torque "
                        "an input (docs/torque-drive.md, docs/simulation.md)")
    p.add_argument("--from", dest="start", type=finite_float, metavar="W0",
                   help="--drive: the default of the FMU's parameter start_speed (rad/s; default 0)")
    p.set_defaults(run=run_fmu)


def _port_nodes(args, model) -> list[int]:
    nodes = []
    for at in args.port:
        node = model.rotor.node_at(at, item="--port")
        if model.z_dof(node) is None:
            raise UsageError(f"--port {at}: node {node} is pinned; a port needs a node that moves")
        if node in nodes:
            raise UsageError(f"--port {at}: node {node} has a port already")
        nodes.append(node)
    return nodes


def internal_step(args, model) -> float:
    """``--internal-step``, checked, or the FMU's default step for ``model`` (rotorsim fmu, rotorsim system)."""
    step = default_internal_step(model) if args.internal_step is None else args.internal_step
    if not step > 0:
        raise UsageError(f"--internal-step must be > 0, got {step}")
    return step


def _drive(args, model):
    """--drive's drive, checked against what a torque-driven FMU takes (None without --drive)."""
    if args.drive is None:
        if args.start is not None:
            raise UsageError("--from belongs to --drive (the start speed of a torque-driven FMU)")
        return None
    if args.excitation != "unbalance":
        raise UsageError(f"--excitation {args.excitation}: a torque-driven FMU takes an unbalance (its reaction "
                         "torque is the spin's load)")
    if model.bearings:
        raise UsageError("--drive: a torque-driven FMU needs a rotor without bearings (the complex path); this rotor "
                         "has bearings")
    if args.start is not None and args.start < 0:
        raise UsageError(f"--from: the start speed must be >= 0, got {args.start!r} rad/s")
    from .drive_cmds import check_drive_range
    from .units_args import unit_of

    drive = load_drive(args.drive)
    check_drive_range(model, drive, args.start or 0.0, unit_of(args), args.drive)
    try:
        drive.check_start(args.start or 0.0)
    except DriveError as err:
        raise UsageError(f"{args.drive}: drive: {err}") from None
    return drive


def run_fmu(args) -> int:
    model = load_model(args)
    out = writable_target("--out", args.out, (".fmu",))
    excitation, node = excitation_from_args(args, model)
    step = internal_step(args, model)
    ports = _port_nodes(args, model)
    drive = _drive(args, model)
    start = args.start or 0.0
    build_fmu(model, out, [excitation], internal_step=step, ports=ports, buffer=args.buffer, gravity=args.gravity,
              drive=drive, start_speed=start)
    doc = {**model_doc(model), "fmu": str(out), "excitation": args.excitation, "gravity": args.gravity,
           "node_at": float(model.node_positions[node]), "internal_step": step, "n_dof": model.n_dof,
           "ports_at": [float(model.node_positions[n]) for n in ports], "buffer": args.buffer}
    if drive is not None:
        doc["drive"] = {"name": drive.name, "type": drive.kind, "file": str(args.drive), "start_speed": start,
                        "inertia": drive.total_inertia(model.rotor)}
    if args.json:
        print_json(doc)
    else:
        driven = "" if drive is None else f", torque-driven by {drive.name} ({drive.kind}) from {start:g} rad/s"
        print(f"{model.rotor.name} ({model.scheme}): FMU written to {out} "
              f"({model.n_dof} complex DOF, {args.excitation} at {doc['node_at']:g} m, internal step {step:.3g} s"
              f"{driven})")
    return 0
