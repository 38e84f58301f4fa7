"""Rheology unit tests (S6-S8) and the SPH velocity gradient of a known field."""

import math

import numpy as np
import pytest
from helpers import mpm_bulk_flux_pvc
from hypothesis import given, settings
from hypothesis import strategies as st

from dam_scour.engine.simulation import Simulation
from dam_scour.scene import Scene
from dam_scour.sediment.rheology import (
    RheologyParams,
    cross_viscosity,
    drucker_prager,
    shear_rate,
    soulsby_whitehouse_shields,
    vand_viscosity,
    yield_stress,
)
from dam_scour.sediment.skeleton import (
    bed_shear_stress,
    effective_pressure,
    repose_surface,
    smoothed_surface,
    volume_tops,
)
from dam_scour.sediment.yielding import (
    BEDLOAD_ABS,
    BEDLOAD_KE,
    BEDLOAD_PX,
    HOLDS,
    NARROW_FACE,
    RELEASES,
    REMOVED_ABS,
    TALLY_SIZE,
    apply_speed_cap,
    bedload_speed,
    face_in_excess,
    update_holds,
)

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
    assert yield_stress(1000.0, 3 * alpha, kappa) == pytest.approx(1000.0 * math.sqrt(3 / 13))
    alpha, kappa = drucker_prager(0.0, 25.0)
    assert yield_stress(500.0, 3 * alpha, kappa) == pytest.approx(25.0)  # phi = 0: c


@pytest.mark.parametrize("phi", [20.0, 25.0, 31.0])
def test_drucker_prager_cone_close_to_mohr_coulomb_in_plane_strain(phi):
    """Plane-strain match: 3 alpha p' + kappa ~ p' sin(phi) + c cos(phi) (within 5 %)."""
    alpha, kappa = drucker_prager(phi, 100.0)
    p = 2000.0
    mc = p * math.sin(math.radians(phi)) + 100.0 * math.cos(math.radians(phi))
    assert yield_stress(p, 3 * alpha, kappa) == pytest.approx(mc, rel=0.05)


def test_mohr_coulomb_is_the_default_yield_criterion():
    """tau_y = tan(phi) p' + c unless sediment.yield_criterion = drucker_prager."""
    from dam_scour.scene.model import build_model
    raw = {"tank": {"length": 0.3, "height": 0.15},
           "fluid": {"bed": {"phase": "sediment", "x": [0.0, 0.3], "z": [0.0, 0.1]}},
           "resolution": {"dp": 0.01}, "time": {"t_end": 0.1}}
    rp = build_model(Scene(raw, "dry").values).rheology
    assert rp.yield_slope == pytest.approx(math.tan(math.radians(31.0)))
    raw["sediment"] = {"yield_criterion": "drucker_prager"}
    rp = build_model(Scene(raw, "dry").values).rheology
    assert rp.yield_slope == pytest.approx(3 * drucker_prager(31.0, 0.0)[0])


def test_soulsby_whitehouse_critical_shields_number():
    """theta_c of Soulsby & Whitehouse (1997) at two D* computed by hand, and its two
    limits (0.30 / (1 + 1.2 D*) for fine grains, 0.055 for coarse ones)."""
    g, nu = 9.81, 1e-6
    d1 = 1.0 / (1.65 * g / nu**2) ** (1 / 3)  # quartz grain with D* = 1
    assert soulsby_whitehouse_shields(d1, 2.65, nu, g) == pytest.approx(
        0.30 / 2.2 + 0.055 * (1 - math.exp(-0.02)), rel=1e-9)
    # the PVC of the study: d = 3.5 mm, s = 1.54 -> D* = 61.0, theta_c = 0.0428
    assert soulsby_whitehouse_shields(0.0035, 1.54, nu, g) == pytest.approx(0.0428, abs=5e-4)
    assert soulsby_whitehouse_shields(1.0, 2.65, nu, g) == pytest.approx(0.055, rel=1e-3)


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



# -- the skeleton (sediment/skeleton.py) and the hold state machine (sediment/yielding.py) --

def _params(**changes):
    """The study's PVC under water (tau_c of Soulsby & Whitehouse, phi = 31 deg)."""
    tau_c = 0.0428 * 540.0 * 9.81 * 0.0035
    base = dict(yield_slope=math.tan(math.radians(31.0)), yield_intercept=0.0,
                mu_bingham=MU_B, mu0=50 * MU_B, mu_water=1e-3, suspension_fraction=0.3,
                bed_fraction=0.5, rho_water=1000.0, rho_sediment=1324.0, g_abs=9.81,
                saturated=True, rigid_unyielded=True, tan_phi=math.tan(math.radians(31.0)),
                cohesion=0.0, rho_buoyant=324.0, critical_stress=tau_c, rest_speed=0.01,
                hold_ratio=0.5, bedload_coefficient=0.0,
                bedload_exponent=1.5, bedload_form=0, shields_unit=540.0 * 9.81 * 0.0035,
                bedload_scale=0.0035 * math.sqrt(0.54 * 9.81 * 0.0035) / 0.6,
                bedload_near_bed=False, bedload_layer=0.01,
                suspension_stress=1000.0 * 0.151**2,
                surface_smoothing=0.02, shear_height=0.02,
                shear_cover_start=0.25, shear_cover_full=0.75, roughness=2.5 * 0.0035,
                von_karman=0.41, drag_root=0.0, settling_velocity=0.0, grain_fraction=0.6,
                hindered_exponent=2.4,
                stopping_deceleration=math.tan(math.radians(31.0)) * 9.81 * 324.0 / 1324.0)
    base.update(changes)
    return RheologyParams(**base)


def _bed(surface_of_x, dp, length=0.6, extra=()):
    """Sediment lattice under the surface z = surface_of_x(x) (a column holds the cells
    whose centre lies below it), plus extra (x, z) particles; columns, floor at z = 0."""
    ncol = int(round(length / dp))
    xc = (np.arange(ncol) + 0.5) * dp
    layers = np.floor(surface_of_x(xc) / dp + 1e-9).astype(int)
    z = np.concatenate([(np.arange(k) + 0.5) * dp for k in layers])
    x = np.concatenate([np.full(k, c) for c, k in zip(xc, layers, strict=True)])
    if extra:
        x = np.concatenate([x, [e[0] for e in extra]])
        z = np.concatenate([z, [e[1] for e in extra]])
    n = len(x)
    bed = {"x": x, "z": z, "phase": np.ones(n, np.int32), "fluid": np.ones(n, np.bool_),
           "cv": np.ones(n), "mass": np.full(n, 1324.0 * dp * dp), "rho": np.full(n, 1324.0),
           "floor": np.zeros(ncol), "layers": layers, "xc": xc}
    return bed


def _surface(bed, dp, n_smooth):
    top = np.zeros(len(bed["floor"]))
    volume_tops(bed["x"], bed["phase"], bed["fluid"], bed["cv"], bed["mass"], bed["rho"], 1,
                0.0, dp, 0.5, bed["floor"], top)
    surface, slope = np.zeros_like(top), np.zeros_like(top)
    smoothed_surface(top, bed["floor"], dp, n_smooth, surface, slope)
    return top, surface, slope


def test_column_surface_is_the_packed_volume_and_ignores_a_clump_s_height():
    """A flat 0.1 m lattice bed reads 0.1 m in every column (each particle is dp^2 of
    bed); a two-particle clump 5 dp above the bed raises its column by its own volume,
    2 dp, not to its height; a column emptied to the floor reads the floor."""
    dp = 0.01
    bed = _bed(lambda x: np.where(np.abs(x - 0.305) < 0.005, 0.0, 0.1), dp,
               extra=[(0.205, 0.155), (0.205, 0.165)])
    top, surface, _ = _surface(bed, dp, 2)
    k = int(0.205 / dp)
    hole = int(0.305 / dp)
    others = np.ones(len(top), bool)
    others[[k, hole]] = False
    assert np.allclose(top[others], 0.1, atol=1e-12)
    assert top[k] == pytest.approx(0.1 + 2 * dp, abs=1e-12)
    assert top[hole] == 0.0 and np.isnan(surface[hole])


@pytest.mark.parametrize("dp", [0.01, 0.005])
def test_smoothed_surface_keeps_a_plane_and_gives_its_slope(dp):
    """The triangular-weighted mean and least-squares slope of a plane's lattice
    staircase, away from the ends (a symmetric window); the column volumes are exact."""
    tan_b = 0.3
    bed = _bed(lambda x: 0.2 - tan_b * x, dp)
    top, surface, slope = _surface(bed, dp, int(round(0.02 / dp)))
    assert np.abs(np.mean(slope[5:-5]) + tan_b) < 0.02  # the staircase's errors average out
    inner = slice(5, len(top) - 5)
    expected = bed["layers"] * dp
    assert np.allclose(top, expected, atol=1e-12)
    # a column holds the whole cells below the plane, so its top lies between the plane
    # and dp below it, dp / 2 below on average: the smoothed surface is within dp / 2
    # of that mean; the slope fitted over +-n columns to tops that are off by up to
    # dp / 2 is off by at most (dp / 2) / (n dp)
    plane = 0.2 - tan_b * bed["xc"] - 0.5 * dp
    n = int(round(0.02 / dp))
    assert np.all(np.abs(surface[inner] - plane[inner]) < 0.5 * dp)
    assert np.allclose(slope[inner], -tan_b, atol=0.5 / n)


def test_effective_pressure_is_the_buoyant_overburden():
    """p' = (rho_sat - rho_w) g (z_s - z) below the surface, for a flat bed at two
    depths; zero above the surface and for grains in suspension (c_v < bed fraction)."""
    dp = 0.01
    bed = _bed(lambda x: np.full_like(x, 0.1), dp, extra=[(0.305, 0.125)])
    bed["cv"][-1] = 0.2  # a grain carried in the water above the bed
    _, surface, _ = _surface(bed, dp, 2)
    p_eff = np.zeros(len(bed["x"]))
    effective_pressure(bed["x"], bed["z"], bed["phase"], bed["fluid"], bed["cv"], 1, 0.0,
                       dp, 0.5, surface, 324.0, 9.81, p_eff)
    body = slice(0, len(p_eff) - 1)
    assert np.allclose(p_eff[body], 324.0 * 9.81 * (0.1 - bed["z"][body]), rtol=1e-12)
    assert p_eff[-1] == 0.0


def test_repose_surface_of_a_wedge_is_the_cut_at_the_repose_angle():
    """A 46 deg wedge (crest at 0.08 m) on a floor at z = 0: the repose surface is the
    wedge cut by the line rising at tan_r from the toe's floor, i.e. min(surface,
    tan_r (x_toe - x)); on the bare floor beyond the toe it is the floor; and a wall
    column (no solid level, +inf) breaks the chain instead of pulling it down."""
    dp, tan_r = 0.005, 0.6
    bed = _bed(lambda x: np.clip(0.08 - (x - 0.05) * math.tan(math.radians(46.0)), 0, 0.08),
               dp, length=0.3)
    top, _, _ = _surface(bed, dp, 4)
    repose = np.zeros_like(top)
    repose_surface(top, dp, tan_r, repose)
    xc = bed["xc"]
    toe = xc[bed["layers"] > 0].max() + 0.5 * dp
    expected = np.minimum(top, np.maximum(tan_r * (toe - xc - 0.5 * dp), 0.0))
    assert np.all(repose <= top + 1e-12)
    assert np.all(np.diff(repose) >= -tan_r * dp - 1e-12)  # nowhere steeper than tan_r
    assert np.allclose(repose, expected, atol=tan_r * dp)
    walled = np.array([0.02, np.inf, 0.05, 0.05])
    cut = np.zeros(4)
    repose_surface(walled, dp, tan_r, cut)
    assert cut[2] == 0.05 and cut[0] == 0.02


def _log_law_water(u_star, dp, surface=0.1, k_s=2.5 * 0.0035, length=0.3):
    """Water particles on a lattice over a flat bed at `surface`, moving with the rough
    log law u = u*/kappa ln(30 eta / k_s) (eta: height above the bed)."""
    xs, zs = np.meshgrid((np.arange(int(length / dp)) + 0.5) * dp,
                         surface + (np.arange(int(0.1 / dp)) + 0.5) * dp)
    x, z = xs.ravel(), zs.ravel()
    eta = z - surface
    u = u_star / 0.41 * np.log(30 * np.maximum(eta, k_s) / k_s)
    return x, z, u


@pytest.mark.parametrize("dp", [0.01, 0.005, 0.0025])
def test_bed_shear_stress_of_a_log_law_flow_is_rho_u_star_squared(dp):
    """The wall law inverted over a fixed physical height range gives tau_b = rho_w u*^2
    of a log-law flow at every dp (the particles sampled change with dp, the stress does
    not); only particles between z_ref / 2 and 4 z_ref count: a flow there at rest reads
    0, and so does a flow at rest below z_ref / 2 and moving only above 4 z_ref."""
    u_star = 0.05
    x, z, u = _log_law_water(u_star, dp)
    n = len(x)
    ncol = int(round(0.3 / dp))
    surface = np.full(ncol, 0.1)
    cols = [np.zeros(ncol) for _ in range(4)]
    nsm = int(round(0.02 / dp))

    def tau_b(vx):
        bed_shear_stress(x, z, vx, np.zeros(n), np.full(n, 1000.0 * dp * dp),
                         np.full(n, 1000.0), np.zeros(n, np.int32), np.ones(n, np.bool_),
                         0, 0.0, dp, surface, np.zeros(ncol), nsm, 0.02, 2.5 * 0.0035,
                         0.41, 1000.0, 0.25, 0.75, 0.0, *cols)
        return cols[3].copy()

    # rtol: round-off of the weighted sums only (every particle gives the exact u*)
    assert np.allclose(tau_b(u), 1000.0 * u_star**2, rtol=1e-9)
    eta = z - 0.1
    assert np.all(tau_b(np.where((eta > 0.01) & (eta < 0.08), 0.0, u)) == 0.0)
    # the complement moves: the range is not wider than stated
    assert np.all(tau_b(np.where((eta > 0.01) & (eta < 0.08), u, 0.0)) > 0.0)


def _shear_of(x, z, u, dp, ncol, n_smooth=0):
    """bed_shear_stress over a flat bed at z = 0.1: (tau_b, summed weight) per column."""
    n = len(x)
    cols = [np.zeros(ncol) for _ in range(4)]
    bed_shear_stress(np.asarray(x), np.asarray(z), np.asarray(u), np.zeros(n),
                     np.full(n, 1000.0 * dp * dp), np.full(n, 1000.0), np.zeros(n, np.int32),
                     np.ones(n, np.bool_), 0, 0.0, dp, np.full(ncol, 0.1), np.zeros(ncol),
                     n_smooth, 0.02, 2.5 * 0.0035, 0.41, 1000.0, 0.25, 0.75, 0.0, *cols)
    return cols[3], cols[1]


def test_a_particle_crossing_the_top_of_the_range_changes_the_weight_continuously():
    """One water particle rising through the top of the wall law's range: its weight
    falls continuously to zero (no jump of the sample as it leaves)."""
    dp = 0.005
    weights = np.array([_shear_of([0.0075], [0.1 + eta], [1.0], dp, 3)[1][1]
                        for eta in np.linspace(0.07, 0.0805, 22)])
    assert weights[0] > 0.08 and weights[-1] == 0.0
    # a 0.5 mm step changes the weight by at most 0.5 mm / (2 ln 2 x 4 z_ref) = 0.0045
    assert np.max(np.abs(np.diff(weights))) < 0.006


@pytest.mark.parametrize("dp", [0.01, 0.005])
def test_spray_over_a_dry_bed_shears_nothing_and_a_filling_flow_ramps_in(dp):
    """Two droplets at z_ref over a bare bed at 3 m/s (u* ~ 0.3 m/s, 90 Pa if they
    counted as a flow) give no stress (at dp = 0.01 they cover 19 % of the range's
    weighted volume, below the 25 % where the ramp starts); a log-law layer that covers
    the range gives rho u*^2; one that fills only the lowest part gives a part of it, and
    the stress grows with the layer's depth."""
    ncol = int(round(0.3 / dp))
    nsm = int(round(0.02 / dp))
    tau, _ = _shear_of([0.15, 0.15 + dp], [0.12] * 2, [3.0] * 2, dp, ncol, nsm)
    assert np.all(tau == 0.0)
    x, z, u = _log_law_water(0.05, dp)
    full = 1000.0 * 0.05**2
    stresses = []
    for depth in (0.015, 0.025, 0.035, 0.1):
        keep = z - 0.1 < depth
        tau, _ = _shear_of(x[keep], z[keep], u[keep], dp, ncol, nsm)
        stresses.append(tau[ncol // 2])
    assert stresses[0] < 0.2 * full  # covers ~5 % of the range, below the ramp start
    assert np.all(np.diff(stresses) >= 0.0)
    assert 0.0 < stresses[1] < full and np.isclose(stresses[-1], full, rtol=1e-9)


def _one_grain(tau_b, speed=0.0, held=True, depth_top=0.0, excess=False, dp=0.01,
               slope=None, rp=None, with_cap=False, top=0.1, cv=1.0):
    """update_holds on one bed particle whose top lies depth_top below the surface;
    excess puts it wholly above the repose surface, on a face sloping at `slope`
    (default: 1.0, steeper than phi, with excess; 0 without); `top` is its column's
    packed surface, cv its sediment volume fraction."""
    rp = rp or _params()
    surface = np.array([0.1])
    z = np.array([0.1 - depth_top - 0.5 * dp])
    repose = np.array([z[0] - 0.5 * dp - (dp if excess else -dp)])
    if slope is None:
        slope = 1.0 if excess else 0.0
    frozen = np.array([held])
    vx = np.array([speed])
    tally = np.zeros(TALLY_SIZE)
    ax = np.zeros(1)
    cap = np.zeros(1)
    update_holds(np.array([0.005]), z, vx, np.zeros(1), ax, np.zeros(1), np.array([0.13]),
                 np.ones(1, np.int32), np.ones(1, np.bool_), np.array([cv]),
                 *(np.zeros(1) for _ in range(5)), 1, 0.0, dp,
                 np.array([top]), surface, np.array([slope]), repose, np.array([tau_b]), rp,
                 frozen, cap, tally)
    if with_cap:
        return frozen[0], vx[0], tally, rp, ax[0], cap[0]
    return frozen[0], vx[0], tally, rp, ax[0]


def test_a_surface_grain_lets_go_at_the_critical_shields_stress():
    """Held surface grain: stays below tau_c, released just above it (+-10 %)."""
    tau_c = _params().critical_stress
    assert _one_grain(0.9 * tau_c)[0]
    held, _, tally, _, _ = _one_grain(1.1 * tau_c)
    assert not held and tally[RELEASES] == 1


def test_a_buried_grain_needs_the_overburden_s_friction_too():
    """One dp below the surface the strength adds tan(phi) rho' g d: 1.1 tau_c no longer
    moves it, 1.1 (tau_c + tan(phi) rho' g d) does."""
    rp = _params()
    d = 0.01
    strength = rp.critical_stress + rp.tan_phi * rp.rho_buoyant * rp.g_abs * d
    assert _one_grain(1.1 * rp.critical_stress, depth_top=d)[0]
    assert not _one_grain(1.1 * strength, depth_top=d)[0]


def test_a_grain_above_the_repose_surface_lets_go_without_flow():
    assert not _one_grain(0.0, excess=True)[0]
    assert _one_grain(0.0, excess=False)[0]
    # wholly above the repose surface, but on a bed gentler than phi (smoothed) whose
    # column's packed volume rises only 0.4 dp above it (a loosely stacked column, or a
    # one-particle step): held; the same column over a smoothed slope steeper than phi,
    # or a column 2 dp above the repose surface (a pillar), lets go
    fine = _params(particle_scale_faces=True)  # sediment.face_rules = particle_scale
    for rp in (_params(), fine):
        assert _one_grain(0.0, excess=True, top=0.084, slope=0.0, rp=rp)[0]
        assert not _one_grain(0.0, excess=True, top=0.084, slope=1.0, rp=rp)[0]
    # a pillar: only the particle-scale rules see it
    assert _one_grain(0.0, excess=True, slope=0.0)[0]
    assert not _one_grain(0.0, excess=True, slope=0.0, rp=fine)[0]


def test_a_face_is_judged_at_the_particle_scale():
    """face_in_excess on the repose surface of a flat lattice bed (10 particles deep):
    one column raised by one particle is no face; raised by two (a pillar one particle
    wide, which the surface smoothing's least-squares slope, 0 at its crest, would not
    see) its top particle is, and only that one; a staircase at 30 deg (phi - 1: steps of
    one particle, 1.73 columns apart on average) has none."""
    dp, tan_phi = 0.01, math.tan(math.radians(31.0))

    def in_excess(top):
        repose = np.zeros_like(top)
        repose_surface(top, dp, tan_phi, repose)
        return [(c, k) for c in range(top.size) for k in range(int(round(top[c] / dp)))
                if face_in_excess((k + 0.5) * dp, top[c], repose[c], 0.0, tan_phi, dp)
                == NARROW_FACE]

    flat = np.full(21, 10 * dp)
    for rise, expected in ((1, []), (2, [(10, 11)])):
        top = flat.copy()
        top[10] += rise * dp
        assert in_excess(top) == expected, rise
    stair = dp * np.floor(np.arange(40) * math.tan(math.radians(30.0)) + 5.0)
    assert in_excess(stair) == []


@pytest.mark.parametrize("slope", [0.0, 0.5])
def test_a_sliding_grain_on_a_bed_phi_holds_feels_coulomb_friction(slope):
    """A released grain sliding at 0.1 m/s with no flow to drive it, on a bed gentler
    than phi: decelerated by tan(phi) cos(theta) g rho'/rho against its velocity (the
    Coulomb friction of its buoyant weight; exact, the formula is evaluated as is). It
    checks the implementation only: the expected value is the same expression."""
    held, vx, _, rp, ax = _one_grain(0.0, speed=0.1, held=False, slope=slope)
    assert not held and vx == 0.1
    expected = -math.tan(math.radians(31.0)) * 9.81 * 324.0 / 1324.0 / math.hypot(1, slope)
    assert rp.stopping_deceleration == pytest.approx(-expected * math.hypot(1, slope))
    assert ax == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("case", ["face", "driven", "off"])
def test_no_friction_brake_where_the_grain_must_move(case):
    """No brake on a face steeper than phi (it must fail), under a flow that drives the
    grain (drive between hold_ratio and 1), nor with sediment.stopping = none."""
    rp = _params()
    kwargs = dict(speed=0.1, held=False)
    if case == "face":
        out = _one_grain(0.0, excess=True, **kwargs)
    elif case == "driven":
        out = _one_grain(0.7 * rp.critical_stress, **kwargs)
    else:
        out = _one_grain(0.0, rp=_params(stopping_deceleration=0.0), **kwargs)
    assert not out[0] and out[4] == 0.0


@pytest.mark.parametrize("carried", [False, True])
def test_a_grain_the_bed_load_law_carries_nothing_for_is_stopping(carried):
    """sediment.face_rules = particle_scale, with a bed-load law (MPM) and a drive between
    hold_ratio and 1 of the strength: a
    surface grain under 0.7 tau_c, where the law carries nothing, is stopping (braked, no
    speed limit), not pinned by a limit of 0; a grain one dp down under 0.7 of its
    strength (tau_b 18 times tau_c), which the law carries, is limited to the law's
    speed and not braked. Implementation check."""
    rp = _params(**MPM, particle_scale_faces=True)
    depth = 0.01 if carried else 0.0
    strength = rp.critical_stress + rp.tan_phi * 324.0 * 9.81 * depth
    out = _one_grain(0.7 * strength, speed=0.1, held=False, depth_top=depth, rp=rp,
                     with_cap=True)
    assert not out[0]
    if carried:
        assert out[4] == 0.0 and out[5] == bedload_speed(0.7 * strength, 0.01, rp) > 0.0
    else:
        assert out[4] < 0.0 and out[5] == math.inf


@pytest.mark.parametrize("tau_factor, speed, held_after", [
    (0.7, 0.0, False),  # between hold_ratio and 1: a released grain stays released
    (0.4, 0.02, False),  # below hold_ratio but faster than rest_speed: still moving
    (0.4, 0.005, True),  # slow and below hold_ratio: held again
])
def test_hold_has_hysteresis(tau_factor, speed, held_after):
    rp = _params()
    held, vx, tally, _, _ = _one_grain(tau_factor * rp.critical_stress, speed=speed, held=False)
    assert held == held_after
    if held_after:  # the hold takes the grain's momentum, and the tally says so
        assert vx == 0.0 and tally[HOLDS] == 1
        assert tally[REMOVED_ABS] == pytest.approx(0.13 * speed)
    else:
        assert vx == speed and tally[HOLDS] == 0


MPM = dict(bedload_coefficient=8.0, bedload_exponent=1.5)
NEAR_BED = dict(MPM, bedload_near_bed=True)  # sediment.bedload_scope = near_bed


@pytest.mark.parametrize("dp", [0.02, 0.01, 0.005])
def test_the_sheared_layer_at_the_bed_load_speed_carries_the_mpm_flux_at_every_dp(dp):
    """Implementation check of the bed-load limit (the same formula, written out in
    tests/helpers.py): the layer the flow shears (delta of the release rule, at least one
    particle) at the bed-load speed carries the MPM bulk flux of its stress, whatever dp,
    and nothing at or below the Shields stress. Whether MPM is the right law is the
    closure study's question (docs/closures.md), not this test's."""
    rp = _params(**MPM)
    for tau_b in (2.0, 5.0, 10.0, 40.0):  # delta = 0.6 to 20 mm: below and above dp
        delta = (tau_b - rp.critical_stress) / (rp.tan_phi * 324.0 * 9.81)
        assert max(dp, delta) * bedload_speed(tau_b, dp, rp) == pytest.approx(
            mpm_bulk_flux_pvc(tau_b, rp.critical_stress), rel=1e-9)
    assert bedload_speed(rp.critical_stress, dp, rp) == 0.0
    assert bedload_speed(0.5 * rp.critical_stress, dp, rp) == 0.0


@pytest.mark.parametrize("case, limited", [
    ("partly sheared", True),  # tau_c < tau_b < the strength at the particle's bottom
    ("sheared through", True),  # a resolved sheet: each grain at its mean speed at most
    ("stopping", False),  # no drive: the Coulomb brake, not the bed-load limit
    ("face", False),  # scope bed: a face steeper than phi fails under gravity
    ("off", False),  # sediment.bedload = none
    # bedload_scope = near_bed: what the flow drives off a face is bed load; a face with
    # no drive fails under gravity, unlimited; with face_rules = particle_scale a face
    # is never limited (a limit pins it under a current below the Shields stress)
    ("face, near_bed", True),
    ("face, near_bed, particle_scale", False),
    ("face, near_bed, no drive", False),
])
def test_the_bed_load_limit_applies_to_driven_bed_grains_only(case, limited):
    """sediment.bedload_scope = bed (_params): only driven bed grains are limited;
    near_bed adds the grains the flow drives off a face (smoothed face rules)."""
    rp = _params(**(NEAR_BED if "near_bed" in case else MPM),
                 particle_scale_faces="particle_scale" in case)
    dp = 0.01
    bottom = rp.critical_stress + rp.tan_phi * 324.0 * 9.81 * dp  # strength at its bottom
    tau_b = 0.0 if case in ("stopping", "face, near_bed, no drive") else \
        3.0 * bottom if case == "sheared through" else 0.5 * bottom
    out = _one_grain(tau_b, speed=3.0, held=False, dp=dp, excess=case.startswith("face"),
                     rp=_params() if case == "off" else rp, with_cap=True)
    assert not out[0]
    if limited:
        assert out[5] == pytest.approx(bedload_speed(tau_b, dp, rp), rel=1e-12)
        assert 0.0 < out[5] < 3.0
    else:
        assert out[5] == math.inf


@pytest.mark.parametrize("case, tau_factor, above, limited", [
    # (tau_b in units of tau_c; the grain's bottom above the packed bed, in dp)
    ("lifted, weak flow", 4.0, 0.5, True),  # u* < w_s: bed load, at the MPM speed
    ("lifted, below Shields", 0.5, 0.5, True),  # MPM carries nothing: the rest speed
    ("lifted, suspending flow", None, 0.5, False),  # tau_b above rho_w w_s^2
    ("lifted above the layer", 4.0, 1.5, False),  # above bedload_layer (one dp here)
    ("lifted, scope bed", 4.0, 0.5, False),  # sediment.bedload_scope = bed
])
def test_near_bed_scope_carries_lifted_grains_as_bed_load_below_suspension(
        case, tau_factor, above, limited):
    """With bedload_scope = near_bed a grain that is not bed (c_v 0.3 < bed_fraction)
    but lies within bedload_layer of the packed bed moves at most at the bed-load speed of
    its column's stress (never below the rest speed, so it is not pinned in the water)
    while tau_b < rho_w w_s^2; a suspending flow, a grain higher up, or the bed scope
    leave it to the water (no limit)."""
    dp = 0.01
    rp = _params(**(MPM if case.endswith("scope bed") else NEAR_BED), bedload_layer=dp)
    tau_b = 1.5 * rp.suspension_stress if tau_factor is None \
        else tau_factor * rp.critical_stress
    # bottom at `above` dp over the packed top (0.1): top of the grain at 0.1 + (above + 1) dp
    out = _one_grain(tau_b, speed=3.0, held=False, dp=dp, depth_top=-(above + 1.0) * dp,
                     rp=rp, with_cap=True, cv=0.3)
    assert not out[0] and out[1] == 3.0  # never held, its velocity left to apply_speed_cap
    if limited:
        assert out[5] == pytest.approx(max(bedload_speed(tau_b, dp, rp), rp.rest_speed),
                                       rel=1e-12)
        # at 4 tau_c the MPM layer speed (0.03 m/s) exceeds the rest speed (0.01)
        assert (out[5] > rp.rest_speed) == (tau_factor == 4.0)
    else:
        assert out[5] == math.inf


def test_speed_cap_keeps_the_direction_and_tallies_what_it_takes():
    """The velocity is scaled to the limit along itself; the momentum, x-momentum and
    energy taken are m (|u| - cap), m u_x (1 - cap / |u|) and m (|u|^2 - cap^2) / 2
    (exact), and a slower particle or one without a limit is untouched."""
    vx, vz = np.array([0.3, 0.01, 0.5]), np.array([0.4, 0.0, 0.5])
    mass = np.array([2.0, 2.0, 2.0])
    cap = np.array([0.1, 0.1, math.inf])
    tally = np.zeros(TALLY_SIZE)
    apply_speed_cap(vx, vz, mass, cap, tally)
    assert math.hypot(vx[0], vz[0]) == pytest.approx(0.1, rel=1e-12)
    assert vz[0] / vx[0] == pytest.approx(0.4 / 0.3, rel=1e-12)
    assert (vx[1], vz[1], vx[2], vz[2]) == (0.01, 0.0, 0.5, 0.5)
    assert tally[BEDLOAD_ABS] == pytest.approx(2.0 * (0.5 - 0.1), rel=1e-12)
    assert tally[BEDLOAD_KE] == pytest.approx(0.5 * 2.0 * (0.25 - 0.01), rel=1e-12)
    # the x-momentum taken: m u_x (1 - cap / |u|)
    assert tally[BEDLOAD_PX] == pytest.approx(2.0 * 0.3 * (1.0 - 0.1 / 0.5), rel=1e-12)
