"""Rigid wheel/rail contact geometry of a wheelset on a track (the report's WHRAIL / WHRAILA).

:func:`constraint_table` solves, for each lateral displacement y [m] of the wheelset, the contact
points as the minimum vertical gap between wheel and rail with the roll and vertical position that
keep both wheels on their rails, and returns a :class:`GeometryTable` of numpy columns (SI units,
signs as in ``docs/conventions.md``): rolling radii, contact angles, roll, rise, contact positions on
wheel and rail in each profile's own (canonical) coordinates, curvatures for Hertz, Δr, conicities,
gravitational stiffness, contact counts (2 = tread and flange) and contact jumps. Quasi-linear
descriptions (describing functions, equivalent conicity by EN 15302 and by harmonic
linearisation) are methods of the table; :func:`station_statistics` repeats the analysis over rail
profiles measured at stations along a track; :func:`plot_pair` and :func:`plot_constraints` draw
the pair and the constraint functions (like the report's Figure 2-2).

Options: ``yaw`` [rad] solves the contact points of a yawed wheelset (the contact moves ahead of
or behind the axle, ``wheel_contact_x_*``; the report calls the effect on the constraint functions
second order); ``classical_kinematics`` uses the small-angle constraint relations in which the roll
moves the wheel points only vertically (then a cone on a knife-edge rail has conicity = taper);
``wheel_load`` [N] adds ``elastic_*`` columns: the elastic contact reference point of the patch
that carries that load (CONTACT's weighted-centre definition; see
``freightdyn_contact::geometry::elastic`` and ``docs/validation/geometry.md``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from os import PathLike
from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from numpy.typing import NDArray

from freightdyn import _args, _core
from freightdyn._args import finite
from freightdyn._io import atomic_write
from freightdyn.errors import InvalidInputError
from freightdyn.profiles import Profile

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "CSV_COLUMNS",
    "ELASTIC_CSV_COLUMNS",
    "GeometryTable",
    "Smoothing",
    "StationStatistics",
    "Track",
    "constraint_table",
    "plot_constraints",
    "plot_pair",
    "station_statistics",
]

#: Columns written by :meth:`GeometryTable.to_csv` (and the CLI), in order: the issue's required
#: columns first, then the derived ones.
CSV_COLUMNS: tuple[str, ...] = (
    "y",
    "roll",
    "rise",
    "r_left",
    "r_right",
    "delta_left",
    "delta_right",
    "wheel_contact_y_left",
    "wheel_contact_y_right",
    "rail_contact_y_left",
    "rail_contact_y_right",
    "n_contacts_left",
    "n_contacts_right",
    "rail_contact_height_left",
    "rail_contact_height_right",
    "wheel_curvature_left",
    "wheel_curvature_right",
    "rail_curvature_left",
    "rail_curvature_right",
    "delta_r",
    "conicity_secant",
    "gravitational_stiffness_lateral",
    "gravitational_stiffness_yaw",
)


#: Elastic reference-point columns the CLI adds with ``--wheel-load``.
ELASTIC_CSV_COLUMNS: tuple[str, ...] = (
    "elastic_roll",
    *(
        f"elastic_{q}_{side}"
        for side in ("left", "right")
        for q in (
            "r",
            "delta",
            "wheel_contact_y",
            "rail_contact_y",
            "approach",
            "normal_force",
            "patch_width",
            "n_patches",
        )
    ),
)


@dataclass(frozen=True)
class Track:
    """Track and wheelset dimensions.

    Attributes:
        gauge: distance between the gauge points [m] (1.435).
        gauge_height: depth of the gauge points below the top of rail [m] (0.014; North America
            0.015875 = 5/8 in).
        cant: rail inclination towards the track centre [rad] (1:40 ≈ 0.025); not applied to rails
            whose profile is already canted.
        flange_back_distance: distance between the flange backs [m] (1.360).
        nominal_radius: wheel radius at wheel-profile z = 0 [m] (0.46).
    """

    gauge: float = 1.435
    gauge_height: float = 0.014
    cant: float = math.atan(1.0 / 40.0)
    flange_back_distance: float = 1.360
    nominal_radius: float = 0.46


@dataclass(frozen=True)
class Smoothing:
    """Profile smoothing used by the contact search.

    Attributes:
        method: ``"spline"`` (cubic smoothing spline) or ``"quartic"`` (piecewise fourth-order
            least-squares polynomials, as WHRAIL).
        smoothing: spline smoothing parameter λ [m³] (0 = interpolation).
        segment: quartic sub-interval length [m].
        penalty: quartic second-difference penalty [-].
        step: lateral grid step of the tabulated profiles [m].
    """

    method: Literal["spline", "quartic"] = "spline"
    smoothing: float = 0.0
    segment: float = 0.002
    penalty: float = 1e-6
    step: float = 5e-5


@dataclass(frozen=True)
class GeometryTable:
    """Constraint functions vs lateral displacement.

    ``table["r_left"]`` etc. are numpy arrays of equal length (see :attr:`columns`). Lengths [m],
    angles [rad], curvatures [1/m], forces [N]; ``n_contacts_*`` integers; ``jump_*`` booleans.
    ``wheel_contact_x_*`` / ``track_contact_x_*``: contact ahead of the axle in the wheelset /
    track frame [m] (0 without yaw). With a wheel load: ``elastic_roll``, ``elastic_z_axle`` and per
    side ``elastic_r``, ``elastic_delta``, ``elastic_wheel_contact_y/z``,
    ``elastic_rail_contact_y/z``, ``elastic_track_contact_y``, ``elastic_approach`` (vertical),
    ``elastic_normal_approach``, ``elastic_normal_force``, ``elastic_patch_width``,
    ``elastic_n_patches``.

    Attributes:
        columns: the columns by name.
        rolling_line_offset: displacement at which Δr = 0 nearest y = 0 [m] (NaN if none).
        z_reference: axle height at y = 0 (the zero of ``rise``) [m].
        placement: (a_left, a_right, b_left, b_right, rail rotation left, right) [m, rad]; a
            rail point y_r lies at track y = ±(a + y_r), a wheel point y_w at ±(b + y_w).
        track: the track data.
        profiles: wheel_left, wheel_right, rail_left, rail_right.
    """

    columns: dict[str, NDArray[Any]]
    rolling_line_offset: float
    z_reference: float
    placement: tuple[float, float, float, float, float, float]
    track: Track
    profiles: tuple[Profile, Profile, Profile, Profile] = field(repr=False)

    def __getitem__(self, name: str) -> NDArray[Any]:
        """Return the column ``name``."""
        return self.columns[name]

    def __len__(self) -> int:
        """Return the number of rows."""
        return int(self.columns["y"].size)

    @property
    def y(self) -> NDArray[np.float64]:
        """Lateral displacement [m]."""
        return self.columns["y"]

    @property
    def delta_r(self) -> NDArray[np.float64]:
        """Rolling-radius difference r_R − r_L [m]."""
        return self.columns["delta_r"]

    @property
    def half_contact_distance(self) -> float:
        """Half the lateral distance between the contact points at the row nearest y = 0 [m]."""
        i = int(np.argmin(np.abs(self.y)))
        return 0.5 * float(self["track_contact_y_right"][i] - self["track_contact_y_left"][i])

    def to_pandas(self) -> Any:
        """Return the columns as a ``pandas.DataFrame`` (requires pandas)."""
        try:
            import pandas as pd  # type: ignore[import-untyped, unused-ignore]
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("to_pandas() needs pandas: pip install pandas") from e
        return pd.DataFrame({k: v for k, v in self.columns.items()})

    def to_csv(self, path: str | PathLike[str], *, columns: Sequence[str] = CSV_COLUMNS) -> None:
        """Write one row per y with a header line (SI units)."""
        cols = [self.columns[c] for c in columns]
        with atomic_write(path) as f:
            f.write(",".join(columns) + "\n")
            for i in range(len(self)):
                f.write(",".join(_fmt(c[i]) for c in cols) + "\n")

    def describing_function(
        self, column: str, *, amplitude: float | None = None, sigma: float | None = None
    ) -> float:
        """Return the describing function of ``column`` vs y.

        Sinusoidal (``amplitude`` A [m]) or Gaussian (``sigma`` σ [m]) input; units of the column
        per metre. Typical columns: ``"delta_r"``, ``"delta_angle_difference"``, ``"roll"``.
        """
        if (amplitude is None) == (sigma is None):
            raise InvalidInputError("give exactly one of amplitude and sigma")
        y, f = self._sorted(column)
        if amplitude is not None:
            return _core.describing_function_sinusoidal(y, f, amplitude=amplitude)
        assert sigma is not None
        return _core.describing_function_gaussian(y, f, sigma=sigma)

    def equivalent_conicity(
        self, *, amplitude: float, method: Literal["en15302", "harmonic"] = "en15302"
    ) -> float:
        """Equivalent conicity at amplitude A [m]: EN 15302 integration or harmonic linearisation."""
        y, dr = self._sorted("delta_r")
        if method == "harmonic":
            return _core.conicity_harmonic(y, dr, amplitude=amplitude)
        return _core.conicity_en15302(
            y,
            dr,
            amplitude=amplitude,
            half_contact_distance=self.half_contact_distance,
            nominal_radius=self.track.nominal_radius,
        )

    def _sorted(self, column: str) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        order = np.argsort(self.y)
        return (
            np.ascontiguousarray(self.y[order], dtype=np.float64),
            np.ascontiguousarray(self.columns[column][order], dtype=np.float64),
        )


def _fmt(v: Any) -> str:
    if isinstance(v, (np.bool_, bool)):
        return "1" if v else "0"
    if isinstance(v, (np.integer, int)):
        return str(int(v))
    return f"{float(v):.10g}"


def constraint_table(
    *,
    wheel: Profile,
    rail: Profile,
    wheel_right: Profile | None = None,
    rail_right: Profile | None = None,
    track: Track | None = None,
    y: Sequence[float] | NDArray[np.float64] | None = None,
    y_min: float = -0.012,
    y_max: float = 0.012,
    y_step: float = 0.0005,
    smoothing: Smoothing | None = None,
    two_point_tolerance: float = 1e-5,
    jump_threshold: float = 2e-3,
    yaw: float = 0.0,
    classical_kinematics: bool = False,
    wheel_load: float | None = None,
    young_modulus: float = 2.1e11,
    poisson_ratio: float = 0.28,
    patch_separation: float = 8e-3,
) -> GeometryTable:
    """Constraint functions of a wheelset on a track.

    Args:
        wheel: left wheel (and right wheel unless ``wheel_right`` is given), canonical profile.
        rail: left rail (and right rail unless ``rail_right`` is given).
        wheel_right: right wheel for asymmetric pairs (e.g. two different worn wheels).
        rail_right: right rail for asymmetric pairs.
        track: track dimensions (default :class:`Track`).
        y: lateral displacements [m]; default ``y_min..y_max`` by ``y_step``.
        y_min: first displacement of the default grid [m].
        y_max: last displacement of the default grid [m].
        y_step: grid step [m].
        smoothing: profile smoothing (default :class:`Smoothing`).
        two_point_tolerance: gap difference below which a second local minimum on one wheel is a
            second contact [m].
        jump_threshold: wheel-contact move between rows reported as a jump [m].
        yaw: wheelset yaw ψ [rad], abs(ψ) ≤ 0.1 (positive turns the front to the right).
        classical_kinematics: small-angle constraint relations without the roll's lateral shift
            of the contact points (default: exact rotation).
        wheel_load: vertical load per wheel [N]; adds the elastic reference-point columns
            (zero yaw only).
        young_modulus: Young's modulus of wheel and rail [Pa] (with ``wheel_load``).
        poisson_ratio: Poisson's ratio of wheel and rail [-] (with ``wheel_load``).
        patch_separation: interpenetration regions laterally closer than this form one patch [m]
            (with ``wheel_load``; CONTACT's D_SEP).
    """
    track = track or Track()
    sm = smoothing or Smoothing()
    wr = wheel_right or wheel
    rr = rail_right or rail
    if y is None:
        n = _args.grid_count(
            ("y_min", y_min), ("y_max", y_max), ("y_step", y_step), "m", _args.MAX_GEOMETRY_ROWS
        )
        ys = y_min + y_step * np.arange(n, dtype=np.float64)
    else:
        ys = np.ascontiguousarray(np.asarray(y, dtype=np.float64))
        _args.work("constraint table rows (len(y))", ys.size, _args.MAX_GEOMETRY_ROWS, "use fewer points")
    d = _core.geometry_table(
        wheel_left=(wheel.y, wheel.z, wheel.flange_back),
        wheel_right=(wr.y, wr.z, wr.flange_back),
        rail_left=(rail.y, rail.z, rail.canted),
        rail_right=(rr.y, rr.z, rr.canted),
        ys=ys,
        gauge=track.gauge,
        gauge_height=track.gauge_height,
        cant=track.cant,
        flange_back_distance=track.flange_back_distance,
        nominal_radius=track.nominal_radius,
        method=sm.method,
        smoothing=sm.smoothing,
        segment=sm.segment,
        penalty=sm.penalty,
        step=sm.step,
        two_point_tolerance=two_point_tolerance,
        jump_threshold=jump_threshold,
        yaw=finite("yaw", yaw),
        classical_kinematics=bool(classical_kinematics),
        wheel_load=None if wheel_load is None else finite("wheel_load", wheel_load),
        young_modulus=finite("young_modulus", young_modulus),
        poisson_ratio=finite("poisson_ratio", poisson_ratio),
        patch_separation=finite("patch_separation", patch_separation),
    )
    scalars = {"rolling_line_offset", "z_reference", "placement"}
    cols = {k: np.asarray(v) for k, v in d.items() if k not in scalars}
    pl = tuple(float(v) for v in d["placement"])
    return GeometryTable(
        columns=cols,
        rolling_line_offset=float(d["rolling_line_offset"]),
        z_reference=float(d["z_reference"]),
        placement=(pl[0], pl[1], pl[2], pl[3], pl[4], pl[5]),
        track=track,
        profiles=(wheel, wr, rail, rr),
    )


@dataclass(frozen=True)
class StationStatistics:
    """Per-station constraint parameters and their statistics.

    Attributes:
        conicity: equivalent conicity (EN 15302) at ``amplitude`` per station [-].
        gravitational_stiffness: lateral gravitational stiffness per axle load at y = 0 per
            station [1/m].
        rolling_line_offset: rolling-line offset per station [m].
        amplitude: amplitude of the conicity [m].
    """

    conicity: NDArray[np.float64]
    gravitational_stiffness: NDArray[np.float64]
    rolling_line_offset: NDArray[np.float64]
    amplitude: float

    def summary(self, *, bins: int = 10) -> dict[str, dict[str, Any]]:
        """Mean, standard deviation (ddof = 1), and histogram (counts, edges) of each parameter."""
        out: dict[str, dict[str, Any]] = {}
        for name in ("conicity", "gravitational_stiffness", "rolling_line_offset"):
            v: NDArray[np.float64] = getattr(self, name)
            ok = v[np.isfinite(v)]
            counts, edges = np.histogram(ok, bins=bins) if ok.size else (np.zeros(bins), np.zeros(bins + 1))
            out[name] = {
                "mean": float(np.mean(ok)) if ok.size else math.nan,
                "std": float(np.std(ok, ddof=1)) if ok.size > 1 else math.nan,
                "count": int(ok.size),
                "histogram": (counts, edges),
            }
        return out


def station_statistics(
    *,
    wheel: Profile,
    stations: Sequence[tuple[Profile, Profile]],
    wheel_right: Profile | None = None,
    track: Track | None = None,
    amplitude: float = 0.003,
    y_max: float = 0.010,
    y_step: float = 0.0005,
    smoothing: Smoothing | None = None,
) -> StationStatistics:
    """Constraint parameters at each station (a pair of left and right rail profiles).

    As the report did for its ~160 measured stations: per station the equivalent conicity at
    ``amplitude`` [m], the lateral gravitational stiffness at y = 0 and the rolling-line offset;
    :meth:`StationStatistics.summary` gives means, standard deviations and histograms.
    """
    if not stations:
        raise InvalidInputError("no stations given")
    con, kg, rlo = [], [], []
    for left, right in stations:
        t = constraint_table(
            wheel=wheel,
            wheel_right=wheel_right,
            rail=left,
            rail_right=right,
            track=track,
            y_min=-y_max,
            y_max=y_max,
            y_step=y_step,
            smoothing=smoothing,
        )
        con.append(t.equivalent_conicity(amplitude=amplitude))
        i = int(np.argmin(np.abs(t.y)))
        kg.append(float(t["gravitational_stiffness_lateral"][i]))
        rlo.append(t.rolling_line_offset)
    return StationStatistics(
        conicity=np.asarray(con, dtype=np.float64),
        gravitational_stiffness=np.asarray(kg, dtype=np.float64),
        rolling_line_offset=np.asarray(rlo, dtype=np.float64),
        amplitude=amplitude,
    )


def _rot(y: NDArray[np.float64], z: NDArray[np.float64], a: float) -> tuple[NDArray[np.float64], ...]:
    s, c = math.sin(a), math.cos(a)
    return y * c - z * s, y * s + z * c


def plot_pair(table: GeometryTable, y: float) -> Figure:
    """Draw the wheel/rail pair at the table row nearest ``y`` [m] with its contact points.

    Rear view in the track frame, z (down) drawn downwards, lengths in mm.
    """
    from freightdyn._plotting import pyplot

    plt = pyplot()
    i = int(np.argmin(np.abs(table.y - y)))
    c = table.columns
    yw, roll, zc = float(c["y"][i]), float(c["roll"][i]), float(c["z_axle"][i])
    a_l, a_r, b_l, b_r, rot_l, rot_r = table.placement
    r0 = table.track.nominal_radius
    wl, wr, rl, rr = table.profiles
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.5))
    for ax, side, w, r, a, b, rot in (
        (axes[0], "left", wl, rl, a_l, b_l, rot_l),
        (axes[1], "right", wr, rr, a_r, b_r, rot_r),
    ):
        sg = -1.0 if side == "left" else 1.0
        ry, rz = _rot(r.y, r.z, 0.0 if r.canted else rot)
        ax.plot(sg * (a + ry) * 1e3, rz * 1e3, "k-", label="rail")
        big_y, big_z = sg * (b + w.y), r0 + w.z
        ty = yw + big_y * math.cos(roll) - big_z * math.sin(roll)
        tz = zc + big_y * math.sin(roll) + big_z * math.cos(roll)
        ax.plot(ty * 1e3, tz * 1e3, "b-", label="wheel")
        cy = float(c[f"track_contact_y_{side}"][i])
        cz = float(c[f"rail_contact_height_{side}"][i])
        ax.plot([cy * 1e3], [cz * 1e3], "ro", label="contact")
        ax.set_xlim(cy * 1e3 - 60, cy * 1e3 + 60)
        ax.set_ylim(cz * 1e3 + 40, cz * 1e3 - 30)
        ax.set_aspect("equal")
        ax.set_xlabel("track y [mm]")
        ax.set_ylabel("z (down) [mm]")
        ax.set_title(f"{side}: y = {yw * 1e3:.2f} mm, n = {int(c[f'n_contacts_{side}'][i])}")
        ax.legend(loc="lower right", fontsize="small")
    fig.tight_layout()
    result: Figure = fig
    return result


def plot_constraints(table: GeometryTable) -> Figure:
    """Draw the constraint functions vs y laid out like the report's Figure 2-2.

    Panels: contact positions on wheel and rail, Δr, contact-angle difference, roll, rise, rolling
    radii and contact angles.
    """
    from freightdyn._plotting import pyplot

    plt = pyplot()
    c = table.columns
    ymm = table.y * 1e3
    fig, ax = plt.subplots(4, 2, figsize=(10, 11), sharex=True)
    panels = [
        ("(a) contact position on wheel [mm]", ("wheel_contact_y_left", "wheel_contact_y_right"), 1e3),
        ("(b) contact position on rail [mm]", ("rail_contact_y_left", "rail_contact_y_right"), 1e3),
        ("(c) rolling-radius difference Δr [mm]", ("delta_r",), 1e3),
        ("(d) contact-angle difference δR − δL [rad]", ("delta_angle_difference",), 1.0),
        ("(e) roll φ [mrad]", ("roll",), 1e3),
        ("(f) rise [mm]", ("rise",), 1e3),
        ("(g) rolling radii [mm]", ("r_left", "r_right"), 1e3),
        ("(h) contact angles [rad]", ("delta_left", "delta_right"), 1.0),
    ]
    for k, (title, names, scale) in enumerate(panels):
        a = ax[k // 2][k % 2]
        for n in names:
            a.plot(ymm, c[n] * scale, ".-", ms=3, label=n)
        a.set_title(title, fontsize="small")
        a.grid(True, alpha=0.3)
        if len(names) > 1:
            a.legend(fontsize="x-small")
    for a in ax[-1]:
        a.set_xlabel("wheelset lateral displacement y [mm]")
    fig.tight_layout()
    result: Figure = fig
    return result
