"""The magnetic-bearing controller as an FMI 2.0 co-simulation FMU.

A PD controller with the actuator's negative stiffness, isotropic (docs/cosim.md); with
``sample_period`` T = 0 (the default) continuous::

    fx = -(kp - ks) (x + lead vx) - kd vx,     fy likewise

Inputs ``x``, ``y`` (m) and ``vx``, ``vy`` (m/s), outputs ``fx``, ``fy`` (N),
fixed parameters ``kp``, ``kd``, ``ks`` and ``lead`` (s, default 0): the displacement extrapolated
over a known transfer delay, a numerical compensation of a co-simulation master's delay that
`rotorsim cosim` sets (docs/cosim.md, section 6), not part of a real controller.  The outputs follow the inputs
directly (direct feedthrough, declared in ModelStructure); a step only
advances the time.  The C model is ``c/amb_model.c`` behind the rotor FMU's
own FMI layer (``c/fmi2_*.c``).

With T > 0 it is a digital controller: at the sample instants t_k = t0 + k T (t0 the FMU's initial
time, fmi2SetupExperiment's startTime) it samples its inputs, filters the command
u_k = kp x(t_k) + kd vx(t_k) with a first-order low-pass of corner ``lowpass`` f_c (Hz, default 0:
none), y_k = a y_(k-1) + (1 - a) u_k with a = exp(-2 pi f_c T) and y_(-1) = u_0 (the filter starts
settled), and holds y_k until t_(k+1).  The actuator's negative stiffness stays continuous::

    fx(t) = ks (x(t) + lead vx(t)) - y_k,     t_k <= t < t_(k+1),  fy likewise

``lead`` compensates the master's delay on the continuous part only; the controller's delay is
physical.  An output read at time t uses the latest sample instant t_k <= t (a time within 1e-9 T
of an instant is on it); the inputs are those the master set at a communication point, so at a
communication point that is a sample instant the sample uses the inputs set there (the output read
there computes it from them; the following fmi2DoStep takes it), and fmi2DoStep(t_c, H) takes every
instant in [t_c, t_c + H) (one within 1e-9 T of t_c + H is left to the next step), those strictly
inside the step with the inputs held over it, the filter advancing once per instant.  A master
should therefore use a communication step that divides T.  ``lowpass`` > 0 requires T > 0 and
``lowpass`` < 1/(2 T), the Nyquist frequency; checked here and again by the FMU at
fmi2ExitInitializationMode when they are set there.

``resources/amb.txt`` carries the GUID and the parameters' defaults, as text (numbers as Python's
``repr`` writes them; the C model reads them with '.' as the decimal point whatever the host's
locale, so a host that called ``setlocale(LC_ALL, "")`` in de_DE reads the same gains)::

    rotorsim-amb 3
    guid <the modelDescription's guid>
    kp <N/m>
    kd <N s/m>
    ks <N/m>
    lead <s>
    sample_period <s>
    lowpass <Hz>

(version 2, without the last two lines, and version 1, without lead either, still load, with those 0).

Examples
--------
>>> import tempfile, zipfile, pathlib
>>> with tempfile.TemporaryDirectory() as tmp:
...     path = build_amb_fmu(pathlib.Path(tmp) / "amb.fmu", kp=3e6, kd=300.0, ks=1e6)
...     names = zipfile.ZipFile(path).namelist()
>>> "resources/amb.txt" in names, "sources/amb_model.c" in names
(True, True)
"""
from __future__ import annotations

import math
from pathlib import Path

from ..clibs import AMB_FMU
from ..errors import RotorInputError
from ..fmu.export import fixed_files, library, model_identifier, write_with_content_guid
from ..fmu.model_description import package_version, real_fmu_description
from ..model import Support

SOURCES = AMB_FMU.sources

#: (name, value reference, causality, unit, description), in modelDescription order; mirrors c/amb_model.c.
VARIABLES = (
    ("x", 0, "input", "m", "journal displacement x at the bearing"),
    ("y", 1, "input", "m", "journal displacement y at the bearing"),
    ("vx", 2, "input", "m/s", "journal velocity x at the bearing"),
    ("vy", 3, "input", "m/s", "journal velocity y at the bearing"),
    ("fx", 4, "output", "N", "bearing force on the journal: -(kp - ks) (x + lead vx) - kd vx; with "
                             "sample_period > 0, ks (x + lead vx) - (kp x + kd vx sampled, low-passed and held)"),
    ("fy", 5, "output", "N", "bearing force on the journal: -(kp - ks) (y + lead vy) - kd vy; with "
                             "sample_period > 0, ks (y + lead vy) - (kp y + kd vy sampled, low-passed and held)"),
    ("kp", 6, "parameter", "N/m", "proportional gain"),
    ("kd", 7, "parameter", "N.s/m", "derivative gain"),
    ("ks", 8, "parameter", "N/m", "the actuator's negative stiffness; kp > ks, checked at "
                                  "fmi2ExitInitializationMode (so kp and ks may be set in either order)"),
    ("lead", 9, "parameter", "s", "the displacement's extrapolation over a co-simulation master's transfer delay "
                                  "(a numerical compensation; 0: none)"),
    ("sample_period", 10, "parameter", "s", "the digital controller's sample period, from the start time on "
                                            "(0: a continuous controller)"),
    ("lowpass", 11, "parameter", "Hz", "corner frequency of the first-order low-pass on the sampled command, "
                                       "below 1/(2 sample_period) (0: none; needs sample_period > 0)"),
)
UNITS = {"m": {"m": "1"}, "m/s": {"m": "1", "s": "-1"}, "N": {"kg": "1", "m": "1", "s": "-2"},
         "N/m": {"kg": "1", "s": "-2"}, "N.s/m": {"kg": "1", "s": "-1"}, "s": {"s": "1"},
         "Hz": {"s": "-1"}}
#: Each output's inputs: fx on x and vx, fy on y and vy.
DEPENDENCIES = {"fx": ["x", "vx"], "fy": ["y", "vy"]}
#: ... and, as InitialUnknowns (FMI 2.0 section 2.2.8: on the inputs and the parameters with initial =
#: "exact"), on the parameters too.
PARAMETERS = [name for name, _, causality, _, _ in VARIABLES if causality == "parameter"]
INITIAL_DEPENDENCIES = {name: deps + PARAMETERS for name, deps in DEPENDENCIES.items()}


def amb_library() -> bytes:
    """The AMB FMU's shared library, built at install time (``rotorsim.clibs.AMB_FMU``)."""
    return library(AMB_FMU, "AMB FMU")


def build_amb_fmu(path, kp: float, kd: float, ks: float = 0.0, binary: bytes | None = None,
                  lead: float = 0.0, sample_period: float = 0.0, lowpass: float = 0.0) -> Path:
    """Write the controller FMU with gains ``kp`` (N/m), ``kd`` (N s/m), ``ks`` (N/m), ``lead`` (s),
    ``sample_period`` (s; 0: continuous) and ``lowpass`` (Hz; 0: none) to ``path`` (atomically) and return
    the path.

    Raises
    ------
    RotorInputError
        Gains an ``amb`` support rejects (negative, or kp <= ks), named with their values; a negative or
        non-finite lead, sample_period or lowpass; lowpass > 0 with sample_period = 0; lowpass at or above
        the Nyquist frequency 1/(2 sample_period).
    """
    path = Path(path)
    Support(0.0, "amb", kp=kp, kd=kd, ks=ks)   # the one check of an AMB's gains
    for name, value, unit in (("lead", lead, "s"), ("sample_period", sample_period, "s"), ("lowpass", lowpass, "Hz")):
        if not (math.isfinite(value) and value >= 0):
            raise RotorInputError(f"{name} must be finite and >= 0 ({unit}), got {value!r}")
    if lowpass > 0 and sample_period == 0:
        raise RotorInputError(f"lowpass = {lowpass!r} Hz needs a sample_period > 0: the low-pass filters the "
                              "sampled command (a continuous controller, sample_period = 0, has none)")
    if lowpass > 0 and lowpass >= 1.0 / (2.0 * sample_period):
        raise RotorInputError(f"lowpass = {lowpass!r} Hz must be below the Nyquist frequency 1/(2 sample_period) = "
                              f"{1.0 / (2.0 * sample_period)!r} Hz of sample_period = {sample_period!r} s")
    gains = {"kp": float(kp), "kd": float(kd), "ks": float(ks), "lead": float(lead),
             "sample_period": float(sample_period), "lowpass": float(lowpass)}
    ident = model_identifier(path)
    fixed = fixed_files(AMB_FMU, ident, binary, "AMB FMU")

    def files(guid: str) -> dict[str, bytes]:
        text = f"rotorsim-amb 3\nguid {guid}\n" + "".join(f"{k} {v!r}\n" for k, v in gains.items())
        return {"modelDescription.xml": _model_description(guid, ident, gains), "resources/amb.txt": text.encode(),
                **fixed}

    return write_with_content_guid(path, files)


def _model_description(guid: str, identifier: str, gains: dict[str, float]) -> bytes:
    return real_fmu_description(
        guid=guid, identifier=identifier, model_name="rotorsim AMB controller",
        description="PD magnetic-bearing controller: f = -(kp - ks) z - kd z', optionally sampled and low-passed",
        sources=SOURCES, version=package_version(), units=UNITS, variables=VARIABLES, starts=gains,
        structure={"Outputs": DEPENDENCIES, "InitialUnknowns": INITIAL_DEPENDENCIES}, minimum="0")
