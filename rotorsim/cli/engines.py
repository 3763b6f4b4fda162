"""The simulators a command can run: the numpy reference, or the FMU through fmpy."""
from __future__ import annotations

ENGINES = ("fmu", "python")   # the first is the default


def engine_function(name: str):
    """The ``simulate(model, profile, excitations, dt, observe=..., progress=...)`` of an engine."""
    if name == "python":
        from ..transient import simulate
        return simulate
    from ..fmu.master import simulate_fmu
    return simulate_fmu
