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

:func:`damped_modes` is the one place that says which modes a rotor has: the sampled system's with digital AMBs,
else the continuous model's; the damped critical speeds and the verifier's expectation take theirs from it, and
:mod:`rotorsim.sampled_steady` gives the sampled system's steady response from the same :class:`Plant`.  An
engine that does not sample the controllers (numpy, the rotor FMU alone) runs :func:`continuous_rotor`
(:func:`runs_continuous` warns of it).
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass, replace

import numpy as np
import scipy.linalg as la
import scipy.sparse as sp

from .assembly import Model
from .cosim.loop import LoopMode, matched_modes
from .cosim.ports import amb_supports, force_columns
from .errors import InputError, RotorWarning
from .modal import DampedMode, log_decrement, modal
from .model import Rotor, Support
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


def continuous_rotor(rotor: Rotor) -> Rotor:
    """``rotor`` with its digital AMBs replaced by their ideal continuous controllers (no sampling, no low-pass):
    the machine an engine that does not sample them (numpy, the rotor FMU alone) simulates."""
    return replace(rotor, supports=tuple(replace(s, sample_period=0.0, lowpass=0.0) if s.digital else s
                                         for s in rotor.supports))


def runs_continuous(rotor: Rotor, engine) -> bool:
    """Whether ``engine`` (an Engine) runs ``rotor``'s digital AMBs as continuous controllers: it does unless it
    says it samples them (``samples_controllers``, the libcosim engines).  A warning says so when it does."""
    if not any(s.digital for s in rotor.supports) or getattr(engine, "samples_controllers", False):
        return False
    warnings.warn(RotorWarning(f"rotor '{rotor.name}': this engine runs the digital AMBs as their continuous "
                               "controllers (the sampled ones run in libcosim: --engine cosim); its runs and their "
                               "prediction are of the continuous machine", "continuous controllers"), stacklevel=2)
    return True


def rotor_as_run(rotor: Rotor, engine) -> Rotor:
    """The machine ``engine`` simulates for ``rotor``: the rotor itself, or, when the engine runs its digital AMBs as
    continuous controllers (:func:`runs_continuous`, warned of), :func:`continuous_rotor`."""
    return continuous_rotor(rotor) if runs_continuous(rotor, engine) else rotor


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
    ambs = digital_ambs(model)
    dofs = [int(model.z_dof(node)) for node, _ in ambs]      # type: ignore[arg-type]  # an AMB node moves
    k = np.zeros(model.n_dof)
    c = np.zeros(model.n_dof)
    for dof, (_, s) in zip(dofs, ambs, strict=True):
        k[dof] += s.equivalent_k + s.ks          # = kp: the controller's share; -ks stays
        c[dof] += s.equivalent_c
    return replace(model, K=sp.csr_array(model.K - sp.diags_array(k)), C=sp.csr_array(model.C - sp.diags_array(c))), \
        dofs


class Plant:
    """The rotor between samples: X' = A X + B y (X = (x, x'), x = z or [z; conj z] as ``doubled``; by default as
    SpeedSystem.of decides), its digital AMBs' command gains K_c (y = K_c X unfiltered) and their filters' a.  What
    does not depend on the spin speed (the plant, M^-1, B, K_c) is built once; :meth:`a_at` gives A at a speed."""

    def __init__(self, model: Model, doubled: bool | None = None):
        self.period = period_of(model)
        self.plant, _ = _plant(model)
        self.doubled = not model.is_isotropic if doubled is None else doubled
        columns = force_columns(model, digital_ambs(model), self.doubled)
        n = model.n_dof * (2 if self.doubled else 1)
        e = np.zeros((n, len(columns)))
        self.gain = np.zeros((len(columns), 2 * n))
        for j, (dof, s) in enumerate(columns):
            e[dof, j] = 1.0
            self.gain[j, dof], self.gain[j, n + dof] = s.kp, s.kd
        self.a_filter = np.array([s.filter_pole for _, s in columns])
        m = SpeedSystem.of(self.plant, 0.0, self.doubled).M.toarray()
        self.m_inv = la.inv(m)
        self.b = np.vstack([np.zeros((n, len(columns))), -self.m_inv @ e])          # the force on the node is -y

    def a_at(self, speed: float) -> np.ndarray:
        """A at spin ``speed`` (the gyroscopic term, and any other bearing's coefficients there)."""
        system = SpeedSystem.of(self.plant, speed, self.doubled)
        n = self.m_inv.shape[0]
        return np.block([[np.zeros((n, n)), np.eye(n)],
                         [-self.m_inv @ system.K.toarray(), -self.m_inv @ system.D.toarray()]])

    def over_period(self, speed: float, forces: np.ndarray | None = None,
                    frequency: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """The closed-loop map of (X_k, y_{k-1}) over one sample period at ``speed`` (module docstring), and the
        share Gamma_f of X_{k+1} of ``forces`` e^{j frequency t} (rows of x, columns; none by default) from one
        exponential: the top-right blocks of expm([[A, B, B_f F], [0, 0, 0], [0, 0, j w]] T)."""
        a = self.a_at(speed)
        size, inputs = a.shape[0], self.b.shape[1]
        forces = np.zeros((size // 2, 0)) if forces is None else forces
        columns = forces.shape[1]
        lifted = np.zeros((size + inputs + columns,) * 2, dtype=complex)
        lifted[:size, :size], lifted[:size, size:size + inputs] = a, self.b
        lifted[size // 2:size, size + inputs:] = self.m_inv @ forces
        lifted[size + inputs:, size + inputs:] = 1j * frequency * np.eye(columns)
        e = la.expm(lifted * self.period)
        phi, gamma = e[:size, :size], e[:size, size:size + inputs]
        keep = np.diag(1 - self.a_filter)
        loop = np.block([[phi + gamma @ keep @ self.gain, gamma @ np.diag(self.a_filter)],
                         [keep @ self.gain, np.diag(self.a_filter)]])
        return loop, e[:size, size + inputs:]


def closed_loop(model: Model, speed: float) -> np.ndarray:
    """The sampled system's closed-loop map over one sample period at spin ``speed`` (module docstring)."""
    return Plant(model).over_period(speed)[0]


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


def sampled_damped_modes(model: Model, speed: float, count: int = 4) -> tuple[DampedMode, ...]:
    """The sampled system's modes at ``speed`` as damped modes: each of the ideal continuous model's ``count``
    lowest with the sampled root that answers to it (s = ln(mu) / T, read through its alias above the Nyquist
    frequency), whirling as the continuous mode does (its forward fraction); by ascending damped frequency."""
    continuous = modal(model, [speed], count)[0].modes
    found = sampled_modes(model, speed, count, continuous=continuous).modes
    modes = [DampedMode(m.root, abs(m.root.imag), -m.root.real / abs(m.root), log_decrement(m.root),
                        c.forward_fraction, c.direction, m.root.real <= 0)
             for m, c in zip(found, continuous, strict=True)]
    return tuple(sorted(modes, key=lambda m: m.frequency))


def damped_modes(model: Model, speed: float, count: int = 4) -> tuple[DampedMode, ...]:
    """The ``count`` lowest damped modes at ``speed`` of the machine the rotor file describes: with digital AMBs
    the sampled system's (:func:`sampled_damped_modes`), else the continuous model's (:func:`rotorsim.modal.modal`).
    The damped critical speeds and the verifier's expectation are of these."""
    if digital_ambs(model):
        return sampled_damped_modes(model, speed, count)
    return modal(model, [speed], count)[0].modes
