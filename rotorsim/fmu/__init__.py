"""rotorsim's rotor as an FMI 2.0 co-simulation FMU (C sources in ``c/``), and a master on fmpy.

- :func:`build_fmu` writes the FMU of a model (:mod:`.export`);
- :func:`simulate_fmu` runs a run-up through it, with the meaning of
  :func:`rotorsim.transient.simulate` (:mod:`.master`); :class:`FMUEngine` does
  the same for many runs, compiling the C library once;
- :class:`FMUCallError` is raised for every FMI call that fails, naming the function.
"""
from .errors import FMUBuildError, FMUCallError, FMUInputError, ResourceError
from .export import build_fmu
from .master import FMUEngine, simulate_fmu

__all__ = ["FMUEngine", "build_fmu", "simulate_fmu", "FMUCallError", "FMUBuildError", "FMUInputError", "ResourceError"]
