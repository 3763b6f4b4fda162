"""Bearing coefficients: real (x, y) form to directional (z, z-bar) form, and their speed tables.

A bearing's real force law, with the rotor file's convention,

    f_x = -(kxx x + kxy y) - (cxx x' + cxy y'),
    f_y = -(kyx x + kyy y) - (cyx x' + cyy y'),

becomes with z = x + jy and f = f_x + j f_y

    f = -(k_f z + k_b conj(z)) - (c_f z' + c_b conj(z)'),
    k_f = (kxx + kyy)/2 + j (kyx - kxy)/2,    k_b = (kxx - kyy)/2 + j (kxy + kyx)/2

(likewise c_f, c_b; Lee, *Vibration Analysis of Rotors*, 1993, ch. 2 and 6;
docs/bearings.md derives it).  :func:`directional` is the one place this
conversion is written.  The forward part k_f acts on z alone; Im k_f < 0 is
the circulatory cross-coupling kxy = -kyx > 0.  The backward part k_b, from
anisotropy (kxx != kyy) or symmetric cross terms (kxy = kyx), couples z with
conj(z).

Speed tables are interpolated with scipy's PCHIP (monotone piecewise cubic
Hermite, Fritsch & Carlson 1980) inside the table and held at the end values
outside it (:func:`interpolate`).

Examples
--------
>>> [complex(v) for v in directional(3.0, 1.0, 0.0, 0.0)]   # kxx = 3, kyy = 1: mean 2, half difference 1
[(2+0j), (1+0j)]
>>> [complex(v) for v in directional(2.0, 2.0, 0.5, -0.5)]  # kxy = -kyx = 0.5: circulatory, isotropic
[(2-0.5j), 0j]
>>> interpolate(np.array([0.0, 10.0]), np.array([[1.0, 3.0]]), np.array([5.0, 20.0]))
array([[2., 3.]])
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from scipy.interpolate import PchipInterpolator

#: The eight real coefficients, in the order of every coefficient array here.
COEFFICIENTS = ("kxx", "kyy", "kxy", "kyx", "cxx", "cyy", "cxy", "cyx")
#: The direct ones, which must be >= 0.
DIRECT = ("kxx", "kyy", "cxx", "cyy")


def directional(xx, yy, xy, yx):
    """Forward and backward parts (f, b) of a real 2 x 2 coefficient block [[xx, xy], [yx, yy]].

    Works on scalars and arrays alike: f = (xx + yy)/2 + j (yx - xy)/2,
    b = (xx - yy)/2 + j (xy + yx)/2, so that [[xx, xy], [yx, yy]] (x, y)
    equals f z + b conj(z) in complex form.
    """
    forward = (np.asarray(xx) + yy) / 2 + 0.5j * (np.asarray(yx) - xy)
    backward = (np.asarray(xx) - yy) / 2 + 0.5j * (np.asarray(xy) + yx)
    return forward[()], backward[()]


def real_form(forward, backward) -> np.ndarray:
    """The real 2 x 2 blocks [[xx, xy], [yx, yy]] of directional parts (the inverse of :func:`directional`).

    ``forward`` and ``backward`` are complex arrays of one shape; the result has that shape plus (2, 2).

    >>> real_form(np.array(2 - 0.5j), np.array(1 + 0j)).tolist()
    [[3.0, 0.5], [-0.5, 1.0]]
    """
    f, b = np.asarray(forward, dtype=complex), np.asarray(backward, dtype=complex)
    return np.stack([np.stack([f.real + b.real, b.imag - f.imag], axis=-1),
                     np.stack([f.imag + b.imag, f.real - b.real], axis=-1)], axis=-2)


def pchip(speed: np.ndarray, values: np.ndarray) -> PchipInterpolator | None:
    """The PCHIP curve of the rows of ``values`` over ``speed``; None for a one-point (constant) table."""
    from scipy.interpolate import PchipInterpolator  # here: scipy.interpolate costs ~0.8 s to import
    return PchipInterpolator(speed, values, axis=1) if len(speed) >= 2 else None


def held(curve: PchipInterpolator | None, values: np.ndarray, at) -> np.ndarray:
    """``curve`` at the speeds ``at``, its end values outside its range; shape (rows, *at.shape).

    ``values`` is the table the curve was made from (its first column is the constant of a
    one-point table).
    """
    at = np.asarray(at, dtype=float)
    if curve is None:
        return np.broadcast_to(values[:, :1].reshape(-1, *([1] * at.ndim)), (values.shape[0], *at.shape)).copy()
    return curve(np.clip(at, curve.x[0], curve.x[-1]))


def interpolate(speed: np.ndarray, values: np.ndarray, at) -> np.ndarray:
    """Rows of ``values`` (tabulated at ``speed``, ascending) at the speeds ``at``:
    PCHIP inside [speed[0], speed[-1]], the end values outside, a one-point table constant."""
    return held(pchip(speed, values), values, at)


def piecewise_cubic(speed: np.ndarray, values: np.ndarray) -> np.ndarray:
    """The PCHIP table as polynomials, for a consumer without scipy (e.g. C).

    Returns c of shape (rows, len(speed) - 1, 4): on [speed[i], speed[i+1]]
    row r is c[r, i, 0] d^3 + c[r, i, 1] d^2 + c[r, i, 2] d + c[r, i, 3] with
    d = Omega - speed[i]; below speed[0] use values[:, 0], above speed[-1]
    values[:, -1].

    >>> c = piecewise_cubic(np.array([0.0, 10.0]), np.array([[1.0, 3.0]]))
    >>> c.round(6).tolist()
    [[[0.0, 0.0, 0.2, 1.0]]]
    """
    from scipy.interpolate import PchipInterpolator
    return np.moveaxis(PchipInterpolator(speed, values, axis=1).c, 0, -1).transpose(1, 0, 2)
