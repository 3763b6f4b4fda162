"""For users' own test suites: assert that a rotor's eigen and time-domain results agree."""
from __future__ import annotations

from rotorsim.model import Rotor

from .agreement import DEFAULT_TOLERANCE_PCT, Report, verify
from .report import format_report


def assert_agreement(rotor: Rotor, modes: int = 2, ratios=(1.0, -1.0), tolerance_pct: float = DEFAULT_TOLERANCE_PCT,
                     scheme: str = "consistent", reference: str = "same", engine=None) -> Report:
    """Verify by run-ups and raise ``AssertionError`` with the predicted-vs-observed table if a check fails.

    Returns the report when every check passes.
    """
    report = verify(rotor, scheme=scheme, modes=modes, ratios=ratios, reference=reference,
                    tolerance_pct=tolerance_pct, engine=engine)
    if not report.passed:
        raise AssertionError("eigen and time-domain critical speeds disagree:\n" + format_report(report))
    return report
