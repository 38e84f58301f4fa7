"""Sediment-phase verification cases of PHYSICS.md section 9 (4-7) and the study scene."""

import copy
import math

import numpy as np
import pytest
import yaml
from conftest import run_scene, series

from solver.diagnostics import Recorder, front_position
from solver.errors import InputError
from solver.geometry import SEDIMENT
from solver.scene import Scene, load_scene, resolve_path
from solver.simulation import Simulation


def sediment(p):
    return p.is_fluid & (p.phase == SEDIMENT)


def surface_profile(p, dp, x_max):
    """Top of the sediment per dp column (+ dp/2)."""
    s = sediment(p)
    k = np.floor(p.x[s] / dp).astype(int)
    top = np.zeros(int(round(x_max / dp)) + 1)
    np.maximum.at(top, k, p.z[s] + 0.5 * dp)
    return top


def bingham_profile(y, gap, y0, rho_f, mu_b):
    """Analytic Bingham channel flow: plug |y| < y0, parabolic shear layers outside."""
    u = rho_f / (2 * mu_b) * (gap**2 / 4 - y**2) - rho_f * y0 / mu_b * (gap / 2 - y)
    return np.where(y < y0, rho_f / (2 * mu_b) * (gap / 2 - y0) ** 2, u)


def test_bingham_plug_flow():
    """Case 4: plug speed within 5 % of rho F (D/2 - y0)^2 / (2 mu_B); the plug
    half-width that best fits the measured profile with the analytic Bingham form within
    5 % of y0 = tau_y / (rho F).
    D = 10 dp, Cross regularisation mu0 = 100 mu_B (mu0 = 1000 mu_B needs 10x the steps
    for a plug speed 4 % slow instead of 4.5 % fast: see the closing note of issue 3)."""
    sim, _, _ = run_scene("bingham_plug", ["resolution.dp=channel.gap / 10",
                                           "sediment.mu0_factor=100"])
    p, dp = sim.p, sim.model.dp
    gap, y0, uc = (sim.scene.get(k) for k in ("channel.gap", "plug.half_width", "plug.speed"))
    tau_y = sim.scene.get("sediment.cohesion")
    mu_b = sim.scene.get("sediment.bingham_viscosity")
    rho_f = tau_y / y0
    k = np.floor(p.z[p.is_fluid] / dp).astype(int)
    u = np.bincount(k, p.vx[p.is_fluid]) / np.bincount(k)
    y = np.abs((np.arange(len(u)) + 0.5) * dp - gap / 2)
    assert u.max() == pytest.approx(uc, rel=0.05)
    trial = np.linspace(0.0, 0.45 * gap, 901)
    misfit = [np.sum((u - bingham_profile(y, gap, t, rho_f, mu_b)) ** 2) for t in trial]
    assert trial[int(np.argmin(misfit))] == pytest.approx(y0, rel=0.05)
    assert sim.model.rheology.kappa_c == pytest.approx(tau_y)  # phi = 0: tau_y = c


@pytest.mark.parametrize("unyielded", ["rigid", "viscous"])
@pytest.mark.parametrize("water_depth", [0.25, 0.10])
def test_settled_bed_stays_and_carries_buoyant_weight(water_depth, unyielded):
    """Case 5: 1 s of a still saturated bed under still water: the bed surface moves
    less than 0.25 dp and p' = (rho_sat - rho_w) g (z_top - z) within 10 % below the
    top two layers, for two water depths, with either treatment of unyielded sediment
    (rigid: nothing in a still bed yields, so every sediment particle stays held)."""
    over = [f"water_layer.depth={water_depth}", f"sediment.unyielded={unyielded}"]
    sim0 = Simulation(load_scene("settled_bed", over))
    dp = sim0.model.dp
    top0 = surface_profile(sim0.p, dp, 0.5)
    sim, rec, _ = run_scene("settled_bed", over)
    p = sim.p
    assert np.abs(surface_profile(p, dp, 0.5) - top0).max() < 0.25 * dp
    z_top = sim.scene.get("sediment_layer.thickness")
    s = sediment(p)
    expected = (sim.model.rho0[SEDIMENT] - 1000.0) * 9.81 * (z_top - p.z[s])
    deep = (z_top - p.z[s]) > 2 * dp
    rel = np.abs(p.p_eff[s][deep] / expected[deep] - 1.0)
    assert rel.max() < 0.10
    mass = series(rec, "sediment_mass")
    assert np.all(mass == mass[0])
    assert series(rec, "n_suspended").max() == 0
    assert np.nanmax(np.abs(np.asarray(rec.profiles["scour_depth"]))) < 0.25 * dp
    assert series(rec, "deep_bed_displacement").max() < 0.05 * dp  # no creep when still
    held = series(rec, "n_held")
    assert np.all(held == (s.sum() if unyielded == "rigid" else 0))


def test_dry_bed_effective_pressure_is_total_pressure():
    """Without water p' equals the total pressure (clamped at zero)."""
    raw = {"tank": {"length": 0.3, "height": 0.15},
           "fluid": {"bed": {"phase": "sediment", "x": [0.0, 0.3], "z": [0.0, 0.1]}},
           "resolution": {"dp": 0.01}, "time": {"t_end": 0.05, "output_interval": 0.05}}
    sim = Simulation(Scene(raw, "dry"))
    sim.run(0.05, 0.05, progress=False)
    sim.evaluate()  # p' of the current pressures
    s = sediment(sim.p)
    assert np.array_equal(sim.p.p_eff[s], np.maximum(sim.p.press[s], 0.0))
    assert sim.model.rho0[SEDIMENT] == pytest.approx(0.6 * 1540.0)  # dry bulk density


def face_angle(p, dp, height, crest):
    """Angle (deg) of a line fitted to the sediment surface between 20 % and 80 % of
    the slope height, right of the crest."""
    top = surface_profile(p, dp, 0.6)
    xc = (np.arange(len(top)) + 0.5) * dp
    face = (top > 0.2 * height) & (top < 0.8 * height) & (xc > crest)
    assert face.sum() >= 3, "too few columns on the face to fit its angle"
    return math.degrees(math.atan(-np.polyfit(xc[face], top[face], 1)[0]))


def test_submerged_slope_steeper_than_friction_angle_fails_and_flattens():
    """Case 6 (failing half), viscous unyielded material, default mu0 = 1000 mu_B: at
    phi + 15 deg the face fails and flattens to the friction angle within 1 s (face angle
    at 1 s within 5 deg of phi or gentler; measured 31 deg at dp = 0.01 and 26 deg at
    dp = 0.005)."""
    phi = 31.0
    over = [f"slope.angle_deg={phi + 15}", "sediment.unyielded=viscous"]
    sim, rec, _ = run_scene("submerged_slope", over, dp=0.01)
    height, crest = (sim.scene.get(k) for k in ("slope.height", "slope.crest"))
    assert sim.scene.get("sediment.friction_angle_deg") == phi
    assert face_angle(sim.p, 0.01, height, crest) < phi + 5.0
    mass = series(rec, "sediment_mass")
    assert np.all(mass == mass[0])


def _slope_moved(over, dp=0.01):
    """Largest change of the column-wise sediment surface over the scene's 1 s."""
    top0 = surface_profile(Simulation(load_scene("submerged_slope", over, dp=dp)).p, dp, 0.6)
    sim, rec, _ = run_scene("submerged_slope", over, dp=dp)
    mass = series(rec, "sediment_mass")
    assert np.all(mass == mass[0])
    return np.abs(surface_profile(sim.p, dp, 0.6) - top0).max(), sim


def test_rigid_unyielded_slope_gentler_than_friction_angle_stands():
    """Case 6 (standing half) with sediment.unyielded = rigid and the default mu0 =
    1000 mu_B: phi - 10 deg, 1 s: the surface moves less than 0.5 dp (measured 0)."""
    moved, _ = _slope_moved(["slope.angle_deg=21", "sediment.unyielded=rigid"])
    assert moved < 0.5 * 0.01


def test_rigid_unyielded_slope_steeper_than_friction_angle_lets_go():
    """With sediment.unyielded = rigid the phi + 15 deg face is released down to its
    repose surface and flattens by more than 5 deg in 1 s (measured 46 -> 37.6 deg at
    dp = 0.01, where the 0.08 m slope is 8 particles tall; 32.3 deg at dp = 0.005, the
    slow test below)."""
    _, sim = _slope_moved(["slope.angle_deg=46", "sediment.unyielded=rigid"])
    height, crest = (sim.scene.get(k) for k in ("slope.height", "slope.crest"))
    assert face_angle(sim.p, 0.01, height, crest) < 46.0 - 5.0


@pytest.mark.slow
def test_rigid_unyielded_slope_case_6_at_dp_0005():
    """Case 6, both halves, with sediment.unyielded = rigid at dp = 0.005 (16 particles
    over the slope height): phi + 15 deg flattens to within 5 deg of phi in 1 s (measured
    32.3 deg), phi - 10 deg moves less than 0.5 dp (measured 0.07 dp)."""
    dp = 0.005
    _, sim = _slope_moved(["slope.angle_deg=46", "sediment.unyielded=rigid"], dp=dp)
    height, crest = (sim.scene.get(k) for k in ("slope.height", "slope.crest"))
    assert face_angle(sim.p, dp, height, crest) < 31.0 + 5.0
    moved, _ = _slope_moved(["slope.angle_deg=21", "sediment.unyielded=rigid"], dp=dp)
    assert moved < 0.5 * dp


def test_rigid_unyielded_bed_does_not_creep_under_the_surge():
    """sediment.unyielded = rigid, study tank without barrier, dp = 0.02, 2 s: the lower
    half of the bed moves less than a quarter dp (the viscous option moves it ~40 mm,
    see test_stability's long run); masses exact; the bed still scours."""
    sim, rec, _ = run_scene("study_case", ["barrier.height=0", "sediment.unyielded=rigid"],
                            dp=0.02, t_end=2.0)
    assert series(rec, "deep_bed_displacement").max() < 0.25 * 0.02
    assert series(rec, "max_scour_depth").max() > 0.02
    assert series(rec, "n_held")[0] > 0
    for key in ("water_mass", "sediment_mass"):
        m = series(rec, key)
        assert np.all(m == m[0])
    assert series(rec, "n_outside").max() == 0


@pytest.mark.slow
def test_submerged_slope_gentler_than_friction_angle_stands_with_stiff_plateau():
    """Case 6 (standing half), viscous unyielded material: the Cross plateau mu0 sets the
    creep (rate ~ tau / mu0): with mu0 = 10^4 mu_B the slope stands (with the default
    1000 mu_B it creeps about 1.7 dp in 1 s: the xfail below)."""
    moved, _ = _slope_moved(["slope.angle_deg=21", "sediment.mu0_factor=10000",
                             "sediment.unyielded=viscous"])
    assert moved < 0.5 * 0.01


@pytest.mark.xfail(strict=True, reason="regularised unyielded material creeps at ~tau/mu0: "
                   "with mu0 = 1000 mu_B the phi - 10 deg slope moves ~1.7 dp in 1 s")
def test_submerged_slope_gentler_stands_with_viscous_unyielded_default_mu0():
    moved, _ = _slope_moved(["slope.angle_deg=21", "sediment.unyielded=viscous"])
    assert moved < 0.5 * 0.01


def _rigid_bed_variant(raw):
    """The same dam break with the erodible bed replaced by a rigid floor."""
    rigid = copy.deepcopy(raw)
    bed = rigid["fluid"].pop("bed")
    rigid["solids"] = {"floor": {"x": bed["x"], "z": bed["z"]}}
    rigid.pop("sediment", None)
    return rigid


@pytest.mark.parametrize("unyielded", ["viscous", "rigid"])
def test_erodible_dam_break_runs_conserves_and_erodes(unyielded):
    """Case 7: runs to 0.75 s, masses exact, erosion at the dam site, front slower than
    over a rigid bed with the same water column; outputs at 0.25, 0.5, 0.75 s; with
    either treatment of unyielded sediment."""
    dp = 0.01
    raw = yaml.safe_load(resolve_path("erodible_dam_break_fc").read_text())
    raw["resolution"]["dp"] = dp
    raw.setdefault("sediment", {})["unyielded"] = unyielded
    results = {}
    for name, scene_raw in (("erodible", raw), ("rigid", _rigid_bed_variant(raw))):
        sim = Simulation(Scene(scene_raw, name))
        rec = Recorder(sim)
        sim.run(0.75, 0.05, on_output=rec.sample, progress=False)
        results[name] = (sim, rec)
    sim, rec = results["erodible"]
    t = series(rec, "time")
    for instant in (0.25, 0.5, 0.75):
        assert np.any(np.isclose(t, instant))
    for key in ("water_mass", "sediment_mass"):
        m = series(rec, key)
        assert np.all(m == m[0])
    assert series(rec, "n_outside").max() == 0
    x = rec.x
    dam = sim.scene.get("reservoir.length")
    scour = np.asarray(rec.profiles["scour_depth"])[-1]
    near_dam = np.abs(x - dam) < 0.1
    assert np.nanmax(scour[near_dam]) > dp  # the bed at the dam site is eroded
    front_erodible = series(rec, "front_position")[-1]
    front_rigid = series(results["rigid"][1], "front_position")[-1]
    assert front_erodible < front_rigid


@pytest.mark.parametrize("unyielded", ["rigid", "viscous"])
@pytest.mark.parametrize("height", [0.1, 0.0])
def test_study_case_short_run_is_sound(height, unyielded):
    """study_case with the tallest barrier and without one, 0.6 s at dp = 0.02 (the full
    2 s runs are slow-marked), with either treatment of unyielded sediment: no NaN,
    nothing through a wall, masses exact."""
    _check_study_case(height, t_end=0.6, extra=[f"sediment.unyielded={unyielded}"])


@pytest.mark.slow
@pytest.mark.parametrize("height", [0.1, 0.0])
def test_study_case_full_run_is_sound(height):
    _check_study_case(height, t_end=2.0)


def _check_study_case(height, t_end, extra=()):
    sim, rec, _ = run_scene("study_case", [f"barrier.height={height}", *extra], dp=0.02,
                            t_end=t_end)
    has_barrier = "barrier" in sim.geometry.solids
    assert has_barrier == (height > 0)
    assert series(rec, "n_outside").max() == 0
    for key in ("water_mass", "sediment_mass"):
        m = series(rec, key)
        assert np.all(m == m[0])
    for key in ("max_scour_depth", "kinetic_energy", "front_position"):
        assert np.all(np.isfinite(series(rec, key)))
    assert np.all(np.isfinite(sim.p.x)) and np.all(np.isfinite(sim.p.z))
    assert front_position(sim.p.x[sim.p.is_fluid & (sim.p.phase == 0)], 2 * sim.model.h) \
        <= sim.scene.get("tank.length")


@pytest.mark.parametrize("override, parameter", [
    ("barrier.length=0.6", "barrier.length"),  # longer than the apron
    ("barrier.height=-0.02", "barrier.height"),
    ("apron.length=2.0", "apron.length"),  # reaches the end wall
])
def test_study_case_rejects_bad_combinations(override, parameter):
    with pytest.raises(InputError) as err:
        load_scene("study_case", [override])
    assert err.value.parameter == parameter


def test_no_barrier_means_no_barrier_particles():
    with_b = Simulation(load_scene("study_case", ["barrier.height=0.05"], dp=0.025))
    without = Simulation(load_scene("study_case", ["barrier.height=0"], dp=0.025))
    assert "barrier" not in without.geometry.solids
    assert with_b.p.n > without.p.n
    x0, x1, z0, z1 = with_b.geometry.solids["barrier"]
    assert math.isclose(z1 - z0, 0.05)
