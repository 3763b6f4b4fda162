"""Torque-driven steps of a rotor on bearings: the scheme of :mod:`rotorsim.drive.stepper` in real
interleaved coordinates (docs/bearing-time.md, section 1).

A bearing's backward part couples z with conj(z), so the lateral equation is stepped in q = z.view(float)
(:class:`rotorsim.bearing_steps.BearingStepper`, whose matrices this class uses).  Each step is the
torque-driven step of :mod:`rotorsim.drive.stepper`: the prescribed-speed step's matrix at the predicted
speed Omega^p (the bearings' coefficients evaluated there), two right-hand sides (the residual, and its
alpha-derivative: the complex one of the isotropic rotor, viewed as real, since the bearings' terms depend
on alpha only through Omega(alpha), a second-order effect the one Newton step leaves out), and the
linearised spin equation.  The bearings' coefficients are taken at Omega^p, within O(h^2) of the step's
final speed: the scheme stays second order.

The energy balance counts the bearings' forces as work done on the rotor, q'^T (K_b q + C_b q'), beside the
stationary damping's: their cross-coupled stiffness is not conservative, and a speed-dependent stiffness
has no potential.  With an infinitely strong drive the step is the prescribed-speed
:class:`~rotorsim.bearing_steps.BearingStepper` step of the same Omega(t).
"""
from __future__ import annotations

import cmath

import numpy as np

from ..assembly import Model, bearing_terms
from ..bands import step_solve
from ..bearing_steps import KD_REAL, BearingStepper
from ..bearings import real_form
from .curves import Drive
from .stepper import DrivenStepper, SpinState, Unbalances


class DrivenBearingStepper(DrivenStepper):
    """Steps of the coupled lateral-spin equations of a rotor on bearings (module docstring)."""

    def __init__(self, model: Model, drive: Drive, inertia: float, unbalances: Unbalances, weight: np.ndarray,
                 gravity: float, dt: float):
        super().__init__(model, drive, inertia, unbalances, weight, gravity, dt)
        self.real = BearingStepper(model, np.zeros(1))

    def _blocks(self, speed: float) -> tuple[np.ndarray, np.ndarray]:
        """The bearings' real K and C blocks at ``speed`` (flattened, as BearingStepper holds them)."""
        terms = bearing_terms(self.model, np.array([speed]), warn=False)
        kb, cb = real_form(terms.k_f, terms.k_b), real_form(terms.c_f, terms.c_b)
        return kb.reshape(1, -1), cb.reshape(1, -1)

    def _alpha_rhs(self, zs, vs, a, wp, al, h, e) -> np.ndarray:
        """The alpha-derivative of the complex residual (DrivenStepper's coefficients)."""
        cz, cv, ca = self.alpha_coefficients(h)
        r1 = cz * (self.gt @ zs) + cv * (self.gt @ vs) + ca * (self.gt @ a)
        r1[self.unb.dofs] += self.unb.mc * e * self.unbalance_coefficients(wp, al, h)[1]
        return r1

    def start(self, z: np.ndarray, v: np.ndarray, speed: float, angle: float, t: float) -> SpinState:
        real = self.real
        real.blocks = self._state_blocks = self._blocks(speed)
        f, r1, e, gz = self._start_columns(z, speed, angle)
        rhs = np.asfortranarray(np.column_stack([real._rhs(f, speed, 0.0, z, v, 0), r1.view(float)]))
        x = step_solve(real.m.copy(), rhs, KD_REAL)
        a = np.column_stack([x[:, 0].copy().view(complex), x[:, 1].copy().view(complex)])
        return self._started(a, z, v, speed, angle, e, gz, t)

    def step(self, s: SpinState, t1: float, h: float) -> tuple[SpinState, float]:
        real, hh = self.real, h * h / 4
        al = s.accel
        ws, ps = s.speed + (h / 2) * al, s.angle + h * s.speed + hh * al
        wp, pp = ws + (h / 2) * al, ps + hh * al
        e = cmath.exp(1j * pp)
        zs, vs = np.ascontiguousarray(s.z + h * s.v + hh * s.a), np.ascontiguousarray(s.v + (h / 2) * s.a)
        lost = self._power(s, self._state_blocks)
        real.blocks = self._state_blocks = kb, cb = self._blocks(wp)     # the new state's, to O(h^2)
        f = self.weight.copy()
        f[self.unb.dofs] += self.unb.mc * (self.unbalance_coefficients(wp, al, h)[0] * e)
        ab = real._static(h) + (h / 2 * wp + h * h / 8 * al) * real.sg
        ab.ravel()[real.band_at] += (h / 2) * cb[0] + hh * kb[0]
        rhs = np.asfortranarray(np.column_stack([real._rhs(f, wp, al, zs, vs, 0),
                                                 self._alpha_rhs(zs, vs, s.a, wp, al, h, e).view(float)]))
        x = step_solve(ab, rhs, KD_REAL)
        a2 = np.column_stack([x[:, 0].copy().view(complex), x[:, 1].copy().view(complex)])
        a, alpha = self._newton(a2, e, self.gt @ zs, wp, al, h, t1)
        return SpinState(np.column_stack([zs + hh * a, vs + (h / 2) * a, a]), ps + hh * alpha,
                         ws + (h / 2) * alpha, alpha), lost

    def dissipation(self, s: SpinState) -> float:
        """The power the stationary damping and the bearings' forces take from the lateral motion (W)."""
        return self._power(s, self._blocks(s.speed))

    def _power(self, s: SpinState, blocks: tuple[np.ndarray, np.ndarray]) -> float:
        """:meth:`dissipation` with the bearings' blocks given (a step reuses those of its predicted speed, within
        O(h^2) of its final one: the trapezoidal sum of the losses stays second order)."""
        kb, cb = blocks
        q, p = np.ascontiguousarray(s.z).view(float), np.ascontiguousarray(s.v).view(float)
        taken = 0.0
        for i, dof in enumerate(self.real_dofs):
            k, c = kb[0, 4 * i:4 * i + 4].reshape(2, 2), cb[0, 4 * i:4 * i + 4].reshape(2, 2)
            qi, pi = q[2 * dof:2 * dof + 2], p[2 * dof:2 * dof + 2]
            taken += float(pi @ (k @ qi + c @ pi))
        return super().dissipation(s) + taken

    @property
    def real_dofs(self) -> list[int]:
        return [b.dof for b in self.model.bearings]
