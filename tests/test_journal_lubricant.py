"""Lubricant grades (rotorsim.journal.lubricant): the Walther (ASTM D341) line through the grade's two points, the
density's expansion, and a journal support given by its grade and temperature instead of a viscosity.

References: the grade's own numbers (ISO 3448's 40 deg C midpoint, the tabulated typical 100 deg C value) and the
Walther relation evaluated in this file from its published form, log10 log10(nu + 0.7) = A - B log10(T)."""
import math

import pytest

from rotorsim.errors import RotorInputError
from rotorsim.io import rotor_from_dict, rotor_to_toml
from rotorsim.journal.lubricant import TYPICAL_100C, density, dynamic_viscosity, kinematic_viscosity
from rotorsim.journal.spec import JournalBearing


def walther(nu40: float, nu100: float, t: float) -> float:
    """The D341 line through (40 C, nu40) and (100 C, nu100), written out here."""
    b = (math.log10(math.log10(nu40 + 0.7)) - math.log10(math.log10(nu100 + 0.7))) / \
        (math.log10(373.15) - math.log10(313.15))
    a = math.log10(math.log10(nu40 + 0.7)) + b * math.log10(313.15)
    return 10 ** (10 ** (a - b * math.log10(273.15 + t))) - 0.7


@pytest.mark.parametrize("grade", [22, 32, 46, 68, 100])
def test_walther_line_through_the_grades_points(grade):
    name = f"ISO VG {grade}"
    assert kinematic_viscosity(name, 40.0) == pytest.approx(grade, rel=1e-13)
    assert kinematic_viscosity(name, 100.0) == pytest.approx(TYPICAL_100C[grade], rel=1e-13)
    for t in (20.0, 55.0, 80.0, 120.0):
        assert kinematic_viscosity(name, t) == pytest.approx(walther(grade, TYPICAL_100C[grade], t), rel=1e-12)
    temps = [10.0 * k for k in range(0, 16)]
    values = [kinematic_viscosity(name, t) for t in temps]
    assert all(b < a for a, b in zip(values, values[1:], strict=False))


def test_dynamic_viscosity_and_density():
    assert density(15.0) == 870.0 and density(65.0) == pytest.approx(870.0 * (1 - 6.4e-4 * 50))
    mu = dynamic_viscosity("VG 46", 60.0, viscosity_100=6.8, density_15=880.0)
    assert mu == pytest.approx(880.0 * (1 - 6.4e-4 * 45) * walther(46, 6.8, 60.0) * 1e-6, rel=1e-12)


def test_journal_by_grade_equals_journal_by_viscosity():
    by_grade = JournalBearing(0.04, 0.1, 75e-6, lubricant="ISO VG 32", temperature=50.0)
    assert by_grade.viscosity == pytest.approx(dynamic_viscosity("ISO VG 32", 50.0), rel=1e-15)
    assert by_grade.as_dict()["lubricant"] == "ISO VG 32"
    doc = {"name": "r", "material": {"E": 2.1e11, "rho": 7850.0}, "section": [{"length": 0.2, "elements": 4,
           "diameter": 0.1}], "support": [{"at": 0.0, "type": "journal", "length": 0.04, "diameter": 0.1,
           "clearance": 75e-6, "lubricant": "ISO VG 32", "temperature": 50.0, "load": 500.0, "model": "short",
           "speeds": [100.0, 200.0]}, {"at": 0.2}]}
    rotor = rotor_from_dict(doc)
    again = rotor_from_dict(__import__("tomllib").loads(rotor_to_toml(rotor)))     # written with the viscosity
    assert again.supports[0].journal.bearing.viscosity == pytest.approx(by_grade.viscosity, rel=1e-15)


@pytest.mark.parametrize("kwargs, message", [
    ({"lubricant": "ISO VG 33", "temperature": 50.0}, "not a known grade (known: ISO VG 10, ISO VG 15"),
    ({"lubricant": "ISO VG 32"}, "needs the film's temperature"),
    ({"lubricant": "ISO VG 32", "temperature": 180.0}, "within 0 .. 150 deg C"),
    ({"lubricant": "ISO VG 10", "temperature": 140.0}, "below the 2 cSt the Walther line holds for"),
    ({"lubricant": "ISO VG 32", "temperature": 50.0, "viscosity": 0.02}, "not both"),
    ({"temperature": 50.0, "viscosity": 0.02}, "belong to a lubricant"),
    ({}, "give viscosity (Pa s) or lubricant"),
    ({"lubricant": "ISO VG 32", "temperature": 50.0, "viscosity_100": 40.0}, "below the grade's 32 cSt"),
])
def test_bad_lubricant_input(kwargs, message):
    with pytest.raises(RotorInputError, match=message.replace("(", r"\(").replace(")", r"\)").replace(".", r"\.")):
        JournalBearing(0.04, 0.1, 75e-6, **kwargs)
