"""float32 against float64 records of the pair sums, side by side in one simulation.

The pair sums read each neighbour's fields from one row of a record (engine/forces.py);
`physics.pair_fields` stores it in float32 or float64 (the sums are float64 either way).
Here one study-case simulation runs blocks of steps alternately with the two records
(both kernels loaded from Numba's cache, compiled first if missing), so the two are
timed on the same particles, at the same moment of the flow and of the machine's load.

    python benchmarks/pair_fields.py [--dp 0.008333] [--threads 1] [--blocks 8] [--steps 150]

Prints the median wall time of a block with each record and the median of the paired
ratios (float64 / float32); docs/performance.md has the figures and the verdict.
"""

import argparse
import statistics
import time

import numba
import numpy as np

from dam_scour.run import start


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dp", type=float, default=0.025 / 3)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--blocks", type=int, default=8)
    ap.add_argument("--steps", type=int, default=150)
    ap.add_argument("--settle", type=int, default=300, help="steps before timing")
    args = ap.parse_args()
    numba.set_num_threads(args.threads)
    sim = start("study_case", (), dp=args.dp).sim

    def use(dtype):
        if sim.p.shown.dtype != dtype:
            sim.p.shown = sim.p.shown.astype(dtype)
            sim.p.drift = sim.p.drift.astype(dtype)

    for dtype in (np.float64, np.float32):  # JIT, or load from the cache
        use(dtype)
        sim.step()
    for _ in range(args.settle):
        sim.step()
    walls = {np.float64: [], np.float32: []}
    for block in range(args.blocks):
        order = (np.float64, np.float32) if block % 2 == 0 else (np.float32, np.float64)
        for dtype in order:
            use(dtype)
            t0 = time.perf_counter()
            for _ in range(args.steps):
                sim.step()
            walls[dtype].append(time.perf_counter() - t0)
    print(f"study_case dp={args.dp} particles={sim.p.n} threads={args.threads} "
          f"blocks={args.blocks} x {args.steps} steps, t = {sim.t:.3f} s at the end")
    for dtype, w in walls.items():
        print(f"{dtype.__name__}: median {statistics.median(w):.3f} s a block, "
              f"all {[round(x, 3) for x in w]}")
    ratios = [a / b for a, b in zip(walls[np.float64], walls[np.float32], strict=True)]
    print(f"float64 / float32: median {statistics.median(ratios):.2f}, "
          f"range {min(ratios):.2f} to {max(ratios):.2f}")


if __name__ == "__main__":
    main()
