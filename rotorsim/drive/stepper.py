"""One step of a torque-driven run: the lateral motion and the spin, integrated together.

The equations (docs/torque-drive.md; J = the rotor's and the motor's polar inertia, u_i = e^{j(phi + beta_i)}
for each unbalance me_i at phase beta_i on the z DOF d_i)::

    M z'' + (C - j Omega G) z' + (K - (j/2) Omega' G) z = F_w + sum_i me_i (Omega^2 - j Omega') u_i e_{d_i}
    J Omega' = T(Omega, t) - sum_i me_i Im(z''_{d_i} conj(u_i)) + (1/2) Im(z^H G z'') - g sum_i me_i cos(phi + beta_i)

with T = motor - load - drag Omega (:meth:`rotorsim.drive.curves.Drive.net_torque`), phi' = Omega.  The
lateral line is the prescribed-speed model's (rotorsim.transient) with Omega and Omega' now unknowns;
the spin line is Lagrange's equation for phi: the unbalance's reaction torque, the tilts' share of the
spin momentum (-(1/2) Im(z^H G z')) and the unbalance's weight.

The scheme is Newmark's average acceleration on (z, phi) together.  With the state (z, v, a) and
(phi, Omega, alpha = Omega') at t_k and the step h::

    z* = z + h v + h^2/4 a,  v* = v + h/2 a,  Omega* = Omega + h/2 alpha,  phi* = phi + h Omega + h^2/4 alpha

and at t_{k+1} = t_k + h the unknowns a_1, alpha_1 satisfy both lines with z = z* + h^2/4 a_1,
v = v* + h/2 a_1, Omega = Omega* + h/2 alpha_1, phi = phi* + h^2/4 alpha_1.  They are solved by one
Newton step from the prediction alpha_1 = alpha_k (linearly implicit, as a Rosenbrock method):

1. the lateral line at the predicted (Omega^p, phi^p) is the prescribed-speed step's (the same matrix
   S = M + h/2 (C - j Omega^p G) + h^2/4 (K - (j/2) alpha^p G)), solved for two right-hand sides at
   once: a^p, and a_alpha = da/dalpha (the alpha-derivative of the lateral residual, with G a taken at
   a_k in its O(h^2) part);
2. the spin line, linear in a = a^p + d a_alpha and with T linearised in Omega (dT/dOmega h/2), gives
   d; then a_1 = a^p + d a_alpha, alpha_1 = alpha_k + d.

A step costs one banded LU with two right-hand sides.  Where alpha does not change (a drive whose
torque exactly balances J times a constant acceleration, J large) the prediction is exact, d = 0, and
the step is the prescribed-speed step of the same Omega(t): an infinitely strong drive gives the
prescribed-speed run.  The error of the one Newton step is O(h^2 (alpha_1 - alpha_k)) = O(h^3) per
step: the scheme stays second order.
"""
from __future__ import annotations

import cmath
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from ..assembly import Model
from ..transient import Stepper
from .curves import Drive


@dataclass(frozen=True)
class Unbalances:
    """The unbalances of a run gathered per z DOF: ``dofs`` (unique) and ``mc`` = sum of me e^{j beta} there
    (kg m, complex): sum_i me_i e^{j(phi + beta_i)} at a DOF is mc e^{j phi}, and so are all their terms."""

    dofs: np.ndarray
    mc: np.ndarray

    @classmethod
    def of(cls, dofs, me, phase) -> Unbalances:
        unique, where = np.unique(np.asarray(dofs, dtype=int), return_inverse=True)
        mc = np.zeros(len(unique), dtype=complex)
        np.add.at(mc, where, np.asarray(me, dtype=float) * np.exp(1j * np.asarray(phase, dtype=float)))
        return cls(unique, mc)


@dataclass
class SpinState:
    """The state of a torque-driven run at one time: x = [z, v, a] (free DOF, columns) and phi, Omega, alpha."""

    x: np.ndarray
    angle: float
    speed: float
    accel: float

    @property
    def z(self) -> np.ndarray:
        return self.x[:, 0]

    @property
    def v(self) -> np.ndarray:
        return self.x[:, 1]

    @property
    def a(self) -> np.ndarray:
        return self.x[:, 2]


class DrivenStepper:
    """Steps of the coupled lateral-spin equations (module docstring)."""

    def __init__(self, model: Model, drive: Drive, inertia: float, unbalances: Unbalances, weight: np.ndarray,
                 gravity: float, dt: float):
        self.base = Stepper(model, dt)
        self.model, self.drive, self.inertia = model, drive, inertia
        self.unb, self.weight, self.gravity = unbalances, weight, gravity
        n = model.n_dof
        self.gt = model.G.astype(float).tocsr()
        self.c = model.C.tocsr()
        # one sparse product per step gives every matrix-vector product the step needs: [G; C; K] [z*, v*, a, v],
        # its rows interleaved (G row i, C row i, K row i, ...) so that the product reshapes to (n, 12) in place
        order = (np.arange(3)[None, :] * n + np.arange(n)[:, None]).ravel()
        self.gck = sp.vstack([model.G, model.C, model.K], format="csr").astype(float)[order]
        self.weight2 = np.column_stack([weight, np.zeros(n)])
        self._w = np.zeros((3, 4))           # the predictor's coefficients (set per step length)
        self._w[0, 0] = self._w[1, 1] = self._w[2, 2] = self._w[1, 3] = 1.0
        self._coef = np.zeros((12, 2), dtype=complex)    # the right-hand sides from the products (set per step)
        self._corrector = np.ones(3)                     # the corrector's coefficients (set per step length)
        self._h: float | None = None                     # the step length they are set for
        self._mcc = unbalances.mc.conj()
        self._unbalance = np.zeros(n, dtype=complex)     # sum me e^{j beta} on each z DOF
        self._unbalance[unbalances.dofs] = unbalances.mc
        self._coef[5, 0] = self._coef[8, 0] = -1.0       # - C v*, - K z* (columns: G, C, K times z*, v*, a, v)
        self._ab = np.empty_like(self.base.sg)           # the step's matrix, built here each step (zgbsv copies it)

    def _spin_terms(self, a: np.ndarray, e: complex, gz: np.ndarray) -> tuple[list[float], complex]:
        """Per column of ``a``: sum me Im(a_d conj u) - (1/2) Im(z^H G a) (gz = G z, e = e^{j phi}), the lateral
        motion's share of J Omega'; and sum me a_d conj u of the first column."""
        q = -0.5 * gz.conj()                          # one row vector for both terms
        mu = self._mcc * e.conjugate()
        q[self.unb.dofs] += mu
        first = complex(mu @ a[self.unb.dofs, 0])
        return (q @ a).imag.tolist(), first

    def _weight_torque(self, e: complex) -> float:
        """g sum me cos(phi + beta): the unbalances' weight against the spin (N m)."""
        return self.gravity * float((self.unb.mc.sum() * e).real) if self.gravity else 0.0

    def start(self, z: np.ndarray, v: np.ndarray, speed: float, angle: float, t: float) -> SpinState:
        """The accelerations both lines give at rest of the integrator (h = 0): exact, the system being linear
        in (a, alpha) there."""
        f, r1, e, gz = self._start_columns(z, speed, angle)
        a = self.base._solve(self.base.m.copy(), np.column_stack([self.base._rhs(f, speed, 0.0, z, v), r1]))
        return self._started(a, z, v, speed, angle, e, gz, t)

    def _start_columns(self, z: np.ndarray, speed: float, angle: float):
        """At the start: the force f (weight and unbalances at alpha = 0), the alpha-derivative r1 of the lateral
        residual, e = e^{j phi} and G z."""
        e = cmath.exp(1j * angle)
        gz = self.gt @ z
        f = self.weight.copy()
        f[self.unb.dofs] += self.unb.mc * (speed * speed * e)
        r1 = 0.5j * gz
        r1[self.unb.dofs] += -1j * e * self.unb.mc
        return f, r1, e, gz

    def _started(self, a: np.ndarray, z, v, speed: float, angle: float, e: complex, gz, t: float) -> SpinState:
        """The start's state from the lateral solutions a = [a0, a1] (columns): the spin equation, linear in alpha."""
        torque, _ = self.drive.net_torque(speed, t)
        terms, _ = self._spin_terms(a, e, gz)
        alpha = (torque - terms[0] - self._weight_torque(e)) / (self.inertia + terms[1])
        return SpinState(np.column_stack([z, v, a[:, 0] + alpha * a[:, 1]]), angle, speed, float(alpha))

    @staticmethod
    def alpha_coefficients(h: float) -> tuple[complex, complex, complex]:
        """The alpha-derivative of the lateral residual's G terms: its coefficients of G z*, G v* and G a_k."""
        return 0.5j, 0.5j * h, 0.375j * h * h

    @staticmethod
    def unbalance_coefficients(wp: float, al: float, h: float) -> tuple[complex, complex]:
        """The unbalance force per me e^{j phi} at the predicted speed and acceleration, and its alpha-derivative."""
        force = wp * wp - 1j * al
        return force, h * wp - 1j + 0.25j * h * h * force

    def _set_length(self, h: float) -> None:
        """The coefficients that depend on the step length alone (it changes only where a piece ends)."""
        p, cv = self._w, self._corrector
        p[1, 0], p[2, 0], p[2, 1] = h, h * h / 4, h / 2
        self._coef[0, 1], self._coef[1, 1], self._coef[2, 1] = self.alpha_coefficients(h)
        cv[0], cv[1] = h * h / 4, h / 2
        self._static = self.base._static(h)
        self._h = h

    def step(self, s: SpinState, t1: float, h: float) -> tuple[SpinState, float]:
        """The state at t1 = t + h (module docstring), and the power v^H C v the stationary damping took at
        the state ``s`` stepped from (W; it comes with this step's product at no cost)."""
        if h != self._h:
            self._set_length(h)
        n, hh = self.model.n_dof, h * h / 4
        al = s.accel
        ws, ps = s.speed + (h / 2) * al, s.angle + h * s.speed + hh * al
        wp, pp = ws + (h / 2) * al, ps + hh * al
        e = cmath.exp(1j * pp)
        c = self._coef
        w = s.x @ self._w                             # [z*, v*, a_k, v_k]
        y = (self.gck @ w).reshape(n, 12)             # per row: G w, C w, K w
        c[0, 0], c[1, 0] = 0.5j * al, 1j * wp         # j (Omega G v* + alpha/2 G z*) - C v* - K z*
        rhs = y @ c
        rhs += self.weight2
        force, force_alpha = self.unbalance_coefficients(wp, al, h)
        rhs += np.multiply.outer(self._unbalance, (e * force, e * force_alpha))
        sigma = h / 2 * wp + h * h / 8 * al
        ab = self._ab
        np.multiply(self.base.sg, -1j * sigma, out=ab)
        ab += self._static
        a2 = self.base._solve(ab, rhs)
        a, alpha = self._newton(a2, e, y[:, 0], wp, al, h, t1)
        x = np.multiply.outer(a, self._corrector)     # [z* + h^2/4 a, v* + h/2 a, a]
        x[:, :2] += w[:, :2]
        lost = np.vdot(s.x[:, 1], y[:, 7]).real
        return SpinState(x, ps + hh * alpha, ws + (h / 2) * alpha, alpha), float(lost)

    def _newton(self, a2: np.ndarray, e: complex, gz: np.ndarray, wp: float, al: float, h: float,
                t1: float) -> tuple[np.ndarray, float]:
        """The one Newton step on the spin equation: from the lateral solutions a2 = [a^p, a_alpha] (columns) at the
        predicted speed wp and acceleration al, e = e^{j phi^p}, gz = G z*: the step's a and alpha."""
        hh = h * h / 4
        torque, slope = self.drive.net_torque(wp, t1)
        (t0, t_alpha), first = self._spin_terms(a2, e, gz)
        s0 = self.inertia * al - torque + t0 + self._weight_torque(e)
        s1 = self.inertia - slope * h / 2 + t_alpha - hh * first.real
        if self.gravity:
            s1 -= hh * self.gravity * float((self.unb.mc.sum() * e * -1j).real)
        d = -s0 / s1
        return a2[:, 0] + d * a2[:, 1], al + d

    def unbalance_torque(self, s: SpinState) -> float:
        """The unbalances' reaction torque on the spin, -sum me Im(z''_d conj u) (N m)."""
        return -float((self._mcc * cmath.exp(-1j * s.angle) @ s.a[self.unb.dofs]).imag)

    def dissipation(self, s: SpinState) -> float:
        """The power the stationary damping takes from the lateral motion, v^H C v (W)."""
        return float(np.vdot(s.v, self.c @ s.v).real)

    def energy(self, s: SpinState) -> float:
        """The energy whose rate is the drive's power less the losses (docs/torque-drive.md): kinetic (lateral,
        spin, the unbalance's cross term, the tilts' share of the spin) plus potential (strain, weight)."""
        m = self.model
        z, v = s.z, s.v
        e = cmath.exp(1j * s.angle)
        lateral = 0.5 * (np.vdot(v, m.M @ v).real + np.vdot(z, m.K @ z).real)
        cross = float(np.vdot(1j * s.speed * e * self.unb.mc, v[self.unb.dofs]).real)
        tilt = -0.5 * s.speed * np.vdot(z, self.gt @ v).imag
        weight = -np.vdot(self.weight, z).real
        lift = self.gravity * float((self.unb.mc.sum() * e).imag)
        return float(lateral + 0.5 * self.inertia * s.speed ** 2 + cross + tilt + weight + lift)
