"""The rotor's polar moment of inertia about its axis: what a drive's torque accelerates.

J_p = sum over sections of rho * 2 I(x) integrated along the length (2 I is the polar second
moment of a round or square section, exact for a taper by :func:`rotorsim.quadrature.mean_along`)
+ the discs' Ip.  It is a property of the rotor's geometry, not of the mesh or the lumping scheme.

>>> from rotorsim.model import Disc, Material, Rotor, Section, Support
>>> steel = Material(2e11, 7800.0)
>>> shaft = Rotor("r", (Section(1.0, 4, steel, diameter=0.1),), (Support(0.0), Support(1.0)),
...               discs=(Disc(0.5, 10.0, 0.1, 0.2),))
>>> round(polar_inertia(shaft), 6)     # 7800 pi 0.1^4 / 32 + 0.2
0.276576
"""
from __future__ import annotations

from .model import Rotor
from .quadrature import mean_along


def polar_inertia(rotor: Rotor) -> float:
    """J_p (kg m^2) of the shaft and the discs."""
    shaft = sum(s.material.rho * 2 * mean_along(s.inertia_at) * s.length for s in rotor.sections)
    return float(shaft + sum(d.Ip for d in rotor.discs))
