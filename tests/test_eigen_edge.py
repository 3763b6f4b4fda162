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
