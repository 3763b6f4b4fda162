"""A torque-driven run in a recording: under ``runs/<name>/drive`` the motor torque, the unbalances'
reaction torque (N m), the motor's power (W) and the supply fraction, every sample, on both
timelines; an event at each critical speed entered, passed or captured; the verdict as a document."""
from __future__ import annotations

from .names import RUNS
from .runs import series
from .writer import RunLog, time_columns


def log_drive(log: RunLog, name: str, result, verdict, text: str) -> None:
    """Log the drive of run ``runs/<name>`` (module docstring)."""
    rec, base = log.rec, f"{RUNS}/{name}/drive"
    run = result.run
    index = time_columns(run.t, run.speed)
    series(rec, f"{base}/torque", index, result.motor_torque, "motor torque (N m)")
    series(rec, f"{base}/unbalance_torque", index, result.unbalance_torque, "unbalance reaction torque (N m)")
    series(rec, f"{base}/power", index, result.motor_torque * run.speed, "motor power (W)")
    series(rec, f"{base}/supply", index, result.supply, "supply fraction")
    for c in verdict.crossings:
        log.event(f"entered the band of the critical speed {c.critical:.2f} rad/s", time=c.entered)
        if c.left is not None:
            log.event(f"passed the critical speed {c.critical:.2f} rad/s in {c.time_to_pass:.3g} s", time=c.left)
    if verdict.captured:
        log.event(f"captured at the critical speed {verdict.captured_near:.2f} rad/s (held inside its band)",
                  level="WARN", time=float(run.t[-1]))
    log.layout.drives.append((base, f"drive: {name}"))
    log.document("drive", "drive verdict", f"```\n{text}\n```")
