"""The nonlinear wheel/rail element of a model, evaluated in Rust.

:func:`wheel_rail_forces` evaluates the force law of one wheel/rail element of a
:class:`~freightdyn.models.Model` (``crates/freightdyn-core/src/elements/wheel_rail/law.rs``:
per-wheel contact from the geometry, normal forces from the axle load, creepages with spin, creep
forces by the element's law, flange) at many wheelset states at once.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from freightdyn import _core
from freightdyn.errors import InvalidInputError

if TYPE_CHECKING:
    from freightdyn.models.description import Model

__all__ = ["WheelRailForces", "wheel_rail_forces"]


@dataclass(frozen=True)
class WheelRailForces:
    """The element's output at n states; per-contact arrays have axis 1 = (right, left).

    Attributes:
        generalised: (n, 3) generalised forces on (y, ψ, ϑ) [N, N·m, N·m].
        lateral_position: (n, 2) lateral position of each contact in the track frame [m].
        rolling_radius: (n, 2) rolling radii [m].
        contact_angle: (n, 2) contact angles [rad].
        normal_force: (n, 2) normal forces [N] (NaN without an axle load).
        creepage: (n, 2, 3) creepages ξ [-], η [-], φ [1/m].
        creep_force: (n, 2, 3) creep forces on the wheel F_x, F_y [N], M_z [N·m] (contact frame).
        semi_axes: (n, 2, 2) contact-ellipse semi-axes a, b [m] (NaN when unknown).
        flange: (n, 2) flange contact.
        lateral_force: (n, 2) lateral force of the rail on each wheel, track frame [N].
        vertical_force: (n, 2) vertical force of the rail on each wheel, upwards [N].
        l_over_v: (n, 2) lateral force towards the track centre over vertical force [-].
    """

    generalised: NDArray[np.float64]
    lateral_position: NDArray[np.float64]
    rolling_radius: NDArray[np.float64]
    contact_angle: NDArray[np.float64]
    normal_force: NDArray[np.float64]
    creepage: NDArray[np.float64]
    creep_force: NDArray[np.float64]
    semi_axes: NDArray[np.float64]
    flange: NDArray[np.bool_]
    lateral_force: NDArray[np.float64]
    vertical_force: NDArray[np.float64]
    l_over_v: NDArray[np.float64]


def _array(name: str, value: Any, columns: int) -> NDArray[np.float64]:
    a = np.ascontiguousarray(np.asarray(value, dtype=np.float64))
    if a.ndim == 1:
        a = a.reshape(1, -1)
    if a.ndim != 2 or a.shape[1] != columns:
        raise InvalidInputError(f"{name} must have shape (n, {columns}), got {np.shape(value)}")
    return a


def wheel_rail_forces(
    model: Model, element: str, states: Any, speed: float, *, track: Any | None = None
) -> WheelRailForces:
    """Forces of the wheel/rail element ``element`` of ``model`` at ``states``.

    Parameters
    ----------
    model
        The model description.
    element
        Name of one of its wheel/rail elements.
    states
        (n, 6) or (6,): y [m], ψ [rad], ϑ [rad], ẏ [m/s], ψ̇ [rad/s], ϑ̇ [rad/s] (ϑ is the
        relative wheel rotation, right wheel +ϑ/2; 0 for a rigid axle).
    speed
        Forward speed V [m/s], > 0.
    track
        (n, 4) or (4,) track inputs at the wheelset: alignment [m], alignment rate [m/s],
        cross-level (left rail over right) [m], gauge widening [m]; ``None`` for none.

    Returns
    -------
    WheelRailForces
        Generalised forces and per-contact details.

    Raises
    ------
    InvalidInputError
        Bad shapes, a non-finite state, speed ≤ 0, or a displacement beyond the geometry table.
    InvalidModelError
        The model is invalid or has no such wheel/rail element.
    """
    x = _array("states", states, 6)
    t = None if track is None else _array("track", track, 4)
    if t is not None and t.shape[0] != x.shape[0]:
        raise InvalidInputError(f"track has {t.shape[0]} rows, states has {x.shape[0]}")
    out = _core.wheel_rail_forces(model.to_json(), element, x, float(speed), t)
    return WheelRailForces(
        generalised=out["generalised"],
        lateral_position=out["lateral_position"],
        rolling_radius=out["rolling_radius"],
        contact_angle=out["contact_angle"],
        normal_force=out["normal_force"],
        creepage=out["creepage"],
        creep_force=out["creep_force"],
        semi_axes=out["semi_axes"],
        flange=out["flange"] != 0.0,
        lateral_force=out["lateral_force"],
        vertical_force=out["vertical_force"],
        l_over_v=out["l_over_v"],
    )
