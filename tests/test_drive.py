"""Torque-driven run-ups (docs/torque-drive.md): the spin speed a state, a drive's torque the input.

References not produced by rotorsim:
- the energy balance (drive work = energy + losses), a conservation law, to the integrator's second order;
- the classical Jeffcott-motor equations in real coordinates (Kononenko 1969; Balthazar et al. 2003),
  written here and integrated by scipy's DOP853 at tight tolerances;
- the prescribed-speed engine as the limit of an infinitely strong drive;
- the quasi-static (Kononenko) capture threshold of a Jeffcott rotor on a linear DC motor: the stall torque
  at which the motor's line first touches the resonance curve T_res = c W |Z(W)|^2, computed here (against
  the runs, and against rotorsim's own prediction from the steady forced response).
"""
import json
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from rotorsim.assembly import assemble
from rotorsim.beam import Beam
from rotorsim.cli import main
from rotorsim.drive.curves import DCMotor, Drive, DriveError, InductionMotor, TableCurve
from rotorsim.drive.engine import DrivenEngine, DrivenRequest
from rotorsim.drive.files import DriveFileError, load_drive
from rotorsim.drive.passage import passages
from rotorsim.drive.stationary import resonance_torque, stationary
from rotorsim.excitation import BackwardForce, Unbalance
from rotorsim.io import load_rotor
from rotorsim.model import Damping, Disc, Material, Rotor, Section, Support
from rotorsim.polar_inertia import polar_inertia
from rotorsim.profiles import SpeedProfile
from rotorsim.simulation import RunRequest, RunRequestError
from rotorsim.transient import NumpyEngine

E, L, MASS, WN, ZETA = 2e11, 1.0, 10.0, 100.0, 0.02
K = MASS * WN**2
C = 2 * ZETA * WN * MASS
WEAK, STRONG = "verification/cases/sommerfeld-weak.drive.toml", "verification/cases/sommerfeld-strong.drive.toml"
ROTOR = "verification/cases/sommerfeld-rotor.toml"


def jeffcott(ip: float = 1e-4) -> Rotor:
    """A Jeffcott rotor: a massless (rho 1e-3) Euler-Bernoulli shaft, 48 EI / L^3 = K, the disc at mid-span."""
    d = (64 * K * L**3 / (48 * E) / math.pi) ** 0.25
    return Rotor("jeffcott", (Section(L, 2, Material(E, 1e-3), diameter=d),), (Support(0.0), Support(L)),
                 discs=(Disc(0.5, MASS, max(ip, 1e-4), ip),), damping=Damping(alpha=2 * ZETA * WN),
                 beam=Beam(theory="euler-bernoulli"))


def stepped() -> Rotor:
    """A rotor whose disc tilts (off mid-span): the gyroscopic terms and the tilts' share of the spin count."""
    steel = Material(2.1e11, 7850.0)
    return Rotor("stepped", (Section(0.3, 3, steel, diameter=0.03), Section(0.4, 4, steel, diameter=0.04)),
                 (Support(0.0), Support(0.7, "spring", k=2e6, c=50.0)),
                 discs=(Disc(0.2, 5.0, 0.02, 0.035),), damping=Damping(beta=2e-5))


# -- the curves ---------------------------------------------------------------------------------------------

@pytest.mark.parametrize("curve", [DCMotor(10.0, 300.0), InductionMotor(20.0, 300.0, 0.15),
                                   TableCurve((0.0, 100.0, 200.0, 300.0), (12.0, 11.0, 8.0, 2.0))])
def test_slope_is_the_derivative_of_the_torque(curve):
    for w in (20.0, 150.0, 260.0):
        for s in (0.5, 1.0):
            fd = (curve.torque(w + 1e-4, s) - curve.torque(w - 1e-4, s)) / 2e-4
            assert curve.slope(w, s) == pytest.approx(fd, rel=1e-6, abs=1e-9)


def test_curves_closed_forms():
    kloss = InductionMotor(breakdown_torque=20.0, synchronous_speed=300.0, breakdown_slip=0.2)
    slip = 0.05                               # Kloss: T / T_b = 2 / (s / s_b + s_b / s)
    assert kloss.torque(300.0 * (1 - slip), 1.0) == pytest.approx(20.0 * 2 / (slip / 0.2 + 0.2 / slip), rel=1e-14)
    assert kloss.torque(150.0 - 60.0, 0.5) == pytest.approx(20.0)   # V/f: the breakdown slip speed is kept
    dc = DCMotor(10.0, 300.0)
    assert dc.torque(0.0, 0.4) == pytest.approx(4.0) and dc.torque(120.0, 0.4) == pytest.approx(0.0)
    ramp = Drive(dc, ramp=2.0, start_supply=0.2)
    assert [ramp.supply(t) for t in (0.0, 1.0, 2.0, 5.0)] == pytest.approx([0.2, 0.6, 1.0, 1.0])
    table = TableCurve((0.0, 100.0), (5.0, 3.0))
    assert table.torque(250.0, 1.0) == 3.0 and table.beyond(250.0) and table.slope(250.0, 1.0) == 0.0


# -- the equations -------------------------------------------------------------------------------------------

def test_polar_inertia_of_the_geometry():
    rotor = stepped()                        # 2 I rho L of each section, + the disc's Ip
    shaft = sum(7850.0 * math.pi * d**4 / 32 * length for d, length in ((0.03, 0.3), (0.04, 0.4)))
    assert polar_inertia(rotor) == pytest.approx(shaft + 0.035, rel=1e-14)


@pytest.mark.parametrize("gravity", [0.0, 9.81])
def test_energy_balance_is_second_order(gravity):
    """Drive work = kinetic + potential energy + losses (load, drag, damping), to O(h^2): a disc that tilts,
    load and drag, a supply ramp, two unbalances, with and without gravity."""
    model = assemble(stepped())
    drive = Drive(DCMotor(2.0, 900.0), load_torque=0.05, drag=2e-4, inertia=0.01, ramp=0.1, start_supply=0.3)
    unb = [Unbalance(0.2, 2e-4, 0.3), Unbalance(0.5, 1e-4, 2.0)]
    errors = []
    for dt in (4e-5, 2e-5, 1e-5):
        run = DrivenEngine().run(DrivenRequest.of(model, drive, unb, duration=0.4, dt=dt, gravity=gravity))
        errors.append(run.energy_balance_error)
    order = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(np.abs(order - 2) < 0.1), (errors, order)
    assert errors[-1] < 1e-5


def test_infinitely_strong_drive_is_the_prescribed_run():
    """A drive of huge inertia J0 giving J rate: the spin follows the ramp, and the run is the prescribed-speed
    run-up to 1e-6 (the coupling torques are 1/J0 of the drive's)."""
    model = assemble(stepped())
    rate, start, j0 = 300.0, 100.0, 1e7
    total = polar_inertia(model.rotor) + j0
    drive = Drive(TableCurve((0.0, 1e4), (total * rate, total * rate)), inertia=j0)
    unb = [Unbalance(0.2, 1e-4)]
    driven = DrivenEngine().run(DrivenRequest.of(model, drive, unb, duration=1.0, dt=5e-5, start=start))
    prescribed = NumpyEngine().run(RunRequest.of(model, SpeedProfile.ramp(start, start + rate, rate=rate), unb, 5e-5))
    assert np.abs(driven.run.speed - prescribed.speed).max() < 1e-6 * prescribed.speed.max()
    assert np.abs(driven.run.angle - prescribed.angle).max() < 1e-6
    assert np.abs(driven.run.z - prescribed.z).max() < 1e-6 * np.abs(prescribed.z).max()


@pytest.mark.parametrize("case", ["two-disc-anisotropic", "two-disc-cross-coupled"])
def test_rotor_on_bearings(case):
    """Real interleaved steps (rotorsim.drive.bearing_stepper): the energy balance, the bearings' forces counted as
    work, is second order; an infinitely strong drive gives the prescribed-speed bearing run."""
    model = assemble(load_rotor(f"verification/cases/{case}.toml"))
    at = model.rotor.discs[0].at
    drive = Drive(DCMotor(5.0, 900.0), drag=1e-3, load_torque=0.1)
    errors = [DrivenEngine().run(DrivenRequest.of(model, drive, [Unbalance(at, 1e-4, 0.4)], duration=0.1, dt=dt,
                                                  gravity=9.81)).energy_balance_error for dt in (4e-5, 2e-5)]
    assert np.log2(errors[0] / errors[1]) == pytest.approx(2.0, abs=0.05) and errors[1] < 1e-8
    rate, start, j0 = 300.0, 100.0, 1e7
    total = polar_inertia(model.rotor) + j0
    strong = Drive(TableCurve((0.0, 1e4), (total * rate, total * rate)), inertia=j0)
    unb = [Unbalance(at, 1e-4)]
    driven = DrivenEngine().run(DrivenRequest.of(model, strong, unb, duration=0.3, dt=5e-5, start=start))
    prescribed = NumpyEngine().run(RunRequest.of(model, SpeedProfile.ramp(start, start + 0.3 * rate, rate=rate), unb,
                                                 5e-5))
    assert np.abs(driven.run.speed - prescribed.speed).max() < 1e-6 * prescribed.speed.max()
    assert np.abs(driven.run.z - prescribed.z).max() < 1e-6 * np.abs(prescribed.z).max()


def classical_jeffcott(me: float, inertia: float, torque, t_end: float, samples: np.ndarray):
    """The Jeffcott-motor equations in real coordinates (unbalance mass neglected beside the disc's, as the
    model's force is), written out here and integrated by DOP853:
    m x'' + c x' + k x = me (w^2 cos p + w' sin p),  m y'' + c y' + k y = me (w^2 sin p - w' cos p),
    J w' = T(w) + me (x'' sin p - y'' cos p)."""
    def rhs(_, s):
        x, y, vx, vy, p, w = s
        # the accelerations are coupled through w': solve the 3x3 system
        a = np.array([[MASS, 0.0, -me * math.sin(p)], [0.0, MASS, me * math.cos(p)],
                      [-me * math.sin(p), me * math.cos(p), inertia]])
        b = np.array([me * w * w * math.cos(p) - C * vx - K * x, me * w * w * math.sin(p) - C * vy - K * y, torque(w)])
        ax, ay, dw = np.linalg.solve(a, b)
        return [vx, vy, ax, ay, w, dw]
    sol = solve_ivp(rhs, (0.0, t_end), [0, 0, 0, 0, 0, 0], method="DOP853", t_eval=samples, rtol=1e-11, atol=1e-13)
    return sol.y[0] + 1j * sol.y[1], sol.y[5]


def test_against_the_classical_jeffcott_motor_equations():
    model = assemble(jeffcott())
    me, motor = 1e-2, DCMotor(8.0, 300.0)
    drive = Drive(motor, inertia=0.05)
    run = DrivenEngine().run(DrivenRequest.of(model, drive, [Unbalance(0.5, me)], duration=3.0, dt=1e-4))
    j = polar_inertia(model.rotor) + 0.05
    z, w = classical_jeffcott(me, j, lambda s: motor.torque(s, 1.0), 3.0, run.run.t)
    assert run.run.speed.max() > 1.5 * WN                    # through the critical
    assert np.abs(run.run.speed - w).max() < 2e-4 * w.max()
    zz = run.run.z[:, run.run.column(1)]
    assert np.abs(zz - z).max() < 2e-3 * np.abs(z).max()


# -- the Sommerfeld effect -------------------------------------------------------------------------------

def quasi_static_threshold(me: float, no_load: float) -> float:
    """The stall torque T_s at which the DC motor's line T_s (1 - W / W_0) touches the resonance torque
    c W |Z|^2, |Z| = me W^2 / |k - m W^2 + j c W| (the power the damping takes over W; Kononenko's stationary
    motions): below it the rotor is captured, above it passes (for a slow drive)."""
    w = np.linspace(0.8 * WN, 1.2 * WN, 400_001)
    resonance = C * w * (me * w**2) ** 2 / ((K - MASS * w**2) ** 2 + (C * w) ** 2)
    return float(np.max(resonance / (1 - w / no_load)))


@pytest.mark.parametrize("factor, captured", [(0.95, True), (1.05, False)])
def test_capture_threshold_of_a_slow_drive(factor, captured):
    me, no_load = 1e-2, 300.0
    threshold = quasi_static_threshold(me, no_load)
    assert threshold == pytest.approx(3.7546, rel=1e-4)
    model = assemble(jeffcott())
    drive = Drive(DCMotor(factor * threshold, no_load), inertia=1.0)      # mechanical time 80 s >> 1 / zeta w
    run = DrivenEngine().run(DrivenRequest.of(model, drive, [Unbalance(0.5, me)], duration=70.0, dt=1e-3,
                                              sample_every=10))
    verdict = passages(run.run.t, run.run.speed, run.motor_torque, run.unbalance_torque, run.supply, [WN])
    assert verdict.captured is captured
    if captured:
        assert verdict.captured_near == WN and verdict.held_share > 0.9
        assert 0.97 * WN < verdict.final_speed < WN
    else:
        assert verdict.time_to_pass is not None and verdict.final_speed > 1.2 * WN


def test_resonance_torque_and_margin_against_the_jeffcott_closed_form():
    """rotorsim's quasi-static prediction (the steady forced response's torque) against c W |Z|^2 and T_s*."""
    model, me, no_load = assemble(jeffcott()), 1e-2, 300.0
    w = np.array([60.0, 98.0, 100.0, 103.0, 150.0])
    closed = C * w * (me * w**2) ** 2 / ((K - MASS * w**2) ** 2 + (C * w) ** 2)
    assert resonance_torque(model, [Unbalance(0.5, me, 1.1)], w) == pytest.approx(closed, rel=1e-6)
    threshold = quasi_static_threshold(me, no_load)
    for factor in (0.95, 1.05):
        (p,) = stationary(model, Drive(DCMotor(factor * threshold, no_load)), [Unbalance(0.5, me)], [WN])
        assert p.margin == pytest.approx(factor, rel=1e-6) and p.passes is (factor > 1)
        assert (p.held_at is None) is (factor > 1)


# -- requests, files, the command line ------------------------------------------------------------------------

def test_request_refusals():
    model = assemble(stepped())
    drive = Drive(DCMotor(1.0, 500.0))
    with pytest.raises(RunRequestError, match="unbalances only"):
        DrivenRequest.of(model, drive, [BackwardForce(0.2, 1.0)], duration=0.1, dt=1e-4)
    with pytest.raises(DriveError, match="can never start"):
        DrivenRequest.of(model, Drive(DCMotor(1.0, 500.0), load_torque=2.0), [], duration=0.1, dt=1e-4)
    with pytest.raises(DriveError, match="backwards"):
        DrivenRequest.of(model, Drive(DCMotor(1.0, 500.0), load_torque=0.5, ramp=1.0, start_supply=0.1), [],
                         duration=0.1, dt=1e-4)
    with pytest.raises(DriveError, match="inertia must be finite and >= 0"):
        Drive(DCMotor(1.0, 500.0), inertia=-1.0)


@pytest.mark.parametrize("text, message", [
    ('type = "table"\nspeed = [0, 100, 90]\ntorque = [1, 2, 3]', "speed must increase strictly, got speed[1] = 100"),
    ('type = "table"\nspeed = [10, 100]\ntorque = [1, 2]', "speed must start at 0"),
    ('type = "dc"\nstall_torque = 1\nno_load_sped = 100', "did you mean 'no_load_speed'"),
    ('type = "dc"\nstall_torque = -1\nno_load_speed = 100', "stall_torque must be finite and > 0, got -1"),
    ('type = "ac"', "type must be one of"),
    ('type = "induction"\nbreakdown_torque = 5\nsynchronous_speed = 300', "missing key 'breakdown_slip'"),
])
def test_drive_file_errors(tmp_path, text, message):
    path = tmp_path / "m.drive.toml"
    path.write_text(f"[drive]\n{text}\n")
    with pytest.raises(DriveFileError) as err:
        load_drive(path)
    assert str(err.value).startswith(f"{path}: drive: ") and message in str(err.value)


def test_runup_with_weak_and_strong_drives(tmp_path, capsys):
    """The worked example of docs/torque-drive.md: the weak motor is captured below the first critical, the strong
    one passes it; the JSON's drive block (the weak run on the python engine, which integrates the energy balance),
    the CSV's drive columns, the log's drive series (the strong run on the default engine, the FMU)."""
    out = tmp_path / "weak.csv"
    args = [ROTOR, "--duration", "40", "--amplitude", "0.01", "--dt", "4e-4", "--json"]
    assert main(["runup", *args, "--drive", WEAK, "--out", str(out), "--no-log", "--engine", "python"]) == 0
    weak = json.loads(capsys.readouterr().out)["drive"]
    assert weak["captured"] and weak["time_to_pass"] is None and weak["energy_balance_error"] < 1e-3
    assert weak["captured_near"] == pytest.approx(weak["critical_speeds"][0])
    assert 0.97 < weak["final_speed"] / weak["captured_near"] < 1.0
    (predicted,) = weak["quasi_static"]           # the slow drive's stationary speed, before the run
    assert not predicted["passes"] and predicted["held_at"] == pytest.approx(weak["final_speed"], rel=2e-3)
    header = [line for line in out.read_text().splitlines() if line.startswith("# t,")][0]
    assert header.endswith("motor_torque,supply,accel,unbalance_torque")
    log = tmp_path / "strong.rrd"
    assert main(["runup", *args, "--drive", STRONG, "--log", str(log), "--units", "rpm"]) == 0
    doc = json.loads(capsys.readouterr().out)
    strong = doc["drive"]
    assert doc["engine"] == "fmu" and strong["energy_balance_error"] is None
    assert not strong["captured"] and strong["time_to_pass"] > 0
    assert strong["final_speed"] > 1.3 * strong["critical_speeds"][0]
    assert strong["final_speed_rpm"] == pytest.approx(strong["final_speed"] * 30 / math.pi)
    assert strong["quasi_static"][0]["passes"] and strong["quasi_static"][0]["margin"] > 1.2
    from rotorsim.rrlog import read_series
    torque = read_series(log, "runs/run1/drive/torque")
    assert torque.values[0] == pytest.approx(4.5) and len(torque.values) > 1000


@pytest.mark.parametrize("extra, message", [
    (["--to", "100"], "--to: with --drive the speed comes from the torque balance"),
    (["--excitation", "backward"], "a torque-driven run takes an unbalance"),
    (["--capture-band", "150"], "--capture-band must be between 0 and 100"),
])
def test_runup_drive_usage_errors(capsys, extra, message):
    assert main(["runup", ROTOR, "--drive", WEAK, "--duration", "1", "--no-log", *extra]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0]


@pytest.mark.parametrize("drive, verdict", [
    ('stall_torque = 4.5\nno_load_speed = 120.0', "never"),          # its own top speed is below the critical
    ('stall_torque = 7.0\nno_load_speed = 300.0\nload_torque = 2.4', "captured"),   # a load hides no capture
    ('stall_torque = 30.0\nno_load_speed = 155.0', "settled"),       # passes, then settles at its own top speed
])
def test_verdicts_of_drives_that_stop_on_their_own(tmp_path, capsys, drive, verdict):
    """The review's cases: a drive that cannot reach the critical, one captured against a load, one that passes and
    settles at its own top speed (no false capture at a higher critical)."""
    path = tmp_path / "m.drive.toml"
    path.write_text(f'[drive]\ntype = "dc"\n{drive}\ninertia = 0.2\n')
    assert main(["runup", ROTOR, "--drive", str(path), "--duration", "40", "--amplitude", "0.01", "--dt", "4e-4",
                 "--no-log", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)["drive"]
    (predicted,) = doc["quasi_static"]
    if verdict == "never":
        assert not doc["captured"] and not doc["crossings"] and predicted["free_speed"] < predicted["critical"]
    elif verdict == "captured":
        assert doc["captured"] and doc["settled_at"] is None
        assert predicted["held_at"] == pytest.approx(doc["final_speed"], rel=2e-3)
    else:
        assert not doc["captured"] and doc["time_to_pass"] > 0 and predicted["passes"]
        assert doc["settled_at"] == pytest.approx(doc["free_speed"], rel=5e-3)


def test_runup_drive_from_above_the_critical(capsys):
    """A run that starts above a critical speed judges no crossing of it."""
    assert main(["runup", ROTOR, "--drive", STRONG, "--from", "150", "--duration", "2", "--amplitude", "0.01",
                 "--dt", "4e-4", "--no-log", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)["drive"]
    assert doc["crossings"] == [] and doc["quasi_static"] == [] and not doc["captured"]


def test_runup_drive_engines_on_bearings(capsys):
    """Only the numpy engine steps a torque-driven rotor on bearings: by default it does (a note says why); the FMU
    engines, asked for, say so."""
    assert main(["runup", "verification/cases/two-disc-anisotropic.toml", "--drive", WEAK, "--duration", "0.01",
                 "--no-log", "--json"]) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["engine"] == "python" and "runs on the python engine" in captured.err
    for engine in ("fmu", "cosim"):
        assert main(["runup", "verification/cases/two-disc-anisotropic.toml", "--drive", WEAK, "--duration", "0.01",
                     "--no-log", "--engine", engine]) == 2
        err = capsys.readouterr().err.strip()
        assert f"--engine {engine}: the torque-driven FMU takes a rotor without bearings" in err and "\n" not in err


def test_runup_drive_that_cannot_start(tmp_path, capsys):
    path = tmp_path / "stuck.drive.toml"
    path.write_text('[drive]\ntype = "dc"\nstall_torque = 1.0\nno_load_speed = 300.0\nload_torque = 2.0\n')
    assert main(["runup", ROTOR, "--drive", str(path), "--duration", "1", "--no-log"]) == 2
    err = capsys.readouterr().err.strip()
    assert str(path) in err and "can never start" in err and "\n" not in err
