"""A run-up result in a recording: its time series (every sample), its decimated geometry.

Under ``runs/<name>``:

- ``speed``: spin speed (rad/s), every sample (Scalars, sent as columns);
- ``angle``: the run's exact spin angle (rad), every sample (order tracking
  needs it; it is not integrated from the speed again);
- ``node<i>/amplitude``, ``node<i>/x``, ``node<i>/y``: |z|, x, y (m) of each
  observed node, every sample;
- ``node<i>/orbit/points``: the orbit (m), every ``stride``-th sample (about
  :data:`ORBIT_POINTS_PER_TURN` points per whirl turn, at most
  :data:`MAX_ORBIT_POINTS`); ``node<i>/orbit`` scales it to mm with y up;
- ``shape/line``: the whole shaft (s, x, y in m) at the result's snapshots,
  ``shape/discs`` the discs on it; ``shape`` magnifies the deflection so the
  largest is :data:`SHAPE_MAGNIFY` of the shaft length;
- ``info``: static facts (label, nodes, dt, steps, peaks as the run found them, and
  ``partial``: true for the samples of a run stopped by Ctrl-C, up to where it stopped).

Series carry both timelines (``time`` and the spin speed).
"""
from __future__ import annotations

import math

import numpy as np
import rerun as rr

from ..model import Rotor
from ..simulation import RunupResult
from .names import RUNS
from .writer import RunEntry, RunLog, time_columns

ORBIT_POINTS_PER_TURN = 60
MAX_ORBIT_POINTS = 20_000
SHAPE_MAGNIFY = 0.2
ORBIT_COLOUR = (31, 119, 180)
SHAPE_COLOUR = (255, 127, 14)


def orbit_stride(result: RunupResult, ratio: float = 1.0) -> int:
    """Every how many samples an orbit point is kept (see the module docstring)."""
    top = float(np.max(np.abs(result.speed))) / abs(ratio)
    per_turn = 2 * math.pi / (top * result.interval) if top > 0 else math.inf
    stride = max(1, int(per_turn // ORBIT_POINTS_PER_TURN)) if math.isfinite(per_turn) else 1
    return max(stride, math.ceil(len(result.t) / MAX_ORBIT_POINTS))


def shaft_positions(rotor: Rotor, nodes: int) -> np.ndarray:
    """Axial positions of ``nodes`` nodes: the rotor's own, or those of its every element split evenly."""
    base = rotor.node_positions
    if (nodes - 1) % (len(base) - 1):
        raise ValueError(f"a shape of {nodes} nodes does not refine rotor '{rotor.name}' of {len(base)} nodes")
    return np.interp(np.linspace(0, len(base) - 1, nodes), np.arange(len(base)), base)


def series(rec: rr.RecordingStream, path: str, index, values, name: str) -> None:
    """A named line series at ``path``: ``values`` at the sample ``index`` columns (:func:`time_columns`)."""
    rec.log(path, rr.SeriesLines(names=name), static=True)
    rec.send_columns(path, indexes=index, columns=rr.Scalars.columns(scalars=np.asarray(values, dtype=float)))


def _orbit(rec: rr.RecordingStream, base: str, result: RunupResult, z: np.ndarray, stride: int) -> None:
    rec.log(f"{base}/orbit", rr.Transform3D(scale=[1e3, -1e3, 1.0]), static=True)
    reach = 1.1 * float(np.max(np.abs(z))) or 1e-6
    rec.log(f"{base}/orbit/axes", rr.LineStrips2D([[[-reach, 0], [reach, 0]], [[0, -reach], [0, reach]]],
                                                  colors=[(120, 120, 120)], radii=rr.Radius.ui_points(0.75)),
            static=True)
    rec.log(f"{base}/orbit/axes/ends", rr.Points2D([[reach, 0], [0, reach]], show_labels=True,
                                                   labels=[f"x {reach * 1e3:.3g} mm", f"y {reach * 1e3:.3g} mm"],
                                                   colors=[(120, 120, 120)], radii=rr.Radius.ui_points(2.0)),
            static=True)
    keep = slice(None, None, stride)
    rec.send_columns(f"{base}/orbit/points", indexes=time_columns(result.t[keep], result.speed[keep]),
                     columns=rr.Points2D.columns(positions=np.column_stack([z.real, z.imag])[keep]))
    rec.log(f"{base}/orbit/points", rr.Points2D.from_fields(colors=[ORBIT_COLOUR], radii=rr.Radius.ui_points(2.0)),
            static=True)


def _shape(rec: rr.RecordingStream, path: str, result: RunupResult, rotor: Rotor) -> float:
    """Log the snapshots; returns the magnification."""
    s = shaft_positions(rotor, result.shapes.shape[1])
    largest = float(np.max(np.abs(result.shapes))) if result.shapes.size else 0.0
    magnify = SHAPE_MAGNIFY * rotor.length / largest if largest > 0 else 1.0
    rec.log(f"{path}/shape", rr.Transform3D(scale=[1.0, magnify, magnify]), static=True)
    speed = np.interp(result.shapes_t, result.t, result.speed)
    strips = [np.column_stack([s, z.real, z.imag]) for z in result.shapes]
    index = time_columns(result.shapes_t, speed)
    rec.send_columns(f"{path}/shape/line", indexes=index,
                     columns=rr.LineStrips3D.columns(strips=strips).partition([1] * len(strips)))
    rec.log(f"{path}/shape/line", rr.LineStrips3D.from_fields(colors=[SHAPE_COLOUR], radii=rr.Radius.ui_points(2.5),
                                                              labels=[f"deflection x{magnify:.3g}"]), static=True)
    if rotor.discs:
        at = np.array([d.at for d in rotor.discs])
        pts = [np.column_stack([at, np.interp(at, s, z.real), np.interp(at, s, z.imag)]) for z in result.shapes]
        rec.send_columns(f"{path}/shape/discs", indexes=index,
                         columns=rr.Points3D.columns(positions=np.concatenate(pts)).partition([len(at)] * len(pts)))
        rec.log(f"{path}/shape/discs", rr.Points3D.from_fields(colors=[SHAPE_COLOUR], radii=rr.Radius.ui_points(6.0)),
                static=True)
    return magnify


def log_runup(log: RunLog, name: str, label: str, result: RunupResult, rotor: Rotor, ratio: float = 1.0) -> RunEntry:
    """Log ``result`` as ``runs/<name>`` (see the module docstring) with a peak event per node."""
    rec, path = log.rec, f"{RUNS}/{name}"
    index = time_columns(result.t, result.speed)
    series(rec, f"{path}/speed", index, result.speed, f"spin speed, {label}")
    series(rec, f"{path}/angle", index, result.angle, f"spin angle, {label}")
    stride = orbit_stride(result, ratio)
    nodes, peaks = [], []
    for node, position in zip(result.nodes.tolist(), result.positions.tolist(), strict=False):
        base = f"{path}/node{node}"
        z = result.z[:, result.column(node)]
        series(rec, f"{base}/amplitude", index, np.abs(z), f"|z| node {node}, {label}")
        series(rec, f"{base}/x", index, z.real, f"x node {node}, {label}")
        series(rec, f"{base}/y", index, z.imag, f"y node {node}, {label}")
        _orbit(rec, base, result, z, stride)
        t_pk, w_pk, a_pk = result.peak(node)
        peaks.append(w_pk)
        log.event(f"{label}: peak |z| = {a_pk * 1e3:.4g} mm at node {node} ({position:g} m), "
                  f"spin speed {w_pk:.2f} rad/s", time=t_pk, speed=w_pk)
        nodes.append(base)
    magnify = _shape(rec, path, result, rotor) if len(result.shapes_t) else 0.0
    rec.log(f"{path}/info", rr.AnyValues(
        label=label, rotor=result.rotor, scheme=result.scheme, ratio=float(ratio), dt=result.dt,
        samples=len(result.t), nodes=result.nodes.astype(np.int64), positions=result.positions.astype(float),
        peak_speeds=np.array(peaks, dtype=float), orbit_stride=stride, snapshots=len(result.shapes_t),
        shape_magnification=magnify, partial=bool(result.partial)), static=True)
    mean_speed = float(np.mean(np.abs(result.speed))) / abs(ratio)
    entry = RunEntry(path, label, tuple(nodes), 1.25 * 2 * math.pi / mean_speed if mean_speed > 0 else 0.1)
    log.layout.runs.append(entry)
    log.latest = max(log.latest, float(result.t[-1]))
    rec.flush(timeout_sec=0.0)
    return entry

