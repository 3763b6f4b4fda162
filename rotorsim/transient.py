"""The numpy reference integrator: run-ups in complex coordinates.

Equation of motion (complex coordinates, stationary damping C)::

    M z'' + (C - j Omega G) z' + (K - (j/2) dOmega/dt G) z = f(t)

The angular-acceleration term.  For a rigid disc with small tilts the spin
component of the angular velocity is Omega + (theta_x' theta_y - theta_x
theta_y')/2 when the spin angle is measured symmetrically between the two
tilt sequences (x-then-y and y-then-x differ by theta_x theta_y, a second
order angle; only the mean keeps the model isotropic, i.e. complex-linear).
Its kinetic energy then holds the coupling term

    T_g = (I_p Omega / 2) (theta_x' theta_y - theta_x theta_y'),

and Lagrange's equations give, besides the gyroscopic forces I_p Omega
theta', the terms (I_p dOmega/dt / 2) theta_y in the theta_x equation and
-(I_p dOmega/dt / 2) theta_x in the theta_y equation (the real-coordinate
dOmega/dt K_st of Lalanne & Ferraris, *Rotordynamics Prediction in
Engineering*, 1998, and Friswell et al., *Dynamics of Rotating Machines*,
2010, written for this symmetric angle).  With psi = theta_y - j theta_x they
fold into -(j/2) dOmega/dt I_p psi; summed over discs and shaft elements
(whose polar inertia gives G = 2 MR) it is -(j/2) dOmega/dt G z.  At
constant speed it vanishes, and the equation is the formulation's.

The scheme (Newmark average acceleration, gamma = 1/2, beta = 1/4:
unconditionally stable, second order, no numerical damping) on the time grid
of :mod:`rotorsim.simulation`: each interval between communication points
(samples and the profile's breakpoints) is split into equal internal steps
h, t_{k+1} = t_c + (k+1) h (never accumulated), with Omega = Omega(t_{k+1}),
dOmega = the slope of the speed segment holding the interval (taken at its
midpoint), phi = phi(t_{k+1}) exact, f = f(t_{k+1})::

    z* = z_k + h v_k + h^2/4 a_k,      v* = v_k + h/2 a_k
    S  = M + h/2 (C - j Omega G) + h^2/4 (K - j/2 dOmega G)
    S a_{k+1} = f - (C - j Omega G) v* - (K - j/2 dOmega G) z*
    z_{k+1} = z* + h^2/4 a_{k+1},     v_{k+1} = v* + h/2 a_{k+1}

starting from rest (z_0 = v_0 = 0, M a_0 = f(0)).  Where the profile's slope
changes (at a breakpoint, always a communication point) the acceleration is
recomputed from the equation with the new slope, M a = f - (C - j Omega G) v
- (K - j/2 dOmega G) z (the unbalance force and the dOmega term jump there),
so every step lies inside one smooth segment and the scheme keeps its second
order on near-step profiles.  All matrices are banded
(half-bandwidth 3), so each step is one banded complex LU solve: the cost
grows linearly with the number of elements.  The FMU's C integrator
implements exactly this scheme.

Gravity (``RunRequest.gravity`` g, m/s^2 along -y) adds the constant weight
-j g M t of every mass to f (:func:`rotorsim.static.gravity_load`); a run's
mean position is then the static deflection (:mod:`rotorsim.static`).

Bearings (``model.bearings``: anisotropic, cross-coupled or speed-dependent
supports) add k_f z + k_b conj(z) + c_f z' + c_b conj(z)' at their DOF, with
coefficients at each step's speed; conj(z) breaks complex linearity, so such
models step in real interleaved coordinates (:mod:`rotorsim.bearing_steps`,
the same scheme, real half-bandwidth 7).  Rotors without them take the
complex path above, unchanged.
"""
from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .assembly import Model
from .bands import KD, band_rows, lapack_band, step_solve
from .bearing_steps import BearingStepper
from .excitation import Excitation
from .profiles import SpeedProfile
from .simulation import Progress, RunInterrupted, RunRequest, RunupResult, progress_stride, result_of, substeps
from .static import gravity_load


def _lapack_rows(a) -> np.ndarray:
    """zgbsv's band storage of ``a``: kd extra rows on top for the LU fill-in."""
    ab = lapack_band(band_rows(a).astype(complex))
    return np.concatenate([np.zeros((KD, ab.shape[1]), dtype=complex), ab])


class Stepper:
    """Newmark average-acceleration steps of one model (see the module docstring)."""

    def __init__(self, model: Model, dt: float):
        self.h = dt
        self.ck = sp.csr_array(sp.hstack([model.C, model.K])).astype(complex)
        self.g = model.G.astype(complex)
        self._model = model
        self._s0: dict[float, np.ndarray] = {}      # per step length of this run
        self.sg = _lapack_rows(model.G)
        self.m = _lapack_rows(model.M)

    def _static(self, h: float) -> np.ndarray:
        """M + h/2 C + h^2/4 K in zgbsv storage, for the step length h."""
        if h not in self._s0:
            m = self._model
            self._s0[h] = _lapack_rows(m.M + (h / 2) * m.C + (h * h / 4) * m.K)
        return self._s0[h]

    def _rhs(self, f, speed, accel, z, v):
        cv_kz = self.ck @ np.concatenate([v, z])
        return f - cv_kz + 1j * (self.g @ (speed * v + 0.5 * accel * z))

    def _solve(self, ab, rhs):
        return step_solve(ab, rhs, KD)

    def initial_accel(self, f, speed, accel, z, v, k: int = 0):
        """The acceleration the equation of motion gives for z, v, f at speed and accel (k: unused here,
        the time point's index for :class:`rotorsim.bearing_steps.BearingStepper`)."""
        return self._solve(self.m.copy(), self._rhs(f, speed, accel, z, v))

    def step(self, z, v, a, f, speed, accel, h: float | None = None, k: int = 0):
        h = self.h if h is None else h
        zs = z + h * v + (h * h / 4) * a
        vs = v + (h / 2) * a
        sigma = h / 2 * speed + h * h / 8 * accel
        a1 = self._solve(self._static(h) - (1j * sigma) * self.sg, self._rhs(f, speed, accel, zs, vs))
        return zs + (h * h / 4) * a1, vs + (h / 2) * a1, a1


def internal_steps(points: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Every internal step between communication points: (end time, length, interval index), in order.

    Interval i of length L takes n = ceil(L / dt) steps of L / n ending at
    points[i] + k L / n, the last exactly at points[i + 1] (as the FMU steps).
    """
    lengths = np.diff(points)
    counts = np.array([substeps(length, dt) for length in lengths], dtype=int)
    piece = np.repeat(np.arange(len(lengths)), counts)
    first = np.cumsum(counts) - counts
    k = np.arange(len(piece)) - first[piece] + 1
    h = lengths[piece] / counts[piece]
    t = np.where(k == counts[piece], points[piece + 1], points[piece] + k * h)
    return t, h, piece


def _force_table(request: RunRequest, speed, accel, angle) -> tuple[np.ndarray, np.ndarray]:
    """The free z DOF the excitations act on (unique), and the summed force there at every time."""
    model = request.model
    dofs = np.array([model.z_dof(node) for node in request.force_nodes], dtype=int)
    unique, where = np.unique(dofs, return_inverse=True)
    table = np.zeros((len(unique), len(speed)), dtype=complex)
    for row, exc in zip(where, request.excitations, strict=True):
        table[row] += exc.force(speed, accel, angle)
    return unique, table


class NumpyEngine:
    """The numpy reference engine (:class:`rotorsim.simulation.Engine`); it holds nothing between runs."""

    def run(self, request: RunRequest, progress: Progress | None = None) -> RunupResult:
        """Integrate ``request`` from rest (or its initial state) over its communication points (module docstring)."""
        model, profile = request.model, request.profile
        points, samples = request.communication_points(), request.sample_times()
        t, h, piece = internal_steps(points, request.dt)
        slopes = profile.accel((points[:-1] + points[1:]) / 2)
        t = np.concatenate([[0.0], t])
        accel = np.concatenate([[slopes[0]], slopes[piece]])
        speed, angle = profile.speed(t), profile.angle(t)
        dofs, forces = _force_table(request, speed, accel, angle)
        renew = _slope_changes(request, points, slopes, piece)
        sample_at = {int(k): n for n, k in enumerate(np.searchsorted(t, samples))}
        recorder = Recorder(request, len(samples))
        stepper = BearingStepper(model, speed) if model.bearings else Stepper(model, request.dt)
        z = np.zeros(model.n_dof, dtype=complex)
        v = np.zeros_like(z)
        if request.initial is not None:   # the request's initial state instead of rest
            z, v = (x.copy() for x in request.initial)
        weight = weight_force(request)
        f = weight.copy()
        f[dofs] += forces[:, 0]
        a = stepper.initial_accel(f, speed[0], accel[0], z, v, 0)
        recorder.record(0, z)
        total = len(t) - 1
        every = progress_stride(total)
        try:
            for k in range(1, total + 1):
                if k in renew:   # a new slope: the acceleration the equation gives with it
                    f0, w0, dw0 = renew[k]
                    a = stepper.initial_accel(f0, w0, dw0, z, v, k - 1)   # speed[k - 1] is w0 (continuous)
                f = weight.copy()
                f[dofs] += forces[:, k]
                z, v, a = stepper.step(z, v, a, f, speed[k], accel[k], h[k - 1], k)
                if k in sample_at:
                    recorder.record(sample_at[k], z)
                if progress is not None and k % every == 0:
                    progress(k, total)
        except KeyboardInterrupt as stop:   # keep the samples computed so far
            raise RunInterrupted(recorder.result(samples).truncated(recorder.count)) from stop
        return recorder.result(samples)


def weight_force(request: RunRequest) -> np.ndarray:
    """The constant force of the request's gravity on the free DOF (:func:`rotorsim.static.gravity_load`)."""
    model = request.model
    if not request.gravity:
        return np.zeros(model.n_dof, dtype=complex)
    return gravity_load(model, request.gravity)[model.free]


def _slope_changes(request: RunRequest, points, slopes, piece) -> dict[int, tuple[np.ndarray, float, float]]:
    """{step k: (force, speed, slope)} at each communication point where the slope changes: before step k
    the acceleration is recomputed from the equation of motion with the new slope (as the FMU does)."""
    profile = request.profile
    first = np.searchsorted(piece, np.arange(len(slopes)))     # each interval's first step (0-based)
    changed = np.flatnonzero(slopes[1:] != slopes[:-1]) + 1
    at, slope = points[changed], slopes[changed]
    speed, angle = profile.speed(at), profile.angle(at)
    dofs, forces = _force_table(request, speed, slope, angle)
    renew = {}
    weight = weight_force(request)
    for j, i in enumerate(changed):
        f = weight.copy()
        f[dofs] += forces[:, j]
        renew[int(first[i]) + 1] = (f, float(speed[j]), float(slope[j]))
    return renew


class Recorder:
    """The samples of the observed nodes and the whole-shaft snapshots of one run (also of a torque-driven one,
    :mod:`rotorsim.drive.engine`)."""

    def __init__(self, request: RunRequest, n_samples: int):
        model = request.model
        self.request = request
        obs = [model.z_dof(n) for n in request.nodes]
        self.cols = np.array([i for i, d in enumerate(obs) if d is not None], dtype=int)
        self.rows = np.array([d for d in obs if d is not None], dtype=int)
        self.z = np.zeros((n_samples, len(obs)), dtype=complex)   # pinned nodes stay 0
        self.snap_at = request.snapshot_samples()
        self.shapes: list[np.ndarray] = []
        self.shapes_n: list[int] = []
        self.count = 0          # samples recorded (0 .. count - 1)

    def record(self, n: int, z: np.ndarray) -> None:
        self.z[n, self.cols] = z[self.rows]
        if n in self.snap_at:
            self.shapes_n.append(n)
            self.shapes.append(self.request.model.expand(z)[0])
        self.count = n + 1     # last: an interrupted record keeps the samples before it

    def result(self, samples: np.ndarray, speed=None, angle=None) -> RunupResult:
        """The run at ``samples``; its speed and angle the profile's, or those given (a torque-driven run's)."""
        profile = self.request.profile
        shapes_n = self.shapes_n[:len(self.shapes)]
        return result_of(self.request, samples, profile.speed(samples) if speed is None else speed,
                         profile.angle(samples) if angle is None else angle, self.z, samples[shapes_n],
                         self.shapes[:len(shapes_n)])


def simulate(model: Model, profile: SpeedProfile, excitations: list[Excitation], dt: float,
             observe: list[int] | None = None, snapshots: int = 0, progress: Progress | None = None,
             sample_every: int = 1) -> RunupResult:
    """Integrate from rest over the whole profile with step ``dt``: :class:`NumpyEngine` on
    :meth:`RunRequest.of(...) <rotorsim.simulation.RunRequest.of>` of the same arguments.

    Parameters
    ----------
    observe : node indices whose z is sampled (default: the disc nodes and the excitation nodes).
    snapshots : how many whole-shaft snapshots to keep (evenly spaced over the samples).
    progress : optional callable ``progress(done, total)``, called a few hundred times over the run.
    sample_every : sample every this many steps (1: every step).
    """
    request = RunRequest.of(model, profile, excitations, dt, observe, snapshots, sample_every)
    return NumpyEngine().run(request, progress)
