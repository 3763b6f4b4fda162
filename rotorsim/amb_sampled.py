"""A rotor with digital magnetic-bearing controllers as the sampled-data system it is.

A digital AMB (``sample_period`` T > 0 on an ``amb`` support, :class:`rotorsim.model.Support`) samples its
journal's z and z' at t_k = k T, forms the command u_k = kp z(t_k) + kd z'(t_k), filters it by a first-order
low-pass of cutoff f_c (``lowpass``, Hz; y_k = a y_{k-1} + (1 - a) u_k, a = exp(-2 pi f_c T), a = 0
without one) and holds y_k over [t_k, t_{k+1}) (zero-order hold).  Its actuator's negative stiffness ks
stays continuous: the bearing's force is f = ks z(t) - y_k, which is f = -(kp - ks) z - kd z' of the
continuous AMB as T -> 0 without a filter.

The rotor between samples is linear and continuous: with X = (z, z') and its AMBs' commands as the input,
X' = A X + B y, A = [[0, I], [-M^-1 K_p, -M^-1 D]] (K_p the rotor's K without its digital AMBs' equivalent
springs, their -ks instead; D its damping without their kd and with the gyroscopic term at the spin
speed; :class:`rotorsim.speed_system.SpeedSystem`), B = [[0], [-M^-1 E]] (E puts each AMB's force on its
node).  Over one period, exactly (the hold makes y constant), X_{k+1} = Phi X_k + Gamma y_k with
[[Phi, Gamma], [0, I]] = expm([[A, B], [0, 0]] T).  With y_k = a y_{k-1} + (1 - a) K_c X_k (K_c: kp on
each AMB's z, kd on its z') the closed-loop map of (X_k, y_{k-1}) is

    [[Phi + (1 - a) Gamma K_c, a Gamma], [(1 - a) K_c, a I]],

and its eigenvalues mu give the sampled system's modes, s = ln(mu) / T: stable iff every |mu| < 1.  Each
is matched to a mode of the ideal continuous model (every AMB its spring-damper, :func:`rotorsim.modal.modal`)
by :func:`rotorsim.cosim.loop.matched_modes`, a mode above the Nyquist frequency pi / T read through its
alias.  Continuous AMBs (T = 0) stay the spring-dampers they are in the eigen analysis.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp

from .assembly import Model
from .cosim.loop import LoopMode, matched_modes
from .cosim.ports import amb_supports
from .errors import InputError
from .modal import modal
from .model import Support
from .speed_system import SpeedSystem


@dataclass(frozen=True)
class SampledAnalysis:
    """The sampled system at one spin speed: the period, the spectral radius and the matched modes."""

    speed: float
    period: float
    spectral_radius: float
    modes: tuple[LoopMode, ...]
    growth_rate: float = 0.0            # Re s of the root of largest |mu| (1/s)
    growth_frequency: float = 0.0       # |Im s| of it (rad/s), within the Nyquist frequency pi / T (its alias)

    @property
    def stable(self) -> bool:
        return self.spectral_radius < 1.0

    def as_dict(self) -> dict:
        return {"speed": self.speed, "sample_period": self.period, "stable": self.stable,
                "spectral_radius": self.spectral_radius, "growth_rate": self.growth_rate,
                "growth_frequency": self.growth_frequency,
                "modes": [{"frequency": m.frequency, "damping_ratio": m.damping_ratio,
                           "sampled_frequency": m.cosim_frequency, "sampled_damping_ratio": m.cosim_damping_ratio}
                          for m in self.modes]}


def digital_ambs(model: Model) -> list[tuple[int, Support]]:
    """(node, support) of the model's digital AMBs, left to right."""
    return [(node, s) for node, s in amb_supports(model) if s.digital]


def period_of(model: Model) -> float:
    """The one sample period of the model's digital AMBs (they must share it: one controller's clock)."""
    periods = sorted({s.sample_period for _, s in digital_ambs(model)})
    if not periods:
        raise InputError("the rotor has no digital AMB (an amb support with sample_period > 0)")
    if len(periods) > 1:
        raise InputError(f"the digital AMBs must share one sample_period (one controller's clock), got "
                         f"{', '.join(f'{p:g}' for p in periods)} s")
    return periods[0]


def _plant(model: Model) -> tuple[Model, list[int]]:
    """The model without its digital AMBs' equivalent springs and dampers, their -ks springs instead, and their
    free z DOF."""
    from dataclasses import replace

    ambs = digital_ambs(model)
    dofs = [int(model.z_dof(node)) for node, _ in ambs]      # type: ignore[arg-type]  # an AMB node moves
    k = np.zeros(model.n_dof)
    c = np.zeros(model.n_dof)
    for dof, (_, s) in zip(dofs, ambs, strict=True):
        k[dof] += s.equivalent_k + s.ks          # = kp: the controller's share; -ks stays
        c[dof] += s.equivalent_c
    return replace(model, K=sp.csr_array(model.K - sp.diags_array(k)), C=sp.csr_array(model.C - sp.diags_array(c))), \
        dofs


def closed_loop(model: Model, speed: float) -> np.ndarray:
    """The sampled system's closed-loop map over one sample period at spin ``speed`` (module docstring)."""
    T = period_of(model)
    plant, dofs = _plant(model)
    system = SpeedSystem.of(plant, speed)
    m, d, k = (a.toarray() for a in (system.M, system.D, system.K))
    n = m.shape[0]
    ambs = digital_ambs(model)
    columns = list(zip(dofs, ambs, strict=True))
    if system.doubled:                           # (z, conj z): each AMB acts on conj z alike
        columns += [(model.n_dof + dof, amb) for dof, amb in zip(dofs, ambs, strict=True)]
    e = np.zeros((n, len(columns)))
    gain = np.zeros((len(columns), 2 * n))
    for j, (dof, (_, s)) in enumerate(columns):
        e[dof, j] = 1.0
        gain[j, dof], gain[j, n + dof] = s.kp, s.kd
    a_filter = np.array([math.exp(-2 * math.pi * s.lowpass * T) if s.lowpass else 0.0 for _, (_, s) in columns])
    m_inv = la.inv(m)
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-m_inv @ k, -m_inv @ d]])
    b = np.vstack([np.zeros((n, len(columns))), -m_inv @ e])          # the force on the node is -y
    lifted = la.expm(np.block([[a, b], [np.zeros((len(columns), 2 * n + len(columns)))]]) * T)
    phi, gamma = lifted[:2 * n, :2 * n], lifted[:2 * n, 2 * n:]
    keep = np.diag(1 - a_filter)
    return np.block([[phi + gamma @ keep @ gain, gamma @ np.diag(a_filter)], [keep @ gain, np.diag(a_filter)]])


def sampled_modes(model: Model, speed: float, modes: int = 4, continuous=None) -> SampledAnalysis:
    """The sampled system's modes at ``speed`` beside the ideal continuous model's ``modes`` lowest ones
    (``continuous``: those, when already computed)."""
    T = period_of(model)
    mu = np.linalg.eigvals(closed_loop(model, speed)).astype(complex)
    reference = continuous if continuous is not None else modal(model, [speed], modes)[0].modes
    found = matched_modes(mu, T, reference, doubled=not model.is_isotropic, unwrap=True)
    worst = np.log(mu[np.argmax(np.abs(mu))]) / T
    return SampledAnalysis(float(speed), T, float(np.abs(mu).max()), tuple(found), float(worst.real),
                           float(abs(worst.imag)))
