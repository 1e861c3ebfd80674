"""The ``geometry`` subcommand: the wheel/rail constraint table of a wheelset on a track.

``freightdyn geometry --wheel W --rail R [--wheel-right W2 --rail-right R2] --gauge 1.435
--gauge-height 0.014 --cant 0.025 --flange-back 1.360 --nominal-radius 0.46 --y-min -0.012
--y-max 0.012 --y-step 0.0005 --out table.csv [--plot fig.png]``. All lengths in metres, angles
in radians; W and R are files or built-in names (``freightdyn profiles`` lists them). The CSV has
one row per y with the columns of :data:`freightdyn.geometry.CSV_COLUMNS`.

Each profile has the reader options of :func:`freightdyn.profiles.read_profile` (``--rail-mirror-y``,
``--rail-mirror-z``, ``--rail-canted``, ``--rail-scale``; wheels also ``--wheel-flange-back-position``);
the right-side profiles take the left side's options unless given their own. A rail that looks
mirrored (:func:`freightdyn.profiles.orientation_warnings`) or a contact point that sits at the end
of a profile is reported on stderr, naming the flag that is likely missing.
"""

from __future__ import annotations

import argparse
import sys
from typing import Any, Literal

import numpy as np

from freightdyn import _args
from freightdyn._io import atomic_path, check_output
from freightdyn._plotting import require_matplotlib
from freightdyn.commands._help import Formatter
from freightdyn.errors import InvalidInputError
from freightdyn.geometry import (
    CSV_COLUMNS,
    ELASTIC_CSV_COLUMNS,
    GeometryTable,
    Smoothing,
    Track,
    constraint_table,
    plot_constraints,
)
from freightdyn.profiles import Profile, load_profile, orientation_warnings

__all__ = ["register"]

#: Length units a plain-table profile file may be in, by name [m per file unit].
SCALES = {"mm": 1e-3, "m": 1.0, "in": 0.0254, "cm": 1e-2}

#: Contact points closer than this to a profile's first or last point are "at its end" [m].
END_TOLERANCE = 0.3e-3


def _scale(text: str) -> float:
    """``--*-scale``: a unit name (mm, m, in, cm) or metres per file unit."""
    if text in SCALES:
        return SCALES[text]
    try:
        v = float(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(
            f"expected mm, m, in, cm or a number of metres per file unit, got {text!r}"
        ) from exc
    if not (v > 0 and np.isfinite(v)):
        raise argparse.ArgumentTypeError(f"must be > 0 metres per file unit, got {text!r}")
    return v


def _profile_options(p: argparse.ArgumentParser, side: str, kind: str, right: bool) -> None:
    """Reader options of one profile (``side`` = wheel, rail, wheel-right or rail-right)."""
    g = p.add_argument_group(
        f"{side} profile file options" + (" (default: as the left one)" if right else "")
    )
    inherit = " (default: as --" + side.removesuffix("-right") + ")" if right else ""
    g.add_argument(
        f"--{side}-mirror-y",
        action=argparse.BooleanOptionalAction,
        default=None if right else False,
        help="mirror the lateral coordinate after the file's own options: for files whose "
        + ("flange" if kind == "wheel" else "gauge face")
        + " is at +y, e.g. most MiniProf rails"
        + (inherit or " (default: no)"),
    )
    g.add_argument(
        f"--{side}-mirror-z",
        choices=("auto", "yes", "no"),
        default=None if right else "auto",
        help="mirror the vertical coordinate: auto detects it from the side faces"
        + (inherit or " (default: %(default)s)"),
    )
    g.add_argument(
        f"--{side}-scale",
        type=_scale,
        default=None if right else 1e-3,
        metavar="UNIT",
        help="plain-table files only: their length unit, mm, m, in, cm or metres per file unit "
        "(MiniProf and SIMPACK files are in mm)" + (inherit or " (default: mm)"),
    )
    if kind == "rail":
        g.add_argument(
            f"--{side}-canted",
            action=argparse.BooleanOptionalAction,
            default=None if right else False,
            help="the rail cant is already in the profile's coordinates, so --cant is not applied "
            "(SIMPACK files saying 'already canted' set this themselves)" + (inherit or " (default: no)"),
        )
    else:
        g.add_argument(
            f"--{side}-flange-back-position",
            type=float,
            default=None,
            metavar="Y",
            help="lateral position of the flange back in the wheel profile's own coordinates [m] "
            "(before mirroring; "
            + (
                "default: as --wheel-flange-back-position)"
                if right
                else "default: the built-in value, else the profile's innermost point)"
            ),
        )


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``geometry`` subcommand."""
    p = sub.add_parser(
        "geometry",
        help="wheel/rail contact geometry: constraint functions vs lateral displacement",
        description=(
            "Rigid contact geometry of a wheelset on a track (minimum vertical gap, roll and rise "
            "keeping both wheels in contact). Lengths in metres, angles in radians. The gauge is "
            "measured between the gauge faces at --gauge-height below the top of rail (14 mm in "
            "Europe, 5/8 in = 0.015875 m in North America). Profiles: a file (.prw/.prr SIMPACK, "
            ".whl/.ban MiniProf, other = 2-column table, mm unless --*-scale) or a built-in name. "
            "Profiles are used in the right-side frame: y towards the field side, z down, the wheel "
            "flange and the rail gauge face at the smallest y; MiniProf rails usually need "
            "--rail-mirror-y."
        ),
        formatter_class=Formatter,
    )
    p.add_argument("--wheel", required=True, help="wheel profile (left, and right unless --wheel-right)")
    p.add_argument("--rail", required=True, help="rail profile (left, and right unless --rail-right)")
    p.add_argument("--wheel-right", default=None, help="right wheel profile for asymmetric pairs")
    p.add_argument("--rail-right", default=None, help="right rail profile for asymmetric pairs")
    p.add_argument(
        "--gauge", type=_args.cli_positive, default=1.435, help="track gauge [m] (default %(default)s)"
    )
    p.add_argument(
        "--gauge-height",
        type=_args.cli_finite,
        default=0.014,
        help="depth of the gauge points below the top of rail [m]",
    )
    p.add_argument(
        "--cant",
        type=_args.cli_finite,
        default=0.025,
        help="rail inclination towards the track centre [rad] (0.025 = 1:40); "
        "not applied to rails that are already canted (--rail-canted)",
    )
    p.add_argument("--flange-back", type=float, default=1.360, help="flange-back distance [m]")
    p.add_argument(
        "--nominal-radius",
        type=_args.cli_positive,
        default=0.46,
        help="wheel radius at wheel-profile z = 0 [m]",
    )
    for side, kind, right in (
        ("wheel", "wheel", False),
        ("rail", "rail", False),
        ("wheel-right", "wheel", True),
        ("rail-right", "rail", True),
    ):
        _profile_options(p, side, kind, right)
    p.add_argument("--y-min", type=_args.cli_finite, default=-0.012, help="first lateral displacement [m]")
    p.add_argument("--y-max", type=_args.cli_finite, default=0.012, help="last lateral displacement [m]")
    p.add_argument("--y-step", type=_args.cli_positive, default=0.0005, help="displacement step [m]")
    p.add_argument(
        "--smoothing-method",
        choices=("spline", "quartic"),
        default="spline",
        help="profile fit: cubic smoothing spline or piecewise quartic least squares",
    )
    p.add_argument(
        "--smoothing",
        type=_args.cli_finite,
        default=0.0,
        help="smoothing parameter λ of the cubic smoothing spline [m³]: 0 interpolates the points "
        "(designed profiles); about 1e-8 for measured (MiniProf) profiles. CONTACT's SMOOTH is the "
        "same λ in mm³: SMOOTH = 10 is 1e-8 m³",
    )
    p.add_argument(
        "--yaw",
        type=_args.cli_finite,
        default=0.0,
        help="wheelset yaw [rad], |yaw| <= 0.1, positive turns the front to the right",
    )
    p.add_argument(
        "--classical-kinematics",
        action="store_true",
        help="small-angle constraint relations: the roll moves the wheel points only vertically",
    )
    p.add_argument(
        "--wheel-load",
        type=_args.cli_finite,
        default=None,
        help="vertical load per wheel [N]: also write the elastic contact reference points "
        "(elastic_* columns; zero yaw only)",
    )
    p.add_argument("--out", required=True, help="CSV file to write")
    p.add_argument("--plot", default=None, help="also draw the constraint functions into this image")
    p.set_defaults(run=_run)


def _opt(args: argparse.Namespace, side: str, name: str) -> Any:
    """Option ``name`` of profile ``side``; a right-side option left unset takes the left one's."""
    value = getattr(args, f"{side}_{name}".replace("-", "_"))
    if value is None and side.endswith("-right"):
        value = getattr(args, f"{side.removesuffix('-right')}_{name}".replace("-", "_"))
    return value


def _load(args: argparse.Namespace, side: str, kind: Literal["wheel", "rail"]) -> Profile:
    spec = getattr(args, side.replace("-", "_"))
    mirror_z: Literal["auto", "yes", "no"] = _opt(args, side, "mirror_z")
    prof = load_profile(
        spec,
        kind=kind,
        canted=bool(_opt(args, side, "canted")) if kind == "rail" else False,
        length_unit=_opt(args, side, "scale"),
        mirror_y=bool(_opt(args, side, "mirror_y")),
        mirror_z=mirror_z,
    )
    if kind == "wheel":
        fb = _opt(args, side, "flange_back_position")
        if fb is not None:
            prof = prof.with_options(flange_back=fb)
    return prof


def _warn(message: str) -> None:
    print(f"freightdyn geometry: warning: {message}", file=sys.stderr)


def _contacts_at_ends(table: GeometryTable, flags: dict[str, str]) -> list[str]:
    """Warnings for contact points within :data:`END_TOLERANCE` of a profile's first or last point."""
    wl, wr, rl, rr = table.profiles
    out = []
    for body, prof, side in (
        ("wheel", wl, "left"),
        ("wheel", wr, "right"),
        ("rail", rl, "left"),
        ("rail", rr, "right"),
    ):
        yc = table[f"{body}_contact_y_{side}"]
        lo, hi = float(prof.y.min()), float(prof.y.max())
        at_end = (np.abs(yc - lo) < END_TOLERANCE) | (np.abs(yc - hi) < END_TOLERANCE)
        n = int(np.count_nonzero(at_end))
        if n:
            where = float(yc[at_end][0])
            flag = flags[body if side == "left" else f"{body}-right"]
            out.append(
                f"the {side} {body} contact sits at the end of profile {prof.name!r} "
                f"(y = {where * 1e3:.2f} mm, profile {lo * 1e3:.2f}..{hi * 1e3:.2f} mm) in {n} of "
                f"{len(table)} rows: the table there is not a contact; is the profile mirrored "
                f"(--{flag}-mirror-y), or the y range wider than the profile?"
            )
    return out


def _run(args: argparse.Namespace) -> int:
    check_output("--out", args.out)
    if args.plot:
        check_output("--plot", args.plot, plot=True)
        require_matplotlib()
    _args.grid_count(
        ("--y-min", args.y_min),
        ("--y-max", args.y_max),
        ("--y-step", args.y_step),
        "m",
        _args.MAX_GEOMETRY_ROWS,
    )
    wheel = _load(args, "wheel", "wheel")
    rail = _load(args, "rail", "rail")
    wheel_r = _load(args, "wheel-right", "wheel") if args.wheel_right else None
    rail_r = _load(args, "rail-right", "rail") if args.rail_right else None
    if args.wheel_right is None and args.wheel_right_flange_back_position is not None:
        raise InvalidInputError("--wheel-right-flange-back-position needs --wheel-right")
    flags = {"wheel": "wheel", "rail": "rail", "wheel-right": "wheel", "rail-right": "rail"}
    if args.wheel_right:
        flags["wheel-right"] = "wheel-right"
    if args.rail_right:
        flags["rail-right"] = "rail-right"
    for side, prof in (("rail", rail), ("rail-right", rail_r), ("wheel", wheel), ("wheel-right", wheel_r)):
        if prof is not None:
            for w in orientation_warnings(prof):
                _warn(f"{w} (--{side}-mirror-y)")
    track = Track(
        gauge=args.gauge,
        gauge_height=args.gauge_height,
        cant=args.cant,
        flange_back_distance=args.flange_back,
        nominal_radius=args.nominal_radius,
    )
    table = constraint_table(
        wheel=wheel,
        rail=rail,
        wheel_right=wheel_r,
        rail_right=rail_r,
        track=track,
        y_min=args.y_min,
        y_max=args.y_max,
        y_step=args.y_step,
        smoothing=Smoothing(method=args.smoothing_method, smoothing=args.smoothing),
        yaw=args.yaw,
        classical_kinematics=args.classical_kinematics,
        wheel_load=args.wheel_load,
    )
    for w in _contacts_at_ends(table, flags):
        _warn(w)
    columns = CSV_COLUMNS
    if args.yaw != 0.0:
        columns += ("wheel_contact_x_left", "wheel_contact_x_right")
    if args.wheel_load is not None:
        columns += ELASTIC_CSV_COLUMNS
    table.to_csv(args.out, columns=columns)
    jumps = int(table["jump_left"].sum() + table["jump_right"].sum())
    print(
        f"wrote {len(table)} rows to {args.out}; rolling-line offset {table.rolling_line_offset:.6g} m; "
        f"{jumps} contact jump(s)"
    )
    if args.plot:
        fig = plot_constraints(table)
        with atomic_path(args.plot) as tmp:
            fig.savefig(tmp, dpi=110)
        print(f"wrote {args.plot}")
    return 0
