"""The sediment skeleton seen column by column: bed surface, effective stress, repose
surface and the bed shear stress of the flow above (docs/sediment_model.md).

The tank is cut into dp-wide columns. Each column's bed surface is the solid level under
it plus the volume of its bed particles (c_v >= bed_fraction) divided by dp: the height
the column's sediment would have if packed from the floor up. A clump carried over a
scour hole therefore adds only its own volume, not its height, and an empty column's
surface is its floor, so a face ending on the floor or at a free toe is seen as one.
The surface is then smoothed over a fixed physical half-width (sediment.surface_smoothing),
so every quantity derived from it is the same at every dp.
"""

import math

import numpy as np
from numba import njit


@njit(cache=True)
def column_of(x, x_lo, dp, ncol):
    return min(max(int((x - x_lo) / dp), 0), ncol - 1)


@njit(cache=True)
def volume_tops(x, phase, is_fluid, cv, mass, rho, sed_phase, x_lo, dp, bed_fraction,
                floor, top):
    """Column surface = solid level + (volume of the column's bed particles) / dp; +inf
    where a column has no solid level (inside a wall)."""
    ncol = top.shape[0]
    top[:] = floor
    for a in range(x.shape[0]):
        if is_fluid[a] and phase[a] == sed_phase and cv[a] >= bed_fraction:
            c = column_of(x[a], x_lo, dp, ncol)
            top[c] += mass[a] / rho[a] / dp


@njit(cache=True)
def smoothed_surface(top, floor, dp, n, surface, slope):
    """Triangular-weighted mean and least-squares slope of the column surfaces within +-n
    columns (only columns with a solid level); NaN where a column holds no bed."""
    ncol = top.shape[0]
    for c in range(ncol):
        surface[c] = np.nan
        slope[c] = 0.0
        if not (math.isfinite(top[c]) and top[c] > floor[c]):
            continue
        sw = 0.0
        sx = 0.0
        sz = 0.0
        sxx = 0.0
        sxz = 0.0
        for k in range(max(c - n, 0), min(c + n + 1, ncol)):
            if not math.isfinite(top[k]):
                continue
            w = n + 1.0 - abs(k - c)
            xk = (k - c) * dp
            sw += w
            sx += w * xk
            sz += w * top[k]
            sxx += w * xk * xk
            sxz += w * xk * top[k]
        surface[c] = sz / sw
        den = sw * sxx - sx * sx
        if den > 0.0:
            slope[c] = (sw * sxz - sx * sz) / den


@njit(cache=True)
def effective_pressure(x, z, phase, is_fluid, cv, sed_phase, x_lo, dp, bed_fraction,
                       surface, rho_buoyant, g_abs, p_eff):
    """p' = rho' g (z_s - z) for bed particles below the smoothed surface z_s; zero for
    grains in suspension or above the surface. rho' is the buoyant density of the
    saturated bed (rho_sat - rho_w) or the bulk density of a dry one."""
    ncol = surface.shape[0]
    for a in range(x.shape[0]):
        p_eff[a] = 0.0
        if not (is_fluid[a] and phase[a] == sed_phase) or cv[a] < bed_fraction:
            continue
        z_s = surface[column_of(x[a], x_lo, dp, ncol)]
        if z_s > z[a]:  # False for NaN (no bed in the column)
            p_eff[a] = rho_buoyant * g_abs * (z_s - z[a])


@njit(cache=True)
def repose_surface(top, dp, tan_repose, repose):
    """The highest surface under the column surfaces whose slope nowhere exceeds
    tan_repose: z_r[c] = min(top[c], z_r[c -+ 1] + tan_repose dp), swept both ways.
    Material above it is a face steeper than the material stands."""
    ncol = top.shape[0]
    step = tan_repose * dp
    prev = np.inf
    for c in range(ncol):  # a wall column (+inf) breaks the chain
        prev = min(top[c], prev + step) if math.isfinite(top[c]) else np.inf
        repose[c] = prev
    prev = np.inf
    for c in range(ncol - 1, -1, -1):
        prev = min(repose[c], prev + step) if math.isfinite(repose[c]) else np.inf
        repose[c] = prev


@njit(cache=True)
def bed_shear_stress(x, z, vx, vz, phase, is_fluid, water_phase, x_lo, dp, surface, slope,
                     n, z_ref, k_s, kappa, rho_w, u_sum, u_count, tau_b):
    """Bed shear stress of every column from the rough-wall log law,
    u_t(eta) = u* / kappa ln(30 eta / k_s), inverted at each water particle between
    z_ref / 2 and 2 z_ref above the smoothed surface (u_t along the surface), averaged
    over the same +-n columns as the surface: tau_b = rho_w u*^2 (0 without water
    there). The height z_ref is physical, so the stress does not hinge on dp."""
    ncol = surface.shape[0]
    u_sum[:] = 0.0
    u_count[:] = 0.0
    for a in range(x.shape[0]):
        if not (is_fluid[a] and phase[a] == water_phase):
            continue
        c = column_of(x[a], x_lo, dp, ncol)
        eta = z[a] - surface[c]  # NaN without bed: fails the test below
        if not (0.5 * z_ref < eta <= 2.0 * z_ref):
            continue
        s = slope[c]
        u_t = (vx[a] + s * vz[a]) / math.sqrt(1.0 + s * s)
        u_sum[c] += kappa * u_t / math.log(30.0 * max(eta, k_s) / k_s)
        u_count[c] += 1.0
    for c in range(ncol):
        tau_b[c] = 0.0
        if not math.isfinite(surface[c]):
            continue
        su = 0.0
        sn = 0.0
        for k in range(max(c - n, 0), min(c + n + 1, ncol)):
            w = n + 1.0 - abs(k - c)
            su += w * u_sum[k]
            sn += w * u_count[k]
        if sn > 0.0:
            u_star = su / sn
            tau_b[c] = rho_w * u_star * u_star
