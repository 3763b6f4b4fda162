"""The drive FMU (rotorsim.cosim.motor_fmu, c/motor_model.c): its torque against rotorsim.drive.curves, each curve
type with load, drag and a supply ramp; its variables; bad parameters refused; the CLI command.

The reference is the library's own curve (rotorsim.drive.curves: closed forms, and scipy's PCHIP for a table), which
the C model must reproduce to rounding: the FMU is the same drive for a co-simulation."""
import ctypes
import json
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave, defaultCallbacks, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
from fmpy.logging import addLoggerProxy

from rotorsim.cli import main
from rotorsim.cosim.motor_fmu import build_motor_fmu
from rotorsim.drive.curves import DCMotor, Drive, InductionMotor, TableCurve

DRIVES = {
    "dc": Drive(DCMotor(4.5, 300.0), load_torque=0.2, drag=1e-3, ramp=2.0, start_supply=0.3),
    "induction": Drive(InductionMotor(20.0, 300.0, 0.15), drag=1e-3, ramp=1.0, start_supply=0.1),
    "table": Drive(TableCurve((0.0, 100.0, 200.0, 300.0), (12.0, 11.0, 8.0, 2.0)), load_torque=0.5, ramp=0.5),
}


def _slave(path):
    """The FMU, instantiated with this test's own logger: fmpy's logging proxy keeps one global logger, which an
    earlier test's freed instance may have left dangling (the rotor's slave sets its own the same way)."""
    md = read_model_description(path)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName="motor")
    fmu.messages = []
    fmu.logger = fmi2CallbackLoggerTYPE(lambda env, name, status, category, message: fmu.messages.append(message))
    fmu.callbacks = fmi2CallbackFunctions(logger=fmu.logger, allocateMemory=defaultCallbacks.allocateMemory,
                                          freeMemory=defaultCallbacks.freeMemory)
    addLoggerProxy(ctypes.byref(fmu.callbacks))
    fmu.instantiate(callbacks=fmu.callbacks)
    return fmu, {v.name: v.valueReference for v in md.modelVariables}


@pytest.mark.parametrize("kind", DRIVES)
def test_torque_is_the_drives_curve(tmp_path, kind):
    drive = DRIVES[kind]
    fmu, vr = _slave(build_motor_fmu(tmp_path / f"{kind}.fmu", drive))
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    t, worst = 0.0, 0.0
    for k, w in enumerate(np.linspace(0.0, 360.0, 73)):      # beyond a table's end: its end value held
        fmu.setReal([vr["speed"]], [w])
        torque, motor, supply = fmu.getReal([vr["torque"], vr["motor_torque"], vr["supply"]])
        net, _ = drive.net_torque(w, t)
        assert supply == pytest.approx(drive.supply(t), abs=1e-15)
        assert motor == pytest.approx(drive.motor_torque(w, t), rel=1e-14, abs=1e-13)
        worst = max(worst, abs(torque - net))
        fmu.doStep(t, 0.05)
        t = (k + 1) * 0.05
    fmu.terminate()
    fmu.freeInstance()
    assert worst < 1e-13


def test_ramp_counts_from_the_experiments_start(tmp_path):
    """An experiment starting at t = 5 s: the supply ramp starts there (as the torque-driven rotor FMU's does)."""
    drive = DRIVES["dc"]
    fmu, vr = _slave(build_motor_fmu(tmp_path / "dc.fmu", drive))
    fmu.setupExperiment(startTime=5.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    assert fmu.getReal([vr["supply"]])[0] == pytest.approx(drive.supply(0.0), abs=1e-15)
    fmu.doStep(5.0, 1.0)
    assert fmu.getReal([vr["supply"]])[0] == pytest.approx(drive.supply(1.0), abs=1e-15)
    fmu.terminate()
    fmu.freeInstance()


def test_variables_per_type(tmp_path):
    for kind, own in (("dc", {"stall_torque", "no_load_speed"}), ("table", set()),
                      ("induction", {"breakdown_torque", "synchronous_speed", "breakdown_slip"})):
        path = build_motor_fmu(tmp_path / f"{kind}.fmu", DRIVES[kind])
        root = ET.fromstring(zipfile.ZipFile(path).read("modelDescription.xml"))
        names = {v.get("name"): v.get("causality") for v in root.iter("ScalarVariable")}
        assert names.pop("speed") == "input" and {names.pop(k) for k in ("torque", "motor_torque", "supply")} == \
            {"output"}
        assert set(names) == {"load_torque", "drag", "ramp", "start_supply"} | own
        assert set(names.values()) == {"parameter"}


def test_bad_parameter_refused_at_initialization(tmp_path):
    fmu, vr = _slave(build_motor_fmu(tmp_path / "dc.fmu", DRIVES["dc"]))
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.setReal([vr["start_supply"]], [1.5])
    with pytest.raises(Exception, match="(?i)error"):
        fmu.exitInitializationMode()
    assert any(b"start_supply <= 1" in m and b"1.5" in m for m in fmu.messages)
    fmu.freeInstance()


def test_motor_fmu_command(tmp_path, capsys):
    out = tmp_path / "weak.fmu"
    assert main(["motor-fmu", "verification/cases/sommerfeld-weak.drive.toml", "-o", str(out), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["type"] == "dc" and out.exists() and doc["fmu"] == str(out)
    assert main(["motor-fmu", "verification/cases/sommerfeld-weak.drive.toml", "-o", str(tmp_path / "m.zip")]) == 2
    assert "choose a .fmu file" in capsys.readouterr().err
