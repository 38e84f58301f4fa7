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

import pytest
from helpers import COLUMN_LENGTH as LENGTH
from helpers import collapse, lube_runout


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
