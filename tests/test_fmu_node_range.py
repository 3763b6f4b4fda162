"""The FMU's node parameters declare what they accept (issue 10 item 6).

Reference: the rotor's own supports, read here from the rotor description (a pinned support fixes
its node's z; every other node is free): Example 2 (pinned at 0 and 0.6 m, 13 nodes) accepts
nodes 1..11; the same shaft with a third pinned support at 0.3 m (node 6) accepts 1-5 and 7-11.
Every value in the declared range must be accepted by fmi2SetInteger except the described gaps,
and a gap's error names the nearest free nodes (5 and 7).
"""
import numpy as np
import pytest
from fmpy import read_model_description

from rotorsim.assembly import assemble
from rotorsim.excitation import Unbalance
from rotorsim.fmu import FMUCallError, build_fmu
from rotorsim.fmu import variables as v
from rotorsim.fmu.slave import RotorSlave
from rotorsim.model import Material, Rotor, Section, Support

NODE_PARAMETERS = ("unbalance_node", "backward_node", "ratio_node")


def _rotor(pinned_at) -> Rotor:
    return Rotor("shaft", (Section(0.6, 12, Material(2e11, 7810.0), diameter=0.015),),
                 supports=tuple(Support(at) for at in pinned_at))


def _node_variables(path):
    return {var.name: var for var in read_model_description(str(path)).modelVariables
            if var.name in NODE_PARAMETERS}


def _free_nodes(rotor: Rotor, pinned_at) -> list[int]:
    pinned = {round(at / 0.05) for at in pinned_at}        # 12 elements of 0.05 m
    return [i for i in range(rotor.n_nodes) if i not in pinned]


def test_declared_range_is_the_free_nodes_and_all_of_it_is_accepted(tmp_path):
    """Pinned at both ends: min 1, max 11 (was 0 and 12, both rejected), no gap described; fmi2SetInteger
    accepts each of 1..11 and refuses 0 and 12 (pinned: the nearest free node named) and 13 (outside)."""
    pinned_at = (0.0, 0.6)
    rotor = _rotor(pinned_at)
    path = build_fmu(assemble(rotor), tmp_path / "r.fmu", [Unbalance(at=0.2, me=1e-4)], internal_step=1e-4)
    free = _free_nodes(rotor, pinned_at)
    for var in _node_variables(path).values():
        assert (int(var.min), int(var.max)) == (free[0], free[-1]) == (1, 11)
        assert "free nodes" not in var.description
    with RotorSlave(path) as slave:
        for node in free:
            with slave.checked():
                slave.fmu.setInteger([v.RATIO_NODE], [node])
    refused = {0: "ratio_node = 0 is a pinned node .* the nearest free node is 1",
               12: "ratio_node = 12 is a pinned node .* the nearest free node is 11",
               13: r"Expected 1 <= ratio_node <= 11 \(the free nodes\) but was 13"}
    for node, message in refused.items():     # an error ends an instance: one each
        with RotorSlave(path) as slave, pytest.raises(FMUCallError, match=message):
            with slave.checked():
                slave.fmu.setInteger([v.RATIO_NODE], [node])


def test_a_gap_is_described_and_its_error_names_the_nearest_free_nodes(tmp_path):
    """A third pinned support at 0.3 m (node 6): declared 1..11, the description says "free nodes 1-5,
    7-11 (node 6 is pinned)", and setting node 6 fails naming nodes 5 and 7."""
    pinned_at = (0.0, 0.3, 0.6)
    rotor = _rotor(pinned_at)
    path = build_fmu(assemble(rotor), tmp_path / "r.fmu", [Unbalance(at=0.2, me=1e-4)], internal_step=1e-4)
    assert np.array_equal(_free_nodes(rotor, pinned_at), [*range(1, 6), *range(7, 12)])
    for var in _node_variables(path).values():
        assert (int(var.min), int(var.max)) == (1, 11)
        assert var.description.endswith("; free nodes 1-5, 7-11 (node 6 is pinned)")
    with RotorSlave(path) as slave:
        with pytest.raises(FMUCallError, match="the nearest free nodes are 5 and 7"):
            with slave.checked():
                slave.fmu.setInteger([v.BACKWARD_NODE], [6])


def test_the_direct_hot_calls_still_raise_with_the_fmus_message(tmp_path):
    """fmi2DoStep and fmi2GetReal go to the library directly (rotorsim/fmu/slave.py), not through fmpy's
    wrapper: a refused step (communicationStepSize <= 0, which the FMU rejects) and an unknown value
    reference still raise FMUCallError naming the function and carrying what the FMU logged."""
    path = build_fmu(assemble(_rotor((0.0, 0.6))), tmp_path / "r.fmu", [Unbalance(0.2, 1e-4)], internal_step=1e-5)
    with RotorSlave(path) as slave:
        slave.initialize(0.0, 1.0, 100.0, 0.0)
        with pytest.raises(FMUCallError, match="fmi2DoStep") as info, slave.checked():
            slave.step(0.0, -1e-3)
        assert any("communicationStepSize > 0" in m for m in info.value.messages), info.value.messages
    with RotorSlave(path) as slave:
        slave.initialize(0.0, 1.0, 100.0, 0.0)
        with pytest.raises(FMUCallError, match="fmi2GetReal"), slave.checked():
            slave.reader([999_999]).read()
