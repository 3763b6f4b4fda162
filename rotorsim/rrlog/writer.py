"""One run, one Rerun recording: the file, its ids, events, and how it is always finalized.

A :class:`RunLog` owns a :class:`rerun.RecordingStream` of its own (never the
global recording) saving to one ``.rrd`` file.  Application id ``rotorsim``;
recording id ``<rotor-slug>-<command>-<UTC timestamp>``, derived from the
rotor, the command and the time (the command line passes the default file's
stem, which is the same unless a ``-2`` suffix kept two runs in one second
apart), so it is stable and says which run the file holds.  Closing it (or leaving its
``with`` block, also through an exception or Ctrl-C) records the status,
sends the default blueprint for what was logged, flushes, and disconnects,
which writes the RRD footer.

Timelines: ``time`` (duration, s, from the start of each run) and
``spin_speed_mrad_s`` (sequence: the spin speed rounded to 1 mrad/s).
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Literal

import numpy as np
import rerun as rr

from .blueprint import default_blueprint
from .names import APPLICATION_ID, EVENTS, INFO, SPEED_TIMELINE, TIME

STATUSES = ("running", "completed", "failed", "interrupted")


def slug(text: str) -> str:
    """Lower-case words joined by '-' ("Ganguly 2016, ex. 2" -> "ganguly-2016-ex-2")."""
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-") or "rotor"


def utc_stamp(when: datetime | None = None) -> str:
    """Basic ISO 8601 UTC to the second, e.g. 20260101T120000Z."""
    return (when or datetime.now(UTC)).astimezone(UTC).strftime("%Y%m%dT%H%M%SZ")


def default_path(folder: str | Path, rotor_slug: str, command: str, stamp: str) -> Path:
    """``folder/<rotor>-<command>-<stamp>.rrd``; ``-2``, ``-3`` ... appended if that file exists."""
    folder = Path(folder)
    stem = f"{rotor_slug}-{command}-{stamp}"
    path, k = folder / f"{stem}.rrd", 1
    while path.exists():
        k += 1
        path = folder / f"{stem}-{k}.rrd"
    return path


def time_columns(t, speed) -> list:
    """The two index columns of samples at times ``t`` (s) and spin speeds ``speed`` (rad/s)."""
    t = np.asarray(t, dtype=float)
    return [rr.TimeColumn(TIME, duration=t),
            rr.TimeColumn(SPEED_TIMELINE, sequence=np.rint(np.asarray(speed, dtype=float) * 1e3).astype(np.int64))]


@dataclass
class Layout:
    """What has been logged, for the blueprint: runs, charts, diagnostics charts, documents, damping and
    steady-response checks (entity paths)."""

    runs: list = field(default_factory=list)        # RunEntry
    charts: list = field(default_factory=list)      # (path, title)
    diagnostics: list = field(default_factory=list)  # (path, title): Bode, polar, cascade charts
    documents: list = field(default_factory=list)   # (path, title)
    damping: list = field(default_factory=list)     # (path, title): decay trace and envelope of a damping check
    steady: list = field(default_factory=list)      # (path, title): predicted ellipse over measured orbit
    drives: list = field(default_factory=list)      # (path, title): a torque-driven run's torques and power
    has_rotor: bool = False


@dataclass(frozen=True)
class RunEntry:
    """One logged run: its entity path, a label, its observed node entities, orbit trail length (s)."""

    path: str
    label: str
    nodes: tuple[str, ...]
    trail: float


class RunLog:
    """A recording of one ``rotorsim`` command, saved to ``path``.

    Parameters
    ----------
    path : the .rrd file (its folder must exist).
    command : "runup" or "verify" (any word).
    rotor_slug, stamp : parts of the recording id (see the module docstring).
    recording_id : the id itself, if not ``<rotor_slug>-<command>-<stamp>``.
    info : static facts about the run (rotor, scheme, engine, argv...), logged
        at ``run/info`` with the status.
    """

    def __init__(self, path: str | Path, command: str, rotor_slug: str, stamp: str, info: dict,
                 recording_id: str | None = None):
        self.path = Path(path)
        self.command = command
        self.recording_id = recording_id or f"{rotor_slug}-{command}-{stamp}"
        self.info = {"command": command, "recording_id": self.recording_id, "started_utc": stamp, **info}
        self.layout = Layout()
        self.latest = 0.0    # the latest run time logged (s): where run-level events go
        self.status = "running"
        self._closed = False
        self.rec = rr.RecordingStream(application_id=APPLICATION_ID, recording_id=self.recording_id)
        self.rec.save(self.path)
        try:
            self.rec.send_recording_name(f"{info.get('rotor', rotor_slug)}: {command} {stamp}")
            self._log_info()
            self.event(f"{command} started", time=0.0)
            self.rec.flush()
        except BaseException as err:      # e.g. Ctrl-C right now: still a complete file
            self.__exit__(type(err), err, None)
            raise

    def _log_info(self) -> None:
        self.rec.log(INFO, rr.AnyValues(status=self.status, **self.info), static=True)

    def event(self, text: str, level: str = "INFO", time: float | None = None, speed: float | None = None) -> None:
        """A text-log entry at run time ``time`` (s; default: the latest logged) and, if given,
        spin speed ``speed`` (rad/s)."""
        time = self.latest if time is None else float(time)
        self.latest = max(self.latest, time)
        indexes = [rr.TimeColumn(TIME, duration=[time])]
        if speed is not None:
            indexes.append(rr.TimeColumn(SPEED_TIMELINE, sequence=[int(round(speed * 1e3))]))
        self.rec.send_columns(EVENTS, indexes=indexes, columns=rr.TextLog.columns(text=[text], level=[level]))

    def document(self, name: str, title: str, text: str, markdown: bool = True) -> str:
        """A static text document at ``summary/<name>``; returns its entity path."""
        path = f"summary/{name}"
        media = rr.MediaType.MARKDOWN if markdown else rr.MediaType.TEXT
        self.rec.log(path, rr.TextDocument(text, media_type=media), static=True)
        if all(p != path for p, _ in self.layout.documents):
            self.layout.documents.append((path, title))
        return path

    def close(self, status: str | None = None) -> None:
        """Record the final status, send the blueprint, write the footer (idempotent)."""
        if self._closed:
            return
        self._closed = True
        if status is not None:
            self.status = status
        elif self.status == "running":
            self.status = "completed"
        if self.status not in STATUSES:
            raise ValueError(f"status must be one of {', '.join(STATUSES)}, got {self.status!r}")
        try:
            self._log_info()
            self.rec.send_blueprint(default_blueprint(self.layout), make_active=True, make_default=True)
            self.rec.flush()
        finally:
            self.rec.disconnect()

    def __enter__(self) -> RunLog:
        return self

    def __exit__(self, kind, error, tb) -> Literal[False]:
        interrupted = kind is not None and issubclass(kind, KeyboardInterrupt)
        try:
            if interrupted:
                self.event("run interrupted (Ctrl-C)", level="WARN")
            elif kind is not None:
                self.event(f"run failed: {kind.__name__}: {error}", level="ERROR")
        finally:
            self.close("interrupted" if interrupted else "failed" if kind is not None else None)
        return False
