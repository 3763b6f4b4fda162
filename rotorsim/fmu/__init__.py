"""rotorsim's rotor as an FMI 2.0 co-simulation FMU (C sources in ``c/``), and a master on fmpy.

- :func:`build_fmu` writes the FMU of a model (:mod:`.export`);
- :class:`FMUEngine` runs :class:`~rotorsim.simulation.RunRequest` s through it
  (:mod:`.master`), one FMU per model for many runs; :func:`simulate_fmu` is the
  same for one run, with the arguments of :func:`rotorsim.transient.simulate`;
  :meth:`FMUEngine.run_driven` runs a torque-driven :class:`~rotorsim.drive.engine.DrivenRequest`
  on an FMU exported with its drive (:mod:`.drive_fmu`, :mod:`.driven`);
- :class:`FMUCallError` is raised for every FMI call that fails, naming the function.

The master (and with it fmpy) loads on first use of :class:`FMUEngine` or
:func:`simulate_fmu`, so that a command that only needs the errors or the
exporter never imports fmpy.
"""
from importlib import import_module

from .errors import FMUBuildError, FMUCallError, FMUInputError, ResourceError

#: Names loaded on first use, and the module that holds each.
_LAZY = {"build_fmu": ".export", "FMUEngine": ".master", "simulate_fmu": ".master"}

__all__ = ["FMUEngine", "build_fmu", "simulate_fmu", "FMUCallError", "FMUBuildError", "FMUInputError", "ResourceError"]


def __getattr__(name: str):
    if name in _LAZY:
        return getattr(import_module(_LAZY[name], __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
