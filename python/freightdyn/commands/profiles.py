"""The ``profiles`` subcommand: list the built-in profiles, or read and check profile files.

``freightdyn profiles`` lists the built-in names; ``freightdyn profiles FILE...`` reads each file
(format by extension) and prints its kind, point count and extent [mm] in the canonical frame, or
the reason it is rejected (exit status 1).
"""

from __future__ import annotations

import argparse
import sys

from freightdyn.errors import FreightDynError
from freightdyn.profiles import builtin_names, read_profile

__all__ = ["register"]


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``profiles`` subcommand."""
    p = sub.add_parser(
        "profiles",
        help="list built-in wheel/rail profiles or check profile files",
        description="Without files: list the built-in profiles. With files: read and validate them.",
    )
    p.add_argument("files", nargs="*", help="profile files to read and check")
    p.add_argument("--kind", choices=("wheel", "rail"), default=None, help="kind of plain-table files")
    p.set_defaults(run=_run)


def _run(args: argparse.Namespace) -> int:
    if not args.files:
        for name, text in builtin_names():
            print(f"{name:<14} {text}")
        return 0
    status = 0
    for f in args.files:
        try:
            p = read_profile(f, kind=args.kind)
        except FreightDynError as e:
            print(f"freightdyn profiles: error: {f}: rejected: {e}", file=sys.stderr)
            status = 1
            continue
        print(
            f"{f}: {p.kind}, {len(p)} points, y {p.y.min() * 1e3:.2f}..{p.y.max() * 1e3:.2f} mm, "
            f"z {p.z.min() * 1e3:.2f}..{p.z.max() * 1e3:.2f} mm" + (", canted" if p.canted else "")
        )
    return status
