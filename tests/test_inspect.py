"""`rotorsim inspect FILE.rrd` recomputes the peak speeds and the verdict from the logged series
alone and gets exactly what the run reported (reference: the run's own --json output)."""
import contextlib
import io
import json
from pathlib import Path

import pytest

from rotorsim import rrlog
from rotorsim.cli import main

ROOT = Path(__file__).resolve().parents[1]
CASE = str(ROOT / "verification/cases/ganguly2016-ex2-damped.toml")


def _run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def verify_run(tmp_path_factory):
    """`verify --modes 1 --ratios 1` (two run-ups of about 40,000 samples each) and its --json."""
    log = tmp_path_factory.mktemp("inspect") / "verify.rrd"
    out = io.StringIO()     # capsys is function-scoped
    with contextlib.redirect_stdout(out):
        code = main(["verify", CASE, "--modes", "1", "--ratios", "1", "--engine", "python", "--json",
                     "--log", str(log)])
    return code, json.loads(out.getvalue()), log


def test_inspect_recomputes_the_verdict_exactly(verify_run, capsys):
    """Reference: the run's own --json output — inspect recomputes every field of the check (observed
    peaks, error, pass, prediction, damping, window, rate, dt) from the logged series and gets it exactly."""
    code, reported, log = verify_run
    assert code == 0 and reported["log"] == str(log)
    code, out, _ = _run(capsys, "inspect", str(log), "--json")
    doc = json.loads(out)
    assert code == 0 and doc["agrees"] is True
    assert doc["command"] == "verify" and doc["status"] == "completed" and doc["rotor"] == reported["rotor"]
    assert doc["recomputed"]["pass"] == reported["pass"] is True
    assert len(doc["recomputed"]["checks"]) == len(reported["checks"]) == 1
    for again, then in zip(doc["recomputed"]["checks"], reported["checks"], strict=False):
        for key in ("observed_up", "observed_down", "observed", "error_pct", "pass", "predicted", "expected_peak",
                    "damping_ratio", "window", "rate", "dt"):
            assert again[key] == then[key], key


def test_inspect_lists_the_series_and_their_samples(verify_run, capsys):
    """Reference: the recording read back by rrlog.open_recording — the sample counts listed for run1's speed
    and amplitude are its length (over 30,000); the expected series, runs, timelines and ids are named."""
    _, reported, log = verify_run
    code, out, _ = _run(capsys, "inspect", str(log), "--json")
    doc = json.loads(out)
    series = {s["name"]: s["samples"] for s in doc["series"]}
    up = rrlog.open_recording(log).runup("run1")
    assert series["runs/run1/speed"] == series["runs/run1/node6/amplitude"] == len(up.t) > 30_000
    assert {"runs/run2/node6/x", "runs/run2/node6/y", "runs/run1/node6/orbit/points", "runs/run1/shape/line",
            "events"} <= set(series)
    assert doc["application_id"] == "rotorsim" and doc["recording_id"].startswith("ganguly2016-ex2-damped-verify-")
    assert doc["runs"] == ["run1", "run2"] and doc["timelines"] == ["time", "spin_speed_mrad_s"]


def test_inspect_text_output(verify_run, capsys):
    """The same recording as the JSON tests: the text form names the recording and the series and gives
    the verdict ("all checks pass", "the same as the run reported")."""
    _, _, log = verify_run
    code, out, _ = _run(capsys, "inspect", str(log))
    assert code == 0
    assert "recording ganguly2016-ex2-damped-verify-" in out and "runs/run1/speed" in out
    assert "all checks pass" in out and "the same as the run reported" in out


def test_inspect_runup_peaks(tmp_path, capsys):
    """Reference: the runup's own --json output — the peak speeds inspect recomputes from a runup log
    equal the reported ones at every observed node."""
    log = tmp_path / "runup.rrd"
    code, out, _ = _run(capsys, "runup", CASE, "--from", "300", "--to", "320", "--rate", "40", "--engine", "python",
                        "--json", "--log", str(log))
    reported = json.loads(out)
    code, out, _ = _run(capsys, "inspect", str(log), "--json")
    doc = json.loads(out)
    assert code == 0 and doc["agrees"] is True and doc["command"] == "runup"
    again = {p["at"]: p["peak_speed"] for p in doc["peaks"]}
    assert again == {n["at"]: n["peak_speed"] for n in reported["nodes"]}
    assert reported["peak_speed"] in again.values()


def test_inspect_a_tampered_log_disagrees(verify_run, tmp_path, capsys, tampered_copy):
    """Negative control: edit the reported run-up peak in a copy of the file (+1 rad/s): inspect's
    recomputation no longer agrees with it, exit 1."""
    _, _, log = verify_run
    peak = rrlog.open_recording(log).static("checks/check1")["observed_up"][0]
    copy = tampered_copy(log, tmp_path / "tampered.rrd", "checks/check1", observed_up=peak + 1.0)
    code, out, _ = _run(capsys, "inspect", str(copy), "--json")
    assert code == 1 and json.loads(out)["agrees"] is False


def test_inspect_errors(tmp_path, capsys):
    """Reference: issue 2 item 2's error rule — a missing file and a file that is not a recording are one
    stderr line each, exit 2, nothing on stdout."""
    code, out, err = _run(capsys, "inspect", str(tmp_path / "missing.rrd"))
    assert code == 2 and out == "" and "no such file" in err and err.count("\n") == 1
    bad = tmp_path / "bad.rrd"
    bad.write_bytes(b"not a recording")
    code, out, err = _run(capsys, "inspect", str(bad))
    assert code == 2 and out == "" and err.startswith("rotorsim: error: ") and err.count("\n") == 1
