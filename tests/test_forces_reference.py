"""The vectorised force loop against a plain NumPy evaluation of the same sums.

The reference below is written from the equations (docs/model.md S3-S5, the viscous operator,
SPS, delta-SPH with the hydrostatic difference, the no-slip ghost velocity, c_v) over all
pairs of a small random cloud of water, sediment, held sediment and wall particles, with
no neighbour list and no vectorisation tricks. Both must agree to round-off for every
switch the loop has: the list's skin, the selects that replace branches, the bits-based
max of the time-step signal and the branch-free minimum image.
"""

import numpy as np
import pytest
from helpers import max_nonnegative

from dam_scour.engine.cells import counting_sort, make_grid
from dam_scour.engine.forces import SHOWN_FIELDS, ForceParams, gather_fields, interact
from dam_scour.engine.kernel import alpha_d
from dam_scour.engine.neighbours import NeighbourList

RHO0 = np.array([1000.0, 1864.0])


def cloud(seed, n_side=14, dp=0.01, periodic=False, wall_function=False):
    """A jittered lattice: water above, sediment below, a wall row at the bottom; with
    the wall function, most grains and water particles show a bed tangent (the rest are
    suspended grains and water inside the bed)."""
    rng = np.random.default_rng(seed)
    i, j = np.meshgrid(np.arange(n_side), np.arange(n_side), indexing="ij")
    x = (i.ravel() + 0.5) * dp + rng.uniform(-0.2, 0.2, i.size) * dp
    z = (j.ravel() + 0.5) * dp + rng.uniform(-0.2, 0.2, i.size) * dp
    n = x.size
    is_fluid = j.ravel() >= 3
    phase = np.where(j.ravel() < 7, 1, 0).astype(np.int32)
    frozen = is_fluid & (phase == 1) & (rng.uniform(size=n) < 0.3)
    c = {
        "x": x, "z": z, "is_fluid": is_fluid, "phase": phase, "frozen": frozen,
        "vx": np.where(is_fluid & ~frozen, rng.normal(0, 0.3, n), 0.0),
        "vz": np.where(is_fluid & ~frozen, rng.normal(0, 0.3, n), 0.0),
        "rho": RHO0[phase] * (1.0 + rng.uniform(-0.01, 0.01, n)),
        "press": rng.uniform(0, 2000.0, n),
        "mass": RHO0[phase] * dp * dp,
        "mu": np.where(phase == 1, rng.uniform(0.07, 70.0, n), 1e-3),
        "ghost_vx": np.where(is_fluid, 0.0, rng.normal(0, 0.2, n)),
        "ghost_vz": np.where(is_fluid, 0.0, rng.normal(0, 0.2, n)),
    }
    water = is_fluid & (phase == 0)
    for name in ("tau_xx", "tau_xz", "tau_zz"):
        c[name] = np.where(water, rng.normal(0, 5.0, n), 0.0)
    bed = is_fluid & (rng.uniform(size=n) < (0.8 if wall_function else 0.0))
    angle = rng.uniform(-1.0, 1.0, n)
    c["bed_tx"] = np.where(bed, np.cos(angle), 0.0)
    c["bed_tz"] = np.where(bed, np.sin(angle), 0.0)
    period = n_side * dp if periodic else 0.0
    return c, period


def params(dp=0.01, laminar=True, harmonic=True, hydrostatic=True, viscous_eta2=0.0,
           wall_function=False):
    h = np.sqrt(2.0) * dp
    c0 = 20.0
    return ForceParams(
        h=h, alpha=alpha_d(h), support2=4 * h * h, eta2=0.01 * h * h,
        viscous_eta2=viscous_eta2 * h * h, c0=c0, gravity_z=-9.81, body_x=0.3,
        delta_coef=2 * 0.1 * h * c0, hydrostatic_correction=hydrostatic, gamma=7.0,
        laminar=laminar, alpha_visc=0.01, wall_viscosity=0.7, harmonic_mean=harmonic,
        sediment_phase=1, track_fraction=True, wall_function=wall_function)


def reference(c, prm, period):
    """All-pairs NumPy evaluation (pair arrays [a, b])."""
    x, z, n = c["x"], c["z"], len(c["x"])
    fluid, ph = c["is_fluid"], c["phase"]
    dx = x[:, None] - x[None, :]
    if period:
        dx -= period * np.round(dx / period)
    dz = z[:, None] - z[None, :]
    r2 = dx**2 + dz**2
    h = prm.h
    q = np.sqrt(r2) / h
    pair = (r2 < prm.support2) & ~np.eye(n, dtype=bool) & (fluid[:, None] | fluid[None, :])
    t = np.where(pair, 1.0 - 0.5 * q, 0.0)
    f = -5.0 * prm.alpha / h**2 * t**3
    w = prm.alpha * t**4 * (2 * q + 1)
    rho_a, rho_b = c["rho"][:, None], c["rho"][None, :]
    vol_b = (c["mass"] / c["rho"])[None, :]
    m_b = c["mass"][None, :]
    du, dw = c["vx"][:, None] - c["vx"][None, :], c["vz"][:, None] - c["vz"][None, :]
    out = {"drho": (rho_a[:, 0] * np.sum(vol_b * f * (du * dx + dw * dz), axis=1))}
    # velocity the viscous terms see: a wall's ghost velocity
    seen_u = np.where(fluid, c["vx"], c["ghost_vx"])
    seen_w = np.where(fluid, c["vz"], c["ghost_vz"])
    du, dw = c["vx"][:, None] - seen_u[None, :], c["vz"][:, None] - seen_w[None, :]
    mu_ab = h * (du * dx + dw * dz) / (r2 + prm.eta2)
    px = m_b * (c["press"][:, None] + c["press"][None, :]) / (rho_a * rho_b) * f * dx
    pz = m_b * (c["press"][:, None] + c["press"][None, :]) / (rho_a * rho_b) * f * dz
    # a pair of a bed grain and water above the bed (both show a tangent, pointing the
    # same way) keeps the pressure normal to the grain's tangent only
    water = fluid & (ph == 0)
    tx = np.where(water[:, None], c["bed_tx"][None, :], c["bed_tx"][:, None])
    tz = np.where(water[:, None], c["bed_tz"][None, :], c["bed_tz"][:, None])
    cross = (water[:, None] & (fluid & (ph == 1))[None, :]) | \
        ((fluid & (ph == 1))[:, None] & water[None, :])
    facing = (c["bed_tx"][:, None] * c["bed_tx"][None, :]
              + c["bed_tz"][:, None] * c["bed_tz"][None, :]) > 0
    # in full where the water lies 30 deg or more over the grain's bed, not beside it
    grain_first = ~water[:, None]
    over = np.where(grain_first, -1.0, 1.0) * (dz * tx - dx * tz)
    with np.errstate(invalid="ignore", divide="ignore"):
        share = np.clip(np.where(r2 > 0, 2.0 * over / np.sqrt(r2), 0.0), 0.0, 1.0)
    along = np.where(cross & facing & prm.wall_function, share * (px * tx + pz * tz), 0.0)
    fx = -np.sum(px - along * tx, 1)
    fz = -np.sum(pz - along * tz, 1)
    mu_a = c["mu"][:, None]
    mu_b = np.where((fluid & ~c["frozen"])[None, :], c["mu"][None, :], mu_a)
    mu2 = 4 * mu_a * mu_b / (mu_a + mu_b) if prm.harmonic_mean else mu_a + mu_b
    with np.errstate(invalid="ignore", divide="ignore"):
        visc = m_b * mu2 / (rho_a * rho_b) * f * np.where(pair, r2 / (r2 + prm.viscous_eta2), 0)
    visc *= np.where(fluid[None, :], 1.0, prm.wall_viscosity)
    laminar = (prm.laminar | (ph != 0))[:, None]
    fx += np.sum(np.where(laminar, visc * du, 0.0), 1)
    fz += np.sum(np.where(laminar, visc * dw, 0.0), 1)
    approaching = ~laminar & (mu_ab < 0)
    pi = np.where(approaching, -prm.alpha_visc * prm.c0 * mu_ab / (0.5 * (rho_a + rho_b)), 0)
    fx -= np.sum(m_b * pi * f * dx, 1)
    fz -= np.sum(m_b * pi * f * dz, 1)
    sxx = (c["tau_xx"] / c["rho"] ** 2)
    sxz = (c["tau_xz"] / c["rho"] ** 2)
    szz = (c["tau_zz"] / c["rho"] ** 2)
    s_xx = sxx[:, None] + sxx[None, :]
    s_xz = sxz[:, None] + sxz[None, :]
    s_zz = szz[:, None] + szz[None, :]
    fx += np.sum(m_b * f * (s_xx * dx + s_xz * dz), 1)
    fz += np.sum(m_b * f * (s_xz * dx + s_zz * dz), 1)
    same = fluid[None, :] & (ph[:, None] == ph[None, :])
    rho0_a = RHO0[ph][:, None]
    b_a = prm.c0**2 * rho0_a / prm.gamma
    hydro = (rho0_a * ((1 + rho0_a * 9.81 * dz / b_a) ** (1 / prm.gamma) - 1)
             if prm.hydrostatic_correction else 0.0)
    diff = -np.sum(np.where(same, vol_b * (rho_b - rho_a - hydro) * f * r2 / (r2 + prm.eta2), 0), 1)
    out["diffusion"] = np.where(fluid, prm.delta_coef * diff, 0.0)
    out["drho"] = out["drho"] + out["diffusion"]
    out["ax"] = np.where(fluid, fx + prm.body_x, 0.0)
    out["az"] = np.where(fluid, fz + prm.gravity_z, 0.0)
    for name, comp in (("gxx", du * dx), ("gxz", du * dz), ("gzx", dw * dx), ("gzz", dw * dz)):
        out[name] = np.where(fluid, -np.sum(vol_b * f * comp, 1), 0.0)
    out["visc_signal"] = np.where(fluid, np.max(np.where(pair, np.abs(mu_ab), 0), 1), 0.0)
    w_sum = np.sum(w, 1)
    ghost_u = -np.sum(w * c["vx"][None, :], 1) / np.where(w_sum > 0, w_sum, 1)
    ghost_w = -np.sum(w * c["vz"][None, :], 1) / np.where(w_sum > 0, w_sum, 1)
    out["ghost_vx_out"] = np.where(fluid, 0.0, ghost_u)
    out["ghost_vz_out"] = np.where(fluid, 0.0, ghost_w)
    vw = vol_b * w
    v_self = prm.alpha * c["mass"] / c["rho"]
    c_all = v_self + np.sum(np.where(fluid[None, :], vw, 0), 1)
    c_sed = v_self + np.sum(np.where(same, vw, 0), 1)
    out["cv"] = np.where(fluid & (ph == 1), c_sed / c_all, 0.0)
    return out


def solver_loop(c, prm, period, skin=0.05):
    """The production path: cells, list (with a skin beyond 2h), gathered fields, loop."""
    radius = 2 * prm.h * (1 + skin)
    grid = make_grid(c["x"], c["z"], radius, periodic=bool(period), x_lo=0.0, period=period)
    order, cell_start = counting_sort(c["x"], c["z"], grid)
    s = {k: v[order] for k, v in c.items()}
    nl = NeighbourList(len(order), width=8)  # too narrow on purpose: the list must widen
    nl.build(s["x"], s["z"], s["is_fluid"], cell_start, grid, radius)
    n = len(order)
    shown = np.full((n, SHOWN_FIELDS), np.nan)  # every field the loop reads must be written
    gather_fields(s["x"], s["z"], s["rho"], s["press"], s["mass"], s["vx"], s["vz"],
                  s["ghost_vx"], s["ghost_vz"], s["mu"], s["tau_xx"], s["tau_xz"], s["tau_zz"],
                  s["bed_tx"], s["bed_tz"], s["phase"], s["is_fluid"], s["frozen"], shown)
    names = ("drho", "diffusion", "ax", "az", "gxx", "gxz", "gzx", "gzz", "visc_signal",
             "ghost_vx_out", "ghost_vz_out", "cv")
    out = {k: np.full(n, np.nan) for k in names}
    interact(s["x"], s["z"], s["vx"], s["vz"], s["rho"], s["press"], s["mu"], shown, RHO0,
             nl.table, nl.count, np.arange(n), grid, prm, *(out[k] for k in names))
    back = np.empty_like(order)
    back[order] = np.arange(n)
    return {k: v[back] for k, v in out.items()}


@pytest.mark.parametrize("periodic, kw", [
    (False, {}),
    (True, {}),
    (False, {"harmonic": False, "viscous_eta2": 0.01}),
    (False, {"laminar": False, "hydrostatic": False}),
    (True, {"wall_function": True}),
])
@pytest.mark.parametrize("seed", [0, 1])
def test_force_loop_matches_all_pairs_reference(periodic, kw, seed):
    kw = dict(kw)
    c, period = cloud(seed, periodic=periodic, wall_function=kw.get("wall_function", False))
    prm = params(**kw)
    ref = reference(c, prm, period)
    got = solver_loop(c, prm, period)
    walls = ~c["is_fluid"]
    for name, expected in ref.items():
        if name.startswith("ghost"):  # written for boundary particles only
            got[name], expected = got[name][walls], expected[walls]
        scale = np.abs(expected).max()
        assert scale > 0.0, name  # every output is exercised by the cloud
        np.testing.assert_allclose(got[name], expected, rtol=0, atol=1e-10 * scale, err_msg=name)


def test_bits_max_is_the_float_max():
    rng = np.random.default_rng(3)
    values = np.concatenate([rng.exponential(1.0, 50) * 10.0 ** rng.integers(-300, 300, 50),
                             [0.0, 5e-324, np.finfo(float).max, np.inf]])
    for k in range(1, len(values) + 1):
        assert max_nonnegative(values[:k]) == values[:k].max()


def test_the_wall_function_pairs_conserve_momentum():
    """Every pair force is antisymmetric, the wall function's projection included (both
    sides of a water-bed pair drop the pressure along the same tangent): over a cloud
    with no walls and no held grains the internal forces sum to zero. A projection
    along each particle's own tangent would not (the tangents here differ by up to 2
    rad); the sum is compared with the sum of the forces' magnitudes."""
    c, period = cloud(4, wall_function=True)
    c["is_fluid"][:] = True
    c["frozen"][:] = False
    prm = params(wall_function=True)
    got = solver_loop(c, prm, period)
    internal_x = c["mass"] * (got["ax"] - prm.body_x)
    internal_z = c["mass"] * (got["az"] - prm.gravity_z)
    assert abs(internal_x.sum()) < 1e-12 * np.abs(internal_x).sum()
    assert abs(internal_z.sum()) < 1e-12 * np.abs(internal_z).sum()
