"""Parameter sweeps and samples through Dask, streamed to Parquet, resumable.

A sweep is a list of *points*: each a mapping of parameter paths to values [SI], evaluated by a
picklable function of the point returning a mapping of scalar results. :func:`grid` makes the
points of a full factorial grid, :func:`sample` a seeded uniform (Latin hypercube) sample.
:func:`run_sweep` sends them to a Dask cluster — a local one started automatically (``workers``
processes, or threads with ``processes=False``; the Rust calls release the GIL, so threads scale
too) or a real one at ``scheduler`` — and writes every result as it arrives, one Parquet file per
run named by the run's index, through a temporary name and a rename. Rerunning the same sweep on
the same directory skips the runs already written, so an interrupted sweep resumes without
redoing or losing finished runs; :func:`read_sweep` reads them back as one table, every run once.

Parameter paths are those of :meth:`freightdyn.models.Model.with_parameter`, and may start with
a glob (``*``) over element names to change every matching element:
``"*contact.creep_scale"`` sets the creep scale of all four wheelsets' contacts,
``"*.axle.stiffness"`` every axle's torsional stiffness [N·m/rad]. :func:`critical_speed_point`
evaluates the linear critical speed of a built-in freight car at a point.
"""

from __future__ import annotations

import fnmatch
import hashlib
import importlib
import json
import math
import os
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from freightdyn.errors import FreightDynError, InvalidInputError, InvalidModelError
from freightdyn.models.description import Model

__all__ = [
    "SweepResult",
    "apply_parameters",
    "check_point",
    "critical_speed_point",
    "distributed_module",
    "grid",
    "read_sweep",
    "run_sweep",
    "sample",
]

MISSING = "sweeps need Dask and pyarrow: pip install 'freightdyn[sweep]'"

#: Keys of a critical-speed point that are not model parameters, with their defaults.
SEARCH_DEFAULTS: dict[str, Any] = {
    "vehicle": "ln-hopper",
    "config": 6,
    "model": "9dof",
    "v_min": 1.0,
    "v_max": 100.0,
    "step": 1.0,
    "tolerance": 0.01,
}


def _paths(model: Model, key: str) -> list[str]:
    """The concrete parameter paths a (possibly globbed) key names.

    The element pattern is the longest dotted prefix of ``key`` that matches at least one element
    name; the rest is the field path, applied to every element the pattern matches.
    """
    if not any(ch in key for ch in "*?["):
        return [key]
    names = model.element_names
    for i in sorted((i for i, ch in enumerate(key) if ch == "."), reverse=True):
        head, tail = key[:i], key[i + 1 :]
        if not head.strip("*?"):
            continue  # a bare wildcard would match every element: name the elements
        matched = [n for n in names if fnmatch.fnmatchcase(n, head)]
        if matched and tail:
            return [f"{n}.{tail}" for n in matched]
    raise InvalidInputError(f"parameter {key!r}: no element of {model.name!r} matches")


def apply_parameters(model: Model, changes: Mapping[str, float]) -> Model:
    """``model`` with each parameter path (globs allowed, see the module doc) set to its value [SI]."""
    for key, value in changes.items():
        for path in _paths(model, key):
            try:
                model = model.with_parameter(path, float(value))
            except (InvalidModelError, TypeError, ValueError) as exc:
                raise InvalidInputError(f"parameter {key!r} = {value!r} (as {path!r}): {exc}") from exc
    return model


@lru_cache(maxsize=64)
def _base(vehicle: str, config: int, model: str) -> Model:
    from freightdyn.models.vehicles import vehicle as build

    m = build(vehicle, int(config), model)
    m.compile()
    return m


def critical_speed_point(point: Mapping[str, Any]) -> dict[str, Any]:
    """Linear critical speed of a built-in car at ``point``.

    ``point`` holds ``vehicle``, ``config``, ``model`` and the search's ``v_min``, ``v_max``,
    ``step``, ``tolerance`` [m/s] (defaults :data:`SEARCH_DEFAULTS`); every other key is a
    parameter path (globs allowed) and its value [SI].

    Returns:
        ``critical_speed`` [m/s] (NaN when stable over the range, ``v_min`` when unstable there
        already), ``frequency`` [Hz], ``status`` (``"critical"``, ``"stable"``, ``"unstable"``),
        ``mode`` (the largest DOFs of the unstable mode, amplitude ≥ 0.5 of the largest) and
        ``seconds``, the evaluation's wall-clock time [s].
    """
    from freightdyn.analysis import critical_speed, eigen

    t0 = time.perf_counter()
    p = {**SEARCH_DEFAULTS, **point}
    changes = {k: v for k, v in p.items() if k not in SEARCH_DEFAULTS}
    model = apply_parameters(_base(str(p["vehicle"]), int(p["config"]), str(p["model"])), changes)
    lo, hi = float(p["v_min"]), float(p["v_max"])
    mode = ""
    if eigen(model.compile(), [lo]).eigenvalues.real.max() > 0.0:
        speed, freq, status = lo, math.nan, "unstable"
    else:
        cs = critical_speed(
            model.compile(), v_min=lo, v_max=hi, step=float(p["step"]), tolerance=float(p["tolerance"])
        )
        if cs is None:
            speed, freq, status = math.nan, math.nan, "stable"
        else:
            speed, freq, status = cs.speed, cs.frequency, "critical"
            amp = np.abs(cs.mode_shape)
            mode = " + ".join(cs.dof_names[i] for i in np.argsort(amp)[::-1][:2] if amp[i] >= 0.5)
    return {
        "critical_speed": speed,
        "frequency": freq,
        "status": status,
        "mode": mode,
        "seconds": time.perf_counter() - t0,
    }


def check_point(point: Mapping[str, Any]) -> None:
    """Build the car of a :func:`critical_speed_point` point and apply its parameters (no analysis).

    Raises:
        InvalidInputError: an unknown vehicle, configuration, model or parameter path, or a bad value.
    """
    p = {**SEARCH_DEFAULTS, **point}
    changes = {k: v for k, v in p.items() if k not in SEARCH_DEFAULTS}
    apply_parameters(_base(str(p["vehicle"]), int(p["config"]), str(p["model"])), changes)


def grid(base: Mapping[str, Any] | None = None, **axes: Sequence[float]) -> list[dict[str, Any]]:
    """The points of a full factorial grid over ``axes`` (keyword: path → values), each with ``base``.

    Paths with dots or globs go through ``**{"*contact.creep_scale": [...]}``.
    """
    points: list[dict[str, Any]] = [dict(base or {})]
    for key, values in axes.items():
        vals = list(values)
        if not vals:
            raise InvalidInputError(f"grid axis {key!r}: no values")
        points = [{**p, key: v} for p in points for v in vals]
    return points


def sample(
    n: int, ranges: Mapping[str, tuple[float, float]], *, seed: int = 0, base: Mapping[str, Any] | None = None
) -> list[dict[str, Any]]:
    """``n`` points of a Latin hypercube over ``ranges`` (path → (low, high) [SI]); deterministic in ``seed``.

    Each range is cut into ``n`` equal strata and each stratum holds one point.
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise InvalidInputError(f"n = {n!r}: expected an integer >= 1")
    rng = np.random.default_rng(seed)
    points = [dict(base or {}) for _ in range(n)]
    for key, (lo, hi) in ranges.items():
        if not (math.isfinite(lo) and math.isfinite(hi) and hi >= lo):
            raise InvalidInputError(f"sample range {key!r} = ({lo}, {hi}): expected finite low <= high")
        u = (rng.permutation(n) + rng.random(n)) / n
        for p, x in zip(points, lo + (hi - lo) * u, strict=True):
            p[key] = float(x)
    return points


def _key(point: Mapping[str, Any]) -> str:
    return hashlib.sha256(json.dumps(point, sort_keys=True, default=str).encode()).hexdigest()[:16]


def distributed_module() -> Any:
    """The ``distributed`` package (untyped: used through ``Any``), or the error naming the extra."""
    _require()
    return importlib.import_module("distributed")


def _require() -> None:
    try:
        import distributed  # noqa: F401
        import pyarrow  # noqa: F401
    except ImportError as exc:
        raise FreightDynError(MISSING) from exc


def _part(directory: Path, index: int) -> Path:
    return directory / f"run-{index:08d}.parquet"


def _done(directory: Path, keys: Sequence[str]) -> set[int]:
    """Indices whose result file exists and belongs to the same point (same key)."""
    import pyarrow.parquet as pq

    done = set()
    for f in directory.glob("run-*.parquet"):
        try:
            i = int(f.stem.split("-")[1])
            key = pq.read_table(f, columns=["run_key"]).column(0)[0].as_py()
        except Exception:  # a foreign or unreadable file: recompute that run
            continue
        if 0 <= i < len(keys) and key == keys[i]:
            done.add(i)
    return done


def _write(
    directory: Path, index: int, key: str, point: Mapping[str, Any], result: Mapping[str, Any]
) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq

    row: dict[str, list[Any]] = {"run_index": [index], "run_key": [key]}
    for k, v in point.items():
        row[f"param:{k}"] = [v]
    for k, v in result.items():
        row[k] = [v]
    target = _part(directory, index)
    tmp = directory / f".{target.name}.{os.getpid()}.partial"
    pq.write_table(pa.table(row), tmp)
    os.replace(tmp, target)


@dataclass(frozen=True)
class SweepResult:
    """What :func:`run_sweep` did.

    Attributes:
        directory: where the runs are.
        total: number of points.
        skipped: runs found already written (resumed).
        computed: runs computed now.
        seconds: wall-clock time [s].
    """

    directory: Path
    total: int
    skipped: int
    computed: int
    seconds: float


@contextmanager
def _cluster(
    scheduler: str | None, workers: int, threads: int, processes: bool, given: Any = None
) -> Iterator[Any]:
    dist = distributed_module()
    Client, LocalCluster = dist.Client, dist.LocalCluster  # noqa: N806
    if given is not None:
        yield given
        return
    if scheduler:
        client = Client(scheduler)
        try:
            yield client
        finally:
            client.close()
        return
    cluster = LocalCluster(
        n_workers=workers,
        threads_per_worker=threads,
        processes=processes,
        dashboard_address=None,
        silence_logs=50,
    )
    client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()


def run_sweep(
    points: Sequence[Mapping[str, Any]],
    directory: str | Path,
    *,
    fn: Callable[[Mapping[str, Any]], Mapping[str, Any]] = critical_speed_point,
    scheduler: str | None = None,
    workers: int = 2,
    threads_per_worker: int = 1,
    processes: bool = True,
    progress: Callable[[int, int], None] | None = None,
    client: Any = None,
) -> SweepResult:
    """Evaluate ``fn`` at every point through Dask, streaming each result to ``directory``.

    Args:
        points: the sweep's points (path → value [SI]; see :func:`critical_speed_point`).
        directory: the Parquet dataset directory (created); rerunning on it resumes.
        fn: picklable function of a point returning a mapping of scalars.
        scheduler: address of a running Dask scheduler (``tcp://host:8786``); ``None`` starts a
            local cluster.
        workers: number of local workers.
        threads_per_worker: threads per local worker.
        processes: local workers as processes (``False``: threads in this process).
        progress: called with (runs done, total) after each result.
        client: an existing ``distributed.Client`` to use instead (``scheduler`` ignored).

    Returns:
        Counts of the runs skipped (already written) and computed.
    """
    _require()
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise InvalidInputError(f"workers = {workers!r}: expected an integer >= 1")
    if (
        isinstance(threads_per_worker, bool)
        or not isinstance(threads_per_worker, int)
        or threads_per_worker < 1
    ):
        raise InvalidInputError(f"threads_per_worker = {threads_per_worker!r}: expected an integer >= 1")
    t0 = time.perf_counter()
    out = Path(directory)
    pts = [dict(p) for p in points]
    if fn is critical_speed_point and pts:
        check_point(pts[0])  # a bad path or value fails here, before any cluster starts
    out.mkdir(parents=True, exist_ok=True)
    for stale in out.glob(".run-*.partial"):  # left by a process killed while writing
        stale.unlink(missing_ok=True)
    keys = [_key(p) for p in pts]
    done = _done(out, keys)
    todo = [i for i in range(len(pts)) if i not in done]
    if progress:
        progress(len(done), len(pts))
    if todo:
        as_completed = distributed_module().as_completed

        with _cluster(scheduler, workers, threads_per_worker, processes, client) as c:
            futures = {c.submit(fn, pts[i], key=f"fd-run-{keys[i]}-{i}", pure=False): i for i in todo}
            finished = len(done)
            for fut in as_completed(futures):
                i = futures[fut]
                _write(out, i, keys[i], pts[i], fut.result())
                finished += 1
                if progress:
                    progress(finished, len(pts))
    return SweepResult(out, len(pts), len(done), len(todo), time.perf_counter() - t0)


def read_sweep(directory: str | Path) -> Any:
    """All runs of a sweep directory as one ``pyarrow.Table``, sorted by ``run_index``."""
    _require()
    import pyarrow as pa
    import pyarrow.parquet as pq

    files = sorted(Path(directory).glob("run-*.parquet"))
    if not files:
        raise InvalidInputError(f"{directory}: no sweep results (run-*.parquet) there")
    table = pa.concat_tables([pq.read_table(f) for f in files], promote_options="default")
    return table.sort_by("run_index")
