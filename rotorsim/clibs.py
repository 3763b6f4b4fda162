"""The C libraries rotorsim ships, compiled once when the package is installed.

``setup.py`` reads this file on its own (it imports nothing of rotorsim), so
it holds only the standard library.  Each :class:`CLibrary` becomes a
setuptools ``Extension``: not a Python module, a plain shared library that an
FMU carries in ``binaries/<platform>/``.  A new library is one more line in
:data:`LIBRARIES`.

Flags: :data:`CFLAGS` for everyone; ``$ROTORSIM_CFLAGS`` adds more at build
time (CI sets ``-Werror``; users' machines do not need it).

>>> ROTOR_FMU.module, ROTOR_FMU.sources[0]
('rotorsim.fmu.lib.rotor_fmu', 'fmi2_frame.c')
"""
from __future__ import annotations

import os
import shutil
import sys
from dataclasses import dataclass
from pathlib import Path

PACKAGE = Path(__file__).parent
CFLAGS = ("-std=c99", "-O2", "-Wall", "-Wextra", "-fvisibility=hidden", "-ffp-contract=off")
#: Extra compiler flags at build time, split on spaces (CI: "-Werror").
EXTRA_CFLAGS = "ROTORSIM_CFLAGS"
#: The shared-library suffix of this platform (as FMI 2.0 names the binaries).
SHARED_SUFFIX = {"win32": ".dll", "darwin": ".dylib"}.get(sys.platform, ".so")


@dataclass(frozen=True)
class CLibrary:
    """A shared library built from C sources in ``folder`` (relative to the package)."""

    name: str
    folder: str
    sources: tuple[str, ...]
    headers: tuple[str, ...]
    #: Flags after :data:`CFLAGS` for this library only.
    cflags: tuple[str, ...] = ()

    @property
    def module(self) -> str:
        """The dotted name setuptools builds it under: ``rotorsim.<folder's parent>.lib.<name>``."""
        return ".".join(["rotorsim", *Path(self.folder).parent.parts, "lib", self.name])

    @property
    def source_dir(self) -> Path:
        return PACKAGE / self.folder

    @property
    def path(self) -> Path:
        """Where the installed (or in-place built) library lives."""
        return PACKAGE.joinpath(*self.module.split(".")[1:]).with_suffix(SHARED_SUFFIX)


ROTOR_FMU = CLibrary(
    "rotor_fmu", "fmu/c",
    ("fmi2_frame.c", "fmi2_api.c", "fmi2_states.c", "model.c", "model_variables.c", "model_step.c",
     "model_buffer.c", "model_ports.c", "model_bearings.c", "model_drive.c", "band.c", "resource.c",
     "resource_bearings.c", "resource_drive.c", "drive_curve.c"),
    ("internal.h", "fmi2_frame.h", "model.h", "model_private.h", "band.h", "resource.h", "drive_curve.h",
     "fmi2Functions.h", "fmi2FunctionTypes.h", "fmi2TypesPlatform.h"))

#: The magnetic-bearing controller (rotorsim.cosim.amb_fmu): the same FMI layer, its own model.
AMB_FMU = CLibrary(
    "amb_fmu", "fmu/c",
    ("fmi2_frame.c", "fmi2_api.c", "fmi2_states.c", "amb_model.c", "model_real_only.c", "text_number.c"),
    ("internal.h", "fmi2_frame.h", "model.h", "text_number.h", "fmi2Functions.h", "fmi2FunctionTypes.h",
     "fmi2TypesPlatform.h"))

#: A drive (rotorsim.cosim.motor_fmu): its torque-speed curve on the same FMI layer.
MOTOR_FMU = CLibrary(
    "motor_fmu", "fmu/c",
    ("fmi2_frame.c", "fmi2_api.c", "fmi2_states.c", "motor_model.c", "model_real_only.c", "text_number.c",
     "drive_curve.c"),
    ("internal.h", "fmi2_frame.h", "model.h", "text_number.h", "drive_curve.h", "fmi2Functions.h",
     "fmi2FunctionTypes.h", "fmi2TypesPlatform.h"))

#: The in-process eigenvalue kernel of the stacked ratio sweeps (rotorsim.kernels.symeig); -O3 vectorises
#: its loops over interleaved matrices (gcc's -O2 leaves half of them scalar).
SYMEIG = CLibrary("symeig", "kernels/c", ("symeig.c",), ("symeig.h",), cflags=("-O3",))

LIBRARIES = (ROTOR_FMU, AMB_FMU, MOTOR_FMU, SYMEIG)


def extra_cflags() -> list[str]:
    """The flags of :data:`EXTRA_CFLAGS` (none when unset)."""
    return os.environ.get(EXTRA_CFLAGS, "").split()


def find_compiler() -> str | None:
    """The system C compiler (``$CC``, ``cc`` or ``gcc``), or None: only builds and tests need one."""
    for name in (os.environ.get("CC"), "cc", "gcc"):
        if name and (found := shutil.which(name)):
            return found
    return None
