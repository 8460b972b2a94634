"""The vibration models of the gear pair and their registry (``docs/model/dynamics.md`` section 4).

One module per model (:mod:`~dynamics.models.one_dof`, :mod:`~dynamics.models.six_dof`,
:mod:`~dynamics.models.eight_dof`), each a small :class:`~dynamics.models.base.GearModel` subclass
that describes itself as data (:meth:`~dynamics.models.base.GearModel.describe`); the shared
description types and building blocks are in :mod:`dynamics.models.spec`, the one generator of the
equations in :mod:`dynamics.models.base`. :data:`MODELS` maps each name (the values of
``dynamics.model``) to its class, like ``scipy.integrate._ivp``'s ``METHODS``; adding a model is
one module plus one entry here (plus its C file ``fmu/c/models/<name>.c``): the numbered contract
of ``docs/model/dynamics.md`` section 4.7.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from dynamics.models.base import GearModel
from dynamics.models.eight_dof import EightDofModel
from dynamics.models.one_dof import OneDofModel
from dynamics.models.six_dof import SixDofModel
from dynamics.models.spec import (  # noqa: F401 (re-exported: MODEL_TYPES)
    BACK,
    DRIVE,
    GAP,
    LINEAR,
    MODEL_TYPES,
    REGIMES,
    ModelSpec,
    Segment,
    Signal,
    SpeedRamp,
)
from dynamics.params import DynamicsParameters
from itvms.errors import ConfigError

__all__ = [
    "MODELS",
    *MODEL_TYPES,
    "model_class",
    "model_spec",
    "GearModel",
    "OneDofModel",
    "SixDofModel",
    "EightDofModel",
    "make_model",
    "linear_natural_frequencies",
]

#: the vibration models by name (the values of ``dynamics.model``, in the order of its declaration)
MODELS: dict[str, type[GearModel]] = {
    OneDofModel.name: OneDofModel,
    SixDofModel.name: SixDofModel,
    EightDofModel.name: EightDofModel,
}


def model_class(name: str) -> type[GearModel]:
    """The class registered as ``name`` in :data:`MODELS`.

    Parameters
    ----------
    name : str
        A key of :data:`MODELS`.

    Returns
    -------
    type
        The model class.

    Raises
    ------
    ConfigError
        ``name`` is not a registered model (the message lists them).
    """
    try:
        return MODELS[name]
    except (KeyError, TypeError):
        raise ConfigError(
            f"dynamics.model must be one of {', '.join(map(repr, MODELS))}; got {name!r}"
        ) from None


def model_spec(p: DynamicsParameters) -> ModelSpec:
    """The description of the model named by ``p.model`` (its class's ``describe(p)``).

    Parameters
    ----------
    p : dynamics.params.DynamicsParameters
        Model parameters (SI).

    Returns
    -------
    ModelSpec
        The description (matrices in SI).
    """
    return model_class(p.model).describe(p)


def make_model(params: DynamicsParameters, table: Any, ramp: SpeedRamp | None = None) -> GearModel:
    """The model named by ``params.model`` (a key of :data:`MODELS`) for ``table``.

    Parameters
    ----------
    params : DynamicsParameters
        Model parameters, SI.
    table : itvms.table.StiffnessTable
        Mesh stiffness ``k(theta[, F])``, N/m.
    ramp : SpeedRamp, optional
        A linear run-up of the nominal motion (rad/s^2 from ``t0`` s).

    Returns
    -------
    GearModel
    """
    return model_class(params.model)(params, table, ramp)


def linear_natural_frequencies(params: DynamicsParameters, k: float | None = None) -> np.ndarray:
    """Undamped natural frequencies of the linearised model named by ``params.model``, Hz, ascending.

    The same numbers as :meth:`GearModel.natural_frequencies` without a stiffness table: the linear
    mass and stiffness matrices depend on the parameters only (mesh stiffness ``k`` N/m, default
    ``params.k_mean``). Used to mark the modes on spectra.

    Parameters
    ----------
    params : dynamics.params.DynamicsParameters
        Model parameters (SI).
    k : float, optional
        Mesh stiffness, N/m (default ``params.k_mean``).

    Returns
    -------
    numpy.ndarray
        The natural frequencies, Hz.
    """
    return model_spec(params).natural_frequencies(params.k_mean if k is None else k)
