"""The ``hertz`` subcommand: Hertz contact of a wheel on a rail.

A worked freight-car example by default; ``--json`` for machine-readable output. Lengths [m],
forces [N], moduli [Pa], angles [rad]; customary-unit columns are printed beside the SI ones for
reading only.
"""

from __future__ import annotations

import argparse
import json
import math

from freightdyn import _args, units
from freightdyn.commands._help import Formatter
from freightdyn.contact import STEEL_POISSON_RATIO, STEEL_YOUNG_MODULUS, hertz

__all__ = ["register"]

#: The worked example: a 33 in wheel with a conical (laterally straight) tread on a rail head of
#: 10 in crown radius, steel on steel, 100 kN (22.5 kip) wheel load.
DEFAULT_WHEEL_RADIUS = 0.4191  # [m] = 16.5 in
DEFAULT_RAIL_PROFILE_RADIUS = 0.254  # [m] = 10 in
DEFAULT_NORMAL_FORCE = 1.0e5  # [N]


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``hertz`` subcommand."""
    p = sub.add_parser(
        "hertz",
        formatter_class=Formatter,
        help="Hertz contact ellipse and pressure of a wheel on a rail",
        description=(
            "Hertz normal contact of a wheel on a rail. Radii in metres (inf for flat, negative for "
            "concave), load in newtons, moduli in pascals. Defaults: a 33 in freight wheel with a "
            "conical tread on a 10 in crown-radius rail head under 100 kN."
        ),
    )
    p.add_argument(
        "--wheel-radius",
        type=_args.cli_float,
        default=DEFAULT_WHEEL_RADIUS,
        help="wheel rolling radius [m] (default %(default)s)",
    )
    p.add_argument(
        "--wheel-profile-radius",
        type=_args.cli_float,
        default=math.inf,
        help="wheel profile radius across the tread [m]; inf for a cone, negative in a "
        "flange throat (default %(default)s)",
    )
    p.add_argument(
        "--rail-radius",
        type=_args.cli_float,
        default=math.inf,
        help="rail radius along the track [m] (default %(default)s: straight rail)",
    )
    p.add_argument(
        "--rail-profile-radius",
        type=_args.cli_float,
        default=DEFAULT_RAIL_PROFILE_RADIUS,
        help="rail head profile radius [m] (default %(default)s)",
    )
    p.add_argument(
        "--angle",
        type=_args.cli_float,
        default=0.0,
        help="angle between the principal planes of wheel and rail [rad] (default 0)",
    )
    p.add_argument(
        "--normal-force",
        type=_args.cli_float,
        default=DEFAULT_NORMAL_FORCE,
        help="normal load [N] (default %(default)s)",
    )
    p.add_argument(
        "--young-modulus",
        type=_args.cli_float,
        default=STEEL_YOUNG_MODULUS,
        help="Young's modulus of the wheel [Pa] (default %(default)s)",
    )
    p.add_argument(
        "--poisson-ratio",
        type=_args.cli_float,
        default=STEEL_POISSON_RATIO,
        help="Poisson's ratio of the wheel [-] (default %(default)s)",
    )
    p.add_argument(
        "--young-modulus-2",
        type=_args.cli_float,
        default=None,
        help="Young's modulus of the rail [Pa] (default: same as the wheel)",
    )
    p.add_argument(
        "--poisson-ratio-2",
        type=_args.cli_float,
        default=None,
        help="Poisson's ratio of the rail [-] (default: same as the wheel)",
    )
    p.add_argument("--json", action="store_true", help="print the result as JSON (SI units)")
    p.set_defaults(run=_run_hertz)


def _run_hertz(args: argparse.Namespace) -> int:
    result = hertz(
        radii=(args.wheel_radius, args.wheel_profile_radius, args.rail_radius, args.rail_profile_radius),
        angle=args.angle,
        normal_force=args.normal_force,
        young_modulus=args.young_modulus,
        poisson_ratio=args.poisson_ratio,
        young_modulus_2=args.young_modulus_2,
        poisson_ratio_2=args.poisson_ratio_2,
    )
    if args.json:
        # Strict JSON has no infinity: flat radii are written as the string "inf".
        inputs = {
            k: (str(v) if isinstance(v, float) and not math.isfinite(v) else v)
            for k, v in vars(args).items()
            if k not in ("run", "json", "command")
        }
        print(json.dumps({"input": inputs, "result": result.to_dict()}, indent=2, allow_nan=False))
        return 0
    rows = [
        ("semi-axis a (rolling direction)", result.a, "m", units.from_si(result.a, "mm"), "mm"),
        ("semi-axis b (lateral)", result.b, "m", units.from_si(result.b, "mm"), "mm"),
        ("ellipse ratio a/b", result.ellipse_ratio, "-", result.ellipse_ratio, "-"),
        ("axis angle", result.axis_angle, "rad", math.degrees(result.axis_angle), "deg"),
        ("maximum pressure p0", result.max_pressure, "Pa", units.from_si(result.max_pressure, "ksi"), "ksi"),
        ("mean pressure", result.mean_pressure, "Pa", units.from_si(result.mean_pressure, "ksi"), "ksi"),
        ("approach", result.approach, "m", units.from_si(result.approach, "mm"), "mm"),
        (
            "effective modulus E*",
            result.effective_modulus,
            "Pa",
            units.from_si(result.effective_modulus, "ksi"),
            "ksi",
        ),
        ("Hertz coefficient m", result.coefficient_m, "-", result.coefficient_m, "-"),
        ("Hertz coefficient n", result.coefficient_n, "-", result.coefficient_n, "-"),
    ]
    print(
        f"Hertz contact: wheel radius {args.wheel_radius:.4g} m, wheel profile radius "
        f"{args.wheel_profile_radius:.4g} m, rail radius {args.rail_radius:.4g} m, rail profile radius "
        f"{args.rail_profile_radius:.4g} m, N = {args.normal_force:.4g} N"
    )
    width = max(len(r[0]) for r in rows)
    for name, si, si_unit, alt, alt_unit in rows:
        print(f"  {name:<{width}}  {si:>14.6e} {si_unit:<4} {alt:>12.5g} {alt_unit}")
    return 0
