"""The figure of a torque-driven run: spin speed, motor torque and |z| against time, the critical speeds
and their bands marked, the verdict in the title (this module computes nothing)."""
from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from ..units import SI, axis_label, from_si, speed_text


def drive_figure(panels, unit: str = SI) -> Figure:
    """One column per run: ``panels`` = [(title, DrivenResult, node, Passage)]."""
    fig = Figure(figsize=(6.5 * len(panels), 8), layout="constrained")
    axes = fig.subplots(3, len(panels), sharex="col", squeeze=False)
    for col, (title, result, node, verdict) in enumerate(panels):
        run = result.run
        speed_ax, torque_ax, amp_ax = axes[:, col]
        speed_ax.plot(run.t, from_si(run.speed, unit), color="tab:blue")
        for c in verdict.crossings:
            lo, hi = from_si(np.array([1 - verdict.band, 1 + verdict.band]) * c.critical, unit)
            speed_ax.axhspan(lo, hi, color="tab:red", alpha=0.12)
            speed_ax.axhline(from_si(c.critical, unit), color="tab:red", lw=0.8,
                             label=f"critical {speed_text(c.critical, unit)}")
        if verdict.crossings:
            speed_ax.legend(loc="lower right", fontsize="small")
        speed_ax.set_ylabel(axis_label("spin speed", r"$\Omega$", unit))
        state = (f"captured at {speed_text(verdict.captured_near, unit)}" if verdict.captured else
                 f"passed in {verdict.time_to_pass:.3g} s" if verdict.time_to_pass is not None else "")
        speed_ax.set_title(f"{title}\n{state}" if state else title)
        torque_ax.plot(run.t, result.motor_torque, color="tab:green", label="motor")
        torque_ax.plot(run.t, result.unbalance_torque, color="tab:orange", lw=0.6, label="unbalance reaction")
        torque_ax.set_ylabel("torque (N m)")
        torque_ax.legend(loc="upper right", fontsize="small")
        amp_ax.plot(run.t, run.amplitude(node) * 1e3, color="tab:purple", lw=0.8)
        amp_ax.set_ylabel(f"|z| (mm), {run.positions[run.column(node)]:g} m")
        amp_ax.set_xlabel("time (s)")
        for ax in axes[:, col]:
            ax.grid(alpha=0.3)
    return fig
