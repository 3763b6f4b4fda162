"""The communication step of a package whose AMB controllers are digital (docs/cosim.md, section 7).

A digital controller samples every T (:mod:`rotorsim.amb_sampled`); its delay is physical and the sampled
system's modes are the analysis.  What the master adds is its one-step delay on the commands, which a step
T / N keeps small: the package steps at the largest T / N, N >= :data:`DIGITAL_STEPS`, not above the rotor
FMU's internal step, that is a whole number of nanoseconds (libcosim's clock) and divides T exactly, so that
every sample falls on a communication point and sees the inputs at its own instant.
"""
from __future__ import annotations

import math

from ..amb_sampled import period_of
from ..assembly import Model
from ..errors import InputError

#: A package with digital controllers steps at most T / DIGITAL_STEPS: its free decay's damping ratios are then
#: within 1 % of the sampled system's (tests/test_amb_sampled.py; 0.06 % at T / 25).
DIGITAL_STEPS = 5


def divisor_step(period: float, least: int) -> float:
    """The largest step T / N, N >= ``least``, that is a whole number of nanoseconds and divides ``period`` T
    exactly."""
    ns = round(period * 1e9)
    if abs(period * 1e9 - ns) > 1e-6 * max(ns, 1):
        raise InputError(f"the controllers' sample period {period:.6g} s is not a whole number of nanoseconds: "
                         "libcosim's steps cannot divide it")
    for n in range(least, 100 * least + 1):
        if ns % n == 0:
            return ns // n * 1e-9
    raise InputError(f"no step of whole nanoseconds divides the sample period {period:.6g} s into {least} or more "
                     "parts: give the communication step")


def digital_step(model: Model, internal_step: float) -> float:
    """The default communication step of ``model``'s package (module docstring)."""
    T = period_of(model)
    return divisor_step(T, max(DIGITAL_STEPS, math.ceil(T / internal_step - 1e-9)))
