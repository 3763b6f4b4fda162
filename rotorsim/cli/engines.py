"""The simulators a command can run: the numpy reference, the FMU through fmpy, or the rotor file's
system (its AMBs as controller FMUs) in libcosim."""
from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

from ..simulation import Engine

ENGINES = ("fmu", "python", "cosim")   # the first is the default
#: How a report names an engine when its name alone hides a choice (docs/cosim.md, section 4).
ENGINE_LABELS = {"cosim": "cosim, libcosim at each run's step from the loop analysis (below), controllers compensated"}


@contextmanager
def open_engine(name: str) -> Iterator[Engine]:
    """The engine called ``name``, for all of one command's runs; closed when the command ends."""
    if name == "python":
        from ..transient import NumpyEngine
        yield NumpyEngine()
        return
    if name == "cosim":
        from ..cosim.engine import CosimEngine
        yield CosimEngine()   # communication step chosen by the loop analysis, controllers compensated
        return
    from ..fmu.master import FMUEngine
    with FMUEngine() as engine:   # one FMU per model for all the command's runs
        yield engine
