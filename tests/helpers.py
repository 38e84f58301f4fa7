"""Reference implementations and views that only the tests use."""

import numpy as np
from numba import njit

from solver.cells import counting_sort, make_grid
from solver.forces import bits_float, float_bits
from solver.neighbours import NeighbourList


def by_pid(p, name):
    """A particle array in the original particle order."""
    out = np.empty_like(getattr(p, name))
    out[p.pid] = getattr(p, name)
    return out


def list_pairs(nl):
    """The (a, b) pairs a NeighbourList holds."""
    return {(a, int(b)) for a in range(len(nl.count)) for b in nl.table[a, :nl.count[a]]}


def neighbour_pairs_bruteforce(x, z, radius, period=0.0):
    """All pairs (a, b), a != b, closer than radius: the reference."""
    dx = x[:, None] - x[None, :]
    if period > 0.0:
        dx = dx - period * np.round(dx / period)
    dz = z[:, None] - z[None, :]
    close = dx * dx + dz * dz < radius * radius
    np.fill_diagonal(close, False)
    return {(int(a), int(b)) for a, b in zip(*np.nonzero(close), strict=True)}


def neighbour_pairs_cells(x, z, radius, periodic=False, x_lo=0.0, period=0.0, is_fluid=None):
    """Pairs found through the cell list and the neighbour list, in the caller's original
    indices (all particles are fluid unless is_fluid says otherwise)."""
    fluid = np.ones(len(x), np.bool_) if is_fluid is None else np.asarray(is_fluid, np.bool_)
    grid = make_grid(x, z, radius, periodic, x_lo, period)
    order, cell_start = counting_sort(x, z, grid)
    nl = NeighbourList(len(x), width=4)
    nl.build(x[order], z[order], fluid[order], cell_start, grid, radius)
    return {(int(order[a]), int(order[b])) for a, b in list_pairs(nl)}


@njit
def max_nonnegative(values):
    """max of non-negative floats through their bits (tests float_bits against max)."""
    bits = 0
    for v in values:
        bits = max(bits, float_bits(v))
    return bits_float(bits)
