"""The granular flow law of released sediment (sediment.flow_law, sediment/rheology.py).

The first tests check only the implementation: the law's formulas at points where their
value is known by hand, and the choice of mu(I) or mu(J) by the Stokes number. The others
are emergent:
- a dry layer on an incline, integrated by the SPH, must reach the steady profile the
  local law implies (Bagnold's), which nothing in the code imposes: the stress each
  particle feels comes from the discretised viscous term with its own shear-rate
  estimate, the pressure from the column's overburden. The plateau factor (4) was set on
  this case (a factor 1 capped the layer's friction at dp 2.5 mm);
- dry columns collapse under the law against Lube et al.'s (2005) measured run-out, a
  case nothing was set on (bands as in tests/test_granular_column.py: 0.6-1.5 times the
  measured law, the material dependence Balmforth & Kerswell 2005 found).
"""

import math

import numpy as np
import pytest
from helpers import collapse, lube_runout

from dam_scour.run import start
from dam_scour.scene.loader import load_scene
from dam_scour.scene.model import build_model
from dam_scour.sediment.rheology import (
    MU_I,
    MU_J,
    granular_friction,
    granular_viscosity,
    quasi_static,
    stokes_number,
)


def rheology(*overrides, scene="inclined_layer"):
    return build_model(load_scene(scene, list(overrides)).values).rheology


def test_mu_of_i_is_halfway_at_i0_and_tends_to_mu2():
    """Implementation only: mu(I_0) = mu_s + (mu_2 - mu_s) / 2 and mu(I >> I_0) -> mu_2."""
    rp = rheology()
    assert rp.flow_law == MU_I
    p = 200.0  # Pa
    gd_at_i0 = rp.number_0 * math.sqrt(p / rp.grain_density) / rp.grain_diameter
    assert granular_friction(gd_at_i0, p, rp) == pytest.approx(
        rp.friction_static + 0.5 * rp.friction_rise, rel=1e-12)
    assert granular_friction(1e4 * gd_at_i0, p, rp) == pytest.approx(
        rp.friction_static + rp.friction_rise, rel=1e-3)
    # mu_s is the material's tan(phi): the law starts where the hold's friction does
    assert rp.friction_static == pytest.approx(math.tan(math.radians(31.0)))


def test_viscosity_is_the_law_above_the_plateau_and_the_plateau_below():
    """Implementation only: eta = mu(I) p' / gdot while that is below eta_max; at rest
    eta_max, and quasi_static says so exactly where the law's stress would exceed the
    plateau's."""
    rp = rheology()
    p = 200.0
    fast = 50.0  # 1/s
    assert granular_viscosity(fast, p, rp) == pytest.approx(
        granular_friction(fast, p, rp) * p / fast, rel=1e-12)
    assert granular_viscosity(0.0, p, rp) == rp.plateau_viscosity
    edge = rp.friction_static * p / rp.plateau_viscosity
    assert quasi_static(0.99 * edge, p, rp) and not quasi_static(1.01 * edge, p, rp)


def test_the_stokes_number_picks_mu_i_for_the_pvc_and_mu_j_for_fine_beads_in_oil():
    """Courrech du Pont et al. (2003): a 3.5 mm PVC grain in water falls inertially (St
    about 17), a 0.2 mm glass bead in a liquid 20 times as viscous as water viscously (St
    about 0.03); their regimes part near St = 1."""
    st_pvc = stokes_number(1540.0, 1000.0, 1.0e-3, 0.0035, 9.81, 31.0)
    st_beads = stokes_number(2500.0, 1000.0, 20.0e-3, 0.0002, 9.81, 25.0)
    assert 10.0 < st_pvc < 30.0 and st_beads < 0.1
    pvc = rheology("sediment.flow_law=granular", scene="submerged_slope")
    beads = rheology("sediment.flow_law=granular", "sediment.grain_diameter=0.0002",
                     "sediment.density=2500.0", "water.viscosity=0.02",
                     scene="submerged_slope")
    assert pvc.flow_law == MU_I and beads.flow_law == MU_J


def test_mu_of_j_needs_a_pore_fluid():
    from dam_scour.errors import InputError
    with pytest.raises(InputError, match="sediment.flow_law"):
        rheology("sediment.flow_law=mu_j")


def bagnold_mean_velocity(rp, theta, depth, solid_fraction):
    """Depth-mean velocity of the local mu(I) law's steady flow down an incline,
    (2/5) I(theta) sqrt(phi g cos theta) h^(3/2) / d, mu(I(theta)) = tan(theta) (GDR
    MiDi 2004)."""
    mu_2 = rp.friction_static + rp.friction_rise
    i = rp.number_0 * (math.tan(theta) - rp.friction_static) / (mu_2 - math.tan(theta))
    return 0.4 * i * math.sqrt(solid_fraction * 9.81 * math.cos(theta)) * \
        depth ** 1.5 / rp.grain_diameter


def emergent_friction(rp, u_mean, theta, depth, solid_fraction):
    """The friction coefficient mu(I) whose Bagnold flow has the mean velocity u_mean."""
    i = u_mean * rp.grain_diameter / (
        0.4 * math.sqrt(solid_fraction * 9.81 * math.cos(theta)) * depth ** 1.5)
    return rp.friction_static + rp.friction_rise * i / (rp.number_0 + i)


@pytest.mark.slow
def test_an_inclined_layer_flows_at_the_friction_of_its_slope():
    """A 5 cm layer of the PVC at 35 deg (tan = 0.700), 10 particles deep: its steady
    depth-mean velocity, read back through Bagnold's profile, gives the friction the
    flow ran at. The momentum balance of a uniform layer demands tan(theta); the band,
    +-0.02, is the scatter of a material's measured friction coefficient (about 1 deg;
    Pouliquen 1999). In velocity that is wide (-29 % to +36 %), because mu(I) is flat
    here: a friction 0.01 off moves I by 16 %. Steady: a rise under 3 % in the last
    0.25 s, a fifth of what a friction 0.01 off would make."""
    theta = math.radians(35.0)
    run = start("inclined_layer", ["channel.length=0.1"], dp=0.005, t_end=4.0)
    sim, means = run.sim, []
    sim.run(4.0, 0.25, on_output=lambda s: means.append(s.p.vx[s.p.is_fluid].mean()),
            progress=False)
    rp, p = sim.model.rheology, sim.p
    assert np.all(np.isfinite(p.vx))
    assert means[-1] == pytest.approx(means[-2], rel=0.03)  # steady: level over 0.25 s
    depth = 0.05
    phi = 1.0 - 0.40  # the PVC's solid fraction
    mu = emergent_friction(rp, means[-1], theta, depth, phi)
    assert mu == pytest.approx(math.tan(theta), abs=0.02)
    # the companion: the same layer a degree steeper runs measurably faster (the test
    # could tell 35 from 36 deg)
    assert bagnold_mean_velocity(rp, math.radians(36.0), depth, phi) > \
        1.3 * bagnold_mean_velocity(rp, theta, depth, phi)


def _collapse_under_mu_of_i(a):
    runout, height, t_rest = collapse(a, "sediment.flow_law=mu_i", t_end=2.0)
    low, high = lube_runout(a)
    assert 0.6 * low < runout < 1.5 * high, runout
    if a < 0.7:  # the top stays where it was (within a particle)
        assert height == pytest.approx(a, abs=0.05)
    else:  # a taller column slumps
        assert height < 0.8 * a
    return t_rest


def test_a_low_dry_column_under_mu_of_i_runs_out_as_measured_collapses_do():
    """a = 0.5, Lube et al.'s first regime (1.2 a): measured here 0.79 of it, at rest by
    0.3 s (their 3 sqrt(H / g): 0.21 s; the band 0.5-2 times)."""
    t_rest = _collapse_under_mu_of_i(0.5)
    assert 0.5 < t_rest / (3.0 * math.sqrt(0.5 * 0.1 / 9.81)) < 2.0, t_rest


@pytest.mark.slow
@pytest.mark.parametrize("a", [2.0, 3.0])
def test_taller_dry_columns_under_mu_of_i_run_out_as_measured_collapses_do(a):
    """The transition (a = 2) and the second regime (a = 3, 1.9 a^(2/3)): measured here
    0.69-0.86 and 0.84 of Lube's. Their time to rest is not asserted: grains on a face
    steeper than phi are never held and creep on past 2 s (issue 50)."""
    _collapse_under_mu_of_i(a)
