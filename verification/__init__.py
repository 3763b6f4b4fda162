"""Checks of rotorsim against published, analytic and time-domain results.

It imports rotorsim's computing modules; rotorsim's library never imports it
(only its command line does).
"""

from .agreement import Check, Report, VerificationError, verify
from .assertions import assert_agreement
from .report import format_report

__all__ = ["Check", "Report", "VerificationError", "assert_agreement", "format_report", "verify"]
