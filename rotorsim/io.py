"""Rotor files: TOML (SI units) to :class:`~rotorsim.model.Rotor` and back.

The schema (README, "Rotor input format")::

    name = "..."
    [material]     E, rho [, nu | G]            default for every section (nu = 0.3 when neither)
    [[section]]    length, elements, diameter [, inner_diameter] | side [, material = {E, rho, nu, G}]
                   [, shear_coefficient]; each of diameter, inner_diameter, side a number or
                   [left, right] (a linearly tapered section)
    [beam]         theory = "timoshenko" | "euler-bernoulli", shear_coefficient = "cowper" |
                   "hutchinson" | number, rotary_inertia = true | false, element = "standard"
    [[disc]]       at, mass, Id, Ip
    [[support]]    at, type = "pinned" | "spring" [, k, c] | "amb" [, kp, kd, ks]
                   | type = "bearing" [, kxx, kyy, kxy, kyx, cxx, cyy, cxy, cyx [, speed = [...]]]
                   | type = "journal", length, diameter, clearance, viscosity [, load, load_angle, model,
                     cavitation, grid, speeds] (coefficients computed: rotorsim.journal)
    [damping]      alpha, beta                  C = alpha M + beta K

Every error is a :class:`RotorFileError` whose one-line message names the
file, the item and the key: ``rotor.toml: section 2: diameter must be > 0,
got -0.01``.  Unknown keys are rejected with the closest valid name.
"""
from __future__ import annotations

import difflib
import math
import tomllib
from pathlib import Path
from typing import Any

from .beam import Beam
from .bearings import COEFFICIENTS
from .errors import InputError
from .journal.spec import KEYS as JOURNAL_KEYS
from .journal.spec import JournalBearing
from .journal.support import loaded, with_journal_tables
from .model import BearingTable, Damping, Disc, Material, Rotor, RotorInputError, Section, Support
from .plausibility import check_journal, check_plausible

KEYS = {
    "": {"name": False, "material": False, "section": True, "disc": False, "support": False, "damping": False,
         "beam": False},
    "material": {"E": True, "rho": True, "nu": False, "G": False},
    "section": {"length": True, "elements": True, "diameter": False, "inner_diameter": False,
                "side": False, "material": False, "shear_coefficient": False},
    "disc": {"at": True, "mass": True, "Id": True, "Ip": True},
    "support": {"at": True, "type": False, "k": False, "c": False, "kp": False, "kd": False, "ks": False,
                "sample_period": False, "lowpass": False,
                "speed": False, **{name: False for name in COEFFICIENTS}, **{name: False for name in JOURNAL_KEYS}},
    "damping": {"alpha": False, "beta": False},
    "beam": {"theory": False, "shear_coefficient": False, "rotary_inertia": False, "element": False},
}
INTEGER_KEYS = {"elements"}
#: Keys whose value may be a number or an array of numbers (a bearing's speed table, a taper's two ends).
LIST_KEYS = {"speed", *COEFFICIENTS, "diameter", "inner_diameter", "side", "speeds"}
STRING_KEYS = {"type", "name", "theory", "element", "model", "cavitation", "lubricant"}
#: Keys whose value is an array of integers (a journal bearing's grid).
INTEGER_LIST_KEYS = {"grid"}
BOOLEAN_KEYS = {"rotary_inertia"}
#: Keys whose value may be a string or a number (a formula's name or a shear coefficient).
NAME_OR_NUMBER_KEYS = {"shear_coefficient"}


class RotorFileError(RotorInputError):
    """A rotor file that cannot be read; the message starts with the file name."""


def _check_keys(table: dict, kind: str, item: str) -> None:
    allowed = KEYS[kind]
    for key in table:
        if key not in allowed:
            close = difflib.get_close_matches(key, allowed, n=1, cutoff=0.5)
            hint = f" (did you mean '{close[0]}'?)" if close else f" (valid keys: {', '.join(allowed)})"
            raise RotorInputError(f"unknown key '{key}'{hint}", item)
    for key, required in allowed.items():
        if required and key not in table:
            raise RotorInputError(f"missing key '{key}'", item)


def _values(table: dict, kind: str, item: str) -> dict[str, Any]:
    """The table's scalar values, type-checked, ready for the dataclass."""
    _check_keys(table, kind, item)
    out = {}
    for key, value in table.items():
        if key in ("material", "section", "disc", "support", "damping", "beam"):
            continue
        if key in NAME_OR_NUMBER_KEYS and isinstance(value, str):
            pass
        elif key in BOOLEAN_KEYS:
            if not isinstance(value, bool):
                raise RotorInputError(f"{key} must be true or false, got {value!r}", item)
        elif key in STRING_KEYS:
            if not isinstance(value, str):
                raise RotorInputError(f"{key} must be a string, got {value!r}", item)
        elif key in INTEGER_KEYS:
            if not isinstance(value, int) or isinstance(value, bool):
                raise RotorInputError(f"{key} must be an integer, got {value!r}", item)
        elif key in INTEGER_LIST_KEYS:
            if not isinstance(value, list) or any(isinstance(v, bool) or not isinstance(v, int) for v in value):
                raise RotorInputError(f"{key} must be an array of integers, got {value!r}", item)
        elif key in LIST_KEYS and isinstance(value, list):
            value = [_number(key, v, item) for v in value]
        elif isinstance(value, bool) or not isinstance(value, (int, float)):
            raise RotorInputError(f"{key} must be a number, got {value!r}", item)
        else:
            value = float(value)
        out[key] = value
    return out


def _number(key: str, value: Any, item: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise RotorInputError(f"{key} must be a number or an array of numbers, got {value!r}", item)
    return float(value)


def _support(**values: Any) -> Support:
    """A support from its table's values; a bearing's coefficients go into its :class:`BearingTable`."""
    journal = [k for k in JOURNAL_KEYS if k in values]
    if journal:
        raise RotorInputError(f"{', '.join(journal)}: journal bearing keys apply to type = \"journal\" supports, "
                              f"not to {values.get('type', 'pinned')} ones")
    coefficients = {k: values.pop(k) for k in (*COEFFICIENTS, "speed") if k in values}
    if values.get("type") != "bearing" and coefficients:
        raise RotorInputError(f"{', '.join(coefficients)}: bearing coefficients apply to type = \"bearing\" "
                              f"supports, not to {values.get('type', 'pinned')} ones")
    if values.get("type") == "bearing":
        values["bearing"] = BearingTable(**coefficients)
    return Support(**values)


def _journal(**values: Any) -> JournalBearing:
    """A journal support's bearing (its table's values but ``at`` and ``type``)."""
    values.pop("at")
    values.pop("type")
    other = [k for k in values if k not in JOURNAL_KEYS]
    if other:
        raise RotorInputError(f"{', '.join(other)}: not a journal bearing key (valid: {', '.join(JOURNAL_KEYS)})")
    for key in ("length", "diameter", "clearance"):
        if key not in values:
            raise RotorInputError(f"missing key '{key}' (a journal bearing needs length, diameter, clearance and "
                                  "viscosity or a lubricant grade)")
    if "speeds" in values and not (isinstance(values["speeds"], list) and values["speeds"]):
        raise RotorInputError(f"speeds must be a non-empty array of spin speeds (rad/s), got {values['speeds']!r}")
    return JournalBearing(**values)


def _build(make, table: Any, kind: str, item: str, **extra):
    if not isinstance(table, dict):
        raise RotorInputError(f"must be a table, got {table!r}", item)
    try:
        return make(**_values(table, kind, item), **extra)
    except RotorInputError as err:
        raise err.within(item) from None


def _array(doc: dict, key: str) -> list:
    value = doc.get(key, [])
    if not isinstance(value, list):
        raise RotorInputError(f"'{key}' must be an array of tables ([[{key}]]), got {value!r}")
    return value


def _material(table: Any, item: str) -> Material:
    return _build(Material, table, "material", item)


def rotor_from_dict(doc: dict, default_name: str = "rotor", speed_range=None) -> Rotor:
    """Build a rotor from a parsed TOML document (errors name the item, not the file).  ``speed_range``
    = (low, high) rad/s: where journal supports without their own ``speeds`` are tabulated
    (:mod:`rotorsim.journal.support`)."""
    return with_journal_tables(*_pinned_rotor(doc, default_name), speed_range)


def journals_from_dict(doc: dict, default_name: str = "rotor") -> tuple[Rotor, dict[int, JournalBearing]]:
    """The rotor with its journal supports held pinned, and each journal bearing (by 0-based support index)
    with its load resolved, nothing tabulated: what ``rotorsim bearing`` needs of a rotor file."""
    rotor, journals = _pinned_rotor(doc, default_name)
    return rotor, loaded(rotor, journals)


def _pinned_rotor(doc: dict, default_name: str) -> tuple[Rotor, dict[int, JournalBearing]]:
    """The rotor of ``doc`` with its journal supports held pinned, and their bearings by 0-based index."""
    _check_keys(doc, "", "")
    name = doc.get("name", default_name)
    if not isinstance(name, str) or not name.strip():
        raise RotorInputError(f"name must be a non-empty string, got {name!r}")
    default = _material(doc["material"], "material") if "material" in doc else None
    sections = []
    for i, table in enumerate(_array(doc, "section"), 1):
        item = f"section {i}"
        own = table.get("material") if isinstance(table, dict) else None
        material = _material(own, f"{item}: material") if own is not None else default
        if material is None:
            raise RotorInputError("no material: give a top-level [material] or material = {E = ..., rho = ...}", item)
        body = {k: v for k, v in table.items() if k != "material"} if isinstance(table, dict) else table
        sections.append(_build(Section, body, "section", item, material=material))
    discs = [_build(Disc, t, "disc", f"disc {i}") for i, t in enumerate(_array(doc, "disc"), 1)]
    supports, journals = [], {}
    for i, t in enumerate(_array(doc, "support"), 1):
        if isinstance(t, dict) and t.get("type") == "journal":     # held pinned until its table is computed
            journals[i - 1] = _build(_journal, t, "support", f"support {i}")
            supports.append(_build(Support, {"at": t["at"]}, "support", f"support {i}"))
        else:
            supports.append(_build(_support, t, "support", f"support {i}"))
    damping = _build(Damping, doc["damping"], "damping", "damping") if "damping" in doc else Damping()
    beam = _build(Beam, doc["beam"], "beam", "beam") if "beam" in doc else Beam()
    rotor = Rotor(name=name, sections=tuple(sections), discs=tuple(discs), supports=tuple(supports),
                  damping=damping, beam=beam)
    return rotor, journals


def load_journals(path: str | Path) -> tuple[Rotor, dict[int, JournalBearing]]:
    """Read a rotor file's journal bearings, loads resolved, untabulated (:func:`journals_from_dict`); errors as
    :func:`load_rotor`'s."""
    path = Path(path)
    doc = read_document(path)
    try:
        rotor, journals = journals_from_dict(doc, default_name=path.stem)
    except RotorInputError as err:
        raise RotorFileError(f"{path}: {err}") from None
    check_plausible(rotor, str(path))
    for i, bearing in journals.items():
        check_journal(bearing, f"{path}: support {i + 1}")
    return rotor, journals


def read_document(path: Path, what: str = "", error: type[InputError] | None = None) -> dict:
    """The parsed TOML of ``path``; a file that cannot be read or is not TOML is one line naming it (``what``
    names the file's role in the message; ``error``: the exception class, default :class:`RotorFileError`)."""
    error = error or RotorFileError
    try:
        return tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as err:
        raise error(f"{path}: cannot read{' ' + what if what else ''}: {err.strerror or err}") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as err:
        raise error(f"{path}: invalid TOML: {err}") from None


def load_rotor(path: str | Path, speed_range=None) -> Rotor:
    """Read a rotor file (``speed_range``: see :func:`rotor_from_dict`).

    Raises
    ------
    RotorFileError
        One line naming the file, the item and the key.

    Warns
    -----
    RotorWarning
        For each value that is valid but implausible (:mod:`rotorsim.plausibility`).
    """
    path = Path(path)
    doc = read_document(path)
    try:
        rotor = rotor_from_dict(doc, default_name=path.stem, speed_range=speed_range)
    except RotorInputError as err:
        raise RotorFileError(f"{path}: {err}") from None
    check_plausible(rotor, str(path))
    return rotor


def _fmt(value: Any) -> str:
    if isinstance(value, tuple):
        return "[" + ", ".join(_fmt(x) for x in value) + "]"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, float):
        return repr(value) if math.isfinite(value) else str(value)
    return str(value)


def _material_inline(m: Material) -> str:
    shear = "".join(f", {k} = {_fmt(v)}" for k, v in (("nu", m.nu), ("G", m.G)) if v is not None)
    return f"{{ E = {_fmt(m.E)}, rho = {_fmt(m.rho)}{shear} }}"


def _bearing_lines(b: BearingTable) -> list[str]:
    lines = [f"speed = {_fmt(b.speed)}"] if b.speed else []
    return lines + [f"{name} = {_fmt(getattr(b, name))}" for name in COEFFICIENTS]


def rotor_to_toml(rotor: Rotor) -> str:
    """The rotor as a TOML document that :func:`load_rotor` reads back to an equal rotor."""
    lines = [f"name = {_fmt(rotor.name)}", ""]
    for s in rotor.sections:
        lines += ["[[section]]", f"length = {_fmt(s.length)}", f"elements = {s.elements}"]
        if s.side is not None:
            lines.append(f"side = {_fmt(s.side)}")
        else:
            lines.append(f"diameter = {_fmt(s.diameter)}")
            if s.inner_diameter:
                lines.append(f"inner_diameter = {_fmt(s.inner_diameter)}")
        if s.shear_coefficient is not None:
            lines.append(f"shear_coefficient = {_fmt(s.shear_coefficient)}")
        lines += [f"material = {_material_inline(s.material)}", ""]
    for d in rotor.discs:
        lines += ["[[disc]]", f"at = {_fmt(d.at)}", f"mass = {_fmt(d.mass)}", f"Id = {_fmt(d.Id)}",
                  f"Ip = {_fmt(d.Ip)}", ""]
    for sup in rotor.supports:
        if sup.journal is not None:
            spec = sup.journal.bearing
            lines += ["[[support]]", f"at = {_fmt(sup.at)}", 'type = "journal"']
            lines += [f"{key} = {_fmt(value)}" for key, value in spec.as_dict().items()
                      if value is not None and key not in ("speeds", "grid", "lubricant", "temperature")]
            lines += [f"grid = [{spec.grid[0]}, {spec.grid[1]}]",
                      f"speeds = {_fmt(tuple(float(v) for v in sup.journal.speeds))}", ""]
            continue
        lines += ["[[support]]", f"at = {_fmt(sup.at)}", f"type = {_fmt(sup.type)}"]
        if sup.type == "spring":
            lines += [f"k = {_fmt(sup.k)}", f"c = {_fmt(sup.c)}"]
        if sup.bearing is not None:
            lines += _bearing_lines(sup.bearing)
        if sup.type == "amb":
            lines += [f"kp = {_fmt(sup.kp)}", f"kd = {_fmt(sup.kd)}", f"ks = {_fmt(sup.ks)}"]
            lines += [f"{k} = {_fmt(getattr(sup, k))}" for k in ("sample_period", "lowpass") if getattr(sup, k)]
        lines.append("")
    lines += ["[damping]", f"alpha = {_fmt(rotor.damping.alpha)}", f"beta = {_fmt(rotor.damping.beta)}", ""]
    b = rotor.beam
    lines += ["[beam]", f"theory = {_fmt(b.theory)}", f"shear_coefficient = {_fmt(b.shear_coefficient)}",
              f"rotary_inertia = {'true' if b.rotary_inertia else 'false'}", f"element = {_fmt(b.element)}", ""]
    return "\n".join(lines)
