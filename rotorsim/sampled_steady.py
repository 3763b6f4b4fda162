"""The steady forced response of a rotor with digital AMBs: the sampled system's, exactly, at the sample instants.

A force f(t) = F e^{j w t} on the sampled system (:mod:`rotorsim.amb_sampled`: the rotor continuous between
samples, X' = A X + B y_k + B_f f, its AMBs' commands sampled, filtered and held) is, over one period from
t_k = k T, the input F e^{j w t_k} e^{j w tau}.  Its share of X_{k+1} is Gamma_f e^{j w t_k} with

    Gamma_f = int_0^T e^{A (T - tau)} B_f F e^{j w tau} dtau,

the top-right block of expm([[A, B_f F], [0, j w]] T) (computed with Phi and Gamma in one exponential).  The
system is invariant to a shift by T, so its steady state at the sample instants is S_k = S e^{j w t_k}
(S = (X, y) over the closed-loop map L of (X_k, y_{k-1})), and

    (e^{j w T} I - L) S = [Gamma_f; 0].

This is exact at the sample instants, aliasing included: the motion at w +- 2 pi m / T that the hold excites
and the sampler folds back is in it.  Between samples the orbit departs from S e^{j w t} by the hold's ripple,
a force step of order w T times the command over one period that the rotor's inertia filters at the sampling
frequency 2 pi / T: a relative part of order (w T)(omega_n T)^2 / (2 pi)^2 at a mode omega_n, below 1e-5 on
the verified rotors (tests/test_sampled_steady.py measures it against a time integration's 1X).

:class:`SampledBands` has the contract of :class:`rotorsim.speed_system.HarmonicBands` (interleaved (z, conj z)
rows, a solve per speed), so :class:`rotorsim.response.SteadySolver` and everything built on it (the peaks,
API 617's quantities, the verifier's expectation) answer for the machine the rotor file describes.
"""
from __future__ import annotations

import warnings

import numpy as np
import scipy.linalg as la

from .amb_sampled import Plant, period_of
from .assembly import Model
from .errors import InputError


class SampledBands:
    """The sampled system's steady response to forces x(t) = X e^{j w t} at spin speeds Omega, one matrix
    exponential and one dense solve per speed (module docstring); rows interleaved as
    :class:`rotorsim.speed_system.HarmonicBands`' [z_0, conj z_0, ...].  The parts that do not depend on the speed
    (:class:`rotorsim.amb_sampled.Plant`) are built once."""

    def __init__(self, model: Model, doubled: bool | None = None):
        self.model = model
        self.period = period_of(model)
        self.n = 2 * model.n_dof
        #: (z, conj z) together (anisotropic rotors), else z alone; ``doubled`` forces the form.
        self.doubled = not model.is_isotropic if doubled is None else doubled
        self.plant = Plant(model, self.doubled)

    def _steady(self, speed: float, w: float, forces: np.ndarray, check: bool) -> np.ndarray:
        """The rows of x of the steady state at the sample instants for ``forces`` e^{j w t} (``check``: refuse an
        unstable map first, :meth:`_refuse_unstable`'s error)."""
        loop, gamma_f = self.plant.over_period(speed, forces, w)
        if check:
            self._refuse_unstable(speed, float(np.abs(np.linalg.eigvals(loop)).max()))
        lhs = np.exp(1j * w * self.period) * np.eye(loop.shape[0]) - loop
        right = np.vstack([gamma_f, np.zeros((loop.shape[0] - gamma_f.shape[0], gamma_f.shape[1]))])
        with warnings.catch_warnings():      # its rows mix metres, m/s and newtons: LAPACK's rcond misleads
            warnings.simplefilter("ignore", la.LinAlgWarning)
            try:
                state = la.solve(lhs, right)
            except la.LinAlgError:
                state = np.full(right.shape, np.nan)
        if not np.all(np.isfinite(state)):
            raise InputError(f"the sampled system is singular at spin speed {speed:g} rad/s, whirl frequency "
                             f"{abs(w):g} rad/s (an undamped sampled mode there): its steady response is unbounded; "
                             "add damping or move the speed")
        return state[:forces.shape[0]]

    def solve(self, speeds, frequencies, rhs: np.ndarray, check_stable: bool = False) -> np.ndarray:
        """X (speeds, 2 n, columns), interleaved, at the sample instants, for forces rhs (speeds, 2 n, columns).

        On an isotropic rotor z and conj z do not couple: the z rows are solved in z at w, the conj z rows as the
        conjugate of z's response to their conjugate at -w (half the size each; the map in z holds every mode).

        Raises InputError where e^{j w T} is an eigenvalue of the closed-loop map exactly (an undamped sampled
        mode at the forcing frequency: no finite solution), and with ``check_stable`` where the map is unstable
        (its spectral radius from the same map, at no second exponential)."""
        speeds = np.asarray(speeds, dtype=float)
        frequencies = np.asarray(frequencies, dtype=float)
        out = np.zeros(rhs.shape, dtype=complex)
        half = self.n // 2
        for i, (speed, w) in enumerate(zip(speeds, frequencies, strict=True)):
            forward, backward = rhs[i, 0::2], rhs[i, 1::2]
            if self.doubled:
                x = self._steady(float(speed), float(w), np.concatenate([forward, backward]), check_stable)
                out[i, 0::2], out[i, 1::2] = x[:half], x[half:]
                continue
            check = check_stable
            if np.any(forward) or not np.any(backward):
                out[i, 0::2] = self._steady(float(speed), float(w), forward, check)
                check = False
            if np.any(backward):
                out[i, 1::2] = np.conj(self._steady(float(speed), -float(w), np.conj(backward), check))
        return out

    def _refuse_unstable(self, speed: float, radius: float) -> None:
        if radius >= 1.0:
            raise InputError(f"the sampled system (digital AMBs, sample period {self.period:g} s) is unstable at "
                             f"spin speed {speed:g} rad/s (spectral radius {radius:.6f}): it has no steady "
                             "response; a shorter sample_period or a higher lowpass stabilises it "
                             "(`rotorsim modal` names the growing root)")
