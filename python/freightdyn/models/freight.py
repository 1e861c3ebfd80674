"""The report's hierarchy of lateral freight-car models (Table 2-1), built from one description.

The builders are Rust's (``crates/freightdyn-core/src/model/vehicles``), so Python and the Rust
benchmarks build the same vehicles: this module holds the parameter classes and hands them to the
core as JSON; every builder assembles a :class:`~freightdyn.models.Model` from bodies and connection
elements, none writes an equation. The family, after Law & Cooperrider (FRA/ORD-81/47, Table 2-1):

============  =====================================================================================
model         degrees of freedom
============  =====================================================================================
``5dof``      half car: one roller-bearing truck (lateral, yaw, warp); half car body (lateral, roll)
``9dof``      full car: two roller-bearing trucks (lateral, yaw, warp); body (lateral, yaw, roll)
``11dof``     half car: one generalized truck (each wheelset lateral, yaw, axle torsion; frame
              lateral, warp, yaw); half body (lateral, roll)
``17dof``     full car: two generalized trucks (each wheelset lateral, yaw; frame lateral, warp, yaw);
              body (lateral, yaw, roll)
``19dof``     17 DOF with a two-mass car body: lateral, yaw, roll, lateral bending, torsion
``23dof``     19 DOF plus axle torsion of all four wheelsets
============  =====================================================================================

Also :func:`flexible_wheelset` (3 DOF: lateral, yaw, relative wheel rotation; report Figure 3-1).

Kinematics (x forward, y right, z down, ψ nose-right, φ right side down; ``docs/conventions.md``):

* **Roller-bearing truck** (5, 9 DOF): the wheelsets are held square in the side frames; a wheelset
  at x = ±b in the truck has lateral y_t ± b·ψ_t and yaw ψ_t + θ, where θ is the truck warp (the
  side frames translating longitudinally against each other, the parallelogram mode). Warp inertia:
  both wheelsets' yaw inertia plus the side frames' longitudinal mass at ±d_sf, with the same
  coupling to the truck yaw.
* **Generalized truck** (11, 17, 19, 23 DOF): each wheelset has its own lateral and yaw, tied to the
  frame (side frames) by primary lateral and yaw stiffnesses on y_w − y_f − x_w·ψ_f and
  ψ_w − ψ_f − θ_f. As those stiffnesses grow it becomes the roller-bearing truck.
* **Truck to car body**: the bolster moves with the body laterally; the lateral suspension (side
  frame swing and spring-nest shear, with the friction wedges) acts on
  y_body(x_t) − h·φ_body − y_truck, where y_body(x_t) is the body's lateral displacement above the
  truck and h the height of the centerplate below the body's centre of gravity. The centerplate
  friction moment and the side bearings act on the relative yaw ψ_body − ψ_truck; the spring nests'
  roll stiffness on the body roll.
* **Two-mass car body** (19, 23 DOF): two halves hinged at the body centre, each of mass m/2 with its
  centre at ±a; coordinates y (hinge), ψ (mean yaw), φ (mean roll), β (bending: ψ_front = ψ + β,
  ψ_rear = ψ − β) and τ (torsion: φ_front = φ + τ, φ_rear = φ − τ). Bending and torsion springs act on
  the halves' relative yaw 2β and relative roll 2τ.
* **Axle torsion**: the wheels' relative rotation ϑ (right wheel +ϑ/2), generalised inertia I_wy/2 with
  I_wy the polar inertia of one wheel, axle torsional stiffness on ϑ.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, fields, replace
from typing import Any

from freightdyn import _core
from freightdyn.errors import InvalidInputError
from freightdyn.models.description import Model, WheelRailGeometry

__all__ = [
    "MODELS",
    "CarBodyParams",
    "FreightCarParams",
    "TruckParams",
    "WheelsetParams",
    "build",
    "flexible_wheelset",
]


@dataclass(frozen=True)
class WheelsetParams:
    """One wheelset and its wheel/rail contact.

    Attributes:
        mass: wheelset mass [kg].
        yaw_inertia: yaw (and roll) moment of inertia about its centre [kg·m²].
        wheel_polar_inertia: polar moment of inertia of one wheel about the axle [kg·m²].
        axle_torsional_stiffness: torsional stiffness between the two wheels [N·m/rad].
        rolling_radius: centred rolling radius r₀ [m].
        contact_half_spacing: half the lateral distance of the contact points l [m].
        conicity: effective conicity λ [-].
        f11: longitudinal creep coefficient per wheel [N].
        f22: lateral creep coefficient per wheel [N].
        f23: lateral/spin creep coefficient per wheel [N·m].
        f33: spin creep coefficient per wheel [N·m²].
        creep_scale: factor on all creep coefficients [-].
        gravitational_stiffness: lateral gravitational stiffness k_gy [N/m].
        gravitational_yaw_stiffness: gravitational yaw stiffness k_gψ [N·m/rad] (usually < 0).
        contact_angle_slope: slope of the contact-angle difference d(δ_R − δ_L)/dy [rad/m].
        roll_slope: slope of the wheelset roll constraint dφ_w/dy [rad/m].
        geometry: tabulated constraint functions; when given, the models' linearisation takes
            conicity, gravitational stiffness and the two slopes from their describing functions at
            the operating amplitude, and the four numbers above are for information only (their
            values at the preset's amplitude). Replacing one of them with
            :meth:`FreightCarParams.with_` drops the table.
    """

    mass: float
    yaw_inertia: float
    wheel_polar_inertia: float
    axle_torsional_stiffness: float
    rolling_radius: float
    contact_half_spacing: float
    conicity: float
    f11: float
    f22: float
    f23: float = 0.0
    f33: float = 0.0
    creep_scale: float = 1.0
    gravitational_stiffness: float = 0.0
    gravitational_yaw_stiffness: float = 0.0
    contact_angle_slope: float = 0.0
    roll_slope: float = 0.0
    geometry: WheelRailGeometry | None = None


#: Wheelset fields that the tabulated geometry replaces in the linearisation.
_TABULATED = ("conicity", "gravitational_stiffness", "contact_angle_slope", "roll_slope")


@dataclass(frozen=True)
class TruckParams:
    """One three-piece truck (two side frames, a bolster, two wheelsets).

    Attributes:
        half_wheelbase: b [m].
        side_frame_mass: mass of one side frame [kg].
        side_frame_half_spacing: lateral distance of each side frame from the truck centre d_sf [m].
        frame_yaw_inertia: yaw inertia of side frames and bolster about the truck centre, without
            wheelsets [kg·m²].
        warp_stiffness: warp (side frame to bolster squaring) stiffness [N·m/rad].
        warp_friction: break-out moment of the friction wedges against warp [N·m].
        lateral_stiffness: lateral stiffness between truck (side frames) and bolster/body [N/m].
        lateral_friction: break-out force of the friction wedges in lateral [N].
        lateral_damping: viscous lateral damping, if any [N·s/m].
        roll_stiffness: roll stiffness of the spring nests under the body [N·m/rad].
        roll_friction: break-out moment of the wedges against body roll [N·m].
        centerplate_radius: centerplate bowl radius [m].
        centerplate_friction: centerplate friction coefficient μ [-] (dry ~0.3, lubricated ~0.1).
        side_bearing_preload: preload of each side bearing [N].
        side_bearing_arm: lateral distance of each side bearing from the truck centre [m].
        side_bearing_friction: side-bearing friction coefficient [-].
        primary_lateral_stiffness: wheelset-to-side-frame lateral stiffness per wheelset [N/m]
            (generalized truck only).
        primary_yaw_stiffness: wheelset-to-side-frame yaw stiffness per wheelset [N·m/rad]
            (generalized truck only).
        warp_stick_stiffness: stiffness in series with the warp friction (Jenkins element)
            [N·m/rad]; 0 for a rigid slider.
        lateral_stick_stiffness: stiffness in series with the lateral wedge friction [N/m]; 0 rigid.
        roll_stick_stiffness: stiffness in series with the roll wedge friction [N·m/rad]; 0 rigid.
        centerplate_stick_stiffness: torsional stiffness in series with the centerplate friction
            moment [N·m/rad]; 0 rigid.
        side_bearing_stick_stiffness: torsional stiffness in series with the side-bearing friction
            moment [N·m/rad]; 0 rigid.
        lateral_friction_coefficient: wedge friction coefficient μ [-] of a load-dependent lateral
            break-out (0: constant). Then each side's wedges carry N = N₀ + k_N·d, d the compression
            of that side's spring nest under body roll, and break out at
            ``lateral_friction``/2 + μ·max(N, 0).
        lateral_wedge_load: static normal load of one side's lateral wedges N₀ [N].
        lateral_wedge_load_share: k_N as a fraction of one side's nest vertical stiffness [-].
    """

    half_wheelbase: float
    side_frame_mass: float
    side_frame_half_spacing: float
    frame_yaw_inertia: float
    warp_stiffness: float
    warp_friction: float
    lateral_stiffness: float
    lateral_friction: float
    lateral_damping: float
    roll_stiffness: float
    roll_friction: float
    centerplate_radius: float
    centerplate_friction: float
    side_bearing_preload: float
    side_bearing_arm: float
    side_bearing_friction: float
    primary_lateral_stiffness: float
    primary_yaw_stiffness: float
    warp_stick_stiffness: float = 0.0
    lateral_stick_stiffness: float = 0.0
    roll_stick_stiffness: float = 0.0
    centerplate_stick_stiffness: float = 0.0
    side_bearing_stick_stiffness: float = 0.0
    lateral_friction_coefficient: float = 0.0
    lateral_wedge_load: float = 0.0
    lateral_wedge_load_share: float = 0.0


@dataclass(frozen=True)
class CarBodyParams:
    """The car body (with its lading and the bolsters, which move with it laterally).

    Attributes:
        mass: body mass with lading and bolsters [kg].
        roll_inertia: roll inertia about its centre of gravity [kg·m²].
        yaw_inertia: yaw inertia about its centre of gravity [kg·m²].
        truck_half_spacing: half the distance between truck centres L [m].
        centerplate_depth: height of the centerplates below the body's centre of gravity h [m].
        half_mass_offset: distance of each half's centre from the body centre in the two-mass
            model a [m] (about a quarter of the body length).
        bending_stiffness: stiffness against relative yaw of the two halves [N·m/rad].
        torsional_stiffness: stiffness against relative roll of the two halves [N·m/rad].
    """

    mass: float
    roll_inertia: float
    yaw_inertia: float
    truck_half_spacing: float
    centerplate_depth: float
    half_mass_offset: float
    bending_stiffness: float
    torsional_stiffness: float


@dataclass(frozen=True)
class FreightCarParams:
    """A complete freight car: car body, two identical trucks, four identical wheelsets.

    Attributes:
        name: identifier, e.g. ``"ln-hopper/6"``.
        description: what it is and where the numbers come from.
        wheelset: wheelset and contact parameters.
        truck: truck parameters.
        body: car-body parameters.
    """

    name: str
    description: str
    wheelset: WheelsetParams
    truck: TruckParams
    body: CarBodyParams

    def with_(self, **changes: object) -> FreightCarParams:
        """Copy with fields of the wheelset, truck or body replaced by name (``conicity=0.2``)."""
        ws, tr, bd = {}, {}, {}
        for key, value in changes.items():
            if key in WheelsetParams.__dataclass_fields__:
                ws[key] = value
            elif key in TruckParams.__dataclass_fields__:
                tr[key] = value
            elif key in CarBodyParams.__dataclass_fields__:
                bd[key] = value
            else:
                raise InvalidInputError(f"no parameter {key!r} in the wheelset, truck or body")
        if "geometry" not in ws and any(k in ws for k in _TABULATED):
            ws["geometry"] = None
        return replace(
            self,
            wheelset=replace(self.wheelset, **ws),  # type: ignore[arg-type]
            truck=replace(self.truck, **tr),  # type: ignore[arg-type]
            body=replace(self.body, **bd),  # type: ignore[arg-type]
        )

    def to_dict(self) -> dict[str, Any]:
        """The parameters as plain data (the core's exchange format; SI units)."""
        ws = {f.name: getattr(self.wheelset, f.name) for f in fields(WheelsetParams)}
        ws["geometry"] = None if self.wheelset.geometry is None else self.wheelset.geometry.to_dict()
        return {
            "name": self.name,
            "description": self.description,
            "wheelset": ws,
            "truck": asdict(self.truck),
            "body": asdict(self.body),
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> FreightCarParams:
        """From plain data as :meth:`to_dict` writes it."""
        return cls(
            name=str(data["name"]),
            description=str(data["description"]),
            wheelset=_wheelset_from_dict(data["wheelset"]),
            truck=TruckParams(**data["truck"]),
            body=CarBodyParams(**data["body"]),
        )

    def to_json(self) -> str:
        """The parameters as JSON text."""
        return json.dumps(self.to_dict())

    @classmethod
    def from_json(cls, text: str) -> FreightCarParams:
        """From JSON text as :meth:`to_json` writes it (and the core's presets)."""
        return cls.from_dict(json.loads(text))


def _wheelset_from_dict(data: dict[str, Any]) -> WheelsetParams:
    d = dict(data)
    g = d.pop("geometry", None)
    geometry = None
    if g is not None:

        def wheel(side: str) -> dict[str, tuple[Any, ...]] | None:
            cols = g.get(side)
            return None if cols is None else {c: tuple(v) for c, v in cols.items()}

        geometry = WheelRailGeometry(
            y=tuple(g["y"]),
            delta_r=tuple(g["delta_r"]),
            contact_angle_difference=tuple(g["contact_angle_difference"]),
            roll=tuple(g["roll"]),
            lateral_force=tuple(g["lateral_force"]),
            right=wheel("right"),
            left=wheel("left"),
        )
    return WheelsetParams(**d, geometry=geometry)


def _wheelset_json(ws: WheelsetParams) -> str:
    d = {f.name: getattr(ws, f.name) for f in fields(WheelsetParams)}
    d["geometry"] = None if ws.geometry is None else ws.geometry.to_dict()
    return json.dumps(d)


# -- the family -----------------------------------------------------------------------------------

#: The model names of Table 2-1 and their degrees of freedom.
MODELS: dict[str, int] = dict(_core.vehicle_models())


def build(params: FreightCarParams, model: str = "9dof") -> Model:
    """Build one of the report's models (``"5dof"``, ``"9dof"``, ..., ``"23dof"``) for a car."""
    if model not in MODELS:
        raise InvalidInputError(f"unknown model {model!r}; choose one of {', '.join(MODELS)}")
    return Model.from_dict(json.loads(_core.vehicle_build_car(params.to_json(), model)))


def flexible_wheelset(
    ws: WheelsetParams, *, lateral_stiffness: float, yaw_stiffness: float, name: str = "flexible_wheelset"
) -> Model:
    """The report's 3-DOF flexible wheelset: lateral, yaw and the wheels' relative rotation.

    Restrained to a frame moving at V by a lateral spring [N/m] and a yaw spring [N·m/rad]; the
    axle's torsional stiffness is ``ws.axle_torsional_stiffness`` (0 gives independently rotating
    wheels).
    """
    text = _core.vehicle_flexible_wheelset(_wheelset_json(ws), lateral_stiffness, yaw_stiffness, name)
    return Model.from_dict(json.loads(text))
