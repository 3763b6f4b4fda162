"""Damping checks (``verify --damping``) in a recording: each mode's decay trace, fit and verdict.

Under ``damping/check<i>`` (one per checked mode):

- ``amplitude``: |q(t)| of the free run's modal coordinate, every sample
  (Scalars on the ``time`` timeline); ``envelope``: the fitted A e^{Re(s) t};
- ``q_re``, ``q_im``: Re q and Im q, every sample (float64): what ``rotorsim
  inspect`` fits again;
- static values on ``damping/check<i>``: the check's predicted and observed
  damped frequency (rad/s) and log decrement, their errors and tolerances,
  the verdict, the step and the sample interval.

``damping`` (static): the report's rotor, scheme, engine, speed, frequency
tolerance, verdict and number of checks.  A check is read through its
attributes (``mode`` ... ``trace``); rotorsim never imports the verification
package.
"""
from __future__ import annotations

import numpy as np
import rerun as rr

from .names import TIME
from .writer import RunLog

DAMPING = "damping"
CHECK_FIELDS = ("mode", "speed", "direction", "predicted_frequency", "observed_frequency", "frequency_error_pct",
                "predicted_log_dec", "observed_log_dec", "log_dec_error", "log_dec_tolerance", "passed",
                "frequency_tolerance_pct", "dt", "duration")
REPORT_FIELDS = ("rotor", "scheme", "engine", "speed", "frequency_tolerance_pct", "passed", "wall_time")
TRACE_COLOUR = (31, 119, 180)
ENVELOPE_COLOUR = (214, 39, 40)


def _scalars(rec: rr.RecordingStream, path: str, t: np.ndarray, values, name: str, colour) -> None:
    rec.log(path, rr.SeriesLines(names=name, colors=[colour]), static=True)
    rec.send_columns(path, indexes=[rr.TimeColumn(TIME, duration=t)],
                     columns=rr.Scalars.columns(scalars=np.asarray(values, dtype=float)))


def _values(check) -> dict:
    values = {f: getattr(check, f) for f in CHECK_FIELDS}
    values["passed"] = bool(values["passed"])
    values["sample_interval"] = check.trace.interval
    return {k: (float(v) if isinstance(v, (float, np.floating)) else v) for k, v in values.items()}


def check_path(i: int) -> str:
    return f"{DAMPING}/check{i}"


def log_damping(log: RunLog, report) -> None:
    """Each check of a damping report (its ``trace`` required) and the report's summary."""
    rec = log.rec
    for i, check in enumerate(report.checks, 1):
        base, trace = check_path(i), check.trace
        title = f"mode {check.mode} ({check.direction})"
        _scalars(rec, f"{base}/amplitude", trace.t, trace.amplitude, f"|q|, {title}", TRACE_COLOUR)
        _scalars(rec, f"{base}/envelope", trace.t, trace.envelope,
                 f"fitted envelope, log dec {check.observed_log_dec:.5f}", ENVELOPE_COLOUR)
        _scalars(rec, f"{base}/q_re", trace.t, trace.q.real, f"Re q, {title}", TRACE_COLOUR)
        _scalars(rec, f"{base}/q_im", trace.t, trace.q.imag, f"Im q, {title}", ENVELOPE_COLOUR)
        rec.log(base, rr.AnyValues(**_values(check)), static=True)
        log.layout.damping.append((base, f"decay of {title} at {check.speed:g} rad/s"))
        verdict = "passed" if check.passed else "FAILED"
        log.event(f"damping check {title} {verdict}: frequency {check.observed_frequency:.3f} rad/s "
                  f"(predicted {check.predicted_frequency:.3f}), log dec {check.observed_log_dec:.5f} "
                  f"(predicted {check.predicted_log_dec:.5f})", level="INFO" if check.passed else "ERROR",
                  time=float(trace.t[-1]))
    rec.log(DAMPING, rr.AnyValues(**{f: getattr(report, f) for f in REPORT_FIELDS}, checks=len(report.checks)),
            static=True)
