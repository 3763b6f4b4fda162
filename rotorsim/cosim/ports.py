"""A rotor whose AMB supports are left to other FMUs: the model behind a rotor FMU with ports.

An ``amb`` support acts in the eigen analysis as its equivalent spring
(k = kp - ks, c = kd on the node's z).  In a co-simulated system the
controller FMU supplies that force through a port, so the rotor FMU must not
hold the spring too: :func:`without_ambs` removes each AMB's k from K and its
c from C and returns the ports' nodes.  Everything else stays, Rayleigh damping
included: C keeps beta K of the full model, so rotor + controllers equal the
equivalent model exactly, up to the coupling's delay (docs/cosim.md).

Examples
--------
>>> from rotorsim.io import load_rotor
>>> from rotorsim.assembly import assemble
>>> model = assemble(load_rotor("verification/cases/two-disc-amb.toml"))
>>> free, nodes = without_ambs(model)
>>> nodes, float(model.K[0, 0] - free.K[0, 0])
([0, 16], 2000000.0)
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import scipy.sparse as sp

from ..assembly import Model
from ..model import Support


def amb_supports(model: Model) -> list[tuple[int, Support]]:
    """(node, support) of every AMB of the model's rotor, left to right."""
    rotor = model.rotor
    return sorted((rotor.node_at(s.at), s) for s in rotor.supports if s.type == "amb")


def force_columns(model: Model, ambs, doubled: bool) -> list[tuple[int, Support]]:
    """(row, support) of each AMB's force in the equations of motion: its z DOF, and in the (z, conj z) form
    (``doubled``) its conj z row too (``ambs``: (node, support) pairs; their nodes move)."""
    columns = [(int(model.z_dof(node)), s) for node, s in ambs]       # type: ignore[arg-type]
    return columns + [(model.n_dof + dof, s) for dof, s in columns] if doubled else columns


def without_ambs(model: Model) -> tuple[Model, list[int]]:
    """The model without its AMBs' equivalent springs and dampers, and the AMBs' nodes (the ports)."""
    ambs = amb_supports(model)
    dofs = np.array([model.z_dof(node) for node, _ in ambs], dtype=int)
    n = model.n_dof

    def minus(matrix, values):
        d = np.zeros(n)
        d[dofs] = values
        return sp.csr_array(matrix - sp.diags_array(d))

    K = minus(model.K, [s.equivalent_k for _, s in ambs])
    C = minus(model.C, [s.equivalent_c for _, s in ambs])
    return replace(model, K=K, C=C), [node for node, _ in ambs]
