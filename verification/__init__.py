"""Checks of rotorsim against published, analytic and time-domain results.

It imports rotorsim's computing modules; rotorsim's library never imports it
(only its command line does).
"""
