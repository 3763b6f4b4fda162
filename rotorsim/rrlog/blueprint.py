"""The default dashboard shipped in every recording, built from what was logged.

Top row: the orbit of each run (a trail of about one whirl turn behind the
time cursor), amplitude against spin speed (static charts, predicted critical
speeds marked) and the Campbell diagram.  Second row (when a run was
diagnosed): the Bode plot's amplitude and phase, the polar plot and the
full-spectrum cascade, one tab per diagnosed run or check.  For ``verify --damping``: the decay
of each damping check (|q| of the modal coordinate and its fitted envelope against time), one tab per
check; for ``verify --response``: the predicted ellipse over the measured orbit, one tab per check.
Then: spin speed and |z| against time (a torque-driven run adds its torques and power), and the deflected
shaft in 3D.  Bottom row: the critical-speed
table, the run's report, and the event log.  A run with several runs or
checks gets one tab per run or check.
"""
from __future__ import annotations

import rerun.blueprint as rrb

from .names import EVENTS, ROTOR, TIME


def _tabs(views: list, name: str):
    if not views:
        return None
    return views[0] if len(views) == 1 else rrb.Tabs(*views, name=name)


def _orbit_views(layout) -> list:
    views = []
    for run in layout.runs:
        for node in run.nodes:
            trail = rrb.VisibleTimeRange(TIME, start=rrb.TimeRangeBoundary.cursor_relative(seconds=-run.trail),
                                         end=rrb.TimeRangeBoundary.cursor_relative())
            suffix = f" {node.rsplit('/', 1)[-1]}" if len(run.nodes) > 1 else ""
            views.append(rrb.Spatial2DView(origin=f"/{node}", contents="$origin/orbit/**",
                                           name=f"orbit (mm): {run.label}{suffix}", time_ranges=trail))
    return views


def _series_views(layout) -> list:
    if not layout.runs:
        return []
    speeds = [f"/{run.path}/speed" for run in layout.runs]
    amplitudes = [f"/{node}/amplitude" for run in layout.runs for node in run.nodes]
    return [rrb.TimeSeriesView(origin="/", contents=speeds, name="spin speed (rad/s) vs time"),
            rrb.TimeSeriesView(origin="/", contents=amplitudes, name="|z| (m) vs time")]


def _shape_views(layout) -> list:
    rotor = [f"/{ROTOR}/**"] if layout.has_rotor else []
    views = [rrb.Spatial3DView(origin="/", contents=rotor + [f"/{run.path}/shape/**"],
                               name=f"deflected shaft: {run.label}") for run in layout.runs]
    if not views and rotor:
        views = [rrb.Spatial3DView(origin="/", contents=rotor, name="rotor")]
    return views


def _diagnostic_views(layout) -> list:
    """Tabs of Bode amplitude, Bode phase, polar plot and cascade, in that order, across runs."""
    kinds = ("_bode", "_phase", "_polar", "_cascade")
    names = ("Bode amplitude", "Bode phase", "polar", "cascade")
    views = [[rrb.Spatial2DView(origin=f"/{path}", name=title) for path, title in layout.diagnostics
              if path.endswith(kind)] for kind in kinds]
    return [_tabs(v, name) for v, name in zip(views, names, strict=True)]


def _damping_views(layout) -> list:
    """One time-series view per damping check: |q| of the modal coordinate and its fitted envelope."""
    return [rrb.TimeSeriesView(origin=f"/{path}", contents=["$origin/amplitude", "$origin/envelope"], name=title)
            for path, title in layout.damping]


def _steady_views(layout) -> list:
    """One 2D view per steady-response check: the predicted ellipse over the measured orbit."""
    return [rrb.Spatial2DView(origin=f"/{path}", name=title) for path, title in layout.steady]


def _drive_views(layout) -> list:
    """Per torque-driven run: the motor's and the unbalances' torques, and the motor's power, against time."""
    views = []
    for path, title in layout.drives:
        views.append(rrb.TimeSeriesView(origin=f"/{path}", contents=["$origin/torque", "$origin/unbalance_torque"],
                                        name=f"torque (N m), {title}"))
        views.append(rrb.TimeSeriesView(origin=f"/{path}", contents=["$origin/power"], name=f"power (W), {title}"))
    return views


def _row(*parts):
    present = [p for p in parts if p is not None]
    return rrb.Horizontal(*present) if present else None


def default_blueprint(layout) -> rrb.Blueprint:
    """The dashboard for a :class:`~rotorsim.rrlog.writer.Layout`."""
    amplitude = [rrb.Spatial2DView(origin=f"/{path}", name=title)
                 for path, title in layout.charts if not path.endswith("campbell")]
    campbell = [rrb.Spatial2DView(origin=f"/{path}", name=title)
                for path, title in layout.charts if path.endswith("campbell")]
    documents = [rrb.TextDocumentView(origin=f"/{path}", name=title) for path, title in layout.documents]
    top = _row(_tabs(_orbit_views(layout), "orbits"), _tabs(amplitude, "amplitude vs spin speed"),
               _tabs(campbell, "Campbell"))
    diagnostics = _row(*_diagnostic_views(layout))
    damping = _row(_tabs(_damping_views(layout), "damping checks"))
    steady = _row(_tabs(_steady_views(layout), "steady-response checks"))
    middle = _row(_tabs(_series_views(layout) + _drive_views(layout), "time series"),
                  _tabs(_shape_views(layout), "deflected shaft"))
    bottom = _row(_tabs(documents, "tables"), rrb.TextLogView(origin=f"/{EVENTS}", name="events"))
    parts = ((top, 4), (diagnostics, 4), (damping, 4), (steady, 4), (middle, 3), (bottom, 2))
    rows = [(r, share) for r, share in parts if r is not None]
    return rrb.Blueprint(rrb.Vertical(*[r for r, _ in rows], row_shares=[share for _, share in rows]),
                         rrb.BlueprintPanel(state="collapsed"), rrb.SelectionPanel(state="collapsed"),
                         rrb.TimePanel(state="collapsed", timeline=TIME, play_state="paused"),
                         auto_layout=False, auto_views=False)
