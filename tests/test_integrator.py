"""The time integrators (engine/integrator.py): the Symplectic step's corrector density
rate with the step's mean velocity keeps the energy of an inviscid acoustic oscillation,
the half-step one (DualSPHysics' form) does not; the leapfrog, with one force evaluation
a step, keeps it too, and conserves momentum."""

import numpy as np
import pytest

from dam_scour.engine.forces import continuity_change
from dam_scour.engine.simulation import Simulation
from dam_scour.scene import Scene

C0 = 20.0  # m/s: the droplet's sound speed (breathing period ~ size / c0)


def droplet(update, cfl, size=0.06, dp=0.01, compression=0.02, integrator="symplectic",
            pair_fields="float64"):
    """A square water droplet in free space (no gravity, no viscosity of any kind, no
    density diffusion, no SPS), released compressed by `compression`: nothing damps its
    breathing, and the SPH equations conserve kinetic + elastic energy exactly in time."""
    raw = {"tank": {"length": 0.6, "height": 0.6},
           "fluid": {"drop": {"x": [0.3 - size / 2, 0.3 + size / 2],
                              "z": [0.3 - size / 2, 0.3 + size / 2]}},
           "resolution": {"dp": dp}, "time": {"t_end": 1.0},
           "physics": {"gravity": 0.0, "sound_speed": C0, "density_diffusion": "none",
                       "viscosity": "artificial", "alpha": 0.0, "sps": False,
                       "cfl": cfl, "density_update": update, "integrator": integrator,
                       "pair_fields": pair_fields}}
    sim = Simulation(Scene(raw, "droplet"))
    p, m = sim.p, sim.model
    p.rho[p.is_fluid] = m.rho0[0] * (1.0 + compression)
    p.press[p.is_fluid] = m.b[0] * ((1.0 + compression) ** m.gamma - 1.0)
    return sim


def energy(sim):
    """Kinetic energy + the Tait EOS's elastic energy, m int p / rho^2 drho, of the water."""
    p, m = sim.p, sim.model
    w = p.is_fluid
    s = p.rho[w] / m.rho0[0]
    g = m.gamma
    elastic = m.b[0] / m.rho0[0] * ((s ** (g - 1.0) - 1.0) / (g - 1.0) + 1.0 / s - 1.0)
    return np.sum(p.mass[w] * (elastic + 0.5 * (p.vx[w] ** 2 + p.vz[w] ** 2)))


def breathe(update, cfl, periods=30, size=0.06, integrator="symplectic"):
    """(energy / initial energy, mean density error) after every step for `periods`
    breathing periods (size / c0 each)."""
    sim = droplet(update, cfl, size=size, integrator=integrator)
    e0 = energy(sim)
    rows = []
    while sim.t < periods * size / C0:
        sim.step()
        w = sim.p.is_fluid
        rows.append((energy(sim) / e0, np.mean(sim.p.rho[w]) / sim.model.rho0[0] - 1.0))
    return np.array(rows)


def drift(rows):
    """Energy averaged over the last fifth of the run against the first fifth: a
    symplectic rule's energy error oscillates about a constant (its mean over six
    periods does not move), an unstable one's grows."""
    k = len(rows) // 5
    return rows[-k:, 0].mean() / rows[:k, 0].mean() - 1.0


@pytest.mark.parametrize("integrator", ["symplectic", "leapfrog"])
@pytest.mark.parametrize("cfl", [0.2, 0.4, 0.6, 0.7])
def test_free_droplet_keeps_its_energy(cfl, integrator):
    """Symplectic with the trapezoid (the default) and the leapfrog, up to the largest
    accepted CFL: no energy drift beyond 1 % over 24 periods (the bound: a tenth of what
    the midpoint rule gains at CFL 0.2, below; the leapfrog with the density rate taken
    at the start of its drift instead of its middle, a first-order rule, gained 2-5 %),
    and the droplet still breathes (nothing damps it: the mean density error swings by
    more than half a percent in the last fifth, from 2 % at release)."""
    rows = breathe("trapezoid", cfl, integrator=integrator)
    assert abs(drift(rows)) < 0.01
    k = len(rows) // 5
    assert np.abs(rows[-k:, 1]).max() > 0.005


@pytest.mark.parametrize("cfl, least_gain", [(0.2, 0.03), (0.3, 0.10)])
def test_midpoint_density_update_feeds_the_breathing(cfl, least_gain):
    """The companion that shows the test above can fail: the explicit midpoint rule
    multiplies an undamped oscillation's amplitude by 1 + (omega dt)^4 / 8 a step, so
    the same droplet gains energy, faster at a larger CFL (the least gains asserted are
    a third of those seen, 9 % and 33 %, a margin for the droplet's mode mix)."""
    assert drift(breathe("midpoint", cfl)) > least_gain


@pytest.mark.parametrize("pair_fields", ["float64", "float32"])
def test_continuity_change_is_the_continuity_of_the_velocity_change(pair_fields):
    """The corrector's extra pass adds rho_a sum_b V_b (w_a - w_b) . grad W: the density
    rate of velocities u + w less that of u, at the same positions and densities (the
    continuity term is linear in the velocities; delta-SPH does not see them).

    With float64 records the identity holds to the sums' round-off (1e-9 of the change).
    With float32 records the evaluations see u and u + w rounded to float32 (2^-24 of
    each, independently), which the pass, given w exactly, cannot reproduce: each
    neighbour's term then differs by up to 2^-24 of its size, so the tolerance is 2^-24
    of the sum of the terms' sizes, bounded by the ~20 neighbours times the largest
    rate."""
    sim = droplet("trapezoid", 0.3, size=0.2, compression=0.0, pair_fields=pair_fields)
    sim.sort()
    p = sim.p
    rng = np.random.default_rng(7)
    fluid = p.is_fluid
    u = [np.where(fluid, rng.normal(0.0, 0.5, p.n), 0.0) for _ in range(2)]
    w = [np.where(fluid, rng.normal(0.0, 0.5, p.n), 0.0) for _ in range(2)]
    p.rho[fluid] *= 1.0 + 0.01 * rng.random(fluid.sum())  # diffusion has work to do

    def rate(vx, vz):
        p.vx[:], p.vz[:] = vx, vz
        sim.evaluate()
        return p.drho.copy()

    before = rate(*u)
    after = rate(u[0] + w[0], u[1] + w[1])
    rate(*u)  # the gathered volumes of the state the pass corrects
    corrected = before.copy()
    continuity_change(p.shown, w[0], w[1], sim.neighbours.table,
                      sim.neighbours.count, sim.grid, sim.model.forces, corrected)
    scale = np.abs(after - before).max()
    assert scale > 0.0
    if pair_fields == "float64":
        atol = 1e-9 * scale
    else:
        atol = 2.0 ** -24 * sim.neighbours.count.max() * np.abs(after).max()
        assert atol < 1e-3 * scale  # the companion: the pass still carries the change
    np.testing.assert_allclose(corrected, after, rtol=0, atol=atol)


@pytest.mark.parametrize("pair_fields", ["float64", "float32"])
def test_leapfrog_evaluates_once_a_step_and_conserves_momentum(pair_fields):
    """The leapfrog makes one force evaluation a step (plus one of the start; the
    Symplectic step makes two), and a droplet drifting at 0.5 m/s while it breathes
    keeps its momentum (pair forces are antisymmetric, and every particle gets the same
    kicks: to round-off, 1e-12 of m u) and its centre of mass moves at that speed (to
    1e-9 m: round-off over the ~300 steps).

    With float32 records (physics.pair_fields) a pair's two sides use V and rho rounded
    to float32 (2^-24) independently, so the antisymmetry holds to that rounding, not to
    float64's: the momentum is then asked to stay within 2^-24 of m u, the precision at
    which the record holds every neighbour's velocity (the asymmetry adds no momentum the
    record could resolve); the centre of mass moves with it to 2^-24 of its 25 mm drift."""
    sims = {}
    tol = 1e-12 if pair_fields == "float64" else 2.0 ** -24
    for integrator in ("symplectic", "leapfrog"):
        sim = droplet("trapezoid", 0.4, integrator=integrator, pair_fields=pair_fields)
        p = sim.p
        w = p.is_fluid
        p.vx[w] = 0.5
        x0 = np.mean(p.x[w])
        momentum = np.sum(p.mass[w] * p.vx[w])
        while sim.t < 0.05:
            sim.step()
        w = p.is_fluid  # the particles were reordered
        assert abs(np.sum(p.mass[w] * p.vx[w]) / momentum - 1.0) < tol
        assert abs(np.sum(p.mass[w] * p.vz[w])) < tol * momentum
        assert np.mean(p.x[w]) - x0 == pytest.approx(0.5 * sim.t,
                                                     abs=max(1e-9, tol * 0.5 * sim.t))
        sims[integrator] = sim
    assert sims["symplectic"].force_evaluations == 2 * sims["symplectic"].steps
    assert sims["leapfrog"].force_evaluations == sims["leapfrog"].steps + 1
