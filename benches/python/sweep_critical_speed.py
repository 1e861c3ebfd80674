"""Benchmark: 1,000 critical-speed evaluations through the local Dask cluster, 1 vs 2 workers.

The sweep is a 1,000-point Latin-hypercube sample of the creep scale (0.2-1.0) and the warp
stiffness (0.5-2 MN·m/rad) of the L&N hopper, configuration 6, 9 DOF, each a linear critical-speed
search from 1 to 100 m/s (scan step 1 m/s, bracket 0.01 m/s). Each worker count writes its runs to
a fresh Parquet directory. Prints the wall-clock times and the speed-up.

    python benches/python/sweep_critical_speed.py [--n 1000] [--threads]
"""

from __future__ import annotations

import argparse
import os
import platform
import tempfile
import time

import numpy as np

from freightdyn.study import sweep


def main() -> None:
    """Run the benchmark and print its numbers."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--n", type=int, default=1000, help="number of evaluations")
    ap.add_argument("--threads", action="store_true", help="workers as threads instead of processes")
    args = ap.parse_args()
    base = {"config": 6, "model": "9dof"}
    points = sweep.sample(
        args.n,
        {"*contact.creep_scale": (0.2, 1.0), "*.warp_stiffness.stiffness": (0.5e6, 2.0e6)},
        seed=1,
        base=base,
    )
    times = {}
    speeds = {}
    for workers in (1, 2):
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            res = sweep.run_sweep(points, d, workers=workers, processes=not args.threads)
            times[workers] = time.perf_counter() - t0
            table = sweep.read_sweep(d)
            assert table.num_rows == args.n and res.computed == args.n
            speeds[workers] = np.asarray(table.column("critical_speed").to_pylist(), dtype=float)
        print(f"{workers} worker(s): {args.n} critical speeds in {times[workers]:.1f} s", flush=True)
    same = np.array_equal(speeds[1], speeds[2], equal_nan=True)
    print(
        f"speed-up 2 vs 1 workers: {times[1] / times[2]:.2f} (results identical: {same}); "
        f"{os.cpu_count()} CPUs, {platform.processor() or platform.machine()}, "
        f"{'threads' if args.threads else 'processes'}"
    )


if __name__ == "__main__":
    main()
