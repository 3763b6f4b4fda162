"""Verification by co-simulation (issue 13 item 5): the two-disc rotor on two AMBs.

Reference: the fixed-ratio eigen analysis with the AMBs' equivalent supports (k = kp - ks,
c = kd), as verification.agreement predicts and damping-shifts it; the run-ups are libcosim
runs of the rotor FMU with ports and two controller FMUs (rotorsim.cosim.engine.CosimEngine).
The first forward critical speed is checked here (the slowest part of CI it can afford); the
command line checks modes 1-2 at n = +1 and -1 the same way (README, "Co-simulation").
"""
import pytest

from rotorsim.cli.time_cmds import cosim_delays
from rotorsim.cosim.engine import CosimEngine
from rotorsim.io import load_rotor
from verification import verify


def test_first_forward_critical_speed_is_confirmed_in_libcosim():
    """The co-simulated run-up and run-down through the first forward critical speed agree with the
    equivalent-support prediction within 0.5 % (measured +0.065 %); the delay statement gives the step the loop
    analysis chose (at most the run's internal step), the controllers' lead (1.5 steps) and the co-simulated
    mode's damping within 1 % of the continuous one."""
    rotor = load_rotor("verification/cases/two-disc-amb.toml")
    report = verify(rotor, modes=1, ratios=(1.0,), engine=CosimEngine(), engine_name="cosim")
    (check,) = report.checks
    assert check.passed, f"error {check.error_pct:+.3f} %"
    assert abs(check.error_pct) < 0.5
    (delay,) = cosim_delays(rotor, report)
    assert delay["communication_step"] <= check.plan.dt
    assert abs(delay["phase_lag"] - 2 * check.predicted * delay["communication_step"]) < 1e-12
    assert delay["lead"] == pytest.approx(1.5 * delay["communication_step"], rel=1e-12)
    assert abs(delay["damping_error"]) <= 0.01


def test_digital_controllers_are_verified_against_the_sampled_system():
    """two-disc-amb-digital.toml (10 kHz controllers with a 2 kHz low-pass) co-simulated in libcosim: the backward
    critical speeds' run-ups agree with the sampled system's expected peaks within 0.05 % (measured -0.0008 % and
    -0.0028 %), where the continuous model expects mode 2's peak 0.5 % lower (717.3 rad/s against 720.9): the
    verifier predicts the machine that runs.  The runs read an AF above the continuous model's 1 / (2 zeta) ~ 11:
    their damping is the sampled system's.  They run at T / 5 (a quarter of the default's cost; the analysis puts
    the co-simulated damping 11 % below the sampled system's there, which the peak speeds do not feel); the default
    step the delay statement gives is T / 20 (mode 1; T / 32 for mode 2, whose window reaches the next modes), where
    that error is within 1 %."""
    from rotorsim.assembly import assemble
    from rotorsim.excitation import for_ratio
    from verification.expectation import expect

    rotor = load_rotor("verification/cases/two-disc-amb-digital.toml")
    report = verify(rotor, modes=2, ratios=(-1.0,), engine=CosimEngine(communication_step=2e-5), engine_name="cosim")
    assert [c.passed for c in report.checks] == [True, True]
    assert all(abs(c.error_pct) < 0.05 for c in report.checks)
    second = report.checks[1]
    continuous = expect(assemble(load_rotor("verification/cases/two-disc-amb.toml")),
                        for_ratio(-1.0, second.at, 1.0), second.at, second.predicted, -1.0, "backward",
                        [c.predicted for c in report.checks], 6)
    assert second.expected / continuous.peak - 1 > 0.004
    assert second.af.measured > 2 / (2 * continuous.zeta)
    for delay in cosim_delays(rotor, report):
        assert delay["sample_period"] == 1e-4
        parts = 1e-4 / delay["communication_step"]
        assert parts >= 20 and abs(parts - round(parts)) < 1e-9          # T / 20 for mode 1, T / 32 for mode 2
        assert abs(delay["damping_error"]) <= 0.01
