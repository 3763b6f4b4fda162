"""The numpy reference integrator against exact solutions and its own convergence order."""
import numpy as np
import pytest

from rotorsim.assembly import assemble
from rotorsim.excitation import BackwardForce, RatioForce, Unbalance
from rotorsim.io import load_rotor
from rotorsim.model import Damping
from rotorsim.profiles import SpeedProfile
from rotorsim.response import steady_response
from rotorsim.simulation import RunRequestError
from rotorsim.transient import Stepper, simulate

CASE = "verification/cases/ganguly2016-ex2-m12.toml"


@pytest.fixture(scope="module")
def model():
    # 5 % damping in mode 1 (alpha = 2 zeta w1) so the start-up transient dies within a second.
    return assemble(load_rotor(CASE).with_damping(Damping(alpha=30.0, beta=0.0)))


def _steady(model, speed, exc, node):
    """Z of z = Z e^{+-j phi} at ``node``: the steady response (rotorsim.response, checked against a real-coordinate
    model and closed forms in test_response.py), z = Z+ e^{j phi} + conj(Z-) e^{-j phi}."""
    probe = steady_response(model, [exc], [speed], probes=[model.node_positions[node]]).probes[0]
    return probe.forward_part[0] if exc.ratio > 0 else np.conj(probe.backward_part[0])


@pytest.mark.slow
@pytest.mark.parametrize("exc, sign", [(Unbalance(0.2, 1e-4), 1), (BackwardForce(0.2, 1.0), -1)])
def test_steady_state_matches_exact_harmonic_solution(model, exc, sign):
    """Reference: the steady harmonic response at constant speed (docs/forced-response.md), forward
    (unbalance, z = Z e^{j phi}) and backward (z = Z e^{-j phi}), to 1e-4 relative."""
    speed = 200.0
    res = simulate(model, SpeedProfile.constant(speed, 1.5), [exc], dt=2e-5, observe=[4, 8])
    for col, node in enumerate(res.nodes):
        Z = _steady(model, speed, exc, node)
        exact = Z * np.exp(sign * 1j * res.angle[-5000:])
        err = np.abs(res.z[-5000:, col] - exact).max() / abs(Z)
        assert err < 1e-4, f"node {node}: relative error {err:.2e}"


def _runup_tip(model, dt):
    profile = SpeedProfile.ramp(250.0, 330.0, duration=0.2)
    res = simulate(model, profile, [Unbalance(0.2, 1e-4)], dt=dt, observe=[4])
    return res.t, res.z[:, 0]


@pytest.mark.slow
def test_newmark_converges_at_order_two(model):
    """Convergence order: Newmark average acceleration is second order; the run-up error at dt = 4e-5,
    2e-5, 1e-5 against a run at dt = 2.5e-6 falls with a fitted log-log slope within 0.1 of 2."""
    t_ref, z_ref = _runup_tip(model, 2.5e-6)
    steps, errors = [], []
    for dt in (4e-5, 2e-5, 1e-5):
        t, z = _runup_tip(model, dt)
        stride = int(round(dt / 2.5e-6))
        errors.append(np.abs(z - z_ref[::stride]).max())
        steps.append(dt)
    rate = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert abs(rate - 2) < 0.1, f"observed order {rate:.3f}"


def test_energy_balance_with_acceleration_term(model):
    """Independent derivation: from the symmetric-spin-angle Lagrangian (transient.py docstring),
    E = 1/2 v^H M v + 1/2 z^H K z obeys dE/dt = Re(v^H f) - v^H C v + 1/2 dOmega Im(z^H G v).
    Over 2,000 Newmark steps the energy change equals the trapezoidal integral of the dOmega/dt term's
    power to 1e-3 of that work, which is over 1 % of E: dropping the term would miss by the
    whole work."""
    undamped = assemble(load_rotor(CASE))
    h, rate = 1e-5, 2.0e4
    stepper = Stepper(undamped, h)
    K, M, G = undamped.K, undamped.M, undamped.G
    n = undamped.n_dof
    # Start in forward whirl of mode 2 (z = Z, v = j w Z): the term's power keeps one sign.
    from rotorsim.eigen import RatioSolver
    speed = 300.0
    whirl = RatioSolver(undamped).solve(speed / 1800.0, 2)
    z = whirl.shapes[:, 1] * 1e-4 + 0j
    v = 1j * whirl.speeds[1] * z
    f = np.zeros(n, complex)
    a = stepper.initial_accel(f, speed, rate, z, v)
    def energy(z, v):
        return 0.5 * np.real(v.conj() @ (M @ v) + z.conj() @ (K @ z))
    work, e0 = 0.0, energy(z, v)
    def power(z, v):
        return 0.5 * rate * np.imag(z.conj() @ (G @ v))
    for _ in range(2000):
        p0 = power(z, v)
        speed += rate * h
        z1, v1, a = stepper.step(z, v, a, f, speed, rate)
        work += h / 2 * (p0 + power(z1, v1))
        z, v = z1, v1
    assert abs(work) > 1e-2 * e0, "the test must exercise the acceleration term"
    assert abs(energy(z, v) - e0 - work) < 1e-3 * abs(work)


def test_acceleration_term_vanishes_at_constant_speed(model, monkeypatch):
    """Exact: the -(j/2) dOmega/dt G term is fed the slope of the segment holding each step, taken at the
    step's midpoint (transient.py): exactly 0 on constant-speed segments (the term vanishes, the equation
    is the formulation's) and the ramp rate (1000 rad/s^2) inside the ramp, steps ending on a breakpoint
    included."""
    seen = []
    original = Stepper.step

    def spy(self, z, v, a, f, speed, accel, h=None, k=0):
        seen.append((speed, accel))
        return original(self, z, v, a, f, speed, accel, h, k)

    monkeypatch.setattr(Stepper, "step", spy)
    profile = SpeedProfile(np.array([0.0, 0.07, 0.1, 0.17]), np.array([200.0, 200.0, 230.0, 230.0]))
    simulate(model, profile, [Unbalance(0.2, 1e-4)], dt=1e-3, observe=[4])
    t = np.arange(1, len(seen) + 1) * 1e-3
    accel = np.array([a for _, a in seen])
    assert np.all(accel[t <= 0.07 + 1e-9] == 0) and np.all(accel[t > 0.1 + 1e-9] == 0)
    assert np.allclose(accel[(t > 0.07 + 1e-9) & (t <= 0.1 + 1e-9)], 1000.0, rtol=1e-12)


@pytest.mark.slow
def test_ratio_force_drives_its_crossing(model):
    """Formulation: a force rotating at Omega/n excites the whirl speeds of ratio n; at constant
    speed the response is harmonic at Omega/n, with the steady amplitude of
    (K - w^2 M + n w^2 G + j w C) Z = F, w = Omega/n (rotorsim.response)."""
    speed, n = 400.0, 2.0
    exc = RatioForce(0.2, 1.0, n)
    res = simulate(model, SpeedProfile.constant(speed, 1.5), [exc], dt=2e-5, observe=[4])
    Z = _steady(model, speed, exc, 4)
    exact = Z * np.exp(1j * res.angle[-5000:] / n)
    assert np.abs(res.z[-5000:, 0] - exact).max() / abs(Z) < 1e-4


def test_bad_step_and_pinned_excitation(model):
    """Error rule (rotorsim/errors.py: the message names the item and the value): dt <= 0 and a force
    on a pinned node are RunRequestErrors naming the argument."""
    with pytest.raises(RunRequestError, match="dt must be > 0"):
        simulate(model, SpeedProfile.constant(100.0, 1.0), [Unbalance(0.2, 1e-4)], dt=-1.0)
    with pytest.raises(RunRequestError, match="pinned"):
        simulate(model, SpeedProfile.constant(100.0, 0.01), [Unbalance(0.0, 1e-4)], dt=1e-4)


def test_several_excitations_superpose(model):
    """Linearity (an exact property of the equation of motion): a run with an unbalance and a
    backward force at once equals the sum of the two runs, to roundoff."""
    profile = SpeedProfile.ramp(200.0, 260.0, duration=0.05)
    a, b = Unbalance(0.2, 1e-4, phase=0.3), BackwardForce(0.35, 0.5)
    both = simulate(model, profile, [a, b], dt=5e-5, observe=[4, 7])
    sum_ = simulate(model, profile, [a], dt=5e-5, observe=[4, 7]).z + simulate(model, profile, [b], dt=5e-5,
                                                                                 observe=[4, 7]).z
    assert np.abs(both.z - sum_).max() < 1e-12 * np.abs(sum_).max()
