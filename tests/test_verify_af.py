"""The amplification factor of the critical-speed checks (verification.amplification): measured from the
verifier's own run-ups, against 1/(2 zeta) of rotorsim.modal's damped eigenvalue."""
from dataclasses import replace

import pytest

from rotorsim.assembly import assemble
from rotorsim.excitation import Unbalance
from rotorsim.fmu.master import FMUEngine
from rotorsim.io import load_rotor
from rotorsim.modal import modal
from rotorsim.profiles import SpeedProfile
from rotorsim.simulation import RunRequest
from verification import format_report, verify
from verification.amplification import measured_af

DAMPED = "verification/cases/ganguly2016-ex2-damped.toml"
#: The verifier's sweep is sized for the peak speed (Zhi et al.'s shift 1.25 %: eta ~ 1.4 at Q = 50);
#: the AF needs eta << 1 (docs/diagnostics.md, section 4).
SLOW = 1 / 16


@pytest.fixture(scope="module")
def slow_report():
    with FMUEngine() as engine:
        return verify(load_rotor(DAMPED), modes=1, ratios=(1.0,), engine=engine, engine_name="fmu",
                      rate_scale=SLOW, dt=0.1 / 325.0)


def test_slow_runup_af_is_one_over_two_zeta(slow_report):
    """Independent estimate: the damped eigenvalue s of mode 1 (forward) of the damped Example 2 at its
    critical speed gives zeta = -Re s / |s| (~1 %), AF = 1/(2 zeta) (1 + O(zeta^2)) (docs/diagnostics.md,
    section 4); the AF read from the forward 1X track of the check's run-up and run-down agrees within
    5 %.  Why 5 %: at the verifier's own rate (eta ~ 1.4) the sweep broadens the peak and reads AF ~ 36
    (-28 %); at 1/4 of it -6 / -8 %, at 1/8 -2.7 / -4.0 %, at 1/16 (here, eta ~ 0.06) -2.1 / -2.8 %
    (run-up / run-down), the rest being the order tracking's 6-revolution window and the unbalance's
    Omega^2 growth.  The step omega h = 0.1 changes none of these by more than 0.1 %."""
    (check,) = slow_report.checks
    found = modal(assemble(load_rotor(DAMPED)), [check.predicted], modes=4)[0].modes
    s = min((m for m in found if m.direction == "forward"), key=lambda m: abs(m.frequency - check.predicted)).eigenvalue
    zeta = -s.real / abs(s)
    assert zeta == pytest.approx(0.01, rel=0.05)
    doc = check.to_dict()
    assert doc["predicted_af"] == pytest.approx(1 / (2 * zeta), rel=1e-12)
    for af in doc["measured_af_runs"]:
        assert af == pytest.approx(1 / (2 * zeta), rel=0.05), doc
    assert doc["measured_af"] == pytest.approx(sum(doc["measured_af_runs"]) / 2)


def test_af_column_in_the_text_report(slow_report):
    """The table shows measured/predicted AF of each check (the JSON's numbers, one decimal)."""
    (check,) = slow_report.checks
    text = format_report(slow_report)
    assert "AF meas/pred" in text.splitlines()[1]
    assert f"{check.af.measured:.1f}/{check.af.predicted:.1f}" in text.splitlines()[2]


def test_sparse_samples_track_like_every_sample():
    """The verifier samples every 10th step (about 21 samples per whirl revolution at omega h = 0.03);
    its forward 1X track gives the same AF as the track of every step of the same run, to 1e-3: order
    tracking needs only several samples per revolution."""
    model = assemble(load_rotor(DAMPED))
    node = model.rotor.node_at(0.2)
    profile = SpeedProfile.ramp(294.0, 325.0, rate=8.5)
    request = RunRequest.of(model, profile, [Unbalance(0.2, 1e-4)], 0.03 / 325.0, observe=[node], sample_every=1)
    with FMUEngine() as engine:
        every = engine.run(request)
        sparse = engine.run(replace(request, sample_every=10))
    assert len(sparse.t) < len(every.t) / 9
    assert measured_af(sparse, node, 1.0, "forward") == pytest.approx(measured_af(every, node, 1.0, "forward"),
                                                                      rel=1e-3)


def test_verify_json_reports_the_af(slow_report, capsys):
    """`rotorsim verify --json --rate-scale` carries measured_af (the mean of measured_af_runs) and
    predicted_af per check: the library's numbers for the same runs (same engine, rate and step)."""
    import json

    from rotorsim.cli import main

    code = main(["verify", DAMPED, "--modes", "1", "--ratios", "1", "--engine", "fmu", "--rate-scale", str(SLOW),
                 "--dt", str(0.1 / 325.0), "--json", "--no-log"])
    (check,) = json.loads(capsys.readouterr().out)["checks"]
    assert code == 0
    expected = slow_report.checks[0].to_dict()
    for key in ("measured_af", "measured_af_runs", "predicted_af", "af_zeta"):
        assert check[key] == pytest.approx(expected[key], rel=1e-9), key


def test_bad_rate_scale_is_refused():
    """The error names the parameter and the value."""
    from verification import VerificationError

    with pytest.raises(VerificationError, match=r"rate_scale must be > 0 and finite, got -1.0"):
        verify(load_rotor(DAMPED), modes=1, ratios=(1.0,), rate_scale=-1.0)


def test_inspect_measures_the_af_again_from_the_logged_runs(tmp_path, capsys):
    """Independent recomputation: `rotorsim inspect` rebuilds each check's runs from the logged samples
    and measures their AF again (verification.amplification.measured_af): equal to what verify --json
    reported to 1e-9, exit 0; the log's table has the AF column."""
    import json

    from rotorsim import rrlog
    from rotorsim.cli import main

    log = tmp_path / "verify.rrd"
    assert main(["verify", DAMPED, "--modes", "1", "--ratios", "1", "--engine", "fmu", "--log", str(log),
                 "--json"]) == 0
    (reported,) = json.loads(capsys.readouterr().out)["checks"]
    assert main(["inspect", str(log), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    (again,) = doc["recomputed"]["checks"]
    assert doc["agrees"] is True
    assert again["measured_af_runs"] == pytest.approx(reported["measured_af_runs"], rel=1e-9)
    assert again["predicted_af"] == reported["predicted_af"]
    table = rrlog.open_recording(log).static("summary/table")["TextDocument:text"][0]
    assert f"{reported['measured_af']:.1f} / {reported['predicted_af']:.1f}" in table
