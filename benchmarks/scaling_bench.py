"""Fixed-ratio whirl speeds on fine meshes: the reduced-basis sweep against element count and threads.

Example 2's geometry (600 mm pinned-pinned 15 mm shaft, disc at 200 mm) meshed with 100 to
10,000 consistent elements; for each mesh the lowest 10 whirl speeds at 100 ratios n in
[-5, 5], in one process, median of REPEATS runs, assembly and K^-1 preparation inside the
timing:

- ``speeds``: ``RatioSolver(assemble(rotor)).speeds(ratios, 10)`` (the reduced basis on the
  sparse path, every speed residual-checked), in the default BLAS environment; and the median
  ratio of THREAD_PAIRS interleaved pairs default / BLAS held to one thread (threadpoolctl)
  around the whole call (``campbell_bench.thread_ratio``): issue 14 asks at most 1.10;
- ``shapes``: ``whirl_speeds`` (speeds and the 10 mode shapes of every ratio);
- ``direct``: the per-ratio ARPACK solve the reduced basis replaces (``RatioSolver.solve`` at
  every ratio), for the meshes up to DIRECT_UP_TO elements, and the largest relative
  difference between the two paths.

Then the whole-process figure: a fresh ``python -c`` that imports rotorsim, assembles the
10,000-element rotor and sweeps its 100 ratios (interpreter start-up included), median of
PROCESS_REPEATS, wall and CPU (issue 14: under 1.5 s).  The header states versions, BLAS
library and threads, and the load average.

    python benchmarks/scaling_bench.py
"""
from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from rotorsim.assembly import assemble
from rotorsim.eigen import RatioSolver, whirl_speeds
from rotorsim.model import Disc, Material, Rotor, Section, Support

sys.path.insert(0, str(Path(__file__).resolve().parent))
from campbell_bench import machine, median_time, thread_ratio  # noqa: E402

ELEMENTS = (100, 1_000, 2_000, 5_000, 10_000)
DIRECT_UP_TO = 2_000
MODES, REPEATS, PROCESS_REPEATS, THREAD_PAIRS = 10, 3, 5, 5
RATIOS = np.linspace(-5.0, 5.0, 100)
ROOT = Path(__file__).resolve().parents[1]
WHOLE = f"""
import numpy as np
from rotorsim.assembly import assemble
from rotorsim.eigen import RatioSolver
from rotorsim.model import Disc, Material, Rotor, Section, Support
steel = Material(2.0e11, 7810.0)
short = round({ELEMENTS[-1]} / 3)
rotor = Rotor("Example 2 geometry", (Section(0.2, short, steel, diameter=0.015),
              Section(0.4, {ELEMENTS[-1]} - short, steel, diameter=0.015)),
              supports=(Support(0.0), Support(0.6)), discs=(Disc(0.2, 1.0, 0.005, 0.01),))
RatioSolver(assemble(rotor)).speeds(np.linspace(-5, 5, 100), {MODES})
"""


def example2_geometry(elements: int) -> Rotor:
    steel = Material(2.0e11, 7810.0)
    short = round(elements / 3)
    return Rotor(f"Example 2 geometry, {elements} elements",
                 (Section(0.2, short, steel, diameter=0.015), Section(0.4, elements - short, steel, diameter=0.015)),
                 supports=(Support(0.0), Support(0.6)), discs=(Disc(0.2, 1.0, 0.005, 0.01),))


def median_seconds(run, repeats: int = REPEATS):
    """(median wall s, last result) of ``repeats`` calls after a warm-up (``campbell_bench.median_time``)."""
    (wall, _), result = median_time(run, repeats)
    return float(wall), result


def speeds(rotor: Rotor) -> np.ndarray:
    return RatioSolver(assemble(rotor)).speeds(RATIOS, MODES)


def direct(rotor: Rotor) -> np.ndarray:
    solver = RatioSolver(assemble(rotor))
    return np.array([solver.solve(n, MODES).speeds for n in RATIOS])


def whole_process() -> tuple[float, float]:
    """Median wall and CPU seconds of a fresh interpreter running the largest sweep."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    wall, cpu = [], []
    for _ in range(PROCESS_REPEATS):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        subprocess.run([sys.executable, "-c", WHOLE], env=env, check=True, cwd=ROOT)
        wall.append(time.perf_counter() - start)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu.append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
    return statistics.median(wall), statistics.median(cpu)


def main() -> None:
    print(f"whirl speeds: {MODES} modes x {len(RATIOS)} ratios in [{RATIOS[0]:g}, {RATIOS[-1]:g}], "
          f"Example 2 geometry, consistent; median of {REPEATS} runs")
    print(f"machine: {machine()}")
    print(f"{'elements':>9} {'DOF':>7} {'speeds s':>9} {'1 thread s':>10} {'default/1 (pairs)':>17} {'shapes s':>9} "
          f"{'direct s':>9} {'direct/speeds':>13} {'max rel diff':>12}")
    for elements in ELEMENTS:
        rotor = example2_geometry(elements)
        t, got = median_seconds(lambda r=rotor: speeds(r))
        _, t_one, ratio = thread_ratio(lambda r=rotor: speeds(r), THREAD_PAIRS)
        t_shapes, _ = median_seconds(lambda r=rotor: whirl_speeds(assemble(r), RATIOS, MODES), 1)
        row = f"{elements:>9} {2 * elements:>7} {t:>9.3f} {t_one:>10.3f} {ratio:>17.2f} {t_shapes:>9.3f}"
        if elements <= DIRECT_UP_TO:
            t_direct, ref = median_seconds(lambda r=rotor: direct(r), 1)
            row += f" {t_direct:>9.3f} {t_direct / t:>13.1f} {np.max(np.abs(got / ref - 1)):>12.1e}"
        print(row)
    wall, cpu = whole_process()
    print(f"whole process, {ELEMENTS[-1]:,} elements, {len(RATIOS)} ratios, {MODES} modes (start-up, imports, "
          f"assembly, sweep): {wall:.2f} s wall, {cpu:.2f} s CPU (median of {PROCESS_REPEATS}; issue 14: < 1.5 s)")


if __name__ == "__main__":
    main()
