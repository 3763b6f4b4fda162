"""Damped modes at many spin speeds from one reduced basis, each mode residual-checked on the full matrices.

At speed Omega_i the modes are the roots of P_i(s) x = (s^2 M + s D_i + K_i) x = 0
(:mod:`rotorsim.modal`: the z form, or the real form of (z, conj z) in
q = [Re z; Im z]).  The modes change smoothly with Omega, so one real orthonormal
basis V (N x p) holds them at every speed to high accuracy, and at each speed
the projected problem

    (W^T M V s^2 + W^T D_i V s + W^T K_i V) y = 0,      x = V y,

is solved densely in its inverse first-order form (2p states, all speeds in one
stacked LAPACK call), the vectors y by inverse iteration.  The test basis is
W = S V with S = diag(I, -I) in the real form (P_i(s)^T = S P_i(s) S there, so the
left eigenvector of x is S x) and W = V in the z form (P_i complex symmetric):
both sides of each mode are in the spaces, and the eigenvalue error is second
order in the vector's.

Each of the ``modes + GUARD`` projected roots of lowest |s| (whirling; Im s > 0
for (z, conj z)) is checked on the full matrices by

    rho = ||K_i^-1 P_i(s) x|| |s_1|^2 / (|s|^2 ||x||),    s_1 the lowest root there,

the damped form of the ratio sweeps' check (:mod:`rotorsim.ritz`): the
eigen-residual of the inverse problem whose dominant eigenvalues the dense path
computes, relative to its largest.  K_i^-1 is one dense inverse at the middle
speed updated for each speed's bearing blocks (Woodbury).  The asked roots must
meet ``tol`` (:data:`RESIDUAL_TOL`), the guards :data:`GUARD_TOL`.  Speeds that fail
are enriched, the worst of each run of failing speeds, by Newton's direction
P_i(s)^-1 P_i'(s) x of each failing root there (its real and imaginary parts join
V), and redone.  A speed still failing after :data:`PASSES` enrichments, or once V
has :data:`LARGEST` of the model's size, is solved by the dense path: no unchecked mode is
returned.  The start is the undamped modes of sym(K) at the middle speed and the exact lowest
modes (dense path) at the lowest and the highest speed.
docs/modal-reduced.md derives it and says what guards against a missed mode.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as la

from .modal import ModalResult, SpeedParts, _at_speed, _FirstOrder, _modes, _snapped, candidates, null_vectors
from .ritz import _worst_of_runs

#: Largest rho of an asked root accepted (docs/modal-reduced.md: log decrements within ~2e-10 of the dense path's).
RESIDUAL_TOL = 1e-8
#: Projected roots beyond the asked ones that must pass the residual check too (the guard against a missed mode).
GUARD = 2
#: Largest rho accepted for the guard roots: they must be genuine modes, not as accurate as the reported ones.
GUARD_TOL = 1e-6
#: Enrichment passes before the speeds still failing are solved densely.
PASSES = 6
#: Longest run of failing speeds (fraction of those redone) enriched at one speed per pass.
RUN_CAP = 0.5
#: A new basis direction shorter than this after orthogonalization (relative) is dropped.
DROP = 1e-8
#: Largest basis, as a fraction of the model's N: beyond it the projected problem costs about as much as the dense one.
LARGEST = 0.75
#: Inverse-iteration steps for the projected vectors y (one lands on them; the residual check tells).
STEPS = 1


@dataclass(frozen=True, eq=False)
class ReducedSweep:
    """What the reduced path did.

    Attributes
    ----------
    results : one ModalResult per speed, in the order asked.
    basis_size : p, the final basis's size.
    enriched : the speeds where Newton (or Krylov) directions joined the basis, in order.
    dense : the speeds left to the dense path (their residual check never passed).
    residuals : (speeds, modes + GUARD) rho of the checked roots by |s| (NaN where the dense path answered).
    """

    results: tuple[ModalResult, ...]
    basis_size: int
    enriched: tuple[float, ...]
    dense: tuple[float, ...]
    residuals: np.ndarray


class _Basis:
    """A real orthonormal basis V of the model's DOF and the products of the constant parts with it."""

    def __init__(self, parts: SpeedParts, sign: np.ndarray):
        self.parts, self.sign = parts, sign
        self.v = np.zeros((len(parts.m), 0))

    def add(self, vectors: np.ndarray) -> int:
        """Join the real and imaginary parts of ``vectors`` (N, k), orthogonalized; returns how many joined."""
        w = np.hstack([vectors.real, vectors.imag])
        w = w / np.maximum(np.linalg.norm(w, axis=0), np.finfo(float).tiny)
        for _ in range(2):   # classical Gram-Schmidt, twice
            w = w - self.v @ (self.v.T @ w)
        u, sigma, _ = np.linalg.svd(w, full_matrices=False)
        keep = sigma > DROP
        if keep.any():
            new = u[:, keep] - self.v @ (self.v.T @ u[:, keep])
            self.v = np.hstack([self.v, np.linalg.qr(new)[0]])
        p = self.parts
        self.kv, self.cv, self.gv, self.mv = (a @ self.v for a in (p.k, p.c, p.g, p.m))
        left = self.sign[:, None] * self.v   # the test basis S V (module notes)
        self.kr, self.cr, self.gr, self.mr = (left.T @ a for a in (self.kv, self.cv, self.gv, self.mv))
        self.ve, self.le = self.v[p.dofs], left[p.dofs]
        return int(keep.sum())

    def projected(self, active: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """W^T K_i V, W^T D_i V (stacked over the speeds ``active``) and W^T M V, W = S V."""
        p, ve, le = self.parts, self.ve, self.le
        kr = self.kr + le.T @ p.kb[active] @ ve
        dr = self.cr + p.speeds[active, None, None] * self.gr + le.T @ p.db[active] @ ve
        return kr, dr, self.mr


class _Sweep:
    """One sweep's full matrices (as parts), its flexibility K_i^-1 and its projected roots and checks."""

    def __init__(self, solver: _FirstOrder, speeds: np.ndarray, modes: int):
        self.solver, self.modes, self.want = solver, modes, modes + GUARD
        self.parts = p = solver.parts(speeds)
        n = len(p.m)   # S = diag(I, -I) on q = [Re z; Im z] (the real form of conj), the identity on z
        self.sign = np.where(np.arange(n) < n // 2, 1.0, -1.0) if solver.doubled else np.ones(n)
        self.mid = int(np.argsort(speeds, kind="stable")[len(speeds) // 2])
        k_mid = p.at(self.mid)[0]
        self.flex = la.inv(k_mid, check_finite=False)   # K_i^-1 = F - F E W_i E^T F (Woodbury, W_i below)
        delta = p.kb - p.kb[self.mid]
        h = self.flex[np.ix_(p.dofs, p.dofs)]
        self.woodbury = delta @ np.linalg.inv(np.eye(len(p.dofs)) + h @ delta)

    def start(self, basis: _Basis) -> None:
        """The undamped, non-rotating modes of sym(K) at the middle speed (the largest of M x = mu K x)."""
        k, _, m = self.parts.at(self.mid)
        n = len(m)
        count = min(self.want, n)
        _, x = la.eigh(m, ((k + k.conj().T) / 2).real, subset_by_index=[n - count, n - 1], check_finite=False)
        basis.add(x)

    def lowest(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The ``want`` whirling roots of lowest |s| of each row (Im s > 0 for (z, conj z)), NaN where fewer,
        and where they are present (as :func:`rotorsim.modal._modes` picks them)."""
        whirl = candidates(s, self.solver.doubled)
        order = np.argsort(np.where(whirl, np.abs(s), np.inf), axis=1)[:, :self.want]
        present = np.take_along_axis(whirl, order, axis=1)
        return np.where(present, np.take_along_axis(s, order, axis=1), np.nan), present

    def exact(self, basis: _Basis, i: int) -> None:
        """The exact ``want`` lowest modes at speed i (the dense path's roots, their null vectors) join V."""
        roots, (k, d, m) = self.solver.dense_roots(float(self.parts.speeds[i]))
        s, present = self.lowest(_snapped(roots)[None])
        root = s[0][present[0]][:, None, None]
        basis.add(null_vectors(root * root * m + root * d + k).T)

    def roots(self, basis: _Basis, active: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The ``want`` checked roots of lowest |s| at each active speed (NaN where fewer), their vectors
        x = V y (active, want, N) and their residuals rho (inf where absent)."""
        kr, dr, mr = basis.projected(active)
        p = kr.shape[-1]
        low = np.linalg.solve(kr, np.concatenate([dr, np.broadcast_to(mr, dr.shape)], axis=2))
        top = -low
        bottom = np.broadcast_to(np.eye(p, 2 * p), top.shape)
        with np.errstate(divide="ignore"):
            s, present = self.lowest(1 / np.linalg.eigvals(np.concatenate([top, bottom], axis=1)))
        if s.shape[1] < self.want:   # a basis smaller than the roots wanted
            pad = self.want - s.shape[1]
            s, present = np.pad(s, ((0, 0), (0, pad)), constant_values=np.nan), np.pad(present, ((0, 0), (0, pad)))
        root = np.where(present, s, 0)[:, :, None, None]
        y = null_vectors(root * root * mr + root * dr[:, None] + kr[:, None], STEPS)           # (active, want, p)
        x = y @ basis.v.T
        rho = self.residuals(basis, active, np.where(present, s, 0), y, x)
        return s, x, np.where(present, rho, np.inf)

    def residuals(self, basis: _Basis, active, s, y, x) -> np.ndarray:
        """rho = ||K_i^-1 P_i(s) x|| |s_1|^2 / (|s|^2 ||x||) of every pair (s, x = V y), s_1 the lowest root there:
        on the full matrices, without forming them."""
        p, w = self.parts, self.parts.speeds[active, None, None]
        sv = s[:, :, None]
        r = sv * sv * (y @ basis.mv.T) + sv * (y @ basis.cv.T + w * (y @ basis.gv.T)) + y @ basis.kv.T
        xe = x[:, :, p.dofs]
        r[:, :, p.dofs] += xe @ p.kb[active].transpose(0, 2, 1) + sv * (xe @ p.db[active].transpose(0, 2, 1))
        fr = r @ self.flex.T
        fr -= (fr[:, :, p.dofs] @ self.woodbury[active].transpose(0, 2, 1)) @ self.flex[:, p.dofs].T
        a = np.abs(s)
        lowest = np.min(np.where(a > 0, a, np.inf), axis=1, keepdims=True)
        lowest = np.where(np.isfinite(lowest), lowest, 0.0)   # no root at all there: rho 0, marked absent later
        return np.linalg.norm(fr, axis=2) * (lowest / np.where(a > 0, a, np.inf)) ** 2 / np.linalg.norm(x, axis=2)

    def enrich(self, basis: _Basis, i: int, s: np.ndarray, x: np.ndarray) -> int:
        """Newton's directions P_i(s)^-1 P_i'(s) x of the roots ``s`` with vectors ``x`` (rows) at speed i."""
        k, d, m = self.parts.at(i)
        root = s[:, None, None]
        t = np.linalg.solve(root * root * m + root * d + k, ((2 * root * m + d) @ x[:, :, None]))[:, :, 0]
        return basis.add(t.T)

    def results(self, speeds: np.ndarray, s: np.ndarray, x: np.ndarray) -> list[ModalResult]:
        """The ModalResults of checked roots (rows: speeds; x: their vectors): the lowest ``modes`` picked and
        ordered as the dense path does (:func:`rotorsim.modal._modes`), with the stability of all checked
        roots."""
        s = _snapped(s)
        return [ModalResult(float(w), _modes(self.solver, row, lambda pick, xs=xs: self.solver.shapes(xs[pick].T),
                                             self.modes), bool(np.all(row.real <= 0)))
                for w, row, xs in zip(speeds, s, x, strict=True)]


def reduced_sweep(solver: _FirstOrder, speeds: np.ndarray, modes: int, tol: float = RESIDUAL_TOL,
                  passes: int = PASSES, start: np.ndarray | None = None) -> ReducedSweep:
    """The ``modes`` lowest damped modes at every speed by one reduced basis (module notes).

    ``start`` replaces the starting basis (N, k) (for tests: a poor basis must be enriched).  Without it,
    the start is first checked and enriched at the speeds a first pass would pick (the middles of
    the ``1 / RUN_CAP`` pieces of the sorted speeds): a pass over all speeds with the start alone
    would fail nearly everywhere.
    """
    sweep = _Sweep(solver, speeds, modes)
    basis = _Basis(sweep.parts, sweep.sign)
    order, enriched = np.argsort(speeds, kind="stable"), []
    if start is None:
        sweep.start(basis)
        for i in {int(order[0]), int(order[-1])}:   # the complete lowest sets at both ends of the range
            sweep.exact(basis, i)
        pieces = int(np.ceil(1 / RUN_CAP))   # the speeds the first pass would enrich at, before any pass
        probes = order[((np.arange(pieces) + 0.5) * len(order) / pieces).astype(int)]
        s, x, rho = sweep.roots(basis, probes)
        for j, i in enumerate(probes):
            bad = np.isfinite(s[j]) & (rho[j] > tol)
            if bad.any():
                sweep.enrich(basis, int(i), s[j][bad], x[j][bad])
                enriched.append(float(speeds[i]))
    else:
        basis.add(np.asarray(start, dtype=complex))
    results: dict[int, ModalResult] = {}
    residuals = np.full((len(speeds), modes + GUARD), np.nan)
    active = order
    limit = np.r_[np.full(modes, tol), np.full(GUARD, max(tol, GUARD_TOL))]
    for round_ in range(passes + 1):
        s, x, rho = sweep.roots(basis, active)
        worst = (rho / limit).max(axis=1)
        good = worst <= 1
        results.update(zip(active[good].tolist(), sweep.results(speeds[active[good]], s[good], x[good]),
                           strict=True))
        residuals[active[good]] = rho[good]
        failing = ~good
        if not failing.any() or round_ == passes or basis.v.shape[1] >= LARGEST * len(sweep.parts.m):
            break
        grown = 0
        for j in _worst_of_runs(failing, worst, RUN_CAP):
            present = np.isfinite(s[j])
            bad = present & (rho[j] > limit)
            use = bad if bad.any() else present   # too few roots: the present ones' directions widen V
            if use.any():
                grown += sweep.enrich(basis, int(active[j]), s[j][use], x[j][use])
            else:   # no whirling root at all: a Krylov step K^-1 M V of the inverse form widens V
                grown += basis.add(sweep.flex @ (sweep.parts.m @ basis.v) + 0j)
            enriched.append(float(speeds[active[j]]))
        active = active[failing]
        if not grown:
            break
    dense = [int(i) for i in active if int(i) not in results]
    for i in dense:
        results[i] = _at_speed(solver, float(speeds[i]), modes, dense=True)
    return ReducedSweep(tuple(results[i] for i in range(len(speeds))), basis.v.shape[1], tuple(enriched),
                        tuple(float(speeds[i]) for i in dense), residuals)
