"""The co-simulated rotor-controller loop as the sampled-data system it is, analysed before a run.

libcosim's fixed-step master (docs/cosim.md, section 4) steps the rotor FMU over [t_k, t_k + H]
with its port forces u_k held, then copies outputs to inputs.  The rotor FMU integrates with
average-acceleration Newmark, ceil(H / h0) equal internal steps h per communication step
(rotorsim/fmu/c/model_step.c), the force evaluated at the end of each internal step; each
communication step starts from (z, z') and the acceleration of its new force,
a = M^-1 (E u - D z' - K z) (a port force that jumps makes it recomputed).  One internal step of
X = (z, z', z'') is the linear map

    X1 = P X + Q f,   S = M + h/2 D + h^2/4 K,
    a1 = S^-1 (f - D (v + h/2 a) - K (z + h v + h^2/4 a)),  z1 = z + h v + h^2/4 (a + a1),  v1 = v + h/2 (a + a1),

so one communication step maps x_k = (z, z') to x_{k+1} = T (Phi (L x_k + R u_k) + Gamma u_k) with
Phi = P^N, Gamma = (P^{N-1} + ... + 1) Q E (E puts each port's force on its node), L x + R u the
state with its acceleration and T the (z, z') of X.  Each controller FMU outputs
the PD law of the port motion it holds, -(kp - ks) z - kd z', read one step after its input was set
and applied by the rotor over the step after that: u_{k+1} = -K_c C X_k (the two-step loop delay).
The closed-loop map of the augmented state (x_k, u_k),

    [[T Phi L, T (Phi R + Gamma)], [-K_c C, 0]],

is built here from the matrices and steps the FMUs use (:func:`rotorsim.cosim.ports.without_ambs`,
:class:`rotorsim.speed_system.SpeedSystem` at the spin speed: the gyroscopic term and any bearing's
coefficients there).  The co-simulation is stable at that speed iff its spectral radius is below 1;
each eigenvalue mu maps to s = ln(mu) / H, whose frequency and damping ratio are compared with the
continuous model's modes (the equivalent rotor, each AMB its spring-damper: :func:`rotorsim.modal.modal`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.linalg as la

from ..assembly import Model
from ..errors import InputError
from ..modal import modal
from ..model import Support
from ..speed_system import SpeedSystem
from .ports import amb_supports, force_columns, without_ambs

#: H / h0 within this of an integer takes that many internal steps (as model_step.c's GRID_SNAP).
GRID_SNAP = 1e-9
#: A spectral radius within this above 1 is stable: rounding on an undamped (non-dissipative) loop.
MARGINAL = 1e-9
#: The damping ratio an undamped mode's co-simulated one is measured against (an absolute 1e-5 per 1 %).
DAMPING_FLOOR = 1e-3


@dataclass(frozen=True)
class LoopMode:
    """One continuous mode and the co-simulated eigenvalue that answers to it (frequencies in rad/s)."""

    frequency: float
    damping_ratio: float
    cosim_frequency: float
    cosim_damping_ratio: float
    root: complex = 0j        # the co-simulated s itself (1/s), read through its alias, Im s of the mode's sign

    @property
    def frequency_error(self) -> float:
        """Relative error of the co-simulated frequency."""
        return self.cosim_frequency / self.frequency - 1

    @property
    def damping_error(self) -> float:
        """Relative error of the co-simulated damping ratio (0 when both are 0; relative to
        :data:`DAMPING_FLOOR` for an undamped mode)."""
        return (self.cosim_damping_ratio - self.damping_ratio) / max(abs(self.damping_ratio), DAMPING_FLOOR)


@dataclass(frozen=True)
class LoopAnalysis:
    """The closed-loop map at one spin speed: its spectral radius, the fastest-growing eigenvalue (as
    s = ln(mu) / H: growth rate Re s in 1/s, frequency |Im s| in rad/s) and the compared modes."""

    speed: float
    communication_step: float
    internal_steps: int
    spectral_radius: float
    growth_rate: float
    growth_frequency: float
    modes: tuple[LoopMode, ...]

    @property
    def stable(self) -> bool:
        """Spectral radius below 1 (within :data:`MARGINAL` of it for an undamped rotor: Newmark's average
        acceleration neither damps nor excites, so an undamped loop sits on the unit circle)."""
        return self.spectral_radius < 1.0 + MARGINAL

    def as_dict(self) -> dict:
        return {"speed": self.speed, "stable": self.stable, "spectral_radius": self.spectral_radius,
                "growth_rate": self.growth_rate, "growth_frequency": self.growth_frequency,
                "modes": [{"frequency": m.frequency, "damping_ratio": m.damping_ratio,
                           "cosim_frequency": m.cosim_frequency, "cosim_damping_ratio": m.cosim_damping_ratio}
                          for m in self.modes]}


def internal_steps(communication_step: float, internal_step: float) -> int:
    """The rotor FMU's internal steps per communication step: ceil(H / h0), at least 1."""
    return max(1, math.ceil(communication_step / internal_step - GRID_SNAP))


def _step_map(system: SpeedSystem, h: float) -> tuple[np.ndarray, np.ndarray]:
    """P (3N square) and Q (3N x N) of one internal Newmark step."""
    m, d, k = (a.toarray() for a in (system.M, system.D, system.K))
    n = m.shape[0]
    s = m + h / 2 * d + h * h / 4 * k
    lu = la.lu_factor(s)
    a1 = la.lu_solve(lu, np.hstack([-k, -(d + h * k), -(h / 2 * d + h * h / 4 * k)]))
    b1 = la.lu_solve(lu, np.eye(n))
    eye, zero = np.eye(n), np.zeros((n, n))
    p = np.vstack([np.hstack([eye, h * eye, h * h / 4 * eye]) + h * h / 4 * a1,
                   np.hstack([zero, eye, h / 2 * eye]) + h / 2 * a1, a1])
    q = np.vstack([h * h / 4 * b1, h / 2 * b1, b1])
    return p, q


@dataclass(frozen=True, eq=False)
class RotorStep:
    """One communication step of the rotor FMU with its port forces held: x_{k+1} = ``step_x`` x_k + ``step_u`` u_k
    (x = (z, z') of the free DOF in the form SpeedSystem.of takes, u the ports' forces, ``columns`` their (DOF,
    support): each AMB on its z DOF, and in the (z, conj z) form again on conj z)."""

    step_x: np.ndarray
    step_u: np.ndarray
    columns: tuple[tuple[int, Support], ...]

    @property
    def n(self) -> int:
        """The size of x's z (or [z; conj z])."""
        return self.step_x.shape[0] // 2

    @classmethod
    def of(cls, model: Model, communication_step: float, internal_step: float, speed: float) -> RotorStep:
        free, _ = without_ambs(model)
        system = SpeedSystem.of(free, speed)
        n = system.M.shape[0]
        steps = internal_steps(communication_step, internal_step)
        p, q = _step_map(system, communication_step / steps)
        # Each port's force acts on its z DOF (and, in the (z, conj z) form, its conjugate on conj z).
        columns = force_columns(model, amb_supports(model), system.doubled)
        e = np.zeros((n, len(columns)))
        for j, (dof, _) in enumerate(columns):
            e[dof, j] = 1.0
        # [[P, Q E], [0, 1]]^N gives Phi = P^N and Gamma = sum P^i Q E at once.
        lifted = np.block([[p, q @ e], [np.zeros((len(columns), 3 * n)), np.eye(len(columns))]])
        power = np.linalg.matrix_power(lifted, steps)
        phi, gamma = power[:3 * n, :3 * n], power[:3 * n, 3 * n:]
        # Each step starts from the acceleration of its new force: a = M^-1 (E u - D v - K z) (model_step.c).
        m_lu = la.lu_factor(system.M.toarray())
        start = np.vstack([np.eye(2 * n), la.lu_solve(m_lu, -np.hstack([system.K.toarray(), system.D.toarray()]))])
        push = np.vstack([np.zeros((2 * n, len(columns))), la.lu_solve(m_lu, e)])
        return cls((phi @ start)[:2 * n], (phi @ push + gamma)[:2 * n], tuple(columns))


def closed_loop(model: Model, communication_step: float, internal_step: float, speed: float,
                lead: float = 0.0) -> np.ndarray:
    """The closed-loop map of the co-simulated system at spin ``speed`` (see the module docstring), the
    controllers extrapolating the displacement by ``lead`` (s): u = -(kp - ks) (z + lead z') - kd z'."""
    rotor = RotorStep.of(model, communication_step, internal_step, speed)
    n, m = rotor.n, len(rotor.columns)
    gain = np.zeros((m, 2 * n))
    for j, (dof, s) in enumerate(rotor.columns):
        gain[j, dof] = s.kp - s.ks            # u = -(kp - ks) z - kd z'
        gain[j, n + dof] = s.kd + (s.kp - s.ks) * lead
    return np.block([[rotor.step_x, rotor.step_u], [-gain, np.zeros((m, m))]])


def matched_modes(mu: np.ndarray, period: float, continuous, doubled: bool, unwrap: bool = False) -> list[LoopMode]:
    """Each continuous mode beside the root of the sampled map (eigenvalues ``mu``, one step ``period``) that
    answers to it, as s = ln(mu) / period.

    In z alone (isotropic) a forward mode's root has Im s > 0 and a backward one's Im s < 0; in (z, conj z)
    (``doubled``) each mode appears with its conjugate.  Each mode takes the nearest root of its own direction,
    one each.  With ``unwrap`` a root's frequency may be read 2 pi k / period higher or lower (the alias of a
    mode above the Nyquist frequency pi / period: the sampled map sees it folded)."""
    live = mu[np.abs(mu) > 1e-12]          # Newmark's spurious roots and a delay's or a hold's sit at 0
    s_all = np.log(live) / period
    wrap = 2 * math.pi / period
    free = np.ones(len(s_all), dtype=bool)
    found = []
    for mode in continuous:
        omega = mode.frequency
        sigma = -mode.damping_ratio * omega / math.sqrt(max(1 - mode.damping_ratio**2, 1e-300))
        signs = (1, -1) if doubled or mode.direction == "planar" else ((1,) if mode.direction == "forward" else (-1,))
        shifted = []
        for sign in signs:
            target = complex(sigma, sign * omega)
            turns = np.round((target.imag - s_all.imag) / wrap) if unwrap else np.zeros(len(s_all))
            shifted.append(s_all + 1j * wrap * turns)
        distance = np.min([np.abs(c - complex(sigma, sign * omega)) for c, sign in zip(shifted, signs, strict=True)],
                          axis=0)
        distance[~free] = np.inf
        i = int(np.argmin(distance))
        free[i] = False
        if doubled:                                     # its conjugate partner is the same mode
            partner = np.abs(s_all - np.conj(s_all[i]))
            partner[~free] = np.inf
            free[int(np.argmin(partner))] = False
        k = int(np.argmin([abs(c[i] - complex(sigma, sign * omega)) for c, sign in zip(shifted, signs, strict=True)]))
        match = shifted[k][i]
        root = complex(match.real, math.copysign(abs(match.imag), mode.eigenvalue.imag))
        found.append(LoopMode(omega, mode.damping_ratio, float(abs(match.imag)), float(-match.real / abs(match)), root))
    return found


def analyse(model: Model, communication_step: float, internal_step: float, speed: float, modes: int = 4,
            continuous=None, lead: float = 0.0) -> LoopAnalysis:
    """Stability and accuracy of the co-simulation at ``speed``: the closed-loop map's eigenvalues against the
    continuous model's ``modes`` lowest damped modes (the co-simulated eigenvalue nearest each mode's s, or its
    conjugate).  ``continuous``: those modes when already computed (:func:`rotorsim.modal.modal`)."""
    H = communication_step
    mu = np.linalg.eigvals(closed_loop(model, H, internal_step, speed, lead)).astype(complex)
    worst = mu[np.argmax(np.abs(mu))]
    s_worst = np.log(worst) / H
    found = matched_modes(mu, H, continuous if continuous is not None else modal(model, [speed], modes)[0].modes,
                          doubled=not model.is_isotropic)    # as SpeedSystem.of decides (AMBs' removal keeps bearings)
    return LoopAnalysis(float(speed), H, internal_steps(H, internal_step), float(np.abs(worst)), float(s_worst.real),
                        float(abs(s_worst.imag)), tuple(found))


#: The accuracy a default step keeps on every mode in a run's frequency range (issue 23's figures): the
#: co-simulated frequency within FREQUENCY_TOLERANCE and damping ratio within DAMPING_TOLERANCE (relative).
FREQUENCY_TOLERANCE = 1e-3
DAMPING_TOLERANCE = 0.01
#: Steps tried between two candidates: H shrinks by this factor (2^(1/8): 9 %).
STEP_FACTOR = 2 ** (1 / 8)
#: The controllers' lead that compensates the loop's delay, in communication steps: the controller's input is
#: the motion at t_k, its force acts over [t_{k+1}, t_{k+2}], held: on average 1.5 H late (docs/cosim.md).
COMPENSATION = 1.5
#: At most this many speeds of a run are analysed (its ends, their mean, and breakpoints between).
RUN_SPEEDS = 7


@dataclass(frozen=True)
class StepChoice:
    """A communication step, the loop analysed at it at each speed of the run, and the controllers' lead (s)."""

    step: float
    analyses: tuple[LoopAnalysis, ...]
    lead: float = 0.0

    @property
    def stable(self) -> bool:
        return all(a.stable for a in self.analyses)

    @property
    def worst(self) -> LoopAnalysis:
        """The analysis of largest spectral radius."""
        return max(self.analyses, key=lambda a: a.spectral_radius)

    def accurate(self, top_frequency: float) -> bool:
        """Every mode up to ``top_frequency`` (rad/s; the first mode always) within the tolerances."""
        return all(abs(m.frequency_error) <= FREQUENCY_TOLERANCE and abs(m.damping_error) <= DAMPING_TOLERANCE
                   for a in self.analyses for i, m in enumerate(a.modes) if i == 0 or m.frequency <= top_frequency)

    def as_dict(self) -> dict:
        worst = self.worst
        return {"stable": self.stable, "spectral_radius": worst.spectral_radius, "speeds": [a.speed for a in
                self.analyses], "modes": worst.as_dict()["modes"], "growth_rate": worst.growth_rate,
                "growth_frequency": worst.growth_frequency, "lead": self.lead}


class LoopSearch:
    """The loop of one model and package, analysed at several speeds for any communication step (each speed's
    continuous modes computed once, here: no cache outlives the search), the controllers' ``lead`` being
    ``lead_steps`` communication steps (:data:`COMPENSATION`: compensated; 0: not)."""

    def __init__(self, model: Model, internal_step: float, speeds, modes: int = 4, lead_steps: float = 0.0):
        self.model, self.internal_step, self.lead_steps = model, internal_step, lead_steps
        self.speeds = tuple(float(w) for w in speeds)
        self._continuous = {w: modal(model, [w], modes)[0].modes for w in self.speeds}

    def at(self, step: float) -> StepChoice:
        return StepChoice(step, tuple(analyse(self.model, step, self.internal_step, w, continuous=self._continuous[w],
                                              lead=self.lead_steps * step) for w in self.speeds),
                          self.lead_steps * step)

    def largest(self, top_frequency: float | None = None, start: float | None = None,
                smallest: float = 1e-8) -> StepChoice:
        """The largest step, from ``start`` (default 4 internal steps) down by :data:`STEP_FACTOR`, at which the loop
        is stable at every speed (and, with ``top_frequency``, :meth:`StepChoice.accurate`)."""
        step = 4 * self.internal_step if start is None else start
        while step >= smallest:
            choice = self.at(step)
            if choice.stable and (top_frequency is None or choice.accurate(top_frequency)):
                return choice
            step /= STEP_FACTOR
        raise InputError(f"no communication step down to {smallest:g} s keeps the co-simulated loop stable"
                         + ("" if top_frequency is None else " and accurate"))


def unstable_text(what: str, worst) -> str:
    """One line: ``what`` is unstable at the spin of ``worst`` (an analysis: its speed, growth_frequency, growth_rate
    and spectral_radius), naming its growing root."""
    return (f"{what} is unstable at spin {worst.speed:.6g} rad/s: a mode at {worst.growth_frequency:.6g} rad/s grows "
            f"at {worst.growth_rate:.4g} 1/s (spectral radius {worst.spectral_radius:.6f})")


def run_speeds(omega) -> tuple[list[float], float]:
    """The speeds a run's loop is analysed at, and its top speed: the lowest and highest of the profile's
    breakpoint speeds ``omega``, their mean and the breakpoints between (at most :data:`RUN_SPEEDS` of them,
    evenly chosen)."""
    w = np.unique(np.asarray(omega, dtype=float))
    inner = w[1:-1]
    if len(inner) > RUN_SPEEDS - 3:
        inner = inner[np.linspace(0, len(inner) - 1, RUN_SPEEDS - 3).round().astype(int)]
    speeds = sorted({float(w[0]), float(w[-1]), float((w[0] + w[-1]) / 2), *map(float, inner)})
    return speeds, float(w[-1])


def run_choice(model: Model, internal_step: float, omega, lead_steps: float = COMPENSATION,
               start: float | None = None) -> StepChoice:
    """The step of a run over the profile speeds ``omega`` (:func:`run_speeds`): the largest (from ``start``,
    default 4 internal steps) that is stable at those speeds and accurate for the modes up to the top one."""
    speeds, top = run_speeds(omega)
    search = LoopSearch(model, internal_step, speeds, lead_steps=lead_steps)
    return search.largest(top, start=start)
