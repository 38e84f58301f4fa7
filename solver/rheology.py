"""Viscoplastic sediment (PHYSICS.md section 5): shear rate (S6), Drucker-Prager yield
stress from the effective pressure (S7), Bingham-Cross viscosity (S8), Vand suspension.

Effective pressure p' (our design, as PHYSICS.md allows). The pore water is taken as
hydrostatic below the local bed surface, column by column:
    p_w(z) = p_s + rho_w g (z_s - z),   p' = max(p - p_w, 0),
where z_s is the bed surface in the particle's column (dp wide; top of the sediment that
is still bed, c_v >= bed_fraction, plus dp/2) and p_s the total pressure at that surface,
extrapolated from the top bed particle of the column: p_s = p_top - rho_sat g dp/2.
In a still saturated bed this gives p' = (rho_sat - rho_w) g (z_s - z): the skeleton
carries the buoyant weight, whatever depth of water lies above (test_sediment.py checks
both). Without water in the scene (dry granular material) p' = max(p, 0).
"""

import math
from typing import NamedTuple

import numpy as np
from numba import njit, prange


class RheologyParams(NamedTuple):
    alpha_phi: float  # tan(phi) / sqrt(9 + 12 tan^2 phi)
    kappa_c: float  # 3 c / sqrt(9 + 12 tan^2 phi)
    mu_bingham: float  # mu_B = mu_infinity
    mu0: float  # mu_0 = mu0_factor mu_B, viscosity of unyielded material
    mu_water: float
    suspension_fraction: float  # c_v below which Vand's suspension viscosity applies
    bed_fraction: float  # c_v at or above which a particle is bed
    rho_water: float
    rho_sediment: float
    g_abs: float
    saturated: bool  # False: dry granular material, p' = p


def drucker_prager(phi_deg, cohesion):
    """(alpha_phi, kappa_c) of the cone matched to Mohr-Coulomb in plane strain (S7)."""
    t = math.tan(math.radians(phi_deg))
    root = math.sqrt(9.0 + 12.0 * t * t)
    return t / root, 3.0 * cohesion / root


@njit(cache=True)
def shear_rate(dudx, dudz, dwdx, dwdz):
    """(S6): sqrt(2 (du/dx)^2 + 2 (dw/dz)^2 + (du/dz + dw/dx)^2)."""
    s = dudz + dwdx
    return math.sqrt(2.0 * dudx * dudx + 2.0 * dwdz * dwdz + s * s)


@njit(cache=True)
def yield_stress(p_eff, alpha_phi, kappa_c):
    """(S7): tau_y = 3 alpha_phi p' + kappa_c."""
    return 3.0 * alpha_phi * p_eff + kappa_c


@njit(cache=True)
def cross_viscosity(tau_y, gamma_dot, mu_b, mu0):
    """(S8): mu_eff = mu0 (tau_y + mu_B gdot) / (tau_y + mu0 gdot).

    At tau_y = 0 and gdot = 0 the limit tau_y -> 0 (mu_B) is taken."""
    den = tau_y + mu0 * gamma_dot
    if den <= 0.0:
        return mu_b
    return mu0 * (tau_y + mu_b * gamma_dot) / den


@njit(cache=True)
def vand_viscosity(cv, mu_water):
    """Vand (1948): mu = mu_w exp(2.5 c_v / (1 - 39/64 c_v))."""
    return mu_water * math.exp(2.5 * cv / (1.0 - 39.0 / 64.0 * cv))


@njit(cache=True)
def effective_pressure(x, z, press, phase, is_fluid, cv, sed_phase, x_lo, dp, ncol, rp, p_eff):
    """p' of every sediment particle by the column method of the module docstring."""
    n = x.shape[0]
    if not rp.saturated:
        for a in range(n):
            p_eff[a] = max(press[a], 0.0) if (is_fluid[a] and phase[a] == sed_phase) else 0.0
        return
    top = np.full(ncol, -1, np.int64)
    for a in range(n):
        if is_fluid[a] and phase[a] == sed_phase and cv[a] >= rp.bed_fraction:
            c = min(max(int((x[a] - x_lo) / dp), 0), ncol - 1)
            if top[c] < 0 or z[a] > z[top[c]]:
                top[c] = a
    for a in range(n):
        if not (is_fluid[a] and phase[a] == sed_phase):
            p_eff[a] = 0.0
            continue
        c = min(max(int((x[a] - x_lo) / dp), 0), ncol - 1)
        t = top[c]
        if t < 0:
            p_eff[a] = 0.0
            continue
        z_s = z[t] + 0.5 * dp
        p_s = press[t] - rp.rho_sediment * rp.g_abs * 0.5 * dp
        p_w = p_s + rp.rho_water * rp.g_abs * (z_s - z[a])
        p_eff[a] = max(press[a] - p_w, 0.0)


@njit(parallel=True, cache=True)
def sediment_viscosity(gxx, gxz, gzx, gzz, cv, p_eff, phase, is_fluid, sed_phase, rp,
                       mu, gamma_dot):
    """Effective viscosity of every sediment particle for the next force evaluation."""
    for a in prange(mu.shape[0]):
        if not (is_fluid[a] and phase[a] == sed_phase):
            continue
        gd = shear_rate(gxx[a], gxz[a], gzx[a], gzz[a])
        gamma_dot[a] = gd
        if cv[a] < rp.suspension_fraction:
            mu[a] = vand_viscosity(cv[a], rp.mu_water)
        else:
            tau_y = yield_stress(p_eff[a], rp.alpha_phi, rp.kappa_c)
            mu[a] = cross_viscosity(tau_y, gd, rp.mu_bingham, rp.mu0)
