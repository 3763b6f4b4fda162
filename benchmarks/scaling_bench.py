"""Fixed-ratio whirl speeds on fine meshes: cost against element count, memory of the largest.

Example 2's geometry (600 mm pinned-pinned 15 mm shaft, disc at 200 mm) meshed with 100 to
10,000 consistent elements; for each mesh the lowest 10 whirl speeds and mode shapes at 100
ratios n in [-5, 5] (``whirl_speeds``: assembly, K^-1 preparation and the sweep all inside the
timing), median of REPEATS runs.  Prints the table, the growth exponent of the time in the
element count (least squares on log-log), the memory peak of the largest case (tracemalloc:
Python and numpy allocations) and the process's maximum resident set, and the forward
critical speed of every mesh as a check that fine meshes still converge.

    python benchmarks/scaling_bench.py
"""
from __future__ import annotations

import os

# One BLAS thread unless the environment says otherwise (set before numpy loads): every solve here
# is a run of small LAPACK/BLAS calls, which OpenBLAS threads slow down, by up to 10x on a
# 2-core machine that is running anything else.  Every column of a table shares the setting.
for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

import resource
import statistics
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

from rotorsim.assembly import assemble
from rotorsim.eigen import RatioSolver, whirl_speeds
from rotorsim.model import Disc, Material, Rotor, Section, Support

sys.path.insert(0, str(Path(__file__).resolve().parent))
from campbell_bench import machine  # noqa: E402

ELEMENTS = (100, 1_000, 2_000, 5_000, 10_000)
MODES, REPEATS = 10, 5
RATIOS = np.linspace(-5.0, 5.0, 100)


def example2_geometry(elements: int) -> Rotor:
    steel = Material(2.0e11, 7810.0)
    short = round(elements / 3)
    return Rotor(f"Example 2 geometry, {elements} elements",
                 (Section(0.2, short, steel, diameter=0.015), Section(0.4, elements - short, steel, diameter=0.015)),
                 supports=(Support(0.0), Support(0.6)), discs=(Disc(0.2, 1.0, 0.005, 0.01),))


def run(rotor: Rotor):
    return whirl_speeds(assemble(rotor), RATIOS, MODES)


def median_seconds(rotor: Rotor) -> tuple[float, list]:
    result, times = run(rotor), []
    for _ in range(REPEATS):
        start = time.perf_counter()
        result = run(rotor)
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def main() -> None:
    print(f"whirl speeds: {MODES} modes x {len(RATIOS)} ratios in [{RATIOS[0]:g}, {RATIOS[-1]:g}], "
          f"Example 2 geometry, consistent; median of {REPEATS} runs")
    print(f"machine: {machine()}")
    print(f"{'elements':>9} {'DOF':>7} {'path':>7} {'total s':>9} {'ms/ratio':>9} {'forward critical 1, 2 (rad/s)':>32}")
    sizes, seconds = [], []
    for elements in ELEMENTS:
        rotor = example2_geometry(elements)
        model = assemble(rotor)
        t, result = median_seconds(rotor)
        crit = RatioSolver(model).solve(1.0, 2).speeds
        path = "dense" if RatioSolver(model).dense else "sparse"
        sizes.append(elements)
        seconds.append(t)
        print(f"{elements:>9} {model.n_dof:>7} {path:>7} {t:>9.3f} {1e3 * t / len(RATIOS):>9.2f} "
              f"{crit[0]:>15.6f} {crit[1]:>15.5f}")
    sparse = [i for i, e in enumerate(sizes) if e >= 1_000]
    slope_all = np.polyfit(np.log(sizes), np.log(seconds), 1)[0]
    slope = np.polyfit(np.log(np.take(sizes, sparse)), np.log(np.take(seconds, sparse)), 1)[0]
    print(f"growth exponent (time ~ elements^p): p = {slope:.2f} over 1,000-10,000 elements "
          f"(sparse path), {slope_all:.2f} over 100-10,000 (1 = linear)")
    rotor = example2_geometry(ELEMENTS[-1])
    tracemalloc.start()
    result = run(rotor)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    shapes = sum(w.shapes.nbytes for w in result)
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024   # kB on Linux
    print(f"memory, {ELEMENTS[-1]:,} elements: tracemalloc peak {peak / 2**20:.1f} MiB, of which "
          f"{shapes / 2**20:.1f} MiB are the returned mode shapes; process max RSS {rss:.0f} MiB "
          f"(interpreter, numpy, scipy included)")


if __name__ == "__main__":
    main()
