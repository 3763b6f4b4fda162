"""One mode's free decay (or growth): its modal coordinate, the fit of its root, the fitted envelope.

A free run that starts from the state of one damped mode s = -sigma + j omega_d
(:mod:`verification.damping`) moves as z(t) = Z_a e^{st} + conj(Z_b) e^{conj(s) t}
at every node.  Its modal coordinate is the projection on the initial
displacement z0 (all nodes),

    q(t) = z0^H z(t) / (z0^H z0),     q(0) = 1,

a combination of e^{st} and e^{conj(s) t} like every node's x and y.  So Re q
and Im q obey one real recursion r[n+1] = p1 r[n] + p2 r[n-1] of the samples
(interval H); least squares over both gives (p1, p2), the root mu of
mu^2 = p1 mu + p2 with Im mu > 0 gives s = ln(mu) / H, the frequency |Im s| and
the log decrement -2 pi Re s / |Im s| (:func:`fit_root`).  The envelope is
A e^{Re(s) t}, A the least-squares fit to |q| (on bearings |q| ripples at
2 omega_d about it: Z_b != 0).

The verifier (:func:`verification.damping.verify_damping`) and ``rotorsim
inspect`` (from the logged q) both fit with :func:`fit_root`: one place.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rotorsim.errors import VerificationError
from rotorsim.modal import log_decrement


def modal_coordinate(z: np.ndarray, z0: np.ndarray) -> np.ndarray:
    """q(t) = z0^H z(t) / (z0^H z0) of samples ``z`` (n, nodes) and the initial displacement ``z0`` (nodes,)."""
    z0 = np.asarray(z0, dtype=complex)
    return np.asarray(z, dtype=complex) @ z0.conj() / np.vdot(z0, z0).real


def fit_root(q: np.ndarray, interval: float) -> complex:
    """s = ln(mu) / H of the damped sinusoids Re q and Im q sampled every ``interval`` = H seconds."""
    series = np.column_stack([np.asarray(q).real, np.asarray(q).imag])
    series = series[:, np.abs(series).max(axis=0) > 0]
    if series.shape[1] == 0 or len(series) < 4:
        raise VerificationError(f"the free run did not move ({len(series)} samples): no mode to measure")
    lhs = np.concatenate([np.stack([series[1:-1, i], series[:-2, i]], axis=1) for i in range(series.shape[1])])
    rhs = np.concatenate([series[2:, i] for i in range(series.shape[1])])
    (p1, p2), *_ = np.linalg.lstsq(lhs, rhs, rcond=None)
    roots = np.roots([1.0, -p1, -p2]).astype(complex)
    mu = roots[np.argmax(roots.imag)]
    if not mu.imag > 0:
        raise VerificationError(f"the free run does not oscillate (recursion roots {roots})")
    return complex(np.log(mu) / interval)


def frequency_and_log_dec(s: complex) -> tuple[float, float]:
    """(|Im s|, log decrement) of a root s, the log decrement as the damped modes report it
    (:func:`rotorsim.modal.log_decrement`)."""
    return float(abs(s.imag)), log_decrement(s)


@dataclass(frozen=True, eq=False)
class DecayTrace:
    """The modal coordinate q (complex, (n,)) of a free run at times ``t`` (s), sampled every
    ``interval`` s, and the root ``s`` fitted to it."""

    t: np.ndarray
    q: np.ndarray
    interval: float
    s: complex

    @classmethod
    def of(cls, t: np.ndarray, q: np.ndarray, interval: float) -> DecayTrace:
        return cls(np.asarray(t, dtype=float), np.asarray(q, dtype=complex), float(interval), fit_root(q, interval))

    @property
    def amplitude(self) -> np.ndarray:
        """|q(t)|."""
        return np.abs(self.q)

    @property
    def envelope(self) -> np.ndarray:
        """A e^{Re(s) t}, A fitted to |q| by least squares."""
        shape = np.exp(self.s.real * self.t)
        return shape * float(self.amplitude @ shape / (shape @ shape))
