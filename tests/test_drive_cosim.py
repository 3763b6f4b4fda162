"""A torque-driven rotor FMU and a drive FMU co-simulated in libcosim (rotorsim.cosim.driven_system) against the
numpy engine: they differ by the coupling error the loop's delay predicts (docs/torque-drive.md, section 8),
to first order in the communication step; and the command line that builds and runs such a system.

The reference is the numpy engine's run of the same drive (rotorsim.drive.engine, itself checked against the
classical Jeffcott-motor equations and its energy balance in tests/test_drive.py)."""
import json

import numpy as np
import pytest

from rotorsim.assembly import assemble
from rotorsim.cli import main
from rotorsim.cosim.driven_system import build_driven_system, coupling_error, run_driven_system
from rotorsim.drive.engine import DrivenEngine, DrivenRequest
from rotorsim.drive.files import load_drive
from rotorsim.errors import InputError
from rotorsim.excitation import Unbalance
from rotorsim.io import load_rotor

ROTOR = "verification/cases/sommerfeld-rotor.toml"
STRONG = "verification/cases/sommerfeld-strong.drive.toml"
H0, START, DURATION = 4e-4, 100.0, 10.0


@pytest.fixture(scope="module")
def package(tmp_path_factory):
    model = assemble(load_rotor(ROTOR))
    path = tmp_path_factory.mktemp("drive") / "driven.ssp"
    return model, build_driven_system(model, path, [Unbalance(0.5, 0.01)], load_drive(STRONG), START,
                                      internal_step=H0)


@pytest.mark.parametrize("steps", [1, 5])
def test_cosim_differs_from_numpy_by_the_predicted_coupling_error(package, steps):
    """Through the critical speed (100 -> 149 rad/s in 10 s): the measured speed difference, where it is largest (at
    the end), is the first-order prediction -(H / J) 1.5 (T(W(t)) - T(W_0)) within 10 % (measured: 7.2 %), at the
    internal step and at 5 of them (the error is first order in H)."""
    model, ssp = package
    H = steps * H0
    drive = load_drive(STRONG)
    cosim = run_driven_system(ssp, DURATION, H)
    numpy = DrivenEngine().run(DrivenRequest.of(model, drive, [Unbalance(0.5, 0.01)], DURATION, H0, START,
                                                sample_every=steps))
    assert np.allclose(cosim.run.t, numpy.run.t, rtol=0, atol=1e-12)
    assert numpy.run.speed.max() > 1.1 * 132.75                  # through the first critical
    measured = cosim.run.speed - numpy.run.speed
    predicted = coupling_error(drive, numpy.inertia, H, numpy.run.t, numpy.run.speed)
    worst = int(np.argmax(np.abs(predicted)))
    assert measured[worst] / predicted[worst] == pytest.approx(1.0, abs=0.1)
    assert np.abs(measured).max() == pytest.approx(np.abs(predicted).max(), rel=0.1)
    # During the passage the speed error moves the rotor along the steep resonance curve, a feedback the first-order
    # estimate leaves out: there the two differ by up to half the estimate's largest value.
    assert np.abs(measured - predicted).max() < 0.6 * np.abs(predicted).max()


def test_a_drive_and_magnetic_bearing_controllers_in_one_package(tmp_path, capsys):
    """two-disc-amb.toml driven by a DC motor (30 N m, 500 rad/s) from 250 rad/s through its first critical: the
    package holds the torque-driven rotor FMU with a port at each AMB, the drive's FMU and the two controller FMUs.
    The loop analysis chooses its step over 250-500 rad/s (stable, the controllers compensated).  Against the
    numpy engine on the equivalent rotor (each AMB its spring-damper): the speed within 1.2x the drive coupling's
    predicted error (measured 0.81x), the orbit's peak within 1 % (+0.25 %) at the same speed within 1e-4
    (1e-5); and `system --drive` then `cosim --duration` run it from the command line."""
    from rotorsim.cosim.driven_system import driven_step
    from rotorsim.timestep import default_dt

    rotor = "verification/cases/two-disc-amb.toml"
    drive_file = tmp_path / "motor.drive.toml"
    drive_file.write_text('[drive]\nname = "test motor"\ntype = "dc"\nstall_torque = 30.0\nno_load_speed = 500.0\n')
    model, drive, unbalance = assemble(load_rotor(rotor)), load_drive(drive_file), [Unbalance(0.25, 1e-4)]
    H, lead, loop = driven_step(model, default_dt(model, 500.0, 1.0), [250.0, 500.0])
    assert loop is not None and loop.stable and lead == pytest.approx(1.5 * H)
    ssp = build_driven_system(model, tmp_path / "s.ssp", unbalance, drive, 250.0, internal_step=H)
    cosim = run_driven_system(ssp, 0.8, H, lead=lead)
    numpy = DrivenEngine().run(DrivenRequest.of(model, drive, unbalance, 0.8, H, 250.0))
    assert np.array_equal(cosim.run.t, numpy.run.t)
    assert numpy.run.speed.max() > 1.1 * 288.9                   # through the first critical
    predicted = coupling_error(drive, numpy.inertia, H, numpy.run.t, numpy.run.speed)
    assert np.abs(cosim.run.speed - numpy.run.speed).max() < 1.2 * np.abs(predicted).max()
    for k in range(cosim.run.z.shape[1]):
        a, b = np.abs(cosim.run.z[:, k]), np.abs(numpy.run.z[:, k])
        assert a.max() == pytest.approx(b.max(), rel=0.01)
        assert cosim.run.speed[np.argmax(a)] == pytest.approx(numpy.run.speed[np.argmax(b)], rel=1e-4)
    package = tmp_path / "cli.ssp"
    assert main(["system", rotor, "--drive", str(drive_file), "--from", "250", "-o", str(package), "--json"]) == 0
    capsys.readouterr()
    assert main(["cosim", str(package), "--duration", "0.2", "--no-log", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["engine"] == "cosim" and doc["cosim"]["loop"]["stable"] and doc["cosim"]["lead"] > 0


def test_system_and_cosim_commands(tmp_path, capsys):
    ssp = tmp_path / "driven.ssp"
    assert main(["system", ROTOR, "--drive", STRONG, "--from", "100", "--amplitude", "0.01", "-o", str(ssp),
                 "--internal-step", "4e-4", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["drive_type"] == "dc"
    assert main(["cosim", str(ssp), "--duration", "10", "--no-log", "--json"]) == 0
    cosim = json.loads(capsys.readouterr().out)
    assert main(["runup", ROTOR, "--drive", STRONG, "--from", "100", "--amplitude", "0.01", "--duration", "10",
                 "--dt", "4e-4", "--no-log", "--json", "--engine", "python"]) == 0
    python = json.loads(capsys.readouterr().out)
    c, p = cosim["drive"], python["drive"]
    assert cosim["engine"] == "cosim" and c["energy_balance_error"] is None
    assert c["time_to_pass"] == pytest.approx(p["time_to_pass"], rel=1e-3)
    assert abs(c["final_speed"] - p["final_speed"]) < 1.2 * cosim["cosim"]["predicted_speed_error"]
    assert main(["cosim", str(ssp), "--duration", "1", "--from", "3", "--no-log"]) == 2
    assert "is torque-driven" in capsys.readouterr().err


def test_a_driven_package_refuses_an_unstable_machine_or_loop(tmp_path):
    """driven_step, before any run: digital controllers whose sampled system is unstable (T = 200 us, 1 kHz
    low-pass) are refused naming the growing root; so is a given step at which the continuous controllers' loop is
    unstable; a given step that does not divide the controllers' sample period runs unanalysed."""
    from rotorsim.cosim.driven_system import driven_step

    text = open("verification/cases/two-disc-amb-digital.toml").read()
    path = tmp_path / "unstable.toml"
    path.write_text(text.replace("sample_period = 1e-4", "sample_period = 2e-4").replace("lowpass = 2000.0",
                                                                                         "lowpass = 1000.0"))
    with pytest.raises(InputError, match=r"the sampled system \(digital AMBs every 0.0002 s\) is unstable at spin"):
        driven_step(assemble(load_rotor(path)), 4e-5, [250.0, 300.0])
    continuous = assemble(load_rotor("verification/cases/stiff-amb.toml"))
    with pytest.raises(InputError, match="the co-simulated loop at the communication step 5e-05 s is unstable"):
        driven_step(continuous, 3e-5, [100.0, 200.0], given=5e-5)
    digital = assemble(load_rotor("verification/cases/two-disc-amb-digital.toml"))
    assert driven_step(digital, 4e-5, [250.0, 300.0], given=3e-5) == (3e-5, 4.5e-5, None)
