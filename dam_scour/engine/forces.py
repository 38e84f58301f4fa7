"""The particle interaction loop: continuity (S3) with delta-SPH (S4), momentum (S5).

Gather form: `prange` over the particle a being updated; each a reads its neighbours b
(from the step's neighbour list, engine/neighbours.py) and writes only its own entries,
so there are no races. One pass per force evaluation also accumulates the velocity
gradient of a, from which the SPS stress (and, for sediment, the rheology) of the *next*
evaluation is computed, as DualSPHysics does.

Vectorised: the loop over a's neighbours has no branch (every choice is a select), no
division check (error_model="numpy") and no float max (the time-step signal is reduced
as the integer bits of a non-negative float, which order the same way), so LLVM runs it
over 4 neighbours at a time (AVX2); what a neighbour contributes (its position, V_b, rho_b,
p_b, tau_b/rho_b^2, the velocity and viscosity it shows) is written once per evaluation
into one row of a record a particle (`gather_fields`), so a pair reads one place in
memory, not fourteen arrays. The record may be float32 (physics.pair_fields): a pair
then reads half the bytes, and its terms are still computed and summed in float64, with
a's own position, density and pressure read from its own row, so that both sides of a
pair see the same rounded values and its geometry is exact for them. The rounding,
2^-24 of each field (about 3e-5 dp of a position in the study's tank), is 30 times below
the realizations' 1e-3 dp perturbation. docs/performance.md has what each of these
choices gained.

Viscous term (choice (i) of docs/model.md section 4, the Morris / Lo & Shao operator):
    sum_b m_b (mu_a + mu_b) / (rho_a rho_b) * (r_ab . grad W) / (r^2 + eta^2) * u_ab,
where (mu_a + mu_b) stands for twice the pair viscosity: by default (physics.
viscosity_mean) the harmonic mean 2 mu_a mu_b / (mu_a + mu_b), which across a water-
sediment interface is set by the smaller viscosity, or the arithmetic mean, which for
equal densities is the Lo & Shao form 4 nu r.gradW / ((rho_a + rho_b)(r^2 + eta^2)) u_ab.
A boundary neighbour and a held sediment particle (sediment.unyielded = rigid) take mu_a:
both are a rigid base, whose shear stress is that of the material flowing over it (a held
particle's own mu ~ mu0 glued a released layer to it: a failing face crept at ~1 mm/s).
A boundary neighbour also gives, in the viscous term and the velocity gradient only, the
no-slip ghost velocity of Adami et al. (2012, J. Comput. Phys. 231:7057):
u_ghost = 2 u_wall - (Shepard average of the fluid velocity around the wall particle).
A wall velocity of zero alone would let the fluid slip (a Poiseuille profile 14 % fast
at D = 20 dp). The ghost velocity is gathered by the wall particles in the same loop
and used one evaluation later (double-buffered: no array is read and written in one
parallel loop).

The loop is compiled with fastmath (its reassociation vectorises the sums: steps 1.6-1.9x
faster at dp = 0.005, docs/performance.md; a run loads it from the cache, compiled there
by engine/precompile.py, so that its results do not depend on the cache): it checks
nothing for NaN itself; the state guard (integrator.check_state,
compiled without fastmath) does. A pair at r = 0 (two particles on one spot) contributes
nothing instead of a NaN.
The regulariser eta^2 of the viscous term defaults to 0 (physics.viscous_eta2_factor):
for the Wendland kernel r.gradW/r^2 = (1/r) dW/dr is finite at r = 0, so eta only
biases the operator; with eta^2 = 0.01 h^2 the discrete Laplacian of a parabola on the
lattice is 2 % low and the Poiseuille profile 2.8 % fast (0.8 % with eta = 0).
Artificial viscosity (water, physics.viscosity = artificial) replaces the laminar term:
Pi_ab = -alpha c0 mu_ab / rho_ab for approaching pairs, mu_ab = h u_ab.r_ab / (r^2 + eta^2).
SPS (Dalrymple & Rogers 2006): + sum_b m_b (tau_a/rho_a^2 + tau_b/rho_b^2) . grad W.
"""

import math
from typing import NamedTuple

from llvmlite import ir
from numba import njit, prange, types
from numba.extending import intrinsic

from dam_scour.engine.cells import min_image


class ForceParams(NamedTuple):
    h: float
    alpha: float  # kernel normalisation alpha_D
    support2: float  # (2h)^2
    eta2: float
    viscous_eta2: float  # eta^2 of the viscous term (default 0: see module docstring)
    c0: float
    gravity_z: float
    body_x: float
    delta_coef: float  # 2 delta h c0, 0 to switch density diffusion off
    hydrostatic_correction: bool  # False: Molteni-Colagrossi term
    gamma: float
    laminar: bool  # False: Monaghan artificial viscosity for water (phase 0)
    alpha_visc: float
    wall_viscosity: float  # multiplies the viscous term with boundary neighbours
    harmonic_mean: bool  # pair viscosity: harmonic (True) or arithmetic mean of mu_a, mu_b
    sediment_phase: int  # phase index whose sediment fraction c_v is gathered
    track_fraction: bool  # False in scenes without sediment (nothing is gathered)
    # sediment.bed_condition = wall_function: water-bed pairs drop their pressure along
    # the bed (the tangents the particles show)
    wall_function: bool = False


@intrinsic
def float_bits(typingctx, value):
    """The IEEE-754 bits of a float64 as an int64: for non-negative floats they order as
    the floats do, and an integer max is a reduction LLVM vectorises (a float max is not)."""
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.IntType(64))
    return types.int64(types.float64), codegen


@intrinsic
def bits_float(typingctx, bits):
    """Inverse of float_bits."""
    def codegen(context, builder, signature, args):
        return builder.bitcast(args[0], ir.DoubleType())
    return types.float64(types.int64), codegen


@njit(cache=True)
def pair_geometry(xa, za, xb, zb, period, inv_period, inv_h, support2):
    """(dx, dz, r^2, q, t = 1 - q/2) of a listed pair; t = 0 outside the support (the list
    holds a skin beyond 2h) and for a pair on one spot, which then contributes nothing."""
    dx = min_image(float(xa) - xb, period, inv_period)  # exact for float32 records
    dz = float(za) - zb
    r2 = dx * dx + dz * dz
    q = math.sqrt(r2) * inv_h
    t = 1.0 - 0.5 * q
    return dx, dz, r2, q, (t if (r2 < support2) & (r2 > 0.0) else 0.0)


@njit(cache=True)
def hydrostatic_density_difference(dz, rho0, gamma, g_abs, c0):
    """Delta rho^H_ba = rho0 [(1 + rho0 |g| dz / B)^(1/gamma) - 1], dz = z_a - z_b.

    Evaluated by its Taylor series to third order in s = rho0 |g| dz / B = gamma |g| dz / c0^2:
    |dz| < 2h keeps |s| < 0.05 for any accepted c0, so the truncation error is below
    1e-7 of the term, and the loop avoids a pow() per pair.
    """
    s = gamma * g_abs * dz / (c0 * c0)
    ig = 1.0 / gamma
    return rho0 * s * ig * (1.0 + s * (ig - 1.0) * (0.5 + s * (ig - 2.0) / 6.0))


# columns of the record a particle shows its neighbours in one evaluation (`shown`)
(SHOWN_X, SHOWN_Z, SHOWN_VX, SHOWN_VZ, SHOWN_VOL, SHOWN_RHO, SHOWN_PRESS, SHOWN_KIND,
 SHOWN_MU, SHOWN_SXX, SHOWN_SXZ, SHOWN_SZZ, SHOWN_TX, SHOWN_TZ) = range(14)
SHOWN_FIELDS = 14


@njit(parallel=True, cache=True)
def gather_fields(x, z, rho, press, mass, vx, vz, ghost_vx, ghost_vz, mu, tau_xx, tau_xz,
                  tau_zz, bed_tx, bed_tz, phase, is_fluid, frozen, shown):
    """What a particle shows its neighbours in one evaluation, one row of `shown` a
    particle (the pair loop reads a neighbour's fields from one place in memory, not
    from fourteen arrays): position, V = m / rho, rho, p; its phase, or -1 for a boundary
    particle (kind); the viscosity a neighbour pairs with, or -1 where the neighbour
    must take its own (a wall, a held sediment particle); the velocity of the viscous
    term and the velocity gradient (the no-slip ghost velocity for a wall); tau / rho^2
    of the SPS stress; under the wall function the bed's tangent at a bed grain and at
    water above the bed (sediment/wall_function.py), (0, 0) elsewhere."""
    for b in prange(rho.shape[0]):
        inv = 1.0 / rho[b]
        fluid = is_fluid[b]
        row = shown[b]
        row[SHOWN_X] = x[b]
        row[SHOWN_Z] = z[b]
        row[SHOWN_VX] = vx[b] if fluid else ghost_vx[b]
        row[SHOWN_VZ] = vz[b] if fluid else ghost_vz[b]
        row[SHOWN_VOL] = mass[b] * inv
        row[SHOWN_RHO] = rho[b]
        row[SHOWN_PRESS] = press[b]
        row[SHOWN_KIND] = phase[b] if fluid else -1.0
        row[SHOWN_MU] = mu[b] if fluid and not frozen[b] else -1.0
        row[SHOWN_SXX] = tau_xx[b] * inv * inv
        row[SHOWN_SXZ] = tau_xz[b] * inv * inv
        row[SHOWN_SZZ] = tau_zz[b] * inv * inv
        row[SHOWN_TX] = bed_tx[b]
        row[SHOWN_TZ] = bed_tz[b]


@njit(parallel=True, cache=True, fastmath=True, error_model="numpy")
def interact(x, z, vx, vz, rho, press, mu, shown, rho0_phase, table, count, rows, grid,
             prm, drho, diffusion, ax, az, gxx, gxz, gzx, gzz, visc_signal, ghost_vx_out,
             ghost_vz_out, cv):
    """One force evaluation over the neighbour list (table, count) of the particles
    `rows` (all of them, or those woken by a release: Simulation.wake); writes drho/dt (and
    its delta-SPH part alone, `diffusion`),
    acceleration, velocity gradient, max_b |h u_ab.r_ab/(r^2+eta^2)| (for the time step)
    of every particle, the no-slip ghost velocity of every boundary particle and the
    sediment volume fraction c_v = sum_sed V_b W_ab / sum_fluid V_b W_ab of sediment.
    A neighbour's values come from its row of `shown` (gather_fields); so do a fluid
    particle's own, but for its viscosity mu[a] (its row shows -1 while it is held); a
    boundary particle's own velocity and density come from the arrays."""
    h = prm.h
    alpha = prm.alpha
    fac0 = -5.0 * alpha / (h * h)
    inv_h = 1.0 / h
    support2 = prm.support2
    period = grid.period
    inv_period = grid.inv_period
    g_abs = abs(prm.gravity_z)
    hydrostatic = 1.0 if prm.hydrostatic_correction else 0.0
    wall_function = prm.wall_function
    for i in prange(rows.shape[0]):
        a = rows[i]
        own = shown[a]
        # a's position, and below its density and pressure, as its neighbours see them
        # (rounded alike on both sides of a pair when the record is float32)
        xa = float(own[SHOWN_X])
        za = float(own[SHOWN_Z])
        m = count[a]
        cont = 0.0
        if own[SHOWN_KIND] < 0.0:
            # a boundary particle evolves its density and gathers the fluid velocity
            # around it for the no-slip ghost velocity (its list holds fluid only); its
            # row shows the ghost velocity, so its own comes from the arrays
            vxa = vx[a]
            vza = vz[a]
            rhoa = rho[a]
            w_sum = 0.0
            wu_sum = 0.0
            ww_sum = 0.0
            for k in range(m):
                nb = shown[table[a, k]]
                dx, dz, r2, q, t = pair_geometry(xa, za, nb[SHOWN_X], nb[SHOWN_Z], period,
                                                 inv_period, inv_h, support2)
                ub = nb[SHOWN_VX]  # = vx[b]: the list of a boundary particle holds fluid only
                wb = nb[SHOWN_VZ]
                cont += nb[SHOWN_VOL] * fac0 * t * t * t * ((vxa - ub) * dx + (vza - wb) * dz)
                w = alpha * t * t * t * t * (2.0 * q + 1.0)
                w_sum += w
                wu_sum += w * ub
                ww_sum += w * wb
            drho[a] = rhoa * cont
            diffusion[a] = 0.0
            ax[a] = 0.0
            az[a] = 0.0
            ghost_vx_out[a] = -wu_sum / w_sum if w_sum > 0.0 else 0.0
            ghost_vz_out[a] = -ww_sum / w_sum if w_sum > 0.0 else 0.0
            gxx[a] = 0.0
            gxz[a] = 0.0
            gzx[a] = 0.0
            gzz[a] = 0.0
            visc_signal[a] = 0.0
            cv[a] = 0.0
            continue
        rhoa = float(own[SHOWN_RHO])
        pa = float(own[SHOWN_PRESS])
        vxa = float(own[SHOWN_VX])  # a fluid particle shows its own velocity
        vza = float(own[SHOWN_VZ])
        ka = own[SHOWN_KIND]
        ph = int(ka)
        mua = mu[a]
        inv_rhoa = 1.0 / rhoa
        txa = float(own[SHOWN_SXX])
        txza = float(own[SHOWN_SXZ])
        tza = float(own[SHOWN_SZZ])
        bed_txa = float(own[SHOWN_TX])
        bed_tza = float(own[SHOWN_TZ])
        rho0a = rho0_phase[ph]
        # artificial viscosity is a water option; sediment always uses its rheology
        laminar_a = prm.laminar or ph != 0
        lam = 1.0 if laminar_a else 0.0
        av = 0.0 if laminar_a else prm.alpha_visc * prm.c0
        sed_a = prm.track_fraction and ph == prm.sediment_phase
        cv_all = alpha * float(own[SHOWN_VOL])  # V_a W(0): c_v includes the particle itself
        cv_sed = cv_all
        diff = 0.0
        fx = 0.0
        fz = 0.0
        dudx = 0.0
        dudz = 0.0
        dwdx = 0.0
        dwdz = 0.0
        sig_bits = 0
        for k in range(m):
            nb = shown[table[a, k]]
            dx, dz, r2, q, t = pair_geometry(xa, za, nb[SHOWN_X], nb[SHOWN_Z], period,
                                             inv_period, inv_h, support2)
            inside = t > 0.0
            f = fac0 * t * t * t  # grad_a W_ab = f * r_ab
            volb = nb[SHOWN_VOL]
            rhob = nb[SHOWN_RHO]
            pb = nb[SHOWN_PRESS]
            kb = nb[SHOWN_KIND]
            fluid_b = kb >= 0.0
            ub = nb[SHOWN_VX]
            wb = nb[SHOWN_VZ]
            # continuity sees a wall at rest; the viscous terms its no-slip ghost velocity
            cont += volb * f * ((vxa - (ub if fluid_b else 0.0)) * dx
                                + (vza - (wb if fluid_b else 0.0)) * dz)
            same = kb == ka  # a fluid neighbour of a's own phase
            vw = volb * alpha * t * t * t * t * (2.0 * q + 1.0)
            cv_all += vw if fluid_b else 0.0
            cv_sed += vw if same else 0.0
            dvx = vxa - ub
            dvz = vza - wb
            ieta = 1.0 / (r2 + prm.eta2)
            mu_ab = h * (dvx * dx + dvz * dz) * ieta
            sig_bits = max(sig_bits, float_bits(abs(mu_ab) if inside else 0.0))
            vr = volb * inv_rhoa * f  # m_b / (rho_a rho_b) * f
            fx -= vr * (pa + pb) * dx
            fz -= vr * (pa + pb) * dz
            if wall_function:
                # a pair of a bed grain and water above the bed (both show a tangent, so
                # their dot product is positive) gives back the pressure along the
                # grain's tangent, in full where the water lies over the grain (30 deg
                # or more off the bed), not at all where it lies beside or under it,
                # whose pressure alone keeps the two apart; both sides give back the same
                tbx = nb[SHOWN_TX]
                tbz = nb[SHOWN_TZ]
                grain_a = ka > kb
                btx = bed_txa if grain_a else tbx
                btz = bed_tza if grain_a else tbz
                wall_pair = (kb != ka) & (bed_txa * tbx + bed_tza * tbz > 0.0)
                over = (dz * btx - dx * btz) * (-1.0 if grain_a else 1.0)  # (w - g).n
                share = min(max(2.0 * over / (q * h + 1e-300), 0.0), 1.0)
                along = share * vr * (pa + pb) * (dx * btx + dz * btz) if wall_pair else 0.0
                fx += along * btx
                fz += along * btz
            # velocity gradient du^i/dx^j = sum_b V_b (u_b - u_a)^i dW/dx^j
            vf = volb * f
            dudx -= vf * dvx * dx
            dudz -= vf * dvx * dz
            dwdx -= vf * dvz * dx
            dwdz -= vf * dvz * dz
            # a wall and a held (rigid unyielded) sediment particle take mu_a
            mub = nb[SHOWN_MU] if nb[SHOWN_MU] >= 0.0 else mua
            mu2 = 4.0 * mua * mub / (mua + mub) if prm.harmonic_mean else mua + mub
            visc = lam * vr * mu2 * (1.0 if fluid_b else prm.wall_viscosity)
            visc = visc * r2 / (r2 + prm.viscous_eta2) if prm.viscous_eta2 > 0.0 else visc
            fx += visc * dvx
            fz += visc * dvz
            mf = volb * rhob * f  # m_b f
            pi_ab = -av * min(mu_ab, 0.0) / (0.5 * (rhoa + rhob))
            fx -= mf * pi_ab * dx
            fz -= mf * pi_ab * dz
            # SPS stress (zero where SPS is off, for sediment and for walls)
            sx = txa + nb[SHOWN_SXX]
            sxz_ab = txza + nb[SHOWN_SXZ]
            sz = tza + nb[SHOWN_SZZ]
            fx += mf * (sx * dx + sxz_ab * dz)
            fz += mf * (sxz_ab * dx + sz * dz)
            # delta-SPH within one phase only (S4), r_ba . grad_a W = -f r^2
            drh = rhob - rhoa - hydrostatic * hydrostatic_density_difference(
                dz, rho0a, prm.gamma, g_abs, prm.c0)
            diff -= volb * drh * f * r2 * ieta if same else 0.0
        diffusion[a] = prm.delta_coef * diff
        drho[a] = rhoa * cont + diffusion[a]
        ax[a] = fx + prm.body_x
        az[a] = fz + prm.gravity_z
        gxx[a] = dudx
        gxz[a] = dudz
        gzx[a] = dwdx
        gzz[a] = dwdz
        visc_signal[a] = bits_float(sig_bits)
        cv[a] = cv_sed / cv_all if sed_a else 0.0


@njit(parallel=True, cache=True, fastmath=True, error_model="numpy")
def continuity_change(shown, wx, wz, table, count, grid, prm, drho):
    """Adds to drho/dt the continuity term (S3) of a velocity change (wx, wz) of every
    particle, rho_a sum_b V_b (w_a - w_b) . grad_a W_ab, over the same neighbour list,
    positions and volumes (`shown`) as the evaluation it corrects (the term is linear in
    the velocities)."""
    h = prm.h
    fac0 = -5.0 * prm.alpha / (h * h)
    inv_h = 1.0 / h
    support2 = prm.support2
    period = grid.period
    inv_period = grid.inv_period
    for a in prange(shown.shape[0]):
        xa = float(shown[a, SHOWN_X])
        za = float(shown[a, SHOWN_Z])
        wxa = wx[a]
        wza = wz[a]
        cont = 0.0
        for k in range(count[a]):
            b = table[a, k]
            nb = shown[b]
            dx, dz, r2, q, t = pair_geometry(xa, za, nb[SHOWN_X], nb[SHOWN_Z], period,
                                             inv_period, inv_h, support2)
            cont += nb[SHOWN_VOL] * fac0 * t * t * t * ((wxa - wx[b]) * dx
                                                        + (wza - wz[b]) * dz)
        drho[a] += float(shown[a, SHOWN_RHO]) * cont


# columns of the record a particle shows its neighbours in the leapfrog's density pass
# (integrator.drift_midpoints): position at the middle of the drift, u(n+1/2), V and rho there
(DRIFT_X, DRIFT_Z, DRIFT_VX, DRIFT_VZ, DRIFT_VOL, DRIFT_RHO) = range(6)
DRIFT_FIELDS = 6


@njit(parallel=True, cache=True, fastmath=True, error_model="numpy")
def half_step_density_rate(drift, diffusion, table, count, grid, prm, out):
    """The leapfrog's density rate at the middle of its drift (engine/integrator.py): the
    continuity term (S3) of u(n+1/2) at r + dt/2 u(n+1/2), with rho and V there (`drift`,
    a row a particle), plus the evaluation's delta-SPH term. Same neighbour list as the
    evaluation; walls and held particles have u = 0."""
    h = prm.h
    fac0 = -5.0 * prm.alpha / (h * h)
    inv_h = 1.0 / h
    support2 = prm.support2
    period = grid.period
    inv_period = grid.inv_period
    for a in prange(drift.shape[0]):
        own = drift[a]
        xa = float(own[DRIFT_X])
        za = float(own[DRIFT_Z])
        uxa = float(own[DRIFT_VX])
        uza = float(own[DRIFT_VZ])
        cont = 0.0
        for k in range(count[a]):
            nb = drift[table[a, k]]
            dx, dz, r2, q, t = pair_geometry(xa, za, nb[DRIFT_X], nb[DRIFT_Z], period,
                                             inv_period, inv_h, support2)
            cont += nb[DRIFT_VOL] * fac0 * t * t * t * ((uxa - nb[DRIFT_VX]) * dx
                                                        + (uza - nb[DRIFT_VZ]) * dz)
        out[a] = float(own[DRIFT_RHO]) * cont + diffusion[a]


@njit(parallel=True, cache=True)
def sps_stress(gxx, gxz, gzx, gzz, rho, is_fluid, phase, water_phase, cs_delta2, ci_delta2,
               tau_xx, tau_xz, tau_zz, nu_t):
    """Smagorinsky SPS stress of the water particles from their velocity gradient:
    tau/rho = 2 nu_t S - 2/3 nu_t (div u) I - 2/3 C_I Delta^2 |S|^2 I, nu_t = (C_s Delta)^2 |S|."""
    for a in prange(rho.shape[0]):
        if not is_fluid[a] or phase[a] != water_phase:
            tau_xx[a] = 0.0
            tau_xz[a] = 0.0
            tau_zz[a] = 0.0
            nu_t[a] = 0.0
            continue
        sxx = gxx[a]
        szz = gzz[a]
        sxz = 0.5 * (gxz[a] + gzx[a])
        s2 = 2.0 * (sxx * sxx + szz * szz + 2.0 * sxz * sxz)  # |S|^2 = 2 S:S
        nut = cs_delta2 * math.sqrt(s2)
        iso = -2.0 / 3.0 * (nut * (sxx + szz) + ci_delta2 * s2)
        r = rho[a]
        tau_xx[a] = r * (2.0 * nut * sxx + iso)
        tau_zz[a] = r * (2.0 * nut * szz + iso)
        tau_xz[a] = r * 2.0 * nut * sxz
        nu_t[a] = nut
