"""The library layer of the pipelines that the face (:mod:`itvms.app`), the sweep and the FMU path share.

* :mod:`itvms.pipeline.simulation`: config -> stiffness table -> simulation -> measured report -> logs;
* :mod:`itvms.pipeline.guards`: bounds and plausibility checks of a simulation, before the work;
* :mod:`itvms.pipeline.job`: the main job's stiffness curves, tables, figures and simulations;
* :mod:`itvms.pipeline.fmu_build`: the FMU build from a config.

The one process-pool helper is :mod:`itvms.pool` (in the core: the studies and the ensemble use it).

It may import the stiffness core, :mod:`dynamics` and :mod:`fmu`, never :mod:`itvms.app`; the core
imports none of it (import contracts in ``pyproject.toml``).
"""
