"""One instance of a rotorsim FMU in fmpy's ``FMU2Slave``, with every FMI call checked.

Each failing call raises :class:`~rotorsim.fmu.errors.FMUCallError` naming the
function and carrying what the FMU logged.  The hot calls (set the speed and
its slope, step, read the outputs) use preallocated ctypes arrays, and the two
called once per communication step (fmi2DoStep, fmi2GetReal) go to the library
directly through prototypes of their own, status checked here: fmpy's wrapper
of each call (its optional call logger, its status check) costs more than the
FMU's internal step itself.  :attr:`RotorSlave.buffer` is the FMU's output
buffer (samples a step can return, ``c/model_buffer.c``; 0: none).
"""
from __future__ import annotations

import ctypes
import tempfile
from contextlib import contextmanager
from pathlib import Path

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    defaultCallbacks,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2Integer,
    fmi2Real,
    fmi2True,
    fmi2ValueReference,
)

from . import variables as v
from .errors import FMUCallError

FMI2_ERROR = 3
#: fmi2Status values above this are failures (fmi2OK = 0, fmi2Warning = 1).
FMI2_WARNING = 1
_DO_STEP = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, fmi2Real, fmi2Real, ctypes.c_int)
_GET_REAL = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.POINTER(fmi2ValueReference), ctypes.c_size_t,
                             ctypes.POINTER(fmi2Real))


class RotorSlave:
    """A rotorsim FMU, extracted and instantiated; use as a context manager (frees the instance)."""

    def __init__(self, fmu_path, instance_name: str = "rotor"):
        self._tmp = tempfile.TemporaryDirectory(prefix="rotorsim-fmu-")
        self.description = read_model_description(str(fmu_path))
        self.vrs = {var.name: var.valueReference for var in self.description.modelVariables}
        self.buffer = sum(1 for name in self.vrs if name.startswith("buffer") and name.endswith("_angle"))
        self.observed = observed_nodes(self.description)
        self.messages: list[str] = []
        self._logger = fmi2CallbackLoggerTYPE(self._log)
        self._callbacks = fmi2CallbackFunctions(logger=self._logger, allocateMemory=defaultCallbacks.allocateMemory,
                                                freeMemory=defaultCallbacks.freeMemory)
        try:
            from fmpy.logging import addLoggerProxy  # formats the FMU's "%s" arguments
            addLoggerProxy(ctypes.byref(self._callbacks))
        except Exception:  # pragma: no cover - fmpy without its logging library: raw format strings
            pass
        unzipped = extract(str(fmu_path), unzipdir=self._tmp.name)
        self.fmu = FMU2Slave(guid=self.description.guid, unzipDirectory=unzipped, instanceName=instance_name,
                             modelIdentifier=self.description.coSimulation.modelIdentifier)
        self._instantiate()
        self._do_step = _DO_STEP(("fmi2DoStep", self.fmu.dll))
        self._get_real = _GET_REAL(("fmi2GetReal", self.fmu.dll))
        self._speed = (fmi2ValueReference * 1)(v.SPEED)
        self._value = (fmi2Real * 1)()
        self._order = (fmi2Integer * 1)(1)

    def _log(self, env, name, status, category, message):
        self.messages.append(message.decode("utf-8", "replace"))

    def _instantiate(self):
        self.messages.clear()
        try:
            self.fmu.instantiate(callbacks=self._callbacks)
        except Exception as e:
            self.fmu.freeLibrary()
            self._tmp.cleanup()
            raise FMUCallError("fmi2Instantiate", FMI2_ERROR, self.messages) from e

    @contextmanager
    def checked(self):
        """Turn fmpy's FMICallException into FMUCallError with the FMU's messages."""
        self.messages.clear()
        try:
            yield
        except FMICallException as e:
            raise FMUCallError(e.function, e.status, self.messages) from None

    def __enter__(self) -> RotorSlave:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def close(self) -> None:
        if self.fmu is not None:
            self.fmu.freeInstance()
            self.fmu = None
            self._tmp.cleanup()

    # ---- set-up --------------------------------------------------------------------

    def reset(self) -> None:
        """Back to the instantiated state with the default parameters (fmi2Reset), for the next run."""
        with self.checked():
            self.fmu.reset()

    def set_parameters(self, real: dict[int, float], integer: dict[int, int]) -> None:
        with self.checked():
            self.fmu.setReal(list(real), list(real.values()))
            self.fmu.setInteger(list(integer), list(integer.values()))

    def initialize(self, start: float, stop: float | None, speed: float | None = None, slope: float = 0.0) -> None:
        """Set up the experiment, set the speed and its slope at ``start`` (not for a torque-driven FMU:
        ``speed`` None, its speed is an output), leave initialization."""
        with self.checked():
            self.fmu.setupExperiment(startTime=start, stopTime=stop)
            self.fmu.enterInitializationMode()
            if speed is not None:
                self.set_speed(speed, slope)
            self.fmu.exitInitializationMode()

    # ---- the hot calls (inside ``checked``) -------------------------------------------

    def set_speed(self, speed: float, slope: float) -> None:
        """The speed input at the current time and its slope over the next step."""
        f, c = self.fmu, self.fmu.component
        self._value[0] = speed
        f.fmi2SetReal(c, self._speed, 1, self._value)
        self._value[0] = slope
        f.fmi2SetRealInputDerivatives(c, self._speed, 1, self._order, self._value)

    def step(self, t: float, h: float) -> None:
        status = self._do_step(self.fmu.component, t, h, fmi2True)
        if status > FMI2_WARNING:
            raise FMICallException(function="fmi2DoStep", status=status)

    def buffer_vrs(self, nodes, rows: int) -> list[int]:
        """Value references of ``rows`` buffered samples, row after row: angle, then x, y of each node, then a
        torque-driven FMU's spin columns (the layout of rotorsim/fmu/variables.py, row 0's from the model
        description)."""
        driven = "buffer0_speed" in self.vrs          # a torque-driven FMU's rows end with its spin columns
        spin = [self.vrs[f"buffer0_{name}"] for name, _, _ in v.DRIVE_BUFFER_COLUMNS] if driven else []
        row = np.array([self.vrs["buffer0_angle"]] + [self.vrs[f"buffer0_{axis}_{i}"] for i in nodes
                                                       for axis in ("x", "y")] + spin)
        width = v.buffer_row_width(len(self.observed), driven)
        return (row[None, :] + width * np.arange(rows)[:, None]).ravel().tolist()

    def reader(self, vrs) -> Reader:
        """A reader of the Real values of ``vrs`` into a numpy array."""
        return Reader(self, vrs)


class Reader:
    """fmi2GetReal of a fixed list of value references; ``read()`` returns a numpy view, refilled each call."""

    def __init__(self, slave: RotorSlave, vrs):
        self._slave = slave
        self._vrs = (fmi2ValueReference * len(vrs))(*vrs)
        self._values = (fmi2Real * len(vrs))()
        self._n = len(vrs)
        self.array = np.frombuffer(self._values, dtype=np.float64)

    def read(self) -> np.ndarray:
        self._fill(self._n)
        return self.array

    def read_rows(self, rows: int, width: int) -> np.ndarray:
        """The first ``rows`` x ``width`` values as a (rows, width) view (one fmi2GetReal of them)."""
        self._fill(rows * width)
        return self.array[:rows * width].reshape(rows, width)

    def _fill(self, n: int) -> None:
        """fmi2GetReal of the first ``n`` value references into the array, its status checked."""
        slave = self._slave
        status = slave._get_real(slave.fmu.component, self._vrs, n, self._values)
        if status > FMI2_WARNING:
            raise FMICallException(function="fmi2GetReal", status=status)


def output_vrs_of(description, nodes) -> list[int]:
    """Value references of x_i, y_i of each node, interleaved, from a model description."""
    names = {var.name: var.valueReference for var in description.modelVariables}
    return [names[f"{axis}_{i}"] for i in nodes for axis in ("x", "y")]


def observed_nodes(description) -> list[int]:
    """The nodes that have outputs in a model description."""
    return sorted(int(var.name[2:]) for var in description.modelVariables if var.name.startswith("x_"))


def unzipped_resource(fmu_path) -> bytes:
    """resources/rotor.bin of an FMU file."""
    import zipfile

    with zipfile.ZipFile(Path(fmu_path)) as zf:
        return zf.read("resources/rotor.bin")
