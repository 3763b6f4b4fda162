"""The SSP system and the libcosim engine (rotorsim.cosim.system, .ssp, .engine).

References: the SSP 1.0 structure (the package's SystemStructure.ssd read back
with the standard's namespaces: components, connectors, connections); libcosim
itself loading the package; the exact steady unbalance response of the rotor on
the AMBs' equivalent spring-damper supports in the frequency domain
(rotorsim.response, checked against a real-coordinate model in test_response.py; docs/cosim.md); and the order of
convergence in the communication step H (the coupling delay is 2H: order 1).
"""
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

from rotorsim.assembly import assemble
from rotorsim.cosim.engine import CosimEngine, CosimError, run_system
from rotorsim.cosim.ssp import SSD, Component, Connection, SSPError, write_ssp
from rotorsim.cosim.system import build_system, read_system
from rotorsim.excitation import Unbalance
from rotorsim.io import load_rotor
from rotorsim.model import Damping
from rotorsim.profiles import SpeedProfile
from rotorsim.response import steady_response
from rotorsim.simulation import RunRequest

CASE = "verification/cases/two-disc-amb.toml"
DISC = 5   # node of the disc at 0.25 m


@pytest.fixture(scope="module")
def binaries():
    from rotorsim.cosim.amb_fmu import amb_library
    from rotorsim.fmu.export import library

    return library(), amb_library()


def test_system_package_is_ssp_with_every_amb_connected(tmp_path, binaries):
    """SystemStructure.ssd holds the rotor and one controller per AMB, each connector declared with
    its kind, and six connections per AMB (x, y, vx, vy to the controller, fx, fy back); the rotor
    behind the package reads back equal to the file's."""
    model = assemble(load_rotor(CASE))
    path = build_system(model, tmp_path / "system.ssp", [Unbalance(0.25, 1e-4)], binaries=binaries)
    root = ET.fromstring(zipfile.ZipFile(path).read("SystemStructure.ssd"))
    ns = {"ssd": SSD}
    assert root.get("version") == "1.0"
    comps = {c.get("name"): c for c in root.iterfind(".//ssd:Component", ns)}
    assert set(comps) == {"rotor", "amb1", "amb2"}
    kinds = {c.get("name"): c.get("kind") for c in comps["amb1"].iterfind(".//ssd:Connector", ns)}
    assert kinds == {"x": "input", "y": "input", "vx": "input", "vy": "input", "fx": "output", "fy": "output"}
    links = {(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
             for c in root.iterfind(".//ssd:Connection", ns)}
    assert ("rotor", "port2_vy", "amb2", "vy") in links and ("amb1", "fx", "rotor", "port1_fx") in links
    assert len(links) == 12
    info = read_system(path)
    assert info.model.rotor == model.rotor and info.ports == [0, 16] and info.observed == [DISC, 11]


def test_ssp_writer_checks_connections(tmp_path, binaries):
    """A connection into an output, or naming an unknown component, is an SSPError naming it; no file."""
    from rotorsim.cosim.amb_fmu import build_amb_fmu

    amb = build_amb_fmu(tmp_path / "a.fmu", 1e5, 10.0, binary=binaries[1])
    with pytest.raises(SSPError, match="'b.x' must be an output of b, is input"):
        write_ssp(tmp_path / "s.ssp", "s", [Component("a", amb), Component("b", amb)], [Connection("b", "x", "a", "x")])
    with pytest.raises(SSPError, match="no component 'c'"):
        write_ssp(tmp_path / "s.ssp", "s", [Component("a", amb)], [Connection("a", "fx", "c", "x")])
    assert not (tmp_path / "s.ssp").exists()


def _steady_error(engine, model, speed, H) -> float:
    """Largest |z e^{-j phi} - Z| / |Z| at the disc over the last fifth of a constant-speed run."""
    me = 1e-3
    duration = 0.15
    request = RunRequest.of(model, SpeedProfile.constant(speed, duration), [Unbalance(0.25, me)], H, observe=[DISC])
    run = engine.run(request)
    exact = steady_response(model, [Unbalance(0.25, me)], [speed], probes=[0.25]).probes[0].forward_part[0]
    late = run.t > 0.8 * duration
    rotating = run.z[late, 0] * np.exp(-1j * run.angle[late])
    return float(np.abs(rotating - exact).max() / abs(exact))


def test_amb_rotor_in_libcosim_gives_the_equivalent_supports_steady_response(binaries):
    """Two AMB controller FMUs coupled to the rotor's ports in libcosim give the steady unbalance
    response of the rotor on the equivalent spring-dampers (exact, frequency domain) within 1e-3 at
    H = internal step = 1e-5 s, and the error halves with H (order 1, the 2H coupling delay); with the
    controllers compensating the delay it is 10x smaller.
    Mass damping alpha = 200 1/s lets the start-up transient die within the run."""
    model = assemble(load_rotor(CASE).with_damping(Damping(alpha=200.0)))
    steps = [1e-5, 5e-6]
    errors = [_steady_error(CosimEngine(H, lead_steps=0.0), model, 30.0, H) for H in steps]
    assert errors[0] < 1e-3, errors
    rate = np.polyfit(np.log(steps), np.log(errors), 1)[0]
    assert abs(rate - 1.0) < 0.3, f"observed order {rate:.2f} (errors {errors})"
    # The controllers' lead of 1.5 steps (rotorsim.cosim.loop.COMPENSATION) removes the first-order term.
    compensated = [_steady_error(CosimEngine(H), model, 30.0, H) for H in steps]
    assert compensated[0] < errors[0] / 10, (compensated, errors)


def test_a_failing_fmu_names_itself_and_its_message(tmp_path, binaries):
    """A rotor FMU that refuses a step (too many internal steps) ends the run in a CosimError that
    names the FMU instance and carries the FMU's own message."""
    model = assemble(load_rotor(CASE))
    ssp = build_system(model, tmp_path / "s.ssp", [Unbalance(0.25, 1e-4)], internal_step=1e-12, binaries=binaries)
    with pytest.raises(CosimError, match=r"rotor: .*fmi2DoStep: communicationStepSize = 0.001 would take"):
        run_system(ssp, SpeedProfile.constant(10.0, 2e-3), 1e-3)


def test_angle_is_exact_and_the_loop_delay_is_two_steps(tmp_path, binaries):
    """Over a ramp the recorded spin angle equals the profile's exact integral (the midpoint speed
    per step, docs/cosim.md section 4) to 1e-9 rad; and the force the rotor holds over step k is the
    PD law of its motion two communication points earlier (libcosim's transfers: tau = 2H)."""
    from rotorsim.cosim.engine import CosimRun

    model = assemble(load_rotor(CASE))
    H = 1e-5
    ssp = build_system(model, tmp_path / "s.ssp", [Unbalance(0.25, 1e-3)], internal_step=H, binaries=binaries)
    profile = SpeedProfile.ramp(100.0, 300.0, duration=200 * H)
    result = run_system(ssp, profile, H)
    assert np.abs(result.angle - profile.angle(result.t)).max() < 1e-9
    run = CosimRun(ssp, 10_000, 200)
    run.record(["port1_x", "port1_vx", "port1_fx"])
    for k in range(200):
        run.set_speed(float(profile.speed((k + 0.5) * H)))
        run.step(k * H)
    x, vx, fx = (run.samples(n, 200) for n in ("port1_x", "port1_vx", "port1_fx"))
    amb = model.rotor.supports[0]
    law = -amb.equivalent_k * x - amb.equivalent_c * vx
    # sample j is taken at t_{j+1}; an input's sample is the value it held over the step ending there
    np.testing.assert_allclose(fx[2:], law[:-2], rtol=1e-12, atol=1e-300)


def test_delayed_support_is_the_time_domain_delayed_force():
    """docs/cosim.md section 4's (k_eff, c_eff) = (k cos w tau + c w sin w tau, c cos w tau - (k / w) sin w tau)
    equal the force -k z(t - tau) - c z'(t - tau) of a whirl z = e^{j w t} evaluated in the time domain here,
    divided by z, = -(k_eff + j w c_eff); and the CLI's
    per-check statement gives the step the loop analysis chose (whole nanoseconds), the controllers' lead and
    the co-simulated mode's errors (within the analysis' tolerances)."""
    from types import SimpleNamespace

    from rotorsim.cli.time_cmds import cosim_delays

    k, c, tau = 2e6, 300.0, 2e-4
    for w in (288.8, -720.6, 3310.9):
        t = 0.0123
        force = -k * np.exp(1j * w * (t - tau)) - c * 1j * w * np.exp(1j * w * (t - tau))
        ratio = force / np.exp(1j * w * t)
        k_eff = k * np.cos(w * tau) + c * w * np.sin(w * tau)
        c_eff = c * np.cos(w * tau) - (k / w) * np.sin(w * tau)
        assert abs(-ratio - (k_eff + 1j * w * c_eff)) < 1e-9 * k
    rotor = load_rotor(CASE)
    check = SimpleNamespace(mode=1, ratio=1.0, predicted=288.8,
                            plan=SimpleNamespace(dt=9.89243e-05, low=270.0, high=300.0))
    (d,) = cosim_delays(rotor, SimpleNamespace(checks=[check], scheme="consistent"))
    H = d["communication_step"]
    assert H <= 9.89243e-05 and H * 1e9 == round(H * 1e9)           # the analysis' step, whole nanoseconds
    assert d["phase_lag"] == pytest.approx(2 * 288.8 * H, rel=1e-12) and d["lead"] == pytest.approx(1.5 * H)
    assert abs(d["damping_error"]) <= 0.01 and abs(d["frequency_error"]) <= 1e-3


def test_ssd_names_are_identifiers_and_its_units_are_defined(tmp_path, binaries):
    """SSP 1.0: the system's name attributes are identifiers (OMSimulator's model names), the rotor's
    free text ("two discs on two AMBs") its description; every unit a connector names is defined in
    ssd:Units with the base units its FMU's own UnitDefinitions give (fmpy reads them back)."""
    from fmpy import read_model_description

    from rotorsim.cosim.ssp import SSC

    model = assemble(load_rotor(CASE))
    path = build_system(model, tmp_path / "system.ssp", [Unbalance(0.25, 1e-4)], binaries=binaries)
    with zipfile.ZipFile(path) as zf:
        root = ET.fromstring(zf.read("SystemStructure.ssd"))
        zf.extractall(tmp_path / "x", [n for n in zf.namelist() if n.endswith(".fmu")])
    ns = {"ssd": SSD, "ssc": SSC}
    system = root.find("ssd:System", ns)
    assert model.rotor.name == "two discs on two AMBs"
    for element in (root, system):
        assert (element.get("name"), element.get("description")) == ("two_discs_on_two_AMBs", model.rotor.name)
    defined = {u.get("name"): {k: float(v) for k, v in u.find("ssc:BaseUnit", ns).attrib.items()}
               for u in root.iterfind("ssd:Units/ssc:Unit", ns)}
    used = {r.get("unit") for r in root.iterfind(".//ssd:Connector/ssc:Real", ns)}
    assert used == set(defined) == {"N", "m", "m/s", "rad", "rad/s"}
    for comp in system.iterfind("ssd:Elements/ssd:Component", ns):
        md = read_model_description(str(tmp_path / "x" / comp.get("source")))
        for unit in md.unitDefinitions:
            if unit.name in defined:
                base = {k: float(getattr(unit.baseUnit, k)) for k in ("kg", "m", "s", "A", "K", "mol", "cd", "rad")}
                assert {k: v for k, v in base.items() if v} == defined[unit.name], unit.name


#: A child process that sets its locale from the environment, as libcosim's own command line does, then
#: runs the package in libcosim and prints the run (the AMB FMUs read their gains from text files).
COSIM_HOST = r"""
import ctypes, json, locale, sys
libc = ctypes.CDLL(None)
libc.setlocale.restype = ctypes.c_char_p
if libc.setlocale(locale.LC_ALL, b"") is None:
    sys.exit("setlocale(LC_ALL, \"\") failed")
from rotorsim.cosim.engine import run_system
from rotorsim.profiles import SpeedProfile
run = run_system(sys.argv[1], SpeedProfile.constant(30.0, 1e-3), 1e-5)
print(json.dumps({"locale": libc.setlocale(locale.LC_NUMERIC, None).decode(), "t": run.t.tolist(),
                  "z": [[z.real, z.imag] for z in run.z.ravel().tolist()]}))
"""


def test_libcosim_runs_the_package_under_a_decimal_comma_locale(tmp_path, binaries, decimal_comma_locale):
    """The issue's failure: under LC_ALL=de_DE.UTF-8 with setlocale(LC_ALL, ""), libcosim could not
    instantiate the AMB FMUs ("read 3 fields").  Now the run there equals the run in the C locale bit for
    bit (100 steps of the two-disc AMB rotor at 30 rad/s)."""
    import json
    import os
    import subprocess
    import sys

    path = build_system(assemble(load_rotor(CASE)), tmp_path / "s.ssp", [Unbalance(0.25, 1e-4)], binaries=binaries)
    runs = []
    for name in (decimal_comma_locale, "C"):
        done = subprocess.run([sys.executable, "-c", COSIM_HOST, str(path)], capture_output=True, text=True,
                              env=os.environ | {"LC_ALL": name})
        assert done.returncode == 0, f"{name}: {done.stderr[-2000:]}"
        runs.append(json.loads(done.stdout))
    assert runs[0]["locale"] == decimal_comma_locale and runs[1]["locale"] == "C"
    assert len(runs[0]["t"]) == 101 and max(abs(x) for z in runs[0]["z"] for x in z) > 0
    assert runs[0]["t"] == runs[1]["t"] and runs[0]["z"] == runs[1]["z"]
