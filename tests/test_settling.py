"""Settling of suspended sediment (sediment/settling.py, docs/sediment_model.md section 5):
the terminal velocity, the exchange's invariants and grains released in still water."""

import math

import numpy as np
import pytest

from dam_scour.engine.simulation import Simulation
from dam_scour.phases import SEDIMENT, WATER
from dam_scour.scene import load_scene
from dam_scour.sediment.rheology import ferguson_church
from dam_scour.sediment.settling import EXCHANGED, hindered_velocity, settling_pairs

G = 9.81
NU = 1.0e-6


@pytest.mark.parametrize("d", [1e-5, 2e-5])
def test_ferguson_church_tends_to_stokes_for_fine_grains(d):
    """For silt the viscous term dominates: w -> R g d^2 / (18 nu) (Stokes), within the
    drag term's share of the denominator (under 2 % for quartz d <= 20 um)."""
    stokes = 1.65 * G * d**2 / (18.0 * NU)
    assert ferguson_church(d, 1.65, NU, G, 18.0, 1.0) == pytest.approx(stokes, rel=0.02)
    assert ferguson_church(d, 1.65, NU, G, 18.0, 1.0) < stokes  # the drag only adds


@pytest.mark.parametrize("d", [0.05, 0.2])
def test_ferguson_church_tends_to_the_drag_law_for_coarse_grains(d):
    """For gravel the form drag dominates: w -> sqrt(4 R g d / (3 C2)), within the viscous
    term's share (under 0.1 % for d >= 5 cm)."""
    drag = np.sqrt(4.0 * 1.65 * G * d / 3.0)
    assert ferguson_church(d, 1.65, NU, G, 18.0, 1.0) == pytest.approx(drag, rel=0.001)


def test_hindered_settling_is_richardson_zaki():
    """(1 - c)^n at the grain concentration c = (1 - porosity) c_v; none at c_v = 0, none
    left once the grains pack (c = 1)."""
    assert hindered_velocity(0.15, 0.6, 0.0, 2.4) == 0.15
    assert hindered_velocity(0.15, 0.6, 0.5, 2.4) == pytest.approx(0.15 * 0.7**2.4)
    assert hindered_velocity(0.15, 1.0, 1.0, 2.4) == 0.0


def _pairs(x, z, phase, cv, owed, dt=1e-4, dp=0.01, frozen=None, vz=None, top=-1.0):
    """settling_pairs on a handful of particles, all neighbours of each other."""
    n = len(x)
    table = np.array([[b for b in range(n) if b != a] for a in range(n)], np.int64)
    owed = np.asarray(owed, float)
    pa, pb = np.zeros(n, np.int64), np.zeros(n, np.int64)
    k = settling_pairs(np.asarray(x, float), np.asarray(z, float),
                       np.zeros(n) if vz is None else np.asarray(vz, float),
                       np.asarray(phase, np.int32), np.ones(n, np.bool_),
                       np.zeros(n, np.bool_) if frozen is None else np.asarray(frozen),
                       np.asarray(cv, float), table, np.full(n, n - 1, np.int64), SEDIMENT,
                       WATER, 0.5, np.array([top]), -1.0, 0.15, 0.6, 2.4, dt, dp, owed,
                       np.zeros(n, np.bool_), pa, pb)
    return {(int(a), int(b)) for a, b in zip(pa[:k], pb[:k], strict=True)}, owed


def test_a_suspended_grain_accrues_its_hindered_settling_and_exchanges_once_owed():
    """A suspended particle over still water accrues w_h dt per step; it is paired with
    the water particle below once it owes their height difference, and keeps the rest."""
    x, z, phase, cv = [0.0, 0.0], [0.01, 0.0], [SEDIMENT, WATER], [0.3, 0.0]
    w_h = 0.15 * (1.0 - 0.6 * 0.3) ** 2.4
    pairs, owed = _pairs(x, z, phase, cv, [0.0, 0.0])
    assert pairs == set() and owed[0] == pytest.approx(w_h * 1e-4)
    pairs, owed = _pairs(x, z, phase, cv, [0.01, 0.0])
    assert pairs == {(0, 1)} and owed[0] == pytest.approx(w_h * 1e-4)


def test_sinking_the_sph_forces_already_give_is_not_counted_twice():
    """The accrual is w_h less the particle's sinking relative to its water neighbours:
    nothing while it sinks at w_h or faster (never a negative debt), the difference when
    slower, and w_h plus its rise when it rises through the water."""
    x, z, phase, cv = [0.0, 0.0], [0.01, 0.0], [SEDIMENT, WATER], [0.3, 0.0]
    w_h = 0.15 * (1.0 - 0.6 * 0.3) ** 2.4  # 0.094 m/s
    _, owed = _pairs(x, z, phase, cv, [0.0, 0.0], vz=[-0.2, 0.0])
    assert owed[0] == 0.0
    _, owed = _pairs(x, z, phase, cv, [0.0, 0.0], vz=[-0.25, -0.2])  # 0.05 through it
    assert owed[0] == pytest.approx((w_h - 0.05) * 1e-4)
    _, owed = _pairs(x, z, phase, cv, [0.0, 0.0], vz=[0.05, 0.0])
    assert owed[0] == pytest.approx((w_h + 0.05) * 1e-4)


@pytest.mark.parametrize("case", ["bed", "held", "beside", "above"])
def test_no_exchange_for_bed_held_or_without_water_below(case):
    """Supported bed (c_v >= bed_fraction on its column's surface) and held grains owe
    nothing; a water particle beside (beyond 45 deg) or above is no partner."""
    x, z = [0.0, 0.0], [0.01, 0.0]
    cv, frozen, top = [0.3, 0.0], [False, False], -1.0
    if case == "bed":
        cv, top = [0.9, 0.0], 0.01
    if case == "held":
        frozen = [True, False]
    if case == "beside":
        x, z = [0.0, 0.009], [0.005, 0.0]
    if case == "above":
        z = [0.0, 0.01]
    pairs, owed = _pairs(x, z, [SEDIMENT, WATER], cv, [0.02, 0.0], frozen=frozen, top=top)
    assert pairs == set()
    assert (owed[0] == 0.0) == (case in ("bed", "held"))


def test_two_grains_never_take_the_same_water_particle():
    """Serial pairing: of two grains over one water particle, only one exchanges."""
    pairs, _ = _pairs([0.0, 0.007, 0.0035], [0.01, 0.01, 0.0], [SEDIMENT, SEDIMENT, WATER],
                      [0.3, 0.3, 0.0], [0.02, 0.02, 0.0])
    assert len(pairs) == 1 and next(iter(pairs))[1] == 2


def lone_grain(overrides=()):
    """The settling_grain scene with its 2x2 clump cut to one particle: the other three
    take the state of a water particle at their depth (out of the clump's reach), so the
    water lattice is whole. Returns the run and the grain's particle id."""
    sim = Simulation(load_scene("settling_grain", list(overrides)))
    p = sim.p
    sed = np.flatnonzero(p.is_fluid & (p.phase == SEDIMENT))
    keep = sed[np.argmin(p.z[sed] + 1e-3 * p.x[sed])]
    water = np.flatnonzero(p.is_fluid & (p.phase == WATER))
    for s in sed[sed != keep]:
        far = np.abs(p.x[water] - p.x[s]) > 0.05
        like = water[np.argmin(np.abs(p.z[water] - p.z[s]) + 10.0 * ~far)]
        for name in EXCHANGED:
            if name != "pid":
                getattr(p, name)[s] = getattr(p, name)[like]
    return sim, int(p.pid[keep])


def _track(sim, pid, t_end):
    """(t, z, x, c_v) of particle pid at every output of a run to t_end."""
    track = []

    def sample(s):
        a = np.flatnonzero(s.p.pid == pid)[0]
        track.append((s.t, s.p.z[a], s.p.x[a], s.p.cv[a]))

    sim.run(t_end, 0.05, on_output=sample, progress=False)
    return np.array(track)


def cheng_fall_velocity(d, relative_density, nu, g):
    """Terminal fall velocity of a natural grain, Cheng (1997, J. Hydraul. Eng.
    123(2):149): w = (nu / d) (sqrt(25 + 1.2 D*^2) - 5)^1.5, D* = d ((s - 1) g / nu^2)^(1/3);
    fitted to measured fall velocities, independent of the model's Ferguson & Church."""
    d_star = d * ((relative_density - 1.0) * g / nu**2) ** (1.0 / 3.0)
    return nu / d * (math.sqrt(25.0 + 1.2 * d_star**2) - 5.0) ** 1.5


def test_a_lone_grain_settles_at_the_hindered_fall_velocity_of_cheng():
    """One PVC mixture particle in still water (dp = 0.01) sinks, after 0.1 s of start,
    at the fall velocity of a 3.5 mm PVC grain by Cheng (1997), 0.139 m/s, hindered by
    (1 - (1 - n) c_v)^2.4 at its own c_v (Richardson & Zaki, as the model), within 20 %:
    12 % for the path (it moves in steps of about one spacing, so the slope fitted to its
    14-spacing path carries up to ~1 dp / path = 7 %, and the partner below is off the
    vertical by up to 45 deg) and 8 % for the spread of published fall-velocity laws for
    such grains (Ferguson & Church 2004, which the model uses, give 0.151 m/s). It falls
    straight (drift under 1 dp); the exchanges do the settling.
    What it checks is the implementation of the settling exchanges: Cheng's velocity is
    an independent reference, but the hindrance is the model's own law at the model's own
    c_v (a mixture particle is a suspension of grains at (1 - n) c_v, hindered by
    construction), so a wrong hindrance would pass."""
    sim, pid = lone_grain()
    track = _track(sim, pid, 1.5)
    late = track[:, 0] >= 0.1
    w = -np.polyfit(track[late, 0], track[late, 1], 1)[0]
    rp = sim.model.rheology
    free = cheng_fall_velocity(0.0035, 1.54, 1.0e-6, 9.81)
    assert free == pytest.approx(0.139, rel=0.01)
    expected = hindered_velocity(free, rp.grain_fraction, track[late, 3].mean(), 2.4)
    assert w == pytest.approx(expected, rel=0.20)
    # straight down: each partner lies within 45 deg of the vertical, so a bias to one
    # side would show as a drift of several spacings over 14 exchanges
    assert abs(track[-1, 2] - track[0, 2]) < sim.model.dp
    # the exchanges do the settling: the SPH forces alone sink it ~1 dp (next test), so
    # at least half the fall, one exchange a spacing, is theirs
    assert sim.sediment.settling.exchanges > 0.5 * (track[0, 1] - track[-1, 1]) / sim.model.dp


def test_an_exchange_conserves_momentum_energy_and_mass_and_releases_the_tally():
    """One exchange of the lone grain with the water below: positions (and so the
    neighbour list) untouched, the same set of particle ids, the momentum, kinetic
    energy and each phase's mass unchanged to rounding; the potential energy falls by
    exactly the tallied (m_s - m_w) g dz, and the grain's id now sits one slot lower."""
    sim, pid = lone_grain()
    sim.run(0.05, 0.05, progress=False)  # some motion, so that the velocities differ
    p, dp = sim.p, sim.model.dp
    a = int(np.flatnonzero(p.pid == pid)[0])
    p.settling_owed[a] = 1.5 * dp

    def state():
        m = p.mass[p.is_fluid]
        return {"x": p.x.copy(), "z": p.z.copy(), "pid": np.sort(p.pid),
                "px": np.sum(m * p.vx[p.is_fluid]), "pz": np.sum(m * p.vz[p.is_fluid]),
                "ke": 0.5 * np.sum(m * (p.vx[p.is_fluid] ** 2 + p.vz[p.is_fluid] ** 2)),
                "pe": G * np.sum(m * p.z[p.is_fluid]),
                "m_sed": np.sum(p.mass[p.is_fluid & (p.phase == SEDIMENT)]),
                "m_w": np.sum(p.mass[p.is_fluid & (p.phase == WATER)])}

    before = state()
    z_grain = p.z[a]
    sim._settle(1e-5)
    after = state()
    assert sim.sediment.settling.exchanges == 1
    for key in ("x", "z", "pid"):
        assert np.array_equal(before[key], after[key])
    for key in ("px", "pz", "ke", "m_sed", "m_w"):
        assert after[key] == pytest.approx(before[key], rel=1e-12, abs=1e-15)
    assert before["pe"] - after["pe"] == pytest.approx(sim.sediment.settling.energy_released,
                                                        rel=1e-9)
    b = int(np.flatnonzero(p.pid == pid)[0])
    assert b != a and 0.7 * dp < z_grain - p.z[b] < 1.5 * dp
    assert p.phase[b] == SEDIMENT and p.phase[a] == WATER


def test_without_settling_the_water_lattice_holds_a_lone_grain_up():
    """The defect the model repairs: with sediment.settling = none the same grain sinks
    less than a fifth of what its grains settle in 1 s (it creeps ~1 dp)."""
    sim, pid = lone_grain(["sediment.settling=none"])
    assert sim.sediment.settling is None
    track = _track(sim, pid, 1.0)
    rp = sim.model.rheology
    settled = hindered_velocity(0.1507, rp.grain_fraction, track[:, 3].mean(),
                                rp.hindered_exponent) * 1.0
    drop = track[0, 1] - track[-1, 1]
    assert 0.0 <= drop < 0.2 * settled


def test_a_clump_in_mid_water_is_not_held_and_settles_between_hindered_and_free():
    """The scene's 2x2 clump starts with c_v above bed_fraction, so it would be bed; with
    no skeleton under it, it is not held, and it settles (SPH sinking and exchanges
    together) no slower than Richardson-Zaki at its mean c_v (less 12 %, as above) and no
    faster than a free grain, w_s."""
    sim = Simulation(load_scene("settling_grain"))
    p = sim.p
    sed = p.is_fluid & (p.phase == SEDIMENT)
    ids = p.pid[sed].copy()
    track, held = [], []

    def sample(s):
        mine = np.isin(s.p.pid, ids)
        track.append((s.t, s.p.z[mine].mean(), s.p.cv[mine].mean()))
        held.append(int(s.p.frozen[mine].sum()))

    sim.run(1.5, 0.05, on_output=sample, progress=False)
    track = np.array(track)
    rp = sim.model.rheology
    assert track[0, 0] == 0.0 and track[0, 2] > rp.bed_fraction  # bed by c_v alone
    late = track[:, 0] >= 0.1
    w = -np.polyfit(track[late, 0], track[late, 1], 1)[0]
    hindered = hindered_velocity(rp.settling_velocity, rp.grain_fraction,
                                 track[late, 2].mean(), rp.hindered_exponent)
    assert 0.88 * hindered < w < rp.settling_velocity
    assert max(held) == 0
