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
def unsupported(z, top, dp):
    """A particle whose bottom lies more than a spacing above its column's packed surface
    has no skeleton under it (a clump in mid-water): it is carried, not bed."""
    return z - 0.5 * dp > top + dp  # False for a wall column (top = +inf)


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
def wall_law_weight(eta, z_ref):
    """Weight of a water particle eta above the bed in the wall-law estimate: zero below
    z_ref / 2 and above 4 z_ref, one at z_ref, linear in log2(eta / z_ref) between. It
    goes to zero at both ends, so the estimate changes continuously as particles cross
    them, and reaches far enough up that water above a sheet of moving grains a few
    centimetres thick still counts, in part (bed_shear_stress's cover)."""
    if not (0.5 * z_ref < eta < 4.0 * z_ref):  # False for NaN
        return 0.0
    octaves = math.log2(eta / z_ref)
    return 1.0 + octaves if octaves < 0.0 else 1.0 - 0.5 * octaves


def band_mean_log_height(z_ref, samples=20001) -> float:
    """<ln(eta / z_ref)> over the wall law's height range, weighted by wall_law_weight,
    for water spread evenly in height: 0.426, whatever z_ref (the range scales with it)."""
    from scipy.integrate import trapezoid

    eta = np.linspace(0.5 * z_ref, 4.0 * z_ref, samples)
    w = np.array([wall_law_weight(e, z_ref) for e in eta])
    return float(trapezoid(w * np.log(eta / z_ref), eta) / trapezoid(w, eta))


def log_law_drag_coefficient(z_ref, k_s, kappa) -> float:
    """The drag coefficient C_D of the quadratic-drag bed shear stress that matches the
    rough-wall log law (u = u*/kappa ln(30 eta / k_s), Soulsby 1997) for the velocity it
    multiplies: the weighted mean U over the wall law's range around z_ref, not a
    depth mean. tau_b = rho_w C_D U^2 = rho_w u*^2 for a log-law flow gives
    C_D = [kappa / (ln(30 z_ref / k_s) + <ln(eta / z_ref)>)]^2: 0.0078 for the PVC
    (k_s = 8.75 mm) at z_ref = 2 cm. Soulsby's 0.0025 is a depth-mean velocity's C_D
    over sand in a flow about 2 m deep."""
    return (kappa / (math.log(30.0 * z_ref / k_s) + band_mean_log_height(z_ref))) ** 2


@njit(cache=True)
def bed_shear_stress(x, z, vx, vz, mass, rho, phase, is_fluid, water_phase, x_lo, dp,
                     surface, slope, n, z_ref, k_s, kappa, rho_w, cover_lo, cover_hi,
                     drag_root, u_sum, u_weight, u_volume, tau_b):
    """Bed shear stress of every column from the rough-wall log law,
    u_t(eta) = u* / kappa ln(30 eta / k_s), inverted at each water particle between
    z_ref / 2 and 4 z_ref above the smoothed surface (u_t along the surface; weighted by
    wall_law_weight), averaged over the same +-n columns as the surface:
    tau_b = f rho_w u*^2. With drag_root = sqrt(C_D) > 0, a quadratic drag instead:
    u* = sqrt(C_D) U, U the same weighted mean of u_t, no profile assumed. The height
    z_ref is physical, so the stress does not hinge on dp. f is the water's cover of that
    range: the weighted water volume over the weighted volume of the range (dp z_ref /
    ln 2 a column), ramped from 0 at cover_lo to 1 at cover_hi. A flow over the bed fills
    the range (f = 1); spray flying over a dry bed does not, and shears nothing."""
    ncol = surface.shape[0]
    u_sum[:] = 0.0
    u_weight[:] = 0.0
    u_volume[:] = 0.0
    for a in range(x.shape[0]):
        if not (is_fluid[a] and phase[a] == water_phase):
            continue
        c = column_of(x[a], x_lo, dp, ncol)
        eta = z[a] - surface[c]  # NaN without bed: weight 0
        w = wall_law_weight(eta, z_ref)
        if w <= 0.0:
            continue
        s = slope[c]
        u_t = (vx[a] + s * vz[a]) / math.sqrt(1.0 + s * s)
        if drag_root > 0.0:
            u_sum[c] += w * drag_root * u_t
        else:
            u_sum[c] += w * kappa * u_t / math.log(30.0 * max(eta, k_s) / k_s)
        u_weight[c] += w
        u_volume[c] += w * mass[a] / rho[a]
    range_volume = dp * z_ref / math.log(2.0)  # dp times the integral of the weight
    for c in range(ncol):
        tau_b[c] = 0.0
        if not math.isfinite(surface[c]):
            continue
        su = 0.0
        sn = 0.0
        sv = 0.0
        sw = 0.0
        for k in range(max(c - n, 0), min(c + n + 1, ncol)):
            w = n + 1.0 - abs(k - c)
            su += w * u_sum[k]
            sn += w * u_weight[k]
            sv += w * u_volume[k]
            sw += w
        if sn > 0.0:
            u_star = su / sn
            cover = sv / (sw * range_volume)
            f = min(max((cover - cover_lo) / (cover_hi - cover_lo), 0.0), 1.0)
            tau_b[c] = f * rho_w * u_star * u_star
