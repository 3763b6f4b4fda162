"""Edge cases of the fixed-ratio solver."""
import numpy as np

from rotorsim.assembly import assemble
from rotorsim.eigen import RatioSolver
from rotorsim.model import Material, Rotor, Section, Support
from rotorsim.quadratic import SpeedSolver


def test_one_element_shaft_has_slope_only_modes():
    """A single pinned-pinned element has no free displacement: its modes are pure slope. They are
    scaled by their largest slope, and each is a root of the speed problem at Omega = n w
    (independent method: the quadratic eigenproblem) to 1e-8."""
    rotor = Rotor("one", (Section(0.5, 1, Material(2e11, 7810.0), diameter=0.02),),
                  supports=(Support(0.0), Support(0.5)))
    model = assemble(rotor)
    for n in (0.0, 1.0, -1.0):
        whirl = RatioSolver(model).solve(n, 1)
        assert len(whirl.speeds) == 1 and np.isfinite(whirl.shapes).all()
        assert np.abs(whirl.shapes).max() == 1.0
        roots = np.abs(SpeedSolver(model).roots(n * whirl.speeds[0], 4))
        assert np.min(np.abs(roots / whirl.speeds[0] - 1)) < 1e-8


def test_extremely_soft_springs_give_rigid_body_whirl_speeds_without_overflow():
    """Two springs of k N/m under a stiff shaft: the two lowest modes are its rigid bounce and rock, whose
    whirl speeds go as sqrt(k) (exact in the rigid limit; the shaft's own flexibility adds ~k / 1e5
    relative).  At k = 1e-300 the pencil's entries are near 1e300 (L = T^-1 of the stiffness root's
    triangle): the speeds are still sqrt(1e-300 / 1e-3) times those at 1e-3 N/m, by the compiled kernel
    (speeds) and by LAPACK (solve) alike, and nothing overflows (warnings are errors here)."""
    import warnings

    def lowest(k):
        rotor = Rotor("soft", (Section(0.6, 6, Material(2e11, 7810.0), diameter=0.015),),
                      supports=(Support(0.0, "spring", k=k), Support(0.6, "spring", k=k)))
        solver = RatioSolver(assemble(rotor))
        return solver.speeds([1.0, -0.5], 2), np.array([solver.solve(n, 2).speeds for n in (1.0, -0.5)])

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        reference, soft = lowest(1e-3), lowest(1e-300)
    for got, ref in zip(soft, reference, strict=True):
        np.testing.assert_allclose(got, ref * np.sqrt(1e-297), rtol=1e-6)
