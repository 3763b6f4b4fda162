"""``--log FILE``, ``--no-log`` and ``--plot`` of ``runup`` and ``verify``: one recording per run.

The default file is ``logs/<rotor>-<command>-<UTC timestamp>.rrd`` (``<rotor>``
is the rotor file's name, slugified), in the working directory.  With
``--plot`` the matplotlib figures go beside it: ``<stem>-amplitude.png``,
``<stem>-orbit.png`` and ``<stem>-campbell.png`` (``verify --damping``: ``<stem>-decay.png``).  A session is a context
manager.  The recording is opened when the first simulation starts (bad input
found before that writes nothing); leaving the session, also through an error
or Ctrl-C, finalizes it.
"""
from __future__ import annotations

import json
from pathlib import Path

from .common import beam_doc, journals_doc, writable_target
from .diagnostics_logs import diagnosed, record_diagnostics
from .units_args import speed_range_text, speed_text, unit_of

LOG_FOLDER = "logs"
#: Whole-shaft snapshots kept per run for the 3D deflected shape.
SNAPSHOTS = 200


def _rrlog():
    from .. import rrlog  # rerun loads only when a command logs, not for every command
    return rrlog


def add_log_args(parser) -> None:
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--log", metavar="FILE.rrd",
                       help="Rerun recording of the run (default: logs/<rotor>-<command>-<UTC time>.rrd)")
    where.add_argument("--no-log", action="store_true", help="write no recording")
    parser.add_argument("--plot", action="store_true",
                        help="also write matplotlib figures (amplitude, orbit, Campbell) beside the log")


def _target(args, command: str) -> tuple[Path | None, str, str]:
    """(path, rotor slug, stamp) of the recording this run writes (no path: nothing to write)."""
    if args.no_log and not args.plot:
        return None, "", ""      # and rerun is never imported
    rrlog = _rrlog()
    rotor_slug, stamp = rrlog.slug(Path(args.rotor).stem), rrlog.utc_stamp()
    if args.log:
        return writable_target("--log", args.log, (".rrd",)), rotor_slug, stamp
    return rrlog.default_path(LOG_FOLDER, rotor_slug, command, stamp), rotor_slug, stamp


def log_info(args, rotor, info: dict) -> dict:
    """The static facts a command's recording holds (``run/info``): the rotor, its file, the scheme, the beam
    options, the command's arguments, then ``info``."""
    arguments = {k: v for k, v in vars(args).items() if k not in ("run", "messages")}
    return {"rotor": rotor.name, "rotor_file": str(args.rotor), "scheme": args.scheme,
            "beam": json.dumps(beam_doc(rotor)), "journals": json.dumps(journals_doc(rotor)),
            "arguments": json.dumps(arguments, default=str), **info}


class Session:
    """The recording (or none, with ``--no-log``) and the figures of one command.

    It records what it is handed and computes nothing: results of runs
    (:meth:`record_run`, or :meth:`on_run` as a verification's callback), the
    run-up's predictions (:meth:`record_runup`), a verification report with its
    Campbell data (:meth:`record_verification`).
    """

    def __init__(self, args, command: str, rotor, info: dict):
        self.args, self.rotor, self.command = args, rotor, command
        self.path, self._slug, self._stamp = _target(args, command)
        self.info = log_info(args, rotor, info)
        self.figures: list[Path] = []
        self.log = None
        self.run_names: list[str] = []
        self.partial_runs: list[str] = []     # runs stopped by Ctrl-C (their samples so far)

    @property
    def unit(self) -> str:
        """The command's ``--units``: figures, titles and labels show speeds in it (the recording keeps rad/s)."""
        return unit_of(self.args)

    @property
    def records(self) -> bool:
        """Whether anything is recorded (a log or figures): only then are predictions worth computing."""
        return self.path is not None

    @property
    def snapshots(self) -> int:
        """Whole-shaft snapshots a run should keep: only a recording shows them."""
        return SNAPSHOTS if not self.args.no_log else 0

    def open(self) -> None:
        """Start the recording (once); called when the first simulation starts or ends."""
        if self.log is None and self.path is not None and not self.args.no_log:
            rrlog = _rrlog()
            self.path.parent.mkdir(exist_ok=True)
            own_id = None if self.args.log else self.path.stem      # the default file's stem, -2 and all
            self.log = rrlog.RunLog(self.path, self.command, self._slug, self._stamp, self.info, own_id)
            rrlog.log_rotor(self.log, self.rotor)

    @property
    def written(self) -> str | None:
        return str(self.path) if self.log is not None else None

    def __enter__(self) -> Session:
        return self

    def __exit__(self, *exc) -> bool:
        return self.log.__exit__(*exc) if self.log is not None else False

    def record_run(self, label: str, result, ratio: float) -> None:
        """Log a run as ``runs/run<k>``, labelled "<label> (run<k>)" (", interrupted" added for the
        partial result of a run stopped by Ctrl-C)."""
        self.open()
        name = f"run{len(self.run_names) + 1}"
        self.run_names.append(name)
        if result.partial:
            self.partial_runs.append(name)
            label = f"{label}, interrupted"
        if self.log is not None:
            _rrlog().log_runup(self.log, name, f"{label} ({name})", result, self.rotor, ratio)

    def kept(self) -> str | None:
        """After Ctrl-C: which runs the recording keeps (the partial one named), None if it keeps none."""
        if self.log is None or not self.run_names:
            return None
        partial = f", {', '.join(self.partial_runs)} partial" if self.partial_runs else ""
        return f"{len(self.run_names)} run(s) kept in {self.written}{partial}"

    def on_run(self, check, direction: str, result) -> None:
        """A verification's ``on_run(check, direction, result)`` callback: log each run as it ends."""
        self.record_run(f"{check.title} {direction}", result, check.ratio)

    def record_runup(self, result, node: int, crit, diagram, marks, steady=None) -> None:
        """Critical speeds, Campbell diagram, amplitude chart, table (and figures with --plot); ``steady``
        (speeds, |Z+|, |Z-|) of the steady response, drawn over the Bode plot's 1X tracks."""
        peaks = [(n, at, result.peak(n)[1], result.peak(n)[2])
                 for n, at in zip(result.nodes, result.positions, strict=True)]
        if self.log is not None:
            rrlog = _rrlog()
            rrlog.log_critical_speeds(self.log, crit)
            rrlog.log_amplitude_chart(self.log, "amplitude", "|z| vs spin speed",
                                      [(self.args.excitation, result, node, (31, 119, 180))], marks, self.unit)
            if diagram is not None:       # bearing rotors: no fixed-ratio Campbell diagram
                rrlog.log_campbell(self.log, diagram, unit=self.unit)
            self.log.document("table", "critical speeds and peaks", rrlog.runup_table(crit, peaks))
        title = f"{self.args.excitation}: {speed_range_text(result.speed[0], result.speed[-1], self.unit)}"
        self.figures += record_diagnostics(self.log, self._stem(), "runup", title,
                                           [(diagnosed(result, node, self.args.excitation), (31, 119, 180))],
                                           marks, self.run_names[-1:], self.unit, steady)
        if self.args.plot:
            self._figures([(title, [(self.args.excitation, result, node)], marks)],
                          [("orbit at the peak", result, node)], diagram)

    def record_growth(self, result, found, nodes: list[dict], lines: list[str]) -> None:
        """Growth that is not 1X (:func:`rotorsim.rrlog.summary.log_growth`), if a log is written."""
        if self.log is not None:
            _rrlog().log_growth(self.log, found, nodes, lines, result.t, result.speed)

    def record_verification(self, report, text: str) -> None:
        """Checks, verdict events, amplitude charts, Campbell diagram, tables (figures with --plot)."""
        pairs = list(zip(self.run_names[0::2], self.run_names[1::2], strict=False))
        if self.log is not None:
            rrlog = _rrlog()
            rrlog.log_verification(self.log, report, pairs, self.unit)
            if report.campbell is not None:    # bearing rotors: no fixed-ratio Campbell diagram
                rrlog.log_critical_speeds(self.log, report.campbell.critical)
                rrlog.log_campbell(self.log, report.campbell, unit=self.unit)
            self.log.document("report", "report", f"```\n{text}\n```")
        for i, c in enumerate(report.checks, 1):
            (up, down), node = c.runs, int(c.runs[0].nodes[0])
            self.figures += record_diagnostics(
                self.log, self._stem(), f"check{i}", f"mode {c.mode}, n = {c.ratio:+g}",
                [(diagnosed(up, node, "run-up"), (31, 119, 180)), (diagnosed(down, node, "run-down"), (255, 127, 14))],
                [(c.predicted, f"predicted {speed_text(c.predicted, self.unit, 2)}")],
                list(pairs[i - 1]) if i <= len(pairs) else [], self.unit)
        if self.args.plot:
            panels, orbits = [], []
            for c in report.checks:
                title, (up, down) = f"mode {c.mode}, n = {c.ratio:+g}", c.runs
                node = int(up.nodes[0])
                panels.append((title, [("run-up", up, node), ("run-down", down, node)],
                               [(c.predicted, "predicted"), (c.expected, "expected peak")]))
                orbits.append((f"{title}, run-up", up, node))
            if report.campbell is not None:
                self._figures(panels, orbits, report.campbell)

    def record_damping(self, report, text: str) -> None:
        """A damping report (``verify --damping``): each check's decay trace and values, the report
        text (and, with --plot, the decay figure ``<stem>-decay.png``)."""
        self.open()
        if self.log is not None:
            rrlog = _rrlog()
            rrlog.log_damping(self.log, report)
            self.log.document("report", "damping report", f"```\n{text}\n```")
        if self.args.plot and self.path is not None:
            from ..plots import decay_figure, save_figure
            panels = [(f"mode {c.mode} ({c.direction}) at {speed_text(c.speed, self.unit)}", c.trace.t,
                       c.trace.amplitude, c.trace.envelope,
                       f"frequency {speed_text(c.predicted_frequency, self.unit, 3)} pred, "
                       f"{speed_text(c.observed_frequency, self.unit, 3)} obs\n"
                       f"log dec   {c.predicted_log_dec:.5f} pred, {c.observed_log_dec:.5f} obs")
                      for c in report.checks]
            stem = self.path.with_suffix("")
            stem.parent.mkdir(exist_ok=True)
            self.figures.append(save_figure(decay_figure(panels), f"{stem}-decay.png"))

    def record_steady(self, report, text: str) -> None:
        """A steady-response report (``verify --response``): each check's predicted ellipse over its measured
        orbit and values, and the report text (``--plot`` draws no figure of it)."""
        self.open()
        if self.log is not None:
            rrlog = _rrlog()
            rrlog.log_steady(self.log, report)
            self.log.document("report", "steady-response report", f"```\n{text}\n```")

    def record_drive(self, drive, result, verdict, node: int, doc: dict) -> None:
        """A torque-driven run (the latest :meth:`record_run`): its torques, power and verdict (``doc``, the JSON's
        drive block), and with --plot the figure ``<stem>-drive.png`` (speed, torque and |z| at ``node`` against
        time)."""
        from .drive_cmds import verdict_lines
        text = "\n".join(verdict_lines(doc, self.unit))
        if self.log is not None:
            _rrlog().log_drive(self.log, self.run_names[-1], result, verdict, text)
        stem = self._stem()
        if stem is not None:
            from ..drive.figure import drive_figure
            from ..plots import save_figure
            stem.parent.mkdir(exist_ok=True)
            title = f"{drive.name} ({drive.kind})"
            self.figures.append(save_figure(drive_figure([(title, result, node, verdict)], self.unit),
                                            f"{stem}-drive.png"))

    def _stem(self) -> Path | None:
        """Where --plot's figures go (the log's path without its suffix), or None without --plot."""
        return self.path.with_suffix("") if self.args.plot and self.path is not None else None

    def _figures(self, panels, orbits, diagram) -> None:
        from ..plots import amplitude_figure, campbell_figure, orbit_figure, save_figure
        if self.path is None:
            return
        stem = self.path.with_suffix("")
        stem.parent.mkdir(exist_ok=True)
        figures = [("amplitude", amplitude_figure(panels, self.unit)), ("orbit", orbit_figure(orbits, unit=self.unit))]
        if diagram is not None:   # bearing rotors have no fixed-ratio Campbell diagram
            figures.append(("campbell", campbell_figure(diagram, self.unit)))
        for kind, fig in figures:
            self.figures.append(save_figure(fig, f"{stem}-{kind}.png"))

