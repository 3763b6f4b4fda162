"""Euler-Bernoulli shaft element matrices in complex coordinates.

DOF order within an element: ``[z1, psi1, z2, psi2]`` with ``z = u_x + j u_y``
and ``psi = theta_y - j theta_x``.  All matrices are real and symmetric; the
complex coordinates live in the unknowns, not in the matrices.  Each function
takes arrays of element properties and returns a stack of shape ``(ne, 4, 4)``
(Nelson & McVaugh 1976; Cook, Malkus & Plesha 1989; lumping: Ganguly, Neogy &
Nandi 2016, Proposals 1 and 2).

``mu`` is the mass per length rho A, ``rho_i`` the rotary inertia per length
rho I (= mu kappa^2), ``ei`` the bending stiffness E I, ``l`` the length.

Examples
--------
>>> import numpy as np
>>> k = stiffness(np.array([1.0]), np.array([2.0]))
>>> bool(np.allclose(k[0], k[0].T))
True
>>> m, g = mass_and_gyro(np.array([1.0]), np.array([3.0]), np.array([0.1]), "lumped1")
>>> bool(np.allclose(np.diag(np.diag(m[0])), m[0]))
True
"""
from __future__ import annotations

import numpy as np

SCHEMES = ("consistent", "lumped1", "lumped2")


def _stack(rows, l: np.ndarray) -> np.ndarray:
    """Evaluate a 4x4 pattern whose entries are c * l**p, for every element length."""
    coef = np.array([[c for c, _ in row] for row in rows], dtype=float)
    power = np.array([[p for _, p in row] for row in rows], dtype=float)
    return coef[None] * l[:, None, None] ** power[None]


_K = [[(12, 0), (6, 1), (-12, 0), (6, 1)],
      [(6, 1), (4, 2), (-6, 1), (2, 2)],
      [(-12, 0), (-6, 1), (12, 0), (-6, 1)],
      [(6, 1), (2, 2), (-6, 1), (4, 2)]]
_MT = [[(156, 0), (22, 1), (54, 0), (-13, 1)],
       [(22, 1), (4, 2), (13, 1), (-3, 2)],
       [(54, 0), (13, 1), (156, 0), (-22, 1)],
       [(-13, 1), (-3, 2), (-22, 1), (4, 2)]]
_MR = [[(36, 0), (3, 1), (-36, 0), (3, 1)],
       [(3, 1), (4, 2), (-3, 1), (-1, 2)],
       [(-36, 0), (-3, 1), (36, 0), (-3, 1)],
       [(3, 1), (-1, 2), (-3, 1), (4, 2)]]


def stiffness(l: np.ndarray, ei: np.ndarray) -> np.ndarray:
    """Bending stiffness K = EI/l^3 [12 6l -12 6l; ...], shape (ne, 4, 4)."""
    return (ei / l**3)[:, None, None] * _stack(_K, l)


def translational_mass(l: np.ndarray, mu: np.ndarray, scheme: str) -> np.ndarray:
    """MT: consistent mu l/420 [156 22l 54 -13l; ...], or one of the paper's lumpings."""
    m = mu * l
    if scheme == "consistent":
        return (m / 420)[:, None, None] * _stack(_MT, l)
    rot = np.zeros_like(l) if scheme == "lumped1" else l**2 / 12
    diag = np.stack([np.ones_like(l), rot, np.ones_like(l), rot], axis=1) * (m / 2)[:, None]
    return _diagonal(diag)


def rotary_mass(l: np.ndarray, rho_i: np.ndarray, scheme: str) -> np.ndarray:
    """MR: consistent rho I/(30 l) [36 3l -36 3l; ...]; lumped diag(0, rho I l/2, 0, rho I l/2)."""
    if scheme == "consistent":
        return (rho_i / (30 * l))[:, None, None] * _stack(_MR, l)
    half = rho_i * l / 2
    zero = np.zeros_like(l)
    return _diagonal(np.stack([zero, half, zero, half], axis=1))


def mass_and_gyro(l: np.ndarray, mu: np.ndarray, rho_i: np.ndarray, scheme: str) -> tuple[np.ndarray, np.ndarray]:
    """M = MT + MR and G = 2 MR (the polar moment of a section is twice the diametral one)."""
    if scheme not in SCHEMES:
        raise ValueError(f"scheme must be one of {', '.join(SCHEMES)}, got {scheme!r}")
    mr = rotary_mass(l, rho_i, scheme)
    return translational_mass(l, mu, scheme) + mr, 2 * mr


def _diagonal(diag: np.ndarray) -> np.ndarray:
    out = np.zeros(diag.shape + (4,))
    idx = np.arange(4)
    out[:, idx, idx] = diag
    return out
