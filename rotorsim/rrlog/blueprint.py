"""The default dashboard shipped in every recording, built from what was logged.

Top row: the orbit of each run (a trail of about one whirl turn behind the
time cursor), amplitude against spin speed (static charts, predicted critical
speeds marked) and the Campbell diagram.  Middle row: spin speed and |z|
against time, and the deflected shaft in 3D.  Bottom row: the critical-speed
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


def _row(*parts):
    parts = [p for p in parts if p is not None]
    return rrb.Horizontal(*parts) if parts else None


def default_blueprint(layout) -> rrb.Blueprint:
    """The dashboard for a :class:`~rotorsim.rrlog.writer.Layout`."""
    amplitude = [rrb.Spatial2DView(origin=f"/{path}", name=title)
                 for path, title in layout.charts if not path.endswith("campbell")]
    campbell = [rrb.Spatial2DView(origin=f"/{path}", name=title)
                for path, title in layout.charts if path.endswith("campbell")]
    documents = [rrb.TextDocumentView(origin=f"/{path}", name=title) for path, title in layout.documents]
    top = _row(_tabs(_orbit_views(layout), "orbits"), _tabs(amplitude, "amplitude vs spin speed"),
               _tabs(campbell, "Campbell"))
    middle = _row(_tabs(_series_views(layout), "time series"), _tabs(_shape_views(layout), "deflected shaft"))
    bottom = _row(_tabs(documents, "tables"), rrb.TextLogView(origin=f"/{EVENTS}", name="events"))
    rows = [r for r in (top, middle, bottom) if r is not None]
    return rrb.Blueprint(rrb.Vertical(*rows, row_shares=[4, 3, 2][:len(rows)]),
                         rrb.BlueprintPanel(state="collapsed"), rrb.SelectionPanel(state="collapsed"),
                         rrb.TimePanel(state="collapsed", timeline=TIME, play_state="paused"),
                         auto_layout=False, auto_views=False)
