"""The torque-driven rotor FMU (rotorsim.fmu.drive_fmu, c/model_drive.c) against the numpy engine.

Reference: rotorsim.drive.engine.DrivenEngine, whose scheme (rotorsim.drive.stepper) the C step implements
operation for operation on the same internal steps: the runs agree to roundoff, checked at 1e-9 relative
(speed, angle, z at the observed nodes, and the spin acceleration, motor torque and unbalance torque).
"""
import json
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu

from rotorsim.assembly import assemble
from rotorsim.campbell import critical_speeds
from rotorsim.cli import main
from rotorsim.drive.curves import DCMotor, Drive, InductionMotor, TableCurve
from rotorsim.drive.engine import DrivenEngine, DrivenRequest
from rotorsim.drive.files import load_drive
from rotorsim.drive.passage import passages
from rotorsim.excitation import BackwardForce, Unbalance
from rotorsim.fmu import FMUCallError, FMUInputError, build_fmu
from rotorsim.fmu import variables as v
from rotorsim.fmu.drive_fmu import HEADER, DriveParameters, unpack_drive
from rotorsim.fmu.master import FMUEngine
from rotorsim.fmu.parameters import FMUParameters
from rotorsim.fmu.slave import RotorSlave
from rotorsim.io import load_rotor
from rotorsim.model import Damping, Disc, Material, Rotor, Section, Support
from rotorsim.polar_inertia import polar_inertia

ROTOR, STRONG = "verification/cases/sommerfeld-rotor.toml", "verification/cases/sommerfeld-strong.drive.toml"
TOL = 1e-9


def stepped() -> Rotor:
    """A rotor whose disc tilts (off mid-span, on a spring support): gyroscopic terms and the tilts' spin share."""
    steel = Material(2.1e11, 7850.0)
    return Rotor("stepped", (Section(0.3, 3, steel, diameter=0.03), Section(0.4, 4, steel, diameter=0.04)),
                 (Support(0.0), Support(0.7, "spring", k=2e6, c=50.0)),
                 discs=(Disc(0.2, 5.0, 0.02, 0.035),), damping=Damping(beta=2e-5))


def gaps(fmu, ref) -> dict[str, float]:
    """The largest difference of each series, relative to its largest value."""
    def rel(a, b):
        return float(np.abs(a - b).max() / max(np.abs(b).max(), 1e-300))
    return {"speed": rel(fmu.run.speed, ref.run.speed), "angle": rel(fmu.run.angle, ref.run.angle),
            "z": rel(fmu.run.z, ref.run.z), "accel": rel(fmu.accel, ref.accel),
            "motor_torque": rel(fmu.motor_torque, ref.motor_torque),
            "unbalance_torque": rel(fmu.unbalance_torque, ref.unbalance_torque), "supply": rel(fmu.supply, ref.supply)}


def both(driven: DrivenRequest):
    with FMUEngine() as engine:
        fmu = engine.run_driven(driven)
    return fmu, DrivenEngine().run(driven)


@pytest.mark.parametrize("buffer", [1, 7])
def test_the_output_buffer_carries_the_same_samples(buffer):
    """A torque-driven FMU with an output buffer (its rows end with speed, spin acceleration, motor and unbalance
    torque) gives every sample of the unbuffered FMU bit for bit, with a snapshot and a sample grid whose last
    step is short; the engine's default FMU has one."""
    model = assemble(stepped())
    drive = Drive(DCMotor(2.0, 900.0), ramp=0.05)
    driven = DrivenRequest.of(model, drive, [Unbalance(0.2, 1e-3)], duration=0.1037, dt=2e-4, sample_every=3,
                              snapshots=2)
    with FMUEngine(buffer=0) as plain, FMUEngine(buffer=buffer) as buffered, FMUEngine() as default:
        a, b = plain.run_driven(driven), buffered.run_driven(driven)
        assert default._slave(driven.request, driven).buffer > 1
    for name in ("speed", "angle", "z", "shapes"):
        assert np.array_equal(getattr(a.run, name), getattr(b.run, name)), name
    for name in ("accel", "motor_torque", "unbalance_torque"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert len(a.run.t) == len(driven.request.sample_times())


def test_through_the_critical_speed_as_the_numpy_engine():
    """The strong DC motor of docs/torque-drive.md takes sommerfeld-rotor.toml through its first critical speed
    (from 115 rad/s, 6 s at 0.4 ms): the FMU's run is the numpy engine's, and so is the verdict."""
    model = assemble(load_rotor(ROTOR))
    driven = DrivenRequest.of(model, load_drive(STRONG), [Unbalance(0.5, 0.01)], duration=6.0, dt=4e-4, start=115.0)
    fmu, ref = both(driven)
    assert max(gaps(fmu, ref).values()) < TOL, gaps(fmu, ref)
    assert len(fmu.balance_t) == 0 and fmu.inertia == ref.inertia
    critical = critical_speeds(model, 2).forward[:1]
    verdicts = [passages(r.run.t, r.run.speed, r.motor_torque, r.unbalance_torque, r.supply, critical)
                for r in (fmu, ref)]
    assert verdicts[0].time_to_pass is not None and not verdicts[0].captured
    assert verdicts[0].time_to_pass == pytest.approx(verdicts[1].time_to_pass, rel=1e-9)


@pytest.mark.parametrize("curve", [InductionMotor(breakdown_torque=3.0, synchronous_speed=900.0, breakdown_slip=0.2),
                                   TableCurve((0.0, 200.0, 500.0, 900.0), (2.0, 1.8, 1.2, 0.3))],
                         ids=["induction", "table"])
def test_tilting_disc_with_gravity_load_drag_and_a_ramp(curve):
    """A disc that tilts (gyroscopic and Omega' terms, the tilts' share of the spin), gravity (the unbalance's
    weight torque), load, drag, a supply ramp ending inside the run, a start speed, a sample every 5 steps."""
    model = assemble(stepped())
    drive = Drive(curve, load_torque=0.05, drag=2e-4, inertia=0.01, ramp=0.1, start_supply=0.3)
    driven = DrivenRequest.of(model, drive, [Unbalance(0.2, 2e-4, 0.7)], duration=0.3, dt=4e-5, start=20.0,
                              sample_every=5, gravity=9.81)
    fmu, ref = both(driven)
    assert max(gaps(fmu, ref).values()) < TOL, gaps(fmu, ref)
    assert ref.run.speed[-1] > 1.4 * ref.run.speed[0]


def test_the_torque_input_adds_to_the_net_torque(tmp_path):
    """An external torque of 0.02 N m through the input is a load torque 0.02 N m lighter (numpy engine)."""
    model = assemble(stepped())
    unbalance = [Unbalance(0.2, 2e-4, 0.7)]
    path = build_fmu(model, tmp_path / "d.fmu", unbalance, internal_step=4e-5, drive=Drive(DCMotor(2.0, 900.0)))
    lighter = DrivenRequest.of(model, Drive(DCMotor(2.0, 900.0), load_torque=0.03), unbalance, duration=0.04,
                               dt=4e-5)
    ref = DrivenEngine().run(lighter)
    with RotorSlave(path) as slave, slave.checked():
        f = slave.fmu
        f.setReal([v.LOAD_TORQUE], [0.05])
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        f.setReal([v.TORQUE], [0.02])
        f.exitInitializationMode()
        speed = [f.getReal([v.SPEED])[0]]
        for k in range(len(ref.run.t) - 1):
            f.doStep(float(ref.run.t[k]), float(ref.run.t[k + 1] - ref.run.t[k]))
            speed.append(f.getReal([v.SPEED])[0])
    assert np.abs(np.array(speed) - ref.run.speed).max() < TOL * ref.run.speed.max()


def test_model_description_and_resource(tmp_path):
    """speed and angle are outputs, torque an input; the drive's outputs and parameters are there with the start
    values of resources/drive.bin; fmpy's validator finds nothing; without a drive the FMU has no drive.bin and
    its speed is an input."""
    model = assemble(load_rotor(ROTOR))
    drive = load_drive(STRONG)
    path = build_fmu(model, tmp_path / "driven.fmu", [Unbalance(0.5, 0.01)], drive=drive, start_speed=15.0)
    assert validate_fmu(str(path)) == []
    md = read_model_description(str(path))
    by_name = {var.name: var for var in md.modelVariables}
    assert (by_name["speed"].causality, by_name["angle"].causality) == ("output", "output")
    assert (by_name["torque"].causality, by_name["torque"].unit, by_name["torque"].start) == ("input", "N.m", "0.0")
    for name in ("motor_torque", "unbalance_torque", "spin_acceleration"):
        assert by_name[name].causality == "output" and by_name[name].valueReference == getattr(v, name.upper())
    data = unpack_drive(zipfile.ZipFile(path).read("resources/drive.bin"))
    assert data["curve"] == "dc" and data["guid"] == md.guid
    expected = DriveParameters.of(drive, polar_inertia(model.rotor) + 0.2, 15.0).values()
    assert data["defaults"] == expected
    for name, value in expected.items():
        assert float(by_name[name].start) == value and by_name[name].causality == "parameter", name
    assert by_name["drive_curve"].start == "1"
    plain = build_fmu(model, tmp_path / "plain.fmu", [Unbalance(0.5, 0.01)])
    assert "resources/drive.bin" not in zipfile.ZipFile(plain).namelist()
    names = {var.name: var.causality for var in read_model_description(str(plain)).modelVariables}
    assert names["speed"] == "input" and "torque" not in names and "start_speed" not in names


def test_the_spin_state_is_saved_restored_and_serialized(tmp_path):
    """fmi2GetFMUstate/SetFMUstate and (de)serialization carry speed, angle and spin acceleration: the steps
    after a restored state are those after the saved one, bit for bit, also in a second instance."""
    model = assemble(stepped())
    path = build_fmu(model, tmp_path / "d.fmu", [Unbalance(0.2, 2e-4)], internal_step=4e-5,
                     drive=Drive(DCMotor(2.0, 900.0), ramp=0.01, start_supply=0.5), gravity=9.81)
    vrs = [v.SPEED, v.ANGLE, v.SPIN_ACCELERATION, v.UNBALANCE_TORQUE, v.OUTPUTS]

    def steps(f, t0, n):
        out = []
        for k in range(n):
            f.doStep(t0 + k * 4e-4, 4e-4)
            out.append(f.getReal(vrs))
        return np.array(out)

    with RotorSlave(path) as slave, slave.checked():
        f = slave.fmu
        slave.initialize(0.0, None)
        steps(f, 0.0, 10)
        state = f.getFMUstate()
        blob = f.serializeFMUstate(state)
        after = steps(f, 4e-3, 10)
        f.setFMUstate(state)
        assert np.array_equal(steps(f, 4e-3, 10), after)
        f.freeFMUstate(state)
    with RotorSlave(path) as other, other.checked():
        f = other.fmu
        other.initialize(0.0, None)
        state = f.deSerializeFMUstate(blob)
        f.setFMUstate(state)
        assert np.array_equal(steps(f, 4e-3, 10), after)
        assert after[-1, 0] > after[0, 0] > 0


def test_refusals(tmp_path):
    """A rotor on bearings, a force other than an unbalance: refused at export with one line.
    The FMU refuses a speed or backward force set on it, a torque derivative and a drive file of another version."""
    model = assemble(stepped())
    drive = Drive(DCMotor(2.0, 900.0))
    bearings = assemble(load_rotor("verification/cases/two-disc-anisotropic.toml"))
    with pytest.raises(FMUInputError, match="without bearings"):
        build_fmu(bearings, tmp_path / "b.fmu", [Unbalance(bearings.rotor.discs[0].at, 1e-4)], drive=drive)
    with pytest.raises(FMUInputError, match="unbalance only.*BackwardForce"):
        build_fmu(model, tmp_path / "b.fmu", [BackwardForce(0.2, 1.0)], drive=drive)
    with FMUEngine() as engine, pytest.raises(FMUInputError, match="without bearings"):
        engine.run_driven(DrivenRequest.of(bearings, drive, [], duration=0.01, dt=1e-4))
    path = build_fmu(model, tmp_path / "d.fmu", [Unbalance(0.2, 1e-4)], drive=drive)
    with RotorSlave(path) as slave:
        f = slave.fmu
        for vr, value, message in ((v.SPEED, 10.0, "speed .* is an output"),
                                   (v.BACKWARD_AMPLITUDE, 1.0, "backward_amplitude = 0 .* unbalance only"),
                                   (v.INERTIA, 0.0, "Expected inertia > 0"),
                                   (v.START_SUPPLY, 1.5, "start_supply <= 1")):
            with pytest.raises(FMUCallError, match=message), slave.checked():
                f.setReal([vr], [value])
            slave.reset()                               # out of the error state
        with pytest.raises(FMUCallError, match="held over a communication step"), slave.checked():
            f.setRealInputDerivatives([v.TORQUE], [1], [1.0])
        slave.reset()
        with pytest.raises(FMUCallError, match="drive_curve = 1 but was 2"), slave.checked():
            f.setInteger([v.DRIVE_CURVE], [2])
    unzipped = tmp_path / "unzipped"
    with zipfile.ZipFile(path) as zf:
        zf.extractall(unzipped)
    drive_bin = unzipped / "resources" / "drive.bin"
    data = bytearray(drive_bin.read_bytes())
    data[8:12] = (2).to_bytes(4, "little")
    drive_bin.write_bytes(bytes(data))
    bad = tmp_path / "bad.fmu"
    with zipfile.ZipFile(bad, "w") as zf:
        for file in unzipped.rglob("*"):
            if file.is_file():
                zf.write(file, file.relative_to(unzipped).as_posix())
    with pytest.raises(FMUCallError, match="Expected drive format version 1 but was 2"):
        RotorSlave(bad)
    assert HEADER.size == 144


def test_parameters_of_a_request_are_the_engine_runs():
    """The FMU's unbalance, damping and step come from the request as for a prescribed run."""
    model = assemble(stepped())
    driven = DrivenRequest.of(model, Drive(DCMotor(2.0, 900.0)), [Unbalance(0.2, 2e-4, 0.7)], duration=0.01,
                              dt=4e-5)
    params = FMUParameters.of(driven.request)
    assert (params.unbalance_me, params.unbalance_phase, params.internal_step) == (2e-4, 0.7, 4e-5)


def test_runup_engine_fmu_gives_the_python_verdict(tmp_path, capsys):
    """``runup --drive --engine fmu --json``: the verdict, crossings and final speed of ``--engine python``; the
    energy balance is the python engine's only (null from the FMU).  ``rotorsim fmu --drive`` writes the FMU."""
    args = ["runup", ROTOR, "--drive", STRONG, "--duration", "6", "--from", "115", "--amplitude", "0.01", "--dt",
            "4e-4", "--json", "--no-log"]
    docs = {}
    for engine in ("python", "fmu"):
        assert main([*args, "--engine", engine]) == 0
        docs[engine] = json.loads(capsys.readouterr().out)
    py, fmu = docs["python"], docs["fmu"]
    assert (py["engine"], fmu["engine"]) == ("python", "fmu")
    assert py["drive"].keys() == fmu["drive"].keys()
    assert fmu["drive"]["energy_balance_error"] is None and py["drive"]["energy_balance_error"] < 1e-3
    for key in ("captured", "captured_near"):
        assert fmu["drive"][key] == py["drive"][key]
    for key in ("time_to_pass", "final_speed", "top_speed", "final_torque"):
        assert fmu["drive"][key] == pytest.approx(py["drive"][key], rel=1e-9), key
    assert fmu["drive"]["time_to_pass"] is not None
    assert fmu["peak_amplitude"] == pytest.approx(py["peak_amplitude"], rel=1e-9)
    out = tmp_path / "s.fmu"
    assert main(["fmu", ROTOR, "-o", str(out), "--drive", STRONG, "--from", "10", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["drive"]["type"] == "dc" and doc["drive"]["start_speed"] == 10.0
    names = {var.name: var for var in read_model_description(str(out)).modelVariables}
    assert names["speed"].causality == "output" and names["start_speed"].start == "10.0"
    assert main(["fmu", ROTOR, "-o", str(out), "--drive", STRONG, "--port", "0.25", "--buffer", "4", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    names = {var.name for var in read_model_description(str(out)).modelVariables}
    assert doc["ports_at"] == [0.25] and {"port1_fx", "port1_x", "buffer3_speed", "buffer3_unbalance_torque"} <= names
    assert main(["fmu", ROTOR, "-o", str(out), "--drive", STRONG, "--excitation", "backward"]) == 2
    assert "takes an unbalance" in capsys.readouterr().err
