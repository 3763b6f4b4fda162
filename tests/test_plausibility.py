"""Plausibility warnings and the missing-whirl-speed report (issue 10 item 1).

References: the plausible ranges the issue states (diameter 0.1 mm .. 5 m and at most 10x
the section's length, E 1e9 .. 1e12 Pa, rho 500 .. 25,000 kg/m^3, disc mass at most 100x the
shaft's, k 1e2 .. 1e12 N/m), each probed with a value on the wrong side; and, for the count of
missing whirl speeds, Sylvester's law of inertia: with K positive definite, the pencil
K Z = omega^2 (M - nG) Z has exactly as many positive omega^2 as M - nG has positive
eigenvalues (counted here with a dense numpy eigvalsh, not by rotorsim's solver).
"""
import json
import warnings
from pathlib import Path

import numpy as np
import pytest

from rotorsim.assembly import assemble
from rotorsim.cli import main
from rotorsim.errors import RotorWarning
from rotorsim.io import load_rotor

CASE = Path("verification/cases/ganguly2016-ex2-m12.toml")


def _variant(tmp_path, old: str, new: str, name: str = "rotor.toml") -> Path:
    text = CASE.read_text()
    assert old in text
    path = tmp_path / name
    path.write_text(text.replace(old, new))
    return path


def _warnings_of(path: Path) -> list[RotorWarning]:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        load_rotor(path)
    return [w.message for w in caught if isinstance(w.message, RotorWarning)]


@pytest.mark.parametrize("diameter", ["15", "40"])
def test_the_two_unit_slips_warn_and_name_the_value(diameter, tmp_path, capsys):
    """The issue's two slips, Example 2 with diameter = 15 and = 40 (mm meant): the CLI exits 0 with
    one warning line for the kind (two sections, one line) naming file, section, value and slip."""
    path = _variant(tmp_path, "diameter = 0.015", f"diameter = {diameter}")
    assert main(["critical", str(path)]) == 0
    err = capsys.readouterr().err
    assert err == (f"rotorsim: warning: {path}: section 1: diameter = {diameter} m on a 0.2 m section: "
                   "millimetres meant?\n")


@pytest.mark.parametrize("old, new, kind, expected", [
    ("E = 2.0e11", "E = 200.0", "E", "E = 200 Pa is outside 1e9 .. 1e12 Pa: GPa meant?"),
    ("rho = 7810.0", "rho = 7.81", "rho", "rho = 7.81 kg/m^3 is outside 500 .. 25000 kg/m^3: g/cm^3 meant?"),
    ("mass = 1.0", "mass = 1000.0", "disc mass", "mass = 1000 kg is 1208 x the shaft's 0.828 kg: grams meant?"),
    ('at = 0.6\ntype = "pinned"', 'at = 0.6\ntype = "spring"\nk = 5.0', "stiffness",
     "k = 5 N/m is outside 1e2 .. 1e12 N/m: N/mm or kN/m meant?"),
    ("length = 0.2\nelements = 4\ndiameter = 0.015", "length = 0.2\nelements = 4\ndiameter = 0.00005",
     "diameter", "diameter = 5e-05 m on a 0.2 m section: outside 0.0001 .. 2 m"),
])
def test_each_range_warns_with_item_value_and_slip(old, new, kind, expected, tmp_path):
    """One value outside each of the issue's ranges gives one RotorWarning of that kind (rho = 7.81 also
    makes the disc 1000x heavier than the shaft: a second kind); the shaft mass in the disc message is
    rho pi d^2/4 L = 7810 pi 0.015^2/4 0.6 = 0.8281 kg (1000 / 0.8281 = 1208), computed by hand."""
    found = {w.kind: w for w in _warnings_of(_variant(tmp_path, old, new))}
    assert set(found) == ({"rho", "disc mass"} if kind == "rho" else {kind})
    assert str(found[kind]).endswith(expected), str(found[kind])


def test_bundled_rotors_give_no_warning():
    """Every rotor file under verification/cases (campaign and drive files aside) is a real machine: no warning."""
    rotors = [p for p in sorted(Path("verification/cases").glob("*.toml"))
              if not p.name.endswith((".campaign.toml", ".drive.toml"))]
    assert len(rotors) >= 5
    for path in rotors:
        assert _warnings_of(path) == [], path


def test_quiet_silences_warnings_but_not_errors(tmp_path, capsys):
    """--quiet (before or after the command) removes warning lines; an error still shows."""
    path = _variant(tmp_path, "diameter = 0.015", "diameter = 15")
    assert main(["critical", str(path), "--quiet"]) == 0
    assert main(["-q", "critical", str(path)]) == 0
    assert capsys.readouterr().err == ""
    assert main(["critical", str(path), "--quiet", "--modes", "99"]) == 2
    assert "error: --modes 99" in capsys.readouterr().err


def _positive_inertia(model, n: float) -> int:
    return int(np.sum(np.linalg.eigvalsh((model.M - n * model.G).toarray()) > 0))


def test_missing_whirl_speeds_counted_and_explained(tmp_path, capsys):
    """Example 2 with the 15 m shaft: at n = +1 the JSON's "missing" equals 4 minus the number of
    positive eigenvalues of M - nG (inertia; capped at 4), and the text says how many and why."""
    path = _variant(tmp_path, "diameter = 0.015", "diameter = 15")
    with pytest.warns(RotorWarning, match="millimetres meant"):
        model = assemble(load_rotor(path))
    assert main(["whirl", str(path), "--ratio", "1", "0.25", "--json", "-q"]) == 0
    rows = json.loads(capsys.readouterr().out)["ratios"]
    for row in rows:
        found = min(4, _positive_inertia(model, row["n"]))
        assert row["missing"] == 4 - found and len(row["whirl_speeds"]) == found
    assert rows[0]["missing"] > 0, "the 15 m shaft must lose modes at n = +1"
    assert main(["critical", str(path), "-q", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["missing"]["forward"] == rows[0]["missing"]
    assert main(["critical", str(path), "-q"]) == 0
    k = rows[0]["missing"]
    assert f"({k} of 4 missing: M - nG is not positive definite at n = +1" in capsys.readouterr().out


def test_default_modes_capped_with_a_note_explicit_is_an_error(tmp_path, capsys):
    """A one-element pinned shaft has 2 DOF (z pinned at both ends, two slopes free): critical gives
    its one mode with a note instead of failing; --modes 2 explicitly is an error, as before. The
    speed is the exact pinned-pinned formula (Euler-Bernoulli, no rotary inertia) within the
    one-element model's known overestimate (< 12 %, cubic-Hermite single element)."""
    path = tmp_path / "one.toml"
    path.write_text('[material]\nE = 2.0e11\nrho = 7810.0\n[[section]]\nlength = 0.6\nelements = 1\n'
                    'diameter = 0.015\n[[support]]\nat = 0.0\n[[support]]\nat = 0.6\n')
    assert main(["critical", str(path), "--json"]) == 0
    out, err = capsys.readouterr()
    assert err == f"rotorsim: note: the model of {path} has 2 DOF: 1 mode instead of the default 4\n"
    (forward,) = json.loads(out)["forward"]
    ei, mu = 2e11 * np.pi * 0.015**4 / 64, 7810 * np.pi * 0.015**2 / 4
    exact = (np.pi / 0.6) ** 2 * np.sqrt(ei / mu)
    assert exact < forward < 1.12 * exact
    assert main(["critical", str(path), "--modes", "2"]) == 2
    assert "ask for at most 1" in capsys.readouterr().err
