"""Journal supports through the chain (docs/journal-bearings.md): a rotor file's geometry becomes a speed
table, the classic oil-whip threshold of a rigid rotor, and bad input.

References not produced by rotorsim: a rigid rotor (4 DOF, its mass and inertias computed here from the
geometry) on the short bearing's closed-form coefficients (Friswell et al. 2010, as in
tests/test_journal_short.py), whose linearised threshold speed this file finds itself; the lever rule
for the bearing loads; the time domain (verify --damping: free runs that decay or grow).
"""
import json
import re
import tomllib
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

from rotorsim.assembly import assemble
from rotorsim.cli import main
from rotorsim.io import rotor_from_dict, rotor_to_toml
from rotorsim.modal import modal
from rotorsim.static import STANDARD_GRAVITY
from tests.test_journal_short import closed_form_coefficients

RHO, LENGTH, DIAMETER, DISC = 7850.0, 0.2, 0.1, (30.0, 0.2, 0.3)
JOURNAL = {"type": "journal", "length": 0.04, "diameter": 0.1, "clearance": 75e-6, "viscosity": 0.01,
           "model": "short"}


def rigid_doc(**journal) -> dict:
    return {"name": "rigid rotor", "material": {"E": 2.1e11, "rho": RHO},
            "section": [{"length": LENGTH, "elements": 4, "diameter": DIAMETER}],
            "disc": [{"at": 0.1, "mass": DISC[0], "Id": DISC[1], "Ip": DISC[2]}],
            "support": [{"at": 0.0, **JOURNAL, **journal}, {"at": LENGTH, **JOURNAL, **journal}]}


def rigid_threshold() -> tuple[float, float]:
    """The linearised threshold speed (rad/s) and whirl ratio of the rigid rotor on two short bearings."""
    shaft = RHO * np.pi * DIAMETER**2 / 4 * LENGTH
    mass = shaft + DISC[0]
    id_ = shaft * (LENGTH**2 / 12 + DIAMETER**2 / 16) + DISC[1]
    ip = shaft * DIAMETER**2 / 8 + DISC[2]
    load = mass * STANDARD_GRAVITY / 2
    j = JOURNAL
    scale = j["viscosity"] * j["diameter"] / 2 * j["length"] * (j["diameter"] / 2 / j["clearance"]) ** 2
    ratio = j["length"] / j["diameter"]

    def matrices(speed):
        w = load / (speed * scale)
        eps = brentq(lambda e: ratio**2 * e * np.sqrt(np.pi**2 * (1 - e * e) + 16 * e * e) / (1 - e * e) ** 2 - w,
                     1e-9, 1 - 1e-9, xtol=1e-15)
        a, b = closed_form_coefficients(eps)
        return load / j["clearance"] * a, load / (j["clearance"] * speed) * b

    def eigenvalues(speed):
        k, c = matrices(speed)
        # q = [x, y, phi_x, phi_y] (centre of mass and slopes); a bearing at s: u = (x + s phi_x, y + s phi_y)
        mm = np.diag([mass, mass, id_, id_])
        kk, cc = np.zeros((4, 4)), np.zeros((4, 4))
        for s in (-LENGTH / 2, LENGTH / 2):
            t = np.array([[1, 0, s, 0], [0, 1, 0, s]])
            kk += t.T @ k @ t
            cc += t.T @ c @ t
        cc[2, 3] += speed * ip       # Id phi_x'' + Omega Ip phi_y' ... (forward precession of a free disc)
        cc[3, 2] -= speed * ip
        a = np.block([[np.zeros((4, 4)), np.eye(4)], [-np.linalg.solve(mm, kk), -np.linalg.solve(mm, cc)]])
        return np.linalg.eigvals(a)

    threshold = brentq(lambda w: eigenvalues(w).real.max(), 300.0, 3000.0, xtol=1e-9)
    growing = eigenvalues(threshold * 1.0001)
    return threshold, float(abs(growing[np.argmax(growing.real)].imag)) / threshold


def rotorsim_growth(speed: float) -> tuple[float, float]:
    """The largest -zeta (growth) of rotorsim's damped modes on the journal table at ``speed``, and the
    frequency of that mode."""
    rotor = rotor_from_dict(rigid_doc(), speed_range=(speed, speed))
    result = modal(assemble(rotor), [speed], 4)[0]
    worst = min(result.modes, key=lambda m: m.damping_ratio)
    return -worst.damping_ratio, worst.frequency


def test_oil_whip_threshold_of_a_rigid_rotor():
    """rotorsim's damped modes on its computed journal tables lose stability within 0.3 % of the
    rigid-rotor linearised theory (the shaft's flexibility, 1e9 N/m against the films' 1e7, makes up the
    rest), whirling forward at about half the spin speed."""
    theory, ratio = rigid_threshold()
    mine = brentq(lambda w: rotorsim_growth(w)[0], 0.8 * theory, 1.2 * theory, xtol=1e-3)
    assert mine == pytest.approx(theory, rel=3e-3)
    assert 0.45 < ratio < 0.55
    assert rotorsim_growth(mine * 1.001)[1] / mine == pytest.approx(ratio, abs=0.01)


@pytest.mark.parametrize("factor, grows", [(0.9, False), (1.1, True)])
def test_threshold_confirmed_in_time(tmp_path, capsys, factor, grows):
    """verify --damping: free runs at 10 % below the threshold decay, 10 % above grow, as predicted."""
    theory, _ = rigid_threshold()
    path = tmp_path / "rigid.toml"
    path.write_text(rotor_to_toml(rotor_from_dict(rigid_doc(), speed_range=(theory * factor,) * 2)))
    status = main(["verify", str(path), "--damping", "--speed", f"{theory * factor:.6f}", "--modes", "2",
                   "--no-log", "--json"])
    doc = json.loads(capsys.readouterr().out)
    assert status == 0 and doc["pass"]
    growth = [c["observed_log_dec"] < 0 for c in doc["checks"]]
    assert any(growth) == grows, doc["checks"]


def test_default_load_is_the_static_share():
    """With the disc off centre the two journal loads follow the lever rule (weight under standard gravity)."""
    doc = rigid_doc(speeds=[500.0, 1000.0])
    doc["disc"][0]["at"] = 0.05
    rotor = rotor_from_dict(doc)
    shaft = RHO * np.pi * DIAMETER**2 / 4 * LENGTH
    left = (shaft / 2 + DISC[0] * 0.75) * STANDARD_GRAVITY
    right = (shaft / 2 + DISC[0] * 0.25) * STANDARD_GRAVITY
    assert rotor.supports[0].journal.load == pytest.approx(left, rel=1e-9)
    assert rotor.supports[1].journal.load == pytest.approx(right, rel=1e-9)
    assert rotor.supports[0].journal.bearing.load_angle == pytest.approx(-90.0)
    again = rotor_from_dict(tomllib.loads(rotor_to_toml(rotor)))
    assert again.supports[0].bearing == rotor.supports[0].bearing


def test_bearing_command(tmp_path, capsys):
    path = tmp_path / "rigid.toml"
    path.write_text(rotor_to_toml(rotor_from_dict(rigid_doc(speeds=[500.0, 1000.0]))))
    status = main(["bearing", str(path), "--at", "0", "--sweep", "200", "2000", "4", "--json",
                   "--out", str(tmp_path / "b.csv")])
    doc = json.loads(capsys.readouterr().out)
    assert status == 0
    keys = {"rotor", "at", "model", "speeds", "sommerfeld", "eccentricity", "attitude_deg", "min_film",
            "power_loss", "coefficients"}
    assert keys <= doc.keys() and doc["model"] == "short"
    assert sorted(doc["coefficients"]) == sorted(["kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy"])
    assert doc["speeds"] == [200.0, 800.0, 1400.0, 2000.0]
    rows = np.loadtxt(tmp_path / "b.csv", delimiter=",", skiprows=2)
    assert rows.shape == (4, 17) and np.allclose(rows[:, 2], doc["eccentricity"])
    assert main(["bearing", str(path), "--at", "0", "--out", str(tmp_path / "b.png")]) == 0
    assert (tmp_path / "b.png").stat().st_size > 10_000
    capsys.readouterr()
    assert main(["bearing", str(path), "--at", "0.1"]) == 2
    assert "no journal support there (journal supports at: 0 m, 0.2 m)" in capsys.readouterr().err


def test_bearing_command_tabulates_only_the_support_asked_for(tmp_path, capsys):
    """The other journal's speeds start below its lift-off speed (any other command refuses the file), and
    the one asked for has none: `bearing` still shows the one asked for, at the speeds given."""
    doc = rigid_doc()
    doc["support"][1]["speeds"] = [0.01, 100.0]
    path = tmp_path / "rotor.toml"
    lines = ["[material]", "E = 2.1e11", "rho = 7850.0", "[[section]]", "length = 0.2", "elements = 4",
             "diameter = 0.1", "[[disc]]", "at = 0.1", "mass = 30.0", "Id = 0.2", "Ip = 0.3"]
    for support in doc["support"]:
        lines += ["[[support]]"] + [f"{k} = {json.dumps(v)}" for k, v in support.items()]
    path.write_text("\n".join(lines) + "\n")
    assert main(["modal", str(path), "--speed", "500"]) == 2
    capsys.readouterr()
    assert main(["bearing", str(path), "--at", "0", "--speed", "500", "--json"]) == 0
    shown = json.loads(capsys.readouterr().out)
    assert shown["speeds"] == [500.0] and 0 < shown["eccentricity"][0] < 1
    assert main(["bearing", str(path), "--at", "0"]) == 2
    assert "support 1 has no speeds = [...]: give --speed or --sweep" in capsys.readouterr().err


def _error(tmp_path, capsys, doc) -> str:
    path = tmp_path / "rotor.toml"
    lines = []
    for key in ("name",):
        lines.append(f'{key} = "{doc[key]}"')
    lines += ["[material]", f"E = {doc['material']['E']}", f"rho = {doc['material']['rho']}"]
    for table in ("section", "disc", "support"):
        for item in doc[table]:
            lines.append(f"[[{table}]]")
            for k, v in item.items():
                lines.append(f"{k} = {json.dumps(v)}")
    path.write_text("\n".join(lines) + "\n")
    status = main(["modal", str(path), "--speed", "1000"])
    out, err = capsys.readouterr()
    assert status == 2 and out == "" and err.count("\n") == 1 and "Traceback" not in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["rotor.toml"]
    return err.removeprefix(f"rotorsim: error: {path}: ").rstrip("\n")


@pytest.mark.parametrize("edit, message", [
    ({"clearance": 0.06}, "support 1: clearance = 0.06 m must be below the journal's radius 0.05 m (a radial "
                          "clearance)"),
    ({"clearance": 5e-8}, "support 1: clearance = 5e-08 m is below 1e-06 of the diameter (1e-07 m): no film "
                          "model holds there"),
    ({"viscosity": -0.01}, "support 1: viscosity must be a finite number > 0, got -0.01"),
    ({"length": 0.0}, "support 1: length must be a finite number > 0, got 0.0"),
    ({"model": "long"}, "support 1: model must be one of finite, short, got 'long'"),
    ({"kxx": 1e6}, "support 1: kxx: not a journal bearing key (valid: length, diameter, clearance, viscosity, "
                   "load, load_angle, model, cavitation, grid, speeds, lubricant, temperature, viscosity_100, "
                   "density)"),
    ({"speeds": [1000.0, 500.0]}, "support 1: speeds must be strictly ascending, got 500.0 after 1000.0"),
    ({"speeds": [0.01, 500.0]}, "support 1: journal bearing: at 0.01 rad/s the film cannot carry the "),
    ({"grid": [60]}, "support 1: grid must be [circumferential, axial] integers >= 4, got [60]"),
    ({"speeds": 100.0}, "support 1: speeds must be a non-empty array of spin speeds (rad/s), got 100.0"),
    ({"speeds": []}, "support 1: speeds must be a non-empty array of spin speeds (rad/s), got []"),
    ({"load": 1e-300, "speeds": [500.0]}, "support 1: journal bearing: the journal's equilibrium did not converge"),
])
def test_bad_journal_input(tmp_path, capsys, edit, message):
    doc = rigid_doc(**edit)
    assert _error(tmp_path, capsys, doc).startswith(message)


def test_missing_key_and_journal_keys_elsewhere(tmp_path, capsys):
    doc = rigid_doc()
    del doc["support"][0]["clearance"]
    assert _error(tmp_path, capsys, doc).startswith("support 1: missing key 'clearance'")
    doc = rigid_doc()
    doc["support"][1] = {"at": LENGTH, "type": "pinned", "clearance": 1e-4}
    assert _error(tmp_path, capsys, doc) == ('support 2: clearance: journal bearing keys apply to type = "journal" '
                                             "supports, not to pinned ones")


def test_lift_off_is_named(tmp_path, capsys):
    """A load the film cannot carry at the lowest tabulated speed: the lift-off speed is named."""
    doc = rigid_doc(speeds=[0.2, 1000.0])
    err = _error(tmp_path, capsys, doc)
    assert "the journal lifts off at" in err and "rad/s (eccentricity ratio 0.95 there)" in err


def test_clearance_ratio_warning(tmp_path, capsys):
    path = tmp_path / "rotor.toml"
    doc = rigid_doc(clearance=0.5e-3, speeds=[1000.0])     # C/R = 10 per mille: a diametral clearance?
    path.write_text(rotor_to_toml(rotor_from_dict(doc)))
    assert main(["modal", str(path), "--speed", "1000"]) == 0
    assert "C/R = 10 per mille of the radius, outside the 0.5 .. 3 per mille" in capsys.readouterr().err


CASE = Path(__file__).parents[1] / "verification" / "cases" / "journal-rotor.toml"


def test_worked_example_loses_stability_near_875_rad_s(capsys):
    """The README's worked example (finite bearings): stable at 850 rad/s, an unstable forward whirl at
    about half the spin speed at 900 rad/s; its JSON says how each journal's table was computed."""
    assert main(["modal", str(CASE), "--speed", "850", "900", "--modes", "2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    low, high = doc["speeds"]
    assert low["stable"] and not high["stable"]
    whirl = min(high["modes"], key=lambda m: m["damping_ratio"])
    assert whirl["direction"] == "forward" and 0.45 < whirl["frequency"] / 900.0 < 0.52
    journal = doc["journals"][0]
    assert journal["model"] == "finite" and journal["cavitation"] == "reynolds" and journal["grid"] == [60, 20]
    assert journal["speeds"][0] == 50.0 and journal["speeds"][-1] == 2000.0     # the file's own speeds
    assert journal["load"] == pytest.approx(doc["journals"][1]["load"], rel=1e-9)


def test_campaign_varies_a_journal(tmp_path):
    """A modal campaign varies the oil's viscosity; each variant's journals are tabulated over its speeds."""
    from rotorsim.campaign.spec import load_campaign
    from rotorsim.campaign.variants import variant_rotor, variants

    rotor = tmp_path / "rotor.toml"
    rotor.write_text(re.sub(r"speeds = \[[^]]*\][^\n]*\n", "", CASE.read_text()))   # tabulated at the campaign's
    (tmp_path / "c.toml").write_text('rotor = "rotor.toml"\nanalysis = "modal"\nspeeds = [800.0, 900.0]\n'
                                     '[[vary]]\nkeys = ["support.1.viscosity", "support.2.viscosity"]\n'
                                     "values = [0.01, 0.02]\n")
    campaign = load_campaign(tmp_path / "c.toml")
    thin, thick = (variant_rotor(campaign, v) for v in variants(campaign))
    assert thin.supports[0].journal.bearing.viscosity == 0.01 and thick.supports[0].journal.bearing.viscosity == 0.02
    # a thicker oil: a larger Sommerfeld number, a smaller eccentricity at the same speed
    assert thick.supports[0].journal.eccentricity[0] < thin.supports[0].journal.eccentricity[0]
    assert thin.supports[0].journal.speeds.tolist()[0] == pytest.approx(800.0)
