"""The ``geometry`` subcommand: the wheel/rail constraint table of a wheelset on a track.

``freightdyn geometry --wheel W --rail R [--wheel-right W2 --rail-right R2] --gauge 1.435
--gauge-height 0.014 --cant 0.025 --flange-back 1.360 --nominal-radius 0.46 --y-min -0.012
--y-max 0.012 --y-step 0.0005 --out table.csv [--plot fig.png]``. All lengths in metres, angles
in radians; W and R are files or built-in names (``freightdyn profiles`` lists them). The CSV has
one row per y with the columns of :data:`freightdyn.geometry.CSV_COLUMNS`.
"""

from __future__ import annotations

import argparse

from freightdyn import _args
from freightdyn._io import atomic_path, check_output
from freightdyn.geometry import (
    CSV_COLUMNS,
    ELASTIC_CSV_COLUMNS,
    Smoothing,
    Track,
    constraint_table,
    plot_constraints,
)
from freightdyn.profiles import load_profile

__all__ = ["register"]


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
            ".whl/.ban MiniProf, other = 2-column table in mm) or a built-in name."
        ),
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
        help="depth of the gauge points below the top of rail [m] (default %(default)s)",
    )
    p.add_argument(
        "--cant",
        type=_args.cli_finite,
        default=0.025,
        help="rail inclination towards the track centre [rad] (default %(default)s, i.e. 1:40); "
        "ignored for rail files that are already canted",
    )
    p.add_argument("--rail-canted", action="store_true", help="the rail profiles already contain the cant")
    p.add_argument(
        "--flange-back",
        type=_args.cli_finite,
        default=1.360,
        help="flange-back distance [m] (default %(default)s)",
    )
    p.add_argument(
        "--wheel-flange-back-position",
        type=_args.cli_finite,
        default=None,
        help="lateral position of the flange back in the wheel profile's coordinates [m] "
        "(default: built-in value, else the profile's innermost point)",
    )
    p.add_argument(
        "--nominal-radius",
        type=_args.cli_positive,
        default=0.46,
        help="wheel radius at profile z = 0 [m] (default %(default)s)",
    )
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
        help="spline smoothing parameter lambda [m^3] (0 = none)",
    )
    p.add_argument(
        "--yaw",
        type=_args.cli_finite,
        default=0.0,
        help="wheelset yaw [rad], |yaw| <= 0.1, positive turns the front to the right (default 0)",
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


def _run(args: argparse.Namespace) -> int:
    check_output("--out", args.out)
    if args.plot:
        check_output("--plot", args.plot, plot=True)
    _args.grid_count(
        ("--y-min", args.y_min),
        ("--y-max", args.y_max),
        ("--y-step", args.y_step),
        "m",
        _args.MAX_GEOMETRY_ROWS,
    )
    wheel = load_profile(args.wheel, kind="wheel")
    rail = load_profile(args.rail, kind="rail", canted=args.rail_canted)
    wheel_r = load_profile(args.wheel_right, kind="wheel") if args.wheel_right else None
    rail_r = load_profile(args.rail_right, kind="rail", canted=args.rail_canted) if args.rail_right else None
    if args.wheel_flange_back_position is not None:
        fb = args.wheel_flange_back_position
        wheel = wheel.with_options(flange_back=fb)
        wheel_r = wheel_r.with_options(flange_back=fb) if wheel_r else None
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
