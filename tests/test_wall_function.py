"""The wall function's column exchange (sediment/wall_function.py).

These check the implementation only: that the stress is the log law's for the layer it
reads, and that what the water's first layer loses its column's top grains gain. What
the wall function gives a flow (the flume's resistance and its momentum balance over a
fixed bed) is checked in tests/test_flume.py against the measured run.
"""

import math

import numpy as np
import pytest

from dam_scour.sediment.wall_function import COLUMN_SUMS, apply_wall_stress, wall_stress

DP, NCOL, SURFACE = 0.005, 40, 0.03
RHO_W, RHO_SAT, KAPPA, K_S = 1000.0, 1150.0, 0.41, 0.013


def bed_and_layer(seed, slope=0.0, eta=None):
    """Columns of grains up to a surface of the given slope (three particles a column,
    the top one within a particle of the surface) and water above (two a column, the
    lower in the wall layer); velocities random, or the water's u = 0.4 m/s along the
    bed at height eta where eta is given."""
    rng = np.random.default_rng(seed)
    x_col = (np.arange(NCOL) + 0.5) * DP
    surface = SURFACE + slope * (x_col - x_col.mean())
    x, z, phase = [], [], []
    for c in range(NCOL):
        for depth in (0.5, 1.5, 2.5):
            x.append(x_col[c] + rng.uniform(-0.4, 0.4) * DP)
            z.append(surface[c] - depth * DP)
            phase.append(1)
        for height in ((eta / DP, 1.8) if eta is not None else (0.4, 1.8)):
            x.append(x_col[c] + rng.uniform(-0.4, 0.4) * DP)
            z.append(surface[c] + height * DP)
            phase.append(0)
    x, z, phase = np.array(x), np.array(z), np.array(phase, np.int32)
    n = x.size
    tx, tz = 1.0 / math.hypot(1.0, slope), slope / math.hypot(1.0, slope)
    u = np.full(n, 0.4) if eta is not None else rng.normal(0.2, 0.3, n)
    vx, vz = u * tx, u * tz
    if eta is not None:
        vx[phase == 1] = vz[phase == 1] = 0.0
    mass = np.where(phase == 0, RHO_W, RHO_SAT) * DP * DP
    return dict(x=x, z=z, vx=vx, vz=vz, mass=mass, phase=phase,
                is_fluid=np.ones(n, np.bool_), cv=np.where(phase == 1, 1.0, 0.0),
                surface=surface, slope=np.full(NCOL, slope))


def exchange(s, n_smooth=2):
    sums = np.zeros((COLUMN_SUMS, NCOL))
    tau_w, tau_b = np.zeros(NCOL), np.zeros(NCOL)
    wall_stress(s["x"], s["z"], s["vx"], s["vz"], s["mass"], s["phase"], s["is_fluid"],
                s["cv"], 0, 1, 0.0, DP, 0.5, s["surface"], s["slope"], n_smooth, K_S,
                KAPPA, RHO_W, sums, tau_w, tau_b)
    n = s["x"].size
    ax, az, btx, btz = (np.zeros(n) for _ in range(4))
    apply_wall_stress(s["x"], s["z"], s["mass"], s["phase"], s["is_fluid"], s["cv"], 0, 1,
                      0.0, DP, 0.5, s["surface"], s["slope"], sums, tau_w, ax, az, btx,
                      btz)
    return tau_w, tau_b, ax, az, btx, btz


@pytest.mark.parametrize("slope", [0.0, 0.3])
@pytest.mark.parametrize("seed", [0, 1])
def test_what_the_layer_loses_the_top_grains_gain(seed, slope):
    s = bed_and_layer(seed, slope)
    tau_w, _, ax, az, btx, btz = exchange(s)
    assert np.abs(tau_w).max() > 0.0
    px, pz = s["mass"] * ax, s["mass"] * az
    scale = np.abs(px).sum()
    assert abs(px.sum()) < 1e-12 * scale and abs(pz.sum()) < 1e-12 * scale
    # the water's loss along the bed is the columns' stress over their width
    water = s["phase"] == 0
    tx, tz = 1.0 / math.hypot(1.0, slope), slope / math.hypot(1.0, slope)
    lost = np.sum((px * tx + pz * tz)[water])
    assert lost == pytest.approx(-np.sum(tau_w) * DP, rel=1e-12)
    # every grain and the water above the bed show the bed's tangent; water in the bed
    # (none here) and nothing else would show (0, 0)
    assert np.allclose(btx, tx) and np.allclose(btz, tz)


def test_the_stress_is_the_log_law_of_the_layer():
    """Water in the layer at eta = 3 mm moving at 0.4 m/s over grains at rest: every
    column reads rho_w [kappa / ln(30 eta / k_s)]^2 u^2, and with the layer full the
    bed reads it too. Heights below dp / 2 read as dp / 2."""
    for eta, read_at in ((0.003, 0.003), (0.001, 0.5 * DP)):
        s = bed_and_layer(0, eta=eta)
        tau_w, tau_b, *_ = exchange(s)
        expected = RHO_W * (KAPPA / math.log(30.0 * read_at / K_S)) ** 2 * 0.4 ** 2
        np.testing.assert_allclose(tau_w, expected, rtol=1e-12)
        np.testing.assert_allclose(tau_b, expected, rtol=1e-12)
