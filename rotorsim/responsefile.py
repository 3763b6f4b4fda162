"""Run-up responses as files: CSV (one row per step) or NumPy .npz, written atomically.

CSV columns: ``t`` (s), ``speed`` (rad/s), ``angle`` (rad), then ``x_<i>``,
``y_<i>`` (m) for every observed node i, with a header line naming the
rotor and the nodes' axial positions; a torque-driven run adds ``motor_torque`` (N m),
``supply`` (fraction), ``accel`` (rad/s^2) and ``unbalance_torque`` (N m).  The .npz holds the same arrays and
``partial``.  A run stopped by Ctrl-C (:class:`~rotorsim.simulation.RunInterrupted`)
is written with the samples it computed, marked partial: ``partial`` true, and
in the CSV a header line ``partial: run interrupted after t = <t> s (<n>
samples)`` before the column names.  A file is complete or absent: it is
written beside its target and renamed into place.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .atomicfile import atomic_write
from .simulation import RunupResult


def write_response(result: RunupResult, path: str | Path, extra: dict[str, np.ndarray] | None = None) -> Path:
    """Write ``result`` to ``path`` (.csv or .npz); ``extra``: more per-sample columns (a torque-driven run's
    motor torque, ...), after the displacements."""
    path = Path(path)
    extra = {k: np.asarray(v, dtype=float)[:len(result.t)] for k, v in (extra or {}).items()}
    if path.suffix == ".npz":
        arrays: dict[str, object] = {"t": result.t, "speed": result.speed, "angle": result.angle,
                                     "nodes": result.nodes, "positions": result.positions, "z": result.z,
                                     "rotor": result.rotor, "scheme": result.scheme, "partial": bool(result.partial),
                                     **extra}
        return atomic_write(path, lambda fh: np.savez(fh, **arrays))  # type: ignore[arg-type]
    names = ["t", "speed", "angle"] + [f"{c}_{n}" for n in result.nodes for c in "xy"] + list(extra)
    cols = [result.t, result.speed, result.angle]
    for j in range(len(result.nodes)):
        cols += [result.z[:, j].real, result.z[:, j].imag]
    cols += list(extra.values())
    where = ", ".join(f"node {n} at {p:g} m" for n, p in zip(result.nodes, result.positions, strict=False))
    partial = (f"partial: run interrupted after t = {result.t[-1]:.10g} s ({len(result.t)} samples)\n"
               if result.partial else "")
    header = f"{result.rotor} ({result.scheme}); {where}\n{partial}" + ",".join(names)
    return atomic_write(path, lambda fh: np.savetxt(fh, np.column_stack(cols), delimiter=",", header=header,
                                               fmt="%.10g"))
