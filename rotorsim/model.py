"""The rotor as data: shaft sections, rigid discs, supports and damping.

Every part is a frozen dataclass that checks its own values when it is
made; :class:`Rotor` checks how the parts fit together (discs and supports on
nodes, no rigid-body motion).  Errors are :class:`RotorInputError`, a
``ValueError`` whose ``item`` names the part ("section 2") and whose message
names the key and the value.

Examples
--------
>>> steel = Material(E=2.0e11, rho=7810.0)
>>> rotor = Rotor(
...     name="pinned shaft",
...     sections=(Section(length=0.6, elements=6, material=steel, diameter=0.015),),
...     supports=(Support(at=0.0), Support(at=0.6)),
... )
>>> rotor.n_nodes, round(float(rotor.node_positions[1]), 3)
(7, 0.1)
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING

import numpy as np

from .beam import Beam, check_shear_choice, shear_coefficient
from .bearings import COEFFICIENTS, DIRECT, held, pchip
from .errors import RotorInputError
from .quadrature import mean_along

if TYPE_CHECKING:
    from scipy.interpolate import PchipInterpolator

    from .journal.table import JournalTable

#: Tolerance (m) within which a disc or support position counts as on a node.
NODE_TOLERANCE = 1e-9
#: Ip may exceed 2 Id by this relative roundoff (a thin disc's Ip = 2 Id typed to a few digits).
DISC_INERTIA_RTOL = 1e-9


def _positive(name: str, value: float, allow_zero: bool = False, where: str = "") -> None:
    ok = value >= 0 if allow_zero else value > 0
    if not (math.isfinite(value) and ok):
        bound = ">= 0" if allow_zero else "> 0"
        finite = "" if math.isfinite(value) or math.isnan(value) or not ok else "finite and "
        raise RotorInputError(f"{name} must be {finite}{bound}{where}, got {value!r}")


#: Poisson's ratio when a material gives neither nu nor G (steel; ROSS's and most codes' default).
DEFAULT_NU = 0.3
#: Relative tolerance within which a given G equals E / (2 (1 + nu)) of a given nu.
SHEAR_MODULUS_RTOL = 1e-6


@dataclass(frozen=True)
class Material:
    """Isotropic linear elastic material: Young's modulus E (Pa), density rho (kg/m^3), and Poisson's
    ratio nu or the shear modulus G (Pa) as given (None: not given).  :attr:`poisson` and
    :attr:`shear_modulus` are the values used: each derived from the other by G = E / (2 (1 + nu)),
    nu = :data:`DEFAULT_NU` when neither is given; both given must agree.

    >>> Material(2e11, 7810.0).shear_modulus
    76923076923.07692
    >>> round(Material(2e11, 7810.0, G=8e10).poisson, 6)
    0.25
    """

    E: float
    rho: float
    nu: float | None = None
    G: float | None = None

    def __post_init__(self):
        _positive("E", self.E)
        _positive("rho", self.rho)
        if self.G is not None:
            _positive("G", self.G)
            if not -1 < self.E / (2 * self.G) - 1 < 0.5:
                raise RotorInputError(f"G = {self.G!r} with E = {self.E!r} gives nu = E/(2G) - 1 = "
                                      f"{self.E / (2 * self.G) - 1:.6g}, outside (-1, 0.5)")
        if self.nu is not None:
            nu = self.nu
            if isinstance(nu, bool) or not isinstance(nu, (int, float)) or not (math.isfinite(nu) and -1 < nu < 0.5):
                raise RotorInputError(f"nu must be a finite number in (-1, 0.5), got {nu!r}")
            derived = self.E / (2 * (1 + nu))
            if self.G is not None and abs(self.G - derived) > SHEAR_MODULUS_RTOL * derived:
                raise RotorInputError(f"G = {self.G!r} is inconsistent with E = {self.E!r} and nu = {nu!r}, "
                                      f"which give G = E/(2(1 + nu)) = {derived:.6g}; give one of nu and G")

    @property
    def poisson(self) -> float:
        """Poisson's ratio: nu as given, else E / (2 G) - 1, else :data:`DEFAULT_NU`."""
        if self.nu is not None:
            return float(self.nu)
        return self.E / (2 * self.G) - 1 if self.G is not None else DEFAULT_NU

    @property
    def shear_modulus(self) -> float:
        """G (Pa): as given, else E / (2 (1 + nu))."""
        return float(self.G) if self.G is not None else self.E / (2 * (1 + self.poisson))


#: A section's dimension: one value (uniform) or its values at the left and right ends (linearly tapered).
Dimension = float | tuple[float, float]


def _ends(name: str, value) -> tuple[float, float]:
    """A dimension as its (left, right) end values, each a finite number (checked here, signs by the caller)."""
    if isinstance(value, (list, tuple)):
        if len(value) != 2:
            raise RotorInputError(f"{name} must be a number or [left, right] (a linear taper), "
                                  f"got a list of {len(value)}: {list(value)!r}")
        values = tuple(value)
    else:
        values = (value, value)
    for v in values:
        if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)):
            raise RotorInputError(f"{name} must be a number or [left, right] (a linear taper), got {value!r}")
    return float(values[0]), float(values[1])


def _as_given(name: str, value):
    """A dimension as stored: as given, or a (left, right) tuple of floats for a list (checked)."""
    return _ends(name, value) if isinstance(value, (list, tuple)) else value


@dataclass(frozen=True)
class Section:
    """A span of shaft, divided into equal beam elements.

    Round (``diameter``, optional ``inner_diameter``) or square (``side``);
    both have equal principal second moments, as the complex-coordinate
    model requires.  Each dimension is one number (a uniform section) or its
    values ``[left, right]`` at the section's ends: a linearly tapered section
    (docs/timoshenko.md, "Tapered sections").
    """

    length: float
    elements: int
    material: Material
    diameter: Dimension | None = None
    inner_diameter: Dimension = 0.0
    side: Dimension | None = None
    #: This section's own shear coefficient, a number or a formula's name (overrides the rotor's
    #: ``beam.shear_coefficient``); None: the rotor's.
    shear_coefficient: float | str | None = None

    def __post_init__(self):
        _positive("length", self.length)
        if self.shear_coefficient is not None:
            object.__setattr__(self, "shear_coefficient", check_shear_choice(self.shear_coefficient))
        if not isinstance(self.elements, int) or isinstance(self.elements, bool) or self.elements < 1:
            raise RotorInputError(f"elements must be an integer >= 1, got {self.elements!r}")
        if (self.diameter is None) == (self.side is None):
            raise RotorInputError("give either diameter (round) or side (square), not both or neither")
        for name in ("diameter", "inner_diameter", "side"):
            object.__setattr__(self, name, _as_given(name, getattr(self, name)))
        key = "side" if self.side is not None else "diameter"
        outer = _ends(key, getattr(self, key))
        for end, value in zip(("left", "right"), outer, strict=True):
            _positive(key, value, where=self._at(end))
        if self.side is not None:
            if self.inner_diameter != 0.0:
                raise RotorInputError("inner_diameter applies to round sections, not to square ones")
            return
        inner = _ends("inner_diameter", self.inner_diameter)
        for end, value, out in zip(("left", "right"), inner, outer, strict=True):
            _positive("inner_diameter", value, allow_zero=True, where=self._at(end))
            if value >= out:
                raise RotorInputError(f"inner_diameter must be < diameter = {out!r}{self._at(end)}, got {value!r}")

    def _at(self, end: str) -> str:
        """' at the left end' for a tapered section, '' for a uniform one (messages)."""
        return f" at the {end} end" if self.tapered else ""

    @property
    def tapered(self) -> bool:
        """Whether a dimension differs between the section's ends (a linear taper)."""
        return any(isinstance(v, tuple) and v[0] != v[1] for v in (self.diameter, self.inner_diameter, self.side))

    @property
    def outer_ends(self) -> tuple[float, float]:
        """Outer width (m) at the left and right ends: the diameter of a round section, the side of a square one."""
        width = self.side if self.side is not None else self.diameter
        if width is None:   # __post_init__ refuses a section with neither
            raise RotorInputError("give either diameter (round) or side (square), not both or neither")
        return _ends("diameter", width)

    @property
    def inner_ends(self) -> tuple[float, float]:
        """Inner diameter (m) at the left and right ends (0 for a solid or square section)."""
        return _ends("inner_diameter", self.inner_diameter)

    @property
    def width(self) -> float:
        """Outer width (m) at the section's widest end (its width when uniform)."""
        return max(self.outer_ends)

    def widths(self, xi) -> tuple[np.ndarray, np.ndarray]:
        """Outer and inner width (m) at fractions ``xi`` (0 .. 1) of the section's length: linear between its ends."""
        xi = np.asarray(xi, dtype=float)
        (o0, o1), (i0, i1) = self.outer_ends, self.inner_ends
        return o0 + (o1 - o0) * xi, i0 + (i1 - i0) * xi

    def area_at(self, xi) -> np.ndarray:
        """Cross-section area A (m^2) at fractions ``xi`` of the length."""
        outer, inner = self.widths(xi)
        if self.side is not None:
            return outer**2
        return math.pi / 4 * (outer**2 - inner**2)

    def inertia_at(self, xi) -> np.ndarray:
        """Diametral second moment of area I (m^4) at fractions ``xi`` of the length; the polar one is 2I."""
        outer, inner = self.widths(xi)
        if self.side is not None:
            return outer**4 / 12
        return math.pi / 64 * (outer**4 - inner**4)

    @property
    def area(self) -> float:
        """Cross-section area A (m^2); for a tapered section its mean along the length (volume / length)."""
        return float(mean_along(self.area_at) if self.tapered else self.area_at(0.0))

    @property
    def inertia(self) -> float:
        """Diametral second moment of area I (m^4); for a tapered section its mean along the length."""
        return float(mean_along(self.inertia_at) if self.tapered else self.inertia_at(0.0))

    @property
    def element_length(self) -> float:
        return self.length / self.elements

    @property
    def element_mids(self) -> np.ndarray:
        """The middle of each element, as fractions of the section's length."""
        return (np.arange(self.elements) + 0.5) / self.elements

    def element_kappas(self, beam: Beam) -> np.ndarray:
        """kappa_s of each element, at its mid-element inner / outer ratio (as ROSS's conical element);
        all equal on a uniform section."""
        outer, inner = self.widths(self.element_mids)
        return np.array([self.kappa(beam, r) for r in inner / outer])

    def kappa(self, beam: Beam, ratio: float | None = None) -> float:
        """The shear coefficient kappa_s of this section under ``beam``'s options (its own number first), for
        inner / outer diameter ``ratio`` (default: the ratio of the section's mean inner and outer diameters)."""
        choice = beam.shear_coefficient if self.shear_coefficient is None else self.shear_coefficient
        if ratio is None:
            ratio = sum(self.inner_ends) / sum(self.outer_ends)
        return shear_coefficient(choice, self.material.poisson, square=self.side is not None, ratio=ratio)


@dataclass(frozen=True)
class Disc:
    """A rigid disc at ``at`` (m from the left end): mass (kg), Id and Ip (kg m^2)."""

    at: float
    mass: float
    Id: float
    Ip: float

    def __post_init__(self):
        _positive("at", self.at, allow_zero=True)
        _positive("mass", self.mass, allow_zero=True)
        _positive("Id", self.Id, allow_zero=True)
        _positive("Ip", self.Ip, allow_zero=True)
        if self.Ip > 2 * self.Id * (1 + DISC_INERTIA_RTOL):
            raise RotorInputError(f"Ip = {self.Ip!r} exceeds 2 Id = {2 * self.Id!r}: a rigid disc has Ip <= 2 Id "
                                  "(Id = Ip / 2 + its inertia along the axis); Id and Ip swapped?")


SUPPORT_TYPES = ("pinned", "spring", "bearing", "amb")


def _numbers(name: str, value) -> tuple[float, ...]:
    """A coefficient or speed list as a tuple of floats, every entry finite."""
    values = tuple(value) if isinstance(value, (list, tuple, np.ndarray)) else (value,)
    if not values:
        raise RotorInputError(f"{name} must not be empty")
    for i, v in enumerate(values, 1):
        if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)):
            raise RotorInputError(f"{name} must be a number or a list of numbers, got {v!r}")
        if not math.isfinite(v):
            where = f" (entry {i})" if len(values) > 1 else ""
            raise RotorInputError(f"{name} must be finite, got {v!r}{where}")
    return tuple(float(v) for v in values)


@dataclass(frozen=True)
class BearingTable:
    """The eight real coefficients of a bearing, constant or tabulated against spin speed.

    Convention: f_x = -(kxx x + kxy y) - (cxx x' + cxy y'), f_y = -(kyx x + kyy y) -
    (cyx x' + cyy y'); stiffness in N/m, damping in N s/m, each 0 by default.
    With ``speed`` (rad/s, >= 0, strictly ascending) any coefficient may be a
    tuple of the same length; :meth:`values` interpolates with PCHIP and holds
    the end values outside the table (see :mod:`rotorsim.bearings`).

    >>> BearingTable(kxx=2e6, kyy=1e6).values(100.0)[:2].tolist()
    [2000000.0, 1000000.0]
    >>> BearingTable(kxx=(1e6, 3e6), kyy=1e6, speed=(0.0, 100.0)).values(50.0)[0]
    np.float64(2000000.0)
    """

    kxx: float | tuple[float, ...] = 0.0
    kyy: float | tuple[float, ...] = 0.0
    kxy: float | tuple[float, ...] = 0.0
    kyx: float | tuple[float, ...] = 0.0
    cxx: float | tuple[float, ...] = 0.0
    cyy: float | tuple[float, ...] = 0.0
    cxy: float | tuple[float, ...] = 0.0
    cyx: float | tuple[float, ...] = 0.0
    speed: tuple[float, ...] = ()
    #: Derived once, here: the (8, points) array and its PCHIP curve (None without a speed table).
    _table: np.ndarray = field(init=False, repr=False, compare=False)
    _curve: PchipInterpolator | None = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        speed = _numbers("speed", self.speed) if len(np.atleast_1d(self.speed)) else ()
        if speed:
            self._check_speeds(speed)
        object.__setattr__(self, "speed", speed)
        for name in COEFFICIENTS:
            values = _numbers(name, getattr(self, name))
            if len(values) > 1 and len(values) != len(speed):
                got = f"speed has {len(speed)}" if speed else "no speed table is given"
                raise RotorInputError(f"{name} has {len(values)} values but {got}")
            if name in DIRECT and min(values) < 0:
                raise RotorInputError(f"{name} must be >= 0, got {min(values)!r}")
            object.__setattr__(self, name, values[0] if len(values) == 1 else values)
        points = max(1, len(speed))
        table = np.array([np.broadcast_to(getattr(self, n), (points,)) for n in COEFFICIENTS], dtype=float)
        table.setflags(write=False)
        object.__setattr__(self, "_table", table)
        object.__setattr__(self, "_curve", pchip(np.asarray(speed), table))
        if not max(np.max(self.table[:2], axis=1)) > 0:
            raise RotorInputError("a bearing needs a direct stiffness kxx or kyy > 0")

    @staticmethod
    def _check_speeds(speed: tuple[float, ...]) -> None:
        if len(speed) < 2:
            raise RotorInputError(f"speed must list two or more speeds, got {list(speed)}")
        if speed[0] < 0:
            raise RotorInputError(f"speed must be >= 0, got {speed[0]!r}")
        for a, b in zip(speed[:-1], speed[1:], strict=True):
            if not b > a:
                raise RotorInputError(f"speed must be strictly ascending, got {b!r} after {a!r}")

    @property
    def table(self) -> np.ndarray:
        """The coefficients as a read-only array (8, points), rows in :data:`COEFFICIENTS` order."""
        return self._table

    @property
    def speed_dependent(self) -> bool:
        return bool(self.speed) and bool(np.ptp(self.table, axis=1).any())

    def values(self, speed) -> np.ndarray:
        """The eight coefficients at ``speed`` (scalar or array): shape (8,) or (8, len(speed))."""
        return held(self._curve, self._table, speed)

    @property
    def restrains(self) -> bool:
        """Whether it holds the shaft in both directions (kxx > 0 and kyy > 0 at every tabulated speed)."""
        return bool(np.all(self.table[:2] > 0))

    @property
    def spring(self) -> tuple[float, float] | None:
        """(k, c) when it is an isotropic spring at every speed (kxx = kyy, cxx = cyy, no cross terms)."""
        t = self.table
        if np.ptp(t, axis=1).any() or t[0, 0] != t[1, 0] or t[4, 0] != t[5, 0] or t[[2, 3, 6, 7]].any():
            return None
        return float(t[0, 0]), float(t[4, 0])


@dataclass(frozen=True)
class Support:
    """A support at ``at``: ``pinned`` (z = 0, slope free), ``spring`` (isotropic k N/m, c N s/m),
    ``bearing`` (real coefficients, possibly anisotropic, cross-coupled, speed-dependent:
    :class:`BearingTable`) or ``amb``, a magnetic bearing under PD control: proportional gain
    ``kp`` (N/m), derivative gain ``kd`` (N s/m) and the actuator's negative stiffness ``ks``
    (N/m), force f = -(kp - ks) z - kd z'.  For the eigen analysis an AMB is the spring
    k = kp - ks, c = kd (:attr:`equivalent_k`, :attr:`equivalent_c`); its controller FMU is the
    time-domain truth.  A *digital* AMB (``sample_period`` T > 0, s) samples z and z' every T, filters
    its command kp z + kd z' by a first-order low-pass of cutoff ``lowpass`` (Hz, 0: none) and holds
    it; ks z stays continuous (rotorsim.amb_sampled analyses the sampled loop).

    >>> Support(at=0.0, type="amb", kp=3e5, kd=200.0, ks=1e5).equivalent_k
    200000.0
    """

    at: float
    type: str = "pinned"
    k: float = 0.0
    c: float = 0.0
    bearing: BearingTable | None = None
    kp: float = 0.0
    kd: float = 0.0
    ks: float = 0.0
    #: For a bearing computed from a journal bearing's geometry (a rotor file's ``type = "journal"``):
    #: the :class:`rotorsim.journal.table.JournalTable` its coefficients come from; None otherwise.
    journal: JournalTable | None = field(default=None, compare=False)
    sample_period: float = 0.0
    lowpass: float = 0.0

    def __post_init__(self):
        _positive("at", self.at, allow_zero=True)
        if self.type not in SUPPORT_TYPES:
            raise RotorInputError(f"type must be one of {', '.join(SUPPORT_TYPES)}, got {self.type!r}")
        if self.type != "spring" and (self.k or self.c):
            raise RotorInputError(f"k and c apply to spring supports, not to {self.type} ones")
        if (self.type == "bearing") != (self.bearing is not None):
            raise RotorInputError("bearing coefficients (kxx, kyy, ...) apply to type = \"bearing\" supports, "
                                  f"and such a support needs them; got type {self.type!r}")
        if self.type != "amb" and (self.kp or self.kd or self.ks):
            raise RotorInputError(f"kp, kd and ks apply to amb supports, not to {self.type} ones")
        for name in ("k", "c", "kp", "kd", "ks"):
            _positive(name, getattr(self, name), allow_zero=True)
        if self.type == "amb" and not self.kp > self.ks:
            raise RotorInputError(f"kp must be > ks = {self.ks!r} (kp - ks is the bearing's stiffness), "
                                  f"got {self.kp!r}")
        _positive("sample_period", self.sample_period, allow_zero=True)
        _positive("lowpass", self.lowpass, allow_zero=True)
        if self.type != "amb" and (self.sample_period or self.lowpass):
            raise RotorInputError(f"sample_period and lowpass apply to amb supports, not to {self.type} ones")
        if self.lowpass and not self.sample_period:
            raise RotorInputError(f"lowpass = {self.lowpass!r} Hz is the digital controller's filter: give its "
                                  "sample_period too")
        if self.lowpass and self.lowpass >= 0.5 / self.sample_period:
            raise RotorInputError(f"lowpass = {self.lowpass!r} Hz is at or above the Nyquist frequency "
                                  f"1/(2 sample_period) = {0.5 / self.sample_period:g} Hz")

    @property
    def digital(self) -> bool:
        """Whether it is a digital AMB (a sample period > 0)."""
        return self.sample_period > 0

    @property
    def filter_pole(self) -> float:
        """a = exp(-2 pi lowpass sample_period): its digital controller's low-pass, y_k = a y_{k-1} + (1 - a) u_k
        (0 without one)."""
        return math.exp(-2 * math.pi * self.lowpass * self.sample_period) if self.lowpass else 0.0

    @property
    def equivalent_k(self) -> float:
        """Stiffness (N/m) in the eigen analysis: k of a spring, kp - ks of an AMB, 0 when pinned
        (a bearing's coefficients are in :attr:`bearing`)."""
        return self.kp - self.ks if self.type == "amb" else self.k

    @property
    def equivalent_c(self) -> float:
        """Damping (N s/m) in the eigen analysis: c of a spring, kd of an AMB, 0 when pinned."""
        return self.kd if self.type == "amb" else self.c

    @property
    def restrains(self) -> bool:
        """Whether it holds the shaft laterally (pinned, a spring or AMB with stiffness > 0, a bearing
        with kxx, kyy > 0)."""
        if self.bearing is not None:
            return self.bearing.restrains
        return self.type == "pinned" or self.equivalent_k > 0


@dataclass(frozen=True)
class Damping:
    """Stationary (non-rotating) Rayleigh damping C = alpha M + beta K."""

    alpha: float = 0.0
    beta: float = 0.0

    def __post_init__(self):
        _positive("alpha", self.alpha, allow_zero=True)
        _positive("beta", self.beta, allow_zero=True)


@dataclass(frozen=True)
class Rotor:
    """A rotor: sections left to right, discs and supports on nodes, damping."""

    name: str
    sections: tuple[Section, ...]
    supports: tuple[Support, ...]
    discs: tuple[Disc, ...] = ()
    damping: Damping = field(default_factory=Damping)
    beam: Beam = field(default_factory=Beam)

    def __post_init__(self):
        object.__setattr__(self, "sections", tuple(self.sections))
        object.__setattr__(self, "discs", tuple(self.discs))
        object.__setattr__(self, "supports", tuple(self.supports))
        if not self.sections:
            raise RotorInputError("no [[section]]: a rotor needs at least one shaft section")
        placed: tuple[tuple[str, tuple[Disc | Support, ...]], ...] = (("disc", self.discs),
                                                                       ("support", self.supports))
        for kind, parts in placed:
            for i, part in enumerate(parts, 1):
                self.node_at(part.at, item=f"{kind} {i}")
        for i, section in enumerate(self.sections, 1):
            if self.beam.shear:
                try:
                    section.kappa(self.beam)
                except RotorInputError as err:
                    raise err.within(f"section {i}") from None
        self._check_supported()

    def _check_supported(self) -> None:
        held = {self.node_at(s.at) for s in self.supports if s.restrains}
        if len(held) < 2:
            where = "no supports" if not held else "one support point alone"
            raise RotorInputError(f"not supported: rigid-body motion ({where}; "
                                  "a rotor needs lateral restraint at two or more points)")
        seen: dict[int, int] = {}
        for i, s in enumerate(self.supports, 1):
            node = self.node_at(s.at)
            if node in seen:
                raise RotorInputError(f"at = {s.at!r} is the node of support {seen[node]} too; "
                                      "give each node one support (add spring stiffnesses into one)",
                                      f"support {i}")
            seen[node] = i

    @property
    def length(self) -> float:
        return float(sum(s.length for s in self.sections))

    @property
    def node_positions(self) -> np.ndarray:
        """Axial positions (m) of all nodes, left to right."""
        out, start = [np.zeros(1)], 0.0
        for s in self.sections:   # numpy.linspace(start, end, elements + 1)[1:], its arithmetic without its checks
            end = start + s.length
            inner = np.arange(1, s.elements + 1) * ((end - start) / s.elements) + start
            inner[-1] = end
            out.append(inner)
            start = end
        return np.concatenate(out)

    @property
    def n_nodes(self) -> int:
        return 1 + sum(s.elements for s in self.sections)

    @property
    def n_elements(self) -> int:
        return self.n_nodes - 1

    def node_at(self, at: float, item: str = "") -> int:
        """Index of the node at axial position ``at``.

        Raises
        ------
        RotorInputError
            When ``at`` is not on a node; the message names the nearest nodes.
        """
        x = self.node_positions
        i = int(np.argmin(np.abs(x - at)))
        if abs(x[i] - at) <= NODE_TOLERANCE * max(1.0, self.length):
            return i
        right = int(np.searchsorted(x, at))
        if right == 0 or right == len(x):
            raise RotorInputError(f"at = {at!r} is outside the shaft [0, {self.length:g}] m", item)
        raise RotorInputError(
            f"at = {at!r} is not on a node; nearest nodes are at {x[right - 1]:.6g} m "
            f"(node {right - 1}) and {x[right]:.6g} m (node {right})", item)

    def refined(self, factor: int) -> Rotor:
        """The same rotor with every element split into ``factor`` elements."""
        sections = tuple(replace(s, elements=s.elements * factor) for s in self.sections)
        return replace(self, sections=sections, name=self.name)

    def with_damping(self, damping: Damping) -> Rotor:
        """The same rotor with another stationary damping."""
        return replace(self, damping=damping)

    def with_beam(self, **options) -> Rotor:
        """The same rotor with some beam options changed (``theory="euler-bernoulli"``, ...)."""
        return replace(self, beam=replace(self.beam, **options))
