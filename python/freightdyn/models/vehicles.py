"""The built-in vehicles by name, as the core builds them.

``vehicle("ln-hopper", 6, "17dof")`` builds one; :func:`built_in_vehicles` lists them. Freight cars
(``ln-hopper``, ``flat-car``) take one of the models of :data:`freightdyn.models.freight.MODELS`;
the validation cases (``restrained-wheelset``, ``rigid-truck``, ``interconnected-truck``,
``cooperrider``) have no model variants.
"""

from __future__ import annotations

import json
from dataclasses import dataclass

from freightdyn import _core
from freightdyn.errors import InvalidInputError
from freightdyn.models.description import Model

__all__ = ["BuiltInVehicle", "built_in_vehicles", "vehicle"]


@dataclass(frozen=True)
class BuiltInVehicle:
    """One built-in vehicle.

    Attributes:
        name: the name :func:`vehicle` takes.
        description: what it is.
        configurations: number of configurations (numbered from 1).
        freight_car: whether it is built as one of the freight-car models.
    """

    name: str
    description: str
    configurations: int
    freight_car: bool


def built_in_vehicles() -> tuple[BuiltInVehicle, ...]:
    """The built-in vehicles."""
    return tuple(BuiltInVehicle(*row) for row in _core.vehicle_list())


def vehicle(name: str, config: int = 1, model: str | None = None) -> Model:
    """Build the built-in vehicle ``name`` in configuration ``config``.

    ``model`` is one of ``5dof`` ... ``23dof`` for a freight car (default ``9dof``) and must be
    left out for the others. Raises :class:`~freightdyn.errors.InvalidInputError` for an unknown
    vehicle, configuration or model.
    """
    if isinstance(config, bool) or not isinstance(config, int) or config < 1:
        raise InvalidInputError(f"config must be an integer >= 1, got {config!r}")
    known = {v.name: v for v in built_in_vehicles()}
    v = known.get(name)
    if model is None:
        model = "9dof" if v is not None and v.freight_car else ""
    return Model.from_dict(json.loads(_core.vehicle_build(name, config, model)))
