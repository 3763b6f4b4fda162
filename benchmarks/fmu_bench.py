"""The FMU's cost: per internal step (many per fmi2DoStep), fmpy's per-communication-step overhead,
and the numpy reference per step, for 12, 100 and 1,000 elements of Ganguly et al. (2016) Example 2.

Meshes: the 12-element case (4 + 8 elements) and the 4-element case refined 25 and 250 times
(50 + 50 and 500 + 500 elements: ``rotor.refined(k)``), consistent masses, Rayleigh damping
alpha = 4.884 1/s, beta = 1.268e-5 s, an unbalance of 1e-4 kg m at the disc, the speed
ramping at 100 rad/s^2 from 250 rad/s.

- internal step: one fmi2DoStep of H = n h with internal_step = h (n internal steps), the
  median time of the call divided by n;
- fmpy per communication step: the master's loop (fmi2SetReal speed,
  fmi2SetRealInputDerivatives, fmi2DoStep of one internal step, fmi2GetReal of the outputs)
  through fmpy's FMU2Slave, per step, minus one internal step;
- numpy per step: ``rotorsim.transient.simulate`` over the same number of steps, per step;
- agreement and wall time: the 12-element run-up 250 -> 370 rad/s (through the first forward
  critical speed, 309 rad/s) with dt = 1e-4 s, through ``simulate_fmu`` (FMU built inside the
  timing, the compiled library cached per process) and ``simulate``.

    python benchmarks/fmu_bench.py
"""
from __future__ import annotations

import ctypes
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

from rotorsim.assembly import assemble
from rotorsim.excitation import Unbalance
from rotorsim.fmu import build_fmu, simulate_fmu
from rotorsim.fmu import variables as v
from rotorsim.fmu.slave import RotorSlave, output_vrs_of
from rotorsim.io import load_rotor
from rotorsim.model import Damping
from rotorsim.profiles import SpeedProfile
from rotorsim.transient import simulate

CASES = Path(__file__).resolve().parents[1] / "verification" / "cases"
MESHES = ((12, "ganguly2016-ex2-m12.toml", 1), (100, "ganguly2016-ex2-m4.toml", 25),
          (1000, "ganguly2016-ex2-m4.toml", 250))
DAMPING = Damping(alpha=4.884, beta=1.268e-5)
H, SPEED0, SLOPE, REPEATS = 1e-5, 250.0, 100.0, 5


def model_of(case: str, factor: int):
    return assemble(load_rotor(CASES / case).refined(factor).with_damping(DAMPING))


def internal_step_us(slave: RotorSlave, steps: int) -> float:
    """Median µs per internal step over REPEATS fmi2DoStep calls of ``steps`` internal steps each."""
    times, t = [], 0.0
    with slave.checked():
        for _ in range(REPEATS):
            slave.set_speed(SPEED0 + SLOPE * t, SLOPE)
            start = time.perf_counter()
            slave.step(t, steps * H)
            times.append(time.perf_counter() - start)
            t += steps * H
    return statistics.median(times) / steps * 1e6


def communication_step_us(slave: RotorSlave, steps: int) -> float:
    """Median µs per communication step of the master's loop, one internal step each."""
    read = slave.reader([v.ANGLE] + output_vrs_of(slave.description, [4]))
    times = []
    with slave.checked():
        start_time = _time(slave)
        for r in range(REPEATS):
            base = start_time + r * steps * H
            start = time.perf_counter()
            for k in range(steps):
                t = base + k * H
                slave.set_speed(SPEED0 + SLOPE * t, SLOPE)
                slave.step(t, H)
                read.read()
            times.append(time.perf_counter() - start)
    return statistics.median(times) / steps * 1e6


def _time(slave: RotorSlave) -> float:
    """The FMU's current time (fmi2GetRealStatus, fmi2LastSuccessfulTime)."""
    value = ctypes.c_double()
    slave.fmu.fmi2GetRealStatus(slave.fmu.component, 2, ctypes.byref(value))
    return value.value


def numpy_step_us(model, steps: int) -> float:
    profile = SpeedProfile.ramp(SPEED0, SPEED0 + SLOPE * steps * H, rate=SLOPE)
    times = []
    for _ in range(3):
        start = time.perf_counter()
        simulate(model, profile, [Unbalance(at=0.2, me=1e-4)], H)
        times.append(time.perf_counter() - start)
    return statistics.median(times) / steps * 1e6


def bench(elements: int, case: str, factor: int, tmp: Path) -> dict:
    model = model_of(case, factor)
    assert model.rotor.n_elements == elements
    fmu = build_fmu(model, tmp / f"m{elements}.fmu", [Unbalance(at=0.2, me=1e-4)], observe=[4], internal_step=H)
    internal_steps = max(2000, 2_000_000 // elements)
    with RotorSlave(fmu) as slave:
        slave.initialize(0.0, None, SPEED0, SLOPE)
        inner = internal_step_us(slave, internal_steps)
        per_comm = communication_step_us(slave, 2000)
    return {"elements": elements, "dof": model.n_dof, "internal": inner, "comm": per_comm,
            "overhead": per_comm - inner, "numpy": numpy_step_us(model, 2000 if elements < 1000 else 500)}


def agreement() -> str:
    model = model_of("ganguly2016-ex2-m12.toml", 1)
    profile, unbalance = SpeedProfile.ramp(250.0, 370.0, rate=100.0), [Unbalance(at=0.2, me=1e-4)]
    start = time.perf_counter()
    fmu = simulate_fmu(model, profile, unbalance, 1e-4)
    middle = time.perf_counter()
    ref = simulate(model, profile, unbalance, 1e-4)
    end = time.perf_counter()
    diff = np.abs(fmu.z - ref.z).max() / np.abs(ref.z).max()
    return (f"12-element run-up, {len(ref.t) - 1} steps of 1e-4 s: max |z_fmu - z_numpy| / max |z| = {diff:.1e}; "
            f"simulate_fmu {middle - start:.2f} s (build included), simulate {end - middle:.2f} s")


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        rows = [bench(n, case, k, Path(tmp)) for n, case, k in MESHES]
    print("FMU (C, Newmark, banded LU) vs numpy reference, µs per step (median)")
    print(f"{'elements':>8} {'DOF':>5} {'FMU internal':>13} {'fmpy comm step':>15} {'fmpy overhead':>14} "
          f"{'numpy':>9} {'numpy/FMU':>10}")
    for r in rows:
        print(f"{r['elements']:>8} {r['dof']:>5} {r['internal']:>13.2f} {r['comm']:>15.2f} {r['overhead']:>14.2f} "
              f"{r['numpy']:>9.1f} {r['numpy'] / r['internal']:>10.0f}")
    n = np.array([r["elements"] for r in rows], dtype=float)
    cost = np.array([r["internal"] for r in rows])
    slope = np.polyfit(np.log(n[1:]), np.log(cost[1:]), 1)[0]
    print(f"cost ~ elements^{slope:.2f} between 100 and 1,000 elements (1 = linear); "
          f"aim < 3 µs per internal step for 12 elements: {cost[0]:.2f} µs")
    print(agreement())


if __name__ == "__main__":
    main()
