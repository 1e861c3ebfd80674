"""The ``study`` and ``sweep`` subcommands: the report's studies end to end, and parameter sweeps.

``freightdyn study --out report`` runs every registered study on the built-in L&N hopper (its
eight configurations) and writes ``report/report.html`` (self-contained: figures embedded) and the
data behind each figure in ``report/data/``; ``--quick`` a reduced version in under a minute,
``--only NAME`` (repeatable) some studies, ``--config FILE`` the inputs from a TOML file
(``freightdyn init --study FILE`` writes the built-in one), ``--list`` lists the studies.

``freightdyn sweep`` evaluates the linear critical speed of a built-in car over a grid
(``--grid PATH=start:stop:step`` or ``PATH=v1,v2,...``, repeatable) or a Latin-hypercube sample
(``--sample N --range PATH=low:high``) through Dask, streaming each run to a Parquet directory;
rerunning the same command resumes.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path
from typing import Any

import numpy as np

from freightdyn import _args
from freightdyn.commands._help import Formatter
from freightdyn.errors import InvalidInputError
from freightdyn.models.freight import MODELS

__all__ = ["register"]


def _say(line: str) -> None:
    print(line, file=sys.stderr, flush=True)


def _client(args: argparse.Namespace) -> tuple[Any, Any]:
    """(client, local cluster or None), or (None, None) to run serially."""
    if not (args.scheduler or args.workers):
        return None, None
    from freightdyn.study.sweep import distributed_module

    dist = distributed_module()
    if args.scheduler:
        return dist.Client(args.scheduler), None
    cluster = dist.LocalCluster(
        n_workers=args.workers, threads_per_worker=1, dashboard_address=None, silence_logs=50
    )
    return dist.Client(cluster), cluster


def _run_study(args: argparse.Namespace) -> int:
    from freightdyn.study import STUDIES, default_config, load_config, run_studies

    if args.list:
        for s in STUDIES.values():
            state = "" if s.run else f"  [not yet available: needs issue {s.issue}]"
            print(f"{s.name:<24} {s.figure:<32} {s.title}{state}")
        return 0
    if args.out is None:
        raise InvalidInputError("give --out DIR (or --list)")
    if args.out.exists() and not args.out.is_dir():
        raise InvalidInputError(f"--out {args.out}: exists and is not a directory")
    config = load_config(args.config) if args.config else default_config()
    client, cluster = _client(args)
    try:
        report = run_studies(
            args.out,
            config=config,
            quick=args.quick,
            only=args.only,
            progress=_say,
            client=client,
            command="freightdyn " + shlex.join(sys.argv[1:]) if sys.argv else "freightdyn study",
        )
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    failed = [r.study.name for r in report.runs if r.study.run is not None and r.result is None]
    print(f"wrote {report.path} ({len(report.runs)} studies, {report.seconds:.1f} s)")
    if failed:
        raise InvalidInputError(
            f"studies failed: {', '.join(failed)} (their sections in {report.path} say why)"
        )
    return 0


def _values(spec: str, option: str) -> tuple[str, list[float]]:
    path, sep, text = spec.partition("=")
    if not sep or not path:
        raise InvalidInputError(f"{option} {spec!r}: expected PATH=start:stop:step or PATH=v1,v2,...")
    try:
        if ":" in text:
            a, b, s = (float(x) for x in text.split(":"))
            n = _args.grid_count(
                (f"{option} start", a), (f"{option} stop", b), (f"{option} step", s), "", 1e6
            )
            return path, [a + s * i for i in range(n)]
        return path, [float(x) for x in text.split(",")]
    except ValueError as exc:
        raise InvalidInputError(f"{option} {spec!r}: not numbers: {exc}") from exc


def _run_sweep(args: argparse.Namespace) -> int:
    from freightdyn.study import sweep

    base = {
        "vehicle": args.vehicle,
        "config": args.config,
        "model": args.model,
        "v_min": args.v_min,
        "v_max": args.v_max,
        "step": args.step,
        "tolerance": args.tolerance,
    }
    if args.sample:
        ranges = {}
        for spec in args.range or []:
            path, vals = _values(spec.replace(":", ",", 1) if spec.count(":") == 1 else spec, "--range")
            if len(vals) != 2:
                raise InvalidInputError(f"--range {spec!r}: expected PATH=low:high")
            ranges[path] = (vals[0], vals[1])
        if not ranges:
            raise InvalidInputError("--sample needs at least one --range PATH=low:high")
        points = sweep.sample(args.sample, ranges, seed=args.seed, base=base)
    else:
        axes = dict(_values(g, "--grid") for g in args.grid or [])
        if not axes:
            raise InvalidInputError("give --grid PATH=start:stop:step (repeatable) or --sample N")
        points = sweep.grid(base, **axes)

    def progress(done: int, total: int) -> None:
        _say(f"sweep: {done}/{total} runs")

    res = sweep.run_sweep(
        points,
        args.out,
        scheduler=args.scheduler,
        workers=args.workers,
        threads_per_worker=args.threads,
        processes=not args.threads_only,
        progress=progress,
    )
    table = sweep.read_sweep(args.out)
    v = np.asarray(table.column("critical_speed").to_numpy(zero_copy_only=False), dtype=np.float64)
    ok = v[np.isfinite(v)]
    span = f"{ok.min():.3f} to {ok.max():.3f} m/s" if ok.size else "none found (stable in range)"
    print(
        f"wrote {res.directory}: {res.total} runs ({res.skipped} already there, {res.computed} computed) "
        f"in {res.seconds:.1f} s; critical speeds {span}"
    )
    return 0


def register(sub: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add the ``study`` and ``sweep`` subcommands."""
    p = sub.add_parser(
        "study",
        help="the report's studies end to end: an HTML report with figures and data",
        description=(
            "Run the report's studies (geometry, root loci and critical speeds, the chapter 3 "
            "sensitivity studies) on the built-in L&N hopper and write DIR/report.html (self-contained) "
            "and the data behind every figure in DIR/data/. Studies that need analyses still to come "
            "appear as marked sections. Progress goes to stderr."
        ),
        epilog="Example: freightdyn study --out report --quick. Speeds [m/s]; see --config for the inputs.",
        formatter_class=Formatter,
    )
    p.add_argument("--out", type=Path, help="output directory (created): report.html, data/, config.toml")
    p.add_argument(
        "--quick", action="store_true", help="reduced version: fewer configurations and sweep points"
    )
    p.add_argument(
        "--only", action="append", metavar="NAME", help="run only this study (repeatable; see --list)"
    )
    p.add_argument(
        "--config", type=Path, help="study configuration (TOML; freightdyn init --study FILE writes one)"
    )
    p.add_argument("--list", action="store_true", help="list the studies and exit")
    p.add_argument(
        "--scheduler", help="Dask scheduler address for the critical-speed sweeps (default: serial)"
    )
    p.add_argument(
        "--workers",
        type=_args.cli_positive_int,
        default=None,
        help="local Dask workers (default: none, serial)",
    )
    p.set_defaults(run=_run_study)

    q = sub.add_parser(
        "sweep",
        help="critical speed over a parameter grid or sample, through Dask, to Parquet (resumable)",
        description=(
            "Evaluate the linear critical speed of a built-in freight car at every point of a grid "
            "(--grid) or a Latin-hypercube sample (--sample, --range) through Dask (a local cluster, or "
            "--scheduler), writing each run to the Parquet directory --out as it finishes; rerun the "
            "same command to resume an interrupted sweep. PATH is a model parameter path, globs "
            "allowed: '*contact.creep_scale', '*.axle.stiffness', 'front_truck.warp_stiffness.stiffness'."
        ),
        epilog="Example: freightdyn sweep --grid '*contact.creep_scale=0.2:1.0:0.1' --out creep.parquet. "
        "Values in SI units.",
        formatter_class=Formatter,
    )
    q.add_argument("--vehicle", default="ln-hopper", choices=("ln-hopper", "flat-car"), help="built-in car")
    q.add_argument("--config", type=_args.cli_positive_int, default=6, help="configuration")
    q.add_argument("--model", default="9dof", choices=tuple(MODELS), help="model")
    q.add_argument(
        "--grid", action="append", metavar="PATH=VALUES", help="grid axis: start:stop:step or v1,v2,..."
    )
    q.add_argument("--sample", type=_args.cli_positive_int, help="number of Latin-hypercube points")
    q.add_argument(
        "--range", action="append", metavar="PATH=LOW:HIGH", help="sampled range [SI] (repeatable)"
    )
    q.add_argument("--seed", type=int, default=0, help="seed of --sample")
    q.add_argument("--v-min", type=_args.cli_positive, default=1.0, help="lower end of the search [m/s]")
    q.add_argument("--v-max", type=_args.cli_positive, default=100.0, help="upper end of the search [m/s]")
    q.add_argument("--step", type=_args.cli_positive, default=1.0, help="scan step of the search [m/s]")
    q.add_argument("--tolerance", type=_args.cli_positive, default=0.01, help="bracket width [m/s]")
    q.add_argument("--out", type=Path, required=True, help="Parquet directory of the runs (created; resumes)")
    q.add_argument("--scheduler", help="address of a running Dask scheduler (default: a local cluster)")
    q.add_argument("--workers", type=_args.cli_positive_int, default=2, help="local Dask workers")
    q.add_argument("--threads", type=_args.cli_positive_int, default=1, help="threads per local worker")
    q.add_argument("--threads-only", action="store_true", help="local workers as threads, not processes")
    q.set_defaults(run=_run_sweep)
