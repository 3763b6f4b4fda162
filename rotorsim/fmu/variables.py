"""The FMU's variables: value references, names, causalities, units and descriptions.

The value references mirror ``c/model.h`` (``tests/test_fmu_export.py`` checks
that they agree).  Outputs of the k-th observed node ``i`` are ``x_<i>``,
``y_<i>`` and ``amplitude_<i>`` at ``OUTPUTS + 3k + (0, 1, 2)``.  Port k
(1-based in names, 0-based here) has inputs ``port<k>_fx``, ``port<k>_fy`` and
outputs ``port<k>_x``, ``_y``, ``_vx``, ``_vy`` at ``PORTS + 6k + (0 .. 5)``.
An FMU with an output buffer of B samples (``c/model_buffer.c``) has the Integer
parameter ``sample_every``, the Integer output ``samples_in_buffer`` and, for
each row j < B, ``buffer<j>_angle`` and ``buffer<j>_x_<i>``, ``buffer<j>_y_<i>``
of each observed node at ``BUFFER + j (1 + 2 n_obs) + (0, 1 + 2k, 2 + 2k)``:
the rows of a block are consecutive value references.
"""
from __future__ import annotations

from dataclasses import dataclass

SPEED, ANGLE, INTERNAL_STEP = 0, 1, 2
UNBALANCE_ME, UNBALANCE_PHASE = 3, 4
BACKWARD_AMPLITUDE, BACKWARD_PHASE = 5, 6
RATIO_AMPLITUDE, RATIO_N, RATIO_PHASE = 7, 8, 9
DAMPING_ALPHA, DAMPING_BETA = 10, 11
GRAVITY = 12
UNBALANCE_NODE, BACKWARD_NODE, RATIO_NODE = 13, 14, 15
SAMPLE_EVERY, SAMPLES_IN_BUFFER = 16, 17
#: A torque-driven FMU's (rotorsim.fmu.drive_fmu): its curve (Integer), the torque input, the drive's outputs,
#: and the drive's Real parameters (CURVE_A .. CURVE_C: the curve's numbers, named by its kind).
DRIVE_CURVE = 19
TORQUE, MOTOR_TORQUE, UNBALANCE_TORQUE, SPIN_ACCELERATION = 20, 21, 22, 23
CURVE_A, CURVE_B, CURVE_C = 30, 31, 32
LOAD_TORQUE, DRAG, INERTIA, RAMP, START_SUPPLY, START_SPEED = 33, 34, 35, 36, 37, 38
OUTPUTS = 100
PORTS = 1_000_000_000
BUFFER = 2_000_000_000


@dataclass(frozen=True)
class Variable:
    """One scalar variable of modelDescription.xml."""

    name: str
    vr: int
    type: str             # "Real" or "Integer"
    causality: str        # "input", "output" or "parameter"
    unit: str | None
    description: str
    min: float | int | None = None
    max: float | int | None = None
    start: float | int | None = None    # a parameter's start value when it is not one of FMUParameters
    discrete: bool = False          # an output that changes only at communication points

    @property
    def variability(self) -> str:
        return "fixed" if self.causality == "parameter" else "discrete" if self.discrete else "continuous"


#: Real parameters: (value reference, name, unit, description).
REAL_PARAMETERS = (
    (INTERNAL_STEP, "internal_step", "s",
     "internal Newmark step: an fmi2DoStep of size H takes ceil(H / internal_step) equal steps"),
    (UNBALANCE_ME, "unbalance_me", "kg.m", "unbalance me: force me (W^2 - j dW/dt) e^{j (phi + phase)}"),
    (UNBALANCE_PHASE, "unbalance_phase", "rad", "phase of the unbalance's heavy spot"),
    (BACKWARD_AMPLITUDE, "backward_amplitude", "N",
     "backward force F0 e^{-j (phi + phase)}: rotates against the spin at spin speed"),
    (BACKWARD_PHASE, "backward_phase", "rad", "phase of the backward force"),
    (RATIO_AMPLITUDE, "ratio_amplitude", "N", "ratio force F0 e^{j (phi / n + phase)}: rotates at W / n"),
    (RATIO_N, "ratio_n", None, "spin/whirl ratio n of the ratio force (non-zero)"),
    (RATIO_PHASE, "ratio_phase", "rad", "phase of the ratio force"),
    (DAMPING_ALPHA, "damping_alpha", "1/s", "Rayleigh damping: C = alpha M + beta K + support dampers"),
    (DAMPING_BETA, "damping_beta", "s", "Rayleigh damping: C = alpha M + beta K + support dampers"),
    (GRAVITY, "gravity", "m/s2", "gravity g along -y: the constant weight -j g M t of every mass (0: none)"),
)

#: Integer parameters: (value reference, name, description).
INTEGER_PARAMETERS = (
    (UNBALANCE_NODE, "unbalance_node", "node the unbalance acts on (not a pinned one)"),
    (BACKWARD_NODE, "backward_node", "node the backward force acts on (not a pinned one)"),
    (RATIO_NODE, "ratio_node", "node the ratio force acts on (not a pinned one)"),
)


def output_vrs(k: int) -> tuple[int, int, int]:
    """Value references of x, y and amplitude of the k-th observed node."""
    return OUTPUTS + 3 * k, OUTPUTS + 3 * k + 1, OUTPUTS + 3 * k + 2


def _runs(nodes: list[int]) -> list[tuple[int, int]]:
    """Contiguous runs (first, last) of ascending ``nodes``.

    >>> _runs([1, 2, 3, 5, 7, 8])
    [(1, 3), (5, 5), (7, 8)]
    """
    runs: list[tuple[int, int]] = []
    for i in nodes:
        if runs and i == runs[-1][1] + 1:
            runs[-1] = (runs[-1][0], i)
        else:
            runs.append((i, i))
    return runs


def node_range_text(free_nodes: list[int]) -> str:
    """Which nodes a node parameter accepts, for its description: "" when they are one contiguous range
    (min and max say it all), else the runs and the pinned nodes between them.

    >>> node_range_text([1, 2, 3, 4, 5, 7, 8])
    '; free nodes 1-5, 7-8 (node 6 is pinned)'
    """
    runs = _runs(sorted(free_nodes))
    if len(runs) <= 1:
        return ""
    gaps = [i for (_, last), (first, _) in zip(runs, runs[1:], strict=False) for i in range(last + 1, first)]
    text = ", ".join(f"{a}-{b}" if b > a else f"{a}" for a, b in runs)
    pinned = f"nodes {', '.join(map(str, gaps))} are" if len(gaps) > 1 else f"node {gaps[0]} is"
    return f"; free nodes {text} ({pinned} pinned)"


def port_vrs(k: int) -> tuple[int, ...]:
    """Value references of fx, fy, x, y, vx, vy of the k-th port (0-based)."""
    return tuple(PORTS + 6 * k + i for i in range(6))


#: Each port's variables after its prefix: (suffix, causality, unit, description of what, at "node ...").
PORT_PARTS = (
    ("fx", "input", "N", "external force x on"), ("fy", "input", "N", "external force y on"),
    ("x", "output", "m", "displacement x = Re z of"), ("y", "output", "m", "displacement y = Im z of"),
    ("vx", "output", "m/s", "velocity x of"), ("vy", "output", "m/s", "velocity y of"),
)


def port_variables(ports, positions) -> list[Variable]:
    """The variables of ports on nodes ``ports`` at axial ``positions`` (m)."""
    out = []
    for k, (node, s) in enumerate(zip(ports, positions, strict=True)):
        for vr, (part, causality, unit, what) in zip(port_vrs(k), PORT_PARTS, strict=True):
            held = (" (held over a communication step, or f + f' (t - t_c) with f' from "
                    "fmi2SetRealInputDerivatives, held until set again)") if causality == "input" else ""
            out.append(Variable(f"port{k + 1}_{part}", vr, "Real", causality, unit,
                                f"port {k + 1}: {what} node {node} at s = {s:.6g} m{held}"))
    return out


def variables(observed, positions, labels, free_nodes: list[int], driven: bool = False) -> list[Variable]:
    """All variables, in modelDescription order, for observed nodes with their positions (m) and labels;
    the node parameters accept ``free_nodes`` (declared min/max: the first and last of them).  ``driven``:
    a torque-driven FMU, whose speed is an output (its drive's variables: rotorsim.fmu.drive_fmu)."""
    if driven:
        out = [Variable("speed", SPEED, "Real", "output", "rad/s",
                        "spin speed W, from the torque balance of the drive and the rotor (start_speed at the start)"),
               Variable("angle", ANGLE, "Real", "output", "rad", "spin angle phi, the integral of W dt")]
    else:
        out = [
            Variable("speed", SPEED, "Real", "input", "rad/s",
                     "spin speed W; within a step W(t) = speed + W' (t - t_c) with W' from "
                     "fmi2SetRealInputDerivatives (order 1; 0 until set, then held until set again: the value and "
                     "its derivative may be set in either order)"),
            Variable("angle", ANGLE, "Real", "output", "rad", "spin angle phi, the exact integral of W dt"),
        ]
    damping = (DAMPING_ALPHA, DAMPING_BETA)
    out += [Variable(name, vr, "Real", "parameter", unit, text, min=0.0 if vr in damping else None)
            for vr, name, unit, text in REAL_PARAMETERS]
    free = sorted(int(i) for i in free_nodes)
    out += [Variable(name, vr, "Integer", "parameter", None, text + node_range_text(free), min=free[0], max=free[-1])
            for vr, name, text in INTEGER_PARAMETERS]
    for k, (node, s, label) in enumerate(zip(observed, positions, labels, strict=True)):
        where = f"node {node} at s = {s:.6g} m" + (f" ({label})" if label else "")
        vx, vy, va = output_vrs(k)
        out += [Variable(f"x_{node}", vx, "Real", "output", "m", f"displacement x = Re z of {where}"),
                Variable(f"y_{node}", vy, "Real", "output", "m", f"displacement y = Im z of {where}"),
                Variable(f"amplitude_{node}", va, "Real", "output", "m", f"orbit radius |z| of {where}")]
    return out


#: A torque-driven FMU's buffered samples end with these (c/model_private.h's DRIVE_BUFFER_COLUMNS).
DRIVE_BUFFER_COLUMNS = (("speed", "rad/s", "spin speed"), ("spin_acceleration", "rad/s2", "spin acceleration"),
                        ("motor_torque", "N.m", "the drive's torque"),
                        ("unbalance_torque", "N.m", "the unbalance's reaction torque on the spin"))


def buffer_row_width(n_observed: int, driven: bool = False) -> int:
    """Values per buffered sample: the angle, then x, y of each observed node (then, ``driven``, the
    :data:`DRIVE_BUFFER_COLUMNS`)."""
    return 1 + 2 * n_observed + (len(DRIVE_BUFFER_COLUMNS) if driven else 0)


def buffer_variables(observed, buffer: int, driven: bool = False) -> list[Variable]:
    """``sample_every``, ``samples_in_buffer`` and the buffer's rows (module docstring) for ``observed`` nodes (a
    torque-driven FMU's with its spin columns); none when ``buffer`` is 0."""
    if not buffer:
        return []
    out = [Variable("sample_every", SAMPLE_EVERY, "Integer", "parameter", None,
                    f"buffer a sample every this many internal steps, at t = start + n sample_every internal_step "
                    f"(0: no buffer); an fmi2DoStep stops at each such time within it and may hold at most "
                    f"{buffer}", min=0, start=0),
           Variable("samples_in_buffer", SAMPLES_IN_BUFFER, "Integer", "output", None,
                    "rows buffer0 .. of the samples the last fmi2DoStep passed (the rows after them repeat the "
                    "state at the step's end: angle, x_k, y_k)",
                    discrete=True)]
    width = buffer_row_width(len(observed), driven)
    spin = 1 + 2 * len(observed)
    for j in range(buffer):
        at = BUFFER + j * width
        out.append(Variable(f"buffer{j}_angle", at, "Real", "output", "rad",
                            f"sample {j} of the last fmi2DoStep: spin angle phi", discrete=True))
        for k, node in enumerate(observed):
            out += [Variable(f"buffer{j}_{axis}_{node}", at + 1 + 2 * k + part, "Real", "output", "m",
                             f"sample {j} of the last fmi2DoStep: displacement {axis} of node {node}", discrete=True)
                    for part, axis in enumerate(("x", "y"))]
        if driven:
            out += [Variable(f"buffer{j}_{name}", at + spin + c, "Real", "output", unit,
                             f"sample {j} of the last fmi2DoStep: {what}", discrete=True)
                    for c, (name, unit, what) in enumerate(DRIVE_BUFFER_COLUMNS)]
    return out
