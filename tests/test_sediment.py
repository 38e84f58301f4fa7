"""Sediment-phase verification cases of docs/model.md section 9 (4-7) and the study scene."""

import copy
import functools
import math

import numpy as np
import pytest
import yaml
from conftest import run_scene, series
from helpers import mpm_bulk_flux_pvc

from dam_scour.diagnostics import Recorder, front_position
from dam_scour.engine.simulation import Simulation
from dam_scour.errors import InputError
from dam_scour.phases import SEDIMENT
from dam_scour.scene import Scene, apply_override, load_scene, resolve_path
from dam_scour.sediment.yielding import RELEASES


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
    5 % of y0 = tau_y / (rho F) (5 %: the plug edge is resolved to half a dp of the 10
    across the gap, and the Cross plateau shears the plug slightly). D = 10 dp, the
    default Cross plateau mu0 = 1000 mu_B."""
    sim, _, _ = run_scene("bingham_plug", ["resolution.dp=channel.gap / 10"])
    assert sim.scene.get("sediment.mu0_factor") == 1000.0  # the default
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
    assert sim.model.rheology.yield_intercept == pytest.approx(tau_y)  # phi = 0: c


# each water depth and each treatment of unyielded sediment once in the default run;
# the other two pairings with -m slow
@pytest.mark.parametrize("water_depth, unyielded", [
    (0.25, "rigid"), (0.10, "viscous"),
    pytest.param(0.25, "viscous", marks=pytest.mark.slow),
    pytest.param(0.10, "rigid", marks=pytest.mark.slow)])
def test_settled_bed_stays_and_carries_buoyant_weight(water_depth, unyielded):
    """Case 5: 1 s of a still saturated bed under still water: the bed surface moves
    less than 0.25 dp and p' = (rho_sat - rho_w) g (z_top - z) within 10 % below the
    top two layers, for two water depths, with either treatment of unyielded sediment
    (rigid: nothing in a still bed yields, so every sediment particle stays held). The
    buoyant weight is worked from the published grain, not read from the model: the
    PVC of Fraccarollo & Capart (2002), rho_s = 1540 kg/m3, n = 0.40, so
    rho_sat - rho_w = (1 - n)(rho_s - rho_w) = 324 kg/m3."""
    over = [f"water_layer.depth={water_depth}", f"sediment.unyielded={unyielded}"]
    sim0 = Simulation(load_scene("settled_bed", over))
    dp = sim0.model.dp
    top0 = surface_profile(sim0.p, dp, 0.5)
    sim, rec, _ = run_scene("settled_bed", over)
    p = sim.p
    assert np.abs(surface_profile(p, dp, 0.5) - top0).max() < 0.25 * dp
    z_top = sim.scene.get("sediment_layer.thickness")
    s = sediment(p)
    buoyant = (1.0 - 0.40) * (1540.0 - 1000.0)
    assert sim.model.rho0[SEDIMENT] - 1000.0 == pytest.approx(buoyant)  # the model agrees
    expected = buoyant * 9.81 * (z_top - p.z[s])
    deep = (z_top - p.z[s]) > 2 * dp
    rel = np.abs(p.p_eff[s][deep] / expected[deep] - 1.0)
    assert rel.max() < 0.10
    mass = series(rec, "sediment_mass")
    assert np.all(mass == mass[0])
    assert series(rec, "n_outside").max() == 0  # the companion: nothing through a wall
    assert series(rec, "n_suspended").max() == 0
    assert series(rec, "n_settling_exchanges").max() == 0  # nothing in a bed settles
    assert np.nanmax(np.abs(np.asarray(rec.profiles["scour_depth"]))) < 0.25 * dp
    assert series(rec, "deep_bed_displacement").max() < 0.05 * dp  # no creep when still
    held = series(rec, "n_held")
    assert np.all(held == (s.sum() if unyielded == "rigid" else 0))


def test_dry_bed_effective_pressure_matches_the_sph_pressure_at_rest():
    """Without water p' is the bulk overburden rho_dry g (z_s - z); in a still dry bed
    the SPH pressure carries the same weight, so below the top two layers the two agree
    (median within 5 %: the pressure's lattice and acoustic noise; the p' formula itself
    is exact, test_rheology)."""
    raw = {"tank": {"length": 0.3, "height": 0.15},
           "fluid": {"bed": {"phase": "sediment", "x": [0.0, 0.3], "z": [0.0, 0.1]}},
           "resolution": {"dp": 0.01}, "time": {"t_end": 0.1, "output_interval": 0.05}}
    sim = Simulation(Scene(raw, "dry"))
    sim.run(0.1, 0.05, progress=False)
    sim.evaluate()  # p' of the current state
    s = sediment(sim.p)
    assert sim.model.rho0[SEDIMENT] == pytest.approx(0.6 * 1540.0)  # dry bulk density
    deep = s & (sim.p.z < 0.1 - 2 * 0.01)
    ratio = sim.p.p_eff[deep] / sim.p.press[deep]
    assert np.median(ratio) == pytest.approx(1.0, abs=0.05)
    assert np.all(sim.p.p_eff[s & (sim.p.z > 0.1)] == 0.0)


def face_angle(p, dp, height, crest):
    """Angle (deg) of a line fitted to the sediment surface between 20 % and 80 % of
    the slope height, right of the crest, on the face itself: the columns from the
    crest up to the first one lower than 20 % of the height (grains that ran out far
    along the floor are not the face)."""
    top = surface_profile(p, dp, 0.6)
    xc = (np.arange(len(top)) + 0.5) * dp
    low = np.nonzero((top <= 0.2 * height) & (xc > crest))[0]
    toe = xc[low[0]] if len(low) else np.inf
    face = (top > 0.2 * height) & (top < 0.8 * height) & (xc > crest) & (xc < toe)
    assert face.sum() >= 3, "too few columns on the face to fit its angle"
    return math.degrees(math.atan(-np.polyfit(xc[face], top[face], 1)[0]))


PHI = 31.0
# the band a failed face must come to rest in, at dp = 0.005 (16 particles over the
# 0.08 m face). Above phi + 2 deg: a face left steeper than phi by more than the
# lattice's angle resolution (one particle over the ~10 particles of the fitted 20-80 %
# of the height is ~ 2 deg at 30 deg). Below phi - 7 deg: released material runs out
# with its momentum and is held only once slow, so it may stop gentler than phi, but
# not gentler than 26.3 deg, the slope that the weakest reading of the same friction
# angle (the plane-strain Drucker-Prager cone, arctan(3 alpha_phi)) holds, less 2 deg
# of lattice resolution. At dp = 0.01 (8 particles) 10-16 particles fail and the angle
# at rest is a lattice figure (23-36 deg), so the rest tests run at 0.005.
REST_BAND = (PHI - 7.0, PHI + 2.0)


def _slope_run(angle, dp=0.01, t_end=1.5, dry=False, extra=()):
    """The submerged_slope scene (or its dry copy) run for t_end; returns the run, its
    recorder and the surface profile at the start."""
    raw = yaml.safe_load(resolve_path("submerged_slope").read_text())
    raw["parameters"]["slope"]["angle_deg"] = angle
    raw["resolution"]["dp"] = dp
    raw["time"]["t_end"] = t_end
    if dry:  # the same wedge in air
        raw["fluid"].pop("water")
    for item in extra:
        apply_override(raw, *item.split("=", 1))
    scene = Scene(raw, "slope")
    top0 = surface_profile(Simulation(scene).p, dp, 0.6)
    sim = Simulation(scene)
    rec = Recorder(sim)
    sim.run(t_end, 0.05, on_output=rec.sample, progress=False)
    for key in ("sediment_mass",) + (() if dry else ("water_mass",)):
        m = series(rec, key)
        assert np.all(m == m[0])
    assert series(rec, "n_outside").max() == 0  # nothing lost through the walls
    return sim, rec, top0


def _at_rest(rec):
    """The sediment has come to rest: its momentum at the end is under 5 % of its peak."""
    carried = series(rec, "sediment_momentum_abs")
    return carried.max() > 0 and carried[-1] < 0.05 * carried.max()


def test_face_steeper_than_phi_fails_and_comes_to_rest_near_phi():
    """Case 6 (failing half), unyielded = rigid, dp = 0.005: a phi + 15 deg face under
    water, leaning on the upstream wall and ending on the floor, fails, comes to rest
    within 2.5 s (held again) and its angle at rest lies in REST_BAND. The tank is cut
    to 0.35 m and the water to 0.11 m (3 cm over the crest): a face at rest no gentler
    than the band's low side ends by crest + height / tan(24 deg) = 0.23 m, so the
    scene's further 0.25 m of tank and 4 cm of water take no part and only cost time."""
    sim, rec, _ = _slope_run(PHI + 15.0, dp=0.005, t_end=2.5,
                             extra=("tank.length=0.35", "water_layer.depth=0.11"))
    height, crest = (sim.scene.get(k) for k in ("slope.height", "slope.crest"))
    assert sim.scene.get("sediment.friction_angle_deg") == PHI
    assert series(rec, "n_releases")[-1] > 0 and series(rec, "n_holds")[-1] > 0
    assert _at_rest(rec)
    angle = face_angle(sim.p, 0.005, height, crest)
    assert REST_BAND[0] <= angle <= REST_BAND[1], angle
    # run.nc's face diagnostic: the built face at the start, within the lattice's
    # staircase (each end of the 25 mm width off the face by up to dp / 2), then under
    # phi + 10 deg at rest, the yardstick of a face that cannot stand, and no gentler
    # than the band the whole face rests in (the steepest stretch of a face is at least
    # as steep as the face; measured 37.5 deg against the face's angle in the band)
    steepest = series(rec, "steepest_face_angle")
    tan0, stair = math.tan(math.radians(PHI + 15.0)), 0.005 / 0.025
    assert math.degrees(math.atan(tan0 - stair)) <= steepest[0] <= math.degrees(
        math.atan(tan0 + stair)), steepest[0]
    assert REST_BAND[0] <= steepest[-1] < PHI + 10.0, steepest[-1]


def test_face_diagnostic_reads_the_built_slope():
    """The steepest bed face (diagnostics.steepest_face over 30 mm) of the submerged
    slope at t = 0, dp = 2.5 mm (no step is run), against the angle it was built with:
    within the staircase of the particle lattice, atan(tan(angle) +- dp / width), for a
    face steeper than phi (46 deg) and one gentler (21 deg). Measured where the built bed
    is thicker than 1.5 times the bed measure's smoothing length: a thinner edge (the
    toe) reads steeper, since
    the kernel-smoothed fraction of a layer thinner than the kernel never reaches its
    0.5 crossing at the layer's top (measured: 28 deg at the toe of the 21 deg face)."""
    from dam_scour.diagnostics import steepest_face

    for angle in (46.0, 21.0):
        raw = yaml.safe_load(resolve_path("submerged_slope").read_text())
        raw["parameters"]["slope"]["angle_deg"] = angle
        raw["resolution"]["dp"] = 0.0025
        sim = Simulation(Scene(raw, "slope"))
        rec = Recorder(sim)
        rec.sample(sim)
        height, crest = (sim.scene.get(k) for k in ("slope.height", "slope.crest"))
        t = math.tan(math.radians(angle))
        built = np.clip(height - (rec.x - crest).clip(0.0) * t, 0.0, None)
        thick = built > 1.5 * sim.scene.get("bed.smoothing_length")
        got, _ = steepest_face(rec.profiles["bed_elevation"][0], rec.x, thick, 12)
        stair = 0.0025 / 0.03
        assert math.degrees(math.atan(t - stair)) <= got <= math.degrees(
            math.atan(t + stair)), (angle, got)


def _mound(current):
    """A PVC mound with vertical faces, 8 cm long and 4 cm high, on a 4 cm bed in a
    periodic channel under 10 cm of water flowing at `current` m/s from t = 0, under
    sediment.face_rules = particle_scale (the smoothed default leaves narrow faces and
    pins faces under a weak current: the measured figures below, "before") (a body
    force of 0.004 m/s2 keeps it going); 1 s at dp = 5 mm. Returns the steepest face of
    the bed measure over 25 mm on the lee side (downstream of the crest) and on the
    stoss side, and the largest bed shear stress over tau_c seen at any output."""
    from dam_scour.diagnostics import steepest_face

    raw = {"tank": {"length": 0.4, "height": 0.2, "periodic_x": True},
           "sediment": {"material": "pvc", "unyielded": "rigid",
                        "face_rules": "particle_scale"},
           "fluid": {"bed": {"phase": "sediment", "x": [0.0, 0.4], "z": [0.0, 0.04]},
                     "water": {"phase": "water", "x": [0.0, 0.4], "z": [0.04, 0.14],
                               "velocity_x": current},
                     "mound": {"phase": "sediment", "x": [0.15, 0.23], "z": [0.04, 0.08]}},
           "physics": {"body_force_x": 0.004 if current else 0.0},
           "resolution": {"dp": 0.005}, "time": {"t_end": 1.0, "output_interval": 0.1}}
    sim = Simulation(Scene(raw, "mound"))
    rec = Recorder(sim)
    drive = []

    def sample(s):
        rec.sample(s)
        drive.append(np.nanmax(s.sediment.columns["tau_b"]) / s.model.rheology.critical_stress)
    sim.run(1.0, 0.1, on_output=sample, progress=False)
    m = series(rec, "sediment_mass")
    assert np.all(m == m[0]) and series(rec, "n_outside").max() == 0
    zb, x = np.asarray(rec.profiles["bed_elevation"][-1]), rec.x
    lee, _ = steepest_face(zb, x, (x > 0.19) & (x < 0.32), 5)
    stoss, _ = steepest_face(zb, x, (x > 0.08) & (x < 0.19), 5)
    return lee, stoss, max(drive)


# A face at rest stands at the friction angle (REST_BAND, as the whole-face fit above);
# the steepest 25 mm of the bed measure reads a built face within atan(tan +- dp / 25 mm)
# (test_face_diagnostic_reads_the_built_slope), so the band widens by that staircase
MOUND_BAND = tuple(math.degrees(math.atan(math.tan(math.radians(a)) + s * 0.2))
                   for a, s in zip(REST_BAND, (-1.0, 1.0), strict=True))


def test_vertical_faces_of_a_mound_fail_to_phi_in_still_water():
    """Both 90 deg faces of the mound fail and come to stand in MOUND_BAND within 1 s
    (measured 35.8 deg; 41.8 with the default face rules)."""
    lee, stoss, drive = _mound(0.0)
    assert drive < 0.01  # no current
    assert MOUND_BAND[0] <= lee <= MOUND_BAND[1] and MOUND_BAND[0] <= stoss <= MOUND_BAND[1], (
        lee, stoss)


def test_a_face_fails_under_a_current_below_the_shields_stress():
    """The same mound under a 0.15 m/s current whose bed shear stress stays below the
    Shields stress (checked), so that the flow carries no grain: the lee face fails to
    MOUND_BAND as in still water (measured 36.4 deg). The bed-load limit once pinned it
    (the law's flux, and so its speed limit, is 0 below the threshold: 43.9 deg). The
    stoss face is not asserted: the water shears the released grains up it (the
    mixture's viscous coupling acts below the Shields stress too; measured 39.7 deg,
    46.9 at 0.2 m/s; docs/sediment_model.md, limits)."""
    lee, _, drive = _mound(0.15)
    assert 0.3 < drive < 1.0  # a current the hold's band sees, below the threshold
    assert MOUND_BAND[0] <= lee <= MOUND_BAND[1], lee


def test_dry_face_steeper_than_phi_comes_to_rest_near_phi():
    """The same face in air (dp = 0.005): with no water to slow it, released material
    is stopped by the Coulomb friction of sliding (sediment/yielding.py) and held; at rest
    within 2.5 s, its angle in REST_BAND. Without that friction (sediment.stopping =
    none) it crept on at the released viscosity and ran out to ~12 deg."""
    sim, rec, _ = _slope_run(PHI + 15.0, dp=0.005, t_end=2.5, dry=True)
    height, crest = (sim.scene.get(k) for k in ("slope.height", "slope.crest"))
    assert series(rec, "n_releases")[-1] > 0 and series(rec, "n_holds")[-1] > 0
    assert _at_rest(rec)
    angle = face_angle(sim.p, 0.005, height, crest)
    assert REST_BAND[0] <= angle <= REST_BAND[1], angle


def test_a_dry_floor_is_floor_and_an_apron_stays_a_wall():
    """The column floors of the skeleton: beyond a dry wedge (no fluid there at t = 0)
    the tank floor is floor, so sediment running out onto it is bed; a solid above the
    floor (the study's apron and barrier, dry at t = 0) and the side walls stay walls."""
    raw = yaml.safe_load(resolve_path("submerged_slope").read_text())
    raw["fluid"].pop("water")
    raw["resolution"]["dp"] = 0.01
    sim = Simulation(Scene(raw, "dry"))
    wedge_toe = sim.scene.get("slope.crest") + 0.08 / math.tan(math.radians(21.0))
    beyond = (np.arange(sim.sediment.n_columns) + 0.5) * 0.01 > wedge_toe + 0.01
    floor = sim.sediment.column_floor
    assert np.all(floor[beyond][:-1] == 0.0) and np.isinf(floor[-1])
    study = Simulation(load_scene("study_case", ["resolution.dp=0.025", "barrier.height=0.05"]))
    xc = (np.arange(study.sediment.n_columns) + 0.5) * 0.025
    apron = (xc > 1.0) & (xc < 1.5)  # dam.x to the apron's end: dry solid at z = 0.1
    assert np.all(np.isinf(study.sediment.column_floor[apron]))
    assert np.all(np.isfinite(study.sediment.column_floor[(xc < 1.0) | ((xc > 1.5) & (xc < 3.0))]))


def test_dry_face_steeper_than_phi_fails():
    """In air the phi + 15 deg face fails too (released and flattened by over 5 deg)."""
    sim, rec, _ = _slope_run(PHI + 15.0, t_end=1.0, dry=True)
    height, crest = (sim.scene.get(k) for k in ("slope.height", "slope.crest"))
    assert series(rec, "n_releases")[-1] > 0
    assert face_angle(sim.p, 0.01, height, crest) < PHI + 15.0 - 5.0


@pytest.mark.parametrize("dry", [False, True])
def test_face_gentler_than_phi_stands(dry):
    """Case 6 (standing half): phi - 3 deg stands (the surface moves less than 0.5 dp,
    nothing is released) in the same scene in which the face above fails and runs out,
    under water and in air."""
    sim, rec, top0 = _slope_run(PHI - 3.0, t_end=0.5, dry=dry)
    moved = np.abs(surface_profile(sim.p, 0.01, 0.6) - top0).max()
    assert moved < 0.5 * 0.01
    assert series(rec, "n_releases")[-1] == 0


def test_submerged_slope_with_viscous_unyielded_material_fails():
    """unyielded = viscous (the Cross plateau, no hold): the phi + 15 deg face fails
    and flattens by more than 5 deg in 1 s."""
    sim, rec, _ = _slope_run(PHI + 15.0, t_end=1.0, extra=["sediment.unyielded=viscous"])
    height, crest = (sim.scene.get(k) for k in ("slope.height", "slope.crest"))
    assert face_angle(sim.p, 0.01, height, crest) < PHI + 15.0 - 5.0


def test_rigid_unyielded_bed_does_not_creep_under_the_surge():
    """sediment.unyielded = rigid, study tank without barrier, dp = 0.02, 2 s: the lower
    half of the bed moves less than a quarter dp (the viscous option moves it ~40 mm,
    see test_stability's long run); masses exact; the bed still scours, by more than one
    dp: the companion check that the held bed is not simply frozen. One dp, not two:
    with the bed-load limit the sheared layer carries less than a particle per surge
    (docs/sediment_model.md), and one dp is still 40 x the bed measure's 0.5 mm
    accuracy (tests/test_bed_measure.py), so a bed that did not erode cannot pass."""
    sim, rec, _ = run_scene("study_case", ["barrier.height=0", "sediment.unyielded=rigid"],
                            dp=0.02, t_end=2.0)
    assert series(rec, "deep_bed_displacement").max() < 0.25 * 0.02
    assert series(rec, "max_scour_depth_history").max() > 0.02
    assert series(rec, "n_held")[0] > 0
    for key in ("water_mass", "sediment_mass"):
        m = series(rec, key)
        assert np.all(m == m[0])
    assert series(rec, "n_outside").max() == 0


@pytest.mark.xfail(strict=True, reason="regularised unyielded material creeps at ~tau/mu0: "
                   "with mu0 = 1000 mu_B a slope gentler than phi moves ~1.7 dp in 1 s")
def test_submerged_slope_gentler_stands_with_viscous_unyielded_default_mu0():
    sim, _, top0 = _slope_run(PHI - 10.0, t_end=1.0, extra=["sediment.unyielded=viscous"])
    assert np.abs(surface_profile(sim.p, 0.01, 0.6) - top0).max() < 0.5 * 0.01


def _skeleton_statistics(sim, rec, dp):
    """(median p' / p'_geo, fraction at p' = 0) of the bed particles more than two
    layers below the bed surface of the bed measure (sediment/bed.py, an independent
    0.5-crossing of the kernel-smoothed sediment fraction): p'_geo = rho' g (z_b - z)."""
    p = sim.p
    zb = np.asarray(rec.profiles["bed_elevation"][-1])
    k = np.clip((p.x / rec.dp).astype(int), 0, len(zb) - 1)
    depth = zb[k] - p.z
    deep = sediment(p) & (p.cv >= 0.5) & np.isfinite(depth) & (depth > 2 * dp)
    # the PVC's buoyant bulk density by hand (materials: rho_s = 1540, n = 0.40):
    # rho_sat - rho_w = (1 - n)(rho_s - rho_w) = 324 kg/m3, not the code's value
    geo = (1.0 - 0.40) * (1540.0 - 1000.0) * 9.81 * depth[deep]
    return np.median(p.p_eff[deep] / geo), np.mean(p.p_eff[deep] == 0.0)


@pytest.mark.parametrize("dp", [0.02, 0.0125])
def test_effective_stress_under_the_surge_is_the_overburden(dp):
    """Study case, no barrier, at 1.2 s (the surge over the scour hole), two dp: below
    the top two layers median p' / p'_geo in [0.8, 1.2] and under 2 % of the bed at
    p' = 0 (the issue's bounds: the former pore-pressure estimate gave 83-94 % at zero).
    The bounds are wide because p' follows the column-volume surface smoothed over
    2 cm and p'_geo the bed measure's 0.5 crossing: they differ by a fraction of dp."""
    sim, rec, _ = run_scene("study_case", ["barrier.height=0"], dp=dp, t_end=1.2)
    median, zero = _skeleton_statistics(sim, rec, dp)
    assert 0.8 <= median <= 1.2
    assert zero < 0.02


@pytest.mark.parametrize("bedload", ["meyer_peter_muller", "none"])
def test_hold_neither_flickers_nor_destroys_momentum(bedload):
    """Study case, no barrier, dp = 0.02, 2 s, with and without the bed-load limit:
    fewer than one release or hold per sediment particle per second (the former hold
    toggled ~43 times per particle), and the momentum removed by holds (sum of m |u|)
    under 1 % of the sediment's momentum budget over the run. The flow gave the sediment
    at least the larger of the most it carries at once and the x-momentum the bed-load
    limit's friction took from it, so that larger one is the budget used; without the
    limit it is the first. The bed still scours by more than a particle, so holds and
    releases happen at all."""
    sim, rec, _ = run_scene("study_case", ["barrier.height=0", f"sediment.bedload={bedload}"],
                            dp=0.02, t_end=2.0)
    n_sed = int(sediment(sim.p).sum())
    toggles = series(rec, "n_releases")[-1] + series(rec, "n_holds")[-1]
    assert series(rec, "n_releases")[-1] > 0 and series(rec, "n_holds")[-1] > 0
    assert toggles / n_sed / 2.0 < 1.0
    removed = series(rec, "hold_removed_momentum_abs")[-1]
    carried = series(rec, "sediment_momentum_abs").max()
    friction = abs(series(rec, "bedload_removed_momentum_x")[-1])
    assert (friction > 0.0) == (bedload != "none")
    assert removed < 0.01 * max(carried, friction)
    assert series(rec, "max_scour_depth_history").max() > 0.02


def _rigid_bed_variant(raw):
    """The same dam break with the erodible bed replaced by a rigid floor."""
    rigid = copy.deepcopy(raw)
    bed = rigid["fluid"].pop("bed")
    rigid["solids"] = {"floor": {"x": bed["x"], "z": bed["z"]}}
    rigid.pop("sediment", None)
    return rigid


@pytest.mark.parametrize("unyielded", [pytest.param("viscous", marks=pytest.mark.slow),
                                       "rigid"])  # the study's treatment by default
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
    # the bed at the dam site is eroded: by more than 4 x the bed measure's accuracy
    # (0.5 mm: the study's equivalence_margin, tests/test_bed_measure.py); not by a particle,
    # since the bed-load limit lets the sheared layer carry less than a whole particle
    # (7 mm at this dp and 0.75 s; 10 mm at dp = 0.005; 14 mm there without the limit)
    assert np.nanmax(scour[near_dam]) > 0.002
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
    for key in ("max_scour_depth_history", "kinetic_energy", "front_position"):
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


@pytest.mark.parametrize("cover", ["[0.8, 0.2]", "[0.5, 0.5]", "[-0.1, 0.5]", "[0.2, 1.5]"])
def test_a_shear_cover_ramp_outside_zero_to_one_is_refused(cover):
    with pytest.raises(InputError) as err:
        Simulation(load_scene("study_case", [f"sediment.shear_cover={cover}"], dp=0.025))
    assert err.value.parameter == "sediment.shear_cover"


def test_no_barrier_means_no_barrier_particles():
    with_b = Simulation(load_scene("study_case", ["barrier.height=0.05"], dp=0.025))
    without = Simulation(load_scene("study_case", ["barrier.height=0"], dp=0.025))
    assert "barrier" not in without.geometry.solids
    assert with_b.p.n > without.p.n
    x0, x1, z0, z1 = with_b.geometry.solids["barrier"]
    assert math.isclose(z1 - z0, 0.05)


def _channel(acceleration, dp=0.01, t_end=0.5, bedload="none", on_output=None,
             scope="near_bed", output_interval=0.05, **sediment_keys):
    """A periodic channel: a 0.05 m PVC bed under 0.10 m of water pushed along x by a
    body force (the flow speeds up as ~ acceleration x t)."""
    raw = {"tank": {"length": 0.2, "height": 0.2, "periodic_x": True},
           "sediment": {"material": "pvc", "unyielded": "rigid", "bedload": bedload,
                        "bedload_scope": scope, **sediment_keys},
           "fluid": {"bed": {"phase": "sediment", "x": [0.0, 0.2], "z": [0.0, 0.05]},
                     "water": {"phase": "water", "x": [0.0, 0.2], "z": [0.05, 0.15]}},
           "physics": {"body_force_x": acceleration},
           "resolution": {"dp": dp},
           "time": {"t_end": t_end, "output_interval": output_interval}}
    sim = Simulation(Scene(raw, "channel"))
    rec = Recorder(sim)

    def sample(s):
        rec.sample(s)
        if on_output is not None:
            on_output(s)
    sim.run(t_end, output_interval, on_output=sample, progress=False)
    return sim, rec


def _channel_fluxes(reference, bedload, dp=0.01, **keys):
    """(bulk sediment flux per unit width, reference(sim, tau_b of the bed columns)) at
    t = 0.6 to 0.8 s (every 0.05 s) of the channel pushed at 1 m/s2: tau_b rises from 2.9
    to 5 Pa, below the strength at a dp = 0.01 particle's bottom (tau_c + tan(phi) rho' g
    dp = 19.9 Pa), so the flow shears a grain layer thinner than one particle."""
    out = []

    def sample(s):
        if s.t < 0.575:
            return
        p = s.p
        sed = sediment(p)
        flux = np.sum(p.mass[sed] / p.rho[sed] * p.vx[sed]) / 0.2
        tau = s.sediment.columns["tau_b"][np.isfinite(s.sediment.columns["surface"])]
        out.append((flux, reference(s, tau)))  # the columns' mean: per unit width
    _channel(1.0, dp=dp, t_end=0.8, bedload=bedload, on_output=sample, **keys)
    return np.array(out)


def _bed_flux_against_mpm(bedload, dp):
    """The channel's flux beside MPM's bulk flux of its bed stress, written out in
    tests/helpers.py."""
    return _channel_fluxes(
        lambda s, tau: mpm_bulk_flux_pvc(tau, s.model.rheology.critical_stress).mean(),
        bedload, dp)


@pytest.mark.parametrize("dp", [0.01, 0.005])
def test_bed_load_flux_is_meyer_peter_mueller_at_every_dp(dp):
    """With sediment.bedload = meyer_peter_muller the sediment flux of a channel flow in
    the bed-load regime is the MPM flux of its bed stress at both dp (measured 0.997-0.998
    of it). This checks that the limit sets the flux in the time loop, whatever dp (the
    limit imposes MPM: it is no evidence that MPM is right). Band [0.85, 1.05]: the limit
    caps the speed, so only the stress changing between the evaluation that set the cap
    and the sample (under 1 % a step here) could lift the flux above MPM; below, the flow
    must drive the grains nearly to the limit, else the flux would again depend on how
    fast a dp-thick particle is dragged."""
    fluxes = _bed_flux_against_mpm("meyer_peter_muller", dp)
    assert len(fluxes) == 5 and np.all(fluxes[:, 1] > 0.0)
    ratio = fluxes[:, 0] / fluxes[:, 1]
    assert np.all((ratio > 0.85) & (ratio < 1.05)), ratio


def test_without_the_bed_load_limit_a_whole_particle_moves_at_the_flow_s_speed():
    """The companion of the test above: without the limit the released top particle, dp
    thick, moves with the flow and the flux is several times MPM's (measured 8.5 x at
    0.6 s falling to 4.2 x at 0.8 s at dp = 0.01, about half of that at 0.005: the flux
    scales with dp). More than 2 x is asked: were the limit not what sets the flux above,
    this would fail."""
    fluxes = _bed_flux_against_mpm("none", 0.01)
    assert np.all(fluxes[:, 0] > 2.0 * fluxes[:, 1]), fluxes


@pytest.mark.parametrize("bedload, scope", [("meyer_peter_muller", "near_bed"),
                                            ("none", "near_bed"),
                                            ("meyer_peter_muller", "bed")])
def test_flux_split_puts_the_channel_s_bed_load_in_the_class_that_carries_it(bedload,
                                                                            scope):
    """solver.analysis.transport on the channel of the two tests above (dp = 0.01,
    0.6-0.8 s: bed load only, no face, nothing lifted). With the limit the capped class
    carries the flux, within [0.85, 1.05] of MPM by the helper's own formula (the band
    of the flux test above), and every other class under 5 % of it (a grain or two
    jostled off the bed, not a transport route). Without it the same grains fall in the
    uncapped `driven` class, which carries the several-fold flux of the test above, and
    the capped class nothing: the split follows the state, not the scene. The bed scope,
    which does not limit grains lifted off the bed, carries plain bed load the same way.
    """
    from dam_scour.analysis.transport import CLASSES, flux_split

    rows = []

    def sample(s):
        if s.t > 0.575:
            covered = np.isfinite(s.sediment.columns["surface"])
            mpm = mpm_bulk_flux_pvc(s.sediment.columns["tau_b"][covered],
                                    s.model.rheology.critical_stress).mean()
            rows.append((flux_split(s, 0.0, 0.2), mpm))
    _channel(1.0, dp=0.01, t_end=0.8, bedload=bedload, on_output=sample, scope=scope)
    assert len(rows) == 5
    carrier = "bed_load" if bedload != "none" else "driven"
    for split, mpm in rows:
        total = sum(split[f"{c}_flux"] for c in CLASSES)
        if bedload != "none":
            assert 0.85 < split["bed_load_flux"] / mpm < 1.05, split
            assert split["mpm_flux"] == pytest.approx(mpm, rel=1e-9)
        else:
            assert split["driven_flux"] > 2.0 * mpm and split["bed_load_flux"] == 0.0
            assert math.isnan(split["mpm_flux"])
        others = [abs(split[f"{c}_flux"]) for c in CLASSES if c != carrier]
        assert max(others) < 0.05 * total, split


def test_erosion_onset_is_at_the_shields_stress_of_the_grain():
    """A channel flow that speeds up slowly (0.5 m/s2): no bed particle is released while
    the largest column bed stress is below tau_c, and the first releases come as soon as
    it passes tau_c. tau_c is written out here from Soulsby & Whitehouse (1997) for the
    PVC (theta_c = 0.0428, 0.79 Pa), not taken from the code. The outputs, 0.02 s apart,
    see the stress rise by under 15 % of tau_c near the onset, so the last stress without
    a release is above 0.8 tau_c and the first with one below 1.2 tau_c: a threshold 1.5x
    off either way fails one of the two. The stress is the model's own (its wall law), so
    this checks the release rule against that stress, not the stress: the flume check
    (tests/test_flume.py) holds the stress to the flow's momentum balance, and its slow
    onset test reads the onset from the drive of a uniform flow."""
    tau_c = 0.0428 * 540 * 9.81 * 0.0035
    samples = []

    def sample(s):
        cols = s.sediment.columns
        tau = cols["tau_b"][np.isfinite(cols["surface"])].max()
        samples.append((tau, int(s.sediment.hold_tally[RELEASES])))

    _channel(0.5, t_end=0.8, on_output=sample, output_interval=0.02)
    tau, released = np.array(samples).T
    first = int(np.argmax(released > 0))
    assert released[-1] > 0 and first > 0, samples
    assert 0.8 * tau_c < tau[first - 1] and tau[first] < 1.2 * tau_c, \
        samples[first - 1:first + 1]


# -- the closure options (docs/closures.md) -------------------------------------------

@functools.cache  # one channel run per law for the tests below
def _law_fluxes(bedload, **keys):
    """The channel's flux beside the flux of the scene's own law (any bed-load law)."""
    from dam_scour.sediment.bedload_laws import bedload_flux

    def law(s, tau):
        rp = s.model.rheology
        return np.mean([bedload_flux(t, rp.critical_stress, rp.shields_unit,
                                     rp.bedload_form, rp.bedload_coefficient,
                                     rp.bedload_exponent) for t in tau]) * rp.bedload_scale

    return _channel_fluxes(law, bedload, **keys)


@pytest.mark.parametrize("bedload, keys", [("wong_parker", {}), ("nielsen", {}),
                                           ("camenen_larson", {}),
                                           ("meyer_peter_muller",
                                            {"bedload_threshold": "law"})])
def test_each_bed_load_law_reaches_the_time_loop(bedload, keys):
    """The channel's flux under each alternative law is that law's flux of the bed stress,
    within the band of the MPM test above ([0.85, 1.05], same reasons). This checks only
    the implementation (the limit imposes the law); which law is right is what the
    closure study measures against the scour."""
    fluxes = _law_fluxes(bedload, **keys)
    assert len(fluxes) == 5 and np.all(fluxes[:, 1] > 0.0)
    ratio = fluxes[:, 0] / fluxes[:, 1]
    assert np.all((ratio > 0.85) & (ratio < 1.05)), ratio


def test_wong_parker_carries_about_half_the_mpm_flux_in_the_same_channel():
    """Two runs of the channel, MPM and Wong & Parker (2006) on the same threshold: the
    measured fluxes are in the ratio of the laws' coefficients, 3.97 / 8 = 0.50, to within
    the bed stresses of the two runs differing by some per cent (flux ~ stress^1.5):
    band [0.4, 0.6]. The ratio is the one the bed-load speed limit imposes (each law's
    own flux for its stress), so this checks that the limit carries each law through the
    particles, not which law is right: the flume check compares the flux with
    measurements."""
    mpm = _law_fluxes("meyer_peter_muller")[:, 0]
    wong_parker = _law_fluxes("wong_parker")[:, 0]
    ratio = wong_parker / mpm
    assert np.all((ratio > 0.4) & (ratio < 0.6)), ratio


def test_the_published_laws_as_written():
    """Implementation check only: each law's q* at theta = 0.1 and 0.3 against its
    published formula written out here (Meyer-Peter & Mueller 1948, Wong & Parker 2006,
    Nielsen 1992, Camenen & Larson 2005), with its own threshold."""
    from dam_scour.sediment.bedload_laws import LAWS, bedload_flux

    unit = 540.0 * 9.81 * 0.0035
    tc_model = 0.0428
    expected = {
        "meyer_peter_muller": lambda t: 8.0 * (t - 0.047) ** 1.5,
        "wong_parker": lambda t: 3.97 * (t - 0.0495) ** 1.5,
        "nielsen": lambda t: 12.0 * math.sqrt(t) * (t - 0.05),
        "camenen_larson": lambda t: 12.0 * t ** 1.5 * math.exp(-4.5 * tc_model / t),
    }
    for name, law in LAWS.items():
        threshold = (law.theta_c if law.theta_c is not None else tc_model) * unit
        for theta in (0.1, 0.3):
            got = bedload_flux(theta * unit, threshold, unit, law.form, law.coefficient,
                               law.exponent)
            assert got == pytest.approx(expected[name](theta), rel=1e-12), name
        assert bedload_flux(0.5 * threshold, threshold, unit, law.form, law.coefficient,
                            law.exponent) == (0.0 if law.theta_c is not None else
                                              pytest.approx(12.0 * (0.5 * tc_model) ** 1.5
                                                            * math.exp(-9.0)))


@pytest.mark.parametrize("override, parameter", [
    ("sediment.bedload=einstein", "sediment.bedload"),
    ("sediment.bedload_threshold=0.047", "sediment.bedload_threshold"),
    ("sediment.bed_shear=mixing_length", "sediment.bed_shear"),
    ("sediment.drag_coefficient=0", "sediment.drag_coefficient"),
    ("sediment.drag_coefficient=0.5", "sediment.drag_coefficient"),
    ("sediment.bedload_coefficient=-1", "sediment.bedload_coefficient"),
])
def test_a_bad_closure_option_is_one_line_naming_it(override, parameter):
    with pytest.raises(InputError) as err:
        load_scene("study_case", [override])
    assert err.value.parameter == parameter and "\n" not in str(err.value)


def test_a_law_s_own_threshold_is_the_whole_model_s():
    """bedload_threshold = law: the law's fitted theta_c (MPM's 0.047) is the critical
    Shields number of the release as of the flux; with critical_shields given as well,
    one line naming the option."""
    unit = 540.0 * 9.81 * 0.0035
    rp = Simulation(load_scene("study_case", ["sediment.bedload_threshold=law",
                                              "barrier.height=0"], dp=0.025)).model.rheology
    assert rp.critical_stress == pytest.approx(0.047 * unit, rel=1e-3)
    scene = load_scene("study_case", ["sediment.bedload_threshold=law", "barrier.height=0",
                                      "sediment.critical_shields=0.05"], dp=0.025)
    with pytest.raises(InputError) as err:
        Simulation(scene)
    assert err.value.parameter == "sediment.bedload_threshold"


def test_an_exponent_for_a_law_without_one_is_refused():
    scene = load_scene("study_case", ["sediment.bedload=nielsen", "barrier.height=0",
                                      "sediment.bedload_exponent=2"], dp=0.025)
    with pytest.raises(InputError) as err:
        Simulation(scene)
    assert err.value.parameter == "sediment.bedload_exponent"


@pytest.mark.parametrize("dp", [0.01, 0.005, 0.0025])
def test_the_derived_drag_coefficient_reads_a_log_law_flow_as_the_log_law(dp):
    """The conversion of C_D: over a flow with the rough log-law profile u = u*/kappa
    ln(30 eta / k_s) (the standard profile over a rough bed, Soulsby 1997), the quadratic
    drag with the C_D derived from the PVC's roughness and shear_height (0.0078) gives
    rho_w u*^2 within 1 % at every dp (the particles sample the weighted mean of
    ln(eta) over the 1-8 cm range; its midpoint error at dp <= z_ref / 2 is a few
    tenths of a percent). The former C_D, Soulsby's 0.0025 for a depth-mean velocity
    in deep water, reads a third of the stress: the companion that shows the check
    can fail."""
    from test_rheology import _log_law_water

    from dam_scour.sediment.skeleton import bed_shear_stress, log_law_drag_coefficient

    u_star, k_s = 0.05, 2.5 * 0.0035
    x, z, u = _log_law_water(u_star, dp)
    n, ncol = len(x), int(round(0.3 / dp))

    def tau(c_d):
        cols = [np.zeros(ncol) for _ in range(4)]
        bed_shear_stress(x, z, u, np.zeros(n), np.full(n, 1000.0 * dp * dp),
                         np.full(n, 1000.0), np.zeros(n, np.int32), np.ones(n, np.bool_),
                         0, 0.0, dp, np.full(ncol, 0.1), np.zeros(ncol),
                         int(round(0.02 / dp)), 0.02, k_s, 0.41, 1000.0, 0.25, 0.75,
                         math.sqrt(c_d), *cols)
        return cols[3][ncol // 2] / (1000.0 * u_star**2)

    c_d = log_law_drag_coefficient(0.02, k_s, 0.41)
    assert c_d == pytest.approx((0.41 / (math.log(30 * 0.02 / k_s) + 0.426)) ** 2, rel=1e-3)
    assert tau(c_d) == pytest.approx(1.0, rel=0.01)
    assert tau(0.0025) < 0.4
    rp = Simulation(load_scene("study_case", ["sediment.bed_shear=quadratic_drag",
                                              "barrier.height=0"], dp=0.025)).model.rheology
    assert rp.drag_root == pytest.approx(math.sqrt(c_d), rel=1e-12)  # the scene's default


def test_quadratic_drag_is_rho_cd_u_squared_whatever_the_profile():
    """The quadratic-drag bed shear stress of water moving at U over the wall law's range:
    rho_w C_D U^2 for a uniform U (to round-off) and for a sheared profile with the same
    weighted mean, where the log law reads the two differently (it infers u* from each
    particle's height): the drag assumes no profile. Implementation check of the option."""
    from dam_scour.sediment.skeleton import bed_shear_stress

    dp, ncol, c_d = 0.005, 20, 0.0025
    xs = (np.arange(ncol) + 0.5) * dp
    zs = 0.1 + (np.arange(1, 20) + 0.5) * dp  # 2.5 to 97.5 mm above the bed
    X, Z = np.meshgrid(xs, zs, indexing="ij")
    x, z = X.ravel(), Z.ravel()
    n = x.size

    def tau(u, drag_root):
        cols = [np.zeros(ncol) for _ in range(4)]
        bed_shear_stress(x, z, u, np.zeros(n), np.full(n, 1000.0 * dp * dp),
                         np.full(n, 1000.0), np.zeros(n, np.int32), np.ones(n, np.bool_),
                         0, 0.0, dp, np.full(ncol, 0.1), np.zeros(ncol), 0, 0.02,
                         2.5 * 0.0035, 0.41, 1000.0, 0.25, 0.75, drag_root, *cols)
        return cols[3]

    uniform = np.full(n, 0.8)
    assert np.allclose(tau(uniform, math.sqrt(c_d)), 1000.0 * c_d * 0.8**2, rtol=1e-12)
    from dam_scour.sediment.skeleton import wall_law_weight
    w = np.array([wall_law_weight(e, 0.02) for e in z - 0.1])
    sheared = 0.8 * (z - 0.1) / 0.02  # linear in height
    mean = np.sum(w * sheared) / np.sum(w)
    assert np.allclose(tau(sheared, math.sqrt(c_d)), 1000.0 * c_d * mean**2, rtol=1e-12)
    log_uniform, log_sheared = tau(uniform, 0.0), tau(sheared, 0.0)
    assert not np.allclose(log_uniform, log_sheared * (0.8 / mean) ** 2, rtol=1e-3)
