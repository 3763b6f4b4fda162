"""Order tracking on rotors with anisotropic bearings, against the exact harmonic solution of the (z, conj z)
system (docs/diagnostics.md, section 2): an unbalance drives a backward 1X part too."""
import numpy as np
import pytest

from rotorsim.assembly import assemble, directional_matrices
from rotorsim.diagnostics import track_run
from rotorsim.excitation import Unbalance
from rotorsim.fmu.master import FMUEngine
from rotorsim.io import load_rotor
from rotorsim.model import Damping
from rotorsim.profiles import SpeedProfile
from rotorsim.simulation import RunRequest
from rotorsim.synchronous import synchronous_critical_speeds

CASE = "verification/cases/two-disc-anisotropic.toml"
ME, AT = 1e-4, 0.25
OMEGA_H = 7.5e-3


def exact_unbalance(model, speed, at=AT, me=ME):
    """Z+ and Z- (per free DOF) of z = Z+ e^{j W t} + Z- e^{-j W t}, the steady response to an unbalance
    me W^2 e^{j W t}: substituting it into M z'' + (C_f - j W G) z' + C_b conj(z)' + K_f z + K_b conj(z) = f
    (rotorsim.assembly.directional_matrices) and matching e^{+j W t} gives the dense 2x2-block system
        [[K_f - W^2 M + W^2 G + j W C_f,  K_b + j W C_b],
         [conj(K_b) + j W conj(C_b),  conj(K_f) - W^2 M - W^2 G + j W conj(C_f)]] [Z+; conj(Z-)] = [F; 0]."""
    k_f, k_b, c_f, c_b = (a.toarray() for a in directional_matrices(model, speed, warn=False))
    m, g = model.M.toarray(), model.G.toarray()
    w = speed
    system = np.block([[k_f - w**2 * m + w**2 * g + 1j * w * c_f, k_b + 1j * w * c_b],
                       [k_b.conj() + 1j * w * c_b.conj(), k_f.conj() - w**2 * m - w**2 * g + 1j * w * c_f.conj()]])
    n = model.n_dof
    force = np.zeros(2 * n, complex)
    force[model.z_dof(model.rotor.node_at(at))] = me * w**2
    x = np.linalg.solve(system, force)
    return x[:n], x[n:].conj()


def test_backward_part_exceeds_forward_between_split_critical_speeds():
    """Reference: the split synchronous critical speeds (rotorsim.synchronous: 193.6 backward-dominated,
    204.0 forward-dominated) and the exact harmonic solution above, which at disc 1 (0.25 m) has
    |Z-| > |Z+| only from about 193 to 195.8 rad/s (1 % damping: the backward band hugs the
    backward-dominated critical) and |Z+| > |Z-| at 190 and 198.  An unbalance run-up 189 -> 199
    rad/s at 1 rad/s^2 (FMU engine, omega h = 0.1) tracked at that node shows the same: backward above
    forward at 194 and 194.5 rad/s, forward above backward at 190 and 198."""
    rotor = load_rotor(CASE)
    model = assemble(rotor)
    crit = synchronous_critical_speeds(model, 2).critical
    assert [c.direction for c in crit[:2]] == ["backward", "forward"]
    low, high = crit[0].speed, crit[1].speed
    node = rotor.node_at(AT)
    dof = model.z_dof(node)
    for speed, backward_larger in ((190.0, False), (194.0, True), (194.5, True), (198.0, False)):
        forward, backward = exact_unbalance(model, speed)
        assert bool(abs(backward[dof]) > abs(forward[dof])) is backward_larger, speed
    request = RunRequest.of(model, SpeedProfile.ramp(189.0, 199.0, rate=1.0), [Unbalance(AT, ME)], 0.1 / 199.0,
                            observe=[node], sample_every=2)
    with FMUEngine() as engine:
        track = track_run(engine.run(request), node)
    for speed, backward_larger in ((190.0, False), (194.0, True), (194.5, True), (198.0, False)):
        i = int(np.argmin(np.abs(track.speed - speed)))
        f, b = abs(track.forward[i]), abs(track.backward[i])
        assert bool(b > f) is backward_larger, f"{speed} rad/s: forward {f:.3e}, backward {b:.3e} m"
        if backward_larger:
            assert low < speed < high


@pytest.mark.parametrize("speed", [150.0, 250.0])
def test_bearing_steady_state_parts_equal_exact_harmonic_solution(speed):
    """Exact reference: at constant speed on the anisotropic-bearing rotor (with alpha = 30 s^-1 so the
    start-up transient decays as e^{-15 t}; beta K on the bearings kept, so C_b != 0) the forward and
    backward 1X parts of the unbalance response at both discs equal Z+ and Z- of the dense (z, conj z)
    harmonic solution above to 1e-4 relative (FMU engine, Omega h = 0.0075; measured: forward 1.2e-5 / 2.9e-5,
    backward 2.7e-5 / 7.7e-5 at 150 / 250 rad/s, Newmark's (Omega h)^2 error: 3x smaller h gives 8x less), below and
    above the first two critical speeds."""
    rotor = load_rotor(CASE)
    rotor = rotor.with_damping(Damping(alpha=30.0, beta=rotor.damping.beta))
    model = assemble(rotor)
    nodes = [rotor.node_at(0.25), rotor.node_at(0.55)]
    request = RunRequest.of(model, SpeedProfile.constant(speed, 1.0), [Unbalance(AT, ME)], OMEGA_H / speed,
                            observe=nodes)
    with FMUEngine() as engine:
        result = engine.run(request)
    forward, backward = exact_unbalance(model, speed)
    late = result.t > 0.8
    for node in nodes:
        track = track_run(result, node)
        dof = model.z_dof(node)
        assert abs(backward[dof]) > 0.02 * abs(forward[dof])         # the backward part is no rounding noise
        for got, exact in ((track.forward, forward[dof]), (track.backward, backward[dof])):
            part = got[late & track.valid]
            assert len(part) > 500
            err = np.abs(part - exact).max() / abs(exact)
            assert err < 1e-4, f"node {node} at {speed} rad/s: relative error {err:.2e}"
