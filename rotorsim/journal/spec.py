"""A plain cylindrical journal bearing as the rotor file gives it: geometry, lubricant, load, model.

``[[support]]`` with ``type = "journal"`` (docs/journal-bearings.md, "Rotor file"):

- ``length``, ``diameter``, ``clearance`` (radial) in m, ``viscosity`` in Pa s (the film's dynamic
  viscosity at its operating temperature), or instead ``lubricant = "ISO VG 32"`` ... with the film's
  ``temperature`` (deg C) and optionally the oil's ``viscosity_100`` (cSt at 100 deg C) and ``density``
  (kg/m^3 at 15 deg C): the viscosity by the grade's Walther line (:mod:`rotorsim.journal.lubricant`);
- ``load`` (N, static; default: this support's share of the rotor's weight under standard gravity,
  :mod:`rotorsim.journal.support`) and ``load_angle`` (deg from +x, the load's direction; default -90:
  gravity along -y);
- ``model = "finite" | "short"`` (default finite: the finite-length Reynolds equation;
  short: Ocvirk's short bearing), ``cavitation = "reynolds" | "gumbel"`` (finite only; default reynolds,
  the Swift-Stieber condition), ``grid = [circumferential, axial]`` (finite only; default [60, 20]);
- ``speeds = [...]`` (rad/s, ascending, > 0): where to tabulate the coefficients; default: the
  command's speed range.

Every value is checked when the bearing is made; errors are :class:`~rotorsim.errors.RotorInputError`
naming the key and the value (an unusual clearance ratio is warned of by :mod:`rotorsim.plausibility`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import RotorInputError

MODELS = ("finite", "short")
CAVITATION = ("reynolds", "gumbel")
DEFAULT_GRID = (60, 20)
#: A radial clearance ratio C / R outside this range is warned of (plain bearings: 0.5 .. 3 per mille).
CLEARANCE_RATIO_WARN = (0.5e-3, 3e-3)
#: Below this fraction of the diameter the clearance is refused (no film model holds there).
CLEARANCE_MIN = 1e-6
#: The rotor-file keys of a journal support (besides at and type).
KEYS = ("length", "diameter", "clearance", "viscosity", "load", "load_angle", "model", "cavitation", "grid",
        "speeds", "lubricant", "temperature", "viscosity_100", "density")


def _finite_positive(name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (math.isfinite(value) and value > 0):
        raise RotorInputError(f"{name} must be a finite number > 0, got {value!r}")
    return float(value)


def _choice(name: str, value, valid: tuple[str, ...]) -> str:
    if value not in valid:
        raise RotorInputError(f"{name} must be one of {', '.join(valid)}, got {value!r}")
    return value


@dataclass(frozen=True)
class JournalBearing:
    """A plain cylindrical journal bearing (see the module docstring); SI units, ``load_angle`` in degrees."""

    length: float
    diameter: float
    clearance: float
    viscosity: float | None = None
    load: float | None = None
    load_angle: float = -90.0
    model: str = "finite"
    cavitation: str = "reynolds"
    grid: tuple[int, int] = DEFAULT_GRID
    speeds: tuple[float, ...] = ()
    lubricant: str | None = None
    temperature: float | None = None
    viscosity_100: float | None = None
    density: float | None = None

    def __post_init__(self):
        self._resolve_viscosity()
        for name in ("length", "diameter", "clearance", "viscosity"):
            object.__setattr__(self, name, _finite_positive(name, getattr(self, name)))
        if self.load is not None:
            object.__setattr__(self, "load", _finite_positive("load", self.load))
        angle = self.load_angle
        if isinstance(angle, bool) or not isinstance(angle, (int, float)) or not math.isfinite(angle):
            raise RotorInputError(f"load_angle must be a finite number (deg), got {angle!r}")
        _choice("model", self.model, MODELS)
        _choice("cavitation", self.cavitation, CAVITATION)
        grid = tuple(self.grid)
        if len(grid) != 2 or any(isinstance(n, bool) or not isinstance(n, int) or n < 4 for n in grid):
            raise RotorInputError(f"grid must be [circumferential, axial] integers >= 4, got {list(grid)!r}")
        object.__setattr__(self, "grid", grid)
        if not isinstance(self.speeds, (list, tuple)):
            raise RotorInputError(f"speeds must be an array of spin speeds (rad/s), got {self.speeds!r}")
        speeds = tuple(_finite_positive("speeds", s) for s in self.speeds)
        for a, b in zip(speeds, speeds[1:], strict=False):
            if not b > a:
                raise RotorInputError(f"speeds must be strictly ascending, got {b!r} after {a!r}")
        object.__setattr__(self, "speeds", speeds)
        radius = self.diameter / 2
        if self.clearance >= radius:
            raise RotorInputError(f"clearance = {self.clearance!r} m must be below the journal's radius "
                                  f"{radius!r} m (a radial clearance)")
        if self.clearance < CLEARANCE_MIN * self.diameter:
            raise RotorInputError(f"clearance = {self.clearance!r} m is below {CLEARANCE_MIN:g} of the diameter "
                                  f"({CLEARANCE_MIN * self.diameter:g} m): no film model holds there")

    def _resolve_viscosity(self) -> None:
        """``viscosity`` from ``lubricant`` at ``temperature`` (exactly one of the two ways)."""
        grade_keys = [k for k in ("temperature", "viscosity_100", "density") if getattr(self, k) is not None]
        if self.lubricant is None:
            if grade_keys:
                raise RotorInputError(f"{', '.join(grade_keys)}: belong to a lubricant = \"ISO VG ...\" grade")
            if self.viscosity is None:
                raise RotorInputError("give viscosity (Pa s) or lubricant = \"ISO VG ...\" with its temperature")
            return
        if self.temperature is None:
            raise RotorInputError(f"lubricant {self.lubricant!r} needs the film's temperature (deg C)")
        from .lubricant import dynamic_viscosity
        mu = dynamic_viscosity(self.lubricant, self.temperature, self.viscosity_100, self.density)
        if self.viscosity is not None and not math.isclose(self.viscosity, mu, rel_tol=1e-12):
            # (a copy of a resolved bearing, dataclasses.replace, carries its own grade's viscosity)
            raise RotorInputError("give viscosity or lubricant, not both (the grade's viscosity comes from its "
                                  "temperature)")
        object.__setattr__(self, "viscosity", mu)

    @property
    def carried(self) -> float:
        """The load (N) once resolved (:func:`rotorsim.journal.support.loaded` sets a default one)."""
        if self.load is None:
            raise RotorInputError("the journal bearing's load is not resolved (rotorsim.journal.support.loaded)")
        return float(self.load)

    @property
    def radius(self) -> float:
        return self.diameter / 2

    @property
    def mu(self) -> float:
        """The film's dynamic viscosity (Pa s): ``viscosity``, resolved from the lubricant grade where given."""
        assert self.viscosity is not None          # set in __post_init__
        return self.viscosity

    @property
    def clearance_ratio(self) -> float:
        """C / R (:mod:`rotorsim.plausibility` warns outside :data:`CLEARANCE_RATIO_WARN`)."""
        return self.clearance / self.radius

    @property
    def force_scale(self) -> float:
        """mu R L (R / C)^2 (N s): the film force is Omega times this times the dimensionless f."""
        return self.mu * self.radius * self.length * (self.radius / self.clearance) ** 2

    def as_dict(self) -> dict:
        """The bearing as JSON and logs record it (load None: not given)."""
        return {"length": self.length, "diameter": self.diameter, "clearance": self.clearance,
                "viscosity": self.viscosity, "load": self.load, "load_angle": self.load_angle, "model": self.model,
                "cavitation": self.cavitation if self.model == "finite" else None,
                "grid": list(self.grid) if self.model == "finite" else None, "speeds": list(self.speeds),
                "lubricant": self.lubricant, "temperature": self.temperature}
