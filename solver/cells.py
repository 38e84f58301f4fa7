"""Cell-linked list: a uniform grid of cells at least 2h wide, filled by a counting sort.

The particles are then reordered by cell (`order`), so each cell is a contiguous run
of indices [cell_start[c], cell_start[c + 1]) and a row of three neighbouring cells is
one contiguous run too (cells are numbered row by row).
"""

from typing import NamedTuple

import numpy as np
from numba import njit


class Grid(NamedTuple):
    """Cell grid handed to the force loop (a Numba-friendly named tuple)."""

    ncx: int
    ncz: int
    xmin: float
    zmin: float
    inv_cell: float
    periodic: bool
    period: float


def make_grid(x, z, support, periodic=False, x_lo=0.0, period=0.0, margin=1.01) -> Grid:
    """Grid over the particles' bounding box, cells `margin * support` wide.

    `margin` > 1 lets the second force evaluation of a Symplectic step use the cells
    binned at the start of the step: a particle moves far less than 1 % of 2h in a
    half step while max|u|/c0 < 0.1, the validity limit the run checks.
    With periodic x the cells tile exactly one period starting at x_lo.
    """
    cell = margin * support
    zmin = float(z.min()) - 1e-9
    ncz = max(1, int((float(z.max()) - zmin) / cell) + 1)
    if periodic:
        ncx = int(period / cell)
        if ncx < 3:
            raise ValueError("periodic length must be at least three cells (3 x 2h)")
        return Grid(ncx, ncz, x_lo, zmin, ncx / period, True, period)
    xmin = float(x.min()) - 1e-9
    ncx = max(1, int((float(x.max()) - xmin) / cell) + 1)
    return Grid(ncx, ncz, xmin, zmin, 1.0 / cell, False, 0.0)


@njit(cache=True)
def cell_of(xa, za, grid):
    """(cx, cz) of a position, clamped to the grid."""
    cx = int((xa - grid.xmin) * grid.inv_cell)
    cz = int((za - grid.zmin) * grid.inv_cell)
    cx = min(max(cx, 0), grid.ncx - 1)
    cz = min(max(cz, 0), grid.ncz - 1)
    return cx, cz


@njit(cache=True)
def cell_run(cell_start, grid, cx, cz, s):
    """Index run [j0, j1) of segment s of cell row cz around column cx: the three cells
    cx-1..cx+1 as one run (s = 0 only), or, with periodic x, cell cx-1+s wrapped."""
    if grid.periodic:
        c = cz * grid.ncx + (cx - 1 + s) % grid.ncx
        return cell_start[c], cell_start[c + 1]
    return (cell_start[cz * grid.ncx + max(cx - 1, 0)],
            cell_start[cz * grid.ncx + min(cx + 1, grid.ncx - 1) + 1])


@njit(cache=True)
def min_image(dx, grid):
    """x-separation by the minimum-image convention when x is periodic."""
    if grid.periodic:
        if dx > 0.5 * grid.period:
            return dx - grid.period
        if dx < -0.5 * grid.period:
            return dx + grid.period
    return dx


@njit(cache=True)
def counting_sort(x, z, grid):
    """Return (order, cell_start): particles sorted by cell index (stable)."""
    n = x.shape[0]
    ncell = grid.ncx * grid.ncz
    cell = np.empty(n, np.int64)
    cell_start = np.zeros(ncell + 1, np.int64)
    for i in range(n):
        cx, cz = cell_of(x[i], z[i], grid)
        c = cz * grid.ncx + cx
        cell[i] = c
        cell_start[c + 1] += 1
    for c in range(ncell):
        cell_start[c + 1] += cell_start[c]
    fill = cell_start[:-1].copy()
    order = np.empty(n, np.int64)
    for i in range(n):
        c = cell[i]
        order[fill[c]] = i
        fill[c] += 1
    return order, cell_start


def neighbour_pairs_bruteforce(x, z, radius, period=0.0):
    """All pairs (a, b), a != b, closer than radius: the reference for tests."""
    dx = x[:, None] - x[None, :]
    if period > 0.0:
        dx = dx - period * np.round(dx / period)
    dz = z[:, None] - z[None, :]
    close = dx * dx + dz * dz < radius * radius
    np.fill_diagonal(close, False)
    return {(int(a), int(b)) for a, b in zip(*np.nonzero(close), strict=True)}


@njit(cache=True)
def _count_neighbours(x, z, cell_start, grid, radius, out_pairs):
    n = x.shape[0]
    r2max = radius * radius
    k = 0
    for a in range(n):
        cxa, cza = cell_of(x[a], z[a], grid)
        for cz in range(cza - 1, cza + 2):
            if cz < 0 or cz >= grid.ncz:
                continue
            for s in range(3 if grid.periodic else 1):
                j0, j1 = cell_run(cell_start, grid, cxa, cz, s)
                for b in range(j0, j1):
                    if b == a:
                        continue
                    dx = min_image(x[a] - x[b], grid)
                    dz = z[a] - z[b]
                    if dx * dx + dz * dz < r2max:
                        out_pairs[k, 0] = a
                        out_pairs[k, 1] = b
                        k += 1
    return k


def neighbour_pairs_cells(x, z, radius, periodic=False, x_lo=0.0, period=0.0):
    """Pairs found through the cell list, in the caller's original indices."""
    grid = make_grid(x, z, radius, periodic, x_lo, period)
    order, cell_start = counting_sort(x, z, grid)
    xs, zs = x[order], z[order]
    pairs = np.empty((len(x) * len(x), 2), np.int64)
    k = _count_neighbours(xs, zs, cell_start, grid, radius, pairs)
    return {(int(order[a]), int(order[b])) for a, b in pairs[:k]}
