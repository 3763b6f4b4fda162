"""The steady forced response at constant spin speed, in the frequency domain (docs/forced-response.md).

A synchronous force on the rotor at spin speed Omega, f = F e^{j Omega t}
(an unbalance me at phase phi: F = me Omega^2 e^{j phi}; a constant forward
force F0 e^{j phi}) or f = F e^{-j Omega t} (a backward force), gives the
steady whirl z(t) = Z+ e^{j Omega t} + conj(Z-) e^{-j Omega t}, where
[Z+; Z-] solves the (z, conj z) equations for x(t) = X e^{j Omega t}
(:class:`rotorsim.speed_system.HarmonicBands`, coefficients at Omega):

    (K2 + j Omega D2 - Omega^2 M2) [Z+; Z-] = [F_forward; conj(F_backward)].

A force rotating at Omega / n (:class:`~rotorsim.excitation.RatioForce`, F0 e^{j (Omega t / n + phase)})
gives the same at the whirl frequency w = Omega / |n| in place of Omega (gyroscopic terms at Omega,
inertia and damping at w; a backward one, n < 0, in the conj(z) row): z(t) = Z+ e^{j w t} +
conj(Z-) e^{-j w t}.  Several forces of one |n| superpose (one right-hand side).  At a probe node
x(t) = Re(X e^{j Omega t}) with X = Z+ + Z- and y(t) = Re(Y e^{j Omega t})
with Y = -j (Z+ - Z-); the orbit is an ellipse with semi-axes |Z+| + |Z-|
and ||Z+| - |Z-||, whirling forward where |Z+| >= |Z-|, its major axis at
(arg Z+ - arg Z-) / 2 from x.  Phases follow the spin angle: an unbalance at
phase phi pulls along +x when Omega t + phi = 0, and x(t) = |X| cos(Omega t
+ arg X).

Examples
--------
A Jeffcott-like rotor (a heavy disc mid-span of a light shaft on stiff supports), 1 % damping:

>>> from rotorsim.model import Damping, Disc, Material, Rotor, Section, Support
>>> from rotorsim.assembly import assemble
>>> from rotorsim.excitation import Unbalance
>>> rotor = Rotor("jeffcott", (Section(0.6, 6, Material(2e11, 7810.0), diameter=0.02),),
...               supports=(Support(0.0), Support(0.6)), discs=(Disc(0.3, 10.0, 0.0, 0.0),),
...               damping=Damping(alpha=2.0))
>>> r = steady_response(assemble(rotor), [Unbalance(0.3, 1e-4)], [10.0, 1000.0], probes=[0.3])
>>> [f"{a:.3g}" for a in r.probes[0].major]     # far below ~me W^2 / k = 2.87e-8; far above ~me / m
['2.88e-08', '9.63e-06']
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .amb_sampled import digital_ambs
from .assembly import Model, warn_outside_tables
from .errors import InputError
from .excitation import BackwardForce, Excitation, RatioForce, Unbalance
from .sampled_steady import SampledBands
from .speed_system import HarmonicBands

#: An orbit whose backward part is at most this fraction of its forward part is a circle (no tilt).
CIRCLE = 1e-12


@dataclass(frozen=True, eq=False)
class ProbeResponse:
    """The steady orbit at one probe node over the speeds: its forward and backward parts Z+, Z- (m, complex)."""

    at: float
    node: int
    forward_part: np.ndarray
    backward_part: np.ndarray

    @property
    def x(self) -> np.ndarray:
        """X: x(t) = Re(X e^{j Omega t})."""
        return orbit_xy(self.forward_part, self.backward_part)[0]

    @property
    def y(self) -> np.ndarray:
        """Y: y(t) = Re(Y e^{j Omega t})."""
        return orbit_xy(self.forward_part, self.backward_part)[1]

    @property
    def forward(self) -> np.ndarray:
        """|Z+|: the forward circle's radius (m)."""
        return np.abs(self.forward_part)

    @property
    def backward(self) -> np.ndarray:
        """|Z-|: the backward circle's radius (m)."""
        return np.abs(self.backward_part)

    @property
    def major(self) -> np.ndarray:
        """The orbit's major semi-axis |Z+| + |Z-| (m)."""
        return semi_axes(self.forward_part, self.backward_part)[0]

    @property
    def minor(self) -> np.ndarray:
        """The orbit's minor semi-axis ||Z+| - |Z-|| (m)."""
        return semi_axes(self.forward_part, self.backward_part)[1]

    @property
    def tilt_deg(self) -> np.ndarray:
        """The major axis' angle from x, in (-90, 90] degrees; NaN for a circle (|Z-| = 0 to roundoff)."""
        angle = np.degrees(np.angle(self.forward_part) - np.angle(self.backward_part)) / 2
        circle = self.backward <= CIRCLE * self.forward
        return np.where(circle, np.nan, 90.0 - np.mod(90.0 - angle, 180.0))

    @property
    def direction(self) -> list[str]:
        """The orbit's whirl at each speed (:func:`orbit_direction`)."""
        return [orbit_direction(f, b) for f, b in zip(self.forward, self.backward, strict=True)]


def orbit_xy(forward, backward):
    """(X, Y) of the orbit whose parts are Z+ = ``forward``, Z- = ``backward`` (numbers or arrays):
    x(t) = Re(X e^{j w t}), y(t) = Re(Y e^{j w t}), X = Z+ + Z-, Y = -j (Z+ - Z-)."""
    return forward + backward, -1j * (forward - backward)


def semi_axes(forward, backward):
    """(major, minor) semi-axes |Z+| + |Z-| and ||Z+| - |Z-|| of the orbit with parts Z+, Z- (numbers or arrays)."""
    f, b = np.abs(forward), np.abs(backward)
    return f + b, np.abs(f - b)


def orbit_direction(forward: float, backward: float) -> str:
    """"forward" where the forward circle |Z+| is at least the backward one |Z-|, else "backward"."""
    return "forward" if forward >= backward else "backward"


@dataclass(frozen=True, eq=False)
class SteadyResponse:
    """The steady response of a model to ``excitations`` at each of ``speeds`` (rad/s), at its probes."""

    speeds: np.ndarray
    excitations: tuple[Excitation, ...]
    probes: tuple[ProbeResponse, ...]


def _harmonic(excitation: Excitation) -> tuple[float, complex]:
    """(ratio n, complex amplitude) of an excitation rotating at Omega / n: F e^{j Omega t / n} (an unbalance's
    amplitude is me, times Omega^2 by the caller; a backward force's is its conj-row value F0 e^{j phase})."""
    if isinstance(excitation, Unbalance):
        return 1.0, excitation.me * np.exp(1j * excitation.phase)
    if isinstance(excitation, BackwardForce):
        return -1.0, excitation.amplitude * np.exp(1j * excitation.phase)
    if isinstance(excitation, RatioForce):
        value = excitation.amplitude * np.exp(1j * excitation.phase)
        return excitation.ratio, value if excitation.ratio > 0 else np.conj(value)
    raise InputError(f"the steady response takes unbalances and forces rotating at spin speed / n; got {excitation!r}")


def _kind(excitation: Excitation) -> str:
    if isinstance(excitation, Unbalance):
        return "unbalance"
    return "backward force" if isinstance(excitation, BackwardForce) or excitation.ratio < 0 else "force"


def node_dof(model: Model, at: float, what: str) -> tuple[int, int]:
    """(node, free z DOF) of the node at ``at``; an error for a node off the shaft, between nodes or pinned."""
    node = model.rotor.node_at(at, item=what)
    dof = model.z_dof(node)
    if dof is None:
        raise InputError(f"{what}: at = {at:g} m is a pinned support (its displacement is zero)")
    return node, dof


class SteadySolver:
    """The steady synchronous response of one model to one set of excitations, at any spin speeds.

    The right-hand side is built once; each call solves the banded equations at the speeds asked.
    """

    def __init__(self, model: Model, excitations):
        self.model = model
        self.excitations = tuple(excitations)
        if not self.excitations:
            raise InputError("the steady response needs at least one excitation")
        ratios = [_harmonic(e)[0] for e in self.excitations]
        if len({abs(n) for n in ratios}) > 1:
            raise InputError(f"the excitations of one steady response must turn at one frequency (the same |n|: "
                             f"Omega / n), got n = {', '.join(f'{n:g}' for n in ratios)}")
        #: |n|: the response is at whirl frequency Omega / |n| (1 for unbalances and synchronous forces).
        self.ratio = abs(ratios[0])
        #: the (z, conj z) equations at each speed: with digital AMBs the sampled system's (rotorsim.sampled_steady)
        self._bands = SampledBands(model) if digital_ambs(model) else HarmonicBands(model)
        n2 = 2 * model.n_dof
        self._unbalance = np.zeros(n2, dtype=complex)     # times Omega^2
        self._constant = np.zeros(n2, dtype=complex)
        for k, e in enumerate(self.excitations, 1):
            ratio, amplitude = _harmonic(e)
            _, dof = node_dof(model, e.at, f"{_kind(e)} {k}")
            row = 2 * dof if ratio > 0 else 2 * dof + 1       # forward: the z row; backward: the conj(z) row
            (self._unbalance if isinstance(e, Unbalance) else self._constant)[row] += amplitude

    def response(self, speeds, probes=None) -> SteadyResponse:
        """The response at ``speeds`` (rad/s) at the nodes at ``probes`` (m; default :func:`default_probes`)."""
        model = self.model
        speeds = check_speeds(speeds)
        places = default_probes(model) if probes is None else [float(p) for p in probes]
        found = [node_dof(model, at, f"probe {k}") for k, at in enumerate(places, 1)]
        warn_outside_tables(model, speeds)
        forward, backward = self.parts(speeds, [dof for _, dof in found], check_stable=True)
        return SteadyResponse(speeds, self.excitations,
                              tuple(ProbeResponse(at, node, forward[:, k], backward[:, k])
                                    for k, (at, (node, _)) in enumerate(zip(places, found, strict=True))))

    def parts(self, speeds, dofs, frequencies=None, check_stable: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """Z+ and Z- (speeds, len(dofs)) at the free z DOF ``dofs``.

        ``frequencies`` (rad/s, one per speed) replaces the whirl frequency Omega / |n| in the inertia and
        damping terms, the forces and the gyroscopic and bearing terms staying those of the spin speed: the
        steady state of a time integrator whose discrete frequency differs from Omega
        (:mod:`verification.steady`, Newmark's tan(Omega h / 2) warping); with digital AMBs it is the forcing
        frequency of the sampled system.  ``check_stable``: with digital AMBs, an InputError where the sampled
        system is unstable (:class:`rotorsim.sampled_steady.SampledBands`); the continuous equations need none."""
        speeds = np.asarray(speeds, dtype=float)
        whirl = speeds / self.ratio if frequencies is None else np.asarray(frequencies, dtype=float)
        rhs = (speeds[:, None] ** 2 * self._unbalance + self._constant)[:, :, None]
        x = self._bands.solve(speeds, whirl, rhs, check_stable)[:, :, 0]
        dofs = np.asarray(dofs, dtype=np.int64)
        return x[:, 2 * dofs], x[:, 2 * dofs + 1]


def default_probes(model: Model) -> list[float]:
    """Every disc and every support that is not pinned, left to right, once each."""
    rotor = model.rotor
    places = [d.at for d in rotor.discs] + [s.at for s in rotor.supports if s.type != "pinned"]
    nodes = sorted({rotor.node_at(at): at for at in places}.items())
    return [float(rotor.node_positions[node]) for node, _ in nodes]


def check_speeds(speeds) -> np.ndarray:
    """The speeds as a 1-D array: at least one, finite, >= 0."""
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    if speeds.ndim != 1 or not len(speeds):
        raise InputError("the steady response needs at least one spin speed")
    if not np.all(np.isfinite(speeds)) or np.any(speeds < 0):
        raise InputError(f"spin speeds must be finite and >= 0, got {speeds[~np.isfinite(speeds) | (speeds < 0)][0]!r}")
    return speeds


def steady_response(model: Model, excitations, speeds, probes=None) -> SteadyResponse:
    """The steady response to ``excitations`` (unbalances, forward or backward synchronous forces) at
    each spin speed of ``speeds`` (rad/s), at the nodes at ``probes`` (m; default :func:`default_probes`):
    :meth:`SteadySolver.response`.

    Raises
    ------
    InputError
        For an excitation or probe off a node or at a pinned support, no excitation or speed, a speed
        that is negative or not finite, a speed where the undamped system is singular, or, with digital AMBs,
        a speed where the sampled system is unstable (it has no steady response).
    """
    return SteadySolver(model, excitations).response(speeds, probes)


#: Speeds of the steady curve drawn over a run-up's 1X Bode plot.
CURVE_POINTS = 400


def steady_curve(model: Model, excitation: Excitation, at: float, low: float, high: float):
    """(speeds, |Z+|, |Z-|) of the steady response to ``excitation`` at the node at ``at`` over [low, high]
    (rad/s), for drawing over a run-up's 1X tracks; None where it does not exist (an undamped rotor, whose
    steady response is unbounded at its critical speeds, or an empty range)."""
    if not model.damped or not high > low:
        return None
    speeds = np.linspace(low, high, CURVE_POINTS)
    try:
        probe = SteadySolver(model, [excitation]).response(speeds, [at]).probes[0]
    except InputError:
        return None
    return speeds, probe.forward, probe.backward
