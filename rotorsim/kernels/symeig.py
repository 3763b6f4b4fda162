"""The largest eigenvalues of A - r B for many ratios r: the stacked ratio sweeps' eigenvalue kernel.

A Campbell diagram of a small model needs ~110 symmetric eigenproblems of a
few dozen rows, and LAPACK's ``dsyevd`` spends most of its ~20 us on one of
24 x 24 in the overhead of its level-2 BLAS calls.  The C kernel
(``kernels/c/symeig.c``, built at install time) interleaves 8 matrices so
that every loop runs over them, reduces each to tridiagonal form by
Householder reflections and finds the k largest eigenvalues by Newton steps
inside Sturm-count brackets: 3-4x faster than ``numpy.linalg.eigvalsh`` on
Example 2, and as accurate (~n eps ||A - r B|| absolute; docs/campbell-kernel.md).

>>> import numpy as np
>>> Pencil(np.diag([3.0, 2.0, 1.0]), np.diag([1.0, 0.0, -1.0])).largest(np.array([0.0, 2.0]), 2)
array([[3., 2.],
       [3., 2.]])
"""
from __future__ import annotations

import ctypes

import numpy as np

from ..clibs import SYMEIG
from ..errors import SimulationError


def _load() -> ctypes.CDLL | OSError:
    try:
        library = ctypes.CDLL(str(SYMEIG.path))
    except OSError as error:
        return error
    library.rotorsim_pencil_largest.restype = ctypes.c_int
    library.rotorsim_pencil_largest.argtypes = [ctypes.c_int] * 3 + [ctypes.c_void_p] * 4
    return library


#: The kernel, loaded once with the module as an extension module is (or why it could not be).
_LIBRARY = _load()


class Pencil:
    """The symmetric n x n matrices a and b (their lower triangles are read), ready for the kernel."""

    def __init__(self, a: np.ndarray, b: np.ndarray):
        if isinstance(_LIBRARY, OSError):
            raise SimulationError(f"the eigenvalue kernel {SYMEIG.path} is not built (a source checkout without "
                                  "an install?): run `pip install -e .` (or `python setup.py build_ext --inplace`) "
                                  "in the repository", "kernel")
        self.a, self.b = (np.ascontiguousarray(x, dtype=np.float64) for x in (a, b))
        self.n = len(self.a)
        if self.a.shape != (self.n, self.n) or self.b.shape != self.a.shape:
            raise ValueError(f"need square a and b of one size, got {self.a.shape} and {self.b.shape}")
        self._call = _LIBRARY.rotorsim_pencil_largest
        self._pointers = self.a.ctypes.data, self.b.ctypes.data

    def largest(self, ratios: np.ndarray, k: int) -> np.ndarray:
        """(len(ratios), k): the k largest eigenvalues of a - r b, descending, for each r in ``ratios``
        (1 <= k <= n); a matrix with a non-finite entry gives NaN."""
        if not 1 <= k <= self.n:
            raise ValueError(f"need 1 <= k <= n = {self.n}, got k = {k}")
        ratios = np.ascontiguousarray(ratios, dtype=np.float64).ravel()
        out = np.empty((len(ratios), k))
        if self._call(self.n, len(ratios), k, *self._pointers, ratios.ctypes.data, out.ctypes.data) != 0:
            raise MemoryError(f"the eigenvalue kernel could not allocate its work for n = {self.n}, "
                              f"{len(ratios)} ratios")
        return out
