"""The magnetic-bearing controller FMU (rotorsim.cosim.amb_fmu, c/amb_model.c, `rotorsim amb-fmu`).

References: fmpy's modelDescription validation (the FMI 2.0 schema and its
rules), and the controller law itself, fx = -(kp - ks) x - kd vx (docs/cosim.md),
evaluated here in numpy for random inputs and gains.
"""
import shutil
import struct
import subprocess
import sys
import zipfile
import zlib

import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu

from rotorsim.cosim.amb_fmu import amb_library, build_amb_fmu
from rotorsim.model import RotorInputError


@pytest.fixture(scope="module")
def binary():
    return amb_library()


def _slave(path, tmp_path):
    md = read_model_description(str(path))
    folder = extract(str(path), str(tmp_path / "x"))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=folder, modelIdentifier=md.coSimulation.modelIdentifier,
                      instanceName="amb")
    slave.instantiate()
    return slave, {v.name: v.valueReference for v in md.modelVariables}, folder


def test_amb_fmu_validates(tmp_path, binary):
    """fmpy finds no problem in the controller's modelDescription; outputs declare their inputs
    as dependencies (fx on x, vx; fy on y, vy)."""
    path = build_amb_fmu(tmp_path / "amb.fmu", kp=3e6, kd=300.0, ks=1e6, binary=binary)
    assert validate_fmu(str(path)) == []
    md = read_model_description(str(path))
    deps = {u.variable.name: sorted(d.name for d in u.dependencies) for u in md.outputs}
    assert deps == {"fx": ["vx", "x"], "fy": ["vy", "y"]}


def test_amb_fmu_applies_the_pd_law(tmp_path, binary):
    """For random inputs over 20 steps, fx and fy equal -(kp - ks) (x + lead vx) - kd vx (numpy), with the
    default gains (lead 0) and with gains and a lead overridden before initialization; a saved FMU state
    restores the inputs."""
    path = build_amb_fmu(tmp_path / "amb.fmu", kp=3e6, kd=300.0, ks=1e6, binary=binary)
    rng = np.random.default_rng(13)
    for gains in (None, (5e5, 40.0, 2e5, 3e-5)):
        slave, vr, _ = _slave(path, tmp_path)
        kp, kd, ks, lead = gains or (3e6, 300.0, 1e6, 0.0)
        slave.setupExperiment(startTime=0.0)
        if gains:
            slave.setReal([vr["kp"], vr["kd"], vr["ks"], vr["lead"]], list(gains))
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        t = 0.0
        for _ in range(20):
            u = rng.normal(size=4) * [1e-4, 1e-4, 1e-2, 1e-2]
            slave.setReal([vr["x"], vr["y"], vr["vx"], vr["vy"]], list(u))
            fx, fy = slave.getReal([vr["fx"], vr["fy"]])
            expected = -(kp - ks) * (u[:2] + lead * u[2:]) - kd * u[2:]
            assert np.allclose([fx, fy], expected, rtol=1e-15, atol=0)
            slave.doStep(t, 1e-4)
            t += 1e-4
        state = slave.getFMUstate()
        slave.setReal([vr["x"]], [1.0])
        slave.setFMUstate(state)
        assert slave.getReal([vr["x"]])[0] == u[0]
        slave.freeFMUstate(state)
        slave.terminate()
        slave.freeInstance()


def test_amb_fmu_rejects_bad_gains(tmp_path, binary):
    """Gains an amb support rejects (kp <= ks) are input errors, and nothing is written."""
    with pytest.raises(RotorInputError, match="kp must be > ks"):
        build_amb_fmu(tmp_path / "bad.fmu", kp=1e5, kd=1.0, ks=2e5, binary=binary)
    assert not (tmp_path / "bad.fmu").exists()


def test_amb_fmu_command(tmp_path):
    """`rotorsim amb-fmu` writes the FMU (its resource holds the gains given); bad gains end in one
    line on stderr with exit status 2 and no file."""
    out = tmp_path / "amb.fmu"
    cmd = [sys.executable, "-m", "rotorsim.cli", "amb-fmu", "--kp", "2e5", "--kd", "50", "-o", str(out)]
    done = subprocess.run(cmd, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    folder = extract(str(out), str(tmp_path / "x"))
    assert "kp 200000.0\nkd 50.0\nks 0.0" in open(f"{folder}/resources/amb.txt").read()
    bad = subprocess.run(cmd[:-2] + ["--ks", "3e5", "-o", str(tmp_path / "b.fmu")], capture_output=True, text=True)
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "kp must be > ks" in bad.stderr
    assert not (tmp_path / "b.fmu").exists()
    shutil.rmtree(folder)


#: Run in a child process: the host sets its locale from the environment, as libcosim's and most C
#: hosts' main() do (setlocale(LC_ALL, "")), then instantiates the FMU; prints what it read as JSON.
LOCALE_HOST = r"""
import ctypes, json, locale, sys
from rotorsim.fmu.errors import FMUCallError
from rotorsim.fmu.slave import RotorSlave

libc = ctypes.CDLL(None)
libc.setlocale.restype = ctypes.c_char_p
libc.strtod.restype = ctypes.c_double
if libc.setlocale(locale.LC_ALL, b"") is None:
    sys.exit("setlocale(LC_ALL, \"\") failed")
out = {"locale": libc.setlocale(locale.LC_NUMERIC, None).decode(),
       "strtod('0.5')": libc.strtod(b"0.5", None)}          # what fscanf("%lf") reads of 0.5 here
try:
    with RotorSlave(sys.argv[1], "amb") as slave:
        vr = slave.vrs
        slave.fmu.setupExperiment(startTime=0.0)
        slave.fmu.enterInitializationMode()
        slave.fmu.exitInitializationMode()
        slave.fmu.setReal([vr["x"], vr["vx"]], [1.25e-4, -3.5e-3])
        out |= dict(zip(["kp", "kd", "ks", "fx"], slave.fmu.getReal([vr["kp"], vr["kd"], vr["ks"], vr["fx"]])))
except FMUCallError as e:
    out["error"] = str(e)
print(json.dumps(out))
"""
def _host_under(locale_name: str, fmu) -> dict:
    import json
    import os

    env = os.environ | {"LC_ALL": locale_name}
    done = subprocess.run([sys.executable, "-c", LOCALE_HOST, str(fmu)], capture_output=True, text=True, env=env)
    assert done.returncode == 0, f"{locale_name}: {done.stderr}"
    return json.loads(done.stdout)


def test_amb_fmu_reads_its_resource_under_a_decimal_comma_locale(tmp_path, binary, decimal_comma_locale):
    """A host whose locale writes 1.5 as "1,5" (LC_ALL=de_DE.UTF-8, setlocale(LC_ALL, "")) instantiates
    the controller: kp, kd and ks equal the exported gains bit for bit and fx the PD law (numpy), as in
    the C locale.  Control: in that host the C library's strtod reads "0.5" as 0 (so "%lf" would stop at
    the '.', as the FMU's fscanf did before); a resource written with a ',' is refused in both locales."""
    gains = {"kp": 2718281.828459045, "kd": 314.1592653589793, "ks": 1.4142135623730951e5}
    path = build_amb_fmu(tmp_path / "amb.fmu", **gains, binary=binary)
    comma = decimal_comma_locale
    got, plain = _host_under(comma, path), _host_under("C", path)
    assert got["locale"] == comma, got
    assert got["strtod('0.5')"] == 0.0 and plain["strtod('0.5')"] == 0.5, (got, plain)
    expected = -(gains["kp"] - gains["ks"]) * 1.25e-4 - gains["kd"] * -3.5e-3
    for run in (got, plain):
        assert "error" not in run, run
        assert {k: run[k] for k in gains} == gains
        assert np.isclose(run["fx"], expected, rtol=1e-15, atol=0)
    text = zipfile.ZipFile(path).read("resources/amb.txt").decode()
    bad = tmp_path / "comma.fmu"
    with zipfile.ZipFile(path) as src, zipfile.ZipFile(bad, "w") as dst:
        for item in src.namelist():
            data = text.replace("kd 314.", "kd 314,").encode() if item == "resources/amb.txt" else src.read(item)
            dst.writestr(item, data)
    for name in (comma, "C"):
        assert "kd: expected a number like 1.5e6, got '314,1592653589793'" in _host_under(name, bad)["error"]


def _guid_of_files(path) -> tuple[str, str]:
    """The FMU's guid (without the rotor's braces), and content_guid of its files with that guid blanked
    (the definition, recomputed; the rotor's resource with its CRC-32 recomputed)."""
    from rotorsim.fmu.export import BLANK_GUID, content_guid

    guid = read_model_description(str(path)).guid.strip("{}")
    with zipfile.ZipFile(path) as zf:
        files = {name: zf.read(name).replace(guid.encode(), BLANK_GUID.encode()) for name in zf.namelist()}
    if "resources/rotor.bin" in files:
        data = files["resources/rotor.bin"][:-4]
        files["resources/rotor.bin"] = data + struct.pack("<I", zlib.crc32(data))
    return guid, content_guid(files)


def test_distinct_fmus_get_distinct_guids(tmp_path, binary):
    """Two controllers with equal gains but different names (amb1, amb2: their model identifiers and
    binaries' names differ) get different GUIDs, as do different gains; the same FMU written twice gets the
    same GUID; each GUID is the hash of the FMU's files with the GUID blanked.  The rotor FMU likewise."""
    from rotorsim.assembly import assemble
    from rotorsim.excitation import Unbalance
    from rotorsim.fmu import build_fmu
    from rotorsim.io import load_rotor

    (tmp_path / "again").mkdir()
    amb = {name: build_amb_fmu(tmp_path / name, kp=3e6, kd=300.0, ks=1e6, binary=binary)
           for name in ("amb1.fmu", "amb2.fmu", "again/amb1.fmu")}
    amb["other gains"] = build_amb_fmu(tmp_path / "amb3.fmu", kp=3e6, kd=301.0, ks=1e6, binary=binary)
    model = assemble(load_rotor("verification/cases/ganguly2016-ex2-m12.toml"))
    rotor = {name: build_fmu(model, tmp_path / name, [Unbalance(at=0.2, me=1e-4)])
             for name in ("a.fmu", "b.fmu", "again/a.fmu")}
    for fmus, first, copy in ((amb, "amb1.fmu", "again/amb1.fmu"), (rotor, "a.fmu", "again/a.fmu")):
        guids = {name: _guid_of_files(path) for name, path in fmus.items()}
        assert all(guid == recomputed for guid, recomputed in guids.values()), guids
        assert guids[first] == guids[copy]
        assert len({guid for name, (guid, _) in guids.items() if name != copy}) == len(fmus) - 1, guids


def test_amb_fmu_declares_initial_unknowns_and_minima(tmp_path, binary):
    """FMI 2.0 section 2.2.8: the initial values of fx and fy depend on the inputs and on the parameters
    with initial = "exact" (kp, kd, ks, lead, sample_period, lowpass); the parameters declare min = 0, and
    sample_period and lowpass their units s and Hz (Hz = s^-1 in UnitDefinitions)."""
    path = build_amb_fmu(tmp_path / "amb.fmu", kp=3e6, kd=300.0, ks=1e6, binary=binary)
    md = read_model_description(str(path))
    deps = {u.variable.name: sorted(d.name for d in u.dependencies) for u in md.initialUnknowns}
    params = ["kd", "kp", "ks", "lead", "lowpass", "sample_period"]
    assert deps == {"fx": sorted(params + ["vx", "x"]), "fy": sorted(params + ["vy", "y"])}
    assert {v.name: v.min for v in md.modelVariables if v.causality == "parameter"} == dict.fromkeys(params, "0")
    assert {v.name: v.unit for v in md.modelVariables if v.name in ("sample_period", "lowpass")} == {
        "sample_period": "s", "lowpass": "Hz"}
    hz = next(u for u in md.unitDefinitions if u.name == "Hz")
    assert (hz.baseUnit.s, hz.baseUnit.kg, hz.baseUnit.m) == (-1, 0, 0)
    assert validate_fmu(str(path)) == []


def test_amb_fmu_refuses_kp_not_above_ks(tmp_path, binary):
    """kp > ks (the bearing's stiffness kp - ks, rotorsim.model.Support's rule) is checked at
    fmi2ExitInitializationMode, whatever order kp and ks were set in: kp = 5e5 below the default ks = 1e6
    is refused there, and accepted once ks = 2e5 follows; a ks above kp is refused.  fmpy's simulate_fmu,
    which sets one start value a call, then runs with the new gains (fx = -(kp - ks) x, numpy)."""
    from fmpy import simulate_fmu

    from rotorsim.fmu.errors import FMUCallError
    from rotorsim.fmu.slave import RotorSlave

    path = build_amb_fmu(tmp_path / "amb.fmu", kp=3e6, kd=300.0, ks=1e6, binary=binary)
    for sets, refused in (([("kp", 5e5)], "kp = 500000, ks = 1000000"), ([("kp", 5e5), ("ks", 2e5)], None),
                          ([("ks", 4e6)], "kp = 3000000, ks = 4000000")):
        with RotorSlave(path, "amb") as slave:
            for name, value in sets:
                with slave.checked():
                    slave.fmu.setReal([slave.vrs[name]], [value])
            slave.fmu.setupExperiment(startTime=0.0)
            slave.fmu.enterInitializationMode()
            if refused is None:
                slave.fmu.exitInitializationMode()
                continue
            with pytest.raises(FMUCallError, match=f"Expected kp > ks .* but {refused}"), slave.checked():
                slave.fmu.exitInitializationMode()
    run = simulate_fmu(str(path), stop_time=1e-3, output_interval=1e-3, start_values={"kp": 5e5, "ks": 2e5, "x": 1e-4},
                       output=["fx"])
    assert np.allclose(run["fx"], -(5e5 - 2e5) * 1e-4, rtol=1e-15, atol=0)
