"""Will the drive get through?  The quasi-static prediction of a torque-driven run, before it runs.

For a slow drive (its mechanical time J W / T much longer than the lateral damping time) the lateral
motion is its steady synchronous response at each speed, and the vibration takes from the drive the
*resonance torque* (docs/torque-drive.md, section 5)

    T_res(W) = - sum_i me_i W^2 Im( Z_{d_i}(W) e^{-j beta_i} ),

Z the steady forward response at the unbalances' DOF (:class:`rotorsim.response.SteadySolver`, the
forced response's one "system at speed W"); for a Jeffcott rotor T_res = c W |Z|^2.  These are
Kononenko's stationary motions: the rotor can hold any speed where the drive's net torque at full supply,
T(W) - load - drag W, equals T_res(W).  Near each forward critical speed W_c the *margin* is the least
ratio of the net torque to T_res over W_c (1 -+ :data:`WINDOW`), up to where T_res has fallen to half its
peak beyond it (a capture sits near the peak): above 1 a slow drive passes W_c, below
1 it is held where the ratio first falls to 1 (captured).  For a DC motor the margin is the ratio of its
stall torque to the least one that passes, T_s*.

A faster drive passes more easily than this predicts (the amplitude lags the speed): the prediction is
the conservative one.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize_scalar

from ..assembly import Model
from ..excitation import Unbalance
from ..response import SteadySolver
from .curves import Drive

#: Each critical speed's window, as a fraction of it: where its resonance torque matters.
WINDOW = 0.2
#: Grid points over a window before the least ratio is refined.
POINTS = 2001


@dataclass(frozen=True)
class Stationary:
    """The quasi-static prediction at one forward critical speed: the least ratio of the drive's net torque to
    the resonance torque over the window (``margin``), the speed where it is least (``at``), and, when the
    margin is below 1, the speed where a slow drive is held (``held_at``: the first where the ratio is 1);
    ``free_speed``: the drive's own top speed (None: unbounded)."""

    critical: float
    margin: float
    at: float
    held_at: float | None
    free_speed: float | None = None

    @property
    def passes(self) -> bool:
        return self.margin > 1.0

    def to_dict(self) -> dict:
        return {"critical": self.critical, "margin": self.margin, "at": self.at, "held_at": self.held_at,
                "passes": self.passes, "free_speed": self.free_speed}


class _Resonance:
    """T_res of one model and its unbalances at any speeds: the steady solver built once."""

    def __init__(self, model: Model, unbalances: list[Unbalance]):
        self.solver = SteadySolver(model, unbalances)
        self.unbalances = unbalances
        self.dofs = [model.z_dof(model.rotor.node_at(u.at)) for u in unbalances]

    def __call__(self, speeds) -> np.ndarray:
        speeds = np.asarray(speeds, dtype=float)
        forward, _ = self.solver.parts(speeds, self.dofs)
        torque = np.zeros_like(speeds)
        for k, u in enumerate(self.unbalances):
            torque -= u.me * speeds**2 * (forward[:, k] * np.exp(-1j * u.phase)).imag
        return torque


def resonance_torque(model: Model, unbalances: list[Unbalance], speeds) -> np.ndarray:
    """T_res (N m) at ``speeds`` (rad/s): the torque the steady vibration takes from the drive (module docstring)."""
    return _Resonance(model, unbalances)(speeds)


def stationary(model: Model, drive: Drive, unbalances: list[Unbalance], criticals, start: float = 0.0) \
        -> list[Stationary]:
    """The prediction at each forward critical speed above ``start`` that the drive could approach (module
    docstring): the window is cut at the drive's free speed (where its net torque at full supply is zero; the
    ratio is meaningless beyond), and a critical whose window lies above it is never reached."""
    out = []
    resonance = _Resonance(model, unbalances)
    free = drive.free_speed(start)
    top = drive.curve.top_speed() if free is None else free
    for wc in sorted(float(w) for w in criticals):
        if wc <= start:
            continue                    # started above it
        lo, hi = max(start, wc * (1 - WINDOW)), min(top * (1 - 1e-9), wc * (1 + WINDOW))
        if hi <= lo:
            break                       # the drive's own top speed is below this one's window: never reached
        grid = np.linspace(lo, hi, POINTS)
        # A capture is a stationary motion near the resonance's peak: the window ends where the drag has fallen to
        # half its peak beyond it (further on, where the drive's own torque runs out, the rotor settles at the
        # drive's own top speed, which is no capture).
        drag = resonance(grid)
        peak = int(np.argmax(drag))
        beyond = np.flatnonzero(drag[peak:] < 0.5 * drag[peak])
        cut = peak + (int(beyond[0]) if len(beyond) else len(grid) - peak)
        grid, drag = grid[:cut], drag[:cut]
        if len(grid) < 3:
            continue
        ratio = _net(drive, grid) / drag
        i = int(np.argmin(ratio))
        if 0 < i < len(grid) - 1:
            best = minimize_scalar(lambda w: float(_net(drive, np.array([w]))[0] / resonance([w])[0]),
                                   bounds=(grid[i - 1], grid[i + 1]), method="bounded",
                                   options={"xatol": 1e-9 * wc})
            at, margin = float(best.x), float(best.fun)
        else:
            at, margin = float(grid[i]), float(ratio[i])
        held = None
        if margin <= 1.0:
            below = np.flatnonzero(ratio <= 1.0)
            held = float(grid[below[0]])
        out.append(Stationary(wc, margin, at, held, free))
        if margin <= 1.0:
            break                       # held below this one: the next ones are never reached
    return out


def _net(drive: Drive, speeds: np.ndarray) -> np.ndarray:
    """The drive's net torque at full supply at ``speeds`` (N m)."""
    return np.array([drive.full_supply_torque(float(w)) for w in speeds])
