"""The active set (physics.active_set, engine/neighbours.py): particles at rest that no
moving particle can reach skip the pair sums. These tests check the rule that makes that
safe, not a closure: at every force evaluation of a run the pair sums of every particle
are also computed in full, from the same state, and

- every particle that keeps its row gets bitwise the sums the full evaluation gives it
  (the same pairs in the same order: its row is selected from the same kept row);
- every particle whose row is empty has, in the full evaluation, a continuity term of
  exactly zero, a no-slip ghost velocity of exactly zero (a wall) and the sediment
  fraction it keeps: nothing near it moves. A rule that missed a particle a moving one
  can reach (a release between two cell searches, a kept row read too narrowly) fails
  here, since any moving neighbour gives a non-zero continuity term;
- the delta-SPH diffusion among particles at rest is the one term an empty row drops
  (docs/performance.md measures its effect); it is reported, not asserted;
- the kept rows the build searches, and those searched later when a release wakes them,
  are bitwise the rows a search of every particle gives, and a row not searched has no
  moving particle in the full search's row. The full sums above are taken over that
  full search's rows, so a row left out wrongly fails there too.
A held particle's velocity gradient is not compared: it sets only its own viscosity,
which is read after a release, and a release recomputes the sums (Simulation.wake).
"""

import numpy as np
import pytest

from dam_scour.engine.forces import interact
from dam_scour.engine.neighbours import _fill, _select, _Table
from dam_scour.run import start

OUTPUTS = ("drho", "diffusion", "ax", "az", "gxx", "gxz", "gzx", "gzz", "visc_signal",
           "ghost_vx_out", "ghost_vz_out", "cv")


class FullSumsAudit:
    """Wraps a simulation's force evaluation: before each evaluation over all particles
    the full sums are computed into scratch arrays, after it they are compared."""

    def __init__(self, sim):
        self.sim = sim
        self.evaluations = 0
        self.repairs = 0  # evaluations of particles released out of reach (wake)
        self.asleep = []  # fraction of empty rows at each evaluation
        self.diffusion_dropped = 0.0  # max |diffusion / rho| of an empty held row, 1/s
        self.full = _Table(sim.p.n, 32)
        self.full_kept = _Table(sim.p.n, 32)  # every particle's kept row, searched
        self.unsearched = []  # fraction of kept rows the build did not search
        self.out = {k: np.zeros(sim.p.n) for k in OUTPUTS}
        self._interact = sim._interact
        sim._interact = self.checked
        self._select = sim.neighbours.select
        sim.neighbours.select = self.select
        self._build = sim.neighbours.build
        sim.neighbours.build = self.build

    def build(self, x, z, is_fluid, cell_start, grid, radius, moving=None):
        """The build, and beside it a search of every particle's kept row."""
        self.moving = moving
        self.full_kept.fill(_fill, np.arange(len(x)), x, z, is_fluid, cell_start, grid,
                            (radius + self.sim.neighbours.skin) ** 2)
        self._build(x, z, is_fluid, cell_start, grid, radius, moving)
        self.unsearched.append(1.0 - self.sim.neighbours.searched.mean())

    def check_kept_rows(self):
        nl = self.sim.neighbours
        kept, full = nl._kept, self.full_kept
        searched = np.flatnonzero(nl.searched)
        assert np.array_equal(kept.count[searched], full.count[searched])
        width = min(kept.table.shape[1], full.table.shape[1])
        for a in searched:  # the same neighbours in the same order
            c = kept.count[a]
            assert c <= width and np.array_equal(kept.table[a, :c], full.table[a, :c]), a
        for a in np.flatnonzero(~nl.searched):
            assert not self.moving[full.table[a, :full.count[a]]].any(), a
    def select(self, x, z, radius):
        """The step's list, and beside it every particle's row, from the same kept rows,
        positions and radius (a Symplectic step's second evaluation uses the list
        selected at the start of the step)."""
        nl = self.sim.neighbours
        self._select(x, z, radius)
        self.check_kept_rows()
        self.full.fill(_select, x, z, nl.period, nl.inv_period, radius ** 2,
                       np.ones(len(x), np.bool_), self.full_kept.table, self.full_kept.count)

    def checked(self, rows):
        sim = self.sim
        p, m, nl = sim.p, sim.model, sim.neighbours
        if rows is not sim.all_rows:
            self.repairs += 1
            return self._interact(rows)
        interact(p.x, p.z, p.vx, p.vz, p.rho, p.press, p.mu, p.shown, m.rho0,
                 self.full.table, self.full.count, sim.all_rows, sim.grid, m.forces,
                 *(self.out[k] for k in OUTPUTS))
        self._interact(rows)
        kept = nl.active
        for k in OUTPUTS:
            # a fluid particle writes no ghost velocity
            sel = kept & ~p.is_fluid if k.startswith("ghost") else kept
            assert np.array_equal(getattr(p, k)[sel], self.out[k][sel]), \
                (k, sim.steps, np.flatnonzero(sel & (getattr(p, k) != self.out[k]))[:5])
        empty = ~kept
        continuity = self.out["drho"][empty] - self.out["diffusion"][empty]
        assert np.all(continuity == 0.0), (sim.steps, np.abs(continuity).max())
        wall = empty & ~p.is_fluid
        assert np.all(self.out["ghost_vx_out"][wall] == 0.0)
        assert np.all(self.out["ghost_vz_out"][wall] == 0.0)
        assert np.array_equal(self.out["cv"][empty], p.cv[empty])
        held = empty & p.is_fluid
        if held.any():
            self.diffusion_dropped = max(self.diffusion_dropped, float(
                np.abs(self.out["diffusion"][held] / p.rho[held]).max()))
        self.asleep.append(empty.mean())
        self.evaluations += 1


def audited_run(scene, sets, dp, t_end):
    run = start(scene, sets, dp=dp)
    audit = FullSumsAudit(run.sim)
    run.sim.run(t_end, t_end / 4, progress=False)
    assert audit.evaluations == run.sim.force_evaluations + 1  # + the one at t = 0
    return run.sim, audit


@pytest.mark.parametrize("scene, sets, dp, t_end", [
    # the study case through the dam break's arrival on the bed and the first scour
    pytest.param("study_case", ["apron.length=0.5", "barrier.height=0.025"], 0.0125, 0.6,
                 marks=pytest.mark.slow),
    # the fast version: the erodible dam break, a bed the whole tank long eroded from the
    # gate on by the same kind of surge
    ("erodible_dam_break_fc", [], 0.01, 0.3),
])
def test_rows_left_empty_are_out_of_reach(scene, sets, dp, t_end):
    sim, audit = audited_run(scene, sets, dp, t_end)
    # a companion check that can fail: the scene leaves rows empty, so the rule is used
    # (a third of the study case's particles are held bed or walls out of reach)
    assert np.mean(audit.asleep) > 0.2
    assert np.mean(audit.unsearched) > 0.1  # and rows that are not searched


def test_a_face_that_fails_wakes_its_interior():
    """A dry column of the PVC released at t = 0: it starts held and out of reach of any
    moving particle (its rows empty), and its faces fail by the repose rule after the
    first evaluation, inside the column as on its surface: the released particles whose
    rows were empty must be woken, their sums computed from the evaluation's state."""
    sim, audit = audited_run("granular_column", ["column.aspect_ratio=0.5"], 0.01, 0.4)
    assert audit.repairs > 0  # the wake path ran: particles released from empty rows
    assert audit.asleep[0] > 0.5  # the held column began out of reach


def test_water_alone_is_bitwise_the_same_run():
    """In a scene of water only the particles left out are walls with no water in their
    kept row, whose sums are all exactly zero: the run is bitwise the one without the
    active set."""
    states = {}
    for flag in ("true", "false"):
        run = start("dam_break_ko", [f"physics.active_set={flag}"], dp=0.02)
        run.sim.run(0.3, 0.3, progress=False)
        p = run.sim.p
        states[flag] = {k: getattr(p, k)[np.argsort(p.pid)].copy()
                        for k in ("x", "z", "vx", "vz", "rho")}
        if flag == "true":
            assert not run.sim.neighbours.active.all()  # walls were left out
    for k, v in states["true"].items():
        assert np.array_equal(v, states["false"][k]), k
