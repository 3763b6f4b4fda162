"""The magnetic-bearing controller FMU as a digital controller (rotorsim.cosim.amb_fmu, c/amb_model.c):
``sample_period`` T > 0 samples the inputs at t_k = t0 + k T, ``lowpass`` f_c filters the command, the
zero-order hold keeps it until the next sample; T = 0 is the continuous controller, as before.

Reference: the law of docs/cosim.md section 2, recomputed here from the whole input history at every
read (independent of the FMU's incremental state): the inputs are piecewise constant, each value set
at a communication point holding until the next; sample k sees the value in effect at t_k (t_k within
1e-9 T of a communication point counts as on it); y_(-1) = u_0, y_k = a y_(k-1) + (1 - a) u_k with
a = exp(-2 pi f_c T); fx(t) = ks (x(t) + lead vx(t)) - y_K, K the latest sample at or before t.
"""
import math
import zipfile

import numpy as np
import pytest

from rotorsim.cosim.amb_fmu import amb_library, build_amb_fmu
from rotorsim.fmu.errors import FMUCallError
from rotorsim.fmu.slave import RotorSlave
from rotorsim.model import RotorInputError

GAINS = {"kp": 3e6, "kd": 300.0, "ks": 1e6, "lead": 2e-5}
SNAP = 1e-9
T0 = 0.25


@pytest.fixture(scope="module")
def binary():
    return amb_library()


class Reference:
    """The digital controller's law from the input history: points[i] = (t_i, (x, y, vx, vy))."""

    def __init__(self, kp, kd, ks, lead, T, fc, t0):
        self.kp, self.kd, self.ks, self.lead, self.T, self.t0 = kp, kd, ks, lead, T, t0
        self.a = math.exp(-2 * math.pi * fc * T) if fc > 0 else 0.0
        self.points: list[tuple[float, tuple[float, ...]]] = []

    def held(self, t):
        """The inputs in effect at t: those of the latest communication point at or before t."""
        return [u for tp, u in self.points if tp <= t + SNAP * self.T][-1]

    def outputs(self, t):
        K = math.floor((t - self.t0) / self.T + SNAP)
        assert K >= 0
        x, y, vx, vy = self.held(t)
        fx, fy = self.ks * (x + self.lead * vx), self.ks * (y + self.lead * vy)
        filt = None
        for k in range(K + 1):
            s = self.held(self.t0 + k * self.T)
            u = (self.kp * s[0] + self.kd * s[2], self.kp * s[1] + self.kd * s[3])
            filt = u if filt is None else tuple(self.a * f + (1 - self.a) * c for f, c in zip(filt, u, strict=True))
        return np.array([fx - filt[0], fy - filt[1]]), np.array([abs(fx) + abs(filt[0]), abs(fy) + abs(filt[1])])


def _start(slave, t0=T0, **sets):
    vr = slave.vrs
    with slave.checked():
        if sets:
            slave.fmu.setReal([vr[k] for k in sets], list(sets.values()))
        slave.fmu.setupExperiment(startTime=t0)
        slave.fmu.enterInitializationMode()
        slave.fmu.exitInitializationMode()


#: Communication steps in units of T: quarters (every sample on a communication point), a step over
#: three samples from a sample instant, thirds (H does not divide T: samples inside steps), 2.5 T from a
#: sample instant to mid-period, 0.7 T and T steps off the grid, 0.8 T back onto it, quarters again.
STEPS = [0.25] * 8 + [3.0] + [1 / 3] * 6 + [2.5, 0.7, 1.0, 0.8] + [0.25] * 6


def _drive(slave, ref, steps, rng, T, t=T0, worst=None):
    """Steps through `steps` (units of T), setting random inputs at every communication point; compares
    fx, fy after each step (inputs still the held ones) and after new inputs are set with the reference.
    Returns the outputs read, in order, and the time reached."""
    vr = slave.vrs
    io = [vr["x"], vr["y"], vr["vx"], vr["vy"]]
    read = []

    def check():
        if not ref.points:                            # nothing set yet (the initial time)
            return
        got = np.array(slave.fmu.getReal([vr["fx"], vr["fy"]]))
        expected, scale = ref.outputs(t)
        err = np.abs(got - expected) / scale
        assert np.all(err <= 1e-12), (t, got, expected)
        if worst is not None:
            worst.append(err.max())
        read.append(got)

    for h in [*steps, None]:
        check()                                       # the inputs held over the step just done
        u = tuple(rng.normal(size=4) * [1e-4, 1e-4, 1e-2, 1e-2])
        slave.fmu.setReal(io, list(u))
        ref.points.append((t, u))
        check()                                       # the inputs set at this point
        if h is None:
            break
        with slave.checked():
            slave.fmu.doStep(t, h * T)
        t += h * T
    return read, t


@pytest.mark.parametrize("fc", [0.0, 120.0], ids=["hold", "lowpass"])
def test_digital_controller_follows_the_law(tmp_path, binary, fc):
    """With T = 1 ms (t0 = 0.25 s) and with and without a 120 Hz low-pass, over steps of T/4, 3T, T/3,
    2.5T, 0.7T, T, 0.8T, every fx and fy read (after each step and after new inputs) equals the reference
    to 1e-12 of the terms' magnitudes (measured: 0, bit for bit)."""
    T = 1e-3
    path = build_amb_fmu(tmp_path / "amb.fmu", **GAINS, binary=binary, sample_period=T, lowpass=fc)
    worst: list[float] = []
    with RotorSlave(path, "amb") as slave:
        _start(slave)
        assert slave.fmu.getReal([slave.vrs["sample_period"], slave.vrs["lowpass"]]) == [T, fc]
        _drive(slave, Reference(**GAINS, T=T, fc=fc, t0=T0), STEPS, np.random.default_rng(7), T, worst=worst)
    assert max(worst) <= 1e-12


def test_digital_parameters_set_before_initialization(tmp_path, binary):
    """sample_period and lowpass set on a continuous FMU before fmi2ExitInitializationMode (as fmpy's start
    values do) make it the digital controller; its outputs follow the reference."""
    T, fc = 2e-4, 500.0
    path = build_amb_fmu(tmp_path / "amb.fmu", **GAINS, binary=binary)
    with RotorSlave(path, "amb") as slave:
        _start(slave, sample_period=T, lowpass=fc)
        _drive(slave, Reference(**GAINS, T=T, fc=fc, t0=T0), STEPS, np.random.default_rng(8), T)


def test_rotor_at_rest_feels_no_kick_and_a_step_settles(tmp_path, binary):
    """The filter starts settled (y_(-1) = u_0): constant inputs give a constant force, the continuous
    law's minus ks lead v; a step of x then approaches the new force geometrically, by a per sample."""
    T, fc = 1e-3, 50.0
    a = math.exp(-2 * math.pi * fc * T)
    path = build_amb_fmu(tmp_path / "amb.fmu", kp=3e6, kd=300.0, ks=1e6, binary=binary, sample_period=T, lowpass=fc)
    with RotorSlave(path, "amb") as slave:
        _start(slave, t0=0.0)
        vr = slave.vrs
        slave.fmu.setReal([vr["x"]], [1e-4])
        forces = []
        for k in range(20):
            forces.append(slave.fmu.getReal([vr["fx"]])[0])
            slave.fmu.doStep(k * T, T)
        assert forces == [-(3e6 - 1e6) * 1e-4] * 20
        slave.fmu.setReal([vr["x"]], [2e-4])
        gaps = []
        for k in range(20, 30):
            gaps.append(slave.fmu.getReal([vr["fx"]])[0] - -(3e6 - 1e6) * 2e-4)
            slave.fmu.doStep(k * T, T)
    assert np.allclose(np.array(gaps[1:]) / np.array(gaps[:-1]), a, rtol=1e-9)


def test_step_over_many_samples(tmp_path, binary):
    """A step over 2 million samples (beyond the 10^6 the FMU iterates one by one) leaves the filter
    settled on the held input's command, as the repeated update would."""
    T, fc = 1e-6, 1e5
    path = build_amb_fmu(tmp_path / "amb.fmu", **GAINS, binary=binary, sample_period=T, lowpass=fc)
    with RotorSlave(path, "amb") as slave:
        _start(slave, t0=0.0)
        vr = slave.vrs
        io = [vr["x"], vr["y"], vr["vx"], vr["vy"]]
        slave.fmu.setReal(io, [1e-4, -2e-4, 3e-3, 1e-3])
        slave.fmu.doStep(0.0, 0.5e-6)
        slave.fmu.setReal(io, [-3e-4, 1e-4, -1e-3, 2e-3])
        with slave.checked():
            slave.fmu.doStep(0.5e-6, 2.0 + 0.25e-6)
        x, y, vx, vy = -3e-4, 1e-4, -1e-3, 2e-3
        expected = [GAINS["ks"] * (z + GAINS["lead"] * v) - (GAINS["kp"] * z + GAINS["kd"] * v)
                    for z, v in ((x, vx), (y, vy))]
        assert np.allclose(slave.fmu.getReal([vr["fx"], vr["fy"]]), expected, rtol=1e-12, atol=0)


def _continuous_law(u, kp, kd, ks, lead):
    x, y, vx, vy = u
    return [-(kp - ks) * (x + lead * vx) - kd * vx, -(kp - ks) * (y + lead * vy) - kd * vy]


def _resource_replaced(path, out, text):
    """A copy of the FMU at `path` with resources/amb.txt replaced by `text`."""
    with zipfile.ZipFile(path) as src, zipfile.ZipFile(out, "w") as dst:
        for item in src.namelist():
            dst.writestr(item, text.encode() if item == "resources/amb.txt" else src.read(item))
    return out


def test_continuous_controller_unchanged_and_old_resources_load(tmp_path, binary):
    """T = 0 (the default, or given) gives the continuous law exactly (==, the same floating-point
    operations); the same FMU with a hand-written version 2 resource (no sample_period, lowpass) and
    version 1 (no lead either) loads, reads sample_period = lowpass = 0 and gives the same outputs."""
    path = build_amb_fmu(tmp_path / "amb.fmu", **GAINS, binary=binary, sample_period=0.0, lowpass=0.0)
    text = zipfile.ZipFile(path).read("resources/amb.txt").decode()
    assert text.splitlines()[0] == "rotorsim-amb 3"
    assert text.splitlines()[-2:] == ["sample_period 0.0", "lowpass 0.0"]
    guid = text.splitlines()[1].split()[1]
    body = "".join(f"{k} {v!r}\n" for k, v in GAINS.items())
    v2 = _resource_replaced(path, tmp_path / "v2.fmu", f"rotorsim-amb 2\nguid {guid}\n{body}")
    body1 = "".join(f"{k} {GAINS[k]!r}\n" for k in ("kp", "kd", "ks"))
    v1 = _resource_replaced(path, tmp_path / "v1.fmu", f"rotorsim-amb 1\nguid {guid}\n{body1}")
    for fmu, lead in ((path, GAINS["lead"]), (v2, GAINS["lead"]), (v1, 0.0)):
        rng = np.random.default_rng(3)
        with RotorSlave(fmu, "amb") as slave:
            _start(slave)
            vr = slave.vrs
            assert slave.fmu.getReal([vr["sample_period"], vr["lowpass"], vr["lead"]]) == [0.0, 0.0, lead]
            t = T0
            for h in (1e-4, 3.3e-4, 2e-3, 1e-4):
                u = list(rng.normal(size=4) * [1e-4, 1e-4, 1e-2, 1e-2])
                slave.fmu.setReal([vr["x"], vr["y"], vr["vx"], vr["vy"]], u)
                assert slave.fmu.getReal([vr["fx"], vr["fy"]]) == _continuous_law(u, **(GAINS | {"lead": lead}))
                slave.fmu.doStep(t, h)
                t += h


@pytest.mark.parametrize("text, message", [
    ("rotorsim-amb 4\nguid {guid}\nkp 3.0\nkd 1.0\nks 1.0\nlead 0.0\nsample_period 0.0\nlowpass 0.0\n",
     "expected 'rotorsim-amb 3', guid, kp, kd, ks, lead, sample_period, lowpass (read 5 fields)"),
    ("rotorsim-amb 3\nguid {guid}\nkp 3.0\nkd 1.0\nks 1.0\nlead 0.0\nsample_period 0.001\n",
     "expected 'rotorsim-amb 3', guid, kp, kd, ks, lead, sample_period, lowpass (read 7 fields)"),
    ("rotorsim-amb 3\nguid {guid}\nkp 3.0\nkd 1.0\nks 1.0\nlead 0.0\nsample_period 0.0\nlowpass 10.0\n",
     "Expected sample_period > 0 with lowpass = 10 Hz"),
    ("rotorsim-amb 3\nguid {guid}\nkp 3.0\nkd 1.0\nks 1.0\nlead 0.0\nsample_period 0.001\nlowpass 500.0\n",
     "Expected lowpass < the Nyquist frequency 1/(2 sample_period) = 500 Hz but lowpass = 500 Hz"),
    ("rotorsim-amb 3\nguid {guid}\nkp 3.0\nkd 1.0\nks 1.0\nlead 0.0\nsample_period -1e-3\nlowpass 0.0\n",
     "Expected sample_period >= 0 but was -0.001"),
], ids=["version 4", "no lowpass line", "lowpass without T", "at Nyquist", "negative T"])
def test_bad_resources_refused(tmp_path, binary, text, message):
    """The FMU refuses an unknown resource version, a version 3 missing a line, and bad values, naming them."""
    path = build_amb_fmu(tmp_path / "amb.fmu", **GAINS, binary=binary)
    guid = zipfile.ZipFile(path).read("resources/amb.txt").decode().splitlines()[1].split()[1]
    bad = _resource_replaced(path, tmp_path / "bad.fmu", text.format(guid=guid))
    with pytest.raises(FMUCallError) as refused:
        RotorSlave(bad, "amb")
    assert message in str(refused.value), str(refused.value)


@pytest.mark.parametrize("kwargs, message", [
    ({"sample_period": -1e-3}, r"sample_period must be finite and >= 0 \(s\), got -0.001"),
    ({"sample_period": math.inf}, r"sample_period must be finite and >= 0 \(s\), got inf"),
    ({"sample_period": 1e-3, "lowpass": -5.0}, r"lowpass must be finite and >= 0 \(Hz\), got -5.0"),
    ({"sample_period": 1e-3, "lowpass": math.nan}, r"lowpass must be finite and >= 0 \(Hz\), got nan"),
    ({"lowpass": 50.0}, r"lowpass = 50.0 Hz needs a sample_period > 0"),
    ({"sample_period": 1e-3, "lowpass": 500.0}, r"lowpass = 500.0 Hz must be below the Nyquist frequency "
                                                r"1/\(2 sample_period\) = 500.0 Hz of sample_period = 0.001 s"),
    ({"sample_period": 1e-3, "lowpass": 800.0}, r"lowpass = 800.0 Hz .* = 500.0 Hz of sample_period = 0.001 s"),
], ids=["negative T", "infinite T", "negative lowpass", "nan lowpass", "lowpass without T", "at Nyquist",
        "above Nyquist"])
def test_build_refuses_bad_values(tmp_path, binary, kwargs, message):
    """build_amb_fmu refuses bad sample periods and low-passes with a RotorInputError naming the numbers,
    and writes nothing."""
    with pytest.raises(RotorInputError, match=message):
        build_amb_fmu(tmp_path / "bad.fmu", **GAINS, binary=binary, **kwargs)
    assert not (tmp_path / "bad.fmu").exists()


def test_fmu_refuses_bad_values_at_initialization(tmp_path, binary):
    """Set before initialization: a negative sample_period is refused by fmi2SetReal; lowpass > 0 on a
    continuous controller, and lowpass at the Nyquist frequency, by fmi2ExitInitializationMode; just below
    Nyquist is accepted."""
    path = build_amb_fmu(tmp_path / "amb.fmu", **GAINS, binary=binary)
    with RotorSlave(path, "amb") as slave:
        with pytest.raises(FMUCallError, match="Expected sample_period >= 0 but was -0.001"), slave.checked():
            slave.fmu.setReal([slave.vrs["sample_period"]], [-1e-3])
    for sets, refused in (({"lowpass": 10.0}, "Expected sample_period > 0 with lowpass = 10 Hz"),
                          ({"lowpass": 250.0, "sample_period": 2e-3},
                           r"Expected lowpass < the Nyquist frequency 1/\(2 sample_period\) = 250 Hz but "
                           r"lowpass = 250 Hz with sample_period = 0.002 s"),
                          ({"lowpass": 249.9, "sample_period": 2e-3}, None)):
        with RotorSlave(path, "amb") as slave:
            vr = slave.vrs
            with slave.checked():
                slave.fmu.setReal([vr[k] for k in sets], list(sets.values()))
                slave.fmu.setupExperiment(startTime=0.0)
                slave.fmu.enterInitializationMode()
            if refused is None:
                slave.fmu.exitInitializationMode()
                continue
            with pytest.raises(FMUCallError, match=refused), slave.checked():
                slave.fmu.exitInitializationMode()


def test_fmu_state_round_trip(tmp_path, binary):
    """An FMU state saved mid-run (fmi2GetFMUstate, and serialized) holds the samples' state: after more
    steps, restoring it and replaying the same inputs and steps reproduces every output bit for bit (and
    the reference), in the same instance and, deserialized, in a fresh one."""
    T, fc = 1e-3, 120.0
    path = build_amb_fmu(tmp_path / "amb.fmu", **GAINS, binary=binary, sample_period=T, lowpass=fc)
    with RotorSlave(path, "amb") as slave, RotorSlave(path, "amb") as other:
        ref = Reference(**GAINS, T=T, fc=fc, t0=T0)
        _start(slave)
        _, t = _drive(slave, ref, STEPS[:10], np.random.default_rng(5), T)   # ends after 3T, mid-grid inputs set
        state = slave.fmu.getFMUstate()
        blob = slave.fmu.serializeFMUstate(state)
        points = list(ref.points)
        first, _ = _drive(slave, ref, STEPS[10:], np.random.default_rng(6), T, t=t)
        slave.fmu.setReal([slave.vrs["x"], slave.vrs["vx"]], [1.0, 1.0])
        slave.fmu.setFMUstate(state)
        slave.fmu.freeFMUstate(state)
        ref.points = list(points)
        again, _ = _drive(slave, ref, STEPS[10:], np.random.default_rng(6), T, t=t)
        _start(other, t0=0.0)
        restored = other.fmu.deSerializeFMUstate(blob)
        other.fmu.setFMUstate(restored)
        other.fmu.freeFMUstate(restored)
        ref.points = list(points)
        elsewhere, _ = _drive(other, ref, STEPS[10:], np.random.default_rng(6), T, t=t)
    assert np.array_equal(first, again) and np.array_equal(first, elsewhere)
