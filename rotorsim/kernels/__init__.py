"""Compiled numerical kernels rotorsim runs in-process (built at install time, :mod:`rotorsim.clibs`)."""
