"""Cell-linked list equals brute force on random clouds."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.cells import counting_sort, make_grid, neighbour_pairs_bruteforce, neighbour_pairs_cells


@settings(max_examples=60, deadline=None)
@given(st.integers(2, 150), st.floats(0.02, 0.3), st.integers(0, 2**31 - 1))
def test_cells_find_the_same_pairs_as_brute_force(n, radius, seed):
    rng = np.random.default_rng(seed)
    x = rng.uniform(-0.5, 1.0, n)
    z = rng.uniform(0.0, 0.7, n)
    assert neighbour_pairs_cells(x, z, radius) == neighbour_pairs_bruteforce(x, z, radius)


@settings(max_examples=40, deadline=None)
@given(st.integers(2, 120), st.integers(0, 2**31 - 1))
def test_periodic_cells_find_minimum_image_pairs(n, seed):
    rng = np.random.default_rng(seed)
    period, radius = 1.0, 0.1
    x = rng.uniform(0.0, period, n)
    z = rng.uniform(0.0, 0.4, n)
    found = neighbour_pairs_cells(x, z, radius, periodic=True, x_lo=0.0, period=period)
    assert found == neighbour_pairs_bruteforce(x, z, radius, period=period)


def test_counting_sort_groups_cells_contiguously():
    rng = np.random.default_rng(1)
    x, z = rng.uniform(0, 1, 500), rng.uniform(0, 1, 500)
    grid = make_grid(x, z, 0.1)
    order, start = counting_sort(x, z, grid)
    assert sorted(order) == list(range(500))
    cells = (np.minimum(((z[order] - grid.zmin) * grid.inv_cell).astype(int), grid.ncz - 1)
             * grid.ncx
             + np.minimum(((x[order] - grid.xmin) * grid.inv_cell).astype(int), grid.ncx - 1))
    assert np.all(np.diff(cells) >= 0)
    assert start[-1] == 500
