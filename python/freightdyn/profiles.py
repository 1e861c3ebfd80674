"""Wheel and rail profiles: readers, designed (built-in) profiles and smoothing.

Every :class:`Profile` is in the canonical right-side frame (see ``docs/conventions.md`` and the Rust
module ``freightdyn_contact::profile``): lengths in metres [m], lateral ``y`` towards the field side,
vertical ``z`` positive down; for wheels ``z`` is the radius increase over the nominal radius (the
rolling radius at a point is ``r0 + z``, the flange has large positive ``z`` at negative ``y``);
points run from the track-centre side to the field side. The right wheel/rail use the profile as
is, the left ones its mirror image.

Readers (format by file extension): plain tables (``.csv``/``.txt``/anything else; ``length_unit``
[m per file unit], 1e-3 for mm), MiniProf ``.ban`` (rail) and ``.whl`` (wheel), SIMPACK/CONTACT
``.prr`` (rail) and ``.prw`` (wheel) including their ``mirror.y``, ``mirror.z``, ``inversion`` and
``shift.y/z`` options. The sign of z is auto-detected from the side faces unless ``mirror_z`` is
``"yes"`` or ``"no"``; a wheel whose flange lies on the field side is mirrored automatically.
Malformed input raises :class:`freightdyn.errors.InvalidProfileError` naming the point and line.

Built-in profiles (:func:`builtin_names`): ``S1002`` (EN 13715 piecewise definition), ``UIC60``
(60E1 head, R300/R80/R13), ``CONE_1_20`` / ``CONE_1_40`` (parametric conical wheels with a flange —
parametric approximations, e.g. of the AAR 1:20 wheel) and ``CROWNED_RAIL`` (parametric crowned
head — a parametric approximation of North-American rail).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from os import PathLike
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from freightdyn import _core

__all__ = [
    "Profile",
    "SmoothedProfile",
    "builtin_names",
    "builtin_profile",
    "load_profile",
    "orientation_warnings",
    "parse_profile",
    "read_profile",
]

Kind = Literal["wheel", "rail"]


@dataclass(frozen=True)
class Profile:
    """A validated wheel or rail profile in the canonical frame.

    Attributes:
        name: file or built-in name.
        kind: ``"wheel"`` or ``"rail"``.
        y: lateral coordinates, towards the field side [m].
        z: vertical coordinates, positive down [m] (wheels: radius increase over nominal).
        lines: 1-based source line of each point (0 for generated points).
        canted: rails only: the rail cant is already built into the coordinates.
        flange_back: wheels only: lateral position of the flange back [m], if known.
    """

    name: str
    kind: Kind
    y: NDArray[np.float64]
    z: NDArray[np.float64]
    lines: NDArray[np.int64]
    canted: bool = False
    flange_back: float | None = None

    def __len__(self) -> int:
        """Return the number of points."""
        return int(self.y.size)

    def with_options(self, *, canted: bool | None = None, flange_back: float | None = None) -> Profile:
        """Return a copy with ``canted`` and/or ``flange_back`` [m] replaced."""
        return dataclasses.replace(
            self,
            canted=self.canted if canted is None else canted,
            flange_back=self.flange_back if flange_back is None else flange_back,
        )

    def smoothed(
        self,
        *,
        method: Literal["spline", "quartic"] = "spline",
        smoothing: float = 0.0,
        segment: float = 0.002,
        penalty: float = 1e-6,
        step: float = 5e-5,
    ) -> SmoothedProfile:
        """Smooth and tabulate the contact part of the profile as a function of y.

        Args:
            method: ``"spline"`` (cubic smoothing spline) or ``"quartic"`` (the report's piecewise
                fourth-order least-squares polynomials).
            smoothing: spline smoothing parameter λ [m³] (0 interpolates).
            segment: quartic sub-interval length [m].
            penalty: quartic second-difference penalty [-].
            step: lateral grid step of the table [m].
        """
        d = _core.profile_smooth(
            self.y,
            self.z,
            kind=self.kind,
            method=method,
            smoothing=smoothing,
            segment=segment,
            penalty=penalty,
            step=step,
        )
        return SmoothedProfile(
            y=d["y"],
            z=d["z"],
            slope=d["slope"],
            second_derivative=d["second_derivative"],
            curvature=d["curvature"],
        )


@dataclass(frozen=True)
class SmoothedProfile:
    """A smoothed profile tabulated on a uniform lateral grid.

    Attributes:
        y: grid [m].
        z: smoothed z [m].
        slope: dz/dy [-].
        second_derivative: d²z/dy² [1/m].
        curvature: signed profile curvature, positive when convex towards the other body [1/m].
    """

    y: NDArray[np.float64]
    z: NDArray[np.float64]
    slope: NDArray[np.float64]
    second_derivative: NDArray[np.float64]
    curvature: NDArray[np.float64]


def _from_dict(d: dict[str, Any]) -> Profile:
    kind: Kind = "wheel" if d["kind"] == "wheel" else "rail"
    fb = d["flange_back"]
    return Profile(
        name=str(d["name"]),
        kind=kind,
        y=np.asarray(d["y"], dtype=np.float64),
        z=np.asarray(d["z"], dtype=np.float64),
        lines=np.asarray(d["lines"], dtype=np.int64),
        canted=bool(d["canted"]),
        flange_back=None if fb is None else float(fb),
    )


def read_profile(
    path: str | PathLike[str],
    *,
    kind: Kind | None = None,
    length_unit: float = 1e-3,
    mirror_y: bool = False,
    mirror_z: Literal["auto", "yes", "no"] = "auto",
    canted: bool = False,
) -> Profile:
    """Read a profile file; the format (and kind, except for plain tables) follows the extension.

    Args:
        path: file path.
        kind: ``"wheel"`` or ``"rail"``; required for plain tables.
        length_unit: plain tables only: metres per file unit [m] (1e-3 for mm, 0.0254 for in).
        mirror_y: mirror the lateral coordinate after the file's own options.
        mirror_z: ``"auto"`` (detect from the side faces), ``"yes"`` or ``"no"``.
        canted: rails: the cant is already in the profile (SIMPACK comments saying "already
            canted" set this too).
    """
    return _from_dict(
        _core.profile_read(
            path, kind=kind, length_unit=length_unit, mirror_y=mirror_y, mirror_z=mirror_z, canted=canted
        )
    )


def parse_profile(
    text: str,
    *,
    format: Literal["csv", "simpack", "ban", "whl"],
    name: str = "profile",
    kind: Kind | None = None,
    length_unit: float = 1e-3,
    mirror_y: bool = False,
    mirror_z: Literal["auto", "yes", "no"] = "auto",
    canted: bool = False,
) -> Profile:
    """Parse profile text in the given format (options as :func:`read_profile`)."""
    return _from_dict(
        _core.profile_parse(
            text,
            format=format,
            name=name,
            kind=kind,
            length_unit=length_unit,
            mirror_y=mirror_y,
            mirror_z=mirror_z,
            canted=canted,
        )
    )


def builtin_profile(name: str) -> Profile:
    """Return a built-in designed profile by name (case-insensitive), see :func:`builtin_names`."""
    return _from_dict(_core.profile_builtin(name))


def builtin_names() -> list[tuple[str, str]]:
    """Names and one-line descriptions of the built-in profiles."""
    return _core.profile_builtin_names()


def load_profile(
    spec: str | PathLike[str],
    *,
    kind: Kind,
    canted: bool = False,
    length_unit: float = 1e-3,
    mirror_y: bool = False,
    mirror_z: Literal["auto", "yes", "no"] = "auto",
) -> Profile:
    """Return the built-in profile ``spec`` names (unless it is an existing file), else read the file.

    ``length_unit`` [m per file unit], ``mirror_y`` and ``mirror_z`` are the options of
    :func:`read_profile` and apply to files only. Raises :class:`freightdyn.errors.InvalidProfileError`
    if it is of the wrong kind, :class:`freightdyn.errors.InvalidInputError` for reader options
    given with a built-in profile.
    """
    from freightdyn.errors import InvalidInputError, InvalidProfileError

    path = Path(spec)
    names = {n.upper() for n, _ in builtin_names()} | {"60E1"}
    if not path.exists() and str(spec).upper() in names:
        if mirror_y or mirror_z != "auto" or length_unit != 1e-3:
            raise InvalidInputError(
                f"'{spec}' is a built-in profile, already in the canonical frame: mirror and scale "
                "options apply to profile files only"
            )
        p = builtin_profile(str(spec))
    else:
        p = read_profile(
            path, kind=kind, canted=canted, length_unit=length_unit, mirror_y=mirror_y, mirror_z=mirror_z
        )
    if p.kind != kind:
        raise InvalidProfileError(f"'{spec}' is a {p.kind} profile, a {kind} profile is needed")
    return p.with_options(canted=True) if canted else p


#: A rail end this much deeper below the top of rail than the other end marks the measured gauge
#: face [m] (a MiniProf rail is measured down the gauge face, the field side only a little way).
GAUGE_FACE_DEPTH_MARGIN = 5e-3


def orientation_warnings(profile: Profile) -> list[str]:
    """Reasons to think ``profile`` is mirrored in y, as sentences (empty when it looks right).

    In the canonical right-side frame a rail's gauge face and a wheel's flange are at the smallest
    y (the track-centre side). A measured rail (e.g. MiniProf) reaches further down its gauge face
    than its field side: when its last point (field side) lies more than
    :data:`GAUGE_FACE_DEPTH_MARGIN` deeper below the top of rail than its first point, the gauge
    face is on the field side and the file needs ``mirror_y``. A wheel whose flange (largest z)
    lies in the field-side half is reported too (the readers mirror such wheels themselves, so
    this concerns profiles built by hand). Full, symmetric rail heads and flangeless wheels give
    no warning; the test is a heuristic, not a proof.
    """
    y, z = profile.y, profile.z
    if y.size < 3:
        return []
    out = []
    if profile.kind == "rail":
        top = float(z.min())
        first, last = float(z[0]) - top, float(z[-1]) - top
        if last > first + GAUGE_FACE_DEPTH_MARGIN:
            out.append(
                f"rail profile {profile.name!r} looks mirrored: it reaches {last * 1e3:.1f} mm below "
                f"the top of rail at its field-side end (y = {y[-1] * 1e3:.1f} mm) but only "
                f"{first * 1e3:.1f} mm at its track-centre end (y = {y[0] * 1e3:.1f} mm), so its "
                "gauge face seems to be on the field side; mirror y"
            )
    else:
        k = int(np.argmax(z))
        mid = 0.5 * float(y.min() + y.max())
        flange = float(z[k]) - float(np.median(z))
        if flange > 10e-3 and float(y[k]) > mid:
            out.append(
                f"wheel profile {profile.name!r} looks mirrored: its flange (largest z, at y = "
                f"{y[k] * 1e3:.1f} mm) is on the field side; mirror y"
            )
    return out
