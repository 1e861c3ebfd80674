"""The ``init`` subcommand: write a built-in vehicle as an editable model file (TOML).

``freightdyn init --vehicle ln-hopper --config 6 --model 17dof --out car.toml`` writes the model
description the analyses use (bodies, DOFs, elements, SI units); edit it and read it back with
``--model-file``. ``freightdyn init --list`` lists the built-in vehicles;
``freightdyn init --study study.toml`` writes the built-in configuration of ``freightdyn study``.
"""

from __future__ import annotations

import argparse
import os
import tempfile
from pathlib import Path

from freightdyn.errors import InvalidInputError
from freightdyn.models.freight import MODELS
from freightdyn.models.vehicles import built_in_vehicles, vehicle

__all__ = ["register"]


def _write_atomic(path: Path, text: str, *, force: bool) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same directory and a rename."""
    if path.exists() and not force:
        raise InvalidInputError(f"--out {path}: the file exists (give --force to replace it)")
    directory = path.parent if str(path.parent) else Path(".")
    if not directory.is_dir():
        raise InvalidInputError(f"--out {path}: directory {directory} does not exist")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=directory)
    except OSError as exc:
        raise InvalidInputError(f"--out {path}: cannot write in {directory}: {exc.strerror}") from exc
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise InvalidInputError(f"--out {path}: cannot write: {exc.strerror}") from exc


def _run(args: argparse.Namespace) -> int:
    if args.study is not None:
        from freightdyn.study.config import default_config

        if args.vehicle is not None or args.out is not None:
            raise InvalidInputError(
                "--study writes the study configuration: give it without --vehicle and --out"
            )
        _write_atomic(args.study, default_config().to_toml(), force=args.force)
        print(
            f"wrote {args.study}: the built-in study configuration (freightdyn study --config {args.study})"
        )
        return 0
    if args.list:
        for v in built_in_vehicles():
            models = f"models {', '.join(MODELS)}" if v.freight_car else "no model variants"
            print(f"{v.name:<22} configurations 1-{v.configurations}; {models}: {v.description}")
        return 0
    if args.vehicle is None or args.out is None:
        raise InvalidInputError("give --vehicle and --out (or --list)")
    model = vehicle(args.vehicle, args.config, args.model)
    _write_atomic(args.out, model.to_toml(), force=args.force)
    print(f"wrote {args.out}: {model.name}, {len(model.dof_names)} DOF, {len(model.element_names)} elements")
    return 0


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``init`` subcommand."""
    p = sub.add_parser(
        "init",
        help="write a built-in vehicle as an editable model file (TOML)",
        description=(
            "Write a built-in vehicle (--vehicle, --config, --model) as a model description file "
            "(bodies, DOFs, elements; SI units) to edit and read back with --model-file; --list "
            "lists the built-in vehicles."
        ),
    )
    p.add_argument("--list", action="store_true", help="list the built-in vehicles and exit")
    p.add_argument("--vehicle", help="built-in vehicle name (see --list)")
    p.add_argument("--config", type=int, default=1, help="vehicle configuration, from 1 (default 1)")
    p.add_argument(
        "--model",
        choices=tuple(MODELS),
        help="freight-car model (default 9dof for freight cars; none for the other vehicles)",
    )
    p.add_argument("--out", type=Path, help="model file to write (TOML)")
    p.add_argument("--force", action="store_true", help="replace --out (or --study) if it exists")
    p.add_argument(
        "--study",
        type=Path,
        metavar="FILE",
        help="write the built-in configuration of `freightdyn study` (TOML, SI units) to FILE instead",
    )
    p.set_defaults(run=_run)
