"""modelDescription.xml of a rotorsim FMU (FMI 2.0, co-simulation)."""
from __future__ import annotations

import xml.etree.ElementTree as ET
from datetime import UTC, datetime
from importlib.metadata import PackageNotFoundError, version

from .parameters import FMUParameters
from .variables import Variable

#: Units in SI base units (rad counts as a base unit, as FMI 2.0 allows).
UNITS = {
    "rad/s": {"rad": "1", "s": "-1"},
    "rad": {"rad": "1"},
    "s": {"s": "1"},
    "1/s": {"s": "-1"},
    "m": {"m": "1"},
    "m/s": {"m": "1", "s": "-1"},
    "m/s2": {"m": "1", "s": "-2"},
    "N": {"kg": "1", "m": "1", "s": "-2"},
    "kg.m": {"kg": "1", "m": "1"},
}

LOG_CATEGORIES = {
    "logStatusError": "why a call returned fmi2Error (always sent)",
    "logStatusDiscard": "why a call returned fmi2Discard (always sent)",
    "logCalls": "every successful call (when debug logging is on)",
}


def _real(value: float) -> str:
    return repr(float(value))


def render(variables: list[Variable], params: FMUParameters, *, guid: str, model_name: str,
           identifier: str, description: str, sources: list[str], version: str,
           extra_units: dict[str, dict[str, str]] | None = None) -> bytes:
    """The XML document, UTF-8 encoded (``extra_units``: those of a torque-driven FMU's drive, beside UNITS)."""
    root = header(guid=guid, model_name=model_name, identifier=identifier, description=description,
                  sources=sources, version=version, units=UNITS | (extra_units or {}), interpolates=True)
    ET.SubElement(root, "DefaultExperiment", {"startTime": "0.0", "stepSize": _real(params.internal_step)})
    _variables(ET.SubElement(root, "ModelVariables"), variables, params)
    _structure(ET.SubElement(root, "ModelStructure"), variables)
    return document(root)


def package_version() -> str:
    """rotorsim's installed version, for an FMU's generationTool ("unknown" when not installed)."""
    try:
        return version("rotorsim")
    except PackageNotFoundError:
        return "unknown"


def header(*, guid: str, model_name: str, identifier: str, description: str, sources, version: str,
           units: dict[str, dict[str, str]], interpolates: bool) -> ET.Element:
    """The root element of a rotorsim FMU's modelDescription up to (not including) DefaultExperiment:
    the attributes, the co-simulation capabilities (shared by every model behind ``c/fmi2_*.c``),
    the source files, the units and the log categories."""
    root = ET.Element("fmiModelDescription", {
        "fmiVersion": "2.0", "modelName": model_name, "guid": guid, "description": description,
        "generationTool": f"rotorsim {version}",
        "generationDateAndTime": datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "variableNamingConvention": "flat", "numberOfEventIndicators": "0"})
    cs = ET.SubElement(root, "CoSimulation", {
        "modelIdentifier": identifier, "needsExecutionTool": "false",
        "canHandleVariableCommunicationStepSize": "true", "canInterpolateInputs": str(interpolates).lower(),
        "maxOutputDerivativeOrder": "0", "canRunAsynchronuously": "false",
        "canBeInstantiatedOnlyOncePerProcess": "false", "canNotUseMemoryManagementFunctions": "true",
        "canGetAndSetFMUstate": "true", "canSerializeFMUstate": "true",
        "providesDirectionalDerivative": "false"})
    files = ET.SubElement(cs, "SourceFiles")
    for name in sources:
        ET.SubElement(files, "File", {"name": name})
    unit_defs = ET.SubElement(root, "UnitDefinitions")
    for name, base in units.items():
        ET.SubElement(ET.SubElement(unit_defs, "Unit", {"name": name}), "BaseUnit", base)
    cats = ET.SubElement(root, "LogCategories")
    for name, text in LOG_CATEGORIES.items():
        ET.SubElement(cats, "Category", {"name": name, "description": text})
    return root


def document(root: ET.Element) -> bytes:
    """The finished tree as an indented UTF-8 XML document."""
    ET.indent(root)
    return b'<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="utf-8") + b"\n"


def real_variable(parent: ET.Element, name: str, vr: int, causality: str, unit: str, description: str,
                  start: float | None = None, minimum: str | None = None) -> None:
    """One Real ScalarVariable of a small FMU (the AMB controller's, the drive's): a parameter fixed with
    initial = "exact", the rest continuous; ``unit`` "1" (dimensionless) left out; ``start`` for an input or a
    parameter, written as repr; ``minimum`` a parameter's min."""
    attrs = {"name": name, "valueReference": str(vr), "description": description, "causality": causality,
             "variability": "fixed" if causality == "parameter" else "continuous"}
    if causality == "parameter":
        attrs["initial"] = "exact"
    body = {} if unit == "1" else {"unit": unit}
    if causality == "parameter" and minimum is not None:
        body["min"] = minimum
    if causality != "output":
        body["start"] = repr(start if start is not None else 0.0)
    ET.SubElement(ET.SubElement(parent, "ScalarVariable", attrs), "Real", body)


def _variables(parent: ET.Element, variables: list[Variable], params: FMUParameters) -> None:
    values = params.as_dict()
    for var in variables:
        attrs = {"name": var.name, "valueReference": str(var.vr), "description": var.description,
                 "causality": var.causality, "variability": var.variability}
        if var.causality == "parameter":
            attrs["initial"] = "exact"
        sv = ET.SubElement(parent, "ScalarVariable", attrs)
        body = {}
        if var.unit:
            body["unit"] = var.unit
        for bound in ("min", "max"):
            if getattr(var, bound) is not None:
                body[bound] = str(getattr(var, bound))
        if var.causality == "input":
            body["start"] = "0.0"
        elif var.causality == "parameter":
            value = values[var.name] if var.start is None else var.start
            body["start"] = str(int(value)) if var.type == "Integer" else _real(value)
        ET.SubElement(sv, var.type, body)


def _structure(parent: ET.Element, variables: list[Variable]) -> None:
    outputs = [str(i) for i, var in enumerate(variables, 1) if var.causality == "output"]
    for tag in ("Outputs", "InitialUnknowns"):
        group = ET.SubElement(parent, tag)
        for index in outputs:
            ET.SubElement(group, "Unknown", {"index": index, "dependencies": ""})


def real_fmu_description(*, guid: str, identifier: str, model_name: str, description: str, sources, version: str,
                         units: dict[str, dict[str, str]], variables, starts: dict[str, float],
                         structure: dict[str, dict[str, list[str]]], minimum: str | None = None) -> bytes:
    """The modelDescription.xml of a small Real-only FMU (the AMB controller's, the drive's).

    ``variables``: (name, value reference, causality, unit, description), in order, each written by
    :func:`real_variable` with its start from ``starts`` (0 where absent) and ``minimum``; ``structure``:
    {"Outputs": ..., "InitialUnknowns": ...}, each {output: the names it depends on}, written as 1-based indices
    into ``variables``."""
    root = header(guid=guid, model_name=model_name, identifier=identifier, description=description,
                  sources=sources, version=version, units=units, interpolates=False)
    mv = ET.SubElement(root, "ModelVariables")
    for name, vr, causality, unit, text in variables:
        real_variable(mv, name, vr, causality, unit, text, starts.get(name, 0.0), minimum=minimum)
    element = ET.SubElement(root, "ModelStructure")
    index = {name: str(i) for i, (name, *_) in enumerate(variables, 1)}
    for tag, unknowns in structure.items():
        group = ET.SubElement(element, tag)
        for name, dependencies in unknowns.items():
            ET.SubElement(group, "Unknown", {"index": index[name],
                                             "dependencies": " ".join(index[d] for d in dependencies)})
    return document(root)
