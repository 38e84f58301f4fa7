"""Neighbour list: every particle's neighbours closer than the search radius, found once
per time step through the cell list and used by both force evaluations of the step.

The radius is 2h plus a skin that covers the motion of the Symplectic half step, so the
list built at the start of a step holds every pair inside the kernel support at the
predicted positions too: the predictor moves a particle by dt/2 u(n), and dt <= CFL h / c0
(the acoustic limit), so no pair closes by more than CFL h max|u| / c0 (`search_radius`).

Boundary-boundary pairs do nothing in the force loop and are left out. Neighbours are
stored in cell order (the particles are sorted by cell, so they lie close in memory),
one row of an (n, width) int32 table per particle; the width grows when a particle has
more. Building the list costs about one cell search; the two evaluations then visit only
neighbours (19 a particle at dp = 0.005 instead of ~50 candidates each).
"""

import numpy as np
from numba import njit, prange

from .cells import cell_of, cell_run, counting_sort, make_grid, min_image, row_segments


def search_radius(h, cfl, mach):
    """2h + CFL h mach: the support plus the largest approach of two particles in a half
    step at max|u| / c0 = mach."""
    return 2.0 * h + cfl * h * mach


@njit(parallel=True, cache=True, error_model="numpy")
def _fill(x, z, is_fluid, cell_start, grid, radius2, table, count):
    """Neighbours of every particle into table[a, :count[a]]; returns max(count).

    Branch-free: every candidate is written to the next free slot, and the slot is kept
    only if the candidate is a neighbour (a store instead of a branch that goes either
    way at random; 20 % faster). A row is complete only if max(count) < width.
    """
    n = x.shape[0]
    last = table.shape[1] - 1
    for a in prange(n):
        xa = x[a]
        za = z[a]
        fluid_a = is_fluid[a]
        k = 0
        cxa, cza = cell_of(xa, za, grid)
        for cz in range(max(cza - grid.reach, 0), min(cza + grid.reach, grid.ncz - 1) + 1):
            for s in range(row_segments(grid)):
                j0, j1 = cell_run(cell_start, grid, cxa, cz, s)
                if fluid_a:
                    for b in range(j0, j1):
                        dx = min_image(xa - x[b], grid.period, grid.inv_period)
                        dz = za - z[b]
                        table[a, min(k, last)] = b
                        k += (dx * dx + dz * dz < radius2) & (b != a)
                else:  # boundary-boundary pairs do nothing in the force loop
                    for b in range(j0, j1):
                        dx = min_image(xa - x[b], grid.period, grid.inv_period)
                        dz = za - z[b]
                        table[a, min(k, last)] = b
                        k += (dx * dx + dz * dz < radius2) & is_fluid[b]
        count[a] = k
    return count.max() if n > 0 else 0


class NeighbourList:
    """table[a, :count[a]]: the neighbours of particle a (indices in the current order)."""

    def __init__(self, n, width=32):
        self.table = np.empty((n, width), np.int32)
        self.count = np.zeros(n, np.int64)

    def build(self, x, z, is_fluid, cell_start, grid, radius):
        """List the neighbours of particles already sorted into `grid` (cell_start)."""
        most = _fill(x, z, is_fluid, cell_start, grid, radius * radius, self.table, self.count)
        if most >= self.table.shape[1]:  # a row overflowed: widen and fill again
            self.table = np.empty((len(x), most + 8), np.int32)
            _fill(x, z, is_fluid, cell_start, grid, radius * radius, self.table, self.count)

    def pairs(self):
        """Set of (a, b) pairs, for tests."""
        return {(a, int(b)) for a in range(len(self.count))
                for b in self.table[a, :self.count[a]]}


def neighbour_pairs_cells(x, z, radius, periodic=False, x_lo=0.0, period=0.0, is_fluid=None):
    """Pairs found through the cell list and the neighbour list, in the caller's original
    indices (for tests; all particles are fluid unless is_fluid says otherwise)."""
    fluid = np.ones(len(x), np.bool_) if is_fluid is None else np.asarray(is_fluid, np.bool_)
    grid = make_grid(x, z, radius, periodic, x_lo, period)
    order, cell_start = counting_sort(x, z, grid)
    nl = NeighbourList(len(x), width=4)
    nl.build(x[order], z[order], fluid[order], cell_start, grid, radius)
    return {(int(order[a]), int(order[b])) for a, b in nl.pairs()}
