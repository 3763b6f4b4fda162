"""Newmark steps of a rotor with bearings: the (z, conj z) coupling in real interleaved coordinates.

A bearing's backward part k_b couples z with conj(z), so the complex
equation of :mod:`rotorsim.transient` is no longer complex-linear.  Its real
and imaginary parts are: with q = [Re z_0, Im z_0, Re z_1, Im z_1, ...]
(the memory layout of a complex array, so ``z.view(float)`` *is* q) and
J = [[0, 1], [-1, 0]],

    (M x I) q'' + (C x I + Omega G x J + C_b(Omega)) q'
        + (K x I + dOmega/2 G x J + K_b(Omega)) q = [Re f, Im f]

(x the Kronecker product): -j Omega G z' is Omega (G x J) q', and a bearing
at free DOF d adds its real 2 x 2 blocks [[kxx, kxy], [kyx, kyy]] (and the
c block, each plus beta times the k block, Rayleigh) on rows and columns
2d, 2d + 1 (:func:`rotorsim.bearings.real_form` of the directional terms of
:func:`rotorsim.assembly.bearing_terms`, the one place they are evaluated).
The complex half-bandwidth 3 becomes the real half-bandwidth 7, so each
step is one banded real LU solve (LAPACK ``dgbsv``) of size 2n: the cost per
step stays linear in the element count.  Real arithmetic instead of an
interleaved (z, conj z) complex system of the same size: the same band, a
quarter of the flops.

The scheme is :mod:`rotorsim.transient`'s, step for step: the coefficients
are evaluated at every step's own speed Omega(t_{k+1}) (one PCHIP evaluation
of the whole run, before the loop), and where the slope changes the
acceleration is recomputed at that point's speed.  Rotors without bearings
keep the complex path.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .assembly import Model, bearing_terms
from .bands import KD, band_rows, lapack_band, step_solve
from .bearings import real_form

#: The real half-bandwidth: two real rows per complex DOF.
KD_REAL = 2 * KD + 1
_J = sp.csr_array(np.array([[0.0, 1.0], [-1.0, 0.0]]))
_I = sp.identity(2, format="csr")


def _dgbsv_rows(a) -> np.ndarray:
    """dgbsv's band storage of the real sparse ``a``, with kd extra rows on top for the LU fill-in."""
    ab = lapack_band(band_rows(a, KD_REAL).astype(float))
    return np.concatenate([np.zeros((KD_REAL, ab.shape[1])), ab])


def _positions(a: sp.csr_array, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """Indices into ``a.data`` of the stored entries (rows[i], cols[i]) of a canonical csr array."""
    a.sum_duplicates()
    return np.array([a.indptr[r] + int(np.searchsorted(a.indices[a.indptr[r]:a.indptr[r + 1]], c))
                     for r, c in zip(rows, cols, strict=True)], dtype=np.int64)


class BearingStepper:
    """Newmark average-acceleration steps in q = z.view(float) of a model with bearings, for one run.

    ``speeds`` are the spin speeds of the run's time points (index k of :meth:`step`); the
    bearings' real blocks are evaluated there once.  States are complex arrays (views, no copies).
    """

    def __init__(self, model: Model, speeds: np.ndarray):
        terms = bearing_terms(model, np.asarray(speeds, dtype=float))
        kb, cb = real_form(terms.k_f, terms.k_b), real_form(terms.c_f, terms.c_b)   # (times, bearings, 2, 2)
        n2 = 2 * model.n_dof
        idx = np.stack([2 * terms.dofs, 2 * terms.dofs + 1], axis=1)                  # (bearings, 2)
        rows = np.broadcast_to(idx[:, :, None], kb.shape[1:]).ravel()
        cols = np.broadcast_to(idx[:, None, :], kb.shape[1:]).ravel()
        self.blocks = (kb.reshape(len(kb), -1), cb.reshape(len(cb), -1))
        self.band_at = (2 * KD_REAL + rows - cols) * n2 + cols       # flat index in dgbsv storage
        # [C x I + C_b, K x I + K_b] with the bearings' entries stored (explicit zeros) and rewritten per step
        base = sp.hstack([sp.kron(model.C, _I), sp.kron(model.K, _I)], format="coo")
        slots = sp.coo_array((np.zeros(2 * len(rows)), (np.r_[rows, rows], np.r_[cols, cols + n2])), base.shape)
        self.ck = sp.csr_array(sp.coo_array((np.r_[base.data, slots.data], (np.r_[base.row, slots.row],
                                                                               np.r_[base.col, slots.col])),
                                            base.shape))
        self.slot = _positions(self.ck, slots.row, slots.col)
        self.slot_base = self.ck.data[self.slot].copy()
        self.g = sp.csr_array(sp.kron(model.G, _J))
        self.sg = _dgbsv_rows(self.g)
        self.m = _dgbsv_rows(sp.kron(model.M, _I))
        self._model = model
        self._s0: dict[float, np.ndarray] = {}

    def _static(self, h: float) -> np.ndarray:
        if h not in self._s0:
            m = self._model
            self._s0[h] = _dgbsv_rows(sp.kron(m.M + (h / 2) * m.C + (h * h / 4) * m.K, _I))
        return self._s0[h]

    def _rhs(self, f, speed, accel, z, v, k):
        q, p = z.view(float), v.view(float)
        kb, cb = self.blocks
        self.ck.data[self.slot] = self.slot_base + np.concatenate([cb[k], kb[k]])
        return f.view(float) - self.ck @ np.concatenate([p, q]) - self.g @ (speed * p + 0.5 * accel * q)

    def _solve(self, ab, rhs) -> np.ndarray:
        return step_solve(ab, rhs, KD_REAL).view(complex)

    def initial_accel(self, f, speed, accel, z, v, k: int):
        """The acceleration the equation of motion gives for z, v, f at speed, accel (time point k)."""
        return self._solve(self.m.copy(), self._rhs(f, speed, accel, z, v, k))

    def step(self, z, v, a, f, speed, accel, h: float, k: int):
        """One step to time point k (speed, accel and the bearing blocks there)."""
        zs = z + h * v + (h * h / 4) * a
        vs = v + (h / 2) * a
        ab = self._static(h) + (h / 2 * speed + h * h / 8 * accel) * self.sg
        kb, cb = self.blocks
        ab.ravel()[self.band_at] += (h / 2) * cb[k] + (h * h / 4) * kb[k]
        a1 = self._solve(ab, self._rhs(f, speed, accel, zs, vs, k))
        return zs + (h * h / 4) * a1, vs + (h / 2) * a1, a1
