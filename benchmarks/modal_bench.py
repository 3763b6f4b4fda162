"""Damped modal analysis of a 12-element bearing rotor: ``rotorsim.modal`` at 50 spin speeds, and ROSS.

The rotor is Example 2's shaft (12 consistent elements, one disc) with its pinned ends replaced by
two bearings, once anisotropic and cross-coupled (kxx = 2e6, kyy = 1e6, kxy = -kyx = 1e5 N/m,
cxx = 100, cyy = 50 N s/m: the (z, conj z) system, 26 complex DOF, solved in its real form) and
once isotropic and cross-coupled (the z system alone).  The bearings are the only damping, so
ROSS models the same rotor exactly (shaft elements without shear, with rotary inertia and
gyroscopics).  Each figure is the median of REPEATS runs in this process, from the assembled
model to the modes (4 per speed), with BLAS held to one thread for both tools (their faster
setting on a shared 2-core machine):

- rotorsim ``modal(model, SPEEDS, 4)``: the default, the dense path one speed at a time; the
  reduced basis of ``rotorsim.modal_reduced`` (``reduced=True``, residual-checked on the full
  matrices); and sparse shift-invert;
- ROSS (``ross-rotordynamics>=3.1``, Python >= 3.13; see the README's Performance section) when
  importable: ``run_modal(speed, num_modes=16)`` at each of the 50 speeds on a fresh rotor
  (ROSS caches ``run_modal`` per rotor object; ``campbell_bench.ross_rotor``) built outside the
  timing; its damped frequencies and log decrements at the top speed are compared with
  rotorsim's to show it is the same rotor.

Issue 14 asks the bearing rotor's ``modal`` at 50 speeds to be >= 100x ROSS's ``run_modal``.

    python benchmarks/modal_bench.py
"""
from __future__ import annotations

import sys
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

sys.path.insert(0, str(Path(__file__).resolve().parent))
from campbell_bench import import_ross, machine, median_wall, ross_rotor  # noqa: E402

import rotorsim  # noqa: E402
from rotorsim import modal_reduced  # noqa: E402
from rotorsim.modal import _FirstOrder  # noqa: E402
from rotorsim.model import BearingTable, Rotor, Support  # noqa: E402

REPEATS, ROSS_REPEATS, MODES = 5, 3, 4
SPEEDS = np.linspace(0.0, 3000.0, 50)
CASE = Path(__file__).resolve().parents[1] / "verification" / "cases" / "ganguly2016-ex2-m12.toml"
BEARINGS = {
    "anisotropic, cross-coupled (z, conj z)": BearingTable(kxx=2e6, kyy=1e6, kxy=1e5, kyx=-1e5, cxx=100.0, cyy=50.0),
    "isotropic, cross-coupled (z only)": BearingTable(kxx=1.5e6, kyy=1.5e6, kxy=1e5, kyx=-1e5, cxx=75.0, cyy=75.0),
}


def ross_modal(rs, rotor: Rotor):
    """Median s of run_modal at every speed (a fresh rotor per run), and the last run's top-speed modes."""
    last = []

    def run():
        built = ross_rotor(rs, rotor)
        last[:] = [built.run_modal(s, num_modes=16) for s in SPEEDS]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        seconds = median_wall(run, ROSS_REPEATS)
    return seconds, last[-1]


def eigenvalue_floors(model) -> tuple[tuple[int, float], tuple[int, float]]:
    """(states, median s) of the eigenvalue problems alone, all 50 speeds in one numpy.linalg.eigvals call:
    the dense path's inverse forms A^-1 B, and problems of the reduced path's projected size 2p (its basis
    size at these speeds; random real matrices of that size, whose cost is the QR iteration's, as the
    projected ones')."""
    solver = _FirstOrder(model, doubled_form=not model.is_isotropic, dense=True)
    forms = np.stack([solver.inverse_form(float(w))[0] for w in SPEEDS])
    dense = median_wall(lambda: np.linalg.eigvals(forms), REPEATS)
    states = 2 * modal_reduced.reduced_sweep(solver, SPEEDS, MODES).basis_size
    projected = np.random.default_rng(0).standard_normal((len(SPEEDS), states, states)).astype(forms.dtype)
    return (forms.shape[1], dense), (states, median_wall(lambda: np.linalg.eigvals(projected), REPEATS))


def same_rotor(mine, theirs) -> str:
    """Largest relative differences of the MODES lowest damped frequencies and their log decrements."""
    wd, log_dec = np.asarray(theirs.wd), np.asarray(theirs.log_dec)
    keep = wd > 1e-6
    order = np.argsort(wd[keep])[:MODES]
    f_ross, d_ross = wd[keep][order], log_dec[keep][order]
    f_mine = np.array([m.frequency for m in mine.modes])
    d_mine = np.array([m.log_dec for m in mine.modes])
    return (f"frequency {np.max(np.abs(f_mine / f_ross - 1)):.1e}, "
            f"log dec {np.max(np.abs(d_mine - d_ross) / np.abs(d_ross)):.1e}")


def main() -> None:
    rs = import_ross()
    rotor = rotorsim.load_rotor(CASE)
    print(f"modal: {len(SPEEDS)} speeds 0..{SPEEDS[-1]:.0f} rad/s, {MODES} modes, Example 2's shaft on two "
          f"bearings; median of {REPEATS} (ROSS {ROSS_REPEATS}), BLAS one thread")
    print(f"machine: {machine('' if isinstance(rs, str) else rs.__version__)}")
    print(f"{'bearings':40s} {'DOF':>4s} {'reduced ms':>10s} {'ms/speed':>9s} {'dense ms':>9s} {'sparse ms':>10s} "
          f"{'ROSS ms':>9s} {'red. x':>7s} {'dense x':>8s}  same rotor (top speed, max relative difference)")
    floors = []
    with threadpool_limits(limits=1, user_api="blas"):
        for label, table in BEARINGS.items():
            bearing_rotor = replace(rotor, supports=tuple(Support(s.at, "bearing", bearing=table)
                                                          for s in rotor.supports))
            model = rotorsim.assemble(bearing_rotor)
            reduced = median_wall(lambda m=model: rotorsim.modal(m, SPEEDS, MODES, reduced=True), REPEATS)
            dense = median_wall(lambda m=model: rotorsim.modal(m, SPEEDS, MODES), REPEATS)
            sparse = median_wall(lambda m=model: rotorsim.modal(m, SPEEDS, MODES, dense=False), REPEATS)
            row = (f"{label:40s} {model.n_dof:4d} {1e3 * reduced:10.1f} {1e3 * reduced / len(SPEEDS):9.2f} "
                   f"{1e3 * dense:9.1f} {1e3 * sparse:10.1f}")
            if isinstance(rs, str):
                print(f"{row} {'-':>9s} {'-':>7s} {'-':>8s}  ROSS not importable ({rs})")
                continue
            t_ross, top = ross_modal(rs, bearing_rotor)
            mine = rotorsim.modal(model, SPEEDS, MODES, reduced=True)[-1]   # the reduced path's top speed
            print(f"{row} {1e3 * t_ross:9.0f} {t_ross / reduced:7.1f} {t_ross / dense:8.1f}  "
                  f"{same_rotor(mine, top)}")
            floors.append((label, t_ross, *eigenvalue_floors(model)))
    print("issue 14: the bearing rotor's modal at 50 speeds >= 100x ROSS run_modal")
    if floors:
        print("the eigenvalue calls alone (numpy.linalg.eigvals, all 50 speeds stacked; median of "
              f"{REPEATS}), and ROSS's time over them: about the most either path could reach")
    for label, t_ross, (size, t_dense), (states, t_reduced) in floors:
        print(f"  {label}: dense path, its {size}-state inverse forms: {1e3 * t_dense:.1f} ms, ROSS / that = "
              f"{t_ross / t_dense:.0f}; reduced path, 50 random matrices of its projected size {states}: "
              f"{1e3 * t_reduced:.1f} ms, ROSS / that = {t_ross / t_reduced:.0f}")


if __name__ == "__main__":
    main()
