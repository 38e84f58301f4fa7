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

Unyielded material (sediment.unyielded). `viscous` (the solver's default, PHYSICS.md S8
as written): it is a fluid of viscosity ~mu0 and creeps at a rate ~ stress / mu0 (with
mu0 = 1000 mu_B a submerged slope gentler than phi creeps ~1.7 dp/s at dp = 0.01 and a
0.10 m bed squeezed by the surge flows as a whole). `rigid` (for a bed resting on a
floor; a plug carried between yielded layers, as in bingham_plug, needs `viscous`): the
mu0 -> infinity limit of the plateau; a sediment particle is held still (velocity zero,
position fixed; its density and pressure still evolve) unless it has yielded by one of
two tests:
  1. the Cross model says it flows: K gdot >= 1 with K = mu0 / tau_y (the transition of
     S8, where mu_eff = mu0 / 2): it is sheared by moving neighbours (water or sediment);
  2. the bed surface of its column is steeper than the material can stand: in the
     infinite-slope (lubrication) limit the shear on a horizontal plane at depth d below
     a surface of slope s is rho' g d |s| against tau_y = 3 alpha_phi rho' g d + kappa_c,
     so it fails where rho' g d (|s| - 3 alpha_phi) > kappa_c (|s| > 0.49 for phi = 31
     deg, c = 0); rho' = rho_sat - rho_w (rho_sat when dry). Only material above the
     repose surface (less one dp) can fail this way: the highest surface under the bed
     whose slope nowhere exceeds 3 alpha_phi. A face steeper than that holds the wedge
     between the two in excess; it lets that whole wedge go (a physical size, the same
     at every dp), not the floor under it, and a flat bed only from its top layer.
Only bed (c_v >= bed_fraction) is held: a sediment particle entrained into the water is in
transport (held in a 3 m/s jet, continuity compressed it, its p' and so its tau_y rose and
kept it held: the density guard stopped a dp = 0.005 study run at t = 0.51 s).
A held particle still gets gdot from its neighbours, so erosion starts where the flow
shears the bed, and a failing face lets go layer by layer; moving particles keep the
Bingham-Cross viscosity of S8, and a held neighbour is a rigid base to them (the pair
viscosity takes the moving particle's own mu, as at a wall: solver/forces.py).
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
    rigid_unyielded: bool  # sediment.unyielded = rigid (module docstring)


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
def column_tops(x, z, phase, is_fluid, cv, sed_phase, x_lo, dp, bed_fraction, top):
    """Index of the highest bed particle (c_v >= bed_fraction) of every dp-wide column,
    -1 where a column has none."""
    ncol = top.shape[0]
    top[:] = -1
    for a in range(x.shape[0]):
        if is_fluid[a] and phase[a] == sed_phase and cv[a] >= bed_fraction:
            c = min(max(int((x[a] - x_lo) / dp), 0), ncol - 1)
            if top[c] < 0 or z[a] > z[top[c]]:
                top[c] = a


@njit(cache=True)
def effective_pressure(x, z, press, phase, is_fluid, sed_phase, x_lo, dp, top, rp, p_eff):
    """p' of every sediment particle by the column method of the module docstring."""
    n = x.shape[0]
    ncol = top.shape[0]
    if not rp.saturated:
        for a in range(n):
            p_eff[a] = max(press[a], 0.0) if (is_fluid[a] and phase[a] == sed_phase) else 0.0
        return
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


@njit(cache=True)
def surface_slopes(z, top, dp, slope, reach=3):
    """Bed-surface slope of every column, a least-squares line through the tops of the
    bed columns within +-reach (a two-point difference on the lattice staircase is off by
    up to dp / (2 reach dp)); NaN without bed."""
    ncol = top.shape[0]
    for c in range(ncol):
        slope[c] = np.nan
        if top[c] < 0:
            continue
        sx = 0.0
        sz = 0.0
        sxx = 0.0
        sxz = 0.0
        m = 0
        for k in range(max(c - reach, 0), min(c + reach + 1, ncol)):
            if top[k] < 0:
                continue
            xk = (k - c) * dp
            zk = z[top[k]]
            sx += xk
            sz += zk
            sxx += xk * xk
            sxz += xk * zk
            m += 1
        den = m * sxx - sx * sx
        slope[c] = (m * sxz - sx * sz) / den if m > 1 and den > 0.0 else 0.0


@njit(cache=True)
def repose_surface(z, top, floor, dp, tan_repose, repose):
    """The highest surface under the bed surface whose slope nowhere exceeds tan_repose:
    z_r[c] = min(z_s[c], z_r[c -+ 1] + tan_repose dp), swept left to right and back. The
    bed surface z_s is the column top + dp/2, and the solid level floor[c] where a column
    has no bed (a bed ending at a free toe is unsupported there; +inf: no constraint)."""
    ncol = top.shape[0]
    reach = tan_repose * dp
    prev = np.inf
    for c in range(ncol):
        z_s = z[top[c]] + 0.5 * dp if top[c] >= 0 else floor[c]
        prev = min(z_s, prev + reach)
        repose[c] = prev
    prev = np.inf
    for c in range(ncol - 1, -1, -1):
        prev = min(repose[c], prev + reach)
        repose[c] = prev


@njit(cache=True)
def hold_unyielded(x, z, phase, is_fluid, cv, gamma_dot, p_eff, sed_phase, x_lo, dp, top,
                   rp, floor, slope, repose, frozen):
    """Rigid unyielded sediment (module docstring): frozen[a] is True where sediment
    particle a has not yielded by either test and is held still."""
    surface_slopes(z, top, dp, slope)
    repose_surface(z, top, floor, dp, 3.0 * rp.alpha_phi, repose)
    ncol = top.shape[0]
    rho_buoyant = rp.rho_sediment - (rp.rho_water if rp.saturated else 0.0)
    for a in range(x.shape[0]):
        frozen[a] = False
        if not (is_fluid[a] and phase[a] == sed_phase) or cv[a] < rp.bed_fraction:
            continue  # only bed is held: a grain carried in the water is in transport
        tau_y = yield_stress(p_eff[a], rp.alpha_phi, rp.kappa_c)
        if tau_y <= 0.0 or rp.mu0 * gamma_dot[a] >= tau_y:
            continue  # no strength, or the Cross model says it flows (K gdot >= 1)
        c = min(max(int((x[a] - x_lo) / dp), 0), ncol - 1)
        if top[c] >= 0 and z[a] > repose[c] - dp:
            depth = z[top[c]] + 0.5 * dp - z[a]
            drive = rho_buoyant * rp.g_abs * depth
            if drive * (abs(slope[c]) - 3.0 * rp.alpha_phi) > rp.kappa_c:
                continue  # the face is steeper than the material stands
        frozen[a] = True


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
