"""`rotorsim verify --damping` in the run log and the figures: decay traces, values, the dashboard's view,
and inspect's refit.

References: the command's own --json output (what it reported), an independent refit by ``rotorsim
inspect`` from the logged modal coordinate (the verifier's fit function, verification/decay.py), and a
tampered copy as the negative control.
"""
import contextlib
import io
import json

import numpy as np
import pytest

from rotorsim import rrlog
from rotorsim.cli import main
from rotorsim.rrlog.blueprint import _damping_views, default_blueprint

CASE = "verification/cases/ganguly2016-ex2-damped.toml"
DAMPING = ["verify", CASE, "--damping", "--speed", "300", "--modes", "2"]


@pytest.fixture(scope="module")
def logged(tmp_path_factory):
    """Modes 1-2 of the damped Example 2 at 300 rad/s, logged with --plot, and its --json."""
    log = tmp_path_factory.mktemp("damping") / "damping.rrd"
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main([*DAMPING, "--log", str(log), "--plot", "--json"]) == 0
    return log, json.loads(out.getvalue())


def test_log_and_figure_written(logged):
    """The JSON names the log and the decay figure (a PNG beside it); the log holds, per check, every
    sample of |q|, its envelope and Re q, Im q, and the check's values as the JSON reported them."""
    log, doc = logged
    assert doc["log"] == str(log) and log.exists()
    (figure,) = doc["figures"]
    assert figure.endswith("damping-decay.png")
    assert open(figure, "rb").read()[:8] == b"\x89PNG\r\n\x1a\n"
    recording = rrlog.open_recording(log)
    for i, check in enumerate(doc["checks"], 1):
        base = f"damping/check{i}"
        samples = round(check["duration"] / check["dt"]) + 1
        for name in ("amplitude", "envelope", "q_re", "q_im"):
            assert len(recording.series(f"{base}/{name}")) == samples
        values = recording.static(base)
        for key in ("predicted_frequency", "observed_frequency", "predicted_log_dec", "observed_log_dec"):
            assert values[key] == [check[key]], key
        amplitude = recording.series(f"{base}/amplitude").values
        assert amplitude[0] == pytest.approx(1.0, rel=1e-12)       # q(0) = 1 by definition
        # the amplitude falls by one log decrement per damped period (isotropic rotor: no ripple)
        period = 2 * np.pi / check["observed_frequency"]
        t = recording.series(f"{base}/amplitude").time
        k = int(np.argmin(np.abs(t - period)))
        assert np.log(amplitude[0] / amplitude[k]) * period / t[k] == pytest.approx(check["observed_log_dec"],
                                                                                   rel=1e-3)
    assert recording.static("damping")["passed"] == [True]


def test_inspect_lists_and_refits_the_damping_checks(logged, capsys):
    """Independent recomputation: inspect refits each check's root from the logged Re q, Im q with the
    verifier's function and gets the JSON's observed frequency and log decrement again to 1e-9, the
    same verdicts, exit 0; the text lists each check."""
    log, doc = logged
    assert main(["inspect", str(log), "--json"]) == 0
    again = json.loads(capsys.readouterr().out)
    assert again["agrees"] is True
    assert len(again["damping"]) == len(doc["checks"]) == 2
    for row, check in zip(again["damping"], doc["checks"], strict=True):
        assert (row["mode"], row["direction"], row["pass"]) == (check["mode"], check["direction"], check["pass"])
        assert row["observed_frequency"] == pytest.approx(check["observed_frequency"], rel=1e-9, abs=0)
        assert row["observed_log_dec"] == pytest.approx(check["observed_log_dec"], rel=1e-9, abs=0)
        assert row["predicted_log_dec"] == check["predicted_log_dec"]
    assert main(["inspect", str(log)]) == 0
    text = capsys.readouterr().out
    assert "damping check 1: mode 1 (backward) at 300 rad/s" in text
    assert "damping check 2: mode 2 (forward) at 300 rad/s" in text
    assert "the same as the run reported" in text


def test_inspect_a_tampered_damping_check_disagrees(logged, tmp_path, capsys, tampered_copy):
    """Negative control: a copy whose logged observed log decrement of check 1 is changed by 1e-6
    relative no longer agrees with the refit: exit 1, and the text says so."""
    log, _ = logged
    value = rrlog.open_recording(log).static("damping/check1")["observed_log_dec"][0]
    copy = tampered_copy(log, tmp_path / "tampered.rrd", "damping/check1", observed_log_dec=value * (1 + 1e-6))
    assert main(["inspect", str(copy)]) == 1
    assert "DIFFERENT from the log" in capsys.readouterr().out


def test_dashboard_has_the_decay_views():
    """The blueprint's damping row: one time-series view per check showing |q| and its envelope, tabs
    for several; absent without damping checks."""
    layout = rrlog.writer.Layout(damping=[("damping/check1", "decay of mode 1")])
    (view,) = _damping_views(layout)
    assert type(view).__name__ == "TimeSeriesView" and view.name == "decay of mode 1"
    layout.damping.append(("damping/check2", "decay of mode 2"))
    assert len(_damping_views(layout)) == 2
    assert _damping_views(rrlog.writer.Layout()) == []
    default_blueprint(layout)       # builds
