"""The model description: bodies with degrees of freedom and connection elements.

A :class:`Model` is plain data, validated and evaluated by the Rust core
(``crates/freightdyn-core/src/model``); it is saved and loaded as TOML. Every analysis works from the
same description: linear analysis from the elements' gains, quasi-linear analysis from their
describing functions, simulation from their force laws.

DOFs are named ``"<body>.<kind>"`` (kinds: ``lateral``, ``vertical``, ``yaw``, ``roll``, ``pitch``,
``warp``, ``axle_torsion``, ``bending``, ``torsion``, ``other``). An element acts along a coordinate
d = Σ cᵢ·qᵢ given as a mapping ``{dof_name: coefficient}``; its force f along d gives the
generalised forces Qᵢ = −cᵢ·f. Units are SI: translations [m], rotations [rad], inertias [kg] or
[kg·m²], stiffness [N/m] or [N·m/rad], damping [N·s/m] or [N·m·s/rad].
"""

from __future__ import annotations

import copy
import json
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from freightdyn import _core
from freightdyn._args import choice as _choice
from freightdyn._args import finite as _finite
from freightdyn._args import positive as _positive
from freightdyn.errors import InvalidInputError, InvalidModelError, PlausibilityWarning

__all__ = ["Linearization", "Model", "Operating", "WheelRailGeometry"]

FloatArray = npt.NDArray[np.float64]
Coordinate = Mapping[str, float]


@dataclass(frozen=True)
class Operating:
    """Operating point of one nonlinear element for linearisation.

    Attributes:
        amplitude: deflection amplitude X (sinusoidal) or RMS σ (Gaussian) [m] or [rad].
        frequency: angular frequency ω of the motion [rad/s].
    """

    amplitude: float | None = None
    frequency: float | None = None


@dataclass(frozen=True)
class WheelRailGeometry:
    """Wheel/rail constraint functions of one wheelset vs its lateral displacement (rigid geometry).

    Given to a wheel/rail element, they make the linearisation use their describing functions at
    the element's operating amplitude (or RMS) instead of fixed numbers: conicity N_Δr/2, the slopes
    of the contact-angle difference and of the roll, and the gravitational stiffness −N_Qy.

    Attributes:
        y: lateral displacement, strictly increasing [m]; must span ± the amplitude.
        delta_r: rolling-radius difference r_R − r_L [m].
        contact_angle_difference: δ_R − δ_L [rad].
        roll: wheelset roll φ_w, positive right side down [rad].
        lateral_force: lateral force of the rails on the wheelset from the normal loads [N].
    """

    y: tuple[float, ...]
    delta_r: tuple[float, ...]
    contact_angle_difference: tuple[float, ...]
    roll: tuple[float, ...]
    lateral_force: tuple[float, ...]
    right: Mapping[str, tuple[Any, ...]] | None = None
    left: Mapping[str, tuple[Any, ...]] | None = None

    @classmethod
    def from_table(cls, table: Any, *, axle_load: float, per_wheel: bool = False) -> WheelRailGeometry:
        """From a :class:`freightdyn.geometry.GeometryTable` at axle load ``axle_load`` [N].

        With ``per_wheel`` the table also carries each wheel's contact (rolling radius, contact
        angle, contact position relative to the wheelset centre, depth below the axle, profile
        curvatures, two-point rows), which the nonlinear element uses; the linearisation reads
        only the difference columns.
        """
        w = _finite("axle_load", axle_load)
        if w <= 0.0:
            raise InvalidInputError(f"axle_load must be > 0, got {axle_load!r}")
        order = np.argsort(np.asarray(table["y"], dtype=np.float64))

        def arr(name: str) -> FloatArray:
            return np.asarray(table[name], dtype=np.float64)[order]

        def col(name: str, scale: float = 1.0) -> tuple[float, ...]:
            return tuple(float(v) * scale for v in arr(name))

        def wheel(side: str) -> dict[str, tuple[Any, ...]]:
            z_axle = float(table.z_reference) - arr("rise")
            return {
                "rolling_radius": col(f"r_{side}"),
                "contact_angle": col(f"delta_{side}"),
                "contact_lateral": tuple(float(v) for v in arr(f"track_contact_y_{side}") - arr("y")),
                "contact_vertical": tuple(float(v) for v in arr(f"rail_contact_height_{side}") - z_axle),
                "wheel_curvature": col(f"wheel_curvature_{side}"),
                "rail_curvature": col(f"rail_curvature_{side}"),
                "two_point": tuple(bool(v > 1) for v in arr(f"n_contacts_{side}")),
            }

        return cls(
            y=col("y"),
            delta_r=col("delta_r"),
            contact_angle_difference=col("delta_angle_difference"),
            roll=col("roll"),
            lateral_force=col("gravitational_force_per_load", w),
            right=wheel("right") if per_wheel else None,
            left=wheel("left") if per_wheel else None,
        )

    def linearised(
        self, *, amplitude: float, excitation: Literal["sinusoidal", "gaussian"] = "sinusoidal"
    ) -> dict[str, float]:
        """The geometry numbers at amplitude (or RMS) ``amplitude`` [m], as the linearisation uses.

        Computed by the Rust element (``geometry_gains`` in
        ``crates/freightdyn-core/src/elements/wheel_rail/geometry.rs``). Returns ``conicity`` [-],
        ``gravitational_stiffness`` [N/m], ``contact_angle_slope`` [rad/m] and ``roll_slope``
        [rad/m].
        """
        a = _finite("amplitude", amplitude)
        lam, kg, slope, roll = _core.wheel_rail_geometry_gains(json.dumps(self.to_dict()), a, excitation)
        return {
            "conicity": lam,
            "gravitational_stiffness": kg,
            "contact_angle_slope": slope,
            "roll_slope": roll,
        }

    def to_dict(self) -> dict[str, Any]:
        """The element's ``geometry`` table."""
        out: dict[str, Any] = {
            "y": list(self.y),
            "delta_r": list(self.delta_r),
            "contact_angle_difference": list(self.contact_angle_difference),
            "roll": list(self.roll),
            "lateral_force": list(self.lateral_force),
        }
        for side, cols in (("right", self.right), ("left", self.left)):
            if cols is not None:
                out[side] = {k: list(v) for k, v in cols.items()}
        return out


@dataclass(frozen=True)
class Linearization:
    """How nonlinear elements are replaced by equivalent linear gains.

    Attributes:
        excitation: ``"sinusoidal"`` (describing functions at amplitude X) or ``"gaussian"``
            (statistical linearisation at RMS σ).
        amplitude: default deflection amplitude or RMS of every nonlinear element [m] or [rad]
            (default 1/8 in).
        frequency: default angular frequency of the motion [rad/s] (default 2 Hz).
        elements: per-element operating points by element name.
        overrides: equivalent quantities imposed in place of the elements' own, keyed
            ``"<element>.<quantity>"`` or ``"*.<quantity>"`` (every element that has it): wheel/rail
            ``conicity`` [-], ``gravitational_stiffness`` [N/m], ``contact_angle_slope`` [rad/m],
            ``roll_slope`` [rad/m]; one-coordinate elements ``stiffness`` [N/m] and ``damping``
            [N·s/m] (or per radian). The report's case (c) is ``{"*.conicity": 0.2}``.
    """

    excitation: Literal["sinusoidal", "gaussian"] = "sinusoidal"
    amplitude: float = _core.LINEARIZATION_DEFAULT_AMPLITUDE
    frequency: float = _core.LINEARIZATION_DEFAULT_FREQUENCY
    elements: Mapping[str, Operating] = field(default_factory=dict)
    overrides: Mapping[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        _choice("excitation", self.excitation, ("sinusoidal", "gaussian"))
        _positive("amplitude", self.amplitude, "m")
        _positive("frequency", self.frequency, "rad/s")

    def to_json(self) -> str:
        """Serialise for the Rust core."""
        ops = {
            name: {
                k: v for k, v in (("amplitude", op.amplitude), ("frequency", op.frequency)) if v is not None
            }
            for name, op in self.elements.items()
        }
        try:
            return json.dumps(
                {
                    "excitation": self.excitation,
                    "amplitude": self.amplitude,
                    "frequency": self.frequency,
                    "elements": ops,
                    "overrides": {k: float(v) for k, v in self.overrides.items()},
                },
                allow_nan=False,
            )
        except ValueError as exc:
            raise InvalidInputError(
                "linearisation: an element's amplitude or frequency, or an override, is not finite"
            ) from exc


class Model:
    """A vehicle model description (see the module docstring).

    Build it with :meth:`add_body` and the ``add_*`` element methods, or load one with
    :meth:`load` / :meth:`from_toml`; named builders are in :mod:`freightdyn.models.builders`.
    """

    def __init__(self, name: str, description: str = "") -> None:
        """Start an empty model called ``name``."""
        self._data: dict[str, Any] = {
            "name": name,
            "description": description,
            "bodies": [],
            "mass_coupling": [],
            "elements": [],
        }
        self._json: str | None = None
        self._compiled: _core.CompiledModel | None = None

    # -- construction ------------------------------------------------------------------------
    def add_body(self, name: str, **dofs: float | tuple[str, float]) -> Model:
        """Add a body with DOFs given as ``kind=inertia`` (e.g. ``lateral=1022.0, yaw=678.0``).

        Inertias are [kg] for translations and [kg·m²] for rotations. A DOF whose name differs from
        its kind is given as ``name=(kind, inertia)``, e.g. ``bending=("bending", 5.0e3)``.
        """
        entries = []
        for dof_name, spec in dofs.items():
            kind, inertia = spec if isinstance(spec, tuple) else (dof_name, spec)
            entry: dict[str, Any] = {"kind": kind, "inertia": _finite(f"{name}.{dof_name}", inertia)}
            if dof_name != kind:
                entry["name"] = dof_name
            entries.append(entry)
        self._data["bodies"].append({"name": name, "dofs": entries})
        return self._changed()

    def couple_mass(self, a: str, b: str, value: float) -> Model:
        """Add the symmetric mass-matrix term M[a, b] = M[b, a] += value [kg·m] or [kg·m²]."""
        self._data["mass_coupling"].append({"a": a, "b": b, "value": _finite("mass coupling", value)})
        return self._changed()

    def add_element(self, kind: str, name: str, **fields: Any) -> Model:
        """Add an element of any kind by its description fields (as in the TOML file)."""
        self._data["elements"].append({"type": kind, "name": name, **copy.deepcopy(fields)})
        return self._changed()

    def add_spring(self, name: str, deflection: Coordinate, stiffness: float) -> Model:
        """Linear spring f = k·d, k [N/m] or [N·m/rad]."""
        return self.add_element("spring", name, deflection=dict(deflection), stiffness=stiffness)

    def add_damper(self, name: str, deflection: Coordinate, damping: float) -> Model:
        """Linear damper f = c·ḋ, c [N·s/m] or [N·m·s/rad]."""
        return self.add_element("damper", name, deflection=dict(deflection), damping=damping)

    def add_coulomb_friction(self, name: str, deflection: Coordinate, break_out: float) -> Model:
        """Coulomb friction of break-out force F [N] (or moment [N·m])."""
        return self.add_element("coulomb_friction", name, deflection=dict(deflection), break_out=break_out)

    def add_clearance(self, name: str, deflection: Coordinate, gap: float, stiffness: float) -> Model:
        """Dead band of half width ``gap`` [m] with ``stiffness`` [N/m] outside it."""
        return self.add_element("clearance", name, deflection=dict(deflection), gap=gap, stiffness=stiffness)

    def add_hardening_spring(
        self, name: str, deflection: Coordinate, stiffness: float, cubic: float
    ) -> Model:
        """Hardening spring f = k·d + k₃·d³ (k [N/m], k₃ [N/m³])."""
        return self.add_element(
            "hardening_spring", name, deflection=dict(deflection), stiffness=stiffness, cubic=cubic
        )

    def add_centerplate(
        self, name: str, deflection: Coordinate, friction_coefficient: float, load: float, radius: float
    ) -> Model:
        """Centerplate friction moment, break-out (2/3)·μ·W·R [N·m] about the relative yaw."""
        return self.add_element(
            "centerplate_friction",
            name,
            deflection=dict(deflection),
            friction_coefficient=friction_coefficient,
            load=load,
            radius=radius,
        )

    def add_side_bearings(
        self, name: str, deflection: Coordinate, friction_coefficient: float, preload: float, arm: float
    ) -> Model:
        """Side-bearing pair: preload P [N] each at ±arm [m], friction moment 2·μ·P·arm [N·m]."""
        return self.add_element(
            "side_bearings",
            name,
            deflection=dict(deflection),
            friction_coefficient=friction_coefficient,
            preload=preload,
            arm=arm,
        )

    def add_wheel_rail(
        self,
        name: str,
        *,
        lateral: Coordinate,
        yaw: Coordinate,
        torsion: Coordinate | None = None,
        f11: float,
        f22: float,
        rolling_radius: float,
        contact_half_spacing: float,
        conicity: float = 0.0,
        f23: float = 0.0,
        f33: float = 0.0,
        creep_scale: float = 1.0,
        gravitational_stiffness: float = 0.0,
        gravitational_yaw_stiffness: float = 0.0,
        contact_angle_slope: float = 0.0,
        roll_slope: float = 0.0,
        geometry: WheelRailGeometry | None = None,
        contact: Mapping[str, Any] | None = None,
        position: float = 0.0,
    ) -> Model:
        """Wheel/rail forces of one wheelset (linear creep of both wheels, geometry, gravity).

        The creepages include the rolling-radius difference (conicity), the spin of the
        contact-angle difference and the lateral motion of the contact points as the wheelset
        rolls (roll constraint); the formulas are in ``crates/freightdyn-core/src/model/linear.rs``.
        The geometry is given as numbers (``conicity``, ``gravitational_stiffness``,
        ``contact_angle_slope``, ``roll_slope``) or as constraint functions (``geometry``, whose
        describing functions then replace those four, which must be left at 0).

        Args:
            name: element name.
            lateral: the wheelset's lateral coordinate y [m] as ``{dof: coefficient}``.
            yaw: the wheelset's yaw coordinate ψ [rad].
            torsion: the relative rotation of its wheels about the axle ϑ [rad] (right wheel +ϑ/2),
                for axle torsion or independently rotating wheels; ``None`` for a rigid axle.
            f11: longitudinal creep coefficient of each wheel [N].
            f22: lateral creep coefficient of each wheel [N].
            conicity: effective conicity λ [-].
            rolling_radius: centred rolling radius r₀ [m].
            contact_half_spacing: half the lateral distance of the contact points l [m].
            f23: lateral/spin creep coefficient [N·m].
            f33: spin creep coefficient [N·m²].
            creep_scale: factor on all creep coefficients [-].
            gravitational_stiffness: lateral k_gy [N/m], Q_y = −k_gy·y.
            gravitational_yaw_stiffness: k_gψ [N·m/rad], Q_ψ = −k_gψ·ψ (usually negative).
            contact_angle_slope: d(δ_R − δ_L)/dy [rad/m].
            roll_slope: dφ_w/dy [rad/m] (φ_w positive right side down; usually ≈ −λ/l).
            geometry: tabulated constraint functions (see :class:`WheelRailGeometry`).
            contact: data of the nonlinear force law, as the element's ``contact`` table
                (``creep_law`` e.g. ``{"law": "shen_hedrick_elkins"}``, ``friction_coefficient``
                [-], ``axle_load`` [N], ``material``, ``ellipse`` {a, b} [m],
                ``creep_at_ellipse``, ``flange`` {clearance [m], stiffness [N/m]}); ``None``: the
                linear element. See :func:`freightdyn.models.wheel_rail_forces`.
            position: longitudinal position of the axle in the vehicle, positive forward [m]; a
                track input reaches this wheelset (x_lead − position)/V after the leading one.
        """
        extra: dict[str, Any] = {} if torsion is None else {"torsion": dict(torsion)}
        if contact_angle_slope != 0.0:
            extra["contact_angle_slope"] = contact_angle_slope
        if roll_slope != 0.0:
            extra["roll_slope"] = roll_slope
        if geometry is not None:
            extra["geometry"] = geometry.to_dict()
        if contact is not None:
            extra["contact"] = dict(contact)
        if position != 0.0:
            extra["position"] = position
        return self.add_element(
            "wheel_rail",
            name,
            lateral=dict(lateral),
            yaw=dict(yaw),
            **extra,
            creep={"f11": f11, "f22": f22, "f23": f23, "f33": f33},
            creep_scale=creep_scale,
            conicity=conicity,
            rolling_radius=rolling_radius,
            contact_half_spacing=contact_half_spacing,
            gravitational_stiffness=gravitational_stiffness,
            gravitational_yaw_stiffness=gravitational_yaw_stiffness,
        )

    def _changed(self) -> Model:
        self._json = None
        self._compiled = None
        return self

    def compile(self) -> _core.CompiledModel:
        """The model validated and compiled once by the Rust core (cached until the model changes).

        Every analysis accepts the compiled model in place of the description, so repeated calls
        (many speeds, many critical-speed searches) skip the validation and compilation.

        Raises:
            InvalidModelError: the description is inconsistent (unknown DOF, bad value, ...).
        """
        if self._compiled is None:
            self._compiled = _core.CompiledModel.from_json(self.to_json())
        return self._compiled

    def with_parameter(self, path: str, value: float) -> Model:
        """A copy with one parameter changed, named by a dotted path.

        ``"<element>.<field>"`` with nested fields after more dots (element names may contain dots
        themselves: the longest element name that starts the path is taken, e.g.
        ``"front.leading_contact.creep.f11"``), or ``"<body>.<dof>.inertia"``; the value in the
        field's SI unit.
        """
        changed = self.compile().with_parameter(path, _finite(path, value))
        m = Model.from_dict(json.loads(changed.to_json()))
        m._compiled = changed
        return m

    # -- serialisation -----------------------------------------------------------------------
    @property
    def name(self) -> str:
        """The model's name."""
        return str(self._data["name"])

    def to_dict(self) -> dict[str, Any]:
        """A deep copy of the description (the TOML file's content)."""
        return copy.deepcopy(self._data)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Model:
        """Make a model from a description mapping (validated on first use)."""
        m = cls(str(data.get("name", "")))
        m._data = {"description": "", "mass_coupling": [], "elements": [], **copy.deepcopy(dict(data))}
        return m

    def to_json(self) -> str:
        """The description as JSON text (the exchange format with the Rust core)."""
        if self._json is None:
            try:
                self._json = json.dumps(self._data, allow_nan=False)
            except ValueError as exc:
                raise InvalidModelError(
                    f"model {self._data.get('name', '')!r}: a value is not a finite number (NaN or infinity)"
                ) from exc
        return self._json

    def to_toml(self) -> str:
        """The description as TOML text (validated)."""
        return self.compile().to_toml()

    @classmethod
    def from_toml(cls, text: str) -> Model:
        """Read a model from TOML text.

        Raises :class:`InvalidModelError` if it is inconsistent or physically impossible (see
        :meth:`plausibility`), and warns about unusual values.
        """
        compiled = _core.CompiledModel.from_toml(text)
        model = cls.from_dict(json.loads(compiled.to_json()))
        model._compiled = compiled
        model.plausibility(warn=True)
        return model

    def save(self, path: str | Path) -> None:
        """Write the model to a TOML file."""
        Path(path).write_text(self.to_toml(), encoding="utf-8")

    @classmethod
    def load(cls, path: str | Path) -> Model:
        """Read a model from a TOML file."""
        try:
            text = Path(path).read_text(encoding="utf-8")
        except OSError as exc:
            raise InvalidModelError(f"cannot read model file {path}: {exc}") from exc
        except UnicodeDecodeError as exc:
            raise InvalidModelError(
                f"cannot read model file {path}: not UTF-8 text (a binary file?)"
            ) from exc
        return cls.from_toml(text)

    def plausibility(self, *, warn: bool = False) -> list[str]:
        """Values outside their usual range, one message each.

        Each names the element or DOF, the quantity, its value and unit and the usual range
        (with ``warn``, also issued as :class:`~freightdyn.errors.PlausibilityWarning`).

        Raises:
            InvalidModelError: impossible values (a rolling radius of 457.2 m: millimetres given
                as metres?) or a model without elements.
        """
        found = _core.model_plausibility(self.to_json())
        if warn:
            for text in found:
                warnings.warn(text, PlausibilityWarning, stacklevel=3)
        return list(found)

    # -- inspection and linear matrices ------------------------------------------------------
    @property
    def dof_names(self) -> tuple[str, ...]:
        """DOF names in matrix order (validates the model)."""
        return tuple(self.compile().dof_names)

    @property
    def element_names(self) -> tuple[str, ...]:
        """Element names (validates the model)."""
        return tuple(self.compile().element_names)

    def matrices(
        self, speed: float, linearization: Linearization | None = None
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Linearised (M, C(V), K(V)) at forward speed ``speed`` [m/s]: M q̈ + C q̇ + K q = 0."""
        lin = (linearization or Linearization()).to_json()
        return _core.model_matrices(self.compile(), _finite("speed", speed), lin)

    def state_matrices(
        self, speeds: Sequence[float] | FloatArray, linearization: Linearization | None = None
    ) -> FloatArray:
        """State matrices A(V) of x = [q, q̇] for each speed [m/s]: shape (len(speeds), 2n, 2n)."""
        v = np.ascontiguousarray(np.atleast_1d(np.asarray(speeds, dtype=np.float64)))
        if v.ndim != 1:
            raise InvalidInputError(f"speeds must be one-dimensional, got shape {v.shape}")
        lin = (linearization or Linearization()).to_json()
        return _core.model_state_matrices(self.compile(), v, lin)

    def __repr__(self) -> str:
        """Short summary."""
        nb = len(self._data["bodies"])
        ne = len(self._data["elements"])
        return f"Model({self.name!r}, {nb} bodies, {ne} elements)"
