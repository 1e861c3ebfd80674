"""Parameter presets (SI): the L&N hopper, the flat car, the report's linearisation cases.

The presets are built by the Rust core (``crates/freightdyn-core/src/model/vehicles/presets.rs``,
where every value stands with its source or derivation beside it), so Python and the Rust
benchmarks use the same cars; this module hands them over as :class:`FreightCarParams`.

**No public table of the L&N test car's parameters is known.** The report (FRA/ORD-81/47) names the
car (a Louisville & Nashville 80-ton open hopper on 70-ton ASF Ride Control trucks), the eight test
configurations of its Table 4-1 and a few facts (33 in wheels, a 6 in axle, 83.4 ton lading, side
bearing preloads of 0, 2000 and 6000 lb, a truck stiffener, dry or lubricated centerplates, new AAR
1:20 or CN "Profile A" wheels). Everything else is a *representative* value assembled from standard
North-American freight-car practice and physical reasoning: use these presets to exercise the
models and to compare model variants, not as measured data.

Wheel/rail parameters of the **new AAR 1:20 wheels** come from the contact geometry of the built-in
parametric ``CONE_1_20`` wheel on the ``CROWNED_RAIL`` head (both labelled approximations in
:mod:`freightdyn.profiles`) on standard gauge with North-American gauge height, through
:func:`wheelset_from_geometry`: the constraint functions go with the wheelset and the models'
linearisation takes their describing functions at its operating amplitude; creep coefficients from
Hertz contact and Kalker's coefficients. The table spans ±15 mm, so that the default Gaussian
linearisation (RMS 1/8 in, read over ±4σ) and sinusoidal amplitudes up to 15 mm can be evaluated.
For the worn **CN "Profile A"** (no public definition at hand) the conicity is assumed (0.2).

The friction of the trucks: the wedges (lateral, roll and warp), the centerplate and the side
bearings are Jenkins elements (a stick stiffness in series with the slider); the lateral wedges'
break-out follows the wedge load, which the body roll changes through the spring nests. The
stiffnesses and their reasoning are in ``docs/validation/stability.md`` ("Friction elements").
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from freightdyn import _core, geometry
from freightdyn.errors import InvalidInputError
from freightdyn.models.description import Linearization, Operating
from freightdyn.models.freight import FreightCarParams, WheelsetParams, _wheelset_from_dict

__all__ = [
    "LN_HOPPER_CONFIGURATIONS",
    "NORTH_AMERICAN_TRACK",
    "LinearisationCase",
    "flat_car",
    "ln_hopper",
    "report_cases",
    "wheelset_from_geometry",
]

WHEEL_RADIUS = 0.4191  # [m] 33 in wheels (report)
WHEELSET_MASS = 1120.0  # [kg] 33 in wheels on a 6 x 11 in journal axle, about 2470 lb (typical)
WHEELSET_YAW_INERTIA = 545.0  # [kg m²] two 340 kg wheels at ±0.75 m plus a 440 kg, 2.1 m axle
WHEEL_POLAR_INERTIA = 36.0  # [kg m²] 340 kg wheel, r = 0.419 m, rim-heavy disc (≈0.6 m r²)
AXLE_TORSIONAL_STIFFNESS = 2.8e6  # [N m/rad] G·J/L, 6 in axle (report), L ≈ 1.5 m between hubs
LINEARISATION_AMPLITUDE = _core.LINEARIZATION_DEFAULT_AMPLITUDE  # [m] 1/8 in (the Rust default)


def _configurations() -> dict[int, tuple[str, float, float, bool, str]]:
    wheels = {"cn_a": "CN A", "new": "new"}
    return {
        i + 1: (wheels[c["wheels"]], c["lading"], c["side_bearing_preload"], c["stiffener"], c["centerplate"])
        for i, c in enumerate(json.loads(_core.vehicle_ln_configurations()))
    }


#: Table 4-1 of the report: (wheels, lading [short ton], side-bearing preload [lbf], stiffener,
#: centerplate).
LN_HOPPER_CONFIGURATIONS: dict[int, tuple[str, float, float, bool, str]] = _configurations()

#: Standard gauge with the North-American gauge height (5/8 in), upright rails, 33 in wheels with
#: the AAR flange-back spacing of 53 1/4 in (the presets' track in the core).
NORTH_AMERICAN_TRACK = geometry.Track(
    gauge=1.435, gauge_height=0.015875, cant=0.0, flange_back_distance=1.35255, nominal_radius=WHEEL_RADIUS
)

#: Table columns the core reads in :func:`wheelset_from_geometry`.
_COLUMNS = (
    "y",
    "delta_r",
    "delta_angle_difference",
    "roll",
    "gravitational_force_per_load",
    "gravitational_stiffness_yaw",
    "r_left",
    "r_right",
    "track_contact_y_left",
    "track_contact_y_right",
    "wheel_curvature_rolling_left",
    "wheel_curvature_left",
    "rail_curvature_left",
)


def wheelset_from_geometry(
    table: geometry.GeometryTable,
    *,
    axle_load: float,
    amplitude: float = LINEARISATION_AMPLITUDE,
    mass: float = WHEELSET_MASS,
    yaw_inertia: float = WHEELSET_YAW_INERTIA,
    wheel_polar_inertia: float = WHEEL_POLAR_INERTIA,
    axle_torsional_stiffness: float = AXLE_TORSIONAL_STIFFNESS,
    tabulated: bool = True,
) -> WheelsetParams:
    """Wheelset parameters from a wheel/rail constraint table, linearised at ``amplitude`` [m].

    Computed by the core: conicity by harmonic linearisation of Δr at amplitude A; lateral
    gravitational stiffness: axle load W [N] times the describing function of the lateral
    gravitational force per load; slopes of the contact-angle difference and of the roll: their
    describing functions at A; yaw gravitational stiffness: W times its centred value; rolling
    radius and contact spacing at the row nearest y = 0; creep coefficients (f11, f22, f23, f33)
    from Hertz contact with the principal curvatures there at the wheel load W/2. With
    ``tabulated`` the constraint functions themselves go with the wheelset. ``mass`` [kg],
    ``yaw_inertia`` and ``wheel_polar_inertia`` [kg·m²], ``axle_torsional_stiffness`` [N·m/rad].
    """
    order = np.argsort(np.asarray(table["y"], dtype=np.float64))
    cols = {c: [float(v) for v in np.asarray(table[c], dtype=np.float64)[order]] for c in _COLUMNS}
    body = {
        "mass": mass,
        "yaw_inertia": yaw_inertia,
        "wheel_polar_inertia": wheel_polar_inertia,
        "axle_torsional_stiffness": axle_torsional_stiffness,
    }
    text = _core.vehicle_wheelset_from_geometry(
        json.dumps(cols), float(axle_load), float(amplitude), json.dumps(body), bool(tabulated)
    )
    return _wheelset_from_dict(json.loads(text))


def _car(name: str, config: int, count: int) -> FreightCarParams:
    if isinstance(config, bool) or not isinstance(config, int) or not 1 <= config <= count:
        raise InvalidInputError(f"{name} configuration must be 1..{count}, got {config!r}")
    return FreightCarParams.from_json(_core.vehicle_car_params(name, config))


def ln_hopper(config: int = 6) -> FreightCarParams:
    """The L&N 80-ton open hopper on 70-ton Ride Control trucks in configuration 1–8 (Table 4-1)."""
    return _car("ln-hopper", config, len(LN_HOPPER_CONFIGURATIONS))


def flat_car(loaded: bool = False) -> FreightCarParams:
    """A 70-ton flat car on the same trucks: long, low and torsionally soft (representative)."""
    return _car("flat-car", 2 if loaded else 1, 2)


@dataclass(frozen=True)
class LinearisationCase:
    """A set of equivalent linear parameters, as the report's three cases for configuration 6.

    Attributes:
        name: ``"a"``, ``"b"`` or ``"c"``.
        description: what the case stands for.
        linearization: amplitude and frequency of every nonlinear element (friction, clearances
            and, for wheelsets with tabulated geometry, the wheel/rail constraint functions).
        conicity: effective conicity imposed on the wheelsets [-], or ``None`` to keep the
            geometry's own value at the case's amplitude.
    """

    name: str
    description: str
    linearization: Linearization
    conicity: float | None = None

    def to_dict(self) -> dict[str, Any]:
        """The case as plain data (the core's exchange format)."""
        return {
            "name": self.name,
            "description": self.description,
            "linearization": json.loads(self.linearization.to_json()),
            "conicity": self.conicity,
        }

    def apply(self, params: FreightCarParams) -> FreightCarParams:
        """The car with the case's conicity (the other geometry gains kept at its amplitude)."""
        if self.conicity is None:
            return params
        text = _core.vehicle_apply_case(json.dumps(self.to_dict()), params.to_json())
        return FreightCarParams.from_json(text)


def _linearization(d: dict[str, Any]) -> Linearization:
    return Linearization(
        excitation=d["excitation"],
        amplitude=float(d["amplitude"]),
        frequency=float(d["frequency"]),
        elements={k: Operating(**v) for k, v in d.get("elements", {}).items()},
    )


def report_cases(
    *,
    nominal_amplitude: float = LINEARISATION_AMPLITUDE,
    nominal_frequency: float = 2.0,
    small_amplitude: float = 0.79375e-3,
    low_frequency: float = 1.0,
    high_conicity: float = 0.2,
) -> dict[str, LinearisationCase]:
    """The report's three linearisation cases (FRA/ORD-81/47, ch. 5, Figure 5-1).

    The report names them — (a) nominal amplitudes and frequency, (b) small amplitudes and low
    frequency, (c) small amplitudes, low frequency and high conicity — without their numbers; the
    defaults here are ours: (a) 1/8 in at 2 Hz, (b) 1/32 in at 1 Hz, (c) as (b) with λ = 0.2 (a
    worn-wheel value). Amplitudes [m], frequencies [Hz], conicity [-]; all can be changed.
    """
    options = {
        "nominal_amplitude": nominal_amplitude,
        "nominal_frequency": nominal_frequency,
        "small_amplitude": small_amplitude,
        "low_frequency": low_frequency,
        "high_conicity": high_conicity,
    }
    for k, v in options.items():
        if not math.isfinite(v):
            raise InvalidInputError(f"{k} must be finite, got {v!r}")
    cases = json.loads(_core.vehicle_report_cases(json.dumps(options)))
    return {
        c["name"]: LinearisationCase(
            c["name"], c["description"], _linearization(c["linearization"]), c.get("conicity")
        )
        for c in cases
    }
