"""The face of the project: command line, main job, study, sweep and validation runners.

The only layer that ties the stiffness core (:mod:`itvms`), the vibration model (:mod:`dynamics`)
and the FMU (:mod:`fmu`) together; nothing imports it (import-linter contract in ``pyproject.toml``).
Entry points: the ``itvms`` console script (:func:`itvms.app.cli.main`) and ``python -m itvms.app``.
"""
