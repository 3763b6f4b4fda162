"""The simulators a command can run: the numpy reference, or the FMU through fmpy."""
from __future__ import annotations

ENGINES = ("fmu", "python")   # the first is the default


def engine_function(name: str):
    """The ``simulate(model, profile, excitations, dt, observe=..., progress=...)`` of an engine."""
    if name == "python":
        from ..transient import simulate
        return simulate
    from ..fmu.master import FMUEngine
    return FMUEngine()   # compiles the FMU's C library once for all the command's runs
