"""The face of the package: command-line commands and runners that tie config, stiffness, dynamics and FMU together.

Nothing in ``itvms`` (core), ``dynamics`` or ``fmu`` imports from here.
"""
