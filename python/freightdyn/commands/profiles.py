"""The ``profiles`` subcommand: list the built-in profiles, or read and check profile files.

``freightdyn profiles`` lists the built-in names; ``freightdyn profiles FILE...`` reads each file
(format by extension, reader options as :func:`freightdyn.profiles.read_profile`) and prints its
kind, point count and extent [mm] in the canonical frame, or the reason it is rejected (exit
status 1), and warns when a rail looks mirrored.
"""

from __future__ import annotations

import argparse
import sys

from freightdyn.commands._help import Formatter
from freightdyn.commands.geometry import _scale
from freightdyn.errors import FreightDynError
from freightdyn.profiles import builtin_names, orientation_warnings, read_profile

__all__ = ["register"]


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``profiles`` subcommand."""
    p = sub.add_parser(
        "profiles",
        formatter_class=Formatter,
        help="list built-in wheel/rail profiles or check profile files",
        description="Without files: list the built-in profiles. With files: read and validate them.",
    )
    p.add_argument("files", nargs="*", help="profile files to read and check")
    p.add_argument("--kind", choices=("wheel", "rail"), default=None, help="kind of plain-table files")
    p.add_argument("--mirror-y", action="store_true", help="mirror the lateral coordinate of every file")
    p.add_argument(
        "--mirror-z",
        choices=("auto", "yes", "no"),
        default="auto",
        help="mirror the vertical coordinate (auto: detect it from the side faces)",
    )
    p.add_argument(
        "--scale",
        type=_scale,
        default=1e-3,
        metavar="UNIT",
        help="plain tables: length unit, mm, m, in, cm or metres per file unit (default: mm)",
    )
    p.add_argument("--canted", action="store_true", help="rails: the cant is already in the profile")
    p.set_defaults(run=_run)


def _run(args: argparse.Namespace) -> int:
    if not args.files:
        for name, text in builtin_names():
            print(f"{name:<14} {text}")
        return 0
    status = 0
    for f in args.files:
        try:
            p = read_profile(
                f,
                kind=args.kind,
                length_unit=args.scale,
                mirror_y=args.mirror_y,
                mirror_z=args.mirror_z,
                canted=args.canted,
            )
        except FreightDynError as e:
            print(f"freightdyn profiles: error: {f}: rejected: {e}", file=sys.stderr)
            status = 1
            continue
        print(
            f"{f}: {p.kind}, {len(p)} points, y {p.y.min() * 1e3:.2f}..{p.y.max() * 1e3:.2f} mm, "
            f"z {p.z.min() * 1e3:.2f}..{p.z.max() * 1e3:.2f} mm" + (", canted" if p.canted else "")
        )
        for w in orientation_warnings(p):
            print(f"{f}: warning: {w} (--mirror-y)", file=sys.stderr)
    return status
