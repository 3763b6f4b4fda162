"""Torque-driven run-ups: a drive's torque-speed curve, the spin speed as a state (docs/torque-drive.md)."""
