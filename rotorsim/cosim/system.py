"""A rotor file's system: the rotor FMU with a port at each AMB, one controller FMU per AMB, as SSP.

Every ``amb`` support of the rotor becomes a controller FMU ``amb<k>`` (k = 1, 2, ...
left to right) connected to the rotor FMU's port k at its node::

    rotor.port<k>_x, _y, _vx, _vy  ->  amb<k>.x, y, vx, vy
    amb<k>.fx, fy                  ->  rotor.port<k>_fx, _fy

The rotor FMU holds every other support; it does not hold the AMBs' springs
(:func:`rotorsim.cosim.ports.without_ambs`).  ``resources/rotorsim.json`` in
the package names the rotor (its file as TOML, the mass scheme, the observed
nodes) so that a run of the package can be reported like any run-up.

Examples
--------
>>> [(c.start, c.start_var, c.end, c.end_var) for c in connections(1)][::4]
[('rotor', 'port1_x', 'amb1', 'x'), ('amb1', 'fx', 'rotor', 'port1_fx')]
"""
from __future__ import annotations

import json
import tempfile
import zipfile
from dataclasses import dataclass
from pathlib import Path

from ..assembly import Model
from ..fmu.export import build_fmu
from ..fmu.parameters import default_internal_step
from ..io import rotor_from_dict, rotor_to_toml
from ..simulation import default_nodes
from .amb_fmu import build_amb_fmu
from .ports import amb_supports, without_ambs
from .ssp import Component, Connection, SSPError, write_ssp

ROTOR = "rotor"
META = "resources/rotorsim.json"


def amb_name(k: int) -> str:
    """Instance name of the k-th AMB controller (0-based k)."""
    return f"amb{k + 1}"


def connections(n_ambs: int) -> list[Connection]:
    """Rotor port k to controller k, both ways."""
    out = []
    for k in range(n_ambs):
        amb, port = amb_name(k), f"port{k + 1}"
        out += [Connection(ROTOR, f"{port}_{q}", amb, q) for q in ("x", "y", "vx", "vy")]
        out += [Connection(amb, f, ROTOR, f"{port}_{f}") for f in ("fx", "fy")]
    return out


def amb_components(model: Model, folder: Path, binary: bytes | None = None) -> list[Component]:
    """One controller FMU per AMB of ``model`` (``amb<k>``, left to right), written into ``folder``."""
    out = []
    for k, (_, s) in enumerate(amb_supports(model)):
        fmu = build_amb_fmu(folder / f"{amb_name(k)}.fmu", s.kp, s.kd, s.ks, binary=binary,
                            sample_period=s.sample_period, lowpass=s.lowpass)
        out.append(Component(amb_name(k), fmu))
    return out


def build_system(model: Model, path, excitations, observe=None, internal_step: float | None = None,
                 binaries: tuple[bytes | None, bytes | None] = (None, None), notes: dict | None = None) -> Path:
    """Write the SSP package of ``model``'s rotor with its AMBs as controller FMUs (atomically).

    Parameters
    ----------
    excitations, observe, internal_step : as for :func:`rotorsim.fmu.build_fmu`; the default
        internal step is that of the model with its AMBs' equivalent supports.
    binaries : the compiled rotor and controller libraries, when the caller keeps them.
    notes : JSON-serializable facts the caller wants back from :func:`read_system` (e.g. how the
        excitation was asked for).
    """
    step = default_internal_step(model) if internal_step is None else internal_step
    free, nodes = without_ambs(model)
    observed = sorted({int(i) for i in observe}) if observe is not None else default_nodes(model, excitations)
    with tempfile.TemporaryDirectory(prefix="rotorsim-ssp-") as tmp:
        comps = [Component(ROTOR, build_fmu(free, Path(tmp) / "rotor.fmu", excitations, observe=observed,
                                            internal_step=step, binary=binaries[0], ports=nodes))]
        comps += amb_components(model, Path(tmp), binaries[1])
        meta = {"rotor_toml": rotor_to_toml(model.rotor), "scheme": model.scheme, "observed": observed,
                "internal_step": step, "ports": nodes, "notes": notes or {}}
        return write_ssp(path, model.rotor.name, comps, connections(len(nodes)),
                         extra={META: json.dumps(meta, indent=1).encode()})


@dataclass(frozen=True)
class SystemInfo:
    """What a rotorsim SSP package says about its rotor (``resources/rotorsim.json``)."""

    model: Model
    observed: list[int]
    internal_step: float
    ports: list[int]
    notes: dict


def read_system(path) -> SystemInfo:
    """The rotor behind a package written by :func:`build_system`.

    Raises
    ------
    SSPError
        Not a zip archive, or no ``resources/rotorsim.json`` (not a rotorsim system).
    """
    import tomllib

    from ..assembly import assemble

    try:
        with zipfile.ZipFile(Path(path)) as zf:
            meta = json.loads(zf.read(META))
    except (OSError, zipfile.BadZipFile, KeyError, ValueError) as err:
        raise SSPError(f"{path} is not a rotorsim system package ({err})", "ssp") from None
    rotor = rotor_from_dict(tomllib.loads(meta["rotor_toml"]))
    return SystemInfo(assemble(rotor, meta["scheme"]), [int(i) for i in meta["observed"]],
                      float(meta["internal_step"]), [int(i) for i in meta["ports"]], dict(meta.get("notes", {})))
