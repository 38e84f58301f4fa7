"""The bed as a rough wall (sediment.bed_condition = wall_function): one law sets both the
water's resistance over the bed and the stress the bed feels (docs/sediment_model.md,
section 4a).

A particle bed is no wall to SPH water: the pressure forces between disordered water and
grain particles act on the relief of the particles themselves, a roughness of the order
of dp that no grain has, and hold the water's first layer almost at rest. Under this
condition a water-bed pair keeps only the part of its pressure force normal to the bed
(engine/forces.py, the tangent each bed particle shows), and the tangential stress
between the water and the bed is the rough-wall log law's (Nikuradse roughness k_s):

    tau_w = rho_w [kappa / ln(30 eta / k_s)]^2 |u_r| u_r,

with u_r the velocity of the water's first layer (the water less than one particle
above the smoothed bed surface, or below it) relative to the bed's top layer of grains,
along the bed, and eta the layer's mean height above the surface, at least half a
particle spacing (the height of a particle's centre resting on the bed) and e k_s / 30
(where the logarithm is 1). The column sums are smoothed over the same +-n columns as
the surface. Each column's layer of water loses tau_w dp (a unit width) in proportion to
its mass and the column's top layer of grains gains it, so the momentum the water loses
is the momentum the bed receives; a held grain's share goes into the ground, as does a
held grain's pair force. Where a column has no grains in its top layer (a bare floor)
there is no wall function. The stress the closures read, tau_b, is |tau_w| times the
water's cover of the layer (its water mass over a full layer's, rho_w dp^2).
"""

import math

from numba import njit

from dam_scour.sediment.skeleton import column_of

# column sums of wall_stress, in this order along its `sums` argument
(WATER_MASS, WATER_MOMENTUM, WATER_HEIGHT, BED_MASS, BED_MOMENTUM) = range(5)
COLUMN_SUMS = 5


@njit(cache=True)
def _tangent(slope):
    """The unit tangent (along +x) of a bed of this slope."""
    inv = 1.0 / math.sqrt(1.0 + slope * slope)
    return inv, slope * inv


@njit(cache=True)
def _on_column(xa, za, x_lo, dp, surface, slope):
    """(column, height above its smoothed surface, the bed's tangent there) of a
    position; the height is not finite where the column has no bed."""
    c = column_of(xa, x_lo, dp, surface.shape[0])
    tx, tz = _tangent(slope[c])
    return c, za - surface[c], tx, tz


@njit(cache=True)
def wall_stress(x, z, vx, vz, mass, phase, is_fluid, cv, water_phase, sed_phase, x_lo, dp,
                bed_fraction, surface, slope, n, k_s, kappa, rho_w, sums, tau_w, tau_b):
    """tau_w (signed, along the bed's tangent) and tau_b = cover |tau_w| of every column;
    sums[k, c] holds the column's layer sums afterwards (apply_wall_stress reads them)."""
    ncol = surface.shape[0]
    sums[:, :] = 0.0
    for a in range(x.shape[0]):
        if not is_fluid[a]:
            continue
        c, eta, tx, tz = _on_column(x[a], z[a], x_lo, dp, surface, slope)
        if not math.isfinite(eta):
            continue
        u_t = vx[a] * tx + vz[a] * tz
        if phase[a] == water_phase and eta < dp:
            sums[WATER_MASS, c] += mass[a]
            sums[WATER_MOMENTUM, c] += mass[a] * u_t
            sums[WATER_HEIGHT, c] += mass[a] * eta
        elif phase[a] == sed_phase and cv[a] >= bed_fraction and -dp < eta <= 0.0:
            sums[BED_MASS, c] += mass[a]
            sums[BED_MOMENTUM, c] += mass[a] * u_t
    z_least = max(0.5 * dp, math.e * k_s / 30.0)
    full_layer = rho_w * dp * dp
    for c in range(ncol):
        tau_w[c] = 0.0
        tau_b[c] = 0.0
        if not math.isfinite(surface[c]) or sums[BED_MASS, c] <= 0.0:
            continue
        m_w = 0.0
        p_w = 0.0
        h_w = 0.0
        m_s = 0.0
        p_s = 0.0
        weight = 0.0
        for k in range(max(c - n, 0), min(c + n + 1, ncol)):
            w = n + 1.0 - abs(k - c)
            m_w += w * sums[WATER_MASS, k]
            p_w += w * sums[WATER_MOMENTUM, k]
            h_w += w * sums[WATER_HEIGHT, k]
            m_s += w * sums[BED_MASS, k]
            p_s += w * sums[BED_MOMENTUM, k]
            weight += w
        if m_w <= 0.0:
            continue
        u_rel = p_w / m_w - p_s / m_s
        k = kappa / math.log(30.0 * max(h_w / m_w, z_least) / k_s)
        tau_w[c] = rho_w * k * k * abs(u_rel) * u_rel
        cover = min(m_w / (weight * full_layer), 1.0)
        tau_b[c] = cover * abs(tau_w[c])


@njit(cache=True)
def apply_wall_stress(x, z, mass, phase, is_fluid, cv, water_phase, sed_phase, x_lo, dp,
                      bed_fraction, surface, slope, sums, tau_w, ax, az, bed_tx, bed_tz):
    """The column's layer of water loses tau_w dp, its top layer of grains gains it, each
    in proportion to mass, along the bed; every bed grain (c_v >= bed_fraction) and all
    water above the bed show the bed's tangent to the pair sums (a pair of the two drops
    its pressure along it), every other particle (0, 0)."""
    for a in range(x.shape[0]):
        bed_tx[a] = 0.0
        bed_tz[a] = 0.0
        if not is_fluid[a]:
            continue
        c, eta, tx, tz = _on_column(x[a], z[a], x_lo, dp, surface, slope)
        if not math.isfinite(eta):
            continue
        force = tau_w[c] * dp
        if phase[a] == water_phase:
            if eta > 0.0:
                bed_tx[a] = tx
                bed_tz[a] = tz
            if eta < dp and sums[BED_MASS, c] > 0.0 and sums[WATER_MASS, c] > 0.0:
                acc = -force / sums[WATER_MASS, c]
                ax[a] += acc * tx
                az[a] += acc * tz
        elif phase[a] == sed_phase and cv[a] >= bed_fraction:
            bed_tx[a] = tx
            bed_tz[a] = tz
            if -dp < eta <= 0.0 and sums[WATER_MASS, c] > 0.0:
                acc = force / sums[BED_MASS, c]
                ax[a] += acc * tx
                az[a] += acc * tz
