"""Vehicle models: the one model description and named builders.

:class:`Model` is the description every analysis uses (bodies with DOFs, connection elements);
:mod:`freightdyn.models.builders` builds the report's models and the classic validation cases from it.
"""

from __future__ import annotations

from freightdyn.models.description import Linearization, Model, Operating, WheelRailGeometry
from freightdyn.models.wheel_rail import WheelRailForces, wheel_rail_forces

__all__ = [
    "Linearization",
    "Model",
    "Operating",
    "WheelRailForces",
    "WheelRailGeometry",
    "wheel_rail_forces",
]
