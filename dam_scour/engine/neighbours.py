"""Neighbour list: every particle's neighbours closer than the search radius, used by both
force evaluations of a step, and kept over several steps while no particle has moved far
enough to bring a pair from outside it into the step's radius (a Verlet list).

The step's radius is 2h plus a skin that covers the motion of the Symplectic half step, so
the list holds every pair inside the kernel support at the predicted positions too: the
predictor moves a particle by dt/2 u(n), and dt <= CFL h / c0 (the acoustic limit), so no
pair closes by more than CFL h max|u| / c0 (`search_radius`).

The kept list is searched through the cell list with a radius wider by
`physics.neighbour_skin` h. A pair outside it when it was built has come closer by at most
twice the largest displacement since, so while 2 max|x - x_built| + the step's radius stays
inside the kept radius, the kept list holds every pair of the step, and the step's list is
selected from it (one short contiguous row a particle) instead of searched through ~2.3x as
many cell candidates in five runs. When a particle has moved too far the cell list is
rebuilt, the particles are reordered by cell and the kept list is searched again. A skin of
0 searches the cells every step. The pairs of a step do not depend on the skin; their order
does (the particle order is that of the last rebuild), and with it the round-off.

The active set (physics.active_set): a particle that does not move (a wall, a held
sediment particle) and has no moving particle (water, released sediment) in its kept row
when the list is built cannot meet one within the step's radius before the next build,
so its step row is left empty: it skips the selection and the pair sums, and its
continuity term, no-slip ghost velocity and velocity gradient, all zero among particles
at rest, stay zero. Its neighbours still see it. A particle with no moving particle in
the cells its search would visit is not searched at all: its kept row, which could hold
no moving particle, is filled only when it is needed. When a held particle is released
between builds it and its kept row are woken (`wake`): the rows it and its kept
neighbours lack are then searched through the build's cells at the build's positions,
which gives each the row a search of every particle would have given it.

Boundary-boundary pairs do nothing in the force loop and are left out. Neighbours are
stored in cell order (the particles are sorted by cell, so they lie close in memory), one
row of an (n, width) int32 table per particle; the width grows when a particle has more.
"""

import numpy as np
from numba import njit, prange

from dam_scour.engine.cells import cell_of, cell_run, min_image, row_segments


def search_radius(h, cfl, mach):
    """2h + CFL h mach: the support plus the largest approach of two particles in a half
    step at max|u| / c0 = mach."""
    return 2.0 * h + cfl * h * mach


@njit(parallel=True, cache=True, error_model="numpy")
def _fill(rows, x, z, is_fluid, cell_start, grid, radius2, table, count):
    """Neighbours of the particles `rows` (indices) into table[a, :count[a]]; returns the
    largest of their counts. Other rows are left as they are.

    Branch-free: every candidate is written to the next free slot, and the slot is kept
    only if the candidate is a neighbour (a store instead of a branch that goes either
    way at random). A row is complete only if its count < width.
    """
    last = table.shape[1] - 1
    most = 0
    for i in prange(rows.shape[0]):
        a = rows[i]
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
        most = max(most, k)
    return most


@njit(parallel=True, cache=True)
def _near_moving(x, z, moving, cell_start, grid, near, moving_before):
    """near[a]: a moving particle lies in one of the cells a's search visits (the
    particles sorted into `grid`); where not, a's kept row would hold no moving one.
    A count of the moving particles before each index makes a cell run's test two reads."""
    moving_before[0] = 0
    for j in range(x.shape[0]):
        moving_before[j + 1] = moving_before[j] + moving[j]
    for c in prange(grid.ncx * grid.ncz):  # the particles of a cell share its search
        if cell_start[c] == cell_start[c + 1]:
            continue
        cx, cz0 = c % grid.ncx, c // grid.ncx
        found = 0
        for cz in range(max(cz0 - grid.reach, 0), min(cz0 + grid.reach, grid.ncz - 1) + 1):
            for s in range(row_segments(grid)):
                j0, j1 = cell_run(cell_start, grid, cx, cz, s)
                found += moving_before[j1] - moving_before[j0]
        for a in range(cell_start[c], cell_start[c + 1]):
            near[a] = found > 0


@njit(cache=True)
def _members(rows, kept, kept_count):
    """The particles in the kept rows of `rows` (with repeats)."""
    total = 0
    for b in rows:
        total += kept_count[b]
    out = np.empty(total, np.int64)
    k = 0
    for b in rows:
        for j in range(kept_count[b]):
            out[k] = kept[b, j]
            k += 1
    return out


@njit(parallel=True, cache=True, error_model="numpy")
def _select(x, z, period, inv_period, radius2, active, kept, kept_count, table, count):
    """The members of each active particle's kept row closer than the radius into table
    (branch-free, as _fill); an inactive particle's row is empty; returns max(count).
    The minimum image only where x is periodic: it is a quarter of the cost."""
    n = x.shape[0]
    last = table.shape[1] - 1
    for a in prange(n):
        xa = x[a]
        za = z[a]
        k = 0
        if not active[a]:
            count[a] = 0
            continue
        if period > 0.0:
            for j in range(kept_count[a]):
                b = kept[a, j]
                dx = min_image(xa - x[b], period, inv_period)
                dz = za - z[b]
                table[a, min(k, last)] = b
                k += dx * dx + dz * dz < radius2
        else:
            for j in range(kept_count[a]):
                b = kept[a, j]
                dx = xa - x[b]
                dz = za - z[b]
                table[a, min(k, last)] = b
                k += dx * dx + dz * dz < radius2
        count[a] = k
    return count.max() if n > 0 else 0


@njit(parallel=True, cache=True)
def _reached(moving, kept, kept_count, active):
    """active[a]: a moves, or a moving particle is in its kept row."""
    for a in prange(moving.shape[0]):
        reached = moving[a]
        for j in range(kept_count[a]):
            reached |= moving[kept[a, j]]
        active[a] = reached


@njit(cache=True)
def _wake(woken, kept, kept_count, active):
    """Particles that started to move, and the members of their kept rows, become
    active."""
    for b in woken:
        active[b] = True
        for j in range(kept_count[b]):
            active[kept[b, j]] = True


@njit(parallel=True, cache=True)
def _max_displacement(x, z, x_built, z_built, period, inv_period):
    """max_a |x_a - x_a(built)| (minimum image in a periodic x)."""
    most = 0.0
    for a in prange(x.shape[0]):
        dx = min_image(x[a] - x_built[a], period, inv_period)
        dz = z[a] - z_built[a]
        most = max(most, dx * dx + dz * dz)
    return np.sqrt(most)


class _Table:
    """Rows of neighbour indices, widened when a row overflows."""

    def __init__(self, n, width):
        self.table = np.empty((n, width), np.int32)
        self.count = np.zeros(n, np.int64)

    def fill(self, fill, *args):
        """Run a filler (_fill or _select: args..., table, count); again, wider, if a row
        did not fit."""
        most = fill(*args, self.table, self.count)
        if most >= self.table.shape[1]:
            self.table = np.empty((self.table.shape[0], most + 8), np.int32)
            fill(*args, self.table, self.count)

    def fill_rows(self, rows, *args):
        """_fill for the particles `rows` alone, keeping every other row; the table is
        widened (its rows copied) if one of them did not fit."""
        most = _fill(rows, *args, self.table, self.count)
        if most >= self.table.shape[1]:
            wider = np.empty((self.table.shape[0], most + 8), np.int32)
            wider[:, :self.table.shape[1]] = self.table
            self.table = wider
            _fill(rows, *args, self.table, self.count)


class NeighbourList:
    """table[a, :count[a]]: the neighbours of particle a (indices in the current order)
    within the step's radius; kept (wider) list and the positions it was built at."""

    def __init__(self, n, skin=0.0, width=32, active_set=False):
        self.skin = skin  # kept radius - radius at the last build (a length)
        self._step = _Table(n, width)
        self._kept = _Table(n, width) if skin > 0.0 else self._step
        # the active set needs the kept rows (to wake a row): only with a skin
        self.uses_active_set = active_set and skin > 0.0
        self.active = np.ones(n, np.bool_)  # rows selected (all without the active set)
        self.searched = np.ones(n, np.bool_)  # kept rows filled (all without the active set)
        self._every_row = np.arange(n)
        self._search = None  # the last build's (is_fluid, cell_start, grid, radius^2)
        self.radius = 0.0  # the step's radius of the last selection
        self.kept_radius = 0.0
        self.period = 0.0  # x-period and its inverse of the last search's grid (0: none)
        self.inv_period = 0.0
        self.x_built = np.zeros(n)
        self.z_built = np.zeros(n)
        self.builds = 0  # cell searches (rebuilds) so far

    @property
    def table(self):
        return self._step.table

    @property
    def count(self):
        return self._step.count

    def holds(self, x, z, radius):
        """Whether the kept list holds every pair closer than `radius` at (x, z)."""
        if self.builds == 0 or self.skin == 0.0:
            return False
        moved = _max_displacement(x, z, self.x_built, self.z_built, self.period,
                                  self.inv_period)
        return 2.0 * moved + radius <= self.kept_radius

    def build(self, x, z, is_fluid, cell_start, grid, radius, moving=None):
        """Search the cells (particles already sorted into `grid`, whose cells must span
        radius + skin) for the kept list, and select the step's list from it; with the
        active set, only for the particles that move (`moving`) or have a moving particle
        in their kept row."""
        self.kept_radius = radius + self.skin
        self._search = (is_fluid, cell_start, grid, self.kept_radius ** 2)
        if self.uses_active_set and moving is not None:
            _near_moving(x, z, moving, cell_start, grid, self.searched,
                         np.empty(len(x) + 1, np.int64))
            self._kept.count[:] = 0  # the rows not searched hold no one
            self._kept.fill(_fill, np.flatnonzero(self.searched), x, z, *self._search)
            _reached(moving, self._kept.table, self._kept.count, self.active)
        else:
            self.searched[:] = True
            self._kept.fill(_fill, self._every_row, x, z, *self._search)
            self.active[:] = True
        self.period, self.inv_period = grid.period, grid.inv_period
        self.x_built[:] = x
        self.z_built[:] = z
        self.builds += 1
        if self._kept is not self._step:
            self.select(x, z, radius)

    def select(self, x, z, radius):
        """The step's list: the kept pairs closer than `radius` (after `holds`)."""
        self.radius = radius
        self._step.fill(_select, x, z, self.period, self.inv_period, radius * radius,
                        self.active, self._kept.table, self._kept.count)

    def wake(self, x, z, woken):
        """Particles (indices) that started to move since the last build: they and their
        kept rows become active, and the step's list is selected again at the last
        radius where a row was woken."""
        before = int(np.count_nonzero(self.active))
        self._search_missing(woken)
        self._search_missing(_members(woken, self._kept.table, self._kept.count))
        _wake(woken, self._kept.table, self._kept.count, self.active)
        if np.count_nonzero(self.active) > before:
            self.select(x, z, self.radius)

    def _search_missing(self, rows):
        """Fill the kept rows of `rows` that the build did not search, from the build's
        cells and positions (the rows a search of every particle gives)."""
        missing = np.unique(rows[~self.searched[rows]])
        if missing.size:
            self._kept.fill_rows(missing, self.x_built, self.z_built, *self._search)
            self.searched[missing] = True
