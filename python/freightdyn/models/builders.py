"""Named model builders: classic validation cases.

Each returns a :class:`~freightdyn.models.Model` built by the Rust core
(``crates/freightdyn-core/src/model/vehicles/classic.rs``) from the one description; no builder
writes equations. Wheelsets are numbered from the front; a wheelset at x = +b ahead of a truck
centre has lateral coordinate y_truck + b·ψ_truck (x forward, y right, ψ nose-right;
docs/conventions.md).
"""

from __future__ import annotations

import json

from freightdyn import _core
from freightdyn.models.description import Model

__all__ = ["cooperrider_bogie", "defaults", "interconnected_truck", "restrained_wheelset", "rigid_truck"]


def _classic(kind: str, params: dict[str, object]) -> Model:
    given = {k: v for k, v in params.items() if v is not None}
    return Model.from_dict(json.loads(_core.vehicle_classic(kind, json.dumps(given))))


def defaults(kind: str) -> dict[str, object]:
    """The default parameters of a classic model, from the Rust core (their one source).

    Args:
        kind: ``"restrained-wheelset"``, ``"rigid-truck"``, ``"interconnected-truck"`` or
            ``"cooperrider"``.

    Returns:
        Parameter name → value, in the units the builders' docstrings give (SI).

    Raises:
        InvalidInputError: for an unknown ``kind``.
    """
    out: dict[str, object] = json.loads(_core.vehicle_classic_defaults(kind))
    return out


def restrained_wheelset(
    *,
    mass: float | None = None,
    yaw_inertia: float | None = None,
    lateral_stiffness: float | None = None,
    yaw_stiffness: float | None = None,
    f11: float | None = None,
    f22: float | None = None,
    f23: float | None = None,
    f33: float | None = None,
    conicity: float | None = None,
    rolling_radius: float | None = None,
    contact_half_spacing: float | None = None,
    gravitational_stiffness: float | None = None,
    gravitational_yaw_stiffness: float | None = None,
) -> Model:
    """Wickens' elastically restrained wheelset: lateral and yaw springs to a frame moving at V.

    An argument left at ``None`` takes the core's default (``defaults("restrained-wheelset")``).

    Args:
        mass: wheelset mass m [kg].
        yaw_inertia: wheelset yaw inertia I [kg·m²].
        lateral_stiffness: lateral restraint k_y [N/m] (0: none).
        yaw_stiffness: yaw restraint k_ψ [N·m/rad] (0: none).
        f11: longitudinal creep coefficient per wheel [N].
        f22: lateral creep coefficient per wheel [N].
        f23: lateral/spin creep coefficient per wheel [N·m].
        f33: spin creep coefficient per wheel [N·m²].
        conicity: effective conicity λ [-].
        rolling_radius: r₀ [m].
        contact_half_spacing: l [m].
        gravitational_stiffness: k_gy [N/m].
        gravitational_yaw_stiffness: k_gψ [N·m/rad].
    """
    return _classic("restrained-wheelset", dict(locals()))


def rigid_truck(
    *,
    wheelset_mass: float | None = None,
    wheelset_yaw_inertia: float | None = None,
    frame_mass: float | None = None,
    frame_yaw_inertia: float | None = None,
    half_wheelbase: float | None = None,
    f11: float | None = None,
    f22: float | None = None,
    conicity: float | None = None,
    rolling_radius: float | None = None,
    contact_half_spacing: float | None = None,
) -> Model:
    """A two-axle truck whose wheelsets are rigidly held in the frame (lateral and yaw of the truck).

    The wheelsets sit at x = ±b (``half_wheelbase`` [m]); the truck is free laterally and in yaw, so
    at high creep stiffness it hunts at Klingel's frequency with the wheelbase factor,
    ω = V·sqrt(λ/(r₀·l·(1 + b²/l²))). Masses [kg], inertias [kg·m²], creep coefficients per wheel
    [N], conicity [-], lengths [m]; an argument left at ``None`` takes the core's default
    (``defaults("rigid-truck")``).
    """
    return _classic("rigid-truck", dict(locals()))


def interconnected_truck(
    *,
    shear_stiffness: float,
    bending_stiffness: float,
    wheelset_mass: float | None = None,
    wheelset_yaw_inertia: float | None = None,
    half_wheelbase: float | None = None,
    f11: float | None = None,
    f22: float | None = None,
    conicity: float | None = None,
    rolling_radius: float | None = None,
    contact_half_spacing: float | None = None,
) -> Model:
    """Generic two-axle truck with directly interconnected wheelsets (report Figure 3-3).

    Two wheelsets (lateral, yaw) joined by a shear spring k_s [N/m] on the shear deflection
    d_s = y₁ − y₂ − b·(ψ₁ + ψ₂) and a bending spring k_b [N·m/rad] on d_b = ψ₁ − ψ₂, both zero for
    rigid-truck motion (y₁,₂ = y ± b·ψ, ψ₁ = ψ₂ = ψ). No frame mass and no restraint to the car
    body: the classic "generic truck" of the interconnection studies. An argument left at ``None``
    takes the core's default (``defaults("interconnected-truck")``).
    """
    return _classic("interconnected-truck", dict(locals()))


def cooperrider_bogie(*, flange: bool = True, creep_saturation: bool = False) -> Model:
    """The Cooperrider bogie (7 DOF), a literature validation case.

    N. K. Cooperrider, "The hunting behavior of conventional railway trucks", ASME J. Eng. Ind. 94
    (1972) 752–762, in the form used by H. Kaas-Petersen, "Chaos in a railway bogie", Acta Mechanica
    61 (1986) 89–107, and the nonlinear-dynamics work of True and co-workers: lateral and yaw of each
    wheelset, lateral, yaw and roll of the frame; conical wheels; the car body moves straight at V.
    The parameter values and their provenance are in the core's builder (from the team's
    reference notes, ``refdata/cooperrider``).

    Args:
        flange: include the flange contact as a dead-band spring (δ = 9.1 mm, k₀ = 14.6 MN/m); it
            contributes nothing to linear analysis at amplitudes inside the dead band.
        creep_saturation: saturate the creep forces by Vermeulen and Johnson's law, as the
            literature's bogie does (μ = 0.15, N = 66.82 kN per wheel, so the elements' axle load
            133.64 kN); linear Kalker creep without it. Built-in vehicle ``cooperrider``
            configuration 3 is this bogie with its flange.
    """
    return _classic("cooperrider", {"flange": bool(flange), "creep_saturation": bool(creep_saturation)})
