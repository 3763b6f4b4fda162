"""Band storage of the sparse matrices of an assembled model (half-bandwidth 3).

Two layouts, one source of truth:

- :func:`band_rows`: row storage, A[i, j] at ``rows[i, j - i + kd]`` (the FMU's
  resource file and its C solver);
- :func:`lapack_band`: LAPACK's general band storage, A[i, j] at
  ``ab[kd + i - j, j]`` (``zgbsv``), re-indexed from the row storage.

Examples
--------
>>> import scipy.sparse as sp
>>> a = sp.diags_array([[1.0, 2.0], [3.0, 4.0, 5.0], [6.0, 7.0]], offsets=[-1, 0, 1])
>>> band_rows(a, 1).tolist()
[[0.0, 3.0, 6.0], [1.0, 4.0, 7.0], [2.0, 5.0, 0.0]]
>>> lapack_band(band_rows(a, 1)).tolist()
[[0.0, 6.0, 7.0], [3.0, 4.0, 5.0], [1.0, 2.0, 0.0]]
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.linalg import lapack

from .errors import InputError, SimulationError

#: The half-bandwidth of every assembled matrix (4 DOF per node, 2 complex per node).
KD = 3


def step_solve(ab: np.ndarray, rhs: np.ndarray, kd: int) -> np.ndarray:
    """Solve a time step's band system in LAPACK's general band storage ``ab`` (kd extra rows on top for the LU
    fill-in; zgbsv for complex storage, dgbsv for real), both arrays overwritten where LAPACK can; a
    SimulationError at a zero pivot."""
    name = "zgbsv" if ab.dtype.kind == "c" else "dgbsv"
    _, _, x, info = getattr(lapack, name)(kd, kd, ab, rhs, overwrite_ab=1, overwrite_b=1)
    if info != 0:
        raise SimulationError(f"singular step matrix (LAPACK {name} info = {info})")
    return x


def band_rows(a, kd: int = KD) -> np.ndarray:
    """Row band storage (n, 2 kd + 1) of a sparse matrix of half-bandwidth kd: A[i, j] at [i, j - i + kd]."""
    coo = sp.coo_array(a)
    coo.sum_duplicates()
    if coo.nnz and np.abs(coo.row - coo.col).max() > kd:
        raise InputError(f"matrix is not banded with half-bandwidth {kd}")
    out = np.zeros((a.shape[0], 2 * kd + 1), dtype=coo.dtype)
    out[coo.row, coo.col - coo.row + kd] = coo.data
    return out


def lapack_band(rows: np.ndarray) -> np.ndarray:
    """LAPACK band storage ab[kd + i - j, j] = A[i, j] (2 kd + 1, n) from row storage."""
    n, width = rows.shape
    kd = width // 2
    ab = np.zeros((width, n), dtype=rows.dtype)
    i = np.arange(n)
    for d in range(width):
        j = i + d - kd
        ok = (j >= 0) & (j < n)
        ab[2 * kd - d, j[ok]] = rows[i[ok], d]
    return ab
