"""End to end against ROSS 3.1 (issue 14 item 5): responses sampled at every step.

One process, each figure the median of REPEATS runs, Ganguly et al. (2016) Example 2 damped
(12 elements, Rayleigh damping), an unbalance of 1e-4 kg m at the disc, step H = 1e-5 s,
STEPS steps from rest:

- constant speed SPEED0 and a run-up from SPEED0 at SLOPE rad/s^2;
- rotorsim: ``engine.run(RunRequest.of(model, profile, [Unbalance], dt=H, sample_every=1))``,
  the whole call (every internal step returned), for the FMU engine (one engine reused, so its
  FMU is built once, in the untimed warm-up) with its output buffer (``FMUEngine()``: one
  fmi2DoStep and one fmi2GetReal per 64 samples, ``rotorsim/fmu/c/model_buffer.c``) and without
  (``FMUEngine(buffer=0)``: one of each per sample), and the numpy engine;
- ROSS: ``run_time_response(speed, F, t, method="newmark", C=C)``, the whole call (the rotor,
  the force table and C built before it; ``timeint_bench.ross_run``);
- the ratio ROSS / rotorsim per step (issue 14: >= 20 for the FMU; "ROSS/FMU" is the buffered
  engine's, "ROSS/FMU1" the per-sample one's).

rotorsim is timed first, ROSS after it is imported: importing ROSS slows the Python-level
loops that run after it in the process (measured: the FMU engine from ~9 to 11-27 us a step).

The damped modes against ROSS's ``run_modal`` are ``benchmarks/modal_bench.py``'s (a bearing rotor).

    python benchmarks/endtoend_bench.py
"""
from __future__ import annotations

import statistics
import sys
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

sys.path.insert(0, str(Path(__file__).resolve().parent))
from campbell_bench import import_ross, machine, median_wall  # noqa: E402
from timeint_bench import AT, DAMPED, ME, ross_run  # noqa: E402

from rotorsim.assembly import assemble  # noqa: E402
from rotorsim.excitation import Unbalance  # noqa: E402
from rotorsim.fmu.master import FMUEngine  # noqa: E402
from rotorsim.io import load_rotor  # noqa: E402
from rotorsim.profiles import SpeedProfile  # noqa: E402
from rotorsim.simulation import RunRequest  # noqa: E402
from rotorsim.transient import NumpyEngine  # noqa: E402

H, STEPS, SPEED0, SLOPE = 1e-5, 5_000, 250.0, 100.0
REPEATS, ROSS_REPEATS = 5, 3


def profiles() -> dict[str, SpeedProfile]:
    duration = STEPS * H
    return {"constant speed": SpeedProfile.constant(SPEED0, duration),
            "run-up": SpeedProfile.ramp(SPEED0, SPEED0 + SLOPE * duration, rate=SLOPE)}


def rotorsim_us(engine, model, profile: SpeedProfile) -> float:
    request = RunRequest.of(model, profile, [Unbalance(AT, ME)], dt=H, sample_every=1)
    return median_wall(lambda: engine.run(request), REPEATS) / STEPS * 1e6


def ross_us(rs, rotor, damping, profile: SpeedProfile) -> float:
    t = np.arange(STEPS + 1) * H
    speed = profile.speed(t) if profile.accel(0.0) else SPEED0
    wholes = [ross_run(rs, rotor, damping, t, speed)[2] for _ in range(ROSS_REPEATS + 1)][1:]
    return statistics.median(wholes) / STEPS * 1e6


def main() -> None:
    rotor = load_rotor(DAMPED)
    model = assemble(rotor)
    # rotorsim is timed before ROSS is imported: measured here, importing ROSS (numba, plotly, CoolProp,
    # ...) slows every Python-level loop run after it in the process, rotorsim's FMU engine from
    # ~9 to 11-27 us a step.  ROSS is then timed in the same process.
    with FMUEngine() as fmu, FMUEngine(buffer=0) as fmu1, threadpool_limits(limits=1, user_api="blas"):
        ours = {name: (rotorsim_us(fmu, model, profile), rotorsim_us(fmu1, model, profile),
                       rotorsim_us(NumpyEngine(), model, profile))
                for name, profile in profiles().items()}
    rs = import_ross()
    print(f"end to end: {rotor.name}, unbalance {ME} kg m at {AT} m, {STEPS} steps of {H} s, every step "
          f"returned; median of {REPEATS} (ROSS {ROSS_REPEATS}); rotorsim timed before ROSS is imported")
    print(f"machine: {machine('' if isinstance(rs, str) else rs.__version__)}")
    print(f"{'scenario':<16} {'FMU us/step':>12} {'FMU1 us/step':>13} {'numpy us/step':>14} {'ROSS us/step':>13} "
          f"{'ROSS/FMU':>9} {'ROSS/FMU1':>10} {'ROSS/numpy':>11}")
    with threadpool_limits(limits=1, user_api="blas"):
        for name, profile in profiles().items():
            t_fmu, t_fmu1, t_numpy = ours[name]
            t_ross = None if isinstance(rs, str) else ross_us(rs, rotor, rotor.damping, profile)
            ratios = (f"{t_ross:>13.1f} {t_ross / t_fmu:>9.1f} {t_ross / t_fmu1:>10.1f} {t_ross / t_numpy:>11.1f}"
                      if t_ross else f"{'-':>13} {'-':>9} {'-':>10} {'-':>11}")
            print(f"{name:<16} {t_fmu:>12.2f} {t_fmu1:>13.2f} {t_numpy:>14.2f} {ratios}")


if __name__ == "__main__":
    main()
