"""Viscoplastic sediment: shear rate, Drucker-Prager yield stress from the effective
pressure, Bingham-Cross viscosity, Vand's suspension viscosity, and the Shields critical
stress of a surface grain (docs/sediment_model.md gives the model and its sources).

The effective pressure p' comes from the skeleton's buoyant overburden below the local,
smoothed bed surface (sediment/skeleton.py); with sediment.unyielded = rigid the unyielded
bed is held at rest until the flow's shear or a face steeper than phi releases it
(sediment/yielding.py); with `viscous` it is the Cross plateau of viscosity mu0.
"""

import math
from typing import NamedTuple

from numba import njit, prange


class RheologyParams(NamedTuple):
    # tau_y = yield_slope p' + yield_intercept: tan(phi) and c (Mohr-Coulomb, the
    # default) or 3 alpha_phi and kappa_c (Drucker-Prager, sediment.yield_criterion)
    yield_slope: float
    yield_intercept: float
    mu_bingham: float  # mu_B = mu_infinity
    mu0: float  # Cross plateau of moving sediment (rigid: of released material)
    mu_water: float
    suspension_fraction: float  # c_v below which Vand's suspension viscosity applies
    bed_fraction: float  # c_v at or above which a particle is bed
    rho_water: float
    rho_sediment: float
    g_abs: float
    saturated: bool  # False: dry granular material (no pore water)
    rigid_unyielded: bool  # sediment.unyielded = rigid (sediment/yielding.py)
    tan_phi: float
    cohesion: float  # Pa
    rho_buoyant: float  # rho_sat - rho_w (saturated) or the dry bulk density, kg/m3
    critical_stress: float  # Shields critical bed shear stress of a surface grain, Pa
    rest_speed: float  # m/s, below which a released particle may be held again
    hold_ratio: float  # drive / strength below which a released particle may be held
    # the bed-load limit of driven bed grains (sediment/yielding.py): A and B of
    # q_s = A (theta - theta_c)^B sqrt((s - 1) g d^3) (A = 0: no bed-load limit), the
    # Shields stress unit (rho_s - rho_w) g d (Pa) and sqrt((s - 1) g d^3) / (1 - n)
    # (m2/s: the bulk volume flux of the bed per unit of the grain flux's Shields factor)
    bedload_coefficient: float
    bedload_exponent: float
    bedload_form: int  # sediment/bedload_laws.py: POWER, NIELSEN or EXPONENTIAL
    shields_unit: float
    bedload_scale: float
    # sediment.bedload_scope = near_bed; the height (m) above the packed bed within which
    # a lifted grain is bed load; Bagnold's suspension threshold rho_w w_s^2 (Pa)
    bedload_near_bed: bool
    bedload_layer: float
    suspension_stress: float
    # m/s2, Coulomb deceleration of a stopping particle (sediment/yielding.py); 0: none
    stopping_deceleration: float
    surface_smoothing: float  # m, half-width of the bed-surface smoothing
    shear_height: float  # m, z_ref of the wall-law bed shear stress
    # water cover of the wall law's height range at which its stress starts to count
    # and counts in full (sediment/skeleton.py)
    shear_cover_start: float
    shear_cover_full: float
    roughness: float  # m, Nikuradse k_s of the bed
    drag_root: float  # sqrt(C_D) of the quadratic-drag bed shear stress; 0: the wall law
    von_karman: float
    # settling of suspended grains (sediment/settling.py): terminal velocity (m/s; 0: no
    # settling), grain fraction 1 - n of the mixture and the hindered-settling exponent
    settling_velocity: float
    grain_fraction: float
    hindered_exponent: float
    # the law of released sediment (sediment.flow_law): BINGHAM_CROSS, MU_I or MU_J; the
    # friction law's mu_s (tan phi), its rise to mu_2 and I_0 (or J_0), the solid
    # fraction in mu(J)'s hydrodynamic term, the grain's diameter (m) and density
    # (kg/m3), and the regularisation plateau eta_max (Pa s); the defaults are the
    # Bingham-Cross law's, which reads none of them
    flow_law: int = 0  # BINGHAM_CROSS
    friction_static: float = 0.0
    friction_rise: float = 0.0
    number_0: float = 1.0
    solid_fraction: float = 0.0
    grain_diameter: float = 0.0
    grain_density: float = 0.0
    plateau_viscosity: float = 0.0
    # Pa, the least contact pressure of a bed grain: the buoyant weight of the half
    # particle above its centre, rho' g dp / 2 (a one-particle layer has p' = 0 on the
    # smoothed surface, yet bears its weight)
    contact_pressure: float = 0.0
    # sediment.face_rules = particle_scale (sediment/yielding.py)
    particle_scale_faces: bool = False
    # sediment.bed_condition = wall_function (sediment/wall_function.py)
    wall_function: bool = False


# sediment.flow_law
BINGHAM_CROSS, MU_I, MU_J = 0, 1, 2


def drucker_prager(phi_deg, cohesion):
    """(alpha_phi, kappa_c) of the cone matched to Mohr-Coulomb in plane strain (S7)."""
    t = math.tan(math.radians(phi_deg))
    root = math.sqrt(9.0 + 12.0 * t * t)
    return t / root, 3.0 * cohesion / root


def soulsby_whitehouse_shields(grain_diameter, relative_density, nu_water, g_abs):
    """Critical Shields number of Soulsby & Whitehouse (1997):
    theta_c = 0.30 / (1 + 1.2 D*) + 0.055 (1 - exp(-0.020 D*)),
    D* = d ((s - 1) g / nu^2)^(1/3)."""
    d_star = grain_diameter * ((relative_density - 1.0) * g_abs / nu_water**2) ** (1.0 / 3.0)
    return 0.30 / (1.0 + 1.2 * d_star) + 0.055 * (1.0 - math.exp(-0.020 * d_star))


@njit(cache=True)
def shear_rate(dudx, dudz, dwdx, dwdz):
    """(S6): sqrt(2 (du/dx)^2 + 2 (dw/dz)^2 + (du/dz + dw/dx)^2)."""
    s = dudz + dwdx
    return math.sqrt(2.0 * dudx * dudx + 2.0 * dwdz * dwdz + s * s)


@njit(cache=True)
def yield_stress(p_eff, yield_slope, yield_intercept):
    """tau_y = yield_slope p' + yield_intercept (RheologyParams)."""
    return yield_slope * p_eff + yield_intercept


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
def granular_friction(gamma_dot, p_eff, rp):
    """The friction coefficient mu = tau / p' of dense grains sheared at gamma_dot under
    p' > 0: mu(I) = mu_s + (mu_2 - mu_s) / (1 + I_0 / I), I = gdot d sqrt(rho_s / p')
    (Jop, Forterre & Pouliquen 2006), or mu(J) = mu_1 + (mu_2 - mu_1) / (1 + J_0 / J) + J
    + 5/2 phi J^(1/2), J = eta_f gdot / p' (Boyer, Guazzelli & Pouliquen 2011)."""
    if rp.flow_law == MU_I:
        number = gamma_dot * rp.grain_diameter * math.sqrt(rp.grain_density / p_eff)
        extra = 0.0
    else:
        number = rp.mu_water * gamma_dot / p_eff
        extra = number + 2.5 * rp.solid_fraction * math.sqrt(number)
    return rp.friction_static + rp.friction_rise * number / (rp.number_0 + number) + extra


@njit(cache=True)
def granular_viscosity(gamma_dot, p_eff, rp):
    """eta = mu(I or J) p' / gdot, regularised: at most the plateau eta_max (below the
    shear rate mu p' / eta_max the law is its unyielded branch), at least the pore
    fluid's viscosity; p' at least the contact pressure of a grain's own weight."""
    p_eff = max(p_eff, rp.contact_pressure)
    stress = granular_friction(gamma_dot, p_eff, rp) * p_eff
    if stress >= rp.plateau_viscosity * gamma_dot:
        return rp.plateau_viscosity
    return max(stress / gamma_dot, rp.mu_water)


@njit(cache=True)
def quasi_static(gamma_dot, p_eff, rp):
    """A grain of the friction law at rest: its shear rate in the regularisation plateau,
    eta_max gdot below the yield stress mu_s p', so that the law's stress is the creep of
    the plateau, not a flow (sediment/yielding.py holds it)."""
    return rp.plateau_viscosity * gamma_dot < rp.friction_static * max(p_eff,
                                                                        rp.contact_pressure)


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
        elif rp.flow_law != BINGHAM_CROSS:
            mu[a] = granular_viscosity(gd, p_eff[a], rp)
        else:
            tau_y = yield_stress(p_eff[a], rp.yield_slope, rp.yield_intercept)
            mu[a] = cross_viscosity(tau_y, gd, rp.mu_bingham, rp.mu0)


def stokes_number(grain_density, rho_fluid, mu_fluid, grain_diameter, g_abs, phi_deg):
    """Courrech du Pont et al.'s (2003) Stokes number of a grain falling under gravity on
    a slope at the friction angle, sqrt(rho_s (rho_s - rho_f) g sin(phi) d^3) /
    (18 sqrt(2) eta_f): the ratio of its fall's inertia to the fluid's drag; below about
    1 the flow is viscous (mu(J)), above it inertial (mu(I))."""
    weight = grain_density * (grain_density - rho_fluid) * g_abs * math.sin(
        math.radians(phi_deg)) * grain_diameter ** 3
    return math.sqrt(max(weight, 0.0)) / (18.0 * math.sqrt(2.0) * mu_fluid)


def ferguson_church(grain_diameter, relative_density, kinematic_viscosity, g_abs, c1, c2):
    """Terminal settling velocity (m/s) of a grain: R g D^2 / (C1 nu + sqrt(0.75 C2 R g
    D^3)), R = rho_s / rho_w - 1 (Ferguson & Church 2004)."""
    rgd = relative_density * g_abs * grain_diameter
    return rgd * grain_diameter / (
        c1 * kinematic_viscosity + math.sqrt(0.75 * c2 * rgd * grain_diameter ** 2))
