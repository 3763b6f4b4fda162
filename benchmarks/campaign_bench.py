# ruff: noqa: E402  (the BLAS thread setting must come before numpy loads)
"""Campaign throughput on Dask: variants per second for critical, verify and modal, 1 and 2 workers.

For each analysis the same campaign runs

- as a plain loop written here (build the variant's rotor, analyse it: no campaign machinery);
- through ``rotorsim.campaign.run(campaign)`` without a client (serial, in this process);
- through ``run(campaign, client)`` on a ``LocalCluster`` of 1 and of 2 worker processes (one
  thread each; the cluster is started before the timing, its start-up is reported apart).

Dask's overhead per variant is (cluster of 1 worker - plain loop) / variants; each time is the best
of REPEATS runs.  The campaigns:
critical, a 200-variant stiffness sweep of Example 2 (12 elements, 2 modes); verify, 4 disc
masses of Example 2 with 1 % damping (4 elements, mode 1 forward, numpy engine, the campaign
default); verify-fmu, 20 disc masses of the same rotor on the FMU engine (``engine = "fmu"``);
modal, a 50-variant sweep of kxx of both bearings of Example 2 (12 elements; kyy = 1e6 N/m,
cxx = cyy = 100 N s/m; 2 modes at 0 and 500 rad/s).

    python benchmarks/campaign_bench.py [--only modal] [--serial]   (--serial: no LocalCluster)
"""
from __future__ import annotations

import os

for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

import logging
import time
import tomllib
from pathlib import Path

from campbell_bench import machine

from rotorsim.campaign import campaign_from_dict, run, variant_rotor, variants
from rotorsim.campaign.analyses import CriticalAnalysis, ModalAnalysis
from rotorsim.cli.engines import open_engine
from verification.campaign import verify_analysis

CASES = Path(__file__).resolve().parents[1] / "verification" / "cases"
REPEATS = {"critical": 3, "verify": 1, "verify-fmu": 2, "modal": 3}


def _rotor(case: str, springs: bool, bearings: bool = False) -> dict:
    doc = tomllib.loads((CASES / case).read_text())
    if springs:
        doc["support"] = [{"at": s["at"], "type": "spring", "k": 1e6} for s in doc["support"]]
    if bearings:
        doc["support"] = [{"at": s["at"], "type": "bearing", "kxx": 1e6, "kyy": 1e6, "cxx": 100.0, "cyy": 100.0}
                          for s in doc["support"]]
    return doc


def campaigns():
    """(name, campaign, analysis) of the three campaigns timed."""
    critical = campaign_from_dict({"rotor": "m12", "modes": 2, "vary": [
        {"keys": ["support.1.k", "support.2.k"], "values": {"logspace": [4.0, 10.0, 200]}}]},
        _rotor("ganguly2016-ex2-m12.toml", springs=True))
    damped = _rotor("ganguly2016-ex2-m4.toml", springs=False)
    damped["damping"] = {"alpha": 4.8847, "beta": 1.2677e-5}
    verify = campaign_from_dict({"rotor": "m4", "analysis": "verify", "modes": 1, "ratios": [1.0], "vary": [
        {"keys": ["disc.1.mass"], "values": [0.9, 0.95, 1.05, 1.1]}]}, damped)
    on_fmu = campaign_from_dict({"rotor": "m4", "analysis": "verify", "modes": 1, "ratios": [1.0], "engine": "fmu",
                                 "vary": [{"keys": ["disc.1.mass"], "values": {"linspace": [0.9, 1.1, 20]}}]}, damped)
    modal = campaign_from_dict({"rotor": "m12", "analysis": "modal", "modes": 2, "speeds": [0.0, 500.0], "vary": [
        {"keys": ["support.1.kxx", "support.2.kxx"], "values": {"logspace": [5.0, 8.0, 50]}}]},
        _rotor("ganguly2016-ex2-m12.toml", springs=False, bearings=True))
    return [("critical", critical, CriticalAnalysis(2)), ("verify", verify, verify_analysis(verify)),
            ("verify-fmu", on_fmu, verify_analysis(on_fmu, open_engine)),
            ("modal", modal, ModalAnalysis(2, (0.0, 500.0)))]


def _best(name: str, once) -> float:
    """The shortest of REPEATS[name] timings of ``once()`` (a busy machine only ever adds time)."""
    times = []
    for _ in range(REPEATS[name]):
        start = time.perf_counter()
        once()
        times.append(time.perf_counter() - start)
    return min(times)


def plain_loop(name: str, campaign, analysis) -> float:
    def once():
        with analysis.evaluator() as evaluate:
            for v in variants(campaign):
                evaluate(variant_rotor(campaign, v), v.scheme(campaign))
    return _best(name, once)


def timed(name: str, campaign, analysis, client=None) -> float:
    def once():
        table = run(campaign, client, analysis)
        assert set(table.column("status").to_pylist()) == {"ok"}
    return _best(name, once)


def main() -> None:
    import argparse

    from distributed import Client, LocalCluster

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", choices=list(REPEATS), help="time this analysis only")
    parser.add_argument("--serial", action="store_true", help="plain loop and run() only, no LocalCluster")
    args = parser.parse_args()
    chosen = [c for c in campaigns() if args.only in (None, c[0])]
    print(f"campaign throughput; {machine()}; load average {os.getloadavg()[0]:.1f} at the start")
    rows = []
    for name, campaign, analysis in chosen:
        n = len(variants(campaign))
        rows += [(name, "plain loop", n, plain_loop(name, campaign, analysis)),
                 (name, "run(), no client", n, timed(name, campaign, analysis))]
    for workers in () if args.serial else (1, 2):
        start = time.perf_counter()
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                          silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
            print(f"LocalCluster of {workers} worker(s) started in {time.perf_counter() - start:.1f} s")
            for name, campaign, analysis in chosen:
                n = len(variants(campaign))
                rows.append((name, f"LocalCluster, {workers} worker(s)", n, timed(name, campaign, analysis, client)))
    plain = {r[0]: r[3] for r in rows if r[1] == "plain loop"}
    print(f"load average {os.getloadavg()[0]:.1f} at the end; best of {REPEATS} runs")
    print(f"{'analysis':10} {'how':26} {'variants':>8} {'wall s':>8} {'variants/s':>10} {'vs plain, ms/variant':>21}")
    for name, how, n, wall in rows:
        print(f"{name:10} {how:26} {n:8d} {wall:8.2f} {n / wall:10.3g} {1e3 * (wall - plain[name]) / n:21.2f}")


if __name__ == "__main__":
    main()
