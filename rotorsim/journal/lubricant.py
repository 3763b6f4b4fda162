"""A lubricant by its ISO viscosity grade: its dynamic viscosity at the film's temperature.

``lubricant = "ISO VG 32"`` with ``temperature`` (deg C) in a journal support
(:class:`rotorsim.journal.spec.JournalBearing`) instead of ``viscosity``:

- the grade's kinematic viscosity at 40 deg C is its number (ISO 3448: the grade is the midpoint,
  in mm^2/s = cSt);
- at 100 deg C the typical value of a mineral oil of that grade (viscosity index about 95 to 100), as
  tabulated in :data:`TYPICAL_100C` (lubesolut.com's ISO VG reference table, "typ. 100 deg C"), or the oil's
  own data-sheet value (``viscosity_100``, cSt);
- between and around them the Walther (ASTM D341) line through the two points,
  log10 log10(nu + 0.7) = A - B log10(T), T in kelvin, valid where nu >= 2 cSt (D341's 0.7 form) and
  here for 0 .. 150 deg C (:data:`TEMPERATURES`);
- the density of a mineral oil, rho(T) = rho_15 (1 - 6.4e-4 (T - 15)) kg/m^3 (``density`` rho_15,
  default 870 kg/m^3 at 15 deg C), and mu = rho nu.

>>> round(dynamic_viscosity("ISO VG 32", 40.0) * 1e3, 4)    # mPa s: 32 cSt x 856.08 kg/m^3
27.3946
"""
from __future__ import annotations

import math
import re

from ..errors import RotorInputError

#: Typical kinematic viscosity (cSt) at 100 deg C of a mineral oil of each ISO VG grade (viscosity index about
#: 95 to 100; lubesolut.com, "Viscosity: industrial reference table", column "typ. 100 deg C").
TYPICAL_100C = {10: 2.5, 15: 3.5, 22: 4.5, 32: 5.5, 46: 6.5, 68: 8.5, 100: 11.4, 150: 14.5, 220: 19.0, 320: 24.5,
                460: 32.0, 680: 42.0, 1000: 55.0, 1500: 74.0}
#: The temperatures (deg C) the Walther line is used over.
TEMPERATURES = (0.0, 150.0)
#: ASTM D341's constant in log log(nu + 0.7), valid for nu >= 2 cSt.
WALTHER = 0.7
MIN_KINEMATIC = 2.0
#: Mineral oil: density at 15 deg C (kg/m^3) and its thermal expansion (1/K).
DENSITY_15C = 870.0
EXPANSION = 6.4e-4
KELVIN = 273.15


def grade_of(name) -> int:
    """The ISO VG number of ``name`` ("ISO VG 32", "VG32", "iso vg 32"), refused with the known grades listed."""
    match = re.fullmatch(r"\s*(?:ISO\s*)?VG\s*(\d+)\s*", str(name), flags=re.IGNORECASE)
    grade = int(match.group(1)) if match else None
    if grade not in TYPICAL_100C:
        known = ", ".join(f"ISO VG {g}" for g in TYPICAL_100C)
        raise RotorInputError(f"lubricant {name!r} is not a known grade (known: {known}); or give viscosity (Pa s)")
    return grade


def kinematic_viscosity(name, temperature: float, viscosity_100: float | None = None) -> float:
    """nu (cSt) of the grade at ``temperature`` (deg C) by the Walther line (module docstring)."""
    grade = grade_of(name)
    low, high = TEMPERATURES
    if not (isinstance(temperature, (int, float)) and not isinstance(temperature, bool)
            and low <= temperature <= high):
        raise RotorInputError(f"temperature must be within {low:g} .. {high:g} deg C (the Walther line's range here), "
                              f"got {temperature!r}")
    nu100 = TYPICAL_100C[grade] if viscosity_100 is None else float(viscosity_100)
    if not (math.isfinite(nu100) and MIN_KINEMATIC <= nu100 < grade):
        raise RotorInputError(f"viscosity_100 must be at least {MIN_KINEMATIC:g} cSt and below the grade's {grade} cSt "
                              f"at 40 deg C, got {viscosity_100!r}")
    (x0, y0), (x1, y1) = [(math.log10(KELVIN + t), math.log10(math.log10(nu + WALTHER)))
                          for t, nu in ((40.0, grade), (100.0, nu100))]
    y = y0 + (y1 - y0) * (math.log10(KELVIN + temperature) - x0) / (x1 - x0)
    nu = 10 ** (10 ** y) - WALTHER
    if nu < MIN_KINEMATIC:
        raise RotorInputError(f"ISO VG {grade} at {temperature:g} deg C: {nu:.3g} cSt is below the {MIN_KINEMATIC:g} "
                              "cSt the Walther line holds for")
    return nu


def density(temperature: float, density_15: float | None = None) -> float:
    """rho (kg/m^3) of a mineral oil at ``temperature`` (deg C), from its density at 15 deg C."""
    rho = DENSITY_15C if density_15 is None else float(density_15)
    if not (math.isfinite(rho) and 500 <= rho <= 1500):
        raise RotorInputError(f"density must be an oil's density at 15 deg C, 500 .. 1500 kg/m^3, got {density_15!r}")
    return rho * (1 - EXPANSION * (temperature - 15.0))


def dynamic_viscosity(name, temperature: float, viscosity_100: float | None = None,
                      density_15: float | None = None) -> float:
    """mu (Pa s) of the grade at ``temperature`` (deg C): rho nu (module docstring)."""
    return density(temperature, density_15) * kinematic_viscosity(name, temperature, viscosity_100) * 1e-6
