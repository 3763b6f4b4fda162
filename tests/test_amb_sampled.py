"""Digital magnetic-bearing controllers in the eigen analysis (rotorsim.amb_sampled): the sampled-data map against
a time integration written here (the rotor's ODE by scipy's DOP853 between samples, the controller's sample,
filter and hold by hand), the continuous limit T -> 0 (first order in T), and bad input.

References not produced by rotorsim's analysis: scipy's ODE integrator with the digital law applied in this file,
and rotorsim.modal's continuous modes (the limit the sampled modes must reach)."""
import dataclasses
import json
import math

import numpy as np
import pytest
import scipy.linalg as la
from scipy.integrate import solve_ivp

from rotorsim.amb_sampled import _plant, closed_loop, digital_ambs, sampled_modes
from rotorsim.assembly import assemble
from rotorsim.cli import main
from rotorsim.errors import InputError, RotorInputError
from rotorsim.io import load_rotor
from rotorsim.model import Support
from rotorsim.speed_system import SpeedSystem

CASE = "verification/cases/stiff-amb.toml"


def digital(period: float, lowpass: float = 0.0, periods=None):
    rotor = load_rotor(CASE)
    periods = iter(periods or [])
    supports = tuple(dataclasses.replace(s, sample_period=next(periods, period), lowpass=lowpass)
                     if s.type == "amb" else s for s in rotor.supports)
    return assemble(dataclasses.replace(rotor, supports=supports))


@pytest.mark.parametrize("lowpass", [0.0, 2000.0])
def test_map_against_a_time_integration_with_the_digital_law(lowpass):
    """30 sample periods from an arbitrary state: the closed-loop map's powers against DOP853 on the continuous
    rotor with the controller sampled, filtered and held here."""
    T, speed = 5e-5, 300.0
    model = digital(T, lowpass)
    plant, dofs = _plant(model)
    system = SpeedSystem.of(plant, speed)
    m, d, k = (a.toarray() for a in (system.M, system.D, system.K))
    n = m.shape[0]
    ambs = digital_ambs(model)
    rng = np.random.default_rng(1)
    x0 = (rng.standard_normal(2 * n) + 1j * rng.standard_normal(2 * n)) * 1e-6
    a = math.exp(-2 * math.pi * lowpass * T) if lowpass else 0.0

    def command(x):
        return np.array([s.kp * x[dof] + s.kd * x[n + dof] for dof, (_, s) in zip(dofs, ambs, strict=True)])

    y = command(x0)                     # the filter starts settled at the first command
    x = x0.copy()
    m_inv = la.inv(m)

    def rhs(_, state, force):
        z, v = state[:n], state[n:]
        f = np.zeros(n, dtype=complex)
        f[dofs] -= force
        return np.concatenate([v, m_inv @ (f - k @ z - d @ v)])

    steps = 30
    for _ in range(steps):
        y = a * y + (1 - a) * command(x)
        x = solve_ivp(rhs, (0.0, T), x, args=(y,), method="DOP853", rtol=1e-12, atol=1e-20).y[:, -1]
    lifted = closed_loop(model, speed)
    state = np.concatenate([x0, command(x0)])          # (X_0, y_{-1})
    for _ in range(steps):
        state = lifted @ state
    assert np.abs(state[:2 * n] - x).max() < 1e-7 * np.abs(x).max()


def test_continuous_limit_is_first_order_in_the_period():
    """As T -> 0 (no filter) the sampled modes become the continuous ones; the damping ratio's error halves with T."""
    errors = []
    for T in (4e-6, 2e-6, 1e-6):
        a = sampled_modes(digital(T), 400.0, 2)
        assert a.stable
        errors.append([m.damping_error for m in a.modes])
        assert all(abs(m.frequency_error) < 1e-4 for m in a.modes)
    errors = np.array(errors)
    assert np.all(np.abs(np.log2(errors[:-1] / errors[1:]) - 1) < 0.05)
    assert np.all(errors < 0) and np.abs(errors[-1]).max() < 5e-3     # sampling costs damping: the hold's lag


def test_a_slow_sampler_is_unstable_and_a_low_pass_restores_it():
    assert not sampled_modes(digital(1e-4), 500.0, 2).stable
    assert sampled_modes(digital(1e-4, 2000.0), 500.0, 2).stable


@pytest.mark.parametrize("steps, tolerance", [(5, 0.01), (25, 0.003)])
def test_cosimulation_follows_the_sampled_system(tmp_path, steps, tolerance):
    """The package's digital controller FMUs (sample period 50 us, 2 kHz low-pass) in libcosim at T / steps,
    compensated: a constant-speed run's first two modes (matrix pencil) have the sampled system's damping ratios
    within 1 % (T / 5; measured 0.9 %) and 0.3 % (T / 25; measured 0.06 %), a fifth below the continuous
    model's; and the co-simulation's own analysis (rotorsim.cosim.digital, the master's delay included) predicts
    each measured damping ratio within 0.15 % (predicted -0.86 % and -0.05 % from the sampled system's)."""
    from rotorsim.cli.excitation_args import parse_excitation
    from rotorsim.cosim.digital import analyse_digital
    from rotorsim.cosim.engine import run_system
    from rotorsim.cosim.loop import COMPENSATION
    from rotorsim.cosim.system import build_system
    from rotorsim.profiles import SpeedProfile
    from tests.test_cosim_loop import pencil

    T, speed = 5e-5, 300.0
    model = digital(T, 2000.0)
    predicted = sampled_modes(model, speed, 2)
    ssp = build_system(model, tmp_path / "digital.ssp", [parse_excitation("unbalance", 0.2, 1e-4)],
                       internal_step=T / 10)
    H = T / steps
    run = run_system(ssp, SpeedProfile.constant(speed, 0.2), H, lead=COMPENSATION * H)
    every = int(round(2e-4 / H))
    s = pencil(run.z[run.t >= 0.01, 0][::every], H * every, 6)
    cosim = analyse_digital(model, H, T / 10, speed, 2, lead=COMPENSATION * H, sampled=predicted)
    for mode, co in zip(predicted.modes, cosim.modes, strict=True):
        nearest = s[np.argmin(np.abs(np.abs(s.imag) - mode.cosim_frequency))]
        assert abs(nearest.imag) == pytest.approx(mode.cosim_frequency, rel=1e-4)
        assert -nearest.real / abs(nearest) == pytest.approx(mode.cosim_damping_ratio, rel=tolerance)
        assert -nearest.real / abs(nearest) == pytest.approx(co.cosim_damping_ratio, rel=1.5e-3)
        assert mode.cosim_damping_ratio < 0.85 * mode.damping_ratio


def test_bad_input():
    with pytest.raises(RotorInputError, match="give its sample_period too"):
        Support(0.0, "amb", kp=2.0, kd=1.0, lowpass=100.0)
    with pytest.raises(RotorInputError, match="Nyquist"):
        Support(0.0, "amb", kp=2.0, kd=1.0, sample_period=1e-3, lowpass=500.0)
    with pytest.raises(RotorInputError, match="apply to amb supports"):
        Support(0.0, "spring", k=1.0, sample_period=1e-3)
    with pytest.raises(InputError, match="share one sample_period"):
        sampled_modes(digital(1e-5, periods=[1e-5, 2e-5]), 0.0, 2)


def test_modal_command(tmp_path, capsys):
    text = open(CASE).read().replace('type = "amb"\n', 'type = "amb"\nsample_period = 5e-5\nlowpass = 2000.0\n')
    path = tmp_path / "digital.toml"
    path.write_text(text)
    assert main(["modal", str(path), "--speed", "0", "500", "--modes", "2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [a["sample_period"] for a in doc["sampled"]] == [5e-5, 5e-5] and all(a["stable"] for a in doc["sampled"])
    first = doc["sampled"][1]["modes"][0]
    assert first["sampled_damping_ratio"] < first["damping_ratio"]
    assert main(["modal", str(path), "--speed", "500", "--modes", "2"]) == 0
    assert "the sampled system" in capsys.readouterr().out


def test_an_unstable_sampled_package_is_refused_and_grows_as_predicted(tmp_path, capsys):
    """two-disc-amb-digital.toml with T = 200 us and a 1 kHz low-pass: `system` says the sampled system is unstable
    at rest; `cosim` refuses the run (exit 2, one line naming the growing mode) unless --allow-unstable; and the
    libcosim run at 300 rad/s at T / 5, once its amplitude has grown 100x over the unbalance response, grows at the
    rate the co-simulation's analysis predicts (5 %; measured 92.8 1/s against 93.3), 12 % faster than the sampled
    system alone (83.2 1/s): the master's delay on the commands."""
    from rotorsim.cli.excitation_args import parse_excitation
    from rotorsim.cosim.digital import analyse_digital
    from rotorsim.cosim.engine import run_system
    from rotorsim.cosim.loop import COMPENSATION
    from rotorsim.cosim.system import build_system
    from rotorsim.profiles import SpeedProfile

    text = open("verification/cases/two-disc-amb-digital.toml").read()
    path = tmp_path / "unstable.toml"
    path.write_text(text.replace("sample_period = 1e-4", "sample_period = 2e-4").replace("lowpass = 2000.0",
                                                                                         "lowpass = 1000.0"))
    ssp = tmp_path / "u.ssp"
    assert main(["system", str(path), "-o", str(ssp), "--json"]) == 0
    loop = json.loads(capsys.readouterr().out)["loop"]
    assert loop["sampled"] and not loop["stable"] and loop["spectral_radius"] > 1
    assert main(["cosim", str(ssp), "--from", "290", "--to", "300", "--rate", "50"]) == 2
    err = capsys.readouterr().err
    assert "unstable at spin" in err and "--allow-unstable" in err and len(err.strip().splitlines()) == 1
    model = assemble(load_rotor(path))
    machine = sampled_modes(model, 300.0, 4)
    H = 2e-4 / 5
    predicted = analyse_digital(model, H, H, 300.0, lead=COMPENSATION * H)
    assert not machine.stable and not predicted.stable
    package = build_system(model, tmp_path / "p.ssp", [parse_excitation("unbalance", 0.25, 1e-4)],
                           internal_step=H)
    result = run_system(package, SpeedProfile.constant(300.0, 0.3), H, lead=COMPENSATION * H)
    amplitude = np.abs(result.z).max(axis=1)
    envelope = np.maximum.accumulate(amplitude)
    grown = envelope > 100 * envelope[int(0.02 / H)]
    window = grown & (result.t > result.t[np.argmax(grown)])
    assert window.sum() > 100
    measured = np.polyfit(result.t[window], np.log(envelope[window]), 1)[0]
    assert measured == pytest.approx(predicted.growth_rate, rel=0.05)
    assert measured > 1.08 * machine.growth_rate


def test_cosim_of_a_digital_package_takes_the_step_its_analysis_chooses(tmp_path, capsys):
    """`cosim` of two-disc-amb-digital.toml's package over 280-300 rad/s: by default T / 20 = 5 us, the largest
    divisor of T at which the co-simulation keeps the sampled system's first modes within 1 % in damping (the JSON
    loop says so, against the sampled system, with the machine's own analysis beside it); a given T / 10 is stable
    but warned of as inaccurate (-2.7 %), and a step that does not divide T is warned of and left unanalysed."""
    from rotorsim.cosim.digital import analyse_digital

    ssp = tmp_path / "d.ssp"
    assert main(["system", "verification/cases/two-disc-amb-digital.toml", "-o", str(ssp)]) == 0
    capsys.readouterr()
    ramp = ["--from", "280", "--to", "300", "--rate", "400", "--no-log"]
    assert main(["cosim", str(ssp), *ramp, "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["communication_step"] == pytest.approx(5e-6, rel=1e-12)
    loop = doc["loop"]
    assert loop["reference"] == "sampled system" and loop["stable"] and loop["sampled"]["stable"]
    assert all(abs(m["cosim_damping_ratio"] / m["damping_ratio"] - 1) <= 0.01 for m in loop["modes"][:2])
    model = assemble(load_rotor("verification/cases/two-disc-amb-digital.toml"))
    coarser = analyse_digital(model, 1e-5, 1e-5, 300.0, lead=1.5e-5)
    assert coarser.stable and coarser.modes[1].damping_error < -0.01
    assert main(["cosim", str(ssp), *ramp, "--communication-step", "1e-5"]) == 0
    assert "stable but not accurate" in capsys.readouterr().err
    assert main(["cosim", str(ssp), *ramp, "--communication-step", "3e-5"]) == 0
    assert "does not divide" in capsys.readouterr().err


def test_a_continuous_controller_beside_a_digital_one(tmp_path):
    """stiff-amb.toml with its left AMB digital (T = 50 us, no low-pass) and its right one continuous, in libcosim at
    T / 5, compensated, at 300 rad/s: the co-simulation's analysis (the continuous controller's PD law on the motion
    one step old, the digital one's samples) predicts both first modes' measured frequency and damping ratio within
    1e-6 (measured within 1e-9); treating both as digital put the damping 3.4 % low."""
    from rotorsim.cli.excitation_args import parse_excitation
    from rotorsim.cosim.digital import analyse_digital
    from rotorsim.cosim.engine import run_system
    from rotorsim.cosim.loop import COMPENSATION
    from rotorsim.cosim.system import build_system
    from rotorsim.profiles import SpeedProfile
    from tests.test_cosim_loop import pencil

    T, speed = 5e-5, 300.0
    model = digital(T, 0.0, periods=[T, 0.0])
    assert [s.digital for s in model.rotor.supports if s.type == "amb"] == [True, False]
    H = T / 5
    predicted = analyse_digital(model, H, T / 10, speed, 2, lead=COMPENSATION * H)
    ssp = build_system(model, tmp_path / "mixed.ssp", [parse_excitation("unbalance", 0.2, 1e-4)], internal_step=T / 10)
    run = run_system(ssp, SpeedProfile.constant(speed, 0.2), H, lead=COMPENSATION * H)
    every = int(round(2e-4 / H))
    s = pencil(run.z[run.t >= 0.01, 0][::every], H * every, 6)
    for mode in predicted.modes:
        nearest = s[np.argmin(np.abs(np.abs(s.imag) - mode.cosim_frequency))]
        assert abs(nearest.imag) == pytest.approx(mode.cosim_frequency, rel=1e-6)
        assert -nearest.real / abs(nearest) == pytest.approx(mode.cosim_damping_ratio, rel=1e-6)
