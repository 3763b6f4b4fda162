"""The steady forced response, damped critical speeds and verifier expectation of a rotor with digital AMBs: the
sampled system's (rotorsim.sampled_steady, rotorsim.amb_sampled.damped_modes; docs/cosim.md section 7).

References not produced by rotorsim's analysis: a time integration written here (the rotor's ODE by scipy's DOP853
between samples, the unbalance force and the controller's sample, filter and hold applied by hand), the continuous
model's steady response as T -> 0 (first order in T), the roots of the sampled map taken here by numpy, and the
libcosim co-simulation of the package (its FMUs sample the controllers in C)."""
import dataclasses
import json
import math
import warnings

import numpy as np
import pytest
import scipy.linalg as la
from scipy.integrate import solve_ivp

from rotorsim.amb_sampled import _plant, closed_loop, damped_modes, digital_ambs
from rotorsim.assembly import assemble
from rotorsim.cli import main
from rotorsim.errors import InputError, RotorWarning
from rotorsim.excitation import BackwardForce, Unbalance
from rotorsim.io import load_rotor
from rotorsim.response import SteadySolver, steady_response
from rotorsim.sampled_steady import SampledBands
from rotorsim.speed_system import SpeedSystem

CASE = "verification/cases/two-disc-amb.toml"
DIGITAL = "verification/cases/two-disc-amb-digital.toml"


def digital(period: float, lowpass: float = 0.0):
    rotor = load_rotor(CASE)
    supports = tuple(dataclasses.replace(s, sample_period=period, lowpass=lowpass) if s.type == "amb" else s
                     for s in rotor.supports)
    return assemble(dataclasses.replace(rotor, supports=supports))


@pytest.mark.filterwarnings("ignore::scipy.linalg.LinAlgWarning")   # rows in m, m/s and N: rcond misleads
@pytest.mark.parametrize("lowpass", [0.0, 2000.0])
def test_steady_state_is_a_periodic_solution_of_the_sampled_rotor(lowpass):
    """From the predicted state at a sample instant (X, y), 20 periods of the rotor's ODE with the unbalance force and
    the digital law applied here return X e^{j Omega t_k} at every sample within 1e-7 (the steady state is a
    solution; the system is stable, so it is the one), and the orbit's 1X over those periods (its Fourier
    coefficient at Omega) is the predicted Z+ within 1e-5: the hold's ripple is that small."""
    T, speed, me, at = 1e-4, 288.0, 1e-4, 0.55
    model = digital(T, lowpass)
    plant, dofs = _plant(model)
    system = SpeedSystem.of(plant, speed)
    m, d, k = (a.toarray() for a in (system.M, system.D, system.K))
    n = m.shape[0]
    node = model.rotor.node_at(at)
    force_dof = int(model.z_dof(node))
    forward, _ = SteadySolver(model, [Unbalance(at, me)]).parts([speed], list(range(n)))
    z0 = forward[0]                               # the predicted z at the sample instants, every free DOF
    a_f = math.exp(-2 * math.pi * lowpass * T) if lowpass else 0.0
    ambs = digital_ambs(model)

    def command(x):
        return np.array([s.kp * x[dof] + s.kd * x[n + dof] for dof, (_, s) in zip(dofs, ambs, strict=True)])

    m_inv = la.inv(m)
    f_unbalance = np.zeros(n, dtype=complex)
    f_unbalance[force_dof] = me * speed**2

    def rhs(t, state, held):
        z, v = state[:n], state[n:]
        f = f_unbalance * np.exp(1j * speed * t)
        f[dofs] -= held
        return np.concatenate([v, m_inv @ (f - k @ z - d @ v)])

    # The start needs the whole state (z, z', y_{-1}): (e^{j W T} - L) S = [Gamma_f; 0], its z part the library's.
    loop = closed_loop(model, speed)
    size = loop.shape[0]
    lifted = np.zeros((2 * n + 1,) * 2, dtype=complex)
    a_mat = np.block([[np.zeros((n, n)), np.eye(n)], [-m_inv @ k, -m_inv @ d]])
    lifted[:2 * n, :2 * n] = a_mat
    lifted[n:2 * n, 2 * n] = m_inv @ f_unbalance
    lifted[2 * n, 2 * n] = 1j * speed
    gamma_f = la.expm(lifted * T)[:2 * n, 2 * n]
    state = la.solve(np.exp(1j * speed * T) * np.eye(size) - loop, np.concatenate([gamma_f, np.zeros(size - 2 * n)]))
    assert np.abs(state[:n] - z0).max() < 1e-9 * np.abs(z0).max()          # the library's response is its z part
    x, y = state[:2 * n].copy(), state[2 * n:].copy()
    samples, dense = [], []
    for j in range(20):
        y = a_f * y + (1 - a_f) * command(x)
        run = solve_ivp(rhs, (j * T, (j + 1) * T), x, args=(y,), method="DOP853", rtol=1e-12, atol=1e-22,
                        dense_output=True)
        x = run.y[:, -1]
        samples.append(x[force_dof] * np.exp(-1j * speed * (j + 1) * T))
        tau = j * T + (np.arange(64) + 0.5) * T / 64
        dense.append(run.sol(tau)[force_dof] * np.exp(-1j * speed * tau))
    assert np.abs(np.array(samples) - z0[force_dof]).max() < 1e-7 * abs(z0[force_dof])
    one_x = np.mean(np.concatenate(dense))          # the Fourier coefficient at Omega over 20 periods
    assert abs(one_x - z0[force_dof]) < 1e-5 * abs(z0[force_dof])


def test_continuous_limit_of_the_response_is_first_order_in_the_period():
    """As T -> 0 (no filter) the sampled steady response becomes the continuous model's (the AMBs' spring-dampers),
    its error halving with T."""
    speeds = [250.0, 288.0, 330.0]
    continuous = steady_response(assemble(load_rotor(CASE)), [Unbalance(0.55, 1e-4)], speeds, [0.55]).probes[0]
    errors = []
    for T in (4e-6, 2e-6, 1e-6):
        sampled = steady_response(digital(T), [Unbalance(0.55, 1e-4)], speeds, [0.55]).probes[0]
        errors.append(np.abs(sampled.forward_part - continuous.forward_part) / np.abs(continuous.forward_part))
    errors = np.array(errors)
    assert np.all(np.abs(np.log2(errors[:-1] / errors[1:]) - 1) < 0.05)
    assert errors[-1].max() < 5e-3             # at the resonance (288 rad/s) the damping error counts most


def test_backward_force_and_the_doubled_form():
    """A backward force drives conj z: on the isotropic rotor it is solved as the conjugate of z's response at -W;
    the (z, conj z) form the anisotropic rotors take gives the same within 1e-7 (both through expm)."""
    model = digital(1e-4, 2000.0)
    for excitation in (Unbalance(0.55, 1e-4), BackwardForce(0.55, 1.0)):
        solver = SteadySolver(model, [excitation])
        half = solver.response([280.0, 300.0], [0.55]).probes[0]
        solver._bands = SampledBands(model, doubled=True)
        whole = solver.response([280.0, 300.0], [0.55]).probes[0]
        scale = half.major.max()
        assert np.abs(half.forward_part - whole.forward_part).max() < 1e-7 * scale
        assert np.abs(half.backward_part - whole.backward_part).max() < 1e-7 * scale
        big = half.backward_part if isinstance(excitation, BackwardForce) else half.forward_part
        small = half.forward_part if isinstance(excitation, BackwardForce) else half.backward_part
        assert np.abs(small).max() < 1e-12 * np.abs(big).max()            # isotropic: one whirl only


def test_an_unstable_sampled_system_has_no_steady_response(tmp_path, capsys):
    model = digital(2e-4, 1000.0)             # damping ratios below 0 (docs/cosim.md, section 7)
    with pytest.raises(InputError, match="unstable at spin speed 300 rad/s"):
        steady_response(model, [Unbalance(0.55, 1e-4)], [300.0])
    text = open(DIGITAL).read().replace("sample_period = 1e-4", "sample_period = 2e-4").replace(
        "lowpass = 2000.0", "lowpass = 1000.0")
    path = tmp_path / "unstable.toml"
    path.write_text(text)
    assert main(["response", str(path), "--sweep", "100", "400", "31", "--unbalance", "0.4", "1e-4"]) == 2
    err = capsys.readouterr().err
    assert "unstable at spin speed" in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_damped_critical_speeds_are_the_sampled_roots(capsys):
    """`critical` on the digital case: each damped critical speed is a spin at which a root of the sampled map
    (numpy's eigenvalues of closed_loop, s = ln(mu) / T) whirls at that spin, within 1e-8; the first forward one's
    damping ratio is about a quarter of the continuous model's."""
    assert main(["critical", DIGITAL, "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    model = assemble(load_rotor(DIGITAL))
    T = doc["sample_period"]
    assert T == 1e-4
    for c in doc["damped"][:4]:
        s = np.log(np.linalg.eigvals(closed_loop(model, c["speed"]))) / T
        wrap = 2 * math.pi / T
        frequencies = np.abs((s.imag + wrap / 2) % wrap - wrap / 2)
        assert np.min(np.abs(frequencies - c["speed"])) < 1e-8 * c["speed"]
    forward = next(c for c in doc["damped"] if c["direction"] == "forward")
    continuous = damped_modes(assemble(load_rotor(CASE)), forward["speed"], 4)
    zeta = min(continuous, key=lambda m: abs(m.frequency - forward["speed"])).damping_ratio
    assert 0.2 < forward["damping_ratio"] / zeta < 0.35


def test_an_engine_that_does_not_sample_predicts_the_continuous_machine():
    """verify on the numpy engine warns that it runs the continuous controllers, and predicts that machine: the
    expectation of the first forward check is the continuous case's."""
    from rotorsim.amb_sampled import continuous_rotor, runs_continuous
    from rotorsim.excitation import for_ratio
    from verification.agreement import _ratio_checks  # noqa: F401  (the verifier's own module)
    from verification.expectation import expect

    rotor = load_rotor(DIGITAL)
    with pytest.warns(RotorWarning, match="continuous controllers"):
        assert runs_continuous(rotor, None)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert not runs_continuous(rotor, type("Cosim", (), {"samples_controllers": True})())
        assert not runs_continuous(load_rotor(CASE), None)
    plain = assemble(continuous_rotor(rotor))
    reference = assemble(load_rotor(CASE))
    assert (plain.K != reference.K).nnz == 0 and (plain.C != reference.C).nnz == 0
    sampled, ideal = (expect(m, for_ratio(1.0, 0.4, 1e-4), 0.4, 288.84, 1.0, "forward", [285.9, 817.4], 6)
                      for m in (assemble(rotor), reference))
    assert sampled.zeta < 0.35 * ideal.zeta


def test_the_steady_response_check_predicts_what_its_engines_run():
    """verify --response runs the numpy or FMU engine, which run the continuous controllers: its plan predicts that
    continuous machine (the continuous case's response to 1e-12), with a warning."""
    from verification.steady import plan_response

    with pytest.warns(RotorWarning, match="continuous controllers"):
        plan = plan_response(load_rotor(DIGITAL), [270.0], [Unbalance(0.4, 1e-4)], [0.4])
    reference = steady_response(assemble(load_rotor(CASE)), [Unbalance(0.4, 1e-4)], [270.0], [0.4]).probes[0]
    assert abs(plan.response.probes[0].major[0] / reference.major[0] - 1) < 1e-12
    assert not digital_ambs(plan.model)
