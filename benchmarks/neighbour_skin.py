"""The kept neighbour list's skin as a speed knob, timed in one process on one state.

A larger skin (`physics.neighbour_skin`, in h) makes the cell searches rarer (a search
comes when a particle may have moved half the skin, so the searches of a run go as
1/skin) but every search and every step's selection from the kept rows longer (the
rows hold the pairs within 2h + the skin). This runs `study_case` to `--t` seconds,
then times the cell search (`_fill`) and the step's selection (`_select`, every row
selected) on that one state for each skin, `--repeats` times, and prints the medians.
Timing both on one state in one process keeps the machine's drift out of the
comparison.

    python benchmarks/neighbour_skin.py [--dp 0.008333] [--t 0.6] [--skins 0.3 0.6 0.8 1.0]

A run's cost of the list is then about searches(0.3 h) x 0.3 / skin x the search's time
plus steps x the selection's time (docs/performance.md).
"""

import argparse
import time

import numba
import numpy as np


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--dp", type=float, default=0.025 / 3)
    ap.add_argument("--t", type=float, default=0.6, help="state to time on (s)")
    ap.add_argument("--skins", type=float, nargs="+", default=[0.3, 0.6, 0.8, 1.0])
    ap.add_argument("--repeats", type=int, default=30)
    ap.add_argument("--threads", type=int, default=1)
    args = ap.parse_args()
    numba.set_num_threads(args.threads)
    from dam_scour.engine import neighbours
    from dam_scour.engine.cells import counting_sort, make_grid
    from dam_scour.run import start

    run = start("study_case", ["apron.length=0.5", "barrier.height=0.025"], dp=args.dp,
                t_end=args.t)
    run.advance()
    sim = run.sim
    p, m = sim.p, sim.model
    radius = neighbours.search_radius(m.h, m.cfl, max(sim.speed / m.c0, m.mach_warning))
    for skin_h in args.skins:
        kept_radius = radius + skin_h * m.h
        grid = make_grid(p.x, p.z, kept_radius)
        order, _ = counting_sort(p.x, p.z, grid)
        x, z, fluid = p.x[order].copy(), p.z[order].copy(), p.is_fluid[order].copy()
        _, cell_start = counting_sort(x, z, grid)
        kept = neighbours._Table(p.n, 48)
        step = neighbours._Table(p.n, 48)
        every_row = np.ones(p.n, np.bool_)
        every_index = np.arange(p.n)
        search, select = [], []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            kept.fill(neighbours._fill, every_index, x, z, fluid, cell_start, grid,
                      kept_radius ** 2)
            t1 = time.perf_counter()
            step.fill(neighbours._select, x, z, 0.0, 0.0, radius ** 2, every_row,
                      kept.table, kept.count)
            t2 = time.perf_counter()
            search.append(t1 - t0)
            select.append(t2 - t1)
        print(f"skin {skin_h:g} h: search {1e3 * np.median(search):.3f} ms, selection "
              f"{1e3 * np.median(select):.3f} ms, kept row {kept.count.mean():.1f}, "
              f"step row {step.count.mean():.1f}")


if __name__ == "__main__":
    main()
