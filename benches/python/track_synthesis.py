"""Wall and CPU time of synthesising 100 km of one channel at 0.25 m through the Python API.

Usage: python benches/python/track_synthesis.py [repeats]. CPU time (``time.process_time``) is
printed beside wall time because the shared machine is often loaded; the synthesis runs on one
thread with the GIL released.
"""

from __future__ import annotations

import sys
import time

from freightdyn import track


def main() -> None:
    """Time the IFFT and 1000-component cosine syntheses, best of ``repeats``."""
    repeats = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    s = track.fra(4)
    cases = {"ifft": ("ifft", None), "cosines_1000": ("cosines", 1000)}
    for name, (method, components) in cases.items():
        best_wall, best_cpu = float("inf"), float("inf")
        for seed in range(repeats if name == "ifft" else max(1, repeats // 2)):
            w0, c0 = time.perf_counter(), time.process_time()
            track.synthesize(
                s, ["alignment"], length=100_000.0, step=0.25, seed=seed, method=method, components=components
            )
            best_wall = min(best_wall, time.perf_counter() - w0)
            best_cpu = min(best_cpu, time.process_time() - c0)
        print(f"{name}: best wall {best_wall * 1e3:.1f} ms, best CPU {best_cpu * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
