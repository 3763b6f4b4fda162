"""Whirl speeds at a fixed spin/whirl ratio n = Omega/omega.

With z = Z e^{j omega t} and Omega = n omega the undamped free motion obeys

    K Z = omega^2 (M - n G) Z                (Ramamurti & Pradeep Simha 1987)

K is positive definite once the rotor is supported, M - nG may be indefinite,
so :class:`RatioSolver` solves the symmetric-definite pencil
(M - nG) Z = lambda K Z, lambda = 1/omega^2, and keeps only lambda > 0: a mode
whose lambda <= 0 has no whirl speed at that ratio and is absent from the
result.  K is factored once, when the solver is made, and reused for every
ratio: a dense Cholesky factor for small models, a sparse LU factor and
ARPACK's Lanczos iteration on K^-1 (M - nG) for large ones (this is
shift-invert about omega = 0, so the lowest whirl speeds converge first).

Examples
--------
>>> from rotorsim.model import Material, Rotor, Section, Support
>>> from rotorsim.assembly import assemble
>>> rotor = Rotor("shaft", (Section(0.6, 8, Material(2e11, 7810.0), diameter=0.015),),
...               supports=(Support(0.0), Support(0.6)))
>>> solver = RatioSolver(assemble(rotor))
>>> whirl = solver.solve(n=1.0, modes=2)
>>> whirl.speeds.round(1)
array([ 520.4, 2083.2])
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse.linalg as sla

from .assembly import Model

#: Models with at most this many DOF are solved with dense LAPACK.
DENSE_LIMIT = 600


@dataclass(frozen=True, eq=False)
class RatioWhirl:
    """Whirl speeds at one ratio n.

    Attributes
    ----------
    n : the spin/whirl ratio (> 0 forward, < 0 backward, 0 non-rotating).
    speeds : ascending whirl speeds omega (rad/s), at most the number asked for.
    shapes : real mode shapes on the free DOF, one column per speed, scaled so
        that the largest |z| is 1.
    """

    n: float
    speeds: np.ndarray
    shapes: np.ndarray

    @property
    def spin_speeds(self) -> np.ndarray:
        """The spin speed Omega = n omega at which each whirl speed occurs."""
        return self.n * self.speeds


def _scaled(shapes: np.ndarray, model: Model) -> np.ndarray:
    z_rows = np.flatnonzero(model.free % 2 == 0)
    z = shapes[z_rows]
    pick = np.abs(z).argmax(axis=0)
    return shapes / z[pick, np.arange(shapes.shape[1])]


class RatioSolver:
    """Fixed-ratio eigen solver of one model; K is factored once, here.

    Parameters
    ----------
    model : Model
    dense : bool, optional
        Force the dense (True) or sparse (False) path; by default dense for
        models of at most :data:`DENSE_LIMIT` DOF.
    """

    def __init__(self, model: Model, dense: bool | None = None):
        self.model = model
        self.dense = model.n_dof <= DENSE_LIMIT if dense is None else dense
        if self.dense:
            self._chol = la.cholesky(model.K.toarray(), lower=True)
        else:
            self._lu = sla.splu(model.K.tocsc(), permc_spec="NATURAL", diag_pivot_thresh=0.0)
            n = model.n_dof
            self._kinv = sla.LinearOperator((n, n), matvec=self._lu.solve, dtype=float)

    def solve(self, n: float, modes: int) -> RatioWhirl:
        """The lowest ``modes`` whirl speeds at ratio ``n`` (fewer if the rest have none)."""
        if modes < 1:
            raise ValueError(f"modes must be >= 1, got {modes}")
        modes = min(modes, self.model.n_dof)
        a = self.model.M - n * self.model.G
        lam, vec, scale = self._dense(a, modes) if self.dense else self._sparse(a, modes)
        # lambda within roundoff of 0 is 0 (no whirl speed): M - nG is singular e.g. for lumped1
        # with thin discs (Ip = 2 Id) at n = 1/2, whose computed zeros would be omega ~ 1e10..1e18.
        keep = lam > self.model.n_dof * np.finfo(float).eps * scale
        lam, vec = lam[keep], vec[:, keep]
        order = np.argsort(-lam)
        return RatioWhirl(float(n), 1 / np.sqrt(lam[order]), _scaled(vec[:, order], self.model))

    def _dense(self, a, modes: int):
        linv_a = la.solve_triangular(self._chol, a.toarray(), lower=True)
        c = la.solve_triangular(self._chol, linv_a.T, lower=True)
        size = c.shape[0]
        lam, y = la.eigh((c + c.T) / 2, subset_by_index=[size - modes, size - 1])
        return lam, la.solve_triangular(self._chol, y, lower=True, trans="T"), la.norm(c)

    def _sparse(self, a, modes: int):
        size = self.model.n_dof
        if modes >= size - 1:
            raise ValueError(f"the sparse path needs modes < n_dof - 1 = {size - 1}; use dense=True")
        ncv = min(size, max(2 * modes + 1, modes + 20))
        lam, vec = sla.eigsh(a, k=modes, M=self.model.K, Minv=self._kinv, which="LA", ncv=ncv,
                             v0=np.ones(size), tol=1e-12)
        return lam, vec, np.abs(lam).max()


def whirl_speeds(model: Model, ratios, modes: int = 4) -> list[RatioWhirl]:
    """Whirl speeds at each ratio in ``ratios`` (one K factorization for all)."""
    solver = RatioSolver(model)
    return [solver.solve(float(n), modes) for n in ratios]
