"""Creep forces of wheel/rail rolling contact: linear theory, FASTSIM, exact theory, laws, table.

Kalker's linear theory, the simplified theory (FASTSIM), the exact theory, the
Shen–Hedrick–Elkins and Polach laws, and a precomputed creep table.

All quantities are SI: lengths [m], forces [N], moments [N·m], moduli and tractions [Pa], spin
creepage [1/m]. Creepages are Kalker's ξ (``longitudinal``), η (``lateral``) and φ (``spin``) of
the wheel relative to the rail; forces and moments act **on the wheel** and oppose the creepage,
so that at small creepage ``fx = -G·c²·C11·ξ`` (``docs/conventions.md``). The semi-axis ``a`` lies
along the rolling direction, ``b`` across it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from freightdyn import _core
from freightdyn._args import real as _real
from freightdyn._plotting import pyplot
from freightdyn.errors import InvalidInputError

__all__ = [
    "STEEL_POISSON_RATIO",
    "STEEL_SHEAR_MODULUS",
    "THEORIES",
    "CombinedMaterial",
    "CreepCoefficients",
    "CreepCurve",
    "CreepTable",
    "ExactResult",
    "FastsimResult",
    "KalkerCoefficients",
    "combined_material",
    "creep_coefficients",
    "creep_forces",
    "exact",
    "exact_kalker_coefficients",
    "fastsim",
    "kalker_coefficients",
    "plot_creep_curves",
    "plot_traction",
]

#: Shear modulus of wheel and rail steel [Pa].
STEEL_SHEAR_MODULUS = 8.2e10
#: Poisson's ratio of wheel and rail steel [-].
STEEL_POISSON_RATIO = 0.28
#: Theories accepted by :func:`creep_forces` (and the CLI, with ``table``).
THEORIES = ("linear", "fastsim", "exact", "shen-hedrick-elkins", "polach")

FloatArray = npt.NDArray[np.float64]
Theory = Literal["linear", "fastsim", "exact", "shen-hedrick-elkins", "polach"]


@dataclass(frozen=True)
class KalkerCoefficients:
    """Kalker's dimensionless creep coefficients [-] (C32 = -C23)."""

    c11: float
    c22: float
    c23: float
    c33: float


@dataclass(frozen=True)
class CombinedMaterial:
    """Combined constants of two bodies.

    Attributes:
        shear_modulus: G with 2/G = 1/G₁ + 1/G₂ [Pa].
        poisson_ratio: ν = G(ν₁/G₁ + ν₂/G₂)/2 [-].
        difference_parameter: Kalker's K = (G/4)((1-2ν₁)/G₁ - (1-2ν₂)/G₂) [-]; 0 for equal bodies.
    """

    shear_modulus: float
    poisson_ratio: float
    difference_parameter: float


@dataclass(frozen=True)
class CreepCoefficients:
    """Creep coefficients of a contact ellipse.

    Attributes:
        f11: s·G·a·b·C11 [N] (``fx = -f11·ξ``).
        f22: s·G·a·b·C22 [N].
        f23: s·G·(ab)^(3/2)·C23 [N·m] (``fy = -f22·η - f23·φ``, ``mz = f23·η - f33·φ``).
        f33: s·G·(ab)²·C33 [N·m²].
        kalker: the dimensionless coefficients used.
    """

    f11: float
    f22: float
    f23: float
    f33: float
    kalker: KalkerCoefficients


@dataclass(frozen=True)
class CreepCurve:
    """Forces on the wheel for a sequence of creepages (arrays of one length).

    Attributes:
        longitudinal: ξ [-]. lateral: η [-]. spin: φ [1/m].
        fx: longitudinal force [N]. fy: lateral force [N]. mz: spin moment [N·m].
    """

    theory: str
    longitudinal: FloatArray
    lateral: FloatArray
    spin: FloatArray
    fx: FloatArray
    fy: FloatArray
    mz: FloatArray


@dataclass(frozen=True)
class FastsimResult:
    """FASTSIM solution of one contact patch.

    Attributes:
        fx, fy: creep forces on the wheel [N]; mz: spin moment [N·m].
        slip_area, contact_area: areas of the slipping elements and of all elements [m²].
        x, y: element centres [m]; area: element areas [m²]; pn: pressure [Pa];
        px, py: tangential traction on the wheel [Pa]; slip: True where slipping
        (the arrays are empty unless ``fields=True``).
    """

    fx: float
    fy: float
    mz: float
    slip_area: float
    contact_area: float
    nx: int
    ny: int
    x: FloatArray
    y: FloatArray
    area: FloatArray
    pn: FloatArray
    px: FloatArray
    py: FloatArray
    slip: npt.NDArray[np.bool_]


@dataclass(frozen=True)
class ExactResult:
    """Exact-theory solution of one contact patch on an ``nx`` × ``ny`` grid.

    Attributes:
        fx, fy: creep forces on the wheel [N]; mz: spin moment [N·m].
        dx, dy: element sizes [m]; contact_area, adhesion_area, slip_area [m²];
        approach: approach of the bodies [m]; normal_iterations, tangential_iterations,
        outer_iterations: solver counts; residual: last relative traction change [-].
        x, y: element centres [m] (index j·nx + i, i = 0 at the leading edge);
        pn: pressure [Pa]; px, py: traction on the wheel [Pa]; sx, sy: slip [-];
        state: 0 outside contact, 1 adhesion, 2 slip.
    """

    fx: float
    fy: float
    mz: float
    nx: int
    ny: int
    dx: float
    dy: float
    contact_area: float
    adhesion_area: float
    slip_area: float
    approach: float
    normal_iterations: int
    tangential_iterations: int
    outer_iterations: int
    residual: float
    x: FloatArray
    y: FloatArray
    pn: FloatArray
    px: FloatArray
    py: FloatArray
    sx: FloatArray
    sy: FloatArray
    state: npt.NDArray[np.uint8]

    def to_dict(self) -> dict[str, Any]:
        """Return the fields as a plain dict (SI units, arrays as numpy arrays)."""
        return asdict(self)


def _materials(
    shear_modulus: float, poisson_ratio: float, shear_modulus_2: float | None, poisson_ratio_2: float | None
) -> dict[str, float]:
    g1 = _real("shear_modulus", shear_modulus)
    nu1 = _real("poisson_ratio", poisson_ratio)
    return {
        "shear_modulus_1": g1,
        "poisson_ratio_1": nu1,
        "shear_modulus_2": g1 if shear_modulus_2 is None else _real("shear_modulus_2", shear_modulus_2),
        "poisson_ratio_2": nu1 if poisson_ratio_2 is None else _real("poisson_ratio_2", poisson_ratio_2),
    }


def _grid(grid: Sequence[int]) -> tuple[int, int]:
    if isinstance(grid, (str, bytes)) or len(grid) != 2:
        raise InvalidInputError(f"grid must be (nx, ny), got {grid!r}")
    nx, ny = grid
    if not all(isinstance(v, (int, np.integer)) and not isinstance(v, bool) and v > 0 for v in (nx, ny)):
        raise InvalidInputError(f"grid must be two positive integers, got {grid!r}")
    return int(nx), int(ny)


def kalker_coefficients(*, a_over_b: float, poisson_ratio: float) -> KalkerCoefficients:
    """Kalker's C11, C22, C23, C33 from his Table E.3 (Kalker 1990).

    Linear interpolation in a/b (b/a above 1), quadratic in 1/C over ν, Kalker's slender-ellipse
    asymptotes outside 0.1 ≤ a/b ≤ 10 (see the Rust module docs of ``creep::kalker``).

    Args:
        a_over_b: ellipse ratio, a along the rolling direction [-], > 0.
        poisson_ratio: combined Poisson's ratio ν [-], 0 ≤ ν ≤ 0.5.
    """
    return KalkerCoefficients(
        **_core.creep_kalker_coefficients(
            a_over_b=_real("a_over_b", a_over_b), poisson_ratio=_real("poisson_ratio", poisson_ratio)
        )
    )


def exact_kalker_coefficients(
    *, a_over_b: float, poisson_ratio: float, n: int = 40, extrapolate: bool = True
) -> tuple[KalkerCoefficients, tuple[int, int]]:
    """Kalker's coefficients computed by the exact theory at vanishing creepage.

    Three full-adhesion solves on a grid of nearly square elements with about ``n`` elements
    across the short axis; with ``extrapolate`` the grids n and 2n are combined as 2·C(2n) - C(n).
    Returns the coefficients and the (finest) grid used. Takes seconds for n = 40.

    Args:
        a_over_b: ellipse ratio [-].
        poisson_ratio: combined Poisson's ratio ν [-].
        n: elements across the short axis (≥ 8).
        extrapolate: Richardson extrapolation of the first-order grid error.
    """
    d = _core.creep_exact_coefficients(
        a_over_b=_real("a_over_b", a_over_b),
        poisson_ratio=_real("poisson_ratio", poisson_ratio),
        n=int(n),
        extrapolate=bool(extrapolate),
    )
    grid = (int(d.pop("nx")), int(d.pop("ny")))
    return KalkerCoefficients(**d), grid


def combined_material(
    *,
    shear_modulus: float = STEEL_SHEAR_MODULUS,
    poisson_ratio: float = STEEL_POISSON_RATIO,
    shear_modulus_2: float | None = None,
    poisson_ratio_2: float | None = None,
) -> CombinedMaterial:
    """Combine the wheel's and the rail's constants into G [Pa], ν [-] and Kalker's K [-].

    Args:
        shear_modulus: shear modulus of body 1, the wheel [Pa] (and of the rail unless given).
        poisson_ratio: Poisson's ratio of the wheel [-] (and of the rail unless given).
        shear_modulus_2: shear modulus of body 2, the rail [Pa].
        poisson_ratio_2: Poisson's ratio of the rail [-].
    """
    return CombinedMaterial(
        **_core.creep_material(**_materials(shear_modulus, poisson_ratio, shear_modulus_2, poisson_ratio_2))
    )


def creep_coefficients(
    *,
    a: float,
    b: float,
    shear_modulus: float = STEEL_SHEAR_MODULUS,
    poisson_ratio: float = STEEL_POISSON_RATIO,
    shear_modulus_2: float | None = None,
    poisson_ratio_2: float | None = None,
    scale: float = 1.0,
) -> CreepCoefficients:
    """Creep coefficients f11 = s·G·a·b·C11, f22, f23, f33 of a contact ellipse.

    Args:
        a: semi-axis along the rolling direction [m].
        b: lateral semi-axis [m].
        shear_modulus: shear modulus of body 1, the wheel [Pa] (and of the rail unless given).
        poisson_ratio: Poisson's ratio of the wheel [-] (and of the rail unless given).
        shear_modulus_2: shear modulus of body 2, the rail [Pa].
        poisson_ratio_2: Poisson's ratio of the rail [-].
        scale: factor s on Kalker's values [-]; the 1981 report notes field values of 20–100 %.
    """
    d = _core.creep_coefficients(
        a=_real("a", a),
        b=_real("b", b),
        scale=_real("scale", scale),
        **_materials(shear_modulus, poisson_ratio, shear_modulus_2, poisson_ratio_2),
    )
    k = KalkerCoefficients(c11=d.pop("c11"), c22=d.pop("c22"), c23=d.pop("c23"), c33=d.pop("c33"))
    return CreepCoefficients(kalker=k, **d)


def fastsim(
    *,
    a: float,
    b: float,
    normal_force: float,
    friction: float,
    longitudinal: float = 0.0,
    lateral: float = 0.0,
    spin: float = 0.0,
    shear_modulus: float = STEEL_SHEAR_MODULUS,
    poisson_ratio: float = STEEL_POISSON_RATIO,
    shear_modulus_2: float | None = None,
    poisson_ratio_2: float | None = None,
    grid: Sequence[int] = (20, 20),
    bound: Literal["elliptic", "parabolic"] = "elliptic",
    flexibility: Literal["three", "weighted", "blended"] = "three",
    window: float | None = None,
    scale: float = 1.0,
    fields: bool = False,
) -> FastsimResult:
    """Kalker's simplified theory (FASTSIM) for one contact patch.

    Args:
        a: semi-axis along the rolling direction [m].
        b: lateral semi-axis [m].
        normal_force: normal force N [N], > 0.
        friction: coefficient of friction μ [-], ≥ 0.
        longitudinal: longitudinal creepage ξ [-].
        lateral: lateral creepage η [-].
        spin: spin creepage φ [1/m].
        shear_modulus: shear modulus of body 1, the wheel [Pa] (and of the rail unless given).
        poisson_ratio: Poisson's ratio of the wheel [-] (and of the rail unless given).
        shear_modulus_2: shear modulus of body 2, the rail [Pa].
        poisson_ratio_2: Poisson's ratio of the rail [-].
        grid: (elements per strip, strips), or the (nx, ny) of the rectangular grid.
        bound: ``"elliptic"`` (Hertzian pressure) or ``"parabolic"`` traction bound.
        flexibility: ``"three"`` (L1, L2, L3: Kalker's FASTSIM), ``"weighted"`` (Kalker's one
            weighted flexibility) or ``"blended"`` (three blended into one at larger creepage,
            Vollebregt 2022, the variant CONTACT uses).
        window: None for Kalker's strips; a factor w ≥ 1 for a rectangular grid over ±w·a × ±w·b
            (CONTACT's grid, for comparisons).
        scale: factor on the creep coefficients [-].
        fields: also return the element arrays.
    """
    nx, ny = _grid(grid)
    d = _core.creep_fastsim(
        a=_real("a", a),
        b=_real("b", b),
        normal_force=_real("normal_force", normal_force),
        friction=_real("friction", friction),
        longitudinal=_real("longitudinal", longitudinal),
        lateral=_real("lateral", lateral),
        spin=_real("spin", spin),
        nx=nx,
        ny=ny,
        bound=bound,
        flexibility=flexibility,
        window=None if window is None else _real("window", window),
        scale=_real("scale", scale),
        fields=bool(fields),
        **_materials(shear_modulus, poisson_ratio, shear_modulus_2, poisson_ratio_2),
    )
    empty = np.zeros(0)
    return FastsimResult(
        fx=d["fx"],
        fy=d["fy"],
        mz=d["mz"],
        slip_area=d["slip_area"],
        contact_area=d["contact_area"],
        nx=d["nx"],
        ny=d["ny"],
        x=d.get("x", empty),
        y=d.get("y", empty),
        area=d.get("area", empty),
        pn=d.get("pn", empty),
        px=d.get("px", empty),
        py=d.get("py", empty),
        slip=d.get("slip", np.zeros(0, dtype=bool)),
    )


def exact(
    *,
    a: float,
    b: float,
    normal_force: float,
    friction: float,
    longitudinal: float = 0.0,
    lateral: float = 0.0,
    spin: float = 0.0,
    shear_modulus: float = STEEL_SHEAR_MODULUS,
    poisson_ratio: float = STEEL_POISSON_RATIO,
    shear_modulus_2: float | None = None,
    poisson_ratio_2: float | None = None,
    grid: Sequence[int] = (40, 40),
    window: float | None = None,
    pressure: Literal["discrete", "hertz"] = "discrete",
    tolerance: float = 1e-7,
    max_iterations: int = 2000,
) -> ExactResult:
    """Kalker's exact theory of steady rolling for one Hertzian contact patch.

    Unequal bodies couple the normal and tangential problems through Kalker's K.

    Args:
        a: semi-axis along the rolling direction [m].
        b: lateral semi-axis [m].
        normal_force: normal force N [N], > 0.
        friction: coefficient of friction μ [-], ≥ 0.
        longitudinal: longitudinal creepage ξ [-].
        lateral: lateral creepage η [-].
        spin: spin creepage φ [1/m].
        shear_modulus: shear modulus of body 1, the wheel [Pa] (and of the rail unless given).
        poisson_ratio: Poisson's ratio of the wheel [-] (and of the rail unless given).
        shear_modulus_2: shear modulus of body 2, the rail [Pa].
        poisson_ratio_2: Poisson's ratio of the rail [-].
        grid: (nx, ny), 5…512 each.
        window: grid over ±w·a × ±w·b (None: CONTACT's w = max(nx/(nx-4), ny/(ny-4))).
        pressure: ``"discrete"`` (solve the normal problem) or ``"hertz"`` (analytic pressure at
            the element centres).
        tolerance: relative traction change that ends the iteration [-].
        max_iterations: Gauss–Seidel sweeps allowed.

    Raises:
        ConvergenceError: the iteration did not reach ``tolerance`` (the message has the residual).
    """
    nx, ny = _grid(grid)
    d = _core.creep_exact(
        a=_real("a", a),
        b=_real("b", b),
        normal_force=_real("normal_force", normal_force),
        friction=_real("friction", friction),
        longitudinal=_real("longitudinal", longitudinal),
        lateral=_real("lateral", lateral),
        spin=_real("spin", spin),
        nx=nx,
        ny=ny,
        window=None if window is None else _real("window", window),
        pressure=pressure,
        tolerance=_real("tolerance", tolerance),
        max_iterations=int(max_iterations),
        **_materials(shear_modulus, poisson_ratio, shear_modulus_2, poisson_ratio_2),
    )
    return ExactResult(**d)


def _array(name: str, values: npt.ArrayLike, n: int | None) -> FloatArray:
    arr = np.ascontiguousarray(np.asarray(values, dtype=np.float64).reshape(-1))
    if n is not None and arr.size == 1 and n != 1:
        arr = np.full(n, float(arr[0]))
    return arr


def creep_forces(
    *,
    theory: Theory,
    a: float,
    b: float,
    normal_force: float,
    friction: float,
    longitudinal: npt.ArrayLike = 0.0,
    lateral: npt.ArrayLike = 0.0,
    spin: npt.ArrayLike = 0.0,
    shear_modulus: float = STEEL_SHEAR_MODULUS,
    poisson_ratio: float = STEEL_POISSON_RATIO,
    shear_modulus_2: float | None = None,
    poisson_ratio_2: float | None = None,
    grid: Sequence[int] = (20, 20),
    scale: float = 1.0,
) -> CreepCurve:
    """Creep forces on the wheel for arrays of creepages with one theory.

    Scalars broadcast against the longest array. ``grid`` applies to ``fastsim`` (strips) and
    ``exact``; ``scale`` multiplies the creep coefficients (linear, fastsim,
    shen-hedrick-elkins). Polach's law gives no spin moment (``mz`` = 0).

    Args:
        theory: one of :data:`THEORIES`.
        a: semi-axis along the rolling direction [m].
        b: lateral semi-axis [m].
        normal_force: normal force N [N], > 0.
        friction: coefficient of friction μ [-], ≥ 0.
        longitudinal: longitudinal creepages ξ [-] (array or scalar).
        lateral: lateral creepages η [-].
        spin: spin creepages φ [1/m].
        shear_modulus: shear modulus of body 1, the wheel [Pa] (and of the rail unless given).
        poisson_ratio: Poisson's ratio of the wheel [-] (and of the rail unless given).
        shear_modulus_2: shear modulus of body 2, the rail [Pa].
        poisson_ratio_2: Poisson's ratio of the rail [-].
        grid: grid of the fastsim and exact solves.
        scale: factor on the creep coefficients [-].
    """
    if theory not in THEORIES:
        raise InvalidInputError(f"theory must be one of {', '.join(THEORIES)}; got {theory!r}")
    sizes = [np.asarray(v).size for v in (longitudinal, lateral, spin)]
    n = max(sizes)
    cx, cy, cs = (
        _array(k, v, n) for k, v in (("longitudinal", longitudinal), ("lateral", lateral), ("spin", spin))
    )
    nx, ny = _grid(grid)
    fx, fy, mz = _core.creep_forces_many(
        theory=theory,
        a=_real("a", a),
        b=_real("b", b),
        normal_force=_real("normal_force", normal_force),
        friction=_real("friction", friction),
        nx=nx,
        ny=ny,
        scale=_real("scale", scale),
        longitudinal=cx,
        lateral=cy,
        spin=cs,
        **_materials(shear_modulus, poisson_ratio, shear_modulus_2, poisson_ratio_2),
    )
    return CreepCurve(theory=theory, longitudinal=cx, lateral=cy, spin=cs, fx=fx, fy=fy, mz=mz)


class CreepTable:
    """A precomputed creep-force table in Kalker's similarity variables.

    Stores F/(μN) and Mz/(μNc) over ln(a/b) and the normalised creepages G·c²·ξ/(μN),
    G·c²·η/(μN), G·c³·φ/(μN) (c = √(ab)) for one Poisson's ratio, computed with FASTSIM or the
    exact theory; evaluation interpolates (cubic in the creepages). Valid for elastically similar
    bodies.

    Args:
        theory: ``"fastsim"`` or ``"exact"``. poisson_ratio: ν [-].
        ellipse_ratios: increasing a/b values [-]. points: odd number of points per creepage axis.
        creepage_range: ranges of the three normalised creepages [-].
        grid: elements per direction of each solve.
    """

    def __init__(
        self,
        *,
        theory: Literal["fastsim", "exact"] = "fastsim",
        poisson_ratio: float = STEEL_POISSON_RATIO,
        ellipse_ratios: Sequence[float] = (0.2, 0.3, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0, 5.0),
        points: int = 21,
        creepage_range: tuple[float, float, float] = (1.5, 1.5, 8.0),
        grid: int = 20,
    ) -> None:
        self._table = _core.CreepTable(
            theory=theory,
            poisson_ratio=_real("poisson_ratio", poisson_ratio),
            ellipse_ratios=[_real("ellipse_ratios", r) for r in ellipse_ratios],
            points=int(points),
            range=(float(creepage_range[0]), float(creepage_range[1]), float(creepage_range[2])),
            grid=int(grid),
        )

    @property
    def poisson_ratio(self) -> float:
        """Poisson's ratio of the table [-]."""
        return self._table.poisson_ratio

    def forces(
        self,
        *,
        a: float,
        b: float,
        normal_force: float,
        friction: float,
        longitudinal: npt.ArrayLike = 0.0,
        lateral: npt.ArrayLike = 0.0,
        spin: npt.ArrayLike = 0.0,
        shear_modulus: float = STEEL_SHEAR_MODULUS,
    ) -> CreepCurve:
        """Interpolate the forces on the wheel [N] and the spin moment [N·m] for arrays of creepages.

        Args:
            a: semi-axis along the rolling direction [m].
            b: lateral semi-axis [m].
            normal_force: normal force N [N], > 0.
            friction: coefficient of friction μ [-], ≥ 0.
            longitudinal: longitudinal creepages ξ [-].
            lateral: lateral creepages η [-].
            spin: spin creepages φ [1/m].
            shear_modulus: combined shear modulus G [Pa] (the table's ν applies).
        """
        sizes = [np.asarray(v).size for v in (longitudinal, lateral, spin)]
        n = max(sizes)
        cx, cy, cs = (
            _array(k, v, n) for k, v in (("longitudinal", longitudinal), ("lateral", lateral), ("spin", spin))
        )
        fx, fy, mz = self._table.forces(
            a=_real("a", a),
            b=_real("b", b),
            normal_force=_real("normal_force", normal_force),
            friction=_real("friction", friction),
            shear_modulus=_real("shear_modulus", shear_modulus),
            longitudinal=cx,
            lateral=cy,
            spin=cs,
        )
        return CreepCurve(theory="table", longitudinal=cx, lateral=cy, spin=cs, fx=fx, fy=fy, mz=mz)


def plot_creep_curves(
    *,
    a: float,
    b: float,
    normal_force: float,
    friction: float,
    theories: Sequence[Theory] = ("linear", "fastsim", "shen-hedrick-elkins", "polach"),
    max_creepage: float = 0.01,
    max_spin: float = 10.0,
    points: int = 41,
    shear_modulus: float = STEEL_SHEAR_MODULUS,
    poisson_ratio: float = STEEL_POISSON_RATIO,
    grid: Sequence[int] = (20, 20),
) -> Any:
    """Creep force versus creepage for several theories side by side; returns the matplotlib figure.

    Three panels: Fx/(μN) against ξ, Fy/(μN) against η, Fy/(μN) against φ [1/m] (forces on the
    wheel). The linear theory is clipped to ±1.5 μN for readability.
    """
    plt = pyplot()
    fig, axes = plt.subplots(1, 3, figsize=(13, 4), constrained_layout=True)
    mun = friction * normal_force
    s = np.linspace(0.0, max_creepage, points)
    p = np.linspace(0.0, max_spin, points)
    common: dict[str, Any] = {
        "a": a,
        "b": b,
        "normal_force": normal_force,
        "friction": friction,
        "shear_modulus": shear_modulus,
        "poisson_ratio": poisson_ratio,
        "grid": grid,
    }
    for theory in theories:
        cx = creep_forces(theory=theory, longitudinal=s, **common)
        cy = creep_forces(theory=theory, lateral=s, **common)
        sp = creep_forces(theory=theory, spin=p, **common)
        axes[0].plot(s, np.clip(cx.fx / mun, -1.5, 1.5), label=theory)
        axes[1].plot(s, np.clip(cy.fy / mun, -1.5, 1.5), label=theory)
        axes[2].plot(p, np.clip(sp.fy / mun, -1.5, 1.5), label=theory)
    for ax, xl, yl in zip(
        axes,
        ("longitudinal creepage ξ [-]", "lateral creepage η [-]", "spin φ [1/m]"),
        ("Fx/(μN) [-]", "Fy/(μN) [-]", "Fy/(μN) [-]"),
        strict=True,
    ):
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.grid(True, alpha=0.3)
    axes[0].legend()
    fig.suptitle(f"Creep forces on the wheel: a = {a * 1e3:.2f} mm, b = {b * 1e3:.2f} mm, μ = {friction}")
    return fig


def plot_traction(result: ExactResult) -> Any:
    """Traction distribution and adhesion/slip map of one exact-theory solution; returns the figure.

    Left: ‖p‖/(μ·p_n) with the traction vectors; right: the adhesion (1) and slip (2) areas.
    """
    plt = pyplot()
    nx, ny = result.nx, result.ny
    x = result.x.reshape(ny, nx) * 1e3
    y = result.y.reshape(ny, nx) * 1e3
    pt = np.hypot(result.px, result.py).reshape(ny, nx)
    state = result.state.reshape(ny, nx).astype(float)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), constrained_layout=True)
    m0 = axes[0].pcolormesh(x, y, pt / 1e6, shading="nearest")
    fig.colorbar(m0, ax=axes[0], label="|p| [MPa]")
    axes[0].quiver(x, y, result.px.reshape(ny, nx), result.py.reshape(ny, nx), color="w", scale=None)
    axes[0].set_title("tangential traction on the wheel")
    cmap = plt.get_cmap("viridis", 3)
    m1 = axes[1].pcolormesh(x, y, state, shading="nearest", cmap=cmap, vmin=-0.5, vmax=2.5)
    cb = fig.colorbar(m1, ax=axes[1], ticks=[0, 1, 2])
    cb.ax.set_yticklabels(["exterior", "adhesion", "slip"])
    axes[1].set_title("adhesion and slip areas")
    for ax in axes:
        ax.set_xlabel("x (rolling direction) [mm]")
        ax.set_ylabel("y [mm]")
        ax.set_aspect("equal")
    return fig
