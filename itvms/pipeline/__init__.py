"""The library layer of the pipelines that the face (:mod:`itvms.app`), the sweep and the FMU path share.

* :mod:`itvms.pipeline.simulation`: config -> stiffness table -> simulation -> measured report -> logs;
* :mod:`itvms.pipeline.guards`: bounds and plausibility checks of a simulation, before the work;
* :mod:`itvms.pipeline.job`: the main job's stiffness curves, tables, figures and simulations;
* :mod:`itvms.pipeline.fmu_build`: the FMU build from a config;
* :mod:`itvms.pipeline.pool`: the one process-pool helper (spawn context, worker check, clean-up on
  interruption, progress bar).

It may import the stiffness core, :mod:`dynamics` and :mod:`fmu`, never :mod:`itvms.app`; the core
imports none of it (import contracts in ``pyproject.toml``).
"""
