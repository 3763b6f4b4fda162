"""A torque-driven run-up (rotorsim.drive) against a prescribed-speed one, timed in the same run.

Per rotor (the worked example's sommerfeld-rotor.toml, 8 elements; stiff-amb.toml, 18 elements on two
AMBs): the strong DC motor of sommerfeld-strong.drive.toml for 2 s from rest, and the prescribed ramp over
the same speeds, the same step and the same samples (every 10th step), in the numpy engine and in the
FMU engine (the torque-driven FMU against the prescribed-speed FMU, both with their output buffers).  Issue 26
asks for at most 1.5x; each ratio printed is the median of 5 runs each.

    python benchmarks/drive_bench.py                    (set OPENBLAS_NUM_THREADS=1 to compare)
"""
from __future__ import annotations

import os
import statistics
import time
from pathlib import Path

from rotorsim.assembly import assemble
from rotorsim.drive.engine import DrivenEngine, DrivenRequest
from rotorsim.drive.files import load_drive
from rotorsim.excitation import Unbalance
from rotorsim.fmu.master import FMUEngine
from rotorsim.io import load_rotor
from rotorsim.profiles import SpeedProfile
from rotorsim.simulation import RunRequest
from rotorsim.timestep import default_dt
from rotorsim.transient import NumpyEngine

CASES = Path(__file__).parents[1] / "verification" / "cases"
DURATION, REPEAT = 2.0, 5


def _median(run, request) -> float:
    times = []
    for _ in range(REPEAT):
        t = time.perf_counter()
        run(request)
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def main() -> None:
    drive = load_drive(CASES / "sommerfeld-strong.drive.toml")
    print(f"load average {os.getloadavg()[0]:.1f}, OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS')}")
    for name, at in (("sommerfeld-rotor.toml", 0.5), ("stiff-amb.toml", 0.2)):
        model = assemble(load_rotor(CASES / name))
        unb = [Unbalance(at, 1e-3)]
        dt = default_dt(model, drive.curve.top_speed())
        driven = DrivenRequest.of(model, drive, unb, DURATION, dt, sample_every=10)
        result = DrivenEngine().run(driven)
        top = float(result.run.speed[-1])
        ramp = RunRequest.of(model, SpeedProfile.ramp(0.0, top, duration=DURATION), unb, dt, sample_every=10)
        steps = round(DURATION / dt)
        print(f"{name}: {model.n_dof} complex DOF, {steps} steps of {dt:.3g} s, 0 -> {top:.1f} rad/s")
        with FMUEngine() as fmu:
            fmu.run_driven(driven)
            fmu.run(ramp)                                   # the FMUs built and loaded before timing
            pairs = (("numpy", _median(DrivenEngine().run, driven), _median(NumpyEngine().run, ramp)),
                     ("fmu", _median(fmu.run_driven, driven), _median(fmu.run, ramp)))
        for engine, wall_driven, wall_ramp in pairs:
            print(f"  {engine}: torque-driven {wall_driven:.3f} s, prescribed {wall_ramp:.3f} s: ratio "
                  f"{wall_driven / wall_ramp:.2f} (target <= 1.5); {1e6 * wall_driven / steps:.1f} vs "
                  f"{1e6 * wall_ramp / steps:.1f} us per step")


if __name__ == "__main__":
    main()
