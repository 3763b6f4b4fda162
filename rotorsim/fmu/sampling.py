"""How the fmpy master reads a run's samples from a rotor FMU, with or without its output buffer.

A run's communication points are the request's (:mod:`rotorsim.simulation`); its samples are read at the
points that are samples.  With the FMU's output buffer (``c/model_buffer.c``) one fmi2DoStep spans up to B
samples and stops at each inside, the same internal steps as one communication step a sample, and one
fmi2GetReal reads the block (:func:`blocks`); without one every sample is a step and a read.  The
prescribed-speed run (:func:`rotorsim.fmu.master.run_on`) and the torque-driven one
(:func:`rotorsim.fmu.driven.run_driven_on`) read their samples here.
"""
from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..simulation import Progress, RunRequest, progress_stride
from . import variables as v
from .slave import RotorSlave, output_vrs_of


def blocks(is_sample: np.ndarray, slope: np.ndarray, rows: int, ends=()) -> list[tuple[int, int]]:
    """The communication steps (a, b) of a run over communication points 0 .. S, each from point a to b.

    A step holds at most ``rows`` samples (points a+1 .. b, all samples); one that ends at a point
    that is no sample (a breakpoint off the sample grid) goes there alone from the point before it,
    so the FMU's internal steps are those of single steps (``c/model_buffer.c``); steps also end where
    the slope changes (the master sets it there) and at ``ends`` (snapshots, progress reports).

    >>> blocks(np.array([1, 1, 1, 0, 1, 1, 1, 1], bool), np.r_[np.zeros(3), np.ones(4)], 2)
    [(0, 2), (2, 3), (3, 5), (5, 7)]
    """
    steps = len(is_sample) - 1
    off_grid = np.flatnonzero(~is_sample[1:]) + 1
    changes = np.flatnonzero(slope[1:] != slope[:-1]) + 1
    forced = np.union1d(np.concatenate([off_grid - 1, off_grid, changes, np.asarray(list(ends), dtype=int)]),
                        [steps])
    out, a = [], 0
    for end in forced[forced > 0].tolist():
        while a < end:
            b = min(end, a + rows)
            out.append((a, b))
            a = b
    return out


class SampledRun:
    """The samples of one run of ``request`` on ``slave``: each row the angle, the observed nodes' x, y and then
    the values of ``extra`` (value references; a torque-driven FMU's spin columns, which its buffered rows end
    with), and the whole-shaft snapshots the request asks for."""

    def __init__(self, slave: RotorSlave, request: RunRequest, extra=()):
        self.slave, self.request = slave, request
        self.t = request.communication_points()
        self.samples = request.sample_times()
        self.is_sample = np.isin(self.t, self.samples)
        self.read = slave.reader([v.ANGLE] + output_vrs_of(slave.description, request.nodes) + list(extra))
        self.width = len(self.read.array)
        self.raw = np.zeros((len(self.samples), self.width))
        self.shape_read = slave.reader(output_vrs_of(slave.description, range(request.model.rotor.n_nodes))) \
            if request.snapshots else None
        self.snap_at = request.snapshot_samples()
        self.shapes_t: list[float] = []
        self.shapes: list[np.ndarray] = []
        self.rows = slave.buffer
        self.block = slave.reader(slave.buffer_vrs(request.nodes, self.rows)) if self.rows else None
        self.count = 0        # samples read

    def integers(self, values: dict) -> dict:
        """The run's Integer parameters ``values`` with the buffer's ``sample_every`` when the FMU has one."""
        return values | ({v.SAMPLE_EVERY: self.request.sample_every} if self.rows else {})

    def _snapshot(self, time: float) -> None:
        out = self.shape_read.read()          # type: ignore[union-attr]  # only with snapshots
        self.shapes_t.append(time)
        self.shapes.append(out[0::2] + 1j * out[1::2])

    def run(self, slope: np.ndarray, progress: Progress | None = None,
            before_step: Callable[[int], None] | None = None) -> None:
        """Step the initialized FMU over the run (blocks ending where ``slope`` changes; ``before_step(a)`` before
        the step from point a) and read its samples, then terminate it.  A KeyboardInterrupt leaves the samples
        read so far in ``raw[:count]``."""
        slave, times, sampled = self.slave, self.t.tolist(), self.is_sample.tolist()
        steps = len(times) - 1
        every = progress_stride(steps)
        sample_point = np.flatnonzero(self.is_sample)
        ends = [int(sample_point[n]) for n in self.snap_at] + (list(range(every, steps + 1, every)) if progress else [])
        with slave.checked():
            self.raw[0] = self.read.read()
            if self.shape_read is not None and 0 in self.snap_at:
                self._snapshot(times[0])
            self.count = 1
            for a, b in blocks(self.is_sample, slope, max(self.rows, 1), ends):
                if before_step is not None:
                    before_step(a)
                slave.step(times[a], times[b] - times[a])
                if sampled[b]:
                    k = b - a
                    self.raw[self.count:self.count + k] = (self.block.read_rows(k, self.width)
                                                           if self.block is not None else self.read.read())
                    self.count += k
                    if self.shape_read is not None and self.count - 1 in self.snap_at:
                        self._snapshot(times[b])
                if progress is not None and b % every == 0:
                    progress(b, steps)
            slave.fmu.terminate()

    def z(self) -> np.ndarray:
        """The observed nodes' z at the samples."""
        end = 1 + 2 * len(self.request.nodes)
        return self.raw[:, 1:end:2] + 1j * self.raw[:, 2:end:2]

    def kept_shapes(self) -> tuple[list[float], list[np.ndarray]]:
        kept = min(len(self.shapes), len(self.shapes_t))
        return self.shapes_t[:kept], self.shapes[:kept]
