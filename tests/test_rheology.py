"""Rheology unit tests (S6-S8) and the SPH velocity gradient of a known field."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.rheology import (
    RheologyParams,
    column_tops,
    cross_viscosity,
    drucker_prager,
    hold_unyielded,
    repose_surface,
    shear_rate,
    vand_viscosity,
    yield_stress,
)
from solver.scene import Scene
from solver.simulation import Simulation

MU_B = 0.07
MU0 = 1000 * MU_B


@settings(max_examples=50, deadline=None)
@given(st.floats(0.1, 1000.0))
def test_cross_tends_to_mu0_at_rest(tau_y):
    assert cross_viscosity(tau_y, 1e-12, MU_B, MU0) == pytest.approx(MU0, rel=1e-6)


@settings(max_examples=50, deadline=None)
@given(st.floats(0.1, 100.0))
def test_cross_tends_to_bingham_when_sheared_fast(tau_y):
    gdot = 1e4 * tau_y / MU0 * 1e3  # mu0 gdot >> tau_y
    assert cross_viscosity(tau_y, gdot, MU_B, MU0) == pytest.approx(MU_B + tau_y / gdot, rel=1e-3)


@settings(max_examples=50, deadline=None)
@given(st.floats(1e-6, 1e4))
def test_cross_is_newtonian_without_yield_stress(gdot):
    assert cross_viscosity(0.0, gdot, MU_B, MU0) == pytest.approx(MU_B, rel=1e-12)
    assert cross_viscosity(0.0, 0.0, MU_B, MU0) == MU_B


def test_yield_stress_of_drucker_prager_cone():
    # phi = 30 deg: tan = 1/sqrt(3), 9 + 12 tan^2 = 13  ->  3 alpha = sqrt(3)/sqrt(13)
    alpha, kappa = drucker_prager(30.0, 0.0)
    assert yield_stress(1000.0, alpha, kappa) == pytest.approx(1000.0 * math.sqrt(3 / 13))
    alpha, kappa = drucker_prager(0.0, 25.0)
    assert yield_stress(500.0, alpha, kappa) == pytest.approx(25.0)  # phi = 0: tau_y = c


@pytest.mark.parametrize("phi", [20.0, 25.0, 31.0])
def test_yield_stress_close_to_mohr_coulomb(phi):
    """Plane-strain match: tau_y ~ p' sin(phi) + c cos(phi) (within 5 %)."""
    alpha, kappa = drucker_prager(phi, 100.0)
    p = 2000.0
    mc = p * math.sin(math.radians(phi)) + 100.0 * math.cos(math.radians(phi))
    assert yield_stress(p, alpha, kappa) == pytest.approx(mc, rel=0.05)


def test_vand_viscosity():
    assert vand_viscosity(0.0, 1e-3) == 1e-3
    assert vand_viscosity(0.3, 1e-3) == pytest.approx(1e-3 * math.exp(0.75 / (1 - 39 / 64 * 0.3)))


def test_shear_rate_formula():
    assert shear_rate(0.0, 3.0, 0.0, 0.0) == pytest.approx(3.0)  # simple shear du/dz
    assert shear_rate(1.0, 0.0, 0.0, -1.0) == pytest.approx(2.0)  # pure strain: sqrt(2+2)


def test_sph_shear_rate_of_a_linear_velocity_field():
    """u = (a z, 0) on a periodic lattice: the SPH gradient gives gdot = a in the interior."""
    raw = {"tank": {"length": 0.2, "height": 0.12, "periodic_x": True},
           "fluid": {"s": {"phase": "sediment", "x": [0.0, 0.2], "z": [0.0, 0.1]}},
           "resolution": {"dp": 0.005}, "time": {"t_end": 0.01},
           "physics": {"gravity": 0.0, "sound_speed": 10.0}}
    sim = Simulation(Scene(raw, "shear"))
    sim.sort()
    p = sim.p
    a = 2.5
    p.vx[:] = np.where(p.is_fluid, a * p.z, 0.0)
    sim.evaluate()
    interior = p.is_fluid & (p.z > 3 * sim.model.h) & (p.z < 0.1 - 3 * sim.model.h)
    assert np.all(np.abs(p.gamma_dot[interior] / a - 1.0) < 0.01)
    assert np.all(np.abs(p.cv[interior] - 1.0) < 1e-12)  # all-sediment neighbourhood


def _uniform_slope(tan_beta, dp=0.01, depth=0.1, length=0.6):
    """A lattice of saturated sediment under a plane surface z = depth - tan_beta x (x > 0
    keeps at least 2 dp of bed), at rest, with the geostatic effective pressure."""
    rp = RheologyParams(alpha_phi=drucker_prager(31.0, 0.0)[0], kappa_c=0.0, mu_bingham=MU_B,
                        mu0=MU0, mu_water=1e-3, suspension_fraction=0.3, bed_fraction=0.5,
                        rho_water=1000.0, rho_sediment=1324.0, g_abs=9.81, saturated=True,
                        rigid_unyielded=True)
    xs, zs = np.meshgrid((np.arange(int(length / dp)) + 0.5) * dp,
                         (np.arange(int(2 * depth / dp)) + 0.5) * dp)
    surface = np.maximum(depth + 0.3 - tan_beta * xs, 2 * dp)
    keep = zs < surface
    x, z = xs[keep], zs[keep]
    n = len(x)
    phase = np.ones(n, np.int32)
    fluid = np.ones(n, np.bool_)
    cv = np.ones(n)
    top = np.full(int(length / dp) + 1, -1, np.int64)
    column_tops(x, z, phase, fluid, cv, 1, 0.0, dp, 0.5, top)
    z_s = z[top[np.minimum((x / dp).astype(int), len(top) - 1)]] + 0.5 * dp
    p_eff = (1324.0 - 1000.0) * 9.81 * (z_s - z)
    frozen = np.zeros(n, np.bool_)
    hold_unyielded(x, z, phase, fluid, cv, np.zeros(n), p_eff, 1, 0.0, dp, top, rp,
                   np.zeros(len(top)), np.zeros(len(top)), np.zeros(len(top)), frozen)
    face = (z_s > 3 * dp) & (x > 3 * dp) & (x < length - 3 * dp)  # away from the ends
    return frozen, face, rp


@pytest.mark.parametrize("tan_beta, fails", [(0.30, False), (0.40, False), (0.56, True),
                                             (1.0, True)])
def test_rigid_bed_fails_at_the_infinite_slope_angle(tan_beta, fails):
    """sediment.unyielded = rigid: material at rest is held unless its surface is steeper
    than the infinite-slope limit tan(beta) = 3 alpha_phi (0.494 for phi = 31 deg); the
    least-squares surface slope over 7 lattice columns resolves it to about +-0.06."""
    frozen, face, rp = _uniform_slope(tan_beta)
    assert 3 * rp.alpha_phi == pytest.approx(0.494, abs=1e-3)
    released = ~frozen[face]
    if fails:
        assert released.any()
    else:
        assert not released.any()


def test_rigid_bed_releases_what_the_cross_model_says_flows():
    """A held particle lets go once K gdot >= 1 (K = mu0 / tau_y), and not before."""
    frozen, face, rp = _uniform_slope(0.0)
    assert frozen.all()
    x = np.array([0.005])
    z = np.array([0.005])
    one = np.ones(1)
    top = np.zeros(1, np.int64)
    tau_y = 3 * rp.alpha_phi * 100.0
    for gdot, held in ((0.9 * tau_y / MU0, True), (1.1 * tau_y / MU0, False)):
        out = np.zeros(1, np.bool_)
        hold_unyielded(x, z, np.ones(1, np.int32), np.ones(1, np.bool_), one,
                       np.array([gdot]), np.array([100.0]), 1, 0.0, 0.01, top, rp,
                       np.zeros(1), np.zeros(1), np.zeros(1), out)
        assert out[0] == held


def test_repose_surface_of_a_wedge_is_the_cut_at_the_repose_angle():
    """A 46 deg wedge (crest at 0.08 m, toe at x = 0.127 m) on a floor at z = 0: the repose
    surface is the wedge cut by the line rising at tan_r from the toe's floor, i.e.
    min(surface, tan_r (x_toe - x)); and on the bare floor beyond the toe it is the floor.
    A flat bed is its own repose surface, and a gap without fluid (floor = +inf) breaks
    the chain instead of pulling the surface down."""
    dp, tan_r = 0.005, 0.494
    xc = (np.arange(60) + 0.5) * dp
    surface = np.clip(0.08 - (xc - 0.05) * math.tan(math.radians(46.0)), 0.0, 0.08)
    n_layers = np.floor(surface / dp + 1e-9).astype(int)  # lattice columns of the wedge
    z = np.concatenate([(np.arange(k) + 0.5) * dp for k in n_layers])
    x = np.concatenate([np.full(k, c) for c, k in zip(xc, n_layers, strict=True)])
    top = np.full(60, -1, np.int64)
    column_tops(x, z, np.ones(len(z), np.int32), np.ones(len(z), np.bool_), np.ones(len(z)),
                1, 0.0, dp, 0.5, top)
    floor = np.zeros(60)
    repose = np.zeros(60)
    repose_surface(z, top, floor, dp, tan_r, repose)
    z_s = np.where(top >= 0, n_layers * dp, 0.0)
    toe = xc[n_layers > 0].max() + 0.5 * dp  # right edge of the last bed column
    expected = np.minimum(z_s, np.maximum(tan_r * (toe - xc - 0.5 * dp), 0.0))
    assert np.all(repose <= z_s + 1e-12)
    assert np.all(np.diff(repose) >= -tan_r * dp - 1e-12)  # nowhere steeper than tan_r
    assert np.allclose(repose, expected, atol=tan_r * dp)
    z_flat = np.array([0.0125])
    repose_surface(z_flat, np.zeros(60, np.int64), floor, dp, tan_r, repose)
    assert np.allclose(repose, 0.015)
    top_gap = np.where(np.arange(60) < 30, 0, -1).astype(np.int64)
    repose_surface(z_flat, top_gap, np.full(60, np.inf), dp, tan_r, repose)
    assert np.allclose(repose[:30], 0.015) and np.all(repose[30:] > 0.015)
