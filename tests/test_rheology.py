"""Rheology unit tests (S6-S8) and the SPH velocity gradient of a known field."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.rheology import (
    cross_viscosity,
    drucker_prager,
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
