"""The linear equations of motion at a spin speed Omega, in z or in (z, conj z): the one place they are built.

At constant spin speed Omega an assembled rotor obeys (docs/forced-response.md)

    M z'' + (C_f - j Omega G) z' + C_b conj(z)' + K_f z + K_b conj(z) = f,

with K_f = K + the bearings' k_f(Omega), C_f = C + their c_f(Omega), K_b and
C_b their backward parts (:func:`rotorsim.assembly.bearing_terms`, the one
place bearing coefficients are evaluated).  K and C already hold every
support that acts as an isotropic spring-damper: springs, magnetic bearings
(their equivalent k = kp - ks, c = kd), isotropic constant bearings; C holds
the Rayleigh damping alpha M + beta K (beta covers the bearings' stiffness too).

Stacking w = [z; conj(z)] gives M2 w'' + D2 w' + K2 w = [f; conj(f)] with
M2 = diag(M, M), D2 = [[C_f - j Omega G, C_b], [conj(C_b), conj(C_f) + j Omega G]]
and K2 = [[K_f, K_b], [conj(K_b), conj(K_f)]] (:func:`doubled`).  Where no
bearing couples z with conj(z) the z system alone is the whole rotor.

:class:`SpeedSystem` holds (K, D, M) of one speed in either form, sparse:
the damped modes, the synchronous critical speeds and the damping verifier
take them from here.  :class:`HarmonicBands` holds the same equations for the
harmonic response at many speeds at once, in LAPACK band storage (the
steady forced response, :mod:`rotorsim.response`).

Examples
--------
>>> from rotorsim.model import BearingTable, Material, Rotor, Section, Support
>>> from rotorsim.assembly import assemble
>>> b = BearingTable(kxx=3e6, kyy=1e6)
>>> rotor = Rotor("shaft", (Section(0.6, 4, Material(2e11, 7810.0), diameter=0.015),),
...               supports=(Support(0.0, "bearing", bearing=b), Support(0.6, "bearing", bearing=b)))
>>> system = SpeedSystem.of(assemble(rotor), 100.0)
>>> system.doubled, system.K.shape, complex(system.K[0, 10])
(True, (20, 20), (1000000+0j))
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.linalg import lapack

from .assembly import Model, bearing_terms
from .bands import KD, band_rows, lapack_band
from .errors import InputError

#: The half-bandwidth of the (z, conj z) system in interleaved order [z_0, conj z_0, z_1, ...].
KD_DOUBLED = 2 * KD + 1
#: A harmonic system whose reciprocal condition number is below this is singular to working precision.
SINGULAR = 1e3 * np.finfo(float).eps
#: Only a factorisation with a pivot below this fraction of the matrix' 1-norm gets its condition estimated.
SUSPECT = 1e-8


def doubled(forward, backward) -> sp.csr_array:
    """[[A_f, A_b], [conj(A_b), conj(A_f)]]: the (z, conj z) form of an operator A_f z + A_b conj(z)."""
    return sp.csr_array(sp.block_array([[forward, backward], [backward.conj(), forward.conj()]]))


def directional_matrices(model: Model, speed: float, warn: bool = True) -> tuple[sp.csr_array, ...]:
    """K_f, K_b, C_f, C_b (complex, n_dof square) at ``speed``: K and C plus the bearing terms."""
    t = bearing_terms(model, speed, warn)
    n = model.n_dof

    def at_bearings(values: np.ndarray) -> sp.csr_array:
        return sp.csr_array(sp.coo_array((values, (t.dofs, t.dofs)), shape=(n, n)))

    return (sp.csr_array(model.K + at_bearings(t.k_f)), at_bearings(t.k_b),
            sp.csr_array(model.C + at_bearings(t.c_f)), at_bearings(t.c_b))


def forward_fraction(model: Model, forward: np.ndarray, backward: np.ndarray) -> np.ndarray:
    """|Z+|^2 / (|Z+|^2 + |Z-|^2) over the z DOF, per column (or for one vector)."""
    z = model.free % 2 == 0
    f = np.sum(np.abs(forward[z]) ** 2, axis=0)
    b = np.sum(np.abs(backward[z]) ** 2, axis=0)
    return f / (f + b)


def direction(fraction: float) -> str:
    """"forward" when the forward fraction is >= 0.5, else "backward"."""
    return "forward" if fraction >= 0.5 else "backward"


#: A mode whose forward fraction is within this of 1/2 whirls neither way: it moves in a plane.
PLANAR_TOLERANCE = 1e-6


def mode_direction(fraction: float) -> str:
    """A damped mode's whirl: "planar" within :data:`PLANAR_TOLERANCE` of a forward fraction 1/2 (the modes
    at rest on anisotropic bearings, which move along x or y), else :func:`direction`'s."""
    return "planar" if abs(fraction - 0.5) <= PLANAR_TOLERANCE else direction(fraction)


def whirls(mode_dir: str, wanted: str | None) -> bool:
    """Whether a mode of direction ``mode_dir`` answers to a search for ``wanted`` whirl (None: any): a planar
    mode answers to both, as either excitation drives it."""
    return wanted is None or mode_dir in (wanted, "planar")


@dataclass(frozen=True, eq=False)
class SpeedSystem:
    """K, D, M (sparse, complex) of the equation M x'' + D x' + K x = f at spin speed ``speed``:
    x = z (``doubled`` False) or x = [z; conj(z)] (True), D holding the gyroscopic -j Omega G."""

    speed: float
    doubled: bool
    K: sp.csr_array
    D: sp.csr_array
    M: sp.csr_array

    @classmethod
    def of(cls, model: Model, speed: float, doubled_form: bool | None = None, warn: bool = False) -> SpeedSystem:
        """The equations of ``model`` at ``speed``; ``doubled_form`` by default where a bearing couples
        z with conj(z) (:attr:`Model.is_isotropic` False)."""
        doubled_form = not model.is_isotropic if doubled_form is None else doubled_form
        k_f, k_b, c_f, c_b = directional_matrices(model, speed, warn)
        g = sp.csr_array(model.G)
        if doubled_form:
            return cls(float(speed), True, doubled(k_f, k_b),
                       sp.csr_array(doubled(c_f, c_b) - 1j * speed * sp.block_diag([g, -g])),
                       sp.csr_array(sp.block_diag([model.M, model.M]), dtype=complex))
        return cls(float(speed), False, k_f, sp.csr_array(c_f - 1j * speed * g), sp.csr_array(model.M, dtype=complex))

    def pencil(self, s: complex) -> sp.csr_array:
        """s^2 M + s D + K: the equation's operator on x(t) = X e^{s t}."""
        return sp.csr_array(s * s * self.M + s * self.D + self.K)


class HarmonicBands:
    """The (z, conj z) equations of a model for x(t) = X e^{j w t} at many spin speeds Omega at once,
    K2 + j w D2 - w^2 M2 in LAPACK band storage (interleaved order [z_0, conj z_0, z_1, ...],
    half-bandwidth :data:`KD_DOUBLED`), each solved by one banded LU (``zgbsv``).

    The constant parts are banded once; each speed adds only its spin-dependent gyroscopic term and
    its bearings' coefficients (:func:`rotorsim.assembly.bearing_terms`, one PCHIP evaluation per
    bearing for all speeds).
    """

    def __init__(self, model: Model):
        self.model, n = model, model.n_dof
        self.n = 2 * n
        one, flip = sp.identity(2, format="csr"), sp.diags_array([1.0, -1.0], format="csr")

        def band(a, pattern) -> np.ndarray:
            return lapack_band(band_rows(sp.kron(a, pattern), KD_DOUBLED))

        self._k, self._c, self._m = (band(a, one) for a in (model.K, model.C, model.M))
        self._g = band(model.G, flip)         # +G on z, -G on conj(z): D2's -j Omega G2
        self.dofs = np.array([b.dof for b in model.bearings], dtype=np.int64)

    def matrices(self, speeds: np.ndarray, frequencies: np.ndarray) -> np.ndarray:
        """K2(Omega) + j w D2(Omega) - w^2 M2 at each pair (Omega, w), shape (speeds, 3 kd + 1, 2 n) in
        zgbsv storage (kd rows of LU fill-in on top)."""
        w = frequencies[:, None, None]
        ab = self._k + 1j * w * self._c - w * w * self._m + (w * speeds[:, None, None]) * self._g
        if len(self.dofs):
            t = bearing_terms(self.model, speeds, warn=False)         # (speeds, bearings)
            wb = frequencies[:, None]
            z, zbar = 2 * self.dofs, 2 * self.dofs + 1
            ab[:, KD_DOUBLED, z] += t.k_f + 1j * wb * t.c_f                      # z row, z column
            ab[:, KD_DOUBLED, zbar] += t.k_f.conj() + 1j * wb * t.c_f.conj()     # conj z row, conj z column
            ab[:, KD_DOUBLED - 1, zbar] += t.k_b + 1j * wb * t.c_b               # z row, conj z column
            ab[:, KD_DOUBLED + 1, z] += t.k_b.conj() + 1j * wb * t.c_b.conj()    # conj z row, z column
        fill = np.zeros((len(speeds), KD_DOUBLED, self.n), dtype=complex)
        return np.concatenate([fill, ab], axis=1)

    def solve(self, speeds, frequencies, rhs: np.ndarray, check_stable: bool = False) -> np.ndarray:
        """X (speeds, 2 n, columns) with A(Omega_i, w_i) X_i = rhs_i for rhs (speeds, 2 n, columns).

        ``check_stable`` is :class:`rotorsim.sampled_steady.SampledBands`' interface, ignored here: the continuous
        model's response is the particular solution wherever its equations are not singular (its stability is
        :mod:`rotorsim.modal`'s to judge), as before digital AMBs.

        Raises InputError at a speed where the system is singular to working precision: an exact zero
        pivot, or a pivot below :data:`SUSPECT` times the 1-norm and LAPACK's estimate of the reciprocal
        condition number below :data:`SINGULAR` (an undamped rotor at a natural frequency)."""
        speeds = np.asarray(speeds, dtype=float)
        frequencies = np.asarray(frequencies, dtype=float)
        out = np.empty(rhs.shape, dtype=complex)
        chunk = max(1, 2**23 // (16 * (3 * KD_DOUBLED + 1) * self.n))       # at most 8 MB of bands at once
        kd = KD_DOUBLED
        for start in range(0, len(speeds), chunk):
            part = slice(start, start + chunk)
            bands = self.matrices(speeds[part], frequencies[part])
            norms = np.abs(bands).sum(axis=1).max(axis=1)                     # the 1-norm of each matrix
            for i, ab in enumerate(bands):
                lu, pivots, info = lapack.zgbtrf(ab, kd, kd, overwrite_ab=1)
                suspect = info != 0 or np.abs(lu[2 * kd]).min() < SUSPECT * norms[i]   # a small pivot
                if suspect and (info != 0 or lapack.zgbcon(kd, kd, lu, pivots, norms[i])[0] < SINGULAR):
                    w, f = speeds[start + i], frequencies[start + i]
                    where = f"spin speed {w:g} rad/s" + ("" if f == w else f", whirl frequency {f:g} rad/s")
                    raise InputError(f"the rotor's equations are singular at {where} (to working precision: an "
                                     "undamped rotor at a natural frequency): its steady response is unbounded "
                                     "there; add damping or move the speed")
                out[start + i] = lapack.zgbtrs(lu, kd, kd, rhs[start + i], pivots)[0]
        return out
