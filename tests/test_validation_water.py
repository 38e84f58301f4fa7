"""Water-phase verification cases of docs/model.md section 9 (1-3), against analytic
solutions and the Koshizuka & Oka (1996) experiment."""

import math

import numpy as np
import pytest
from conftest import run_scene, series
from helpers import water_hammer_bound


def test_still_water_is_hydrostatic_and_at_rest():
    """Case 1: 1 s of still water; floor pressure within 3 % of rho g H, max speed
    below 1 % of sqrt(g H), no particle through the floor or walls, mass exact."""
    sim, rec, snaps = run_scene("still_water", dp=0.02, t_end=1.0, every=0.1)
    depth, rho, g = 0.3, 1000.0, 9.81
    t = series(rec, "time")
    p_floor = series(rec, "floor_pressure")
    settled = t >= 0.5
    assert abs(p_floor[settled].mean() / (rho * g * depth) - 1.0) < 0.03
    assert np.all(np.abs(p_floor[1:] / (rho * g * depth) - 1.0) < 0.05)
    assert series(rec, "max_speed").max() < 0.01 * math.sqrt(g * depth)
    assert series(rec, "n_outside").max() == 0
    for s in snaps:
        fluid = s["is_fluid"]
        assert s["z"][fluid].min() > 0.0 and s["x"][fluid].min() > 0.0
    mass = series(rec, "water_mass")
    assert np.all(mass == mass[0])
    assert mass[0] == pytest.approx(rho * 1.0 * depth, rel=1e-12)  # m = rho0 dp^2 per particle


@pytest.mark.parametrize("integrator", ["leapfrog", "symplectic"])
def test_dam_break_front_follows_koshizuka_oka(ko_data, integrator):
    """Case 2: front within 20 % of the experiment for T <= 3.1, never ahead of Ritter,
    with either integrator (the scene's is the leapfrog).

    L/30 particles across the column. No time shift, no extra viscosity: the
    simulated gate opens instantly, so the front leads the experiment (about 19 % at
    T = 2.7 here, as stock PySPH does). The water stays weakly compressible: its bulk
    (99.9 % of the particles) within 3 % of rho0, the stability tests' bound, and every
    particle within the water hammer of the impact on the far wall (test_stability).
    The latter is what a single particle reaches there: over six realizations its
    largest error was 1.6-3.6 % (Symplectic) and 1.6-5.1 % (leapfrog)."""
    sim, rec, _ = run_scene("dam_break_ko", ["resolution.dp=column.width / 30",
                                             f"physics.integrator={integrator}"])
    width = sim.scene.get("column.width")
    height = sim.scene.get("column.height")
    g = 9.81
    t = series(rec, "time")
    front = series(rec, "front_position")
    T = t * math.sqrt(2 * g / width)
    data = ko_data[ko_data["T"] <= 3.1]
    simulated = np.interp(data["T"], T, front / width)
    rel = np.abs(simulated - data["Z"]) / data["Z"]
    assert rel.max() < 0.20, f"worst deviation {rel.max():.3f}"
    ritter = width + 2.0 * math.sqrt(g * height) * t
    assert np.all(front <= ritter + 1e-12)
    assert series(rec, "n_outside").max() == 0
    mass = series(rec, "water_mass")
    assert np.all(mass == mass[0])
    assert series(rec, "density_error_water_p999").max() < 0.03
    assert series(rec, "max_density_error").max() <= water_hammer_bound(sim)
    assert sim.force_evaluations == (sim.steps if integrator == "leapfrog" else 2 * sim.steps)


@pytest.mark.parametrize("overrides", [[], ["physics.integrator=leapfrog", "physics.cfl=0.7"]])
def test_poiseuille_profile_matches_analytic(overrides):
    """Case 3: body-force-driven flow between plates; steady profile within 2 % of
    u(z) = F z (D - z) / (2 nu) (relative to the centre speed). Every step is set by
    the viscous limit; the leapfrog's viscous term sees a predicted velocity, which for
    explicit diffusion halves the stable range, so it runs at the largest accepted CFL."""
    sim, _, _ = run_scene("poiseuille", overrides)
    assert sim.criterion_counts["viscous"] == sim.steps
    p = sim.p
    fluid = p.is_fluid
    dp = sim.model.dp
    gap = sim.scene.get("channel.gap")
    force = sim.scene.get("physics.body_force_x")
    nu = sim.scene.get("water.viscosity") / sim.scene.get("water.density")
    k = np.floor(p.z[fluid] / dp).astype(int)
    u = np.bincount(k, p.vx[fluid]) / np.bincount(k)
    zc = (np.arange(len(u)) + 0.5) * dp
    exact = force / (2 * nu) * zc * (gap - zc)
    centre = force * gap**2 / (8 * nu)
    assert np.abs(u - exact).max() < 0.02 * centre
    assert np.abs(p.vz[fluid]).max() < 1e-3 * centre  # no cross-flow
    assert p.z[fluid].min() > 0.0 and p.z[fluid].max() < gap


def test_poiseuille_fluid_sticks_to_the_walls():
    """No-slip walls (ghost velocity): the layer next to a plate moves as the analytic
    profile with u = 0 on the plate face says, within 1.5 % of the centre speed."""
    sim, _, _ = run_scene("poiseuille", t_end=0.6)
    p = sim.p
    dp = sim.model.dp
    near_wall = p.is_fluid & (p.z < dp)
    gap = sim.scene.get("channel.gap")
    force = sim.scene.get("physics.body_force_x")
    nu = sim.scene.get("water.viscosity") / sim.scene.get("water.density")
    exact = force / (2 * nu) * 0.5 * dp * (gap - 0.5 * dp)
    centre = force * gap**2 / (8 * nu)
    assert abs(p.vx[near_wall].mean() - exact) < 0.015 * centre


def tait_water_hammer(v, c0, gamma=7.0):
    """Density ratio behind the shock when water at speed v hits a rigid wall and stops:
    Rankine-Hugoniot for a fluid at rest behind the shock, v^2 = p (1/rho0 - 1/rho), with
    the Tait EOS p = rho0 c0^2 / gamma [(rho/rho0)^gamma - 1]; ~ 1 + v/c0 for v << c0."""
    def excess(r):  # r = rho / rho0
        return (c0**2 / gamma) * (r**gamma - 1.0) * (1.0 - 1.0 / r) - v**2
    lo, hi = 1.0, 1.0 + 2.0 * v / c0
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if excess(mid) < 0.0 else (lo, mid)
    return 0.5 * (lo + hi)


@pytest.mark.parametrize("v", [0.4, 0.8])
def test_water_hammer_on_the_floor(v):
    """A water slab falling flat on the floor at speed v (no gravity, c0 = 20 m/s): the
    water the shock has stopped is compressed as Rankine-Hugoniot says, rho/rho0 - 1 ~
    v/c0, within 3 %. This is the compression a jet's impact gives the particles that
    hit, whatever dp: at the study's c0 and speeds it is the 4-6 % single-particle peak
    of the density error (tests/test_stability.py)."""
    from dam_scour.engine.simulation import Simulation
    from dam_scour.phases import WATER
    from dam_scour.scene import load_scene

    c0 = 20.0
    sim = Simulation(load_scene("still_water", ["physics.gravity=0", f"physics.sound_speed={c0}",
                                                "fluid.water.x=[0.2,0.8]"], dp=0.01))
    p = sim.p
    p.vz[p.is_fluid] = -v
    t_end = 0.15 / c0  # the shock is 0.15 m up, the side edges' relief 0.15 m in
    sim.run(t_end, t_end, progress=False)
    p = sim.p
    water = p.is_fluid & (p.phase == WATER) & (np.abs(p.x - 0.5) < 0.15)
    stopped = water & (p.z < 0.08)
    ahead = water & (p.z > 0.2)
    expected = tait_water_hammer(v, c0) - 1.0
    assert np.mean(p.rho[stopped] / 1000.0 - 1.0) == pytest.approx(expected, rel=0.03)
    assert abs(np.mean(p.vz[stopped])) < 0.03 * v  # stopped by the floor
    assert abs(np.mean(p.rho[ahead] / 1000.0 - 1.0)) < 0.05 * expected  # not yet reached
    assert np.mean(p.vz[ahead]) == pytest.approx(-v, rel=0.01)
