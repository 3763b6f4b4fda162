"""A package whose AMB controllers are digital, co-simulated: its loop analysed, and its communication step chosen
by that analysis (docs/cosim.md, section 7).

A digital controller samples every T (:mod:`rotorsim.amb_sampled`); its delay is physical, and the sampled system
is the machine.  What libcosim's master adds is its own delay: the package steps at H = T / N (a whole number of
nanoseconds dividing T, so that every sample falls on a communication point), and over each communication step
[t_c, t_c + H) the rotor FMU holds the force the controller FMU output at t_c, computed from the motion it held,
the rotor's at t_c - H (c/amb_model.c; the master reads every output before it sets the new inputs):

- the actuator's ks (z + lead z') at t_c - H, ``lead`` compensating that delay on it only (the controllers' lead,
  :data:`rotorsim.cosim.loop.COMPENSATION` steps by default);
- the held command y.  At a sample instant t_k the controller's output, read before its step takes sample k, is
  that sample formed from the motion at t_k - H (a y_{k-1} + (1 - a) K_c x(t_k - H)); its step then takes sample
  k from the motion at t_k itself, which it outputs from t_k + H to t_{k+1}.

A continuous controller beside digital ones (sample_period 0 on that AMB) outputs its PD law of the motion at
t_c - H over every step, as in :func:`rotorsim.cosim.loop.closed_loop`.

With the state (x_c, u_c, y) at t_c (x the rotor's (z, z'), u the ports' forces over the step, y the latest sample)
one communication step is linear (:class:`rotorsim.cosim.loop.RotorStep` for the rotor FMU's own Newmark steps),
and the N of one period give the co-simulation's map over T.  Its eigenvalues mu, as s = ln(mu) / T, are compared
mode by mode with the sampled system's roots (both matched to the continuous model's modes,
:func:`rotorsim.cosim.loop.matched_modes`): the co-simulation's own error.  The default step is the largest T / N,
from the rotor FMU's internal step down, at which the co-simulation is stable and every mode up to the run's top
speed keeps the sampled system's frequency within :data:`rotorsim.cosim.loop.FREQUENCY_TOLERANCE` and damping
ratio within :data:`rotorsim.cosim.loop.DAMPING_TOLERANCE` (at least :data:`DIGITAL_STEPS` steps a period).
"""
from __future__ import annotations

import math

import numpy as np

from ..amb_sampled import SampledAnalysis, period_of, sampled_modes
from ..assembly import Model
from ..errors import InputError
from .loop import COMPENSATION, LoopAnalysis, LoopMode, RotorStep, StepChoice, internal_steps, matched_modes, run_speeds

#: A package with digital controllers steps at least this many times a period.
DIGITAL_STEPS = 5
#: ... and at most this many (its steps are then at least T / MAX_STEPS).
MAX_STEPS = 200


def divisor_steps(period: float, least: int, most: int = MAX_STEPS) -> list[float]:
    """The steps T / N, least <= N <= most, that are whole numbers of nanoseconds dividing ``period`` T exactly,
    largest first."""
    ns = round(period * 1e9)
    if abs(period * 1e9 - ns) > 1e-6 * max(ns, 1):
        raise InputError(f"the controllers' sample period {period:.6g} s is not a whole number of nanoseconds: "
                         "libcosim's steps cannot divide it")
    return [ns // n * 1e-9 for n in range(max(least, 1), most + 1) if ns % n == 0]


def sampled_machine(model: Model, speeds) -> tuple[dict, SampledAnalysis]:
    """The sampled system (the machine itself, :func:`rotorsim.amb_sampled.sampled_modes`) analysed at each of
    ``speeds``, and the analysis of largest spectral radius among them."""
    sampled = {float(w): sampled_modes(model, float(w), 4) for w in speeds}
    return sampled, max(sampled.values(), key=lambda a: a.spectral_radius)


def divides_period(period: float, step: float) -> bool:
    """Whether ``step`` divides the sample period (a whole number of steps within 1e-6): every sample then falls
    on a communication point."""
    return abs(period / step - round(period / step)) <= 1e-6


def period_map(model: Model, step: float, internal_step: float, speed: float, lead: float = 0.0) -> np.ndarray:
    """The co-simulation's map of (x, u, y) over one sample period at spin ``speed`` (module docstring), at the
    communication step ``step`` (T / N)."""
    T = period_of(model)
    parts = round(T / step)
    if abs(parts * step - T) > 1e-9 * T:
        raise InputError(f"communication step {step:.6g} s does not divide the sample period {T:.6g} s")
    rotor = RotorStep.of(model, step, internal_step, speed)
    n, m = rotor.n, len(rotor.columns)
    k_c = np.zeros((m, 2 * n))            # a digital controller's command gains: kp z + kd z'
    k_s = np.zeros((m, 2 * n))            # ... and its actuator's ks (z + lead z')
    a = np.zeros(m)
    k_0 = np.zeros((m, 2 * n))            # a continuous controller's -(kp - ks) (z + lead z') - kd z' (section 6)
    for j, (dof, s) in enumerate(rotor.columns):
        if s.digital:
            k_c[j, dof], k_c[j, n + dof] = s.kp, s.kd
            k_s[j, dof], k_s[j, n + dof] = s.ks, s.ks * lead
            a[j] = s.filter_pole
        else:
            k_0[j, dof], k_0[j, n + dof] = s.kp - s.ks, s.kd + (s.kp - s.ks) * lead
    size = 2 * n + 2 * m
    x, u, y = slice(0, 2 * n), slice(2 * n, 2 * n + m), slice(2 * n + m, size)
    keep, filt = np.diag(a), np.diag(1 - a) @ k_c
    total = np.eye(size, dtype=complex)
    for j in range(parts):
        one = np.zeros((size, size), dtype=complex)
        one[x, x], one[x, u] = rotor.step_x, rotor.step_u
        y_row = np.zeros((m, size))                     # y after this step: sampled at j = 0 from x_c
        if j == 0:
            y_row[:, x], y_row[:, y] = filt, keep
        else:
            y_row[:, y] = np.eye(m)
        one[y] = y_row
        one[u, x] = k_s - k_0                           # the force over the next step: ks C x_c - (output)
        if j == parts - 1:                              # the next instant is a sample: its output from x_c
            one[u] -= keep @ y_row
            one[u, x] -= filt
        else:
            one[u] -= y_row
        total = one @ total
    return total


def analyse_digital(model: Model, step: float, internal_step: float, speed: float, modes: int = 4,
                    lead: float = 0.0, sampled=None) -> LoopAnalysis:
    """The co-simulation at ``step`` against the sampled system at ``speed`` (``sampled``: its
    :func:`rotorsim.amb_sampled.sampled_modes` when already computed): each LoopMode's reference is the sampled
    root (frequency, damping ratio), its co-simulated one the period map's."""
    T = period_of(model)
    sampled = sampled if sampled is not None else sampled_modes(model, speed, modes)
    mu = np.linalg.eigvals(period_map(model, step, internal_step, speed, lead)).astype(complex)
    continuous = [_Root(m) for m in sampled.modes]
    found = matched_modes(mu, T, continuous, doubled=not model.is_isotropic, unwrap=True)
    compared = tuple(LoopMode(r.cosim_frequency, r.cosim_damping_ratio, f.cosim_frequency, f.cosim_damping_ratio,
                              f.root) for r, f in zip(sampled.modes, found, strict=True))
    worst = np.log(mu[np.argmax(np.abs(mu))]) / T
    return LoopAnalysis(float(speed), step, internal_steps(step, internal_step), float(np.abs(mu).max()),
                        float(worst.real), float(abs(worst.imag)), compared)


class _Root:
    """A sampled root as matched_modes takes a reference mode: frequency, damping ratio, direction, eigenvalue."""

    def __init__(self, mode: LoopMode):
        self.frequency, self.damping_ratio = mode.cosim_frequency, mode.cosim_damping_ratio
        self.eigenvalue = mode.root
        self.direction = "forward" if mode.root.imag > 0 else "backward"


def digital_choice(model: Model, internal_step: float, omega, lead_steps: float = COMPENSATION,
                   step: float | None = None, sampled=None) -> StepChoice:
    """The co-simulation of ``model``'s package over the profile speeds ``omega`` (:func:`rotorsim.cosim.loop.
    run_speeds`) at ``step``, or by default at the largest T / N that is stable and accurate there (module
    docstring); ``sampled``: the sampled system's analyses at those speeds, when already made."""
    speeds, top = run_speeds(omega)
    T = period_of(model)
    sampled = sampled or sampled_machine(model, speeds)[0]

    def at(h: float) -> StepChoice:
        lead = lead_steps * h
        return StepChoice(h, tuple(analyse_digital(model, h, internal_step, w, lead=lead, sampled=sampled[w])
                                   for w in speeds), lead)

    if step is not None:
        return at(step)
    least = max(DIGITAL_STEPS, math.ceil(T / internal_step - 1e-9))
    for h in divisor_steps(T, least):
        choice = at(h)
        if choice.stable and choice.accurate(top):
            return choice
    raise InputError(f"no communication step T / N (N from {least} to {MAX_STEPS}) keeps the co-simulation of the "
                     f"digital controllers (T = {T:.6g} s) stable and accurate: give the step explicitly")
