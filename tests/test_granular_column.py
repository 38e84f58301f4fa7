"""Failed material moves as grains do: the collapse of a dry granular column on a rigid
floor (the granular_column scene) against the measured scalings of two-dimensional
collapses, Lube et al. (2005, Phys. Rev. E 72:041301): the run-out is dL / L = 1.2 a for
aspect ratios a = H / L below 1.8 and 1.9 a^(2/3) above 2.8, between the two laws in the
transition (`lube_runout`); the column comes to rest after about 3 sqrt(H / g), and below
a = 0.7 the top of the column keeps its height.

The bands: Lube's prefactor 1.2 fits their materials, and Balmforth & Kerswell (2005, J.
Fluid Mech. 538:399) found it material-dependent, so the run-out may lie from 0.6 to 1.5
times Lube's (without its Coulomb brake the model runs about three times as far: the
companion test), and the time to rest from 0.5 to 2 times theirs (the model's rest is
its hold, at rest_speed). Measured at dp = 5 mm: a = 0.5 runs out 0.80 of Lube's and
rests in 1.1 times their time; a = 2, 1.14 and 1.4 times."""

import math

import numpy as np
import pytest

from dam_scour.phases import SEDIMENT
from dam_scour.run import start

LENGTH = 0.1  # m, the scene's column.length


def lube_runout(a):
    """(low, high) of Lube et al.'s run-out dL / L at aspect ratio a: one value in either
    regime, and the span of the two laws in the transition 1.8 < a < 2.8, where they
    report no single fit."""
    if a < 1.8:
        return 1.2 * a, 1.2 * a
    if a > 2.8:
        return 1.9 * a ** (2.0 / 3.0), 1.9 * a ** (2.0 / 3.0)
    laws = (1.2 * a, 1.9 * a ** (2.0 / 3.0))
    return min(laws), max(laws)


def collapse(aspect_ratio, *overrides, t_end=1.5):
    """(run-out dL / L, final height / L, time to rest in s) of one collapse; the front
    is the third-farthest grain (one grain thrown ahead is not the deposit), the rest the
    last instant with a kinetic energy above 1 % of its peak."""
    run = start("granular_column", [f"column.aspect_ratio={aspect_ratio}", *overrides],
                t_end=t_end)
    sim, rows = run.sim, []

    def sample(s):
        p = s.p
        sed = p.is_fluid & (p.phase == SEDIMENT)
        x = np.sort(p.x[sed])
        ke = 0.5 * np.sum(p.mass[sed] * (p.vx[sed] ** 2 + p.vz[sed] ** 2))
        rows.append((s.t, x[-3], p.z[sed].max(), ke))

    sim.run(t_end, 0.02, on_output=sample, progress=False)
    t, front, top, ke = np.array(rows).T
    half = 0.5 * sim.model.dp
    moving = np.flatnonzero(ke > 0.01 * ke.max())
    return (front[-1] + half - LENGTH) / LENGTH, (top[-1] + half) / LENGTH, t[moving[-1]]


@pytest.mark.parametrize("a", [0.5, 2.0])
def test_a_dry_column_runs_out_and_rests_as_measured_collapses_do(a):
    runout, height, t_rest = collapse(a)
    low, high = lube_runout(a)
    lube_rest = 3.0 * math.sqrt(a * LENGTH / 9.81)
    assert 0.6 * low < runout < 1.5 * high, runout
    assert 0.5 < t_rest / lube_rest < 2.0, t_rest
    if a < 0.7:  # the top stays where it was (within a particle)
        assert height == pytest.approx(a, abs=0.05)
    else:  # a taller column slumps
        assert height < 0.8 * a


def test_without_its_friction_brake_a_column_runs_out_beyond_the_measured_band():
    """The companion: with sediment.stopping = none released grains are slowed only by
    the released viscosity and run out far beyond the band above (measured 3.3 times
    1.2 a at a = 2 after 1.5 s, beyond the upper law of the transition, 1.9 a^(2/3),
    too; this run stops at 1 s): the brake, not the hold's
    constants, sets the run-out."""
    runout, _, _ = collapse(2.0, "sediment.stopping=none", t_end=1.0)
    assert runout > 1.5 * lube_runout(2.0)[1], runout  # past the band's upper end
