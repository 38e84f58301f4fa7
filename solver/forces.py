"""The particle interaction loop: continuity (S3) with delta-SPH (S4), momentum (S5).

Gather form: `prange` over the particle a being updated; each a reads its neighbours b
and writes only its own entries, so there are no races. One pass per force evaluation
also accumulates the velocity gradient of a, from which the SPS stress (and, for
sediment, the rheology) of the *next* evaluation is computed, as DualSPHysics does.

Viscous term (choice (i) of PHYSICS.md section 4, the Morris / Lo & Shao operator):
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

The loop is compiled with fastmath (28 % faster at dp = 0.005): it checks nothing for
NaN itself; the state guard (integrator.check_state, compiled without fastmath) does.
The regulariser eta^2 of the viscous term defaults to 0 (physics.viscous_eta2_factor):
for the Wendland kernel r.gradW/r^2 = (1/r) dW/dr is finite at r = 0, so eta only
biases the operator; with eta^2 = 0.01 h^2 the discrete Laplacian of a parabola on the
lattice is 2 % low and the Poiseuille profile 2.8 % fast (0.8 % with eta = 0).
SPS (Dalrymple & Rogers 2006): + sum_b m_b (tau_a/rho_a^2 + tau_b/rho_b^2) . grad W.
"""

import math
from typing import NamedTuple

from numba import njit, prange

from .cells import cell_of, cell_run, min_image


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


@njit(parallel=True, cache=True, fastmath=True)
def interact(x, z, vx, vz, rho, press, mass, phase, is_fluid, mu,
             tau_xx, tau_xz, tau_zz, rho0_phase,
             ghost_vx, ghost_vz, cell_start, grid, prm,
             drho, ax, az, gxx, gxz, gzx, gzz, visc_signal, ghost_vx_out, ghost_vz_out, cv,
             frozen):
    """One force evaluation; writes drho/dt, acceleration, velocity gradient,
    max_b |h u_ab.r_ab/(r^2+eta^2)| (for the time step) of every particle, and the
    sediment volume fraction c_v = sum_sed V_b W_ab / sum_fluid V_b W_ab of sediment."""
    n = x.shape[0]
    h = prm.h
    fac0 = -5.0 * prm.alpha / (h * h)
    inv_h = 1.0 / h
    g_abs = abs(prm.gravity_z)
    for a in prange(n):
        xa = x[a]
        za = z[a]
        vxa = vx[a]
        vza = vz[a]
        rhoa = rho[a]
        pa = press[a]
        fluid_a = is_fluid[a]
        ph = phase[a]
        mua = mu[a]
        txa = tau_xx[a] / (rhoa * rhoa)
        txza = tau_xz[a] / (rhoa * rhoa)
        tza = tau_zz[a] / (rhoa * rhoa)
        rho0a = rho0_phase[ph]
        # artificial viscosity is a water option; sediment always uses its rheology
        laminar_a = prm.laminar or ph != 0
        sed_a = prm.track_fraction and fluid_a and ph == prm.sediment_phase
        w_self = prm.alpha * mass[a] / rhoa  # V_a W(0): c_v includes the particle itself
        cv_all = w_self
        cv_sed = w_self
        cont = 0.0
        diff = 0.0
        fx = 0.0
        fz = 0.0
        dudx = 0.0
        dudz = 0.0
        dwdx = 0.0
        dwdz = 0.0
        sig = 0.0
        w_sum = 0.0
        wu_sum = 0.0
        ww_sum = 0.0
        cxa, cza = cell_of(xa, za, grid)
        for cz in range(cza - 1, cza + 2):
            if cz < 0 or cz >= grid.ncz:
                continue
            for s in range(3 if grid.periodic else 1):
                j0, j1 = cell_run(cell_start, grid, cxa, cz, s)
                for b in range(j0, j1):
                    fluid_b = is_fluid[b]
                    if not (fluid_a or fluid_b):
                        continue  # boundary-boundary pairs do nothing
                    dx = min_image(xa - x[b], grid)
                    dz = za - z[b]
                    r2 = dx * dx + dz * dz
                    if r2 >= prm.support2 or b == a:
                        continue
                    q = math.sqrt(r2) * inv_h
                    t = 1.0 - 0.5 * q
                    f = fac0 * t * t * t  # grad_a W_ab = f * r_ab
                    rhob = rho[b]
                    volb = mass[b] / rhob
                    dvx = vxa - vx[b]
                    dvz = vza - vz[b]
                    ur = dvx * dx + dvz * dz
                    cont += volb * f * ur
                    if not fluid_a:
                        # a boundary particle evolves its density and gathers the
                        # fluid velocity around it for the no-slip ghost velocity
                        w = prm.alpha * t * t * t * t * (2.0 * q + 1.0)
                        w_sum += w
                        wu_sum += w * vx[b]
                        ww_sum += w * vz[b]
                        continue
                    if sed_a and fluid_b:
                        vw = volb * prm.alpha * t * t * t * t * (2.0 * q + 1.0)
                        cv_all += vw
                        if phase[b] == ph:
                            cv_sed += vw
                    if not fluid_b:  # no-slip wall: viscous terms see the ghost velocity
                        dvx = vxa - ghost_vx[b]
                        dvz = vza - ghost_vz[b]
                        ur = dvx * dx + dvz * dz
                    mu_ab = h * ur / (r2 + prm.eta2)
                    sig = max(sig, abs(mu_ab))
                    mb = mass[b]
                    pf = mb * (pa + press[b]) / (rhoa * rhob)
                    fx -= pf * f * dx
                    fz -= pf * f * dz
                    # velocity gradient du^i/dx^j = sum_b V_b (u_b - u_a)^i dW/dx^j
                    dudx -= volb * dvx * f * dx
                    dudz -= volb * dvx * f * dz
                    dwdx -= volb * dvz * f * dx
                    dwdz -= volb * dvz * f * dz
                    if laminar_a:
                        # a wall and a held (rigid unyielded) sediment particle take mu_a
                        mub = mu[b] if fluid_b and not frozen[b] else mua
                        if prm.harmonic_mean:  # 2 x the pair viscosity
                            mu2 = 4.0 * mua * mub / (mua + mub)
                        else:
                            mu2 = mua + mub
                        vf = mb * mu2 / (rhoa * rhob) * f * r2 / (r2 + prm.viscous_eta2)
                        if not fluid_b:
                            vf *= prm.wall_viscosity
                        fx += vf * dvx
                        fz += vf * dvz
                    elif ur < 0.0:
                        pi_ab = -prm.alpha_visc * prm.c0 * mu_ab / (0.5 * (rhoa + rhob))
                        fx -= mb * pi_ab * f * dx
                        fz -= mb * pi_ab * f * dz
                    # SPS stress (zero arrays where SPS is off or b is a wall)
                    rb2 = rhob * rhob
                    sxx = txa + tau_xx[b] / rb2
                    sxz = txza + tau_xz[b] / rb2
                    szz = tza + tau_zz[b] / rb2
                    fx += mb * f * (sxx * dx + sxz * dz)
                    fz += mb * f * (sxz * dx + szz * dz)
                    # delta-SPH within one phase only (S4), r_ba . grad_a W = -f r^2
                    if fluid_b and phase[b] == ph and prm.delta_coef > 0.0:
                        drh = rhob - rhoa
                        if prm.hydrostatic_correction:
                            drh -= hydrostatic_density_difference(
                                dz, rho0a, prm.gamma, g_abs, prm.c0)
                        diff -= volb * drh * f * r2 / (r2 + prm.eta2)
        drho[a] = rhoa * cont + prm.delta_coef * diff
        if fluid_a:
            ax[a] = fx + prm.body_x
            az[a] = fz + prm.gravity_z
        else:
            ax[a] = 0.0
            az[a] = 0.0
            ghost_vx_out[a] = -wu_sum / w_sum if w_sum > 0.0 else 0.0
            ghost_vz_out[a] = -ww_sum / w_sum if w_sum > 0.0 else 0.0
        gxx[a] = dudx
        gxz[a] = dudz
        gzx[a] = dwdx
        gzz[a] = dwdz
        visc_signal[a] = sig
        cv[a] = cv_sed / cv_all if sed_a else 0.0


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
