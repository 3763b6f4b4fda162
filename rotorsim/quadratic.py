"""Whirl speeds at a fixed spin speed: the quadratic eigenproblem.

At a fixed spin speed Omega the free undamped whirl z = Z e^{j omega t} obeys

    (K + Omega omega G - omega^2 M) Z = 0,

whose roots omega are real (K, M positive definite, G symmetric): omega > 0
is forward whirl, omega < 0 backward.  With W = omega Z it is the linear
pencil A x = omega B x, A = [[0, I], [K, Omega G]], B = diag(I, M), and

    A^-1 B [Z; W] = [K^-1 (M W - Omega G Z); Z]

needs only K^-1: :class:`SpeedSolver` factors K once and finds the roots of
smallest |omega| as the largest eigenvalues mu = 1/omega of A^-1 B (dense
LAPACK for small models, ARPACK for large ones).  This is independent of the
fixed-ratio route and serves as its cross-check and for Campbell-by-speed.

Examples
--------
>>> from rotorsim.model import Material, Rotor, Section, Support
>>> from rotorsim.assembly import assemble
>>> rotor = Rotor("shaft", (Section(0.6, 8, Material(2e11, 7810.0), diameter=0.015),),
...               supports=(Support(0.0), Support(0.6)))
>>> whirl = SpeedSolver(assemble(rotor)).solve(speed=0.0, modes=1)
>>> whirl.forward.round(1), whirl.backward.round(1)
(array([520.2]), array([520.2]))
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse.linalg as sla

from .assembly import Model
from .eigen import DENSE_LIMIT


@dataclass(frozen=True, eq=False)
class SpeedWhirl:
    """Whirl speeds at one spin speed: forward and backward, each ascending, in rad/s.

    ``backward`` holds magnitudes |omega| of the roots omega < 0.
    """

    speed: float
    forward: np.ndarray
    backward: np.ndarray


class SpeedSolver:
    """Fixed-speed solver of one model; K is factored once, here."""

    def __init__(self, model: Model, dense: bool | None = None):
        self.model = model
        self.dense = model.n_dof <= DENSE_LIMIT // 2 if dense is None else dense
        if self.dense:
            cho = la.cho_factor(model.K.toarray())
            self._kinv_m = la.cho_solve(cho, model.M.toarray())
            self._kinv_g = la.cho_solve(cho, model.G.toarray())
        else:
            self._lu = sla.splu(model.K.tocsc(), permc_spec="NATURAL", diag_pivot_thresh=0.0)

    def roots(self, speed: float, count: int) -> np.ndarray:
        """The ``count`` roots omega of smallest magnitude (real, signed)."""
        n = self.model.n_dof
        count = min(count, 2 * n - 2)
        if self.dense:
            op = np.block([[-speed * self._kinv_g, self._kinv_m], [np.eye(n), np.zeros((n, n))]])
            mu = la.eigvals(op)
        else:
            mu = sla.eigs(self._operator(speed), k=count, which="LM", v0=np.ones(2 * n),
                          tol=1e-13, return_eigenvectors=False)
        mu = mu[np.argsort(-np.abs(mu))][:count]
        return 1 / mu.real

    def _operator(self, speed: float) -> sla.LinearOperator:
        n, m, g = self.model.n_dof, self.model.M, self.model.G

        def matvec(x):
            z, w = x[:n], x[n:]
            rhs = m @ w - speed * (g @ z)
            # SuperLU of a real K solves real right-hand sides: the two parts separately.
            return np.concatenate([self._lu.solve(rhs.real.copy()) + 1j * self._lu.solve(rhs.imag.copy()), z])

        return sla.LinearOperator((2 * n, 2 * n), matvec=matvec, dtype=complex)

    def solve(self, speed: float, modes: int) -> SpeedWhirl:
        """The lowest ``modes`` forward and ``modes`` backward whirl speeds at ``speed``."""
        if modes < 1:
            raise ValueError(f"modes must be >= 1, got {modes}")
        count = 2 * modes + 2
        while True:
            omega = self.roots(speed, count)
            fwd, bwd = np.sort(omega[omega > 0]), np.sort(-omega[omega < 0])
            enough = len(fwd) >= modes and len(bwd) >= modes
            if enough or count >= 2 * self.model.n_dof - 2:
                return SpeedWhirl(float(speed), fwd[:modes], bwd[:modes])
            count = min(2 * count, 2 * self.model.n_dof - 2)
