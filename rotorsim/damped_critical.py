"""Damped synchronous critical speeds, on any supports: where a damped mode's whirl frequency equals the spin.

The damped modes at spin speed Omega (:func:`rotorsim.modal.modal`) have damped
frequencies omega_1(Omega) <= omega_2(Omega) <= ...; the k-th smallest of
continuous functions is continuous, so each root of omega_k(Omega) - Omega is
a damped synchronous critical speed (Im s = Omega): the spin at which mode k
whirls once per revolution.  Unlike the undamped critical speeds of
:mod:`rotorsim.synchronous` they exist for cross-coupled bearings too, and they
take every damping into account (Rayleigh, supports, bearings with their cross
terms, magnetic bearings' kd), as ROSS's ``run_critical_speed`` does.  With digital
AMBs they are the sampled system's (:func:`rotorsim.amb_sampled.damped_modes`): its
roots' frequencies are those the machine whirls at; each shape is then the continuous
model's mode nearest the sampled root.

Roots are bracketed on a grid of speeds (:data:`POINTS` from 0 to a top that is
doubled until ``count`` roots are found, at most :data:`DOUBLINGS` times; the
first top is twice the count-th frequency at rest) and refined by Brent's
method.  Modes of damping ratio at least :data:`HEAVY_DAMPING_RATIO` (they
decay within a cycle) and the real roots (overdamped motion) take no part:
they have no resonance.  Each critical speed reports its mode there (damping
ratio, log decrement, whirl direction from the forward fraction) and its shape,
the null vector of the equations at the root (:func:`mode_shape`).

Examples
--------
>>> from rotorsim.io import load_rotor
>>> from rotorsim.assembly import assemble
>>> model = assemble(load_rotor("verification/cases/ganguly2016-ex2-damped.toml"))
>>> [(round(c.speed, 2), c.direction) for c in damped_critical_speeds(model, 2)]
[(294.23, 'backward'), (309.31, 'forward')]
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from .amb_sampled import damped_modes
from .assembly import Model
from .errors import InputError
from .modal import HEAVY_DAMPING_RATIO, DampedMode
from .speed_system import SpeedSystem, whirls

#: Speeds of the bracketing grid, and how often its top may double.
POINTS = 48
DOUBLINGS = 4
#: Relative tolerance of each root.
RTOL = 1e-12


@dataclass(frozen=True, eq=False)
class DampedCritical:
    """One damped synchronous critical speed (rad/s), its mode there and the mode's shape (free DOF of z,
    or of [z; conj z] on anisotropic bearings: ``forward`` and ``backward`` parts)."""

    speed: float
    mode: DampedMode
    forward: np.ndarray
    backward: np.ndarray

    @property
    def direction(self) -> str:
        return self.mode.direction

    def station(self, model: Model) -> float:
        """The axial position (m) of the node where the mode's orbit |Z+| + |Z-| is largest."""
        z_forward, _ = model.expand(self.forward)
        z_backward, _ = model.expand(self.backward)
        return float(model.node_positions[int(np.argmax(np.abs(z_forward) + np.abs(z_backward)))])

    def to_dict(self) -> dict:
        m = self.mode
        return {"speed": self.speed, "direction": m.direction, "forward_fraction": m.forward_fraction,
                "damping_ratio": m.damping_ratio, "log_dec": m.log_dec, "stable": m.stable}


def _resonant(modes) -> list[DampedMode]:
    """The modes with a resonance: damping ratio below :data:`HEAVY_DAMPING_RATIO`, by damped frequency."""
    return sorted((m for m in modes if m.damping_ratio < HEAVY_DAMPING_RATIO), key=lambda m: m.frequency)


def _kth(values: list[float], k: int) -> float:
    """The k-th of ``values``; +inf where there are fewer (a mode that became heavily damped is above any speed)."""
    return values[k] if k < len(values) else np.inf


def mode_shape(model: Model, speed: float, s: complex, doubled: bool) -> tuple[np.ndarray, np.ndarray]:
    """The (forward, backward) parts of the mode of root ``s`` at ``speed``: two steps of inverse iteration
    on the equations' operator at s (sparse LU; it is singular to rounding at a root)."""
    pencil = sp.csc_array(SpeedSystem.of(model, speed, doubled).pencil(s))
    n = pencil.shape[0]
    try:
        lu = sla.splu(pencil)
    except RuntimeError:   # an exact zero pivot: step off the root by rounding
        lu = sla.splu(sp.csc_array(pencil + 4 * np.finfo(float).eps * abs(pencil).max() * sp.identity(n)))
    x = np.ones(n, dtype=complex)
    for _ in range(2):
        x = lu.solve(x)
        x /= np.linalg.norm(x)
    m = model.n_dof
    return (x[:m], x[m:]) if doubled else (x, np.zeros(m, dtype=complex))


def damped_critical_speeds(model: Model, count: int = 4) -> tuple[DampedCritical, ...]:
    """The ``count`` lowest damped synchronous critical speeds, ascending (fewer if the modes run out).

    Raises InputError for ``count`` < 1.
    """
    from scipy.optimize import brentq  # here: scipy.optimize is slow to import

    if count < 1:
        raise InputError(f"count must be >= 1, got {count}")
    asked = min(count + 4, model.n_dof - 1)

    def frequencies(speed: float) -> list[float]:
        return [m.frequency for m in _resonant(damped_modes(model, speed, asked))]

    at_rest = frequencies(0.0)
    if not at_rest:
        return ()
    top = 2 * at_rest[min(count, len(at_rest)) - 1]
    roots: list[tuple[float, int]] = []          # (speed, k): branch k crosses the line there
    for _ in range(DOUBLINGS + 1):
        grid = np.linspace(0.0, top, POINTS)
        values = [frequencies(w) for w in grid]
        roots = []
        for k in range(min(len(v) for v in values)):
            gap = np.array([v[k] for v in values]) - grid
            for i in np.flatnonzero((gap[:-1] > 0) & (gap[1:] <= 0)):
                roots.append((float(brentq(lambda w, k=k: _kth(frequencies(w), k) - w, grid[i], grid[i + 1],
                                           xtol=1e-300, rtol=RTOL)), k))
        if len(roots) >= count:
            break
        top *= 2
    found: list[DampedCritical] = []
    for w, _ in sorted(roots)[:count]:
        # the mode whirling at w; of a degenerate pair (forward and backward alike: two roots at one speed)
        # the one not yet taken
        taken = {c.direction for c in found if abs(c.speed - w) <= 1e-9 * w}
        nearest = sorted(_resonant(damped_modes(model, w, asked)), key=lambda m: abs(m.frequency - w))
        mode = next((m for m in nearest if m.direction not in taken), nearest[0])
        found.append(DampedCritical(w, mode, *mode_shape(model, w, mode.eigenvalue, not model.is_isotropic)))
    return tuple(found)


#: How far from the guess (relative) :func:`damped_critical_near` looks for the root, step by step.
BRACKETS = (0.02, 0.05, 0.1, 0.2, 0.4, 0.8)


def damped_critical_near(model: Model, guess: float, ratio: float = 1.0, direction: str | None = None,
                         modes: int = 8) -> DampedCritical | None:
    """The damped critical speed of ratio n (``ratio``) of the mode whirling in ``direction`` (any if None) whose
    frequency at the spin ``guess`` is nearest guess / |n|: the spin Omega at which that mode's frequency is
    Omega / |n|.  The mode is followed as the j-th lowest resonant mode of its direction (a continuous
    function of the spin), among the ``modes`` lowest; the root is bracketed on the side of the guess where
    it lies, at most :data:`BRACKETS` away, and refined by Brent's method.  None where none is bracketed."""
    from scipy.optimize import brentq  # here: scipy.optimize is slow to import

    scale = abs(ratio)

    def branch(speed: float) -> list[DampedMode]:
        return [m for m in _resonant(damped_modes(model, speed, modes))
                if whirls(m.direction, direction)]

    start = branch(guess)
    if not start:
        return None
    j = int(np.argmin([abs(m.frequency - guess / scale) for m in start]))

    def gap(speed: float) -> float:
        return scale * _kth([m.frequency for m in branch(speed)], j) - speed

    inner, g_inner = guess, gap(guess)
    side = 1.0 if g_inner > 0 else -1.0          # the mode is above the line: the root is at a higher spin
    for half in BRACKETS:
        outer = guess * (1 + side * half)
        g_outer = gap(outer)
        if np.isfinite(g_outer) and g_inner * g_outer <= 0:
            root = float(brentq(gap, *sorted((inner, outer)), xtol=1e-300, rtol=RTOL))
            mode = branch(root)[j]
            return DampedCritical(root, mode, *mode_shape(model, root, mode.eigenvalue, not model.is_isotropic))
        inner, g_inner = outer, g_outer
    return None
