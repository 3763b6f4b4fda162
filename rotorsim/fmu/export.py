"""Build a rotor's FMI 2.0 co-simulation FMU: modelDescription.xml, resources/rotor.bin,
sources/ and binaries/<platform>/<modelIdentifier><ext>, zipped.

The C sources (``c/``) do not depend on the model: their shared library is
compiled once, when the package is installed (:mod:`rotorsim.clibs`,
``setup.py``), and copied into every FMU; the model travels in the resource
file.  No compiler is needed at run time.

Examples
--------
>>> from rotorsim.model import Material, Rotor, Section, Support, Disc
>>> from rotorsim.assembly import assemble
>>> from rotorsim.excitation import Unbalance
>>> import tempfile, zipfile, pathlib
>>> rotor = Rotor("shaft", (Section(0.6, 6, Material(2e11, 7810.0), diameter=0.015),),
...               supports=(Support(0.0), Support(0.6)), discs=(Disc(0.2, 1.0, 0.005, 0.01),))
>>> with tempfile.TemporaryDirectory() as tmp:
...     path = build_fmu(assemble(rotor), pathlib.Path(tmp) / "shaft.fmu", [Unbalance(0.2, 1e-4)])
...     names = zipfile.ZipFile(path).namelist()
>>> "modelDescription.xml" in names, "resources/rotor.bin" in names, "sources/model.c" in names
(True, True, True)
"""
from __future__ import annotations

import hashlib
import re
import uuid
import zipfile
from pathlib import Path

from ..assembly import Model
from ..atomicfile import atomic_write
from ..clibs import ROTOR_FMU, CLibrary
from ..drive.curves import Drive
from ..simulation import default_nodes, observed_nodes
from . import drive_fmu, model_description, resource
from .errors import FMUBuildError, FMUInputError
from .parameters import FMUParameters, default_internal_step
from .variables import buffer_row_width, buffer_variables, port_variables, variables

C_DIR = ROTOR_FMU.source_dir
#: Samples of the output buffer of the FMUs :class:`~rotorsim.fmu.master.FMUEngine` builds: a block of B
#: samples costs one fmi2DoStep and one fmi2GetReal (~3 us each with the Python around them, measured on
#: Example 2), so at B = 64 the calls add ~0.1 us a sample to the ~1.7 us internal step; B = 256 would
#: save < 0.1 us more and quadruple the modelDescription's buffer variables.
DEFAULT_BUFFER = 64
#: At most this many buffered values (each a ScalarVariable of modelDescription.xml) in an engine's FMU.
BUFFER_VALUES = 2048
SOURCES = ROTOR_FMU.sources
HEADERS = ROTOR_FMU.headers
#: The GUID written while the files are hashed into the real one (:func:`content_guid`).
BLANK_GUID = str(uuid.UUID(int=0))


def library(lib: CLibrary = ROTOR_FMU, what: str = "FMU") -> bytes:
    """The shared library of ``lib`` (the rotor FMU's by default; ``what`` names it in the error), built at install
    time; a one-line error says how to build it if missing."""
    path = lib.path
    try:
        return path.read_bytes()
    except OSError:
        raise FMUBuildError(f"the {what}'s C library {path} is not built (a source checkout without an install?): "
                            "run `pip install -e .` (or `python setup.py build_ext --inplace`) in the "
                            "repository") from None


def fixed_files(lib: CLibrary, identifier: str, binary: bytes | None, what: str = "FMU") -> dict[str, bytes]:
    """The files of an FMU that do not depend on its GUID: the binary (``binary``, or ``lib``'s built library)
    under the platform's folder as ``identifier``, and the C sources of ``lib``."""
    plat, ext = platform()
    return ({f"binaries/{plat}/{identifier}{ext}": binary or library(lib, what)}
            | source_files(lib.sources + lib.headers))


def platform() -> tuple[str, str]:
    """FMI platform folder and shared-library extension of this machine (as fmpy names them)."""
    import fmpy

    return fmpy.platform, fmpy.sharedLibraryExtension


def model_identifier(path: Path) -> str:
    """A C identifier from the FMU's file name ("my rotor.fmu" -> "my_rotor")."""
    ident = re.sub(r"\W", "_", path.stem, flags=re.ASCII) or "rotor"
    return ident if not ident[0].isdigit() else "_" + ident


def default_buffer(n_observed: int, driven: bool = False) -> int:
    """The engine's buffer for ``n_observed`` nodes: DEFAULT_BUFFER samples, fewer when that would exceed
    BUFFER_VALUES values (a snapshot FMU observes every node), at least 1.

    >>> default_buffer(2), default_buffer(13), default_buffer(100), default_buffer(1001)
    (64, 64, 10, 1)
    """
    return max(1, min(DEFAULT_BUFFER, BUFFER_VALUES // buffer_row_width(n_observed, driven)))


def _labels(model: Model, nodes, excitations) -> list[str]:
    rotor = model.rotor
    discs = {rotor.node_at(d.at) for d in rotor.discs}
    forces = {rotor.node_at(e.at) for e in excitations}
    return [", ".join(w for w, s in (("disc", discs), ("excitation", forces)) if n in s) for n in nodes]


def build_fmu(model: Model, path, excitations, observe=None, internal_step: float | None = None,
              binary: bytes | None = None, ports=(), buffer: int = 0, gravity: float = 0.0,
              drive: Drive | None = None, start_speed: float = 0.0, external: bool = False) -> Path:
    """Write the FMU of ``model`` to ``path`` (atomically) and return the path.

    Parameters
    ----------
    excitations : the forces, at most one of each kind; they set the parameters' defaults.
    observe : nodes with outputs x_i, y_i, amplitude_i (default: disc and excitation nodes).
    internal_step : the default internal step (s); by default ``default_internal_step(model)``.
    binary : the FMU's shared library (default: :func:`library`, the one built at install time).
    ports : nodes with a port each (inputs port<k>_fx/fy, outputs port<k>_x/y/vx/vy; not pinned ones).
    buffer : samples of the output buffer (``c/model_buffer.c``: with the parameter ``sample_every`` > 0 one
        fmi2DoStep returns up to ``buffer`` samples); 0 (default): none, the FMU's variables as without it.
        :class:`~rotorsim.fmu.master.FMUEngine` uses ``default_buffer(observed nodes)``.
    gravity : the default of the parameter ``gravity`` (m/s^2 along -y; 0: none).
    drive : a torque-driven FMU (:mod:`rotorsim.fmu.drive_fmu`): the spin speed a state driven by ``drive``
        (its parameters' defaults; ``inertia`` the rotor's J_p plus the drive's), from ``start_speed`` (rad/s).
    external : with ``drive``: its torque comes from the input ``torque`` alone (a drive FMU beside it,
        :mod:`rotorsim.cosim.driven_system`), so the drive's own curve is not asked to start the rotor.
        Without one (default) the speed is an input.
    """
    path = Path(path)
    step = default_internal_step(model) if internal_step is None else internal_step
    params = FMUParameters.for_export(model, excitations, step, gravity)
    nodes = observed_nodes(model, default_nodes(model, excitations) if observe is None else observe)
    ports = [int(i) for i in ports]
    if any(not 0 <= i < model.rotor.n_nodes or model.z_dof(i) is None for i in ports) or len(set(ports)) < len(ports):
        raise FMUInputError(f"ports: nodes must differ, be in [0, {model.rotor.n_nodes}) and not pinned, got {ports}")
    if isinstance(buffer, bool) or not isinstance(buffer, int) or buffer < 0:
        raise FMUInputError(f"buffer: expected an integer >= 0 (samples), got {buffer!r}")
    width = buffer_row_width(len(nodes), drive is not None)
    if buffer * width > resource.MAX_BUFFER_VALUES:
        raise FMUInputError(f"buffer = {buffer} samples of {width} values exceeds the "
                            f"{resource.MAX_BUFFER_VALUES} values an FMU's buffer may hold")
    driving = _drive_parameters(model, excitations, drive, start_speed, external)
    ident = model_identifier(path)
    free = [i for i in range(model.rotor.n_nodes) if model.z_dof(i) is not None]
    table = variables(nodes, model.node_positions[nodes], _labels(model, nodes, excitations), free, driving is not None)
    if driving is not None:
        table[2:2] = drive_fmu.drive_variables(driving)
    table += port_variables(ports, model.node_positions[ports])
    table += buffer_variables(nodes.tolist(), buffer, driving is not None)
    fixed = fixed_files(ROTOR_FMU, ident, binary)
    what = "run-up response" if driving is None else f"torque-driven by a {driving.kind} drive"

    def files(guid: str) -> dict[str, bytes]:
        xml = model_description.render(
            table, params, guid=guid, model_name=model.rotor.name, identifier=ident, sources=list(SOURCES),
            version=model_description.package_version(), extra_units=None if driving is None else drive_fmu.UNITS,
            description=f"{model.rotor.name}: {model.rotor.n_elements} elements ({model.scheme}), "
                        f"{model.n_dof} complex DOF, {what} in complex coordinates")
        data, _ = resource.pack(model, params, nodes, ports, buffer, guid=guid)
        out = {"modelDescription.xml": xml, "resources/rotor.bin": data}
        if drive is not None and driving is not None:
            out["resources/drive.bin"] = drive_fmu.pack_drive(drive, driving, guid)
        return out | fixed

    return write_with_content_guid(path, files, braces=True)


def _drive_parameters(model: Model, excitations, drive: Drive | None,
                      start_speed: float, external: bool = False) -> drive_fmu.DriveParameters | None:
    """The drive's parameters of a torque-driven FMU (None without a drive), what it refuses refused."""
    if drive is None:
        return None
    drive_fmu.check_drivable(model, list(excitations))
    if not (isinstance(start_speed, (int, float)) and start_speed >= 0 and start_speed < float("inf")):
        raise FMUInputError(f"start_speed: expected a speed >= 0 (rad/s), got {start_speed!r}")
    if not external:
        drive.check_start(float(start_speed))
    return drive_fmu.DriveParameters.of(drive, drive.total_inertia(model.rotor), float(start_speed))


def source_files(names) -> dict[str, bytes]:
    """The FMU's ``sources/`` files ``names`` (of :data:`C_DIR`)."""
    return {f"sources/{name}": (C_DIR / name).read_bytes() for name in names}


def content_guid(files: dict[str, bytes]) -> str:
    """A GUID that is a hash of all of an FMU's files, written with :data:`BLANK_GUID` where the GUID goes
    (modelDescription.xml's generationDateAndTime left out: the same FMU built a second later is the same).

    FMUs differing in any file (modelDescription.xml with its model identifier and variables, the
    resources, the binary) get different GUIDs, equal FMUs equal ones: importers such as libcosim cache
    unpacked FMUs by GUID, so two FMUs sharing one would share one unpacked copy.

    >>> content_guid({"a": b"1"}) == content_guid({"a": b"1"}) != content_guid({"a": b"2"})
    True
    """
    digest = hashlib.sha256()
    for name in sorted(files):
        data = files[name]
        if name == "modelDescription.xml":
            data = re.sub(rb'generationDateAndTime="[^"]*"', b"", data, count=1)
        digest.update(b"%s\0%d\0" % (name.encode(), len(data)))
        digest.update(data)
    return str(uuid.UUID(bytes=digest.digest()[:16]))


def write_with_content_guid(path: Path, files, braces: bool = False) -> Path:
    """Write the FMU whose files ``files(guid)`` gives (name -> bytes) to ``path`` atomically, its GUID the
    :func:`content_guid` of its files written with :data:`BLANK_GUID` (in braces, ``braces``: the rotor FMU's
    form), and return the path."""
    def wrap(guid: str) -> str:
        return "{" + guid + "}" if braces else guid

    _write_atomically(path, files(wrap(content_guid(files(wrap(BLANK_GUID))))))
    return path


def _write_atomically(path: Path, files: dict[str, bytes]) -> None:
    def write(fh):
        with zipfile.ZipFile(fh, "w", compression=zipfile.ZIP_DEFLATED) as zf:
            for name, content in files.items():
                zf.writestr(name, content)
    try:
        atomic_write(path, write)
    except OSError as e:
        raise FMUBuildError(f"cannot write the FMU to {path}: {e}") from e
