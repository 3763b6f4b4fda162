"""Run-up diagnostics in the run log and the figures: Bode, polar and cascade views, recomputed by inspect.

References: the run's own --json output (what it reported), an independent recomputation by
``rotorsim inspect`` from the logged samples, and a tampered copy as the negative control.
"""
import json
from pathlib import Path

import numpy as np
import pytest

from rotorsim import rrlog
from rotorsim.cli import main
from rotorsim.rrlog.blueprint import _diagnostic_views

CASE = "verification/cases/ganguly2016-ex2-damped.toml"
RUNUP = ["runup", CASE, "--from", "290", "--to", "335", "--rate", "40", "--engine", "python"]
KINDS = ("bode", "phase", "polar", "cascade")


@pytest.fixture(scope="module")
def logged(tmp_path_factory):
    """One run-up through the first forward critical speed, logged with --plot, and its --json."""
    folder = tmp_path_factory.mktemp("views")
    log = folder / "run.rrd"
    import contextlib
    import io
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main([*RUNUP, "--log", str(log), "--plot", "--json"]) == 0
    return log, json.loads(out.getvalue())


def test_views_and_summary_are_logged(logged):
    """The recording holds the Bode amplitude and phase, polar and cascade charts, and the summary
    the run reported in its --json (peak speed and amplitude, half-power points, AF per direction)."""
    log, reported = logged
    recording = rrlog.open_recording(log)
    for kind in KINDS:
        assert f"charts/runup_{kind}/plot/frame" in recording.entities()
    logged_values = recording.static("diagnostics/runup/1")
    assert logged_values["run"] == ["run1"]
    (node,) = reported["nodes"]
    for direction, doc in node["order_tracking"].items():
        for key in ("peak_speed", "peak_amplitude", "amplification_factor"):
            value = doc[key]
            assert logged_values[f"{direction}_{key}"] == [np.nan if value is None else value] or value is None
        assert logged_values[f"{direction}_half_power"] == [np.nan if v is None else v for v in doc["half_power"]] \
            or None in doc["half_power"]


def test_dashboard_has_the_diagnostic_views():
    """The blueprint's diagnostics row: one view each of Bode amplitude, Bode phase, polar and cascade
    for one diagnosed run, tabs (one per run) for two."""
    layout = rrlog.writer.Layout(diagnostics=[(f"charts/runup_{k}", k) for k in ("bode", "phase", "polar", "cascade")])
    views = _diagnostic_views(layout)
    assert [v.name for v in views] == ["bode", "phase", "polar", "cascade"]
    layout.diagnostics += [(f"charts/check2_{k}", k) for k in ("bode", "phase", "polar", "cascade")]
    assert [type(v).__name__ for v in _diagnostic_views(layout)] == ["Tabs"] * 4


def test_figures_are_written(logged):
    """--plot writes the Bode, polar and cascade figures beside the log (PNG signature)."""
    log, reported = logged
    names = {Path(f).name for f in reported["figures"]}
    for kind in ("bode", "polar", "cascade"):
        assert f"run-runup-{kind}.png" in names
        assert (log.parent / f"run-runup-{kind}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_inspect_recomputes_the_diagnostics(logged, capsys):
    """Independent recomputation: inspect rebuilds the run from the logged samples (t, speed, exact
    angle, z) and gets the reported 1X summary again (to 1e-9), exit 0."""
    log, reported = logged
    assert main(["inspect", str(log), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    (row,) = doc["diagnostics"]
    assert row["agrees"] is True and doc["agrees"] is True
    again, before = row["order_tracking"]["forward"], reported["nodes"][0]["order_tracking"]["forward"]
    assert again["peak_speed"] == pytest.approx(before["peak_speed"], rel=1e-9)
    assert again["amplification_factor"] == pytest.approx(before["amplification_factor"], rel=1e-9)


def test_inspect_a_tampered_diagnostics_entry_disagrees(logged, tmp_path, capsys, tampered_copy):
    """Negative control: a copy of the file whose logged forward AF is changed by 1 % no longer agrees
    with inspect's recomputation: exit 1, and the text says so."""
    log, _ = logged
    af = rrlog.open_recording(log).static("diagnostics/runup/1")["forward_amplification_factor"][0]
    copy = tampered_copy(log, tmp_path / "tampered.rrd", "diagnostics/runup/1", forward_amplification_factor=1.01 * af)
    assert main(["inspect", str(copy)]) == 1
    assert "DIFFERENT from the log" in capsys.readouterr().out
